/* Equilibrium is checked, not assumed (issue 11, item 3): every converged step balances the whole
 * rod's forces (and, on the Bubnov-Galerkin methods, its moments) to 1e-9 of the load scale at
 * any node count (here up to 1281), or it is not converged; taut lines of any T/(wL) solve (item
 * 5), their tension and sag against Irvine's elastic catenary. */
#include "support.h"

#include "analytic/analytic.h"
#include "solver/newton.h"
#include "solver/record.h"

#include <math.h>
#include <stdio.h>

/* The model of YAML text with key set to value (a --set override), solved as the command line
 * solves it: its exit code in *rc. */
static mf_solver *run(const char *yaml, const char *key, double value, int *rc)
{
    char set[96];
    snprintf(set, sizeof set, "%s=%.17g", key, value);
    const char *sets[] = {set};
    return mf_test_run(yaml, 1, sets, rc);
}

/* The same, and the test fails unless it converged, saying the value and why. */
static mf_solver *run_ok(const char *yaml, const char *key, double value)
{
    int rc;
    mf_solver *s = run(yaml, key, value, &rc);
    if (rc != MF_OK) fail_msg("%s = %g: %s: %s", key, value, s->failure.kind, s->failure.reason);
    return s;
}

/* Every recorded step's balance is known and within 1e-9 (the moment too when asked), at any node
 * count: the bound of a state the Newton iteration left with its low part is that, flat. */
static void assert_steps_balanced(const mf_solver *s, int moments, const char *what)
{
    assert_true(s->nstep > 0);
    for (int k = 0; k < s->nstep; k++) {
        const mf_step *st = &s->steps[k];
        if (!(st->balance <= 1e-9) || (moments && !(st->balance_moment <= 1e-9)))
            fail_msg("%s: step %d balance %.3g, moment %.3g", what, k, st->balance,
                     st->balance_moment);
    }
    assert_true(mf_newton_balance_tolerance(s) == 1e-9);
}

/* A line of 100 m with EA = 1e12 between ends 100.1 m apart (T near 1e9 N) under a weight that
 * makes T/(wL) 1e3 ... 1e9: it solves, its end tension and mid-span sag as the elastic
 * catenary's. Before the load scale included the held ends' tension, T/(wL) >= 3e6 stalled at
 * the rounding of the 1e9 N rows against wL ("diverged"). */
static void taut_lines_of_any_tension_should_match_the_elastic_catenary(void **state)
{
    (void)state;
    const double L = 100.0, X = 100.1, EA = 1e12, ratios[] = {1e3, 1e5, 1e7, 1e9};
    static const char yaml[] =
        "rod: {length: 100, EI: 0, EA: 1.0e12}\n"
        "ends: {start: {position: [0, 0, 0]}, end: {position: [100.1, 0, 0]}}\n"
        "discretization: {nodes: 41}\n";
    for (int i = 0; i < 4; i++) {
        double T0 = EA * (X / L - 1.0), w = T0 / (ratios[i] * L);
        mf_solver *s = run_ok(yaml, "rod.weight", w); /* T/(wL) = ratios[i] */
        assert_int_equal(mf_record_complete(s), MF_OK);
        assert_steps_balanced(s, 0, "taut line");
        mf_catenary c;
        assert_int_equal(mf_catenary_solve(L, w, EA, MF_LAW_HOOKE, X, 0.0, &c), 0);
        /* Level ends: Va = -wL/2 by symmetry. The solve's own Va carries its tolerance on the
         * end height, which at T/(wL) = 1e9 (a sag of 1.25e-10 L) is 6e-4 of the sag. */
        print_message("Irvine's Va + wL/2: %.3g of wL\n", (c.Va + 0.5 * w * L) / (w * L));
        c.Va = -0.5 * w * L;
        const mf_step *st = &s->steps[s->nstep - 1];
        double x, z, T;
        mf_catenary_eval(&c, 0.5 * L, &x, &z, &T);
        int mid = st->nodes.n / 2;
        assert_true(fabs(st->nodes.s[mid] - 0.5 * L) < 1e-12 * L);
        double H = -st->reaction[0][0], sag = st->nodes.z[mid];
        double eH = fabs(H - c.H) / c.H, esag = fabs(sag - z) / fabs(z);
        print_message("T/(wL) = %g: H %.15g (Irvine %.15g, %.2g), sag %.6g (%.6g, %.2g), "
                      "balance %.2g\n",
                      ratios[i], H, c.H, eH, sag, z, esag, st->balance);
        mf_assert_close(eH, 0.0, 1e-8, "end tension against the elastic catenary");
        mf_assert_close(esag, 0.0, 1e-8, "mid-span sag against the elastic catenary");
        mf_solver_free(s);
    }
}

/* A stiff cantilever (EI = 1e7 on 1 m, 100 N at the tip, clamped at x = 10): on 41 … 1281 nodes
 * every step balances to 1e-9, the start reaction is the load to 1e-9 of the load scale, and the
 * clamp's reaction moment closes the moment balance (balance 2.3e-12 at 1281 nodes,
 * docs/reliability.md "The balance's rounding floor"). Before the state carried its low part,
 * 641 nodes balanced to 1.3e-9 within a floor of 16 eps n^3 = 9e-7, and 1281 did not converge
 * (the residual stalled at 5.6e-6, its corrections at the rounding of the positions). */
static void stiff_cantilever_should_balance_at_every_node_count(void **state)
{
    (void)state;
    const int nodes[] = {41, 161, 641, 1281};
    static const char yaml[] = "rod: {length: 1, EI: 1.0e7, EA: .inf}\n"
                               "ends: {start: {position: [10, 0, 0], tangent: [1, 0, 0]}, end: "
                               "{force: [0, 0, -100]}}\n";
    for (int i = 0; i < 4; i++) {
        mf_solver *s = run_ok(yaml, "discretization.nodes", nodes[i]);
        assert_steps_balanced(s, 1, "cantilever");
        const mf_step *st = &s->steps[s->nstep - 1];
        print_message("cantilever, %d nodes: start reaction [%.3g, %.12g], balance %.2g, moment "
                      "%.2g\n",
                      nodes[i], st->reaction[0][0], st->reaction[0][2], st->balance,
                      st->balance_moment);
        mf_assert_close(st->reaction[0][0], 0.0, 1e-9 * s->p.load_scale, "start reaction x");
        mf_assert_close(st->reaction[0][2], 100.0, 1e-9 * s->p.load_scale, "start reaction z");
        mf_solver_free(s);
    }
}

/* A 3 mm rod (EI = 1e-3, EA = 1e4, clamped, its end moved to (2.5, 0, 1) mm): on 41 and 641 nodes
 * the two reactions are equal and opposite to 1e-9 of the load scale and every step balances to
 * 1e-9. Before the state carried its low part, the rounding of its positions (about eps n^3 of
 * EI/L^2 at the held rows) left 8.3e-8 of the load scale unbalanced on 641 nodes, accepted
 * within a floor of 16 eps n^3 = 9e-7; now 3.9e-12. */
static void small_rod_should_balance_at_641_nodes(void **state)
{
    (void)state;
    const int nodes[] = {41, 641};
    static const char yaml[] = "rod: {length: 0.003, EI: 1.0e-3, EA: 1.0e4}\n"
                               "ends: {start: {position: [0, 0, 0], tangent: [1, 0, 0]}, end: "
                               "{position: [0.0025, 0, 0.001]}}\n";
    for (int i = 0; i < 2; i++) {
        mf_solver *s = run_ok(yaml, "discretization.nodes", nodes[i]);
        assert_steps_balanced(s, 0, "3 mm rod");
        const mf_step *st = &s->steps[s->nstep - 1];
        print_message("3 mm rod, %d nodes: balance %.2g, reactions' sum [%.3g, %.3g, %.3g] N of "
                      "a load scale %.4g N\n",
                      nodes[i], st->balance, st->reaction[0][0] + st->reaction[1][0],
                      st->reaction[0][1] + st->reaction[1][1],
                      st->reaction[0][2] + st->reaction[1][2], s->p.load_scale);
        for (int c = 0; c < 3; c++)
            mf_assert_close(st->reaction[0][c] + st->reaction[1][c], 0.0, 1e-9 * s->p.load_scale,
                            "equal and opposite reactions");
        mf_solver_free(s);
    }
}

/* The check finds a force it is not told about, and its moment arm: a catenary with a point load
 * and a current converges balanced on lrpim and fem (fem, Bubnov-Galerkin, balancing its moments
 * to rounding too); adding 10 N to the point load (at s = 30, away from the held rows) after
 * convergence leaves exactly 10 N, and on fem 10 N times x(30), unbalanced. */
static void balance_should_find_a_force_it_is_not_told_about(void **state)
{
    (void)state;
    const char *methods[] = {"lrpim", "fem"},
               *set[] = {"discretization.method=lrpim", "discretization.method=fem"};
    static const char yaml[] =
        "rod: {segments: [{length: 100, EI: 10, EA: 1.0e7, weight: 50, diameter: 0.1}]}\n"
        "point_loads: [{s: 30, force: [0, 0, -400]}]\n"
        "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 20]}}\n"
        "environment: {current: [0.8, 0, 0]}\n"
        "discretization: {nodes: 41}\n";
    for (int i = 0; i < 2; i++) {
        int rc;
        mf_solver *s = mf_test_run(yaml, 1, set + i, &rc);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(mf_record_complete(s), MF_OK);
        assert_steps_balanced(s, i == 1, methods[i]);
        const mf_step *st = &s->steps[s->nstep - 1];
        double m0 = st->balance_moment;
        if (i == 1) assert_true(m0 <= 1e-12);
        int node = 12; /* s = 30 on 41 even nodes over 100 */
        assert_true(fabs(st->nodes.s[node] - 30.0) < 1e-12);
        double scale = s->p.load_scale, L = s->p.L, arm = st->nodes.x[node];
        s->p.point_force[0][1] += 10.0; /* component space (x, z): z */
        assert_int_equal(mf_newton_balance(s->nw, &s->p, st->U, st->load_factor), MF_OK);
        print_message("%s: balance %.15g (expected %.15g), moment %.15g (expected %.15g; at "
                      "convergence %.2g)\n",
                      methods[i], s->nw->balance, 10.0 / scale, s->nw->balance_moment,
                      10.0 * arm / (scale * L), m0);
        mf_assert_close(s->nw->balance, 10.0 / scale, 1e-9 * 10.0 / scale, "the 10 N");
        mf_assert_close(s->nw->balance_moment, 10.0 * arm / (scale * L),
                        1e-9 * 10.0 * arm / (scale * L) + m0, "its moment");
        mf_solver_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(taut_lines_of_any_tension_should_match_the_elastic_catenary),
        cmocka_unit_test(stiff_cantilever_should_balance_at_every_node_count),
        cmocka_unit_test(small_rod_should_balance_at_641_nodes),
        cmocka_unit_test(balance_should_find_a_force_it_is_not_told_about),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
