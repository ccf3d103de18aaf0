/* Newton's cost on the issue-14 laid line (issue 14, item 4; docs/accuracy.md "Touchdowns"):
 * L = 150, w = 100 N/m, EA = 1e7, anchor on the seabed at the origin, fairlead at (120, 0, 50),
 * on even nodes, the seabed's stiffness k from 1e5 to 1e9, the default 10 load steps and then a
 * stage moving the fairlead 10 m out to (130, 0, 50) in 10 steps. Each step starts from the laid
 * line's predictor (seabed_start.c: the last converged state moved by the change of the analytic
 * laid start) and must take at most 8 Newton iterations, without a cut-back; the answer, at the
 * end of the static steps and of the stage, against mfrod's closed-form laid catenary
 * (src/analytic, to a fairlead w/k higher: the resting part sinks w/k), within what the node
 * count resolves. The full table (the stage at every node count, about 100 s) runs with the argument
 * "slow"; the plain run has the static steps everywhere and the stage at 41 nodes on the stiff bed. */
#include "support.h"

#include "analytic/analytic.h"
#include "solver/initial.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int slow_run; /* the argument "slow": the stage at every node count */

static const int node_counts[] = {41, 81, 121, 161, 321, 641};
#define NCOUNTS 6
static const double stiffnesses[] = {1e5, 1e7, 1e9};
#define NSTIFF 3

/* The laid line on n even nodes at seabed stiffness k and bending stiffness EI, solved: the
 * default 10 load steps, and with `stage` the fairlead moved to (130, 0, 50) in 10 more. */
static mf_solver *laid_line(int n, double k, double EI, int stage)
{
    char yaml[768];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 150, EI: %g, EA: 1.0e7, weight: 100}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: {nodes: %d}\n%s",
             EI, k, n,
             stage ? "stages:\n  - {steps: 10, set: {ends.end.position: [130, 0, 50]}}\n" : "");
    /* The steps alone: what a record computes when read (fields, stability, error estimates)
     * is not what is measured here, and takes most of a full run's time. */
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    if (mf_solver_steps(s, &err) != MF_OK) print_error("steps: %s\n", s->failure.reason);
    assert_true(s->converged);
    return s;
}

/* The most Newton iterations a step of s took, and its cut-backs in all. */
static int worst_step(const mf_solver *s, int *cutbacks)
{
    int worst = 0;
    *cutbacks = 0;
    for (int j = 0; j < s->nstep; j++) {
        if (s->steps[j].iterations > worst) worst = s->steps[j].iterations;
        *cutbacks += s->steps[j].cutbacks;
    }
    return worst;
}

/* The fairlead's reaction in recorded step j against the laid catenary to (X, 50 + w/k): the
 * horizontal and the vertical force, relative to the fairlead tension. */
static double fairlead_error(const mf_solver *s, int j, double X, double k)
{
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, X, 50 + 100 / k, &ref), 0);
    const double *r = s->steps[j].reaction[1];
    double T = hypot(ref.H, ref.VF);
    return fmax(fabs(r[0] - ref.H), fabs(r[2] - ref.VF)) / T;
}

/* What the node count resolves of the fairlead's force, the larger of its horizontal and
 * vertical error over the tension (measured, static and staged: at k = 1e7 and 1e9 2.4e-5 ...
 * 5.8e-5 on 41 and 81 nodes, 6.3e-6 on 121 and 161, 2.5e-7 from 321 on; at k = 1e5 the
 * reference itself is off by the soft bed's rounded touchdown: 6.7e-5 on 41 nodes, then 2.4e-6
 * ... 1.8e-5). */
static double resolved(int n, double k)
{
    double tol = n <= 81 ? 8e-5 : n <= 161 ? 1e-5 : 1e-6;
    return k < 1e6 ? fmax(tol, 3e-5) : tol;
}

/* The cable's table, the static steps alone or with the stage (the stage at 41 nodes and
 * k = 1e9 only unless slow_run): every step at most 8 iterations, no cut-back, and the fairlead's force. */
static void cable_steps_should_take_at_most_8_iterations(int stage)
{
    for (int ik = 0; ik < NSTIFF; ik++)
        for (int i = 0; i < NCOUNTS; i++) {
            double k = stiffnesses[ik];
            if (stage && !slow_run && (node_counts[i] > 41 || k < 1e9)) continue;
            mf_solver *s = laid_line(node_counts[i], k, 0.0, stage);
            int cut, worst = worst_step(s, &cut);
            double err = fairlead_error(s, s->nstep - 1, stage ? 130 : 120, k);
            print_message("k = %.0e, %3d nodes%s: %2d Newton iterations, at most %d a step, %d "
                          "cut-backs; fairlead force within %.2e of the laid catenary\n",
                          k, node_counts[i], stage ? ", staged" : "", s->total_iterations, worst,
                          cut, err);
            assert_int_equal(s->nstep, stage ? 20 : 10);
            assert_true(worst <= 8);
            assert_int_equal(cut, 0);
            assert_true(err <= resolved(node_counts[i], k));
            mf_solver_free(s);
        }
}

/* The static steps (the default 10 load steps) on every node count and stiffness, EI = 0: at
 * most 8 Newton iterations a step (measured 2 ... 5; before the predictor the steps after the
 * first took up to 10 at some node counts), no cut-back, and the full-load answer. */
static void static_steps_should_take_at_most_8_iterations(void **state)
{
    (void)state;
    cable_steps_should_take_at_most_8_iterations(0);
}

/* The stage moving the fairlead 10 m out, EI = 0: every step at most 8 Newton iterations
 * (measured 2 or 3; before the predictor 5 ... 11 at k = 1e5 and 7 ... 52 at k = 1e7 and 1e9,
 * where each step after the first Newton failure ran the stiffness continuation), and the
 * staged answer the laid catenary to (130, 50): without friction the state has no memory. */
static void stage_moving_the_fairlead_should_take_at_most_8_iterations(void **state)
{
    (void)state;
    cable_steps_should_take_at_most_8_iterations(1);
}

/* The rod with bending stiffness (EI = 1e4) on the same table: every step at most 8 Newton
 * iterations, the first static one (a tenth of the weight, where the bending length is 7.7 m)
 * included. Measured: at k = 1e7 and 1e9 the first step 2, the later ones 2 or 3, from the laid
 * rod's start (seabed_rod.c, tests/test_seabed_rod.c); before it, from the cable's laid start
 * with its bending layer, the first step took 10 ... 19 at k = 1e7 and 15 ... 58 at 1e9, the
 * later static ones up to 11 and 23. On the soft bed (k = 1e5) 4 to 6 (before: 7 or 8 the
 * first, and 10 ... 13 without the layer). The answer against the finest node count's (641),
 * within what the coarse ones resolve (measured 1.1e-4 at 41 nodes, at most 1.6e-5 from 81 on). */
static void bending_rod_steps_should_take_at_most_8_iterations(void **state)
{
    (void)state;
    for (int ik = 0; ik < NSTIFF; ik++) {
        double k = stiffnesses[ik], Tref = NAN;
        for (int i = NCOUNTS - 1; i >= 0; i--) {
            mf_solver *s = laid_line(node_counts[i], k, 1e4, 1);
            assert_int_equal(s->nstep, 20);
            int first = s->steps[0].iterations, later = 0, staged = 0, cut = 0;
            for (int j = 0; j < s->nstep; j++) {
                int it = s->steps[j].iterations;
                cut += s->steps[j].cutbacks;
                if (j > 0 && j < 10 && it > later) later = it;
                if (j >= 10 && it > staged) staged = it;
            }
            const double *r = s->steps[s->nstep - 1].reaction[1];
            double T = hypot(r[0], r[2]);
            if (i == NCOUNTS - 1) Tref = T;
            double err = fabs(T / Tref - 1);
            print_message("k = %.0e, %3d nodes, EI = 1e4: the first step %2d Newton iterations, "
                          "the later static ones at most %2d, the stage's %d; %d cut-backs; "
                          "fairlead tension %.4f (641 nodes: %.4f, %.1e)\n",
                          k, node_counts[i], first, later, staged, cut, T, Tref, err);
            assert_true(staged <= 8);
            assert_true(first <= 8);
            assert_true(later <= 8);
            assert_int_equal(cut, 0);
            assert_true(err <= (node_counts[i] <= 41 ? 2e-4 : 4e-5));
            mf_solver_free(s);
        }
    }
}

/* The layer's start on its own (seabed_profile.c): with EI = 0 none; with bending, the rod
 * lifts off lambda = sqrt(EI/H) before the raised cable's vertex, where its height, slope and
 * curvature are the bed's (0, 0, 0), and a few lambda past it the layer's part has decayed to the
 * raise h: the cable's parabola from a bed h higher. */
static void bending_layer_should_meet_the_bed_and_fade_into_the_raised_catenary(void **state)
{
    (void)state;
    mf_catenary_laid cable, rod;
    mf_bending_layer bl;
    assert_int_equal(mf_initial_laid_bending(150, 100, 1e7, 0.0, 120, 50, &cable, &bl), 0);
    assert_true(bl.lambda == 0.0 && bl.h == 0.0);
    assert_int_equal(mf_initial_laid_bending(150, 10, 1e7, 1e4, 120, 50, &rod, &bl), 0);
    mf_catenary_laid plain;
    assert_int_equal(mf_catenary_laid_solve(150, 10, 1e7, 120, 50, &plain), 0);
    /* The raise from the cable's H, the layer's length from the raised bed's. */
    mf_assert_rel(bl.h, 10 * 1e4 / (2 * plain.H * plain.H), 1e-12, 0, "h = w EI / (2 H^2)");
    mf_assert_rel(bl.kappa, 10 / rod.H, 1e-12, 0, "the raised cable's curvature w / H");
    mf_assert_rel(bl.lambda, sqrt(1e4 * rod.H) / plain.H, 1e-12, 0, "lambda^2 = 2 h / kappa");
    assert_true(rod.H < plain.H && rod.LB > plain.LB);
    double s0 = bl.LB - bl.lambda, dz, dz1, dzp, dz1p, d = 1e-4;
    /* Before the lift-off nothing; at it height and slope 0 (the cable's own is 0 there). */
    mf_initial_bending_layer_at(&bl, s0 - 1.0, &dz, &dz1);
    assert_true(dz == 0.0 && dz1 == 0.0);
    mf_initial_bending_layer_at(&bl, s0 + 1e-9, &dz, &dz1);
    mf_assert_close(dz, 0.0, 1e-9, "height at the lift-off");
    mf_assert_close(dz1, 0.0, 1e-9, "slope at the lift-off");
    /* Curvature 0 at the lift-off, by differences of the slope. */
    mf_initial_bending_layer_at(&bl, s0 + d, &dzp, &dz1p);
    mf_assert_close(dz1p / d, 0.0, 1e-3 * bl.kappa, "curvature at the lift-off");
    /* The slope is the height's derivative (central differences, before and past the vertex,
     * s0 + lambda, where the layer's curvature jumps by the cable's: their sum is smooth). */
    for (int i = 0; i < 6; i++) {
        double sa = s0 + (0.5 * i + 0.25) * bl.lambda, zm, zp, sl, ignore;
        mf_initial_bending_layer_at(&bl, sa - d, &zm, &ignore);
        mf_initial_bending_layer_at(&bl, sa + d, &zp, &ignore);
        mf_initial_bending_layer_at(&bl, sa, &dz, &sl);
        mf_assert_close(sl, (zp - zm) / (2 * d), 1e-6, "the layer's slope");
    }
    /* Twenty lambda on, the raise alone (the layer's part 2 h e^-20). */
    mf_initial_bending_layer_at(&bl, s0 + 20 * bl.lambda, &dz, &dz1);
    mf_assert_close(dz, bl.h, 1e-8 * bl.h, "far from the lift-off: the raise");
}

/* mf_solver_reset forgets the predictor's last touchdown profile (solver.h's seabed_pattern):
 * after it the same static steps (121 nodes, k = 1e9, where the predictor solves a profile at
 * every step) take the same iterations to the same reactions as the first run. */
static void reset_should_forget_the_last_touchdown_profile(void **state)
{
    (void)state;
    mf_solver *s = laid_line(121, 1e9, 0.0, 0);
    int its[10];
    double H[10];
    assert_int_equal(s->nstep, 10);
    assert_true(s->seabed_pattern.n > 0);
    for (int j = 0; j < 10; j++) {
        its[j] = s->steps[j].iterations;
        H[j] = s->steps[j].reaction[1][0];
    }
    assert_int_equal(mf_solver_reset(s), MF_OK);
    assert_int_equal(s->seabed_pattern.n, 0);
    mf_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(mf_solver_steps(s, &err), MF_OK);
    assert_int_equal(s->nstep, 10);
    for (int j = 0; j < 10; j++) {
        assert_int_equal(s->steps[j].iterations, its[j]);
        mf_assert_rel(s->steps[j].reaction[1][0], H[j], 1e-12, 0, "the fairlead's H again");
    }
    mf_solver_free(s);
}

/* Where the touchdown stays still (the static steps move it 8.5 mm: 0.23 % of the interval on
 * 41 nodes) the predictor starts from the converged state and solves no touchdown profile
 * (seabed_start.c: the profile's continuation cost more than the solve there), and the later
 * steps take at most 3 iterations (measured 3); on 121 nodes (0.68 %) it solves the profile. */
static void predictor_should_skip_the_profile_where_the_touchdown_stays_still(void **state)
{
    (void)state;
    mf_solver *s = laid_line(41, 1e9, 0.0, 0);
    int cut, worst = worst_step(s, &cut);
    assert_int_equal(s->seabed_pattern.n, 0);
    assert_true(worst <= 3);
    mf_solver_free(s);
    s = laid_line(121, 1e9, 0.0, 0);
    assert_true(s->seabed_pattern.n > 0);
    mf_solver_free(s);
}

int main(int argc, char **argv)
{
    slow_run = argc > 1 && !strcmp(argv[1], "slow");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bending_layer_should_meet_the_bed_and_fade_into_the_raised_catenary),
        cmocka_unit_test(static_steps_should_take_at_most_8_iterations),
        cmocka_unit_test(stage_moving_the_fairlead_should_take_at_most_8_iterations),
        cmocka_unit_test(bending_rod_steps_should_take_at_most_8_iterations),
        cmocka_unit_test(reset_should_forget_the_last_touchdown_profile),
        cmocka_unit_test(predictor_should_skip_the_profile_where_the_touchdown_stays_still),
    };
    /* MF_TEST_FILTER=static* runs only the tests matching it. */
    if (getenv("MF_TEST_FILTER")) cmocka_set_test_filter(getenv("MF_TEST_FILTER"));
    return cmocka_run_group_tests(tests, NULL, NULL);
}
