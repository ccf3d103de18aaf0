/* The reference mooring system (src/analytic/mooring.c): one line's forces against catenary.c and
 * the MAP table of docs/formulation.md §13.3, its stiffness against central differences of its
 * own force, the body's stiffness likewise, global balance, a symmetric spread's symmetry and its
 * offset under a horizontal load against a hand check, and the table of docs/validation-systems.md
 * for examples/spread_mooring.yaml, read from the file. */
#include "support.h"

#include "analytic/analytic.h"
#include "analytic/mooring.h"

#include <gsl/gsl_errno.h>
#include <libfyaml.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static double max_abs3(double K[3][3])
{
    double m = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m = fmax(m, fabs(K[i][j]));
    return m;
}

static double norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* Anchor at a, fairlead at a + X e(azimuth) + Z e_z. */
static void place(const double a[3], double azimuth, double X, double Z, double f[3])
{
    f[0] = a[0] + X * cos(azimuth);
    f[1] = a[1] + X * sin(azimuth);
    f[2] = a[2] + Z;
}

/* ---------------------------------------------------------------------------------------------
 * One line. */

static void line_should_match_catenary_c_when_suspended(void **state)
{
    (void)state;
    /* Spans with the anchor force leaving downward (Va < 0), upward (Va > 0), a fairlead below
     * the anchor, and a taut chord longer than L. The same span equations solved by catenary.c's
     * hybrid solver: H and Va to 1e-10 relative (both solve to ~1e-13). */
    const struct {
        double L, w, EA, X, Z;
    } cs[] = {{100, 100, 1e7, 80, 20},
              {100, 100, 1e7, 40, 85},
              {100, 100, 1e7, 80, -30},
              {100, 100, 1e6, 100.5, 5},
              {850, 1279, 7.5e8, 780, 190}};
    const double anchor[3] = {3.0, -7.0, 11.0};
    for (size_t i = 0; i < sizeof cs / sizeof cs[0]; i++) {
        mf_ref_line l = {cs[i].L, cs[i].w, cs[i].EA, 0};
        mf_catenary c;
        mf_ref_line_state s;
        double f[3], az = 0.37 + (double)i, T;
        place(anchor, az, cs[i].X, cs[i].Z, f);
        assert_int_equal(
            mf_catenary_solve(cs[i].L, cs[i].w, cs[i].EA, MF_LAW_HOOKE, cs[i].X, cs[i].Z, &c),
            MF_OK);
        assert_int_equal(mf_ref_line_force(&l, anchor, f, &s), MF_OK);
        assert_int_equal(s.regime, MF_REF_SUSPENDED);
        T = hypot(c.H, c.Va + cs[i].w * cs[i].L);
        mf_assert_rel(s.X, cs[i].X, 1e-14, 1.0, "X");
        mf_assert_rel(s.Z, cs[i].Z, 1e-13, cs[i].X, "Z");
        mf_assert_rel(s.H, c.H, 1e-10, 0.0, "H");
        mf_assert_rel(s.Va, c.Va, 1e-10, T, "Va");
        mf_assert_rel(s.V - s.Va, cs[i].w * cs[i].L, 1e-14, 0.0, "V - Va = w L");
        /* the line pulls the fairlead towards the anchor and down (here V > 0 except in the case
         * of a fairlead below the anchor, where it may push it up), and the anchor towards F */
        mf_assert_rel(s.fairlead[0], -c.H * cos(az), 1e-10, T, "fairlead force x");
        mf_assert_rel(s.fairlead[1], -c.H * sin(az), 1e-10, T, "fairlead force y");
        mf_assert_rel(s.fairlead[2], -(c.Va + cs[i].w * cs[i].L), 1e-10, T, "fairlead force z");
        mf_assert_rel(s.anchor[0], c.H * cos(az), 1e-10, T, "anchor force x");
        mf_assert_rel(s.anchor[1], c.H * sin(az), 1e-10, T, "anchor force y");
        mf_assert_rel(s.anchor[2], c.Va, 1e-10, T, "anchor force z");
        mf_assert_rel(s.tension_fairlead, T, 1e-10, 0.0, "fairlead tension");
    }
}

static void line_should_match_the_map_table_on_the_seabed(void **state)
{
    mf_ref_line l = {150, 100, 1e7, 1};
    mf_ref_line_state s;
    mf_catenary_laid d;
    const double anchor[3] = {-20.0, 5.0, -60.0};
    double f[3];
    (void)state;
    /* docs/formulation.md §13.3 (MAP++'s table): to its printed digits; catenary.c's laid solve
     * (Brent on the suspended length) to 1e-10. */
    place(anchor, -2.1, 120, 50, f);
    assert_int_equal(mf_ref_line_force(&l, anchor, f, &s), MF_OK);
    assert_int_equal(s.regime, MF_REF_TOUCHDOWN);
    mf_assert_close(s.H, 1689.6756, 0.5e-4, "H");
    mf_assert_close(s.LB, 85.293933, 0.5e-6, "LB");
    mf_assert_close(s.V, 6470.6067, 0.5e-4, "VF");
    mf_assert_close(s.tension_fairlead, 6687.5821, 0.5e-4, "TF");
    assert_int_equal(mf_catenary_laid_solve(150, 100, 1e7, 120, 50, &d), MF_OK);
    mf_assert_rel(s.H, d.H, 1e-10, 0.0, "H against catenary.c");
    mf_assert_rel(s.V, d.VF, 1e-10, 0.0, "VF against catenary.c");
    /* the anchor holds the laid part's tension H only; the seabed carries the laid weight */
    mf_assert_close(s.Va, 0.0, 0.0, "Va");
    mf_assert_rel(s.anchor[0], s.H * cos(-2.1), 1e-14, s.H, "anchor force x");
    mf_assert_rel(s.anchor[1], s.H * sin(-2.1), 1e-14, s.H, "anchor force y");
    mf_assert_close(s.anchor[2], 0.0, 0.0, "anchor force z");
    mf_assert_rel(s.seabed_z, 100.0 * s.LB, 1e-14, 0.0, "seabed force");
    mf_assert_rel(s.tension_anchor, s.H, 1e-14, 0.0, "anchor tension");

    /* fully suspended over the same seabed (test_analytic's case): the suspended solution */
    mf_catenary c;
    place(anchor, 0.5, 140, 50, f);
    assert_int_equal(mf_ref_line_force(&l, anchor, f, &s), MF_OK);
    assert_int_equal(s.regime, MF_REF_SUSPENDED);
    assert_int_equal(mf_catenary_solve(150, 100, 1e7, MF_LAW_HOOKE, 140, 50, &c), MF_OK);
    assert_true(c.Va > 0.0);
    mf_assert_rel(s.H, c.H, 1e-10, 0.0, "H suspended over a seabed");
    mf_assert_rel(s.Va, c.Va, 1e-10, c.H, "Va suspended over a seabed");
}

static void slack_line_should_hang_vertically(void **state)
{
    mf_ref_line l = {150, 100, 1e5, 1};
    mf_ref_line_state s;
    const double anchor[3] = {0.0, 0.0, 0.0}, f[3] = {30.0, 40.0, 50.0};
    (void)state;
    /* X = 50 < L - Ls: H = 0, the hanging length Ls solves Z = Ls + w Ls^2/(2 EA) (1e-14) */
    assert_int_equal(mf_ref_line_force(&l, anchor, f, &s), MF_OK);
    assert_int_equal(s.regime, MF_REF_SLACK);
    double Ls = s.V / l.w;
    mf_assert_close(s.H, 0.0, 0.0, "H");
    mf_assert_rel(Ls + l.w * Ls * Ls / (2.0 * l.EA), 50.0, 1e-14, 0.0, "hanging length");
    mf_assert_rel(s.LB, 150.0 - Ls, 1e-14, 0.0, "LB");
    mf_assert_close(s.fairlead[2], -s.V, 0.0, "fairlead force z");
    mf_assert_close(hypot(s.fairlead[0], s.fairlead[1]) + norm(s.anchor), 0.0, 0.0, "no H");
    /* dV/dZ = w / (1 + w Ls/EA); nothing else */
    mf_assert_rel(s.K[2][2], l.w / (1.0 + l.w * Ls / l.EA), 1e-14, 0.0, "K_zz");
    mf_assert_close(max_abs3(s.K) - s.K[2][2], 0.0, 0.0, "only K_zz");
}

/* Central differences of the fairlead force against K, entry by entry within 1e-6 of the largest
 * entry (steps 1e-4 m: the truncation error is ~(1e-4/(H/w))^2, rounding ~1e-16 T/1e-4). */
static void check_line_stiffness(const mf_ref_line *l, const double a[3], const double f[3],
                                 const char *what)
{
    mf_ref_line_state s, p, m;
    const double h = 1e-4;
    assert_int_equal(mf_ref_line_force(l, a, f, &s), MF_OK);
    double scale = max_abs3(s.K);
    assert_true(scale > 0.0);
    for (int j = 0; j < 3; j++) {
        double fp[3] = {f[0], f[1], f[2]}, fm[3] = {f[0], f[1], f[2]};
        fp[j] += h;
        fm[j] -= h;
        assert_int_equal(mf_ref_line_force(l, a, fp, &p), MF_OK);
        assert_int_equal(mf_ref_line_force(l, a, fm, &m), MF_OK);
        assert_int_equal(p.regime, s.regime);
        assert_int_equal(m.regime, s.regime);
        for (int i = 0; i < 3; i++) {
            double fd = -(p.fairlead[i] - m.fairlead[i]) / (2.0 * h);
            mf_assert_close(s.K[i][j], fd, 1e-6 * scale, what);
            mf_assert_close(s.K[i][j], s.K[j][i], 1e-13 * scale, "K symmetric");
        }
    }
    /* moving the anchor instead: the same K with the opposite sign (1e-6) */
    for (int j = 0; j < 3; j++) {
        double ap[3] = {a[0], a[1], a[2]}, am[3] = {a[0], a[1], a[2]};
        ap[j] += h;
        am[j] -= h;
        assert_int_equal(mf_ref_line_force(l, ap, f, &p), MF_OK);
        assert_int_equal(mf_ref_line_force(l, am, f, &m), MF_OK);
        for (int i = 0; i < 3; i++)
            mf_assert_close(s.K[i][j], (p.fairlead[i] - m.fairlead[i]) / (2.0 * h), 1e-6 * scale,
                            "K from the anchor");
    }
}

static void line_stiffness_should_match_differences_of_the_force(void **state)
{
    const double a[3] = {3.0, -7.0, 11.0};
    double f[3];
    (void)state;
    const struct {
        double L, w, EA, X, Z;
        int seabed, regime;
    } cs[] = {
        {100, 100, 1e7, 80, 20, 0, MF_REF_SUSPENDED},     /* Va < 0 */
        {100, 100, 1e7, 40, 85, 0, MF_REF_SUSPENDED},     /* Va > 0 */
        {100, 100, 1e7, 80, -30, 0, MF_REF_SUSPENDED},    /* fairlead below the anchor */
        {100, 100, 1e7, 60, -75, 0, MF_REF_SUSPENDED},    /* V < 0 at the fairlead */
        {100, 100, 1e6, 100.5, 5, 0, MF_REF_SUSPENDED},   /* taut */
        {150, 100, 1e7, 120, 50, 1, MF_REF_TOUCHDOWN},    /* MAP */
        {150, 100, 1e5, 120, 50, 1, MF_REF_TOUCHDOWN},    /* soft */
        {150, 100, 1e7, 140, 50, 1, MF_REF_SUSPENDED},    /* over a seabed */
        {150, 100, 1e5, 50, 50, 1, MF_REF_SLACK},         /* slack */
        {850, 1279, 7.5e8, 780, 190, 1, MF_REF_TOUCHDOWN} /* the example's chain */
    };
    for (size_t i = 0; i < sizeof cs / sizeof cs[0]; i++) {
        mf_ref_line l = {cs[i].L, cs[i].w, cs[i].EA, cs[i].seabed};
        mf_ref_line_state s;
        place(a, 1.1 * (double)i - 0.4, cs[i].X, cs[i].Z, f);
        assert_int_equal(mf_ref_line_force(&l, a, f, &s), MF_OK);
        assert_int_equal(s.regime, cs[i].regime);
        if (i == 3) assert_true(s.V < 0.0);
        check_line_stiffness(&l, a, f, "line K against differences");
    }
}

static void line_stiffness_should_be_continuous_at_the_touchdown(void **state)
{
    mf_ref_line l = {150, 100, 1e7, 1};
    mf_ref_line_state s, lo, hi;
    const double a[3] = {0.0, 0.0, 0.0};
    double xl = 120.0, xh = 140.0;
    (void)state;
    /* bisect X to the span where the touchdown reaches the anchor (LB -> 0) */
    for (int i = 0; i < 60; i++) {
        double x = 0.5 * (xl + xh), f[3] = {x, 0.0, 50.0};
        assert_int_equal(mf_ref_line_force(&l, a, f, &s), MF_OK);
        if (s.regime == MF_REF_TOUCHDOWN)
            xl = x;
        else
            xh = x;
    }
    double fl[3] = {xl, 0.0, 50.0}, fh[3] = {xh, 0.0, 50.0};
    assert_int_equal(mf_ref_line_force(&l, a, fl, &lo), MF_OK);
    assert_int_equal(mf_ref_line_force(&l, a, fh, &hi), MF_OK);
    assert_int_equal(lo.regime, MF_REF_TOUCHDOWN);
    assert_int_equal(hi.regime, MF_REF_SUSPENDED);
    mf_assert_close(lo.LB, 0.0, 1e-6, "LB at the boundary");
    mf_assert_close(hi.Va, 0.0, 1e-6 * hi.V, "Va at the boundary");
    /* the two span equations agree with their derivatives at Va = 0: K within 1e-9 across a
     * step of ~1e-14 m (it varies by ~1e-12 there; a jump would show at O(1)) */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            mf_assert_close(lo.K[i][j], hi.K[i][j], 1e-9 * max_abs3(hi.K), "K across touchdown");
}

/* ---------------------------------------------------------------------------------------------
 * The body. */

/* Three legs at 0, 120, 240 degrees, anchors at radius ra and depth za, fairleads at radius rf
 * and height zf in body axes. */
static void spread(mf_ref_body *b, mf_ref_line line, double ra, double za, double rf, double zf)
{
    memset(b, 0, sizeof *b);
    b->nline = 3;
    for (int i = 0; i < 3; i++) {
        double t = 2.0 * PI * i / 3.0;
        b->line[i] = line;
        b->anchor[i][0] = ra * cos(t);
        b->anchor[i][1] = ra * sin(t);
        b->anchor[i][2] = za;
        b->offset[i][0] = rf * cos(t);
        b->offset[i][1] = rf * sin(t);
        b->offset[i][2] = zf;
    }
}

static const mf_ref_line chain = {850.0, 1279.0, 7.5e8, 1};

/* K against central differences of the body force at pose q: entry (i, j) within 1e-6 k0 l_i l_j,
 * k0 the largest entry of the translation block, l = 1 for force rows and translation columns and
 * the fairlead radius (20 m) for moment rows and angle columns (steps 1e-4 m, 5e-6 rad). */
static void check_body_stiffness(const mf_ref_body *b, const double q[6])
{
    mf_ref_body_state s, p, m;
    const double lever = 20.0;
    assert_int_equal(mf_ref_body_force(b, q, &s), MF_OK);
    double k0 = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            k0 = fmax(k0, fabs(s.K[i][j]));
    for (int j = 0; j < 6; j++) {
        double qp[6], qm[6], h = j < 3 ? 1e-4 : 5e-6;
        memcpy(qp, q, sizeof qp);
        memcpy(qm, q, sizeof qm);
        qp[j] += h;
        qm[j] -= h;
        assert_int_equal(mf_ref_body_force(b, qp, &p), MF_OK);
        assert_int_equal(mf_ref_body_force(b, qm, &m), MF_OK);
        for (int i = 0; i < 6; i++) {
            double fd = -(p.force[i] - m.force[i]) / (2.0 * h);
            double tol = 1e-6 * k0 * (i < 3 ? 1.0 : lever) * (j < 3 ? 1.0 : lever);
            mf_assert_close(s.K[i][j], fd, tol, "body K against differences");
        }
    }
}

static void body_stiffness_should_match_differences_of_the_force(void **state)
{
    mf_ref_body b;
    (void)state;
    /* the example's spread, and a fourth, shorter line without a seabed to an anchor above the
     * seabed (asymmetric, suspended), at a yawed, pitched and rolled pose off the centre */
    spread(&b, chain, 800.0, -200.0, 20.0, -10.0);
    b.nline = 4;
    b.line[3] = (mf_ref_line){300.0, 800.0, 2e8, 0};
    b.anchor[3][0] = -150.0;
    b.anchor[3][1] = -220.0;
    b.anchor[3][2] = -120.0;
    b.offset[3][0] = -8.0;
    b.offset[3][1] = -12.0;
    b.offset[3][2] = -4.0;
    const double q[6] = {12.0, -7.0, 2.5, 0.04, -0.09, 0.35};
    check_body_stiffness(&b, q);
    mf_ref_body_state s;
    assert_int_equal(mf_ref_body_force(&b, q, &s), MF_OK);
    for (int i = 0; i < 3; i++)
        assert_int_equal(s.line[i].regime, MF_REF_TOUCHDOWN);
    assert_int_equal(s.line[3].regime, MF_REF_SUSPENDED);
}

static void body_equilibrium_should_balance_globally(void **state)
{
    mf_ref_body b;
    mf_ref_body_state s;
    const double q0[6] = {0, 0, 0, 0, 0, 0};
    (void)state;
    /* all six DOFs free: a buoyancy excess, a horizontal load and a moment */
    spread(&b, chain, 800.0, -200.0, 20.0, -10.0);
    b.force[0] = 3.0e5;
    b.force[1] = -1.2e5;
    b.force[2] = 1.5e6;
    b.force[3] = 2.0e5;
    b.force[4] = -1.0e5;
    b.force[5] = 4.0e5;
    assert_int_equal(mf_ref_body_equilibrium(&b, q0, &s), MF_OK);
    assert_true(s.residual <= 1e-12);
    /* force: applied + the anchors' and the seabed's reactions on the lines + the lines' weights
     * = 0, to rounding (1e-13 of the total weight) */
    double R[3][3], W = 0.0, sum[3] = {b.force[0], b.force[1], b.force[2]}, mom[3], Sm = 0.0;
    memcpy(mom, b.force + 3, sizeof mom);
    mf_body_rotation(s.q + 3, R, NULL);
    for (int i = 0; i < 3; i++) {
        const mf_ref_line_state *l = &s.line[i];
        W += b.line[i].w * b.line[i].L;
        for (int j = 0; j < 3; j++)
            sum[j] -= l->anchor[j];
        sum[2] += l->seabed_z - b.line[i].w * b.line[i].L;
        /* moment about the body origin of the fairlead forces, from the fairleads' places */
        double a[3];
        for (int j = 0; j < 3; j++)
            a[j] = R[j][0] * b.offset[i][0] + R[j][1] * b.offset[i][1] + R[j][2] * b.offset[i][2];
        mom[0] += a[1] * l->fairlead[2] - a[2] * l->fairlead[1];
        mom[1] += a[2] * l->fairlead[0] - a[0] * l->fairlead[2];
        mom[2] += a[0] * l->fairlead[1] - a[1] * l->fairlead[0];
        Sm += norm(a) * l->tension_fairlead;
    }
    for (int j = 0; j < 3; j++) {
        mf_assert_close(sum[j], 0.0, 1e-13 * W, "global force balance");
        mf_assert_close(mom[j], 0.0, 1e-12 * Sm, "moment balance about the body origin");
        mf_assert_close(s.force[j] + b.force[j], 0.0, 1e-12 * W, "lines' force + applied");
    }
    /* the buoyancy excess lifts it and the moment turns it: a non-trivial pose */
    assert_true(s.q[2] > 0.1 && fabs(s.q[3]) > 1e-3 && fabs(s.q[5]) > 1e-3);
}

static void symmetric_spread_should_have_a_symmetric_stiffness(void **state)
{
    mf_ref_body b;
    mf_ref_body_state s;
    const double q0[6] = {7.0, -4.0, 0.0, 0.0, 0.0, 0.05};
    (void)state;
    spread(&b, chain, 800.0, -200.0, 20.0, -10.0);
    b.fixed = MF_DOF_Z | MF_DOF_ROLL | MF_DOF_PITCH;
    assert_int_equal(mf_ref_body_equilibrium(&b, q0, &s), MF_OK);
    /* no load: back to the centre (1e-9 m, 1e-11 rad: the residual 1e-12 of 1.7 MN over K) */
    mf_assert_close(s.q[0], 0.0, 1e-9, "x");
    mf_assert_close(s.q[1], 0.0, 1e-9, "y");
    mf_assert_close(s.q[5], 0.0, 1e-11, "yaw");
    /* 3-fold symmetry: the translation block and the roll-pitch block are isotropic, translation
     * and yaw decouple; mirror symmetry about x: surge-pitch = -sway-roll, surge-roll = 0. All to
     * 1e-10 of the diagonal (the pose is centred to 1e-9 m). */
    double kt = s.K[0][0], kr = s.K[3][3];
    mf_assert_rel(s.K[1][1], kt, 1e-10, 0.0, "Kyy = Kxx");
    mf_assert_close(s.K[0][1], 0.0, 1e-10 * kt, "Kxy");
    mf_assert_close(s.K[1][0], 0.0, 1e-10 * kt, "Kyx");
    mf_assert_close(s.K[0][5], 0.0, 1e-10 * kt * 20.0, "K x-yaw");
    mf_assert_close(s.K[1][5], 0.0, 1e-10 * kt * 20.0, "K y-yaw");
    mf_assert_close(s.K[5][0], 0.0, 1e-10 * kt * 20.0, "K yaw-x");
    mf_assert_rel(s.K[4][4], kr, 1e-10, 0.0, "Kpitch = Kroll");
    mf_assert_close(s.K[3][4], 0.0, 1e-10 * kr, "K roll-pitch");
    mf_assert_rel(s.K[0][4], -s.K[1][3], 1e-10, 0.0, "K x-pitch = -K y-roll");
    mf_assert_close(s.K[0][3], 0.0, 1e-10 * kt * 20.0, "K x-roll");
    /* by hand from one leg (1e-12): Kxx = (3/2)(dH/dX + H/X), Kzz = 3 dV/dZ; yaw moves each
     * fairlead by r across its radial leg, turning the pull by r/X and lengthening the lever
     * of the pull H by r: Kyaw = 3 (r^2 H/X + r H) */
    const mf_ref_line_state *l = &s.line[0];
    double det = l->flex[0][0] * l->flex[1][1] - l->flex[0][1] * l->flex[1][0];
    double HX = l->flex[1][1] / det, VZ = l->flex[0][0] / det, r = 20.0;
    mf_assert_rel(kt, 1.5 * (HX + l->H / l->X), 1e-12, 0.0, "Kxx by hand");
    mf_assert_rel(s.K[2][2], 3.0 * VZ, 1e-12, 0.0, "Kzz by hand");
    mf_assert_rel(s.K[5][5], 3.0 * (r * r * l->H / l->X + r * l->H), 1e-12, 0.0, "Kyaw by hand");
    check_body_stiffness(&b, s.q);
}

/* The x balance of the spread pushed along +x by F at offset d (z, roll, pitch held; y = yaw = 0
 * by the mirror symmetry): from catenary.c's laid solve on the spans by hand. Leg 1 (anchor at +x)
 * pulls the body with +H1, legs 2 and 3 with -H2 (390 + d)/X2 each. */
static double x_balance(double d, double F)
{
    mf_catenary_laid l1, l2;
    double X1 = 780.0 - d, dy = 800.0 * sin(2.0 * PI / 3.0) - 20.0 * sin(2.0 * PI / 3.0);
    double X2 = hypot(390.0 + d, dy);
    assert_int_equal(mf_catenary_laid_solve(850.0, 1279.0, 7.5e8, X1, 190.0, &l1), MF_OK);
    assert_int_equal(mf_catenary_laid_solve(850.0, 1279.0, 7.5e8, X2, 190.0, &l2), MF_OK);
    return l1.H - 2.0 * l2.H * (390.0 + d) / X2 + F;
}

static void horizontal_load_should_offset_the_spread_by_the_hand_check(void **state)
{
    mf_ref_body b;
    mf_ref_body_state s, s0;
    const double q0[6] = {0, 0, 0, 0, 0, 0};
    (void)state;
    spread(&b, chain, 800.0, -200.0, 20.0, -10.0);
    b.fixed = MF_DOF_Z | MF_DOF_ROLL | MF_DOF_PITCH;
    assert_int_equal(mf_ref_body_force(&b, q0, &s0), MF_OK);

    /* small load: the offset is F/Kxx to first order (1e-3: the quadratic term is ~d K'/K) */
    b.force[0] = 1.0e3;
    assert_int_equal(mf_ref_body_equilibrium(&b, q0, &s), MF_OK);
    mf_assert_rel(s.q[0], 1.0e3 / s0.K[0][0], 1e-3, 0.0, "small offset = F/Kxx");

    /* the example's load: bisection of the hand balance x_balance (decreasing in d) to 1e-12 m;
     * the body's offset to 1e-9 relative, y and yaw zero to 1e-9 m and 1e-11 rad */
    b.force[0] = 5.0e5;
    assert_int_equal(mf_ref_body_equilibrium(&b, q0, &s), MF_OK);
    double lo = 0.0, hi = 60.0;
    assert_true(x_balance(lo, 5e5) > 0.0 && x_balance(hi, 5e5) < 0.0);
    while (hi - lo > 1e-12)
        if (x_balance(0.5 * (lo + hi), 5e5) > 0.0)
            lo = 0.5 * (lo + hi);
        else
            hi = 0.5 * (lo + hi);
    mf_assert_rel(s.q[0], 0.5 * (lo + hi), 1e-9, 0.0, "offset against the hand balance");
    mf_assert_close(s.q[1], 0.0, 1e-9, "no sway");
    mf_assert_close(s.q[5], 0.0, 1e-11, "no yaw");

    /* along a mirror axis (60 degrees) the offset stays along the load (1e-9 rad) */
    b.force[0] = 5.0e5 * cos(PI / 3.0);
    b.force[1] = 5.0e5 * sin(PI / 3.0);
    assert_int_equal(mf_ref_body_equilibrium(&b, q0, &s), MF_OK);
    mf_assert_close(atan2(s.q[1], s.q[0]), PI / 3.0, 1e-9, "offset direction");
    mf_assert_close(s.q[5], 0.0, 1e-11, "no yaw at 60 degrees");
}

/* ---------------------------------------------------------------------------------------------
 * The example of examples/spread_mooring.yaml and its table in docs/validation-systems.md. */

/* The scalar of the example's YAML at a libfyaml path ("/points/anchor1/position/0"), NULL when
 * there is none (fy_document_scanf does not take a path ending in an index). */
static const char *yaml_scalar(struct fy_document *d, const char *path, char *buf, size_t size)
{
    struct fy_node *n = fy_node_by_path(fy_document_root(d), path, FY_NT, FYNWF_DONT_FOLLOW);
    size_t len;
    const char *text = n && fy_node_is_scalar(n) ? fy_node_get_scalar(n, &len) : NULL;
    if (!text || len + 1 > size) return NULL;
    memcpy(buf, text, len);
    buf[len] = '\0';
    return buf;
}

static double yaml_number(struct fy_document *d, const char *path)
{
    char buf[64], *end;
    assert_non_null(yaml_scalar(d, path, buf, sizeof buf));
    double v = strtod(buf, &end);
    assert_true(end != buf && *end == '\0');
    return v;
}

/* The reference body of examples/spread_mooring.yaml, read from the file (so that the table is
 * the file's): each line's one segment and seabed, its anchor point and fairlead offset, the
 * platform's force and held DOFs; then its state at the start (q = 0) when loaded = 0, else at
 * equilibrium under the file's force. */
static void example(int loaded, mf_ref_body *b, mf_ref_body_state *s)
{
    static const char *dof[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    struct fy_document *d =
        fy_document_build_from_file(NULL, mf_test_path("examples/spread_mooring.yaml"));
    char path[200], name[64], held[64];
    double q0[6];
    assert_non_null(d);
    memset(b, 0, sizeof *b);
    b->nline = 3;
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "/lines/%d/ends/start/point", i);
        assert_non_null(yaml_scalar(d, path, name, sizeof name));
        for (int j = 0; j < 3; j++) {
            snprintf(path, sizeof path, "/points/%s/position/%d", name, j);
            b->anchor[i][j] = yaml_number(d, path);
            snprintf(path, sizeof path, "/lines/%d/ends/end/offset/%d", i, j);
            b->offset[i][j] = yaml_number(d, path);
        }
        snprintf(path, sizeof path, "/lines/%d/rod/segments/0/", i);
        char *tail = path + strlen(path);
        strcpy(tail, "length");
        b->line[i].L = yaml_number(d, path);
        strcpy(tail, "weight");
        b->line[i].w = yaml_number(d, path);
        strcpy(tail, "EA");
        b->line[i].EA = yaml_number(d, path);
        strcpy(tail, "EI");
        mf_assert_close(yaml_number(d, path), 0.0, 0.0, "EI = 0");
        snprintf(path, sizeof path, "/lines/%d/seabed/z", i);
        /* the reference's seabed is at the anchor's level, frictionless */
        mf_assert_close(yaml_number(d, path), b->anchor[i][2], 0.0, "seabed at the anchor");
        snprintf(path, sizeof path, "/lines/%d/seabed/friction", i);
        mf_assert_close(yaml_number(d, path), 0.0, 0.0, "no friction");
        b->line[i].seabed = 1;
    }
    for (int k = 0; k < 6; k++) {
        snprintf(path, sizeof path, "/bodies/platform/force/%d", k);
        b->force[k] = yaml_number(d, path);
        snprintf(path, sizeof path, "/bodies/platform/position/%d", k);
        q0[k] = yaml_number(d, path);
    }
    for (int k = 0; k < 6; k++) {
        snprintf(path, sizeof path, "/bodies/platform/fixed/%d", k);
        if (!yaml_scalar(d, path, held, sizeof held)) break;
        for (int j = 0; j < 6; j++)
            if (!strcmp(held, dof[j])) b->fixed |= 1u << j;
    }
    fy_document_destroy(d);
    assert_int_equal(b->fixed, MF_DOF_Z | MF_DOF_ROLL | MF_DOF_PITCH);
    if (loaded) {
        assert_int_equal(mf_ref_body_equilibrium(b, q0, s), MF_OK);
    } else {
        memset(b->force, 0, sizeof b->force);
        assert_int_equal(mf_ref_body_force(b, q0, s), MF_OK);
    }
}

/* MFROD_PRINT_TABLE=1 ./test_mooring_ref prints the table of docs/validation-systems.md. */
static void print_table(const char *what, const mf_ref_body_state *s)
{
    static const char *dof[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    static const char *row[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
    printf("\n%s: pose [%.10g, %.3g, %g, %g, %g, %.3g]; lines' force and moment [%.10g, %.3g, "
           "%.10g, %.3g, %.10g, %.3g]\n\n",
           what, s->q[0], s->q[1], s->q[2], s->q[3], s->q[4], s->q[5], s->force[0], s->force[1],
           s->force[2], s->force[3], s->force[4], s->force[5]);
    printf(
        "| leg | X (m) | H (N) | V (N) | fairlead tension (N) | anchor tension (N) | LB (m) |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < 3; i++) {
        const mf_ref_line_state *l = &s->line[i];
        printf("| %d | %.10g | %.10g | %.10g | %.10g | %.10g | %.10g |\n", i + 1, l->X, l->H, l->V,
               l->tension_fairlead, l->tension_anchor, l->LB);
    }
    printf("\n| leg | dH/dX (N/m) | dH/dZ = dV/dX (N/m) | dV/dZ (N/m) | H/X (N/m) |\n");
    printf("|---|---|---|---|---|\n");
    for (int i = 0; i < 3; i++) {
        const mf_ref_line_state *l = &s->line[i];
        double det = l->flex[0][0] * l->flex[1][1] - l->flex[0][1] * l->flex[1][0];
        printf("| %d | %.7g | %.7g | %.7g | %.7g |\n", i + 1, l->flex[1][1] / det,
               -l->flex[0][1] / det, l->flex[0][0] / det, l->H / l->X);
    }
    printf("\n| K | x (/m) | y (/m) | z (/m) | roll (/rad) | pitch (/rad) | yaw (/rad) |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < 6; i++) {
        printf("| %s (%s) |", row[i], i < 3 ? "N" : "N m");
        for (int j = 0; j < 6; j++) {
            /* entries below 1e-12 of the row's scale are rounding: zero by symmetry */
            double scale = 3e4 * (i < 3 ? 1.0 : 20.0) * (j < 3 ? 1.0 : 20.0);
            if (fabs(s->K[i][j]) < 1e-12 * scale)
                printf(" 0 |");
            else
                printf(" %.7g |", s->K[i][j]);
        }
        printf("   <!-- %s -->\n", dof[i]);
    }
}

static void example_should_match_the_docs_table(void **state)
{
    mf_ref_body b;
    mf_ref_body_state s0, s;
    (void)state;
    example(0, &b, &s0);
    example(1, &b, &s);
    if (getenv("MFROD_PRINT_TABLE")) {
        print_table("At rest", &s0);
        print_table("Under 500 kN along +x", &s);
    }
    /* docs/validation-systems.md, to its printed digits (10 significant for the states, 7 for
     * K); the zeros of K are zero by symmetry, here to 1e-12 of 3e4 N/m l_i l_j */
    const struct {
        double X, H, V, T, LB;
    } rest = {780, 322153.5327, 464181.6208, 565019.8897, 487.0745733},
      leg[3] = {{748.4199088, 119614.051, 342245.6049, 362545.9629, 582.4115677},
                {796.2598654, 585148.3635, 585720.8375, 827929.6509, 392.0478205},
                {796.2598654, 585148.3635, 585720.8375, 827929.6509, 392.0478205}};
    const double K0[6][6] = {{17058.97, 0, 0, 0, 1307.771, 0}, {0, 17058.97, 0, -1307.771, 0, 0},
                             {0, 0, 13654.18, 0, 0, 0},        {0, -1307.771, 0, 24588840, 0, 0},
                             {1307.771, 0, 0, 0, 24588840, 0}, {0, 0, 0, 0, 0, 19824830}};
    const double K[6][6] = {
        {17774.83, 0, 7709.779, 0, -24113.07, 0},  {0, 34258.71, 0, 57815.58, 0, 14920.34},
        {7709.779, 0, 14800.43, 0, -24021.15, 0},  {0, 57815.58, 0, 33554150, 0, -4950894},
        {-24113.07, 0, -24021.15, 0, 24859390, 0}, {0, 14920.34, 0, -5081389, 0, 26457630}};
    mf_assert_close(s.q[0], 31.58009118, 0.5e-8, "surge");
    mf_assert_close(s.q[1], 0.0, 1e-9, "sway");
    mf_assert_close(s.q[5], 0.0, 1e-11, "yaw");
    for (int i = 0; i < 3; i++) {
        const mf_ref_line_state *l = &s.line[i], *r = &s0.line[i];
        mf_assert_rel(r->X, rest.X, 0.5e-9, 0.0, "X at rest");
        mf_assert_rel(r->H, rest.H, 0.5e-9, 0.0, "H at rest");
        mf_assert_rel(r->V, rest.V, 0.5e-9, 0.0, "V at rest");
        mf_assert_rel(r->tension_fairlead, rest.T, 0.5e-9, 0.0, "tension at rest");
        mf_assert_rel(r->LB, rest.LB, 0.5e-9, 0.0, "LB at rest");
        mf_assert_rel(l->X, leg[i].X, 0.5e-9, 0.0, "X");
        mf_assert_rel(l->H, leg[i].H, 0.5e-9, 0.0, "H");
        mf_assert_rel(l->V, leg[i].V, 0.5e-9, 0.0, "V");
        mf_assert_rel(l->tension_fairlead, leg[i].T, 0.5e-9, 0.0, "fairlead tension");
        mf_assert_rel(l->tension_anchor, leg[i].H, 0.5e-9, 0.0, "anchor tension");
        mf_assert_rel(l->LB, leg[i].LB, 0.5e-9, 0.0, "LB");
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double zero = 1e-12 * 3e4 * (i < 3 ? 1.0 : 20.0) * (j < 3 ? 1.0 : 20.0);
            mf_assert_close(s0.K[i][j], K0[i][j], fmax(0.5e-6 * fabs(K0[i][j]), zero), "K at rest");
            mf_assert_close(s.K[i][j], K[i][j], fmax(0.5e-6 * fabs(K[i][j]), zero), "K loaded");
        }
}

static void reference_should_refuse_what_it_cannot_solve(void **state)
{
    mf_ref_line l = {100, 100, 1e7, 0};
    mf_ref_line_state s;
    mf_ref_body b;
    mf_ref_body_state bs;
    const double a[3] = {0, 0, 0}, up[3] = {0, 0, 50}, below[3] = {50, 0, -10}, q[6] = {0};
    (void)state;
    assert_int_equal(mf_ref_line_force(&l, a, up, &s), MF_EINPUT); /* vertical chord */
    l.seabed = 1;
    assert_int_equal(mf_ref_line_force(&l, a, below, &s), MF_EINPUT); /* under the seabed */
    l.seabed = 0;
    l.EA = INFINITY;
    assert_int_equal(mf_ref_line_force(&l, a, below, &s), MF_EINPUT);
    spread(&b, chain, 800.0, -200.0, 20.0, -10.0);
    b.nline = 0;
    assert_int_equal(mf_ref_body_force(&b, q, &bs), MF_EINPUT);
    b.nline = 3;
    b.fixed = 64;
    assert_int_equal(mf_ref_body_equilibrium(&b, q, &bs), MF_EINPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(line_should_match_catenary_c_when_suspended),
        cmocka_unit_test(line_should_match_the_map_table_on_the_seabed),
        cmocka_unit_test(slack_line_should_hang_vertically),
        cmocka_unit_test(line_stiffness_should_match_differences_of_the_force),
        cmocka_unit_test(line_stiffness_should_be_continuous_at_the_touchdown),
        cmocka_unit_test(body_stiffness_should_match_differences_of_the_force),
        cmocka_unit_test(body_equilibrium_should_balance_globally),
        cmocka_unit_test(symmetric_spread_should_have_a_symmetric_stiffness),
        cmocka_unit_test(horizontal_load_should_offset_the_spread_by_the_hand_check),
        cmocka_unit_test(example_should_match_the_docs_table),
        cmocka_unit_test(reference_should_refuse_what_it_cannot_solve),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
