/* Writers of the result document and the per-step CSV files (docs/model-format.md "The result
 * document"). Numbers are printed with 17 significant digits, so they read back exactly; a
 * non-finite number is never printed (the solver refuses to record one). */
#include "io/result.h"
#include "io/segments.h"
#include "io/history.h"
#include "io/outdir.h"
#include "io/vtk.h"
#include "physics/hessian.h"
#include "physics/loads.h"
#include "physics/seabed.h"
#include "solver/record.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *method_name(mf_method m)
{
    return m == MF_METHOD_FEM ? "fem" : m == MF_METHOD_RPIM ? "rpim" : "lrpim";
}

void mf_result_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; p && *p; p++) {
        switch (*p) {
        case '"':
            fputs("\\\"", f);
            break;
        case '\\':
            fputs("\\\\", f);
            break;
        case '\n':
            fputs("\\n", f);
            break;
        case '\r':
            fputs("\\r", f);
            break;
        case '\t':
            fputs("\\t", f);
            break;
        default:
            if (*p < 0x20)
                fprintf(f, "\\u%04x", *p);
            else
                fputc(*p, f);
        }
    }
    fputc('"', f);
}

void mf_result_json_number(FILE *f, double v)
{
    if (!isfinite(v)) v = 0.0; /* unreachable: recorded states are finite */
    if (v == 0.0) v = 0.0;     /* no "-0" */
    fprintf(f, "%.17g", v);
}

void mf_result_json_array(FILE *f, const double *v, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; i++) {
        if (i) fputc(',', f);
        mf_result_json_number(f, v[i]);
    }
    fputc(']', f);
}

/* Item k of n of the list `list`: {"s": s, "name": v}, the list opened before the first. */
static void json_point(FILE *f, const char *list, int k, int n, double s, const char *name,
                       const double v[3])
{
    if (k == 0) fprintf(f, " \"%s\": [", list);
    fputs(k ? ", {\"s\": " : "{\"s\": ", f);
    mf_result_json_number(f, s);
    fprintf(f, ", \"%s\": ", name);
    mf_result_json_array(f, v, 3);
    fputs(k + 1 == n ? "}],\n" : "}", f);
}

static void json_fields(FILE *f, const mf_fields *fd, const mf_solver *s)
{
    const char *names[] = {"s",         "x",      "y",       "z",     "tension",
                           "curvature", "lambda", "stretch", "moment"};
    const double *cols[] = {fd->s,         fd->x,      fd->y,       fd->z,     fd->tension,
                            fd->curvature, fd->lambda, fd->stretch, fd->moment};
    fputc('{', f);
    for (int k = 0; k < 9; k++) {
        if (k) fputs(", ", f);
        fprintf(f, "\"%s\": ", names[k]);
        mf_result_json_array(f, cols[k], fd->n);
    }
    mf_result_json_segment_of(f, s, fd);
    fputc('}', f);
}

/* "error_estimate": {"position": ..., "tension": ..., "reactions": ...}, null where NAN. */
static void json_estimate(FILE *f, const double e[3])
{
    static const char *const name[3] = {"position", "tension", "reactions"};
    fputs("\"error_estimate\": {", f);
    for (int q = 0; q < 3; q++) {
        fprintf(f, "%s\"%s\": ", q ? ", " : "", name[q]);
        if (isfinite(e[q]))
            mf_result_json_number(f, e[q]);
        else
            fputs("null", f);
    }
    fputc('}', f);
}

/* ,"adapt": {"passes", "nodes", "tolerance", "error_estimate", "met", "note"} (solver/adapt.h):
 * the node loop of discretization.tolerance; note only when not met. */
void mf_result_json_adapt(FILE *f, const mf_adapt_report *a)
{
    fprintf(f, ",\n \"adapt\": {\"passes\": %d, \"nodes\": %d, \"tolerance\": ", a->passes,
            a->nodes);
    mf_result_json_number(f, a->tolerance);
    fputs(", ", f);
    json_estimate(f, a->estimate);
    fprintf(f, ", \"met\": %s", a->met ? "true" : "false");
    if (!a->met) {
        fputs(", \"note\": ", f);
        mf_result_json_string(f, a->note);
    }
    fputc('}', f);
}

void mf_result_summary(const mf_solver *s, mf_summary *sum)
{
    sum->max_tension = -INFINITY;
    sum->max_tension_s = 0.0;
    sum->max_tension_step = -1;
    sum->min_bend_radius = INFINITY;
    sum->min_bend_radius_s = 0.0;
    sum->min_bend_radius_step = -1;
    sum->unstable_steps = 0;
    sum->first_unstable = -1;
    mf_run_view run;
    mf_record_view(s, &run);
    for (int q = 0; q < 3; q++)
        sum->error_estimate[q] = 0.0;
    for (int k = 0; k < run.nstep; k++) {
        const mf_step *st = mf_record_at(s, k);
        if (st->stable == 0 && sum->unstable_steps++ == 0) sum->first_unstable = k;
        for (int q = 0; q < 3; q++) /* NAN, once met, stays: fmax would drop it */
            sum->error_estimate[q] = isnan(sum->error_estimate[q]) || isnan(st->error_estimate[q])
                                         ? NAN
                                         : fmax(sum->error_estimate[q], st->error_estimate[q]);
        /* Samples are denser than nodes when given; use both. */
        const mf_fields *sets[2] = {&st->nodes, &st->samples};
        for (int g = 0; g < 2; g++) {
            const mf_fields *fd = sets[g];
            for (int i = 0; i < fd->n; i++) {
                if (fd->tension[i] > sum->max_tension) {
                    sum->max_tension = fd->tension[i];
                    sum->max_tension_s = fd->s[i];
                    sum->max_tension_step = k;
                }
                if (fd->curvature[i] > 0 && 1.0 / fd->curvature[i] < sum->min_bend_radius) {
                    sum->min_bend_radius = 1.0 / fd->curvature[i];
                    sum->min_bend_radius_s = fd->s[i];
                    sum->min_bend_radius_step = k;
                }
            }
        }
    }
    sum->max_tension_resolved = sum->min_bend_radius_resolved = -1;
    if (sum->max_tension_step >= 0) {
        double e = mf_record_at(s, sum->max_tension_step)->error_estimate[1];
        if (isfinite(e)) sum->max_tension_resolved = e <= MF_RESOLVED_TENSION;
    }
    if (sum->min_bend_radius_step >= 0 && isfinite(sum->min_bend_radius)) {
        double e = mf_record_at(s, sum->min_bend_radius_step)->error_estimate[0];
        double h = mf_basis_spacing(run.problem->basis, sum->min_bend_radius_s);
        if (isfinite(e) && h > 0)
            sum->min_bend_radius_resolved = 10.0 * e * run.problem->L / (h * h) <=
                                            MF_RESOLVED_CURVATURE / sum->min_bend_radius;
    }
}

int mf_result_touchdowns(const mf_solver *s, int k, double *td, int max)
{
    mf_run_view run;
    mf_record_view(s, &run);
    const mf_model *m = run.model;
    const mf_step *st = mf_record_at(s, k);
    if (!m->seabed.present || !st) return 0;
    const mf_fields *fd = st->samples.n ? &st->samples : &st->nodes;
    /* Lift-offs shorter than the local node spacing are the rounding ripples of a laid line; the
     * step as it was solved (its load factor, its node set). */
    mf_touchdown_rule rule =
        mf_touchdown_rule_of(m, st->load_factor, fd->tension, st->nodes.s, st->nodes.n);
    return mf_seabed_touchdowns(&rule, fd->n, fd->s, fd->z, td, max);
}

/* The mode of an unstable step's lowest eigenvalue (docs/stability.md), at its nodes in model
 * axes, scaled to a largest component of 1: `"mode": [[x, y, z], ...]`. Nothing when the step
 * is not unstable or its node set is not the problem's (a stage that changed the length). */
static void json_mode(const mf_solver *s, const mf_step *st, FILE *f)
{
    const mf_problem *p = &s->p;
    if (st->stable != 0 || st->nnodes != p->basis->nnodes) return;
    double *phi = malloc(sizeof(double) * (size_t)(p->lay.ndof > 0 ? p->lay.ndof : 1));
    mf_stability stab;
    if (phi && mf_stability_mode(p, st->U, &stab, phi) == MF_OK) {
        fputs(",\n   \"mode\": [", f);
        for (int j = 0; j < p->basis->nnodes; j++) {
            double v[3] = {0, 0, 0};
            for (int c = 0; c < p->d; c++)
                v[p->axis[c]] = phi[p->lay.vec_dof[2 * j] + c];
            if (j) fputs(", ", f);
            mf_result_json_array(f, v, 3);
        }
        fputc(']', f);
    }
    free(phi);
}

void mf_result_write_steps(const mf_solver *s, FILE *f)
{
    mf_run_view run;
    mf_record_view(s, &run);
    const mf_model *m = run.model;
    fputc('[', f);
    for (int k = 0; k < run.nstep; k++) {
        const mf_step *st = mf_record_at(s, k);
        fprintf(f, "%s\n  {\"stage\": %d, \"step\": %d, \"load_factor\": ", k ? "," : "", st->stage,
                st->step);
        mf_result_json_number(f, st->load_factor);
        fputs(", \"stage_parameter\": ", f);
        mf_result_json_number(f, st->stage_parameter);
        fprintf(f, ", \"iterations\": %d, \"cutbacks\": %d, \"residual\": ", st->iterations,
                st->cutbacks);
        mf_result_json_number(f, st->residual);
        for (int b = 0; b < 2; b++) {
            double v = b ? st->balance_moment : st->balance;
            fputs(b ? ", \"balance_moment\": " : ", \"balance\": ", f);
            if (isfinite(v))
                mf_result_json_number(f, v);
            else
                fputs("null", f);
        }
        fprintf(f, ", \"stable\": %s",
                st->stable < 0 ? "null" : st->stable ? "true" : "false");
        fputs(", \"lowest_eigenvalue\": ", f);
        if (isfinite(st->lowest))
            mf_result_json_number(f, st->lowest);
        else
            fputs("null", f);
        if (st->negative >= 0)
            fprintf(f, ", \"negative_eigenvalues\": %d", st->negative);
        else
            fputs(", \"negative_eigenvalues\": null", f);
        if (isfinite(st->neutral)) { /* a symmetry's zero eigenvalue, left out of the verdict */
            fputs(", \"neutral_eigenvalue\": ", f);
            mf_result_json_number(f, st->neutral);
        }
        json_mode(s, st, f);
        fputs(", ", f);
        json_estimate(f, st->error_estimate);
        if (st->critical.kind != MF_CRITICAL_NONE) {
            fprintf(f, ",\n   \"critical\": {\"kind\": \"%s\", \"stage_parameter\": ",
                    st->critical.kind == MF_CRITICAL_BIFURCATION ? "bifurcation" : "limit_point");
            mf_result_json_number(f, st->critical.tau);
            fputs(", \"load_factor\": ", f);
            mf_result_json_number(f, st->critical.load_factor);
            fprintf(f, ", \"switched\": %s}", st->critical.switched ? "true" : "false");
        }
        if (st->escape.present) {
            fputs(",\n   \"escaped_start\": {\"stage_parameter\": ", f);
            mf_result_json_number(f, st->escape.tau);
            fputs(", \"lowest_eigenvalue\": ", f);
            mf_result_json_number(f, st->escape.lowest);
            fprintf(f, ", \"negative_eigenvalues\": %d, \"amplitude\": ", st->escape.negative);
            mf_result_json_number(f, st->escape.amplitude);
            static const char *const by[] = {"mode", "catenary", "bending_continuation"};
            fprintf(f, ", \"by\": \"%s\"}", by[st->escape.by]);
        }
        if (st->snap.present) {
            fprintf(f, ",\n   \"snap_through\": {\"from_step\": %d, \"to_step\": %d, "
                       "\"stage_parameter\": ",
                    st->snap.from_step + 1, st->snap.to_step + 1); /* 1-based, as the summary's */
            mf_result_json_number(f, st->snap.tau);
            fputs(", \"load_factor\": ", f);
            mf_result_json_number(f, st->snap.load_factor);
            fputc('}', f);
        }
        fputs(",\n   \"reactions\": {\"start\": ", f);
        mf_result_json_array(f, st->reaction[0], 3);
        fputs(", \"end\": ", f);
        mf_result_json_array(f, st->reaction[1], 3);
        if (st->nsupport > 2) {
            fputs(", \"attachments\": [", f);
            for (int a = 2; a < st->nsupport; a++) {
                if (a > 2) fputs(", ", f);
                mf_result_json_array(f, st->reaction[a], 3);
            }
            fputc(']', f);
        }
        fputc('}', f);
        if (m->seabed.present) {
            double td[64];
            int ntd = mf_result_touchdowns(s, k, td, 64);
            fputs(", \"touchdown\": ", f);
            mf_result_json_array(f, td, ntd);
        }
        fputs(",\n   \"nodes\": ", f);
        json_fields(f, &st->nodes, s);
        if (st->samples.n > 0) {
            fputs(",\n   \"samples\": ", f);
            json_fields(f, &st->samples, s);
        }
        fputc('}', f);
    }
    fputc(']', f);
}

int mf_result_write_json(const mf_solver *s, FILE *f)
{
    mf_run_view run;
    mf_record_view(s, &run);
    const mf_model *m = run.model;
    fprintf(f, "{\"mfrod\": \"%s\", \"title\": ", MF_VERSION);
    mf_result_json_string(f, m->title ? m->title : "");
    fputs(", \"model\": ", f);
    mf_result_json_string(f, m->source ? m->source : "");
    fprintf(f, ", \"converged\": %s, \"method\": \"%s\", \"units\": \"%s\",\n",
            run.converged ? "true" : "false", method_name(m->disc.method),
            m->units == MF_UNITS_CONSISTENT ? "consistent" : "SI");
    if (m->seabed.present) {
        fputs(" \"seabed_z\": ", f);
        mf_result_json_number(f, m->seabed.z);
        fputs(",\n", f);
    }
    /* Where the rod is held and loaded at points, at the last step (for plots). */
    for (int k = 0; k < m->nattach; k++)
        json_point(f, "attachments", k, m->nattach, m->attach[k].s, "position", m->attach[k].position);
    for (int k = 0; k < m->npoint; k++)
        json_point(f, "point_loads", k, m->npoint, m->point[k].s, "force", m->point[k].force);
    fprintf(f, " \"nodes\": %d, \"equations\": %d, \"dimension\": %d, \"newton_iterations\": %d",
            run.nodes, run.equations, run.dimension, run.newton_iterations);
    if (run.failure) {
        const mf_failure *fl = run.failure;
        fprintf(f, ",\n \"failure\": {\"stage\": %d, \"step\": %d, \"load_factor\": ",
                fl->stage, fl->step);
        mf_result_json_number(f, fl->load_factor);
        fputs(", \"kind\": ", f);
        mf_result_json_string(f, fl->kind ? fl->kind : "diverged");
        fputs(", \"reason\": ", f);
        mf_result_json_string(f, fl->reason);
        fputc('}', f);
    }
    if (s->adapt.passes > 0) mf_result_json_adapt(f, &s->adapt);
    if (run.nstep > 0) {
        mf_summary sum;
        mf_result_summary(s, &sum);
        fputs(",\n \"summary\": {\"max_tension\": ", f);
        mf_result_json_number(f, sum.max_tension);
        fputs(", \"max_tension_s\": ", f);
        mf_result_json_number(f, sum.max_tension_s);
        fprintf(f, ", \"max_tension_step\": %d", sum.max_tension_step + 1); /* 1-based */
        if (sum.max_tension_resolved >= 0) /* left out when no estimate can say */
            fprintf(f, ", \"max_tension_resolved\": %s",
                    sum.max_tension_resolved ? "true" : "false");
        if (isfinite(sum.min_bend_radius)) {
            fputs(", \"min_bend_radius\": ", f);
            mf_result_json_number(f, sum.min_bend_radius);
            fputs(", \"min_bend_radius_s\": ", f);
            mf_result_json_number(f, sum.min_bend_radius_s);
            fprintf(f, ", \"min_bend_radius_step\": %d", sum.min_bend_radius_step + 1);
            if (sum.min_bend_radius_resolved >= 0)
                fprintf(f, ", \"min_bend_radius_resolved\": %s",
                        sum.min_bend_radius_resolved ? "true" : "false");
        } else {
            fputs(", \"min_bend_radius\": null", f);
        }
        fprintf(f, ", \"unstable_steps\": %d, ", sum.unstable_steps);
        json_estimate(f, sum.error_estimate);
        fputs(", ", f);
        mf_result_json_segments(f, s);
        fputc('}', f);
    }
    fputs(",\n ", f);
    mf_history_write_stages_json(s, f);
    fputs(",\n ", f);
    mf_history_write_json(s, f);
    fputs(",\n \"steps\": ", f);
    mf_result_write_steps(s, f);
    fputs("}\n", f);
    return ferror(f) ? MF_EIO : MF_OK;
}

int mf_write_atomic(const char *path, int (*write)(void *ctx, FILE *f), void *ctx, mf_error *err)
{
    size_t n = strlen(path) + 16;
    char *tmp = malloc(n);
    if (!tmp) return mf_error_set(err, MF_ENOMEM, "out of memory");
    snprintf(tmp, n, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        int e = errno;
        free(tmp);
        return mf_error_at(err, MF_EIO, path, 0, 0, "cannot write: %s", strerror(e));
    }
    int rc = write(ctx, f);
    if (fflush(f) != 0 || ferror(f)) rc = MF_EIO;
    int e = errno;
    if (fclose(f) != 0 && rc == MF_OK) {
        rc = MF_EIO;
        e = errno;
    }
    if (rc == MF_OK && rename(tmp, path) != 0) {
        rc = MF_EIO;
        e = errno;
    }
    if (rc != MF_OK) {
        remove(tmp);
        free(tmp);
        return mf_error_at(err, MF_EIO, path, 0, 0, "cannot write: %s", strerror(e ? e : EIO));
    }
    free(tmp);
    return MF_OK;
}

static int write_json_cb(void *ctx, FILE *f)
{
    return mf_result_write_json(ctx, f);
}

typedef struct {
    const mf_fields *fd;
    const mf_model *m;
} csv_ctx;

static int write_csv_cb(void *ctx, FILE *f)
{
    const mf_fields *fd = ((csv_ctx *)ctx)->fd;
    const mf_model *m = ((csv_ctx *)ctx)->m;
    fputs("s,x,y,z,tension,curvature,lambda,stretch,moment,segment\n", f);
    for (int i = 0; i < fd->n; i++)
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", fd->s[i],
                fd->x[i], fd->y[i], fd->z[i], fd->tension[i], fd->curvature[i], fd->lambda[i],
                fd->stretch[i], fd->moment[i], mf_model_segment_at(m, fd->s[i]));
    return ferror(f) ? MF_EIO : MF_OK;
}

int mf_result_write_files(const mf_solver *s, const char *dir, mf_error *err)
{
    size_t n = strlen(dir) + 32;
    char *path = malloc(n);
    if (!path) return mf_error_set(err, MF_ENOMEM, "out of memory");
    int rc = MF_OK;
    mf_run_view run;
    mf_record_view(s, &run);
    for (int k = 0; k < run.nstep && rc == MF_OK; k++) {
        snprintf(path, n, "%s/step_%04d.csv", dir, k + 1);
        csv_ctx c = {&mf_record_at(s, k)->nodes, run.model};
        rc = mf_write_atomic(path, write_csv_cb, &c, err);
    }
    if (rc == MF_OK) rc = mf_vtk_write(s, dir, err);
    if (rc == MF_OK) rc = mf_history_write(s, dir, err);
    if (rc == MF_OK) {
        snprintf(path, n, "%s/result.json", dir);
        rc = mf_write_atomic(path, write_json_cb, (void *)s, err);
    }
    if (rc == MF_OK) rc = mf_output_remove_stale(dir, run.nstep, err);
    free(path);
    return rc;
}

/* Removes the directories mf_output_prepare made, the deepest first: the ends of their names
 * in p are at made[0..nmade). */
static void remove_made(char *p, const size_t *made, int nmade)
{
    for (int k = nmade - 1; k >= 0; k--) {
        p[made[k]] = '\0';
        rmdir(p);
    }
}

int mf_output_prepare(const char *dir, mf_error *err)
{
    if (!dir[0])
        return mf_error_at(err, MF_EINPUT, "-o", 0, 0,
                           "the output directory name is empty (give a directory, e.g. -o results)");
    size_t n = strlen(dir);
    char *p = malloc(n + 32);
    size_t *made = malloc(sizeof(size_t) * (n + 1)); /* where each made directory's name ends */
    int nmade = 0, rc = MF_OK;
    if (!p || !made) {
        free(p);
        free(made);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    memcpy(p, dir, n + 1);
    /* mkdir -p, remembering what it made: a failure leaves nothing behind. */
    for (size_t i = 1; i <= n && rc == MF_OK; i++) {
        if (p[i] != '/' && p[i] != '\0') continue;
        char c = p[i];
        p[i] = '\0';
        if (mkdir(p, 0777) == 0)
            made[nmade++] = i;
        else if (errno != EEXIST)
            rc = mf_error_at(err, MF_EINPUT, dir, 0, 0, "output directory cannot be created: %s",
                             strerror(errno));
        p[i] = c;
    }
    struct stat st;
    if (rc == MF_OK && (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)))
        rc = mf_error_at(err, MF_EINPUT, dir, 0, 0, "output path exists and is not a directory");
    if (rc == MF_OK) {
        /* A probe file of our own (mkstemp: never an existing file or a link's target). */
        snprintf(p, n + 32, "%s/.mfrod-probe-XXXXXX", dir);
        int fd = mkstemp(p);
        if (fd < 0) {
            rc = mf_error_at(err, MF_EINPUT, dir, 0, 0, "output directory is not writable: %s",
                             strerror(errno));
        } else {
            close(fd);
            remove(p);
        }
    }
    if (rc == MF_OK) {
        /* The result document's place must be free for a file. */
        snprintf(p, n + 32, "%s/result.json", dir);
        if (lstat(p, &st) == 0 && !S_ISREG(st.st_mode))
            rc = mf_error_at(err, MF_EINPUT, dir, 0, 0,
                             "%s/result.json exists and is not a file: the result cannot be written",
                             dir);
    }
    if (rc != MF_OK) {
        memcpy(p, dir, n + 1);
        remove_made(p, made, nmade);
    }
    free(made);
    free(p);
    return rc;
}

int mf_touchdowns(const mf_fields *f, double zb, double resting, double gap, double *td, int max)
{
    mf_touchdown_rule rule = {zb, resting, gap, NULL, NULL, 0.0, NULL, NULL, 0};
    return mf_seabed_touchdowns(&rule, f->n, f->s, f->z, td, max);
}
