/* Arc length through a stage that changes rod.length (issues 11 and 13; src/solver/arclength.c
 * arc_apply, docs/stability.md "Path following"): the pinned column of EI = 1, EA = .inf under
 * the end thrust P = 1.5 π² (of its first length), buckled to +z and pushed back at mid-span by
 * a lateral load Q, is reeled in (rod.length 1 -> 0.9, the load kept at mid-span by
 * point_loads.0.s = L/2): the shorter column is the weaker against the push, and it snaps. The
 * reference is an elastica shot here, independently of the library (GSL's rk8pd on the half
 * column, θ' = -(Q/2) x - P z, θ(0) = θ0, x(0) = z(0) = 0, symmetry θ(L/2) = 0): the path's stage
 * parameter τ(θ0) found by the secant method at each θ0, the limit point the extreme of τ(θ0)
 * (Brent's minimizer, to rounding in τ). */
#include "support.h"

#include "mfrod.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define P_END (1.5 * PI * PI)
#define Q_BUCKLE 0.1 /* the lateral load that buckles the column to +z in the static steps */

/* A stage's path: L and Q linear in τ from (La, Qa) to (Lb, Qb). */
typedef struct {
    double La, Lb, Qa, Qb;
} path;

static double path_L(const path *p, double tau)
{
    return p->La + tau * (p->Lb - p->La);
}
static double path_Q(const path *p, double tau)
{
    return p->Qa + tau * (p->Qb - p->Qa);
}

typedef struct {
    double P, Q;
} column;

static int rhs(double s, const double y[], double f[], void *params)
{
    (void)s;
    const column *c = params;
    f[0] = -0.5 * c->Q * y[1] - c->P * y[2];
    f[1] = cos(y[0]);
    f[2] = sin(y[0]);
    return GSL_SUCCESS;
}

/* θ(L/2) of the half column shot from θ0 at τ; *z_mid its mid-span deflection. */
static double shoot(const path *p, double theta0, double tau, double *z_mid)
{
    column c = {P_END, path_Q(p, tau)};
    double L = path_L(p, tau), y[3] = {theta0, 0.0, 0.0}, s = 0.0;
    assert_true(L > 0.0);
    gsl_odeiv2_system sys = {rhs, NULL, 3, &c};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * L, 1e-13, 1e-13);
    assert_non_null(d);
    assert_int_equal(gsl_odeiv2_driver_apply(d, &s, 0.5 * L, y), GSL_SUCCESS);
    gsl_odeiv2_driver_free(d);
    if (z_mid) *z_mid = y[2];
    return y[0];
}

/* The root of θ(L/2) in one of (θ0, τ) with the other held (which = 0: in θ0 at tau, 1: in τ at
 * theta0), by the secant method from guess (first step h); *z_mid the deflection there. */
static double secant(const path *p, int which, double theta0, double tau, double guess, double h,
                     double *z_mid)
{
    double x0 = guess, x1 = guess + h;
    double f0 = which ? shoot(p, theta0, x0, NULL) : shoot(p, x0, tau, NULL);
    double f1 = which ? shoot(p, theta0, x1, z_mid) : shoot(p, x1, tau, z_mid);
    for (int k = 0; k < 60 && fabs(f1) > 1e-14 && x1 != x0; k++) {
        double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        x0 = x1;
        f0 = f1;
        x1 = x2;
        f1 = which ? shoot(p, theta0, x1, z_mid) : shoot(p, x1, tau, z_mid);
    }
    assert_true(fabs(f1) < 1e-12);
    return x1;
}

/* The stage parameter at which the column starting at θ0 is in equilibrium, from tau_guess. */
static double tau_at(const path *p, double theta0, double tau_guess, double *z_mid)
{
    return secant(p, 1, theta0, NAN, tau_guess, 1e-3, z_mid);
}

/* The start angle of the equilibrium at τ, from theta_guess. */
static double theta_at(const path *p, double tau, double theta_guess, double *z_mid)
{
    return secant(p, 0, NAN, tau, theta_guess, 1e-4, z_mid);
}

/* The path τ(θ0) on a grid of θ0 from the +z branch at τ = 0 (θ0 = 1.72) down to theta_end,
 * continued from point to point. */
enum { GRID = 200 };
typedef struct {
    path p;
    int n;
    double theta[GRID], tau[GRID], z[GRID];
} reference;

static void reference_build(reference *r, const path *p, double theta_end)
{
    r->p = *p;
    r->n = 0;
    double h = (1.72 - theta_end) / (GRID - 1);
    for (int i = 0; i < GRID; i++) {
        double g = i == 0 ? 0.0 : i == 1 ? r->tau[0] : 2.0 * r->tau[i - 1] - r->tau[i - 2];
        r->theta[i] = 1.72 - h * i;
        r->tau[i] = tau_at(p, r->theta[i], g, &r->z[i]);
        r->n++;
    }
    for (int i = 0; i + 1 < r->n; i++)
        assert_true(r->z[i] > r->z[i + 1]); /* z(θ0) monotonic: it has an inverse */
}

typedef struct {
    const reference *r;
    double guess;
} fold_ctx;

static double minus_tau(double theta0, void *params)
{
    fold_ctx *c = params;
    return -tau_at(&c->r->p, theta0, c->guess, NULL);
}

static double plus_tau(double theta0, void *params)
{
    return -minus_tau(theta0, params);
}

/* The extreme of τ(θ0) at grid point i (a maximum when sign = 1): Brent's minimizer on the
 * bracket of its neighbours, to 1e-9 in θ0 (τ is flat there: to rounding). *theta gets θ0. */
static double reference_fold(const reference *r, int i, int sign, double *theta)
{
    fold_ctx c = {r, r->tau[i]};
    gsl_function f = {sign > 0 ? minus_tau : plus_tau, &c};
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    assert_non_null(m);
    assert_int_equal(gsl_min_fminimizer_set(m, &f, r->theta[i], r->theta[i + 1], r->theta[i - 1]),
                     GSL_SUCCESS);
    for (int k = 0; k < 100; k++) {
        gsl_min_fminimizer_iterate(m);
        double a = gsl_min_fminimizer_x_lower(m), b = gsl_min_fminimizer_x_upper(m);
        if (b - a < 1e-9) break;
    }
    *theta = gsl_min_fminimizer_x_minimum(m);
    double tau = -sign * gsl_min_fminimizer_f_minimum(m);
    gsl_min_fminimizer_free(m);
    return tau;
}

/* The grid's extremes of τ in order: folds[k] the grid index. */
static int reference_folds(const reference *r, int *folds, int cap)
{
    int n = 0;
    for (int i = 1; i + 1 < r->n && n < cap; i++)
        if ((r->tau[i] - r->tau[i - 1]) * (r->tau[i + 1] - r->tau[i]) < 0.0) folds[n++] = i;
    return n;
}

/* The reference τ at mid-span deflection z (on the grid's range), by the secant method in θ0
 * from the grid's bracket. */
static double reference_tau(const reference *r, double z)
{
    if (z > r->z[0] || z < r->z[r->n - 1]) return NAN;
    int i = 0;
    while (i < r->n - 2 && r->z[i + 1] > z)
        i++;
    double a0 = r->theta[i], a1 = r->theta[i + 1], f0 = r->z[i] - z, f1 = r->z[i + 1] - z;
    double tau = r->tau[i + 1], zm;
    for (int k = 0; k < 40 && fabs(f1) > 1e-14 && a1 != a0; k++) {
        double a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
        tau = tau_at(&r->p, a2, tau, &zm);
        a0 = a1;
        f0 = f1;
        a1 = a2;
        f1 = zm - z;
    }
    assert_true(fabs(f1) < 1e-12);
    return tau;
}

/* The column under `control` on `nodes` nodes, evenly spread, or when nodes < 0 on -nodes graded
 * positions (s = ξ - sin(2πξ)/(4π): half the mean spacing at the ends, 1.5 times it at
 * mid-span, mid-span a node), through `stages`. */
static mf_solver_handle *payout_column(const char *control, int nodes, const char *stages, int *rc,
                                       mf_model_handle **mh)
{
    char disc[2048], rest[3072], yaml[3584];
    int k = snprintf(disc, sizeof disc, "{nodes: %d}", nodes);
    if (nodes < 0) {
        k = snprintf(disc, sizeof disc, "{positions: [");
        for (int i = 0; i < -nodes; i++) {
            double xi = (double)i / (-nodes - 1);
            double s = i == -nodes - 1 ? 1.0 : xi - sin(2.0 * PI * xi) / (4.0 * PI);
            k += snprintf(disc + k, sizeof disc - (size_t)k, "%s%.17g", i ? ", " : "", s);
        }
        k += snprintf(disc + k, sizeof disc - (size_t)k, "]}");
    }
    assert_true(k < (int)sizeof disc);
    snprintf(rest, sizeof rest,
             "discretization: %s\n"
             "analysis: {control: %s}\n"
             "stages: %s\n",
             disc, control, stages);
    mf_test_pinned_column(yaml, sizeof yaml, P_END, Q_BUCKLE, rest);
    mf_error err;
    *mh = mf_model_from_string(yaml, "payout.yaml", &err);
    assert_non_null(*mh);
    mf_solver_handle *s = mf_solver_create(*mh, &err);
    assert_non_null(s);
    *rc = mf_solver_solve(s, &err);
    return s;
}

/* The mid-span deflection of step k of a column of length L. */
static double mid_z(const mf_solver_handle *s, int k, double L)
{
    mf_error err;
    mf_field_view v;
    assert_int_equal(mf_solver_nodes(s, k, &v, &err), MF_OK);
    assert_true(v.n % 2 == 1 && fabs(v.s[v.n / 2] - 0.5 * L) < 1e-12);
    return v.z[v.n / 2];
}

/* The stage's steps: the first limit point's τ, the count of limit points and of steps with τ
 * falling; the largest distance in τ of a point from the reference path at its deflection (on
 * the grid), and past the grid (on the far branch after the second limit point) the largest
 * distance in z from the reference's at its τ, continued in τ from the grid's last point. */
typedef struct {
    int n, folds, falling, compared, far, snaps;
    double tau_limit, worst, worst_far;
} traced;

static traced trace(const mf_solver_handle *s, int stage, const reference *r)
{
    traced t = {0};
    t.tau_limit = NAN;
    mf_error err;
    t.n = mf_solver_nsteps(s, &err);
    double theta = r->theta[r->n - 1], tau_ref = r->tau[r->n - 1];
    for (int k = 0; k < t.n; k++) {
        mf_step_info in, prev;
        assert_int_equal(mf_solver_step(s, k, &in, &err), MF_OK);
        if (in.stage != stage) continue;
        if (in.critical == 2 && t.folds++ == 0) t.tau_limit = in.critical_stage_parameter;
        if (in.snap_through) t.snaps++;
        assert_int_equal(mf_solver_step(s, k - 1, &prev, &err), MF_OK);
        if (prev.stage == stage && in.stage_parameter < prev.stage_parameter) t.falling++;
        double tau = in.stage_parameter, z = mid_z(s, k, path_L(&r->p, tau));
        if (t.folds >= 2 && tau > r->tau[r->n - 1]) {
            double zr = NAN;
            int m = (int)ceil((tau - tau_ref) / 0.05);
            for (int j = 1; j <= m; j++)
                theta = theta_at(&r->p, tau_ref + (tau - tau_ref) * j / m, theta, &zr);
            if (m < 1) theta = theta_at(&r->p, tau, theta, &zr);
            tau_ref = tau;
            t.far++;
            t.worst_far = fmax(t.worst_far, fabs(z - zr) / path_L(&r->p, tau));
            continue;
        }
        double tr = reference_tau(r, z);
        if (isnan(tr)) continue;
        t.compared++;
        t.worst = fmax(t.worst, fabs(tau - tr));
    }
    return t;
}

/* The stages of the column reeled in at a fixed push. */
#define REEL_IN                                                                                    \
    "[{steps: 4, set: {point_loads.0.force: [0, 0, -4]}},"                                         \
    " {steps: 10, set: {rod.length: 0.9, point_loads.0.s: 0.45}}]"

/* Issue 13: the column reeled in at a fixed push Q = -4 (stage 1 brings it from Q_BUCKLE at
 * L = 1; stage 2 takes L to 0.9). Load control cannot pass the limit point, where the push is
 * the shortened column's snap load: under auto the stage hands over to arc length, which (a)
 * locates the limit at the reference's τ* to 1e-4 (the length there, L*, to 1e-5), (b) follows
 * the reference path, the unstable part past the limit included (τ falling: the column's middle
 * equilibrium between its +z shape and the straight one, which the longer column has), to 1e-4
 * in τ at each point's mid-span deflection. That path never comes back to the stage's end (the
 * far branch, bent with the push, is not on it), so the run ends there, honestly: exit 2,
 * limit_point. */
static void reeled_in_column_should_snap_at_the_shooting_limit(void **state)
{
    (void)state;
    static reference r;
    path p = {1.0, 0.9, -4.0, -4.0};
    reference_build(&r, &p, 0.40);
    int folds[4], nf = reference_folds(&r, folds, 4);
    assert_true(nf >= 1);
    double theta_star, tau_star = reference_fold(&r, folds[0], 1, &theta_star);
    print_message("reference: limit at τ* = %.12f (L* = %.10f, θ0* = %.8f)\n", tau_star,
                  path_L(&p, tau_star), theta_star);
    assert_true(tau_star > 0.1 && tau_star < 0.9);
    int rc;
    mf_model_handle *m;
    mf_solver_handle *s = payout_column("auto", 41, REEL_IN, &rc, &m);
    mf_error err;
    mf_solution_info info;
    assert_int_equal(mf_solver_info(s, &info, &err), MF_OK);
    traced t = trace(s, 2, &r);
    print_message("auto 41 nodes: rc %d (%s), %d steps (%d with τ falling), limit τ %.10f vs "
                  "%.10f (error %.2e), %d points compared, largest τ error %.2e\n",
                  rc, info.failure_kind ? info.failure_kind : "-", t.n, t.falling, t.tau_limit,
                  tau_star, t.tau_limit - tau_star, t.compared, t.worst);
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_string_equal(info.failure_kind, "limit_point");
    assert_int_equal(info.failure_stage, 2);
    assert_true(fabs(t.tau_limit - tau_star) < 1e-4);
    assert_true(fabs(path_L(&p, t.tau_limit) - path_L(&p, tau_star)) < 1e-5);
    assert_true(t.falling >= 3);
    assert_true(t.compared >= 8);
    assert_true(t.worst < 1e-4);
    mf_solver_destroy(s);
    mf_model_destroy(m);
}

/* Under load control the same reeled-in column stops at the limit point: the step of the pay-in
 * stage that would pass τ* = 0.6425 (the seventh, to τ = 0.7) does not converge, classified
 * limit_point, exit 2, the steps before it kept (all stable, on the +z branch). */
static void load_control_should_stop_reeling_in_at_the_limit(void **state)
{
    (void)state;
    int rc;
    mf_model_handle *m;
    mf_solver_handle *s = payout_column("load", 41, REEL_IN, &rc, &m);
    mf_error err;
    mf_solution_info info;
    assert_int_equal(mf_solver_info(s, &info, &err), MF_OK);
    print_message("load control: rc %d, %s at stage %d step %d\n", rc,
                  info.failure_kind ? info.failure_kind : "-", info.failure_stage,
                  info.failure_step);
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_string_equal(info.failure_kind, "limit_point");
    assert_int_equal(info.failure_stage, 2);
    assert_int_equal(info.failure_step, 7);
    for (int k = 0; k < info.nsteps; k++) {
        mf_step_info in;
        assert_int_equal(mf_solver_step(s, k, &in, &err), MF_OK);
        assert_int_equal(in.stable, 1);
        double L = in.stage == 2 ? 1.0 - 0.1 * in.stage_parameter : 1.0;
        assert_true(mid_z(s, k, L) > 0.0);
        if (in.stage == 2) assert_true(in.stage_parameter < 0.6425);
    }
    mf_solver_destroy(s);
    mf_model_destroy(m);
}

/* The column reeled in while the push grows (one stage: rod.length 1 -> 0.9, point_loads.0.s
 * with it, Q from Q_BUCKLE to -40): the limit comes at τ* = 0.174 where the same push at the
 * fixed length (the column's snap load Q* = -8.218 of tests/test_arclength.c) would come at
 * 0.207, so the length's part of ∂R/∂τ is what places it. Under auto (load control to the limit,
 * then arc length) and under arc_length: (a) the limit at the reference's τ* to 1e-4, (b) every
 * point of the stage on the reference path to 1e-4 in τ at its deflection (the unstable part, τ
 * falling back past the stage's start to the second fold at τ = -0.265, and the far branch up to
 * θ0 = -1.6), (c) the stage ends stable on the far branch at τ = 1 and L = 0.9 with the
 * reference's deflection to 1e-5 L, exit 0, one snap-through record. On 41 and 81 even nodes and
 * on 41 graded positions (scaled with the length: mf_model_scale_positions). */
static void reeled_in_column_should_snap_through_to_the_far_branch(void **state)
{
    (void)state;
    static reference r;
    path p = {1.0, 0.9, Q_BUCKLE, -40.0};
    reference_build(&r, &p, -1.6);
    int folds[4], nf = reference_folds(&r, folds, 4);
    assert_int_equal(nf, 2);
    double theta_star, tau_star = reference_fold(&r, folds[0], 1, &theta_star), theta_2;
    double tau_2 = reference_fold(&r, folds[1], -1, &theta_2);
    /* The far branch at τ = 1, continued in τ from the grid's last point. */
    double theta = r.theta[r.n - 1], z_end = NAN;
    for (int k = 0; k <= 40; k++) {
        double tau = r.tau[r.n - 1] + (1.0 - r.tau[r.n - 1]) * k / 40.0;
        theta = theta_at(&p, tau, theta, &z_end);
    }
    print_message("reference: limit at τ* = %.12f (L* = %.10f, Q* = %.8f, θ0* = %.8f), second fold "
                  "at %.10f (θ0 = %.6f); at τ = 1 θ0 = %.8f, mid-span z = %.10f\n",
                  tau_star, path_L(&p, tau_star), path_Q(&p, tau_star), theta_star, tau_2, theta_2,
                  theta, z_end);
    double fixed_length = (-8.2182 - Q_BUCKLE) / (p.Qb - p.Qa);
    assert_true(fabs(fixed_length - tau_star) > 0.02);
    static const struct {
        const char *control;
        int nodes;
    } cases[] = {{"auto", 41}, {"arc_length", 41}, {"auto", 81}, {"auto", -41}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int rc;
        mf_model_handle *m;
        mf_solver_handle *s =
            payout_column(cases[c].control, cases[c].nodes,
                          "[{steps: 10, set: {rod.length: 0.9, point_loads.0.s: 0.45, "
                          "point_loads.0.force: [0, 0, -40]}}]",
                          &rc, &m);
        mf_error err;
        mf_solution_info info;
        assert_int_equal(mf_solver_info(s, &info, &err), MF_OK);
        traced t = trace(s, 1, &r);
        mf_step_info last;
        assert_int_equal(mf_solver_step(s, t.n - 1, &last, &err), MF_OK);
        double z = mid_z(s, t.n - 1, 0.9);
        print_message("%-10s %d nodes%s: rc %d, %d steps (%d with τ falling, %d limit points), "
                      "limit τ %.10f (error %.2e), %d points compared, largest τ error %.2e, %d "
                      "on the far branch, largest z error %.2e L; end τ %.17g, stable %d, z "
                      "%.10f (error %.2e)\n",
                      cases[c].control, abs(cases[c].nodes), cases[c].nodes < 0 ? " graded" : "",
                      rc, t.n, t.falling, t.folds, t.tau_limit, t.tau_limit - tau_star, t.compared,
                      t.worst, t.far, t.worst_far, last.stage_parameter, last.stable, z, z - z_end);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(info.converged, 1);
        assert_true(fabs(t.tau_limit - tau_star) < 1e-4);
        assert_true(t.folds >= 2);
        assert_true(t.falling >= 3);
        assert_true(t.compared >= 6);
        assert_true(t.worst < 1e-4);
        assert_true(t.far >= 3);
        assert_true(t.worst_far < 1e-5);
        assert_int_equal(t.snaps, 1);
        assert_true(last.stage_parameter == 1.0);
        assert_int_equal(last.stable, 1);
        assert_true(fabs(z - z_end) < 1e-5 * 0.9);
        mf_solver_destroy(s);
        mf_model_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reeled_in_column_should_snap_at_the_shooting_limit),
        cmocka_unit_test(load_control_should_stop_reeling_in_at_the_limit),
        cmocka_unit_test(reeled_in_column_should_snap_through_to_the_far_branch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
