/* Initial shapes (docs/formulation.md §9): a straight rod, or the elastic catenary through the two
 * held ends (the default for a line held at both ends, which a straight start would compress). */
#ifndef MF_INITIAL_H
#define MF_INITIAL_H

#include "analytic/analytic.h"
#include "physics/problem.h"
#include "solver/solver.h"

/* Fills U[ndof] for the first load factor lf1 (the catenary carries lf1 of the weight). */
int mf_initial_state(const mf_problem *p, const mf_model *m, double lf1, double *U, mf_error *err);

/* The heights and slopes of U's nodes around a laid line's touchdown at arc length td, as the
 * nodes carry it on the problem's seabed under lf of the weight (seabed_profile.c): the vertical
 * equilibrium there with the rest of U held, solved through a stiffness continuation. 0 (U
 * changed), or -1 (U as it was: a soft seabed needs none, or it did not converge); the local
 * Newton iterations into *its. */
int mf_initial_seabed_profile(const mf_problem *p, double lf, double td, double *U, int *its);

/* The node at or before arc length td, short of the last interval (the node a touchdown at td
 * belongs to). */
int mf_initial_touchdown_node(const mf_basis *b, double td);

/* The same on U, the catenary at lf without it, from the last profile pat (a load step's or
 * sub-step's predictor, seabed_start.c): the window starts from pat's heights and slopes moved
 * with the touchdown, Newton at the seabed's stiffness (no continuation); failing that, or
 * without pat (n = 0, another basis), mf_initial_seabed_profile. pat becomes this profile (n = 0
 * when none was found). Same returns. */
int mf_initial_seabed_profile_from(const mf_problem *p, double lf, double td,
                                   mf_seabed_pattern *pat, double *U, int *its);

/* The laid catenary of a rod of bending stiffness EI (seabed_profile.c): the cable's laid
 * catenary (mf_catenary_laid_solve) from a bed raised by the touchdown's boundary layer, h =
 * w EI / (2 H^2), into *laid, and the layer (its lift-off lambda = sqrt(EI/H) before the laid
 * length bl->LB) into *bl; with EI = 0, or a layer that does not fit, the cable's and no layer.
 * 0, or -1 when the cable has no laid catenary. And the layer's height and slope (in the
 * unstretched arc length sa from the laid end) to add to the laid catenary's at sa. */
typedef struct {
    double h, lambda, kappa, LB;
} mf_bending_layer;
int mf_initial_laid_bending(double Ls, double w, double EA, double EI, double X, double Z,
                            mf_catenary_laid *laid, mf_bending_layer *bl);
void mf_initial_bending_layer_at(const mf_bending_layer *bl, double sa, double *dz, double *dz1);

/* The catenary start whatever analysis.initial says (an unstable start's last escape, path.c):
 * MF_OK, or MF_RETRY when the model has no weight or an end without a position. */
int mf_initial_catenary(const mf_problem *p, const mf_model *m, double lf1, double *U);
/* The same, and *td the touchdown (arc length) of its last laid span as the start puts it (the
 * cable's laid length, less a bending rod's layer, or the laid rod's own lift-off, seabed_rod.h),
 * NAN when no span is laid: the laid line's predictor (seabed_start.c). A bending rod's laid
 * span takes kept's rod when it was solved for the same, else solves it into kept (NULL: none). */
int mf_initial_catenary_laid(const mf_problem *p, const mf_model *m, double lf1, double *U,
                             double *td, mf_laid_rod_kept *kept);
/* That touchdown of a line of one span between its ends under lf of its weight, without the
 * start (NAN when it is not laid; the rod kept as there): whether a step moves it (the
 * predictor). */
double mf_initial_laid_touchdown(const mf_model *m, double lf, mf_laid_rod_kept *kept);

/* The bending continuation of the first step of a soft rod (start_soft.c, docs/stability.md
 * "Soft starts"): from the start in s->U, Newton at load factor lf with every segment's EI raised
 * until the start's compression is a quarter of its buckling load, then EI lowered back step by
 * step, each step checked for stability and a bracketed crossing left along its critical mode.
 * MF_OK (s->U the equilibrium at the model's EI), MF_RETRY (s->U the start again: no bending
 * stiffness, a start without a compression beyond what EI carries, friction, or the continuation
 * failed, said in why), or MF_ENOMEM; the Newton iterations are added to *iterations. */
struct mf_solver;
int mf_initial_soft(struct mf_solver *s, double lf, int *iterations, double *residual, char *why,
                    size_t whylen);

/* The same as an unstable start's escape (path.c): from the initial shape (s->nw->Usave) to an
 * equilibrium at lf (its stability is the caller's to check), *amp the largest distance of a
 * node from the unstable state Ub over L; else s->U is Ub again and MF_RETRY (or MF_ENOMEM). */
int mf_initial_soft_escape(struct mf_solver *s, double lf, const double *Ub, double *amp,
                           int *iterations, double *residual, char *why, size_t whylen);

/* An escape's amplitude (start_soft.c; path.c's catenary escape and the one above): the largest
 * distance of a node between the states U and Ub, over the rod's length L. */
double mf_initial_escape_amplitude(const mf_problem *p, const double *U, const double *Ub);

/* Which initial shape `auto` resolves to for this model. */
mf_initial mf_initial_resolve(const mf_model *m);

/* The nodes of U below the seabed's level: their penetration times ratio, k_from / k_to when
 * the seabed stiffens from k_from (at which U rests) to k_to. The predictor of each stage of the
 * seabed stiffness continuation (path.c): the contact force k pen is kept, where a start at
 * another stiffness's penetration lies in, or far beyond, the contact law's rounded kink, and
 * Newton's first correction from there fails the line search. */
void mf_initial_seabed_scale(const mf_problem *p, double ratio, double *U);

#endif
