/* Acceptance audit of issue 14 ("accuracy on demand") on models the other tests have not seen:
 * other lengths, weights, depths, orientations (37 degrees in plan), units (mm and kN) and a
 * translation by 1e6. References are this directory's own (tests/accuracy_ref.h): the elastic
 * laid catenary on a rigid bed in closed form, and the same line on the penalty bed of
 * docs/formulation.md (2.8) integrated exactly (RK4 along s from the laid part's exponential
 * rest, shooting on H and the lift-off), which gives the fairlead force, the anchor's vertical
 * reaction (the bed's layer), where the line leaves the contact band and T(s), x(s), z(s).
 * With an argument, the audit's wider matrix, printed, not asserted (not a ctest): "laid" (k =
 * 1e5 .. 1e9 planar, turned and moved, in mm; adapted to 1e-7, with the cost against one solve
 * on the final nodes), "even" (41 .. 241 even nodes: effectivities), "one K N", "payout [DISC]",
 * "snag [DISC] [K] [STEPS]". */
#include "support.h"

#include "accuracy_ref.h"
#include "io/result.h"
#include "solver/adapt.h"
#include "solver/record.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const double PI = 3.14159265358979323846;

static int allow_unstable; /* the audit's runs: report instead of failing */

static double cpu_now(void) { return (double)clock() / CLOCKS_PER_SEC; }

/* The model in yaml solved as mf_solver_solve does (adapted when it has a tolerance), every
 * step's fields and estimate completed; its CPU seconds in *sec. */
static mf_solver *solve(const char *yaml, double *sec)
{
    double t0 = cpu_now();
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    memset(&err, 0, sizeof err);
    if (allow_unstable) m->analysis.allow_unstable = 1;
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    int rc = mf_adapt_solve(&s, &err);
    if (rc != MF_OK) print_error("solve: rc %d: %s %s\n", rc, err.message, s->failure.reason);
    if (allow_unstable)
        for (int i = 0; i < s->nstep; i++)
            if (s->steps[i].stable != 1)
                print_message("    stage %d step %d: stable %d lowest %g negative %d\n",
                              s->steps[i].stage, s->steps[i].step, s->steps[i].stable,
                              s->steps[i].lowest, s->steps[i].negative);
    assert_int_equal(rc, MF_OK);
    assert_int_equal(mf_record_complete(s), MF_OK);
    if (sec) *sec = cpu_now() - t0;
    return s;
}

/* The node positions of step k of s as a YAML list into buf. */
static void positions_of(const mf_solver *s, int k, char *buf, size_t len)
{
    const mf_fields *f = &mf_record_at(s, k)->nodes;
    size_t o = (size_t)snprintf(buf, len, "[");
    for (int i = 0; i < f->n && o < len; i++)
        o += (size_t)snprintf(buf + o, len - o, "%s%.17g", i ? ", " : "", f->s[i]);
    if (o < len) snprintf(buf + o, len - o, "]");
}

/* ---- the laid catenary -------------------------------------------------------------------- */

/* A laid line: L, w, EA, fairlead (X, Z) from the anchor in its vertical plane, k; turned by
 * `turn` degrees about z, moved by `off` in x, y and z (the seabed with it), in m and N or
 * (mm = 1) in mm and kN. disc: the discretization's YAML mapping. */
typedef struct {
    double L, w, EA, X, Z, k, turn, off;
    int mm;
} laid_model;

typedef struct {
    int nodes, passes, met, ntd, steps;
    double td, T, Ra, est[3], err[3], cpu;
    double stretch; /* the largest |stretch - (1 + T / EA)| at the nodes */
    double tmax_s;  /* where the largest nodal tension is (s, m) */
} laid_result;

static void laid_yaml(const laid_model *c, const char *disc, char *yaml, size_t len)
{
    double ls = c->mm ? 1000.0 : 1.0, fs = c->mm ? 1e-3 : 1.0;
    double ct = cos(c->turn * PI / 180), st = sin(c->turn * PI / 180), o = c->off * ls;
    snprintf(yaml, len,
             "rod: {length: %.17g, EI: 0, EA: %.17g, weight: %.17g}\n"
             "ends: {start: {position: [%.17g, %.17g, %.17g]},\n"
             "       end: {position: [%.17g, %.17g, %.17g]}}\n"
             "seabed: {z: %.17g, stiffness: %.17g}\n"
             "discretization: %s\n"
             "analysis: {steps: 1}\n",
             c->L * ls, c->EA * fs, c->w * fs / ls, o, o, o, o + c->X * ct * ls,
             o + c->X * st * ls, o + c->Z * ls, o, c->k * fs / (ls * ls), disc);
}

/* Solves the laid line with disc, against the soft-bed reference ref: the touchdown (s, m), the
 * fairlead tension (N), the anchor's vertical reaction (N), the estimate and the true errors
 * normalized as the estimate's (nodes' position over L, tension over the largest |T|, reactions
 * over the largest reaction component). */
static laid_result laid_run(const laid_model *c, const char *disc, const ref_laid *ref)
{
    char yaml[2048];
    laid_yaml(c, disc, yaml, sizeof yaml);
    laid_result r;
    memset(&r, 0, sizeof r);
    mf_solver *s = solve(yaml, &r.cpu);
    double ls = c->mm ? 1000.0 : 1.0, fs = c->mm ? 1e-3 : 1.0;
    double ct = cos(c->turn * PI / 180), st = sin(c->turn * PI / 180), o = c->off * ls;
    r.steps = s->nstep;
    const mf_step *sp = mf_record_at(s, s->nstep - 1);
    double tdv[8];
    r.ntd = mf_result_touchdowns(s, s->nstep - 1, tdv, 8);
    r.td = r.ntd > 0 ? tdv[0] / ls : NAN;
    const double *R0 = sp->reaction[0], *R1 = sp->reaction[1];
    r.T = sqrt(R1[0] * R1[0] + R1[1] * R1[1] + R1[2] * R1[2]) / fs;
    r.Ra = R0[2] / fs;
    r.nodes = sp->nodes.n;
    r.passes = s->adapt.passes;
    r.met = s->adapt.met;
    for (int q = 0; q < 3; q++) r.est[q] = sp->error_estimate[q];
    /* true errors */
    double dp = 0, dt = 0, tmax = 0;
    for (int i = 0; i < sp->nodes.n; i++) {
        double x, z, T;
        ref_soft_at(ref, c->EA, sp->nodes.s[i] / ls, &x, &z, &T);
        double xh = ((sp->nodes.x[i] - o) * ct + (sp->nodes.y[i] - o) * st) / ls;
        double yh = (-(sp->nodes.x[i] - o) * st + (sp->nodes.y[i] - o) * ct) / ls;
        double zh = (sp->nodes.z[i] - o) / ls;
        dp = fmax(dp, sqrt((xh - x) * (xh - x) + yh * yh + (zh - z) * (zh - z)));
        dt = fmax(dt, fabs(sp->nodes.tension[i] / fs - T));
        tmax = fmax(tmax, fabs(sp->nodes.tension[i] / fs));
    }
    /* reactions in the line's plane: the anchor (-H, 0, Ra), the fairlead (H, 0, V) */
    double want[2][3] = {{-ref->H * ct, -ref->H * st, ref->Ra}, {ref->H * ct, ref->H * st, ref->V}};
    double dr = 0, rmax = 0;
    for (int e = 0; e < 2; e++)
        for (int q = 0; q < 3; q++) {
            dr = fmax(dr, fabs(sp->reaction[e][q] / fs - want[e][q]));
            rmax = fmax(rmax, fabs(sp->reaction[e][q] / fs));
        }
    r.err[0] = dp / c->L;
    r.err[1] = dt / tmax;
    r.err[2] = dr / rmax;
    /* stretch against the law (hooke) of the reported tension; where the largest tension is */
    double tm = -1;
    for (int i = 0; i < sp->nodes.n; i++) {
        r.stretch =
            fmax(r.stretch, fabs(sp->nodes.stretch[i] - 1 - sp->nodes.tension[i] / (c->EA * fs)));
        if (sp->nodes.tension[i] > tm) tm = sp->nodes.tension[i], r.tmax_s = sp->nodes.s[i] / ls;
    }
    if (allow_unstable) {
        print_message("    stretch - (1 + T/EA): %.2e; largest nodal tension at s = %g of %g\n",
                      r.stretch, r.tmax_s, c->L);
        if (s->adapt.passes > 0) {
            /* one solve on the final node set */
            static char pos[200000], d2[200100], y2[204800];
            positions_of(s, s->nstep - 1, pos, sizeof pos);
            snprintf(d2, sizeof d2, "{positions: %s}", pos);
            laid_yaml(c, d2, y2, sizeof y2);
            double t1;
            mf_solver *f = solve(y2, &t1);
            print_message("    cost: adaptive %.3f s, one solve on its %d nodes %.3f s: %.2f x\n",
                          r.cpu, r.nodes, t1, r.cpu / t1);
            mf_solver_free(f);
        }
    }
    mf_solver_free(s);
    return r;
}

static void print_laid(const char *what, const laid_model *c, const laid_result *r,
                       const ref_laid *ref)
{
    print_message("  %s k %.0e turn %g off %g %s: %d nodes %d passes met %d, %d touchdown(s) "
                  "%.5f (ref %.5f, %+.4f; layer %.4f), T %.9f (ref %.9f, %+.2e), anchor Rz "
                  "%.6f (ref %.6f), est %.2e %.2e %.2e true %.2e %.2e %.2e, eff %.2f %.2f %.2f, "
                  "cpu %.2f s\n",
                  what, c->k, c->turn, c->off, c->mm ? "mm/kN" : "m/N", r->nodes, r->passes,
                  r->met, r->ntd, r->td, ref->tdk, r->td - ref->tdk, sqrt(ref->H / c->k), r->T,
                  ref->T, r->T / ref->T - 1, r->Ra, ref->Ra, r->est[0], r->est[1], r->est[2],
                  r->err[0], r->err[1], r->err[2], r->est[0] / r->err[0], r->est[1] / r->err[1],
                  r->est[2] / r->err[2], r->cpu);
}

/* The adapted laid line: one touchdown within 0.05 m of the reference's (and within its layer
 * sqrt(H / k)), the fairlead tension within tol of the soft bed's exact one, the anchor's
 * vertical reaction within tol of the largest reaction, and the loop says it met tol. */
static void laid_adapted(const laid_model *c, double tol)
{
    ref_laid ref = {0};
    assert_int_equal(ref_laid_soft(c->L, c->w, c->EA, c->k, c->X, c->Z, &ref), 0);
    char disc[96];
    snprintf(disc, sizeof disc, "{nodes: 41, tolerance: %g}", tol);
    laid_result r = laid_run(c, disc, &ref);
    print_laid("adapted", c, &r, &ref);
    assert_true(r.met);
    assert_int_equal(r.ntd, 1);
    mf_assert_close(r.td, ref.tdk, fmin(0.05, sqrt(ref.H / c->k)), "touchdown s");
    mf_assert_rel(r.T, ref.T, tol, 1.0, "fairlead tension");
    mf_assert_close(r.Ra, ref.Ra, tol * ref.T, "the anchor's vertical reaction");
    mf_assert_close(r.stretch, 0.0, 1e-12, "stretch against 1 + T / EA");
    mf_assert_close(r.tmax_s, c->L, 1e-9 * c->L, "the largest tension at the fairlead");
}

/* 170 m of line, 320 N/m, EA 2e8, to a fairlead 130 m out and 60 m up (touchdown 79.3 m). */
#define LAID(k, turn, off, mm) {170, 320, 2e8, 130, 60, k, turn, off, mm}

static void laid_line_should_meet_1e7_on_stiff_and_soft_beds(void **state)
{
    (void)state;
    laid_model a = LAID(1e9, 0, 0, 0), b = LAID(1e6, 0, 0, 0);
    laid_adapted(&a, 1e-7);
    laid_adapted(&b, 1e-7);
}

static void laid_line_should_meet_1e7_turned_moved_and_in_mm(void **state)
{
    (void)state;
    laid_model a = LAID(1e8, 37, 1e6, 0), b = LAID(1e7, 37, 0, 1);
    laid_adapted(&a, 1e-7);
    laid_adapted(&b, 1e-7);
}

/* The estimate on even nodes (no adaptation) of the laid line turned 37 degrees, k = 1e7, its
 * touchdown layer sqrt(H / k) = 2.1 cm unresolved at 81 and 241 nodes (the layered estimate):
 * honest, the effectivity estimate / true error in [0.5, 5] for the nodes' position, the tension
 * and the reactions, the true errors against the soft bed's exact catenary (the audit's "even"
 * mode). Before each coarse level's layer window was graded to its own spacing, level C failed
 * its Newton and B's difference, its own touchdown's error, stood for the spans': 5.1 for the
 * position at 81 nodes, 9.1 and 17.6 for the position and tension at 241. */
static void laid_line_estimate_should_be_honest_on_even_nodes_at_1e7(void **state)
{
    (void)state;
    const int ns[] = {81, 241};
    static const char *what[] = {"position", "tension", "reactions"};
    for (int j = 0; j < 2; j++) {
        laid_model c = LAID(1e7, 37.0, 0.0, 0);
        ref_laid ref = {0};
        assert_int_equal(ref_laid_soft(c.L, c.w, c.EA, c.k, c.X, c.Z, &ref), 0);
        char d[64];
        snprintf(d, sizeof d, "{nodes: %d}", ns[j]);
        laid_result r = laid_run(&c, d, &ref);
        print_laid(d, &c, &r, &ref);
        assert_int_equal(r.nodes, ns[j]);
        for (int q = 0; q < 3; q++) {
            double eff = r.est[q] / r.err[q];
            if (!(eff >= 0.5 && eff <= 5.0))
                fail_msg("%d nodes: the %s's effectivity %g (estimate %g, error %g) outside "
                         "[0.5, 5]",
                         ns[j], what[q], eff, r.est[q], r.err[q]);
        }
    }
}

/* ---- the clamped hanging riser -------------------------------------------------------------- */

/* EI 3e5, EA 5e8, w 800, L 150, clamped at the hang-off along a tangent 20 degrees off the
 * vertical, its plane at 37 degrees in plan, moved by 1e6; the bottom free. Whatever the
 * clamp, the reaction is the hanging weight (0, 0, w L), and T(0) its component along the
 * clamp, w L cos 20°. */
static void riser_top_tension(int nodes, double *T0, double *Tref, double *Rz)
{
    const double L = 150, w = 800, a = 20 * PI / 180, p = 37 * PI / 180, o = 1e6;
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: %g, EI: 3.0e5, EA: 5.0e8, weight: %g}\n"
             "ends:\n"
             "  start: {position: [%g, %g, %g], tangent: [%.17g, %.17g, %.17g]}\n"
             "discretization: {nodes: %d}\n"
             "analysis: {steps: 4}\n",
             L, w, o, o, o, sin(a) * cos(p), sin(a) * sin(p), -cos(a), nodes);
    mf_solver *s = solve(yaml, NULL);
    const mf_step *sp = mf_record_at(s, s->nstep - 1);
    *T0 = sp->nodes.tension[0];
    *Tref = w * L * cos(a);
    *Rz = sp->reaction[0][2];
    int top = 0;
    for (int i = 1; i < sp->nodes.n; i++)
        if (sp->nodes.tension[i] > sp->nodes.tension[top]) top = i;
    print_message("  riser %d nodes: T(0) %.10f against w L cos 20 = %.10f (%.2e); reaction "
                  "(%.3e, %.3e, %.10f); the largest tension at s = %g\n",
                  nodes, *T0, *Tref, *T0 / *Tref - 1, sp->reaction[0][0], sp->reaction[0][1],
                  *Rz, sp->nodes.s[top]);
    /* Not at the hang-off: the internal force is the weight below, vertical, w (L - s), and T
     * its part along the tangent, which turns from 20 degrees to the vertical within the
     * bending length sqrt(EI / T) = 1.6 m; so T peaks a few metres down, below w L. */
    assert_true(sp->nodes.tension[top] >= *T0 && sp->nodes.tension[top] <= w * L);
    assert_true(sp->nodes.s[top] < 20.0);
    mf_solver_free(s);
}

static void riser_top_tension_should_be_its_reaction_at_any_node_count(void **state)
{
    (void)state;
    const int n[] = {21, 81, 641};
    for (int i = 0; i < 3; i++) {
        double T0, Tref, Rz;
        riser_top_tension(n[i], &T0, &Tref, &Rz);
        mf_assert_rel(Rz, 800.0 * 150, 1e-9, 1.0, "the hang-off's vertical reaction");
        mf_assert_rel(T0, Tref, 1e-7, 1.0, "top tension");
    }
}

/* ---- the pay-out -------------------------------------------------------------------------- */

/* 110 m of line (w 200, EA 4e8) anchored at the origin on a bed of k = 1e7, its fairlead at
 * (95, 0, 35) turned 37 degrees in plan; stage 1 pays out to 135 m while the fairlead moves to
 * 115 m out, stage 2 pays out to 160 m while it moves to 140 m (paying out more than the
 * fairlead moves leaves slack on the bed: no laid catenary, and mfrod says unstable). Every step (the keys move linearly through a stage)
 * against the soft-bed laid line of its length and fairlead. Returns the largest relative
 * fairlead tension error over the steps, and the largest touchdown error. */
static void payout_run(const char *disc, int n1, int n2, double *terr, double *tderr, int *nodes,
                       double *est, double *cpu, int *ok)
{
    const double w = 200, EA = 4e8, k = 1e7, Z = 35, c = cos(37 * PI / 180), sn = sin(37 * PI / 180);
    char yaml[2048];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 110, EI: 0, EA: %g, weight: %g}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [%.17g, %.17g, %g]}}\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: %s\n"
             "analysis: {steps: 2}\n"
             "stages:\n"
             "  - {steps: %d, set: {rod.length: 135, ends.end.position: [%.17g, %.17g, %g]}}\n"
             "  - {steps: %d, set: {rod.length: 160, ends.end.position: [%.17g, %.17g, %g]}}\n",
             EA, w, 95 * c, 95 * sn, Z, k, disc, n1, 115 * c, 115 * sn, Z, n2, 140 * c, 140 * sn,
             Z);
    mf_solver *s = solve(yaml, cpu);
    print_message("  adapt: passes %d nodes %d met %d estimate %.2e %.2e %.2e note %s\n",
                  s->adapt.passes, s->adapt.nodes, s->adapt.met, s->adapt.estimate[0],
                  s->adapt.estimate[1], s->adapt.estimate[2], s->adapt.note);
    *terr = *tderr = *est = 0;
    *ok = 1;
    *nodes = mf_record_at(s, s->nstep - 1)->nodes.n;
    for (int i = 0; i < s->nstep; i++) {
        const mf_step *sp = mf_record_at(s, i);
        if (sp->stage == 0 && sp->load_factor < 1) continue;
        double L = 110, X = 95, tau = sp->stage_parameter;
        if (sp->stage == 1) L = 110 + 25 * tau, X = 95 + 20 * tau;
        if (sp->stage == 2) L = 135 + 25 * tau, X = 115 + 25 * tau;
        ref_laid ref = {0};
        assert_int_equal(ref_laid_soft(L, w, EA, k, X, Z, &ref), 0);
        const double *R1 = sp->reaction[1];
        double T = sqrt(R1[0] * R1[0] + R1[1] * R1[1] + R1[2] * R1[2]), td[8];
        int ntd = mf_result_touchdowns(s, i, td, 8);
        double e = fabs(T / ref.T - 1), de = ntd == 1 ? fabs(td[0] - ref.tdk) : INFINITY;
        if (ntd != 1) *ok = 0;
        *terr = fmax(*terr, e);
        *tderr = fmax(*tderr, de);
        for (int q = 0; q < 3; q++)
            if (isfinite(sp->error_estimate[q])) *est = fmax(*est, sp->error_estimate[q]);
        print_message("    stage %d step %d: L %.3f, X %.3f: T %.9f (ref %.9f, %+.2e), %d "
                      "touchdown(s) %.5f (ref %.5f), est %.2e %.2e %.2e\n",
                      sp->stage, sp->step, L, X, T, ref.T, T / ref.T - 1, ntd,
                      ntd ? td[0] : NAN, ref.tdk, sp->error_estimate[0], sp->error_estimate[1],
                      sp->error_estimate[2]);
    }
    mf_solver_free(s);
}

static void payout_should_follow_the_laid_line_at_every_step(void **state)
{
    (void)state;
    double terr, tderr, est, cpu;
    int nodes, ok;
    payout_run("{nodes: 41, tolerance: 1.0e-6}", 3, 3, &terr, &tderr, &nodes, &est, &cpu, &ok);
    print_message("  pay-out adapted to 1e-6: %d nodes, largest tension error %.2e, touchdown "
                  "%.4f m, estimate %.2e, cpu %.1f s\n",
                  nodes, terr, tderr, est, cpu);
    assert_true(ok);
    assert_true(terr <= 1e-6);
    assert_true(tderr <= 0.05);
}

/* ---- the snag ----------------------------------------------------------------------------- */

/* 242 m of cable (w 150, EA 5e8) between anchors 240 m apart on a bed of k, its plane at 37
 * degrees in plan, hooked at mid-span and lifted from 2 m to 10 m in `steps` steps: by symmetry
 * each half is the laid line from its anchor to the hook, whose force is (0, 0, 2 V). */
static void snag_run(const char *disc, double k, int steps, double *herr, int *nodes, double *est,
                     double *eff, double *cpu)
{
    const double w = 150, EA = 5e8, c = cos(37 * PI / 180), sn = sin(37 * PI / 180);
    char yaml[2048];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 242, EI: 0, EA: %g, weight: %g}\n"
             "ends: {start: {position: [%.17g, %.17g, 0]}, end: {position: [%.17g, %.17g, 0]}}\n"
             "attachments: [{s: 121, position: [0, 0, 2]}]\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: %s\n"
             "analysis: {steps: 1}\n"
             "stages: [{steps: %d, set: {attachments.0.position: [0, 0, 10]}}]\n",
             EA, w, -120 * c, -120 * sn, 120 * c, 120 * sn, k, disc, steps);
    mf_solver *s = solve(yaml, cpu);
    print_message("  adapt: passes %d nodes %d met %d estimate %.2e %.2e %.2e note %s\n",
                  s->adapt.passes, s->adapt.nodes, s->adapt.met, s->adapt.estimate[0],
                  s->adapt.estimate[1], s->adapt.estimate[2], s->adapt.note);
    if (!allow_unstable) assert_true(s->adapt.passes == 0 || s->adapt.met);
    *herr = *est = 0;
    *eff = INFINITY;
    *nodes = mf_record_at(s, s->nstep - 1)->nodes.n;
    for (int i = 0; i < s->nstep; i++) {
        const mf_step *sp = mf_record_at(s, i);
        double h = sp->stage == 0 ? 2 : 2 + 8 * sp->stage_parameter;
        ref_laid ref = {0};
        assert_int_equal(ref_laid_soft(121, w, EA, k, 120, h, &ref), 0);
        const double *Rh = sp->reaction[2];
        double F = 2 * ref.V, e = sqrt(Rh[0] * Rh[0] + Rh[1] * Rh[1] + (Rh[2] - F) * (Rh[2] - F));
        /* the reactions' true error: the hook's and the anchors' ((-+H) along the line, Ra) */
        double want[2][3] = {{-ref.H * c, -ref.H * sn, ref.Ra}, {ref.H * c, ref.H * sn, ref.Ra}};
        double rmax = fmax(F, ref.H), etrue = e, td[8];
        for (int a = 0; a < 2; a++)
            for (int q = 0; q < 3; q++) etrue = fmax(etrue, fabs(sp->reaction[a][q] - want[a][q]));
        int ntd = mf_result_touchdowns(s, i, td, 8);
        *herr = fmax(*herr, e / F);
        if (!allow_unstable) {
            /* one touchdown either side, where the line leaves the bed's band */
            assert_int_equal(ntd, 2);
            mf_assert_close(td[0], ref.tdk, 0.05, "the first touchdown");
            mf_assert_close(td[1], 242 - ref.tdk, 0.05, "the second touchdown");
        }
        if (isfinite(sp->error_estimate[2])) {
            *est = fmax(*est, sp->error_estimate[2]);
            *eff = fmin(*eff, sp->error_estimate[2] / (etrue / rmax));
        } else {
            *est = INFINITY; /* no estimate at a step */
        }
        print_message("    h %.1f: hook force %.6f (ref %.6f, %+.2e; reactions' true error %.2e), %d "
                      "touchdown(s) %.4f %.4f (ref %.4f %.4f), est %.2e %.2e %.2e\n",
                      h, Rh[2], F, Rh[2] / F - 1, etrue / rmax, ntd, ntd > 0 ? td[0] : NAN,
                      ntd > 1 ? td[1] : NAN, ref.tdk, 242 - ref.tdk,
                      sp->error_estimate[0], sp->error_estimate[1], sp->error_estimate[2]);
    }
    if (allow_unstable && s->adapt.passes > 0) {
        /* one solve on the final node set */
        static char pos[200000], y2[204800];
        positions_of(s, s->nstep - 1, pos, sizeof pos);
        char *at = strstr(yaml, "discretization: ");
        snprintf(y2, sizeof y2, "%.*sdiscretization: {positions: %s}\n%s", (int)(at - yaml), yaml,
                 pos, strstr(at, "\n") + 1);
        double t1;
        mf_solver *f = solve(y2, &t1);
        print_message("  cost: adaptive %.2f s, one solve on its %d nodes %.2f s: %.2f x\n", *cpu,
                      *nodes, t1, *cpu / t1);
        mf_solver_free(f);
    }
    mf_solver_free(s);
}

static void snag_hook_force_should_meet_1e4_without_positions(void **state)
{
    (void)state;
    double herr, est, eff, cpu;
    int nodes;
    snag_run("{nodes: 61, tolerance: 1.0e-4}", 1e6, 4, &herr, &nodes, &est, &eff, &cpu);
    print_message("  snag adapted to 1e-4: %d nodes, hook force error %.2e, estimate %.2e, "
                  "smallest effectivity of the reactions %.2f, cpu %.1f s\n",
                  nodes, herr, est, eff, cpu);
    /* Before the graded retry (adapt.c, mf_adapt_grade): the third pass diverged at its first
     * step, and the kept 795 nodes, no estimate at h = 2, 4, 6, had the hook 1.2e-2 off. */
    assert_true(herr <= 1e-4);
    assert_true(est <= 1e-4);
    assert_true(eff >= 0.5);
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        /* the audit's matrix: printed */
        const char *what = argv[1];
        allow_unstable = 1;
        double terr, tderr, est, cpu, herr, eff;
        int nodes, ok;
        if (!strcmp(what, "payout")) {
            payout_run(argc > 2 ? argv[2] : "{nodes: 61}", 3, 3, &terr, &tderr, &nodes, &est,
                       &cpu, &ok);
            print_message("payout %s: %d nodes, T err %.2e, td err %.4f, est %.2e, cpu %.1f\n",
                          argc > 2 ? argv[2] : "", nodes, terr, tderr, est, cpu);
        }
        if (!strcmp(what, "snag")) {
            double k = argc > 3 ? atof(argv[3]) : 1e6;
            int st = argc > 4 ? atoi(argv[4]) : 4;
            snag_run(argc > 2 ? argv[2] : "{nodes: 101}", k, st, &herr, &nodes, &est, &eff, &cpu);
            print_message("snag %s: %d nodes, hook err %.2e, est %.2e, eff(min) %.2f, cpu %.1f\n",
                          argc > 2 ? argv[2] : "", nodes, herr, est, eff, cpu);
        }
        if (!strcmp(what, "laid")) {
            const double ks[] = {1e5, 1e6, 1e7, 1e8, 1e9};
            for (int v = 0; v < 3; v++)
                for (int i = 0; i < 5; i++) {
                    laid_model c = LAID(ks[i], v ? 37.0 : 0.0, v == 1 ? 1e6 : 0.0, v == 2);
                    ref_laid ref;
                    ref_laid_soft(c.L, c.w, c.EA, c.k, c.X, c.Z, &ref);
                    laid_result r = laid_run(&c, "{nodes: 41, tolerance: 1.0e-7}", &ref);
                    print_laid("adapted 1e-7", &c, &r, &ref);
                }
        }
        if (!strcmp(what, "one") && argc > 3) {
            laid_model c = LAID(atof(argv[2]), 37.0, 0.0, 0);
            ref_laid ref;
            ref_laid_soft(c.L, c.w, c.EA, c.k, c.X, c.Z, &ref);
            char d[64];
            snprintf(d, sizeof d, "{nodes: %s}", argv[3]);
            laid_result r = laid_run(&c, d, &ref);
            print_laid(d, &c, &r, &ref);
        }
        if (!strcmp(what, "even")) {
            const double ks[] = {1e5, 1e7, 1e9};
            const int ns[] = {41, 81, 161, 241};
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 4; j++) {
                    laid_model c = LAID(ks[i], 37.0, 0.0, 0);
                    ref_laid ref;
                    ref_laid_soft(c.L, c.w, c.EA, c.k, c.X, c.Z, &ref);
                    char d[64];
                    snprintf(d, sizeof d, "{nodes: %d}", ns[j]);
                    laid_result r = laid_run(&c, d, &ref);
                    print_laid(d, &c, &r, &ref);
                }
        }
        return 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(laid_line_should_meet_1e7_on_stiff_and_soft_beds),
        cmocka_unit_test(laid_line_should_meet_1e7_turned_moved_and_in_mm),
        cmocka_unit_test(laid_line_estimate_should_be_honest_on_even_nodes_at_1e7),
        cmocka_unit_test(riser_top_tension_should_be_its_reaction_at_any_node_count),
        cmocka_unit_test(payout_should_follow_the_laid_line_at_every_step),
        cmocka_unit_test(snag_hook_force_should_meet_1e4_without_positions),
    };
    (void)positions_of;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
