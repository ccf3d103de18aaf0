/* Shared helpers for the cmocka tests (tests/support.h). */
#include "support.h"

#include "analytic/mooring.h"
#include "io/result.h"
#include "model/model.h"
#include "physics/assemble.h"
#include "physics/seabed.h"
#include "solver/newton.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mf_assert_close(double got, double want, double tol, const char *what)
{
    double e = fabs(got - want);
    if (!(e <= tol)) {
        print_error("%s: got %.12g, want %.12g, |error| %.3g > tolerance %.3g\n", what, got, want,
                    e, tol);
        fail();
    }
}

void mf_assert_rel(double got, double want, double tol, double floor, const char *what)
{
    double scale = fabs(want) > floor ? fabs(want) : floor;
    mf_assert_close(got, want, tol * scale, what);
}

const char *mf_test_path(const char *relative)
{
    static char buf[4096];
    snprintf(buf, sizeof buf, "%s/%s", MFROD_SOURCE_DIR, relative);
    return buf;
}

static uint64_t rng_state = 88172645463325252ull;

void mf_test_seed(uint64_t state)
{
    rng_state = state ? state : 88172645463325252ull;
}

double mf_test_uniform(double a, double b)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    double u = (double)((rng_state * 2685821657736338717ull) >> 11) * 0x1.0p-53;
    return a + (b - a) * u;
}

mf_model *mf_test_model(const char *yaml, int nset, const char *const *sets)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_parse(yaml, strlen(yaml), "test.yaml", nset, sets, &err);
    if (!m) {
        print_error("model: %s: %s\n", err.where, err.message);
        fail();
    }
    return m;
}

mf_solver *mf_test_run(const char *yaml, int nset, const char *const *sets, int *rc)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_test_model(yaml, nset, sets);
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    if (!s) {
        print_error("solver: %s\n", err.message);
        fail();
    }
    *rc = mf_solver_run(s, &err);
    return s;
}

mf_solver *mf_test_solve_model(const mf_model *m)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    /* The helpers solve for equilibria, stable or not: the run's final-stability decision
     * (exit 2 unless analysis.allow_unstable) is tested apart (test_stability.c, failures.sh). */
    mf_model *allowed = mf_model_copy(m);
    if (!allowed) {
        fail();
        return NULL; /* fail() does not return; the analyzer does not know it */
    }
    allowed->analysis.allow_unstable = 1;
    mf_solver *s = mf_solver_alloc(allowed, &err);
    mf_model_free(allowed);
    if (!s) {
        print_error("solver: %s\n", err.message);
        fail();
    }
    int rc = mf_solver_run(s, &err);
    if (rc != MF_OK) {
        print_error("run: rc %d: %s %s\n", rc, err.message, s->failure.reason);
        mf_solver_free(s);
        fail();
    }
    return s;
}

void mf_test_pinned_column(char *buf, size_t len, double P, double Q, const char *rest)
{
    char load[128] = "";
    if (Q != 0.0)
        snprintf(load, sizeof load, "point_loads: [{s: 0.5, force: [0, 0, %.17g]}]\n", Q);
    snprintf(buf, len,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], fixed: xz}\n"
             "  end: {position: [1, 0, 0], fixed: z, force: [%.17g, 0, 0]}\n"
             "%s%s",
             -P, load, rest);
}

mf_solver *mf_test_solve(const char *yaml)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_solver *s = mf_test_solve_model(m);
    mf_model_free(m);
    return s;
}

int mf_test_tangent_against_differences(mf_solver *s, double lf, int ends, double h_abs,
                                        double h_rel, double tol, const char *what)
{
    int n = s->p.lay.ndof, nonzero = 0;
    double *R1 = malloc(sizeof(double) * (size_t)n), *R2 = malloc(sizeof(double) * (size_t)n);
    assert_non_null(R1);
    assert_non_null(R2);
    for (int j = 0; j < n; j++) {
        double u = s->U[j], h = h_abs + h_rel * fabs(u), cmax = 0.0;
        s->U[j] = u + h;
        mf_assemble(&s->p, s->U, lf, R1, NULL);
        if (ends) mf_apply_ends(&s->p, s->U, R1, NULL, NULL);
        s->U[j] = u - h;
        mf_assemble(&s->p, s->U, lf, R2, NULL);
        if (ends) mf_apply_ends(&s->p, s->U, R2, NULL, NULL);
        s->U[j] = u;
        for (int i = 0; i < n; i++)
            cmax = fmax(cmax, fabs(R1[i] - R2[i]) / (2 * h));
        for (int i = 0; i < n; i++) {
            double fd = (R1[i] - R2[i]) / (2 * h);
            int in = i - j <= s->nw->J.kl && j - i <= s->nw->J.ku;
            double an = in ? *mf_band_at(&s->nw->J, i, j) : 0.0;
            char where[160];
            snprintf(where, sizeof where, "%s row %d column %d", what, i, j);
            mf_assert_close(an, fd, tol * (cmax + 1e-12), where);
            if (an != 0.0) nonzero++;
        }
    }
    free(R1);
    free(R2);
    return nonzero;
}

double mf_test_order(double e1, double e2, int n1, int n2)
{
    return log(e1 / e2) / log((double)(n2 - 1) / (double)(n1 - 1));
}

mf_system *mf_test_system(const char *yaml)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    if (!y) fprintf(stderr, "alloc: %s\n", err.message);
    assert_non_null(y);
    int rc = mf_system_run(y, &err);
    if (rc != MF_OK) fprintf(stderr, "run: %s\n", y->failure.reason);
    assert_int_equal(rc, MF_OK);
    mf_model_free(m);
    return y;
}

int mf_test_touchdowns_in(mf_solver *s, double a, double b, double ds, double *td, int max)
{
    int n = (int)ceil((b - a) / ds) + 1;
    double *at = malloc(sizeof(double) * (size_t)n);
    assert_non_null(at);
    for (int i = 0; i < n; i++)
        at[i] = a + (b - a) * i / (n - 1);
    mf_fields f;
    assert_int_equal(mf_solver_fields(s, n, at, &f), MF_OK);
    int ntd = mf_touchdowns(&f, s->m->seabed.z, mf_seabed_resting_penetration(s->m), 0.0, td, max);
    mf_fields_free(&f);
    free(at);
    return ntd;
}

#define SPREAD_PI 3.14159265358979323846

void mf_test_spread_text(char *buf, size_t n, const mf_test_spread_legs *c)
{
    static const double origin[6] = {0, 0, 0, 0, 0, 0};
    const double *q = c->pose ? c->pose : origin;
    int at = snprintf(buf, n, "points:\n");
    for (int i = 0; i < 3; i++) {
        double t = 2.0 * SPREAD_PI * i / 3.0;
        double a[3] = {c->ra * cos(t), c->ra * sin(t), c->za};
        if (c->anchor) memcpy(a, c->anchor[i], sizeof a);
        at += snprintf(buf + at, n - (size_t)at,
                       "  a%d: {position: [%.17g, %.17g, %.17g], fixed: xyz}\n", i + 1, a[0],
                       a[1], a[2]);
    }
    at += snprintf(buf + at, n - (size_t)at,
                   "bodies:\n  platform:\n"
                   "    position: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]\n"
                   "%s%s%s"
                   "    force: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]\n"
                   "%s%s%s%slines:\n",
                   q[0], q[1], q[2], q[3], q[4], q[5], c->fixed ? "    fixed: " : "",
                   c->fixed ? c->fixed : "", c->fixed ? "\n" : "", c->F[0], c->F[1], c->F[2],
                   c->F[3], c->F[4], c->F[5], c->stiffness ? "    stiffness: " : "",
                   c->stiffness ? c->stiffness : "", c->stiffness ? "\n" : "",
                   c->top ? c->top : "");
    for (int i = 0; i < 3; i++) {
        double t = 2.0 * SPREAD_PI * i / 3.0;
        at += snprintf(buf + at, n - (size_t)at,
                       "  - name: leg%d\n"
                       "    rod: {segments: [{length: %.17g, EA: %.17g, weight: %.17g}]}\n"
                       "    ends: {start: {point: a%d}, end: {body: platform, offset: [%.17g, "
                       "%.17g, %.17g]}}\n%s",
                       i + 1, c->L, c->EA, c->w, i + 1, c->rf * cos(t), c->rf * sin(t), c->zf,
                       c->leg ? c->leg : "");
    }
    at += snprintf(buf + at, n - (size_t)at, "%s", c->tail ? c->tail : "");
    assert_true(at > 0 && (size_t)at < n);
}

void mf_test_spread_reference(const mf_test_spread_legs *c, int seabed, mf_ref_body_state *s)
{
    mf_ref_body b;
    memset(&b, 0, sizeof b);
    b.nline = 3;
    for (int i = 0; i < 3; i++) {
        double t = 2.0 * SPREAD_PI * i / 3.0;
        b.line[i] = (mf_ref_line){c->L, c->w, c->EA, seabed};
        b.anchor[i][0] = c->ra * cos(t);
        b.anchor[i][1] = c->ra * sin(t);
        b.anchor[i][2] = c->za;
        if (c->anchor) memcpy(b.anchor[i], c->anchor[i], sizeof b.anchor[i]);
        b.offset[i][0] = c->rf * cos(t);
        b.offset[i][1] = c->rf * sin(t);
        b.offset[i][2] = c->zf;
    }
    memcpy(b.force, c->F, sizeof b.force);
    b.fixed = MF_DOF_Z | MF_DOF_ROLL | MF_DOF_PITCH;
    const double q0[6] = {0, 0, 0, 0, 0, 0};
    assert_int_equal(mf_ref_body_equilibrium(&b, q0, s), MF_OK);
}

void mf_test_spread(char *buf, size_t n, const double pose[6], const char *fixed,
                    const char *method, int nodes, int steps)
{
    static const double anchor[3][3] = {{800, 0, -200},
                                        {-400, 692.8203230275509, -200},
                                        {-400, -692.8203230275509, -200}};
    char top[64] = "", leg[160];
    if (steps > 0) snprintf(top, sizeof top, "analysis: {steps: %d}\n", steps);
    snprintf(leg, sizeof leg,
             "    seabed: {z: -200, stiffness: 1.0e5}\n"
             "    discretization: {%s%s%snodes: %d}\n",
             method ? "method: " : "", method ? method : "", method ? ", " : "", nodes);
    mf_test_spread_legs c = {
        .L = 850, .w = 1300, .EA = 7.5e8, .rf = 20, .zf = -10, .F = {1.5e6, 0.4e6, 0, 0, 0, 8.0e6},
        .anchor = anchor, .pose = pose, .fixed = fixed,
        .stiffness = "[[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,3.0e7,0,0,0],"
                     "[0,0,0,4.0e9,0,0],[0,0,0,0,4.0e9,0],[0,0,0,0,0,0]]",
        .top = top, .leg = leg};
    mf_test_spread_text(buf, n, &c);
}
