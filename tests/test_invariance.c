/* The answer does not depend on where the model sits or on its units (issue 11): the same line
 * translated by 10^6 (and its seabed with it), and the same line in millimetres (lengths x 1e3,
 * EI x 1e6, weights and seabed stiffness scaled to match), give the same reactions and shape to
 * 1e-9 of the load scale and of the length; and on 641 nodes a buckled column and a catenary
 * balance to 1e-9 of the load scale in every frame (issue 11, item 3). */
#include "support.h"

#include "solver/newton.h"
#include "solver/record.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    double shift[3]; /* added to every position and level */
    double unit;     /* a metre in the model's length unit */
} frame;

/* A laid mooring line with bending stiffness, two segments, a point load and a current table.
 * In millimetres with forces in newtons the mass unit is the tonne: the water's density is
 * 1025 kg/m^3 = 1025 / u^4 in the model's units. */
static mf_solver *solve_in(const frame *f)
{
    double u = f->unit, *d = (double *)f->shift;
    char yaml[2048];
    snprintf(yaml, sizeof yaml,
             "rod:\n  segments:\n"
             "    - {length: %.17g, EA: 5e8, EI: %.17g, weight: %.17g, diameter: %.17g}\n"
             "    - {length: %.17g, EA: 1e8, EI: %.17g, weight: %.17g, diameter: %.17g}\n"
             "point_loads: [{s: %.17g, force: [0, 0, -2000]}]\n"
             "ends: {start: {position: [%.17g, %.17g, %.17g]}, end: {position: [%.17g, %.17g, "
             "%.17g]}}\n"
             "seabed: {z: %.17g, stiffness: %.17g}\n"
             "environment: {water_density: %.17g, current: {z: [%.17g, %.17g], velocity: [[%.17g, "
             "0, 0], [%.17g, 0, 0]]}}\n"
             "discretization: {nodes: 81}\n",
             100 * u, 2e3 * u * u, 800 / u, 0.12 * u, 150 * u, 2e3 * u * u, 60 / u, 0.1 * u,
             100 * u, d[0], d[1], d[2] - 60 * u, d[0] + 200 * u, d[1], d[2], d[2] - 60 * u,
             1e6 / (u * u), 1025 / (u * u * u * u), d[2], d[2] - 60 * u, 0.8 * u, 0.2 * u);
    return mf_test_solve(yaml);
}

static void compare(const frame *f, const mf_solver *ref, const mf_solver *s, const char *what)
{
    const mf_step *a = &ref->steps[ref->nstep - 1], *b = &s->steps[s->nstep - 1];
    double scale = 0.0;
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            scale = fmax(scale, fabs(a->reaction[e][c]));
    char where[160];
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++) {
            snprintf(where, sizeof where, "%s: reaction %d component %d", what, e, c);
            mf_assert_close(b->reaction[e][c], a->reaction[e][c], 1e-9 * scale, where);
        }
    assert_int_equal(a->nodes.n, b->nodes.n);
    const double *ax[3] = {a->nodes.x, a->nodes.y, a->nodes.z};
    const double *bx[3] = {b->nodes.x, b->nodes.y, b->nodes.z};
    for (int i = 0; i < a->nodes.n; i++)
        for (int c = 0; c < 3; c++) {
            snprintf(where, sizeof where, "%s: node %d axis %d", what, i, c);
            mf_assert_close((bx[c][i] - f->shift[c]) / f->unit, ax[c][i], 1e-9 * 250, where);
        }
}

static void a_translated_or_rescaled_line_should_give_the_same_answer(void **state)
{
    (void)state;
    frame home = {{0, 0, 0}, 1.0};
    frame far = {{1.0e6, -3.0e5, -1500}, 1.0};
    frame mm = {{0, 0, 0}, 1000.0};
    mf_solver *ref = solve_in(&home), *s = solve_in(&far);
    assert_int_equal(mf_record_complete(ref), MF_OK);
    assert_int_equal(mf_record_complete(s), MF_OK);
    compare(&far, ref, s, "translated by 1e6");
    mf_solver_free(s);
    s = solve_in(&mm);
    assert_int_equal(mf_record_complete(s), MF_OK);
    compare(&mm, ref, s, "in millimetres");
    mf_solver_free(s);
    mf_solver_free(ref);
}

/* A rod in frame f on 641 nodes (bench/bench_balance.c's cases): a catenary with a little bending
 * stiffness (0), a pinned column at 1.5 times its Euler load nudged sideways (1), or
 * tests/test_balance.c's 3 mm rod, clamped, its end moved (2). */
static mf_solver *rod_in(const frame *f, int rod)
{
    double u = f->unit, x = f->shift[0], z = f->shift[2];
    /* The 3 mm rod's end offsets as a position 1e6 out holds them (2.5 mm rounds there by
     * 5e-11 m, which its EA/L of 3e6 N/m would turn into 1e-4 N), in every frame alike. */
    volatile double far = 1.0e6;
    double ex = (far + 0.0025) - far, ez = (far + 0.001) - far;
    char yaml[1024];
    if (rod == 2)
        snprintf(yaml, sizeof yaml,
                 "rod: {length: %.17g, EI: %.17g, EA: 1.0e4}\n"
                 "ends: {start: {position: [%.17g, 0, %.17g], tangent: [1, 0, 0]}, "
                 "end: {position: [%.17g, 0, %.17g]}}\n"
                 "discretization: {nodes: 641}\n",
                 0.003 * u, 1e-3 * u * u, x, z, x + ex * u, z + ez * u);
    else if (rod == 1)
        snprintf(yaml, sizeof yaml,
                 "rod: {length: %.17g, EI: %.17g, EA: 1.0e7}\n"
                 "ends:\n  start: {position: [%.17g, 0, %.17g], fixed: xz}\n"
                 "  end: {position: [%.17g, 0, %.17g], fixed: z, force: [-14.8044066016, 0, 0]}\n"
                 "point_loads: [{s: %.17g, force: [0, 0, 0.01]}]\n"
                 "discretization: {nodes: 641}\n",
                 u, u * u, x, z, x + u, z, 0.5 * u);
    else
        snprintf(yaml, sizeof yaml,
                 "rod: {length: %.17g, EI: %.17g, EA: 1.0e7, weight: %.17g}\n"
                 "ends: {start: {position: [%.17g, 0, %.17g]}, end: {position: [%.17g, 0, "
                 "%.17g]}}\n"
                 "discretization: {nodes: 641}\n",
                 100 * u, 10 * u * u, 50 / u, x, z, x + 80 * u, z + 20 * u);
    return mf_test_solve(yaml);
}

/* Every step within 1e-9 of the load scale, the flat bound (newton.h); the start reaction the
 * home frame's to 1e-9 of the load scale. Before the state carried its low part the column
 * balanced to 1e-10 … 3e-10 here and the 3 mm rod to 7e-8 … 1.7e-7 (within a floor of
 * 16 eps n^3 = 9e-7), now 2e-13 … 5e-13 and 4e-12 (docs/reliability.md "The balance's rounding
 * floor"). */
static void rods_should_balance_at_641_nodes_in_every_frame(void **state)
{
    (void)state;
    const frame frames[] = {{{0, 0, 0}, 1.0}, {{0, 0, 0}, 1000.0}, {{1.0e6, 0, 1.0e6}, 1.0}};
    const char *names[] = {"m", "mm", "moved by 1e6"}, *rods[] = {"catenary", "column", "3 mm rod"};
    for (int rod = 0; rod < 3; rod++) {
        double home[3] = {0, 0, 0};
        for (int i = 0; i < 3; i++) {
            mf_solver *s = rod_in(&frames[i], rod);
            double worst = 0.0;
            for (int k = 0; k < s->nstep; k++) {
                char what[96];
                snprintf(what, sizeof what, "%s in %s, step %d: balance", rods[rod], names[i], k);
                mf_assert_close(s->steps[k].balance, 0.0, 1e-9, what);
                worst = fmax(worst, s->steps[k].balance);
            }
            assert_true(mf_newton_balance_tolerance(s) == 1e-9);
            const mf_step *st = &s->steps[s->nstep - 1];
            print_message("%s in %s: worst balance %.2g, start reaction [%.12g, %.12g]\n",
                          rods[rod], names[i], worst, st->reaction[0][0], st->reaction[0][2]);
            for (int c = 0; c < 3; c += 2) {
                if (i == 0) home[c] = st->reaction[0][c];
                mf_assert_close(st->reaction[0][c], home[c], 1e-9 * s->p.load_scale,
                                "start reaction against the home frame's");
            }
            mf_solver_free(s);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_translated_or_rescaled_line_should_give_the_same_answer),
        cmocka_unit_test(rods_should_balance_at_641_nodes_in_every_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
