/* The Newton workspace's state in two doubles (newton.h, docs/reliability.md "The balance's
 * rounding floor"): the low part's vectors, which state it belongs to, and the line search's
 * trial by an error-free sum. */
#include "solver/newton.h"

#include <stdlib.h>
#include <string.h>

void mf_newton_low_free(mf_newton *w)
{
    free(w->Ulo);
    free(w->Uhi);
    free(w->Utlo);
    w->Ulo = w->Uhi = w->Utlo = NULL;
    w->lo_on = w->lo_use = w->lo_cap = 0;
}

/* The low part's vectors, for a rod (EI > 0) only: a cable's equations, of second order, amplify
 * the rounding of its positions by n, not n^3, and balance to 1e-9 without it (newton.h). */
int mf_newton_low_set(mf_newton *w, const mf_problem *p, int n)
{
    w->lo_on = 0; /* another problem: its state's low part is gone */
    w->lo_use = p->EI > 0.0;
    if (!w->lo_use || n <= w->lo_cap) return MF_OK;
    mf_newton_low_free(w);
    size_t bytes = sizeof(double) * (size_t)n;
    w->Ulo = malloc(bytes);
    w->Uhi = malloc(bytes);
    w->Utlo = malloc(bytes);
    if (!w->Ulo || !w->Uhi || !w->Utlo) {
        mf_newton_low_free(w);
        return MF_ENOMEM;
    }
    w->lo_use = 1;
    w->lo_cap = n;
    return MF_OK;
}

/* The low part of state U: w->Ulo if it is of this very state, else NULL (U alone). */
const double *mf_newton_low_part(const mf_newton *w, const double *U)
{
    if (!w->lo_on) return NULL;
    return U == w->Uhi || !memcmp(U, w->Uhi, sizeof(double) * (size_t)w->n) ? w->Ulo : NULL;
}

/* (hi, lo_out) = a + b + lo by Knuth's two-sum, the sum's rounding error added to the low part,
 * the pair renormalized (|lo_out| at most half an ulp of hi). */
static void add_pair(double a, double b, double lo, double *hi_out, double *lo_out)
{
    double sum = a + b, bv = sum - a;
    double err = (a - (sum - bv)) + (b - bv), low = lo + err;
    double hi = sum + low;
    *hi_out = hi;
    *lo_out = low - (hi - sum);
}

/* The line search's trial state (w->Ut, w->Utlo) = (U, lo) + alpha dU, lo NULL as zero: each
 * unknown's sum by Knuth's two-sum, its rounding error added to the low part, the pair then
 * renormalized (|Utlo| at most half an ulp of Ut). Iterative refinement: the tangent is that of
 * U, the residual that of U + lo, so the last iterations resolve the equilibrium below the
 * rounding of the stored unknowns. */
void mf_newton_trial(mf_newton *w, const double *U, const double *lo, double alpha)
{
    if (!w->lo_use || !w->Utlo) { /* a cable's, or no low part's vectors */
        for (int i = 0; i < w->n; i++)
            w->Ut[i] = U[i] + alpha * w->dU[i];
        return;
    }
    for (int i = 0; i < w->n; i++)
        add_pair(U[i], alpha * w->dU[i], lo ? lo[i] : 0.0, &w->Ut[i], &w->Utlo[i]);
}

/* (U, lo) += d in place, by the same error-free sum: for an iteration that corrects the state
 * itself (a system's bordered Newton, system_bordered.c). U's low part is w->Ulo if it is of U,
 * else zero; afterwards U is the state w->Ulo belongs to. n: U's unknowns (w's, else a plain
 * sum). */
void mf_newton_low_add(mf_newton *w, double *U, const double *d, int n)
{
    if (!w->lo_use || n != w->n || !w->Ulo || !w->Uhi) {
        for (int i = 0; i < n; i++)
            U[i] += d[i];
        return;
    }
    const double *lo = mf_newton_low_part(w, U);
    for (int i = 0; i < n; i++)
        add_pair(U[i], d[i], lo ? lo[i] : 0.0, &U[i], &w->Ulo[i]);
    memcpy(w->Uhi, U, sizeof(double) * (size_t)w->n);
    w->lo_on = 1;
    w->balance_n = 0; /* a balance cached for U was of its old low part */
}

/* U's low part into lo (n values), zeros when w holds none of U: 1 when it had one. For a caller
 * that puts the problem in force again under a state (arc length's mf_arc_apply: a stage's
 * mf_newton_set forgets the low part) and the state back with mf_newton_low_put. */
int mf_newton_low_get(const mf_newton *w, const double *U, double *lo, int n)
{
    const double *part = n == w->n ? mf_newton_low_part(w, U) : NULL;
    for (int i = 0; i < n; i++)
        lo[i] = part ? part[i] : 0.0;
    return part != NULL;
}

/* lo made U's low part: (U, lo) the state in two doubles, as an iteration left it. Nothing for a
 * problem without one (a cable) or of another size. */
void mf_newton_low_put(mf_newton *w, const double *U, const double *lo, int n)
{
    if (!w->lo_use || n != w->n || !w->Ulo || !w->Uhi) return;
    size_t bytes = sizeof(double) * (size_t)n;
    if (w->lo_on && !memcmp(w->Uhi, U, bytes) && !memcmp(w->Ulo, lo, bytes)) return; /* held */
    memcpy(w->Ulo, lo, bytes);
    memcpy(w->Uhi, U, bytes);
    w->lo_on = 1;
    w->balance_n = 0; /* a balance cached for U was of another low part */
}
