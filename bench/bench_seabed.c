/* The seabed line against its closed form (issue 14, "Performance"): the laid line of issue 14
 * (L = 150, w = 100 N/m, EA = 1e7, EI = 0, anchor on the seabed at the origin, fairlead at
 * (120, 0, 50), k = 1e9) solved on even nodes, against mfrod's own closed-form laid catenary
 * (mf_catenary_laid_solve to a fairlead w/k higher, the resting part w/k below the bed, and the
 * shape sampled at the same nodes). The solve is timed from the model to the converged last step
 * (set-up and every load step, without what its record computes when read: fields, stability,
 * error estimates); the fastest of the repeats. bench/bench_seabed.sh runs it and writes the
 * table into docs/benchmarks.md.
 * usage: bench_seabed NODES [STEPS] [REPEAT] [STIFFNESS]
 * prints: nodes steps stiffness iterations first_step_iterations setup_ms solve_ms newton_ms
 *         closed_us ratio fairlead_tension_error position_error later_step_iterations
 * (later_step_iterations: the most any step after the first took; 0 with one step)
 * (solve_ms: set-up and steps; newton_ms: the time inside Newton; ratio: solve over closed) */
#include "study_common.h" /* the clocks */

#include "analytic/analytic.h"
#include "model/model.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LINE_L 150.0  /* unstretched length */
#define LINE_W 100.0  /* weight per length */
#define LINE_EA 1.0e7 /* axial stiffness */
#define FAIR_X 120.0  /* the fairlead */
#define FAIR_Z 50.0

/* The closed form at the nodes s[i]: the laid catenary's position (x, z) into xz[2 i]. The
 * result of the last call is kept in *laid. */
static int closed_form(double k, int n, const double *s, double *xz, mf_catenary_laid *laid)
{
    double pen = LINE_W / k;
    if (mf_catenary_laid_solve(LINE_L, LINE_W, LINE_EA, FAIR_X, FAIR_Z + pen, laid) != 0) return -1;
    mf_catenary hang = {.L0 = LINE_L - laid->LB,
                        .w = LINE_W,
                        .EA = LINE_EA,
                        .law = MF_LAW_HOOKE,
                        .H = laid->H,
                        .Va = 0};
    for (int i = 0; i < n; i++) {
        double x, z, T;
        if (s[i] <= laid->LB) {
            x = s[i] * (1 + laid->H / LINE_EA);
            z = 0.0;
        } else {
            mf_catenary_eval(&hang, s[i] - laid->LB, &x, &z, &T);
            x += laid->x_touchdown;
        }
        xz[2 * i] = x;
        xz[2 * i + 1] = z - pen;
    }
    return 0;
}

int main(int argc, char **argv)
{
    int nodes = argc > 1 ? (int)strtol(argv[1], NULL, 10) : 121;
    int steps = argc > 2 ? (int)strtol(argv[2], NULL, 10) : 10;
    int repeat = argc > 3 ? (int)strtol(argv[3], NULL, 10) : 5;
    double k = argc > 4 ? strtod(argv[4], NULL) : 1e9;
    if (nodes < 2 || steps < 1 || repeat < 1 || !(k > 0)) {
        fprintf(stderr, "usage: bench_seabed NODES [STEPS] [REPEAT] [STIFFNESS]\n");
        return 1;
    }
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "rod: {length: %g, EI: 0, EA: %g, weight: %g}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [%g, 0, %g]}}\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: {nodes: %d}\nanalysis: {steps: %d}\n",
             LINE_L, LINE_EA, LINE_W, FAIR_X, FAIR_Z, k, nodes, steps);
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_parse(yaml, strlen(yaml), "bench", 0, NULL, &err);
    if (!m) {
        fprintf(stderr, "bench_seabed: %s\n", err.message);
        return 1;
    }
    double t_solve = INFINITY, t_setup = INFINITY, t_newton = INFINITY, T = NAN, dpos = 0.0;
    int its = 0, first = 0, later = 0;
    double *s_at = malloc(sizeof(double) * (size_t)nodes);
    double *xz = malloc(sizeof(double) * 2 * (size_t)nodes);
    int rc = s_at && xz ? 0 : 1;
    for (int r = 0; r < repeat && rc == 0; r++) {
        double t0 = study_now();
        mf_solver *s = mf_solver_alloc(m, &err);
        t_setup = fmin(t_setup, study_now() - t0);
        if (!s || mf_solver_steps(s, &err) != MF_OK) {
            fprintf(stderr, "bench_seabed: %s\n", s ? s->failure.reason : err.message);
            mf_solver_free(s);
            rc = 1;
            break;
        }
        t_solve = fmin(t_solve, study_now() - t0);
        t_newton = fmin(t_newton, s->newton_seconds);
        its = s->total_iterations;
        first = s->steps[0].iterations;
        later = 0;
        for (int j = 1; j < s->nstep; j++)
            if (s->steps[j].iterations > later) later = s->steps[j].iterations;
        const mf_step *st = &s->steps[s->nstep - 1];
        T = hypot(st->reaction[1][0], st->reaction[1][2]);
        /* The nodes' positions against the closed form's at the same arc lengths. */
        const mf_problem *p = &s->p;
        for (int j = 0; j < nodes; j++)
            s_at[j] = p->basis->node_s[j];
        mf_catenary_laid laid;
        if (r == 0 && closed_form(k, nodes, s_at, xz, &laid) == 0) {
            int zc = p->d - 1;
            for (int j = 0; j < nodes; j++) {
                double x = s->U[p->lay.vec_dof[2 * j]] + p->origin[0];
                double z = s->U[p->lay.vec_dof[2 * j] + zc] + p->origin[zc];
                dpos = fmax(dpos, hypot(x - xz[2 * j], z - xz[2 * j + 1]));
            }
        }
        mf_solver_free(s);
    }
    /* The closed form: solve and sample, repeated until it has run a tenth of a second. */
    mf_catenary_laid laid;
    double t_closed = INFINITY, sink = 0.0;
    for (int r = 0; r < 5 && rc == 0; r++) {
        int reps = 0;
        double t0 = study_now(), t1 = t0;
        while (t1 - t0 < 0.02 && rc == 0) {
            if (closed_form(k, nodes, s_at, xz, &laid) != 0) {
                fprintf(stderr, "bench_seabed: no laid catenary\n");
                rc = 1;
                break;
            }
            sink += xz[2 * (nodes - 1)];
            reps++;
            t1 = study_now();
        }
        t_closed = fmin(t_closed, (t1 - t0) / reps);
    }
    double Tref = rc == 0 ? hypot(laid.H, laid.VF) : NAN;
    if (rc == 0)
        printf("%d %d %g %d %d %.4g %.4g %.4g %.4g %.4g %.3g %.3g %d\n", nodes, steps, k, its,
               first, 1e3 * t_setup, 1e3 * t_solve, 1e3 * t_newton, 1e6 * t_closed,
               t_solve / t_closed, fabs(T / Tref - 1), dpos, later);
    if (!(sink == sink)) rc = 1; /* keeps the closed form's loop */
    free(s_at);
    free(xz);
    mf_model_free(m);
    return rc;
}
