/* The public API's solvers (include/mfrod.h "solvers"): a solver handle wraps mf_solver
 * (src/solver/solver.h) and the result writers (src/io/result.h); the cache of its model handle
 * keeps one reset solver for the next mf_solver_create. Every argument is checked here. */
#include "api.h"

#include "io/result.h"
#include "solver/adapt.h"
#include "solver/record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

solver_cache *mf_api_cache_alloc(void)
{
    solver_cache *c = calloc(1, sizeof *c);
    if (c && pthread_mutex_init(&c->lock, NULL) != 0) {
        free(c);
        return NULL;
    }
    if (c) c->refs = c->model_alive = 1;
    return c;
}

void mf_api_solver_free(mf_solver_handle *h)
{
    if (!h || h->borrowed) return;
    if (h->sys) {
        mf_api_system_free(h);
        return;
    }
    mf_solver_free(h->s);
    free(h);
}

/* Drops one reference (the caller holds the lock, which is released); the last frees c. */
void mf_api_cache_release(solver_cache *c)
{
    int last = --c->refs == 0;
    mf_solver_handle *spare = last ? c->spare : NULL;
    if (last) c->spare = NULL;
    pthread_mutex_unlock(&c->lock);
    if (!last) return;
    mf_api_solver_free(spare);
    pthread_mutex_destroy(&c->lock);
    free(c);
}

/* ---- solvers ----------------------------------------------------------------------------------
 */

/* The model's name, for the place of a fault that has none of its own. */
static const char *source_of(const mf_solver_handle *h)
{
    if (h->sys) return h->sys->base->source ? h->sys->base->source : "model";
    return h->s->m && h->s->m->source ? h->s->m->source : "model";
}

mf_solver_handle *mf_solver_create(const mf_model_handle *m, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!m) {
        BAD_ARGUMENT(e, "the model is NULL: pass a handle of mf_model_open or "
                        "mf_model_from_string");
        return NULL;
    }
    if (m->m->nline > 0) return mf_api_system_create(m, e);
    solver_cache *c = m->cache;
    pthread_mutex_lock(&c->lock);
    mf_solver_handle *h = c->spare;
    c->spare = NULL;
    c->refs++;
    unsigned version = c->version;
    pthread_mutex_unlock(&c->lock);
    if (h) return h; /* reset when it was kept (mf_solver_destroy) */
    h = calloc(1, sizeof *h);
    if (h) {
        h->cache = c;
        h->version = version;
        h->s = mf_solver_alloc(m->m, e);
    }
    if (!h || !h->s) {
        if (!h)
            mf_error_at(e, MF_ENOMEM, m->name, 0, 0, "out of memory");
        else
            mf_api_complete(e, e->code ? e->code : MF_EINTERNAL, m->name);
        free(h);
        pthread_mutex_lock(&c->lock);
        mf_api_cache_release(c);
        return NULL;
    }
    return h;
}

int mf_solver_set_progress(mf_solver_handle *h, mf_progress_callback fn, void *ctx, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (h->sys) {
        h->sys->progress = fn;
        h->sys->progress_ctx = fn ? ctx : NULL;
        return MF_OK;
    }
    h->s->progress = fn;
    h->s->progress_ctx = fn ? ctx : NULL;
    return MF_OK;
}

/* The status of a solve that returned rc, with err saying where and why it stopped. */
static int stopped(const mf_solver_handle *h, mf_error *e, int rc)
{
    if (rc != MF_ENOCONVERGE) return mf_api_complete(e, rc, source_of(h));
    const mf_failure *f = &h->s->failure;
    int unstable = f->kind && !strcmp(f->kind, "unstable_equilibrium");
    return mf_error_at(e, MF_ENOCONVERGE, source_of(h), 0, 0, "stage %d step %d %s: %s",
                       f->stage, f->step, unstable ? "is unstable" : "did not converge",
                       f->reason);
}

int mf_solver_solve(mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (h->solved)
        return BAD_ARGUMENT(e, "this solver has solved already: a solver solves once; create "
                               "another with mf_solver_create");
    h->solved = 1;
    if (h->sys) return mf_api_system_solve(h, e);
    return stopped(h, e, mf_adapt_solve(&h->s, e));
}

int mf_solver_advance(mf_solver_handle *h, int *finished, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (!finished) return BAD_ARGUMENT(e, "finished is NULL");
    if (h->sys) return mf_api_not_for_system(e, __func__);
    if (h->solved)
        return BAD_ARGUMENT(e, "this solver has solved already: a solver solves once; create "
                               "another with mf_solver_create");
    if (h->s->base->disc.has_tolerance)
        return BAD_ARGUMENT(e, "discretization.tolerance adapts the nodes over whole solves: "
                               "use mf_solver_solve (or solve step by step without it)");
    int rc = mf_solver_next(h->s, finished, e);
    if (*finished) h->solved = 1;
    return stopped(h, e, rc);
}

int mf_solver_start_from(mf_solver_handle *h, const mf_solver_handle *previous, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (!previous) return BAD_ARGUMENT(e, "the previous solver is NULL");
    if (h->sys || previous->sys) return mf_api_not_for_system(e, __func__);
    if (h->solved || h->s->nstep > 0)
        return BAD_ARGUMENT(e, "this solver has started: a warm start comes before the solve");
    if (!previous->solved) return BAD_ARGUMENT(e, "the previous solver has not solved yet");
    int rc = mf_solver_warm_start(h->s, previous->s, e);
    if (rc != MF_OK) {
        char why[sizeof e->message];
        snprintf(why, sizeof why, "%s", e->message);
        mf_error_at(e, rc, __func__, 0, 0, "%s", why);
    }
    return rc;
}

int mf_solver_nsteps(const mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    return h->sys ? h->sys->nstep : h->s->nstep;
}

/* The steps' stability and fields, computed when first read (solver/record.h). */
static int completed(const mf_solver_handle *h, mf_error *e)
{
    int rc = mf_record_complete(h->s);
    return rc == MF_OK ? MF_OK : mf_api_complete(e, rc, source_of(h));
}

/* Whether the solve stopped at a step that failed after every retry. */
static int failed_step(const mf_solver_handle *h)
{
    return h->solved && !h->s->converged && h->s->failure.reason[0];
}

int mf_solver_info(const mf_solver_handle *h, mf_solution_info *info, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!info) return BAD_ARGUMENT(e, "info is NULL");
    memset(info, 0, sizeof *info);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (h->sys) return mf_api_system_info(h, info, e);
    const mf_solver *s = h->s;
    info->solved = h->solved;
    info->converged = h->solved && s->converged;
    info->nsteps = s->nstep;
    info->nodes = s->p.basis->nnodes;
    info->equations = s->p.lay.ndof;
    info->dimension = s->p.d;
    info->samples = s->m->output.samples >= 2 ? s->m->output.samples : 0;
    info->newton_iterations = s->total_iterations;
    info->failure_stage = failed_step(h) ? s->failure.stage : -1;
    info->failure_step = failed_step(h) ? s->failure.step : -1;
    info->failure_load_factor = failed_step(h) ? s->failure.load_factor : 0.0;
    info->max_tension_step = info->min_bend_radius_step = -1;
    for (int q = 0; q < 3; q++)
        info->error_estimate[q] = NAN;
    info->max_tension_resolved = info->min_bend_radius_resolved = -1;
    if (s->nstep > 0) {
        int rc = completed(h, e);
        if (rc != MF_OK) return rc;
        mf_summary sum;
        mf_result_summary(s, &sum);
        info->max_tension = sum.max_tension;
        info->max_tension_s = sum.max_tension_s;
        info->max_tension_step = sum.max_tension_step;
        info->min_bend_radius = isfinite(sum.min_bend_radius) ? sum.min_bend_radius : HUGE_VAL;
        info->min_bend_radius_s = sum.min_bend_radius_s;
        info->min_bend_radius_step = sum.min_bend_radius_step;
        info->unstable_steps = sum.unstable_steps;
        for (int q = 0; q < 3; q++)
            info->error_estimate[q] = sum.error_estimate[q];
        info->max_tension_resolved = sum.max_tension_resolved;
        info->min_bend_radius_resolved = sum.min_bend_radius_resolved;
    }
    info->failure_kind = failed_step(h) ? (s->failure.kind ? s->failure.kind : "diverged") : NULL;
    mf_api_adapt_info(&s->adapt, info);
    return MF_OK;
}

/* Converged step `step` of h, or NULL with e filled in the name of the public function fn; its
 * parts `what` (MF_RECORD_STABILITY, _NODES, _SAMPLES of solver/record.h) computed. */
static const mf_step *step_of(const mf_solver_handle *h, int step, const char *fn, mf_error *e,
                              unsigned what)
{
    if (!h) {
        mf_error_at(e, MF_EINPUT, fn, 0, 0, "the solver is NULL");
        return NULL;
    }
    if (h->sys) {
        mf_api_not_for_system(e, fn);
        return NULL;
    }
    if (what && step >= 0 && step < h->s->nstep) {
        int rc = mf_record_complete_step(h->s, step, what);
        if (rc != MF_OK) {
            mf_api_complete(e, rc, source_of(h));
            return NULL;
        }
    }
    int n = h->s->nstep;
    if (step >= 0 && step < n) return &h->s->steps[step];
    if (n == 0)
        mf_error_at(e, MF_EINPUT, fn, 0, 0, "step %d: %s", step,
                    h->solved ? "no step converged"
                              : "nothing is solved yet: call mf_solver_solve first");
    else
        mf_error_at(e, MF_EINPUT, fn, 0, 0,
                    "step %d is out of range: the solver has %d converged step%s, 0 .. %d", step, n,
                    n == 1 ? "" : "s", n - 1);
    return NULL;
}

int mf_solver_step(const mf_solver_handle *h, int step, mf_step_info *info, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!info) return BAD_ARGUMENT(e, "info is NULL");
    memset(info, 0, sizeof *info);
    if (h && h->sys) return mf_api_system_step(h, step, info, e);
    const mf_step *st = step_of(h, step, __func__, e, MF_RECORD_STABILITY);
    if (!st) return MF_EINPUT;
    info->stage = st->stage;
    info->step = st->step;
    info->load_factor = st->load_factor;
    info->iterations = st->iterations;
    info->cutbacks = st->cutbacks;
    info->residual = st->residual;
    memcpy(info->reaction_start, st->reaction[0], sizeof info->reaction_start);
    memcpy(info->reaction_end, st->reaction[1], sizeof info->reaction_end);
    info->nodes = st->nnodes;
    info->samples = st->nsamples;
    info->stable = st->stable;
    info->lowest_eigenvalue = st->lowest;
    info->negative_eigenvalues = st->negative;
    info->stage_parameter = st->stage_parameter;
    info->critical = st->critical.kind;
    info->critical_stage_parameter = st->critical.tau;
    info->critical_load_factor = st->critical.load_factor;
    info->critical_switched = st->critical.switched;
    info->snap_through = st->snap.present;
    info->snap_from_step = st->snap.from_step;
    info->snap_stage_parameter = st->snap.tau;
    info->escaped_start = st->escape.present;
    info->escape_lowest = st->escape.lowest;
    info->escape_negative = st->escape.negative;
    info->escape_amplitude = st->escape.amplitude;
    info->escape_by = st->escape.by;
    return MF_OK;
}

int mf_solver_reactions(const mf_solver_handle *h, int step, double start[3], double end[3],
                        mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!start || !end)
        return BAD_ARGUMENT(e, "%s is NULL: pass arrays of 3 doubles", !start ? "start" : "end");
    const mf_step *st = step_of(h, step, __func__, e, 0);
    if (!st) return MF_EINPUT;
    for (int c = 0; c < 3; c++) {
        start[c] = st->reaction[0][c];
        end[c] = st->reaction[1][c];
    }
    return MF_OK;
}

int mf_solver_nattachments(const mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (h->sys) return mf_api_not_for_system(e, __func__);
    return h->s->m->nattach;
}

int mf_solver_attachment_reaction(const mf_solver_handle *h, int step, int index, double out[3],
                                  mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!out) return BAD_ARGUMENT(e, "out is NULL: pass an array of 3 doubles");
    const mf_step *st = step_of(h, step, __func__, e, 0);
    if (!st) return MF_EINPUT;
    if (index < 0 || index >= st->nsupport - 2)
        return BAD_ARGUMENT(e, "attachment %d: the model has %d", index, st->nsupport - 2);
    for (int c = 0; c < 3; c++)
        out[c] = st->reaction[2 + index][c];
    return MF_OK;
}

static void view_of(const mf_fields *f, mf_field_view *out)
{
    out->n = f->n;
    out->s = f->s;
    out->x = f->x;
    out->y = f->y;
    out->z = f->z;
    out->tension = f->tension;
    out->curvature = f->curvature;
    out->lambda = f->lambda;
    out->stretch = f->stretch;
    out->moment = f->moment;
}

int mf_solver_nodes(const mf_solver_handle *h, int step, mf_field_view *out, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!out) return BAD_ARGUMENT(e, "out is NULL");
    memset(out, 0, sizeof *out);
    const mf_step *st = step_of(h, step, __func__, e, MF_RECORD_NODES);
    if (!st) return MF_EINPUT;
    view_of(&st->nodes, out);
    return MF_OK;
}

int mf_solver_samples(const mf_solver_handle *h, int step, mf_field_view *out, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!out) return BAD_ARGUMENT(e, "out is NULL");
    memset(out, 0, sizeof *out);
    const mf_step *st = step_of(h, step, __func__, e, MF_RECORD_SAMPLES);
    if (!st) return MF_EINPUT;
    if (st->samples.n > 0) view_of(&st->samples, out);
    return MF_OK;
}

const char *mf_solver_failure(const mf_solver_handle *h)
{
    if (h && h->sys) return h->solved && !h->sys->converged ? h->sys->failure.reason : NULL;
    return h && failed_step(h) ? h->s->failure.reason : NULL;
}

int mf_solver_write(const mf_solver_handle *h, const char *dir, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (!dir) return BAD_ARGUMENT(e, "the directory is NULL");
    if (!dir[0]) return BAD_ARGUMENT(e, "the directory name is empty");
    if (!h->solved) return BAD_ARGUMENT(e, "nothing is solved yet: call mf_solver_solve first");
    if (h->sys) return mf_api_system_write(h, dir, e);
    int rc = completed(h, e);
    if (rc == MF_OK) rc = mf_output_prepare(dir, e);
    if (rc == MF_OK) rc = mf_result_write_files(h->s, dir, e);
    return mf_api_complete(e, rc, dir);
}

static int write_result_json(const void *s, FILE *f)
{
    return mf_result_write_json(s, f);
}

char *mf_solver_json(const mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) {
        BAD_ARGUMENT(e, "the solver is NULL");
        return NULL;
    }
    if (!h->solved) {
        BAD_ARGUMENT(e, "nothing is solved yet: call mf_solver_solve first");
        return NULL;
    }
    if (h->sys) return mf_api_system_json(h, e);
    if (completed(h, e) != MF_OK) return NULL;
    return mf_api_written_text(write_result_json, h->s, e, source_of(h));
}

int mf_solver_touchdowns(const mf_solver_handle *h, int step, double *out, int max,
                         mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!out && max > 0) return BAD_ARGUMENT(e, "out is NULL: pass an array of max doubles");
    if (max < 0) return BAD_ARGUMENT(e, "max is %d: pass the length of out", max);
    const mf_step *st = step_of(h, step, __func__, e, MF_RECORD_NODES | MF_RECORD_SAMPLES);
    if (!st) return MF_EINPUT;
    return mf_result_touchdowns(h->s, step, out, max);
}

int mf_output_directory(const char *dir, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!dir) return BAD_ARGUMENT(e, "the directory is NULL");
    return mf_output_prepare(dir, e);
}

void mf_solver_destroy(mf_solver_handle *h)
{
    if (!h || h->borrowed) return;
    solver_cache *c = h->cache;
    pthread_mutex_lock(&c->lock);
    int keep = !h->sys && c->model_alive && !c->spare && h->version == c->version &&
               !h->s->adapt.passes && mf_solver_reset(h->s) == MF_OK;
    if (keep) {
        h->solved = 0;
        c->spare = h;
    }
    mf_api_cache_release(c); /* unlocks */
    if (!keep) mf_api_solver_free(h);
}
