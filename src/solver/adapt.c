/* Adaptive nodes (adapt.h, docs/accuracy.md "Adaptive nodes"): solve, estimate (estimate.c) at
 * every recorded step, and while an estimate exceeds discretization.tolerance, place a new
 * node set that equidistributes a monitor of the solutions (the local surplus of their positions
 * and tensions over a cubic through the neighbouring nodes), the line's features kept as nodes,
 * and solve again. */
#include "solver/adapt.h"
#include "solver/estimate.h"
#include "solver/record.h"
#include "physics/seabed.h"
#include "basis/pim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The estimate is aimed at this fraction of the tolerance: the estimate of the next pass is
 * itself uncertain (effectivity 0.5 .. 5, docs/accuracy.md). */
#define AIM 0.5
/* The order a surplus falls with the spacing (surplus ~ C h^ORDER): the methods' smooth order
 * is 4 and more; a touchdown's or a kink's is lower, and the next pass refines it again. */
#define ORDER 4.0
/* A pass refines an interval by at most REFINE_MAX; it coarsens one by COARSEN_MAX only where
 * the spacing the surplus allows is more than COARSEN_BELOW times the present one (coarsening
 * nearer the aim makes the passes oscillate). */
#define REFINE_MAX 16.0
#define COARSEN_MAX 1.25
#define COARSEN_BELOW 3.0
/* No pass places a spacing below MIN_SPACING times the length (nor refines one already there):
 * finer, Newton's corrections reach rounding before its residual does (a stiff contact, a
 * hook's kink). */
#define MIN_SPACING 1e-6
/* A bending layer, next to an attachment, a point load or a clamped end of a rod with EI > 0:
 * the spacing within LAYER_SPAN layer lengths sqrt(EI / T) of it is at most 1/LAYER_NODES of
 * one (layer_spacing). */
#define LAYER_SPAN 3.0
#define LAYER_NODES 4.0
/* A contact transition (a touchdown): the spacing within TD_SPAN layer lengths l (a cable's
 * sqrt(T / k), mf_estimate_contact_layer) of it, and one spacing more (where the next pass may
 * find it), is at most l / TD_NODES. The touchdown is read where the line leaves the band its
 * nodes resolve, and comes out behind by about half the spacing there whatever the bed (on the
 * laid line of k = 1e5, 0.20, 0.11, 0.06, 0.03 m at spacings of 0.5, 0.26, 0.13, 0.065 m; at
 * k = 1e9, 0.3 to 0.5 of it): l / 2 places it to a quarter of its own layer. */
#define TD_SPAN 3.0
#define TD_NODES 2.0
/* An end resting on the bed (mf_estimate_resting) whose vertical reaction is off by more than
 * the aim: the spacing within REST_SPAN layer lengths of it at most a REST_NODES-th of one, and
 * below that refined as order 2 (measured: 6e-5 N at l / 5, 7e-7 N at l / 10, order 4 to 6
 * once resolved; 0.06, 0.02, 0.004 N at 4, 1.5 and 0.8 l, where it creeps). */
#define REST_SPAN 3.0
#define REST_NODES 4.0
/* A pass converges when its estimate is below STALL times the last pass's. */
#define STALL 0.5

/* What a step's surplus is measured against: its length, largest tension and reaction
 * component, and the seabed (k = 0: none). */
typedef struct {
    double L, tscale, rscale, k, zb;
} scales;

/* The cubic through the four nearest other nodes of the window i-2 .. i+2 (shifted inside
 * 0 .. n-1) of points s, evaluated at s_i: its weights into w, their nodes into at. n >= 5. */
static void cubic_weights(const double *s, int n, int i, double w[4], int at[4])
{
    int lo = i - 2, k = 0;
    for (int a = 0; a < 4; a++) { /* (n < 5: no cubic; the callers never ask) */
        at[a] = i;
        w[a] = 0.0;
    }
    if (n < 5) return;
    if (lo < 0) lo = 0;
    if (lo > n - 5) lo = n - 5;
    for (int j = lo; j < lo + 5; j++)
        if (j != i) at[k++] = j;
    for (int a = 0; a < 4; a++) {
        w[a] = 1.0;
        for (int b = 0; b < 4; b++)
            if (b != a) w[a] *= (s[i] - s[at[b]]) / (s[at[a]] - s[at[b]]);
    }
}

/* The seabed's reaction per unit length at node i (the penalty's k times the penetration). */
static double bed_force(const mf_fields *f, int i, const scales *c)
{
    return c->k > 0 && f->z[i] < c->zb ? c->k * (c->zb - f->z[i]) : 0.0;
}

/* The surplus of node i, |u_i - P(s_i)| with P the cubic of cubic_weights, as relative errors:
 * e[0] the larger of the position's (over L) and the tension's (over tscale); e[1], on a seabed,
 * the bed's reaction per unit length times the local spacing (over rscale: what the ends'
 * reactions lose where a contact transition is not resolved). n >= 5. */
static void surplus(const mf_fields *f, int i, const scales *c, double e[2])
{
    int n = f->n, at[4];
    double w[4], px = 0, py = 0, pz = 0, pt = 0, pq = 0;
    cubic_weights(f->s, n, i, w, at);
    for (int a = 0; a < 4; a++) {
        px += w[a] * f->x[at[a]];
        py += w[a] * f->y[at[a]];
        pz += w[a] * f->z[at[a]];
        pt += w[a] * f->tension[at[a]];
        pq += w[a] * bed_force(f, at[a], c);
    }
    double dx = px - f->x[i], dy = py - f->y[i], dz = pz - f->z[i];
    e[0] = sqrt(dx * dx + dy * dy + dz * dz) / c->L;
    if (c->tscale > 0) e[0] = fmax(e[0], fabs(pt - f->tension[i]) / c->tscale);
    e[1] = 0.0;
    if (c->k > 0 && c->rscale > 0) {
        double h = 0.5 * (f->s[i < n - 1 ? i + 1 : i] - f->s[i > 0 ? i - 1 : i]);
        e[1] = fabs(pq - bed_force(f, i, c)) * h / c->rscale;
    }
}

/* The monitor of one step on its own intervals: the larger surplus of each interval's two
 * nodes, component q of interval j at eta[2 j + q]; 0, or -1 with fewer than 5 nodes. */
static int step_monitor(const mf_solver *s, const mf_step *st, double *eta)
{
    const mf_fields *f = &st->nodes;
    int n = f->n;
    if (n < 5) return -1;
    scales c = {.L = f->s[n - 1]};
    for (int i = 0; i < n; i++)
        c.tscale = fmax(c.tscale, fabs(f->tension[i]));
    for (int e = 0; e < st->nsupport; e++)
        for (int q = 0; q < 3; q++)
            c.rscale = fmax(c.rscale, fabs(st->reaction[e][q]));
    if (s->base->seabed.present) {
        c.k = s->base->seabed.stiffness;
        c.zb = s->base->seabed.z;
    }
    double prev[2], next[2];
    surplus(f, 0, &c, prev);
    for (int j = 0; j + 1 < n; j++) {
        surplus(f, j + 1, &c, next);
        for (int q = 0; q < 2; q++) {
            eta[2 * j + q] = fmax(prev[q], next[q]);
            prev[q] = next[q];
        }
    }
    return 0;
}

/* The steps the tolerance is checked at: every recorded one (the static load steps and each
 * stage's), so that the nodes follow a touchdown wherever it goes during a stage, not only where
 * it ends (docs/accuracy.md "Adaptive nodes"). */
static int checked(const mf_solver *s, int k)
{
    return k >= 0 && k < s->nstep;
}

/* The largest estimate of each quantity over the checked steps into est (NAN where none is a
 * number); 1 when a checked step has no estimate at all (no honest estimate), else 0. */
static int worst_estimate(const mf_solver *s, double est[3])
{
    int none = 0;
    est[0] = est[1] = est[2] = NAN;
    for (int k = 0; k < s->nstep; k++) {
        if (!checked(s, k)) continue;
        const double *e = s->steps[k].error_estimate;
        if (isnan(e[0]) && isnan(e[1]) && isnan(e[2])) none = 1;
        for (int q = 0; q < 3; q++)
            if (isfinite(e[q])) est[q] = isnan(est[q]) ? e[q] : fmax(est[q], e[q]);
    }
    return none;
}

static double largest(const double est[3])
{
    double v = 0.0;
    for (int q = 0; q < 3; q++)
        if (isfinite(est[q])) v = fmax(v, est[q]);
    return v;
}

/* The spacings H on the intervals of grid x[0 .. n-1] (base length) capped in the bending layers
 * of the checked steps: at an attachment, a point load or a clamped end where the rod has
 * EI > 0, the solution turns over l = sqrt(EI / T) (T the step's tension there); until the
 * spacing resolves l the surplus there does not fall as h^ORDER, and the estimate stalls (the
 * trawl's hook: a 0.85 m spacing in its 0.62 m layer, the tension's estimate 1e-3 over three
 * passes). */
static void layer_spacing(const mf_solver *s, const double *x, int n, double *H)
{
    const mf_model *b = s->base;
    double Lb = b->rod.length;
    int nf = b->nattach + b->npoint + 2;
    for (int f = 0; f < nf; f++) {
        double sf;
        if (f < b->nattach)
            sf = b->attach[f].s;
        else if (f < b->nattach + b->npoint)
            sf = b->point[f - b->nattach].s;
        else if (f == nf - 2 ? b->start.has_tangent : b->end.has_tangent)
            sf = f == nf - 2 ? 0.0 : Lb;
        else
            continue;
        double EI = b->prop[mf_model_segment_at(b, sf)].EI, l = HUGE_VAL;
        if (!(EI > 0.0)) continue;
        for (int k = 0; k < s->nstep; k++) {
            const mf_fields *fd = &s->steps[k].nodes;
            if (!checked(s, k) || fd->n < 5) continue;
            int i = mf_interval(fd->n, fd->s, sf / Lb * fd->s[fd->n - 1]);
            double T = fmax(fabs(fd->tension[i]), fabs(fd->tension[i + 1]));
            if (T > 0.0) l = fmin(l, sqrt(EI / T));
        }
        if (!isfinite(l)) continue;
        for (int j = 0; j + 1 < n; j++)
            if (x[j + 1] > sf - LAYER_SPAN * l && x[j] < sf + LAYER_SPAN * l)
                H[j] = fmin(H[j], fmax(l / LAYER_NODES, MIN_SPACING * Lb));
    }
}

/* The touchdowns of checked step k (its own arc length) into td, their layer lengths into ell
 * and the step's spacing there into h; their count (0 without a seabed). */
static int step_touchdowns(const mf_solver *s, int k, double *td, double *ell, double *h, int max)
{
    const mf_step *st = &s->steps[k];
    const mf_fields *f = &st->nodes;
    double kb = s->base->seabed.stiffness;
    if (!s->m->seabed.present || !(kb > 0.0) || f->n < 5) return 0;
    mf_touchdown_rule rule = mf_touchdown_rule_of(s->m, st->load_factor, f->tension, f->s, f->n);
    int nt = mf_seabed_touchdowns(&rule, f->n, f->s, f->z, td, max);
    if (nt > max) nt = max;
    for (int j = 0; j < nt; j++) {
        int i = mf_interval(f->n, f->s, td[j]);
        double t = (td[j] - f->s[i]) / (f->s[i + 1] - f->s[i]);
        double T = f->tension[i] + t * (f->tension[i + 1] - f->tension[i]);
        double EI = s->m->prop[mf_model_segment_at(s->m, td[j] / f->s[f->n - 1] * s->p.L)].EI;
        ell[j] = mf_estimate_contact_layer(EI, T, kb);
        h[j] = f->s[i + 1] - f->s[i];
    }
    return nt;
}

/* The spacing a touchdown of layer length l is to have (TD_NODES), never below MIN_SPACING. */
static double touchdown_spacing(double l, double L)
{
    return fmax(l / TD_NODES, MIN_SPACING * L);
}

/* Whether every checked step's touchdowns have the spacing touchdown_spacing (with the slack of
 * equidistribution): until they do, the loop goes on (issue 14, item 4: a touchdown located to
 * its layer; the estimate has no touchdown component). */
static int touchdowns_resolved(const mf_solver *s)
{
    for (int k = 0; k < s->nstep; k++) {
        double td[16], ell[16], h[16];
        int nt = checked(s, k) ? step_touchdowns(s, k, td, ell, h, 16) : 0;
        for (int j = 0; j < nt; j++)
            if (h[j] > 1.5 * touchdown_spacing(ell[j], s->steps[k].nodes.s[s->steps[k].nodes.n - 1]))
                return 0;
    }
    return 1;
}

/* The spacings H on the intervals of grid x[0 .. n-1] (base length) capped at the contact
 * transitions of the checked steps: about each touchdown (TD_SPAN, TD_NODES), and at an end
 * resting on the bed whose vertical reaction's error (mf_estimate_resting) is above the aim
 * (REST_SPAN, REST_NODES). */
static void bed_spacing(const mf_solver *s, const double *x, int n, double *H, double tol)
{
    double Lb = s->base->rod.length;
    for (int k = 0; k < s->nstep; k++) {
        if (!checked(s, k)) continue;
        const mf_step *st = &s->steps[k];
        double Lk = st->nodes.s[st->nodes.n - 1], td[16], ell[16], h[16], lo[18], hi[18], cap[18];
        int nt = step_touchdowns(s, k, td, ell, h, 16), nc = 0;
        for (int j = 0; j < nt; j++) {
            double w = TD_SPAN * ell[j] + h[j];
            lo[nc] = (td[j] - w) / Lk * Lb;
            hi[nc] = (td[j] + w) / Lk * Lb;
            cap[nc++] = fmax(touchdown_spacing(ell[j], Lb), h[j] / Lk * Lb / REFINE_MAX);
        }
        mf_resting rest[2];
        int nr = st->nodes.n >= 5 ? mf_estimate_resting(&s->p, st, rest, 2) : 0;
        double rscale = 0.0;
        for (int e = 0; e < st->nsupport; e++)
            for (int q = 0; q < 3; q++)
                rscale = fmax(rscale, fabs(st->reaction[e][q]));
        for (int j = 0; j < nr && j < 2 && rscale > 0.0; j++) {
            double e = fabs(st->reaction[rest[j].support][2] - rest[j].vertical) / rscale;
            if (!(e > AIM * tol)) continue;
            const mf_fields *f = &st->nodes;
            double hs = rest[j].support == 0 ? f->s[1] - f->s[0] : f->s[f->n - 1] - f->s[f->n - 2];
            double want = fmin(rest[j].layer / REST_NODES, hs * sqrt(AIM * tol / e));
            double w = REST_SPAN * rest[j].layer + hs, at = rest[j].s / Lk * Lb;
            lo[nc] = at - w / Lk * Lb;
            hi[nc] = at + w / Lk * Lb;
            cap[nc++] = fmax(fmax(want, hs / REFINE_MAX), MIN_SPACING * Lb);
        }
        for (int c = 0; c < nc; c++)
            for (int j = 0; j + 1 < n; j++)
                if (x[j + 1] > lo[c] && x[j] < hi[c]) H[j] = fmin(H[j], cap[c]);
    }
}

/* The estimates of s's checked steps (their nodes computed): recorded when full (previews where
 * s->estimate_preview says), else the preview (mf_estimate_preview) in their error_estimate, the
 * full one still pending. MF_OK or MF_ENOMEM. */
static int estimate_pass(mf_solver *s, int full, double tol)
{
    int rc = MF_OK;
    for (int k = 0; k < s->nstep && rc == MF_OK; k++) {
        mf_step *st = &s->steps[k];
        if (!checked(s, k) || !(st->pending & MF_RECORD_ESTIMATE)) continue;
        rc = full ? mf_record_complete_step(s, k, MF_RECORD_ESTIMATE)
                  : mf_estimate_preview(s, st, tol, st->error_estimate);
    }
    return rc;
}

/* Whether a checked step of s has a preview for its estimate (it cannot meet the tolerance). */
static int previewed(const mf_solver *s)
{
    for (int k = 0; k < s->nstep; k++)
        if (checked(s, k) && s->steps[k].previewed) return 1;
    return 0;
}

/* The kept pass s's previews replaced: by the estimate where the step is on the problem in
 * force (still pending), else by none (NAN: the problem it was solved on is gone). MF_OK or
 * MF_ENOMEM. */
static int unpreview(mf_solver *s)
{
    int rc = MF_OK;
    s->estimate_preview = 0.0;
    for (int k = 0; k < s->nstep && rc == MF_OK; k++) {
        mf_step *st = &s->steps[k];
        if (!st->previewed) continue;
        if (st->pending & MF_RECORD_ESTIMATE) {
            rc = mf_record_complete_step(s, k, MF_RECORD_ESTIMATE);
        } else {
            st->error_estimate[0] = st->error_estimate[1] = st->error_estimate[2] = NAN;
            st->previewed = 0;
        }
    }
    return rc;
}

/* The next node set of s (base model positions, base length) into *out, its count; 0 when it
 * cannot be made (too few nodes to read a monitor), -1 out of memory. ratio = estimate over
 * tolerance (> 1). */
static int next_nodes(const mf_solver *s, double ratio, double tol, int coarsen, int graded,
                      double **out)
{
    const mf_model *b = s->base;
    double Lb = b->rod.length;
    const mf_step *last = &s->steps[s->nstep - 1];
    int n = last->nodes.n, rc = 0, nf = 0, count = 0;
    *out = NULL;
    if (n < 5) return 0;
    double *x = malloc(sizeof(double) * (size_t)n), *H = malloc(sizeof(double) * (size_t)n);
    double *Q = malloc(sizeof(double) * (size_t)n);
    double *r = NULL, *feat = mf_model_feature_nodes(b, &nf), *xs = NULL, *Hs = NULL;
    if (!x || !H || !Q || !feat) goto fail;
    /* The grid: the last step's nodes over sigma, in the base length. */
    for (int i = 0; i < n; i++)
        x[i] = last->nodes.s[i] / last->nodes.s[n - 1] * Lb;
    x[n - 1] = Lb;
    for (int j = 0; j + 1 < n; j++)
        H[j] = Q[j] = 0.0; /* the monitor's two parts, the largest of the checked steps' */
    for (int k = 0; k < s->nstep; k++) {
        const mf_step *st = &s->steps[k];
        int m = st->nodes.n;
        if (!checked(s, k) || m < 5) continue;
        double *rk = realloc(r, sizeof(double) * (size_t)(2 * m));
        if (!rk) goto fail;
        r = rk;
        if (step_monitor(s, st, r) != 0) continue;
        double Lk = st->nodes.s[m - 1];
        for (int j = 0; j + 1 < n; j++) {
            double mid = 0.5 * (x[j] + x[j + 1]) / Lb * Lk;
            int i = mf_interval(m, st->nodes.s, mid);
            H[j] = fmax(H[j], r[2 * i]);
            Q[j] = fmax(Q[j], r[2 * i + 1]);
        }
    }
    /* The spacings: each interval's surplus brought to AIM times the tolerance (the smooth part
     * ~ C h^ORDER, the contact part ~ C h: a jump of the bed's reaction), the surpluses
     * calibrated to the estimate (the largest surplus taken as the estimate's: a line's
     * position error is global, its sources local), coarsened only well below the aim, and
     * refined by at most REFINE_MAX. */
    double top = 0.0;
    for (int j = 0; j + 1 < n; j++)
        top = fmax(top, fmax(H[j], Q[j]));
    if (!(top > 0) || !isfinite(top)) goto done;
    double calib = isfinite(ratio) ? ratio * tol / top : 1.0;
    /* The points where the trial field, smooth across them, misses a jump: a cable's slope at
     * its kinks (mf_estimate_kinks), a stiff rod's shear at an attachment or a point load (its
     * tension there, λ + EI κ², converged at order 1 or below on the trawl's hook). */
    int nk = b->nattach + b->npoint;
    double *kink = nk > 0 ? malloc(sizeof(double) * (size_t)nk) : NULL;
    if (nk > 0 && !kink) goto fail;
    for (int a = 0; a < nk; a++)
        kink[a] = a < b->nattach ? b->attach[a].s : b->point[a - b->nattach].s;
    for (int j = 0; j + 1 < n; j++) {
        double h = x[j + 1] - x[j];
        /* next to a kink (within two spacings) the error falls as the spacing */
        int order1 = 0;
        for (int q = 0; q < nk && !order1; q++)
            order1 = kink[q] > x[j] - 2.0 * h && kink[q] < x[j + 1] + 2.0 * h;
        double fs = pow(AIM * tol / fmax(H[j] * calib, 1e-300), order1 ? 1.0 : 1.0 / ORDER);
        double fc = AIM * tol / fmax(Q[j] * calib, 1e-300);
        double f = fmin(fs, fc);
        H[j] =
            h * (coarsen && f > COARSEN_BELOW ? COARSEN_MAX : fmin(fmax(f, 1.0 / REFINE_MAX), 1.0));
        H[j] = fmax(H[j], fmin(h, MIN_SPACING * Lb));
    }
    free(kink);
    layer_spacing(s, x, n, H);
    bed_spacing(s, x, n, H, tol);
    /* Graded: neighbouring spacings differ by at most the ratio refine.c grades by, on the
     * grid (or, graded, on a sub-grid as fine as the spacing: mf_adapt_grade). */
    int ns = mf_adapt_grade(x, H, n, MF_REFINE_RATIO, graded, 4 * MF_ADAPT_MAX_NODES + n, &xs,
                            &Hs);
    if (ns < 0) goto fail;
    if (!xs) {
        rc = MF_ADAPT_MAX_NODES + 1;
        goto done;
    }
    /* The nodes, gap by gap between the features; each segment keeps its fewest intervals. */
    int least = mf_model_min_intervals(b);
    double span = 0.0;
    for (int j = 0; j + 1 < ns; j++)
        span += (xs[j + 1] - xs[j]) / Hs[j];
    if (span > MF_ADAPT_MAX_NODES) {
        rc = MF_ADAPT_MAX_NODES + 1; /* past the cap: not worth placing */
        goto done;
    }
    double *o = malloc(sizeof(double) * (size_t)(span + (double)nf * (least + 2) + 8));
    if (!o) goto fail;
    o[count++] = 0.0;
    for (int g = 1; g < nf; g++) {
        double a = feat[g - 1], e = feat[g];
        const mf_segprops *pr = &b->prop[mf_model_segment_at(b, 0.5 * (a + e))];
        int lg = (int)ceil(least * (e - a) / (pr->s1 - pr->s0) - 1e-9);
        mf_adapt_fill_gap(xs, Hs, ns, a, e, lg, o, &count);
    }
    if (count > MF_ADAPT_MAX_NODES) {
        free(o);
        rc = MF_ADAPT_MAX_NODES + 1;
        goto done;
    }
    o[count - 1] = Lb;
    *out = o;
    rc = count;
    goto done;
fail:
    rc = -1;
done:
    free(x);
    free(H);
    free(Q);
    free(r);
    free(feat);
    free(xs);
    free(Hs);
    return rc;
}

/* A solver of s's base model on the nodes at[0 .. n-1] (taken), the tolerance cleared (it holds
 * what the loop made: solving it again is solving these nodes). NULL with err filled. */
static mf_solver *solver_on(const mf_solver *s, double *at, int n, mf_error *err)
{
    mf_model *m = mf_model_copy(s->base);
    if (!m) {
        free(at);
        mf_error_set(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    free(m->disc.positions);
    m->disc.positions = at;
    m->disc.nodes = n;
    m->disc.nodes_given = 1;
    m->disc.refine_nodes = n;
    free(m->disc.refine);
    m->disc.refine = NULL;
    m->disc.nrefine = 0;
    m->disc.has_tolerance = 0;
    mf_solver *t = mf_solver_alloc(m, err);
    mf_model_free(m);
    if (t) {
        t->progress = s->progress;
        t->progress_ctx = s->progress_ctx;
        t->estimate_preview = s->estimate_preview;
    }
    return t;
}

/* Starts t's static stage from s's last static equilibrium, carried over to t's nodes (the same
 * model: one load step at full load, docs/accuracy.md "Adaptive nodes"). MF_OK; MF_EINPUT when
 * s has none on its problem in force (a stage changed the length: its node set moved);
 * MF_ENOMEM. */
static int warm_from(const mf_solver *s, mf_solver *t)
{
    int k = s->nstep - 1;
    while (k >= 0 && s->steps[k].stage != 0)
        k--;
    if (k < 0 || !s->steps[k].U || s->steps[k].nodes.n != s->p.basis->nnodes) return MF_EINPUT;
    for (int j = 0; j < s->p.basis->nnodes; j++)
        if (s->steps[k].nodes.s[j] != s->p.basis->node_s[j]) return MF_EINPUT;
    int rc = mf_estimate_carry(&s->p, s->steps[k].U, &t->p, t->U);
    if (rc == MF_OK) t->warm = 1;
    return rc;
}

/* Solves s's base model on the nodes at[0 .. n-1] (taken) into *tp: fresh, and when that does
 * not converge, from s's static equilibrium (mf_estimate_carry: a clump's kink on fine nodes,
 * which the initial shape has not). The solve's return code; *tp may be NULL (err filled). */
static int try_nodes(const mf_solver *s, double *at, int n, mf_solver **tp, mf_error *scratch)
{
    double *again = malloc(sizeof(double) * (size_t)n);
    if (again) memcpy(again, at, sizeof(double) * (size_t)n);
    mf_solver *t = solver_on(s, at, n, scratch);
    int trc = t ? mf_solver_steps(t, scratch) : scratch->code;
    if (trc == MF_ENOCONVERGE && again) {
        mf_error e2;
        memset(&e2, 0, sizeof e2);
        mf_solver *w = solver_on(s, again, n, &e2);
        again = NULL;
        int wrc = w ? warm_from(s, w) : MF_EINPUT;
        if (wrc == MF_OK) wrc = mf_solver_steps(w, &e2);
        if (wrc == MF_OK) {
            mf_solver_free(t);
            t = w;
            trc = MF_OK;
        } else {
            mf_solver_free(w);
            if (wrc == MF_ENOMEM) trc = MF_ENOMEM;
        }
    }
    free(again);
    *tp = t;
    return trc;
}

int mf_adapt_solve(mf_solver **sp, mf_error *err)
{
    mf_solver *s = *sp;
    if (!s->base->disc.has_tolerance) return mf_solver_steps(s, err);
    double tol = s->base->disc.tolerance;
    s->estimate_preview = tol; /* (until the kept pass is known: unpreview) */
    int rc = mf_solver_steps(s, err);
    mf_adapt_report rep;
    memset(&rep, 0, sizeof rep);
    rep.tolerance = tol;
    rep.estimate[0] = rep.estimate[1] = rep.estimate[2] = NAN;
    if (rc != MF_OK) {
        rep.passes = 1;
        rep.nodes = s->p.basis->nnodes;
        snprintf(rep.note, sizeof rep.note, "the solve on the starting nodes failed");
        s->adapt = rep;
        if (unpreview(s) != MF_OK) return mf_error_set(err, MF_ENOMEM, "out of memory");
        return rc;
    }
    /* The kept solve: the smallest estimate so far (a pass may come out worse than the one
     * before it: the result is the best, not the last). */
    mf_solver *best = s;
    double best_est[3] = {NAN, NAN, NAN}, best_ratio = HUGE_VAL, last_ratio = HUGE_VAL;
    /* graded on pieces (mf_adapt_grade) from the first pass on a cable's kink */
    int stalled = 0, graded = mf_estimate_kinks(s->base, NULL, 0) > 0;
    for (int pass = 1;; pass++) {
        /* Only what the check and the monitor read (the stepper completed every step before a
         * stage changed the problem; the kept pass's other parts are computed when read). */
        for (int k = 0; k < s->nstep && rc == MF_OK; k++)
            if (checked(s, k)) rc = mf_record_complete_step(s, k, MF_RECORD_NODES);
        if (rc != MF_OK) break;
        /* A pass whose touchdowns are not yet resolved does not meet the tolerance whatever its
         * estimate: its next nodes are spaced by the preview (no layered level, the estimate's
         * dearest part), the full estimate left pending (computed if this pass is kept). The
         * steps completed before a stage changed the problem have had theirs (previewed where
         * their own touchdown layer is unresolved: s->estimate_preview). */
        int resolved = touchdowns_resolved(s);
        rc = estimate_pass(s, resolved, tol);
        if (rc != MF_OK) break;
        resolved = resolved && !previewed(s);
        rep.passes = pass;
        double est[3];
        int none = worst_estimate(s, est);
        double ratio = none ? HUGE_VAL : largest(est) / tol;
        /* A pass whose touchdowns are not yet resolved ranks as just above the tolerance (a met
         * pass is kept before it). */
        double rank = resolved ? ratio : fmax(ratio, 1.0 + 1e-9);
        if (s == best || rank <= best_ratio) { /* (no estimate twice: the finer) */
            if (best != s) mf_solver_free(best);
            best = s;
            best_ratio = rank;
            memcpy(best_est, est, sizeof est);
        }
        rep.met = ratio <= 1.0 && resolved;
        if (rep.met) break;
        /* Without an estimate (a coarse level of a stiff seabed failed), the monitor alone
         * refines, by the most a pass grows, until there is one. Converging: the estimate fell
         * by STALL since the pass before (or none before); a pass coarsens only then. Two passes
         * without that: refining does not reach it (an error that does not fall with the
         * spacing, the tension next to a hook's kink). */
        int converging = !(ratio > STALL * last_ratio) || ratio <= 1.0;
        stalled = converging ? 0 : stalled + 1;
        if (isfinite(ratio)) last_ratio = ratio;
        int n = s->p.basis->nnodes;
        if (stalled >= 2) {
            snprintf(rep.note, sizeof rep.note,
                     "the estimate stalls: two passes (the last on %d nodes) did not lower it "
                     "by %g, an error that refining does not reduce",
                     n, 1.0 / STALL);
            break;
        }
        if (pass == MF_ADAPT_MAX_PASSES) {
            if (none)
                snprintf(rep.note, sizeof rep.note,
                         "no honest error estimate at a recorded step on %d nodes after %d passes "
                         "(a coarse level failed or was too small)",
                         n, pass);
            else
                snprintf(rep.note, sizeof rep.note, "%d passes made, the cap", pass);
            break;
        }
        double *at = NULL;
        n = next_nodes(s, ratio, tol, pass == 1, graded, &at);
        if (n < 0) {
            rc = mf_error_set(err, MF_ENOMEM, "out of memory");
            break;
        }
        if (n == 0 || n > MF_ADAPT_MAX_NODES) {
            snprintf(rep.note, sizeof rep.note,
                     n ? "the next node set would pass %d nodes, the cap"
                       : "no monitor could be read (fewer than 5 nodes)",
                     MF_ADAPT_MAX_NODES);
            break;
        }
        mf_error scratch;
        memset(&scratch, 0, sizeof scratch);
        mf_solver *t = NULL;
        int trc = try_nodes(s, at, n, &t, &scratch);
        if (trc != MF_OK && trc != MF_ENOMEM && !graded) {
            /* Once more graded on pieces, and so every later pass (docs/accuracy.md: a snag's
             * neighbouring spacings 4.2 apart, its first step diverged; graded, it converged). */
            graded = 1;
            double *g = NULL;
            int ng = next_nodes(s, ratio, tol, pass == 1, 1, &g);
            if (ng < 0) trc = MF_ENOMEM;
            if (ng > 0 && ng <= MF_ADAPT_MAX_NODES) {
                mf_solver_free(t);
                t = NULL;
                memset(&scratch, 0, sizeof scratch);
                n = ng;
                trc = try_nodes(s, g, ng, &t, &scratch);
            } else {
                free(g);
            }
        }
        if (trc == MF_ENOMEM) {
            mf_solver_free(t);
            rc = mf_error_set(err, MF_ENOMEM, "out of memory");
            break;
        }
        if (trc != MF_OK) {
            /* The finer set's solve failed: the best converged one is kept, honestly flagged. */
            if (t)
                snprintf(rep.note, sizeof rep.note,
                         "the solve on %d adapted nodes failed at stage %d step %d (%s)", n,
                         t->failure.stage, t->failure.step,
                         t->failure.kind ? t->failure.kind : "diverged");
            else
                snprintf(rep.note, sizeof rep.note,
                         "the %d adapted nodes could not be discretized (%.100s)", n,
                         scratch.message);
            mf_solver_free(t);
            break;
        }
        if (s != best) mf_solver_free(s);
        s = t;
    }
    if (s != best) mf_solver_free(s);
    *sp = s = best;
    /* The kept pass's estimates honest (a previewed pass kept: a later one failed or
     * stalled). */
    int up = unpreview(s);
    if (up != MF_OK && rc == MF_OK) rc = mf_error_set(err, up, "out of memory");
    worst_estimate(s, best_est);
    rep.nodes = s->p.basis->nnodes;
    memcpy(rep.estimate, best_est, sizeof best_est);
    s->adapt = rep;
    return rc;
}

/* ---- for a system's lines (solver/system_adapt.c): the loop's check and placement of one line
 */

double mf_adapt_ratio(const mf_solver *s, double tol, double est[3], int *resolved)
{
    int none = worst_estimate(s, est);
    *resolved = touchdowns_resolved(s);
    return none ? HUGE_VAL : largest(est) / tol;
}

int mf_adapt_next_nodes(const mf_solver *s, double ratio, double tol, int coarsen, double **out)
{
    return next_nodes(s, ratio, tol, coarsen, 0, out);
}
