/* Branch switching (docs/stability.md "Path following on the stable branch"): the stability of
 * a state on the path, the kind of a crossing (bifurcation or limit point), the switch along the
 * critical mode, and the crossing whose stable end is itself the critical state (a recorded step
 * exactly at the critical load, from which Newton cannot start). Used by path.c (load control)
 * and arclength.c. */
#include "solver/path.h"
#include "solver/newton.h"
#include "solver/record.h"
#include "physics/chord.h"
#include "physics/hessian.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BIFURCATION_RATIO 1e-3 /* |φ·∂R/∂τ| / (max|φ| Σ|∂R/∂τ|) below it: a bifurcation */
#define SWITCH_AMPLITUDE 1e-3 /* the first perturbation along the critical mode, times L; */
#define SWITCH_TRIES 10       /* doubled this many times (both signs) until a stable state */

/* The stability of s->U (path.h). */
int mf_path_stability(mf_solver *s, mf_stability *st, int *full)
{
    *full = 0;
    if (mf_record_taut(&s->p, s->U)) {
        st->stable = 1;
        st->lowest = NAN;
        return 1;
    }
    if (mf_stability_check(&s->p, s->U, st) != MF_OK) return -1;
    *full = 1;
    return st->stable;
}

/* The kind of a crossing (path.h): at a simple bifurcation the critical mode does no work with
 * the change of the loads along the path (φ·∂R/∂τ = 0: the load has no component on the
 * buckling mode), at a limit point it does (the path turns in the load). */
int mf_path_crossing_kind(mf_solver *s, const mf_path *pa, double tau_a, double tau_b,
                          const double *phi, double *work)
{
    int n = s->p.lay.ndof;
    double lf, lf_a = tau_a, lf_b = tau_b;
    mf_error ignore;
    if (pa->stage == 0 && !pa->warm) {
        if (mf_newton_evaluate(s->nw, &s->p, s->U, lf_b, NULL) != MF_OK) return MF_CRITICAL_NONE;
        memcpy(work, s->nw->R, sizeof(double) * (size_t)n);
        if (mf_newton_evaluate(s->nw, &s->p, s->U, lf_a, NULL) != MF_OK) return MF_CRITICAL_NONE;
    } else {
        /* At the same unknowns on both models: a change of length remaps the state, which is
         * put back after each (work + n holds it). */
        double *U = work + n;
        memcpy(U, s->U, sizeof(double) * (size_t)n);
        if (mf_newton_evaluate(s->nw, &s->p, s->U, 1.0, NULL) != MF_OK) return MF_CRITICAL_NONE;
        memcpy(work, s->nw->R, sizeof(double) * (size_t)n);
        int rc = mf_path_apply(s, pa, tau_a, &lf, &ignore);
        memcpy(s->U, U, sizeof(double) * (size_t)n);
        if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, 1.0, NULL);
        int rb = mf_path_apply(s, pa, tau_b, &lf, &ignore);
        memcpy(s->U, U, sizeof(double) * (size_t)n);
        if (rb != MF_OK || rc != MF_OK) return MF_CRITICAL_NONE;
    }
    /* The work of the mode (max |φ| = 1 over the positions) against the whole load change,
     * Σ|q_i|: the same measure at any node count. */
    double dot = 0.0, total = 0.0;
    for (int i = 0; i < n; i++) {
        double q = s->nw->R[i] - work[i];
        dot += phi[i] * q;
        total += fabs(q);
    }
    return fabs(dot) <= BIFURCATION_RATIO * total ? MF_CRITICAL_BIFURCATION
                                                  : MF_CRITICAL_LIMIT_POINT;
}

/* Branch switching at a bifurcation (path.h). */
int mf_path_switch_branch(mf_solver *s, double lf, const double *Ub, const double *phi,
                          mf_stability *st, int *full, double *amp, int *iterations, double *resid,
                          char *why, size_t whylen)
{
    int n = s->p.lay.ndof;
    for (int k = 0; k < SWITCH_TRIES; k++) {
        for (int sign = 1; sign >= -1; sign -= 2) {
            double a = sign * SWITCH_AMPLITUDE * s->p.L * (double)(1 << k);
            for (int i = 0; i < n; i++)
                s->U[i] = Ub[i] + a * phi[i];
            int it = 0;
            int rc = mf_solver_newton(s, lf, &it, resid, why, whylen);
            *iterations += it;
            if (rc == MF_OK && mf_path_stability(s, st, full) == 1) {
                if (amp) *amp = a / s->p.L;
                return MF_OK;
            }
        }
    }
    memcpy(s->U, Ub, sizeof(double) * (size_t)n);
    return MF_RETRY;
}

/* A crossing at its stable end (path.h). */
int mf_path_cross_neutral(mf_solver *s, const mf_path *pa, double tau_a, double tau, double lf,
                          const double *Ua, mf_critical *crit, mf_stability *st, int *full,
                          int *iterations, double *resid, char *why, size_t whylen)
{
    int n = s->p.lay.ndof, rc = MF_RETRY;
    double *buf = malloc(sizeof(double) * 4 * (size_t)(n > 0 ? n : 1));
    if (!buf) return MF_ENOMEM;
    double *phi = buf, *Ub = buf + n, *work = buf + 2 * n;
    memcpy(Ub, Ua, sizeof(double) * (size_t)n);
    memcpy(s->U, Ua, sizeof(double) * (size_t)n);
    mf_stability mode;
    int got = mf_stability_mode(&s->p, Ua, &mode, phi);
    if (got == MF_ENOMEM) rc = MF_ENOMEM;
    if (got == MF_OK &&
        mf_path_crossing_kind(s, pa, tau_a, tau, phi, work) == MF_CRITICAL_BIFURCATION) {
        mf_chord_align_mode(&s->p, Ub, phi);
        if (mf_path_switch_branch(s, lf, Ub, phi, st, full, NULL, iterations, resid, why, whylen) ==
            MF_OK) {
            crit->kind = MF_CRITICAL_BIFURCATION;
            crit->tau = tau_a;
            crit->load_factor = pa->stage == 0 && !pa->warm ? tau_a : 1.0;
            crit->switched = 1;
            rc = MF_OK;
        }
    }
    if (rc != MF_OK) memcpy(s->U, Ua, sizeof(double) * (size_t)n);
    free(buf);
    return rc;
}
