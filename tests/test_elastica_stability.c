/* The post-buckled pinned column loses its stability where its ends cross (docs/stability.md,
 * "The pinned elastica past its ends' crossing"). The inextensible column of L = EI = 1 pinned
 * at s = 0 and on a roller along x at s = 1, under a dead end load P along -x: on its first
 * buckled branch the end passes the start (x_end = 0) at P_c = (2 K(k)/π)² Pcr with 2 E(k) =
 * K(k) (k = sin(θ0/2), θ0 = 130.7°; 2.1833 Pcr), and past it the branch is unstable. The
 * reference is the continuum's second variation, computed here independently of mfrod's check:
 * the elastica θ'' = -P sin θ shot by RK4, and
 *   δ²Π = ∫ δθ'² - P cos θ δθ² ds   on δθ with ∫ cos θ δθ ds = 0 (z_end held),
 * natural ends, discretized by linear elements (its lowest eigenvalue against the L2 metric).
 * mfrod's solution of the column with a small mid-span load Q = 1e-3 is compared at loads on
 * both sides of P_c: its `stable` flag with the sign of the reference, its end position with the
 * elastica's, on 21, 81, 321 and 641 nodes. */
#include "support.h"

#include "solver/solver.h"

#include <gsl/gsl_sf_ellint.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define SHOOT_N 400

/* θ(s) of the elastica at P from θ(0) = th0, θ'(0) = 0, on SHOOT_N RK4 steps. */
static void shoot(double P, double th0, double *th)
{
    double h = 1.0 / SHOOT_N, t = th0, w = 0.0;
    th[0] = t;
    for (int i = 0; i < SHOOT_N; i++) {
        double k1t = w, k1w = -P * sin(t);
        double k2t = w + 0.5 * h * k1w, k2w = -P * sin(t + 0.5 * h * k1t);
        double k3t = w + 0.5 * h * k2w, k3w = -P * sin(t + 0.5 * h * k2t);
        double k4t = w + h * k3w, k4w = -P * sin(t + h * k3t);
        t += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
        w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
        th[i + 1] = t;
    }
}

/* The first-mode elastica at ratio Pcr (θ antisymmetric about s = 1/2: θ(1/2) = 0, found by
 * bisection on θ0): its end x and the lowest eigenvalue of the constrained second variation
 * (the constraint by a penalty of 1e7, which moves the eigenvalue by less than 1e-5 here). */
static double second_variation(double ratio, double *x_end)
{
    double P = ratio * PI * PI, lo = 1e-6, hi = PI - 1e-9;
    double th[SHOOT_N + 1];
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        shoot(P, mid, th);
        if (th[SHOOT_N / 2] > 0) hi = mid;
        else lo = mid;
    }
    shoot(P, 0.5 * (lo + hi), th);
    int N = SHOOT_N + 1;
    double h = 1.0 / SHOOT_N, rho = 1e7, x = 0.0;
    double *K = calloc((size_t)N * N, sizeof(double)), *M = calloc((size_t)N * N, sizeof(double));
    double *w = malloc(sizeof(double) * N), *ev = malloc(sizeof(double) * N);
    assert_true(K && M && w && ev);
    for (int i = 0; i < N; i++)
        w[i] = i == 0 || i == N - 1 ? 0.5 * h : h;
    for (int e = 0; e + 1 < N; e++) {
        K[e * N + e] += 1 / h;
        K[(e + 1) * N + e + 1] += 1 / h;
        K[e * N + e + 1] -= 1 / h;
        K[(e + 1) * N + e] -= 1 / h;
    }
    for (int i = 0; i < N; i++) {
        x += w[i] * cos(th[i]);
        K[i * N + i] -= P * w[i] * cos(th[i]);
        M[i * N + i] = w[i];
        for (int j = 0; j < N; j++)
            K[i * N + j] += rho * w[i] * cos(th[i]) * w[j] * cos(th[j]);
    }
    assert_int_equal(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', N, K, N, M, N, ev), 0);
    double lowest = ev[0];
    free(K);
    free(M);
    free(w);
    free(ev);
    *x_end = x;
    return lowest;
}

/* Where the ends cross: 2 E(k) = K(k) by bisection on k, P_c / Pcr = (2 K(k) / π)². */
static double crossing_ratio(void)
{
    double lo = 0.5, hi = 0.99;
    for (int it = 0; it < 100; it++) {
        double k = 0.5 * (lo + hi);
        double f = 2 * gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE) - gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE);
        if (f > 0) lo = k;
        else hi = k;
    }
    double K = gsl_sf_ellint_Kcomp(0.5 * (lo + hi), GSL_PREC_DOUBLE);
    return pow(2 * K / PI, 2);
}

/* The reference itself: its end crosses the start and its lowest eigenvalue turns negative at
 * the elliptic-integral load, within 1e-3 of it. */
static void second_variation_should_turn_negative_where_the_ends_cross(void **state)
{
    (void)state;
    double rc = crossing_ratio(), xa, xb;
    double below = second_variation(rc * (1 - 1e-3), &xa), above = second_variation(rc * (1 + 1e-3), &xb);
    print_message("ends cross at %.6f Pcr: below x_end %+.3e lowest %+.4e, above x_end %+.3e "
                  "lowest %+.4e\n",
                  rc, xa, below, xb, above);
    mf_assert_close(rc, 2.1833, 1e-4, "the crossing load");
    assert_true(xa > 0.0 && xb < 0.0);
    assert_true(below > 0.0 && above < 0.0);
}

/* mfrod's column (Q = 1e-3, default 10 load steps, analysis.allow_unstable so that the unstable
 * ones are kept) at loads on both sides of the crossing, on n nodes. */
static void column_against_the_reference(int n, const double *ratios, int count)
{
    double rc = crossing_ratio();
    for (int r = 0; r < count; r++) {
        char rest[128], yaml[512];
        snprintf(rest, sizeof rest,
                 "discretization: {nodes: %d}\nanalysis: {allow_unstable: true}\n", n);
        mf_test_pinned_column(yaml, sizeof yaml, ratios[r] * PI * PI, 1.0e-3, rest);
        mf_solver *s = mf_test_solve(yaml);
        assert_true(s->converged);
        assert_true(s->nstep <= 60); /* 10 load steps and the points arc length adds */
        const mf_step *st = &s->steps[s->nstep - 1];
        assert_true(fabs(st->load_factor - 1.0) < 1e-12 && fabs(st->stage_parameter - 1.0) < 1e-12);
        double x_ref, mu = second_variation(ratios[r], &x_ref);
        double x = st->nodes.x[st->nodes.n - 1];
        print_message("%d nodes, %.3f Pcr (crossing %.4f): x_end %+.6f (elastica %+.6f), stable %d "
                      "lowest %+.4e; second variation %+.4e\n",
                      n, ratios[r], rc, x, x_ref, st->stable, st->lowest, mu);
        mf_assert_close(x, x_ref, 2e-3, "end position against the elastica");
        /* Past the crossing, the path following located it (the first crossing recorded). */
        double at = NAN;
        for (int k = 0; k < s->nstep && isnan(at); k++)
            if (s->steps[k].critical.kind != MF_CRITICAL_NONE)
                at = s->steps[k].critical.load_factor * ratios[r];
        if (ratios[r] > rc) {
            print_message("  crossing located at %.5f Pcr\n", at);
            /* 1e-4 at 21 and 81 nodes; at 321 the lowest eigenvalue near zero jitters by about
             * 5e-4 from point to point (the state's error grows as the tangent turns singular),
             * and the crossing lands 5e-3 late; at 641, 5e-2 late (docs/stability.md). */
            double tol = n > 400 ? 6e-2 : n > 100 ? 1e-2 : 1e-4;
            mf_assert_close(at, rc, tol * rc, "the located crossing");
        }
        assert_int_equal(st->stable, mu > 0.0);
        assert_true(ratios[r] < rc ? mu > 0.0 : mu < 0.0);
        mf_solver_free(s);
    }
}

static void pinned_elastica_should_lose_stability_past_the_crossing(void **state)
{
    (void)state;
    static const double ratios[] = {1.5, 2.1, 2.25, 2.541};
    column_against_the_reference(21, ratios, 4);
    column_against_the_reference(81, ratios, 4);
    static const double fine[] = {2.1, 2.541};
    column_against_the_reference(321, fine, 2);
    /* On 641 nodes the lowest eigenvalue's jitter past the crossing once stalled arc length in
     * 500 points short of the end (ARC_GUARDED, src/solver/arclength.c). */
    column_against_the_reference(641, fine + 1, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(second_variation_should_turn_negative_where_the_ends_cross),
        cmocka_unit_test(pinned_elastica_should_lose_stability_past_the_crossing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
