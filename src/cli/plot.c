/* Plots of a result document through gnuplot (cli/plot.h; README "Plots"), part of the program,
 * not of libmfrod. The document is read with cJSON; the data go to gnuplot inline, as
 * datablocks, so nothing but the figures is written. Axes are labelled in SI units, or say
 * "consistent units" when the model says so (units: consistent). */
#include "plot.h"
#include "plot_util.h"

#include "mfrod.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Beyond this ratio of its two ranges a view is drawn with independent axes, not true scale:
 * a 500 m line 5 m high in true scale is a strip whose tick labels print over each other. */
#define MAX_TRUE_ASPECT 5.0
#define MAX_SHAPES 40 /* earlier steps drawn behind the final shape */

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        size_t r = fread(buf + n, 1, cap - n, f);
        n += r;
        if (n < cap) break;
        cap *= 2;
        char *b = realloc(buf, cap + 1);
        if (!b) {
            free(buf);
            buf = NULL;
        } else
            buf = b;
    }
    fclose(f);
    if (buf) buf[n] = '\0';
    *len = n;
    return buf;
}

/* src as text inside a gnuplot single-quoted string: a quote doubled (gnuplot's only escape
 * there), control characters as spaces, so that no title or path can end the string and run
 * commands of its own (gnuplot has `system`). */
const char *mf_plot_gp_text(char *dst, size_t n, const char *src)
{
    size_t k = 0;
    for (const char *c = src; *c && k + 3 < n; c++) {
        char ch = *c;
        if (ch == '\'') dst[k++] = '\'';
        if ((unsigned char)ch < 0x20 || ch == 0x7f) ch = ' ';
        dst[k++] = ch;
    }
    dst[k] = '\0';
    return dst;
}

static int have_gnuplot(void)
{
    /* The shell finds gnuplot on the PATH, by design; every command here is a constant. */
    FILE *p = popen("command -v gnuplot >/dev/null 2>&1 && echo yes", "r"); // NOLINT(cert-env33-c)
    if (!p) return 0;
    char buf[8] = "";
    int ok = fgets(buf, sizeof buf, p) && !strncmp(buf, "yes", 3);
    pclose(p);
    return ok;
}

const cJSON *mf_plot_item(const cJSON *o, const char *name)
{
    return cJSON_GetObjectItemCaseSensitive(o, name);
}

/* Component c of a JSON array of numbers (0 when absent). */
static double component(const cJSON *v, int c)
{
    const cJSON *x = cJSON_IsArray(v) ? cJSON_GetArrayItem(v, c) : NULL;
    return x && cJSON_IsNumber(x) ? x->valuedouble : 0.0;
}

double mf_plot_norm3(const cJSON *v)
{
    return sqrt(component(v, 0) * component(v, 0) + component(v, 1) * component(v, 1) +
                component(v, 2) * component(v, 2));
}

/* ---- units ------------------------------------------------------------------------------------ */

static int consistent_units; /* the document's model says units: consistent */

void mf_plot_units(const cJSON *doc)
{
    const cJSON *u = mf_plot_item(doc, "units");
    consistent_units = cJSON_IsString(u) && !strcmp(u->valuestring, "consistent");
}

const char *mf_plot_label(const char *label)
{
    static char made[8][160];
    static int next;
    if (!consistent_units) return label;
    const char *unit = strrchr(label, '[');
    char *out = made[next++ % 8];
    int keep = unit ? (int)(unit - label) : (int)strlen(label);
    snprintf(out, sizeof made[0], "%.*s%s[consistent units]", keep, label, unit ? "" : " ");
    return out;
}

/* ---- one step's fields ------------------------------------------------------------------------ */

static const char *const col_name[NCOL] = {"s",       "x",         "y",     "z",
                                           "tension", "curvature", "moment"};

void mf_plot_curve_free(plot_curve *c)
{
    for (int k = 0; k < NCOL; k++)
        free(c->v[k]);
    memset(c, 0, sizeof *c);
}

/* Reads step's fields into c; 0, or -1 when a field is missing or out of memory. */
int mf_plot_curve_of(const cJSON *step, plot_curve *c)
{
    memset(c, 0, sizeof *c);
    const cJSON *set = mf_plot_item(step, "samples");
    if (!cJSON_IsObject(set)) set = mf_plot_item(step, "nodes");
    const cJSON *a[NCOL];
    for (int k = 0; k < NCOL; k++)
        if (!cJSON_IsArray(a[k] = mf_plot_item(set, col_name[k]))) return -1;
    c->n = cJSON_GetArraySize(a[C_S]);
    for (int k = 0; k < NCOL; k++) {
        if (cJSON_GetArraySize(a[k]) != c->n || !(c->v[k] = calloc((size_t)c->n + 1, sizeof(double)))) {
            mf_plot_curve_free(c);
            return -1;
        }
        int i = 0;
        for (const cJSON *x = a[k]->child; x && i < c->n; x = x->next, i++)
            c->v[k][i] = cJSON_IsNumber(x) ? x->valuedouble : 0.0;
    }
    return c->n >= 1 ? 0 : -1;
}

/* Planar models: curvature and moment signed as the planar curvature (x'z'' - z'x'')/|r'|^3,
 * its sign from the turn of the polyline through the points (the magnitude is the solver's);
 * > 0 where the line bends counterclockwise in the x-z plane (a sagging span from left to right). */
static void sign_curvature(plot_curve *c)
{
    const double *x = c->v[C_X], *z = c->v[C_Z];
    double sign = 1.0;
    for (int i = 0; c->n >= 3 && i < c->n; i++) {
        int m = i < 1 ? 1 : i > c->n - 2 ? c->n - 2 : i; /* the ends take their neighbour's */
        double turn = (x[m] - x[m - 1]) * (z[m + 1] - z[m]) - (z[m] - z[m - 1]) * (x[m + 1] - x[m]);
        if (turn != 0.0) sign = turn > 0 ? 1.0 : -1.0; /* a straight run keeps the last sign */
        c->v[C_K][i] *= sign;
        c->v[C_M][i] *= sign;
    }
}

/* The point of c at arc length s (linear between points), model axes. */
static void curve_at(const plot_curve *c, double s, double r[3])
{
    int i = 0;
    while (i + 2 < c->n && c->v[C_S][i + 1] < s)
        i++;
    int j = i + 1 < c->n ? i + 1 : i;
    double h = c->v[C_S][j] - c->v[C_S][i], t = h > 0 ? (s - c->v[C_S][i]) / h : 0.0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    for (int k = 0; k < 3; k++)
        r[k] = (1 - t) * c->v[C_X + k][i] + t * c->v[C_X + k][j];
}

static void datablock_curve(FILE *g, const plot_curve *c)
{
    for (int i = 0; i < c->n; i++) {
        for (int k = 0; k < NCOL; k++)
            fprintf(g, "%s%.10g", k ? " " : "", c->v[k][i]);
        fputc('\n', g);
    }
    fputs("\n\n", g);
}

/* ---- axes ------------------------------------------------------------------------------------- */

typedef struct {
    double lo, hi;
} span;

static void span_add(span *r, double v)
{
    if (!isfinite(v)) return;
    if (v < r->lo) r->lo = v;
    if (v > r->hi) r->hi = v;
}

/* A round tick interval (1, 2 or 5 times a power of ten) giving at most `most` intervals. */
double mf_plot_nice_step(double width, int most)
{
    if (!(width > 0)) return 1.0;
    double raw = width / most, p = pow(10.0, floor(log10(raw)));
    double m = raw / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

/* The marks of the shape views: held ends, attachments, point loads (model axes). */
typedef struct {
    int nsup, natt, nload;
    double sup[2][3], att[64][3], load[64][3];
} marks;

/* One view of the shape: horizontal axis column ch, vertical cv (C_X, C_Y or C_Z). */
typedef struct {
    int ch, cv;
    const char *title, *hlabel, *vlabel;
} view;

static const char *axis_name(int c)
{
    return c == C_X ? "x" : c == C_Y ? "y" : "z";
}

/* Draws view v of the shapes in $shape (index 0 the final step, 1 .. nearly the earlier ones),
 * with the marks and the seabed (zb, when the view's vertical is z). px_w, px_h: the panel's
 * plot area in pixels, for the exaggeration stated when the axes are independent. */
static void view_panel(FILE *g, const view *v, const span *r, int nearly, const marks *mk,
                       const double *zb, double px_w, double px_h)
{
    span h = r[v->ch - C_X], w = r[v->cv - C_X];
    if (zb && v->cv == C_Z) span_add(&w, *zb);
    double dh = h.hi - h.lo, dv = w.hi - w.lo, big = fmax(dh, dv);
    if (!(big > 0)) big = 1.0;
    /* A flat view (a straight line along an axis) still gets a range to draw in. */
    if (dh < 1e-6 * big) h.lo -= 0.5 * big, h.hi += 0.5 * big, dh = big;
    if (dv < 1e-6 * big) w.lo -= 0.05 * big, w.hi += 0.05 * big, dv = 0.1 * big;
    int true_scale = fmax(dh, dv) / fmin(dh, dv) < MAX_TRUE_ASPECT;
    char note[96];
    double stretch = dh >= dv ? (px_h / dv) / (px_w / dh) : (px_w / dh) / (px_h / dv);
    if (true_scale)
        snprintf(note, sizeof note, "true scale");
    else
        snprintf(note, sizeof note, "NOT to scale: %s stretched about %.*f times",
                 axis_name(dh >= dv ? v->cv : v->ch), stretch < 10 ? 1 : 0, stretch);
    /* Margins of 4 % of the span, and round ticks that cannot crowd (about 80 px apart). */
    double mh = 0.04 * dh, mv = 0.04 * dv;
    fprintf(g, "unset arrow\nunset label\nset title '%s (%s)'\n", v->title, note);
    fprintf(g, "set xlabel '%s'\nset ylabel '%s'\n", v->hlabel, v->vlabel);
    if (true_scale) {
        /* The panel's aspect follows the data's; ticks are spaced for the shorter side. */
        double side = fmin(px_w, px_h * dh / dv);
        fprintf(g, "set size ratio -1\nset xtics %.10g\nset ytics %.10g\n",
                mf_plot_nice_step(dh, (int)fmax(2, side / 60)), mf_plot_nice_step(dv, (int)fmax(2, side * dv / dh / 40)));
    } else
        fprintf(g, "set size noratio\nset xtics %.10g\nset ytics %.10g\n",
                mf_plot_nice_step(dh, (int)fmax(2, px_w / 60)), mf_plot_nice_step(dv, (int)fmax(2, px_h / 40)));
    fprintf(g, "set xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n", h.lo - mh, h.hi + mh,
            w.lo - mv, w.hi + mv);
    int hc = v->ch + 1, vc = v->cv + 1; /* gnuplot's columns count from 1 */
    if (zb && v->cv == C_Z)
        fprintf(g,
                "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead lc rgb "
                "'#8B4513' lw 2 back\n",
                *zb, *zb);
    fputs("plot ", g);
    if (nearly > 0)
        fprintf(g, "for [b=1:%d] $shape index b using %d:%d with lines lc rgb '#9ecae1' "
                   "title (b == 1 ? 'earlier steps' : ''), ",
                nearly, hc, vc);
    fprintf(g, "$shape index 0 using %d:%d with lines lw 2 lc rgb 'black' title 'final step'", hc,
            vc);
    if (zb && v->cv == C_Z) fputs(", NaN with lines lw 2 lc rgb '#8B4513' title 'seabed'", g);
    if (mk->nsup)
        fprintf(g, ", $supports using %d:%d with points pt 5 ps 1.4 lc rgb '#333333' title "
                   "'held end'",
                v->ch, v->cv);
    if (mk->natt)
        fprintf(g, ", $attachments using %d:%d with points pt 7 ps 1.4 lc rgb '#d62728' title "
                   "'attachment'",
                v->ch, v->cv);
    if (mk->nload)
        fprintf(g, ", $loads using %d:%d with points pt 11 ps 1.6 lc rgb '#9467bd' title "
                   "'point load'",
                v->ch, v->cv);
    fputs("\nset size noratio\nset xtics autofreq\nset ytics autofreq\n"
          "set xrange [*:*]\nset yrange [*:*]\n",
          g);
}

static void datablock_points(FILE *g, const char *name, int n, const double (*p)[3])
{
    if (n == 0) return;
    fprintf(g, "%s << EOD\n", name);
    for (int i = 0; i < n; i++)
        fprintf(g, "%.10g %.10g %.10g\n", p[i][0], p[i][1], p[i][2]);
    fputs("EOD\n", g);
}

/* The marks at the final step: ends whose support pushes (a reaction), attachments, loads. */
static void marks_of(const cJSON *doc, const cJSON *last, const plot_curve *c, marks *mk)
{
    memset(mk, 0, sizeof *mk);
    const cJSON *R = mf_plot_item(last, "reactions");
    const char *ends[2] = {"start", "end"};
    for (int e = 0; e < 2; e++)
        if (mf_plot_norm3(mf_plot_item(R, ends[e])) > 0) {
            int i = e ? c->n - 1 : 0;
            for (int k = 0; k < 3; k++)
                mk->sup[mk->nsup][k] = c->v[C_X + k][i];
            mk->nsup++;
        }
    for (const cJSON *a = cJSON_IsArray(mf_plot_item(doc, "attachments")) ? mf_plot_item(doc, "attachments")->child : NULL;
         a && mk->natt < 64; a = a->next) {
        const cJSON *s = mf_plot_item(a, "s");
        if (cJSON_IsNumber(s)) curve_at(c, s->valuedouble, mk->att[mk->natt++]);
    }
    for (const cJSON *p = cJSON_IsArray(mf_plot_item(doc, "point_loads")) ? mf_plot_item(doc, "point_loads")->child : NULL;
         p && mk->nload < 64; p = p->next) {
        const cJSON *s = mf_plot_item(p, "s");
        if (cJSON_IsNumber(s)) curve_at(c, s->valuedouble, mk->load[mk->nload++]);
    }
}

FILE *mf_plot_script_open(plot_script *sc, const char *format, int width, int height, const char *out)
{
    memset(sc, 0, sizeof *sc);
    if (!(sc->f = open_memstream(&sc->text, &sc->len))) return NULL;
    char qo[8400];
    fprintf(sc->f, "set terminal %s size %d,%d font 'sans,10'\nset output '%s'\n",
            !strcmp(format, "png") ? "pngcairo" : "svg", width, height, mf_plot_gp_text(qo, sizeof qo, out));
    fputs("set encoding utf8\nset grid\nset key off\nset datafile missing '?'\n", sc->f);
    return sc->f;
}

void mf_plot_script_drop(plot_script *sc)
{
    if (sc->f) fclose(sc->f);
    free(sc->text);
    memset(sc, 0, sizeof *sc);
}

/* Draws the figure `out`: the script to gnuplot, and to the file keep when not NULL. 0, or 1
 * after printing why (the figure removed). */
int mf_plot_script_run(plot_script *sc, const char *out, const char *keep)
{
    int failed = fclose(sc->f) != 0 || !sc->text;
    sc->f = NULL;
    if (!failed && keep) {
        FILE *k = fopen(keep, "w");
        if (!k || fwrite(sc->text, 1, sc->len, k) != sc->len || fclose(k) != 0) {
            fprintf(stderr, "%s: error: cannot write the script: %s\n", keep, strerror(errno));
            mf_plot_script_drop(sc);
            return 1;
        }
    }
    FILE *g = failed ? NULL : popen("gnuplot 2>/dev/null", "w"); // NOLINT(cert-env33-c): constant
    if (g) failed = fwrite(sc->text, 1, sc->len, g) != sc->len;
    if (!g || pclose(g) != 0 || failed) {
        fprintf(stderr, "%s: error: gnuplot failed to draw it\n", out);
        remove(out);
        mf_plot_script_drop(sc);
        return 1;
    }
    mf_plot_script_drop(sc);
    printf("%s\n", out);
    return 0;
}

/* The final shape (views), tension, curvature and moment along s: BASE.FORMAT. */
static int plot_shape(const cJSON *doc, const cJSON *steps, const char *out, const char *title,
                      const char *format, const char *keep)
{
    int nsteps = cJSON_GetArraySize(steps), every = nsteps > MAX_SHAPES ? nsteps / MAX_SHAPES : 1;
    const cJSON *dim = mf_plot_item(doc, "dimension"), *seabed = mf_plot_item(doc, "seabed_z");
    int three = cJSON_IsNumber(dim) && dim->valueint == 3;
    double zb = cJSON_IsNumber(seabed) ? seabed->valuedouble : NAN;
    plot_curve last;
    if (mf_plot_curve_of(cJSON_GetArrayItem(steps, nsteps - 1), &last) != 0) return -1;
    if (!three) sign_curvature(&last);
    int width = three ? 1500 : 1200, height = 900;
    plot_script sc;
    FILE *g = mf_plot_script_open(&sc, format, width, height, out);
    if (!g) {
        mf_plot_curve_free(&last);
        return 1;
    }
    /* $shape: index 0 the final step, then every `every`-th step; the ranges of all of them. */
    span r[3];
    for (int k = 0; k < 3; k++)
        r[k] = (span){INFINITY, -INFINITY};
    fputs("$shape << EOD\n", g);
    datablock_curve(g, &last);
    int nearly = 0, bad = 0;
    for (int k = 0; k < nsteps; k++) {
        plot_curve c;
        if (mf_plot_curve_of(cJSON_GetArrayItem(steps, k), &c) != 0) {
            bad = 1;
            break;
        }
        for (int i = 0; i < c.n; i++)
            for (int a = 0; a < 3; a++)
                span_add(&r[a], c.v[C_X + a][i]);
        if (k % every == 0 && k + 1 < nsteps) {
            datablock_curve(g, &c);
            nearly++;
        }
        mf_plot_curve_free(&c);
    }
    fputs("EOD\n", g);
    marks mk;
    marks_of(doc, cJSON_GetArrayItem(steps, nsteps - 1), &last, &mk);
    for (int i = 0; i < mk.natt; i++)
        for (int a = 0; a < 3; a++)
            span_add(&r[a], mk.att[i][a]);
    datablock_points(g, "$supports", mk.nsup, (const double(*)[3])mk.sup);
    datablock_points(g, "$attachments", mk.natt, (const double(*)[3])mk.att);
    datablock_points(g, "$loads", mk.nload, (const double(*)[3])mk.load);
    int cols = three ? 3 : 2;
    double px_w = (0.91 - 0.09 * (cols - 1)) * width / cols, px_h = 0.70 * height / 2;
    /* Fixed margins leave a band under the title for the one legend of the views. */
    fprintf(g, "set multiplot layout 2,%d title '%s' font 'sans,12' margins 0.07,0.98,0.07,0.86 "
               "spacing 0.09,0.12\n",
            cols, title);
    fputs("set key at screen 0.5,0.96 center top horizontal samplen 2 width 1 font 'sans,9'\n", g);
    const double *zp = isfinite(zb) ? &zb : NULL;
    view side = {C_X, C_Z, "side view x-z", mf_plot_label("x [m]"), mf_plot_label("z [m]")};
    view_panel(g, &side, r, nearly, &mk, zp, px_w, px_h);
    fputs("set key off\n", g); /* one legend for the views */
    if (three) {
        view plan = {C_X, C_Y, "plan view x-y", mf_plot_label("x [m]"), mf_plot_label("y [m]")};
        view end = {C_Y, C_Z, "end view y-z", mf_plot_label("y [m]"), mf_plot_label("z [m]")};
        view_panel(g, &plan, r, nearly, &mk, NULL, px_w, px_h);
        view_panel(g, &end, r, nearly, &mk, zp, px_w, px_h);
    }
    fprintf(g, "set key off\nunset arrow\nset xlabel '%s'\nset xrange [%.10g:%.10g]\n",
            mf_plot_label("s, arc length (unstretched) [m]"), last.v[C_S][0],
            last.v[C_S][last.n - 1]);
    fprintf(g, "set title 'tension along s'\nset ylabel '%s'\n"
            "plot $shape index 0 using 1:5 with lines lw 2 lc rgb '#d62728'\n",
            mf_plot_label("tension T [N]"));
    fprintf(g, "set title 'curvature along s%s'\nset ylabel '%s'\n"
               "plot $shape index 0 using 1:6 with lines lw 2 lc rgb '#2ca02c'\n",
            three ? "" : " (signed: > 0 bending counterclockwise in x-z)",
            mf_plot_label(three ? "curvature |κ| [1/m]" : "curvature κ [1/m]"));
    fprintf(g, "set title 'bending moment along s%s'\nset ylabel '%s'\n"
               "plot $shape index 0 using 1:7 with lines lw 2 lc rgb '#9467bd'\n"
               "unset multiplot\n",
            three ? "" : " (signed as κ)",
            mf_plot_label(three ? "moment EI |κ| [N m]" : "moment M = EI κ [N m]"));
    mf_plot_curve_free(&last);
    if (bad) {
        mf_plot_script_drop(&sc);
        return -1;
    }
    return mf_plot_script_run(&sc, out, keep);
}

int mf_plot_main(int argc, char **argv)
{
    const char *path = NULL, *outdir = NULL, *format = "png";
    int keep_script = 0;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc)
            outdir = argv[++i];
        else if (!strcmp(argv[i], "--format") && i + 1 < argc)
            format = argv[++i];
        else if (!strcmp(argv[i], "--script"))
            keep_script = 1;
        else if (argv[i][0] == '-') {
            fprintf(stderr, "mfrod: error: plot: unknown option '%s'\n", argv[i]);
            return 1;
        } else
            path = argv[i];
    }
    if (!path) {
        fprintf(stderr, "usage: mfrod plot RESULT.json [-o DIR] [--format png|svg] [--script]\n");
        return 1;
    }
    if (strcmp(format, "png") != 0 && strcmp(format, "svg") != 0) {
        fprintf(stderr, "mfrod: error: plot: --format must be png or svg (got '%s')\n", format);
        return 1;
    }
    if (!have_gnuplot()) {
        fprintf(stderr, "mfrod: error: plot needs gnuplot: install it with "
                        "'apt-get install gnuplot-nox' (or run ./scripts/install-deps.sh)\n");
        return 1;
    }
    size_t len;
    char *text = slurp(path, &len);
    if (!text) {
        fprintf(stderr, "%s: error: cannot read: %s\n", path, strerror(errno));
        return 1;
    }
    cJSON *doc = cJSON_ParseWithLength(text, len);
    free(text);
    const cJSON *steps = doc ? mf_plot_item(doc, "steps") : NULL;
    if (!cJSON_IsArray(steps) || cJSON_GetArraySize(steps) == 0) {
        fprintf(stderr, "%s: error: not an mfrod result document with steps\n", path);
        cJSON_Delete(doc);
        return 1;
    }
    char dirbuf[4096];
    if (!outdir) {
        snprintf(dirbuf, sizeof dirbuf, "%s", path);
        char *slash = strrchr(dirbuf, '/');
        if (slash)
            *slash = '\0';
        else
            strcpy(dirbuf, ".");
        outdir = dirbuf;
    }
    /* -o DIR is made if missing, as solve makes its directory. */
    mf_error err;
    if (mf_output_directory(outdir, &err) != MF_OK) {
        fprintf(stderr, "%s: error: %s\n", err.where, err.message);
        cJSON_Delete(doc);
        return 1;
    }
    mf_plot_units(doc);
    const cJSON *model = mf_plot_item(doc, "model"), *title = mf_plot_item(doc, "title");
    char base[256] = "result";
    if (cJSON_IsString(model) && model->valuestring[0]) {
        const char *b = strrchr(model->valuestring, '/');
        snprintf(base, sizeof base, "%s", b ? b + 1 : model->valuestring);
        char *dot = strrchr(base, '.');
        if (dot && dot != base) *dot = '\0';
    }
    char qt[2048], out[4400];
    mf_plot_gp_text(qt, sizeof qt, cJSON_IsString(title) && title->valuestring[0] ? title->valuestring : base);
    /* A gnuplot that dies must not take the program with it: its pipe's writes fail instead. */
    signal(SIGPIPE, SIG_IGN);
    char gp[4400];
    snprintf(out, sizeof out, "%s/%s.%s", outdir, base, format);
    snprintf(gp, sizeof gp, "%s/%s.gp", outdir, base);
    int sys = cJSON_IsTrue(mf_plot_item(doc, "system")); /* lines, points and bodies */
    int rc = sys ? mf_plot_system(doc, out, qt, format, keep_script ? gp : NULL)
                 : plot_shape(doc, steps, out, qt, format, keep_script ? gp : NULL);
    if (rc == 0 && !sys && cJSON_GetArraySize(steps) > 1) {
        snprintf(out, sizeof out, "%s/%s-history.%s", outdir, base, format);
        snprintf(gp, sizeof gp, "%s/%s-history.gp", outdir, base);
        rc = mf_plot_history(doc, steps, out, qt, format, keep_script ? gp : NULL);
    }
    if (rc < 0) {
        fprintf(stderr, "%s: error: a step lacks s, x, y, z, tension, curvature or moment\n", path);
        rc = 1;
    }
    cJSON_Delete(doc);
    return rc;
}
