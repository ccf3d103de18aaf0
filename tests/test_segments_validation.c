/* Validation of segmented lines (issue 12, docs/validation-segments.md): the solver against the
 * independent references of src/analytic (segcat: the piecewise elastic catenary, suspended and
 * laid; shoot: the cable equations with drag, and the lazy wave), the global balance, the drag
 * tangent, and the convergence order across joints. Models are YAML, read by the real reader. */
#include "support.h"

#include "analytic/segcat.h"
#include "analytic/shoot.h"
#include "io/result.h"
#include "linalg/band.h"
#include "model/model.h"
#include "physics/assemble.h"
#include "solver/newton.h"
#include "solver/record.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RHO 1025.0
#define G 9.80665

static const mf_step *last_step(const mf_solver *s)
{
    return &s->steps[s->nstep - 1];
}

/* ---- a planar line of segments and vertical point forces, as YAML and as segcat's line --------
 */

typedef struct {
    int nseg;
    double L[8], w[8], EA[8], EI;
    int npoint;
    double s_point[8], mass[8], volume[8]; /* clumps and buoys: force (rho V - m) g along z */
    double F_point[8];                     /* filled by seg_fill */
    int steps;                             /* load steps, 0: 2 */
} segline;

static void seg_fill(segline *l)
{
    for (int j = 0; j < l->npoint; j++)
        l->F_point[j] = (RHO * l->volume[j] - l->mass[j]) * G;
}

static mf_segcat_line seg_ref(const segline *l)
{
    mf_segcat_line r = {l->nseg, l->L, l->w, l->EA, l->npoint, l->s_point, l->F_point};
    return r;
}

static double seg_length(const segline *l)
{
    double L = 0;
    for (int k = 0; k < l->nseg; k++)
        L += l->L[k];
    return L;
}

/* The model: start at the origin, end at (X, 0, Z); `extra` is appended (seabed, discretization).
 */
static mf_model *seg_model(const segline *l, double X, double Z, const char *extra)
{
    char yaml[4096];
    int n = 0;
    if (l->nseg == 1) /* the one-segment form (see uniform_line) */
        n += snprintf(yaml, sizeof yaml,
                      "rod: {length: %.17g, EA: %.17g, EI: %.17g, weight: %.17g}\n", l->L[0],
                      l->EA[0], l->EI, l->w[0]);
    else {
        n += snprintf(yaml, sizeof yaml, "rod:\n  segments:\n");
        for (int k = 0; k < l->nseg; k++)
            n += snprintf(yaml + n, sizeof yaml - (size_t)n,
                          "    - {length: %.17g, EA: %.17g, EI: %.17g, weight: %.17g}\n", l->L[k],
                          l->EA[k], l->EI, l->w[k]);
    }
    n += snprintf(yaml + n, sizeof yaml - (size_t)n,
                  "ends: {start: {position: [0, 0, 0]}, end: {position: [%.17g, 0, %.17g]}}\n", X,
                  Z);
    if (l->npoint) {
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, "point_loads:\n");
        for (int j = 0; j < l->npoint; j++)
            n += snprintf(yaml + n, sizeof yaml - (size_t)n,
                          "  - {s: %.17g, mass: %.17g, volume: %.17g}\n", l->s_point[j], l->mass[j],
                          l->volume[j]);
    }
    n += snprintf(yaml + n, sizeof yaml - (size_t)n, "analysis: {steps: %d}\n%s",
                  l->steps ? l->steps : 2, extra ? extra : "");
    assert_true(n < (int)sizeof yaml);
    return mf_test_model(yaml, 0, NULL);
}

/* The reactions balance the weights and point forces: |sum R + sum w L + sum P| <= tol * scale,
 * the scale the largest of the loads and reactions. Without drag the balance is exact in the
 * discrete equations (the seabed's reaction, when there is one, is not in the reactions: it is
 * then checked on x and y only). */
static void assert_balance(const mf_solver *s, double tol, int axes)
{
    const mf_model *m = s->m;
    const mf_step *st = last_step(s);
    double total[3] = {0, 0, 0}, scale = 0;
    for (int k = 0; k < m->nprop; k++) {
        double W = m->prop[k].weight * (m->prop[k].s1 - m->prop[k].s0);
        total[2] -= W;
        scale = fmax(scale, fabs(W));
    }
    for (int j = 0; j < m->npoint; j++)
        for (int a = 0; a < 3; a++) {
            total[a] += m->point[j].force[a];
            scale = fmax(scale, fabs(m->point[j].force[a]));
        }
    for (int e = 0; e < st->nsupport; e++)
        for (int a = 0; a < 3; a++)
            scale = fmax(scale, fabs(st->reaction[e][a]));
    double worst = 0;
    for (int a = 0; a < axes; a++) {
        double r = total[a];
        for (int e = 0; e < st->nsupport; e++)
            r += st->reaction[e][a];
        worst = fmax(worst, fabs(r) / scale);
    }
    print_message("  balance: %.1e of the load scale (%d axes)\n", worst, axes);
    for (int a = 0; a < axes; a++) {
        double r = total[a];
        for (int e = 0; e < st->nsupport; e++)
            r += st->reaction[e][a];
        char what[64];
        snprintf(what, sizeof what, "force balance, axis %d", a);
        mf_assert_close(r, 0.0, tol * scale, what);
    }
}

/* Worst errors of a solved segmented line against a segcat solution: the reactions relative to
 * the largest tension, the node positions relative to the length, the node tensions relative to
 * the largest tension. */
typedef struct {
    double reaction, position, tension, H;
} seg_errors;

static seg_errors seg_compare(const mf_solver *s, const segline *l, const mf_segcat *c)
{
    mf_segcat_line r = seg_ref(l);
    const mf_step *st = last_step(s);
    double L = seg_length(l);
    double Tmax = fmax(hypot(c->H, c->Va), hypot(c->H, c->Vb));
    double want[2][3] = {{-c->H, 0, -c->Va}, {c->H, 0, c->Vb}};
    seg_errors e = {0, 0, 0, fabs(-st->reaction[0][0] - c->H) / c->H};
    for (int k = 0; k < 2; k++)
        for (int a = 0; a < 3; a++)
            e.reaction = fmax(e.reaction, fabs(st->reaction[k][a] - want[k][a]) / Tmax);
    const mf_fields *f = &st->nodes;
    for (int i = 0; i < f->n; i++) {
        double x, z, T;
        assert_int_equal(mf_segcat_eval(&r, c, f->s[i], &x, &z, &T), MF_OK);
        e.position = fmax(e.position, hypot(f->x[i] - x, f->z[i] - z) / L);
        e.position = fmax(e.position, fabs(f->y[i]) / L);
        (void)T;
    }
    return e;
}

/* ---- 1. suspended chain-wire-chain (and a two-segment line) against segcat ------------------- */

static segline chain_wire_chain(void)
{
    segline l = {
        .nseg = 3, .L = {60, 400, 40}, .w = {1200, 40, 1200}, .EA = {7.5e8, 1.2e8, 7.5e8}, .EI = 0};
    return l;
}

static void suspended_case(const segline *l0, double X, double Z, const char *extra, double tol,
                           const char *what, seg_errors *out)
{
    segline l = *l0;
    seg_fill(&l);
    mf_segcat_line r = seg_ref(&l);
    mf_segcat c;
    assert_int_equal(mf_segcat_solve(&r, X, Z, &c), MF_OK);
    mf_model *m = seg_model(&l, X, Z, extra);
    mf_solver *s = mf_test_solve_model(m);
    assert_int_equal(mf_record_complete(s), MF_OK);
    assert_int_equal(last_step(s)->stable, 1);
    seg_errors e = seg_compare(s, &l, &c);
    print_message(
        "%s to (%g, %g), %d nodes: Va %.6g H %.6g, reactions %.2e of T_max, positions %.2e of "
        "L\n",
        what, X, Z, last_step(s)->nodes.n, c.Va, c.H, e.reaction, e.position);
    if (out) *out = e;
    if (tol > 0) {
        char w[160];
        snprintf(w, sizeof w, "%s: reactions / T_max", what);
        mf_assert_close(e.reaction, 0.0, tol, w);
        snprintf(w, sizeof w, "%s: node positions / L", what);
        mf_assert_close(e.position, 0.0, tol, w);
    }
    assert_balance(s, 1e-10, 3);
    mf_solver_free(s);
    mf_model_free(m);
}

static void chain_wire_chain_should_match_segcat_at_default_nodes(void **state)
{
    (void)state;
    segline l = chain_wire_chain();
    const double ends[][2] = {{400, 200}, {460, 100}, {470, 150}, {430, 250}};
    for (int k = 0; k < 4; k++)
        suspended_case(&l, ends[k][0], ends[k][1], NULL, 1e-8, "chain-wire-chain", NULL);
}

/* A slack leg whose sag bottoms out in the heavy chain next to the first joint (V = 0 at
 * s = 59.7): there the bend radius H/w is 6 m, three node spacings of the default 251 nodes.
 * The reactions still meet 1e-8 (1.5e-9), the node positions do not: 1.6e-7 of L (80 um) at
 * s = 56-58, 4.1e-6, 1.7e-8, 6.9e-10 at 126, 501, 1001 nodes. Along x = 250 ... 375 at z = 200
 * the default's position error is 6e-7 ... 4e-8 of L, falling as H/w grows. The default rule
 * (20 intervals in the shortest segment) does not look at the bend radius; the tolerance here is
 * the measured level (reported to the lead). */
static void slack_chain_wire_chain_should_match_segcat_where_the_sag_is_resolved(void **state)
{
    (void)state;
    segline l = chain_wire_chain();
    seg_errors e;
    suspended_case(&l, 300, 250, NULL, 0, "slack chain-wire-chain", &e);
    mf_assert_close(e.reaction, 0.0, 1e-8, "slack: reactions / T_max, default nodes");
    mf_assert_close(e.position, 0.0, 3e-7, "slack: positions / L, default nodes");
    suspended_case(&l, 300, 250, "discretization: {nodes: 1001}\n", 1e-8, "slack chain-wire-chain",
                   NULL);
}

static void two_segments_should_match_segcat_at_default_nodes(void **state)
{
    (void)state;
    segline l = {.nseg = 2, .L = {120, 300}, .w = {900, 60}, .EA = {6e8, 2e8}};
    suspended_case(&l, 360, 150, NULL, 1e-8, "chain-wire", NULL);
    suspended_case(&l, 390, 80, NULL, 1e-8, "chain-wire", NULL);
}

/* A clump at the first joint and a buoy at the second (net upward): segcat with the same
 * vertical forces, (rho V - m) g. */
static void clumps_and_buoys_at_joints_should_match_segcat_at_default_nodes(void **state)
{
    (void)state;
    segline l = chain_wire_chain();
    l.npoint = 2;
    l.s_point[0] = 60, l.mass[0] = 5000, l.volume[0] = 0.6;   /* clump, -43 kN */
    l.s_point[1] = 460, l.mass[1] = 2000, l.volume[1] = 10.0; /* buoy, +81 kN */
    suspended_case(&l, 420, 220, NULL, 1e-8, "clump and buoy at joints", NULL);
    /* In 2 load steps this one lands on an unstable folded equilibrium near the buoy (flagged
     * "stable": false, reactions 14 % off); in 10 it follows the stable branch. */
    l.steps = 10;
    suspended_case(&l, 380, 250, NULL, 1e-8, "clump and buoy at joints", NULL);
}

/* A buoy inside the wire, at a node (s = 250) but not at a joint. With EI = 0 the line kinks
 * there, and the trial field is C1 inside a segment: the error is first order in the spacing
 * (measured: reactions 1.2e-4, 3.2e-5, 1.6e-5, 8.1e-6, 4.1e-6 of T_max at 126, 251, 501, 1001,
 * 2001 nodes; positions 8.0e-5 ... 1.2e-5 of L). The same line with a joint at the buoy (the
 * wire cut in two identical segments, whose slopes are split there) is back at 5e-12. The
 * tolerance of the first is the measured level, not the 1e-8 (reported to the lead). */
static void buoy_inside_a_segment_should_match_segcat_to_first_order(void **state)
{
    (void)state;
    segline l = chain_wire_chain();
    l.npoint = 3;
    l.s_point[0] = 60, l.mass[0] = 5000, l.volume[0] = 0.6;
    l.s_point[1] = 460, l.mass[1] = 2000, l.volume[1] = 10.0;
    l.s_point[2] = 250, l.mass[2] = 500, l.volume[2] = 4.0; /* buoy inside the wire, +35 kN */
    seg_errors e251, e501;
    suspended_case(&l, 420, 220, NULL, 0, "a buoy inside the wire", &e251);
    mf_assert_close(e251.reaction, 0.0, 6e-5, "buoy inside: reactions / T_max, 251 nodes");
    mf_assert_close(e251.position, 0.0, 2e-4, "buoy inside: positions / L, 251 nodes");
    suspended_case(&l, 420, 220, "discretization: {nodes: 501}\n", 0, "a buoy inside the wire",
                   &e501);
    assert_true(e501.reaction < 0.6 * e251.reaction); /* converging, at least first order */
    segline cut = {.nseg = 4,
                   .L = {60, 190, 210, 40},
                   .w = {1200, 40, 40, 1200},
                   .EA = {7.5e8, 1.2e8, 1.2e8, 7.5e8},
                   .npoint = 3,
                   .s_point = {60, 460, 250},
                   .mass = {5000, 2000, 500},
                   .volume = {0.6, 10, 4}};
    suspended_case(&cut, 420, 220, NULL, 1e-8, "the buoy at a joint of the cut wire", NULL);
}

/* ---- 2. touching down: an anchor on a stiff frictionless seabed, against segcat laid --------- */

/* The seabed is a penalty: the laid part sinks w/k below z = 0 (1.2e-6 m for the chain on
 * k = 1e9), which moves the fairlead by that much relative to the seabed: O(w/k / Z) on H,
 * 1e-8 here. The touchdown, where the curvature jumps (EI = 0), is inside an interval. */
typedef struct {
    double H, Vb, position, td;
} laid_errors;

static laid_errors laid_case(const segline *l0, double X, double Z, const char *extra,
                             const char *what)
{
    segline l = *l0;
    seg_fill(&l);
    mf_segcat_line r = seg_ref(&l);
    mf_segcat c;
    assert_int_equal(mf_segcat_solve_laid(&r, X, Z, &c), MF_OK);
    char more[512];
    snprintf(more, sizeof more, "seabed: {z: 0, stiffness: 1.0e9}\n%s", extra ? extra : "");
    mf_model *m = seg_model(&l, X, Z, more);
    mf_solver *s = mf_test_solve_model(m);
    assert_int_equal(mf_record_complete(s), MF_OK);
    const mf_step *st = last_step(s);
    double L = seg_length(&l), Tb = hypot(c.H, c.Vb);
    laid_errors e = {fabs(st->reaction[1][0] - c.H) / c.H, fabs(st->reaction[1][2] - c.Vb) / Tb, 0,
                     0};
    const mf_fields *f = &st->nodes;
    for (int i = 0; i < f->n; i++) {
        double x, z;
        assert_int_equal(mf_segcat_eval(&r, &c, f->s[i], &x, &z, NULL), MF_OK);
        e.position = fmax(e.position, hypot(f->x[i] - x, f->z[i] - z) / L);
    }
    double td[8];
    int ntd = mf_result_touchdowns(s, s->nstep - 1, td, 8);
    e.td = ntd ? fabs(td[ntd - 1] - c.s_td) : INFINITY; /* the last: where the line lifts off */
    print_message("%s to (%g, %g), %d nodes: H %.6g, s_td %.3f: H %.2e, Vb %.2e of T, positions "
                  "%.2e of L, touchdown %.3g m; anchor V %.3g N, stable %d\n",
                  what, X, Z, f->n, c.H, c.s_td, e.H, e.Vb, e.position, e.td, st->reaction[0][2],
                  st->stable);
    assert_true(ntd >= 1);
    assert_int_equal(st->stable, 1);
    assert_balance(s, 1e-10, 2); /* the seabed's reaction is vertical */
    mf_solver_free(s);
    mf_model_free(m);
    return e;
}

/* Measured (docs/validation-segments.md): the error is the touchdown's, where the curvature
 * jumps inside an interval (EI = 0), not the penalty's (w/k = 4e-8 m on the wire); it falls
 * roughly first order. At (400, 200), s_td = 185.9 in the wire: H 2.4e-7, 2.8e-7, 1.3e-7 at 251,
 * 501, 1001 nodes; at (420, 120), s_td = 347.4: H 5.1e-6, 3.8e-6, 7.9e-7. The held anchor takes
 * part of the first interval's chain weight: 180 N at 251 nodes, halving with the spacing
 * (segcat: 0). At 251 nodes the touchdown count is 3 at (400, 200): lift-offs of the order of
 * the penetration, 2.6 m apart, past the node-spacing gap rule; the last is 1.9 m short. Taut
 * laid legs, (440, 150) and (470, 100), do not converge at all (reported to the lead). */
static void laid_chain_wire_chain_should_match_segcat_on_the_seabed(void **state)
{
    (void)state;
    segline l = chain_wire_chain();
    laid_errors e = laid_case(&l, 400, 200, NULL, "laid chain-wire-chain");
    mf_assert_close(e.H, 0.0, 1e-6, "laid (400, 200): H, default nodes");
    mf_assert_close(e.Vb, 0.0, 1e-7, "laid (400, 200): fairlead V / T");
    mf_assert_close(e.position, 0.0, 3e-7, "laid (400, 200): positions / L");
    mf_assert_close(e.td, 0.0, 4.0, "laid (400, 200): touchdown within two spacings (m)");
    e = laid_case(&l, 400, 200, "discretization: {nodes: 1001}\n", "laid chain-wire-chain");
    mf_assert_close(e.H, 0.0, 3e-7, "laid (400, 200): H, 1001 nodes");
    mf_assert_close(e.td, 0.0, 1.0, "laid (400, 200): touchdown, 1001 nodes (m)");
    e = laid_case(&l, 420, 120, NULL, "laid chain-wire-chain");
    mf_assert_close(e.H, 0.0, 1e-5, "laid (420, 120): H, default nodes");
    mf_assert_close(e.position, 0.0, 2e-6, "laid (420, 120): positions / L");
    /* 8.17 m measured (a little over four spacings; 8.16 before the seabed's rounding band was
     * taken from the segments' mean weight, when it was 1e-9 L): the touchdown converges at
     * first order, as the 1001-node case below shows. */
    mf_assert_close(e.td, 0.0, 10.0, "laid (420, 120): touchdown within five spacings (m)");
    e = laid_case(&l, 420, 120, "discretization: {nodes: 1001}\n", "laid chain-wire-chain");
    mf_assert_close(e.H, 0.0, 2e-6, "laid (420, 120): H, 1001 nodes");
    mf_assert_close(e.td, 0.0, 1.5, "laid (420, 120): touchdown, 1001 nodes (m)"); /* 1.14 */
}

/* ---- 3. a lazy wave: riser, buoyancy section, riser, touching down; against shooting -------- */

/* The reference is mf_shoot_solve_laid (rk8pd along s and a 2x2 hybrids on H and s_td), not
 * segcat: the cable equations integrated, sharing no closed form with the catenary. */
static void lazy_wave_case(const char *extra, int with_clump, int direct, double tol_H,
                           double tol_pos, double tol_td, const char *what)
{
    segline l = {
        .nseg = 3, .L = {700, 250, 450}, .w = {900, -700, 900}, .EA = {6e8, 3e8, 6e8}, .steps = 4};
    if (with_clump) {
        l.npoint = 1;
        l.s_point[0] = 950, l.mass[0] = 2500, l.volume[0] = 0.3; /* at the buoyancy's end */
    }
    seg_fill(&l);
    double Fp[8][3] = {{0}};
    for (int j = 0; j < l.npoint; j++)
        Fp[j][2] = l.F_point[j];
    mf_shoot_line sl = {.nseg = 3,
                        .L = l.L,
                        .w = l.w,
                        .EA = l.EA,
                        .npoint = l.npoint,
                        .s_point = l.s_point,
                        .F_point = (const double(*)[3])Fp,
                        .rho = RHO};
    const double start[3] = {0, 0, 0}, end[3] = {1000, 0, 500};
    mf_shoot ref;
    assert_int_equal(mf_shoot_solve_laid(&sl, start, end, NULL, &ref), MF_OK);
    /* Solved directly (direct), the line starts from the piecewise laid catenary of its own
     * weights (src/solver/initial.c); before that start existed every start diverged at the
     * first load step. Staged (!direct): first solved with the section as heavy as the riser,
     * then a stage of 5 steps takes the section's weight to -700; both must agree with the
     * reference. */
    char more[512];
    if (direct)
        snprintf(more, sizeof more, "seabed: {z: 0, stiffness: 1.0e9}\n%s", extra ? extra : "");
    else
        snprintf(more, sizeof more,
                 "seabed: {z: 0, stiffness: 1.0e9}\n"
                 "stages: [{steps: 5, set: {rod.segments.1.weight: %.17g}}]\n%s",
                 l.w[1], extra ? extra : "");
    segline first = l;
    if (!direct) first.w[1] = l.w[0];
    mf_model *m = seg_model(&first, end[0], end[2], more);
    mf_solver *s = mf_test_solve_model(m);
    assert_int_equal(mf_record_complete(s), MF_OK);
    const mf_step *st = last_step(s);
    assert_int_equal(st->stage, direct ? 0 : 1);
    mf_assert_close(s->m->prop[1].weight, l.w[1], 0.0, "the stage's buoyancy weight");
    const mf_fields *f = &st->nodes;
    double L = seg_length(&l), TL = hypot(ref.FL[0], ref.FL[2]), pos = 0, arch = -INFINITY;
    for (int i = 0; i < f->n; i++) {
        double r[3];
        assert_int_equal(mf_shoot_eval(&sl, &ref, f->s[i], r, NULL), MF_OK);
        pos = fmax(pos, hypot(f->x[i] - r[0], f->z[i] - r[2]) / L);
        if (f->s[i] >= 700 && f->s[i] <= 950) arch = fmax(arch, f->z[i]);
    }
    double td[8];
    int ntd = mf_result_touchdowns(s, s->nstep - 1, td, 8);
    double eH = fabs(st->reaction[1][0] - ref.H) / ref.H;
    double eV = fabs(st->reaction[1][2] - ref.FL[2]) / TL;
    double etd = ntd ? fabs(td[ntd - 1] - ref.s_td) : INFINITY;
    print_message("%s, %d nodes: H %.6g, s_td %.3f: H %.2e, hang-off V %.2e of T, positions "
                  "%.2e of L, touchdown %.3g m (%d), stable %d\n",
                  what, f->n, ref.H, ref.s_td, eH, eV, pos, etd, ntd, st->stable);
    assert_int_equal(st->stable, 1);
    mf_assert_close(eH, 0.0, tol_H, "lazy wave: H at the hang-off");
    mf_assert_close(eV, 0.0, tol_H, "lazy wave: hang-off V / T");
    mf_assert_close(pos, 0.0, tol_pos, "lazy wave: node positions / L");
    assert_true(ntd >= 1);
    mf_assert_close(etd, 0.0, tol_td, "lazy wave: touchdown (m)");
    /* The buoyancy section arches: its top is above the sag bend's bottom either side. */
    double z_sag, z_hog;
    {
        double r[3];
        mf_shoot_eval(&sl, &ref, 700, r, NULL);
        z_sag = r[2];
        mf_shoot_eval(&sl, &ref, 825, r, NULL);
        z_hog = r[2];
    }
    assert_true(z_hog > z_sag && arch > z_sag);
    assert_balance(s, 1e-10, 2);
    mf_solver_free(s);
    mf_model_free(m);
}

/* The lazy wave's buoyancy given as a rod.load table on a uniform line (weight 900, EA 6e8, an
 * upward 1600 N/m over s in [700, 950], its steps spread over 1 mm), solved directly: before the
 * piecewise-catenary start took a vertical load table in (src/solver/initial.c), the uniform
 * start with the mean weight diverged at 1/1024 of the first step (issue 11's example); the
 * staged buoyancy solved it. Against shooting of the same line with the section's net weight
 * -700 (EA 6e8 throughout). Measured at 561 nodes: H 2.2e-6, positions 1.05e-6 of L. */
static void lazy_wave_with_a_load_table_should_solve_directly_and_match_shooting(void **state)
{
    (void)state;
    const double Ls[3] = {700, 250, 450}, w[3] = {900, -700, 900}, EA[3] = {6e8, 6e8, 6e8};
    mf_shoot_line sl = {.nseg = 3, .L = Ls, .w = w, .EA = EA, .rho = RHO};
    const double start[3] = {0, 0, 0}, end[3] = {1000, 0, 500};
    mf_shoot ref;
    assert_int_equal(mf_shoot_solve_laid(&sl, start, end, NULL, &ref), MF_OK);
    mf_solver *s = mf_test_solve(
        "rod:\n  length: 1400\n  EI: 0\n  EA: 6.0e8\n  weight: 900\n"
        "  load: {s: [0, 699.9995, 700.0005, 949.9995, 950.0005, 1400],\n"
        "         value: [[0,0,0], [0,0,0], [0,0,1600], [0,0,1600], [0,0,0], [0,0,0]]}\n"
        "ends: {start: {position: [0, 0, 0]}, end: {position: [1000, 0, 500]}}\n"
        "seabed: {z: 0, stiffness: 1.0e9}\n"
        "discretization: {nodes: 561}\n");
    assert_int_equal(mf_record_complete(s), MF_OK);
    const mf_step *st = last_step(s);
    const mf_fields *f = &st->nodes;
    double pos = 0.0;
    for (int i = 0; i < f->n; i++) {
        double r[3];
        assert_int_equal(mf_shoot_eval(&sl, &ref, f->s[i], r, NULL), MF_OK);
        pos = fmax(pos, hypot(f->x[i] - r[0], f->z[i] - r[2]) / 1400.0);
    }
    double eH = fabs(st->reaction[1][0] - ref.H) / ref.H;
    print_message("lazy wave, load table, 561 nodes: %d steps, %d Newton iterations; H %.2e, "
                  "positions %.2e of L\n",
                  s->nstep, s->total_iterations, eH, pos);
    assert_int_equal(s->nstep, 10);
    assert_int_equal(st->stable, 1);
    mf_assert_close(eH, 0.0, 5e-6, "H at the hang-off");
    mf_assert_close(pos, 0.0, 2e-6, "node positions / L");
    mf_solver_free(s);
}

/* Measured: H 3.2e-5, 2.2e-6, 5.8e-7 at 113 (the default), 561, 1121 nodes (about second order
 * past 561), positions 1.0e-5, 8.9e-7, 2.4e-7 of L, the touchdown 15, 2.6, 1.3 m off (first
 * order; 3 touchdowns found at 113). With a clump at the buoyancy's upper end: H 1.6e-5 and
 * 4.7e-7 at 113 and 561, the touchdown 49 m (four spacings) and 3.1 m off. The limit is the
 * touchdown's curvature jump inside an interval (EI = 0), as on the laid leg. */
static void lazy_wave_should_match_the_shooting_solution(void **state)
{
    (void)state;
    lazy_wave_case(NULL, 0, 0, 1e-4, 5e-5, 5 * 12.5, "lazy wave");
    lazy_wave_case("discretization: {nodes: 561}\n", 0, 0, 5e-6, 2e-6, 5.0, "lazy wave");
    lazy_wave_case("discretization: {nodes: 1121}\n", 0, 0, 1.5e-6, 5e-7, 2.0, "lazy wave");
    lazy_wave_case(NULL, 1, 0, 1e-4, 5e-5, 5 * 12.5, "lazy wave with a clump");
    lazy_wave_case("discretization: {nodes: 561}\n", 1, 0, 1e-6, 5e-7, 5.0,
                   "lazy wave with a clump");
    /* The same lines solved directly, without the staged buoyancy. */
    lazy_wave_case(NULL, 0, 1, 1e-4, 5e-5, 5 * 12.5, "lazy wave, direct");
    lazy_wave_case("discretization: {nodes: 561}\n", 1, 1, 1e-6, 5e-7, 5.0,
                   "lazy wave with a clump, direct");
}

/* ---- 4. current: drag alone, and weight with a current table; against shooting -------------- */

/* A 3D line with drag: segment k has weight w (given, or from mass and diameter in air minus
 * buoyancy: mass_given), diameter d and the drag coefficients; ends held at start and end. */
typedef struct {
    int nseg;
    double L[4], w[4], EA[4], d[4], cdn[4], cda[4], mass[4];
    int mass_given[4];
    double start[3], end[3];
    int ncur;
    double cur_z[4], cur_u[4][3], uniform[3];
    int steps;
} cable;

static mf_model *cable_model(const cable *c, const char *extra)
{
    char yaml[4096];
    int n = snprintf(yaml, sizeof yaml, "rod:\n  segments:\n");
    for (int k = 0; k < c->nseg; k++) {
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, "    - {length: %.17g, EA: %.17g, EI: 0, ",
                      c->L[k], c->EA[k]);
        if (c->mass_given[k])
            n += snprintf(yaml + n, sizeof yaml - (size_t)n, "mass: %.17g, ", c->mass[k]);
        else
            n += snprintf(yaml + n, sizeof yaml - (size_t)n, "weight: %.17g, ", c->w[k]);
        n += snprintf(yaml + n, sizeof yaml - (size_t)n,
                      "diameter: %.17g, Cd_normal: %.17g, Cd_axial: %.17g}\n", c->d[k], c->cdn[k],
                      c->cda[k]);
    }
    n += snprintf(yaml + n, sizeof yaml - (size_t)n,
                  "ends: {start: {position: [%.17g, %.17g, %.17g]}, end: {position: [%.17g, %.17g, "
                  "%.17g]}}\nenvironment:\n  water_density: %.17g\n  current: ",
                  c->start[0], c->start[1], c->start[2], c->end[0], c->end[1], c->end[2], RHO);
    if (c->ncur) {
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, "{z: [");
        for (int i = 0; i < c->ncur; i++)
            n += snprintf(yaml + n, sizeof yaml - (size_t)n, "%s%.17g", i ? ", " : "", c->cur_z[i]);
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, "], velocity: [");
        for (int i = 0; i < c->ncur; i++)
            n += snprintf(yaml + n, sizeof yaml - (size_t)n, "%s[%.17g, %.17g, %.17g]",
                          i ? ", " : "", c->cur_u[i][0], c->cur_u[i][1], c->cur_u[i][2]);
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, "]}\n");
    } else
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, "[%.17g, %.17g, %.17g]\n", c->uniform[0],
                      c->uniform[1], c->uniform[2]);
    n += snprintf(yaml + n, sizeof yaml - (size_t)n, "analysis: {steps: %d}\n%s",
                  c->steps ? c->steps : 4, extra ? extra : "");
    assert_true(n < (int)sizeof yaml);
    return mf_test_model(yaml, 0, NULL);
}

typedef struct {
    double reaction, position;
} cable_errors;

/* The model against mf_shoot_solve: reactions (start -F0, end +FL) relative to the largest end
 * tension, node positions (3D) relative to L. */
static cable_errors cable_case(cable c, const char *extra, const char *what)
{
    for (int k = 0; k < c.nseg; k++)
        if (c.mass_given[k]) /* the weight the reader derives, from the facts of buoyancy */
            c.w[k] = c.mass[k] * G - RHO * G * 3.14159265358979323846 * c.d[k] * c.d[k] / 4;
    mf_shoot_line sl = {.nseg = c.nseg,
                        .L = c.L,
                        .w = c.w,
                        .EA = c.EA,
                        .diameter = c.d,
                        .cd_normal = c.cdn,
                        .cd_axial = c.cda,
                        .rho = RHO,
                        .ncur = c.ncur,
                        .cur_z = c.cur_z,
                        .cur_u = (const double(*)[3])c.cur_u};
    memcpy(sl.cur_uniform, c.uniform, sizeof c.uniform);
    mf_shoot ref;
    assert_int_equal(mf_shoot_solve(&sl, c.start, c.end, NULL, &ref), MF_OK);
    mf_model *m = cable_model(&c, extra);
    for (int k = 0; k < c.nseg; k++)
        mf_assert_rel(m->prop[k].weight, c.w[k], 1e-14, 1.0, "derived segment weight");
    mf_solver *s = mf_test_solve_model(m);
    assert_int_equal(mf_record_complete(s), MF_OK);
    const mf_step *st = last_step(s);
    double L = 0,
           T = fmax(sqrt(ref.F0[0] * ref.F0[0] + ref.F0[1] * ref.F0[1] + ref.F0[2] * ref.F0[2]),
                    sqrt(ref.FL[0] * ref.FL[0] + ref.FL[1] * ref.FL[1] + ref.FL[2] * ref.FL[2]));
    for (int k = 0; k < c.nseg; k++)
        L += c.L[k];
    cable_errors e = {0, 0};
    for (int a = 0; a < 3; a++) {
        e.reaction = fmax(e.reaction, fabs(st->reaction[0][a] + ref.F0[a]) / T);
        e.reaction = fmax(e.reaction, fabs(st->reaction[1][a] - ref.FL[a]) / T);
    }
    const mf_fields *f = &st->nodes;
    for (int i = 0; i < f->n; i++) {
        double r[3];
        assert_int_equal(mf_shoot_eval(&sl, &ref, f->s[i], r, NULL), MF_OK);
        double dx = f->x[i] - r[0], dy = f->y[i] - r[1], dz = f->z[i] - r[2];
        e.position = fmax(e.position, sqrt(dx * dx + dy * dy + dz * dz) / L);
    }
    print_message("%s, %d nodes (%dD): F0 [%.6g, %.6g, %.6g]: reactions %.2e of T, positions "
                  "%.2e of L, stable %d\n",
                  what, f->n, s->p.d, ref.F0[0], ref.F0[1], ref.F0[2], e.reaction, e.position,
                  st->stable);
    assert_int_equal(st->stable, 1);
    mf_solver_free(s);
    mf_model_free(m);
    return e;
}

/* Weightless: the drag alone, across and along the line (a current oblique to the chord), in
 * two segments of different diameter; pretensioned by a chord 0.05 % longer than the line. */
static cable weightless_cable(void)
{
    cable c = {.nseg = 2,
               .L = {50, 50},
               .w = {0, 0},
               .EA = {1e7, 1e7},
               .d = {0.1, 0.2},
               .cdn = {1.2, 1.0},
               .cda = {0.008, 0.02},
               .start = {0, 0, 0},
               .end = {100.05, 0, 0},
               .uniform = {0.3, 1.0, 0}};
    return c;
}

static cable weighted_cable(void)
{
    cable c = {.nseg = 3,
               .L = {60, 400, 40},
               .w = {1200, 0, 1200},
               .EA = {7.5e8, 1.2e8, 7.5e8},
               .d = {0.14, 0.08, 0.14},
               .cdn = {2.4, 1.2, 2.4},
               .cda = {1.15, 0.008, 1.15},
               .mass = {0, 12.0, 0},
               .mass_given = {0, 1, 0},
               .start = {0, 0, 0},
               .end = {420, 30, 200},
               .ncur = 3,
               .cur_z = {200, 100, 0},
               .cur_u = {{1.0, 0.4, 0}, {0.6, 0.3, 0}, {0.2, 0, 0}}};
    return c;
}

/* Measured: the weightless cable 3.8e-13 (reactions) and 2.1e-13 (positions) at the default 41
 * nodes; the chain-wire-chain in the sheared table 2.3e-9 and 1.1e-9 at the default 251, 3.2e-10
 * and 1.7e-10 at 1001 (the table's kink at z = 100 puts a jump in the drag's slope inside an
 * interval). The shooting solution itself is good to about 1e-12 (docs/references.md). */
static void cable_in_a_current_should_match_the_shooting_solution(void **state)
{
    (void)state;
    cable_errors e = cable_case(weightless_cable(), NULL, "weightless cable in a uniform current");
    mf_assert_close(e.reaction, 0.0, 1e-11, "weightless cable: reactions / T");
    mf_assert_close(e.position, 0.0, 1e-11, "weightless cable: positions / L");
    e = cable_case(weighted_cable(), NULL, "chain-wire-chain in a current table");
    mf_assert_close(e.reaction, 0.0, 1e-8, "current table: reactions / T, default nodes");
    mf_assert_close(e.position, 0.0, 1e-8, "current table: positions / L, default nodes");
    e = cable_case(weighted_cable(), "discretization: {nodes: 1001}\n",
                   "chain-wire-chain in a current table");
    mf_assert_close(e.reaction, 0.0, 1e-9, "current table: reactions / T, 1001 nodes");
    mf_assert_close(e.position, 0.0, 1e-9, "current table: positions / L, 1001 nodes");
}

/* The drag's tangent (a follower load: its r' terms and, in a current table, its height term)
 * against central differences of the residual, on segments of different diameters and drag
 * coefficients, in a 3D current with a y-component, at a perturbed state. The whole tangent is
 * checked (mf_test_tangent_against_differences), and then the drag's part alone: the same line
 * without current, at the same state, is subtracted from both sides, so that a drag term
 * missing from the tangent cannot hide below the elastic entries (EA = 1e8 N). */
static void drag_tangent_should_match_finite_differences_on_segments(void **state)
{
    (void)state;
    cable c = weighted_cable(), still = weighted_cable();
    still.ncur = 0;
    mf_model *m = cable_model(&c, "discretization: {nodes: 15}\n");
    mf_model *m0 = cable_model(&still, "discretization: {nodes: 15}\n");
    mf_error err;
    mf_solver *s = mf_solver_alloc(m, &err), *s0 = mf_solver_alloc(m0, &err);
    assert_non_null(s);
    assert_non_null(s0);
    assert_int_equal(s->p.d, 3);
    assert_int_equal(s->p.basis->nseg, 3);
    int n = s->p.lay.ndof;
    assert_int_equal(s0->p.lay.ndof, n);
    assert_int_equal(s0->p.d, 3); /* the end's y = 30 keeps the still line 3D */
    mf_test_seed(1212);
    for (int i = 0; i < n; i++)
        s->U[i] += 0.01 * mf_test_uniform(-1, 1);
    memcpy(s0->U, s->U, sizeof(double) * (size_t)n);
    assert_int_equal(mf_assemble(&s->p, s->U, 1.0, s->nw->R, &s->nw->J), MF_OK);
    assert_int_equal(mf_assemble(&s0->p, s0->U, 1.0, s0->nw->R, &s0->nw->J), MF_OK);
    /* Steps of 1e-4 and 1e-5 agree to about 1e-6 of each column's largest entry (1.2e-6 worst
     * at 1e-5, from a catenary start in the current); at 1e-6 and below the differences lose
     * digits to round-off (residual entries of 1e5 N). The drag's own part is checked tighter
     * below. */
    int nonzero = mf_test_tangent_against_differences(s, 1.0, 0, 1e-5, 0.0, 3e-6, "drag tangent");
    assert_true(nonzero > 0);
    /* The drag's part: the worst entry is 9.2e-7, 2.3e-6, 7.9e-6, 9.2e-5 of its column's largest
     * at steps 1e-4, 3e-5, 1e-5, 1e-6: round-off (the difference of two residuals of 1e5 N),
     * not truncation; asserted at 1e-5 with the step 1e-4. */
    double *Ra = malloc(sizeof(double) * (size_t)n), *Rb = malloc(sizeof(double) * (size_t)n);
    double *Qa = malloc(sizeof(double) * (size_t)n), *Qb = malloc(sizeof(double) * (size_t)n);
    assert_true(Ra && Rb && Qa && Qb);
    int drag_entries = 0;
    double worst = 0;
    for (int j = 0; j < n; j++) {
        double u = s->U[j], h = 1e-4, cmax = 0;
        s->U[j] = s0->U[j] = u + h;
        mf_assemble(&s->p, s->U, 1.0, Ra, NULL);
        mf_assemble(&s0->p, s0->U, 1.0, Qa, NULL);
        s->U[j] = s0->U[j] = u - h;
        mf_assemble(&s->p, s->U, 1.0, Rb, NULL);
        mf_assemble(&s0->p, s0->U, 1.0, Qb, NULL);
        s->U[j] = s0->U[j] = u;
        double big = 0; /* the residual's size: round-off in the differences, ~eps big / h */
        for (int i = 0; i < n; i++) {
            cmax = fmax(cmax, fabs((Ra[i] - Qa[i]) - (Rb[i] - Qb[i])) / (2 * h));
            big = fmax(big, fmax(fabs(Ra[i]), fabs(Qa[i])));
        }
        double noise = 1e-14 * big / h;
        for (int i = 0; i < n; i++) {
            double fd = ((Ra[i] - Qa[i]) - (Rb[i] - Qb[i])) / (2 * h);
            int in = i - j <= s->nw->J.kl && j - i <= s->nw->J.ku;
            double an = in ? *mf_band_at(&s->nw->J, i, j) - *mf_band_at(&s0->nw->J, i, j) : 0.0;
            if (fabs(an) > 1e-12) drag_entries++;
            if (cmax > 1e3 * noise) worst = fmax(worst, fabs(an - fd) / cmax);
            char where[96];
            snprintf(where, sizeof where, "drag part of the tangent, row %d column %d", i, j);
            mf_assert_close(an, fd, 1e-5 * cmax + noise, where);
        }
    }
    print_message("drag part of the tangent: %d entries, worst %.2e of its column's largest\n",
                  drag_entries, worst);
    assert_true(drag_entries > n);
    free(Ra);
    free(Rb);
    free(Qa);
    free(Qb);
    mf_solver_free(s);
    mf_solver_free(s0);
    mf_model_free(m);
    mf_model_free(m0);
}

/* ---- 5. a segmented line with EI against one rod with a load table -------------------------- */

/* Two segments of the same EI and EA and different weight, pinned at both ends, against one rod
 * whose load table ramps the extra weight over [50 - d/2, 50 + d/2] on nodes that include the
 * ramp's ends (0.5 m spacing elsewhere). The one rod shares none of the segments' machinery (no
 * joint, one property set, the weight as a load table) and resolves the ramp; the ramp differs
 * from the step by a load of zero resultant and first moment dw d^2/24, which moves the
 * reactions by about dw d^2 / (24 X) (5e-8 of the weight at d = 0.1): two ramps, d and d/2,
 * show it and bound the rest. */
static mf_solver *ei_segmented(const char *extra)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod:\n  segments:\n"
             "    - {length: 50, EA: 1.0e7, EI: 2.0e4, weight: 100}\n"
             "    - {length: 50, EA: 1.0e7, EI: 2.0e4, weight: 300}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
             "analysis: {steps: 4}\n%s",
             extra ? extra : "");
    return mf_test_solve(yaml);
}

static mf_solver *ei_one_rod(double d)
{
    char yaml[16384];
    int n = snprintf(yaml, sizeof yaml,
                     "rod: {length: 100, EA: 1.0e7, EI: 2.0e4, weight: 100,\n"
                     "      load: {s: [0, %.17g, %.17g, 100], value: [[0, 0, 0], [0, 0, 0], "
                     "[0, 0, -200], [0, 0, -200]]}}\n"
                     "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
                     "analysis: {steps: 4}\n"
                     "discretization:\n  positions: [",
                     50 - d / 2, 50 + d / 2);
    int count = 0;
    for (int i = 0; i <= 200; i++) {
        double s = 0.5 * i;
        if (i == 100) {
            n +=
                snprintf(yaml + n, sizeof yaml - (size_t)n, "%.17g, %.17g", 50 - d / 2, 50 + d / 2);
            count += 2;
        } else {
            n += snprintf(yaml + n, sizeof yaml - (size_t)n, "%.17g", s);
            count++;
        }
        n += snprintf(yaml + n, sizeof yaml - (size_t)n, i < 200 ? ", " : "]\n");
    }
    n += snprintf(yaml + n, sizeof yaml - (size_t)n, "  nodes: %d\n", count);
    assert_true(n < (int)sizeof yaml);
    return mf_test_solve(yaml);
}

typedef struct {
    double reaction, position, moment;
} ei_errors;

/* a against b: reactions relative to the weight, positions at the nodes of a that b also has
 * (s = 50 excepted) relative to L, bending moments there relative to the largest. */
static ei_errors ei_compare(const mf_solver *a, const mf_solver *b)
{
    const mf_step *sa = last_step(a), *sb = last_step(b);
    ei_errors e = {0, 0, 0};
    for (int k = 0; k < 2; k++)
        for (int c = 0; c < 3; c++)
            e.reaction = fmax(e.reaction, fabs(sa->reaction[k][c] - sb->reaction[k][c]) / 20000);
    const mf_fields *fa = &sa->nodes, *fb = &sb->nodes;
    double Mmax = 0;
    for (int j = 0; j < fb->n; j++)
        Mmax = fmax(Mmax, fabs(fb->moment[j]));
    int matched = 0;
    for (int i = 0; i < fa->n; i++) {
        if (fabs(fa->s[i] - 50) < 1e-9) continue;
        for (int j = 0; j < fb->n; j++)
            if (fabs(fa->s[i] - fb->s[j]) < 1e-9) {
                e.position =
                    fmax(e.position, hypot(fa->x[i] - fb->x[j], fa->z[i] - fb->z[j]) / 100);
                e.moment = fmax(e.moment, fabs(fa->moment[i] - fb->moment[j]) / Mmax);
                matched++;
            }
    }
    /* every common s but 50 and a ramp's ends */
    assert_true(matched >= (fa->n < fb->n ? fa->n : fb->n) - 3);
    return e;
}

static void segmented_line_with_EI_should_match_one_rod_with_a_load_table(void **state)
{
    (void)state;
    mf_solver *seg = ei_segmented(NULL), *fine = ei_segmented("discretization: {nodes: 401}\n");
    mf_solver *r1 = ei_one_rod(0.1), *r2 = ei_one_rod(0.05);
    ei_errors ramp = ei_compare(r1, r2), e = ei_compare(seg, r2), ef = ei_compare(fine, r2);
    print_message("EI line: ramps 0.1 vs 0.05: reactions %.2e of W, positions %.2e of L, moments "
                  "%.2e\n",
                  ramp.reaction, ramp.position, ramp.moment);
    print_message("EI line: segmented (%d nodes) vs ramp 0.05: reactions %.2e, positions %.2e, "
                  "moments %.2e\n",
                  last_step(seg)->nodes.n, e.reaction, e.position, e.moment);
    print_message("EI line: segmented (%d nodes) vs ramp 0.05: reactions %.2e, positions %.2e, "
                  "moments %.2e\n",
                  last_step(fine)->nodes.n, ef.reaction, ef.position, ef.moment);
    /* Measured: the ramps differ by 4.9e-8 of W (the estimate: 5.2e-8 - 1.3e-8); the segmented
     * line is 1.5e-8 from the ramp of 0.05 (whose own offset is 1.3e-8), positions 1.1e-7 of L
     * at the default 41 nodes and 1.7e-8 at 401; moments 1.3e-2 of the largest at 41 nodes (at
     * the pins, where M = 0 is natural: 6 and 12 N m of 1e3, and 8e-4 next to the joint) and
     * 2.4e-4 at 401 (the reference's own pins: 0.1 and 0.25 N m). */
    assert_true(ramp.reaction > 1e-8 && ramp.reaction < 2e-7);
    mf_assert_close(e.reaction, 0.0, 5e-8, "EI line: reactions / W, default nodes");
    mf_assert_close(e.position, 0.0, 3e-7, "EI line: positions / L, default nodes");
    mf_assert_close(e.moment, 0.0, 3e-2, "EI line: moments / M_max, default nodes");
    mf_assert_close(ef.reaction, 0.0, 5e-8, "EI line: reactions / W, 401 nodes");
    mf_assert_close(ef.position, 0.0, 5e-8, "EI line: positions / L, 401 nodes");
    mf_assert_close(ef.moment, 0.0, 5e-4, "EI line: moments / M_max, 401 nodes");
    assert_balance(seg, 1e-10, 3);
    assert_balance(fine, 1e-10, 3);
    mf_solver_free(seg);
    mf_solver_free(fine);
    mf_solver_free(r1);
    mf_solver_free(r2);
}

/* ---- 6. convergence order: segmented against uniform ----------------------------------------- */

/* The chain-wire-chain's error against segcat at 41 ... 321 nodes (set), beside two uniform lines
 * of the same length between the same points: the mean weight (272 N/m, EA 1.2e8) and the chain
 * (1200 N/m, EA 7.5e8). The table is docs/validation-segments.md's. Measured orders of the node
 * positions, 41 -> 161: 4.1 at (460, 100) and 3.0 at (400, 200), where the sag bottoms out in
 * the first chain (bend radius H/w = 20 m, 1.6 spacings at 41 nodes: not yet asymptotic);
 * 81 -> 321: 4.7 and 4.8, the uniform lines' 5. The bounds: 3.5 and 2.5 (41 -> 161), 4.3 (81 ->
 * 321), and H at 321 nodes within 1e-10. */
static void convergence_across_joints_should_match_the_uniform_line(void **state)
{
    (void)state;
    const int N[4] = {41, 81, 161, 321};
    segline cwc = chain_wire_chain();
    segline mean = {.nseg = 1, .L = {500}, .w = {272}, .EA = {1.2e8}};
    segline chain = {.nseg = 1, .L = {500}, .w = {1200}, .EA = {7.5e8}};
    const double ends[2][2] = {{460, 100}, {400, 200}};
    const double bound41[2] = {3.5, 2.5};
    for (int g = 0; g < 2; g++) {
        seg_errors es[4], em[4], ec[4];
        for (int k = 0; k < 4; k++) {
            char extra[64];
            snprintf(extra, sizeof extra, "discretization: {nodes: %d}\n", N[k]);
            suspended_case(&cwc, ends[g][0], ends[g][1], extra, 0, "order, chain-wire-chain",
                           &es[k]);
            suspended_case(&mean, ends[g][0], ends[g][1], extra, 0, "order, uniform mean", &em[k]);
            suspended_case(&chain, ends[g][0], ends[g][1], extra, 0, "order, uniform chain",
                           &ec[k]);
        }
        print_message("to (%g, %g): | nodes | chain-wire-chain H | order | positions | order | "
                      "uniform (mean) H | positions | order | uniform (chain) H | positions | "
                      "order |\n",
                      ends[g][0], ends[g][1]);
        for (int k = 0; k < 4; k++)
            print_message(
                "| %d | %.2e | %.2f | %.2e | %.2f | %.2e | %.2e | %.2f | %.2e | %.2e | %.2f |\n",
                N[k], es[k].H, k ? mf_test_order(es[k - 1].H, es[k].H, N[k - 1], N[k]) : 0,
                es[k].position,
                k ? mf_test_order(es[k - 1].position, es[k].position, N[k - 1], N[k]) : 0, em[k].H,
                em[k].position,
                k ? mf_test_order(em[k - 1].position, em[k].position, N[k - 1], N[k]) : 0, ec[k].H,
                ec[k].position,
                k ? mf_test_order(ec[k - 1].position, ec[k].position, N[k - 1], N[k]) : 0);
        double p41 = mf_test_order(es[0].position, es[2].position, N[0], N[2]);
        double p81 = mf_test_order(es[1].position, es[3].position, N[1], N[3]);
        print_message("orders of the positions: 41 -> 161 %.2f, 81 -> 321 %.2f\n", p41, p81);
        assert_true(p41 > bound41[g]);
        assert_true(p81 > 4.3);
        assert_true(mf_test_order(es[0].H, es[2].H, N[0], N[2]) > 3.0);
        mf_assert_close(es[3].H, 0.0, 1e-10, "chain-wire-chain H at 321 nodes");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chain_wire_chain_should_match_segcat_at_default_nodes),
        cmocka_unit_test(slack_chain_wire_chain_should_match_segcat_where_the_sag_is_resolved),
        cmocka_unit_test(two_segments_should_match_segcat_at_default_nodes),
        cmocka_unit_test(laid_chain_wire_chain_should_match_segcat_on_the_seabed),
        cmocka_unit_test(lazy_wave_should_match_the_shooting_solution),
        cmocka_unit_test(lazy_wave_with_a_load_table_should_solve_directly_and_match_shooting),
        cmocka_unit_test(cable_in_a_current_should_match_the_shooting_solution),
        cmocka_unit_test(drag_tangent_should_match_finite_differences_on_segments),
        cmocka_unit_test(segmented_line_with_EI_should_match_one_rod_with_a_load_table),
        cmocka_unit_test(convergence_across_joints_should_match_the_uniform_line),
        cmocka_unit_test(clumps_and_buoys_at_joints_should_match_segcat_at_default_nodes),
        cmocka_unit_test(buoy_inside_a_segment_should_match_segcat_to_first_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
