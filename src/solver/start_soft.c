/* The bending continuation of a soft rod's first step (initial.h, docs/stability.md "Soft
 * starts"; issue 11 defect D7): a rod whose held ends are closer than its length starts straight
 * and compressed between them, by EA (1 - d/L), far beyond its buckling load when EI/L² is small
 * (the 3 mm strip with EI = 1e-6: 1e3 N against 0.2 N). Newton from there has no way down to
 * the bent shape (its line search fails), or lands on the straight, unstable equilibrium. With
 * EI raised until the buckling load is SOFT_MARGIN times the start's compression, the straight
 * start is a stable, nearly balanced state; lowering EI back step by step follows the equilibrium
 * from there. Without loads the shape of an elastica between held ends does not depend on EI
 * (only its forces scale with it) except through the stretch, so the path only trades axial
 * shortening for bending. Every step is checked for stability: where the straight rod buckles
 * (ends held along their common axis: a perfect bifurcation) the step is cut back until the
 * crossing is bracketed, and the state is perturbed along its critical mode onto the buckled
 * branch, as path.c does along a load path. The first mode to buckle is the lowest, so the path
 * ends on the fundamental shape.
 *
 * An inextensible rod (EA = .inf) has no such start: its straight shape between ends closer
 * than its length violates the constraint |r'| = 1 and carries no compression, and the
 * continuation in EI alone would be no help, since without loads the inextensible elastica's
 * shape does not depend on EI at all (its forces scale with it; Newton's iterates from the
 * straight start are the same at every EI). So its continuation runs on a stand-in axial
 * stiffness, SOFT_STAND times the load scale (the strip of the audit: 1.1e4 against the
 * extensible model's 1e4): the start compressed by that EA, EI raised and lowered back as above
 * to the model's, and from that extensible equilibrium, whose stretch differs from 1 by about
 * |T|/EA (1e-4), one Newton solve on the model itself (EA = .inf). */
#include "solver/initial.h"
#include "solver/newton.h"
#include "solver/record.h"
#include "physics/hessian.h"
#include "physics/law.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define SOFT_MARGIN 4.0 /* the raised rod's buckling estimate π² EI/L² over the compression */
#define SOFT_RATIO 4.0  /* the largest factor EI falls by in one step of the continuation */
#define SOFT_MIN_RATIO 1.001 /* a step cut below this: the continuation gives up */
#define SOFT_BRACKET 1.01    /* a stable-to-unstable step this narrow brackets the crossing */
#define SOFT_QUICK 5         /* Newton iterations of a step easy enough to grow the next */
#define SOFT_TRIES 10        /* perturbations along the critical mode, 1e-3 L doubled */
#define SOFT_RAISES 3        /* tenfold raises of the first EI when its Newton fails */
#define SOFT_STAND 1e5       /* an inextensible rod's stand-in EA over the load scale */
#define SOFT_STIFFEN 100.0   /* the stand-in's rise per step when the jump to .inf fails */
#define SOFT_STIFFENINGS 3   /* such rises before the continuation gives up */

typedef struct {
    mf_solver *s;
    mf_model *soft; /* the model with EI scaled (s->p.m while the continuation runs) */
    double stand;   /* > 0: the EA that stands in for an inextensible segment's (.inf) */
    double *Uk;     /* the last converged state of the continuation */
    double *phi;    /* a critical mode */
    int *iterations;
    double *residual;
    char *why;
    size_t whylen;
} soft_run;

/* The factor that makes the rod's smallest nonzero EI carry SOFT_MARGIN times the start's
 * largest compression (-λ) as a buckling load; 0 when the rod has no bending stiffness or the
 * start no compression (a failure under loads is the load steps' to cut back). */
static double start_factor(const mf_solver *s)
{
    const mf_problem *p = &s->p;
    double EI = INFINITY, N = 0.0;
    for (int k = 0; k < s->m->nprop; k++)
        if (s->m->prop[k].EI > 0.0) EI = fmin(EI, s->m->prop[k].EI);
    if (!isfinite(EI)) return 0.0;
    for (int k = 0; k < p->basis->nscal; k++)
        N = fmax(N, -s->U[p->lay.scal_dof[k]]);
    return SOFT_MARGIN * N * p->L * p->L / (PI * PI * EI);
}

/* The problem in force with every segment's EI times f and an inextensible one's EA r->stand
 * (f = 1 without a stand-in: the model itself). */
static int set_factor(soft_run *r, double f)
{
    mf_solver *s = r->s;
    for (int k = 0; k < s->m->nprop; k++) {
        r->soft->prop[k].EI = f * s->m->prop[k].EI;
        if (isinf(s->m->prop[k].EA))
            r->soft->prop[k].EA = r->stand > 0.0 ? r->stand : s->m->prop[k].EA;
    }
    r->soft->rod.EI = f * s->m->rod.EI;
    if (isinf(s->m->rod.EA)) r->soft->rod.EA = r->stand > 0.0 ? r->stand : s->m->rod.EA;
    s->p.m = f == 1.0 && !(r->stand > 0.0) ? s->m : r->soft;
    int rc = mf_problem_refresh(&s->p, NULL);
    return rc == MF_OK ? mf_newton_set(s->nw, &s->p) : rc;
}

/* Stability of s->U on the problem in force: 1, 0, or -1 (not known); a rod in tension
 * everywhere is stable (record.h). */
static int stability(mf_solver *s)
{
    if (mf_record_taut(&s->p, s->U)) return 1;
    mf_stability st;
    if (mf_stability_check(&s->p, s->U, &st) != MF_OK) return -1;
    return st.stable;
}

static int newton(soft_run *r, double lf)
{
    int it = 0;
    int rc = mf_solver_newton(r->s, lf, &it, r->residual, r->why, r->whylen);
    *r->iterations += it;
    return rc == MF_OK ? (it <= SOFT_QUICK ? 1 : 2) : 0;
}

/* From the unstable s->U just past a bracketed crossing: along its lowest mode by ±a, a = 1e-3 L
 * doubled up to SOFT_TRIES times, re-converged at the same EI, the first stable state taken
 * (1). 0 with s->U as it came when none is. */
static int switch_branch(soft_run *r, double lf)
{
    mf_solver *s = r->s;
    int n = s->p.lay.ndof;
    mf_stability mode;
    double *Ub = r->Uk + n; /* past the last converged state */
    if (mf_stability_mode(&s->p, s->U, &mode, r->phi) != MF_OK) return 0;
    memcpy(Ub, s->U, sizeof(double) * (size_t)n);
    for (int k = 0; k < SOFT_TRIES; k++)
        for (int sign = 1; sign >= -1; sign -= 2) {
            double a = sign * 1e-3 * s->p.L * (double)(1 << k);
            for (int i = 0; i < n; i++)
                s->U[i] = Ub[i] + a * r->phi[i];
            if (newton(r, lf) && stability(s) == 1) return 1;
        }
    memcpy(s->U, Ub, sizeof(double) * (size_t)n);
    return 0;
}

/* The continuation from s->U (the start) at load factor lf, EI from f0 times the model's down to
 * it. 1 when it reached the model's EI (s->U its equilibrium), 0 otherwise. */
static int descend(soft_run *r, double lf, double f0)
{
    mf_solver *s = r->s;
    int n = s->p.lay.ndof;
    double f = f0;
    memcpy(r->Uk, s->U, sizeof(double) * (size_t)n);
    for (int raise = 0;; raise++) {
        memcpy(s->U, r->Uk, sizeof(double) * (size_t)n);
        if (set_factor(r, f) != MF_OK) return 0;
        if (newton(r, lf)) break;
        if (raise == SOFT_RAISES) {
            size_t len = strlen(r->why);
            snprintf(r->why + len, r->whylen - len,
                     " (bending continuation: no start at up to %.3g EI)", f);
            return 0;
        }
        f *= 10.0;
    }
    int stable = stability(s) == 1;
    double ratio = SOFT_RATIO;
    while (f > 1.0) {
        double fn = fmax(f / ratio, 1.0);
        memcpy(r->Uk, s->U, sizeof(double) * (size_t)n);
        if (set_factor(r, fn) != MF_OK) return 0;
        int got = newton(r, lf), now = got ? stability(s) : -1;
        if (got && stable && now == 0 && f / fn > SOFT_BRACKET) {
            got = 0; /* landed unstable from stable: bracket the crossing first */
        } else if (got && stable && now == 0) {
            now = switch_branch(r, lf);
        }
        if (!got) {
            memcpy(s->U, r->Uk, sizeof(double) * (size_t)n);
            ratio = sqrt(f / fn);
            if (ratio < SOFT_MIN_RATIO) {
                size_t len = strlen(r->why);
                snprintf(r->why + len, r->whylen - len,
                         " (bending continuation from %.3g EI: stuck at %.4g EI)", f0, f);
                return 0;
            }
            if (set_factor(r, f) != MF_OK) return 0;
            continue;
        }
        f = fn;
        stable = now == 1;
        if (got == 1) ratio = fmin(ratio * ratio, SOFT_RATIO);
    }
    return 1;
}

/* An inextensible rod's stand-in EA (start_soft.c's head): SOFT_STAND times the load scale, or 0
 * when every segment is extensible. */
static double stand_in(const mf_solver *s)
{
    for (int k = 0; k < s->m->nprop; k++)
        if (isinf(s->m->prop[k].EA)) return SOFT_STAND * s->p.load_scale;
    return 0.0;
}

/* The start U's tension unknowns of the inextensible segments as the stand-in EA gives them:
 * from the stretch |r'| at the node nearest each (a straight start's is uniform, d/L between
 * held ends). */
static void stand_in_tensions(const mf_solver *s, double EA, double *U)
{
    const mf_problem *p = &s->p;
    const mf_basis *b = p->basis;
    int j = 0;
    for (int k = 0; k < b->nscal; k++) {
        if (!isinf(s->m->prop[b->scal_seg[k]].EA)) continue;
        double at = b->scal_s[k], nu = 0.0;
        if (at < b->node_s[j]) j = 0;
        while (j + 1 < b->nnodes && fabs(b->node_s[j + 1] - at) <= fabs(b->node_s[j] - at))
            j++;
        const double *r1 = U + p->lay.vec_dof[2 * j + 1];
        for (int c = 0; c < p->d; c++)
            nu += r1[c] * r1[c];
        U[p->lay.scal_dof[k]] = mf_law_lambda_of_stretch(s->m->rod.law, EA, sqrt(nu));
    }
}

/* From the stand-in's equilibrium at the model's EI to the model itself (EA = .inf): Newton
 * there; should it fail, again after the stand-in is raised SOFT_STIFFEN-fold (up to
 * SOFT_STIFFENINGS times). 1 when s->U is the model's equilibrium, 0 otherwise. */
static int harden(soft_run *r, double lf)
{
    mf_solver *s = r->s;
    int n = s->p.lay.ndof;
    for (int k = 0;; k++) {
        double was = r->stand;
        memcpy(r->Uk, s->U, sizeof(double) * (size_t)n);
        r->stand = 0.0;
        if (set_factor(r, 1.0) != MF_OK) return 0;
        if (newton(r, lf)) return 1;
        memcpy(s->U, r->Uk, sizeof(double) * (size_t)n);
        r->stand = was * SOFT_STIFFEN;
        if (k == SOFT_STIFFENINGS || set_factor(r, 1.0) != MF_OK || !newton(r, lf)) {
            size_t len = strlen(r->why);
            snprintf(r->why + len, r->whylen - len,
                     " (bending continuation: no inextensible state from the stand-in EA %.3g)",
                     was);
            return 0;
        }
    }
}

int mf_initial_soft(struct mf_solver *s, double lf, int *iterations, double *residual, char *why,
                    size_t whylen)
{
    if (s->p.m != s->m || s->p.friction > 0.0) return MF_RETRY;
    int n = s->p.lay.ndof;
    double *U0 = malloc(sizeof(double) * (size_t)n);
    if (!U0) return MF_ENOMEM;
    memcpy(U0, s->U, sizeof(double) * (size_t)n);
    double stand = stand_in(s);
    if (stand > 0.0) stand_in_tensions(s, stand, s->U);
    double f0 = start_factor(s);
    if (!(f0 >= SOFT_RATIO)) {
        memcpy(s->U, U0, sizeof(double) * (size_t)n);
        free(U0);
        return MF_RETRY;
    }
    soft_run r = {s,
                  mf_model_copy(s->m),
                  stand,
                  malloc(sizeof(double) * 3 * (size_t)n),
                  NULL,
                  iterations,
                  residual,
                  why,
                  whylen};
    if (!r.soft || !r.Uk) {
        memcpy(s->U, U0, sizeof(double) * (size_t)n);
        free(U0);
        mf_model_free(r.soft);
        free(r.Uk);
        return MF_ENOMEM;
    }
    r.phi = r.Uk + 2 * n;
    int ok = descend(&r, lf, f0);
    if (ok && r.stand > 0.0) ok = harden(&r, lf);
    /* Back to the model itself, and on failure to the start. */
    s->p.m = s->m;
    int rc = mf_problem_refresh(&s->p, NULL);
    if (rc == MF_OK) rc = mf_newton_set(s->nw, &s->p);
    if (!ok) memcpy(s->U, U0, sizeof(double) * (size_t)n);
    free(U0);
    free(r.Uk);
    mf_model_free(r.soft);
    if (rc != MF_OK) return rc;
    return ok ? MF_OK : MF_RETRY;
}

double mf_initial_escape_amplitude(const mf_problem *p, const double *U, const double *Ub)
{
    double far = 0.0;
    for (int j = 0; j < p->basis->nnodes; j++) {
        const double *a = U + p->lay.vec_dof[2 * j], *b = Ub + p->lay.vec_dof[2 * j];
        double d2 = 0.0;
        for (int c = 0; c < p->d; c++)
            d2 += (a[c] - b[c]) * (a[c] - b[c]);
        far = fmax(far, sqrt(d2));
    }
    return far / p->L;
}

int mf_initial_soft_escape(struct mf_solver *s, double lf, const double *Ub, double *amp,
                           int *iterations, double *residual, char *why, size_t whylen)
{
    int n = s->p.lay.ndof;
    memcpy(s->U, s->nw->Usave, sizeof(double) * (size_t)n);
    int rc = mf_initial_soft(s, lf, iterations, residual, why, whylen);
    if (rc == MF_OK) {
        *amp = mf_initial_escape_amplitude(&s->p, s->U, Ub);
        return MF_OK;
    }
    memcpy(s->U, Ub, sizeof(double) * (size_t)n);
    return rc == MF_ENOMEM ? MF_ENOMEM : MF_RETRY;
}
