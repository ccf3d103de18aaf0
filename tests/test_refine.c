/* discretization.refine (src/model/refine.c, docs/model-format.md "Grading by hand"): the node
 * positions against the documented rule, the refusals with their places, and a laid catenary
 * whose touchdown, refined by hand, is better resolved on fewer nodes than even ones give. */
#include "support.h"

#include "analytic/analytic.h"
#include "io/result.h"
#include "model/model.h"
#include "physics/problem.h"
#include "physics/seabed.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define Q MF_REFINE_RATIO

static int index_of(const double *s, int n, double at)
{
    for (int j = 0; j < n; j++)
        if (s[j] == at) return j;
    return -1;
}

/* Strictly increasing from exactly 0 to exactly L. */
static void expect_monotone(const double *s, int n, double L)
{
    assert_true(n >= 2);
    assert_true(s[0] == 0.0);
    assert_true(s[n - 1] == L);
    for (int j = 1; j < n; j++)
        if (!(s[j] > s[j - 1])) {
            print_error("node %d at %.17g after %.17g\n", j, s[j], s[j - 1]);
            fail();
        }
}

/* The largest ratio of neighbouring intervals, skipping those that meet at a node in `skip`. */
static double worst_ratio(const double *s, int n, const double *skip, int nskip)
{
    double worst = 1.0;
    for (int j = 1; j + 1 < n; j++) {
        int skipped = 0;
        for (int k = 0; k < nskip; k++)
            skipped |= s[j] == skip[k];
        if (skipped) continue;
        double a = s[j] - s[j - 1], b = s[j + 1] - s[j];
        worst = fmax(worst, fmax(a / b, b / a));
    }
    return worst;
}

/* The refine point is a node whose two intervals are the spacing asked for. */
static void expect_spacing_at(const double *s, int n, double p, double h, const char *what)
{
    int j = index_of(s, n, p);
    if (j < 1 || j + 1 >= n) {
        print_error("%s: %g is not an interior node\n", what, p);
        fail();
    }
    mf_assert_close(s[j] - s[j - 1], h, 1e-12, what);
    mf_assert_close(s[j + 1] - s[j], h, 1e-12, what);
}

static double *nodes_of(const char *yaml, int *n, mf_model **out)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    double *s = mf_model_nodes(m, n);
    assert_non_null(s);
    *out = m;
    return s;
}

/* ---- the rule ---------------------------------------------------------------------------------
 */

/* One line, L = 500 on 21 base nodes (25 m), refined to 1 cm at s = 250 and 1 m at s = 10: the
 * spacing at each point is its own to 1e-12, neighbouring intervals differ by at most 1.2, none
 * is longer than the base spacing nor than the growth allows (h + 0.2 d at distance d from a
 * point, d measured to the interval's near end), and the count is the grading's, far below even
 * nodes of 1 cm (50,001). */
static void graded_nodes_should_follow_the_rule(void **state)
{
    (void)state;
    mf_model *m;
    int n;
    double *s = nodes_of("rod: {length: 500, EA: 1e7, weight: 100}\n"
                         "ends: {start: {position: [0, 0, 0]}, end: {position: [400, 0, 100]}}\n"
                         "discretization:\n"
                         "  nodes: 21\n"
                         "  refine: [{s: 250, spacing: 0.01}, {s: 10, spacing: 1}]\n",
                         &n, &m);
    expect_monotone(s, n, 500.0);
    expect_spacing_at(s, n, 250.0, 0.01, "spacing at s = 250");
    expect_spacing_at(s, n, 10.0, 1.0, "spacing at s = 10");
    double worst = worst_ratio(s, n, NULL, 0);
    print_message("   %d nodes, largest neighbour ratio %.6f\n", n, worst);
    assert_true(worst <= Q * (1 + 1e-9));
    const double p[2] = {250, 10}, h[2] = {0.01, 1};
    for (int j = 1; j < n; j++) {
        double x = s[j] - s[j - 1], allowed = 25.0;
        for (int i = 0; i < 2; i++) {
            double d = s[j] <= p[i] ? p[i] - s[j] : s[j - 1] >= p[i] ? s[j - 1] - p[i] : 0;
            allowed = fmin(allowed, h[i] + (Q - 1) * d);
        }
        if (x > allowed * (1 + 1e-12)) {
            print_error("interval [%g, %g] of %g passes the grading's %g\n", s[j - 1], s[j], x,
                        allowed);
            fail();
        }
    }
    /* From 1 cm to 25 m by 1.2 takes log(2500)/log(1.2) = 43 intervals a side. */
    assert_true(n > 21 + 2 * 40 && n < 21 + 2 * 43 + 2 * 13 + 8);
    free(s);
    mf_model_free(m);
}

/* A segmented line (joints at 100 and 250), refined at a joint (5 cm) and inside a segment
 * (10 cm at 180), an attachment at 300 and a point load at 400.3: every one a node, the spacing
 * at both refine points exact, the ratio bound between the fixed nodes, every segment at least
 * the intervals its supports need, and a refine point within half its spacing of a joint put
 * on the joint. */
static void segments_attachments_and_point_loads_should_be_nodes(void **state)
{
    (void)state;
    mf_model *m;
    int n;
    const char *yaml = "rod:\n"
                       "  segments: [{length: 100, EA: 1e8, weight: 200}, {length: 150, EA: 1e7, "
                       "weight: 50}, {length: 250, EA: 1e8, weight: 200}]\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [400, 0, 100]}}\n"
                       "attachments: [{s: 300, position: [250, 0, 20]}]\n"
                       "point_loads: [{s: 400.3, force: [0, 0, -100]}]\n"
                       "discretization:\n"
                       "  refine: [{s: 100, spacing: 0.05}, {s: 180, spacing: 0.1}, {s: 250.01, "
                       "spacing: 0.5}]\n";
    double *s = nodes_of(yaml, &n, &m);
    expect_monotone(s, n, 500.0);
    const double fixed[4] = {100, 250, 300, 400.3};
    for (int k = 0; k < 4; k++)
        if (index_of(s, n, fixed[k]) < 0) {
            print_error("%g is not a node\n", fixed[k]);
            fail();
        }
    expect_spacing_at(s, n, 100.0, 0.05, "spacing at the joint s = 100");
    expect_spacing_at(s, n, 180.0, 0.1, "spacing at s = 180");
    expect_spacing_at(s, n, 250.0, 0.5, "the refine point at 250.01, on the joint at 250");
    double worst = worst_ratio(s, n, fixed, 4);
    print_message("   %d nodes (segmented default %d), largest neighbour ratio %.6f\n", n,
                  m->disc.nodes, worst);
    assert_true(worst <= Q * (1 + 1e-9));
    /* the segmented default's base spacing: 20 intervals in the shortest segment, 5 m */
    for (int j = 1; j < n; j++)
        assert_true(s[j] - s[j - 1] <= 500.0 / (m->disc.nodes - 1) * (1 + 1e-12));
    const double joint[4] = {0, 100, 250, 500};
    for (int k = 0; k < 3; k++)
        assert_true(index_of(s, n, joint[k + 1]) - index_of(s, n, joint[k]) >=
                    mf_model_min_intervals(m));
    free(s);
    mf_model_free(m);
}

/* Refine points close together and near the ends: still strictly increasing, the ends exact,
 * a point at the end itself graded from it, and a line of 2 base nodes graded at all. */
static void crowded_points_should_stay_increasing(void **state)
{
    (void)state;
    mf_model *m;
    int n;
    double *s = nodes_of("rod: {length: 10, EA: 1e7, weight: 1}\n"
                         "ends: {start: {position: [0, 0, 0]}, end: {position: [8, 0, 2]}}\n"
                         "point_loads: [{s: 5.0005, force: [0, 0, -1]}]\n"
                         "discretization:\n"
                         "  nodes: 3\n"
                         "  refine: [{s: 0, spacing: 0.001}, {s: 5, spacing: 0.01}, {s: 5.003, "
                         "spacing: 0.002}, {s: 10, spacing: 0.3}, {s: 9.9, spacing: 0.05}]\n",
                         &n, &m);
    expect_monotone(s, n, 10.0);
    mf_assert_close(s[1] - s[0], 0.001, 1e-15, "spacing at the start end");
    assert_true(index_of(s, n, 5.0005) > 0); /* the point load; the point at 5 moved onto it */
    /* 5.003: the point load lies within twice its spacing on the left, so only the right side */
    int j = index_of(s, n, 5.003);
    assert_true(j > 0);
    mf_assert_close(s[j + 1] - s[j], 0.002, 1e-12, "spacing right of s = 5.003");
    assert_true(s[j] - s[j - 1] < 0.002);
    expect_spacing_at(s, n, 9.9, 0.05, "spacing at s = 9.9");
    print_message("   %d nodes, largest neighbour ratio %.4f\n", n, worst_ratio(s, n, NULL, 0));
    free(s);
    mf_model_free(m);
}

/* A stage that pays out keeps the refine points at their s and the node count of the line as
 * read (the solver keeps its unknowns): the base spacing follows the length, and the graded set
 * still has the spacing at the point, its ends exact and the ratio bound. */
static void a_pay_out_should_keep_the_points_and_the_count(void **state)
{
    (void)state;
    mf_model *m = mf_test_model("rod: {length: 120, EA: 1e7, weight: 100}\n"
                                "ends: {start: {position: [0, 0, 0]}, end: {position: [100, 0, "
                                "50]}}\n"
                                "discretization: {nodes: 31, refine: [{s: 60, spacing: 0.02}]}\n"
                                "stages: [{steps: 2, set: {rod.length: 150}}]\n",
                                0, NULL);
    int n0, n;
    double *s0 = mf_model_nodes(m, &n0);
    assert_int_equal(n0, m->disc.refine_nodes);
    for (double L = 121; L <= 150; L += 1.0) {
        m->rod.length = L;
        assert_int_equal(mf_model_derive(m, NULL), MF_OK);
        double *s = mf_model_nodes(m, &n);
        assert_non_null(s);
        assert_int_equal(n, n0);
        expect_monotone(s, n, L);
        expect_spacing_at(s, n, 60.0, 0.02, "spacing at s = 60 after the pay-out");
        double worst = worst_ratio(s, n, NULL, 0);
        if (!(worst <= Q * (1 + 1e-9))) {
            print_error("L = %g: ratio %.15g\n", L, worst);
            for (int j = 1; j < n; j++)
                print_error("%.10g %.6g\n", s[j], s[j] - s[j - 1]);
            fail();
        }
        free(s);
    }
    free(s0);
    mf_model_free(m);
}

/* ---- refusals ---------------------------------------------------------------------------------
 */

static void expect_refused(const char *yaml, const char *where, const char *fragment)
{
    mf_error err;
    mf_model *m = mf_model_parse(yaml, strlen(yaml), "model.yaml", 0, NULL, &err);
    if (m) {
        print_error("accepted a model that should fail with '%s'\n", fragment);
        mf_model_free(m);
        fail();
    }
    if (strcmp(err.where, where) != 0 || !strstr(err.message, fragment)) {
        print_error("got      %s: error: %s\nexpected %s: error: ...%s...\n", err.where,
                    err.message, where, fragment);
        fail();
    }
}

#define HEAD                                                                                       \
    "rod: {length: 100, EA: 1e7, weight: 10}\n"                                                    \
    "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 20]}}\n"

static void bad_entries_should_be_refused_with_their_place(void **state)
{
    (void)state;
    expect_refused(HEAD "discretization:\n  refine: [{s: 120, spacing: 0.1}]\n", "model.yaml:4:16",
                   "discretization.refine.0.s = 120 is outside the rod [0, 100]");
    expect_refused(HEAD "discretization:\n  refine:\n    - {s: 10, spacing: 0.1}\n"
                        "    - {s: 20, spacing: -1}\n",
                   "model.yaml:6:24", "discretization.refine.1.spacing must be > 0 (got -1)");
    expect_refused(HEAD "discretization:\n  refine: [{s: 10, spacing: 100}]\n", "model.yaml:4:29",
                   "discretization.refine.0.spacing must be < rod.length = 100 (got 100)");
    expect_refused(HEAD "discretization:\n  refine: [{s: 10}]\n", "model.yaml:4:12",
                   "missing required key 'spacing'");
    expect_refused(HEAD "discretization:\n  refine: [{s: 10, spacing: 1, h: 2}]\n",
                   "model.yaml:4:32", "unknown key 'h' in discretization.refine.0");
    expect_refused(HEAD "discretization:\n  positions: [0, 50, 100]\n"
                        "  refine: [{s: 10, spacing: 1}]\n",
                   "model.yaml:5:11", "discretization.refine and discretization.positions are "
                                      "exclusive");
    /* at most MF_MAX_REFINE entries */
    char yaml[8192];
    int o = sprintf(yaml, HEAD "discretization:\n  refine: [");
    for (int i = 0; i <= MF_MAX_REFINE; i++)
        o += sprintf(yaml + o, "%s{s: %d, spacing: 0.5}", i ? ", " : "", i + 1);
    sprintf(yaml + o, "]\n");
    expect_refused(yaml, "model.yaml:4:11", "at most 64 (got 65)");
    /* the grading's count: 10,000,000 base nodes and a hundred thousand more */
    expect_refused("rod: {length: 1e6, EA: 1e7, weight: 10}\n"
                   "ends: {start: {position: [0, 0, 0]}, end: {position: [8e5, 0, 2e5]}}\n"
                   "discretization: {nodes: 10000000, refine: [{s: 5e5, spacing: 1e-9}]}\n",
                   "model.yaml:3:43", "discretization.refine grades to more than 10000000 nodes");
    /* a stage that hauls in past a refine point */
    expect_refused(HEAD "discretization:\n  refine: [{s: 90, spacing: 0.1}]\n"
                        "stages: [{steps: 2, set: {rod.length: 80}}]\n",
                   "model.yaml:5:26", "after stages.0: discretization.refine.0.s = 90 is outside");
}

/* --set reaches an entry's numbers; a stage does not move them. */
static void set_should_reach_an_entry(void **state)
{
    (void)state;
    const char *sets[] = {"discretization.refine.0.spacing=0.05"};
    mf_model *m = mf_test_model(HEAD "discretization: {refine: [{s: 30, spacing: 0.5}]}\n", 1, sets);
    assert_true(m->disc.refine[0].spacing == 0.05);
    int count = 0;
    assert_null(mf_model_numeric(m, "discretization.refine.0.s", &count));
    mf_model_free(m);
}

/* ---- why it matters: the laid catenary's touchdown -------------------------------------------
 */

typedef struct {
    int nodes, ntd;
    double e_tf, e_td;
} laid_run;

/* The laid line of the issue (L = 150, w = 100, EA = 1e7, anchor at the origin on the seabed,
 * fairlead at (120, 0, 50)), k = 1e7, against mf_catenary_laid_solve. */
static laid_run laid(const char *disc, const mf_catenary_laid *ref)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 150, EA: 1.0e7, weight: 100}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
             "seabed: {z: 0, stiffness: 1e7}\n"
             "discretization: %s\n"
             "analysis: {steps: 1}\n",
             disc);
    mf_solver *s = mf_test_solve(yaml);
    const mf_step *st = &s->steps[s->nstep - 1];
    laid_run r = {.nodes = s->p.basis->nnodes};
    double tf = hypot(st->reaction[1][0], st->reaction[1][2]);
    r.e_tf = fabs(tf / hypot(ref->H, ref->VF) - 1);
    double td[8];
    r.ntd = mf_test_touchdowns_in(s, 0.5 * ref->LB, 0.5 * (ref->LB + 150), 1e-3, td, 8);
    r.e_td = r.ntd >= 1 ? fabs(td[0] - ref->LB) : INFINITY;
    mf_solver_free(s);
    return r;
}

/* Refining by hand around the analytic touchdown (5 mm there) on 21 base nodes gives a single
 * touchdown near its place and a fairlead tension closer than even nodes of about the same
 * count and more. */
static void refining_the_touchdown_should_beat_even_nodes(void **state)
{
    (void)state;
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50, &ref), 0);
    char disc[128];
    snprintf(disc, sizeof disc, "{nodes: 21, refine: [{s: %.17g, spacing: 0.005}]}", ref.LB);
    laid_run g = laid(disc, &ref);
    snprintf(disc, sizeof disc, "{nodes: %d}", g.nodes);
    laid_run e = laid(disc, &ref);
    snprintf(disc, sizeof disc, "{nodes: %d}", 2 * g.nodes);
    laid_run e2 = laid(disc, &ref);
    print_message("   nodes   touchdowns   touchdown error (m)   fairlead tension error\n");
    print_message("   %5d   %d            %.3e             %.3e   (refined)\n", g.nodes, g.ntd,
                  g.e_td, g.e_tf);
    print_message("   %5d   %d            %.3e             %.3e   (even)\n", e.nodes, e.ntd, e.e_td,
                  e.e_tf);
    print_message("   %5d   %d            %.3e             %.3e   (even)\n", e2.nodes, e2.ntd,
                  e2.e_td, e2.e_tf);
    assert_int_equal(g.ntd, 1);
    assert_true(g.e_td < 0.05);
    assert_true(g.e_td < e.e_td / 10);
    assert_true(g.e_td < e2.e_td / 5);
    assert_true(g.e_tf < e.e_tf / 10);
}

/* The pay-out, a seabed line paid out from 140 to 150 m (fairlead at (120, 0, 50); the
 * issue's 120 m start is shorter than the chord, 130 m, and does not pass a stage on even nodes either):
 * refined at the final touchdown on 21 base nodes, it ends on the laid catenary's fairlead
 * tension closer than even nodes of the same count (the issue: 1.8e-3 on 61 even nodes). */
static laid_run paid_out(const char *disc, const mf_catenary_laid *ref)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 140, EA: 1.0e7, weight: 100}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
             "seabed: {z: 0, stiffness: 1e7}\n"
             "discretization: %s\n"
             "analysis: {steps: 2}\n"
             "stages: [{steps: 6, set: {rod.length: 150}}]\n",
             disc);
    mf_solver *s = mf_test_solve(yaml);
    const mf_step *st = &s->steps[s->nstep - 1];
    laid_run r = {.nodes = s->p.basis->nnodes};
    r.e_tf = fabs(hypot(st->reaction[1][0], st->reaction[1][2]) / hypot(ref->H, ref->VF) - 1);
    mf_solver_free(s);
    return r;
}

static void a_paid_out_laid_line_should_end_on_the_catenary(void **state)
{
    (void)state;
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50, &ref), 0);
    char disc[128];
    snprintf(disc, sizeof disc, "{nodes: 21, refine: [{s: %.17g, spacing: 0.005}]}", ref.LB);
    laid_run g = paid_out(disc, &ref);
    snprintf(disc, sizeof disc, "{nodes: %d}", g.nodes);
    laid_run e = paid_out(disc, &ref);
    print_message("   pay-out 140 -> 150: fairlead tension error %.3e refined, %.3e on %d even\n",
                  g.e_tf, e.e_tf, e.nodes);
    assert_true(g.e_tf < 1e-6);
    assert_true(g.e_tf < e.e_tf / 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(graded_nodes_should_follow_the_rule),
        cmocka_unit_test(segments_attachments_and_point_loads_should_be_nodes),
        cmocka_unit_test(crowded_points_should_stay_increasing),
        cmocka_unit_test(a_pay_out_should_keep_the_points_and_the_count),
        cmocka_unit_test(a_paid_out_laid_line_should_end_on_the_catenary),
        cmocka_unit_test(bad_entries_should_be_refused_with_their_place),
        cmocka_unit_test(set_should_reach_an_entry),
        cmocka_unit_test(refining_the_touchdown_should_beat_even_nodes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
