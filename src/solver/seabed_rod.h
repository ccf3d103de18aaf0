/* The laid rod (issue 14, item 4; docs/accuracy.md "Touchdowns"): the planar heavy elastica of a
 * rod of bending stiffness EI laid on a flat rigid bed from one end and hanging to a pinned end
 * X along and Z above it (seabed_rod.c). The laid start of a bending rod, where the cable's laid
 * catenary with its boundary layer (mf_initial_laid_bending) puts the lift-off metres off when
 * the bending length sqrt(EI/H) is long (a tenth of the weight). */
#ifndef MF_SEABED_ROD_H
#define MF_SEABED_ROD_H

#include "model/model.h"

#define MF_LAID_ROD_GRID 640 /* intervals of the suspended part at most */

/* A solution: on the bed (unstretched arc length sa from the laid end below s0) straight under
 * H; from the lift-off s0 on, the angle th, curvature k (in sa), position x, z (from the laid
 * end, z above the bed) and tension T on n + 1 points spaced ds. */
typedef struct {
    double H, V0, s0; /* horizontal force, the vertical force just past the lift-off, lift-off */
    double Ls, EA, EI;
    mf_law law;
    int n;
    double ds;
    double th[MF_LAID_ROD_GRID + 1], k[MF_LAID_ROD_GRID + 1], x[MF_LAID_ROD_GRID + 1],
        z[MF_LAID_ROD_GRID + 1], T[MF_LAID_ROD_GRID + 1];
} mf_laid_rod;

/* A laid rod with what it was solved for (Ls, w, EA, law, EI, X, Z) and the solve's return: the
 * laid line's predictor keeps its last in the solver (solver.h, seabed_start.c), so that a load
 * step's two analytic starts, the converged state's and the step's, solve each rod once (the
 * step's own is the next step's converged one). solved 0: none. */
typedef struct {
    int solved, rc;
    double Ls, w, EA, EI, X, Z;
    mf_law law;
    mf_laid_rod rod;
} mf_laid_rod_kept;

/* Solves the laid rod of unstretched length Ls, weight w > 0, axial stiffness EA (law), EI > 0,
 * between the laid end and the pinned end (X, Z), Z > 0: 0, or -1 when it has no such state (the
 * rod lifts off at its laid end, or does not reach) or the bending length is too short for the
 * grid (then the boundary layer of mf_initial_laid_bending describes it). */
int mf_laid_rod_solve(double Ls, double w, double EA, mf_law law, double EI, double X, double Z,
                      mf_laid_rod *rod);

/* The solution at sa: position x, z, unit tangent angle th, curvature k and tension T. */
void mf_laid_rod_at(const mf_laid_rod *rod, double sa, double *x, double *z, double *th, double *k,
                    double *T);

#endif
