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
