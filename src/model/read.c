/* Reading a model file (model.h): the text is screened (UTF-8, no NUL), composed by libfyaml into a
 * document whose every node carries its source place, changed by the --set overrides, and turned
 * into an mf_model by the schema here; the value rules are model.c's, located back in the file. */
#include "model.h"

#include <libfyaml.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A model file is a page of YAML; anything this large is not one (and /dev/zero never ends). */
#define MAX_FILE_BYTES (64L * 1024 * 1024)

/* Mappings and lists nest at most this deep: a model needs 5 levels, and libfyaml frees a
 * document recursively (a file of 300000 '[' would overflow the stack). */
#define MAX_DEPTH 64

/* Values (scalars, mappings, lists) a document may hold: a list of a million positions fits; the
 * composed document costs some 300 bytes a value, so a 64 MB file of small values would
 * otherwise take gigabytes before the schema refused it (docs/reliability.md, F8). */
#define MAX_VALUES 1500000

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

/* ---- source places of nodes -------------------------------------------------------------------
 */

/* Where a node came from; libfyaml 0.7.12 keeps no public place for mappings and lists, so the
 * composer below records one for every node in the node's meta pointer. */
typedef struct {
    int line, col; /* 1-based; 0 when unknown */
    int set;       /* the --set that made the node, or -1 for the model file */
} origin;

typedef struct origin_block {
    struct origin_block *next;
    int used;
    origin item[256];
} origin_block;

typedef struct {
    const char *name; /* the model's name in diagnostics */
    int nset;
    const char *const *sets;
    struct fy_document *fyd;
    struct fy_diag *diag; /* collects libfyaml's errors instead of printing them */
    origin_block *origins;
    mf_error *err;
    char printed[160]; /* the first error libfyaml prints instead of collecting it */
} reader;

static int mark_node(reader *r, struct fy_node *n, int line, int col, int set)
{
    origin_block *b = r->origins;
    if (!b || b->used == (int)(sizeof b->item / sizeof b->item[0])) {
        b = malloc(sizeof *b);
        if (!b) return -1;
        b->next = r->origins;
        b->used = 0;
        r->origins = b;
    }
    origin *o = &b->item[b->used++];
    o->line = line;
    o->col = col;
    o->set = set;
    return fy_node_set_meta(n, o);
}

static const origin *origin_of(struct fy_node *n)
{
    return n ? fy_node_get_meta(n) : NULL;
}

static mf_loc loc_of(struct fy_node *n)
{
    const origin *o = origin_of(n);
    mf_loc loc = {0, 0};
    if (o && o->set < 0) {
        loc.line = o->line;
        loc.col = o->col;
    }
    return loc;
}

static size_t utf8_length(const unsigned char *s, size_t avail);

/* Puts `message` in r->err with the place of a --set (where = "--set KEY=VALUE", with any byte
 * that is not printable UTF-8 shown as '?'). */
static int at_set(reader *r, int set, const char *message)
{
    char where[sizeof r->err->where];
    const char *s = set >= 0 && set < r->nset && r->sets[set] ? r->sets[set] : "";
    size_t k = (size_t)snprintf(where, sizeof where, "--set ");
    for (size_t i = 0, len = strlen(s), n; i < len && k + 5 < sizeof where; i += n) {
        n = utf8_length((const unsigned char *)s + i, len - i);
        if (n == 0 || (unsigned char)s[i] < 0x20 || s[i] == 0x7f) {
            where[k++] = '?';
            n = 1;
        } else {
            memcpy(where + k, s + i, n);
            k += n;
        }
    }
    where[k] = 0;
    return mf_error_at(r->err, MF_EINPUT, where, 0, 0, "%s", message);
}

/* Puts `message` in r->err with the place of node n: file:line:col, or the --set that made it. */
static int at_node(reader *r, struct fy_node *n, const char *message)
{
    const origin *o = origin_of(n);
    if (o && o->set >= 0) return at_set(r, o->set, message);
    if (o) return mf_error_at(r->err, MF_EINPUT, r->name, o->line, o->col, "%s", message);
    return mf_error_at(r->err, MF_EINPUT, r->name, 0, 0, "%s", message);
}

static int fail(reader *r, struct fy_node *n, const char *fmt, ...) PRINTF_LIKE(3, 4);
static int fail(reader *r, struct fy_node *n, const char *fmt, ...)
{
    char message[sizeof r->err->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    return at_node(r, n, message);
}

static int set_fail(reader *r, int set, const char *fmt, ...) PRINTF_LIKE(3, 4);
static int set_fail(reader *r, int set, const char *fmt, ...)
{
    char message[sizeof r->err->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    return at_set(r, set, message);
}

static int out_of_memory(reader *r)
{
    return mf_error_at(r->err, MF_ENOMEM, r->name, 0, 0, "out of memory reading the model");
}

/* ---- screening the text -----------------------------------------------------------------------
 */

/* The length of the UTF-8 sequence at s (strict: no overlong forms, surrogates or code points past
 * U+10FFFF), or 0 when it is not one. */
static size_t utf8_length(const unsigned char *s, size_t avail)
{
    unsigned c = s[0];
    size_t n;
    unsigned long u;
    if (c < 0x80) return 1;
    if (c >= 0xc2 && c <= 0xdf)
        n = 2, u = c & 0x1f;
    else if (c >= 0xe0 && c <= 0xef)
        n = 3, u = c & 0x0f;
    else if (c >= 0xf0 && c <= 0xf4)
        n = 4, u = c & 0x07;
    else
        return 0;
    if (avail < n) return 0;
    for (size_t k = 1; k < n; k++) {
        if ((s[k] & 0xc0) != 0x80) return 0;
        u = u << 6 | (s[k] & 0x3f);
    }
    if ((n == 3 && u < 0x800) || (n == 4 && (u < 0x10000 || u > 0x10ffff)) ||
        (u >= 0xd800 && u <= 0xdfff))
        return 0;
    return n;
}

static int valid_utf8(const char *s, size_t len)
{
    for (size_t i = 0, n; i < len; i += n)
        if ((n = utf8_length((const unsigned char *)s + i, len - i)) == 0) return 0;
    return 1;
}

/* Where a quoted scalar may start: at the start of a line or after a space or an indicator (an
 * apostrophe inside a plain word, "don't", is not a quote). */
static int starts_scalar(const unsigned char *s, size_t i)
{
    return i == 0 || strchr(" \t\n\r:,[{-?", s[i - 1]) != NULL;
}

/* libfyaml 0.7.12 loops forever on invalid UTF-8 in a directive line, so nothing reaches it before
 * this check: every byte valid UTF-8, none NUL. Places count characters, as libfyaml's do.
 * It also counts the nesting of flow collections ([ and { outside quotes and comments): libfyaml
 * queues a token for every opening bracket before the reader's own depth check sees the first
 * node, so 8 MB of '[' would cost a minute and gigabytes (docs/reliability.md, F7). Quoted
 * scalars end on their line (a model file's scalars sit on one line). */
static int screen_text(reader *r, const char *text, size_t len, int set)
{
    const unsigned char *s = (const unsigned char *)text;
    int line = 1, col = 1, depth = 0;
    enum { PLAIN, SINGLE, DOUBLE, COMMENT } state = PLAIN;
    for (size_t i = 0, n; i < len; i += n) {
        unsigned char ch = s[i];
        if (ch == '\n' || ch == '\r' || (state == DOUBLE && ch == '"')) {
            state = PLAIN; /* a line's end ends a quote (and a comment) */
        } else if (state == PLAIN) {
            if (ch == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t'))
                state = COMMENT;
            else if (ch == '\'' && starts_scalar(s, i))
                state = SINGLE;
            else if (ch == '"' && starts_scalar(s, i))
                state = DOUBLE;
            else if (ch == '[' || ch == '{')
                depth++;
            else if ((ch == ']' || ch == '}') && depth > 0)
                depth--;
            if (depth > MAX_DEPTH && set >= 0)
                return set_fail(r, set, "the value nests deeper than %d levels (column %d)",
                                MAX_DEPTH, col);
            if (depth > MAX_DEPTH)
                return mf_error_at(r->err, MF_EINPUT, r->name, line, col,
                                   "the YAML nests deeper than %d levels (a model needs a few)",
                                   MAX_DEPTH);
        } else if (state == SINGLE && ch == '\'') {
            if (i + 1 < len && s[i + 1] == '\'')
                i++, col++; /* '' is a quote inside single quotes */
            else
                state = PLAIN;
        } else if (state == DOUBLE && ch == '\\' && i + 1 < len && s[i + 1] >= ' ' &&
                   s[i + 1] < 0x80) {
            i++, col++; /* an escape: \" and \\ hold no quote */
        }
        n = utf8_length(s + i, len - i);
        if (s[i] == 0 && set >= 0)
            return set_fail(r, set, "the value holds a NUL byte (column %d)", col);
        if (s[i] == 0)
            return mf_error_at(r->err, MF_EINPUT, r->name, line, col,
                               "a NUL byte: a model file is UTF-8 text");
        if (n == 0 && set >= 0)
            return set_fail(r, set, "the value is not valid UTF-8 (byte 0x%02x at column %d)", s[i],
                            col);
        if (n == 0)
            return mf_error_at(r->err, MF_EINPUT, r->name, line, col,
                               "invalid UTF-8 (byte 0x%02x): a model file is UTF-8 text", s[i]);
        if (s[i] == '\n' || (s[i] == '\r' && (i + 1 == len || s[i + 1] != '\n')))
            line++, col = 1;
        else if (s[i] != '\r')
            col++;
    }
    return MF_OK;
}

/* ---- composing the document -------------------------------------------------------------------
 */

/* libfyaml's output, which stays silent: a few errors ("unsupport version number 9.9") bypass
 * the collection and come here without a place; the first one is kept for the message. */
static void keep_output(struct fy_diag *diag, void *user, const char *buf, size_t len)
{
    reader *r = user;
    (void)diag;
    if (!r || r->printed[0] || !buf) return;
    if (len >= 7 && memcmp(buf, "[ERR]: ", 7) == 0) buf += 7, len -= 7;
    while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == ' '))
        len--;
    if (len == 0 || len >= sizeof r->printed || memchr(buf, '(', len)) /* internal names */
        return;
    memcpy(r->printed, buf, len);
    r->printed[len] = 0;
}

static int syntax_error(reader *r, int set, int line, int col)
{
    const char *what = r->printed[0] ? r->printed : "the text is not YAML";
    void *it = NULL;
    struct fy_diag_error *e;
    while ((e = fy_diag_errors_iterate(r->diag, &it))) {
        if (e->type >= FYET_ERROR) {
            if (e->msg && e->msg[0]) what = e->msg;
            if (e->line > 0) {
                line = e->line;
                col = e->column > 0 ? e->column : 1;
            }
            break;
        }
    }
    if (set >= 0 && line == 1)
        return set_fail(r, set, "invalid YAML in the value: %s (column %d)", what, col);
    if (set >= 0)
        return set_fail(r, set, "invalid YAML in the value: %s (line %d, column %d)", what, line,
                        col);
    return mf_error_at(r->err, MF_EINPUT, r->name, line, col, "invalid YAML: %s", what);
}

typedef struct {
    struct fy_node *node; /* an open mapping or list */
    struct fy_node *key;  /* a mapping's key whose value has not started yet */
} frame;

typedef struct {
    frame *at;
    int depth, cap;
    long values; /* composed so far */
    struct fy_node *root;
    const char *text; /* the text being composed, for the raw form of scalars */
    size_t len;
} composition;

/* libfyaml 0.7.12 gives the wrong text (and leaks, or reads past what it wrote) for some scalar
 * forms, found by comparing it with PyYAML on random scalars and by fuzzing: block scalars (| and
 * >), text folded over several lines (double-quoted, or blank lines ending in CR LF), and '' twice
 * in a row in single quotes. A model file needs none of them: a scalar must sit on one line, and
 * such scalars (plain, single- or double-quoted) compared equal in every case tried. */
static const char *misread_form(struct fy_event *fye, const composition *c)
{
    struct fy_token *value = fye->scalar.value;
    if (!value) return NULL;
    enum fy_scalar_style style = fy_token_scalar_style(value);
    if (style == FYSS_LITERAL || style == FYSS_FOLDED)
        return "a block scalar (| or >) is not read in a model file: write the text in quotes "
               "on one line";
    const struct fy_mark *start = fy_event_start_mark(fye), *end = fy_event_end_mark(fye);
    if (!start || !end) return NULL;
    if (start->line != end->line)
        return "a text over several lines is not read in a model file: write it on one line "
               "(in double quotes, \\n is a line break)";
    if (style == FYSS_SINGLE_QUOTED && start->input_pos <= end->input_pos &&
        end->input_pos <= c->len) {
        const char *raw = c->text + start->input_pos;
        size_t n = end->input_pos - start->input_pos;
        for (size_t i = 0; i + 4 <= n; i++)
            if (memcmp(raw + i, "''''", 4) == 0)
                return "'' twice in a row in single quotes is not read in a model file: use "
                       "double quotes";
    }
    return NULL;
}

/* Adds the node of event fye at the open end of the document. */
static int add_node(reader *r, struct fy_parser *fyp, struct fy_event *fye, int set, int line,
                    int col, composition *c)
{
    if (fye->type == FYET_SCALAR && fye->scalar.value) {
        enum fy_scalar_style style = fy_token_scalar_style(fye->scalar.value);
        if ((style == FYSS_SINGLE_QUOTED || style == FYSS_DOUBLE_QUOTED) && col > 1)
            col--; /* libfyaml's mark is the first character inside the quotes */
        const char *misread = misread_form(fye, c);
        if (misread)
            return set >= 0 ? at_set(r, set, misread)
                            : mf_error_at(r->err, MF_EINPUT, r->name, line, col, "%s", misread);
    }
    if (++c->values > MAX_VALUES) {
        char message[128];
        snprintf(message, sizeof message,
                 "the YAML holds more than %d values (a model needs a few hundred)", MAX_VALUES);
        return set >= 0 ? at_set(r, set, message)
                        : mf_error_at(r->err, MF_EINPUT, r->name, line, col, "%s", message);
    }
    struct fy_node *n = fy_node_create_from_event(r->fyd, fyp, fye);
    if (!n) return syntax_error(r, set, line, col);
    if (mark_node(r, n, line, col, set) != 0) {
        fy_node_free(n);
        return out_of_memory(r);
    }
    int rc = 0;
    if (c->depth == 0) {
        if (c->root)
            rc = -1;
        else if (set < 0)
            rc = fy_document_set_root(r->fyd, n);
        if (rc == 0) c->root = n;
    } else {
        frame *f = &c->at[c->depth - 1];
        if (!fy_node_is_mapping(f->node)) {
            rc = fy_node_sequence_add_item(f->node, n);
        } else if (!f->key) {
            f->key = n;
        } else {
            struct fy_node_pair *pair = fy_node_pair_create_with_key(r->fyd, f->node, f->key);
            rc = pair ? fy_node_pair_update_with_value(pair, n) : -1;
            if (pair) f->key = NULL;
        }
    }
    if (rc != 0) {
        if (!fy_node_is_attached(n) && n != c->root) fy_node_free(n);
        return out_of_memory(r);
    }
    if (fye->type == FYET_MAPPING_START || fye->type == FYET_SEQUENCE_START) {
        if (c->depth >= MAX_DEPTH) {
            char message[128];
            snprintf(message, sizeof message,
                     "the YAML nests deeper than %d levels (a model needs a few)", MAX_DEPTH);
            return set >= 0 ? at_set(r, set, message)
                            : mf_error_at(r->err, MF_EINPUT, r->name, line, col, "%s", message);
        }
        if (c->depth == c->cap) {
            int cap = c->cap ? 2 * c->cap : 16;
            frame *at = realloc(c->at, (size_t)cap * sizeof *at);
            if (!at) return out_of_memory(r);
            c->at = at;
            c->cap = cap;
        }
        c->at[c->depth].node = n;
        c->at[c->depth].key = NULL;
        c->depth++;
    }
    return MF_OK;
}

/* Composes the one YAML document of `text` (the model file when set < 0, else the value of --set
 * number `set`) into r->fyd, each node marked with its place. *rootp is NULL when the text holds
 * no document; the model file's root becomes the document's root. */
static int compose(reader *r, const char *text, size_t len, int set, struct fy_node **rootp)
{
    struct fy_parse_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    /* Duplicate keys are the schema's to report (with both places); libfyaml keeps them all. */
    cfg.flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS | FYPCF_JSON_NONE;
    cfg.diag = r->diag;
    *rootp = NULL;
    struct fy_parser *fyp = fy_parser_create(&cfg);
    if (!fyp) return out_of_memory(r);
    if (fy_parser_set_string(fyp, text, len) != 0) {
        fy_parser_destroy(fyp);
        return out_of_memory(r);
    }
    composition c = {NULL, 0, 0, 0, NULL, text, len};
    int rc = MF_OK, documents = 0, line = 1, col = 1;
    struct fy_event *fye;
    while (rc == MF_OK && (fye = fy_parser_parse(fyp))) {
        const struct fy_mark *mark = fy_event_start_mark(fye);
        if (mark && mark->line >= 0 && mark->column >= 0) {
            line = mark->line + 1;
            col = mark->column + 1;
        }
        switch (fye->type) {
        case FYET_DOCUMENT_START:
            if (++documents > 1) {
                if (set >= 0)
                    rc = set_fail(r, set, "the value holds more than one YAML document");
                else
                    rc = mf_error_at(r->err, MF_EINPUT, r->name, line, col,
                                     "a second YAML document: a model file holds one");
            } else if (!r->fyd && !(r->fyd = fy_document_create_from_event(fyp, fye))) {
                rc = out_of_memory(r);
            }
            break;
        case FYET_SCALAR:
        case FYET_ALIAS:
        case FYET_MAPPING_START:
        case FYET_SEQUENCE_START:
            rc = r->fyd ? add_node(r, fyp, fye, set, line, col, &c)
                        : syntax_error(r, set, line, col);
            break;
        case FYET_MAPPING_END:
        case FYET_SEQUENCE_END:
            if (c.depth > 0) {
                c.depth--;
                fy_node_update_from_event(c.at[c.depth].node, fyp, fye);
            }
            break;
        default:
            break;
        }
        fy_parser_event_free(fyp, fye);
    }
    if (rc == MF_OK && (fy_parser_get_stream_error(fyp) || fy_diag_got_error(r->diag) || c.depth))
        rc = syntax_error(r, set, line, col);
    fy_parser_destroy(fyp);
    if (rc != MF_OK) {
        /* Pending keys belong to nothing yet; the deepest first, since an open key may hold more.
         */
        for (int i = c.depth - 1; i >= 0; i--)
            if (c.at[i].key && !fy_node_is_attached(c.at[i].key)) fy_node_free(c.at[i].key);
        if (c.root && set >= 0 && !fy_node_is_attached(c.root)) fy_node_free(c.root);
        c.root = NULL;
    }
    free(c.at);
    *rootp = c.root;
    return rc;
}

/* ---- reading nodes ----------------------------------------------------------------------------
 */

static const char *text_of(struct fy_node *n, size_t *len)
{
    const char *s = fy_node_get_scalar(n, len);
    if (!s) {
        *len = 0;
        return "";
    }
    return s;
}

static int is_null(struct fy_node *n)
{
    if (!n) return 1;
    if (!fy_node_is_scalar(n) || fy_node_is_alias(n) || fy_node_get_style(n) != FYNS_PLAIN)
        return 0;
    size_t len;
    const char *s = text_of(n, &len);
    static const char *const spellings[] = {"", "~", "null", "Null", "NULL"};
    for (size_t i = 0; i < sizeof spellings / sizeof spellings[0]; i++)
        if (len == strlen(spellings[i]) && memcmp(s, spellings[i], len) == 0) return 1;
    return 0;
}

/* The node a value stands for: an alias's anchored node; NULL for a YAML null. */
static int value_of(reader *r, struct fy_node *n, struct fy_node **out)
{
    *out = NULL;
    if (n && fy_node_is_alias(n)) {
        struct fy_node *target = fy_node_resolve_alias(n);
        if (!target) {
            size_t len;
            const char *name = text_of(n, &len);
            return fail(r, n, "alias *%.*s names no anchor before it", (int)(len > 60 ? 60 : len),
                        name);
        }
        n = target;
    }
    *out = is_null(n) ? NULL : n;
    return MF_OK;
}

/* Text from the file shown in a message: at most about 40 bytes, control characters as '?'. */
static const char *shown(const char *s, size_t len, char *buf, size_t size)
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
static const char *describe(struct fy_node *n, char *buf, size_t size)
{
    if (!n || is_null(n)) return "null";
    if (fy_node_is_alias(n)) return "an alias";
    if (fy_node_is_mapping(n)) return "a mapping";
    if (fy_node_is_sequence(n)) {
        int count = fy_node_sequence_item_count(n);
        snprintf(buf, size, "a list of %d", count);
        return buf;
    }
    char inner[64];
    size_t len;
    const char *s = text_of(n, &len);
    snprintf(buf, size, "'%s'", shown(s, len, inner, sizeof inner));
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

enum { FINITE = 0, INF_ALLOWED = 1 };

static int get_number(reader *r, struct fy_node *n, const char *path, int allow_inf, double *out)
{
    struct fy_node *v;
    char got[96];
    int rc = value_of(r, n, &v);
    if (rc) return rc;
    if (!v) return fail(r, n, "%s must be a number (got null)", path);
    if (!fy_node_is_scalar(v))
        return fail(r, v, "%s must be a number (got %s)", path, describe(v, got, sizeof got));
    size_t len;
    const char *s = text_of(v, &len);
    double x = 0;
    switch (parse_number(s, len, &x)) {
    case 1:
        return fail(r, v, "%s is out of range (got %s)", path, shown(s, len, got, sizeof got));
    case -1:
        return fail(r, v, "%s must be a number (got %s)", path, describe(v, got, sizeof got));
    default:
        break;
    }
    if (isnan(x))
        return fail(r, v,
                    allow_inf ? "%s must be a number or .inf (got .nan)"
                              : "%s must be finite (got .nan)",
                    path);
    if (isinf(x) && !allow_inf)
        return fail(r, v, "%s must be finite (got %s)", path, shown(s, len, got, sizeof got));
    *out = x;
    return MF_OK;
}

/* A whole number, as a double (it may be far outside an int). */
static int get_integral(reader *r, struct fy_node *n, const char *path, double *out)
{
    int rc = get_number(r, n, path, FINITE, out);
    if (rc == MF_OK && *out != floor(*out)) {
        char got[64];
        size_t len;
        struct fy_node *v;
        value_of(r, n, &v);
        const char *s = text_of(v, &len);
        return fail(r, v, "%s must be an integer (got %s)", path, shown(s, len, got, sizeof got));
    }
    return rc;
}

static int get_int(reader *r, struct fy_node *n, const char *path, int lo, int hi, int *out)
{
    double v;
    int rc = get_integral(r, n, path, &v);
    if (rc) return rc;
    struct fy_node *at;
    value_of(r, n, &at);
    size_t len;
    char got[64];
    const char *s = text_of(at, &len);
    if (v < lo)
        return fail(r, at, "%s must be >= %d (got %s)", path, lo, shown(s, len, got, sizeof got));
    if (v > hi)
        return fail(r, at, "%s must be <= %d (got %s)", path, hi, shown(s, len, got, sizeof got));
    *out = (int)v;
    return MF_OK;
}

static int get_vec3(reader *r, struct fy_node *n, const char *path, double out[3])
{
    struct fy_node *v;
    char got[96];
    int rc = value_of(r, n, &v);
    if (rc) return rc;
    if (!v || !fy_node_is_sequence(v) || fy_node_sequence_item_count(v) != 3)
        return fail(r, v ? v : n, "%s must be a list of 3 numbers (got %s)", path,
                    describe(v, got, sizeof got));
    void *it = NULL;
    struct fy_node *item;
    char item_path[160];
    for (int i = 0; i < 3 && (item = fy_node_sequence_iterate(v, &it)); i++) {
        snprintf(item_path, sizeof item_path, "%s.%d", path, i);
        if ((rc = get_number(r, item, item_path, FINITE, &out[i]))) return rc;
    }
    return MF_OK;
}

/* A text value (a number is taken as its text). */
static int get_string(reader *r, struct fy_node *n, const char *path, char **out)
{
    struct fy_node *v;
    char got[96];
    int rc = value_of(r, n, &v);
    if (rc) return rc;
    if (!v || !fy_node_is_scalar(v))
        return fail(r, v ? v : n, "%s must be a string (got %s)", path,
                    describe(v, got, sizeof got));
    size_t len;
    const char *s = text_of(v, &len);
    if (memchr(s, 0, len)) return fail(r, v, "%s must not hold a NUL character", path);
    if (!valid_utf8(s, len)) return fail(r, v, "%s is not valid UTF-8 text", path);
    char *copy = malloc(len + 1);
    if (!copy) return out_of_memory(r);
    memcpy(copy, s, len);
    copy[len] = 0;
    free(*out);
    *out = copy;
    return MF_OK;
}

/* One of a few names: stores its index. */
static int get_choice(reader *r, struct fy_node *n, const char *path, const char *const *names,
                      int count, int *out)
{
    struct fy_node *v;
    int rc = value_of(r, n, &v);
    if (rc) return rc;
    if (v && fy_node_is_scalar(v)) {
        size_t len;
        const char *s = text_of(v, &len);
        for (int i = 0; i < count; i++)
            if (len == strlen(names[i]) && memcmp(s, names[i], len) == 0) return *out = i, MF_OK;
    }
    char list[200] = "", got[96];
    for (int i = 0; i < count; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", names[i],
                 i + 2 < count   ? ", "
                 : i + 1 < count ? " or "
                                 : "");
    return fail(r, v ? v : n, "%s must be %s%s (got %s)", path, count > 2 ? "one of " : "", list,
                describe(v, got, sizeof got));
}

static int need_mapping(reader *r, struct fy_node *v, const char *path, const char *what)
{
    char got[96];
    if (fy_node_is_mapping(v)) return MF_OK;
    return fail(r, v, "%s must be %s (got %s)", path, what, describe(v, got, sizeof got));
}

static int need_list(reader *r, struct fy_node *v, const char *path, const char *what)
{
    char got[96];
    if (fy_node_is_sequence(v)) return MF_OK;
    return fail(r, v, "%s must be %s (got %s)", path, what, describe(v, got, sizeof got));
}

/* ---- mappings of known keys -------------------------------------------------------------------
 */

typedef struct {
    struct fy_node *key;   /* NULL when the key is absent */
    struct fy_node *value; /* NULL when absent or null; an alias resolved */
} field;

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
static int read_fields(reader *r, struct fy_node *map, const char *section, const char *const *keys,
                       int nkeys, field *out)
{
    char where[96], name[96], got[96];
    for (int i = 0; i < nkeys; i++)
        out[i].key = out[i].value = NULL;
    void *it = NULL;
    struct fy_node_pair *pair;
    while ((pair = fy_node_mapping_iterate(map, &it))) {
        struct fy_node *key, *value;
        int rc = value_of(r, fy_node_pair_key(pair), &key);
        if (rc) return rc;
        if (!key || !fy_node_is_scalar(key))
            return fail(r, key ? key : fy_node_pair_key(pair), "a key %s must be a name (got %s)",
                        in_section(section, where, sizeof where), describe(key, got, sizeof got));
        size_t len;
        const char *s = text_of(key, &len);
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
            return fail(r, key, "unknown key '%s' %s%s", shown(s, len, name, sizeof name),
                        in_section(section, where, sizeof where), hint);
        }
        if (out[found].key) {
            const origin *first = origin_of(out[found].key);
            char at[48] = "";
            if (first && first->set < 0 && first->line > 0)
                snprintf(at, sizeof at, " (first given at %d:%d)", first->line, first->col);
            return fail(r, key, "duplicate key '%s' %s%s", keys[found],
                        in_section(section, where, sizeof where), at);
        }
        if ((rc = value_of(r, fy_node_pair_value(pair), &value))) return rc;
        out[found].key = key;
        out[found].value = value;
    }
    return MF_OK;
}

static int missing(reader *r, struct fy_node *map, const field *f, const char *section,
                   const char *key)
{
    char where[96];
    if (f->key) return fail(r, f->key, "%s%s%s has no value", section, section[0] ? "." : "", key);
    return fail(r, map, "missing required key '%s' %s", key,
                in_section(section, where, sizeof where));
}

/* ---- the schema -------------------------------------------------------------------------------
 */

static int read_load(reader *r, struct fy_node *v, mf_dist_load *q)
{
    char got[96], path[64];
    if (fy_node_is_sequence(v)) return get_vec3(r, v, "rod.load", q->uniform);
    if (!fy_node_is_mapping(v))
        return fail(r, v,
                    "rod.load must be a list of 3 numbers or a table {s: [...], value: [[x, y, z], "
                    "...]} (got %s)",
                    describe(v, got, sizeof got));
    static const char *const keys[] = {"s", "value"};
    field f[2];
    int rc = read_fields(r, v, "rod.load", keys, 2, f);
    if (rc) return rc;
    for (int i = 0; i < 2; i++)
        if (!f[i].value) return missing(r, v, &f[i], "rod.load", keys[i]);
    if ((rc = need_list(r, f[0].value, "rod.load.s", "a list of numbers")) ||
        (rc = need_list(r, f[1].value, "rod.load.value", "a list of [x, y, z] rows")))
        return rc;
    int ns = fy_node_sequence_item_count(f[0].value);
    int nv = fy_node_sequence_item_count(f[1].value);
    if (ns < 2) return fail(r, f[0].value, "rod.load.s must have at least 2 rows (got %d)", ns);
    if (nv != ns)
        return fail(r, f[1].value, "rod.load.value has %d row%s but rod.load.s has %d", nv,
                    nv == 1 ? "" : "s", ns);
    q->s = calloc((size_t)ns, sizeof *q->s);
    q->value = calloc((size_t)ns, sizeof *q->value);
    if (!q->s || !q->value) return out_of_memory(r);
    q->n = ns;
    void *is = NULL, *iv = NULL;
    struct fy_node *s, *value;
    for (int i = 0; i < ns && (s = fy_node_sequence_iterate(f[0].value, &is)) &&
                    (value = fy_node_sequence_iterate(f[1].value, &iv));
         i++) {
        snprintf(path, sizeof path, "rod.load.s.%d", i);
        if ((rc = get_number(r, s, path, FINITE, &q->s[i]))) return rc;
        snprintf(path, sizeof path, "rod.load.value.%d", i);
        if ((rc = get_vec3(r, value, path, q->value[i]))) return rc;
    }
    return MF_OK;
}

static int read_rod(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"length", "EI", "EA", "stretch_law", "weight", "load"};
    static const char *const laws[] = {"hooke", "garrett"};
    enum { LENGTH, EI, EA, LAW, WEIGHT, LOAD, NKEYS };
    field f[NKEYS];
    int rc, law = (int)m->rod.law;
    if ((rc = need_mapping(r, v, "rod", "a mapping of length, EA, ...")) ||
        (rc = read_fields(r, v, "rod", keys, NKEYS, f)))
        return rc;
    m->rod.loc = loc_of(v);
    if (!f[LENGTH].value) return missing(r, v, &f[LENGTH], "rod", "length");
    if (!f[EA].value) return missing(r, v, &f[EA], "rod", "EA");
    if ((rc = get_number(r, f[LENGTH].value, "rod.length", FINITE, &m->rod.length)) ||
        (f[EI].value && (rc = get_number(r, f[EI].value, "rod.EI", FINITE, &m->rod.EI))) ||
        (rc = get_number(r, f[EA].value, "rod.EA", INF_ALLOWED, &m->rod.EA)) ||
        (f[LAW].value && (rc = get_choice(r, f[LAW].value, "rod.stretch_law", laws, 2, &law))) ||
        (f[WEIGHT].value &&
         (rc = get_number(r, f[WEIGHT].value, "rod.weight", FINITE, &m->rod.weight))) ||
        (f[LOAD].value && (rc = read_load(r, f[LOAD].value, &m->rod.load))))
        return rc;
    m->rod.law = (mf_law)law;
    return MF_OK;
}

static int read_fixed(reader *r, struct fy_node *v, const char *path, unsigned *fixed)
{
    char got[96];
    if (fy_node_is_scalar(v)) {
        size_t len;
        const char *s = text_of(v, &len);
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
    return fail(r, v, "%s must be none or letters of x, y, z, each at most once (got %s)", path,
                describe(v, got, sizeof got));
}

/* A direction of unit length; one that is already unit to rounding stays as it is, so that a
 * written model reads back to the same bits. */
static int read_tangent(reader *r, struct fy_node *v, const char *path, double t[3])
{
    int rc = get_vec3(r, v, path, t);
    if (rc) return rc;
    double scale = fmax(fabs(t[0]), fmax(fabs(t[1]), fabs(t[2])));
    if (scale == 0) return fail(r, v, "%s must not be zero: it is a direction", path);
    double u[3] = {t[0] / scale, t[1] / scale, t[2] / scale};
    double norm = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double length = norm * scale;
    if (fabs(length - 1.0) <= 4 * 2.220446049250313e-16) return MF_OK;
    for (int i = 0; i < 3; i++)
        t[i] = u[i] / norm;
    return MF_OK;
}

static int read_end(reader *r, struct fy_node *v, const char *name, mf_end *e)
{
    static const char *const keys[] = {"position", "fixed", "tangent", "force"};
    enum { POSITION, FIXED, TANGENT, FORCE, NKEYS };
    char section[32], path[64];
    field f[NKEYS];
    snprintf(section, sizeof section, "ends.%s", name);
    int rc;
    if ((rc = need_mapping(r, v, section, "a mapping of position, fixed, tangent, force")) ||
        (rc = read_fields(r, v, section, keys, NKEYS, f)))
        return rc;
    e->loc = loc_of(v);
    if (f[POSITION].value) {
        snprintf(path, sizeof path, "%s.position", section);
        if ((rc = get_vec3(r, f[POSITION].value, path, e->position))) return rc;
        e->has_position = 1;
    }
    e->fixed = e->has_position ? MF_FIX_X | MF_FIX_Y | MF_FIX_Z : 0;
    if (f[FIXED].value) {
        snprintf(path, sizeof path, "%s.fixed", section);
        if ((rc = read_fixed(r, f[FIXED].value, path, &e->fixed))) return rc;
    }
    if (f[TANGENT].value) {
        snprintf(path, sizeof path, "%s.tangent", section);
        if ((rc = read_tangent(r, f[TANGENT].value, path, e->tangent))) return rc;
        e->has_tangent = 1;
    }
    if (f[FORCE].value) {
        snprintf(path, sizeof path, "%s.force", section);
        if ((rc = get_vec3(r, f[FORCE].value, path, e->force))) return rc;
    }
    return MF_OK;
}

static int read_ends(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"start", "end"};
    field f[2];
    int rc;
    if ((rc = need_mapping(r, v, "ends", "a mapping of start and end")) ||
        (rc = read_fields(r, v, "ends", keys, 2, f)) ||
        (f[0].value && (rc = read_end(r, f[0].value, "start", &m->start))) ||
        (f[1].value && (rc = read_end(r, f[1].value, "end", &m->end))))
        return rc;
    return MF_OK;
}

static int read_point_loads(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"s", "force"};
    char section[48], path[64];
    int rc = need_list(r, v, "point_loads", "a list of {s, force}");
    if (rc) return rc;
    int n = fy_node_sequence_item_count(v);
    if (n <= 0) return MF_OK;
    m->point = calloc((size_t)n, sizeof *m->point);
    if (!m->point) return out_of_memory(r);
    m->npoint = n;
    void *it = NULL;
    struct fy_node *item;
    for (int i = 0; i < n && (item = fy_node_sequence_iterate(v, &it)); i++) {
        struct fy_node *load;
        field f[2];
        snprintf(section, sizeof section, "point_loads.%d", i);
        if ((rc = value_of(r, item, &load))) return rc;
        if (!load) return fail(r, item, "%s must be a mapping {s, force} (got null)", section);
        if ((rc = need_mapping(r, load, section, "a mapping {s, force}")) ||
            (rc = read_fields(r, load, section, keys, 2, f)))
            return rc;
        for (int k = 0; k < 2; k++)
            if (!f[k].value) return missing(r, load, &f[k], section, keys[k]);
        snprintf(path, sizeof path, "%s.s", section);
        if ((rc = get_number(r, f[0].value, path, FINITE, &m->point[i].s))) return rc;
        snprintf(path, sizeof path, "%s.force", section);
        if ((rc = get_vec3(r, f[1].value, path, m->point[i].force))) return rc;
    }
    return MF_OK;
}

static int read_attachments(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"s", "position", "fixed"};
    char section[48], path[64];
    int rc = need_list(r, v, "attachments", "a list of {s, position, fixed}");
    if (rc) return rc;
    int n = fy_node_sequence_item_count(v);
    if (n <= 0) return MF_OK;
    if (n > MF_MAX_ATTACHMENTS)
        return fail(r, v, "attachments: at most %d (got %d)", MF_MAX_ATTACHMENTS, n);
    m->attach = calloc((size_t)n, sizeof *m->attach);
    if (!m->attach) return out_of_memory(r);
    m->nattach = n;
    void *it = NULL;
    struct fy_node *item;
    for (int i = 0; i < n && (item = fy_node_sequence_iterate(v, &it)); i++) {
        struct fy_node *a;
        field f[3];
        snprintf(section, sizeof section, "attachments.%d", i);
        if ((rc = value_of(r, item, &a))) return rc;
        if (!a) return fail(r, item, "%s must be a mapping {s, position, fixed} (got null)", section);
        if ((rc = need_mapping(r, a, section, "a mapping {s, position, fixed}")) ||
            (rc = read_fields(r, a, section, keys, 3, f)))
            return rc;
        for (int k = 0; k < 2; k++)
            if (!f[k].value) return missing(r, a, &f[k], section, keys[k]);
        m->attach[i].loc = loc_of(a);
        snprintf(path, sizeof path, "%s.s", section);
        if ((rc = get_number(r, f[0].value, path, FINITE, &m->attach[i].s))) return rc;
        snprintf(path, sizeof path, "%s.position", section);
        if ((rc = get_vec3(r, f[1].value, path, m->attach[i].position))) return rc;
        m->attach[i].fixed = MF_FIX_X | MF_FIX_Y | MF_FIX_Z;
        snprintf(path, sizeof path, "%s.fixed", section);
        if (f[2].value && (rc = read_fixed(r, f[2].value, path, &m->attach[i].fixed))) return rc;
    }
    return MF_OK;
}

static int read_seabed(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"z", "stiffness", "friction"};
    field f[3];
    int rc;
    if ((rc = need_mapping(r, v, "seabed", "a mapping of z, stiffness, friction")) ||
        (rc = read_fields(r, v, "seabed", keys, 3, f)))
        return rc;
    if (!f[0].value) return missing(r, v, &f[0], "seabed", "z");
    if ((rc = get_number(r, f[0].value, "seabed.z", FINITE, &m->seabed.z)) ||
        (f[1].value &&
         (rc = get_number(r, f[1].value, "seabed.stiffness", FINITE, &m->seabed.stiffness))) ||
        (f[2].value &&
         (rc = get_number(r, f[2].value, "seabed.friction", FINITE, &m->seabed.friction))))
        return rc;
    m->seabed.present = 1;
    return MF_OK;
}

static int too_many_nodes(reader *r, struct fy_node *at, const char *what, double nodes)
{
    return fail(r, at, "%s needs about %.3g GB; at most %d nodes", what,
                nodes * MF_NODE_BYTES / 1e9, MF_MAX_NODES);
}

static int read_discretization(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"method", "nodes",      "positions", "support", "rbf",
                                       "shape",  "polynomial", "gauss",     "test"};
    static const char *const methods[] = {"lrpim", "fem", "rpim"};
    static const char *const rbfs[] = {"mq", "gaussian", "tps", "log"};
    static const char *const tests[] = {"hermite", "quartic"};
    static const char *const shape_keys[] = {"alpha_c", "q"};
    enum { METHOD, NODES, POSITIONS, SUPPORT, RBF, SHAPE, POLYNOMIAL, GAUSS, TEST, NKEYS };
    mf_discretization *d = &m->disc;
    field f[NKEYS];
    char path[64], got[64];
    int rc, choice = 0;
    if ((rc = need_mapping(r, v, "discretization", "a mapping of method, nodes, ...")) ||
        (rc = read_fields(r, v, "discretization", keys, NKEYS, f)))
        return rc;
    if (f[METHOD].value) {
        if ((rc = get_choice(r, f[METHOD].value, "discretization.method", methods, 3, &choice)))
            return rc;
        d->method = (mf_method)choice;
    }
    if (f[POSITIONS].value) {
        struct fy_node *p = f[POSITIONS].value;
        if ((rc = need_list(r, p, "discretization.positions", "a list of numbers"))) return rc;
        int n = fy_node_sequence_item_count(p);
        if (n > MF_MAX_NODES) {
            snprintf(path, sizeof path, "discretization.positions (%d nodes)", n);
            return too_many_nodes(r, p, path, n);
        }
        if (n < 2)
            return fail(
                r, p, "discretization.positions must list 2 nodes at least, the ends (got %d)", n);
        d->positions = calloc((size_t)n, sizeof *d->positions);
        if (!d->positions) return out_of_memory(r);
        d->nodes = n;
        void *it = NULL;
        struct fy_node *item;
        for (int i = 0; i < n && (item = fy_node_sequence_iterate(p, &it)); i++) {
            snprintf(path, sizeof path, "discretization.positions.%d", i);
            if ((rc = get_number(r, item, path, FINITE, &d->positions[i]))) return rc;
        }
    }
    if (f[NODES].value) {
        struct fy_node *at = f[NODES].value;
        double n;
        if ((rc = get_integral(r, at, "discretization.nodes", &n))) return rc;
        size_t len;
        const char *s = text_of(at, &len);
        if (n > MF_MAX_NODES) {
            char what[128];
            snprintf(what, sizeof what, "discretization.nodes = %s",
                     shown(s, len, got, sizeof got));
            return too_many_nodes(r, at, what, n);
        }
        if (n < 2)
            return fail(
                r, at, "discretization.nodes must be >= 2 (got %s): a rod needs two nodes at least",
                shown(s, len, got, sizeof got));
        if (d->positions && (int)n != d->nodes)
            return fail(r, at,
                        "discretization.nodes = %d disagrees with discretization.positions, which "
                        "lists %d nodes",
                        (int)n, d->nodes);
        d->nodes = (int)n;
    }
    if (f[SUPPORT].value &&
        (rc = get_number(r, f[SUPPORT].value, "discretization.support", FINITE, &d->support)))
        return rc;
    if (f[RBF].value) {
        if ((rc = get_choice(r, f[RBF].value, "discretization.rbf", rbfs, 4, &choice))) return rc;
        d->rbf = (mf_rbf_kind)choice;
    }
    d->q = mf_model_default_q(d->rbf);
    if (f[SHAPE].value) {
        field s[2];
        if ((rc = need_mapping(r, f[SHAPE].value, "discretization.shape",
                               "a mapping {alpha_c, q}")) ||
            (rc = read_fields(r, f[SHAPE].value, "discretization.shape", shape_keys, 2, s)) ||
            (s[0].value && (rc = get_number(r, s[0].value, "discretization.shape.alpha_c", FINITE,
                                            &d->alpha_c))) ||
            (s[1].value &&
             (rc = get_number(r, s[1].value, "discretization.shape.q", FINITE, &d->q))))
            return rc;
    }
    if ((f[POLYNOMIAL].value && (rc = get_int(r, f[POLYNOMIAL].value, "discretization.polynomial",
                                              1, MF_MAX_POLYNOMIAL, &d->polynomial))) ||
        (f[GAUSS].value &&
         (rc = get_int(r, f[GAUSS].value, "discretization.gauss", 1, MF_MAX_GAUSS, &d->gauss))))
        return rc;
    /* rpim integrates products of RBF functions over whole cells: its default is its own. */
    if (!f[GAUSS].value && d->method == MF_METHOD_RPIM) d->gauss = MF_RPIM_GAUSS;
    if (f[TEST].value) {
        if ((rc = get_choice(r, f[TEST].value, "discretization.test", tests, 2, &choice)))
            return rc;
        d->test = (mf_test_kind)choice;
    }
    return MF_OK;
}

static int read_analysis(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"steps", "tolerance", "max_iterations", "initial"};
    static const char *const initials[] = {"auto", "straight", "catenary"};
    mf_analysis *a = &m->analysis;
    field f[4];
    int rc, choice = 0;
    if ((rc = need_mapping(r, v, "analysis", "a mapping of steps, tolerance, ...")) ||
        (rc = read_fields(r, v, "analysis", keys, 4, f)) ||
        (f[0].value &&
         (rc = get_int(r, f[0].value, "analysis.steps", 1, MF_MAX_STEPS, &a->steps))) ||
        (f[1].value &&
         (rc = get_number(r, f[1].value, "analysis.tolerance", FINITE, &a->tolerance))) ||
        (f[2].value && (rc = get_int(r, f[2].value, "analysis.max_iterations", 1, MF_MAX_STEPS,
                                     &a->max_iterations))))
        return rc;
    if (f[3].value) {
        if ((rc = get_choice(r, f[3].value, "analysis.initial", initials, 3, &choice))) return rc;
        a->initial = (mf_initial)choice;
    }
    return MF_OK;
}

static int read_output(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"directory", "samples"};
    field f[2];
    int rc;
    if ((rc = need_mapping(r, v, "output", "a mapping of directory, samples")) ||
        (rc = read_fields(r, v, "output", keys, 2, f)) ||
        (f[0].value &&
         (rc = get_string(r, f[0].value, "output.directory", &m->output.directory))) ||
        (f[1].value &&
         (rc = get_int(r, f[1].value, "output.samples", 0, MF_MAX_SAMPLES, &m->output.samples))))
        return rc;
    return MF_OK;
}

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

/* A stage's `set`: each key a numeric key of the model read so far, its target as many numbers. */
static int read_stage_set(reader *r, struct fy_node *v, int k, mf_model *m, mf_stage *st)
{
    char section[48], path[160], got[96];
    snprintf(section, sizeof section, "stages.%d.set", k);
    int rc = need_mapping(r, v, section, "a mapping of key: target, as {rod.length: 150}");
    if (rc) return rc;
    int n = fy_node_mapping_item_count(v);
    if (n <= 0) return MF_OK;
    st->set = calloc((size_t)n, sizeof *st->set);
    moved_key *moved = calloc((size_t)n, sizeof *moved);
    if (!st->set || !moved) {
        free(moved);
        return out_of_memory(r);
    }
    st->nset = n;
    void *it = NULL;
    struct fy_node_pair *pair;
    for (int j = 0; j < n && (pair = fy_node_mapping_iterate(v, &it)); j++) {
        mf_stage_set *s = &st->set[j];
        struct fy_node *key, *value;
        if ((rc = value_of(r, fy_node_pair_key(pair), &key))) break;
        if (!key || !fy_node_is_scalar(key)) {
            rc = fail(r, key ? key : fy_node_pair_key(pair),
                      "a key in %s must be a dotted key such as rod.length (got %s)", section,
                      describe(key, got, sizeof got));
            break;
        }
        size_t len;
        const char *text = text_of(key, &len);
        if (!(s->path = malloc(len + 1))) {
            rc = out_of_memory(r);
            break;
        }
        memcpy(s->path, text, len);
        s->path[len] = 0;
        int count = 0;
        double *address = strlen(s->path) == len ? mf_model_numeric(m, s->path, &count) : NULL;
        if (!address) {
            rc = fail(r, key,
                      "%s: '%s' is not a key that a stage can move (rod.length, rod.EI, rod.EA, "
                      "rod.weight, rod.load, ends.start|end.position|tangent|force where given, "
                      "seabed.z|stiffness|friction, point_loads.N.s|force)",
                      section, shown(text, len, got, sizeof got));
            break;
        }
        snprintf(path, sizeof path, "%s.%s", section, s->path);
        if (!(s->target = calloc((size_t)count, sizeof *s->target))) {
            rc = out_of_memory(r);
            break;
        }
        s->n = count;
        s->loc = loc_of(key);
        if ((rc = value_of(r, fy_node_pair_value(pair), &value))) break;
        if (!value) {
            rc = fail(r, key, "%s has no value", path);
            break;
        }
        rc = count == 3 ? get_vec3(r, value, path, s->target)
                        : get_number(r, value, path, FINITE, s->target);
        if (rc) break;
        moved[j].address = address;
        moved[j].key = key;
        moved[j].index = j;
    }
    if (rc == MF_OK) {
        qsort(moved, (size_t)n, sizeof *moved, by_address);
        for (int j = 1; j < n && rc == MF_OK; j++)
            if (moved[j].address == moved[j - 1].address)
                rc = fail(r, moved[j].key, "%s moves %s twice", section,
                          st->set[moved[j].index].path);
    }
    free(moved);
    return rc;
}

static int read_stages(reader *r, struct fy_node *v, mf_model *m)
{
    static const char *const keys[] = {"steps", "set"};
    char section[48], path[64];
    int rc = need_list(r, v, "stages", "a list of {steps, set}");
    if (rc) return rc;
    int n = fy_node_sequence_item_count(v);
    if (n <= 0) return MF_OK;
    m->stage = calloc((size_t)n, sizeof *m->stage);
    if (!m->stage) return out_of_memory(r);
    m->nstage = n;
    void *it = NULL;
    struct fy_node *item;
    for (int k = 0; k < n && (item = fy_node_sequence_iterate(v, &it)); k++) {
        struct fy_node *stage;
        field f[2];
        snprintf(section, sizeof section, "stages.%d", k);
        if ((rc = value_of(r, item, &stage))) return rc;
        if (!stage) return fail(r, item, "%s must be a mapping {steps, set} (got null)", section);
        if ((rc = need_mapping(r, stage, section, "a mapping {steps, set}")) ||
            (rc = read_fields(r, stage, section, keys, 2, f)))
            return rc;
        m->stage[k].loc = loc_of(stage);
        for (int j = 0; j < 2; j++)
            if (!f[j].value) return missing(r, stage, &f[j], section, keys[j]);
        snprintf(path, sizeof path, "%s.steps", section);
        if ((rc = get_int(r, f[0].value, path, 1, MF_MAX_STEPS, &m->stage[k].steps)) ||
            (rc = read_stage_set(r, f[1].value, k, m, &m->stage[k])))
            return rc;
    }
    return MF_OK;
}

static int read_model(reader *r, struct fy_node *root, mf_model *m)
{
    static const char *const keys[] = {"title",       "rod",    "ends",
                                       "point_loads", "seabed", "discretization",
                                       "analysis",    "stages", "output",
                                       "attachments"};
    enum { TITLE, ROD, ENDS, POINTS, SEABED, DISC, ANALYSIS, STAGES, OUTPUT, ATTACH, NKEYS };
    field f[NKEYS];
    int rc = read_fields(r, root, "", keys, NKEYS, f);
    if (rc) return rc;
    if (!f[ROD].value) return missing(r, root, &f[ROD], "", "rod");
    if ((f[TITLE].value && (rc = get_string(r, f[TITLE].value, "title", &m->title))) ||
        (rc = read_rod(r, f[ROD].value, m)) ||
        (f[ENDS].value && (rc = read_ends(r, f[ENDS].value, m))) ||
        (f[POINTS].value && (rc = read_point_loads(r, f[POINTS].value, m))) ||
        (f[ATTACH].value && (rc = read_attachments(r, f[ATTACH].value, m))) ||
        (f[SEABED].value && (rc = read_seabed(r, f[SEABED].value, m))) ||
        (f[DISC].value && (rc = read_discretization(r, f[DISC].value, m))) ||
        (f[ANALYSIS].value && (rc = read_analysis(r, f[ANALYSIS].value, m))) ||
        (f[OUTPUT].value && (rc = read_output(r, f[OUTPUT].value, m))) ||
        (f[STAGES].value && (rc = read_stages(r, f[STAGES].value, m))))
        return rc;
    return MF_OK;
}

/* ---- places of dotted paths -------------------------------------------------------------------
 */

/* A list index as written in a path: decimal digits, no sign, no leading zero; -1 otherwise. */
static int path_index(const char *s, size_t len)
{
    if (len == 0 || len > 9 || (len > 1 && s[0] == '0')) return -1;
    int v = 0;
    for (size_t i = 0; i < len; i++) {
        if (!is_digit(s[i])) return -1;
        v = v * 10 + (s[i] - '0');
    }
    return v;
}

/* The first pair of a mapping whose key is the text name. */
static struct fy_node_pair *find_pair(struct fy_node *map, const char *name, size_t len)
{
    void *it = NULL;
    struct fy_node_pair *pair;
    while ((pair = fy_node_mapping_iterate(map, &it))) {
        struct fy_node *key = fy_node_pair_key(pair);
        if (key && fy_node_is_alias(key)) key = fy_node_resolve_alias(key);
        size_t n;
        if (key && fy_node_is_scalar(key)) {
            const char *s = text_of(key, &n);
            if (n == len && memcmp(s, name, len) == 0) return pair;
        }
    }
    return NULL;
}

static struct fy_node *item_at(struct fy_node *list, int index)
{
    void *it = NULL;
    struct fy_node *item = NULL;
    for (int i = 0; i <= index; i++)
        if (!(item = fy_node_sequence_iterate(list, &it))) return NULL;
    return item;
}

/* The deepest node of the document along a dotted path ("point_loads.2.s"). */
static struct fy_node *find_path(reader *r, const char *path)
{
    struct fy_node *at = fy_document_root(r->fyd);
    const char *p = path;
    while (at && *p) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        struct fy_node *node = fy_node_is_alias(at) ? fy_node_resolve_alias(at) : at;
        struct fy_node *next = NULL;
        if (node && fy_node_is_mapping(node)) {
            struct fy_node_pair *pair = find_pair(node, p, len);
            if (pair)
                next = fy_node_pair_value(pair) ? fy_node_pair_value(pair) : fy_node_pair_key(pair);
        } else if (node && fy_node_is_sequence(node)) {
            int index = path_index(p, len);
            next = index >= 0 ? item_at(node, index) : NULL;
        }
        if (!next) break;
        at = next;
        if (!dot) break;
        p = dot + 1;
    }
    return at;
}

/* Gives err, a broken rule's message, the place of its path in the document. */
static void locate_in_document(void *ctx, const char *path, mf_error *err)
{
    reader *r = ctx;
    char message[sizeof err->message];
    snprintf(message, sizeof message, "%s", err->message);
    mf_error *saved = r->err;
    r->err = err;
    at_node(r, find_path(r, path), message);
    r->err = saved;
}

typedef struct {
    reader *r;
    int stage;
} stage_place;

/* In the check of stage k's end state: a moved key's target, else the stage's `set`. */
/* The target of `path` in stage k's set, else the set itself. */
static struct fy_node *stage_entry(reader *r, int k, const char *path)
{
    char where[64];
    snprintf(where, sizeof where, "stages.%d.set", k);
    struct fy_node *at = find_path(r, where);
    struct fy_node *set = at && fy_node_is_alias(at) ? fy_node_resolve_alias(at) : at;
    if (set && fy_node_is_mapping(set)) {
        struct fy_node_pair *pair = find_pair(set, path, strlen(path));
        if (pair && fy_node_pair_value(pair)) at = fy_node_pair_value(pair);
    }
    return at;
}

static void locate_in_stage(void *ctx, const char *path, mf_error *err)
{
    const stage_place *sp = ctx;
    char message[sizeof err->message + 64];
    snprintf(message, sizeof message, "after stages.%d: %s", sp->stage, err->message);
    struct fy_node *at = stage_entry(sp->r, sp->stage, path);
    mf_error *saved = sp->r->err;
    sp->r->err = err;
    at_node(sp->r, at, message);
    sp->r->err = saved;
}

/* Every stage's end state obeys the rules too (the solver moves keys linearly between them). */
static int check_stage_ends(reader *r, const mf_model *m)
{
    if (m->nstage == 0) return MF_OK;
    mf_model *state = mf_model_copy(m);
    if (!state) return out_of_memory(r);
    int rc = MF_OK;
    for (int k = 0; k < state->nstage && rc == MF_OK; k++) {
        double L_old = state->rod.length;
        for (int j = 0; j < state->stage[k].nset; j++) {
            const mf_stage_set *s = &state->stage[k].set[j];
            int n = 0;
            double *x = mf_model_numeric(state, s->path, &n);
            for (int i = 0; x && i < n && i < s->n; i++) {
                if (!isfinite(x[i])) {
                    rc = fail(r, stage_entry(r, k, s->path),
                              "stages.%d.set moves %s from .inf: a stage moves a key linearly "
                              "from a finite value",
                              k, s->path);
                    break;
                }
                x[i] = s->target[i];
            }
            if (rc) break;
        }
        if (rc) break;
        mf_model_scale_positions(state, L_old);
        stage_place sp = {r, k};
        rc = mf_model_check(state, r->err, locate_in_stage, &sp);
    }
    mf_model_free(state);
    return rc;
}

/* ---- --set ------------------------------------------------------------------------------------
 */

static struct fy_node *made_node(reader *r, struct fy_node *n, int set)
{
    if (n && mark_node(r, n, 0, 0, set) != 0) {
        fy_node_free(n);
        return NULL;
    }
    return n;
}

/* Whether the part of `key` before `p` is "stages.N.set": the rest of the key is then one key. */
static int in_stage_set(const char *key, const char *p)
{
    size_t len = (size_t)(p - key);
    if (len < 12 || strncmp(key, "stages.", 7) != 0 || strncmp(p - 5, ".set.", 5) != 0) return 0;
    return path_index(key + 7, len - 12) >= 0;
}

/* A missing step on the way to a --set key: a list when the next part is an index, else a
 * mapping. */
static struct fy_node *made_step(reader *r, int set, const char *key, const char *next,
                                 const char *end)
{
    const char *dot = in_stage_set(key, next) ? NULL : memchr(next, '.', (size_t)(end - next));
    size_t len = dot ? (size_t)(dot - next) : (size_t)(end - next);
    struct fy_node *n = path_index(next, len) >= 0 ? fy_node_create_sequence(r->fyd)
                                                   : fy_node_create_mapping(r->fyd);
    return made_node(r, n, set);
}

/* Puts `value` at the dotted `key` of the document, making the mappings and lists on the way. */
static int graft(reader *r, int set, const char *key, size_t keylen, struct fy_node *value)
{
    char got[96];
    const char *end = key + keylen, *p = key;
    struct fy_node *at = fy_document_root(r->fyd);
    for (;;) {
        const char *dot = in_stage_set(key, p) ? NULL : memchr(p, '.', (size_t)(end - p));
        size_t len = dot ? (size_t)(dot - p) : (size_t)(end - p);
        int last = dot == NULL, prefix = p > key ? (int)(p - key - 1) : 0;
        struct fy_node *node = at && fy_node_is_alias(at) ? fy_node_resolve_alias(at) : at;
        struct fy_node *next = NULL;
        if (node && fy_node_is_mapping(node)) {
            struct fy_node_pair *pair = find_pair(node, p, len);
            if (!last && pair && !is_null(fy_node_pair_value(pair))) {
                next = fy_node_pair_value(pair);
            } else {
                next = last ? value : made_step(r, set, key, dot + 1, end);
                if (!next) return out_of_memory(r);
                if (pair) {
                    if (fy_node_pair_set_value(pair, next) != 0) {
                        if (next != value) fy_node_free(next);
                        return out_of_memory(r);
                    }
                } else {
                    struct fy_node *name =
                        made_node(r, fy_node_create_scalar_copy(r->fyd, p, len), set);
                    if (!name || fy_node_mapping_append(node, name, next) != 0) {
                        if (name) fy_node_free(name);
                        if (next != value) fy_node_free(next);
                        return out_of_memory(r);
                    }
                }
            }
        } else if (node && fy_node_is_sequence(node)) {
            int index = path_index(p, len), count = fy_node_sequence_item_count(node);
            if (index < 0)
                return set_fail(r, set, "%.*s is a list: '%.*s' is not an index (0, 1, ...)",
                                prefix, key, (int)len, p);
            if (index > count)
                return set_fail(r, set,
                                "%.*s has %d item%s: index %d is past its end (index %d appends)",
                                prefix, key, count, count == 1 ? "" : "s", index, count);
            struct fy_node *item = index < count ? item_at(node, index) : NULL;
            if (!last && item && !is_null(item)) {
                next = item;
            } else {
                next = last ? value : made_step(r, set, key, dot + 1, end);
                if (!next) return out_of_memory(r);
                int rc = item ? fy_node_sequence_insert_after(node, item, next)
                              : fy_node_sequence_append(node, next);
                if (rc != 0) {
                    if (next != value) fy_node_free(next);
                    return out_of_memory(r);
                }
                if (item && fy_node_sequence_remove(node, item)) fy_node_free(item);
            }
        } else {
            return set_fail(r, set, "%.*s is %s, not a mapping or a list: it has no key '%.*s'",
                            prefix, key, describe(node, got, sizeof got), (int)len, p);
        }
        if (last) return MF_OK;
        at = next;
        p = dot + 1;
    }
}

/* One --set KEY=VALUE, applied to the document. */
static int apply_set(reader *r, int set)
{
    const char *s = r->sets[set];
    const char *eq = s ? strchr(s, '=') : NULL;
    if (!eq || eq == s)
        return set_fail(r, set,
                        "--set takes KEY=VALUE: a dotted key and a YAML value, as "
                        "discretization.nodes=41");
    size_t keylen = (size_t)(eq - s);
    for (const char *p = s; p <= eq; p++)
        if ((p == s || p[-1] == '.') && (*p == '.' || *p == '='))
            return set_fail(r, set, "'%.*s' is not a dotted key: it has an empty part", (int)keylen,
                            s);
    if (!valid_utf8(s, keylen)) return set_fail(r, set, "the key is not valid UTF-8");
    const char *text = eq + 1;
    int rc = screen_text(r, text, strlen(text), set);
    if (rc) return rc;
    struct fy_node *value = NULL;
    if ((rc = compose(r, text, strlen(text), set, &value))) return rc;
    if (!value) return set_fail(r, set, "the value after '=' is empty");
    rc = graft(r, set, s, keylen, value);
    if (rc && !fy_node_is_attached(value)) fy_node_free(value);
    return rc;
}

/* ---- reading ----------------------------------------------------------------------------------
 */

mf_model *mf_model_parse(const char *text, size_t len, const char *name, int nset,
                         const char *const *sets, mf_error *err)
{
    mf_error scratch;
    reader r;
    memset(&r, 0, sizeof r);
    r.name = name ? name : "model";
    r.nset = nset > 0 && sets ? nset : 0;
    r.sets = sets;
    r.err = err ? err : &scratch;
    memset(r.err, 0, sizeof *r.err);

    mf_model *m = NULL;
    struct fy_node *root = NULL;
    int rc = MF_OK;
    if (!text || len == 0) {
        rc = mf_error_at(r.err, MF_EINPUT, r.name, 0, 0, "empty model file");
        goto done;
    }
    if ((rc = screen_text(&r, text, len, -1))) goto done;
    struct fy_diag_cfg dc;
    fy_diag_cfg_default(&dc);
    dc.fp = NULL;
    dc.output_fn = keep_output;
    dc.user = &r;
    dc.colorize = false;
    if (!(r.diag = fy_diag_create(&dc))) {
        rc = out_of_memory(&r);
        goto done;
    }
    fy_diag_set_collect_errors(r.diag, true);
    if ((rc = compose(&r, text, len, -1, &root))) goto done;
    if (!root || is_null(root)) {
        rc = mf_error_at(r.err, MF_EINPUT, r.name, 0, 0, "empty model file");
        goto done;
    }
    if (!fy_node_is_mapping(root)) {
        char got[96];
        rc = fail(&r, root, "the model must be a mapping of keys such as rod: and ends: (got %s)",
                  describe(root, got, sizeof got));
        goto done;
    }
    for (int i = 0; i < r.nset && rc == MF_OK; i++)
        rc = apply_set(&r, i);
    if (rc) goto done;
    if (!(m = malloc(sizeof *m))) {
        rc = out_of_memory(&r);
        goto done;
    }
    mf_model_defaults(m);
    if (!(m->source = strdup(r.name))) {
        rc = out_of_memory(&r);
        goto done;
    }
    if ((rc = read_model(&r, fy_document_root(r.fyd), m)) ||
        (rc = mf_model_check(m, r.err, locate_in_document, &r)) || (rc = check_stage_ends(&r, m)))
        goto done;
done:
    if (r.fyd) fy_document_destroy(r.fyd);
    if (r.diag) fy_diag_destroy(r.diag);
    while (r.origins) {
        origin_block *next = r.origins->next;
        free(r.origins);
        r.origins = next;
    }
    if (rc != MF_OK) {
        mf_model_free(m);
        return NULL;
    }
    r.err->code = MF_OK;
    return m;
}

mf_model *mf_model_read(const char *path, int nset, const char *const *sets, mf_error *err)
{
    mf_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    const char *name = path ? path : "";
    FILE *f = path ? fopen(path, "rb") : NULL;
    if (!f) {
        mf_error_at(err, MF_EIO, name, 0, 0, "cannot open the model file: %s",
                    strerror(path ? errno : ENOENT));
        return NULL;
    }
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap);
    int failed = !text;
    while (!failed) {
        if (len == cap) {
            char *more = cap >= (size_t)MAX_FILE_BYTES ? NULL : realloc(text, 2 * cap);
            if (!more) {
                failed = 1;
                break;
            }
            text = more;
            cap *= 2;
        }
        size_t got = fread(text + len, 1, cap - len, f);
        len += got;
        if (got == 0) break;
    }
    int read_error = ferror(f);
    int saved_errno = errno;
    fclose(f);
    mf_model *m = NULL;
    if (failed && len >= (size_t)MAX_FILE_BYTES)
        mf_error_at(err, MF_EINPUT, name, 0, 0, "the model file is larger than %ld MB",
                    MAX_FILE_BYTES / (1024 * 1024));
    else if (failed)
        mf_error_at(err, MF_ENOMEM, name, 0, 0, "out of memory reading the model file");
    else if (read_error)
        mf_error_at(err, MF_EIO, name, 0, 0, "cannot read the model file: %s",
                    strerror(saved_errno));
    else
        m = mf_model_parse(text, len, name, nset, sets, err);
    free(text);
    return m;
}

int mf_model_fuzz_one(const uint8_t *data, size_t size)
{
    mf_error err;
    mf_model *m = mf_model_parse((const char *)data, size, "fuzz", 0, NULL, &err);
    if (!m) return 0;
    if (mf_model_validate(m, &err) != MF_OK)
        abort(); /* the reader accepted what the rules reject */
    char *written = NULL;
    size_t length = 0;
    FILE *out = open_memstream(&written, &length);
    if (out) {
        int rc = mf_model_write_yaml(m, out);
        fclose(out);
        if (rc == 0) {
            mf_model *back = mf_model_parse(written, length, "fuzz-written", 0, NULL, &err);
            if (!back) abort(); /* the writer wrote what the reader rejects */
            mf_model_free(back);
        }
        free(written);
    }
    mf_model_free(mf_model_copy(m));
    mf_model_free(m);
    return 0;
}
