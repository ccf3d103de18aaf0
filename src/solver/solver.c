/* The solver object (solver.h): a discretized copy of the model, its state, its Newton
 * workspace and its record; allocated once, reset for another solve of the same model without
 * allocating (mf_solver_reset). The run itself is stages.c's, a step path.c's. */
#include "solver/arclength.h"
#include "solver/initial.h"
#include "solver/newton.h"
#include "solver/record.h"
#include "physics/loads.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* OpenBLAS's threads cost more than they bring on the small dense and banded systems here. */
void openblas_set_num_threads(int num_threads);

/* The spans between consecutive points held in x, y and z (the ends with a position, the
 * attachments), in order of s: from h = {0}, each call gives the next one's ends s0 < s1 and the
 * distance d between its held points, and returns 0 after the last. */
typedef struct {
    int k, have;
    double s0, s1, d, p[3];
} held_span;

static int next_held_span(const mf_model *m, held_span *h)
{
    while (h->k < 2 + m->nattach) {
        int k = h->k++;
        const mf_end *e = k == 0 ? &m->start : &m->end;
        int attach = k > 0 && k <= m->nattach;
        unsigned fixed = attach ? m->attach[k - 1].fixed : e->has_position ? e->fixed : 0;
        const double *p = attach ? m->attach[k - 1].position : e->position;
        if ((fixed & 7u) != 7u) continue;
        int have = h->have;
        h->d = sqrt((p[0] - h->p[0]) * (p[0] - h->p[0]) + (p[1] - h->p[1]) * (p[1] - h->p[1]) +
                    (p[2] - h->p[2]) * (p[2] - h->p[2]));
        h->s0 = h->s1;
        h->s1 = attach ? m->attach[k - 1].s : k == 0 ? 0.0 : m->rod.length;
        memcpy(h->p, p, sizeof h->p);
        h->have = 1;
        if (have) return 1;
    }
    return 0;
}

/* Models without an equilibrium, refused before solving: a direction in which nothing holds the
 * rod (a free rigid translation), and an inextensible rod between held points farther apart
 * than its length between them. */
static int check_solvable(const mf_model *m, mf_error *err)
{
    int planar = mf_model_is_planar(m);
    unsigned held = m->start.fixed | m->end.fixed;
    for (int a = 0; a < m->nattach; a++)
        held |= m->attach[a].fixed;
    static const unsigned bit[3] = {MF_FIX_X, MF_FIX_Y, MF_FIX_Z};
    static const char axis[3] = {'x', 'y', 'z'};
    for (int c = 0; c < 3; c++) {
        if (planar && c == 1) continue;
        if (!(held & bit[c]))
            return mf_error_set(err, MF_EINPUT,
                                "nothing holds the rod along %c: it would move freely (hold a "
                                "translation of an end or an attachment: ends.*.fixed)",
                                axis[c]);
    }
    int inextensible = 1;
    for (int k = 0; k < m->nprop; k++)
        inextensible &= isinf(m->prop[k].EA);
    if (inextensible) {
        held_span h = {0};
        while (next_held_span(m, &h))
            if (h.d > (h.s1 - h.s0) * (1 + 1e-12))
                return mf_error_set(err, MF_EINPUT,
                                    "the points held at s = %g and s = %g are %g apart, farther "
                                    "than the inextensible rod's %g between them",
                                    h.s0, h.s1, h.d, h.s1 - h.s0);
    }
    return MF_OK;
}

/* Whether the problem loads [a, b] at all: a distributed load at one of its quadrature points,
 * a point load in it, drag anywhere. */
static int span_loaded(const mf_problem *p, double a, double b)
{
    const mf_model *m = p->m;
    if (p->drag) return 1;
    for (int q = 0; q < p->table.nq; q++) {
        const double *v = p->qload ? p->qload[q] : p->qconst;
        if (p->table.q[q].s >= a && p->table.q[q].s <= b && (v[0] != 0 || v[1] != 0 || v[2] != 0))
            return 1;
    }
    for (int i = 0; i < m->npoint; i++) {
        const double *f = m->point[i].force;
        if (m->point[i].s >= a && m->point[i].s <= b && (f[0] != 0 || f[1] != 0 || f[2] != 0))
            return 1;
    }
    return 0;
}

int mf_solver_slack(const mf_solver *s, char *why, size_t len)
{
    const mf_model *m = s->m;
    held_span h = {0};
    while (next_held_span(m, &h)) {
        int bending = 0;
        for (int g = 0; g < m->nprop; g++)
            bending |= m->prop[g].EI > 0 && m->prop[g].s0 < h.s1 && m->prop[g].s1 > h.s0;
        if (h.d < h.s1 - h.s0 && !bending && !span_loaded(&s->p, h.s0, h.s1)) {
            snprintf(why, len,
                     "the line is slack between s = %g and s = %g (%g of line between held points "
                     "%g apart) and carries no load that would give it a shape: without bending "
                     "stiffness every slack shape of it is an equilibrium, and none is the one "
                     "it takes (give it its weight, a load, or EI > 0)",
                     h.s0, h.s1, h.s1 - h.s0, h.d);
            return 1;
        }
    }
    /* A tail beyond the last held point (or before the first) ending at an end held in fewer
     * than three directions: pulled by nothing along its free directions, a weightless cable
     * there takes any shape, as slack as the held span above. */
    double first = HUGE_VAL, last = -HUGE_VAL;
    for (int k = 0; k < 2 + m->nattach; k++) {
        int attach = k > 0 && k <= m->nattach;
        const mf_end *e = k == 0 ? &m->start : &m->end;
        unsigned fixed = attach ? m->attach[k - 1].fixed : e->has_position ? e->fixed : 0;
        double at = attach ? m->attach[k - 1].s : k == 0 ? 0.0 : m->rod.length;
        if ((fixed & 7u) == 7u) {
            first = fmin(first, at);
            last = fmax(last, at);
        }
    }
    for (int k = 0; k < 2 && last >= first; k++) {
        const mf_end *e = k == 0 ? &m->start : &m->end;
        double a = k == 0 ? 0.0 : last, b = k == 0 ? first : m->rod.length;
        unsigned fixed = e->has_position ? e->fixed : 0;
        if (!(b > a) || (fixed & 7u) == 7u) continue;
        int pulled = 0, bending = 0;
        static const unsigned bit[3] = {MF_FIX_X, MF_FIX_Y, MF_FIX_Z};
        for (int c = 0; c < 3; c++)
            pulled |= !(fixed & bit[c]) && e->force[c] != 0.0;
        for (int g = 0; g < m->nprop; g++)
            bending |= m->prop[g].EI > 0 && m->prop[g].s0 < b && m->prop[g].s1 > a;
        if (!pulled && !bending && !span_loaded(&s->p, a, b)) {
            snprintf(why, len,
                     "the line is slack between s = %g and s = %g: the rod's %s is free along "
                     "a direction no end force pulls it in, and the part carries no load "
                     "that would give it a shape: without bending stiffness every shape of it "
                     "is an equilibrium, and none is the one it takes (give it its weight, a "
                     "load, an end force, or EI > 0)",
                     a, b, k == 0 ? "start" : "end");
            return 1;
        }
    }
    return 0;
}

void mf_solver_fail_at(mf_solver *s, int stage, int step, double lf, const char *kind)
{
    s->failure.stage = stage;
    s->failure.step = step;
    s->failure.load_factor = lf;
    if (kind) s->failure.kind = kind;
}

void mf_solver_follow_seabed(mf_solver *s, double zb_before)
{
    const mf_problem *p = &s->p;
    double dz = p->zb - zb_before, k = p->seabed_k, w = fabs(mf_line_weight(s->m));
    /* Not under friction: its answer depends on the path of sub-steps, which a start of
     * another shape changes (soak 20261214 #12: its reactions by 8e-4, as yet unexplained). */
    if (!s->m->seabed.present || p->friction > 0.0 || !(dz != 0.0) || !isfinite(dz)) return;
    /* Resting: below the old bed, or above it by less than the static penetration (a point at
     * the touchdown, which the bed's move would otherwise leave on the wrong side of it). */
    double margin = k > 0.0 && w > 0.0 ? w / k : p->seabed_band;
    int zc = p->d - 1;
    for (int j = 0; j < p->basis->nnodes; j++) {
        double *z = &s->U[p->lay.vec_dof[2 * j] + zc];
        if (*z < zb_before + margin) *z += dz;
    }
}

mf_solver *mf_solver_alloc(const mf_model *m, mf_error *err)
{
    if (check_solvable(m, err) != MF_OK) return NULL;
    openblas_set_num_threads(1);
    mf_solver *s = calloc(1, sizeof *s);
    if (!s) {
        mf_error_set(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    s->min_increment = 1.0 / 1024.0;
    s->converged = 1;
    s->base = s->m = mf_model_copy(m);
    if (!s->m) {
        free(s);
        mf_error_set(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    int rc = mf_problem_init(&s->p, s->m, err);
    if (rc == MF_OK) {
        size_t bytes = sizeof(double) * (size_t)s->p.lay.ndof;
        s->nw = mf_newton_alloc(&s->p);
        s->U = malloc(bytes);
        s->U0 = malloc(bytes);
        if (!s->nw || !s->U || !s->U0) rc = MF_ENOMEM;
    }
    if (rc == MF_OK) rc = mf_initial_state(&s->p, s->m, 1.0 / s->m->analysis.steps, s->U, err);
    if (rc != MF_OK) {
        if (rc == MF_ENOMEM) mf_error_set(err, MF_ENOMEM, "out of memory");
        mf_solver_free(s);
        return NULL;
    }
    memcpy(s->U0, s->U, sizeof(double) * (size_t)s->p.lay.ndof);
    memcpy(s->end0, s->p.end, sizeof s->end0);
    s->reusable = 1;
    return s;
}

int mf_solver_warm_start(mf_solver *s, const mf_solver *prev, mf_error *err)
{
    if (s->cursor.started || s->nstep > 0)
        return mf_error_set(err, MF_EINPUT, "a warm start must come before the first step");
    int k = prev->nstep - 1;
    while (k >= 0 && prev->steps[k].stage != 0)
        k--;
    if (k < 0 || !prev->steps[k].U)
        return mf_error_set(err, MF_EINPUT, "the previous solve has no converged static step");
    int same = prev->p.d == s->p.d && prev->p.lay.ndof == s->p.lay.ndof &&
               prev->steps[k].nU >= s->p.lay.ndof && prev->p.basis->nnodes == s->p.basis->nnodes;
    for (int j = 0; same && j < s->p.basis->nnodes; j++)
        same = prev->p.basis->node_s[j] == s->p.basis->node_s[j];
    if (!same)
        return mf_error_set(err, MF_EINPUT,
                            "the previous solve has other nodes or unknowns (%d nodes, %d "
                            "unknowns, %dD; this one %d, %d, %dD): a warm start needs the same "
                            "discretization",
                            prev->p.basis->nnodes, prev->p.lay.ndof, prev->p.d,
                            s->p.basis->nnodes, s->p.lay.ndof, s->p.d);
    if (s->m->seabed.present && s->m->seabed.friction > 0)
        return mf_error_set(err, MF_EINPUT,
                            "seabed friction depends on the path: a warm start would change the "
                            "answer (solve this case cold)");
    memcpy(s->U, prev->steps[k].U, sizeof(double) * (size_t)s->p.lay.ndof);
    /* The two solves' positions are relative to their own origins. */
    for (int j = 0; j < s->p.basis->nnodes; j++)
        for (int c = 0; c < s->p.d; c++)
            s->U[s->p.lay.vec_dof[2 * j] + c] += prev->p.origin[c] - s->p.origin[c];
    s->warm = 1;
    return MF_OK;
}

int mf_solver_reset(mf_solver *s)
{
    if (!s->reusable || s->m != s->base) return MF_RETRY;
    mf_record_clear(s);
    /* What the static steps changed: the held components' targets, the seabed stiffness of a
     * continuation (restored by it, and here again). */
    memcpy(s->p.end, s->end0, sizeof s->end0);
    if (s->m->seabed.present) mf_problem_seabed_stiffness(&s->p, s->m->seabed.stiffness);
    memcpy(s->U, s->U0, sizeof(double) * (size_t)s->p.lay.ndof);
    s->warm = 0;
    s->converged = 1;
    memset(&s->failure, 0, sizeof s->failure);
    s->progress = NULL;
    s->progress_ctx = NULL;
    s->min_increment = 1.0 / 1024.0;
    s->total_iterations = 0;
    s->newton_seconds = 0.0;
    memset(&s->seabed_pattern, 0, sizeof s->seabed_pattern); /* the predictor's last profile */
    double *v0 = s->cursor.v0;
    mf_arc_free(s->cursor.arc);
    memset(&s->cursor, 0, sizeof s->cursor);
    s->cursor.v0 = v0;
    return MF_OK;
}

void mf_solver_free(mf_solver *s)
{
    if (!s) return;
    mf_record_free(s);
    mf_problem_free(&s->p);
    free(s->cursor.v0);
    mf_arc_free(s->cursor.arc);
    free(s->U);
    free(s->U0);
    mf_newton_free(s->nw);
    if (s->m != s->base) mf_model_free(s->m);
    mf_model_free(s->base);
    free(s);
}
