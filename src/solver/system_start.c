/* A line's start in a system (system_impl.h, mf_system_start_line): each line balanced where it
 * is attached by the one-line stepper, in its vertical plane first when it lies in one, then
 * confirmed in 3D; its own load steps retried in other numbers when they fail. */
#include "solver/newton.h"
#include "solver/record.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Whether v lies in the vertical plane of the horizontal unit e (its component across is 0). */
static int in_plane(const double v[3], const double e[2])
{
    double across = -e[1] * v[0] + e[0] * v[1];
    return fabs(across) <= 1e-12 * (fabs(v[0]) + fabs(v[1]) + fabs(v[2]));
}

/* A point p of the plane through a with horizontal unit e, written in the x-z plane through a. */
static void to_plane(const double p[3], const double a[3], const double e[2], double out[3])
{
    out[0] = a[0] + e[0] * (p[0] - a[0]) + e[1] * (p[1] - a[1]);
    out[1] = 0.0;
    out[2] = p[2];
}

static void vector_to_plane(double v[3], const double e[2])
{
    double h = e[0] * v[0] + e[1] * v[1];
    v[0] = h;
    v[1] = 0.0;
}

/* The one-line stepper on *ps; when it fails, again from the start in other numbers of load steps
 * (a laid line on coarse nodes fails for one geometry and not its neighbours: which node sits
 * at the touchdown when). The steps are the line's own start, not recorded. */
static int solve_retrying(mf_solver **ps, mf_error *err)
{
    /* One step first: the stepper's cut-back and regrowth make it adaptive, and a line's start
     * needs no intermediate equilibria; then the model's own steps, then others. */
    int own = (*ps)->base->analysis.steps, rc = MF_ENOCONVERGE;
    const int tries[] = {1, own, 5, 20, 3, 40};
    for (int k = 0; k < (int)(sizeof tries / sizeof tries[0]); k++) {
        int seen = 0;
        for (int j = 0; j < k; j++)
            seen |= tries[j] == tries[k];
        if (seen) continue;
        mf_solver *s = *ps;
        if (s->base->analysis.steps != tries[k] || s->nstep > 0 || !s->converged) {
            mf_model *m = mf_model_copy(s->base);
            if (!m) return MF_ENOMEM;
            m->analysis.steps = tries[k];
            mf_solver *t = mf_solver_alloc(m, err);
            mf_model_free(m);
            if (!t) return MF_ENOCONVERGE;
            mf_solver_free(s);
            *ps = s = t;
        }
        rc = mf_solver_steps(s, err);
        if (rc != MF_ENOCONVERGE) return rc;
    }
    return rc;
}

/* Line l balanced where it is attached, by the one-line stepper. A line whose ends, loads and
 * supports lie in one vertical plane is solved in that plane first, as a planar model (the
 * planar solver is the one-line models' own, and the more robust start on a seabed), its state
 * turned into the plane's place in 3D; Newton in 3D then only confirms it. */
static int initial_line(mf_system *y, int l, mf_error *err)
{
    mf_solver *s = y->line[l];
    const mf_model *lm = s->m;
    const double *a = lm->start.position, *b = lm->end.position;
    double h = hypot(b[0] - a[0], b[1] - a[1]);
    int planar = h > 1e-9 * lm->rod.length && lm->env.current.n == 0 &&
                 !(fabs(lm->env.current.uniform[0]) + fabs(lm->env.current.uniform[1]) > 0.0) &&
                 lm->rod.load.n == 0 && s->p.d == 3;
    double e[2] = {planar ? (b[0] - a[0]) / h : 1.0, planar ? (b[1] - a[1]) / h : 0.0};
    for (int i = 0; planar && i < lm->npoint; i++)
        planar = in_plane(lm->point[i].force, e);
    for (int i = 0; planar && i < lm->nattach; i++) {
        const double *p = lm->attach[i].position;
        double d[3] = {p[0] - a[0], p[1] - a[1], 0.0};
        planar = in_plane(d, e);
    }
    planar = planar && in_plane(lm->rod.load.uniform, e) && !lm->start.has_tangent &&
             !lm->end.has_tangent;
    if (planar) {
        mf_model *pm = mf_model_copy(lm);
        mf_solver *ps = NULL;
        if (pm) {
            pm->force_3d = 0;
            to_plane(lm->start.position, a, e, pm->start.position);
            to_plane(lm->end.position, a, e, pm->end.position);
            vector_to_plane(pm->start.force, e);
            vector_to_plane(pm->end.force, e);
            vector_to_plane(pm->rod.load.uniform, e);
            for (int i = 0; i < pm->npoint; i++)
                vector_to_plane(pm->point[i].force, e);
            for (int i = 0; i < pm->nattach; i++)
                to_plane(lm->attach[i].position, a, e, pm->attach[i].position);
            mf_error perr = {0};
            ps = mf_model_is_planar(pm) ? mf_solver_alloc(pm, &perr) : NULL;
            mf_model_free(pm);
        }
        int ok = ps && solve_retrying(&ps, err) == MF_OK && ps->p.d == 2 &&
                 ps->p.basis->nvec == s->p.basis->nvec &&
                 ps->p.basis->nscal == s->p.basis->nscal;
        if (ok) {
            for (int v = 0; v < s->p.basis->nvec; v++) {
                const double *u2 = ps->U + ps->p.lay.vec_dof[v];
                double *u3 = s->U + s->p.lay.vec_dof[v];
                if (s->p.lay.vec_dof[v] < 0 || ps->p.lay.vec_dof[v] < 0) continue;
                u3[0] = u2[0] * e[0];
                u3[1] = u2[0] * e[1];
                u3[2] = u2[1];
            }
            for (int k = 0; k < s->p.basis->nscal; k++)
                s->U[s->p.lay.scal_dof[k]] = ps->U[ps->p.lay.scal_dof[k]];
            int it = 0;
            double resid = 0.0;
            char why[256];
            s->warm = 1;
            ok = mf_solver_newton(s, 1.0, &it, &resid, why, sizeof why) == MF_OK;
            s->warm = 0;
        }
        if (ps) s->total_iterations += ps->total_iterations; /* the line's start, counted */
        mf_solver_free(ps);
        if (ok) return MF_OK;
        /* Else from the start, in 3D. */
        memcpy(s->U, s->U0, sizeof(double) * (size_t)s->p.lay.ndof);
    }
    int rc = mf_solver_steps(s, err);
    if (rc == MF_OK) mf_record_clear(s);
    if (rc != MF_ENOCONVERGE) return rc;
    /* Other load steps, on a solver of its own (the system's keeps its place), its state
     * taken over. */
    mf_solver *t = mf_solver_alloc(s->base, err);
    if (!t) return rc;
    int trc = solve_retrying(&t, err);
    s->total_iterations += t->total_iterations;
    if (trc == MF_OK && t->p.lay.ndof == s->p.lay.ndof) {
        memcpy(s->U, t->U, sizeof(double) * (size_t)s->p.lay.ndof);
        mf_record_clear(s);
        int it = 0;
        double resid = 0.0;
        char why[256];
        s->warm = 1;
        if (mf_solver_newton(s, 1.0, &it, &resid, why, sizeof why) == MF_OK) rc = MF_OK;
        s->warm = 0;
    }
    mf_solver_free(t);
    return rc;
}

/* A cable held exactly its length apart (a buoy's riser written straight above its anchor, a
 * span between two points L apart): straight, it has no tension and no bending stiffness, and its
 * first tangent is singular. Started with its end a hair nearer (1e-4 of its length, slack: the
 * sagging start every other line gets), it is then balanced where it is held by Newton from there,
 * in four moves. */
static int start_nudged(mf_system *y, int l, mf_error *err)
{
    mf_solver *s = y->line[l];
    const mf_model *lm = s->m;
    const double *a = lm->start.position, *b = lm->end.position;
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double chord = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), L = lm->rod.length;
    if (!(lm->rod.EI == 0.0) || !(fabs(chord - L) <= 1e-6 * L) || lm->nattach > 0)
        return MF_ENOCONVERGE;
    const double nudge = 1e-4;
    mf_model *m = mf_model_copy(lm);
    if (!m) return MF_ENOMEM;
    for (int c = 0; c < 3; c++)
        m->end.position[c] = b[c] - nudge * d[c];
    mf_solver *t = mf_solver_alloc(m, err);
    mf_model_free(m);
    if (!t) return MF_ENOCONVERGE;
    int rc = solve_retrying(&t, err);
    s->total_iterations += t->total_iterations;
    if (rc == MF_OK && t->p.lay.ndof == s->p.lay.ndof) {
        memcpy(s->U, t->U, sizeof(double) * (size_t)s->p.lay.ndof);
        mf_record_clear(s);
        /* Back to where it is held: the end moved in quarters, a Newton each. */
        mf_model *mm = s->m;
        double held[3] = {b[0], b[1], b[2]};
        s->warm = 1;
        for (int k = 3; k >= 0 && rc == MF_OK; k--) {
            for (int c = 0; c < 3; c++)
                mm->end.position[c] = held[c] - nudge * 0.25 * k * d[c];
            int it = 0;
            double resid = 0.0;
            char why[256];
            rc = mf_solver_newton(s, 1.0, &it, &resid, why, sizeof why) == MF_OK ? MF_OK
                                                                                   : MF_ENOCONVERGE;
        }
        for (int c = 0; c < 3; c++)
            mm->end.position[c] = held[c];
        s->warm = 0;
    } else if (rc == MF_OK) {
        rc = MF_ENOCONVERGE;
    }
    mf_solver_free(t);
    return rc;
}

int mf_system_restart_line(mf_system *y, int l, double to[2][3])
{
    mf_solver *s = y->line[l];
    mf_model *m = mf_model_copy(s->m);
    if (!m) return MF_ENOMEM;
    memcpy(m->start.position, to[0], sizeof m->start.position);
    memcpy(m->end.position, to[1], sizeof m->end.position);
    mf_error err = {0};
    mf_solver *t = mf_solver_alloc(m, &err);
    mf_model_free(m);
    if (!t) return MF_ENOCONVERGE;
    int rc = solve_retrying(&t, &err);
    if (rc == MF_OK && t->p.lay.ndof == s->p.lay.ndof) {
        memcpy(s->U, t->U, sizeof(double) * (size_t)s->p.lay.ndof);
        int it = 0;
        double resid = 0.0;
        char why[256];
        s->warm = 1;
        rc = mf_solver_newton(s, y->lf, &it, &resid, why, sizeof why) == MF_OK ? MF_OK
                                                                               : MF_ENOCONVERGE;
        s->warm = 0;
    } else {
        rc = MF_ENOCONVERGE;
    }
    s->total_iterations += t->total_iterations;
    mf_solver_free(t);
    return rc;
}

int mf_system_start_line(mf_system *y, int l, mf_error *err)
{
    int rc = initial_line(y, l, err);
    if (rc != MF_ENOCONVERGE) return rc;
    mf_solver *s = y->line[l];
    mf_failure keep = s->failure;
    memcpy(s->U, s->U0, sizeof(double) * (size_t)s->p.lay.ndof);
    if (start_nudged(y, l, err) == MF_OK) {
        memset(&s->failure, 0, sizeof s->failure);
        s->converged = 1;
        return MF_OK;
    }
    s->failure = keep;
    return rc;
}

/* ---- the full load directly (system_impl.h, mf_system_full_load) ----------------------------- */

/* The converged state saved in (load) or put back from (!load) buf: q, then each line's U. */
static void state_copy(mf_system *y, double *buf, int load)
{
    double *p = buf;
    for (int l = -1; l < y->nline; l++) {
        size_t n = (size_t)(l < 0 ? y->nq : y->line[l]->p.lay.ndof);
        double *at = l < 0 ? y->q : y->line[l]->U, *to = l < 0 ? y->qstep : y->Ustep[l];
        memcpy(load ? p : to, load ? at : p, sizeof(double) * n);
        p += n;
    }
    if (!load) mf_system_restore_step(y);
}

/* The system balanced at lf from its state (the whole system's Newton, else the damped
 * iteration from the same start): MF_OK, else the state back where it was. */
static int balance_at(mf_system *y, double lf, int *its, double *resid, char *why, size_t len,
                      const char **kind)
{
    memcpy(y->qstep, y->q, sizeof(double) * (size_t)y->nq);
    for (int l = 0; l < y->nline; l++)
        memcpy(y->Ustep[l], y->line[l]->U, sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
    int it = 0, line_its = 0;
    int rc = mf_system_bordered(y, lf, NULL, &it, resid, why, len, kind);
    *its = it;
    y->total_iterations += it;
    if (rc == MF_ENOCONVERGE) {
        mf_system_restore_step(y);
        it = 0;
        y->damped_steps++;
        rc = mf_system_newton(y, lf, &it, &line_its, resid, why, len, kind);
        *its += it;
        y->total_iterations += it;
    }
    if (rc != MF_OK) mf_system_restore_step(y);
    return rc;
}

/* The full load from the converged state, recorded from step k (mf_system_full_load): MF_OK,
 * MF_ENOCONVERGE with the state and y->failure as they were, or another code. */
static int full_load(mf_system *y, int k, mf_error *err)
{
    int n = y->base->analysis.steps, rc = mf_system_apply(y, 0, 1.0, err);
    if (rc != MF_OK) return rc;
    mf_system_restore_step(y);
    char why[400] = "";
    const char *kind = "diverged";
    int its0 = 0;
    double resid = 0.0;
    rc = balance_at(y, 1.0, &its0, &resid, why, sizeof why, &kind);
    if (rc != MF_OK) return rc;
    memset(&y->failure, 0, sizeof y->failure);
    y->converged = 1;
    /* The states at load factors (n - 1) / n down to k / n (above the last step recorded: arc
     * length's may be past it), each from the one above; saved in falling load, the full load's
     * first. */
    size_t size = (size_t)y->nq;
    for (int l = 0; l < y->nline; l++)
        size += (size_t)y->line[l]->p.lay.ndof;
    double below = y->nstep > 0 ? y->steps[y->nstep - 1].load_factor : 0.0;
    int most = n > 1 ? n : 1, got = 1;
    double *buf = malloc(sizeof(double) * size * (size_t)most);
    int *its = malloc(sizeof(int) * (size_t)most);
    if (!buf || !its) {
        free(buf);
        free(its);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    its[0] = its0;
    state_copy(y, buf, 1);
    for (int j = n - 1; (double)j / n > below + 1e-12 && got < most; j--) {
        int it = 0;
        if (balance_at(y, (double)j / n, &it, &resid, why, sizeof why, &kind) != MF_OK) break;
        its[got] = it;
        state_copy(y, buf + size * (size_t)got++, 1);
    }
    /* Recorded in rising load: each put back and confirmed (converged: no iteration). */
    for (int i = got - 1; i >= 0 && rc == MF_OK; i--) {
        double lf = i == 0 ? 1.0 : (double)(n - i) / n;
        int it = 0, line_its = 0;
        state_copy(y, buf + size * (size_t)i, 0);
        rc = mf_system_newton(y, lf, &it, &line_its, &resid, why, sizeof why, &kind);
        if (rc == MF_ENOCONVERGE) mf_system_fail(y, 0, k + got - 1 - i, lf, kind, why);
        if (rc != MF_OK) break;
        int step = k + got - 1 - i;
        if (y->progress) y->progress(y->progress_ctx, 0, step, 0, its[i], resid, 1);
        rc = mf_system_record(y, 0, step, lf, lf, its[i] + it, (its[i] + it) * y->nline, resid);
    }
    free(buf);
    free(its);
    return rc;
}

int mf_system_full_load(mf_system *y, mf_error *err)
{
    int k = y->failure.step, rc = full_load(y, k, err);
    if (rc == MF_ENOCONVERGE) {
        size_t len = strlen(y->failure.reason);
        char from[40] = "the start";
        if (k > 1) snprintf(from, sizeof from, "step %d", k - 1);
        snprintf(y->failure.reason + len, sizeof y->failure.reason - len,
                 " (nor did the full load balance directly from %s: start the free points and "
                 "bodies nearer where the forces put them, or try analysis.control: arc_length)",
                 from);
    }
    return rc;
}

int mf_system_full_load_first(mf_system *y, mf_error *err)
{
    return full_load(y, 1, err);
}
