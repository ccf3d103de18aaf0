/* The rotation of a rod's shape about its chord (docs/stability.md "The rotation about the
 * chord", "A near symmetry"): whether the model has that symmetry, or nearly, its rotation mode
 * and gauge, the loads' work over the turns of the shape, and the critical mode laid in a plane.
 * Used by the stability check (hessian.c) and by the gauged Newton (solver/newton.c). */
#include "physics/chord.h"
#include "linalg/vec3.h"
#include "physics/fields.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define CHORD_SHORT 1e-9      /* ends closer than this (x L) have no chord to turn about */
#define CHORD_ALONG 1e-12     /* a free direction of an end this close to the chord's: along it */
#define CHORD_LOAD 1e-14      /* a load's part across the chord, over the load scale: rounding */
#define CHORD_NEAR 1e-4       /* ... up to this: an imperfection that nearly keeps the symmetry */
#define CHORD_DEFLECTION 1e-6 /* a shape this far off its chord (x L) turns about it */

/* The part of the vector f across the unit axis e: |f - (f.e) e|. */
static double across(const double f[3], const double e[3])
{
    double fe = f[0] * e[0] + f[1] * e[1] + f[2] * e[2], m = 0.0;
    for (int c = 0; c < 3; c++)
        m += (f[c] - fe * e[c]) * (f[c] - fe * e[c]);
    return sqrt(m);
}

/* Whether component c of node j's position is held by a support. */
static int held(const mf_problem *p, int j, int c)
{
    for (int e = 0; e < p->nsupport; e++)
        if (p->end[e].node == j && (p->end[e].fixed & (1u << c))) return 1;
    return 0;
}

/* The chord's axis as mf_chord_axis's when the supports allow the rotation about it: 1 between
 * two held ends, 3 when either is clamped along the chord, 2 for a flagpole (the axis its
 * clamp's tangent); 0 without. *lateral the
 * largest part of a load across it, over the load scale (a distributed one's times L). */
static int chord_axis(const mf_problem *p, const double *U, double a[3], double e[3],
                      double *lateral)
{
    if (p->d != 3 || p->nsupport != 2 || p->m->seabed.present || p->drag || p->friction > 0.0)
        return 0;
    const mf_end_bc *b0 = &p->end[0], *b1 = &p->end[1];
    int free0 = !b0->fixed && !b0->clamp, free1 = !b1->fixed && !b1->clamp, kind = 1;
    double len = 0.0;
    if (free0 != free1) {
        /* A flagpole: one end free, the other clamped; the axis is the clamp's tangent through
         * its point (the free end moves round it with the shape). */
        const mf_end_bc *c = free0 ? b1 : b0;
        if (!c->clamp) return 0;
        const double *rc = U + p->lay.vec_dof[2 * c->node];
        for (int k = 0; k < 3; k++) {
            a[k] = rc[k];
            e[k] = c->t[k];
            len += e[k] * e[k];
        }
        kind = 2;
    } else {
        if (free0) return 0;
        const double *ra = U + p->lay.vec_dof[2 * b0->node], *rb = U + p->lay.vec_dof[2 * b1->node];
        for (int c = 0; c < 3; c++) {
            a[c] = ra[c];
            e[c] = rb[c] - ra[c];
            len += e[c] * e[c];
        }
        /* A clamp keeps the symmetry when its tangent lies along the chord (a clamped-clamped or
         * clamped-pinned column). */
        for (int k = 0; k < 2; k++) {
            if (!p->end[k].clamp) continue;
            const double *t = p->end[k].t;
            double te = fabs(t[0] * e[0] + t[1] * e[1] + t[2] * e[2]),
                   tt = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            if (!(len > 0.0 && tt > 0.0) || fabs(te / (tt * sqrt(len)) - 1.0) > CHORD_ALONG)
                return 0;
            kind = 3;
        }
    }
    len = sqrt(len);
    if (!(len > CHORD_SHORT * (kind == 1 ? p->L : 1.0))) return 0;
    for (int c = 0; c < 3; c++)
        e[c] /= len;
    for (int k = 0; k < 2; k++)
        for (int c = 0; p->end[k].fixed && c < 3; c++)
            if (!(p->end[k].fixed & (1u << c)) && fabs(fabs(e[c]) - 1.0) > CHORD_ALONG) return 0;
    double big = 0.0;
    for (int i = 0; i < p->npoint; i++)
        big = fmax(big, across(p->point_force[i], e));
    if (!p->qload) big = fmax(big, across(p->qconst, e) * p->L);
    for (int iq = 0; p->qload && iq < p->table.nq; iq++)
        big = fmax(big, across(p->qload[iq], e) * p->L);
    *lateral = big / (p->load_scale > 0.0 ? p->load_scale : 1.0);
    return kind;
}

int mf_chord_axis(const mf_problem *p, const double *U, double a[3], double e[3])
{
    double lateral;
    return chord_axis(p, U, a, e, &lateral) && lateral <= CHORD_LOAD;
}

int mf_chord_near(const mf_problem *p, const double *U, double a[3], double e[3])
{
    double lateral;
    /* Not for a clamped rod (its imperfections are followed as ordinary loads). */
    return chord_axis(p, U, a, e, &lateral) == 1 && lateral > CHORD_LOAD && lateral <= CHORD_NEAR;
}

/* The largest distance of a node from the chord's line, over L, and the gauge unknown into
 * *pin: at the node farthest from the line, the position component where the rotation
 * e x (r - a) is largest. */
static double off_chord(const mf_problem *p, const double *U, const double a[3], const double e[3],
                        int *pin)
{
    double far = 0.0, gfar[3] = {0, 0, 0};
    int jfar = -1;
    *pin = -1;
    for (int j = 0; j < p->basis->nnodes; j++) {
        const double *r = U + p->lay.vec_dof[2 * j];
        double rel[3] = {r[0] - a[0], r[1] - a[1], r[2] - a[2]}, g[3];
        mf_cross3(e, rel, g);
        double dist = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (dist > far) {
            far = dist;
            jfar = j;
            memcpy(gfar, g, sizeof gfar);
        }
    }
    double big = 0.0;
    for (int c = 0; jfar >= 0 && c < 3; c++)
        if (fabs(gfar[c]) > big && !held(p, jfar, c)) {
            big = fabs(gfar[c]);
            *pin = p->lay.vec_dof[2 * jfar] + c;
        }
    return far / p->L;
}

/* The axis of the symmetry (near: of the near symmetry) at U and its gauge unknown (-1 when
 * the model has none, or the shape lies on its chord). */
int mf_chord_gauge_of(const mf_problem *p, const double *U, int near, double a[3], double e[3])
{
    int pin = -1;
    if (!(near ? mf_chord_near(p, U, a, e) : mf_chord_axis(p, U, a, e))) return -1;
    return off_chord(p, U, a, e, &pin) > CHORD_DEFLECTION ? pin : -1;
}

/* mf_chord_rotation for the symmetry (near = 0) or the near symmetry (near = 1). */
int mf_chord_rotation_of(const mf_problem *p, const double *U, int near, double *g)
{
    double a[3], e[3];
    if (mf_chord_gauge_of(p, U, near, a, e) < 0) return 0;
    if (!g) return 1;
    memset(g, 0, sizeof(double) * (size_t)p->lay.ndof);
    for (int v = 0; v < p->basis->nvec; v++) {
        int dof = p->lay.vec_dof[v], j = p->basis->vec_block[v];
        if (dof < 0) continue;
        /* Positions turn about the chord, slopes with it. */
        int position = v < 2 * p->basis->nnodes && v % 2 == 0;
        const double *u = U + dof;
        double rel[3];
        for (int c = 0; c < 3; c++)
            rel[c] = position ? u[c] - a[c] : u[c];
        mf_cross3(e, rel, g + dof);
        for (int c = 0; position && c < 3; c++)
            if (held(p, j, c)) g[dof + c] = 0.0;
    }
    return 1;
}

int mf_chord_rotation(const mf_problem *p, const double *U, double *g)
{
    return mf_chord_rotation_of(p, U, 0, g);
}

int mf_chord_gauge(const mf_problem *p, const double *U)
{
    double a[3], e[3];
    return mf_chord_gauge_of(p, U, 0, a, e);
}

int mf_chord_near_gauge(const mf_problem *p, const double *U)
{
    double a[3], e[3];
    return mf_chord_gauge_of(p, U, 1, a, e);
}

/* v turned about the unit axis e by the angle th (Rodrigues), in place. */
static void turn(const double e[3], double th, double *v)
{
    double c = cos(th), sn = sin(th), ev = e[0] * v[0] + e[1] * v[1] + e[2] * v[2], x[3];
    mf_cross3(e, v, x);
    for (int k = 0; k < 3; k++)
        v[k] = v[k] * c + x[k] * sn + e[k] * ev * (1.0 - c);
}

/* Adds load f (times w) at v, relative to the chord's start, to the work's A and B. */
static void work_terms(const double e[3], const double v[3], const double f[3], double w, double *A,
                       double *B)
{
    double x[3], fe = f[0] * e[0] + f[1] * e[1] + f[2] * e[2];
    double ve = v[0] * e[0] + v[1] * e[1] + v[2] * e[2];
    mf_cross3(e, v, x);
    *A += w * (f[0] * v[0] + f[1] * v[1] + f[2] * v[2] - fe * ve);
    *B += w * (f[0] * x[0] + f[1] * x[1] + f[2] * x[2]);
}

/* Under a near symmetry (else 0): the loads' work on U turned by θ about the chord (dead loads;
 * the internal energy does not change), W(θ) = A cos θ + B sin θ + const, and 1. */
int mf_chord_load_work(const mf_problem *p, const double *U, double a[3], double e[3], double *A,
                       double *B)
{
    *A = *B = 0.0;
    if (!mf_chord_near(p, U, a, e)) return 0;
    for (int i = 0; i < p->npoint + p->table.nq; i++) {
        mf_field f;
        int iq = i - p->npoint;
        if (iq < 0)
            mf_field_at(p, &p->point_eval[i], U, &f);
        else
            mf_field_at_qpoint(p, iq, U, &f);
        double v[3] = {f.r[0][0] - a[0], f.r[0][1] - a[1], f.r[0][2] - a[2]};
        const double *q = iq < 0 ? p->point_force[i] : p->qload ? p->qload[iq] : p->qconst;
        work_terms(e, v, q, iq < 0 ? 1.0 : p->table.q[iq].w, A, B);
    }
    return 1;
}

int mf_chord_turn(const mf_problem *p, double *U, double *angle)
{
    double a[3], e[3], A, B;
    *angle = 0.0;
    /* W largest at θ = atan2(B, A). */
    if (!mf_chord_load_work(p, U, a, e, &A, &B)) return 0;
    if (!(hypot(A, B) > 0.0)) return 0;
    double th = *angle = atan2(B, A);
    for (int v = 0; v < p->basis->nvec; v++) {
        int dof = p->lay.vec_dof[v], j = p->basis->vec_block[v];
        if (dof < 0) continue;
        int position = v < 2 * p->basis->nnodes && v % 2 == 0;
        double *u = U + dof, was[3] = {u[0], u[1], u[2]};
        for (int c = 0; position && c < 3; c++)
            u[c] -= a[c];
        turn(e, th, u);
        for (int c = 0; position && c < 3; c++)
            u[c] = held(p, j, c) ? was[c] : u[c] + a[c];
    }
    return 1;
}

/* The angle that turns v about e until its component c vanishes with the rotation e x v then
 * largest in c (the component mf_chord_gauge holds), the least such in magnitude; INFINITY when
 * none. (Q v)_c = A cos θ + B sin θ + C, A and B the parts of v across e and of e x v in c. */
static double align_angle(const double e[3], const double v[3], int c)
{
    double ev = e[0] * v[0] + e[1] * v[1] + e[2] * v[2], x[3], best = INFINITY;
    mf_cross3(e, v, x); /* e x v = e x (v's part across e) */
    double A = v[c] - ev * e[c], B = x[c], C = e[c] * ev, R = hypot(A, B);
    if (!(R > 1e-12 * across(v, e)) || fabs(C) > R) return INFINITY;
    double base = atan2(B, A), d = acos(-C / R);
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        double th = remainder(base + sgn * d, 2.0 * PI), w[3] = {v[0], v[1], v[2]}, g[3];
        turn(e, th, w);
        mf_cross3(e, w, g);
        int top = fabs(g[1]) > fabs(g[0]) ? 1 : 0;
        if (fabs(g[2]) > fabs(g[top])) top = 2;
        if (top == c && fabs(th) < fabs(best)) best = th;
    }
    return best;
}

void mf_chord_align_mode(const mf_problem *p, const double *Ub, double *phi)
{
    double a[3], e[3], far = 0.0, best = INFINITY;
    int jf = -1;
    if (!mf_chord_axis(p, Ub, a, e)) return;
    for (int j = 0; j < p->basis->nnodes; j++) {
        double d = across(phi + p->lay.vec_dof[2 * j], e);
        if (d > far) {
            far = d;
            jf = j;
        }
    }
    for (int c = 0; jf >= 0 && c < 3; c++) {
        double th = align_angle(e, phi + p->lay.vec_dof[2 * jf], c);
        if (fabs(th) < fabs(best)) best = th;
    }
    if (!isfinite(best)) return;
    for (int v = 0; v < p->basis->nvec; v++)
        if (p->lay.vec_dof[v] >= 0) turn(e, best, phi + p->lay.vec_dof[v]);
}
