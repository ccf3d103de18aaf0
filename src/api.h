/* The public API's own (src/api.c, src/api_solver.c, not installed): the handles behind
 * include/mfrod.h's opaque types, the cache of solvers a model handle keeps (mfrod.h "Repeated
 * solves"), and the error record every public function fills. */
#ifndef MF_API_H
#define MF_API_H

#include "mfrod.h"

#include "model/model.h"
#include "solver/solver.h"
#include "solver/system.h"

#include <pthread.h>
#include <stdio.h>

/* The solvers of one model handle share this (mfrod.h "Repeated solves"): the handle and every
 * live solver of it hold a reference; the last one out frees it. A destroyed solver whose
 * static steps left its problem as it was built is reset and kept as the spare, which the next
 * mf_solver_create of the same model takes instead of discretizing again. */
typedef struct {
    pthread_mutex_t lock;
    int refs;          /* the model handle (while model_alive) and the live solvers */
    int model_alive;   /* mf_model_destroy not called yet */
    unsigned version;  /* of the model: mf_model_set raises it, and the spare is dropped */
    mf_solver_handle *spare;
} solver_cache;

struct mf_model_handle {
    char *text; /* the model file as read or given, NUL-terminated */
    size_t len;
    char *name;  /* the file's name in diagnostics */
    int nset;    /* overrides applied, in order */
    char **sets; /* [nset] "KEY=VALUE", as --set takes them */
    mf_model *m; /* the resolved model of text and sets */
    solver_cache *cache;
};

struct mf_solver_handle {
    mf_solver *s;         /* a one-line model's solver; NULL for a system */
    mf_system *sys;       /* a system's solver (src/api_system.c), else NULL */
    mf_solver_handle *lines; /* [sys->nline] each line's solver, borrowed views (mf_solver_line) */
    int borrowed;         /* a view of a system's line: destroyed with the system */
    int solved;           /* mf_solver_solve has run (a solver solves once) */
    solver_cache *cache;  /* of the model it was created from */
    unsigned version;     /* the model's version it was created from */
};

/* The error record the functions fill: the caller's, or scratch when err is NULL, so that the
 * internals always have somewhere to write. Cleared on entry. */
mf_error *mf_api_error_of(mf_error *err, mf_error *scratch);

/* A wrong argument: the place is the public function that was given it. */
#define BAD_ARGUMENT(e, ...) mf_error_at((e), MF_EINPUT, __func__, 0, 0, __VA_ARGS__)

/* After an internal failure: the code returned, a place (`where` when the fault has none of its
 * own) and a message, whether the internals wrote one or not. Returns rc. */
int mf_api_complete(mf_error *e, int rc, const char *where);

/* Text written by a writer into a new string (the caller's), through a memory stream. NULL out
 * of memory or when the writer fails, with e completed at place. */
char *mf_api_written_text(int (*write)(const void *obj, FILE *f), const void *obj, mf_error *e,
                          const char *place);

/* A cache holding one reference (the model handle's); NULL out of memory. */
solver_cache *mf_api_cache_alloc(void);

/* Drops one reference; the caller holds c->lock, which this releases. The last frees c and its
 * spare solver. */
void mf_api_cache_release(solver_cache *c);

/* Systems (src/api_system.c): a system model's solver handle, and the functions of
 * api_solver.c that dispatch to them. */
mf_solver_handle *mf_api_system_create(const mf_model_handle *m, mf_error *e);
int mf_api_system_solve(mf_solver_handle *h, mf_error *e);
int mf_api_system_info(const mf_solver_handle *h, mf_solution_info *info, mf_error *e);
int mf_api_system_step(const mf_solver_handle *h, int step, mf_step_info *info, mf_error *e);
int mf_api_system_write(const mf_solver_handle *h, const char *dir, mf_error *e);
char *mf_api_system_json(const mf_solver_handle *h, mf_error *e);
void mf_api_system_free(mf_solver_handle *h);
/* The refusal of a one-line accessor given a system: MF_EINPUT naming fn. */
int mf_api_not_for_system(mf_error *e, const char *fn);
/* The adaptive passes' report (a line's, or a system's: system_adapt.c) as info's adapt_*. */
void mf_api_adapt_info(const mf_adapt_report *a, mf_solution_info *info);

/* Frees a solver handle and its solver (NULL is ignored). */
void mf_api_solver_free(mf_solver_handle *h);

#endif
