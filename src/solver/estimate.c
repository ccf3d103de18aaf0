/* The error estimate of a recorded step (estimate.h, docs/accuracy.md "Error estimate"): the
 * step's model solved again on a node set 1.5 times coarser (each gap between joints,
 * attachments and point loads coarsened alike) and on one 1.5 times coarser than that, each by
 * Newton from the finer solution, and Richardson's extrapolation with the order the three
 * solutions show; order 1 where the fine level has a kink or a layer it does not resolve. */
#include "solver/estimate.h"
#include "solver/newton.h"
#include "solver/record.h"
#include "physics/fields.h"
#include "physics/loads.h"
#include "physics/seabed.h"
#include "basis/pim.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* Relative differences below FLOOR_TOL times Newton's tolerance (analysis.tolerance, on the
 * scaled residual) are what the fine and coarse solutions' convergence leaves, not
 * discretization error: no order can be read there (and never below FLOOR_MIN, rounding). */
#define FLOOR_TOL 10.0
#define FLOOR_MIN 1e-13
/* The coarse levels' spacing over the finer level's. Every other node (2) left the coarsest
 * level of short segments and of layers outside the asymptotic range (a chain-wire-chain's 40 m
 * end segment with 12 intervals on 151 nodes had 3 at the coarsest level and read order 2.2
 * where the fine level converges at 5: the position estimate 6 times the error); 1.5 keeps
 * both levels closer to the fine one, at 1.1 times the fine level's unknowns in the two solves
 * together instead of 0.75. */
#define LEVEL_RATIO 1.5
/* A coarse level's stiffness continuation (stiffen) raises k this many times per solve:
 * tenfold, as path.c's, stalled at the rounding floor on the 81-node laid line's 41-node level
 * (at k = 6.7e8 of 1e9); threefold reaches k. */
#define STIFFEN 3.0
/* The fewest nodes a coarse level may have: below it the coarse solution is not a
 * discretization of the same problem in any useful sense. */
#define MIN_NODES 4
/* The observed order is bounded to the range the methods show on smooth solutions
 * (docs/methods.md: 2 to 7); outside it the three solutions are not in the asymptotic range. */
#define P_MIN 1.0
#define P_MAX 7.0

static int is_kept(const mf_model *m, double s)
{
    for (int k = 1; k < m->nprop; k++)
        if (m->prop[k].s0 == s) return 1;
    for (int a = 0; a < m->nattach; a++)
        if (m->attach[a].s == s) return 1;
    /* a point load's kink: a coarse level without its node is another discretization (the
     * force between nodes), whose difference is not the fine level's error */
    for (int j = 0; j < m->npoint; j++)
        if (m->point[j].s == s) return 1;
    return 0;
}

/* A coarse solution: its problem, state and workspace, its fields at its nodes and its
 * reactions (model axes). */
typedef struct {
    mf_model *m;
    mf_solver c;
    int ok;
    mf_fields f, finer; /* its fields at its nodes, and the finer level's there */
    double reaction[MF_MAX_SUPPORTS][3];
} level;

static void level_free(level *l)
{
    mf_fields_free(&l->f);
    mf_fields_free(&l->finer);
    if (l->c.nw) mf_newton_free(l->c.nw);
    free(l->c.U);
    if (l->m) mf_problem_free(&l->c.p);
    mf_model_free(l->m);
    memset(l, 0, sizeof *l);
}

int mf_estimate_carry(const mf_problem *pf, const double *Uf, const mf_problem *p, double *U)
{
    mf_eval *e = malloc(sizeof *e);
    if (!e) return MF_ENOMEM;
    const mf_basis *nb = p->basis;
    for (int j = 0; j < nb->nnodes; j++) {
        mf_field f;
        mf_eval_inside(pf->basis, nb->node_s[j], e);
        mf_field_at(pf, e, Uf, &f);
        for (int c = 0; c < p->d; c++) {
            U[p->lay.vec_dof[2 * j] + c] = f.r[0][c] + pf->origin[c] - p->origin[c];
            U[p->lay.vec_dof[2 * j + 1] + c] = f.r[1][c];
        }
    }
    for (int v = 2 * nb->nnodes + 1; v < nb->nvec; v += 2)
        for (int c = 0; c < p->d; c++)
            U[p->lay.vec_dof[v] + c] = U[p->lay.vec_dof[2 * nb->vec_block[v] + 1] + c];
    for (int k = 0; k < nb->nscal; k++) {
        mf_field f;
        mf_eval_inside(pf->basis, nb->scal_s[k], e);
        mf_field_at(pf, e, Uf, &f);
        U[p->lay.scal_dof[k]] = f.lambda;
    }
    free(e);
    return MF_OK;
}

/* A stiff seabed's penalty (k = 1e9 on a laid line) fails a coarse level's Newton from the fine
 * solution carried over (the fine level's penetrations, w/k, are below what the coarse
 * interpolant resolves, so the coarse residual starts at k times its misfit): the level is then
 * solved from that start on a seabed of the solver's soft stiffness (a penetration of 1e-5 L,
 * path.c's continuation), raised STIFFEN times per solve to k. MF_OK, or Newton's code. */
static int stiffen(mf_solver *c, double lf, double k)
{
    double w = fabs(mf_line_weight(c->m)), kj = w > 0 ? fmin(1e5 * w / c->p.L, k) : 1e-4 * k;
    int rc = MF_OK;
    for (;;) {
        int it = 0;
        double res = 0.0;
        char why[256];
        mf_problem_seabed_stiffness(&c->p, kj);
        rc = mf_solver_newton(c, lf, &it, &res, why, sizeof why);
        if (rc != MF_OK || kj >= k) break;
        kj = fmin(STIFFEN * kj, k);
    }
    return rc;
}

/* Seabed friction on a coarse level p of step st (mf_estimate_step): the fine problem's
 * coefficient and regularization, and its slip reference at p's own quadrature points, read from
 * the previous recorded step's fine solution (the fine level's reference is that state at its
 * points, path.c; a step cut back slipped from a sub-step instead, nearly the same). MF_OK (also
 * when no friction acts: none, or the static stage, which is frictionless), MF_RETRY when the
 * previous state is not on the problem in force (a stage that changes the length: its node set
 * moved), MF_ENOMEM. */
static int level_friction(const mf_solver *s, const mf_step *st, mf_problem *p)
{
    const mf_problem *pf = &s->p;
    if (!(pf->m->seabed.present && pf->friction > 0.0)) return MF_OK;
    p->friction = pf->friction;
    p->slip_eps = pf->slip_eps;
    if (st->stage == 0) return MF_OK;
    ptrdiff_t k = st - s->steps;
    if (k < 1 || k >= s->nstep || st->stage > s->base->nstage) return MF_RETRY;
    const mf_step *prev = &s->steps[k - 1];
    const mf_stage *sg = &s->base->stage[st->stage - 1];
    for (int j = 0; j < sg->nset; j++)
        if (!strcmp(sg->set[j].path, "rod.length")) return MF_RETRY;
    if (!prev->U || prev->nnodes != pf->basis->nnodes || prev->nU < pf->lay.ndof) return MF_RETRY;
    int nq = p->table.nq;
    mf_eval *e = malloc(sizeof *e);
    free(p->friction_ref);
    p->friction_ref = malloc(sizeof(double[3]) * (size_t)(nq > 0 ? nq : 1));
    if (!e || !p->friction_ref) {
        free(e);
        return MF_ENOMEM;
    }
    for (int iq = 0; iq < nq; iq++) {
        mf_field f;
        mf_eval_inside(pf->basis, p->table.q[iq].s, e);
        mf_field_at(pf, e, prev->U, &f);
        for (int c = 0; c < 3; c++)
            p->friction_ref[iq][c] = f.r[0][c] + pf->origin[c] - p->origin[c];
    }
    free(e);
    return MF_OK;
}

/* Solves s's model on the nodes at[0..nc-1] at step st's load factor, its held components where
 * the step's solution (state Ufine of problem pf) holds them, warm-started from that solution.
 * l->ok = 1 when it converged. MF_OK or MF_ENOMEM. */
static int solve_level(mf_solver *s, const mf_step *st, const mf_problem *pf, const double *Ufine,
                       const double (*Rfine)[3], int nc, const double *at, int stiff, level *l)
{
    memset(l, 0, sizeof *l);
    mf_error err;
    memset(&err, 0, sizeof err);
    l->m = mf_model_copy(s->m);
    double *pos = malloc(sizeof(double) * (size_t)nc);
    if (!l->m || !pos) {
        free(pos);
        mf_model_free(l->m);
        l->m = NULL;
        return MF_ENOMEM;
    }
    memcpy(pos, at, sizeof(double) * (size_t)nc);
    free(l->m->disc.positions);
    l->m->disc.positions = pos;
    l->m->disc.nodes = nc;
    l->m->disc.nodes_given = 1;
    /* A clamp along the step's own slope there (the model holds the last one: a system's body
     * turns a clamp from step to step, docs/systems.md "Clamped ends"). */
    for (int e = 0; e < 2 && e < pf->nsupport; e++) {
        mf_end *me = e ? &l->m->end : &l->m->start;
        if (!me->has_tangent || !pf->end[e].clamp) continue;
        const double *r1 = Ufine + pf->lay.vec_dof[2 * pf->end[e].node + 1];
        memset(me->tangent, 0, sizeof me->tangent);
        for (int c = 0; c < pf->d; c++)
            me->tangent[pf->axis[c]] = r1[c];
    }
    mf_problem *p = &l->c.p;
    if (mf_problem_init_dim(p, l->m, pf->d, &err) != MF_OK) {
        mf_model_free(l->m);
        l->m = NULL;
        return MF_OK; /* not ok: no estimate */
    }
    memcpy(p->origin, pf->origin, sizeof p->origin);
    if (mf_problem_refresh(p, &err) != MF_OK || p->basis->nnodes != nc) return MF_OK;
    /* The penalty as the step was solved with (a stiffness continuation may be under way). */
    p->seabed_k = pf->seabed_k;
    p->seabed_band = pf->seabed_band;
    p->zb = pf->zb;
    int fr = level_friction(s, st, p);
    if (fr != MF_OK) return fr == MF_ENOMEM ? fr : MF_OK;
    l->c.m = l->m;
    l->c.nstep = 1; /* a warm start: the first step's extra iterations do not apply */
    l->c.U = malloc(sizeof(double) * (size_t)(p->lay.ndof > 0 ? p->lay.ndof : 1));
    l->c.nw = mf_newton_alloc(p);
    if (!l->c.U || !l->c.nw || mf_estimate_carry(pf, Ufine, p, l->c.U) != MF_OK) return MF_ENOMEM;
    /* The held components where the step held them: its solution's positions at its supports
     * (a static stage moves them with its parameter; the problem in force holds the last). */
    for (int k = 0; k < p->nsupport && k < pf->nsupport; k++)
        for (int c = 0; c < p->d; c++)
            if (p->end[k].fixed & (1u << c))
                p->end[k].target[c] = Ufine[pf->lay.vec_dof[2 * pf->end[k].node] + c];
    int it = 0;
    double res = 0.0;
    char why[256];
    l->c.failure.kind = "";
    int rc = mf_solver_newton(&l->c, st->load_factor, &it, &res, why, sizeof why);
    if (rc == MF_RETRY && stiff && p->seabed_k > 0.0) {
        if (mf_estimate_carry(pf, Ufine, p, l->c.U) != MF_OK) return MF_ENOMEM;
        rc = stiffen(&l->c, st->load_factor, pf->seabed_k);
    }
    if (rc != MF_OK) return MF_OK;
    for (int k = 0; k < p->nsupport; k++)
        for (int c = 0; c < p->d; c++)
            l->reaction[k][p->axis[c]] = l->c.nw->reaction[k][c];
    rc = mf_record_fields(p, l->c.U, st->load_factor, (const double(*)[3])l->reaction, nc,
                          p->basis->node_s, &l->f);
    /* The finer solution at the same points. */
    if (rc == MF_OK)
        rc = mf_record_fields(pf, Ufine, st->load_factor, Rfine, nc, p->basis->node_s, &l->finer);
    if (rc == MF_ENOMEM) return rc;
    l->ok = rc == MF_OK;
    if (l->ok && p->friction_ref) mf_estimate_kink_window(s->m, p->basis, &l->finer, &l->f);
    return MF_OK;
}

/* The differences between fields a and b at the same points, and between their reactions:
 * position over L, tension over tscale, reactions over rscale. */
static void differences(const mf_fields *a, const mf_fields *b, const double (*ra)[3],
                        const double (*rb)[3], int nsup, double L, double tscale, double rscale,
                        double d[3])
{
    double dp = 0.0, dt = 0.0, dr = 0.0;
    for (int i = 0; i < a->n && i < b->n; i++) {
        if (!isfinite(a->s[i])) continue; /* (a point left out, layered_estimate) */
        double dx = a->x[i] - b->x[i], dy = a->y[i] - b->y[i], dz = a->z[i] - b->z[i];
        dp = fmax(dp, sqrt(dx * dx + dy * dy + dz * dz));
        dt = fmax(dt, fabs(a->tension[i] - b->tension[i]));
    }
    for (int e = 0; e < nsup; e++)
        for (int c = 0; c < 3; c++)
            dr = fmax(dr, fabs(ra[e][c] - rb[e][c]));
    d[0] = L > 0 ? dp / L : NAN;
    d[1] = tscale > 0 ? dt / tscale : NAN;
    d[2] = rscale > 0 ? dr / rscale : NAN;
}

/* Richardson's estimate of the fine error from d1 = |u_h - u_H1| and d2 = |u_H1 - u_H2|, with
 * e(h) = C h^p and the spacings' ratios H1 = r1 h, H2 = r2 H1 (the node counts'): p where
 * (r1^p r2^p - r1^p) / (r1^p - 1) = d2 / d1 (bisection: the left side grows with p), bounded to
 * [P_MIN, P_MAX], then d1 / (r1^p - 1). Without a second difference, or where d2 <= d1 shows
 * no convergence between the coarse levels, the order P_MIN (the most cautious). NAN below
 * the floor. */
static double richardson(double d1, double d2, double r1, double r2, double floor)
{
    if (!isfinite(d1) || d1 <= floor) return NAN;
    double p = P_MIN;
    if (isfinite(d2) && d2 > d1) {
        double lo = P_MIN, hi = P_MAX, want = d2 / d1;
        for (int it = 0; it < 60; it++) {
            double mid = 0.5 * (lo + hi), a = pow(r1, mid);
            if ((a * pow(r2, mid) - a) / (a - 1.0) < want)
                lo = mid;
            else
                hi = mid;
        }
        p = 0.5 * (lo + hi);
    }
    return d1 / (pow(r1, p) - 1.0);
}

/* The node set of the level below one of n nodes at s into *at (caller frees): each gap between
 * the ends and the kept nodes (is_kept), of m intervals, gets round(m / ratio) of them (at least
 * 1), their nodes at equal steps of the node index, so that a graded set keeps its grading and
 * every segment is coarsened alike; with snap, each moved to the nearest node of s (a subset).
 * Its count, 0 when fewer than MIN_NODES or no fewer than n, -1 out of memory. */
static int next_level(const mf_model *m, int n, const double *s, double ratio, int snap,
                      double **at)
{
    *at = malloc(sizeof(double) * (size_t)n);
    if (!*at) return -1;
    int nc = 0;
    for (int a = 0; a < n - 1;) {
        int b = a + 1;
        while (b < n - 1 && !is_kept(m, s[b]))
            b++;
        int mg = b - a, mc = (int)lround(mg / ratio);
        if (mc < 1) mc = 1;
        for (int j = 0; j < mc; j++) {
            double xi = a + (double)j * mg / mc;
            int i = snap ? (int)lround(xi) : (int)xi;
            (*at)[nc++] = snap ? s[i] : s[i] + (xi - i) * (s[i + 1] - s[i]);
        }
        a = b;
    }
    (*at)[nc++] = s[n - 1];
    if (nc < MIN_NODES || nc >= n) {
        free(*at);
        *at = NULL;
        return 0;
    }
    return nc;
}

/* The level below the finer one (problem pf, state U, reactions R) solved into l (l->ok when
 * it converged), its node count into *nc (0: none). The level of LEVEL_RATIO first; when its
 * Newton fails, every other node of the finer level (a subset, on which the carried state is
 * the finer solution itself: the snag's first step, its hook lifted 2 m between two
 * touchdowns, fails from the other); on a seabed then the first through the stiffness
 * continuation (stiffen: the 57-node level of the lazy wave, k = 1e6, and the levels of a laid
 * line on k = 1e9). MF_OK or MF_ENOMEM. */
static int coarse_level(mf_solver *s, const mf_step *st, const mf_problem *pf, const double *U,
                        const double (*R)[3], level *l, int *nc)
{
    int rc = MF_OK, passes = pf->seabed_k > 0.0 ? 3 : 2;
    memset(l, 0, sizeof *l);
    *nc = 0;
    for (int pass = 0; pass < passes && rc == MF_OK && !l->ok; pass++) {
        double *at = NULL;
        level_free(l);
        int subset = pass == 1;
        *nc = next_level(s->m, pf->basis->nnodes, pf->basis->node_s,
                         subset ? 2.0 : LEVEL_RATIO, subset, &at);
        if (*nc < 0) return MF_ENOMEM;
        if (*nc > 0) rc = solve_level(s, st, pf, U, R, *nc, at, pass == 2, l);
        free(at);
    }
    return rc;
}

/* The nodes s[0 .. n-1] with the layers of the windows (c, l, h)[0 .. nw-1] resolved: nodes
 * from a quarter of the layer l at c, growing by LAYERED_RATIO up to the spacing h, within
 * LAYERED_SPAN spacings h of c, none nearer than an eighth of the layer to another; into *at
 * (caller frees), their count; -1 out of memory. */
#define LAYERED_RATIO 1.2
#define LAYERED_SPAN 2.0
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int layered(const double *s, int n, const double *c, const double *l, const double *h,
                   int nw, double **at)
{
    int cap = n + 2;
    double tiny = HUGE_VAL;
    for (int w = 0; w < nw; w++) {
        cap += 2 * (int)ceil(log(LAYERED_SPAN * 4.0 * h[w] / l[w] + 1.0) / log(LAYERED_RATIO)) +
               2 * (int)ceil(4.0 * LAYERED_SPAN) + 4;
        tiny = fmin(tiny, 0.125 * l[w]);
    }
    double *x = malloc(sizeof(double) * (size_t)cap);
    if (!x) return -1;
    memcpy(x, s, sizeof(double) * (size_t)n);
    int m = n;
    for (int w = 0; w < nw; w++)
        for (int side = -1; side <= 1; side += 2) {
            double d = side < 0 ? 0.25 * l[w] : 0.0, dx = 0.25 * l[w];
            while (d < LAYERED_SPAN * h[w] && m < cap) {
                double p = c[w] + side * d;
                int i = mf_interval(n, s, p);
                /* not nearer than half the graded spacing to a node already there (a jump of
                 * the spacing next to a node, 30-fold, failed the level's Newton) */
                double gap = fmax(0.5 * dx, tiny);
                if (p > s[0] && p < s[n - 1] && p - s[i] >= gap && s[i + 1] - p >= gap)
                    x[m++] = p;
                d += dx;
                dx = fmin(LAYERED_RATIO * dx, h[w]);
            }
        }
    qsort(x, (size_t)m, sizeof(double), cmp_double);
    /* two windows' nodes may fall together: one of them */
    int k = 1;
    for (int i = 1; i < m; i++)
        if (x[i] - x[k - 1] >= tiny || i == m - 1) x[k++] = x[i];
    x[k - 1] = s[n - 1];
    *at = x;
    return k;
}

/* Richardson's estimate of the solution U of problem p (reactions R) into est, from its two
 * coarser levels (coarse_level), order 1 when order1; the resting ends' vertical reactions left
 * out of the differences. *ok when the first level was solved. sc: L, tscale, rscale. */
static int levels_estimate(mf_solver *s, const mf_step *st, const mf_problem *p, const double *U,
                           const double (*R)[3], int order1, const mf_resting *rest, int nrest,
                           const double sc[3], double floor, double est[3], int *ok)
{
    level l1, l2;
    int n = p->basis->nnodes, n1 = 0, n2 = 0, rc = coarse_level(s, st, p, U, R, &l1, &n1);
    memset(&l2, 0, sizeof l2);
    *ok = rc == MF_OK && l1.ok;
    est[0] = est[1] = est[2] = NAN;
    if (*ok) {
        double r0[MF_MAX_SUPPORTS][3], r1[MF_MAX_SUPPORTS][3], r2[MF_MAX_SUPPORTS][3];
        double d1[3], d2[3] = {NAN, NAN, NAN};
        memcpy(r0, R, sizeof(double[3]) * (size_t)st->nsupport);
        memcpy(r1, l1.reaction, sizeof r1);
        for (int j = 0; j < nrest; j++)
            r0[rest[j].support][2] = r1[rest[j].support][2] = 0.0;
        differences(&l1.finer, &l1.f, (const double(*)[3])r0, (const double(*)[3])r1,
                    st->nsupport, sc[0], sc[1], sc[2], d1);
        rc = coarse_level(s, st, &l1.c.p, l1.c.U, (const double(*)[3])l1.reaction, &l2, &n2);
        if (rc == MF_OK && l2.ok) {
            memcpy(r2, l2.reaction, sizeof r2);
            for (int j = 0; j < nrest; j++)
                r2[rest[j].support][2] = 0.0;
            differences(&l2.finer, &l2.f, (const double(*)[3])r1, (const double(*)[3])r2,
                        st->nsupport, sc[0], sc[1], sc[2], d2);
        }
        for (int q = 0; q < 3; q++)
            est[q] = richardson(d1[q], order1 ? NAN : d2[q], (n - 1.0) / (n1 - 1.0),
                                n2 > 0 ? (n1 - 1.0) / (n2 - 1.0) : 2.0, floor);
    }
    level_free(&l2);
    level_free(&l1);
    return rc;
}

/* The node set of the level below one of n nodes at s (next_level), with the layers of the
 * windows (c, l)[0 .. nw-1] resolved (layered), each graded up to this level's own spacing there
 * and spanning LAYERED_SPAN of it (the step's spacing h left an eightfold jump from the graded
 * nodes to the plain ones on level C of the 241-node laid line on k = 1e7, 171 nodes, whose
 * Newton then failed: the spans' part fell back to B's difference, which holds B's own layer
 * error, and the position's effectivity was 9.1); its count into *nc (0: none). MF_OK or
 * MF_ENOMEM. */
static int layered_level(const mf_model *m, int n, const double *s, const double *c,
                         const double *l, int nw, double **plain, int *np, double **at, int *nc)
{
    *at = NULL;
    *nc = 0;
    *np = next_level(m, n, s, LEVEL_RATIO, 0, plain);
    if (*np < 0) return MF_ENOMEM;
    if (*np == 0) return MF_OK;
    double hl[16];
    for (int w = 0; w < nw && w < 16; w++) {
        int i = mf_interval(*np, *plain, c[w]);
        hl[w] = (*plain)[i + 1] - (*plain)[i];
    }
    *nc = layered(*plain, *np, c, l, hl, nw, at);
    return *nc < 0 ? MF_ENOMEM : MF_OK;
}

/* Level l on the nodes at[0 .. nc-1] solved again from the step's solution, when it failed
 * from the finer level's (a laid line on k = 1e7 and 1e9 at 161 nodes), and compared with the
 * finer level all the same. MF_OK or MF_ENOMEM. */
static int retry_level(mf_solver *s, const mf_step *st, const level *finer, int nc,
                       const double *at, level *l)
{
    level_free(l);
    int rc = solve_level(s, st, &s->p, st->U, (const double(*)[3])st->reaction, nc, at, 1, l);
    if (rc != MF_OK || !l->ok) return rc;
    mf_fields_free(&l->finer);
    rc = mf_record_fields(&finer->c.p, finer->c.U, st->load_factor,
                          (const double(*)[3])finer->reaction, nc, l->c.p.basis->node_s,
                          &l->finer);
    l->ok = rc == MF_OK;
    return rc == MF_ENOMEM ? rc : MF_OK;
}

/* Where a contact layer is not resolved (mf_estimate_unresolved_contacts): the step's solution
 * against the same nodes with the layers resolved (layered, level A), whose difference at the
 * step's nodes is the layers' part of the error, plus the spans' part: Richardson's from A and
 * the step's two coarser levels with the same layer nodes added (B, C), whose differences are
 * then the spans' alone. *ok when A and B were solved. */
static int layered_estimate(mf_solver *s, const mf_step *st, const double *c, const double *l,
                            const double *h, int nw, int order1, const mf_resting *rest,
                            int nrest, const double sc[3], double floor, double est[3], int *ok)
{
    const mf_problem *pf = &s->p;
    const double(*R)[3] = (const double(*)[3])st->reaction;
    int n = pf->basis->nnodes, n1 = 0, n2 = 0, nb = 0, nc = 0;
    double *at = NULL, *p1 = NULL, *p2 = NULL, *bt = NULL, *ct = NULL;
    *ok = 0;
    level la, lb, lc;
    memset(&la, 0, sizeof la);
    memset(&lb, 0, sizeof lb);
    memset(&lc, 0, sizeof lc);
    int na = layered(pf->basis->node_s, n, c, l, h, nw, &at), rc = MF_OK;
    if (na < 0) return MF_ENOMEM;
    rc = solve_level(s, st, pf, st->U, R, na, at, 1, &la);
    if (rc == MF_OK && la.ok)
        rc = layered_level(s->m, n, pf->basis->node_s, c, l, nw, &p1, &n1, &bt, &nb);
    if (rc == MF_OK && nb > 0)
        rc = solve_level(s, st, &la.c.p, la.c.U, (const double(*)[3])la.reaction, nb, bt, 1, &lb);
    if (rc == MF_OK && nb > 0 && !lb.ok) rc = retry_level(s, st, &la, nb, bt, &lb);
    if (rc == MF_OK && lb.ok)
        rc = layered_level(s->m, n1, p1, c, l, nw, &p2, &n2, &ct, &nc);
    if (rc == MF_OK && nc > 0)
        rc = solve_level(s, st, &lb.c.p, lb.c.U, (const double(*)[3])lb.reaction, nc, ct, 1, &lc);
    if (rc == MF_OK && nc > 0 && !lc.ok)
        rc = retry_level(s, st, &lb, nc, ct, &lc);
    if (rc == MF_OK && lb.ok) {
        double r0[MF_MAX_SUPPORTS][3], ra[MF_MAX_SUPPORTS][3], rb[MF_MAX_SUPPORTS][3];
        double rcc[MF_MAX_SUPPORTS][3], d[3], d1[3], d2[3] = {NAN, NAN, NAN};
        memcpy(r0, R, sizeof(double[3]) * (size_t)st->nsupport);
        memcpy(ra, la.reaction, sizeof ra);
        memcpy(rb, lb.reaction, sizeof rb);
        memcpy(rcc, lc.reaction, sizeof rcc);
        for (int j = 0; j < nrest; j++) {
            int e = rest[j].support;
            r0[e][2] = ra[e][2] = rb[e][2] = rcc[e][2] = 0.0;
        }
        /* At the step's own nodes only: between them, inside an unresolved layer, its recovered
         * tension integrates the bed's reaction of an interpolant that dips through the bed (at
         * k = 1e9 by far more than w / k), which is not what its nodes report. */
        for (int i = 0; i < la.finer.n; i++) {
            double si = la.finer.s[i];
            int j = mf_interval(n, pf->basis->node_s, si);
            if (si != pf->basis->node_s[j] && si != pf->basis->node_s[j + 1])
                la.finer.s[i] = NAN;
        }
        differences(&la.finer, &la.f, (const double(*)[3])r0, (const double(*)[3])ra,
                    st->nsupport, sc[0], sc[1], sc[2], d);
        differences(&lb.finer, &lb.f, (const double(*)[3])ra, (const double(*)[3])rb,
                    st->nsupport, sc[0], sc[1], sc[2], d1);
        if (lc.ok)
            differences(&lc.finer, &lc.f, (const double(*)[3])rb, (const double(*)[3])rcc,
                        st->nsupport, sc[0], sc[1], sc[2], d2);
        *ok = 1;
        double r1 = (n - 1.0) / (n1 - 1.0);
        for (int q = 0; q < 3; q++) {
            double e = richardson(d1[q], order1 ? NAN : d2[q], r1,
                                  n2 > 0 ? (n1 - 1.0) / (n2 - 1.0) : 2.0, floor);
            /* Without C the spans' order is not read: they are smooth on A and B (their layers
             * resolved alike), so the lowest order the methods show on smooth solutions, 2
             * (docs/methods.md), not a kink's 1 (the 161-node laid line on k = 1e7, whose C
             * failed: the position 9 times its error at order 1, 4.2 at order 2) */
            if (!lc.ok && !order1 && isfinite(e)) e = d1[q] / (r1 * r1 - 1.0);
            double a = d[q] > floor ? d[q] : NAN;
            est[q] = isnan(a) ? e : isnan(e) ? a : a + e;
        }
    }
    free(at);
    free(p1);
    free(p2);
    free(bt);
    free(ct);
    level_free(&lc);
    level_free(&lb);
    level_free(&la);
    return rc;
}

/* mf_estimate_step, and with layers = 0 mf_estimate_preview: no layered level (the plain levels
 * at order 1 where a contact layer is unresolved, as when the layered level fails), and none at
 * all in its place where the parts read without levels already pass `above` (> 0). */
static int estimate_step(mf_solver *s, const mf_step *st, int layers, double above,
                         double est[3])
{
    est[0] = est[1] = est[2] = NAN;
    const mf_problem *pf = &s->p;
    int n = pf->basis->nnodes;
    if (st->nodes.n != n || !st->U) return MF_OK; /* (seabed friction: level_friction) */
    const double(*R)[3] = (const double(*)[3])st->reaction;
    double sc[3] = {pf->L, 0.0, 0.0};
    for (int i = 0; i < n; i++)
        sc[1] = fmax(sc[1], fabs(st->nodes.tension[i]));
    for (int e = 0; e < st->nsupport; e++)
        for (int c = 0; c < 3; c++)
            sc[2] = fmax(sc[2], fabs(st->reaction[e][c]));
    double floor = fmax(FLOOR_TOL * s->m->analysis.tolerance, FLOOR_MIN);
    /* A resting end's vertical reaction is left out of the levels' differences (they do not
     * measure it: mf_estimate_resting) and estimated against its first integral (er, and its
     * tension et); friction's tension next to a cable's kink, which the levels leave out, has
     * its own part (ek). */
    mf_resting rest[2];
    int nrest = mf_estimate_resting(pf, st, rest, 2), ok = 0, rc = MF_OK;
    if (nrest > 2) nrest = 2;
    double er = 0.0, et = 0.0, ek = mf_estimate_kink_tension(pf, st, sc[1]);
    for (int j = 0; j < nrest; j++) {
        int e = rest[j].support;
        er = fmax(er, fabs(R[e][2] - rest[j].vertical));
        et = fmax(et, fabs(st->nodes.tension[e == 0 ? 0 : n - 1] - rest[j].tension));
    }
    er = sc[2] > 0 ? er / sc[2] : 0.0;
    et = sc[1] > 0 ? et / sc[1] : 0.0;
    /* Order 1 at a cable's kink or a clamp's unresolved layer: no second difference. */
    int order1 = mf_estimate_kinks(s->m, NULL, 0) > 0 || mf_estimate_unresolved_clamp(pf, st);
    double c[16], l[16], h[16];
    int stiff = 0,
        nw = mf_estimate_unresolved_contacts(pf, st, rest, nrest, c, l, h, 16, &stiff);
    int unresolved = nw > 0;
    /* (with a kink or a clamp's layer, order 1 as before: on the snag, its hook a kink between
     * two touchdowns, the layered estimate led the adaptive passes to a node set whose stage
     * diverged) */
    if (order1) nw = 0;
    order1 = order1 || stiff;
    /* The preview: where the layered level would be solved, none when the parts without levels
     * already pass `above` (elsewhere the levels' estimate is the estimate, and spaces the next
     * nodes: the snag's kink, order 1, above its resting ends' part), the plain levels else. */
    int skip = !layers && nw > 0 && above > 0.0 && fmax(er, fmax(et, ek)) > above;
    if (!layers) nw = 0;
    if (nw > 0)
        rc = layered_estimate(s, st, c, l, h, nw, order1, rest, nrest, sc, floor, est, &ok);
    if (rc == MF_OK && !ok && !skip)
        rc = levels_estimate(s, st, pf, st->U, R, order1 || unresolved, rest, nrest, sc, floor,
                             est, &ok);
    if (rc != MF_OK || (!ok && !skip)) return rc;
    /* The parts of the first integral and the kink above the floor; where they and every
     * difference are below, the floor (the levels were solved: an error below what the estimate
     * sees, not a failure, which a null of every component would read as, adapt.c). */
    if (ek > floor) est[1] = isnan(est[1]) ? ek : est[1] + ek;
    if (ok && isnan(est[0]) && isnan(est[1]) && isnan(est[2])) {
        /* Every difference below the floor on solved levels (a straight column's exact state):
         * the floor is the estimate, not "none". */
        if (nrest > 0)
            er = fmax(er, floor);
        else
            est[0] = floor;
    }
    if (nrest > 0 && er >= floor) est[2] = isnan(est[2]) ? er : fmax(est[2], er);
    if (et > floor) est[1] = isnan(est[1]) ? et : fmax(est[1], et);
    return rc;
}

/* Marks step st of s (when it is one of s's) previewed or not. */
static void mark_preview(mf_solver *s, const mf_step *st, int previewed)
{
    ptrdiff_t k = st - s->steps;
    if (k >= 0 && k < s->nstep) s->steps[k].previewed = previewed;
}

int mf_estimate_step(mf_solver *s, const mf_step *st, double est[3])
{
    /* On an adaptive pass, a step whose touchdown layer is unresolved cannot meet the
     * tolerance (adapt.c): the preview. */
    int preview = 0;
    if (s->estimate_preview > 0.0 && st->nodes.n == s->p.basis->nnodes && st->U) {
        double c[16], l[16], h[16];
        int stiff = 0,
            nw = mf_estimate_unresolved_contacts(&s->p, st, NULL, 0, c, l, h, 16, &stiff);
        preview = nw > 0 || stiff;
    }
    mark_preview(s, st, preview);
    return estimate_step(s, st, !preview, preview ? s->estimate_preview : 0.0, est);
}

int mf_estimate_preview(mf_solver *s, const mf_step *st, double above, double est[3])
{
    mark_preview(s, st, 1);
    return estimate_step(s, st, 0, above, est);
}

int mf_estimate_level_nodes(const mf_model *m, int n, const double *s, double **at)
{
    return next_level(m, n, s, LEVEL_RATIO, 0, at);
}

double mf_estimate_richardson(double d1, double d2, double r1, double r2, double floor)
{
    return richardson(d1, d2, r1, r2, floor);
}
