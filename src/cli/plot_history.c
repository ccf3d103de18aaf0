/* The history figure of `mfrod plot` (README "Plots"): support reactions, tensions, the minimum
 * bend radius and the touchdowns (else the layback) against the 1-based step of a run, the
 * stages marked, and above the upper panels a band that names each stage's span by what its
 * parameter moves (the result document's "stages": load factor 0 -> 1, rod.length 150 -> 180). */
#include "plot_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define WIDTH 1200
#define HEIGHT 1000
#define BAND_ROW_PX 16 /* a stage's row in the band */
#define BAND_ROWS 8    /* at most; a run of more stages reuses them in turn */
#define CHAR_PX 5.6    /* the mean width of a character of the band's 8-point font */

#define MAX_TURNS 6 /* stage parameter values a band label shows: the start, turns, the end */

/* A stage's span of steps (1-based, inclusive), the values its stage parameter went through in
 * order (0 at the stage's start, each value where it turned, under arc length, and the last
 * step's: tau[0 .. ntau-1], `skipped` when turns past MAX_TURNS were left out), and what it
 * moves. */
typedef struct {
    int stage, first, last;
    double tau[MAX_TURNS], prev;
    int ntau, dir, skipped;
    char what[400];
} stage_span;

/* The screen box of a plot area: left, right, bottom, top (fractions of the figure). */
typedef struct {
    double l, r, b, t;
} box;

static void set_box(FILE *g, box a)
{
    fprintf(g, "set lmargin at screen %.4f\nset rmargin at screen %.4f\nset bmargin at screen %.4f\n"
               "set tmargin at screen %.4f\n",
            a.l, a.r, a.b, a.t);
}

/* x ticks of the history: whole steps, at most about 12 of them. */
static void step_axis(FILE *g, int nsteps)
{
    double d = mf_plot_nice_step(nsteps, 12);
    fprintf(g, "set xrange [0.5:%g]\nset xtics %g\nset mxtics 1\nset format x '%%.0f'\n",
            nsteps + 0.5, d < 1 ? 1 : d);
}

/* Dashed lines between stages, and (labels) the stages named along the top where they are wide
 * enough for their label ("stage 12" in a panel of px pixels). */
static void stage_marks(FILE *g, const stage_span *sp, int nsp, int nsteps, int labels, double px)
{
    fputs("unset arrow\nunset label\n", g);
    for (int k = 0; k < nsp; k++) {
        int width = sp[k].last - sp[k].first + 1;
        if (k > 0)
            fprintf(g, "set arrow from first %g, graph 0 to first %g, graph 1 nohead dt 2 lc rgb "
                       "'#777777'\n",
                    sp[k].first - 0.5, sp[k].first - 0.5);
        if (labels && (width * px / nsteps >= CHAR_PX * 10 || nsp == 1))
            fprintf(g, "set label 'stage %d' at first %g, graph 0.96 left font 'sans,8' tc rgb "
                       "'#555555'\n",
                    sp[k].stage, sp[k].first - 0.4);
    }
}

/* Appends printf text to out (of n bytes), cut at its end. */
static void append(char *out, size_t n, const char *text)
{
    size_t k = strlen(out);
    if (k + 1 < n) snprintf(out + k, n - k, "%s", text);
}

/* The values from + tau (to - from) of a key's component at the stage parameters of sp: "0.1 →
 * -8.22 → 8.21 → -12.3" (from and to exactly at 0 and 1; "… →" where turns were left out). */
static void key_path(const stage_span *sp, double from, double to, char *out, size_t n)
{
    for (int k = 0; k < sp->ntau; k++) {
        double tau = sp->tau[k], v = tau == 0.0 ? from : tau == 1.0 ? to : from + tau * (to - from);
        char part[48];
        snprintf(part, sizeof part, "%s%.6g", k ? " → " : " ", v);
        if (k == sp->ntau - 1 && sp->skipped) append(out, n, " → …");
        append(out, n, part);
    }
}

/* What stage sp->stage moves, from the document's "stages", and how far: "rod.length 150 → 180,
 * ends.end.position x 120 → 140" (a vector: only the components that move; the load factor for
 * stage 0), each value where the stage parameter turned (arc length) in between and the last
 * step's at the end (a stage that stopped short ends there). Empty when the document does not
 * say (an older result document). */
static void stage_what(const cJSON *doc, const stage_span *sp, char *out, size_t n)
{
    int sn = sp->stage;
    out[0] = '\0';
    const cJSON *st = NULL;
    for (const cJSON *x = mf_plot_item(doc, "stages") ? mf_plot_item(doc, "stages")->child : NULL; x;
         x = x->next) {
        const cJSON *k = mf_plot_item(x, "stage");
        if (cJSON_IsNumber(k) && k->valueint == sn) st = x;
    }
    const cJSON *keys = st ? mf_plot_item(st, "keys") : NULL;
    for (const cJSON *key = keys && cJSON_IsArray(keys) ? keys->child : NULL; key; key = key->next) {
        const cJSON *name = mf_plot_item(key, "key"), *from = mf_plot_item(key, "from"),
                    *to = mf_plot_item(key, "to");
        if (!cJSON_IsString(name) || !cJSON_IsArray(to)) continue;
        int nt = cJSON_GetArraySize(to), nf = cJSON_IsArray(from) ? cJSON_GetArraySize(from) : 0;
        char part[160];
        if (out[0]) append(out, n, ", ");
        append(out, n, strcmp(name->valuestring, "load_factor") ? name->valuestring : "load factor");
        int moved = 0;
        for (int c = 0; c < nt; c++) {
            const cJSON *a = nf == nt ? cJSON_GetArrayItem(from, c) : NULL, *b = cJSON_GetArrayItem(to, c);
            int has_from = a && cJSON_IsNumber(a);
            if (!b || !cJSON_IsNumber(b) || (has_from && a->valuedouble == b->valuedouble && nt > 1))
                continue;
            char comp[16] = "";
            if (nt == 3)
                snprintf(comp, sizeof comp, " %c", "xyz"[c]);
            else if (nt > 1)
                snprintf(comp, sizeof comp, " [%d]", c);
            snprintf(part, sizeof part, "%s%s", moved ? "," : "", comp);
            append(out, n, part);
            if (has_from) {
                key_path(sp, a->valuedouble, b->valuedouble, out, n);
            } else {
                snprintf(part, sizeof part, " → %.6g", b->valuedouble);
                append(out, n, part);
            }
            moved = 1;
        }
        if (!moved) append(out, n, " (held)");
    }
}

/* Characters of UTF-8 text (the width of a label). */
static int text_chars(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += ((unsigned char)*s & 0xC0) != 0x80;
    return n;
}

/* The band above an upper panel (its plot area a; the panel's title on top): a row a stage, a
 * bar over the stage's steps labelled "stage k: what it moves", beginning where the bar does
 * when the text fits to the band's right end, else ending where the bar ends, else from the
 * band's left end (as plain text: a key's underscores are no subscripts); the stage boundaries
 * dashed, as in the panels. */
static void stage_band(FILE *g, const stage_span *sp, int nsp, int nsteps, box a, const char *title)
{
    static const char *const fill[] = {"#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc", "#fc9272"};
    int rows = nsp < BAND_ROWS ? nsp : BAND_ROWS;
    double px = (a.r - a.l) * WIDTH, per_step = px / nsteps;
    set_box(g, a);
    fprintf(g, "unset object\nset title '%s'\nset xlabel ''\nset ylabel ''\nset format x ''\n"
               "unset ytics\nset grid noytics\nset yrange [0.5:%d.5]\n",
            title, rows);
    stage_marks(g, sp, nsp, nsteps, 0, px);
    for (int k = 0; k < nsp; k++) {
        int row = rows - k % rows; /* stage 0 on top */
        double x0 = sp[k].first - 0.5, x1 = sp[k].last + 0.5;
        fprintf(g, "set object rect from first %g, first %g to first %g, first %g fc rgb '%s' "
                   "fs solid 0.6 noborder behind\n",
                x0, row - 0.42, x1, row + 0.42, fill[k % 5]);
        char text[512], q[1100];
        if (sp[k].what[0])
            snprintf(text, sizeof text, "stage %d: %s", sp[k].stage, sp[k].what);
        else
            snprintf(text, sizeof text, "stage %d", sp[k].stage);
        double w = CHAR_PX * (text_chars(text) + 1), start = (x0 - 0.5) * per_step;
        mf_plot_gp_text(q, sizeof q, text);
        if (start + w <= px)
            fprintf(g,
                    "set label '%s' at first %g, first %d left offset character 0.4,0 font "
                    "'sans,8' front noenhanced\n",
                    q, x0, row);
        else if ((x1 - 0.5) * per_step >= w)
            fprintf(g,
                    "set label '%s' at first %g, first %d right offset character -0.4,0 font "
                    "'sans,8' front noenhanced\n",
                    q, x1, row);
        else
            fprintf(g,
                    "set label '%s' at graph 0, first %d left offset character 0.4,0 font "
                    "'sans,8' front noenhanced\n",
                    q, row);
    }
    fputs("plot NaN notitle\n"
          "unset object\nunset title\nset format x '%.0f'\nset ytics autofreq\nset grid ytics\n"
          "set yrange [*:*]\n",
          g);
}

/* An upper panel (plot area a) under its band (plot area b, the panel's title above it): the
 * stage boundaries, the key in the right margin, the axes' labels; its plot command follows. */
static void upper_panel(FILE *g, const stage_span *sp, int nsp, int nsteps, box b, box a,
                        const char *title, const char *ylabel)
{
    stage_band(g, sp, nsp, nsteps, b, title);
    set_box(g, a);
    stage_marks(g, sp, nsp, nsteps, 0, (a.r - a.l) * WIDTH);
    fprintf(g, "set key at screen %.4f, screen %.4f left top vertical\n"
               "set xlabel 'step (1-based, all stages in order)'\nset ylabel '%s'\n",
            a.r + 0.01, a.t, ylabel);
}

/* Appends tau to the values sp's stage parameter went through; past MAX_TURNS the last slot
 * is overwritten (the turns before it are kept, `skipped` marks the gap). */
static void span_push(stage_span *sp, double tau)
{
    if (sp->ntau == MAX_TURNS) {
        sp->skipped = 1;
        sp->ntau--;
    }
    sp->tau[sp->ntau++] = tau;
}

/* The next step's stage parameter in sp: where it turns (arc length: it fell after rising, or
 * rose after falling), the value before is kept. */
static void span_parameter(stage_span *sp, double tau)
{
    double d = tau - sp->prev;
    int dir = d > 0 ? 1 : d < 0 ? -1 : 0;
    if (dir && sp->dir && dir != sp->dir) span_push(sp, sp->prev);
    if (dir) sp->dir = dir;
    sp->prev = tau;
}

/* The history's data, $history: step, |R start|, |R end|, |R| of attachments 1-3, T max, T start,
 * T end, minimum bend radius, layback, touchdowns 1-4, stage parameter (a missing value '?'). The
 * stages' spans into sp (*nsp), and what the panels need: attachments, touchdowns, any bending.
 * 0 or -1. */
static int history_data(FILE *g, const cJSON *doc, const cJSON *steps, stage_span *sp, int *nsp,
                        int *natt, int *ntd, int *bends)
{
    fputs("$history << EOD\n", g);
    int k = 1;
    for (const cJSON *st = steps ? steps->child : NULL; st; st = st->next, k++) {
        const cJSON *R = mf_plot_item(st, "reactions"), *att = mf_plot_item(R, "attachments");
        const cJSON *sg = mf_plot_item(st, "stage");
        int sn = cJSON_IsNumber(sg) ? sg->valueint : 0;
        if (*nsp == 0 || sp[*nsp - 1].stage != sn) {
            stage_span *s = &sp[(*nsp)++];
            s->stage = sn;
            s->first = k;
            s->ntau = 1; /* tau[0] = 0 (calloc) */
        }
        sp[*nsp - 1].last = k;
        const cJSON *tj = mf_plot_item(st, "stage_parameter");
        if (cJSON_IsNumber(tj)) span_parameter(&sp[*nsp - 1], tj->valuedouble);
        plot_curve c;
        if (mf_plot_curve_of(st, &c) != 0) return -1;
        double tmax = -INFINITY, kmax = 0.0;
        for (int i = 0; i < c.n; i++) {
            tmax = fmax(tmax, c.v[C_T][i]);
            kmax = fmax(kmax, fabs(c.v[C_K][i]));
        }
        fprintf(g, "%d %.10g %.10g", k, mf_plot_norm3(mf_plot_item(R, "start")),
                mf_plot_norm3(mf_plot_item(R, "end")));
        int na = cJSON_IsArray(att) ? cJSON_GetArraySize(att) : 0;
        *natt = na > *natt ? na : *natt;
        for (int a = 0; a < 3; a++)
            if (a < na)
                fprintf(g, " %.10g", mf_plot_norm3(cJSON_GetArrayItem(att, a)));
            else
                fputs(" ?", g);
        fprintf(g, " %.10g %.10g %.10g", tmax, c.v[C_T][0], c.v[C_T][c.n - 1]);
        if (kmax > 0) {
            fprintf(g, " %.10g", 1.0 / kmax);
            *bends = 1;
        } else
            fputs(" ?", g);
        fprintf(g, " %.10g", hypot(c.v[C_X][c.n - 1] - c.v[C_X][0], c.v[C_Y][c.n - 1] - c.v[C_Y][0]));
        const cJSON *td = mf_plot_item(st, "touchdown");
        int n = 0;
        for (const cJSON *x = cJSON_IsArray(td) ? td->child : NULL; x && n < 4; x = x->next, n++)
            fprintf(g, " %.10g", x->valuedouble);
        *ntd = n > *ntd ? n : *ntd;
        for (; n < 4; n++)
            fputs(" ?", g);
        if (cJSON_IsNumber(tj))
            fprintf(g, " %.10g", tj->valuedouble);
        else
            fputs(" ?", g);
        fputc('\n', g);
        mf_plot_curve_free(&c);
    }
    fputs("EOD\n", g);
    for (int j = 0; j < *nsp; j++) {
        stage_span *s = &sp[j];
        if (s->prev != s->tau[s->ntau - 1]) span_push(s, s->prev);
        stage_what(doc, s, s->what, sizeof s->what);
    }
    return 0;
}

int mf_plot_history(const cJSON *doc, const cJSON *steps, const char *out, const char *title,
                    const char *format, const char *keep)
{
    int nsteps = cJSON_GetArraySize(steps), natt = 0, ntd = 0, bends = 0, nsp = 0;
    stage_span *sp = calloc((size_t)nsteps + 1, sizeof *sp);
    plot_script sc;
    FILE *g = sp ? mf_plot_script_open(&sc, format, WIDTH, HEIGHT, out) : NULL;
    if (!g) {
        free(sp);
        return 1;
    }
    if (history_data(g, doc, steps, sp, &nsp, &natt, &ntd, &bends) != 0) {
        mf_plot_script_drop(&sc);
        free(sp);
        return -1;
    }
    /* Plot areas by hand, so that each band lines up with the panel under it; the keys go in
     * the right margins. */
    int rows = nsp < BAND_ROWS ? nsp : BAND_ROWS;
    double band = (double)(rows * BAND_ROW_PX + 4) / HEIGHT, top = 0.91 - band;
    const double col[2][2] = {{0.07, 0.40}, {0.56, 0.89}};
    box panel[4], bands[2];
    for (int c = 0; c < 2; c++) {
        bands[c] = (box){col[c][0], col[c][1], top, 0.91};
        panel[c] = (box){col[c][0], col[c][1], 0.555, top};
        panel[2 + c] = (box){col[c][0], col[c][1], 0.075, 0.425};
    }
    fprintf(g, "set multiplot title '%s: history, %d steps' font 'sans,12'\n", title, nsteps);
    double px = (col[0][1] - col[0][0]) * WIDTH;
    step_axis(g, nsteps);
    upper_panel(g, sp, nsp, nsteps, bands[0], panel[0], "support reactions (magnitude)",
                mf_plot_label("reaction |R| [N]"));
    /* A stage whose parameter turned (arc length): the parameter as it goes, dashed grey on the
     * right axis, named by its label (the key moved past the axis). */
    int turned = 0;
    for (int k = 0; k < nsp; k++)
        turned |= sp[k].ntau > 2 || sp[k].skipped;
    if (turned)
        fprintf(g,
                "set y2tics nomirror font 'sans,8'\nset ytics nomirror\nset y2label "
                "'stage parameter' offset -1.5,0\nset key at screen %.4f, screen %.4f left "
                "top vertical\n",
                panel[0].r + 0.045, panel[0].t);
    fputs("plot $history using 1:2 with linespoints pt 7 ps 0.6 title 'start', "
          "'' using 1:3 with linespoints pt 7 ps 0.6 title 'end'",
          g);
    for (int a = 0; a < natt && a < 3; a++)
        fprintf(g, ", '' using 1:%d with linespoints pt 7 ps 0.6 title 'attachment %d'", 4 + a, a + 1);
    if (turned)
        fputs(", '' using 1:16 axes x1y2 with linespoints dt 2 pt 6 ps 0.5 lc rgb '#555555' "
              "notitle",
              g);
    fputc('\n', g);
    if (turned) fputs("unset y2tics\nunset y2label\nset ytics mirror\n", g);
    upper_panel(g, sp, nsp, nsteps, bands[1], panel[1], "tension",
                mf_plot_label("tension T [N]"));
    fputs("plot $history using 1:7 with linespoints pt 7 ps 0.6 lc rgb '#d62728' title 'maximum', "
          "'' using 1:8 with lines dt 2 lc rgb '#1f77b4' title 'at start', "
          "'' using 1:9 with lines dt 3 lc rgb '#2ca02c' title 'at end'\n",
          g);
    set_box(g, panel[2]);
    stage_marks(g, sp, nsp, nsteps, 1, px);
    fprintf(g, "set key off\nset title 'minimum bend radius'\nset ylabel '%s'\n",
            mf_plot_label("bend radius 1/κ [m]"));
    if (bends)
        fputs("plot $history using 1:10 with linespoints pt 7 ps 0.6 lc rgb '#2ca02c'\n", g);
    else
        fputs("set label 'straight at every step: no bending' at graph 0.5, graph 0.5 center\n"
              "plot [][0:1] NaN notitle\n",
              g);
    set_box(g, panel[3]);
    stage_marks(g, sp, nsp, nsteps, 1, px);
    if (ntd > 0)
        fprintf(g, "set title 'touchdown points'\nset ylabel '%s'\n"
                   "plot for [c=12:%d] $history using 1:c with linespoints pt 7 ps 0.6 lc rgb "
                   "'#8B4513'\n",
                mf_plot_label("touchdown s [m]"), 11 + ntd);
    else
        fprintf(g, "set title 'layback (horizontal distance between the ends)'\n"
                   "set ylabel '%s'\n"
                   "plot $history using 1:11 with linespoints pt 7 ps 0.6 lc rgb '#8B4513'\n",
                mf_plot_label("layback [m]"));
    fputs("unset multiplot\n", g);
    free(sp);
    return mf_plot_script_run(&sc, out, keep);
}
