/* A system's stages (system_impl.h): the model in force at a stage's parameter, the points' and
 * bodies' held coordinates and applied forces read from it, and the keys of a line of the system
 * (lines.N.rod.length: a pay-out) handed to that line's own stepper, which remaps its nodes;
 * and a failed run's record and the return to the last converged step. */
#include "physics/loads.h"
#include "physics/seabed.h"
#include "solver/path.h"
#include "solver/system_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The applied forces, weights and held coordinates of the model in force. y->weight is the
 * model's alone, every component of it written again (an arc-length stage adds terms to it:
 * system_arc.c; left in the components read_model did not write, they built up over a stage's
 * linearizations, 1.2e5 N on the buoy paid out, issue 13). */
static void read_model(mf_system *y)
{
    const mf_model *m = y->m;
    memset(y->weight, 0, sizeof(double) * (size_t)y->nq);
    for (int i = 0; i < y->npt; i++) {
        const mf_sys_point *pt = &m->syspoint[i];
        double g = m->env.gravity, rho = m->env.water_density;
        for (int c = 0; c < 3; c++) {
            y->applied[3 * i + c] = pt->force[c];
            if (pt->fixed & (1u << c)) y->q[3 * i + c] = pt->position[c];
        }
        y->weight[3 * i + 2] = (rho * pt->volume - pt->mass) * g;
    }
    for (int b = 0; b < y->nbody; b++) {
        const mf_sys_body *bd = &m->body[b];
        int o = 3 * y->npt + 6 * b;
        for (int k = 0; k < 6; k++) {
            y->applied[o + k] = bd->force[k];
            if (bd->fixed & (1u << k)) y->q[o + k] = bd->position[k];
        }
    }
}

/* The line that a stage key "lines.N.rest" belongs to, and where `rest` starts; -1 for a key
 * of the points and bodies. */
static int line_of(const char *path, const char **rest)
{
    if (strncmp(path, "lines.", 6) != 0) return -1;
    char *end = NULL;
    long l = strtol(path + 6, &end, 10);
    if (end == path + 6 || *end != '.' || l < 0 || l > 1000000) return -1;
    *rest = end + 1;
    return (int)l;
}

void mf_system_stages_free(mf_system *y)
{
    if (!y->lstage) return;
    for (int l = 0; l < y->nline; l++) {
        mf_system_line_stage *ls = &y->lstage[l];
        for (int k = 0; k < ls->st.nset; k++)
            free(ls->st.set[k].path);
        free(ls->st.set);
        free(ls->v0);
    }
    free(y->lstage);
    y->lstage = NULL;
}

int mf_system_check_stages(const mf_model *m, mf_error *err)
{
    for (int k = 0; k < m->nstage; k++)
        for (int j = 0; j < m->stage[k].nset; j++) {
            const char *path = m->stage[k].set[j].path, *rest = NULL;
            int l = line_of(path, &rest);
            if (strncmp(path, "points.", 7) == 0 || strncmp(path, "bodies.", 7) == 0) continue;
            if (l < 0 || l >= m->nline)
                return mf_error_set(err, MF_EINPUT, "stages.%d.set: %s: not a key of a point, a "
                                    "body or a line of the system", k, path);
            int n = 0;
            if (!mf_model_numeric(&m->line[l], rest, &n) || n != m->stage[k].set[j].n)
                return mf_error_set(err, MF_EINPUT,
                                    "stages.%d.set: %s: line %d has no such key a stage moves",
                                    k, path, l);
        }
    return MF_OK;
}

int mf_system_begin_stage(mf_system *y, int g, mf_error *err)
{
    if (y->stage_start && y->stage_start != y->base && y->stage_start != y->m)
        mf_model_free(y->stage_start);
    y->stage_start = y->m;
    /* Each line's own keys of the stage, as a stage of that line: paths relative to it. */
    mf_system_stages_free(y);
    y->lstage = calloc((size_t)y->nline, sizeof *y->lstage);
    if (!y->lstage) return mf_error_set(err, MF_ENOMEM, "out of memory");
    const mf_stage *st = &y->base->stage[g - 1];
    for (int j = 0; j < st->nset; j++) {
        const char *rest = NULL;
        int l = line_of(st->set[j].path, &rest);
        if (l < 0) continue;
        mf_system_line_stage *ls = &y->lstage[l];
        mf_stage_set *set = realloc(ls->st.set, sizeof *set * (size_t)(ls->st.nset + 1));
        if (!set) return mf_error_set(err, MF_ENOMEM, "out of memory");
        ls->st.set = set;
        mf_stage_set *to = &set[ls->st.nset++];
        *to = st->set[j];
        to->path = strdup(rest);
        if (!to->path) return mf_error_set(err, MF_ENOMEM, "out of memory");
    }
    for (int l = 0; l < y->nline; l++) {
        mf_system_line_stage *ls = &y->lstage[l];
        if (ls->st.nset == 0) continue;
        ls->st.steps = st->steps;
        mf_solver *s = y->line[l];
        int total = 0;
        for (int k = 0; k < ls->st.nset; k++)
            total += ls->st.set[k].n;
        ls->v0 = malloc(sizeof(double) * (size_t)(total > 0 ? total : 1));
        if (!ls->v0) return mf_error_set(err, MF_ENOMEM, "out of memory");
        double *p = ls->v0;
        for (int k = 0; k < ls->st.nset; k++) {
            int cnt = 0;
            const double *x = mf_model_numeric(s->m, ls->st.set[k].path, &cnt);
            for (int i = 0; i < cnt && x; i++)
                *p++ = x[i];
        }
        memset(&ls->path, 0, sizeof ls->path);
        ls->path.stage = g;
        ls->path.st = &ls->st;
        ls->path.start_values = ls->v0;
        s->reusable = 0;
    }
    return MF_OK;
}

int mf_system_apply(mf_system *y, int stage, double tau, mf_error *err)
{
    if (stage == 0) {
        read_model(y);
        return MF_OK;
    }
    y->lin_valid = 0;
    const mf_stage *st = &y->base->stage[stage - 1];
    mf_model *next = mf_model_copy(y->stage_start);
    if (!next) return mf_error_set(err, MF_ENOMEM, "out of memory");
    for (int j = 0; j < st->nset; j++) {
        int n = 0, n0 = 0;
        double *x = mf_model_numeric(next, st->set[j].path, &n);
        const double *x0 = mf_model_numeric(y->stage_start, st->set[j].path, &n0);
        for (int i = 0; x && x0 && i < n && i < st->set[j].n; i++)
            x[i] = x0[i] + tau * (st->set[j].target[i] - x0[i]);
    }
    if (y->m != y->base && y->m != y->stage_start) mf_model_free(y->m);
    y->m = next;
    read_model(y);
    /* A line's own keys: its stepper puts them in force (a new node set over a new length), its
     * ends first where the system holds them now, so that a fresh start spans them. */
    for (int l = 0; y->lstage && l < y->nline; l++) {
        mf_system_line_stage *ls = &y->lstage[l];
        if (ls->st.nset == 0) continue;
        mf_solver *s = y->line[l];
        mf_system_end_position(y, l, 0, s->m->start.position);
        mf_system_end_position(y, l, 1, s->m->end.position);
        double lf = 1.0;
        int rc = mf_path_apply(s, &ls->path, tau, &lf, err);
        if (rc != MF_OK) return rc;
        y->pred_ok[l] = 0;
    }
    mf_system_hold_lines(y);
    return MF_OK;
}

/* ---- failure and restore (system_impl.h) ------------------------------------------------------ */

void mf_system_fail(mf_system *y, int stage, int step, double lf, const char *kind, const char *why)
{
    y->converged = 0;
    y->failure.stage = stage;
    y->failure.step = step;
    y->failure.load_factor = lf;
    y->failure.kind = kind;
    snprintf(y->failure.reason, sizeof y->failure.reason, "%.500s", why);
}

void mf_system_restore_step(mf_system *y)
{
    for (int l = 0; l < y->nline; l++) {
        mf_solver *s = y->line[l];
        memcpy(s->U, y->Ustep[l], sizeof(double) * (size_t)s->p.lay.ndof);
        y->pred_ok[l] = 0;
    }
    y->lin_valid = 0;
    memcpy(y->q, y->qstep, sizeof(double) * (size_t)y->nq);
    mf_system_hold_lines(y);
}

/* ---- a slack line's start on the seabed (system_impl.h) -------------------------------------- */

#define SOFT_STAGES 20 /* stages at most */
#define RATIO 10.0     /* the stiffness's change a stage */

/* Whether line l is longer than its way down to the seabed, along it and up again, from where
 * the system holds its ends now: its laid part then is in compression. */
static int slack_on_seabed(const mf_system *y, int l)
{
    const mf_model *lm = &y->base->line[l];
    if (!lm->seabed.present || !(lm->seabed.stiffness > 0.0)) return 0;
    double r[2][3];
    for (int e = 0; e < 2; e++)
        mf_system_end_position(y, l, e, r[e]);
    double way = fabs(r[0][2] - lm->seabed.z) + fabs(r[1][2] - lm->seabed.z) +
                 hypot(r[1][0] - r[0][0], r[1][1] - r[0][1]);
    return lm->rod.length > way;
}

/* Whether end e of line l is attached to a point or body with a free coordinate. */
static int end_is_free(const mf_system *y, int l, int e)
{
    const mf_end *end = e == 0 ? &y->base->line[l].start : &y->base->line[l].end;
    int base = end->attach_kind == MF_ATTACH_POINT  ? 3 * end->attach_index
               : end->attach_kind == MF_ATTACH_BODY ? 3 * y->npt + 6 * end->attach_index
                                                     : -1;
    int n = end->attach_kind == MF_ATTACH_POINT ? 3 : 6;
    for (int c = 0; base >= 0 && c < n; c++)
        if (y->free_[base + c]) return 1;
    return 0;
}

/* Line l started again where the system holds its ends, as a line's start is, on a seabed of
 * stiffness k (the seabed of its solver then k). */
static int soft_line_start(mf_system *y, int l, double k)
{
    mf_solver *s = y->line[l];
    double k0 = s->m->seabed.stiffness, r0[2][3];
    memcpy(r0[0], s->m->start.position, sizeof r0[0]);
    memcpy(r0[1], s->m->end.position, sizeof r0[1]);
    /* Its model where its ends are now (the step's sub-steps may have moved them). */
    mf_system_end_position(y, l, 0, s->m->start.position);
    mf_system_end_position(y, l, 1, s->m->end.position);
    mf_error err = {0};
    s->m->seabed.stiffness = k;
    mf_problem_seabed_stiffness(&s->p, k);
    int rc = mf_system_start_line(y, l, &err);
    s->m->seabed.stiffness = k0;
    memcpy(s->m->start.position, r0[0], sizeof r0[0]);
    memcpy(s->m->end.position, r0[1], sizeof r0[1]);
    mf_problem_seabed_stiffness(&s->p, k);
    y->pred_ok[l] = 0;
    return rc;
}

int mf_system_seabed_start(mf_system *y, double lf)
{
    int *soft = calloc((size_t)y->nline, sizeof(int)), any = 0;
    double *k_soft = calloc((size_t)y->nline, sizeof(double));
    if (!soft || !k_soft) {
        free(soft);
        free(k_soft);
        return MF_ENOMEM;
    }
    /* The soft seabed: its penetration under the line's weight as deep as the line is long
     * (nothing holds the laid part straight in compression, and the line can lift off). */
    for (int l = 0; l < y->nline; l++) {
        soft[l] = slack_on_seabed(y, l) && (end_is_free(y, l, 0) || end_is_free(y, l, 1));
        if (!soft[l]) continue;
        const mf_model *lm = &y->base->line[l];
        double w = fabs(mf_line_weight(lm));
        k_soft[l] = fmin(lm->seabed.stiffness, w > 0.0 ? w / lm->rod.length : 1e-5 *
                                                         lm->seabed.stiffness);
        any = 1;
    }
    int rc = any ? MF_OK : MF_ENOCONVERGE;
    for (int l = 0; rc == MF_OK && l < y->nline; l++)
        if (soft[l]) rc = soft_line_start(y, l, k_soft[l]);
    char why[400];
    const char *kind = "diverged";
    /* From the soft seabed up to the model's, a factor RATIO a stage: each stage balanced. */
    for (int stage = 0; rc == MF_OK; stage++) {
        int top = 1;
        for (int l = 0; l < y->nline; l++) {
            if (!soft[l]) continue;
            double k0 = y->base->line[l].seabed.stiffness;
            double k = fmin(k_soft[l] * pow(RATIO, stage), k0);
            top = top && k >= k0;
            mf_problem_seabed_stiffness(&y->line[l]->p, k);
            y->pred_ok[l] = 0;
        }
        y->lin_valid = 0;
        int it = 0, line_it = 0;
        double resid = 0.0;
        rc = mf_system_newton(y, lf, &it, &line_it, &resid, why, sizeof why, &kind);
        y->total_iterations += it;
        if (rc != MF_OK || top) break;
        if (stage >= SOFT_STAGES) rc = MF_ENOCONVERGE;
    }
    /* The model's seabed in any case; on failure the state the start was in. */
    for (int l = 0; l < y->nline; l++)
        if (soft[l]) mf_problem_seabed_stiffness(&y->line[l]->p, y->base->line[l].seabed.stiffness);
    if (rc != MF_OK) mf_system_restore_step(y);
    y->lin_valid = 0;
    free(soft);
    free(k_soft);
    return rc;
}
