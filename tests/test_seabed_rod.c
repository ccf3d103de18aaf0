/* The laid rod (src/solver/seabed_rod.c, issue 14 item 4): the planar heavy elastica of a bending
 * rod laid on a rigid bed and pinned at its fairlead, the laid start of a bending line. Checked
 * against what does not share its discretization: the finite rod (the whole solver on 641 even
 * nodes, a seabed of k = 1e9, whose penetration w/k is 1e-7 m), the statics of its own suspended
 * part (the moment about the lift-off), and as EI vanishes the bending layer's asymptotics and
 * the cable's closed form (src/analytic). The line: L = 150, EA = 1e7, the fairlead
 * (120, 50) above the laid end, EI = 1e4; w = 10 is its first load step (a tenth of 100 N/m). */
#include "support.h"

#include "analytic/analytic.h"
#include "physics/law.h"
#include "solver/initial.h"
#include "solver/seabed_rod.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static mf_laid_rod rod; /* large: not on the stack */

/* The moment of the suspended part's forces about the lift-off (x0, 0), over H Z: the end's
 * reaction (H, VF) at (X, Z) and the weight w along [s0, L] (Simpson on 4000 intervals of the
 * solution's interpolant). Both ends carry no moment (the pinned end, and the lift-off, where
 * the curvature vanishes), so a solution of the continuous problem makes it 0. */
static double moment_about_lift_off(const mf_laid_rod *r, double w, double X, double Z)
{
    double x0, z, th, k, T, VF = r->V0 + w * (r->Ls - r->s0), sum = 0.0;
    mf_laid_rod_at(r, r->s0, &x0, &z, &th, &k, &T);
    int n = 4000;
    double h = (r->Ls - r->s0) / n;
    for (int i = 0; i <= n; i++) {
        double x, c = i == 0 || i == n ? 1.0 : i % 2 ? 4.0 : 2.0;
        mf_laid_rod_at(r, r->s0 + i * h, &x, &z, &th, &k, &T);
        sum += c * (x - x0);
    }
    return ((X - x0) * VF - Z * r->H - w * sum * h / 3.0) / (r->H * Z);
}

/* Its own statics: the moment about the lift-off vanishes to what the grid resolves (measured
 * 7.7e-7 ... 2.4e-5 of H Z, 4.8e-4 on the 64 intervals of w = 10, EI = 1e5), the end sits at (X, Z) and the lift-off on the bed, flat and straight. */
static void laid_rod_should_balance_its_suspended_part(void **state)
{
    (void)state;
    const double ws[] = {10, 100}, EIs[] = {1e3, 1e4, 1e5};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 3; b++) {
            double w = ws[a], EI = EIs[b], x, z, th, k, T;
            assert_int_equal(mf_laid_rod_solve(150, w, 1e7, MF_LAW_HOOKE, EI, 120, 50, &rod), 0);
            double mo = moment_about_lift_off(&rod, w, 120, 50);
            print_message("w = %3g, EI = %.0e: %3d intervals, H %.4f, lift-off %.4f, V0 %.3f; "
                          "moment about the lift-off %.1e of H Z\n",
                          w, EI, rod.n, rod.H, rod.s0, rod.V0, mo);
            assert_true(fabs(mo) <= 1e-3);
            mf_laid_rod_at(&rod, 150, &x, &z, &th, &k, &T);
            mf_assert_close(x, 120, 1e-8, "the end's x");
            mf_assert_close(z, 50, 1e-8, "the end's z");
            mf_assert_close(k, 0, 1e-12, "no moment at the pinned end");
            mf_laid_rod_at(&rod, rod.s0, &x, &z, &th, &k, &T);
            assert_true(z == 0.0 && th == 0.0 && k == 0.0);
            mf_assert_rel(x, rod.s0 * mf_law_stretch_of_tension(MF_LAW_HOOKE, 1e7, rod.H), 1e-12,
                          0, "the laid part stretched by H");
        }
}

/* EI -> 0 (w = 10, EI = 100, the bending length 0.77 m): the rod's H and lift-off within 5 % of
 * their departure from the cable's of the bending layer's (seabed_profile.c: the cable from a
 * bed w EI / (2 H^2) higher, lifting off sqrt(EI/H) before its vertex; measured 2.1 % and
 * 2.2 %), and that departure of the order of the layer's (measured 1.5e-3 of H, 0.75 m). */
static void laid_rod_should_tend_to_the_bending_layer_as_EI_vanishes(void **state)
{
    (void)state;
    mf_catenary_laid cable, raised;
    mf_bending_layer bl;
    assert_int_equal(mf_catenary_laid_solve(150, 10, 1e7, 120, 50, &cable), 0);
    assert_int_equal(mf_initial_laid_bending(150, 10, 1e7, 100, 120, 50, &raised, &bl), 0);
    assert_true(bl.lambda > 0.0);
    assert_int_equal(mf_laid_rod_solve(150, 10, 1e7, MF_LAW_HOOKE, 100, 120, 50, &rod), 0);
    double dH = cable.H - rod.H, ds0 = cable.LB - rod.s0;
    print_message("EI = 100: H %.5f (layer %.5f, cable %.5f), lift-off %.4f (layer %.4f, cable "
                  "touchdown %.4f)\n",
                  rod.H, raised.H, cable.H, rod.s0, bl.LB - bl.lambda, cable.LB);
    assert_true(dH > 0.0 && dH < 3e-3 * cable.H);
    assert_true(ds0 > 0.5 * bl.lambda && ds0 < 2.0 * bl.lambda);
    assert_true(fabs(rod.H - raised.H) <= 0.05 * dH);
    assert_true(fabs(rod.s0 - (bl.LB - bl.lambda)) <= 0.05 * ds0);
}

/* The finite rod: the line with EI = 1e4 on 641 even nodes, k = 1e9, the default 10
 * load steps; at its first (w = 10) and last (w = 100) step the fairlead's reaction against the
 * laid rod's (H, VF) over the tension (measured 1.6e-5 and 1.5e-6), and every node's distance from
 * the laid rod's point at its s (measured 1.2e-4 m and 4.5e-5 m). */
static void laid_rod_should_match_the_finite_rod_on_a_stiff_bed(void **state)
{
    (void)state;
    const char *yaml = "rod: {length: 150, EI: 1.0e4, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                       "seabed: {z: 0, stiffness: 1.0e9}\n"
                       "discretization: {nodes: 641}\n";
    mf_solver *s = mf_test_solve(yaml);
    assert_int_equal(s->nstep, 10);
    const int at[] = {0, 9};
    const double force_tol[] = {5e-5, 5e-6}, position_tol[] = {5e-4, 2e-4};
    for (int c = 0; c < 2; c++) {
        const mf_step *st = &s->steps[at[c]];
        double w = 100 * st->load_factor;
        assert_int_equal(mf_laid_rod_solve(150, w, 1e7, MF_LAW_HOOKE, 1e4, 120, 50, &rod), 0);
        double VF = rod.V0 + w * (150 - rod.s0), T = hypot(rod.H, VF), far = 0.0;
        double force = fmax(fabs(st->reaction[1][0] - rod.H), fabs(st->reaction[1][2] - VF)) / T;
        for (int j = 0; j < s->p.basis->nnodes; j++) {
            const double *r = st->U + s->p.lay.vec_dof[2 * j];
            double x, z, th, k, Tj;
            mf_laid_rod_at(&rod, s->p.basis->node_s[j], &x, &z, &th, &k, &Tj);
            far = fmax(far, hypot(r[0] - x, r[s->p.d - 1] - z));
        }
        print_message("w = %3g: the fairlead's force within %.1e of the laid rod's, the nodes "
                      "within %.1e m\n",
                      w, force, far);
        assert_true(force <= force_tol[c]);
        assert_true(far <= position_tol[c]);
    }
    mf_solver_free(s);
}

/* No laid state, no answer: a rod that cannot reach its fairlead (X = 145, Z = 50 on L = 150),
 * one drawn clear of the bed (X = 140: the cable has no laid catenary there, it would lift its
 * laid end), a fairlead not above the bed, and no bending stiffness all return -1. */
static void laid_rod_should_decline_where_it_has_no_laid_state(void **state)
{
    (void)state;
    assert_int_equal(mf_laid_rod_solve(150, 100, 1e7, MF_LAW_HOOKE, 1e4, 145, 50, &rod), -1);
    assert_int_equal(mf_laid_rod_solve(150, 100, 1e7, MF_LAW_HOOKE, 1e4, 140, 50, &rod), -1);
    assert_int_equal(mf_laid_rod_solve(150, 100, 1e7, MF_LAW_HOOKE, 1e4, 120, 0, &rod), -1);
    assert_int_equal(mf_laid_rod_solve(150, 100, 1e7, MF_LAW_HOOKE, 0.0, 120, 50, &rod), -1);
    assert_int_equal(mf_laid_rod_solve(150, 100, 1e7, MF_LAW_HOOKE, NAN, 120, 50, &rod), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(laid_rod_should_balance_its_suspended_part),
        cmocka_unit_test(laid_rod_should_tend_to_the_bending_layer_as_EI_vanishes),
        cmocka_unit_test(laid_rod_should_match_the_finite_rod_on_a_stiff_bed),
        cmocka_unit_test(laid_rod_should_decline_where_it_has_no_laid_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
