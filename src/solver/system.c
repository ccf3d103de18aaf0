/* The system solver (system.h): the lines' solvers, the coordinates of the points and bodies,
 * and the stepper of the system's load steps and stages. The outer Newton, its tangent and the
 * stiffness matrices are system_newton.c's; a line's start is system_start.c's. */
#include "solver/newton.h"
#include "solver/record.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIRST_CUT (1.0 / 16.0) /* the first step's increment at which the full load is tried */
#define MIN_MOVE (1.0 / 64.0)  /* smallest piece of an attachment's move a line is cut to */
#define BORDERED_BACKOFF 8     /* most increments skipped before the whole-system Newton again */

/* ---- the lines ------------------------------------------------------------------------------
 */

void mf_system_end_position(const mf_system *y, int l, int e, double r[3])
{
    mf_system_end_position_at(y, y->q, l, e, r);
}

void mf_system_end_position_at(const mf_system *y, const double *q, int l, int e, double r[3])
{
    const mf_end *end = e == 0 ? &y->base->line[l].start : &y->base->line[l].end;
    if (end->attach_kind == MF_ATTACH_POINT) {
        memcpy(r, q + 3 * end->attach_index, 3 * sizeof(double));
    } else if (end->attach_kind == MF_ATTACH_BODY) {
        mf_body_point(q + 3 * y->npt + 6 * end->attach_index, end->offset, r);
    } else {
        memcpy(r, end->position, 3 * sizeof(double));
    }
}

/* Holds line l's ends at r (model axes; the line is 3D, so its components are the axes). */
static void set_targets(mf_solver *s, double r[2][3])
{
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < s->p.d; c++)
            s->p.end[e].target[c] = r[e][s->p.axis[c]] - s->p.origin[c];
}

/* Where line solver s holds its ends now, model axes. */
static void line_targets(const mf_solver *s, double r[2][3])
{
    memset(r, 0, 6 * sizeof(double));
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < s->p.d; c++)
            r[e][s->p.axis[c]] = s->p.end[e].target[c] + s->p.origin[c];
}

void mf_system_hold_lines(mf_system *y)
{
    for (int l = 0; l < y->nline; l++) {
        double r[2][3];
        for (int e = 0; e < 2; e++)
            mf_system_end_position(y, l, e, r[e]);
        set_targets(y->line[l], r);
        if (y->clamp && y->clamp[l]) {
            double t[2][3];
            mf_system_clamp_dirs_at(y, y->q, l, t);
            mf_system_clamp_hold(y, l, t);
        }
    }
}

/* Moves line l's held ends from `from` to `to` (and its clamps to a body from tangents tf to
 * tt) and re-balances it: the whole move, else in halves down to MIN_MOVE. MF_OK with the line at
 * `to`, else MF_ENOCONVERGE with the line back where it was (its state and targets), why
 * filled. */
static int line_move(mf_system *y, int l, double from[2][3], double to[2][3], double tf[2][3],
                     double tt[2][3], int *iterations, char *why, size_t whylen)
{
    int clamped = y->clamp && y->clamp[l];
    mf_solver *s = y->line[l];
    int n = s->p.lay.ndof;
    double *U0 = y->Uback[l];
    memcpy(U0, s->U, sizeof(double) * (size_t)n);
    double done = 0.0, inc = 1.0;
    double r[2][3];
    /* The linear response of the state to the move, where it is known: Newton then starts next
     * to the moved equilibrium. */
    if (y->pred_ok[l]) {
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++) {
                double d = to[e][c] - from[e][c];
                if (d == 0.0) continue;
                const double *v = y->dUdr[l] + (size_t)(3 * e + c) * n;
                for (int i = 0; i < n; i++)
                    s->U[i] += d * v[i];
            }
        if (clamped) mf_system_clamp_predict(y, l, tf, tt, s->U);
        y->pred_ok[l] = 0;
    }
    while (done < 1.0 - 1e-14) {
        double t = fmin(done + inc, 1.0);
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++)
                r[e][c] = from[e][c] + t * (to[e][c] - from[e][c]);
        set_targets(s, r);
        if (clamped) {
            double tm[2][3];
            for (int e = 0; e < 2; e++)
                mf_system_clamp_slerp(tf[e], tt[e], t, tm[e]);
            mf_system_clamp_hold(y, l, tm);
        }
        double *Usave = s->nw->Usave;
        memcpy(Usave, s->U, sizeof(double) * (size_t)n);
        int it = 0;
        double resid = 0.0;
        int rc = mf_solver_newton(s, y->lf, &it, &resid, why, whylen);
        *iterations += it;
        if (rc == MF_OK) {
            done = t;
            continue;
        }
        memcpy(s->U, done > 0.0 ? Usave : U0, sizeof(double) * (size_t)n);
        inc *= 0.5;
        if (inc < MIN_MOVE) {
            /* Last, the line started afresh where it goes (not a clamped one). */
            set_targets(s, to);
            if (!clamped && mf_system_restart_line(y, l, to) == MF_OK) return MF_OK;
            memcpy(s->U, U0, sizeof(double) * (size_t)n);
            set_targets(s, from);
            if (clamped) mf_system_clamp_hold(y, l, tf);
            return MF_ENOCONVERGE;
        }
    }
    return MF_OK;
}

int mf_system_lines_move(mf_system *y, const double *q_new, int *iterations, char *why,
                         size_t whylen, int *failed_line)
{
    double (*from)[2][3] = malloc(sizeof *from * 2 * (size_t)y->nline);
    if (!from) return MF_ENOMEM;
    double (*tfrom)[2][3] = from + y->nline; /* the clamps' directions */
    for (int l = 0; l < y->nline; l++) {
        line_targets(y->line[l], from[l]);
        mf_system_clamp_dirs_now(y, l, tfrom[l]);
    }
    memcpy(y->qsave, y->q, sizeof(double) * (size_t)y->nq);
    if (q_new != y->q) memcpy(y->q, q_new, sizeof(double) * (size_t)y->nq);
    /* The lines are independent given where their ends go: moved side by side (OpenMP). */
    int rc = MF_OK, first = -1, total = 0;
    int *status = y->status;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) reduction(+ : total) if (y->nline >= 2)
#endif
    for (int l = 0; l < y->nline; l++) {
        double to[2][3], tto[2][3];
        char lwhy[256] = "";
        int it = 0;
        for (int e = 0; e < 2; e++)
            mf_system_end_position(y, l, e, to[e]);
        mf_system_clamp_dirs_at(y, y->q, l, tto);
        status[l] = line_move(y, l, from[l], to, tfrom[l], tto, &it, lwhy, sizeof lwhy);
        if (status[l] != MF_OK) memcpy(y->why[l], lwhy, sizeof lwhy);
        total += it;
    }
    *iterations += total;
    for (int l = 0; l < y->nline; l++)
        if (status[l] != MF_OK && first < 0) first = l;
    if (first >= 0) {
        rc = MF_ENOCONVERGE;
        *failed_line = first;
        snprintf(why, whylen, "%s", y->why[first]);
        /* Every line back where it was: the ones that moved, from their backups. */
        for (int k = 0; k < y->nline; k++) {
            if (status[k] != MF_OK) continue;
            mf_solver *s = y->line[k];
            memcpy(s->U, y->Uback[k], sizeof(double) * (size_t)s->p.lay.ndof);
            set_targets(s, from[k]);
            if (y->clamp && y->clamp[k]) mf_system_clamp_hold(y, k, tfrom[k]);
        }
        memcpy(y->q, y->qsave, sizeof(double) * (size_t)y->nq);
    }
    free(from);
    return rc;
}

/* ---- allocation -------------------------------------------------------------------------------
 */

static int setup_coordinates(mf_system *y, mf_error *err)
{
    const mf_model *m = y->base;
    if (!m) return mf_error_set(err, MF_ENOMEM, "out of memory");
    y->npt = m->nsyspoint;
    y->nbody = m->nbody;
    y->nq = 3 * y->npt + 6 * y->nbody;
    int nq = y->nq > 0 ? y->nq : 1;
    y->q = calloc((size_t)nq, sizeof(double));
    y->qsave = calloc((size_t)nq, sizeof(double));
    y->qstep = calloc((size_t)nq, sizeof(double));
    y->qref = calloc((size_t)nq, sizeof(double));
    y->free_ = calloc((size_t)nq, 1);
    y->free_index = calloc((size_t)nq, sizeof(int));
    y->A = calloc((size_t)nq * (size_t)nq, sizeof(double));
    y->G = calloc((size_t)nq, sizeof(double));
    y->applied = calloc((size_t)nq, sizeof(double));
    y->weight = calloc((size_t)nq, sizeof(double));
    y->scale = calloc((size_t)nq, sizeof(double));
    y->work = calloc((size_t)4 * (size_t)nq * (size_t)nq + (size_t)8 * (size_t)nq, sizeof(double));
    y->ipiv = calloc((size_t)nq, sizeof(int));
    if (!y->q || !y->qsave || !y->qstep || !y->qref || !y->free_ || !y->free_index || !y->A || !y->G ||
        !y->applied || !y->weight || !y->scale || !y->work || !y->ipiv)
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    for (int i = 0; i < y->npt; i++) {
        const mf_sys_point *pt = &m->syspoint[i];
        for (int c = 0; c < 3; c++) {
            y->q[3 * i + c] = pt->position[c];
            y->free_[3 * i + c] = !(pt->fixed & (1u << c));
        }
    }
    for (int b = 0; b < y->nbody; b++) {
        const mf_sys_body *bd = &m->body[b];
        for (int k = 0; k < 6; k++) {
            y->q[3 * y->npt + 6 * b + k] = bd->position[k];
            y->free_[3 * y->npt + 6 * b + k] = !(bd->fixed & (1u << k));
        }
    }
    memcpy(y->qref, y->q, sizeof(double) * (size_t)y->nq);
    y->nfree = 0;
    for (int i = 0; i < y->nq; i++)
        if (y->free_[i]) y->free_index[y->nfree++] = i;
    return MF_OK;
}

mf_system *mf_system_alloc(const mf_model *m, mf_error *err)
{
    if (!m || m->nline < 1) {
        mf_error_set(err, MF_EINPUT, "a system needs at least one line");
        return NULL;
    }
    if (mf_system_check_stages(m, err) != MF_OK) return NULL;
    mf_system *y = calloc(1, sizeof *y);
    if (!y) {
        mf_error_set(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    y->converged = 1;
    y->base = y->m = mf_model_copy(m);
    int rc = y->base ? MF_OK : mf_error_set(err, MF_ENOMEM, "out of memory");
    if (rc == MF_OK) rc = setup_coordinates(y, err);
    if (rc != MF_OK) {
        mf_system_free(y);
        return NULL;
    }
    size_t nl = (size_t)m->nline;
    y->line = calloc(nl, sizeof(mf_solver *));
    y->Uback = calloc(nl, sizeof(double *));
    y->Ustep = calloc(nl, sizeof(double *));
    y->dUdr = calloc(nl, sizeof(double *));
    y->dU0 = calloc(nl, sizeof(double *));
    y->lineK = calloc(nl, sizeof *y->lineK);
    y->pred_ok = calloc(nl, sizeof(int));
    y->status = calloc(nl, sizeof(int));
    y->why = calloc(nl, sizeof *y->why);
    y->linenorm = calloc(nl, sizeof(double));
    y->endf = calloc(nl, sizeof *y->endf);
    y->endm = calloc(nl, sizeof *y->endm);
    y->dreac = calloc(nl, sizeof *y->dreac);
    if (!y->endm || !y->dreac || !y->line || !y->Uback || !y->Ustep || !y->dUdr || !y->dU0 ||
        !y->lineK || !y->pred_ok || !y->status || !y->why || !y->linenorm || !y->endf) {
        mf_error_set(err, MF_ENOMEM, "out of memory");
        mf_system_free(y);
        return NULL;
    }
    y->nline = m->nline;
    for (int l = 0; l < y->nline && rc == MF_OK; l++) {
        /* The line as a one-line model: held where it is attached, in 3D, its own final
         * stability left to the system's check. */
        mf_model *lm = mf_model_copy(&m->line[l]);
        if (!lm) {
            rc = mf_error_set(err, MF_ENOMEM, "out of memory");
            break;
        }
        lm->force_3d = 1;
        lm->analysis.allow_unstable = 1;
        /* Its own start is load control; the system's path is the system's (system_arc.c). */
        if (lm->analysis.control == MF_CONTROL_ARC_LENGTH) lm->analysis.control = MF_CONTROL_AUTO;
        lm->nstage = 0;
        mf_system_clamp_model(m, l, lm); /* a clamp to a body: its tangent in model axes */
        mf_error lerr = {0};
        y->line[l] = mf_solver_alloc(lm, &lerr);
        mf_model_free(lm);
        if (!y->line[l]) {
            rc = mf_error_set(err, lerr.code ? lerr.code : MF_EINPUT, "line %s: %s",
                              m->line[l].name ? m->line[l].name : "?", lerr.message);
            break;
        }
        y->Uback[l] = malloc(sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
        y->Ustep[l] = malloc(sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
        y->dUdr[l] = malloc(sizeof(double) * 6 * (size_t)y->line[l]->p.lay.ndof);
        y->dU0[l] = malloc(sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
        if (!y->Uback[l] || !y->Ustep[l] || !y->dUdr[l] || !y->dU0[l])
            rc = mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    if (rc == MF_OK && mf_system_clamp_alloc(y) != MF_OK)
        rc = mf_error_set(err, MF_ENOMEM, "out of memory");
    if (rc != MF_OK) {
        mf_system_free(y);
        return NULL;
    }
    return y;
}

static void steps_free(mf_system *y)
{
    for (int k = 0; k < y->cstep; k++) {
        free(y->steps[k].q);
        free(y->steps[k].force);
        free(y->steps[k].stiffness);
        free(y->steps[k].end_force);
        free(y->steps[k].end_moment);
    }
    free(y->steps);
    y->steps = NULL;
    y->nstep = y->cstep = 0;
}

void mf_system_free(mf_system *y)
{
    if (!y) return;
    for (int l = 0; l < y->nline; l++) {
        if (y->line) mf_solver_free(y->line[l]);
        if (y->Uback) free(y->Uback[l]);
        if (y->Ustep) free(y->Ustep[l]);
        if (y->dUdr) free(y->dUdr[l]);
        if (y->dU0) free(y->dU0[l]);
    }
    free(y->dU0);
    free(y->linenorm);
    free(y->dUdr);
    free(y->pred_ok);
    free(y->status);
    free(y->why);
    free(y->Ustep);
    free(y->line);
    free(y->Uback);
    free(y->lineK);
    free(y->endf);
    free(y->endm);
    mf_system_clamp_free(y);
    free(y->dreac);
    free(y->lin_q);
    mf_system_chord_free(y);
    steps_free(y);
    free(y->q);
    free(y->qsave);
    free(y->qstep);
    free(y->qref);
    free(y->free_);
    free(y->free_index);
    free(y->A);
    free(y->G);
    free(y->applied);
    free(y->weight);
    free(y->scale);
    free(y->q_estimate); /* (system_estimate.c) */
    free(y->work);
    free(y->ipiv);
    mf_system_stages_free(y);
    if (y->m != y->base && y->m != y->stage_start) mf_model_free(y->m);
    if (y->stage_start != y->base) mf_model_free(y->stage_start);
    mf_model_free(y->base);
    free(y);
}

/* ---- the record -------------------------------------------------------------------------------
 */

int mf_system_record(mf_system *y, int stage, int step, double lf, double tau, int its,
                     int line_its, double resid)
{
    if (y->nstep == y->cstep) {
        int c = y->cstep ? 2 * y->cstep : 8;
        mf_sys_step *st = realloc(y->steps, sizeof *st * (size_t)c);
        if (!st) return MF_ENOMEM;
        memset(st + y->cstep, 0, sizeof *st * (size_t)(c - y->cstep));
        y->steps = st;
        y->cstep = c;
    }
    mf_sys_step *st = &y->steps[y->nstep];
    size_t nq = (size_t)(y->nq > 0 ? y->nq : 1);
    size_t nk = (size_t)9 * (size_t)y->npt + (size_t)36 * (size_t)y->nbody + 1;
    if (!st->q) st->q = malloc(sizeof(double) * nq);
    if (!st->force) st->force = malloc(sizeof(double) * nq);
    if (!st->stiffness) st->stiffness = malloc(sizeof(double) * nk);
    if (!st->end_force) st->end_force = malloc(sizeof *st->end_force * (size_t)y->nline);
    if (!st->end_moment) st->end_moment = malloc(sizeof *st->end_moment * (size_t)y->nline);
    if (!st->q || !st->force || !st->stiffness || !st->end_force || !st->end_moment)
        return MF_ENOMEM;
    st->stage = stage;
    st->step = step;
    st->load_factor = lf;
    st->stage_parameter = tau;
    st->iterations = its;
    st->line_iterations = line_its;
    st->residual = resid;
    st->snap_from = 0;
    st->snap_load_factor = 0.0;
    memcpy(st->q, y->q, sizeof(double) * (size_t)y->nq);
    memcpy(st->end_force, y->endf, sizeof *st->end_force * (size_t)y->nline);
    memcpy(st->end_moment, y->endm, sizeof *st->end_moment * (size_t)y->nline);
    int rc = mf_system_stiffness(y, st->force, st->stiffness, &st->lowest, &st->stable);
    if (rc != MF_OK) return rc;
    /* The balance its Newton checked (the lines' own balances are kept: evaluated once). */
    if (mf_system_balance(y, lf, &st->balance, &st->balance_moment) == MF_ENOMEM) return MF_ENOMEM;
    for (int l = 0; l < y->nline; l++) {
        mf_solver *s = y->line[l];
        /* The workspace's reactions at the line's state: mf_system_forces evaluated them. */
        rc = mf_record_add(s, stage, step, y->lf, tau, its, 0, s->nw->norm);
        if (rc != MF_OK) return rc;
        if (st->stable == 1 && mf_record_stable(s, s->nstep - 1) == 0) st->stable = 0;
    }
    y->nstep++;
    return MF_OK;
}

/* ---- the stepper ------------------------------------------------------------------------------
 */

/* One recorded step from the converged state at (lf0, tau0) to (lf1, tau1): the outer Newton,
 * the increment halved on failure down to 1/1024 of the step; full (the static stage's first
 * step, from the start): at FIRST_CUT the full load directly, which records the whole stage. */
static int advance(mf_system *y, int stage, int step, double lf0, double lf1, double tau0,
                   double tau1, int full, mf_error *err)
{
    double done = 0.0, inc = 1.0;
    int its = 0, line_its = 0, rc = MF_OK;
    double resid = 0.0;
    char why[400] = "";
    const char *kind = "diverged";
    while (done < 1.0 - 1e-14) {
        double t = fmin(done + inc, 1.0);
        double lf = lf0 + t * (lf1 - lf0), tau = tau0 + t * (tau1 - tau0);
        rc = mf_system_apply(y, stage, tau, err);
        if (rc != MF_OK) return rc;
        memcpy(y->qstep, y->q, sizeof(double) * (size_t)y->nq);
        for (int l = 0; l < y->nline; l++)
            memcpy(y->Ustep[l], y->line[l]->U, sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
        int it = 0;
        /* One Newton of the whole system first; where it does not converge quadratically, the
         * damped iteration that keeps every line balanced, from the same start. */
        rc = y->skip_bordered ? MF_ENOCONVERGE
                              : mf_system_bordered(y, lf, NULL, &it, &resid, why, sizeof why,
                                                   &kind);
        its += it;
        line_its += it * y->nline;
        y->total_iterations += it;
        mf_system_backoff(y, y->skip_bordered > 0, rc);
        if (rc == MF_ENOCONVERGE) {
            mf_system_restore_step(y);
            it = 0;
            y->damped_steps++;
            rc = mf_system_newton(y, lf, &it, &line_its, &resid, why, sizeof why, &kind);
            its += it;
            y->total_iterations += it;
        }
        if (rc == MF_OK) {
            done = t;
            if (y->progress) y->progress(y->progress_ctx, stage, step, 0, it, resid, 1);
            continue;
        }
        if (rc != MF_ENOCONVERGE) return rc;
        /* Back to the last converged state, and a smaller increment. */
        mf_system_restore_step(y);
        inc *= 0.5;
        /* The ramp's first step cut back to FIRST_CUT from the start, every increment failed:
         * the full load directly before cutting further (docs/systems.md, How it is solved). */
        if (full && inc == FIRST_CUT && done == 0.0 && lf1 < 1.0) {
            rc = mf_system_full_load_first(y, err);
            if (rc != MF_ENOCONVERGE) return rc;
        }
        if (inc < 1.0 / 1024.0) {
            char message[512];
            snprintf(message, sizeof message, "%s; the increment was cut down to %.3g of a step",
                     why, 2 * inc);
            y->fail_parameter = tau0 + done * (tau1 - tau0);
            mf_system_fail(y, stage, step, lf0 + done * (lf1 - lf0), kind, message);
            return MF_ENOCONVERGE;
        }
    }
    return mf_system_record(y, stage, step, lf1, tau1, its, line_its, resid);
}

/* A moving seabed contact fails the whole-system Newton on some increments only: after k
 * failures in a row the next 2^(k-1) (at most BORDERED_BACKOFF) go to the damped iteration
 * directly (docs/systems.md, Laid legs). */
void mf_system_backoff(mf_system *y, int skipped, int rc)
{
    if (skipped) {
        y->skip_bordered--;
    } else if (rc == MF_ENOCONVERGE) {
        int k = ++y->bordered_backoff;
        y->skip_bordered = k < 2 ? 0 : k > 4 ? BORDERED_BACKOFF : 1 << (k - 1);
    } else if (rc == MF_OK) {
        y->bordered_backoff = 0;
    }
}

int mf_system_advance(mf_system *y, int stage, int step, double lf0, double lf1, double tau0,
                      double tau1, mf_error *err)
{
    return advance(y, stage, step, lf0, lf1, tau0, tau1, 0, err);
}

int mf_system_run(mf_system *y, mf_error *err)
{
    int rc = MF_OK;
    /* Each line balanced under its own loads where it is attached (the one-line stepper: initial
     * shape, load steps, cut-back); the record of those steps is not the system's. The system's
     * load steps then raise the forces on the points and bodies. */
    y->lf = 1.0;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) if (y->nline >= 4)
#endif
    for (int l = 0; l < y->nline; l++) {
        mf_error lerr = {0};
        y->status[l] = mf_system_start_line(y, l, &lerr);
        if (y->status[l] != MF_OK && y->status[l] != MF_ENOCONVERGE)
            snprintf(y->why[l], sizeof y->why[l], "%.250s", lerr.message);
    }
    for (int l = 0; l < y->nline; l++) {
        mf_solver *s = y->line[l];
        if (y->status[l] == MF_ENOCONVERGE) {
            char message[1400], hint[200] = "";
            /* Longer than the way down to the seabed, along it and up again: the excess has no
             * place on a frictionless seabed (no stable equilibrium of it). */
            const mf_model *lm = &y->base->line[l];
            if (lm->seabed.present) {
                double r[2][3];
                for (int e = 0; e < 2; e++)
                    mf_system_end_position(y, l, e, r[e]);
                double way = fabs(r[0][2] - lm->seabed.z) + fabs(r[1][2] - lm->seabed.z) +
                             hypot(r[1][0] - r[0][0], r[1][1] - r[0][1]);
                if (lm->rod.length > way)
                    snprintf(hint, sizeof hint,
                             " (it is %.6g long, longer than the %.6g down to the seabed, along it "
                             "and up: start its point or body where it is taut)",
                             lm->rod.length, way);
            }
            snprintf(message, sizeof message,
                     "line %s does not balance at the points' and bodies' starting "
                     "positions%s: %.380s",
                     lm->name ? lm->name : "?", hint, s->failure.reason);
            /* (fail keeps the first 500 characters: the line's name, the hint, Newton's why) */
            mf_system_fail(y, 0, 1, 0.0, s->failure.kind ? s->failure.kind : "diverged", message);
            return MF_ENOCONVERGE;
        }
        if (y->status[l] != MF_OK)
            return mf_error_set(err, y->status[l], "line %s: %s", y->base->line[l].name,
                                y->why[l]);
    }
    int n = y->base->analysis.steps;
    int control = y->base->analysis.control;
    if (control == MF_CONTROL_ARC_LENGTH) rc = mf_system_arc_static(y, 0.0, err);
    /* (the full load directly from the first step's cut-backs ends the stage: at load 1) */
    for (int k = 1; control != MF_CONTROL_ARC_LENGTH && k <= n && rc == MF_OK &&
                    !(y->nstep > 0 && y->steps[y->nstep - 1].load_factor >= 1.0);
         k++) {
        rc = advance(y, 0, k, (double)(k - 1) / n, (double)k / n, (double)(k - 1) / n,
                     (double)k / n, k == 1, err);
        /* A slack line's start on the seabed: a soft seabed first, then the step again. */
        if (rc == MF_ENOCONVERGE && k == 1 &&
            mf_system_seabed_start(y, y->failure.load_factor) == MF_OK) {
            memset(&y->failure, 0, sizeof y->failure);
            y->converged = 1;
            rc = advance(y, 0, k, 0.0, 1.0 / n, 0.0, 1.0 / n, 0, err);
        }
    }
    if (rc == MF_ENOCONVERGE && control == MF_CONTROL_AUTO) rc = mf_system_arc_resume(y, err);
    if (rc == MF_ENOCONVERGE && control != MF_CONTROL_ARC_LENGTH && y->failure.stage == 0 &&
        y->failure.step >= 1)
        rc = mf_system_full_load(y, err);
    for (int g = 0; g < y->base->nstage && rc == MF_OK; g++) {
        rc = mf_system_begin_stage(y, g + 1, err);
        y->skip_bordered = y->bordered_backoff = 0;
        int ns = y->base->stage[g].steps;
        /* A stage of forces and positions by arc length (system_arc.c); others by load. */
        int arc = rc == MF_OK && control == MF_CONTROL_ARC_LENGTH && y->nfree > 0 &&
                  mf_system_stage_arc_ok(y, g + 1);
        if (arc) rc = mf_system_arc_stage(y, g + 1, err);
        for (int k = 1; !arc && k <= ns && rc == MF_OK; k++)
            rc = advance(y, g + 1, k, 1.0, 1.0, (double)(k - 1) / ns, (double)k / ns, 0, err);
        if (rc == MF_ENOCONVERGE && control == MF_CONTROL_AUTO) rc = mf_system_arc_resume(y, err);
    }
    if (rc == MF_OK && y->nstep > 0 && y->steps[y->nstep - 1].stable == 0 &&
        !y->base->analysis.allow_unstable) {
        const mf_sys_step *st = &y->steps[y->nstep - 1];
        char why[600];
        int at = snprintf(why, sizeof why, "every step converged, but the last equilibrium is "
                                           "unstable:");
        int named = 0;
        for (int l = 0; l < y->nline && at < (int)sizeof why - 80; l++) {
            mf_solver *s = y->line[l];
            const mf_step *ls = &s->steps[s->nstep - 1];
            if (ls->stable != 0) continue;
            double tmin = 0.0;
            if (mf_record_complete_step(s, s->nstep - 1, MF_RECORD_NODES) == MF_OK)
                for (int i = 0; i < ls->nodes.n; i++)
                    tmin = fmin(tmin, ls->nodes.tension[i]);
            at += snprintf(why + at, sizeof why - (size_t)at,
                           "%s line %s with its ends held (lowest eigenvalue %.3g%s)",
                           named++ ? "," : "", y->base->line[l].name, ls->lowest,
                           tmin < 0.0 ? "; part of it is in compression: slack, longer than "
                                        "its way down to the seabed, along it and up"
                                      : "");
        }
        if (!named)
            snprintf(why + at, sizeof why - (size_t)at,
                     " the stiffness of the free points and bodies is not positive definite "
                     "(lowest eigenvalue %.3g)",
                     st->lowest);
        mf_system_fail(y, st->stage, st->step, st->load_factor, "unstable_equilibrium", why);
        return MF_ENOCONVERGE;
    }
    return rc;
}
