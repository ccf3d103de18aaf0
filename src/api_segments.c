/* The public per-segment summary (mfrod.h mf_solver_segment): each segment's extremes over the
 * run, from the result layer's one computation (io/segments.c). */
#include "api.h"

#include "io/segments.h"
#include "solver/record.h"

#include <math.h>
#include <string.h>

int mf_solver_nsegments(const mf_solver_handle *h, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (h->sys) return mf_api_not_for_system(e, __func__);
    return h->s->m->nprop;
}

int mf_solver_segment(const mf_solver_handle *h, int index, mf_segment_info *info, mf_error *err)
{
    mf_error scratch;
    mf_error *e = mf_api_error_of(err, &scratch);
    if (!info) return BAD_ARGUMENT(e, "info is NULL");
    memset(info, 0, sizeof *info);
    if (!h) return BAD_ARGUMENT(e, "the solver is NULL");
    if (h->sys) return mf_api_not_for_system(e, __func__);
    int n = h->s->m->nprop;
    if (index < 0 || index >= n)
        return BAD_ARGUMENT(e, "segment %d is out of range: the line has %d segment%s, 0 .. %d",
                            index, n, n == 1 ? "" : "s", n - 1);
    if (h->s->nstep == 0)
        return BAD_ARGUMENT(e, "no step converged%s",
                            h->solved ? "" : ": call mf_solver_solve first");
    int rc = mf_record_complete(h->s);
    if (rc != MF_OK) return mf_api_complete(e, rc, "mf_solver_segment");
    mf_segment_summary g[MF_MAX_SEGMENTS];
    mf_result_segments(h->s, g);
    const mf_segment_summary *x = &g[index];
    info->s0 = x->s0;
    info->s1 = x->s1;
    info->max_tension = x->max_tension;
    info->max_tension_s = x->max_tension_s;
    info->max_tension_step = x->max_tension_step;
    info->mbl = x->mbl;
    info->utilization = x->utilization;
    info->min_bend_radius = isfinite(x->min_bend_radius) ? x->min_bend_radius : HUGE_VAL;
    info->min_bend_radius_s = x->min_bend_radius_s;
    info->min_bend_radius_step = x->min_bend_radius_step;
    return MF_OK;
}
