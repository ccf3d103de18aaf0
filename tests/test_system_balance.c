/* The whole system's balance (docs/systems.md, *Balance*) and its force scale. Each converged
 * step of a spread mooring and of a buoy between two lines balances to the rounding floor, and
 * the sums it stands for are checked here independently: the anchors' pull against the applied
 * force and moment on the platform, the supports' pull against the lines' weight and the buoy's
 * buoyancy. A state made unbalanced (a force left on the buoy, a line's node moved, a moment left
 * on the platform) is caught by the check itself. A system under no applied force (weightless
 * taut lines, and lines with no force at all) converges on a scale of its own: the same answer in
 * metres, in millimetres and 1e5 m from the origin. */
#include "support.h"

#include "solver/newton.h"
#include "solver/system_impl.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RHO 1025.0
#define GRAV 9.80665
#define PI 3.14159265358979323846

static const mf_sys_step *last(const mf_system *y)
{
    return &y->steps[y->nstep - 1];
}

/* Every recorded step within the bound (1e-9, or the rounding floor `floor` where larger), and
 * finite. */
static void assert_steps_balance(const mf_system *y, int moments, double floor)
{
    double bound = mf_system_balance_bound(y, 1.0);
    if (floor > 1e-9) mf_assert_rel(bound, floor, 1e-9, 1.0, "the bound is the rounding floor");
    else assert_true(bound >= 1e-9 && bound < 1.5e-9);
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        assert_true(isfinite(st->balance));
        mf_assert_close(st->balance, 0.0, bound, "the system's net force");
        if (moments) mf_assert_close(st->balance_moment, 0.0, bound, "the system's net moment");
    }
}

/* ---- a spread mooring ------------------------------------------------------------------------
 */

#define FX 1.5e6
#define FY 0.4e6
#define MZ 8.0e6

static const double ORIGIN[6] = {0, 0, 0, 0, 0, 0};

/* The anchors take the applied force on the platform horizontally (the legs' loads, weight and
 * seabed, are vertical), and about the vertical through the origin the anchors' moment is the
 * applied moment plus the applied force's at the platform's solved position. */
static void test_spread_balance(void **state)
{
    (void)state;
    static const char *const method[2] = {"lrpim", "fem"};
    for (int k = 0; k < 2; k++) {
        char yaml[4096];
        mf_test_spread(yaml, sizeof yaml, ORIGIN, NULL, method[k], 31, 4);
        mf_system *y = mf_test_system(yaml);
        assert_steps_balance(y, 1, 0.0);
        const mf_sys_step *st = last(y);
        double sx = 0.0, sy = 0.0, mz = 0.0;
        for (int a = 0; a < 3; a++) {
            const double *r = st->q + 3 * a, *f = st->force + 3 * a;
            sx += f[0];
            sy += f[1];
            mz += r[0] * f[1] - r[1] * f[0];
        }
        /* Within what the step's balance says is left (over the force scale F, and F times
         * the longest leg for moments; the reference point's arm is under 110 m). */
        const double *xb = st->q + 9;
        double F = 1.0 / y->scale[0], tf = 1.01 * st->balance * F + 1e-14 * F;
        mf_assert_close(sx, FX, tf, "anchors' pull x = the applied force");
        mf_assert_close(sy, FY, tf, "anchors' pull y = the applied force");
        assert_true(st->balance < 1e-9 && F >= FX);
        /* LRPIM balances a line's moments to its discretization error only (README, Balance):
         * the moment about z is asserted on fem legs, where it is exact. */
        double tm = 1.01 * (st->balance_moment * 850.0 + 110.0 * st->balance) * F + 1e-14 * F * 850;
        if (k == 1)
            mf_assert_close(mz, MZ + xb[0] * FY - xb[1] * FX, tm, "anchors' moment about z");
        else
            mf_assert_rel(mz, MZ + xb[0] * FY - xb[1] * FX, 1e-3, FX * 850.0 / MZ,
                          "anchors' moment about z (LRPIM)");
        mf_system_free(y);
    }
}

/* ---- a buoy between two lines ----------------------------------------------------------------
 */

#define BUOY_MASS 2000.0
#define BUOY_VOLUME 9.0

static const char BUOY[] = "points:\n"
                           "  anchor: {position: [0, 0, 0], fixed: xyz}\n"
                           "  fairlead: {position: [480, 0, 120], fixed: xyz}\n"
                           "  buoy: {position: [260, 0, 40], mass: 2000, volume: 9}\n"
                           "analysis: {steps: 3}\n"
                           "lines:\n"
                           "  - name: chain\n"
                           "    rod: {segments: [{length: 300, EA: 6.0e8, weight: 1100}]}\n"
                           "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
                           "    discretization: {nodes: 41}\n"
                           "  - name: rope\n"
                           "    rod: {segments: [{length: 250, EA: 5.0e7, weight: 60}]}\n"
                           "    ends: {start: {point: buoy}, end: {point: fairlead}}\n"
                           "    discretization: {nodes: 41}\n";

/* The anchor and the fairlead are pulled down by the lines' weight less the buoy's net
 * buoyancy, and not sideways. */
static void test_buoy_balance(void **state)
{
    (void)state;
    mf_system *y = mf_test_system(BUOY);
    assert_steps_balance(y, 0, 0.0);
    const mf_sys_step *st = last(y);
    double W = 300 * 1100.0 + 250 * 60.0, B = (RHO * BUOY_VOLUME - BUOY_MASS) * GRAV;
    for (int c = 0; c < 3; c++) {
        double sum = st->force[c] + st->force[3 + c];
        mf_assert_close(sum, c == 2 ? -(W - B) : 0.0, 1e-9 * W, "supports' pull = -(W - B)");
    }
    mf_system_free(y);
}

/* ---- an unbalanced state is caught -----------------------------------------------------------
 */

static void test_unbalanced_caught(void **state)
{
    (void)state;
    mf_system *y = mf_test_system(BUOY);
    double fb, mb, bound = mf_system_balance_bound(y, 1.0);
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 1);
    /* A force left on the free buoy: 1e-6 of the force scale (the scale is 1 / y->scale). */
    double F = 1.0 / y->scale[6], dz = 1e-6 * F;
    y->weight[8] += dz;
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 0);
    mf_assert_rel(fb, 1e-6, 1e-3, 1.0, "the buoy's force left, over the scale");
    y->weight[8] -= dz;
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 1);
    /* The chain's node next to its anchor moved 1 mm along x, its end forces (y->endf) left as
     * they were: its reactions then no longer balance its weight with the forces the system
     * holds its ends with, which no free coordinate's force shows (a node inside the line would
     * change neither its reactions nor its loads: that is the residual's to see). */
    mf_solver *s = y->line[0];
    int j = 1;
    double *r = s->U + s->p.lay.vec_dof[2 * j];
    r[0] += 1e-3;
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 0);
    assert_true(fb > 100.0 * bound);
    r[0] -= 1e-3;
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 1);
    mf_system_free(y);

    /* A moment left on the platform: its yaw's residual, 1e-6 of the force scale times its arm
     * (|(20, 0, -10)| m). */
    char yaml[4096];
    mf_test_spread(yaml, sizeof yaml, ORIGIN, NULL, "lrpim", 31, 4);
    y = mf_test_system(yaml);
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 1);
    F = 1.0 / y->scale[9];
    double dm = 1e-6 * F * sqrt(500.0);
    y->applied[14] += dm;
    assert_int_equal(mf_system_balanced(y, 1.0, &fb, &mb), 0);
    mf_assert_rel(mb, 1e-6, 1e-3, 1.0, "the platform's moment left, over the scale");
    assert_true(fb <= mf_system_balance_bound(y, 1.0)); /* a pure moment: no net force */
    mf_system_free(y);
}

/* ---- no applied force -----------------------------------------------------------------------
 */

/* A free point p held by three weightless lines from anchors at (-1, 0), (1, 0) and (0, 1)
 * times `span`, each of length `len` x span, no force applied; lengths in units of u metres
 * (1e-3: millimetres; EA in newtons either way), the whole moved by `o` (metres). */
static void tripod(char *buf, size_t n, double u, const double o[3], double len, double EI,
                   const double p0[3])
{
    double span = 100.0 / u, L = len * span;
    double x[3] = {o[0] / u, o[1] / u, o[2] / u};
    int at = snprintf(buf, n,
                      "points:\n"
                      "  a: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n"
                      "  b: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n"
                      "  c: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n"
                      "  p: {position: [%.17g, %.17g, %.17g]}\n"
                      "lines:\n",
                      x[0] - span, x[1], x[2], x[0] + span, x[1], x[2], x[0], x[1] + span, x[2],
                      x[0] + p0[0] * span, x[1] + p0[1] * span, x[2] + p0[2] * span);
    static const char *const from[3] = {"a", "p", "p"}, *const to[3] = {"p", "b", "c"};
    for (int l = 0; l < 3; l++)
        at += snprintf(buf + at, n - (size_t)at,
                       "  - name: l%d\n"
                       "    rod: {segments: [{length: %.17g, EA: 1.0e9, EI: %.17g, weight: 0}]}\n"
                       "    ends: {start: {point: %s}, end: {point: %s}}\n"
                       "    discretization: {nodes: 21}\n",
                       l, L, EI / (u * u), from[l], to[l]);
}

/* p's position over the span and the lines' tensions, of the last step. */
static void tripod_answer(const mf_system *y, double u, const double o[3], double out[6])
{
    const mf_sys_step *st = last(y);
    double span = 100.0 / u;
    for (int c = 0; c < 3; c++)
        out[c] = (st->q[9 + c] - o[c] / u) / span;
    for (int l = 0; l < 3; l++) {
        const double *f = st->end_force[l][0];
        out[3 + l] = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    }
}

static void test_no_applied_force(void **state)
{
    (void)state;
    static const double origin[3] = {0, 0, 0}, far[3] = {1.0e5, -2.0e5, -3000.0};
    struct {
        double u;
        const double *o;
    } cases[3] = {{1.0, origin}, {1e-3, origin}, {1.0, far}};
    /* Taut: lines of 0.95 span, EI 0; the answer, solved in the test, has p on the y axis where
     * the tension of the line to c, EA (d_c/L - 1), balances the y pull of the other two. */
    double ref[6];
    for (int k = 0; k < 3; k++) {
        char yaml[4096];
        const double p0[3] = {0.02, 0.01, 0.005};
        tripod(yaml, sizeof yaml, cases[k].u, cases[k].o, 0.95, 0.0, p0);
        mf_system *y = mf_test_system(yaml);
        assert_steps_balance(y, 0, 0.0);
        double got[6];
        tripod_answer(y, cases[k].u, cases[k].o, got);
        if (k == 0) memcpy(ref, got, sizeof ref);
        for (int c = 0; c < 3; c++)
            mf_assert_close(got[c], ref[c], 1e-9, "p over the span, in other units or places");
        for (int l = 0; l < 3; l++)
            mf_assert_rel(got[3 + l], ref[3 + l], 1e-9, 1.0, "tension, in other units or places");
        mf_system_free(y);
    }
    /* The closed form: p = (0, yp); T_a = EA (sqrt(1 + yp^2)/0.95 - 1) (the span 1),
     * T_c = EA ((1 - yp)/0.95 - 1), and 2 T_a yp / sqrt(1 + yp^2) = T_c, by bisection. */
    double lo = 0.0, hi = 0.05;
    for (int it = 0; it < 200; it++) {
        double yp = 0.5 * (lo + hi), d = sqrt(1.0 + yp * yp);
        double g = 2.0 * (d / 0.95 - 1.0) * yp / d - ((1.0 - yp) / 0.95 - 1.0);
        if (g < 0.0) lo = yp;
        else hi = yp;
    }
    double yp = 0.5 * (lo + hi);
    mf_assert_close(ref[0], 0.0, 1e-12, "p x");
    mf_assert_close(ref[1], yp, 1e-9, "p y against the closed form");
    mf_assert_rel(ref[5], 1.0e9 * ((1.0 - yp) / 0.95 - 1.0), 1e-9, 1.0, "T_c, the closed form");

    /* No force at all: lines of EI 1e5 N m^2 at their length, straight, meeting at p = 0: every
     * force vanishes, and the scale is the lines' bending scale, not a unit of force (it was 1
     * N: the residual stalled at 0.016 N). Its rounding floor, an ulp of the coordinates through
     * the lines' EA/L, is above 1e-9 of that scale (docs/systems.md, Balance): 1.1e-6 here,
     * 2.1e-3 1e5 m from the origin; the answer is the same to 1e-9 of the span. */
    for (int k = 0; k < 3; k++) {
        char yaml[4096];
        const double p0[3] = {0, 0, 0};
        tripod(yaml, sizeof yaml, cases[k].u, cases[k].o, 1.0, 1.0e5, p0);
        mf_system *y = mf_test_system(yaml);
        /* The floor: 16 ulps of the largest coordinate through the three lines' axial
         * stiffness EA/L, over the bending scale EI/L^2 (all in the model's units). */
        const double *o = cases[k].o;
        double u = cases[k].u, span = 100.0 / u;
        double X = fmax(fmax(fabs(o[0] / u) + span, fabs(o[1] / u)),
                        fmax(fabs(o[1] / u + span), fabs(o[2] / u)));
        double EAL = 1.0e9 / (100.0 / u), EIL2 = 1.0e5 / (100.0 * 100.0);
        assert_steps_balance(y, 0, 16.0 * DBL_EPSILON * 3.0 * EAL * X / EIL2);
        double got[6];
        tripod_answer(y, cases[k].u, cases[k].o, got);
        for (int c = 0; c < 3; c++)
            mf_assert_close(got[c], 0.0, 1e-9, "p over the span, no force");
        for (int l = 0; l < 3; l++)
            mf_assert_close(got[3 + l], 0.0, 1e-9 * 1.0e9, "tension (over EA), no force");
        mf_system_free(y);
    }
}

/* ---- a system's rod lines at many nodes -----------------------------------------------------
 */

/* The buoy between two lines, each with bending stiffness, pulled sideways, at `nodes` nodes. */
static void buoy_rod(char *buf, size_t n, int nodes)
{
    int at = snprintf(buf, n,
                      "points:\n"
                      "  anchor: {position: [0, 0, 0], fixed: xyz}\n"
                      "  fairlead: {position: [480, 0, 120], fixed: xyz}\n"
                      "  buoy: {position: [260, 0, 40], mass: 2000, volume: 9, "
                      "force: [2.0e4, 1.0e4, 0]}\n"
                      "analysis: {steps: 3}\n"
                      "lines:\n"
                      "  - name: chain\n"
                      "    rod: {segments: [{length: 300, EA: 6.0e8, EI: 2.0e5, weight: 1100}]}\n"
                      "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
                      "    discretization: {method: fem, nodes: %d}\n"
                      "  - name: rope\n"
                      "    rod: {segments: [{length: 250, EA: 5.0e7, EI: 1.0e4, weight: 60}]}\n"
                      "    ends: {start: {point: buoy}, end: {point: fairlead}}\n"
                      "    discretization: {method: fem, nodes: %d}\n",
                      nodes, nodes);
    assert_true(at > 0 && (size_t)at < n);
}

/* A system's rod lines carry their positions' low part through the whole-system Newton as a
 * rod's own Newton does (newton.h; docs/reliability.md "The balance's rounding floor"): at 321
 * and 641 nodes each line's bound is the flat 1e-9 of its load scale, not 16 eps n^3 (1.2e-7 and
 * 9.4e-7, where the bordered Newton's lines had no low part), and each line and the system
 * balance within it; the supports' pull is the lines' weight less the buoy's net buoyancy, plus
 * the applied force. */
static void test_rod_lines_balance(void **state)
{
    (void)state;
    static const int nodes[2] = {321, 641};
    for (int k = 0; k < 2; k++) {
        char yaml[2048];
        buoy_rod(yaml, sizeof yaml, nodes[k]);
        mf_system *y = mf_test_system(yaml);
        assert_steps_balance(y, 0, 0.0);
        for (int l = 0; l < y->nline; l++) {
            mf_solver *s = y->line[l];
            assert_non_null(mf_newton_low_part(s->nw, s->U));
            assert_true(mf_newton_balance_tolerance(s) == 1e-9);
            assert_int_equal(mf_newton_balance(s->nw, &s->p, s->U, 1.0), MF_OK);
            mf_assert_close(s->nw->balance, 0.0, 1e-9, "the line's net force");
        }
        const mf_sys_step *st = last(y);
        double W = 300 * 1100.0 + 250 * 60.0, B = (RHO * BUOY_VOLUME - BUOY_MASS) * GRAV;
        double want[3] = {2.0e4, 1.0e4, -(W - B)};
        for (int c = 0; c < 3; c++)
            mf_assert_close(st->force[c] + st->force[3 + c], want[c], 1e-9 * W,
                            "supports' pull = applied - (W - B)");
        mf_system_free(y);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spread_balance),
        cmocka_unit_test(test_buoy_balance),
        cmocka_unit_test(test_unbalanced_caught),
        cmocka_unit_test(test_no_applied_force),
        cmocka_unit_test(test_rod_lines_balance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
