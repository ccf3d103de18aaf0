/* Adaptive nodes (docs/accuracy.md, "Adaptive nodes"): with discretization.tolerance, the model
 * solved on successive node sets, each equidistributing a monitor of the last solution, until
 * the error estimate of every recorded step meets the tolerance or a cap is reached. */
#ifndef MF_ADAPT_H
#define MF_ADAPT_H

#include "solver/solver.h"

#define MF_ADAPT_MAX_PASSES 8   /* solves, the first on the model's own nodes included */
#define MF_ADAPT_MAX_NODES 4001 /* the most nodes a pass may place */

/* Runs *sp's model (mf_solver_steps) and, when its base model has a tolerance, adapts: *sp is
 * replaced by the solver of the kept node set, the pass of the smallest estimate (the others
 * freed), its adapt report filled (s->adapt; met = 0 with a note when a cap was reached, the
 * estimate stalled or a finer pass failed). The return code is the kept solve's: MF_OK,
 * MF_ENOCONVERGE (the first pass failed; nothing adapted), or another negative code with err
 * filled. */
int mf_adapt_solve(mf_solver **sp, mf_error *err);

#endif
