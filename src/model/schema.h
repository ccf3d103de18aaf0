/* Private to src/model: the model file's one key table. Each key is a row (its name, kind, place in
 * mf_model, default, range, whether a stage may move it); sections, lists and named mappings hold a
 * sub-table. Reading, defaults, validation, dotted paths, --set and `mfrod check` all walk it. */
#ifndef MF_MODEL_SCHEMA_H
#define MF_MODEL_SCHEMA_H

#include "model.h"
#include "yaml.h"

#include <stddef.h>
#include <stdio.h>

typedef enum {
    MF_KEY_NUMBER,    /* double */
    MF_KEY_INTEGER,   /* int, within lo .. hi */
    MF_KEY_VECTOR3,   /* double[3] */
    MF_KEY_DIRECTION, /* double[3], made unit length when read, never zero */
    MF_KEY_FIXED,     /* unsigned MF_FIX_* bits, written as letters of x, y, z or none */
    MF_KEY_ENUM,      /* int: the index of one of `names` */
    MF_KEY_STRING,    /* char *, NULL when not given */
    MF_KEY_SECTION,   /* a mapping of the keys of `sub`, a struct at `offset` */
    MF_KEY_LIST,      /* a list of mappings of `sub`: an array pointer at `offset`, its length at
                         `count` (int), items of sub->size bytes */
    MF_KEY_MAP,       /* a mapping of names to mappings of `sub` (points, bodies of a system): as a
                         list, with each item's name at sub->name_offset */
    MF_KEY_CUSTOM     /* read, checked and written by its hooks only */
} mf_key_kind;

/* Rules of a number (both readers and mf_model_check apply them). */
enum { MF_RANGE_ANY = 0, MF_RANGE_POSITIVE, MF_RANGE_NONNEGATIVE };

enum {
    MF_KEY_REQUIRED = 1 << 0,   /* missing is an error */
    MF_KEY_INF = 1 << 1,        /* a number that may be .inf */
    MF_KEY_STAGE = 1 << 2,      /* numeric, and a stage may move it (mf_model_numeric finds it) */
    MF_KEY_FLOW = 1 << 3,       /* a section written on one line: {alpha_c: 2.5, q: 1.5} */
    MF_KEY_OMIT_EMPTY = 1 << 4, /* a list not written at all when empty (else `key: []`) */
    MF_KEY_DOTTED = 1 << 5,     /* a mapping whose keys are dotted paths: --set takes the rest of
                                   its key as one key (stages.N.set.rod.length) */
    MF_KEY_ONE_LINE = 1 << 6    /* a key of an mf_model that a system does not have (rod, ends,
                                   point_loads, attachments: each line has its own) */
};

typedef struct mf_key mf_key;
typedef struct mf_schema mf_schema;
typedef struct mf_checker mf_checker;

/* Validation: where the rules report (mf_model_check's arguments) and what they look at. */
struct mf_checker {
    mf_error *err;
    mf_model_locate_fn locate;
    void *ctx;
    const char *source;
    const mf_model *m; /* the whole model, for rules that span sections */
    int item;          /* the index of the innermost list item being checked */
};

/* Hooks of a key whose reading, rule or writing is not its kind's alone. A hook is given the
 * struct of the key's section (`base`), the key's dotted path and its section's path. */
typedef struct {
    /* reads the node (not null) into base; m is the model read so far */
    int (*read)(mf_reader *r, struct fy_node *v, const char *path, void *base, mf_model *m);
    /* checks the value in place of its kind's generic check (it may call mf_check_*) */
    int (*check)(const mf_checker *c, const char *section, const char *path, const void *base);
    /* writes the whole key after `pad` (name included), or nothing; returns whether it wrote;
       `indent` is the key's indentation, for what goes below it */
    int (*write)(FILE *out, const mf_key *k, const void *base, const char *pad, int indent);
    /* the doubles of a numeric key that is not a plain number or vector: their count (0 when
       not numeric now) and, in *values, their address */
    int (*numeric)(const mf_key *k, void *base, double **values);
    /* replaces what the key owns in `to`, a shallow copy of `from`, by copies (NULL on failure,
       setting *failed); frees what it owns */
    void (*copy)(const mf_key *k, void *to, const void *from, int *failed);
    void (*free)(const mf_key *k, void *base);
} mf_key_hooks;

struct mf_key {
    const char *name;
    const char *const *names;  /* enums: the names, by value */
    const mf_schema *sub;      /* sections, lists and maps */
    const char *what;          /* lists and maps: what an item is ("a list of {s, force}") */
    const mf_key_hooks *hooks; /* NULL: its kind's reading, check and writing */
    size_t offset;             /* of the value in its section's struct */
    size_t present; /* 1 + offset of an int set to 1 when the key is given (has_position); 0: none.
                       A key that is not present is neither checked, written nor numeric. */
    size_t count;   /* lists and maps: offset of their int count */
    double def;     /* default of a number, an integer, an enum or a FIXED */
    mf_key_kind kind;
    unsigned flags; /* MF_KEY_* */
    int pass;       /* keys are checked in table order, read in increasing pass (a key that
                       needs another read first comes later) and written in increasing
                       write_pass (the order of `mfrod check`) */
    int write_pass;
    int range;     /* numbers: MF_RANGE_* */
    int lo, hi;    /* integers: the range */
    int nnames;    /* enums: how many names */
    int max_items; /* lists and maps: at most this many (0: no limit) */
};

struct mf_schema {
    const char *what; /* "of length, EA, ..." or "{s, force}": a mapping's description; NULL for
                         the top level (the reader words its own) */
    const mf_key *keys;
    size_t size;        /* of the struct (list items) */
    size_t loc;         /* 1 + offset of the mf_loc of the section's mapping; 0: none */
    size_t present;     /* 1 + offset of an int set to 1 when the section is given; 0: none */
    size_t name_offset; /* maps: 1 + offset of the item's char * name; 0: none */
    /* before its keys are read (base holds the defaults) */
    void (*prepare)(void *base);
    /* after its keys are read: `given` has bit i set when key i was given */
    void (*finish)(const mf_schema *s, void *base, unsigned given);
    /* rules between its keys, after their own checks */
    int (*check)(const mf_checker *c, const char *path, const void *base);
    int nkeys;
    int items_are_models; /* a list of lines: each item is an mf_model, the one its keys' hooks
                             read into */
};

#ifdef MF_SCHEMA_TABLES
/* For the files that hold tables (schema.c, systems.c). */
#define AT(type, field) offsetof(type, field)
#define FLAG(type, field) (offsetof(type, field) + 1)
/* One row of a table: name, kind, offset in its section's struct, then the other fields. */
#define KEY(name_, kind_, offset_, ...)                                                            \
    {                                                                                              \
        .name = name_, .kind = MF_KEY_##kind_, .offset = offset_, __VA_ARGS__                      \
    }
/* A table: what its mapping is ("of length, EA, ..."), its rows, then the other fields (at least
 * one: `.size = 0` where there is nothing else). FLAG and .loc hold 1 + an offset (0: none). */
#define SCHEMA(what_, keys_, ...)                                                                  \
    {                                                                                              \
        .what = what_, .keys = keys_, .nkeys = COUNT(keys_), __VA_ARGS__                           \
    }
#define COUNT(keys) ((int)(sizeof(keys) / sizeof((keys)[0])))
#endif

/* The value at `offset` of a section's struct, and a flag stored as 1 + its offset (0: none; a
 * key or section without one is always present). */
static inline void *mf_at(void *base, size_t offset)
{
    return (char *)base + offset;
}
static inline const void *mf_at_c(const void *base, size_t offset)
{
    return (const char *)base + offset;
}
static inline int mf_present(const void *base, size_t flag)
{
    return flag == 0 || *(const int *)mf_at_c(base, flag - 1);
}
/* Whether key k of the struct at base is there: given (its present flag), and not a one-line
 * model's key of a system. */
static inline int mf_key_present(const mf_key *k, const void *base)
{
    return mf_present(base, k->present) &&
           !((k->flags & MF_KEY_ONE_LINE) && ((const mf_model *)base)->system);
}
/* A list's items and their count. */
static inline void *mf_items(const mf_key *k, const void *base, int *count)
{
    *count = *(const int *)mf_at_c(base, k->count);
    return *(void *const *)mf_at_c(base, k->offset);
}

/* The model file: the top-level table and the sections a line of a system shares with it
 * (schema.c); the tables of a system's points, bodies and lines (systems.c). */
extern const mf_schema mf_model_schema, mf_rod_schema, mf_ends_schema, mf_point_schema,
    mf_attach_schema, mf_seabed_schema, mf_disc_schema, mf_environment_schema;
extern const mf_schema mf_points_schema, mf_bodies_schema, mf_lines_schema;

/* The key of table s named by the first len bytes of name, or NULL (schema.c). */
const mf_key *mf_schema_key_named(const mf_schema *s, const char *name, size_t len);
/* path.name, or name at the top level, into out (cut to size). */
void mf_schema_join(char *out, size_t size, const char *path, const char *name);

/* The key at a dotted path, list indices as digits ("point_loads.0.force"), or NULL (paths.c). */
const mf_key *mf_schema_find(const char *path, size_t len);

/* The value at a dotted path of the model and its key; NULL when the path names no key or the
 * model does not hold it (an absent section, optional key or list item). */
void *mf_schema_value(mf_model *m, const char *path, const mf_key **key);
/* The same in the struct at base of any table s. */
void *mf_schema_at(const mf_schema *s, void *base, const char *path, const mf_key **key);

/* Calls fn with the dotted pattern ("point_loads.*.force") of every key, depth first in table
 * order (a section before its keys); returns how many. */
int mf_schema_each(void (*fn)(void *ctx, const char *pattern, const mf_key *k), void *ctx);

/* Reads text into the struct at base by the table s (defaults already there) and checks it: what
 * mf_model_parse does for the model's own table, for any table (no --set, no hooks that need
 * the model). MF_OK or the first refusal, placed, in err. */
int mf_schema_parse(const mf_schema *s, const char *text, size_t len, const char *name, void *base,
                    mf_error *err);

/* The generic walks of a section's struct at base. */
void mf_schema_defaults(const mf_schema *s, void *base);
int mf_schema_read(mf_reader *r, struct fy_node *v, const mf_schema *s, const char *path,
                   void *base, mf_model *m);
/* Whether `given` (of s's finish hook) holds the key `name`. */
int mf_schema_given(const mf_schema *s, unsigned given, const char *name);
int mf_schema_check(const mf_checker *c, const mf_schema *s, const char *path, const void *base);
int mf_schema_writable(const mf_schema *s, const void *base);
void mf_schema_write(FILE *out, const mf_schema *s, const void *base, int indent);

/* Deep copy and free of what a section owns (model.c): strings, lists, and the hooks' own. */
void mf_schema_copy(const mf_schema *s, void *to, const void *from, int *failed);
void mf_schema_free(const mf_schema *s, void *base);
char *mf_copy_string(const char *s, int *failed);
void *mf_copy_array(const void *p, size_t count, size_t size, int *failed);

/* Checks and writers of values (schema.c), for the hooks of rules.c. */
int mf_broken(const mf_checker *c, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
int mf_check_number(const mf_checker *c, const char *path, double v, int range);
int mf_check_vector(const mf_checker *c, const char *path, const double v[3]);
int mf_check_int(const mf_checker *c, const char *path, int v, int lo, int hi);
void mf_format_number(char *buf, size_t size, double v);
void mf_put_number(FILE *out, double v);
void mf_put_vector(FILE *out, const double v[3]);
void mf_put_numbers(FILE *out, const double *v, int n);
void mf_put_string(FILE *out, const char *s);
void mf_fixed_letters(unsigned fixed, char out[4]);

/* The hooks and rules that span keys (rules.c), named by the table. */
extern const mf_key_hooks mf_hooks_load, mf_hooks_positions, mf_hooks_nodes, mf_hooks_support,
    mf_hooks_stage_set, mf_hooks_end_fixed, mf_hooks_end_force, mf_hooks_point_s, mf_hooks_attach_s,
    mf_hooks_directory, mf_hooks_samples, mf_hooks_current, mf_hooks_segment_derived,
    mf_hooks_refine_s, mf_hooks_refine_spacing;
/* s within [0, L] (a point of the rod); s[i] after s[i - 1] (rules.c, for rules_disc.c too). */
int mf_rule_on_rod(const mf_checker *c, const char *path, double s, double L);
int mf_rule_increasing(const mf_checker *c, const char *path, const char *what, const double *s,
                       int i);
/* The discretization's and the analysis' (rules_disc.c). */
extern const mf_key_hooks mf_hooks_tolerance, mf_hooks_control, mf_hooks_max_iterations;
void mf_rule_end_finish(const mf_schema *s, void *base, unsigned given);
void mf_rule_disc_prepare(void *base);
void mf_rule_disc_finish(const mf_schema *s, void *base, unsigned given);
void mf_rule_analysis_finish(const mf_schema *s, void *base, unsigned given);
int mf_rule_disc_check(const mf_checker *c, const char *path, const void *base);
int mf_rule_model_check(const mf_checker *c, const char *path, const void *base);
/* Systems (systems.c): the hooks of a line end's attachment and of the lines, the rules of a
 * system (the top-level table's check), what the reader records of the top level, and what
 * mf_model_derive fills in a system's lines. */
extern const mf_key_hooks mf_hooks_lines, mf_hooks_end_position, mf_hooks_end_point,
    mf_hooks_end_body;
int mf_rule_end_check(const mf_checker *c, const char *path, const void *base);
int mf_rule_system_check(const mf_checker *c, const char *path, const void *base);
void mf_rule_top_finish(const mf_schema *s, void *base, unsigned given);
int mf_system_derive(mf_model *m, mf_error *err);
/* Lines as built (segments.c). */
void mf_rule_rod_finish(const mf_schema *s, void *base, unsigned given);
int mf_rule_rod_check(const mf_checker *c, const char *path, const void *base);
int mf_rule_segment_check(const mf_checker *c, const char *path, const void *base);
int mf_rule_point_check(const mf_checker *c, const char *path, const void *base);

#endif
