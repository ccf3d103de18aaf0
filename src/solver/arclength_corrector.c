/* The arc-length corrector and the path's tangent (arclength_impl.h; the stepper is
 * arclength.c). A point solves
 *     R(U, τ) = 0,    g(U, τ) = <t, U - U0> + t_τ (τ - τ0) - Δs = 0,
 * by Newton on the augmented system, bordered: with K = ∂R/∂U (the banded tangent, factored once
 * per iteration) and q = ∂R/∂τ (a central difference of residuals at τ ± h), K a = -R and
 * K b = -q give δτ = -(g + <t, a>) / (<t, b> + t_τ) and δU = a + δτ b (docs/formulation.md "The
 * augmented system"). The tangent at a point is (b, 1) normalized, oriented to go on the way the
 * path came. */
#include "solver/arclength_impl.h"
#include "solver/newton.h"
#include "solver/path.h"
#include "physics/hessian.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ARC_DTAU 1e-5        /* the central difference's half step in τ */
#define ARC_FLOOR_RESIDUAL 1e-6 /* as Newton's: a stalled correction at rounding level */
#define ARC_FLOOR_STEP 1e-9
#define ARC_BALANCE_EXTRA 3 /* as Newton's: iterations a converged, unbalanced point may take */

/* The problem of path pa at tau put in force with the state U. In a stage that changes
 * rod.length, mf_path_apply rebuilds the node set at the new length and carries s->U over to it
 * (a fresh allocation: a pointer to the old s->U dies); the path's unknowns are the nodal values
 * node by node (the same count, every node moving continuously with the length: the nodes of
 * mf_arc_possible's lines), so the state is put back as given. U may be s->U. */
int mf_arc_apply(mf_solver *s, const mf_path *pa, mf_arc *a, double tau, const double *U,
                 double *lf, mf_error *err)
{
    size_t bytes = sizeof(double) * (size_t)a->n;
    /* The state's low part too: a stage's mf_path_apply sets the Newton workspace afresh, which
     * forgets it. */
    int low = mf_newton_low_get(s->nw, U, a->keep_lo, a->n);
    if (U == s->U) {
        memcpy(a->keep, U, bytes);
        U = a->keep;
    }
    int rc = mf_path_apply(s, pa, tau, lf, err);
    if (rc == MF_OK && s->p.lay.ndof != a->n)
        rc = mf_error_set(err, MF_EINTERNAL, "the unknowns changed in number");
    if (rc == MF_OK) memmove(s->U, U, bytes);
    if (rc == MF_OK && low) mf_newton_low_put(s->nw, s->U, a->keep_lo, a->n);
    return rc;
}

static double dot(const mf_arc *a, const double *x, const double *y)
{
    double v = 0.0;
    for (int i = 0; i < a->n; i++)
        v += a->w[i] * x[i] * y[i];
    return v;
}

/* The gauge of the rotation about the chord at U (mf_newton_gauge), or under a near symmetry its
 * gauge (mf_chord_near_gauge: the turn all but free, docs/stability.md "A near symmetry"): 1 for
 * the near one, whose row then carries the loads' torque at the held angle; else 0. */
static int arc_gauge(mf_newton *w, const mf_problem *p, const double *U)
{
    if (mf_newton_gauge(w, p, U)) return 0;
    int k = mf_chord_near_gauge(p, U);
    w->gauge_on = k >= 0;
    w->gauge = k >= 0 ? k : 0;
    return w->gauge_on;
}

/* The scaled residual's norm, without the gauge's row when near. */
static double gauged_norm(const mf_newton *w, int near)
{
    if (!near) return w->norm;
    double m = 0.0;
    for (int i = 0; i < w->n; i++) {
        double v = i == w->gauge ? 0.0 : fabs(w->R[i] * w->rowscale[i]);
        if (!(v <= m)) m = v;
    }
    return m;
}

/* q = ∂R/∂τ at state U into q (central difference; the residuals are those of the end
 * conditions too, so moving held targets count), the problem left at tau with *lf and s->U = U.
 * In a stage that changes rod.length the difference is taken at the same nodal values on the
 * node sets of tau ± h: what the stage does to the equations of the path's unknowns (arc_apply).
 * U may be s->U. */
static int dR_dtau(mf_solver *s, const mf_path *pa, mf_arc *a, const double *U, double tau,
                   double *q, double *lf, mf_error *err)
{
    int n = s->p.lay.ndof;
    double h = ARC_DTAU, l;
    if (U == s->U) {
        memcpy(a->keep, U, sizeof(double) * (size_t)n);
        U = a->keep;
    }
    int rc = mf_arc_apply(s, pa, a, tau + h, U, &l, err);
    if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, l, NULL);
    if (rc != MF_OK) return rc;
    memcpy(q, s->nw->R, sizeof(double) * (size_t)n);
    rc = mf_arc_apply(s, pa, a, tau - h, U, &l, err);
    if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, l, NULL);
    if (rc != MF_OK) return rc;
    for (int i = 0; i < n; i++)
        q[i] = (q[i] - s->nw->R[i]) / (2.0 * h);
    return mf_arc_apply(s, pa, a, tau, U, lf, err);
}

/* The unit tangent (tn, *tn_tau) at s->U, tau (the problem in force there), with t_τ >= 0. */
static int tangent(mf_solver *s, const mf_path *pa, mf_arc *a, double tau, double *tn,
                   double *tn_tau, mf_error *err)
{
    double lf, rcond;
    int rc = dR_dtau(s, pa, a, s->U, tau, a->rb, &lf, err);
    if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, lf, &s->nw->J);
    /* A buckled shape that may turn about its chord (or nearly): the tangent keeps its gauge
     * unknown. */
    arc_gauge(s->nw, &s->p, s->U);
    if (rc == MF_OK) mf_newton_gauge_tangent(s->nw, &s->nw->J);
    if (rc == MF_OK) rc = mf_band_factor(&s->nw->J, &rcond);
    if (rc != MF_OK) return rc == MF_ENOMEM ? rc : MF_RETRY;
    for (int i = 0; i < a->n; i++)
        tn[i] = -a->rb[i];
    mf_newton_gauge_rhs(s->nw, tn, 1, a->n);
    mf_band_solve(&s->nw->J, tn);
    double norm = sqrt(dot(a, tn, tn) + 1.0);
    if (!isfinite(norm)) return MF_RETRY;
    for (int i = 0; i < a->n; i++)
        tn[i] /= norm;
    *tn_tau = 1.0 / norm;
    return MF_OK;
}

/* The corrector from the last point along the tangent (t, t_tau) for the arc length sigma:
 * s->U and *tau get the point, the problem in force there and the Newton workspace's last
 * evaluation at it. MF_OK; MF_RETRY (did not converge: why set) or another negative code. */
int mf_arc_correct(mf_solver *s, const mf_path *pa, mf_arc *a, const double *t, double t_tau,
                   double sigma, double *tau, double *lf, int *iterations, double *resid,
                   char *why, size_t whylen, mf_error *err)
{
    mf_newton *w = s->nw;
    int n = a->n, maxit = s->m->analysis.max_iterations;
    double tol = s->m->analysis.tolerance, last = INFINITY;
    int extra = 0; /* iterations past a converged residual whose state did not balance */
    for (int i = 0; i < n; i++)
        s->U[i] = a->U0[i] + sigma * t[i];
    double ta = a->tau0 + sigma * t_tau;
    *iterations = 0;
    /* The gauge of the rotation about the chord, from the predictor, held through the corrector
     * (the tangent t has no component on it either). Under a near symmetry its row carries the
     * loads' torque at the held angle: converged on the other rows, the point is then settled
     * at its τ by Newton, which turns the shape to the loads' plane (mf_solver_newton). */
    int near = arc_gauge(w, &s->p, s->U);
    for (int it = 0;; it++) {
        int rc = mf_arc_apply(s, pa, a, ta, s->U, lf, err);
        if (rc == MF_OK) rc = mf_newton_evaluate(w, &s->p, s->U, *lf, &w->J);
        if (rc == MF_ENOMEM || rc == MF_EINTERNAL) return rc;
        if (rc != MF_OK) {
            snprintf(why, whylen, "non-finite residual or an invalid state at stage parameter %g",
                     ta);
            s->failure.kind = "non_finite";
            return MF_RETRY;
        }
        *resid = w->norm;
        *tau = ta;
        /* The predictor meets the constraint exactly (the tangent is a unit vector). */
        double norm = gauged_norm(w, near);
        if (near && (norm <= tol || (norm <= ARC_FLOOR_RESIDUAL && last <= ARC_FLOOR_STEP))) {
            int more = 0;
            rc = mf_solver_newton(s, *lf, &more, resid, why, whylen);
            *iterations += more;
            return rc == MF_ENOMEM ? rc : rc == MF_OK ? MF_OK : MF_RETRY;
        }
        int met = norm <= tol, stalled = norm <= ARC_FLOOR_RESIDUAL && last <= ARC_FLOOR_STEP;
        if (met || stalled) {
            int b = mf_newton_balanced(s, *lf, met);
            if (b > 0) return MF_OK;
            if (b < 0) {
                snprintf(why, whylen, "non-finite balance at stage parameter %g", ta);
                s->failure.kind = "non_finite";
                return MF_RETRY;
            }
            if (!met || extra++ >= ARC_BALANCE_EXTRA) {
                snprintf(why, whylen,
                         "the arc-length corrector's residual reached %.3g but the rod's forces "
                         "balance only to %.3g of the load scale (moments %.3g; required %g) on "
                         "%d nodes",
                         norm, w->balance, w->balance_moment, mf_newton_balance_tolerance(s),
                         s->p.basis->nnodes);
                s->failure.kind = "precision_floor";
                return MF_RETRY;
            }
        }
        if (it >= maxit) {
            snprintf(why, whylen,
                     "the arc-length corrector did not converge in %d iterations (residual %.3g)",
                     maxit, w->norm);
            s->failure.kind = "diverged";
            return MF_RETRY;
        }
        memcpy(a->ra, w->R, sizeof(double) * (size_t)n);
        rc = dR_dtau(s, pa, a, s->U, ta, a->rb, lf, err);
        double rcond;
        if (rc == MF_OK) mf_newton_gauge_tangent(w, &w->J);
        if (rc == MF_OK) rc = mf_band_factor(&w->J, &rcond);
        if (rc == MF_ENOMEM) return rc;
        if (rc != MF_OK) {
            snprintf(why, whylen, "singular augmented system at stage parameter %g", ta);
            s->failure.kind = "singular_tangent";
            return MF_RETRY;
        }
        for (int i = 0; i < n; i++) {
            a->ra[i] = -a->ra[i];
            a->rb[i] = -a->rb[i];
        }
        mf_newton_gauge_rhs(w, a->ra, 2, n);
        mf_band_solve_many(&w->J, 2, a->ra, n); /* a->rb = a->ra + n: both at once */
        double g = -sigma + t_tau * (ta - a->tau0);
        for (int i = 0; i < n; i++)
            g += a->w[i] * t[i] * (s->U[i] - a->U0[i]);
        double den = dot(a, t, a->rb) + t_tau, dtau = -(g + dot(a, t, a->ra)) / den;
        last = fabs(dtau);
        for (int i = 0; i < n; i++) {
            w->dU[i] = a->ra[i] + dtau * a->rb[i];
            double v = fabs(w->dU[i] * w->colscale[i]);
            if (!(v <= last)) last = v;
        }
        /* The state in two doubles (newton.h), as load control's iteration keeps it: the
         * correction added by an error-free sum, the residual then evaluated at U + its low
         * part, the tangent at U, so that the point resolves the equilibrium below the rounding
         * of U (τ, one number whose rounding the rows do not amplify, needs none). */
        mf_newton_low_add(w, s->U, w->dU, n);
        ta += dtau;
        *iterations = it + 1;
        if (!isfinite(last) || last > 1.0) {
            /* A correction larger than the rod (or τ's whole range): the predictor left the
             * path's reach. */
            snprintf(why, whylen,
                     "the arc-length corrector left the path (correction %.3g at iteration %d)",
                     last, it + 1);
            s->failure.kind = "diverged";
            return MF_RETRY;
        }
        if (s->progress) s->progress(s->progress_ctx, -1, -1, 0, it + 1, w->norm, 0);
    }
}

/* The tangent at the point just accepted (s->U, tau), oriented along a->t, into a->tn. */
int mf_arc_tangent(mf_solver *s, const mf_path *pa, mf_arc *a, double tau, double *tn_tau,
                   mf_error *err)
{
    int rc = tangent(s, pa, a, tau, a->tn, tn_tau, err);
    if (rc != MF_OK) return rc;
    if (dot(a, a->tn, a->t) + *tn_tau * a->t_tau < 0.0) {
        for (int i = 0; i < a->n; i++)
            a->tn[i] = -a->tn[i];
        *tn_tau = -*tn_tau;
    }
    return MF_OK;
}
