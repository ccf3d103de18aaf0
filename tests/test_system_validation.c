/* Validation of systems (docs/validation-systems.md): mfrod's system solver against the closed-
 * form reference mooring of src/analytic/mooring.c (elastic catenaries and a rigid body, no mfrod
 * solver code): a suspended three-leg spread, loaded and turned, to 1e-7 in pose and tensions and
 * 1e-6 in the 6x6 stiffness; the example on its seabed at the tolerance its touchdowns allow; and
 * a MoorDyn file of the same system imported, solved and compared. */
#include "support.h"

#include "analytic/mooring.h"
#include "model/moordyn.h"
#include "solver/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* Legs of L, w, EA from anchors at radius ra, depth za, to fairleads at radius rf, zf on a body
 * held in z, roll and pitch, with force F (6) (tests/support.h), on `nodes` nodes, on a seabed of
 * stiffness k at the anchors' depth when seabed is set: as YAML and as the reference's body. */
typedef struct {
    mf_test_spread_legs legs;
    int seabed, nodes;
    double k; /* seabed stiffness */
} spread_case;

static void spread_text(const spread_case *c, char *buf, size_t n)
{
    char leg[160];
    int at = snprintf(leg, sizeof leg, "    discretization: {nodes: %d}\n", c->nodes);
    if (c->seabed)
        snprintf(leg + at, sizeof leg - (size_t)at, "    seabed: {z: %.17g, stiffness: %g}\n",
                 c->legs.za, c->k);
    mf_test_spread_legs legs = c->legs;
    legs.fixed = "[z, roll, pitch]";
    legs.leg = leg;
    mf_test_spread_text(buf, n, &legs);
}

static void spread_reference(const spread_case *c, mf_ref_body_state *s)
{
    mf_test_spread_reference(&c->legs, c->seabed, s);
}

/* The solver's last step against the reference: pose (metres and radians), the fairlead
 * tensions, and the 6x6 (each entry against sqrt(K_ii K_jj)). */
static void compare(const mf_system *y, const mf_ref_body_state *r, double tol_pose,
                    double tol_tension, double tol_K, const char *what)
{
    const mf_sys_step *st = &y->steps[y->nstep - 1];
    const double *q = st->q + 9, *K = st->stiffness + 27; /* after the three anchors */
    double worst_pose = 0.0, worst_T = 0.0, worst_K = 0.0;
    for (int k = 0; k < 6; k++)
        worst_pose = fmax(worst_pose, fabs(q[k] - r->q[k]) * (k < 3 ? 1.0 / 20.0 : 1.0));
    for (int l = 0; l < 3; l++) {
        const double *f = st->end_force[l][1];
        double T = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        worst_T = fmax(worst_T, fabs(T - r->line[l].tension_fairlead) / r->line[l].tension_fairlead);
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double scale = sqrt(fabs(r->K[i][i] * r->K[j][j]));
            worst_K = fmax(worst_K, fabs(K[6 * i + j] - r->K[i][j]) / scale);
        }
    fprintf(stderr, "%s: pose %.3g (of the 20 m radius), fairlead tension %.3g, stiffness %.3g\n",
            what, worst_pose, worst_T, worst_K);
    assert_true(worst_pose <= tol_pose);
    assert_true(worst_T <= tol_tension);
    assert_true(worst_K <= tol_K);
}

/* Suspended legs (no seabed): the discretization's error is far below 1e-7. */
static void test_suspended_spread_against_closed_form(void **state)
{
    (void)state;
    spread_case c = {.legs = {.L = 700, .w = 1300, .EA = 7.5e8, .ra = 600, .za = -200, .rf = 20,
                              .zf = -10, .F = {4.0e5, 1.5e5, 0, 0, 0, 3.0e6}},
                     .seabed = 0,
                     .nodes = 61};
    char yaml[8192];
    spread_text(&c, yaml, sizeof yaml);
    mf_ref_body_state r;
    spread_reference(&c, &r);
    for (int l = 0; l < 3; l++)
        assert_int_equal(r.line[l].regime, MF_REF_SUSPENDED);
    mf_system *y = mf_test_system(yaml);
    assert_true(fabs(y->steps[y->nstep - 1].q[9]) > 1.0); /* it moved */
    compare(y, &r, 1e-7, 1e-7, 1e-6, "suspended spread, 61 nodes");
    mf_system_free(y);
}

/* The example's legs lying on the seabed: the touchdown's discretization limits the agreement
 * (first order in the spacing, docs/validation-systems.md): 201 nodes and k = 1e7 give the
 * tensions to 2e-5, the pose to 2e-5 of the radius, the stiffness to 1e-2. */
static void test_laid_spread_against_closed_form(void **state)
{
    (void)state;
    spread_case c = {.legs = {.L = 850, .w = 1279, .EA = 7.5e8, .ra = 800, .za = -200, .rf = 20,
                              .zf = -10, .F = {5.0e5, 0, 0, 0, 0, 0}},
                     .seabed = 1,
                     .nodes = 201,
                     .k = 1e7};
    char yaml[8192];
    spread_text(&c, yaml, sizeof yaml);
    mf_ref_body_state r;
    spread_reference(&c, &r);
    mf_system *y = mf_test_system(yaml);
    compare(y, &r, 2e-5, 2e-5, 1e-2, "laid spread, 201 nodes, k 1e7");
    mf_system_free(y);
}

/* The same system written as MoorDyn writes it (tests/data/moordyn/spread3.dat: the anchors
 * shifted by the reference's surge, the platform held at the origin), imported and solved: its
 * fairlead tensions are the reference's at the equilibrium, to what 41 nodes on a seabed allow. */
static void test_moordyn_round_trip(void **state)
{
    (void)state;
    char *text = NULL, *yaml = NULL;
    size_t len = 0;
    mf_error err = {0};
    assert_int_equal(mf_model_file_text(mf_test_path("tests/data/moordyn/spread3.dat"), 1 << 20,
                                        &text, &len, &err),
                     MF_OK);
    assert_int_equal(mf_moordyn_translate(text, len, "spread3.dat", &yaml, &err), MF_OK);
    free(text);
    mf_system *y = mf_test_system(yaml);
    free(yaml);
    spread_case c = {.legs = {.L = 850, .w = 1279, .EA = 7.5e8, .ra = 800, .za = -200, .rf = 20,
                              .zf = -10, .F = {5.0e5, 0, 0, 0, 0, 0}},
                     .seabed = 1};
    mf_ref_body_state r;
    spread_reference(&c, &r);
    const mf_sys_step *st = &y->steps[y->nstep - 1];
    int vessel = y->npt; /* the vessel body follows the points */
    double fx = st->force[3 * vessel + 0];
    fprintf(stderr, "MoorDyn round trip: lines' force on the vessel %.6g (reference -5e5)\n", fx);
    mf_assert_rel(fx, -5.0e5, 5e-3, 1.0, "the lines hold the load");
    for (int l = 0; l < 3; l++) {
        const double *f = st->end_force[l][1];
        double T = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        mf_assert_rel(T, r.line[l].tension_fairlead, 2e-3, 1.0, "fairlead tension");
    }
    mf_system_free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_suspended_spread_against_closed_form),
        cmocka_unit_test(test_laid_spread_against_closed_form),
        cmocka_unit_test(test_moordyn_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
