/* discretization.refine (docs/model-format.md, "Grading by hand"): the node positions of a line
 * graded geometrically from each entry's spacing at its s to the base spacing, with the ends,
 * joints, attachments, point loads and refine points as nodes. */
#include "model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double *s;
    int n, cap, max, over;
} node_list;

static int add(node_list *b, double s)
{
    if (b->max > 0 && b->n > b->max) {
        b->over = 1;
        return 0;
    }
    if (b->n == b->cap) {
        int cap = b->cap ? 2 * b->cap : 64;
        double *grown = realloc(b->s, sizeof(double) * (size_t)cap);
        if (!grown) return -1;
        b->s = grown;
        b->cap = cap;
    }
    b->s[b->n++] = s;
    return 1;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The points that must be nodes: the ends, the joints, the attachments and the point loads
 * inside the line (unsorted, possibly repeated). 1, or -1 out of memory. */
static int add_features(const mf_model *m, node_list *b)
{
    double L = m->rod.length;
    int rc = add(b, 0.0);
    if (rc > 0) rc = add(b, L);
    for (int k = 1; k < m->nprop && rc > 0; k++)
        rc = add(b, m->prop[k].s0);
    for (int a = 0; a < m->nattach && rc > 0; a++)
        if (m->attach[a].s > 0 && m->attach[a].s < L) rc = add(b, m->attach[a].s);
    for (int j = 0; j < m->npoint && rc > 0; j++)
        if (m->point[j].s > 0 && m->point[j].s < L) rc = add(b, m->point[j].s);
    return rc > 0 ? 1 : -1;
}

double *mf_model_feature_nodes(const mf_model *m, int *count)
{
    node_list b = {0};
    *count = 0;
    if (add_features(m, &b) < 0) {
        free(b.s);
        return NULL;
    }
    qsort(b.s, (size_t)b.n, sizeof(double), by_value);
    int n = 0;
    for (int i = 0; i < b.n; i++)
        if (n == 0 || b.s[i] > b.s[n - 1]) b.s[n++] = b.s[i];
    *count = n;
    return b.s;
}

/* The local spacing the entries ask for at s: each grows linearly away from its point with the
 * slope (ratio - 1), which is what intervals growing by the ratio one after the other do; capped. */
static double size_at(const double *p, const double *h, int n, double s, double cap)
{
    double v = cap;
    for (int i = 0; i < n; i++)
        v = fmin(v, h[i] + (MF_REFINE_RATIO - 1.0) * fabs(s - p[i]));
    return v;
}

/* y_k = min(ta q^k, tb q^(n-1-k), cap): intervals that grow from each end by at most q. */
static double gap_sum(int n, double ta, double tb, double cap)
{
    double sum = 0.0, q = MF_REFINE_RATIO, left = ta, right = tb * pow(q, n - 1);
    for (int k = 0; k < n; k++) {
        sum += fmin(fmin(left, right), cap);
        left *= q;
        right /= q;
    }
    return sum;
}

/* The fewest intervals y_k whose sum reaches D. */
static int gap_count(double D, double ta, double tb, double cap)
{
    double q = MF_REFINE_RATIO;
    /* a first guess: the growth from each end to the cap, then the cap's plateau */
    double ka = log(cap / ta) / log(q), kb = log(cap / tb) / log(q);
    double da = (cap - ta) / (q - 1.0), db = (cap - tb) / (q - 1.0);
    double guess = D - da - db > 0 ? ka + kb + (D - da - db) / cap : D / cap;
    int n = (int)fmax(1.0, fmin(floor(guess) - 2.0, 2.0 * (double)MF_MAX_NODES));
    /* (a rounding of the gap's length does not add an interval) */
    double want = D * (1.0 - 1e-12);
    while (gap_sum(n, ta, tb, cap) < want && n < 2 * MF_MAX_NODES)
        n++;
    while (n > 1 && gap_sum(n - 1, ta, tb, cap) >= want)
        n--;
    return n;
}

/* Fills (a, e) with n intervals y_k scaled to fit exactly: a uniform scale, so neighbouring
 * intervals within the gap still differ by the ratio at most. */
static int fill_gap(node_list *b, double a, double e, double ta, double tb, double cap, int n)
{
    double q = MF_REFINE_RATIO, x = a, left = ta, right = tb * pow(q, n - 1);
    double scale = (e - a) / gap_sum(n, ta, tb, cap);
    for (int k = 0; k + 1 < n; k++) {
        x += scale * fmin(fmin(left, right), cap);
        left *= q;
        right /= q;
        int rc = add(b, x);
        if (rc <= 0) return rc;
    }
    return 1;
}

typedef struct {
    double a, e, ta, tb, cap;
    int n;
} gap;

/* The gaps between the sorted fixed nodes with their targets at base spacing h0 and their
 * fewest intervals; the total, or -1 once it passes max (> 0). */
static long plan(const mf_model *m, const double *fixed, int nfixed, const double *p,
                 const double *h, int nr, double h0, int least, int max, gap *g, int *ngap)
{
    long total = 0;
    int k = 0;
    for (int j = 1; j < nfixed; j++) {
        double a = fixed[j - 1], e = fixed[j];
        if (!(e > a)) continue;
        /* a segment keeps the fewest intervals its supports need */
        int seg = mf_model_segment_at(m, 0.5 * (a + e));
        double cap = fmin(h0, (m->prop[seg].s1 - m->prop[seg].s0) / (least > 0 ? least : 1));
        gap *x = &g[k++];
        x->a = a;
        x->e = e;
        x->cap = cap;
        x->ta = fmin(size_at(p, h, nr, a, cap), cap);
        x->tb = fmin(size_at(p, h, nr, e, cap), cap);
        /* beyond the most nodes a model may have: not worth counting further */
        if (max > 0 && (e - a) / cap > (double)max) return -1;
        x->n = gap_count(e - a, x->ta, x->tb, cap);
        total += x->n;
        if (max > 0 && total + 1 > max) return -1;
    }
    *ngap = k;
    return total;
}

/* A stage that changes the length keeps the node count of the line as read (the solver keeps its
 * unknowns): the base spacing grows until the fewest intervals are not more than that, then the
 * gaps of the longest intervals get one more each. 0 when the count cannot be met. */
static int meet_count(const mf_model *m, const double *fixed, int nfixed, const double *p,
                      const double *h, int nr, double h0, int least, gap *g, int *ngap,
                      long target)
{
    long total = plan(m, fixed, nfixed, p, h, nr, h0, least, 0, g, ngap);
    double f = 1.0;
    for (int tries = 0; total > target && tries < 300; tries++) { /* 1.05^300: 2e6 */
        f *= 1.05;
        total = plan(m, fixed, nfixed, p, h, nr, h0 * f, least, 0, g, ngap);
    }
    if (total > target) return 0;
    for (; total < target; total++) {
        int best = 0;
        for (int k = 1; k < *ngap; k++)
            if ((g[k].e - g[k].a) / g[k].n > (g[best].e - g[best].a) / g[best].n) best = k;
        g[best].n++;
    }
    return 1;
}

double *mf_model_refined_nodes(const mf_model *m, int least, int max_nodes, int *count)
{
    const mf_discretization *d = &m->disc;
    double L = m->rod.length, h0 = L / (double)(d->nodes > 1 ? d->nodes - 1 : 1);
    int nr = d->nrefine;
    node_list fixed = {0}, out = {0};
    gap *g = NULL;
    *count = 0;
    /* before the rules have looked at them (mf_model_derive): nothing to grade */
    for (int i = 0; i < nr; i++)
        if (!isfinite(d->refine[i].s) || !(d->refine[i].spacing > 0) ||
            !(d->refine[i].spacing < INFINITY))
            return NULL;
    if (!(h0 > 0 && h0 < INFINITY)) return NULL;
    double *p = malloc(sizeof(double) * (size_t)(2 * nr + 1));
    double *h = p ? p + nr : NULL;
    if (!p) return NULL;
    int rc = 1, ngap = 0;
    /* the nodes the line must have: its ends, joints, attachments and point loads */
    if (add_features(m, &fixed) < 0) rc = -1;
    int nhard = fixed.n;
    /* each refine point, clipped to the line and moved onto such a node within half its spacing */
    for (int i = 0; i < nr && rc > 0; i++) {
        p[i] = fmin(fmax(d->refine[i].s, 0.0), L);
        h[i] = d->refine[i].spacing;
        for (int j = 0; j < nhard; j++)
            if (fabs(fixed.s[j] - p[i]) < 0.5 * h[i]) p[i] = fixed.s[j];
    }
    for (int i = 0; i < nr && rc > 0; i++)
        rc = add(&fixed, p[i]);
    /* its two neighbours at exactly its spacing, on each side where no other node of the above
     * lies within twice the spacing */
    int nbase = fixed.n;
    for (int i = 0; i < nr && rc > 0; i++) {
        for (int side = -1; side <= 1 && rc > 0; side += 2) {
            int clear = 1;
            for (int j = 0; j < nbase; j++) {
                double apart = side * (fixed.s[j] - p[i]);
                if (apart > 0 && apart < 2.0 * h[i] * (1.0 - 1e-9)) clear = 0;
            }
            double at = p[i] + side * h[i];
            if (clear && at > 0 && at < L) rc = add(&fixed, at);
        }
    }
    if (rc > 0 && !(g = malloc(sizeof *g * (size_t)fixed.n))) rc = -1;
    if (rc < 0) goto done;
    qsort(fixed.s, (size_t)fixed.n, sizeof(double), by_value);
    long total = plan(m, fixed.s, fixed.n, p, h, nr, h0, least, max_nodes, g, &ngap);
    if (total < 0) {
        out.over = 1;
        rc = 0;
        goto done;
    }
    if (d->refine_nodes > 1 && total + 1 != d->refine_nodes)
        meet_count(m, fixed.s, fixed.n, p, h, nr, h0, least, g, &ngap, d->refine_nodes - 1);
    out.max = max_nodes;
    rc = add(&out, 0.0);
    for (int k = 0; k < ngap && rc > 0; k++) {
        rc = fill_gap(&out, g[k].a, g[k].e, g[k].ta, g[k].tb, g[k].cap, g[k].n);
        if (rc > 0) rc = add(&out, g[k].e);
    }
done:
    free(p);
    free(g);
    free(fixed.s);
    if (rc <= 0) {
        free(out.s);
        *count = out.over ? max_nodes + 1 : 0;
        return NULL;
    }
    out.s[out.n - 1] = L;
    *count = out.n;
    return out.s;
}

/* The fewest node intervals a segment may have: its supports need as many nodes as the
 * polynomial terms ask for (lrpim, rpim), an element needs one (fem). */
int mf_model_min_intervals(const mf_model *m)
{
    if (m->disc.method == MF_METHOD_FEM) return 1;
    int terms = m->disc.polynomial + 1, nmin = (terms + 1) / 2 + 1;
    return (nmin < 3 ? 3 : nmin) - 1;
}
