/* The classical finite element (FORMULATION §5) through the same table and assembler as lrpim:
 * its equation count, its tangent against finite differences and its symmetry (a Bubnov-Galerkin
 * discretization of an energy), its validation cases at the tolerances its order allows, and the
 * paper's claim measured: lrpim uses fewer equations than fem and is more accurate. */
#include "support.h"

#include "analytic/analytic.h"
#include "model/model.h"
#include "physics/assemble.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static mf_model *model_of(const char *yaml)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_parse(yaml, strlen(yaml), "test.yaml", 0, NULL, &err);
    if (!m) {
        print_error("model: %s: %s\n", err.where, err.message);
        fail();
    }
    return m;
}

static mf_solver *solve_text(const char *yaml)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = model_of(yaml);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    if (mf_solver_run(s, &err) != MF_OK) {
        print_error("run: %s %s\n", err.message, s->failure.reason);
        fail();
    }
    return s;
}

static void fem_should_count_6n_minus_1_planar_and_8n_minus_1_3d_equations(void **state)
{
    (void)state;
    const char *planar = "rod: {length: 100, EI: 10, EA: 1e7, weight: 100}\n"
                         "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
                         "discretization: {method: fem, nodes: 21}\n";
    const char *spatial = "rod: {length: 100, EI: 10, EA: 1e7, weight: 100}\n"
                          "ends: {start: {position: [0, 0, 0]}, end: {position: [60, 50, 0]}}\n"
                          "discretization: {method: fem, nodes: 21}\n";
    mf_error err;
    mf_model *m = model_of(planar);
    mf_solver *s = mf_solver_alloc(m, &err);
    assert_int_equal(s->p.lay.ndof, 6 * 21 - 1);
    mf_solver_free(s);
    mf_model_free(m);
    m = model_of(spatial);
    s = mf_solver_alloc(m, &err);
    assert_int_equal(s->p.lay.ndof, 8 * 21 - 1);
    mf_solver_free(s);
    mf_model_free(m);
}

/* Every band entry of the tangent (before and after end conditions) against central differences
 * of the residual, at a perturbed state; 1e-6 of the column's largest entry (the residual is at
 * most quadratic in each unknown, so the difference is exact to rounding). Before the end
 * conditions, the tangent of dead loads on fem is also symmetric. */
static void check_tangent(const char *yaml, int symmetric)
{
    mf_error err;
    mf_model *m = model_of(yaml);
    mf_solver *s = mf_solver_alloc(m, &err);
    assert_non_null(s);
    int n = s->p.lay.ndof;
    mf_test_seed(7);
    for (int i = 0; i < n; i++) s->U[i] += 0.01 * mf_test_uniform(-1, 1) * (1 + fabs(s->U[i]));
    double *R1 = malloc(sizeof(double) * (size_t)n), *R2 = malloc(sizeof(double) * (size_t)n);
    for (int ends = 0; ends <= 1; ends++) {
        assert_int_equal(mf_assemble(&s->p, s->U, 0.7, s->R, &s->J), MF_OK);
        if (ends) mf_apply_ends(&s->p, s->U, s->R, &s->J, NULL);
        for (int j = 0; j < n; j++) {
            double u = s->U[j], h = 1e-6 * (1 + fabs(u)), cmax = 0.0;
            s->U[j] = u + h;
            mf_assemble(&s->p, s->U, 0.7, R1, NULL);
            if (ends) mf_apply_ends(&s->p, s->U, R1, NULL, NULL);
            s->U[j] = u - h;
            mf_assemble(&s->p, s->U, 0.7, R2, NULL);
            if (ends) mf_apply_ends(&s->p, s->U, R2, NULL, NULL);
            s->U[j] = u;
            for (int i = 0; i < n; i++) cmax = fmax(cmax, fabs(R1[i] - R2[i]) / (2 * h));
            for (int i = 0; i < n; i++) {
                double fd = (R1[i] - R2[i]) / (2 * h);
                int in = i - j <= s->J.kl && j - i <= s->J.ku;
                double an = in ? *mf_band_at(&s->J, i, j) : 0.0;
                char what[80];
                snprintf(what, sizeof what, "fem tangent (%s) row %d column %d",
                         ends ? "with end conditions" : "raw", i, j);
                mf_assert_close(an, fd, 1e-6 * (cmax + 1e-12), what);
            }
        }
        if (!ends && symmetric)
            for (int j = 0; j < n; j++)
                for (int i = j + 1; i < n && i - j <= s->J.kl && i - j <= s->J.ku; i++) {
                    double a = *mf_band_at(&s->J, i, j), b = *mf_band_at(&s->J, j, i);
                    mf_assert_close(a, b, 1e-10 * (fabs(a) + fabs(b) + 1e-12), "fem symmetry");
                }
    }
    free(R1);
    free(R2);
    mf_solver_free(s);
    mf_model_free(m);
}

static void fem_tangent_should_match_finite_differences_and_be_symmetric(void **state)
{
    (void)state;
    /* Planar, bending and tension, hooke law, weight, a point load, a seabed in contact. */
    check_tangent("rod: {length: 10, EI: 50, EA: 1e4, weight: 20}\n"
                  "ends: {start: {position: [0, 0, 0]}, end: {position: [8, 0, 0]}}\n"
                  "point_loads: [{s: 3.3, force: [5, 0, -40]}]\n"
                  "seabed: {z: -1.5, stiffness: 1e3}\n"
                  "discretization: {method: fem, nodes: 7}\n",
                  1);
    /* 3D, garrett law, a clamp (its rows are not symmetric: checked against differences only). */
    check_tangent("rod: {length: 10, EI: 50, EA: 1e5, weight: 20, stretch_law: garrett}\n"
                  "ends: {start: {position: [0, 0, 0], tangent: [1, 0.2, 0]},\n"
                  "       end: {force: [0, 30, -10]}}\n"
                  "discretization: {method: fem, nodes: 6}\n",
                  0);
}

static void fem_should_match_the_cantilever_and_the_catenary(void **state)
{
    (void)state;
    mf_elastica_cantilever ref;
    mf_elastica_cantilever_solve(10, &ref);
    mf_solver *s = solve_text("rod: {length: 1, EI: 1, EA: .inf}\n"
                              "ends: {start: {position: [0, 0, 0], tangent: [1, 0, 0]},\n"
                              "       end: {force: [0, 0, -10]}}\n"
                              "discretization: {method: fem, nodes: 21}\n");
    const mf_fields *f = &s->steps[s->nstep - 1].nodes;
    /* Cubic elements: O(h^4), 3.3e-6 measured at 21 nodes. */
    mf_assert_close(-f->z[f->n - 1], ref.deflection, 1e-5, "fem cantilever tip deflection");
    mf_assert_close(f->x[f->n - 1], ref.x, 1e-5, "fem cantilever tip x");
    mf_solver_free(s);

    mf_catenary c;
    mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &c);
    s = solve_text("rod: {length: 100, EI: 0, EA: 1e7, weight: 100}\n"
                   "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
                   "discretization: {method: fem, nodes: 41}\n"
                   "analysis: {steps: 1}\n");
    const mf_step *st = &s->steps[s->nstep - 1];
    double Tmax = hypot(c.H, c.Va);
    mf_assert_close(-st->reaction[0][0], c.H, 1e-6 * Tmax, "fem catenary H");
    mf_assert_close(st->reaction[1][2], c.Va + 1e4, 1e-6 * Tmax, "fem catenary end V");
    /* Bubnov-Galerkin with value functions summing to one: exact balance. */
    mf_assert_close(st->reaction[0][2] + st->reaction[1][2], 1e4, 1e-9 * 1e4, "fem balance");
    mf_solver_free(s);
}

static double pinned_shortening_error(const char *method, int nodes, int *equations)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends: {start: {position: [0, 0, 0], fixed: xz},\n"
             "       end: {position: [1, 0, 0], fixed: z, force: [%.17g, 0, 0]}}\n"
             "point_loads: [{s: 0.5, force: [0, 0, %.17g]}]\n"
             "discretization: {method: %s, nodes: %d}\n"
             "analysis: {steps: 20}\n"
             "stages: [{steps: 1, set: {point_loads.0.force: [0, 0, 0]}}]\n",
             -2.541 * PI * PI, 0.01 * PI * PI, method, nodes);
    mf_solver *s = solve_text(yaml);
    const mf_fields *f = &s->steps[s->nstep - 1].nodes;
    mf_elastica_pinned ref;
    mf_elastica_pinned_solve(2.541, &ref);
    double e = fabs(1 - (f->x[f->n - 1] - f->x[0]) - ref.shortening);
    *equations = s->p.lay.ndof;
    mf_solver_free(s);
    return e;
}

/* Issue 3's question at 21 nodes on the pinned column at P/Pcr = 2.541: lrpim must use fewer
 * equations than fem (5N against 6N - 1 planar), and here it is also far more accurate. */
static void lrpim_should_use_fewer_equations_than_fem_and_be_more_accurate(void **state)
{
    (void)state;
    int ql, qf;
    double el = pinned_shortening_error("lrpim", 21, &ql);
    double ef = pinned_shortening_error("fem", 21, &qf);
    print_message("pinned P/Pcr = 2.541, 21 nodes: lrpim %d equations, error %.2e; fem %d "
                  "equations, error %.2e\n",
                  ql, el, qf, ef);
    assert_int_equal(ql, 5 * 21);
    assert_int_equal(qf, 6 * 21 - 1);
    assert_true(el < ef);
    /* fem converges at order 4: error 1.8e-4 at 21 nodes, 1.2e-5 at 41. */
    assert_true(ef < 5e-4);
    double ef41 = pinned_shortening_error("fem", 41, &qf);
    double order = log(ef / ef41) / log(2.0);
    print_message("fem 21 -> 41 nodes: error %.2e -> %.2e, order %.2f\n", ef, ef41, order);
    assert_true(order > 3.5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fem_should_count_6n_minus_1_planar_and_8n_minus_1_3d_equations),
        cmocka_unit_test(fem_tangent_should_match_finite_differences_and_be_symmetric),
        cmocka_unit_test(fem_should_match_the_cantilever_and_the_catenary),
        cmocka_unit_test(lrpim_should_use_fewer_equations_than_fem_and_be_more_accurate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
