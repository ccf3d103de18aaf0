/* The resolved model's life (model.h): its defaults, deep copy and free, the numeric keys by dotted
 * path, the value rules shared by the reader and mf_model_validate, and the YAML writer of
 * `mfrod check`. Reading the file is in read.c. */
#include "model.h"

#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---- defaults ---------------------------------------------------------------------------------
 */

/* Every default of the model file, in one place (README and docs are checked against it). */
void mf_model_defaults(mf_model *m)
{
    memset(m, 0, sizeof *m);
    m->title = NULL;
    m->rod.EI = 0.0; /* a perfectly flexible cable */
    m->rod.law = MF_LAW_HOOKE;
    m->rod.weight = 0.0;
    /* rod.load: uniform zero; rod.length and rod.EA are required (left 0 here) */
    /* ends: no position, fixed = none (xyz once a position is given), free tangent, no force */
    m->npoint = 0;
    m->seabed.present = 0;
    m->seabed.stiffness = 1.0e6;
    m->seabed.friction = 0.0; /* seabed.z is required when a seabed is given */
    m->disc.method = MF_METHOD_LRPIM;
    m->disc.nodes = 21;
    m->disc.positions = NULL; /* evenly spaced */
    m->disc.support = 1.5;
    m->disc.rbf = MF_RBF_MQ;
    m->disc.alpha_c = 2.5;
    m->disc.q = mf_model_default_q(MF_RBF_MQ);
    m->disc.polynomial = 4;
    m->disc.gauss = 4;
    m->disc.test = MF_TEST_HERMITE;
    m->analysis.steps = 10;
    m->analysis.tolerance = 1.0e-10;
    m->analysis.max_iterations = 30;
    m->analysis.initial = MF_INITIAL_AUTO;
    m->nstage = 0;
    m->output.directory = NULL;
    m->output.samples = 0;
}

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

/* ---- copy and free ----------------------------------------------------------------------------
 */

static char *copy_string(const char *s, int *failed)
{
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *c = malloc(n);
    if (!c)
        *failed = 1;
    else
        memcpy(c, s, n);
    return c;
}

static void *copy_array(const void *p, size_t count, size_t size, int *failed)
{
    if (!p || count == 0) return NULL;
    void *c = malloc(count * size);
    if (!c)
        *failed = 1;
    else
        memcpy(c, p, count * size);
    return c;
}

mf_model *mf_model_copy(const mf_model *m)
{
    if (!m) return NULL;
    mf_model *c = malloc(sizeof *c);
    if (!c) return NULL;
    *c = *m;
    c->source = NULL;
    c->title = NULL;
    c->rod.load.s = NULL;
    c->rod.load.value = NULL;
    c->point = NULL;
    c->disc.positions = NULL;
    c->stage = NULL;
    c->nstage = 0;
    c->output.directory = NULL;

    int failed = 0;
    c->source = copy_string(m->source, &failed);
    c->title = copy_string(m->title, &failed);
    c->rod.load.s =
        copy_array(m->rod.load.s, (size_t)m->rod.load.n, sizeof *m->rod.load.s, &failed);
    c->rod.load.value =
        copy_array(m->rod.load.value, (size_t)m->rod.load.n, sizeof *m->rod.load.value, &failed);
    c->point = copy_array(m->point, (size_t)m->npoint, sizeof *m->point, &failed);
    c->attach = copy_array(m->attach, (size_t)m->nattach, sizeof *m->attach, &failed);
    c->disc.positions =
        copy_array(m->disc.positions, (size_t)m->disc.nodes, sizeof *m->disc.positions, &failed);
    c->output.directory = copy_string(m->output.directory, &failed);
    if (m->nstage > 0 && !failed) {
        c->stage = calloc((size_t)m->nstage, sizeof *c->stage);
        if (!c->stage)
            failed = 1;
        else
            c->nstage = m->nstage;
        for (int k = 0; k < c->nstage && !failed; k++) {
            const mf_stage *from = &m->stage[k];
            mf_stage *to = &c->stage[k];
            *to = *from;
            to->set = NULL;
            to->nset = 0;
            if (from->nset == 0) continue;
            to->set = calloc((size_t)from->nset, sizeof *to->set);
            if (!to->set) {
                failed = 1;
                break;
            }
            to->nset = from->nset;
            for (int j = 0; j < from->nset; j++) {
                to->set[j] = from->set[j];
                to->set[j].path = copy_string(from->set[j].path, &failed);
                to->set[j].target = copy_array(from->set[j].target, (size_t)from->set[j].n,
                                               sizeof *from->set[j].target, &failed);
            }
        }
    }
    if (failed) {
        mf_model_free(c);
        return NULL;
    }
    return c;
}

void mf_model_free(mf_model *m)
{
    if (!m) return;
    free(m->source);
    free(m->title);
    free(m->rod.load.s);
    free(m->rod.load.value);
    free(m->point);
    free(m->attach);
    free(m->disc.positions);
    for (int k = 0; k < m->nstage && m->stage; k++) {
        for (int j = 0; j < m->stage[k].nset && m->stage[k].set; j++) {
            free(m->stage[k].set[j].path);
            free(m->stage[k].set[j].target);
        }
        free(m->stage[k].set);
    }
    free(m->stage);
    free(m->output.directory);
    free(m);
}

/* ---- numeric keys -----------------------------------------------------------------------------
 */

/* A list index as written in a path: decimal digits, no sign, no leading zero. -1 otherwise. */
static int path_index(const char *s, size_t len)
{
    if (len == 0 || len > 9 || (len > 1 && s[0] == '0')) return -1;
    int v = 0;
    for (size_t i = 0; i < len; i++) {
        if (s[i] < '0' || s[i] > '9') return -1;
        v = v * 10 + (s[i] - '0');
    }
    return v;
}

static double *end_numeric(mf_end *e, const char *key, int *count)
{
    if (strcmp(key, "position") == 0 && e->has_position) return *count = 3, e->position;
    if (strcmp(key, "tangent") == 0 && e->has_tangent) return *count = 3, e->tangent;
    if (strcmp(key, "force") == 0) return *count = 3, e->force;
    return NULL;
}

double *mf_model_numeric(mf_model *m, const char *path, int *count)
{
    int n = 0;
    double *p = NULL;
    if (!m || !path) goto done;
    if (strcmp(path, "rod.length") == 0)
        p = &m->rod.length, n = 1;
    else if (strcmp(path, "rod.EI") == 0)
        p = &m->rod.EI, n = 1;
    else if (strcmp(path, "rod.EA") == 0)
        p = &m->rod.EA, n = 1;
    else if (strcmp(path, "rod.weight") == 0)
        p = &m->rod.weight, n = 1;
    else if (strcmp(path, "rod.load") == 0 && m->rod.load.n == 0)
        p = m->rod.load.uniform, n = 3;
    else if (strncmp(path, "ends.start.", 11) == 0)
        p = end_numeric(&m->start, path + 11, &n);
    else if (strncmp(path, "ends.end.", 9) == 0)
        p = end_numeric(&m->end, path + 9, &n);
    else if (strncmp(path, "seabed.", 7) == 0 && m->seabed.present) {
        const char *key = path + 7;
        if (strcmp(key, "z") == 0)
            p = &m->seabed.z, n = 1;
        else if (strcmp(key, "stiffness") == 0)
            p = &m->seabed.stiffness, n = 1;
        else if (strcmp(key, "friction") == 0)
            p = &m->seabed.friction, n = 1;
    } else if (strncmp(path, "attachments.", 12) == 0) {
        const char *index = path + 12;
        const char *dot = strchr(index, '.');
        int i = dot ? path_index(index, (size_t)(dot - index)) : -1;
        if (i >= 0 && i < m->nattach && strcmp(dot + 1, "position") == 0)
            p = m->attach[i].position, n = 3;
    } else if (strncmp(path, "point_loads.", 12) == 0) {
        const char *index = path + 12;
        const char *dot = strchr(index, '.');
        int i = dot ? path_index(index, (size_t)(dot - index)) : -1;
        if (i >= 0 && i < m->npoint) {
            if (strcmp(dot + 1, "s") == 0)
                p = &m->point[i].s, n = 1;
            else if (strcmp(dot + 1, "force") == 0)
                p = m->point[i].force, n = 3;
        }
    }
done:
    if (!p) n = 0;
    if (count) *count = n;
    return p;
}

/* ---- numbers as text --------------------------------------------------------------------------
 */

char mf_locale_point(void)
{
    const struct lconv *lc = localeconv();
    if (lc && lc->decimal_point && lc->decimal_point[0]) return lc->decimal_point[0];
    return '.';
}

static double read_back(const char *text)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%s", text);
    char point = mf_locale_point();
    for (char *c = buf; *c; c++)
        if (*c == '.') *c = point;
    return strtod(buf, NULL);
}

/* The shortest text that reads back to exactly v (at most 17 digits); .inf and .nan as in YAML. */
static void format_number(char *buf, size_t size, double v)
{
    if (isnan(v)) {
        snprintf(buf, size, ".nan");
        return;
    }
    if (isinf(v)) {
        snprintf(buf, size, v > 0 ? ".inf" : "-.inf");
        return;
    }
    char point = mf_locale_point();
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, v);
        if (point != '.')
            for (char *c = buf; *c; c++)
                if (*c == point) *c = '.';
        if (read_back(buf) == v) break;
    }
}

/* ---- the rules --------------------------------------------------------------------------------
 */

typedef struct {
    mf_error *err;
    mf_model_locate_fn locate;
    void *ctx;
    const char *source;
} checker;

static int broken(const checker *c, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Reports the rule that the value at `path` breaks. */
static int broken(const checker *c, const char *path, const char *fmt, ...)
{
    mf_error scratch;
    mf_error *err = c->err ? c->err : &scratch;
    char message[sizeof err->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    mf_error_at(err, MF_EINPUT, c->source, 0, 0, "%s", message);
    if (c->locate) c->locate(c->ctx, path, err);
    return MF_EINPUT;
}

/* A number that must be finite, and optionally > lo or >= lo. */
enum { ANY, POSITIVE, NONNEGATIVE };

static int check_number(const checker *c, const char *path, double v, int sign)
{
    char got[40];
    format_number(got, sizeof got, v);
    if (!isfinite(v)) return broken(c, path, "%s must be finite (got %s)", path, got);
    if (sign == POSITIVE && !(v > 0)) return broken(c, path, "%s must be > 0 (got %s)", path, got);
    if (sign == NONNEGATIVE && !(v >= 0))
        return broken(c, path, "%s must be >= 0 (got %s)", path, got);
    return MF_OK;
}

static int check_vector(const checker *c, const char *path, const double v[3])
{
    char item[160];
    for (int i = 0; i < 3; i++) {
        snprintf(item, sizeof item, "%s.%d", path, i);
        int rc = check_number(c, item, v[i], ANY);
        if (rc) return rc;
    }
    return MF_OK;
}

static int check_int(const checker *c, const char *path, int v, int lo, int hi)
{
    if (v < lo) return broken(c, path, "%s must be >= %d (got %d)", path, lo, v);
    if (v > hi) return broken(c, path, "%s must be <= %d (got %d)", path, hi, v);
    return MF_OK;
}

static void fixed_letters(unsigned fixed, char out[4])
{
    int k = 0;
    if (fixed & MF_FIX_X) out[k++] = 'x';
    if (fixed & MF_FIX_Y) out[k++] = 'y';
    if (fixed & MF_FIX_Z) out[k++] = 'z';
    out[k] = 0;
}

static int check_end(const checker *c, const char *name, const mf_end *e)
{
    char path[64];
    int rc;
    if (e->has_position) {
        snprintf(path, sizeof path, "ends.%s.position", name);
        if ((rc = check_vector(c, path, e->position))) return rc;
    }
    snprintf(path, sizeof path, "ends.%s.fixed", name);
    if (e->fixed & ~(unsigned)(MF_FIX_X | MF_FIX_Y | MF_FIX_Z))
        return broken(c, path, "%s holds an unknown direction (bits %#x)", path, e->fixed);
    char held[4];
    fixed_letters(e->fixed, held);
    if (e->fixed && !e->has_position)
        return broken(c, path, "ends.%s.fixed holds %s but ends.%s has no position", name, held,
                      name);
    if (e->has_tangent) {
        snprintf(path, sizeof path, "ends.%s.tangent", name);
        if ((rc = check_vector(c, path, e->tangent))) return rc;
        if (e->tangent[0] == 0 && e->tangent[1] == 0 && e->tangent[2] == 0)
            return broken(c, path, "%s must not be zero: it is a direction", path);
    }
    snprintf(path, sizeof path, "ends.%s.force", name);
    if ((rc = check_vector(c, path, e->force))) return rc;
    static const unsigned bit[3] = {MF_FIX_X, MF_FIX_Y, MF_FIX_Z};
    for (int i = 0; i < 3; i++) {
        if ((e->fixed & bit[i]) && e->force[i] != 0) {
            char got[40];
            format_number(got, sizeof got, e->force[i]);
            return broken(c, path,
                          "%s has %s along %c, which ends.%s holds (fixed: %s); a held direction "
                          "takes a reaction, not an applied force",
                          path, got, "xyz"[i], name, held);
        }
    }
    return MF_OK;
}

/* s within [0, L]: a point of the rod. */
static int check_on_rod(const checker *c, const char *path, double s, double L)
{
    int rc = check_number(c, path, s, ANY);
    if (rc) return rc;
    if (s < 0 || s > L) {
        char got[40], len[40];
        format_number(got, sizeof got, s);
        format_number(len, sizeof len, L);
        return broken(c, path, "%s = %s is outside the rod [0, %s]", path, got, len);
    }
    return MF_OK;
}

static int check_rod(const checker *c, const mf_model *m)
{
    int rc;
    char path[80];
    if ((rc = check_number(c, "rod.length", m->rod.length, POSITIVE)) ||
        (rc = check_number(c, "rod.EI", m->rod.EI, NONNEGATIVE)))
        return rc;
    if (isnan(m->rod.EA)) return broken(c, "rod.EA", "rod.EA must be > 0 or .inf (got .nan)");
    if (!(m->rod.EA > 0)) {
        char got[40];
        format_number(got, sizeof got, m->rod.EA);
        return broken(c, "rod.EA", "rod.EA must be > 0 (got %s)", got);
    }
    if (m->rod.law != MF_LAW_HOOKE && m->rod.law != MF_LAW_GARRETT)
        return broken(c, "rod.stretch_law", "rod.stretch_law is not hooke or garrett");
    if ((rc = check_number(c, "rod.weight", m->rod.weight, ANY))) return rc;
    const mf_dist_load *q = &m->rod.load;
    if (q->n == 0) return check_vector(c, "rod.load", q->uniform);
    if (q->n < 2 || !q->s || !q->value)
        return broken(c, "rod.load.s", "rod.load.s must have at least 2 rows (got %d)", q->n);
    for (int i = 0; i < q->n; i++) {
        snprintf(path, sizeof path, "rod.load.s.%d", i);
        if ((rc = check_on_rod(c, path, q->s[i], m->rod.length))) return rc;
        if (i > 0 && !(q->s[i] > q->s[i - 1])) {
            char got[40], before[40];
            format_number(got, sizeof got, q->s[i]);
            format_number(before, sizeof before, q->s[i - 1]);
            return broken(c, path, "rod.load.s must be strictly increasing (%s after %s)", got,
                          before);
        }
        snprintf(path, sizeof path, "rod.load.value.%d", i);
        if ((rc = check_vector(c, path, q->value[i]))) return rc;
    }
    return MF_OK;
}

static int check_discretization(const checker *c, const mf_model *m)
{
    const mf_discretization *d = &m->disc;
    int rc;
    if (d->method != MF_METHOD_LRPIM && d->method != MF_METHOD_FEM && d->method != MF_METHOD_RPIM)
        return broken(c, "discretization.method",
                      "discretization.method is not lrpim, fem or rpim");
    if (d->nodes < 2)
        return broken(c, "discretization.nodes",
                      "discretization.nodes must be >= 2 (got %d): a rod needs two nodes at least",
                      d->nodes);
    /* Hermite RPIM interpolates values and slopes: 2 conditions a support node against the
     * polynomial's degree + 1 terms, and a support holds at most every node. */
    if (d->method != MF_METHOD_FEM && 2 * d->nodes < d->polynomial + 1)
        return broken(c, "discretization.nodes",
                      "discretization.nodes must be >= %d for %s with discretization.polynomial = "
                      "%d (got %d): its Hermite interpolation needs 2 x nodes >= polynomial + 1",
                      (d->polynomial + 2) / 2, d->method == MF_METHOD_RPIM ? "rpim" : "lrpim",
                      d->polynomial, d->nodes);
    if (d->nodes > MF_MAX_NODES)
        return broken(c, "discretization.nodes",
                      "discretization.nodes = %d needs about %.3g GB; at most %d nodes", d->nodes,
                      d->nodes * MF_NODE_BYTES / 1e9, MF_MAX_NODES);
    if (d->positions) {
        char path[80], got[40], len[40];
        for (int i = 0; i < d->nodes; i++) {
            snprintf(path, sizeof path, "discretization.positions.%d", i);
            if ((rc = check_number(c, path, d->positions[i], ANY))) return rc;
            if (i > 0 && !(d->positions[i] > d->positions[i - 1])) {
                format_number(got, sizeof got, d->positions[i]);
                format_number(len, sizeof len, d->positions[i - 1]);
                return broken(c, path,
                              "discretization.positions must be strictly increasing (%s after %s)",
                              got, len);
            }
        }
        if (d->positions[0] != 0) {
            format_number(got, sizeof got, d->positions[0]);
            return broken(c, "discretization.positions.0",
                          "discretization.positions must start at 0, the start end (got %s)", got);
        }
        if (d->positions[d->nodes - 1] != m->rod.length) {
            snprintf(path, sizeof path, "discretization.positions.%d", d->nodes - 1);
            format_number(got, sizeof got, d->positions[d->nodes - 1]);
            format_number(len, sizeof len, m->rod.length);
            return broken(c, path,
                          "discretization.positions must end at rod.length = %s, the end end (got "
                          "%s)",
                          len, got);
        }
    }
    if ((rc = check_number(c, "discretization.support", d->support, ANY))) return rc;
    if (!(d->support > 1.0)) {
        char got[40];
        format_number(got, sizeof got, d->support);
        return broken(c, "discretization.support",
                      "discretization.support must be > 1 nodal spacing (got %s)", got);
    }
    if (d->rbf != MF_RBF_MQ && d->rbf != MF_RBF_GAUSSIAN && d->rbf != MF_RBF_TPS &&
        d->rbf != MF_RBF_LOG)
        return broken(c, "discretization.rbf",
                      "discretization.rbf is not mq, gaussian, tps or log");
    if ((rc = check_number(c, "discretization.shape.alpha_c", d->alpha_c, POSITIVE)) ||
        (rc = check_number(c, "discretization.shape.q", d->q, ANY)) ||
        (rc = check_int(c, "discretization.polynomial", d->polynomial, 1, MF_MAX_POLYNOMIAL)) ||
        (rc = check_int(c, "discretization.gauss", d->gauss, 1, MF_MAX_GAUSS)))
        return rc;
    if (d->test != MF_TEST_HERMITE && d->test != MF_TEST_QUARTIC)
        return broken(c, "discretization.test", "discretization.test is not hermite or quartic");
    /* Kernels that are polynomials make the moment matrix singular (docs/defaults.md), and the
     * slope shape functions need the kernel's fourth derivative to be bounded. */
    char got[40];
    format_number(got, sizeof got, d->q);
    if (d->rbf == MF_RBF_MQ && d->q >= 0 && d->q == floor(d->q))
        return broken(c, "discretization.shape.q",
                      "discretization.shape.q must not be a whole number for mq (got %s): "
                      "(d^2 + alpha_c^2)^q is then a polynomial and the moment matrix singular; "
                      "use for example 1.5",
                      got);
    if ((d->rbf == MF_RBF_TPS || d->rbf == MF_RBF_LOG) && !(d->q > 4.0))
        return broken(c, "discretization.shape.q",
                      "discretization.shape.q must be > 4 for %s (got %s): the slope shape "
                      "functions need a bounded fourth derivative of the kernel",
                      d->rbf == MF_RBF_TPS ? "tps" : "log", got);
    if (d->rbf == MF_RBF_TPS && d->q == 2.0 * floor(d->q / 2.0))
        return broken(c, "discretization.shape.q",
                      "discretization.shape.q must not be an even number for tps (got %s): "
                      "|d|^q is then a polynomial and the moment matrix singular",
                      got);
    return MF_OK;
}

static int check_stages(const checker *c, const mf_model *m)
{
    char path[80];
    int rc;
    for (int k = 0; k < m->nstage; k++) {
        const mf_stage *st = &m->stage[k];
        snprintf(path, sizeof path, "stages.%d.steps", k);
        if ((rc = check_int(c, path, st->steps, 1, MF_MAX_STEPS))) return rc;
        snprintf(path, sizeof path, "stages.%d.set", k);
        for (int j = 0; j < st->nset; j++) {
            const mf_stage_set *s = &st->set[j];
            int n = 0;
            /* mf_model_numeric only finds the address; nothing is written through it here. */
            if (!s->path || !mf_model_numeric((mf_model *)m, s->path, &n))
                return broken(c, path, "%s: '%s' is not a numeric key of this model", path,
                              s->path ? s->path : "");
            if (n != s->n || !s->target)
                return broken(c, path, "%s: %s takes %d number%s (got %d)", path, s->path, n,
                              n == 1 ? "" : "s", s->n);
            for (int i = 0; i < s->n; i++)
                if (!isfinite(s->target[i]))
                    return broken(c, path, "%s: the target of %s must be finite", path, s->path);
        }
    }
    return MF_OK;
}

int mf_model_check(const mf_model *m, mf_error *err, mf_model_locate_fn locate, void *ctx)
{
    checker c = {err, locate, ctx, m && m->source ? m->source : "model"};
    int rc;
    char path[80];
    if (!m) return broken(&c, "", "no model");
    if ((rc = check_rod(&c, m)) || (rc = check_end(&c, "start", &m->start)) ||
        (rc = check_end(&c, "end", &m->end)))
        return rc;
    if (m->npoint > 0 && !m->point)
        return broken(&c, "point_loads", "point_loads: %d loads without values", m->npoint);
    for (int i = 0; i < m->npoint; i++) {
        snprintf(path, sizeof path, "point_loads.%d.s", i);
        if ((rc = check_on_rod(&c, path, m->point[i].s, m->rod.length))) return rc;
        snprintf(path, sizeof path, "point_loads.%d.force", i);
        if ((rc = check_vector(&c, path, m->point[i].force))) return rc;
    }
    if (m->nattach > 0 && !m->attach)
        return broken(&c, "attachments", "attachments: %d without values", m->nattach);
    for (int i = 0; i < m->nattach; i++) {
        const mf_attachment *a = &m->attach[i];
        snprintf(path, sizeof path, "attachments.%d.s", i);
        if ((rc = check_number(&c, path, a->s, ANY))) return rc;
        if (!(a->s > 0 && a->s < m->rod.length))
            return broken(&c, path,
                          "%s = %g must lie strictly inside the rod (0, %g): hold an end with "
                          "ends.start or ends.end",
                          path, a->s, m->rod.length);
        if (i > 0 && !(a->s > m->attach[i - 1].s))
            return broken(&c, path, "attachments must be listed in increasing s (%s = %g)", path,
                          a->s);
        snprintf(path, sizeof path, "attachments.%d.position", i);
        if ((rc = check_vector(&c, path, a->position))) return rc;
        snprintf(path, sizeof path, "attachments.%d.fixed", i);
        if (a->fixed & ~(unsigned)(MF_FIX_X | MF_FIX_Y | MF_FIX_Z))
            return broken(&c, path, "%s holds an unknown direction", path);
    }
    if (m->seabed.present &&
        ((rc = check_number(&c, "seabed.z", m->seabed.z, ANY)) ||
         (rc = check_number(&c, "seabed.stiffness", m->seabed.stiffness, POSITIVE)) ||
         (rc = check_number(&c, "seabed.friction", m->seabed.friction, NONNEGATIVE))))
        return rc;
    if ((rc = check_discretization(&c, m)) ||
        (rc = check_int(&c, "analysis.steps", m->analysis.steps, 1, MF_MAX_STEPS)) ||
        (rc = check_number(&c, "analysis.tolerance", m->analysis.tolerance, POSITIVE)) ||
        (rc =
             check_int(&c, "analysis.max_iterations", m->analysis.max_iterations, 1, MF_MAX_STEPS)))
        return rc;
    if (m->analysis.initial != MF_INITIAL_AUTO && m->analysis.initial != MF_INITIAL_STRAIGHT &&
        m->analysis.initial != MF_INITIAL_CATENARY)
        return broken(&c, "analysis.initial", "analysis.initial is not auto, straight or catenary");
    if ((rc = check_stages(&c, m))) return rc;
    if (m->output.directory && !m->output.directory[0])
        return broken(&c, "output.directory", "output.directory must not be empty");
    if (m->output.samples == 1 || m->output.samples < 0)
        return broken(&c, "output.samples",
                      "output.samples must be 0 (none) or >= 2, the two ends at least (got %d)",
                      m->output.samples);
    if (m->output.samples > MF_MAX_SAMPLES)
        return broken(&c, "output.samples", "output.samples must be <= %d (got %d)", MF_MAX_SAMPLES,
                      m->output.samples);
    /* What the run keeps: every step is held in memory and written as files. */
    double recorded = m->analysis.steps;
    for (int k = 0; k < m->nstage; k++)
        recorded += m->stage[k].steps;
    if (recorded > MF_MAX_RECORDED)
        return broken(&c, "analysis.steps",
                      "the run would record %.0f steps (analysis.steps and every stage's); at "
                      "most %d: each is kept in memory and written as a CSV and a VTK file",
                      recorded, MF_MAX_RECORDED);
    double bytes = recorded * (m->disc.nodes + m->output.samples) * 9.0 * sizeof(double);
    if (bytes > MF_RECORD_BYTES)
        return broken(&c, "analysis.steps",
                      "the run would keep %.3g GB of results (%.0f steps of %d nodes and %d "
                      "samples); at most %.0f GB: fewer steps, nodes or samples",
                      bytes / 1e9, recorded, m->disc.nodes, m->output.samples,
                      MF_RECORD_BYTES / 1e9);
    return MF_OK;
}

void mf_model_scale_positions(mf_model *m, double L_old)
{
    if (!m->disc.positions || m->rod.length == L_old || !(L_old > 0)) return;
    int n = m->disc.nodes;
    for (int j = 1; j + 1 < n; j++)
        m->disc.positions[j] *= m->rod.length / L_old;
    m->disc.positions[n - 1] = m->rod.length;
}

int mf_model_validate(const mf_model *m, mf_error *err)
{
    return mf_model_check(m, err, NULL, NULL);
}

/* ---- YAML writer ------------------------------------------------------------------------------
 */

static void put_number(FILE *out, double v)
{
    char buf[40];
    format_number(buf, sizeof buf, v);
    fputs(buf, out);
}

static void put_vector(FILE *out, const double v[3])
{
    fputc('[', out);
    for (int i = 0; i < 3; i++) {
        if (i) fputs(", ", out);
        put_number(out, v[i]);
    }
    fputc(']', out);
}

/* A double-quoted YAML string of UTF-8 text (the reader only keeps valid UTF-8): quotes,
 * backslashes, control characters and the characters YAML reads as line breaks or a byte order
 * mark are escaped, so that the string reads back exactly. */
static void put_string(FILE *out, const char *s)
{
    fputc('"', out);
    const unsigned char *c = (const unsigned char *)s;
    while (*c) {
        unsigned long u = *c;
        int len = 1;
        if (u >= 0xf0 && c[1] && c[2] && c[3])
            u = (u & 0x07) << 18 | (c[1] & 0x3ful) << 12 | (c[2] & 0x3ful) << 6 | (c[3] & 0x3f),
            len = 4;
        else if (u >= 0xe0 && c[1] && c[2])
            u = (u & 0x0f) << 12 | (c[1] & 0x3ful) << 6 | (c[2] & 0x3f), len = 3;
        else if (u >= 0xc0 && c[1])
            u = (u & 0x1f) << 6 | (c[1] & 0x3f), len = 2;
        if (u == '"' || u == '\\')
            fprintf(out, "\\%c", (int)u);
        else if (u == '\n')
            fputs("\\n", out);
        else if (u == '\t')
            fputs("\\t", out);
        else if (u < 0x20 || (u >= 0x7f && u <= 0x9f) || u == 0x2028 || u == 0x2029 || u == 0xfeff)
            fprintf(out, "\\u%04lx", u);
        else
            fwrite(c, 1, (size_t)len, out);
        c += len;
    }
    fputc('"', out);
}

static void put_end(FILE *out, const char *name, const mf_end *e)
{
    fprintf(out, "  %s:\n", name);
    if (e->has_position) {
        fputs("    position: ", out);
        put_vector(out, e->position);
        fputc('\n', out);
    }
    char held[4];
    fixed_letters(e->fixed, held);
    fprintf(out, "    fixed: %s\n", held[0] ? held : "none");
    if (e->has_tangent) {
        fputs("    tangent: ", out);
        put_vector(out, e->tangent);
        fputc('\n', out);
    }
    fputs("    force: ", out);
    put_vector(out, e->force);
    fputc('\n', out);
}

int mf_model_write_yaml(const mf_model *m, FILE *out)
{
    static const char *const law[] = {"hooke", "garrett"};
    static const char *const method[] = {"lrpim", "fem", "rpim"};
    static const char *const rbf[] = {"mq", "gaussian", "tps", "log"};
    static const char *const test[] = {"hermite", "quartic"};
    static const char *const initial[] = {"auto", "straight", "catenary"};
    if (!m || !out || (unsigned)m->rod.law > 1 || (unsigned)m->disc.method > 2 ||
        (unsigned)m->disc.rbf > 3 || (unsigned)m->disc.test > 1 ||
        (unsigned)m->analysis.initial > 2)
        return -1;

    if (m->title) {
        fputs("title: ", out);
        put_string(out, m->title);
        fputc('\n', out);
    }
    fputs("rod:\n  length: ", out);
    put_number(out, m->rod.length);
    fputs("\n  EI: ", out);
    put_number(out, m->rod.EI);
    fputs("\n  EA: ", out);
    put_number(out, m->rod.EA);
    fprintf(out, "\n  stretch_law: %s\n  weight: ", law[m->rod.law]);
    put_number(out, m->rod.weight);
    fputs("\n  load:", out);
    if (m->rod.load.n == 0) {
        fputc(' ', out);
        put_vector(out, m->rod.load.uniform);
    } else {
        fputs("\n    s: [", out);
        for (int i = 0; i < m->rod.load.n; i++) {
            if (i) fputs(", ", out);
            put_number(out, m->rod.load.s[i]);
        }
        fputs("]\n    value: [", out);
        for (int i = 0; i < m->rod.load.n; i++) {
            if (i) fputs(", ", out);
            put_vector(out, m->rod.load.value[i]);
        }
        fputc(']', out);
    }
    fputs("\nends:\n", out);
    put_end(out, "start", &m->start);
    put_end(out, "end", &m->end);

    if (m->nattach > 0) {
        fputs("attachments:", out);
        for (int i = 0; i < m->nattach; i++) {
            char held[4];
            fixed_letters(m->attach[i].fixed, held);
            fputs("\n  - s: ", out);
            put_number(out, m->attach[i].s);
            fputs("\n    position: ", out);
            put_vector(out, m->attach[i].position);
            fprintf(out, "\n    fixed: %s", held[0] ? held : "none");
        }
        fputc('\n', out);
    }
    fputs("point_loads:", out);
    if (m->npoint == 0) fputs(" []", out);
    for (int i = 0; i < m->npoint; i++) {
        fputs("\n  - s: ", out);
        put_number(out, m->point[i].s);
        fputs("\n    force: ", out);
        put_vector(out, m->point[i].force);
    }
    fputc('\n', out);

    if (m->seabed.present) {
        fputs("seabed:\n  z: ", out);
        put_number(out, m->seabed.z);
        fputs("\n  stiffness: ", out);
        put_number(out, m->seabed.stiffness);
        fputs("\n  friction: ", out);
        put_number(out, m->seabed.friction);
        fputc('\n', out);
    }

    const mf_discretization *d = &m->disc;
    fprintf(out, "discretization:\n  method: %s\n  nodes: %d\n", method[d->method], d->nodes);
    if (d->positions) {
        fputs("  positions: [", out);
        for (int i = 0; i < d->nodes; i++) {
            if (i) fputs(", ", out);
            put_number(out, d->positions[i]);
        }
        fputs("]\n", out);
    }
    fputs("  support: ", out);
    put_number(out, d->support);
    fprintf(out, "\n  rbf: %s\n  shape: {alpha_c: ", rbf[d->rbf]);
    put_number(out, d->alpha_c);
    fputs(", q: ", out);
    put_number(out, d->q);
    fprintf(out, "}\n  polynomial: %d\n  gauss: %d\n  test: %s\n", d->polynomial, d->gauss,
            test[d->test]);

    fprintf(out, "analysis:\n  steps: %d\n  tolerance: ", m->analysis.steps);
    put_number(out, m->analysis.tolerance);
    fprintf(out, "\n  max_iterations: %d\n  initial: %s\n", m->analysis.max_iterations,
            initial[m->analysis.initial]);

    fputs("stages:", out);
    if (m->nstage == 0) fputs(" []", out);
    for (int k = 0; k < m->nstage; k++) {
        const mf_stage *st = &m->stage[k];
        fprintf(out, "\n  - steps: %d\n    set:", st->steps);
        if (st->nset == 0) fputs(" {}", out);
        for (int j = 0; j < st->nset; j++) {
            fputs("\n      ", out);
            put_string(out, st->set[j].path ? st->set[j].path : "");
            fputs(": ", out);
            if (st->set[j].n == 1) {
                put_number(out, st->set[j].target[0]);
            } else {
                fputc('[', out);
                for (int i = 0; i < st->set[j].n; i++) {
                    if (i) fputs(", ", out);
                    put_number(out, st->set[j].target[i]);
                }
                fputc(']', out);
            }
        }
    }
    fputs("\noutput:\n", out);
    if (m->output.directory) {
        fputs("  directory: ", out);
        put_string(out, m->output.directory);
        fputc('\n', out);
    }
    fprintf(out, "  samples: %d\n", m->output.samples);
    return ferror(out) ? -1 : 0;
}
