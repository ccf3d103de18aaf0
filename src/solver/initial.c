/* Initial states (FORMULATION §9): straight along the chord, a clamp's tangent or the weight, or
 * the elastic catenary of src/analytic through both held ends, with r, r' and λ at every node. */
#include "solver/initial.h"
#include "analytic/analytic.h"

#include <math.h>
#include <string.h>

static int fully_held(const mf_end *e)
{
    return e->has_position && (e->fixed & 7u) == 7u;
}

/* The vertical distributed load the catenary carries: weight less the load's z component. */
static double line_weight(const mf_model *m)
{
    double w = m->rod.weight - m->rod.load.uniform[2];
    if (m->rod.load.n > 0) {
        double sum = 0.0;
        for (int i = 0; i + 1 < m->rod.load.n; i++)
            sum += 0.5 * (m->rod.load.value[i][2] + m->rod.load.value[i + 1][2]) *
                   (m->rod.load.s[i + 1] - m->rod.load.s[i]);
        w -= sum / m->rod.length;
    }
    return w;
}

mf_initial mf_initial_resolve(const mf_model *m)
{
    if (m->analysis.initial != MF_INITIAL_AUTO) return m->analysis.initial;
    if (fully_held(&m->start) && fully_held(&m->end) && line_weight(m) != 0.0) {
        double dx = m->end.position[0] - m->start.position[0];
        double dy = m->end.position[1] - m->start.position[1];
        if (sqrt(dx * dx + dy * dy) > 1e-6 * m->rod.length) return MF_INITIAL_CATENARY;
    }
    return MF_INITIAL_STRAIGHT;
}

/* Stores a nodal state given in model axes. */
static void put_node(const mf_problem *p, double *U, int j, const double r[3], const double r1[3])
{
    for (int c = 0; c < p->d; c++) {
        U[p->lay.vec_dof[2 * j] + c] = r[p->axis[c]];
        U[p->lay.vec_dof[2 * j + 1] + c] = r1[p->axis[c]];
    }
}

static void put_lambda(const mf_problem *p, double *U, double (*lambda_at)(const void *, double),
                       const void *ctx)
{
    for (int k = 0; k < p->basis->nscal; k++)
        U[p->lay.scal_dof[k]] = lambda_at(ctx, p->basis->scal_s[k]);
}

static double const_lambda(const void *ctx, double s)
{
    (void)s;
    return *(const double *)ctx;
}

static int straight(const mf_problem *p, const mf_model *m, double *U, mf_error *err)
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
    } else if (line_weight(m) > 0.0 && (a->has_position != b->has_position)) {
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
        put_node(p, U, j, r, r1);
    }
    double lam = mf_lambda_of_stretch(m->rod.law, m->rod.EA, nu);
    put_lambda(p, U, const_lambda, &lam);
    return MF_OK;
}

typedef struct {
    mf_catenary c;
} cat_ctx;

static double catenary_lambda(const void *ctx, double s)
{
    const mf_catenary *c = &((const cat_ctx *)ctx)->c;
    double x, z, T;
    mf_catenary_eval(c, s, &x, &z, &T);
    /* For a cable T = λν. */
    double nu = isinf(c->EA) ? 1.0 : c->law == MF_LAW_GARRETT ? 0.0 : 1.0 + T / c->EA;
    if (c->law == MF_LAW_GARRETT && !isinf(c->EA)) {
        /* T = EA ν (ν² - 1)/2: Newton from ν = 1. */
        nu = 1.0;
        for (int i = 0; i < 50; i++) {
            double f = 0.5 * c->EA * nu * (nu * nu - 1.0) - T, df = 0.5 * c->EA * (3 * nu * nu - 1);
            nu -= f / df;
        }
    }
    return T / nu;
}

/* A line anchored on the seabed and rising to a fairlead (FORMULATION §13.3): the laid length
 * LB flat on the seabed, the rest a catenary leaving it horizontally. Returns 0 when it applies:
 * one end on the seabed, the other above, and a laid length in the solution. */
static int laid_catenary(const mf_problem *p, const mf_model *m, double w, double *U)
{
    if (!m->seabed.present || !(w > 0)) return -1;
    double zb = m->seabed.z, L = m->rod.length, tol = 1e-6 * L;
    int from_start = m->start.position[2] <= zb + tol && m->end.position[2] > zb + tol;
    int from_end = m->end.position[2] <= zb + tol && m->start.position[2] > zb + tol;
    if (!from_start && !from_end) return -1;
    const double *A = from_start ? m->start.position : m->end.position;
    const double *B = from_start ? m->end.position : m->start.position;
    double dx = B[0] - A[0], dy = B[1] - A[1], X = sqrt(dx * dx + dy * dy), Z = B[2] - zb;
    if (!(X > tol)) return -1;
    double EA = isinf(m->rod.EA) ? INFINITY : m->rod.EA;
    mf_catenary_laid laid;
    if (mf_catenary_laid_solve(L, w, EA, X, Z, &laid) != 0 || !(laid.LB > 0)) return -1;
    double eh[3] = {dx / X, dy / X, 0.0}, H = laid.H, nuH = isinf(EA) ? 1.0 : 1.0 + H / EA;
    mf_catenary span = {.L0 = L - laid.LB, .w = w, .EA = EA, .law = MF_LAW_HOOKE, .H = H, .Va = 0};
    double pen = w / m->seabed.stiffness;
    for (int j = 0; j < p->basis->nnodes; j++) {
        double s = p->basis->node_s[j], sa = from_start ? s : L - s; /* from the anchor */
        double r[3], r1[3], T, V, x, z;
        if (sa <= laid.LB) {
            x = sa * nuH;
            z = zb - pen - A[2];
            T = H;
            V = 0.0;
        } else {
            mf_catenary_eval(&span, sa - laid.LB, &x, &z, &T);
            x += laid.x_touchdown;
            z += zb - A[2];
            V = w * (sa - laid.LB);
        }
        double nu = isinf(EA) ? 1.0 : 1.0 + T / EA, dir = from_start ? 1.0 : -1.0;
        for (int c = 0; c < 3; c++) {
            r[c] = A[c] + x * eh[c];
            r1[c] = dir * nu * H / T * eh[c];
        }
        r[2] = A[2] + z;
        r1[2] = dir * nu * V / T;
        put_node(p, U, j, r, r1);
    }
    for (int k = 0; k < p->basis->nscal; k++) {
        double s = p->basis->scal_s[k], sa = from_start ? s : L - s;
        double T = sa <= laid.LB ? H : hypot(H, w * (sa - laid.LB));
        U[p->lay.scal_dof[k]] = isinf(EA) ? T : T / (1.0 + T / EA);
    }
    return 0;
}

static int catenary(const mf_problem *p, const mf_model *m, double lf1, double *U, mf_error *err)
{
    if (laid_catenary(p, m, lf1 * line_weight(m), U) == 0) return MF_OK;
    const double *A = m->start.position, *B = m->end.position;
    double dx = B[0] - A[0], dy = B[1] - A[1], Z = B[2] - A[2];
    double X = sqrt(dx * dx + dy * dy);
    double eh[3] = {dx / X, dy / X, 0.0};
    double w = lf1 * line_weight(m), flip = w < 0 ? -1.0 : 1.0; /* a buoyant line arches up */
    cat_ctx ctx;
    if (w == 0.0 ||
        mf_catenary_solve(m->rod.length, fabs(w), m->rod.EA, m->rod.law, X, flip * Z, &ctx.c) != 0)
        return straight(p, m, U, err);
    for (int j = 0; j < p->basis->nnodes; j++) {
        double s = p->basis->node_s[j], x, z, T;
        mf_catenary_eval(&ctx.c, s, &x, &z, &T);
        double lam = catenary_lambda(&ctx, s);
        double V = ctx.c.Va + ctx.c.w * s;
        /* r' = ν t, with ν = T/λ for a cable. */
        double nu = lam != 0.0 ? T / lam : 1.0;
        double r[3], r1[3];
        for (int c = 0; c < 3; c++) {
            r[c] = A[c] + x * eh[c];
            r1[c] = nu * ctx.c.H / T * eh[c];
        }
        r[2] = A[2] + flip * z;
        r1[2] = flip * nu * V / T;
        /* A line hanging through the seabed starts on it instead: laid flat, same stretch. */
        if (m->seabed.present && r[2] < m->seabed.z) {
            double len = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
            r[2] = m->seabed.z - w / m->seabed.stiffness; /* resting on it: penetration w/k */
            for (int c = 0; c < 2; c++) r1[c] = len * eh[c];
            r1[2] = 0.0;
        }
        put_node(p, U, j, r, r1);
    }
    put_lambda(p, U, catenary_lambda, &ctx);
    return MF_OK;
}

int mf_initial_state(const mf_problem *p, const mf_model *m, double lf1, double *U, mf_error *err)
{
    memset(U, 0, sizeof(double) * (size_t)p->lay.ndof);
    if (mf_initial_resolve(m) == MF_INITIAL_CATENARY) {
        if (!m->start.has_position || !m->end.has_position)
            return mf_error_set(err, MF_EINPUT,
                                "analysis.initial: catenary needs both ends' positions");
        return catenary(p, m, lf1, U, err);
    }
    return straight(p, m, U, err);
}
