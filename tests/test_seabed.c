/* Seabed contact against independent references (docs/formulation.md §10, §13.3, §13.4): the
 * mid-span lift of a seabed cable (the §13.4 table, first reproduced by src/analytic, then the
 * solver on graded nodes), the laid catenary's error shrinking as the penalty seabed stiffens,
 * stiff seabeds (1e7 .. 1e9 N/m/m) converging on the examples, LRPIM and the finite element
 * agreeing on a frictionless snag whose horizontal reactions balance at every step, and the trawl
 * example. */
#include "support.h"

#include "analytic/analytic.h"
#include "io/result.h"
#include "model/model.h"
#include "physics/fields.h"
#include "physics/problem.h"
#include "physics/seabed.h"
#include "solver/record.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers -------------------------------------------------------------------------------- */

/* Node positions on [0, L] graded toward centres c_i: the spacing at s is
 * min(hmax, min_i(h_i + growth |s - c_i|)), so neighbouring spacings differ by about `growth`
 * (a smooth grading: abrupt ones upset the RBF supports). Caller frees; *n receives the count. */
typedef struct {
    double c, h;
} grade_centre;

static double *graded_nodes(double L, double hmax, double growth, int nc, const grade_centre *gc,
                            int *n)
{
    enum { M = 200000 };
    double *cum = malloc(sizeof(double) * (M + 1));
    assert_non_null(cum);
    cum[0] = 0.0;
    for (int i = 1; i <= M; i++) {
        double s = L * (i - 0.5) / M, h = hmax;
        for (int k = 0; k < nc; k++)
            h = fmin(h, gc[k].h + growth * fabs(s - gc[k].c));
        cum[i] = cum[i - 1] + (L / M) / h;
    }
    int intervals = (int)ceil(cum[M]);
    double *s = malloc(sizeof(double) * (size_t)(intervals + 1));
    assert_non_null(s);
    s[0] = 0.0;
    int j = 1;
    for (int i = 1; i <= M && j < intervals; i++)
        while (j < intervals && cum[i] >= cum[M] * j / intervals) {
            double t = (cum[M] * j / intervals - cum[i - 1]) / (cum[i] - cum[i - 1]);
            s[j++] = L * (i - 1 + t) / M;
        }
    s[intervals] = L;
    free(cum);
    *n = intervals + 1;
    return s;
}

/* "[0, 0.5, ...]" of n positions; caller frees. */
static char *yaml_list(const double *s, int n)
{
    char *buf = malloc((size_t)n * 26 + 4);
    assert_non_null(buf);
    int o = sprintf(buf, "[");
    for (int i = 0; i < n; i++)
        o += sprintf(buf + o, "%s%.17g", i ? "," : "", s[i]);
    sprintf(buf + o, "]");
    return buf;
}

static double x_at(mf_solver *s, double at)
{
    mf_fields f;
    assert_int_equal(mf_solver_fields(s, 1, &at, &f), MF_OK);
    double x = f.x[0];
    mf_fields_free(&f);
    return x;
}

/* ---- docs/formulation.md §13.4: the mid-span lift of a seabed cable ------------------------ */

/* L0 = 202 m, w = 100 N/m, anchors at x = ±100 m on a frictionless seabed, the material midpoint
 * lifted to h. By symmetry each half is the line from an anchor on the seabed to the hook
 * (X = 100, Z = h, L0 = 101): the laid catenary (§13.3) while part of it rests on the seabed,
 * else the suspended elastic catenary (§13.2), whose anchor force then points upward. */
typedef struct {
    int laid;         /* part of each half rests on the seabed */
    double H;         /* horizontal tension */
    double touchdown; /* laid: distance of the touchdowns from the hook in x, abs(x_TD) */
    double s_td;      /* laid: arc length of the start half's touchdown (its laid length LB) */
    double hook;      /* vertical hook force, 2 x the half's vertical force there */
    double Va;        /* suspended: vertical force at the anchor (positive: the line pulls up) */
} lift_ref;

static lift_ref lift_reference(double h, double EA)
{
    lift_ref r;
    memset(&r, 0, sizeof r);
    mf_catenary_laid laid;
    if (mf_catenary_laid_solve(101, 100, EA, 100, h, &laid) == 0) {
        r.laid = 1;
        r.H = laid.H;
        r.touchdown = 100 - laid.x_touchdown;
        r.s_td = laid.LB;
        r.hook = 2 * laid.VF;
        return r;
    }
    mf_catenary c;
    assert_int_equal(mf_catenary_solve(101, 100, EA, MF_LAW_HOOKE, 100, h, &c), 0);
    r.H = c.H;
    r.Va = c.Va;
    r.hook = 2 * (c.Va + 100 * 101);
    return r;
}

/* The published table (§13.4), to its printed digits: src/analytic must reproduce it. */
static void lift_table_should_be_reproduced_by_the_analytic_catenaries(void **state)
{
    (void)state;
    static const struct {
        double h, H, touchdown, hook; /* touchdown < 0: lifted off */
    } table[] = {
        {2, 120.370, 1.968, 593.79},    {3, 505.792, 5.268, 1254.50},
        {5, 2492.142, 15.536, 3311.39}, {10, 16069.243, 56.447, 11503.39},
        {15, 38520.18, -1, 21720.13},   {20, 99099.79, -1, 49772.55},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        lift_ref r = lift_reference(table[i].h, 1e7);
        char what[64];
        snprintf(what, sizeof what, "table H at h = %g", table[i].h);
        mf_assert_close(r.H, table[i].H, table[i].h < 15 ? 5.1e-4 : 5.1e-3, what);
        snprintf(what, sizeof what, "table hook force at h = %g", table[i].h);
        mf_assert_close(r.hook, table[i].hook, 5.1e-3, what);
        assert_int_equal(r.laid, table[i].touchdown > 0);
        if (r.laid) {
            snprintf(what, sizeof what, "table touchdown at h = %g", table[i].h);
            mf_assert_close(r.touchdown, table[i].touchdown, 5.1e-4, what);
        }
    }
    lift_ref r15 = lift_reference(15, 1e7);
    mf_assert_close(r15.Va, 760.06, 5.1e-3, "anchor V at h = 15 (lifted off)");
    /* A softer line stays in touchdown up to h = 20. */
    lift_ref soft = lift_reference(20, 1e5);
    assert_true(soft.laid);
    mf_assert_close(soft.H, 4456.53, 5.1e-3, "EA = 1e5: H at h = 20");
    mf_assert_close(soft.touchdown, 41.808, 5.1e-4, "EA = 1e5: touchdown at h = 20");
}

/* The lift solved by mfrod (lrpim, EI = 0, EA = 1e7, seabed k = 1e9 N/m/m) on nodes graded
 * toward the hook (spacing 2 mm there) and, while laid, toward the analytic touchdowns (5 mm),
 * growing by 10 % per node to at most 2 m: 221 to 420 nodes.
 *
 * What limits the accuracy, measured:
 * - The hook. With EI = 0 the cable kinks there (68 degrees each side at h = 2, 20 at h = 10);
 *   the C1 trial field rounds the kink over about one spacing h_hook, an error of first order in
 *   it. At h = 2, where the lifted spans are only 2 m long, the hook force's relative error is
 *   about 0.05 h_hook/m (1e-3 at 20 mm, 2.6e-4 at 5 mm, 8e-5 at 2 mm, 4e-5 at 1 mm) and H's
 *   of the same order; 101 even nodes (2 m apart, k = 1e5) give H = 149 N for 120 N and a hook
 *   force of 663 N for 594 N, and 21 (10 m apart) find no equilibrium.
 * - The touchdown. The penalty seabed lets the line down over a transition of length
 *   sqrt(H/k) (a string on an elastic foundation: 0.35 mm at h = 2, 4 mm at h = 10 for
 *   k = 1e9, 0.4 m at h = 10 for k = 1e5), and the curvature jumps there (EI = 0), which the
 *   interpolant resolves to a fraction of the local spacing. The tolerance is
 *   0.4 h_td + 2.5 sqrt(H/k). The laid line's own penetration w/k is 1e-7 m.
 * The touchdowns move outward as the hook rises, and the cable lifts off between 10 and 15 m. */
static void midpoint_lift_should_match_the_analytic_table_on_graded_nodes(void **state)
{
    (void)state;
    const double hs[] = {2, 3, 5, 10, 15, 20}, k = 1e9, h_hook = 0.002, h_td = 0.005;
    /* Measured: H 2.8e-5, 4e-6, 6.4e-6, 4.5e-5, 1.1e-6, 4.4e-6; the hook force 8.2e-5, 4.6e-5,
     * 1.7e-5, 1.6e-5, 3e-6, 6e-6; the touchdown 0.1, 0.7, 2.5, 6.6 mm. Where the nodes fall
     * against the touchdown's curvature jump moves H by some 3e-5 (other gradings of the same
     * density gave 1.4e-5 at h = 10 and 3e-4 at h = 2). */
    const double tol_H[] = {5e-4, 5e-4, 1e-4, 1e-4, 1e-4, 1e-4};
    const double tol_F[] = {2e-4, 2e-4, 5e-5, 5e-5, 5e-5, 5e-5};
    double last_td = 0.0;
    print_message("   h   nodes   H (analytic)             hook force (analytic)    touchdown "
                  "from hook (analytic)\n");
    for (int i = 0; i < 6; i++) {
        double h = hs[i];
        lift_ref ref = lift_reference(h, 1e7);
        grade_centre gc[3] = {{101, h_hook}, {ref.s_td, h_td}, {202 - ref.s_td, h_td}};
        int n;
        double *nodes = graded_nodes(202, 2.0, 0.1, ref.laid ? 3 : 1, gc, &n);
        char *list = yaml_list(nodes, n);
        char *yaml = malloc(strlen(list) + 1024);
        assert_non_null(yaml);
        sprintf(yaml,
                "rod: {length: 202, EI: 0, EA: 1.0e7, weight: 100}\n"
                "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}\n"
                "attachments: [{s: 101, position: [0, 0, %g]}]\n"
                "seabed: {z: 0, stiffness: %g}\n"
                "discretization: {nodes: %d, positions: %s}\n"
                "analysis: {steps: 1}\n",
                h, k, n, list);
        mf_solver *s = mf_test_solve(yaml);
        const mf_step *st = &s->steps[s->nstep - 1];
        double H = st->reaction[1][0], hook = st->reaction[2][2];
        char what[64];
        snprintf(what, sizeof what, "H at h = %g", h);
        mf_assert_rel(H, ref.H, tol_H[i], 1.0, what);
        snprintf(what, sizeof what, "hook force at h = %g", h);
        mf_assert_rel(hook, ref.hook, tol_F[i], 1.0, what);
        /* A frictionless seabed pushes only vertically. */
        mf_assert_close(st->reaction[0][0] + st->reaction[1][0] + st->reaction[2][0], 0.0,
                        1e-8 * ref.hook, "horizontal reactions balance");
        double td[8];
        if (ref.laid) {
            int ntd = mf_test_touchdowns_in(s, ref.s_td - 1.0, ref.s_td + 1.0, 1e-4, td, 8);
            assert_int_equal(ntd, 1);
            double dist = -x_at(s, td[0]);
            double tol = 0.4 * h_td + 2.5 * sqrt(ref.H / k);
            print_message("%4g   %5d   %-11.4f (%-10.4f)   %-10.4f (%-10.4f)   %.5f (%.5f), "
                          "tolerance %.4f\n",
                          h, n, H, ref.H, hook, ref.hook, dist, ref.touchdown, tol);
            snprintf(what, sizeof what, "touchdown at h = %g", h);
            mf_assert_close(dist, ref.touchdown, tol, what);
            /* The other half's touchdown mirrors it. */
            assert_int_equal(
                mf_test_touchdowns_in(s, 201 - ref.s_td, 203 - ref.s_td, 1e-4, td + 1, 7), 1);
            mf_assert_close(x_at(s, td[1]), ref.touchdown, tol, "mirrored touchdown");
            assert_true(dist > last_td); /* outward as the hook rises */
            last_td = dist;
        } else {
            /* Lifted off: no contact anywhere but at the anchors themselves. */
            print_message("%4g   %5d   %-11.4f (%-10.4f)   %-10.4f (%-10.4f)   lifted off\n", h, n,
                          H, ref.H, hook, ref.hook);
            assert_int_equal(mf_test_touchdowns_in(s, 0.5, 201.5, 0.01, td, 8), 0);
            assert_true(ref.Va > 0);
        }
        mf_solver_free(s);
        free(yaml);
        free(list);
        free(nodes);
    }
}

/* ---- docs/formulation.md §13.3: the laid catenary as the seabed stiffens ------------------- */

/* Anchor on the seabed, fairlead at (120, 50), L0 = 150 m, w = 100 N/m, EA = 1e7, EI = 0; nodes
 * graded toward the analytic touchdown (5 mm there, 176 nodes), so that the penalty's transition
 * sqrt(H/k) (0.13 m at k = 1e5 down to 1.3 mm at k = 1e9) is resolved. The fairlead tension's
 * error falls as 1/k (2e-5 at 1e5 to 2e-9 at 1e9) and the touchdown's as 1/sqrt(k) (0.23 m to
 * 2.3 mm); on 121 even nodes (1.25 m apart) the touchdown's error stalls at 0.3-0.4 m from k = 1e7
 * on. The bounds, fairlead reaction within 1e-3 and touchdown within 0.5 % of the length,
 * hold from k = 1e5 on. */
static void laid_line_error_should_shrink_as_the_seabed_stiffens(void **state)
{
    (void)state;
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50, &ref), 0);
    double TF = hypot(ref.H, ref.VF);
    grade_centre gc = {ref.LB, 0.005};
    int n;
    double *nodes = graded_nodes(150, 2.0, 0.1, 1, &gc, &n);
    char *list = yaml_list(nodes, n);
    char *yaml = malloc(strlen(list) + 1024);
    assert_non_null(yaml);
    double last_tf = INFINITY, last_td = INFINITY;
    print_message("        k   fairlead tension error   touchdown error (m)   (%d nodes)\n", n);
    static const double ks[] = {1e5, 1e6, 1e7, 1e8, 1e9};
    for (int ik = 0; ik < 5; ik++) {
        double k = ks[ik];
        sprintf(yaml,
                "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                "seabed: {z: 0, stiffness: %g}\n"
                "discretization: {nodes: %d, positions: %s}\n"
                "analysis: {steps: 1}\n",
                k, n, list);
        mf_solver *s = mf_test_solve(yaml);
        const mf_step *st = &s->steps[s->nstep - 1];
        double tf = hypot(st->reaction[1][0], st->reaction[1][2]);
        double td[4];
        assert_int_equal(mf_test_touchdowns_in(s, ref.LB - 2.0, ref.LB + 2.0, 1e-4, td, 4), 1);
        double e_tf = fabs(tf / TF - 1), e_td = fabs(td[0] - ref.LB);
        print_message("%9.0e   %.3e                %.3e\n", k, e_tf, e_td);
        assert_true(e_tf <= 1e-3);
        assert_true(e_td <= 0.005 * 150);
        /* Each tenfold stiffening: the tension's error at least 5 times smaller, the
         * touchdown's at least twice (1/k and 1/sqrt(k) would give 10 and 3.2). */
        assert_true(e_tf <= last_tf / 5);
        assert_true(e_td <= last_td / 2);
        assert_true(e_td <= 0.4 * 0.005 + 2.5 * sqrt(ref.H / k));
        last_tf = e_tf;
        last_td = e_td;
        mf_solver_free(s);
    }
    free(yaml);
    free(list);
    free(nodes);
}

/* ---- stiff seabeds -------------------------------------------------------------------------- */

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)len + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
    buf[len] = '\0';
    fclose(f);
    return buf;
}

/* Stiff seabeds, 1e7 and 1e9 N/m/m under a line of 100 N/m and 1e9 under 1000 N/m (all four
 * combinations pass; three keep the test short), on three examples: the snag
 * (EI = 0, a hook lifted in a stage), the mooring line (EI = 2e4) and the pay-out (EI = 0, the
 * length changing). Before the stiffness continuation (src/solver/solver.c) the snag failed from
 * k = 1e7 on, the pay-out at 1e8 and the mooring line at 1e9: Newton overshoots into a stiff
 * foundation where points touch down. Each run must converge and end at the analytic answer of
 * its final geometry to the discretization's accuracy: the snag's hook force within 1 % (its
 * uniform nodes do not resolve the kink at the hook), the pay-out's fairlead tension within
 * 1e-3; the mooring line's within 1 % of the chain's (EI = 2e4 lowers it by 0.66 %), and the same
 * to 1e-4 at both stiffnesses. */
static void stiff_seabeds_should_converge_on_the_examples(void **state)
{
    (void)state;
    static const char *examples[3] = {"examples/snag.yaml", "examples/mooring.yaml",
                                      "examples/payout.yaml"};
    for (int e = 0; e < 3; e++) {
        char *text = read_text(mf_test_path(examples[e]));
        for (int iw = 0; iw < 2; iw++) {
            double soft = 0.0;
            for (int ik = iw; ik < 2; ik++) {
                double w = iw ? 1000 : 100, k = ik ? 1e9 : 1e7;
                char set_k[64], set_w[64];
                snprintf(set_k, sizeof set_k, "seabed.stiffness=%g", k);
                snprintf(set_w, sizeof set_w, "rod.weight=%g", w);
                const char *sets[3] = {set_k, set_w, "output.samples=2"};
                mf_model *m = mf_test_model(text, 3, sets);
                mf_solver *s = mf_test_solve_model(m);
                const mf_step *st = &s->steps[s->nstep - 1];
                double got, want, tol;
                mf_catenary_laid l;
                if (e == 0) { /* the snag ends with the hook 10 m up */
                    assert_int_equal(mf_catenary_laid_solve(101, w, 1e7, 100, 10, &l), 0);
                    got = st->reaction[2][2];
                    want = 2 * l.VF;
                    tol = 0.01;
                } else {
                    double L = e == 1 ? 150 : 180, X = e == 1 ? 120 : 160;
                    assert_int_equal(mf_catenary_laid_solve(L, w, 1e7, X, 50, &l), 0);
                    got = hypot(st->reaction[1][0], st->reaction[1][2]);
                    want = hypot(l.H, l.VF);
                    tol = e == 1 ? 0.01 : 1e-3;
                }
                print_message("%-22s w = %4g, k = %.0e: %3d steps, %4d Newton iterations, "
                              "%.2f N (analytic, EI = 0: %.2f N)\n",
                              examples[e], w, k, s->nstep, s->total_iterations, got, want);
                mf_assert_rel(got, want, tol, 1.0, examples[e]);
                if (ik == 0) soft = got;
                if (ik == 1 && iw == 0 && e == 1)
                    mf_assert_rel(got, soft, 1e-4, 1.0, "k = 1e7 against 1e9");
                mf_solver_free(s);
                mf_model_free(m);
            }
        }
        free(text);
    }
}

/* ---- LRPIM and the finite element on a frictionless snag ------------------------------------ */

/* A cable lying between anchors 200 m apart with 4 m of slack, hooked at mid-span, lifted from 3
 * to 4 m in two steps and dragged 10 m sideways in five on a frictionless seabed (k = 1e7): at
 * every step the seabed pushes only vertically, so the horizontal reactions balance exactly; the
 * final state does not depend on the path, and is the laid catenary of each half in the vertical
 * plane through its anchor and the hook (X = sqrt(100^2 + 10^2), Z = 4). Nodes graded toward the
 * hook (0.5 mm) and the final touchdowns (1 cm), 388 nodes. The two methods agree on the final snag
 * load within 1e-3 and each is within 1e-3 of the analytic load (measured: lrpim 1.9e-5 sideways
 * and 1.1e-5 vertically, fem 4.4e-4 and 1.8e-4, 4.2e-4 apart; at 1 mm, fem's errors double: the
 * kink at the hook costs the element more, an error of first order in the hook's spacing). */
static void lrpim_and_fem_should_agree_on_a_frictionless_snag(void **state)
{
    (void)state;
    double X = hypot(100, 10);
    mf_catenary_laid l;
    assert_int_equal(mf_catenary_laid_solve(102, 100, 1e7, X, 4, &l), 0);
    double want[3] = {0, 2 * l.H * 10 / X, 2 * l.VF};
    grade_centre gc[3] = {{102, 0.0005}, {l.LB, 0.01}, {204 - l.LB, 0.01}};
    int n;
    double *nodes = graded_nodes(204, 2.0, 0.1, 3, gc, &n);
    char *list = yaml_list(nodes, n);
    char *yaml = malloc(strlen(list) + 1024);
    assert_non_null(yaml);
    static const char *method[2] = {"lrpim", "fem"};
    double load[2][3];
    for (int k = 0; k < 2; k++) {
        sprintf(yaml,
                "rod: {length: 204, EI: 0, EA: 1.0e7, weight: 100}\n"
                "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}\n"
                "attachments: [{s: 102, position: [0, 0, 3]}]\n"
                "seabed: {z: 0, stiffness: 1.0e7}\n"
                "discretization: {method: %s, nodes: %d, positions: %s}\n"
                "analysis: {steps: 1}\n"
                "stages:\n"
                "  - {steps: 2, set: {attachments.0.position: [0, 0, 4]}}\n"
                "  - {steps: 5, set: {attachments.0.position: [0, 10, 4]}}\n",
                method[k], n, list);
        mf_solver *s = mf_test_solve(yaml);
        assert_int_equal(s->nstep, 8);
        double worst = 0.0;
        for (int i = 0; i < s->nstep; i++) {
            const mf_step *st = &s->steps[i];
            double scale = fabs(st->reaction[2][2]);
            for (int a = 0; a < 2; a++) {
                double sum = 0.0;
                for (int e = 0; e < st->nsupport; e++)
                    sum += st->reaction[e][a];
                worst = fmax(worst, fabs(sum) / scale);
            }
        }
        const mf_step *st = &s->steps[s->nstep - 1];
        for (int a = 0; a < 3; a++)
            load[k][a] = st->reaction[2][a];
        print_message("%-5s (%d nodes, %d Newton iterations): snag load [%.3e, %.5f, %.4f], "
                      "analytic [0, %.5f, %.4f]; worst horizontal imbalance %.1e of the load\n",
                      method[k], n, s->total_iterations, load[k][0], load[k][1], load[k][2],
                      want[1], want[2], worst);
        assert_true(worst <= 1e-8);
        /* Symmetric about the hook: no load along the route. */
        mf_assert_close(load[k][0], 0.0, 1e-3 * hypot(want[1], want[2]), "snag load along x");
        mf_assert_rel(load[k][1], want[1], 1e-3, 1.0, "sideways snag load against the analytic");
        mf_assert_rel(load[k][2], want[2], 1e-3, 1.0, "vertical snag load against the analytic");
        mf_solver_free(s);
    }
    mf_assert_rel(load[1][1], load[0][1], 1e-3, 1.0, "fem against lrpim: sideways snag load");
    mf_assert_rel(load[1][2], load[0][2], 1e-3, 1.0, "fem against lrpim: vertical snag load");
    free(yaml);
    free(list);
    free(nodes);
}

/* examples/trawl.yaml (README: DNV-RP-F111's hooking case) is solved in about 6 s, too long for
 * the suite: here it must read as the model the README describes; bench_snag times it on even
 * nodes. */
static void trawl_example_should_be_a_staged_3d_snag_with_friction(void **state)
{
    (void)state;
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_read(mf_test_path("examples/trawl.yaml"), 0, NULL, &err);
    if (!m) {
        print_error("%s: %s\n", err.where, err.message);
        fail();
        return; /* fail() does not return; the analyzer does not know it */
    }
    assert_int_equal(m->nattach, 1);
    assert_int_equal(m->nstage, 2);
    assert_true(m->seabed.present && m->seabed.friction == 0.6);
    assert_false(mf_model_is_planar(m));
    mf_assert_close(m->attach[0].s, m->rod.length / 2, 0.0, "hooked at mid-span");
    mf_model_free(m);
}

/* A lift-off shorter than the node spacing where it starts is a rounding ripple, not a lift-off
 * (src/physics/seabed.c): on a graded node set the spacing is the local one, not L/(n - 1). The
 * line is in contact except on (3, 3.5) and beyond s = 7. */
static void touchdowns_should_ignore_lift_offs_shorter_than_the_local_spacing(void **state)
{
    (void)state;
    enum { N = 201 };
    double s[N], z[N], td[8];
    for (int i = 0; i < N; i++) {
        s[i] = 0.05 * i;
        z[i] = (s[i] > 3.02 && s[i] < 3.48) || s[i] > 7.02 ? 1.0 : -1.0;
    }
    const double coarse[] = {0, 2, 4, 6, 8, 10};    /* 2 m at the short lift-off */
    const double graded[] = {0, 2.9, 3.1, 3.3, 10}; /* 0.2 m there, 2.5 m on average */
    mf_basis *bc = mf_basis_alloc(6, coarse, 0), *bg = mf_basis_alloc(5, graded, 0);
    assert_non_null(bc);
    assert_non_null(bg);
    mf_touchdown_rule rule = {0.0, 0.0, 0.0, bc, NULL, 0.0, NULL, NULL, 0};
    assert_int_equal(mf_seabed_touchdowns(&rule, N, s, z, td, 8), 1);
    mf_assert_close(td[0], 7.025, 1e-12, "the lift-off at s = 7 (coarse nodes)");
    rule.nodes = bg;
    assert_int_equal(mf_seabed_touchdowns(&rule, N, s, z, td, 8), 3);
    mf_assert_close(td[0], 3.025, 1e-12, "leaving contact at s = 3 (graded nodes)");
    mf_assert_close(td[1], 3.475, 1e-12, "back in contact at s = 3.5 (graded nodes)");
    mf_assert_close(td[2], 7.025, 1e-12, "the lift-off at s = 7 (graded nodes)");
    /* The uniform gap of the graded set, L/(n - 1) = 2.5, would have hidden the short one. */
    rule.nodes = NULL;
    rule.gap = 2.5;
    assert_int_equal(mf_seabed_touchdowns(&rule, N, s, z, td, 8), 1);
    mf_basis_free(bc);
    mf_basis_free(bg);
}

/* The issue-14 laid line (L = 150, w = 100, EA = 1e7, fairlead at (120, 0, 50)) on a seabed of
 * stiffness k, on n even nodes with the default load steps, solved once: the three tests below
 * read the same solves (41, 121 and 641 nodes at k = 1e9 in two or three of them), which stay
 * solved until the group's end (free_laid_lines). The tests only read them. */
static struct {
    double k;
    int n;
    mf_solver *s;
} laid[16];
static int nlaid;

static const mf_solver *laid_line_on(double k, int n)
{
    for (int i = 0; i < nlaid; i++)
        if (laid[i].k == k && laid[i].n == n) return laid[i].s;
    assert_true(nlaid < (int)(sizeof laid / sizeof *laid));
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: {nodes: %d}\n",
             k, n);
    mf_solver *s = mf_test_solve(yaml);
    laid[nlaid].k = k;
    laid[nlaid].n = n;
    laid[nlaid++].s = s;
    return s;
}

static const mf_solver *laid_line(int n)
{
    return laid_line_on(1e9, n);
}

static int free_laid_lines(void **state)
{
    (void)state;
    for (int i = 0; i < nlaid; i++)
        mf_solver_free(laid[i].s);
    nlaid = 0;
    return 0;
}

/* The touchdown of the solved laid line on even nodes (the issue-14 line: L = 150, w = 100,
 * EA = 1e7, k = 1e9, fairlead at (120, 0, 50)), as the result reports it (mf_result_touchdowns):
 * one point at every node count, though the nodes past it hover micrometres to millimetres
 * above the bed (41 nodes once gave s = 66.05 for the analytic 85.29; 121 nodes three points),
 * within a fraction of the spacing of the laid catenary's touchdown. */
static void touchdown_should_be_one_point_near_the_laid_catenarys_at_any_node_count(void **state)
{
    (void)state;
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50, &ref), 0);
    const int nodes[] = {41, 121, 321};
    const double within[] = {0.6, 0.5, 0.2}; /* measured 0.47, 0.38, 0.11 */
    for (int i = 0; i < 3; i++) {
        const mf_solver *s = laid_line(nodes[i]);
        double td[8];
        int ntd = mf_result_touchdowns(s, s->nstep - 1, td, 8);
        print_message("%d nodes: %d touchdown(s), first at %.4f (analytic %.4f, error %.3f)\n",
                      nodes[i], ntd, ntd > 0 ? td[0] : NAN, ref.LB,
                      ntd > 0 ? td[0] - ref.LB : NAN);
        assert_int_equal(ntd, 1);
        assert_true(fabs(td[0] - ref.LB) <= within[i]);
    }
}

/* The laid line above on even nodes with the default 10 load steps: every node count from 41
 * to 641 solves without a cut-back in at most 36 Newton iterations, the first step in at most 4,
 * no step after it taking more than 12 (measured: 23 ... 30 in all, the first step 2, the others
 * 2 ... 10, no cut-back; 28 ... 43, the first step 5 ... 21, before the start carried the
 * touchdown solved on its nodes (seabed_profile.c); 28 ... 73, 5 ... 50 and two cut-backs before
 * the continuation's stages were solved loosely). Before the seabed continuation's start sank to
 * the soft seabed's penetration, 41 nodes took 351 (330 and ten cut-backs in the first step). */
static void laid_line_should_solve_in_few_iterations_at_any_node_count(void **state)
{
    (void)state;
    const int nodes[] = {41, 81, 121, 201, 321, 641};
    for (int i = 0; i < 6; i++) {
        const mf_solver *s = laid_line(nodes[i]);
        int worst = 0, cut = 0;
        for (int k = 0; k < s->nstep; k++) {
            if (k > 0 && s->steps[k].iterations > worst) worst = s->steps[k].iterations;
            cut += s->steps[k].cutbacks;
        }
        print_message("%d nodes: %d Newton iterations, the first step %d, the others at most %d, "
                      "%d cut-backs\n",
                      nodes[i], s->total_iterations, s->steps[0].iterations, worst, cut);
        assert_int_equal(s->nstep, 10);
        assert_true(s->total_iterations <= 36);
        assert_true(s->steps[0].iterations <= 4);
        assert_true(worst <= 12);
        assert_int_equal(cut, 0);
    }
}

/* The laid line's cost step by step (docs/accuracy.md "Touchdowns"), on even nodes with the
 * default 10 load steps, in Newton iterations as the steps report them (the seabed stiffness
 * continuation's and every retry's included). At k = 1e9 the start carries the touchdown solved
 * on its nodes (seabed_profile.c) and the first step converges at the model's stiffness: at most
 * 4 iterations (measured 2 at every node count; 21, 19, 11, 21, 5 at 41, 121, 241, 481, 641
 * nodes when it failed there and ran the stiffness continuation, 50, 28, 26, -, 5 before the
 * continuation's stages were solved loosely), every later step at most 10 (measured 2 ... 4,
 * and 9 in the second step at 241 nodes, as before: docs/accuracy.md "Touchdowns"). At k = 1e5
 * (soft: the start as the laid catenary has it) every step at most 8 (measured 3 ... 6 the
 * first, 2 ... 4 the others).
 * The fairlead tension against the laid catenary of a fairlead w/k higher (the resting part
 * sinks w/k), to what the node count resolves (measured at 1e9: 2.7e-5, 7.2e-6, 6.0e-6,
 * 6.4e-7, 4.6e-7); at 1e5 the reference itself is off by the soft bed's rounded touchdown,
 * about 2e-5 (measured 6.9e-5, 2.7e-6, 1.3e-5, 1.6e-5, 1.8e-5). */
static void laid_line_steps_should_stay_within_their_iteration_bounds(void **state)
{
    (void)state;
    const int nodes[] = {41, 121, 241, 481, 641};
    const double ks[] = {1e9, 1e5};
    const double within[2][5] = {{5e-5, 1.5e-5, 1.2e-5, 1.3e-6, 1e-6},
                                 {1.4e-4, 4e-5, 4e-5, 4e-5, 4e-5}};
    for (int ik = 0; ik < 2; ik++) {
        double k = ks[ik];
        mf_catenary_laid ref;
        assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50 + 100 / k, &ref), 0);
        for (int i = 0; i < 5; i++) {
            const mf_solver *s = laid_line_on(k, nodes[i]);
            assert_int_equal(s->nstep, 10);
            int later = 0;
            for (int j = 1; j < s->nstep; j++)
                if (s->steps[j].iterations > later) later = s->steps[j].iterations;
            const mf_step *st = &s->steps[s->nstep - 1];
            double T = hypot(st->reaction[1][0], st->reaction[1][2]);
            double err = fabs(T / hypot(ref.H, ref.VF) - 1);
            print_message("k = %g, %d nodes: the first step %d Newton iterations, the later ones "
                          "at most %d; fairlead tension %.9g (laid catenary %.9g, %.2e)\n",
                          k, nodes[i], s->steps[0].iterations, later, T, hypot(ref.H, ref.VF), err);
            assert_true(s->steps[0].iterations <= (k > 1e8 ? 4 : 8));
            assert_true(later <= (k > 1e8 ? 10 : 8));
            assert_true(err <= within[ik][i]);
        }
    }
}

/* The laid start's touchdown solved on its nodes (seabed_profile.c), against the converged line
 * on the same nodes (the issue-14 line, k = 1e9, one load step): at every Gauss point from 20 m
 * before the laid catenary's touchdown to 10 m past it, the start is in contact where the
 * converged line is, and the nodes there stand within 1 % (+ 1e-8 m) of the converged heights
 * (measured: at 41 nodes the hovering nodes at 2.03e-7 ... 1.5658e-3 m, the start's 2.03e-7 ...
 * 1.5622e-3; the laid catenary alone had them all at the resting -1e-7, and Gauss points up to
 * 9.2 mm below the bed). Newton then converges in 2 iterations. */
static void laid_start_should_carry_the_touchdown_the_nodes_make(void **state)
{
    (void)state;
    const int nodes[] = {41, 121, 241};
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50 + 1e-7, &ref), 0);
    for (int i = 0; i < 3; i++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                 "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                 "seabed: {z: 0, stiffness: 1.0e9}\n"
                 "discretization: {nodes: %d}\nanalysis: {steps: 1}\n",
                 nodes[i]);
        mf_model *m = mf_test_model(yaml, 0, NULL);
        mf_error err;
        mf_solver *s = mf_solver_alloc(m, &err);
        assert_non_null(s);
        const mf_problem *p = &s->p;
        int n = p->lay.ndof, zc = p->d - 1, differ = 0;
        double *U0 = malloc(sizeof(double) * (size_t)n), worst = 0.0;
        assert_non_null(U0);
        memcpy(U0, s->U, sizeof(double) * (size_t)n);
        assert_int_equal(mf_solver_steps(s, &err), MF_OK);
        double a = ref.LB - 20.0, b = ref.LB + 10.0;
        for (int iq = 0; iq < p->table.nq; iq++) {
            if (p->table.q[iq].s < a || p->table.q[iq].s > b) continue;
            mf_field f0, f1;
            mf_field_at_qpoint(p, iq, U0, &f0);
            mf_field_at_qpoint(p, iq, s->U, &f1);
            differ += (f0.r[0][zc] < p->zb) != (f1.r[0][zc] < p->zb);
        }
        for (int j = 0; j < p->basis->nnodes; j++) {
            double sj = p->basis->node_s[j];
            if (sj < a || sj > ref.LB) continue;
            double z0 = U0[p->lay.vec_dof[2 * j] + zc], z1 = s->U[p->lay.vec_dof[2 * j] + zc];
            worst = fmax(worst, fabs(z0 - z1) / (0.01 * fabs(z1 - p->zb) + 1e-8));
        }
        print_message("%d nodes: %d Gauss points in another contact state than converged, node "
                      "heights within %.2f of the bound, the step in %d Newton iterations\n",
                      nodes[i], differ, worst, s->steps[0].iterations);
        assert_int_equal(differ, 0);
        assert_true(worst <= 1.0);
        assert_true(s->steps[0].iterations <= 3);
        free(U0);
        mf_solver_free(s);
        mf_model_free(m);
    }
}

/* The rule on a profile of its own: flat on the bed with a ripple of +-1e-6 m (rising above the
 * resting level, and twice the length of the spacing), then the cable's parabola
 * z = w (s - 40)^2 / (2 T): one touchdown, at 40, to the sampling's resolution. Without the
 * tension, the ripple counts. */
static void touchdown_rule_should_see_through_a_ripple_to_the_parabola(void **state)
{
    (void)state;
    enum { N = 1001 };
    double s[N], z[N], T[N], td[8];
    const double w = 100, H = 1700, resting = 1e-7;
    for (int i = 0; i < N; i++) {
        s[i] = 0.1 * i;
        T[i] = H;
        z[i] = s[i] < 40 ? (fmod(s[i], 6.0) < 3.0 ? 1e-6 : -1e-6)
                         : w * (s[i] - 40) * (s[i] - 40) / (2 * H);
    }
    double spacing[21];
    for (int k = 0; k <= 20; k++)
        spacing[k] = 5.0 * k;
    mf_basis *b = mf_basis_alloc(21, spacing, 0);
    assert_non_null(b);
    mf_touchdown_rule rule = {0.0, resting, 0.0, b, T, w, NULL, NULL, 0};
    assert_int_equal(mf_seabed_touchdowns(&rule, N, s, z, td, 8), 1);
    mf_assert_close(td[0], 40.0, 2e-3, "the parabola's vertex");
    rule.tension = NULL;
    assert_true(mf_seabed_touchdowns(&rule, N, s, z, td, 8) > 1);
    mf_basis_free(b);
}

/* A recorded step's touchdown reads as the step was solved, whatever came after it: the
 * pay-out example's first static step (half its weight) against the same line of half the weight
 * solved at once, and its full-load step against the line alone; the stages after them change
 * the length (the node set scales) and must not move these readings (the half-load one was
 * read with the full weight's penetration and the final node set's spacing: 2.2 cm off). */
static void earlier_steps_touchdowns_should_read_as_they_were_solved(void **state)
{
    (void)state;
    static const char fmt[] = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: %g}\n"
                              "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                              "seabed: {z: 0, stiffness: 1.0e7}\n"
                              "discretization: {nodes: 121}\n"
                              "analysis: {steps: %d}\n"
                              "%s"
                              "output: {samples: 601}\n";
    char staged[1024], half[1024], full[1024];
    snprintf(staged, sizeof staged, fmt, 100.0, 2,
             "stages:\n  - {steps: 4, set: {rod.length: 180, ends.end.position: [140, 0, 50]}}\n");
    snprintf(half, sizeof half, fmt, 50.0, 1, "");
    snprintf(full, sizeof full, fmt, 100.0, 1, "");
    mf_solver *s = mf_test_solve(staged), *h = mf_test_solve(half), *f = mf_test_solve(full);
    assert_true(s->converged && h->converged && f->converged);
    assert_int_equal(mf_record_complete(s), MF_OK);
    assert_int_equal(mf_record_complete(h), MF_OK);
    assert_int_equal(mf_record_complete(f), MF_OK);
    double ts[2][8], th[8], tf[8];
    assert_int_equal(mf_result_touchdowns(s, 0, ts[0], 8), 1);
    assert_int_equal(mf_result_touchdowns(s, 1, ts[1], 8), 1);
    assert_int_equal(mf_result_touchdowns(h, h->nstep - 1, th, 8), 1);
    assert_int_equal(mf_result_touchdowns(f, f->nstep - 1, tf, 8), 1);
    print_message("touchdowns: half load %.6f (the half-weight line %.6f), full load %.6f (the "
                  "line alone %.6f)\n",
                  ts[0][0], th[0], ts[1][0], tf[0]);
    /* The half-weight line rounds its contact over a tenth of its own w/k, the half-load step
     * over the full weight's (the model's): the shapes differ by that band, 5e-7 m, the
     * touchdowns by 6e-6 m. */
    mf_assert_close(ts[0][0], th[0], 1e-4, "half-load step against the half-weight line");
    mf_assert_close(ts[1][0], tf[0], 1e-9, "full-load step against the line alone");
    mf_solver_free(s);
    mf_solver_free(h);
    mf_solver_free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lift_table_should_be_reproduced_by_the_analytic_catenaries),
        cmocka_unit_test(midpoint_lift_should_match_the_analytic_table_on_graded_nodes),
        cmocka_unit_test(laid_line_error_should_shrink_as_the_seabed_stiffens),
        cmocka_unit_test(stiff_seabeds_should_converge_on_the_examples),
        cmocka_unit_test(lrpim_and_fem_should_agree_on_a_frictionless_snag),
        cmocka_unit_test(trawl_example_should_be_a_staged_3d_snag_with_friction),
        cmocka_unit_test(touchdowns_should_ignore_lift_offs_shorter_than_the_local_spacing),
        cmocka_unit_test(touchdown_should_be_one_point_near_the_laid_catenarys_at_any_node_count),
        cmocka_unit_test(touchdown_rule_should_see_through_a_ripple_to_the_parabola),
        cmocka_unit_test(laid_line_should_solve_in_few_iterations_at_any_node_count),
        cmocka_unit_test(laid_line_steps_should_stay_within_their_iteration_bounds),
        cmocka_unit_test(laid_start_should_carry_the_touchdown_the_nodes_make),
        cmocka_unit_test(earlier_steps_touchdowns_should_read_as_they_were_solved),
    };
    /* MF_TEST_FILTER=midpoint* runs only the tests matching it. */
    if (getenv("MF_TEST_FILTER")) cmocka_set_test_filter(getenv("MF_TEST_FILTER"));
    return cmocka_run_group_tests(tests, NULL, free_laid_lines);
}
