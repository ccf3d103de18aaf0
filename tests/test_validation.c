/* Validation of the whole solver against independent references (src/analytic, themselves checked
 * by ODE shooting in test_analytic.c): the pinned elastica, the cantilever under a transverse tip
 * load (planar and 3D), the elastic catenary (hooke and garrett laws), global equilibrium of the
 * reactions in every case, and the observed order of convergence under refinement.
 * Models are written as YAML, as a user would, and read through the real reader. */
#include "support.h"

#include "analytic/analytic.h"
#include "io/result.h"
#include "model/model.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static const mf_step *last_step(const mf_solver *s)
{
    return &s->steps[s->nstep - 1];
}

/* Sum of the applied loads in model axes: weight, distributed load, point loads and end forces. */
static void applied_total(const mf_model *m, double total[3])
{
    double L = m->rod.length;
    for (int a = 0; a < 3; a++)
        total[a] = m->rod.load.uniform[a] * L;
    total[2] -= m->rod.weight * L;
    for (int i = 0; i < m->npoint; i++)
        for (int a = 0; a < 3; a++)
            total[a] += m->point[i].force[a];
    for (int a = 0; a < 3; a++)
        total[a] += m->start.force[a] + m->end.force[a];
}

/* The reactions balance every applied load: |Σ R + Σ F| <= tol * (load magnitude). */
static void assert_balance(const mf_solver *s, double tol)
{
    double total[3], scale = 0.0;
    applied_total(s->m, total);
    const mf_step *st = last_step(s);
    for (int a = 0; a < 3; a++)
        scale = fmax(scale, fabs(total[a]));
    for (int e = 0; e < st->nsupport; e++)
        for (int a = 0; a < 3; a++)
            scale = fmax(scale, fabs(st->reaction[e][a]));
    for (int a = 0; a < 3; a++) {
        double r = total[a];
        for (int e = 0; e < st->nsupport; e++)
            r += st->reaction[e][a];
        char what[64];
        snprintf(what, sizeof what, "force balance, axis %d", a);
        mf_assert_close(r, 0.0, tol * scale, what);
    }
}

/* ---- pinned-pinned elastica (docs/formulation.md §13.1) ------------------------------------- */

typedef struct {
    double deflection, shortening, rotation;
} pinned_result;

/* L = EI = 1, inextensible; a small lateral force at mid-span breaks the symmetry while the axial
 * load rises, then a stage removes it and the column re-converges on the post-buckled branch. */
static pinned_result solve_pinned(double p_over_pcr, int nodes, mf_solver **keep)
{
    char yaml[2048];
    double P = p_over_pcr * PI * PI, imperfection = 0.01 * PI * PI;
    char rest[256];
    snprintf(rest, sizeof rest,
             "discretization: {nodes: %d}\n"
             "analysis: {steps: 20}\n"
             "stages: [{steps: 1, set: {point_loads.0.force: [0, 0, 0]}}]\n",
             nodes);
    mf_test_pinned_column(yaml, sizeof yaml, P, imperfection, rest);
    mf_solver *s = mf_test_solve(yaml);
    const mf_fields *f = &last_step(s)->nodes;
    int n = f->n - 1;
    pinned_result r;
    r.deflection = f->z[n / 2];
    r.shortening = 1.0 - (f->x[n] - f->x[0]);
    /* End rotation from the slope unknowns of node 0 (planar: x', z'). */
    const double *t = s->U + s->p.lay.vec_dof[1];
    r.rotation = atan2(t[1], t[0]);
    assert_balance(s, 1e-9);
    if (keep)
        *keep = s;
    else
        mf_solver_free(s);
    return r;
}

static void pinned_case(double ratio)
{
    mf_elastica_pinned ref;
    assert_int_equal(mf_elastica_pinned_solve(ratio, &ref), 0);
    pinned_result r = solve_pinned(ratio, 21, NULL);
    print_message("pinned P/Pcr = %.3f, 21 nodes: deflection %.3e, shortening %.3e, rotation "
                  "%.3e\n",
                  ratio, r.deflection - ref.deflection, r.shortening - ref.shortening,
                  r.rotation - ref.alpha);
    mf_assert_close(r.deflection, ref.deflection, 1e-5, "mid-span deflection / L");
    mf_assert_close(r.shortening, ref.shortening, 1e-5, "end shortening / L");
    mf_assert_close(r.rotation, ref.alpha, 1e-5, "end rotation (rad)");
}

static void pinned_elastica_should_match_elliptic_integrals_at_1_152(void **state)
{
    (void)state;
    pinned_case(1.152);
}

static void pinned_elastica_should_match_elliptic_integrals_at_1_518(void **state)
{
    (void)state;
    pinned_case(1.518);
}

static void pinned_elastica_should_match_elliptic_integrals_past_crossing_at_2_541(void **state)
{
    (void)state;
    pinned_case(2.541);
    /* The pins have passed each other: the chord is negative. */
    mf_elastica_pinned ref;
    mf_elastica_pinned_solve(2.541, &ref);
    assert_true(ref.shortening > 1.0);
}

/* ---- cantilever under a dead transverse tip load -------------------------------------------- */

/* Clamped at s = 0 along +x; the tip load P = a EI/L^2 acts at angle beta from -z toward +y
 * (beta = 0: planar). Returns the tip displacement along the load and the tip x. */
static void solve_cantilever(double a, double beta, int nodes, double *along, double *x,
                             double *across)
{
    char yaml[2048];
    double fy = a * sin(beta), fz = -a * cos(beta);
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
             "  end: {force: [0, %.17g, %.17g]}\n"
             "discretization: {nodes: %d}\n"
             "analysis: {steps: 10}\n",
             fy, fz, nodes);
    mf_solver *s = mf_test_solve(yaml);
    assert_int_equal(s->p.d, beta == 0.0 ? 2 : 3);
    const mf_fields *f = &last_step(s)->nodes;
    int n = f->n - 1;
    double dy = f->y[n], dz = f->z[n];
    /* Components along the load direction (sin b, -cos b) and across it in the y-z plane. */
    *along = dy * sin(beta) - dz * cos(beta);
    *across = dy * cos(beta) + dz * sin(beta);
    *x = f->x[n];
    assert_balance(s, 1e-9);
    mf_solver_free(s);
}

static void cantilever_case(double a, double beta)
{
    mf_elastica_cantilever ref;
    assert_int_equal(mf_elastica_cantilever_solve(a, &ref), 0);
    double along, x, across;
    solve_cantilever(a, beta, 21, &along, &x, &across);
    print_message("cantilever PL^2/EI = %g, beta = %g: deflection %.3e, tip x %.3e\n", a, beta,
                  along - ref.deflection, x - ref.x);
    mf_assert_close(along, ref.deflection, 1e-5, "tip deflection along the load / L");
    mf_assert_close(x, ref.x, 1e-5, "tip position along the undeformed axis / L");
    mf_assert_close(across, 0.0, 1e-9, "tip displacement across the load plane / L");
}

static void cantilever_should_match_elliptic_integrals_for_tip_loads_1_2_5_10(void **state)
{
    (void)state;
    const double loads[] = {1, 2, 5, 10};
    for (int i = 0; i < 4; i++)
        cantilever_case(loads[i], 0.0);
}

static void cantilever_loaded_out_of_plane_should_solve_in_3d_and_match(void **state)
{
    (void)state;
    const double loads[] = {1, 10};
    for (int i = 0; i < 2; i++)
        cantilever_case(loads[i], PI / 6);
}

/* ---- elastic catenary (docs/formulation.md §13.2) ------------------------------------------- */

static void catenary_case(double EA, const char *law, int nodes, double tol, double *H_error)
{
    char yaml[2048];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 100, EI: 0, EA: %.17g, weight: 100, stretch_law: %s}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0]}\n"
             "  end: {position: [80, 0, 0]}\n"
             "discretization: {nodes: %d}\n"
             "analysis: {steps: 2}\n",
             EA, law, nodes);
    mf_solver *s = mf_test_solve(yaml);
    mf_catenary ref;
    assert_int_equal(mf_catenary_solve(100, 100, EA,
                                       !strcmp(law, "garrett") ? MF_LAW_GARRETT : MF_LAW_HOOKE, 80,
                                       0, &ref),
                     0);
    const mf_step *st = last_step(s);
    double Tmax = sqrt(ref.H * ref.H + ref.Va * ref.Va);
    /* Support forces on the rod: start (-H, -Va), end (H, Va + wL). */
    double want[2][3] = {{-ref.H, 0, -ref.Va}, {ref.H, 0, ref.Va + 100 * 100}};
    double worst = 0.0;
    for (int e = 0; e < 2; e++)
        for (int a = 0; a < 3; a++)
            worst = fmax(worst, fabs(st->reaction[e][a] - want[e][a]) / Tmax);
    print_message("catenary EA = %g, %s, %d nodes: reactions within %.2e of T_max\n", EA, law,
                  nodes, worst);
    for (int e = 0; e < 2; e++)
        for (int a = 0; a < 3; a++) {
            char what[64];
            snprintf(what, sizeof what, "catenary reaction, end %d axis %d", e, a);
            mf_assert_close(st->reaction[e][a], want[e][a], tol * Tmax, what);
        }
    if (H_error) *H_error = fabs(-st->reaction[0][0] - ref.H) / ref.H;
    assert_balance(s, 1e-9);
    mf_solver_free(s);
}

static void catenary_should_match_irvine_at_small_stretch(void **state)
{
    (void)state;
    catenary_case(1e7, "hooke", 41, 1e-6, NULL); /* stretch about 0.06 % */
}

static void catenary_should_match_irvine_at_five_percent_stretch(void **state)
{
    (void)state;
    catenary_case(1.2e5, "hooke", 41, 1e-6, NULL); /* stretch up to 5 % */
}

static void catenary_with_garrett_law_should_match_its_own_reference(void **state)
{
    (void)state;
    catenary_case(1e5, "garrett", 41, 1e-6, NULL);
    catenary_case(1e7, "garrett", 41, 1e-6, NULL);
}

/* ---- a clamp on an extensible rod fixes the direction, not the stretch ----------------------- */

/* A riser hanging from a clamped hang-off: straight down with tension T(s) = w (L - s) and
 * stretch 1 + T/EA (hooke). Fixing the whole slope vector would force zero strain at the clamp,
 * where the tension is largest (docs/formulation.md §15). The weak form's bending term EI r''·r''
 * also carries the stretch gradient (r'' = ν' t on a straight rod), which the natural conditions at
 * the ends set to zero within a layer of width √(EI/EA): the interpolated tension (2.5) and |r'|
 * differed from the string values there by O(strain), 1.5e-4 of T at 5 % strain. The reported
 * tension is now recovered from the ends' equilibrium and the stretch is the law's of it
 * (docs/accuracy.md): both are the string values at the hang-off, at either strain. */
static void hanging_riser(double EA, double *tension_error, double *stretch_error)
{
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 100, EI: 1.0e4, EA: %.17g, weight: 500}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], tangent: [0, 0, -1]}\n"
             "discretization: {nodes: 21}\n"
             "analysis: {steps: 4}\n",
             EA);
    mf_solver *s = mf_test_solve(yaml);
    const mf_step *st = last_step(s);
    double W = 500 * 100;
    mf_assert_rel(st->reaction[0][2], W, 1e-9, 1.0, "hang-off vertical reaction");
    const mf_fields *f = &st->nodes;
    /* Bottom position: -∫(1 + w(L-s)/EA) ds = -(L + w L^2 / (2 EA)), a global quantity. */
    mf_assert_rel(f->z[f->n - 1], -(100 + 500 * 100.0 * 100 / (2 * EA)), 1e-7, 1.0,
                  "bottom end's depth");
    mf_assert_close(f->x[f->n - 1], 0.0, 1e-9, "bottom end stays under the hang-off");
    *tension_error = fabs(f->tension[0] - W) / W;
    *stretch_error = fabs(f->stretch[0] - (1 + W / EA));
    assert_balance(s, 1e-9);
    mf_solver_free(s);
}

static void clamp_should_leave_the_stretch_free_on_a_hanging_riser(void **state)
{
    (void)state;
    double t6, s6, t8, s8;
    hanging_riser(1e6, &t6, &s6);
    hanging_riser(1e8, &t8, &s8);
    print_message("hang-off tension error %.2e (5 %% strain), %.2e (0.05 %%)\n", t6, t8);
    assert_true(t6 < 1e-9 && s6 < 1e-9);
    assert_true(t8 < 1e-9 && s8 < 1e-9);
}

/* ---- stages: a moving support and pay-out ---------------------------------------------------- */

/* The catenary's far support moves, then line is paid out (rod.length grows, the node set is
 * redistributed and the state carried over through the shape functions): every stage's final
 * state must be the elastic catenary of its geometry. */
static void stages_should_move_the_support_and_pay_out_line_onto_the_catenary(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends:\n"
                       "  start: {position: [0, 0, 0]}\n"
                       "  end: {position: [80, 0, 0]}\n"
                       "discretization: {nodes: 41}\n"
                       "analysis: {steps: 1}\n"
                       "stages:\n"
                       "  - {steps: 5, set: {ends.end.position: [70, 0, 10]}}\n"
                       "  - {steps: 4, set: {rod.length: 110}}\n";
    mf_solver *s = mf_test_solve(yaml);
    assert_int_equal(s->nstep, 1 + 5 + 4);
    const double geometry[2][3] = {{100, 70, 10}, {110, 70, 10}}; /* L0, X, Z */
    const int at[2] = {5, 9};                                     /* step index */
    for (int g = 0; g < 2; g++) {
        const mf_step *st = &s->steps[at[g]];
        assert_int_equal(st->stage, g + 1);
        mf_catenary ref;
        assert_int_equal(mf_catenary_solve(geometry[g][0], 100, 1e7, MF_LAW_HOOKE, geometry[g][1],
                                           geometry[g][2], &ref),
                         0);
        double Tmax = hypot(ref.H, ref.Va + 100 * geometry[g][0]);
        mf_assert_close(-st->reaction[0][0], ref.H, 1e-6 * Tmax, "stage H");
        mf_assert_close(-st->reaction[0][2], ref.Va, 1e-6 * Tmax, "stage anchor V");
        mf_assert_close(st->reaction[1][2], ref.Va + 100 * geometry[g][0], 1e-6 * Tmax,
                        "stage end V");
        mf_assert_close(st->nodes.s[st->nodes.n - 1], geometry[g][0], 1e-12, "nodes span L");
    }
    mf_solver_free(s);
}

/* Pay-out while the vessel moves: a stage that lengthens the line and moves the fairlead, then
 * one that moves the fairlead on. Each stage's final state is the laid catenary of its length
 * and fairlead (the node set is rebuilt over each new length). */
static void payout_should_end_each_stage_on_the_laid_catenary(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                       "seabed: {z: 0, stiffness: 1.0e7}\n"
                       "discretization: {nodes: 121}\n"
                       "analysis: {steps: 2}\n"
                       "stages:\n"
                       "  - {steps: 5, set: {rod.length: 180, ends.end.position: [140, 0, 50]}}\n"
                       "  - {steps: 5, set: {ends.end.position: [160, 0, 50]}}\n"
                       "output: {samples: 601}\n";
    mf_solver *s = mf_test_solve(yaml);
    const double geometry[3][3] = {{150, 120, 50}, {180, 140, 50}, {180, 160, 50}};
    const int at[3] = {1, 6, 11};
    for (int g = 0; g < 3; g++) {
        const mf_step *st = &s->steps[at[g]];
        mf_catenary_laid ref;
        assert_int_equal(
            mf_catenary_laid_solve(geometry[g][0], 100, 1e7, geometry[g][1], geometry[g][2], &ref),
            0);
        double TF = hypot(ref.H, ref.VF), tf = hypot(st->reaction[1][0], st->reaction[1][2]);
        double td[8];
        int ntd = mf_touchdowns(&st->samples, 0.0, 1e-5, geometry[g][0] / 120.0, td, 8);
        print_message("pay-out stage %d: fairlead tension %.4f (analytic %.4f), touchdown %.3f "
                      "(%.3f)\n",
                      st->stage, tf, TF, ntd ? td[0] : -1.0, ref.LB);
        mf_assert_rel(tf, TF, 1e-4, 1.0, "pay-out fairlead tension");
        assert_int_equal(ntd, 1);
        mf_assert_close(td[0], ref.LB, 0.01 * geometry[g][0], "pay-out touchdown");
    }
    mf_solver_free(s);
}

/* ---- attachments ---------------------------------------------------------------------------- */

/* A point of the catenary held where the catenary passes anyway: it must carry no load, and the
 * ends' reactions stay Irvine's. A node is placed at the attachment (here s = 37, between the
 * nodes of a uniform set). */
static void attachment_on_the_equilibrium_path_should_carry_no_load(void **state)
{
    (void)state;
    mf_catenary ref;
    assert_int_equal(mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &ref), 0);
    double x, z, T;
    mf_catenary_eval(&ref, 37.0, &x, &z, &T);
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
             "attachments: [{s: 37, position: [%.17g, 0, %.17g]}]\n"
             "discretization: {nodes: 41}\n"
             "analysis: {steps: 1}\n",
             x, z);
    mf_solver *s = mf_test_solve(yaml);
    const mf_step *st = last_step(s);
    double Tmax = hypot(ref.H, ref.Va);
    assert_int_equal(st->nsupport, 3);
    print_message("attachment reaction [%.3e, %.3e, %.3e]\n", st->reaction[2][0],
                  st->reaction[2][1], st->reaction[2][2]);
    for (int a = 0; a < 3; a++)
        mf_assert_close(st->reaction[2][a], 0.0, 1e-6 * Tmax, "attachment");
    mf_assert_close(-st->reaction[0][0], ref.H, 1e-6 * Tmax, "H with an attachment");
    assert_balance(s, 1e-9);
    int node = s->p.end[2].node;
    mf_assert_close(s->p.basis->node_s[node], 37.0, 0.0, "a node at the attachment");
    mf_solver_free(s);
}

/* ---- a line resting on a flat frictionless seabed (docs/formulation.md §13.3) ---------------- */

/* Anchor on the seabed, fairlead above; EI = 0, a stiff penalty seabed. The start is the analytic
 * laid catenary (src/solver/initial.c), the answer the discrete equilibrium with penalty contact.
 * The seabed pushes only vertically, so the horizontal reactions balance exactly. At 121 nodes
 * the fairlead tension is within 1e-5 and the touchdown within 1 % of the length; the touchdown
 * is less sharp than the reactions because the curvature jumps there (EI = 0), which a
 * high-order interpolant resolves only with nodes graded toward it. */
static void laid_line_should_match_the_catenary_on_a_frictionless_seabed(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                       "seabed: {z: 0, stiffness: 1.0e7}\n"
                       "discretization: {nodes: 121}\n"
                       "analysis: {steps: 2}\n"
                       "output: {samples: 601}\n";
    mf_solver *s = mf_test_solve(yaml);
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50, &ref), 0);
    const mf_step *st = last_step(s);
    double TF = hypot(ref.H, ref.VF), tf = hypot(st->reaction[1][0], st->reaction[1][2]);
    print_message("laid line, 121 nodes: fairlead tension %.6f (analytic %.6f), H %.6f (%.6f)\n",
                  tf, TF, st->reaction[1][0], ref.H);
    mf_assert_rel(tf, TF, 1e-5, 1.0, "fairlead tension");
    mf_assert_rel(st->reaction[1][0], ref.H, 1e-4, 1.0, "horizontal tension");
    mf_assert_close(st->reaction[0][0] + st->reaction[1][0], 0.0, 1e-8 * TF,
                    "horizontal reactions balance (frictionless seabed)");
    double td[8];
    int ntd = mf_touchdowns(&st->samples, 0.0, 100 / 1.0e7, 150 / 120.0, td, 8);
    assert_int_equal(ntd, 1);
    print_message("touchdown s = %.4f (analytic %.4f)\n", td[0], ref.LB);
    mf_assert_close(td[0], ref.LB, 0.01 * 150, "touchdown");
    mf_solver_free(s);
}

/* ---- convergence order ---------------------------------------------------------------------- */

/* Hermite RPIM with degree-4 completeness on the default support (1.5 spacings: the same four
 * nodes for every point of an interval, so the trial field is C1 across nodes): the study of
 * docs/defaults.md observes order 6 on the elastica and the catenary. Orders are asserted on
 * errors above the arithmetic floor (1e-9 relative), below which they mean nothing. */
static void errors_should_fall_at_sixth_order_under_refinement(void **state)
{
    (void)state;
    const int N[4] = {11, 21, 41, 81};
    double ep[4], ec[4];
    mf_elastica_pinned ref;
    mf_elastica_pinned_solve(2.541, &ref);
    for (int k = 0; k < 4; k++) {
        pinned_result r = solve_pinned(2.541, N[k], NULL);
        ep[k] = fabs(r.shortening - ref.shortening);
        catenary_case(1e7, "hooke", N[k], 1.0, &ec[k]);
    }
    print_message("nodes   pinned 2.541 shortening   order   catenary H (relative)   order\n");
    for (int k = 0; k < 4; k++)
        print_message("%5d   %.3e               %5.2f   %.3e               %5.2f\n", N[k], ep[k],
                      k ? mf_test_order(ep[k - 1], ep[k], N[k - 1], N[k]) : 0.0, ec[k],
                      k ? mf_test_order(ec[k - 1], ec[k], N[k - 1], N[k]) : 0.0);
    for (int k = 1; k < 4; k++) {
        if (ep[k] > 1e-9) assert_true(mf_test_order(ep[k - 1], ep[k], N[k - 1], N[k]) > 4.5);
        if (ec[k] > 1e-9) assert_true(mf_test_order(ec[k - 1], ec[k], N[k - 1], N[k]) > 4.5);
    }
    assert_true(ep[3] < 1e-8 && ec[3] < 1e-9);
}

/* A chain held at its top, free at its foot with a clump weight C: a vertical line whose
 * tension is the weight below each point, T(s) = w (L - s) + C, and whose stretch is 1 + T/EA
 * (hooke), so its foot hangs at z = -(L + (w L^2/2 + C L)/EA). With EI = 0 it starts from that
 * tension (a start with none has no transverse stiffness: soak fault 03). */
static void hanging_chain_should_carry_the_weight_below_each_point(void **state)
{
    (void)state;
    const double L = 100, w = 100, EA = 1e7, C = 1000;
    const char *EI[] = {"0", "10"};
    for (int k = 0; k < 2; k++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 100, EI: %s, EA: 1.0e7, weight: 100}\n"
                 "ends:\n  start: {position: [0, 0, 0]}\n  end: {force: [0, 0, -1000]}\n",
                 EI[k]);
        mf_solver *s = mf_test_solve(yaml);
        const mf_fields *f = &last_step(s)->nodes;
        for (int i = 0; i < f->n; i++) {
            double T = w * (L - f->s[i]) + C;
            mf_assert_rel(f->tension[i], T, 1e-7, w * L, "chain tension");
            mf_assert_close(f->x[i], 0.0, 1e-12 * L, "chain hangs vertically");
        }
        mf_assert_rel(f->z[f->n - 1], -(L + (w * L * L / 2 + C * L) / EA), 1e-12, L, "foot");
        mf_assert_rel(last_step(s)->reaction[0][2], w * L + C, 1e-10, 1.0, "top reaction");
        mf_solver_free(s);
    }
}

/* A cable whose far end slides on a vertical-free rail (fixed: yz, pulled along x by H = 5000 N)
 * at height 20, L = 100, w = 100, EA = 1e7: the elastic catenary with that H whose end is at
 * z = 20 (Va found by bisection on z(L)), against the solved end position and start reaction.
 * With initial: auto it used to start straight and fail with a singular tangent (issue 11). */
static void sliding_cable_end_should_settle_where_the_catenary_puts_it(void **state)
{
    (void)state;
    const double L = 100, w = 100, EA = 1e7, H = 5000, Z = 20;
    mf_catenary c = {.L0 = L, .w = w, .EA = EA, .law = MF_LAW_HOOKE, .H = H, .Va = 0};
    double lo = -w * L, hi = 0.0, x, z, T;
    for (int it = 0; it < 200; it++) {
        c.Va = 0.5 * (lo + hi);
        mf_catenary_eval(&c, L, &x, &z, &T);
        if (z > Z) hi = c.Va; else lo = c.Va;
    }
    mf_catenary_eval(&c, L, &x, &z, &T);
    mf_solver *s = mf_test_solve(
        "rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}\n"
        "ends:\n  start: {position: [0, 0, 0]}\n"
        "  end: {position: [80, 0, 20], fixed: yz, force: [5000, 0, 0]}\n"
        "discretization: {nodes: 41}\n");
    const mf_step *st = last_step(s);
    const mf_fields *f = &st->nodes;
    print_message("sliding end: x = %.9f (catenary %.9f), start reaction z %.6f (%.6f)\n",
                  f->x[f->n - 1], x, st->reaction[0][2], -c.Va);
    mf_assert_rel(f->x[f->n - 1], x, 1e-7, L, "where the end slides to");
    mf_assert_rel(st->reaction[0][0], -H, 1e-9, H, "start reaction x");
    mf_assert_rel(st->reaction[0][2], -c.Va, 1e-7, w * L, "start reaction z");
    mf_solver_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pinned_elastica_should_match_elliptic_integrals_at_1_152),
        cmocka_unit_test(pinned_elastica_should_match_elliptic_integrals_at_1_518),
        cmocka_unit_test(pinned_elastica_should_match_elliptic_integrals_past_crossing_at_2_541),
        cmocka_unit_test(cantilever_should_match_elliptic_integrals_for_tip_loads_1_2_5_10),
        cmocka_unit_test(cantilever_loaded_out_of_plane_should_solve_in_3d_and_match),
        cmocka_unit_test(catenary_should_match_irvine_at_small_stretch),
        cmocka_unit_test(catenary_should_match_irvine_at_five_percent_stretch),
        cmocka_unit_test(catenary_with_garrett_law_should_match_its_own_reference),
        cmocka_unit_test(clamp_should_leave_the_stretch_free_on_a_hanging_riser),
        cmocka_unit_test(stages_should_move_the_support_and_pay_out_line_onto_the_catenary),
        cmocka_unit_test(laid_line_should_match_the_catenary_on_a_frictionless_seabed),
        cmocka_unit_test(attachment_on_the_equilibrium_path_should_carry_no_load),
        cmocka_unit_test(payout_should_end_each_stage_on_the_laid_catenary),
        cmocka_unit_test(errors_should_fall_at_sixth_order_under_refinement),
        cmocka_unit_test(hanging_chain_should_carry_the_weight_below_each_point),
        cmocka_unit_test(sliding_cable_end_should_settle_where_the_catenary_puts_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
