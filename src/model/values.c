/* Typed values of the model document's nodes (yaml.h): numbers in the YAML core schema's forms,
 * integers, vectors, names, text, held directions, and mappings of known keys, each refusal
 * worded with the value's dotted path and placed at its node. */
#include "yaml.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- reading nodes ----------------------------------------------------------------------------
 */

const char *mf_yaml_text(struct fy_node *n, size_t *len)
{
    const char *s = fy_node_get_scalar(n, len);
    if (!s) {
        *len = 0;
        return "";
    }
    return s;
}

int mf_yaml_is_null(struct fy_node *n)
{
    if (!n) return 1;
    if (!fy_node_is_scalar(n) || fy_node_is_alias(n) || fy_node_get_style(n) != FYNS_PLAIN)
        return 0;
    size_t len;
    const char *s = mf_yaml_text(n, &len);
    static const char *const spellings[] = {"", "~", "null", "Null", "NULL"};
    for (size_t i = 0; i < sizeof spellings / sizeof spellings[0]; i++)
        if (len == strlen(spellings[i]) && memcmp(s, spellings[i], len) == 0) return 1;
    return 0;
}

/* The node a value stands for: an alias's anchored node; NULL for a YAML null. */
int mf_yaml_value(mf_reader *r, struct fy_node *n, struct fy_node **out)
{
    *out = NULL;
    if (n && fy_node_is_alias(n)) {
        struct fy_node *target = fy_node_resolve_alias(n);
        if (!target) {
            size_t len;
            const char *name = mf_yaml_text(n, &len);
            return mf_yaml_fail(r, n, "alias *%.*s names no anchor before it",
                                (int)(len > 60 ? 60 : len), name);
        }
        n = target;
    }
    *out = mf_yaml_is_null(n) ? NULL : n;
    return MF_OK;
}

/* Text from the file shown in a message: at most about 40 bytes, control characters as '?'. */
const char *mf_yaml_shown(const char *s, size_t len, char *buf, size_t size)
{
    size_t n = len < 40 ? len : 40;
    while (n > 0 && n < len && ((unsigned char)s[n] & 0xc0) == 0x80)
        n--; /* whole characters only */
    if (n > size - 4) n = size - 4;
    for (size_t i = 0; i < n; i++) {
        char ch = s[i];
        if ((unsigned char)ch < 0x20 || ch == 0x7f) ch = '?';
        buf[i] = ch;
    }
    if (n < len)
        memcpy(buf + n, "...", 4);
    else
        buf[n] = 0;
    return buf;
}

/* What a node is, for "(got ...)": null, a mapping, a list of N, or the scalar in quotes. */
const char *mf_yaml_describe(struct fy_node *n, char *buf, size_t size)
{
    if (!n || mf_yaml_is_null(n)) return "null";
    if (fy_node_is_alias(n)) return "an alias";
    if (fy_node_is_mapping(n)) return "a mapping";
    if (fy_node_is_sequence(n)) {
        int count = fy_node_sequence_item_count(n);
        snprintf(buf, size, "a list of %d", count);
        return buf;
    }
    char inner[64];
    size_t len;
    const char *s = mf_yaml_text(n, &len);
    snprintf(buf, size, "'%s'", mf_yaml_shown(s, len, inner, sizeof inner));
    return buf;
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

/* A YAML number (the core schema's decimal forms, .inf and .nan in their spellings): 0 with
 * *value; 1 when it is too large for a double; -1 when the text is not a number. */
static int parse_number(const char *s, size_t len, double *value)
{
    char buf[400];
    if (len == 0 || len >= sizeof buf) return -1;
    memcpy(buf, s, len);
    buf[len] = 0;
    const char *p = buf;
    int negative = 0;
    if (*p == '+' || *p == '-') negative = *p++ == '-';
    if (strcmp(p, ".inf") == 0 || strcmp(p, ".Inf") == 0 || strcmp(p, ".INF") == 0) {
        *value = negative ? -INFINITY : INFINITY;
        return 0;
    }
    if (p == buf && (strcmp(p, ".nan") == 0 || strcmp(p, ".NaN") == 0 || strcmp(p, ".NAN") == 0)) {
        *value = NAN;
        return 0;
    }
    size_t digits = 0;
    while (is_digit(*p))
        p++, digits++;
    if (*p == '.')
        for (p++; is_digit(*p); p++)
            digits++;
    if (digits == 0) return -1;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!is_digit(*p)) return -1;
        while (is_digit(*p))
            p++;
    }
    if (*p) return -1;
    char point = mf_locale_point(); /* libfyaml hands over the text as written */
    if (point != '.')
        for (char *c = buf; *c; c++)
            if (*c == '.') *c = point;
    errno = 0;
    double v = strtod(buf, NULL);
    if (errno == ERANGE && isinf(v)) return 1;
    *value = v; /* an underflow is a number too small to matter: 0 or subnormal */
    return 0;
}

int mf_yaml_number(mf_reader *r, struct fy_node *n, const char *path, int allow_inf, double *out)
{
    struct fy_node *v;
    char got[96];
    int rc = mf_yaml_value(r, n, &v);
    if (rc) return rc;
    if (!v) return mf_yaml_fail(r, n, "%s must be a number (got null)", path);
    if (!fy_node_is_scalar(v))
        return mf_yaml_fail(r, v, "%s must be a number (got %s)", path,
                            mf_yaml_describe(v, got, sizeof got));
    size_t len;
    const char *s = mf_yaml_text(v, &len);
    double x = 0;
    switch (parse_number(s, len, &x)) {
    case 1:
        return mf_yaml_fail(r, v, "%s is out of range (got %s)", path,
                            mf_yaml_shown(s, len, got, sizeof got));
    case -1:
        return mf_yaml_fail(r, v, "%s must be a number (got %s)", path,
                            mf_yaml_describe(v, got, sizeof got));
    default:
        break;
    }
    if (isnan(x))
        return mf_yaml_fail(r, v,
                            allow_inf ? "%s must be a number or .inf (got .nan)"
                                      : "%s must be finite (got .nan)",
                            path);
    if (isinf(x) && !allow_inf)
        return mf_yaml_fail(r, v, "%s must be finite (got %s)", path,
                            mf_yaml_shown(s, len, got, sizeof got));
    *out = x;
    return MF_OK;
}

/* A whole number, as a double (it may be far outside an int). */
int mf_yaml_integral(mf_reader *r, struct fy_node *n, const char *path, double *out)
{
    int rc = mf_yaml_number(r, n, path, MF_FINITE, out);
    if (rc == MF_OK && *out != floor(*out)) {
        char got[64];
        size_t len;
        struct fy_node *v;
        mf_yaml_value(r, n, &v);
        const char *s = mf_yaml_text(v, &len);
        return mf_yaml_fail(r, v, "%s must be an integer (got %s)", path,
                            mf_yaml_shown(s, len, got, sizeof got));
    }
    return rc;
}

int mf_yaml_int(mf_reader *r, struct fy_node *n, const char *path, int lo, int hi, int *out)
{
    double v;
    int rc = mf_yaml_integral(r, n, path, &v);
    if (rc) return rc;
    struct fy_node *at;
    mf_yaml_value(r, n, &at);
    size_t len;
    char got[64];
    const char *s = mf_yaml_text(at, &len);
    if (v < lo)
        return mf_yaml_fail(r, at, "%s must be >= %d (got %s)", path, lo,
                            mf_yaml_shown(s, len, got, sizeof got));
    if (v > hi)
        return mf_yaml_fail(r, at, "%s must be <= %d (got %s)", path, hi,
                            mf_yaml_shown(s, len, got, sizeof got));
    *out = (int)v;
    return MF_OK;
}

/* A list of exactly `count` finite numbers (a vector, a body's pose). */
int mf_yaml_numbers(mf_reader *r, struct fy_node *n, const char *path, int count, double *out)
{
    struct fy_node *v;
    char got[96];
    int rc = mf_yaml_value(r, n, &v);
    if (rc) return rc;
    if (!v || !fy_node_is_sequence(v) || fy_node_sequence_item_count(v) != count)
        return mf_yaml_fail(r, v ? v : n, "%s must be a list of %d numbers (got %s)", path, count,
                            mf_yaml_describe(v, got, sizeof got));
    void *it = NULL;
    struct fy_node *item;
    char item_path[160];
    for (int i = 0; i < count && (item = fy_node_sequence_iterate(v, &it)); i++) {
        snprintf(item_path, sizeof item_path, "%s.%d", path, i);
        if ((rc = mf_yaml_number(r, item, item_path, MF_FINITE, &out[i]))) return rc;
    }
    return MF_OK;
}

int mf_yaml_vec3(mf_reader *r, struct fy_node *n, const char *path, double out[3])
{
    return mf_yaml_numbers(r, n, path, 3, out);
}

/* A text value (a number is taken as its text). */
int mf_yaml_string(mf_reader *r, struct fy_node *n, const char *path, char **out)
{
    struct fy_node *v;
    char got[96];
    int rc = mf_yaml_value(r, n, &v);
    if (rc) return rc;
    if (!v || !fy_node_is_scalar(v))
        return mf_yaml_fail(r, v ? v : n, "%s must be a string (got %s)", path,
                            mf_yaml_describe(v, got, sizeof got));
    size_t len;
    const char *s = mf_yaml_text(v, &len);
    if (memchr(s, 0, len)) return mf_yaml_fail(r, v, "%s must not hold a NUL character", path);
    if (!mf_utf8_valid(s, len)) return mf_yaml_fail(r, v, "%s is not valid UTF-8 text", path);
    char *copy = malloc(len + 1);
    if (!copy) return mf_yaml_nomem(r);
    memcpy(copy, s, len);
    copy[len] = 0;
    free(*out);
    *out = copy;
    return MF_OK;
}

/* One of a few names: stores its index. */
int mf_yaml_choice(mf_reader *r, struct fy_node *n, const char *path, const char *const *names,
                   int count, int *out)
{
    struct fy_node *v;
    int rc = mf_yaml_value(r, n, &v);
    if (rc) return rc;
    if (v && fy_node_is_scalar(v)) {
        size_t len;
        const char *s = mf_yaml_text(v, &len);
        for (int i = 0; i < count; i++)
            if (len == strlen(names[i]) && memcmp(s, names[i], len) == 0) return *out = i, MF_OK;
    }
    char list[200] = "", got[96];
    for (int i = 0; i < count; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", names[i],
                 i + 2 < count   ? ", "
                 : i + 1 < count ? " or "
                                 : "");
    return mf_yaml_fail(r, v ? v : n, "%s must be %s%s (got %s)", path, count > 2 ? "one of " : "",
                        list, mf_yaml_describe(v, got, sizeof got));
}

int mf_yaml_need_mapping(mf_reader *r, struct fy_node *v, const char *path, const char *what)
{
    char got[96];
    if (fy_node_is_mapping(v)) return MF_OK;
    return mf_yaml_fail(r, v, "%s must be %s (got %s)", path, what,
                        mf_yaml_describe(v, got, sizeof got));
}

int mf_yaml_need_list(mf_reader *r, struct fy_node *v, const char *path, const char *what)
{
    char got[96];
    if (fy_node_is_sequence(v)) return MF_OK;
    return mf_yaml_fail(r, v, "%s must be %s (got %s)", path, what,
                        mf_yaml_describe(v, got, sizeof got));
}

/* ---- mappings of known keys -------------------------------------------------------------------
 */

static int lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

/* Edit distance with transpositions, ignoring case (for "did you mean"). */
static int distance(const char *a, size_t na, const char *b, size_t nb)
{
    int d[33][33];
    if (na > 32 || nb > 32) return 99;
    for (size_t i = 0; i <= na; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        for (size_t j = 1; j <= nb; j++) {
            int cost = lower(a[i - 1]) != lower(b[j - 1]);
            int best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < best) best = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1]) && d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    }
    return d[na][nb];
}

static const char *in_section(const char *section, char *buf, size_t size)
{
    if (!section[0]) return "at the top level";
    snprintf(buf, size, "in %s", section);
    return buf;
}

/* Reads a mapping whose keys must be among `keys`: out[i] gets key i's nodes. Unknown and
 * duplicate keys are errors, at the offending key. */
int mf_yaml_fields(mf_reader *r, struct fy_node *map, const char *section, const char *const *keys,
                   int nkeys, mf_yaml_field *out)
{
    char where[96], name[96], got[96];
    for (int i = 0; i < nkeys; i++)
        out[i].key = out[i].value = NULL;
    void *it = NULL;
    struct fy_node_pair *pair;
    while ((pair = fy_node_mapping_iterate(map, &it))) {
        struct fy_node *key, *value;
        int rc = mf_yaml_value(r, fy_node_pair_key(pair), &key);
        if (rc) return rc;
        if (!key || !fy_node_is_scalar(key))
            return mf_yaml_fail(
                r, key ? key : fy_node_pair_key(pair), "a key %s must be a name (got %s)",
                in_section(section, where, sizeof where), mf_yaml_describe(key, got, sizeof got));
        size_t len;
        const char *s = mf_yaml_text(key, &len);
        int found = -1;
        for (int i = 0; i < nkeys && found < 0; i++)
            if (len == strlen(keys[i]) && memcmp(s, keys[i], len) == 0) found = i;
        if (found < 0) {
            int best = -1, best_d = 3;
            for (int i = 0; i < nkeys; i++) {
                int d = distance(s, len, keys[i], strlen(keys[i]));
                if (d < best_d && d < (int)strlen(keys[i])) {
                    best_d = d;
                    best = i;
                }
            }
            char hint[96] = "";
            if (best >= 0) snprintf(hint, sizeof hint, " (did you mean '%s'?)", keys[best]);
            return mf_yaml_fail(r, key, "unknown key '%s' %s%s",
                                mf_yaml_shown(s, len, name, sizeof name),
                                in_section(section, where, sizeof where), hint);
        }
        if (out[found].key) {
            const mf_origin *first = mf_yaml_origin(out[found].key);
            char at[48] = "";
            if (first && first->set < 0 && first->line > 0)
                snprintf(at, sizeof at, " (first given at %d:%d)", first->line, first->col);
            return mf_yaml_fail(r, key, "duplicate key '%s' %s%s", keys[found],
                                in_section(section, where, sizeof where), at);
        }
        if ((rc = mf_yaml_value(r, fy_node_pair_value(pair), &value))) return rc;
        out[found].key = key;
        out[found].value = value;
    }
    return MF_OK;
}

int mf_yaml_missing(mf_reader *r, struct fy_node *map, const mf_yaml_field *f, const char *section,
                    const char *key)
{
    char where[96];
    if (f->key)
        return mf_yaml_fail(r, f->key, "%s%s%s has no value", section, section[0] ? "." : "", key);
    return mf_yaml_fail(r, map, "missing required key '%s' %s", key,
                        in_section(section, where, sizeof where));
}

int mf_yaml_fixed(mf_reader *r, struct fy_node *v, const char *path, unsigned *fixed)
{
    char got[96];
    if (fy_node_is_scalar(v)) {
        size_t len;
        const char *s = mf_yaml_text(v, &len);
        unsigned bits = 0;
        size_t i = 0;
        if (len == 4 && memcmp(s, "none", 4) == 0) return *fixed = 0, MF_OK;
        for (; i < len; i++) {
            unsigned bit = s[i] == 'x'   ? MF_FIX_X
                           : s[i] == 'y' ? MF_FIX_Y
                           : s[i] == 'z' ? MF_FIX_Z
                                         : 0;
            if (!bit || (bits & bit)) break;
            bits |= bit;
        }
        if (len > 0 && i == len) return *fixed = bits, MF_OK;
    }
    return mf_yaml_fail(r, v, "%s must be none or letters of x, y, z, each at most once (got %s)",
                        path, mf_yaml_describe(v, got, sizeof got));
}

/* A direction of unit length; one that is already unit to rounding stays as it is, so that a
 * written model reads back to the same bits. */
int mf_yaml_direction(mf_reader *r, struct fy_node *v, const char *path, double t[3])
{
    int rc = mf_yaml_vec3(r, v, path, t);
    if (rc) return rc;
    double scale = fmax(fabs(t[0]), fmax(fabs(t[1]), fabs(t[2])));
    if (scale == 0) return mf_yaml_fail(r, v, "%s must not be zero: it is a direction", path);
    double u[3] = {t[0] / scale, t[1] / scale, t[2] / scale};
    double norm = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double length = norm * scale;
    if (fabs(length - 1.0) <= 4 * 2.220446049250313e-16) return MF_OK;
    for (int i = 0; i < 3; i++)
        t[i] = u[i] / norm;
    return MF_OK;
}
