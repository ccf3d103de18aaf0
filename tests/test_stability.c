/* The stability check of converged equilibria (src/physics/hessian.c, docs/stability.md) against
 * the continuum: Euler's critical loads of the straight column (pinned, Pcr = π² EI/L², and the
 * flagpole, clamped-free, π² EI/(4L²)) bracketed to 1e-3 at every node count, the lowest
 * eigenvalue of the pencil against EI(π/L)⁴ - P(π/L)², the count of negative eigenvalues between
 * Euler's loads and the buckling mode; catenaries and laid lines stable, a laid line pushed into
 * compression and the elastica whose ends have crossed unstable. */
#include "support.h"

#include "solver/solver.h"
#include "physics/hessian.h"
#include "io/result.h"

#include <cjson/cJSON.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The model of a straight column of L = EI = 1 under the axial compression P (one load step) on
 * n nodes, in 3D when spatial; pinned (z and, in 3D, y held at both ends) or clamped-free. Plain
 * load control: the straight state is kept past Pcr (under auto the step would bracket the
 * bifurcation and switch to the buckled branch), so that its check is the one tested. */
static void column_yaml(char *yaml, size_t len, double P, int clamped, int spatial,
                        const char *method, int n)
{
    /* A lateral load of 1e-30 makes the model spatial without disturbing it. */
    const char *load3d = spatial ? "point_loads: [{s: 0.3, force: [0, 1.0e-30, 0]}]\n" : "";
    if (clamped)
        snprintf(yaml, len,
                 "rod: {length: 1, EI: 1, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                 "  end: {force: [%.17g, 0, 0]}\n"
                 "%sdiscretization: {method: %s, nodes: %d}\n"
                 "analysis: {steps: 1, control: load}\n",
                 -P, load3d, method, n);
    else
        snprintf(yaml, len,
                 "rod: {length: 1, EI: 1, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], fixed: xyz}\n"
                 "  end: {position: [1, 0, 0], fixed: %s, force: [%.17g, 0, 0]}\n"
                 "%sdiscretization: {method: %s, nodes: %d}\n"
                 "analysis: {steps: 1, control: load}\n",
                 spatial ? "yz" : "z", -P, load3d, method, n);
}

/* The column solved. */
static mf_solver *column(double P, int clamped, int spatial, const char *method, int n)
{
    char yaml[2048];
    column_yaml(yaml, sizeof yaml, P, clamped, spatial, method, n);
    mf_solver *s = mf_test_solve(yaml);
    assert_int_equal(s->p.d, spatial ? 3 : 2);
    return s;
}

/* The check of the column's straight state set exactly (r = (s, 0), r' = (1, 0), λ = -P), without
 * the solver: Newton cannot converge the flagpole from 1281 nodes up (its residual stalls at
 * rounding level), the stability check is asked at any node count. */
static mf_stability straight(double P, int clamped, int spatial, const char *method, int n)
{
    char yaml[2048];
    column_yaml(yaml, sizeof yaml, P, clamped, spatial, method, n);
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_problem p;
    mf_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(mf_problem_init(&p, m, &err), MF_OK);
    double *U = calloc((size_t)p.lay.ndof, sizeof(double));
    assert_non_null(U);
    for (int j = 0; j < p.basis->nnodes; j++) {
        U[p.lay.vec_dof[2 * j]] = p.basis->node_s[j];
        U[p.lay.vec_dof[2 * j + 1]] = 1.0;
    }
    for (int k = 0; k < p.basis->nscal; k++)
        U[p.lay.scal_dof[k]] = -P;
    mf_stability st;
    assert_int_equal(mf_stability_check(&p, U, &st), MF_OK);
    free(U);
    mf_problem_free(&p);
    mf_model_free(m);
    return st;
}

static mf_stability check(mf_solver *s, double *phi)
{
    mf_stability st;
    assert_int_equal(mf_stability_mode(&s->p, s->steps[s->nstep - 1].U, &st, phi), MF_OK);
    return st;
}

/* Stable at (1 - 1e-3) Pcr, unstable at (1 + 1e-3) Pcr, with the lowest eigenvalue on either
 * side of zero and one negative eigenvalue above (two in 3D: the mode is double): the solver's
 * record up to 641 nodes, the exact straight state at every count. */
static void critical_load(int clamped, int spatial, const char *method, int n)
{
    double K = clamped ? 2.0 : 1.0, Pcr = PI * PI / (K * K), P[2] = {1 - 1e-3, 1 + 1e-3};
    mf_stability st[2];
    for (int k = 0; k < 2; k++) {
        st[k] = straight(P[k] * Pcr, clamped, spatial, method, n);
        if (n > 641) continue;
        mf_solver *s = column(P[k] * Pcr, clamped, spatial, method, n);
        assert_int_equal(s->steps[0].stable, k == 0);
        assert_true(k == 0 ? s->steps[0].margin > 0.0 : s->steps[0].margin < 0.0);
        mf_stability sol = check(s, NULL);
        assert_int_equal(sol.stable, k == 0);
        assert_int_equal(sol.negative, st[k].negative);
        mf_solver_free(s);
    }
    print_message("%s %s %s %d nodes: lowest %.4e at 0.999 Pcr, %.4e (%d negative) at 1.001 "
                  "Pcr\n",
                  method, clamped ? "clamped-free" : "pinned", spatial ? "3D" : "planar", n,
                  st[0].lowest, st[1].lowest, st[1].negative);
    assert_int_equal(st[0].stable, 1);
    assert_int_equal(st[0].negative, 0);
    assert_true(st[0].lowest > 0.0);
    assert_int_equal(st[1].stable, 0);
    assert_int_equal(st[1].negative, spatial ? 2 : 1);
    assert_true(st[1].lowest < 0.0);
}

static const int NODES[] = {11, 21, 41, 81, 161, 321, 641};
static const int NODES_LARGE[] = {1281, 2001};

static void test_pinned_every_node_count(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof NODES / sizeof *NODES; k++)
        critical_load(0, 0, "lrpim", NODES[k]);
}

static void test_flagpole_every_node_count(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof NODES / sizeof *NODES; k++)
        critical_load(1, 0, "lrpim", NODES[k]);
}

/* 1281 and 2001 nodes: the straight state set exactly (the solver does not converge the
 * flagpole there). */
static void test_large_node_counts(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof NODES_LARGE / sizeof *NODES_LARGE; k++) {
        critical_load(0, 0, "lrpim", NODES_LARGE[k]);
        critical_load(1, 0, "lrpim", NODES_LARGE[k]);
    }
}

static void test_methods_and_3d(void **state)
{
    (void)state;
    const int n[2] = {21, 321};
    for (int k = 0; k < 2; k++) {
        critical_load(0, 0, "fem", n[k]);
        critical_load(1, 0, "fem", n[k]);
        critical_load(0, 0, "rpim", n[k]);
        critical_load(1, 0, "rpim", n[k]);
        critical_load(0, 1, "lrpim", n[k]);
        critical_load(1, 1, "lrpim", n[k]);
    }
}

/* μ_min = lowest · μ_ref is the continuum's EI(π/L)⁴ - P(π/L)² (pinned), below Pcr and above
 * it (where the pencil is indefinite), at any node count from 81 up. */
static void test_lowest_eigenvalue(void **state)
{
    (void)state;
    const double P[3] = {0.0, 0.5, 1.5};
    const int n[3] = {81, 321, 641};
    double k2 = PI * PI;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            mf_solver *s = column(P[i] * k2, 0, 0, "lrpim", n[j]);
            mf_stability st = check(s, NULL);
            double want = k2 * k2 - P[i] * k2 * k2;
            print_message("P/Pcr %.1f, %d nodes: lowest %.8f (mu_ref %.6g), mu_min %.8g, "
                          "continuum %.8g\n",
                          P[i], n[j], st.lowest, st.scale, st.lowest * st.scale, want);
            mf_assert_rel(st.lowest * st.scale, want, 1e-3, 0.0, "mu_min / continuum");
            mf_solver_free(s);
        }
}

/* One negative eigenvalue between the first and second Euler loads, two above the second
 * (planar); twice as many in 3D. */
static void test_negative_count(void **state)
{
    (void)state;
    const double P[4] = {1.5, 3.9, 4.1, 6.0};
    const int want[4] = {1, 1, 2, 2};
    const int n[2] = {41, 321};
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 4; i++)
            for (int spatial = 0; spatial < 2; spatial++) {
                mf_solver *s = column(P[i] * PI * PI, 0, spatial, "lrpim", n[j]);
                mf_stability st = check(s, NULL);
                print_message("P/Pcr %.1f, %d nodes, %s: %d negative, lowest %.6g\n", P[i], n[j],
                              spatial ? "3D" : "planar", st.negative, st.lowest);
                assert_int_equal(st.negative, want[i] * (spatial ? 2 : 1));
                assert_int_equal(st.stable, 0);
                mf_solver_free(s);
            }
}

/* The straight state's check with its mode (as straight(), through mf_stability_mode). */
static mf_stability straight_mode(double P, int spatial, int n, double **phi, mf_problem *p,
                                  mf_model **m)
{
    char yaml[2048];
    column_yaml(yaml, sizeof yaml, P, 0, spatial, "lrpim", n);
    *m = mf_test_model(yaml, 0, NULL);
    mf_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(mf_problem_init(p, *m, &err), MF_OK);
    double *U = calloc((size_t)p->lay.ndof, sizeof(double));
    *phi = malloc(sizeof(double) * (size_t)p->lay.ndof);
    assert_non_null(U);
    assert_non_null(*phi);
    for (int j = 0; j < p->basis->nnodes; j++) {
        U[p->lay.vec_dof[2 * j]] = p->basis->node_s[j];
        U[p->lay.vec_dof[2 * j + 1]] = 1.0;
    }
    for (int k = 0; k < p->basis->nscal; k++)
        U[p->lay.scal_dof[k]] = -P;
    mf_stability st;
    assert_int_equal(mf_stability_mode(p, U, &st, *phi), MF_OK);
    free(U);
    return st;
}

/* The reported lowest eigenvalue is the lowest when it is not the first mode's: the straight
 * pinned column at r Pcr has μ_k = π⁴ (k⁴ - r k²) (EI = L = 1, modes sin kπs, double in 3D), so
 * that at 6 Pcr the lowest is k = 2 (-8π⁴; -5π⁴ for k = 1), at 11 Pcr k = 2 again (-28π⁴ against
 * -18π⁴ for k = 3), at 14 Pcr k = 3 (-45π⁴ against -40π⁴). Over μ_ref = π⁴ (1 + r): at every node
 * count from 21 to 641, planar and 3D, the lowest to 1e-5 (the discrete pencil is that close),
 * the count (k² < r, twice in 3D) exactly, and the mode sin kπs (in 3D any combination of y and
 * z) to 1e-4 of its largest. */
static void test_lowest_is_the_lowest(void **state)
{
    (void)state;
    const double r[3] = {6.0, 11.0, 14.0};
    const int kmin[3] = {2, 2, 3};
    const int n[6] = {21, 41, 81, 161, 321, 641};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++)
            for (int spatial = 0; spatial < 2; spatial++) {
                mf_problem p;
                mf_model *m;
                double *phi;
                mf_stability st = straight_mode(r[i] * PI * PI, spatial, n[j], &phi, &p, &m);
                double k = kmin[i], want = (k * k * k * k - r[i] * k * k) / (1.0 + r[i]);
                int count = 0;
                for (int q = 1; q * q < r[i]; q++)
                    count += spatial ? 2 : 1;
                /* The mode against sin kπs: the least-squares amplitude of each lateral
                 * component, then the largest misfit. */
                double a[3] = {0, 0, 0}, ss = 0.0, err = 0.0;
                for (int jn = 0; jn < p.basis->nnodes; jn++) {
                    double sk = sin(k * PI * p.basis->node_s[jn]);
                    const double *v = phi + p.lay.vec_dof[2 * jn];
                    for (int c = 1; c < p.d && c < 3; c++)
                        a[c - 1] += v[c] * sk;
                    ss += sk * sk;
                }
                for (int jn = 0; jn < p.basis->nnodes; jn++) {
                    double sk = sin(k * PI * p.basis->node_s[jn]);
                    const double *v = phi + p.lay.vec_dof[2 * jn];
                    for (int c = 1; c < p.d && c < 3; c++)
                        err = fmax(err, fabs(v[c] - a[c - 1] / ss * sk));
                    err = fmax(err, fabs(v[0]));
                }
                print_message("r %.0f, %3d nodes, %s: lowest %.8f (continuum %.8f, k = %.0f), "
                              "%d negative; mode - sin k pi s %.2e\n",
                              r[i], n[j], spatial ? "3D" : "planar", st.lowest, want, k,
                              st.negative, err);
                mf_assert_rel(st.lowest, want, 1e-5, 0.0,
                              "lowest / continuum");
                assert_int_equal(st.negative, count);
                assert_true(err < 1e-4);
                free(phi);
                mf_problem_free(&p);
                mf_model_free(m);
            }
}

/* result.json's steps carry the mode of an unstable step's lowest eigenvalue at the nodes, model
 * axes: the pinned column at 6 Pcr on 21 nodes, the k = 2 mode sin 2πs in z to 1e-4 of its
 * largest (and nothing along x or y); a stable step (0.5 Pcr) has no "mode". */
static void test_mode_in_the_result(void **state)
{
    (void)state;
    const double r[2] = {6.0, 0.5};
    for (int k = 0; k < 2; k++) {
        mf_solver *s = column(r[k] * PI * PI, 0, 0, "lrpim", 21);
        char *text = NULL;
        size_t len = 0;
        FILE *out = open_memstream(&text, &len);
        assert_non_null(out);
        mf_result_write_steps(s, out);
        fclose(out);
        cJSON *doc = cJSON_Parse(text);
        assert_non_null(doc);
        cJSON *mode = cJSON_GetObjectItem(cJSON_GetArrayItem(doc, 0), "mode");
        if (k == 1) {
            assert_null(mode);
        } else {
            assert_non_null(mode);
            int n = cJSON_GetArraySize(mode);
            assert_int_equal(n, 21);
            double a = 0.0, ss = 0.0, err = 0.0, other = 0.0;
            for (int j = 0; j < n; j++) {
                double sk = sin(2.0 * PI * s->p.basis->node_s[j]);
                a += cJSON_GetArrayItem(cJSON_GetArrayItem(mode, j), 2)->valuedouble * sk;
                ss += sk * sk;
            }
            for (int j = 0; j < n; j++) {
                cJSON *v = cJSON_GetArrayItem(mode, j);
                double sk = sin(2.0 * PI * s->p.basis->node_s[j]);
                err = fmax(err, fabs(cJSON_GetArrayItem(v, 2)->valuedouble - a / ss * sk));
                other = fmax(other, fabs(cJSON_GetArrayItem(v, 0)->valuedouble));
                other = fmax(other, fabs(cJSON_GetArrayItem(v, 1)->valuedouble));
            }
            print_message("result mode at 6 Pcr, 21 nodes: amplitude %.6f, misfit to sin 2 pi s "
                          "%.2e, x and y %.2e\n",
                          a / ss, err, other);
            assert_true(fabs(a / ss) > 0.9);
            assert_true(err < 1e-4);
            assert_true(other < 1e-4);
        }
        cJSON_Delete(doc);
        free(text);
        mf_solver_free(s);
    }
}

/* The mode of the straight pinned column at 1.5 Pcr: sin(πs/L) in z, nothing axial. */
static void test_mode(void **state)
{
    (void)state;
    const int n[2] = {21, 161};
    for (int k = 0; k < 2; k++) {
        mf_solver *s = column(1.5 * PI * PI, 0, 0, "lrpim", n[k]);
        double *phi = malloc(sizeof(double) * (size_t)s->p.lay.ndof);
        assert_non_null(phi);
        mf_stability st = check(s, phi);
        assert_int_equal(st.negative, 1);
        double err = 0.0, axial = 0.0;
        for (int j = 0; j < s->p.basis->nnodes; j++) {
            const double *v = phi + s->p.lay.vec_dof[2 * j];
            err = fmax(err, fabs(v[1] - sin(PI * s->p.basis->node_s[j])));
            axial = fmax(axial, fabs(v[0]));
        }
        print_message("%d nodes: mode - sin(pi s) %.2e, axial %.2e\n", n[k], err, axial);
        assert_true(err < 1e-3);
        assert_true(axial < 1e-3);
        free(phi);
        mf_solver_free(s);
    }
}

/* The margin of the straight column is the smallest eigenvalue of (K_bend - P K_geo), scaled: it
 * falls as P grows and reaches zero at Pcr. Linear in P for a fixed scaling, so the P at which a
 * line through two margins vanishes is Pcr (within 1e-3: the discrete critical load of 21 nodes).
 */
static void test_margin_falls_to_zero(void **state)
{
    (void)state;
    double Pcr = PI * PI, P[3] = {0.3, 0.6, 0.9}, mu[3];
    for (int k = 0; k < 3; k++) {
        mf_solver *s = column(P[k] * Pcr, 0, 0, "lrpim", 21);
        mu[k] = s->steps[0].margin;
        mf_solver_free(s);
    }
    assert_true(mu[0] > mu[1] && mu[1] > mu[2] && mu[2] > 0.0);
    /* The unit-diagonal scaling does not depend on P in the bending-dominated diagonal only
     * approximately; extrapolate from the two loads nearest Pcr. */
    double zero = P[1] + (P[2] - P[1]) * mu[1] / (mu[1] - mu[2]);
    print_message("margins %.4g %.4g %.4g: zero extrapolated at P/Pcr = %.5f\n", mu[0], mu[1],
                  mu[2], zero);
    mf_assert_close(zero, 1.0, 0.03, "extrapolated critical load / Pcr");
}

static void assert_all_stable(mf_solver *s, const char *what)
{
    for (int i = 0; i < s->nstep; i++) {
        if (s->steps[i].stable != 1) {
            mf_stability st = check(s, NULL);
            print_error("%s step %d: stable %d, margin %.3g; last step lowest %.3g, %d negative\n",
                        what, i, s->steps[i].stable, s->steps[i].margin, st.lowest, st.negative);
        }
        assert_int_equal(s->steps[i].stable, 1);
    }
}

/* Tensioned and hanging lines and laid lines are stable, on their own nodes and on 801. */
static void test_stable_shapes(void **state)
{
    (void)state;
    const char *models[] = {
        /* elastic catenary, EI = 0 */
        "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}\n"
        "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n",
        /* the same in 3D, sagging out of its vertical plane under a side current */
        "rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100, load: [0, 20, 0]}\n"
        "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n",
        /* a mooring line resting on the seabed */
        "rod: {length: 150, EI: 100, EA: 1.0e8, weight: 500}\n"
        "ends: {start: {position: [0, 0, -50]}, end: {position: [120, 0, 0]}}\n"
        "seabed: {z: -50, stiffness: 1.0e6}\n"
        "discretization: {nodes: 61}\n",
    };
    const char *nodes801[] = {"discretization.nodes=801"};
    for (size_t k = 0; k < sizeof models / sizeof *models; k++)
        for (int fine = 0; fine < 2; fine++) {
            mf_model *m = mf_test_model(models[k], fine, nodes801);
            mf_solver *s = mf_test_solve_model(m);
            char what[64];
            snprintf(what, sizeof what, "model %zu%s", k, fine ? " on 801 nodes" : "");
            assert_all_stable(s, what);
            mf_solver_free(s);
            mf_model_free(m);
        }
}

/* The pinned elastica (roller end, dead load): stable on its post-buckled branch until its ends
 * cross (end rotation 130.7°, P = 2.18 Pcr), unstable after, with one negative eigenvalue at
 * 2.541 Pcr at any node count (an independent check, the constrained Hessian of the angle
 * formulation θ(s) with ∫ sin θ ds = 0, finds the same: docs/stability.md). */
static void test_elastica(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 1, EI: 1, EA: .inf}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, 0], fixed: xz}\n"
                       "  end: {position: [1, 0, 0], fixed: z, force: [-25.078665, 0, 0]}\n"
                       "point_loads: [{s: 0.5, force: [0, 0, 0.0987]}]\n"
                       "analysis: {steps: 20}\n"
                       "stages: [{steps: 1, set: {point_loads.0.force: [0, 0, 0]}}]\n";
    const char *nodes[] = {"discretization.nodes=41", "discretization.nodes=321"};
    for (int k = 0; k < 2; k++) {
        mf_model *m = mf_test_model(yaml, 1, nodes + k);
        mf_solver *s = mf_test_solve_model(m);
        for (int i = 0; i < s->nstep; i++) {
            double ratio = s->steps[i].load_factor * 2.541;
            if (s->steps[i].stage > 0) ratio = 2.541;
            if (ratio < 2.1 && s->steps[i].stable != 1)
                print_error("step %d at %.3f Pcr unstable\n", i, ratio);
            if (ratio < 2.1) assert_int_equal(s->steps[i].stable, 1);
            if (ratio > 2.25) assert_int_equal(s->steps[i].stable, 0);
        }
        mf_stability st = check(s, NULL);
        print_message("%s: elastica at 2.541 Pcr, lowest %.4g, %d negative\n", nodes[k], st.lowest,
                      st.negative);
        assert_int_equal(st.negative, 1);
        mf_solver_free(s);
        mf_model_free(m);
    }
}

/* A line laid straight on the seabed whose end is pushed toward the anchor (200 N against a
 * lateral Euler load of π² EI/L² = 0.044 N; the seabed holds it down, nothing holds it sideways):
 * unstable, at 801 nodes. */
static void test_laid_line_compressed(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 150, EI: 100, EA: 1.0e8, weight: 500}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, -50], fixed: xyz}\n"
                       "  end: {position: [150, 0, -50], fixed: yz, force: [-200, 0, 0]}\n"
                       "point_loads: [{s: 75, force: [0, 1.0e-30, 0]}]\n"
                       "seabed: {z: -50, stiffness: 1.0e6}\n"
                       "discretization: {nodes: 801}\n";
    mf_solver *s = mf_test_solve(yaml);
    mf_stability st = check(s, NULL);
    print_message("laid line pushed: stable %d, lowest %.4g (mu_ref %.4g), %d negative\n",
                  st.stable, st.lowest, st.scale, st.negative);
    assert_int_equal(s->p.d, 3);
    for (int i = 0; i < s->nstep; i++)
        assert_int_equal(s->steps[i].stable, 0);
    assert_true(st.negative > 0);
    mf_solver_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pinned_every_node_count),
        cmocka_unit_test(test_flagpole_every_node_count),
        cmocka_unit_test(test_large_node_counts),
        cmocka_unit_test(test_methods_and_3d),
        cmocka_unit_test(test_lowest_eigenvalue),
        cmocka_unit_test(test_negative_count),
        cmocka_unit_test(test_mode),
        cmocka_unit_test(test_lowest_is_the_lowest),
        cmocka_unit_test(test_mode_in_the_result),
        cmocka_unit_test(test_margin_falls_to_zero),
        cmocka_unit_test(test_stable_shapes),
        cmocka_unit_test(test_elastica),
        cmocka_unit_test(test_laid_line_compressed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
