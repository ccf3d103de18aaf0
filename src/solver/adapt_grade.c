/* The graded spacing of the next node set and its nodes (adapt.h, docs/accuracy.md "Adaptive
 * nodes"). */
#include "solver/adapt.h"
#include "basis/pim.h"

#include <math.h>
#include <stdlib.h>

/* Neighbouring spacings of grid x[0 .. n-1] (H[j] on interval j) to differ by at most `ratio`:
 * the spacing grows at most linearly with slope (ratio - 1) away from where it is smallest,
 * measured between the intervals' midpoints, both ways. */
static void grade(const double *x, double *H, int n, double ratio)
{
    for (int pass = 0; pass < 2; pass++)
        for (int jj = 1; jj + 1 < n; jj++) {
            int j = pass == 0 ? jj : n - 2 - jj, from = pass == 0 ? j - 1 : j + 1;
            double d = fabs(0.5 * (x[j] + x[j + 1]) - 0.5 * (x[from] + x[from + 1]));
            H[j] = fmin(H[j], H[from] + (ratio - 1.0) * d);
        }
}

int mf_adapt_grade(const double *x, const double *H, int n, double ratio, int graded, int cap,
                   double **xs, double **Hs)
{
    *xs = *Hs = NULL;
    double *X = malloc(sizeof(double) * (size_t)n), *G = malloc(sizeof(double) * (size_t)n);
    int m = n;
    if (!X || !G) goto fail;
    for (int i = 0; i < n; i++) X[i] = x[i];
    for (int j = 0; j + 1 < n; j++) G[j] = H[j];
    /* Graded on the grid; with `graded`, then every interval longer than its graded spacing
     * split into pieces no longer than it, and graded again on the pieces, until none is
     * split. On a grid coarser than the spacing the grading's steps, one an interval, are jumps
     * of up to 1 + (ratio - 1) d / H between neighbouring new spacings (4.2 on a snag's adapted
     * set, whose first step then diverged; graded to 1.26 it converged in 2 s). */
    for (int it = 0; it < 64; it++) {
        grade(X, G, m, ratio);
        if (!graded) break;
        long pieces = 0;
        for (int j = 0; j + 1 < m; j++)
            pieces += (long)fmax(1.0, ceil((X[j + 1] - X[j]) / G[j] - 1e-9));
        if (pieces == m - 1) break;
        if (pieces > cap) {
            free(X);
            free(G);
            return cap + 1;
        }
        double *X2 = malloc(sizeof(double) * (size_t)(pieces + 1));
        double *G2 = malloc(sizeof(double) * (size_t)(pieces + 1));
        if (!X2 || !G2) {
            free(X2);
            free(G2);
            goto fail;
        }
        int k = 0;
        for (int j = 0; j + 1 < m; j++) {
            int p = (int)fmax(1.0, ceil((X[j + 1] - X[j]) / G[j] - 1e-9));
            for (int q = 0; q < p; q++) {
                X2[k] = X[j] + (X[j + 1] - X[j]) * q / p;
                G2[k++] = G[j];
            }
        }
        X2[k] = X[m - 1];
        free(X);
        free(G);
        X = X2, G = G2, m = k + 1;
    }
    *xs = X, *Hs = G;
    return m;
fail:
    free(X);
    free(G);
    return -1;
}

/* The nodes of gap [a, e] of the base line, where the wanted spacing on the intervals of grid
 * x[0 .. nx-1] is H[j]: k intervals of equal integral of 1/H, at least `least`; into out at *n. */
void mf_adapt_fill_gap(const double *x, const double *H, int nx, double a, double e, int least,
                       double *out, int *n)
{
    /* The integral of 1/H from a to e, piecewise. */
    int j0 = mf_interval(nx, x, a);
    double total = 0.0;
    for (int j = j0; j < nx - 1 && x[j] < e; j++)
        total += (fmin(x[j + 1], e) - fmax(x[j], a)) / H[j];
    int k = (int)lround(total);
    if (k < least) k = least;
    if (k < 1) k = 1;
    double want = total / k, acc = 0.0;
    int made = 1;
    for (int j = j0; j < nx - 1 && x[j] < e && made < k; j++) {
        double lo = fmax(x[j], a), hi = fmin(x[j + 1], e), piece = (hi - lo) / H[j];
        while (made < k && acc + piece >= made * want) {
            out[(*n)++] = lo + (made * want - acc) * H[j];
            made++;
        }
        acc += piece;
    }
    out[(*n)++] = e;
}
