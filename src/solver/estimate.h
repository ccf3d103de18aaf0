/* The error estimate of a recorded step (docs/accuracy.md, "Error estimate"): Richardson's, from
 * the same model solved again on two coarser node sets (1.5 times coarser, twice), warm-started
 * from the step's solution. */
#ifndef MF_ESTIMATE_H
#define MF_ESTIMATE_H

#include "solver/solver.h"

/* The estimated relative errors of step st's position (over the line's length), tension (over
 * the largest |T| at the nodes) and reactions (over the largest reaction component) into
 * est[0..2]; NAN where no honest estimate exists (a coarse solve failed, too few nodes, seabed
 * friction in a stage that changes the length, differences at rounding level). Under friction
 * st is one of s's steps (its slip is from the step before). On the problem in force; st's node
 * fields are computed (fine). MF_OK, or MF_ENOMEM. */
int mf_estimate_step(mf_solver *s, const mf_step *st, double est[3]);
/* (On an adaptive pass, s->estimate_preview > 0, a step whose touchdown layer is unresolved gets
 * mf_estimate_preview's instead; either sets st->previewed when st is one of s's steps.) */

/* A cheaper estimate, for an adaptive pass already known not to meet its tolerance (its
 * touchdowns unresolved, adapt.c): mf_estimate_step without the layered level where a contact
 * layer is unresolved (the dearest part: on a stiff seabed its levels go through the stiffness
 * continuation), the plain coarse levels at order 1 there; or, where the parts that need no
 * coarse level (a resting end's first integral, friction's tension next to a kink) already
 * pass `above` (> 0; 0: never), those parts alone in its place. Not an honest estimate where a
 * layer is unresolved, nor a bound: what the pass's next nodes are spaced by (docs/accuracy.md
 * "Adaptive nodes"). MF_OK, or MF_ENOMEM. */
int mf_estimate_preview(mf_solver *s, const mf_step *st, double above, double est[3]);

/* A cable's kinks inside its segments: the point loads and attachments where EI = 0, whose
 * slope the trial field does not split (a joint's it does, docs/formulation.md "Segments"), so
 * that the error next to one falls only as the spacing there (order 1; measured: the
 * reactions' error 4.8e-4 times that spacing on a 20 kN clump). Their s into at[0 .. max-1]
 * (at may be NULL with max 0); their count. */
int mf_estimate_kinks(const mf_model *m, double *at, int max);

/* The state U of problem p carried over from state Uf of problem pf, the same line on other
 * nodes: positions (relative to each one's origin) and slopes at p's nodes, a split joint's
 * right slope as its left, λ at p's scalar points, all read from pf's trial field. The coarse
 * levels' warm start, and the adaptive passes' (adapt.c). MF_OK or MF_ENOMEM. */
int mf_estimate_carry(const mf_problem *pf, const double *Uf, const mf_problem *p, double *U);

/* The node set of the coarse level below one of n nodes at s[0 .. n-1] on line model m, as the
 * estimate's (LEVEL_RATIO times coarser in each gap between m's joints, attachments and point
 * loads, a graded set keeping its grading) into *at (the caller frees): its count, 0 when it
 * would have fewer than 4 nodes, -1 out of memory. The system's estimate of its points' and
 * bodies' positions solves the whole system on such levels (system_estimate.c). */
int mf_estimate_level_nodes(const mf_model *m, int n, const double *s, double **at);
/* Richardson's estimate of the finest of three solutions' error from d1 = |u_h - u_H1| and
 * d2 = |u_H1 - u_H2| (NAN: none; order 1 then), the node counts' ratios H1 / h = r1 and
 * H2 / H1 = r2: the order the three show, within [1, 7], order 1 where d2 <= d1; NAN where
 * d1 <= floor. */
double mf_estimate_richardson(double d1, double d2, double r1, double r2, double floor);

/* The width of the layer at a line's contact transition: a cable's sqrt(T / k) (its tangent
 * turns onto the bed over that length), a rod's shorter of its bending length sqrt(EI / T) and
 * the beam-on-foundation length (EI / k)^(1/4). */
double mf_estimate_contact_layer(double EI, double T, double k);

/* An end resting on the seabed (below, mf_estimate_resting). */
typedef struct mf_resting mf_resting;

/* Layers step st's nodes (solved on problem pf, its node fields computed) do not resolve
 * (estimate_layers.c): whether a clamp's bending layer sqrt(EI / T) is narrower than half the
 * spacing there; and the contact transitions so (each touchdown, each resting end rest[0 ..
 * nrest-1]), their places into c, layers into l, node spacings into h (at most max), their count,
 * a rod's (EI > 0) touchdown setting *stiff instead (order 1). */
int mf_estimate_unresolved_clamp(const mf_problem *pf, const mf_step *st);
int mf_estimate_unresolved_contacts(const mf_problem *pf, const mf_step *st, const mf_resting *rest,
                                    int nrest, double *c, double *l, double *h, int max,
                                    int *stiff);

/* Seabed friction's tension next to a cable's kink (estimate_bed.c): the finer level's tension
 * f taken as the coarse level's c (on the coarse basis b) within a few of b's spacings of a
 * kink; and the step's nodes next to a kink against the tension extrapolated from outside, over
 * tscale (0 where friction does not act). */
void mf_estimate_kink_window(const mf_model *m, const mf_basis *b, mf_fields *f,
                             const mf_fields *c);
double mf_estimate_kink_tension(const mf_problem *p, const mf_step *st, double tscale);

/* An end resting on the seabed: a held end (every component, no force applied) of a cable's
 * segment whose line lies on a frictionless flat bed next to it, from its first contact on for
 * 15 layer lengths sqrt(H / k) to rest, with nothing but the weight and the bed acting between
 * (estimate_bed.c). Its vertical reaction depends on how the nodes resolve that layer, and creeps
 * with the spacing there until they do, so that coarser levels do not measure its error; the
 * first integral of the cable's balance gives it instead: with H constant, the integral of the
 * stretch nu(T) dT from H at rest to the end's tension is the integral of the weight less the
 * bed's reaction over the height, from the resting level to the end's. */
struct mf_resting {
    int support;     /* 0 the start, 1 the end */
    double s;        /* its arc length */
    double layer;    /* sqrt(H / k) */
    double vertical; /* the reaction's z component that the first integral gives */
    double tension;  /* and the tension there (the end's tension carries the vertical reaction's
                        error times the slope, and the slope's) */
};

/* The resting ends of step st, solved on problem p (its seabed in force), into out[0 .. max-1];
 * their count (0 without a seabed, under friction outside the static stage, or where the end's
 * vertical force is not small against H: the reference would then carry H's error). */
int mf_estimate_resting(const mf_problem *p, const mf_step *st, mf_resting *out, int max);

#endif
