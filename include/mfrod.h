/* mfrod: static and quasi-static large-deflection analysis of extensible slender rods by the
 * meshfree Local Radial Point Interpolation Method (LRPIM). This is the public C API.
 * Every function returns a status (MF_OK or one of the codes below) and fills an mf_error;
 * the library never prints and never exits.
 *
 * A whole solve:
 *
 *     mf_error err;
 *     mf_model_handle *m = mf_model_open("examples/catenary.yaml", &err);
 *     if (!m) { fprintf(stderr, "%s: error: %s\n", err.where, err.message); return 1; }
 *     mf_model_set(m, "discretization.nodes", "81", &err);   (as --set discretization.nodes=81)
 *     mf_solver_handle *s = mf_solver_create(m, &err);
 *     int rc = mf_solver_solve(s, &err);                       (MF_OK, MF_ENOCONVERGE, ...)
 *     double start[3], end[3];
 *     mf_solver_reactions(s, mf_solver_nsteps(s, &err) - 1, start, end, &err);
 *     mf_solver_write(s, "results", &err);                     (result.json, history.csv, ...)
 *     mf_solver_destroy(s);
 *     mf_model_destroy(m);
 *
 * Names. The library's internal structs are called mf_model and mf_solver (src/model/model.h,
 * src/solver/solver.h, not installed); the public API hands out opaque handles of its own,
 * mf_model_handle and mf_solver_handle, that wrap them. Constructors are mf_model_open,
 * mf_model_from_string and mf_solver_create; destructors mf_model_destroy and mf_solver_destroy
 * (mf_model_free and mf_solver_free are the internal structs' and are not exported).
 *
 * Conventions, for every function below unless it says otherwise:
 * - err may be NULL. When it is not, it is cleared on entry and, on failure, filled with the
 *   returned code, a place (file:line:col of the model, "--set KEY=VALUE", or the name of the
 *   function whose argument is wrong) and a message naming the rule that was broken.
 * - Every argument is checked: a NULL handle or pointer, an unknown key or a step out of range
 *   returns MF_EINPUT (or NULL) with a message; nothing crashes, prints or exits.
 * - Steps are numbered 0 .. mf_solver_nsteps() - 1: the converged steps, in order (the static
 *   load steps of stage 0, then each stage's).
 * - Pointers returned into a handle (fields, failure text) are borrowed: valid until that handle
 *   is destroyed, never to be freed. Strings returned as char * are the caller's: free them with
 *   mf_free.
 * - Handles are independent; one handle must not be used by two threads at once.
 *
 * Repeated solves. A model handle keeps one solver of its model for reuse: mf_solver_destroy of
 * a solver whose run left its discretization as it was built (the static load steps only: no
 * stage ran) resets it (its initial shape, its end conditions, no step) and keeps it, and the
 * next mf_solver_create of the same handle takes it instead of discretizing again. So a loop of
 * create, solve, read, destroy on one model allocates nothing after its first pass, and gives
 * the same numbers every pass. mf_model_set drops the kept solver (the model changed);
 * mf_model_destroy frees it. The fields and the stability of the steps are computed when first
 * read (mf_solver_nodes, _samples, _step, _info, _touchdowns, _write, _json), not by the solve.
 * Creating and destroying solvers of one model handle from several threads at once is safe.
 *
 * Build against the installed library with `pkg-config --cflags --libs mfrod`, or in CMake with
 * find_package(mfrod) and the target mfrod::mfrod (shared) or mfrod::mfrod_static. */
#ifndef MFROD_H
#define MFROD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MF_VERSION "0.1.0"
#define MF_VERSION_MAJOR 0
#define MF_VERSION_MINOR 1
#define MF_VERSION_PATCH 0

/* Marks the functions that the shared library exports; it is built with -fvisibility=hidden, so
 * everything else in it stays private. */
#if defined(__GNUC__) || defined(__clang__)
#define MF_API __attribute__((visibility("default")))
#else
#define MF_API
#endif

/* Status codes. Positive codes are recoverable inside the solver (SUNDIALS' convention:
 * the stepper cuts the increment and retries); negative codes are final. */
enum {
    MF_OK = 0,
    MF_RETRY = 1,        /* recoverable: non-finite value, stretch law out of range */
    MF_EINPUT = -1,      /* the model or the command line is invalid */
    MF_ENOMEM = -2,      /* out of memory */
    MF_ESINGULAR = -3,   /* singular tangent */
    MF_ENOCONVERGE = -4, /* a step did not converge after every retry */
    MF_EIO = -5,         /* a file could not be read or written */
    MF_EINTERNAL = -6    /* a bug: please report it */
};

/* An error record: where (file:line:col when the fault has a place) and what rule was broken. */
typedef struct {
    int code;
    char where[512];
    char message[1024];
} mf_error;

/* Fills err (if not NULL) with code and a printf-style message; where is left as it is.
 * Returns code. */
MF_API int mf_error_set(mf_error *err, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Fills err with a place: "file:line:col" (line, col > 0), "file" (line == 0). Returns code. */
MF_API int mf_error_at(mf_error *err, int code, const char *file, int line, int col,
                       const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* ---- library ----------------------------------------------------------------------------------
 */

/* The library's version, "MAJOR.MINOR.PATCH": that of the library linked at run time, which may
 * differ from the MF_VERSION of the header compiled against. Static storage; never NULL. */
MF_API const char *mf_version(void);

/* A short name of a status code: "MF_OK", "MF_EINPUT", ...; "unknown status" for any other
 * value. Static storage; never NULL. */
MF_API const char *mf_status_name(int code);

/* Frees a string returned by mf_model_yaml, mf_import_moordyn or mf_solver_json. NULL is
 * ignored. */
MF_API void mf_free(void *p);

/* ---- models -----------------------------------------------------------------------------------
 */

/* A model: the text of a model file (README "The model file"), the overrides applied to it, and
 * the resolved, validated model they give. Opaque. */
typedef struct mf_model_handle mf_model_handle;

/* Reads and validates the model file at path. The file is read once: its text is kept in the
 * handle, so later overrides do not read it again. Returns a new handle (the caller's: free it
 * with mf_model_destroy), or NULL with err filled: MF_EIO when the file cannot be read,
 * MF_EINPUT with file:line:col when the model is invalid, MF_ENOMEM. */
MF_API mf_model_handle *mf_model_open(const char *path, mf_error *err);

/* mf_model_open and the overrides sets[0..nset) ("KEY=VALUE", as `mfrod solve --set` takes
 * them; copied) at once: the model of the file with every override, in order, read and
 * validated together, with the command line's diagnostics. Returns a new handle or NULL with err
 * filled (MF_EIO, MF_EINPUT with file:line:col or "--set KEY=VALUE", MF_ENOMEM). */
MF_API mf_model_handle *mf_model_open_set(const char *path, int nset, const char *const *sets,
                                          mf_error *err);

/* The same from YAML text in memory (NUL-terminated; copied). name (may be NULL: "model") stands
 * for the file in diagnostics and in the result document's "model". Returns a new handle or NULL
 * with err filled (MF_EINPUT, MF_ENOMEM). */
MF_API mf_model_handle *mf_model_from_string(const char *yaml, const char *name, mf_error *err);

/* Overrides one key by its dotted path, as `mfrod solve --set KEY=VALUE` does: value is YAML
 * ("81", "[90, 0, 20]", "{position: [0, 0, 0]}"); list items by index ("point_loads.0.force").
 * The key need not be in the text; an unknown key or a value that breaks a rule is MF_EINPUT
 * (where: "--set KEY=VALUE"), and then the model is left as it was. On success the model is
 * read again from its text with every override so far, in order: a later override of a key wins.
 * Solvers created before keep the model they were created with. Returns MF_OK, MF_EINPUT or
 * MF_ENOMEM. */
MF_API int mf_model_set(mf_model_handle *m, const char *key, const char *value, mf_error *err);

/* The resolved model as YAML, every default filled in (what `mfrod check` prints); it reads
 * back to the same model. Returns a new string (free it with mf_free), or NULL with err filled
 * (MF_EINPUT for a NULL handle, MF_ENOMEM). */
MF_API char *mf_model_yaml(const mf_model_handle *m, mf_error *err);

/* Translates a MoorDyn v2 input file (LINE TYPES, POINTS, BODIES, LINES, OPTIONS; docs/moordyn.md)
 * into the text of an mfrod model that the user can read and change: a new string (free it with
 * mf_free) that starts with comment lines listing what has no static meaning and was left out
 * (damping, time steps, outputs, ...). NULL with err filled when the file cannot be read
 * (MF_EIO) or is not an input file mfrod can translate (MF_EINPUT, where: "FILE:LINE:COL"). */
MF_API char *mf_import_moordyn(const char *path, mf_error *err);

/* What a model is, for a program that reports on it. The strings are borrowed: valid until the
 * model is changed (mf_model_set) or destroyed. */
typedef struct {
    const char *title;            /* title, NULL when the model has none */
    const char *method;           /* discretization.method: "lrpim", "fem" or "rpim" */
    const char *output_directory; /* output.directory, NULL when not given */
    int steps;                    /* steps of the whole run: analysis.steps and every stage's */
    int stages;                   /* stages after the static load steps */
    int seabed;                   /* 1: the model has a seabed */
    int attachments;              /* attachments (mf_model_attachment) */
} mf_model_properties;

/* Fills info. Returns MF_OK, or MF_EINPUT for a NULL argument. */
MF_API int mf_model_info(const mf_model_handle *m, mf_model_properties *info, mf_error *err);

/* Attachment `index` (0-based, in the model's order): its arc length into *s and its position
 * into position[3], each when not NULL. Returns MF_OK, or MF_EINPUT for a NULL model or an index
 * out of range. */
MF_API int mf_model_attachment(const mf_model_handle *m, int index, double *s,
                               double position[3], mf_error *err);

/* Frees the model handle and everything in it. NULL is ignored. Solvers created from it stay
 * valid: each has its own copy of the model. */
MF_API void mf_model_destroy(mf_model_handle *m);

/* ---- solvers ----------------------------------------------------------------------------------
 */

/* A solver: a discretized model (its own copy), its state, and the record of every converged
 * step. Opaque. */
typedef struct mf_solver_handle mf_solver_handle;

/* Discretizes the model (copied: m may be destroyed or changed afterwards) and sets the initial
 * shape, or takes the solver m keeps from an earlier one, reset (see "Repeated solves"): the
 * same start either way. Nothing is solved yet. Returns a new handle (free it with mf_solver_destroy), or NULL
 * with err filled: MF_EINPUT (a NULL model, or a model the discretization refuses), MF_ENOMEM,
 * MF_ESINGULAR. */
MF_API mf_solver_handle *mf_solver_create(const mf_model_handle *m, mf_error *err);

/* Progress report, called from inside mf_solver_solve: after every Newton iteration (done == 0,
 * and stage == step == -1: the step being solved is the one after the last reported), and after
 * every converged step (done == 1, with its stage, its step number within the stage, 1 ..
 * nsteps, and the stage's nsteps). iteration and residual are the Newton iteration count and the
 * scaled residual norm. The callback must not call back into this solver. */
typedef void (*mf_progress_callback)(void *ctx, int stage, int step, int nsteps, int iteration,
                                     double residual, int done);

/* Installs (fn, ctx) as the progress report of s; fn NULL removes it. Returns MF_OK, or
 * MF_EINPUT for a NULL solver. */
MF_API int mf_solver_set_progress(mf_solver_handle *s, mf_progress_callback fn, void *ctx,
                                  mf_error *err);

/* Solves everything the model asks for, in one call: the static load steps (analysis.steps),
 * then every stage (the remaining ones, after mf_solver_advance); the load stepping, cut-back
 * and stages run inside; read the steps afterwards. A solver solves once: a second call is
 * MF_EINPUT.
 * Returns MF_OK when every step converged; MF_ENOCONVERGE when a step failed after every retry,
 * or when every step converged but the last equilibrium is unstable and the model does not say
 * analysis.allow_unstable: true (failure kind "unstable_equilibrium") (the converged steps are
 * kept and can be read and written; mf_solver_failure says why, err says where); another negative code (MF_ENOMEM, MF_EINPUT, MF_EINTERNAL) with err
 * filled. */
MF_API int mf_solver_solve(mf_solver_handle *s, mf_error *err);

/* Solves the next step only (the static load steps, then each stage's steps, in order), for a
 * caller that looks at or changes nothing between steps but wants them one at a time: returns
 * MF_OK with *finished = 0 after a converged step, MF_OK with *finished = 1 once every step is
 * done (the solver then counts as solved), MF_ENOCONVERGE when the step failed after every retry
 * (err says where and why; *finished = 1). mf_solver_solve afterwards solves the remaining
 * steps. */
MF_API int mf_solver_advance(mf_solver_handle *s, int *finished, mf_error *err);

/* A warm start: solve s from the last static equilibrium of `previous` (a solved solver of a
 * neighbouring case: the same discretization, another end position or load) instead of the
 * model's initial shape. The static stage then takes one step at the full loads, the held ends
 * moving from where `previous` held them, cut back as any step; the stages follow as usual. The
 * equilibrium is the one a cold start reaches wherever that one is unique (seabed friction,
 * which depends on the path, is refused). Call before mf_solver_solve. Returns MF_OK, or
 * MF_EINPUT (with the reason) for a NULL argument, a solver that has started, or a previous
 * solver with no static step or another node set. */
MF_API int mf_solver_start_from(mf_solver_handle *s, const mf_solver_handle *previous,
                                mf_error *err);

/* The number of converged steps (0 before mf_solver_solve), or MF_EINPUT for a NULL solver. */
MF_API int mf_solver_nsteps(const mf_solver_handle *s, mf_error *err);

/* What a solver is and how its solve went. */
typedef struct {
    int solved;            /* mf_solver_solve has run */
    int converged;         /* every step converged (0 before the solve) */
    int nsteps;            /* converged steps recorded */
    int nodes;             /* field nodes */
    int equations;         /* unknowns of the discrete system, those fixed by end conditions too */
    int dimension;         /* 2: planar (x-z) unknowns; 3: spatial */
    int samples;           /* points of mf_solver_samples per step (output.samples; 0: none) */
    int newton_iterations; /* over the whole solve */
    /* Where the solve stopped when a step failed (-1, -1, 0 otherwise). */
    int failure_stage, failure_step;
    double failure_load_factor;
    /* Summary over every converged step (0 and -1 when there is none): the largest tension,
     * where (s) and in which step; the smallest bend radius 1/curvature (HUGE_VAL when the rod
     * is straight everywhere), where and in which step (an index 0 .. nsteps - 1 for
     * mf_solver_step; result.json's summary gives the same step 1-based). */
    double max_tension, max_tension_s;
    int max_tension_step;
    double min_bend_radius, min_bend_radius_s;
    int min_bend_radius_step;
    int unstable_steps;   /* converged steps whose equilibrium is unstable */
    const char *failure_kind; /* the failure's class (README "Failures"), NULL when none */
    /* The estimated relative errors of the position, the tension and the reactions, the largest
     * over the steps (result.json's summary "error_estimate", docs/accuracy.md); NAN where no
     * honest estimate exists, and for a system. */
    double error_estimate[3];
    /* discretization.tolerance's adaptive nodes (docs/accuracy.md "Adaptive nodes"): the solves
     * made (0: no tolerance), whether the error estimate met the tolerance, the largest estimate
     * reached over position, tension and reactions (NAN: none honest), and why not when not
     * met (NULL otherwise). */
    /* Whether the error estimate says the summary's extremes are resolved: 1, 0, or -1 (no
     * estimate): the maximum tension's step's tension estimate within 1e-3, the minimum bend
     * radius's curvature error (10 e L / h^2 from the position estimate e at the node spacing h
     * there) within a tenth of its curvature (docs/accuracy.md). */
    int max_tension_resolved, min_bend_radius_resolved;
    int adapt_passes;
    int adapt_met;
    double adapt_tolerance, adapt_estimate;
    const char *adapt_note;
} mf_solution_info;

/* Fills info. Returns MF_OK, or MF_EINPUT for a NULL argument. */
MF_API int mf_solver_info(const mf_solver_handle *s, mf_solution_info *info, mf_error *err);

/* One converged step. */
typedef struct {
    int stage;          /* 0: the static load steps; k >= 1: the model's k-th stage */
    int step;           /* number within its stage, 1 .. that stage's steps (under arc length,
                           1 .. the number of points the stage took) */
    double load_factor; /* of the static loads, 1 once fully applied */
    int iterations;     /* Newton iterations, every sub-step included */
    int cutbacks;       /* sub-steps that failed and were retried smaller */
    double residual;    /* final scaled residual norm */
    double reaction_start[3], reaction_end[3]; /* as mf_solver_reactions */
    int nodes, samples;                        /* the n of mf_solver_nodes and mf_solver_samples */
    int stable; /* 1: the equilibrium is stable (the energy's second variation is positive
                   definite); 0: unstable; -1: not known */
    double lowest_eigenvalue; /* the second variation's lowest eigenvalue against the mass matrix
                                 of the trial functions, over its physical scale EI (pi/L)^4 +
                                 T_max (pi/L)^2: the same at any node count (docs/stability.md);
                                 NAN when not known */
    int negative_eigenvalues; /* how many of its eigenvalues are negative; -1: not known */
    double stage_parameter;   /* the fraction of its stage's change applied: the load factor in
                                 stage 0, the linear progress of a later stage's keys (0 .. 1;
                                 under arc length it falls and rises with the path, and the
                                 stage's last step is at 1) */
    /* The critical point the step passed, if any (README "Failures and stability"): 0 none, 1 a
     * bifurcation, 2 a limit point; its stage parameter and load factor; whether the path left
     * it on a stable branch. */
    int critical;
    double critical_stage_parameter, critical_load_factor;
    int critical_switched;
    /* The step ends a snap-through (arc length over a limit point and back to a stable
     * equilibrium, docs/stability.md): 1, with the converged step index (0-based) of the stable
     * equilibrium before the limit point and the limit's stage parameter; 0 otherwise. */
    int snap_through;
    int snap_from_step;
    double snap_stage_parameter;
    /* The step's start was escaped (docs/stability.md "Unstable starts"): 1 when the first
     * sub-step from the initial shape converged to an unstable equilibrium (escape_lowest its
     * lowest eigenvalue, escape_negative their count) that a perturbation along a mode (its
     * amplitude over L, signed) left for this stable one; 0 otherwise. */
    int escaped_start;
    double escape_lowest;
    int escape_negative;
    double escape_amplitude;
    /* How the start was left: 0 a perturbation along the mode, 1 the catenary start, 2 the
     * continuation in EI of a soft rod (docs/stability.md "Soft starts"). */
    int escape_by;
} mf_step_info;

/* Fills info with converged step `step` (0 .. nsteps - 1). Returns MF_OK, or MF_EINPUT for a
 * NULL argument or a step out of range. */
MF_API int mf_solver_step(const mf_solver_handle *s, int step, mf_step_info *info, mf_error *err);

/* One segment of the line (rod.segments, in order; a line without them is one segment) over every
 * converged step: its extent in s, its largest tension, where and in which step, its breaking
 * load and utilization max_tension / MBL (NAN when the breaking load is not known), its smallest
 * bend radius (HUGE_VAL when straight throughout), where and in which step. */
typedef struct {
    double s0, s1;
    double max_tension, max_tension_s;
    int max_tension_step;
    double mbl, utilization;
    double min_bend_radius, min_bend_radius_s;
    int min_bend_radius_step;
} mf_segment_info;

/* The number of segments (>= 1), or MF_EINPUT for a NULL solver. */
MF_API int mf_solver_nsegments(const mf_solver_handle *s, mf_error *err);

/* Fills info for segment `index` (0 .. nsegments - 1). Returns MF_OK, or MF_EINPUT for a NULL
 * argument, an index out of range or before mf_solver_solve (no step). */
MF_API int mf_solver_segment(const mf_solver_handle *s, int index, mf_segment_info *info,
                             mf_error *err);

/* The reactions of converged step `step`: the force each end's support exerts on the rod, in the
 * model's axes (x, y, z); zero in free directions. start and end hold 3 doubles each. Returns
 * MF_OK, or MF_EINPUT for a NULL argument or a step out of range. */
MF_API int mf_solver_reactions(const mf_solver_handle *s, int step, double start[3], double end[3],
                               mf_error *err);

/* The reaction of attachment `index` (0-based, in the model's order) at converged step `step`,
 * into out[3], model axes. Returns MF_OK, or MF_EINPUT for a NULL argument, a step or an index
 * out of range; the number of attachments is mf_solver_nattachments. */
MF_API int mf_solver_attachment_reaction(const mf_solver_handle *s, int step, int index,
                                         double out[3], mf_error *err);
MF_API int mf_solver_nattachments(const mf_solver_handle *s, mf_error *err);

/* Fields along the rod at n points, as borrowed arrays of n doubles (README "The result
 * document"): s the unstretched arc length; x, y, z the position; tension T = F.t, positive in
 * tension; curvature |r' x r''| / |r'|^3; lambda the multiplier; stretch |r'|; moment EI
 * curvature. */
typedef struct {
    int n;
    const double *s, *x, *y, *z, *tension, *curvature, *lambda, *stretch, *moment;
} mf_field_view;

/* The fields at the nodes of converged step `step`. The arrays belong to s: valid until
 * mf_solver_destroy. Returns MF_OK, or MF_EINPUT for a NULL argument or a step out of range
 * (and then *out is zeroed). */
MF_API int mf_solver_nodes(const mf_solver_handle *s, int step, mf_field_view *out, mf_error *err);

/* The same at output.samples evenly spaced values of s; n == 0 and every array NULL when the
 * model asks for no samples (set "output.samples" to get them). */
MF_API int mf_solver_samples(const mf_solver_handle *s, int step, mf_field_view *out,
                             mf_error *err);

/* Why the solve stopped, when a step failed after every retry ("singular tangent ... ; the
 * increment was cut 10 times ..."); mf_solver_info says at which stage and step. NULL when no
 * step failed, before the solve, or for a NULL solver. Borrowed: valid until mf_solver_destroy. */
MF_API const char *mf_solver_failure(const mf_solver_handle *s);

/* Writes the result files into dir, created (with its parents) if missing: the files of
 * `mfrod solve -o dir` (result.json, history.csv, result.pvd, and step_NNNN.csv and .vtp per
 * converged step, numbered from 1), each written to a temporary name and renamed; then the
 * step_NNNN.csv/.vtp of an earlier run past the last step are removed (no other file). It takes
 * no lock: `mfrod solve` holds dir/.mfrod.lock for its run. Also after a failed solve (the document records the failure).
 * Returns MF_OK; MF_EINPUT for a NULL argument or before mf_solver_solve; MF_EIO (or MF_EINPUT for
 * a directory that cannot be made) with err filled. */
MF_API int mf_solver_write(const mf_solver_handle *s, const char *dir, mf_error *err);

/* The result document (result.json) as a string: free it with mf_free. NULL with err filled for
 * a NULL solver, before mf_solver_solve (MF_EINPUT) or out of memory (MF_ENOMEM). */
MF_API char *mf_solver_json(const mf_solver_handle *s, mf_error *err);

/* Where converged step `step` touches down on the seabed (README "The result document",
 * "touchdown"): up to max arc lengths s into out. Returns their number (0 without a seabed or a
 * contact), or MF_EINPUT for a NULL solver, a step out of range, or out NULL with max > 0. */
MF_API int mf_solver_touchdowns(const mf_solver_handle *s, int step, double *out, int max,
                                mf_error *err);

/* Creates dir (and its parents) if missing and checks that the result files can be written
 * there, as mf_solver_write does first; a program calls it before solving to refuse an output
 * directory that cannot be used before any work (`mfrod solve -o`). Returns MF_OK, or MF_EINPUT
 * with err filled (where: the directory) and nothing left behind. */
MF_API int mf_output_directory(const char *dir, mf_error *err);

/* Frees the solver and everything it recorded, or keeps it in its model handle for the next
 * mf_solver_create (see "Repeated solves" above). NULL is ignored. */
MF_API void mf_solver_destroy(mf_solver_handle *s);

/* ---- systems ----------------------------------------------------------------------------------
 *
 * A model with `lines` (README "Systems") is a system: lines joined at named points and bodies.
 * Its solver is made, solved, written and destroyed as a one-line model's (mf_solver_create,
 * mf_solver_set_progress, mf_solver_solve, mf_solver_nsteps, mf_solver_info, mf_solver_step,
 * mf_solver_failure, mf_solver_write, mf_solver_json, mf_solver_destroy); the accessors of one
 * line's fields (mf_solver_nodes, _samples, _reactions, _touchdowns, _segment, ...) refuse it
 * with MF_EINPUT and are called on mf_solver_line(s, l), a view of line l that every one of them
 * takes (its steps are the system's steps). mf_solver_advance and mf_solver_start_from refuse a
 * system. */

/* The number of lines of a system's solver (0 for a one-line model), or MF_EINPUT for NULL. */
MF_API int mf_solver_nlines(const mf_solver_handle *s, mf_error *err);

/* Line `line` (0 .. nlines - 1) of a system's solver, as a solver of its own: borrowed, valid
 * until mf_solver_destroy(s), never destroyed by itself (mf_solver_destroy ignores it). NULL with
 * err filled (MF_EINPUT) for a NULL solver, a one-line solver or an index out of range. */
MF_API const mf_solver_handle *mf_solver_line(const mf_solver_handle *s, int line,
                                              mf_error *err);

/* The name of line `line` (borrowed), NULL when there is none. */
MF_API const char *mf_solver_line_name(const mf_solver_handle *s, int line);

/* A point or a body of a system at one converged step. */
typedef struct {
    const char *name;      /* borrowed, valid until mf_solver_destroy */
    int dof;               /* 3: a point (x, y, z); 6: a body (x, y, z, roll, pitch, yaw) */
    unsigned fixed;        /* its held coordinates, bit k for coordinate k (x = 1, y = 2, ...) */
    double position[6];    /* where it is (angles in rad); the first dof are used */
    double force[6];       /* the lines' total force on it, and on a body their moment about
                              its origin, global axes */
    double stiffness[36];  /* dof x dof, row-major: -d(force)/d(position) at the equilibrium,
                              every other free coordinate re-balanced; NAN where the others have
                              no stiffness to re-balance with */
} mf_connection_info;

/* The number of points and bodies (points first, in the model's order), or MF_EINPUT. */
MF_API int mf_solver_nconnections(const mf_solver_handle *s, mf_error *err);

/* The name of point or body `index` (borrowed) and its number of coordinates in *dof (3 or 6;
 * dof may be NULL); NULL for a one-line solver or an index out of range. */
MF_API const char *mf_solver_connection_name(const mf_solver_handle *s, int index, int *dof);

/* Point or body `index` at converged step `step`. MF_OK, or MF_EINPUT for a NULL argument, a
 * one-line solver, or a step or index out of range. */
MF_API int mf_solver_connection(const mf_solver_handle *s, int step, int index,
                                mf_connection_info *info, mf_error *err);

/* The estimated discretization error of point or body `index` at converged step `step`, of a
 * system solved with discretization.tolerance (the kept pass's; docs/accuracy.md "Adaptive nodes
 * of a system"): estimate[0] that of a point's position or a body's translation (the model's
 * length unit), estimate[1] that of a body's rotation (rad; NAN for a point); 0 where held, NAN
 * where there is none (no tolerance, a later stage's step). MF_OK, or MF_EINPUT as
 * mf_solver_connection (and for a NULL estimate). */
MF_API int mf_solver_connection_estimate(const mf_solver_handle *s, int step, int index,
                                         double estimate[2], mf_error *err);

/* Where line `line` is held at converged step `step`: the force it exerts on what holds each
 * end (its point, body or support), global axes; the tension there (the force's magnitude) and
 * the angle of its pull below the horizontal (degrees). */
typedef struct {
    double start_force[3], end_force[3];
    double start_tension, end_tension;
    double start_angle, end_angle;
} mf_line_ends_info;

MF_API int mf_solver_line_ends(const mf_solver_handle *s, int step, int line,
                               mf_line_ends_info *info, mf_error *err);

#ifdef __cplusplus
}
#endif
#endif
