/* Load steps with automatic cut-back and increment regrowth (the seabed stiffness continuation is
 * seabed_start.c's),
 * the classification of a failure (docs/formulation.md §9, docs/reliability.md) and the stable
 * branch: a sub-step that lands on an unstable equilibrium from a stable one is cut back until
 * the crossing is bracketed, classified (bifurcation or limit point) and, at a bifurcation, left
 * along the critical mode (docs/stability.md "Path following"). The model in force for a
 * stage's sub-step is built afresh from the one before and the stage's keys. */
#include "solver/path.h"
#include "solver/arclength.h"
#include "solver/initial.h"
#include "solver/newton.h"
#include "solver/record.h"
#include "physics/hessian.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define QUICK_NEWTON 5      /* iterations of a sub-step easy enough to try a larger one */
#define LIMIT_FRACTION 0.02 /* a least stiffness this far below the path's largest: limit point */
#define WAYPOINT_BALANCE 1e-6 /* a sub-step short of the step's end: net force over load scale */
#define CROSSING_LEVELS 8   /* halvings of a step that bracket a stable-to-unstable crossing */
#define MAX_CROSSINGS 3     /* crossings handled in one step; past them the path goes on as is */
#define NEUTRAL_LOWEST 1e-6 /* |lowest eigenvalue| / its scale below it: a critical state */
#define PRECISION_CUTS 1       /* cut-backs of a step whose Newton ends at the balance's floor */

static double wall_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The model in force with the stage's keys at tau: a copy of s->m, its keys set, its graded
 * positions scaled with the length, validated. NULL with rc set when a rule refuses it. */
static mf_model *stage_model(const mf_solver *s, const mf_path *pa, double tau, int *rc,
                             mf_error *err)
{
    mf_model *next = mf_model_copy(s->m);
    if (!next) {
        *rc = mf_error_set(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    const double *v0 = pa->start_values;
    for (int k = 0; k < pa->st->nset; k++) {
        const mf_stage_set *set = &pa->st->set[k];
        int cnt = 0;
        double *x = mf_model_numeric(next, set->path, &cnt);
        if (!x || cnt != set->n) {
            *rc = mf_error_set(err, MF_EINTERNAL, "stage key %s", set->path);
            mf_model_free(next);
            return NULL;
        }
        /* Exactly the target at 1; past either end the line goes on (arc length's corrector
         * and differences step over them). */
        for (int i = 0; i < cnt; i++)
            x[i] = tau == 1.0 ? set->target[i] : v0[i] + tau * (set->target[i] - v0[i]);
        v0 += cnt;
    }
    mf_model_derive(next, err);
    mf_model_scale_positions(next, s->m->rod.length);
    *rc = mf_model_validate(next, err);
    if (*rc != MF_OK) {
        mf_model_free(next);
        return NULL;
    }
    return next;
}

int mf_path_apply(mf_solver *s, const mf_path *pa, double tau, double *lf, mf_error *err)
{
    if (pa->stage == 0) {
        *lf = pa->warm ? 1.0 : tau;
        for (int e = 0; e < s->p.nsupport; e++)
            for (int c = 0; c < 3; c++)
                s->p.end[e].target[c] = pa->start_target[e][c] +
                                        tau * (pa->final_target[e][c] - pa->start_target[e][c]);
        return MF_OK;
    }
    *lf = 1.0;
    double L_old = s->m->rod.length;
    int rc;
    mf_model *next = stage_model(s, pa, tau, &rc, err);
    if (!next) return rc;
    /* The recorded steps' stability and fields are those of the problem they converged on. */
    rc = mf_record_complete(s);
    if (rc != MF_OK) {
        mf_model_free(next);
        return rc;
    }
    if (s->m != s->base) mf_model_free(s->m);
    s->m = next;
    s->p.m = next;
    if (s->m->rod.length != L_old) {
        rc = mf_solver_remap(s, L_old, err);
        if (rc != MF_OK) return rc;
    }
    rc = mf_problem_refresh(&s->p, err);
    if (rc != MF_OK) return rc;
    /* Without friction the equilibrium has no memory: after a change of length, a line between
     * held points starts better from its analytic spans (laid or hanging) than from the old state
     * stretched over the new length. */
    if (s->m->rod.length != L_old && !(s->p.friction > 0.0) &&
        mf_initial_resolve(s->m) == MF_INITIAL_CATENARY) {
        rc = mf_initial_state(&s->p, s->m, 1.0, s->U, err);
        if (rc != MF_OK) return rc;
    }
    return mf_newton_set(s->nw, &s->p);
}

/* After every cut-back failed: what the last converged state (s->U, at path parameter done) says
 * about why. Its energy Hessian's smallest eigenvalue, against the largest any recorded step of
 * the run had: far below it, the path is at a limit point (the load cannot grow further along
 * it) or a bifurcation; negative, the path had gone through a bifurcation onto an unstable
 * branch. The reason gets the finding; Newton's own message stays in it. */
static void classify_failure(mf_solver *s, const mf_path *pa, double done)
{
    double lf;
    mf_error ignore;
    /* Before the first sub-step converged, the state is the starting shape, not an equilibrium:
     * nothing to say. */
    if (pa->stage == 0 && !(done > 0.0)) return;
    /* A stage that changes the length: the caller has put the model back at done's length
     * (back_to), so the apply below keeps the state at done on its own node set. */
    if (mf_path_apply(s, pa, done, &lf, &ignore) != MF_OK) return;
    if (mf_record_complete(s) != MF_OK) return; /* the margins of the steps so far */
    mf_stability now;
    if (mf_stability_check(&s->p, s->U, &now) != MF_OK) return;
    double best = now.margin;
    for (int k = 0; k < s->nstep; k++)
        if (s->steps[k].stable == 1 && s->steps[k].margin > best) best = s->steps[k].margin;
    size_t len = strlen(s->failure.reason);
    char *tail = s->failure.reason + len;
    size_t room = sizeof s->failure.reason - len;
    if (!now.stable) {
        s->failure.kind = "unstable_path";
        snprintf(tail, room,
                 "; the last converged equilibrium is unstable (the path went through a "
                 "bifurcation: perturb the model, e.g. a small transverse load, to follow a "
                 "stable branch)");
    } else if (now.margin < LIMIT_FRACTION * best) {
        s->failure.kind = "limit_point";
        snprintf(tail, room,
                 "; limit point: the stiffness of the least stiff mode fell to %.2g of its "
                 "largest along the path, so the load cannot grow further this way (snap-through "
                 "or buckling; load control cannot follow it)",
                 now.margin / best);
    }
}

/* The unstable start's last escape, when the perturbations along its least unstable mode did not
 * reach a stable state (a slack line compressed to a third of its length: Newton from the
 * perturbed line, whose tension unknowns are still the compression's, fails or falls back): the
 * model's catenary start (both ends held, with weight), converged at lf. MF_OK when that is a
 * stable equilibrium (s->U, *st, *full; *amp the largest distance of a node from Ub over L);
 * else s->U is Ub again and MF_RETRY. */
static int escape_to_catenary(mf_solver *s, double lf, const double *Ub, mf_stability *st,
                              int *full, double *amp, int *iterations, double *resid, char *why,
                              size_t whylen)
{
    int n = s->p.lay.ndof, it = 0;
    if (mf_initial_catenary(&s->p, s->m, lf, s->U) == MF_OK) {
        int rc = mf_solver_newton(s, lf, &it, resid, why, whylen);
        *iterations += it;
        if (rc == MF_OK && mf_path_stability(s, st, full) == 1) {
            *amp = mf_initial_escape_amplitude(&s->p, s->U, Ub);
            return MF_OK;
        }
    }
    memcpy(s->U, Ub, sizeof(double) * (size_t)n);
    return MF_RETRY;
}

/* An unstable start (docs/stability.md "Unstable starts"): the first sub-step of the static
 * stage, at tau (load factor lf), converged from the initial shape (in Usave) onto the unstable
 * equilibrium s->U, its check *esc. When the unloaded model does not hold the initial shape in a
 * stable equilibrium (a slack line started straight converges to the line compressed), no path
 * led there: the state is perturbed along its least unstable mode (the eigenvalue nearest zero
 * from below: the smoothest of a compressed string's, where the lowest is the finest the nodes
 * resolve) and re-converged as at a bifurcation (mf_path_switch_branch). When that reaches a stable
 * equilibrium, s->U holds it, *st and *full its check, and *escape says what was left;
 * otherwise s->U is as it came. *mu_start is the lowest eigenvalue of the relaxed unloaded state
 * when that is a stable equilibrium (INFINITY when decided by tension), NAN otherwise: the step
 * is then a path from it, to be followed (mf_path_advance). The Newton workspace's last
 * evaluation is at s->U. MF_OK or MF_ENOMEM. */
static int escape_start(mf_solver *s, const mf_path *pa, double tau, double lf,
                        const mf_stability *esc, mf_stability *st, int *full, mf_escape *escape,
                        double *mu_start, int *iterations, double *resid, char *why,
                        size_t whylen)
{
    int n = s->p.lay.ndof, it = 0;
    double lf0, r0, mu = 0.0, a = 0.0;
    double *buf = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    if (!buf) return MF_ENOMEM;
    double *phi = buf, *Ub = buf + n, *U0 = s->nw->Usave;
    mf_error ignore;
    memset(escape, 0, sizeof *escape);
    memcpy(Ub, s->U, sizeof(double) * (size_t)n);
    /* The initial shape relaxed under no load: a stable equilibrium there (a straight column)
     * makes the step a path from it, and its unstable end the path's, not the start's. */
    memcpy(s->U, U0, sizeof(double) * (size_t)n);
    int from_stable = mf_path_apply(s, pa, 0.0, &lf0, &ignore) == MF_OK &&
                      mf_solver_newton(s, lf0, &it, &r0, why, whylen) == MF_OK;
    *iterations += it;
    *mu_start = NAN;
    if (from_stable) {
        mf_stability st0;
        int full0;
        from_stable = mf_path_stability(s, &st0, &full0) == 1;
        if (from_stable) *mu_start = full0 ? st0.lowest : INFINITY;
    }
    int rc = mf_path_apply(s, pa, tau, &lf0, &ignore), by = -1;
    /* In this order: along the least unstable mode, the catenary start, the continuation in EI. */
    if (rc == MF_OK && !from_stable) {
        if (mf_stability_mode_nearest(&s->p, Ub, &mu, phi) == MF_OK && mu < 0.0 &&
            mf_path_switch_branch(s, lf, Ub, phi, st, full, &a, iterations, resid, why, whylen) ==
                MF_OK)
            by = MF_ESCAPE_MODE;
        else if (escape_to_catenary(s, lf, Ub, st, full, &a, iterations, resid, why, whylen) ==
                 MF_OK)
            by = MF_ESCAPE_CATENARY;
        else if (mf_initial_soft_escape(s, lf, Ub, &a, iterations, resid, why, whylen) == MF_OK &&
                 mf_path_stability(s, st, full) == 1)
            by = MF_ESCAPE_BENDING;
    }
    if (by >= 0) {
        *escape = (mf_escape){1, tau, esc->lowest, esc->negative, a, by};
    } else
        memcpy(s->U, Ub, sizeof(double) * (size_t)n);
    if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, lf, NULL);
    *resid = mf_solver_residual_norm(s, s->nw->R);
    why[0] = '\0';
    free(buf);
    return rc == MF_ENOMEM ? MF_ENOMEM : MF_OK;
}

/* The sub-step that landed at tau on the unstable s->U from the stable state at done (its
 * lowest eigenvalue mu_a, NAN when decided by tension): the bracket is narrow enough; its
 * crossing is recorded in *crit and, at a bifurcation, the path switched to a stable branch.
 * MF_OK (s->U stable, *stable_now = 1, or unstable with *stable_now = 0 when no stable branch
 * was found) or MF_ENOMEM. The Newton workspace's last evaluation is at s->U. */
static int cross(mf_solver *s, const mf_path *pa, double done, double tau, double lf, double mu_a,
                 const mf_stability *at_b, mf_critical *crit, mf_stability *st, int *full,
                 int *stable_now, int *iterations, double *resid, char *why, size_t whylen)
{
    int n = s->p.lay.ndof;
    double *buf = malloc(sizeof(double) * 4 * (size_t)(n > 0 ? n : 1));
    if (!buf) return MF_ENOMEM;
    double *phi = buf, *Ub = buf + n, *work = buf + 2 * n;
    memcpy(Ub, s->U, sizeof(double) * (size_t)n);
    mf_stability mode;
    *stable_now = 0;
    *st = *at_b;
    *full = 1;
    if (mf_stability_mode(&s->p, s->U, &mode, phi) != MF_OK) {
        free(buf);
        return mf_newton_evaluate(s->nw, &s->p, s->U, lf, NULL) == MF_ENOMEM ? MF_ENOMEM : MF_OK;
    }
    /* The crossing, interpolated linearly in the lowest eigenvalue over the bracket. */
    double mu_b = mode.lowest, f = isfinite(mu_a) && mu_a > mu_b ? mu_a / (mu_a - mu_b) : 1.0;
    crit->tau = done + f * (tau - done);
    crit->load_factor = pa->stage == 0 && !pa->warm ? crit->tau : 1.0;
    crit->kind = mf_path_crossing_kind(s, pa, done, tau, phi, work);
    crit->switched = 0;
    if (crit->kind == MF_CRITICAL_BIFURCATION) mf_chord_align_mode(&s->p, Ub, phi);
    if (crit->kind == MF_CRITICAL_BIFURCATION &&
        mf_path_switch_branch(s, lf, Ub, phi, st, full, NULL, iterations, resid, why, whylen) ==
            MF_OK) {
        crit->switched = 1;
        *stable_now = 1;
    } else {
        /* No stable branch found: the path goes on as load control gives it, unstable. */
        mf_newton_evaluate(s->nw, &s->p, s->U, lf, NULL);
        *resid = mf_solver_residual_norm(s, s->nw->R);
    }
    free(buf);
    return MF_OK;
}

/* Under analysis.control auto at a limit point: the stable state s->U at done is recorded as
 * step `step` (unless done is the step's start, the last recorded step already; with the
 * step's escaped start, if any), and the caller goes on by arc length from it (MF_PATH_ARC,
 * *arc_from = done). */
static int hand_to_arc(mf_solver *s, const mf_path *pa, int step, double tau0, double done,
                       int iterations, int cutbacks, const mf_escape *escape, double *arc_from,
                       mf_error *err)
{
    double lf;
    int rc = mf_path_apply(s, pa, done, &lf, err);
    if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, lf, NULL);
    if (rc != MF_OK) return rc == MF_RETRY ? mf_error_set(err, MF_EINTERNAL, "limit point") : rc;
    if (done > tau0) {
        rc = mf_record_add(s, pa->stage, step, lf, done, iterations, cutbacks, s->nw->norm);
        if (rc != MF_OK) return rc;
        s->steps[s->nstep - 1].escape = *escape;
    }
    *arc_from = done;
    return MF_PATH_ARC;
}

/* Back to the last converged state Usave at done, for a smaller sub-step. In a stage that
 * changes the length the model goes back to done's first (its node set is done's), so that the
 * next sub-step's remap starts from the length the state belongs to. */
static void back_to(mf_solver *s, const mf_path *pa, double done, const double *Usave,
                    int remaps)
{
    if (remaps) {
        double lf;
        mf_error ignore;
        mf_path_apply(s, pa, done, &lf, &ignore);
    }
    memcpy(s->U, Usave, sizeof(double) * (size_t)s->p.lay.ndof);
}

/* Whether the failed attempt ended at the balance's rounding floor (failure kind
 * precision_floor) for the second time in this step (*floors counts them). */
static int precision_floor_again(const mf_solver *s, int *floors)
{
    if (!s->failure.kind || strcmp(s->failure.kind, "precision_floor") != 0) return 0;
    return ++*floors > PRECISION_CUTS;
}

/* One recorded step: Newton from the last converged state at tau0 to tau1, cut back on failure
 * down to min_increment of the step. */
int mf_path_advance(mf_solver *s, const mf_path *pa, int step, int nsteps, double tau0,
                    double tau1, double *arc_from, mf_error *err)
{
    int n = s->p.lay.ndof;
    double *Usave = s->nw->Usave;
    double full = tau1 - tau0, done = tau0, inc = full, resid = 0.0, lf = 1.0;
    int total_it = 0, cutbacks = 0, rc = MF_OK, successes = 0, need = 2, grew = 0;
    char why[384] = "";
    /* The stable branch (analysis.control auto): from a stable recorded step on, every accepted
     * sub-step is checked, through a change of length too (its node set scales with it: a
     * cut-back goes back to the length of the state it restores). */
    int track = s->m->analysis.control == MF_CONTROL_AUTO && s->nstep > 0, crossings = 0;
    int remaps = 0, floors = 0;
    for (int k = 0; pa->stage > 0 && k < pa->st->nset; k++)
        if (mf_stage_key_changes_length(pa->st->set[k].path)) remaps = 1;
    if (track) track = mf_record_stable(s, s->nstep - 1) == 1;
    double mu_done = track ? s->steps[s->nstep - 1].lowest : NAN;
    /* Under auto a limit point hands the path to arc length (docs/stability.md). */
    int to_arc = track && mf_arc_possible(s, pa);
    mf_critical crit = {0};
    double inc_landing = 0.0; /* the increment that first landed unstable, while bracketing */
    mf_stability known;  /* the full check of the state at done, when known_ok */
    int known_ok = 0;
    /* The first sub-step from the initial shape (no equilibrium yet): an unstable landing is
     * escaped, except under plain load control. */
    int start =
        s->nstep == 0 && pa->stage == 0 && !pa->warm && s->m->analysis.control != MF_CONTROL_LOAD;
    mf_escape escape = {0};
    while (done < tau1 - 1e-14) {
        double tau = done + inc > tau1 ? tau1 : done + inc;
        memcpy(Usave, s->U, sizeof(double) * (size_t)n);
        double zb_done = s->p.zb; /* the converged state's seabed (a stage may move it) */
        /* The analytic start of the converged state, for the laid line's predictor. */
        double *laid = (done > 0.0 || pa->stage > 0) && !remaps
                           ? mf_path_seabed_shape(s, pa->stage == 0 && !pa->warm ? done : 1.0)
                           : NULL;
        rc = mf_path_apply(s, pa, tau, &lf, err);
        if (rc == MF_OK && s->p.lay.ndof != n)
            rc = mf_error_set(err, MF_EINTERNAL, "the unknowns changed in number");
        if (rc != MF_OK) free(laid);
        if (rc == MF_EINPUT) {
            /* A key moved on the way through a value the rules refuse (a tangent through zero,
             * a length rounding to zero): the steps so far stand, this one fails, honestly. */
            mf_solver_fail_at(s, pa->stage, step, lf, "invalid_state");
            snprintf(s->failure.reason, sizeof s->failure.reason,
                     "the stage moves the model "
                     "through an invalid state: %.400s",
                     err ? err->message : "invalid model");
            rc = MF_ENOCONVERGE;
            break;
        }
        if (rc != MF_OK) break;
        /* Seabed friction acts in the stages, against the slip since the last converged state
         * (the static solution is frictionless: it has no history to slip from). */
        if (pa->stage > 0 && s->p.friction > 0.0 &&
            mf_problem_friction_reference(&s->p, s->U) != MF_OK) {
            rc = MF_ENOMEM;
            free(laid); /* NULL: no predictor under friction */
            break;
        }
        int predicted = mf_path_seabed_predict(s, lf, laid) == MF_OK;
        free(laid);
        if (!predicted && !remaps) mf_solver_follow_seabed(s, zb_done);
        int it = 0;
        double t0 = wall_seconds();
        /* A sub-step short of the step's end is a way point, not a result: near a critical
         * state the rounding floor of a stiff rod's balance can pass the recorded steps' 1e-9
         * there (a 12 m spool, EI = 2e7, on 161 nodes at 0.054 of its weight), and cutting the
         * increment does not lower it. Way points are held to 1e-6; the step's end to 1e-9. */
        s->balance_tol = tau < tau1 - 1e-14 ? WAYPOINT_BALANCE : 0.0;
        rc = mf_solver_newton(s, lf, &it, &resid, why, sizeof why);
        if (rc == MF_RETRY && predicted) { /* again from the converged state */
            int again = 0;
            memcpy(s->U, Usave, sizeof(double) * (size_t)n);
            mf_solver_follow_seabed(s, zb_done);
            rc = mf_solver_newton(s, lf, &again, &resid, why, sizeof why);
            it += again;
        }
        if (rc == MF_RETRY && s->m->seabed.present) {
            memcpy(s->U, Usave, sizeof(double) * (size_t)n);
            if (!remaps) mf_solver_follow_seabed(s, zb_done);
            rc = mf_path_seabed_continuation(s, lf, &it, &resid, why, sizeof why);
        }
        if ((rc == MF_RETRY || rc == MF_ESINGULAR) && s->nstep == 0 && pa->stage == 0 &&
            !pa->warm && cutbacks == 0) {
            /* A soft rod's first step: the bending continuation (start_soft.c). */
            memcpy(s->U, Usave, sizeof(double) * (size_t)n);
            int soft = mf_initial_soft(s, lf, &it, &resid, why, sizeof why);
            if (soft != MF_RETRY) rc = soft;
        }
        s->balance_tol = 0.0;
        s->newton_seconds += wall_seconds() - t0;
        total_it += it;
        s->total_iterations += it;
        if (rc == MF_OK && start) {
            start = 0;
            int checked = 0;
            mf_stability first;
            if (mf_path_stability(s, &first, &checked) == 0) {
                it = 0;
                double mu_start = NAN;
                rc = escape_start(s, pa, tau, lf, &first, &known, &checked, &escape, &mu_start,
                                  &it, &resid, why, sizeof why);
                total_it += it;
                s->total_iterations += it;
                if (rc != MF_OK) break;
                if (!escape.present && !isnan(mu_start) &&
                    s->m->analysis.control == MF_CONTROL_AUTO &&
                    inc > full / (double)(1 << CROSSING_LEVELS)) {
                    /* The unloaded start is a stable equilibrium (a straight column): the first
                     * sub-step is a path from it, and its unstable landing a crossing, bracketed
                     * as from any stable step. */
                    track = 1;
                    to_arc = mf_arc_possible(s, pa);
                    mu_done = isfinite(mu_start) ? mu_start : NAN;
                    known_ok = 0;
                    inc_landing = inc;
                    back_to(s, pa, done, Usave, remaps);
                    cutbacks++;
                    inc *= 0.5;
                    continue;
                }
                if (escape.present) {
                    /* On a stable equilibrium now: the rest of the step is the stable branch's. */
                    track = s->m->analysis.control == MF_CONTROL_AUTO;
                    to_arc = track && mf_arc_possible(s, pa);
                    known_ok = checked;
                    mu_done = checked ? known.lowest : NAN;
                }
            }
        }
        if (rc == MF_OK && track) {
            mf_stability now;
            int checked = 0, stable = mf_path_stability(s, &now, &checked);
            if (stable == 0 && inc > full / (double)(1 << CROSSING_LEVELS)) {
                if (!(inc_landing > 0.0)) inc_landing = inc;
                /* Landed on an unstable equilibrium from a stable one: a jump to another branch
                 * or a crossing; a smaller increment tells which, and brackets the crossing. */
                if (grew && need < (1 << 20)) need *= 2;
                grew = successes = 0;
                back_to(s, pa, done, Usave, remaps);
                cutbacks++;
                inc *= 0.5;
                continue;
            }
            if (stable == 0) {
                int stable_now = 0;
                rc = cross(s, pa, done, tau, lf, mu_done, &now, &crit, &now, &checked, &stable_now,
                           &it, &resid, why, sizeof why);
                total_it += it;
                s->total_iterations += it;
                it = 0;
                if (rc != MF_OK) break;
                if (!stable_now && to_arc && crit.kind == MF_CRITICAL_LIMIT_POINT) {
                    back_to(s, pa, done, Usave, remaps);
                    return hand_to_arc(s, pa, step, tau0, done, total_it, cutbacks, &escape,
                                       arc_from, err);
                }
                if (!stable_now) {
                    /* No stable branch from here: the path goes on as plain load control takes
                     * it, from the stable state and with the increment that first landed
                     * unstable (not from next to the critical point, where the tangent is all
                     * but singular). */
                    back_to(s, pa, done, Usave, remaps);
                    inc = inc_landing > 0.0 ? inc_landing : inc;
                    inc_landing = 0.0;
                    track = known_ok = 0;
                    continue;
                }
                inc_landing = 0.0;
                if (++crossings >= MAX_CROSSINGS) track = 0;
            }
            known_ok = checked;
            if (checked) known = now;
            mu_done = checked ? now.lowest : NAN;
        } else
            known_ok = 0;
        if (rc == MF_OK) {
            done = tau;
            if (s->progress) s->progress(s->progress_ctx, pa->stage, step, nsteps, it, resid, 1);
            /* After a cut-back, `need` quick converged sub-steps in a row double the increment
             * again: a hard passage does not leave the rest of the step in its smallest pieces.
             * Each grown increment that fails doubles `need`, so that where the largest
             * increment that converges stays put, the attempts to exceed it thin out
             * (h, h, 2h failing, h, h, ... cost more than they saved: soak fault 06). */
            grew = 0;
            if (inc < full && it <= QUICK_NEWTON && ++successes >= need) {
                inc = fmin(2 * inc, full);
                successes = 0;
                grew = 1;
            }
            if (it > QUICK_NEWTON) successes = 0;
            continue;
        }
        if (rc == MF_ENOMEM) break;
        if (track && !remaps && isfinite(mu_done) && fabs(mu_done) <= NEUTRAL_LOWEST &&
            inc >= full / (double)(1 << CROSSING_LEVELS)) {
            /* Newton failed from a stable state that is itself critical (a recorded step exactly
             * at the critical load: its tangent is singular, and every smaller sub-step would
             * fail too, ending as a limit point): the crossing is there, and at a bifurcation
             * the switch starts from it, to the sub-step's load; when that finds no stable
             * state (a branch that folds soon after it: the clamped-pinned column's, at
             * 1.14 Pcr), again with each halved sub-step, down to the bracket's width. */
            mf_stability now;
            int checked = 0;
            back_to(s, pa, done, Usave, remaps);
            it = 0;
            rc = mf_path_cross_neutral(s, pa, done, tau, lf, Usave, &crit, &now, &checked, &it,
                                       &resid, why, sizeof why);
            total_it += it;
            s->total_iterations += it;
            if (rc == MF_ENOMEM) break;
            if (rc == MF_OK) {
                inc_landing = 0.0;
                if (++crossings >= MAX_CROSSINGS) track = 0;
                known_ok = checked;
                if (checked) known = now;
                mu_done = checked ? now.lowest : NAN;
                done = tau;
                continue;
            }
            /* Not switched there: the failed sub-step is cut back as any other (below). */
        }
        if (inc_landing > 0.0 && inc > full / (double)(1 << CROSSING_LEVELS)) {
            /* Newton failed while the crossing is bracketed: a smaller sub-step from the stable
             * state (past a fold close ahead, Newton from it has nothing to converge to). */
            back_to(s, pa, done, Usave, remaps);
            cutbacks++;
            inc *= 0.5;
            rc = MF_OK;
            continue;
        }
        if (inc_landing > 0.0 && to_arc) {
            /* ... down to the bracket's width: the stable path ends within it, at a fold that
             * arc length can follow. */
            back_to(s, pa, done, Usave, remaps);
            return hand_to_arc(s, pa, step, tau0, done, total_it, cutbacks, &escape, arc_from,
                               err);
        }
        if (inc_landing > 0.0) {
            /* Newton failed next to the crossing being bracketed (its tangent all but singular):
             * the search ends, and the path goes on as plain load control takes it. */
            back_to(s, pa, done, Usave, remaps);
            inc = inc_landing;
            inc_landing = 0.0;
            track = known_ok = 0;
            rc = MF_OK;
            continue;
        }
        if (precision_floor_again(s, &floors)) {
            /* A rounding floor of the balance does not fall with the increment: one cut (its
             * sub-step a way point, held to WAYPOINT_BALANCE) may pass it, more do not. */
            back_to(s, pa, done, Usave, remaps);
            mf_solver_fail_at(s, pa->stage, step, lf, NULL);
            snprintf(s->failure.reason, sizeof s->failure.reason,
                     "%s; a smaller increment does not lower that floor (cut %d times, not "
                     "further)",
                     why, cutbacks);
            rc = MF_ENOCONVERGE;
            break;
        }
        if (grew && need < (1 << 20)) need *= 2;
        grew = 0;
        successes = 0;
        back_to(s, pa, done, Usave, remaps);
        cutbacks++;
        inc *= 0.5;
        if (inc < s->min_increment * full) {
            mf_solver_fail_at(s, pa->stage, step, lf, NULL);
            snprintf(s->failure.reason, sizeof s->failure.reason,
                     "%s; the increment was cut %d times, down to %.3g of a step", why,
                     cutbacks - 1, 2 * inc / full);
            rc = MF_ENOCONVERGE;
            classify_failure(s, pa, done);
            if (to_arc && track && s->failure.kind && !strcmp(s->failure.kind, "limit_point")) {
                /* Load control cannot go on, arc length can: from the last converged state. The
                 * reason stays for arc length to complete, should it not find the way either. */
                s->failure.kind = NULL;
                return hand_to_arc(s, pa, step, tau0, done, total_it, cutbacks, &escape, arc_from,
                                   err);
            }
            break;
        }
        rc = MF_OK;
    }
    if (rc != MF_OK) {
        /* Leave the model as the last converged state had it. */
        double lf_done;
        mf_error ignore;
        if (done > tau0 || pa->stage == 0) mf_path_apply(s, pa, done, &lf_done, &ignore);
        return rc;
    }
    rc = mf_record_add(s, pa->stage, step, lf, tau1, total_it, cutbacks, resid);
    if (rc != MF_OK) return rc;
    s->steps[s->nstep - 1].critical = crit;
    s->steps[s->nstep - 1].escape = escape;
    if (known_ok) mf_record_set_stability(s, s->nstep - 1, &known);
    return MF_OK;
}

