/* Stability of a converged equilibrium: the second variation of the rod's potential energy on
 * the trial space, positive definite or not (docs/method.md, "Stability"). */
#ifndef MF_STABILITY_H
#define MF_STABILITY_H

#include "physics/problem.h"

typedef struct {
    int stable;    /* 1: every admissible variation raises the energy; 0: one lowers it */
    double margin; /* smallest eigenvalue of the Hessian scaled to a unit diagonal: in (0, 1]
                      when stable, <= 0 when not (then only its sign is known: -1) */
} mf_stability;

/* The energy Hessian at state U: bending EI δr''·δr'', tension λ|δr'|² plus the stretch
 * stiffness ν dλ/dν (t·δr')², the seabed's contact stiffness, with the supports' held
 * components and clamp normals removed. Dead loads add nothing; seabed friction, which has no
 * potential, is left out. Planar models are checked in their plane only. Returns MF_OK, or
 * MF_ENOMEM / MF_RETRY (a stretch outside the law's range), with *out unchanged. */
int mf_stability_check(const mf_problem *p, const double *U, mf_stability *out);

#endif
