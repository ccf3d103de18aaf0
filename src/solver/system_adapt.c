/* Adaptive nodes of a system (system.h mf_system_adapt_run; docs/accuracy.md "Adaptive nodes of a
 * system"): with discretization.tolerance on the system (copied into every line without a
 * discretization of its own) or on a line, the whole system is solved, each such line's error
 * estimate is read at every recorded step with its ends held where the system put them, and
 * while one misses its tolerance that line gets the node set a one-line pass would place for it
 * (adapt.c), and the system is solved again. A line's error moves the points and bodies it
 * holds, and they move the other lines' ends: only a whole solve has every line's estimate of the
 * same equilibrium, so each pass is one. A pass after the first starts each step from the pass
 * before's (its points and bodies, its lines' states carried over by arc length) where the path
 * does not matter (warm_possible), else from the system's start. */
#include "solver/adapt.h"
#include "solver/estimate.h"
#include "solver/record.h"
#include "solver/system.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A line converges when its estimate is below STALL times the last pass's (adapt.c's rule). */
#define STALL 0.5

/* One line's standing after a pass. */
typedef struct {
    double tol;    /* its tolerance; 0: not adapted */
    double ratio;  /* its largest estimate over the tolerance (HUGE_VAL: none honest) */
    double est[3]; /* the largest position, tension, reactions estimate over the steps */
    int resolved;  /* its touchdowns have their spacing */
    int met;
    double last;   /* the ratio of the pass before (HUGE_VAL: none) */
    int stalled;   /* passes in a row that did not lower it by 1 / STALL */
} line_pass;

static int total_nodes(const mf_system *y)
{
    int n = 0;
    for (int l = 0; l < y->nline; l++)
        n += y->line[l]->p.basis->nnodes;
    return n;
}

/* Every adapted line's estimates at every recorded step, and its standing into lp (lines without
 * a tolerance are met). The lines are independent given their recorded steps: estimated side by
 * side (OpenMP), as the system moves them. MF_OK or a negative code. */
static int check_lines(mf_system *y, line_pass *lp)
{
    int rc = MF_OK;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) reduction(min : rc) if (y->nline >= 2)
#endif
    for (int l = 0; l < y->nline; l++) {
        line_pass *a = &lp[l];
        a->est[0] = a->est[1] = a->est[2] = NAN;
        a->ratio = 0.0;
        a->resolved = a->met = 1;
        if (!(a->tol > 0.0)) continue;
        mf_solver *s = y->line[l];
        int lrc = MF_OK;
        for (int k = 0; k < s->nstep && lrc == MF_OK; k++)
            lrc = mf_record_complete_step(s, k, MF_RECORD_NODES | MF_RECORD_ESTIMATE);
        if (lrc != MF_OK) {
            rc = lrc < rc ? lrc : rc; /* (the codes are negative) */
            continue;
        }
        a->ratio = mf_adapt_ratio(s, a->tol, a->est, &a->resolved);
        a->met = a->ratio <= 1.0 && a->resolved;
    }
    return rc;
}

/* A pass's rank: its worst line's ratio, a line whose touchdowns are not yet resolved ranking
 * just above its tolerance (as a one-line pass). */
static double rank_of(const mf_system *y, const line_pass *lp)
{
    double r = 0.0;
    for (int l = 0; l < y->nline; l++)
        if (lp[l].tol > 0.0) r = fmax(r, lp[l].resolved ? lp[l].ratio : fmax(lp[l].ratio, 1.0 + 1e-9));
    return r;
}

/* The system model of the next pass: y's, with each unmet line on the node set a one-line pass
 * places for it (the others keep theirs). NULL with *code MF_OK and the reason in note when no
 * set can be placed; NULL with *code MF_ENOMEM. */
static mf_model *next_model(const mf_system *y, const line_pass *lp, int pass, char *note,
                            size_t len, int *code)
{
    *code = MF_OK;
    mf_model *m = mf_model_copy(y->base);
    if (!m) {
        *code = MF_ENOMEM;
        return NULL;
    }
    for (int l = 0; l < y->nline; l++) {
        if (lp[l].met) continue;
        double *at = NULL;
        int n = mf_adapt_next_nodes(y->line[l], lp[l].ratio, lp[l].tol, pass == 1, &at);
        if (n <= 0 || n > MF_ADAPT_MAX_NODES) {
            free(at);
            mf_model_free(m);
            if (n < 0) *code = MF_ENOMEM;
            else if (n == 0)
                snprintf(note, len, "line %s: no monitor could be read (fewer than 5 nodes)",
                         y->base->line[l].name);
            else
                snprintf(note, len, "line %s: the next node set would pass %d nodes, the cap",
                         y->base->line[l].name, MF_ADAPT_MAX_NODES);
            return NULL;
        }
        mf_system_line_nodes(m, l, at, n);
    }
    return m;
}

void mf_system_line_nodes(mf_model *m, int l, double *at, int n)
{
    /* The line's own discretization from now on: these nodes, no tolerance (the loop holds it),
     * nothing to grade. */
    mf_discretization *d = &m->line[l].disc;
    free(d->positions);
    d->positions = at;
    d->nodes = n;
    d->nodes_given = 1;
    d->refine_nodes = n;
    free(d->refine);
    d->refine = NULL;
    d->nrefine = 0;
    d->has_tolerance = 0;
    m->line[l].line_disc = 1;
}

/* ---- a pass from the pass before ------------------------------------------------------------
 */

/* Whether every recorded step of y can be solved again from y's own on other node sets
 * (docs/accuracy.md "Adaptive nodes of a system"): the static stage alone, each step a load
 * step's (at k / n: no arc length's points, no snap-through), no line under seabed friction (its
 * slip depends on the path), every line's state recorded at each. The equilibrium at a load
 * factor is then one whatever the path to it, and the step's of the pass before is a start next
 * to it. */
static int warm_possible(const mf_system *y)
{
    const mf_model *m = y->base;
    int n = m->analysis.steps;
    if (m->nstage > 0 || n < 1 || y->nstep != n) return 0;
    for (int k = 0; k < n; k++) {
        const mf_sys_step *st = &y->steps[k];
        if (st->stage != 0 || st->step != k + 1 || st->snap_from ||
            st->load_factor != (double)(k + 1) / n)
            return 0;
    }
    for (int l = 0; l < y->nline; l++) {
        const mf_solver *s = y->line[l];
        const mf_seabed *bed = &m->line[l].seabed;
        if ((bed->present && bed->friction > 0) || s->nstep != n) return 0;
        for (int k = 0; k < n; k++)
            if (!s->steps[k].U || s->steps[k].nU < s->p.lay.ndof) return 0;
    }
    return 1;
}

/* Step k of y again on t's node sets (the same model but the lines' nodes): the points and bodies
 * where y's step put them, each line's state carried over to its new nodes by arc length
 * (mf_estimate_carry), then the damped iteration at the step's load factor (mf_system_newton:
 * each line balanced at its held ends by its own Newton first, which the carried state, not an
 * equilibrium of the new nodes, needs; the whole-system Newton from it took up to 25 iterations
 * on a laid line's moved touchdown), and the step recorded. MF_OK, MF_ENOCONVERGE, or another
 * negative code. */
static int warm_step(mf_system *t, const mf_system *y, int k, mf_error *err)
{
    const mf_sys_step *st = &y->steps[k];
    int rc = mf_system_apply(t, 0, st->stage_parameter, err);
    if (rc != MF_OK) return rc;
    memcpy(t->q, st->q, sizeof(double) * (size_t)t->nq);
    for (int l = 0; l < t->nline; l++) {
        mf_solver *s = t->line[l];
        rc = mf_estimate_carry(&y->line[l]->p, y->line[l]->steps[k].U, &s->p, s->U);
        if (rc != MF_OK) return mf_error_set(err, rc, "out of memory");
        t->pred_ok[l] = 0;
        memcpy(t->Ustep[l], s->U, sizeof(double) * (size_t)s->p.lay.ndof);
    }
    t->lin_valid = 0;
    mf_system_hold_lines(t);
    memcpy(t->qstep, t->q, sizeof(double) * (size_t)t->nq);
    int its = 0, line_its = 0;
    double resid = 0.0;
    char why[400] = "";
    const char *kind = "diverged";
    t->damped_steps++;
    rc = mf_system_newton(t, st->load_factor, &its, &line_its, &resid, why, sizeof why, &kind);
    t->total_iterations += its;
    if (rc != MF_OK) return rc;
    if (t->progress) t->progress(t->progress_ctx, 0, st->step, 0, its, resid, 1);
    return mf_system_record(t, 0, st->step, st->load_factor, st->stage_parameter, its, line_its,
                            resid);
}

/* t (allocated on y's model but the lines' nodes, no step yet) solved at each of y's steps
 * (warm_possible(y)) from y's state there: MF_OK, MF_ENOCONVERGE (a step did not converge, or
 * the last is unstable when that is not allowed: the caller then solves from the start, which
 * says why), or another negative code with err filled. */
static int warm_run(mf_system *t, const mf_system *y, mf_error *err)
{
    t->lf = 1.0;
    for (int k = 0; k < y->nstep; k++) {
        int rc = warm_step(t, y, k, err);
        if (rc != MF_OK) return rc;
    }
    if (t->steps[t->nstep - 1].stable == 0 && !t->base->analysis.allow_unstable)
        return MF_ENOCONVERGE;
    return MF_OK;
}

/* What solve y cost, added to work (mf_system.adapt_work): its outer iterations, and the lines'
 * own: their starts' (the one-line stepper's) and those within the system's steps. */
static void count_work(const mf_system *y, int work[3])
{
    work[0] += y->total_iterations;
    for (int l = 0; l < y->nline; l++)
        work[1] += y->line[l]->total_iterations;
    for (int k = 0; k < y->nstep; k++)
        work[1] += y->steps[k].line_iterations;
}

/* The solve of a pass on model m: from y's steps where it can (warm_run), else (or
 * when that fails) from the start as mf_system_run. *tp the new system (NULL when m cannot be
 * discretized, scratch saying why); the solve's code. */
static int solve_pass(const mf_system *y, const mf_model *m, mf_system **tp, mf_error *scratch,
                      int work[3])
{
    int warm = !y->adapt_cold && warm_possible(y);
    for (int attempt = warm ? 0 : 1; attempt < 2; attempt++) {
        mf_system *t = mf_system_alloc(m, scratch);
        *tp = t;
        if (!t) return scratch->code ? scratch->code : MF_EINPUT;
        t->progress = y->progress;
        t->progress_ctx = y->progress_ctx;
        t->adapt_cold = y->adapt_cold;
        int rc = attempt == 0 ? warm_run(t, y, scratch) : mf_system_run(t, scratch);
        if (attempt == 0 && rc == MF_OK) work[2]++;
        if (attempt == 1 || rc != MF_ENOCONVERGE) return rc;
        count_work(t, work); /* (a warm start that failed, counted: from the start) */
        mf_system_free(t);
        *tp = NULL;
        memset(scratch, 0, sizeof *scratch);
    }
    return MF_EINPUT; /* (not reached) */
}

/* The adapt reports of the kept pass: the system's (every line's nodes, the worst estimate) and
 * each adapted line's own. */
static void report(mf_system *y, const line_pass *lp, int passes, double tol, int met,
                   const char *note)
{
    mf_adapt_report *r = &y->adapt;
    memset(r, 0, sizeof *r);
    r->passes = passes;
    r->nodes = total_nodes(y);
    r->tolerance = tol;
    r->met = met;
    r->estimate[0] = r->estimate[1] = r->estimate[2] = NAN;
    snprintf(r->note, sizeof r->note, "%s", met ? "" : note);
    for (int l = 0; l < y->nline; l++) {
        if (!(lp[l].tol > 0.0)) continue;
        mf_adapt_report *a = &y->line[l]->adapt;
        memset(a, 0, sizeof *a);
        a->passes = passes;
        a->nodes = y->line[l]->p.basis->nnodes;
        a->tolerance = lp[l].tol;
        a->met = lp[l].met;
        for (int q = 0; q < 3; q++) {
            a->estimate[q] = lp[l].est[q];
            if (isfinite(lp[l].est[q]))
                r->estimate[q] = isnan(r->estimate[q]) ? lp[l].est[q] : fmax(r->estimate[q], lp[l].est[q]);
        }
        if (!a->met) snprintf(a->note, sizeof a->note, "%.199s", note);
    }
}

int mf_system_adapt_run(mf_system **yp, mf_error *err)
{
    mf_system *y = *yp;
    int nl = y->nline, any = 0;
    line_pass *lp = calloc((size_t)nl, sizeof *lp), *kept = calloc((size_t)nl, sizeof *kept);
    if (!lp || !kept) {
        free(lp);
        free(kept);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    /* The tolerance: the system's, the smallest of the lines' where it has none of its own. */
    double tol = y->base->disc.has_tolerance ? y->base->disc.tolerance : HUGE_VAL;
    for (int l = 0; l < nl; l++) {
        const mf_discretization *d = &y->base->line[l].disc;
        lp[l].tol = d->has_tolerance ? d->tolerance : 0.0;
        lp[l].last = HUGE_VAL;
        if (lp[l].tol > 0.0) {
            any = 1;
            if (!y->base->disc.has_tolerance) tol = fmin(tol, lp[l].tol);
        }
    }
    int rc = mf_system_run(y, err);
    int work[3] = {0, 0, 0};
    count_work(y, work);
    memcpy(y->adapt_work, work, sizeof work);
    if (!any) {
        free(lp);
        free(kept);
        return rc;
    }
    char note[200] = "";
    if (rc != MF_OK) {
        snprintf(note, sizeof note, "the solve on the starting nodes failed");
        for (int l = 0; l < nl; l++)
            lp[l].met = 0;
        report(y, lp, 1, tol, 0, note);
        free(lp);
        free(kept);
        return rc;
    }
    /* The kept pass: the smallest rank so far (a pass may come out worse than the one before). */
    mf_system *best = y;
    double best_rank = HUGE_VAL;
    int passes = 0, met = 0;
    for (int pass = 1;; pass++) {
        rc = check_lines(y, lp);
        if (rc != MF_OK) {
            rc = mf_error_set(err, rc, "the error estimate of a system's line: out of memory");
            break;
        }
        passes = pass;
        double rank = rank_of(y, lp);
        if (y == best || rank <= best_rank) {
            if (best != y) mf_system_free(best);
            best = y;
            best_rank = rank;
            memcpy(kept, lp, sizeof *lp * (size_t)nl);
        }
        met = rank <= 1.0;
        if (met) break;
        /* A line that twice did not halve its estimate: refining does not reach it. */
        int stuck = -1;
        for (int l = 0; l < nl; l++) {
            line_pass *a = &lp[l];
            if (a->met) continue;
            int converging = !(a->ratio > STALL * a->last);
            a->stalled = converging ? 0 : a->stalled + 1;
            if (isfinite(a->ratio)) a->last = a->ratio;
            if (a->stalled >= 2 && stuck < 0) stuck = l;
        }
        if (stuck >= 0) {
            snprintf(note, sizeof note,
                     "line %.40s: the estimate stalls: two passes (the last on %d nodes) did not "
                     "lower it by %g, an error that refining does not reduce",
                     y->base->line[stuck].name, y->line[stuck]->p.basis->nnodes, 1.0 / STALL);
            break;
        }
        if (pass == MF_ADAPT_MAX_PASSES) {
            snprintf(note, sizeof note, "%d passes made, the cap", pass);
            break;
        }
        int code = MF_OK;
        mf_model *m = next_model(y, lp, pass, note, sizeof note, &code);
        if (!m) {
            if (code != MF_OK) rc = mf_error_set(err, code, "out of memory");
            break;
        }
        mf_error scratch;
        memset(&scratch, 0, sizeof scratch);
        mf_system *t = NULL;
        int trc = solve_pass(y, m, &t, &scratch, work);
        mf_model_free(m);
        if (t) count_work(t, work);
        if (trc == MF_ENOMEM) {
            mf_system_free(t);
            rc = mf_error_set(err, MF_ENOMEM, "out of memory");
            break;
        }
        if (trc != MF_OK) {
            /* The finer pass failed: the best converged one is kept, honestly flagged. */
            if (t)
                snprintf(note, sizeof note,
                         "the solve on adapted nodes (%d in all) failed at stage %d step %d (%s)",
                         total_nodes(t), t->failure.stage, t->failure.step,
                         t->failure.kind ? t->failure.kind : "diverged");
            else
                snprintf(note, sizeof note, "the adapted nodes could not be discretized (%.100s)",
                         scratch.message);
            mf_system_free(t);
            break;
        }
        if (y != best) mf_system_free(y);
        y = t;
    }
    if (y != best) mf_system_free(y);
    *yp = best;
    memcpy(best->adapt_work, work, sizeof work);
    if (rc == MF_OK) report(best, kept, passes, tol, met, note);
    /* The points' and bodies' own estimate, of the kept pass. */
    if (rc == MF_OK && mf_system_estimate(best, err) == MF_ENOMEM) rc = MF_ENOMEM;
    free(lp);
    free(kept);
    return rc;
}
