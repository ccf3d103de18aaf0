/* The seabed stiffness continuation of a load step (path.h, docs/accuracy.md "Touchdowns"):
 * split from path.c, whose stepper calls it when Newton fails on a model with a seabed. */
#include "solver/path.h"
#include "solver/initial.h"
#include "solver/newton.h"
#include "physics/loads.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A stiff seabed (issue 4): a point that touches down during an iteration sees no contact
 * stiffness in the tangent, so Newton drives it as deep as the step takes it, where a penetration
 * of w/k already carries the whole weight, and the damping rejects the step (or Newton cycles
 * between contact states). A continuation from a soft seabed (static penetration 1e-5 L) raising
 * the stiffness reaches it through states that differ by penetrations and by the few points near
 * the touchdown that change contact (docs/accuracy.md "Touchdowns" has the iterations it takes).
 * The stages below the model's stiffness only lead to the answer: each is solved to
 * SEABED_STAGE_TOL, not the tolerance, in at most SEABED_STAGE_ITERATIONS, and with the rounding
 * band of the step's weight (below load factor 1 the model's band, a tenth of the full weight's
 * penetration, would put every resting point in or next to the rounded kink). The stiffness
 * grows tenfold a stage, a hundredfold and more after stages that took at most
 * SEABED_QUICK_STAGE iterations. From the last stage, a stage that gave up on a cycle is tried
 * again as patiently as a step, one whose Newton failed with the square root of its jump. */
#define SEABED_STAGE_TOL 1e-4
#define SEABED_STAGE_ITERATIONS 8
#define SEABED_QUICK_STAGE 2
#define SEABED_JUMP_MAX 1e4

/* One stage of the continuation below the model's stiffness, at the stiffness in force: Newton
 * from s->U to the residual tol, in at most cap iterations; with *impatient set, given up as
 * soon as three iterations have not halved the residual (Newton cycling between contact states,
 * which the line search's monotonicity test accepts step by step: three states in turn for 60
 * iterations on the laid line). On failure *impatient stays set only when it gave up so (or
 * at the cap). Adds its iterations to *iterations. */
static int seabed_stage(mf_solver *s, double lf, double tol, int cap, int *impatient,
                        int *iterations, double *residual, char *why, size_t whylen)
{
    mf_newton *w = s->nw;
    double back[3] = {INFINITY, INFINITY, INFINITY}; /* the residual 3, 2 and 1 iterations ago */
    for (int it = 1;; it++) {
        if (mf_newton_evaluate(w, &s->p, s->U, lf, &w->J) != MF_OK) {
            snprintf(why, whylen, "non-finite residual");
            s->failure.kind = "non_finite";
            return MF_RETRY;
        }
        *residual = w->norm;
        if (w->norm <= tol) return MF_OK;
        if (it > cap || (*impatient && w->norm > 0.5 * back[0])) {
            snprintf(why, whylen, "the residual stopped falling at %.3g", w->norm);
            s->failure.kind = "diverged";
            return MF_RETRY; /* *impatient stays set: it gave up */
        }
        back[0] = back[1];
        back[1] = back[2];
        back[2] = w->norm;
        int rc = mf_newton_iterate(w, &s->p, s->U, tol, it, why, whylen, &s->failure.kind);
        ++*iterations;
        if (rc != MF_OK) {
            *impatient = 0; /* Newton failed, which more patience would not change */
            return rc;
        }
    }
}

/* The seabed at stiffness kj for a stage of the continuation at load factor lf: below the
 * model's stiffness, the rounding band of the step's weight. */
static void seabed_stage_stiffness(mf_solver *s, double kj, double lf)
{
    mf_problem_seabed_stiffness(&s->p, kj);
    if (kj < s->m->seabed.stiffness && lf > 0.0 && lf < 1.0) s->p.seabed_band *= lf;
}

/* Starts from U; MF_RETRY when the continuation fails (the caller cuts the increment back). */
int mf_path_seabed_continuation(mf_solver *s, double lf, int *iterations, double *residual,
                               char *why, size_t whylen)
{
    const mf_model *m = s->m;
    double k = m->seabed.stiffness, w = fabs(mf_line_weight(m));
    double k0 = w > 0 ? 1e5 * w / s->p.L : 1e-4 * k;
    if (!m->seabed.present || !(k > 10 * k0)) return MF_RETRY;
    int rc = MF_RETRY, n = s->p.lay.ndof;
    double tol = fmax(m->analysis.tolerance, SEABED_STAGE_TOL);
    int first_cap = m->analysis.max_iterations;
    if (s->nstep == 0 && !s->warm && !m->analysis.max_iterations_given)
        first_cap *= MF_FIRST_ITERATIONS;
    double *Uk = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1)); /* the last stage's state */
    if (!Uk) return MF_ENOMEM;
    /* From the initial shape (the first step), the resting nodes first sink to the soft
     * seabed's penetration (a start in the rounded kink of the contact law fails the line
     * search); when that continuation fails (a node set whose rounding floor it meets at the
     * soft stiffness), it is tried again as the state stands. From a converged step, and going
     * up from k0, each converged state is a closer start than any scaling of it. */
    for (int sink = s->nstep == 0; sink >= 0 && rc != MF_OK && rc != MF_ENOMEM; sink--) {
        if (sink == 0 && s->nstep == 0) memcpy(s->U, s->nw->Usave, sizeof(double) * (size_t)n);
        if (sink) mf_initial_seabed_scale(&s->p, k / k0, s->U);
        double kj = k0, jump = 10.0;
        int patient = 0; /* the stage retried after an impatient one gave up */
        /* The first stage, from a shape that is no equilibrium yet, as patient as a step. */
        seabed_stage_stiffness(s, kj, lf);
        int gave_up = 0;
        rc = seabed_stage(s, lf, tol, first_cap, &gave_up, iterations, residual, why, whylen);
        while (rc == MF_OK && kj < k) {
            memcpy(Uk, s->U, sizeof(double) * (size_t)n);
            double kn = fmin(jump * kj, k);
            int it = 0;
            seabed_stage_stiffness(s, kn, lf);
            gave_up = !patient;
            if (kn < k)
                rc = seabed_stage(s, lf, tol, patient ? first_cap : SEABED_STAGE_ITERATIONS,
                                  &gave_up, &it, residual, why, whylen);
            else
                rc = mf_solver_newton(s, lf, &it, residual, why, whylen);
            *iterations += it;
            if (rc == MF_OK) {
                kj = kn;
                patient = 0;
                if (it <= SEABED_QUICK_STAGE) jump = fmin(10 * jump, SEABED_JUMP_MAX);
                continue;
            }
            /* Again from the last stage: the same one as patiently as a step when it gave up on
             * a cycle, else (Newton failed: the same start would fail the same way) a smaller
             * jump, while that makes a different stage. */
            if (rc == MF_ENOMEM || rc == MF_ESINGULAR) break;
            if (!gave_up || kn >= k) { /* failed as patiently as a step (the model's stiffness) */
                jump = sqrt(jump);
                if (!(jump > 3.0) || !(jump * kj < kn)) break;
            }
            patient = 1;
            memcpy(s->U, Uk, sizeof(double) * (size_t)n);
            rc = MF_OK;
        }
        if (rc != MF_OK) {
            size_t len = strlen(why);
            snprintf(why + len, whylen - len,
                     " (seabed stiffness continuation, from k = %.3g of %.3g)", kj, k);
        }
    }
    free(Uk);
    mf_problem_seabed_stiffness(&s->p, k);
    return rc;
}

/* Whether the analytic start is the line's own laid catenary: one uniform span between its ends,
 * nothing on it (no attachment, point load, segment, further load or current). */
static int plain_line(const mf_model *m)
{
    const mf_current *u = &m->env.current;
    const double *q = m->rod.load.uniform;
    return m->nattach == 0 && m->npoint == 0 && m->nprop == 1 && m->rod.load.n == 0 &&
           q[0] == 0.0 && q[1] == 0.0 && q[2] == 0.0 && u->n == 0 && u->uniform[0] == 0.0 &&
           u->uniform[1] == 0.0 && u->uniform[2] == 0.0;
}

/* The laid line's predictor (issue 14, item 4; docs/accuracy.md "Touchdowns"). A load step or a
 * stage's sub-step that starts from the last converged state keeps its contact set, while what
 * the step changes is mostly where the line lifts off: a fairlead moved 1 m out lifts about a
 * metre of line, which Newton's first correction, the resting points held by the bed's
 * stiffness, takes as a metre of stretch instead (a hundredfold tension), and the stiff bed
 * then needs the continuation. The analytic start (the laid catenary with its touchdown solved
 * on the nodes, initial.c and seabed_profile.c) knows how the touchdown moves: the predictor is
 * that start of the step's own state, or (below: on a line the start describes less well) the
 * converged state plus the change of that start between the two states of the step, which
 * carries along what the nodes add to the analytic shape. Newton failing from it, the stepper
 * tries the converged state again (path.c). */
/* The analytic start of the model in force at lf (allocated), or NULL. A plain line's comes
 * without its touchdown's profile (the predictor solves that from the converged state's
 * pattern), and one value past the unknowns, its touchdown (NAN when it hangs free). */
static double *analytic_start(mf_solver *s, double lf)
{
    const mf_model *m = s->m;
    if (!m->seabed.present || s->p.friction > 0.0 || !(lf > 0.0) ||
        mf_initial_resolve(m) != MF_INITIAL_CATENARY)
        return NULL;
    int n = s->p.lay.ndof, plain = plain_line(m);
    double *C = malloc(sizeof(double) * (size_t)(n + 1));
    /* The catenary alone: on a problem whose seabed is soft the profile declines (initial.h).
     * Its touchdown, a bending rod's from its laid rod (seabed_rod.h): the one kept from the
     * last start when that solved the same (a step's converged state is the step before's). */
    mf_problem q = s->p;
    if (plain) q.seabed_k = 0.0;
    double td = NAN;
    if (C && mf_initial_catenary_laid(&q, m, lf, C, &td, &s->laid_rod) != MF_OK) {
        free(C);
        return NULL;
    }
    if (C) C[n] = plain ? td : NAN;
    return C;
}

double *mf_path_seabed_shape(mf_solver *s, double lf)
{
    return analytic_start(s, lf);
}

/* Whether a plain line's step keeps its touchdown where the converged state has it: in the same
 * interval of the nodes, moved less than TOUCHDOWN_STILL of it (the static load steps of the
 * laid line, whose touchdown moves 8.5 mm a step: 0.23 % of the interval on 41 nodes, 0.45 % on
 * 81, 0.68 % on 121). The converged state then holds the step's discrete contact pattern, and
 * Newton from it takes 3 iterations on 41 and 81 nodes (2 from the fresh start), where the
 * fresh start's profile (a continuation of about 16 dense iterations: the warm start from the
 * last profile fails there) cost more than the solve. On finer nodes, where the same move is a
 * larger share of the interval, the converged state took 4 and 5 (121, 161) and 10 (241). */
#define TOUCHDOWN_STILL 0.005
static int touchdown_still(const mf_solver *s, double td_before, double td)
{
    const mf_basis *b = s->p.basis;
    if (!(td == td) || !(td_before == td_before)) return 0;
    int jt = mf_initial_touchdown_node(b, td);
    return jt == mf_initial_touchdown_node(b, td_before) &&
           fabs(td - td_before) < TOUCHDOWN_STILL * (b->node_s[jt + 1] - b->node_s[jt]);
}

int mf_path_seabed_predict(mf_solver *s, double lf, const double *before)
{
    int n = s->p.lay.ndof, plain = plain_line(s->m), its = 0;
    /* Not the first step of a warm start: its `before` is the start of the model in force (the
     * state came from another model's solve), so its touchdown says nothing of the state's. */
    int from_own = !(s->warm && s->nstep == 0);
    if (before && plain && from_own &&
        touchdown_still(s, before[n], mf_initial_laid_touchdown(s->m, lf, &s->laid_rod)))
        return MF_RETRY; /* from the converged state */
    double *fresh = before ? analytic_start(s, lf) : NULL;
    if (!fresh) return MF_RETRY;
    /* A plain line's touchdown profile from the last one (seabed_profile.c): Newton at the
     * bed's stiffness, where the continuation from the soft bed took 16 to 22 iterations. It
     * serves when it was the profile of the converged state's start (the same touchdown),
     * not one left by an earlier run of the solver. */
    mf_seabed_pattern *pat = &s->seabed_pattern;
    if (!(pat->td == before[n])) pat->n = 0;
    if (plain && fresh[n] == fresh[n])
        mf_initial_seabed_profile_from(&s->p, lf, fresh[n], pat, fresh, &its);
    double *moved = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    int rc = moved ? MF_OK : MF_RETRY;
    for (int i = 0; i < n && rc == MF_OK; i++) {
        moved[i] = s->U[i] + (fresh[i] - before[i]);
        if (!isfinite(moved[i])) rc = MF_RETRY;
    }
    /* On a plain line the analytic start itself: where the touchdown crosses a node, the
     * converged state's discrete pattern moved by the start's change sits an interval off (41
     * nodes took 19 to 38 iterations in half the stage's steps from it, 2 or 3 from the fresh
     * start; the bending rod on 41 and 121 nodes 25 to 30 in a few steps, 3 from it). A line
     * the start describes less well (a snag, a buoyed segment) takes, of the two, the start of
     * smaller residual. */
    double r_fresh = INFINITY, r_moved = INFINITY;
    if (plain) { /* no choice to make: Newton's first evaluation checks it */
        r_fresh = 0.0;
        for (int i = 0; i < n; i++)
            if (!isfinite(fresh[i])) r_fresh = INFINITY;
    } else if (rc == MF_OK && mf_newton_evaluate(s->nw, &s->p, fresh, lf, NULL) == MF_OK) {
        r_fresh = s->nw->norm;
    }
    if (rc == MF_OK && !plain && mf_newton_evaluate(s->nw, &s->p, moved, lf, NULL) == MF_OK)
        r_moved = s->nw->norm;
    if (rc == MF_OK && (isfinite(r_fresh) || isfinite(r_moved)))
        memcpy(s->U, r_fresh < r_moved ? fresh : moved, sizeof(double) * (size_t)n);
    else
        rc = MF_RETRY;
    free(fresh);
    free(moved);
    return rc;
}
