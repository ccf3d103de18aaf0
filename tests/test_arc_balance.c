/* Arc-length points balance flat (issue 11, "flat balance" under arc length): every recorded step
 * of an arc-length run of a rod with bending stiffness balances its reactions and applied loads
 * to 1e-9 of the load scale (src/solver/newton.c mf_newton_balance: the whole rod's net force
 * over the load scale) at 321 and 641 nodes, in metres, in millimetres and moved 1e6 from the
 * origin, and the three frames agree to 1e-9. Before the arc-length corrector carried the
 * state's low part (src/solver/newton_low.c), its points were held to the rounding floor
 * 16 eps n^3 only (9e-7 on 641 nodes), and the 3 mm rod below balanced to 1e-7 there. */
#include "support.h"

#include "solver/newton.h"
#include "solver/record.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

typedef struct {
    double shift; /* added to every x and z */
    double unit;  /* a metre in the model's length unit */
    const char *name;
} frame;

/* tests/test_balance.c's 3 mm rod (EI = 1e-3, EA = 1e4, clamped at the start, its end held at
 * (2.5, 0, 1) mm), then pushed at mid-span by a load raised from 0 to 300 N (of a load scale
 * of about EI/L^2 = 111 N) in a stage of 3 steps, on `nodes` nodes under arc_length, in frame f.
 * The end's offsets are those a position 1e6 out holds (as tests/test_invariance.c's), in every
 * frame alike, and the stage moves a force, so that the frames pose the same problem at every
 * stage parameter (a stage moving a held end 1e6 out would round its targets between the ends
 * of the stage by 6e-11 m, 2e-4 N through EA/L). */
static mf_solver *rod_in(const frame *f, int nodes)
{
    volatile double far = 1.0e6;
    double u = f->unit, o = f->shift, ex = ((far + 0.0025) - far) * u,
           ez = ((far + 0.001) - far) * u;
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: %.17g, EI: %.17g, EA: 1.0e4}\n"
             "ends: {start: {position: [%.17g, 0, %.17g], tangent: [1, 0, 0]}, "
             "end: {position: [%.17g, 0, %.17g]}}\n"
             "point_loads: [{s: %.17g, force: [0, 0, 0]}]\n"
             "discretization: {nodes: %d}\n"
             "analysis: {control: arc_length, steps: 1}\n"
             "stages: [{steps: 3, set: {point_loads.0.force: [0, 0, -300]}}]\n",
             0.003 * u, 1e-3 * u * u, o, o, o + ex, o + ez, 0.0015 * u, nodes);
    int rc;
    mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
    if (rc != MF_OK)
        fail_msg("%s, %d nodes: %s: %s", f->name, nodes, s->failure.kind, s->failure.reason);
    return s;
}

/* The worst balance of s's recorded steps (NaN if any is not known), *at its step. */
static double worst_balance(const mf_solver *s, int *at)
{
    double worst = 0.0;
    *at = -1;
    for (int k = 0; k < s->nstep; k++)
        if (!(s->steps[k].balance <= worst)) {
            worst = s->steps[k].balance;
            *at = k;
        }
    return worst;
}

/* Every step of the stage by arc length balances to 1e-9 at 321 and 641 nodes in each frame; the
 * same points (stage parameter to 1e-9), their reactions those of the metres frame to 1e-9 of
 * the load scale and their nodes to 1e-9 of L. Before the corrector carried the low part, the
 * points balanced to 1.2e-8 ... 2.7e-8 on 321 nodes and 7.7e-8 ... 1.0e-7 on 641 (m, mm, moved);
 * now 3.7e-11 ... 4.5e-11. */
static void arc_length_points_should_balance_flat_in_every_frame(void **state)
{
    (void)state;
    const frame frames[] = {{0.0, 1.0, "m"}, {0.0, 1000.0, "mm"}, {1.0e6, 1.0, "moved by 1e6"}};
    const int nodes[] = {321, 641};
    for (int i = 0; i < 2; i++) {
        mf_solver *home = NULL;
        for (int f = 0; f < 3; f++) {
            mf_solver *s = rod_in(&frames[f], nodes[i]);
            char what[96];
            snprintf(what, sizeof what, "3 mm rod by arc length in %s, %d nodes", frames[f].name,
                     nodes[i]);
            int arc = 0, at;
            for (int k = 0; k < s->nstep; k++)
                arc += s->steps[k].stage == 1;
            double worst = worst_balance(s, &at);
            print_message("%s: %d steps (%d in the arc-length stage), worst balance %.2g (step "
                          "%d), the last state's bound %.2g\n",
                          what, s->nstep, arc, worst, at, mf_newton_balance_tolerance(s));
            assert_true(arc >= 3);
            if (!(worst <= 1e-9)) fail_msg("%s: step %d balances to %.3g", what, at, worst);
            assert_true(mf_newton_balance_tolerance(s) == 1e-9);
            if (f == 0) {
                home = s;
                continue;
            }
            double u = frames[f].unit, o = frames[f].shift, F = home->p.load_scale;
            assert_int_equal(s->nstep, home->nstep);
            for (int k = 0; k < s->nstep; k++) {
                const mf_step *a = &home->steps[k], *b = &s->steps[k];
                mf_assert_close(b->stage_parameter, a->stage_parameter, 1e-9, "stage parameter");
                for (int e = 0; e < 2; e++)
                    for (int c = 0; c < 3; c++)
                        mf_assert_close(b->reaction[e][c], a->reaction[e][c], 1e-9 * F,
                                        "reaction against the metres frame's");
            }
            assert_int_equal(mf_record_complete(s), MF_OK);
            assert_int_equal(mf_record_complete(home), MF_OK);
            /* The nodes to 1e-9 L, or 1e6 out to the rounding of a position held there
             * (2 eps 1e6 = 4.4e-10 m: the recorded state is its high part). */
            double tol = 1e-9 * 0.003 + 2.0 * DBL_EPSILON * o / u;
            for (int k = 0; k < s->nstep; k++) {
                const mf_step *a = &home->steps[k], *b = &s->steps[k];
                assert_int_equal(a->nodes.n, b->nodes.n);
                for (int j = 0; j < a->nodes.n; j++) {
                    mf_assert_close((b->nodes.x[j] - o) / u, a->nodes.x[j], tol, "node x");
                    mf_assert_close((b->nodes.z[j] - o) / u, a->nodes.z[j], tol, "node z");
                }
            }
            mf_solver_free(s);
        }
        mf_solver_free(home);
    }
}

/* examples/snap_through.yaml's column (L = EI = 1, EA = .inf, pinned under 1.5 Pcr, buckled to
 * +z by 0.1 at mid-span) on 321 nodes, pushed back through its limit load by arc length in a
 * stage of 3 steps: every recorded step, over the fold and through the unstable part to the far
 * branch, balances to 1e-9; the path passes two limit points and records the snap-through, and
 * ends stable on τ = 1. This column met the bound before as well (on the example's 10 steps
 * 5.5e-11, its points accepted at the residual's floor, up to 5.4e-9 over a tolerance of
 * 1e-10; now 4.3e-13, each point's residual within the tolerance). */
static void snap_through_by_arc_length_should_balance_flat(void **state)
{
    (void)state;
    const double PI = 3.14159265358979323846;
    char yaml[1024];
    mf_test_pinned_column(yaml, sizeof yaml, 1.5 * PI * PI, 0.1,
                          "discretization: {nodes: 321}\n"
                          "analysis: {control: arc_length, steps: 4}\n"
                          "stages: [{steps: 3, set: {point_loads.0.force: [0, 0, -12.3273137]}}]\n");
    int rc, at, limits = 0, snaps = 0;
    mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
    assert_int_equal(rc, MF_OK);
    double worst = worst_balance(s, &at), residual = 0.0;
    for (int k = 0; k < s->nstep; k++) {
        limits += s->steps[k].critical.kind == MF_CRITICAL_LIMIT_POINT;
        snaps += s->steps[k].snap.present;
        residual = fmax(residual, s->steps[k].residual);
    }
    print_message("snap-through by arc length, 321 nodes: %d steps, %d limit points, worst "
                  "balance %.2g (step %d), worst residual %.2g\n",
                  s->nstep, limits, worst, at, residual);
    if (!(worst <= 1e-9)) fail_msg("snap-through: step %d balances to %.3g", at, worst);
    assert_int_equal(limits, 2);
    assert_int_equal(snaps, 1);
    const mf_step *last = &s->steps[s->nstep - 1];
    assert_true(last->stage == 1 && last->stage_parameter == 1.0);
    assert_int_equal(mf_record_stable(s, s->nstep - 1), 1);
    mf_solver_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(arc_length_points_should_balance_flat_in_every_frame),
        cmocka_unit_test(snap_through_by_arc_length_should_balance_flat),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
