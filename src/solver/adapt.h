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

/* One line of a system adapted as a pass of mf_adapt_solve adapts a one-line model
 * (solver/system_adapt.c). Both read s's recorded steps, whose nodes and estimates the caller has
 * completed (mf_record_complete_step with MF_RECORD_NODES | MF_RECORD_ESTIMATE). */

/* The largest estimate of each quantity over s's recorded steps into est (NAN where none is a
 * number); returns the largest of them over tol, HUGE_VAL when a step has no estimate at all.
 * *resolved: whether every step's touchdowns have the spacing their layer asks for. */
double mf_adapt_ratio(const mf_solver *s, double tol, double est[3], int *resolved);

/* The next node set of s (base positions over the base length, the features kept as nodes) for
 * an estimate of ratio times tol, coarsening allowed when coarsen; into *out (malloc'd), its
 * count; 0 when no monitor can be read (fewer than 5 nodes), MF_ADAPT_MAX_NODES + 1 past the
 * cap (*out NULL), -1 out of memory. */
int mf_adapt_next_nodes(const mf_solver *s, double ratio, double tol, int coarsen, double **out);

#endif
