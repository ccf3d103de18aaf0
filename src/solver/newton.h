/* The Newton workspace (as GSL's gsl_multiroot_fdfsolver): alloc / set / iterate / free. It owns
 * the residual, the correction, the trial states, the row and column scales and the banded
 * tangent; set sizes it for a problem and allocates only when the unknowns or the band grow, so
 * one workspace serves every iteration, step and solve (docs/formulation.md §9). */
#ifndef MF_NEWTON_H
#define MF_NEWTON_H

#include "solver/solver.h"

struct mf_newton {
    int n, kl, ku; /* the size it is set for (unknowns, band) */
    int cap;       /* capacity of the vectors */
    double *R;     /* residual of the last evaluation (after end conditions) */
    double *dU;    /* Newton correction */
    double *Ut;    /* trial state of the line search */
    double *Ut2;   /* simplified correction J^-1 R(Ut) */
    double *Usave; /* the stepper's last converged state (path.c) */
    double *rowscale; /* residual norm scale of each row */
    double *colscale; /* unknown scale of each column (step norms) */
    mf_band J;
    double reaction[MF_MAX_SUPPORTS][3]; /* of the last evaluation, component space */
    /* The iteration in progress. */
    double lf;    /* load factor */
    double norm;  /* scaled norm of R */
    double n0;    /* step norm of the last Newton correction */
    double n1;    /* step norm of its simplified correction at the accepted point */
    double alpha; /* the line search's accepted fraction */
    /* The whole rod's balance at the last converged state (mf_newton_balance): the largest
     * component of the net force over the load scale, and of the net moment about the problem's
     * origin over the load scale times L. */
    double balance, balance_moment;
    double balance_force[3], balance_torque[3]; /* that net force and moment themselves,
                                                   component space (a system's balance) */
    double *Rraw;   /* the residual before end conditions, for the balance */
    double *Ustart; /* a balanced start kept while Newton tries to improve on it */
    double *Ubal;   /* the state the balance is of, at load factor balance_lf */
    double balance_lf;
    int balance_n; /* its unknowns; 0: no balance evaluated */
    /* Scratch for the callers that linearize a line's supports (supports.c), kept between calls:
     * the hot path of a system's iteration allocates nothing. */
    double *scratch;
    size_t scratch_len;
    /* The gauge of the rotation about the chord (docs/stability.md "The rotation about the
     * chord"): while gauge_on, unknown `gauge` is held in every linear solve (mf_newton_gauge). */
    int gauge_on, gauge;
    /* The state in two doubles (docs/reliability.md "The balance's rounding floor"): the
     * iteration adds each correction to (U, Ulo) by an error-free sum, so that U + Ulo resolves
     * the equilibrium below the rounding of U. Ulo belongs to the state Uhi while lo_on; a state
     * that differs from Uhi (any other copy, a predictor, a cut-back) is evaluated without it. */
    double *Ulo, *Uhi, *Utlo; /* low parts of the state and of the line search's trial */
    int lo_on;
    int lo_use, lo_cap; /* whether the problem carries one (a rod, EI > 0), the vectors' size */
    int at_floor; /* the state last checked for balance was accepted at the residual's rounding
                     floor, above the tolerance (mf_newton_balance_tolerance) */
};

/* w's scratch, grown to at least len doubles; NULL out of memory. */
double *mf_newton_scratch(mf_newton *w, size_t len);

/* A workspace for p's unknowns and band (row scales included). NULL out of memory. */
mf_newton *mf_newton_alloc(const mf_problem *p);
void mf_newton_free(mf_newton *w);

/* Sizes w for p (after a node-set change or a refresh) and sets its row and column scales.
 * Allocates only when p has more unknowns or another band than w had. MF_OK or MF_ENOMEM. */
int mf_newton_set(mf_newton *w, const mf_problem *p);

/* Residual (and tangent when J) at U, load factor lf, end conditions applied; the reactions of
 * the supports into w->reaction and w->norm set. MF_OK or MF_RETRY (non-finite). */
int mf_newton_evaluate(mf_newton *w, const mf_problem *p, const double *U, double lf,
                       mf_band *J);

/* One iteration from U, whose residual and tangent w holds: factor, correct, damp (Deuflhard's
 * restricted monotonicity test) and accept into U, w->R the residual there. MF_OK; MF_ESINGULAR
 * (singular tangent) or MF_RETRY (line search failed) with why and *kind filled. */
int mf_newton_iterate(mf_newton *w, const mf_problem *p, double *U, double tol, int it,
                      char *why, size_t whylen, const char **kind);

/* The whole rod's force and moment balance at state U, load factor lf: the supports' reactions
 * (and a clamp's reaction moment), the point and end forces and the distributed loads as the
 * assembler applies them (dead load, seabed reaction and friction, current drag), integrated by
 * the problem's quadrature; moments about the problem's origin. Sets w->balance and
 * w->balance_moment. MF_OK or MF_RETRY (non-finite). */
int mf_newton_balance(mf_newton *w, const mf_problem *p, const double *U, double lf);

/* The net force (moment) over the load scale a converged state of s may leave: 1e-9 for the
 * state the Newton iteration left (s->U with its low part w->Ulo) with its residual within the
 * tolerance; for any other state (one accepted at the residual's floor, too), the rounding floor
 * 16 eps n^3 of a rod's n nodes (n for a cable) where that is larger. */
double mf_newton_balance_tolerance(const mf_solver *s);

/* Whether s->U balances at load factor lf within that bound (met: its residual met the
 * tolerance): 1, 0, or -1 (non-finite). Load control's Newton and the arc-length corrector
 * accept a state only then. */
int mf_newton_balanced(mf_solver *s, double lf, int met);

/* The same, reusing the last evaluation when it was of this very state and load factor (the
 * record of a step the Newton iteration has just checked). */
int mf_newton_balance_of(mf_newton *w, const mf_problem *p, const double *U, double lf);

/* The gauge of a state whose tangent is singular along the rigid rotation of its shape about the
 * chord between its held ends (a buckled column in 3D, physics/hessian.h mf_chord_rotation):
 * sets w->gauge_on and w->gauge from the state U (the rotation's largest position component) and
 * returns gauge_on. A bordered constraint: the correction keeps that unknown (δU_k = 0) and a
 * Lagrange multiplier takes its equation, whose residual vanishes with the others' by the
 * symmetry. Off (0) for any model without that symmetry, or a shape on its chord. */
int mf_newton_gauge(mf_newton *w, const mf_problem *p, const double *U);

/* With the gauge on: row and column `gauge` of J become the identity's (before its
 * factorization), and entry `gauge` of right-hand sides b (nrhs of them, ldb apart) 0. */
void mf_newton_gauge_tangent(const mf_newton *w, mf_band *J);
void mf_newton_gauge_rhs(const mf_newton *w, double *b, int nrhs, int ldb);

/* The state's low part (newton_low.c): its vectors sized for p's n unknowns when p is a rod
 * (EI > 0; w->lo_use), freed; w->Ulo when U is the state it belongs to (w->Uhi), else NULL; the
 * line search's trial (w->Ut, w->Utlo) = (U, lo) + alpha w->dU by an error-free sum. */
int mf_newton_low_set(mf_newton *w, const mf_problem *p, int n);
void mf_newton_low_free(mf_newton *w);
const double *mf_newton_low_part(const mf_newton *w, const double *U);
void mf_newton_trial(mf_newton *w, const double *U, const double *lo, double alpha);
/* (U, its low part) += d by the error-free sum, in place; U then the low part's state (Uhi). */
void mf_newton_low_add(mf_newton *w, double *U, const double *d, int n);
/* U's low part copied into lo (zeros if w holds none of U; 1 if it had one), and put back as U's
 * after the problem was set again (mf_newton_set forgets it): arc length's mf_arc_apply. */
int mf_newton_low_get(const mf_newton *w, const double *U, double *lo, int n);
void mf_newton_low_put(mf_newton *w, const double *U, const double *lo, int n);

/* The scaled residual norm of R (mf_solver_residual_norm). */
double mf_newton_residual_norm(const mf_newton *w, const double *R);

#endif
