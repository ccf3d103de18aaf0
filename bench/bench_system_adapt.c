/* Cost of a system's adaptive passes (issue 14; docs/accuracy.md "Adaptive nodes of a system"):
 * a system with discretization.tolerance adapted twice, each pass from the pass before (the
 * default) and each from the system's start (mf_system.adapt_cold), and the two kept results
 * compared; then the points' and bodies' error estimate of the kept pass (mf_system_estimate)
 * timed alone. The system is a file's, or a platform on N legs as tests/test_system_adapt.c's
 * spreads: suspended catenaries (700 m, 1300 N/m, EA 7.5e8, anchors 600 m out at 200 m depth,
 * fairleads 20 m out at 10 m depth, 11 nodes a leg to start, 400 kN, 150 kN and 3 MN m on the
 * platform, 2 steps, tolerance 1e-7), or with SEABED 1 short legs on a bed of k = 1e6 (150 m,
 * 100 N/m, EA 1e7, anchors 140 m out at 50 m depth, fairleads 20 m out at the surface, 41 nodes,
 * 2 kN, 1 step). Times are the process's CPU time, the fastest of REPEAT (run it on one thread,
 * OMP_NUM_THREADS=1: the lines' estimates are otherwise side by side). bench/bench_system_adapt.sh
 * runs it on 3 and 12 legs of both.
 * usage: bench_system_adapt N [SEABED] [REPEAT] | MODEL.yaml [KEY=VALUE]...
 * prints per mode: mode passes nodes outer_iterations line_iterations warm_passes seconds; then
 *        the largest difference of the two kept results' coordinates (metres or radians), the
 *        time warm / cold, and the estimate's seconds. */
#include "study_common.h" /* the clocks */

#include "model/model.h"
#include "solver/solver.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *spread_text(int n, int seabed)
{
    size_t cap = 4096 + (size_t)n * 512;
    char *buf = malloc(cap);
    if (!buf) return NULL;
    double ra = seabed ? 140 : 600, za = seabed ? -50 : -200, zf = seabed ? 0 : -10;
    int at = snprintf(buf, cap, "points:\n");
    for (int i = 0; i < n; i++) {
        double t = 2.0 * PI * i / n;
        at += snprintf(buf + at, cap - (size_t)at,
                       "  a%d: {position: [%.17g, %.17g, %g], fixed: xyz}\n", i, ra * cos(t),
                       ra * sin(t), za);
    }
    at += snprintf(buf + at, cap - (size_t)at,
                   "bodies:\n  platform: {position: [0, 0, 0, 0, 0, 0], fixed: [z, roll, pitch], "
                   "force: [%s]}\nlines:\n",
                   seabed ? "2.0e3, 0, 0, 0, 0, 0" : "4.0e5, 1.5e5, 0, 0, 0, 3.0e6");
    for (int i = 0; i < n; i++) {
        double t = 2.0 * PI * i / n;
        at += snprintf(buf + at, cap - (size_t)at,
                       "  - name: leg%d\n    rod: {segments: [{length: %s}]}\n"
                       "    ends: {start: {point: a%d}, end: {body: platform, offset: [%.17g, "
                       "%.17g, %g]}}\n",
                       i, seabed ? "150, EA: 1.0e7, weight: 100" : "700, EA: 7.5e8, weight: 1300",
                       i, 20 * cos(t), 20 * sin(t), zf);
    }
    snprintf(buf + at, cap - (size_t)at, "%sdiscretization: {nodes: %d, tolerance: 1.0e-7}\n"
             "analysis: {steps: %d}\n",
             seabed ? "seabed: {z: -50, stiffness: 1.0e6}\n" : "", seabed ? 41 : 11,
             seabed ? 1 : 2);
    return buf;
}

/* Model m adapted (cold: every pass from the start), the fastest of repeat runs in *seconds; the
 * last run's system, or NULL when one failed. */
static mf_system *adapted(const mf_model *m, int cold, int repeat, double *seconds)
{
    mf_system *y = NULL;
    *seconds = INFINITY;
    for (int r = 0; r < repeat; r++) {
        mf_system_free(y);
        mf_error err;
        memset(&err, 0, sizeof err);
        double t0 = study_cpu_now();
        y = mf_system_alloc(m, &err);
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
        *seconds = fmin(*seconds, study_cpu_now() - t0);
    }
    printf("%s %d %d %d %d %d %.3f%s%s\n", cold ? "cold" : "warm", y->adapt.passes,
           y->adapt.nodes, y->adapt_work[0], y->adapt_work[1], y->adapt_work[2], *seconds,
           y->adapt.met ? "" : " unmet: ", y->adapt.note);
    return y;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_system_adapt N [SEABED] [REPEAT] | MODEL.yaml [KEY=VALUE]...\n");
        return 1;
    }
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = NULL;
    int repeat = 1;
    size_t len = strlen(argv[1]);
    if (len > 5 && !strcmp(argv[1] + len - 5, ".yaml")) {
        m = mf_model_read(argv[1], argc - 2, (const char *const *)argv + 2, &err);
    } else {
        int n = (int)strtol(argv[1], NULL, 10), seabed = argc > 2 && atoi(argv[2]) != 0;
        repeat = argc > 3 ? atoi(argv[3]) : 3;
        char *text = n > 0 && repeat > 0 ? spread_text(n, seabed) : NULL;
        if (text) m = mf_model_parse(text, strlen(text), "spread", 0, NULL, &err);
        free(text);
    }
    if (!m || m->nline == 0) {
        fprintf(stderr, "bench_system_adapt: %s\n", m ? "not a system" : err.message);
        mf_model_free(m);
        return 1;
    }
    double tw = 0.0, tc = 0.0;
    mf_system *w = adapted(m, 0, repeat, &tw), *c = w ? adapted(m, 1, repeat, &tc) : NULL;
    mf_model_free(m);
    if (!w || !c) {
        mf_system_free(w);
        return 1;
    }
    const double *qw = w->steps[w->nstep - 1].q, *qc = c->steps[c->nstep - 1].q;
    double d = 0.0;
    for (int i = 0; i < w->nq; i++)
        d = fmax(d, fabs(qw[i] - qc[i]));
    double te = INFINITY;
    for (int r = 0; r < repeat; r++) {
        double t0 = study_cpu_now();
        if (mf_system_estimate(w, &err) != MF_OK) break;
        te = fmin(te, study_cpu_now() - t0);
    }
    printf("difference %.3g; time warm/cold %.3f; the points' and bodies' estimate %.3f s\n", d,
           tw / tc, te);
    mf_system_free(w);
    mf_system_free(c);
    return 0;
}
