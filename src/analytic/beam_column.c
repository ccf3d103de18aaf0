/* Imperfect columns by shooting (beam_column.h). The state along s is y = (θ, θ', x, z) of the
 * inextensible elastica; with n the force that the part beyond s exerts on the part before it,
 * moment balance m' + r' × n = 0 and m = -EI θ' (about y, θ measured from x toward z) give
 *   EI θ'' = sin θ n_x - cos θ n_z,   x' = cos θ,   z' = sin θ.
 * Pinned column: n = -(P, Rz) before the mid-span load and -(P, Rz + Q) after it; the unknowns
 * θ(0), Rz meet θ'(1) = 0 (no moment at the roller) and z(1) = 0. Flagpole: n = (-P, Q), the tip
 * load, all along; the unknown θ'(0) meets θ'(1) = 0. */
#include "analytic/beam_column.h"
#include "analytic/analytic.h"
#include "mfrod.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

#define PI 3.14159265358979323846

typedef struct {
    mf_column_kind kind;
    double P, Q;
    double Rz;  /* pinned: the start reaction being tried */
    int beyond; /* pinned: past the mid-span load */
    int by_angle;  /* pinned: the unknowns are (Q, Rz), θ(0) = theta0 given */
    double theta0;
} column_par;

static int rhs(double s, const double y[], double dy[], void *vp)
{
    (void)s;
    const column_par *p = vp;
    double nx, nz;
    if (p->kind == MF_COLUMN_PINNED) {
        nx = -p->P;
        nz = -(p->Rz + (p->beyond ? p->Q : 0.0));
    } else {
        nx = -p->P;
        nz = p->Q;
    }
    dy[0] = y[1];
    dy[1] = sin(y[0]) * nx - cos(y[0]) * nz;
    dy[2] = cos(y[0]);
    dy[3] = sin(y[0]);
    return GSL_SUCCESS;
}

/* Integrates y from s = 0 to s = to (to <= 1), crossing the mid-span load of a pinned column. */
static int integrate(column_par *p, double y[4], double to)
{
    gsl_odeiv2_system sys = {rhs, NULL, 4, p};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-14, 1e-14);
    if (!d) return MF_ENOMEM;
    double s = 0.0;
    int rc = GSL_SUCCESS;
    p->beyond = 0;
    if (p->kind == MF_COLUMN_PINNED && to > 0.5) {
        rc = gsl_odeiv2_driver_apply(d, &s, 0.5, y);
        p->beyond = 1;
        gsl_odeiv2_driver_reset(d);
    }
    if (rc == GSL_SUCCESS) rc = gsl_odeiv2_driver_apply(d, &s, to, y);
    gsl_odeiv2_driver_free(d);
    return rc == GSL_SUCCESS ? MF_OK : MF_ENOCONVERGE;
}

static void start_state(const column_par *p, const double *u, double y[4])
{
    if (p->kind == MF_COLUMN_PINNED) {
        y[0] = u[0];
        y[1] = 0.0;
    } else {
        y[0] = 0.0;
        y[1] = u[0];
    }
    y[2] = y[3] = 0.0;
}

static int residual(const gsl_vector *u, void *vp, gsl_vector *f)
{
    column_par *p = vp;
    double un[2] = {gsl_vector_get(u, 0), u->size > 1 ? gsl_vector_get(u, 1) : 0.0}, y[4];
    if (p->by_angle) {
        p->Q = un[0];
        un[0] = p->theta0;
    }
    p->Rz = un[1];
    start_state(p, un, y);
    if (integrate(p, y, 1.0) != MF_OK) return GSL_EBADFUNC;
    gsl_vector_set(f, 0, y[1]);
    if (f->size > 1) gsl_vector_set(f, 1, y[3]);
    return GSL_SUCCESS;
}

/* The Jacobian by central differences with absolute steps: the unknowns' scales differ by many
 * orders (Rz ~ Q), so GSL's relative steps would be lost in the integration's rounding. */
static int jacobian(const gsl_vector *u, void *vp, gsl_matrix *J)
{
    size_t n = u->size;
    gsl_vector *up = gsl_vector_alloc(n), *fp = gsl_vector_alloc(n), *fm = gsl_vector_alloc(n);
    int rc = up && fp && fm ? GSL_SUCCESS : GSL_ENOMEM;
    for (size_t j = 0; j < n && rc == GSL_SUCCESS; j++) {
        double h = 1e-6;
        gsl_vector_memcpy(up, u);
        gsl_vector_set(up, j, gsl_vector_get(u, j) + h);
        rc = residual(up, vp, fp);
        gsl_vector_set(up, j, gsl_vector_get(u, j) - h);
        if (rc == GSL_SUCCESS) rc = residual(up, vp, fm);
        for (size_t i = 0; i < n && rc == GSL_SUCCESS; i++)
            gsl_matrix_set(J, i, j, (gsl_vector_get(fp, i) - gsl_vector_get(fm, i)) / (2.0 * h));
    }
    gsl_vector_free(up);
    gsl_vector_free(fp);
    gsl_vector_free(fm);
    return rc;
}

static int residual_jacobian(const gsl_vector *u, void *vp, gsl_vector *f, gsl_matrix *J)
{
    int rc = residual(u, vp, f);
    return rc == GSL_SUCCESS ? jacobian(u, vp, J) : rc;
}

static int fill(column_par *p, mf_column *out)
{
    double u[2] = {out->theta0, out->Rz}, y[4];
    p->Rz = out->Rz;
    start_state(p, u, y);
    if (integrate(p, y, 0.5) != MF_OK) return MF_ENOCONVERGE;
    out->x_mid = y[2];
    out->z_mid = y[3];
    start_state(p, u, y);
    if (integrate(p, y, 1.0) != MF_OK) return MF_ENOCONVERGE;
    out->x_end = y[2];
    out->z_end = y[3];
    out->theta_end = y[0];
    return MF_OK;
}

/* Newton (hybridsj) on the n unknowns u of p's boundary value problem from the guess in u:
 * MF_OK with u the root. */
static int root(column_par *p, double *u0, size_t n)
{
    gsl_multiroot_function_fdf fn = {residual, jacobian, residual_jacobian, n, p};
    gsl_vector *u = gsl_vector_alloc(n);
    gsl_multiroot_fdfsolver *solver =
        gsl_multiroot_fdfsolver_alloc(gsl_multiroot_fdfsolver_hybridsj, n);
    if (!u || !solver) {
        gsl_vector_free(u);
        gsl_multiroot_fdfsolver_free(solver);
        return MF_ENOMEM;
    }
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    for (size_t i = 0; i < n; i++)
        gsl_vector_set(u, i, u0[i]);
    int rc = gsl_multiroot_fdfsolver_set(solver, &fn, u) == GSL_SUCCESS ? GSL_CONTINUE : GSL_EFAILED;
    /* A start that is already the solution: hybridsj would report no progress. */
    if (rc == GSL_CONTINUE) rc = gsl_multiroot_test_residual(solver->f, 1e-13);
    for (int it = 0; it < 200 && rc == GSL_CONTINUE; it++) {
        if (gsl_multiroot_fdfsolver_iterate(solver) != GSL_SUCCESS) {
            rc = GSL_EFAILED;
            break;
        }
        rc = gsl_multiroot_test_residual(solver->f, 1e-13);
    }
    gsl_set_error_handler(old);
    for (size_t i = 0; rc == GSL_SUCCESS && i < n; i++)
        u0[i] = gsl_vector_get(solver->x, i);
    gsl_vector_free(u);
    gsl_multiroot_fdfsolver_free(solver);
    return rc == GSL_SUCCESS ? MF_OK : MF_ENOCONVERGE;
}

int mf_column_solve_from(mf_column_kind kind, double P, double Q, mf_column *out)
{
    column_par p = {kind, P, Q, 0.0, 0, 0, 0.0};
    size_t n = kind == MF_COLUMN_PINNED ? 2 : 1;
    double u[2] = {out->theta0, out->Rz};
    int status = root(&p, u, n);
    if (status == MF_OK) {
        out->theta0 = u[0];
        out->Rz = n > 1 ? u[1] : 0.0;
        status = fill(&p, out);
    }
    return status;
}

int mf_column_at_angle(double P, double theta0, double *Q, mf_column *c)
{
    column_par p = {MF_COLUMN_PINNED, P, *Q, 0.0, 0, 1, theta0};
    double u[2] = {*Q, c->Rz};
    int status = root(&p, u, 2);
    if (status != MF_OK) return status;
    *Q = u[0];
    c->theta0 = theta0;
    c->Rz = u[1];
    p.by_angle = 0;
    p.Q = *Q;
    return fill(&p, c);
}

/* Q(θ0) times sign for the minimizer, continued from the last solution (par). */
typedef struct {
    double P, sign, Q;
    mf_column c;
    int failed;
} limit_par;

static double limit_objective(double theta0, void *vp)
{
    limit_par *lp = vp;
    double Q = lp->Q;
    mf_column c = lp->c;
    if (mf_column_at_angle(lp->P, theta0, &Q, &c) != MF_OK) {
        lp->failed = 1;
        return GSL_NAN;
    }
    lp->Q = Q;
    lp->c = c;
    return lp->sign * Q;
}

int mf_column_limit(double P, double theta_lo, double theta_hi, double Q_guess, double Rz_guess,
                    double *theta_star, double *Q_star)
{
    /* A grid brackets the extreme (its sign is the guess's), Brent's minimizer closes in on it. */
    enum { GRID = 40 };
    limit_par lp = {P, Q_guess < 0 ? 1.0 : -1.0, Q_guess, {0, 0, 0, 0, 0, 0, 0}, 0};
    lp.c.Rz = Rz_guess;
    double best = GSL_POSINF, at = theta_lo, h = (theta_hi - theta_lo) / GRID;
    for (int i = 0; i <= GRID; i++) {
        double f = limit_objective(theta_lo + i * h, &lp);
        if (lp.failed) return MF_ENOCONVERGE;
        if (f < best) {
            best = f;
            at = theta_lo + i * h;
        }
    }
    if (at <= theta_lo || at >= theta_hi) return MF_ENOCONVERGE; /* no interior extreme */
    lp.failed = 0;
    limit_objective(at, &lp);
    gsl_function fn = {limit_objective, &lp};
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!m) return MF_ENOMEM;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int rc = gsl_min_fminimizer_set(m, &fn, at, at - h, at + h);
    for (int it = 0; it < 100 && rc == GSL_SUCCESS; it++) {
        rc = gsl_min_fminimizer_iterate(m);
        if (rc != GSL_SUCCESS || lp.failed) break;
        double a = gsl_min_fminimizer_x_lower(m), b = gsl_min_fminimizer_x_upper(m);
        if (gsl_min_test_interval(a, b, 1e-10, 0.0) == GSL_SUCCESS) break;
    }
    gsl_set_error_handler(old);
    *theta_star = gsl_min_fminimizer_x_minimum(m);
    *Q_star = lp.sign * gsl_min_fminimizer_f_minimum(m);
    gsl_min_fminimizer_free(m);
    return rc == GSL_SUCCESS && !lp.failed ? MF_OK : MF_ENOCONVERGE;
}

/* Past the buckling load the near-straight start would lead Newton to the unstable straight
 * branch: the buckled elastica of the perfect column (its end rotation for the pinned column,
 * its base curvature 2k√P for the flagpole, the half of a pinned column of length 2), turned to
 * the side Q pushes, is the guess when it deflects more than the previous step. */
static void buckled_guess(mf_column_kind kind, double P, double Q, mf_column *c)
{
    double pcr = kind == MF_COLUMN_PINNED ? PI * PI : 0.25 * PI * PI;
    mf_elastica_pinned e;
    if (Q == 0.0 || P <= pcr || mf_elastica_pinned_solve(P / pcr, &e) != 0) return;
    double g = kind == MF_COLUMN_PINNED ? e.alpha : 2.0 * e.k * sqrt(P);
    if (fabs(g) > fabs(c->theta0)) c->theta0 = copysign(g, Q);
}

int mf_column_solve(mf_column_kind kind, double P, double Q, int steps, mf_column *out)
{
    if (steps < 1) steps = 1;
    /* P = 0: the linear beam's start values (θ(0) = Q/16 and Rz = -Q/2 pinned; θ'(0) = Q for
     * the flagpole) are a close guess. */
    mf_column c = {0};
    c.theta0 = kind == MF_COLUMN_PINNED ? Q / 16.0 : Q;
    c.Rz = kind == MF_COLUMN_PINNED ? -0.5 * Q : 0.0;
    for (int k = 1; k <= steps; k++) {
        double Pk = P * (double)k / (double)steps;
        buckled_guess(kind, Pk, Q, &c);
        mf_column prev = c;
        int rc = mf_column_solve_from(kind, Pk, Q, &c);
        /* At (or very near) the critical load the imperfect column's response is of order Q^1/3,
         * not Q, and the near-straight start is outside Newton's reach: start from that size. */
        const double factor[] = {1.0, 3.0, 10.0, 30.0};
        for (int f = 0; f < 4 && rc != MF_OK && Q != 0.0; f++) {
            c = prev;
            c.theta0 = copysign(factor[f] * cbrt(fabs(Q)), Q);
            rc = mf_column_solve_from(kind, Pk, Q, &c);
        }
        if (rc != MF_OK) return rc;
    }
    *out = c;
    return MF_OK;
}

int mf_column_eval(mf_column_kind kind, double P, double Q, const mf_column *c, double s,
                   double *x, double *z, double *theta)
{
    column_par p = {kind, P, Q, c->Rz, 0, 0, 0.0};
    double u[2] = {c->theta0, c->Rz}, y[4];
    start_state(&p, u, y);
    if (s > 0 && integrate(&p, y, s) != MF_OK) return MF_ENOCONVERGE;
    *x = y[2];
    *z = y[3];
    *theta = y[0];
    return MF_OK;
}
