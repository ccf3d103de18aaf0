/* Banded matrices in LAPACK's general band storage and their LU solve (dgbtrf/dgbtrs), with a
 * reciprocal condition estimate (dgbcon) so that a singular tangent becomes a clear message. */
#ifndef MF_BAND_H
#define MF_BAND_H

#include <stddef.h>

typedef struct {
    int n, kl, ku, ldab;
    double *ab; /* ldab x n, column-major; A(i,j) at ab[(kl+ku+i-j) + j*ldab] */
    int *ipiv;
    double *work;
    int *iwork;
    double *r, *c; /* row and column equilibration of the last factorization (dgbequ) */
    int min_pivot; /* where the smallest pivot of the last factorization is (see mf_band_factor) */
} mf_band;

/* Allocates an n x n band, zeroed. Returns MF_OK or MF_ENOMEM. */
int mf_band_init(mf_band *A, int n, int kl, int ku);
void mf_band_free(mf_band *A);
void mf_band_zero(mf_band *A);
size_t mf_band_bytes(int n, int kl, int ku);

static inline double *mf_band_at(mf_band *A, int i, int j)
{
    return &A->ab[(size_t)(A->kl + A->ku + i - j) + (size_t)j * (size_t)A->ldab];
}
static inline void mf_band_add(mf_band *A, int i, int j, double v)
{
    *mf_band_at(A, i, j) += v;
}

/* Zeroes row i within the band. */
void mf_band_zero_row(mf_band *A, int i);

/* Equilibrates rows and columns (dgbequ) and factors in place. Returns MF_OK, or MF_ESINGULAR
 * when a row or column is zero or a pivot exactly zero: then min_pivot is k - 1 for row k - 1,
 * column k - 1 - n or U(k-1,k-1) (LAPACK's info k). rcond (if not NULL) gets the ratio of the
 * smallest to the largest pivot of the equilibrated matrix, a cheap singularity indicator. */
int mf_band_factor(mf_band *A, double *rcond);

/* Solves with the factors, b overwritten by the solution. Returns MF_OK (MF_EINTERNAL: the
 * arguments were wrong). */
int mf_band_solve(mf_band *A, double *b);

/* The same for nrhs right-hand sides at once, column k at B + k ldb (ldb >= n): one dgbtrs call,
 * whose row interchanges and rank-one updates of L then serve every column together. */
int mf_band_solve_many(mf_band *A, int nrhs, double *B, int ldb);

#endif
