/* A system's static stage by arc length (src/solver/system_arc.c, docs/systems.md "Arc length")
 * against the closed form of a von Mises truss: two rods (EI 1e5, EA 1e6, no weight) pinned at
 * anchors (-10, 0, 0) and (10, 0, 0) and at a free apex that starts unstressed at height 1,
 * pushed down by a dead load F. The rods stay straight (their Euler load, about 9800 N, is far
 * above their thrust), so the apex at height z balances
 *   F(z) = -2 EA (l/L - 1) z / l,   l = sqrt(100 + z^2),  L = sqrt(101),
 * which rises to a limit F* = 381.087 N at z* = 0.5764, falls to -F* at -z* and rises again: a
 * snap-through. Load control stops at the limit; arc length follows the whole path to the
 * inverted equilibrium of F = 1000 N, below the anchors; auto takes load control to the limit
 * and arc length from there, and marks the snap-through. */
#include "support.h"

#include "analytic/segcat.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double EA = 1e6, F_END = 1000.0, F_STATIC = 100.0;
enum { APEX_X = 3 * 2, APEX_Z = 3 * 2 + 2 }; /* the apex's x and z among q */

/* ---- the closed forms ----------------------------------------------------------------------
 * The force F(z) of the truss of half-span a and rods of length Lr, and its limit: the largest
 * over 0 < z < 1 (golden section to 1e-12 in z); the truss of the tests is a = 10, Lr = L. */
static double truss_force_of(double z, double a, double Lr)
{
    double l = sqrt(a * a + z * z);
    return -2.0 * EA * (l / Lr - 1.0) * z / l;
}

static double truss_force(double z)
{
    return truss_force_of(z, 10.0, sqrt(101.0));
}

static double truss_limit_of(double a, double Lr)
{
    double lo = 0.0, hi = 1.0, g = 0.5 * (sqrt(5.0) - 1.0);
    while (hi - lo > 1e-12) {
        double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
        if (truss_force_of(c, a, Lr) > truss_force_of(d, a, Lr)) hi = d; else lo = c;
    }
    return truss_force_of(0.5 * (lo + hi), a, Lr);
}

static double truss_limit(void)
{
    return truss_limit_of(10.0, sqrt(101.0));
}

/* The inverted truss's apex at F = 1000 N (bisection on F(z) = 1000 below -1). */
static double inverted_apex(void)
{
    double lo = -3.0, hi = -1.0;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (truss_force(mid) > F_END) lo = mid; else hi = mid;
    }
    return lo;
}

/* ---- the runs ------------------------------------------------------------------------------
 * Every test runs the truss: under `control`, the apex under a dead load of `force` N (none
 * when 0) or, with `spring`, hung from a third rod down to a point P (the last part of this
 * file), and a later stage of `steps` steps that sets `set` ("key: value, ...") when steps > 0. */
typedef struct {
    const char *control;
    double force;
    int spring, steps;
    const char *set;
} truss_run;

/* The system of yaml (with its --set overrides) run, its exit code in *rc. */
static mf_system *run_system(const char *yaml, int nset, const char *const *sets, int *rc)
{
    mf_model *m = mf_test_model(yaml, nset, sets);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    assert_non_null(y);
    *rc = mf_system_run(y, &err);
    mf_model_free(m);
    return y;
}

/* The run's system, its exit code in *rc. */
static mf_system *run_truss(truss_run r, int *rc)
{
    char yaml[3072], apex[64] = "";
    if (r.force != 0.0) snprintf(apex, sizeof apex, ", force: [0, 0, %g]", -r.force);
    int len = snprintf(yaml, sizeof yaml,
                       "points:\n"
                       "  left: {position: [-10, 0, 0], fixed: xyz}\n"
                       "  right: {position: [10, 0, 0], fixed: xyz}\n"
                       "  apex: {position: [0, 0, 1], fixed: y%s}\n"
                       "%s"
                       "lines:\n"
                       "  - name: a\n"
                       "    rod: {length: %.17g, EI: 1.0e5, EA: %g, weight: 0}\n"
                       "    ends: {start: {point: left}, end: {point: apex}}\n"
                       "  - name: b\n"
                       "    rod: {length: %.17g, EI: 1.0e5, EA: %g, weight: 0}\n"
                       "    ends: {start: {point: right}, end: {point: apex}}\n"
                       "%s"
                       "analysis: {control: %s}\n",
                       apex, r.spring ? "  P: {position: [0, 0, -9.5], fixed: xyz}\n" : "",
                       sqrt(101.0), EA, sqrt(101.0), EA,
                       r.spring ? "  - name: c\n"
                                  "    rod: {length: 10, EI: 10, EA: 3000, weight: 0}\n"
                                  "    ends: {start: {point: apex}, end: {point: P}}\n"
                                : "",
                       r.control);
    assert_true(len > 0 && (size_t)len < sizeof yaml);
    if (r.steps > 0)
        snprintf(yaml + len, sizeof yaml - (size_t)len, "stages:\n  - steps: %d\n    set: {%s}\n",
                 r.steps, r.set);
    return run_system(yaml, 0, NULL, rc);
}

/* The run r, which must exit `want` (its failure said if not). */
static mf_system *ran(truss_run r, int want)
{
    int rc;
    mf_system *y = run_truss(r, &rc);
    if (rc != want)
        print_error("under %s: exit %d (want %d): %s\n", r.control, rc, want, y->failure.reason);
    assert_int_equal(rc, want);
    return y;
}

/* The one snap-through of y, in stage `stage`: from a stable step there on the upright side to
 * a stable one inverted (*from the step before the limit). */
static const mf_sys_step *the_snap(const mf_system *y, int stage, const mf_sys_step **from)
{
    int snaps = 0, at = -1;
    for (int k = 0; k < y->nstep; k++)
        if (y->steps[k].snap_from > 0) {
            snaps++;
            at = k;
        }
    assert_int_equal(snaps, 1);
    const mf_sys_step *to = &y->steps[at];
    *from = &y->steps[to->snap_from - 1];
    assert_int_equal(to->stage, stage);
    assert_int_equal((*from)->stage, stage);
    assert_int_equal((*from)->stable, 1);
    assert_int_equal(to->stable, 1);
    assert_true((*from)->q[APEX_Z] > 0.0 && to->q[APEX_Z] < 0.0); /* over to the other side */
    return to;
}

/* ---- the static stage ---------------------------------------------------------------------- */

/* The truss under F = 1000 N in the static stage alone. */
static truss_run alone(const char *control)
{
    return (truss_run){control, F_END, 0, 0, NULL};
}

/* The whole path of y against the closed form: every step's load within 1e-8 of F(z), the
 * stability flags where dF/dz says, up to the limit and down to the other one, and the end on
 * the inverted truss. */
static void check_path(const mf_system *y, const char *how)
{
    double worst = 0.0, top = -INFINITY, bottom = INFINITY, z_end = inverted_apex();
    int unstable = 0, wrong_stability = 0;
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        double z = st->q[APEX_Z], F = st->load_factor * F_END;
        worst = fmax(worst, fabs(F - truss_force(z)) / F_END);
        if (z > 0.0) top = fmax(top, F); /* the first limit, before the snap */
        bottom = fmin(bottom, F);
        /* Stable exactly where dF/dz > 0 (away from the limit points, where the sign turns). */
        double dF = truss_force(z + 1e-6) - truss_force(z - 1e-6);
        if (fabs(fabs(z) - 0.5764) > 0.01 && (st->stable == 1) != (dF < 0.0)) wrong_stability++;
        unstable += st->stable == 0;
    }
    const mf_sys_step *end = &y->steps[y->nstep - 1];
    print_message("truss by %s: %d steps (%d unstable), the load %.3f .. %.3f N (limit "
                  "+-381.087), worst |F - F(z)| %.2e of F, apex at %.10f (closed form %.10f)\n",
                  how, y->nstep, unstable, top, bottom, worst, end->q[APEX_Z], z_end);
    assert_true(worst <= 1e-8);
    assert_int_equal(wrong_stability, 0);
    assert_true(unstable >= 3);
    assert_true(top <= 381.0872 && top >= 0.98 * 381.087); /* up to the limit, never past it */
    assert_true(bottom <= -0.98 * 381.087);                /* and down to the other one */
    mf_assert_close(end->load_factor, 1.0, 0.0, "the last step at the full load");
    assert_int_equal(end->stable, 1);
    mf_assert_rel(end->q[APEX_Z], z_end, 1e-8, 1.0, "the inverted truss's apex");
}

static void arc_length_should_follow_the_truss_through_its_snap(void **state)
{
    (void)state;
    mf_system *y = ran(alone("arc_length"), MF_OK);
    check_path(y, "arc length");
    mf_system_free(y);
}

/* Under auto (the default), load control up to the limit, then arc length from the last state
 * it converged (recorded, stable, within the last sub-step of the limit: its load factor within
 * 1/1024 of a step below F* / 1000), the same path on, and the snap-through marked on the first
 * stable step past the limit's load on the inverted branch. */
static void auto_should_snap_through_by_arc_length(void **state)
{
    (void)state;
    mf_system *y = ran(alone("auto"), MF_OK);
    check_path(y, "auto");
    const double limit = 381.0871 / F_END; /* F(z*) at z* = 0.5764 */
    const mf_sys_step *from, *to = the_snap(y, 0, &from);
    print_message("auto: snap-through at load factor %.8f (F*/F %.8f) from step %d (z %.4f) "
                  "to step %d (z %.4f, load factor %.4f)\n",
                  to->snap_load_factor, limit, to->snap_from, from->q[APEX_Z],
                  (int)(to - y->steps) + 1, to->q[APEX_Z], to->load_factor);
    assert_true(to->load_factor >= to->snap_load_factor);
    mf_assert_close(to->snap_load_factor, from->load_factor, 0.0, "the limit's load factor");
    assert_true(to->snap_load_factor <= limit + 1e-9);
    assert_true(to->snap_load_factor >= limit - 1.0 / (1024.0 * 10.0)); /* 10 load steps */
    mf_system_free(y);
}

/* Load control cannot pass the limit: it stops there, honestly (exit 2), its steps kept. */
static void load_control_should_stop_at_the_limit(void **state)
{
    (void)state;
    mf_system *y = ran(alone("load"), MF_ENOCONVERGE);
    assert_false(y->converged);
    for (int k = 0; k < y->nstep; k++)
        assert_true(y->steps[k].load_factor * F_END <= 381.0872);
    print_message("truss by load control: %d steps, stopped at load factor %.3g: %s\n", y->nstep,
                  y->failure.load_factor, y->failure.reason);
    mf_system_free(y);
}

/* ---- a later stage of loads ----------------------------------------------------------------
 * The same truss with 100 N on the apex in the static stage and a stage that raises it to
 * 1000 N in `steps` steps: the stage parameter tau is the unknown of arc length there, the apex
 * load 100 + 900 tau. */

static truss_run staged(const char *control, int steps, const char *set)
{
    return (truss_run){control, F_STATIC, 0, steps, set};
}

static const char RAISE[] = "points.apex.force: [0, 0, -1000]";

/* The apex load at step k: the static stage's load factor of 100 N, then 100 + 900 tau. */
static double staged_load(const mf_sys_step *st)
{
    return st->stage == 0 ? st->load_factor * F_STATIC
                          : F_STATIC + st->stage_parameter * (F_END - F_STATIC);
}

/* The staged path against F(z): every step within 1e-8 of F_END, the stage's parameter falling
 * somewhere and its load factor 1, the end at tau = 1 on the inverted truss; *top the largest
 * load before the snap. */
static void check_staged_path(const mf_system *y, const char *how, double *top)
{
    int falls = 0, unstable = 0;
    double worst = 0.0, Fstar = truss_limit();
    *top = -INFINITY;
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        double z = st->q[APEX_Z], F = staged_load(st);
        worst = fmax(worst, fabs(F - truss_force(z)) / F_END);
        if (z > 0.0) *top = fmax(*top, F);
        unstable += st->stable == 0;
        if (st->stage == 1) {
            mf_assert_close(st->load_factor, 1.0, 0.0, "a later stage's load factor");
            falls += k > 0 && st->stage_parameter < y->steps[k - 1].stage_parameter;
        }
    }
    const mf_sys_step *end = &y->steps[y->nstep - 1];
    print_message("staged truss by %s: %d steps (%d unstable, tau falling at %d), largest load "
                  "before the snap %.6f N (F* %.6f), worst |F - F(z)| %.2e of F, apex at %.10f "
                  "(closed form %.10f)\n",
                  how, y->nstep, unstable, falls, *top, Fstar, worst, end->q[APEX_Z],
                  inverted_apex());
    assert_true(worst <= 1e-8);
    assert_true(falls >= 1 && unstable >= 3);
    assert_true(*top <= Fstar * (1.0 + 1e-9));
    assert_int_equal(end->stage, 1);
    mf_assert_close(end->stage_parameter, 1.0, 0.0, "the stage's end");
    assert_int_equal(end->stable, 1);
    mf_assert_rel(end->q[APEX_Z], inverted_apex(), 1e-8, 1.0, "the inverted truss's apex");
}

static void arc_length_should_follow_a_later_stage_of_loads(void **state)
{
    (void)state;
    mf_system *y = ran(staged("arc_length", 10, RAISE), MF_OK);
    double top;
    check_staged_path(y, "arc length", &top);
    assert_true(top >= 0.95 * truss_limit()); /* up to the limit, over it on the path */
    mf_system_free(y);
}

/* Under auto, load control in the stage up to its limit, then arc length: one snap-through, in
 * stage 1, its limit (the stage parameter load control last converged at, 40 stage steps)
 * within 1e-4 of F* and not past it, from a stable step on the upright side to one inverted. */
static void auto_should_snap_through_in_a_later_stage(void **state)
{
    (void)state;
    mf_system *y = ran(staged("auto", 40, RAISE), MF_OK);
    double top;
    check_staged_path(y, "auto", &top);
    const mf_sys_step *from, *to = the_snap(y, 1, &from);
    double Fsnap = F_STATIC + to->snap_load_factor * (F_END - F_STATIC), Fstar = truss_limit();
    print_message("auto, stage 1: snap-through at stage parameter %.8f (%.6f N, F* %.6f N, "
                  "%.2e below) from stage %d step %d (z %.4f) to stage %d step %d (z %.4f)\n",
                  to->snap_load_factor, Fsnap, Fstar, (Fstar - Fsnap) / Fstar, from->stage,
                  from->step, from->q[APEX_Z], to->stage, to->step, to->q[APEX_Z]);
    mf_assert_close(to->snap_load_factor, from->stage_parameter, 0.0, "the limit's parameter");
    assert_true(to->stage_parameter >= to->snap_load_factor);
    assert_true(Fsnap <= Fstar * (1.0 + 1e-9) && Fsnap >= Fstar * (1.0 - 1e-4));
    mf_system_free(y);
}

/* Load control in the stage stops at its limit (exit 2), as in the static stage. */
static void load_control_should_stop_at_a_later_stage_limit(void **state)
{
    (void)state;
    mf_system *y = ran(staged("load", 10, RAISE), MF_ENOCONVERGE);
    assert_int_equal(y->failure.stage, 1);
    for (int k = 0; k < y->nstep; k++)
        assert_true(staged_load(&y->steps[k]) <= truss_limit() * (1.0 + 1e-9));
    print_message("staged truss by load control: %d steps, stopped at stage %d step %d: %s\n",
                  y->nstep, y->failure.stage, y->failure.step, y->failure.reason);
    mf_system_free(y);
}

/* The stage parameter where the limit of the truss made by (a(tau), Lr(tau)) falls to 100 N. */
static double limit_parameter(double a0, double da, double L0, double dL)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        if (truss_limit_of(a0 + da * mid, L0 + dL * mid) > F_STATIC) lo = mid; else hi = mid;
    }
    return lo;
}

/* Where a stage that changes the truss under 100 N ended under auto: exit 2 in stage 1,
 * limit_point, the reason saying `why`, and load control's last converged parameter within
 * 1/1024 of a stage step (10 steps) below the closed form's tau* and not past it. */
static void assert_stopped_at_the_limit(const mf_system *y, int rc, double tau_star,
                                        const char *why)
{
    assert_int_equal(rc, MF_ENOCONVERGE);
    assert_int_equal(y->failure.stage, 1);
    assert_string_equal(y->failure.kind, "limit_point");
    assert_non_null(strstr(y->failure.reason, why));
    assert_true(y->fail_parameter <= tau_star + 1e-9 &&
                y->fail_parameter >= tau_star - 0.1 / 1024.0);
}

/* A stage that moves the right anchor out by 8 cm under 100 N: the truss flattens (its rise
 * 1 m -> 0.445 m) and its limit falls below the load at tau* (the closed form's truss of
 * half-span 10 + 0.04 tau). Arc length follows the stage's path over the limit, the anchor
 * moving back in along it; but on this path the apex never comes over to the inverted side
 * (that equilibrium is on another branch): under auto the path goes back past the stage's
 * start by more than the stage, and the run stops there, limit_point (exit 2), every point of
 * the path recorded on the closed form's F(z; a(tau)) = 100 N, the limit where load control last
 * converged within 1/1024 of a stage step below tau*. */
static void auto_should_stop_where_a_stage_of_positions_leaves_its_path(void **state)
{
    (void)state;
    int rc;
    mf_system *y = run_truss(staged("auto", 10, "points.right.position: [10.08, 0, 0]"), &rc);
    double tau_star = limit_parameter(10.0, 0.04, sqrt(101.0), 0.0), worst = 0.0, low = 1.0;
    int falls = 0;
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        if (st->stage != 1) continue;
        double tau = st->stage_parameter, z = st->q[APEX_Z];
        worst = fmax(worst, fabs(truss_force_of(z, 10.0 + 0.04 * tau, sqrt(101.0)) - F_STATIC) /
                                F_END);
        worst = fmax(worst, fabs(st->q[APEX_X] - 0.04 * tau) / 10.0); /* the apex mid-span */
        low = fmin(low, tau);
        falls += st->stage_parameter < y->steps[k - 1].stage_parameter;
    }
    print_message("anchor moved out under auto: exit %d, %d steps (tau falling at %d, down to "
                  "%.3f), worst |F(z; a) - 100 N| %.2e of F, load control's last at %.8f (the "
                  "closed form's limit %.8f); %s: %s\n",
                  rc, y->nstep, falls, low, worst, y->fail_parameter, tau_star,
                  y->failure.kind ? y->failure.kind : "-", y->failure.reason);
    assert_stopped_at_the_limit(y, rc, tau_star, "finds no stable equilibrium on the path");
    assert_true(worst <= 1e-8);
    assert_true(falls >= 3 && low >= -1.0 && low < 0.0);
    mf_system_free(y);
}

/* ---- a pay-in: a stage of the lines' keys --------------------------------------------------
 * A stage that pays both rods in from sqrt(101) to 10.01 m (lines.N.rod.length: each line's
 * node set is rebuilt at every stage parameter), the truss flattening, its apex load held at
 * 100 N or raised to 1000 N with it. Arc length follows it (system_arc.c tau_linear: the model
 * put in force at each corrected tau, dG/dtau a central difference with the lines balanced);
 * the closed form is the truss of rods Lr(tau) = sqrt(101) + (10.01 - sqrt(101)) tau. Every
 * point is compared with F(z; Lr(tau)) = the apex load, within 1e-8 of F_END, the apex at
 * mid-span. */
static const char PAY_IN[] = "lines.0.rod.length: 10.01, lines.1.rod.length: 10.01";
static const char PAY_IN_RAISE[] =
    "lines.0.rod.length: 10.01, lines.1.rod.length: 10.01, points.apex.force: [0, 0, -1000]";

typedef struct {
    int falls, unstable;
    double worst, low, top, top_upright;
} pay_in;

/* The stage's points of y against the closed form, the apex load F0 + (F1 - F0) tau. */
static pay_in check_pay_in(const mf_system *y, double F1)
{
    pay_in p = {0, 0, 0.0, 1.0, -INFINITY, -INFINITY};
    double dL = 10.01 - sqrt(101.0);
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        if (st->stage != 1) continue;
        double tau = st->stage_parameter, z = st->q[APEX_Z];
        double F = F_STATIC + tau * (F1 - F_STATIC);
        p.worst = fmax(p.worst, fabs(truss_force_of(z, 10.0, sqrt(101.0) + dL * tau) - F) / F_END);
        p.worst = fmax(p.worst, fabs(st->q[APEX_X]) / 10.0); /* the apex at mid-span */
        p.low = fmin(p.low, tau);
        p.top = fmax(p.top, tau);
        if (z > 0.0) p.top_upright = fmax(p.top_upright, tau);
        p.unstable += st->stable == 0;
        p.falls += st->stage_parameter < y->steps[k - 1].stage_parameter;
    }
    return p;
}

/* Under 100 N the limit falls below the load at tau*: auto hands it to arc length, which follows
 * the path over the limit (the rods paid out again along it, the apex falling); as with the
 * anchor moved out the apex never comes over to the inverted side on this path, so the path
 * goes back past the stage's start by more than the stage and the run stops there, limit_point
 * (exit 2), load control's last within 1/1024 of a stage step below tau*, no point past it. */
static void auto_should_follow_a_pay_in_over_its_limit(void **state)
{
    (void)state;
    int rc;
    mf_system *y = run_truss(staged("auto", 10, PAY_IN), &rc);
    double tau_star = limit_parameter(10.0, 0.0, sqrt(101.0), 10.01 - sqrt(101.0));
    pay_in p = check_pay_in(y, F_STATIC);
    print_message("rods paid in under auto: exit %d, %d steps (%d unstable, tau falling at %d, up "
                  "to %.8f, down to %.3f), worst |F(z; Lr) - 100 N| %.2e of F, load control's "
                  "last at %.8f (the closed form's limit %.8f); %s: %s\n",
                  rc, y->nstep, p.unstable, p.falls, p.top, p.low, p.worst, y->fail_parameter,
                  tau_star, y->failure.kind ? y->failure.kind : "-", y->failure.reason);
    assert_stopped_at_the_limit(y, rc, tau_star, "finds no stable equilibrium on the path");
    assert_true(p.worst <= 1e-8);
    assert_true(p.top <= tau_star + 1e-9);
    assert_true(p.falls >= 3 && p.unstable >= 3 && p.low >= -1.0 && p.low < 0.0);
    mf_system_free(y);
}

/* The inverted truss's apex under F with rods of Lr (bisection on F(z) = F below -1). */
static double inverted_apex_of(double Lr, double F)
{
    double lo = -3.0, hi = -1.0;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (truss_force_of(mid, 10.0, Lr) > F) lo = mid; else hi = mid;
    }
    return lo;
}

/* The stage parameter where the limit of the truss of rods Lr(tau) falls to the rising load
 * 100 + 900 tau (bisection). */
static double rising_limit_parameter(void)
{
    double lo = 0.0, hi = 1.0, dL = 10.01 - sqrt(101.0);
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        if (truss_limit_of(10.0, sqrt(101.0) + dL * mid) > F_STATIC + (F_END - F_STATIC) * mid)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Raised to 1000 N as the rods are paid in (the closed form's limit at tau* = 0.2104, no upright
 * point past it, under auto load control's last within 1/1024 of a step below it): under
 * arc_length the path
 * over the limit goes back to tau = -1.3 before it turns, comes round to the inverted side and
 * on to the stage's end: every point on the closed form, unstable points between, the end at
 * tau = 1 stable on the closed form's inverted apex (rods of 10.01 m under 1000 N) within 1e-8
 * m, exit 0, one snap-through from the upright side. Under auto the same path is given up where
 * it goes back past tau = -1 (docs/stability.md, *auto and snap-through*): limit_point, exit 2,
 * its points on the closed form. */
static void arc_length_should_follow_a_pay_in_under_a_rising_load(void **state)
{
    (void)state;
    static const char *const controls[] = {"arc_length", "auto"};
    double z_end = inverted_apex_of(10.01, F_END), tau_star = rising_limit_parameter();
    print_message("closed form: limit at tau* = %.10f\n", tau_star);
    for (int c = 0; c < 2; c++) {
        mf_system *y = ran(staged(controls[c], 10, PAY_IN_RAISE), c ? MF_ENOCONVERGE : MF_OK);
        pay_in p = check_pay_in(y, F_END);
        const mf_sys_step *end = &y->steps[y->nstep - 1];
        int snaps = 0;
        for (int k = 0; k < y->nstep; k++)
            snaps += y->steps[k].snap_from > 0;
        print_message("rods paid in under a rising load, %s: %d steps (%d unstable, tau falling at "
                      "%d, upright up to %.8f, down to %.3f), worst |F(z; Lr) - F| %.2e of F, %d "
                      "snap-through, last apex at %.10f (closed form at the end %.10f)\n",
                      controls[c], y->nstep, p.unstable, p.falls, p.top_upright, p.low, p.worst,
                      snaps, end->q[APEX_Z], z_end);
        assert_true(p.worst <= 1e-8);
        assert_true(p.falls >= 3 && p.unstable >= 3);
        assert_true(p.top_upright <= tau_star + 1e-9 && p.top_upright > tau_star - 0.1);
        if (c == 1) {
            assert_stopped_at_the_limit(y, MF_ENOCONVERGE, tau_star,
                                        "finds no stable equilibrium on the path");
            assert_true(p.low >= -1.0);
            mf_system_free(y);
            continue;
        }
        assert_true(p.low < -1.0);
        assert_int_equal(end->stage, 1);
        mf_assert_close(end->stage_parameter, 1.0, 0.0, "the stage's end");
        assert_int_equal(end->stable, 1);
        mf_assert_close(end->q[APEX_Z], z_end, 1e-8, "the inverted truss's apex");
        assert_int_equal(snaps, 1);
        mf_system_free(y);
    }
}

/* ---- a snap-through under prescribed motion -------------------------------------------------
 * The truss's apex hung from a soft spring, a third rod c (10 m, EA 3000 N: 300 N/m, less than
 * the truss's negative stiffness at the top, 993 N/m) down to a point P that a stage lowers from
 * -9.5 (c stretched by 0.5 m: the static stage balances the truss under its 150 N or so) to
 * -15.5 in 20 steps: P(tau) = -9.5 - 6 tau. (An unloaded start, P at -9, does not converge: with
 * no force anywhere the system's residual scale is 1 N, below what the lines resolve.) The apex
 * at z balances
 *   F(z) = EA_c ((z - P) / 10 - 1),  so  P(z) = z - 10 - F(z) / 300,
 * which falls with z, turns where F'(z) = 300 N/m (a limit of the prescribed motion), rises,
 * and turns again: a snap-through that displacement control through a soft spring makes, on one
 * connected path that arc length follows from P's start to its end, the truss inverted. */
static truss_run spring(const char *control)
{
    return (truss_run){control, 0.0, 1, 20, "points.P.position: [0, 0, -15.5]"};
}

static double spring_P(double z)
{
    return z - 10.0 - truss_force(z) / 300.0;
}

/* The closed form's first limit of P: where dP/dz = 0 on the upright side, 0 < z < z*
 * (bisection on the central difference of F), and the end: P(z) = -15.5 below the anchors. */
static void spring_closed_form(double *tau_star, double *z_end)
{
    double lo = 0.0, hi = 0.5764;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi), h = 1e-6;
        double dP = (spring_P(mid + h) - spring_P(mid - h)) / (2 * h);
        if (dP < 0.0) lo = mid; else hi = mid; /* dP/dz < 0 nearer 0, where F' > 300 */
    }
    *tau_star = (spring_P(0.5 * (lo + hi)) + 9.5) / -6.0;
    lo = -3.0, hi = -0.6;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (spring_P(mid) < -15.5) lo = mid; else hi = mid;
    }
    *z_end = 0.5 * (lo + hi);
}

/* The spring's path: every step's P on the closed form's P(z), within 1e-8 of the span; tau
 * falling somewhere; the end at tau = 1 on the inverted truss; *top the largest tau before the
 * snap. */
static void check_spring_path(const mf_system *y, const char *how, double *top)
{
    double tau_star, z_end, worst = 0.0;
    spring_closed_form(&tau_star, &z_end);
    int falls = 0, unstable = 0;
    *top = -INFINITY;
    for (int k = 0; k < y->nstep; k++) {
        const mf_sys_step *st = &y->steps[k];
        if (st->stage != 1) continue;
        double tau = st->stage_parameter, z = st->q[APEX_Z];
        worst = fmax(worst, fabs(spring_P(z) - (-9.5 - 6.0 * tau)) / 20.0);
        if (z > 0.0) *top = fmax(*top, tau);
        falls += tau < y->steps[k - 1].stage_parameter;
        unstable += st->stable == 0;
    }
    const mf_sys_step *end = &y->steps[y->nstep - 1];
    print_message("spring-driven truss by %s: %d steps (%d unstable, tau falling at %d), largest "
                  "tau before the snap %.8f (closed form's limit %.8f), worst |P - P(z)| %.2e of "
                  "the span, apex at %.10f (closed form %.10f)\n",
                  how, y->nstep, unstable, falls, *top, tau_star, worst, end->q[APEX_Z], z_end);
    assert_true(worst <= 1e-8);
    assert_true(falls >= 1 && unstable >= 1);
    assert_true(*top <= tau_star + 1e-9);
    assert_int_equal(end->stage, 1);
    mf_assert_close(end->stage_parameter, 1.0, 0.0, "the stage's end");
    assert_int_equal(end->stable, 1);
    mf_assert_rel(end->q[APEX_Z], z_end, 1e-8, 1.0, "the inverted truss's apex");
}

static void arc_length_should_follow_a_snap_through_under_prescribed_motion(void **state)
{
    (void)state;
    mf_system *y = ran(spring("arc_length"), MF_OK);
    double top;
    check_spring_path(y, "arc length", &top);
    mf_system_free(y);
}

/* Under auto: load control up to the limit of P's motion, arc length over it, one snap-through
 * record, its stage parameter within 1e-4 of the closed form's limit and not past it. */
static void auto_should_snap_through_under_prescribed_motion(void **state)
{
    (void)state;
    mf_system *y = ran(spring("auto"), MF_OK);
    double top, tau_star, z_end;
    check_spring_path(y, "auto", &top);
    spring_closed_form(&tau_star, &z_end);
    const mf_sys_step *from, *to = the_snap(y, 1, &from);
    print_message("auto, spring: snap-through at stage parameter %.8f (closed form %.8f, %.2e "
                  "below) from stage %d step %d (z %.4f) to stage %d step %d (z %.4f)\n",
                  to->snap_load_factor, tau_star, tau_star - to->snap_load_factor, from->stage,
                  from->step, from->q[APEX_Z], to->stage, to->step, to->q[APEX_Z]);
    assert_true(to->snap_load_factor <= tau_star + 1e-9 &&
                to->snap_load_factor >= tau_star - 1e-4);
    mf_system_free(y);
}

/* ---- heavy catenaries ----------------------------------------------------------------------
 * Systems whose points and bodies move far under the lines' weights from where the model puts
 * them: the static stage by arc length against load control (the same equilibria: the lines
 * are elastic, the seabed frictionless), positions to 1e-8 of the longest line, angles to 1e-8,
 * every line's end forces to 1e-8 of their size. The buoy's weight and buoyancy do not grow
 * with the load factor (there is no applied force): its path is the one point where load
 * control's first step puts it, 47 m below its start, and every step must stay there. */

/* A line of chain (300 m, 1100 N/m) and rope (250 m, 60 N/m) from an anchor at the origin to a
 * fairlead at (480, 0, 120), joined at a free buoy of 2 t and 9 m^3 started at (260, 0, 40) (the
 * model of tests/test_system.c); solved under `control` with `stage` (a stages section, or ""),
 * its exit code in *rc. buoy(): with none, and it must converge. */
static mf_system *buoy_staged(const char *control, const char *stage, int *rc)
{
    size_t n = strlen(stage) + 2048;
    char *yaml = malloc(n);
    assert_non_null(yaml);
    snprintf(yaml, n,
             "points:\n"
             "  anchor: {position: [0, 0, 0], fixed: xyz}\n"
             "  fairlead: {position: [480, 0, 120], fixed: xyz}\n"
             "  buoy: {position: [260, 0, 40], mass: 2000, volume: 9}\n"
             "lines:\n"
             "  - name: chain\n"
             "    rod: {segments: [{length: 300, EA: 6.0e8, EI: 0, weight: 1100}]}\n"
             "    ends: {start: {point: anchor}, end: {point: buoy}}\n"
             "    discretization: {nodes: 41}\n"
             "  - name: rope\n"
             "    rod: {segments: [{length: 250, EA: 5.0e7, EI: 0, weight: 60}]}\n"
             "    ends: {start: {point: buoy}, end: {point: fairlead}}\n"
             "    discretization: {nodes: 41}\n"
             "analysis: {control: %s}\n%s",
             control, stage);
    mf_system *y = run_system(yaml, 0, NULL, rc);
    free(yaml);
    return y;
}

static mf_system *buoy(const char *control)
{
    int rc;
    mf_system *y = buoy_staged(control, "", &rc);
    if (rc != MF_OK) print_error("buoy under %s: %s\n", control, y->failure.reason);
    assert_int_equal(rc, MF_OK);
    return y;
}

/* The three-leg spread of tests/support.c (legs of 850 m, 1300 N/m, laid on the seabed; the
 * platform free, pushed by 1.5 MN, 0.4 MN and 8 MN m) under `control`, the platform's force
 * times `scale`. */
static mf_system *spread(const char *control, double scale)
{
    char yaml[8192], force[160];
    static const double ORIGIN[6] = {0, 0, 0, 0, 0, 0};
    mf_test_spread(yaml, sizeof yaml, ORIGIN, NULL, NULL, 41, 0);
    size_t len = strlen(yaml);
    snprintf(yaml + len, sizeof yaml - len, "analysis: {control: %s}\n", control);
    snprintf(force, sizeof force, "bodies.platform.force=[%.17g, %.17g, 0, 0, 0, %.17g]",
             1.5e6 * scale, 0.4e6 * scale, 8.0e6 * scale);
    const char *sets[1] = {force};
    int rc;
    mf_system *y = run_system(yaml, 1, sets, &rc);
    if (rc != MF_OK) print_error("spread under %s: %s\n", control, y->failure.reason);
    assert_int_equal(rc, MF_OK);
    return y;
}

/* Step a of system y against step b of system z (the same model): every coordinate (a body's
 * angles, the last three of its six, to tol; the rest to tol of L) and every line's end forces
 * (tol of the largest component at that end). */
static void same_state_to(const mf_system *y, const mf_sys_step *a, const mf_system *z,
                          const mf_sys_step *b, double L, double tol, const char *what)
{
    char where[160];
    assert_int_equal(y->nq, z->nq);
    for (int i = 0; i < y->nq; i++) {
        int angle = 0;
        for (int k = 0; k < y->nbody; k++)
            angle |= i >= 3 * y->npt + 6 * k + 3 && i < 3 * y->npt + 6 * k + 6;
        snprintf(where, sizeof where, "%s: coordinate %d", what, i);
        mf_assert_close(a->q[i], b->q[i], angle ? tol : tol * L, where);
    }
    for (int l = 0; l < y->nline; l++)
        for (int e = 0; e < 2; e++) {
            const double *fa = a->end_force[l][e], *fb = b->end_force[l][e];
            double size = fmax(fabs(fb[0]), fmax(fabs(fb[1]), fabs(fb[2])));
            for (int j = 0; j < 3; j++) {
                snprintf(where, sizeof where, "%s: line %d end %d force %d", what, l, e, j);
                mf_assert_close(fa[j], fb[j], tol * size, where);
            }
        }
}

static void same_state(const mf_system *y, const mf_sys_step *a, const mf_system *z,
                       const mf_sys_step *b, double L, const char *what)
{
    same_state_to(y, a, z, b, L, 1e-8, what);
}

/* The buoy by arc length: every step where load control puts it, the last at load factor 1,
 * and the buoy where the piecewise elastic catenary puts the joint (tests/test_system.c). */
static void arc_length_should_hold_the_buoy_where_load_control_puts_it(void **state)
{
    (void)state;
    mf_system *y = buoy("arc_length"), *z = buoy("load");
    const mf_sys_step *ref = &z->steps[z->nstep - 1], *fin = &y->steps[y->nstep - 1];
    assert_true(y->nstep >= 2);
    assert_int_equal(fin->stage, 0);
    mf_assert_close(fin->load_factor, 1.0, 0.0, "the last step's load factor");
    for (int k = 0; k < y->nstep; k++) {
        char what[64];
        snprintf(what, sizeof what, "arc length step %d", k + 1);
        same_state(y, &y->steps[k], z, ref, 300.0, what);
        assert_int_equal(y->steps[k].stable, 1);
    }
    double L[2] = {300, 250}, w[2] = {1100, 60}, ea[2] = {6.0e8, 5.0e7};
    double s_pt[1] = {300}, F[1] = {(1025.0 * 9.0 - 2000.0) * 9.80665};
    mf_segcat_line line = {2, L, w, ea, 1, s_pt, F};
    mf_segcat c;
    double xb, zb, Tb;
    assert_int_equal(mf_segcat_solve(&line, 480.0, 120.0, &c), MF_OK);
    assert_int_equal(mf_segcat_eval(&line, &c, 300.0, &xb, &zb, &Tb), MF_OK);
    print_message("buoy by arc length: %d steps, %d iterations (load control: %d steps, %d "
                  "iterations), at (%.9f, %.9f) m; piecewise catenary (%.9f, %.9f)\n",
                  y->nstep, y->total_iterations, z->nstep, z->total_iterations, fin->q[6],
                  fin->q[8], xb, zb);
    /* No more steps or iterations than load control's (its path holds the buoy still). */
    assert_true(y->nstep <= z->nstep && y->total_iterations <= z->total_iterations);
    mf_assert_rel(fin->q[6], xb, 1e-8, 480.0, "buoy x against the piecewise catenary");
    mf_assert_rel(fin->q[8], zb, 1e-8, 480.0, "buoy z against the piecewise catenary");
    mf_assert_rel(hypot(fin->end_force[1][1][0], fin->end_force[1][1][2]), hypot(c.H, c.Vb),
                  1e-8, 1.0, "fairlead tension against the piecewise catenary");
    mf_system_free(y);
    mf_system_free(z);
}

/* The spread by arc length: every step as load control's of the platform's force times its
 * load factor (the seabed is frictionless: the equilibrium does not depend on the path), the
 * last at load factor 1, some between load control's own load factors; and in no more than 20
 * steps and 1.5 times load control's iterations (10 steps, 62 iterations). Before the tangent
 * predictor, the load step where the whole system's Newton fails on a laid leg and the first
 * step sized from the load step (system_arc.c), it took 42 steps and 240 iterations, its
 * corrector halving the step wherever a touchdown moved. */
static void arc_length_should_follow_the_spread_as_load_control(void **state)
{
    (void)state;
    mf_system *y = spread("arc_length", 1.0), *z = spread("load", 1.0);
    const mf_sys_step *fin = &y->steps[y->nstep - 1];
    mf_assert_close(fin->load_factor, 1.0, 0.0, "the last step's load factor");
    print_message("spread by arc length: %d steps, %d iterations (%d damped); load control %d "
                  "steps, %d iterations (%d damped)\n",
                  y->nstep, y->total_iterations, y->damped_steps, z->nstep, z->total_iterations,
                  z->damped_steps);
    assert_true(y->nstep <= 20);
    assert_true(y->total_iterations <= 1.5 * z->total_iterations);
    int between = 0;
    for (int k = 0; k < y->nstep; k++) {
        double p = y->steps[k].load_factor;
        char what[64];
        snprintf(what, sizeof what, "spread at arc length's step %d, load factor %.9f", k + 1, p);
        assert_true(p > 0.0 && p <= 1.0 && (k == 0 || p > y->steps[k - 1].load_factor));
        between += fabs(p * 10.0 - round(p * 10.0)) > 1e-6;
        mf_system *x = p == 1.0 ? z : spread("load", p);
        same_state(y, &y->steps[k], x, &x->steps[x->nstep - 1], 850.0, what);
        if (x != z) mf_system_free(x);
    }
    assert_true(between >= 2);
    mf_system_free(y);
    mf_system_free(z);
}

/* The buoy's rope paid out 250 -> 280 m in a stage of 200 steps by arc length: every step of
 * the stage where load control puts the buoy with the rope at that step's length, 250 + 30 tau
 * (the same expression the stage's model is made of: src/solver/system_stages.c), every
 * coordinate to 1e-7 of the rope's 280 m and every end force to 1e-7 of its largest component
 * (same_state_to); the last step at tau = 1 to 1e-8 of where load control's stage of 10 steps
 * ends. Load control at each length is one run of as many stages of one load step as arc
 * length recorded, each to the next length (the lines elastic, no seabed: the equilibrium at a
 * length does not depend on the way to it). (Arc length once recorded a step at 4.8e-6 with the
 * buoy 26 m off the path, at (290.29, -42.59) m: load control moves it 2.6 m over the first
 * tenth of the stage.) The stage's model put back at its end has the model's weights again: on
 * the buoy only its own, (1025 kg/m^3 x 9 m^3 - 2000 kg) x 9.80665 m/s^2 = 70853.05 N up; its x
 * component once kept the 1.2e5 N the stage's linearizations had written into it, so that a
 * step put back after a failed corrector did not balance again (issue 13). */
static void arc_length_should_pay_out_the_buoy_on_load_controls_path(void **state)
{
    (void)state;
    static const char PAY[] = "stages:\n  - steps: %d\n    set: {lines.1.rod.segments.0.length: "
                              "280}\n";
    char arcs[160], loads[160];
    snprintf(arcs, sizeof arcs, PAY, 200);
    snprintf(loads, sizeof loads, PAY, 10);
    int rc, rl;
    mf_system *y = buoy_staged("arc_length", arcs, &rc), *z = buoy_staged("load", loads, &rl);
    assert_int_equal(rl, MF_OK);
    print_message("buoy paid out by arc length: exit %d%s%s\n", rc, rc == MF_OK ? "" : ": ",
                  rc == MF_OK ? "" : y->failure.reason);
    assert_int_equal(rc, MF_OK);
    const mf_sys_step *end = &y->steps[y->nstep - 1];
    assert_int_equal(end->stage, 1);
    mf_assert_close(end->stage_parameter, 1.0, 0.0, "the stage's last step");
    same_state(y, end, z, &z->steps[z->nstep - 1], 280.0, "the buoy paid out");
    static const double WEIGHT[3] = {0.0, 0.0, (1025.0 * 9.0 - 2000.0) * 9.80665};
    for (int c = 0; c < 3; c++)
        mf_assert_close(y->weight[6 + c], WEIGHT[c], 1e-9 * WEIGHT[2],
                        "the buoy's weight in the model put back");
    /* Load control at every step's length: stage k of the chain ends at arc length's k-th step
     * of the stage. */
    int first = 0;
    while (first < y->nstep && y->steps[first].stage != 1)
        first++;
    int in_stage = y->nstep - first;
    assert_true(in_stage >= 2);
    size_t cap = (size_t)in_stage * 96 + 16, at = 0;
    char *chain = malloc(cap);
    assert_non_null(chain);
    at += (size_t)snprintf(chain, cap, "stages:\n");
    for (int k = first; k < y->nstep; k++) {
        assert_int_equal(y->steps[k].stage, 1);
        double tau = y->steps[k].stage_parameter;
        at += (size_t)snprintf(chain + at, cap - at,
                               "  - steps: 1\n    set: {lines.1.rod.segments.0.length: %.17g}\n",
                               250.0 + tau * (280.0 - 250.0));
        assert_true(at < cap);
    }
    mf_system *x = buoy_staged("load", chain, &rl);
    free(chain);
    assert_int_equal(rl, MF_OK);
    double worst = 0.0, moved = 0.0;
    for (int k = first; k < y->nstep; k++) {
        const mf_sys_step *a = &y->steps[k], *b = &x->steps[x->nstep - (y->nstep - k)];
        char what[96];
        assert_int_equal(b->stage, k - first + 1);
        snprintf(what, sizeof what, "the buoy paid out, step %d of the stage at tau %.9f",
                 k - first + 1, a->stage_parameter);
        same_state_to(y, a, x, b, 280.0, 1e-7, what);
        worst = fmax(worst, hypot(a->q[6] - b->q[6], a->q[8] - b->q[8]));
        moved = fmax(moved, hypot(a->q[6] - y->steps[first - 1].q[6],
                                  a->q[8] - y->steps[first - 1].q[8]));
    }
    print_message("buoy paid out: %d steps in the stage, each against load control at its "
                  "length: the buoy within %.3g m (it moves %.3f m over the stage)\n",
                  in_stage, worst, moved);
    mf_system_free(x);
    mf_system_free(y);
    mf_system_free(z);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(arc_length_should_follow_the_truss_through_its_snap),
        cmocka_unit_test(load_control_should_stop_at_the_limit),
        cmocka_unit_test(auto_should_snap_through_by_arc_length),
        cmocka_unit_test(arc_length_should_follow_a_later_stage_of_loads),
        cmocka_unit_test(auto_should_snap_through_in_a_later_stage),
        cmocka_unit_test(load_control_should_stop_at_a_later_stage_limit),
        cmocka_unit_test(auto_should_stop_where_a_stage_of_positions_leaves_its_path),
        cmocka_unit_test(auto_should_follow_a_pay_in_over_its_limit),
        cmocka_unit_test(arc_length_should_follow_a_pay_in_under_a_rising_load),
        cmocka_unit_test(arc_length_should_follow_a_snap_through_under_prescribed_motion),
        cmocka_unit_test(auto_should_snap_through_under_prescribed_motion),
        cmocka_unit_test(arc_length_should_hold_the_buoy_where_load_control_puts_it),
        cmocka_unit_test(arc_length_should_follow_the_spread_as_load_control),
        cmocka_unit_test(arc_length_should_pay_out_the_buoy_on_load_controls_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
