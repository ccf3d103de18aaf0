/* The rotation of a rod's shape about the chord through its ends' held points: the symmetry of
 * a model that has it (or nearly: a small imperfection across the chord), its mode and gauge, the
 * loads' work over the turns of the shape (docs/stability.md "The rotation about the chord", "A
 * near symmetry"). The stability check (hessian.c) leaves it out of its verdict; the gauged
 * Newton (solver/newton.c) holds it. */
#ifndef MF_CHORD_H
#define MF_CHORD_H

#include "physics/problem.h"

/* The rigid rotation about the chord (docs/stability.md "The rotation about the chord"): when the
 * model is symmetric under a rotation about the line through its two ends' held points (3D, the
 * ends pinned or sliding along that line only, clamped only along it, no other support, seabed,
 * current or friction, every load along the line to rounding; or a flagpole, one end free and
 * the other clamped, the line through the clamp along its tangent) and the shape U lies off that
 * line (by more than 1e-6 L), the infinitesimal rotation of the shape about it, e x (r - r_start)
 * for the positions and e x r' for the slopes, into g[p->lay.ndof] (g may be NULL), and 1; else
 * 0. Such a state's tangent and Hessian are singular along g: the buckled shapes form a family. */
int mf_chord_rotation(const mf_problem *p, const double *U, double *g);

/* The axis of that symmetry at state U: the chord's start a and unit direction e (component
 * space, relative to the problem's origin as the unknowns are), and 1; 0 when the model lacks the
 * symmetry (whatever the shape). */
int mf_chord_axis(const mf_problem *p, const double *U, double a[3], double e[3]);

/* Its gauge: at the node farthest from the chord, the unknown (a position component) where that
 * rotation is largest, or -1 when mf_chord_rotation says there is none. Holding it fixes the
 * family's member. */
int mf_chord_gauge(const mf_problem *p, const double *U);

/* The near symmetry (docs/stability.md "A near symmetry"): the model is mf_chord_axis's but for
 * loads across the chord above rounding and at most 1e-4 of the load scale (a small
 * imperfection: the rotation about the chord is all but free, the tangent all but singular along
 * it). The axis as mf_chord_axis's, and 1; else 0. Its gauge, as mf_chord_gauge's. */
int mf_chord_near(const mf_problem *p, const double *U, double a[3], double e[3]);
int mf_chord_near_gauge(const mf_problem *p, const double *U);

/* Under a near symmetry: U turned rigidly about the chord to the angle at which the loads' work
 * is largest (dead loads: the energy's minimum over the turns of the shape; the plane the
 * imperfection sets), that angle (rad) into *angle, and 1; 0 (U unchanged, *angle 0) without
 * one or when no load lies across. */
int mf_chord_turn(const mf_problem *p, double *U, double *angle);

/* The critical mode phi (the unknowns' layout) of a bifurcation of the state Ub when the model
 * is symmetric about its chord (mf_chord_axis: a straight column in 3D, whose critical mode is
 * one of a family, each turn of it about the chord as critical): turned about the chord by the
 * least angle that lays the mode, at the node farthest from the chord, in a coordinate plane
 * through the chord; unchanged otherwise. The gauge (mf_chord_gauge of Ub + a phi: that node's
 * component across the plane) then starts at its value in Ub, and a gauged Newton from there
 * finds the buckled shape in that plane, not the straight rod held off its line by the
 * gauge's multiplier. */
void mf_chord_align_mode(const mf_problem *p, const double *Ub, double *phi);

/* The gauge unknown (as mf_chord_gauge's; near: under a near symmetry, as mf_chord_near_gauge's)
 * with the axis into a, e; -1 without one. */
int mf_chord_gauge_of(const mf_problem *p, const double *U, int near, double a[3], double e[3]);

/* The rotation mode into g (as mf_chord_rotation's; near: under a near symmetry), and 1; else 0. */
int mf_chord_rotation_of(const mf_problem *p, const double *U, int near, double *g);

/* Under a near symmetry (else 0): the loads' work on U turned by θ about the chord (dead loads),
 * W(θ) = A cos θ + B sin θ + const, the axis into a, e, and 1. */
int mf_chord_load_work(const mf_problem *p, const double *U, double a[3], double e[3], double *A,
                       double *B);

#endif
