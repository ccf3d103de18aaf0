/* The stepper (docs/formulation.md §9): the model and problem in force at a path parameter, and
 * one recorded step solved from the last converged state with cut-back, increment regrowth and
 * the seabed stiffness continuation. Stages and their node-set changes are stages.c's. */
#ifndef MF_PATH_H
#define MF_PATH_H

#include "physics/hessian.h"
#include "solver/solver.h"

/* Puts in force the state of path pa at tau: stage 0, the load factor and the held components'
 * targets; a later stage, a fresh model (a copy of the one in force with the stage's keys at
 * tau, validated before it replaces it) and the problem rebuilt or refreshed from it. *lf gets
 * the load factor. MF_OK; MF_EINPUT when the keys at tau break a rule (the model in force stays
 * as it was); another negative code. */
int mf_path_apply(mf_solver *s, const mf_path *pa, double tau, double *lf, mf_error *err);

/* A load step's Newton at load factor lf on a stiff seabed, through a continuation of the seabed's
 * stiffness from soft (seabed_start.c), from s->U (the first step: the initial shape's
 * penetration first scaled to the soft bed). *iterations gets every Newton iteration it took.
 * MF_OK; MF_RETRY when it fails (why filled; the caller cuts the increment back), or when the
 * model has no seabed stiff enough to need it; MF_ENOMEM. */
int mf_path_seabed_continuation(mf_solver *s, double lf, int *iterations, double *residual,
                                char *why, size_t whylen);

/* The laid line's predictor (seabed_start.c): the analytic start (initial.h, mf_initial_catenary)
 * of the model in force at load factor lf, allocated (the caller frees it), or NULL when the
 * model has no seabed, has friction, or starts otherwise; and s->U moved by that start's change
 * from `before` (the start of the state s->U converged at) to the model in force at lf: MF_OK,
 * or MF_RETRY (s->U unchanged). */
double *mf_path_seabed_shape(mf_solver *s, double lf);
int mf_path_seabed_predict(mf_solver *s, double lf, const double *before);

/* Branch switching at a bifurcation: from the unstable state Ub (at load factor lf, the problem
 * in force there) perturbed along its critical mode phi by ±a, a = 1e-3 L doubled up to 10
 * times, Newton (mf_solver_newton: under a near symmetry, gauged and turned to the loads' plane)
 * until it reaches a stable equilibrium (then MF_OK, s->U holds it, *st and *full its check and
 * *amp, when not NULL, a / L); else s->U is Ub again and MF_RETRY. Iterations add to
 * *iterations. Load control's crossings (path.c) and arc length's under a near symmetry
 * (arclength.c). */
int mf_path_switch_branch(mf_solver *s, double lf, const double *Ub, const double *phi,
                          mf_stability *st, int *full, double *amp, int *iterations, double *resid,
                          char *why, size_t whylen);

/* The stability of the state s->U on the problem in force: 1, 0, or -1 (not known). A taut rod
 * is decided by the sufficient condition (then *st has stable = 1 and no eigenvalue: full = 0);
 * else *full = 1 and *st is mf_stability_check's. (branch.c) */
int mf_path_stability(mf_solver *s, mf_stability *st, int *full);

/* The kind of the crossing between tau_a (stable) and tau_b (s->U, its critical mode phi):
 * MF_CRITICAL_BIFURCATION when |φ·q| <= 1e-3 Σ|q_i|, q the change of the residual at s->U from
 * tau_a to tau_b, else MF_CRITICAL_LIMIT_POINT; MF_CRITICAL_NONE when a residual cannot be
 * evaluated. Uses work[2n]; leaves the problem at tau_b. (branch.c) */
int mf_path_crossing_kind(mf_solver *s, const mf_path *pa, double tau_a, double tau_b,
                          const double *phi, double *work);

/* A crossing whose stable end is the critical state itself: Ua, the converged state at tau_a
 * with its lowest eigenvalue all but zero (a recorded step exactly at a critical load: its
 * tangent is singular, so Newton fails from it toward tau, the problem in force at tau, load
 * factor lf). Its lowest mode is the critical one: at a bifurcation (mf_path_crossing_kind) the
 * switch perturbs Ua along it and converges at lf (mf_path_switch_branch). MF_OK when that
 * reaches a stable state (s->U, *st, *full; *crit the bifurcation at tau_a, switched); MF_RETRY
 * (s->U is Ua again) at a limit point or when no stable state is reached; MF_ENOMEM. (branch.c) */
int mf_path_cross_neutral(mf_solver *s, const mf_path *pa, double tau_a, double tau, double lf,
                          const double *Ua, mf_critical *crit, mf_stability *st, int *full,
                          int *iterations, double *resid, char *why, size_t whylen);

/* What mf_path_advance returns under analysis.control auto at a limit point. */
#define MF_PATH_ARC 2

/* One recorded step: Newton from the last converged state at tau0 to tau1, cut back on failure
 * down to s->min_increment of the step, then recorded. MF_OK, MF_ENOCONVERGE (s->failure says
 * why) or another negative code; under auto, MF_PATH_ARC at a limit point (found as a crossing,
 * seen coming in the lowest eigenvalue, or as load control's failure): the stable state before
 * it is s->U at *arc_from (recorded as this step unless it is tau0) and the stage goes on by arc
 * length (solver/arclength.h). */
int mf_path_advance(mf_solver *s, const mf_path *pa, int step, int nsteps, double tau0,
                    double tau1, double *arc_from, mf_error *err);

#endif
