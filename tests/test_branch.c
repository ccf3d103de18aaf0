/* Path following on the stable branch (src/solver/path.c, README "Failures and stability"): the
 * stage parameter of every step, and the static steps of pinned columns against the shooting
 * references of src/analytic/beam_column.c (mf_column_solve): the imperfect column stays on its
 * stable branch under the default 10 steps (the flagpole too), the perfect one finds its
 * bifurcation and switches to the buckled branch; a last unstable equilibrium fails the solve
 * unless the model allows it. */
#include "support.h"

#include "mfrod.h"
#include "analytic/beam_column.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* A catenary solved in 2 static steps, then a stage of 4 steps moving the end from x = 80 to
 * 84: every step's stage parameter is the fraction of its stage done, and the end sits where
 * that fraction puts it. */
static void stage_parameter_should_be_each_stage_fraction(void **state)
{
    (void)state;
    static const char yaml[] = "rod: {length: 100, EA: 1.0e7, weight: 100}\n"
                               "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
                               "discretization: {nodes: 21}\n"
                               "analysis: {steps: 2}\n"
                               "stages: [{steps: 4, set: {ends.end.position: [84, 0, 0]}}]\n";
    mf_error err;
    mf_model_handle *m = mf_model_from_string(yaml, "staged.yaml", &err);
    assert_non_null(m);
    mf_solver_handle *s = mf_solver_create(m, &err);
    assert_non_null(s);
    assert_int_equal(mf_solver_solve(s, &err), MF_OK);
    assert_int_equal(mf_solver_nsteps(s, &err), 6);
    static const double want[6] = {0.5, 1.0, 0.25, 0.5, 0.75, 1.0};
    for (int k = 0; k < 6; k++) {
        mf_step_info in;
        assert_int_equal(mf_solver_step(s, k, &in, &err), MF_OK);
        assert_true(fabs(in.stage_parameter - want[k]) < 1e-12);
        assert_true(fabs(in.load_factor - (k < 2 ? want[k] : 1.0)) < 1e-12);
        mf_field_view nodes;
        assert_int_equal(mf_solver_nodes(s, k, &nodes, &err), MF_OK);
        double x_end = k < 2 ? 80.0 : 80.0 + 4.0 * want[k];
        assert_true(fabs(nodes.x[nodes.n - 1] - x_end) < 1e-9);
    }
    char *json = mf_solver_json(s, &err);
    assert_non_null(json);
    assert_non_null(strstr(json, "\"stage_parameter\": 0.25"));
    mf_free(json);
    mf_solver_destroy(s);
    mf_model_destroy(m);
}

/* The pinned column of L = EI = 1, EA = .inf on 41 nodes under P = ratio Pcr (Pcr = π²) and a
 * mid-span lateral load Q along +z, in the default 10 load steps; solved without
 * analysis.allow_unstable, so MF_OK means the last equilibrium is stable. */
static mf_solver *pinned_column_on(double ratio, double Q, int steps, int nodes, int *rc)
{
    char rest[128], yaml[512];
    snprintf(rest, sizeof rest, "discretization: {nodes: %d}\nanalysis: {steps: %d}\n", nodes,
             steps);
    mf_test_pinned_column(yaml, sizeof yaml, ratio * PI * PI, Q, rest);
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    *rc = mf_solver_run(s, &err);
    return s;
}

static mf_solver *pinned_column_in(double ratio, double Q, int steps, int *rc)
{
    return pinned_column_on(ratio, Q, steps, 41, rc);
}

static mf_solver *pinned_column(double ratio, double Q, int *rc)
{
    return pinned_column_in(ratio, Q, 10, rc);
}

/* Mid-span deflection of the last step (node 20 of 41 sits at s = 1/2). */
static double mid_deflection(const mf_solver *s)
{
    const mf_step *st = &s->steps[s->nstep - 1];
    assert_int_equal(st->nodes.n, 41);
    assert_true(fabs(st->nodes.s[20] - 0.5) < 1e-12);
    return st->nodes.z[20];
}

/* The flagpole (clamped at s = 0 along +x, free tip) of L = EI = 1 on 41 nodes under P = ratio
 * Pcr at the tip (Pcr = π²/4) and a tip load Q along +z, the default 10 steps. */
static mf_solver *flagpole_on(double ratio, double Q, int nodes, int *rc)
{
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
             "  end: {force: [%.17g, 0, %.17g]}\n"
             "discretization: {nodes: %d}\n",
             -ratio * 0.25 * PI * PI, Q, nodes);
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    *rc = mf_solver_run(s, &err);
    return s;
}

static mf_solver *flagpole(double ratio, double Q, int *rc)
{
    return flagpole_on(ratio, Q, 41, rc);
}

/* Issue 11 item 2, the flagpole with a tip load of 1e-3: the default steps used to jump to the
 * unstable branch; every step must stay stable, the tip deflected with Q, matching the shooting
 * solution to 1e-4. */
static void imperfect_flagpole_should_stay_on_its_stable_branch(void **state)
{
    (void)state;
    static const double ratios[] = {1.2, 1.5};
    for (int i = 0; i < 2; i++) {
        double Q = 1e-3;
        mf_column ref;
        assert_int_equal(
            mf_column_solve(MF_COLUMN_FLAGPOLE, ratios[i] * 0.25 * PI * PI, Q, 50, &ref), MF_OK);
        int rc;
        mf_solver *s = flagpole(ratios[i], Q, &rc);
        assert_int_equal(rc, MF_OK);
        for (int k = 0; k < s->nstep; k++)
            assert_int_equal(s->steps[k].stable, 1);
        const mf_fields *f = &s->steps[s->nstep - 1].nodes;
        double z = f->z[f->n - 1];
        print_message("flagpole Q = %g at %.2f Pcr: tip deflection %.8f, shooting %.8f (error "
                      "%.2e)\n",
                      Q, ratios[i], z, ref.z_end, z - ref.z_end);
        assert_true(z > 0.0 && ref.z_end > 0.0);
        assert_true(fabs(z - ref.z_end) < 1e-4);
        mf_solver_free(s);
    }
}

/* The validation list of issue 11 at the node counts users run: the imperfect pinned column
 * (Q = 0.01 and 0.001) at 1.2 and 1.5 Pcr and the flagpole (tip load 1e-3) at 1.2, 1.5 and 2.541
 * Pcr, the default 10 steps, on 21, 161 and 641 nodes: every step stable, the deflection on the
 * side of Q, within 1e-6 of the shooting solution. (The pinned column at 2.541 Pcr is past its
 * ends' crossing, unstable: tests/test_elastica_stability.c.) */
static void stable_branch_should_hold_at_every_node_count(void **state)
{
    (void)state;
    static const int nodes[] = {21, 161, 641};
    static const double Qs[] = {0.01, 0.001}, pr[] = {1.2, 1.5}, fr[] = {1.2, 1.5, 2.541};
    double worst = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int q = 0; q < 2; q++)
            for (int r = 0; r < 2; r++) {
                mf_column ref;
                assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, pr[r] * PI * PI, Qs[q], 50, &ref),
                                 MF_OK);
                int rc;
                mf_solver *s = pinned_column_on(pr[r], Qs[q], 10, nodes[i], &rc);
                assert_int_equal(rc, MF_OK);
                for (int k = 0; k < s->nstep; k++)
                    assert_int_equal(s->steps[k].stable, 1);
                const mf_fields *f = &s->steps[s->nstep - 1].nodes;
                double z = f->z[f->n / 2];
                assert_true(fabs(f->s[f->n / 2] - 0.5) < 1e-12);
                assert_true(z > 0.0);
                worst = fmax(worst, fabs(z - ref.z_mid));
                mf_assert_close(z, ref.z_mid, 1e-6, "pinned column's mid-span deflection");
                mf_solver_free(s);
            }
        for (int r = 0; r < 3; r++) {
            mf_column ref;
            assert_int_equal(
                mf_column_solve(MF_COLUMN_FLAGPOLE, fr[r] * 0.25 * PI * PI, 1e-3, 50, &ref), MF_OK);
            int rc;
            mf_solver *s = flagpole_on(fr[r], 1e-3, nodes[i], &rc);
            assert_int_equal(rc, MF_OK);
            for (int k = 0; k < s->nstep; k++)
                assert_int_equal(s->steps[k].stable, 1);
            const mf_fields *f = &s->steps[s->nstep - 1].nodes;
            double z = f->z[f->n - 1];
            assert_true(z > 0.0);
            worst = fmax(worst, fabs(z - ref.z_end));
            mf_assert_close(z, ref.z_end, 1e-6, "flagpole's tip deflection");
            mf_solver_free(s);
        }
    }
    print_message("21 ... 641 nodes: worst deflection error against shooting %.2e\n", worst);
}

/* The same columns in one load step (analysis.steps: 1) from the straight start, which is a
 * stable equilibrium unloaded: the step is a path from it, so its first landing on an unstable
 * equilibrium is cut back as from any stable step. The perfect column at 1.5 Pcr brackets its
 * bifurcation (load factor 1/1.5 to 1e-4) and ends buckled, |deflection| of the elastica to
 * 1e-6; the imperfect one (Q = 0.01) stays on its stable branch, deflection to 1e-6. (Before,
 * the one step landed on the straight or the wrongly bent, unstable equilibrium: exit 2.) */
static void one_step_from_a_straight_start_should_follow_the_stable_branch(void **state)
{
    (void)state;
    double ratio = 1.5;
    mf_column perfect, imperfect;
    assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, ratio * PI * PI, 1e-9, 20, &perfect),
                     MF_OK);
    assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, ratio * PI * PI, 0.01, 50, &imperfect),
                     MF_OK);
    for (int k = 0; k < 2; k++) {
        int rc;
        mf_solver *s = pinned_column_in(ratio, k == 0 ? 0.0 : 0.01, 1, &rc);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(s->nstep, 1);
        assert_int_equal(s->steps[0].stable, 1);
        assert_false(s->steps[0].escape.present);
        const mf_critical *c = &s->steps[0].critical;
        double z = mid_deflection(s), want = k == 0 ? perfect.z_mid : imperfect.z_mid;
        print_message("%s column at %.2f Pcr in one step: crossing %d at load factor %.6f, "
                      "switched %d, %d cut-backs; deflection %.8f, shooting %.8f\n",
                      k == 0 ? "perfect" : "imperfect", ratio, c->kind, c->load_factor,
                      c->switched, s->steps[0].cutbacks, z, want);
        if (k == 0) {
            assert_int_equal(c->kind, MF_CRITICAL_BIFURCATION);
            assert_int_equal(c->switched, 1);
            mf_assert_close(c->load_factor, 1.0 / ratio, 1e-4, "critical load factor");
            mf_assert_close(fabs(z), fabs(want), 1e-6, "buckled deflection");
        } else {
            assert_true(z > 0.0);
            mf_assert_close(z, want, 1e-6, "imperfect column deflection");
        }
        mf_solver_free(s);
    }
}

/* A stage that changes the length is followed on its stable branch too: a column (L = 1, EI = 1,
 * EA = 1e3) pinned between points 1 apart, grown to 1.05 in 10 steps. Straight, its compression
 * EA (1 - 1/L) reaches the Euler load of this formulation, π² EI / L³ (the string term T/ν with
 * ν = 1/L), at L_c = 1.0096812 (stage parameter 0.1936249); there the path bifurcates, and it
 * goes on buckled: the crossing located to 1e-5, switched, every step stable, exit 0, and the
 * last step the same equilibrium as the rod of 1.05 solved at once (its start escaped) to
 * 1e-12. (Before, the stage kept the rod straight and unstable: exit 2.) */
static void growing_column_should_buckle_on_its_stable_branch(void **state)
{
    (void)state;
    static const char grow[] = "rod: {length: 1, EI: 1, EA: 1000}\n"
                               "ends:\n"
                               "  start: {position: [0, 0, 0], fixed: xz}\n"
                               "  end: {position: [1, 0, 0], fixed: xz}\n"
                               "discretization: {nodes: 41}\n"
                               "stages: [{steps: 10, set: {rod.length: 1.05}}]\n";
    static const char once[] = "rod: {length: 1.05, EI: 1, EA: 1000}\n"
                               "ends:\n"
                               "  start: {position: [0, 0, 0], fixed: xz}\n"
                               "  end: {position: [1, 0, 0], fixed: xz}\n"
                               "discretization: {nodes: 41}\n";
    double lo = 1.0, hi = 1.1, L = 1.0;
    for (int i = 0; i < 200; i++) {
        L = 0.5 * (lo + hi);
        if (1000.0 * (1.0 - 1.0 / L) > PI * PI / (L * L * L)) hi = L;
        else lo = L;
    }
    double tau_c = (L - 1.0) / 0.05;
    mf_error err;
    int rc;
    mf_model *m = mf_test_model(grow, 0, NULL);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    rc = mf_solver_run(s, &err);
    assert_int_equal(rc, MF_OK);
    int found = -1;
    for (int k = 0; k < s->nstep; k++) {
        assert_int_equal(s->steps[k].stable, 1);
        if (s->steps[k].critical.kind != MF_CRITICAL_NONE) {
            assert_int_equal(found, -1);
            found = k;
        }
    }
    assert_true(found >= 0);
    const mf_critical *c = &s->steps[found].critical;
    m = mf_test_model(once, 0, NULL);
    mf_solver *o = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(o);
    assert_int_equal(mf_solver_run(o, &err), MF_OK);
    const mf_fields *a = &s->steps[s->nstep - 1].nodes, *b = &o->steps[o->nstep - 1].nodes;
    double diff = 0.0, zmax = 0.0;
    for (int j = 0; j < a->n; j++) {
        diff = fmax(diff, fabs(fabs(a->z[j]) - fabs(b->z[j])) + fabs(a->x[j] - b->x[j]));
        zmax = fmax(zmax, fabs(a->z[j]));
    }
    print_message("growing column: %s at stage parameter %.8f (closed form %.8f), switched %d; "
                  "buckled to %.6f, against the rod of 1.05 at once %.2e\n",
                  c->kind == MF_CRITICAL_BIFURCATION ? "bifurcation" : "limit point", c->tau,
                  tau_c, c->switched, zmax, diff);
    assert_int_equal(c->kind, MF_CRITICAL_BIFURCATION);
    assert_int_equal(c->switched, 1);
    mf_assert_close(c->tau, tau_c, 1e-5, "the crossing's stage parameter");
    assert_true(zmax > 0.1);
    mf_assert_close(diff, 0.0, 1e-12, "against the rod solved at its final length");
    mf_solver_free(o);
    mf_solver_free(s);
}

/* The exit decision through the public API: the perfect column under plain load control stays
 * straight and ends unstable, MF_ENOCONVERGE with failure kind unstable_equilibrium and its 10
 * steps kept; with analysis.allow_unstable: true, MF_OK and the same steps. */
static void unstable_last_step_should_fail_unless_allowed(void **state)
{
    (void)state;
    for (int allow = 0; allow < 2; allow++) {
        char yaml[512];
        mf_test_pinned_column(yaml, sizeof yaml, 1.5 * PI * PI, 0.0,
                              allow ? "analysis: {control: load, allow_unstable: true}\n"
                                    : "analysis: {control: load, allow_unstable: false}\n");
        mf_error err;
        mf_model_handle *m = mf_model_from_string(yaml, "column.yaml", &err);
        assert_non_null(m);
        mf_solver_handle *s = mf_solver_create(m, &err);
        assert_non_null(s);
        int rc = mf_solver_solve(s, &err);
        assert_int_equal(rc, allow ? MF_OK : MF_ENOCONVERGE);
        if (!allow) assert_non_null(strstr(err.message, "stage 0 step 10 is unstable"));
        mf_solution_info in;
        assert_int_equal(mf_solver_info(s, &in, &err), MF_OK);
        assert_int_equal(in.nsteps, 10);
        assert_int_equal(in.unstable_steps, 4); /* from 1.05 Pcr (step 7) on */
        if (allow) {
            assert_int_equal(rc, MF_OK);
            assert_int_equal(in.converged, 1);
            assert_null(in.failure_kind);
        } else {
            assert_int_equal(rc, MF_ENOCONVERGE);
            assert_int_equal(in.converged, 0);
            assert_string_equal(in.failure_kind, "unstable_equilibrium");
            assert_int_equal(in.failure_step, 10);
            assert_non_null(strstr(mf_solver_failure(s), "the last equilibrium is unstable"));
        }
        mf_solver_destroy(s);
        mf_model_destroy(m);
    }
}

/* Issue 11 item 2: under Q = 0.01 the default steps used to jump past Pcr onto the unstable
 * branch (deflection against Q). Every step must stay stable and the last one match the
 * shooting solution of the same imperfect column (continued from P = 0) to 1e-4. */
static void imperfect_column_should_stay_on_its_stable_branch(void **state)
{
    (void)state;
    static const double ratios[] = {1.2, 1.5};
    for (int i = 0; i < 2; i++) {
        double Q = 0.01;
        mf_column ref;
        assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, ratios[i] * PI * PI, Q, 50, &ref),
                         MF_OK);
        int rc;
        mf_solver *s = pinned_column(ratios[i], Q, &rc);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(s->nstep, 10);
        for (int k = 0; k < s->nstep; k++)
            assert_int_equal(s->steps[k].stable, 1);
        double z = mid_deflection(s);
        print_message("imperfect column Q = %g at %.2f Pcr: mid-span deflection %.8f, shooting "
                      "%.8f (error %.2e)\n",
                      Q, ratios[i], z, ref.z_mid, z - ref.z_mid);
        assert_true(z > 0.0 && ref.z_mid > 0.0);
        assert_true(fabs(z - ref.z_mid) < 1e-4);
        mf_solver_free(s);
    }
}

/* The perfect column at 1.5 Pcr: the straight path becomes unstable at Euler's load, the step
 * across it is bracketed, the crossing classified as a bifurcation at load factor 1/1.5 (to
 * 1e-3), and the path switched along the buckling mode to the buckled branch: the last step is
 * stable (MF_OK) with the deflection of the perfect elastica (shooting with Q = 1e-9) to 1e-3. */
static void perfect_column_should_switch_to_the_buckled_branch(void **state)
{
    (void)state;
    double ratio = 1.5;
    mf_column ref;
    assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, ratio * PI * PI, 1e-9, 20, &ref), MF_OK);
    int rc;
    mf_solver *s = pinned_column(ratio, 0.0, &rc);
    assert_int_equal(rc, MF_OK);
    int found = -1;
    for (int k = 0; k < s->nstep; k++) {
        assert_int_equal(s->steps[k].stable, 1);
        if (s->steps[k].critical.kind != MF_CRITICAL_NONE) {
            assert_int_equal(found, -1); /* one crossing */
            found = k;
        }
    }
    assert_int_equal(found, 6); /* the step from 0.9 to 1.05 Pcr */
    const mf_critical *c = &s->steps[found].critical;
    double z = mid_deflection(s);
    print_message("perfect column at %.2f Pcr: %s at load factor %.8f (Pcr/P %.8f), switched "
                  "%d; |deflection| %.6f, elastica %.6f (error %.2e)\n",
                  ratio, c->kind == MF_CRITICAL_BIFURCATION ? "bifurcation" : "limit point",
                  c->load_factor, 1.0 / ratio, c->switched, fabs(z), fabs(ref.z_mid),
                  fabs(z) - fabs(ref.z_mid));
    assert_int_equal(c->kind, MF_CRITICAL_BIFURCATION);
    assert_int_equal(c->switched, 1);
    assert_true(fabs(c->load_factor - 1.0 / ratio) < 1e-3);
    assert_true(fabs(c->tau - c->load_factor) < 1e-15);
    assert_true(fabs(fabs(z) - fabs(ref.z_mid)) < 1e-3);
    mf_solver_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stage_parameter_should_be_each_stage_fraction),
        cmocka_unit_test(imperfect_column_should_stay_on_its_stable_branch),
        cmocka_unit_test(perfect_column_should_switch_to_the_buckled_branch),
        cmocka_unit_test(one_step_from_a_straight_start_should_follow_the_stable_branch),
        cmocka_unit_test(stable_branch_should_hold_at_every_node_count),
        cmocka_unit_test(growing_column_should_buckle_on_its_stable_branch),
        cmocka_unit_test(imperfect_flagpole_should_stay_on_its_stable_branch),
        cmocka_unit_test(unstable_last_step_should_fail_unless_allowed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
