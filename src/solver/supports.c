/* A rod's two end supports as a system sees them (system.h): its tangent at the state, condensed
 * on the supports' held components by band solves with the LU of its Newton. What comes out is
 * the supports' stiffness, the state's response to their moves and, away from equilibrium, the
 * rod's own Newton correction with the change it makes in the supports' forces. */
#include "solver/newton.h"
#include "solver/system.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int mf_solver_linearize_ends(mf_solver *s, double lf, mf_end_linearization *out, mf_error *err)
{
    mf_problem *p = &s->p;
    mf_newton *w = s->nw;
    int n = p->lay.ndof, d = p->d;
    memset(out->K, 0, sizeof out->K);
    memset(out->dreaction, 0, sizeof out->dreaction);
    if (out->dU) memset(out->dU, 0, sizeof(double) * 6 * (size_t)n);
    /* The rows of the held components before the end conditions replace them: the reaction is
     * what these rows hold, so their derivative is the reaction's. */
    int row[6] = {0}, held[6] = {0};
    for (int e = 0; e < 2; e++) {
        const mf_end_bc *b = &p->end[e];
        for (int c = 0; c < d; c++) {
            held[3 * e + p->axis[c]] = (b->fixed & (1u << c)) != 0;
            row[3 * e + p->axis[c]] = p->lay.vec_dof[2 * b->node] + c;
        }
    }
    w->lf = lf;
    const double *lo = mf_newton_low_part(w, s->U); /* the residual at U + lo (newton.h) */
    if (mf_assemble_lo(p, s->U, lo, lf, w->R, &w->J) != MF_OK)
        return mf_error_set(err, MF_ENOCONVERGE, "the line's residual is not finite");
    int width = w->J.kl + w->J.ku + 1;
    /* The held rows (6 x width), then one column a held component and the own correction. */
    double *saved = mf_newton_scratch(w, (size_t)6 * width + (size_t)7 * n);
    if (!saved) return mf_error_set(err, MF_ENOMEM, "out of memory");
    double *cols = saved + 6 * width;
    for (int i = 0; i < 6; i++)
        for (int k = 0; held[i] && k < width; k++) {
            int col = row[i] - w->J.kl + k;
            saved[i * width + k] = col >= 0 && col < n ? *mf_band_at(&w->J, row[i], col) : 0.0;
        }
    if (out->rows) {
        memset(out->rows, 0, sizeof(double) * 6 * (size_t)n);
        for (int i = 0; i < 6; i++)
            for (int k = 0; held[i] && k < width; k++) {
                int col = row[i] - w->J.kl + k;
                if (col >= 0 && col < n) out->rows[(size_t)i * n + col] = saved[i * width + k];
            }
    }
    mf_apply_ends_lo(p, s->U, lo, w->R, &w->J, w->reaction);
    w->norm = mf_newton_residual_norm(w, w->R);
    out->norm = w->norm;
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            out->reaction[3 * e + c] = 0.0;
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < d; c++)
            out->reaction[3 * e + p->axis[c]] = w->reaction[e][c];
    if (mf_band_factor(&w->J, NULL) != MF_OK)
        return mf_error_set(err, MF_ESINGULAR,
                            "the line's tangent is singular: its end stiffness is not defined");
    /* The rows' change for a change dU of the state. */
#define ROWS_TIMES(i, v, out_)                                                                     \
    do {                                                                                           \
        double acc_ = 0.0;                                                                         \
        for (int k_ = 0; k_ < width; k_++) {                                                       \
            int col_ = row[i] - w->J.kl + k_;                                                      \
            if (col_ >= 0 && col_ < n) acc_ += saved[(i) * width + k_] * (v)[col_];                \
        }                                                                                          \
        (out_) = acc_;                                                                             \
    } while (0)
    /* One solve for every right-hand side: a unit move of each held component j (the end
     * condition's row says dU_j = 1), then the own correction -J^-1 R. */
    int nrhs = 0, which[7];
    for (int j = 0; j < 6; j++)
        if (held[j]) {
            double *v = cols + (size_t)nrhs * n;
            memset(v, 0, sizeof(double) * (size_t)n);
            v[row[j]] = 1.0;
            which[nrhs++] = j;
        }
    if (out->dU0) {
        double *v = cols + (size_t)nrhs * n;
        for (int i = 0; i < n; i++)
            v[i] = -w->R[i];
        which[nrhs++] = -1;
    }
    int rc = nrhs > 0 ? mf_band_solve_many(&w->J, nrhs, cols, n) : MF_OK;
    for (int k = 0; k < nrhs && rc == MF_OK; k++) {
        const double *v = cols + (size_t)k * n;
        int j = which[k];
        if (j < 0) {
            memcpy(out->dU0, v, sizeof(double) * (size_t)n);
            for (int i = 0; i < 6; i++)
                if (held[i]) ROWS_TIMES(i, v, out->dreaction[i]);
            continue;
        }
        if (out->dU) memcpy(out->dU + (size_t)j * n, v, sizeof(double) * (size_t)n);
        for (int i = 0; i < 6; i++)
            if (held[i]) ROWS_TIMES(i, v, out->K[6 * i + j]);
    }
#undef ROWS_TIMES
    return rc == MF_OK ? MF_OK : mf_error_set(err, MF_EINTERNAL, "band solve failed");
}
