/* The discretized problem: the model's physics in component space (planar x-z or 3D), the basis
 * table, the unknown numbering, loads sampled at the quadrature points and point-load test
 * functions, and the end conditions. Built once per node set (src/physics/problem.c). */
#ifndef MF_PROBLEM_H
#define MF_PROBLEM_H

#include "basis/table.h"
#include "model/model.h"

/* The supports: the two ends, then each attachment (a held node away from the ends). */
#define MF_MAX_SUPPORTS (2 + MF_MAX_ATTACHMENTS)

typedef struct {
    int node;         /* 0, nnodes-1, or the node of an attachment */
    unsigned fixed;   /* held components, bits in component space */
    double target[3]; /* held position, component space */
    int clamp;
    double t[3], n[2][3]; /* clamp frame: tangent direction and its normals (d-1 of them) */
    double force[3];      /* applied end force, component space, full value */
} mf_end_bc;

typedef struct {
    const mf_model *m; /* borrowed: the model in force for this node set */
    int d;             /* 2: planar (x, z); 3: (x, y, z) */
    int axis[3];       /* model axis of each component */
    double L, EI, EA;
    mf_law law;
    mf_basis *basis;
    mf_table table;
    mf_layout lay;
    int kl, ku;         /* band of the tangent */
    double (*qload)[3]; /* [nq] distributed load at each quadrature point, full value; NULL when
                           it is uniform: qconst */
    double qconst[3];
    int npoint; /* point loads (their test functions at s_p) */
    mf_eval *point_eval;
    double (*point_force)[3];
    double *point_bed; /* [npoint] the bed length beneath each (mf_seabed_point_length; 0 at
                          the two end forces), set with point_eval */
    mf_end_bc end[MF_MAX_SUPPORTS]; /* [nsupport]: start, end, then each attachment */
    int nsupport;
    double origin[3]; /* component space: the unknowns hold positions relative to this point of
                         the model (its start's held position, else its end's or an
                         attachment's), so that their rounding does not grow with where the
                         model sits (issue 11: a spool 5e5 m from the origin); fields add it back */
    double zb;        /* the seabed's level relative to origin (component zc) */
    double load_scale;         /* the force scale of the residual norm */
    double seabed_k;           /* seabed stiffness in force: the model's, or less during a
                                  stiffness continuation (seabed.h: mf_problem_seabed_stiffness) */
    double seabed_band;        /* penetration over which the seabed's reaction is rounded */
    double friction;           /* Coulomb coefficient of the seabed */
    int drag;                  /* a current, and a segment with a drag diameter */
    double slip_eps;           /* slip at which friction is (nearly) fully mobilized: 1e-4 L */
    double (*friction_ref)[3]; /* [nq] positions of the last converged step at the quadrature
                                  points (component space), NULL while friction is off */
} mf_problem;

/* Sets up the problem of model m (borrowed until mf_problem_free) on its node set. */
int mf_problem_init(mf_problem *p, const mf_model *m, mf_error *err);

/* The same with the dimension given (2: planar unknowns): a node set rebuilt during a run keeps
 * the dimension the run started with. */
int mf_problem_init_dim(mf_problem *p, const mf_model *m, int d, mf_error *err);
void mf_problem_free(mf_problem *p);

/* Re-reads what may change without a new node set (stiffnesses, loads, point loads, end
 * conditions) from the model. */
int mf_problem_refresh(mf_problem *p, mf_error *err);

/* Whether the model is planar: every position, tangent, force and load has y = 0. */
int mf_model_is_planar(const mf_model *m);

/* Node positions of the model's discretization: evenly spaced (on a segmented line, spaced evenly
 * in each segment, every joint a node) or the given ones; their number in *count. Caller frees. */
double *mf_model_nodes(const mf_model *m, int *count);

#endif
