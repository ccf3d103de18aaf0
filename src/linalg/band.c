/* Banded LU through LAPACK (dgbtrf, dgbtrs, dgbcon): cost O(n (kl + ku) kl) per factorization. */
#include "linalg/band.h"
#include "mfrod.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

size_t mf_band_bytes(int n, int kl, int ku)
{
    return sizeof(double) * (size_t)(2 * kl + ku + 1) * (size_t)n +
           (sizeof(int) * 2 + sizeof(double) * 3) * (size_t)n;
}

int mf_band_init(mf_band *A, int n, int kl, int ku)
{
    memset(A, 0, sizeof *A);
    A->n = n;
    A->kl = kl;
    A->ku = ku;
    A->ldab = 2 * kl + ku + 1;
    A->ab = malloc(sizeof(double) * (size_t)A->ldab * (size_t)n);
    A->ipiv = malloc(sizeof(int) * (size_t)n);
    A->work = malloc(sizeof(double) * 3 * (size_t)n);
    A->iwork = malloc(sizeof(int) * (size_t)n);
    A->r = malloc(sizeof(double) * (size_t)n);
    A->c = malloc(sizeof(double) * (size_t)n);
    if (!A->ab || !A->ipiv || !A->work || !A->iwork || !A->r || !A->c) {
        mf_band_free(A);
        return MF_ENOMEM;
    }
    /* Touch the storage now, with the rest of the set-up, rather than in the first Newton
     * iteration's page faults. */
    memset(A->ab, 0, sizeof(double) * (size_t)A->ldab * (size_t)n);
    return MF_OK;
}

void mf_band_free(mf_band *A)
{
    free(A->ab);
    free(A->ipiv);
    free(A->work);
    free(A->iwork);
    free(A->r);
    free(A->c);
    memset(A, 0, sizeof *A);
}

void mf_band_zero(mf_band *A)
{
    /* The first kl rows of each column are dgbtrf's room for fill-in: it sets them itself. */
    size_t rows = (size_t)A->kl + (size_t)A->ku + 1;
    for (int j = 0; j < A->n; j++)
        memset(A->ab + (size_t)j * (size_t)A->ldab + (size_t)A->kl, 0, sizeof(double) * rows);
}

void mf_band_zero_row(mf_band *A, int i)
{
    int j0 = i - A->kl < 0 ? 0 : i - A->kl;
    int j1 = i + A->ku > A->n - 1 ? A->n - 1 : i + A->ku;
    for (int j = j0; j <= j1; j++)
        *mf_band_at(A, i, j) = 0.0;
}

int mf_band_factor(mf_band *A, double *rcond)
{
    double rowcnd, colcnd, amax;
    /* dgbequ reads the band at row offset ku of the factor storage: the matrix starts at kl. */
    lapack_int info = LAPACKE_dgbequ_work(LAPACK_COL_MAJOR, A->n, A->n, A->kl, A->ku, A->ab + A->kl,
                                          A->ldab, A->r, A->c, &rowcnd, &colcnd, &amax);
    if (info != 0) {
        if (rcond) *rcond = 0.0;
        A->min_pivot = (int)info - 1;
        return MF_ESINGULAR;
    }
    for (int j = 0; j < A->n; j++) {
        int i0 = j - A->ku < 0 ? 0 : j - A->ku;
        int i1 = j + A->kl > A->n - 1 ? A->n - 1 : j + A->kl;
        for (int i = i0; i <= i1; i++)
            *mf_band_at(A, i, j) *= A->r[i] * A->c[j];
    }
    info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, A->n, A->n, A->kl, A->ku, A->ab, A->ldab, A->ipiv);
    if (info != 0) {
        if (rcond) *rcond = 0.0;
        A->min_pivot = (int)info - 1;
        return MF_ESINGULAR;
    }
    if (rcond) {
        /* The spread of U's pivots in the equilibrated matrix: O(n), where dgbcon's careful
         * triangular solves (dlatbs) cost O(n^2) on ill-conditioned systems. */
        double umin = INFINITY, umax = 0.0;
        for (int i = 0; i < A->n; i++) {
            double u = fabs(A->ab[(size_t)(A->kl + A->ku) + (size_t)i * (size_t)A->ldab]);
            if (u < umin) {
                umin = u;
                A->min_pivot = i;
            }
            if (u > umax) umax = u;
        }
        *rcond = umax > 0.0 ? umin / umax : 0.0;
    }
    return MF_OK;
}

int mf_band_solve(mf_band *A, double *b)
{
    return mf_band_solve_many(A, 1, b, A->n);
}

int mf_band_solve_many(mf_band *A, int nrhs, double *B, int ldb)
{
    if (nrhs < 1 || ldb < A->n) return MF_EINTERNAL;
    for (int k = 0; k < nrhs; k++)
        for (int i = 0; i < A->n; i++)
            B[(size_t)k * (size_t)ldb + (size_t)i] *= A->r[i];
    lapack_int info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', A->n, A->kl, A->ku, nrhs, A->ab,
                                          A->ldab, A->ipiv, B, ldb);
    for (int k = 0; k < nrhs; k++)
        for (int i = 0; i < A->n; i++)
            B[(size_t)k * (size_t)ldb + (size_t)i] *= A->c[i];
    return info == 0 ? MF_OK : MF_EINTERNAL;
}
