/* The run: the static load steps, then each stage's steps, one recorded step at a time
 * (mf_solver_next), and the node-set change of a stage that pays out or hauls in (the state
 * carried over to the new nodes through the old shape functions, docs/formulation.md §9). */
#include "solver/arclength.h"
#include "solver/newton.h"
#include "solver/path.h"
#include "solver/record.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The run's last equilibrium must be stable (README "Failures and stability"): unless the model
 * allows it, an unstable one ends the run as a failure, its steps kept. MF_OK or MF_ENOCONVERGE. */
static int check_final(mf_solver *s)
{
    int k = s->nstep - 1;
    if (k < 0 || mf_record_stable(s, k) != 0 || s->base->analysis.allow_unstable) return MF_OK;
    const mf_step *st = &s->steps[k];
    s->converged = 0;
    mf_solver_fail_at(s, st->stage, st->step, st->load_factor, "unstable_equilibrium");
    snprintf(s->failure.reason, sizeof s->failure.reason,
             "the last equilibrium is unstable (lowest eigenvalue %.3g, %d negative): a small "
             "disturbance makes the rod jump to another shape; analysis.allow_unstable: true "
             "accepts it",
             st->lowest, st->negative);
    return MF_ENOCONVERGE;
}

static int cursor_begin_stage(mf_solver *s, mf_cursor *c, mf_error *err)
{
    mf_arc_free(c->arc);
    c->arc = NULL;
    memset(&c->path, 0, sizeof c->path);
    c->step = 1;
    c->path.warm = c->stage == 0 && s->warm;
    if (c->stage == 0) {
        /* The held components move from where the initial shape has them to their targets. */
        for (int e = 0; e < s->p.nsupport; e++) {
            const mf_end_bc *b = &s->p.end[e];
            int row = s->p.lay.vec_dof[2 * b->node];
            for (int k = 0; k < 3; k++) {
                c->path.final_target[e][k] = b->target[k];
                c->path.start_target[e][k] =
                    k < s->p.d && (b->fixed & (1u << k)) ? s->U[row + k] : b->target[k];
            }
        }
        return MF_OK;
    }
    /* A stage changes the problem (and friction gets a history): no reset after this run. */
    s->reusable = 0;
    const mf_stage *st = &s->base->stage[c->stage - 1];
    int total = 0;
    for (int k = 0; k < st->nset; k++)
        total += st->set[k].n;
    double *v0 = realloc(c->v0, sizeof(double) * (size_t)(total > 0 ? total : 1));
    if (!v0) return mf_error_set(err, MF_ENOMEM, "out of memory");
    c->v0 = v0;
    double *p = c->v0;
    for (int k = 0; k < st->nset; k++) {
        int cnt = 0;
        double *x = mf_model_numeric(s->m, st->set[k].path, &cnt);
        for (int i = 0; i < cnt && x; i++)
            *p++ = x[i];
    }
    c->path.stage = c->stage;
    c->path.st = st;
    c->path.start_values = c->v0;
    return MF_OK;
}

int mf_solver_next(mf_solver *s, int *finished, mf_error *err)
{
    mf_cursor *c = &s->cursor;
    *finished = 0;
    if (!c->started) {
        c->started = 1;
        int rc = cursor_begin_stage(s, c, err);
        if (rc != MF_OK) return rc;
        if (mf_solver_slack(s, s->failure.reason, sizeof s->failure.reason)) {
            /* No shape to solve for (solver.h): said so before any step. */
            s->converged = 0;
            mf_solver_fail_at(s, 0, 1, 0.0, "slack");
            c->finished = *finished = 1;
            return MF_ENOCONVERGE;
        }
    }
    if (c->finished || !s->converged) {
        *finished = 1;
        return s->converged ? MF_OK : MF_ENOCONVERGE;
    }
    /* A warm static stage is one step (cut back as needed): its loads are already on. */
    int nsteps = c->stage == 0 ? (s->warm ? 1 : s->base->analysis.steps)
                               : s->base->stage[c->stage - 1].steps;
    while (!c->arc && c->step > nsteps) {
        if (c->stage == s->base->nstage) {
            c->finished = *finished = 1;
            return check_final(s);
        }
        c->stage++;
        int rc = cursor_begin_stage(s, c, err);
        if (rc != MF_OK) return rc;
        nsteps = s->base->stage[c->stage - 1].steps;
    }
    int k = c->step++, rc = MF_OK, begun = 0;
    if (!c->arc && s->base->analysis.control == MF_CONTROL_ARC_LENGTH && s->nstep > 0 &&
        (c->stage > 0 ? k == 1 : k == 2 && !c->path.warm) && mf_arc_possible(s, &c->path)) {
        /* analysis.control arc_length: from the stage's start (in the static stage, from its
         * first load step: the initial shape is no equilibrium to start a path from). */
        rc = mf_arc_begin(s, &c->path, c->stage > 0 ? 0.0 : s->steps[s->nstep - 1].stage_parameter,
                          nsteps, &c->arc, err);
        begun = 1;
    } else if (!c->arc) {
        double from = 0.0;
        int before = s->nstep;
        rc = mf_path_advance(s, &c->path, k, nsteps, (double)(k - 1) / nsteps,
                             (double)k / nsteps, &from, err);
        if (rc == MF_PATH_ARC) {
            /* auto at a limit point: arc length from the stable state before it. */
            rc = mf_arc_begin(s, &c->path, from, nsteps, &c->arc, err);
            begun = 1;
            if (rc == MF_OK && s->nstep > before) return MF_OK; /* the state it starts from */
        }
    }
    if (begun && rc == MF_ENOCONVERGE) {
        /* No tangent to start arc length from (mf_arc_begin's message says where). */
        mf_solver_fail_at(s, c->stage, k, s->nstep > 0 ? s->steps[s->nstep - 1].load_factor : 0.0,
                          "singular_tangent");
        snprintf(s->failure.reason, sizeof s->failure.reason, "%.480s",
                 err ? err->message : "no tangent to the path");
    }
    if (rc == MF_OK && c->arc) {
        int done = 0;
        rc = mf_arc_advance(s, &c->path, c->arc, k, &done, err);
        if (rc == MF_OK && done) {
            mf_arc_free(c->arc);
            c->arc = NULL;
            c->step = nsteps + 1;
        }
    }
    if (rc != MF_OK) {
        s->converged = 0;
        c->finished = *finished = 1;
    }
    return rc;
}

int mf_solver_steps(mf_solver *s, mf_error *err)
{
    int finished = 0, rc = MF_OK;
    while (!finished && rc == MF_OK)
        rc = mf_solver_next(s, &finished, err);
    return rc;
}

int mf_solver_run(mf_solver *s, mf_error *err)
{
    int rc = mf_solver_steps(s, err);
    int done = mf_record_complete(s);
    if (done != MF_OK && (rc == MF_OK || rc == MF_ENOCONVERGE))
        return mf_error_set(err, done, "out of memory");
    return rc;
}

int mf_solver_remap(mf_solver *s, double L_old, mf_error *err)
{
    double L_new = s->m->rod.length, ratio = L_old / L_new;
    mf_problem old = s->p;
    double *U_old = s->U;
    int rc = mf_problem_init_dim(&s->p, s->m, old.d, err);
    if (rc != MF_OK) {
        s->p = old;
        return rc;
    }
    /* The positions stay relative to the run's one origin (a stage may move the held point it
     * was taken from). */
    int moved = 0;
    for (int c = 0; c < 3; c++)
        moved |= s->p.origin[c] != old.origin[c];
    if (moved) {
        memcpy(s->p.origin, old.origin, sizeof old.origin);
        rc = mf_problem_refresh(&s->p, err);
        if (rc != MF_OK) {
            mf_problem_free(&s->p);
            s->p = old;
            return rc;
        }
    }
    double *U = malloc(sizeof(double) * (size_t)s->p.lay.ndof);
    mf_eval *e = malloc(sizeof *e);
    rc = U && e ? mf_newton_set(s->nw, &s->p) : MF_ENOMEM;
    if (rc != MF_OK) {
        free(U);
        free(e);
        mf_problem_free(&old);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    s->U = U;
    /* Material point s of the new node set sits where s * L_old/L_new sat: the old trial
     * functions give its r, r' and λ (docs/formulation.md §9). On a segmented line only the last
     * segment pays out: the points before it stay where they were. */
    const mf_basis *nb = s->p.basis;
    double a = s->m->nprop > 1 ? s->m->prop[s->m->nprop - 1].s0 : 0.0;
    if (L_old > a && L_new > a) ratio = (L_old - a) / (L_new - a);
    for (int j = 0; j < nb->nnodes; j++) {
        double sj = nb->node_s[j], x = sj <= a ? sj : a + (sj - a) * ratio;
        mf_eval_inside(old.basis, x, e);
        mf_field f;
        mf_field_at(&old, e, U_old, &f);
        for (int c = 0; c < s->p.d; c++) {
            s->U[s->p.lay.vec_dof[2 * j] + c] = f.r[0][c];
            s->U[s->p.lay.vec_dof[2 * j + 1] + c] = f.r[1][c] * (sj <= a ? 1.0 : ratio);
        }
    }
    for (int v = 2 * nb->nnodes + 1; v < nb->nvec; v += 2)
        for (int c = 0; c < s->p.d; c++)
            s->U[s->p.lay.vec_dof[v] + c] = s->U[s->p.lay.vec_dof[2 * nb->vec_block[v] + 1] + c];
    for (int k = 0; k < nb->nscal; k++) {
        double sk = nb->scal_s[k], x = sk <= a ? sk : a + (sk - a) * ratio;
        mf_eval_inside(old.basis, x, e);
        mf_field f;
        mf_field_at(&old, e, U_old, &f);
        s->U[s->p.lay.scal_dof[k]] = f.lambda;
    }
    free(e);
    mf_problem_free(&old);
    free(U_old);
    return MF_OK;
}
