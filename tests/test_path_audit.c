/* The acceptance audit of issue 11's path following on configurations the other tests do not
 * use (docs/stability.md "Path following on the stable branch"): other lengths, stiffnesses and
 * units (L = 3 m, EI = 2.1e5 N m², EA = 1e8 N), clamped ends, 3D flagpoles, load steps that land
 * exactly on the critical load. The references are the audit's own, computed outside mfrod: an
 * RK4 multiple shooting of the same continuum (docs/formulation.md §2, F = λ r' − EI r''',
 * |r'|² = g(λ), 30 segments of 200 steps, converged to 1e-12 in every quoted digit; the
 * extensible one integrates λ' from the differentiated constraint), Euler's loads, and the
 * limit load of the pushed column found by a golden-section search on the start angle. */
#include "support.h"

#include "mfrod.h"
#include "solver/solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

/* The perfect flagpole (clamped at the origin along +x, free tip) of length L and stiffness EI
 * under P = ratio Pcr (Pcr = π² EI / (4 L²)) along -x at the tip, on `nodes` nodes, the default
 * 10 load steps; in 3D when spatial (a point load of 1e-30 N along y at s = 0.3 L, as in
 * tests/test_branch3d.c). */
static mf_solver *flagpole(double L, double EI, double ratio, int nodes, int spatial, int *rc)
{
    char yaml[768];
    double P = ratio * PI * PI * EI / (4.0 * L * L);
    snprintf(yaml, sizeof yaml,
             "rod: {length: %.17g, EI: %.17g, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], fixed: xyz, tangent: [1, 0, 0]}\n"
             "  end: {force: [%.17g, 0, 0]}\n"
             "%s"
             "discretization: {nodes: %d}\n",
             L, EI, -P, spatial ? "point_loads: [{s: 0.9, force: [0, 1.0e-30, 0]}]\n" : "", nodes);
    return mf_test_run(yaml, 0, NULL, rc);
}

/* The step's critical record is a switched bifurcation at load factor lf (to tol). */
static void assert_switched_at(const mf_solver *s, double lf, double tol)
{
    int found = 0;
    for (int k = 0; k < s->nstep; k++) {
        const mf_critical *c = &s->steps[k].critical;
        if (c->kind == MF_CRITICAL_NONE) continue;
        assert_int_equal(c->kind, MF_CRITICAL_BIFURCATION);
        assert_int_equal(c->switched, 1);
        mf_assert_close(c->load_factor, lf, tol, "bifurcation load factor");
        found++;
    }
    assert_int_equal(found, 1);
}

/* A load step landing exactly on the critical load: the perfect flagpole (L = EI = 1, 41
 * nodes) at 2.5, 2, 5 and 10/3 Pcr, whose default steps put Pcr on a step's end. That step is
 * stable to rounding (lowest eigenvalue 2e-11 μ_ref) and its tangent singular, so every
 * sub-step from it failed; the failure at the smallest was taken as a limit point, handed to arc
 * length, which followed the straight, unstable path: exit 2 unstable_equilibrium, tip
 * deflection 0 (the audit found it; 21 and 81 nodes passed by rounding). Now the bifurcation is
 * recorded at that step and the switch starts from it: exit 0, every step stable, the tip on the
 * elastica. Reference tips (x, z) by shooting with Q = 1e-12: 2.5 Pcr (−0.0960421757258,
 * 0.754405391879), 2 Pcr (0.0708618164018, 0.79696141552), 5 Pcr (−0.418141237817,
 * 0.56526814043); 10/3 Pcr only the switch. Tolerance 1e-6 L (the 41-node error is about 6e-10). */
static void flagpole_stepping_onto_its_critical_load_should_switch(void **state)
{
    (void)state;
    static const double ratio[4] = {2.5, 2.0, 5.0, 10.0 / 3.0};
    static const double tip[3][2] = {{-0.0960421757258, 0.754405391879},
                                     {0.0708618164018, 0.79696141552},
                                     {-0.418141237817, 0.56526814043}};
    for (int i = 0; i < 4; i++) {
        int rc;
        mf_solver *s = flagpole(1.0, 1.0, ratio[i], 41, 0, &rc);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(s->nstep, 10);
        for (int k = 0; k < s->nstep; k++)
            assert_int_equal(s->steps[k].stable, 1);
        assert_switched_at(s, 1.0 / ratio[i], 1e-9);
        const mf_fields *f = &s->steps[s->nstep - 1].nodes;
        print_message("flagpole %.4f Pcr on 41 nodes: tip (%.10f, %.10f)\n", ratio[i],
                      f->x[f->n - 1], f->z[f->n - 1]);
        if (i < 3) {
            mf_assert_close(f->x[f->n - 1], tip[i][0], 1e-6, "tip x");
            mf_assert_close(fabs(f->z[f->n - 1]), tip[i][1], 1e-6, "tip deflection");
        }
        mf_solver_free(s);
    }
}

/* The perfect flagpole in 3D (L = 3 m, EI = 2.1e5 N m²): buckled, its shape turns freely about
 * the clamp's axis (the end load along it), an exact symmetry like the pinned column's about its
 * chord, which mf_chord_axis did not see for a clamped end. On 41 nodes the switch at the
 * bifurcation found no state it could call stable (1.5 and 2.49 Pcr: "switched": false, exit 2
 * unstable_equilibrium with the rod straight); on 81 and 161 it passed with a buckling plane
 * and lowest eigenvalue (±5e-9 … 3.5e-8 μ_ref, the rotation) set by rounding. Now the rotation
 * is gauged and left out: exit 0, every step stable, the shape planar in a coordinate plane,
 * the tip's lateral deflection against the shooting (Q = 1e-12 EI/L²): 2.36572741708 m at
 * 1.5 Pcr, 2.26321617564 m at 2.5 Pcr (tip x 1.09076467476 and −0.288126527177), to 1e-6 L;
 * the lowest eigenvalue left that of the planar model's in-plane mode (0.0528 and 0.0780
 * μ_ref, 1e-3). */
static void perfect_flagpole_in_3d_should_switch_to_a_planar_elastica(void **state)
{
    (void)state;
    static const double ratio[2] = {1.5, 2.5}, want_z[2] = {2.36572741708, 2.26321617564},
                        want_x[2] = {1.09076467476, -0.288126527177},
                        want_low[2] = {0.0528, 0.0780};
    const double L = 3.0;
    for (int i = 0; i < 2; i++) {
        int rc;
        mf_solver *s = flagpole(L, 2.1e5, ratio[i], 41, 1, &rc);
        assert_int_equal(rc, MF_OK);
        for (int k = 0; k < s->nstep; k++)
            assert_int_equal(s->steps[k].stable, 1);
        assert_switched_at(s, 1.0 / ratio[i], 1e-6);
        const mf_step *st = &s->steps[s->nstep - 1];
        const mf_fields *f = &st->nodes;
        double y = f->y[f->n - 1], z = f->z[f->n - 1], lateral = hypot(y, z);
        print_message("3D flagpole %.2f Pcr: tip (%.10f, %.3g, %.10f), lowest %.5f\n", ratio[i],
                      f->x[f->n - 1], y, z, st->lowest);
        mf_assert_close(lateral / L, want_z[i] / L, 1e-6, "tip lateral deflection");
        mf_assert_close(f->x[f->n - 1] / L, want_x[i] / L, 1e-6, "tip x");
        assert_true(fmin(fabs(y), fabs(z)) < 1e-9 * L); /* in a coordinate plane */
        mf_assert_close(st->lowest, want_low[i], 1e-3, "lowest eigenvalue");
        mf_solver_free(s);
    }
}

/* The imperfect pinned column in SI units with a finite EA (L = 3 m, EI = 2.1e5 N m²,
 * EA = 1e8 N), Q = 1e-3 EI/L² at mid-span, 1.5 Pcr, default steps, 161 nodes: every step
 * stable, mid-span deflection against the extensible shooting 1.18551812103 m (the
 * inextensible one is 1.18286788832, 2.7e-3 away: the test sees the stretch law) to 1e-8 L
 * (measured 1.7e-11 m); the
 * same model in millimetres and moved by 1e6 mm along x and −5e5 mm along z gives the same
 * deflection to 1e-9 relative. */
static void extensible_column_in_any_units_should_match_shooting(void **state)
{
    (void)state;
    const double L = 3.0, EI = 2.1e5, P = 1.5 * PI * PI * EI / (L * L), Q = 1e-3 * EI / (L * L);
    double z_si = NAN;
    for (int k = 0; k < 2; k++) {
        double u = k ? 1000.0 : 1.0, x0 = k ? 1e6 : 0.0, z0 = k ? -5e5 : 0.0;
        char yaml[768];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: %.17g, EI: %.17g, EA: 1.0e8}\n"
                 "ends:\n"
                 "  start: {position: [%.17g, 0, %.17g], fixed: xz}\n"
                 "  end: {position: [%.17g, 0, %.17g], fixed: z, force: [%.17g, 0, 0]}\n"
                 "point_loads: [{s: %.17g, force: [0, 0, %.17g]}]\n"
                 "discretization: {nodes: 161}\n",
                 L * u, EI * u * u, x0, z0, x0 + L * u, z0, -P, 0.5 * L * u, Q);
        int rc;
        mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
        assert_int_equal(rc, MF_OK);
        for (int j = 0; j < s->nstep; j++)
            assert_int_equal(s->steps[j].stable, 1);
        const mf_fields *f = &s->steps[s->nstep - 1].nodes;
        double z = (f->z[80] - z0) / u;
        print_message("extensible column (%s): mid-span %.12f m\n", k ? "mm, moved" : "SI", z);
        if (k == 0) {
            z_si = z;
            mf_assert_close(z / L, 1.18551812103 / L, 1e-8, "mid-span deflection");
        } else
            mf_assert_rel(z, z_si, 1e-9, 0.0, "mid-span deflection in mm, moved");
        mf_solver_free(s);
    }
}

/* The straight column's critical load against Euler's for clamped ends, at 11 and 801 nodes:
 * clamped-clamped (4π² EI/L²; the end clamped along x and sliding on it) and clamped-pinned
 * (β² EI/L², β = 4.493409457909064, tan β = β), L = 3 m, EI = 2.1e5 N m²: stable at 0.999 Pcr,
 * one negative eigenvalue at 1.001 Pcr (one load step, plain load control, unstable allowed).
 * The audit measured lowest eigenvalues of ±1.07e-3 (clamped-clamped) and ±8.2e-4
 * (clamped-pinned) μ_ref at every count from 11 to 2001. */
static void clamped_columns_should_lose_stability_at_euler_load(void **state)
{
    (void)state;
    static const double c[2] = {4.0 * PI * PI, 4.493409457909064 * 4.493409457909064};
    static const char *const end_clamp[2] = {", tangent: [1, 0, 0]", ""};
    static const int nodes[2] = {11, 801};
    for (int b = 0; b < 2; b++)
        for (int in = 0; in < 2; in++)
            for (int side = 0; side < 2; side++) {
                double r = side ? 1.001 : 0.999, P = r * c[b] * 2.1e5 / 9.0;
                char yaml[640];
                snprintf(yaml, sizeof yaml,
                         "rod: {length: 3, EI: 2.1e5, EA: .inf}\n"
                         "ends:\n"
                         "  start: {position: [0, 0, 0], fixed: xz, tangent: [1, 0, 0]}\n"
                         "  end: {position: [3, 0, 0], fixed: z%s, force: [%.17g, 0, 0]}\n"
                         "discretization: {nodes: %d}\n"
                         "analysis: {control: load, steps: 1, allow_unstable: true}\n",
                         end_clamp[b], -P, nodes[in]);
                int rc;
                mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
                assert_int_equal(rc, MF_OK);
                const mf_step *st = &s->steps[s->nstep - 1];
                print_message("%s, %d nodes, %.3f Pcr: stable %d, lowest %.3e, %d negative\n",
                              b ? "clamped-pinned" : "clamped-clamped", nodes[in], r, st->stable,
                              st->lowest, st->negative);
                assert_int_equal(st->stable, side ? 0 : 1);
                assert_int_equal(st->negative, side ? 1 : 0);
                assert_true(side ? st->lowest < -5e-4 : st->lowest > 5e-4);
                mf_solver_free(s);
            }
}

/* The snap-through in SI units, pinned and clamped: the column of L = 3 m, EI = 2.1e5 N m²,
 * inextensible, at 1.5 Pcr (pinned: π² EI/L²; clamped at both ends along x, the end sliding on
 * x: 4π² EI/L²), buckled by 0.1 Pcr L²/π² at mid-span in the static steps, then pushed back at
 * mid-span to 1.5 Q* in a stage of 10 steps under auto, 41 nodes. The limit loads by the
 * shooting's extreme of Q over the start angle (pinned, θ₀* = 1.3293159063) or the start
 * curvature (clamped, κ₀* = 2.5428231366 /m): Q* = −191758.213428 N and −767032.853713 N
 * (−8.2182091469 EI/L², the L = EI = 1 value of tests/test_arclength.c computed again, and four
 * times it: each quarter of the clamped strip is half the pinned column); to 1e-4 relative (the
 * audit measured 6.9e-7 and 4.7e-6 on 41 nodes, 2.7e-9 and 3.3e-7 on 161 and 81); the stage
 * parameter falls and rises, one snap-through, the end stable at τ = 1. */
static void snap_through_in_si_units_should_find_its_limit_load(void **state)
{
    (void)state;
    const double L = 3.0, EI = 2.1e5;
    static const double Qstar[2] = {-191758.213428, -767032.853713}, c[2] = {1.0, 4.0};
    static const char *const clamp[2] = {"", ", tangent: [1, 0, 0]"};
    for (int b = 0; b < 2; b++) {
        const double P = 1.5 * c[b] * PI * PI * EI / (L * L), Q0 = 0.1 * c[b] * EI / (L * L);
        const double Qs = Qstar[b], Qe = 1.5 * Qs;
        char yaml[768];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 3, EI: 2.1e5, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], fixed: xz%s}\n"
                 "  end: {position: [3, 0, 0], fixed: z%s, force: [%.17g, 0, 0]}\n"
                 "point_loads: [{s: 1.5, force: [0, 0, %.17g]}]\n"
                 "discretization: {nodes: 41}\n"
                 "stages:\n  - {steps: 10, set: {point_loads.0.force: [0, 0, %.17g]}}\n",
                 clamp[b], clamp[b], -P, Q0, Qe);
        int rc;
        mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
        assert_int_equal(rc, MF_OK);
        int snaps = 0, falls = 0;
        double prev = -INFINITY;
        for (int k = 0; k < s->nstep; k++) {
            const mf_step *st = &s->steps[k];
            if (st->stage == 1 && st->stage_parameter < prev) falls++;
            if (st->stage == 1) prev = st->stage_parameter;
            if (!st->snap.present) continue;
            snaps++;
            double Ql = Q0 + st->snap.tau * (Qe - Q0);
            print_message("%s: snap-through at stage parameter %.10f, Q = %.6f N (reference "
                          "%.6f)\n",
                          b ? "clamped" : "pinned", st->snap.tau, Ql, Qs);
            mf_assert_rel(Ql, Qs, 1e-4, 0.0, "limit load");
        }
        assert_int_equal(snaps, 1);
        assert_true(falls >= 1);
        assert_int_equal(s->steps[s->nstep - 1].stable, 1);
        mf_assert_close(s->steps[s->nstep - 1].stage_parameter, 1.0, 1e-12, "end of the stage");
        mf_solver_free(s);
    }
}

/* A limit point in the static load steps: the clamped-pinned column (clamped at the origin along
 * x, the end on a roller along x; L = 3 m, EI = 2.1e5 N m², inextensible; Pcr = β² EI/L²,
 * β = 4.493409457909064) with Q = 0.01 EI/L² up at mid-span, under P = 1.5 Pcr in the default
 * steps, 41 nodes. The branch deflected with Q has a largest load, P* = 1.1395370141 Pcr (the
 * audit's shooting, P over the start curvature κ₀ maximized: κ₀* = 2.12665 /m, mid-span 0.95773
 * m), load factor 0.7596913427; past it the column snaps to the branch deflected against Q, its
 * mirror, stable (lowest eigenvalue 0.19 μ_ref) and at 1.5 Pcr with mid-span −0.6190647110 m
 * (shooting from the mirrored start). Under auto: one snap-through record at the limit load to
 * 1e-4 (measured 1.6e-5: the fold's location depends on the step, 3.3e-6 at 1.2 Pcr, 2.8e-5 at
 * 2 Pcr, the same on 161 and 641 nodes), the end stable on the far branch, its mid-span to
 * 1e-8 L (measured 5e-10). */
static void clamped_pinned_column_should_snap_at_its_limit_load(void **state)
{
    (void)state;
    const double L = 3.0, EI = 2.1e5, beta = 4.493409457909064;
    const double P = 1.5 * beta * beta * EI / (L * L), Q = 0.01 * EI / (L * L);
    char yaml[640];
    snprintf(yaml, sizeof yaml,
             "rod: {length: 3, EI: 2.1e5, EA: .inf}\n"
             "ends:\n"
             "  start: {position: [0, 0, 0], fixed: xz, tangent: [1, 0, 0]}\n"
             "  end: {position: [3, 0, 0], fixed: z, force: [%.17g, 0, 0]}\n"
             "point_loads: [{s: 1.5, force: [0, 0, %.17g]}]\n"
             "discretization: {nodes: 41}\n",
             -P, Q);
    int rc;
    mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
    assert_int_equal(rc, MF_OK);
    int snaps = 0;
    for (int k = 0; k < s->nstep; k++) {
        const mf_step *st = &s->steps[k];
        if (!st->snap.present) continue;
        snaps++;
        print_message("clamped-pinned: snap-through at load factor %.10f (reference "
                      "0.7596913427)\n",
                      st->snap.load_factor);
        mf_assert_rel(st->snap.load_factor, 0.7596913427, 1e-4, 0.0, "limit load factor");
        assert_int_equal(s->steps[st->snap.from_step].stable, 1);
        assert_true(s->steps[st->snap.from_step].nodes.z[20] > 0.5);
    }
    assert_int_equal(snaps, 1);
    const mf_step *last = &s->steps[s->nstep - 1];
    assert_int_equal(last->stable, 1);
    mf_assert_close(last->load_factor, 1.0, 1e-12, "load factor");
    print_message("clamped-pinned at 1.5 Pcr: mid-span %.10f m\n", last->nodes.z[20]);
    mf_assert_close(last->nodes.z[20] / L, -0.6190647110 / L, 1e-8, "mid-span after the snap");
    mf_solver_free(s);
}

/* The perfect clamped-pinned column (as above, Q = 0), planar and in 3D (end `fixed: yz`, a
 * point load of 1e-30 N along y at s = 0.9 m), default steps under auto. Its bifurcation at Pcr,
 * its branch's limit at 1.1395 Pcr and the snap to the far branch are passed in the static
 * steps; the end is stable there: mid-span |z| 0.619134772362 m at 1.5 Pcr and 0.502825055245
 * m at 2.5 Pcr (the end then at x = −2.18533 m, behind the clamp), by shooting from the
 * mirrored start, to 1e-7 L (measured 4e-12 L on 81 nodes; 41 nodes: 1e-10 L at 1.5 Pcr,
 * 3.3e-8 L at 2.5 Pcr, its discretization error of that large loop). Before the audit's fixes the
 * 3D column diverged (21, 41 nodes) or ended straight (`unstable_equilibrium`): its buckled shape
 * turns freely about the chord, a symmetry mf_chord_axis did not see with a clamp along the chord;
 * and the planar one at 2.5 Pcr on 81 nodes ended straight, exit 2: Pcr at a step's end, and the
 * switch from there to the next step's load found no stable state (past the branch's fold), so
 * sub-steps from the critical state are now halved for the switch too. */
static void perfect_clamped_pinned_column_should_switch_and_snap(void **state)
{
    (void)state;
    const double beta = 4.493409457909064, L = 3.0;
    static const struct {
        double ratio;
        int nodes, spatial;
        double mid;
    } cases[3] = {
        {1.5, 41, 1, 0.619134772362}, {2.5, 81, 0, 0.502825055245}, {2.5, 41, 1, 0.502825055245}};
    for (int i = 0; i < 3; i++) {
        double P = cases[i].ratio * beta * beta * 2.1e5 / (L * L);
        char yaml[640];
        snprintf(yaml, sizeof yaml,
                 "rod: {length: 3, EI: 2.1e5, EA: .inf}\n"
                 "ends:\n"
                 "  start: {position: [0, 0, 0], fixed: xyz, tangent: [1, 0, 0]}\n"
                 "  end: {position: [3, 0, 0], fixed: %s, force: [%.17g, 0, 0]}\n"
                 "%s"
                 "discretization: {nodes: %d}\n",
                 cases[i].spatial ? "yz" : "z", -P,
                 cases[i].spatial ? "point_loads: [{s: 0.9, force: [0, 1.0e-30, 0]}]\n" : "",
                 cases[i].nodes);
        int rc;
        mf_solver *s = mf_test_run(yaml, 0, NULL, &rc);
        assert_int_equal(rc, MF_OK);
        const mf_step *last = &s->steps[s->nstep - 1];
        int j = (cases[i].nodes - 1) / 2;
        double mid = hypot(last->nodes.y[j], last->nodes.z[j]);
        print_message("clamped-pinned %.1f Pcr, %d nodes%s: mid-span %.10f m, lowest %.4f\n",
                      cases[i].ratio, cases[i].nodes, cases[i].spatial ? ", 3D" : "", mid,
                      last->lowest);
        assert_int_equal(last->stable, 1);
        mf_assert_close(last->load_factor, 1.0, 1e-12, "load factor");
        mf_assert_close(mid / L, cases[i].mid / L, 1e-7, "mid-span deflection");
        mf_solver_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flagpole_stepping_onto_its_critical_load_should_switch),
        cmocka_unit_test(perfect_flagpole_in_3d_should_switch_to_a_planar_elastica),
        cmocka_unit_test(extensible_column_in_any_units_should_match_shooting),
        cmocka_unit_test(clamped_columns_should_lose_stability_at_euler_load),
        cmocka_unit_test(snap_through_in_si_units_should_find_its_limit_load),
        cmocka_unit_test(clamped_pinned_column_should_snap_at_its_limit_load),
        cmocka_unit_test(perfect_clamped_pinned_column_should_switch_and_snap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
