/* Result files (docs/model-format.md): the result document result.json and one step_NNNN.csv per
 * converged step. Every file is written to a temporary name in its directory and renamed, so a
 * crash, a full disk or a kill leaves the previous file or the new one, never half of one. */
#ifndef MF_RESULT_H
#define MF_RESULT_H

#include "solver/solver.h"

#include <stdio.h>

/* The result document to a stream: MF_OK, or MF_EIO on a stream error. */
int mf_result_write_json(const mf_solver *s, FILE *out);

/* The document's "steps" list of s (each step's reactions, nodes, samples, ...), from [ to ]. */
void mf_result_write_steps(const mf_solver *s, FILE *f);

/* A finite number with 17 digits (no "-0"), and a list of n of them. */
void mf_result_json_number(FILE *f, double v);
void mf_result_json_array(FILE *f, const double *v, int n);

/* ,"adapt": {"passes", "nodes", "tolerance", "error_estimate", "met", "note"}: the adaptive
 * passes' report (a line's, or a system's whole), note only when not met. */
void mf_result_json_adapt(FILE *f, const mf_adapt_report *a);

/* s as a JSON string, quoted and escaped. */
void mf_result_json_string(FILE *f, const char *s);

/* result.json and step_NNNN.csv into dir (which must exist). */
int mf_result_write_files(const mf_solver *s, const char *dir, mf_error *err);

/* Creates dir (and its parents) if missing and checks that a file can be written there. */
int mf_output_prepare(const char *dir, mf_error *err);

/* Summary figures of a solution, for the printed summary and the result document. */
typedef struct {
    double max_tension, max_tension_s;
    int max_tension_step;                      /* index into s->steps */
    double min_bend_radius, min_bend_radius_s; /* INFINITY when straight */
    int min_bend_radius_step;
    int unstable_steps; /* recorded steps whose equilibrium is unstable */
    int first_unstable; /* index of the first of them, -1 when none */
    double error_estimate[3]; /* the largest of the steps' (position, tension, reactions); NAN
                                 when a step has none */
    /* Whether the error estimate of the extreme's step says it is resolved (1), not (0), or
     * cannot say (-1: no estimate): the tension's estimate within MF_RESOLVED_TENSION; the
     * curvature's error that the position's estimate allows at the node spacing there,
     * 10 e L / h^2, within MF_RESOLVED_CURVATURE of the curvature. */
    int max_tension_resolved, min_bend_radius_resolved;
} mf_summary;

#define MF_RESOLVED_TENSION 1e-3
#define MF_RESOLVED_CURVATURE 0.1

void mf_result_summary(const mf_solver *s, mf_summary *sum);

/* Where step k touches down on the model's seabed (mf_touchdowns on its samples, else its
 * nodes; lift-offs shorter than the local node spacing ignored): up to max arc lengths into td;
 * the count (0 without a seabed). */
int mf_result_touchdowns(const mf_solver *s, int k, double *td, int max);

/* Writes text through a temporary file and a rename: the callback writes to the stream and
 * returns MF_OK (anything else, or a stream error, fails with MF_EIO and leaves no file). */
int mf_write_atomic(const char *path, int (*write)(void *ctx, FILE *f), void *ctx, mf_error *err);

/* Where the rod comes into or out of contact with the seabed at level zb along fields (linear
 * between points; in contact within `resting`, the laid line's penetration w/k, above zb;
 * lift-offs shorter than `gap` ignored): up to max arc lengths into td; returns the count
 * (physics/seabed.c: mf_seabed_touchdowns). */
int mf_touchdowns(const mf_fields *f, double zb, double resting, double gap, double *td, int max);

#endif
