/* Private to the system solver (system.c, system_newton.c): the outer Newton and the moves of
 * the lines it makes. */
#ifndef MF_SYSTEM_IMPL_H
#define MF_SYSTEM_IMPL_H

#include "solver/system.h"

#include <stddef.h>

/* Moves the points and bodies to q_new (y->q may be it) and re-balances every line there:
 * MF_OK, or MF_ENOCONVERGE with *failed_line, why, and every line and y->q back as they were. */
int mf_system_lines_move(mf_system *y, const double *q_new, int *iterations, char *why,
                         size_t whylen, int *failed_line);

/* Holds every line's ends where y->q puts them, without solving (after a restore). */
void mf_system_hold_lines(mf_system *y);

/* Puts stage `stage` in force at tau (stage 0: nothing moves; the load factor is Newton's):
 * the model in force, the held coordinates and the applied forces from it. */
int mf_system_apply(mf_system *y, int stage, double tau, mf_error *err);

/* Refuses a stage key that is neither a point's or a body's nor a numeric key of a line
 * (lines.N.KEY). MF_OK or MF_EINPUT with the reason. */
int mf_system_check_stages(const mf_model *m, mf_error *err);
void mf_system_stages_free(mf_system *y);

/* Begins stage g (1-based): the model in force now is where its keys move from. */
int mf_system_begin_stage(mf_system *y, int g, mf_error *err);

/* The outer Newton at load factor lf from the current state: MF_OK, MF_ENOCONVERGE (why and
 * *kind filled; the state is left wherever it got: the caller restores), or another code. */
int mf_system_newton(mf_system *y, double lf, int *iterations, int *line_iterations,
                     double *residual, char *why, size_t whylen, const char **kind);

/* At a converged state: the lines' force on each coordinate (force), each point's 3x3 and each
 * body's 6x6 condensed stiffness (stiffness), the lowest eigenvalue of the free coordinates'
 * stiffness and whether it is positive definite (1, 0; -1 not known). */
int mf_system_stiffness(mf_system *y, double *force, double *stiffness, double *lowest,
                        int *stable);

/* Arc length's constraint on a corrector (system_arc.c): the hyperplane n . (q - q_p) +
 * n_lf (lf - lf_p) = 0 through the predicted point, n the scaled tangent; lf is an unknown. */
typedef struct {
    const double *q_p; /* [nq] */
    const double *n;   /* [nq], zero on held coordinates */
    double lf_p, n_lf;
    double lf; /* in: the predictor's; out: the corrected load factor */
    const double *dh; /* [nq] or NULL: the held coordinates' motion per unit of lf (a stage of
                         positions; zero on free coordinates), moved with lf's corrections */
    double dlf;       /* out: the last iteration's correction of lf */
} mf_system_arc;

/* One Newton of the whole system at load factor lf (system_bordered.c): every line's unknowns
 * and the free coordinates together, undamped; MF_ENOCONVERGE when it does not converge
 * quadratically (the caller then restores and takes the damped mf_system_newton). With arc,
 * the load factor is an unknown too, held to arc's hyperplane (lf is then unused). */
int mf_system_bordered(mf_system *y, double lf, mf_system_arc *arc, int *iterations,
                       double *residual, char *why, size_t whylen, const char **kind);
void mf_system_chord_free(mf_system *y); /* what mf_system_bordered keeps between calls */

/* The static stage by arc length in the load factor of the forces on the points and bodies
 * (analysis.control: arc_length; system_arc.c), each converged point a step, the last at lf 1:
 * from the start (lf_start 0: the first step by load control), or from the converged state at
 * lf_start after the steps recorded so far. */
int mf_system_arc_static(mf_system *y, double lf_start, mf_error *err);

/* Whether stage g (1-based, begun) changes nothing but the forces and positions of points and
 * bodies (points.NAME.force, .position; bodies.NAME.force, .position) and its lines' own keys
 * where each such line's arc length could follow them (mf_arc_possible): a stage arc length can
 * follow, in its stage parameter (system_arc.c). */
int mf_system_stage_arc_ok(const mf_system *y, int g);

/* Stage g of loads and positions by arc length in its stage parameter from its start (begun:
 * the stage's model in force at the end, each converged point a step, the last at parameter
 * 1). */
int mf_system_arc_stage(mf_system *y, int g, mf_error *err);

/* Under analysis.control auto, after a stage's load control failed (y->failure set, the state
 * the last converged one, at y->fail_parameter): when the least stiffness of the free
 * coordinates there fell below a tenth of the largest along the path, a limit point is ahead and
 * the rest of the stage is followed by arc length from that state (the failure cleared; a
 * snap-through marked on the step it lands on), in the static stage or a later stage of loads
 * and positions; a later stage of anything else keeps the failure, kind limit_point, its reason
 * saying why.
 * MF_OK, or MF_ENOCONVERGE with the failure (load control's when arc length was not tried), or
 * another code. */
int mf_system_arc_resume(mf_system *y, mf_error *err);

/* Line l balanced where it is attached by the one-line stepper, as a line's start is
 * (system_start.c: in its vertical plane first when it lies in one, then in 3D). */
int mf_system_start_line(mf_system *y, int l, mf_error *err);
/* Line l balanced with its ends held at `to` by a start of its own (the one-line stepper on a
 * copy of its model, its state taken over and confirmed by Newton): where a move cannot be
 * followed even in small parts (a laid line on a stiff seabed whose touchdown runs over several
 * nodes). The line's record is kept. MF_OK, else MF_ENOCONVERGE with s->U changed. */
int mf_system_restart_line(mf_system *y, int l, double to[2][3]);

/* After the static stage's first step failed from a start where a line attached to a free point
 * or body is longer than its way down to the seabed, along it and up (its laid part in
 * compression, no equilibrium near it to follow; system_stages.c): those lines' seabed made soft
 * (a penetration under their weight as deep as they are long), the system balanced at load
 * factor lf, the stiffness raised tenfold a stage back to the model's, each balanced. MF_OK with
 * the system balanced on the model's seabed, else MF_ENOCONVERGE with the state back at the
 * last converged step (nothing to soften: no such line). */
int mf_system_seabed_start(mf_system *y, double lf);

/* After load control failed in the static stage (y->failure at step k; system_start.c): the full
 * load balanced directly from the last converged state, then the load factors j / n from n - 1
 * down (above the last recorded load), each from the one above, while they converge; recorded
 * as steps k, k + 1, ... in rising load, the last at load factor 1, which ends the stage.
 * Raising the forces from zero may pass through no equilibrium near the start (a bridle's ship
 * at a tenth of its force is pulled onto the anchor; a smaller increment only moves the target
 * further away) where the full load has one near it. MF_OK (the failure cleared),
 * MF_ENOCONVERGE (the failure kept, what to do added to its reason), or another code. */
int mf_system_full_load(mf_system *y, mf_error *err);
/* The same from the start, tried while the first load step's increment is cut back
 * (FIRST_CUT, system.c): MF_OK with the static stage recorded, MF_ENOCONVERGE with the state
 * and y->failure as they were (the cut-backs go on), or another code. */
int mf_system_full_load_first(mf_system *y, mf_error *err);

/* The record and the stepper's pieces the arc-length stepper shares (system.c). */
int mf_system_record(mf_system *y, int stage, int step, double lf, double tau, int its,
                     int line_its, double resid);
void mf_system_restore_step(mf_system *y); /* back to the last converged step */
/* One load step from the converged state at (lf0, tau0) to (lf1, tau1), recorded as step `step`:
 * the whole system's Newton, else the damped iteration, the increment halved on failure. */
int mf_system_advance(mf_system *y, int stage, int step, double lf0, double lf1, double tau0,
                      double tau1, mf_error *err);
void mf_system_fail(mf_system *y, int stage, int step, double lf, const char *kind,
                    const char *why);
/* After a step's whole-system Newton (rc) or its skip (skipped): load control's backoff, the
 * steps that go to the damped iteration directly after it failed in a row (system.c). */
void mf_system_backoff(mf_system *y, int skipped, int rc);

/* The pieces both iterations share (system_newton.c; the scales system_balance.c's): G, the force
 * on every coordinate (with the applied and hydrostatic forces when all); A = dG/dq (row-major);
 * the residual's scales;
 * the scaled norm of G on the free coordinates; A_ff x = b on them (b overwritten). */
void mf_system_residual(mf_system *y, double lf, int all, double *G);
void mf_system_tangent(mf_system *y, int all, double *A);
void mf_system_set_scales(mf_system *y, double lf);
double mf_system_free_norm(const mf_system *y, const double *G);

/* The whole system's balance at its state (system_balance.c; docs/systems.md, *Balance*): every
 * external force on it summed (each line's loads, the reactions of what holds its ends in space
 * and of the held coordinates, the forces applied on the points and bodies, the points' weight in
 * water, the bodies' hydrostatic force), over the system's force scale, and the force left on each free
 * coordinate; the same of moments about the mean of the lines' ends over the force scale times
 * the longest line (a free rotation's over the force scale times the body's arm). The lines are
 * at their current states with y->endf theirs. MF_OK, or MF_RETRY (non-finite). */
int mf_system_balance(mf_system *y, double lf, double *force, double *moment);
/* The rounding floor of the force on a coordinate over the system's force scale: the force an
 * ulp of the largest coordinate makes through the lines' end stiffness, 16 times (far from the
 * origin under no force it is above 1e-9; the convergence test takes it where larger). */
double mf_system_rounding(const mf_system *y, double lf);
/* The bound on both: 1e-9, or the system's rounding floor or the lines' own
 * (mf_newton_balance_tolerance, over the system's force scale) where larger. */
double mf_system_balance_bound(const mf_system *y, double lf);
/* Whether the state balances within the bound (the moments only where bodies are): 1, 0, or -1
 * (non-finite); *force and *moment (either may be NULL) the balance. */
int mf_system_balanced(mf_system *y, double lf, double *force, double *moment);
/* A converged residual whose state does not balance: MF_SYSTEM_BALANCE_EXTRA more iterations,
 * then this failure (kind precision_floor, why saying by how much). MF_ENOCONVERGE. */
#define MF_SYSTEM_BALANCE_EXTRA 3
int mf_system_unbalanced(mf_system *y, double lf, double norm, double fb, double mb, char *why,
                         size_t whylen, const char **kind);
int mf_system_solve_free(mf_system *y, const double *A, double *b);

/* Line ends clamped to a body (system_clamp.c; docs/systems.md, "Clamped ends"). The line's
 * `tangent` is in the body's axes; its solver holds the end's tangent along R(body) tangent, and
 * the clamp's moment on the rod M = r' x Q (Q the slope rows of the residual before the end
 * conditions) acts on the body as -M (y->endm). */
int mf_system_end_clamped(const mf_system *y, int l, int e);
/* lm (line l of system model m, copied for its solver): its clamped ends' tangents in model
 * axes at the bodies' given positions. */
void mf_system_clamp_model(const mf_model *m, int l, mf_model *lm);
int mf_system_clamp_alloc(mf_system *y); /* after the lines: MF_OK or MF_ENOMEM */
void mf_system_clamp_free(mf_system *y);
/* The clamp directions of line l's ends (model axes; zero where not clamped): at coordinates q,
 * or as its solver holds them now. */
void mf_system_clamp_dirs_at(const mf_system *y, const double *q, int l, double t[2][3]);
void mf_system_clamp_dirs_now(const mf_system *y, int l, double t[2][3]);
/* Holds line l's clamped ends along t (its end conditions' frames and its model's tangents). */
void mf_system_clamp_hold(mf_system *y, int l, double t[2][3]);
/* The rotation vector from unit t0 to unit t1 (across both), and t0 turned a fraction f of it. */
void mf_system_clamp_turn(const double t0[3], const double t1[3], double phi[3]);
void mf_system_clamp_slerp(const double t0[3], const double t1[3], double f, double out[3]);
/* U += the linear response of line l to its clamps turning from t0 to t1 (when known). */
void mf_system_clamp_predict(const mf_system *y, int l, double t0[2][3], double t1[2][3],
                             double *U);
/* At line l's state: its clamps' moments (y->endm) from its residual; and with the LU that
 * mf_solver_linearize_ends left in its workspace, its 12 x 12 end stiffness (K6 the forces'
 * part, dU the positions' responses), its responses to the clamps' rotations and, with dU0, the
 * moments' change with its own correction. MF_OK (nothing to do for a line without a clamp to a
 * body), MF_ENOCONVERGE, MF_ENOMEM. */
int mf_system_clamp_moments(mf_system *y, int l, double lf);
int mf_system_clamp_linearize(mf_system *y, int l, double lf, const double K6[36],
                              const double *dU, const double *dU0);
/* Line l's 12 x 12 d(support forces, moments)/d(end positions, clamp rotations): the clamp's, or
 * its 6 x 6 lineK with zeros. */
void mf_system_line_K12(const mf_system *y, int l, double K[144]);
void mf_system_clamp_dmoment(const mf_system *y, int l, double dm[6]);

#endif
