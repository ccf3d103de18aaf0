/* Building the discretized problem (problem.h): component space, node set, basis table, loads at
 * the quadrature points, point-load test functions, end conditions and the tangent's band. */
#include "physics/problem.h"
#include "physics/drag.h"
#include "physics/loads.h"
#include "physics/seabed.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "basis/pim.h"

static int vec_has_y(const double v[3])
{
    return v[1] != 0.0;
}

int mf_model_is_planar(const mf_model *m)
{
    const mf_end *ends[2] = {&m->start, &m->end};
    if (m->force_3d) return 0; /* a line of a system: its ends move out of any plane */
    for (int e = 0; e < 2; e++) {
        if (ends[e]->has_position && vec_has_y(ends[e]->position)) return 0;
        if (ends[e]->has_tangent && vec_has_y(ends[e]->tangent)) return 0;
        if (vec_has_y(ends[e]->force)) return 0;
    }
    if (vec_has_y(m->rod.load.uniform)) return 0;
    if (vec_has_y(m->env.current.uniform)) return 0;
    for (int i = 0; i < m->env.current.n; i++)
        if (vec_has_y(m->env.current.velocity[i])) return 0;
    for (int i = 0; i < m->rod.load.n; i++)
        if (vec_has_y(m->rod.load.value[i])) return 0;
    for (int i = 0; i < m->npoint; i++)
        if (vec_has_y(m->point[i].force)) return 0;
    for (int a = 0; a < m->nattach; a++)
        if (vec_has_y(m->attach[a].position)) return 0;
    /* A stage that moves a vector out of the x-z plane makes the whole analysis 3D. */
    for (int g = 0; g < m->nstage; g++)
        for (int k = 0; k < m->stage[g].nset; k++)
            if (m->stage[g].set[k].n == 3 && vec_has_y(m->stage[g].set[k].target)) return 0;
    return 1;
}

/* The fewest node intervals a segment may have: its supports need as many nodes as the
 * polynomial terms ask for (lrpim, rpim), an element needs one (fem). */
static int segment_min_intervals(const mf_model *m)
{
    return mf_model_min_intervals(m);
}

/* Whether s is a joint of two segments. */
static int is_joint(const mf_model *m, double s)
{
    for (int k = 1; k < m->nprop; k++)
        if (m->prop[k].s0 == s) return 1;
    return 0;
}

/* Even nodes on a segmented line: the intervals shared in proportion to the segments' lengths
 * (largest remainders), each segment at least its fewest, every joint a node. */
static double *segment_nodes(const mf_model *m, int *count)
{
    int nseg = m->nprop, total = m->disc.nodes - 1, least = segment_min_intervals(m), sum = 0;
    int per[MF_MAX_SEGMENTS];
    double rest[MF_MAX_SEGMENTS];
    for (int k = 0; k < nseg; k++) {
        double ideal = total * (m->prop[k].s1 - m->prop[k].s0) / m->rod.length;
        per[k] = (int)floor(ideal);
        if (per[k] < least) per[k] = least;
        rest[k] = ideal - per[k];
        sum += per[k];
    }
    while (sum < total) {
        int best = 0;
        for (int k = 1; k < nseg; k++)
            if (rest[k] > rest[best]) best = k;
        per[best]++;
        rest[best] -= 1.0;
        sum++;
    }
    double *s = malloc(sizeof(double) * (size_t)(sum + 1));
    if (!s) return NULL;
    int j = 0;
    for (int k = 0; k < nseg; k++) {
        double a = m->prop[k].s0, b = k + 1 < nseg ? m->prop[k + 1].s0 : m->rod.length;
        for (int i = 0; i < per[k]; i++)
            s[j++] = i == 0 ? a : a + (b - a) * (double)i / (double)per[k];
    }
    s[j++] = m->rod.length;
    *count = j;
    return s;
}

double *mf_model_nodes(const mf_model *m, int *count)
{
    int n = m->disc.nodes;
    double *s;
    if (m->disc.nrefine > 0 && !m->disc.positions) {
        /* graded by hand: the joints, attachments and point loads are nodes already */
        s = mf_model_refined_nodes(m, segment_min_intervals(m), 0, count);
        return s;
    }
    if (m->disc.positions) {
        s = malloc(sizeof(double) * (size_t)n);
        if (!s) return NULL;
        memcpy(s, m->disc.positions, sizeof(double) * (size_t)n);
    } else if (m->nprop > 1) {
        s = segment_nodes(m, &n);
        if (!s) return NULL;
    } else {
        s = malloc(sizeof(double) * (size_t)n);
        if (!s) return NULL;
        for (int i = 0; i < n; i++)
            s[i] = m->rod.length * (double)i / (double)(n - 1);
        s[n - 1] = m->rod.length;
    }
    /* Each attachment moves the interior node nearest to it onto its s (never a joint's). */
    for (int a = 0; a < m->nattach && n >= 3; a++) {
        int j = mf_interval(n, s, m->attach[a].s);
        if (s[j + 1] - m->attach[a].s < m->attach[a].s - s[j]) j++;
        if (is_joint(m, s[j]) && s[j] != m->attach[a].s) j += s[j] < m->attach[a].s ? 1 : -1;
        if (j == 0) j = 1;
        if (j == n - 1) j = n - 2;
        if (!is_joint(m, s[j])) s[j] = m->attach[a].s;
    }
    *count = n;
    return s;
}

/* The node that carries an attachment at sa (placed there by mf_model_nodes), or -1. */
static int attachment_node(const mf_basis *b, double sa)
{
    for (int j = 1; j + 1 < b->nnodes; j++)
        if (b->node_s[j] == sa) return j;
    return -1;
}

/* Model vector -> component space. */
static void to_comp(const mf_problem *p, const double v[3], double out[3])
{
    for (int c = 0; c < 3; c++)
        out[c] = c < p->d ? v[p->axis[c]] : 0.0;
}

/* Orthonormal normals to a unit vector t in d dimensions. */
static void normals(int d, const double t[3], double n[2][3])
{
    if (d == 2) {
        n[0][0] = -t[1];
        n[0][1] = t[0];
        n[0][2] = 0.0;
        return;
    }
    /* Pick the axis least aligned with t, Gram-Schmidt, then the cross product. */
    int k = 0;
    for (int a = 1; a < 3; a++)
        if (fabs(t[a]) < fabs(t[k])) k = a;
    double e[3] = {0, 0, 0};
    e[k] = 1.0;
    double dot = t[k];
    double len = 0.0;
    for (int a = 0; a < 3; a++) {
        n[0][a] = e[a] - dot * t[a];
        len += n[0][a] * n[0][a];
    }
    len = sqrt(len);
    for (int a = 0; a < 3; a++)
        n[0][a] /= len;
    n[1][0] = t[1] * n[0][2] - t[2] * n[0][1];
    n[1][1] = t[2] * n[0][0] - t[0] * n[0][2];
    n[1][2] = t[0] * n[0][1] - t[1] * n[0][0];
}

static void build_end(mf_problem *p, const mf_end *e, int node, int index)
{
    mf_end_bc *b = &p->end[index];
    memset(b, 0, sizeof *b);
    b->node = node;
    for (int c = 0; c < p->d; c++) {
        unsigned bit = p->axis[c] == 0 ? MF_FIX_X : p->axis[c] == 1 ? MF_FIX_Y : MF_FIX_Z;
        if (e->fixed & bit) b->fixed |= 1u << c;
    }
    if (e->has_position) {
        to_comp(p, e->position, b->target);
        for (int c = 0; c < p->d; c++)
            b->target[c] -= p->origin[c];
    }
    to_comp(p, e->force, b->force);
    if (e->has_tangent) {
        b->clamp = 1;
        to_comp(p, e->tangent, b->t);
        double len = 0.0;
        for (int c = 0; c < p->d; c++)
            len += b->t[c] * b->t[c];
        len = sqrt(len);
        for (int c = 0; c < p->d; c++)
            b->t[c] /= len;
        normals(p->d, b->t, b->n);
    }
}

/* The tension the held points impose on an extensible line pulled taut between them: over each
 * span between two supports held in every direction, EA times the stretch of its chord beyond
 * its length (its compliance the integral of ds/EA over the segments), the largest of them; 0
 * when no span is stretched. A taut line's rows carry forces of that size whatever its weight
 * (issue 11: T/(wL) = 1e7 stalled at a residual of 2e-6 of wL, the rounding of 1e9 N). */
static double held_tension(const mf_problem *p)
{
    int order[MF_MAX_SUPPORTS], n = 0;
    unsigned all = (1u << p->d) - 1u;
    const double *sn = p->basis->node_s;
    for (int e = 0; e < p->nsupport; e++) {
        if ((p->end[e].fixed & all) != all) continue;
        int k = n++;
        while (k > 0 && sn[p->end[order[k - 1]].node] > sn[p->end[e].node]) {
            order[k] = order[k - 1];
            k--;
        }
        order[k] = e;
    }
    double T = 0.0;
    for (int i = 1; i < n; i++) {
        const mf_end_bc *a = &p->end[order[i - 1]], *b = &p->end[order[i]];
        double s0 = sn[a->node], s1 = sn[b->node], chord = 0.0, compliance = 0.0;
        for (int c = 0; c < p->d; c++)
            chord += (b->target[c] - a->target[c]) * (b->target[c] - a->target[c]);
        chord = sqrt(chord);
        for (int k = 0; k < p->m->nprop; k++) {
            const mf_segprops *g = &p->m->prop[k];
            double lo = fmax(g->s0, s0), hi = fmin(g->s1, s1);
            if (hi > lo && isfinite(g->EA) && g->EA > 0.0) compliance += (hi - lo) / g->EA;
        }
        if (compliance > 0.0 && chord > s1 - s0) T = fmax(T, (chord - (s1 - s0)) / compliance);
    }
    return T;
}

static void band_of(mf_problem *p)
{
    const mf_table *t = &p->table;
    int d = p->d, kl = 0, ku = 0;
    for (int q = 0; q < t->nq; q++) {
        const mf_qpoint *qp = &t->q[q];
        int rmin = 1 << 30, rmax = -1, cmin = 1 << 30, cmax = -1;
        for (int e = 0; e < qp->ntest; e++) {
            int r = p->lay.vec_dof[t->test_slot[qp->test + e]];
            if (r < rmin) rmin = r;
            if (r + d - 1 > rmax) rmax = r + d - 1;
        }
        for (int e = 0; e < qp->ncon; e++) {
            int r = p->lay.scal_dof[t->con_slot[qp->con + e]];
            if (r < rmin) rmin = r;
            if (r > rmax) rmax = r;
        }
        for (int j = 0; j < qp->ntrial; j++) {
            int c = p->lay.vec_dof[t->trial_slot[qp->trial + j]];
            if (c < cmin) cmin = c;
            if (c + d - 1 > cmax) cmax = c + d - 1;
        }
        for (int j = 0; j < qp->nlam; j++) {
            int c = p->lay.scal_dof[t->lam_slot[qp->lam + j]];
            if (c < cmin) cmin = c;
            if (c > cmax) cmax = c;
        }
        if (rmax < 0 || cmax < 0) continue;
        if (rmax - cmin > kl) kl = rmax - cmin;
        if (cmax - rmin > ku) ku = cmax - rmin;
    }
    /* A clamp combines the d slope rows of its node into one: allow for it. */
    int margin = p->m->start.has_tangent || p->m->end.has_tangent ? d : 0;
    p->kl = kl + margin;
    p->ku = ku + margin;
}

int mf_problem_refresh(mf_problem *p, mf_error *err)
{
    const mf_model *m = p->m;
    int rc;
    /* The stiffest segment's EI and EA: the scales of the residual and the stability check. */
    p->EI = 0.0;
    p->EA = 0.0;
    for (int k = 0; k < m->nprop; k++) {
        p->EI = fmax(p->EI, m->prop[k].EI);
        p->EA = fmax(p->EA, m->prop[k].EA);
    }
    p->law = m->rod.law;
    double total[3] = {0, 0, 0};
    if (m->rod.load.n > 0 || m->nprop > 1) {
        if (!p->qload)
            p->qload = malloc(sizeof(double[3]) * (size_t)(p->table.nq > 0 ? p->table.nq : 1));
        if (!p->qload) return mf_error_set(err, MF_ENOMEM, "out of memory");
        for (int q = 0; q < p->table.nq; q++) {
            double v[3];
            mf_dist_load_at(m, p->table.q[q].s, v);
            to_comp(p, v, p->qload[q]);
            for (int a = 0; a < 3; a++)
                total[a] += fabs(v[a]) * p->table.q[q].w;
        }
    } else {
        double v[3];
        free(p->qload);
        p->qload = NULL;
        mf_dist_load_at(m, 0.0, v);
        to_comp(p, v, p->qconst);
        for (int a = 0; a < 3; a++)
            total[a] += fabs(v[a]) * p->L;
    }
    build_end(p, &m->start, 0, 0);
    build_end(p, &m->end, p->basis->nnodes - 1, 1);
    p->nsupport = 2;
    for (int a = 0; a < m->nattach; a++) {
        int j = attachment_node(p->basis, m->attach[a].s);
        for (int b = 0; b < a && j >= 0; b++)
            if (p->end[2 + b].node == j) j = -1;
        if (j < 0)
            return mf_error_set(err, MF_EINPUT,
                                "attachments.%d.s = %g has no node of its own: attachments must "
                                "be at least a nodal spacing apart and from the ends (raise "
                                "discretization.nodes)",
                                a, m->attach[a].s);
        mf_end held = {.has_position = 1, .fixed = m->attach[a].fixed};
        memcpy(held.position, m->attach[a].position, sizeof held.position);
        build_end(p, &held, j, 2 + a);
        p->nsupport++;
    }
    /* Point loads, then the two end forces, all as -f·v(s_p) on the equations. */
    for (int i = 0; i < p->npoint; i++) {
        double s, f[3];
        if (i < m->npoint) {
            s = m->point[i].s;
            memcpy(f, m->point[i].force, sizeof f);
        } else {
            const mf_end *e = i == m->npoint ? &m->start : &m->end;
            s = i == m->npoint ? 0.0 : p->L;
            memcpy(f, e->force, sizeof f);
        }
        for (int a = 0; a < 3; a++)
            total[a] += fabs(f[a]);
        to_comp(p, f, p->point_force[i]);
        /* The piece on the inner side of an end, else the point itself picks the support. */
        double ref = s;
        if (s <= 0.0) ref = 0.25 * (p->basis->node_s[1] - p->basis->node_s[0]);
        if (s >= p->L) ref = p->L - 0.25 * (p->L - p->basis->node_s[p->basis->nnodes - 2]);
        rc = p->basis->eval(p->basis, s, ref, &p->point_eval[i]);
        p->point_bed[i] = i < m->npoint ? mf_seabed_point_length(p, s) : 0.0;
        if (rc != MF_OK)
            return mf_error_set(err, MF_EINPUT, "shape functions singular at s = %g", s);
    }
    double scale = sqrt(total[0] * total[0] + total[1] * total[1] + total[2] * total[2]);
    /* Drag: the normal drag of the fastest current on every segment with a diameter, an upper
     * estimate of the load known before the shape. */
    const mf_current *cur = &m->env.current;
    double umax = sqrt(cur->uniform[0] * cur->uniform[0] + cur->uniform[1] * cur->uniform[1] +
                       cur->uniform[2] * cur->uniform[2]);
    for (int i = 0; i < cur->n; i++)
        umax = fmax(umax, sqrt(cur->velocity[i][0] * cur->velocity[i][0] +
                               cur->velocity[i][1] * cur->velocity[i][1] +
                               cur->velocity[i][2] * cur->velocity[i][2]));
    double drag = 0.0;
    for (int k = 0; k < m->nprop && umax > 0.0; k++) {
        const mf_segprops *g = &m->prop[k];
        mf_drag_coeffs dc = {m->env.water_density, g->diameter, g->cd_normal, g->cd_axial};
        double u[3] = {umax, 0.0, 0.0};
        if (g->diameter > 0.0) drag += mf_drag_normal_scale(u, &dc) * (g->s1 - g->s0);
    }
    p->drag = drag > 0.0;
    scale = hypot(scale, drag);
    double bend = p->EI / (p->L * p->L);
    p->load_scale = scale > bend ? scale : bend;
    p->load_scale = fmax(p->load_scale, held_tension(p));
    if (!(p->load_scale > 0.0))
        p->load_scale = isfinite(p->EA) ? p->EA : 1.0; /* displacement only */
    p->zb = m->seabed.z - p->origin[p->d - 1];
    p->friction = m->seabed.present ? m->seabed.friction : 0.0;
    p->slip_eps = 1e-4 * p->L;
    p->seabed_k = 0.0;
    p->seabed_band = 0.0;
    if (m->seabed.present) mf_problem_seabed_stiffness(p, m->seabed.stiffness);
    return MF_OK;
}

int mf_problem_init(mf_problem *p, const mf_model *m, mf_error *err)
{
    return mf_problem_init_dim(p, m, mf_model_is_planar(m) ? 2 : 3, err);
}

int mf_problem_init_dim(mf_problem *p, const mf_model *m, int d, mf_error *err)
{
    memset(p, 0, sizeof *p);
    p->m = m;
    p->d = d == 2 ? 2 : 3;
    if (p->d == 2) {
        p->axis[0] = 0;
        p->axis[1] = 2;
    } else {
        p->axis[0] = 0;
        p->axis[1] = 1;
        p->axis[2] = 2;
    }
    p->L = m->rod.length;
    /* The reference point of the positions: a held point of the model. */
    const double *at = m->start.has_position ? m->start.position
                       : m->end.has_position ? m->end.position
                       : m->nattach > 0      ? m->attach[0].position
                                             : NULL;
    double zero[3] = {0, 0, 0};
    to_comp(p, at ? at : zero, p->origin);

    int nnodes = 0;
    double *nodes = mf_model_nodes(m, &nnodes);
    if (!nodes) return mf_error_set(err, MF_ENOMEM, "out of memory");
    p->basis = mf_basis_create(m, nnodes, nodes, err);
    free(nodes);
    if (!p->basis) return err ? err->code : MF_EINPUT;
    int rc = mf_table_build(p->basis, m->rod.load.s, m->rod.load.n, &p->table, err);
    if (rc != MF_OK) {
        mf_problem_free(p);
        return rc;
    }
    if (mf_layout_build(p->basis, p->d, &p->lay) != MF_OK) {
        mf_problem_free(p);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }

    p->qload = NULL;
    p->npoint = m->npoint + 2;
    p->point_eval = malloc(sizeof(mf_eval) * (size_t)p->npoint);
    p->point_force = malloc(sizeof(double[3]) * (size_t)p->npoint);
    p->point_bed = malloc(sizeof(double) * (size_t)p->npoint);
    if (!p->point_eval || !p->point_force || !p->point_bed) {
        mf_problem_free(p);
        return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    rc = mf_problem_refresh(p, err);
    if (rc != MF_OK) {
        mf_problem_free(p);
        return rc;
    }
    band_of(p);
    return MF_OK;
}

void mf_problem_free(mf_problem *p)
{
    free(p->friction_ref);
    p->friction_ref = NULL;
    mf_basis_free(p->basis);
    mf_table_free(&p->table);
    mf_layout_free(&p->lay);
    free(p->qload);
    free(p->point_eval);
    free(p->point_force);
    free(p->point_bed);
    p->basis = NULL;
    p->qload = NULL;
    p->point_eval = NULL;
    p->point_force = NULL;
    p->point_bed = NULL;
}
