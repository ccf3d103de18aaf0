/* The rules of the discretization and analysis sections (schema.h hooks): node positions and
 * counts, the support, the hand grading, the tolerance of the adaptive nodes, the path control
 * and how max_iterations is written. Split from rules.c and schema.c, which hold the others. */
#include "schema.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- discretization ---------------------------------------------------------------------------
 */

static int too_many_nodes(mf_reader *r, struct fy_node *at, const char *what, double nodes)
{
    return mf_yaml_fail(r, at, "%s needs about %.3g GB; at most %d nodes", what,
                        nodes * MF_NODE_BYTES / 1e9, MF_MAX_NODES);
}

static int read_positions(mf_reader *r, struct fy_node *p, const char *path, void *base,
                          mf_model *m)
{
    mf_discretization *d = base;
    char item[64];
    (void)m;
    int rc = mf_yaml_need_list(r, p, path, "a list of numbers");
    if (rc) return rc;
    int n = fy_node_sequence_item_count(p);
    if (n > MF_MAX_NODES) {
        snprintf(item, sizeof item, "%s (%d nodes)", path, n);
        return too_many_nodes(r, p, item, n);
    }
    if (n < 2)
        return mf_yaml_fail(r, p, "%s must list 2 nodes at least, the ends (got %d)", path, n);
    d->positions = calloc((size_t)n, sizeof *d->positions);
    if (!d->positions) return mf_yaml_nomem(r);
    d->nodes = n;
    void *it = NULL;
    struct fy_node *node;
    for (int i = 0; i < n && (node = fy_node_sequence_iterate(p, &it)); i++) {
        snprintf(item, sizeof item, "%s.%d", path, i);
        if ((rc = mf_yaml_number(r, node, item, MF_FINITE, &d->positions[i]))) return rc;
    }
    return MF_OK;
}

static int check_positions(const mf_checker *c, const char *section, const char *path,
                           const void *base)
{
    const mf_discretization *d = base;
    char item[80], got[40], len[40];
    int rc;
    (void)section;
    if (!d->positions) return MF_OK;
    for (int i = 0; i < d->nodes; i++) {
        snprintf(item, sizeof item, "%s.%d", path, i);
        if ((rc = mf_check_number(c, item, d->positions[i], MF_RANGE_ANY)) ||
            (rc = mf_rule_increasing(c, item, path, d->positions, i)))
            return rc;
    }
    if (d->positions[0] != 0) {
        mf_format_number(got, sizeof got, d->positions[0]);
        snprintf(item, sizeof item, "%s.0", path);
        return mf_broken(c, item, "%s must start at 0, the start end (got %s)", path, got);
    }
    if (d->positions[d->nodes - 1] != c->m->rod.length) {
        snprintf(item, sizeof item, "%s.%d", path, d->nodes - 1);
        mf_format_number(got, sizeof got, d->positions[d->nodes - 1]);
        mf_format_number(len, sizeof len, c->m->rod.length);
        return mf_broken(c, item, "%s must end at rod.length = %s, the end end (got %s)", path, len,
                         got);
    }
    return MF_OK;
}

static int write_positions(FILE *out, const mf_key *k, const void *base, const char *pad,
                           int indent)
{
    const mf_discretization *d = base;
    (void)indent;
    if (!d->positions) return 0;
    fprintf(out, "%s%s: ", pad, k->name);
    mf_put_numbers(out, d->positions, d->nodes);
    fputc('\n', out);
    return 1;
}
static void copy_positions(const mf_key *k, void *to, const void *from, int *failed)
{
    const mf_discretization *d = from;
    (void)k;
    ((mf_discretization *)to)->positions =
        mf_copy_array(d->positions, (size_t)d->nodes, sizeof *d->positions, failed);
}

static void free_positions(const mf_key *k, void *base)
{
    (void)k;
    free(((mf_discretization *)base)->positions);
}
const mf_key_hooks mf_hooks_positions = {.read = read_positions,
                                         .check = check_positions,
                                         .write = write_positions,
                                         .copy = copy_positions,
                                         .free = free_positions};

/* nodes: its own words for its limits, and it must agree with positions (read before it). */
static int read_nodes(mf_reader *r, struct fy_node *at, const char *path, void *base, mf_model *m)
{
    mf_discretization *d = base;
    char got[64], what[128];
    double n;
    (void)m;
    int rc = mf_yaml_integral(r, at, path, &n);
    if (rc) return rc;
    size_t len;
    const char *s = mf_yaml_text(at, &len);
    if (n > MF_MAX_NODES) {
        snprintf(what, sizeof what, "%s = %s", path, mf_yaml_shown(s, len, got, sizeof got));
        return too_many_nodes(r, at, what, n);
    }
    if (n < 2)
        return mf_yaml_fail(r, at, "%s must be >= 2 (got %s): a rod needs two nodes at least", path,
                            mf_yaml_shown(s, len, got, sizeof got));
    if (d->positions && (int)n != d->nodes)
        return mf_yaml_fail(r, at,
                            "%s = %d disagrees with discretization.positions, which lists %d "
                            "nodes",
                            path, (int)n, d->nodes);
    d->nodes = (int)n;
    return MF_OK;
}

/* Hermite RPIM interpolates values and slopes: 2 conditions a support node against the
 * polynomial's degree + 1 terms, and a support holds at most every node. */
static int check_nodes(const mf_checker *c, const char *section, const char *path, const void *base)
{
    const mf_discretization *d = base;
    (void)section;
    if (d->nodes < 2)
        return mf_broken(c, path, "%s must be >= 2 (got %d): a rod needs two nodes at least", path,
                         d->nodes);
    if (d->method != MF_METHOD_FEM && 2 * d->nodes < d->polynomial + 1)
        return mf_broken(c, path,
                         "%s must be >= %d for %s with discretization.polynomial = %d (got %d): "
                         "its Hermite interpolation needs 2 x nodes >= polynomial + 1",
                         path, (d->polynomial + 2) / 2,
                         d->method == MF_METHOD_RPIM ? "rpim" : "lrpim", d->polynomial, d->nodes);
    if (d->nodes > MF_MAX_NODES)
        return mf_broken(c, path, "%s = %d needs about %.3g GB; at most %d nodes", path, d->nodes,
                         d->nodes * MF_NODE_BYTES / 1e9, MF_MAX_NODES);
    return MF_OK;
}
const mf_key_hooks mf_hooks_nodes = {.read = read_nodes, .check = check_nodes};

static int check_support(const mf_checker *c, const char *section, const char *path,
                         const void *base)
{
    const mf_discretization *d = base;
    (void)section;
    int rc = mf_check_number(c, path, d->support, MF_RANGE_ANY);
    if (rc) return rc;
    if (!(d->support > 1.0)) {
        char got[40];
        mf_format_number(got, sizeof got, d->support);
        return mf_broken(c, path, "%s must be > 1 nodal spacing (got %s)", path, got);
    }
    return MF_OK;
}
const mf_key_hooks mf_hooks_support = {.check = check_support};

/* discretization.refine: a point of the rod (a system's own discretization, the default of its
 * lines, has no one length: each line clips the points to its own), a spacing below the length. */
static int check_refine_s(const mf_checker *c, const char *section, const char *path,
                          const void *base)
{
    (void)section;
    double s = ((const mf_refine *)base)->s;
    if (c->m->system) return mf_check_number(c, path, s, MF_RANGE_ANY);
    return mf_rule_on_rod(c, path, s, c->m->rod.length);
}
const mf_key_hooks mf_hooks_refine_s = {.check = check_refine_s};

static int check_refine_spacing(const mf_checker *c, const char *section, const char *path,
                                const void *base)
{
    (void)section;
    double h = ((const mf_refine *)base)->spacing, L = c->m->rod.length;
    int rc = mf_check_number(c, path, h, MF_RANGE_POSITIVE);
    if (rc || c->m->system || h < L) return rc;
    char got[40], len[40];
    mf_format_number(got, sizeof got, h);
    mf_format_number(len, sizeof len, L);
    return mf_broken(c, path, "%s must be < rod.length = %s (got %s): it is a local spacing", path,
                     len, got);
}
const mf_key_hooks mf_hooks_refine_spacing = {.check = check_refine_spacing};

/* refine grades the nodes it places; listed positions are placed by hand already. The grading's
 * node count is counted here, where the refusal can name the key. */
static int check_refine(const mf_checker *c, const mf_discretization *d)
{
    if (d->nrefine == 0) return MF_OK;
    if (d->positions)
        return mf_broken(c, "discretization.refine",
                         "discretization.refine and discretization.positions are exclusive: "
                         "refine grades the nodes it places, positions lists every node by hand "
                         "(grade the list itself instead)");
    if (c->m->system || !(c->m->rod.length > 0)) return MF_OK;
    int n = 0;
    double *s = mf_model_refined_nodes(c->m, mf_model_min_intervals(c->m), MF_MAX_NODES, &n);
    free(s);
    if (!s && n > MF_MAX_NODES)
        return mf_broken(c, "discretization.refine",
                         "discretization.refine grades to more than %d nodes, the most a "
                         "model may have, on discretization.nodes = %d: fewer base nodes or "
                         "coarser entries",
                         MF_MAX_NODES, d->nodes);
    return MF_OK;
}

/* Kernels that are polynomials make the moment matrix singular (docs/defaults.md), and the
 * slope shape functions need the kernel's fourth derivative to be bounded. */
int mf_rule_disc_check(const mf_checker *c, const char *path, const void *base)
{
    const mf_discretization *d = base;
    const char *q = "discretization.shape.q";
    char got[40];
    (void)path;
    int rc = check_refine(c, d);
    if (rc) return rc;
    mf_format_number(got, sizeof got, d->q);
    if (d->rbf == MF_RBF_MQ && d->q >= 0 && d->q == floor(d->q))
        return mf_broken(c, q,
                         "%s must not be a whole number for mq (got %s): (d^2 + alpha_c^2)^q is "
                         "then a polynomial and the moment matrix singular; use for example 1.5",
                         q, got);
    if ((d->rbf == MF_RBF_TPS || d->rbf == MF_RBF_LOG) && !(d->q > 4.0))
        return mf_broken(c, q,
                         "%s must be > 4 for %s (got %s): the slope shape functions need a "
                         "bounded fourth derivative of the kernel",
                         q, d->rbf == MF_RBF_TPS ? "tps" : "log", got);
    if (d->rbf == MF_RBF_TPS && d->q == 2.0 * floor(d->q / 2.0))
        return mf_broken(c, q,
                         "%s must not be an even number for tps (got %s): |d|^q is then a "
                         "polynomial and the moment matrix singular",
                         q, got);
    /* A joint of a segmented line is a node: given positions must hold each one. */
    for (int k = 1; d->positions && k < c->m->nprop; k++) {
        double sj = c->m->prop[k].s0;
        int found = 0;
        for (int j = 0; j < d->nodes && !found; j++)
            found = d->positions[j] == sj;
        if (!found) {
            char at[40];
            mf_format_number(at, sizeof at, sj);
            return mf_broken(c, "discretization.positions",
                             "discretization.positions must hold the joint of rod.segments.%d "
                             "and %d at s = %s (a joint is a node)",
                             k - 1, k, at);
        }
    }
    return MF_OK;
}

/* Whether stage key `path` changes the line's length: rod.length, or a segment's length (a
 * pay-out of the last one). */
static int changes_length(const char *path)
{
    if (!strcmp(path, "rod.length")) return 1;
    const char *tail = strrchr(path, '.');
    return !strncmp(path, "rod.segments.", 13) && tail && !strcmp(tail, ".length");
}

/* Whether a stage of one-line model m changes its length under seabed friction: the stage's
 * index and key into *stage, *key. */
static int friction_through_length(const mf_model *m, int *stage, const char **key)
{
    if (!m->seabed.present || !(m->seabed.friction > 0)) return 0;
    for (int k = 0; k < m->nstage; k++)
        for (int j = 0; j < m->stage[k].nset; j++)
            if (changes_length(m->stage[k].set[j].path)) {
                *stage = k;
                *key = m->stage[k].set[j].path;
                return 1;
            }
    return 0;
}

/* discretization.tolerance (solver/adapt.c; on a system, solver/system_adapt.c: the system's,
 * copied into each line without a discretization of its own, or a line's own): a relative error
 * in (0, 1) that the error estimate can see (above its floor of 10 times analysis.tolerance),
 * whose nodes the loop may place (not a positions list) and whose estimate exists (not seabed
 * friction through a change of length, nor on a system's line in a stage). */
static int check_tolerance(const mf_checker *c, const char *section, const char *path,
                           const void *base)
{
    const mf_discretization *d = base;
    (void)section;
    int rc = mf_check_number(c, path, d->tolerance, MF_RANGE_POSITIVE);
    if (rc) return rc;
    char got[40], floor_[40];
    mf_format_number(got, sizeof got, d->tolerance);
    mf_format_number(floor_, sizeof floor_, 10.0 * c->m->analysis.tolerance);
    if (!(d->tolerance < 1.0))
        return mf_broken(c, path, "%s must be < 1 (got %s): it is a relative error", path, got);
    if (d->tolerance < 10.0 * c->m->analysis.tolerance)
        return mf_broken(c, path,
                         "%s = %s is below 10 x analysis.tolerance = %s, what Newton's "
                         "convergence leaves: the error estimate cannot see it (lower "
                         "analysis.tolerance)",
                         path, got, floor_);
    if (d->positions)
        return mf_broken(c, path,
                         "%s and discretization.positions are exclusive: the tolerance places "
                         "the nodes, positions lists them by hand (nodes and refine give the "
                         "starting set)",
                         path);
    /* Friction's estimate reads the slip reference from the step before, on the same node
     * set, and the stage from the line's model (solver/estimate.c): a stage that changes the
     * length moves the set under it, and a system's line has no stages of its own. (A line's
     * own tolerance is checked on the line, which has no stages: only the system's is seen.) */
    for (int l = 0; c->m->system && c->m->nstage > 0 && l < c->m->nline; l++) {
        const mf_model *ln = &c->m->line[l];
        if (ln->seabed.present && ln->seabed.friction > 0 && ln->disc.has_tolerance)
            return mf_broken(c, path,
                             "%s needs the error estimate, which a system's line with seabed "
                             "friction (lines.%d) does not have in a stage",
                             path, l);
    }
    /* A line's own discretization replaces the system's whole: a tolerance no line takes
     * would adapt nothing, silently. */
    int reached = 0;
    for (int l = 0; c->m->system && l < c->m->nline; l++)
        reached |= c->m->line[l].disc.has_tolerance;
    if (c->m->system && c->m->nline > 0 && !reached)
        return mf_broken(c, path,
                         "%s reaches no line: every line gives its own discretization, which "
                         "replaces the system's whole (give the lines to adapt "
                         "lines.N.discretization.tolerance)",
                         path);
    int k = 0;
    const char *key = NULL;
    if (!c->m->system && friction_through_length(c->m, &k, &key))
        return mf_broken(c, path,
                         "%s needs the error estimate, which seabed friction does not have "
                         "through a change of length (stages.%d sets %s)",
                         path, k, key);
    return MF_OK;
}
const mf_key_hooks mf_hooks_tolerance = {.check = check_tolerance};

/* analysis.control: load, arc_length or auto (solver/arclength.h, docs/stability.md). */
static int check_control(const mf_checker *c, const char *section, const char *path,
                         const void *base)
{
    int v = (int)((const mf_analysis *)base)->control;
    (void)section;
    if (v < 0 || v > MF_CONTROL_AUTO)
        return mf_broken(c, path, "%s is not load, arc_length or auto", path);
    return MF_OK;
}
const mf_key_hooks mf_hooks_control = {.check = check_control};

/* analysis.max_iterations is written as a key only when given: a given one also bounds the
 * first increment, which by default may take several times as many (from the initial shape),
 * so a printed default would change how the printed model solves. The default is shown as a
 * comment. */
static int write_max_iterations(FILE *out, const mf_key *k, const void *base, const char *pad,
                                int indent)
{
    const mf_analysis *a = base;
    (void)indent;
    if (a->max_iterations_given)
        fprintf(out, "%s%s: %d\n", pad, k->name, a->max_iterations);
    else
        fprintf(out,
                "%s# %s: %d (the default; not given, so the first increment, from the "
                "initial shape, may take more)\n",
                pad, k->name, a->max_iterations);
    return 1;
}
const mf_key_hooks mf_hooks_max_iterations = {.write = write_max_iterations};
