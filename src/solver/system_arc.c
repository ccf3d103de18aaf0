/* A system's path by arc length (analysis.control: arc_length; docs/systems.md "Arc length"):
 * the parameter of the forces on the points and bodies is an unknown beside the free
 * coordinates, and each step goes a length ds along the path in (q / L, p), predicted along the
 * tangent (A dq/dp = -dG/dp at the converged state) and corrected on the hyperplane normal to
 * it by the bordered Newton (system_bordered.c). p is the load factor in the static stage and
 * the stage parameter in a later stage that changes only those forces and the held positions of
 * points and bodies (both linear in it: the held coordinates move with p along the path), or
 * keys of its lines too (a pay-out: line_keys below). p may fall past a limit point and rise
 * again; the stage ends with a step at p = 1. The corrector's first iteration, from the
 * converged state, is the tangent predictor with the lines' responses to their ends' moves; where
 * the path rises steeply in p far from a limit (no limit ahead), a step whose whole-system
 * Newton fails (a touchdown moving along a laid leg) is solved as load control solves a load
 * step at the predicted p, and later ones by the same backoff as load control's. */
#include "solver/arclength.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ARC_CAP 50        /* steps at most, times analysis.steps */
#define ARC_MIN (1.0 / 1024) /* the least ds, times the first */
#define ARC_GROW 1.5      /* ds after a quick corrector (at most QUICK iterations) */
#define ARC_MAX 4.0       /* the largest ds, times the first */
#define QUICK 4
#define ARC_DTAU 1e-5     /* the central difference's half step in p of a stage of line keys */
#define STEEP 0.5         /* the least tangent's p component of a step load control may solve, */
#define STIFF 0.5         /* and the least stiffness's least fraction of its largest there */
#define ARC_OUTER 8       /* a point's corrections with the model put in force again, at most */

/* The length scale of the coordinates: the longest line. */
static double length_scale(const mf_system *y)
{
    double L = 0.0;
    for (int l = 0; l < y->nline; l++)
        L = fmax(L, y->base->line[l].rod.length);
    return L > 0.0 ? L : 1.0;
}

/* The unit tangent (tq on the free coordinates, the held ones' motion dh, or zero, on the
 * others; tl) at the converged state whose tangent A y->A holds, oriented along the last one
 * (dot > 0; at the start, lf rising): A_ff dq/dp = -dG/dp = -(the applied forces' change + A_fh
 * dh). The norm is of the free coordinates and p. MF_OK or MF_ESINGULAR. */
static int tangent(mf_system *y, double Lref, const double *dh, const double *prev_q,
                   double prev_l, double *tq, double *tl)
{
    double *b = y->work + (size_t)y->nq * y->nq + 2 * (size_t)y->nq;
    for (int k = 0; k < y->nfree; k++) {
        b[k] = -y->applied[y->free_index[k]];
        for (int j = 0; dh && j < y->nq; j++)
            b[k] -= y->A[(size_t)y->free_index[k] * y->nq + j] * dh[j];
    }
    if (mf_system_solve_free(y, y->A, b) != MF_OK) return MF_ESINGULAR;
    for (int i = 0; i < y->nq; i++)
        tq[i] = dh ? dh[i] : 0.0;
    double norm = 1.0;
    for (int k = 0; k < y->nfree; k++) {
        tq[y->free_index[k]] = b[k];
        norm += (b[k] / Lref) * (b[k] / Lref);
    }
    norm = sqrt(norm);
    double dot = 1.0 / norm * prev_l, sign;
    for (int i = 0; i < y->nq; i++)
        dot += tq[i] / norm * prev_q[i] / (Lref * Lref);
    sign = dot < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < y->nq; i++)
        tq[i] *= sign / norm;
    *tl = sign / norm;
    return MF_OK;
}

/* Whether stage g moves keys of its lines (lines.N.KEY; begun: y->lstage holds them). */
static int line_keys(const mf_system *y, int g)
{
    const mf_stage *st = &y->base->stage[g - 1];
    for (int j = 0; j < st->nset; j++)
        if (!strncmp(st->set[j].path, "lines.", 6)) return 1;
    return 0;
}

int mf_system_stage_arc_ok(const mf_system *y, int g)
{
    if (g < 1 || g > y->base->nstage) return 0;
    const mf_stage *st = &y->base->stage[g - 1];
    /* A line's keys: where the line's own arc length could follow them (its nodes move
     * continuously with a change of length, no seabed friction: mf_arc_possible), every line's
     * state is a smooth function of p at given ends, and the stage is followed as below. */
    for (int l = 0; y->lstage && l < y->nline; l++)
        if (y->lstage[l].st.nset > 0 && !mf_arc_possible(y->line[l], &y->lstage[l].path)) return 0;
    if (line_keys(y, g) && !y->lstage) return 0;
    for (int j = 0; j < st->nset; j++) {
        const char *path = st->set[j].path;
        size_t n = strlen(path);
        if (!strncmp(path, "lines.", 6)) continue;
        if (strncmp(path, "points.", 7) != 0 && strncmp(path, "bodies.", 7) != 0) return 0;
        int force = n >= 7 + 6 && strcmp(path + n - 6, ".force") == 0;
        int position = n >= 7 + 9 && strcmp(path + n - 9, ".position") == 0;
        if (!force && !position) return 0;
    }
    return st->nset > 0;
}

/* Stage g of loads and positions written as the static stage is, at its parameter tau: y->applied
 * the change of the forces over the stage and y->weight the weights plus their values at its
 * start, so that G = lines + tau applied + weight and the stage parameter takes the load
 * factor's place; dh[nq] the held coordinates' change over the stage (zero on free ones), *moves
 * whether any is not zero. y->m the model at tau; mf_system_apply puts the stage's own back. */
static int stage_as_path(mf_system *y, int g, double tau, double *dh, int *moves, mf_error *err)
{
    int nq = y->nq;
    size_t n = (size_t)(nq > 0 ? nq : 1);
    double *end = malloc(sizeof(double) * 3 * n);
    if (!end) return mf_error_set(err, MF_ENOMEM, "out of memory");
    double *q_end = end + n, *start = end + 2 * n;
    int rc = mf_system_apply(y, g, 1.0, err);
    if (rc == MF_OK) {
        memcpy(end, y->applied, sizeof(double) * (size_t)nq);
        memcpy(q_end, y->q, sizeof(double) * (size_t)nq);
        rc = mf_system_apply(y, g, 0.0, err);
    }
    if (rc == MF_OK) {
        memcpy(start, y->applied, sizeof(double) * (size_t)nq);
        for (int i = 0; i < nq; i++)
            dh[i] = y->free_[i] ? 0.0 : q_end[i] - y->q[i];
        rc = mf_system_apply(y, g, tau, err);
    }
    *moves = 0;
    for (int i = 0; rc == MF_OK && i < nq; i++) {
        y->weight[i] += start[i];
        y->applied[i] = end[i] - start[i];
        *moves |= dh[i] != 0.0;
    }
    free(end);
    return rc;
}

/* Stage g of line keys at p = tau, written as the static stage is: the model in force at tau, every
 * line balanced there at the points' and bodies' coordinates (the held ones where tau puts
 * them), and y->applied, y->weight such that G(q, lf) = G_tau(q) + (lf - tau) dG/dp, dG/dp the
 * central difference at the same free coordinates over tau ± ARC_DTAU of the whole force on
 * each coordinate with the lines balanced (what the stage does to it: the lines' new lengths and
 * node sets, the forces, the held coordinates). A corrector at the model of tau is then Newton
 * on the path linearized in p about tau, and the model put in force again at the corrected p
 * (ARC_OUTER) closes it on the path itself. MF_OK, MF_ENOCONVERGE (a line does not balance) or
 * another code. */
static int tau_linear(mf_system *y, int g, double tau, int balance, mf_error *err)
{
    int nq = y->nq, it = 0, failed = -1, stable = -1, rc = MF_OK;
    size_t nk = (size_t)9 * (size_t)y->npt + (size_t)36 * (size_t)y->nbody + 1;
    double *Gp = malloc(sizeof(double) * (4 * (size_t)nq + nk)), lowest = NAN;
    if (!Gp) return mf_error_set(err, MF_ENOMEM, "out of memory");
    double *Gm = Gp + nq, *force = Gp + 2 * nq, *q = Gp + 3 * nq, *K = Gp + 4 * nq;
    char why[256];
    memcpy(q, y->q, sizeof(double) * (size_t)nq);
    /* At tau + h, tau - h, then tau itself: its lines balanced (their forces and end stiffness:
     * the tangent) when `balance`, else as the model's remap leaves them, for a corrector. */
    static const int sides[3] = {1, -1, 0};
    for (int k = 0; k < 3 && rc == MF_OK; k++) {
        int side = sides[k];
        double *G = side > 0 ? Gp : side < 0 ? Gm : force;
        memcpy(y->q, q, sizeof(double) * (size_t)nq);
        rc = mf_system_apply(y, g, tau + side * ARC_DTAU, err);
        if (side == 0 && !balance) break;
        if (rc == MF_OK) rc = mf_system_lines_move(y, y->q, &it, why, sizeof why, &failed);
        if (rc == MF_OK) rc = mf_system_stiffness(y, G, K, &lowest, &stable);
        for (int i = 0; rc == MF_OK && i < nq; i++)
            G[i] += y->applied[i] + y->weight[i];
    }
    for (int i = 0; rc == MF_OK && i < nq; i++) {
        double d = (Gp[i] - Gm[i]) / (2.0 * ARC_DTAU);
        y->weight[i] += y->applied[i] - tau * d;
        y->applied[i] = d;
    }
    free(Gp);
    return rc == MF_EINPUT ? MF_ENOCONVERGE : rc;
}

/* The corrector of a stage of line keys (tau_linear): the bordered Newton on the path linearized
 * about the model's p, the model put in force again at the corrected p, until p stays (to
 * 1e-10), at most ARC_OUTER times; arc->lf then the model's p. The first time the lines are
 * balanced at the predicted point (a start as load control's); after that they are left as the
 * model's remap puts them, so that the bordered Newton iterates and converges past its
 * tolerance (from lines balanced there it could accept the state as it stands, the force left
 * on the points up to its tolerance: 5e-8 of the load on the truss paid in). */
static int line_keys_correct(mf_system *y, int g, mf_system_arc *arc, int *iterations,
                             double *resid, char *why, size_t whylen, const char **kind,
                             mf_error *err)
{
    double tau = arc->lf;
    for (int k = 0;; k++) {
        int rc = tau_linear(y, g, tau, k == 0, err), it = 0;
        if (rc == MF_ENOCONVERGE) {
            snprintf(why, whylen, "a line does not balance at stage parameter %.6g", tau);
            *kind = "diverged";
        }
        if (rc != MF_OK) return rc;
        arc->lf = tau;
        rc = mf_system_bordered(y, 0.0, arc, &it, resid, why, whylen, kind);
        *iterations += it;
        if (rc != MF_OK) return rc;
        if (fabs(arc->lf - tau) <= 1e-10) {
            arc->lf = tau;
            return MF_OK;
        }
        if (k + 1 >= ARC_OUTER) {
            snprintf(why, whylen,
                     "the stage parameter did not settle in %d corrections with the model put "
                     "in force again (last change %.3g)",
                     ARC_OUTER, arc->lf - tau);
            *kind = "diverged";
            return MF_ENOCONVERGE;
        }
        tau = arc->lf;
    }
}

/* Back to the last converged step at p = lf: in a stage of line keys its model first (the lines'
 * node sets are lf's), then applied and weight written about it again. There the state must
 * balance again as it did, to the bordered Newton's tolerance on the points and bodies (10 x
 * analysis.tolerance; the truss paid in comes back to 1e-11 of its load scale): else the return
 * is a failure (why), not a start. (It was not so while read_model left the weights' horizontal
 * components as the linearizations before had written them: the buoy's rope paid out 250 -> 280
 * m came back with 1.2e5 N on the buoy, issue 13.) */
static int restore_at(mf_system *y, int g, int lk, double lf, char *why, size_t whylen,
                      mf_error *err)
{
    if (lk) {
        int rc = mf_system_apply(y, g, lf, err);
        if (rc != MF_OK) return rc;
    }
    mf_system_restore_step(y);
    int rc = lk ? tau_linear(y, g, lf, 1, err) : MF_OK;
    if (rc != MF_OK || !lk) return rc;
    mf_system_residual(y, lf, 1, y->G);
    double norm = mf_system_free_norm(y, y->G);
    if (norm <= 10.0 * y->m->analysis.tolerance) return MF_OK;
    snprintf(why, whylen,
             "the last converged step of the stage does not balance again with its lines put back "
             "(residual %.3g of the load scale): arc length cannot go back to it",
             norm);
    return MF_ENOCONVERGE;
}

/* The point of a step solved as load control solves a load step (system.c, advance) at the
 * predicted p, `target`: from the converged state at lf (the held coordinates moved with p), the
 * damped iteration that keeps every line balanced (system_newton.c). The whole system's Newton on
 * the hyperplane does not converge quadratically where a seabed contact moves along a laid leg
 * during the step (docs/systems.md, *Laid legs*), and load control's step answers it there; the
 * path rises steeply enough in p for a load step (the caller's test), and the equilibrium found
 * is taken only within ds of the predicted point q_p (the path's point at that p, not another
 * branch's). MF_OK, MF_ENOCONVERGE (why, kind) or another code. */
static int load_corrector(mf_system *y, double lf, double target, const double *dh,
                          const double *q_p, double Lref, double ds, int *iterations,
                          double *resid, char *why, size_t whylen, const char **kind)
{
    mf_system_restore_step(y);
    for (int i = 0; dh && i < y->nq; i++)
        y->q[i] += (target - lf) * dh[i];
    int it = 0, line_it = 0;
    y->damped_steps++;
    int rc = mf_system_newton(y, target, &it, &line_it, resid, why, whylen, kind);
    *iterations += it;
    if (rc != MF_OK) return rc;
    double d = 0.0;
    for (int k = 0; k < y->nfree; k++) {
        int i = y->free_index[k];
        d += pow((y->q[i] - q_p[i]) / Lref, 2);
    }
    if (!(sqrt(d) <= ds)) {
        snprintf(why, whylen,
                 "the load step's equilibrium at %.6g is %.3g from the predicted point, farther "
                 "than the arc step %.3g",
                 target, sqrt(d), ds);
        *kind = "diverged";
        return MF_ENOCONVERGE;
    }
    return MF_OK;
}

/* Whether the last step of stage `stage` is far from a limit: stable, its least stiffness of the
 * free coordinates at least STIFF of the largest along the stage so far (a limit ahead shows as
 * that stiffness falling: mf_system_arc_resume's test, LIMIT_FRACTION). */
static int far_from_limit(const mf_system *y, int stage)
{
    const mf_sys_step *last = y->nstep > 0 ? &y->steps[y->nstep - 1] : NULL;
    if (!last || last->stage != stage || last->stable != 1 || !isfinite(last->lowest)) return 0;
    double best = 0.0;
    for (int k = 0; k < y->nstep; k++)
        if (y->steps[k].stage == stage && y->steps[k].stable == 1 && isfinite(y->steps[k].lowest))
            best = fmax(best, y->steps[k].lowest);
    return last->lowest >= STIFF * best;
}

/* The steps of stage `stage` recorded so far. */
static int steps_in_stage(const mf_system *y, int stage)
{
    int n = 0;
    for (int k = 0; k < y->nstep; k++)
        n += y->steps[k].stage == stage;
    return n;
}

/* The path of stage `stage` (0, or a later one written by stage_as_path) by arc length in
 * its parameter p, each converged point a step, the last at p = 1: from the start (p_start 0:
 * in the static stage the first step by load control; in a later stage from the state it
 * begins in), or from the converged state at p_start, recorded first. dh: the held
 * coordinates' motion per unit of p (a stage of positions), or NULL. */
static int arc_path(mf_system *y, int stage, double p_start, const double *dh, mf_error *err)
{
    int nq = y->nq, rc = MF_OK, lk = stage > 0 && line_keys(y, stage);
    int steps = stage == 0 ? y->base->analysis.steps : y->base->stage[stage - 1].steps;
    double Lref = length_scale(y);
    double *buf = calloc(4 * (size_t)(nq > 0 ? nq : 1), sizeof(double));
    if (!buf) return MF_ENOMEM;
    double *tq = buf, *prev_q = buf + nq, *q_p = buf + 2 * nq, *n = buf + 3 * nq;
    double lf = 0.0, prev_l = 1.0, ds0 = 1.0 / steps, ds = ds0, tl = 1.0;
    char why[400] = "";
    const char *kind = "diverged";
    int it = 0;
    double resid = 0.0;
    /* The load factor a step records: the stage parameter's in the static stage, 1 after. */
#define LOAD_OF(p) (stage == 0 ? (p) : 1.0)
    /* Static stage from the start: the applied forces and weights of the model, and the first
     * step by load control, as the load steps take it (the lines balanced where they were put,
     * the forces on the points and bodies at ds0; the whole system's Newton, else the damped
     * iteration, else a soft seabed first: mf_system_run's first step). A heavy catenary's
     * points and bodies move far in it under their own weights and buoyancy (they do not grow
     * with p): the whole system's Newton alone diverges there (the buoy of tests/test_system.c
     * sinks 47 m). Its converged linearization gives the first tangent. Otherwise from a
     * converged state (auto, after load control; a later stage's start): linearized there
     * again. */
    if (stage == 0) rc = mf_system_apply(y, 0, 0.0, err);
    int advanced = rc == MF_OK && stage == 0 && !(p_start > 0.0);
    if (advanced) {
        rc = mf_system_advance(y, 0, 1, 0.0, ds0, 0.0, ds0, err);
        if (rc == MF_ENOCONVERGE && mf_system_seabed_start(y, y->failure.load_factor) == MF_OK) {
            memset(&y->failure, 0, sizeof y->failure);
            y->converged = 1;
            rc = mf_system_advance(y, 0, 1, 0.0, ds0, 0.0, ds0, err);
        }
    }
    if (rc != MF_OK) {
        free(buf);
        return rc;
    }
    lf = p_start > 0.0 || stage > 0 ? p_start : ds0;
    if (!advanced) rc = mf_system_bordered(y, lf, NULL, &it, &resid, why, sizeof why, &kind);
    if (rc != MF_OK) {
        mf_system_fail(y, stage, steps_in_stage(y, stage) + 1, LOAD_OF(lf), kind, why);
        free(buf);
        return rc;
    }
    y->total_iterations += it;
    /* The first step, or the state handed over (the last stable one before the limit, as a
     * one-line auto records it); a later stage's start is its last stage's last step. */
    int step = steps_in_stage(y, stage);
    const mf_sys_step *prev = y->nstep > 0 ? &y->steps[y->nstep - 1] : NULL;
    int again = prev && prev->stage == stage && prev->stage_parameter == lf;
    if (lf > 0.0 && !again)
        rc = mf_system_record(y, stage, ++step, LOAD_OF(lf), lf, it, it * y->nline, resid);
    if (rc != MF_OK || !(lf < 1.0)) {
        free(buf);
        return rc;
    }
    mf_system_tangent(y, 1, y->A);
    /* A stage of line keys from a state handed over next to a limit (auto): the first step no
     * longer than the last one recorded in the stage (the tangent's estimate of a step is far
     * too long there; the truss paid in under 100 N jumped from its upright limit to the
     * inverted side in one step of 1/steps). */
    if (lk && y->nstep >= 2 && y->steps[y->nstep - 1].stage == stage &&
        y->steps[y->nstep - 2].stage == stage) {
        const mf_sys_step *a = &y->steps[y->nstep - 1], *b = &y->steps[y->nstep - 2];
        double d = pow(a->stage_parameter - b->stage_parameter, 2);
        for (int i = 0; i < nq; i++)
            if (y->free_[i]) d += pow((a->q[i] - b->q[i]) / Lref, 2);
        if (d > 0.0 && sqrt(d) < ds) ds = sqrt(d);
    }
    /* The snap-through: the largest parameter before it falls (the limit), the last stable
     * step before it, and the first stable step after it at or past that parameter. */
    double lf_top = lf;
    int folded = 0, from = -1, first = step, sized = 0;
    while (rc == MF_OK) {
        if (step - first >= ARC_CAP * steps) {
            snprintf(why, sizeof why,
                     "arc length took %d steps without reaching the %s (%s %.4g)", step - first,
                     stage == 0 ? "full load" : "stage's end", stage == 0 ? "load factor" :
                     "stage parameter", lf);
            mf_system_fail(y, stage, step + 1, LOAD_OF(lf), "diverged", why);
            rc = MF_ENOCONVERGE;
            break;
        }
        if (tangent(y, Lref, dh, prev_q, prev_l, tq, &tl) != MF_OK) {
            mf_system_fail(y, stage, step + 1, LOAD_OF(lf), "singular_tangent",
                           "the system's tangent is singular along the arc-length path");
            rc = MF_ENOCONVERGE;
            break;
        }
        /* From the stage's start, the first step as long along the tangent as a load step of
         * 1/steps is in p (the length scale L can be short against the coordinates' motion). */
        if (!sized && !(p_start > 0.0) && tl >= STEEP) ds = ds0 = ds0 / tl;
        sized = 1;
        memcpy(y->qstep, y->q, sizeof(double) * (size_t)nq);
        for (int l = 0; l < y->nline; l++)
            memcpy(y->Ustep[l], y->line[l]->U,
                   sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
        /* The last step lands on p = 1 by load control once the path would pass it. */
        int last = tl > 0.0 && lf + ds * tl >= 1.0 - 1e-12;
        it = 0;
        int predicted = 0; /* the corrector's first iteration was the predictor (not counted) */
        mf_system_arc arc = {q_p, n, 0.0, tl, 0.0, dh, 0.0};
        double target = last ? 1.0 : lf + ds * tl, along = last ? (1.0 - lf) / tl : ds;
        for (int i = 0; i < nq; i++)
            q_p[i] = y->q[i] + along * tq[i];
        /* A step load control may solve; the whole system's Newton skipped after it failed
         * (backoff). */
        int steep = !lk && tl >= STEEP && far_from_limit(y, stage);
        int skip = steep && y->skip_bordered > 0;
        if (skip) {
            /* load control's step, below */
        } else if (last) {
            /* The held coordinates where p = 1 puts them. */
            for (int i = 0; dh && i < nq; i++)
                y->q[i] += (1.0 - lf) * dh[i];
            if (dh) mf_system_hold_lines(y);
            if (lk) rc = tau_linear(y, stage, 1.0, 1, err);
            if (rc == MF_OK)
                rc = mf_system_bordered(y, 1.0, NULL, &it, &resid, why, sizeof why, &kind);
        } else {
            for (int i = 0; i < nq; i++)
                n[i] = y->free_[i] ? tq[i] / (Lref * Lref) : 0.0;
            arc.lf_p = arc.lf = target;
            /* From the converged state at the predicted p, the corrector's first iteration is
             * the tangent predictor itself, the lines' responses to their ends' moves with it
             * (its linearization is the converged one: the correction lies along the tangent
             * and keeps p). A stage of line keys or positions starts at the predicted point. */
            if (lk || dh) {
                memcpy(y->q, q_p, sizeof(double) * (size_t)nq);
                y->lin_valid = 0;
                mf_system_hold_lines(y);
            }
            if (lk)
                rc = line_keys_correct(y, stage, &arc, &it, &resid, why, sizeof why, &kind, err);
            else
                rc = mf_system_bordered(y, 0.0, &arc, &it, &resid, why, sizeof why, &kind);
            predicted = !lk && !dh;
        }
        if (steep) mf_system_backoff(y, skip, rc);
        if (steep && (skip || rc == MF_ENOCONVERGE)) {
            rc = load_corrector(y, lf, target, dh, q_p, Lref, ds, &it, &resid, why, sizeof why,
                                &kind);
            if (rc == MF_OK) arc.lf = target;
            predicted = 0;
        }
        y->total_iterations += it;
        if (rc == MF_ENOCONVERGE) {
            rc = restore_at(y, stage, lk, lf, why, sizeof why, err);
            if (rc != MF_OK) break;
            ds *= 0.5;
            if (ds < ARC_MIN * ds0) {
                char message[512];
                snprintf(message, sizeof message,
                         "%s; arc length cut its step down to %.3g of the first", why, ds / ds0);
                mf_system_fail(y, stage, step + 1, LOAD_OF(lf), kind, message);
                rc = MF_ENOCONVERGE;
                break;
            }
            /* The restored state's linearization is gone: make it again. */
            rc = mf_system_bordered(y, lf, NULL, &it, &resid, why, sizeof why, &kind);
            if (rc == MF_OK) mf_system_tangent(y, 1, y->A);
            continue;
        }
        if (rc != MF_OK) break;
        if (!last && arc.lf > 1.0) {
            /* Past the end: back, and land on it by load control. */
            rc = restore_at(y, stage, lk, lf, why, sizeof why, err);
            ds = (1.0 - lf) / tl;
            if (rc == MF_OK)
                rc = mf_system_bordered(y, lf, NULL, &it, &resid, why, sizeof why, &kind);
            if (rc == MF_OK) mf_system_tangent(y, 1, y->A);
            continue;
        }
        double lf_new = last ? 1.0 : arc.lf;
        if (lf_new < -1.0 && y->base->analysis.control == MF_CONTROL_AUTO) {
            /* Back past the stage's start by more than the whole stage instead of coming back
             * (in the static stage, the loads reversed beyond their full value): the
             * equilibrium the system jumps to at the limit is not on this path. */
            if (restore_at(y, stage, lk, lf, why, sizeof why, err) == MF_ENOMEM) {
                rc = MF_ENOMEM;
                break;
            }
            snprintf(why, sizeof why,
                     "arc length over the limit at %s %.6g finds no stable equilibrium on the "
                     "path (it went back to %s %.3g)",
                     stage == 0 ? "load factor" : "stage parameter", lf_top,
                     stage == 0 ? "load factor" : "stage parameter", lf_new);
            mf_system_fail(y, stage, step + 1, LOAD_OF(lf), "limit_point", why);
            rc = MF_ENOCONVERGE;
            break;
        }
        for (int i = 0; i < nq; i++)
            prev_q[i] = tq[i];
        prev_l = tl;
        if (!folded && lf_new < lf) {
            folded = 1;
            for (int k = y->nstep - 1; k >= 0 && from < 0; k--)
                if (y->steps[k].stable == 1) from = k;
        }
        lf = lf_new;
        lf_top = folded ? lf_top : fmax(lf_top, lf);
        rc = mf_system_record(y, stage, ++step, LOAD_OF(lf), lf, it, it * y->nline, resid);
        if (rc == MF_OK && folded && from >= 0 && lf >= lf_top &&
            y->steps[y->nstep - 1].stable == 1) {
            y->steps[y->nstep - 1].snap_from = from + 1;
            y->steps[y->nstep - 1].snap_load_factor = lf_top;
            from = -2; /* one snap-through recorded */
        }
        if (rc != MF_OK || last) break;
        if (it - predicted <= QUICK) ds = fmin(ARC_GROW * ds, ARC_MAX * ds0);
        /* A stage of line keys: dG/dp at the new point (the lines linearized there again). */
        if (lk) rc = tau_linear(y, stage, lf, 1, err);
        if (rc == MF_ENOCONVERGE) {
            mf_system_fail(y, stage, step + 1, LOAD_OF(lf), "diverged",
                           "a line does not balance at the stage parameter of the last step");
            break;
        }
        if (rc != MF_OK) break;
        /* The converged linearization is the next tangent's (the record leaves it). */
        mf_system_tangent(y, 1, y->A);
    }
    /* A failure on the way back (the restored state's linearization or its lines, the landing
     * on p = 1) leaves the loop without its record: said where, as every other failure is. */
    if (rc == MF_ENOCONVERGE && y->converged)
        mf_system_fail(y, stage, step + 1, LOAD_OF(lf), kind,
                       why[0] ? why : "a line does not balance at the last converged step");
#undef LOAD_OF
    free(buf);
    return rc;
}

int mf_system_arc_static(mf_system *y, double lf_start, mf_error *err)
{
    return arc_path(y, 0, lf_start, NULL, err);
}

/* Stage g of loads and positions from the converged state at tau (its start: 0), then the
 * stage's own model back in force where the path got to (1, or the last converged point after a
 * failure). */
static int arc_stage_from(mf_system *y, int g, double tau, mf_error *err)
{
    double *dh = malloc(sizeof(double) * (size_t)(y->nq > 0 ? y->nq : 1));
    if (!dh) return mf_error_set(err, MF_ENOMEM, "out of memory");
    int moves = 0, rc = MF_OK;
    if (line_keys(y, g)) {
        /* Keys of its lines: the model at each p (tau_linear), the held coordinates with it. */
        rc = mf_system_apply(y, g, tau, err);
        if (rc == MF_OK) rc = tau_linear(y, g, tau, 1, err);
        if (rc == MF_ENOCONVERGE) {
            char why[96];
            snprintf(why, sizeof why, "a line does not balance at stage parameter %.6g", tau);
            mf_system_fail(y, g, steps_in_stage(y, g) + 1, 1.0, "diverged", why);
        }
    } else
        rc = stage_as_path(y, g, tau, dh, &moves, err);
    if (rc == MF_OK) rc = arc_path(y, g, tau, moves ? dh : NULL, err);
    free(dh);
    if (rc != MF_OK && rc != MF_ENOCONVERGE) return rc;
    double at = y->nstep > 0 && y->steps[y->nstep - 1].stage == g
                    ? y->steps[y->nstep - 1].stage_parameter
                    : tau;
    int back = mf_system_apply(y, g, at, err);
    return rc != MF_OK ? rc : back;
}

int mf_system_arc_stage(mf_system *y, int g, mf_error *err)
{
    return arc_stage_from(y, g, 0.0, err);
}

#define LIMIT_FRACTION 0.1 /* the least stiffness below this of the path's largest: a limit */

int mf_system_arc_resume(mf_system *y, mf_error *err)
{
    int g = y->failure.stage;
    double lf = g == 0 ? y->failure.load_factor : y->fail_parameter;
    if (!(lf > 0.0 || g > 0) || y->nstep == 0 || y->nfree == 0) return MF_ENOCONVERGE;
    double best = 0.0;
    for (int k = 0; k < y->nstep; k++)
        if (y->steps[k].stable == 1 && isfinite(y->steps[k].lowest))
            best = fmax(best, y->steps[k].lowest);
    size_t nk = (size_t)9 * (size_t)y->npt + (size_t)36 * (size_t)y->nbody + 1;
    double *force = malloc(sizeof(double) * ((size_t)y->nq + nk)), lowest = NAN;
    if (!force) return mf_error_set(err, MF_ENOMEM, "out of memory");
    int stable = -1;
    int rc = mf_system_stiffness(y, force, force + y->nq, &lowest, &stable);
    free(force);
    if (rc != MF_OK) return rc;
    if (!(stable == 1 && lowest < LIMIT_FRACTION * best)) return MF_ENOCONVERGE;
    if (g > 0 && !mf_system_stage_arc_ok(y, g)) {
        /* A limit ahead in a stage of a line's keys (a pay-out) or others: refused, said so. */
        size_t len = strlen(y->failure.reason);
        snprintf(y->failure.reason + len, sizeof y->failure.reason - len,
                 " (a limit point ahead at stage parameter %.6g: arc length follows a later "
                 "stage only when it changes nothing but the forces and positions of points "
                 "and bodies)",
                 lf);
        y->failure.kind = "limit_point";
        return MF_ENOCONVERGE;
    }
    /* Load control's failure is answered by arc length, or replaced by its own. */
    char was[sizeof y->failure.reason];
    snprintf(was, sizeof was, "%s", y->failure.reason);
    memset(&y->failure, 0, sizeof y->failure);
    y->converged = 1;
    rc = g == 0 ? arc_path(y, 0, lf, NULL, err) : arc_stage_from(y, g, lf, err);
    if (rc == MF_ENOCONVERGE) {
        size_t len = strlen(y->failure.reason);
        snprintf(y->failure.reason + len, sizeof y->failure.reason - len,
                 " (arc length from %s %.6g, where load control stopped: %.200s)",
                 g == 0 ? "load factor" : "stage parameter", lf, was);
    }
    return rc;
}
