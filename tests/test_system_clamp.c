/* Line ends clamped to a body (docs/systems.md, "Clamped ends"; src/solver/system_clamp.c): the
 * end's tangent is given in the body's axes and turns with it, and the clamp's moment acts on the
 * body. Checked against closed forms: a cantilever hung from a held, turned body under a tip load
 * across it (small deflection PL^3/3EI, and the moment on the body from the line's equilibrium),
 * also with the body and the clamp turned by a stage; a body free in yaw held only by a clamped
 * line pinned or clamped at its far end (rotational stiffness 3EI(a+L)^2/L^3, or 4EI/L +
 * 12EIa/L^2 + 12EIa^2/L^3, with the clamp an arm a from the body's origin); the body's condensed
 * 6 x 6 stiffness against central differences of the solved system; each by the whole-system
 * Newton and by the damped iteration; a clamp on a point refused where it is written; and
 * adaptive nodes on legs clamped to a turning body. result.json's clamp moment with the first. */
#include "support.h"

#include "io/system.h"
#include "solver/system_impl.h"

#include <cjson/cJSON.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const mf_sys_step *last(const mf_system *y)
{
    return &y->steps[y->nstep - 1];
}

/* The system of YAML text run by the whole-system Newton (the test fails where an increment went
 * to the damped iteration: how 0), by the damped iteration alone (1), or with its adaptive
 * passes (2: mf_system_adapt_run); the test fails unless it converged. */
static mf_system *solve(const char *yaml, int how)
{
    mf_model *m = mf_test_model(yaml, 0, NULL);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    mf_model_free(m);
    if (!y) print_error("alloc: %s\n", err.message);
    assert_non_null(y);
    if (how == 1) y->skip_bordered = 1 << 30;
    int rc = how == 2 ? mf_system_adapt_run(&y, &err) : mf_system_run(y, &err);
    if (rc != MF_OK) print_error("run: %s %s\n", err.message, y->failure.reason);
    assert_int_equal(rc, MF_OK);
    if (how == 0) assert_int_equal(y->damped_steps, 0);
    return y;
}

/* The text of system y's result.json, or (y NULL) of model m as `mfrod check` writes it. */
static char *text_of(const mf_system *y, const mf_model *m)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    assert_int_equal(y ? mf_system_write_json(y, f) : mf_model_write_yaml(m, f), MF_OK);
    fclose(f);
    return text;
}

/* result.json's last step's entry of line `name`, its key `key` (an array of 3), into v: 1 when
 * there, 0 when absent. */
static int json_end(const mf_system *y, const char *name, const char *key, double v[3])
{
    char *text = text_of(y, NULL);
    cJSON *root = cJSON_Parse(text);
    free(text);
    assert_non_null(root);
    cJSON *steps = cJSON_GetObjectItem(root, "steps");
    cJSON *st = cJSON_GetArrayItem(steps, cJSON_GetArraySize(steps) - 1);
    cJSON *line = cJSON_GetObjectItem(cJSON_GetObjectItem(st, "lines"), name);
    assert_non_null(line);
    cJSON *a = cJSON_GetObjectItem(line, key);
    int there = a != NULL;
    for (int i = 0; there && i < 3; i++)
        v[i] = cJSON_GetArrayItem(a, i)->valuedouble;
    cJSON_Delete(root);
    return there;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* R = Rz(yaw) Ry(pitch) Rx(roll), written out (as MoorDyn and MoorPy turn a body). */
static void rotation(const double a[3], double R[3][3])
{
    double cr = cos(a[0]), sr = sin(a[0]), cp = cos(a[1]), sp = sin(a[1]), cy = cos(a[2]),
           sy = sin(a[2]);
    double M[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                      {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                      {-sp, cp * sr, cp * cr}};
    memcpy(R, M, sizeof M);
}

static void turn(double R[3][3], const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}

/* ---- a cantilever hung from a turned body ----------------------------------------------------
 */

#define CL 10.0    /* the cantilever's length */
#define CEI 1.0e6  /* its EI */
#define CEA 1.0e7  /* its EA */
#define CP 10.0    /* the tip load, across the clamp's tangent: tip slope P L^2/2EI = 5e-4 */

/* A body held at pose (6) clamps the start of a weightless line along its own x axis at offset
 * (1, 0.5, -0.5); the line's end is on a massless free point loaded by P across the tangent (the
 * body's -z turned with it). Small deflection: the tip at r0 + L t + P L^3/(3 EI) (along P), the
 * tip's slope P L^2/(2 EI) (its stretch nil: no tension). The line's force on the body is P, its
 * moment on it about the clamp (r_tip - r0) x P exactly (the line's balance), about the body's
 * origin (r_tip - x) x P. */
static void cantilever_should_follow_the_body_it_is_clamped_to(void **state)
{
    (void)state;
    static const double pose[][6] = {{0, 0, 0, 0, 0, 0},
                                     {5, -3, 2, 0.0, 0.3, 0.0},
                                     {5, -3, 2, 0.2, -0.4, 0.7},
                                     {0, 0, 0, 0.0, 0.0, 1.2},
                                     {5, -3, 2, 0.2, -0.4, 0.7}};
    /* The last: the body starts at the first pose, the clamp at (1, 0, 0.3) in its axes, and a
     * stage of 4 steps moves them to the body's pose and (1, 0, 0) (the line's ends and clamp
     * follow; an elastic answer does not depend on the path). */
    static const char *const method[] = {"fem", "lrpim"};
    const int nk = (int)(sizeof pose / sizeof pose[0]);
    const double off[3] = {1.0, 0.5, -0.5}, tb[3] = {1, 0, 0}, down[3] = {0, 0, -1};
    for (int k = 0; k < nk; k++)
        for (int run = 0; run < 4; run++) { /* fem, lrpim; by the whole Newton, damped */
            int mth = run & 1, damped = run >> 1, staged = k == nk - 1;
            const double *q = pose[k], *q0 = staged ? pose[0] : q;
            double R[3][3], arm[3], t[3], pd[3], r0[3], tip[3], P[3], R0[3][3], a0[3], t0[3];
            rotation(q + 3, R);
            turn(R, off, arm);
            turn(R, tb, t);
            turn(R, down, pd);
            const double tb0[3] = {1.0 / sqrt(1.09), 0.0, 0.3 / sqrt(1.09)};
            rotation(q0 + 3, R0);
            turn(R0, off, a0);
            turn(R0, staged ? tb0 : tb, t0);
            for (int i = 0; i < 3; i++) {
                r0[i] = q[i] + arm[i];
                P[i] = CP * pd[i];
                tip[i] = q0[i] + a0[i] + CL * t0[i]; /* where the tip starts: straight */
            }
            char stage[256] = "";
            if (staged)
                snprintf(stage, sizeof stage,
                         "stages:\n  - steps: 4\n    set: {bodies.b.position: [%.17g, %.17g, "
                         "%.17g, %.17g, %.17g, %.17g], lines.0.ends.start.tangent: [1, 0, 0]}\n",
                         q[0], q[1], q[2], q[3], q[4], q[5]);
            char yaml[2048];
            snprintf(yaml, sizeof yaml,
                     "points:\n"
                     "  tip: {position: [%.17g, %.17g, %.17g], force: [%.17g, %.17g, %.17g]}\n"
                     "bodies:\n"
                     "  b: {position: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g], "
                     "fixed: [x, y, z, roll, pitch, yaw]}\n"
                     "analysis: {steps: 2}\n"
                     "lines:\n"
                     "  - name: c\n"
                     "    rod: {length: %g, EI: %g, EA: %g, weight: 0}\n"
                     "    discretization: {method: %s, nodes: 21}\n"
                     "    ends:\n"
                     "      start: {body: b, offset: [1, 0.5, -0.5], tangent: [1, 0, %s]}\n"
                     "      end: {point: tip}\n%s",
                     tip[0], tip[1], tip[2], P[0], P[1], P[2], q0[0], q0[1], q0[2], q0[3], q0[4],
                     q0[5], CL, CEI, CEA, method[mth], staged ? "0.3" : "0", stage);
            mf_system *y = solve(yaml, damped);
            const mf_sys_step *st = last(y);
            const double *rt = st->q; /* the tip point */
            double defl = CP * CL * CL * CL / (3.0 * CEI);
            /* The forces to the Newtons' bound: the tip's residual within 10 x
             * analysis.tolerance of the force scale F (1e-9 F ~ 1e-6 P; seen up to 1.3e-8 P);
             * the moments to that times L. */
            double ftol = 1e-9 / y->scale[0], mtol = ftol * CL;
            char what[128];
            for (int i = 0; i < 3; i++) {
                /* and, to second order, the shortening of the chord 3/5 defl^2 / L (2e-4 of the
                 * deflection) */
                double want = r0[i] + (CL - 0.6 * defl * defl / CL) * t[i] + defl * pd[i];
                snprintf(what, sizeof what, "pose %d %s%s: tip %c", k, method[mth],
                         damped ? " damped" : "", "xyz"[i]);
                /* the deflection to 1e-6 of itself (its cubic terms ~ slope^2 = 3e-7; seen
                 * 1.1e-7), and what the tip's residual moves it (over 3EI/L^3) */
                mf_assert_close(rt[i], want, 1e-6 * defl + ftol * CL * CL * CL / (3.0 * CEI),
                                what);
            }
            /* The line's balance: its force on the body P, its clamp's moment on it
             * (r_tip - r0) x P, their moment about the body's origin (r_tip - x) x P. */
            double d[3], mc[3], mb[3], rb[3];
            for (int i = 0; i < 3; i++) {
                d[i] = rt[i] - r0[i];
                rb[i] = rt[i] - q[i];
            }
            cross(d, P, mc);
            cross(rb, P, mb);
            for (int i = 0; i < 3; i++) {
                snprintf(what, sizeof what, "pose %d %s%s: force on the body %c", k,
                         method[mth], damped ? " damped" : "", "xyz"[i]);
                mf_assert_close(st->force[3 + i], P[i], ftol, what);
                mf_assert_close(st->end_force[0][0][i], P[i], ftol, what);
                snprintf(what, sizeof what, "pose %d %s%s: clamp's moment on the body %c", k,
                         method[mth], damped ? " damped" : "", "xyz"[i]);
                mf_assert_close(st->end_moment[0][0][i], mc[i], mtol, what);
                snprintf(what, sizeof what, "pose %d %s%s: moment on the body %c", k,
                         method[mth], damped ? " damped" : "", "xyz"[i]);
                mf_assert_close(st->force[6 + i], mb[i], mtol, what);
                /* no moment where the line ends on the point */
                assert_true(st->end_moment[0][1][i] == 0.0);
            }
            /* result.json: the clamp's moment at the clamped end (as recorded, to its 17
             * digits), none at the pinned one */
            double v[3];
            assert_int_equal(json_end(y, "c", "start_moment", v), 1);
            for (int i = 0; i < 3; i++)
                mf_assert_close(v[i], st->end_moment[0][0][i],
                                1e-15 * fabs(st->end_moment[0][0][i]), "result.json");
            assert_int_equal(json_end(y, "c", "end_moment", v), 0);
            mf_system_free(y);
        }
}

/* ---- a body turned against a clamped line ----------------------------------------------------
 */

#define RL 10.0   /* the line's length */
#define REI 1.0e6 /* its EI */
#define REA 1.0e7 /* its EA */

/* Body b free in yaw only, its one restraint a weightless line clamped to it at offset (a, 0, 0)
 * along its x axis and held at (a + L, 0, 0), pinned there (far = 0) or clamped along x (1),
 * under the applied moment Mz (or the same line reversed: its end clamped at (-a, 0, 0)). Small rotation (theta ~ 1e-4: the chord's stretch and the cubic
 * terms are ~ theta^2): the clamp turns by theta and moves by a theta across the line, so the
 * beam's end stiffness (clamped-pinned: V = 3EI/L^3 (v + L th), M = 3EI/L^2 (v + L th);
 * clamped-clamped: V = 12EI/L^3 v + 6EI/L^2 th, M = 6EI/L^2 v + 4EI/L th) gives the body's
 * rotational stiffness M + a V: 3EI (a + L)^2 / L^3, or 4EI/L + 12EI a/L^2 + 12EI a^2/L^3. */
static double rotational_stiffness(double a, int far)
{
    double L = RL, EI = REI;
    return far ? 4.0 * EI / L + 12.0 * EI * a / (L * L) + 12.0 * EI * a * a / (L * L * L)
               : 3.0 * EI * (a + L) * (a + L) / (L * L * L);
}

static void body_should_turn_against_its_clamped_line_as_the_beam_formula(void **state)
{
    (void)state;
    static const double arm[] = {0.0, 2.0};
    for (int far = 0; far < 2; far++)
        for (int k = 0; k < 2; k++)
            /* fem, lrpim, fem by the damped iteration, and fem with the line reversed (its end
             * clamped to the body at offset (-a, 0, 0), its start held at -(a + L)) */
            for (int run = 0; run < 4; run++) {
                int mth = run == 1, damped = run == 2, rev = run == 3;
                double a = arm[k], kr = rotational_stiffness(a, far), theta = 1e-4;
                double Mz = kr * theta;
                char yaml[2048], clamp[96], held[96];
                snprintf(clamp, sizeof clamp, "{body: b, offset: [%g, 0, 0], tangent: [1, 0, 0]}",
                         rev ? -a : a);
                snprintf(held, sizeof held, "{position: [%.17g, 0, 0]%s}", rev ? -(a + RL) : a + RL,
                         far ? ", tangent: [1, 0, 0]" : "");
                snprintf(yaml, sizeof yaml,
                         "bodies:\n"
                         "  b: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch], "
                         "force: [0, 0, 0, 0, 0, %.17g]}\n"
                         "analysis: {steps: 2}\n"
                         "lines:\n"
                         "  - name: r\n"
                         "    rod: {length: %g, EI: %g, EA: %g, weight: 0}\n"
                         "    discretization: {method: %s, nodes: 21}\n"
                         "    ends:\n"
                         "      start: %s\n"
                         "      end: %s\n",
                         Mz, RL, REI, REA, mth ? "lrpim" : "fem", rev ? held : clamp,
                         rev ? clamp : held);
                mf_system *y = solve(yaml, damped);
                const mf_sys_step *st = last(y);
                char what[192], how[96];
                snprintf(how, sizeof how, "arm %g, far end %s, %s%s%s", a,
                         far ? "clamped" : "pinned", mth ? "lrpim" : "fem",
                         damped ? " damped" : "", rev ? " reversed" : "");
                snprintf(what, sizeof what, "%s: yaw", how);
                /* to 1e-5 of itself (theta^2 = 1e-8, the discretization's; seen 3.3e-7) */
                mf_assert_rel(st->q[5], theta, 1e-5, 0.0, what);
                /* the condensed stiffness in yaw (the others held: not condensed), to 1e-5 (seen
                 * 1.0e-6) */
                snprintf(what, sizeof what, "%s: yaw stiffness", how);
                mf_assert_rel(st->stiffness[35], kr, 1e-5, 0.0, what);
                /* the line's moment on the body balances Mz: the clamp's, and its force's at
                 * the arm turned by the yaw */
                const double *f = st->end_force[0][rev];
                double th = st->q[5], ax = rev ? -a : a;
                double mz = st->end_moment[0][rev][2] + ax * (cos(th) * f[1] - sin(th) * f[0]);
                /* to the Newtons' bound on the yaw's residual: 10 x analysis.tolerance of the
                 * force scale times the arm (y->scale) */
                double mtol = 1e-9 / y->scale[5];
                snprintf(what, sizeof what, "%s: the clamp's moment and force balance Mz", how);
                mf_assert_close(mz, -Mz, mtol, what);
                snprintf(what, sizeof what, "%s: the lines' moment on the body", how);
                mf_assert_close(st->force[5], -Mz, mtol, what);
                for (int c = 0; c < 3; c++) /* none at the end held in space */
                    assert_true(st->end_moment[0][!rev][c] == 0.0);
                mf_system_free(y);
            }
}

/* ---- the body's stiffness --------------------------------------------------------------------
 */

/* A body held at pose (6) with two clamped legs (EI 1e5, EA 1e7, 100 N/m): one to a point held
 * in space, the other down to a clump weight (500 kg) that a third leg holds from an anchor. The
 * clamps are 0.1 to 0.2 rad off the legs' chords: their moments are of the order of the legs'
 * tension times their arms. Returns the system solved. */
static mf_system *legs(const double pose[6], int damped)
{
    char yaml[4096];
    snprintf(yaml, sizeof yaml,
             "points:\n"
             "  anchor: {position: [-60, 0, -40], fixed: xyz}\n"
             "  clump: {position: [-30, 2, -20], mass: 500}\n"
             "bodies:\n"
             "  b: {position: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g], "
             "fixed: [x, y, z, roll, pitch, yaw]}\n"
             "analysis: {steps: 4, tolerance: 1e-10}\n"
             "lines:\n"
             "  - name: a\n"
             "    rod: {length: 52, EI: 1e5, EA: 1e7, weight: 100}\n"
             "    discretization: {nodes: 31}\n"
             "    ends:\n"
             "      start: {body: b, offset: [5, 0, -2], tangent: [0.8, 0, -0.6]}\n"
             "      end: {position: [45, 5, -35]}\n"
             "  - name: b\n"
             "    rod: {length: 30, EI: 1e5, EA: 1e7, weight: 100}\n"
             "    discretization: {nodes: 31}\n"
             "    ends:\n"
             "      start: {body: b, offset: [-5, 1, -2], tangent: [-1, 0, -0.5]}\n"
             "      end: {point: clump}\n"
             "  - name: c\n"
             "    rod: {length: 35.5, EA: 1e7, weight: 100}\n"
             "    discretization: {nodes: 31}\n"
             "    ends: {start: {point: anchor}, end: {point: clump}}\n",
             pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]);
    return solve(yaml, damped);
}

/* The body's condensed stiffness (the clump re-balanced) against central differences of the
 * lines' force and moment on it, the body moved by h = 1e-4 (m, rad) each way and the system
 * solved again: each 3 x 3 block (force and moment, by translation and rotation) to 1e-6 of its
 * largest entry (the differences' error ~ (h / sqrt(EI/T))^2 ~ 1e-9, the solves' 1e-10 of the
 * force scale over 2h ~ 1e-7; seen 5e-8). */
static void body_stiffness_should_be_the_differences_of_the_solved_system(void **state)
{
    (void)state;
    const double pose[6] = {0.0, 0.0, 0.0, 0.1, -0.05, 0.2}, h = 1e-4;
    double K[2][36], D[36], mom = 0.0;
    int ob = 0;
    for (int damped = 0; damped < 2; damped++) { /* as the whole Newton and the damped leave it */
        mf_system *y = legs(pose, damped);
        const mf_sys_step *st = last(y);
        ob = 3 * y->npt; /* the body's coordinates; its stiffness after the points' */
        memcpy(K[damped], st->stiffness + 9 * y->npt, sizeof K[damped]);
        for (int i = 0; i < 3; i++)
            mom = fmax(mom, fabs(st->end_moment[0][0][i]) + fabs(st->end_moment[1][0][i]));
        mf_system_free(y);
    }
    assert_true(mom > 1e3); /* the clamps' moments are there */
    for (int j = 0; j < 6; j++) {
        double f[2][6];
        for (int sgn = 0; sgn < 2; sgn++) {
            double q[6];
            memcpy(q, pose, sizeof q);
            q[j] += sgn ? -h : h;
            mf_system *yj = legs(q, 0);
            memcpy(f[sgn], last(yj)->force + ob, sizeof f[sgn]);
            mf_system_free(yj);
        }
        for (int i = 0; i < 6; i++)
            D[6 * i + j] = -(f[0][i] - f[1][i]) / (2.0 * h);
    }
    for (int r = 0; r < 2; r++)
        for (int bi = 0; bi < 2; bi++)
            for (int bj = 0; bj < 2; bj++) {
                double big = 0.0;
                for (int i = 3 * bi; i < 3 * bi + 3; i++)
                    for (int j = 3 * bj; j < 3 * bj + 3; j++)
                        big = fmax(big, fabs(K[r][6 * i + j]));
                for (int i = 3 * bi; i < 3 * bi + 3; i++)
                    for (int j = 3 * bj; j < 3 * bj + 3; j++) {
                        char what[96];
                        snprintf(what, sizeof what, "stiffness [%d][%d]%s", i, j,
                                 r ? " (damped)" : "");
                        mf_assert_close(K[r][6 * i + j], D[6 * i + j], 1e-6 * big, what);
                    }
            }
}

/* ---- where a clamp is refused ----------------------------------------------------------------
 */

#define HEAD                                                                                 \
    "points:\n  a: {position: [0, 0, -100], fixed: xyz}\n"                                   \
    "bodies:\n  b: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}\n"     \
    "lines:\n  - name: l\n    rod: {length: 150, EA: 1e9, EI: 1e4}\n    ends:\n"
/* HEAD takes lines 1 to 8; a line's ends are on lines 9 and 10. */

/* A point has no rotation: a tangent on an end on a point is refused at the key, file:line:col
 * (the command line's exit 1: tests/cli/system_input.sh); on a body it is read, written back and
 * read again. */
static void clamp_on_a_point_should_be_refused_where_it_is_written(void **state)
{
    (void)state;
    static const char *const bad[] = {
        HEAD "      start: {point: a, tangent: [1, 0, 0]}\n      end: {body: b}\n",
        HEAD "      start: {body: b, tangent: [0, 0, -1]}\n      end: {point: a,\n"
             "             tangent: [0, 0, -1]}\n",
    };
    static const char *const where[] = {"model.yaml:9:34", "model.yaml:11:23"};
    static const char *const key[] = {"lines.0.ends.start.tangent: ", "lines.0.ends.end.tangent: "};
    for (int i = 0; i < 2; i++) {
        mf_error err;
        memset(&err, 0, sizeof err);
        mf_model *m = mf_model_parse(bad[i], strlen(bad[i]), "model.yaml", 0, NULL, &err);
        assert_null(m);
        assert_int_equal(err.code, MF_EINPUT);
        if (strcmp(err.where, where[i]) != 0 || !strstr(err.message, key[i]) ||
            !strstr(err.message, "a line end on a point is pinned (a point has no rotation"))
            print_error("got %s: error: %s\n", err.where, err.message);
        assert_string_equal(err.where, where[i]);
        assert_non_null(strstr(err.message, key[i]));
        assert_non_null(strstr(err.message, "a point has no rotation"));
    }
    const char *good = HEAD "      start: {body: b, offset: [1, 0, 0], tangent: [0, 0, -2]}\n"
                            "      end: {point: a}\n";
    mf_model *m = mf_test_model(good, 0, NULL);
    assert_int_equal(m->line[0].start.attach_kind, MF_ATTACH_BODY);
    assert_true(m->line[0].start.has_tangent);
    mf_assert_close(m->line[0].start.tangent[2], -1.0, 1e-15, "the clamp's direction, unit");
    char *text = text_of(NULL, m);
    assert_non_null(strstr(text, "tangent: [0, 0, -1]"));
    mf_model *again = mf_test_model(text, 0, NULL);
    assert_true(again->line[0].start.has_tangent);
    mf_assert_close(again->line[0].start.tangent[2], -1.0, 1e-15, "written and read again");
    mf_model_free(again);
    free(text);
    mf_model_free(m);
}

/* ---- adaptive nodes on clamped lines ---------------------------------------------------------
 */

/* The legs of the stiffness test on a body free in x, y and yaw that the applied force turns
 * (from step to step, and on by a stage): each line's error estimate at every recorded step is
 * of that step's clamp (src/solver/estimate.c, its coarse levels clamped along the step's own
 * slope), so every line meets discretization.tolerance = 1e-6 (with the last clamp at every step
 * the clamped legs' estimate stalled at 3e-3). */
static void adapt_should_meet_its_tolerance_on_lines_clamped_to_a_turning_body(void **state)
{
    (void)state;
    const char *yaml =
        "points:\n"
        "  anchor: {position: [-60, 0, -40], fixed: xyz}\n"
        "  clump: {position: [-30, 2, -20], mass: 500}\n"
        "bodies:\n"
        "  b: {position: [0, 0, 0, 0.1, -0.05, 0.2], fixed: [z, roll, pitch], "
        "force: [2e3, 1e3, 0, 0, 0, 5e3]}\n"
        "analysis: {steps: 4}\n"
        "discretization: {tolerance: 1e-6}\n"
        "lines:\n"
        "  - name: a\n"
        "    rod: {length: 52, EI: 1e5, EA: 1e7, weight: 100}\n"
        "    ends:\n"
        "      start: {body: b, offset: [5, 0, -2], tangent: [0.8, 0, -0.6]}\n"
        "      end: {position: [45, 5, -35]}\n"
        "  - name: b\n"
        "    rod: {length: 30, EI: 1e5, EA: 1e7, weight: 100}\n"
        "    ends:\n"
        "      start: {body: b, offset: [-5, 1, -2], tangent: [-1, 0, -0.5]}\n"
        "      end: {point: clump}\n"
        "  - name: c\n"
        "    rod: {length: 35.5, EI: 1e5, EA: 1e7, weight: 100}\n"
        "    ends: {start: {point: anchor}, end: {point: clump}}\n"
        "stages:\n"
        "  - steps: 4\n"
        "    set: {bodies.b.force: [8e3, 2e3, 0, 0, 0, 2e4]}\n";
    mf_system *y = solve(yaml, 2);
    const mf_adapt_report *a = &y->adapt;
    if (!a->met) print_error("not met: %s\n", a->note);
    assert_true(a->met);
    for (int q = 0; q < 3; q++)
        assert_true(!(a->estimate[q] > 1e-6));
    /* the body turned: the clamps' directions changed from step to step */
    assert_true(fabs(y->steps[0].q[6 + 5] - last(y)->q[6 + 5]) > 0.01); /* seen 0.019 */
    mf_system_free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cantilever_should_follow_the_body_it_is_clamped_to),
        cmocka_unit_test(body_should_turn_against_its_clamped_line_as_the_beam_formula),
        cmocka_unit_test(body_stiffness_should_be_the_differences_of_the_solved_system),
        cmocka_unit_test(clamp_on_a_point_should_be_refused_where_it_is_written),
        cmocka_unit_test(adapt_should_meet_its_tolerance_on_lines_clamped_to_a_turning_body),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
