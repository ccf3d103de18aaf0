/* Pseudo-arclength continuation (arclength.h), the stepper. The path is the curve R(U, τ) = 0 in
 * the unknowns and the stage parameter; from a point (U0, τ0) with the unit tangent (t, t_τ) the
 * next one is the corrector's at the arc length Δs along it (arclength_corrector.c: the augmented
 * system, bordered). <x, y> = Σ w_i x_i y_i over the position and slope unknowns, each in
 * unknown units (positions over L) and w_i = 1/N their count: a root mean square, so that Δs
 * means the same at any node count and in any units; τ is dimensionless. Δs is halved on a
 * failed point and grown after a quick one. Where t_τ changes sign between two points the path
 * passed a limit point (a fold in τ): it is located by regula falsi on t_τ along the arc. */
#include "solver/arclength_impl.h"
#include "solver/newton.h"
#include "solver/path.h"
#include "solver/record.h"
#include "physics/chord.h"
#include "physics/hessian.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ARC_QUICK 4          /* corrector iterations of a point easy enough to grow Δs */
#define ARC_GROW 1.5         /* the growth then */
#define ARC_POINTS 50        /* points per step of the stage before an honest failure */
#define ARC_MIN_FRACTION (1.0 / 1024.0) /* smallest Δs, of the first */
#define ARC_GROW_CAP 8.0     /* largest Δs, of the first */
#define ARC_FOLD_ITER 12     /* regula falsi iterations locating a fold */
#define ARC_GUARD 8          /* halvings of Δs that tell a jump to an unstable branch from a
                                crossing on the path */
/* A state switched to under a near symmetry that is turned by more than this (rad) from the
 * loads' plane is settled in it. */
#define NEAR_TURN 1e-6
#define ARC_GUARDED 3        /* stable-to-unstable transitions so told, at most per path: past
                                them the lowest eigenvalue is taken to hover at zero within its
                                accuracy (the pinned elastica past its ends' crossing on 641
                                nodes flipped `stable` from point to point, each flip cut Δs, and
                                the path stalled in 500 points short of its end) */

void mf_arc_free(mf_arc *a)
{
    if (!a) return;
    free(a->w);
    free(a);
}

int mf_stage_key_changes_length(const char *path)
{
    const char *tail = strrchr(path, '.');
    return !strcmp(path, "rod.length") ||
           (!strncmp(path, "rod.segments.", 13) && tail && !strcmp(tail, ".length"));
}

int mf_arc_possible(const mf_solver *s, const mf_path *pa)
{
    const mf_model *m = s->m;
    /* Nodes that move continuously with the length: evenly spread over one segment, or graded
     * positions scaled with it (mf_model_scale_positions); not the per-segment counts of several
     * segments (they jump), attachments' or refinement's nodes. */
    int continuous = (m->nprop <= 1 || m->disc.positions) && m->nattach == 0 &&
                     m->disc.nrefine == 0;
    for (int k = 0; pa->stage > 0 && k < pa->st->nset; k++)
        if (mf_stage_key_changes_length(pa->st->set[k].path) && !continuous) return 0;
    return !(s->p.friction > 0.0);
}


/* The fold between the last point (t_τ = a->t_tau) and the one at arc length a->ds (t_τ =
 * f_hi, of the other sign): regula falsi (Illinois) on t_τ(σ), each σ a corrector from the last
 * point and its tangent. *tau_fold gets τ where t_τ is nearest zero (τ is extreme there, so it
 * is known far better than σ). The accepted point is a->Ua at tau_acc; s->U is left there and the
 * problem in force at it. */
static int locate_fold(mf_solver *s, const mf_path *pa, mf_arc *a, double f_hi, double tau_acc,
                       double *tau_fold, double *lf_fold, mf_error *err)
{
    double lo = 0.0, f_lo = a->t_tau, hi = a->ds, best = fabs(f_hi), lf;
    *tau_fold = fabs(f_lo) < fabs(f_hi) ? a->tau0 : tau_acc;
    if (fabs(f_lo) < fabs(f_hi)) best = fabs(f_lo);
    int side = 0;
    char why[256];
    for (int k = 0; k < ARC_FOLD_ITER && hi - lo > 1e-10 * a->ds; k++) {
        double sig = hi - f_hi * (hi - lo) / (f_hi - f_lo), tau, resid, f;
        int it;
        if (!(sig > lo && sig < hi)) sig = 0.5 * (lo + hi);
        int rc = mf_arc_correct(s, pa, a, a->t, a->t_tau, sig, &tau, &lf, &it, &resid, why,
                                sizeof why, err);
        if (rc == MF_OK) rc = mf_arc_tangent(s, pa, a, tau, &f, err);
        if (rc == MF_ENOMEM) return rc;
        if (rc != MF_OK) break;
        if (fabs(f) < best) {
            best = fabs(f);
            *tau_fold = tau;
        }
        if (f * f_lo > 0.0) {
            lo = sig;
            f_lo = f;
            if (side == -1) f_hi *= 0.5;
            side = -1;
        } else {
            hi = sig;
            f_hi = f;
            if (side == 1) f_lo *= 0.5;
            side = 1;
        }
        if (best < 1e-12) break;
    }
    *lf_fold = pa->stage == 0 && !pa->warm ? *tau_fold : 1.0;
    int rc = mf_arc_apply(s, pa, a, tau_acc, a->Ua, &lf, err);
    return rc == MF_ENOMEM ? rc : MF_OK;
}

/* The weighted scaled distance between two states. */
static double distance(const mf_arc *a, const double *x, const double *y)
{
    double v = 0.0;
    for (int i = 0; i < a->n; i++)
        v += a->w[i] * (x[i] - y[i]) * (x[i] - y[i]);
    return sqrt(v);
}

int mf_arc_begin(mf_solver *s, const mf_path *pa, double tau, int nsteps, mf_arc **out,
                 mf_error *err)
{
    int n = s->p.lay.ndof;
    mf_arc *a = calloc(1, sizeof *a);
    double *buf = malloc(sizeof(double) * 10 * (size_t)(n > 0 ? n : 1));
    if (!a || !buf) {
        free(a);
        free(buf);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    a->n = n;
    a->w = buf;
    a->t = buf + n;
    a->U0 = buf + 2 * n;
    a->ra = buf + 3 * n;
    a->rb = buf + 4 * n;
    a->rp = buf + 5 * n;
    a->Ua = buf + 6 * n;
    a->tn = buf + 7 * n;
    a->keep = buf + 8 * n;
    a->keep_lo = buf + 9 * n;
    /* The norm: every unknown in its unit (colscale), the tension unknowns left out (they follow
     * the shape), a mean over the rest. */
    for (int i = 0; i < n; i++)
        a->w[i] = s->nw->colscale[i] * s->nw->colscale[i];
    for (int k = 0; k < s->p.basis->nscal; k++)
        a->w[s->p.lay.scal_dof[k]] = 0.0;
    int nv = n - s->p.basis->nscal;
    for (int i = 0; i < n; i++)
        a->w[i] /= (double)(nv > 0 ? nv : 1);
    memcpy(a->U0, s->U, sizeof(double) * (size_t)n);
    a->tau0 = tau;
    a->cap = ARC_POINTS * (nsteps > 0 ? nsteps : 1);
    a->from = -1;
    a->stable = s->nstep > 0 ? mf_record_stable(s, s->nstep - 1) : -1;
    /* The first tangent points toward τ increasing. */
    a->t_tau = 1.0;
    memset(a->t, 0, sizeof(double) * (size_t)n);
    double t_tau;
    int rc = mf_arc_tangent(s, pa, a, tau, &t_tau, err);
    if (rc != MF_OK) {
        mf_arc_free(a);
        if (rc == MF_ENOMEM) return mf_error_set(err, MF_ENOMEM, "out of memory");
        return mf_error_set(err, MF_ENOCONVERGE, "no tangent to the path at stage parameter %g",
                            tau);
    }
    memcpy(a->t, a->tn, sizeof(double) * (size_t)n);
    a->t_tau = t_tau;
    /* One step's length along the tangent, or the last recorded step's when shorter (next to a
     * limit point the tangent's is far too long). */
    double step = 1.0 / (double)(nsteps > 0 ? nsteps : 1);
    a->ds = step / fmax(t_tau, 1e-12);
    int k = s->nstep - 1;
    if (k >= 1 && s->steps[k].stage == pa->stage && s->steps[k - 1].stage == pa->stage &&
        s->steps[k - 1].nU >= n) {
        double d = distance(a, s->steps[k].U, s->steps[k - 1].U);
        d = sqrt(d * d + pow(s->steps[k].stage_parameter - s->steps[k - 1].stage_parameter, 2));
        if (d > 0.0 && d < a->ds) a->ds = d;
    }
    a->ds_max = fmin(ARC_GROW_CAP * a->ds, step / fmax(t_tau, 1e-12));
    a->ds_min = ARC_MIN_FRACTION * a->ds;
    *out = a;
    return MF_OK;
}

/* The snap-through bookkeeping of the point just recorded as record k (stable: 1, 0, -1),
 * after the fold test. */
static void snap_track(mf_solver *s, mf_arc *a, int k, double tau, int stable)
{
    if (!a->fold) return;
    if (stable == 0 && !a->unstable_seen) a->negative = s->steps[k].negative;
    if (stable == 0) a->unstable_seen = 1;
    if (stable == 1 && a->unstable_seen && tau >= a->tau_fold) {
        mf_snap *sn = &s->steps[k].snap;
        sn->present = 1;
        sn->from_step = a->from;
        sn->to_step = k;
        sn->tau = a->tau_fold;
        sn->load_factor = a->lf_fold;
        a->fold = 0;
    }
}

/* The stability of the state s->U on the problem in force: 1, 0 or -1 (not known); *full and
 * *st the full check when one was made (not for a rod in tension everywhere). */
static int point_stability(mf_solver *s, mf_stability *st, int *full)
{
    *full = 0;
    if (mf_record_taut(&s->p, s->U)) return 1;
    if (mf_stability_check(&s->p, s->U, st) != MF_OK) return -1;
    *full = 1;
    return st->stable;
}

/* Where a failure of step `step` is: the stage, the step, the last point's load factor. */
static void failure_at(mf_solver *s, const mf_path *pa, const mf_arc *a, int step)
{
    mf_solver_fail_at(s, pa->stage, step, pa->stage == 0 && !pa->warm ? a->tau0 : 1.0, NULL);
}

/* The failure of a point after every cut of the arc length: the state back at the last point. */
static int arc_failed(mf_solver *s, const mf_path *pa, mf_arc *a, int step, int cutbacks,
                      const char *why, mf_error *err)
{
    double lf;
    failure_at(s, pa, a, step);
    snprintf(s->failure.reason, sizeof s->failure.reason,
             "%s; the arc length was cut %d times, down to %.3g of the first (from stage "
             "parameter %.6g)",
             why, cutbacks, a->ds / (a->ds_min / ARC_MIN_FRACTION), a->tau0);
    mf_arc_apply(s, pa, a, a->tau0, a->U0, &lf, err);
    return MF_ENOCONVERGE;
}

/* A point that landed unstable (s->U at tau, the problem in force there) from a stable one with
 * no fold between, after the guard's cuts: a crossing on the path, switched from as load control
 * switches at a bifurcation (docs/stability.md "Arc length and snap-through"): the state
 * perturbed along its critical mode (mf_path_switch_branch). Under a near symmetry
 * (docs/stability.md "A near symmetry") the imperfect model's path has no crossing there; it
 * turns from the all but straight rod to the buckled one within about Q^(2/3) of τ (1e-6 at
 * Q = 1e-9), far below the cuts' reach, and the point is on the other, unstable branch: the
 * switched state is settled in the loads' plane. Otherwise (a perfect model) only a crossing that
 * mf_path_crossing_kind tells a bifurcation is switched from (*kind gets the kind, from the last
 * point at a->tau0; MF_CRITICAL_BIFURCATION under a near symmetry), along the critical mode
 * aligned to a coordinate plane (mf_chord_align_mode). Found stable: the point is that state,
 * *stable 1, *st and *full its check, and (unless landed, at the stage's end) its tangent into
 * a->tn, *tn_tau, oriented toward τ increasing (the path's way there, the buckled branch rising
 * in τ from the bifurcation). Otherwise the point stays as it landed. MF_OK or MF_ENOMEM. */
static int crossing_switch(mf_solver *s, const mf_path *pa, mf_arc *a, double tau, double *lf,
                           int landed, mf_stability *st, int *full, int *stable, int *have_tangent,
                           double *tn_tau, int *kind, int *total, double *resid, char *why,
                           size_t whylen, mf_error *err)
{
    int n = a->n;
    double ax[3], e[3];
    mf_stability mode, sw;
    int full_sw = 0;
    int near = mf_chord_near(&s->p, s->U, ax, e);
    *kind = MF_CRITICAL_BIFURCATION;
    double *buf = malloc(sizeof(double) * 4 * (size_t)(n > 0 ? n : 1));
    if (!buf) return MF_ENOMEM;
    double *phi = buf, *Ub = buf + n, *work = buf + 2 * n;
    memcpy(Ub, s->U, sizeof(double) * (size_t)n);
    double resid0 = *resid;
    int rc = mf_stability_mode(&s->p, s->U, &mode, phi) == MF_OK ? MF_OK : MF_RETRY;
    if (rc == MF_OK && !near) {
        /* The residual's change from the last point's τ to this one's against the mode; the
         * problem is left at tau (s->U unchanged). */
        int k = mf_path_crossing_kind(s, pa, a->tau0, tau, phi, work);
        memcpy(s->U, Ub, sizeof(double) * (size_t)n);
        if (k != MF_CRITICAL_NONE) *kind = k;
        if (k == MF_CRITICAL_BIFURCATION)
            mf_chord_align_mode(&s->p, Ub, phi);
        else
            rc = MF_RETRY;
    }
    if (rc == MF_OK)
        rc = mf_path_switch_branch(s, *lf, Ub, phi, &sw, &full_sw, NULL, total, resid, why, whylen);
    double angle = 0.0;
    if (rc == MF_OK) memcpy(Ub, s->U, sizeof(double) * (size_t)n);
    if (rc == MF_OK && near && mf_chord_turn(&s->p, Ub, &angle) && fabs(angle) > NEAR_TURN) {
        /* Reached off the loads' plane (by Newton past the gauge: at Q = 1e-9 on 81 nodes,
         * deflected against the load, whose torque is below the check's resolution): turned to
         * it and settled there (mf_solver_newton), else kept. */
        int more = 0, full_t = 0;
        double r = *resid;
        mf_stability turned;
        memcpy(phi, s->U, sizeof(double) * (size_t)n);
        memcpy(s->U, Ub, sizeof(double) * (size_t)n);
        int rt = mf_solver_newton(s, *lf, &more, &r, why, whylen);
        *total += more;
        if (rt == MF_OK && point_stability(s, &turned, &full_t) == 1) {
            sw = turned;
            full_sw = full_t;
            *resid = r;
        } else
            memcpy(s->U, phi, sizeof(double) * (size_t)n);
    }
    free(buf);
    if (rc == MF_ENOMEM) return rc;
    if (rc == MF_OK) {
        *st = sw;
        *full = full_sw;
        *stable = 1;
        why[0] = '\0';
        if (!landed) {
            /* The new branch's tangent, toward τ increasing as the path's first. */
            memcpy(a->Ua, s->U, sizeof(double) * (size_t)n);
            double t_tau = a->t_tau;
            memset(a->t, 0, sizeof(double) * (size_t)n);
            a->t_tau = 1.0;
            rc = mf_arc_tangent(s, pa, a, tau, tn_tau, err);
            a->t_tau = t_tau;
            if (rc == MF_ENOMEM) return rc;
            *have_tangent = rc == MF_OK;
            rc = mf_arc_apply(s, pa, a, tau, a->Ua, lf, err);
            if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, *lf, NULL);
            if (rc == MF_ENOMEM || rc == MF_EINTERNAL) return rc;
        }
    } else
        *resid = resid0;
    /* The Newton workspace's last evaluation at the point, for its record. */
    rc = mf_newton_evaluate(s->nw, &s->p, s->U, *lf, NULL);
    return rc == MF_ENOMEM || rc == MF_EINTERNAL ? rc : MF_OK;
}

int mf_arc_advance(mf_solver *s, const mf_path *pa, mf_arc *a, int step, int *done,
                   mf_error *err)
{
    int n = a->n, total = 0, cutbacks = 0, landed = 0, rc = MF_OK, it = 0, guard = 0;
    int full = 0, stable = -1, have_tangent = 0;
    double tau = a->tau0, lf = 1.0, resid = 0.0, tn_tau = 0.0;
    mf_stability st;
    char why[384] = "";
    *done = 0;
    if (a->points >= a->cap) {
        failure_at(s, pa, a, step);
        s->failure.kind = "diverged";
        snprintf(s->failure.reason, sizeof s->failure.reason,
                 "arc length took %d points without reaching the stage's end (stage parameter "
                 "%.6g): the path does not come back to 1 (analysis.control: load stops at the "
                 "first limit point instead)",
                 a->points, a->tau0);
        return MF_ENOCONVERGE;
    }
    for (;;) {
        if (a->ds < a->ds_min) return arc_failed(s, pa, a, step, cutbacks, why, err);
        rc = mf_arc_correct(s, pa, a, a->t, a->t_tau, a->ds, &tau, &lf, &it, &resid, why,
                            sizeof why, err);
        total += it;
        landed = have_tangent = 0;
        /* Where a point lands exactly: the stage's end, and on the far stable branch of a
         * snap-through the limit's stage parameter (the equilibrium the rod jumps to there). */
        double end = 1.0;
        if (a->fold && a->unstable_seen && a->stable == 1 && a->tau0 < a->tau_fold &&
            a->tau_fold < 1.0)
            end = a->tau_fold;
        if (rc == MF_OK && tau >= end - 1e-12 && a->tau0 < end) {
            /* Past it: the point on the path there, by Newton at fixed τ from the chord's
             * state (a load-controlled final corrector). */
            double f = (end - a->tau0) / (tau - a->tau0);
            for (int i = 0; i < n; i++)
                s->U[i] = a->U0[i] + f * (s->U[i] - a->U0[i]);
            rc = mf_arc_apply(s, pa, a, end, s->U, &lf, err);
            if (rc == MF_OK) rc = mf_solver_newton(s, lf, &it, &resid, why, sizeof why);
            total += it;
            if (rc == MF_OK) {
                tau = end;
                landed = end == 1.0;
            }
        }
        if (rc == MF_ENOMEM || rc == MF_EINTERNAL) return rc;
        if (rc == MF_OK) {
            /* The point's stability, on the problem it converged on; from a stable point to an
             * unstable one with no fold between, the arc length is cut back as load control's
             * sub-step is: a jump to another branch goes away, a crossing on the path stays. */
            stable = point_stability(s, &st, &full);
            if (!landed) {
                memcpy(a->Ua, s->U, sizeof(double) * (size_t)n);
                rc = mf_arc_tangent(s, pa, a, tau, &tn_tau, err);
                if (rc == MF_ENOMEM) return rc;
                have_tangent = rc == MF_OK;
                rc = mf_arc_apply(s, pa, a, tau, a->Ua, &lf, err);
                if (rc == MF_OK) rc = mf_newton_evaluate(s->nw, &s->p, s->U, lf, NULL);
                if (rc == MF_ENOMEM || rc == MF_EINTERNAL) return rc;
                if (rc != MF_OK) return arc_failed(s, pa, a, step, cutbacks, why, err);
            }
            int fold = have_tangent && tn_tau * a->t_tau < 0.0;
            if (!(a->stable == 1 && stable == 0 && !fold && guard < ARC_GUARD &&
                  a->guarded < ARC_GUARDED && 0.5 * a->ds >= a->ds_min))
                break;
            if (guard++ == 0) a->guarded++;
        }
        cutbacks++;
        a->ds *= 0.5;
    }
    int crossed = a->stable == 1 && stable == 0 && !(have_tangent && tn_tau * a->t_tau < 0.0);
    double mu_b = full ? st.lowest : NAN;
    int switched = 0, kind = MF_CRITICAL_BIFURCATION;
    if (crossed && s->nstep > 0) {
        rc = crossing_switch(s, pa, a, tau, &lf, landed, &st, &full, &stable, &have_tangent,
                             &tn_tau, &kind, &total, &resid, why, sizeof why, err);
        if (rc != MF_OK) return rc;
        switched = stable == 1;
    }
    s->total_iterations += total;
    rc = mf_record_add(s, pa->stage, step, lf, tau, total, cutbacks, resid);
    if (rc != MF_OK) return rc;
    int k = s->nstep - 1;
    if (full) mf_record_set_stability(s, k, &st);
    if (crossed && k > 0) {
        /* Stable to unstable with no fold between, after the guard's cuts: a crossing on the
         * path (crossing_switch: a bifurcation switched from when a stable branch is found, else
         * gone through); its τ interpolated linearly in the lowest eigenvalue. */
        double mu_a = s->steps[k - 1].lowest;
        double f = isfinite(mu_a) && isfinite(mu_b) && mu_a > mu_b ? mu_a / (mu_a - mu_b) : 1.0;
        mf_critical *c = &s->steps[k].critical;
        c->kind = kind;
        c->tau = a->tau0 + f * (tau - a->tau0);
        c->load_factor = pa->stage == 0 && !pa->warm ? c->tau : 1.0;
        c->switched = switched;
    }
    a->points++;
    a->stable = stable;
    if (s->progress) s->progress(s->progress_ctx, pa->stage, step, 0, it, resid, 1);
    if (landed) {
        snap_track(s, a, k, tau, stable);
        if (!s->failure.kind) s->failure.reason[0] = '\0'; /* load control's, now answered */
        *done = 1;
        return MF_OK;
    }
    if (!have_tangent) {
        /* No tangent at the new point (a singular tangent exactly there): the chord stands in. */
        double d = sqrt(pow(distance(a, s->U, a->U0), 2) + pow(tau - a->tau0, 2));
        for (int i = 0; i < n; i++)
            a->tn[i] = (s->U[i] - a->U0[i]) / d;
        tn_tau = (tau - a->tau0) / d;
    }
    if (tn_tau * a->t_tau < 0.0) {
        double tf, lff;
        int was_rising = a->t_tau > 0.0;
        memcpy(a->rp, a->tn, sizeof(double) * (size_t)n); /* locate_fold's tangents use tn */
        rc = locate_fold(s, pa, a, tn_tau, tau, &tf, &lff, err);
        if (rc != MF_OK) return rc;
        memcpy(a->tn, a->rp, sizeof(double) * (size_t)n);
        s->steps[k].critical.kind = MF_CRITICAL_LIMIT_POINT;
        s->steps[k].critical.tau = tf;
        s->steps[k].critical.load_factor = lff;
        s->steps[k].critical.switched = 0;
        if (was_rising && !a->fold) {
            /* τ at its largest: where load control would jump, from the last stable point. */
            a->fold = 1;
            a->unstable_seen = 0;
            a->tau_fold = tf;
            a->lf_fold = lff;
            a->from = -1;
            for (int j = k - 1; j >= 0 && s->steps[j].stage == pa->stage && a->from < 0; j--)
                if (mf_record_stable(s, j) == 1) a->from = j;
            if (a->from < 0) a->fold = 0;
        }
    }
    snap_track(s, a, k, tau, stable);
    if (a->fold && a->unstable_seen && stable == 0 &&
        (s->steps[k].negative > a->negative || tau < -1.0) &&
        s->base->analysis.control == MF_CONTROL_AUTO) {
        /* Past the limit the path climbs into another unstable mode, or goes back past the
         * stage's start by more than the whole stage, instead of coming back to a stable
         * equilibrium: under auto, the snap-through is not found this way (the rod jumps to an
         * equilibrium not on this path). The points so far stay recorded. */
        size_t len = strlen(s->failure.reason);
        if (len + 2 >= sizeof s->failure.reason) len = 0;
        snprintf(s->failure.reason + len, sizeof s->failure.reason - len,
                 "%sarc length over the limit at stage parameter %.6g finds no stable "
                 "equilibrium on the path (%d negative eigenvalues at %.6g)",
                 len ? "; " : "", a->tau_fold, s->steps[k].negative, tau);
        failure_at(s, pa, a, step + 1); /* the step it cannot find */
        s->failure.kind = "limit_point";
        return MF_ENOCONVERGE;
    }
    memcpy(a->U0, s->U, sizeof(double) * (size_t)n);
    memcpy(a->t, a->tn, sizeof(double) * (size_t)n);
    a->t_tau = tn_tau;
    a->tau0 = tau;
    if (cutbacks == 0 && it <= ARC_QUICK) a->ds = fmin(ARC_GROW * a->ds, a->ds_max);
    return MF_OK;
}
