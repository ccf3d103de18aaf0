/* What the measured studies of bench/ share (study_common.h): the validation cases of
 * tests/test_validation.c against src/analytic, solving, medians, the pool of children and the
 * markdown pieces of docs/defaults.md and docs/methods.md. */
#include "study_common.h"

#include "analytic/analytic.h"
#include "model/model.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- the validation cases -------------------------------------------------------------------- */

void study_case_yaml(int c, char *yaml, size_t len)
{
    if (c == PIN1 || c == PIN2) {
        double ratio = c == PIN1 ? 1.152 : 2.541;
        double P = ratio * PI * PI, imperfection = 0.01 * PI * PI;
        snprintf(yaml, len,
                 "rod: {length: 1, EI: 1, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], fixed: xz}\n"
                 "  end: {position: [1, 0, 0], fixed: z, force: [%.17g, 0, 0]}\n"
                 "point_loads: [{s: 0.5, force: [0, 0, %.17g]}]\n"
                 "discretization: {nodes: 21}\n"
                 "analysis: {steps: 20}\n"
                 "stages: [{steps: 1, set: {point_loads.0.force: [0, 0, 0]}}]\n",
                 -P, imperfection);
    } else if (c == CANT) {
        snprintf(yaml, len,
                 "rod: {length: 1, EI: 1, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                 "  end: {force: [0, 0, %.17g]}\n"
                 "discretization: {nodes: 21}\n"
                 "analysis: {steps: 10}\n",
                 -10.0);
    } else {
        snprintf(yaml, len,
                 "rod: {length: 100, EI: 0, EA: 1e7, weight: 100, stretch_law: hooke}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0]}\n"
                 "  end: {position: [80, 0, 0]}\n"
                 "discretization: {nodes: 21}\n"
                 "analysis: {steps: 2}\n");
    }
}

void study_measure(int c, const mf_solver *s, double e[STUDY_NSLOT])
{
    const mf_step *st = &s->steps[s->nstep - 1];
    const mf_fields *f = &st->nodes;
    int n = f->n - 1;
    for (int k = 0; k < STUDY_NSLOT; k++)
        e[k] = NAN;
    if (c == PIN1 || c == PIN2) {
        double ratio = c == PIN1 ? 1.152 : 2.541;
        mf_elastica_pinned ref;
        if (mf_elastica_pinned_solve(ratio, &ref) == 0)
            e[0] = fabs((1.0 - (f->x[n] - f->x[0])) - ref.shortening);
        /* The internal force is (-P, 0) everywhere; at mid-span the tangent is horizontal. */
        double P = ratio * PI * PI;
        if (n % 2 == 0) e[1] = fabs(f->tension[n / 2] + P) / P;
    } else if (c == CANT) {
        mf_elastica_cantilever ref;
        if (mf_elastica_cantilever_solve(10.0, &ref) == 0) e[0] = fabs(-f->z[n] - ref.deflection);
    } else {
        mf_catenary ref;
        if (mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &ref) == 0) {
            double x, z, T;
            mf_catenary_eval(&ref, 0.0, &x, &z, &T);
            e[0] = fabs(-st->reaction[0][0] - ref.H) / ref.H;
            e[1] = fabs(f->tension[0] - T) / T;
            double Tmax = hypot(ref.H, ref.Va), worst = 0.0;
            for (int i = 0; i < f->n; i++) {
                mf_catenary_eval(&ref, f->s[i], &x, &z, &T);
                worst = fmax(worst, fabs(f->tension[i] - T) / Tmax);
            }
            e[2] = worst;
        }
    }
}

/* ---- solving --------------------------------------------------------------------------------- */

mf_solver *study_alloc(const mf_model *m, double *setup, char *reason, size_t len)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    double t0 = study_now();
    mf_solver *s = mf_solver_alloc(m, &err);
    if (setup) *setup = study_now() - t0;
    if (!s) snprintf(reason, len, "%.300s", err.message);
    return s;
}

int study_run(mf_solver *s, char *reason, size_t len)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    int rc = mf_solver_run(s, &err);
    if (rc != MF_OK)
        snprintf(reason, len, "%.300s", rc == MF_ENOCONVERGE ? s->failure.reason : err.message);
    return rc != MF_OK;
}

mf_solver *study_solve(const mf_model *m, double *setup, char *reason, size_t len)
{
    mf_solver *s = study_alloc(m, setup, reason, len);
    if (s && study_run(s, reason, len)) {
        mf_solver_free(s);
        return NULL;
    }
    return s;
}

int study_cutbacks(const mf_solver *s)
{
    int cutbacks = 0;
    for (int k = 0; k < s->nstep; k++)
        cutbacks += s->steps[k].cutbacks;
    return cutbacks;
}

/* ---- timing ---------------------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double study_median(double *v, int n)
{
    if (n <= 0) return NAN;
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- a pool of children ---------------------------------------------------------------------- */

void study_run_pool(int total, int njobs, double timeout, size_t size, void *results, study_job fn,
                    size_t reason_offset, size_t reason_len)
{
    if (njobs == 0) {
        for (int i = 0; i < total; i++) {
            char *r = (char *)results + (size_t)i * size;
            memset(r, 0, size);
            fn(i, r);
        }
        return;
    }
    typedef struct {
        int index;
        pid_t pid;
        int fd;
    } slot;
    slot *pool = calloc((size_t)njobs, sizeof *pool);
    int next = 0, running = 0, done = 0;
    while (done < total) {
        while (running < njobs && next < total) {
            int fds[2];
            if (pipe(fds) != 0) {
                perror("pipe");
                exit(3);
            }
            fflush(NULL);
            pid_t pid = fork();
            if (pid < 0) {
                perror("fork");
                exit(3);
            }
            if (pid == 0) {
                close(fds[0]);
                alarm((unsigned)ceil(timeout));
                void *r = calloc(1, size);
                fn(next, r);
                ssize_t w = write(fds[1], r, size);
                _exit(w == (ssize_t)size ? 0 : 4);
            }
            close(fds[1]);
            for (int i = 0; i < njobs; i++)
                if (!pool[i].pid) {
                    pool[i] = (slot){next, pid, fds[0]};
                    break;
                }
            next++;
            running++;
        }
        int status;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            perror("waitpid");
            exit(3);
        }
        for (int i = 0; i < njobs; i++) {
            if (pool[i].pid != pid) continue;
            char *r = (char *)results + (size_t)pool[i].index * size;
            memset(r, 0, size);
            size_t got = 0;
            while (got < size) {
                ssize_t k = read(pool[i].fd, r + got, size - got);
                if (k <= 0) break;
                got += (size_t)k;
            }
            close(pool[i].fd);
            char *reason = r + reason_offset;
            if (got != size) {
                memset(r, 0, size);
                if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
                    snprintf(reason, reason_len, "no answer within %g s", timeout);
                else if (WIFSIGNALED(status))
                    snprintf(reason, reason_len, "crashed (signal %d)", WTERMSIG(status));
                else
                    snprintf(reason, reason_len, "no result (exit %d)", WEXITSTATUS(status));
            }
            pool[i].pid = 0;
            running--;
            done++;
            if (isatty(2)) fprintf(stderr, "\r%d/%d", done, total);
            break;
        }
    }
    if (isatty(2)) fprintf(stderr, "\n");
    free(pool);
}

/* ---- output ---------------------------------------------------------------------------------- */

void study_single_threaded(void)
{
    setenv("OPENBLAS_NUM_THREADS", "1", 1);
    setenv("OMP_NUM_THREADS", "1", 1);
}

FILE *study_open(const char *path)
{
    FILE *out = path ? fopen(path, "w") : stdout;
    if (!out) perror(path);
    return out;
}

void study_close(FILE *out)
{
    if (out != stdout) fclose(out);
}

void study_table_begin(FILE *out, const char *prefix, const char *id)
{
    fprintf(out, "<!-- table:%s%s -->\n", prefix, id);
}

void study_table_end(FILE *out, const char *prefix, const char *id)
{
    fprintf(out, "<!-- end:%s%s -->\n\n", prefix, id);
}

void study_fmt_error(char *buf, size_t len, double e)
{
    if (!isfinite(e))
        snprintf(buf, len, "fail");
    else if (e == 0.0)
        snprintf(buf, len, "0");
    else
        snprintf(buf, len, "%.1e", e);
}

void study_fmt_order(char *buf, size_t len, double p)
{
    if (isfinite(p))
        snprintf(buf, len, "%.1f", p);
    else
        snprintf(buf, len, "–");
}
