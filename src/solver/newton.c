/* Newton with a backtracking line search on the scaled residual (docs/formulation.md §9), in a
 * workspace that allocates nothing per iteration, step or solve; mf_solver_newton drives it at
 * one load factor. The linear solve is the banded LU of linalg/band.c. */
#include "solver/newton.h"
#include "physics/hessian.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RCOND_MIN 1e-14     /* smallest pivot ratio of the equilibrated tangent */
#define RCOND_SUSPECT 1e-12 /* below it, a failed line search means a singular tangent */
#define FLOOR_STEP 1e-8
#define FLOOR_RESIDUAL 1e-6 /* the largest scaled residual accepted at the rounding floor */
#define BALANCE_TOL 1e-9    /* a converged state's net force (moment) over the load scale (x L) */
#define ROUNDING_BALANCE 16 /* without the low part: the balance's floor, eps n^3 (n for a cable) */
#define START_ROUNDING 1e-3 /* a start's residual, over the tolerance, accepted without iterating */
#define BALANCE_EXTRA 3     /* iterations a converged but unbalanced state may take to balance */
#define NEAR_TURNS 6        /* turns of a near symmetry's shape to its loads' plane, at most */
#define NEAR_ANGLE 1e-9     /* a turn this small (rad): the shape is in that plane */

static void vectors_free(mf_newton *w)
{
    free(w->R);
    free(w->dU);
    free(w->Ut);
    free(w->Ut2);
    free(w->Usave);
    free(w->rowscale);
    free(w->colscale);
    free(w->Rraw);
    free(w->Ustart);
    free(w->Ubal);
    w->R = w->dU = w->Ut = w->Ut2 = w->Usave = w->rowscale = w->colscale = w->Rraw = NULL;
    w->Ustart = w->Ubal = NULL;
    w->balance_n = 0;
    w->cap = 0;
}

/* The spacing a node's equations are tested over: the mean of its two intervals (the one
 * interval at an end); L/(n - 1) on an even node set. */
static double node_spacing(const mf_basis *b, int j)
{
    const double *sn = b->node_s;
    int n = b->nnodes;
    if (j == 0) return sn[1] - sn[0];
    if (j == n - 1) return sn[n - 1] - sn[n - 2];
    return 0.5 * (sn[j + 1] - sn[j - 1]);
}

/* Row scales of the residual norm (see mf_solver_residual_norm): slope and constraint rows are
 * integrals over the local spacing h(s) of the node set, so they are scaled by it. */
static void row_scales(mf_newton *w, const mf_problem *p)
{
    int d = p->d, n = p->basis->nnodes;
    double F = p->load_scale > 0 ? p->load_scale : 1.0;
    double K = isinf(p->EA) ? 1e4 : fmin(p->EA / F, 1e4);
    for (int j = 0; j < n; j++) {
        double h = node_spacing(p->basis, j);
        for (int c = 0; c < d; c++) {
            w->rowscale[p->lay.vec_dof[2 * j] + c] = 1.0 / F;
            w->rowscale[p->lay.vec_dof[2 * j + 1] + c] = 1.0 / (F * h);
        }
    }
    for (int k = 0; k < p->basis->nscal; k++)
        w->rowscale[p->lay.scal_dof[k]] = K / mf_basis_spacing(p->basis, p->basis->scal_s[k]);
    for (int j = 0; j < n; j++)
        for (int c = 0; c < d; c++) {
            w->colscale[p->lay.vec_dof[2 * j] + c] = 1.0 / p->L;
            w->colscale[p->lay.vec_dof[2 * j + 1] + c] = 1.0;
        }
    /* A split joint's right-hand slope: as its node's slope. */
    for (int v = 2 * n + 1; v < p->basis->nvec; v += 2) {
        int j = p->basis->vec_block[v];
        for (int c = 0; c < d; c++) {
            w->rowscale[p->lay.vec_dof[v] + c] = 1.0 / (F * node_spacing(p->basis, j));
            w->colscale[p->lay.vec_dof[v] + c] = 1.0;
        }
    }
    for (int k = 0; k < p->basis->nscal; k++)
        w->colscale[p->lay.scal_dof[k]] = 1.0 / F;
    /* End-condition rows: positions over L, clamp normals as they are. */
    for (int e = 0; e < p->nsupport; e++) {
        const mf_end_bc *b = &p->end[e];
        for (int c = 0; c < d; c++)
            if (b->fixed & (1u << c)) w->rowscale[p->lay.vec_dof[2 * b->node] + c] = 1.0 / p->L;
        if (b->clamp)
            for (int k = 1; k < d; k++)
                w->rowscale[p->lay.vec_dof[2 * b->node + 1] + k] = 1.0;
    }
}

int mf_newton_set(mf_newton *w, const mf_problem *p)
{
    int n = p->lay.ndof;
    if (n > w->cap) {
        vectors_free(w);
        size_t bytes = sizeof(double) * (size_t)n;
        w->R = malloc(bytes);
        w->dU = malloc(bytes);
        w->Ut = malloc(bytes);
        w->Ut2 = malloc(bytes);
        w->Usave = malloc(bytes);
        w->rowscale = malloc(bytes);
        w->colscale = malloc(bytes);
        w->Rraw = malloc(bytes);
        w->Ustart = malloc(bytes);
        w->Ubal = malloc(bytes);
        if (!w->R || !w->dU || !w->Ut || !w->Ut2 || !w->Usave || !w->rowscale || !w->colscale ||
            !w->Rraw || !w->Ustart || !w->Ubal) {
            vectors_free(w);
            return MF_ENOMEM;
        }
        w->cap = n;
    }
    if (!w->J.ab || w->J.n != n || w->J.kl != p->kl || w->J.ku != p->ku) {
        mf_band_free(&w->J);
        if (mf_band_init(&w->J, n, p->kl, p->ku)) return MF_ENOMEM;
    }
    w->n = n;
    w->balance_n = 0; /* another problem: its balance is to be evaluated again */
    if (mf_newton_low_set(w, p, n) != MF_OK) return MF_ENOMEM;
    w->kl = p->kl;
    w->ku = p->ku;
    row_scales(w, p);
    return MF_OK;
}

mf_newton *mf_newton_alloc(const mf_problem *p)
{
    mf_newton *w = calloc(1, sizeof *w);
    if (w && mf_newton_set(w, p) != MF_OK) {
        mf_newton_free(w);
        return NULL;
    }
    return w;
}

void mf_newton_free(mf_newton *w)
{
    if (!w) return;
    vectors_free(w);
    mf_newton_low_free(w);
    mf_band_free(&w->J);
    free(w->scratch);
    free(w);
}

double *mf_newton_scratch(mf_newton *w, size_t len)
{
    if (len > w->scratch_len) {
        double *grown = realloc(w->scratch, sizeof(double) * len);
        if (!grown) return NULL;
        w->scratch = grown;
        w->scratch_len = len;
    }
    return w->scratch;
}

double mf_newton_residual_norm(const mf_newton *w, const double *R)
{
    double m = 0.0;
    for (int i = 0; i < w->n; i++) {
        double v = fabs(R[i] * w->rowscale[i]);
        if (!(v <= m)) m = v; /* NaN propagates */
    }
    return m;
}

/* Largest component of a correction in unknown units: positions over L, slopes as they are,
 * tensions over the load scale. */
static double step_norm(const mf_newton *w, const double *dU)
{
    double m = 0.0;
    for (int i = 0; i < w->n; i++) {
        double v = fabs(dU[i] * w->colscale[i]);
        if (!(v <= m)) m = v;
    }
    return m;
}

/* Residual with end conditions at state U + lo into R; J too when asked; the reactions kept. */
static int evaluate_into(mf_newton *w, const mf_problem *p, const double *U, const double *lo,
                         double lf, double *R, mf_band *J)
{
    int rc = mf_assemble_lo(p, U, lo, lf, R, J);
    if (rc != MF_OK) return rc;
    mf_apply_ends_lo(p, U, lo, R, J, w->reaction);
    return MF_OK;
}

int mf_newton_evaluate(mf_newton *w, const mf_problem *p, const double *U, double lf, mf_band *J)
{
    w->lf = lf;
    int rc = evaluate_into(w, p, U, mf_newton_low_part(w, U), lf, w->R, J);
    if (rc != MF_OK) return MF_RETRY;
    w->norm = mf_newton_residual_norm(w, w->R);
    return MF_OK;
}

/* m += r x f, component space: in the plane (x, z) the one moment, about y, in m[0]. */
static void add_moment(int d, const double *r, const double *f, double wgt, double m[3])
{
    if (d == 2) {
        m[0] += wgt * (r[1] * f[0] - r[0] * f[1]);
        return;
    }
    m[0] += wgt * (r[1] * f[2] - r[2] * f[1]);
    m[1] += wgt * (r[2] * f[0] - r[0] * f[2]);
    m[2] += wgt * (r[0] * f[1] - r[1] * f[0]);
}

int mf_newton_balance(mf_newton *w, const mf_problem *p, const double *U, double lf)
{
    int d = p->d, zc = d - 1;
    double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
    if (d != 2 && d != 3) return MF_EINTERNAL; /* by construction; bounds the loops below */
    const double *lo = mf_newton_low_part(w, U);
    if (mf_assemble_lo(p, U, lo, lf, w->Rraw, NULL) != MF_OK) return MF_RETRY;
    /* The supports: a held component's row is the support's force (mf_apply_ends); a clamp's
     * slope rows are its reaction to the slope, whose moment is r' x (that row). */
    for (int e = 0; e < p->nsupport; e++) {
        const mf_end_bc *b = &p->end[e];
        const double *r = U + p->lay.vec_dof[2 * b->node], *r1 = U + p->lay.vec_dof[2 * b->node + 1];
        double f[3] = {0, 0, 0};
        for (int c = 0; c < d; c++)
            if (b->fixed & (1u << c)) f[c] = w->Rraw[p->lay.vec_dof[2 * b->node] + c];
        for (int c = 0; c < d; c++)
            F[c] += f[c];
        add_moment(d, r, f, 1.0, M);
        if (b->clamp) add_moment(d, r1, w->Rraw + p->lay.vec_dof[2 * b->node + 1], 1.0, M);
    }
    /* Point loads and end forces (p->point_force: dead, applied at lf). */
    for (int i = 0; i < p->npoint; i++) {
        mf_field f;
        mf_field_at(p, &p->point_eval[i], U, &f);
        for (int c = 0; c < d; c++)
            F[c] += lf * p->point_force[i][c];
        add_moment(d, f.r[0], p->point_force[i], lf, M);
        double contact, bed[3] = {0, 0, 0}; /* the bed's reaction on it (seabed.h) */
        if (i >= p->m->npoint) continue;
        bed[zc] = mf_seabed_point_reaction(p, i, U, lo, &contact);
        F[zc] += bed[zc];
        add_moment(d, f.r[0], bed, 1.0, M);
    }
    /* The distributed load at every quadrature point, with the friction the assembler adds. */
    int seabed = p->m->seabed.present;
    for (int iq = 0; iq < p->table.nq; iq++) {
        mf_field f;
        double q[3], wq = p->table.q[iq].w;
        mf_field_at_qpoint(p, iq, U, &f);
        mf_field_load(p, p->table.q[iq].s, p->table.q[iq].seg, lf,
                      mf_field_load_needs_shape(p) ? &f : NULL, q);
        if (seabed && f.r[0][zc] < p->zb) {
            double contact, dfric[3][3];
            double normal = mf_seabed_reaction(p, f.r[0][zc], &contact);
            mf_seabed_friction(p, iq, f.r[0], normal, contact, q, dfric);
        }
        for (int c = 0; c < d; c++)
            F[c] += wq * q[c];
        add_moment(d, f.r[0], q, wq, M);
    }
    double scale = p->load_scale > 0 ? p->load_scale : 1.0, fb = 0.0, mb = 0.0;
    for (int c = 0; c < 3; c++) {
        fb = fmax(fb, fabs(F[c]) / scale);
        mb = fmax(mb, fabs(M[c]) / (scale * p->L));
    }
    w->balance_n = 0;
    if (!isfinite(fb) || !isfinite(mb)) return MF_RETRY;
    w->balance = fb;
    w->balance_moment = mb;
    memcpy(w->balance_force, F, sizeof F);
    memcpy(w->balance_torque, M, sizeof M);
    if (U != w->Ubal) memcpy(w->Ubal, U, sizeof(double) * (size_t)p->lay.ndof);
    w->balance_lf = lf;
    w->balance_n = p->lay.ndof;
    return MF_OK;
}

int mf_newton_balance_of(mf_newton *w, const mf_problem *p, const double *U, double lf)
{
    int n = p->lay.ndof;
    if (w->balance_n == n && w->balance_lf == lf &&
        !memcmp(w->Ubal, U, sizeof(double) * (size_t)n))
        return MF_OK;
    return mf_newton_balance(w, p, U, lf);
}

int mf_newton_gauge(mf_newton *w, const mf_problem *p, const double *U)
{
    int k = mf_chord_gauge(p, U);
    w->gauge_on = k >= 0;
    w->gauge = k >= 0 ? k : 0;
    return w->gauge_on;
}

void mf_newton_gauge_tangent(const mf_newton *w, mf_band *J)
{
    if (!w->gauge_on) return;
    int k = w->gauge;
    double d = fabs(*mf_band_at(J, k, k));
    mf_band_zero_row(J, k);
    for (int i = k - J->ku > 0 ? k - J->ku : 0; i <= k + J->kl && i < J->n; i++)
        *mf_band_at(J, i, k) = 0.0;
    /* The diagonal's own size (the factorization equilibrates rows and columns anyway). */
    *mf_band_at(J, k, k) = d > 0.0 ? d : 1.0;
}

void mf_newton_gauge_rhs(const mf_newton *w, double *b, int nrhs, int ldb)
{
    for (int r = 0; w->gauge_on && r < nrhs; r++)
        b[(size_t)r * (size_t)ldb + (size_t)w->gauge] = 0.0;
}

/* The scaled residual's norm over every row but the gauge's. */
static double off_gauge_norm(const mf_newton *w)
{
    double m = 0.0;
    for (int i = 0; i < w->n; i++) {
        double v = i == w->gauge ? 0.0 : fabs(w->R[i] * w->rowscale[i]);
        if (!(v <= m)) m = v;
    }
    return m;
}

/* Newton from s->U at lf with unknown `pin` held (the rotation about the chord gauged), to
 * the tolerance on every row but the pin's, or to the rounding floor (corrections below
 * FLOOR_STEP, those rows below FLOOR_RESIDUAL): 1 then, *off their norm at s->U, whose residual
 * w holds. The iterations add to *it. */
static int gauged_solve(mf_solver *s, double lf, double tol, int pin, int *it, double *off)
{
    mf_newton *w = s->nw;
    char why[256];
    const char *kind = NULL;
    int ok = 0;
    w->gauge_on = 1;
    w->gauge = pin;
    for (int k = 0; k < s->m->analysis.max_iterations; k++) {
        if (mf_newton_evaluate(w, &s->p, s->U, lf, &w->J) != MF_OK) break;
        if ((ok = (*off = off_gauge_norm(w)) <= tol)) break;
        if (mf_newton_iterate(w, &s->p, s->U, tol, ++*it, why, sizeof why, &kind) != MF_OK) break;
        if (w->n0 <= FLOOR_STEP) { /* corrections at rounding: as converged as it gets */
            ok = (*off = off_gauge_norm(w)) <= FLOOR_RESIDUAL;
            break;
        }
    }
    w->gauge_on = 0;
    w->gauge = 0;
    return ok;
}

/* A near symmetry (mf_chord_near, docs/stability.md "A near symmetry": a column that would turn
 * freely about its chord but for a small load across it, whose tangent is singular along that
 * turn to within the load's torque, 1e-10 of its bending stiffness for Q = 1e-9): from a start
 * off the chord, Newton with the rotation gauged as under the symmetry itself, to the tolerance
 * on every row but the gauge's (which carries the torque of the loads across the chord at the
 * held angle); then the shape turned rigidly to the angle where those loads' work is largest
 * (mf_chord_turn) and gauged Newton again, until a turn is below NEAR_ANGLE and the gauge's row
 * within the tolerance too (*settled = 1: s->U is an equilibrium in the loads' plane, with no
 * ungauged iteration, whose correction along the all but free turn would be the torque's
 * rounding over that stiffness; and with Q = 1e-9 every angle is within the tolerance, the
 * turn alone picks the plane), or NEAR_TURNS turns are spent (the caller's Newton goes on from
 * the last). On a failed gauged solve s->U is the start again. The iterations taken. */
static int near_gauged(mf_solver *s, double lf, double tol, int *settled)
{
    mf_newton *w = s->nw;
    int n = s->p.lay.ndof, pin = mf_chord_near_gauge(&s->p, s->U), it = 0;
    double off = 0.0, angle = INFINITY;
    *settled = 0;
    if (pin < 0) return 0;
    memcpy(w->Ustart, s->U, sizeof(double) * (size_t)n);
    for (int turn = 0;; turn++) {
        if (pin < 0 || !gauged_solve(s, lf, tol, pin, &it, &off)) {
            memcpy(s->U, w->Ustart, sizeof(double) * (size_t)n);
            return it;
        }
        if (fabs(angle) <= NEAR_ANGLE && w->norm <= fmax(tol, off)) {
            *settled = 1;
            return it;
        }
        if (turn == NEAR_TURNS || !mf_chord_turn(&s->p, s->U, &angle)) return it;
        pin = mf_chord_near_gauge(&s->p, s->U);
    }
}

/* "node 3 (s = 1.5), slope z" for an unknown's index. */
static void describe_unknown(const mf_problem *p, int dof, char *buf, size_t len)
{
    const char *axis = "xyz";
    for (int j = 0; j < p->basis->nnodes; j++) {
        int v = p->lay.vec_dof[2 * j], t = p->lay.vec_dof[2 * j + 1];
        if (dof >= v && dof < v + 2 * p->d) {
            int c = dof < t ? dof - v : dof - t;
            snprintf(buf, len, "node %d (s = %g), %s %c", j, p->basis->node_s[j],
                     dof < t ? "position" : "slope", axis[p->axis[c]]);
            return;
        }
    }
    for (int k = 0; k < p->basis->nscal; k++)
        if (p->lay.scal_dof[k] == dof) {
            snprintf(buf, len, "the tension unknown at s = %g", p->basis->scal_s[k]);
            return;
        }
    snprintf(buf, len, "unknown %d", dof);
}

int mf_newton_iterate(mf_newton *w, const mf_problem *p, double *U, double tol, int it,
                      char *why, size_t whylen, const char **kind)
{
    int n = w->n;
    double rcond;
    char where[128];
    mf_newton_gauge_tangent(w, &w->J);
    int info = mf_band_factor(&w->J, &rcond);
    if (info != 0 || !(rcond > RCOND_MIN)) {
        describe_unknown(p, info > 0 ? info - 1 : w->J.min_pivot, where, sizeof where);
        snprintf(why, whylen,
                 "singular tangent (pivot ratio %.2g) at %s: the rod is not held against "
                 "a rigid motion there, or is at a bifurcation",
                 rcond, where);
        *kind = "singular_tangent";
        return MF_ESINGULAR;
    }
    for (int i = 0; i < n; i++)
        w->dU[i] = -w->R[i];
    mf_newton_gauge_rhs(w, w->dU, 1, n);
    mf_band_solve(&w->J, w->dU);
    /* Deuflhard's restricted monotonicity test, invariant under the scaling of the
     * equations: the simplified Newton correction J^-1 R(U + alpha dU), with the factors
     * already at hand, must be shorter than the Newton step (in unknown units). */
    double n0 = step_norm(w, w->dU), alpha = 1.0, n1 = INFINITY;
    int accepted = 0;
    const double *lo = mf_newton_low_part(w, U);
    for (int ls = 0; ls < 12; ls++) {
        mf_newton_trial(w, U, lo, alpha);
        if (evaluate_into(w, p, w->Ut, w->lo_use ? w->Utlo : NULL, w->lf, w->R, NULL) == MF_OK) {
            double rn = mf_newton_residual_norm(w, w->R);
            for (int i = 0; i < n; i++)
                w->Ut2[i] = -w->R[i];
            mf_newton_gauge_rhs(w, w->Ut2, 1, n);
            mf_band_solve(&w->J, w->Ut2);
            n1 = step_norm(w, w->Ut2);
            if (isfinite(n1) && (n1 <= (1.0 - 0.25 * alpha) * n0 || rn <= tol)) {
                accepted = 1;
                break;
            }
        }
        alpha *= 0.5;
    }
    w->n0 = n0;
    w->n1 = n1;
    w->alpha = alpha;
    if (!accepted && rcond < RCOND_SUSPECT) {
        /* No step along a nearly singular tangent helps: the pivot ratio alone is just above
         * rounding on some machines (1.1e-14 for a rod on one pin), the failed search says the
         * rest. */
        describe_unknown(p, w->J.min_pivot, where, sizeof where);
        snprintf(why, whylen,
                 "singular tangent (pivot ratio %.2g) at %s: the rod is not held against "
                 "a rigid motion there, or is at a bifurcation",
                 rcond, where);
        *kind = "singular_tangent";
        return MF_ESINGULAR;
    }
    if (!accepted && n0 <= FLOOR_STEP && w->norm <= FLOOR_RESIDUAL) {
        /* At the rounding floor: the correction changes no unknown by more than rounding, and
         * no fraction of it can pass the monotonicity test. U stays; the caller's floor test
         * (stalled corrections, a residual below FLOOR_RESIDUAL) decides. */
        if (evaluate_into(w, p, U, lo, w->lf, w->R, NULL) == MF_OK) {
            w->norm = mf_newton_residual_norm(w, w->R);
            w->n1 = INFINITY;
            return MF_OK;
        }
    }
    if (!accepted) {
        snprintf(why, whylen, "line search failed at iteration %d (residual %.3g)", it, w->norm);
        *kind = "diverged";
        return MF_RETRY;
    }
    /* w->R holds the residual of the accepted step (the line search's last evaluation): the
     * tangent is assembled there only if another iteration follows. */
    memcpy(U, w->Ut, sizeof(double) * (size_t)n);
    if (w->lo_use) {
        memcpy(w->Uhi, w->Ut, sizeof(double) * (size_t)n);
        memcpy(w->Ulo, w->Utlo, sizeof(double) * (size_t)n);
        w->lo_on = 1;
        w->balance_n = 0; /* the balance cached for U was of its old low part */
    }
    w->norm = mf_newton_residual_norm(w, w->R);
    return MF_OK;
}

double mf_solver_residual_norm(const mf_solver *s, const double *R)
{
    return mf_newton_residual_norm(s->nw, R);
}

/* The net force (moment) over the load scale a converged state may leave: 1e-9 where the state
 * carries its low part (the Newton iteration's, Ulo: docs/reliability.md "The balance's rounding
 * floor", measured at 1e-10 and below on up to 1281 nodes) and its residual met the tolerance.
 * A state without it (one no iteration of mf_newton_iterate, the arc-length corrector or the
 * system's bordered Newton produced), or one accepted at the residual's floor (corrections that stopped shrinking
 * above the tolerance: a tangent near singular, as on a column compressed far past buckling),
 * keeps the rounding floor of stored positions: their relative rounding eps, which the equations
 * of a rod (EI > 0, fourth order) amplify by n^3 over n nodes, a cable's by n (one ulp moved at
 * every node of a 3 mm rod shifted its balance by 12 eps n^3 at 321 and 641 nodes), 16 eps n^3
 * where that is larger. A way point of a load step (path.c) may leave more. */
double mf_newton_balance_tolerance(const mf_solver *s)
{
    double tol = BALANCE_TOL;
    if (s->nw->at_floor || !mf_newton_low_part(s->nw, s->U)) {
        double n = s->p.basis->nnodes, amplified = s->p.EI > 0.0 ? n * n * n : n;
        tol = fmax(tol, ROUNDING_BALANCE * DBL_EPSILON * amplified);
    }
    return s->balance_tol > tol ? s->balance_tol : tol;
}

/* Whether the state s->U balances at load factor lf (issue 11, item 3): its net force within
 * mf_newton_balance_tolerance of the load scale, and its net moment within it (times L) where
 * the discretization balances moments exactly; met says whether its residual met the
 * tolerance (else it is judged at the rounding floor). 1, 0, or -1 (non-finite). */
int mf_newton_balanced(mf_solver *s, double lf, int met)
{
    mf_newton *w = s->nw;
    const mf_discretization *disc = &s->p.m->disc;
    w->at_floor = !met;
    if (mf_newton_balance(w, &s->p, s->U, lf) != MF_OK) return -1;
    /* The quartic weight is no partition of unity: its equations do not contain the global
     * balance, which it meets to its discretization error only (docs/formulation.md §8). */
    if (disc->method == MF_METHOD_LRPIM && disc->test == MF_TEST_QUARTIC) return 1;
    /* Bubnov-Galerkin (fem, rpim): a rigid rotation of the shape is a test function, so the
     * moments balance to rounding; the Petrov-Galerkin LRPIM balances them to its
     * discretization error (reported, not required). */
    int moments = disc->method != MF_METHOD_LRPIM;
    double tol = mf_newton_balance_tolerance(s);
    return w->balance <= tol && (!moments || w->balance_moment <= tol);
}

/* The same for the state the Newton iteration left, judged by its last residual norm. */
static int balanced(mf_solver *s, double lf)
{
    return mf_newton_balanced(s, lf, s->nw->norm <= s->m->analysis.tolerance);
}

/* The failure of a state whose residual converged (or reached the rounding floor) without the
 * rod balancing. */
static int unbalanced(mf_solver *s, double norm, char *why, size_t whylen)
{
    const mf_newton *w = s->nw;
    snprintf(why, whylen,
             "the residual reached %.3g but the rod's forces balance only to %.3g of the load "
             "scale (moments %.3g; required %g): rounding of the positions, amplified by the "
             "node spacing, is above the balance on %d nodes (fewer nodes resolve it)",
             norm, w->balance, w->balance_moment,
             mf_newton_balance_tolerance(s), s->p.basis->nnodes);
    s->failure.kind = "precision_floor";
    return MF_RETRY;
}

static int non_finite(mf_solver *s, char *why, size_t whylen)
{
    snprintf(why, whylen, "non-finite residual");
    s->failure.kind = "non_finite";
    return MF_RETRY;
}

/* Newton from the state w holds the residual and tangent of, to a balanced convergence. */
static int newton_loop(mf_solver *s, double lf, int maxit, double tol, int *iterations,
                       double *residual, char *why, size_t whylen)
{
    mf_newton *w = s->nw;
    int extra = 0; /* iterations past a converged residual whose state did not balance */
    for (int it = 1;; it++) {
        double norm = w->norm;
        *residual = norm;
        if (it > maxit) {
            if (extra) return unbalanced(s, norm, why, whylen);
            snprintf(why, whylen, "Newton did not converge in %d iterations (residual %.3g)", maxit,
                     norm);
            s->failure.kind = "diverged";
            return MF_RETRY;
        }
        int rc = mf_newton_iterate(w, &s->p, s->U, tol, it, why, whylen, &s->failure.kind);
        if (rc == MF_ESINGULAR) return rc;
        *iterations = it;
        if (rc != MF_OK) return rc;
        norm = w->norm;
        if (s->progress) s->progress(s->progress_ctx, -1, -1, 0, it, norm, 0);
        /* At the arithmetic floor: rounding keeps the residual of a fine 4th-order operator
         * (about eps EI/h^3) above tol, and Newton's corrections have stopped shrinking while
         * they change no unknown by more than FLOOR_STEP (relative). */
        double n0 = w->n0, n1 = w->n1, alpha = w->alpha;
        int stalled = n0 <= FLOOR_STEP && n1 > 0.25 * n0;
        if (norm <= tol ||
            (norm <= FLOOR_RESIDUAL && ((alpha == 1.0 && n1 <= tol && n0 <= 1e3 * tol) || stalled))) {
            *residual = norm;
            int b = balanced(s, lf);
            if (b) return b > 0 ? MF_OK : non_finite(s, why, whylen);
            /* Converged but unbalanced: a few more iterations (the residual's max norm may
             * hide a sum), unless the corrections are already at rounding level. */
            if (stalled || extra++ >= BALANCE_EXTRA) return unbalanced(s, norm, why, whylen);
        } else if (stalled || (alpha == 1.0 && n1 <= tol && n0 <= 1e3 * tol)) {
            /* Corrections at rounding level, the residual far above the tolerance: the
             * discretization is beyond double precision (a spacing far finer than the rest). */
            snprintf(why, whylen,
                     "the residual stalled at %.3g, above the tolerance, with corrections at "
                     "rounding level: the node spacing is too fine for double precision",
                     norm);
            s->failure.kind = "diverged";
            return MF_RETRY;
        }
        if (mf_newton_evaluate(w, &s->p, s->U, lf, &w->J) != MF_OK)
            return non_finite(s, why, whylen);
    }
}

static int solver_newton(mf_solver *s, double lf, int *iterations, double *residual, char *why,
                         size_t whylen)
{
    mf_newton *w = s->nw;
    int maxit = s->m->analysis.max_iterations;
    /* The first increment starts from an approximate shape (docs/formulation.md §13), not from
     * an equilibrium: it may need more iterations than any later one (a segmented line with
     * bending stiffness laid on a seabed took 47), and cutting the increment does not bring the
     * start closer. */
    if (s->nstep == 0 && !s->warm && !s->m->analysis.max_iterations_given)
        maxit *= MF_FIRST_ITERATIONS;
    double tol = s->m->analysis.tolerance;
    *iterations = 0;
    mf_newton_gauge(w, &s->p, s->U);
    if (mf_newton_evaluate(w, &s->p, s->U, lf, &w->J) != MF_OK) {
        snprintf(why, whylen, "non-finite residual or stretch out of the law's range");
        s->failure.kind = "non_finite";
        return MF_RETRY;
    }
    *residual = w->norm;
    if (!(w->norm <= tol)) return newton_loop(s, lf, maxit, tol, iterations, residual, why, whylen);
    /* The start's own residual within the tolerance: accepted at once at rounding level; else
     * one iteration is taken first (a load far below the load scale, as the weight of a line
     * held taut at T/(wL) = 1e9, would otherwise leave the start's shape as the answer), and
     * the start, if it balances, is kept should that iteration fail (a straight rod held at its
     * length: its tension is indeterminate, its tangent singular). */
    int b = balanced(s, lf);
    if (b < 0) return non_finite(s, why, whylen);
    if (b && w->norm <= START_ROUNDING * tol) return MF_OK;
    if (!b) return newton_loop(s, lf, maxit, tol, iterations, residual, why, whylen);
    int n = s->p.lay.ndof;
    double norm0 = w->norm;
    const char *kind = s->failure.kind;
    memcpy(w->Ustart, s->U, sizeof(double) * (size_t)n);
    if (newton_loop(s, lf, maxit, tol, iterations, residual, why, whylen) == MF_OK) return MF_OK;
    memcpy(s->U, w->Ustart, sizeof(double) * (size_t)n);
    s->failure.kind = kind;
    *iterations = 0;
    *residual = norm0;
    if (mf_newton_evaluate(w, &s->p, s->U, lf, NULL) != MF_OK || balanced(s, lf) <= 0)
        return non_finite(s, why, whylen);
    return MF_OK;
}

int mf_solver_newton(mf_solver *s, double lf, int *iterations, double *residual, char *why,
                     size_t whylen)
{
    int settled, near = near_gauged(s, lf, s->m->analysis.tolerance, &settled);
    if (settled) {
        *iterations = near;
        *residual = s->nw->norm;
        int b = balanced(s, lf);
        if (b < 0) return non_finite(s, why, whylen);
        if (b) return MF_OK;
    }
    int rc = solver_newton(s, lf, iterations, residual, why, whylen);
    *iterations += near;
    return rc;
}
