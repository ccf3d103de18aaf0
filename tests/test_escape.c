/* Unstable starts and shapeless slack lines (issue 11 item 4, docs/stability.md "Unstable
 * starts", README "Failures and stability"): a slack catenary started straight converges to the
 * line compressed, an unstable equilibrium; it is left along its least unstable mode for the
 * hanging catenary, which is checked against the elastic catenary of src/analytic (Irvine's,
 * mf_catenary_solve) and against the same model started from the catenary. A weightless slack
 * cable has no equilibrium shape and fails as `slack` before any step; a taut cable, a column
 * from its stable unloaded state and plain load control are left as they were. */
#include "support.h"

#include "analytic/analytic.h"
#include "solver/record.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* A line of L = 100, EA = 1e7 between [0, 0, 0] and [X, 0, 0], held in x, y and z, weight w,
 * on n nodes, with `extra` appended (more keys, or ""); EI = 0 unless `EI` sets it. */
static mf_model *line(double X, double w, int n, const char *extra, const char *EI)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 100, EI: 0, EA: 1.0e7, weight: %.17g}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], fixed: xyz}\n"
             "  end: {position: [%.17g, 0, 0], fixed: xyz}\n"
             "discretization: {nodes: %d}\n"
             "%s",
             w, X, n, extra);
    return mf_test_model(yaml, EI ? 1 : 0, &EI);
}

static mf_model *cable(double X, double w, int n, const char *extra)
{
    return line(X, w, n, extra, NULL);
}

/* The model solved as the program solves it (no analysis.allow_unstable): *rc gets the run's
 * code. */
static mf_solver *run(mf_model *m, int *rc)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    *rc = mf_solver_run(s, &err);
    return s;
}

/* mf_solver_slack of the model (freed here) set up for solving. */
static int slack_of(mf_model *m, char *why, size_t len)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    int slack = mf_solver_slack(s, why, len);
    mf_solver_free(s);
    return slack;
}

static const mf_step *last(const mf_solver *s)
{
    assert_true(s->nstep > 0);
    return &s->steps[s->nstep - 1];
}

/* The slack catenary (L = 100 between points 80 apart, w = 100) started straight, on 41 and 161
 * nodes: the first sub-step's compressed line is escaped (recorded on step 1), every step is
 * stable and in tension, and the last one is the catenary: positions within 1e-8 L and tensions
 * within 1e-8 of the largest of Irvine's elastic catenary, and within 1e-9 of the same model
 * started from the catenary. */
static void slack_catenary_started_straight_should_end_hanging(void **state)
{
    (void)state;
    mf_catenary ref;
    assert_int_equal(mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &ref), 0);
    double Tmax = sqrt(ref.H * ref.H + ref.Va * ref.Va);
    static const int nodes[] = {41, 161};
    for (int k = 0; k < 2; k++) {
        int rc, rc_cat;
        mf_solver *s = run(cable(80, 100, nodes[k], "analysis: {initial: straight}\n"), &rc);
        mf_solver *c = run(cable(80, 100, nodes[k], "analysis: {initial: catenary}\n"), &rc_cat);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(rc_cat, MF_OK);
        assert_int_equal(s->nstep, 10);
        const mf_escape *e = &s->steps[0].escape;
        assert_true(e->present);
        assert_true(e->lowest < 0.0 && e->negative > 0);
        assert_true(fabs(e->tau - 0.1) < 1e-12 && e->amplitude != 0.0);
        assert_false(c->steps[0].escape.present);
        double tmin = INFINITY;
        for (int i = 0; i < s->nstep; i++) {
            assert_int_equal(s->steps[i].stable, 1);
            if (i > 0) assert_false(s->steps[i].escape.present);
            for (int j = 0; j < s->steps[i].nodes.n; j++)
                tmin = fmin(tmin, s->steps[i].nodes.tension[j]);
        }
        const mf_fields *f = &last(s)->nodes, *g = &last(c)->nodes;
        assert_int_equal(f->n, nodes[k]);
        double pos = 0.0, ten = 0.0, same = 0.0;
        for (int j = 0; j < f->n; j++) {
            double x, z, T;
            mf_catenary_eval(&ref, f->s[j], &x, &z, &T);
            pos = fmax(pos, hypot(f->x[j] - x, f->z[j] - z) / 100.0);
            ten = fmax(ten, fabs(f->tension[j] - T) / Tmax);
            same = fmax(same, hypot(f->x[j] - g->x[j], f->z[j] - g->z[j]) / 100.0);
            same = fmax(same, fabs(f->tension[j] - g->tension[j]) / Tmax);
        }
        print_message("slack catenary started straight, %d nodes: escaped from lowest %.4g (%d "
                      "negative) at amplitude %.4g L; least tension %.6g; against Irvine: "
                      "position %.2e L, tension %.2e; against the catenary start %.2e\n",
                      nodes[k], e->lowest, e->negative, e->amplitude, tmin, pos, ten, same);
        assert_true(tmin > 0.0);
        mf_assert_close(pos, 0.0, 1e-8, "position against Irvine's catenary");
        mf_assert_close(ten, 0.0, 1e-8, "tension against Irvine's catenary");
        mf_assert_close(same, 0.0, 1e-9, "against the catenary start");
        mf_solver_free(s);
        mf_solver_free(c);
    }
}

/* The issue's slack catenary: the same line with its ends 33 apart (a stretch of 0.33 started
 * straight: compressed by 6.7 MN, 80 negative eigenvalues on 41 nodes), and 40, 50 apart, on
 * 161 nodes (41 leave the deep sag's H 1.7e-6 from Irvine's at 33 apart, 161 5e-10):
 * the start is escaped (along its least unstable mode, the compressed string's smoothest, where
 * the eigenvalue nearest zero is a stable stretch mode's; at 33 apart Newton from the
 * perturbed line fails at every amplitude and the escape is the model's catenary start), every
 * step stable, exit 0, and the last step hangs as Irvine's catenary: H to 1e-8, positions to
 * 1e-8 L, and as the same model started from the catenary to 1e-9. */
static void slack_catenary_of_the_issue_should_be_escaped(void **state)
{
    (void)state;
    static const double chord[] = {33, 40, 50};
    for (int k = 0; k < 3; k++) {
        mf_catenary ref;
        assert_int_equal(mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, chord[k], 0, &ref), 0);
        int rc;
        mf_solver *s = run(cable(chord[k], 100, 161, "analysis: {initial: straight}\n"), &rc);
        int rc_cat;
        mf_solver *c = run(cable(chord[k], 100, 161, "analysis: {initial: catenary}\n"), &rc_cat);
        assert_int_equal(rc_cat, MF_OK);
        if (rc != MF_OK) print_error("%g apart: %s: %s\n", chord[k], s->failure.kind, s->failure.reason);
        assert_int_equal(rc, MF_OK);
        const mf_escape *e = &s->steps[0].escape;
        assert_true(e->present);
        assert_true(e->lowest < 0.0 && e->negative > 0);
        for (int i = 0; i < s->nstep; i++)
            assert_int_equal(s->steps[i].stable, 1);
        const mf_step *st = last(s);
        const mf_fields *f = &st->nodes, *g = &last(c)->nodes;
        double pos = 0.0, same = 0.0;
        for (int j = 0; j < f->n; j++) {
            double x, z, T;
            mf_catenary_eval(&ref, f->s[j], &x, &z, &T);
            pos = fmax(pos, hypot(f->x[j] - x, f->z[j] - z) / 100.0);
            same = fmax(same, hypot(f->x[j] - g->x[j], f->z[j] - g->z[j]) / 100.0);
        }
        print_message("%g apart, started straight: escaped from lowest %.4g (%d negative), "
                      "amplitude %.4g L; H %.9f (Irvine %.9f), positions %.2e L, against the "
                      "catenary start %.2e L\n",
                      chord[k], e->lowest, e->negative, e->amplitude, -st->reaction[0][0], ref.H,
                      pos, same);
        mf_assert_rel(-st->reaction[0][0], ref.H, 1e-8, 0.0, "H against Irvine's catenary");
        mf_assert_close(pos, 0.0, 1e-8, "positions against Irvine's catenary");
        mf_assert_close(same, 0.0, 1e-9, "against the catenary start");
        mf_assert_rel(-st->reaction[0][0], -last(c)->reaction[0][0], 1e-9, 1e4,
                      "H against the catenary start");
        mf_solver_free(s);
        mf_solver_free(c);
    }
}

/* The same under analysis.control: load: plain load control leaves the start alone, and the run
 * ends as before on the compressed line, unstable_equilibrium. */
static void load_control_should_not_escape(void **state)
{
    (void)state;
    int rc;
    mf_solver *s = run(cable(80, 100, 41, "analysis: {initial: straight, control: load}\n"), &rc);
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_string_equal(s->failure.kind, "unstable_equilibrium");
    assert_false(s->steps[0].escape.present);
    assert_int_equal(last(s)->stable, 0);
    mf_solver_free(s);
}

/* The weightless slack cable: no step, failure slack with its reason; with a weight, a point
 * load, bending stiffness or a taut span it is not slack, and a slack span between an attachment
 * and an end is found. */
static void weightless_slack_cable_should_say_so(void **state)
{
    (void)state;
    int rc;
    mf_solver *s = run(cable(80, 0, 41, "analysis: {initial: straight}\n"), &rc);
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_int_equal(s->nstep, 0);
    assert_false(s->converged);
    assert_string_equal(s->failure.kind, "slack");
    assert_int_equal(s->failure.step, 1);
    assert_non_null(strstr(s->failure.reason, "slack between s = 0 and s = 100"));
    print_message("weightless slack cable: %s\n", s->failure.reason);
    mf_solver_free(s);

    char why[512];
    mf_model *point = cable(80, 0, 21, "point_loads: [{s: 30, force: [0, 0, -10]}]\n");
    assert_int_equal(slack_of(point, why, sizeof why), 0);
    assert_int_equal(slack_of(line(80, 0, 21, "", "rod.EI=10"), why, sizeof why), 0);
    assert_int_equal(slack_of(cable(100.5, 0, 21, ""), why, sizeof why), 0);
    /* Held at s = 50 at x = 50: the first span is taut, the second 50 long over 20. */
    mf_model *held = cable(70, 0, 21, "attachments: [{s: 50, position: [50, 0, 0], fixed: xyz}]\n");
    assert_int_equal(slack_of(held, why, sizeof why), 1);
    assert_non_null(strstr(why, "between s = 50 and s = 100"));
    /* An end that slides along x (held in y and z only), weightless: slack beyond the last
     * held point unless a force pulls the end along x or the part carries a load. */
    const char *slide[] = {"ends.end.fixed=yz"};
    assert_int_equal(slack_of(mf_test_model(
                                  "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 0}\n"
                                  "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, "
                                  "0]}}\ndiscretization: {nodes: 21}\n",
                                  1, slide),
                              why, sizeof why),
                     1);
    assert_non_null(strstr(why, "between s = 0 and s = 100"));
    assert_non_null(strstr(why, "rod's end is free"));
    const char *pulled[] = {"ends.end.fixed=yz", "ends.end.force=[10, 0, 0]"};
    assert_int_equal(slack_of(mf_test_model(
                                  "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 0}\n"
                                  "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, "
                                  "0]}}\ndiscretization: {nodes: 21}\n",
                                  2, pulled),
                              why, sizeof why),
                     0);
    /* Free beyond an attachment: the tail from it to the free end. */
    mf_model *tail = mf_test_model("rod: {length: 100, EI: 0, EA: 1.0e7, weight: 0}\n"
                                   "ends: {start: {position: [0, 0, 0]}}\n"
                                   "attachments: [{s: 60, position: [60, 0, 0]}]\n"
                                   "discretization: {nodes: 21}\n",
                                   0, NULL);
    assert_int_equal(slack_of(tail, why, sizeof why), 1);
    assert_non_null(strstr(why, "between s = 60 and s = 100"));
}

/* A taut cable started straight (ends 100.5 apart, L = 100, EA = 1e7, w = 100) is stable at
 * once: nothing is escaped, and every step equals plain load control's to 1e-12. */
static void taut_cable_should_be_untouched(void **state)
{
    (void)state;
    int rc, rc_load;
    mf_solver *s = run(cable(100.5, 100, 41, "analysis: {initial: straight}\n"), &rc);
    mf_solver *l =
        run(cable(100.5, 100, 41, "analysis: {initial: straight, control: load}\n"), &rc_load);
    assert_int_equal(rc, MF_OK);
    assert_int_equal(rc_load, MF_OK);
    assert_int_equal(s->nstep, l->nstep);
    double worst = 0.0, T = 0.0;
    for (int i = 0; i < s->nstep; i++) {
        assert_false(s->steps[i].escape.present);
        assert_int_equal(s->steps[i].stable, 1);
        assert_int_equal(s->steps[i].iterations, l->steps[i].iterations);
        const mf_fields *a = &s->steps[i].nodes, *b = &l->steps[i].nodes;
        for (int j = 0; j < a->n; j++) {
            worst = fmax(worst, hypot(a->x[j] - b->x[j], a->z[j] - b->z[j]) / 100.0);
            worst = fmax(worst, fabs(a->tension[j] - b->tension[j]) / fabs(b->tension[j]));
            T = fmax(T, b->tension[j]);
        }
    }
    print_message("taut cable: largest tension %.6g, against load control %.2e\n", T, worst);
    assert_true(T > 0.0);
    mf_assert_close(worst, 0.0, 1e-12, "taut cable against load control");
    mf_solver_free(s);
    mf_solver_free(l);
}

/* The straight pinned column (L = EI = 1, EA = .inf) under 1.5 Pcr in one load step: its
 * unloaded state is a stable equilibrium, so the step is a path from it and its straight,
 * unstable landing is not a start to escape (docs/stability.md): it is cut back as from any
 * stable step, the bifurcation bracketed and the path switched to the buckled branch (nothing
 * escaped, exit 0). Under plain load control the step stays straight and ends
 * unstable_equilibrium. */
static void column_from_stable_start_should_not_escape(void **state)
{
    (void)state;
    for (int load = 0; load < 2; load++) {
        char yaml[512];
        mf_test_pinned_column(yaml, sizeof yaml, 1.5 * PI * PI, 0.0,
                              load ? "discretization: {nodes: 41}\n"
                                     "analysis: {steps: 1, control: load}\n"
                                   : "discretization: {nodes: 41}\nanalysis: {steps: 1}\n");
        int rc;
        mf_solver *s = run(mf_test_model(yaml, 0, NULL), &rc);
        assert_int_equal(s->nstep, 1);
        assert_false(s->steps[0].escape.present);
        double zmax = 0.0;
        for (int j = 0; j < s->steps[0].nodes.n; j++)
            zmax = fmax(zmax, fabs(s->steps[0].nodes.z[j]));
        if (load) {
            assert_int_equal(rc, MF_ENOCONVERGE);
            assert_string_equal(s->failure.kind, "unstable_equilibrium");
            mf_assert_close(zmax, 0.0, 1e-12, "the column stays straight");
        } else {
            assert_int_equal(rc, MF_OK);
            assert_int_equal(s->steps[0].critical.kind, MF_CRITICAL_BIFURCATION);
            assert_true(zmax > 0.1); /* buckled: 0.3 of L at 1.5 Pcr */
        }
        mf_solver_free(s);
    }
}

/* The elastic catenary from the origin with the vertical force Va at the anchor given, its H the
 * one that puts the end at horizontal distance X (x(L) grows with H at a fixed Va). */
static mf_catenary catenary_with_Va(double Va, double X)
{
    mf_catenary c = {.L0 = 100, .w = 100, .EA = 1e7, .law = MF_LAW_HOOKE, .H = 0, .Va = Va};
    double lo = log(1e-3), hi = log(1e9), x, z, T;
    for (int it = 0; it < 200; it++) {
        c.H = exp(0.5 * (lo + hi));
        mf_catenary_eval(&c, 100, &x, &z, &T);
        if (x > X) hi = log(c.H); else lo = log(c.H);
    }
    c.H = exp(0.5 * (lo + hi));
    return c;
}

/* The same with H given, Va the one that puts the end at height Z (z(L) grows with Va). */
static mf_catenary catenary_with_H(double H, double Z)
{
    mf_catenary c = {.L0 = 100, .w = 100, .EA = 1e7, .law = MF_LAW_HOOKE, .H = H, .Va = 0};
    double lo = -1e4 - 1e6, hi = 1e6, x, z, T;
    for (int it = 0; it < 200; it++) {
        c.Va = 0.5 * (lo + hi);
        mf_catenary_eval(&c, 100, &x, &z, &T);
        if (z > Z) hi = c.Va; else lo = c.Va;
    }
    return c;
}

/* A cable (EI = 0, L = 100, w = 100, EA = 1e7, 41 nodes) held at the origin with its other end on
 * a rail, under the default `initial: auto` (a straight start has a singular first tangent):
 * the sliding end carries no force along its rail but the one applied, which is the catenary's
 * condition there. A vertical rail (planar `fixed: x`, 3D `fixed: xy` off the x-z plane) puts
 * the catenary's lowest point at the end (Va = -wL, or -(wL + 1000) pulled down by 1000 N); a
 * rail along y brings the end into the x-z plane (y = 0, the catenary to (60, -10)); a rail
 * along x pulled by 3000 N gives H = 3000. Each against the elastic catenary: the end's
 * position to 1e-7 L, the start's reaction to 1e-7 of the weight; each stable, exit 0. */
static void sliding_end_on_any_rail_should_hang_as_the_catenary_says(void **state)
{
    (void)state;
    const double wL = 1e4, X3 = sqrt(60.0 * 60.0 + 40.0 * 40.0);
    struct {
        const char *end;
        mf_catenary ref;
        double dir[2];  /* the catenary's horizontal direction (x, y) */
        double y_end;   /* where the end's y settles */
    } cases[5] = {
        {"{position: [80, 0, -10], fixed: x}", catenary_with_Va(-wL, 80), {1, 0}, 0},
        {"{position: [60, 40, -10], fixed: xy}", catenary_with_Va(-wL, X3), {60 / X3, 40 / X3},
         40},
        {"{position: [80, 0, -10], fixed: x, force: [0, 0, -1000]}",
         catenary_with_Va(-wL - 1000, 80), {1, 0}, 0},
        {"{position: [60, 40, -10], fixed: xz}", {.H = 0.0}, {1, 0}, 0},
        {"{position: [80, 0, -10], fixed: z, force: [3000, 0, 0]}", catenary_with_H(3000, -10),
         {1, 0}, 0},
    };
    assert_int_equal(mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 60, -10, &cases[3].ref), 0);
    for (int k = 0; k < 5; k++) {
        char yaml[1024];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}\n"
                 "ends:\n  start: {position: [0, 0, 0]}\n  end: %s\n"
                 "discretization: {nodes: 41}\n",
                 cases[k].end);
        int rc;
        mf_solver *s = run(mf_test_model(yaml, 0, NULL), &rc);
        if (rc != MF_OK) print_error("%s: %s: %s\n", cases[k].end, s->failure.kind, s->failure.reason);
        assert_int_equal(rc, MF_OK);
        const mf_step *st = last(s);
        assert_int_equal(st->stable, 1);
        const mf_fields *f = &st->nodes;
        const mf_catenary *c = &cases[k].ref;
        double x, z, T;
        mf_catenary_eval(c, 100, &x, &z, &T);
        double ex = f->x[f->n - 1], ey = f->y[f->n - 1], ez = f->z[f->n - 1];
        double pos = fmax(fmax(fabs(ex - x * cases[k].dir[0]), fabs(ez - z)),
                          fabs(ey - (cases[k].y_end ? x * cases[k].dir[1] : 0.0)));
        print_message("rail %s: end [%.9f, %.9f, %.9f] (catenary [%.9f, %.9f, %.9f]), H %.6f "
                      "(%.6f), start reaction z %.6f (%.6f)\n",
                      cases[k].end, ex, ey, ez, x * cases[k].dir[0],
                      cases[k].y_end ? x * cases[k].dir[1] : 0.0, z,
                      hypot(st->reaction[0][0], st->reaction[0][1]), c->H, st->reaction[0][2],
                      -c->Va);
        mf_assert_close(pos / 100.0, 0.0, 1e-7, "the end against the catenary");
        mf_assert_rel(st->reaction[0][0], -c->H * cases[k].dir[0], 1e-7, wL, "start reaction x");
        mf_assert_rel(st->reaction[0][1], -c->H * cases[k].dir[1], 1e-7, wL, "start reaction y");
        mf_assert_rel(st->reaction[0][2], -c->Va, 1e-7, wL, "start reaction z");
        mf_solver_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(slack_catenary_started_straight_should_end_hanging),
        cmocka_unit_test(load_control_should_not_escape),
        cmocka_unit_test(weightless_slack_cable_should_say_so),
        cmocka_unit_test(taut_cable_should_be_untouched),
        cmocka_unit_test(column_from_stable_start_should_not_escape),
        cmocka_unit_test(slack_catenary_of_the_issue_should_be_escaped),
        cmocka_unit_test(sliding_end_on_any_rail_should_hang_as_the_catenary_says),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
