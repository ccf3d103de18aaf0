/* One case of a sweep: the base model with the case's keys set (as `mfrod solve --set`),
 * validated, solved and summarized into a fixed-format record (sweep.h). Runs inside a worker
 * process; the design numbers are those of the result document (result.json). */
#include "sweep.h"

#include <cjson/cJSON.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Copies src (NULL: "") into dst[cap], cut to fit, as one line of the table. */
static void copy_text(char *dst, size_t cap, const char *src)
{
    size_t n = 0;
    for (; src && src[n] && n + 1 < cap; n++) {
        dst[n] = src[n];
        if (dst[n] == '\n' || dst[n] == '\r' || dst[n] == '\t') dst[n] = ' ';
    }
    dst[n] = '\0';
}

static void error_text(mf_sweep_result *r, const mf_error *err)
{
    if (!err->where[0]) {
        copy_text(r->message, sizeof r->message, err->message);
        return;
    }
    copy_text(r->message, sizeof r->message, err->where);
    size_t n = strlen(r->message);
    if (n + 2 < sizeof r->message) {
        memcpy(r->message + n, ": ", 2);
        copy_text(r->message + n + 2, sizeof r->message - n - 2, err->message);
    }
}

void mf_sweep_result_lost(mf_sweep_result *r, int index, const char *kind, const char *message,
                          double seconds)
{
    memset(r, 0, sizeof *r);
    r->index = index;
    r->status = MF_SWEEP_FAILED;
    r->seconds = seconds;
    copy_text(r->failure_kind, sizeof r->failure_kind, kind);
    copy_text(r->message, sizeof r->message, message);
}

/* The first touchdown of the last step, from the result document (the library's own rule). */
static void touchdown(const mf_solver_handle *s, mf_sweep_result *r)
{
    char *doc = mf_solver_json(s, NULL);
    cJSON *root = doc ? cJSON_Parse(doc) : NULL;
    mf_free(doc);
    cJSON *steps = cJSON_GetObjectItemCaseSensitive(root, "steps");
    int n = cJSON_GetArraySize(steps);
    cJSON *td =
        n > 0 ? cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(steps, n - 1), "touchdown")
              : NULL;
    cJSON *first = cJSON_GetArrayItem(td, 0);
    if (cJSON_IsNumber(first)) {
        r->has_touchdown = 1;
        r->touchdown_s = first->valuedouble;
    }
    cJSON_Delete(root);
}

static void summarize(const mf_sweep_plan *plan, const mf_solver_handle *s, mf_sweep_result *r)
{
    mf_solution_info info;
    if (mf_solver_info(s, &info, NULL) != MF_OK) return;
    r->iterations = info.newton_iterations;
    r->steps = info.nsteps;
    r->unstable_steps = info.unstable_steps;
    if (info.nsteps <= 0) return;
    r->has_summary = 1;
    for (int q = 0; q < 3; q++)
        r->error[q] = info.error_estimate[q];
    r->max_tension = info.max_tension;
    r->max_tension_s = info.max_tension_s;
    r->has_bend = isfinite(info.min_bend_radius);
    r->min_bend_radius = r->has_bend ? info.min_bend_radius : 0.0;
    r->min_bend_radius_s = r->has_bend ? info.min_bend_radius_s : 0.0;
    int last = info.nsteps - 1;
    r->has_reactions = mf_solver_reactions(s, last, r->start, r->end, NULL) == MF_OK;
    if (plan->nsys > 0) {
        /* A system: its points' and bodies' coordinates, its lines' end tensions. */
        int k = 0, nc = mf_solver_nconnections(s, NULL), nl = mf_solver_nlines(s, NULL);
        for (int i = 0; i < nc; i++) {
            mf_connection_info c;
            if (mf_solver_connection(s, last, i, &c, NULL) != MF_OK) break;
            for (int j = 0; j < c.dof && k < plan->nsys; j++)
                r->sys[k++] = c.position[j];
        }
        for (int l = 0; l < nl; l++) {
            mf_line_ends_info e;
            if (mf_solver_line_ends(s, last, l, &e, NULL) != MF_OK) break;
            if (k < plan->nsys) r->sys[k++] = e.start_tension;
            if (k < plan->nsys) r->sys[k++] = e.end_tension;
        }
        r->nsys = k;
    }
    for (int g = 0; g < plan->nseg; g++) {
        mf_segment_info si;
        if (mf_solver_segment(s, g, &si, NULL) != MF_OK) break;
        double v[MF_SWEEP_SEG_COLS] = {si.max_tension, si.max_tension_s, si.utilization,
                                       si.min_bend_radius, si.min_bend_radius_s};
        if (!isfinite(si.min_bend_radius)) v[3] = v[4] = NAN;
        memcpy(r->seg[g], v, sizeof v);
        r->nseg = g + 1;
    }
    int na = mf_solver_nattachments(s, NULL);
    r->nattach = na < plan->nattach ? (na < 0 ? 0 : na) : plan->nattach;
    for (int a = 0; a < r->nattach; a++)
        mf_solver_attachment_reaction(s, last, a, r->attach[a], NULL);
    if (plan->touchdown) touchdown(s, r);
}

/* The model of case index: the base model with the case's keys set; NULL with err filled. */
static mf_model_handle *case_model(const mf_sweep_plan *plan, int index, mf_error *err)
{
    mf_model_handle *m = mf_model_from_string(plan->model_text, plan->model_name, err);
    const char *const *values = (const char *const *)plan->values + (long)index * plan->nkeys;
    for (int k = 0; m && k < plan->nkeys; k++)
        if (values[k][0] && mf_model_set(m, plan->keys[k], values[k], err) != MF_OK) {
            mf_model_destroy(m);
            return NULL;
        }
    return m;
}

/* The last case this process solved, kept for --continue-from-previous (one per worker: the
 * workers are processes or MPI ranks, each running its cases one after another). */
static mf_solver_handle *previous;

void mf_sweep_run_case(const mf_sweep_plan *plan, int index, mf_sweep_result *r)
{
    double t0 = now();
    memset(r, 0, sizeof *r);
    r->index = index;
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_solver_handle *s = NULL;
    mf_model_handle *m = case_model(plan, index, &err);
    int rc = m ? MF_OK : err.code;
    if (rc == MF_OK && !(s = mf_solver_create(m, &err))) rc = err.code ? err.code : MF_EINTERNAL;
    mf_model_destroy(m);
    if (rc != MF_OK) {
        r->status = rc == MF_EINPUT ? MF_SWEEP_INVALID : MF_SWEEP_FAILED;
        copy_text(r->failure_kind, sizeof r->failure_kind,
                  rc == MF_EINPUT      ? "input"
                  : rc == MF_ESINGULAR ? "singular"
                                       : "error");
        error_text(r, &err);
        r->seconds = now() - t0;
        return;
    }
    /* --continue-from-previous: from the last case this worker solved, where the two share a
     * discretization; a warm start that fails is retried cold, so the row is a cold start's. */
    if (plan->warm && previous && mf_solver_start_from(s, previous, NULL) == MF_OK) {
        rc = mf_solver_solve(s, &err);
        if (rc != MF_OK) {
            mf_solver_destroy(s);
            mf_model_handle *again = case_model(plan, index, &err);
            s = again ? mf_solver_create(again, &err) : NULL;
            mf_model_destroy(again);
            rc = s ? mf_solver_solve(s, &err) : (err.code ? err.code : MF_EINTERNAL);
        }
    } else {
        rc = mf_solver_solve(s, &err);
    }
    if (!s) {
        r->status = MF_SWEEP_FAILED;
        copy_text(r->failure_kind, sizeof r->failure_kind, "error");
        error_text(r, &err);
        r->seconds = now() - t0;
        return;
    }
    summarize(plan, s, r);
    if (rc == MF_OK) {
        r->status = MF_SWEEP_CONVERGED;
    } else {
        mf_solution_info info;
        const char *kind = "error";
        if (rc == MF_ENOCONVERGE)
            kind = mf_solver_info(s, &info, NULL) == MF_OK && info.failure_kind ? info.failure_kind
                                                                                : "diverged";
        r->status = MF_SWEEP_FAILED;
        copy_text(r->failure_kind, sizeof r->failure_kind, kind);
        const char *why = mf_solver_failure(s);
        if (rc == MF_ENOCONVERGE && why)
            copy_text(r->message, sizeof r->message, why);
        else
            error_text(r, &err);
    }
    if (plan->keep_results) {
        char dir[4096];
        snprintf(dir, sizeof dir, "%s/case_%05d", plan->outdir, index + 1);
        if (mf_solver_write(s, dir, &err) != MF_OK && !r->message[0]) error_text(r, &err);
    }
    if (plan->warm && r->status == MF_SWEEP_CONVERGED) {
        mf_solver_destroy(previous);
        previous = s;
    } else {
        mf_solver_destroy(s);
    }
    r->seconds = now() - t0;
}
