/* Private to src/model: the libfyaml document of a model file with the source place of every node
 * (yaml.c), the typed values read from its nodes with their messages (values.c), and the --set
 * grafts on it (set.c). The schema (schema.c) walks it; nothing outside src/model sees libfyaml. */
#ifndef MF_MODEL_YAML_H
#define MF_MODEL_YAML_H

#include "model.h"

#include <libfyaml.h>

#include <stddef.h>

#if defined(__GNUC__)
#define MF_PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define MF_PRINTF_LIKE(f, a)
#endif

/* Where a node came from; libfyaml 0.7.12 keeps no public place for mappings and lists, so the
 * composer records one for every node in the node's meta pointer. */
typedef struct {
    int line, col; /* 1-based; 0 when unknown */
    int set;       /* the --set that made the node, or -1 for the model file */
} mf_origin;

typedef struct mf_origin_block mf_origin_block;

typedef struct {
    const char *name; /* the model's name in diagnostics */
    int nset;
    const char *const *sets;
    struct fy_document *fyd;
    struct fy_diag *diag; /* collects libfyaml's errors instead of printing them */
    mf_origin_block *origins;
    mf_error *err;
    char printed[160]; /* the first error libfyaml prints instead of collecting it */
} mf_reader;

/* ---- yaml.c: the document and its places ---- */
int mf_yaml_open(mf_reader *r, const char *name, int nset, const char *const *sets, mf_error *err);
void mf_yaml_close(mf_reader *r);
int mf_yaml_mark(mf_reader *r, struct fy_node *n, int line, int col, int set);
const mf_origin *mf_yaml_origin(struct fy_node *n);
mf_loc mf_yaml_loc(struct fy_node *n);
int mf_yaml_at_set(mf_reader *r, int set, const char *message);
int mf_yaml_at_node(mf_reader *r, struct fy_node *n, const char *message);
int mf_yaml_fail(mf_reader *r, struct fy_node *n, const char *fmt, ...) MF_PRINTF_LIKE(3, 4);
int mf_yaml_set_fail(mf_reader *r, int set, const char *fmt, ...) MF_PRINTF_LIKE(3, 4);
int mf_yaml_nomem(mf_reader *r);
size_t mf_utf8_length(const unsigned char *s, size_t avail);
int mf_utf8_valid(const char *s, size_t len);
/* Screens text (UTF-8, no NUL, flow nesting) before libfyaml sees it; set < 0: the model file. */
int mf_yaml_screen(mf_reader *r, const char *text, size_t len, int set);
/* Composes the one document of text into r->fyd; *rootp NULL when it holds none. */
int mf_yaml_compose(mf_reader *r, const char *text, size_t len, int set, struct fy_node **rootp);
/* A list index as written in a path: decimal digits, no sign, no leading zero; -1 otherwise. */
int mf_path_index(const char *s, size_t len);
struct fy_node_pair *mf_yaml_find_pair(struct fy_node *map, const char *name, size_t len);
struct fy_node *mf_yaml_item_at(struct fy_node *list, int index);
/* The deepest node of the document along a dotted path ("point_loads.2.s"). */
struct fy_node *mf_yaml_find_path(mf_reader *r, const char *path);
/* An mf_model_locate_fn: gives err the place of path in the document. */
void mf_yaml_locate(void *ctx, const char *path, mf_error *err);

/* ---- values.c: typed values of nodes, each refusal with its place ---- */
enum { MF_FINITE = 0, MF_INF_ALLOWED = 1 };

typedef struct {
    struct fy_node *key;   /* NULL when the key is absent */
    struct fy_node *value; /* NULL when absent or null; an alias resolved */
} mf_yaml_field;

const char *mf_yaml_text(struct fy_node *n, size_t *len);
int mf_yaml_is_null(struct fy_node *n);
int mf_yaml_value(mf_reader *r, struct fy_node *n, struct fy_node **out);
const char *mf_yaml_shown(const char *s, size_t len, char *buf, size_t size);
const char *mf_yaml_describe(struct fy_node *n, char *buf, size_t size);
int mf_yaml_number(mf_reader *r, struct fy_node *n, const char *path, int allow_inf, double *out);
int mf_yaml_integral(mf_reader *r, struct fy_node *n, const char *path, double *out);
int mf_yaml_int(mf_reader *r, struct fy_node *n, const char *path, int lo, int hi, int *out);
int mf_yaml_vec3(mf_reader *r, struct fy_node *n, const char *path, double out[3]);
int mf_yaml_numbers(mf_reader *r, struct fy_node *n, const char *path, int count, double *out);
int mf_yaml_string(mf_reader *r, struct fy_node *n, const char *path, char **out);
int mf_yaml_choice(mf_reader *r, struct fy_node *n, const char *path, const char *const *names,
                   int count, int *out);
int mf_yaml_fixed(mf_reader *r, struct fy_node *v, const char *path, unsigned *fixed);
int mf_yaml_direction(mf_reader *r, struct fy_node *v, const char *path, double t[3]);
int mf_yaml_need_mapping(mf_reader *r, struct fy_node *v, const char *path, const char *what);
int mf_yaml_need_list(mf_reader *r, struct fy_node *v, const char *path, const char *what);
/* Reads a mapping whose keys must be among `keys`: out[i] gets key i's nodes. Unknown and
 * duplicate keys are errors, at the offending key. */
int mf_yaml_fields(mf_reader *r, struct fy_node *map, const char *section, const char *const *keys,
                   int nkeys, mf_yaml_field *out);
int mf_yaml_missing(mf_reader *r, struct fy_node *map, const mf_yaml_field *f, const char *section,
                    const char *key);

/* ---- set.c ---- */
/* One --set KEY=VALUE (number `set`), grafted on the document. */
int mf_yaml_apply_set(mf_reader *r, int set);

#endif
