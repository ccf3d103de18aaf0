/* Issue 11's acceptance audit (docs/issue11-audit.md): the behaviours the issue names that no
 * other test asserted, each against a reference of its own.
 *
 * - the perfectly straight pinned column at 2.541 Pcr on 641 nodes, lrpim, fem and rpim, planar
 *   and 3D (the "from about 280 nodes up ... stable"; tests/test_stability.c goes to 321
 *   for fem and rpim, planar only): unstable, its lowest eigenvalue the continuum's
 *   (EI (π/L)⁴ − P (π/L)²) / μ_ref = (1 − r) / (1 + r), r = P/Pcr, and 1 negative (2 in 3D);
 * - a cable laid straight on the seabed, pushed at its sliding end past its lateral Euler load
 *   (about 21 N against 200 N), on 121 and 801 nodes: unstable with the continuum's count of
 *   negative lateral modes (k² Pcr < P: k = 1, 2, 3) and lowest eigenvalue
 *   min_k (k⁴ − r k²) / (1 + r);
 * - the flagpole with a tip load of 1e-3 under 20 load steps (the issue: "with 10 or 20 steps";
 *   tests/test_branch.c has 10): every step stable, the tip on the side of the load, against
 *   the shooting solution of src/analytic/beam_column.c;
 * - a 12 m spool (EI = 2e7) clamped at both ends, at (5e5, 0, −1500) and at the origin, on 41,
 *   81 and 161 nodes: solved at both places with the same reactions, and the reactions balance
 *   the weight, each to 1e-9 of the load scale;
 * - fem on 81 nodes (the 21 N of imbalance on 44.6 N): reactions + loads to 1e-9;
 * - the slack catenary (chord 33 of L = 100) started straight: whatever the run does it is not
 *   exit 0 on an unstable line (the T = −6.7 MN, exit 0): either it ends stable on the
 *   hanging catenary (the same reactions as from the catenary start) or it reports
 *   unstable_equilibrium with the last step flagged. */
#include "support.h"

#include "analytic/beam_column.h"
#include "solver/record.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Solves the model as the command line does (no allow_unstable unless the model says so);
 * every recorded step's stability computed. */
static mf_solver *run(const char *yaml, int nset, const char *const *sets, int *rc)
{
    mf_solver *s = mf_test_run(yaml, nset, sets, rc);
    assert_int_equal(mf_record_complete(s), MF_OK);
    return s;
}

static const mf_step *last(const mf_solver *s)
{
    assert_true(s->nstep > 0);
    return &s->steps[s->nstep - 1];
}

/* How far the two end reactions R and the downward load W are from balance: the largest
 * component of |R[0] + R[1] - W e_z|, over scale. */
static double imbalance(const double R[2][3], double W, double scale)
{
    double worst = 0.0;
    for (int c = 0; c < 3; c++)
        worst = fmax(worst, fabs(R[0][c] + R[1][c] - (c == 2 ? W : 0.0)) / scale);
    return worst;
}

/* ---- the straight column past Pcr at 641 nodes, every method, planar and 3D --------------- */

static void straight_column_at_2_541_pcr_should_be_unstable_on_641_nodes(void **state)
{
    (void)state;
    static const char *methods[] = {"lrpim", "fem", "rpim"};
    const double r = 2.541, want = (1.0 - r) / (1.0 + r);
    for (int k = 0; k < 3; k++)
        for (int spatial = 0; spatial < 2; spatial++) {
            char yaml[1024];
            snprintf(yaml, sizeof yaml,
                     "rod: {length: 1, EI: 1, EA: .inf}\n"
                     "ends:\n"
                     "  start: {position: [0, 0, 0], fixed: xyz}\n"
                     "  end: {position: [1, 0, 0], fixed: %s, force: [%.17g, 0, 0]}\n"
                     "%s"
                     "discretization: {method: %s, nodes: 641}\n"
                     "analysis: {steps: 1, control: load}\n",
                     spatial ? "yz" : "z", -r * PI * PI,
                     spatial ? "point_loads: [{s: 0.3, force: [0, 1.0e-30, 0]}]\n" : "",
                     methods[k]);
            int rc;
            mf_solver *s = run(yaml, 0, NULL, &rc);
            const mf_step *st = last(s);
            print_message("%s %s, 641 nodes, 2.541 Pcr: rc %d, lowest %.8f (continuum %.8f), "
                          "%d negative\n",
                          methods[k], spatial ? "3D" : "planar", rc, st->lowest, want,
                          st->negative);
            assert_int_equal(s->p.d, spatial ? 3 : 2);
            assert_int_equal(rc, MF_ENOCONVERGE);
            assert_non_null(s->failure.kind);
            assert_string_equal(s->failure.kind, "unstable_equilibrium");
            assert_int_equal(st->stable, 0);
            assert_int_equal(st->negative, spatial ? 2 : 1);
            mf_assert_close(st->lowest, want, 1e-4, "lowest eigenvalue / mu_ref");
            mf_solver_free(s);
        }
}

/* ---- a laid cable pushed past its lateral Euler load, 121 and 801 nodes ------------------- */

static void laid_cable_pushed_should_be_unstable_at_121_and_801_nodes(void **state)
{
    (void)state;
    const double L = 100.0, EI = 2.13e4, P = 200.0;
    const char *yaml = "rod: {length: 100, EI: 2.13e4, EA: 1.0e8, weight: 500}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, -50], fixed: xyz}\n"
                       "  end: {position: [100, 0, -50], fixed: yz, force: [-200, 0, 0]}\n"
                       "point_loads: [{s: 50, force: [0, 1.0e-30, 0]}]\n"
                       "seabed: {z: -50, stiffness: 1.0e6}\n"
                       "analysis: {control: load}\n";
    /* Laterally nothing but bending and the compression: the pinned beam's modes sin(kπs/L). */
    double ratio = P * L * L / (EI * PI * PI), want = INFINITY;
    int count = 0;
    for (int k = 1; k < 10; k++) {
        double mu = (pow(k, 4) - ratio * k * k) / (1.0 + ratio);
        want = fmin(want, mu);
        count += mu < 0.0;
    }
    static const char *nodes[] = {"discretization.nodes=121", "discretization.nodes=801"};
    for (int i = 0; i < 2; i++) {
        int rc;
        mf_solver *s = run(yaml, 1, nodes + i, &rc);
        const mf_step *st = last(s);
        print_message("laid cable pushed, %s: lowest %.5f (continuum %.5f), %d negative (%d)\n",
                      nodes[i], st->lowest, want, st->negative, count);
        assert_int_equal(rc, MF_ENOCONVERGE);
        assert_string_equal(s->failure.kind, "unstable_equilibrium");
        assert_int_equal(st->stable, 0);
        assert_int_equal(st->negative, count);
        /* μ_ref takes its tension from the largest |λ| at the quadrature points (0.3 % above P
         * at 801 nodes). */
        mf_assert_rel(st->lowest, want, 5e-3, 1.0, "lowest eigenvalue / mu_ref");
        mf_solver_free(s);
    }
}

/* ---- the flagpole under 20 load steps ---------------------------------------------------- */

static const char FLAGPOLE_20[] = "rod: {length: 1, EI: 1, EA: .inf}\n"
                                  "ends: {start: {position: [0, 0, 0], tangent: [1, 0, 0]}}\n"
                                  "discretization: {nodes: 41}\nanalysis: {steps: 20}\n";

static void flagpole_under_20_steps_should_stay_on_its_stable_branch(void **state)
{
    (void)state;
    static const double ratios[] = {1.2, 1.5, 2.541};
    const double Q = 1e-3;
    for (int i = 0; i < 3; i++) {
        double P = ratios[i] * 0.25 * PI * PI;
        mf_column ref;
        assert_int_equal(mf_column_solve(MF_COLUMN_FLAGPOLE, P, Q, 50, &ref), MF_OK);
        /* The clamp along +x at the origin, the free tip loaded by (-P, 0, Q). */
        char force[128];
        snprintf(force, sizeof force, "ends.end.force=[%.17g, 0, %.17g]", -P, Q);
        const char *sets[] = {force};
        int rc;
        mf_solver *s = run(FLAGPOLE_20, 1, sets, &rc);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(s->nstep, 20);
        for (int k = 0; k < s->nstep; k++) {
            assert_int_equal(s->steps[k].stable, 1);
            assert_true(s->steps[k].nodes.z[40] > 0.0);
        }
        double z = last(s)->nodes.z[40];
        print_message("flagpole, 20 steps, %.3f Pcr: tip %.9f, shooting %.9f (%.2e)\n", ratios[i],
                      z, ref.z_end, z - ref.z_end);
        mf_assert_close(z, ref.z_end, 1e-6, "flagpole's tip deflection");
        mf_solver_free(s);
    }
}

/* ---- the spool far from the origin ------------------------------------------------------- */

static void spool_far_from_the_origin_should_match_the_one_at_it(void **state)
{
    (void)state;
    static const char *where[2][2] = {
        {"ends.start.position=[0, 0, 0]", "ends.end.position=[11, 0, 3]"},
        {"ends.start.position=[500000, 0, -1500]", "ends.end.position=[500011, 0, -1497]"},
    };
    const char *yaml = "rod: {length: 12, EI: 2.0e7, EA: 1.0e10, weight: 1500}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                       "  end: {position: [11, 0, 3], tangent: [1, 0, 0]}\n";
    static const int nodes[] = {41, 81, 161};
    for (int i = 0; i < 3; i++) {
        double R[2][2][3];
        for (int w = 0; w < 2; w++) {
            char n[48];
            snprintf(n, sizeof n, "discretization.nodes=%d", nodes[i]);
            const char *sets[3] = {where[w][0], where[w][1], n};
            int rc;
            mf_solver *s = run(yaml, 3, sets, &rc);
            assert_int_equal(rc, MF_OK);
            const mf_step *st = last(s);
            assert_int_equal(st->stable, 1);
            memcpy(R[w], st->reaction, sizeof R[w]);
            mf_solver_free(s);
        }
        double scale = 0.0, moved = 0.0, worst = 0.0;
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                scale = fmax(scale, fabs(R[0][e][c]));
        for (int w = 0; w < 2; w++)
            worst = fmax(worst, imbalance((const double(*)[3])R[w], 1500.0 * 12.0, scale));
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                moved = fmax(moved, fabs(R[1][e][c] - R[0][e][c]) / scale);
        print_message("spool, %d nodes: reactions moved by %.2e, imbalance %.2e of %.4g N\n",
                      nodes[i], moved, worst, scale);
        mf_assert_close(moved, 0.0, 1e-9, "reactions far from the origin against at it");
        mf_assert_close(worst, 0.0, 1e-9, "reactions + weight");
    }
}

/* ---- fem on 81 nodes: the reactions carry the loads -------------------------------------- */

/* The "fem on 81 nodes leaves 21 N of imbalance on 44.6 N of load" (its model not given):
 * a light line with bending stiffness and a point load, 44.6 N in all, and a hanging riser
 * clamped vertically at its hang-off; Σ reactions + Σ loads = 0 to 1e-9 of the load. */
static void fem_on_81_nodes_should_balance_its_loads(void **state)
{
    (void)state;
    static const struct {
        const char *yaml;
        double load; /* the total downward load */
    } cases[] = {
        {"rod: {length: 100, EI: 10, EA: 1.0e7, weight: 0.346}\n"
         "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 10]}}\n"
         "point_loads: [{s: 30, force: [0, 0, -10]}]\n"
         "discretization: {method: fem, nodes: 81}\n",
         0.346 * 100 + 10},
        {"rod: {length: 50, EI: 1000, EA: 1.0e8, weight: 0.892}\n"
         "ends: {start: {position: [0, 0, 0], tangent: [0, 0, -1]}, end: {position: [30, 0, "
         "-40]}}\n"
         "discretization: {method: fem, nodes: 81}\n",
         0.892 * 50},
    };
    for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
        int rc;
        mf_solver *s = run(cases[k].yaml, 0, NULL, &rc);
        assert_int_equal(rc, MF_OK);
        const mf_step *st = last(s);
        double worst = imbalance(st->reaction, cases[k].load, cases[k].load);
        print_message("fem, 81 nodes, case %zu: imbalance %.2e of %.4g N\n", k, worst,
                      cases[k].load);
        mf_assert_close(worst, 0.0, 1e-9, "fem: reactions + loads");
        mf_solver_free(s);
    }
}

/* ---- the slack catenary started straight, chord 33 --------------------------------------- */

static void slack_catenary_started_straight_should_not_end_compressed_with_exit_0(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [33, 0, 0]}}\n"
                       "discretization: {nodes: 41}\n";
    const char *straight[] = {"analysis.initial=straight"},
               *catenary[] = {"analysis.initial=catenary"};
    int rc, rc_ref;
    mf_solver *ref = run(yaml, 1, catenary, &rc_ref);
    assert_int_equal(rc_ref, MF_OK);
    assert_int_equal(last(ref)->stable, 1);
    mf_solver *s = run(yaml, 1, straight, &rc);
    const mf_step *st = last(s);
    print_message("slack catenary, chord 33, started straight: rc %d, stable %d, start reaction x "
                  "%.6g (hanging %.6g)\n",
                  rc, st->stable, st->reaction[0][0], last(ref)->reaction[0][0]);
    if (rc == MF_OK) {
        assert_int_equal(st->stable, 1);
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                mf_assert_close(st->reaction[e][c], last(ref)->reaction[e][c], 1e-8 * 5000.0,
                                "the hanging catenary's reactions");
    } else {
        assert_int_equal(rc, MF_ENOCONVERGE);
        assert_string_equal(s->failure.kind, "unstable_equilibrium");
        assert_int_equal(st->stable, 0);
    }
    mf_solver_free(s);
    mf_solver_free(ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(straight_column_at_2_541_pcr_should_be_unstable_on_641_nodes),
        cmocka_unit_test(laid_cable_pushed_should_be_unstable_at_121_and_801_nodes),
        cmocka_unit_test(flagpole_under_20_steps_should_stay_on_its_stable_branch),
        cmocka_unit_test(spool_far_from_the_origin_should_match_the_one_at_it),
        cmocka_unit_test(fem_on_81_nodes_should_balance_its_loads),
        cmocka_unit_test(slack_catenary_started_straight_should_not_end_compressed_with_exit_0),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
