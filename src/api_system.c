/* The public API of systems (include/mfrod.h "systems"): a solver handle around mf_system
 * (src/solver/system.h), the views of its lines, its points' and bodies' results, and the
 * dispatch of the one-line calls that take a system (api_solver.c). */
#include "api.h"

#include "io/result.h"
#include "io/system.h"
#include "solver/record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int mf_api_not_for_system(mf_error *e, const char *fn)
{
    return mf_error_at(e, MF_EINPUT, fn, 0, 0,
                       "the solver is a system's: call it on one of its lines, "
                       "mf_solver_line(s, l)");
}

void mf_api_adapt_info(const mf_adapt_report *a, mf_solution_info *info)
{
    info->adapt_passes = a->passes;
    info->adapt_met = a->met;
    info->adapt_tolerance = a->tolerance;
    info->adapt_estimate = NAN;
    for (int q = 0; q < 3; q++)
        if (isfinite(a->estimate[q]))
            info->adapt_estimate = isnan(info->adapt_estimate) ? a->estimate[q]
                                                               : fmax(info->adapt_estimate, a->estimate[q]);
    info->adapt_note = a->passes && !a->met ? a->note : NULL;
}

mf_solver_handle *mf_api_system_create(const mf_model_handle *m, mf_error *e)
{
    mf_solver_handle *h = calloc(1, sizeof *h);
    if (!h) {
        mf_error_at(e, MF_ENOMEM, m->name, 0, 0, "out of memory");
        return NULL;
    }
    h->sys = mf_system_alloc(m->m, e);
    if (h->sys) h->lines = calloc((size_t)h->sys->nline, sizeof *h->lines);
    if (!h->sys || !h->lines) {
        if (h->sys)
            mf_error_at(e, MF_ENOMEM, m->name, 0, 0, "out of memory");
        else
            mf_api_complete(e, e->code ? e->code : MF_EINTERNAL, m->name);
        mf_system_free(h->sys);
        free(h->lines);
        free(h);
        return NULL;
    }
    for (int l = 0; l < h->sys->nline; l++) {
        h->lines[l].s = h->sys->line[l];
        h->lines[l].borrowed = 1;
    }
    /* The model handle's cache counts this solver as any other (mf_solver_destroy drops it). */
    solver_cache *c = m->cache;
    pthread_mutex_lock(&c->lock);
    c->refs++;
    h->version = c->version;
    pthread_mutex_unlock(&c->lock);
    h->cache = c;
    return h;
}

void mf_api_system_free(mf_solver_handle *h)
{
    mf_system_free(h->sys);
    free(h->lines);
    free(h);
}

/* Every line's steps complete (stability, fields), for the writers and the accessors. */
static int lines_complete(const mf_solver_handle *h, mf_error *e)
{
    for (int l = 0; l < h->sys->nline; l++) {
        int rc = mf_record_complete(h->sys->line[l]);
        if (rc != MF_OK) return mf_api_complete(e, rc, "system");
    }
    return MF_OK;
}

int mf_api_system_solve(mf_solver_handle *h, mf_error *e)
{
    /* With discretization.tolerance the kept pass's system replaces the first (its lines are
     * other solvers: the views follow). */
    int rc = mf_system_adapt_run(&h->sys, e);
    mf_system *y = h->sys;
    for (int l = 0; l < y->nline; l++) {
        h->lines[l].s = y->line[l];
        h->lines[l].solved = 1;
    }
    if (rc == MF_ENOCONVERGE) {
        const mf_failure *f = &y->failure;
        int unstable = f->kind && !strcmp(f->kind, "unstable_equilibrium");
        return mf_error_at(e, MF_ENOCONVERGE, y->base->source ? y->base->source : "model", 0, 0,
                           "stage %d step %d %s: %s", f->stage, f->step,
                           unstable ? "is unstable" : "did not converge", f->reason);
    }
    return mf_api_complete(e, rc, y->base->source ? y->base->source : "model");
}

int mf_api_system_info(const mf_solver_handle *h, mf_solution_info *info, mf_error *e)
{
    const mf_system *y = h->sys;
    info->solved = h->solved;
    info->converged = h->solved && y->converged;
    info->nsteps = y->nstep;
    info->dimension = 3;
    info->newton_iterations = y->total_iterations;
    for (int q = 0; q < 3; q++)
        info->error_estimate[q] = NAN;
    info->max_tension_resolved = info->min_bend_radius_resolved = -1;
    /* The adaptive passes (system_adapt.c): the worst line's estimate, every line's nodes. */
    mf_api_adapt_info(&y->adapt, info);
    for (int l = 0; l < y->nline; l++) {
        const mf_solver *s = y->line[l];
        info->nodes += s->p.basis->nnodes;
        info->equations += s->p.lay.ndof;
    }
    int failed = h->solved && !y->converged;
    info->failure_stage = failed ? y->failure.stage : -1;
    info->failure_step = failed ? y->failure.step : -1;
    info->failure_load_factor = failed ? y->failure.load_factor : 0.0;
    info->failure_kind = failed ? (y->failure.kind ? y->failure.kind : "diverged") : NULL;
    info->max_tension_step = info->min_bend_radius_step = -1;
    info->min_bend_radius = HUGE_VAL;
    if (y->nstep == 0) return MF_OK;
    int rc = lines_complete(h, e);
    if (rc != MF_OK) return rc;
    /* The extremes over every line (the line is mf_solver_line's business). */
    info->max_tension = -HUGE_VAL;
    for (int l = 0; l < y->nline; l++) {
        mf_summary sum;
        mf_result_summary(y->line[l], &sum);
        if (sum.max_tension > info->max_tension) {
            info->max_tension = sum.max_tension;
            info->max_tension_s = sum.max_tension_s;
            info->max_tension_step = sum.max_tension_step;
        }
        if (isfinite(sum.min_bend_radius) && sum.min_bend_radius < info->min_bend_radius) {
            info->min_bend_radius = sum.min_bend_radius;
            info->min_bend_radius_s = sum.min_bend_radius_s;
            info->min_bend_radius_step = sum.min_bend_radius_step;
        }
    }
    for (int k = 0; k < y->nstep; k++)
        info->unstable_steps += y->steps[k].stable == 0;
    return MF_OK;
}

static const mf_sys_step *sys_step(const mf_solver_handle *h, int step, const char *fn,
                                   mf_error *e)
{
    if (!h) {
        mf_error_at(e, MF_EINPUT, fn, 0, 0, "the solver is NULL");
        return NULL;
    }
    if (!h->sys) {
        mf_error_at(e, MF_EINPUT, fn, 0, 0, "the solver is a one-line model's, not a system's");
        return NULL;
    }
    int n = h->sys->nstep;
    if (step >= 0 && step < n) return &h->sys->steps[step];
    mf_error_at(e, MF_EINPUT, fn, 0, 0, "step %d is out of range: the system has %d converged "
                "step%s", step, n, n == 1 ? "" : "s");
    return NULL;
}

int mf_api_system_step(const mf_solver_handle *h, int step, mf_step_info *info, mf_error *e)
{
    const mf_sys_step *st = sys_step(h, step, "mf_solver_step", e);
    if (!st) return MF_EINPUT;
    info->stage = st->stage;
    info->step = st->step;
    info->load_factor = st->load_factor;
    info->iterations = st->iterations;
    info->residual = st->residual;
    info->stable = st->stable;
    info->lowest_eigenvalue = st->lowest;
    info->negative_eigenvalues = -1;
    info->stage_parameter = st->stage_parameter;
    /* A system's snap-through is in its static stage, where the parameter is the load factor. */
    info->snap_through = st->snap_from > 0;
    info->snap_from_step = st->snap_from - 1;
    info->snap_stage_parameter = st->snap_load_factor;
    return MF_OK;
}

int mf_api_system_write(const mf_solver_handle *h, const char *dir, mf_error *e)
{
    int rc = lines_complete(h, e);
    if (rc == MF_OK) rc = mf_output_prepare(dir, e);
    if (rc == MF_OK) rc = mf_system_write_files(h->sys, dir, e);
    return mf_api_complete(e, rc, dir);
}

static int write_json(const void *y, FILE *f)
{
    return mf_system_write_json(y, f);
}

char *mf_api_system_json(const mf_solver_handle *h, mf_error *e)
{
    if (lines_complete(h, e) != MF_OK) return NULL;
    return mf_api_written_text(write_json, h->sys, e, "system");
}

/* ---- the public calls of systems --------------------------------------------------------------
 */

int mf_solver_nlines(const mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    return h->sys ? h->sys->nline : 0;
}

const mf_solver_handle *mf_solver_line(const mf_solver_handle *h, int line, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) {
        BAD_ARGUMENT(e, "the solver is NULL");
        return NULL;
    }
    if (!h->sys) {
        BAD_ARGUMENT(e, "the solver is a one-line model's: it is its own line");
        return NULL;
    }
    if (line < 0 || line >= h->sys->nline) {
        BAD_ARGUMENT(e, "line %d is out of range: the system has %d, 0 .. %d", line,
                     h->sys->nline, h->sys->nline - 1);
        return NULL;
    }
    return &h->lines[line];
}

const char *mf_solver_line_name(const mf_solver_handle *h, int line)
{
    if (!h || !h->sys || line < 0 || line >= h->sys->nline) return NULL;
    return h->sys->base->line[line].name;
}

int mf_solver_nconnections(const mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    return h->sys ? h->sys->npt + h->sys->nbody : 0;
}

const char *mf_solver_connection_name(const mf_solver_handle *h, int index, int *dof)
{
    if (!h || !h->sys || index < 0 || index >= h->sys->npt + h->sys->nbody) return NULL;
    int body = index >= h->sys->npt;
    if (dof) *dof = body ? 6 : 3;
    return body ? h->sys->base->body[index - h->sys->npt].name : h->sys->base->syspoint[index].name;
}

int mf_solver_connection(const mf_solver_handle *h, int step, int index,
                         mf_connection_info *info, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!info) return BAD_ARGUMENT(e, "info is NULL");
    memset(info, 0, sizeof *info);
    const mf_sys_step *st = sys_step(h, step, __func__, e);
    if (!st) return MF_EINPUT;
    const mf_system *y = h->sys;
    if (index < 0 || index >= y->npt + y->nbody)
        return BAD_ARGUMENT(e, "index %d is out of range: the system has %d points and bodies",
                            index, y->npt + y->nbody);
    int body = index >= y->npt, n = body ? 6 : 3;
    int o = body ? 3 * y->npt + 6 * (index - y->npt) : 3 * index;
    int k0 = body ? 9 * y->npt + 36 * (index - y->npt) : 9 * index;
    info->name = body ? y->base->body[index - y->npt].name : y->base->syspoint[index].name;
    info->dof = n;
    info->fixed = body ? y->base->body[index - y->npt].fixed : y->base->syspoint[index].fixed;
    memcpy(info->position, st->q + o, sizeof(double) * (size_t)n);
    memcpy(info->force, st->force + o, sizeof(double) * (size_t)n);
    memcpy(info->stiffness, st->stiffness + k0, sizeof(double) * (size_t)(n * n));
    return MF_OK;
}

int mf_solver_connection_estimate(const mf_solver_handle *h, int step, int index,
                                  double estimate[2], mf_error *err)
{
    mf_error scratch;
    if (!estimate) return BAD_ARGUMENT(mf_api_error_of(err, &scratch), "estimate is NULL");
    estimate[0] = estimate[1] = NAN;
    mf_connection_info info;
    int rc = mf_solver_connection(h, step, index, &info, err);
    const mf_system *y = rc == MF_OK ? h->sys : NULL;
    if (!y || !y->q_estimate) return rc;
    int body = index >= y->npt, o = body ? 3 * y->npt + 6 * (index - y->npt) : 3 * index;
    for (int g = 0; g < 1 + body; g++) {
        const double *e = y->q_estimate + (size_t)step * y->nq + o + 3 * g;
        estimate[g] = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    }
    return MF_OK;
}

int mf_solver_line_ends(const mf_solver_handle *h, int step, int line, mf_line_ends_info *info,
                        mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!info) return BAD_ARGUMENT(e, "info is NULL");
    memset(info, 0, sizeof *info);
    const mf_sys_step *st = sys_step(h, step, __func__, e);
    if (!st) return MF_EINPUT;
    if (line < 0 || line >= h->sys->nline)
        return BAD_ARGUMENT(e, "line %d is out of range: the system has %d", line, h->sys->nline);
    memcpy(info->start_force, st->end_force[line][0], sizeof info->start_force);
    memcpy(info->end_force, st->end_force[line][1], sizeof info->end_force);
    mf_system_line_end(st, line, 0, &info->start_tension, &info->start_angle);
    mf_system_line_end(st, line, 1, &info->end_tension, &info->end_angle);
    return MF_OK;
}
