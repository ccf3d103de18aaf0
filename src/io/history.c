/* history.csv and result.json's "history": a row per recorded step (io/history.h; the columns in
 * docs/model-format.md), computed once (history_row_of) and printed by both writers. It formats
 * what the record holds: the reactions, the fields at the nodes and samples, and the tangent r' at
 * the ends, which the Hermite trial functions carry as unknowns (the slopes of the end nodes,
 * docs/formulation.md §3), so that the end angles are as accurate as the solution. */
#include "io/history.h"

#include "io/result.h"
#include "solver/record.h"

#include <math.h>
#include <string.h>

const char mf_history_header[] =
    "step,stage,stage_step,load_factor,stage_parameter,iterations,residual,stable,"
    "start_reaction_x,start_reaction_y,start_reaction_z,end_reaction_x,end_reaction_y,"
    "end_reaction_z,start_tension,start_angle,end_tension,end_angle,layback,touchdown_s,"
    "anchor_uplift,max_tension,max_tension_s,min_bend_radius,min_bend_radius_s,"
    "error_position,error_tension,error_reactions";

static const double PI = 3.14159265358979323846;

/* The tangent r' (model axes) at end node `node` of step st: its slope unknowns when the step
 * was solved on the node set in force (the same numbering), else a second-order one-sided
 * difference of the nodal positions (from the far side when `last`). */
static void end_tangent(const mf_problem *p, const mf_step *st, int last, double t[3])
{
    t[0] = t[1] = t[2] = 0.0;
    const mf_fields *fd = &st->nodes;
    int n = fd->n;
    if (st->U && st->nnodes == p->basis->nnodes && st->nU >= p->lay.ndof) {
        int j = last ? p->basis->nnodes - 1 : 0;
        for (int c = 0; c < p->d; c++)
            t[p->axis[c]] = st->U[p->lay.vec_dof[2 * j + 1] + c];
        return;
    }
    if (n < 2) return;
    const double *r[3] = {fd->x, fd->y, fd->z};
    /* Points a (the end), b, c inward; the derivative at a of the parabola through them. */
    int a = last ? n - 1 : 0, b = last ? n - 2 : 1, c = last ? n - 3 : 2;
    double ha = fd->s[b] - fd->s[a];
    if (n < 3) {
        for (int k = 0; k < 3; k++)
            t[k] = (r[k][b] - r[k][a]) / ha;
        return;
    }
    double hc = fd->s[c] - fd->s[a];
    for (int k = 0; k < 3; k++) {
        double db = (r[k][b] - r[k][a]) / ha, dc = (r[k][c] - r[k][a]) / hc;
        t[k] = (db * hc - dc * ha) / (hc - ha);
    }
}

/* Degrees above the horizontal of the direction t (positive up). */
static double angle_deg(const double t[3])
{
    return atan2(t[2], hypot(t[0], t[1])) * 180.0 / PI;
}

/* The step's largest tension and smallest bend radius (INFINITY when straight), and where:
 * over its nodes and its samples, as the summary (io/result.c) over every step. */
typedef struct {
    double tmax, tmax_s, rmin, rmin_s;
} step_extremes;

static step_extremes extremes(const mf_step *st)
{
    step_extremes x = {-INFINITY, 0.0, INFINITY, 0.0};
    const mf_fields *sets[2] = {&st->nodes, &st->samples};
    for (int g = 0; g < 2; g++)
        for (int i = 0; i < sets[g]->n; i++) {
            const mf_fields *fd = sets[g];
            if (fd->tension[i] > x.tmax) {
                x.tmax = fd->tension[i];
                x.tmax_s = fd->s[i];
            }
            if (fd->curvature[i] > 0 && 1.0 / fd->curvature[i] < x.rmin) {
                x.rmin = 1.0 / fd->curvature[i];
                x.rmin_s = fd->s[i];
            }
        }
    return x;
}

/* One row of the table: a value per column of mf_history_header, each given or empty. */
enum {
    H_STEP, H_STAGE, H_STAGE_STEP, H_LOAD_FACTOR, H_STAGE_PARAMETER, H_ITERATIONS, H_RESIDUAL,
    H_STABLE, H_REACTIONS, H_START_TENSION = H_REACTIONS + 6, H_START_ANGLE, H_END_TENSION,
    H_END_ANGLE, H_LAYBACK, H_TOUCHDOWN, H_UPLIFT, H_TMAX, H_TMAX_S, H_RMIN, H_RMIN_S, H_ERROR, H_COUNT = H_ERROR + 3
};
typedef struct {
    double v[H_COUNT];
    int given[H_COUNT];
} history_row;

/* The columns that hold whole numbers (written without a decimal point). */
static int integer_column(int c)
{
    return c == H_STEP || c == H_STAGE || c == H_STAGE_STEP || c == H_ITERATIONS || c == H_STABLE;
}

static void put(history_row *r, int c, double v)
{
    r->v[c] = v;
    r->given[c] = 1;
}

/* Row k of the table: the one computation both writers print. */
static void history_row_of(const mf_solver *s, const mf_run_view *run, int k, history_row *r)
{
    memset(r, 0, sizeof *r);
    const mf_step *st = mf_record_at(s, k);
    const mf_fields *fd = &st->nodes;
    int n = fd->n;
    put(r, H_STEP, k + 1);
    put(r, H_STAGE, st->stage);
    put(r, H_STAGE_STEP, st->step);
    put(r, H_LOAD_FACTOR, st->load_factor);
    put(r, H_STAGE_PARAMETER, st->stage_parameter);
    put(r, H_ITERATIONS, st->iterations);
    put(r, H_RESIDUAL, st->residual);
    if (st->stable >= 0) put(r, H_STABLE, st->stable ? 1 : 0);
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            put(r, H_REACTIONS + 3 * e + c, st->reaction[e][c]);
    double t0[3], t1[3];
    end_tangent(run->problem, st, 0, t0);
    end_tangent(run->problem, st, 1, t1);
    put(r, H_START_TENSION, n ? fd->tension[0] : 0.0);
    put(r, H_START_ANGLE, angle_deg(t0));
    put(r, H_END_TENSION, n ? fd->tension[n - 1] : 0.0);
    put(r, H_END_ANGLE, angle_deg(t1));
    put(r, H_LAYBACK, n ? hypot(fd->x[n - 1] - fd->x[0], fd->y[n - 1] - fd->y[0]) : 0.0);
    double td[64];
    if (mf_result_touchdowns(s, k, td, 64) > 0) put(r, H_TOUCHDOWN, td[0]);
    if (run->model->seabed.present) put(r, H_UPLIFT, st->reaction[0][2]);
    step_extremes x = extremes(st);
    put(r, H_TMAX, x.tmax);
    put(r, H_TMAX_S, x.tmax_s);
    if (isfinite(x.rmin)) {
        put(r, H_RMIN, x.rmin);
        put(r, H_RMIN_S, x.rmin_s);
    }
    for (int q = 0; q < 3; q++) /* empty: no honest estimate (solver/estimate.h) */
        if (isfinite(st->error_estimate[q])) put(r, H_ERROR + q, st->error_estimate[q]);
}

static void value(FILE *f, const history_row *r, int c)
{
    double v = r->v[c];
    if (integer_column(c))
        fprintf(f, "%d", (int)v);
    else {
        if (!isfinite(v)) v = 0.0; /* unreachable: recorded states are finite */
        if (v == 0.0) v = 0.0;     /* no "-0" */
        fprintf(f, "%.17g", v);
    }
}

int mf_history_write_csv(const mf_solver *s, FILE *f)
{
    mf_run_view run;
    mf_record_view(s, &run);
    fprintf(f, "%s\n", mf_history_header);
    for (int k = 0; k < run.nstep; k++) {
        history_row r;
        history_row_of(s, &run, k, &r);
        for (int c = 0; c < H_COUNT; c++) {
            if (c) fputc(',', f);
            if (r.given[c]) value(f, &r, c);
        }
        fputc('\n', f);
    }
    return ferror(f) ? MF_EIO : MF_OK;
}

int mf_history_write_json(const mf_solver *s, FILE *f)
{
    mf_run_view run;
    mf_record_view(s, &run);
    /* The column names, split out of the header once. */
    char names[sizeof mf_history_header];
    const char *name[H_COUNT];
    memcpy(names, mf_history_header, sizeof names);
    char *p = names;
    for (int c = 0; c < H_COUNT; c++) {
        name[c] = p;
        p += strcspn(p, ",");
        if (*p) *p++ = '\0';
    }
    fputs("\"history\": [", f);
    for (int k = 0; k < run.nstep; k++) {
        history_row r;
        history_row_of(s, &run, k, &r);
        fputs(k ? ",\n  {" : "\n  {", f);
        for (int c = 0, first = 1; c < H_COUNT; c++) {
            if (!r.given[c]) continue;
            fprintf(f, "%s\"%s\": ", first ? "" : ", ", name[c]);
            value(f, &r, c);
            first = 0;
        }
        fputc('}', f);
    }
    fputc(']', f);
    return ferror(f) ? MF_EIO : MF_OK;
}

static int write_cb(void *ctx, FILE *f)
{
    return mf_history_write_csv(ctx, f);
}

int mf_history_write(const mf_solver *s, const char *dir, mf_error *err)
{
    char path[4096];
    if ((size_t)snprintf(path, sizeof path, "%s/history.csv", dir) >= sizeof path)
        return mf_error_at(err, MF_EIO, dir, 0, 0, "the directory's name is too long");
    return mf_write_atomic(path, write_cb, (void *)s, err);
}

/* The target of key `path` in force before stage k (1-based) of the base model: the last earlier
 * stage's that sets it, else the model's own value. Its count, and its values in *v. */
static int stage_start(const mf_model *base, int k, const char *path, const double **v)
{
    for (int j = k - 1; j >= 1; j--) {
        const mf_stage *st = &base->stage[j - 1];
        for (int i = 0; i < st->nset; i++)
            if (!strcmp(st->set[i].path, path)) {
                *v = st->set[i].target;
                return st->set[i].n;
            }
    }
    int n = 0;
    /* mf_model_numeric only finds the address; nothing is written through it here. */
    *v = mf_model_numeric((mf_model *)base, path, &n);
    return *v ? n : 0;
}

/* n numbers as a JSON array (a non-finite one, such as an inextensible EA, as null). */
static void json_values(FILE *f, const double *v, int n)
{
    fputc('[', f);
    for (int c = 0; c < n; c++) {
        if (c) fputc(',', f);
        if (isfinite(v[c]))
            fprintf(f, "%.17g", v[c] == 0.0 ? 0.0 : v[c]);
        else
            fputs("null", f);
    }
    fputc(']', f);
}

int mf_history_write_stages_json(const mf_solver *s, FILE *f)
{
    const mf_model *base = s->base;
    fprintf(f, "\"stages\": [{\"stage\": 0, \"steps\": %d, \"keys\": [{\"key\": \"load_factor\", "
               "\"from\": [0], \"to\": [1]}]}",
            base->analysis.steps);
    for (int k = 1; k <= base->nstage; k++) {
        const mf_stage *st = &base->stage[k - 1];
        fprintf(f, ",\n  {\"stage\": %d, \"steps\": %d, \"keys\": [", k, st->steps);
        for (int i = 0; i < st->nset; i++) {
            const double *from = NULL;
            int n = stage_start(base, k, st->set[i].path, &from);
            fprintf(f, "%s{\"key\": ", i ? ", " : "");
            mf_result_json_string(f, st->set[i].path);
            fputs(", \"from\": ", f);
            json_values(f, from, n == st->set[i].n ? n : 0);
            fputs(", \"to\": ", f);
            json_values(f, st->set[i].target, st->set[i].n);
            fputc('}', f);
        }
        fputs("]}", f);
    }
    fputc(']', f);
    return ferror(f) ? MF_EIO : MF_OK;
}
