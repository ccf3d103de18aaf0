/* Initial states (docs/formulation.md §9): straight along the chord, a clamp's tangent or the
 * weight, or the elastic catenary of src/analytic through both held ends, with r, r' and λ at every
 * node. */
#include "solver/initial.h"
#include "solver/seabed_rod.h"
#include "analytic/analytic.h"
#include "analytic/segcat.h"
#include "physics/drag.h"
#include "physics/law.h"
#include "physics/loads.h"
#include "physics/problem.h"

#include <math.h>
#include <string.h>

static int fully_held(const mf_end *e)
{
    return e->has_position && (e->fixed & 7u) == 7u;
}

static int held_z(const mf_end *e)
{
    return e->has_position && (e->fixed & MF_FIX_Z);
}

/* Whether a current drags a segment of the line (one with a diameter). */
static int has_drag(const mf_model *m)
{
    const mf_current *u = &m->env.current;
    int moving = u->uniform[0] != 0 || u->uniform[1] != 0 || u->uniform[2] != 0;
    for (int i = 0; i < u->n; i++)
        moving |= u->velocity[i][0] != 0 || u->velocity[i][1] != 0 || u->velocity[i][2] != 0;
    for (int k = 0; moving && k < m->nprop; k++)
        if (m->prop[k].diameter > 0 && m->prop[k].cd_normal > 0) return 1;
    return 0;
}

/* Whether a cable has one end held in every direction of the model and the other on a rail (held
 * in some directions, free in the rest: along x or y on the bed, or up and down a vertical rail,
 * in any orientation; in a planar model y does not count). Straight, such a cable has no
 * transverse stiffness where the chord is not along its forces, and its first tangent is
 * singular; its given position is a fair guess of where the end slides to (docs/model-format.md
 * `analysis.initial`). */
static int sliding_cable(const mf_model *m)
{
    if (m->rod.EI > 0.0) return 0;
    unsigned all = mf_model_is_planar(m) ? (MF_FIX_X | MF_FIX_Z) : 7u;
    const mf_end *e[2] = {&m->start, &m->end};
    unsigned held[2];
    for (int k = 0; k < 2; k++)
        held[k] = e[k]->has_position ? e[k]->fixed & all : 0u;
    for (int k = 0; k < 2; k++)
        if (held[k] == all && held[1 - k] != 0u && held[1 - k] != all) return 1;
    return 0;
}

mf_initial mf_initial_resolve(const mf_model *m)
{
    if (m->analysis.initial != MF_INITIAL_AUTO) return m->analysis.initial;
    /* A cable with an end that slides (held in z, free along the bed, pulled by its force):
     * straight, it would have no transverse stiffness where the force is not along it, and its
     * first tangent is singular; its given position is a fair guess of where it slides to. */
    int sliding = (!(m->rod.EI > 0.0) && held_z(&m->start) && held_z(&m->end) &&
                   (fully_held(&m->start) || fully_held(&m->end))) ||
                  sliding_cable(m);
    if ((sliding || (fully_held(&m->start) && fully_held(&m->end))) &&
        (mf_line_weight(m) != 0.0 || has_drag(m))) {
        double dx = m->end.position[0] - m->start.position[0];
        double dy = m->end.position[1] - m->start.position[1];
        double dz = m->end.position[2] - m->start.position[2];
        if (sqrt(dx * dx + dy * dy) > 1e-6 * m->rod.length) return MF_INITIAL_CATENARY;
        /* In a current the line hangs downstream whichever way its chord runs. */
        if (has_drag(m) && sqrt(dx * dx + dy * dy + dz * dz) > 1e-6 * m->rod.length)
            return MF_INITIAL_CATENARY;
    }
    return MF_INITIAL_STRAIGHT;
}

/* A point of a straight start at or below the seabed's level starts at the line's resting
 * penetration w/k instead: exactly on the level, the rounded penalty has no stiffness yet, and the
 * first Newton step would let the whole line fall through the seabed (issue 4). */
static void rest_on_seabed(const mf_model *m, double r[3])
{
    double w = mf_line_weight(m);
    if (!m->seabed.present || !(w > 0)) return;
    double rest = m->seabed.z - w / m->seabed.stiffness;
    if (r[2] <= m->seabed.z + 1e-12 * m->rod.length && r[2] > rest) r[2] = rest;
}

#define MF_MAX_POINTS_START 64 /* point forces a piecewise-catenary start takes in one span */

/* The axial stiffness of the whole line: its segments in series (a uniform line's EA). */
static double line_EA(const mf_model *m)
{
    if (m->nprop <= 1) return m->prop[0].EA;
    double compliance = 0.0;
    for (int k = 0; k < m->nprop; k++)
        compliance += (m->prop[k].s1 - m->prop[k].s0) / m->prop[k].EA;
    return compliance > 0 ? m->rod.length / compliance : INFINITY;
}

/* The EA of tension slot k's segment. */
static double slot_EA(const mf_problem *p, int k)
{
    return p->m->prop[p->basis->scal_seg[k]].EA;
}

/* Stores a nodal state given in model axes. */
static void put_node(const mf_problem *p, double *U, int j, const double r[3], const double r1[3])
{
    for (int c = 0; c < p->d; c++) {
        U[p->lay.vec_dof[2 * j] + c] = r[p->axis[c]] - p->origin[c];
        U[p->lay.vec_dof[2 * j + 1] + c] = r1[p->axis[c]];
    }
}

/* The segments' weight between a and b (a <= b). */
static double weight_between(const mf_model *m, double a, double b)
{
    double sum = 0.0;
    for (int k = 0; k < m->nprop; k++) {
        double lo = fmax(a, m->prop[k].s0), hi = fmin(b, m->prop[k].s1);
        if (hi > lo) sum += m->prop[k].weight * (hi - lo);
    }
    return sum;
}

/* The tension at s of a straight line along u with one free end, under lf1 of the dead loads
 * (weight, the uniform load, point loads, the free end's force): what the loads beyond s pull
 * along the line. A line started without it (λ = 0) has no transverse stiffness when EI = 0, so
 * a hanging chain's first tangent would be singular (soak fault 03). Load tables are left out:
 * this is a start, not a solution. */
static double free_end_tension(const mf_model *m, const double u[3], int free_at_end, double lf1,
                               double s)
{
    double q[3], F[3] = {0, 0, 0}, L = m->rod.length;
    for (int c = 0; c < 3; c++)
        q[c] = m->rod.load.uniform[c];
    const mf_end *e = free_at_end ? &m->end : &m->start;
    double len = free_at_end ? L - s : s; /* the part between s and the free end */
    for (int c = 0; c < 3; c++)
        F[c] = e->force[c] + q[c] * len;
    F[2] -= free_at_end ? weight_between(m, s, L) : weight_between(m, 0.0, s);
    for (int i = 0; i < m->npoint; i++)
        if (free_at_end ? m->point[i].s > s : m->point[i].s < s)
            for (int c = 0; c < 3; c++)
                F[c] += m->point[i].force[c];
    double T = 0.0;
    for (int c = 0; c < 3; c++)
        T += (free_at_end ? 1.0 : -1.0) * u[c] * F[c];
    return lf1 * T;
}

static int straight(const mf_problem *p, const mf_model *m, double lf1, double *U, mf_error *err)
{
    double L = m->rod.length, u[3] = {1, 0, 0}, nu = 1.0, origin[3] = {0, 0, 0};
    const mf_end *a = &m->start, *b = &m->end;
    double chord[3] = {0, 0, 0}, len = 0.0;
    if (a->has_position && b->has_position) {
        for (int c = 0; c < 3; c++) {
            chord[c] = b->position[c] - a->position[c];
            len += chord[c] * chord[c];
        }
        len = sqrt(len);
    }
    if (len > 1e-9 * L) {
        for (int c = 0; c < 3; c++)
            u[c] = chord[c] / len;
        if (fully_held(a) && fully_held(b)) nu = len / L;
    } else if (a->has_tangent) {
        memcpy(u, a->tangent, sizeof u);
    } else if (b->has_tangent) {
        memcpy(u, b->tangent, sizeof u);
    } else if (mf_line_weight(m) > 0.0 && (a->has_position != b->has_position)) {
        u[0] = 0.0;
        u[2] = -1.0; /* hanging from its one held end */
    }
    if (a->has_position) {
        memcpy(origin, a->position, sizeof origin);
    } else if (b->has_position) {
        for (int c = 0; c < 3; c++)
            origin[c] = b->position[c] - L * nu * u[c];
    } else {
        return mf_error_set(err, MF_EINPUT,
                            "the rod is held nowhere: give ends.start or ends.end a position");
    }
    for (int j = 0; j < p->basis->nnodes; j++) {
        double s = p->basis->node_s[j], r[3], r1[3];
        for (int c = 0; c < 3; c++) {
            r[c] = origin[c] + s * nu * u[c];
            r1[c] = nu * u[c];
        }
        rest_on_seabed(m, r);
        put_node(p, U, j, r, r1);
    }
    if (!a->fixed != !b->fixed && m->nattach == 0) {
        /* One end free (no held translation): the tension of the loads it carries. */
        for (int k = 0; k < p->basis->nscal; k++) {
            double T = free_end_tension(m, u, b->fixed == 0, lf1, p->basis->scal_s[k]);
            U[p->lay.scal_dof[k]] = mf_law_lambda_of_tension(m->rod.law, slot_EA(p, k), T);
        }
        return MF_OK;
    }
    for (int k = 0; k < p->basis->nscal; k++)
        U[p->lay.scal_dof[k]] = mf_law_lambda_of_stretch(m->rod.law, slot_EA(p, k), nu);
    return MF_OK;
}

/* One span of the initial shape: the unstretched arc [s0, s0 + Ls] between held points A (at s0)
 * and B, with weight w per length. The state of every node and tension unknown in the span is
 * written; the span is laid on the seabed where one of its ends rests on it (docs/formulation.md
 * §13.3), else it hangs as the elastic catenary (§13.2), else it is straight. */
typedef struct {
    const mf_problem *p;
    const mf_model *m;
    double s0, Ls, w;
    const double *A, *B;
    double *U;
    double lf1;             /* the load factor of the start */
    double *td;             /* a laid span's touchdown (arc length) goes here */
    mf_laid_rod_kept *kept; /* a laid rod solved before, or NULL */
} span;

static int in_span(const span *sp, double s)
{
    double tol = 1e-12 * sp->m->rod.length;
    return s >= sp->s0 - tol && s <= sp->s0 + sp->Ls + tol;
}

/* Node j and tension slot values from position, slope (model axes) and tension T of a cable. */
static void put_span_node(const span *sp, int j, const double r[3], const double r1[3])
{
    put_node(sp->p, sp->U, j, r, r1);
}

/* The laid rod of a laid span to (X, Z) (seabed_rod.h) into *rod: sp->kept's when it was solved
 * for the same, else solved into own (and kept); the solve's return. */
static int span_rod(const span *sp, double X, double Z, mf_laid_rod *own, const mf_laid_rod **rod)
{
    const mf_model *m = sp->m;
    mf_laid_rod_kept *k = sp->kept;
    double EA = line_EA(m);
    *rod = own;
    if (k && k->solved && k->Ls == sp->Ls && k->w == sp->w && k->EA == EA && k->law == m->rod.law &&
        k->EI == m->rod.EI && k->X == X && k->Z == Z) {
        *rod = &k->rod;
        return k->rc;
    }
    int rc = mf_laid_rod_solve(sp->Ls, sp->w, EA, m->rod.law, m->rod.EI, X, Z, own);
    if (k) *k = (mf_laid_rod_kept){1, rc, sp->Ls, sp->w, EA, m->rod.EI, X, Z, m->rod.law, *own};
    return rc;
}

static int laid_span(const span *sp)
{
    const mf_model *m = sp->m;
    if (!m->seabed.present || !(sp->w > 0)) return -1;
    double zb = m->seabed.z, tol = 1e-6 * m->rod.length;
    int from_a = sp->A[2] <= zb + tol && sp->B[2] > zb + tol;
    int from_b = sp->B[2] <= zb + tol && sp->A[2] > zb + tol;
    if (!from_a && !from_b) return -1;
    const double *A = from_a ? sp->A : sp->B, *B = from_a ? sp->B : sp->A;
    double dx = B[0] - A[0], dy = B[1] - A[1], X = sqrt(dx * dx + dy * dy), Z = B[2] - zb;
    mf_catenary_laid laid;
    mf_bending_layer bl; /* a rod's touchdown layer (seabed_profile.c) */
    if (!(X > tol) ||
        mf_initial_laid_bending(sp->Ls, sp->w, line_EA(m), m->rod.EI, X, Z, &laid, &bl) != 0 ||
        !(laid.LB > 0))
        return -1;
    double eh[3] = {dx / X, dy / X, 0.0}, H = laid.H, w = sp->w;
    mf_catenary hang = {
        .L0 = sp->Ls - laid.LB, .w = w, .EA = line_EA(m), .law = MF_LAW_HOOKE, .H = H, .Va = 0};
    double pen = w / m->seabed.stiffness, dir = from_a ? 1.0 : -1.0;
    /* A bending rod: its own laid elastica where it solves (seabed_rod.c), else the layer. */
    mf_laid_rod own;
    const mf_laid_rod *rod = &own;
    int bent = m->rod.EI > 0.0 && span_rod(sp, X, Z, &own, &rod) == 0;
    double lift = bent ? rod->s0 : laid.LB - bl.lambda;
    *sp->td = from_a ? sp->s0 + lift : sp->s0 + sp->Ls - lift;
    if (!sp->U) return 0; /* the touchdown alone (mf_initial_laid_touchdown) */
    const mf_basis *b = sp->p->basis;
    for (int j = 0; j < b->nnodes; j++) {
        double s = b->node_s[j];
        if (!in_span(sp, s)) continue;
        double sa = from_a ? s - sp->s0 : sp->s0 + sp->Ls - s; /* from the laid end */
        double r[3], r1[3], T, V, x, z;
        if (bent) {
            double th, k;
            mf_laid_rod_at(rod, sa, &x, &z, &th, &k, &T);
            double nu = mf_law_stretch_of_tension(m->rod.law, line_EA(m), T);
            for (int c = 0; c < 3; c++) {
                r[c] = A[c] + x * eh[c];
                r1[c] = dir * nu * cos(th) * eh[c];
            }
            r[2] = zb + z - (sa <= rod->s0 ? pen : 0.0);
            r1[2] = dir * nu * sin(th);
            put_span_node(sp, j, r, r1);
            continue;
        }
        if (sa <= laid.LB) {
            x = sa * mf_law_stretch_of_tension(m->rod.law, line_EA(m), H);
            z = zb - pen - A[2];
            T = H;
            V = 0.0;
        } else {
            mf_catenary_eval(&hang, sa - laid.LB, &x, &z, &T);
            x += laid.x_touchdown;
            z += zb - A[2];
            V = w * (sa - laid.LB);
        }
        double nu = mf_law_stretch_of_tension(m->rod.law, line_EA(m), T);
        for (int c = 0; c < 3; c++) {
            r[c] = A[c] + x * eh[c];
            r1[c] = dir * nu * H / T * eh[c];
        }
        double dz, dz1;
        mf_initial_bending_layer_at(&bl, sa, &dz, &dz1);
        r[2] = A[2] + z + dz;
        r1[2] = dir * (nu * V / T + dz1);
        put_span_node(sp, j, r, r1);
    }
    for (int k = 0; k < b->nscal; k++) {
        double s = b->scal_s[k];
        if (!in_span(sp, s)) continue;
        double sa = from_a ? s - sp->s0 : sp->s0 + sp->Ls - s;
        double T = sa <= laid.LB ? H : hypot(H, w * (sa - laid.LB)), bend = 0.0;
        if (bent) { /* the multiplier of a bending rod: T - EI kappa^2 (docs/formulation.md §2) */
            double x, z, th, kr;
            mf_laid_rod_at(rod, sa, &x, &z, &th, &kr, &T);
            bend = m->rod.EI * kr * kr;
        }
        sp->U[sp->p->lay.scal_dof[k]] =
            mf_law_lambda_of_tension(m->rod.law, slot_EA(sp->p, k), T) - bend;
    }
    return 0;
}

static int hanging_span(const span *sp)
{
    const mf_model *m = sp->m;
    const double *A = sp->A, *B = sp->B;
    double dx = B[0] - A[0], dy = B[1] - A[1], Z = B[2] - A[2];
    double X = sqrt(dx * dx + dy * dy);
    if (!(X > 1e-6 * m->rod.length) || sp->w == 0.0) return -1;
    /* A span pulled taut starts straight (the catenary of a line stretched beyond its length is
     * nearly straight, and can cost the analytic solver minutes at absurd stretches). */
    if (X * X + Z * Z >= sp->Ls * sp->Ls) return -1;
    double eh[3] = {dx / X, dy / X, 0.0};
    double flip = sp->w < 0 ? -1.0 : 1.0; /* a buoyant line arches up */
    mf_catenary c;
    if (mf_catenary_solve(sp->Ls, fabs(sp->w), line_EA(m), m->rod.law, X, flip * Z, &c) != 0)
        return -1;
    const mf_basis *b = sp->p->basis;
    for (int j = 0; j < b->nnodes; j++) {
        double s = b->node_s[j];
        if (!in_span(sp, s)) continue;
        double x, z, T, sl = s - sp->s0;
        mf_catenary_eval(&c, sl, &x, &z, &T);
        double V = c.Va + c.w * sl, nu = mf_law_stretch_of_tension(m->rod.law, line_EA(m), T);
        double r[3], r1[3];
        for (int k = 0; k < 3; k++) {
            r[k] = A[k] + x * eh[k];
            r1[k] = nu * c.H / T * eh[k];
        }
        r[2] = A[2] + flip * z;
        r1[2] = flip * nu * V / T;
        /* A line hanging through the seabed starts on it instead: laid flat, same stretch. */
        if (m->seabed.present && r[2] < m->seabed.z) {
            double len = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
            r[2] = m->seabed.z - fabs(sp->w) / m->seabed.stiffness;
            for (int k = 0; k < 2; k++)
                r1[k] = len * eh[k];
            r1[2] = 0.0;
        }
        put_span_node(sp, j, r, r1);
    }
    for (int k = 0; k < b->nscal; k++) {
        double s = b->scal_s[k];
        if (!in_span(sp, s)) continue;
        double x, z, T;
        mf_catenary_eval(&c, s - sp->s0, &x, &z, &T);
        sp->U[sp->p->lay.scal_dof[k]] = mf_law_lambda_of_tension(m->rod.law, slot_EA(sp->p, k), T);
    }
    return 0;
}

/* Straight and uniformly stretched from A to B. */
static void straight_span(const span *sp)
{
    const mf_model *m = sp->m;
    double chord[3], len = 0.0;
    for (int c = 0; c < 3; c++) {
        chord[c] = sp->B[c] - sp->A[c];
        len += chord[c] * chord[c];
    }
    len = sqrt(len);
    double nu = len / sp->Ls;
    const mf_basis *b = sp->p->basis;
    for (int j = 0; j < b->nnodes; j++) {
        double s = b->node_s[j];
        if (!in_span(sp, s)) continue;
        double r[3], r1[3], t = (s - sp->s0) / sp->Ls;
        for (int c = 0; c < 3; c++) {
            r[c] = sp->A[c] + t * chord[c];
            r1[c] = chord[c] / sp->Ls;
        }
        rest_on_seabed(m, r);
        put_span_node(sp, j, r, r1);
    }
    for (int k = 0; k < b->nscal; k++)
        if (in_span(sp, b->scal_s[k]))
            sp->U[sp->p->lay.scal_dof[k]] =
                mf_law_lambda_of_stretch(m->rod.law, slot_EA(sp->p, k), nu);
}

/* A span in a current: the elastic catenary of the span's mean load, its weight and the normal
 * drag of the current at its mid-height across its chord, in the plane of the chord and that
 * load (a weightless cable in a current hangs downstream as a catenary does under its weight). */
static int dragged_span(const span *sp)
{
    const mf_model *m = sp->m;
    if (!has_drag(m) || (m->seabed.present && fmin(sp->A[2], sp->B[2]) <= m->seabed.z)) return -1;
    double chord[3], len = 0.0, mid = 0.5 * (sp->A[2] + sp->B[2]), u[3], du[3];
    for (int c = 0; c < 3; c++) {
        chord[c] = sp->B[c] - sp->A[c];
        len += chord[c] * chord[c];
    }
    len = sqrt(len);
    if (!(len > 0) || len >= sp->Ls) return -1;
    const mf_current *cur = &m->env.current;
    mf_current_at(cur->n, cur->z, (const double(*)[3])cur->velocity, cur->uniform, mid, u, du);
    double along = (u[0] * chord[0] + u[1] * chord[1] + u[2] * chord[2]) / len, un[3], unn = 0.0;
    for (int c = 0; c < 3; c++) {
        un[c] = u[c] - along * chord[c] / len;
        unn += un[c] * un[c];
    }
    unn = sqrt(unn);
    /* ½ ρ C_dn d, averaged over the span's length. */
    double a = sp->s0, b = sp->s0 + sp->Ls, coef = 0.0;
    for (int k = 0; k < m->nprop; k++) {
        double lo = fmax(a, m->prop[k].s0), hi = fmin(b, m->prop[k].s1);
        if (hi > lo)
            coef += 0.5 * m->env.water_density * m->prop[k].cd_normal * m->prop[k].diameter *
                    (hi - lo);
    }
    coef /= sp->Ls;
    double q[3] = {0, 0, -sp->w}, qn = 0.0;
    for (int c = 0; c < 3; c++) {
        q[c] += sp->lf1 * coef * unn * un[c];
        qn += q[c] * q[c];
    }
    qn = sqrt(qn);
    if (!(qn > 0)) return -1;
    double up[3] = {-q[0] / qn, -q[1] / qn, -q[2] / qn};
    double Z = chord[0] * up[0] + chord[1] * up[1] + chord[2] * up[2], h[3], X = 0.0;
    for (int c = 0; c < 3; c++) {
        h[c] = chord[c] - Z * up[c];
        X += h[c] * h[c];
    }
    X = sqrt(X);
    if (!(X > 1e-6 * m->rod.length)) return -1;
    double EA = line_EA(m);
    mf_catenary c;
    if (mf_catenary_solve(sp->Ls, qn, EA, m->rod.law, X, Z, &c) != 0) return -1;
    const mf_basis *bs = sp->p->basis;
    for (int j = 0; j < bs->nnodes; j++) {
        double s = bs->node_s[j];
        if (!in_span(sp, s)) continue;
        double x, z, T, sl = s - sp->s0;
        mf_catenary_eval(&c, sl, &x, &z, &T);
        double V = c.Va + c.w * sl, nu = mf_law_stretch_of_tension(m->rod.law, EA, T);
        double r[3], r1[3];
        for (int k = 0; k < 3; k++) {
            r[k] = sp->A[k] + x * h[k] / X + z * up[k];
            r1[k] = nu * (c.H / T * h[k] / X + V / T * up[k]);
        }
        put_span_node(sp, j, r, r1);
    }
    for (int k = 0; k < bs->nscal; k++) {
        double s = bs->scal_s[k];
        if (!in_span(sp, s)) continue;
        double x, z, T;
        mf_catenary_eval(&c, s - sp->s0, &x, &z, &T);
        sp->U[sp->p->lay.scal_dof[k]] = mf_law_lambda_of_tension(m->rod.law, slot_EA(sp->p, k), T);
    }
    return 0;
}

/* Whether rod.load has a vertical part and no horizontal one (-1: a horizontal part). */
static int vertical_load(const mf_dist_load *ld)
{
    int vertical = ld->uniform[2] != 0;
    if (ld->uniform[0] != 0 || ld->uniform[1] != 0) return -1;
    for (int i = 0; i < ld->n; i++) {
        if (ld->value[i][0] != 0 || ld->value[i][1] != 0) return -1;
        vertical |= ld->value[i][2] != 0;
    }
    return vertical;
}

/* The net downward load per length (weight less rod.load's z) averaged over [lo, hi], a piece
 * within one segment and one row interval of the load's table (linear there). */
static double piece_weight(const mf_model *m, double lo, double hi)
{
    double e = 1e-9 * (hi - lo), q0[3], q1[3];
    mf_dist_load_at(m, lo + e, q0);
    mf_dist_load_at(m, hi - e, q1);
    return -0.5 * (q0[2] + q1[2]);
}

/* The breaks of [a, b] where a segment ends or the load's table has a row, in order; their
 * count (at most max), or -1 when there are more. */
static int piece_breaks(const mf_model *m, double a, double b, double *at, int max)
{
    int n = 0;
    at[n++] = a;
    int k = 0, i = 0;
    const mf_dist_load *ld = &m->rod.load;
    for (;;) {
        double next = b;
        while (k < m->nprop && !(m->prop[k].s1 > at[n - 1] + 1e-12 * m->rod.length))
            k++;
        if (k < m->nprop) next = fmin(next, m->prop[k].s1);
        while (i < ld->n && !(ld->s[i] > at[n - 1] + 1e-12 * m->rod.length))
            i++;
        if (i < ld->n) next = fmin(next, ld->s[i]);
        if (n == max) return -1;
        at[n++] = next;
        if (next >= b) return n;
    }
}

/* A span of a segmented line, or one with clumps and buoys, or with a vertical distributed
 * load (a buoyancy section given as rod.load), as the piecewise elastic catenary
 * (analytic/segcat.h): each piece's own net weight and EA, the vertical point forces inside it,
 * laid from the end that rests on the seabed or hung between its ends. Lines with horizontal
 * loads (a distributed load, point forces) are left to the uniform spans. */
static int segmented_span(const span *sp)
{
    const mf_model *m = sp->m;
    int clumps = 0;
    for (int i = 0; i < m->npoint; i++)
        clumps |= m->point[i].has_mass || m->point[i].has_volume;
    int vload = vertical_load(&m->rod.load);
    if (vload < 0 || (m->nprop <= 1 && !clumps && !vload)) return -1;
    double a = sp->s0, b = sp->s0 + sp->Ls, tol = 1e-6 * m->rod.length;
    int laid = 0, forward = 1;
    if (m->seabed.present) {
        double zb = m->seabed.z;
        int on_a = sp->A[2] <= zb + tol, on_b = sp->B[2] <= zb + tol;
        if (on_a != on_b) laid = 1, forward = on_a;
    }
    /* The pieces from the first end P (the laid one, else A) to Q, in arc length t from P. */
    double L[MF_MAX_SEGMENTS], w[MF_MAX_SEGMENTS], EA[MF_MAX_SEGMENTS];
    double ts[MF_MAX_POINTS_START], F[MF_MAX_POINTS_START], at[MF_MAX_SEGMENTS + 1];
    int nseg = 0, npt = 0, nb = piece_breaks(m, a, b, at, MF_MAX_SEGMENTS + 1);
    if (nb < 2) return -1;
    for (int i = 0; i + 1 < nb; i++) {
        int k = forward ? i : nb - 2 - i;
        double lo = at[k], hi = at[k + 1];
        if (!(hi > lo)) continue;
        L[nseg] = hi - lo;
        w[nseg] = sp->lf1 * piece_weight(m, lo, hi);
        EA[nseg++] = m->prop[mf_model_segment_at(m, 0.5 * (lo + hi))].EA;
    }
    for (int i = 0; i < m->npoint; i++) {
        const mf_point_load *q = &m->point[i];
        if (!(q->s > a && q->s < b)) continue;
        if (q->force[0] != 0 || q->force[1] != 0 || npt == MF_MAX_POINTS_START) return -1;
        ts[npt] = forward ? q->s - a : b - q->s;
        F[npt++] = sp->lf1 * q->force[2];
    }
    if (nseg == 0 || !mf_law_is_linear(m->rod.law)) return -1;
    const double *P = forward ? sp->A : sp->B, *Q = forward ? sp->B : sp->A;
    double dx = Q[0] - P[0], dy = Q[1] - P[1], X = sqrt(dx * dx + dy * dy);
    if (!(X > tol)) return -1;
    mf_segcat_line line = {nseg, L, w, EA, npt, ts, F};
    mf_segcat c;
    double zb = laid ? m->seabed.z : P[2];
    if (!laid || mf_segcat_solve_laid(&line, X, Q[2] - zb, &c) != MF_OK) {
        if (mf_segcat_solve(&line, X, Q[2] - P[2], &c) != MF_OK) return -1;
        zb = P[2];
    }
    double eh[3] = {dx / X, dy / X, 0.0}, dir = forward ? 1.0 : -1.0;
    const mf_basis *bs = sp->p->basis;
    for (int j = 0; j < bs->nnodes; j++) {
        double s = bs->node_s[j];
        if (!in_span(sp, s)) continue;
        double t = fmin(fmax(forward ? s - a : b - s, 0.0), sp->Ls), x, z, T, Fx, Fz;
        if (mf_segcat_eval(&line, &c, t, &x, &z, &T) != MF_OK ||
            mf_segcat_force(&line, &c, t, &Fx, &Fz) != MF_OK || !(T > 0))
            return -1;
        const mf_segprops *g = &m->prop[mf_model_segment_at(m, s)];
        double nu = mf_law_stretch_of_tension(m->rod.law, g->EA, T), r[3], r1[3];
        for (int k = 0; k < 3; k++) {
            r[k] = P[k] + x * eh[k];
            r1[k] = dir * nu * Fx / T * eh[k];
        }
        r[2] = zb + z;
        r1[2] = dir * nu * Fz / T;
        if (m->seabed.present && r[2] < m->seabed.z + tol)
            r[2] = fmin(r[2], m->seabed.z - fmax(g->weight, 0.0) / m->seabed.stiffness);
        put_span_node(sp, j, r, r1);
    }
    for (int k = 0; k < bs->nscal; k++) {
        double s = bs->scal_s[k];
        if (!in_span(sp, s)) continue;
        double t = fmin(fmax(forward ? s - a : b - s, 0.0), sp->Ls), T;
        if (mf_segcat_eval(&line, &c, t, NULL, NULL, &T) != MF_OK) return -1;
        sp->U[sp->p->lay.scal_dof[k]] = mf_law_lambda_of_tension(m->rod.law, slot_EA(sp->p, k), T);
    }
    return 0;
}

/* The catenary start: one span between each pair of consecutive held points (the ends and the
 * attachments), each laid, hanging or straight. */
static int catenary(const mf_problem *p, const mf_model *m, double lf1, double *U, double *laid_td,
                    mf_laid_rod_kept *kept)
{
    double w = lf1 * mf_line_weight(m);
    int n = 2 + m->nattach;
    double s_at[2 + MF_MAX_ATTACHMENTS];
    const double *at[2 + MF_MAX_ATTACHMENTS];
    s_at[0] = 0.0;
    at[0] = m->start.position;
    for (int a = 0; a < m->nattach; a++) {
        s_at[1 + a] = m->attach[a].s;
        at[1 + a] = m->attach[a].position;
    }
    s_at[n - 1] = m->rod.length;
    at[n - 1] = m->end.position;
    for (int k = 0; k + 1 < n; k++) {
        double td = NAN;
        span sp = {p, m, s_at[k], s_at[k + 1] - s_at[k], w, at[k], at[k + 1], U, lf1, &td, kept};
        if (dragged_span(&sp) != 0 && segmented_span(&sp) != 0 && laid_span(&sp) != 0 &&
            hanging_span(&sp) != 0)
            straight_span(&sp);
        /* A laid span's touchdown as the nodes can carry it (seabed_profile.c). */
        int its = 0;
        if (td == td) mf_initial_seabed_profile(p, lf1, td, U, &its);
        if (laid_td && td == td) *laid_td = td;
    }
    return MF_OK;
}

/* A split joint's right-hand slope starts as its node's. */
static void copy_joint_slopes(const mf_problem *p, double *U)
{
    for (int v = 2 * p->basis->nnodes + 1; v < p->basis->nvec; v += 2)
        for (int c = 0; c < p->d; c++)
            U[p->lay.vec_dof[v] + c] = U[p->lay.vec_dof[2 * p->basis->vec_block[v] + 1] + c];
}

int mf_initial_state(const mf_problem *p, const mf_model *m, double lf1, double *U, mf_error *err)
{
    memset(U, 0, sizeof(double) * (size_t)p->lay.ndof);
    int rc;
    if (mf_initial_resolve(m) == MF_INITIAL_CATENARY) {
        if (!m->start.has_position || !m->end.has_position)
            return mf_error_set(err, MF_EINPUT,
                                "analysis.initial: catenary needs both ends' positions");
        rc = catenary(p, m, lf1, U, NULL, NULL);
    } else {
        rc = straight(p, m, lf1, U, err);
    }
    copy_joint_slopes(p, U);
    return rc;
}

int mf_initial_catenary_laid(const mf_problem *p, const mf_model *m, double lf1, double *U,
                             double *td, mf_laid_rod_kept *kept)
{
    if (td) *td = NAN;
    if (!m->start.has_position || !m->end.has_position || !(mf_line_weight(m) != 0.0))
        return MF_RETRY;
    memset(U, 0, sizeof(double) * (size_t)p->lay.ndof);
    int rc = catenary(p, m, lf1, U, td, kept);
    copy_joint_slopes(p, U);
    return rc;
}

double mf_initial_laid_touchdown(const mf_model *m, double lf, mf_laid_rod_kept *kept)
{
    double td = NAN;
    span sp = {NULL, m, 0.0, m->rod.length, lf * mf_line_weight(m), m->start.position,
               m->end.position, NULL, lf, &td, kept};
    return laid_span(&sp) == 0 ? td : NAN;
}

int mf_initial_catenary(const mf_problem *p, const mf_model *m, double lf1, double *U)
{
    return mf_initial_catenary_laid(p, m, lf1, U, NULL, NULL);
}

void mf_initial_seabed_scale(const mf_problem *p, double ratio, double *U)
{
    if (!p->m->seabed.present || !(ratio > 0.0)) return;
    int zc = p->d - 1;
    for (int j = 0; j < p->basis->nnodes; j++) {
        double *z = &U[p->lay.vec_dof[2 * j] + zc];
        if (*z < p->zb) *z = p->zb - (p->zb - *z) * ratio;
    }
}
