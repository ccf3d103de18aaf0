/* Arc-length continuation (src/solver/arclength.c, docs/stability.md "Path following"): the
 * snap-through of a buckled pinned column pushed back at mid-span past its limit load, against
 * the shooting reference of src/analytic/beam_column.c traced in the start angle θ0 at fixed P
 * (mf_column_at_angle, mf_column_limit: the limit load Q* as the extreme of Q(θ0)); and arc length
 * in the static stage on a path without a limit, against load control. */
#include "support.h"

#include "mfrod.h"
#include "analytic/beam_column.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846
#define Q0 0.1 /* the lateral load that buckles the column to +z in the static steps */

/* The reference: Q(θ0) and z(1/2)(θ0) of the pinned column at P on a grid of θ0 (each solve
 * continued from the one before), for the inverse z -> θ0 -> Q. */
enum { GRID = 90 };
typedef struct {
    double P, theta[GRID + 1], Q[GRID + 1], Rz[GRID + 1], z[GRID + 1];
    double theta_star, Q_star;
} reference;

static void reference_build(reference *r, double P)
{
    r->P = P;
    /* From the column buckled under a small Q (θ0 = 1.72) down toward the straight one. */
    double Q = 0.01;
    mf_column c;
    assert_int_equal(mf_column_solve(MF_COLUMN_PINNED, P, Q, 50, &c), MF_OK);
    mf_column start = c;
    int i0 = (int)(c.theta0 / 1.78 * (GRID + 1)) - 1;
    for (int i = 0; i <= GRID; i++)
        r->theta[i] = 1.78 * (double)(i + 1) / (GRID + 1); /* 0.02 .. 1.78 */
    for (int dir = -1; dir <= 1; dir += 2) {
        c = start;
        Q = 0.01;
        for (int i = dir < 0 ? i0 : i0 + 1; i >= 0 && i <= GRID; i += dir) {
            assert_int_equal(mf_column_at_angle(P, r->theta[i], &Q, &c), MF_OK);
            r->Q[i] = Q;
            r->Rz[i] = c.Rz;
            r->z[i] = c.z_mid;
        }
    }
    for (int i = 0; i < GRID; i++)
        assert_true(r->z[i] < r->z[i + 1]); /* z(θ0) monotonic: it has an inverse */
    assert_int_equal(mf_column_limit(P, 0.5, 1.7, -1.0, r->Rz[27], &r->theta_star, &r->Q_star),
                     MF_OK);
}

/* The reference lateral load at mid-span deflection z (either sign: Q(-z) = -Q(z) by symmetry),
 * by the secant method in θ0 from the grid's bracket. */
static double reference_Q(const reference *r, double z)
{
    double a = fabs(z), sign = z < 0 ? -1.0 : 1.0;
    if (a > r->z[GRID]) return NAN; /* past the grid (θ0 > 1.78): not compared here */
    int i = 0;
    while (i < GRID - 1 && r->z[i + 1] < a)
        i++;
    double t0 = r->theta[i], t1 = r->theta[i + 1], f0 = r->z[i] - a, f1 = r->z[i + 1] - a;
    double Q = r->Q[i];
    mf_column c = {0};
    c.Rz = r->Rz[i];
    for (int k = 0; k < 40 && fabs(f1) > 1e-14; k++) {
        double t2 = t1 - f1 * (t1 - t0) / (f1 - f0);
        assert_int_equal(mf_column_at_angle(r->P, t2, &Q, &c), MF_OK);
        t0 = t1;
        f0 = f1;
        t1 = t2;
        f1 = c.z_mid - a;
    }
    assert_true(fabs(f1) < 1e-12);
    mf_column_at_angle(r->P, t1, &Q, &c);
    return sign * Q;
}

/* The pinned column of L = EI = 1, EA = .inf under P = 1.5 Pcr and Q0 at mid-span (static
 * steps), then a stage of 10 steps moving the mid-span load to q_end. */
static mf_solver_handle *snap_column(const char *control, int nodes, double q_end, int *rc,
                                     mf_model_handle **mh)
{
    char rest[512], yaml[1024];
    snprintf(rest, sizeof rest,
             "discretization: {nodes: %d}\n"
             "analysis: {control: %s}\n"
             "stages: [{steps: 10, set: {point_loads.0.force: [0, 0, %.17g]}}]\n",
             nodes, control, q_end);
    mf_test_pinned_column(yaml, sizeof yaml, 1.5 * PI * PI, Q0, rest);
    mf_error err;
    *mh = mf_model_from_string(yaml, "snap.yaml", &err);
    assert_non_null(*mh);
    mf_solver_handle *s = mf_solver_create(*mh, &err);
    assert_non_null(s);
    *rc = mf_solver_solve(s, &err);
    return s;
}

static double mid_z(const mf_solver_handle *s, int k)
{
    mf_error err;
    mf_field_view v;
    assert_int_equal(mf_solver_nodes(s, k, &v, &err), MF_OK);
    assert_true(v.n % 2 == 1 && fabs(v.s[v.n / 2] - 0.5) < 1e-12);
    return v.z[v.n / 2];
}

/* Issue 11 item 2: under auto the column is load-stepped to its limit load, then followed by arc
 * length over it, through the unstable part (where Q falls back and changes sign) to the far
 * branch and on to the stage's end: (a) the limit point located where dτ/ds changes sign is Q* of
 * the shooting reference to 1e-4; (b) every point of the stage is on the reference path Q(z_mid)
 * to 1e-4 Q*; (c) the run ends stable on the far branch (deflection < 0), exit 0, with one
 * snap-through record from the last stable point before the limit to the first stable one past
 * it. The same under arc_length at 41 nodes. */
static void snap_through_should_follow_the_shooting_path(void **state)
{
    (void)state;
    static reference ref;
    reference_build(&ref, 1.5 * PI * PI);
    double q_end = 1.5 * ref.Q_star;
    print_message("reference: limit load Q* = %.12f at θ0* = %.10f (P = 1.5 Pcr)\n", ref.Q_star,
                  ref.theta_star);
    static const struct {
        const char *control;
        int nodes;
    } cases[] = {{"auto", 41}, {"auto", 161}, {"arc_length", 41}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int rc;
        mf_model_handle *m;
        mf_solver_handle *s = snap_column(cases[c].control, cases[c].nodes, q_end, &rc, &m);
        mf_error err;
        assert_int_equal(rc, MF_OK);
        int n = mf_solver_nsteps(s, &err), folds = 0, snaps = 0, falling = 0, compared = 0;
        double tau_limit = NAN, worst = 0.0;
        for (int k = 0; k < n; k++) {
            mf_step_info in;
            assert_int_equal(mf_solver_step(s, k, &in, &err), MF_OK);
            if (in.stage == 0) continue;
            if (in.critical == 2 && folds++ == 0) tau_limit = in.critical_stage_parameter;
            if (in.snap_through) {
                snaps++;
                mf_step_info from;
                assert_int_equal(mf_solver_step(s, in.snap_from_step, &from, &err), MF_OK);
                assert_int_equal(from.stable, 1);
                assert_true(mid_z(s, in.snap_from_step) > 0.0);
                assert_true(from.stage_parameter <= in.snap_stage_parameter);
                assert_int_equal(in.stable, 1);
                assert_true(mid_z(s, k) < 0.0);
                /* the far branch's equilibrium at the limit load itself */
                assert_true(in.stage_parameter == in.snap_stage_parameter);
                assert_true(fabs(in.snap_stage_parameter - tau_limit) < 1e-15);
            }
            mf_step_info prev;
            mf_solver_step(s, k - 1, &prev, &err);
            if (prev.stage == 1 && in.stage_parameter < prev.stage_parameter) falling++;
            /* (b) on the reference path, the unstable part included */
            double Q = Q0 + in.stage_parameter * (q_end - Q0), z = mid_z(s, k);
            double Qr = reference_Q(&ref, z), e = fabs(Q - Qr) / fabs(ref.Q_star);
            if (isnan(Qr)) continue;
            compared++;
            if (e > worst) worst = e;
        }
        /* (a) the limit load */
        double Q_limit = Q0 + tau_limit * (q_end - Q0);
        double e_limit = fabs(Q_limit - ref.Q_star) / fabs(ref.Q_star);
        mf_step_info last;
        assert_int_equal(mf_solver_step(s, n - 1, &last, &err), MF_OK);
        print_message("%-10s %3d nodes: %d steps (%d with the stage parameter falling), limit load "
                      "%.10f vs %.10f (relative error %.2e), path vs reference at the same "
                      "deflection: largest error %.2e Q*; end deflection %.6f, stable %d\n",
                      cases[c].control, cases[c].nodes, n, falling, Q_limit, ref.Q_star, e_limit,
                      worst, mid_z(s, n - 1), last.stable);
        /* The end, past the grid: its deflection against the reference's at Q_end (by symmetry,
         * the column at -Q_end from the grid's last point). */
        mf_column far;
        far.theta0 = ref.theta[GRID];
        far.Rz = ref.Rz[GRID];
        assert_int_equal(mf_column_solve_from(MF_COLUMN_PINNED, ref.P, -q_end, &far), MF_OK);
        print_message("  %d points compared; end deflection %.10f, reference %.10f (error %.2e)\n",
                      compared, mid_z(s, n - 1), -far.z_mid, mid_z(s, n - 1) + far.z_mid);
        assert_true(fabs(mid_z(s, n - 1) + far.z_mid) < 1e-4);
        assert_true(compared >= 10);
        assert_true(folds >= 2); /* the limit, and the turn back at +|Q*| on the unstable part */
        assert_true(falling >= 3);
        assert_true(e_limit < 1e-4);
        assert_true(worst < 1e-4);
        /* (c) */
        assert_int_equal(snaps, 1);
        assert_int_equal(last.stable, 1);
        assert_true(fabs(last.stage_parameter - 1.0) < 1e-15);
        assert_true(mid_z(s, n - 1) < 0.0);
        mf_solution_info info;
        assert_int_equal(mf_solver_info(s, &info, &err), MF_OK);
        assert_int_equal(info.converged, 1);
        char *json = mf_solver_json(s, &err);
        assert_non_null(json);
        assert_non_null(strstr(json, "\"snap_through\": {\"from_step\": "));
        mf_free(json);
        mf_solver_destroy(s);
        mf_model_destroy(m);
    }
}

/* Under load control the same column stops at the limit point: the stage's step that would pass
 * it does not converge, classified limit_point, exit 2, the steps before it kept (all stable, on
 * the +z branch). */
static void load_control_should_stop_at_the_limit_point(void **state)
{
    (void)state;
    int rc;
    mf_model_handle *m;
    mf_solver_handle *s = snap_column("load", 41, 1.5 * -8.2182, &rc, &m);
    mf_error err;
    assert_int_equal(rc, MF_ENOCONVERGE);
    mf_solution_info info;
    assert_int_equal(mf_solver_info(s, &info, &err), MF_OK);
    assert_string_equal(info.failure_kind, "limit_point");
    assert_int_equal(info.failure_stage, 1);
    assert_int_equal(info.failure_step, 7); /* τ = 0.7: Q = -8.6 past Q* = -8.218 */
    for (int k = 0; k < info.nsteps; k++) {
        mf_step_info in;
        assert_int_equal(mf_solver_step(s, k, &in, &err), MF_OK);
        assert_int_equal(in.stable, 1);
        assert_true(mid_z(s, k) > 0.0);
    }
    mf_solver_destroy(s);
    mf_model_destroy(m);
}

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Arc length in the static stage on a path with no limit (a cantilever of L = EI = 1 under a tip
 * load of 5 EI/L², rotating its tip by about 1 rad): its last step lands on τ = 1 with the
 * equilibrium load control finds, every node within 1e-9 L. Prints the time per recorded step of
 * each (docs/benchmarks.md). */
static void static_arc_length_should_land_where_load_control_does(void **state)
{
    (void)state;
    static const int nodes[] = {41, 161};
    for (int i = 0; i < 2; i++) {
        mf_field_view v[2];
        mf_solver_handle *s[2];
        mf_model_handle *m[2];
        double per_step[2];
        int steps[2];
        for (int c = 0; c < 2; c++) {
            char yaml[512];
            snprintf(yaml, sizeof yaml,
                     "rod: {length: 1, EI: 1, EA: 1.0e6}\n"
                     "ends:\n"
                     "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                     "  end: {force: [0, 0, -5]}\n"
                     "discretization: {nodes: %d}\n"
                     "analysis: {control: %s}\n",
                     nodes[i], c ? "arc_length" : "load");
            mf_error err;
            m[c] = mf_model_from_string(yaml, "cantilever.yaml", &err);
            assert_non_null(m[c]);
            s[c] = mf_solver_create(m[c], &err);
            assert_non_null(s[c]);
            double t0 = seconds();
            assert_int_equal(mf_solver_solve(s[c], &err), MF_OK);
            steps[c] = mf_solver_nsteps(s[c], &err);
            per_step[c] = (seconds() - t0) / steps[c];
            mf_step_info last;
            assert_int_equal(mf_solver_step(s[c], steps[c] - 1, &last, &err), MF_OK);
            assert_true(last.stage_parameter == 1.0 && last.load_factor == 1.0);
            assert_int_equal(last.stable, 1);
            assert_int_equal(mf_solver_nodes(s[c], steps[c] - 1, &v[c], &err), MF_OK);
        }
        double worst = 0.0;
        for (int j = 0; j < v[0].n; j++)
            worst = fmax(worst, fmax(fabs(v[0].x[j] - v[1].x[j]), fabs(v[0].z[j] - v[1].z[j])));
        print_message("cantilever %d nodes: load control %d steps (%.3g ms each), arc length %d "
                      "(%.3g ms each); tip (%.9f, %.9f), largest difference %.2e\n",
                      nodes[i], steps[0], 1e3 * per_step[0], steps[1], 1e3 * per_step[1],
                      v[0].x[v[0].n - 1], v[0].z[v[0].n - 1], worst);
        assert_true(steps[1] >= 2);
        assert_true(v[0].z[v[0].n - 1] < -0.5); /* a large deflection */
        assert_true(worst < 1e-9);
        for (int c = 0; c < 2; c++) {
            mf_solver_destroy(s[c]);
            mf_model_destroy(m[c]);
        }
    }
}

/* Arc length in a later stage that moves a held end (a catenary of 100 m, EA = 1e7 N, 100 N/m,
 * its end carried from x = 80 to 84 in 4 steps): τ moves the end's target, the end conditions'
 * rows carry ∂R/∂τ; the stage lands on τ = 1 where load control does, every node within 1e-9 L,
 * and the end is at x = 84. */
static void staged_arc_length_should_land_where_load_control_does(void **state)
{
    (void)state;
    mf_field_view v[2];
    mf_solver_handle *s[2];
    mf_model_handle *m[2];
    int steps[2];
    for (int c = 0; c < 2; c++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 100, EA: 1.0e7, weight: 100}\n"
                 "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
                 "discretization: {nodes: 41}\n"
                 "analysis: {steps: 2, control: %s}\n"
                 "stages: [{steps: 4, set: {ends.end.position: [84, 0, 0]}}]\n",
                 c ? "arc_length" : "load");
        mf_error err;
        m[c] = mf_model_from_string(yaml, "staged.yaml", &err);
        assert_non_null(m[c]);
        s[c] = mf_solver_create(m[c], &err);
        assert_non_null(s[c]);
        assert_int_equal(mf_solver_solve(s[c], &err), MF_OK);
        steps[c] = mf_solver_nsteps(s[c], &err);
        mf_step_info last;
        assert_int_equal(mf_solver_step(s[c], steps[c] - 1, &last, &err), MF_OK);
        assert_int_equal(last.stage, 1);
        assert_true(last.stage_parameter == 1.0);
        assert_int_equal(mf_solver_nodes(s[c], steps[c] - 1, &v[c], &err), MF_OK);
    }
    double worst = 0.0;
    for (int j = 0; j < v[0].n; j++)
        worst = fmax(worst, fmax(fabs(v[0].x[j] - v[1].x[j]), fabs(v[0].z[j] - v[1].z[j])));
    print_message("catenary stage: load control %d steps, arc length %d; largest difference "
                  "%.2e m on 100 m\n",
                  steps[0], steps[1], worst);
    assert_true(fabs(v[1].x[v[1].n - 1] - 84.0) < 1e-9);
    assert_true(worst < 1e-9 * 100.0);
    for (int c = 0; c < 2; c++) {
        mf_solver_destroy(s[c]);
        mf_model_destroy(m[c]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(snap_through_should_follow_the_shooting_path),
        cmocka_unit_test(load_control_should_stop_at_the_limit_point),
        cmocka_unit_test(static_arc_length_should_land_where_load_control_does),
        cmocka_unit_test(staged_arc_length_should_land_where_load_control_does),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
