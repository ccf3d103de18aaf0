/* Field values at a point (fields.h): one loop over the trial functions of a point, whether they
 * come from an mf_eval or from the basis table, and the tension, stretch and curvature that
 * follow (docs/formulation.md §2.1). */
#include "physics/fields.h"
#include "physics/drag.h"
#include "physics/loads.h"
#include "physics/seabed.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Positions enter the fields relative to the first position unknown of the support: the value
 * shape functions sum to 1 and their derivatives to 0, so r' = Σ N_j' (r_j - r_ref) + Σ H_j' r'_j
 * exactly, while the rounding of N_j' r_j (N_j' ~ 1/h, r_j ~ the rod's size) would otherwise
 * swamp the stretch of a finely discretized long rod. The offset of that unknown, or -1. */
static int reference_of(const mf_problem *p, const int *slot, int n)
{
    for (int j = 0; j < n; j++)
        if (slot[j] % 2 == 0) return p->lay.vec_dof[slot[j]];
    return -1;
}

/* The loop: ntrial functions at slots slot[], their value and nder - 1 derivatives at
 * trial[j * stride + a]; nlam tension functions lam[] at lam_slot[]. Inline: each caller's
 * constant stride and nder unroll it. */
static inline void interpolate(const mf_problem *p, const double *U, int ntrial, const int *slot,
                               const double *trial, int stride, int nder, int nlam,
                               const int *lam_slot, const double *lam, mf_field *f)
{
    static const double zero[3] = {0, 0, 0};
    int d = p->d < 3 ? p->d : 3; /* 2 or 3 by construction: bounds the loops below */
    /* Sums in locals: through f, every += would be a store the compiler must keep (f may alias
     * U or the functions as far as it knows). */
    double r[4][3] = {{0.0}}, lambda = 0.0;
    int at = reference_of(p, slot, ntrial);
    const double *ref = at >= 0 ? U + at : zero;
    for (int j = 0; j < ntrial; j++) {
        const double *u = U + p->lay.vec_dof[slot[j]];
        const double *N = trial + (size_t)j * (size_t)stride;
        int value = slot[j] % 2 == 0;
        for (int c = 0; c < d; c++) {
            double x = value ? u[c] - ref[c] : u[c];
            for (int a = 0; a < nder; a++)
                r[a][c] += N[a] * x;
        }
    }
    for (int c = 0; c < d; c++)
        r[0][c] += ref[c];
    for (int k = 0; k < nlam; k++)
        lambda += lam[k] * U[p->lay.scal_dof[lam_slot[k]]];
    memcpy(f->r, r, sizeof r);
    f->lambda = lambda;
}

/* acc + a b in a wide accumulator (the curvature's sum below). With a 64-bit long double
 * (x86-64) the sum is that; elsewhere (a quad long double in software, or none) Dot2 of Ogita,
 * Rump and Oishi: the product's error by fma, the sum's by Knuth's two-sum, both kept in acc.lo
 * (MF_WIDE_DOT2 chooses it on x86-64 too, to test it). */
#if LDBL_MANT_DIG == 64 && !defined(MF_WIDE_DOT2)
#define MF_WIDE_LONG_DOUBLE 1
#endif
#ifdef MF_WIDE_LONG_DOUBLE
typedef long double wide;
static inline void wide_add(wide *acc, double a, wide b)
{
    *acc += (wide)a * b;
}
#else
typedef struct {
    double hi, lo;
} wide;
static inline void wide_add(wide *acc, double a, wide b)
{
    double p = a * b.hi, e = fma(a, b.hi, -p) + a * b.lo, s = acc->hi + p, v = s - acc->hi;
    acc->lo += (acc->hi - (s - v)) + (p - v) + e;
    acc->hi = s;
}
#endif

/* x + y + (xl + yl) (y, yl may be 0) as a wide value. */
static inline wide wide_of(double x, double y, double xl, double yl)
{
#ifdef MF_WIDE_LONG_DOUBLE
    return ((wide)x + (wide)y) + ((wide)xl + (wide)yl);
#else
    double s = x + y, v = s - x, e = (x - (s - v)) + (y - v) + (xl + yl);
    return (wide){s, e};
#endif
}

static inline double wide_double(wide x)
{
#ifdef MF_WIDE_LONG_DOUBLE
    return (double)x;
#else
    return x.hi + x.lo;
#endif
}

/* The same at the state U + lo held in two doubles (fields.h). Where the rounding sits
 * (docs/reliability.md "The balance's rounding floor"): the curvature's terms N_j'' (r_j - r_ref)
 * are of k/h for k spacings of support, their sum of 1/L, so a double sum leaves eps k n of the
 * curvature, which the test functions' 1/h^2 bring to eps k n^2 of the load scale in every row;
 * its residual stays in the reactions. That sum is taken wide, each r_j - r_ref with its low part;
 * r and r' (terms of k and of 1, no such cancellation) in double. */
static void interpolate_lo(const mf_problem *p, const double *U, const double *lo, int ntrial,
                           const int *slot, const double *trial, int stride, int nlam,
                           const int *lam_slot, const double *lam, mf_field *f)
{
    int d = p->d < 3 ? p->d : 3;
    double r[2][3] = {{0.0}}, lambda = 0.0;
    wide r2[3];
    memset(r2, 0, sizeof r2);
    int at = reference_of(p, slot, ntrial);
    for (int j = 0; j < ntrial; j++) {
        int k = p->lay.vec_dof[slot[j]];
        const double *N = trial + (size_t)j * (size_t)stride;
        int value = slot[j] % 2 == 0 && at >= 0;
        for (int c = 0; c < d; c++) {
            wide x = value ? wide_of(U[k + c], -U[at + c], lo[k + c], -lo[at + c])
                           : wide_of(U[k + c], 0.0, lo[k + c], 0.0);
            double xd = wide_double(x);
            r[0][c] += N[0] * xd;
            r[1][c] += N[1] * xd;
            wide_add(&r2[c], N[2], x);
        }
    }
    memset(f->r, 0, sizeof f->r);
    for (int c = 0; c < d; c++) {
        f->r[0][c] = at >= 0 ? r[0][c] + U[at + c] + lo[at + c] : r[0][c];
        f->r[1][c] = r[1][c];
        f->r[2][c] = wide_double(r2[c]);
    }
    for (int k = 0; k < nlam; k++)
        lambda += lam[k] * U[p->lay.scal_dof[lam_slot[k]]];
    f->lambda = lambda;
}

void mf_field_at(const mf_problem *p, const mf_eval *e, const double *U, mf_field *f)
{
    interpolate(p, U, e->ntrial, e->trial_slot, &e->trial[0][0], 4, 4, e->nlam, e->lam_slot, e->lam,
                f);
}

void mf_field_at_qpoint_lo(const mf_problem *p, int iq, const double *U, const double *lo,
                           mf_field *f)
{
    const mf_table *t = &p->table;
    const mf_qpoint *q = &t->q[iq];
    if (lo)
        interpolate_lo(p, U, lo, q->ntrial, t->trial_slot + q->trial, &t->trial[q->trial][0], 3,
                       q->nlam, t->lam_slot + q->lam, t->lam + q->lam, f);
    else
        interpolate(p, U, q->ntrial, t->trial_slot + q->trial, &t->trial[q->trial][0], 3, 3,
                    q->nlam, t->lam_slot + q->lam, t->lam + q->lam, f);
}

void mf_field_at_qpoint(const mf_problem *p, int iq, const double *U, mf_field *f)
{
    mf_field_at_qpoint_lo(p, iq, U, NULL, f);
}

void mf_field_values_at(const mf_problem *p, const mf_eval *e, const double *U,
                        mf_field_values *out)
{
    mf_field fd;
    mf_field_at(p, e, U, &fd);
    double r[3] = {0, 0, 0}, r1[3] = {0, 0, 0}, r2[3] = {0, 0, 0}, r3[3] = {0, 0, 0};
    for (int c = 0; c < p->d; c++) {
        r[p->axis[c]] = fd.r[0][c] + p->origin[c];
        r1[p->axis[c]] = fd.r[1][c];
        r2[p->axis[c]] = fd.r[2][c];
        r3[p->axis[c]] = fd.r[3][c];
    }
    double nu = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
    double cx = r1[1] * r2[2] - r1[2] * r2[1], cy = r1[2] * r2[0] - r1[0] * r2[2],
           cz = r1[0] * r2[1] - r1[1] * r2[0];
    double kappa = nu > 0 ? sqrt(cx * cx + cy * cy + cz * cz) / (nu * nu * nu) : 0.0;
    double r13 = r1[0] * r3[0] + r1[1] * r3[1] + r1[2] * r3[2];
    memcpy(out->r, r, sizeof r);
    out->lambda = fd.lambda;
    out->stretch = nu;
    /* T = F·t = λν - EI (r'''·r')/ν (docs/formulation.md §2.1). */
    double EI = p->m->prop[e->seg].EI;
    out->tension = nu > 0 ? fd.lambda * nu - EI * r13 / nu : 0.0;
    out->curvature = kappa;
    out->moment = EI * kappa;
    out->seg = e->seg;
}

int mf_field_load_needs_shape(const mf_problem *p)
{
    return p->m->seabed.present || p->drag;
}

/* Adds the seabed's normal reaction and the current's drag on the shape f of segment seg: the
 * same terms as mf_assemble's at a quadrature point (docs/formulation.md §2.2, §17). */
static void shape_load(const mf_problem *p, int seg, double lf, const mf_field *f, double q[3])
{
    const mf_model *m = p->m;
    int d = p->d < 3 ? p->d : 3, zc = d - 1;
    const double *r = f->r[0], *r1 = f->r[1];
    if (m->seabed.present && r[zc] < p->zb) {
        double contact;
        q[zc] += mf_seabed_reaction(p, r[zc], &contact);
    }
    const mf_segprops *sp = &m->prop[seg];
    if (p->drag && sp->diameter > 0.0) {
        const mf_current *cur = &m->env.current;
        double u[3], du[3], fd[3] = {0, 0, 0}, df_drp[3][3], df_dz[3];
        mf_drag_coeffs dc = {m->env.water_density, sp->diameter, sp->cd_normal, sp->cd_axial};
        mf_current_at(cur->n, cur->z, (const double(*)[3])cur->velocity, cur->uniform,
                      r[zc] + p->origin[zc], u, du);
        mf_drag_at(d, p->axis, u, du, r1, &dc, fd, df_drp, df_dz);
        for (int c = 0; c < d; c++)
            q[c] += lf * fd[c];
    }
}

void mf_field_load(const mf_problem *p, double s, int seg, double lf, const mf_field *f,
                   double q[3])
{
    double dead[3];
    mf_dist_load_at(p->m, s, dead);
    for (int c = 0; c < 3; c++)
        q[c] = c < p->d ? lf * dead[p->axis[c]] : 0.0;
    if (f) shape_load(p, seg, lf, f, q);
}

void mf_field_load_at_qpoint(const mf_problem *p, int iq, const double *U, double lf,
                             double q[3])
{
    const double *ql = p->qload ? p->qload[iq] : p->qconst;
    for (int c = 0; c < 3; c++)
        q[c] = c < p->d ? lf * ql[c] : 0.0;
    if (!mf_field_load_needs_shape(p)) return;
    mf_field f;
    mf_field_at_qpoint(p, iq, U, &f);
    shape_load(p, p->table.q[iq].seg, lf, &f, q);
}
