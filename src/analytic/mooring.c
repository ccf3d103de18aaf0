/* Reference mooring system (mooring.h): the span equations of an elastic catenary line in terms of
 * its fairlead forces (H, V), suspended or lying on a frictionless seabed (docs/formulation.md
 * §13.2-13.3, Irvine 1981), their flexibility d(X, Z)/d(H, V) in closed form, and a rigid body's
 * Newton equilibrium on such lines with the exact stiffness (docs/validation-systems.md). */
#include "analytic/mooring.h"
#include "analytic/analytic.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * Span equations. With V the vertical force at the fairlead and Va = V - w L at the anchor,
 * hV = hypot(H, V), ha = hypot(H, Va):
 *   suspended  X = (H/w)[asinh(V/H) - asinh(Va/H)] + H L/EA
 *              Z = (hV - ha)/w + (V^2 - Va^2)/(2 w EA)
 *   touchdown  (seabed, V < w L: the part Ls = V/w hangs, the rest lies with tension H)
 *              X = L - V/w + (H/w) asinh(V/H) + H L/EA
 *              Z = (hV - H)/w + V^2/(2 w EA)
 * The two agree with their first derivatives at V = w L, so Newton may cross between them.
 * Differences are written without cancellation: hV - ha = w L (V + Va)/(hV + ha). */

/* asinh(V/H) - asinh(Va/H), V - Va = wL > 0. */
static double asinh_gap(double H, double Va, double V, double wL)
{
    if (Va < 0.0 && V > 0.0) return asinh(V / H) - asinh(Va / H); /* a sum of two positives */
    if (V <= 0.0) {                                               /* asinh is odd */
        double t = V;
        V = -Va;
        Va = -t;
    }
    double ha = hypot(H, Va), hV = hypot(H, V);
    return log1p(wL * (1.0 + (V + Va) / (hV + ha)) / (Va + ha));
}

/* V/hV - Va/ha (> 0: u/sqrt(1 + u^2) increases). */
static double slope_gap(double H, double Va, double V, double wL)
{
    double ha = hypot(H, Va), hV = hypot(H, V);
    if (V * Va > 0.0) return H * H * wL * (V + Va) / (hV * ha * (V * ha + Va * hV));
    return V / hV - Va / ha;
}

static int lies(const mf_ref_line *l, double V)
{
    return l->seabed && V < l->w * l->L;
}

/* The spans at (H, V), H > 0, and the flexibility J = d(X, Z)/d(H, V). */
static void spans(const mf_ref_line *l, double H, double V, double *X, double *Z, double J[2][2])
{
    double w = l->w, L = l->L, EA = l->EA, wL = w * L, hV = hypot(H, V);
    if (lies(l, V)) {
        double lift = V * V / (hV + H); /* hV - H */
        *X = L - V / w + H / w * asinh(V / H) + H * L / EA;
        *Z = lift / w + V * V / (2.0 * w * EA);
        J[0][0] = (asinh(V / H) - V / hV) / w + L / EA;
        J[0][1] = J[1][0] = -lift / (w * hV); /* (H/hV - 1)/w */
        J[1][1] = V / (w * hV) + V / (w * EA);
    } else {
        double Va = V - wL, ha = hypot(H, Va), D = asinh_gap(H, Va, V, wL);
        double g = slope_gap(H, Va, V, wL), rise = wL * (V + Va) / (hV + ha); /* hV - ha */
        *X = H / w * D + H * L / EA;
        *Z = rise / w + L * (V + Va) / (2.0 * EA);
        J[0][0] = (D - g) / w + L / EA;
        J[0][1] = J[1][0] = -H * rise / (w * hV * ha); /* (H/w)(1/hV - 1/ha) */
        J[1][1] = g / w + L / EA;
    }
}

/* Newton on (H, V) from a start near the solution, to rounding. */
static int polish(const mf_ref_line *l, double X, double Z, double *H, double *V, double J[2][2])
{
    double h = *H, v = *V, best = INFINITY;
    for (int it = 0; it < 30; it++) {
        double x, z, rx, rz, det, dh, dv;
        spans(l, h, v, &x, &z, J);
        rx = x - X;
        rz = z - Z;
        double r = hypot(rx, rz);
        if (!isfinite(r)) return MF_ENOCONVERGE;
        /* stop once the residual no longer falls: it is at rounding */
        if (r <= 1e-15 * l->L || (r >= best && best <= 1e-13 * l->L)) break;
        if (r < best) best = r;
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        dh = -(J[1][1] * rx - J[0][1] * rz) / det;
        dv = -(J[0][0] * rz - J[1][0] * rx) / det;
        h = h + dh > 0.0 ? h + dh : 0.25 * h; /* H stays positive */
        v += dv;
    }
    double x, z;
    spans(l, h, v, &x, &z, J);
    if (!(hypot(x - X, z - Z) <= 1e-13 * l->L)) return MF_ENOCONVERGE;
    *H = h;
    *V = v;
    return MF_OK;
}

/* A start from catenary.c: the laid solution when there is a seabed, else (or if it has none)
 * the suspended one. */
static int start(const mf_ref_line *l, double X, double Z, double *H, double *V)
{
    if (l->seabed) {
        mf_catenary_laid d;
        if (mf_catenary_laid_solve(l->L, l->w, l->EA, X, Z, &d) == MF_OK && d.H > 0.0) {
            *H = d.H;
            *V = d.VF;
            return MF_OK;
        }
    }
    mf_catenary c;
    int rc = mf_catenary_solve(l->L, l->w, l->EA, MF_LAW_HOOKE, X, Z, &c);
    if (rc != MF_OK) return rc;
    *H = c.H;
    *V = c.Va + l->w * l->L;
    return MF_OK;
}

int mf_ref_line_force(const mf_ref_line *line, const double anchor[3], const double fairlead[3],
                      mf_ref_line_state *out)
{
    const mf_ref_line *l = line;
    double d[3], X, Z, H = 0.0, V = 0.0, J[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    int rc;
    gsl_set_error_handler_off();
    if (!l || !anchor || !fairlead || !out || !(l->L > 0.0) || !(l->w > 0.0) || !(l->EA > 0.0) ||
        !isfinite(l->L) || !isfinite(l->w) || !isfinite(l->EA))
        return MF_EINPUT;
    for (int i = 0; i < 3; i++) {
        d[i] = fairlead[i] - anchor[i];
        if (!isfinite(d[i])) return MF_EINPUT;
    }
    X = hypot(d[0], d[1]);
    Z = d[2];
    if (!(X > 0.0) || (l->seabed && !(Z > 0.0))) return MF_EINPUT;
    memset(out, 0, sizeof *out);
    out->X = X;
    out->Z = Z;
    out->e_h[0] = d[0] / X;
    out->e_h[1] = d[1] / X;

    /* Slack on the seabed: at H = 0 the line hangs vertically over Ls with Z = Ls + w Ls^2/(2EA),
     * leaving L - Ls of reach on the seabed; a span within that reach keeps H = 0. */
    double Ls0 = 2.0 * Z / (1.0 + sqrt(1.0 + 2.0 * l->w * Z / l->EA));
    if (l->seabed && Ls0 < l->L && X <= l->L - Ls0) {
        out->regime = MF_REF_SLACK;
        out->V = l->w * Ls0;
        out->LB = l->L - Ls0;
        out->seabed_z = l->w * out->LB;
        out->flex[1][1] = (1.0 + out->V / l->EA) / l->w;
        out->K[2][2] = 1.0 / out->flex[1][1];
        out->fairlead[2] = -out->V;
        out->tension_fairlead = out->V;
        return MF_OK;
    }

    if ((rc = start(l, X, Z, &H, &V)) != MF_OK) return rc;
    if ((rc = polish(l, X, Z, &H, &V, J)) != MF_OK) return rc;
    out->H = H;
    out->V = V;
    if (lies(l, V)) {
        out->regime = MF_REF_TOUCHDOWN;
        out->LB = l->L - V / l->w;
        out->seabed_z = l->w * out->LB;
    } else {
        out->regime = MF_REF_SUSPENDED;
        out->Va = V - l->w * l->L;
    }
    memcpy(out->flex, J, sizeof out->flex);
    for (int i = 0; i < 3; i++) {
        double e_z = i == 2 ? 1.0 : 0.0;
        out->fairlead[i] = -(H * out->e_h[i] + V * e_z);
        out->anchor[i] = H * out->e_h[i] + out->Va * e_z;
    }
    out->tension_fairlead = hypot(H, V);
    out->tension_anchor = hypot(H, out->Va);

    /* K = e_h (H_X e_h + H_Z e_z)^T + e_z (V_X e_h + V_Z e_z)^T + (H/X)(I_h - e_h e_h^T), with
     * [H_X H_Z; V_X V_Z] = J^-1: X and Z change along e_h and e_z, e_h turns by (I_h - e_h
     * e_h^T)/X. */
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    double G[2][2] = {{J[1][1] / det, -J[0][1] / det}, {-J[1][0] / det, J[0][0] / det}};
    double u[2][3] = {{out->e_h[0], out->e_h[1], 0.0}, {0.0, 0.0, 1.0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double k = 0.0;
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    k += u[a][i] * G[a][b] * u[b][j];
            if (i < 2 && j < 2) k += H / X * ((i == j) - out->e_h[i] * out->e_h[j]);
            out->K[i][j] = k;
        }
    return MF_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The body. */

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static int body_valid(const mf_ref_body *b)
{
    if (!b || b->nline < 1 || b->nline > MF_REF_MAX_LINES || (b->fixed & ~(unsigned)MF_DOF_ALL))
        return 0;
    for (int k = 0; k < 6; k++)
        if (!isfinite(b->force[k])) return 0;
    return 1;
}

int mf_ref_body_force(const mf_ref_body *b, const double q[6], mf_ref_body_state *out)
{
    double R[3][3], dR[3][3][3];
    if (!body_valid(b) || !q || !out) return MF_EINPUT;
    for (int k = 0; k < 6; k++)
        if (!isfinite(q[k])) return MF_EINPUT;
    memset(out, 0, sizeof *out);
    memcpy(out->q, q, sizeof out->q);
    mf_body_rotation(q + 3, R, dR);
    for (int i = 0; i < b->nline; i++) {
        const double *o = b->offset[i];
        double a[3], p[3], r[3][3], m[3], Ke[3], aK[3];
        mf_ref_line_state *s = &out->line[i];
        for (int j = 0; j < 3; j++) {
            a[j] = R[j][0] * o[0] + R[j][1] * o[1] + R[j][2] * o[2];
            p[j] = q[j] + a[j];
            for (int k = 0; k < 3; k++) /* r[k] = dR/d(angle k) o */
                r[k][j] = dR[k][j][0] * o[0] + dR[k][j][1] * o[1] + dR[k][j][2] * o[2];
        }
        int rc = mf_ref_line_force(&b->line[i], b->anchor[i], p, s);
        if (rc != MF_OK) return rc;
        cross(a, s->fairlead, m);
        for (int j = 0; j < 3; j++) {
            out->force[j] += s->fairlead[j];
            out->force[3 + j] += m[j];
        }
        /* columns: translation j moves the fairlead by e_j, angle k by r[k] */
        for (int c = 0; c < 6; c++) {
            for (int j = 0; j < 3; j++)
                Ke[j] = c < 3 ? s->K[j][c]
                              : s->K[j][0] * r[c - 3][0] + s->K[j][1] * r[c - 3][1] +
                                    s->K[j][2] * r[c - 3][2];
            cross(a, Ke, aK);
            if (c >= 3) { /* the lever turns: -(dR o) x f */
                double rf[3];
                cross(r[c - 3], s->fairlead, rf);
                for (int j = 0; j < 3; j++)
                    aK[j] -= rf[j];
            }
            for (int j = 0; j < 3; j++) {
                out->K[j][c] += Ke[j];
                out->K[3 + j][c] += aK[j];
            }
        }
    }
    return MF_OK;
}

/* max over the free DOFs of |force + applied| over its row's scale. */
static double scaled_residual(const mf_ref_body *b, const mf_ref_body_state *s, double res[6])
{
    double R[3][3], sf = norm3(b->force), sm = norm3(b->force + 3), worst = 0.0;
    mf_body_rotation(s->q + 3, R, NULL);
    for (int i = 0; i < b->nline; i++) {
        double a[3];
        for (int j = 0; j < 3; j++)
            a[j] =
                R[j][0] * b->offset[i][0] + R[j][1] * b->offset[i][1] + R[j][2] * b->offset[i][2];
        double f = norm3(s->line[i].fairlead);
        sf += f;
        sm += norm3(a) * f;
    }
    for (int k = 0; k < 6; k++) {
        res[k] = s->force[k] + b->force[k];
        double scale = k < 3 ? sf : sm;
        if (!(b->fixed & (1u << k)) && scale > 0.0) worst = fmax(worst, fabs(res[k]) / scale);
    }
    return worst;
}

/* Solves K_ff dq_f = res_f on the free DOFs (dq = 0 on the held ones). */
static int newton_step(const mf_ref_body *b, const mf_ref_body_state *s, const double res[6],
                       double dq[6])
{
    int free_[6], n = 0, sign, rc;
    double A[36], rhs[6], x[6];
    for (int k = 0; k < 6; k++) {
        dq[k] = 0.0;
        if (!(b->fixed & (1u << k))) free_[n++] = k;
    }
    if (n == 0) return MF_OK;
    for (int i = 0; i < n; i++) {
        rhs[i] = res[free_[i]];
        for (int j = 0; j < n; j++)
            A[i * n + j] = s->K[free_[i]][free_[j]];
    }
    gsl_matrix_view Am = gsl_matrix_view_array(A, (size_t)n, (size_t)n);
    gsl_vector_view bv = gsl_vector_view_array(rhs, (size_t)n),
                    xv = gsl_vector_view_array(x, (size_t)n);
    gsl_permutation *perm = gsl_permutation_alloc((size_t)n);
    if (!perm) return MF_ENOMEM;
    rc = gsl_linalg_LU_decomp(&Am.matrix, perm, &sign);
    if (rc == GSL_SUCCESS) rc = gsl_linalg_LU_solve(&Am.matrix, perm, &bv.vector, &xv.vector);
    gsl_permutation_free(perm);
    if (rc != GSL_SUCCESS) return MF_ENOCONVERGE;
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i])) return MF_ENOCONVERGE;
        dq[free_[i]] = x[i];
    }
    return MF_OK;
}

int mf_ref_body_equilibrium(const mf_ref_body *b, const double q0[6], mf_ref_body_state *out)
{
    mf_ref_body_state trial;
    double res[6], dq[6], r;
    int rc;
    gsl_set_error_handler_off();
    if (!body_valid(b) || !q0 || !out) return MF_EINPUT;
    if ((rc = mf_ref_body_force(b, q0, out)) != MF_OK) return rc;
    r = scaled_residual(b, out, res);
    for (int it = 0; it < 100; it++) {
        if (r <= 1e-12) {
            out->iterations = it;
            out->residual = r;
            return MF_OK;
        }
        if ((rc = newton_step(b, out, res, dq)) != MF_OK) return rc;
        /* limit the step: 10 % of the shortest span in translation, 0.1 rad in rotation */
        double span = INFINITY, move = norm3(dq), turn = norm3(dq + 3), f = 1.0;
        for (int i = 0; i < b->nline; i++)
            span = fmin(span, hypot(out->line[i].X, out->line[i].Z));
        if (move > 0.1 * span) f = 0.1 * span / move;
        if (turn > 0.1) f = fmin(f, 0.1 / turn);
        int accepted = 0;
        for (int cut = 0; cut < 40 && !accepted; cut++) {
            double q[6], tres[6], g = ldexp(f, -cut); /* halved while it does not help */
            for (int k = 0; k < 6; k++)
                q[k] = out->q[k] + g * dq[k];
            if (mf_ref_body_force(b, q, &trial) != MF_OK) continue;
            double tr = scaled_residual(b, &trial, tres);
            /* near rounding the residual may not fall; accept the full step there */
            if (tr < r || (g == 1.0 && tr <= 1e-10)) {
                *out = trial;
                memcpy(res, tres, sizeof res);
                r = tr;
                accepted = 1;
            }
        }
        if (!accepted) break;
    }
    out->residual = r;
    return r <= 1e-12 ? MF_OK : MF_ENOCONVERGE;
}
