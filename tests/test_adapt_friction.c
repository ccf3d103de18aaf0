/* The error estimate and the adaptive nodes under seabed friction (src/solver/estimate.c
 * level_friction, docs/accuracy.md "Adaptive nodes"): each coarse level slips from the previous
 * recorded step's fine solution read at its own quadrature points. Its effectivity on
 * tests/test_friction.c's snag with mu = 0.3 against the same model on 8 times finer nodes,
 * and a frictional line adapted to a tolerance against graded nodes. */
#include "support.h"

#include "mfrod.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* tests/test_friction.c's cable lying between anchors 200 m apart with 4 m of slack, hooked at
 * mid-span, lifted to 4 m and dragged 10 m sideways (fewer steps: both runs take the same path,
 * which friction makes matter). */
static const char *SNAG = "rod: {length: 204, EI: 0, EA: 1.0e7, weight: 100}\n"
                          "ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}\n"
                          "attachments: [{s: 102, position: [0, 0, 3]}]\n"
                          "seabed: {z: 0, stiffness: 1.0e5, friction: %s}\n"
                          "discretization: {nodes: %d}\n"
                          "analysis: {steps: 1}\n"
                          "stages:\n"
                          "  - {steps: 4, set: {attachments.0.position: [0, 0, 4]}}\n"
                          "  - {steps: 8, set: {attachments.0.position: [0, 10, 4]}}\n";

static mf_solver *snag(const char *mu, int nodes)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml, SNAG, mu, nodes);
    return mf_test_solve(yaml);
}

/* The true errors of c's step k against f's (f on 8 times the intervals: c's node i is f's
 * node 8 i), normalized as the estimate's: position over L, tension over c's largest |T|,
 * reactions over c's largest component. */
static void true_errors(const mf_solver *c, const mf_solver *f, int k, double e[3])
{
    const mf_step *a = &c->steps[k], *b = &f->steps[k];
    const mf_fields *p = &a->nodes, *q = &b->nodes;
    assert_int_equal(q->n - 1, 8 * (p->n - 1));
    double dp = 0, dt = 0, tmax = 0, dr = 0, rmax = 0;
    for (int i = 0; i < p->n; i++) {
        int j = 8 * i;
        mf_assert_close(q->s[j], p->s[i], 1e-9, "the nodes nest");
        dp = fmax(dp, hypot(hypot(p->x[i] - q->x[j], p->y[i] - q->y[j]), p->z[i] - q->z[j]));
        dt = fmax(dt, fabs(p->tension[i] - q->tension[j]));
        tmax = fmax(tmax, fabs(p->tension[i]));
    }
    for (int s = 0; s < a->nsupport; s++)
        for (int x = 0; x < 3; x++) {
            dr = fmax(dr, fabs(a->reaction[s][x] - b->reaction[s][x]));
            rmax = fmax(rmax, fabs(a->reaction[s][x]));
        }
    e[0] = dp / p->s[p->n - 1];
    e[1] = dt / tmax;
    e[2] = dr / rmax;
}

/* The effectivity (estimate over true error) at every step of the drag, where friction acts
 * (stage 2), with friction and without: each within [0.5, 5]. With friction the tension is the
 * interpolated field's, off next to the hook's kink by 3 to 13 % at every spacing (the hook
 * node's neighbour, from 101 to 1601 nodes): the estimate compares that node with the first
 * integral from 4 spacings out and leaves the kink's few spacings out of the coarse levels'
 * differences (estimate_bed.c). Measured on 101 nodes against 801, with friction: position
 * 1.01 .. 2.34, tension 1.21 .. 3.75, reactions 1.03 .. 1.57; without: 2.01 .. 2.55,
 * 1.26 .. 2.28, 1.17 .. 1.98. On 201 against 1601 (docs/accuracy.md) the tension 1.12 .. 1.38
 * with friction, 0.96 .. 1.54 without. The coarse levels slipping from nothing instead (no
 * reference) gave 300 to 1e5. */
static void friction_estimate_should_follow_the_true_error(void **state)
{
    (void)state;
    const char *mus[2] = {"0.3", "0"};
    double low[2][3], high[2][3];
    for (int m = 0; m < 2; m++) {
        mf_solver *c = snag(mus[m], 101), *f = snag(mus[m], 801);
        assert_int_equal(c->nstep, f->nstep);
        double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {0, 0, 0};
        for (int k = 0; k < c->nstep; k++) {
            if (c->steps[k].stage != 2) continue;
            double e[3];
            true_errors(c, f, k, e);
            for (int q = 0; q < 3; q++) {
                double est = c->steps[k].error_estimate[q];
                assert_true(isfinite(est)); /* friction has its estimate */
                lo[q] = fmin(lo[q], est / e[q]);
                hi[q] = fmax(hi[q], est / e[q]);
            }
        }
        print_message("  mu = %s, stage 2 on 101 nodes against 801: effectivity position %.2f .. "
                      "%.2f, tension %.2f .. %.2f, reactions %.2f .. %.2f\n",
                      mus[m], lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
        memcpy(low[m], lo, sizeof lo);
        memcpy(high[m], hi, sizeof hi);
        mf_solver_free(f);
        mf_solver_free(c);
    }
    for (int m = 0; m < 2; m++) {
        assert_true(low[m][0] >= 0.5 && high[m][0] <= 5.0);
        assert_true(low[m][1] >= 0.5 && high[m][1] <= 5.0);
        assert_true(low[m][2] >= 0.5 && high[m][2] <= 5.0);
    }
}

/* A laid line (the issue's: L = 150, w = 100, EA = 1e7, anchor on a k = 1e5 bed, fairlead
 * (120, 0, 50)) whose fairlead then moves to (115, 20, 50) in 4 steps, its laid part sliding
 * against friction mu = 0.3: tolerance 1e-6 accepted with friction, met from 41 even nodes,
 * every step's position and fairlead tension within it against the same model on nodes graded
 * to 4 mm at the anchor and over the touchdown's travel (86.6 .. 87.3 m); the samples compared
 * at the same s. */
static void friction_line_should_meet_the_tolerance(void **state)
{
    (void)state;
    const char *base = "rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}\n"
                       "ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}\n"
                       "seabed: {z: 0, stiffness: 1.0e5, friction: 0.3}\n"
                       "analysis: {steps: 1}\n"
                       "stages: [{steps: 4, set: {ends.end.position: [115, 20, 50]}}]\n"
                       "output: {samples: 751}\n";
    char yaml[2048];
    mf_solver_handle *hs[2];
    mf_solution_info in[2];
    for (int r = 0; r < 2; r++) {
        snprintf(yaml, sizeof yaml, "%sdiscretization: {nodes: %s}\n", base,
                 r == 0 ? "41, tolerance: 1.0e-6"
                        : "101, refine: [{s: 0, spacing: 0.004}, {s: 85.2, spacing: 0.004}, "
                          "{s: 85.6, spacing: 0.004}, {s: 86, spacing: 0.004}, {s: 86.5, spacing: "
                          "0.004}, {s: 87, spacing: 0.004}, {s: 87.5, spacing: 0.004}]");
        mf_error err;
        memset(&err, 0, sizeof err);
        mf_model_handle *m = mf_model_from_string(yaml, "test.yaml", &err);
        if (!m) print_message("%s\n", err.message);
        assert_non_null(m);
        hs[r] = mf_solver_create(m, &err);
        assert_non_null(hs[r]);
        assert_int_equal(mf_solver_solve(hs[r], &err), MF_OK);
        assert_int_equal(mf_solver_info(hs[r], &in[r], &err), MF_OK);
        mf_model_destroy(m);
    }
    print_message("  %d nodes in %d passes, estimate %.3g (tolerance %.3g), met %d; reference %d "
                  "graded nodes\n",
                  in[0].nodes, in[0].adapt_passes, in[0].adapt_estimate, in[0].adapt_tolerance,
                  in[0].adapt_met, in[1].nodes);
    assert_true(in[0].adapt_met);
    assert_int_equal(in[0].nsteps, in[1].nsteps);
    for (int k = 0; k < in[0].nsteps; k++) {
        mf_field_view a, b;
        assert_int_equal(mf_solver_samples(hs[0], k, &a, NULL), MF_OK);
        assert_int_equal(mf_solver_samples(hs[1], k, &b, NULL), MF_OK);
        assert_int_equal(a.n, b.n);
        double dp = 0.0;
        for (int i = 0; i < a.n; i++)
            dp = fmax(dp, hypot(hypot(a.x[i] - b.x[i], a.y[i] - b.y[i]), a.z[i] - b.z[i]));
        double r0[3], r1[3], f0[3], f1[3];
        assert_int_equal(mf_solver_reactions(hs[0], k, r0, r1, NULL), MF_OK);
        assert_int_equal(mf_solver_reactions(hs[1], k, f0, f1, NULL), MF_OK);
        double T = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
        double Tf = sqrt(f1[0] * f1[0] + f1[1] * f1[1] + f1[2] * f1[2]);
        print_message("  step %d: position %.2e of L, fairlead tension %.10g against %.10g "
                      "(%.2e); anchor's vertical force %.4f against %.4f\n",
                      k, dp / 150.0, T, Tf, T / Tf - 1, r0[2], f0[2]);
        assert_true(dp / 150.0 <= 1e-6);
        mf_assert_rel(T, Tf, 1e-6, 1.0, "fairlead tension");
    }
    mf_solver_destroy(hs[1]);
    mf_solver_destroy(hs[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(friction_estimate_should_follow_the_true_error),
        cmocka_unit_test(friction_line_should_meet_the_tolerance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
