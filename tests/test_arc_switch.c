/* Branch switching under analysis.control: arc_length (src/solver/arclength.c, docs/stability.md
 * "Arc length and snap-through"): the perfect pinned column and flagpole of L = EI = 1,
 * EA = .inf in 3D past Pcr lose stability on the straight path at a bifurcation; arc length
 * brackets it, records it (kind bifurcation at stage parameter Pcr/P, switched), goes on along
 * the critical mode on the stable buckled branch and lands on τ = 1 stable, at the end position
 * of the elastica by shooting (src/analytic/beam_column.c, mf_column_solve with Q = 1e-9: the
 * buckled perfect column, its plane the rod's choice, so compared by the distance off the axis).
 * The imperfect columns (a lateral load across) have no crossing and land on the shooting
 * solution at their lateral load. */
#include "support.h"

#include "mfrod.h"
#include "analytic/beam_column.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* pinned: start fixed in xyz at the origin, end at (1, 0, 0) fixed in yz under -ratio Pcr along
 * x (Pcr = π²), a lateral load Q at mid-span along +z; else the flagpole: clamped along +x at
 * the origin, the free tip under -ratio Pcr (Pcr = π²/4) and Q along +z. */
static mf_solver *column(int pinned, double ratio, double Q, int nodes, const char *control,
                         int *rc)
{
    char yaml[640], load[128] = "";
    if (pinned) {
        if (Q != 0.0)
            snprintf(load, sizeof load, "point_loads: [{s: 0.5, force: [0, 0, %.17g]}]\n", Q);
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 1, EI: 1, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], fixed: xyz}\n"
                 "  end: {position: [1, 0, 0], fixed: yz, force: [%.17g, 0, 0]}\n"
                 "%sdiscretization: {nodes: %d}\nanalysis: {control: %s}\n",
                 -ratio * PI * PI, load, nodes, control);
    } else
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 1, EI: 1, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], tangent: [1, 0, 0]}\n"
                 "  end: {force: [%.17g, 0, %.17g]}\n"
                 "discretization: {nodes: %d}\nanalysis: {control: %s}\n",
                 -ratio * 0.25 * PI * PI, Q, nodes, control);
    return mf_test_run(yaml, 0, NULL, rc);
}

/* The last step's node j: x and the distance off the x axis. */
static void last_node(const mf_solver *s, int j, double *x, double *r)
{
    const mf_fields *f = &s->steps[s->nstep - 1].nodes;
    assert_true(j < f->n);
    *x = f->x[j];
    *r = hypot(f->y[j], f->z[j]);
}

/* The perfect columns: one bifurcation at Pcr/P (to 1e-3) recorded and switched, every step
 * after it stable, the last at τ = 1 with the end (pinned: the roller's x and the mid-span's
 * deflection; flagpole: the tip) of the shooting elastica to 1e-5 L. The pinned case stays
 * below 2.18 Pcr, past which its buckled branch is itself unstable (docs/stability.md). */
static void perfect_columns_should_switch_under_arc_length(void **state)
{
    (void)state;
    static const struct {
        int pinned;
        double ratio;
        int nodes;
    } cases[] = {{1, 1.5, 41}, {0, 1.5, 41}, {0, 2.5, 41},
                 {1, 1.5, 81}, {0, 1.5, 81}, {0, 2.5, 81}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int pinned = cases[c].pinned, nodes = cases[c].nodes, rc;
        double ratio = cases[c].ratio, Pcr = pinned ? PI * PI : 0.25 * PI * PI;
        mf_column ref;
        assert_int_equal(mf_column_solve(pinned ? MF_COLUMN_PINNED : MF_COLUMN_FLAGPOLE,
                                         ratio * Pcr, 1e-9, 50, &ref),
                         MF_OK);
        mf_solver *s = column(pinned, ratio, 0.0, nodes, "arc_length", &rc);
        int found = -1;
        for (int k = 0; k < s->nstep; k++)
            if (s->steps[k].critical.kind != MF_CRITICAL_NONE) {
                assert_int_equal(found, -1); /* one crossing */
                found = k;
            }
        assert_true(found >= 0);
        const mf_critical *cr = &s->steps[found].critical;
        const mf_step *last = &s->steps[s->nstep - 1];
        double x, r, x_ref, r_ref;
        if (pinned) {
            double xm;
            last_node(s, nodes - 1, &x, &r);
            last_node(s, (nodes - 1) / 2, &xm, &r);
            assert_true(fabs(last->nodes.s[(nodes - 1) / 2] - 0.5) < 1e-12);
            x_ref = ref.x_end;
            r_ref = fabs(ref.z_mid);
        } else {
            last_node(s, nodes - 1, &x, &r);
            x_ref = ref.x_end;
            r_ref = fabs(ref.z_end);
        }
        print_message("%s %d nodes at %.1f Pcr: rc %d, %d steps, %s at stage parameter %.6f "
                      "(Pcr/P %.6f), switched %d; last τ %.12g stable %d; x %.8f (ref %.8f, "
                      "%.1e), off axis %.8f (ref %.8f, %.1e)\n",
                      pinned ? "pinned" : "flagpole", nodes, ratio, rc, s->nstep,
                      cr->kind == MF_CRITICAL_BIFURCATION ? "bifurcation" : "limit point", cr->tau,
                      1.0 / ratio, cr->switched, last->stage_parameter, last->stable, x, x_ref,
                      x - x_ref, r, r_ref, r - r_ref);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(cr->kind, MF_CRITICAL_BIFURCATION);
        assert_int_equal(cr->switched, 1);
        assert_true(fabs(cr->tau - 1.0 / ratio) < 1e-3);
        assert_true(fabs(cr->load_factor - cr->tau) < 1e-15);
        for (int k = found; k < s->nstep; k++)
            assert_int_equal(s->steps[k].stable, 1);
        assert_true(fabs(last->stage_parameter - 1.0) < 1e-12);
        assert_true(fabs(x - x_ref) < 1e-5);
        assert_true(fabs(r - r_ref) < 1e-5);
        mf_solver_free(s);
    }
}

/* The imperfect columns (Q across along +z: no crossing on the path) under arc length: no
 * critical point recorded, every step stable, the last at τ = 1 with the end (pinned: the
 * roller's x and the mid-span's z; flagpole: the tip's x and z) of the shooting solution at the
 * same Q to 1e-5 L, deflected along +z, in the loads' plane (y within 1e-9). */
static void imperfect_columns_should_not_switch(void **state)
{
    (void)state;
    static const struct {
        int pinned;
        double ratio, Q;
    } cases[] = {{1, 1.5, 0.01}, {0, 1.5, 1e-3}, {0, 2.5, 1e-3}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int pinned = cases[c].pinned, rc;
        double ratio = cases[c].ratio, Pcr = pinned ? PI * PI : 0.25 * PI * PI;
        mf_column ref;
        assert_int_equal(mf_column_solve(pinned ? MF_COLUMN_PINNED : MF_COLUMN_FLAGPOLE,
                                         ratio * Pcr, cases[c].Q, 50, &ref),
                         MF_OK);
        mf_solver *s = column(pinned, ratio, cases[c].Q, 41, "arc_length", &rc);
        const mf_step *last = &s->steps[s->nstep - 1];
        const mf_fields *f = &last->nodes;
        int j = pinned ? 20 : 40;
        double x = f->x[40], z = f->z[j], x_ref = ref.x_end, z_ref = pinned ? ref.z_mid : ref.z_end;
        double y = 0.0;
        for (int i = 0; i < f->n; i++)
            y = fmax(y, fabs(f->y[i]));
        print_message("imperfect %s at %.1f Pcr, Q %g: rc %d, %d steps; x %.8f (ref %.8f, %.1e), "
                      "z %.8f (ref %.8f, %.1e), |y| %.1e\n",
                      pinned ? "pinned" : "flagpole", ratio, cases[c].Q, rc, s->nstep, x, x_ref,
                      x - x_ref, z, z_ref, z - z_ref, y);
        assert_int_equal(rc, MF_OK);
        for (int k = 0; k < s->nstep; k++) {
            assert_int_equal(s->steps[k].critical.kind, MF_CRITICAL_NONE);
            assert_int_equal(s->steps[k].stable, 1);
        }
        assert_true(fabs(last->stage_parameter - 1.0) < 1e-12);
        assert_true(fabs(x - x_ref) < 1e-5);
        assert_true(fabs(z - z_ref) < 1e-5);
        assert_true(y < 1e-9);
        mf_solver_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(perfect_columns_should_switch_under_arc_length),
        cmocka_unit_test(imperfect_columns_should_not_switch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
