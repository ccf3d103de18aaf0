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

/* The spacings H[j] wanted on the intervals of grid x[0 .. n-1], graded so that neighbouring
 * spacings differ by at most `ratio`: on x itself (a spacing's steps are then the grid's), or
 * with `graded` on a sub-grid of x whose every piece is no longer than its spacing (so that
 * they are steps of the spacing). Into *xs (m points) and *Hs (m - 1 spacings), malloc'd,
 * returning m; -1 out of memory; cap + 1 (both NULL) when the sub-grid would pass cap pieces
 * (adapt_grade.c). */
int mf_adapt_grade(const double *x, const double *H, int n, double ratio, int graded, int cap,
                   double **xs, double **Hs);

/* The nodes of gap [a, e] of the base line, where the wanted spacing on the intervals of grid
 * x[0 .. nx-1] is H[j]: k intervals of equal integral of 1/H, at least `least`; into out at *n
 * (adapt_grade.c). */
void mf_adapt_fill_gap(const double *x, const double *H, int nx, double a, double e, int least,
                       double *out, int *n);

#endif
