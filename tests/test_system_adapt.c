/* Adaptive nodes of a system (src/solver/system_adapt.c, docs/accuracy.md "Adaptive nodes of a
 * system"): discretization.tolerance on a system adapts every line until each line's error
 * estimate meets it at every recorded step. Checked against closed forms of src/analytic that
 * use no solver code: a three-leg spread of elastic catenaries (the body's pose and the fairlead
 * tensions, mf_ref_body_equilibrium), a free buoy between two catenaries (the piecewise catenary
 * with the buoy's point force, mf_segcat_solve), and a spread lying on the seabed (the touchdown
 * against the laid catenary, to the penalty's length scale). Each line's estimate against its own
 * true error: the elastic catenary between the ends where the system put them. */
#include "support.h"

#include "analytic/analytic.h"
#include "analytic/mooring.h"
#include "analytic/segcat.h"
#include "io/result.h"
#include "solver/adapt.h"
#include "solver/record.h"
#include "io/system.h"
#include "solver/system.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL 1e-7

/* The system of YAML text, adapted, each pass from the pass before (cold 0, the default) or
 * from the start (cold 1); the test fails unless every step converged. */
static mf_system *adapted_from(const char *yaml, int cold)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    mf_model_free(m);
    if (!y) fprintf(stderr, "alloc: %s\n", err.message);
    assert_non_null(y);
    y->adapt_cold = cold;
    int rc = mf_system_adapt_run(&y, &err);
    if (rc != MF_OK) fprintf(stderr, "run: %s %s\n", err.message, y->failure.reason);
    assert_int_equal(rc, MF_OK);
    return y;
}

/* The system of YAML text, adapted; the test fails unless every step converged and the
 * tolerance was met. */
static mf_system *adapted(const char *yaml)
{
    mf_system *y = adapted_from(yaml, 0);
    fprintf(stderr, "  %d passes, %d nodes in all, estimate %.3g %.3g %.3g, met %d%s%s\n",
            y->adapt.passes, y->adapt.nodes, y->adapt.estimate[0], y->adapt.estimate[1],
            y->adapt.estimate[2], y->adapt.met, y->adapt.met ? "" : ": ", y->adapt.note);
    assert_true(y->adapt.met);
    assert_true(y->adapt.passes >= 2);
    return y;
}

/* The system of model m (freed) solved from its start (mf_system_run: no passes). */
static mf_system *solved(mf_model *m)
{
    assert_non_null(m);
    mf_error err = {0};
    mf_system *c = mf_system_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(c);
    assert_int_equal(mf_system_run(c, &err), MF_OK);
    return c;
}

/* The same system solved on its starting nodes only. */
static mf_system *unadapted(const char *yaml)
{
    return solved(mf_test_model(yaml, 0, NULL));
}

/* Line l's true error at its last step against the elastic catenary of its own length, weight
 * and EA between the ends where the system put them (position over L, tension over the largest
 * |T|, reactions over the largest reaction component, as the estimate's), and the effectivity
 * of its estimate: within [0.5, 5] where the true error is above 1e-9, else the estimate below
 * 1e-8 or null. The line lies in the vertical plane of its ends. */
static void line_effectivity(mf_system *y, int l, double L, double w, double EA)
{
    mf_solver *s = y->line[l];
    int k = s->nstep - 1;
    assert_int_equal(mf_record_complete_step(s, k, MF_RECORD_NODES | MF_RECORD_ESTIMATE), MF_OK);
    const mf_step *st = &s->steps[k];
    const mf_fields *f = &st->nodes;
    int n = f->n;
    double A[3] = {f->x[0], f->y[0], f->z[0]}, B[3] = {f->x[n - 1], f->y[n - 1], f->z[n - 1]};
    double X = hypot(B[0] - A[0], B[1] - A[1]), e[2] = {(B[0] - A[0]) / X, (B[1] - A[1]) / X};
    mf_catenary c;
    assert_int_equal(mf_catenary_solve(L, w, EA, MF_LAW_HOOKE, X, B[2] - A[2], &c), MF_OK);
    double dp = 0.0, dt = 0.0, tmax = 0.0;
    for (int i = 0; i < n; i++) {
        double xh, zv, T;
        mf_catenary_eval(&c, f->s[i], &xh, &zv, &T);
        double r[3] = {A[0] + xh * e[0], A[1] + xh * e[1], A[2] + zv};
        dp = fmax(dp, sqrt(pow(f->x[i] - r[0], 2) + pow(f->y[i] - r[1], 2) + pow(f->z[i] - r[2], 2)));
        dt = fmax(dt, fabs(f->tension[i] - T));
        tmax = fmax(tmax, fabs(f->tension[i]));
    }
    /* The supports' force on the line: at the start minus the internal force there, at the end
     * the internal force (H e_h + V e_z). */
    double Vb = c.Va + w * L, R[2][3] = {{-c.H * e[0], -c.H * e[1], -c.Va},
                                         {c.H * e[0], c.H * e[1], Vb}};
    double dr = 0.0, rmax = 0.0;
    for (int j = 0; j < 2; j++)
        for (int q = 0; q < 3; q++) {
            dr = fmax(dr, fabs(st->reaction[j][q] - R[j][q]));
            rmax = fmax(rmax, fabs(st->reaction[j][q]));
        }
    double truth[3] = {dp / L, dt / tmax, dr / rmax};
    static const char *what[3] = {"position", "tension", "reactions"};
    for (int q = 0; q < 3; q++) {
        double est = st->error_estimate[q];
        fprintf(stderr, "    line %d (%d nodes) %-9s estimate %.3g true %.3g effectivity %.3g\n",
                l, n, what[q], est, truth[q], est / truth[q]);
        assert_true(truth[q] <= TOL);
        if (truth[q] > 1e-9) {
            assert_true(isfinite(est));
            assert_true(est / truth[q] >= 0.5 && est / truth[q] <= 5.0);
        } else {
            assert_true(isnan(est) || est < 1e-8);
        }
    }
}

/* ---- a three-leg spread of elastic catenaries (suspended) ------------------------------------ */

#define SPREAD_L 700.0
#define SPREAD_W 1300.0
#define SPREAD_EA 7.5e8

/* Legs of L, w, EA from anchors at radius ra and height za to fairleads at radius rf, zf on the
 * platform held in z, roll and pitch, with force F (tests/support.h). */
static mf_test_spread_legs spread_legs(double L, double w, double EA, double ra, double za,
                                       double rf, double zf, const double F[6])
{
    mf_test_spread_legs c = {.L = L, .w = w, .EA = EA, .ra = ra, .za = za, .rf = rf, .zf = zf,
                             .fixed = "[z, roll, pitch]"};
    memcpy(c.F, F, sizeof c.F);
    return c;
}

/* The spread as YAML, the lines on `nodes` nodes (and the seabed's YAML, "" for none) in `steps`
 * load steps. */
static void spread_text(char *buf, size_t n, int nodes, int steps, const char *seabed, double L,
                        double w, double EA, double ra, double za, double rf, double zf,
                        const double F[6])
{
    char tail[256];
    snprintf(tail, sizeof tail,
             "%sdiscretization: {nodes: %d, tolerance: %g}\nanalysis: {steps: %d}\n", seabed,
             nodes, TOL, steps);
    mf_test_spread_legs c = spread_legs(L, w, EA, ra, za, rf, zf, F);
    c.tail = tail;
    mf_test_spread_text(buf, n, &c);
}

static void spread_reference(double L, double w, double EA, int seabed, double ra, double za,
                             double rf, double zf, const double F[6], mf_ref_body_state *s)
{
    mf_test_spread_legs c = spread_legs(L, w, EA, ra, za, rf, zf, F);
    mf_test_spread_reference(&c, seabed, s);
}

/* The platform's pose (metres over the 20 m fairlead radius, radians) and the fairlead tensions
 * (relative) against the reference: the worst of each. */
static void pose_and_tensions(const mf_system *y, const mf_ref_body_state *r, double *pose,
                              double *tension)
{
    const mf_sys_step *st = &y->steps[y->nstep - 1];
    const double *q = st->q + 9; /* after the three anchors */
    *pose = *tension = 0.0;
    for (int k = 0; k < 6; k++)
        *pose = fmax(*pose, fabs(q[k] - r->q[k]) * (k < 3 ? 1.0 / 20.0 : 1.0));
    for (int l = 0; l < 3; l++) {
        const double *f = st->end_force[l][1];
        double T = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        *tension = fmax(*tension, fabs(T - r->line[l].tension_fairlead) / r->line[l].tension_fairlead);
    }
}

/* From 11 nodes a leg (an error of 1e-4 there) to the tolerance: the pose and the fairlead
 * tensions within a few times it of the closed form, each leg's estimate effective. */
static void spread_should_meet_the_tolerance_against_the_closed_form(void **state)
{
    (void)state;
    const double F[6] = {4.0e5, 1.5e5, 0, 0, 0, 3.0e6};
    char yaml[8192];
    spread_text(yaml, sizeof yaml, 11, 2, "", SPREAD_L, SPREAD_W, SPREAD_EA, 600, -200, 20, -10, F);
    mf_ref_body_state r;
    spread_reference(SPREAD_L, SPREAD_W, SPREAD_EA, 0, 600, -200, 20, -10, F, &r);
    mf_system *y = adapted(yaml);
    double pose, tension;
    pose_and_tensions(y, &r, &pose, &tension);
    fprintf(stderr, "  spread: pose %.3g (of the 20 m radius), fairlead tension %.3g\n", pose,
            tension);
    assert_true(pose <= 3 * TOL);
    assert_true(tension <= 3 * TOL);
    int nodes = 0;
    for (int l = 0; l < 3; l++) {
        const mf_adapt_report *a = &y->line[l]->adapt;
        assert_true(a->passes == y->adapt.passes && a->met && a->tolerance == TOL);
        assert_int_equal(a->nodes, y->line[l]->p.basis->nnodes);
        assert_true(a->nodes > 11);
        nodes += a->nodes;
        /* every recorded step of every leg within the tolerance */
        for (int k = 0; k < y->line[l]->nstep; k++)
            for (int q = 0; q < 3; q++) {
                double e = y->line[l]->steps[k].error_estimate[q];
                assert_true(isnan(e) || e <= TOL);
            }
        line_effectivity(y, l, SPREAD_L, SPREAD_W, SPREAD_EA);
    }
    assert_int_equal(nodes, y->adapt.nodes);
    mf_system_free(y);

    /* The same on the starting nodes alone is off by far more: the test can fail. */
    mf_system *c = unadapted(yaml);
    pose_and_tensions(c, &r, &pose, &tension);
    fprintf(stderr, "  on 11 nodes: pose %.3g, fairlead tension %.3g\n", pose, tension);
    assert_true(fmax(pose, tension) > 30 * TOL);
    mf_system_free(c);
}

/* ---- a free buoy between two catenaries --------------------------------------------------------
 */

#define BUOY_W 300.0
#define BUOY_EA 1.0e8
#define BUOY_L1 150.0
#define BUOY_L2 220.0
#define BUOY_F 2.0e4 /* net buoyancy, N */

/* The buoy system's YAML text. */
static void buoy_text(char *yaml, size_t size)
{
    const double g = 9.80665, rho = 1025.0, volume = 2.5;
    double mass = (rho * volume * g - BUOY_F) / g; /* (rho V - m) g = BUOY_F */
    snprintf(yaml, size,
             "points:\n"
             "  anchor: {position: [0, 0, -100], fixed: xyz}\n"
             "  buoy: {position: [130, 0, -50], mass: %.17g, volume: %.17g}\n"
             "  fairlead: {position: [300, 0, 0], fixed: xyz}\n"
             "lines:\n"
             "  - name: lower\n"
             "    rod: {segments: [{length: %g, EA: %g, weight: %g}]}\n"
             "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
             "  - name: upper\n"
             "    rod: {segments: [{length: %g, EA: %g, weight: %g}]}\n"
             "    ends: {start: {point: buoy}, end: {point: fairlead}}\n"
             "discretization: {nodes: 11, tolerance: %g}\n"
             "analysis: {steps: 2}\n",
             mass, volume, BUOY_L1, BUOY_EA, BUOY_W, BUOY_L2, BUOY_EA, BUOY_W, TOL);
}

/* The buoy (a free point) joins a 150 m line from the anchor and a 220 m line to a fixed
 * fairlead 300 m away: the system's buoy and fairlead tension against the piecewise catenary of
 * the whole 370 m with the buoy's point force at s = 150, each line's estimate against the
 * catenary between its solved ends. */
static void buoy_should_meet_the_tolerance_against_the_piecewise_catenary(void **state)
{
    (void)state;
    char yaml[4096];
    buoy_text(yaml, sizeof yaml);
    const double Ls[2] = {BUOY_L1, BUOY_L2}, ws[2] = {BUOY_W, BUOY_W}, EAs[2] = {BUOY_EA, BUOY_EA};
    const double sp[1] = {BUOY_L1}, Fp[1] = {BUOY_F};
    mf_segcat_line line = {2, Ls, ws, EAs, 1, sp, Fp};
    mf_segcat ref;
    assert_int_equal(mf_segcat_solve(&line, 300.0, 100.0, &ref), MF_OK);
    double xb, zb, Tf;
    assert_int_equal(mf_segcat_eval(&line, &ref, BUOY_L1, &xb, &zb, NULL), MF_OK);
    assert_int_equal(mf_segcat_eval(&line, &ref, BUOY_L1 + BUOY_L2, NULL, NULL, &Tf), MF_OK);
    mf_system *y = adapted(yaml);
    const mf_sys_step *st = &y->steps[y->nstep - 1];
    const double *b = st->q + 3; /* the buoy, the second point */
    double L = BUOY_L1 + BUOY_L2;
    double db = sqrt(pow(b[0] - xb, 2) + b[1] * b[1] + pow(b[2] - (zb - 100.0), 2)) / L;
    const double *f = st->end_force[1][1];
    double T = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    fprintf(stderr, "  buoy at (%.9g, %.3g, %.9g), reference (%.9g, 0, %.9g): %.3g of L; fairlead "
            "tension %.9g against %.9g (%.3g)\n",
            b[0], b[1], b[2], xb, zb - 100.0, db, T, Tf, fabs(T - Tf) / Tf);
    assert_true(db <= 3 * TOL);
    assert_true(fabs(T - Tf) / Tf <= 3 * TOL);
    for (int l = 0; l < 2; l++)
        line_effectivity(y, l, Ls[l], BUOY_W, BUOY_EA);
    mf_system_free(y);
}

/* ---- the points' and bodies' true error ------------------------------------------------------
 */

/* System y solved again from its start with every line's node intervals split in `split`
 * (mf_system_run, cold): a reference (split^p times more accurate at order p) for y's error. */
static mf_system *finer(const mf_system *y, int split)
{
    mf_model *m = mf_model_copy(y->base);
    assert_non_null(m);
    for (int l = 0; l < y->nline; l++) {
        const mf_basis *b = y->line[l]->p.basis;
        int n = (b->nnodes - 1) * split + 1;
        double *at = malloc(sizeof(double) * (size_t)n);
        assert_non_null(at);
        for (int i = 0; i + 1 < b->nnodes; i++)
            for (int j = 0; j < split; j++)
                at[i * split + j] = b->node_s[i] + (b->node_s[i + 1] - b->node_s[i]) * j / split;
        at[n - 1] = b->node_s[b->nnodes - 1];
        mf_system_line_nodes(m, l, at, n);
    }
    return solved(m);
}

/* The estimate of the three coordinates at o of y at step k (their norm) against their true
 * error, y's difference from the finer run f: the effectivity within [0.5, 5] where the true
 * error is above `floor`, else the estimate null or below 10 floor. */
static void position_effectivity(const char *what, const mf_system *y, const mf_system *f,
                                   int k, int o, double floor)
{
    const double *e = y->q_estimate + (size_t)k * y->nq + o;
    double est = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), truth = 0.0;
    for (int i = 0; i < 3; i++)
        truth += pow(y->steps[k].q[o + i] - f->steps[k].q[o + i], 2);
    truth = sqrt(truth);
    fprintf(stderr, "    step %d %-22s estimate %.3g true %.3g effectivity %.3g\n", k + 1, what,
            est, truth, est / truth);
    if (truth > floor) {
        assert_true(isfinite(est));
        assert_true(est / truth >= 0.5 && est / truth <= 5.0);
    } else {
        assert_true(isnan(est) || est < 10 * floor);
    }
}

/* ---- a spread lying on the seabed ------------------------------------------------------------- */

/* Short legs (150 m, w 100, EA 1e7, anchors 140 m out and 50 m down, fairleads 20 m out at the
 * surface) on a bed of k = 1e7, the platform pushed 2 kN along x: the tolerance's passes resolve
 * every touchdown (the spacing there half its layer sqrt(H/k), about 1.2 cm). The touchdowns
 * against the laid catenary on a rigid bed within 3 layers (the penalty itself moves them by
 * about one), the pose and fairlead tensions to what the penalty's sinking w/k leaves. */
static void laid_spread_should_locate_its_touchdowns_to_the_penalty_layer(void **state)
{
    (void)state;
    const double F[6] = {2.0e3, 0, 0, 0, 0, 0}, L = 150, w = 100, EA = 1e7, k = 1e6;
    char yaml[8192];
    spread_text(yaml, sizeof yaml, 41, 1, "seabed: {z: -50, stiffness: 1.0e6}\n", L, w, EA, 140,
                -50, 20, 0, F);
    mf_ref_body_state r;
    spread_reference(L, w, EA, 1, 140, -50, 20, 0, F, &r);
    mf_system *y = adapted(yaml);
    double pose, tension;
    pose_and_tensions(y, &r, &pose, &tension);
    fprintf(stderr, "  laid spread: pose %.3g (of the 20 m radius), fairlead tension %.3g\n",
            pose, tension);
    assert_true(pose <= 1e-5);
    assert_true(tension <= 1e-5);
    for (int l = 0; l < 3; l++) {
        mf_solver *s = y->line[l];
        double td[4];
        assert_int_equal(mf_result_touchdowns(s, s->nstep - 1, td, 4), 1);
        double layer = sqrt(r.line[l].H / k);
        fprintf(stderr, "    leg %d (%d nodes): touchdown %.6f, reference %.6f (%.2f layers of "
                "%.4f m)\n",
                l + 1, s->p.basis->nnodes, td[0], r.line[l].LB, fabs(td[0] - r.line[l].LB) / layer,
                layer);
        assert_true(r.line[l].regime == MF_REF_TOUCHDOWN);
        assert_true(fabs(td[0] - r.line[l].LB) <= 3.0 * layer);
    }
    /* The platform's estimate against a run on twice the nodes (its yaw, by symmetry, at
     * rounding level): effective where the touchdowns are resolved too. */
    mf_system *f = finer(y, 2);
    position_effectivity("platform translation", y, f, 0, 9, 1e-9);
    position_effectivity("platform rotation", y, f, 0, 12, 1e-11);
    mf_system_free(f);
    mf_system_free(y);

    /* On the 41 starting nodes (3.75 m apart) the touchdowns are decimetres off: the test can
     * fail. */
    mf_system *c = unadapted(yaml);
    double worst = 0.0;
    for (int l = 0; l < 3; l++) {
        double td[4] = {NAN};
        mf_solver *s = c->line[l];
        assert_int_equal(mf_record_complete_step(s, s->nstep - 1, MF_RECORD_NODES), MF_OK);
        int nt = mf_result_touchdowns(s, s->nstep - 1, td, 4);
        double off = fabs(td[0] - r.line[l].LB) / sqrt(r.line[l].H / k);
        fprintf(stderr, "  on 41 nodes: leg %d %d touchdown%s, the first %.3g layers off\n", l + 1,
                nt, nt == 1 ? "" : "s", nt > 0 ? off : NAN);
        worst = fmax(worst, nt == 1 ? off : HUGE_VAL); /* (not one: not located) */
    }
    assert_true(worst > 3.0);
    mf_system_free(c);
}

/* Stages: the fairlead moved out of the plane, then the upper line paid out 10 m. Every stage's
 * steps are checked, and the last one agrees with the end state solved statically (itself
 * adapted) to a few times the tolerance: the buoy's position over the lines' length. */
static void staged_system_should_meet_the_tolerance_at_every_step(void **state)
{
    (void)state;
    const char *fmt = "points:\n  anchor: {position: [0, 0, -100], fixed: xyz}\n"
                      "  buoy: {position: [130, 0, -50], mass: 500, volume: 2.5}\n"
                      "  fairlead: {position: %s, fixed: xyz}\n"
                      "lines:\n  - name: lower\n"
                      "    rod: {length: 150, EA: 1.0e8, weight: 300}\n"
                      "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
                      "  - name: upper\n    rod: {length: %s, EA: 1.0e8, weight: 300}\n"
                      "    ends: {start: {point: buoy}, end: {point: fairlead}}\n"
                      "discretization: {nodes: 11, tolerance: 1.0e-7}\nanalysis: {steps: 2}\n%s";
    char staged[2048], end[2048];
    snprintf(staged, sizeof staged, fmt, "[300, 0, 0]", "220",
             "stages:\n  - {steps: 2, set: {points.fairlead.position: [310, 20, 0]}}\n"
             "  - {steps: 2, set: {lines.1.rod.length: 230}}\n");
    snprintf(end, sizeof end, fmt, "[310, 20, 0]", "230", "");
    mf_system *y = adapted(staged), *z = adapted(end);
    assert_int_equal(y->nstep, 6);
    for (int l = 0; l < 2; l++)
        for (int k = 0; k < y->line[l]->nstep; k++)
            for (int q = 0; q < 3; q++) {
                double e = y->line[l]->steps[k].error_estimate[q];
                assert_true(isnan(e) || e <= TOL);
            }
    const double *a = y->steps[y->nstep - 1].q + 3, *b = z->steps[z->nstep - 1].q + 3;
    double d = sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2)) / 380.0;
    fprintf(stderr, "  staged buoy (%.9g, %.9g, %.9g) against the static end state: %.3g of L\n",
            a[0], a[1], a[2], d);
    assert_true(d <= 3 * TOL);
    assert_true(a[1] > 1.0); /* it moved out of the plane */
    mf_system_free(y);
    mf_system_free(z);
}

/* ---- passes from the pass before --------------------------------------------------------------
 */

/* The adaptive solve of YAML text with each pass started from the pass before (the default) and
 * with each from the system's start (mf_system.adapt_cold): the same passes and node sets, the
 * kept pass's points and bodies within agree (metres over `length`, radians) and its lines' end
 * forces within agree of the largest; every pass after the first warm, and fewer Newton
 * iterations in all (the outer ones and the lines' own) than the cold passes took. */
static void warm_should_match_cold(const char *name, const char *yaml, double length,
                                   double agree)
{
    mf_system *w = adapted_from(yaml, 0), *c = adapted_from(yaml, 1);
    assert_int_equal(w->adapt.passes, c->adapt.passes);
    assert_int_equal(w->adapt.met, c->adapt.met);
    assert_int_equal(w->nstep, c->nstep);
    for (int l = 0; l < w->nline; l++)
        assert_int_equal(w->line[l]->p.basis->nnodes, c->line[l]->p.basis->nnodes);
    double dq = 0.0, df = 0.0, fmax_ = 0.0;
    for (int k = 0; k < w->nstep; k++) {
        const mf_sys_step *a = &w->steps[k], *b = &c->steps[k];
        for (int i = 0; i < w->nq; i++) {
            int rot = i >= 3 * w->npt && (i - 3 * w->npt) % 6 >= 3;
            dq = fmax(dq, fabs(a->q[i] - b->q[i]) / (rot ? 1.0 : length));
        }
        for (int l = 0; l < w->nline; l++)
            for (int e = 0; e < 2; e++)
                for (int j = 0; j < 3; j++) {
                    df = fmax(df, fabs(a->end_force[l][e][j] - b->end_force[l][e][j]));
                    fmax_ = fmax(fmax_, fabs(b->end_force[l][e][j]));
                }
    }
    int wt = w->adapt_work[0] + w->adapt_work[1], ct = c->adapt_work[0] + c->adapt_work[1];
    fprintf(stderr,
            "  %s: %d passes (%d warm), %d nodes; iterations warm %d + %d, cold %d + %d (%.2f); "
            "the warm result off the cold one by %.3g (positions), %.3g (end forces)\n",
            name, w->adapt.passes, w->adapt_work[2], w->adapt.nodes, w->adapt_work[0],
            w->adapt_work[1], c->adapt_work[0], c->adapt_work[1], (double)wt / ct, dq,
            df / fmax_);
    assert_int_equal(w->adapt_work[2], w->adapt.passes - 1);
    assert_int_equal(c->adapt_work[2], 0);
    assert_true(dq <= agree);
    assert_true(df <= agree * fmax_);
    assert_true(wt < ct);
    mf_system_free(w);
    mf_system_free(c);
}

static void warm_passes_should_match_cold_ones_in_fewer_iterations(void **state)
{
    (void)state;
    const double F[6] = {4.0e5, 1.5e5, 0, 0, 0, 3.0e6};
    char yaml[8192];
    spread_text(yaml, sizeof yaml, 11, 2, "", SPREAD_L, SPREAD_W, SPREAD_EA, 600, -200, 20, -10, F);
    warm_should_match_cold("spread", yaml, SPREAD_L, 1e-9);
    buoy_text(yaml, sizeof yaml);
    warm_should_match_cold("buoy", yaml, BUOY_L1 + BUOY_L2, 1e-9);
    const double G[6] = {2.0e3, 0, 0, 0, 0, 0};
    spread_text(yaml, sizeof yaml, 41, 1, "seabed: {z: -50, stiffness: 1.0e6}\n", 150, 100, 1e7,
                140, -50, 20, 0, G);
    warm_should_match_cold("laid spread", yaml, 150, 1e-9);
}

/* ---- the points' and bodies' estimate -----------------------------------------------------------
 */

/* result.json of y: each step's error_estimate of thing `name` (a point's or a body's, "points"
 * or "bodies") the norms of y->q_estimate's at o (position, and a body's rotation), a held
 * point none. */
static void written_estimates(mf_system *y, const char *kind, const char *name, int o)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    assert_int_equal(mf_system_write_json(y, f), MF_OK);
    fclose(f);
    cJSON *doc = cJSON_Parse(text);
    assert_non_null(doc);
    cJSON *steps = cJSON_GetObjectItem(doc, "steps");
    assert_int_equal(cJSON_GetArraySize(steps), y->nstep);
    for (int k = 0; k < y->nstep; k++) {
        cJSON *step = cJSON_GetArrayItem(steps, k), *things = cJSON_GetObjectItem(step, kind);
        cJSON *e = cJSON_GetObjectItem(cJSON_GetObjectItem(things, name), "error_estimate");
        assert_non_null(e);
        for (int g = 0; g < (strcmp(kind, "bodies") ? 1 : 2); g++) {
            const double *q = y->q_estimate + (size_t)k * y->nq + o + 3 * g;
            double want = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
            cJSON *v = cJSON_GetObjectItem(e, g ? "rotation" : "position");
            assert_true(cJSON_IsNumber(v));
            assert_true(fabs(v->valuedouble - want) <= 1e-12 * want);
        }
        cJSON *anchor = cJSON_GetObjectItem(cJSON_GetObjectItem(step, "points"), "a1");
        if (!strcmp(kind, "bodies")) /* (the spread's anchors, held) */
            assert_null(cJSON_GetObjectItem(anchor, "error_estimate"));
    }
    cJSON_Delete(doc);
    free(text);
}

/* The spread's platform (its translation, metres, and its yaw) and the buoy at every step:
 * effective against a run on 4 times the nodes, itself checked against the closed forms (its
 * error below a fifth of the adapted run's, so that it is a reference for it). */
static void positions_estimate_should_be_effective_against_a_finer_run(void **state)
{
    (void)state;
    const double F[6] = {4.0e5, 1.5e5, 0, 0, 0, 3.0e6};
    char yaml[8192];
    spread_text(yaml, sizeof yaml, 11, 2, "", SPREAD_L, SPREAD_W, SPREAD_EA, 600, -200, 20, -10, F);
    mf_system *y = adapted(yaml), *f = finer(y, 4);
    assert_non_null(y->q_estimate);
    assert_int_equal(f->nstep, y->nstep);
    for (int k = 0; k < y->nstep; k++) {
        /* the anchors are held: no error */
        for (int i = 0; i < 9; i++)
            assert_true(y->q_estimate[(size_t)k * y->nq + i] == 0.0);
        position_effectivity("platform translation", y, f, k, 9, 1e-9);
        position_effectivity("platform rotation", y, f, k, 12, 1e-11);
    }
    mf_ref_body_state r;
    spread_reference(SPREAD_L, SPREAD_W, SPREAD_EA, 0, 600, -200, 20, -10, F, &r);
    double pose_y, pose_f, tension;
    pose_and_tensions(y, &r, &pose_y, &tension);
    pose_and_tensions(f, &r, &pose_f, &tension);
    fprintf(stderr, "  the pose against the closed form: adapted %.3g, finer %.3g\n", pose_y,
            pose_f);
    assert_true(pose_f <= 0.2 * pose_y);
    written_estimates(y, "bodies", "platform", 9);
    mf_system_free(f);
    mf_system_free(y);

    buoy_text(yaml, sizeof yaml);
    y = adapted(yaml);
    f = finer(y, 4);
    for (int k = 0; k < y->nstep; k++)
        position_effectivity("buoy", y, f, k, 3, 1e-9);
    written_estimates(y, "points", "buoy", 3);
    mf_system_free(f);
    mf_system_free(y);
}

/* A buoy on a vertical tether (89.95 m, w 300, EA 1e8; the buoy's net lift 45 kN): the cable hangs
 * along its chord, a state every node set represents, so the coarse levels' end forces agree with
 * the step's to below the estimate's floor (10 analysis.tolerance of the largest end force), what
 * the levels' Newton convergence leaves. The buoy's estimate was NAN (null in result.json) at
 * every step; it is the floor's size: a number, above the true error against a run on 4 times
 * the nodes (rounding: nothing resolves it better) and below what the floor allows through the
 * buoy's softest stiffness. */
static void tether_below_the_floor_should_still_estimate_the_buoy(void **state)
{
    (void)state;
    const char *yaml = "points:\n  anchor: {position: [0, 0, -100], fixed: xyz}\n"
                       "  buoy: {position: [0, 0, -10], mass: 500, volume: 5}\n"
                       "lines:\n  - name: tether\n"
                       "    rod: {length: 89.95, EI: 0, EA: 1.0e8, weight: 300}\n"
                       "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
                       "discretization: {nodes: 11, tolerance: 1.0e-6}\nanalysis: {steps: 2}\n";
    mf_system *y = adapted_from(yaml, 0), *f = finer(y, 4);
    assert_true(y->adapt.met);
    assert_non_null(y->q_estimate);
    const double lift = (1025.0 * 5.0 - 500.0) * 9.80665; /* N: the tether's top tension */
    for (int k = 0; k < y->nstep; k++) {
        const double *e = y->q_estimate + (size_t)k * y->nq + 3;
        double est = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), truth = 0.0;
        for (int i = 0; i < 3; i++)
            truth += pow(y->steps[k].q[3 + i] - f->steps[k].q[3 + i], 2);
        truth = sqrt(truth);
        /* the floor of the line's end forces through the buoy's softest direction (sideways, a
         * pendulum stiffer than its bottom tension over its length) */
        double lf = y->steps[k].load_factor, bound = 10.0 * y->base->analysis.tolerance * lf * lift;
        double soft = lf * (lift - 300.0 * 89.95) / 90.0;
        fprintf(stderr, "    step %d buoy estimate %.3g, true %.3g, the floor's bound %.3g\n",
                k + 1, est, truth, 2.0 * bound / soft);
        assert_true(isfinite(est));
        assert_true(est >= truth);
        assert_true(est > 0.0 && est <= 2.0 * bound / soft);
    }
    written_estimates(y, "points", "buoy", 3);
    mf_system_free(f);
    mf_system_free(y);
}

/* The spread of positions_estimate_should_be_effective_against_a_finer_run with a fourth line: a
 * light tether (189.9 m, w 1, EA 1e8) from a point on the seabed below the platform's start to
 * its keel, 10 m down, taut, tilted 10 degrees at the platform's offset. Its end forces agree on
 * every level to below the floor (its own estimate is the floor, 1e-9), which made the platform's
 * estimate NAN at every step; the tether counts with the floor, and the platform's estimate, the
 * legs' errors, is effective against a run on 4 times the nodes. */
static void a_line_below_the_floor_should_leave_the_platform_estimated(void **state)
{
    (void)state;
    const double F[6] = {4.0e5, 1.5e5, 0, 0, 0, 3.0e6};
    char legs[8192], yaml[9216];
    spread_text(legs, sizeof legs, 11, 2, "", SPREAD_L, SPREAD_W, SPREAD_EA, 600, -200, 20, -10, F);
    const char *disc = strstr(legs, "discretization:");
    assert_non_null(disc);
    int at = snprintf(yaml, sizeof yaml, "points:\n  t: {position: [0, 0, -200], fixed: xyz}\n%.*s",
                      (int)(disc - legs) - 8, legs + 8);
    snprintf(yaml + at, sizeof yaml - (size_t)at,
             "  - name: tether\n    rod: {length: 189.9, EA: 1.0e8, weight: 1}\n"
             "    ends: {start: {point: t}, end: {body: platform, offset: [0, 0, -10]}}\n%s", disc);
    mf_system *y = adapted(yaml), *f = finer(y, 4);
    assert_int_equal(y->nline, 4);
    for (int k = 0; k < y->nstep; k++) {
        for (int q = 0; q < 3; q++) /* the tether: every difference below the floor */
            assert_true(isnan(y->line[3]->steps[k].error_estimate[q]) ||
                        y->line[3]->steps[k].error_estimate[q] <= 1e-9);
        position_effectivity("platform translation", y, f, k, 12, 1e-9);
        position_effectivity("platform rotation", y, f, k, 15, 1e-11);
    }
    written_estimates(y, "bodies", "platform", 12);
    mf_system_free(f);
    mf_system_free(y);
}

/* A tolerance the passes cannot reach: a 20 kN clump on a cable (its kink's error falls as the
 * spacing there) at 1e-9. The run converges (MF_OK) and says so: not met, with the stalled line
 * named, the system's and the line's report the kept pass's, its estimate above the tolerance. */
static void unmet_tolerance_should_be_reported_with_its_reason(void **state)
{
    (void)state;
    const char *yaml = "points:\n  a: {position: [0, 0, 0], fixed: xyz}\n"
                       "  b: {position: [100, 0, 20], fixed: xyz}\n"
                       "lines:\n  - name: clumped\n"
                       "    rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "    ends: {start: {point: a}, end: {point: b}}\n"
                       "    point_loads: [{s: 60, force: [0, 0, -20000]}]\n"
                       "discretization: {nodes: 21, tolerance: 1.0e-9}\n"
                       "analysis: {steps: 2, tolerance: 1.0e-11}\n";
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(y);
    assert_int_equal(mf_system_adapt_run(&y, &err), MF_OK);
    const mf_adapt_report *a = &y->adapt, *la = &y->line[0]->adapt;
    fprintf(stderr, "  %d passes, %d nodes, estimate %.3g: %s\n", a->passes, a->nodes,
            fmax(a->estimate[0], fmax(a->estimate[1], a->estimate[2])), a->note);
    assert_false(a->met);
    assert_false(la->met);
    assert_true(a->passes >= 3 && a->passes <= MF_ADAPT_MAX_PASSES);
    assert_non_null(strstr(a->note, "line clumped"));
    assert_string_equal(a->note, la->note);
    assert_int_equal(a->nodes, y->line[0]->p.basis->nnodes);
    assert_true(fmax(a->estimate[0], fmax(a->estimate[1], a->estimate[2])) > 1e-9);
    assert_true(y->converged);
    mf_system_free(y);
}

/* The rules: the system's tolerance is every line's without a discretization of its own, a
 * line's own section replaces it whole; a line's tolerance with its positions, and the system's
 * on a line with seabed friction when the system has stages, are refused with their place. */
static void tolerance_should_reach_the_lines_by_the_rules(void **state)
{
    (void)state;
#define SYS                                                                                        \
    "points:\n  a: {position: [0, 0, 0], fixed: xyz}\n  b: {position: [120, 0, 50], fixed: xyz}\n" \
    "lines:\n"                                                                                     \
    "  - name: one\n    rod: {length: 150, EA: 1.0e7, weight: 100}\n"                               \
    "    ends: {start: {point: a}, end: {point: b}}\n"                                             \
    "  - name: two\n    rod: {length: 150, EA: 1.0e7, weight: 100}\n"                               \
    "    ends: {start: {point: a}, end: {point: b}}\n"
    const char *good = SYS "    discretization: {nodes: 31}\n"
                           "discretization: {nodes: 21, tolerance: 1.0e-6}\n";
    mf_error err = {0};
    mf_model *m = mf_model_parse(good, strlen(good), "good.yaml", 0, NULL, &err);
    if (!m) fprintf(stderr, "%s: %s\n", err.where, err.message);
    assert_non_null(m);
    if (!m) return;
    assert_true(m->line[0].disc.has_tolerance && m->line[0].disc.tolerance == 1e-6);
    assert_false(m->line[1].disc.has_tolerance);
    mf_model_free(m);
    const char *bad[] = {
        SYS "    discretization: {positions: [0, 50, 150], tolerance: 1.0e-6}\n",
        SYS "seabed: {z: 0, stiffness: 1.0e5, friction: 0.3}\n"
            "discretization: {tolerance: 1.0e-6}\n"
            "stages: [{steps: 2, set: {points.b.position: [118, 5, 50]}}]\n",
    };
    const char *want[] = {"lines.1.discretization.tolerance and discretization.positions",
                          "a system's line with seabed friction (lines.0)"};
    for (int k = 0; k < 2; k++) {
        memset(&err, 0, sizeof err);
        m = mf_model_parse(bad[k], strlen(bad[k]), "bad.yaml", 0, NULL, &err);
        fprintf(stderr, "  %s: %s\n", err.where, err.message);
        assert_null(m);
        assert_int_equal(err.code, MF_EINPUT);
        assert_non_null(strstr(err.where, "bad.yaml:"));
        assert_non_null(strstr(err.message, want[k]));
    }
#undef SYS
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(spread_should_meet_the_tolerance_against_the_closed_form),
        cmocka_unit_test(buoy_should_meet_the_tolerance_against_the_piecewise_catenary),
        cmocka_unit_test(laid_spread_should_locate_its_touchdowns_to_the_penalty_layer),
        cmocka_unit_test(staged_system_should_meet_the_tolerance_at_every_step),
        cmocka_unit_test(warm_passes_should_match_cold_ones_in_fewer_iterations),
        cmocka_unit_test(positions_estimate_should_be_effective_against_a_finer_run),
        cmocka_unit_test(tether_below_the_floor_should_still_estimate_the_buoy),
        cmocka_unit_test(a_line_below_the_floor_should_leave_the_platform_estimated),
        cmocka_unit_test(unmet_tolerance_should_be_reported_with_its_reason),
        cmocka_unit_test(tolerance_should_reach_the_lines_by_the_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
