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
#define BRACKETS 60     /* shifts tried below an indefinite pencil's lowest eigenvalue, */
#define BRACKET_FIRST 1e-3 /* the first BRACKET_FIRST μ_ref below σ, then by powers of four */
#define LOWEST_CERT 1e-5   /* the lowest eigenvalue certified to this (relative) by a Sturm */
#define LOWEST_FLOOR 1e-9  /* count, or to this in units of μ_ref near zero; */
#define BISECT_SHRINK 1e-2 /* each round of bisection narrows the bracket's relative width so */
#define POLISH_ITS 3       /* iterations from the certificate's factor, for the mode */
#define BISECTIONS 60      /* at most this many halvings of the least unstable one's bracket, */
#define LEAST_WIDTH 1e-2   /* to this width relative to its upper end */
#define NEUTRAL_MATCH 0.99 /* |cos| of the lowest mode and the rotation: the mode is it */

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
    /* The inextensible rod's penalty: far above the stiffness of the lowest modes, bending
     * EI (π/L)² and tension, so that they keep t·δr' = 0 to 1/PENALTY. Not EI/h² (h the local
     * spacing): that made H's condition grow like PENALTY (L/h)⁴, and at h = L/625 rounding
     * moved the lowest eigenvalue of a buckled column by 10 % and more (docs/accuracy.md
     * "Adaptive nodes"). Finer modes need no more: a penalty above |λ| keeps their stretch
     * term positive, and their own eigenvalues lie far above the lowest. */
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
        double k = PI / p->L, scale = fmax(seg->EI * k * k, lmax);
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
    /* The bed's reaction on a point load resting on it (seabed.h): contact times N_a N_b at s_p. */
    for (int i = 0; p->m->seabed.present && i < p->m->npoint; i++) {
        double contact;
        mf_seabed_point_reaction(p, i, U, NULL, &contact);
        if (!(contact > 0.0)) continue;
        const mf_eval *e = &p->point_eval[i];
        for (int a = 0; a < e->ntrial; a++)
            for (int b = 0; b < e->ntrial; b++) {
                int ra = p->lay.vec_dof[e->trial_slot[a]] + zc,
                    cb = p->lay.vec_dof[e->trial_slot[b]] + zc;
                if (ra <= cb)
                    *mf_symband_at(H, ra, cb) += contact * e->trial[a][0] * e->trial[b][0];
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

/* A start for inverse iteration with a component on every mode: a fixed pseudo-random sequence
 * in [-1, 1) (xorshift64; the same numbers every run). A smooth start such as 1 + sin(i) has
 * almost nothing on some smooth modes (the pinned column's antisymmetric k = 2), so that the
 * iteration settles on the next one up before the lowest has grown. */
static void random_start(double *x, int n, unsigned round)
{
    unsigned long long v = 0x9E3779B97F4A7C15ull ^ (0xD1B54A32D192ED03ull * (round + 1u));
    for (int i = 0; i < n; i++) {
        v ^= v << 13;
        v ^= v >> 7;
        v ^= v << 17;
        x[i] = (double)(v >> 11) * 0x1p-52 - 1.0;
    }
}

/* The number of eigenvalues of (H, M) at or below shift into *negative; when there are none, the
 * factor of H - shift M replaces *F (the shift is a new lower bound to iterate from). */
static int count_below(const mf_symband *H, const mf_symband *M, double shift, mf_symband *F,
                       int *negative)
{
    mf_symband G = {0, 0, 0, NULL};
    int rc = factor_at(H, M, shift, &G, negative, NULL);
    if (rc == MF_OK && *negative == 0) {
        mf_symband_free(F);
        *F = G;
    } else
        mf_symband_free(&G);
    return rc;
}

/* The lowest mode x (B-normalized) and eigenvalue of (H, M), knowing that H - σM has `negative`
 * eigenvalues below σ and F is its factor. A lower bound lo (no eigenvalue below it) is σ when
 * there are none, else a shift found by stepping down from σ by powers of four of |σ|. Inverse
 * iteration from lo gives a Rayleigh quotient ρ, an upper bound of the lowest; the Sturm count at
 * ρ - δ (δ = LOWEST_CERT relative, LOWEST_FLOOR μ_ref absolute) certifies it: zero eigenvalues
 * below ρ - δ put the lowest in (ρ - δ, ρ]. A count above zero means the iteration settled on a
 * higher mode (or had not converged): the bracket (lo, ρ - δ) is narrowed by bisection on the
 * count, to a width a hundred times smaller each round, and the iteration started again from its
 * new lower end, where the lowest mode dominates. Every step costs one band factor, O(n kd²): a
 * stable state takes two (the check's and the certificate's) and the inverse iterations. */
static int lowest_mode(const mf_symband *H, const mf_symband *M, mf_symband *F, int negative,
                       double sigma, double mu_ref, double *x, double *mu)
{
    double lo = sigma, hi = HUGE_VAL, step = fmax(fabs(sigma), BRACKET_FIRST * mu_ref);
    for (int k = 0; negative > 0 && k < BRACKETS; k++) {
        hi = lo;
        lo = sigma - step;
        step *= 4.0;
        int rc = count_below(H, M, lo, F, &negative);
        if (rc != MF_OK) return rc;
    }
    if (negative > 0) { /* below -4^BRACKETS |σ|: nothing physical; the bound stays */
        random_start(x, H->n, 0);
        *mu = lo;
        return MF_OK;
    }
    double width = 1.0;
    for (unsigned round = 0;; round++) {
        double rho = NAN;
        random_start(x, H->n, round);
        int rc = mf_symband_lowest(M, F, lo, LOWEST_ITS, LOWEST_TOL, x, &rho);
        if (rc != MF_OK) return rc;
        if (!(rho >= lo)) rho = lo; /* no quotient (x'Mx = 0): the bound */
        double delta = LOWEST_CERT * fabs(rho) + LOWEST_FLOOR * mu_ref, below = rho - delta;
        if (below <= lo || hi - lo <= delta) {
            *mu = fmin(rho, hi);
            return MF_OK;
        }
        rc = count_below(H, M, below, F, &negative);
        if (rc != MF_OK) return rc;
        if (negative == 0) {
            /* Certified. F is now the factor at ρ - δ, just below the lowest: a few iterations
             * more from x converge the mode by δ / (gap to the next) each. */
            rc = mf_symband_lowest(M, F, below, POLISH_ITS, LOWEST_TOL, x, &rho);
            *mu = rho >= below ? rho : below;
            return rc;
        }
        hi = fmin(hi, below);
        width *= BISECT_SHRINK;
        double target = fmax(width * fmax(fabs(lo), fabs(hi)), delta);
        while (hi - lo > target) {
            double c = 0.5 * (lo + hi);
            rc = count_below(H, M, c, F, &negative);
            if (rc != MF_OK) return rc;
            if (negative == 0)
                lo = c;
            else
                hi = c;
        }
    }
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

/* The check of the pencil into *out, with unknown `pin` (when >= 0) also left out of the
 * variation (the gauge of the rotation about the chord), and its lowest mode into x[n]. With g
 * (a rotation mode) and match, *match gets |cos| of the angle between that mode and g in M's
 * inner product. MF_OK, MF_ENOMEM or MF_RETRY. */
static int check_pencil(const mf_problem *p, const double *U, int pin, mf_stability *out,
                        double *x, const double *g, double *match)
{
    mf_symband H, M, F = {0, 0, 0, NULL};
    mf_stability res;
    int rc = mf_hessian_assemble(p, U, &H, &M, &res.scale);
    if (rc != MF_OK) return rc;
    if (pin >= 0) remove_unknown(&H, &M, pin, REMOVED * res.scale);
    int n = H.n;
    double sigma = -MF_STABILITY_TOL * res.scale, mu = 0.0;
    double *diag = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    rc = diag ? factor_at(&H, &M, sigma, &F, &res.negative, diag) : MF_ENOMEM;
    res.stable = rc == MF_OK && res.negative == 0;
    res.margin = -1.0;
    res.neutral = 0;
    res.neutral_value = NAN;
    if (rc == MF_OK && res.stable)
        rc = mf_symband_scaled_least(&F, diag, MARGIN_ITS, MARGIN_TOL, &res.margin);
    if (rc == MF_OK) rc = lowest_mode(&H, &M, &F, res.negative, sigma, res.scale, x, &mu);
    if (rc == MF_OK && g && match) {
        /* |cos| of the angle between the mode and the rotation, in M's inner product. */
        double *Mg = diag + n, xg = 0.0, gg = 0.0, xx = 0.0;
        mf_symband_apply(&M, g, Mg);
        for (int i = 0; i < n; i++) {
            xg += x[i] * Mg[i];
            gg += g[i] * Mg[i];
        }
        mf_symband_apply(&M, x, Mg);
        for (int i = 0; i < n; i++)
            xx += x[i] * Mg[i];
        *match = gg > 0.0 && xx > 0.0 ? fabs(xg) / sqrt(gg * xx) : 0.0;
    }
    if (rc == MF_OK) {
        res.lowest = mu / res.scale;
        *out = res;
    }
    free(diag);
    mf_symband_free(&F);
    mf_symband_free(&H);
    mf_symband_free(&M);
    return rc;
}

int mf_stability_mode(const mf_problem *p, const double *U, mf_stability *out, double *phi)
{
    int n = p->lay.ndof;
    double *x = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1)), match = 0.0;
    if (!x) return MF_ENOMEM;
    double *g = x + n;
    int rotates = mf_chord_rotation(p, U, g), near = !rotates && mf_chord_rotation_of(p, U, 1, g);
    mf_stability res = {0};
    int rc = check_pencil(p, U, -1, &res, x, rotates || near ? g : NULL, &match);
    /* The lowest mode is the rigid rotation of the shape about its chord (docs/stability.md
     * "The rotation about the chord"): a symmetry, neutral, not an instability. The verdict is
     * the pencil's on the variations that keep the gauge unknown (the rotation's largest
     * component): every other variation differs from one of those by a rotation, which costs
     * no energy. Under a near symmetry (mf_chord_near) the same when the loads' torque holds
     * the turn (A of load_work > 0: the shape on their side), whatever the rotation's computed
     * eigenvalue (±5e-5 μ_ref of rounding at 161 nodes, Q = 1e-9), or while that is small. */
    double a[3], e[3], A = 0.0, B;
    if (near) mf_chord_load_work(p, U, a, e, &A, &B);
    if (rc == MF_OK && (rotates || (near && (A > 0.0 || fabs(res.lowest) <= MF_STABILITY_TOL))) &&
        match >= NEUTRAL_MATCH) {
        int pin = mf_chord_gauge_of(p, U, near, a, e);
        mf_stability gauged = res;
        if (pin >= 0) rc = check_pencil(p, U, pin, &gauged, x, NULL, NULL);
        if (pin >= 0 && rc == MF_OK) {
            gauged.neutral = 1;
            gauged.neutral_value = res.lowest;
            res = gauged;
        }
    }
    if (rc == MF_OK) {
        if (phi) mode_out(p, x, phi);
        *out = res;
    }
    free(x);
    return rc;
}

int mf_stability_check(const mf_problem *p, const double *U, mf_stability *out)
{
    return mf_stability_mode(p, U, out, NULL);
}

/* A shift just above the highest eigenvalue below σ, μ_N (N = `negative` of them), into *shift:
 * σ - 4ᵏ · BRACKET_FIRST μ_ref for the first k with fewer than N below it is a lower end lo
 * (count N - 1 at most), σ the upper end hi (count N); bisection on the count narrows (lo, hi] to
 * a relative width LEAST_WIDTH around μ_N. Then the eigenvalue nearest hi is μ_N (or one as close
 * to it as the bracket). MF_OK, MF_ENOMEM. */
static int above_highest_negative(const mf_symband *H, const mf_symband *M, double sigma,
                                  double mu_ref, int negative, double *shift)
{
    mf_symband G = {0, 0, 0, NULL};
    double hi = sigma, lo = sigma, step = fmax(fabs(sigma), BRACKET_FIRST * mu_ref);
    int count = negative, rc = MF_OK;
    for (int k = 0; count >= negative && k < BRACKETS && rc == MF_OK; k++) {
        hi = lo;
        lo = sigma - step;
        step *= 4.0;
        mf_symband_free(&G);
        rc = factor_at(H, M, lo, &G, &count, NULL);
    }
    for (int k = 0; rc == MF_OK && k < BISECTIONS && hi - lo > LEAST_WIDTH * fabs(hi); k++) {
        double c = 0.5 * (lo + hi);
        mf_symband_free(&G);
        rc = factor_at(H, M, c, &G, &count, NULL);
        if (count >= negative)
            hi = c;
        else
            lo = c;
    }
    mf_symband_free(&G);
    *shift = hi;
    return rc;
}

int mf_stability_mode_nearest(const mf_problem *p, const double *U, double *mu, double *phi)
{
    mf_symband H, M, F = {0, 0, 0, NULL};
    double scale = 0.0, rho = NAN;
    int rc = mf_hessian_assemble(p, U, &H, &M, &scale), negative = 0;
    if (rc != MF_OK) return rc;
    double sigma = -MF_STABILITY_TOL * scale, shift = sigma;
    double *x = malloc(sizeof(double) * (size_t)(H.n > 0 ? H.n : 1));
    rc = x ? factor_at(&H, &M, sigma, &F, &negative, NULL) : MF_ENOMEM;
    /* Unstable: the least unstable mode, from a shift just above its eigenvalue (the eigenvalue
     * nearest σ itself may be a stable one: the stretch of a string compressed to a third). */
    if (rc == MF_OK && negative > 0) {
        rc = above_highest_negative(&H, &M, sigma, scale, negative, &shift);
        mf_symband_free(&F);
        if (rc == MF_OK) rc = factor_at(&H, &M, shift, &F, &negative, NULL);
    }
    /* Shift-invert: the iteration goes to the eigenvalue nearest the shift, whatever the
     * factor's inertia (M is positive definite, so x'Mx stays positive). */
    for (int i = 0; rc == MF_OK && i < H.n; i++)
        x[i] = 1.0 + 0.5 * sin(1.7 * i);
    if (rc == MF_OK) rc = mf_symband_lowest(&M, &F, shift, LOWEST_ITS, LOWEST_TOL, x, &rho);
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
