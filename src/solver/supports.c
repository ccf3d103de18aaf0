/* The stiffness of a rod's two end supports at a converged state, by static condensation of its
 * tangent (system.h): how the supports' forces change when they move and the rod re-balances.
 * A system's outer Newton and its reported stiffness matrices are made of these. */
#include "solver/newton.h"
#include "solver/system.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int mf_solver_end_stiffness(mf_solver *s, double K[36], double *dU, mf_error *err)
{
    mf_problem *p = &s->p;
    mf_newton *w = s->nw;
    int n = p->lay.ndof, d = p->d;
    memset(K, 0, 36 * sizeof(double));
    if (dU) memset(dU, 0, sizeof(double) * 6 * (size_t)n);
    /* The rows of the held components before the end conditions replace them: the reaction is
     * what these rows hold at equilibrium, so their derivative is the reaction's. */
    int row[6] = {0}, held[6] = {0}, nrow = 0;
    for (int e = 0; e < 2; e++) {
        const mf_end_bc *b = &p->end[e];
        for (int c = 0; c < d; c++) {
            held[3 * e + p->axis[c]] = (b->fixed >> c) & 1u;
            row[3 * e + p->axis[c]] = p->lay.vec_dof[2 * b->node] + c;
        }
        if (d == 2) held[3 * e + 1] = 0;
    }
    int rc = mf_assemble(p, s->U, 1.0, w->Ut2, &w->J);
    if (rc != MF_OK) return mf_error_set(err, MF_ENOCONVERGE, "the line's tangent is not finite");
    int width = w->J.kl + w->J.ku + 1;
    double *saved = malloc(sizeof(double) * (size_t)(6 * width + n));
    if (!saved) return mf_error_set(err, MF_ENOMEM, "out of memory");
    double *b = saved + 6 * width;
    for (int i = 0; i < 6; i++) {
        if (!held[i]) continue;
        for (int k = 0; k < width; k++) {
            int col = row[i] - w->J.kl + k;
            saved[i * width + k] = col >= 0 && col < n ? *mf_band_at(&w->J, row[i], col) : 0.0;
        }
        nrow++;
    }
    mf_apply_ends(p, s->U, w->Ut2, &w->J, NULL);
    double rcond = 0.0;
    if (nrow > 0 && mf_band_factor(&w->J, &rcond) != MF_OK) {
        free(saved);
        return mf_error_set(err, MF_ESINGULAR,
                            "the line's tangent is singular at its equilibrium: its end "
                            "stiffness is not defined");
    }
    for (int j = 0; j < 6; j++) {
        if (!held[j]) continue;
        /* A unit move of held component j: the end condition's row says dU_j = 1. */
        memset(b, 0, sizeof(double) * (size_t)n);
        b[row[j]] = 1.0;
        if (mf_band_solve(&w->J, b) != MF_OK) {
            free(saved);
            return mf_error_set(err, MF_EINTERNAL, "band solve failed");
        }
        if (dU) memcpy(dU + (size_t)j * n, b, sizeof(double) * (size_t)n);
        for (int i = 0; i < 6; i++) {
            if (!held[i]) continue;
            double v = 0.0;
            for (int k = 0; k < width; k++) {
                int col = row[i] - w->J.kl + k;
                if (col >= 0 && col < n) v += saved[i * width + k] * b[col];
            }
            K[6 * i + j] = v;
        }
    }
    free(saved);
    return MF_OK;
}
