/* The system's outer Newton (system_impl.h): the force on every point and body coordinate from
 * the lines attached to it, its exact tangent from the lines' condensed end stiffness and the
 * bodies' kinematics, the damped Newton on the free coordinates, and, at convergence, the
 * condensed stiffness of each point and body and the system's stability (docs/systems.md). */
#include "solver/newton.h"
#include "linalg/vec3.h"
#include "solver/system_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- forces and tangent -----------------------------------------------------------------------
 */

/* Each line's force on its attachments (y->endf) at its state, and with K its end stiffness. */
static int line_forces(mf_system *y, int with_K, char *why, size_t whylen)
{
    int *status = y->status;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) if (y->nline >= 2)
#endif
    for (int l = 0; l < y->nline; l++) {
        mf_solver *s = y->line[l];
        status[l] = MF_OK;
        if (!with_K && mf_newton_evaluate(s->nw, &s->p, s->U, y->lf, NULL) != MF_OK) {
            snprintf(y->why[l], sizeof y->why[l], "line %s: non-finite residual",
                     y->base->line[l].name);
            status[l] = MF_ENOCONVERGE;
            continue;
        }
        if (!with_K && mf_system_clamp_moments(y, l, y->lf) != MF_OK) {
            snprintf(y->why[l], sizeof y->why[l], "line %s: non-finite residual",
                     y->base->line[l].name);
            status[l] = MF_ENOCONVERGE;
            continue;
        }
        if (with_K) {
            mf_error err = {0};
            mf_end_linearization lin = {.dU = y->dUdr[l]};
            int rc = mf_solver_linearize_ends(s, y->lf, &lin, &err);
            y->pred_ok[l] = rc == MF_OK;
            if (rc != MF_OK) {
                snprintf(y->why[l], sizeof y->why[l], "line %s: %.200s",
                         y->base->line[l].name, err.message);
                status[l] = rc == MF_ENOMEM ? rc : MF_ENOCONVERGE;
                continue;
            }
            memcpy(y->lineK[l], lin.K, sizeof lin.K);
            /* An end clamped to a body: the moments and the rotations' part, same LU. */
            rc = mf_system_clamp_linearize(y, l, y->lf, lin.K, y->dUdr[l], NULL);
            if (rc != MF_OK) {
                y->pred_ok[l] = 0;
                snprintf(y->why[l], sizeof y->why[l], "line %s: its clamp's linearization failed",
                         y->base->line[l].name);
                status[l] = rc == MF_ENOMEM ? rc : MF_ENOCONVERGE;
                continue;
            }
        }
        for (int e = 0; e < 2; e++) {
            for (int c = 0; c < 3; c++)
                y->endf[l][e][c] = 0.0;
            for (int c = 0; c < s->p.d; c++)
                y->endf[l][e][s->p.axis[c]] = -s->nw->reaction[e][c];
        }
    }
    for (int l = 0; l < y->nline; l++)
        if (status[l] != MF_OK) {
            snprintf(why, whylen, "%s", y->why[l]);
            return status[l];
        }
    return MF_OK;
}

/* The coordinates an end of line l moves with: their first index, how many (3 a point, 6 a
 * body; 0 held in space), and for a body its arm R o and the arm's derivatives dR/dθk o; for an
 * end clamped to the body, the axes its angles turn about (the clamp turns by axes . dθ). */
typedef struct {
    int base, n, clamp;
    double arm[3], darm[3][3]; /* darm[k]: d(arm)/d(angle k) */
    double axes[3][3];         /* axes[i][k]: component i of the axis angle k turns about */
} attach_frame;

static void angle_axes(const double ang[3], double T[3][3]);

static attach_frame frame_of(const mf_system *y, int l, int e)
{
    const mf_end *end = e == 0 ? &y->base->line[l].start : &y->base->line[l].end;
    attach_frame f = {.base = -1, .n = 0};
    if (end->attach_kind == MF_ATTACH_POINT) {
        f.base = 3 * end->attach_index;
        f.n = 3;
    } else if (end->attach_kind == MF_ATTACH_BODY) {
        f.base = 3 * y->npt + 6 * end->attach_index;
        f.n = 6;
        double R[3][3], dR[3][3][3];
        mf_body_rotation(y->q + f.base + 3, R, dR);
        for (int i = 0; i < 3; i++) {
            f.arm[i] = 0.0;
            for (int j = 0; j < 3; j++)
                f.arm[i] += R[i][j] * end->offset[j];
            for (int k = 0; k < 3; k++) {
                f.darm[k][i] = 0.0;
                for (int j = 0; j < 3; j++)
                    f.darm[k][i] += dR[k][i][j] * end->offset[j];
            }
        }
        f.clamp = mf_system_end_clamped(y, l, e);
        if (f.clamp) angle_axes(y->q + f.base + 3, f.axes);
    }
    return f;
}

/* G = the lines' force on each coordinate, plus lf times the applied forces and the bodies'
 * hydrostatic restoring force when `all`. */
void mf_system_residual(mf_system *y, double lf, int all, double *G)
{
    memset(G, 0, sizeof(double) * (size_t)y->nq);
    for (int l = 0; l < y->nline; l++)
        for (int e = 0; e < 2; e++) {
            attach_frame f = frame_of(y, l, e);
            const double *fe = y->endf[l][e];
            if (f.n == 0) continue;
            for (int c = 0; c < 3; c++)
                G[f.base + c] += fe[c];
            if (f.n == 6) {
                double m[3];
                mf_cross3(f.arm, fe, m);
                for (int c = 0; c < 3; c++)
                    G[f.base + 3 + c] += m[c] + y->endm[l][e][c]; /* a clamp's moment */
            }
        }
    if (!all) return;
    for (int i = 0; i < y->nq; i++)
        G[i] += lf * y->applied[i] + y->weight[i];
    for (int b = 0; b < y->nbody; b++) {
        const mf_sys_body *bd = &y->m->body[b];
        if (!bd->has_stiffness) continue;
        int o = 3 * y->npt + 6 * b;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                G[o + i] -= bd->stiffness[i][j] * (y->q[o + j] - y->qref[o + j]);
    }
}

/* A = dG/dq (row-major nq x nq), the hydrostatic stiffness included when `all`. */
void mf_system_tangent(mf_system *y, int all, double *A)
{
    int nq = y->nq;
    memset(A, 0, sizeof(double) * (size_t)nq * (size_t)nq);
    for (int l = 0; l < y->nline; l++) {
        attach_frame fr[2] = {frame_of(y, l, 0), frame_of(y, l, 1)};
        /* The line's d(support forces, moments)/d(end positions, clamp rotations), 12 x 12. */
        double K[144];
        mf_system_line_K12(y, l, K);
        for (int e = 0; e < 2; e++) {
            if (fr[e].n == 0) continue;
            /* (df_e, dm_e)/dq = -sum_e' K[e][e'] J_e', J_e' = [I | darm] on e''s coordinates
             * for its position, [0 | axes] for its clamp's rotation. */
            for (int e2 = 0; e2 < 2; e2++) {
                if (fr[e2].n == 0) continue;
                for (int col = 0; col < fr[e2].n; col++) {
                    double du[12] = {0};
                    for (int j = 0; j < 3; j++) {
                        du[3 * e2 + j] = col < 3 ? (j == col) : fr[e2].darm[col - 3][j];
                        if (fr[e2].clamp && col >= 3) du[6 + 3 * e2 + j] = fr[e2].axes[j][col - 3];
                    }
                    double df[3], dm[3];
                    for (int i = 0; i < 3; i++) {
                        df[i] = dm[i] = 0.0;
                        for (int j = 0; j < 12; j++) {
                            df[i] -= K[12 * (3 * e + i) + j] * du[j];
                            dm[i] -= K[12 * (6 + 3 * e + i) + j] * du[j];
                        }
                    }
                    int c = fr[e2].base + col;
                    for (int i = 0; i < 3; i++)
                        A[(size_t)(fr[e].base + i) * nq + c] += df[i];
                    if (fr[e].n == 6) {
                        double m[3];
                        mf_cross3(fr[e].arm, df, m);
                        for (int i = 0; i < 3; i++)
                            A[(size_t)(fr[e].base + 3 + i) * nq + c] += m[i] + dm[i];
                    }
                }
            }
            if (fr[e].n == 6) /* d(arm x f)/dθk, the arm's part: darm_k x f */
                for (int k = 0; k < 3; k++) {
                    double m[3];
                    mf_cross3(fr[e].darm[k], y->endf[l][e], m);
                    for (int i = 0; i < 3; i++)
                        A[(size_t)(fr[e].base + 3 + i) * nq + fr[e].base + 3 + k] += m[i];
                }
        }
    }
    if (!all) return;
    for (int b = 0; b < y->nbody; b++) {
        const mf_sys_body *bd = &y->m->body[b];
        if (!bd->has_stiffness) continue;
        int o = 3 * y->npt + 6 * b;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                A[(size_t)(o + i) * nq + o + j] -= bd->stiffness[i][j];
    }
}

double mf_system_free_norm(const mf_system *y, const double *G)
{
    double m = 0.0;
    for (int k = 0; k < y->nfree; k++) {
        int i = y->free_index[k];
        double v = fabs(G[i] * y->scale[i]);
        if (!(v <= m)) m = v;
    }
    return m;
}

/* Solves A_ff x = b (b overwritten) on the free coordinates. MF_OK or MF_ESINGULAR. */
int mf_system_solve_free(mf_system *y, const double *A, double *b)
{
    int nf = y->nfree;
    double *M = y->work;
    for (int r = 0; r < nf; r++)
        for (int c = 0; c < nf; c++)
            M[(size_t)r * nf + c] = A[(size_t)y->free_index[r] * y->nq + y->free_index[c]];
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, nf, 1, M, nf, y->ipiv, b, 1);
    if (info != 0) return MF_ESINGULAR;
    for (int i = 0; i < nf; i++)
        if (!isfinite(b[i])) return MF_ESINGULAR;
    return MF_OK;
}

/* "point buoy, z" or "body platform, yaw" for coordinate i. */
static void describe(const mf_system *y, int i, char *buf, size_t len)
{
    static const char *const dof[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    if (i < 3 * y->npt)
        snprintf(buf, len, "point %s, %s", y->m->syspoint[i / 3].name, dof[i % 3]);
    else {
        int k = i - 3 * y->npt;
        snprintf(buf, len, "body %s, %s", y->m->body[k / 6].name, dof[k % 6]);
    }
}

/* ---- Newton ---------------------------------------------------------------------------------
 */

/* The damped iteration's trust region: a correction that would move a free point or a body's
 * origin farther than MOVE_CAP of the shortest line, or turn a body by more than TURN_CAP rad,
 * is scaled down to that (directions kept). A slack line's small stiffness makes the Newton
 * correction of a buoyant buoy tens of metres long, farther than a line's own Newton can follow
 * in one move: every halving of it then failed the line (soak seed 15). */
#define MOVE_CAP 0.1
#define TURN_CAP 0.1
static void cap_move(const mf_system *y, double *dq)
{
    double Lmin = INFINITY, worst = 1.0;
    for (int l = 0; l < y->nline; l++)
        Lmin = fmin(Lmin, y->base->line[l].rod.length);
    if (!isfinite(Lmin)) return;
    for (int t = 0; t < y->npt + y->nbody; t++) {
        int base = t < y->npt ? 3 * t : 3 * y->npt + 6 * (t - y->npt);
        double move = 0.0, turn = 0.0;
        for (int k = 0; k < y->nfree; k++) {
            int c = y->free_index[k] - base;
            if (c < 0 || c >= (t < y->npt ? 3 : 6)) continue;
            if (c < 3) move += dq[k] * dq[k];
            else turn = fmax(turn, fabs(dq[k]));
        }
        move = sqrt(move);
        if (move > MOVE_CAP * Lmin) worst = fmin(worst, MOVE_CAP * Lmin / move);
        if (turn > TURN_CAP) worst = fmin(worst, TURN_CAP / turn);
    }
    for (int k = 0; worst < 1.0 && k < y->nfree; k++)
        dq[k] *= worst;
}

int mf_system_newton(mf_system *y, double lf, int *iterations, int *line_iterations,
                     double *residual_out, char *why, size_t whylen, const char **kind)
{
    int maxit = y->m->analysis.max_iterations;
    double tol = 10.0 * y->m->analysis.tolerance;
    int failed = -1, extra = 0;
    *iterations = 0;
    *kind = "diverged";
    y->lin_valid = 0;
    /* The held coordinates may have moved (a stage): the lines follow first. */
    int rc = mf_system_lines_move(y, y->q, line_iterations, why, whylen, &failed);
    if (rc != MF_OK) return rc;
    double *dq = y->work + (size_t)y->nq * y->nq, *qt = dq + y->nq;
    for (int it = 0;; it++) {
        rc = line_forces(y, 1, why, whylen);
        if (rc != MF_OK) return rc;
        if (it == 0) mf_system_set_scales(y, lf);
        mf_system_residual(y, lf, 1, y->G);
        double norm = mf_system_free_norm(y, y->G);
        *residual_out = norm;
        if (norm <= fmax(tol, mf_system_rounding(y, lf))) {
            /* Converged: the whole system balances, or a few more iterations (the largest
             * force on a coordinate may hide a sum), then a precision floor. */
            double fb, mb;
            int b = mf_system_balanced(y, lf, &fb, &mb);
            if (b > 0) return MF_OK;
            if (b < 0 || extra++ >= MF_SYSTEM_BALANCE_EXTRA)
                return mf_system_unbalanced(y, lf, norm, fb, mb, why, whylen, kind);
        }
        if (it >= maxit) {
            snprintf(why, whylen,
                     "the points and bodies did not balance in %d iterations (force residual "
                     "%.3g of the system's force scale)",
                     maxit, norm);
            return MF_ENOCONVERGE;
        }
        mf_system_tangent(y, 1, y->A);
        for (int k = 0; k < y->nfree; k++)
            dq[k] = -y->G[y->free_index[k]];
        if (mf_system_solve_free(y, y->A, dq) != MF_OK) {
            char where[96] = "a free coordinate";
            /* The coordinate whose diagonal of the tangent vanishes, when one does. */
            for (int k = 0; k < y->nfree; k++) {
                int i = y->free_index[k];
                if (!(fabs(y->A[(size_t)i * y->nq + i]) > 0.0)) {
                    describe(y, i, where, sizeof where);
                    break;
                }
            }
            snprintf(why, whylen,
                     "the system's tangent is singular (%s): nothing holds a free point or body "
                     "in some direction",
                     where);
            *kind = "singular_tangent";
            return MF_ENOCONVERGE;
        }
        cap_move(y, dq);
        /* Damped: the whole correction, else halves, while the residual does not fall. */
        int accepted = 0;
        for (int half = 0; half <= 6 && !accepted; half++) {
            double alpha = ldexp(1.0, -half);
            memcpy(qt, y->q, sizeof(double) * (size_t)y->nq);
            for (int k = 0; k < y->nfree; k++)
                qt[y->free_index[k]] += alpha * dq[k];
            rc = mf_system_lines_move(y, qt, line_iterations, why, whylen, &failed);
            if (rc == MF_ENOMEM) return rc;
            if (rc != MF_OK) continue;
            rc = line_forces(y, 0, why, whylen);
            if (rc == MF_OK) {
                mf_system_residual(y, lf, 1, y->G);
                double trial = mf_system_free_norm(y, y->G);
                if (trial < (1.0 - 1e-4 * alpha) * norm || trial <= tol) {
                    accepted = 1;
                    break;
                }
            }
            /* Back: each line from its state before this move. */
            for (int l = 0; l < y->nline; l++) {
                mf_solver *s = y->line[l];
                memcpy(s->U, y->Uback[l], sizeof(double) * (size_t)s->p.lay.ndof);
                y->pred_ok[l] = 1; /* its response was computed there, this iteration */
            }
            memcpy(y->q, y->qsave, sizeof(double) * (size_t)y->nq);
            mf_system_hold_lines(y);
        }
        *iterations = it + 1;
        if (!accepted) {
            if (failed >= 0)
                snprintf(why + strlen(why), whylen - strlen(why), " (line %s)",
                         y->base->line[failed].name);
            else
                snprintf(why, whylen,
                         "the line search found no correction that lowers the force residual "
                         "(%.3g)",
                         norm);
            return MF_ENOCONVERGE;
        }
    }
}

/* ---- stiffness and stability ------------------------------------------------------------------
 */

/* Euler-angle rates to the angular velocity: the columns are the axes roll, pitch and yaw turn
 * about, in global axes (Rz Ry ex, Rz ey, ez). */
static void angle_axes(const double ang[3], double T[3][3])
{
    double cy = cos(ang[2]), sy = sin(ang[2]), cp = cos(ang[1]), sp = sin(ang[1]);
    double ax[3][3] = {{cy * cp, sy * cp, -sp}, {-sy, cy, 0.0}, {0.0, 0.0, 1.0}};
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++)
            T[i][k] = ax[k][i];
}

int mf_system_stiffness(mf_system *y, double *force, double *stiffness, double *lowest,
                        int *stable)
{
    char why[256];
    int nq = y->nq, rc = MF_OK, known = 1;
    /* The iteration that converged linearized every line at this state already. */
    for (int l = 0; l < y->nline; l++)
        known &= y->pred_ok[l];
    if (!known) rc = line_forces(y, 1, why, sizeof why);
    if (rc != MF_OK) return rc == MF_ENOMEM ? rc : MF_EINTERNAL;
    mf_system_residual(y, 0.0, 0, force);
    /* B = -dG/dq with the hydrostatic stiffness; each thing's own block without it. */
    double *B = y->A;
    mf_system_tangent(y, 1, B);
    for (size_t i = 0; i < (size_t)nq * nq; i++)
        B[i] = -B[i];
    int at = 0;
    double *Bo = y->work + 6 * (size_t)nq, *rhs = Bo + (size_t)nq * nq;
    int *others = malloc(sizeof(int) * (size_t)(nq > 0 ? nq : 1));
    if (!others) return MF_ENOMEM;
    for (int t = 0; t < y->npt + y->nbody; t++) {
        int base = t < y->npt ? 3 * t : 3 * y->npt + 6 * (t - y->npt), n = t < y->npt ? 3 : 6;
        int no = 0;
        for (int k = 0; k < y->nfree; k++)
            if (y->free_index[k] < base || y->free_index[k] >= base + n)
                others[no++] = y->free_index[k];
        /* K_T = K_tt - B_to B_oo^-1 B_ot: the other free coordinates re-balanced. */
        double *K = stiffness + at;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                K[n * i + j] = B[(size_t)(base + i) * nq + base + j];
        if (t >= y->npt && y->m->body[t - y->npt].has_stiffness)
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++)
                    K[6 * i + j] -= y->m->body[t - y->npt].stiffness[i][j];
        if (no > 0) {
            for (int r = 0; r < no; r++) {
                for (int c = 0; c < no; c++)
                    Bo[(size_t)r * no + c] = B[(size_t)others[r] * nq + others[c]];
                for (int j = 0; j < n; j++)
                    rhs[(size_t)r * n + j] = B[(size_t)others[r] * nq + base + j];
            }
            lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, no, n, Bo, no, y->ipiv, rhs, n);
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) {
                    double v = 0.0;
                    for (int r = 0; r < no; r++)
                        v += B[(size_t)(base + i) * nq + others[r]] * rhs[(size_t)r * n + j];
                    K[n * i + j] = info == 0 ? K[n * i + j] - v : NAN;
                }
        }
        at += n * n;
    }
    free(others);
    /* Stability: the energy's second variation in the free coordinates, D B with D turning a
     * body's moment rows into the generalized forces of its angles; symmetric at an equilibrium
     * of conservative forces (its symmetric part otherwise). */
    int nf = y->nfree;
    *lowest = NAN;
    *stable = 1;
    if (nf == 0) return MF_OK;
    double *H = y->work, *ev = H + (size_t)nf * nf;
    double *DB = y->work + (size_t)nf * nf + nf;
    memcpy(DB, B, sizeof(double) * (size_t)nq * nq);
    for (int b = 0; b < y->nbody; b++) {
        int o = 3 * y->npt + 6 * b;
        double T[3][3];
        angle_axes(y->q + o + 3, T);
        for (int col = 0; col < nq; col++) {
            double v[3];
            for (int k = 0; k < 3; k++) {
                v[k] = 0.0;
                for (int i = 0; i < 3; i++)
                    v[k] += T[i][k] * B[(size_t)(o + 3 + i) * nq + col];
            }
            for (int k = 0; k < 3; k++)
                DB[(size_t)(o + 3 + k) * nq + col] = v[k];
        }
    }
    double dmax = 0.0;
    for (int r = 0; r < nf; r++)
        for (int c = 0; c < nf; c++) {
            int i = y->free_index[r], j = y->free_index[c];
            H[(size_t)r * nf + c] = 0.5 * (DB[(size_t)i * nq + j] + DB[(size_t)j * nq + i]);
            if (r == c) dmax = fmax(dmax, fabs(H[(size_t)r * nf + c]));
        }
    lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', nf, H, nf, ev);
    if (info != 0) {
        *stable = -1;
        return MF_OK;
    }
    *lowest = ev[0];
    *stable = ev[0] > -1e-12 * dmax && ev[0] != 0.0;
    return MF_OK;
}
