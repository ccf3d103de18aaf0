/* The second variation of the rod's potential energy at a converged equilibrium, the mass
 * matrix of its trial functions, and the stability test of the pencil they form: stable, the
 * lowest eigenvalue, the count of negative ones and the lowest mode (docs/stability.md). */
#ifndef MF_HESSIAN_H
#define MF_HESSIAN_H

#include "physics/problem.h"
#include "linalg/symband.h"

typedef struct {
    int stable;    /* 1: every admissible variation raises the energy (H - σM positive
                      definite, σ = -MF_STABILITY_TOL μ_ref); 0: one lowers it */
    double margin; /* smallest eigenvalue of H - σM scaled to a unit diagonal: in (0, 1] when
                      stable, -1 when not (the relative measure the limit-point test divides) */
    double lowest; /* μ_min / μ_ref, μ_min the lowest eigenvalue of H φ = μ M φ: independent of
                      the node count (converges to the continuum's as h -> 0); below -τ unstable */
    int negative;  /* how many eigenvalues μ lie below σ (Sylvester's inertia): 0 when stable */
    double scale; /* μ_ref = EI (π/L)⁴ + T_ref (π/L)², T_ref the largest |λ| (force / length²
                     units of μ: EI κ⁴) */
    int neutral;          /* 1: the lowest mode was the rigid rotation about the chord (a
                             symmetry, mf_chord_rotation), left out of the verdict: the fields
                             above are those of the variations that keep the gauge unknown */
    double neutral_value; /* then: that mode's eigenvalue / μ_ref (zero to rounding) */
} mf_stability;

/* Relative tolerance τ of the criterion: eigenvalues above -τ μ_ref count as not negative
 * (rounding of a neutral mode is not instability). */
#define MF_STABILITY_TOL 1e-6

/* The energy Hessian H and the mass matrix M = ∫ N_a N_b ds (each component, position and slope
 * trial functions alike) at state U, allocated here (mf_symband_free releases both): bending
 * EI δr''·δr'', tension λ|δr'|² plus the stretch stiffness ν dλ/dν (t·δr')², the seabed's
 * contact stiffness. The tension unknowns are condensed out and the supports' held components
 * removed (rows of the identity in M, a diagonal far above *scale in H: eigenvalues that never
 * count); clamp normals are held by a penalty. *scale gets μ_ref. Dead loads add nothing; seabed
 * friction, which has no potential, is left out. Returns MF_OK, MF_ENOMEM, or MF_RETRY (a
 * stretch outside the law's range) with nothing allocated. */
int mf_hessian_assemble(const mf_problem *p, const double *U, mf_symband *H, mf_symband *M,
                        double *scale);

/* Whether the equilibrium U is stable (planar models in their plane only), with its lowest
 * eigenvalue and the count of negative ones. Returns MF_OK, or MF_ENOMEM / MF_RETRY with *out
 * unchanged. */
int mf_stability_check(const mf_problem *p, const double *U, mf_stability *out);

/* The same, and the mode of the lowest eigenvalue into phi[p->lay.ndof] (component space, the
 * unknowns' layout; tension and held unknowns 0) scaled to max |φ| = 1 over the position
 * unknowns, that largest entry positive. phi may be NULL. */
int mf_stability_mode(const mf_problem *p, const double *U, mf_stability *out, double *phi);

/* The mode of the eigenvalue of H φ = μ M φ nearest to zero (from below when the state is
 * unstable in a mode that is all but neutral: for a compressed string the smoothest one, where
 * the lowest is the finest the nodes resolve), by inverse iteration at σ; *mu gets μ / μ_ref
 * (its sign says whether the mode is unstable), phi as mf_stability_mode's. MF_OK, MF_ENOMEM or
 * MF_RETRY. */
int mf_stability_mode_nearest(const mf_problem *p, const double *U, double *mu, double *phi);

#include "physics/chord.h" /* the rotation about the chord, which the check leaves out */

#endif
