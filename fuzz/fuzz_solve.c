/* libFuzzer target: the numerics. The input is parsed as a model file; a valid model is made small
 * (at most 41 nodes, 5 load steps, 3 stages of at most 5 steps, 10 Newton iterations, 101 samples)
 * and solved, and every number recorded for every converged step (node and sample fields,
 * reactions, load factor, residual) must be finite: the contract allows no input to make mfrod
 * print a NaN or an infinity. A failure to converge is a valid outcome; a crash, a leak, a
 * non-finite record, or a run of a valid model that ends in an error other than a failure to
 * converge (mfrod would exit 1, "invalid model", after solving) is not. */
#include "model/model.h"
#include "solver/solver.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_NODES 41
#define MAX_STEPS 5
#define MAX_STAGES 3
#define MAX_ITERATIONS 10
#define MAX_SAMPLES 101

static void finite_or_die(double v, const char *what, int step, int i)
{
    if (isfinite(v)) return;
    fprintf(stderr, "fuzz_solve: recorded step %d: %s[%d] = %g is not finite\n", step, what, i, v);
    abort();
}

static void check_fields(const mf_fields *f, int step, const char *set)
{
    const double *a[9] = {f->s,       f->x,      f->y,       f->z,     f->tension,
                          f->curvature, f->lambda, f->stretch, f->moment};
    static const char *const name[9] = {"s",         "x",      "y",       "z",     "tension",
                                        "curvature", "lambda", "stretch", "moment"};
    char what[64];
    for (int k = 0; k < 9; k++) {
        if (!a[k]) continue;
        snprintf(what, sizeof what, "%s.%s", set, name[k]);
        for (int i = 0; i < f->n; i++)
            finite_or_die(a[k][i], what, step, i);
    }
}

/* FUZZ_SOLVE_ALLOW_ERROR=1 lets mf_solver_run end a valid model with an input error (the known
 * bug of docs/reliability.md), so that a campaign can look past it. */
static int allow_error(void)
{
    const char *v = getenv("FUZZ_SOLVE_ALLOW_ERROR");
    return v && v[0] == '1';
}

/* Makes a valid model small; returns 0 when it cannot be (the input is then skipped). */
static int shrink(mf_model *m)
{
    if (m->disc.nodes > MAX_NODES) {
        if (m->disc.positions) return 0; /* explicit positions: cannot drop nodes */
        m->disc.nodes = MAX_NODES;
    }
    if (m->nstage > MAX_STAGES) return 0;
    if (m->analysis.steps > MAX_STEPS) m->analysis.steps = MAX_STEPS;
    if (m->analysis.max_iterations > MAX_ITERATIONS) m->analysis.max_iterations = MAX_ITERATIONS;
    for (int k = 0; k < m->nstage; k++)
        if (m->stage[k].steps > MAX_STEPS) m->stage[k].steps = MAX_STEPS;
    if (m->output.samples > MAX_SAMPLES) m->output.samples = MAX_SAMPLES;
    mf_error err;
    return mf_model_validate(m, &err) == MF_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mf_error err;
    mf_model *m = mf_model_parse((const char *)data, size, "fuzz.yaml", 0, NULL, &err);
    if (!m) return 0;
    if (!shrink(m)) {
        mf_model_free(m);
        return 0;
    }
    mf_solver *s = mf_solver_alloc(m, &err);
    if (s) {
        int rc = mf_solver_run(s, &err);
        /* A valid model solves, fails to converge, or runs out of memory: any other status
         * makes mfrod exit 1 (an input error) after solving, and drop the converged steps. */
        if (rc != MF_OK && rc != MF_ENOCONVERGE && rc != MF_ENOMEM &&
            (rc == MF_EINTERNAL || !allow_error())) {
            fprintf(stderr, "fuzz_solve: mf_solver_run returned %d on a valid model: %s: %s\n",
                    rc, err.where, err.message);
            abort();
        }
        for (int k = 0; k < s->nstep; k++) {
            const mf_step *st = &s->steps[k];
            finite_or_die(st->load_factor, "load_factor", k, 0);
            finite_or_die(st->residual, "residual", k, 0);
            for (int e = 0; e < 2; e++)
                for (int c = 0; c < 3; c++)
                    finite_or_die(st->reaction[e][c], "reaction", k, 3 * e + c);
            check_fields(&st->nodes, k, "nodes");
            check_fields(&st->samples, k, "samples");
        }
        mf_solver_free(s);
    } else if (err.code == MF_EINTERNAL) {
        fprintf(stderr, "fuzz_solve: alloc MF_EINTERNAL: %s\n", err.message);
        abort();
    }
    mf_model_free(m);
    return 0;
}
