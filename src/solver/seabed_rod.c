/* The laid rod (seabed_rod.h; docs/accuracy.md "Touchdowns"). Past the lift-off s0 the rod
 * carries the constant horizontal force H and the vertical force V(sa) = V0 + w (sa - s0) (the
 * internal force F of docs/formulation.md §2, F' = w e_z); its moment EI th' balances
 * (EI th')' = -nu (V cos th - H sin th), nu the stretch of the tension T = H cos th + V sin th.
 * On a rigid flat bed the lift-off has height, angle and curvature 0 and a point reaction (V0, of
 * either sign); the pinned end has no moment (th' = 0) and sits at (X, Z). Unknowns th on n + 1
 * points over [s0, Ls] and H, V0, s0; the equation by central differences (the curvature's two
 * conditions by ghost points), the end's position by the trapezoid rule. Newton: the angles'
 * Jacobian is tridiagonal, the three scalars' columns are taken by differences, and the bordered
 * system is solved by the Schur complement of the tridiagonal block (O(n) an iteration).
 * The linearized rod's bending length sqrt(EI/H) is the scale: the grid resolves it by about 16
 * points (with 8 the stiff beds' first steps took up to 7 iterations from it, with 16 at most 2),
 * or declines (a short length is the boundary layer's of mf_initial_laid_bending). */
#include "solver/seabed_rod.h"
#include "solver/initial.h"
#include "physics/law.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#define PER_LENGTH 16.0   /* grid points per bending length */
#define MIN_GRID 64
#define ITERATIONS 40
#define SEARCHES 30
#define TOL 1e-11         /* the scaled residual */

typedef struct {
    double w, X, Z;
    int n;
} rod_problem;

/* The moment balance's load term at angle th (and its derivative in th, when dg is not NULL). */
static double load_term(const mf_laid_rod *r, double H, double V, double th, double *dg)
{
    double c = cos(th), s = sin(th), T = H * c + V * s;
    double nu = mf_law_stretch_of_tension(r->law, r->EA, T);
    if (dg) {
        double de = 0.0;
        mf_law_strain_of_tension(r->law, r->EA, T, &de);
        double dT = -H * s + V * c;
        *dg = nu * (-V * s - H * c) + de * dT * (V * c - H * s);
    }
    return nu * (V * c - H * s);
}

/* The residual of (th, p = {H, V0, s0}): R[0] th_0, R[1 .. n] the equation at points 1 .. n,
 * R[n + 1] at point 0, R[n + 2] and R[n + 3] the end's x and z, each over its scale. With dA
 * (the tridiagonal block's sub, diagonal and super, 3 (n + 1)) and C (the three last rows' in
 * th, 3 (n + 1)): the derivatives in th. */
static void residual(const mf_laid_rod *r, const rod_problem *pb, const double *th,
                     const double *p, double *R, double *dA, double *C)
{
    int n = pb->n;
    double H = p[0], V0 = p[1], s0 = p[2], ds = (r->Ls - s0) / n, e = r->EI / (ds * ds);
    double F = H + fabs(V0) + pb->w * (r->Ls - s0), L = r->Ls;
    double nuH = mf_law_stretch_of_tension(r->law, r->EA, H), xs = 0.0, zs = 0.0;
    R[0] = th[0];
    if (dA) {
        memset(dA, 0, sizeof(double) * 3 * (size_t)(n + 1));
        memset(C, 0, sizeof(double) * 3 * (size_t)(n + 1));
        dA[1] = 1.0;
    }
    for (int i = 0; i <= n; i++) {
        double V = V0 + pb->w * i * ds, dg = 0.0, g = load_term(r, H, V, th[i], dA ? &dg : NULL);
        double left = i > 0 ? th[i - 1] : th[1], right = i < n ? th[i + 1] : th[n - 1];
        double eq = (e * (left - 2.0 * th[i] + right) + g) / F;
        if (i == 0) R[n + 1] = eq;
        else R[i] = eq;
        double c = cos(th[i]), sn = sin(th[i]), T = H * c + V * sn;
        double nu = mf_law_stretch_of_tension(r->law, r->EA, T), wt = i == 0 || i == n ? 0.5 : 1.0;
        xs += wt * nu * c;
        zs += wt * nu * sn;
        if (!dA) continue;
        double de = 0.0;
        mf_law_strain_of_tension(r->law, r->EA, T, &de);
        double dT = -H * sn + V * c;
        double *row = i == 0 ? C : dA + 3 * i; /* point 0's equation is a border row */
        if (i == 0) {
            row[0] = (-2.0 * e + dg) / F;
            row[1] = 2.0 * e / F;
        } else {
            row[0] = (i < n ? e : 2.0 * e) / F;
            row[1] = (-2.0 * e + dg) / F;
            if (i < n) row[2] = e / F;
        }
        C[(n + 1) + i] = ds * wt * (-nu * sn + de * dT * c) / L;
        C[2 * (n + 1) + i] = ds * wt * (nu * c + de * dT * sn) / L;
    }
    R[n + 2] = (s0 * nuH + ds * xs - pb->X) / L;
    R[n + 3] = (ds * zs - pb->Z) / L;
}

static double max_abs(const double *R, int m)
{
    double a = 0.0;
    for (int i = 0; i < m; i++)
        a = fmax(a, fabs(R[i]));
    return a == a ? a : INFINITY;
}

/* Solves the tridiagonal system dA x = b in place for nrhs right-hand sides of length m (column
 * by column, stride m) by LAPACK's dgtsv (partial pivoting), dA's rows (sub, diagonal, super)
 * copied into its three diagonals in work[3 m]; 0, or -1 when singular. */
static int tridiagonal_solve(int m, const double *dA, double *b, int nrhs, double *work)
{
    double *dl = work, *dg = dl + m, *du = dg + m;
    for (int i = 0; i < m; i++) {
        dg[i] = dA[3 * i + 1];
        if (i + 1 < m) {
            dl[i] = dA[3 * (i + 1)];
            du[i] = dA[3 * i + 2];
        }
    }
    return LAPACKE_dgtsv_work(LAPACK_COL_MAJOR, m, nrhs, dl, dg, du, b, m) == 0 ? 0 : -1;
}

/* Solves the 3x3 system M x = b in place by LAPACK's dgesv; 0, or -1 when singular. */
static int solve3(double M[3][3], double b[3])
{
    lapack_int ipiv[3];
    return LAPACKE_dgesv_work(LAPACK_ROW_MAJOR, 3, 1, &M[0][0], 3, ipiv, b, 1) == 0 ? 0 : -1;
}

/* One Newton correction d (th's n + 1 then the three scalars) of J d = R at (th, p). */
static int correction(const mf_laid_rod *r, const rod_problem *pb, const double *th,
                      const double *p, const double *R, double *d, double *ws)
{
    int n = pb->n, m = n + 1, M = n + 4;
    double *dA = ws, *C = dA + 3 * m, *B = C + 3 * m, *Rp = B + 4 * m, *work = Rp + M;
    double Rc[MF_LAID_ROD_GRID + 4];
    residual(r, pb, th, p, Rc, dA, C);
    /* B's columns 1 .. 3: the scalars' derivatives of the tridiagonal rows; Dm the border rows'. */
    double D[3][3], h[3] = {1e-7 * p[0], 1e-7 * (p[0] + fabs(p[1])), 1e-7 * r->Ls};
    for (int j = 0; j < 3; j++) {
        double q[3] = {p[0], p[1], p[2]};
        q[j] += h[j];
        residual(r, pb, th, q, Rp, NULL, NULL);
        for (int i = 0; i < m; i++)
            B[(j + 1) * m + i] = (Rp[i] - R[i]) / h[j];
        for (int k = 0; k < 3; k++)
            D[k][j] = (Rp[m + k] - R[m + k]) / h[j];
    }
    memcpy(B, R, sizeof(double) * (size_t)m);
    if (tridiagonal_solve(m, dA, B, 4, work) != 0) return -1;
    /* (D - C X) dp = R_border - C y, X = B's columns 1 .. 3, y its column 0. */
    double rhs[3];
    for (int k = 0; k < 3; k++) {
        double cy = 0.0;
        for (int i = 0; i < m; i++)
            cy += C[k * m + i] * B[i];
        rhs[k] = R[m + k] - cy;
        for (int j = 0; j < 3; j++) {
            double cx = 0.0;
            for (int i = 0; i < m; i++)
                cx += C[k * m + i] * B[(j + 1) * m + i];
            D[k][j] -= cx;
        }
    }
    if (solve3(D, rhs) != 0) return -1;
    for (int i = 0; i < m; i++)
        d[i] = B[i] - B[m + i] * rhs[0] - B[2 * m + i] * rhs[1] - B[3 * m + i] * rhs[2];
    for (int j = 0; j < 3; j++)
        d[m + j] = rhs[j];
    return 0;
}

/* The start: the cable's laid catenary with its boundary layer (seabed_profile.c). */
static int guess(const mf_laid_rod *r, double w, double X, double Z, double *th, double *p,
                 int *n)
{
    mf_catenary_laid laid;
    mf_bending_layer bl;
    if (mf_initial_laid_bending(r->Ls, w, r->EA, r->EI, X, Z, &laid, &bl) != 0 || !(laid.LB > 0) ||
        !(laid.H > 0.0))
        return -1;
    double s0 = bl.lambda > 0.0 ? bl.LB - bl.lambda : laid.LB, H = laid.H;
    double len = sqrt(r->EI / H), span = r->Ls - s0;
    if (!(s0 > 0.0) || !(span > 0.0) || !(span / len * PER_LENGTH <= 4.0 * MF_LAID_ROD_GRID))
        return -1;
    int m = (int)ceil(span / len * PER_LENGTH);
    *n = m < MIN_GRID ? MIN_GRID : m > MF_LAID_ROD_GRID ? MF_LAID_ROD_GRID : m;
    double ds = span / *n;
    for (int i = 0; i <= *n; i++) {
        double sa = s0 + i * ds, dz = 0.0, dz1 = 0.0;
        mf_initial_bending_layer_at(&bl, sa, &dz, &dz1);
        th[i] = atan((sa > laid.LB ? w * (sa - laid.LB) / H : 0.0) + dz1);
    }
    p[0] = H;
    p[1] = bl.lambda > 0.0 ? -r->EI * bl.kappa / bl.lambda : 0.0;
    p[2] = s0;
    return 0;
}

int mf_laid_rod_solve(double Ls, double w, double EA, mf_law law, double EI, double X, double Z,
                      mf_laid_rod *r)
{
    memset(r, 0, sizeof *r);
    r->Ls = Ls;
    r->EA = EA;
    r->EI = EI;
    r->law = law;
    if (!(EI > 0.0) || !(w > 0.0) || !(Z > 0.0) || !(X > 0.0)) return -1;
    rod_problem pb = {w, X, Z, 0};
    double p[3] = {0}, th[MF_LAID_ROD_GRID + 1] = {0};
    if (guess(r, w, X, Z, th, p, &pb.n) != 0) return -1;
    int n = pb.n, m = n + 1, M = n + 4;
    /* correction's workspace: dA and C (3 m each), B (4 m), Rp (M), the diagonals (3 m) */
    static _Thread_local double ws[3 * (MF_LAID_ROD_GRID + 1) * 3 + 4 * (MF_LAID_ROD_GRID + 1) +
                                   (MF_LAID_ROD_GRID + 4)];
    double R[MF_LAID_ROD_GRID + 4], d[MF_LAID_ROD_GRID + 4], tt[MF_LAID_ROD_GRID + 1] = {0};
    residual(r, &pb, th, p, R, NULL, NULL);
    double norm = max_abs(R, M);
    int ok = 0;
    for (int it = 0; it < ITERATIONS && !ok; it++) {
        if (correction(r, &pb, th, p, R, d, ws) != 0) return -1;
        double alpha = 1.0, trial = INFINITY, q[3];
        for (int ls = 0; ls < SEARCHES; ls++) {
            if (ls > 0) alpha *= 0.5;
            for (int i = 0; i < m; i++)
                tt[i] = th[i] - alpha * d[i];
            for (int j = 0; j < 3; j++)
                q[j] = p[j] - alpha * d[m + j];
            if (!(q[0] > 0.0) || !(q[2] > 0.0) || !(q[2] < Ls)) continue;
            residual(r, &pb, tt, q, R, NULL, NULL);
            trial = max_abs(R, M);
            if (trial < norm || trial < TOL) break;
        }
        if (!(trial < norm) && !(trial < TOL)) return -1;
        memcpy(th, tt, sizeof(double) * (size_t)m);
        memcpy(p, q, sizeof q);
        norm = trial;
        ok = norm < TOL;
    }
    if (!ok) return -1;
    r->H = p[0];
    r->V0 = p[1];
    r->s0 = p[2];
    r->n = n;
    r->ds = (Ls - p[2]) / n;
    double nuH = mf_law_stretch_of_tension(law, EA, p[0]), px = 0.0, pz = 0.0, pdx = 0.0, pdz = 0.0;
    for (int i = 0; i <= n; i++) {
        double V = p[1] + w * i * r->ds, c = cos(th[i]), s = sin(th[i]);
        r->th[i] = th[i];
        r->k[i] = i == 0 || i == n ? 0.0 : (th[i + 1] - th[i - 1]) / (2.0 * r->ds);
        r->T[i] = p[0] * c + V * s;
        double nu = mf_law_stretch_of_tension(law, EA, r->T[i]);
        /* The trapezoid rule with its end correction (h^2 / 12 of the derivatives' jump: what
         * the Hermite interpolant below integrates to), which telescopes to the plain rule's end
         * (the curvature vanishes at both ends) and keeps the interpolant's curvature smooth. */
        double dx = -nu * s * r->k[i], dz = nu * c * r->k[i], h = r->ds;
        if (i == 0) {
            r->x[0] = p[2] * nuH;
            r->z[0] = 0.0;
        } else {
            r->x[i] = r->x[i - 1] + 0.5 * h * (px + nu * c) + h * h / 12.0 * (pdx - dx);
            r->z[i] = r->z[i - 1] + 0.5 * h * (pz + nu * s) + h * h / 12.0 * (pdz - dz);
        }
        px = nu * c;
        pz = nu * s;
        pdx = dx;
        pdz = dz;
    }
    return 0;
}

/* Cubic Hermite on [0, 1] of values a, b and derivatives da, db (per unit t). */
static double hermite(double t, double a, double b, double da, double db)
{
    double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * a + (t3 - 2 * t2 + t) * da + (-2 * t3 + 3 * t2) * b +
           (t3 - t2) * db;
}

void mf_laid_rod_at(const mf_laid_rod *r, double sa, double *x, double *z, double *th, double *k,
                    double *T)
{
    if (!(sa > r->s0)) {
        *x = fmax(sa, 0.0) * mf_law_stretch_of_tension(r->law, r->EA, r->H);
        *z = *th = *k = 0.0;
        *T = r->H;
        return;
    }
    double u = fmin((sa - r->s0) / r->ds, (double)r->n);
    int i = (int)u < r->n ? (int)u : r->n - 1;
    double t = u - i, h = r->ds;
    double nua = mf_law_stretch_of_tension(r->law, r->EA, r->T[i]);
    double nub = mf_law_stretch_of_tension(r->law, r->EA, r->T[i + 1]);
    double ca = cos(r->th[i]), sa_ = sin(r->th[i]), cb = cos(r->th[i + 1]), sb = sin(r->th[i + 1]);
    *x = hermite(t, r->x[i], r->x[i + 1], h * nua * ca, h * nub * cb);
    *z = hermite(t, r->z[i], r->z[i + 1], h * nua * sa_, h * nub * sb);
    *th = hermite(t, r->th[i], r->th[i + 1], h * r->k[i], h * r->k[i + 1]);
    *k = (1 - t) * r->k[i] + t * r->k[i + 1];
    *T = (1 - t) * r->T[i] + t * r->T[i + 1];
}
