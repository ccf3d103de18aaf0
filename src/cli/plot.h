/* `mfrod plot RESULT.json [-o DIR] [--format png|svg]`: the shape (side view, true aspect ratio,
 * seabed drawn) and tension, curvature and bending moment along s, drawn by gnuplot; for a
 * system's result (plot_system.c) its lines, points and bodies in plan and side views. */
#ifndef MF_PLOT_H
#define MF_PLOT_H

struct cJSON;

int mf_plot_main(int argc, char **argv);

/* The figure `out` of a system's result document doc ("system": true) under the title `title`
 * (already gnuplot-safe), the script also to keep when not NULL: 0, 1 after printing why, -1
 * when a line's step lacks a field. */
int mf_plot_system(const struct cJSON *doc, const char *out, const char *title, const char *format,
                   const char *keep);

#endif
