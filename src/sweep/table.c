/* The table of a sweep (docs/sweeps.md "The table"): its columns, a row of CSV cells per case,
 * DIR/sweep.csv and DIR/sweep.json written whole (temporary name, renamed), the journal
 * DIR/sweep.partial.csv that a killed sweep leaves behind, and --resume from both. */
#include "sweep.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The columns after the case's keys; design numbers first, as the contract lists them. */
static const char *const fixed_cols[] = {
    "status",           "failure_kind",      "iterations",      "seconds",
    "max_tension",      "max_tension_s",     "min_bend_radius", "start_reaction_x",
    "start_reaction_y", "start_reaction_z",  "end_reaction_x",  "end_reaction_y",
    "end_reaction_z",   "min_bend_radius_s", "steps",           "unstable_steps",
    "error_position",   "error_tension",     "error_reactions"};
#define NFIXED ((int)(sizeof fixed_cols / sizeof fixed_cols[0]))

static char *dup_text(const char *s)
{
    size_t n = strlen(s) + 1;
    char *t = malloc(n);
    if (t) memcpy(t, s, n);
    return t;
}

void mf_sweep_cells_free(char **cells)
{
    for (int i = 0; cells && cells[i]; i++)
        free(cells[i]);
    free(cells);
}

char **mf_sweep_csv_record(const char **pp, int *ncells)
{
    const char *p = *pp;
    int n = 0, cap = 8;
    char **cells = calloc((size_t)cap + 1, sizeof *cells);
    size_t bcap = 64;
    char *buf = malloc(bcap);
    if (!cells || !buf) goto fail;
    for (;;) {
        size_t len = 0;
        int quoted = *p == '"';
        if (quoted) p++;
        for (;; p++) {
            if (!*p) break;
            if (quoted && *p == '"') {
                if (p[1] == '"') {
                    p++;
                } else {
                    quoted = 0;
                    continue;
                }
            } else if (!quoted && (*p == ',' || *p == '\n' || (*p == '\r' && p[1] == '\n'))) {
                break;
            }
            if (len + 2 > bcap) {
                char *bigger = realloc(buf, bcap *= 2);
                if (!bigger) goto fail;
                buf = bigger;
            }
            buf[len++] = *p;
        }
        buf[len] = '\0';
        if (n >= cap) {
            char **bigger = realloc(cells, ((size_t)(cap *= 2) + 1) * sizeof *cells);
            if (!bigger) goto fail;
            cells = bigger;
        }
        if (!(cells[n] = dup_text(buf))) goto fail;
        cells[++n] = NULL;
        if (*p == ',') {
            p++;
            continue;
        }
        if (*p == '\r') p++;
        if (*p == '\n') p++;
        break;
    }
    free(buf);
    *pp = p;
    *ncells = n;
    return cells;
fail:
    free(buf);
    mf_sweep_cells_free(cells);
    return NULL;
}

int mf_sweep_table_init(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err)
{
    memset(t, 0, sizeof *t);
    t->journal = -1;
    int n = 1 + plan->nkeys + NFIXED + (plan->touchdown ? 1 : 0) + 3 * plan->nattach +
            plan->nsys + MF_SWEEP_SEG_COLS * plan->nseg + 1;
    t->cols = calloc((size_t)n, sizeof *t->cols);
    t->rows = calloc((size_t)plan->ncases, sizeof *t->rows);
    if (!t->cols || !t->rows) return mf_sweep_no_memory(err);
    t->ncols = n;
    t->nrows = plan->ncases;
    t->status_col = 1 + plan->nkeys;
    t->journal = -1;
    int c = 0;
    t->cols[c++] = dup_text("case");
    for (int k = 0; k < plan->nkeys; k++)
        t->cols[c++] = dup_text(plan->keys[k]);
    for (int k = 0; k < NFIXED; k++)
        t->cols[c++] = dup_text(fixed_cols[k]);
    if (plan->touchdown) t->cols[c++] = dup_text("touchdown_s");
    for (int a = 0; a < plan->nattach; a++)
        for (int x = 0; x < 3; x++) {
            char name[64];
            snprintf(name, sizeof name, "attachment_%d_reaction_%c", a + 1, "xyz"[x]);
            t->cols[c++] = dup_text(name);
        }
    for (int k = 0; k < plan->nsys; k++)
        t->cols[c++] = dup_text(plan->sys_cols[k]);
    static const char *const seg_cols[MF_SWEEP_SEG_COLS] = {
        "max_tension", "max_tension_s", "utilization", "min_bend_radius", "min_bend_radius_s"};
    for (int g = 0; g < plan->nseg; g++)
        for (int k = 0; k < MF_SWEEP_SEG_COLS; k++) {
            char name[64];
            snprintf(name, sizeof name, "segment_%d_%s", g + 1, seg_cols[k]);
            t->cols[c++] = dup_text(name);
        }
    t->cols[c++] = dup_text("message");
    for (int k = 0; k < n; k++)
        if (!t->cols[k]) return mf_sweep_no_memory(err);
    return MF_OK;
}

void mf_sweep_table_free(mf_sweep_table *t)
{
    for (int r = 0; t->rows && r < t->nrows; r++)
        mf_sweep_cells_free(t->rows[r]);
    for (int k = 0; t->cols && k < t->ncols; k++)
        free(t->cols[k]);
    free(t->rows);
    free(t->cols);
    if (t->journal >= 0) close(t->journal);
    memset(t, 0, sizeof *t);
    t->journal = -1;
}

/* %.17g (the result document's form: the same digits as `mfrod solve --json`), no "-0". */
static char *number(double v)
{
    char text[40];
    if (v == 0.0) v = 0.0;
    snprintf(text, sizeof text, "%.17g", v);
    return dup_text(text);
}

static char *integer(long v)
{
    char text[24];
    snprintf(text, sizeof text, "%ld", v);
    return dup_text(text);
}

static char **row_of(const mf_sweep_table *t, const mf_sweep_plan *plan, const mf_sweep_result *r)
{
    static const char *const status[] = {"converged", "failed", "invalid"};
    char **cells = calloc((size_t)t->ncols + 1, sizeof *cells);
    if (!cells) return NULL;
    int c = 0, ok = 1;
    cells[c++] = integer(r->index + 1);
    for (int k = 0; k < plan->nkeys; k++)
        cells[c++] = dup_text(plan->values[(long)r->index * plan->nkeys + k]);
    int s = r->status >= 0 && r->status <= 2 ? r->status : 1;
    cells[c++] = dup_text(status[s]);
    cells[c++] = dup_text(r->failure_kind);
    /* Not known of a case that was not solved, or whose worker was lost under it. */
    int unknown = s == MF_SWEEP_INVALID || !strcmp(r->failure_kind, "timeout") ||
                  !strcmp(r->failure_kind, "crashed");
    cells[c++] = unknown ? dup_text("") : integer(r->iterations);
    cells[c++] = number(r->seconds);
    const double design[] = {r->max_tension, r->max_tension_s,    r->min_bend_radius, r->start[0],
                             r->start[1],    r->start[2],         r->end[0],          r->end[1],
                             r->end[2],      r->min_bend_radius_s};
    for (int k = 0; k < 10; k++) {
        int bend = k == 2 || k == 9, reaction = k >= 3 && k <= 8;
        cells[c++] = r->has_summary && (!bend || r->has_bend) && (!reaction || r->has_reactions)
                         ? number(design[k])
                         : dup_text("");
    }
    cells[c++] = unknown ? dup_text("") : integer(r->steps);
    cells[c++] = unknown ? dup_text("") : integer(r->unstable_steps);
    for (int q = 0; q < 3; q++)
        cells[c++] = r->has_summary && isfinite(r->error[q]) ? number(r->error[q]) : dup_text("");
    if (plan->touchdown) cells[c++] = r->has_touchdown ? number(r->touchdown_s) : dup_text("");
    for (int a = 0; a < plan->nattach; a++)
        for (int x = 0; x < 3; x++)
            cells[c++] = a < r->nattach ? number(r->attach[a][x]) : dup_text("");
    for (int k = 0; k < plan->nsys; k++)
        cells[c++] = k < r->nsys ? number(r->sys[k]) : dup_text("");
    for (int g = 0; g < plan->nseg; g++)
        for (int k = 0; k < MF_SWEEP_SEG_COLS; k++)
            cells[c++] = r->has_summary && g < r->nseg && isfinite(r->seg[g][k])
                             ? number(r->seg[g][k])
                             : dup_text("");
    cells[c++] = dup_text(r->message);
    for (int k = 0; k < c; k++)
        ok = ok && cells[k];
    if (!ok) {
        for (int k = 0; k < c; k++)
            free(cells[k]);
        free(cells);
        return NULL;
    }
    return cells;
}

static void csv_cell(FILE *f, const char *cell)
{
    size_t n = strlen(cell);
    int quote =
        strpbrk(cell, ",\"\r\n") != NULL || (n > 0 && (cell[0] == ' ' || cell[n - 1] == ' '));
    if (!quote) {
        fputs(cell, f);
        return;
    }
    fputc('"', f);
    for (const char *c = cell; *c; c++) {
        if (*c == '"') fputc('"', f);
        fputc(*c, f);
    }
    fputc('"', f);
}

static void csv_record(FILE *f, char *const *cells, int n)
{
    for (int k = 0; k < n; k++) {
        if (k) fputc(',', f);
        csv_cell(f, cells[k]);
    }
    fputc('\n', f);
}

/* Whether the case's row (cells) has the keys of case `index` of the plan. */
static int same_case(const mf_sweep_plan *plan, char **cells, int ncells, int index)
{
    if (!plan->values || ncells < 1 + plan->nkeys) return 0;
    for (int k = 0; k < plan->nkeys; k++)
        if (!cells[1 + k] || strcmp(cells[1 + k], plan->values[(long)index * plan->nkeys + k]) != 0)
            return 0;
    return 1;
}

static void count(mf_sweep_table *t, char **cells, int sign)
{
    t->done += sign;
    if (strcmp(cells[t->status_col], "converged") != 0) t->failed += sign;
}

static int resume_from(mf_sweep_table *t, const mf_sweep_plan *plan, const char *path,
                       mf_error *err)
{
    if (access(path, F_OK) != 0) return MF_OK; /* nothing to resume from */
    char *text = mf_sweep_read_file(path, err);
    if (!text) return err ? err->code : MF_EIO;
    char *last = strrchr(text, '\n'); /* a record torn by a kill is dropped */
    if (last)
        last[1] = '\0';
    else
        text[0] = '\0';
    const char *p = text;
    int n, rc = MF_OK, header = 1;
    char **cells;
    while (*p && (cells = mf_sweep_csv_record(&p, &n))) {
        if (header) {
            int same = n == t->ncols;
            for (int k = 0; same && k < n; k++)
                same = !strcmp(cells[k], t->cols[k]);
            mf_sweep_cells_free(cells);
            header = 0;
            if (!same) {
                rc = mf_error_at(err, MF_EINPUT, path, 1, 0,
                                 "its columns are not this sweep's: cannot resume (remove it, "
                                 "or run without --resume)");
                break;
            }
            continue;
        }
        char *end = NULL;
        long c = n == t->ncols ? strtol(cells[0], &end, 10) : 0;
        if (c >= 1 && c <= t->nrows && end && !*end && same_case(plan, cells, n, (int)c - 1)) {
            if (t->rows[c - 1]) {
                count(t, t->rows[c - 1], -1);
                mf_sweep_cells_free(t->rows[c - 1]);
            }
            t->rows[c - 1] = cells;
            count(t, cells, 1);
        } else
            mf_sweep_cells_free(cells);
    }
    free(text);
    return rc;
}

int mf_sweep_table_resume(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/sweep.csv", plan->outdir);
    int rc = resume_from(t, plan, path, err);
    snprintf(path, sizeof path, "%s/sweep.partial.csv", plan->outdir);
    return rc == MF_OK ? resume_from(t, plan, path, err) : rc;
}

static int make_dirs(const char *dir, mf_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s", dir);
    for (char *c = path + 1;; c++) {
        int at_end = *c == '\0';
        if (*c == '/' || at_end) {
            *c = '\0';
            if (mkdir(path, 0777) != 0 && errno != EEXIST)
                return mf_error_at(err, MF_EIO, path, 0, 0, "cannot make the directory: %s",
                                   strerror(errno));
            if (at_end) break;
            *c = '/';
        }
    }
    return MF_OK;
}

/* Writes path whole: to a temporary name, renamed. */
static int write_whole(const char *path,
                       void (*fill)(FILE *, const mf_sweep_table *, const mf_sweep_plan *),
                       const mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) return mf_error_at(err, MF_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
    fill(f, t, plan);
    int bad = fflush(f) != 0 || ferror(f);
    bad = fclose(f) != 0 || bad;
    if (bad || rename(tmp, path) != 0) {
        remove(tmp);
        return mf_error_at(err, MF_EIO, path, 0, 0, "cannot write");
    }
    return MF_OK;
}

static void fill_csv(FILE *f, const mf_sweep_table *t, const mf_sweep_plan *plan)
{
    (void)plan;
    csv_record(f, t->cols, t->ncols);
    for (int r = 0; r < t->nrows; r++)
        if (t->rows[r]) csv_record(f, t->rows[r], t->ncols);
}

static void json_text(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(f, "\\u%04x", *c);
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

static void fill_json(FILE *f, const mf_sweep_table *t, const mf_sweep_plan *plan)
{
    fprintf(f, "{\"mfrod\": \"%s\", \"model\": ", MF_VERSION);
    json_text(f, plan->model_name);
    fputs(", \"columns\": [", f);
    for (int k = 0; k < t->ncols; k++) {
        if (k) fputs(", ", f);
        json_text(f, t->cols[k]);
    }
    fputs("],\n \"cases\": [", f);
    int first = 1;
    int text_from = 1 + plan->nkeys; /* status, failure_kind: text; message: text */
    for (int r = 0; r < t->nrows; r++) {
        char **cells = t->rows[r];
        if (!cells) continue;
        fputs(first ? "\n  {" : ",\n  {", f);
        first = 0;
        for (int k = 0; k < t->ncols; k++) {
            if (k) fputs(", ", f);
            json_text(f, t->cols[k]);
            fputs(": ", f);
            int text = (k >= 1 && k < text_from + 2) || k == t->ncols - 1;
            if (text)
                json_text(f, cells[k]);
            else if (!cells[k][0])
                fputs("null", f);
            else
                fputs(cells[k], f);
        }
        fputc('}', f);
    }
    fputs("]}\n", f);
}

int mf_sweep_journal_open(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err)
{
    int rc = make_dirs(plan->outdir, err);
    char path[4096];
    snprintf(path, sizeof path, "%s/sweep.partial.csv", plan->outdir);
    if (rc == MF_OK) rc = write_whole(path, fill_csv, t, plan, err);
    if (rc != MF_OK) return rc;
    t->journal = open(path, O_WRONLY | O_APPEND);
    if (t->journal < 0)
        return mf_error_at(err, MF_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
    return MF_OK;
}

int mf_sweep_table_put(mf_sweep_table *t, const mf_sweep_plan *plan, const mf_sweep_result *r)
{
    if (r->index < 0 || r->index >= t->nrows) return MF_EINTERNAL;
    char **cells = row_of(t, plan, r);
    if (!cells) return MF_ENOMEM;
    if (t->rows[r->index]) { /* cannot happen: each case is handed out once */
        mf_sweep_cells_free(cells);
        return MF_EINTERNAL;
    }
    t->rows[r->index] = cells;
    count(t, cells, 1);
    if (t->journal >= 0) { /* one write(): a kill leaves whole records, or one torn last one */
        char *line = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&line, &len);
        if (f) {
            csv_record(f, cells, t->ncols);
            fclose(f);
            if (line && write(t->journal, line, len) != (ssize_t)len) {
                close(t->journal);
                t->journal = -1;
            }
            free(line);
        }
    }
    return MF_OK;
}

int mf_sweep_table_write(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err)
{
    char path[4096];
    int rc = make_dirs(plan->outdir, err);
    snprintf(path, sizeof path, "%s/sweep.csv", plan->outdir);
    if (rc == MF_OK) rc = write_whole(path, fill_csv, t, plan, err);
    snprintf(path, sizeof path, "%s/sweep.json", plan->outdir);
    if (rc == MF_OK) rc = write_whole(path, fill_json, t, plan, err);
    if (rc == MF_OK) {
        if (t->journal >= 0) close(t->journal);
        t->journal = -1;
        snprintf(path, sizeof path, "%s/sweep.partial.csv", plan->outdir);
        remove(path);
    }
    return rc;
}
