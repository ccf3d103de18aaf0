/* The nonlinear solver, as GSL splits a solver from its driver (docs/formulation.md §9): a Newton
 * workspace (newton.h), the stepper (path.h: load steps, cut-back; stages.c: stages and node-set
 * changes) and the record of every converged step (record.h), around this object. */
#ifndef MF_SOLVER_H
#define MF_SOLVER_H

#include "physics/assemble.h"
#include "linalg/band.h"
#include "solver/seabed_rod.h"

/* Fields along the rod at a set of points (nodes or samples), model axes. */
typedef struct {
    int n;
    double *s, *x, *y, *z, *tension, *curvature;
    double *lambda, *stretch, *moment; /* λ, ν = |r'|, bending moment EI κ */
} mf_fields;

/* The laid line predictor's last touchdown profile (seabed_start.c, seabed_profile.c): the
 * heights and slopes its window's nodes j0 .. added to the analytic start (n of them, 0: none),
 * on a basis of nnodes, for the touchdown td. */
#define MF_SEABED_PATTERN 40
typedef struct {
    int n, j0, nnodes;
    double td;
    double dz[MF_SEABED_PATTERN];
} mf_seabed_pattern;

/* A critical point the path passed within a step (path.c): where the lowest eigenvalue of the
 * energy's second variation crossed zero from a stable equilibrium. */
enum { MF_CRITICAL_NONE = 0, MF_CRITICAL_BIFURCATION, MF_CRITICAL_LIMIT_POINT };
typedef struct {
    int kind;           /* MF_CRITICAL_* */
    double tau;         /* the stage parameter of the crossing (interpolated in the bracket) */
    double load_factor; /* the load factor there */
    int switched;       /* the path left it on a stable branch (after a perturbation along the
                           critical mode at a bifurcation) */
} mf_critical;

/* A snap-through the arc-length path went through (solver/arclength.c): from the last stable
 * step before a limit point, over the unstable part, to the first stable step past it whose
 * stage parameter has come back to the limit's: where load control would have the rod jump. */
typedef struct {
    int present;
    int from_step, to_step; /* record indices (0-based) of the two equilibria */
    double tau;             /* the stage parameter of the limit point */
    double load_factor;     /* the load factor there */
} mf_snap;

/* An unstable start left (solver/path.c, docs/stability.md "Unstable starts"): the first
 * sub-step from the initial shape had converged to an unstable equilibrium, which was perturbed
 * along its least unstable mode onto a stable one. */
typedef struct {
    int present;
    double tau;       /* the stage parameter of that sub-step */
    double lowest;    /* the unstable equilibrium's lowest eigenvalue (μ_min / μ_ref) */
    int negative;     /* and its count of negative ones */
    double amplitude; /* the perturbation along the mode (max |φ| = 1) that reached the stable
                         one, over L, signed; by the catenary start or the continuation the largest distance
                         of a node from the unstable state, over L */
    int by;           /* how it was left: MF_ESCAPE_MODE, _CATENARY or _BENDING */
} mf_escape;

enum { MF_ESCAPE_MODE, MF_ESCAPE_CATENARY, MF_ESCAPE_BENDING };

typedef struct {
    int stage, step; /* stage 0: the static load steps */
    double load_factor;
    double stage_parameter; /* the fraction of its stage's change applied (path.h's tau): the load
                               factor in stage 0, the linear progress of a later stage's keys */
    int iterations;        /* Newton iterations, all sub-steps included */
    int cutbacks;          /* sub-steps that failed and were retried smaller */
    double residual;       /* final scaled residual norm */
    double balance;        /* the whole rod's net force over the load scale (newton.h) */
    double balance_moment; /* its net moment about the model's reference point, over the load
                              scale times L; NAN (both) when not evaluated */
    int nsupport;
    double reaction[MF_MAX_SUPPORTS][3]; /* force of each support on the rod, model axes: start,
                                            end, then the attachments */
    int stable;    /* the energy's second variation is positive definite (physics/hessian.h); -1:
                      not known (the check could not be evaluated) */
    double margin; /* its smallest eigenvalue, unit diagonal: (0, 1] stable, -1 unstable */
    double lowest; /* the lowest eigenvalue of the second variation against the trial functions'
                      mass matrix over its physical scale (physics/hessian.h): independent of the
                      node count; NAN when not known */
    int negative;  /* the count of its negative eigenvalues; -1 when not known */
    double neutral; /* the eigenvalue (over the same scale) of a rigid rotation about the chord
                       left out of the verdict as a symmetry (physics/hessian.h); NAN: none */
    mf_critical critical; /* the last critical point passed in the step (kind NONE: none) */
    mf_snap snap;         /* set on the step that ends a snap-through */
    mf_escape escape;     /* set on the step whose start was escaped */
    mf_fields nodes, samples;
    double error_estimate[3]; /* estimated relative errors of the position, tension and
                                 reactions (solver/estimate.h); NAN: no honest estimate */
    int nnodes, nsamples; /* their n, known before they are computed */
    /* The record's own (record.c): the converged state, and whether the stability check and
     * the fields above are still to be computed from it (they are, at the latest, before the
     * problem changes: mf_record_complete). */
    double *U;
    int nU;      /* capacity of U */
    unsigned pending; /* what is not computed yet: MF_RECORD_STABILITY (stable, margin),
                         _NODES, _SAMPLES (record.h) */
    int previewed; /* error_estimate is an adaptive pass's preview (mf_estimate_preview), not an
                      honest estimate (solver/adapt.c) */
} mf_step;

/* Failure classes (docs/reliability.md): "diverged" (Newton's iterations or line search),
 * "singular_tangent" (an unknown lost its support), "limit_point" (the path's stiffness fell to
 * zero: the load cannot grow further this way), "unstable_path" (the path went through a
 * bifurcation: the last equilibrium was unstable), "non_finite" (a non-finite value or a
 * stretch outside the law's range), "invalid_state" (a stage moved a key through a value the
 * rules refuse), "unstable_equilibrium" (every step converged, the last one is unstable),
 * "precision_floor" (the residual converged, the rod's balance did not: newton.c). */
typedef struct {
    int stage, step;
    double load_factor;
    const char *kind;
    char reason[512];
} mf_failure;

/* Progress report: called after every Newton iteration and every step (may be NULL). */
typedef void (*mf_progress_fn)(void *ctx, int stage, int step, int nsteps, int iteration,
                               double residual, int done);

typedef struct mf_newton mf_newton;

/* A path parameter tau in [0, 1] within a stage: the static stage raises the load factor and
 * moves held components from the initial shape to their targets; a later stage moves its keys
 * linearly from their values at the stage's start. */
typedef struct {
    int stage;
    double start_target[MF_MAX_SUPPORTS][3], final_target[MF_MAX_SUPPORTS][3]; /* stage 0 */
    const mf_stage *st;   /* stage > 0: the base model's */
    double *start_values; /* the stage's keys at its start, flat */
    int warm; /* stage 0 from another solve's equilibrium: the loads stay fully applied and only
                 the held components move, from where that solve held them to the targets */
} mf_path;

/* Where a run stands between recorded steps: the stage being solved, its next step, its path. */
typedef struct {
    mf_path path;
    int started; /* the first stage has begun */
    int stage, step, finished;
    double *v0; /* the stage's keys at its start (stages > 0) */
    struct mf_arc *arc; /* the stage's arc-length continuation (solver/arclength.h); NULL
                           under load control */
} mf_cursor;

/* What the adaptive node loop did (solver/adapt.c, discretization.tolerance); passes 0: it did
 * not run (no tolerance). */
typedef struct {
    int passes;         /* solves made on successive node sets */
    int nodes;          /* the kept node set's (the pass of the smallest estimate) */
    double tolerance;   /* discretization.tolerance */
    double estimate[3]; /* the largest position, tension, reactions estimate over the checked
                           steps of the kept solve (NAN: none honest) */
    int met;            /* the estimate met the tolerance */
    char note[200];     /* why not, when not */
} mf_adapt_report;

typedef struct mf_solver {
    mf_model *base; /* the model as given (own copy), never changed */
    mf_model *m;          /* the model in force now: base itself for the static steps, a
                             fresh copy with a stage's keys (path.c) once a stage moves them */
    mf_problem p;
    double *U;    /* the state */
    mf_newton *nw; /* the Newton workspace (residual, tangent, scales, trial states) */
    int nstep, cstep;
    mf_step *steps;
    int converged; /* every step so far converged */
    mf_failure failure;
    mf_progress_fn progress;
    void *progress_ctx;
    double min_increment; /* smallest load-factor sub-step, as a fraction of a step */
    double balance_tol;   /* the net force (moment) over the load scale a converged state may
                           * leave; 0: the recorded steps' 1e-9 (newton.c). A load step's
                           * intermediate sub-steps, never recorded, are held to less (path.c) */
    int total_iterations;
    double newton_seconds; /* wall time spent in Newton iterations (benchmarks) */
    mf_cursor cursor;      /* where mf_solver_next stands */
    /* What mf_solver_reset restores: the initial state and the end conditions it was built
     * with; reusable while no stage has changed the problem. */
    double *U0;
    mf_end_bc end0[MF_MAX_SUPPORTS];
    int reusable;
    int warm; /* the static stage starts from another solve's equilibrium (mf_solver_warm_start) */
    mf_adapt_report adapt; /* solver/adapt.c's, when it made this solver's node set */
    double estimate_preview; /* > 0 on an adaptive pass (adapt.c), its tolerance: a step whose
                                touchdown layer the nodes do not resolve is estimated by
                                mf_estimate_preview (solver/estimate.h) */
    mf_seabed_pattern seabed_pattern; /* the predictor's last touchdown profile */
    mf_laid_rod_kept laid_rod;        /* the predictor's last laid rod (seabed_rod.h) */
} mf_solver;

/* Discretizes the model (copied) and sets the initial state. */
mf_solver *mf_solver_alloc(const mf_model *m, mf_error *err);
void mf_solver_free(mf_solver *s);

/* Makes s as mf_solver_alloc made it (same model), without allocating: MF_OK, or MF_RETRY when
 * a stage changed its problem (then free it and allocate another). */
int mf_solver_reset(mf_solver *s);

/* Starts s's static stage from prev's last static equilibrium instead of the initial shape (a
 * warm start: neighbouring cases of a sweep): one load step at the full loads, the held ends
 * moving from where prev held them to s's targets, cut back as any step. Before the first step
 * of s; prev solved with the same node set and unknowns (MF_EINPUT otherwise, with the reason).
 * Friction is path-dependent, so a model with seabed friction refuses it. */
int mf_solver_warm_start(mf_solver *s, const mf_solver *prev, mf_error *err);

/* Runs the static load steps and every stage. Returns MF_OK when every step converged,
 * MF_ENOCONVERGE when one failed after every retry (s->failure says where and why; the converged
 * steps are kept), or another negative code with err filled. Every step's fields and stability
 * are computed (mf_record_complete). */
int mf_solver_run(mf_solver *s, mf_error *err);

/* mf_solver_run without the fields and stability: mf_solver_next until finished. */
int mf_solver_steps(mf_solver *s, mf_error *err);

/* Solves the next recorded step (the static load steps, then each stage's): MF_OK with
 * *finished = 0 when a step was solved and recorded, *finished = 1 when the run is complete;
 * MF_ENOCONVERGE (and *finished = 1) when the step failed after every retry, or when the run
 * is complete and its last equilibrium is unstable without analysis.allow_unstable (kind
 * "unstable_equilibrium", the steps kept); s->failure says why. The step's fields and the rest
 * of its stability are left to mf_record_complete. */
int mf_solver_next(mf_solver *s, int *finished, mf_error *err);

/* Whether the line has no equilibrium shape (README "Failures and stability", failure kind
 * "slack"): a span between two points held in x, y and z that is longer than their distance,
 * without bending stiffness and without any load on it (no weight or other distributed load, no
 * point load, no current). 1 with the reason in why, or 0. */
int mf_solver_slack(const mf_solver *s, char *why, size_t len);

/* Where the run failed: s->failure's stage, step and load factor, and its kind (kept as it is when
 * kind is NULL: a Newton message's). The reason and s->converged are the caller's. */
void mf_solver_fail_at(mf_solver *s, int stage, int step, double lf, const char *kind);

/* The converged state s->U, found on a seabed at level zb_before (component space, p.zb's), made
 * the start on the seabed now in force: its resting points moved with the bed, so that they
 * keep their penetration (a stage's seabed lowered by more than the static penetration w/k
 * otherwise leaves them hanging, their weight on a laid line with no lateral stiffness, and
 * Newton's first correction tens of lengths long; raised, it buries them). Nothing changes
 * while the bed stays put, nor under seabed friction. */
void mf_solver_follow_seabed(mf_solver *s, double zb_before);

/* Newton at a fixed load factor from the current state. iterations and residual are returned. */
int mf_solver_newton(mf_solver *s, double lf, int *iterations, double *residual, char *why,
                     size_t whylen);

/* The scaled residual norm of R (after end conditions): force rows over the load scale, slope
 * rows over load scale times spacing, constraint rows as strain times min(EA/F, 1e4). */
double mf_solver_residual_norm(const mf_solver *s, const double *R);

/* After rod.length changed from L_old: a new node set over the new length, the state carried
 * over through the old shape functions, the problem rebuilt. */
int mf_solver_remap(mf_solver *s, double L_old, mf_error *err);

/* Post-processing of the current state at arbitrary points. */
int mf_solver_fields(mf_solver *s, int n, const double *at, mf_fields *out);
void mf_fields_free(mf_fields *f);

/* The functions at s, with the support of the interval that holds s (the one to the right at a
 * node, to the left at s = L). */
int mf_eval_inside(mf_basis *b, double s, mf_eval *e);

#endif
