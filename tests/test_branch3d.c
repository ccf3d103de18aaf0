/* Branch switching of the perfect pinned column in 3D (issue 11, defect D4; docs/stability.md
 * "The rotation about the chord"). Pinned at both ends, the straight column buckles at Pcr into a
 * family of shapes, one in every plane through its pins: on the buckled branch the tangent and
 * the second variation are singular along the rigid rotation of the shape about its chord. The
 * path gauges that rotation (Newton and arc length hold one unknown, the stability check leaves
 * the neutral mode out of its verdict) and must end on the planar elastica: its mid-span
 * deflection against the planar model's on the same nodes and against the closed form
 * (src/analytic/elastica.c), for lrpim, fem and rpim on 21, 81 and 161 nodes. A model without that
 * symmetry is not gauged; one with a small load across the chord (a near symmetry, Q = 1e-9 ...
 * 1e-3) buckles in the load's plane, on the imperfect column's shooting solution. And a step
 * whose Newton ends at the balance's rounding floor (precision_floor) is not cut back further
 * than once. */
#include "support.h"

#include "analytic/analytic.h"
#include "analytic/beam_column.h"
#include "physics/hessian.h"
#include "solver/newton.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RATIO 1.5 /* P / Pcr */

/* A solver of the model in YAML text, run (without analysis.allow_unstable: *rc MF_OK means
 * the last equilibrium is stable). */
static mf_solver *run_text(const char *yaml, int *rc)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    *rc = mf_solver_run(s, &err);
    return s;
}

/* The perfect column at RATIO Pcr: in 3D (the end a roller on the x axis, fixed yz, and a
 * point load of 1e-30 along y that makes the model spatial), or planar (x-z, fixed z). */
static mf_solver *column(const char *method, int nodes, int spatial, int *rc)
{
    char yaml[768];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], fixed: xyz}\n"
             "  end: {position: [1, 0, 0], fixed: %s, force: [%.17g, 0, 0]}\n"
             "%s"
             "discretization: {method: %s, nodes: %d}\n",
             spatial ? "yz" : "z", -RATIO * PI * PI,
             spatial ? "point_loads: [{s: 0.3, force: [0, 1.0e-30, 0]}]\n" : "", method, nodes);
    return run_text(yaml, rc);
}

/* The mid-span node's distance from the chord (the x axis) and, over the rod, the largest
 * distance of a node from the plane through the chord and the mid-span node (*off). */
static double mid_span(const mf_solver *s, double *off)
{
    const mf_fields *f = &s->steps[s->nstep - 1].nodes;
    int mid = f->n / 2;
    assert_true(fabs(f->s[mid] - 0.5) < 1e-12);
    double y = f->y[mid], z = f->z[mid], d = hypot(y, z);
    *off = 0.0;
    for (int j = 0; j < f->n && d > 0.0; j++)
        *off = fmax(*off, fabs(f->y[j] * z - f->z[j] * y) / d);
    return d;
}

/* max |J v| (scaled rows) at s->U, load factor 1, by central differences of the residual, v
 * scaled to max |v| = 1 over the position unknowns first (as mf_stability_mode's modes are). */
static double directional_change(mf_solver *s, const double *v)
{
    int n = s->p.lay.ndof;
    double big = 0.0, h = 1e-6, change = 0.0;
    for (int j = 0; j < s->p.basis->nnodes; j++)
        for (int c = 0; c < 3; c++)
            big = fmax(big, fabs(v[s->p.lay.vec_dof[2 * j] + c]));
    double *U = malloc(sizeof(double) * 2 * (size_t)n), *Rp = U + n;
    assert_non_null(U);
    memcpy(U, s->U, sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        s->U[i] = U[i] + h * v[i] / big;
    assert_int_equal(mf_newton_evaluate(s->nw, &s->p, s->U, 1.0, NULL), MF_OK);
    memcpy(Rp, s->nw->R, sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        s->U[i] = U[i] - h * v[i] / big;
    assert_int_equal(mf_newton_evaluate(s->nw, &s->p, s->U, 1.0, NULL), MF_OK);
    for (int i = 0; i < n; i++)
        change = fmax(change, fabs(Rp[i] - s->nw->R[i]) * s->nw->rowscale[i] / (2.0 * h));
    memcpy(s->U, U, sizeof(double) * (size_t)n);
    free(U);
    return change;
}

/* The crossings s recorded, each asserted a bifurcation at load factor Pcr/P (1e-3), switched. */
static int switched_crossings(const mf_solver *s)
{
    int crossings = 0;
    for (int k = 0; k < s->nstep; k++) {
        const mf_critical *c = &s->steps[k].critical;
        if (c->kind == MF_CRITICAL_NONE) continue;
        crossings++;
        assert_int_equal(c->kind, MF_CRITICAL_BIFURCATION);
        assert_int_equal(c->switched, 1);
        mf_assert_close(c->load_factor, 1.0 / RATIO, 1e-3, "the bifurcation");
    }
    return crossings;
}

/* The 3D column switches at its bifurcation, stays on the stable buckled branch, ends planar and
 * on the planar model's answer (1e-6) and the elastica's (1e-6; 2e-5 for fem on 21 nodes, whose
 * own planar discretization error is 8e-6). Its last state's rotation about the chord is a
 * symmetry of the residual (a finite difference along it moves the residual by rounding only)
 * and the stability check counts it as neutral, not unstable. */
static void perfect_column_in_3d_should_buckle_onto_the_planar_elastica(void **state)
{
    (void)state;
    mf_elastica_pinned ref;
    assert_int_equal(mf_elastica_pinned_solve(RATIO, &ref), MF_OK);
    static const char *const methods[] = {"lrpim", "fem", "rpim"};
    static const int counts[] = {21, 81, 161};
    for (int im = 0; im < 3; im++)
        for (int ic = 0; ic < 3; ic++) {
            int rc, rc2;
            mf_solver *s = column(methods[im], counts[ic], 1, &rc);
            mf_solver *planar = column(methods[im], counts[ic], 0, &rc2);
            assert_int_equal(rc2, MF_OK);
            if (rc != MF_OK)
                print_message("%s %d: %s: %s\n", methods[im], counts[ic], s->failure.kind,
                              s->failure.reason);
            assert_int_equal(rc, MF_OK);
            for (int k = 0; k < s->nstep; k++)
                assert_int_equal(s->steps[k].stable, 1);
            assert_int_equal(switched_crossings(s), 1);
            double off, off2;
            double d = mid_span(s, &off), d2 = mid_span(planar, &off2);
            double tol = strcmp(methods[im], "fem") == 0 && counts[ic] == 21 ? 2e-5 : 1e-6;
            print_message("%-5s %3d nodes: mid-span %.10f (planar %.10f, elastica %.10f), "
                          "off its plane %.1e\n",
                          methods[im], counts[ic], d, d2, ref.deflection, off);
            mf_assert_close(d, d2, 1e-6, "mid-span against the planar model");
            mf_assert_close(d, ref.deflection, tol, "mid-span against the elastica");
            assert_true(off < 1e-9);
            /* The rotation about the chord: a symmetry of the residual, the neutral mode. */
            int n = s->p.lay.ndof;
            double *g = malloc(sizeof(double) * (size_t)n);
            assert_non_null(g);
            assert_int_equal(mf_chord_rotation(&s->p, s->U, g), 1);
            assert_true(mf_chord_gauge(&s->p, s->U) >= 0);
            /* J g by central differences of the residual, against the same for the lowest
             * mode the second variation has otherwise (the buckling amplitude's): a symmetry
             * leaves the residual unchanged to first order. */
            double *phi = malloc(sizeof(double) * (size_t)n);
            assert_non_null(phi);
            mf_stability other;
            assert_int_equal(mf_stability_mode(&s->p, s->U, &other, phi), MF_OK);
            double turned = directional_change(s, g), bent = directional_change(s, phi);
            print_message("      |J g| %.2e against |J phi| %.2e of the next mode\n", turned,
                          bent);
            assert_true(turned < 1e-6 * bent);
            free(phi);
            mf_stability st;
            assert_int_equal(mf_stability_check(&s->p, s->U, &st), MF_OK);
            print_message("      neutral %d (its eigenvalue %.2e), lowest otherwise %.6f\n",
                          st.neutral, st.neutral_value, st.lowest);
            assert_int_equal(st.neutral, 1);
            assert_int_equal(st.stable, 1);
            assert_true(fabs(st.neutral_value) < 1e-5);
            assert_true(st.lowest > 1e-3);
            free(g);
            mf_solver_free(planar);
            mf_solver_free(s);
        }
}

/* The 3D column with a mid-span load Q along (0, 1, 1)/√2 (a near symmetry for Q up to 1.4e-3),
 * run under analysis.control (NULL: the default, auto). */
static mf_solver *imperfect(double Q, const char *method, int nodes, const char *control, int *rc)
{
    char yaml[768];
    double q = Q / sqrt(2.0);
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], fixed: xyz}\n"
             "  end: {position: [1, 0, 0], fixed: yz, force: [%.17g, 0, 0]}\n"
             "point_loads: [{s: 0.5, force: [0, %.17g, %.17g]}]\n"
             "discretization: {method: %s, nodes: %d}\n"
             "%s%s%s",
             -RATIO * PI * PI, q, q, method, nodes, control ? "analysis: {control: " : "",
             control ? control : "", control ? "}\n" : "");
    return run_text(yaml, rc);
}

/* The imperfect column's run s (exit *rc) ends on the stable branch in the load's plane: every
 * step stable, the shape deflected along the load and off its plane by at most 1e-8 of the
 * deflection, the mid-span deflection and the end position against the planar shooting solution
 * ref to tol_mid and tol_end, the last state stable with the turn left out. */
static void assert_in_load_plane(mf_solver *s, int rc, const mf_column *ref, double tol_mid,
                                 double tol_end, const char *what)
{
    if (rc != MF_OK) print_message("%s: %s: %s\n", what, s->failure.kind, s->failure.reason);
    assert_int_equal(rc, MF_OK);
    double a[3], e[3];
    assert_int_equal(mf_chord_near(&s->p, s->U, a, e), 1);
    for (int k = 0; k < s->nstep; k++)
        assert_int_equal(s->steps[k].stable, 1);
    const mf_fields *f = &s->steps[s->nstep - 1].nodes;
    int mid = f->n / 2;
    assert_true(fabs(f->s[mid] - 0.5) < 1e-12);
    double y = f->y[mid], z = f->z[mid], d = hypot(y, z);
    double along = (y + z) / sqrt(2.0), across = fabs(y - z) / sqrt(2.0);
    print_message("%s: mid-span %.10f (shooting %.10f), end x %.10f (%.10f), off the load's "
                  "plane %.1e, %d steps, %d iterations\n",
                  what, d, ref->z_mid, f->x[f->n - 1], ref->x_end, across / d, s->nstep,
                  s->total_iterations);
    assert_true(along > 0.0);
    assert_true(across <= 1e-8 * d);
    mf_assert_close(d, ref->z_mid, tol_mid, "mid-span against shooting");
    mf_assert_close(f->x[f->n - 1], ref->x_end, tol_end, "end position against shooting");
    mf_stability st; /* the turn left out: the load's torque holds it */
    assert_int_equal(mf_stability_check(&s->p, s->U, &st), MF_OK);
    assert_int_equal(st.stable, 1);
    assert_int_equal(st.neutral, 1);
    assert_true(st.lowest > 1e-2);
}

/* The near symmetry (docs/stability.md "A near symmetry"): the 3D column with a mid-span load Q
 * along (0, 1, 1)/√2, Q = 1e-9, 1e-6 and 1e-3 (of EI/L²; 7e-11 ... 7e-5 of the load scale).
 * The rotation about the chord costs only the load's torque, 1e-10 of the bending stiffness at
 * Q = 1e-9: with Q = 1e-9 the tangent's pivot ratio fell to 1e-14 on the buckled branch and the
 * run ended diverged (lrpim on 21 and 81 nodes, the arc-length corrector at step 16), while at
 * every angle of the shape the torque is below the tolerance. Now every step is stable, the
 * buckled shape lies in the load's plane (its mid-span off it by 1e-8 of its deflection at
 * most), deflected along the load, and its mid-span deflection and end position match the
 * planar imperfect column's shooting solution (mf_column_solve, independent of the rod solver)
 * to 1e-6 and 2e-6 (fem on 21 nodes: 2e-5 and 1e-4, its discretization error), on 21, 81 and
 * 161 nodes (at 161 the rotation's computed eigenvalue is rounding, ±5e-5 μ_ref: the verdict
 * leaves it out because the load's torque holds the turn). */
static void imperfect_column_in_3d_should_buckle_in_its_load_plane(void **state)
{
    (void)state;
    static const double loads[] = {1e-9, 1e-6, 1e-3};
    static const char *const methods[] = {"lrpim", "fem", "rpim"};
    static const int counts[] = {21, 81, 161};
    for (int iq = 0; iq < 3; iq++) {
        double Q = loads[iq];
        mf_column ref;
        assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, RATIO * PI * PI, Q, 50, &ref), MF_OK);
        for (int im = 0; im < 3; im++)
            for (int ic = 0; ic < 3; ic++) {
                int rc;
                mf_solver *s = imperfect(Q, methods[im], counts[ic], NULL, &rc);
                int coarse = strcmp(methods[im], "fem") == 0 && counts[ic] == 21;
                char what[64];
                snprintf(what, sizeof what, "Q %.0e %-5s %3d nodes", Q, methods[im], counts[ic]);
                assert_in_load_plane(s, rc, &ref, coarse ? 2e-5 : 1e-6, coarse ? 1e-4 : 2e-6, what);
                mf_solver_free(s);
            }
    }
}

/* The same under analysis.control: arc_length (lrpim, 21 and 81 nodes, Q = 1e-9 and 1e-6). The
 * path turns from the all but straight rod to the buckled one within about Q^(2/3) of the load
 * (1e-6 at Q = 1e-9), far below the reach of the guard's cuts of the arc length: its point past
 * Pcr landed on the unstable, all but straight equilibrium, accepted as a crossing, and the run
 * ended there (exit 2, unstable_equilibrium). Now that point is switched back to the path as
 * load control's bifurcation is (one crossing, at Pcr/P = 2/3 to 1e-3, switched), the corrector
 * holds the near symmetry's gauge and settles each point in the load's plane, and the run ends
 * on the shooting solution (mid-span and end to 1e-6), every point stable. Under
 * control: load the steps stay where they land (plain load control, docs/stability.md): the
 * all but straight column, unstable, exit 2. */
static void imperfect_column_under_arc_length_should_buckle_in_its_load_plane(void **state)
{
    (void)state;
    static const double loads[] = {1e-9, 1e-6};
    static const int counts[] = {21, 81};
    for (int iq = 0; iq < 2; iq++) {
        mf_column ref;
        assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, RATIO * PI * PI, loads[iq], 50, &ref),
                         MF_OK);
        for (int ic = 0; ic < 2; ic++) {
            int rc;
            mf_solver *s = imperfect(loads[iq], "lrpim", counts[ic], "arc_length", &rc);
            char what[64];
            snprintf(what, sizeof what, "arc length, Q %.0e, %2d nodes", loads[iq], counts[ic]);
            assert_in_load_plane(s, rc, &ref, 1e-6, 1e-6, what);
            assert_int_equal(switched_crossings(s), 1);
            mf_solver_free(s);
        }
    }
    int rc;
    mf_solver *s = imperfect(1e-9, "lrpim", 21, "load", &rc);
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_string_equal(s->failure.kind, "unstable_equilibrium");
    assert_int_equal(s->steps[s->nstep - 1].stable, 0);
    mf_solver_free(s);
}

/* The near symmetry's other side: the column of Q = 1e-3 (81 nodes) in equilibrium deflected
 * against its load (the stable state under -Q, re-converged under +Q with the turn gauged: at
 * the turn of π the torque vanishes, an equilibrium). The load's torque now turns it away, so
 * the check does not leave the turn out: unstable, its eigenvalue about -Q d (-1e-5 μ_ref,
 * resolved), while the same state under -Q is stable with the turn left out. */
static mf_solver *column_q(double q, int *rc)
{
    char yaml[768];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends: {start: {position: [0, 0, 0], fixed: xyz}, end: {position: [1, 0, 0], fixed: "
             "yz, force: [%.17g, 0, 0]}}\n"
             "point_loads: [{s: 0.5, force: [0, %.17g, %.17g]}]\n"
             "discretization: {nodes: 81}\n",
             -RATIO * PI * PI, q, q);
    return run_text(yaml, rc);
}

static void column_against_its_load_should_be_unstable(void **state)
{
    (void)state;
    int rc, n;
    mf_solver *minus = column_q(-1e-3 / sqrt(2.0), &rc), *plus = column_q(1e-3 / sqrt(2.0), &rc);
    assert_int_equal(rc, MF_OK);
    n = plus->p.lay.ndof;
    assert_int_equal(minus->p.lay.ndof, n);
    memcpy(plus->U, minus->U, sizeof(double) * (size_t)n);
    mf_newton *w = plus->nw;
    char why[256];
    const char *kind = NULL;
    w->gauge = mf_chord_near_gauge(&plus->p, plus->U);
    assert_true(w->gauge >= 0);
    w->gauge_on = 1;
    for (int it = 1; it <= 20; it++) {
        assert_int_equal(mf_newton_evaluate(w, &plus->p, plus->U, 1.0, &w->J), MF_OK);
        if (w->norm <= 1e-10) break;
        assert_int_equal(mf_newton_iterate(w, &plus->p, plus->U, 1e-10, it, why, sizeof why, &kind),
                         MF_OK);
        if (w->n0 <= 1e-8) break; /* corrections at rounding */
    }
    w->gauge_on = 0;
    print_message("against the load: residual %.2e\n", w->norm);
    assert_true(w->norm <= 1e-8); /* the rounding floor, 7e-10 */
    const double *r = plus->U + plus->p.lay.vec_dof[2 * 40];
    assert_true(r[1] < -0.2 && r[2] < -0.2); /* against the load along (0, 1, 1) */
    mf_stability st;
    assert_int_equal(mf_stability_check(&plus->p, plus->U, &st), MF_OK);
    print_message("against the load: stable %d, neutral %d, lowest %.3e\n", st.stable, st.neutral,
                  st.lowest);
    assert_int_equal(st.stable, 0);
    assert_int_equal(st.neutral, 0);
    assert_true(st.lowest < -MF_STABILITY_TOL && st.lowest > -1e-3);
    assert_int_equal(mf_stability_check(&minus->p, minus->U, &st), MF_OK);
    assert_int_equal(st.stable, 1);
    assert_int_equal(st.neutral, 1);
    mf_solver_free(minus);
    mf_solver_free(plus);
}

/* No gauge without the symmetry: the imperfect 3D column (Q = 0.01 along (0, 1, 1)/√2 at
 * mid-span) and a 3D catenary (weight across its chord) have no rotation about the chord, their
 * checks no neutral mode; the straight column below Pcr lies on its chord (no rotation to fix). */
static void models_without_the_symmetry_should_not_be_gauged(void **state)
{
    (void)state;
    static const char *const yaml[] = {
        "rod: {length: 1, EI: 1, EA: .inf}\n"
        "ends: {start: {position: [0, 0, 0], fixed: xyz}, end: {position: [1, 0, 0], fixed: yz,"
        " force: [-14.804406601634037, 0, 0]}}\n"
        "point_loads: [{s: 0.5, force: [0, 0.0070710678118654752, 0.0070710678118654752]}]\n"
        "discretization: {nodes: 21}\n",
        "rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}\n"
        "ends: {start: {position: [0, 0, 0]}, end: {position: [60, 50, 10]}}\n"
        "discretization: {nodes: 21}\n",
        "rod: {length: 1, EI: 1, EA: .inf}\n"
        "ends: {start: {position: [0, 0, 0], fixed: xyz}, end: {position: [1, 0, 0], fixed: yz,"
        " force: [-4.934802200544679, 0, 0]}}\n"
        "point_loads: [{s: 0.3, force: [0, 1.0e-30, 0]}]\n"
        "discretization: {nodes: 21}\n",
    };
    for (int k = 0; k < 3; k++) {
        int rc;
        mf_solver *s = run_text(yaml[k], &rc);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(s->p.d, 3);
        double a[3], e[3];
        assert_int_equal(mf_chord_axis(&s->p, s->U, a, e), k == 2);
        assert_int_equal(mf_chord_near(&s->p, s->U, a, e), 0); /* Q = 0.01: 7e-4 of the scale */
        assert_int_equal(mf_chord_rotation(&s->p, s->U, NULL), 0);
        assert_int_equal(mf_chord_gauge(&s->p, s->U), -1);
        mf_stability st;
        assert_int_equal(mf_stability_check(&s->p, s->U, &st), MF_OK);
        assert_int_equal(st.neutral, 0);
        assert_int_equal(st.stable, 1);
        mf_solver_free(s);
    }
}

/* A cantilever (EI = 1, tip load 5) allowed 1 Newton iteration at the tolerance 1e-2: the
 * iteration meets the residual's tolerance, not the balance (1e-9 of the load scale), and Newton
 * ends precision_floor (the one quick way a model reaches that kind: a genuine rounding floor
 * takes hundreds of nodes, and there the residual usually stalls first). Its way points (held to
 * 1e-6) pass, each attempt at the step's end fails so: the step fails at the second, after one
 * cut-back for it. Before, the stepper went on halving, 17 cut-backs and 550 Newton iterations
 * for one recorded step, then failed in the next. */
static void precision_floor_should_not_be_cut_back_again(void **state)
{
    (void)state;
    int rc;
    mf_solver *s = run_text("rod: {length: 1, EI: 1, EA: 1.0e6}\n"
                            "ends: {start: {position: [0, 0, 0], tangent: [1, 0, 0]}, end: "
                            "{force: [0, 0, -5]}}\n"
                            "discretization: {nodes: 21}\n"
                            "analysis: {tolerance: 1.0e-2, max_iterations: 1}\n",
                            &rc);
    assert_int_equal(rc, MF_ENOCONVERGE);
    print_message("%s after %d Newton iterations: %s\n", s->failure.kind, s->total_iterations,
                  s->failure.reason);
    assert_string_equal(s->failure.kind, "precision_floor");
    assert_non_null(strstr(s->failure.reason, "not further"));
    assert_int_equal(s->nstep, 0);
    mf_solver_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(perfect_column_in_3d_should_buckle_onto_the_planar_elastica),
        cmocka_unit_test(imperfect_column_in_3d_should_buckle_in_its_load_plane),
        cmocka_unit_test(imperfect_column_under_arc_length_should_buckle_in_its_load_plane),
        cmocka_unit_test(column_against_its_load_should_be_unstable),
        cmocka_unit_test(models_without_the_symmetry_should_not_be_gauged),
        cmocka_unit_test(precision_floor_should_not_be_cut_back_again),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
