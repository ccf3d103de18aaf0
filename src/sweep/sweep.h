/* mfrod sweep: design-load-case sweeps (docs/sweeps.md). Private to src/sweep/: the plan (the base
 * model text and the cases), the fixed-format result record a worker sends back, the table of
 * rows, the worker pool and the MPI driver. Built on the public API (include/mfrod.h) only. */
#ifndef MF_SWEEP_H
#define MF_SWEEP_H

#include "mfrod.h"

#include <stdint.h>

/* Attachment reactions carried per case (more are dropped from the table, docs/sweeps.md). */
#define MF_SWEEP_MAX_ATTACH 8
/* A system's numbers in a row: its bodies' and free points' coordinates and its lines' end
 * tensions, the first this many (the record stays below PIPE_BUF: one write, never torn). */
#define MF_SWEEP_MAX_SYS 240
#define MF_SWEEP_MAX_SEG 12 /* segments whose design numbers are columns */
#define MF_SWEEP_SEG_COLS 5 /* each one's: max tension and where, utilization, min bend radius and where */

enum { MF_SWEEP_CONVERGED = 0, MF_SWEEP_FAILED = 1, MF_SWEEP_INVALID = 2 };

/* What every case starts from: the model text without its sweep: section (blanked, so that
 * file:line:col stays that of the file), the keys and one row of values per case. */
typedef struct {
    char *model_text;
    const char *model_name; /* the model file, for diagnostics */
    int nkeys, ncases;
    char **keys;   /* [nkeys] dotted paths */
    char **values; /* [ncases * nkeys] YAML text; "" leaves the key as the model has it */
    int touchdown; /* the model (or a case) has a seabed: the table has touchdown_s */
    int nattach;   /* attachment reactions in the table, from the base model */
    int nsys;      /* a system's columns (docs/sweeps.md): each body's and free point's
                      coordinates, each line's end tensions, from the base model */
    char **sys_cols; /* [nsys] their names */
    int nseg;        /* a segmented line's segments in the table (0: one segment), up to
                        MF_SWEEP_MAX_SEG, from the base model */
    int keep_results;
    int warm; /* --continue-from-previous: a case starts from the last case its worker solved */
    const char *outdir;
} mf_sweep_plan;

/* The fixed-format record of one case, as a worker writes it down its pipe in one write()
 * (smaller than PIPE_BUF, so never interleaved or torn). */
typedef struct {
    int32_t index; /* 0-based case */
    int32_t status;
    int32_t iterations, steps, unstable_steps, has_summary, has_bend, has_touchdown, nattach;
    int32_t nsys;          /* a system's numbers in sys[] (0: a one-line model) */
    int32_t has_reactions; /* start and end reactions known (not of a system) */
    double seconds;
    double max_tension, max_tension_s, min_bend_radius, min_bend_radius_s, touchdown_s;
    double start[3], end[3];
    double error[3]; /* the estimated relative errors (mf_solution_info); NAN: not known */
    double attach[MF_SWEEP_MAX_ATTACH][3];
    double sys[MF_SWEEP_MAX_SYS];
    int32_t nseg; /* segments in seg[] */
    double seg[MF_SWEEP_MAX_SEG][MF_SWEEP_SEG_COLS]; /* NAN: not known (no MBL, straight) */
    char failure_kind[32];
    char message[1024];
} mf_sweep_result;
_Static_assert(sizeof(mf_sweep_result) <= 4096, "a worker's record must fit one pipe write");

/* The table: its columns and a row of cells (CSV text) per case; NULL row: not yet run. */
typedef struct {
    int ncols, nrows, done, failed;
    int status_col; /* the column of status */
    int journal;    /* DIR/sweep.partial.csv open for appending, -1 when not */
    char **cols;
    char ***rows;
} mf_sweep_table;

/* Fills err with "out of memory" and returns MF_ENOMEM. */
static inline int mf_sweep_no_memory(mf_error *err)
{
    mf_error_set(err, MF_ENOMEM, "out of memory");
    return MF_ENOMEM;
}

/* ---- cases.c: the plan ---- */
/* The whole file at path, NUL-terminated (the caller frees it), or NULL with err filled. */
char *mf_sweep_read_file(const char *path, mf_error *err);
/* Reads the model (whose sweep: section, if any, gives the cases when cases_path is NULL) and
 * the cases CSV into plan; validates the base model. MF_OK or MF_EINPUT/MF_EIO/MF_ENOMEM with
 * err filled. */
int mf_sweep_plan_init(mf_sweep_plan *plan, const char *model_path, const char *cases_path,
                       mf_error *err);
void mf_sweep_plan_free(mf_sweep_plan *plan);

/* ---- run.c: one case ---- */
void mf_sweep_run_case(const mf_sweep_plan *plan, int index, mf_sweep_result *r);
/* A result for a case that a worker could not finish (status failed, kind and message). */
void mf_sweep_result_lost(mf_sweep_result *r, int index, const char *kind, const char *message,
                          double seconds);

/* ---- table.c: sweep.csv, sweep.json, the journal, --resume ---- */
int mf_sweep_table_init(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err);
void mf_sweep_table_free(mf_sweep_table *t);
/* Loads the rows of an earlier run of the same sweep (sweep.csv, then the journal) into t. */
int mf_sweep_table_resume(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err);
/* Opens the journal (sweep.partial.csv) for appending; rewritten from t's rows first. */
int mf_sweep_journal_open(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err);
/* Records r as its case's row, and appends it to the journal. */
int mf_sweep_table_put(mf_sweep_table *t, const mf_sweep_plan *plan, const mf_sweep_result *r);
/* Writes sweep.csv and sweep.json (temporary names, renamed) and drops the journal. */
int mf_sweep_table_write(mf_sweep_table *t, const mf_sweep_plan *plan, mf_error *err);
/* Reads one CSV record from *p (RFC 4180 quoting) into a NULL-terminated array of cells. */
char **mf_sweep_csv_record(const char **p, int *ncells);
void mf_sweep_cells_free(char **cells);

/* ---- pool.c: worker processes ---- */
typedef struct mf_sweep_pool mf_sweep_pool;
/* Forks `jobs` workers over plan; timeout (s, 0: none) per case. */
mf_sweep_pool *mf_sweep_pool_alloc(const mf_sweep_plan *plan, int jobs, double timeout);
void mf_sweep_pool_free(mf_sweep_pool *p);
/* Free places: cases the workers can take now (each holds a few: pool.c). */
int mf_sweep_pool_idle(const mf_sweep_pool *p);
/* Cases handed to workers and not back yet. */
int mf_sweep_pool_busy(const mf_sweep_pool *p);
/* Hands case index to an idle worker. */
int mf_sweep_pool_give(mf_sweep_pool *p, int index);
/* Waits up to wait_ms (-1: until a case ends) for a case to end; fills *r and returns 1 when
 * one did, 0 otherwise. A worker that crashed or ran out of time gives a failed record and is
 * replaced. */
int mf_sweep_pool_wait(mf_sweep_pool *p, int wait_ms, mf_sweep_result *r);

/* ---- sweep.c: progress ---- */
void mf_sweep_progress(const mf_sweep_table *t, int quiet, int final);

/* ---- mpi.c ---- */
/* Whether this process was started by an MPI launcher (mpirun, srun), from its environment:
 * 1 yes, 0 no, -1 with several ranks but built without MPI. */
int mf_sweep_mpi_launched(void);
/* This process's rank as the launcher's environment gives it (0 when it does not). */
int mf_sweep_mpi_rank_hint(void);
int mf_sweep_mpi_init(int *rank, int *size);
/* Runs the sweep over every rank's pool (size > 1): rank 0 hands out the cases without a row
 * of t (none when ok is 0) and fills t; the other ranks pass t NULL. Returns MF_OK or a status. */
int mf_sweep_mpi_run(const mf_sweep_plan *plan, mf_sweep_table *t, mf_sweep_pool *pool, int quiet,
                     int ok);
void mf_sweep_mpi_finalize(void);

/* ---- sweep.c: the command (src/cli/main.c dispatches `mfrod sweep` here) ---- */
int mf_sweep_main(int argc, char **argv);

#endif
