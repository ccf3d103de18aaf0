/* A sweep across machines (docs/sweeps.md "MPI"): under mpirun or srun every rank runs its own
 * worker processes; rank 0 is the queue, handing out one case per request (dynamic load
 * balancing) and gathering the records into the table. Compiled with MPI when CMake finds it
 * (MFROD_HAVE_MPI); without it, a launch with several ranks is refused. */
#include "sweep.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef MFROD_HAVE_MPI
#include <mpi.h>
#endif

/* The launchers' variables: Open MPI, MPICH/Hydra and Slurm's PMI, PMIx, MVAPICH. */
static const char *const size_vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE",
                                        "MV2_COMM_WORLD_SIZE"};
static const char *const rank_vars[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK",
                                        "MV2_COMM_WORLD_RANK"};

static long env_number(const char *const *names, int n)
{
    for (int i = 0; i < n; i++) {
        const char *v = getenv(names[i]);
        char *end = NULL;
        long x = v ? strtol(v, &end, 10) : -1;
        if (v && end && end != v && !*end) return x;
    }
    return -1;
}

int mf_sweep_mpi_rank_hint(void)
{
    long r = env_number(rank_vars, 4);
    return r < 0 ? 0 : (int)r;
}

int mf_sweep_mpi_launched(void)
{
    long size = env_number(size_vars, 4);
#ifdef MFROD_HAVE_MPI
    return size >= 1 || env_number(rank_vars, 4) >= 0;
#else
    return size > 1 ? -1 : 0;
#endif
}

#ifdef MFROD_HAVE_MPI

enum { TAG_REQUEST = 1, TAG_RESULT = 2, TAG_WORK = 3, TAG_DONE = 4 };

int mf_sweep_mpi_init(int *rank, int *size)
{
    if (MPI_Init(NULL, NULL) != MPI_SUCCESS) return MF_EINTERNAL;
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    return MF_OK;
}

void mf_sweep_mpi_finalize(void)
{
    int up = 0, down = 0;
    MPI_Initialized(&up);
    MPI_Finalized(&down);
    if (up && !down) MPI_Finalize();
}

/* The next case without a row, or -1. */
static int32_t next_case(const mf_sweep_table *t, int *next)
{
    while (*next < t->nrows && t->rows[*next])
        (*next)++;
    return *next < t->nrows ? (int32_t)(*next)++ : -1;
}

/* The most cases one answer carries: enough that a rank's requests are few (each one a round
 * trip through both ranks' polling), few enough that the queue's tail stays balanced. */
#define MAX_CHUNK 64

/* Rank 0: its own workers take cases from the queue directly; another rank's request for up
 * to `want` cases gets a chunk of them (guided: about the cases left over twice the workers,
 * so the chunks shrink toward the end and no rank is left with a long tail), an empty answer
 * when none are left. Results come one a message and need no answer. */
static int master(const mf_sweep_plan *plan, mf_sweep_table *t, mf_sweep_pool *pool, int quiet,
                  int ok, int size)
{
    int next = ok ? 0 : t->nrows, remotes = size - 1, rc = MF_OK;
    int workers = size * (mf_sweep_pool_idle(pool) > 0 ? mf_sweep_pool_idle(pool) : 1);
    mf_sweep_result r;
    int32_t chunk[MAX_CHUNK];
    for (;;) {
        while (mf_sweep_pool_idle(pool) > 0) {
            int32_t c = next_case(t, &next);
            if (c < 0) break;
            mf_sweep_pool_give(pool, c);
        }
        int handled = 0, flag = 0;
        MPI_Status st;
        while (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS &&
               flag) {
            handled = 1;
            if (st.MPI_TAG == TAG_RESULT) {
                MPI_Recv(&r, (int)sizeof r, MPI_BYTE, st.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD,
                         MPI_STATUS_IGNORE);
                if (rc == MF_OK) rc = mf_sweep_table_put(t, plan, &r);
                continue;
            }
            int32_t want = 0;
            MPI_Recv(&want, 1, MPI_INT32_T, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            if (st.MPI_TAG == TAG_DONE) {
                remotes--;
                continue;
            }
            int left = t->nrows - next, give = left / (2 * workers);
            if (give > want) give = want;
            if (give > MAX_CHUNK) give = MAX_CHUNK;
            if (give < 1) give = 1;
            int n = 0;
            while (rc == MF_OK && n < give) {
                int32_t c = next_case(t, &next);
                if (c < 0) break;
                chunk[n++] = c;
            }
            MPI_Send(chunk, n, MPI_INT32_T, st.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
        }
        if (remotes == 0 && mf_sweep_pool_busy(pool) == 0 &&
            (next >= t->nrows || mf_sweep_pool_idle(pool) == 0))
            return rc;
        if (mf_sweep_pool_wait(pool, handled ? 0 : 1, &r) && rc == MF_OK)
            rc = mf_sweep_table_put(t, plan, &r);
        mf_sweep_progress(t, quiet, 0);
    }
}

static void give(mf_sweep_pool *pool, int32_t c)
{
    if (mf_sweep_pool_give(pool, c) != MF_OK)
        fprintf(stderr, "mfrod: error: case %d lost: no worker to take it\n", (int)c + 1);
}

/* Another rank: its workers' free places asked for while they still have cases queued (one
 * request out at a time), so that the answer's round trip overlaps their work; every result
 * sent as it comes. An empty answer: no cases left. */
static int serve(mf_sweep_pool *pool)
{
    int no_more = 0, asked = 0, nq = 0, head = 0;
    int32_t queue[MAX_CHUNK], none = 0;
    mf_sweep_result r;
    for (;;) {
        int flag = 0;
        MPI_Status st;
        if (asked && MPI_Iprobe(0, TAG_WORK, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS && flag) {
            int n = 0;
            MPI_Get_count(&st, MPI_INT32_T, &n);
            MPI_Recv(queue, MAX_CHUNK, MPI_INT32_T, 0, TAG_WORK, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            asked = 0;
            nq = n;
            head = 0;
            if (n == 0) no_more = 1;
        }
        while (head < nq && mf_sweep_pool_idle(pool) > 0)
            give(pool, queue[head++]);
        int idle = mf_sweep_pool_idle(pool);
        if (!no_more && !asked && head == nq && idle > 0) {
            int32_t want = idle < MAX_CHUNK ? idle : MAX_CHUNK;
            MPI_Send(&want, 1, MPI_INT32_T, 0, TAG_REQUEST, MPI_COMM_WORLD);
            asked = 1;
        }
        if (!asked && head == nq && mf_sweep_pool_busy(pool) == 0) break;
        /* With an answer due, look for it every millisecond; else sleep until a worker ends. */
        if (!mf_sweep_pool_wait(pool, asked ? 1 : -1, &r)) continue;
        MPI_Send(&r, (int)sizeof r, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    }
    MPI_Send(&none, 1, MPI_INT32_T, 0, TAG_DONE, MPI_COMM_WORLD);
    return MF_OK;
}

int mf_sweep_mpi_run(const mf_sweep_plan *plan, mf_sweep_table *t, mf_sweep_pool *pool, int quiet,
                     int ok)
{
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return rank == 0 ? master(plan, t, pool, quiet, ok, size) : serve(pool);
}

#else

int mf_sweep_mpi_init(int *rank, int *size)
{
    *rank = 0;
    *size = 1;
    return MF_OK;
}

void mf_sweep_mpi_finalize(void) {}

int mf_sweep_mpi_run(const mf_sweep_plan *plan, mf_sweep_table *t, mf_sweep_pool *pool, int quiet,
                     int ok)
{
    (void)plan;
    (void)t;
    (void)pool;
    (void)quiet;
    (void)ok;
    return MF_EINTERNAL;
}

#endif
