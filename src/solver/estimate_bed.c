/* The vertical reaction of an end resting on the seabed (estimate.h, mf_estimate_resting;
 * docs/accuracy.md "An end resting on the bed"), from the first integral of a cable's balance on a
 * frictionless flat bed: where nothing but the weight and the bed's normal reaction acts, the
 * horizontal force H is constant and the tension is a function of the height alone; and a cable's
 * kinks (mf_estimate_kinks), with friction's tension next to them. */
#include "solver/estimate.h"
#include "physics/law.h"
#include "physics/seabed.h"
#include "basis/pim.h"
#include "basis/table.h"

#include <math.h>
#include <string.h>

/* The line is at rest, and its vertical force has decayed to exp(-REST_SPAN) of the end's, this
 * many layer lengths sqrt(H / k) past where its contact begins. */
#define REST_SPAN 15.0
/* The first integral is used where the end's vertical force is below this fraction of H: the
 * reference's sensitivity to an error of H is then below half of it (dV/dH = W/V = V/(2H)), so
 * the difference measures the vertical force's own error. */
#define STEEP 0.1

/* 3-point Gauss-Legendre on [-1, 1]. */
static const double GX[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
static const double GW[3] = {0.5555555555555556, 0.8888888888888888, 0.5555555555555556};

/* w minus the bed's reaction per length at model height z. */
static double unbalanced(const mf_problem *p, double w, double z)
{
    double contact;
    return w - mf_seabed_reaction(p, z - p->origin[p->d - 1], &contact);
}

/* The integral of unbalanced over [a, b] (a < b): the penalty law is a polynomial on each side
 * of the seabed's level and of its rounding band's end, so Gauss on the pieces is exact. */
static double integral(const mf_problem *p, double w, double a, double b)
{
    double level = p->zb + p->origin[p->d - 1], cut[4] = {a, 0, 0, b};
    int nc = 1;
    if (level - p->seabed_band > a && level - p->seabed_band < b) cut[nc++] = level - p->seabed_band;
    if (level > a && level < b) cut[nc++] = level;
    cut[nc++] = b;
    double sum = 0.0;
    for (int j = 0; j + 1 < nc; j++) {
        double c = 0.5 * (cut[j] + cut[j + 1]), h = 0.5 * (cut[j + 1] - cut[j]);
        for (int g = 0; g < 3; g++)
            sum += GW[g] * h * unbalanced(p, w, c + h * GX[g]);
    }
    return sum;
}

/* The height at which the bed carries the weight w (the resting level), by bisection. */
static double resting_level(const mf_problem *p, double w)
{
    double level = p->zb + p->origin[p->d - 1];
    double lo = level - 2.0 * (w / p->seabed_k + p->seabed_band), hi = level;
    for (int it = 0; it < 100; it++) {
        double mid = 0.5 * (lo + hi);
        if (unbalanced(p, w, mid) > 0.0)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* The tension T_a with the integral of the stretch from H to T_a equal to W (the first integral:
 * d(T)/dz nu(T) = w - p(z) along the line, unstretched arc length), by Newton. */
static double tension_from(mf_law law, double EA, double H, double W)
{
    double Ta = H + W;
    for (int it = 0; it < 30; it++) {
        double c = 0.5 * (H + Ta), h = 0.5 * (Ta - H), g = 0.0;
        for (int q = 0; q < 3; q++)
            g += GW[q] * h * mf_law_stretch_of_tension(law, EA, c + h * GX[q]);
        double step = (g - W) / mf_law_stretch_of_tension(law, EA, Ta);
        Ta -= step;
        if (fabs(step) <= 1e-15 * Ta) break;
    }
    return Ta;
}

/* Whether anything but the weight and the bed acts on the line over [a, b] (a <= b): a point
 * load, an attachment, a segment joint, a stiff segment, a current, a distributed load. */
static int loaded(const mf_model *m, double a, double b)
{
    const mf_current *c = &m->env.current;
    const mf_dist_load *q = &m->rod.load;
    if (c->n > 0 || c->uniform[0] != 0 || c->uniform[1] != 0 || c->uniform[2] != 0 || q->n > 0 ||
        q->uniform[0] != 0 || q->uniform[1] != 0 || q->uniform[2] != 0)
        return 1;
    if (mf_model_segment_at(m, a) != mf_model_segment_at(m, b)) return 1;
    for (int j = 0; j < m->npoint; j++)
        if (m->point[j].s >= a && m->point[j].s <= b) return 1;
    for (int k = 0; k < m->nattach; k++)
        if (m->attach[k].s >= a && m->attach[k].s <= b) return 1;
    return m->prop[mf_model_segment_at(m, a)].EI != 0.0;
}

int mf_estimate_resting(const mf_problem *p, const mf_step *st, mf_resting *out, int max)
{
    const mf_model *m = p->m;
    const mf_fields *f = &st->nodes;
    int n = f->n, count = 0;
    if (!m->seabed.present || !(p->seabed_k > 0.0) || n < 3 || p->nsupport < 2) return 0;
    /* friction acts outside the static stage (path.c): H is then not constant */
    if (p->friction > 0.0 && st->stage != 0) return 0;
    double level = p->zb + p->origin[p->d - 1];
    for (int e = 0; e < 2; e++) {
        const mf_end_bc *bc = &p->end[e];
        int i0 = e == 0 ? 0 : n - 1, dir = e == 0 ? 1 : -1;
        if (bc->node != (e == 0 ? 0 : p->basis->nnodes - 1) || bc->fixed != (1u << p->d) - 1u)
            continue;
        if (bc->force[0] != 0 || bc->force[1] != 0 || bc->force[2] != 0) continue;
        const mf_segprops *pr = &m->prop[mf_model_segment_at(m, f->s[i0])];
        double w = st->load_factor * pr->weight, H = hypot(st->reaction[e][0], st->reaction[e][1]);
        if (!(w > 0.0) || !(H > 0.0)) continue;
        double ell = sqrt(H / p->seabed_k), zr = resting_level(p, w), pen = level - zr;
        /* From the end, the first node in contact, then REST_SPAN layers of contact to rest. */
        int i = i0, rest = -1;
        double sc = NAN;
        for (; i >= 0 && i < n; i += dir) {
            int in = f->z[i] < level;
            if (isnan(sc)) {
                if (in) sc = f->s[i];
                continue;
            }
            if (!in) break; /* left the bed before resting */
            if (fabs(f->s[i] - sc) >= REST_SPAN * ell) {
                rest = i;
                break;
            }
        }
        if (rest < 0 || fabs(f->z[rest] - zr) > 0.5 * pen) continue;
        double a = fmin(f->s[i0], f->s[rest]), b = fmax(f->s[i0], f->s[rest]);
        if (loaded(m, a, b)) continue;
        double za = f->z[i0];
        double W = za > zr ? integral(p, w, zr, za) : -integral(p, w, za, zr);
        double Ta = tension_from(p->law, pr->EA, H, W), V = sqrt(fmax(Ta * Ta - H * H, 0.0));
        if (!(V < STEEP * H)) continue;
        if (count < max)
            out[count] = (mf_resting){e, f->s[i0], ell, za > zr ? V : -V, Ta};
        count++;
    }
    return count;
}

/* With a cable's kink (mf_estimate_kinks) the estimate takes order 1: the error there falls as
 * the spacing next to it while the smooth spans fall faster, so the coarsest level's difference
 * comes from the spans and reads an order the kink does not have (on an adapted set, an
 * estimate 130 times too small). */
int mf_estimate_kinks(const mf_model *m, double *at, int max)
{
    int n = 0;
    for (int j = 0; j < m->npoint; j++) {
        double s = m->point[j].s;
        if (s > 0 && s < m->rod.length && m->prop[mf_model_segment_at(m, s)].EI == 0.0) {
            if (n < max) at[n] = s;
            n++;
        }
    }
    for (int a = 0; a < m->nattach; a++) {
        double s = m->attach[a].s;
        if (m->prop[mf_model_segment_at(m, s)].EI == 0.0) {
            if (n < max) at[n] = s;
            n++;
        }
    }
    return n;
}

/* With friction acting a cable's tension is the interpolated field's (docs/accuracy.md, "Seabed
 * friction"), smooth across a kink: within a few spacings of the kink it is off by a part of the
 * kink that no spacing reduces (the snag's hook node's neighbour 3 to 13 % low over its drag,
 * at 101 as at 1601 nodes). Two parts of the estimate follow. The coarse levels' differences
 * leave out KINK_WINDOW of their spacings about a kink (each level's own offset there, against
 * the finer level's between its nodes: a difference of no error of the step's nodes, the snag's
 * tension estimate 0.28 of its largest tension from 401 to 3201 nodes, 30 to 500 times its
 * error) ... */
#define KINK_WINDOW 3.0
/* ... and the step's own node next to a kink is compared with the tension the first integral of
 * a suspended cable's balance (dT/dz = w / nu(T): weight alone) carries up to it from a node
 * KINK_FAR spacings out on the same side (at 3201 nodes the 4th neighbour is within 0.1 % of the
 * converged tension), or the farthest of them still off the bed. */
#define KINK_FAR 4

static int friction_acts(const mf_problem *p, int stage)
{
    return p->m->seabed.present && p->friction > 0.0 && stage != 0;
}

void mf_estimate_kink_window(const mf_model *m, const mf_basis *b, mf_fields *f, const mf_fields *c)
{
    double at[16];
    int nk = mf_estimate_kinks(m, at, 16);
    for (int i = 0; i < f->n && i < c->n; i++)
        for (int k = 0; k < nk && k < 16; k++)
            if (fabs(f->s[i] - at[k]) < KINK_WINDOW * mf_basis_spacing(b, f->s[i]))
                f->tension[i] = c->tension[i];
}

double mf_estimate_kink_tension(const mf_problem *p, const mf_step *st, double tscale)
{
    const mf_model *m = p->m;
    const mf_fields *f = &st->nodes;
    double at[16], e = 0.0, level = p->zb + p->origin[p->d - 1];
    if (!friction_acts(p, st->stage) || !(tscale > 0.0)) return 0.0;
    int nk = mf_estimate_kinks(m, at, 16);
    for (int k = 0; k < nk && k < 16; k++) {
        int j = mf_interval(f->n, f->s, at[k]);
        if (f->s[j + 1] == at[k]) j++;
        for (int side = -1; side <= 1; side += 2) {
            int i1 = f->s[j] == at[k] ? j + side : side < 0 ? j : j + 1, far = -1;
            for (int q = 1; q < KINK_FAR; q++) {
                int i = i1 + side * q;
                if (i < 0 || i >= f->n || !(f->z[i] > level)) break;
                far = i;
            }
            if (far < 0 || !(f->z[i1] > level) ||
                loaded(m, fmin(f->s[i1], f->s[far]), fmax(f->s[i1], f->s[far])))
                continue;
            const mf_segprops *pr = &m->prop[mf_model_segment_at(m, f->s[i1])];
            double w = st->load_factor * pr->weight, dz = f->z[i1] - f->z[far];
            double t = f->tension[far] +
                       w * dz / mf_law_stretch_of_tension(p->law, pr->EA, f->tension[far]);
            t = f->tension[far] +
                w * dz / mf_law_stretch_of_tension(p->law, pr->EA, 0.5 * (t + f->tension[far]));
            e = fmax(e, fabs(f->tension[i1] - t));
        }
    }
    return e / tscale;
}
