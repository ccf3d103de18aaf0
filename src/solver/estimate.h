/* The error estimate of a recorded step (docs/accuracy.md, "Error estimate"): Richardson's, from
 * the same model solved again on two coarser node sets (every other node, twice), warm-started
 * from the step's solution. */
#ifndef MF_ESTIMATE_H
#define MF_ESTIMATE_H

#include "solver/solver.h"

/* The estimated relative errors of step st's position (over the line's length), tension (over
 * the largest |T| at the nodes) and reactions (over the largest reaction component) into
 * est[0..2]; NAN where no honest estimate exists (a coarse solve failed, too few nodes, seabed
 * friction, differences at rounding level). On the problem in force; st's node fields are
 * computed (fine). MF_OK, or MF_ENOMEM. */
int mf_estimate_step(mf_solver *s, const mf_step *st, double est[3]);

#endif
