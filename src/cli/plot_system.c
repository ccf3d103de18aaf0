/* The figure of a mooring system's result (`mfrod plot` on a document with "system": true): plan
 * and side views of every line at the last step in true scale, with its points, bodies, seabed
 * and the points' and bodies' track through the steps; tension along s of every line; a bar
 * panel of each line's tension at its two ends. The data go to gnuplot inline, as datablocks. */
#include "plot.h"
#include "plot_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define WIDTH 1400
#define HEIGHT 1150
#define SEABED_RGB "#8B4513"
/* A true-scale view whose short side would be drawn thinner (pixels) is stretched. */
#define MIN_TRUE_PX 90.0
#define MAX_SEABEDS 8      /* distinct seabed levels drawn */
#define MAX_POINT_NAMES 24 /* more points are drawn unnamed */

/* Line colours (no brown: the seabed's; no grey: the tracks'); past the last, the colours
 * come again with dashes (line_style). */
static const char *const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                      "#9467bd", "#e377c2", "#17becf", "#bcbd22",
                                      "#393b79", "#637939", "#7b4173", "#e7969c"};
#define NPALETTE ((int)(sizeof palette / sizeof palette[0]))

/* The gnuplot style of line l: its colour and dash type. */
static const char *line_style(int l)
{
    static char made[4][48];
    char *s = made[l % 4];
    snprintf(s, sizeof made[0], "lc rgb '%s' dt %d", palette[l % NPALETTE], 1 + (l / NPALETTE) % 4);
    return s;
}

/* A range of one coordinate (plot.c has its own, private to it). */
typedef struct {
    double lo, hi;
} span;

static void span_add(span *r, double v)
{
    if (isfinite(v)) r->lo = fmin(r->lo, v), r->hi = fmax(r->hi, v);
}

/* A plot area on the figure, in pixels from its bottom-left corner. */
typedef struct {
    double l, r, b, t;
} box;

static void set_box(FILE *g, box a)
{
    fprintf(g,
            "set lmargin at screen %.4f\nset rmargin at screen %.4f\nset bmargin at screen %.4f\n"
            "set tmargin at screen %.4f\n",
            a.l / WIDTH, a.r / WIDTH, a.b / HEIGHT, a.t / HEIGHT);
}

static double number(const cJSON *v, int c)
{
    const cJSON *x = cJSON_IsArray(v) ? cJSON_GetArrayItem(v, c) : NULL;
    return x && cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

/* What the views draw, read once from the document. */
typedef struct {
    int nline, nstep;
    plot_curve *curve; /* each line at the last step */
    const char **name;
    double seabed[MAX_SEABEDS];
    int nseabed;
    span r[3];         /* x, y, z of everything drawn */
    const cJSON *last; /* the system's last step */
} scene;

static void scene_free(scene *sc)
{
    for (int l = 0; l < sc->nline; l++)
        mf_plot_curve_free(&sc->curve[l]);
    free(sc->curve);
    free(sc->name);
}

/* The first of the objects of the "points" or "bodies" (kind) of a system step; NULL if none. */
static const cJSON *first_of(const cJSON *step, const char *kind)
{
    const cJSON *set = mf_plot_item(step, kind);
    return cJSON_IsObject(set) ? set->child : NULL;
}

/* 0, or -1 when a line's last step lacks a field (or out of memory). */
static int scene_read(const cJSON *doc, scene *sc)
{
    memset(sc, 0, sizeof *sc);
    for (int a = 0; a < 3; a++)
        sc->r[a] = (span){INFINITY, -INFINITY};
    const cJSON *steps = mf_plot_item(doc, "steps"), *lines = mf_plot_item(doc, "lines");
    sc->nstep = cJSON_GetArraySize(steps);
    sc->last = cJSON_GetArrayItem(steps, sc->nstep - 1);
    int n = cJSON_IsArray(lines) ? cJSON_GetArraySize(lines) : 0;
    if (n < 1 || !(sc->curve = calloc((size_t)n, sizeof *sc->curve)) ||
        !(sc->name = calloc((size_t)n, sizeof *sc->name)))
        return -1;
    for (const cJSON *ln = lines->child; ln; ln = ln->next, sc->nline++) {
        const cJSON *st = mf_plot_item(ln, "steps"), *nm = mf_plot_item(ln, "name");
        const cJSON *zb = mf_plot_item(ln, "seabed_z");
        plot_curve *c = &sc->curve[sc->nline];
        sc->name[sc->nline] = cJSON_IsString(nm) ? nm->valuestring : "line";
        if (!cJSON_IsArray(st) ||
            mf_plot_curve_of(cJSON_GetArrayItem(st, cJSON_GetArraySize(st) - 1), c) != 0)
            return -1;
        for (int i = 0; i < c->n; i++)
            for (int a = 0; a < 3; a++)
                span_add(&sc->r[a], c->v[C_X + a][i]);
        if (cJSON_IsNumber(zb)) {
            int seen = 0;
            for (int k = 0; k < sc->nseabed; k++)
                seen |= sc->seabed[k] == zb->valuedouble;
            if (!seen && sc->nseabed < MAX_SEABEDS) sc->seabed[sc->nseabed++] = zb->valuedouble;
            span_add(&sc->r[2], zb->valuedouble);
        }
    }
    /* The points and bodies at every step (their tracks are drawn too). */
    for (const cJSON *s = steps->child; s; s = s->next) {
        const char *kinds[2] = {"points", "bodies"};
        for (int k = 0; k < 2; k++)
            for (const cJSON *o = first_of(s, kinds[k]); o; o = o->next)
                for (int a = 0; a < 3; a++)
                    span_add(&sc->r[a], number(mf_plot_item(o, "position"), a));
    }
    return 0;
}

/* The positions of the last step's points that are fixed (no stiffness: every coordinate held)
 * or free (fixed 0), or of its bodies (fixed -1), as a datablock; how many. */
static int block_objects(FILE *g, const scene *sc, const char *block, int fixed)
{
    int n = 0;
    fprintf(g, "%s << EOD\n", block);
    for (const cJSON *o = first_of(sc->last, fixed < 0 ? "bodies" : "points"); o; o = o->next) {
        if (fixed >= 0 && (mf_plot_item(o, "stiffness") == NULL) != fixed) continue;
        const cJSON *p = mf_plot_item(o, "position");
        fprintf(g, "%.10g %.10g %.10g\n", number(p, 0), number(p, 1), number(p, 2));
        n++;
    }
    fputs("EOD\n", g);
    return n;
}

/* $track: an index per point and body, its position at every step; how many indices. */
static int block_tracks(FILE *g, const cJSON *doc, const scene *sc)
{
    const cJSON *steps = mf_plot_item(doc, "steps");
    int n = 0;
    fputs("$track << EOD\n", g);
    const char *kinds[2] = {"points", "bodies"};
    for (int k = 0; k < 2; k++)
        for (const cJSON *o = first_of(sc->last, kinds[k]); o; o = o->next) {
            for (const cJSON *s = steps->child; s; s = s->next) {
                const cJSON *p =
                    mf_plot_item(mf_plot_item(mf_plot_item(s, kinds[k]), o->string), "position");
                if (cJSON_IsArray(p))
                    fprintf(g, "%.10g %.10g %.10g\n", number(p, 0), number(p, 1), number(p, 2));
            }
            fputs("\n\n", g);
            n++;
        }
    fputs("EOD\n", g);
    return n;
}

/* Labels naming the bodies (and, with points, the points: up to MAX_POINT_NAMES of them, beyond
 * which names would cover the drawing) at their positions in the view of columns h and v. */
static void name_labels(FILE *g, const scene *sc, int h, int v, int points)
{
    char q[512];
    const cJSON *set = mf_plot_item(sc->last, "points");
    if (cJSON_IsObject(set) && cJSON_GetArraySize(set) > MAX_POINT_NAMES) points = 0;
    for (int k = points ? 0 : 1; k < 2; k++)
        for (const cJSON *o = first_of(sc->last, k ? "bodies" : "points"); o; o = o->next) {
            const cJSON *p = mf_plot_item(o, "position");
            fprintf(g,
                    "set label '%s' at first %.10g, first %.10g offset char 0.9,0.7 front "
                    "noenhanced font 'sans,%d' tc rgb '%s'\n",
                    mf_plot_gp_text(q, sizeof q, o->string), number(p, h), number(p, v), k ? 10 : 8,
                    k ? "black" : "#444444");
        }
}

/* The ranges and plot area of the view of data spans sh x sv inside `avail`: true scale (equal
 * pixels per unit, the area shrunk and centred, margins of 5 % of the larger span) unless the
 * data's short side would be drawn thinner than MIN_TRUE_PX; else each axis fills the area,
 * with margins of 5 % of its own span. The note for the title says which. */
static void fit_view(box avail, span *sh, span *sv, box *out, char *note, size_t nn, int h, int v)
{
    double dh = sh->hi - sh->lo, dv = sv->hi - sv->lo;
    double w = avail.r - avail.l, ht = avail.t - avail.b;
    double k = fmin(w / (1.1 * dh), ht / (1.1 * dv));
    *out = avail;
    const char *axes = "xyz";
    if (fmin(dh, dv) * k >= MIN_TRUE_PX) {
        double m = 0.05 * fmax(dh, dv);
        dh += 2 * m, dv += 2 * m;
        k = fmin(w / dh, ht / dv);
        out->l = avail.l + 0.5 * (w - dh * k), out->r = out->l + dh * k;
        out->b = avail.b + 0.5 * (ht - dv * k), out->t = out->b + dv * k;
        sh->lo -= m, sh->hi += m, sv->lo -= m, sv->hi += m;
        snprintf(note, nn, "true scale");
        return;
    }
    /* Stretched: the axis that was squeezed, and by how much (pixels per unit, ratio). */
    double stretch = (ht / (1.1 * dv)) / (w / (1.1 * dh));
    int vert = stretch >= 1;
    if (!vert) stretch = 1 / stretch;
    snprintf(note, nn, "NOT to scale: %c stretched about %.*f times", axes[vert ? v : h],
             stretch < 10 ? 1 : 0, stretch);
    sh->lo -= 0.05 * dh, sh->hi += 0.05 * dh, sv->lo -= 0.05 * dv, sv->hi += 0.05 * dv;
}

/* One view of columns h, v (0 x, 1 y, 2 z) in the area avail; seabed levels when v is z; the
 * plan view (plan) names the points too. */
static void view_panel(FILE *g, const scene *sc, int h, int v, box avail, const char *title,
                       int ntrack, int nfixed, int nfree, int nbody, int plan)
{
    span sh = sc->r[h], sv = sc->r[v];
    double dh = sh.hi - sh.lo, dv = sv.hi - sv.lo, big = fmax(dh, dv);
    if (!(big > 0)) big = 1.0;
    /* A flat view (lines in a plane along an axis) still gets a range to draw in. */
    if (dh < 1e-6 * big) sh.lo -= 0.5 * big, sh.hi += 0.5 * big;
    if (dv < 1e-6 * big) sv.lo -= 0.05 * big, sv.hi += 0.05 * big;
    box a;
    char note[96];
    fit_view(avail, &sh, &sv, &a, note, sizeof note, h, v);
    dh = sh.hi - sh.lo, dv = sv.hi - sv.lo;
    set_box(g, a);
    const char *axes[3] = {"x [m]", "y [m]", "z [m]"};
    fprintf(g, "unset arrow\nunset label\nset title '%s (%s)'\n", title, note);
    fprintf(g, "set xlabel '%s'\nset ylabel '%s'\n", mf_plot_label(axes[h]),
            mf_plot_label(axes[v]));
    /* Round ticks about 70 px apart across, 35 px up. */
    fprintf(
        g, "set xtics %.10g\nset ytics %.10g\nset xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n",
        mf_plot_nice_step(dh, (int)fmax(2, (a.r - a.l) / 70)),
        mf_plot_nice_step(dv, (int)fmax(2, (a.t - a.b) / 35)), sh.lo, sh.hi, sv.lo, sv.hi);
    if (v == 2)
        for (int k = 0; k < sc->nseabed; k++)
            fprintf(g,
                    "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead lc rgb "
                    "'" SEABED_RGB "' lw 2 back\n",
                    sc->seabed[k], sc->seabed[k]);
    name_labels(g, sc, h, v, plan);
    fputs("plot ", g);
    if (ntrack > 0 && sc->nstep > 1)
        fprintf(g,
                "$track index 0:%d using %d:%d with linespoints lw 1 pt 7 ps 0.35 lc rgb "
                "'#999999' notitle, ",
                ntrack - 1, h + 1, v + 1);
    for (int l = 0; l < sc->nline; l++)
        fprintf(g, "$lines index %d using %d:%d with lines lw 2 %s notitle, ", l, h + 2, v + 2,
                line_style(l));
    if (nfixed)
        fprintf(g, "$fixed using %d:%d with points pt 9 ps 2 lc rgb '#333333' notitle, ", h + 1,
                v + 1);
    if (nfree)
        fprintf(g, "$free using %d:%d with points pt 6 ps 1.8 lw 2 lc rgb '#333333' notitle, ",
                h + 1, v + 1);
    if (nbody)
        fprintf(g, "$bodies using %d:%d with points pt 5 ps 2.2 lc rgb 'black' notitle, ", h + 1,
                v + 1);
    fputs("NaN notitle\n", g);
}

/* The figure's one legend, a row across its top: a plot of nothing but key entries (a key is
 * laid out within its plot's width, so the strip spans the figure). */
static void key_panel(FILE *g, const scene *sc, int ntrack, int nfixed, int nfree, int nbody)
{
    char q[512];
    set_box(g, (box){40, WIDTH - 40, HEIGHT - 95, HEIGHT - 65});
    fputs("unset border\nunset tics\nunset title\nunset xlabel\nunset ylabel\nunset grid\n"
          "set xrange [0:1]\nset yrange [0:1]\n"
          "set key center center horizontal samplen 2.5 width 1 font 'sans,10'\nplot ",
          g);
    for (int l = 0; l < sc->nline; l++)
        fprintf(g, "NaN with lines lw 2 %s title '%s' noenhanced, ", line_style(l),
                mf_plot_gp_text(q, sizeof q, sc->name[l]));
    if (sc->nseabed) fputs("NaN with lines lw 2 lc rgb '" SEABED_RGB "' title 'seabed', ", g);
    if (nfixed) fputs("NaN with points pt 9 ps 2 lc rgb '#333333' title 'fixed point', ", g);
    if (nfree) fputs("NaN with points pt 6 ps 1.8 lw 2 lc rgb '#333333' title 'free point', ", g);
    if (nbody) fputs("NaN with points pt 5 ps 2.2 lc rgb 'black' title 'body', ", g);
    if (ntrack > 0 && sc->nstep > 1)
        fprintf(g,
                "NaN with linespoints lw 1 pt 7 ps 0.35 lc rgb '#999999' title 'track, %d "
                "steps', ",
                sc->nstep);
    fputs("NaN notitle\nset border\nset tics\nset grid\nset key off\n", g);
}

/* A tension as text: in N, kN or MN (SI), else in the model's units. */
static void tension_text(char *dst, size_t n, double t, int si)
{
    if (!isfinite(t))
        snprintf(dst, n, "?");
    else if (!si)
        snprintf(dst, n, "%.4g", t);
    else if (fabs(t) >= 1e6)
        snprintf(dst, n, "%#.4g MN", t / 1e6);
    else if (fabs(t) >= 1e3)
        snprintf(dst, n, "%#.4g kN", t / 1e3);
    else
        snprintf(dst, n, "%.4g N", t);
}

/* Each line's tension at its start (light) and end (dark) at the last step, the values written
 * on the bars. */
static void ends_panel(FILE *g, const scene *sc, box a, int si)
{
    const cJSON *tl = mf_plot_item(sc->last, "lines");
    double top = 0;
    fputs("$ends << EOD\n", g);
    for (int l = 0; l < sc->nline; l++) {
        const cJSON *e = mf_plot_item(tl, sc->name[l]);
        for (int k = 0; k < 2; k++) {
            const cJSON *t = mf_plot_item(e, k ? "end_tension" : "start_tension");
            double v = cJSON_IsNumber(t) ? t->valuedouble : NAN;
            char txt[64];
            tension_text(txt, sizeof txt, v, si);
            unsigned rgb = (unsigned)strtoul(palette[l % NPALETTE] + 1, NULL, 16);
            fprintf(g, "%.4f %.10g %u \"%s\" %d\n", l + 1 + (k ? 0.19 : -0.19), isfinite(v) ? v : 0,
                    rgb, txt, k);
            if (isfinite(v) && v > top) top = v;
        }
    }
    fputs("EOD\n", g);
    set_box(g, a);
    char q[512];
    /* Many lines: the values stand up and the names lean, so that they do not run together. */
    int upright = sc->nline > 5;
    fprintf(g,
            "unset arrow\nunset label\nset title 'tension at each line''s ends, last step "
            "(light: start, dark: end)'\nset xlabel ''\nset ylabel '%s'\n"
            "set xrange [0.4:%.4f]\nset yrange [0:%.10g]\nset ytics autofreq\nset xtics (",
            mf_plot_label("end tension T [N]"), sc->nline + 0.6,
            top > 0 ? (upright ? 1.45 : 1.18) * top : 1.0);
    for (int l = 0; l < sc->nline; l++)
        fprintf(g, "%s'%s' %d", l ? ", " : "", mf_plot_gp_text(q, sizeof q, sc->name[l]), l + 1);
    fprintf(g,
            ") noenhanced%s\nset style fill solid border lc rgb '#333333'\n"
            "plot $ends using 1:($5 == 0 ? $2 : NaN):(0.36):3 with boxes fs solid 0.35 lc rgb "
            "variable notitle, \\\n"
            "     $ends using 1:($5 == 1 ? $2 : NaN):(0.36):3 with boxes fs solid 0.9 lc rgb "
            "variable notitle, \\\n"
            "     $ends using 1:2:4 with labels %s offset 0,%s font 'sans,8' notitle\n"
            "set style fill empty\nset xtics autofreq enhanced norotate\n",
            sc->nline > 7 ? " rotate by 30 right" : "", upright ? "rotate by 90 left" : "center",
            upright ? "0.3" : "0.6");
}

/* Tension along s of every line (each from its own start). */
static void tension_panel(FILE *g, const scene *sc, box a)
{
    double smax = 0;
    for (int l = 0; l < sc->nline; l++)
        smax = fmax(smax, sc->curve[l].v[C_S][sc->curve[l].n - 1]);
    set_box(g, a);
    fprintf(g,
            "unset arrow\nunset label\nset title 'tension along s, last step'\n"
            "set xlabel '%s'\nset ylabel '%s'\nset xrange [0:%.10g]\nset yrange [*:*]\n"
            "set xtics autofreq\nset ytics autofreq\nplot ",
            mf_plot_label("s, arc length (unstretched) of each line from its start [m]"),
            mf_plot_label("tension T [N]"), smax > 0 ? smax : 1.0);
    for (int l = 0; l < sc->nline; l++)
        fprintf(g, "%s$lines index %d using 1:5 with lines lw 2 %s notitle", l ? ", " : "", l,
                line_style(l));
    fputc('\n', g);
}

int mf_plot_system(const struct cJSON *doc, const char *out, const char *title, const char *format,
                   const char *keep)
{
    scene sc;
    if (scene_read(doc, &sc) != 0) {
        scene_free(&sc);
        return -1;
    }
    plot_script ps;
    FILE *g = mf_plot_script_open(&ps, format, WIDTH, HEIGHT, out);
    if (!g) {
        scene_free(&sc);
        return 1;
    }
    fputs("$lines << EOD\n", g);
    for (int l = 0; l < sc.nline; l++) {
        fprintf(g, "# %d: line ", l);
        for (const char *c = sc.name[l]; *c; c++) /* the name, on one comment line */
            fputc((unsigned char)*c < 0x20 ? ' ' : *c, g);
        fputc('\n', g);
        const plot_curve *c = &sc.curve[l];
        for (int i = 0; i < c->n; i++)
            fprintf(g, "%.10g %.10g %.10g %.10g %.10g\n", c->v[C_S][i], c->v[C_X][i], c->v[C_Y][i],
                    c->v[C_Z][i], c->v[C_T][i]);
        fputs("\n\n", g);
    }
    fputs("EOD\n", g);
    int nfixed = block_objects(g, &sc, "$fixed", 1), nfree = block_objects(g, &sc, "$free", 0);
    int nbody = block_objects(g, &sc, "$bodies", -1), ntrack = block_tracks(g, doc, &sc);
    const cJSON *stage = mf_plot_item(sc.last, "stage"), *step = mf_plot_item(sc.last, "step");
    const cJSON *lf = mf_plot_item(sc.last, "load_factor"),
                *stable = mf_plot_item(sc.last, "stable");
    fprintf(g,
            "set multiplot title '%s: %d lines, last step (stage %d, step %d, load factor %.4g)%s' "
            "font 'sans,13'\n",
            title, sc.nline, cJSON_IsNumber(stage) ? stage->valueint : 0,
            cJSON_IsNumber(step) ? step->valueint : 0, cJSON_IsNumber(lf) ? lf->valuedouble : 1.0,
            cJSON_IsFalse(stable) ? ", NOT stable" : "");
    key_panel(g, &sc, ntrack, nfixed, nfree, nbody);
    /* The plan view at the left of the upper part, the side view the whole width under it. */
    view_panel(g, &sc, 0, 1, (box){80, 690, 440, 1010}, "plan view x-y", ntrack, nfixed, nfree,
               nbody, 1);
    tension_panel(g, &sc, (box){800, 1370, 770, 1010});
    const cJSON *u = mf_plot_item(doc, "units");
    ends_panel(g, &sc, (box){800, 1370, 440, 665},
               !(cJSON_IsString(u) && !strcmp(u->valuestring, "consistent")));
    view_panel(g, &sc, 0, 2, (box){80, 1370, 60, 360}, "side view x-z", ntrack, nfixed, nfree,
               nbody, 0);
    fputs("unset multiplot\n", g);
    scene_free(&sc);
    return mf_plot_script_run(&ps, out, keep);
}
