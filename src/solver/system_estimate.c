/* The error estimate of a system's points and bodies (system.h mf_system_estimate;
 * docs/accuracy.md "Adaptive nodes of a system"). A line's discretization error is an error of
 * the force it puts on what holds its ends, and the points and bodies move under it: with
 * e_F the lines' end-force errors at the solved positions (with a clamp's moment error on a
 * body; their sum on every coordinate e_G), the positions' error is delta q = K^-1 e_G, K the
 * system's stiffness (-dG/dq) on the free coordinates. Each line's e_F is read as its own
 * estimate is (estimate.c): the line alone on the estimate's coarse level of its nodes and on
 * the level below that, its ends held where the step put them, and Richardson's extrapolation
 * of its end forces with the order its three solutions show. Line by line, so that lines
 * converging at other rates, whose errors push a body opposite ways, are each extrapolated at
 * their own. */
#include "solver/estimate.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Force differences below FLOOR_TOL times Newton's tolerance of the largest end force are what
 * the solutions' convergence leaves, not discretization error (estimate.c's FLOOR_TOL). */
#define FLOOR_TOL 10.0

/* The system of y's model with every line on the coarse level of the nodes of `from` (y or a
 * coarser one of y's), not solved; each line's node count there into n[l] (0: it has no such
 * level and keeps from's nodes). NULL with *code MF_OK where it cannot be made (every line
 * without a level, or the model refused); NULL with MF_ENOMEM. */
static mf_system *coarse_system(const mf_system *from, int *n, int *code)
{
    *code = MF_OK;
    mf_model *m = mf_model_copy(from->base);
    if (!m) {
        *code = MF_ENOMEM;
        return NULL;
    }
    int any = 0;
    for (int l = 0; l < from->nline; l++) {
        const mf_basis *b = from->line[l]->p.basis;
        double *at = NULL;
        n[l] = mf_estimate_level_nodes(from->line[l]->m, b->nnodes, b->node_s, &at);
        if (n[l] < 0) {
            *code = MF_ENOMEM;
            mf_model_free(m);
            return NULL;
        }
        if (n[l] == 0) { /* too few nodes: its own, the same line again */
            at = malloc(sizeof(double) * (size_t)b->nnodes);
            if (!at) {
                *code = MF_ENOMEM;
                mf_model_free(m);
                return NULL;
            }
            memcpy(at, b->node_s, sizeof(double) * (size_t)b->nnodes);
            mf_system_line_nodes(m, l, at, b->nnodes);
            continue;
        }
        any = 1;
        mf_system_line_nodes(m, l, at, n[l]);
    }
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_system *t = any ? mf_system_alloc(m, &err) : NULL;
    mf_model_free(m);
    if (any && !t && err.code == MF_ENOMEM) *code = MF_ENOMEM;
    return t;
}

/* System c (a coarse one) at the points and bodies of y's step k, every line's state carried
 * over from `from`'s (y's step k, or a finer coarse system at that state) and balanced there
 * with its ends held: the lines' forces on their ends into c->endf and their end stiffness
 * (c's tangent). MF_OK, MF_ENOCONVERGE (a line did not balance), or another code. */
static int coarse_at(mf_system *c, const mf_system *y, int k, const mf_system *from)
{
    memcpy(c->q, y->steps[k].q, sizeof(double) * (size_t)c->nq);
    for (int l = 0; l < c->nline; l++) {
        mf_solver *s = c->line[l];
        const double *U = from == y ? y->line[l]->steps[k].U : from->line[l]->U;
        if (mf_estimate_carry(&from->line[l]->p, U, &s->p, s->U) != MF_OK) return MF_ENOMEM;
        c->pred_ok[l] = 0;
    }
    c->lf = 1.0;
    mf_system_hold_lines(c);
    int its = 0, failed = -1;
    char why[256];
    int rc = mf_system_lines_move(c, c->q, &its, why, sizeof why, &failed);
    if (rc != MF_OK) return rc;
    /* (the stiffness's scratch: the lines' forces and end stiffness at the state) */
    double lowest;
    int stable;
    size_t nk = (size_t)9 * (size_t)c->npt + (size_t)36 * (size_t)c->nbody + 1;
    double *force = malloc(sizeof(double) * ((size_t)c->nq + nk));
    if (!force) return MF_ENOMEM;
    rc = mf_system_stiffness(c, force, force + c->nq, &lowest, &stable);
    free(force);
    return rc == MF_OK ? MF_OK : rc == MF_ENOMEM ? rc : MF_ENOCONVERGE;
}

/* The error of a line's six end loads a0 (its two ends' forces, or a clamp's moments), fine
 * less exact, into e, from the same on the two coarse levels (a1, a2; a2 NULL: order 1), the
 * levels' ratios r1, r2: -(a0 - a1) / (r1^p - 1) (a0 - a1 = (1 - r1^p)(a0 - exact)), p the
 * order the three show. A difference at or below the floor is what the levels' Newton
 * convergence leaves, an error below what the estimate sees: the floor is its size (as a line's
 * own estimate where every difference is below it, estimate.c), along the difference (along a0
 * where the levels agree to the bit); loads that are zero on every level (a cable's moments)
 * have none. 0 when a load is not finite (no honest estimate), 1 else. */
static int loads_error(const double *a0, const double *a1, const double *a2, double r1,
                       double r2, double tol, double e[6])
{
    double d1 = 0.0, d2 = 0.0, scale = 0.0, norm = 0.0;
    for (int i = 0; i < 6; i++) {
        e[i] = a0[i] - a1[i];
        d1 += e[i] * e[i];
        if (a2) d2 += (a1[i] - a2[i]) * (a1[i] - a2[i]);
        scale = fmax(scale, fabs(a0[i]));
        norm += a0[i] * a0[i];
    }
    d1 = sqrt(d1);
    norm = sqrt(norm);
    if (!isfinite(d1) || !isfinite(norm) || (a2 && !isfinite(d2))) return 0;
    double floor = FLOOR_TOL * tol * scale;
    double est = mf_estimate_richardson(d1, a2 ? sqrt(d2) : NAN, r1, r2, floor);
    if (!isfinite(est)) est = floor; /* (at or below the floor) */
    for (int i = 0; i < 6; i++)
        e[i] = d1 > 0.0 ? -e[i] * est / d1 : norm > 0.0 ? -a0[i] * est / norm : 0.0;
    return 1;
}

/* Line l's end-force error at y's step k into e[2][3] (the force it exerts on its ends, fine
 * less exact) and its clamps' moment error into em[2][3] (zero without a clamp), each at the
 * order its own three solutions show, from the same on the two coarse levels (f1, m1; f2, m2
 * NULL: order 1) and the node counts n, n1, n2. 0 when it has no honest estimate (a load not
 * finite), 1 when it has. */
static int line_force_error(const mf_system *y, int k, int l, const double (*f1)[3],
                            const double (*m1)[3], const double (*f2)[3], const double (*m2)[3],
                            int n, int n1, int n2, double e[2][3], double em[2][3])
{
    double r1 = (n - 1.0) / (n1 - 1.0), r2 = f2 ? (n1 - 1.0) / (n2 - 1.0) : 2.0;
    double tol = y->base->analysis.tolerance;
    int fe = loads_error(y->steps[k].end_force[l][0], f1[0], f2 ? f2[0] : NULL, r1, r2, tol,
                         e[0]);
    int me = loads_error(y->steps[k].end_moment[l][0], m1[0], m2 ? m2[0] : NULL, r1, r2, tol,
                         em[0]);
    return fe && me;
}

/* Step k's estimate into y->q_estimate + k nq: the lines' end-force errors e_G on the free
 * coordinates through the tangent of c1 (y's at the coarse level's lines), |K^-1 e_G|; NAN
 * where a line has no honest estimate. MF_OK, MF_ENOCONVERGE (nothing written), MF_ENOMEM. */
static int step_estimate(mf_system *y, int k, mf_system *c1, mf_system *c2, const int *n1,
                         const int *n2, double (*f1)[2][3])
{
    int rc = coarse_at(c1, y, k, y);
    if (rc != MF_OK) return rc;
    double(*m1)[2][3] = f1 + y->nline; /* (the clamps' moments) */
    memcpy(f1, c1->endf, sizeof *f1 * (size_t)y->nline);
    memcpy(m1, c1->endm, sizeof *m1 * (size_t)y->nline);
    mf_system_tangent(c1, 1, c1->A);
    if (c2 && coarse_at(c2, y, k, c1) != MF_OK) c2 = NULL; /* (order 1) */
    int honest = 1;
    for (int l = 0; l < y->nline; l++) {
        double e[2][3] = {{0}}, em[2][3] = {{0}};
        int nl = y->line[l]->p.basis->nnodes;
        int two = c2 && n2[l] > 0;
        if (n1[l] == 0)
            honest = 0; /* (a line of 5 nodes or fewer: no level) */
        else
            honest &= line_force_error(y, k, l, (const double(*)[3])f1[l],
                                       (const double(*)[3])m1[l],
                                       two ? (const double(*)[3])c2->endf[l] : NULL,
                                       two ? (const double(*)[3])c2->endm[l] : NULL, nl, n1[l],
                                       n2[l], e, em);
        memcpy(c1->endf[l], e, sizeof e); /* (the errors in the loads' place) */
        memcpy(c1->endm[l], em, sizeof em);
    }
    double *q = y->q_estimate + (size_t)k * y->nq, *G = malloc(sizeof(double) * 2 * (size_t)y->nq);
    if (!G) return MF_ENOMEM;
    double *b = G + y->nq;
    mf_system_residual(c1, 1.0, 0, G);
    for (int j = 0; j < y->nfree; j++)
        b[j] = G[y->free_index[j]];
    rc = mf_system_solve_free(c1, c1->A, b);
    for (int j = 0; j < y->nfree; j++)
        q[y->free_index[j]] = honest && rc == MF_OK ? fabs(b[j]) : NAN;
    free(G);
    return MF_OK;
}

int mf_system_estimate(mf_system *y, mf_error *err)
{
    free(y->q_estimate);
    y->q_estimate = NULL;
    if (y->nstep == 0 || y->nq == 0) return MF_OK;
    int nl = y->nline;
    y->q_estimate = malloc(sizeof(double) * (size_t)y->nstep * (size_t)y->nq);
    int *n1 = calloc(2 * (size_t)nl, sizeof(int));
    double(*f1)[2][3] = malloc(sizeof *f1 * 2 * (size_t)nl); /* (forces, moments) */
    if (!y->q_estimate || !n1 || !f1) {
        free(n1);
        free(f1);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    int *n2 = n1 + nl;
    for (size_t i = 0; i < (size_t)y->nstep * (size_t)y->nq; i++)
        y->q_estimate[i] = y->free_[i % (size_t)y->nq] ? NAN : 0.0;
    /* The static stage's steps (a later stage's model is not the base's); a line under seabed
     * friction (its coarse levels need the slip's reference) has none. */
    int possible = y->nfree > 0;
    for (int l = 0; l < nl; l++) {
        const mf_seabed *bed = &y->base->line[l].seabed;
        possible &= !(bed->present && bed->friction > 0.0) && y->line[l]->nstep == y->nstep;
    }
    int rc = MF_OK;
    mf_system *c1 = possible ? coarse_system(y, n1, &rc) : NULL, *c2 = NULL;
    if (c1) c2 = coarse_system(c1, n2, &rc);
    for (int k = 0; c1 && rc == MF_OK && k < y->nstep; k++) {
        const mf_step *ls = &y->line[0]->steps[k];
        if (y->steps[k].stage != 0 || ls->stage != 0) continue;
        int ok = 1;
        for (int l = 0; l < nl; l++)
            ok &= y->line[l]->steps[k].U && y->line[l]->steps[k].nU >= y->line[l]->p.lay.ndof;
        if (ok) rc = step_estimate(y, k, c1, c2, n1, n2, f1);
        if (rc == MF_ENOCONVERGE) rc = MF_OK; /* (that step without) */
    }
    mf_system_free(c2);
    mf_system_free(c1);
    free(n1);
    free(f1);
    if (rc != MF_OK) return mf_error_set(err, rc, "out of memory");
    return MF_OK;
}
