/* Independent references for tests/test_accuracy_audit.c (issue 14's acceptance audit): the
 * elastic laid catenary on a rigid bed in closed form, and the same line on the penalty bed of
 * docs/formulation.md (2.8) solved exactly (the cable's balance integrated by RK4 from the
 * laid part's exponential rest, by shooting on H and the lift-off). Written from the equations,
 * not from src/analytic. Header-only: static functions for one test program. */
#ifndef MF_ACCURACY_REF_H
#define MF_ACCURACY_REF_H

#include <math.h>

/* Planar laid line: anchor at (0, 0) on the bed, fairlead at (X, Z), unstretched length L,
 * weight w per unstretched length, EA. */
typedef struct {
    double H, V;  /* horizontal tension, vertical force at the fairlead */
    double T;     /* fairlead tension */
    double LB;    /* laid (unstretched) length: the touchdown's s on a rigid bed */
    double td0;   /* soft bed: where the penetration ends (z = bed level) */
    double tdk;   /* soft bed: where the line is w/k above the bed (mfrod's contact band) */
    double Ra;    /* soft bed: the anchor's vertical reaction on the line (upward positive) */
    double sA, sL, xA; /* soft bed: the rest points of the two branches, the anchor branch's x */
} ref_laid;

/* Rigid bed: x = L - V/w + (H/w) asinh(V/H) + H L/EA, z = (H/w)(sqrt(1 + (V/H)^2) - 1) +
 * V^2/(2 EA w). Newton on (H, V) with a numerical Jacobian. Returns 0 on success. */
static int ref_laid_rigid(double L, double w, double EA, double X, double Z, ref_laid *r)
{
    double H = 0.5 * w * X, V = w * sqrt(Z * Z + 2 * Z * X) * 0.5;
    for (int it = 0; it < 100; it++) {
        double f[2], J[2][2];
        for (int c = -1; c < 2; c++) {
            double h = c == 0 ? H * (1 + 1e-7) : H, v = c == 1 ? V * (1 + 1e-7) : V;
            double fx = L - v / w + h / w * asinh(v / h) + h * L / EA - X;
            double fz = h / w * (sqrt(1 + v * v / (h * h)) - 1) + v * v / (2 * EA * w) - Z;
            if (c < 0) {
                f[0] = fx, f[1] = fz;
            } else {
                double d = c == 0 ? H * 1e-7 : V * 1e-7;
                J[0][c] = (fx - f[0]) / d, J[1][c] = (fz - f[1]) / d;
            }
        }
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        double dH = -(f[0] * J[1][1] - f[1] * J[0][1]) / det;
        double dV = -(J[0][0] * f[1] - J[1][0] * f[0]) / det;
        H += dH, V += dV;
        if (H <= 0) H = 1e-3 * w * X;
        if (fabs(dH) < 1e-13 * H && fabs(dV) < 1e-13 * V) {
            /* one more for the last digit */
            r->H = H, r->V = V, r->T = hypot(H, V), r->LB = L - V / w;
            r->td0 = r->tdk = r->LB, r->Ra = 0;
            return V <= w * L ? 0 : 1;
        }
    }
    return 2;
}

/* The penalty law of docs/formulation.md (2.8): reaction per length at penetration p. */
static double ref_phi(double p, double k, double band)
{
    if (p <= 0) return 0;
    if (p < band) return k * p * p / (2 * band);
    return k * (p - 0.5 * band);
}

/* The cable's balance along s with H constant (a frictionless flat bed: its force is vertical):
 * y = (x, z, V); x' = nu H / T, z' = nu V / T, V' = w - phi(-z). dir = +1 or -1. */
static void ref_rhs(const double y[3], double H, double w, double EA, double k, double band,
                    double dir, double f[3])
{
    double T = hypot(H, y[2]), nu = 1 + T / EA;
    f[0] = dir * nu * H / T;
    f[1] = dir * nu * y[2] / T;
    f[2] = dir * (w - ref_phi(-y[1], k, band));
}

/* The trajectory of the last solved soft-bed line, when ref_keep is set: (s, x, z, T) along the
 * fairlead branch and the anchor branch (each from its rest point). */
#define REF_PATH 100000
static struct {
    int keep, n[2];
    double s[2][REF_PATH], x[2][REF_PATH], z[2][REF_PATH], T[2][REF_PATH];
} ref_path;

static void ref_store(int b, double s, const double y[3], double H)
{
    if (!ref_path.keep || ref_path.n[b] >= REF_PATH) return;
    int i = ref_path.n[b]++;
    ref_path.s[b][i] = s, ref_path.x[b][i] = y[0], ref_path.z[b][i] = y[1];
    ref_path.T[b][i] = hypot(H, y[2]);
}

static void ref_rk4(double y[3], double h, double H, double w, double EA, double k, double band,
                    double dir)
{
    double k1[3], k2[3], k3[3], k4[3], t[3];
    ref_rhs(y, H, w, EA, k, band, dir, k1);
    for (int i = 0; i < 3; i++) t[i] = y[i] + 0.5 * h * k1[i];
    ref_rhs(t, H, w, EA, k, band, dir, k2);
    for (int i = 0; i < 3; i++) t[i] = y[i] + 0.5 * h * k2[i];
    ref_rhs(t, H, w, EA, k, band, dir, k3);
    for (int i = 0; i < 3; i++) t[i] = y[i] + h * k3[i];
    ref_rhs(t, H, w, EA, k, band, dir, k4);
    for (int i = 0; i < 3; i++) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* From rest (z = -p_rest + eps0 on the exponential branch e^{mu sigma}), the line rising in
 * direction dir (+1: towards the fairlead, V > 0; -1: towards the anchor). Integrates over the
 * arc length len when len > 0; with len <= 0 until z = 0 instead (the anchor), returning the arc
 * length that took in *len_out. y: final (x, z, V) relative to the start; *s_cross0 and
 * *s_crossk: the arc lengths where z passed 0 and w/k (or -1). */
static void ref_branch(double H, double w, double EA, double k, double len, double y[3],
                       double *len_out, double *s_cross0, double *s_crossk)
{
    double band = 0.1 * w / k, p_rest = w / k + 0.5 * band; /* phi(p_rest) = w */
    double T0 = H, nu = 1 + T0 / EA, mu = sqrt(nu * k / H), eps0 = 1e-12 * p_rest;
    double dir = len > 0 ? 1.0 : -1.0;
    y[0] = 0, y[1] = -p_rest + eps0, y[2] = dir * H * mu * eps0 / nu;
    double s = 0, hc = 0.02 / mu, hf = 0.002;
    int b = len > 0 ? 0 : 1;
    ref_path.n[b] = 0;
    ref_store(b, 0, y, H);
    *s_cross0 = *s_crossk = -1;
    for (;;) {
        double h = y[1] < 2 * w / k ? hc : fmin(hf, hc * 50);
        if (y[1] > 2 * w / k) h = hf;
        if (len > 0 && s + h > len) h = len - s;
        double prev[3] = {y[0], y[1], y[2]};
        ref_rk4(y, h, H, w, EA, k, band, dir);
        if (len <= 0 && y[1] >= 0) {
            /* the anchor: the step to z = 0 by secant on the step length */
            double a = 0, bb = h, zb = y[1], za = prev[1];
            for (int it = 0; it < 60 && fabs(bb - a) > 1e-15; it++) {
                double c = a + (bb - a) * (0 - za) / (zb - za);
                double t[3] = {prev[0], prev[1], prev[2]};
                ref_rk4(t, c, H, w, EA, k, band, dir);
                a = bb, za = zb, bb = c, zb = t[1];
                y[0] = t[0], y[1] = t[1], y[2] = t[2];
            }
            *len_out = s + bb;
            ref_store(1, s + bb, y, H);
            return;
        }
        if (*s_cross0 < 0 && prev[1] < 0 && y[1] >= 0)
            *s_cross0 = s + h * (0 - prev[1]) / (y[1] - prev[1]);
        if (*s_crossk < 0 && prev[1] < w / k && y[1] >= w / k)
            *s_crossk = s + h * (w / k - prev[1]) / (y[1] - prev[1]);
        s += h;
        ref_store(b, s, y, H);
        if (len > 0 && s >= len - 1e-14) {
            *len_out = s;
            return;
        }
    }
}

/* Residual of the soft-bed laid line for (H, sL): sL the s of the fairlead branch's start (its
 * rest point), the anchor branch's start sA = its own length to z = 0 before it. */
static void ref_soft_residual(double L, double w, double EA, double k, double X, double Z,
                              double H, double sL, double f[2], ref_laid *r)
{
    double ya[3], yf[3], la, lf, c0, ck, d0, dk;
    ref_branch(H, w, EA, k, -1.0, ya, &la, &d0, &dk);
    ref_branch(H, w, EA, k, L - sL, yf, &lf, &c0, &ck);
    double nu = 1 + H / EA;
    /* the anchor branch ran from sA = la down to s = 0 and x = -ya[0] before its start */
    double xF = -ya[0] + nu * (sL - la) + yf[0];
    f[0] = xF - X;
    f[1] = yf[1] - Z;
    if (r) {
        r->H = H, r->V = yf[2], r->T = hypot(H, yf[2]);
        r->td0 = sL + c0, r->tdk = sL + ck;
        r->Ra = -ya[2]; /* the anchor's vertical force on the line, balancing the branch's V */
        r->sA = la, r->sL = sL, r->xA = -ya[0];
    }
}

/* Soft bed (penalty k with the band 0.1 w/k): Newton on (H, sL) from the rigid bed's answer. */
static int ref_laid_soft(double L, double w, double EA, double k, double X, double Z,
                         ref_laid *r)
{
    ref_laid rig;
    if (ref_laid_rigid(L, w, EA, X, Z, &rig)) return 1;
    double H = rig.H, sL = rig.LB - 2 * sqrt(H / k);
    for (int it = 0; it < 40; it++) {
        double f[2], fh[2], fs[2], dh = 1e-6 * H, ds = 1e-6;
        ref_soft_residual(L, w, EA, k, X, Z, H, sL, f, NULL);
        ref_soft_residual(L, w, EA, k, X, Z, H + dh, sL, fh, NULL);
        ref_soft_residual(L, w, EA, k, X, Z, H, sL + ds, fs, NULL);
        double J00 = (fh[0] - f[0]) / dh, J10 = (fh[1] - f[1]) / dh;
        double J01 = (fs[0] - f[0]) / ds, J11 = (fs[1] - f[1]) / ds;
        double det = J00 * J11 - J01 * J10;
        double dH = -(f[0] * J11 - f[1] * J01) / det, dS = -(J00 * f[1] - J10 * f[0]) / det;
        H += dH, sL += dS;
        if (fabs(dH) < 1e-12 * H && fabs(dS) < 1e-11) {
            ref_path.keep = 1;
            ref_soft_residual(L, w, EA, k, X, Z, H, sL, f, r);
            ref_path.keep = 0;
            r->LB = rig.LB;
            return 0;
        }
    }
    return 2;
}

/* The last ref_laid_soft line at s (unstretched, from the anchor): its planar position (x, z)
 * and tension, linear between the integration's points (0.002 m apart off the bed). */
static void ref_soft_at(const ref_laid *r, double EA, double s, double *x, double *z, double *T)
{
    int b;
    double u;
    if (s <= r->sA) {
        b = 1, u = r->sA - s;
    } else if (s >= r->sL) {
        b = 0, u = s - r->sL;
    } else {
        /* the laid part between the rest points */
        double nu = 1 + r->H / EA;
        *x = r->xA + nu * (s - r->sA);
        *z = ref_path.z[0][0];
        *T = r->H;
        return;
    }
    int n = ref_path.n[b], lo = 0, hi = n - 1;
    if (u >= ref_path.s[b][hi]) lo = hi - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (ref_path.s[b][mid] <= u) lo = mid;
        else hi = mid;
    }
    double t = (u - ref_path.s[b][lo]) / (ref_path.s[b][lo + 1] - ref_path.s[b][lo]);
    double px = ref_path.x[b][lo] + t * (ref_path.x[b][lo + 1] - ref_path.x[b][lo]);
    *z = ref_path.z[b][lo] + t * (ref_path.z[b][lo + 1] - ref_path.z[b][lo]);
    *T = ref_path.T[b][lo] + t * (ref_path.T[b][lo + 1] - ref_path.T[b][lo]);
    *x = b == 1 ? r->xA + px : r->xA + (1 + r->H / EA) * (r->sL - r->sA) + px;
}

#endif
