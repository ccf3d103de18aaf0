/* Scaling benchmark (issue 2): wall time of a static solve, of a Newton iteration and of the banded
 * factorization alone, and peak memory, for one model size per run. bench/run.sh calls it for
 * N = 11 ... 100,001 in planar and 3D and writes docs/benchmarks.md.
 * usage: bench_scaling planar|3d NODES [REPEAT]   prints one markdown-ready line of numbers. */
#include "study_common.h" /* the clocks and study_time_iteration, inline */

#include "model/model.h"
#include "solver/solver.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_scaling planar|3d NODES [REPEAT]\n");
        return 1;
    }
    int three = !strcmp(argv[1], "3d"), nodes = atoi(argv[2]);
    int repeat = argc > 3 ? atoi(argv[3]) : 1;
    /* A 100 m line of 100 N/m between supports, EI = 10 N m^2: the catenary example with
     * bending stiffness; in 3D the far support is moved out of the x-z plane. */
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}\n"
             "ends:\n  start: {position: [0, 0, 0]}\n  end: {position: [%s]}\n"
             "discretization: {nodes: %d}\nanalysis: {steps: 1}\n",
             three ? "60, 50, 10" : "80, 0, 0", nodes);
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_parse(yaml, strlen(yaml), "bench", 0, NULL, &err);
    if (!m) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    double t_alloc = 0, t_run = 0, t_factor = 0, t_assemble = 0, t_newton = 0;
    int iterations = 0, equations = 0, bandwidth = 0;
    for (int r = 0; r < repeat; r++) {
        double t0 = study_now();
        mf_solver *s = mf_solver_alloc(m, &err);
        double t1 = study_now();
        if (!s || mf_solver_run(s, &err) != MF_OK) {
            fprintf(stderr, "solve failed: %s\n", err.message);
            return 1;
        }
        double t2 = study_now();
        t_alloc += t1 - t0;
        t_run += t2 - t1;
        iterations = s->total_iterations;
        t_newton += s->newton_seconds;
        equations = s->p.lay.ndof;
        bandwidth = s->p.kl + s->p.ku + 1;
        /* The factorization alone, and one assembly of residual and tangent, at the solution. */
        double assemble, factor;
        study_time_iteration(s, &assemble, &factor);
        t_assemble += assemble;
        t_factor += factor;
        mf_solver_free(s);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    /* nodes equations bandwidth iterations setup_ms solve_ms per_iteration_ms factor_ms
     * assemble_ms peak_MB; solve includes the post-processing of the converged state, an
     * iteration is the time inside Newton divided by the iterations. */
    printf("%d %d %d %d %.6g %.6g %.6g %.6g %.6g %.1f\n", nodes, equations, bandwidth, iterations,
           1e3 * t_alloc / repeat, 1e3 * t_run / repeat, 1e3 * t_newton / repeat / iterations,
           1e3 * t_factor / repeat, 1e3 * t_assemble / repeat, (double)ru.ru_maxrss / 1024.0);
    mf_model_free(m);
    return 0;
}
