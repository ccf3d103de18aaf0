/* The record of converged steps: what the stepper keeps of each (reactions, iterations, the
 * state), and what is computed from it only when read (the stability check, the fields at the
 * nodes and samples). io/ reads a run through these const accessors only. */
#ifndef MF_RECORD_H
#define MF_RECORD_H

#include "solver/solver.h"
#include "physics/hessian.h"

/* What a run is, for the writers. */
typedef struct {
    const mf_model *model;     /* the model in force at the last step */
    int nstep;                 /* converged steps */
    int nodes, equations, dimension;
    int newton_iterations;
    int converged;             /* every step converged */
    const mf_failure *failure; /* where and why it stopped; NULL when converged */
    const mf_problem *problem; /* the problem in force: its node set and seabed law */
} mf_run_view;

void mf_record_view(const mf_solver *s, mf_run_view *v);

/* Converged step k (0 .. nstep - 1), NULL out of range. Its stable, margin, nodes and samples
 * are those of mf_record_complete. */
const mf_step *mf_record_at(const mf_solver *s, int k);

/* Records the converged state s->U as step (stage, step) at load factor lf and stage parameter
 * tau, with the reactions of the Newton workspace's last evaluation (which is at s->U). MF_OK or
 * MF_ENOMEM. */
int mf_record_add(mf_solver *s, int stage, int step, double lf, double tau, int iterations,
                  int cutbacks, double residual);

/* Computes what the recorded steps leave to be read (stability, fields at the nodes and the
 * samples) on the problem in force: the stepper calls it before it changes the problem, the API
 * before it reads or writes a step. MF_OK or MF_ENOMEM / MF_EINTERNAL. */
int mf_record_complete(mf_solver *s);

/* The parts of a step left to be computed (mf_step.pending). */
enum {
    MF_RECORD_STABILITY = 1u,
    MF_RECORD_NODES = 2u,
    MF_RECORD_SAMPLES = 4u,
    MF_RECORD_ESTIMATE = 8u, /* error_estimate (solver/estimate.h; needs the nodes) */
    MF_RECORD_ALL = 15u
};

/* The same for step k's parts `what` only (a caller that reads its nodes need not pay for its
 * samples): on the problem in force, like every pending step. */
int mf_record_complete_step(mf_solver *s, int k, unsigned what);

/* A sufficient condition of stability: λ > 0 at every quadrature point of p's table (each term
 * of the second variation is then non-negative, and the supports hold the rigid translations
 * where it vanishes). 1 or 0. */
int mf_record_taut(const mf_problem *p, const double *U);

/* Stores a full stability check of step k's state made on the problem in force (the stepper's
 * own, at its acceptance) so that it is not made again. */
void mf_record_set_stability(mf_solver *s, int k, const mf_stability *st);

/* Whether step k's equilibrium is stable (1), unstable (0) or not known (-1), decided on the
 * problem in force: by a sufficient condition when the rod is in tension everywhere (the lowest
 * eigenvalue is then left to be computed when read), else by the full check. */
int mf_record_stable(mf_solver *s, int k);

/* The fields of state U of problem p at at[0..n-1] as a step reports them (the tension
 * recovered at load factor lf with the supports' reactions, model axes). MF_OK or an error. */
int mf_record_fields(const mf_problem *p, const double *U, double lf, const double (*reaction)[3],
                     int n, const double *at, mf_fields *f);

/* Forgets the steps, keeping their memory for the next run (mf_solver_reset). */
void mf_record_clear(mf_solver *s);

/* Frees the steps and everything in them. */
void mf_record_free(mf_solver *s);

#endif
