/* The stability test of a converged equilibrium (stability.h). The rod's potential energy is
 *   Π = ∫ ½ EI r''·r'' + W(ν) ds + seabed penalty - work of dead loads,   ν = |r'|,
 * whose internal force is λ r' with λ = W'(ν)/ν, so its second variation is
 *   δ²Π = ∫ EI δr''·δr'' + λ δr'·δr' + ν (dλ/dν) (t·δr')² + k_contact δz² ds,   t = r'/ν,
 * and ν² = g(λ) gives ν dλ/dν = 2ν²/g'(λ) (an inextensible rod: a penalty for t·δr' = 0).
 * Assembled on the trial functions at the table's quadrature points (each point of [0, L] once),
 * scaled to a unit diagonal, shifted by SHIFT (rounding of neutral modes is not instability) and
 * factored by banded Cholesky (dpbtrf); the smallest eigenvalue comes from inverse iteration. */
#include "solver/stability.h"
#include "physics/assemble.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SHIFT 1e-9     /* eigenvalues above -SHIFT (unit diagonal) count as not negative */
#define PENALTY 1e6    /* constraint stiffness relative to the largest physical one nearby */
#define INVERSE_ITS 12 /* inverse iterations for the smallest eigenvalue */

typedef struct {
    int n, kd, ld;
    double *ab; /* upper band, column-major: A(i, j), i <= j, at ab[kd + i - j + j * ld] */
} sym_band;

static double *at(sym_band *A, int i, int j)
{
    if (i > j) {
        int t = i;
        i = j;
        j = t;
    }
    return &A->ab[(size_t)(A->kd + i - j) + (size_t)j * (size_t)A->ld];
}

/* Half-bandwidth of the trial-trial coupling. */
static int bandwidth(const mf_problem *p)
{
    const mf_table *t = &p->table;
    int kd = p->d - 1;
    for (int iq = 0; iq < t->nq; iq++) {
        const mf_qpoint *q = &t->q[iq];
        const int *slot = t->trial_slot + q->trial;
        int lo = p->lay.ndof, hi = 0;
        for (int j = 0; j < q->ntrial; j++) {
            int dof = p->lay.vec_dof[slot[j]];
            if (dof < lo) lo = dof;
            if (dof > hi) hi = dof;
        }
        if (q->ntrial && hi - lo + p->d - 1 > kd) kd = hi - lo + p->d - 1;
    }
    return kd;
}

/* Adds the energy density's Hessian at every quadrature point. Returns MF_OK or MF_RETRY. */
static int assemble_hessian(const mf_problem *p, const double *U, sym_band *A)
{
    const mf_table *t = &p->table;
    int d = p->d, zc = d - 1;
    double h = p->L / (double)(p->basis->nnodes - 1);
    /* The inextensible rod's penalty: far above its bending and tension stiffness. */
    double scale = p->EI / (h * h);
    for (int k = 0; k < p->basis->nscal; k++)
        scale = fmax(scale, fabs(U[p->lay.scal_dof[k]]));
    double penalty = PENALTY * (scale > 0 ? scale : 1.0);
    for (int iq = 0; iq < t->nq; iq++) {
        const mf_qpoint *q = &t->q[iq];
        const int *slot = t->trial_slot + q->trial;
        double(*tr)[3] = t->trial + q->trial;
        double r[3] = {0, 0, 0}, r1[3] = {0, 0, 0}, lam = 0.0, ref[3] = {0, 0, 0};
        for (int j = 0; j < q->ntrial; j++)
            if (slot[j] % 2 == 0) {
                memcpy(ref, U + p->lay.vec_dof[slot[j]], sizeof(double) * (size_t)d);
                break;
            }
        for (int j = 0; j < q->ntrial; j++) {
            const double *u = U + p->lay.vec_dof[slot[j]];
            int value = slot[j] % 2 == 0;
            for (int c = 0; c < d; c++) {
                double x = value ? u[c] - ref[c] : u[c];
                r[c] += tr[j][0] * x;
                r1[c] += tr[j][1] * x;
            }
        }
        for (int k = 0; k < q->nlam; k++)
            lam += t->lam[q->lam + k] * U[p->lay.scal_dof[t->lam_slot[q->lam + k]]];
        double g, dg, nu2 = 0.0;
        if (mf_stretch_law(p->law, p->EA, lam, &g, &dg) != MF_OK) return MF_RETRY;
        for (int c = 0; c < d; c++)
            nu2 += r1[c] * r1[c];
        double nu = sqrt(nu2), tv[3] = {0, 0, 0};
        if (!(nu > 0)) return MF_RETRY;
        for (int c = 0; c < d; c++)
            tv[c] = r1[c] / nu;
        double stretch = dg > 0 ? 2.0 * nu2 / dg : penalty;
        double contact;
        mf_seabed_reaction(p, r[zc] + ref[zc], &contact);
        double w = q->w;
        for (int a = 0; a < q->ntrial; a++) {
            int ra = p->lay.vec_dof[slot[a]];
            for (int b = 0; b < q->ntrial; b++) {
                int cb = p->lay.vec_dof[slot[b]];
                double bend = w * p->EI * tr[a][2] * tr[b][2];
                double ten = w * tr[a][1] * tr[b][1];
                for (int c = 0; c < d; c++)
                    for (int e = 0; e < d; e++) {
                        if (ra + c > cb + e) continue; /* the upper triangle holds both */
                        double v = ten * stretch * tv[c] * tv[e];
                        if (c == e) v += bend + ten * lam;
                        if (c == zc && e == zc) v += w * contact * tr[a][0] * tr[b][0];
                        *at(A, ra + c, cb + e) += v;
                    }
            }
        }
    }
    return MF_OK;
}

/* Held components leave the variation; clamp normals are held by a penalty. */
static void apply_supports(const mf_problem *p, sym_band *A)
{
    int d = p->d;
    for (int e = 0; e < p->nsupport; e++) {
        const mf_end_bc *b = &p->end[e];
        int v = p->lay.vec_dof[2 * b->node], sl = p->lay.vec_dof[2 * b->node + 1];
        for (int c = 0; c < d; c++) {
            if (!(b->fixed & (1u << c))) continue;
            int i = v + c;
            for (int j = i - A->kd < 0 ? 0 : i - A->kd; j <= i + A->kd && j < A->n; j++)
                *at(A, i, j) = 0.0;
            *at(A, i, i) = 1.0;
        }
        if (!b->clamp) continue;
        double big = 0.0;
        for (int c = 0; c < d; c++)
            big = fmax(big, fabs(*at(A, sl + c, sl + c)));
        big = PENALTY * (big > 0 ? big : 1.0);
        for (int k = 0; k + 1 < d; k++)
            for (int c = 0; c < d; c++)
                for (int c2 = c; c2 < d; c2++)
                    *at(A, sl + c, sl + c2) += big * b->n[k][c] * b->n[k][c2];
    }
}

int mf_stability_check(const mf_problem *p, const double *U, mf_stability *out)
{
    sym_band A = {.n = p->lay.ndof};
    A.kd = bandwidth(p);
    if (A.kd > A.n - 1) A.kd = A.n - 1;
    A.ld = A.kd + 1;
    A.ab = calloc((size_t)A.ld * (size_t)A.n, sizeof(double));
    double *D = malloc(sizeof(double) * (size_t)A.n);
    double *x = malloc(sizeof(double) * (size_t)A.n);
    int rc = A.ab && D && x ? MF_OK : MF_ENOMEM;
    if (rc == MF_OK) rc = assemble_hessian(p, U, &A);
    if (rc != MF_OK) goto done;
    /* Tension unknowns are condensed into the stretch stiffness: they leave the variation. */
    for (int k = 0; k < p->basis->nscal; k++)
        *at(&A, p->lay.scal_dof[k], p->lay.scal_dof[k]) = 1.0;
    apply_supports(p, &A);
    mf_stability res = {1, 1.0};
    for (int i = 0; i < A.n; i++) {
        double a = *at(&A, i, i);
        if (a < 0) res.stable = 0;
        D[i] = a > 0 ? 1.0 / sqrt(a) : 1.0;
    }
    for (int j = 0; j < A.n; j++)
        for (int i = j - A.kd < 0 ? 0 : j - A.kd; i <= j; i++)
            *at(&A, i, j) *= D[i] * D[j];
    for (int i = 0; i < A.n; i++)
        *at(&A, i, i) += SHIFT;
    if (res.stable &&
        LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'U', A.n, A.kd, A.ab, A.ld) == 0) {
        /* Inverse iteration: |A^-1 x| -> 1/μ_min for a unit x. */
        double mu = 1.0;
        for (int i = 0; i < A.n; i++)
            x[i] = 1.0 + 0.5 * sin(1.7 * i);
        for (int it = 0; it < INVERSE_ITS; it++) {
            double nx = 0.0;
            for (int i = 0; i < A.n; i++)
                nx += x[i] * x[i];
            nx = sqrt(nx);
            for (int i = 0; i < A.n; i++)
                x[i] /= nx;
            if (LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'U', A.n, A.kd, 1, A.ab, A.ld, x, A.n))
                break;
            double ny = 0.0;
            for (int i = 0; i < A.n; i++)
                ny += x[i] * x[i];
            mu = 1.0 / sqrt(ny);
        }
        res.margin = fmax(mu - SHIFT, 0.0);
    } else {
        res.stable = 0;
        res.margin = -1.0;
    }
    *out = res;
done:
    free(A.ab);
    free(D);
    free(x);
    return rc;
}
