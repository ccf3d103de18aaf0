/* The study behind the default discretization parameters of the lrpim method (docs/defaults.md).
 *
 * Every setting moves one parameter away from the library's defaults (mf_model_defaults) and
 * solves four validation cases, posed exactly as in tests/test_validation.c, at 11, 21 and 41
 * nodes; the errors are measured against the closed-form references of src/analytic:
 *   pinned elastica P/Pcr = 1.152 and 2.541  error of the end shortening / L
 *   cantilever PL^2/EI = 10                  error of the tip deflection / L
 *   catenary EA = 1e7 (L 100, w 100, X 80)   relative error of the horizontal tension H
 * It also records the Newton iterations of the pinned cases and the condition number of the
 * Hermite RPIM moment matrix G (FORMULATION §6 step 6) over the points of a 21-node rod.
 *
 * Each solve runs in a child process (fork) with a time limit, so that a setting which crashes
 * or hangs is reported as a failure instead of ending the study; -j children run at once.
 * Output: markdown tables on standard output (or -o FILE), each between
 * "<!-- table:ID -->" and "<!-- end:ID -->" lines so that bench/study_defaults.sh can place them.
 *
 *   study_defaults [-j JOBS] [-t SECONDS] [-o FILE] [-c CSV] [--only ID]
 */
#include "analytic/analytic.h"
#include "basis/rbf.h"
#include "model/model.h"
#include "solver/solver.h"

#include <errno.h>
#include <lapacke.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PI 3.14159265358979323846

/* ---- the cases ------------------------------------------------------------------------------- */

enum { PIN1, PIN2, CANT, CATE, NCASE };
static const char *const case_name[NCASE] = {"pinned 1.152", "pinned 2.541", "cantilever 10",
                                             "catenary 1e7"};
static const int NODES[3] = {11, 21, 41};
#define NN 3

/* The model texts of tests/test_validation.c. */
static void case_yaml(int c, char *yaml, size_t len)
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

/* ---- the settings ---------------------------------------------------------------------------- */

#define MAXSET 4
typedef struct {
    char label[96];
    int nset;
    char set[MAXSET][80];
    int grid;   /* node positions: GRID_UNIFORM, GRID_GRADED or GRID_JITTER */
    int result; /* index into the unique settings */
} setting;

enum { GRID_UNIFORM = 0, GRID_GRADED, GRID_JITTER };

typedef struct {
    const char *id, *title;
    int nrow;
    setting row[40];
} study;

#define MAXSTUDY 12
static study studies[MAXSTUDY];
static const char *prefix = "";
static int nstudy;

static study *new_study(const char *id, const char *title)
{
    study *s = &studies[nstudy++];
    s->id = id;
    s->title = title;
    s->nrow = 0;
    return s;
}

static void add_row(study *st, const char *label, int nset, ...)
{
    setting *r = &st->row[st->nrow++];
    snprintf(r->label, sizeof r->label, "%s", label);
    r->nset = nset;
    va_list ap;
    va_start(ap, nset);
    for (int i = 0; i < nset; i++) snprintf(r->set[i], sizeof r->set[i], "%s", va_arg(ap, const char *));
    va_end(ap);
}

static char *fmt_num(char *buf, size_t len, double v)
{
    snprintf(buf, len, "%.10g", v);
    return buf;
}

/* values[0..n) plus the default value when it is not among them, sorted; returns the count. */
static int with_default(const double *values, int n, double def, double *out)
{
    int k = 0, have = 0;
    for (int i = 0; i < n; i++) {
        out[k++] = values[i];
        if (fabs(values[i] - def) <= 1e-12 * fabs(def)) have = 1;
    }
    if (!have && isfinite(def)) out[k++] = def;
    for (int i = 1; i < k; i++)
        for (int j = i; j > 0 && out[j] < out[j - 1]; j--) {
            double t = out[j];
            out[j] = out[j - 1];
            out[j - 1] = t;
        }
    return k;
}

/* The studies, one parameter at a time around the discretization d (the library's defaults, or
 * those with --base overrides). */
static void build_studies(const mf_discretization *d)
{
    char a[80], b[80], lab[96], n1[24], n2[24];
    double v1[16], v2[16];
    int k1, k2;
    study *st;
    double mq_alpha = d->rbf == MF_RBF_MQ ? d->alpha_c : NAN;
    double mq_q = d->rbf == MF_RBF_MQ ? d->q : NAN;

    st = new_study("mq", "mq: alpha_c x q");
    const double mq_a[] = {0.5, 1, 2, 3, 4, 6, 8}, mq_qs[] = {0.98, 1.03, 1.5, 2.5};
    k1 = with_default(mq_a, 7, mq_alpha, v1);
    k2 = with_default(mq_qs, 4, mq_q, v2);
    for (int j = 0; j < k2; j++)
        for (int i = 0; i < k1; i++) {
            snprintf(a, sizeof a, "discretization.shape.alpha_c=%s", fmt_num(n1, sizeof n1, v1[i]));
            snprintf(b, sizeof b, "discretization.shape.q=%s", fmt_num(n2, sizeof n2, v2[j]));
            snprintf(lab, sizeof lab, "alpha_c %s, q %s", n1, n2);
            add_row(st, lab, 3, "discretization.rbf=mq", a, b);
        }

    /* Where the multiquadric degenerates: an integer q makes F a polynomial of degree 2q. */
    st = new_study("mqint", "mq: integer q");
    const double qi_a[] = {1, 4}, qi_q[] = {1, 2};
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            snprintf(a, sizeof a, "discretization.shape.alpha_c=%s", fmt_num(n1, sizeof n1, qi_a[i]));
            snprintf(b, sizeof b, "discretization.shape.q=%s", fmt_num(n2, sizeof n2, qi_q[j]));
            snprintf(lab, sizeof lab, "alpha_c %s, q %s", n1, n2);
            add_row(st, lab, 3, "discretization.rbf=mq", a, b);
        }

    st = new_study("gaussian", "gaussian: alpha_c");
    const double ga[] = {0.01, 0.03, 0.1, 0.3, 1};
    k1 = with_default(ga, 5, d->rbf == MF_RBF_GAUSSIAN ? d->alpha_c : NAN, v1);
    for (int i = 0; i < k1; i++) {
        snprintf(a, sizeof a, "discretization.shape.alpha_c=%s", fmt_num(n1, sizeof n1, v1[i]));
        snprintf(lab, sizeof lab, "alpha_c %s", n1);
        add_row(st, lab, 2, "discretization.rbf=gaussian", a);
    }

    st = new_study("tps", "tps and log: q");
    add_row(st, "tps, q 5", 2, "discretization.rbf=tps", "discretization.shape.q=5");
    add_row(st, "tps, q 7", 2, "discretization.rbf=tps", "discretization.shape.q=7");
    add_row(st, "log, q 6", 2, "discretization.rbf=log", "discretization.shape.q=6");
    add_row(st, "log, q 8", 2, "discretization.rbf=log", "discretization.shape.q=8");

    st = new_study("support", "support radius (nodal spacings)");
    const double su[] = {1.1, 1.5, 2.0, 2.5, 3.0, 3.5, 4.5};
    k1 = with_default(su, 7, d->support, v1);
    for (int i = 0; i < k1; i++) {
        snprintf(a, sizeof a, "discretization.support=%s", fmt_num(n1, sizeof n1, v1[i]));
        snprintf(lab, sizeof lab, "support %s", n1);
        add_row(st, lab, 1, a);
    }

    st = new_study("polynomial", "polynomial degree");
    const double po[] = {3, 4, 5, 6};
    k1 = with_default(po, 4, d->polynomial, v1);
    for (int i = 0; i < k1; i++) {
        snprintf(a, sizeof a, "discretization.polynomial=%d", (int)v1[i]);
        snprintf(lab, sizeof lab, "degree %d", (int)v1[i]);
        add_row(st, lab, 1, a);
    }

    st = new_study("gauss", "Gauss points per piece");
    const double gp[] = {2, 3, 4, 6, 8};
    k1 = with_default(gp, 5, d->gauss, v1);
    for (int i = 0; i < k1; i++) {
        snprintf(a, sizeof a, "discretization.gauss=%d", (int)v1[i]);
        snprintf(lab, sizeof lab, "gauss %d", (int)v1[i]);
        add_row(st, lab, 1, a);
    }

    st = new_study("test", "test functions");
    add_row(st, "hermite", 1, "discretization.test=hermite");
    add_row(st, "quartic", 1, "discretization.test=quartic");

    /* Non-uniform nodes: does the support's effect survive when the spacing varies? */
    st = new_study("grid", "support on non-uniform nodes");
    const double gs[] = {1.1, 1.5, 2.0, 2.5, 3.0};
    k1 = with_default(gs, 5, d->support, v1);
    for (int g = GRID_GRADED; g <= GRID_JITTER; g++)
        for (int i = 0; i < k1; i++) {
            snprintf(a, sizeof a, "discretization.support=%s", fmt_num(n1, sizeof n1, v1[i]));
            snprintf(lab, sizeof lab, "%s, support %s", g == GRID_GRADED ? "graded" : "jittered", n1);
            add_row(st, lab, 1, a);
            st->row[st->nrow - 1].grid = g;
        }
}

/* ---- the resolved discretization of a setting ------------------------------------------------ */

static const char *const rbf_name[] = {"mq", "gaussian", "tps", "log"};

/* The settings' overrides plus the node count, resolved through the real reader. */
/* Overrides given to every setting (--base), before the setting's own. */
#define MAXBASE 8
static const char *base_set[MAXBASE];
static int nbase;

/* Node positions of the non-uniform grids on [0, L], as a YAML list in buf:
 * graded: s = L (x + a sin(2 pi x) / (2 pi)), x = i/(N-1), a = 0.5: spacing (1 + a cos 2 pi x) h,
 *         1.5 h at the ends, 0.5 h at mid-span (ratio 3), mid-span node kept at L/2;
 * jitter: interior nodes moved by up to +-0.25 h, a fixed pseudo-random sequence. */
static void grid_positions(int grid, int nodes, double L, char *buf, size_t len)
{
    size_t k = (size_t)snprintf(buf, len, "discretization.positions=[");
    unsigned long long state = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < nodes && k < len; i++) {
        double x = (double)i / (double)(nodes - 1), v = x;
        if (grid == GRID_GRADED) v = x + 0.5 * sin(2 * PI * x) / (2 * PI);
        else if (i > 0 && i < nodes - 1) {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            double u = (double)(state >> 11) / 9007199254740992.0; /* [0, 1) */
            v = x + 0.25 * (2 * u - 1) / (double)(nodes - 1);
        }
        if (i == nodes - 1) v = 1.0;
        k += (size_t)snprintf(buf + k, len - k, "%s%.15g", i ? "," : "", L * v);
    }
    if (k < len) snprintf(buf + k, len - k, "]");
}

/* The settings' overrides plus the node count, resolved through the real reader. */
static mf_model *setting_model(const setting *r, int c, int nodes, mf_error *err)
{
    char yaml[2048], nodeset[64], positions[4096];
    const char *sets[MAXBASE + MAXSET + 2];
    int n = 0;
    case_yaml(c, yaml, sizeof yaml);
    for (int i = 0; i < nbase; i++) sets[n++] = base_set[i];
    for (int i = 0; i < r->nset; i++) sets[n++] = r->set[i];
    snprintf(nodeset, sizeof nodeset, "discretization.nodes=%d", nodes);
    sets[n++] = nodeset;
    if (r->grid != GRID_UNIFORM) {
        grid_positions(r->grid, nodes, c == CATE ? 100.0 : 1.0, positions, sizeof positions);
        sets[n++] = positions;
    }
    return mf_model_parse(yaml, strlen(yaml), "study.yaml", n, sets, err);
}

/* A key of the discretization, to find settings that resolve to the same model. */
static const char *const grid_name[] = {"uniform", "graded", "jitter"};

static void disc_key(const mf_discretization *d, int grid, char *key, size_t len)
{
    snprintf(key, len, "%s|%.12g|%.12g|%.12g|%d|%d|%d|%s", rbf_name[d->rbf], d->support,
             d->rbf == MF_RBF_TPS || d->rbf == MF_RBF_LOG ? 0.0 : d->alpha_c,
             d->rbf == MF_RBF_GAUSSIAN ? 0.0 : d->q, d->polynomial, d->gauss, (int)d->test,
             grid_name[grid]);
}

/* ---- one solve, in a child ------------------------------------------------------------------- */

typedef struct {
    int ok;             /* 1: converged and measured */
    double error;
    int iterations, cutbacks;
    double seconds;     /* CPU time of the solve (model, table, every step) */
    char reason[320];
} outcome;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void solve_one(const setting *r, int c, int nodes, outcome *o)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    memset(o, 0, sizeof *o);
    double t0 = cpu_now();
    mf_model *m = setting_model(r, c, nodes, &err);
    if (!m) {
        snprintf(o->reason, sizeof o->reason, "model: %.300s", err.message);
        return;
    }
    mf_solver *s = mf_solver_alloc(m, &err);
    mf_model_free(m);
    if (!s) {
        snprintf(o->reason, sizeof o->reason, "%.300s", err.message);
        return;
    }
    int rc = mf_solver_run(s, &err);
    o->iterations = s->total_iterations;
    for (int k = 0; k < s->nstep; k++) o->cutbacks += s->steps[k].cutbacks;
    if (rc != MF_OK) {
        snprintf(o->reason, sizeof o->reason, "%.300s",
                 rc == MF_ENOCONVERGE ? s->failure.reason : err.message);
        mf_solver_free(s);
        return;
    }
    const mf_step *st = &s->steps[s->nstep - 1];
    const mf_fields *f = &st->nodes;
    int n = f->n - 1;
    double e = NAN;
    if (c == PIN1 || c == PIN2) {
        mf_elastica_pinned ref;
        if (mf_elastica_pinned_solve(c == PIN1 ? 1.152 : 2.541, &ref) == 0)
            e = fabs((1.0 - (f->x[n] - f->x[0])) - ref.shortening);
    } else if (c == CANT) {
        mf_elastica_cantilever ref;
        if (mf_elastica_cantilever_solve(10.0, &ref) == 0) e = fabs(-f->z[n] - ref.deflection);
    } else {
        mf_catenary ref;
        if (mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &ref) == 0)
            e = fabs(-st->reaction[0][0] - ref.H) / ref.H;
    }
    mf_solver_free(s);
    o->seconds = cpu_now() - t0;
    if (!isfinite(e)) {
        snprintf(o->reason, sizeof o->reason, "non-finite result");
        return;
    }
    o->ok = 1;
    o->error = e;
}

/* ---- the moment matrix ----------------------------------------------------------------------- */

/* Condition number (1-norm) of G of FORMULATION §6 step 6, worst over 4 points per interval of a
 * rod of 21 evenly spaced nodes, supports chosen as in src/basis/lrpim.c (nodes within support
 * spacings, at least enough for the polynomial terms). Scaled coordinates: independent of h. */
static double moment_condition(const mf_discretization *d)
{
    const mf_rbf *rbf = mf_rbf_get(d->rbf);
    int n = 21, m = d->polynomial + 1, nmin = (m + 1) / 2 + 1;
    if (nmin < 3) nmin = 3;
    double worst = 0.0;
    for (int iv = 0; iv + 1 < n; iv++)
        for (int k = 0; k < 4; k++) {
            double s = iv + (k + 0.5) / 4.0, centre = iv + 0.5, eps = 1e-12;
            int lo = iv, hi = iv + 1;
            while (lo > 0 && s - (lo - 1) <= d->support + eps) lo--;
            while (hi < n - 1 && (hi + 1) - s <= d->support + eps) hi++;
            while (hi - lo + 1 < nmin && (lo > 0 || hi < n - 1)) {
                if (lo == 0) hi++;
                else if (hi == n - 1) lo--;
                else if (centre - (lo - 1) <= (hi + 1) - centre) lo--;
                else hi++;
            }
            int ns = hi - lo + 1, dim = 2 * ns + m;
            if (2 * ns < m) return INFINITY;
            double *G = calloc((size_t)dim * (size_t)dim, sizeof *G);
            lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)dim);
            if (!G || !ipiv) {
                free(G);
                free(ipiv);
                return NAN;
            }
#define GA(r, c) G[(size_t)(c) * (size_t)dim + (size_t)(r)]
            for (int a = 0; a < ns; a++) {
                double xa = (lo + a) - s;
                for (int b = 0; b < ns; b++) {
                    double f[5];
                    rbf->eval(xa - ((lo + b) - s), d->alpha_c, d->q, f);
                    GA(a, b) = f[0];
                    GA(a, ns + b) = -f[1];
                    GA(ns + a, b) = f[1];
                    GA(ns + a, ns + b) = -f[2];
                }
                for (int j = 0; j < m; j++) {
                    GA(a, 2 * ns + j) = GA(2 * ns + j, a) = pow(xa, j);
                    GA(ns + a, 2 * ns + j) = GA(2 * ns + j, ns + a) = j ? j * pow(xa, j - 1) : 0.0;
                }
            }
#undef GA
            double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', dim, dim, G, dim), rcond = 0.0;
            lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, dim, dim, G, dim, ipiv);
            if (info == 0) info = LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', dim, G, dim, anorm, &rcond);
            free(G);
            free(ipiv);
            double cond = info == 0 && rcond > 0.0 ? 1.0 / rcond : INFINITY;
            if (!(cond <= worst)) worst = cond;
        }
    return worst;
}

/* ---- the job pool ---------------------------------------------------------------------------- */

typedef struct {
    setting rep;   /* the first setting with this resolved discretization */
    char key[1200];
    double cond;
    char model_error[1100];
    outcome out[NCASE][NN];
} unique;

static unique *uniq;
static int nuniq;

typedef struct {
    int u, c, k;
    pid_t pid;
    int fd;
} job;

static void run_jobs(int njobs, double timeout)
{
    int total = nuniq * NCASE * NN, next = 0, running = 0, done = 0;
    job *pool = calloc((size_t)(njobs ? njobs : 1), sizeof *pool);
    for (int i = 0; i < njobs; i++) pool[i].pid = 0;
    while (done < total) {
        while ((running < njobs || njobs == 0) && next < total) {
            int u = next / (NCASE * NN), c = (next / NN) % NCASE, k = next % NN;
            next++;
            if (uniq[u].model_error[0]) {
                outcome *o = &uniq[u].out[c][k];
                memset(o, 0, sizeof *o);
                snprintf(o->reason, sizeof o->reason, "%.300s", uniq[u].model_error);
                done++;
                continue;
            }
            if (njobs == 0) { /* --serial: in this process, for a debugger */
                solve_one(&uniq[u].rep, c, NODES[k], &uniq[u].out[c][k]);
                done++;
                continue;
            }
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
                outcome o;
                solve_one(&uniq[u].rep, c, NODES[k], &o);
                ssize_t w = write(fds[1], &o, sizeof o);
                _exit(w == (ssize_t)sizeof o ? 0 : 4);
            }
            close(fds[1]);
            for (int i = 0; i < njobs; i++)
                if (!pool[i].pid) {
                    pool[i] = (job){u, c, k, pid, fds[0]};
                    break;
                }
            running++;
        }
        if (!running) continue;
        int status;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            perror("waitpid");
            exit(3);
        }
        for (int i = 0; i < njobs; i++) {
            if (pool[i].pid != pid) continue;
            outcome *o = &uniq[pool[i].u].out[pool[i].c][pool[i].k];
            memset(o, 0, sizeof *o);
            ssize_t got = read(pool[i].fd, o, sizeof *o);
            close(pool[i].fd);
            if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
                snprintf(o->reason, sizeof o->reason, "no answer within %g s", timeout);
            else if (WIFSIGNALED(status))
                snprintf(o->reason, sizeof o->reason, "crashed (signal %d)", WTERMSIG(status));
            else if (got != (ssize_t)sizeof *o)
                snprintf(o->reason, sizeof o->reason, "no result (exit %d)", WEXITSTATUS(status));
            pool[i].pid = 0;
            running--;
            done++;
            if (isatty(2)) fprintf(stderr, "\r%d/%d solves", done, total);
            break;
        }
    }
    if (isatty(2)) fprintf(stderr, "\n");
    free(pool);
}

/* ---- the tables ------------------------------------------------------------------------------ */

/* Geometric mean of the four cases' errors at 41 nodes; NaN when one failed. */
static double geomean41(const unique *u)
{
    double sum = 0.0;
    for (int c = 0; c < NCASE; c++) {
        const outcome *o = &u->out[c][NN - 1];
        if (!o->ok) return NAN;
        sum += log(fmax(o->error, 1e-16));
    }
    return exp(sum / NCASE);
}

static double order21_41(const outcome *o)
{
    if (!o[1].ok || !o[2].ok || !(o[1].error > 0) || !(o[2].error > 0)) return NAN;
    return log(o[1].error / o[2].error) / log(40.0 / 20.0);
}

/* Footnoted failure reasons of one table. */
typedef struct {
    int n;
    char text[16][320];
} notes;

static int note_of(notes *nt, const char *reason)
{
    char r[320];
    snprintf(r, sizeof r, "%s", reason);
    /* Drop the places that differ between nodes counts (s = ...), so reasons group. */
    for (int i = 0; i < nt->n; i++)
        if (!strcmp(nt->text[i], r)) return i + 1;
    if (nt->n == 16) return 16;
    snprintf(nt->text[nt->n++], sizeof nt->text[0], "%s", r);
    return nt->n;
}

static void simplify_reason(const char *in, char *out, size_t len)
{
    /* "shape functions singular at s = 0.0125" -> "shape functions singular"; numbers in a
     * Newton message are kept out so that the footnotes group by cause. */
    snprintf(out, len, "%s", in);
    char *p;
    if ((p = strstr(out, " at s = "))) *p = 0;
    if ((p = strstr(out, " (residual"))) {
        char *q = strchr(p, ')');
        if (q) memmove(p, q + 1, strlen(q + 1) + 1);
    }
    if ((p = strstr(out, "; the increment was cut"))) {
        snprintf(p, len - (size_t)(p - out), "; every cut-back failed");
    }
}

static void cell_error(char *buf, size_t len, double e)
{
    if (e == 0.0) snprintf(buf, len, "0");
    else snprintf(buf, len, "%.1e", e);
}

/* --only takes a comma-separated list of study ids. */
static int wanted(const char *only, const char *id)
{
    if (!only) return 1;
    size_t n = strlen(id);
    for (const char *p = only; (p = strstr(p, id)); p += n)
        if ((p == only || p[-1] == ',') && (p[n] == 0 || p[n] == ',')) return 1;
    return 0;
}

static int is_default(const unique *u, const char *defkey) { return !strcmp(u->key, defkey); }

static void print_table(FILE *out, const study *st, const char *defkey)
{
    notes nt;
    nt.n = 0;
    fprintf(out, "<!-- table:%s%s -->\n", prefix, st->id);
    fprintf(out, "| %s |", st->title);
    for (int c = 0; c < NCASE; c++) fprintf(out, " %s |", case_name[c]);
    fprintf(out, " mean at 41 | Newton its | cond(G) | CPU ms at 41 |\n|---|");
    for (int c = 0; c < NCASE; c++) fprintf(out, "---|");
    fprintf(out, "---|---|---|---|\n");
    for (int i = 0; i < st->nrow; i++) {
        const unique *u = &uniq[st->row[i].result];
        int def = is_default(u, defkey);
        fprintf(out, "| %s%s%s |", def ? "**" : "", st->row[i].label,
                def ? (nbase ? "** (reference)" : "** (default)") : "");
        for (int c = 0; c < NCASE; c++) {
            char cell[256] = "", part[64];
            for (int k = 0; k < NN; k++) {
                const outcome *o = &u->out[c][k];
                if (o->ok) cell_error(part, sizeof part, o->error);
                else {
                    char r[320];
                    simplify_reason(o->reason, r, sizeof r);
                    snprintf(part, sizeof part, "fail<sup>%d</sup>", note_of(&nt, r));
                }
                strcat(cell, part);
                if (k < NN - 1) strcat(cell, " · ");
            }
            double p = order21_41(u->out[c]);
            if (isfinite(p)) snprintf(part, sizeof part, " (%.1f)", p);
            else snprintf(part, sizeof part, " (–)");
            strcat(cell, part);
            fprintf(out, " %s |", cell);
        }
        /* Newton iterations of the two pinned cases at 21 nodes (all steps and sub-steps). */
        char its[96] = "";
        for (int c = PIN1; c <= PIN2; c++) {
            const outcome *o = &u->out[c][1];
            char part[48];
            if (o->ok && o->cutbacks) snprintf(part, sizeof part, "%d (%d cut)", o->iterations, o->cutbacks);
            else if (o->ok) snprintf(part, sizeof part, "%d", o->iterations);
            else snprintf(part, sizeof part, "–");
            strcat(its, part);
            if (c == PIN1) strcat(its, " / ");
        }
        char cond[32], gm[32];
        if (st->row[i].grid != GRID_UNIFORM) snprintf(cond, sizeof cond, "–");
        else if (isfinite(u->cond)) snprintf(cond, sizeof cond, "%.0e", u->cond);
        else snprintf(cond, sizeof cond, "singular");
        double g = geomean41(u);
        if (isfinite(g)) snprintf(gm, sizeof gm, "%.1e", g);
        else snprintf(gm, sizeof gm, "–");
        double ms = 0.0;
        int all = 1;
        for (int c = 0; c < NCASE; c++) {
            ms += 1e3 * u->out[c][2].seconds;
            all = all && u->out[c][2].ok;
        }
        char tm[32];
        if (all) snprintf(tm, sizeof tm, "%.0f", ms);
        else snprintf(tm, sizeof tm, "–");
        fprintf(out, " %s | %s | %s | %s |\n", gm, its, cond, tm);
    }
    /* The best row by the mean error at 41 nodes, and the rows within a factor 3 of it. */
    int best = -1;
    double gbest = INFINITY;
    for (int i = 0; i < st->nrow; i++) {
        double g = geomean41(&uniq[st->row[i].result]);
        if (isfinite(g) && g < gbest) {
            gbest = g;
            best = i;
        }
    }
    if (best >= 0 && st->nrow > 1) {
        fprintf(out, "\nLowest mean error at 41 nodes: %s (%.1e). Within a factor 3 of it:",
                st->row[best].label, gbest);
        int first = 1;
        for (int i = 0; i < st->nrow; i++) {
            double g = geomean41(&uniq[st->row[i].result]);
            if (i != best && isfinite(g) && g <= 3.0 * gbest) {
                fprintf(out, "%s %s", first ? "" : ";", st->row[i].label);
                first = 0;
            }
        }
        fprintf(out, "%s.\n", first ? " none" : "");
    }
    if (nt.n) {
        fprintf(out, "\n");
        for (int i = 0; i < nt.n; i++) fprintf(out, "<sup>%d</sup> %s  \n", i + 1, nt.text[i]);
    }
    fprintf(out, "<!-- end:%s%s -->\n\n", prefix, st->id);
}

static void print_csv(FILE *out)
{
    fprintf(out, "setting,case,nodes,ok,error,iterations,cutbacks,seconds,cond,reason\n");
    for (int u = 0; u < nuniq; u++)
        for (int c = 0; c < NCASE; c++)
            for (int k = 0; k < NN; k++) {
                const outcome *o = &uniq[u].out[c][k];
                fprintf(out, "\"%s\",%s,%d,%d,%.6e,%d,%d,%.3f,%.3e,\"%s\"\n", uniq[u].key,
                        case_name[c], NODES[k], o->ok, o->ok ? o->error : NAN, o->iterations,
                        o->cutbacks, o->seconds, uniq[u].cond, o->reason);
            }
}

int main(int argc, char **argv)
{
    int njobs = 2, serial = 0;
    double timeout = 60.0;
    const char *outpath = NULL, *csvpath = NULL, *only = NULL;
    prefix = "";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-j") && i + 1 < argc) njobs = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-t") && i + 1 < argc) timeout = atof(argv[++i]);
        else if (!strcmp(argv[i], "-o") && i + 1 < argc) outpath = argv[++i];
        else if (!strcmp(argv[i], "-c") && i + 1 < argc) csvpath = argv[++i];
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else if (!strcmp(argv[i], "--base") && i + 1 < argc && nbase < MAXBASE) base_set[nbase++] = argv[++i];
        else if (!strcmp(argv[i], "--serial")) serial = 1;
        else if (!strcmp(argv[i], "--prefix") && i + 1 < argc) prefix = argv[++i];
        else {
            fprintf(stderr, "usage: %s [-j JOBS] [-t SECONDS] [-o FILE.md] [-c FILE.csv] [--only ID]\n",
                    argv[0]);
            return 1;
        }
    }
    if (njobs < 1) njobs = 1;
    if (serial) njobs = 0;
    setenv("OPENBLAS_NUM_THREADS", "1", 1);
    setenv("OMP_NUM_THREADS", "1", 1);

    /* The default discretization, as the reader resolves a model that names nothing. */
    setting none;
    memset(&none, 0, sizeof none);
    mf_error err;
    mf_model *m0 = setting_model(&none, PIN1, 21, &err);
    if (!m0) {
        fprintf(stderr, "the pinned model does not read: %s\n", err.message);
        return 2;
    }
    char defkey[1200];
    disc_key(&m0->disc, GRID_UNIFORM, defkey, sizeof defkey);
    mf_discretization d0 = m0->disc;
    d0.positions = NULL;
    mf_model_free(m0);
    build_studies(&d0);

    /* Unique resolved discretizations (the default appears in several studies). */
    int maxu = 1;
    for (int s = 0; s < nstudy; s++) maxu += studies[s].nrow;
    uniq = calloc((size_t)maxu, sizeof *uniq);
    for (int s = 0; s < nstudy; s++) {
        if (!wanted(only, studies[s].id)) continue;
        for (int i = 0; i < studies[s].nrow; i++) {
            setting *r = &studies[s].row[i];
            char key[1200];
            mf_model *m = setting_model(r, PIN1, 21, &err);
            if (m) disc_key(&m->disc, r->grid, key, sizeof key);
            else snprintf(key, sizeof key, "invalid:%s:%s", r->label, err.message);
            int u;
            for (u = 0; u < nuniq; u++)
                if (!strcmp(uniq[u].key, key)) break;
            if (u == nuniq) {
                unique *q = &uniq[nuniq++];
                q->rep = *r;
                snprintf(q->key, sizeof q->key, "%s", key);
                if (m) q->cond = moment_condition(&m->disc);
                else {
                    q->cond = NAN;
                    snprintf(q->model_error, sizeof q->model_error, "model: %.300s", err.message);
                }
            }
            r->result = u;
            mf_model_free(m);
        }
    }

    double t0 = now();
    run_jobs(njobs, timeout);
    double elapsed = now() - t0;

    FILE *out = outpath ? fopen(outpath, "w") : stdout;
    if (!out) {
        perror(outpath);
        return 2;
    }
    fprintf(out, "<!-- table:%sdefaults -->\n", prefix);
    fprintf(out, "| parameter | default |\n|---|---|\n");
    fprintf(out, "| rbf | %s |\n| shape.alpha_c | %g |\n| shape.q | %g |\n| support | %g |\n"
                 "| polynomial | %d |\n| gauss | %d |\n| test | %s |\n",
            rbf_name[d0.rbf], d0.alpha_c, d0.q, d0.support, d0.polynomial, d0.gauss,
            d0.test == MF_TEST_HERMITE ? "hermite" : "quartic");
    fprintf(out, "<!-- end:%sdefaults -->\n\n", prefix);
    for (int s = 0; s < nstudy; s++)
        if (wanted(only, studies[s].id)) print_table(out, &studies[s], defkey);
    fprintf(out, "<!-- table:%sruntime -->\n%d distinct settings, %d solves, %.0f s wall time with "
                 "%d parallel solves.\n<!-- end:%sruntime -->\n",
            prefix, nuniq, nuniq * NCASE * NN, elapsed, njobs, prefix);
    if (outpath) fclose(out);
    if (csvpath) {
        FILE *c = fopen(csvpath, "w");
        if (c) {
            print_csv(c);
            fclose(c);
        }
    }
    free(uniq);
    return 0;
}
