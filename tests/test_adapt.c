/* Adaptive nodes (discretization.tolerance, src/solver/adapt.c, docs/accuracy.md "Adaptive
 * nodes"), through the public API: with a tolerance and no positions list, the true error
 * against an independent reference of src/analytic is within the tolerance, the loop says it met
 * it, and the nodes gather where the solution needs them. */
#include "support.h"

#include "analytic/analytic.h"
#include "analytic/segcat.h"
#include "mfrod.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static mf_solver_handle *solve(const char *yaml, mf_solution_info *in)
{
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model_handle *m = mf_model_from_string(yaml, "test.yaml", &err);
    if (!m) print_message("%s\n", err.message);
    assert_non_null(m);
    mf_solver_handle *s = mf_solver_create(m, &err);
    assert_non_null(s);
    int rc = mf_solver_solve(s, &err);
    if (rc != MF_OK) print_message("%s\n", err.message);
    assert_int_equal(rc, MF_OK);
    assert_int_equal(mf_solver_info(s, in, &err), MF_OK);
    mf_model_destroy(m);
    print_message("  %d nodes in %d passes, estimate %.3g (tolerance %.3g), met %d\n", in->nodes,
                  in->adapt_passes, in->adapt_estimate, in->adapt_tolerance, in->adapt_met);
    return s;
}

/* The mean node spacing over [a, b] of the last step. */
/* The largest error of the last step's end reactions against the piecewise catenary ref, over
 * its largest force component. */
static double reaction_error(const mf_solver_handle *s, int step, const mf_segcat *ref)
{
    double r0[3], r1[3];
    assert_int_equal(mf_solver_reactions(s, step, r0, r1, NULL), MF_OK);
    double scale = fmax(fabs(ref->H), fmax(fabs(ref->Va), fabs(ref->Vb)));
    return fmax(fmax(fabs(r0[0] + ref->H), fabs(r0[2] + ref->Va)),
                fmax(fabs(r1[0] - ref->H), fabs(r1[2] - ref->Vb))) /
           scale;
}

static double spacing_over(const mf_solver_handle *s, int step, double a, double b)
{
    mf_field_view v;
    assert_int_equal(mf_solver_nodes(s, step, &v, NULL), MF_OK);
    int first = -1, last = -1;
    for (int i = 0; i < v.n; i++)
        if (v.s[i] >= a && v.s[i] <= b) {
            if (first < 0) first = i;
            last = i;
        }
    if (last > first) return (v.s[last] - v.s[first]) / (last - first);
    /* no two nodes there: the interval that holds the middle */
    for (int i = 0; i + 1 < v.n; i++)
        if (v.s[i + 1] >= 0.5 * (a + b)) return v.s[i + 1] - v.s[i];
    fail();
    return 0;
}

/* The laid catenary (issue 14: L = 150, w = 100, EA = 1e7, anchor on the seabed at the origin,
 * fairlead at (120, 0, 50), or the same turned by `turn` degrees about z: (120 cos, 120 sin,
 * 50), a 3D model) from 41 even nodes with tolerance tol. The penalty bed carries the laid part
 * w/k below its surface: the reference is the laid catenary to a fairlead w/k higher. Touchdown
 * to 0.05 m and to half its layer sqrt(H / k), fairlead tension to tol, the anchor's vertical
 * reaction (the line's weight on the bed's layer next to it, w sqrt(H / k)) to tol of the largest
 * reaction against the same model on nodes graded at the anchor and the touchdown to an eighth of
 * the layer (at most 2 mm), and the spacing at the touchdown finer than over the suspended span
 * near the fairlead. */
static void laid_case(double k, double turn, double tol)
{
    const double L = 150, w = 100, EA = 1e7, X = 120, Z = 50, pi = 3.14159265358979323846;
    const double c = cos(turn * pi / 180), sn = sin(turn * pi / 180);
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: %g, EI: 0, EA: %g, weight: %g}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [%.17g, %.17g, %g]}}\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: {nodes: 41, tolerance: %g}\n"
             "analysis: {steps: 1}\n",
             L, EA, w, X * c, X * sn, Z, k, tol);
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(L, w, EA, X, Z + w / k, &ref), 0);
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in), *fine = NULL;
    /* graded at the anchor and where the soft bed moves the touchdown (0.23 m past the rigid
     * bed's at k = 1e5, falling as its layer sqrt(H / k)) */
    double layer = sqrt(ref.H / k), h = fmin(0.002, layer / 8);
    char graded[1024];
    mf_solution_info fin;
    snprintf(graded, sizeof graded,
             "rod: {length: %g, EI: 0, EA: %g, weight: %g}\n"
             "ends: {start: {position: [0, 0, 0]}, end: {position: [%g, 0, %g]}}\n"
             "seabed: {z: 0, stiffness: %g}\n"
             "discretization: {nodes: 301, refine: [{s: 0, spacing: %g}, "
             "{s: %.6f, spacing: %g}]}\n"
             "analysis: {steps: 1}\n",
             L, EA, w, X, Z, k, h, ref.LB + 0.23 * sqrt(1e5 / k), h);
    fine = solve(graded, &fin);
    assert_true(in.adapt_passes >= 1);
    assert_true(in.adapt_met);
    assert_true(in.adapt_estimate <= tol);
    int last = in.nsteps - 1;
    double td[8], r0[3], r1[3];
    int ntd = mf_solver_touchdowns(s, last, td, 8, NULL);
    assert_int_equal(ntd, 1);
    assert_int_equal(mf_solver_reactions(s, last, r0, r1, NULL), MF_OK);
    double T = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]), Tref = hypot(ref.H, ref.VF);
    print_message("  k = %g, turned %g degrees, tolerance %g: touchdown %.6f (analytic %.6f), "
                  "fairlead tension %.10g (%.10g, %.2e)\n",
                  k, turn, tol, td[0], ref.LB, T, Tref, T / Tref - 1);
    /* the fairlead's force in the vertical plane through it */
    mf_assert_close(r1[0] * sn - r1[1] * c, 0.0, 1e-9 * T, "fairlead force out of its plane");
    double ftd[8], f0[3], f1[3];
    assert_int_equal(mf_solver_touchdowns(fine, 0, ftd, 8, NULL), 1);
    assert_int_equal(mf_solver_reactions(fine, 0, f0, f1, NULL), MF_OK);
    double rscale = fmax(fabs(r1[2]), hypot(r1[0], r1[1]));
    print_message("  the graded reference: touchdown %.6f, tension %.10g; the anchor's vertical "
                  "reaction %.8f against %.8f (%.2e of the largest)\n",
                  ftd[0], hypot(f1[0], f1[2]), r0[2], f0[2], fabs(r0[2] - f0[2]) / rscale);
    mf_assert_close(r0[2], f0[2], tol * rscale, "the anchor's vertical reaction");
    if (k < 1e8) {
        /* A soft bed is another model than the rigid one: the line bends onto it over
         * sqrt(H / k) (0.13 m at k = 1e5), which moves the touchdown by 0.23 m and the fairlead
         * tension by 1.7e-5. The reference is then the graded model. */
        print_message("  against the rigid bed: touchdown %+.3f, tension %.2e\n", td[0] - ref.LB,
                      T / Tref - 1);
        mf_assert_close(fabs(td[0] - ref.LB), 0.0, 3.0 * sqrt(ref.H / k), "the bed's layer");
        Tref = hypot(f1[0], f1[2]);
        ref.LB = ftd[0];
    }
    mf_assert_close(td[0], ref.LB, 0.05, "touchdown s");
    mf_assert_close(td[0], ftd[0], 0.5 * layer, "touchdown to half its layer");
    mf_assert_rel(T, Tref, tol, 1.0, "fairlead tension");
    double near = spacing_over(s, last, ref.LB - 1.0, ref.LB + 1.0);
    double far = spacing_over(s, last, 120.0, 150.0);
    print_message("  spacing at the touchdown %.4g, near the fairlead %.4g\n", near, far);
    assert_true(near < 0.5 * far);
    mf_solver_destroy(fine);
    mf_solver_destroy(s);
}

static void laid_catenary_stiff_bed_should_meet_the_tolerance(void **state)
{
    (void)state;
    laid_case(1e9, 0, 1e-7);
}

static void laid_catenary_soft_bed_should_meet_the_tolerance(void **state)
{
    (void)state;
    laid_case(1e5, 0, 1e-7);
}

/* Issue 14's validation, k from 1e5 to 1e9: the beds between. */
static void laid_catenary_should_meet_the_tolerance_on_every_bed(void **state)
{
    (void)state;
    laid_case(1e6, 0, 1e-7);
    laid_case(1e7, 0, 1e-7);
    laid_case(1e8, 0, 1e-7);
}

/* The same line in 3D: the fairlead at (120 cos 30, 120 sin 30, 50). */
static void laid_catenary_in_3d_should_meet_the_tolerance(void **state)
{
    (void)state;
    laid_case(1e9, 30, 1e-7);
    laid_case(1e5, 30, 1e-7);
}

/* Issue 14's validation at coarser tolerances, where the estimate had missed the anchor's
 * vertical reaction (its error 3.3e-6 of the largest reaction on the soft bed's 251 nodes adapted
 * to 1e-6, estimated 8.4e-8) and the touchdown was 0.1 m off: k = 1e5, 1e7, 1e9 at 1e-5 and
 * 1e-6. */
static void laid_catenary_should_meet_coarser_tolerances(void **state)
{
    (void)state;
    const double k[3] = {1e5, 1e7, 1e9};
    for (int i = 0; i < 3; i++) {
        laid_case(k[i], 0, 1e-5);
        laid_case(k[i], 0, 1e-6);
    }
}

/* A clamped cantilever under a dead tip load P L^2 / EI = 5 (the elastica,
 * mf_elastica_cantilever_solve), from 11 nodes with tolerance 1e-7: the tip to 1e-7 of L. */
static void cantilever_should_meet_the_tolerance(void **state)
{
    (void)state;
    const double a = 5.0;
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 1, EI: 1, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
             "  end: {force: [0, 0, %.17g]}\n"
             "discretization: {nodes: 11, tolerance: 1e-7}\n"
             "analysis: {steps: 5}\n",
             -a);
    mf_elastica_cantilever ref;
    assert_int_equal(mf_elastica_cantilever_solve(a, &ref), 0);
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in);
    assert_true(in.adapt_met);
    mf_field_view v;
    assert_int_equal(mf_solver_nodes(s, in.nsteps - 1, &v, NULL), MF_OK);
    double dx = v.x[v.n - 1] - ref.x, dz = -v.z[v.n - 1] - ref.deflection;
    print_message("  tip error %.3e along, %.3e across\n", dx, dz);
    assert_true(in.adapt_passes > 1);
    mf_assert_close(v.x[v.n - 1], ref.x, 1e-7, "tip x / L");
    mf_assert_close(-v.z[v.n - 1], ref.deflection, 1e-7, "tip deflection / L");
    mf_solver_destroy(s);
}

/* Chain-wire-chain 60 + 400 + 40 m to (400, 200) (tests/test_segments_validation.c's line)
 * against segcat from 41 nodes with tolerance 1e-7: the reactions to 1e-7 of the largest, and the
 * spacing next to the joints (a jump of the weight: a kink of the curvature) finer than inside
 * the wire. */
static void segmented_line_should_meet_the_tolerance(void **state)
{
    (void)state;
    const double Ls[3] = {60, 400, 40}, w[3] = {1200, 40, 1200}, EA[3] = {7.5e8, 1.2e8, 7.5e8};
    const char *yaml = "rod:\n  segments:\n"
                       "    - {length: 60, EA: 7.5e8, EI: 0, weight: 1200}\n"
                       "    - {length: 400, EA: 1.2e8, EI: 0, weight: 40}\n"
                       "    - {length: 40, EA: 7.5e8, EI: 0, weight: 1200}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [400, 0, 200]}}\n"
                       "discretization: {nodes: 41, tolerance: 1e-7}\n"
                       "analysis: {steps: 2}\n";
    mf_segcat_line line = {3, Ls, w, EA, 0, NULL, NULL};
    mf_segcat ref;
    assert_int_equal(mf_segcat_solve(&line, 400, 200, &ref), MF_OK);
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in);
    assert_true(in.adapt_met);
    double err = reaction_error(s, in.nsteps - 1, &ref);
    print_message("  reactions' error %.3e of the largest\n", err);
    assert_true(err <= 1e-7);
    double joint = spacing_over(s, in.nsteps - 1, 59.0, 61.0);
    double wire = spacing_over(s, in.nsteps - 1, 200.0, 300.0);
    print_message("  spacing at the joint %.4g, inside the wire %.4g\n", joint, wire);
    assert_true(joint < wire);
    mf_solver_destroy(s);
}

/* examples/payout.yaml with a tolerance and no positions (41 even nodes to start): 150 m paid
 * out to 180 m while the fairlead moves from (120, 50) to (140, 50), then to (160, 50), on a
 * k = 1e7 bed; the touchdown moves 85.3 -> 125.7 -> 91.1. At every recorded step, not only at
 * the stage ends (the loop checks and refines at each), the fairlead tension against the laid
 * catenary of that step's length, fairlead and load factor, to a fairlead w/k higher, within the
 * tolerance 1e-6 (the bed's layer sqrt(H/k) = 2 cm is below what moves it), and one touchdown,
 * within 5 cm at full load. */
static void payout_should_meet_the_tolerance_at_every_step(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                       "seabed: {z: 0, stiffness: 1.0e7}\n"
                       "discretization: {nodes: 41, tolerance: 1e-6}\n"
                       "analysis: {steps: 2}\n"
                       "stages:\n"
                       "  - {steps: 4, set: {rod.length: 180, ends.end.position: [140, 0, 50]}}\n"
                       "  - {steps: 4, set: {ends.end.position: [160, 0, 50]}}\n";
    /* L and X at each stage's start and end (stage 0: the loads ramp, the ends stay) */
    const double from[3][2] = {{150, 120}, {150, 120}, {180, 140}};
    const double to[3][2] = {{150, 120}, {180, 140}, {180, 160}};
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in);
    assert_true(in.adapt_met);
    assert_int_equal(in.nsteps, 2 + 4 + 4);
    double worst = 0.0, worst_td = 0.0;
    for (int k = 0; k < in.nsteps; k++) {
        mf_step_info st;
        assert_int_equal(mf_solver_step(s, k, &st, NULL), MF_OK);
        assert_true(st.stage >= 0 && st.stage < 3);
        double tau = st.stage == 0 ? 1.0 : st.stage_parameter, lf = st.load_factor;
        double Lk = from[st.stage][0] + tau * (to[st.stage][0] - from[st.stage][0]);
        double Xk = from[st.stage][1] + tau * (to[st.stage][1] - from[st.stage][1]);
        mf_catenary_laid ref;
        assert_int_equal(mf_catenary_laid_solve(Lk, 100 * lf, 1e7, Xk, 50 + 100 * lf / 1e7, &ref),
                         0);
        double T = hypot(st.reaction_end[0], st.reaction_end[2]), Tref = hypot(ref.H, ref.VF);
        double td[8];
        int ntd = mf_solver_touchdowns(s, k, td, 8, NULL);
        print_message("  stage %d step %d (L %.1f, X %.1f, load %.2f): fairlead tension %.10g "
                      "against %.10g (%.2e), touchdown %.4f against %.4f\n",
                      st.stage, st.step, Lk, Xk, lf, T, Tref, T / Tref - 1, ntd ? td[0] : NAN,
                      ref.LB);
        assert_int_equal(ntd, 1);
        worst = fmax(worst, fabs(T / Tref - 1));
        mf_assert_rel(T, Tref, 1e-6, 1.0, "fairlead tension at a step");
        /* (the touchdown rule reads the full weight's resting penetration and curvature:
         * at the static ramp's half load it is 6 cm off whatever the nodes) */
        if (lf < 1.0) continue;
        worst_td = fmax(worst_td, fabs(td[0] - ref.LB));
        mf_assert_close(td[0], ref.LB, 0.05, "touchdown at a step");
    }
    print_message("  every step: fairlead tension within %.2e, touchdown within %.4f m\n", worst,
                  worst_td);
    mf_solver_destroy(s);
}

/* A clump of 20 kN at s = 60 on a 150 m catenary (w = 100, EA = 1e7) between (0, 0) and
 * (100, 20), against segcat with the same point force, from 21 nodes with tolerance 1e-7: the
 * reactions within the tolerance, the nodes denser next to the clump's kink than in the
 * spans. */
static void clump_should_meet_the_tolerance(void **state)
{
    (void)state;
    const double Ls[1] = {150}, w[1] = {100}, EA[1] = {1e7}, sp[1] = {60}, F[1] = {-20000};
    const char *yaml = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [100, 0, 20]}}\n"
                       "point_loads: [{s: 60, force: [0, 0, -20000]}]\n"
                       "discretization: {nodes: 21, tolerance: 1e-7}\n"
                       "analysis: {steps: 2}\n";
    mf_segcat_line line = {1, Ls, w, EA, 1, sp, F};
    mf_segcat ref;
    assert_int_equal(mf_segcat_solve(&line, 100, 20, &ref), MF_OK);
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in);
    assert_true(in.adapt_met);
    double err = reaction_error(s, in.nsteps - 1, &ref);
    double at = spacing_over(s, in.nsteps - 1, 59.0, 61.0);
    double span = spacing_over(s, in.nsteps - 1, 100.0, 140.0);
    print_message("  reactions' error %.3e; spacing at the clump %.4g, in the span %.4g\n", err, at,
                  span);
    assert_true(err <= 1e-7);
    assert_true(at < 0.5 * span);
    mf_solver_destroy(s);
}

/* The hanging riser of tests/test_end_tension.c clamped along (0.6, 0, -0.8) (EI = 1e6,
 * EA = 1e9, w = 500, L = 200): a bending layer sqrt(EI / T) = 3.5 m at the clamp. From 21 nodes
 * with tolerance 1e-6: the top tension 0.8 w L, its position against the same model on 641 even
 * nodes (its own estimate below 1e-9), and the nodes denser in the layer than at the free end. */
static void clamped_riser_should_meet_the_tolerance(void **state)
{
    (void)state;
    const char *fmt = "rod: {length: 200, EI: 1.0e6, EA: 1.0e9, weight: 500}\n"
                      "ends:\n"
                      "  start: {position: [0, 0, 0], tangent: [0.6, 0, -0.8]}\n"
                      "discretization: {nodes: %s}\n"
                      "analysis: {steps: 4}\n";
    char yaml[512], fine_yaml[512];
    snprintf(yaml, sizeof yaml, fmt, "21, tolerance: 1e-6");
    snprintf(fine_yaml, sizeof fine_yaml, fmt, "641");
    mf_solution_info in, fin;
    mf_solver_handle *s = solve(yaml, &in), *fine = solve(fine_yaml, &fin);
    assert_true(in.adapt_met);
    mf_field_view v, f;
    assert_int_equal(mf_solver_nodes(s, in.nsteps - 1, &v, NULL), MF_OK);
    assert_int_equal(mf_solver_nodes(fine, fin.nsteps - 1, &f, NULL), MF_OK);
    double dx = v.x[v.n - 1] - f.x[f.n - 1], dz = v.z[v.n - 1] - f.z[f.n - 1];
    double err = sqrt(dx * dx + dz * dz) / 200.0;
    double layer = spacing_over(s, in.nsteps - 1, 0.0, 3.5);
    double end = spacing_over(s, in.nsteps - 1, 150.0, 200.0);
    print_message("  free end against 641 nodes %.3e of L; top tension %.10g; spacing in the "
                  "layer %.4g, near the free end %.4g\n",
                  err, v.tension[0], layer, end);
    mf_assert_rel(v.tension[0], 0.8 * 500 * 200, 1e-7, 1.0, "top tension");
    assert_true(err <= 1e-6);
    assert_true(layer < 0.5 * end);
    mf_solver_destroy(fine);
    mf_solver_destroy(s);
}

#define SNAG                                                                                       \
    "rod: {length: 202, EI: 0, EA: 1.0e7, weight: 100}\n"                                          \
    "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}\n"                      \
    "seabed: {z: 0, stiffness: 1.0e5}\n"

/* The vertical hook force of the snag lifted to h, solved statically on 101 nodes graded to
 * h_hook at the hook and to 5 h_hook over 2 m about each touchdown of the rigid bed's laid
 * catenary (the soft bed moves it by its layer sqrt(H / k), 0.4 m at h = 10). */
static double graded_hook_force(double h, double h_hook)
{
    mf_catenary_laid laid;
    assert_int_equal(mf_catenary_laid_solve(101, 100, 1e7, 100, h, &laid), 0);
    char yaml[4096], refine[2048];
    int len = snprintf(refine, sizeof refine, "{s: 101, spacing: %g}", h_hook);
    for (int i = 0; i < 9; i++) {
        double s = laid.LB - 1.0 + 0.25 * i;
        len += snprintf(refine + len, sizeof refine - (size_t)len,
                        ", {s: %.4f, spacing: %g}, {s: %.4f, spacing: %g}", s, 5 * h_hook,
                        202 - s, 5 * h_hook);
    }
    snprintf(yaml, sizeof yaml,
             SNAG "attachments: [{s: 101, position: [0, 0, %g]}]\n"
                  "discretization: {nodes: 101, refine: [%s]}\n"
                  "analysis: {steps: 1}\n",
             h, refine);
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in);
    double F[3];
    assert_int_equal(mf_solver_attachment_reaction(s, in.nsteps - 1, 0, F, NULL), MF_OK);
    mf_solver_destroy(s);
    return F[2];
}

/* The snag of examples/snag.yaml (issue 14's validation: a cable on a k = 1e5 bed hooked at
 * mid-span and lifted from 2 to 10 m) in 4 steps (h = 2, 4, 6, 8, 10) from 101 even nodes with tolerance 1e-4: met, and the
 * hook force at h = 2, 6, 10 within 1e-4 of the graded reference. With EI = 0 the cable kinks
 * at the hook, an error of first order in the spacing there (tests/test_seabed.c): the
 * reference is extrapolated from 1 mm and 0.5 mm (2 F(0.5) - F(1)), the two within 1e-4.
 * Measured: 1167 nodes in 4 passes, the hook force 5.6e-5, 3e-6, 2e-6 off. The rigid bed's
 * analytic force (docs/formulation.md §13.4) is printed: the soft bed moves it by 5e-4 at h = 2. */
static void snag_should_meet_the_tolerance_at_every_height(void **state)
{
    (void)state;
    const char *yaml = SNAG "attachments: [{s: 101, position: [0, 0, 2]}]\n"
                            "discretization: {nodes: 101, tolerance: 1.0e-4}\n"
                            "analysis: {steps: 1}\n"
                            "stages: [{steps: 4, set: {attachments.0.position: [0, 0, 10]}}]\n";
    mf_solution_info in;
    mf_solver_handle *s = solve(yaml, &in);
    assert_true(in.adapt_met);
    assert_int_equal(in.nsteps, 5);
    const int steps[3] = {0, 2, 4};
    for (int i = 0; i < 3; i++) {
        double h = 2.0 + 2.0 * steps[i], F[3];
        assert_int_equal(mf_solver_attachment_reaction(s, steps[i], 0, F, NULL), MF_OK);
        double f1 = graded_hook_force(h, 0.001), f2 = graded_hook_force(h, 0.0005);
        double ref = 2.0 * f2 - f1;
        mf_catenary_laid laid;
        assert_int_equal(mf_catenary_laid_solve(101, 100, 1e7, 100, h, &laid), 0);
        print_message("  h = %g: hook force %.6f against %.6f (%.2e; graded 1 mm %.6f, 0.5 mm "
                      "%.6f; rigid bed %.4f)\n",
                      h, F[2], ref, F[2] / ref - 1, f1, f2, 2 * laid.VF);
        mf_assert_rel(f2, f1, 1e-4, 1.0, "the graded references agree");
        mf_assert_rel(F[2], ref, 1e-4, 1.0, "hook force");
    }
    mf_solver_destroy(s);
}

/* Issue 14, item 4: a laid cable's micrometre ripples near its touchdown are not lift-offs (a
 * sinking cable with nothing pulling it up cannot leave the bed and come back, seabed.c): the
 * laid line of the issue on even nodes, k = 1e9, reports one touchdown at every node count (on
 * 121 it reported three: 81.35, 83.48, 83.76), at most 20 m before the analytic one (its
 * place is the discretization's: the tolerance above brings it within 2.3 mm). A hook's
 * lift-off is real: the snag's two touchdowns stay. */
static void laid_line_should_report_one_touchdown_at_any_node_count(void **state)
{
    (void)state;
    const int counts[] = {41, 61, 81, 121, 161, 241};
    mf_catenary_laid ref;
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50 + 100 / 1e9, &ref), 0);
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                 "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                 "seabed: {z: 0, stiffness: 1e9}\n"
                 "discretization: {nodes: %d}\n"
                 "analysis: {steps: 1}\n",
                 counts[k]);
        mf_solution_info in;
        mf_solver_handle *s = solve(yaml, &in);
        double td[8];
        int ntd = mf_solver_touchdowns(s, in.nsteps - 1, td, 8, NULL);
        print_message("  %d nodes: %d touchdown(s), the first at %.4f (analytic %.4f)\n", counts[k],
                      ntd, ntd ? td[0] : NAN, ref.LB);
        assert_int_equal(ntd, 1);
        assert_true(td[0] > ref.LB - 20.0 && td[0] < ref.LB + 0.05);
        mf_solver_destroy(s);
    }
    mf_solution_info in;
    mf_solver_handle *s = solve("rod: {length: 202, EI: 0, EA: 1.0e7, weight: 100}\n"
                                "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, "
                                "0, 0]}}\n"
                                "attachments: [{s: 101, position: [0, 0, 10]}]\n"
                                "seabed: {z: 0, stiffness: 1.0e5}\n"
                                "discretization: {nodes: 101}\n"
                                "analysis: {steps: 4}\n",
                                &in);
    double td[8];
    int ntd = mf_solver_touchdowns(s, in.nsteps - 1, td, 8, NULL);
    print_message("  snag: %d touchdowns, %.4f and %.4f\n", ntd, td[0], ntd > 1 ? td[1] : NAN);
    assert_int_equal(ntd, 2);
    mf_assert_close(td[0] + td[1], 202.0, 1e-6, "symmetric touchdowns");
    mf_solver_destroy(s);
}

/* The keys' rules: a tolerance with a positions list, not above 0, not below what Newton's
 * tolerance leaves, with friction through a change of length: refused with the place. */
static void contradictory_tolerances_should_be_refused(void **state)
{
    (void)state;
#define BASE                                                                                       \
    "rod: {length: 10, EI: 0, EA: 1e6, weight: 1}\n"                                               \
    "ends: {start: {position: [0, 0, 0]}, end: {position: [8, 0, 0]}}\n"
    const char *bad[] = {
        BASE "discretization: {positions: [0, 5, 10], tolerance: 1e-6}\n",
        BASE "discretization: {tolerance: 0}\n",
        BASE "discretization: {tolerance: -1e-6}\n",
        BASE "discretization: {tolerance: .nan}\n",
        BASE "discretization: {tolerance: 1e-12}\n",
        BASE "discretization: {tolerance: 2}\n",
        BASE "seabed: {z: -1, stiffness: 1e5, friction: 0.3}\n"
             "discretization: {tolerance: 1e-6}\n"
             "stages: [{steps: 2, set: {rod.length: 12}}]\n",
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        mf_error err;
        memset(&err, 0, sizeof err);
        mf_model_handle *m = mf_model_from_string(bad[k], "bad.yaml", &err);
        print_message("  %s", err.message[0] ? err.message : "(accepted)\n");
        print_message("\n");
        assert_null(m);
        assert_int_equal(err.code, MF_EINPUT);
        assert_non_null(strstr(err.where, "bad.yaml:"));
        assert_non_null(strstr(err.message, "tolerance"));
    }
}

/* The passes before the last space their nodes by a cheaper preview of the estimate where their
 * touchdown layer is unresolved (adapt.c; the laid line's 3 of 4 passes at k = 1e9, 2 of 3 at
 * k = 1e5): the estimate the loop reports and the kept solve records is still the estimate of
 * its node set, the same as a solve of the model on those nodes given as positions reports. */
static void reported_estimate_should_be_the_final_nodes_own(void **state)
{
    (void)state;
    const double ks[2] = {1e9, 1e5};
    for (int c = 0; c < 2; c++) {
        char model[512], yaml[1024];
        snprintf(model, sizeof model,
                 "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                 "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                 "seabed: {z: 0, stiffness: %g}\n"
                 "analysis: {steps: 1}\n",
                 ks[c]);
        snprintf(yaml, sizeof yaml, "%sdiscretization: {nodes: 41, tolerance: 1e-7}\n", model);
        mf_solution_info in, fin;
        mf_solver_handle *s = solve(yaml, &in);
        assert_true(in.adapt_met && in.adapt_passes >= 3);
        mf_field_view v;
        assert_int_equal(mf_solver_nodes(s, 0, &v, NULL), MF_OK);
        size_t cap = strlen(model) + 64 + 26 * (size_t)v.n, len = 0;
        char *given = malloc(cap);
        assert_non_null(given);
        len += (size_t)snprintf(given, cap, "%sdiscretization: {nodes: %d, positions: [", model,
                                v.n);
        for (int i = 0; i < v.n; i++)
            len += (size_t)snprintf(given + len, cap - len, i ? ", %.17g" : "%.17g", v.s[i]);
        snprintf(given + len, cap - len, "]}\n");
        mf_solver_handle *f = solve(given, &fin);
        free(given);
        assert_int_equal(fin.nodes, in.nodes);
        for (int q = 0; q < 3; q++) {
            print_message("  k = %g, component %d: reported %.6g, on the final nodes %.6g\n",
                          ks[c], q, in.error_estimate[q], fin.error_estimate[q]);
            assert_int_equal(isnan(in.error_estimate[q]), isnan(fin.error_estimate[q]));
            if (!isnan(fin.error_estimate[q]))
                mf_assert_rel(in.error_estimate[q], fin.error_estimate[q], 1e-6, 1e-300,
                              "the reported estimate");
        }
        /* the loop's own figure is the largest of them */
        double top = 0.0;
        for (int q = 0; q < 3; q++)
            if (isfinite(fin.error_estimate[q])) top = fmax(top, fin.error_estimate[q]);
        mf_assert_rel(in.adapt_estimate, top, 1e-6, 1e-300, "the loop's estimate");
        mf_solver_destroy(f);
        mf_solver_destroy(s);
    }
}

/* mf_solver_advance solves step by step: it refuses a model with a tolerance (the loop adapts
 * whole solves), and the solver solves it whole afterwards. */
static void advance_should_refuse_a_tolerance(void **state)
{
    (void)state;
    mf_error err;
    memset(&err, 0, sizeof err);
    mf_model_handle *m =
        mf_model_from_string("rod: {length: 10, EI: 0, EA: 1e6, weight: 1}\n"
                             "ends: {start: {position: [0, 0, 0]}, end: {position: [8, 0, 0]}}\n"
                             "discretization: {tolerance: 1e-6}\n",
                             "test.yaml", &err);
    assert_non_null(m);
    mf_solver_handle *s = mf_solver_create(m, &err);
    assert_non_null(s);
    int finished = 0;
    assert_int_equal(mf_solver_advance(s, &finished, &err), MF_EINPUT);
    assert_non_null(strstr(err.message, "discretization.tolerance"));
    assert_int_equal(mf_solver_solve(s, &err), MF_OK);
    mf_solution_info in;
    assert_int_equal(mf_solver_info(s, &in, &err), MF_OK);
    assert_true(in.adapt_passes >= 1 && in.adapt_met);
    mf_solver_destroy(s);
    mf_model_destroy(m);
}

/* Issue 14: examples/snap_through.yaml (the buckled pinned column pushed through at mid-span,
 * docs/stability.md "Arc length and snap-through") with discretization.tolerance 1e-6 against
 * the same model on 321 even nodes. Its adapted nodes were once exactly mirror-symmetric, yet
 * steps of stage 1 before the limit point came out unstable with lowest eigenvalues off by 100 %:
 * the stability check's inextensibility penalty, scaled by the finest spacing, put rounding into
 * them (src/physics/hessian.c, docs/accuracy.md "Adaptive nodes"). Here: the limit load to 1e-6
 * of the shooting reference Q* = -8.218209146902 (tests/test_arclength.c, mf_column_limit), the
 * mid-span deflection (to 1e-6 L) and the start's vertical reaction (to 1e-6 relative) at the
 * last step before the limit against the even run's, the lowest eigenvalue of every
 * load-controlled step of stage 1 (the same stage parameters in both runs) to 1e-4 relative of
 * the even run's, and one unbroken unstable stretch in stage 1 (stable, unstable, stable: no
 * spurious unstable step before the limit), each step's eigenvalue count in step with its
 * verdict. */
#define SNAP_Q0 0.1
#define SNAP_QEND -12.3273137
#define SNAP_QSTAR -8.218209146902

typedef struct {
    int limit_step;      /* the last step of stage 1 before the limit point */
    double limit_tau;    /* the limit point's stage parameter */
    double lowest[7];    /* the lowest eigenvalue at stage 1 steps 1 .. 6 (index 1 .. 6) */
    double tau[7];       /* their stage parameters */
    int stretches;       /* stable -> unstable changes along stage 1 */
    int unstable, steps; /* unstable steps of stage 1, and its steps */
} snap_path;

static double snap_mid_z(const mf_solver_handle *s, int k)
{
    mf_field_view v;
    assert_int_equal(mf_solver_nodes(s, k, &v, NULL), MF_OK);
    for (int i = 0; i < v.n; i++)
        if (fabs(v.s[i] - 0.5) < 1e-12) return v.z[i];
    fail(); /* every node set holds the load's point */
    return NAN;
}

static mf_solver_handle *snap_solve(const char *set, snap_path *p)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/snap_through.yaml", MFROD_SOURCE_DIR);
    const char *sets[1] = {set};
    mf_error err;
    mf_model_handle *m = mf_model_open_set(path, 1, sets, &err);
    if (!m) print_message("%s\n", err.message);
    assert_non_null(m);
    mf_solver_handle *s = mf_solver_create(m, &err);
    assert_non_null(s);
    assert_int_equal(mf_solver_solve(s, &err), MF_OK);
    mf_model_destroy(m);
    memset(p, 0, sizeof *p);
    p->limit_step = -1;
    p->limit_tau = NAN;
    int n = mf_solver_nsteps(s, &err), was_stable = 1;
    for (int k = 0; k < n; k++) {
        mf_step_info in;
        assert_int_equal(mf_solver_step(s, k, &in, &err), MF_OK);
        if (in.stage != 1) continue;
        p->steps++;
        assert_true(in.stable == 0 || in.stable == 1);
        /* the count in step with the verdict and the eigenvalue's sign */
        assert_int_equal(in.negative_eigenvalues > 0, !in.stable);
        assert_int_equal(in.lowest_eigenvalue < 0.0, !in.stable);
        if (!in.stable) p->unstable++;
        if (was_stable && !in.stable) p->stretches++;
        was_stable = in.stable;
        if (in.critical == 2 && isnan(p->limit_tau)) {
            p->limit_tau = in.critical_stage_parameter;
            p->limit_step = k - 1;
        }
        if (in.step <= 6) {
            p->lowest[in.step] = in.lowest_eigenvalue;
            p->tau[in.step] = in.stage_parameter;
        }
    }
    assert_true(p->limit_step >= 0);
    return s;
}

static void snap_through_should_follow_the_even_path_on_adapted_nodes(void **state)
{
    (void)state;
    snap_path a, e;
    mf_solver_handle *sa = snap_solve("discretization.tolerance=1e-6", &a);
    mf_solver_handle *se = snap_solve("discretization.nodes=321", &e);
    mf_solution_info in;
    assert_int_equal(mf_solver_info(sa, &in, NULL), MF_OK);
    double Qa = SNAP_Q0 + a.limit_tau * (SNAP_QEND - SNAP_Q0);
    double Qe = SNAP_Q0 + e.limit_tau * (SNAP_QEND - SNAP_Q0);
    double za = snap_mid_z(sa, a.limit_step), ze = snap_mid_z(se, e.limit_step);
    mf_step_info ia, ie;
    assert_int_equal(mf_solver_step(sa, a.limit_step, &ia, NULL), MF_OK);
    assert_int_equal(mf_solver_step(se, e.limit_step, &ie, NULL), MF_OK);
    const double *ra = ia.reaction_start, *re = ie.reaction_start;
    print_message("  adapted: %d nodes in %d passes (met %d); limit load %.10f, even %.10f, "
                  "shooting %.10f; at the step before it z(L/2) %.9f vs %.9f, Rz %.9f vs %.9f; "
                  "stage 1: %d of %d steps unstable (even %d of %d) in %d stretch(es)\n",
                  in.nodes, in.adapt_passes, in.adapt_met, Qa, Qe, SNAP_QSTAR, za, ze, ra[2],
                  re[2], a.unstable, a.steps, e.unstable, e.steps, a.stretches);
    assert_true(in.adapt_met && in.adapt_passes >= 2);
    assert_true(fabs(Qa - SNAP_QSTAR) < 1e-6 * fabs(SNAP_QSTAR));
    assert_true(fabs(Qe - SNAP_QSTAR) < 1e-6 * fabs(SNAP_QSTAR));
    /* the step before the limit is at the same stage parameter in both runs (load control) */
    assert_true(fabs(a.tau[6] - e.tau[6]) < 1e-15);
    assert_true(fabs(ia.stage_parameter - ie.stage_parameter) < 1e-9);
    assert_true(fabs(za - ze) < 1e-6); /* L = 1: the tolerance's position error */
    assert_true(fabs(ra[2] - re[2]) < 1e-6 * fabs(re[2]));
    for (int k = 1; k <= 6; k++) {
        print_message("  stage 1 step %d (%.2f): lowest eigenvalue %.7f, even %.7f\n", k,
                      a.tau[k], a.lowest[k], e.lowest[k]);
        assert_true(fabs(a.tau[k] - e.tau[k]) < 1e-15);
        assert_true(fabs(a.lowest[k] - e.lowest[k]) < 1e-4 * fabs(e.lowest[k]));
    }
    assert_int_equal(a.stretches, 1);
    assert_int_equal(e.stretches, 1);
    mf_solver_destroy(sa);
    mf_solver_destroy(se);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(laid_catenary_stiff_bed_should_meet_the_tolerance),
        cmocka_unit_test(laid_catenary_soft_bed_should_meet_the_tolerance),
        cmocka_unit_test(laid_catenary_should_meet_the_tolerance_on_every_bed),
        cmocka_unit_test(laid_catenary_in_3d_should_meet_the_tolerance),
        cmocka_unit_test(laid_catenary_should_meet_coarser_tolerances),
        cmocka_unit_test(cantilever_should_meet_the_tolerance),
        cmocka_unit_test(segmented_line_should_meet_the_tolerance),
        cmocka_unit_test(payout_should_meet_the_tolerance_at_every_step),
        cmocka_unit_test(clump_should_meet_the_tolerance),
        cmocka_unit_test(clamped_riser_should_meet_the_tolerance),
        cmocka_unit_test(snag_should_meet_the_tolerance_at_every_height),
        cmocka_unit_test(laid_line_should_report_one_touchdown_at_any_node_count),
        cmocka_unit_test(contradictory_tolerances_should_be_refused),
        cmocka_unit_test(advance_should_refuse_a_tolerance),
        cmocka_unit_test(reported_estimate_should_be_the_final_nodes_own),
        cmocka_unit_test(snap_through_should_follow_the_even_path_on_adapted_nodes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
