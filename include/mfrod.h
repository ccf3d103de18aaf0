/* mfrod: static and quasi-static large-deflection analysis of extensible slender rods by the
 * meshfree Local Radial Point Interpolation Method (LRPIM). This is the public C API.
 * Every function returns a status (MF_OK or one of the codes below) and fills an mf_error;
 * the library never prints and never exits. */
#ifndef MFROD_H
#define MFROD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MF_VERSION "0.1.0"

/* Status codes. Positive codes are recoverable inside the solver (SUNDIALS' convention:
 * the stepper cuts the increment and retries); negative codes are final. */
enum {
    MF_OK = 0,
    MF_RETRY = 1,        /* recoverable: non-finite value, stretch law out of range */
    MF_EINPUT = -1,      /* the model or the command line is invalid */
    MF_ENOMEM = -2,      /* out of memory */
    MF_ESINGULAR = -3,   /* singular tangent */
    MF_ENOCONVERGE = -4, /* a step did not converge after every retry */
    MF_EIO = -5,         /* a file could not be read or written */
    MF_EINTERNAL = -6    /* a bug: please report it */
};

/* An error record: where (file:line:col when the fault has a place) and what rule was broken. */
typedef struct {
    int code;
    char where[512];
    char message[1024];
} mf_error;

/* Fills err (if not NULL) with code and a printf-style message; where is left as it is. */
int mf_error_set(mf_error *err, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Fills err with a place: "file:line:col" (line, col > 0), "file" (line == 0). */
int mf_error_at(mf_error *err, int code, const char *file, int line, int col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
