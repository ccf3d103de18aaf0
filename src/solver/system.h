/* A mooring system (README "Systems"): lines joined at free points and bodies. Each line keeps
 * its own solver (its band, its stepper's Newton) with its attached ends held where the points
 * and bodies are; the points' and bodies' free coordinates are the unknowns of an outer Newton
 * whose tangent is the lines' end stiffness, condensed exactly from their converged tangents
 * (docs/systems.md). At convergence that tangent is the system's stiffness. */
#ifndef MF_SYSTEM_H
#define MF_SYSTEM_H

#include "solver/solver.h"

/* One converged step of the system. */
typedef struct {
    int stage, step;
    double load_factor;     /* of the forces applied on points and bodies in stage 0 (not of
                               weights: the lines' and the points' are there from the start); 1
                               after */
    double stage_parameter; /* as a one-line step's */
    int iterations;         /* outer Newton iterations */
    int line_iterations;    /* the lines' Newton iterations within them */
    double residual;        /* the largest force imbalance on a free coordinate over the scale */
    double balance;         /* the whole system's net force over its force scale, and the
                               largest force left on a free coordinate (mf_system_balance) */
    double balance_moment;  /* its net moment about the model's reference point over the force
                               scale times the longest line, and the largest moment left on a
                               free rotation over the force scale times the body's arm */
    int stable;             /* every line stable with its ends held, and the free coordinates'
                               stiffness positive definite; -1 not known */
    double lowest;          /* the lowest eigenvalue of the free coordinates' stiffness (its
                               symmetric part), N/m or N m/rad; NAN without free coordinates */
    double *q;              /* [nq]: points' x, y, z, then bodies' six coordinates */
    double *force;          /* [nq]: the lines' total force on each point; force and moment
                               (about its origin, global axes) on each body */
    double *stiffness;      /* each point's 3x3 then each body's 6x6, row-major:
                               -d(force)/d(its coordinates) with the other free coordinates
                               re-balanced (condensed) */
    double (*end_force)[2][3]; /* [nline]: the force each line exerts where its ends are held */
    double (*end_moment)[2][3]; /* [nline]: the moment a line end clamped to a body exerts on it
                                   (global axes; zero at any other end) */
    int snap_from;             /* on the step a snap-through lands on: 1 + the 0-based index of
                                  the last stable step before the limit (0: none) */
    double snap_load_factor;   /* the limit's load factor (static stage) or stage parameter (a
                                  later stage, whose load factor is 1) */
} mf_sys_step;

/* A line's own keys in the stage in force (system_stages.c), as a stage of that line. */
typedef struct {
    mf_stage st;   /* its sets' paths relative to the line */
    double *v0;    /* their values at the stage's start */
    mf_path path;  /* the line's path through the stage */
} mf_system_line_stage;

typedef struct mf_system {
    mf_model *base; /* own copy of the system model */
    mf_model *m;    /* the model in force (a stage's copy, or base) */
    int nline;
    mf_solver **line; /* [nline] */
    int npt, nbody, nq;
    double *q;         /* [nq] the coordinates now */
    double *qref;      /* [nq] the bodies' hydrostatic reference (their given positions) */
    unsigned char *free_; /* [nq] whether each coordinate is solved for */
    int nfree;
    int *free_index;      /* [nfree] */
    double *A;            /* [nq * nq] the tangent dG/dq, row-major */
    double *G;            /* [nq] the residual: force on each coordinate */
    double (*lineK)[36];  /* [nline] each line's end stiffness, 6x6 */
    double **dUdr;        /* [nline] each line's state response to its ends' moves (6 x ndof) */
    int *pred_ok;         /* [nline] dUdr is of the line's current state */
    int *status;          /* [nline] of the last move */
    double **dU0;         /* [nline] each line's own Newton correction (system_bordered.c) */
    double *linenorm;     /* [nline] each line's scaled residual norm */
    double (*dreac)[6];   /* [nline] the change of each line's support forces with its dU0 */
    int lin_valid;        /* the lines' linearization (dUdr, dU0, lineK, endf, linenorm, dreac)
                             is that of the converged state at lin_q: the next step's first
                             iteration starts from it instead of linearizing again */
    double *lin_q;        /* [nq] */
    double lf;            /* the load factor the lines are solved at */
    int skip_bordered;    /* increments left to the damped iteration before the whole-system
                             Newton is tried again (system.c, advance) */
    int bordered_backoff; /* its failures in a row (0: it converged last) */
    char (*why)[256];     /* [nline] why a line's last move failed */
    double (*endf)[2][3]; /* [nline] each line's force on its two attachments */
    double (*endm)[2][3]; /* [nline] each line's moment on its two attachments: an end clamped to
                             a body (system_clamp.c), else zero */
    struct mf_line_clamp **clamp; /* [nline] a line's ends clamped to a body: their directions,
                                     moments and the linearization's rotation part; NULL for a
                                     line with none */
    double *applied;      /* [nq] the forces applied on each coordinate at full load: a point's
                             force, a body's force and moment (raised by the load steps) */
    double *weight;       /* [nq] a point's weight in water, (rho V - m) g along z: there from
                             the start, as the lines' own weight */
    double *scale;        /* [nq] each coordinate's force scale of the residual norm */
    double *qsave, *qstep; /* [nq] before a trial move; at the last converged step */
    double **Uback, **Ustep; /* [nline] each line's state before a trial move; at the last
                                converged step */
    mf_model *stage_start;   /* the model in force when the stage began (NULL in stage 0) */
    mf_system_line_stage *lstage; /* [nline] in a stage, NULL before */
    double *work;         /* scratch */
    int *ipiv;
    int nstep, cstep;
    mf_sys_step *steps;
    int converged;
    mf_failure failure;
    double fail_parameter; /* the stage parameter of the last converged state when a load or
                              stage step failed (its load factor is failure.load_factor) */
    mf_progress_fn progress;
    void *progress_ctx;
    int total_iterations;
    int damped_steps; /* the increments the damped iteration took (the whole-system Newton did not
                         converge, or was skipped after it failed in the stage) */
    struct mf_system_chord *chord; /* the lines' last linearization kept for the simplified
                                      corrections, and the predictor's (system_bordered.c) */
    mf_adapt_report adapt; /* system_adapt.c's, when it made the lines' node sets (passes 0:
                              no line has a tolerance) */
    int adapt_cold;        /* system_adapt.c: every pass from the initial guess (the warm
                              start off: tests, benchmarks) */
    int adapt_work[3];     /* system_adapt.c, over every pass: the outer Newton iterations, the
                              lines' own, and the passes started from the pass before */
    double *q_estimate;    /* [nstep * nq] or NULL: each recorded step's estimated error of
                              every coordinate (system_estimate.c; 0 on held ones, NAN where
                              none), made for the kept pass of the adaptive passes */
} mf_system;

/* A system solver for model m (nline > 0; copied): each line solved at the given positions of
 * the points and bodies. NULL with err filled when a line cannot be solved there, or the model
 * asks for what systems do not do yet. */
mf_system *mf_system_alloc(const mf_model *m, mf_error *err);
void mf_system_free(mf_system *y);

/* The static load steps (the forces on points and bodies raised in analysis.steps steps, the
 * lines' own loads applied from the start), then every stage. MF_OK, MF_ENOCONVERGE (y->failure
 * says where and why; the converged steps kept), or another negative code with err filled. */
int mf_system_run(mf_system *y, mf_error *err);

/* mf_system_run, and with discretization.tolerance (the system's, copied into each line without
 * a discretization of its own, or a line's own) the adaptive passes (system_adapt.c): while a
 * line's error estimate misses its tolerance at a recorded step, that line gets a new node set
 * (adapt.c's placement) and the whole system is solved again. *yp is replaced by the system of
 * the kept pass (the smallest worst estimate; the others freed), its adapt report and each
 * adapted line's filled (met = 0 with a note when a cap was reached, a line's estimate stalled
 * or a finer pass failed). The return code is the kept solve's, as mf_system_run's. */
int mf_system_adapt_run(mf_system **yp, mf_error *err);

/* Line l of system model m on the nodes at[0 .. n-1] (taken) from now on, its own
 * discretization without a tolerance (system_adapt.c). */
void mf_system_line_nodes(mf_model *m, int l, double *at, int n);

/* The error estimate of y's points' and bodies' coordinates at each recorded step of its static
 * stage into y->q_estimate (system_estimate.c; docs/accuracy.md "Adaptive nodes of a system"):
 * the lines' end-force errors through the inverse of the system's stiffness, each line's read
 * with its ends held where the step put them, on the estimate's coarse level of its nodes and on
 * the level below that (mf_estimate_level_nodes), by Richardson's extrapolation with the order
 * its three solutions show. 0 on held coordinates; NAN where a line has no honest estimate, in
 * a later stage, or with a line under seabed friction. MF_OK or MF_ENOMEM. */
int mf_system_estimate(mf_system *y, mf_error *err);

/* A line's two supports at its state (supports.c): the tangent at load factor lf assembled, the
 * held components' rows kept, the end conditions applied and the band factored. Then:
 * - K = d(force of support i on the rod)/d(position of support j), 6x6 row-major, i, j the
 *   start's then the end's x, y, z (zero for components not held): at an equilibrium, minus the
 *   supports' stiffness, -d(force of the rod on support i)/d(position j). One band solve per
 *   held component (static condensation).
 * - with dU: the state's response to a unit move of each held component j, dU + j n (n
 *   unknowns), the predictor of a move.
 * - with dU0: the line's own Newton correction -J^-1 R at the state, and the change it makes in
 *   the supports' forces (dreaction): a Newton iteration of the whole system is these and the
 *   border's correction (system_bordered.c).
 * The workspace's residual, reactions and norm are those at the state. */
typedef struct {
    double K[36];
    double reaction[6];  /* the supports' force on the rod at the state, model axes */
    double dreaction[6]; /* its change with dU0 */
    double norm;         /* the line's scaled residual norm at the state */
    double *dU;          /* [6 n] or NULL */
    double *dU0;         /* [n] or NULL */
    double *rows;        /* [6 n] or NULL: the held components' rows of the tangent before the
                            end conditions (zero rows for the others): the supports' forces'
                            change is rows times a change of the state */
} mf_end_linearization;

int mf_solver_linearize_ends(mf_solver *s, double lf, mf_end_linearization *out, mf_error *err);

/* Where line end e (0 start, 1 end) of line l is held now, model axes. */
void mf_system_end_position(const mf_system *y, int l, int e, double r[3]);
/* The same with the points and bodies at coordinates q. */
void mf_system_end_position_at(const mf_system *y, const double *q, int l, int e, double r[3]);

#endif
