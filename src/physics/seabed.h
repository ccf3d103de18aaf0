/* The seabed (docs/formulation.md §2.1 and the seabed model of docs/): the penalty reaction with
 * its kink rounded, the stiffness continuation's rounding band, regularized Coulomb friction and
 * its history (the friction reference), the resting penetration of a laid line and the detection
 * of touchdown points along a computed line. */
#ifndef MF_SEABED_H
#define MF_SEABED_H

#include "physics/problem.h"

/* The seabed's normal reaction per unit length at level z, relative to p->origin as the unknowns
 * are (0 above the seabed), and its
 * stiffness -d(reaction)/dz into *contact: the penalty k pen with its kink rounded (C1), k the
 * stiffness in force (p->seabed_k). */
double mf_seabed_reaction(const mf_problem *p, double z, double *contact);

/* The bed's reaction on point load i (i < m->npoint) of state U (+ lo, NULL: none): a point
 * load that presses the line into the bed (a clump resting on it) is held up at its own s, not
 * only at the quadrature points, between which its node would otherwise poke through the bed
 * (docs/validation-segments.md §8). The penalty of mf_seabed_reaction over the bed length
 * beneath the point (p->point_bed[i], from mf_seabed_point_length when the problem is built). Returns the upward force (0 when the load does not
 * press down or the point is above the bed) and its stiffness -d(force)/dz into *contact. */
double mf_seabed_point_reaction(const mf_problem *p, int i, const double *U, const double *lo,
                                double *contact);

/* The bed length beneath a point load at s: a quarter of the local node spacing h (about an end
 * weight of a Lobatto rule on the interval). It vanishes with h, and its stiffness k h / 4 stays
 * far above the line's own resistance to a spike at the point, tension over a fraction of h: the
 * clump of docs/validation-segments.md §8 sinks 5e-5 m instead of 0.155 m. */
double mf_seabed_point_length(const mf_problem *p, double s);

/* Regularized Coulomb friction at quadrature point iq, position r (component space), against
 * the slip since the friction reference: adds the force per length to q[] and its derivative
 * d(force)/dr into dfric (rows and columns 0..d-1; the last column through the normal reaction
 * `normal` and its stiffness `contact`). Returns 1 when friction acts, 0 (q, dfric untouched)
 * when it is off or has no reference yet. */
int mf_seabed_friction(const mf_problem *p, int iq, const double r[3], double normal,
                       double contact, double q[3], double dfric[3][3]);

/* Sets the seabed stiffness in force (k > 0) and the rounding band that goes with it; a
 * continuation raises k step by step to the model's (mf_problem_refresh restores it). */
void mf_problem_seabed_stiffness(mf_problem *p, double k);

/* Friction's reference: the positions of state U at the quadrature points (the slip of the next
 * step is measured from them). Returns MF_OK or MF_ENOMEM. */
int mf_problem_friction_reference(mf_problem *p, const double *U);

/* The penetration w/k at which a laid line rests on the model's seabed (0 without one). */
double mf_seabed_resting_penetration(const mf_model *m);

/* Which stretches of a line count as in contact, and which lift-offs are real. */
typedef struct {
    double level;          /* the seabed's z */
    double resting;        /* a point within this above the level is in contact: the laid
                              line's penetration w/k (mf_seabed_resting_penetration) */
    double gap;            /* lift-offs shorter than this (arc length) are ignored; 0: none */
    const mf_basis *nodes; /* when not NULL the shortest lift-off counted is instead the node
                              spacing where it starts (the rounding-level ripples of a laid line
                              near its touchdown are not lift-offs) */
    /* With tension (the points' T) and weight (the line's weight per length, > 0), a point is
     * in contact also within w h^2 / (8 T) of the resting level, h the node spacing (nodes) or
     * gap: the sag of a hanging span one spacing long, the least rise the interpolant resolves
     * (below it lie the discretization's ripples around a laid catenary's touchdown: a weighted
     * cable cannot span between two contacts on a flat seabed). The touchdown is then placed
     * back from where the line leaves that band along the cable's parabola, of curvature w / T. */
    const double *tension;
    double weight;
    const mf_model *model; /* when not NULL, a lift-off the line cannot make is not one
                              (mf_seabed_touchdowns) */
    const double *node_s;  /* when not NULL (nnode of them), the node set whose spacing counts,
                              instead of `nodes`: a recorded step's own, read after a stage
                              changed the length */
    int nnode;
} mf_touchdown_rule;

/* The rule a solved line's touchdowns are read by: m's seabed level, the weight and the resting
 * penetration times the load factor lf the line was solved at (a static step below full load
 * carries that share of them), the line's tension at the points, and the spacing of the nodes
 * node_s[0 .. nnode-1] it was solved on (a recorded step's own, whatever node set came after). */
mf_touchdown_rule mf_touchdown_rule_of(const mf_model *m, double lf, const double *tension,
                                       const double *node_s, int nnode);

/* Where the line through the points (s[i], z[i]), i < n, in order of s, comes into or out of
 * contact (linear between points): up to max arc lengths into td; returns the count. */
int mf_seabed_touchdowns(const mf_touchdown_rule *rule, int n, const double *s, const double *z,
                         double *td, int max);

#endif
