/* The whole rod's balance (issue 11, item 3) against node count: a cantilever, a buckled column
 * and a catenary, each at home in metres, in millimetres and moved 1e6 from the origin, on 41 …
 * 1281 nodes. For every run: the exit, the largest balance of its steps (force, moment, over the
 * load scale), and where the last step's imbalance sits: the part of it the free rows' residual
 * carries (Newton's, the state's) and the rest, the net force the partition of unity of the
 * assembled rows misses (the assembly's rounding); the Newton iterations, wall time per
 * iteration of the whole run, the largest converged residual. Prints a table
 * (docs/reliability.md "The balance's rounding floor"); `bench_balance quick` stops at 641,
 * `bench_balance all|quick k` runs case k alone. */
#include "model/model.h"
#include "physics/assemble.h"
#include "solver/newton.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct {
    const char *name;
    double unit, shift;
} frame;

/* The rods in unit u (a metre in the model's length unit, forces in newtons), every
 * position moved by d along x and z. */
static void model_text(int c, double u, double d, char *buf, size_t len)
{
    if (c == 0) /* a cantilever, PL^2/EI = 3: a tip rotation of about 60 degrees */
        snprintf(buf, len,
                 "rod: {length: %.17g, EI: %.17g, EA: %.17g}\n"
                 "ends: {start: {position: [%.17g, 0, %.17g], tangent: [1, 0, 0]}, "
                 "end: {force: [0, 0, -3]}}\n",
                 u, u * u, 1e7, d, d);
    else if (c == 1) /* a pinned column at 1.5 times its Euler load, a lateral nudge */
        snprintf(buf, len,
                 "rod: {length: %.17g, EI: %.17g, EA: %.17g}\n"
                 "ends:\n  start: {position: [%.17g, 0, %.17g], fixed: xz}\n"
                 "  end: {position: [%.17g, 0, %.17g], fixed: z, force: [-14.8044066016, 0, 0]}\n"
                 "point_loads: [{s: %.17g, force: [0, 0, 0.01]}]\n",
                 u, u * u, 1e7, d, d, d + u, d, 0.5 * u);
    else if (c == 3) /* tests/test_balance.c's 3 mm rod, clamped, its end moved */
        snprintf(buf, len,
                 "rod: {length: %.17g, EI: %.17g, EA: 1.0e4}\n"
                 "ends: {start: {position: [%.17g, 0, %.17g], tangent: [1, 0, 0]}, "
                 "end: {position: [%.17g, 0, %.17g]}}\n",
                 0.003 * u, 1e-3 * u * u, d, d, d + 0.0025 * u, d + 0.001 * u);
    else if (c == 4) /* tests/test_balance.c's stiff inextensible cantilever */
        snprintf(buf, len,
                 "rod: {length: %.17g, EI: %.17g, EA: .inf}\n"
                 "ends: {start: {position: [%.17g, 0, %.17g], tangent: [1, 0, 0]}, "
                 "end: {force: [0, 0, -100]}}\n",
                 u, 1e7 * u * u, d + 10 * u, d);
    else /* a catenary with a little bending stiffness */
        snprintf(buf, len,
                 "rod: {length: %.17g, EI: %.17g, EA: 1.0e7, weight: %.17g}\n"
                 "ends: {start: {position: [%.17g, 0, %.17g]}, end: {position: [%.17g, 0, "
                 "%.17g]}}\n",
                 100 * u, 10 * u * u, 50 / u, d, d, d + 80 * u, d + 20 * u);
}

/* Σ of the raw residual over the free value rows of the last balance's state, over the load
 * scale (largest component): what Newton left unconverged there. */
static double free_rows(const mf_solver *s, double *rest)
{
    const mf_problem *p = &s->p;
    double F[3] = {0, 0, 0}, m = 0;
    for (int j = 0; j < p->basis->nnodes; j++)
        for (int c = 0; c < p->d; c++) {
            int held = 0;
            for (int e = 0; e < p->nsupport; e++)
                if (p->end[e].node == j && (p->end[e].fixed & (1u << c))) held = 1;
            if (!held) F[c] += s->nw->Rraw[p->lay.vec_dof[2 * j] + c];
        }
    *rest = 0;
    for (int c = 0; c < 3; c++) {
        m = fmax(m, fabs(F[c]) / p->load_scale);
        *rest = fmax(*rest, fabs(F[c] + s->nw->balance_force[c]) / p->load_scale);
    }
    return m;
}

static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

/* `bench_balance time k nodes`: the cost of one Newton iteration's parts at the converged state of
 * case k (the cantilever in metres unless k says otherwise), CPU time, best of 5 rounds: the
 * assembly of residual and tangent with and without the state's low part, the residual alone
 * both ways, and the tangent's factorization. */
static int time_parts(int c, int nodes)
{
    char text[1024], set[64];
    model_text(c, 1.0, 0.0, text, sizeof text);
    snprintf(set, sizeof set, "discretization.nodes=%d", nodes);
    const char *sets[] = {set};
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_parse(text, strlen(text), "bench.yaml", 1, sets, &err);
    if (!m) return 1;
    m->analysis.allow_unstable = 1;
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    if (!s || mf_solver_run(s, &err) != MF_OK) return 1;
    mf_newton *w = s->nw;
    const double *lo = w->lo_on ? w->Ulo : NULL;
    int reps = 20000 / nodes + 2;
    double rcond, best[5] = {INFINITY, INFINITY, INFINITY, INFINITY, INFINITY};
    for (int round = 0; round < 5; round++)
        for (int part = 0; part < 5; part++) {
            double t0 = cpu_ms();
            for (int r = 0; r < reps; r++) {
                mf_assemble_lo(&s->p, w->Uhi, part % 2 ? lo : NULL, 1.0, w->R,
                               part < 2 || part == 4 ? &w->J : NULL);
                if (part == 4) mf_band_factor(&w->J, &rcond);
            }
            double t = cpu_ms() - t0;
            best[part] = fmin(best[part], t / reps);
        }
    printf("%d nodes, low part %s: R+J %.3f ms (with lo %.3f, %+.0f %%), R %.3f ms (with lo "
           "%.3f, %+.0f %%), factorization %.3f ms\n",
           nodes, lo ? "present" : "absent", best[0], best[1], 100 * (best[1] / best[0] - 1),
           best[2], best[3], 100 * (best[3] / best[2] - 1), best[4] - best[0]);
    mf_solver_free(s);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 3 && !strcmp(argv[1], "time")) return time_parts(atoi(argv[2]), atoi(argv[3]));
    static const char *cases[] = {"cantilever", "buckled column", "catenary", "3 mm rod",
                                  "stiff cantilever"};
    static const frame frames[] = {{"m", 1.0, 0.0}, {"mm", 1000.0, 0.0}, {"m +1e6", 1.0, 1e6}};
    static const int nodes[] = {41, 81, 161, 321, 641, 1281};
    int nn = argc > 1 && !strcmp(argv[1], "quick") ? 5 : 6, c0 = 0, c1 = 5;
    if (argc > 2) c0 = c1 = atoi(argv[2]), c1++; /* one case */
    printf("%-16s %-7s %5s %-16s %9s %9s %9s %9s %4s %8s %9s\n", "case", "frame", "nodes", "exit",
           "force", "moment", "free rows", "rest", "its", "ms/it", "residual");
    for (int c = c0; c < c1; c++)
        for (int f = 0; f < 3; f++)
            for (int k = 0; k < nn; k++) {
                char text[1024], set[64];
                model_text(c, frames[f].unit, frames[f].shift, text, sizeof text);
                snprintf(set, sizeof set, "discretization.nodes=%d", nodes[k]);
                const char *sets[] = {set};
                mf_error err;
                memset(&err, 0, sizeof err);
                mf_model *m = mf_model_parse(text, strlen(text), "bench.yaml", 1, sets, &err);
                if (!m) {
                    fprintf(stderr, "%s: %s\n", err.where, err.message);
                    return 1;
                }
                m->analysis.allow_unstable = 1;
                mf_solver *s = mf_solver_alloc(m, &err);
                mf_model_free(m);
                if (!s) return 1;
                struct timespec t0, t1;
                clock_gettime(CLOCK_MONOTONIC, &t0);
                int rc = mf_solver_run(s, &err);
                clock_gettime(CLOCK_MONOTONIC, &t1);
                double ms = 1e3 * (double)(t1.tv_sec - t0.tv_sec) +
                            1e-6 * (double)(t1.tv_nsec - t0.tv_nsec);
                double fb = 0, mb = 0, fr = NAN, rest = NAN, res = 0;
                for (int i = 0; i < s->nstep; i++) {
                    fb = fmax(fb, s->steps[i].balance);
                    mb = fmax(mb, s->steps[i].balance_moment);
                    res = fmax(res, s->steps[i].residual);
                }
                if (rc != MF_OK) { /* the last balance evaluated: the one refused */
                    fb = s->nw->balance;
                    mb = s->nw->balance_moment;
                }
                if (s->nstep > 0 || rc != MF_OK) {
                    const double *U = rc == MF_OK ? s->steps[s->nstep - 1].U : s->U;
                    double lf = rc == MF_OK ? s->steps[s->nstep - 1].load_factor : s->nw->lf;
                    if (mf_newton_balance(s->nw, &s->p, U, lf) == MF_OK) fr = free_rows(s, &rest);
                }
                printf("%-16s %-7s %5d %-16s %9.2e %9.2e %9.2e %9.2e %4d %8.3f %9.2e\n", cases[c],
                       frames[f].name, nodes[k], rc == MF_OK ? "ok" : s->failure.kind, fb, mb, fr,
                       rest, s->total_iterations,
                       ms / (s->total_iterations > 0 ? s->total_iterations : 1), res);
                if (rc != MF_OK) printf("    %s\n", s->failure.reason);
                fflush(stdout);
                mf_solver_free(s);
            }
    return 0;
}
