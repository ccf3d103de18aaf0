/* The inside of arc-length continuation (arclength.c, the stepper; arclength_corrector.c, the
 * augmented system): the path's state between points and the corrector and tangent the stepper
 * calls. Private to src/solver/arclength*.c. */
#ifndef MF_ARCLENGTH_IMPL_H
#define MF_ARCLENGTH_IMPL_H

#include "solver/arclength.h"

struct mf_arc {
    int n;
    double *w;           /* the norm's weights */
    double *t, t_tau;    /* the unit tangent at the last point */
    double *U0, tau0;    /* the last point */
    double *ra, *rb, *rp; /* work: K a = -R, K b = -q; the new tangent while a fold is located */
    double *Ua;          /* the accepted point, kept while a fold is located */
    double *tn;          /* a new tangent */
    double *keep;        /* the state mf_arc_apply puts back after the problem changed under it */
    double *keep_lo;     /* and its low part (newton.h: the state in two doubles) */
    double ds, ds_max, ds_min;
    int points, cap;
    int stable;          /* the last point's stability (1, 0, -1) */
    /* A snap-through in progress: a fold where τ had its largest value, not yet passed again
     * on a stable equilibrium. */
    int fold, from, unstable_seen;
    double tau_fold, lf_fold;
    int negative; /* eigenvalues below zero at the first unstable point past that fold */
    int guarded;  /* transitions told by ARC_GUARD's halvings so far */
};

/* The problem of path pa at tau put in force with the state U (which may be s->U), U put back as
 * given after a stage's rebuild of the node set. MF_OK or an error code (err set). */
int mf_arc_apply(mf_solver *s, const mf_path *pa, mf_arc *a, double tau, const double *U,
                 double *lf, mf_error *err);

/* The corrector from the last point (a->U0, a->tau0) along the tangent (t, t_tau) for the arc
 * length sigma: s->U and *tau get the point, the problem in force there and the Newton
 * workspace's last evaluation at it. MF_OK; MF_RETRY (did not converge: why set) or another
 * negative code. */
int mf_arc_correct(mf_solver *s, const mf_path *pa, mf_arc *a, const double *t, double t_tau,
                   double sigma, double *tau, double *lf, int *iterations, double *resid,
                   char *why, size_t whylen, mf_error *err);

/* The unit tangent at the point just accepted (s->U, tau), oriented along a->t, into a->tn and
 * *tn_tau. MF_OK, MF_RETRY (singular) or MF_ENOMEM. */
int mf_arc_tangent(mf_solver *s, const mf_path *pa, mf_arc *a, double tau, double *tn_tau,
                   mf_error *err);

#endif
