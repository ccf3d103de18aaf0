/* Cost of a system against its lines solved alone (issue 13, "Performance"): a platform held in
 * heave, roll and pitch on N catenary legs of 41 nodes (700 m, 1300 N/m, anchors 600 m out at
 * 200 m depth), pulled by 100 kN, against one such leg solved as a one-line model between its
 * anchor and its fairlead, planar as a one-line model of it is (2D), and the same in 3D, as a
 * system's leg is solved. Both are timed without the fields, stability checks and error
 * estimates their records compute when read. bench/bench_system.sh runs it over N and threads.
 * With SEABED 1 every leg (and the one line) lies on a seabed at the anchors' depth (stiffness
 * 1e5 N/m^2), and the last column counts the system's steps the damped iteration took.
 * usage: bench_system N [REPEAT] [NODES] [SEABED]   prints: N nodes one_line_ms system_ms ratio_to_N_lines
 *        outer_iterations line_iterations_per_line threads one_line_3d_ms ratio_to_N_3d_lines
 *        clock (cpu: the process's CPU time, on one thread; wall: the wall clock, on more) */
#include "study_common.h" /* the clocks */

#include "model/model.h"
#include "solver/solver.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define PI 3.14159265358979323846

static const char *seabed_text = "    seabed: {z: -200, stiffness: 1.0e5}\n";

static char *system_text(int n, int nodes, int seabed)
{
    size_t cap = 4096 + (size_t)n * 512;
    char *buf = malloc(cap);
    if (!buf) return NULL;
    int at = snprintf(buf, cap, "points:\n");
    for (int i = 0; i < n; i++) {
        double t = 2.0 * PI * i / n;
        at += snprintf(buf + at, cap - (size_t)at,
                       "  a%d: {position: [%.17g, %.17g, -200], fixed: xyz}\n", i, 600 * cos(t),
                       600 * sin(t));
    }
    at += snprintf(buf + at, cap - (size_t)at,
                   "bodies:\n  platform: {position: [0, 0, 0, 0, 0, 0], fixed: [z, roll, pitch], "
                   "force: [1.0e5, 0, 0, 0, 0, 0]}\nlines:\n");
    for (int i = 0; i < n; i++) {
        double t = 2.0 * PI * i / n;
        at += snprintf(buf + at, cap - (size_t)at,
                       "  - name: leg%d\n"
                       "    rod: {segments: [{length: 700, EA: 7.5e8, weight: 1300}]}\n"
                       "    ends: {start: {point: a%d}, end: {body: platform, offset: [%.17g, "
                       "%.17g, -10]}}\n"
                       "    discretization: {nodes: %d}\n%s",
                       i, i, 20 * cos(t), 20 * sin(t), nodes, seabed ? seabed_text : "");
    }
    return buf;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? (int)strtol(argv[1], NULL, 10) : 12;
    int repeat = argc > 2 ? (int)strtol(argv[2], NULL, 10) : 5;
    int nodes = argc > 3 ? (int)strtol(argv[3], NULL, 10) : 41;
    int seabed = argc > 4 ? (int)strtol(argv[4], NULL, 10) : 0;
    if (n < 1 || repeat < 1 || nodes < 2) {
        fprintf(stderr, "usage: bench_system N [REPEAT] [NODES]\n");
        return 1;
    }
    mf_error err;
    memset(&err, 0, sizeof err);
    /* One leg alone: its fairlead where the platform's start puts it. */
    char one[512];
    snprintf(one, sizeof one,
             "rod: {length: 700, EA: 7.5e8, weight: 1300}\n"
             "ends: {start: {position: [600, 0, -200]}, end: {position: [20, 0, -10]}}\n"
             "discretization: {nodes: %d}\n%s",
             nodes, seabed ? seabed_text + 4 : "");
    mf_model *m1 = mf_model_parse(one, strlen(one), "one", 0, NULL, &err);
    mf_model *m3 = m1 ? mf_model_copy(m1) : NULL;
    if (m3) m3->force_3d = 1; /* the unknowns and band of a system's leg */
    char *text = system_text(n, nodes, seabed);
    mf_model *ms = text ? mf_model_parse(text, strlen(text), "system", 0, NULL, &err) : NULL;
    free(text);
    if (!m1 || !m3 || !ms) {
        fprintf(stderr, "bench_system: %s\n", err.message);
        return 1;
    }
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    /* On one thread the process's CPU time, which other jobs on a shared machine do not stretch
     * the way they stretch the wall clock; on more, the wall clock. */
    double (*now)(void) = threads == 1 ? study_cpu_now : study_now;
    double t_one = INFINITY, t_one3 = INFINITY, t_sys = INFINITY;
    int outer = 0, line_its = 0, damped = 0;
    for (int r = 0; r < repeat; r++) {
        double t0 = now();
        mf_solver *s = mf_solver_alloc(m1, &err);
        if (!s || mf_solver_steps(s, &err) != MF_OK) {
            fprintf(stderr, "bench_system: one line: %s\n", err.message);
            return 1;
        }
        t_one = fmin(t_one, now() - t0);
        mf_solver_free(s);
        t0 = now();
        s = mf_solver_alloc(m3, &err);
        if (!s || s->p.d != 3 || mf_solver_steps(s, &err) != MF_OK) {
            fprintf(stderr, "bench_system: one line in 3D: %s\n", err.message);
            return 1;
        }
        t_one3 = fmin(t_one3, now() - t0);
        mf_solver_free(s);
        t0 = now();
        mf_system *y = mf_system_alloc(ms, &err);
        if (!y || mf_system_run(y, &err) != MF_OK) {
            fprintf(stderr, "bench_system: system: %s\n", y ? y->failure.reason : err.message);
            return 1;
        }
        t_sys = fmin(t_sys, now() - t0);
        outer = y->total_iterations;
        damped = y->damped_steps;
        line_its = 0;
        for (int l = 0; l < y->nline; l++)
            line_its += y->line[l]->total_iterations;
        mf_system_free(y);
    }
    printf("%d %d %.4g %.4g %.3f %d %.1f %d %.4g %.3f %s", n, nodes, 1e3 * t_one, 1e3 * t_sys,
           t_sys / (n * t_one), outer, (double)line_its / n, threads, 1e3 * t_one3,
           t_sys / (n * t_one3), threads == 1 ? "cpu" : "wall");
    if (seabed) printf(" %d", damped);
    putchar('\n');
    mf_model_free(m1);
    mf_model_free(m3);
    mf_model_free(ms);
    return 0;
}
