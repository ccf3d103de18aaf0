/* The system's force scale and its whole balance (system_impl.h, docs/systems.md "Balance"):
 * the scale the residual is measured against, from the forces the lines carry and impose and the
 * forces applied; the sum of every external force and moment on the system at a converged state,
 * and the bound it must meet. */
#include "solver/newton.h"
#include "linalg/vec3.h"
#include "solver/system_impl.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the force scale -------------------------------------------------------------------------
 */

/* Where line solver s holds end e now, model axes. */
static void held_at(const mf_solver *s, int e, double r[3])
{
    memset(r, 0, 3 * sizeof(double));
    for (int c = 0; c < s->p.d; c++)
        r[s->p.axis[c]] = s->p.end[e].target[c] + s->p.origin[c];
}

/* The force line l imposes whatever its state, as a one-line model's load scale
 * (src/physics/problem.c): its whole weight, its bending scale EI/L^2, and the tension of its
 * chord between its held ends stretched beyond its length (EA times the stretch, its compliance
 * the integral of ds/EA). A system of weightless lines under no applied force still has that
 * tension, in the units of the model. */
static double imposed_force(const mf_system *y, int l)
{
    const mf_solver *s = y->line[l];
    const mf_model *lm = s->m;
    double weight = 0.0, bend = 0.0, compliance = 0.0, L = lm->rod.length, r[2][3];
    for (int k = 0; k < lm->nprop; k++) {
        const mf_segprops *g = &lm->prop[k];
        weight += fabs(g->weight) * (g->s1 - g->s0);
        bend = fmax(bend, g->EI / (L * L));
        if (isfinite(g->EA) && g->EA > 0.0) compliance += (g->s1 - g->s0) / g->EA;
    }
    held_at(s, 0, r[0]);
    held_at(s, 1, r[1]);
    double chord = sqrt((r[1][0] - r[0][0]) * (r[1][0] - r[0][0]) +
                        (r[1][1] - r[0][1]) * (r[1][1] - r[0][1]) +
                        (r[1][2] - r[0][2]) * (r[1][2] - r[0][2]));
    double T = compliance > 0.0 && chord > L ? (chord - L) / compliance : 0.0;
    return fmax(weight, fmax(bend, T));
}

/* The system's force scale: the largest line-end force or applied force, and what the lines
 * impose (imposed_force); a system of nothing but unloaded, unstretched lines takes the lines'
 * own load scale (EA: displacement only), never a unit of force. */
static double force_scale(const mf_system *y, double lf)
{
    double F = 0.0;
    for (int l = 0; l < y->nline; l++) {
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                F = fmax(F, fabs(y->endf[l][e][c]));
        F = fmax(F, imposed_force(y, l));
    }
    for (int i = 0; i < y->nq; i++)
        F = fmax(F, fabs(lf * y->applied[i] + y->weight[i]));
    for (int l = 0; !(F > 0.0) && l < y->nline; l++)
        F = fmax(F, y->line[l]->p.load_scale);
    return F > 0.0 ? F : 1.0;
}

/* The longest arm of body b: the farthest line end attached to it from its origin (1 without). */
static double body_arm(const mf_system *y, int b)
{
    double arm = 0.0;
    for (int l = 0; l < y->nline; l++)
        for (int e = 0; e < 2; e++) {
            const mf_end *end = e == 0 ? &y->base->line[l].start : &y->base->line[l].end;
            if (end->attach_kind == MF_ATTACH_BODY && end->attach_index == b)
                arm = fmax(arm, sqrt(end->offset[0] * end->offset[0] +
                                     end->offset[1] * end->offset[1] +
                                     end->offset[2] * end->offset[2]));
        }
    return arm > 0.0 ? arm : 1.0;
}

/* The residual's force scale of each coordinate: the system's force scale, times the longest
 * arm of its body for a rotation. */
void mf_system_set_scales(mf_system *y, double lf)
{
    double F = force_scale(y, lf);
    for (int i = 0; i < y->nq; i++)
        y->scale[i] = 1.0 / F;
    for (int b = 0; b < y->nbody; b++)
        for (int k = 3; k < 6; k++)
            y->scale[3 * y->npt + 6 * b + k] = 1.0 / (F * body_arm(y, b));
}

/* ---- the whole system's balance -------------------------------------------------------------
 */

/* The rounding floor of the force on a coordinate, in ulps of the largest coordinate times the
 * lines' stiffness (as a line's, src/solver/newton.c, is in ulps of its positions). */
#define ROUNDING_FORCE 16

static void add_moment(const double r[3], const double r0[3], const double f[3], double M[3])
{
    double d[3] = {r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]}, m[3];
    mf_cross3(d, f, m);
    for (int c = 0; c < 3; c++)
        M[c] += m[c];
}

int mf_system_balance(mf_system *y, double lf, double *force_out, double *moment_out)
{
    int nq = y->nq, rc = MF_OK;
    double F = force_scale(y, lf), Fn[3] = {0, 0, 0}, Mn[3] = {0, 0, 0}, r0[3] = {0, 0, 0};
    double Lm = 0.0, fb = 0.0, mb = 0.0;
    double *G = malloc(sizeof(double) * 2 * (size_t)(nq > 0 ? nq : 1));
    if (!G) return MF_ENOMEM;
    double *Gl = G + nq;
    /* The reference point: the mean of the lines' ends, inside the model wherever it is. */
    for (int l = 0; l < y->nline; l++) {
        Lm = fmax(Lm, y->line[l]->m->rod.length);
        for (int e = 0; e < 2; e++) {
            double r[3];
            held_at(y->line[l], e, r);
            for (int c = 0; c < 3; c++)
                r0[c] += r[c] / (2.0 * y->nline);
        }
    }
    /* Each line's own net force and moment (its supports' reactions and its loads:
     * mf_newton_balance), the same its record reports. */
    int *status = y->status;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) if (y->nline >= 4)
#endif
    for (int l = 0; l < y->nline; l++) {
        mf_solver *s = y->line[l];
        status[l] = mf_newton_balance_of(s->nw, &s->p, s->U, y->lf);
    }
    for (int l = 0; l < y->nline; l++)
        if (status[l] != MF_OK) rc = MF_RETRY;
    /* A line's loads with the reactions of what holds it in space are its net force less the
     * force its attached ends take from their points and bodies (the force it pulls them with,
     * y->endf): the net force where its discretization balances it (not the quartic test
     * function's), and the moment where it balances moments (not LRPIM's). */
    for (int l = 0; l < y->nline && rc == MF_OK; l++) {
        const mf_solver *s = y->line[l];
        const mf_discretization *disc = &s->p.m->disc;
        int forces = !(disc->method == MF_METHOD_LRPIM && disc->test == MF_TEST_QUARTIC);
        int moments = disc->method != MF_METHOD_LRPIM && s->p.d == 3;
        double eps[3] = {0, 0, 0}, mu[3] = {0, 0, 0}, o[3] = {0, 0, 0};
        for (int c = 0; c < s->p.d; c++) {
            eps[s->p.axis[c]] = s->nw->balance_force[c];
            mu[s->p.axis[c]] = s->nw->balance_torque[c];
            o[s->p.axis[c]] = s->p.origin[c];
        }
        for (int c = 0; c < 3 && forces; c++)
            Fn[c] += eps[c];
        if (moments) {
            add_moment(o, r0, eps, Mn);
            for (int c = 0; c < 3; c++)
                Mn[c] += mu[c];
        }
        for (int e = 0; e < 2; e++) {
            const mf_end *end = e == 0 ? &y->base->line[l].start : &y->base->line[l].end;
            if (end->attach_kind != MF_ATTACH_POINT && end->attach_kind != MF_ATTACH_BODY)
                continue;
            double r[3];
            held_at(s, e, r);
            for (int c = 0; c < 3; c++)
                Fn[c] += y->endf[l][e][c];
            add_moment(r, r0, y->endf[l][e], Mn);
            for (int c = 0; c < 3; c++) /* a clamp's moment on its body (zero elsewhere) */
                Mn[c] += y->endm[l][e][c];
        }
    }
    /* The points and bodies: what acts on them besides the lines (applied, weight, hydrostatic:
     * G less the lines' part), and the reaction of what holds a held coordinate (minus all of
     * G there). A free coordinate's G is what is left on it. */
    mf_system_residual(y, lf, 1, G);
    mf_system_residual(y, lf, 0, Gl);
    for (int t = 0; t < y->npt + y->nbody && rc == MF_OK; t++) {
        int body = t >= y->npt, o = body ? 3 * y->npt + 6 * (t - y->npt) : 3 * t;
        double a[6] = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < (body ? 6 : 3); k++) {
            int i = o + k;
            a[k] = G[i] - Gl[i] + (y->free_[i] ? 0.0 : -G[i]);
            if (!y->free_[i]) continue;
            if (k < 3) fb = fmax(fb, fabs(G[i]) / F);
            else mb = fmax(mb, fabs(G[i]) / (F * body_arm(y, t - y->npt)));
        }
        for (int c = 0; c < 3; c++)
            Fn[c] += a[c];
        add_moment(y->q + o, r0, a, Mn);
        for (int c = 0; c < 3 && body; c++)
            Mn[c] += a[3 + c];
    }
    free(G);
    for (int c = 0; c < 3; c++) {
        fb = fmax(fb, fabs(Fn[c]) / F);
        mb = fmax(mb, fabs(Mn[c]) / (F * (Lm > 0.0 ? Lm : 1.0)));
    }
    if (rc == MF_OK && !(isfinite(fb) && isfinite(mb))) rc = MF_RETRY;
    if (force_out) *force_out = rc == MF_OK ? fb : NAN;
    if (moment_out) *moment_out = rc == MF_OK ? mb : NAN;
    return rc;
}

double mf_system_rounding(const mf_system *y, double lf)
{
    double X = 0.0, K = 0.0;
    for (int t = 0; t < y->npt + y->nbody; t++) {
        const double *x = y->q + (t < y->npt ? 3 * t : 3 * y->npt + 6 * (t - y->npt));
        for (int c = 0; c < 3; c++)
            X = fmax(X, fabs(x[c]));
    }
    for (int l = 0; l < y->nline; l++) {
        double k = 0.0;
        for (int i = 0; i < 6; i++)
            k = fmax(k, fabs(y->lineK[l][7 * i]));
        K += k;
    }

    return ROUNDING_FORCE * DBL_EPSILON * K * X / force_scale(y, lf);
}

double mf_system_balance_bound(const mf_system *y, double lf)
{
    double F = force_scale(y, lf), b = fmax(1e-9, mf_system_rounding(y, lf));
    for (int l = 0; l < y->nline; l++)
        b = fmax(b, mf_newton_balance_tolerance(y->line[l]) * y->line[l]->p.load_scale / F);
    return b;
}

int mf_system_balanced(mf_system *y, double lf, double *force, double *moment)
{
    double fb = NAN, mb = NAN;
    int rc = mf_system_balance(y, lf, &fb, &mb);
    if (force) *force = fb;
    if (moment) *moment = mb;
    if (rc != MF_OK) return -1;
    double bound = mf_system_balance_bound(y, lf);
    return fb <= bound && (y->nbody == 0 || mb <= bound);
}

int mf_system_unbalanced(mf_system *y, double lf, double norm, double fb, double mb,
                          char *why, size_t whylen, const char **kind)
{
    snprintf(why, whylen,
             "the points and bodies balanced to a force residual of %.3g, but the whole "
             "system's forces balance only to %.3g of its force scale (moments %.3g; required "
             "%g)",
             norm, fb, mb, mf_system_balance_bound(y, lf));
    *kind = "precision_floor";
    return MF_ENOCONVERGE;
}
