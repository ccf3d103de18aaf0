/* The laid start's touchdown solved on the nodes (initial.h, docs/accuracy.md "Touchdowns"): the
 * laid catenary puts every point before its touchdown on the seabed, but near the touchdown's
 * jump in curvature the trial functions ripple by far more than the resting penetration w/k,
 * and the discrete line there rests on the bed at some Gauss points and hovers at others (on
 * even nodes: the two inner points of each of the last four or five intervals rest, the nodes
 * rise tenfold an interval towards the touchdown). A start without that pattern is outside
 * Newton's reach on a stiff bed. The pattern is found on a small problem of its own: the
 * vertical equilibrium of the nodes around the touchdown (their heights and slopes, the rest of
 * the line and every tension held at the laid catenary's), by the same stiffness continuation
 * the stepper runs on the whole line (seabed_start.c), each stage a dense Newton of a few dozen
 * unknowns. */
#include "solver/initial.h"
#include "physics/fields.h"
#include "physics/loads.h"
#include "physics/seabed.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#define BEFORE 8        /* intervals of the window before the touchdown */
#define AFTER 8         /* and after it */
#define WINDOW (2 * (BEFORE + AFTER + 2)) /* its unknowns at most: a height and a slope a node */
_Static_assert(WINDOW <= MF_SEABED_PATTERN, "a profile's pattern fits mf_seabed_pattern");
#define STAGE_ITERATIONS 40
#define SEARCHES 30     /* a stage's line search: trial steps at most */
#define WARM_ITERATIONS 6 /* from the last profile (the predictor's), full steps only */
#define SOFT 1e5        /* the first stage's stiffness, times w / L (seabed_start.c's k0) */

typedef struct {
    mf_problem q; /* the problem, its seabed at the stage's stiffness (a shallow copy) */
    double lf;    /* the load factor of the start */
    int j0, j1;   /* the window's nodes */
    int m;        /* its unknowns: 2 (j1 - j0 + 1) */
    int zc;
    int iq0, iq1; /* the quadrature points [iq0, iq1) that hold all the window's test slots */
} window;

/* The window's unknown of vector slot `slot` (a node's position 2j or slope 2j + 1), or -1. */
static int local_of(const window *wd, int slot)
{
    if (slot >= 2 * wd->q.basis->nnodes) return -1;
    int j = slot / 2;
    return j >= wd->j0 && j <= wd->j1 ? 2 * (j - wd->j0) + slot % 2 : -1;
}

static double *unknown(const window *wd, double *U, int i)
{
    return &U[wd->q.lay.vec_dof[2 * (wd->j0 + i / 2) + i % 2] + wd->zc];
}

/* The height z, z' and z'' and the tension unknown at quadrature point qp: mf_field_at_qpoint's
 * sums (physics/fields.c, the heights relative to the support's first) for the vertical
 * component alone, which the window's equations read (the whole field took half a profile's
 * time). */
static void vertical_at(const mf_problem *q, const mf_qpoint *qp, const double *U, int zc,
                        double r[3], double *lambda)
{
    const mf_table *t = &q->table;
    const int *slot = t->trial_slot + qp->trial;
    double z0 = 0.0, a0 = 0.0, a1 = 0.0, a2 = 0.0, lam = 0.0;
    for (int j = 0; j < qp->ntrial; j++)
        if (slot[j] % 2 == 0) {
            z0 = U[q->lay.vec_dof[slot[j]] + zc];
            break;
        }
    for (int j = 0; j < qp->ntrial; j++) {
        const double *N = t->trial[qp->trial + j];
        double x = U[q->lay.vec_dof[slot[j]] + zc] - (slot[j] % 2 == 0 ? z0 : 0.0);
        a0 += N[0] * x;
        a1 += N[1] * x;
        a2 += N[2] * x;
    }
    for (int k = 0; k < qp->nlam; k++)
        lam += t->lam[qp->lam + k] * U[q->lay.scal_dof[t->lam_slot[qp->lam + k]]];
    r[0] = a0 + z0;
    r[1] = a1;
    r[2] = a2;
    *lambda = lam;
}

/* The vertical equations of the window's slots at U (the assembler's terms, mf_assemble, with
 * the tensions held) into R, their derivatives in the window's unknowns into J unless NULL (a
 * line search's trial needs only R: the derivatives cost most of an evaluation). */
static void evaluate(const window *wd, const double *U, double *R, double (*J)[WINDOW])
{
    const mf_problem *q = &wd->q;
    const mf_table *t = &q->table;
    int zc = wd->zc;
    memset(R, 0, sizeof(double) * (size_t)wd->m);
    for (int i = 0; J && i < wd->m; i++)
        memset(J[i], 0, sizeof(double) * (size_t)wd->m);
    for (int iq = wd->iq0; iq < wd->iq1; iq++) {
        const mf_qpoint *qp = &t->q[iq];
        int row[MF_EVAL_MAX], any = 0;
        for (int e = 0; e < qp->ntest; e++) {
            row[e] = local_of(wd, t->test_slot[qp->test + e]);
            any |= row[e] >= 0;
        }
        if (!any) continue;
        double r[3], lambda;
        vertical_at(q, qp, U, zc, r, &lambda);
        double z = r[0], EI = q->m->prop[qp->seg].EI, contact = 0.0, w = qp->w;
        const double *ql = q->qload ? q->qload[iq] : q->qconst;
        double qz = wd->lf * ql[zc];
        if (z < q->zb) qz += mf_seabed_reaction(q, z, &contact);
        int col[MF_EVAL_MAX];
        for (int k = 0; J && k < qp->ntrial; k++)
            col[k] = local_of(wd, t->trial_slot[qp->trial + k]);
        for (int e = 0; e < qp->ntest; e++) {
            if (row[e] < 0) continue;
            const double *v = t->test[qp->test + e];
            R[row[e]] += w * (EI * r[2] * v[2] + lambda * r[1] * v[1] - qz * v[0]);
            for (int k = 0; J && k < qp->ntrial; k++) {
                if (col[k] < 0) continue;
                const double *tr = t->trial[qp->trial + k];
                J[row[e]][col[k]] +=
                    w * (EI * tr[2] * v[2] + lambda * tr[1] * v[1] + contact * tr[0] * v[0]);
            }
        }
    }
}

/* Solves J x = b in place (LAPACK's LU); 0, or -1 when J is singular. The rows of J are the
 * columns of its transpose: LU of that, then the transposed solve (the row-major interface
 * copied J both ways at every iteration). */
static int dense_solve(int m, double J[][WINDOW], double *b)
{
    lapack_int ipiv[WINDOW];
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, m, m, &J[0][0], WINDOW, ipiv) != 0) return -1;
    return LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', m, 1, &J[0][0], WINDOW, ipiv, b, m) == 0
               ? 0
               : -1;
}

/* The residual's size: forces over the load scale, a slope's equation also over the spacing. */
static double norm_of(const window *wd, const double *R)
{
    double F = wd->lf * wd->q.load_scale, h = wd->q.L / (wd->q.basis->nnodes - 1), n = 0.0;
    if (wd->j1 > wd->j0)
        h = (wd->q.basis->node_s[wd->j1] - wd->q.basis->node_s[wd->j0]) / (wd->j1 - wd->j0);
    for (int i = 0; i < wd->m; i++)
        n = fmax(n, fabs(R[i]) / (F * (i % 2 ? h : 1.0)));
    return n;
}

/* Newton on the window at the stiffness in force, to tol in at most cap iterations, each step
 * halved at most searches - 1 times until it lowers the residual; the iterations into *its. 0,
 * or -1 when it does not get there. */
static int stage(const window *wd, double *U, double tol, int cap, int searches, int *its)
{
    double R[WINDOW] = {0}, d[WINDOW] = {0}, back[WINDOW] = {0}, J[WINDOW][WINDOW] = {{0}};
    evaluate(wd, U, R, J);
    double norm = norm_of(wd, R);
    for (int it = 0; it < cap; it++) {
        if (!(norm > tol)) return norm == norm ? 0 : -1;
        for (int i = 0; i < wd->m; i++) {
            d[i] = -R[i];
            back[i] = *unknown(wd, U, i);
        }
        if (dense_solve(wd->m, J, d) != 0) return -1;
        ++*its;
        /* The full step with the derivatives (it is taken most of the time), a shorter one with
         * the residual alone and then its derivatives. */
        double alpha = 1.0, trial = INFINITY;
        for (int ls = 0; ls < searches; ls++) {
            for (int i = 0; i < wd->m; i++)
                *unknown(wd, U, i) = back[i] + alpha * d[i];
            evaluate(wd, U, R, ls == 0 ? J : NULL);
            trial = norm_of(wd, R);
            if (trial < (1.0 - 1e-4 * alpha) * norm) break;
            alpha *= 0.5;
        }
        if (!(trial < norm)) return -1;
        if (alpha < 1.0) evaluate(wd, U, R, J);
        norm = trial;
    }
    return norm <= tol ? 0 : -1;
}

/* The stiffness continuation on the window from kj up to the problem's seabed: the resting
 * nodes sunk to kj's penetration, then a stage at kj and at every tenfold stiffness (a
 * hundredfold after quick stages, as the whole line's, took 11 ms for the 41 nodes' 10 steps
 * against 6.5: the longer jumps fail and are taken again tenfold). */
static int continuation(window *wd, const mf_problem *p, double kj, double *U, int *its)
{
    double k = p->seabed_k, lf = wd->lf;
    for (int i = 0; i < wd->m; i += 2) {
        double *zi = unknown(wd, U, i);
        if (*zi < p->zb) *zi = p->zb - (p->zb - *zi) * k / kj;
    }
    double tol = 0.1 * p->m->analysis.tolerance;
    int rc = 0;
    while (rc == 0) {
        mf_problem_seabed_stiffness(&wd->q, kj);
        if (kj < k && lf < 1.0) wd->q.seabed_band *= lf;
        if (kj >= k) wd->q.seabed_band = p->seabed_band;
        rc = stage(wd, U, tol, STAGE_ITERATIONS, SEARCHES, its);
        if (kj >= k) break;
        kj = fmin(10.0 * kj, k);
    }
    return rc;
}

int mf_initial_touchdown_node(const mf_basis *b, double td)
{
    int jt = 0;
    while (jt + 2 < b->nnodes && b->node_s[jt + 1] <= td)
        jt++;
    return jt;
}

/* The window around the touchdown at td (its seabed the problem's), or -1 when the profile does
 * not apply (a soft seabed, too few nodes, a held point or point load in it). */
static int window_at(const mf_problem *p, double lf, double td, window *out)
{
    const mf_model *m = p->m;
    const mf_basis *b = p->basis;
    double k = p->seabed_k, w = fabs(mf_line_weight(m)), k0 = SOFT * w / p->L;
    if (!m->seabed.present || !(w > 0.0) || !(k > 10.0 * k0) || !(lf > 0.0) || b->nnodes < 4 ||
        b->nvec != 2 * b->nnodes)
        return -1;
    window wd = {*p, lf, 0, 0, 0, p->d - 1, 0, p->table.nq};
    int jt = mf_initial_touchdown_node(b, td);
    wd.j0 = jt - BEFORE > 1 ? jt - BEFORE : 1;
    wd.j1 = jt + AFTER < b->nnodes - 2 ? jt + AFTER : b->nnodes - 2;
    wd.m = 2 * (wd.j1 - wd.j0 + 1);
    if (wd.m < 2 || wd.m > WINDOW) return -1;
    /* Each evaluation visits only the quadrature points between the first and the last that
     * test a slot of the window (on 121 nodes the whole line's took a third of a solve's time
     * once the predictor ran the profile at every step). */
    int first = -1, last = -1;
    for (int iq = 0; iq < p->table.nq; iq++) {
        const mf_qpoint *qp = &p->table.q[iq];
        for (int e = 0; e < qp->ntest; e++)
            if (local_of(&wd, p->table.test_slot[qp->test + e]) >= 0) {
                if (first < 0) first = iq;
                last = iq;
                break;
            }
    }
    if (first < 0) return -1;
    wd.iq0 = first;
    wd.iq1 = last + 1;
    /* Nothing in the window that its equations leave out: a held point or a point load. */
    double a = b->node_s[wd.j0 - 1], z = b->node_s[wd.j1 + 1];
    for (int i = 0; i < m->nattach; i++)
        if (m->attach[i].s >= a && m->attach[i].s <= z) return -1;
    for (int i = 0; i < m->npoint; i++)
        if (m->point[i].s >= a && m->point[i].s <= z) return -1;
    *out = wd;
    return 0;
}

int mf_initial_seabed_profile(const mf_problem *p, double lf, double td, double *U, int *its)
{
    double w = fabs(mf_line_weight(p->m)), k0 = SOFT * w / p->L;
    window wd;
    *its = 0;
    if (window_at(p, lf, td, &wd) != 0) return -1;
    double saved[WINDOW] = {0};
    for (int i = 0; i < wd.m; i++)
        saved[i] = *unknown(&wd, U, i);
    int rc = continuation(&wd, p, k0, U, its);
    if (rc != 0)
        for (int i = 0; i < wd.m; i++)
            *unknown(&wd, U, i) = saved[i];
    return rc;
}

/* The window's heights and slopes less the catenary's (saved) into pat. */
static void keep_pattern(const window *wd, double *U, const double *saved, double td,
                         mf_seabed_pattern *pat)
{
    pat->n = wd->m;
    pat->j0 = wd->j0;
    pat->nnodes = wd->q.basis->nnodes;
    pat->td = td;
    for (int i = 0; i < wd->m; i++)
        pat->dz[i] = *unknown(wd, U, i) - saved[i];
}

/* From the last profile (the laid line's predictor, seabed_start.c): the pattern belongs to the
 * touchdown, so node j starts from pat's node j - dj, dj the nodes the touchdown moved, as the
 * catenary there plus pat's difference from its own (the heights and slopes the nodes add to
 * the analytic shape, the discrete resting pattern among them). A converged state's difference
 * from its catenary does not serve: it holds the whole line's tensions, not the catenary's the
 * window holds, and Newton from it at the bed's stiffness took 8 to 10 iterations on 41 nodes,
 * failing in a third of the steps. From the last profile, full Newton steps (any that does not
 * lower the residual gives up: the line search would crawl along the contact law's kinks for a
 * hundred evaluations): on 121 nodes 1 to 4 iterations where the continuation took 16 to 22; on
 * 41 nodes, where the touchdown's interval is 3.75 m, the first step raises the residual at
 * every load step (the nodes by the touchdown, off the bed, are off by far more than a
 * penetration; so are a linear extrapolation from the two last profiles and a continuation
 * from k/1000 or k/10 from it, or from it with its penetrations scaled by the load factor: 11
 * to 21 iterations, as many as from the catenary), and the continuation runs as before; where
 * the touchdown stays that still the predictor does without the profile (seabed_start.c). */
int mf_initial_seabed_profile_from(const mf_problem *p, double lf, double td,
                                   mf_seabed_pattern *pat, double *U, int *its)
{
    window wd;
    double saved[WINDOW] = {0};
    *its = 0;
    int rc = window_at(p, lf, td, &wd);
    for (int i = 0; rc == 0 && i < wd.m; i++)
        saved[i] = *unknown(&wd, U, i);
    const mf_basis *b = p->basis;
    if (rc == 0 && pat->n > 0 && pat->nnodes == b->nnodes && pat->n <= WINDOW) {
        int dj = mf_initial_touchdown_node(b, td) - mf_initial_touchdown_node(b, pat->td);
        for (int i = 0; i < wd.m; i++) {
            int src = i + 2 * (wd.j0 - dj - pat->j0);
            if (src >= 0 && src < pat->n) *unknown(&wd, U, i) += pat->dz[src];
        }
        if (stage(&wd, U, 0.1 * p->m->analysis.tolerance, WARM_ITERATIONS, 1, its) == 0) {
            keep_pattern(&wd, U, saved, td, pat);
            return 0;
        }
        for (int i = 0; i < wd.m; i++)
            *unknown(&wd, U, i) = saved[i];
    }
    int more = 0;
    if (rc == 0) rc = mf_initial_seabed_profile(p, lf, td, U, &more);
    *its += more;
    if (rc == 0) keep_pattern(&wd, U, saved, td, pat);
    else pat->n = 0;
    return rc;
}

/* The bending rod's touchdown (issue 14, item 4): a rod of bending stiffness EI laid under
 * horizontal tension H cannot take the cable's jump in curvature, from 0 on the bed to w/H off
 * it. Over the bending length lambda = sqrt(EI/H) past its lift-off the equation
 * EI z'''' - H z'' = -w with z, z' and z'' continuous there gives z'' = (w/H)(1 - e^(-xi/lambda))
 * (xi from the lift-off), whose far field is the catenary's parabola with its vertex lambda past
 * the lift-off and raised by h = (w/H) lambda^2 / 2 = w EI / (2 H^2): the suspended rod hangs as
 * the cable would from a bed h higher, and the layer's own part is -2h e^(-xi/lambda). At the
 * first of 10 load steps of the rod (EI = 1e4, a tenth of the weight) h is 1.7 m and
 * lambda 7.7 m: the cable's start is that far off where its contact is decided. The raise is
 * taken from the cable's H: with the raised bed's own H (lower, so h higher) the fixed point
 * overshoots where slopes in the layer are not small (at that step 3.25 m, where the H of the
 * converged rod on 81 nodes is the cable's from a bed about 1.2 m higher; the cable's H gives
 * 1.74 m, and at full load 0.175 m for about 0.16). */

int mf_initial_laid_bending(double Ls, double w, double EA, double EI, double X, double Z,
                            mf_catenary_laid *laid, mf_bending_layer *bl)
{
    memset(bl, 0, sizeof *bl);
    if (mf_catenary_laid_solve(Ls, w, EA, X, Z, laid) != 0) return -1;
    if (!(EI > 0.0) || !(w > 0.0) || !(laid->H > 0.0)) return 0;
    mf_catenary_laid c = *laid;
    double h = w * EI / (2.0 * c.H * c.H);
    if (!(h < 0.5 * Z) || mf_catenary_laid_solve(Ls, w, EA, X, Z - h, &c) != 0 || !(c.H > 0.0))
        return 0;
    /* The vertex's curvature the raised cable's, and the layer's length the one that makes
     * height, slope and curvature vanish at the lift-off with that raise: kappa lambda^2 = 2h
     * (sqrt(EI/H) with H between the cable's and the raised one's). */
    double kappa = w / c.H, lambda = sqrt(2.0 * h / kappa);
    /* Only a layer that fits: on the bed before it, and a slope small across it. */
    if (!(lambda < 0.5 * c.LB) || !(kappa * lambda < 1.0) || !(c.LB + lambda < Ls)) return 0;
    *laid = c;
    bl->h = h;
    bl->lambda = lambda;
    bl->kappa = kappa;
    bl->LB = c.LB;
    return 0;
}

void mf_initial_bending_layer_at(const mf_bending_layer *bl, double sa, double *dz, double *dz1)
{
    *dz = *dz1 = 0.0;
    double xi = sa - (bl->LB - bl->lambda);
    if (!(bl->lambda > 0.0) || !(xi > 0.0)) return;
    double e = exp(-xi / bl->lambda), h = bl->h;
    *dz = h - 2.0 * h * e;
    *dz1 = 2.0 * h / bl->lambda * e;
    if (sa <= bl->LB) { /* the cable rests here: the parabola mirrored about its vertex */
        double u = bl->LB - sa;
        *dz += 0.5 * bl->kappa * u * u;
        *dz1 -= bl->kappa * u;
    }
}
