/* The plan of a sweep (docs/sweeps.md): the base model, read and validated once, its sweep:
 * section (if any) blanked out of the text so the model reader never sees it, and the cases,
 * from a CSV file or from the section's product and zipped lists. */
#include "sweep.h"

#include <libfyaml.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CASES 10000000L

char *mf_sweep_read_file(const char *path, mf_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        mf_error_at(err, MF_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
        return NULL;
    }
    long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    char *text = size >= 0 && fseek(f, 0, SEEK_SET) == 0 ? malloc((size_t)size + 1) : NULL;
    size_t got = text ? fread(text, 1, (size_t)size, f) : 0;
    int bad = ferror(f);
    fclose(f);
    if (!text || bad || got != (size_t)size) {
        free(text);
        mf_error_at(err, text ? MF_EIO : MF_ENOMEM, path, 0, 0,
                    text ? "cannot read" : "cannot read: too large, or out of memory");
        return NULL;
    }
    text[got] = '\0';
    return text;
}

/* Blanks the root mapping's `sweep:` key and value in text (spaces, line breaks kept: every other
 * place keeps its line and column). Returns 1 when there was one, 0 otherwise. */
static int blank_sweep_section(char *text, size_t len)
{
    struct fy_parse_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS | FYPCF_JSON_NONE;
    struct fy_parser *fyp = fy_parser_create(&cfg);
    if (!fyp) return 0;
    if (fy_parser_set_string(fyp, text, len) != 0) {
        fy_parser_destroy(fyp);
        return 0;
    }
    int level = 0, root_map = 0, expect_key = 1, capturing = 0, found = 0;
    size_t start = 0, end = 0;
    struct fy_event *fye;
    while ((fye = fy_parser_parse(fyp))) {
        const struct fy_mark *a = fy_event_start_mark(fye), *b = fy_event_end_mark(fye);
        enum fy_event_type type = fye->type;
        int opens = type == FYET_MAPPING_START || type == FYET_SEQUENCE_START;
        int closes = type == FYET_MAPPING_END || type == FYET_SEQUENCE_END;
        int leaf = type == FYET_SCALAR || type == FYET_ALIAS;
        if (level == 0 && opens) root_map = type == FYET_MAPPING_START;
        if (capturing && b && b->input_pos <= len && b->input_pos > end &&
            (leaf || (closes && b->input_pos > 0 &&
                      (text[b->input_pos - 1] == ']' || text[b->input_pos - 1] == '}'))))
            end = b->input_pos; /* a block collection's end mark may lie on the next key */
        if (root_map && level == 1 && (leaf || opens)) {
            if (expect_key) {
                size_t n = 0;
                const char *key = leaf && type == FYET_SCALAR && fye->scalar.value
                                      ? fy_token_get_text(fye->scalar.value, &n)
                                      : NULL;
                if (!found && key && n == 5 && !memcmp(key, "sweep", 5) && a) {
                    capturing = found = 1;
                    start = a->input_pos;
                    end = b ? b->input_pos : start;
                }
            }
            if (leaf) expect_key = !expect_key;
        }
        if (opens) level++;
        if (closes && --level == 1 && root_map) {
            expect_key = 1;
            if (capturing) capturing = 0;
        }
        if (leaf && root_map && level == 1 && expect_key && capturing && end > start)
            capturing = 0; /* a scalar value ended the pair */
        fy_parser_event_free(fyp, fye);
    }
    fy_parser_destroy(fyp);
    if (!found || end <= start || end > len) return 0;
    for (size_t i = start; i < end; i++)
        if (text[i] != '\n' && text[i] != '\r') text[i] = ' ';
    return 1;
}

/* The YAML text of a node on one line (the value handed to mf_model_set). */
static char *node_text(struct fy_node *n)
{
    char *s = fy_emit_node_to_string(
        n, (enum fy_emitter_cfg_flags)(FYECF_MODE_FLOW_ONELINE | FYECF_WIDTH_INF));
    if (!s) return NULL;
    size_t k = strlen(s);
    while (k > 0 && (s[k - 1] == '\n' || s[k - 1] == ' '))
        s[--k] = '\0';
    return s;
}

/* A factor of the product: `nkeys` keys that move together over `n` values each. */
typedef struct {
    struct fy_node *values; /* a sequence, or one value */
} key_list;

typedef struct {
    int first_key, nkeys, n;
    key_list *lists; /* [nkeys] */
} factor;

static int list_length(struct fy_node *v)
{
    return fy_node_is_sequence(v) ? fy_node_sequence_item_count(v) : 1;
}

static struct fy_node *list_item(struct fy_node *v, int i)
{
    return fy_node_is_sequence(v) ? fy_node_sequence_get_by_index(v, i) : v;
}

static int add_key(mf_sweep_plan *plan, struct fy_node *key, int cap, mf_error *err)
{
    if (plan->nkeys >= cap) return mf_error_set(err, MF_EINPUT, "too many sweep keys");
    const char *k = fy_node_get_scalar0(key);
    if (!k || !k[0])
        return mf_error_at(err, MF_EINPUT, plan->model_name, 0, 0,
                           "sweep: every key is a dotted model key (as --set)");
    plan->keys[plan->nkeys] = strdup(k);
    if (!plan->keys[plan->nkeys]) return mf_sweep_no_memory(err);
    plan->nkeys++;
    return MF_OK;
}

/* The cases of the sweep: section: the product of its `product` keys (each a list) and its `zip`
 * groups (a mapping of lists of one length, or a list of such mappings), the first slowest. */
static int cases_from_section(mf_sweep_plan *plan, struct fy_node *sweep, mf_error *err)
{
    const char *name = plan->model_name;
    if (!fy_node_is_mapping(sweep))
        return mf_error_at(err, MF_EINPUT, name, 0, 0,
                           "sweep: must be a mapping with product: and/or zip:");
    int cap = 0;
    void *it = NULL;
    struct fy_node_pair *pair;
    while ((pair = fy_node_mapping_iterate(sweep, &it))) {
        const char *k = fy_node_get_scalar0(fy_node_pair_key(pair));
        struct fy_node *v = fy_node_pair_value(pair);
        if (!k || (strcmp(k, "product") != 0 && strcmp(k, "zip") != 0))
            return mf_error_at(err, MF_EINPUT, name, 0, 0, "sweep: unknown key '%s' (product, zip)",
                               k ? k : "?");
        if (!v) continue;
        if (fy_node_is_mapping(v))
            cap += fy_node_mapping_item_count(v);
        else if (!strcmp(k, "zip") && fy_node_is_sequence(v)) {
            for (int g = 0; g < fy_node_sequence_item_count(v); g++) {
                struct fy_node *grp = fy_node_sequence_get_by_index(v, g);
                if (!grp || !fy_node_is_mapping(grp))
                    return mf_error_at(err, MF_EINPUT, name, 0, 0,
                                       "sweep.zip: a list of mappings of lists");
                cap += fy_node_mapping_item_count(grp);
            }
        } else
            return mf_error_at(err, MF_EINPUT, name, 0, 0,
                               "sweep.%s: a mapping of dotted keys to lists", k);
    }
    if (cap == 0) return mf_error_at(err, MF_EINPUT, name, 0, 0, "sweep: has no keys");
    plan->keys = calloc((size_t)cap, sizeof *plan->keys);
    factor *f = calloc((size_t)cap, sizeof *f);
    key_list *lists = calloc((size_t)cap, sizeof *lists);
    int nf = 0, rc = MF_OK;
    if (!plan->keys || !f || !lists) rc = mf_sweep_no_memory(err);
    it = NULL;
    while (rc == MF_OK && (pair = fy_node_mapping_iterate(sweep, &it))) {
        int zip = !strcmp(fy_node_get_scalar0(fy_node_pair_key(pair)), "zip");
        struct fy_node *v = fy_node_pair_value(pair);
        int ngroups = !v ? 0 : fy_node_is_mapping(v) ? 1 : fy_node_sequence_item_count(v);
        for (int g = 0; rc == MF_OK && g < ngroups; g++) {
            struct fy_node *grp = fy_node_is_mapping(v) ? v : fy_node_sequence_get_by_index(v, g);
            void *jt = NULL;
            struct fy_node_pair *kv;
            if (zip) f[nf] = (factor){plan->nkeys, 0, -1, lists + plan->nkeys};
            while (rc == MF_OK && (kv = fy_node_mapping_iterate(grp, &jt))) {
                struct fy_node *values = fy_node_pair_value(kv);
                int n = values ? list_length(values) : 0;
                if (n == 0) {
                    rc = mf_error_at(err, MF_EINPUT, name, 0, 0, "sweep: '%s' has no values",
                                     fy_node_get_scalar0(fy_node_pair_key(kv)));
                    break;
                }
                lists[plan->nkeys].values = values;
                if (!zip)
                    f[nf++] = (factor){plan->nkeys, 1, n, lists + plan->nkeys};
                else if (f[nf].n >= 0 && f[nf].n != n)
                    rc = mf_error_at(err, MF_EINPUT, name, 0, 0,
                                     "sweep.zip: '%s' has %d values, the group's first key %d "
                                     "(zipped lists have one length)",
                                     fy_node_get_scalar0(fy_node_pair_key(kv)), n, f[nf].n);
                else {
                    f[nf].n = n;
                    f[nf].nkeys++;
                }
                if (rc == MF_OK) rc = add_key(plan, fy_node_pair_key(kv), cap, err);
            }
            if (zip && f[nf].nkeys > 0) nf++;
        }
    }
    long total = 1;
    for (int i = 0; rc == MF_OK && i < nf; i++)
        if ((total *= f[i].n) > MAX_CASES)
            rc = mf_error_at(err, MF_EINPUT, name, 0, 0, "sweep: more than %ld cases", MAX_CASES);
    if (rc == MF_OK) {
        plan->ncases = (int)total;
        plan->values = calloc((size_t)total * (size_t)plan->nkeys, sizeof *plan->values);
        if (!plan->values) rc = mf_sweep_no_memory(err);
    }
    for (long c = 0; rc == MF_OK && c < total; c++) {
        long rest = c;
        for (int i = nf - 1; i >= 0 && rc == MF_OK; i--) { /* the last factor fastest */
            int at = (int)(rest % f[i].n);
            rest /= f[i].n;
            for (int k = 0; k < f[i].nkeys; k++) {
                char *s = node_text(list_item(f[i].lists[k].values, at));
                if (!s) rc = mf_sweep_no_memory(err);
                plan->values[c * plan->nkeys + f[i].first_key + k] = s;
            }
        }
    }
    free(f);
    free(lists);
    return rc;
}

static char *trimmed(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        n--;
    char *t = malloc(n + 1);
    if (t) {
        memcpy(t, s, n);
        t[n] = '\0';
    }
    return t;
}

/* The cases of a CSV file: a header of dotted keys, a row a case; blank lines are skipped. */
static int cases_from_csv(mf_sweep_plan *plan, const char *path, mf_error *err)
{
    char *text = mf_sweep_read_file(path, err);
    if (!text) return err ? err->code : MF_EIO;
    const char *p = text;
    int line = 1, n = 0, rc = MF_OK, cap = 0;
    char **cells = NULL;
    while (*p) {
        int at = line;
        for (const char *q = p; *q && *q != '\n'; q++) /* blank line */
            if (*q != ' ' && *q != '\t' && *q != '\r') goto record;
        line++;
        p += strcspn(p, "\n");
        if (*p) p++;
        continue;
    record : {
        const char *before = p;
        cells = mf_sweep_csv_record(&p, &n);
        for (const char *c = before; c < p; c++) /* the record's lines, quoted breaks too */
            if (*c == '\n') line++;
    }
        if (!cells) {
            rc = mf_sweep_no_memory(err);
            break;
        }
        if (!plan->keys) {
            plan->keys = calloc((size_t)n, sizeof *plan->keys);
            if (!plan->keys) rc = mf_sweep_no_memory(err);
            for (int k = 0; rc == MF_OK && k < n; k++) {
                plan->keys[k] = trimmed(cells[k]);
                if (!plan->keys[k])
                    rc = mf_sweep_no_memory(err);
                else if (!plan->keys[k][0] || strchr(plan->keys[k], '='))
                    rc = mf_error_at(err, MF_EINPUT, path, at, 0,
                                     "header cell %d: a dotted model key as --set takes "
                                     "(got '%s')",
                                     k + 1, plan->keys[k]);
                plan->nkeys = k + 1;
            }
        } else if (n != plan->nkeys) {
            rc = mf_error_at(err, MF_EINPUT, path, at, 0, "a case has %d cells, the header %d keys",
                             n, plan->nkeys);
        } else {
            if (plan->ncases >= cap) {
                cap = cap ? 2 * cap : 64;
                char **bigger =
                    realloc(plan->values, (size_t)cap * (size_t)n * sizeof *plan->values);
                if (!bigger)
                    rc = mf_sweep_no_memory(err);
                else
                    plan->values = bigger;
            }
            for (int k = 0; rc == MF_OK && k < n; k++) {
                char *v = trimmed(cells[k]);
                if (!v) rc = mf_sweep_no_memory(err);
                plan->values[(size_t)plan->ncases * (size_t)n + (size_t)k] = v;
            }
            if (rc == MF_OK) plan->ncases++;
        }
        mf_sweep_cells_free(cells);
        cells = NULL;
        if (rc != MF_OK) break;
    }
    free(text);
    if (rc == MF_OK && plan->nkeys == 0)
        rc = mf_error_at(err, MF_EINPUT, path, 0, 0, "no header: the first line names the keys");
    if (rc == MF_OK && plan->ncases == 0)
        rc = mf_error_at(err, MF_EINPUT, path, 0, 0, "no case: a row a case after the header");
    return rc;
}

/* A system's columns: each body's six coordinates and each free point's three (where the case
 * put them), then each line's start and end tension; the first MF_SWEEP_MAX_SYS. */
static int system_columns(mf_sweep_plan *plan, const mf_solver_handle *s, mf_error *err)
{
    static const char *const dof[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    int nl = mf_solver_nlines(s, NULL), nc = mf_solver_nconnections(s, NULL);
    plan->nsys = 0;
    if (nl <= 0) return MF_OK;
    plan->sys_cols = calloc(MF_SWEEP_MAX_SYS, sizeof *plan->sys_cols);
    if (!plan->sys_cols) return mf_sweep_no_memory(err);
    char name[256];
    for (int i = 0; i < nc; i++) {
        int d = 0;
        const char *cn = mf_solver_connection_name(s, i, &d);
        for (int k = 0; cn && k < d && plan->nsys < MF_SWEEP_MAX_SYS; k++) {
            snprintf(name, sizeof name, "%s_%s", cn, dof[k]);
            if (!(plan->sys_cols[plan->nsys++] = strdup(name))) return mf_sweep_no_memory(err);
        }
    }
    for (int l = 0; l < nl; l++)
        for (int e = 0; e < 2 && plan->nsys < MF_SWEEP_MAX_SYS; e++) {
            const char *ln = mf_solver_line_name(s, l);
            snprintf(name, sizeof name, "%s_%s_tension", ln ? ln : "line", e ? "end" : "start");
            if (!(plan->sys_cols[plan->nsys++] = strdup(name))) return mf_sweep_no_memory(err);
        }
    return MF_OK;
}

int mf_sweep_plan_init(mf_sweep_plan *plan, const char *model_path, const char *cases_path,
                       mf_error *err)
{
    memset(plan, 0, sizeof *plan);
    plan->model_name = model_path;
    char *text = mf_sweep_read_file(model_path, err);
    if (!text) return err ? err->code : MF_EIO;
    plan->model_text = text;
    size_t len = strlen(text);
    struct fy_document *doc = NULL;
    if (!cases_path) {
        struct fy_parse_cfg cfg;
        memset(&cfg, 0, sizeof cfg);
        cfg.flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS | FYPCF_JSON_NONE;
        doc = fy_document_build_from_string(&cfg, text, len);
    }
    struct fy_node *root = doc ? fy_document_root(doc) : NULL;
    struct fy_node *section = root && fy_node_is_mapping(root)
                                  ? fy_node_mapping_lookup_by_string(root, "sweep", 5)
                                  : NULL;
    int rc = MF_OK;
    if (!cases_path && section) rc = cases_from_section(plan, section, err);
    if (doc) fy_document_destroy(doc);
    blank_sweep_section(text, len);
    if (rc != MF_OK) return rc;
    /* The base model itself: refused here, nothing is run. */
    mf_model_handle *m = mf_model_from_string(text, model_path, err);
    if (!m) return err ? err->code : MF_EINPUT;
    mf_solver_handle *s = mf_solver_create(m, err);
    char *resolved = s ? mf_model_yaml(m, err) : NULL;
    mf_model_destroy(m);
    if (!s || !resolved) {
        mf_solver_destroy(s);
        return err && err->code ? err->code : MF_EINPUT;
    }
    int na = mf_solver_nattachments(s, NULL);
    plan->nattach = na < 0 ? 0 : na > MF_SWEEP_MAX_ATTACH ? MF_SWEEP_MAX_ATTACH : na;
    int ns = mf_solver_nsegments(s, NULL);
    plan->nseg = ns > 1 ? (ns > MF_SWEEP_MAX_SEG ? MF_SWEEP_MAX_SEG : ns) : 0;
    rc = system_columns(plan, s, err);
    if (rc != MF_OK) {
        mf_free(resolved);
        mf_solver_destroy(s);
        return rc;
    }
    plan->touchdown = !strncmp(resolved, "seabed:", 7) || strstr(resolved, "\nseabed:") ||
                      strstr(resolved, " seabed:");
    mf_free(resolved);
    mf_solver_destroy(s);
    if (cases_path)
        rc = cases_from_csv(plan, cases_path, err);
    else if (!section)
        rc = mf_error_at(err, MF_EINPUT, model_path, 0, 0,
                         "no cases: give a CASES.csv or a sweep: section in the model");
    for (int k = 0; rc == MF_OK && k < plan->nkeys; k++)
        if (plan->keys[k] && strstr(plan->keys[k], "seabed")) plan->touchdown = 1;
    return rc;
}

void mf_sweep_plan_free(mf_sweep_plan *plan)
{
    for (int k = 0; plan->sys_cols && k < plan->nsys; k++)
        free(plan->sys_cols[k]);
    free(plan->sys_cols);
    if (plan->values)
        for (long i = 0; i < (long)plan->ncases * plan->nkeys; i++)
            free(plan->values[i]);
    for (int k = 0; plan->keys && k < plan->nkeys; k++)
        free(plan->keys[k]);
    free(plan->values);
    free(plan->keys);
    free(plan->model_text);
    memset(plan, 0, sizeof *plan);
}
