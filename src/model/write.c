/* The writer of `mfrod check` (mf_model_write_yaml): the resolved model as YAML, walked from the
 * key table (schema.c) with each number in the shortest text that reads back to its bits. */
#include "schema.h"

#include <locale.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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
void mf_format_number(char *buf, size_t size, double v)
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

void mf_put_number(FILE *out, double v)
{
    char buf[40];
    mf_format_number(buf, sizeof buf, v);
    fputs(buf, out);
}

void mf_put_numbers(FILE *out, const double *v, int n)
{
    fputc('[', out);
    for (int i = 0; i < n; i++) {
        if (i) fputs(", ", out);
        mf_put_number(out, v[i]);
    }
    fputc(']', out);
}

void mf_put_vector(FILE *out, const double v[3])
{
    mf_put_numbers(out, v, 3);
}

/* A double-quoted YAML string of UTF-8 text (the reader only keeps valid UTF-8): quotes,
 * backslashes, control characters and the characters YAML reads as line breaks or a byte order
 * mark are escaped, so that the string reads back exactly. */
void mf_put_string(FILE *out, const char *s)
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

/* ---- writing ----------------------------------------------------------------------------------
 */

void mf_fixed_letters(unsigned fixed, char out[4])
{
    int k = 0;
    if (fixed & MF_FIX_X) out[k++] = 'x';
    if (fixed & MF_FIX_Y) out[k++] = 'y';
    if (fixed & MF_FIX_Z) out[k++] = 'z';
    out[k] = 0;
}

/* Whether every enum of the struct names one of its names: the writer writes nothing otherwise. */
int mf_schema_writable(const mf_schema *s, const void *base)
{
    for (int i = 0; i < s->nkeys; i++) {
        const mf_key *k = &s->keys[i];
        const void *p = mf_at_c(base, k->offset);
        if (k->kind == MF_KEY_ENUM && (unsigned)*(const int *)p >= (unsigned)k->nnames) return 0;
        if (k->kind == MF_KEY_SECTION && !mf_schema_writable(k->sub, p)) return 0;
    }
    return 1;
}

static void write_section(FILE *out, const mf_schema *s, const void *base, int indent, int dash);

/* A scalar or a vector of kind k; 0 when k is not one. */
static int write_value(FILE *out, const mf_key *k, const void *p)
{
    char held[4];
    switch (k->kind) {
    case MF_KEY_NUMBER:
        mf_put_number(out, *(const double *)p);
        return 1;
    case MF_KEY_INTEGER:
        fprintf(out, "%d", *(const int *)p);
        return 1;
    case MF_KEY_VECTOR3:
    case MF_KEY_DIRECTION:
        mf_put_vector(out, p);
        return 1;
    case MF_KEY_FIXED:
        mf_fixed_letters(*(const unsigned *)p, held);
        fputs(held[0] ? held : "none", out);
        return 1;
    case MF_KEY_ENUM:
        fputs(k->names[*(const int *)p], out);
        return 1;
    case MF_KEY_STRING:
        mf_put_string(out, *(const char *const *)p);
        return 1;
    default:
        return 0;
    }
}

/* A section on one line: {alpha_c: 2.5, q: 1.5}. */
static void write_flow(FILE *out, const mf_schema *s, const void *base)
{
    fputc('{', out);
    for (int i = 0, n = 0; i < s->nkeys; i++) {
        if (!mf_present(base, s->keys[i].present)) continue;
        fprintf(out, "%s%s: ", n++ ? ", " : "", s->keys[i].name);
        write_value(out, &s->keys[i], mf_at_c(base, s->keys[i].offset));
    }
    fputc('}', out);
}

/* A map item's name: plain when it is a simple name that YAML reads as text, else in quotes. */
static void write_name(FILE *out, const char *name)
{
    int plain = ((name[0] >= 'a' && name[0] <= 'z') || (name[0] >= 'A' && name[0] <= 'Z') ||
                 name[0] == '_') &&
                strcmp(name, "null") != 0 && strcmp(name, "Null") != 0 && strcmp(name, "NULL") != 0;
    for (const char *c = name; *c && plain; c++)
        plain = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
                *c == '_' || *c == '-';
    if (plain)
        fputs(name, out);
    else
        mf_put_string(out, name);
}

/* Writes key k at indent; *dash: its line starts a list item ("- " in the last two columns). */
static void write_key(FILE *out, const mf_key *k, const void *base, int indent, int *dash)
{
    const void *p = mf_at_c(base, k->offset);
    char pad[64];
    int width = indent < (int)sizeof pad - 1 ? indent : (int)sizeof pad - 1;
    memset(pad, ' ', (size_t)width);
    pad[width] = 0;
    if (*dash && width >= 2) pad[width - 2] = '-';
    if (!mf_key_present(k, base)) return;
    if (k->hooks && k->hooks->write) {
        if (k->hooks->write(out, k, base, pad, indent)) *dash = 0;
        return;
    }
    if (k->kind == MF_KEY_STRING && !*(const char *const *)p) return;
    if (k->kind == MF_KEY_SECTION && !mf_present(p, k->sub->present)) return;
    int items = 0;
    int many = k->kind == MF_KEY_LIST || k->kind == MF_KEY_MAP;
    const char *list = many ? mf_items(k, base, &items) : NULL;
    if (many && items == 0 && (k->flags & MF_KEY_OMIT_EMPTY)) return;
    fprintf(out, "%s%s:", pad, k->name);
    *dash = 0;
    if (k->kind == MF_KEY_SECTION && (k->flags & MF_KEY_FLOW)) {
        fputc(' ', out);
        write_flow(out, k->sub, p);
        fputc('\n', out);
    } else if (k->kind == MF_KEY_SECTION) {
        fputc('\n', out);
        write_section(out, k->sub, p, indent + 2, 0);
    } else if (k->kind == MF_KEY_MAP) {
        fputs(items == 0 ? " {}\n" : "\n", out);
        for (int i = 0; i < items && list; i++) {
            const char *item = list + (size_t)i * k->sub->size;
            fprintf(out, "%*s", indent + 2, "");
            write_name(out, *(char *const *)mf_at_c(item, k->sub->name_offset - 1));
            fputs(":\n", out);
            write_section(out, k->sub, item, indent + 4, 0);
        }
    } else if (k->kind == MF_KEY_LIST) {
        fputs(items == 0 ? " []\n" : "\n", out);
        for (int i = 0; i < items && list; i++)
            write_section(out, k->sub, list + (size_t)i * k->sub->size, indent + 4, 1);
    } else {
        fputc(' ', out);
        write_value(out, k, p);
        fputc('\n', out);
    }
}

static void write_section(FILE *out, const mf_schema *s, const void *base, int indent, int dash)
{
    int last_pass = 0;
    for (int i = 0; i < s->nkeys; i++)
        if (s->keys[i].write_pass > last_pass) last_pass = s->keys[i].write_pass;
    for (int pass = 0; pass <= last_pass; pass++)
        for (int i = 0; i < s->nkeys; i++)
            if (s->keys[i].write_pass == pass) write_key(out, &s->keys[i], base, indent, &dash);
}

void mf_schema_write(FILE *out, const mf_schema *s, const void *base, int indent)
{
    write_section(out, s, base, indent, 0);
}

int mf_model_write_yaml(const mf_model *m, FILE *out)
{
    if (!m || !out || !mf_schema_writable(&mf_model_schema, m)) return MF_EINTERNAL;
    mf_schema_write(out, &mf_model_schema, m, 0);
    return ferror(out) ? MF_EIO : MF_OK;
}
