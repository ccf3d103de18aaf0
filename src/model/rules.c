/* The rules of the model file that span keys or need more than their key's kind (schema.h hooks):
 * defaults that follow other keys, a point on the rod, a held direction takes no force, strictly
 * increasing positions, the distributed-load table, a stage's moved keys, the size of a run. */
#include "schema.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- defaults that follow other keys ----------------------------------------------------------
 */

double mf_model_default_q(mf_rbf_kind rbf)
{
    switch (rbf) {
    case MF_RBF_TPS:
        return 5.0;
    case MF_RBF_LOG:
        return 6.0;
    case MF_RBF_MQ:
    case MF_RBF_GAUSSIAN:
    default:
        return 1.5;
    }
}

/* An end with a position holds it in x, y and z unless `fixed` says otherwise. */
void mf_rule_end_finish(const mf_schema *s, void *base, unsigned given)
{
    mf_end *e = base;
    if (!mf_schema_given(s, given, "fixed"))
        e->fixed = e->has_position ? MF_FIX_X | MF_FIX_Y | MF_FIX_Z : 0;
}

/* shape.q follows the rbf (NAN until read: a given q is finite); rpim integrates products of RBF
 * functions over whole cells, so its default gauss is its own. */
void mf_rule_disc_prepare(void *base)
{
    ((mf_discretization *)base)->q = NAN;
}

void mf_rule_disc_finish(const mf_schema *s, void *base, unsigned given)
{
    mf_discretization *d = base;
    d->nodes_given = mf_schema_given(s, given, "nodes") || mf_schema_given(s, given, "positions");
    if (isnan(d->q)) d->q = mf_model_default_q(d->rbf);
    if (!mf_schema_given(s, given, "gauss") && d->method == MF_METHOD_RPIM)
        d->gauss = MF_RPIM_GAUSS;
}

void mf_rule_analysis_finish(const mf_schema *s, void *base, unsigned given)
{
    ((mf_analysis *)base)->max_iterations_given = mf_schema_given(s, given, "max_iterations");
}

/* ---- points of the rod ------------------------------------------------------------------------
 */

/* s within [0, L]: a point of the rod. */
int mf_rule_on_rod(const mf_checker *c, const char *path, double s, double L)
{
    int rc = mf_check_number(c, path, s, MF_RANGE_ANY);
    if (rc) return rc;
    if (s < 0 || s > L) {
        char got[40], len[40];
        mf_format_number(got, sizeof got, s);
        mf_format_number(len, sizeof len, L);
        return mf_broken(c, path, "%s = %s is outside the rod [0, %s]", path, got, len);
    }
    return MF_OK;
}

static int check_point_s(const mf_checker *c, const char *section, const char *path,
                         const void *base)
{
    (void)section;
    return mf_rule_on_rod(c, path, ((const mf_point_load *)base)->s, c->m->rod.length);
}
const mf_key_hooks mf_hooks_point_s = {.check = check_point_s};

static int check_attach_s(const mf_checker *c, const char *section, const char *path,
                          const void *base)
{
    const mf_attachment *a = base;
    double L = c->m->rod.length;
    (void)section;
    int rc = mf_check_number(c, path, a->s, MF_RANGE_ANY);
    if (rc) return rc;
    if (!(a->s > 0 && a->s < L))
        return mf_broken(c, path,
                         "%s = %g must lie strictly inside the rod (0, %g): hold an end with "
                         "ends.start or ends.end",
                         path, a->s, L);
    if (c->item > 0 && !(a->s > a[-1].s))
        return mf_broken(c, path, "attachments must be listed in increasing s (%s = %g)", path,
                         a->s);
    return MF_OK;
}
const mf_key_hooks mf_hooks_attach_s = {.check = check_attach_s};

/* s values strictly increasing: "(got after before)". */
int mf_rule_increasing(const mf_checker *c, const char *path, const char *what, const double *s,
                       int i)
{
    if (i == 0 || s[i] > s[i - 1]) return MF_OK;
    char got[40], before[40];
    mf_format_number(got, sizeof got, s[i]);
    mf_format_number(before, sizeof before, s[i - 1]);
    return mf_broken(c, path, "%s must be strictly increasing (%s after %s)", what, got, before);
}

/* ---- ends -------------------------------------------------------------------------------------
 */

static int check_end_fixed(const mf_checker *c, const char *section, const char *path,
                           const void *base)
{
    const mf_end *e = base;
    if (e->fixed & ~(unsigned)(MF_FIX_X | MF_FIX_Y | MF_FIX_Z))
        return mf_broken(c, path, "%s holds an unknown direction (bits %#x)", path, e->fixed);
    char held[4];
    mf_fixed_letters(e->fixed, held);
    if (e->fixed && !e->has_position)
        return mf_broken(c, path, "%s holds %s but %s has no position", path, held, section);
    return MF_OK;
}
/* An end on a point or a body is held where it is attached: fixed is not its key. */
static int write_end_fixed(FILE *out, const mf_key *k, const void *base, const char *pad,
                           int indent)
{
    const mf_end *e = base;
    char held[4];
    (void)indent;
    if (e->point || e->body) return 0;
    mf_fixed_letters(e->fixed, held);
    fprintf(out, "%s%s: %s\n", pad, k->name, held[0] ? held : "none");
    return 1;
}
const mf_key_hooks mf_hooks_end_fixed = {.check = check_end_fixed, .write = write_end_fixed};

/* A held direction takes a reaction, not an applied force. */
static int check_end_force(const mf_checker *c, const char *section, const char *path,
                           const void *base)
{
    const mf_end *e = base;
    int rc = mf_check_vector(c, path, e->force);
    if (rc) return rc;
    static const unsigned bit[3] = {MF_FIX_X, MF_FIX_Y, MF_FIX_Z};
    char held[4];
    mf_fixed_letters(e->fixed, held);
    for (int i = 0; i < 3; i++) {
        if ((e->fixed & bit[i]) && e->force[i] != 0) {
            char got[40];
            mf_format_number(got, sizeof got, e->force[i]);
            return mf_broken(c, path,
                             "%s has %s along %c, which %s holds (fixed: %s); a held direction "
                             "takes a reaction, not an applied force",
                             path, got, "xyz"[i], section, held);
        }
    }
    return MF_OK;
}
/* An end on a point or a body takes the force of what it is attached to, not one of its own. */
static int write_end_force(FILE *out, const mf_key *k, const void *base, const char *pad,
                           int indent)
{
    const mf_end *e = base;
    (void)indent;
    if ((e->point || e->body) && !e->force[0] && !e->force[1] && !e->force[2]) return 0;
    fprintf(out, "%s%s: ", pad, k->name);
    mf_put_vector(out, e->force);
    fputc('\n', out);
    return 1;
}
const mf_key_hooks mf_hooks_end_force = {.check = check_end_force, .write = write_end_force};

/* ---- rod.load: uniform [x, y, z] or a table {s: [...], value: [[x, y, z], ...]} -----------------
 */

static int read_load(mf_reader *r, struct fy_node *v, const char *path, void *base, mf_model *m)
{
    mf_dist_load *q = &m->rod.load;
    char got[96], item[64];
    (void)base;
    if (fy_node_is_sequence(v)) return mf_yaml_vec3(r, v, path, q->uniform);
    if (!fy_node_is_mapping(v))
        return mf_yaml_fail(r, v,
                            "rod.load must be a list of 3 numbers or a table {s: [...], value: "
                            "[[x, y, z], ...]} (got %s)",
                            mf_yaml_describe(v, got, sizeof got));
    static const char *const keys[] = {"s", "value"};
    mf_yaml_field f[2];
    int rc = mf_yaml_fields(r, v, path, keys, 2, f);
    if (rc) return rc;
    for (int i = 0; i < 2; i++)
        if (!f[i].value) return mf_yaml_missing(r, v, &f[i], path, keys[i]);
    if ((rc = mf_yaml_need_list(r, f[0].value, "rod.load.s", "a list of numbers")) ||
        (rc = mf_yaml_need_list(r, f[1].value, "rod.load.value", "a list of [x, y, z] rows")))
        return rc;
    int ns = fy_node_sequence_item_count(f[0].value);
    int nv = fy_node_sequence_item_count(f[1].value);
    if (ns < 2)
        return mf_yaml_fail(r, f[0].value, "rod.load.s must have at least 2 rows (got %d)", ns);
    if (nv != ns)
        return mf_yaml_fail(r, f[1].value, "rod.load.value has %d row%s but rod.load.s has %d", nv,
                            nv == 1 ? "" : "s", ns);
    q->s = calloc((size_t)ns, sizeof *q->s);
    q->value = calloc((size_t)ns, sizeof *q->value);
    if (!q->s || !q->value) return mf_yaml_nomem(r);
    q->n = ns;
    void *is = NULL, *iv = NULL;
    struct fy_node *s, *value;
    for (int i = 0; i < ns && (s = fy_node_sequence_iterate(f[0].value, &is)) &&
                    (value = fy_node_sequence_iterate(f[1].value, &iv));
         i++) {
        snprintf(item, sizeof item, "rod.load.s.%d", i);
        if ((rc = mf_yaml_number(r, s, item, MF_FINITE, &q->s[i]))) return rc;
        snprintf(item, sizeof item, "rod.load.value.%d", i);
        if ((rc = mf_yaml_vec3(r, value, item, q->value[i]))) return rc;
    }
    return MF_OK;
}

static int check_load(const mf_checker *c, const char *section, const char *path, const void *base)
{
    const mf_dist_load *q = &c->m->rod.load;
    char item[80];
    int rc;
    (void)section, (void)base;
    if (q->n == 0) return mf_check_vector(c, path, q->uniform);
    if (q->n < 2 || !q->s || !q->value)
        return mf_broken(c, "rod.load.s", "rod.load.s must have at least 2 rows (got %d)", q->n);
    for (int i = 0; i < q->n; i++) {
        snprintf(item, sizeof item, "rod.load.s.%d", i);
        if ((rc = mf_rule_on_rod(c, item, q->s[i], c->m->rod.length)) ||
            (rc = mf_rule_increasing(c, item, "rod.load.s", q->s, i)))
            return rc;
        snprintf(item, sizeof item, "rod.load.value.%d", i);
        if ((rc = mf_check_vector(c, item, q->value[i]))) return rc;
    }
    return MF_OK;
}

static int write_load(FILE *out, const mf_key *k, const void *base, const char *pad, int indent)
{
    const mf_dist_load *q = mf_at_c(base, k->offset);
    fprintf(out, "%s%s:", pad, k->name);
    if (q->n == 0) {
        fputc(' ', out);
        mf_put_vector(out, q->uniform);
        fputc('\n', out);
        return 1;
    }
    fprintf(out, "\n%*ss: ", indent + 2, "");
    mf_put_numbers(out, q->s, q->n);
    fprintf(out, "\n%*svalue: [", indent + 2, "");
    for (int i = 0; i < q->n; i++) {
        if (i) fputs(", ", out);
        mf_put_vector(out, q->value[i]);
    }
    fputs("]\n", out);
    return 1;
}

/* A stage moves the uniform load only: a table has no one vector to move. */
static int numeric_load(const mf_key *k, void *base, double **values)
{
    mf_dist_load *q = mf_at(base, k->offset);
    if (q->n != 0) return 0;
    *values = q->uniform;
    return 3;
}

static void copy_load(const mf_key *k, void *to, const void *from, int *failed)
{
    mf_dist_load *q = mf_at(to, k->offset);
    const mf_dist_load *p = mf_at_c(from, k->offset);
    q->s = mf_copy_array(p->s, (size_t)p->n, sizeof *p->s, failed);
    q->value = mf_copy_array(p->value, (size_t)p->n, sizeof *p->value, failed);
}

static void free_load(const mf_key *k, void *base)
{
    mf_dist_load *q = mf_at(base, k->offset);
    free(q->s);
    free(q->value);
}
const mf_key_hooks mf_hooks_load = {.read = read_load,
                                    .check = check_load,
                                    .write = write_load,
                                    .numeric = numeric_load,
                                    .copy = copy_load,
                                    .free = free_load};

/* ---- a stage's `set`: each key a numeric key of the model read so far -------------------------
 */

typedef struct {
    const double *address;
    struct fy_node *key;
    int index;
} moved_key;

static int by_address(const void *a, const void *b)
{
    const moved_key *x = a, *y = b;
    if (x->address != y->address) return x->address < y->address ? -1 : 1;
    return x->index - y->index;
}

static int read_stage_set(mf_reader *r, struct fy_node *v, const char *section, void *base,
                          mf_model *m)
{
    mf_stage *st = base;
    char path[160], got[96];
    int rc = mf_yaml_need_mapping(r, v, section, "a mapping of key: target, as {rod.length: 150}");
    if (rc) return rc;
    int n = fy_node_mapping_item_count(v);
    if (n <= 0) return MF_OK;
    st->set = calloc((size_t)n, sizeof *st->set);
    moved_key *moved = calloc((size_t)n, sizeof *moved);
    if (!st->set || !moved) {
        free(moved);
        return mf_yaml_nomem(r);
    }
    st->nset = n;
    void *it = NULL;
    struct fy_node_pair *pair;
    for (int j = 0; j < n && (pair = fy_node_mapping_iterate(v, &it)); j++) {
        mf_stage_set *s = &st->set[j];
        struct fy_node *key, *value;
        if ((rc = mf_yaml_value(r, fy_node_pair_key(pair), &key))) break;
        if (!key || !fy_node_is_scalar(key)) {
            rc = mf_yaml_fail(r, key ? key : fy_node_pair_key(pair),
                              "a key in %s must be a dotted key such as rod.length (got %s)",
                              section, mf_yaml_describe(key, got, sizeof got));
            break;
        }
        size_t len;
        const char *text = mf_yaml_text(key, &len);
        if (!(s->path = malloc(len + 1))) {
            rc = mf_yaml_nomem(r);
            break;
        }
        memcpy(s->path, text, len);
        s->path[len] = 0;
        int count = 0;
        double *address = strlen(s->path) == len ? mf_model_numeric(m, s->path, &count) : NULL;
        if (!address) {
            rc = mf_yaml_fail(r, key,
                              "%s: '%s' is not a key that a stage can move (rod.length, rod.EI, "
                              "rod.EA, rod.weight, rod.load, ends.start|end.position|tangent|force "
                              "where given, seabed.z|stiffness|friction, point_loads.N.s|force)",
                              section, mf_yaml_shown(text, len, got, sizeof got));
            break;
        }
        snprintf(path, sizeof path, "%s.%s", section, s->path);
        if (!(s->target = calloc((size_t)count, sizeof *s->target))) {
            rc = mf_yaml_nomem(r);
            break;
        }
        s->n = count;
        s->loc = mf_yaml_loc(key);
        if ((rc = mf_yaml_value(r, fy_node_pair_value(pair), &value))) break;
        if (!value) {
            rc = mf_yaml_fail(r, key, "%s has no value", path);
            break;
        }
        rc = count > 1 ? mf_yaml_numbers(r, value, path, count, s->target)
                       : mf_yaml_number(r, value, path, MF_FINITE, s->target);
        if (rc) break;
        moved[j].address = address;
        moved[j].key = key;
        moved[j].index = j;
    }
    if (rc == MF_OK) {
        qsort(moved, (size_t)n, sizeof *moved, by_address);
        for (int j = 1; j < n && rc == MF_OK; j++)
            if (moved[j].address == moved[j - 1].address)
                rc = mf_yaml_fail(r, moved[j].key, "%s moves %s twice", section,
                                  st->set[moved[j].index].path);
    }
    free(moved);
    return rc;
}

static int check_stage_set(const mf_checker *c, const char *section, const char *path,
                           const void *base)
{
    const mf_stage *st = base;
    (void)section;
    for (int j = 0; j < st->nset; j++) {
        const mf_stage_set *s = &st->set[j];
        int n = 0;
        /* mf_model_numeric only finds the address; nothing is written through it here. */
        if (!s->path || !mf_model_numeric((mf_model *)c->m, s->path, &n))
            return mf_broken(c, path, "%s: '%s' is not a numeric key of this model", path,
                             s->path ? s->path : "");
        if (n != s->n || !s->target)
            return mf_broken(c, path, "%s: %s takes %d number%s (got %d)", path, s->path, n,
                             n == 1 ? "" : "s", s->n);
        for (int i = 0; i < s->n; i++)
            if (!isfinite(s->target[i]))
                return mf_broken(c, path, "%s: the target of %s must be finite", path, s->path);
        /* A winch pays out or hauls in the segment at the end end; the joints stay put. */
        const char *prefix = "rod.segments.";
        char *after = NULL;
        long k = strncmp(s->path, prefix, strlen(prefix)) == 0
                     ? strtol(s->path + strlen(prefix), &after, 10)
                     : -1;
        if (after && strcmp(after, ".length") == 0 && k != c->m->rod.nseg - 1)
            return mf_broken(c, path,
                             "%s: a stage pays out or hauls in the last segment only "
                             "(rod.segments.%d.length), not %s",
                             path, c->m->rod.nseg - 1, s->path);
    }
    return MF_OK;
}

static int write_stage_set(FILE *out, const mf_key *k, const void *base, const char *pad,
                           int indent)
{
    const mf_stage *st = base;
    fprintf(out, "%s%s:", pad, k->name);
    if (st->nset == 0) fputs(" {}", out);
    for (int j = 0; j < st->nset; j++) {
        fprintf(out, "\n%*s", indent + 2, "");
        mf_put_string(out, st->set[j].path ? st->set[j].path : "");
        fputs(": ", out);
        if (st->set[j].n == 1)
            mf_put_number(out, st->set[j].target[0]);
        else
            mf_put_numbers(out, st->set[j].target, st->set[j].n);
    }
    fputc('\n', out);
    return 1;
}
static void copy_stage_set(const mf_key *k, void *to, const void *from, int *failed)
{
    mf_stage *st = to;
    const mf_stage *of = from;
    (void)k;
    st->set = mf_copy_array(of->set, (size_t)of->nset, sizeof *of->set, failed);
    st->nset = st->set ? of->nset : 0;
    for (int j = 0; j < st->nset; j++) {
        st->set[j].path = mf_copy_string(of->set[j].path, failed);
        st->set[j].target = mf_copy_array(of->set[j].target, (size_t)of->set[j].n,
                                          sizeof *of->set[j].target, failed);
    }
}

static void free_stage_set(const mf_key *k, void *base)
{
    mf_stage *st = base;
    (void)k;
    for (int j = 0; j < st->nset && st->set; j++) {
        free(st->set[j].path);
        free(st->set[j].target);
    }
    free(st->set);
}
const mf_key_hooks mf_hooks_stage_set = {.read = read_stage_set,
                                         .check = check_stage_set,
                                         .write = write_stage_set,
                                         .copy = copy_stage_set,
                                         .free = free_stage_set};
