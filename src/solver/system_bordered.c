/* One Newton of the whole system (system_impl.h): every line's unknowns and the free coordinates
 * of the points and bodies corrected together, by a bordered band solve. Each line's band is
 * factored once an iteration; the same LU gives its own correction, its response to its ends'
 * moves and its condensed end stiffness; the border's correction comes from the dense system of
 * the free coordinates; then each line takes its correction plus its response to the move
 * (docs/systems.md "How it is solved"). */
#include "solver/newton.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Linearizes every line at its state: its residual norm, its supports' forces (y->endf), their
 * change with the line's own correction (dreaction), the end stiffness and responses. */
static int linearize_lines(mf_system *y, double lf, double (*dreac)[6], char *why, size_t whylen)
{
    int *status = y->status;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) if (y->nline >= 4)
#endif
    for (int l = 0; l < y->nline; l++) {
        mf_solver *s = y->line[l];
        mf_error err = {0};
        mf_end_linearization lin = {.dU = y->dUdr[l], .dU0 = y->dU0[l]};
        status[l] = mf_solver_linearize_ends(s, lf, &lin, &err);
        y->pred_ok[l] = 0;
        if (status[l] != MF_OK) {
            snprintf(y->why[l], sizeof y->why[l], "line %s: %.200s", y->base->line[l].name,
                     err.message);
            continue;
        }
        memcpy(y->lineK[l], lin.K, sizeof lin.K);
        memcpy(dreac[l], lin.dreaction, sizeof lin.dreaction);
        y->linenorm[l] = lin.norm;
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                y->endf[l][e][c] = -lin.reaction[3 * e + c];
    }
    for (int l = 0; l < y->nline; l++)
        if (status[l] != MF_OK) {
            snprintf(why, whylen, "%s", y->why[l]);
            return status[l] == MF_ENOMEM ? MF_ENOMEM : MF_ENOCONVERGE;
        }
    return MF_OK;
}

int mf_system_bordered(mf_system *y, double lf, mf_system_arc *arc, int *iterations,
                       double *residual_out, char *why, size_t whylen, const char **kind)
{
    if (arc) lf = arc->lf;
    const mf_analysis *an = &y->m->analysis;
    int maxit = an->max_iterations;
    double tol = an->tolerance, tolb = 10.0 * an->tolerance;
    *iterations = 0;
    *kind = "diverged";
    double (*dreac)[6] = y->dreac;
    double (*saved)[2][3] = malloc(sizeof *saved * (size_t)y->nline);
    if (!y->lin_q) y->lin_q = malloc(sizeof(double) * (size_t)(y->nq > 0 ? y->nq : 1));
    if (!saved || !y->lin_q) {
        free(saved);
        return MF_ENOMEM;
    }
    /* The last step's converged linearization is this state's when nothing moved since: the
     * forces applied on the points and bodies are all that changed, and the first correction is
     * the tangent predictor. */
    int reuse = y->lin_valid && !memcmp(y->lin_q, y->q, sizeof(double) * (size_t)y->nq);
    for (int l = 0; reuse && l < y->nline; l++)
        reuse = y->pred_ok[l];
    y->lin_valid = 0;
    double *dq = y->work + (size_t)y->nq * y->nq, *qn = dq + y->nq;
    double best = INFINITY;
    int rc = MF_OK, stalled = 0;
    mf_system_hold_lines(y);
    for (int it = 0;; it++) {
        if (!(it == 0 && reuse)) rc = linearize_lines(y, y->lf, dreac, why, whylen);
        if (rc != MF_OK) break;
        if (it == 0) mf_system_set_scales(y, lf);
        mf_system_residual(y, lf, 1, y->G);
        double nb = mf_system_free_norm(y, y->G), nl = 0.0;
        for (int l = 0; l < y->nline; l++)
            if (!(y->linenorm[l] <= nl)) nl = y->linenorm[l];
        *residual_out = nb;
        if (nl <= tol && nb <= tolb) {
            for (int l = 0; l < y->nline; l++)
                y->pred_ok[l] = 1;
            memcpy(y->lin_q, y->q, sizeof(double) * (size_t)y->nq);
            y->lin_valid = 1;
            break;
        }
        double merit = fmax(nl / tol, nb / tolb);
        if (!isfinite(merit)) {
            snprintf(why, whylen, "a non-finite residual");
            *kind = "non_finite";
            rc = MF_ENOCONVERGE;
            break;
        }
        /* Newton's quadratic convergence, or nothing: a merit that stops falling hands the step
         * to the damped iteration (system_newton.c). */
        stalled = merit < 0.5 * best ? 0 : stalled + 1;
        best = fmin(best, merit);
        if (it >= maxit || stalled >= 3) {
            snprintf(why, whylen,
                     "the system's Newton did not converge in %d iterations (lines' residual "
                     "%.3g, points' and bodies' %.3g)",
                     it, nl, nb);
            rc = MF_ENOCONVERGE;
            break;
        }
        /* The border's equation with the lines' corrections in it: G + dG/dU dU0 + A dq = 0. */
        mf_system_tangent(y, 1, y->A);
        memcpy(saved, y->endf, sizeof *saved * (size_t)y->nline);
        for (int l = 0; l < y->nline; l++)
            for (int e = 0; e < 2; e++)
                for (int c = 0; c < 3; c++)
                    y->endf[l][e][c] -= dreac[l][3 * e + c];
        mf_system_residual(y, lf, 1, y->G);
        memcpy(y->endf, saved, sizeof *saved * (size_t)y->nline);
        for (int k = 0; k < y->nfree; k++)
            dq[k] = -y->G[y->free_index[k]];
        int singular = mf_system_solve_free(y, y->A, dq) != MF_OK;
        if (arc && !singular) {
            /* The load factor's correction: dq = a + dlf b with A b = -dG/dlf, on the
             * hyperplane. */
            double *b = qn; /* scratch until qn is filled below */
            for (int k = 0; k < y->nfree; k++)
                b[k] = -y->applied[y->free_index[k]];
            if (arc->dh) /* a stage of positions: the lines' response to the held ones' motion */
                for (int k = 0; k < y->nfree; k++)
                    for (int j = 0; j < y->nq; j++)
                        b[k] -= y->A[(size_t)y->free_index[k] * y->nq + j] * arc->dh[j];
            singular = mf_system_solve_free(y, y->A, b) != MF_OK;
            double c = arc->n_lf * (lf - arc->lf_p), na = 0.0, nbb = arc->n_lf;
            for (int i = 0; i < y->nq; i++)
                c += arc->n[i] * (y->q[i] - arc->q_p[i]);
            for (int k = 0; k < y->nfree; k++) {
                na += arc->n[y->free_index[k]] * dq[k];
                nbb += arc->n[y->free_index[k]] * b[k];
            }
            double dlf = -(c + na) / nbb;
            if (!singular && isfinite(dlf)) {
                for (int k = 0; k < y->nfree; k++)
                    dq[k] += dlf * b[k];
                lf += dlf;
                arc->lf = lf;
                arc->dlf = dlf;
            } else
                singular = 1;
        }
        if (singular) {
            snprintf(why, whylen,
                     "the system's tangent is singular: nothing holds a free point or body in "
                     "some direction");
            *kind = "singular_tangent";
            rc = MF_ENOCONVERGE;
            break;
        }
        memcpy(qn, y->q, sizeof(double) * (size_t)y->nq);
        for (int k = 0; k < y->nfree; k++)
            qn[y->free_index[k]] += dq[k];
        for (int j = 0; arc && arc->dh && j < y->nq; j++)
            qn[j] += arc->dlf * arc->dh[j]; /* the held coordinates with the stage parameter */
        /* Each line: its own correction and its response to where its ends go. */
        for (int l = 0; l < y->nline; l++) {
            mf_solver *s = y->line[l];
            int n = s->p.lay.ndof;
            double r0[2][3], r1[2][3];
            for (int e = 0; e < 2; e++) {
                mf_system_end_position(y, l, e, r0[e]);
                mf_system_end_position_at(y, qn, l, e, r1[e]);
            }
            for (int i = 0; i < n; i++)
                s->U[i] += y->dU0[l][i];
            for (int e = 0; e < 2; e++)
                for (int c = 0; c < 3; c++) {
                    double dr = r1[e][c] - r0[e][c];
                    if (dr == 0.0) continue;
                    const double *v = y->dUdr[l] + (size_t)(3 * e + c) * n;
                    for (int i = 0; i < n; i++)
                        s->U[i] += dr * v[i];
                }
        }
        memcpy(y->q, qn, sizeof(double) * (size_t)y->nq);
        mf_system_hold_lines(y);
        *iterations = it + 1;
    }
    free(saved);
    return rc;
}
