/* An acceptance audit of systems (docs/systems.md) on configurations the other system tests do
 * not build, each against a reference computed outside mfrod: elastic catenaries (hooke, EI = 0)
 * solved in closed form per line, the free points and bodies balanced by Newton on them, and the
 * stiffness by central differences of that reference with the point or body held at +-1e-3 m
 * and +-1e-5 rad and everything else re-balanced (a pure-python script of the audit; its numbers
 * are written here to 17 digits, and its own precision is about 1e-12 for positions and forces,
 * 1e-6 of the diagonal for stiffness).
 *
 * - A subsurface buoy on a vertical riser started exactly its length above the anchor: straight,
 *   its start has no tension and no bending stiffness and was refused (singular tangent); the
 *   closed forms of a vertical line under its weight and the buoy's net buoyancy.
 * - Two bodies on three legs each, two of the anchors shared between them: poses, fairlead
 *   tensions, the shared anchors' forces (each the sum of two legs) and each body's condensed
 *   stiffness with the other body re-balanced.
 * - A bridle (two ropes from a ship to a free yoke, a wire from the yoke to the anchor), and the
 *   same moved by (1e5, -2e5, 0) m and written in millimetres and kilonewtons: the answers
 *   agree by the unit factors to 1e-9. With the default 10 load steps (its first refused
 *   before: no equilibrium near the start at a tenth of the force), the full load directly and
 *   the lower loads from it: the one-step answers to 1e-8, step 5 the half force's; at half the
 *   force from the same start on coarse lines, refused with what to do in the reason.
 * - A span between two fixed points exactly its length apart (the same singular straight start),
 *   against the elastic catenary of that chord.
 * - A clump weight between a chain partly laid on a stiff seabed (1e9 N/m/m) and a rope up to a
 *   fixed fairlead: the chain could not follow the clump's moves (its touchdown runs over several
 *   nodes at once) and the first step was refused; now such a line is started afresh where it
 *   goes. Against the rigid-bed catenaries: the laid chain's kink makes 61 nodes first-order
 *   accurate only (seen 1.2e-4 m and 1.1e-4 of the tensions; 1e-6 at 161 nodes). */
#include "support.h"

#include "model/moordyn.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const mf_sys_step *last(const mf_system *y)
{
    return &y->steps[y->nstep - 1];
}

static char *slurp(const char *relative)
{
    FILE *f = fopen(mf_test_path(relative), "rb");
    assert_non_null(f);
    static char buf[16384];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

static double norm3(const double *v)
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static int point_index(const mf_system *y, const char *name)
{
    for (int i = 0; i < y->base->nsyspoint; i++)
        if (strcmp(y->base->syspoint[i].name, name) == 0) return i;
    fail_msg("no point %s", name);
    return -1;
}

static int line_index(const mf_system *y, const char *name)
{
    for (int l = 0; l < y->nline; l++)
        if (strcmp(y->base->line[l].name, name) == 0) return l;
    fail_msg("no line %s", name);
    return -1;
}

/* ---- a vertical riser --------------------------------------------------------------------- */

#define RISER_L 150.0
#define RISER_W 50.0
#define RISER_EA 1e8

static void riser_yaml(char *buf, size_t n, double zbuoy)
{
    snprintf(buf, n,
             "points:\n"
             "  anc: {position: [0, 0, -200], fixed: xyz}\n"
             "  buoy: {position: [0, 0, %.17g], mass: 2000, volume: 20}\n"
             "lines:\n"
             "  - name: riser\n"
             "    rod: {segments: [{length: %g, EA: %g, EI: 0, weight: %g}]}\n"
             "    ends: {start: {point: anc}, end: {point: buoy}}\n"
             "    discretization: {nodes: 41}\n",
             zbuoy, RISER_L, RISER_EA, RISER_W);
}

/* The buoy's net buoyancy B = (rho V - m) g tops a vertical line under its weight: the buoy
 * stands at -200 + L + (B L - w L^2 / 2) / EA, the anchor takes B - wL; the top's stiffness is
 * EA / L vertically and 1 / (ln(B / (B - wL)) / w + L / EA) across (the line's flexibility
 * integral of 1/T + 1/EA). Started exactly L above the anchor (the bug: refused with a singular
 * tangent), and a little lower and higher. */
static void test_vertical_riser(void **state)
{
    (void)state;
    const double B = (1025.0 * 20.0 - 2000.0) * 9.80665, w = RISER_W, L = RISER_L;
    const double z = -200.0 + L + (B * L - w * L * L / 2.0) / RISER_EA;
    const double kx = 1.0 / (log(B / (B - w * L)) / w + L / RISER_EA), kz = RISER_EA / L;
    const double start[3] = {-50.0, -50.001, -49.7};
    for (int k = 0; k < 3; k++) {
        char yaml[1024];
        riser_yaml(yaml, sizeof yaml, start[k]);
        mf_system *y = mf_test_system(yaml);
        const mf_sys_step *st = last(y);
        int b = point_index(y, "buoy");
        const double *q = st->q + 3 * b, *K = st->stiffness + 9 * b;
        mf_assert_close(q[0], 0.0, 1e-9, "buoy x");
        mf_assert_close(q[1], 0.0, 1e-9, "buoy y");
        mf_assert_close(q[2], z, 1e-9, "buoy z (closed form)");
        mf_assert_rel(st->force[3 * b + 2], -B, 1e-10, 1.0, "the riser's pull on the buoy");
        mf_assert_rel(st->end_force[0][0][2], B - w * L, 1e-10, 1.0,
                      "the riser's pull on the anchor");
        mf_assert_rel(K[0], kx, 1e-9, 1.0, "buoy Kxx");
        mf_assert_rel(K[4], kx, 1e-9, 1.0, "buoy Kyy");
        mf_assert_rel(K[8], kz, 1e-9, 1.0, "buoy Kzz = EA/L");
        assert_true(st->balance <= 1e-9);
        mf_system_free(y);
    }
}

/* A span 100 m long between points 100 m apart, under 100 N/m: the elastic catenary of a
 * horizontal chord equal to the length (H from the audit's reference, V = wL/2 by symmetry); a
 * pendulum on a free point beside it. */
static void test_span_exactly_its_length(void **state)
{
    (void)state;
    static const char *yaml =
        "points:\n"
        "  A: {position: [0, 0, 0], fixed: xyz}\n"
        "  B: {position: [100, 0, 0], fixed: xyz}\n"
        "  P: {position: [0.5, 0, -30], mass: 500}\n"
        "lines:\n"
        "  - name: span\n"
        "    rod: {segments: [{length: 100, EA: 1.0e7, EI: 0, weight: 100}]}\n"
        "    ends: {start: {point: A}, end: {point: B}}\n"
        "    discretization: {nodes: 41}\n"
        "  - name: hang\n"
        "    rod: {segments: [{length: 30, EA: 1.0e7, EI: 0, weight: 10}]}\n"
        "    ends: {start: {point: A}, end: {point: P}}\n"
        "    discretization: {nodes: 21}\n";
    mf_system *y = mf_test_system(yaml);
    const mf_sys_step *st = last(y);
    const double *f = st->end_force[line_index(y, "span")][1];
    mf_assert_rel(-f[0], 34560.220814544664, 1e-9, 1.0, "span H");
    mf_assert_rel(-f[2], 5000.0, 1e-9, 1.0, "span V = wL/2");
    const double *p = st->q + 3 * point_index(y, "P");
    mf_assert_close(p[0], 0.0, 1e-9, "pendulum x");
    /* Its rope stretches by (m g L + w L^2 / 2) / EA. */
    mf_assert_close(p[2], -30.0 - (500 * 9.80665 * 30 + 10.0 * 450) / 1e7, 1e-9, "pendulum z");
    mf_system_free(y);
}

/* ---- a clump weight over a stiff seabed ---------------------------------------------------- */

/* The clump from the model file, and from the same system written as a MoorDyn v2 file
 * (Fixed, Free and Vessel points, line types by mass and diameter that give the same submerged
 * weights, kBot x Diam the same seabed) imported by mf_moordyn_translate. */
static void test_clump_on_stiff_seabed(void **state)
{
    (void)state;
    double first[3] = {0, 0, 0};
    for (int v = 0; v < 2; v++) {
        char *md = NULL;
        if (v == 1) {
            const char *dat = slurp("tests/data/system_audit/clump.dat");
            mf_error err = {0};
            assert_int_equal(mf_moordyn_translate(dat, strlen(dat), "clump.dat", &md, &err), MF_OK);
        }
        mf_system *y = mf_test_system(v == 0 ? slurp("tests/data/system_audit/clump.yaml") : md);
        free(md);
        const char *ck = v == 0 ? "ck" : "p2";
        const mf_sys_step *st = last(y);
        assert_true(st->stable == 1 && st->balance <= 1e-9);
        int c = point_index(y, ck);
        const double *q = st->q + 3 * c;
        mf_assert_close(q[0], -190.1342615023723, 3e-4, "clump x");
        mf_assert_close(q[1], 0.0, 1e-8, "clump y");
        mf_assert_close(q[2], -97.55705399905804, 3e-4, "clump z");
        mf_assert_rel(st->force[3 * c + 2], (3000.0 - 1025.0 * 0.4) * 9.80665, 1e-9, 1.0,
                      "the lines hold the clump's weight in water");
        mf_assert_rel(st->stiffness[9 * c + 4], 1231.025852255607, 5e-4, 1.0, "clump Kyy");
        static const double T[2][2] = {{122803.03581798385, 125733.96398237038},
                                       {133510.99308158844, 137007.36378868393}};
        for (int l = 0; l < 2; l++)
            for (int e = 0; e < 2; e++)
                mf_assert_rel(norm3(st->end_force[l][e]), T[l][e], 3e-4, 1.0, "end tension");
        for (int k = 0; k < 3; k++) {
            if (v == 1) mf_assert_close(q[k], first[k], 1e-9, "imported from MoorDyn = the model");
            first[k] = q[k];
        }
        mf_system_free(y);
    }
}

/* ---- shared anchors ----------------------------------------------------------------------- */

/* The reference (x, y, yaw) of each body, its condensed stiffness diagonal and two couplings
 * (Fx by yaw, Mz by x), the shared anchors' forces and the fairlead tensions. */
static const double SH_POSE[2][3] = {
    {1.001557249458486, 1.653059555900812, 0.01271756101128659},
    {307.9280327789445, -0.3281728668624631, -0.005481822430500593}};
static const double SH_KDIAG[2][6] = {{30633.36792892369, 33215.000687283464, 5559.888100600801,
                                       6823864.108290581, 6750190.088752423, 8030488.641326519},
                                      {29192.015380038356, 132562.13650346035, 14087.037044548197,
                                       11401654.472158406, 5985300.06862129, 9922110.973348754}};
static const double SH_K05[2] = {1729.2653014010282, 488.71533144847484};
static const double SH_K50[2] = {1729.2636995771318, 488.720844470663};
static const double SH_N[3] = {47852.829802596716, -385052.47843883897, 18127.15161939054};
static const double SH_S[3] = {38656.60403343769, 379315.6257504418, 50263.16754878685};
static const char *const SH_LINE[6] = {"Aa1", "AN", "AS", "Bb1", "BN", "BS"};
static const double SH_TEND[6] = {233870.38339907568, 163250.94293137049, 187755.38723882171,
                                  142357.10269962758, 293430.50732740283, 274859.97477121197};

static void test_shared_anchors(void **state)
{
    (void)state;
    mf_system *y = mf_test_system(slurp("tests/data/system_audit/shared.yaml"));
    const mf_sys_step *st = last(y);
    assert_int_equal(y->npt, 4);
    assert_true(st->balance <= 1e-9 && st->balance_moment <= 1e-9);
    for (int b = 0; b < 2; b++) {
        const double *q = st->q + 3 * y->npt + 6 * b, *K = st->stiffness + 9 * y->npt + 36 * b;
        mf_assert_close(q[0], SH_POSE[b][0], 1e-8, "body x");
        mf_assert_close(q[1], SH_POSE[b][1], 1e-8, "body y");
        mf_assert_close(q[5], SH_POSE[b][2], 1e-10, "body yaw");
        /* Against differences of the reference: 1e-6 of sqrt(K_ii K_jj) (seen 1.6e-7). */
        for (int i = 0; i < 6; i++)
            mf_assert_rel(K[7 * i], SH_KDIAG[b][i], 1e-6, 1.0, "stiffness diagonal");
        mf_assert_close(K[5], SH_K05[b], 1e-6 * sqrt(SH_KDIAG[b][0] * SH_KDIAG[b][5]),
                        "K(Fx, yaw)");
        mf_assert_close(K[30], SH_K50[b], 1e-6 * sqrt(SH_KDIAG[b][0] * SH_KDIAG[b][5]), "K(Mz, x)");
    }
    /* A shared anchor takes both its legs' pulls. */
    const double *ref[2] = {SH_N, SH_S};
    const char *name[2] = {"N", "S"};
    for (int a = 0; a < 2; a++) {
        int p = point_index(y, name[a]);
        double sum[3] = {0, 0, 0};
        for (int l = 0; l < y->nline; l++)
            for (int e = 0; e < 2; e++)
                if (y->base->line[l].name[1] == name[a][0] && e == 0)
                    for (int c = 0; c < 3; c++)
                        sum[c] += st->end_force[l][e][c];
        for (int c = 0; c < 3; c++) {
            mf_assert_close(st->force[3 * p + c], ref[a][c], 1e-9 * norm3(ref[a]), "anchor force");
            mf_assert_close(sum[c], st->force[3 * p + c], 1e-12 * norm3(ref[a]),
                            "anchor force = its legs' pulls");
        }
    }
    for (int k = 0; k < 6; k++)
        mf_assert_rel(norm3(st->end_force[line_index(y, SH_LINE[k])][1]), SH_TEND[k], 1e-9, 1.0,
                      "fairlead tension");
    mf_system_free(y);
}

/* ---- a bridle, near and far, in m and N and in mm and kN ---------------------------------- */

static const double BR_POSE[3] = {19.07007723177517, 132.1394884152303, -0.1488899476094548};
static const double BR_YOKE[3] = {93.0996095432703, 121.03505856850931, -36.04530917676504};
static const double BR_T[3][2] = {{210019.63862947479, 244193.1108541298},
                                  {123827.03624094022, 124756.08605520718},
                                  {123827.03624094022, 124756.08605520718}};
static const double BR_KDIAG[6] = {4171.134043062921,  413.5027834272478, 495.37560243334156,
                                   4888838.2184522925, 7007186.697935685, 15784612.732881213};
static const double BR_KP[9] = {5036.759018999874,  -706.0822466592072, -825.2589717740193,
                                -706.0823489684935, 435.4557114540967,  123.7888415728321,
                                -825.2591040945845, 123.78879624884576, 7156.405431625899};

/* What entry i of a bridle's answers is compared over: 1 m or rad for places, the tension
 * itself, sqrt(K_ii K_jj) for a stiffness entry. */
static double invariance_scale(const double *g, int i)
{
    if (i < 6) return 1.0;
    if (i < 12) return g[i];
    if (i < 48) {
        int r = (i - 12) / 6, c = (i - 12) % 6;
        return sqrt(fabs(g[12 + 7 * r] * g[12 + 7 * c]));
    }
    int r = (i - 48) / 3, c = (i - 48) % 3;
    return sqrt(g[48 + 4 * r] * g[48 + 4 * c]);
}

/* The yoke's start is far from where the load puts it, and the load path from no force has no
 * equilibrium near the start (the ship would be pulled onto the anchor): the models take their
 * load in one step (analysis.steps: 1; the default 10 in test_bridle_default_steps). */
static void test_bridle_and_units(void **state)
{
    (void)state;
    static const char *const file[2] = {"tests/data/system_audit/bridle.yaml",
                                        "tests/data/system_audit/bridle_far_mm.yaml"};
    const double shift[2][3] = {{0, 0, 0}, {1e8, -2e8, 0}}, Ls[2] = {1.0, 1000.0},
                 Fs[2] = {1.0, 1e-3};
    double got[2][3 + 3 + 6 + 36 + 9];
    for (int v = 0; v < 2; v++) {
        mf_system *y = mf_test_system(slurp(file[v]));
        const mf_sys_step *st = last(y);
        assert_true(st->stable == 1 && st->balance <= 1e-9);
        int yk = point_index(y, "yoke");
        const double *q = st->q + 3 * y->npt, *py = st->q + 3 * yk;
        const double *K = st->stiffness + 9 * y->npt, *Kp = st->stiffness + 9 * yk;
        double *g = got[v];
        g[0] = (q[0] - shift[v][0]) / Ls[v];
        g[1] = (q[1] - shift[v][1]) / Ls[v];
        g[2] = q[5];
        for (int c = 0; c < 3; c++)
            g[3 + c] = (py[c] - shift[v][c]) / Ls[v];
        const char *names[3] = {"main", "brp", "brs"};
        for (int k = 0; k < 3; k++)
            for (int e = 0; e < 2; e++)
                g[6 + 2 * k + e] = norm3(st->end_force[line_index(y, names[k])][e]) / Fs[v];
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                g[12 + 6 * i + j] =
                    K[6 * i + j] / ((i < 3 ? Fs[v] : Fs[v] * Ls[v]) / (j < 3 ? Ls[v] : 1.0));
        for (int i = 0; i < 9; i++)
            g[48 + i] = Kp[i] * Ls[v] / Fs[v];
        /* Against the reference. */
        for (int c = 0; c < 2; c++)
            mf_assert_close(g[c], BR_POSE[c], 1e-8, "ship x, y (m)");
        mf_assert_close(g[2], BR_POSE[2], 1e-10, "ship yaw");
        for (int c = 0; c < 3; c++)
            mf_assert_close(g[3 + c], BR_YOKE[c], 1e-8, "yoke (m)");
        for (int k = 0; k < 3; k++)
            for (int e = 0; e < 2; e++)
                mf_assert_rel(g[6 + 2 * k + e], BR_T[k][e], 1e-9, 1.0, "end tension");
        /* The whole 6x6, held z, roll and pitch included (seen 1.0e-6 of sqrt(K_ii K_jj)). */
        for (int i = 0; i < 6; i++)
            mf_assert_rel(g[12 + 7 * i], BR_KDIAG[i], 1e-5, 1.0, "ship stiffness diagonal");
        for (int i = 0; i < 9; i++)
            mf_assert_close(g[48 + i], BR_KP[i],
                            1e-6 * sqrt(BR_KP[4 * (i / 3)] * BR_KP[4 * (i % 3)]), "yoke stiffness");
        mf_system_free(y);
    }
    /* The far model in mm and kN is the near one in m and N. */
    for (int i = 0; i < (int)(sizeof got[0] / sizeof got[0][0]); i++)
        mf_assert_close(got[1][i], got[0][i], 1e-9 * invariance_scale(got[0], i),
                        "far, mm and kN = near, m and N");
}

/* The bridle with the default 10 load steps: raising the ship's force from zero passes through
 * no equilibrium near the start (at a tenth of it the ship is pulled onto the anchor; a smaller
 * increment moves the target further away), and the first step was refused, exit 2. Load
 * control's failure is answered by the full load directly from the start (step 1 at load factor
 * 1): the same equilibrium as analysis.steps: 1, to 1e-8 m and rad and 1e-8 of the tensions. */
static void test_bridle_default_steps(void **state)
{
    (void)state;
    char *text = strdup(slurp("tests/data/system_audit/bridle.yaml"));
    assert_non_null(text);
    char *at = strstr(text, "analysis: {steps: 1}");
    assert_non_null(at);
    memset(at, ' ', strlen("analysis: {steps: 1}"));
    mf_system *one = mf_test_system(slurp("tests/data/system_audit/bridle.yaml"));
    mf_system *ten = mf_test_system(text);
    free(text);
    const mf_sys_step *a = last(one), *b = last(ten);
    assert_int_equal(b->stage, 0);
    assert_true(b->load_factor == 1.0);
    assert_true(b->stable == 1 && b->balance <= 1e-9);
    for (int i = 0; i < one->nq; i++)
        mf_assert_close(b->q[i], a->q[i], 1e-8, "ship pose and yoke (m, rad)");
    mf_assert_close(b->q[3 * one->npt + 1], BR_POSE[1], 1e-8, "ship y (m)");
    for (int l = 0; l < one->nline; l++)
        for (int e = 0; e < 2; e++)
            mf_assert_rel(norm3(b->end_force[l][e]), norm3(a->end_force[l][e]), 1e-8, 1.0,
                          "end tension");
    /* Every one of the 10 steps, in rising load; the middle one against the model at half the
     * force solved in one step from a start near it (bridle_half_near.yaml; seen 5e-10 m). */
    assert_int_equal(ten->nstep, 10);
    for (int k = 0; k < 10; k++) {
        assert_int_equal(ten->steps[k].step, k + 1);
        mf_assert_close(ten->steps[k].load_factor, (k + 1) / 10.0, 1e-15, "load factor");
    }
    mf_system *half = mf_test_system(slurp("tests/data/system_audit/bridle_half_near.yaml"));
    for (int i = 0; i < half->nq; i++)
        mf_assert_close(ten->steps[4].q[i], last(half)->q[i], 1e-8, "half force (m, rad)");
    mf_system_free(half);
    /* The full load is tried once the first step is cut back to 1/16 (system.c, FIRST_CUT), not
     * after the cut-backs to 1/1024: 276 Newton iterations measured (496 before, of which the
     * 10 steps from the full load down took about 145). */
    assert_true(ten->total_iterations > 0 && ten->total_iterations <= 300);
    mf_system_free(one);
    mf_system_free(ten);
}

/* The bridle at half the force on coarse lines from the same start: neither the load steps nor
 * the full load directly balance, and the reason says what to do. */
static void test_bridle_refused_says_why(void **state)
{
    (void)state;
    mf_model *m = mf_test_model(slurp("tests/data/system_audit/bridle_half_refused.yaml"), 0, NULL);
    mf_error err = {0};
    mf_system *y = mf_system_alloc(m, &err);
    assert_non_null(y);
    assert_int_equal(mf_system_run(y, &err), MF_ENOCONVERGE);
    assert_int_equal(y->failure.stage, 0);
    assert_int_equal(y->failure.step, 1);
    assert_non_null(strstr(y->failure.reason, "nor did the full load balance directly from the "
                                              "start: start the free points and bodies nearer"));
    assert_non_null(strstr(y->failure.reason, "analysis.control: arc_length"));
    mf_system_free(y);
    mf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vertical_riser),
        cmocka_unit_test(test_span_exactly_its_length),
        cmocka_unit_test(test_clump_on_stiff_seabed),
        cmocka_unit_test(test_shared_anchors),
        cmocka_unit_test(test_bridle_and_units),
        cmocka_unit_test(test_bridle_default_steps),
        cmocka_unit_test(test_bridle_refused_says_why),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
