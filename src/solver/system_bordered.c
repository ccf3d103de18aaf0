/* One Newton of the whole system (system_impl.h): every line's unknowns and the free coordinates
 * of the points and bodies corrected together, by a bordered band solve. A linearization factors
 * each line's band; the same LU gives its own correction, its response to its ends' moves and
 * its condensed end stiffness; the border's correction comes from the dense system of the free
 * coordinates; then each line takes its correction plus its response to the move
 * (docs/systems.md "How it is solved"). Between linearizations, simplified corrections reuse the
 * last one (its LU, responses and end stiffness) with each line's residual alone. */
#include "solver/newton.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A simplified correction is kept while it shrinks the merit at least this much; else the
 * lines are linearized again (from before it, when it did not shrink the merit at all). */
#define CHORD_RATE 0.25

/* A line's last linearization, kept for the simplified corrections, and the second-order term
 * of its predictor. */
struct line_chord {
    mf_band J;    /* the factored tangent with the end conditions (swapped with the line's own) */
    double *rows; /* [6 n] the held rows before the end conditions */
    double *dU;   /* [n] the last predicted step's converged state less its tangent prediction */
    double *Ut;   /* [n] this step's tangent prediction */
    int n;
};

struct mf_system_chord {
    struct line_chord *line; /* [nline] */
    double *dq, *qt;         /* [nq] as dU and Ut, of the coordinates */
    double lf;               /* the load factor of the last converged state */
    double h;                /* the load step dU and dq were made over */
    int valid;               /* dU and dq are of the step that ended at the last converged state */
};

void mf_system_chord_free(mf_system *y)
{
    if (!y->chord) return;
    for (int l = 0; y->chord->line && l < y->nline; l++) {
        mf_band_free(&y->chord->line[l].J);
        free(y->chord->line[l].rows);
    }
    free(y->chord->line);
    free(y->chord->dq);
    free(y->chord);
    y->chord = NULL;
}

/* Each line's store sized for its unknowns: MF_OK or MF_ENOMEM. */
static int chord_ready(mf_system *y)
{
    if (!y->chord) {
        y->chord = calloc(1, sizeof *y->chord);
        if (!y->chord) return MF_ENOMEM;
        y->chord->line = calloc((size_t)y->nline, sizeof *y->chord->line);
        y->chord->dq = malloc(sizeof(double) * 2 * (size_t)(y->nq > 0 ? y->nq : 1));
        if (!y->chord->line || !y->chord->dq) return MF_ENOMEM;
        y->chord->qt = y->chord->dq + y->nq;
    }
    for (int l = 0; l < y->nline; l++) {
        struct line_chord *ch = &y->chord->line[l];
        int n = y->line[l]->p.lay.ndof;
        if (ch->n == n && ch->rows) continue;
        free(ch->rows);
        ch->rows = malloc(sizeof(double) * 8 * (size_t)(n > 0 ? n : 1));
        ch->n = ch->rows ? n : 0;
        if (!ch->rows) return MF_ENOMEM;
        ch->dU = ch->rows + 6 * (size_t)n;
        ch->Ut = ch->dU + n;
        y->chord->valid = 0;
    }
    return MF_OK;
}

/* The lines' largest residual and the border's at the lines' state (y->endf): the merit's
 * pieces. */
static void norms(mf_system *y, double lf, double *nl, double *nb)
{
    mf_system_residual(y, lf, 1, y->G);
    *nb = mf_system_free_norm(y, y->G);
    *nl = 0.0;
    for (int l = 0; l < y->nline; l++)
        if (!(y->linenorm[l] <= *nl)) *nl = y->linenorm[l];
}

/* Linearizes line l at its state: its residual norm, its supports' forces (y->endf), their change
 * with the line's own correction (dreac), the end stiffness and responses; the factors kept. */
static int line_linearize(mf_system *y, int l, double lf, double dreac[6])
{
    mf_solver *s = y->line[l];
    mf_error err = {0};
    struct line_chord *ch = &y->chord->line[l];
    mf_end_linearization lin = {.dU = y->dUdr[l], .dU0 = y->dU0[l], .rows = ch->rows};
    int rc = mf_solver_linearize_ends(s, lf, &lin, &err);
    /* An end clamped to a body: its moments and rotations, with the LU before it is kept. */
    if (rc == MF_OK && mf_system_clamp_linearize(y, l, lf, lin.K, y->dUdr[l], y->dU0[l]) != MF_OK)
        rc = mf_error_set(&err, MF_ENOCONVERGE, "its clamp's linearization failed");
    if (rc == MF_OK) {
        /* The factors kept: the line's band and the store's trade places. */
        mf_band *J = &s->nw->J;
        if (ch->J.n != J->n || ch->J.kl != J->kl || ch->J.ku != J->ku || !ch->J.ab) {
            mf_band_free(&ch->J);
            if (mf_band_init(&ch->J, J->n, J->kl, J->ku) != MF_OK) return MF_ENOMEM;
        }
        mf_band t = ch->J;
        ch->J = *J;
        *J = t;
    }
    if (rc != MF_OK) {
        snprintf(y->why[l], sizeof y->why[l], "line %s: %.200s", y->base->line[l].name,
                 err.message);
        return rc == MF_ENOMEM ? MF_ENOMEM : MF_ENOCONVERGE;
    }
    memcpy(y->lineK[l], lin.K, sizeof lin.K);
    memcpy(dreac, lin.dreaction, sizeof lin.dreaction);
    y->linenorm[l] = lin.norm;
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            y->endf[l][e][c] = -lin.reaction[3 * e + c];
    return MF_OK;
}

/* Line l's residual at its state and its correction by its last linearization's LU: the norm,
 * the supports' forces and their change with the correction, as line_linearize (which it is
 * where the line's unknowns changed in number since). */
static int line_simplified(mf_system *y, int l, double lf, double dreac[6])
{
    mf_solver *s = y->line[l];
    mf_newton *w = s->nw;
    struct line_chord *ch = &y->chord->line[l];
    int n = s->p.lay.ndof;
    /* A clamp to a body is linearized each time (its moments' rows are not kept). */
    if (n != ch->n || n != ch->J.n || (y->clamp && y->clamp[l]))
        return line_linearize(y, l, lf, dreac);
    if (mf_newton_evaluate(w, &s->p, s->U, lf, NULL) != MF_OK) {
        snprintf(y->why[l], sizeof y->why[l], "line %s: the line's residual is not finite",
                 y->base->line[l].name);
        return MF_ENOCONVERGE;
    }
    double *v = y->dU0[l];
    for (int i = 0; i < n; i++)
        v[i] = -w->R[i];
    if (mf_band_solve(&ch->J, v) != MF_OK) {
        snprintf(y->why[l], sizeof y->why[l], "line %s: the band solve's arguments are wrong",
                 y->base->line[l].name);
        return MF_ENOCONVERGE;
    }
    for (int i = 0; i < 6; i++) {
        const double *r = ch->rows + (size_t)i * n;
        double acc = 0.0;
        for (int k = 0; k < n; k++)
            acc += r[k] * v[k];
        dreac[i] = acc;
    }
    y->linenorm[l] = w->norm;
    for (int e = 0; e < 2; e++) {
        for (int c = 0; c < 3; c++)
            y->endf[l][e][c] = 0.0;
        for (int c = 0; c < s->p.d; c++)
            y->endf[l][e][s->p.axis[c]] = -w->reaction[e][c];
    }
    return MF_OK;
}

/* Every line linearized at its state (simplified 0), or corrected by its kept linearization
 * (1), side by side: MF_OK, else the first failing line's code and why. */
static int lines_pass(mf_system *y, double lf, int simplified, char *why, size_t whylen)
{
    int *status = y->status;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) if (y->nline >= 4)
#endif
    for (int l = 0; l < y->nline; l++) {
        y->pred_ok[l] = 0;
        status[l] = simplified ? line_simplified(y, l, lf, y->dreac[l])
                               : line_linearize(y, l, lf, y->dreac[l]);
    }
    for (int l = 0; l < y->nline; l++)
        if (status[l] != MF_OK) {
            snprintf(why, whylen, "%s", y->why[l]);
            return status[l] == MF_ENOMEM ? MF_ENOMEM : MF_ENOCONVERGE;
        }
    return MF_OK;
}

/* After the tangent predictor from the last converged state (y->q and the lines' states where it
 * put them): its tangent prediction kept, and the last step's miss of its own added, scaled to
 * this step (h^2), when the load steps go on in one direction and the miss is small against the
 * predictor's move: the predictor is then of second order. */
static void second_order(mf_system *y, double lf)
{
    struct mf_system_chord *c = y->chord;
    double h = lf - c->lf, rho = c->h != 0.0 ? h / c->h : 0.0;
    int use = c->valid && rho > 0.0 && rho <= 2.0;
    for (int l = 0; l < y->nline; l++) {
        struct line_chord *ch = &c->line[l];
        const double *U = y->line[l]->U, *cs = y->line[l]->nw->colscale;
        double move = 0.0, miss = 0.0;
        for (int i = 0; i < ch->n; i++) {
            move = fmax(move, fabs((U[i] - y->Uback[l][i]) * cs[i]));
            miss = fmax(miss, fabs(ch->dU[i] * cs[i]));
        }
        use = use && rho * rho * miss <= 0.5 * move;
        memcpy(ch->Ut, U, sizeof(double) * (size_t)ch->n);
    }
    memcpy(c->qt, y->q, sizeof(double) * (size_t)y->nq);
    if (!use) return;
    for (int l = 0; l < y->nline; l++) {
        struct line_chord *ch = &c->line[l];
        for (int i = 0; i < ch->n; i++)
            y->line[l]->U[i] += rho * rho * ch->dU[i];
    }
    for (int k = 0; k < y->nfree; k++)
        y->q[y->free_index[k]] += rho * rho * c->dq[y->free_index[k]];
}

int mf_system_bordered(mf_system *y, double lf, mf_system_arc *arc, int *iterations,
                       double *residual_out, char *why, size_t whylen, const char **kind)
{
    if (arc) lf = arc->lf;
    const mf_analysis *an = &y->m->analysis;
    int maxit = an->max_iterations;
    double tol = an->tolerance, tolb = 10.0 * an->tolerance;
    *iterations = 0;
    *kind = "diverged";
    double (*dreac)[6] = y->dreac;
    double (*saved)[2][3] = malloc(sizeof *saved * 2 * (size_t)y->nline); /* endf, endm */
    if (!y->lin_q) y->lin_q = malloc(sizeof(double) * (size_t)(y->nq > 0 ? y->nq : 1));
    if (!saved || !y->lin_q || chord_ready(y) != MF_OK) {
        free(saved);
        return MF_ENOMEM;
    }
    /* The last step's converged linearization is this state's when nothing moved since: the
     * forces applied on the points and bodies are all that changed, and the first correction is
     * the tangent predictor. */
    int reuse = y->lin_valid && !memcmp(y->lin_q, y->q, sizeof(double) * (size_t)y->nq);
    for (int l = 0; reuse && l < y->nline; l++)
        reuse = y->pred_ok[l];
    y->lin_valid = 0;
    double *dq = y->work + (size_t)y->nq * y->nq, *qn = dq + y->nq, *qb = qn + y->nq;
    double best = INFINITY, prev = INFINITY, lf_back = lf;
    /* have: a linearization's factors are kept (y->chord); chord: the last correction was a
     * simplified one (from them, at another state); newton: the corrections from a
     * linearization of their own state, which max_iterations bounds. Arc length's corrector is
     * Newton's alone: its step control reads the iterations as Newton's. */
    int rc = MF_OK, stalled = 0, have = reuse, chord = 0, newton = 0, extra = 0;
    mf_system_hold_lines(y);
    for (int it = 0;; it++) {
        int fresh = it == 0 && reuse; /* the linearization in hand is of this state */
        if (!fresh && have && !arc) {
            rc = lines_pass(y, y->lf, 1, why, whylen);
        } else if (!fresh) {
            rc = lines_pass(y, y->lf, 0, why, whylen);
            have = fresh = rc == MF_OK;
        }
        if (rc != MF_OK) break;
        if (it == 0) mf_system_set_scales(y, lf);
        double nl, nb;
        norms(y, lf, &nl, &nb);
        double merit = fmax(nl / tol, nb / tolb);
        int counted = 0;
        if (chord && !(merit <= CHORD_RATE * prev)) {
            /* The simplified correction did not contract enough: a linearization here, or back
             * where it was computed when it did not lower the merit at all (that state's
             * iteration is then Newton's, as without simplified corrections). */
            if (!(merit < prev)) {
                for (int l = 0; l < y->nline; l++)
                    memcpy(y->line[l]->U, y->Uback[l],
                           sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
                memcpy(y->q, qb, sizeof(double) * (size_t)y->nq);
                lf = lf_back;
                if (arc) arc->lf = lf;
                mf_system_hold_lines(y);
                counted = 1;
            }
            rc = lines_pass(y, y->lf, 0, why, whylen);
            if (rc != MF_OK) break;
            fresh = 1;
            norms(y, lf, &nl, &nb);
            merit = fmax(nl / tol, nb / tolb);
        }
        double tb = fmax(tolb, mf_system_rounding(y, lf)); /* at its rounding floor */
        if (nl <= tol && nb <= tb && !fresh) {
            /* Converged by the residuals: the linearization of this state, which the record's
             * stiffness and the next step's predictor are made of. */
            rc = lines_pass(y, y->lf, 0, why, whylen);
            if (rc != MF_OK) break;
            fresh = 1;
            norms(y, lf, &nl, &nb);
            merit = fmax(nl / tol, nb / tolb);
        }
        *residual_out = nb;
        int done = nl <= tol && nb <= tb;
        if (done) {
            /* Converged by the residuals: the whole system balances, or a few more
             * iterations, then a precision floor (system_balance.c). */
            double fb, mb;
            for (int l = 0; l < y->nline; l++)
                y->line[l]->nw->at_floor = 0; /* its residual met the tolerance (newton.c) */
            int b = mf_system_balanced(y, lf, &fb, &mb);
            if (b < 0 || (b == 0 && extra >= MF_SYSTEM_BALANCE_EXTRA)) {
                rc = mf_system_unbalanced(y, lf, nb, fb, mb, why, whylen, kind);
                break;
            }
            extra += b == 0;
            done = b > 0;
        }
        if (done) {
            struct mf_system_chord *c = y->chord;
            /* The tangent predictor's miss, for the next step's. */
            c->valid = reuse && !arc;
            for (int l = 0; c->valid && l < y->nline; l++) {
                struct line_chord *ch = &c->line[l];
                for (int i = 0; i < ch->n; i++)
                    ch->dU[i] = y->line[l]->U[i] - ch->Ut[i];
            }
            for (int i = 0; c->valid && i < y->nq; i++)
                c->dq[i] = y->q[i] - c->qt[i];
            c->h = lf - c->lf;
            c->lf = lf;
            for (int l = 0; l < y->nline; l++)
                y->pred_ok[l] = 1;
            memcpy(y->lin_q, y->q, sizeof(double) * (size_t)y->nq);
            y->lin_valid = 1;
            break;
        }
        if (!isfinite(merit)) {
            snprintf(why, whylen, "a non-finite residual");
            *kind = "non_finite";
            rc = MF_ENOCONVERGE;
            break;
        }
        /* Newton's quadratic convergence, or nothing: a merit that stops falling hands the step
         * to the damped iteration (system_newton.c). A contracting simplified correction is
         * progress (it is not a stall); one that was taken back is counted already. */
        if (!counted) stalled = merit < 0.5 * best ? 0 : stalled + (chord ? 0 : 1);
        best = fmin(best, merit);
        if (it >= 3 * maxit || (!extra && (newton >= maxit || stalled >= 3))) {
            snprintf(why, whylen,
                     "the system's Newton did not converge in %d iterations (lines' residual "
                     "%.3g, points' and bodies' %.3g)",
                     it, nl, nb);
            rc = MF_ENOCONVERGE;
            break;
        }
        chord = !fresh;
        newton += fresh;
        prev = merit;
        if (chord || (it == 0 && reuse)) { /* where to go back to; the predictor's start */
            for (int l = 0; l < y->nline; l++)
                memcpy(y->Uback[l], y->line[l]->U, sizeof(double) * (size_t)y->line[l]->p.lay.ndof);
            memcpy(qb, y->q, sizeof(double) * (size_t)y->nq);
            lf_back = lf;
        }
        /* The border's equation with the lines' corrections in it: G + dG/dU dU0 + A dq = 0. */
        mf_system_tangent(y, 1, y->A);
        memcpy(saved, y->endf, sizeof *saved * (size_t)y->nline);
        memcpy(saved + y->nline, y->endm, sizeof *saved * (size_t)y->nline);
        for (int l = 0; l < y->nline; l++) {
            double dm[6];
            mf_system_clamp_dmoment(y, l, dm);
            for (int e = 0; e < 2; e++)
                for (int c = 0; c < 3; c++) {
                    y->endf[l][e][c] -= dreac[l][3 * e + c];
                    y->endm[l][e][c] -= dm[3 * e + c];
                }
        }
        mf_system_residual(y, lf, 1, y->G);
        memcpy(y->endf, saved, sizeof *saved * (size_t)y->nline);
        memcpy(y->endm, saved + y->nline, sizeof *saved * (size_t)y->nline);
        for (int k = 0; k < y->nfree; k++)
            dq[k] = -y->G[y->free_index[k]];
        int singular = mf_system_solve_free(y, y->A, dq) != MF_OK;
        if (arc && !singular) {
            /* The load factor's correction: dq = a + dlf b with A b = -dG/dlf, on the
             * hyperplane. */
            double *b = qn; /* scratch until qn is filled below */
            for (int k = 0; k < y->nfree; k++)
                b[k] = -y->applied[y->free_index[k]];
            if (arc->dh) /* a stage of positions: the lines' response to the held ones' motion */
                for (int k = 0; k < y->nfree; k++)
                    for (int j = 0; j < y->nq; j++)
                        b[k] -= y->A[(size_t)y->free_index[k] * y->nq + j] * arc->dh[j];
            singular = mf_system_solve_free(y, y->A, b) != MF_OK;
            double c = arc->n_lf * (lf - arc->lf_p), na = 0.0, nbb = arc->n_lf;
            for (int i = 0; i < y->nq; i++)
                c += arc->n[i] * (y->q[i] - arc->q_p[i]);
            for (int k = 0; k < y->nfree; k++) {
                na += arc->n[y->free_index[k]] * dq[k];
                nbb += arc->n[y->free_index[k]] * b[k];
            }
            double dlf = -(c + na) / nbb;
            if (!singular && isfinite(dlf)) {
                for (int k = 0; k < y->nfree; k++)
                    dq[k] += dlf * b[k];
                lf += dlf;
                arc->lf = lf;
                arc->dlf = dlf;
            } else
                singular = 1;
        }
        if (singular) {
            snprintf(why, whylen,
                     "the system's tangent is singular: nothing holds a free point or body in "
                     "some direction");
            *kind = "singular_tangent";
            rc = MF_ENOCONVERGE;
            break;
        }
        memcpy(qn, y->q, sizeof(double) * (size_t)y->nq);
        for (int k = 0; k < y->nfree; k++)
            qn[y->free_index[k]] += dq[k];
        for (int j = 0; arc && arc->dh && j < y->nq; j++)
            qn[j] += arc->dlf * arc->dh[j]; /* the held coordinates with the stage parameter */
        /* Each line: its own correction and its response to where its ends go. */
        for (int l = 0; l < y->nline; l++) {
            mf_solver *s = y->line[l];
            int n = s->p.lay.ndof;
            double r0[2][3], r1[2][3];
            for (int e = 0; e < 2; e++) {
                mf_system_end_position(y, l, e, r0[e]);
                mf_system_end_position_at(y, qn, l, e, r1[e]);
            }
            /* The step gathered in dU0 (made again before it is next read), then added to the
             * state with its low part (a rod's: newton.h), as the line's own Newton does. */
            double *step = y->dU0[l];
            for (int e = 0; e < 2; e++)
                for (int c = 0; c < 3; c++) {
                    double dr = r1[e][c] - r0[e][c];
                    if (dr == 0.0) continue;
                    const double *v = y->dUdr[l] + (size_t)(3 * e + c) * n;
                    for (int i = 0; i < n; i++)
                        step[i] += dr * v[i];
                }
            if (y->clamp && y->clamp[l]) { /* and to where its clamps turn */
                double t0[2][3], t1[2][3];
                mf_system_clamp_dirs_at(y, y->q, l, t0);
                mf_system_clamp_dirs_at(y, qn, l, t1);
                mf_system_clamp_predict(y, l, t0, t1, step);
            }
            mf_newton_low_add(s->nw, s->U, step, n);
        }
        memcpy(y->q, qn, sizeof(double) * (size_t)y->nq);
        if (it == 0 && reuse) second_order(y, lf);
        mf_system_hold_lines(y);
        *iterations = it + 1;
    }
    free(saved);
    return rc;
}
