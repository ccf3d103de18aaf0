/* Shooting references for imperfect columns (docs/formulation.md §13.1): the inextensible elastica
 * with an axial compressive end load P and a small lateral load Q, solved as a two-point boundary
 * value problem by integrating EI θ'' = sin θ n_x - cos θ n_z (GSL's rk8pd) and Newton on the
 * unknown start values (GSL's hybrids), followed along P from P = 0 so that the branch found is
 * the one the loaded column takes. Independent of the rod solver: the tests of path following
 * compare with these. Units: L = 1, EI = 1 (P and Q are P L²/EI and Q L²/EI). */
#ifndef MF_BEAM_COLUMN_H
#define MF_BEAM_COLUMN_H

typedef enum {
    /* Pinned at s = 0 (origin), pinned on a roller at s = 1 (held in z, free in x); P pushes the
     * roller along -x; Q acts at mid-span along +z. */
    MF_COLUMN_PINNED = 0,
    /* Clamped at s = 0 with tangent +x (a flagpole); P pushes the free tip along -x and Q acts
     * at the tip along +z. */
    MF_COLUMN_FLAGPOLE
} mf_column_kind;

typedef struct {
    double theta0; /* tangent angle at s = 0 (pinned) or curvature θ'(0) (flagpole), rad */
    double Rz;     /* vertical reaction of the support at s = 0 on the rod (pinned) */
    double x_mid, z_mid; /* position at s = 1/2 */
    double x_end, z_end; /* position at s = 1 */
    double theta_end;    /* tangent angle at s = 1 */
} mf_column;

/* Solves the column at load P with lateral load Q, continuing from P = 0 in `steps` equal
 * increments (at least 1; 50 follows a column past 2.5 Pcr). MF_OK, or MF_ENOCONVERGE when a
 * step's Newton does not converge. */
int mf_column_solve(mf_column_kind kind, double P, double Q, int steps, mf_column *out);

/* The same from a given start (out holds the guess on entry): one solve at (P, Q). */
int mf_column_solve_from(mf_column_kind kind, double P, double Q, mf_column *out);

/* The pinned column at axial load P held at the start angle θ(0) = theta0 by a mid-span lateral
 * load: *Q (the guess on entry, c->Rz the start reaction's) gets that load and c the column.
 * Any point of the path Q(θ0) at fixed P, the unstable part past a limit point included (load
 * control's unknowns cannot pass the limit, these can). MF_OK or MF_ENOCONVERGE. */
int mf_column_at_angle(double P, double theta0, double *Q, mf_column *c);

/* The limit load of the pinned column at axial load P pushed at mid-span: the extreme of Q(θ0)
 * with θ0 in (theta_lo, theta_hi), a minimum when Q_guess < 0 (a maximum otherwise), found on a
 * grid of 40 and closed in on by Brent's minimizer to 1e-10 in θ0 (so to rounding in Q). The
 * guesses start the first solve at theta_lo. MF_OK with θ0* and Q*; MF_ENOCONVERGE when a solve
 * fails or the extreme is at an end of the interval. */
int mf_column_limit(double P, double theta_lo, double theta_hi, double Q_guess, double Rz_guess,
                    double *theta_star, double *Q_star);

/* Position (x, z) and angle at s in [0, 1] of a solved column. MF_OK or MF_ENOCONVERGE. */
int mf_column_eval(mf_column_kind kind, double P, double Q, const mf_column *c, double s,
                   double *x, double *z, double *theta);

#endif
