/* The system solver (docs/systems.md) against independent references: a line with a free buoy
 * at its joint against the piecewise elastic catenary (src/analytic/segcat.c), the condensed
 * stiffness of a free point and of a body against finite differences of the solved system, the
 * global balance, a stage that moves a body against static solves at each offset, EI -> 0 to the
 * cable, and a system moved far from the origin. Models are YAML, read by the real reader. */
#include "support.h"

#include "analytic/segcat.h"
#include "solver/record.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RHO 1025.0
#define G 9.80665

static const mf_sys_step *last(const mf_system *y)
{
    return &y->steps[y->nstep - 1];
}

/* ---- a buoy between two lines: the piecewise catenary ---------------------------------------
 */

/* Anchor at (x0, y0, z0), fairlead at (x0 + X, y0, z0 + Z); lines of 300 m (chain, 1100 N/m)
 * and 250 m (rope, 60 N/m) joined at a free buoy of 2 t and 9 m^3. */
static void buoy_yaml(char *buf, size_t n, double x0, double y0, double z0, double EI, int nodes)
{
    snprintf(buf, n,
             "points:\n"
             "  anchor: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n"
             "  fairlead: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n"
             "  buoy: {position: [%.17g, %.17g, %.17g], mass: 2000, volume: 9}\n"
             "lines:\n"
             "  - name: chain\n"
             "    rod: {segments: [{length: 300, EA: 6.0e8, EI: %g, weight: 1100}]}\n"
             "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
             "    discretization: {nodes: %d}\n"
             "  - name: rope\n"
             "    rod: {segments: [{length: 250, EA: 5.0e7, EI: %g, weight: 60}]}\n"
             "    ends: {start: {point: buoy}, end: {point: fairlead}}\n"
             "    discretization: {nodes: %d}\n",
             x0, y0, z0, x0 + 480.0, y0, z0 + 120.0, x0 + 260.0, y0, z0 + 40.0, EI, nodes, EI,
             nodes);
}

static void test_buoy_against_piecewise_catenary(void **state)
{
    (void)state;
    char yaml[2048];
    buoy_yaml(yaml, sizeof yaml, 0, 0, 0, 0.0, 41);
    mf_system *y = mf_test_system(yaml);
    double L[2] = {300, 250}, w[2] = {1100, 60}, EA[2] = {6.0e8, 5.0e7};
    double s_pt[1] = {300}, F[1] = {(RHO * 9.0 - 2000.0) * G};
    mf_segcat_line line = {2, L, w, EA, 1, s_pt, F};
    mf_segcat c;
    assert_int_equal(mf_segcat_solve(&line, 480.0, 120.0, &c), MF_OK);
    double xb, zb, Tb;
    assert_int_equal(mf_segcat_eval(&line, &c, 300.0, &xb, &zb, &Tb), MF_OK);
    const mf_sys_step *st = last(y);
    /* The buoy (point 2) where the closed form puts the joint; the end forces its H and V. */
    mf_assert_rel(st->q[6], xb, 1e-8, 480.0, "buoy x");
    mf_assert_close(st->q[7], 0.0, 1e-9, "buoy y");
    mf_assert_rel(st->q[8], zb, 1e-8, 480.0, "buoy z");
    double Tfair = hypot(c.H, c.Vb), Tanchor = hypot(c.H, c.Va);
    mf_assert_rel(hypot(st->end_force[1][1][0], st->end_force[1][1][2]), Tfair, 1e-8, 1.0,
                  "fairlead tension");
    mf_assert_rel(hypot(st->end_force[0][0][0], st->end_force[0][0][2]), Tanchor, 1e-8, 1.0,
                  "anchor tension");
    /* The fairlead's pull: (-H, -Vb) on the fairlead from the line, the line's end force. */
    mf_assert_rel(st->end_force[1][1][0], -c.H, 1e-8, c.H, "fairlead Fx");
    mf_assert_rel(st->end_force[1][1][2], -c.Vb, 1e-8, c.H, "fairlead Fz");
    assert_int_equal(st->stable, 1);
    mf_system_free(y);
}

/* Every force on the lines balances: what they pull their points with, their weights, and the
 * buoy's own force on a free point balance the point, to the rounding floor. */
static void test_global_balance(void **state)
{
    (void)state;
    char yaml[2048];
    buoy_yaml(yaml, sizeof yaml, 0, 0, 0, 0.0, 81);
    mf_system *y = mf_test_system(yaml);
    const mf_sys_step *st = last(y);
    double sum[3] = {0, 0, 0}, weight = 300 * 1100 + 250 * 60;
    for (int l = 0; l < 2; l++)
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                sum[c] += st->end_force[l][e][c];
    /* The lines pull their supports with their whole weight, down. */
    mf_assert_close(sum[0], 0.0, 1e-9 * weight, "sum Fx");
    mf_assert_close(sum[1], 0.0, 1e-9 * weight, "sum Fy");
    mf_assert_rel(sum[2], -weight, 1e-10, 1.0, "sum Fz = -weight");
    /* The buoy: the lines' force on it and its own force in water balance. */
    double Fb = (RHO * 9.0 - 2000.0) * G;
    mf_assert_close(st->force[6], 0.0, 1e-9 * weight, "buoy Fx");
    mf_assert_close(st->force[8] + Fb, 0.0, 1e-9 * weight, "buoy Fz");
    mf_system_free(y);
}

/* The same system moved 1e5 m away and 3 km down gives the same answer (positions relative). */
static void test_far_from_origin(void **state)
{
    (void)state;
    char a[2048], b[2048];
    buoy_yaml(a, sizeof a, 0, 0, 0, 0.0, 41);
    buoy_yaml(b, sizeof b, 1.0e5, -2.0e5, -3000.0, 0.0, 41);
    mf_system *ya = mf_test_system(a), *yb = mf_test_system(b);
    const mf_sys_step *sa = last(ya), *sb = last(yb);
    mf_assert_close(sb->q[6] - 1.0e5, sa->q[6], 1e-7, "buoy x, moved");
    mf_assert_close(sb->q[8] + 3000.0, sa->q[8], 1e-7, "buoy z, moved");
    for (int c = 0; c < 3; c++)
        mf_assert_rel(sb->end_force[1][1][c], sa->end_force[1][1][c], 1e-9, 1e4, "fairlead force");
    mf_system_free(ya);
    mf_system_free(yb);
}

/* Bending stiffness going to zero: the free buoy's position tends to the cable's. */
static void test_EI_to_zero(void **state)
{
    (void)state;
    char yaml[2048];
    buoy_yaml(yaml, sizeof yaml, 0, 0, 0, 0.0, 61);
    mf_system *y0 = mf_test_system(yaml);
    double prev = INFINITY;
    const double EIs[3] = {1.0e5, 1.0e3, 1.0e1};
    for (int k = 0; k < 3; k++) {
        buoy_yaml(yaml, sizeof yaml, 0, 0, 0, EIs[k], 61);
        mf_system *y = mf_test_system(yaml);
        double d = hypot(last(y)->q[6] - last(y0)->q[6], last(y)->q[8] - last(y0)->q[8]);
        fprintf(stderr, "EI %g: buoy %.3g m from the cable's\n", EIs[k], d);
        assert_true(d < prev);
        prev = d;
        mf_system_free(y);
    }
    assert_true(prev < 1e-3);
    mf_system_free(y0);
}

/* ---- stiffness against finite differences ---------------------------------------------------
 */

/* The free point's 3x3: -d(force)/d(position) by the point held at +-h, re-solved. */
static void test_point_stiffness_against_differences(void **state)
{
    (void)state;
    char yaml[2048];
    buoy_yaml(yaml, sizeof yaml, 0, 0, 0, 0.0, 41);
    mf_system *y = mf_test_system(yaml);
    const mf_sys_step *st = last(y);
    const double *K = st->stiffness + 18; /* the third point's */
    double q[3] = {st->q[6], st->q[7], st->q[8]}, h = 1e-3;
    for (int j = 0; j < 3; j++) {
        double f[2][3];
        for (int sgn = 0; sgn < 2; sgn++) {
            double p[3] = {q[0], q[1], q[2]};
            p[j] += sgn ? h : -h;
            char held[2048];
            buoy_yaml(held, sizeof held, 0, 0, 0, 0.0, 41);
            char *at = strstr(held, "  buoy: {");
            char line[160];
            int n = snprintf(line, sizeof line,
                             "  buoy: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n", p[0], p[1],
                             p[2]);
            char *eol = strchr(at, '\n');
            char rest[2048];
            snprintf(rest, sizeof rest, "%s", eol + 1);
            snprintf(at, sizeof held - (size_t)(at - held), "%.*s%s", n, line, rest);
            mf_system *z = mf_test_system(held);
            memcpy(f[sgn], last(z)->force + 6, sizeof f[sgn]);
            mf_system_free(z);
        }
        for (int i = 0; i < 3; i++) {
            double fd = -(f[1][i] - f[0][i]) / (2 * h);
            char what[64];
            snprintf(what, sizeof what, "K[%d][%d]", i, j);
            /* Central differences of h = 1 mm: their error is about 1e-6 of the diagonal. */
            mf_assert_close(K[3 * i + j], fd, 2e-5 * fabs(K[3 * i + i]), what);
        }
    }
    mf_system_free(y);
}

static void test_body_stiffness_against_differences(void **state)
{
    (void)state;
    char yaml[8192];
    const double pose0[6] = {0, 0, 0, 0, 0, 0};
    mf_test_spread(yaml, sizeof yaml, pose0, "[]", NULL, 41, 0);
    mf_system *y = mf_test_system(yaml);
    const mf_sys_step *st = last(y);
    assert_int_equal(st->stable, 1);
    /* The offset the load gives: down-wind and turned by the moment. */
    /* The body's coordinates follow the three anchors' (9), its 6x6 their three 3x3 (27). */
    assert_true(st->q[9] > 10.0 && st->q[14] > 0.0);
    double q[6];
    memcpy(q, st->q + 9, sizeof q);
    const double *K = st->stiffness + 27;
    double worst = 0.0;
    for (int j = 0; j < 6; j++) {
        double f[2][6], h = j < 3 ? 1e-3 : 1e-5;
        for (int sgn = 0; sgn < 2; sgn++) {
            double p[6];
            memcpy(p, q, sizeof p);
            p[j] += sgn ? h : -h;
            char held[8192];
            mf_test_spread(held, sizeof held, p, "[x, y, z, roll, pitch, yaw]", NULL, 41, 0);
            mf_system *z = mf_test_system(held);
            memcpy(f[sgn], last(z)->force + 9, sizeof f[sgn]);
            mf_system_free(z);
        }
        for (int i = 0; i < 6; i++) {
            double fd = -(f[1][i] - f[0][i]) / (2 * h);
            double scale = sqrt(fabs(K[6 * i + i] * K[6 * j + j]));
            worst = fmax(worst, fabs(K[6 * i + j] - fd) / scale);
        }
    }
    fprintf(stderr, "body stiffness against differences: worst %.3g of the diagonal\n", worst);
    /* h = 1 mm and 1e-5 rad: the differences' own error is about 1e-6. */
    assert_true(worst < 1e-5);
    mf_system_free(y);
}

/* ---- stages: a body moved through offsets ------------------------------------------------------
 */

static void test_stage_offsets_against_static(void **state)
{
    (void)state;
    char yaml[8192];
    const double pose0[6] = {0, 0, 0, 0, 0, 0};
    mf_test_spread(yaml, sizeof yaml, pose0, "[x, y, z, roll, pitch, yaw]", NULL, 41, 0);
    strcat(yaml, "stages:\n  - steps: 3\n    set: {bodies.platform.position: [30, -15, 0, 0, 0, "
                 "0.05]}\n");
    mf_system *y = mf_test_system(yaml);
    assert_int_equal(y->nstep, 10 + 3);
    for (int k = 1; k <= 3; k++) {
        const mf_sys_step *st = &y->steps[10 + k - 1];
        assert_int_equal(st->stage, 1);
        double p[6] = {30.0 * k / 3, -15.0 * k / 3, 0, 0, 0, 0.05 * k / 3};
        for (int c = 0; c < 6; c++)
            mf_assert_close(st->q[9 + c], p[c], 1e-12, "staged pose");
        char held[8192];
        mf_test_spread(held, sizeof held, p, "[x, y, z, roll, pitch, yaw]", NULL, 41, 0);
        mf_system *z = mf_test_system(held);
        for (int c = 0; c < 6; c++)
            mf_assert_rel(st->force[9 + c], last(z)->force[9 + c], 1e-8, 1e5, "force at the offset");
        mf_system_free(z);
    }
    mf_system_free(y);
}

/* A stage that pays out the rope (a line's own key, lines.1.rod.segments.0.length): its end
 * state is the static solve of the system with the longer rope. */
static void test_payout_stage_against_static(void **state)
{
    (void)state;
    char yaml[4096], longer[4096];
    buoy_yaml(yaml, sizeof yaml, 0, 0, 0, 0.0, 41);
    strcat(yaml, "stages:\n  - steps: 4\n    set: {lines.1.rod.segments.0.length: 280}\n");
    mf_system *y = mf_test_system(yaml);
    assert_int_equal(y->nstep, 14);
    buoy_yaml(longer, sizeof longer, 0, 0, 0, 0.0, 41);
    char *at = strstr(longer, "length: 250");
    assert_non_null(at);
    memcpy(at, "length: 280", 11);
    mf_system *z = mf_test_system(longer);
    const mf_sys_step *a = last(y), *b = last(z);
    for (int c = 6; c < 9; c++)
        mf_assert_close(a->q[c], b->q[c], 1e-6, "buoy after the pay-out");
    for (int c = 0; c < 3; c++)
        mf_assert_rel(a->end_force[1][1][c], b->end_force[1][1][c], 1e-8, 1e4,
                      "fairlead force after the pay-out");
    /* The rope's own record: its length went through the stage. */
    assert_true(y->line[1]->m->rod.length == 280.0);
    mf_system_free(y);
    mf_system_free(z);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_buoy_against_piecewise_catenary),
        cmocka_unit_test(test_global_balance),
        cmocka_unit_test(test_far_from_origin),
        cmocka_unit_test(test_EI_to_zero),
        cmocka_unit_test(test_point_stiffness_against_differences),
        cmocka_unit_test(test_body_stiffness_against_differences),
        cmocka_unit_test(test_stage_offsets_against_static),
        cmocka_unit_test(test_payout_stage_against_static),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
