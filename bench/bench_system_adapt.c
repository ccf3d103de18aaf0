/* Cost of a system's adaptive passes (issue 14; docs/accuracy.md "Adaptive nodes of a system"):
 * the model of a file (its lines with discretization.tolerance) adapted twice, each pass from
 * the pass before (the default) and each from the initial guess (mf_system.adapt_cold), and the
 * two kept results compared: the passes, the outer Newton and the lines' own iterations over
 * every pass, the passes started warm, the time, and the largest difference of the points' and
 * bodies' coordinates at the last step (metres or radians). bench/bench_system_adapt.sh runs it
 * on the spread mooring and a 6-leg system.
 * usage: bench_system_adapt MODEL.yaml [KEY=VALUE]...
 * prints per mode: mode passes nodes outer_iterations line_iterations warm_passes seconds; then
 *        the difference. */
#include "study_common.h" /* the clocks */

#include "model/model.h"
#include "solver/solver.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static mf_system *adapted(const mf_model *m, int cold, double *seconds)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    double t0 = study_now();
    mf_system *y = mf_system_alloc(m, &err);
    if (!y) {
        fprintf(stderr, "bench_system_adapt: %s\n", err.message);
        return NULL;
    }
    y->adapt_cold = cold;
    if (mf_system_adapt_run(&y, &err) != MF_OK) {
        fprintf(stderr, "bench_system_adapt: %s %s\n", err.message, y->failure.reason);
        mf_system_free(y);
        return NULL;
    }
    *seconds = study_now() - t0;
    printf("%s %d %d %d %d %d %.3f%s%s\n", cold ? "cold" : "warm", y->adapt.passes,
           y->adapt.nodes, y->adapt_work[0], y->adapt_work[1], y->adapt_work[2], *seconds,
           y->adapt.met ? "" : " unmet: ", y->adapt.note);
    return y;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_system_adapt MODEL.yaml [KEY=VALUE]...\n");
        return 1;
    }
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_read(argv[1], argc - 2, (const char *const *)argv + 2, &err);
    if (!m || m->nline == 0) {
        fprintf(stderr, "bench_system_adapt: %s\n", m ? "not a system" : err.message);
        mf_model_free(m);
        return 1;
    }
    double tw = 0.0, tc = 0.0;
    mf_system *w = adapted(m, 0, &tw), *c = w ? adapted(m, 1, &tc) : NULL;
    mf_model_free(m);
    if (!w || !c) {
        mf_system_free(w);
        return 1;
    }
    const double *qw = w->steps[w->nstep - 1].q, *qc = c->steps[c->nstep - 1].q;
    double d = 0.0;
    for (int i = 0; i < w->nq; i++)
        d = fmax(d, fabs(qw[i] - qc[i]));
    printf("difference %.3g; time warm/cold %.3f\n", d, tw / tc);
    mf_system_free(w);
    mf_system_free(c);
    return 0;
}
