/* A system's static stage by arc length (src/solver/system_arc.c, docs/systems.md "Arc length")
 * against the closed form of a von Mises truss: two rods (EI 1e5, EA 1e6, no weight) pinned at
 * anchors (-10, 0, 0) and (10, 0, 0) and at a free apex that starts unstressed at height 1,
 * pushed down by a dead load F. The rods stay straight (their Euler load, about 9800 N, is far
 * above their thrust), so the apex at height z balances
 *   F(z) = -2 EA (l/L - 1) z / l,   l = sqrt(100 + z^2),  L = sqrt(101),
 * which rises to a limit F* = 381.087 N at z* = 0.5764, falls to -F* at -z* and rises again: a
 * snap-through. Load control stops at the limit; arc length follows the whole path to the
 * inverted equilibrium of F = 1000 N, below the anchors; auto takes load control to the limit
 * and arc length from there, and marks the snap-through. */
#include "support.h"

#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double EA = 1e6, F_END = 1000.0;

static double truss_force(double z)
{
    double l = sqrt(100.0 + z * z), L = sqrt(101.0);
    return -2.0 * EA * (l / L - 1.0) * z / l;
}

static void truss_yaml(char *buf, size_t n, const char *control)
{
    snprintf(buf, n,
             "points:\n"
             "  left: {position: [-10, 0, 0], fixed: xyz}\n"
             "  right: {position: [10, 0, 0], fixed: xyz}\n"
             "  apex: {position: [0, 0, 1], fixed: y, force: [0, 0, %g]}\n"
             "lines:\n"
             "  - name: a\n"
             "    rod: {length: %.17g, EI: 1.0e5, EA: %g, weight: 0}\n"
             "    ends: {start: {point: left}, end: {point: apex}}\n"
             "  - name: b\n"
             "    rod: {length: %.17g, EI: 1.0e5, EA: %g, weight: 0}\n"
             "    ends: {start: {point: right}, end: {point: apex}}\n"
             "analysis: {control: %s}\n",
             -F_END, sqrt(101.0), EA, sqrt(101.0), EA, control);
}

/* The truss under `control`, run; its exit code in *rc. */
static mf_system *run_truss(const char *control, int *rc)
{
    char yaml[2048];
    truss_yaml(yaml, sizeof yaml, control);
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    assert_non_null(y);
    *rc = mf_system_run(y, &err);
    mf_model_free(m);
    return y;
}

/* The whole path of y against the closed form: every step's load within 1e-8 of F(z), the
 * stability flags where dF/dz says, up to the limit and down to the other one, and the end on
 * the inverted truss. */
static void check_path(const mf_system *y, const char *how)
{
    int apex = 3 * 2 + 2; /* the apex's z among q */
    double worst = 0.0, top = -INFINITY, bottom = INFINITY;
    int unstable = 0, wrong_stability = 0;
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        double z = st->q[apex], F = st->load_factor * F_END;
        worst = fmax(worst, fabs(F - truss_force(z)) / F_END);
        if (z > 0.0) top = fmax(top, F); /* the first limit, before the snap */
        bottom = fmin(bottom, F);
        /* Stable exactly where dF/dz > 0 (away from the limit points, where the sign turns). */
        double dF = truss_force(z + 1e-6) - truss_force(z - 1e-6);
        if (fabs(fabs(z) - 0.5764) > 0.01 && (st->stable == 1) != (dF < 0.0)) wrong_stability++;
        unstable += st->stable == 0;
    }
    /* The end: the inverted truss at F = 1000 N (bisection on F(z) = 1000 below -1). */
    double lo = -3.0, hi = -1.0;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (truss_force(mid) > F_END) lo = mid; else hi = mid;
    }
    const mf_sys_step *end = &y->steps[y->nstep - 1];
    print_message("truss by %s: %d steps (%d unstable), the load %.3f .. %.3f N (limit "
                  "+-381.087), worst |F - F(z)| %.2e of F, apex at %.10f (closed form %.10f)\n",
                  how, y->nstep, unstable, top, bottom, worst, end->q[apex], lo);
    assert_true(worst <= 1e-8);
    assert_int_equal(wrong_stability, 0);
    assert_true(unstable >= 3);
    assert_true(top <= 381.0872 && top >= 0.98 * 381.087); /* up to the limit, never past it */
    assert_true(bottom <= -0.98 * 381.087);                 /* and down to the other one */
    mf_assert_close(end->load_factor, 1.0, 0.0, "the last step at the full load");
    assert_int_equal(end->stable, 1);
    mf_assert_rel(end->q[apex], lo, 1e-8, 1.0, "the inverted truss's apex");
}

static void arc_length_should_follow_the_truss_through_its_snap(void **state)
{
    (void)state;
    int rc;
    mf_system *y = run_truss("arc_length", &rc);
    assert_int_equal(rc, MF_OK);
    check_path(y, "arc length");
    mf_system_free(y);
}

/* Under auto (the default), load control up to the limit, then arc length from the last state
 * it converged (recorded, stable, within the last sub-step of the limit: its load factor within
 * 1/1024 of a step below F* / 1000), the same path on, and the snap-through marked on the first
 * stable step past the limit's load on the inverted branch. */
static void auto_should_snap_through_by_arc_length(void **state)
{
    (void)state;
    int rc;
    mf_system *y = run_truss("auto", &rc);
    assert_int_equal(rc, MF_OK);
    check_path(y, "auto");
    const double limit = 381.0871 / F_END; /* F(z*) at z* = 0.5764 */
    int snaps = 0, at = -1;
    for (int k = 0; k < y->nstep; k++)
        if (y->steps[k].snap_from > 0) {
            snaps++;
            at = k;
        }
    assert_int_equal(snaps, 1);
    const mf_sys_step *to = &y->steps[at], *from = &y->steps[to->snap_from - 1];
    print_message("auto: snap-through at load factor %.8f (F*/F %.8f) from step %d (z %.4f) "
                  "to step %d (z %.4f, load factor %.4f)\n",
                  to->snap_load_factor, limit, to->snap_from, from->q[3 * 2 + 2], at + 1,
                  to->q[3 * 2 + 2], to->load_factor);
    assert_int_equal(from->stable, 1);
    assert_int_equal(to->stable, 1);
    assert_true(from->q[3 * 2 + 2] > 0.0 && to->q[3 * 2 + 2] < 0.0); /* over to the other side */
    assert_true(to->load_factor >= to->snap_load_factor);
    mf_assert_close(to->snap_load_factor, from->load_factor, 0.0, "the limit's load factor");
    assert_true(to->snap_load_factor <= limit + 1e-9);
    assert_true(to->snap_load_factor >= limit - 1.0 / (1024.0 * 10.0)); /* 10 load steps */
    mf_system_free(y);
}

/* Load control cannot pass the limit: it stops there, honestly (exit 2), its steps kept. */
static void load_control_should_stop_at_the_limit(void **state)
{
    (void)state;
    int rc;
    mf_system *y = run_truss("load", &rc);
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_false(y->converged);
    for (int k = 0; k < y->nstep; k++)
        assert_true(y->steps[k].load_factor * F_END <= 381.0872);
    print_message("truss by load control: %d steps, stopped at load factor %.3g: %s\n", y->nstep,
                  y->failure.load_factor, y->failure.reason);
    mf_system_free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(arc_length_should_follow_the_truss_through_its_snap),
        cmocka_unit_test(load_control_should_stop_at_the_limit),
        cmocka_unit_test(auto_should_snap_through_by_arc_length),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
