/* The seabed (seabed.h): the penalty k max(0, z_b - z) with its kink rounded (docs/formulation.md
 * §2.1), Coulomb friction regularized against the slip since the last converged step, and
 * touchdown detection on a computed line. */
#include "physics/seabed.h"
#include "physics/loads.h"
#include "physics/fields.h"
#include "basis/pim.h"

#include <math.h>
#include <stdlib.h>

double mf_seabed_reaction(const mf_problem *p, double z, double *contact)
{
    /* Penalty k * pen, its kink rounded over the band delta (C1): k pen^2 / (2 delta) below it,
     * k (pen - delta/2) beyond, so that Newton sees a continuous stiffness as points touch down
     * or lift off. */
    double pen = p->zb - z, delta = p->seabed_band, k = p->seabed_k;
    if (!p->m->seabed.present || !(pen > 0)) {
        *contact = 0.0;
        return 0.0;
    }
    if (pen < delta) {
        *contact = k * pen / delta;
        return k * pen * pen / (2 * delta);
    }
    *contact = k;
    return k * (pen - 0.5 * delta);
}

/* The bed length beneath a point load, relative to the local node spacing (seabed.h). */
#define POINT_BED 0.25

double mf_seabed_point_length(const mf_problem *p, double s)
{
    return POINT_BED * mf_basis_spacing(p->basis, s);
}

double mf_seabed_point_reaction(const mf_problem *p, int i, const double *U, const double *lo,
                                double *contact)
{
    int zc = p->d - 1;
    const mf_eval *e = &p->point_eval[i];
    *contact = 0.0;
    if (!p->m->seabed.present || i >= p->m->npoint || !(p->point_force[i][zc] < 0.0)) return 0.0;
    double z = 0.0;
    for (int j = 0; j < e->ntrial; j++) {
        int dof = p->lay.vec_dof[e->trial_slot[j]] + zc;
        z += e->trial[j][0] * (lo ? U[dof] + lo[dof] : U[dof]);
    }
    double len = p->point_bed[i], k;
    double normal = mf_seabed_reaction(p, z, &k);
    *contact = len * k;
    return len * normal;
}

int mf_seabed_friction(const mf_problem *p, int iq, const double r[3], double normal,
                       double contact, double q[3], double dfric[3][3])
{
    if (!p->friction_ref || !(p->friction > 0.0)) return 0;
    /* f = -mu N u / sqrt(|u|^2 + eps^2), u the horizontal slip (docs: the seabed model). */
    int zc = p->d - 1;
    const double *r0 = p->friction_ref[iq];
    double u[3] = {0, 0, 0}, uu = p->slip_eps * p->slip_eps;
    for (int c = 0; c < zc; c++) {
        u[c] = r[c] - r0[c];
        uu += u[c] * u[c];
    }
    double sl = sqrt(uu), muN = p->friction * normal;
    for (int c = 0; c < zc; c++) {
        q[c] -= muN * u[c] / sl;
        for (int a = 0; a < zc; a++)
            dfric[c][a] = -muN * ((c == a ? 1.0 : 0.0) / sl - u[c] * u[a] / (sl * uu));
        dfric[c][zc] = p->friction * contact * u[c] / sl; /* dN/dz = -contact */
    }
    return 1;
}

void mf_problem_seabed_stiffness(mf_problem *p, double k)
{
    const mf_model *m = p->m;
    /* The kink rounded over a tenth of the static penetration of the line's weight, w / k (a
     * wider band, w/k or 3 w/k, made stiff seabeds converge worse, not better). */
    double w = fabs(mf_line_weight(m));
    p->seabed_k = k;
    p->seabed_band = w > 0 ? 0.1 * w / k : 1e-9 * p->L;
}

int mf_problem_friction_reference(mf_problem *p, const double *U)
{
    const mf_table *t = &p->table;
    if (!p->friction_ref) p->friction_ref = malloc(sizeof(double[3]) * (size_t)(t->nq ? t->nq : 1));
    if (!p->friction_ref) return MF_ENOMEM;
    for (int iq = 0; iq < t->nq; iq++) {
        mf_field f;
        mf_field_at_qpoint(p, iq, U, &f);
        for (int c = 0; c < 3; c++)
            p->friction_ref[iq][c] = f.r[0][c];
    }
    return MF_OK;
}

double mf_seabed_resting_penetration(const mf_model *m)
{
    double w = fabs(mf_line_weight(m));
    return m->seabed.present && m->seabed.stiffness > 0 ? w / m->seabed.stiffness : 0.0;
}

mf_touchdown_rule mf_touchdown_rule_of(const mf_model *m, double lf, const double *tension,
                                       const double *node_s, int nnode)
{
    double f = lf > 0.0 && lf < 1.0 ? lf : 1.0;
    mf_touchdown_rule rule = {m->seabed.z, f * mf_seabed_resting_penetration(m), 0.0, NULL,
                              tension, f * fabs(mf_line_weight(m)), m, node_s, nnode};
    return rule;
}

/* The node spacing at s that the rule counts (mf_touchdown_rule), else fallback. */
static double rule_spacing(const mf_touchdown_rule *rule, double s, double fallback)
{
    if (rule->node_s && rule->nnode > 1) {
        int I = mf_interval(rule->nnode, rule->node_s, s);
        return rule->node_s[I + 1] - rule->node_s[I];
    }
    return rule->nodes ? mf_basis_spacing(rule->nodes, s) : fallback;
}

/* The least rise above the seabed that the interpolant resolves at point i, w h^2 / (8 T)
 * (mf_touchdown_rule); 0 without the tension and weight. */
static double resolved_rise(const mf_touchdown_rule *rule, const double *s, int i)
{
    if (!rule->tension || !(rule->weight > 0.0) || !(rule->tension[i] > 0.0)) return 0.0;
    double h = rule_spacing(rule, s[i], rule->gap);
    return rule->weight * h * h / (8.0 * rule->tension[i]);
}

/* Whether the line may lift off the flat seabed over [a, b]. A sinking cable there (EI = 0,
 * weight > 0, tension T > 0) with no force that pulls it up has (T z')' = w > 0 off the bed:
 * T z' only grows, so z has no maximum inside a free stretch, and a stretch that leaves the
 * bed cannot come back down to it. What can lift it: an attachment or an upward point load in
 * the stretch, a buoyant or a stiff segment, a current, a distributed rod.load. */
static int can_lift(const mf_model *m, double a, double b)
{
    const mf_current *c = &m->env.current;
    if (c->n > 0 || c->uniform[0] != 0 || c->uniform[1] != 0 || c->uniform[2] != 0) return 1;
    const mf_dist_load *q = &m->rod.load;
    if (q->n > 0 || q->uniform[0] != 0 || q->uniform[1] != 0 || q->uniform[2] != 0) return 1;
    for (int k = 0; k < m->nprop; k++)
        if (m->prop[k].s1 > a && m->prop[k].s0 < b &&
            (m->prop[k].EI != 0.0 || !(m->prop[k].weight > 0.0)))
            return 1;
    for (int i = 0; i < m->nattach; i++)
        if (m->attach[i].s >= a && m->attach[i].s <= b) return 1;
    for (int j = 0; j < m->npoint; j++)
        if (m->point[j].s >= a && m->point[j].s <= b && m->point[j].force[2] > 0.0) return 1;
    return 0;
}

int mf_seabed_touchdowns(const mf_touchdown_rule *rule, int n, const double *s, const double *z,
                         double *td, int max)
{
    /* In contact within one resting penetration (w/k) above the seabed's level, and with the
     * tension given, within the rise the interpolant resolves: where the line leaves that band
     * it has risen by it along the cable's parabola, of curvature w / T at the touchdown, so
     * the touchdown is sqrt(2 T rise / w) before. Contact stretches separated by less than the
     * gap of arc length are one. */
    double level = rule->level + (rule->resting > 0 ? rule->resting : 0.0);
    double cross[256];
    int nc = 0, into[256];
    for (int i = 0; i + 1 < n && nc < 256; i++) {
        double ra = resolved_rise(rule, s, i), rb = resolved_rise(rule, s, i + 1);
        double a = z[i] - level - ra, b = z[i + 1] - level - rb;
        if ((a < 0) != (b < 0)) {
            double t = a / (a - b), c = s[i] + t * (s[i + 1] - s[i]), back = 0.0;
            double rise = ra + t * (rb - ra);
            if (rise > 0.0) {
                double T = rule->tension[i] + t * (rule->tension[i + 1] - rule->tension[i]);
                back = sqrt(2.0 * T * rise / rule->weight);
            }
            /* Leaving contact (a < 0) the touchdown is behind, entering it ahead. */
            c += a < 0 ? -back : back;
            into[nc] = a >= 0;
            cross[nc++] = fmin(fmax(c, s[0]), s[n - 1]);
        }
    }
    /* cross[] alternates between leaving and entering contact; drop short gaps. */
    int count = 0;
    for (int k = 0; k < nc; k++) {
        double gap = rule_spacing(rule, cross[k], rule->gap);
        if (!into[k] && k + 1 < nc &&
            (cross[k + 1] - cross[k] < gap ||
             (rule->model && !can_lift(rule->model, cross[k], cross[k + 1])))) {
            k++; /* a short or an impossible lift-off and its touchdown: skip both */
            continue;
        }
        if (count < max) td[count++] = cross[k];
    }
    return count;
}
