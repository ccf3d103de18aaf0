/* Soft starts (issue 11 item 5, defect D7; docs/stability.md "Soft starts"): a rod with little
 * bending stiffness whose held ends are closer than its length. Started straight and compressed
 * between them, Newton failed before any step (the 3 mm strip) or stayed on the straight,
 * unstable equilibrium (a clamped-clamped strip); the bending continuation of the first step
 * (src/solver/start_soft.c) reaches the buckled equilibrium without a stage by hand. The
 * reactions are checked against a shooting solution of the same continuum, computed here: the
 * extensible rod of docs/formulation.md §2 (Garrett's bending term EI r''·r'', Hooke's stretch
 * law λ = EA (1 - 1/ν)), F = λ r' - EI r''' constant along the unloaded rod, integrated by GSL's
 * rk8pd and closed by hybrids on the end conditions of §3 (a clamp: r' along its tangent,
 * r''·t = 0; a pin: r'' = 0). The shooting's Newton starts from the finest solve's forces and end
 * slope (which branch to look on: elastica between held ends have several); its answer is the
 * continuum's, to 1e-12, whatever the start. */
#include "support.h"

#include "solver/record.h"
#include "solver/solver.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_ellint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SHOOT_STEPS 4000 /* rk8pd steps over L */

/* A planar strip in x-z: start at the origin, end at `end` (relative), each end clamped along
 * its tangent or pinned. */
typedef struct {
    double L, EI, EA;
    int clamp[2];
    double t[2][2]; /* clamp tangents (x, z), unit */
    double end[2];
} strip;

typedef struct {
    const strip *g;
    double F[2]; /* the constant internal force, being tried */
} shoot_par;

/* The stretch ν at angle θ and w = ν² θ': EA (ν - 1) = T - EI ν θ'², T = F·t, by fixed point
 * (its contraction 4 EI θ'²/EA is tiny). */
static double stretch(const shoot_par *p, double theta, double w)
{
    const strip *g = p->g;
    if (isinf(g->EA)) return 1.0; /* inextensible */
    double T = p->F[0] * cos(theta) + p->F[1] * sin(theta), nu = 1.0 + T / g->EA;
    for (int k = 0; k < 20; k++) {
        double k1 = w / (nu * nu);
        nu = (g->EA + T) / (g->EA + g->EI * k1 * k1);
    }
    return nu;
}

/* y = (x, z, θ, w = ν² θ'): x' = ν cos θ, z' = ν sin θ, (ν² θ')' = -ν N / EI, N = F·n. */
static int rhs(double s, const double y[], double dy[], void *vp)
{
    (void)s;
    const shoot_par *p = vp;
    double nu = stretch(p, y[2], y[3]);
    double N = -p->F[0] * sin(y[2]) + p->F[1] * cos(y[2]);
    dy[0] = nu * cos(y[2]);
    dy[1] = nu * sin(y[2]);
    dy[2] = y[3] / (nu * nu);
    dy[3] = -nu * N / p->g->EI;
    return GSL_SUCCESS;
}

/* The unknowns u (scaled): F L²/EI (2), then a clamped start's w(0) L or a pinned start's θ(0).
 * The state at s = 0 and F. */
static void start_of(const strip *g, const double *u, double y[4], double F[2])
{
    double f = g->EI / (g->L * g->L);
    F[0] = u[0] * f;
    F[1] = u[1] * f;
    y[0] = y[1] = 0.0;
    y[2] = g->clamp[0] ? atan2(g->t[0][1], g->t[0][0]) : u[2];
    y[3] = g->clamp[0] ? u[2] / g->L : 0.0;
}

static int residual(const gsl_vector *uv, void *vp, gsl_vector *out)
{
    const strip *g = vp;
    double u[3], y[4], s = 0.0;
    for (int k = 0; k < 3; k++)
        u[k] = gsl_vector_get(uv, k);
    shoot_par p = {g, {0, 0}};
    start_of(g, u, y, p.F);
    gsl_odeiv2_system sys = {rhs, NULL, 4, &p};
    /* Fixed steps: a residual that is a smooth function of the unknowns (an adaptive step
     * sequence would change with them, and hybrids stall on its noise). */
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * g->L, 1e-14, 1e-14);
    int rc = gsl_odeiv2_driver_apply_fixed_step(d, &s, g->L / SHOOT_STEPS, SHOOT_STEPS, y);
    gsl_odeiv2_driver_free(d);
    if (rc != GSL_SUCCESS) return GSL_EBADFUNC;
    double L = g->L;
    gsl_vector_set(out, 0, (y[0] - g->end[0]) / L);
    gsl_vector_set(out, 1, (y[1] - g->end[1]) / L);
    gsl_vector_set(out, 2, g->clamp[1] ? sin(y[2] - atan2(g->t[1][1], g->t[1][0])) : y[3] * L);
    return GSL_SUCCESS;
}

/* The shooting solution from the guess u (scaled as start_of's); the start's reaction on the
 * rod, -F, into R (x, z). */
static void shoot(const strip *g, const double u0[3], double R[2])
{
    gsl_multiroot_function fn = {residual, 3, (void *)g};
    gsl_vector *u = gsl_vector_alloc(3);
    for (int k = 0; k < 3; k++)
        gsl_vector_set(u, k, u0[k]);
    gsl_multiroot_fsolver *sv = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 3);
    gsl_multiroot_fsolver_set(sv, &fn, u);
    int status = GSL_CONTINUE, restarts = 0;
    for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
        if (gsl_multiroot_fsolver_iterate(sv)) {
            /* No progress with its secant Jacobian: again from where it stands. */
            if (++restarts > 5) break;
            gsl_vector_memcpy(u, sv->x);
            gsl_multiroot_fsolver_set(sv, &fn, u);
        }
        status = gsl_multiroot_test_residual(sv->f, 1e-13);
    }
    if (status != GSL_SUCCESS)
        fprintf(stderr,
                "shooting: status %d, residual [%.3g, %.3g, %.3g] from [%.6g, %.6g, %.6g]\n",
                status, gsl_vector_get(sv->f, 0), gsl_vector_get(sv->f, 1),
                gsl_vector_get(sv->f, 2), u0[0], u0[1], u0[2]);
    assert_int_equal(status, GSL_SUCCESS);
    double y[4], F[2], u1[3];
    for (int k = 0; k < 3; k++)
        u1[k] = gsl_vector_get(sv->x, k);
    start_of(g, u1, y, F);
    R[0] = -F[0];
    R[1] = -F[1];
    gsl_multiroot_fsolver_free(sv);
    gsl_vector_free(u);
}

/* The model of a strip: scale multiplies every length (1e3: millimetres; EI by scale²), the
 * start sits at `at` (model units), the plane x-z is turned by `turn` about x. */
static mf_model *strip_model(const strip *g, const char *method, int nodes, double scale,
                             const double at[3], double turn)
{
    double c = cos(turn), sn = sin(turn), e[3] = {g->end[0] * scale, 0, g->end[1] * scale};
    double p1[3] = {at[0] + e[0], at[1] - e[2] * sn, at[2] + e[2] * c};
    char ends[2][200], yaml[900];
    for (int k = 0; k < 2; k++) {
        const double *p = k ? p1 : at, *t = g->t[k];
        if (g->clamp[k])
            snprintf(ends[k], sizeof ends[k],
                     "{position: [%.17g, %.17g, %.17g], tangent: [%.17g, %.17g, %.17g]}", p[0],
                     p[1], p[2], t[0], -t[1] * sn, t[1] * c);
        else
            snprintf(ends[k], sizeof ends[k], "{position: [%.17g, %.17g, %.17g]}", p[0], p[1],
                     p[2]);
    }
    char EA[32] = ".inf";
    if (!isinf(g->EA)) snprintf(EA, sizeof EA, "%.17g", g->EA);
    snprintf(yaml, sizeof yaml,
             "rod: {length: %.17g, EI: %.17g, EA: %s}\n"
             "ends:\n  start: %s\n  end: %s\n"
             "discretization: {method: %s, nodes: %d}\n",
             g->L * scale, g->EI * scale * scale, EA, ends[0], ends[1], method, nodes);
    return mf_test_model(yaml, 0, NULL);
}

/* Solved, every step converged, the last stable (exit 0); the caller frees it. */
static mf_solver *solve(mf_model *m)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    assert_non_null(s);
    int rc = mf_solver_run(s, &err);
    if (rc != MF_OK) fprintf(stderr, "failed: %s: %s\n", s->failure.kind, s->failure.reason);
    assert_int_equal(rc, MF_OK);
    assert_int_equal(mf_record_stable(s, s->nstep - 1), 1);
    return s;
}

/* The shooting guess from a planar solve: its start reaction and its slopes at the first two
 * nodes (r'' at the start by their difference). */
static void guess_of(const strip *g, const mf_solver *s, double u[3])
{
    const mf_step *st = &s->steps[s->nstep - 1];
    const double *U = st->U, *b = U + s->p.lay.vec_dof[1], *b1 = U + s->p.lay.vec_dof[3];
    double f = g->L * g->L / g->EI, h = s->p.basis->node_s[1];
    u[0] = -st->reaction[0][0] * f;
    u[1] = -st->reaction[0][2] * f;
    if (g->clamp[0]) {
        const double *t = g->t[0];
        u[2] = (-t[1] * (b1[0] - b[0]) + t[0] * (b1[1] - b[1])) / h * g->L;
    } else {
        u[2] = atan2(b[1], b[0]);
    }
}

/* |got - want| over |want| for the start reaction (x, y, z) against the planar (x, z) turned. */
static double reaction_error(const mf_solver *s, const double R[2], double turn)
{
    const double *r = s->steps[s->nstep - 1].reaction[0];
    double want[3] = {R[0], -R[1] * sin(turn), R[1] * cos(turn)}, d = 0.0, w = 0.0;
    for (int c = 0; c < 3; c++) {
        d += (r[c] - want[c]) * (r[c] - want[c]);
        w += want[c] * want[c];
    }
    return sqrt(d / w);
}

/* The strip at 321, 81 and 21 nodes (the first ncounts of them), lrpim and fem, against the
 * shooting reference (started from the 321-node lrpim solve); each solve exit 0 and stable. */
static void check_strip(const strip *g, const char *name, int ncounts, double R[2])
{
    static const int counts[3] = {321, 81, 21};
    static const char *methods[2] = {"lrpim", "fem"};
    double origin[3] = {0, 0, 0};
    for (int m = 0; m < 2; m++)
        for (int k = 0; k < ncounts; k++) {
            mf_solver *s = solve(strip_model(g, methods[m], counts[k], 1.0, origin, 0.0));
            if (m == 0 && k == 0) {
                double u[3];
                guess_of(g, s, u);
                /* 1 % off: the shooting converges on its own equations, not the solve's. */
                for (int i = 0; i < 3; i++)
                    u[i] = 1.01 * u[i] + 1e-3;
                shoot(g, u, R);
            }
            double e = reaction_error(s, R, 0.0);
            const double *r = s->steps[s->nstep - 1].reaction[0];
            fprintf(stderr,
                    "%s %s %d nodes: start reaction [%.10g, %.3g, %.10g], shooting [%.10g, "
                    "%.10g]: %.2e relative, %d Newton iterations\n",
                    name, methods[m], counts[k], r[0], r[1], r[2], R[0], R[1], e,
                    s->total_iterations);
            /* 21 nodes do not resolve these shapes to 1e-6, nor fem's cubics 81 (the
             * discretization's error: on 21 nodes 1e-5 for lrpim, 5e-4 for fem on the
             * clamped pair, 2e-6 for fem there on 81; it falls off with the node count). The
             * other branches of these elastica differ by tens of per cent. */
            double tol = counts[k] > 81 ? 1e-6
                         : m == 0       ? (counts[k] == 81 ? 1e-6 : 5e-5)
                                        : (counts[k] == 81 ? 5e-6 : 1e-3);
            mf_assert_close(e, 0.0, tol, "start reaction against the shooting solution");
            const double *r1 = s->steps[s->nstep - 1].reaction[1];
            for (int c = 0; c < 3; c++)
                mf_assert_close(r1[c] + r[c], 0.0, 1e-8 * hypot(R[0], R[1]), "end reaction");
            mf_solver_free(s);
        }
}

/* The strip of the audit (D7): L = 3 mm, EI = 1e-6, EA = 1e4, clamped along x at the origin,
 * pinned at [0.0025, 0, 0.001]. It exited 2 (diverged) from every start before; a stage
 * lowering EI from 1e-3 by hand gave [1.50198, 0, 0.79831]. Also in millimetres, far from the
 * origin, and turned out of the x-z plane (3D unknowns): the same reactions. */
static void soft_strip_should_solve_without_staging(void **state)
{
    (void)state;
    strip g = {0.003, 1e-6, 1e4, {1, 0}, {{1, 0}, {1, 0}}, {0.0025, 0.001}};
    double R[2];
    check_strip(&g, "strip", 3, R);
    mf_assert_rel(R[0], 1.50198, 1e-5, 0.0, "the branch the staged solve found (x)");
    mf_assert_rel(R[1], 0.79831, 1e-5, 0.0, "the branch the staged solve found (z)");
    struct {
        const char *what;
        double scale, at[3], turn;
    } moved[3] = {{"millimetres", 1e3, {0, 0, 0}, 0.0},
                  {"far from the origin", 1.0, {2000.0, 0.0, -500.0}, 0.0},
                  {"turned 30 degrees about x (3D)", 1.0, {0, 0, 0}, 0.5235987755982988}};
    for (int k = 0; k < 3; k++) {
        mf_solver *s =
            solve(strip_model(&g, "lrpim", 81, moved[k].scale, moved[k].at, moved[k].turn));
        double e = reaction_error(s, R, moved[k].turn);
        fprintf(stderr, "strip %s, 81 nodes (%dD): %.2e relative to the shooting solution\n",
                moved[k].what, s->p.d, e);
        mf_assert_close(e, 0.0, 1e-6, moved[k].what);
        if (k == 2) assert_int_equal(s->p.d, 3);
        mf_solver_free(s);
    }
}

/* The strip from every start the model file offers (it failed from each before): the same
 * equilibrium as the default's, to 1e-9, and one recorded step a load step. */
static void soft_strip_should_solve_from_every_start(void **state)
{
    (void)state;
    static const char *sets[5] = {"analysis.initial=straight", "analysis.initial=catenary",
                                  "analysis.steps=40", "analysis.control=load",
                                  "analysis.control=arc_length"};
    const char *yaml = "rod: {length: 0.003, EI: 1.0e-6, EA: 1.0e4}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                       "  end: {position: [0.0025, 0, 0.001]}\n"
                       "discretization: {nodes: 41}\n";
    mf_solver *ref = solve(mf_test_model(yaml, 0, NULL));
    const double *R = ref->steps[ref->nstep - 1].reaction[0];
    for (int k = 0; k < 5; k++) {
        mf_solver *s = solve(mf_test_model(yaml, 1, &sets[k]));
        const double *r = s->steps[s->nstep - 1].reaction[0];
        fprintf(stderr, "strip, %s: %d steps, start reaction [%.10g, %.3g, %.10g]\n", sets[k],
                s->nstep, r[0], r[1], r[2]);
        assert_int_equal(s->nstep, k == 2 ? 40 : 10);
        for (int c = 0; c < 3; c++)
            mf_assert_close(r[c], R[c], 1e-9 * hypot(R[0], R[2]), sets[k]);
        mf_solver_free(s);
    }
    mf_solver_free(ref);
}

/* A longer soft strip: L = 1, EI = 1, EA = 1e4, ends 0.5 apart along x, clamped-clamped (it
 * ended on the straight, unstable equilibrium: exit 2 unstable_equilibrium) and pinned-pinned. */
static void long_strip_should_solve_without_staging(void **state)
{
    (void)state;
    strip cc = {1.0, 1.0, 1e6, {1, 1}, {{1, 0}, {1, 0}}, {0.5, 0.0}};
    strip pp = {1.0, 1.0, 1e6, {0, 0}, {{1, 0}, {1, 0}}, {0.5, 0.0}};
    double R[2];
    check_strip(&cc, "clamped-clamped", 3, R);
    check_strip(&pp, "pinned-pinned", 3, R);
}

/* The inextensible elastica's modulus k between ends d = L (2E(k)/K(k) - 1) apart (the
 * fundamental shape, clamped-clamped or pinned-pinned), by bisection; K(k) into *K. */
static double elastica_modulus(double d_over_L, double *K)
{
    double lo = 0.0, hi = 0.999999;
    for (int it = 0; it < 200; it++) {
        double k = 0.5 * (lo + hi);
        double Kk = gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE),
               Ek = gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);
        if (2.0 * Ek / Kk - 1.0 > d_over_L)
            lo = k;
        else
            hi = k;
    }
    *K = gsl_sf_ellint_Kcomp(0.5 * (lo + hi), GSL_PREC_DOUBLE);
    return 0.5 * (lo + hi);
}

/* The inextensible strips (EA = .inf): their straight start carries no compression for the
 * continuation in EI to scale from (it exited 2 singular_tangent); the continuation runs on a
 * stand-in EA and ends on the model itself (start_soft.c). The audit's 3 mm strip and the L = 1
 * clamped-clamped and pinned-pinned strips, 321 and 81 nodes, lrpim and fem, against the
 * inextensible shooting solution; the L = 1 pair's shooting also against the closed form, P =
 * EI (4K/L)² clamped, EI (2K/L)² pinned, along the chord (no force across it). */
static void inextensible_strip_should_solve_without_staging(void **state)
{
    (void)state;
    strip g = {0.003, 1e-6, INFINITY, {1, 0}, {{1, 0}, {1, 0}}, {0.0025, 0.001}};
    double R[2];
    check_strip(&g, "inextensible strip", 2, R);
    /* Stiffer than the extensible strip's [1.50198, 0.79831] by about its strain, 1e-4 ... 1e-3
     * (the same branch, not another). */
    mf_assert_rel(R[0], 1.50198, 2e-3, 0.0, "the extensible strip's branch (x)");
    mf_assert_rel(R[1], 0.79831, 2e-3, 0.0, "the extensible strip's branch (z)");
    strip cc = {1.0, 1.0, INFINITY, {1, 1}, {{1, 0}, {1, 0}}, {0.5, 0.0}};
    strip pp = {1.0, 1.0, INFINITY, {0, 0}, {{1, 0}, {1, 0}}, {0.5, 0.0}};
    double K;
    elastica_modulus(0.5, &K);
    check_strip(&cc, "inextensible clamped-clamped", 2, R);
    fprintf(stderr, "clamped-clamped: shooting %.12g, closed form %.12g\n", R[0], 16 * K * K);
    mf_assert_rel(R[0], 16.0 * K * K, 1e-9, 0.0, "clamped-clamped against the closed form");
    mf_assert_close(R[1], 0.0, 1e-9 * K * K, "clamped-clamped: no force across the chord");
    check_strip(&pp, "inextensible pinned-pinned", 2, R);
    fprintf(stderr, "pinned-pinned: shooting %.12g, closed form %.12g\n", R[0], 4 * K * K);
    mf_assert_rel(R[0], 4.0 * K * K, 1e-9, 0.0, "pinned-pinned against the closed form");
    mf_assert_close(R[1], 0.0, 1e-9 * K * K, "pinned-pinned: no force across the chord");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(soft_strip_should_solve_without_staging),
        cmocka_unit_test(soft_strip_should_solve_from_every_start),
        cmocka_unit_test(long_strip_should_solve_without_staging),
        cmocka_unit_test(inextensible_strip_should_solve_without_staging),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
