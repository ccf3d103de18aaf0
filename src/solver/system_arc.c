/* A system's static stage by arc length (analysis.control: arc_length; docs/systems.md "Arc
 * length"): the load factor of the forces on the points and bodies is an unknown beside the free
 * coordinates, and each step goes a length ds along the path in (q / L, lf), predicted along the
 * tangent (A dq/dlf = -dG/dlf at the converged state) and corrected on the hyperplane normal to
 * it by the bordered Newton (system_bordered.c). The load factor may fall past a limit point and
 * rise again; the stage ends with a step at lf = 1 exactly. */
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

/* The length scale of the coordinates: the longest line. */
static double length_scale(const mf_system *y)
{
    double L = 0.0;
    for (int l = 0; l < y->nline; l++)
        L = fmax(L, y->base->line[l].rod.length);
    return L > 0.0 ? L : 1.0;
}

/* The unit tangent (tq on the free coordinates, zero elsewhere; tl) at the converged state whose
 * tangent A y->A holds, oriented along the last one (dot > 0; at the start, lf rising).
 * MF_OK or MF_ESINGULAR. */
static int tangent(mf_system *y, double Lref, const double *prev_q, double prev_l, double *tq,
                   double *tl)
{
    double *b = y->work + (size_t)y->nq * y->nq + 2 * (size_t)y->nq;
    for (int k = 0; k < y->nfree; k++)
        b[k] = -y->applied[y->free_index[k]];
    if (mf_system_solve_free(y, y->A, b) != MF_OK) return MF_ESINGULAR;
    memset(tq, 0, sizeof(double) * (size_t)y->nq);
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

int mf_system_arc_static(mf_system *y, double lf_start, mf_error *err)
{
    int nq = y->nq, steps = y->base->analysis.steps, rc = MF_OK;
    double Lref = length_scale(y);
    double *buf = calloc(4 * (size_t)(nq > 0 ? nq : 1), sizeof(double));
    if (!buf) return MF_ENOMEM;
    double *tq = buf, *prev_q = buf + nq, *q_p = buf + 2 * nq, *n = buf + 3 * nq;
    double lf = 0.0, prev_l = 1.0, ds0 = 1.0 / steps, ds = ds0, tl = 1.0;
    int step = 0;
    char why[400] = "";
    const char *kind = "diverged";
    /* The first step by load control, as the load steps take it (the lines balanced where they
     * were put, the forces on the points and bodies at ds0): its converged linearization gives
     * the first tangent. */
    int it = 0;
    double resid = 0.0;
    rc = mf_system_apply(y, 0, 0.0, err); /* the applied forces and weights of the model */
    if (rc != MF_OK) {
        free(buf);
        return rc;
    }
    /* From a converged state (auto, after load control): linearized there again. */
    lf = lf_start > 0.0 ? lf_start : ds0;
    rc = mf_system_bordered(y, lf, NULL, &it, &resid, why, sizeof why, &kind);
    if (rc != MF_OK) {
        mf_system_fail(y, 0, y->nstep + 1, lf_start, kind, why);
        free(buf);
        return rc;
    }
    y->total_iterations += it;
    /* The first step, or the state handed over (the last stable one before the limit, as a
     * one-line auto records it). */
    step = lf_start > 0.0 ? y->nstep + 1 : 1;
    rc = mf_system_record(y, 0, step, lf, lf, it, it * y->nline, resid);
    if (rc != MF_OK || !(lf < 1.0)) {
        free(buf);
        return rc;
    }
    mf_system_tangent(y, 1, y->A);
    /* The snap-through: the largest load factor before it falls (the limit), the last stable
     * step before it, and the first stable step after it at or past that load. */
    double lf_top = lf;
    int folded = 0, from = -1;
    while (rc == MF_OK) {
        if (step >= ARC_CAP * steps) {
            snprintf(why, sizeof why,
                     "arc length took %d steps without reaching the full load (load factor %.4g)",
                     step, lf);
            mf_system_fail(y, 0, step + 1, lf, "diverged", why);
            rc = MF_ENOCONVERGE;
            break;
        }
        if (tangent(y, Lref, prev_q, prev_l, tq, &tl) != MF_OK) {
            mf_system_fail(y, 0, step + 1, lf, "singular_tangent",
                           "the system's tangent is singular along the arc-length path");
            rc = MF_ENOCONVERGE;
            break;
        }
        memcpy(y->qstep, y->q, sizeof(double) * (size_t)nq);
        for (int l = 0; l < y->nline; l++)
            memcpy(y->Ustep[l], y->line[l]->U,
                   sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
        /* The last step lands on lf = 1 by load control once the path would pass it. */
        int last = tl > 0.0 && lf + ds * tl >= 1.0 - 1e-12;
        it = 0;
        mf_system_arc arc = {q_p, n, 0.0, tl, 0.0};
        if (last) {
            rc = mf_system_bordered(y, 1.0, NULL, &it, &resid, why, sizeof why, &kind);
        } else {
            for (int i = 0; i < nq; i++) {
                q_p[i] = y->q[i] + ds * tq[i];
                n[i] = tq[i] / (Lref * Lref);
            }
            arc.lf_p = arc.lf = lf + ds * tl;
            memcpy(y->q, q_p, sizeof(double) * (size_t)nq);
            y->lin_valid = 0;
            mf_system_hold_lines(y);
            rc = mf_system_bordered(y, 0.0, &arc, &it, &resid, why, sizeof why, &kind);
        }
        y->total_iterations += it;
        if (rc == MF_ENOCONVERGE) {
            mf_system_restore_step(y);
            ds *= 0.5;
            if (ds < ARC_MIN * ds0) {
                char message[512];
                snprintf(message, sizeof message,
                         "%s; arc length cut its step down to %.3g of the first", why, ds / ds0);
                mf_system_fail(y, 0, step + 1, lf, kind, message);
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
            /* Past the full load: back, and land on it by load control. */
            mf_system_restore_step(y);
            ds = (1.0 - lf) / tl;
            rc = mf_system_bordered(y, lf, NULL, &it, &resid, why, sizeof why, &kind);
            if (rc == MF_OK) mf_system_tangent(y, 1, y->A);
            continue;
        }
        double lf_new = last ? 1.0 : arc.lf;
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
        step++;
        rc = mf_system_record(y, 0, step, lf, lf, it, it * y->nline, resid);
        if (rc == MF_OK && folded && from >= 0 && lf >= lf_top &&
            y->steps[y->nstep - 1].stable == 1) {
            y->steps[y->nstep - 1].snap_from = from + 1;
            y->steps[y->nstep - 1].snap_load_factor = lf_top;
            from = -2; /* one snap-through recorded */
        }
        if (rc != MF_OK || last) break;
        if (it <= QUICK) ds = fmin(ARC_GROW * ds, ARC_MAX * ds0);
        /* The converged linearization is the next tangent's (the record leaves it). */
        mf_system_tangent(y, 1, y->A);
    }
    free(buf);
    return rc;
}

#define LIMIT_FRACTION 0.1 /* the least stiffness below this of the path's largest: a limit */

int mf_system_arc_resume(mf_system *y, mf_error *err)
{
    double lf = y->failure.load_factor;
    if (y->failure.stage != 0 || !(lf > 0.0) || y->nstep == 0 || y->nfree == 0)
        return MF_ENOCONVERGE;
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
    /* Load control's failure is answered by arc length, or replaced by its own. */
    char was[sizeof y->failure.reason];
    snprintf(was, sizeof was, "%s", y->failure.reason);
    memset(&y->failure, 0, sizeof y->failure);
    y->converged = 1;
    rc = mf_system_arc_static(y, lf, err);
    if (rc == MF_ENOCONVERGE) {
        size_t len = strlen(y->failure.reason);
        snprintf(y->failure.reason + len, sizeof y->failure.reason - len,
                 " (arc length from load factor %.6g, where load control stopped: %.200s)", lf,
                 was);
    }
    return rc;
}
