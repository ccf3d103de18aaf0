/* Arc-length continuation of a stage (docs/stability.md "Path following", docs/formulation.md
 * "The augmented system"): the path (U, τ) followed by pseudo-arclength with a tangent predictor
 * and a bordered Newton corrector, one recorded step per point, through limit points where the
 * stage parameter τ falls and rises again; the stage ends on τ = 1 exactly. */
#ifndef MF_ARCLENGTH_H
#define MF_ARCLENGTH_H

#include "solver/solver.h"

typedef struct mf_arc mf_arc;

/* Whether path pa can be followed by arc length: not on a seabed with friction (the path's
 * history is the friction's), and through a stage that changes rod.length only for a line whose
 * nodes all move continuously with the length (one segment or graded positions, no attachment,
 * no refinement: the path's unknowns are then the nodal values node by node, on the node set of
 * each τ). 1 or 0. */
int mf_arc_possible(const mf_solver *s, const mf_path *pa);

/* Whether stage key `path` changes the line's length (its node set with it): rod.length or a
 * segment's length (rod.segments.N.length). 1 or 0. */
int mf_stage_key_changes_length(const char *path);

/* Starts the continuation of path pa from the converged state s->U at tau (the problem in force
 * there, its last recorded step), the stage having nsteps steps: the first arc length is that of
 * one step (1/nsteps in τ along the tangent), or the distance the last recorded step covered in
 * the same stage when shorter. MF_OK with *out set, or an error (err set). */
int mf_arc_begin(mf_solver *s, const mf_path *pa, double tau, int nsteps, mf_arc **out,
                 mf_error *err);

/* One point of the path, recorded as step `step` of the stage with its stability: the arc length
 * halved on failure (down to 1/1024 of the first, then MF_ENOCONVERGE with s->failure filled),
 * grown again after quick convergence; *done = 1 when the point is the stage's end (τ = 1). Past
 * 50 points per step of the stage without reaching it, MF_ENOCONVERGE. */
int mf_arc_advance(mf_solver *s, const mf_path *pa, mf_arc *a, int step, int *done,
                   mf_error *err);

void mf_arc_free(mf_arc *a);

#endif
