/* The summary `mfrod solve` prints for a system (README "Systems"): how the solve went, each
 * point's and body's position, the lines' force on it and its stiffness, each line's end
 * tensions and extremes. A client of include/mfrod.h only. */
#include "cli.h"

#include <math.h>
#include <stdio.h>

const char *mf_cli_estimate(double v, char buf[32])
{
    if (isfinite(v))
        snprintf(buf, 32, "%.2g", v);
    else
        snprintf(buf, 32, "none");
    return buf;
}

static void numbers(const double *v, int n)
{
    double scale = 0.0;
    for (int k = 0; k < n; k++)
        scale = fmax(scale, fabs(v[k]));
    printf("[");
    for (int k = 0; k < n; k++)
        printf("%s%.6g", k ? ", " : "", fabs(v[k]) < 1e-12 * scale ? 0.0 : v[k]);
    printf("]");
}

/* With discretization.tolerance: point or body i's estimated position error at step k (the kept
 * pass's), when there is one. */
static void print_estimate(const mf_solver_handle *s, int k, int i, int dof)
{
    double e[2];
    if (mf_solver_connection_estimate(s, k, i, e, NULL) != MF_OK || !isfinite(e[0])) return;
    printf("           %-10s error estimate %.2g (position)", "", e[0]);
    if (dof == 6) printf(", %.2g rad (rotation)", e[1]);
    printf("\n");
}

void mf_cli_print_system(const mf_model_handle *m, const mf_solver_handle *s, const char *dir)
{
    char eb[32]; /* an error estimate printed (mf_cli_estimate) */
    mf_model_properties mp;
    mf_solution_info in;
    mf_model_info(m, &mp, NULL);
    mf_solver_info(s, &in, NULL);
    int nl = mf_solver_nlines(s, NULL), nc = mf_solver_nconnections(s, NULL);
    printf("mfrod %s%s%s\n", MF_VERSION, mp.title ? ": " : "", mp.title ? mp.title : "");
    printf("  system of %d line%s and %d point%s and bod%s: %d nodes, %d equations (3D), %d "
           "step%s, %d system iteration%s: %s\n",
           nl, nl == 1 ? "" : "s", nc, nc == 1 ? "" : "s", nc == 1 ? "y" : "ies", in.nodes,
           in.equations, in.nsteps, in.nsteps == 1 ? "" : "s", in.newton_iterations,
           in.newton_iterations == 1 ? "" : "s", in.converged ? "converged" : "NOT CONVERGED");
    if (in.nsteps > 0) {
        int last = in.nsteps - 1;
        mf_step_info st;
        mf_solver_step(s, last, &st, NULL);
        printf("  at stage %d step %d (load factor %g), force residual %.2e, %s:\n", st.stage,
               st.step, st.load_factor, st.residual,
               st.stable == 1 ? "stable" : st.stable == 0 ? "UNSTABLE" : "stability not known");
        for (int i = 0; i < nc; i++) {
            mf_connection_info c;
            if (mf_solver_connection(s, last, i, &c, NULL) != MF_OK) continue;
            printf("    %s %-10s position ", c.dof == 6 ? "body " : "point", c.name);
            numbers(c.position, c.dof);
            printf("\n           %-10s lines' force ", "");
            numbers(c.force, c.dof);
            /* A point held in x, y and z (an anchor) moves with nothing: no stiffness of its own. */
            if (c.dof == 3 && (c.fixed & 7u) == 7u) {
                printf("\n");
                continue;
            }
            double diag[6];
            for (int k = 0; k < c.dof; k++)
                diag[k] = c.stiffness[c.dof * k + k];
            printf("\n           %-10s stiffness (diagonal) ", "");
            numbers(diag, c.dof);
            printf("\n");
            print_estimate(s, last, i, c.dof);
        }
        for (int l = 0; l < nl; l++) {
            mf_line_ends_info e;
            mf_solution_info li;
            const mf_solver_handle *ls = mf_solver_line(s, l, NULL);
            if (mf_solver_line_ends(s, last, l, &e, NULL) != MF_OK || !ls) continue;
            mf_solver_info(ls, &li, NULL);
            mf_step_info at;
            mf_solver_step(ls, li.max_tension_step, &at, NULL);
            printf("    line %-10s tension %.6g at the start (pull %.3g deg below horizontal), "
                   "%.6g at the end (%.3g deg)\n",
                   mf_solver_line_name(s, l), e.start_tension, e.start_angle, e.end_tension,
                   e.end_angle);
            printf("         %-10s maximum tension %.6g at s = %.6g (stage %d step %d)\n", "",
                   li.max_tension, li.max_tension_s, at.stage, at.step);
            if (li.adapt_passes > 0) /* discretization.tolerance: the line's kept nodes */
                printf("         %-10s adaptive nodes %d: error estimate %s %s tolerance %.2g\n",
                       "", li.nodes, mf_cli_estimate(li.adapt_estimate, eb),
                       li.adapt_met ? "<=" : "NOT MET,", li.adapt_tolerance);
        }
        for (int k = 0; k < in.nsteps; k++) {
            mf_step_info sk;
            if (mf_solver_step(s, k, &sk, NULL) == MF_OK && sk.snap_through && sk.stage == 0)
                printf("  snap-through: limit point at load factor %.6g; from step %d to step %d "
                       "(arc length over the unstable part)\n",
                       sk.snap_stage_parameter, sk.snap_from_step + 1, k + 1);
            else if (sk.snap_through) /* a later stage of loads: its parameter's limit */
                printf("  snap-through: limit point at stage %d parameter %.6g; from step %d to "
                       "step %d (arc length over the unstable part)\n",
                       sk.stage, sk.snap_stage_parameter, sk.snap_from_step + 1, k + 1);
        }
        if (in.adapt_passes > 0 && in.adapt_met)
            printf("  adaptive nodes: %d in all after %d pass%s, every line's error estimate <= "
                   "its tolerance (the largest %s)\n",
                   in.nodes, in.adapt_passes, in.adapt_passes == 1 ? "" : "es",
                   mf_cli_estimate(in.adapt_estimate, eb));
        else if (in.adapt_passes > 0)
            printf("  WARNING: tolerance %.2g NOT MET: error estimate %s on %d nodes after %d "
                   "pass%s (%s); \"met\": false in result.json\n",
                   in.adapt_tolerance, mf_cli_estimate(in.adapt_estimate, eb), in.nodes,
                   in.adapt_passes, in.adapt_passes == 1 ? "" : "es", in.adapt_note);
        if (in.unstable_steps > 0)
            printf("  WARNING: %d of %d equilibria are UNSTABLE: \"stable\": false in "
                   "result.json\n",
                   in.unstable_steps, in.nsteps);
    }
    if (!in.converged)
        printf("  stopped at stage %d step %d (load factor %g): %s\n", in.failure_stage,
               in.failure_step, in.failure_load_factor, mf_solver_failure(s));
    printf("  results in %s/ (result.json, history.csv, system.pvd; each line's step files in "
           "lines/NAME/)\n",
           dir);
}
