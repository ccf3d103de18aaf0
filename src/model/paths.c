/* Dotted paths of the model file ("point_loads.0.force", "rod.segments.2.length"): the key a path
 * names in the table (schema.c), the value it addresses in a model, the numeric keys a stage
 * moves (mf_model_numeric), and every key's pattern (mf_schema_each). */
#include "schema.h"

#include <stdlib.h>
#include <string.h>

/* ---- dotted paths -----------------------------------------------------------------------------
 */

/* The part of path up to its next dot; *rest after the dot, or NULL at the last part. */
static size_t part(const char *path, size_t len, const char **rest)
{
    const char *dot = memchr(path, '.', len);
    *rest = dot ? dot + 1 : NULL;
    return dot ? (size_t)(dot - path) : len;
}

/* Walks a dotted path through the table and, when model is not NULL, through the model: the key
 * it names (NULL if none) and, in *base, the struct of the key's section (NULL when the model
 * does not hold it: an absent section, key or list item). */
static const mf_key *walk(const mf_schema *s, const char *path, size_t len, void *model,
                          void **base)
{
    const char *p = path, *end = path + len;
    void *at = model;
    for (;;) {
        const char *rest;
        const mf_key *k = mf_schema_key_named(s, p, part(p, (size_t)(end - p), &rest));
        if (at && (!mf_present(at, s->present) || (k && !mf_key_present(k, at)))) at = NULL;
        if (!k || !rest) {
            *base = at;
            return k;
        }
        if (k->kind == MF_KEY_SECTION) {
            p = rest;
            if (at) at = mf_at(at, k->offset);
        } else if (k->kind == MF_KEY_LIST || k->kind == MF_KEY_MAP) {
            size_t n = part(rest, (size_t)(end - rest), &p);
            int i = k->kind == MF_KEY_LIST ? mf_path_index(rest, n) : 0, items = 0;
            char *first = at ? mf_items(k, at, &items) : NULL;
            if (i < 0 || !p) return NULL;
            if (k->kind == MF_KEY_MAP) /* the item of that name */
                for (i = 0; i < items && first; i++) {
                    const char *name = *(char *const *)mf_at_c(first + (size_t)i * k->sub->size,
                                                               k->sub->name_offset - 1);
                    if (name && strlen(name) == n && memcmp(name, rest, n) == 0) break;
                }
            at = i < items && first ? first + (size_t)i * k->sub->size : NULL;
        } else {
            return NULL;
        }
        s = k->sub;
    }
}

const mf_key *mf_schema_find(const char *path, size_t len)
{
    void *base;
    return path ? walk(&mf_model_schema, path, len, NULL, &base) : NULL;
}

void *mf_schema_at(const mf_schema *s, void *base, const char *path, const mf_key **key)
{
    void *section = NULL;
    const mf_key *k = base && path ? walk(s, path, strlen(path), base, &section) : NULL;
    if (key) *key = section ? k : NULL;
    return k && section ? mf_at(section, k->offset) : NULL;
}

void *mf_schema_value(mf_model *m, const char *path, const mf_key **key)
{
    return mf_schema_at(&mf_model_schema, m, path, key);
}

double *mf_model_numeric(mf_model *m, const char *path, int *count)
{
    int n = 0;
    const mf_key *k;
    double *found = mf_schema_value(m, path, &k);
    if (found && (k->flags & MF_KEY_STAGE)) {
        if (k->hooks && k->hooks->numeric) /* first: it may say a vector is not numeric now */
            n = k->hooks->numeric(k, (char *)found - k->offset, &found);
        else if (k->kind == MF_KEY_NUMBER)
            n = 1;
        else if (k->kind == MF_KEY_VECTOR3 || k->kind == MF_KEY_DIRECTION)
            n = 3;
    }
    if (n == 0) found = NULL;
    if (count) *count = n;
    return found;
}

static int each_key(const mf_schema *s, const char *path,
                    void (*fn)(void *ctx, const char *pattern, const mf_key *k), void *ctx)
{
    int n = 0;
    char pattern[160];
    for (int i = 0; i < s->nkeys; i++) {
        const mf_key *k = &s->keys[i];
        mf_schema_join(pattern, sizeof pattern, path, k->name);
        fn(ctx, pattern, k);
        n++;
        if (k->kind == MF_KEY_LIST || k->kind == MF_KEY_MAP) {
            size_t len = strlen(pattern);
            snprintf(pattern + len, sizeof pattern - len, ".*");
        }
        if (k->sub) n += each_key(k->sub, pattern, fn, ctx);
    }
    return n;
}

int mf_schema_each(void (*fn)(void *ctx, const char *pattern, const mf_key *k), void *ctx)
{
    return each_key(&mf_model_schema, "", fn, ctx);
}

