/* The error estimate (src/solver/estimate.c, docs/accuracy.md "Error estimate") against the true
 * error of every reference case. References: closed forms of src/analytic (Irvine's catenary,
 * segcat for the segmented and the clump lines, the shooting solution of the imperfect pinned
 * column), the same model on 8 (n - 1) + 1 nodes, or the same model on nodes adapted to a
 * tolerance far below the error measured; a solved reference's own estimate must be below a tenth
 * of the error it measures (or null, or the floor: below what it sees). The effectivity estimate /
 * true error must lie in [0.5, 5] for the position, the tension and the reactions wherever the true
 * error is above 1e-9 (MEASURABLE), on every case; below 1e-9 the estimate must be below 1e-8 or
 * null. Run with the argument "slow" (ctest test_estimate_slow, label slow): the finer lazy
 * wave. */
#include "support.h"

#include "analytic/analytic.h"
#include "analytic/beam_column.h"
#include "analytic/segcat.h"
#include "solver/adapt.h"
#include "solver/record.h"
#include "solver/estimate.h"
#include "io/result.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const NAME[3] = {"position", "tension", "reactions"};

/* A reference: the position and the tension at s (at(ctx, ...)), and the supports' reactions on
 * the rod (model axes). */
typedef void (*ref_fn)(void *ctx, double s, double r[3], double *T);

/* The true errors of step st, normalized as the estimate's: the largest distance of the nodes
 * from the reference over L, the largest tension error over the largest |T| at the nodes, the
 * largest reaction error over the largest reaction component. */
static void true_errors(const mf_step *st, double L, ref_fn at, void *ctx, const double (*R)[3],
                        double e[3])
{
    const mf_fields *f = &st->nodes;
    double dp = 0, dt = 0, tmax = 0, dr = 0, rmax = 0;
    for (int i = 0; i < f->n; i++) {
        double r[3], T;
        at(ctx, f->s[i], r, &T);
        dp = fmax(dp, hypot(hypot(f->x[i] - r[0], f->y[i] - r[1]), f->z[i] - r[2]));
        dt = fmax(dt, fabs(f->tension[i] - T));
        tmax = fmax(tmax, fabs(f->tension[i]));
    }
    for (int k = 0; k < st->nsupport; k++)
        for (int c = 0; c < 3; c++) {
            dr = fmax(dr, fabs(st->reaction[k][c] - R[k][c]));
            rmax = fmax(rmax, fabs(st->reaction[k][c]));
        }
    e[0] = dp / L;
    e[1] = dt / tmax;
    e[2] = dr / rmax;
}

/* Differences below 10 times Newton's tolerance (1e-10 here) are reported as null: the true error
 * must then be below 1e-8 (a hundred times that floor). */
#define NULL_BOUND 1e-8
#define MEASURABLE 1e-9

/* The effectivity's bounds, on every case. */
#define LOWER 0.5
#define UPPER 5.0

/* Every case of a test is printed before the test fails (bad: a bound was broken). */
static int bad;
static void end_cases(void)
{
    int b = bad;
    bad = 0;
    if (b) fail();
}

/* Checks and prints the effectivities of step st's estimate against the true errors e: within
 * [LOWER, UPPER], or null with a true error below NULL_BOUND; below MEASURABLE no ratio means
 * anything and the estimate must be small or null. */
static void check_effectivity(const char *what, int nodes, const mf_step *st, const double e[3])
{
    for (int q = 0; q < 3; q++) {
        double est = st->error_estimate[q], eff = est / e[q];
        print_message("%-34s %4d nodes  %-9s estimate %.3e  true %.3e  effectivity %.2f\n", what,
                      nodes, NAME[q], est, e[q], eff);
        char w[160];
        snprintf(w, sizeof w, "%s, %d nodes: %s effectivity in [%g, %g]", what, nodes, NAME[q],
                 LOWER, UPPER);
        if (e[q] < MEASURABLE) {
            if (!isnan(est)) mf_assert_close(est, 0.0, NULL_BOUND, w);
            continue;
        }
        if (isnan(est)) {
            if (e[q] > NULL_BOUND) {
                print_error("%s, %d nodes: %s null, true error %g not below %g\n", what, nodes,
                            NAME[q], e[q], NULL_BOUND);
                bad = 1;
            }
            continue;
        }
        if (!(eff >= LOWER && eff <= UPPER)) {
            print_error("%s: %g\n", w, eff);
            bad = 1;
        }
    }
}

/* The model of yaml_fmt with its discretization ("%s") disc, solved: plainly, or adapted when
 * disc has a tolerance (mf_adapt_solve). */
static mf_solver *solve_disc(const char *yaml_fmt, const char *disc)
{
    char yaml[4096];
    snprintf(yaml, sizeof yaml, yaml_fmt, disc);
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    memset(&err, 0, sizeof err);
    m->analysis.allow_unstable = 1;
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    int rc = mf_adapt_solve(&s, &err);
    if (rc != MF_OK) print_error("reference: rc %d: %s %s\n", rc, err.message, s->failure.reason);
    assert_int_equal(rc, MF_OK);
    assert_int_equal(mf_record_complete(s), MF_OK);
    return s;
}

static mf_solver *solve_nodes(const char *yaml_fmt, int nodes)
{
    char disc[64];
    snprintf(disc, sizeof disc, "nodes: %d", nodes);
    return solve_disc(yaml_fmt, disc);
}

/* The last step of s against reference (at, ctx, R). */
static void closed_case(const char *what, mf_solver *s, ref_fn at, void *ctx,
                        const double (*R)[3])
{
    const mf_step *st = &s->steps[s->nstep - 1];
    double e[3];
    true_errors(st, s->p.L, at, ctx, R, e);
    check_effectivity(what, st->nodes.n, st, e);
}

/* ---- a solved reference ------------------------------------------------------------------- */

static void solved_at(void *ctx, double s, double r[3], double *T)
{
    mf_fields out;
    assert_int_equal(mf_solver_fields(ctx, 1, &s, &out), MF_OK);
    r[0] = out.x[0];
    r[1] = out.y[0];
    r[2] = out.z[0];
    *T = out.tension[0];
    mf_fields_free(&out);
}

/* The last step of s against the last step of reference r, whose own estimate must be below a
 * tenth of each measurable error, or null, or the floor (10 times Newton's tolerance: where
 * every difference is below it, estimate.c reports it, an error below what it sees). */
static void solved_compare(const char *what, mf_solver *s, mf_solver *r)
{
    const mf_step *st = &s->steps[s->nstep - 1], *rt = &r->steps[r->nstep - 1];
    double e[3], floor = fmax(10.0 * r->m->analysis.tolerance, 1e-13);
    true_errors(st, s->p.L, solved_at, r, (const double(*)[3])rt->reaction, e);
    for (int q = 0; q < 3; q++) {
        print_message("  reference %d nodes: %s estimate %.2e\n", r->p.basis->nnodes, NAME[q],
                      rt->error_estimate[q]);
        if (isfinite(rt->error_estimate[q]) && rt->error_estimate[q] > floor &&
            e[q] >= MEASURABLE && !(rt->error_estimate[q] < 0.1 * e[q])) {
            print_error("reference's own estimate not below a tenth of the error %.2e\n", e[q]);
            bad = 1;
        }
    }
    check_effectivity(what, st->nodes.n, st, e);
}

/* The model on `nodes` against reference r. */
static void solved_case(const char *what, const char *yaml_fmt, int nodes, mf_solver *r)
{
    mf_solver *s = solve_nodes(yaml_fmt, nodes);
    solved_compare(what, s, r);
    mf_solver_free(s);
}

/* The model on `nodes` against itself on 8 (nodes - 1) + 1. */
static void fine_case(const char *what, const char *yaml_fmt, int nodes)
{
    mf_solver *r = solve_nodes(yaml_fmt, 8 * (nodes - 1) + 1);
    solved_case(what, yaml_fmt, nodes, r);
    mf_solver_free(r);
}

/* ---- the elastic catenary, closed form --------------------------------------------------- */

static void catenary_at(void *ctx, double s, double r[3], double *T)
{
    mf_catenary_eval(ctx, s, &r[0], &r[2], T);
    r[1] = 0.0;
}

/* examples/catenary.yaml (L = 100, w = 100, EA = 1e7, supports 80 m apart) on 11, 21, 41 nodes. */
static void catenary_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    mf_catenary ref;
    assert_int_equal(mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &ref), 0);
    /* Reaction of the support on the rod: -F(0) at the start, F(L) at the end. */
    const double R[2][3] = {{-ref.H, 0, -ref.Va}, {ref.H, 0, ref.Va + 100 * 100}};
    const int nodes[] = {11, 21, 41};
    for (int k = 0; k < 3; k++) {
        char set[64];
        snprintf(set, sizeof set, "discretization.nodes=%d", nodes[k]);
        const char *sets[] = {set};
        mf_error err;
        memset(&err, 0, sizeof err);
        mf_model *m = mf_model_read(mf_test_path("examples/catenary.yaml"), 1, sets, &err);
        assert_non_null(m);
        mf_solver *s = mf_test_solve_model(m);
        assert_int_equal(mf_record_complete(s), MF_OK);
        closed_case("catenary (Irvine)", s, catenary_at, &ref, R);
        mf_solver_free(s);
        mf_model_free(m);
    }
    end_cases();
}

/* ---- segcat: the chain-wire-chain and the clump ------------------------------------------- */

typedef struct {
    mf_segcat_line line;
    mf_segcat c;
} segcat_ref;

/* At a point force |F| of the mean of its two sides' forces (as the solver reports a cable's
 * tension there, docs/accuracy.md "A cable's kink"). */
static void segcat_at(void *ctx, double s, double r[3], double *T)
{
    const segcat_ref *g = ctx;
    assert_int_equal(mf_segcat_eval(&g->line, &g->c, s, &r[0], &r[2], T), MF_OK);
    r[1] = 0.0;
    for (int j = 0; j < g->line.npoint; j++)
        if (s == g->line.s_point[j]) {
            double Fx, Fz, Gx, Gz;
            assert_int_equal(mf_segcat_force(&g->line, &g->c, s, &Fx, &Fz), MF_OK);
            assert_int_equal(mf_segcat_force(&g->line, &g->c, s + 1e-9, &Gx, &Gz), MF_OK);
            *T = hypot(0.5 * (Fx + Gx), 0.5 * (Fz + Gz));
        }
}

static void segcat_case(const char *what, const char *yaml_fmt, const char *disc,
                        const mf_segcat_line *line, double X, double Z)
{
    segcat_ref g = {*line, {0, 0, 0, 0, 0, 0, 0}};
    assert_int_equal(mf_segcat_solve(line, X, Z, &g.c), MF_OK);
    const double R[2][3] = {{-g.c.H, 0, -g.c.Va}, {g.c.H, 0, g.c.Vb}};
    mf_solver *s = solve_disc(yaml_fmt, disc);
    closed_case(what, s, segcat_at, &g, R);
    mf_solver_free(s);
}

static const char CHAIN_WIRE_CHAIN[] =
    "rod:\n  segments:\n"
    "    - {length: 60, EA: 7.5e8, EI: 0, weight: 1200}\n"
    "    - {length: 400, EA: 1.2e8, EI: 0, weight: 40}\n"
    "    - {length: 40, EA: 7.5e8, EI: 0, weight: 1200}\n"
    "ends: {start: {position: [0, 0, 0]}, end: {position: [400, 0, 200]}}\n"
    "discretization: {%s}\n"
    "analysis: {steps: 2}\n";

/* tests/test_segments_validation.c's chain-wire-chain (60 + 400 + 40 m) to (400, 200), segcat:
 * on 151 nodes the 40 m end segment has 12 intervals. */
static void segmented_line_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    const double L[3] = {60, 400, 40}, w[3] = {1200, 40, 1200}, EA[3] = {7.5e8, 1.2e8, 7.5e8};
    const mf_segcat_line line = {3, L, w, EA, 0, NULL, NULL};
    segcat_case("chain-wire-chain (segcat)", CHAIN_WIRE_CHAIN, "nodes: 151", &line, 400, 200);
    segcat_case("chain-wire-chain (segcat)", CHAIN_WIRE_CHAIN, "nodes: 251", &line, 400, 200);
    end_cases();
}

static const char CLUMP[] = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                            "ends: {start: {position: [0, 0, 0]}, end: {position: [100, 0, 20]}}\n"
                            "point_loads: [{s: 60, force: [0, 0, -20000]}]\n"
                            "discretization: {%s}\n"
                            "analysis: {steps: 2}\n";

/* tests/test_adapt.c's clump: 20 kN at s = 60 on a 150 m catenary (w = 100, EA = 1e7) to
 * (100, 20), a cable's kink; on even nodes and on nodes graded to the kink. */
static void clump_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    const double L[1] = {150}, w[1] = {100}, EA[1] = {1e7}, sp[1] = {60}, F[1] = {-20000};
    const mf_segcat_line line = {1, L, w, EA, 1, sp, F};
    segcat_case("clump (segcat)", CLUMP, "nodes: 21", &line, 100, 20);
    segcat_case("clump (segcat)", CLUMP, "nodes: 41", &line, 100, 20);
    segcat_case("clump (segcat)", CLUMP, "nodes: 81", &line, 100, 20);
    segcat_case("clump graded 0.1 m (segcat)", CLUMP,
                "nodes: 61, refine: [{s: 60, spacing: 0.1}]", &line, 100, 20);
    segcat_case("clump adapted 1e-6 (segcat)", CLUMP, "nodes: 21, tolerance: 1e-6", &line, 100,
                20);
    end_cases();
}

/* ---- the imperfect pinned column, shooting ------------------------------------------------ */

#define PI 3.14159265358979323846

typedef struct {
    double P, Q;
    mf_column c;
} column_ref;

/* The internal force (-P, 0, -Rz) before the mid-span load Q, (-P, 0, -Rz - Q) after (the mean
 * at it); T = F . t. */
static void column_at(void *ctx, double s, double r[3], double *T)
{
    const column_ref *g = ctx;
    double th;
    assert_int_equal(mf_column_eval(MF_COLUMN_PINNED, g->P, g->Q, &g->c, s, &r[0], &r[2], &th),
                     MF_OK);
    r[1] = 0.0;
    double Fz = -g->c.Rz - (s > 0.5 ? g->Q : s == 0.5 ? 0.5 * g->Q : 0.0);
    *T = -g->P * cos(th) + Fz * sin(th);
}

static const char COLUMN[] = "rod: {length: 1, EI: 1, EA: .inf}\n"
                             "ends:\n"
                             "  start: {position: [0, 0, 0], fixed: xz}\n"
                             "  end: {position: [1, 0, 0], fixed: z, force: [%.17g, 0, 0]}\n"
                             "point_loads: [{s: 0.5, force: [0, 0, %.17g]}]\n"
                             "discretization: {%%s}\n";

/* The pinned column of tests/test_branch.c (L = EI = 1, EA = .inf) at 1.5 Pcr with a mid-span
 * lateral load 0.01 (post-buckled: mid-span deflection 0.3 L), against mf_column_solve. */
static void buckled_column_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    column_ref g = {1.5 * PI * PI, 0.01, {0, 0, 0, 0, 0, 0, 0}};
    assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, g.P, g.Q, 50, &g.c), MF_OK);
    const double R[2][3] = {{g.P, 0, g.c.Rz}, {0, 0, -g.Q - g.c.Rz}};
    char fmt[1024];
    snprintf(fmt, sizeof fmt, COLUMN, -g.P, g.Q);
    const int nodes[] = {21, 41};
    for (int k = 0; k < 2; k++) {
        mf_solver *s = solve_nodes(fmt, nodes[k]);
        closed_case("column 1.5 Pcr, Q 0.01 (shooting)", s, column_at, &g, R);
        mf_solver_free(s);
    }
    end_cases();
}

/* A straight column's exact state (the pinned column at 0.5 Pcr, no lateral load: straight, its
 * tension -P everywhere, on every level): every difference of the coarse levels is below the
 * floor, 10 times Newton's tolerance. The estimate is that floor for the position, not null in
 * every component, which the adaptive loop reads as a failed estimate (examples/snap_through.yaml
 * at tolerance 1e-6, its first static steps all but straight, ended NOT MET so); the true error
 * is rounding. */
static void straight_column_estimate_should_be_the_floor_not_none(void **state)
{
    (void)state;
    double P = 0.5 * PI * PI;
    char fmt[1024];
    snprintf(fmt, sizeof fmt, COLUMN, -P, 0.0);
    mf_solver *s = solve_nodes(fmt, 21);
    const mf_step *st = &s->steps[s->nstep - 1];
    double floor = fmax(10.0 * s->m->analysis.tolerance, 1e-13), worst = 0.0;
    for (int i = 0; i < st->nodes.n; i++)
        worst = fmax(worst, fmax(fabs(st->nodes.z[i]), fabs(st->nodes.tension[i] + P) / P));
    print_message("  straight column: estimate %.3g %.3g %.3g, floor %.3g, true error %.3g\n",
                  st->error_estimate[0], st->error_estimate[1], st->error_estimate[2], floor,
                  worst);
    assert_true(st->error_estimate[0] == floor);
    assert_true(isnan(st->error_estimate[1]) && isnan(st->error_estimate[2]));
    assert_true(worst < floor);
    mf_solver_free(s);
}

/* ---- the same model on finer nodes -------------------------------------------------------- */

/* The cantilever of tests/test_validation.c (EI = 1, L = 1, inextensible) under a transverse
 * dead tip load P L^2/EI = 5: large deflection, bending everywhere. */
static void cantilever_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 1, EI: 1, EA: .inf}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                       "  end: {force: [0, 0, -5]}\n"
                       "discretization: {%s}\n"
                       "analysis: {steps: 5}\n";
    fine_case("cantilever PL^2/EI = 5", yaml, 11);
    fine_case("cantilever PL^2/EI = 5", yaml, 21);
    end_cases();
}

/* tests/test_end_tension.c's hanging riser clamped along (0.6, 0, -0.8) (EI 1e6, EA 1e9, w 500,
 * L 200): a bending layer of 3.5 m at the clamp. */
static void riser_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 200, EI: 1.0e6, EA: 1.0e9, weight: 500}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, 0], tangent: [0.6, 0, -0.8]}\n"
                       "discretization: {%s}\n"
                       "analysis: {steps: 4}\n";
    mf_solver *r = solve_disc(yaml, "nodes: 21, tolerance: 1e-8");
    solved_case("riser clamped (0.6, 0, -0.8)", yaml, 21, r);
    solved_case("riser clamped (0.6, 0, -0.8)", yaml, 41, r);
    solved_case("riser clamped (0.6, 0, -0.8)", yaml, 81, r);
    mf_solver_free(r);
    end_cases();
}

/* The laid line of tests/test_seabed.c (anchor on the seabed, fairlead at (120, 50), L0 = 150,
 * w = 100, EA = 1e7) at k = 1e5, 1e7, 1e9 on even nodes and on nodes adapted to 1e-5 and 1e-6,
 * against the same model adapted to 1e-8 (568, 799 and 816 nodes graded to the touchdown and
 * the anchor; test_adapt.c checks such sets against the closed-form laid catenary and nodes
 * graded to an eighth of the bed's layer). */
static const char LAID[] = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                           "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                           "seabed: {z: 0, stiffness: %g}\n"
                           "discretization: {%%s}\n"
                           "analysis: {steps: 1}\n";

/* Within [0.5, 5] too (before, on even nodes, up to 10 and 125 times the position's and the
 * tension's error, and the anchor's vertical reaction missed on adapted sets, 0.03): the anchor's
 * vertical reaction and tension are estimated against the first integral of the cable's balance
 * (mf_estimate_resting), an unresolved contact layer against the same nodes with it resolved
 * (estimate.c, layered_estimate). */

static void laid_cases(double k, int n, const int *nodes, int na, const double *tols)
{
    char fmt[1024], what[64];
    snprintf(fmt, sizeof fmt, LAID, k);
    snprintf(what, sizeof what, "laid catenary, k = %g", k);
    mf_solver *r = solve_disc(fmt, "nodes: 41, tolerance: 1e-8");
    for (int i = 0; i < n; i++)
        solved_case(what, fmt, nodes[i], r);
    for (int i = 0; i < na; i++) {
        char disc[64], w2[96];
        snprintf(disc, sizeof disc, "nodes: 41, tolerance: %g", tols[i]);
        snprintf(w2, sizeof w2, "%s adapted %g", what, tols[i]);
        mf_solver *s = solve_disc(fmt, disc);
        solved_compare(w2, s, r);
        mf_solver_free(s);
    }
    mf_solver_free(r);
}


static void laid_line_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    const int nodes[] = {41, 81, 161};
    const double tols[] = {1e-5, 1e-6};
    laid_cases(1e5, 3, nodes, 2, tols);
    laid_cases(1e7, 3, nodes, 2, tols);
    laid_cases(1e9, 3, nodes, 2, tols);
    end_cases();
}

/* The preview (mf_estimate_preview: adapt.c's passes that cannot meet their tolerance) of the
 * laid line on k = 1e9 and 41 even nodes, whose touchdown and resting layers the nodes do not
 * resolve: with the resting end's first integral above `above` it is that part alone, the
 * estimate's own (the same number: it dominates there), with no coarse level solved (position
 * and tension null); with above = 0 the plain levels' at order 1, a number for every quantity.
 * Each marks the step previewed; on an adaptive pass (estimate_preview > 0) mf_estimate_step
 * previews the unresolved step, and not the same line on nodes that resolve it (the k = 1e5
 * line adapted to 1e-7). */
static void preview_should_skip_what_cannot_decide(void **state)
{
    (void)state;
    char fmt[1024];
    snprintf(fmt, sizeof fmt, LAID, 1e9);
    mf_solver *s = solve_nodes(fmt, 41);
    mf_step *st = &s->steps[s->nstep - 1];
    double full[3], cut[3], plain[3];
    assert_int_equal(mf_estimate_step(s, st, full), MF_OK);
    assert_int_equal(st->previewed, 0);
    assert_int_equal(mf_estimate_preview(s, st, 1e-7, cut), MF_OK);
    assert_int_equal(st->previewed, 1);
    assert_int_equal(mf_estimate_preview(s, st, 0.0, plain), MF_OK);
    for (int q = 0; q < 3; q++)
        print_message("  %s: estimate %.3g, preview above 1e-7 %.3g, above 0 %.3g\n", NAME[q],
                      full[q], cut[q], plain[q]);
    assert_true(isnan(cut[0]) && isnan(cut[1]));
    assert_true(full[2] > 1e-4);
    mf_assert_rel(cut[2], full[2], 1e-12, 0.0, "the resting end's part");
    for (int q = 0; q < 3; q++)
        assert_true(isfinite(plain[q]) && plain[q] > 0.0);
    s->estimate_preview = 1e-7;
    double again[3];
    st->previewed = 0;
    assert_int_equal(mf_estimate_step(s, st, again), MF_OK);
    assert_int_equal(st->previewed, 1);
    mf_assert_rel(again[2], cut[2], 1e-12, 0.0, "an adaptive pass's estimate");
    mf_solver_free(s);
    char soft[1024];
    snprintf(soft, sizeof soft, LAID, 1e5);
    s = solve_disc(soft, "nodes: 41, tolerance: 1e-7");
    st = &s->steps[s->nstep - 1];
    assert_int_equal(st->previewed, 0);
    s->estimate_preview = 1e-7;
    assert_int_equal(mf_estimate_step(s, st, again), MF_OK);
    assert_int_equal(st->previewed, 0);
    for (int q = 0; q < 3; q++)
        assert_int_equal(isnan(again[q]), isnan(st->error_estimate[q]));
    mf_solver_free(s);
}

/* An example file solved with the --set overrides sets[0..nset-1]: plainly, or adapted when
 * they give a tolerance. */
static mf_solver *solve_example(const char *path, int nset, const char *const *sets)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_read(mf_test_path(path), nset, sets, &err);
    assert_non_null(m);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    assert_int_equal(mf_adapt_solve(&s, &err), MF_OK);
    assert_int_equal(mf_record_complete(s), MF_OK);
    return s;
}

/* examples/lazy_wave.yaml (a riser with EI, touching down on a bed of k = 1e6, in a sheared
 * current) on `nodes`, against itself on 8 (nodes - 1) + 1. */
static void lazy_wave_case(int nodes)
{
    char set[2][64];
    snprintf(set[0], sizeof set[0], "discretization.nodes=%d", nodes);
    snprintf(set[1], sizeof set[1], "discretization.nodes=%d", 8 * (nodes - 1) + 1);
    const char *a[1] = {set[0]}, *b[1] = {set[1]};
    mf_solver *s = solve_example("examples/lazy_wave.yaml", 1, a);
    mf_solver *r = solve_example("examples/lazy_wave.yaml", 1, b);
    solved_compare("lazy wave (8x finer)", s, r);
    mf_solver_free(r);
    mf_solver_free(s);
    end_cases();
}

/* On its own 127 nodes (the reference 1009). */
static void lazy_wave_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    lazy_wave_case(127);
}

/* Slow: on 253 nodes (the reference 2017). */
static void finer_lazy_wave_estimate_should_be_within_0_5_to_5_of_the_true_error(void **state)
{
    (void)state;
    lazy_wave_case(253);
}

/* The summary's extremes flagged by the estimate (io/result.c, docs/accuracy.md): the default
 * catenary's maximum tension and smallest bend radius are resolved; the snag's bend radius of
 * 0.185 m at its hook (a cable's kink, where the interpolant rings) is not, while its maximum
 * tension is. */
static void summary_extremes_should_be_flagged_where_the_estimate_says_unresolved(void **state)
{
    (void)state;
    const char *models[2] = {"examples/catenary.yaml", "examples/snag.yaml"};
    const int tension[2] = {1, 1}, bend[2] = {1, 0};
    for (int k = 0; k < 2; k++) {
        mf_error err;
        memset(&err, 0, sizeof err);
        mf_model *m = mf_model_read(mf_test_path(models[k]), 0, NULL, &err);
        assert_non_null(m);
        mf_solver *s = mf_test_solve_model(m);
        assert_int_equal(mf_record_complete(s), MF_OK);
        mf_summary sum;
        mf_result_summary(s, &sum);
        print_message("%s: max tension %.6g resolved %d; min bend radius %.6g resolved %d\n",
                      models[k], sum.max_tension, sum.max_tension_resolved, sum.min_bend_radius,
                      sum.min_bend_radius_resolved);
        assert_int_equal(sum.max_tension_resolved, tension[k]);
        assert_int_equal(sum.min_bend_radius_resolved, bend[k]);
        mf_solver_free(s);
        mf_model_free(m);
    }
}

int main(int argc, char **argv)
{
    const struct CMUnitTest fast[] = {
        cmocka_unit_test(catenary_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(cantilever_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(segmented_line_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(clump_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(buckled_column_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(straight_column_estimate_should_be_the_floor_not_none),
        cmocka_unit_test(riser_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(laid_line_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(lazy_wave_estimate_should_be_within_0_5_to_5_of_the_true_error),
        cmocka_unit_test(summary_extremes_should_be_flagged_where_the_estimate_says_unresolved),
        cmocka_unit_test(preview_should_skip_what_cannot_decide),
    };
    const struct CMUnitTest slow[] = {
        cmocka_unit_test(finer_lazy_wave_estimate_should_be_within_0_5_to_5_of_the_true_error),
    };
    if (argc > 1 && strcmp(argv[1], "slow") == 0) return cmocka_run_group_tests(slow, NULL, NULL);
    return cmocka_run_group_tests(fast, NULL, NULL);
}
