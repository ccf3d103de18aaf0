/* The results of a system (README "Systems"): result.json with each step's points, bodies and
 * line-end forces (and a clamped end's moment) and each line's own steps; history.csv of the
 * points and bodies; and per line its one-line files (step CSVs, VTK) in lines/NAME/, gathered
 * for ParaView by system.pvd. */
#include "io/system.h"
#include "io/outdir.h"
#include "io/result.h"
#include "solver/record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void number_or_null(FILE *f, double v)
{
    if (isfinite(v))
        mf_result_json_number(f, v);
    else
        fputs("null", f);
}

static void matrix(FILE *f, const double *K, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", [" : "[", f);
        for (int j = 0; j < n; j++) {
            if (j) fputs(", ", f);
            number_or_null(f, K[n * i + j]);
        }
        fputc(']', f);
    }
    fputc(']', f);
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* The angle of a line's force at an end below the horizontal, degrees: the pull's direction. */
static double angle_of(const double f[3])
{
    return atan2(-f[2], hypot(f[0], f[1])) * 180.0 / 3.14159265358979323846;
}

void mf_system_line_end(const mf_sys_step *st, int l, int e, double *tension, double *angle)
{
    *tension = norm3(st->end_force[l][e]);
    *angle = angle_of(st->end_force[l][e]);
}

/* The norm of the error estimates e[0 .. 2] of a point's position or a body's translation or
 * rotation (NAN where one is). */
static double estimate_norm(const double *e)
{
    return sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

/* ,"error_estimate": {"position": m[, "rotation": rad]} of the thing whose coordinates start at
 * o at step st (y->q_estimate, the kept adaptive pass's; null where none): a free point's or a
 * body's. */
static void json_position_estimate(const mf_system *y, const mf_sys_step *st, int o, int body,
                                   FILE *f)
{
    const double *e = y->q_estimate + (size_t)(st - y->steps) * (size_t)y->nq + o;
    fputs(", \"error_estimate\": {\"position\": ", f);
    number_or_null(f, estimate_norm(e));
    if (body) {
        fputs(", \"rotation\": ", f);
        number_or_null(f, estimate_norm(e + 3));
    }
    fputc('}', f);
}

static void write_step(const mf_system *y, const mf_sys_step *st, FILE *f)
{
    const mf_model *m = y->base;
    fprintf(f, "{\"stage\": %d, \"step\": %d, \"load_factor\": ", st->stage, st->step);
    mf_result_json_number(f, st->load_factor);
    fputs(", \"stage_parameter\": ", f);
    mf_result_json_number(f, st->stage_parameter);
    fprintf(f, ", \"iterations\": %d, \"line_iterations\": %d, \"residual\": ", st->iterations,
            st->line_iterations);
    mf_result_json_number(f, st->residual);
    fputs(", \"balance\": ", f);
    number_or_null(f, st->balance);
    if (y->nbody > 0) {
        fputs(", \"balance_moment\": ", f);
        number_or_null(f, st->balance_moment);
    }
    fprintf(f, ", \"stable\": %s, \"lowest_eigenvalue\": ",
            st->stable < 0 ? "null" : st->stable ? "true" : "false");
    number_or_null(f, st->lowest);
    if (st->snap_from > 0) {
        fprintf(f, ", \"snap_through\": {\"from_step\": %d, \"load_factor\": ", st->snap_from);
        /* A later stage's limit is of its parameter (its load factor is 1). */
        mf_result_json_number(f, st->stage == 0 ? st->snap_load_factor : st->load_factor);
        fputs(", \"stage_parameter\": ", f);
        mf_result_json_number(f, st->snap_load_factor);
        fputc('}', f);
    }
    fputs(",\n   \"points\": {", f);
    int at = 0;
    for (int i = 0; i < y->npt; i++) {
        fputs(i ? ",\n    " : "\n    ", f);
        mf_result_json_string(f, m->syspoint[i].name);
        fputs(": {\"position\": ", f);
        mf_result_json_array(f, st->q + 3 * i, 3);
        fputs(", \"force\": ", f);
        mf_result_json_array(f, st->force + 3 * i, 3);
        if ((m->syspoint[i].fixed & 7u) != 7u) {
            fputs(", \"stiffness\": ", f);
            matrix(f, st->stiffness + at, 3);
            if (y->q_estimate) json_position_estimate(y, st, 3 * i, 0, f);
        }
        fputc('}', f);
        at += 9;
    }
    fputs("},\n   \"bodies\": {", f);
    for (int b = 0; b < y->nbody; b++) {
        int o = 3 * y->npt + 6 * b;
        fputs(b ? ",\n    " : "\n    ", f);
        mf_result_json_string(f, m->body[b].name);
        fputs(": {\"position\": ", f);
        mf_result_json_array(f, st->q + o, 6);
        fputs(", \"force\": ", f);
        mf_result_json_array(f, st->force + o, 6);
        fputs(", \"stiffness\": ", f);
        matrix(f, st->stiffness + at, 6);
        if (y->q_estimate) json_position_estimate(y, st, o, 1, f);
        fputc('}', f);
        at += 36;
    }
    fputs("},\n   \"lines\": {", f);
    for (int l = 0; l < y->nline; l++) {
        fputs(l ? ",\n    " : "\n    ", f);
        mf_result_json_string(f, m->line[l].name);
        for (int e = 0; e < 2; e++) {
            double T, a;
            mf_system_line_end(st, l, e, &T, &a);
            fprintf(f, "%s\"%s_force\": ", e ? ", " : ": {", e ? "end" : "start");
            mf_result_json_array(f, st->end_force[l][e], 3);
            fprintf(f, ", \"%s_tension\": ", e ? "end" : "start");
            mf_result_json_number(f, T);
            fprintf(f, ", \"%s_angle\": ", e ? "end" : "start");
            mf_result_json_number(f, a);
            /* An end clamped to a body: the clamp's moment on the body (global axes; its force
             * at the end's offset adds its own moment, in the body's "force"). */
            const mf_end *end = e ? &m->line[l].end : &m->line[l].start;
            if (end->attach_kind == MF_ATTACH_BODY && end->has_tangent && st->end_moment) {
                fprintf(f, ", \"%s_moment\": ", e ? "end" : "start");
                mf_result_json_array(f, st->end_moment[l][e], 3);
            }
        }
        fputc('}', f);
    }
    fputs("}}", f);
}

int mf_system_write_json(const mf_system *y, FILE *f)
{
    const mf_model *m = y->base;
    fprintf(f, "{\"mfrod\": \"%s\", \"title\": ", MF_VERSION);
    mf_result_json_string(f, m->title ? m->title : "");
    fputs(", \"model\": ", f);
    mf_result_json_string(f, m->source ? m->source : "");
    fprintf(f, ", \"converged\": %s, \"system\": true, \"units\": \"%s\",\n",
            y->converged ? "true" : "false", m->units == MF_UNITS_CONSISTENT ? "consistent" : "SI");
    int iterations = 0;
    for (int l = 0; l < y->nline; l++)
        iterations += y->line[l]->total_iterations;
    fprintf(f, " \"iterations\": %d, \"line_iterations\": %d", y->total_iterations, iterations);
    if (!y->converged) {
        const mf_failure *fl = &y->failure;
        fprintf(f, ",\n \"failure\": {\"stage\": %d, \"step\": %d, \"load_factor\": ", fl->stage,
                fl->step);
        mf_result_json_number(f, fl->load_factor);
        fputs(", \"kind\": ", f);
        mf_result_json_string(f, fl->kind ? fl->kind : "diverged");
        fputs(", \"reason\": ", f);
        mf_result_json_string(f, fl->reason);
        fputc('}', f);
    }
    if (y->adapt.passes > 0) mf_result_json_adapt(f, &y->adapt); /* every line's nodes */
    if (y->nstep > 0) {
        fputs(",\n \"summary\": {\"lines\": [", f);
        for (int l = 0; l < y->nline; l++) {
            mf_summary sum;
            mf_result_summary(y->line[l], &sum);
            fputs(l ? ",\n  {\"name\": " : "\n  {\"name\": ", f);
            mf_result_json_string(f, m->line[l].name);
            fputs(", \"max_tension\": ", f);
            mf_result_json_number(f, sum.max_tension);
            fputs(", \"max_tension_s\": ", f);
            mf_result_json_number(f, sum.max_tension_s);
            fprintf(f, ", \"max_tension_step\": %d, \"min_bend_radius\": ",
                    sum.max_tension_step + 1);
            number_or_null(f, sum.min_bend_radius);
            fputc('}', f);
        }
        fputs("]}", f);
    }
    fputs(",\n \"steps\": [", f);
    for (int k = 0; k < y->nstep; k++) {
        fputs(k ? ",\n  " : "\n  ", f);
        write_step(y, &y->steps[k], f);
    }
    fputs("],\n \"lines\": [", f);
    for (int l = 0; l < y->nline; l++) {
        mf_run_view run;
        mf_record_view(y->line[l], &run);
        fputs(l ? ",\n  {\"name\": " : "\n  {\"name\": ", f);
        mf_result_json_string(f, m->line[l].name);
        fprintf(f, ", \"nodes\": %d, \"equations\": %d, ", run.nodes, run.equations);
        if (m->line[l].seabed.present) {
            fputs("\"seabed_z\": ", f);
            mf_result_json_number(f, m->line[l].seabed.z);
            fputs(", ", f);
        }
        fputs("\"steps\": ", f);
        mf_result_write_steps(y->line[l], f);
        if (y->line[l]->adapt.passes > 0) mf_result_json_adapt(f, &y->line[l]->adapt);
        fputc('}', f);
    }
    fputs("]}\n", f);
    return ferror(f) ? MF_EIO : MF_OK;
}

static int json_cb(void *ctx, FILE *f)
{
    return mf_system_write_json(ctx, f);
}

/* A line's folder name: its name with anything but letters, digits, '-' and '_' as '_'. */
static void folder_of(const char *name, char *out, size_t size)
{
    size_t n = 0;
    for (const char *p = name ? name : "line"; *p && n + 1 < size; p++) {
        int keep = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                   (*p >= '0' && *p <= '9') || *p == '-' || *p == '_';
        char c = *p;
        if (!keep) c = '_';
        out[n++] = c;
    }
    out[n] = 0;
}

typedef struct {
    const mf_system *y;
} pvd_ctx;

static int pvd_cb(void *ctx, FILE *f)
{
    const mf_system *y = ((pvd_ctx *)ctx)->y;
    fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
          "  <Collection>\n",
          f);
    for (int k = 0; k < y->nstep; k++)
        for (int l = 0; l < y->nline; l++) {
            char folder[128];
            folder_of(y->base->line[l].name, folder, sizeof folder);
            fprintf(f,
                    "    <DataSet timestep=\"%d\" part=\"%d\" name=\"%s\" "
                    "file=\"lines/%s/step_%04d.vtp\"/>\n",
                    k + 1, l, folder, folder, k + 1);
        }
    fputs("  </Collection>\n</VTKFile>\n", f);
    return ferror(f) ? MF_EIO : MF_OK;
}

static int history_cb(void *ctx, FILE *f)
{
    const mf_system *y = ((pvd_ctx *)ctx)->y;
    const mf_model *m = y->base;
    static const char *const dof[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    fputs("step,stage,stage_parameter,load_factor,iterations,residual,stable", f);
    for (int i = 0; i < y->npt; i++)
        for (int c = 0; c < 3; c++)
            fprintf(f, ",%s_%s", m->syspoint[i].name, dof[c]);
    for (int b = 0; b < y->nbody; b++)
        for (int c = 0; c < 6; c++)
            fprintf(f, ",%s_%s", m->body[b].name, dof[c]);
    for (int l = 0; l < y->nline; l++)
        fprintf(f, ",%s_start_tension,%s_end_tension", m->line[l].name, m->line[l].name);
    fputc('\n', f);
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        fprintf(f, "%d,%d,%.17g,%.17g,%d,%.17g,%s", k + 1, st->stage, st->stage_parameter,
                st->load_factor, st->iterations, st->residual,
                st->stable < 0 ? "" : st->stable ? "1" : "0");
        for (int i = 0; i < y->nq; i++)
            fprintf(f, ",%.17g", st->q[i]);
        for (int l = 0; l < y->nline; l++)
            for (int e = 0; e < 2; e++) {
                double T, a;
                mf_system_line_end(st, l, e, &T, &a);
                fprintf(f, ",%.17g", T);
            }
        fputc('\n', f);
    }
    return ferror(f) ? MF_EIO : MF_OK;
}

int mf_system_write_files(const mf_system *y, const char *dir, mf_error *err)
{
    size_t n = strlen(dir) + 256;
    char *path = malloc(n);
    if (!path) return mf_error_set(err, MF_ENOMEM, "out of memory");
    int rc = MF_OK;
    for (int l = 0; l < y->nline && rc == MF_OK; l++) {
        char folder[128];
        folder_of(y->base->line[l].name, folder, sizeof folder);
        snprintf(path, n, "%s/lines/%s", dir, folder);
        rc = mf_output_prepare(path, err);
        if (rc == MF_OK) rc = mf_result_write_files(y->line[l], path, err);
    }
    pvd_ctx c = {y};
    if (rc == MF_OK) {
        snprintf(path, n, "%s/system.pvd", dir);
        rc = mf_write_atomic(path, pvd_cb, &c, err);
    }
    if (rc == MF_OK) {
        snprintf(path, n, "%s/history.csv", dir);
        rc = mf_write_atomic(path, history_cb, &c, err);
    }
    if (rc == MF_OK) {
        snprintf(path, n, "%s/result.json", dir);
        rc = mf_write_atomic(path, json_cb, (void *)y, err);
    }
    if (rc == MF_OK) rc = mf_output_remove_stale(dir, 0, err);
    free(path);
    return rc;
}
