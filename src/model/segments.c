/* Lines as built (README "Lines as built"): the rules of rod.segments and of a clump or buoy, the
 * current table of environment.current, and mf_model_derive, which turns the keys into the
 * properties the physics reads (given, from the line-type table, or defaults). */
#include "linetypes.h"
#include "schema.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- derived properties -----------------------------------------------------------------------
 */

/* The properties of segment g, given or from its line type (a type that cannot be looked up
 * leaves EA unknown: the rules report it with its place). */
static mf_segprops segment_props(const mf_model *m, const mf_segment *g, double s0)
{
    mf_line_type t = {0};
    int typed = g->type && g->has_nominal_diameter &&
                mf_line_type_lookup(g->type, g->nominal_diameter, g->grade, &t, NULL) == MF_OK;
    double rho = m->env.water_density, grav = m->env.gravity;
    mf_segprops p = {.s0 = s0, .s1 = s0 + g->length};
    p.EI = g->has_EI ? g->EI : typed ? t.EI : 0.0;
    p.EA = g->has_EA ? g->EA : typed ? t.EA : NAN;
    p.diameter = g->has_diameter ? g->diameter : typed ? t.diameter : 0.0;
    p.mass = g->has_mass ? g->mass : typed ? t.mass : NAN;
    p.buoyancy = rho * grav * PI * p.diameter * p.diameter / 4.0;
    if (g->has_weight)
        p.weight = g->weight;
    else if (!isnan(p.mass))
        p.weight = p.mass * grav - p.buoyancy;
    else
        p.weight = 0.0;
    p.cd_normal = g->has_cd_normal ? g->cd_normal : typed ? t.cd_normal : MF_DEFAULT_CD_NORMAL;
    p.cd_axial = g->has_cd_axial ? g->cd_axial : typed ? t.cd_axial : MF_DEFAULT_CD_AXIAL;
    p.mbl = g->has_mbl ? g->mbl : typed ? t.mbl : NAN;
    return p;
}

int mf_model_derive(mf_model *m, mf_error *err)
{
    if (m->rod.nseg > 0 && m->rod.segments) {
        double s = 0.0;
        int n = m->rod.nseg < MF_MAX_SEGMENTS ? m->rod.nseg : MF_MAX_SEGMENTS;
        for (int k = 0; k < n; k++) {
            mf_segment *g = &m->rod.segments[k];
            g->prop = segment_props(m, g, s);
            m->prop[k] = g->prop;
            s = g->prop.s1;
        }
        m->nprop = n;
        m->rod.length = s;
        if (!m->disc.nodes_given && !m->disc.positions && n > 1) {
            double shortest = m->prop[0].s1 - m->prop[0].s0;
            for (int k = 1; k < n; k++)
                shortest = fmin(shortest, m->prop[k].s1 - m->prop[k].s0);
            double want = ceil(MF_SEGMENT_DEFAULT_INTERVALS * s / shortest - 1e-9) + 1;
            m->disc.nodes = (int)fmin(fmax(want, 21.0), MF_SEGMENT_MAX_DEFAULT_NODES);
            m->disc.nodes_given = 1; /* once: a stage that pays out keeps the node count */
        }
    } else {
        mf_segprops p = {.s0 = 0.0,
                         .s1 = m->rod.length,
                         .EI = m->rod.EI,
                         .EA = m->rod.EA,
                         .weight = m->rod.weight,
                         .mass = NAN,
                         .cd_normal = MF_DEFAULT_CD_NORMAL,
                         .cd_axial = MF_DEFAULT_CD_AXIAL,
                         .mbl = NAN};
        m->prop[0] = p;
        m->nprop = 1;
    }
    m->prop[m->nprop - 1].s1 = m->rod.length;
    for (int i = 0; i < m->npoint; i++) {
        mf_point_load *q = &m->point[i];
        if (!q->has_mass && !q->has_volume) continue;
        q->force[0] = q->force[1] = 0.0;
        q->force[2] = (m->env.water_density * q->volume - q->mass) * m->env.gravity;
    }
    if (m->start.attach_kind == MF_ATTACH_HELD) m->start.attach_index = -1;
    if (m->end.attach_kind == MF_ATTACH_HELD) m->end.attach_index = -1;
    if (m->nline > 0) return mf_system_derive(m, err);
    /* once, at the length as read: the node count a stage that changes the length keeps */
    if (m->disc.nrefine > 0 && m->disc.refine_nodes == 0 && !m->disc.positions &&
        m->rod.length > 0 && m->disc.nodes >= 2) {
        int n = 0;
        double *s = mf_model_refined_nodes(m, mf_model_min_intervals(m), MF_MAX_NODES, &n);
        if (s) m->disc.refine_nodes = n;
        free(s);
    }
    return MF_OK;
}

int mf_model_segment_at(const mf_model *m, double s)
{
    int k = 0;
    while (k + 1 < m->nprop && !(s < m->prop[k].s1))
        k++;
    return k;
}

/* ---- rod: one segment or a list of them -------------------------------------------------------
 */

/* The one-segment keys are written as before when there are no segments. */
void mf_rule_rod_finish(const mf_schema *s, void *base, unsigned given)
{
    mf_model *m = (mf_model *)((char *)base - offsetof(mf_model, rod));
    int segmented = m->rod.nseg > 0;
    m->rod.has_EI = !segmented || mf_schema_given(s, given, "EI");
    m->rod.has_weight = !segmented || mf_schema_given(s, given, "weight");
}

int mf_rule_rod_check(const mf_checker *c, const char *path, const void *base)
{
    const mf_model *m = c->m;
    (void)path, (void)base;
    static const char *const one[] = {"length", "EI", "EA", "weight"};
    const int given[] = {m->rod.has_length, m->rod.has_EI, m->rod.has_EA, m->rod.has_weight};
    char key[32];
    if (m->rod.nseg > 0) {
        for (int i = 0; i < 4; i++)
            if (given[i]) {
                snprintf(key, sizeof key, "rod.%s", one[i]);
                return mf_broken(c, key,
                                 "%s and rod.segments are exclusive: each segment gives its own "
                                 "(a segmented line's length is the sum of its segments)",
                                 key);
            }
        return MF_OK;
    }
    if (!m->rod.has_length)
        return mf_broken(c, "rod", "missing required key 'length' in rod (or rod.segments)");
    if (!m->rod.has_EA)
        return mf_broken(c, "rod", "missing required key 'EA' in rod (or rod.segments)");
    return MF_OK;
}

int mf_rule_segment_check(const mf_checker *c, const char *path, const void *base)
{
    const mf_segment *g = base;
    char key[96];
    if (g->type && !g->has_nominal_diameter) {
        snprintf(key, sizeof key, "%s.type", path);
        return mf_broken(c, key, "%s = %s needs nominal_diameter (m): the table is in it", key,
                         g->type);
    }
    if (g->has_nominal_diameter && !g->type) {
        snprintf(key, sizeof key, "%s.nominal_diameter", path);
        return mf_broken(c, key, "%s needs a type (%s.type) to look up", key, path);
    }
    if (g->grade && !g->type) {
        snprintf(key, sizeof key, "%s.grade", path);
        return mf_broken(c, key, "%s needs a type (%s.type)", key, path);
    }
    if (g->type) {
        snprintf(key, sizeof key, "%s.type", path);
        /* The table is in metres, kilograms and newtons (docs/line-types.md, "Units: SI only"):
         * in a model of other units its numbers would be silently wrong. */
        if (c->m && c->m->units == MF_UNITS_CONSISTENT)
            return mf_broken(c, key,
                             "%s: the line-type table is in SI units (m, kg, N) and this model "
                             "says units: consistent: give mass, diameter, EA, MBL and the drag "
                             "coefficients explicitly",
                             key);
        mf_error e;
        mf_line_type t;
        memset(&e, 0, sizeof e);
        if (mf_line_type_lookup(g->type, g->nominal_diameter, g->grade, &t, &e) != MF_OK)
            return mf_broken(c, key, "%s: %s", key, e.message);
    }
    if (g->has_weight && g->has_mass) {
        snprintf(key, sizeof key, "%s.mass", path);
        return mf_broken(c, key,
                         "%s.weight and %s.mass conflict: give the submerged weight, or the mass "
                         "and diameter that make it",
                         path, path);
    }
    if (g->has_mass && !g->has_diameter && !g->type) {
        snprintf(key, sizeof key, "%s.mass", path);
        return mf_broken(c, key,
                         "%s needs %s.diameter, the volume-equivalent diameter that makes the "
                         "buoyancy (or give the submerged weight)",
                         key, path);
    }
    if (!g->has_EA && !g->type)
        return mf_broken(c, path, "missing required key 'EA' in %s (or a type)", path);
    return MF_OK;
}

/* A point load is a force, or a clump or buoy of mass and volume. */
int mf_rule_point_check(const mf_checker *c, const char *path, const void *base)
{
    const mf_point_load *q = base;
    char key[96];
    if (q->has_force && (q->has_mass || q->has_volume)) {
        snprintf(key, sizeof key, "%s.%s", path, q->has_mass ? "mass" : "volume");
        return mf_broken(c, key,
                         "%s.force and %s conflict: a point load is a force, or a clump or buoy "
                         "of mass and volume (force (rho V - m) g along z)",
                         path, key);
    }
    if (!q->has_force && !q->has_mass && !q->has_volume)
        return mf_broken(c, path, "%s needs force, or mass and volume (a clump or a buoy)", path);
    return MF_OK;
}

/* `mfrod check` shows what a segment's keys gave, as a comment (it is not read back). */
static int write_derived(FILE *out, const mf_key *k, const void *base, const char *pad,
                         int indent)
{
    const mf_segprops *p = &((const mf_segment *)base)->prop;
    (void)k, (void)pad;
    char mass[32] = "not given", mbl[32] = "not known";
    if (!isnan(p->mass)) snprintf(mass, sizeof mass, "%.6g", p->mass);
    if (!isnan(p->mbl)) snprintf(mbl, sizeof mbl, "%.6g", p->mbl);
    fprintf(out, "%*s# derived: submerged weight %.6g per length (mass %s, buoyancy %.6g), EA %.6g,\n",
            indent, "", p->weight, mass, p->buoyancy, p->EA);
    fprintf(out, "%*s#   EI %.6g, diameter %.6g, Cd_normal %.4g, Cd_axial %.4g, MBL %s\n", indent,
            "", p->EI, p->diameter, p->cd_normal, p->cd_axial, mbl);
    return 0;
}

static int read_derived(mf_reader *r, struct fy_node *v, const char *path, void *base,
                        mf_model *m)
{
    (void)base, (void)m;
    return mf_yaml_fail(r, v,
                        "%s is what `mfrod check` shows as a comment; give weight, mass, "
                        "diameter, EA, ... instead",
                        path);
}
const mf_key_hooks mf_hooks_segment_derived = {.read = read_derived, .write = write_derived};

/* ---- environment.current: one vector or a table over z ----------------------------------------
 */

static int read_current(mf_reader *r, struct fy_node *v, const char *path, void *base,
                        mf_model *m)
{
    mf_current *u = &m->env.current;
    char got[96], item[80];
    (void)base;
    if (fy_node_is_sequence(v)) return mf_yaml_vec3(r, v, path, u->uniform);
    if (!fy_node_is_mapping(v))
        return mf_yaml_fail(r, v,
                            "%s must be a velocity [x, y, z] or a table {z: [...], velocity: "
                            "[[x, y, z], ...]} (got %s)",
                            path, mf_yaml_describe(v, got, sizeof got));
    static const char *const keys[] = {"z", "velocity"};
    mf_yaml_field f[2];
    int rc = mf_yaml_fields(r, v, path, keys, 2, f);
    if (rc) return rc;
    for (int i = 0; i < 2; i++)
        if (!f[i].value) return mf_yaml_missing(r, v, &f[i], path, keys[i]);
    if ((rc = mf_yaml_need_list(r, f[0].value, "environment.current.z", "a list of numbers")) ||
        (rc = mf_yaml_need_list(r, f[1].value, "environment.current.velocity",
                                "a list of [x, y, z] rows")))
        return rc;
    int nz = fy_node_sequence_item_count(f[0].value);
    int nv = fy_node_sequence_item_count(f[1].value);
    if (nz < 2)
        return mf_yaml_fail(r, f[0].value, "environment.current.z must have at least 2 rows (got %d)",
                            nz);
    if (nv != nz)
        return mf_yaml_fail(r, f[1].value,
                            "environment.current.velocity has %d row%s but environment.current.z "
                            "has %d",
                            nv, nv == 1 ? "" : "s", nz);
    u->z = calloc((size_t)nz, sizeof *u->z);
    u->velocity = calloc((size_t)nz, sizeof *u->velocity);
    if (!u->z || !u->velocity) return mf_yaml_nomem(r);
    u->n = nz;
    void *iz = NULL, *iv = NULL;
    struct fy_node *z, *vel;
    for (int i = 0; i < nz && (z = fy_node_sequence_iterate(f[0].value, &iz)) &&
                    (vel = fy_node_sequence_iterate(f[1].value, &iv));
         i++) {
        snprintf(item, sizeof item, "environment.current.z.%d", i);
        if ((rc = mf_yaml_number(r, z, item, MF_FINITE, &u->z[i]))) return rc;
        snprintf(item, sizeof item, "environment.current.velocity.%d", i);
        if ((rc = mf_yaml_vec3(r, vel, item, u->velocity[i]))) return rc;
    }
    return MF_OK;
}

static int check_current(const mf_checker *c, const char *section, const char *path,
                         const void *base)
{
    const mf_current *u = &c->m->env.current;
    char item[80];
    int rc;
    (void)section, (void)base;
    if (u->n == 0) return mf_check_vector(c, path, u->uniform);
    if (u->n < 2 || !u->z || !u->velocity)
        return mf_broken(c, path, "%s.z must have at least 2 rows (got %d)", path, u->n);
    double dir = u->z[1] - u->z[0];
    for (int i = 0; i < u->n; i++) {
        snprintf(item, sizeof item, "%s.z.%d", path, i);
        if ((rc = mf_check_number(c, item, u->z[i], MF_RANGE_ANY))) return rc;
        if (i > 0 && !((u->z[i] - u->z[i - 1]) * dir > 0)) {
            char got[40], before[40];
            mf_format_number(got, sizeof got, u->z[i]);
            mf_format_number(before, sizeof before, u->z[i - 1]);
            return mf_broken(c, item,
                             "%s.z must be strictly monotonic in depth (%s after %s)", path, got,
                             before);
        }
        snprintf(item, sizeof item, "%s.velocity.%d", path, i);
        if ((rc = mf_check_vector(c, item, u->velocity[i]))) return rc;
    }
    return MF_OK;
}

static int write_current(FILE *out, const mf_key *k, const void *base, const char *pad,
                         int indent)
{
    const mf_current *u = mf_at_c(base, k->offset);
    fprintf(out, "%s%s:", pad, k->name);
    if (u->n == 0) {
        fputc(' ', out);
        mf_put_vector(out, u->uniform);
        fputc('\n', out);
        return 1;
    }
    fprintf(out, "\n%*sz: ", indent + 2, "");
    mf_put_numbers(out, u->z, u->n);
    fprintf(out, "\n%*svelocity: [", indent + 2, "");
    for (int i = 0; i < u->n; i++) {
        if (i) fputs(", ", out);
        mf_put_vector(out, u->velocity[i]);
    }
    fputs("]\n", out);
    return 1;
}

/* A stage moves a uniform current only. */
static int numeric_current(const mf_key *k, void *base, double **values)
{
    mf_current *u = mf_at(base, k->offset);
    if (u->n != 0) return 0;
    *values = u->uniform;
    return 3;
}

static void copy_current(const mf_key *k, void *to, const void *from, int *failed)
{
    mf_current *u = mf_at(to, k->offset);
    const mf_current *p = mf_at_c(from, k->offset);
    u->z = mf_copy_array(p->z, (size_t)p->n, sizeof *p->z, failed);
    u->velocity = mf_copy_array(p->velocity, (size_t)p->n, sizeof *p->velocity, failed);
}

static void free_current(const mf_key *k, void *base)
{
    mf_current *u = mf_at(base, k->offset);
    free(u->z);
    free(u->velocity);
}
const mf_key_hooks mf_hooks_current = {.read = read_current,
                                       .check = check_current,
                                       .write = write_current,
                                       .numeric = numeric_current,
                                       .copy = copy_current,
                                       .free = free_current};
