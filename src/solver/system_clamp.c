/* Line ends clamped to a body (system_impl.h; docs/systems.md, "Clamped ends"): the end's tangent
 * is held along the body's rotation applied to the model's `tangent` (body axes), and the clamp's
 * moment on the rod, r' x Q with Q the slope rows of the residual before the end conditions (as
 * the line's own balance reads it, src/solver/newton.c), acts on the body. The line's end
 * linearization (supports.c: its forces against its ends' positions) is extended here by the
 * clamps' rotations: 12 inputs (the two ends' positions, then a small rotation of each clamp's
 * frame) and 12 outputs (the two supports' forces on the rod, then their moments), from the same
 * LU of the line's tangent and one more assembly of it before its end conditions. */
#include "physics/assemble.h"
#include "linalg/vec3.h"
#include "solver/newton.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct mf_line_clamp {
    int on[2];        /* end e is clamped to a body */
    double tb[2][3];  /* its tangent in the body's axes, unit */
    double M[2][3];   /* the clamp's moment on the rod at the line's state, model axes */
    double K[144];    /* 12 x 12 row-major, d(P)/d(u): P = (F_start, F_end, M_start, M_end) the
                         supports' force and moment on the rod, u = (r_start, r_end, phi_start,
                         phi_end) their positions and the clamps' small rotations */
    double dmom[6];   /* M's change with the line's own Newton correction dU0 */
    double *dUphi;    /* [6 n] the state's response to a unit rotation phi of each clamp */
    double *Rraw;     /* [n] scratch: the residual before the end conditions */
    double *rows;     /* [12 n] scratch: its held rows, then its clamps' slope rows */
    mf_band Jraw;     /* scratch: the tangent before the end conditions */
    int n;
};

static const mf_end *end_of(const mf_model *m, int l, int e)
{
    return e == 0 ? &m->line[l].start : &m->line[l].end;
}

int mf_system_end_clamped(const mf_system *y, int l, int e)
{
    return y->clamp && y->clamp[l] && y->clamp[l]->on[e];
}

void mf_system_clamp_model(const mf_model *m, int l, mf_model *lm)
{
    for (int e = 0; e < 2; e++) {
        const mf_end *end = end_of(m, l, e);
        if (end->attach_kind != MF_ATTACH_BODY || !end->has_tangent) continue;
        double R[3][3], *t = e == 0 ? lm->start.tangent : lm->end.tangent;
        mf_body_rotation(m->body[end->attach_index].position + 3, R, NULL);
        for (int i = 0; i < 3; i++)
            t[i] = R[i][0] * end->tangent[0] + R[i][1] * end->tangent[1] +
                   R[i][2] * end->tangent[2];
    }
}

int mf_system_clamp_alloc(mf_system *y)
{
    y->clamp = calloc((size_t)y->nline, sizeof(struct mf_line_clamp *));
    if (!y->clamp) return MF_ENOMEM;
    for (int l = 0; l < y->nline; l++) {
        int any = 0;
        for (int e = 0; e < 2; e++) {
            const mf_end *end = end_of(y->base, l, e);
            any |= end->attach_kind == MF_ATTACH_BODY && end->has_tangent;
        }
        if (!any) continue;
        struct mf_line_clamp *c = calloc(1, sizeof *c);
        if (!c) return MF_ENOMEM;
        y->clamp[l] = c;
        for (int e = 0; e < 2; e++) {
            const mf_end *end = end_of(y->base, l, e);
            c->on[e] = end->attach_kind == MF_ATTACH_BODY && end->has_tangent;
            double len = sqrt(end->tangent[0] * end->tangent[0] +
                              end->tangent[1] * end->tangent[1] +
                              end->tangent[2] * end->tangent[2]);
            for (int i = 0; c->on[e] && i < 3; i++)
                c->tb[e][i] = end->tangent[i] / len;
        }
    }
    return MF_OK;
}

static void clamp_release(struct mf_line_clamp *c)
{
    free(c->dUphi);
    free(c->Rraw);
    free(c->rows);
    mf_band_free(&c->Jraw);
    c->dUphi = c->Rraw = c->rows = NULL;
    c->n = 0;
}

void mf_system_clamp_free(mf_system *y)
{
    for (int l = 0; y->clamp && l < y->nline; l++) {
        if (!y->clamp[l]) continue;
        clamp_release(y->clamp[l]);
        free(y->clamp[l]);
    }
    free(y->clamp);
    y->clamp = NULL;
}

/* The scratch sized for line l's unknowns and band now (a pay-out or a new node set changes
 * them). */
static int clamp_ready(mf_system *y, int l)
{
    struct mf_line_clamp *c = y->clamp[l];
    const mf_band *J = &y->line[l]->nw->J;
    int n = y->line[l]->p.lay.ndof;
    if (c->n == n && c->Jraw.ab && c->Jraw.kl == J->kl && c->Jraw.ku == J->ku) return MF_OK;
    clamp_release(c);
    c->dUphi = calloc((size_t)6 * (size_t)n, sizeof(double));
    c->Rraw = malloc(sizeof(double) * (size_t)n);
    c->rows = malloc(sizeof(double) * 12 * (size_t)n);
    if (!c->dUphi || !c->Rraw || !c->rows || mf_band_init(&c->Jraw, n, J->kl, J->ku) != MF_OK) {
        clamp_release(c);
        return MF_ENOMEM;
    }
    c->n = n;
    return MF_OK;
}

void mf_system_clamp_dirs_at(const mf_system *y, const double *q, int l, double t[2][3])
{
    memset(t, 0, 6 * sizeof(double));
    for (int e = 0; e < 2; e++) {
        if (!mf_system_end_clamped(y, l, e)) continue;
        const mf_end *end = end_of(y->base, l, e);
        double R[3][3];
        mf_body_rotation(q + 3 * y->npt + 6 * end->attach_index + 3, R, NULL);
        /* In the body's axes as the model in force gives it (a stage may turn it). */
        const double *tb = y->clamp[l]->tb[e], *tm = end_of(y->m, l, e)->tangent;
        double len = sqrt(tm[0] * tm[0] + tm[1] * tm[1] + tm[2] * tm[2]), tu[3];
        if (len > 0.0 && isfinite(len)) {
            for (int i = 0; i < 3; i++)
                tu[i] = tm[i] / len;
            tb = tu;
        }
        for (int i = 0; i < 3; i++)
            t[e][i] = R[i][0] * tb[0] + R[i][1] * tb[1] + R[i][2] * tb[2];
    }
}

void mf_system_clamp_dirs_now(const mf_system *y, int l, double t[2][3])
{
    const mf_solver *s = y->line[l];
    memset(t, 0, 6 * sizeof(double));
    for (int e = 0; e < 2; e++)
        for (int c = 0; mf_system_end_clamped(y, l, e) && c < s->p.d; c++)
            t[e][s->p.axis[c]] = s->p.end[e].t[c];
}

void mf_system_clamp_hold(mf_system *y, int l, double t[2][3])
{
    mf_solver *s = y->line[l];
    for (int e = 0; e < 2; e++) {
        if (!mf_system_end_clamped(y, l, e) || s->p.d != 3) continue;
        mf_end_bc *b = &s->p.end[e];
        double len = sqrt(t[e][0] * t[e][0] + t[e][1] * t[e][1] + t[e][2] * t[e][2]);
        if (!(len > 0.0)) continue;
        for (int c = 0; c < 3; c++)
            b->t[c] = t[e][s->p.axis[c]] / len;
        /* The normals turned with the tangent: the first one's part across the new tangent
         * (the clamp's constraint is the same for any pair spanning the plane across t). */
        double dot = b->n[0][0] * b->t[0] + b->n[0][1] * b->t[1] + b->n[0][2] * b->t[2], n0 = 0.0;
        double v[3];
        for (int c = 0; c < 3; c++) {
            v[c] = b->n[0][c] - dot * b->t[c];
            n0 += v[c] * v[c];
        }
        if (!(n0 > 0.25)) { /* nearly along t: any axis far from it */
            int k = fabs(b->t[0]) < fabs(b->t[1]) ? (fabs(b->t[0]) < fabs(b->t[2]) ? 0 : 2)
                                                   : (fabs(b->t[1]) < fabs(b->t[2]) ? 1 : 2);
            n0 = 0.0;
            for (int c = 0; c < 3; c++) {
                v[c] = (c == k) - b->t[k] * b->t[c];
                n0 += v[c] * v[c];
            }
        }
        n0 = sqrt(n0);
        for (int c = 0; c < 3; c++)
            b->n[0][c] = v[c] / n0;
        mf_cross3(b->t, b->n[0], b->n[1]);
        /* The line's own model too: a restart or a refresh of its problem reads it there. */
        memcpy(e == 0 ? s->m->start.tangent : s->m->end.tangent, t[e], 3 * sizeof(double));
    }
}

void mf_system_clamp_turn(const double t0[3], const double t1[3], double phi[3])
{
    double c[3];
    mf_cross3(t0, t1, c);
    double sn = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double cs = t0[0] * t1[0] + t0[1] * t1[1] + t0[2] * t1[2];
    double k = sn > 0.0 ? atan2(sn, cs) / sn : 1.0;
    for (int i = 0; i < 3; i++)
        phi[i] = k * c[i];
}

void mf_system_clamp_slerp(const double t0[3], const double t1[3], double f, double out[3])
{
    double phi[3];
    mf_system_clamp_turn(t0, t1, phi);
    double a = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
    if (!(a > 1e-300)) {
        memcpy(out, t1, 3 * sizeof(double));
        return;
    }
    /* Rodrigues: t0 turned by f a about phi / a (t0 is across the axis). */
    double k[3] = {phi[0] / a, phi[1] / a, phi[2] / a}, kt[3];
    mf_cross3(k, t0, kt);
    for (int i = 0; i < 3; i++)
        out[i] = cos(f * a) * t0[i] + sin(f * a) * kt[i];
}

void mf_system_clamp_predict(const mf_system *y, int l, double t0[2][3], double t1[2][3],
                             double *U)
{
    const struct mf_line_clamp *c = y->clamp ? y->clamp[l] : NULL;
    if (!c || c->n != y->line[l]->p.lay.ndof) return;
    for (int e = 0; e < 2; e++) {
        if (!c->on[e]) continue;
        double phi[3];
        mf_system_clamp_turn(t0[e], t1[e], phi);
        for (int j = 0; j < 3; j++) {
            if (phi[j] == 0.0) continue;
            const double *v = c->dUphi + (size_t)(3 * e + j) * c->n;
            for (int i = 0; i < c->n; i++)
                U[i] += phi[j] * v[i];
        }
    }
}

/* The clamps' moments on the rod at its state from the residual before the end conditions, and
 * the line's moment on its attachments (y->endm). */
static void moments(mf_system *y, int l)
{
    struct mf_line_clamp *c = y->clamp[l];
    const mf_solver *s = y->line[l];
    const mf_problem *p = &s->p;
    for (int e = 0; e < 2; e++) {
        memset(c->M[e], 0, sizeof c->M[e]);
        memset(y->endm[l][e], 0, sizeof y->endm[l][e]);
        if (!c->on[e]) continue;
        int srow = p->lay.vec_dof[2 * p->end[e].node + 1];
        double r1[3] = {0, 0, 0}, Q[3] = {0, 0, 0}, m[3];
        for (int k = 0; k < p->d; k++) {
            r1[p->axis[k]] = s->U[srow + k];
            Q[p->axis[k]] = c->Rraw[srow + k];
        }
        mf_cross3(r1, Q, m);
        for (int i = 0; i < 3; i++) {
            c->M[e][i] = m[i];
            y->endm[l][e][i] = -m[i];
        }
    }
}

int mf_system_clamp_moments(mf_system *y, int l, double lf)
{
    if (!y->clamp || !y->clamp[l]) return MF_OK;
    int rc = clamp_ready(y, l);
    if (rc != MF_OK) return rc;
    mf_solver *s = y->line[l];
    if (mf_assemble(&s->p, s->U, lf, y->clamp[l]->Rraw, NULL) != MF_OK) return MF_ENOCONVERGE;
    moments(y, l);
    return MF_OK;
}

/* P's change (12) for a change v of the state: the held rows' (forces) and, at a clamp,
 * dM = dr' x Q + r' x dQ. */
static void outputs_times(const mf_system *y, int l, const double *v, double dP[12])
{
    const struct mf_line_clamp *c = y->clamp[l];
    const mf_solver *s = y->line[l];
    const mf_problem *p = &s->p;
    int n = c->n;
    for (int i = 0; i < 12; i++) {
        const double *r = c->rows + (size_t)i * n;
        double acc = 0.0;
        for (int k = 0; k < n; k++)
            acc += r[k] * v[k];
        dP[i] = acc; /* rows 6..11: dQ, turned into dM below */
    }
    for (int e = 0; e < 2; e++) {
        double dQ[3], dr1[3] = {0, 0, 0}, r1[3] = {0, 0, 0}, Q[3] = {0, 0, 0}, a[3], b[3];
        memcpy(dQ, dP + 6 + 3 * e, sizeof dQ);
        if (!c->on[e]) {
            memset(dP + 6 + 3 * e, 0, 3 * sizeof(double));
            continue;
        }
        int srow = p->lay.vec_dof[2 * p->end[e].node + 1];
        for (int k = 0; k < p->d; k++) {
            dr1[p->axis[k]] = v[srow + k];
            r1[p->axis[k]] = s->U[srow + k];
            Q[p->axis[k]] = c->Rraw[srow + k];
        }
        mf_cross3(dr1, Q, a);
        mf_cross3(r1, dQ, b);
        for (int i = 0; i < 3; i++)
            dP[6 + 3 * e + i] = a[i] + b[i];
    }
}

int mf_system_clamp_linearize(mf_system *y, int l, double lf, const double K6[36],
                              const double *dU, const double *dU0)
{
    if (!y->clamp || !y->clamp[l]) return MF_OK;
    int rc = clamp_ready(y, l);
    if (rc != MF_OK) return rc;
    struct mf_line_clamp *c = y->clamp[l];
    mf_solver *s = y->line[l];
    const mf_problem *p = &s->p;
    int n = c->n;
    if (p->d != 3) return MF_EINTERNAL; /* a system's lines are 3D */
    if (mf_assemble(p, s->U, lf, c->Rraw, &c->Jraw) != MF_OK) return MF_ENOCONVERGE;
    moments(y, l);
    /* The rows before the end conditions: each end's held position rows (model axes), then its
     * clamp's slope rows (zero where it is not clamped or not held). */
    memset(c->rows, 0, sizeof(double) * 12 * (size_t)n);
    for (int e = 0; e < 2; e++) {
        const mf_end_bc *b = &p->end[e];
        for (int k = 0; k < p->d; k++) {
            int held = (b->fixed & (1u << k)) != 0;
            int rowv = p->lay.vec_dof[2 * b->node] + k, rows = p->lay.vec_dof[2 * b->node + 1] + k;
            double *hv = c->rows + (size_t)(3 * e + p->axis[k]) * n;
            double *hs = c->rows + (size_t)(6 + 3 * e + p->axis[k]) * n;
            for (int col = rowv - c->Jraw.kl; held && col <= rowv + c->Jraw.ku; col++)
                if (col >= 0 && col < n) hv[col] = *mf_band_at(&c->Jraw, rowv, col);
            for (int col = rows - c->Jraw.kl; c->on[e] && col <= rows + c->Jraw.ku; col++)
                if (col >= 0 && col < n) hs[col] = *mf_band_at(&c->Jraw, rows, col);
        }
    }
    /* The response to each clamp's rotation phi: its end-condition rows t.Q and n_k.r' change by
     * phi.(t x Q) and phi.(n_k x r'), so J dU = -B phi, with the LU supports.c left. */
    memset(c->dUphi, 0, sizeof(double) * 6 * (size_t)n);
    int nrhs = 0;
    for (int e = 0; e < 2; e++) {
        if (!c->on[e]) continue;
        const mf_end_bc *b = &p->end[e];
        int srow = p->lay.vec_dof[2 * b->node + 1];
        double Q[3], r1[3], tq[3], nr[2][3];
        for (int k = 0; k < 3; k++) {
            Q[k] = c->Rraw[srow + k];
            r1[k] = s->U[srow + k];
        }
        mf_cross3(b->t, Q, tq);
        mf_cross3(b->n[0], r1, nr[0]);
        mf_cross3(b->n[1], r1, nr[1]);
        for (int j = 0; j < 3; j++) {
            /* component space is the model's axes in 3D: phi's component j is axis j's */
            int jc = 0;
            for (int k = 0; k < 3; k++)
                if (p->axis[k] == j) jc = k;
            double *v = c->dUphi + (size_t)(3 * e + j) * n;
            v[srow] = -tq[jc];
            v[srow + 1] = -nr[0][jc];
            v[srow + 2] = -nr[1][jc];
            nrhs++;
        }
    }
    if (nrhs > 0 && mf_band_solve_many(&s->nw->J, 6, c->dUphi, n) != MF_OK) return MF_EINTERNAL;
    for (int e = 0; e < 2; e++)
        if (!c->on[e]) memset(c->dUphi + (size_t)3 * e * n, 0, sizeof(double) * 3 * (size_t)n);
    /* K: the positions' columns (forces from supports.c, moments from the responses dU), then
     * the rotations'. */
    memset(c->K, 0, sizeof c->K);
    for (int j = 0; j < 12; j++) {
        const double *v = j < 6 ? dU + (size_t)j * n : c->dUphi + (size_t)(j - 6) * n;
        if (j >= 6 && !c->on[(j - 6) / 3]) continue;
        double dP[12];
        outputs_times(y, l, v, dP);
        for (int i = 0; i < 12; i++)
            c->K[12 * i + j] = j < 6 && i < 6 ? K6[6 * i + j] : dP[i];
    }
    memset(c->dmom, 0, sizeof c->dmom);
    if (dU0) {
        double dP[12];
        outputs_times(y, l, dU0, dP);
        memcpy(c->dmom, dP + 6, sizeof c->dmom);
    }
    return MF_OK;
}

void mf_system_line_K12(const mf_system *y, int l, double K[144])
{
    if (y->clamp && y->clamp[l]) {
        memcpy(K, y->clamp[l]->K, sizeof(double) * 144);
        return;
    }
    memset(K, 0, sizeof(double) * 144);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            K[12 * i + j] = y->lineK[l][6 * i + j];
}

void mf_system_clamp_dmoment(const mf_system *y, int l, double dm[6])
{
    if (y->clamp && y->clamp[l])
        memcpy(dm, y->clamp[l]->dmom, 6 * sizeof(double));
    else
        memset(dm, 0, 6 * sizeof(double));
}
