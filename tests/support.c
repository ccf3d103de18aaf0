/* Shared helpers for the cmocka tests (tests/support.h). */
#include "support.h"

#include "model/model.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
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

mf_solver *mf_test_solve_model(const mf_model *m)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_solver *s = mf_solver_alloc(m, &err);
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

mf_solver *mf_test_solve(const char *yaml)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_solver *s = mf_test_solve_model(m);
    mf_model_free(m);
    return s;
}
