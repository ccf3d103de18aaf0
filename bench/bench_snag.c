/* Snag-history benchmark (issue 4): a 200-step quasi-static history of a seabed cable hooked at
 * mid-span, on 201 evenly spaced nodes, timed whole (set-up, every step's Newton solve, the
 * record of each step: fields at nodes and samples, reactions, stability check). bench/run.sh runs
 * every case and writes its table into docs/benchmarks.md.
 * usage: bench_snag CASE [NODES] [STEPS]    CASE: lift | lift-stiff | trawl
 * prints: case nodes equations steps seconds ms/step iterations/step max-iterations cutbacks
 *         newton-seconds */
#include "model/model.h"
#include "solver/solver.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_snag lift|lift-stiff|trawl [NODES] [STEPS]\n");
        return 1;
    }
    const char *name = argv[1];
    int nodes = argc > 2 ? atoi(argv[2]) : 201, steps = argc > 3 ? atoi(argv[3]) : 200;
    char yaml[2048];
    if (!strcmp(name, "lift") || !strcmp(name, "lift-stiff")) {
        /* examples/snag.yaml: 202 m of cable between anchors 200 m apart, EI = 0, hooked at
         * mid-span and lifted from 2 to 10 m on a frictionless seabed (planar). */
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 202, EI: 0, EA: 1.0e7, weight: 100}\n"
                 "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}\n"
                 "attachments: [{s: 101, position: [0, 0, 2]}]\n"
                 "seabed: {z: 0, stiffness: %s}\n"
                 "discretization: {nodes: %d}\n"
                 "analysis: {steps: 1}\n"
                 "stages: [{steps: %d, set: {attachments.0.position: [0, 0, 10]}}]\n"
                 "output: {samples: 1001}\n",
                 strcmp(name, "lift") ? "1.0e9" : "1.0e5", nodes, steps - 1);
    } else if (!strcmp(name, "trawl")) {
        /* examples/trawl.yaml on even nodes: a power cable (EI = 1e4, EA = 5e8, 200 N/m) on a
         * seabed with friction 0.6 (k = 1e7), hooked at mid-span, lifted to 5 m in a fifth of
         * the steps and dragged 20 m sideways in the rest (3D). */
        int lift = steps / 5;
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 500, EI: 1.0e4, EA: 5.0e8, weight: 200}\n"
                 "ends:\n"
                 "  start: {position: [-250, 0, -50], fixed: yz, force: [-5000, 0, 0]}\n"
                 "  end: {position: [250, 0, -50], fixed: yz, force: [5000, 0, 0]}\n"
                 "attachments: [{s: 250, position: [0, 0, -49.5]}]\n"
                 "seabed: {z: -50, stiffness: 1.0e7, friction: 0.6}\n"
                 "discretization: {nodes: %d}\n"
                 "analysis: {steps: 1}\n"
                 "stages:\n"
                 "  - {steps: %d, set: {attachments.0.position: [0, 0, -45]}}\n"
                 "  - {steps: %d, set: {attachments.0.position: [0, 20, -45]}}\n"
                 "output: {samples: 2001}\n",
                 nodes, lift - 1, steps - lift);
    } else {
        fprintf(stderr, "bench_snag: unknown case %s\n", name);
        return 1;
    }
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_parse(yaml, strlen(yaml), "bench_snag", 0, NULL, &err);
    if (!m) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    double t0 = now();
    mf_solver *s = mf_solver_alloc(m, &err);
    if (!s || mf_solver_run(s, &err) != MF_OK) {
        fprintf(stderr, "bench_snag %s: %s %s\n", name, err.message, s ? s->failure.reason : "");
        return 1;
    }
    double seconds = now() - t0;
    int max_it = 0, cutbacks = 0;
    for (int i = 0; i < s->nstep; i++) {
        if (s->steps[i].iterations > max_it) max_it = s->steps[i].iterations;
        cutbacks += s->steps[i].cutbacks;
    }
    printf("%s %d %d %d %.4g %.4g %.3g %d %d %.4g\n", name, nodes, s->p.lay.ndof, s->nstep, seconds,
           1e3 * seconds / s->nstep, (double)s->total_iterations / s->nstep, max_it, cutbacks,
           s->newton_seconds);
    mf_solver_free(s);
    mf_model_free(m);
    return 0;
}
