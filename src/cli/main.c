/* mfrod: the command line (README.md "Command line"), a program on the public API
 * (include/mfrod.h) alone. The only place that prints and chooses the exit status: 0 every step
 * converged, 1 invalid model or command line (nothing is solved, no file written), 2 a step
 * failed after every retry (converged steps kept). */
#include "cli.h"
#include "mfrod.h"
#include "plot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char usage[] =
    "usage: mfrod solve MODEL.yaml [-o DIR] [--json] [--set KEY=VALUE]... [--max-output SIZE]\n"
    "                   [--quiet]\n"
    "       mfrod check MODEL.yaml [--set KEY=VALUE]...\n"
    "       mfrod plot RESULT.json [-o DIR] [--format png|svg]\n"
    "       mfrod sweep MODEL.yaml [CASES.csv] [-o DIR] [--jobs N] [--resume] ... (sweep --help)\n"
    "       mfrod import moordyn FILE.dat [-o MODEL.yaml]\n"
    "       mfrod --version | --help | solve --help\n";

static const char solve_help[] =
    "mfrod solve MODEL.yaml [options]\n"
    "  Solves the static equilibrium of the rod in MODEL.yaml by load steps, then every stage,\n"
    "  and writes into the output directory (steps numbered from 1):\n"
    "    result.json      the result document: every converged step, the summary, any failure\n"
    "    history.csv      a row per step: end reactions, tensions and angles, layback,\n"
    "                     touchdown, anchor uplift, maximum tension, minimum bend radius\n"
    "    step_NNNN.csv    the fields at the nodes of step NNNN\n"
    "    step_NNNN.vtp    the same step for ParaView (the samples when given, else the nodes)\n"
    "    result.pvd       the steps in order, a time series for ParaView\n"
    "  A system (a model with lines: points, bodies, lines) writes result.json (every point's\n"
    "  and body's position, force and stiffness, every line's end forces), history.csv,\n"
    "  system.pvd, and each line's own files in lines/NAME/ (docs/systems.md).\n"
    "  Step files of an earlier run past this run's last step are removed; a second run into\n"
    "  the same directory while this one runs is refused (DIR/.mfrod.lock).\n"
    "options:\n"
    "  -o DIR            output directory (default: output.directory of the model, else results)\n"
    "  --json            print the result document on standard output, and nothing else there\n"
    "  --set KEY=VALUE   override a model key by its dotted path before solving; VALUE is YAML:\n"
    "                    --set discretization.nodes=41 --set ends.end.position=[90,0,20]\n"
    "                    list items by index: --set point_loads.0.force=[0,0,-500]\n"
    "  --max-output SIZE refuse, before solving, a run whose files would pass SIZE (bytes, or\n"
    "                    with k, M, G or T: 500M, 4G; default 2G): as --set output.max_bytes=\n"
    "  --quiet           no progress on standard error\n"
    "exit status: 0 converged, 1 invalid model or command line, 2 a step did not converge or\n"
    "the last equilibrium is unstable (unless analysis.allow_unstable: true; the converged steps\n"
    "are written and the result says where and why it stopped).\n";

int mf_cli_stdout_status(void)
{
    if (fflush(stdout) == 0 && !ferror(stdout)) return 0;
    fprintf(stderr, "mfrod: error: cannot write standard output: %s\n", strerror(errno));
    return 1;
}

static void print_error(const mf_error *err)
{
    if (err->where[0])
        fprintf(stderr, "%s: error: %s\n", err->where, err->message);
    else
        fprintf(stderr, "mfrod: error: %s\n", err->message);
}

typedef struct {
    int on;
    struct timespec t0;
    int stage, step, nsteps;
    int total, completed, last_stage, last_step; /* steps of the whole run, and done */
} progress_state;

static double elapsed(const progress_state *p)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - p->t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - p->t0.tv_nsec);
}

static void progress(void *ctx, int stage, int step, int nsteps, int iteration, double residual,
                     int done)
{
    progress_state *p = ctx;
    if (!p->on) return;
    if (stage >= 0) {
        p->stage = stage;
        p->step = step;
        p->nsteps = nsteps;
    }
    double t = elapsed(p);
    if (done && (stage != p->last_stage || step != p->last_step)) {
        p->completed++;
        p->last_stage = stage;
        p->last_step = step;
    }
    char left[48] = "";
    if (p->completed > 0 && p->total > p->completed)
        snprintf(left, sizeof left, ", about %.0f s left",
                 t / p->completed * (p->total - p->completed));
    fprintf(stderr, "\r\033[Kstage %d step %d/%d (%d of %d)  Newton %d  residual %.2e  %.1f s%s%s",
            p->stage, done ? p->step : p->step + 1, p->nsteps ? p->nsteps : 1, p->completed,
            p->total, iteration, residual, t, left, done ? "" : " ...");
    fflush(stderr);
}

/* A vector as [x, y, z]; a component below 1e-9 of the largest prints as 0 (the rounding of a
 * zero, such as 2.7e-09 beside 11554, is not a number to read). */
static void vec_print(FILE *f, const double v[3])
{
    double scale = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
    double c[3];
    for (int k = 0; k < 3; k++)
        c[k] = fabs(v[k]) < 1e-9 * scale || v[k] == 0.0 ? 0.0 : v[k];
    fprintf(f, "[%.6g, %.6g, %.6g]", c[0], c[1], c[2]);
}

/* The index of the first converged step whose equilibrium is unstable (-1: none). */
static int first_unstable(const mf_solver_handle *s, int nsteps)
{
    for (int k = 0; k < nsteps; k++) {
        mf_step_info st;
        if (mf_solver_step(s, k, &st, NULL) == MF_OK && st.stable == 0) return k;
    }
    return -1;
}

/* The step of the converged step index k: "stage S step N". */
static mf_step_info step_info(const mf_solver_handle *s, int k)
{
    mf_step_info st;
    mf_solver_step(s, k, &st, NULL);
    return st;
}

static void print_summary(const mf_model_handle *m, const mf_solver_handle *s, const char *dir)
{
    char eb[32]; /* an error estimate printed (mf_cli_estimate) */
    mf_model_properties mp;
    mf_solution_info in;
    mf_model_info(m, &mp, NULL);
    mf_solver_info(s, &in, NULL);
    printf("mfrod %s%s%s\n", MF_VERSION, mp.title ? ": " : "", mp.title ? mp.title : "");
    printf("  %s, %d nodes, %d equations (%s), %d step%s, %d Newton iteration%s: %s\n", mp.method,
           in.nodes, in.equations, in.dimension == 2 ? "planar x-z" : "3D", in.nsteps,
           in.nsteps == 1 ? "" : "s", in.newton_iterations, in.newton_iterations == 1 ? "" : "s",
           in.converged ? "converged" : "NOT CONVERGED");
    if (in.nsteps > 0) {
        int last = in.nsteps - 1;
        mf_step_info st = step_info(s, last);
        printf("  at stage %d step %d (load factor %g), residual %.2e:\n", st.stage, st.step,
               st.load_factor, st.residual);
        printf("    reaction at start  ");
        vec_print(stdout, st.reaction_start);
        printf("\n    reaction at end    ");
        vec_print(stdout, st.reaction_end);
        for (int a = 0; a < mp.attachments; a++) {
            double sa = 0.0, r[3] = {0, 0, 0};
            mf_model_attachment(m, a, &sa, NULL, NULL);
            mf_solver_attachment_reaction(s, last, a, r, NULL);
            printf("\n    reaction at s = %-5g", sa);
            vec_print(stdout, r);
        }
        printf("\n");
        if (in.adapt_passes > 0 && in.adapt_met)
            printf("    adaptive nodes     %d nodes in %d pass%s: error estimate %s <= "
                   "tolerance %.2g\n",
                   in.nodes, in.adapt_passes, in.adapt_passes == 1 ? "" : "es",
                   mf_cli_estimate(in.adapt_estimate, eb), in.adapt_tolerance);
        else if (in.adapt_passes > 0)
            printf("  WARNING: tolerance %.2g NOT MET: error estimate %s on %d nodes after %d "
                   "pass%s (%s); \"met\": false in result.json\n",
                   in.adapt_tolerance, mf_cli_estimate(in.adapt_estimate, eb), in.nodes,
                   in.adapt_passes, in.adapt_passes == 1 ? "" : "es", in.adapt_note);
        mf_step_info tmax = step_info(s, in.max_tension_step);
        printf("    maximum tension    %.6g at s = %.6g (stage %d step %d)%s\n", in.max_tension,
               in.max_tension_s, tmax.stage, tmax.step,
               in.max_tension_resolved == 0
                   ? " NOT RESOLVED: the error estimate of the tension is above 1e-3"
                   : "");
        if (isfinite(in.min_bend_radius)) {
            mf_step_info bmin = step_info(s, in.min_bend_radius_step);
            printf("    minimum bend radius %.6g at s = %.6g (stage %d step %d)%s\n",
                   in.min_bend_radius, in.min_bend_radius_s, bmin.stage, bmin.step,
                   in.min_bend_radius_resolved == 0
                       ? " NOT RESOLVED: the position's error estimate allows a curvature error "
                         "above a tenth there"
                       : "");
        } else
            printf("    minimum bend radius: straight (no curvature)\n");
        int nseg = mf_solver_nsegments(s, NULL);
        for (int k = 0; nseg > 1 && k < nseg; k++) {
            mf_segment_info g;
            if (mf_solver_segment(s, k, &g, NULL) != MF_OK) break;
            printf("    segment %d (s %g .. %g): maximum tension %.6g at s = %.6g", k, g.s0, g.s1,
                   g.max_tension, g.max_tension_s);
            if (isfinite(g.utilization)) printf(", %.3g %% of MBL", 100.0 * g.utilization);
            if (isfinite(g.min_bend_radius))
                printf(", bend radius >= %.6g", g.min_bend_radius);
            printf("\n");
        }
        if (mp.seabed) {
            double td[16];
            int ntd = mf_solver_touchdowns(s, last, td, 16, NULL);
            if (ntd == 0) printf("    touchdown          none\n");
            for (int i = 0; i < ntd; i++)
                printf("    touchdown          s = %.6g\n", td[i]);
        }
        for (int k = 0; k < in.nsteps; k++) {
            mf_step_info sn = step_info(s, k), a;
            if (sn.escaped_start && sn.escape_by == 0)
                printf("  unstable start left: the initial shape converged to an unstable "
                       "equilibrium (%d negative eigenvalues); a perturbation along a mode "
                       "(amplitude %.3g L) reached stage %d step %d\n",
                       sn.escape_negative, sn.escape_amplitude, sn.stage, sn.step);
            else if (sn.escaped_start)
                printf("  unstable start left: the initial shape converged to an unstable "
                       "equilibrium (%d negative eigenvalues); %s reached stage %d step %d\n",
                       sn.escape_negative,
                       sn.escape_by == 1 ? "the catenary start" : "a continuation in EI",
                       sn.stage, sn.step);
            if (!sn.snap_through) continue;
            a = step_info(s, sn.snap_from_step);
            printf("  snap-through: limit point at stage %d parameter %.6g; from stage %d step %d "
                   "to stage %d step %d (arc length over the unstable part)\n",
                   sn.stage, sn.snap_stage_parameter, a.stage, a.step, sn.stage, sn.step);
        }
        /* Unstable points on a snap-through's path (between the stable step before its limit
         * and the one it lands on) are the path arc length traced, which the rod jumps over;
         * others are equilibria the rod would sit in. */
        int jumped = 0, other = -1, from = in.nsteps;
        for (int k = in.nsteps - 1; k >= 0; k--) { /* backwards: each snap's from step first */
            mf_step_info sk = step_info(s, k);
            if (sk.stable == 0 && k > from) jumped++;
            else if (sk.stable == 0) other = k;
            if (k <= from) from = in.nsteps;
            if (sk.snap_through) from = sk.snap_from_step;
        }
        if (jumped > 0)
            printf("  note: %d of %d equilibria are unstable points of a snap-through's path, "
                   "which the rod jumps over (\"stable\": false in result.json)\n",
                   jumped, in.nsteps);
        if (other >= 0) {
            mf_step_info u = step_info(s, other);
            printf("  WARNING: %d of %d equilibria are UNSTABLE (from stage %d step %d, load "
                   "factor %g): a small disturbance makes the rod jump to another shape; "
                   "\"stable\": false in result.json\n",
                   in.unstable_steps - jumped, in.nsteps, u.stage, u.step, u.load_factor);
        }
    }
    if (!in.converged)
        printf("  stopped at stage %d step %d (load factor %g): %s\n", in.failure_stage,
               in.failure_step, in.failure_load_factor, mf_solver_failure(s));
    if (in.nsteps > 1)
        printf("  results in %s/ (result.json, history.csv, result.pvd, step_0001.csv/.vtp ... "
               "step_%04d.csv/.vtp)\n",
               dir, in.nsteps);
    else if (in.nsteps == 1)
        printf("  results in %s/ (result.json, history.csv, result.pvd, step_0001.csv/.vtp)\n", dir);
    else
        printf("  no step converged: %s/result.json records the failure\n", dir);
}

/* Takes the run's lock on its output directory, DIR/.mfrod.lock (a POSIX record lock, released
 * when the program ends, however it ends): a second run into the same directory at once would
 * interleave its files with this one's. Returns the lock's descriptor, or -1 after printing why
 * (another run holds it; the file cannot be made). */
static int lock_output(const char *dir)
{
    size_t n = strlen(dir) + 16;
    char *path = malloc(n);
    if (!path) return -1;
    snprintf(path, n, "%s/.mfrod.lock", dir);
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
        fprintf(stderr, "%s: error: cannot make the lock file %s: %s\n", dir, path, strerror(errno));
        free(path);
        return -1;
    }
    struct flock l = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
    if (fcntl(fd, F_SETLK, &l) != 0) {
        int e = errno;
        struct flock held = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
        if (e == EACCES || e == EAGAIN) {
            char who[48] = "";
            if (fcntl(fd, F_GETLK, &held) == 0 && held.l_type != F_UNLCK)
                snprintf(who, sizeof who, " (process %ld)", (long)held.l_pid);
            fprintf(stderr,
                    "%s: error: another mfrod run%s is writing into this output directory (%s is "
                    "locked): wait for it to finish, or give another -o DIR\n",
                    dir, who, path);
        } else
            fprintf(stderr, "%s: error: cannot lock %s: %s\n", dir, path, strerror(e));
        close(fd);
        free(path);
        return -1;
    }
    free(path);
    return fd;
}

/* The options of solve and check; check takes --set only. */
typedef struct {
    const char *model_path, *outdir;
    int json, quiet, nset, help;
    const char **sets;   /* [argc] */
    char max_output[64]; /* --max-output as "output.max_bytes=N", one of sets */
} options;

/* SIZE of --max-output as "output.max_bytes=N" into out: a number of bytes, or with a decimal
 * suffix k, M, G or T (an optional B after it). 0, or 1 after printing the fault. */
static int max_output_set(const char *size, char *out, size_t n)
{
    char *end;
    double v = strtod(size, &end);
    const char *suffixes = "kKmMgGtT";
    const char *at = *end ? strchr(suffixes, *end) : NULL;
    if (at) {
        int thousands = 1 + (int)(at - suffixes) / 2; /* k 1, M 2, G 3, T 4 */
        v *= pow(1e3, thousands);
        end++;
    }
    if (*end == 'B' || *end == 'b') end++;
    if (end == size || *end || !isfinite(v) || !(v > 0)) {
        fprintf(stderr, "mfrod: error: --max-output needs a size in bytes, such as 500M or 4G "
                        "(got '%s')\n",
                size);
        return 1;
    }
    snprintf(out, n, "output.max_bytes=%.17g", v);
    return 0;
}

/* Parses argv into o; returns 0, or 1 after printing the fault. */
static int parse_options(const char *cmd, int solve, int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->sets = calloc((size_t)argc + 1, sizeof *o->sets);
    if (!o->sets) return 1;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int max_output = solve && !strcmp(a, "--max-output");
        int takes_value = !strcmp(a, "--set") || max_output ||
                          (solve && (!strcmp(a, "-o") || !strcmp(a, "--output")));
        if (takes_value && i + 1 >= argc) {
            fprintf(stderr, "mfrod: error: %s needs %s\n%s", a,
                    max_output            ? "a size (500M, 4G)"
                    : strcmp(a, "--set") ? "a directory"
                                          : "KEY=VALUE",
                    usage);
            return 1;
        }
        if (solve && (!strcmp(a, "--help") || !strcmp(a, "-h")))
            o->help = 1;
        else if (max_output || (solve && !strncmp(a, "--max-output=", 13))) {
            /* One rule of the output's size (src/model/sizes.c): the option is a model key. */
            if (max_output_set(max_output ? argv[++i] : a + 13, o->max_output, sizeof o->max_output))
                return 1;
            o->sets[o->nset++] = o->max_output;
        }
        else if (takes_value && strcmp(a, "--set") != 0)
            o->outdir = argv[++i];
        else if (solve && !strcmp(a, "--json"))
            o->json = 1;
        else if (solve && (!strcmp(a, "--quiet") || !strcmp(a, "-q")))
            o->quiet = 1;
        else if (!strcmp(a, "--set"))
            o->sets[o->nset++] = argv[++i];
        else if (!strncmp(a, "--set=", 6))
            o->sets[o->nset++] = a + 6;
        else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "mfrod: error: unknown option '%s'\n%s", a, usage);
            return 1;
        } else if (!o->model_path)
            o->model_path = a;
        else {
            fprintf(stderr, "mfrod: error: one model file only (got '%s' too)\n%s", a, usage);
            return 1;
        }
    }
    if (!o->help && !o->model_path) {
        fprintf(stderr, "mfrod: error: %s needs a model file\n%s", cmd, usage);
        return 1;
    }
    return 0;
}

/* The model of the options, or NULL after printing the fault. */
static mf_model_handle *read_model(const options *o)
{
    mf_error err;
    mf_model_handle *m =
        mf_model_open_set(o->model_path, o->nset, (const char *const *)o->sets, &err);
    if (!m) print_error(&err);
    return m;
}

static int cmd_solve(int argc, char **argv)
{
    options o;
    if (parse_options("solve", 1, argc, argv, &o)) {
        free(o.sets);
        return 1;
    }
    if (o.help) {
        fputs(solve_help, stdout);
        free(o.sets);
        return 0;
    }
    mf_model_handle *m = read_model(&o);
    free(o.sets);
    if (!m) return 1;
    const char *model_path = o.model_path, *outdir = o.outdir;
    int json = o.json, quiet = o.quiet;
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model_properties mp;
    mf_model_info(m, &mp, NULL);
    if (!outdir) outdir = mp.output_directory ? mp.output_directory : "results";
    char *dir = strdup(outdir);
    mf_solver_handle *s = NULL;
    int status = 1, lock = -1;
    if (!dir) goto done;
    /* Discretize first (the model's last checks), then the output directory: both before
     * anything is solved, and nothing is created for a model that is refused. */
    s = mf_solver_create(m, &err);
    if (!s) {
        print_error(&err);
        goto done;
    }
    if (mf_output_directory(dir, &err) != MF_OK) {
        print_error(&err);
        goto done;
    }
    lock = lock_output(dir);
    if (lock < 0) goto done;
    progress_state ps = {.on = !quiet && isatty(2), .last_stage = -1, .last_step = -1};
    ps.total = mp.steps;
    clock_gettime(CLOCK_MONOTONIC, &ps.t0);
    mf_solver_set_progress(s, progress, &ps, NULL);
    int rc = mf_solver_solve(s, &err);
    if (ps.on) fprintf(stderr, "\r\033[K");
    if (rc != MF_OK && rc != MF_ENOCONVERGE) {
        print_error(&err);
        goto done;
    }
    if (mf_solver_write(s, dir, &err) != MF_OK) {
        print_error(&err);
        goto done;
    }
    mf_solution_info in;
    mf_solver_info(s, &in, NULL);
    if (json) {
        char *text = mf_solver_json(s, &err);
        if (!text) {
            print_error(&err);
            goto done;
        }
        fputs(text, stdout);
        mf_free(text);
    } else if (mf_solver_nlines(s, NULL) > 0)
        mf_cli_print_system(m, s, dir);
    else
        print_summary(m, s, dir);
    if (json && in.unstable_steps > 0) {
        mf_step_info u = step_info(s, first_unstable(s, in.nsteps));
        fprintf(stderr, "%s: warning: %d equilibria are unstable, from stage %d step %d\n",
                model_path, in.unstable_steps, u.stage, u.step);
    }
    if (rc == MF_ENOCONVERGE)
        fprintf(stderr, "%s: error: stage %d step %d %s (%s): %s\n", model_path,
                in.failure_stage, in.failure_step,
                strcmp(in.failure_kind, "unstable_equilibrium") ? "did not converge" : "is unstable",
                in.failure_kind, mf_solver_failure(s));
    status = rc == MF_OK ? 0 : 2;
    if (mf_cli_stdout_status()) status = 1;
done:
    if (lock >= 0) close(lock); /* the lock ends with the run */
    mf_solver_destroy(s);
    mf_model_destroy(m);
    free(dir);
    return status;
}

static int cmd_check(int argc, char **argv)
{
    options o;
    if (parse_options("check", 0, argc, argv, &o)) {
        free(o.sets);
        return 1;
    }
    mf_model_handle *m = read_model(&o);
    free(o.sets);
    if (!m) return 1;
    mf_error err;
    char *yaml = mf_model_yaml(m, &err);
    int status = yaml ? 0 : 1;
    if (yaml) {
        fputs(yaml, stdout);
        if (mf_cli_stdout_status()) status = 1;
    } else
        print_error(&err);
    mf_free(yaml);
    mf_model_destroy(m);
    return status;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage, stderr);
        return 1;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
        printf("mfrod %s\n", MF_VERSION);
        return 0;
    }
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        fputs(usage, stdout);
        fputs("\nRun 'mfrod solve --help' for the options of solve. The model format is in the "
              "README and docs/model-format.md.\n",
              stdout);
        return 0;
    }
    if (!strcmp(cmd, "solve")) return cmd_solve(argc - 2, argv + 2);
    if (!strcmp(cmd, "check")) return cmd_check(argc - 2, argv + 2);
    if (!strcmp(cmd, "plot")) return mf_plot_main(argc - 2, argv + 2);
    if (!strcmp(cmd, "sweep")) return mf_sweep_main(argc - 2, argv + 2);
    if (!strcmp(cmd, "import")) return mf_cli_import(argc - 2, argv + 2);
    fprintf(stderr, "mfrod: error: unknown command '%s'\n%s", cmd, usage);
    return 1;
}
