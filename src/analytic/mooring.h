/* Closed-form reference for a mooring system of elastic catenary lines (EI = 0, hooke law): one
 * line's fairlead and anchor forces with their exact 3x3 stiffness, and a rigid body's equilibrium
 * on such lines with its exact 6x6 stiffness (docs/validation-systems.md). It uses no solver code:
 * only the span equations of docs/formulation.md §13.2-13.3 (catenary.c gives the start). */
#ifndef MF_ANALYTIC_MOORING_H
#define MF_ANALYTIC_MOORING_H

#include "model/model.h"

/* One line from an anchor A to a fairlead F: unstretched length L, submerged weight w per unit
 * unstretched length (along -z), axial stiffness EA (finite), hooke law. With seabed != 0 a flat
 * frictionless seabed at the anchor's height carries the part of the line that reaches it (the
 * fairlead must then be above the anchor). */
typedef struct {
    double L, w, EA;
    int seabed;
} mf_ref_line;

enum {
    MF_REF_SUSPENDED = 0, /* the whole line hangs: Va = V - w L */
    MF_REF_TOUCHDOWN,     /* LB > 0 of it lies on the seabed, tangent to it at the touchdown */
    MF_REF_SLACK          /* H = 0: it hangs vertically from the fairlead, the rest lies slack */
};

/* A line's state. The line lies in the vertical plane through A and F; e_h is the horizontal unit
 * vector from A towards F, e_z = (0, 0, 1). The internal force of the line (tension along its
 * tangent, from A to F) is H e_h + V e_z at the fairlead and H e_h + Va e_z at the anchor. */
typedef struct {
    double X, Z;   /* spans: X = |(F - A) horizontal| > 0, Z = F_z - A_z */
    double e_h[3]; /* horizontal unit vector from A towards F */
    double H;      /* horizontal tension, >= 0, the same all along the line */
    double V;      /* vertical tension component at the fairlead (> 0 when the line rises to it) */
    double Va;     /* vertical component at the anchor (0 when part of the line lies) */
    double LB;     /* unstretched length lying on the seabed (0 when suspended) */
    int regime;    /* MF_REF_* */
    double fairlead[3]; /* force the line exerts on the fairlead: -(H e_h + V e_z) */
    double anchor[3];   /* force the line exerts on the anchor: H e_h + Va e_z */
    double seabed_z; /* vertical force of the seabed on the line: w LB (slack: w (L - hanging)) */
    double tension_fairlead, tension_anchor; /* hypot(H, V), hypot(H, Va) */
    /* d(X, Z)/d(H, V): the flexibility of the span equations, symmetric positive definite
     * (zero except flex[1][1] in the slack regime, where only Z depends on V) */
    double flex[2][2];
    /* K = -d fairlead / d F (N/m), the anchor held; symmetric. In plane it is the inverse of flex,
     * out of plane H / X (the horizontal force turns with e_h). Moving the anchor by dA changes
     * the fairlead force by +K dA. */
    double K[3][3];
} mf_ref_line_state;

/* The state of `line` between `anchor` and `fairlead` (global positions). MF_OK; MF_EINPUT for
 * invalid properties, X = 0 (a vertical chord: e_h is undefined), or, with a seabed, a fairlead
 * not above the anchor; MF_ENOCONVERGE when the span equations have no solution found (a taut
 * chord too long for any tension). The span equations are solved to rounding (Newton on (H, V)
 * from catenary.c's solution). */
int mf_ref_line_force(const mf_ref_line *line, const double anchor[3], const double fairlead[3],
                      mf_ref_line_state *out);

/* A rigid body on lines. Pose q = (x, y, z, roll, pitch, yaw): the body origin at (x, y, z), the
 * rotation R = Rz(yaw) Ry(pitch) Rx(roll) (mf_body_rotation), angles in rad, taken as Euler
 * angles: every derivative "d/d roll" is the partial derivative with respect to the angle itself
 * at fixed others (not a small rotation about a global or body axis). Line i runs from the fixed
 * anchor[i] (global) to the fairlead at offset[i] in body axes, at x + R offset[i]. */
#define MF_REF_MAX_LINES 16

typedef struct {
    int nline; /* 1 .. MF_REF_MAX_LINES */
    mf_ref_line line[MF_REF_MAX_LINES];
    double anchor[MF_REF_MAX_LINES][3];
    double offset[MF_REF_MAX_LINES][3];
    /* applied force (3) and moment about the body origin (3), global axes, dead: it neither turns
     * with the body nor moves with it, so it adds nothing to the stiffness */
    double force[6];
    unsigned fixed; /* held DOFs: MF_DOF_X .. MF_DOF_YAW bits (1, 2, 4, 8, 16, 32) */
} mf_ref_body;

typedef struct {
    double q[6];     /* the pose */
    double force[6]; /* the lines' total force (N) and moment about the body origin (N m),
                        global axes: sum f_i and sum (R o_i) x f_i, f_i the fairlead forces */
    /* K = -d force / d q, full 6x6 whatever is held: rows Fx Fy Fz Mx My Mz, columns x y z roll
     * pitch yaw; units N/m, N/rad (rows of force, angle columns), N m/m, N m/rad. With
     * a_i = R o_i and r_ik = (dR/dq_k) o_i:
     *   K[F][x_j] = sum K_i e_j,          K[F][angle k] = sum K_i r_ik,
     *   K[M][x_j] = sum a_i x (K_i e_j),  K[M][angle k] = sum (a_i x K_i r_ik - r_ik x f_i).
     * Not symmetric in general (Euler angles, a loaded body). */
    double K[6][6];
    mf_ref_line_state line[MF_REF_MAX_LINES];
    int iterations;  /* Newton iterations of mf_ref_body_equilibrium (0 for mf_ref_body_force) */
    double residual; /* max over the free DOFs of |force + applied| / its scale (below) */
} mf_ref_body_state;

/* The lines' force and stiffness at pose q (no solve). MF_OK or a line's status. */
int mf_ref_body_force(const mf_ref_body *b, const double q[6], mf_ref_body_state *out);

/* The pose with the free DOFs solved so that force + b->force vanishes on them, from q0 (whose
 * held DOFs are kept): Newton with the exact K, steps limited to 10 % of the shortest line's span
 * and 0.1 rad and halved while the residual grows. Converged when every free component is below
 * 1e-12 of its scale: sum |f_i| + |applied force| for force rows, sum |a_i| |f_i| + |applied
 * moment| for moment rows. MF_OK; MF_EINPUT (bad arguments); MF_ENOCONVERGE (100 iterations, a
 * singular free block of K, or a line with no solution on the way). */
int mf_ref_body_equilibrium(const mf_ref_body *b, const double q0[6], mf_ref_body_state *out);

#endif
