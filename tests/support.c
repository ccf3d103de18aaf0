/* Shared helpers for the cmocka tests (tests/support.h). */
#include "support.h"

#include <math.h>
#include <stdio.h>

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
