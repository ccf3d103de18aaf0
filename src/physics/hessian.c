/* The energy's second variation and the stability check (hessian.h, docs/stability.md). The
 * rod's potential energy is
 *   Π = ∫ ½ EI r''·r'' + W(ν) ds + seabed penalty - work of dead loads,   ν = |r'|,
 * whose internal force is λ r' with λ = W'(ν)/ν, so its second variation is
 *   δ²Π = ∫ EI δr''·δr'' + λ δr'·δr' + ν (dλ/dν) (t·δr')² + k_contact δz² ds,   t = r'/ν,
 * and ν² = g(λ) gives ν dλ/dν = 2ν²/g'(λ) (an inextensible rod: a penalty for t·δr' = 0)
 * (docs/formulation.md §19). Assembled on the trial functions at the table's quadrature points
 * (each point of [0, L] once) with the mass matrix ∫ N_a N_b ds; stability is the definiteness of
 * the pencil H - σM, decided and measured by src/linalg/symband.c. */
#include "physics/hessian.h"
#include "physics/fields.h"
#include "physics/law.h"
#include "physics/seabed.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define PENALTY 1e6     /* constraint stiffness relative to the largest physical one nearby */
#define REMOVED 1e8     /* eigenvalue of a removed unknown, in units of μ_ref */
#define MARGIN_ITS 12   /* at most this many inverse iterations for the unit-diagonal margin, */
#define MARGIN_TOL 1e-4 /* fewer once it settles to this (relative) */
#define LOWEST_ITS 30   /* at most this many for the lowest eigenvalue of the pencil, */
#define LOWEST_TOL 1e-9 /* fewer once its Rayleigh quotient settles to this (relative) */
#define BRACKETS 60     /* shifts tried below an indefinite pencil's lowest eigenvalue */

/* Half-bandwidth of the trial-trial coupling. */
static int bandwidth(const mf_problem *p)
{
    const mf_table *t = &p->table;
    int kd = p->d - 1;
    for (int iq = 0; iq < t->nq; iq++) {
        const mf_qpoint *q = &t->q[iq];
        const int *slot = t->trial_slot + q->trial;
        int lo = p->lay.ndof, hi = 0;
        for (int j = 0; j < q->ntrial; j++) {
            int dof = p->lay.vec_dof[slot[j]];
            if (dof < lo) lo = dof;
            if (dof > hi) hi = dof;
        }
        if (q->ntrial && hi - lo + p->d - 1 > kd) kd = hi - lo + p->d - 1;
    }
    return kd;
}

/* Adds the energy density's Hessian into H and the trial functions' products into M at every
 * quadrature point; *lam_max gets the largest |λ|. Returns MF_OK or MF_RETRY. */
static int add_density(const mf_problem *p, const double *U, mf_symband *H, mf_symband *M,
                       double *lam_max)
{
    const mf_table *t = &p->table;
    int d = p->d, zc = d - 1;
    /* The inextensible rod's penalty: far above its bending stiffness EI/h² (h the local node
     * spacing) and its tension. */
    double lmax = 0.0;
    for (int k = 0; k < p->basis->nscal; k++)
        lmax = fmax(lmax, fabs(U[p->lay.scal_dof[k]]));
    *lam_max = lmax;
    for (int iq = 0; iq < t->nq; iq++) {
        const mf_qpoint *q = &t->q[iq];
        const int *slot = t->trial_slot + q->trial;
        double(*tr)[3] = t->trial + q->trial;
        mf_field f;
        mf_field_at_qpoint(p, iq, U, &f);
        const double *r = f.r[0], *r1 = f.r[1];
        const mf_segprops *seg = &p->m->prop[q->seg];
        double lam = f.lambda, g, dg, nu2 = 0.0;
        if (mf_law_g(p->law, seg->EA, lam, &g, &dg) != MF_OK) return MF_RETRY;
        for (int c = 0; c < d; c++)
            nu2 += r1[c] * r1[c];
        double nu = sqrt(nu2), tv[3] = {0, 0, 0};
        if (!(nu > 0)) return MF_RETRY;
        for (int c = 0; c < d; c++)
            tv[c] = r1[c] / nu;
        *lam_max = fmax(*lam_max, fabs(lam));
        double h = mf_basis_spacing(p->basis, q->s);
        double scale = fmax(seg->EI / (h * h), lmax);
        double penalty = PENALTY * (scale > 0 ? scale : 1.0);
        double stretch = dg > 0 ? 2.0 * nu2 / dg : penalty;
        double contact;
        mf_seabed_reaction(p, r[zc], &contact);
        double w = q->w;
        for (int a = 0; a < q->ntrial; a++) {
            int ra = p->lay.vec_dof[slot[a]];
            for (int b = 0; b < q->ntrial; b++) {
                int cb = p->lay.vec_dof[slot[b]];
                double bend = w * seg->EI * tr[a][2] * tr[b][2];
                double ten = w * tr[a][1] * tr[b][1];
                double mass = w * tr[a][0] * tr[b][0];
                for (int c = 0; c < d; c++)
                    for (int e = 0; e < d; e++) {
                        if (ra + c > cb + e) continue; /* the upper triangle holds both */
                        double v = ten * stretch * tv[c] * tv[e];
                        if (c == e) {
                            v += bend + ten * lam;
                            *mf_symband_at(M, ra + c, cb + e) += mass;
                        }
                        if (c == zc && e == zc) v += contact * mass;
                        *mf_symband_at(H, ra + c, cb + e) += v;
                    }
            }
        }
    }
    return MF_OK;
}

/* Unknown i leaves the variation: its eigenvalue becomes `removed`, far above the physical ones. */
static void remove_unknown(mf_symband *H, mf_symband *M, int i, double removed)
{
    mf_symband_unit_row(H, i, removed);
    mf_symband_unit_row(M, i, 1.0);
}

/* Held components leave the variation; clamp normals are held by a penalty. */
static void apply_supports(const mf_problem *p, mf_symband *H, mf_symband *M, double removed)
{
    int d = p->d;
    for (int e = 0; e < p->nsupport; e++) {
        const mf_end_bc *b = &p->end[e];
        int v = p->lay.vec_dof[2 * b->node], sl = p->lay.vec_dof[2 * b->node + 1];
        for (int c = 0; c < d; c++)
            if (b->fixed & (1u << c)) remove_unknown(H, M, v + c, removed);
        if (!b->clamp) continue;
        double big = 0.0;
        for (int c = 0; c < d; c++)
            big = fmax(big, fabs(*mf_symband_at(H, sl + c, sl + c)));
        big = PENALTY * (big > 0 ? big : 1.0);
        for (int k = 0; k + 1 < d; k++)
            for (int c = 0; c < d; c++)
                for (int c2 = c; c2 < d; c2++)
                    *mf_symband_at(H, sl + c, sl + c2) += big * b->n[k][c] * b->n[k][c2];
    }
}

int mf_hessian_assemble(const mf_problem *p, const double *U, mf_symband *H, mf_symband *M,
                        double *scale)
{
    int kd = bandwidth(p), rc = mf_symband_init(H, p->lay.ndof, kd);
    if (rc != MF_OK) return rc;
    rc = mf_symband_init(M, p->lay.ndof, kd);
    double lam_max = 0.0;
    if (rc == MF_OK) rc = add_density(p, U, H, M, &lam_max);
    if (rc != MF_OK) {
        mf_symband_free(H);
        mf_symband_free(M);
        return rc;
    }
    /* μ_ref: the lowest eigenvalue of the pinned column's bending and of the string at the
     * largest tension, the physical scale of the lowest modes (docs/stability.md). */
    double k = PI / p->L, mu_ref = p->EI * k * k * k * k + lam_max * k * k;
    if (!(mu_ref > 0)) mu_ref = p->load_scale * k * k;
    if (!(mu_ref > 0)) mu_ref = 1.0;
    *scale = mu_ref;
    /* Tension unknowns are condensed into the stretch stiffness: they leave the variation. */
    for (int s = 0; s < p->basis->nscal; s++)
        remove_unknown(H, M, p->lay.scal_dof[s], REMOVED * mu_ref);
    apply_supports(p, H, M, REMOVED * mu_ref);
    return MF_OK;
}

/* The factor of H - σM into F (allocated here) and the count of eigenvalues below σ; diag, when
 * not NULL, gets the diagonal of H - σM. Returns MF_OK or MF_ENOMEM. */
static int factor_at(const mf_symband *H, const mf_symband *M, double sigma, mf_symband *F,
                     int *negative, double *diag)
{
    int rc = mf_symband_shifted(H, sigma, M, F);
    if (rc != MF_OK) return rc;
    for (int i = 0; diag && i < F->n; i++)
        diag[i] = *mf_symband_at(F, i, i);
    mf_symband_ldlt(F, negative);
    return MF_OK;
}

/* The lowest mode x (B-normalized) and eigenvalue of (H, M), knowing that H - σM has `negative`
 * eigenvalues below σ and F is its factor: when none, inverse iteration with F; else with the
 * factor at a shift below all of them, found by stepping down from σ by powers of four of |σ|:
 * the first shift below them lies within a factor of four of the lowest, so that inverse
 * iteration converges in a few steps even when the next eigenvalue is close (a column just past
 * its critical load on 2001 nodes: a shift at -μ_ref converged at 0.92 a step). */
static int lowest_mode(const mf_symband *H, const mf_symband *M, mf_symband *F, int negative,
                       double sigma, double mu_ref, double *x, double *mu)
{
    for (int i = 0; i < H->n; i++)
        x[i] = 1.0 + 0.5 * sin(1.7 * i);
    double shift = sigma, step = fabs(sigma) > 0 ? fabs(sigma) : 1e-6 * mu_ref;
    for (int k = 0; negative > 0 && k < BRACKETS; k++) {
        shift = sigma - step;
        step *= 4.0;
        mf_symband_free(F);
        int rc = factor_at(H, M, shift, F, &negative, NULL);
        if (rc != MF_OK) return rc;
    }
    if (negative > 0) { /* below -4^BRACKETS |σ|: nothing physical; the bound stays */
        *mu = shift;
        return MF_OK;
    }
    return mf_symband_lowest(M, F, shift, LOWEST_ITS, LOWEST_TOL, x, mu);
}

/* phi = x scaled to max |x| = 1 over the position unknowns, that entry positive; tension and held
 * unknowns (decoupled, of eigenvalue REMOVED μ_ref) are set to 0. */
static void mode_out(const mf_problem *p, const double *x, double *phi)
{
    int n = p->lay.ndof;
    double big = 0.0;
    memcpy(phi, x, sizeof(double) * (size_t)n);
    for (int s = 0; s < p->basis->nscal; s++)
        phi[p->lay.scal_dof[s]] = 0.0;
    for (int e = 0; e < p->nsupport; e++)
        for (int c = 0; c < p->d; c++)
            if (p->end[e].fixed & (1u << c)) phi[p->lay.vec_dof[2 * p->end[e].node] + c] = 0.0;
    for (int j = 0; j < p->basis->nnodes; j++)
        for (int c = 0; c < p->d; c++) {
            double v = phi[p->lay.vec_dof[2 * j] + c];
            if (fabs(v) > fabs(big)) big = v;
        }
    for (int i = 0; big != 0.0 && i < n; i++)
        phi[i] /= big;
}

int mf_stability_mode(const mf_problem *p, const double *U, mf_stability *out, double *phi)
{
    mf_symband H, M, F = {0, 0, 0, NULL};
    mf_stability res;
    int rc = mf_hessian_assemble(p, U, &H, &M, &res.scale);
    if (rc != MF_OK) return rc;
    int n = H.n;
    double sigma = -MF_STABILITY_TOL * res.scale, mu = 0.0;
    double *diag = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double *x = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    rc = diag && x ? factor_at(&H, &M, sigma, &F, &res.negative, diag) : MF_ENOMEM;
    res.stable = rc == MF_OK && res.negative == 0;
    res.margin = -1.0;
    if (rc == MF_OK && res.stable)
        rc = mf_symband_scaled_least(&F, diag, MARGIN_ITS, MARGIN_TOL, &res.margin);
    if (rc == MF_OK) rc = lowest_mode(&H, &M, &F, res.negative, sigma, res.scale, x, &mu);
    if (rc == MF_OK) {
        res.lowest = mu / res.scale;
        if (phi) mode_out(p, x, phi);
        *out = res;
    }
    free(diag);
    free(x);
    mf_symband_free(&F);
    mf_symband_free(&H);
    mf_symband_free(&M);
    return rc;
}

int mf_stability_check(const mf_problem *p, const double *U, mf_stability *out)
{
    return mf_stability_mode(p, U, out, NULL);
}

int mf_stability_mode_nearest(const mf_problem *p, const double *U, double *mu, double *phi)
{
    mf_symband H, M, F = {0, 0, 0, NULL};
    double scale = 0.0, rho = NAN;
    int rc = mf_hessian_assemble(p, U, &H, &M, &scale), negative = 0;
    if (rc != MF_OK) return rc;
    double sigma = -MF_STABILITY_TOL * scale;
    double *x = malloc(sizeof(double) * (size_t)(H.n > 0 ? H.n : 1));
    rc = x ? factor_at(&H, &M, sigma, &F, &negative, NULL) : MF_ENOMEM;
    /* Shift-invert at σ: the iteration goes to the eigenvalue nearest σ, whatever the factor's
     * inertia (M is positive definite, so x'Mx stays positive). */
    for (int i = 0; rc == MF_OK && i < H.n; i++)
        x[i] = 1.0 + 0.5 * sin(1.7 * i);
    if (rc == MF_OK) rc = mf_symband_lowest(&M, &F, sigma, LOWEST_ITS, LOWEST_TOL, x, &rho);
    if (rc == MF_OK) {
        *mu = rho / scale;
        mode_out(p, x, phi);
    }
    free(x);
    mf_symband_free(&F);
    mf_symband_free(&H);
    mf_symband_free(&M);
    return rc;
}
