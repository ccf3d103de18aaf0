/* End tensions and strain (issue 14, item 3; docs/accuracy.md): the tension reported at s = 0 and
 * s = L is the end force along the end tangent (a support's reaction and the applied force), at
 * any node count and with bending stiffness; the stretch is the law's stretch of the reported
 * tension; the summary's maximum tension of a hanging riser sits at its hang-off. */
#include "support.h"

#include "analytic/analytic.h"
#include "io/result.h"
#include "physics/law.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const mf_step *last_step(const mf_solver *s)
{
    return &s->steps[s->nstep - 1];
}

/* The unit tangent at node `node` of the last state, model axes, from its slope unknowns (the
 * Kronecker property: they are r'(s_j)), independent of the fields being tested. */
static void node_tangent(const mf_solver *s, int node, double t[3])
{
    const double *slope = s->U + s->p.lay.vec_dof[2 * node + 1];
    double len = 0.0;
    t[0] = t[1] = t[2] = 0.0;
    for (int c = 0; c < s->p.d; c++) {
        t[s->p.axis[c]] = slope[c];
        len += slope[c] * slope[c];
    }
    for (int a = 0; a < 3; a++)
        t[a] /= sqrt(len);
}

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The end tensions of the last step against the end forces along the end tangents: T(0) =
 * -P_0·t(0), T(L) = P_L·t(L), P the support's reaction plus the applied force (load factor 1
 * at the last step). Returns the larger error relative to scale. */
static double end_tension_error(const mf_solver *s, const double P_applied[2][3], double scale)
{
    const mf_step *st = last_step(s);
    const mf_fields *f = &st->nodes;
    int last = f->n - 1;
    double t0[3], tL[3], P0[3], PL[3];
    node_tangent(s, 0, t0);
    node_tangent(s, last, tL);
    for (int a = 0; a < 3; a++) {
        P0[a] = st->reaction[0][a] + P_applied[0][a];
        PL[a] = st->reaction[1][a] + P_applied[1][a];
    }
    double e0 = fabs(f->tension[0] + dot(P0, t0)), eL = fabs(f->tension[last] - dot(PL, tL));
    /* The samples end at the same points. */
    const mf_fields *g = &st->samples;
    if (g->n >= 2) {
        e0 = fmax(e0, fabs(g->tension[0] - f->tension[0]));
        eL = fmax(eL, fabs(g->tension[g->n - 1] - f->tension[last]));
    }
    return fmax(e0, eL) / scale;
}

/* ---- the clamped hanging riser: top tension w L at any node count ----------------------------- */

/* EI = 1e6, EA = 1e9, w = 500, L = 200, clamped at the hang-off along `tangent`, the bottom end
 * free. Whatever the clamp's direction, the riser's weight hangs from the hang-off: the reaction
 * is (0, 0, w L), and T(0) its component along the clamp direction. */
static mf_solver *riser(int nodes, const char *tangent)
{
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 200, EI: 1.0e6, EA: 1.0e9, weight: 500}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], tangent: %s}\n"
             "discretization: {nodes: %d}\n"
             "analysis: {steps: 4}\n"
             "output: {samples: 401}\n",
             tangent, nodes);
    return mf_test_solve(yaml);
}

static void riser_top_tension_should_be_its_reaction_at_any_node_count(void **state)
{
    (void)state;
    const double W = 500 * 200.0, none[2][3] = {{0}};
    const int counts[] = {21, 81, 161, 641};
    for (int k = 0; k < 4; k++) {
        mf_solver *s = riser(counts[k], "[0, 0, -1]");
        const mf_step *st = last_step(s);
        const mf_fields *f = &st->nodes;
        print_message("riser, %d nodes: T(0) = %.10g (w L = %.10g), reaction %.10g\n", counts[k],
                      f->tension[0], W, st->reaction[0][2]);
        mf_assert_rel(end_tension_error(s, none, W), 0.0, 1, 1e-7, "T(0), T(L) against reactions");
        mf_assert_rel(f->tension[0], W, 1e-7, 1.0, "riser top tension against w L");
        mf_assert_close(f->tension[f->n - 1], 0.0, 1e-7 * W, "riser's free bottom end");
        /* Straight down: T(s) = w (L - s) all along, on the samples too. */
        const mf_fields *g = &st->samples;
        for (int i = 0; i < g->n; i++)
            mf_assert_close(g->tension[i], 500 * (200 - g->s[i]), 1e-7 * W, "riser T(s)");
        /* The summary's maximum is the hang-off's. */
        mf_summary sum;
        mf_result_summary(s, &sum);
        mf_assert_close(sum.max_tension_s, 0.0, 0.0, "maximum tension at the hang-off");
        mf_assert_rel(sum.max_tension, W, 1e-7, 1.0, "maximum tension");
        mf_solver_free(s);
    }
}

/* A clamp 36.87° off the vertical (tangent (0.6, 0, -0.8)): the reaction keeps its vertical
 * w L, whose shear part 0.6 w L is normal to the end tangent; the tension is 0.8 w L. The
 * interpolated (2.5) at the clamp was 69,599 on 81 nodes (13 % low) before the recovery. */
static void tension_at_an_oblique_clamp_should_leave_out_the_shear(void **state)
{
    (void)state;
    const double W = 500 * 200.0, none[2][3] = {{0}};
    const int counts[] = {21, 81, 641};
    for (int k = 0; k < 3; k++) {
        mf_solver *s = riser(counts[k], "[0.6, 0, -0.8]");
        const mf_step *st = last_step(s);
        mf_assert_close(st->reaction[0][0], 0.0, 1e-9 * W, "no horizontal reaction");
        mf_assert_rel(st->reaction[0][2], W, 1e-9, 1.0, "vertical reaction w L");
        mf_assert_rel(end_tension_error(s, none, W), 0.0, 1, 1e-7, "T(0) against the reaction");
        mf_assert_rel(st->nodes.tension[0], 0.8 * W, 1e-7, 1.0, "T(0) = 0.8 w L");
        mf_solver_free(s);
    }
}

/* ---- a hanging rod with EI = 20 --------------------------------------------------------------- */

/* The default catenary's chain with EI = 20 N m², pinned, then clamped at 45° downwards at the
 * start: the end tensions are the reactions along the end tangents on 41 and 641 nodes (the
 * interpolated (2.5) was off by up to 1.5e-3 at the ends). */
static void hanging_rod_end_tensions_should_be_its_reactions(void **state)
{
    (void)state;
    const double none[2][3] = {{0}};
    const char *starts[] = {"{position: [0, 0, 0]}",
                            "{position: [0, 0, 0], tangent: [0.70710678, 0, -0.70710678]}"};
    const int counts[] = {41, 641};
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < 2; k++) {
            char yaml[512];
            snprintf(yaml, sizeof yaml,
                     "rod: {length: 100, EI: 20, EA: 1.0e7, weight: 100}\n"
                     "ends:\n  start: %s\n  end: {position: [80, 0, 0]}\n"
                     "discretization: {nodes: %d}\n"
                     "analysis: {steps: 2}\n"
                     "output: {samples: 101}\n",
                     starts[c], counts[k]);
            mf_solver *s = mf_test_solve(yaml);
            double e = end_tension_error(s, none, 6033.7287);
            print_message("rod EI = 20, %s, %d nodes: end tensions within %.2e\n",
                          c ? "clamped" : "pinned", counts[k], e);
            mf_assert_rel(e, 0.0, 1, 1e-7, "end tensions against the reactions");
            mf_solver_free(s);
        }
}

/* ---- a free end with an applied force ---------------------------------------------------------- */

/* A cantilever (clamped level at s = 0) with a force (1000, 0, -2000) on its free end and its
 * weight: T(L) = P·t(L), the force along the deflected tip's tangent (EI = 1e4: the force's part
 * normal to t is the tip's shear). */
static void free_end_tension_should_be_the_applied_force_along_the_tangent(void **state)
{
    (void)state;
    const int counts[] = {21, 81};
    for (int k = 0; k < 2; k++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 10, EI: 1.0e4, EA: 1.0e7, weight: 10}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                 "  end: {force: [1000, 0, -2000]}\n"
                 "discretization: {nodes: %d}\n"
                 "analysis: {steps: 10}\n",
                 counts[k]);
        mf_solver *s = mf_test_solve(yaml);
        const double applied[2][3] = {{0, 0, 0}, {1000, 0, -2000}};
        double tL[3];
        node_tangent(s, last_step(s)->nodes.n - 1, tL);
        print_message("cantilever, %d nodes: tip tangent (%.4f, %.4f), T(L) = %.10g\n", counts[k],
                      tL[0], tL[2], last_step(s)->nodes.tension[last_step(s)->nodes.n - 1]);
        assert_true(fabs(tL[2]) > 0.3); /* deflected: the shear part is not small */
        mf_assert_rel(end_tension_error(s, applied, 2236.0), 0.0, 1, 1e-7,
                      "end tensions against the end forces");
        mf_solver_free(s);
    }
}

/* ---- strain: the law's stretch of the reported tension ---------------------------------------- */

/* The default example (examples/catenary.yaml) on 21 nodes: ν - 1 = T/EA at every node and
 * sample to 1e-9 of the strain (it was 4.8 % off before), and the tension itself within 1e-6
 * of Irvine's elastic catenary. garrett: T = ½ EA ν (ν² - 1) of the reported ν; EA = inf: ν = 1. */
/* The strain's largest error against T/EA (hooke) over the last step's nodes and samples,
 * relative to the largest strain. */
static double strain_error(const mf_solver *s, mf_law law, double EA)
{
    const mf_step *st = last_step(s);
    const mf_fields *sets[2] = {&st->nodes, &st->samples};
    double worst = 0.0, top = 0.0;
    for (int g = 0; g < 2; g++)
        for (int i = 0; i < sets[g]->n; i++) {
            double T = sets[g]->tension[i], nu = sets[g]->stretch[i];
            double want = law == MF_LAW_HOOKE ? T / EA : mf_law_strain_of_tension(law, EA, T, NULL);
            worst = fmax(worst, fabs((nu - 1.0) - want));
            top = fmax(top, fabs(want));
        }
    return worst / top;
}

static mf_solver *catenary_example(int nset, const char *const *sets)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model *m = mf_model_read(mf_test_path("examples/catenary.yaml"), nset, sets, &err);
    if (!m) {
        print_error("%s: %s\n", err.where, err.message);
        fail();
    }
    mf_solver *s = mf_test_solve_model(m);
    mf_model_free(m);
    return s;
}

/* The default example (examples/catenary.yaml) on 21 nodes: ν - 1 = T/EA at every node and
 * sample to 1e-9 of the strain (|r'| - 1 was 4.8 % off), and the tension within 1e-6 of Irvine's
 * elastic catenary. garrett: ν - 1 is the law's strain of T (physics/law.c, an independent
 * Newton solve of its cubic, checked here through T(ν)); EA = inf: ν = 1. */
static void stretch_should_follow_the_law_from_the_tension(void **state)
{
    (void)state;
    const char *sets[] = {"discretization.nodes=21", "output.samples=101",
                          "rod.stretch_law=garrett", "rod.EA=.inf"};
    mf_solver *s = catenary_example(2, sets);
    double e = strain_error(s, MF_LAW_HOOKE, 1e7);
    print_message("catenary, 21 nodes: strain against T/EA within %.2e\n", e);
    mf_assert_close(e, 0.0, 1e-9, "strain against T/EA");
    mf_catenary ref;
    assert_int_equal(mf_catenary_solve(100, 100, 1e7, MF_LAW_HOOKE, 80, 0, &ref), 0);
    const mf_fields *g = &last_step(s)->samples;
    double Tmax = sqrt(ref.H * ref.H + ref.Va * ref.Va), worst = 0.0;
    for (int i = 0; i < g->n; i++) {
        double x, z, T;
        mf_catenary_eval(&ref, g->s[i], &x, &z, &T);
        worst = fmax(worst, fabs(g->tension[i] - T) / Tmax);
    }
    print_message("catenary, 21 nodes: tension within %.2e of Irvine's\n", worst);
    mf_assert_close(worst, 0.0, 1e-6, "tension against Irvine");
    mf_solver_free(s);

    s = catenary_example(3, sets);
    const mf_fields *f = &last_step(s)->nodes;
    for (int i = 0; i < f->n; i++)
        mf_assert_rel(mf_law_tension_of_stretch(MF_LAW_GARRETT, 1e7, f->stretch[i], NULL),
                      f->tension[i], 1e-9, 1.0, "garrett: T(nu) of the reported stretch");
    mf_assert_close(strain_error(s, MF_LAW_GARRETT, 1e7), 0.0, 1e-9, "garrett strain");
    mf_solver_free(s);

    const char *inext[] = {sets[0], sets[1], sets[3]};
    s = catenary_example(3, inext);
    f = &last_step(s)->nodes;
    for (int i = 0; i < f->n; i++)
        mf_assert_close(f->stretch[i], 1.0, 0.0, "EA = inf: no stretch");
    mf_solver_free(s);
}

/* ---- a seabed, an attachment, friction ------------------------------------------------------- */

/* A cable lying between anchors 200 m apart with 4 m of slack, hooked at mid-span (an
 * attachment) and lifted to 4 m, then dragged 10 m sideways (3D), on a seabed with friction mu
 * (tests/test_friction.c's snag). The end tensions are the anchors' reactions along the end
 * tangents in every step. Without friction the tension is integrated through the seabed's
 * reaction and the hook's force: away from the hook it agrees with the cable's λ/(1 - λ/EA)
 * (hooke, EI = 0: T = λν), the solver's own unknown. With friction the interpolated tension is
 * corrected at the ends (docs/accuracy.md). */
static void snag_end_tensions_should_be_the_anchor_reactions(void **state)
{
    (void)state;
    const char *mus[] = {"0", "0.3"};
    for (int k = 0; k < 2; k++) {
        char yaml[1024];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 204, EI: 0, EA: 1.0e7, weight: 100}\n"
                 "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}\n"
                 "attachments: [{s: 102, position: [0, 0, 3]}]\n"
                 "seabed: {z: 0, stiffness: 1.0e5, friction: %s}\n"
                 "discretization: {nodes: 101}\n"
                 "analysis: {steps: 1}\n"
                 "output: {samples: 205}\n"
                 "stages:\n"
                 "  - {steps: 5, set: {attachments.0.position: [0, 0, 4]}}\n"
                 "  - {steps: 10, set: {attachments.0.position: [0, 10, 4]}}\n",
                 mus[k]);
        mf_solver *s = mf_test_solve(yaml);
        assert_int_equal(s->p.d, 3);
        const mf_step *st = last_step(s);
        const double none[2][3] = {{0}};
        double scale = fabs(st->reaction[2][2]);
        double e = end_tension_error(s, none, scale);
        print_message("snag, mu = %s: end tensions within %.2e of the hook's load\n", mus[k], e);
        mf_assert_rel(e, 0.0, 1, 1e-7, "snag end tensions against the anchors' reactions");
        if (k == 0) {
            const mf_fields *f = &st->nodes;
            double worst = 0.0;
            for (int i = 0; i < f->n; i++) {
                if (fabs(f->s[i] - 102) < 10) continue; /* the hook's kink */
                double lam = f->lambda[i];
                worst = fmax(worst, fabs(f->tension[i] - lam / (1 - lam / 1e7)) / scale);
            }
            print_message("snag, mu = 0: recovered T against the cable's T(λ) within %.2e\n",
                          worst);
            /* λ ripples by about 1 N near the touchdowns (the recovered T by 0.02 N); leaving out
             * the seabed's reaction or the hook's force would be off by thousands. */
            mf_assert_close(worst, 0.0, 2e-3, "recovered tension against T(λ)");
        }
        mf_solver_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(riser_top_tension_should_be_its_reaction_at_any_node_count),
        cmocka_unit_test(tension_at_an_oblique_clamp_should_leave_out_the_shear),
        cmocka_unit_test(hanging_rod_end_tensions_should_be_its_reactions),
        cmocka_unit_test(free_end_tension_should_be_the_applied_force_along_the_tangent),
        cmocka_unit_test(stretch_should_follow_the_law_from_the_tension),
        cmocka_unit_test(snag_end_tensions_should_be_the_anchor_reactions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
