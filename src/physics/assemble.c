/* The one assembler of every discretization (docs/formulation.md §15). Terms and their tangents
 * follow docs/formulation.md §8: bending EI r''·v'', tension λ r'·v', loads q·v, the seabed's
 * reaction and friction (seabed.c), and the constraint ½(r'·r' - g(λ)) weighted by μ (law.c); the
 * fields at each quadrature point come from fields.c. */
#include "physics/assemble.h"
#include "physics/drag.h"
#include "physics/law.h"

#include <math.h>
#include <string.h>

/* The tangent of a run of quadrature points with the same functions (the Gauss points of one
 * piece, often of one interval): accumulated densely, then added to the band once. */
typedef struct {
    const mf_qpoint *q;                     /* the run's first point: its slot lists */
    double vv[MF_EVAL_MAX][MF_EVAL_MAX];    /* test e x trial j, the same for every component */
    double vl[MF_EVAL_MAX][MF_EVAL_MAX][3]; /* test e x tension k, component c */
    double cv[MF_EVAL_MAX][MF_EVAL_MAX][3]; /* constraint e x trial j, component c */
    double cl[MF_EVAL_MAX][MF_EVAL_MAX];    /* constraint e x tension k */
} local_tangent;

static int same_functions(const mf_table *t, const mf_qpoint *a, const mf_qpoint *b)
{
    return a->ntrial == b->ntrial && a->ntest == b->ntest && a->nlam == b->nlam &&
           a->ncon == b->ncon &&
           !memcmp(t->trial_slot + a->trial, t->trial_slot + b->trial,
                   sizeof(int) * (size_t)a->ntrial) &&
           !memcmp(t->test_slot + a->test, t->test_slot + b->test,
                   sizeof(int) * (size_t)a->ntest) &&
           !memcmp(t->lam_slot + a->lam, t->lam_slot + b->lam, sizeof(int) * (size_t)a->nlam) &&
           !memcmp(t->con_slot + a->con, t->con_slot + b->con, sizeof(int) * (size_t)a->ncon);
}

static void local_start(local_tangent *L, const mf_qpoint *q, int d)
{
    L->q = q;
    for (int e = 0; e < q->ntest; e++) {
        memset(L->vv[e], 0, sizeof(double) * (size_t)q->ntrial);
        memset(L->vl[e], 0, sizeof(double[3]) * (size_t)q->nlam);
    }
    for (int e = 0; e < q->ncon; e++) {
        memset(L->cv[e], 0, sizeof(double[3]) * (size_t)q->ntrial);
        memset(L->cl[e], 0, sizeof(double) * (size_t)q->nlam);
    }
    (void)d;
}

static void local_flush(const mf_problem *p, const local_tangent *L, mf_band *J)
{
    const mf_table *t = &p->table;
    const mf_qpoint *q = L->q;
    int d = p->d;
    if (!q) return;
    for (int e = 0; e < q->ntest; e++) {
        int row = p->lay.vec_dof[t->test_slot[q->test + e]];
        for (int j = 0; j < q->ntrial; j++) {
            int col = p->lay.vec_dof[t->trial_slot[q->trial + j]];
            for (int c = 0; c < d; c++)
                mf_band_add(J, row + c, col + c, L->vv[e][j]);
        }
        for (int k = 0; k < q->nlam; k++) {
            int col = p->lay.scal_dof[t->lam_slot[q->lam + k]];
            for (int c = 0; c < d; c++)
                mf_band_add(J, row + c, col, L->vl[e][k][c]);
        }
    }
    for (int e = 0; e < q->ncon; e++) {
        int row = p->lay.scal_dof[t->con_slot[q->con + e]];
        for (int j = 0; j < q->ntrial; j++) {
            int col = p->lay.vec_dof[t->trial_slot[q->trial + j]];
            for (int c = 0; c < d; c++)
                mf_band_add(J, row, col + c, L->cv[e][j][c]);
        }
        for (int k = 0; k < q->nlam; k++)
            mf_band_add(J, row, p->lay.scal_dof[t->lam_slot[q->lam + k]], L->cl[e][k]);
    }
}

int mf_assemble_lo(const mf_problem *p, const double *U, const double *lo, double lf, double *R,
                   mf_band *J)
{
    static _Thread_local local_tangent L;
    L.q = NULL;
    const mf_table *t = &p->table;
    const mf_model *m = p->m;
    int d = p->d, zc = d - 1;
    if (d != 2 && d != 3) return MF_EINTERNAL; /* by construction; bounds the loops below */
    int seabed = m->seabed.present;
    double zb = p->zb; /* relative to the problem's origin, as the positions are */
    memset(R, 0, sizeof(double) * (size_t)p->lay.ndof);
    if (J) mf_band_zero(J);

    for (int iq = 0; iq < t->nq; iq++) {
        const mf_qpoint *q = &t->q[iq];
        if (J && (!L.q || !same_functions(t, L.q, q))) {
            local_flush(p, &L, J);
            local_start(&L, q, d);
        }
        const int *tslot = t->trial_slot + q->trial;
        double(*tr)[3] = t->trial + q->trial;
        mf_field f;
        mf_field_at_qpoint_lo(p, iq, U, lo, &f);
        const double *r = f.r[0], *r1 = f.r[1], *r2 = f.r[2];
        const mf_segprops *seg = &m->prop[q->seg];
        double EI = seg->EI, lam = f.lambda, g, dg;
        if (mf_law_g(p->law, seg->EA, lam, &g, &dg) != MF_OK) return MF_RETRY;
        double qv[3] = {0, 0, 0};
        const double *ql = p->qload ? p->qload[iq] : p->qconst;
        for (int c = 0; c < d; c++)
            qv[c] = lf * ql[c];
        double contact = 0.0;         /* -dq_z/dz of the seabed's reaction */
        double dfric[3][3] = {{0.0}}; /* d(friction force)/dr */
        int friction = 0;
        if (seabed && r[zc] < zb) {
            double normal = mf_seabed_reaction(p, r[zc], &contact);
            qv[zc] += normal;
            friction = mf_seabed_friction(p, iq, r, normal, contact, qv, dfric);
        }
        /* Current drag (docs/formulation.md "Current drag"): a follower load on the shape. */
        double df_drp[3][3] = {{0.0}}, df_dz[3] = {0.0, 0.0, 0.0};
        int drag = p->drag && seg->diameter > 0.0;
        if (drag) {
            const mf_current *cur = &m->env.current;
            double u[3], du[3], fd[3] = {0, 0, 0};
            mf_drag_coeffs dc = {m->env.water_density, seg->diameter, seg->cd_normal,
                                 seg->cd_axial};
            mf_current_at(cur->n, cur->z, (const double(*)[3])cur->velocity, cur->uniform,
                          r[zc] + p->origin[zc], u, du);
            mf_drag_at(d, p->axis, u, du, r1, &dc, fd, df_drp, df_dz);
            for (int c = 0; c < d; c++) {
                qv[c] += lf * fd[c];
                df_dz[c] *= lf;
                for (int k = 0; k < d; k++)
                    df_drp[c][k] *= lf;
            }
        }
        double w = q->w, rr = 0.0;
        for (int c = 0; c < d; c++)
            rr += r1[c] * r1[c];

        for (int e = 0; e < q->ntest; e++) {
            int row = p->lay.vec_dof[t->test_slot[q->test + e]];
            const double *v = t->test[q->test + e];
            for (int c = 0; c < d; c++)
                R[row + c] += w * (EI * r2[c] * v[2] + lam * r1[c] * v[1] - qv[c] * v[0]);
            if (!J) continue;
            for (int j = 0; j < q->ntrial; j++) {
                int col = p->lay.vec_dof[tslot[j]];
                L.vv[e][j] += w * (EI * tr[j][2] * v[2] + lam * tr[j][1] * v[1]);
                if (contact != 0.0)
                    mf_band_add(J, row + zc, col + zc, w * contact * tr[j][0] * v[0]);
                if (friction)
                    for (int c = 0; c < zc; c++)
                        for (int a = 0; a <= zc; a++)
                            mf_band_add(J, row + c, col + a, -w * dfric[c][a] * tr[j][0] * v[0]);
                if (drag)
                    for (int c = 0; c < d; c++) {
                        for (int k = 0; k < d; k++)
                            mf_band_add(J, row + c, col + k, -w * df_drp[c][k] * tr[j][1] * v[0]);
                        mf_band_add(J, row + c, col + zc, -w * df_dz[c] * tr[j][0] * v[0]);
                    }
            }
            for (int k = 0; k < q->nlam; k++) {
                double a = w * t->lam[q->lam + k] * v[1];
                for (int c = 0; c < d; c++)
                    L.vl[e][k][c] += a * r1[c];
            }
        }
        for (int e = 0; e < q->ncon; e++) {
            int row = p->lay.scal_dof[t->con_slot[q->con + e]];
            double mu = w * t->con[q->con + e];
            R[row] += mu * 0.5 * (rr - g);
            if (!J) continue;
            for (int j = 0; j < q->ntrial; j++)
                for (int c = 0; c < d; c++)
                    L.cv[e][j][c] += mu * r1[c] * tr[j][1];
            for (int k = 0; k < q->nlam; k++)
                L.cl[e][k] += -0.5 * mu * dg * t->lam[q->lam + k];
        }
    }
    if (J) local_flush(p, &L, J);
    /* Point loads and end forces: dead, so no tangent. */
    for (int i = 0; i < p->npoint; i++) {
        const mf_eval *e = &p->point_eval[i];
        for (int k = 0; k < e->ntest; k++) {
            int row = p->lay.vec_dof[e->test_slot[k]];
            for (int c = 0; c < d; c++)
                R[row + c] -= lf * p->point_force[i][c] * e->test[k][0];
        }
    }
    /* The bed's reaction on a point load resting on it, at its own s (seabed.h). */
    for (int i = 0; seabed && i < m->npoint; i++) {
        double contact, normal = mf_seabed_point_reaction(p, i, U, lo, &contact);
        if (!(contact > 0.0)) continue;
        const mf_eval *e = &p->point_eval[i];
        for (int k = 0; k < e->ntest; k++) {
            int row = p->lay.vec_dof[e->test_slot[k]] + zc;
            R[row] -= normal * e->test[k][0];
            if (J)
                for (int j = 0; j < e->ntrial; j++)
                    mf_band_add(J, row, p->lay.vec_dof[e->trial_slot[j]] + zc,
                                contact * e->trial[j][0] * e->test[k][0]);
        }
    }
    for (int i = 0; i < p->lay.ndof; i++)
        if (!isfinite(R[i])) return MF_RETRY;
    return MF_OK;
}

int mf_assemble(const mf_problem *p, const double *U, double lf, double *R, mf_band *J)
{
    return mf_assemble_lo(p, U, NULL, lf, R, J);
}

void mf_apply_ends_lo(const mf_problem *p, const double *U, const double *lo, double *R, mf_band *J,
                      double (*reaction)[3])
{
    int d = p->d;
    for (int e = 0; e < p->nsupport; e++) {
        const mf_end_bc *b = &p->end[e];
        int vrow = p->lay.vec_dof[2 * b->node], srow = p->lay.vec_dof[2 * b->node + 1];
        if (reaction)
            for (int c = 0; c < 3; c++)
                reaction[e][c] = c < d && (b->fixed & (1u << c)) ? R[vrow + c] : 0.0;
        for (int c = 0; c < d; c++) {
            if (!(b->fixed & (1u << c))) continue;
            R[vrow + c] = U[vrow + c] - b->target[c] + (lo ? lo[vrow + c] : 0.0);
            if (J) {
                mf_band_zero_row(J, vrow + c);
                *mf_band_at(J, vrow + c, vrow + c) = 1.0;
            }
        }
        if (!b->clamp) continue;
        /* Slope rows: t·R (the stretch stays free), then n_k·r' = 0. */
        double rt = 0.0;
        for (int c = 0; c < d; c++)
            rt += b->t[c] * R[srow + c];
        if (J) {
            int j0 = srow - p->kl < 0 ? 0 : srow - p->kl;
            int j1 =
                srow + d - 1 + p->ku > p->lay.ndof - 1 ? p->lay.ndof - 1 : srow + d - 1 + p->ku;
            for (int col = j0; col <= j1; col++) {
                double v = 0.0;
                for (int c = 0; c < d; c++) {
                    int row = srow + c;
                    if (col >= row - J->kl && col <= row + J->ku)
                        v += b->t[c] * *mf_band_at(J, row, col);
                }
                if (col >= srow - J->kl && col <= srow + J->ku) *mf_band_at(J, srow, col) = v;
            }
            for (int k = 1; k < d; k++)
                mf_band_zero_row(J, srow + k);
            for (int k = 1; k < d; k++)
                for (int c = 0; c < d; c++)
                    *mf_band_at(J, srow + k, srow + c) = b->n[k - 1][c];
        }
        R[srow] = rt;
        for (int k = 1; k < d; k++) {
            double v = 0.0;
            for (int c = 0; c < d; c++)
                v += b->n[k - 1][c] * (lo ? U[srow + c] + lo[srow + c] : U[srow + c]);
            R[srow + k] = v;
        }
    }
}

void mf_apply_ends(const mf_problem *p, const double *U, double *R, mf_band *J,
                   double (*reaction)[3])
{
    mf_apply_ends_lo(p, U, NULL, R, J, reaction);
}
