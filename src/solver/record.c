/* The record of converged steps (record.h): each step's reactions and state, and, computed from
 * the state only when they are read or before the problem changes, its stability and its fields
 * at the nodes and the samples (mf_solver_fields, docs/formulation.md §2.1). */
#include "solver/record.h"
#include "solver/newton.h"
#include "solver/estimate.h"
#include "physics/hessian.h"
#include "physics/fields.h"
#include "physics/law.h"
#include "basis/pim.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The functions at s, with the support of the interval that holds s (the one to the right at a
 * node, to the left at s = L). */
int mf_eval_inside(mf_basis *b, double s, mf_eval *e)
{
    const double *sn = b->node_s;
    int I = mf_interval(b->nnodes, sn, s);
    double h = sn[I + 1] - sn[I];
    double ref = fmin(fmax(s, sn[I] + 1e-9 * h), sn[I + 1] - 1e-9 * h);
    return b->eval(b, s, ref, e);
}

void mf_fields_free(mf_fields *f)
{
    free(f->s);
    memset(f, 0, sizeof *f);
}

/* The raw fields at the points at[0..n-1] of state U: the interpolated ones (fields.c), into
 * fd (component space) and v (model axes) when not NULL. */
static int raw_fields(const mf_problem *p, const double *U, int n, const double *at, mf_field *fd,
                      mf_field_values *v)
{
    enum { CHUNK = 16 };
    mf_eval *ev = malloc(sizeof *ev * CHUNK);
    if (!ev) return MF_ENOMEM;
    const double *sn = p->basis->node_s;
    int nn = p->basis->nnodes, first = 0, count = 0;
    for (int i = 0; i < n; i++) {
        /* Points of one interval (the one to the right of a node, to the left at s = L) share
         * their support: evaluate them together. */
        if (i >= first + count) {
            int I = mf_interval(nn, sn, at[i]);
            first = i;
            count = 1;
            while (count < CHUNK && i + count < n && mf_interval(nn, sn, at[i + count]) == I)
                count++;
            int rc;
            double ref = 0.5 * (sn[I] + sn[I + 1]);
            if (p->basis->eval_piece) {
                rc = p->basis->eval_piece(p->basis, count, at + first, ref, ev);
            } else {
                rc = MF_OK;
                for (int k = 0; k < count && rc == MF_OK; k++)
                    rc = mf_eval_inside(p->basis, at[first + k], &ev[k]);
            }
            if (rc != MF_OK) {
                free(ev);
                return MF_EINTERNAL;
            }
        }
        const mf_eval *e = &ev[i - first];
        if (fd) mf_field_at(p, e, U, &fd[i]);
        if (v) mf_field_values_at(p, e, U, &v[i]);
    }
    free(ev);
    return MF_OK;
}

/* ---- the tension recovered from the equilibrium of the ends (docs/accuracy.md) --------------
 * The internal force is what the balance F' + q = 0 (docs/formulation.md (2.1)) carries in from
 * each end: from s = 0, F(s) = -P_0 - (integral of q over [0, s]) - (the point forces before s),
 * with P_0 the total force on the start end (its support's reaction and its applied force); from
 * s = L, F(s) = P_L + (integral over [s, L]) + (the point forces after s). The two agree to the
 * discrete balance of the reactions; they are blended linearly in s so that each end's is exact
 * at its end. T = F.t with the tangent t = r'/|r'| of the solution: the end tension is the end
 * force along the end tangent whatever EI is (its shear part, normal to t, drops out), and T
 * needs no r''' anywhere. */

typedef struct {
    double s, f[3]; /* a point force on the rod (a point load, an attachment's reaction) */
} point_force;

/* The breakpoints of the load integral: the nodes (so the joints), and the rows of a load
 * table, where q has kinks. Sorted; their count into *nb. Caller frees. */
static double *breakpoints(const mf_problem *p, int *nb)
{
    const mf_dist_load *ld = &p->m->rod.load;
    int nn = p->basis->nnodes, cap = nn + ld->n;
    double *b = malloc(sizeof(double) * (size_t)cap);
    if (!b) return NULL;
    int i = 0, k = 0, n = 0;
    const double *sn = p->basis->node_s;
    while (i < nn || k < ld->n) {
        double x;
        if (k >= ld->n || (i < nn && sn[i] <= ld->s[k]))
            x = sn[i++];
        else
            x = ld->s[k++];
        if (x < 0.0 || x > p->L) continue;
        if (n > 0 && x <= b[n - 1]) continue;
        b[n++] = x;
    }
    *nb = n;
    return b;
}

/* How much of a point force at sp belongs to the force carried in from the start at s: all of
 * it past sp, half at sp (the mean of the two sides), none before; at an end it is the end's. */
static double from_start(double sp, double s, double L)
{
    if (sp <= 0.0) return 1.0;
    if (sp >= L) return 0.0;
    return sp < s ? 1.0 : sp == s ? 0.5 : 0.0;
}

/* The total force on each end, component space: its support's reaction (model axes, zero in
 * free directions) and the force applied on it (assembled as a point load at the end, times lf). */
static void end_forces(const mf_problem *p, double lf, const double (*reaction)[3], double P[2][3])
{
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            P[e][c] = c < p->d ? reaction[e][p->axis[c]] + lf * p->end[e].force[c] : 0.0;
}

static double along(const mf_problem *p, const double F[3], const double r1[3])
{
    double nu = 0.0, Ft = 0.0;
    for (int c = 0; c < p->d; c++) {
        nu += r1[c] * r1[c];
        Ft += F[c] * r1[c];
    }
    return nu > 0.0 ? Ft / sqrt(nu) : 0.0;
}

/* With seabed friction acting, whose force depends on the slip since a reference held at the
 * quadrature points only, the load cannot be integrated between the ends: the interpolated
 * tension T[] is kept and corrected by the two end errors, blended linearly in s, so that the
 * end tensions are still the end forces along the end tangents. */
static int correct_ends(const mf_problem *p, const double *U, double lf,
                        const double (*reaction)[3], int n, const double *at, double *T)
{
    double ends[2] = {0.0, p->L}, P[2][3], delta[2];
    mf_field fd[2];
    mf_field_values v[2];
    int rc = raw_fields(p, U, 2, ends, fd, v);
    if (rc != MF_OK) return rc;
    end_forces(p, lf, reaction, P);
    delta[0] = -along(p, P[0], fd[0].r[1]) - v[0].tension;
    delta[1] = along(p, P[1], fd[1].r[1]) - v[1].tension;
    for (int i = 0; i < n; i++) {
        double beta = p->L > 0 ? fmin(fmax(at[i] / p->L, 0.0), 1.0) : 0.0;
        T[i] += (1.0 - beta) * delta[0] + beta * delta[1];
    }
    return MF_OK;
}

/* Whether the table's quadrature points partition [0, L] in order of s (every method's do: the
 * pieces of the intervals, background cells or elements). */
static int table_partitions(const mf_problem *p)
{
    const mf_table *t = &p->table;
    double sum = 0.0;
    for (int q = 0; q < t->nq; q++) {
        if (q > 0 && t->q[q].s < t->q[q - 1].s) return 0;
        sum += t->q[q].w;
    }
    return t->nq > 0 && fabs(sum - p->L) <= 1e-9 * p->L;
}

/* The recovered tension at the points at[] (fd: their raw fields, component space; T: their
 * interpolated tension) into T[], at load factor lf with the supports' reactions (model axes).
 * The load is integrated between breakpoints with the table's own quadrature, the one the
 * discrete equations balance (docs/formulation.md §8: with partition-of-unity test functions the
 * reactions balance it to rounding); inside a piece, from its start by Gauss-Legendre, with the
 * difference of the two rules over the piece spread linearly across it so that the integral is
 * continuous. */
static int recover_tension(const mf_problem *p, const double *U, double lf,
                           const double (*reaction)[3], int n, const double *at,
                           const mf_field *fd, double *T)
{
    if (p->m->seabed.present && p->friction > 0.0 && p->friction_ref)
        return correct_ends(p, U, lf, reaction, n, at, T);
    int d = p->d, shape = mf_field_load_needs_shape(p), G = shape ? 4 : 2, nb = 0;
    int table = table_partitions(p);
    double L = p->L;
    double *b = breakpoints(p, &nb);
    int np = p->m->npoint + (p->nsupport > 2 ? p->nsupport - 2 : 0);
    point_force *pf = malloc(sizeof *pf * (size_t)(np > 0 ? np : 1));
    int *piece = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    int *own = malloc(sizeof(int) * (size_t)(nb > 0 ? nb : 1)); /* Gauss offset of a piece, or -1 */
    double(*C)[3] = malloc(sizeof(double[3]) * (size_t)(nb > 0 ? nb : 1));
    gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc((size_t)G);
    double *gs = NULL, *gw = NULL, (*gq)[3] = NULL;
    mf_field *gf = NULL;
    int nkink = mf_estimate_kinks(p->m, NULL, 0); /* a cable's kinks (estimate.h) */
    int rc = MF_ENOMEM;
    if (!b || nb < 2 || !pf || !piece || !own || !C || !gl) goto done;
    /* Own Gauss points: G on each piece that holds a point inside it (every piece without a
     * usable table), then G on [b_k, at_i] for each such point. */
    int nown = 0, ng = 0;
    for (int k = 0; k < nb; k++)
        own[k] = table ? -1 : 0;
    for (int i = 0; i < n; i++) {
        int k = at[i] >= b[nb - 1] ? nb - 1 : mf_interval(nb, b, at[i]);
        piece[i] = k;
        /* A point at or past the last breakpoint (s = L, rounding included) is at it. */
        if (k + 1 < nb && at[i] > b[k]) {
            own[k] = 0;
            ng += G;
        }
    }
    for (int k = 0; k + 1 < nb; k++)
        if (own[k] >= 0) own[k] = G * nown++;
    ng += G * nown;
    gs = malloc(sizeof(double) * (size_t)(ng > 0 ? ng : 1));
    gw = malloc(sizeof(double) * (size_t)(ng > 0 ? ng : 1));
    gq = malloc(sizeof(double[3]) * (size_t)(ng > 0 ? ng : 1));
    gf = shape ? malloc(sizeof *gf * (size_t)(ng > 0 ? ng : 1)) : NULL;
    if (!gs || !gw || !gq || (shape && !gf)) goto done;
    int m = 0;
    for (int k = 0; k + 1 < nb; k++)
        if (own[k] >= 0)
            for (int g = 0; g < G; g++, m++)
                gsl_integration_glfixed_point(b[k], b[k + 1], (size_t)g, &gs[m], &gw[m], gl);
    for (int i = 0; i < n; i++)
        if (piece[i] + 1 < nb && at[i] > b[piece[i]])
            for (int g = 0; g < G; g++, m++)
                gsl_integration_glfixed_point(b[piece[i]], at[i], (size_t)g, &gs[m], &gw[m], gl);
    ng = m; /* the same count, counted as filled */
    if (shape && ng > 0 && (rc = raw_fields(p, U, ng, gs, gf, NULL)) != MF_OK) goto done;
    for (int g = 0; g < ng; g++)
        mf_field_load(p, gs[g], mf_model_segment_at(p->m, gs[g]), lf, shape ? &gf[g] : NULL,
                      gq[g]);
    /* The integral up to each breakpoint. */
    for (int k = 0; k < nb; k++)
        for (int c = 0; c < 3; c++)
            C[k][c] = 0.0;
    if (table) {
        int k = 0;
        for (int iq = 0; iq < p->table.nq; iq++) {
            double sq = p->table.q[iq].s, w = p->table.q[iq].w, q[3];
            while (k + 2 < nb && sq >= b[k + 1])
                k++;
            mf_field_load_at_qpoint(p, iq, U, lf, q);
            for (int c = 0; c < 3; c++)
                C[k + 1][c] += w * q[c];
        }
    } else {
        for (int k = 0; k + 1 < nb; k++)
            for (int g = 0; g < G; g++)
                for (int c = 0; c < 3; c++)
                    C[k + 1][c] += gw[own[k] + g] * gq[own[k] + g][c];
    }
    for (int k = 0; k + 1 < nb; k++)
        for (int c = 0; c < 3; c++)
            C[k + 1][c] += C[k][c];
    /* The point forces, component space: the point loads, then the attachments' reactions. */
    np = 0;
    for (int i = 0; i < p->m->npoint; i++, np++) {
        pf[np].s = p->m->point[i].s;
        for (int c = 0; c < 3; c++)
            pf[np].f[c] = c < d ? lf * p->point_force[i][c] : 0.0;
        double contact; /* with the bed's reaction on it (seabed.h) */
        pf[np].f[d - 1] += mf_seabed_point_reaction(p, i, U, NULL, &contact);
    }
    for (int e = 2; e < p->nsupport; e++, np++) {
        pf[np].s = p->basis->node_s[p->end[e].node];
        for (int c = 0; c < 3; c++)
            pf[np].f[c] = c < d ? reaction[e][p->axis[c]] : 0.0;
    }
    double P[2][3];
    end_forces(p, lf, reaction, P);
    int partial = G * nown;
    for (int i = 0; i < n; i++) {
        double I[3], F[3] = {0, 0, 0}, beta = L > 0 ? fmin(fmax(at[i] / L, 0.0), 1.0) : 0.0;
        int k = piece[i];
        for (int c = 0; c < 3; c++)
            I[c] = C[k][c];
        if (k + 1 < nb && at[i] > b[k]) {
            double x = (at[i] - b[k]) / (b[k + 1] - b[k]);
            for (int c = 0; c < 3; c++) {
                double part = 0.0, whole = 0.0;
                for (int g = 0; g < G; g++) {
                    part += gw[partial + g] * gq[partial + g][c];
                    whole += gw[own[k] + g] * gq[own[k] + g][c];
                }
                I[c] += part + x * (C[k + 1][c] - C[k][c] - whole);
            }
            partial += G;
        }
        for (int c = 0; c < d; c++) {
            double Fs = -P[0][c] - I[c], Fe = P[1][c] + (C[nb - 1][c] - I[c]);
            for (int j = 0; j < np; j++) {
                double a = from_start(pf[j].s, at[i], L);
                Fs -= a * pf[j].f[c];
                Fe += (1.0 - a) * pf[j].f[c];
            }
            F[c] = (1.0 - beta) * Fs + beta * Fe;
        }
        T[i] = along(p, F, fd[i].r[1]);
        /* On a line with a cable's kink (a clump or a hook where EI = 0: the trial field is
         * smooth across it, estimate.h) the tangent next to the kink is off by a fixed
         * fraction of it at any spacing. A cable carries no shear: inside its EI = 0 segments
         * the tension is |F| (signed by F . t); the ends keep their force along the tangent. */
        if (nkink > 0 && at[i] > 0.0 && at[i] < L &&
            p->m->prop[mf_model_segment_at(p->m, at[i])].EI == 0.0) {
            double F2 = 0.0;
            for (int c = 0; c < d; c++)
                F2 += F[c] * F[c];
            T[i] = T[i] < 0 ? -sqrt(F2) : sqrt(F2);
        }
    }
    rc = MF_OK;
done:
    if (gl) gsl_integration_glfixed_table_free(gl);
    free(gf);
    free(gq);
    free(gw);
    free(gs);
    free(C);
    free(own);
    free(piece);
    free(pf);
    free(b);
    return rc;
}

/* The fields of state U at at[0..n-1], with the tension recovered from the ends' equilibrium at
 * load factor lf and the reactions given (model axes), and the stretch the law gives it. */
static int fields_of(const mf_problem *p, const double *U, double lf, const double (*reaction)[3],
                     int n, const double *at, mf_fields *f)
{
    memset(f, 0, sizeof *f);
    f->n = n;
    f->s = calloc((size_t)n * 9 + 1, sizeof(double));
    mf_field *fd = malloc(sizeof *fd * (size_t)(n > 0 ? n : 1));
    mf_field_values *v = malloc(sizeof *v * (size_t)(n > 0 ? n : 1));
    int rc = f->s && fd && v ? MF_OK : MF_ENOMEM;
    if (rc == MF_OK) rc = raw_fields(p, U, n, at, fd, v);
    if (rc == MF_OK) {
        f->x = f->s + n;
        f->y = f->x + n;
        f->z = f->y + n;
        f->tension = f->z + n;
        f->curvature = f->tension + n;
        f->lambda = f->curvature + n;
        f->stretch = f->lambda + n;
        f->moment = f->stretch + n;
        for (int i = 0; i < n; i++) {
            f->s[i] = at[i];
            f->x[i] = v[i].r[0];
            f->y[i] = v[i].r[1];
            f->z[i] = v[i].r[2];
            f->lambda[i] = v[i].lambda;
            f->tension[i] = v[i].tension;
            f->curvature[i] = v[i].curvature;
            f->moment[i] = v[i].moment;
        }
        rc = recover_tension(p, U, lf, reaction, n, at, fd, f->tension);
    }
    for (int i = 0; rc == MF_OK && i < n; i++) {
        /* The law's stretch of the reported tension, so that strain and tension agree; where no
         * stretch carries T (a compression beyond the law's range), the interpolated |r'|. */
        double nu = mf_law_stretch_of_tension(p->law, p->m->prop[v[i].seg].EA, f->tension[i]);
        f->stretch[i] = isfinite(nu) ? nu : v[i].stretch;
    }
    free(v);
    free(fd);
    if (rc != MF_OK) mf_fields_free(f);
    return rc;
}

int mf_record_fields(const mf_problem *p, const double *U, double lf, const double (*reaction)[3],
                     int n, const double *at, mf_fields *f)
{
    return fields_of(p, U, lf, reaction, n, at, f);
}

int mf_solver_fields(mf_solver *s, int n, const double *at, mf_fields *f)
{
    /* The reactions of the state: a recorded step's when s->U is one (the last), else those of
     * the Newton workspace's last evaluation, which is at s->U after a converged step. */
    const mf_problem *p = &s->p;
    double reaction[MF_MAX_SUPPORTS][3] = {{0.0}}, lf = s->nw->lf;
    const mf_step *last = s->nstep > 0 ? &s->steps[s->nstep - 1] : NULL;
    int n_u = p->lay.ndof;
    if (last && last->U && last->nU >= n_u &&
        !memcmp(last->U, s->U, sizeof(double) * (size_t)n_u)) {
        memcpy(reaction, last->reaction, sizeof reaction);
        lf = last->load_factor;
    } else {
        for (int e = 0; e < p->nsupport; e++)
            for (int c = 0; c < p->d; c++)
                reaction[e][p->axis[c]] = s->nw->reaction[e][c];
    }
    return fields_of(p, s->U, lf, (const double(*)[3])reaction, n, at, f);
}

static int grow_steps(mf_solver *s)
{
    if (s->nstep < s->cstep) return MF_OK;
    int c = s->cstep ? 2 * s->cstep : 16;
    mf_step *st = realloc(s->steps, sizeof *st * (size_t)c);
    if (!st) return MF_ENOMEM;
    memset(st + s->cstep, 0, sizeof *st * (size_t)(c - s->cstep));
    s->steps = st;
    s->cstep = c;
    return MF_OK;
}

int mf_record_add(mf_solver *s, int stage, int step, double lf, double tau, int iterations,
                  int cutbacks, double residual)
{
    if (grow_steps(s)) return MF_ENOMEM;
    mf_step *st = &s->steps[s->nstep];
    int n = s->p.lay.ndof;
    if (!st->U || st->nU < n) {
        double *U = realloc(st->U, sizeof(double) * (size_t)(n > 0 ? n : 1));
        if (!U) return MF_ENOMEM;
        st->U = U;
        st->nU = n;
    }
    memcpy(st->U, s->U, sizeof(double) * (size_t)n);
    st->stage = stage;
    st->step = step;
    st->load_factor = lf;
    st->stage_parameter = tau;
    st->iterations = iterations;
    st->cutbacks = cutbacks;
    st->residual = residual;
    st->balance = st->balance_moment = NAN;
    if (mf_newton_balance_of(s->nw, &s->p, s->U, lf) == MF_OK) {
        st->balance = s->nw->balance;
        st->balance_moment = s->nw->balance_moment;
    }
    st->nsupport = s->p.nsupport;
    for (int e = 0; e < MF_MAX_SUPPORTS; e++)
        for (int c = 0; c < 3; c++)
            st->reaction[e][c] = 0.0;
    for (int e = 0; e < s->p.nsupport; e++)
        for (int c = 0; c < s->p.d; c++)
            st->reaction[e][s->p.axis[c]] = s->nw->reaction[e][c];
    memset(&st->critical, 0, sizeof st->critical);
    memset(&st->snap, 0, sizeof st->snap);
    memset(&st->escape, 0, sizeof st->escape);
    st->stable = -1;
    st->margin = 0.0;
    st->lowest = NAN;
    st->negative = -1;
    st->neutral = NAN;
    st->nnodes = s->p.basis->nnodes;
    st->nsamples = s->m->output.samples >= 2 ? s->m->output.samples : 0;
    for (int q = 0; q < 3; q++)
        st->error_estimate[q] = NAN;
    st->pending = MF_RECORD_ALL;
    s->nstep++;
    return MF_OK;
}

/* The parts `what` of step st still pending, from its state on the problem in force. */
static int complete_step(mf_solver *s, mf_step *st, unsigned what)
{
    what &= st->pending;
    if (what & MF_RECORD_ESTIMATE) what |= st->pending & MF_RECORD_NODES; /* it reads them */
    if (what & MF_RECORD_STABILITY) {
        mf_stability stab;
        int rc = mf_stability_check(&s->p, st->U, &stab);
        if (rc == MF_ENOMEM) return rc;
        st->stable = rc == MF_OK ? stab.stable : -1;
        st->margin = rc == MF_OK ? stab.margin : 0.0;
        st->lowest = rc == MF_OK ? stab.lowest : NAN;
        st->negative = rc == MF_OK ? stab.negative : -1;
        st->neutral = rc == MF_OK && stab.neutral ? stab.neutral_value : NAN;
        st->pending &= ~MF_RECORD_STABILITY;
    }
    int rc = MF_OK, ns = s->m->output.samples;
    const double(*reaction)[3] = (const double(*)[3])st->reaction;
    if (what & MF_RECORD_NODES) {
        rc = fields_of(&s->p, st->U, st->load_factor, reaction, s->p.basis->nnodes,
                       s->p.basis->node_s, &st->nodes);
        if (rc == MF_OK) st->pending &= ~MF_RECORD_NODES;
    }
    if (rc == MF_OK && (what & MF_RECORD_SAMPLES)) {
        double *at = ns >= 2 ? malloc(sizeof(double) * (size_t)ns) : NULL;
        if (ns >= 2 && !at) rc = MF_ENOMEM;
        for (int i = 0; at && i < ns; i++)
            at[i] = s->p.L * (double)i / (double)(ns - 1);
        if (at) rc = fields_of(&s->p, st->U, st->load_factor, reaction, ns, at, &st->samples);
        free(at);
        if (rc == MF_OK) st->pending &= ~MF_RECORD_SAMPLES;
    }
    if (rc == MF_OK && (what & MF_RECORD_ESTIMATE)) {
        rc = mf_estimate_step(s, st, st->error_estimate);
        if (rc == MF_OK) st->pending &= ~MF_RECORD_ESTIMATE;
    }
    return rc;
}

/* A sufficient condition for stability that costs one pass over the quadrature points: with
 * λ > 0 at every one, each term of δ²Π (docs/stability.md) is non-negative and λ|δr'|² vanishes
 * only for a rigid translation, which the supports hold (mf_solver_alloc refuses a model where
 * nothing holds a direction). A taut line is decided without the band factorization. */
int mf_record_taut(const mf_problem *p, const double *U)
{
    for (int iq = 0; iq < p->table.nq; iq++) {
        mf_field f;
        mf_field_at_qpoint(p, iq, U, &f);
        if (!(f.lambda > 0.0)) return 0;
    }
    return 1;
}

void mf_record_set_stability(mf_solver *s, int k, const mf_stability *stab)
{
    if (k < 0 || k >= s->nstep) return;
    mf_step *st = &s->steps[k];
    st->stable = stab->stable;
    st->margin = stab->margin;
    st->lowest = stab->lowest;
    st->negative = stab->negative;
    st->neutral = stab->neutral ? stab->neutral_value : NAN;
    st->pending &= ~MF_RECORD_STABILITY;
}

int mf_record_stable(mf_solver *s, int k)
{
    if (k < 0 || k >= s->nstep) return -1;
    mf_step *st = &s->steps[k];
    if (!(st->pending & MF_RECORD_STABILITY) || st->stable >= 0) return st->stable;
    if (mf_record_taut(&s->p, st->U)) return st->stable = 1; /* the rest when read */
    int rc = complete_step(s, st, MF_RECORD_STABILITY);
    return rc == MF_OK ? st->stable : -1;
}

int mf_record_complete_step(mf_solver *s, int k, unsigned what)
{
    return k >= 0 && k < s->nstep ? complete_step(s, &s->steps[k], what) : MF_OK;
}

int mf_record_complete(mf_solver *s)
{
    for (int k = 0; k < s->nstep; k++) {
        if (!s->steps[k].pending) continue;
        int rc = complete_step(s, &s->steps[k], MF_RECORD_ALL);
        if (rc != MF_OK) return rc;
    }
    return MF_OK;
}

void mf_record_clear(mf_solver *s)
{
    for (int k = 0; k < s->nstep; k++) {
        mf_fields_free(&s->steps[k].nodes);
        mf_fields_free(&s->steps[k].samples);
        s->steps[k].pending = 0;
    }
    s->nstep = 0;
}

void mf_record_free(mf_solver *s)
{
    mf_record_clear(s);
    for (int k = 0; k < s->cstep; k++)
        free(s->steps[k].U);
    free(s->steps);
    s->steps = NULL;
    s->cstep = 0;
}

void mf_record_view(const mf_solver *s, mf_run_view *v)
{
    v->model = s->m;
    v->nstep = s->nstep;
    v->nodes = s->p.basis->nnodes;
    v->equations = s->p.lay.ndof;
    v->dimension = s->p.d;
    v->newton_iterations = s->total_iterations;
    v->converged = s->converged;
    v->failure = s->converged ? NULL : &s->failure;
    v->problem = &s->p;
}

const mf_step *mf_record_at(const mf_solver *s, int k)
{
    return k >= 0 && k < s->nstep ? &s->steps[k] : NULL;
}
