/* Systems (README "Systems"): the tables of a system's points, bodies and lines, the attachment of
 * a line end to a point or a body, the rules of a system, and what mf_model_derive fills in each
 * line (the system's environment and analysis, the position of an attached end). */
#define MF_SCHEMA_TABLES
#include "schema.h"
#include "yaml.h"

#include <stdlib.h>
#include <string.h>

#define XYZ (MF_FIX_X | MF_FIX_Y | MF_FIX_Z)

/* ---- a body's six numbers: position (x, y, z, roll, pitch, yaw) and force (and moment) --------
 */

static int check_six(const mf_checker *c, const char *path, const double *v)
{
    char item[192];
    for (int i = 0; i < 6; i++) {
        snprintf(item, sizeof item, "%s.%d", path, i);
        int rc = mf_check_number(c, item, v[i], MF_RANGE_ANY);
        if (rc) return rc;
    }
    return MF_OK;
}

static int write_six(FILE *out, const mf_key *k, const void *base, const char *pad, int indent)
{
    (void)indent;
    fprintf(out, "%s%s: ", pad, k->name);
    mf_put_numbers(out, mf_at_c(base, k->offset), 6);
    fputc('\n', out);
    return 1;
}

static int numeric_six(const mf_key *k, void *base, double **values)
{
    *values = mf_at(base, k->offset);
    return 6;
}

static int read_pose(mf_reader *r, struct fy_node *v, const char *path, void *base, mf_model *m)
{
    (void)m;
    return mf_yaml_numbers(r, v, path, 6, ((mf_sys_body *)base)->position);
}
static int check_pose(const mf_checker *c, const char *section, const char *path, const void *base)
{
    (void)section;
    return check_six(c, path, ((const mf_sys_body *)base)->position);
}
static const mf_key_hooks pose_hooks = {
    .read = read_pose, .check = check_pose, .write = write_six, .numeric = numeric_six};

static int read_wrench(mf_reader *r, struct fy_node *v, const char *path, void *base, mf_model *m)
{
    (void)m;
    return mf_yaml_numbers(r, v, path, 6, ((mf_sys_body *)base)->force);
}
static int check_wrench(const mf_checker *c, const char *section, const char *path,
                        const void *base)
{
    (void)section;
    return check_six(c, path, ((const mf_sys_body *)base)->force);
}
static const mf_key_hooks wrench_hooks = {
    .read = read_wrench, .check = check_wrench, .write = write_six, .numeric = numeric_six};

/* ---- a body's held degrees of freedom: a list of names ----------------------------------------
 */

static const char *const dof_names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

static int read_dofs(mf_reader *r, struct fy_node *v, const char *path, void *base, mf_model *m)
{
    unsigned *fixed = &((mf_sys_body *)base)->fixed;
    char got[96], item[192];
    (void)m;
    *fixed = 0;
    if (fy_node_is_scalar(v)) {
        size_t len;
        const char *s = mf_yaml_text(v, &len);
        if (len == 4 && memcmp(s, "none", 4) == 0) return MF_OK;
    }
    int rc = mf_yaml_need_list(r, v, path, "a list of x, y, z, roll, pitch, yaw (or none)");
    if (rc) return rc;
    void *it = NULL;
    struct fy_node *n;
    for (int i = 0; (n = fy_node_sequence_iterate(v, &it)); i++) {
        struct fy_node *name;
        snprintf(item, sizeof item, "%s.%d", path, i);
        if ((rc = mf_yaml_value(r, n, &name))) return rc;
        size_t len = 0;
        const char *s = name && fy_node_is_scalar(name) ? mf_yaml_text(name, &len) : NULL;
        int dof = -1;
        for (int d = 0; s && d < 6 && dof < 0; d++)
            if (strlen(dof_names[d]) == len && memcmp(s, dof_names[d], len) == 0) dof = d;
        if (dof < 0)
            return mf_yaml_fail(r, name ? name : n,
                                "%s must be one of x, y, z, roll, pitch, yaw (got %s)", item,
                                mf_yaml_describe(name, got, sizeof got));
        if (*fixed & (1u << dof))
            return mf_yaml_fail(r, name, "%s names %s twice", path, dof_names[dof]);
        *fixed |= 1u << dof;
    }
    return MF_OK;
}

static int check_dofs(const mf_checker *c, const char *section, const char *path, const void *base)
{
    unsigned fixed = ((const mf_sys_body *)base)->fixed;
    (void)section;
    if (fixed & ~(unsigned)MF_DOF_ALL)
        return mf_broken(c, path, "%s holds an unknown degree of freedom (bits %#x)", path, fixed);
    return MF_OK;
}

static int write_dofs(FILE *out, const mf_key *k, const void *base, const char *pad, int indent)
{
    unsigned fixed = ((const mf_sys_body *)base)->fixed;
    (void)indent;
    fprintf(out, "%s%s: [", pad, k->name);
    for (int d = 0, n = 0; d < 6; d++)
        if (fixed & (1u << d)) fprintf(out, "%s%s", n++ ? ", " : "", dof_names[d]);
    fputs("]\n", out);
    return 1;
}
static const mf_key_hooks dofs_hooks = {
    .read = read_dofs, .check = check_dofs, .write = write_dofs};

/* ---- a body's 6x6 stiffness: six rows of six numbers ------------------------------------------
 */

static int read_stiffness(mf_reader *r, struct fy_node *v, const char *path, void *base,
                          mf_model *m)
{
    mf_sys_body *b = base;
    char got[96], item[192];
    (void)m;
    if (!fy_node_is_sequence(v) || fy_node_sequence_item_count(v) != 6)
        return mf_yaml_fail(r, v, "%s must be a list of 6 rows of 6 numbers (got %s)", path,
                            mf_yaml_describe(v, got, sizeof got));
    void *it = NULL;
    struct fy_node *row;
    for (int i = 0; i < 6 && (row = fy_node_sequence_iterate(v, &it)); i++) {
        snprintf(item, sizeof item, "%s.%d", path, i);
        int rc = mf_yaml_numbers(r, row, item, 6, b->stiffness[i]);
        if (rc) return rc;
    }
    return MF_OK;
}

static int check_stiffness(const mf_checker *c, const char *section, const char *path,
                           const void *base)
{
    const mf_sys_body *b = base;
    char row[160];
    (void)section;
    for (int i = 0; i < 6; i++) {
        snprintf(row, sizeof row, "%s.%d", path, i);
        int rc = check_six(c, row, b->stiffness[i]);
        if (rc) return rc;
    }
    return MF_OK;
}

static int write_stiffness(FILE *out, const mf_key *k, const void *base, const char *pad,
                           int indent)
{
    const mf_sys_body *b = base;
    fprintf(out, "%s%s:\n", pad, k->name);
    for (int i = 0; i < 6; i++) {
        fprintf(out, "%*s- ", indent + 2, "");
        mf_put_numbers(out, b->stiffness[i], 6);
        fputc('\n', out);
    }
    return 1;
}
static const mf_key_hooks stiffness_hooks = {
    .read = read_stiffness, .check = check_stiffness, .write = write_stiffness};

/* ---- the tables -------------------------------------------------------------------------------
 */

static const mf_key syspoint_keys[] = {
    KEY("position", VECTOR3, AT(mf_sys_point, position), .flags = MF_KEY_REQUIRED | MF_KEY_STAGE),
    KEY("fixed", FIXED, AT(mf_sys_point, fixed), .def = 0),
    KEY("mass", NUMBER, AT(mf_sys_point, mass), .present = FLAG(mf_sys_point, has_mass),
        .range = MF_RANGE_NONNEGATIVE),
    KEY("volume", NUMBER, AT(mf_sys_point, volume), .present = FLAG(mf_sys_point, has_volume),
        .range = MF_RANGE_NONNEGATIVE),
    KEY("force", VECTOR3, AT(mf_sys_point, force), .flags = MF_KEY_STAGE),
};
const mf_schema mf_points_schema =
    SCHEMA("{position, fixed, mass, volume, force}", syspoint_keys, .size = sizeof(mf_sys_point),
           .loc = FLAG(mf_sys_point, loc), .name_offset = FLAG(mf_sys_point, name));

static const mf_key body_keys[] = {
    KEY("position", CUSTOM, AT(mf_sys_body, position), .flags = MF_KEY_STAGE, .hooks = &pose_hooks),
    KEY("fixed", CUSTOM, AT(mf_sys_body, fixed), .hooks = &dofs_hooks),
    KEY("force", CUSTOM, AT(mf_sys_body, force), .flags = MF_KEY_STAGE, .hooks = &wrench_hooks),
    KEY("stiffness", CUSTOM, AT(mf_sys_body, stiffness),
        .present = FLAG(mf_sys_body, has_stiffness), .hooks = &stiffness_hooks),
};
const mf_schema mf_bodies_schema =
    SCHEMA("{position, fixed, force, stiffness}", body_keys, .size = sizeof(mf_sys_body),
           .loc = FLAG(mf_sys_body, loc), .name_offset = FLAG(mf_sys_body, name));

/* A line starts as a whole one-line model with every default: what it does not give is the
 * one-line model's default, or the system's (mf_system_derive). */
static void line_prepare(void *base)
{
    mf_model_defaults(base);
}

/* A line's keys are a one-line model's, in the same sub-tables (schema.c). */
static const mf_key line_keys[] = {
    KEY("name", STRING, AT(mf_model, name), .flags = MF_KEY_REQUIRED),
    KEY("rod", SECTION, AT(mf_model, rod), .flags = MF_KEY_REQUIRED, .sub = &mf_rod_schema),
    KEY("ends", SECTION, 0, .sub = &mf_ends_schema),
    KEY("point_loads", LIST, AT(mf_model, point), .count = AT(mf_model, npoint),
        .flags = MF_KEY_OMIT_EMPTY, .what = "{s, force} or {s, mass, volume}",
        .sub = &mf_point_schema),
    KEY("attachments", LIST, AT(mf_model, attach), .count = AT(mf_model, nattach),
        .flags = MF_KEY_OMIT_EMPTY, .max_items = MF_MAX_ATTACHMENTS, .what = "{s, position, fixed}",
        .sub = &mf_attach_schema),
    KEY("seabed", SECTION, AT(mf_model, seabed), .present = FLAG(mf_model, line_seabed),
        .sub = &mf_seabed_schema),
    KEY("discretization", SECTION, AT(mf_model, disc), .present = FLAG(mf_model, line_disc),
        .sub = &mf_disc_schema),
};
const mf_schema mf_lines_schema =
    SCHEMA("{name, rod, ends, ...}", line_keys, .size = sizeof(mf_model), .prepare = line_prepare,
           .items_are_models = 1);

/* ---- a line end attached to a point or a body -------------------------------------------------
 */

static int attached(const mf_end *e)
{
    return e->point || e->body;
}

/* An attached end's position is where it is attached, not a key of the file. */
static int write_end_position(FILE *out, const mf_key *k, const void *base, const char *pad,
                              int indent)
{
    const mf_end *e = base;
    (void)indent;
    if (attached(e)) return 0;
    fprintf(out, "%s%s: ", pad, k->name);
    mf_put_vector(out, e->position);
    fputc('\n', out);
    return 1;
}
/* ... and not a key that a stage moves (the point or the body moves it). */
static int numeric_end_position(const mf_key *k, void *base, double **values)
{
    mf_end *e = base;
    (void)k;
    *values = e->position;
    return attached(e) ? 0 : 3;
}
const mf_key_hooks mf_hooks_end_position = {.write = write_end_position,
                                            .numeric = numeric_end_position};

/* point or body: only in a line of a system, and alone of point, body, position and fixed. */
static int read_attachment(mf_reader *r, struct fy_node *v, const char *path, char **name,
                           const char *mine, const char *other)
{
    char section[160];
    snprintf(section, sizeof section, "%s", path);
    char *dot = strrchr(section, '.');
    if (dot) *dot = 0;
    if (strncmp(path, "lines.", 6) != 0)
        return mf_yaml_fail(r, v,
                            "%s: only an end of a line of a system (lines.N.ends) is attached to "
                            "a point or a body; a one-line model holds its end with position",
                            path);
    struct fy_node *end = mf_yaml_find_path(r, section);
    if (end && fy_node_is_alias(end)) end = fy_node_resolve_alias(end);
    const char *refused[] = {"position", other, "fixed"};
    for (int i = 0; i < 3 && end && fy_node_is_mapping(end); i++) {
        struct fy_node_pair *pair = mf_yaml_find_pair(end, refused[i], strlen(refused[i]));
        if (!pair) continue;
        if (i < 2)
            return mf_yaml_fail(r, fy_node_pair_key(pair),
                                "%s: give one of point, body or position (got %s and %s)", section,
                                mine, refused[i]);
        return mf_yaml_fail(r, fy_node_pair_key(pair),
                            "%s.fixed: an end on a %s is held where it is attached (in x, y "
                            "and z); it takes no fixed",
                            section, mine);
    }
    return mf_yaml_string(r, v, path, name);
}

static int read_end_point(mf_reader *r, struct fy_node *v, const char *path, void *base,
                          mf_model *m)
{
    (void)m;
    return read_attachment(r, v, path, &((mf_end *)base)->point, "point", "body");
}
const mf_key_hooks mf_hooks_end_point = {.read = read_end_point};

static int read_end_body(mf_reader *r, struct fy_node *v, const char *path, void *base, mf_model *m)
{
    (void)m;
    return read_attachment(r, v, path, &((mf_end *)base)->body, "body", "point");
}
const mf_key_hooks mf_hooks_end_body = {.read = read_end_body};

int mf_rule_end_check(const mf_checker *c, const char *path, const void *base)
{
    const mf_end *e = base;
    char key[192];
    if (e->has_offset && !e->body) {
        snprintf(key, sizeof key, "%s.offset", path);
        return mf_broken(c, key, "%s is in the axes of a body: the end needs a body", key);
    }
    if (!attached(e)) return MF_OK;
    snprintf(key, sizeof key, "%s.%s", path, e->point ? "point" : "body");
    if (e->attach_kind == MF_ATTACH_HELD)
        return mf_broken(c, key,
                         "%s: only an end of a line of a system (lines.N.ends) is attached to a "
                         "point or a body",
                         key);
    /* A clamp is to a body (its tangent in the body's axes, turning with it); a point has no
     * rotation to clamp a tangent to. */
    if (e->has_tangent && e->attach_kind == MF_ATTACH_POINT) {
        snprintf(key, sizeof key, "%s.tangent", path);
        return mf_broken(c, key,
                         "%s: not available: a line end on a point is pinned (a point has no "
                         "rotation to clamp its tangent to; a body's end takes a tangent, in the "
                         "body's axes)",
                         key);
    }
    return MF_OK;
}

/* ---- names ------------------------------------------------------------------------------------
 */

static int point_named(const mf_model *m, const char *name)
{
    for (int i = 0; name && i < m->nsyspoint && m->syspoint; i++)
        if (m->syspoint[i].name && strcmp(m->syspoint[i].name, name) == 0) return i;
    return -1;
}

static int body_named(const mf_model *m, const char *name)
{
    for (int i = 0; name && i < m->nbody && m->body; i++)
        if (m->body[i].name && strcmp(m->body[i].name, name) == 0) return i;
    return -1;
}

/* Whether an end of some line names the point (or the body) `name`. */
static int line_attached_to(const mf_model *m, const char *name, int body)
{
    for (int i = 0; i < m->nline && m->line; i++) {
        const mf_end *ends[2] = {&m->line[i].start, &m->line[i].end};
        for (int k = 0; k < 2; k++) {
            const char *at = body ? ends[k]->body : ends[k]->point;
            if (at && name && strcmp(at, name) == 0) return 1;
        }
    }
    return 0;
}

/* ---- the rules of a system --------------------------------------------------------------------
 */

/* A line is checked as the one-line model it is, its paths within lines.N. */
typedef struct {
    const mf_checker *outer;
    char prefix[32];
} line_place;

static void locate_in_line(void *ctx, const char *path, mf_error *err)
{
    const line_place *lp = ctx;
    char full[200], message[sizeof err->message + sizeof lp->prefix + 2];
    size_t n = strlen(path);
    snprintf(full, sizeof full, "%s%s%s", lp->prefix, n ? "." : "", path);
    if (n && strncmp(err->message, path, n) == 0)
        snprintf(message, sizeof message, "%s.%s", lp->prefix, err->message);
    else
        snprintf(message, sizeof message, "%s: %s", lp->prefix, err->message);
    size_t len = strlen(message);
    if (len >= sizeof err->message) len = sizeof err->message - 1;
    memcpy(err->message, message, len);
    err->message[len] = 0;
    if (lp->outer->locate) lp->outer->locate(lp->outer->ctx, full, err);
}

static int check_line_end(const mf_checker *c, const mf_model *m, const mf_end *e, const char *path)
{
    char key[192];
    if (e->point && point_named(m, e->point) < 0) {
        snprintf(key, sizeof key, "%s.point", path);
        return mf_broken(c, key, "%s: no point named '%s'", key, e->point);
    }
    if (e->body && body_named(m, e->body) < 0) {
        snprintf(key, sizeof key, "%s.body", path);
        return mf_broken(c, key, "%s: no body named '%s'", key, e->body);
    }
    if (!attached(e) && !e->has_position)
        return mf_broken(c, path,
                         "%s: a line of a system is held at each end: give point, body or "
                         "position",
                         path);
    return MF_OK;
}

static int check_line(const mf_checker *c, const mf_model *m, int i)
{
    const mf_model *line = &m->line[i];
    char path[64];
    int rc;
    snprintf(path, sizeof path, "lines.%d.name", i);
    if (!line->name) return mf_broken(c, path, "%s: a line of a system needs a name", path);
    for (int j = 0; j < i; j++)
        if (m->line[j].name && strcmp(m->line[j].name, line->name) == 0)
            return mf_broken(c, path, "%s: duplicate line name '%s' (also lines.%d)", path,
                             line->name, j);
    snprintf(path, sizeof path, "lines.%d.ends.start", i);
    if ((rc = check_line_end(c, m, &line->start, path))) return rc;
    snprintf(path, sizeof path, "lines.%d.ends.end", i);
    if ((rc = check_line_end(c, m, &line->end, path))) return rc;
    line_place lp = {c, ""};
    snprintf(lp.prefix, sizeof lp.prefix, "lines.%d", i);
    mf_checker in = {c->err, locate_in_line, &lp, c->source, line, 0};
    return mf_schema_check(&in, &mf_model_schema, "", line);
}

/* The check of `lines`, before rod's: a model is one line or a system, and a system's lines. */
static int check_lines(const mf_checker *c, const char *section, const char *path, const void *base)
{
    const mf_model *m = base;
    int read = (m->given & MF_GIVEN_READ) != 0;
    (void)section, (void)path;
#define GIVEN(key) (read && mf_schema_given(&mf_model_schema, m->given, key))
    if (!m->system) {
        if (read && !GIVEN("rod"))
            return mf_broken(c, "",
                             "missing required key 'rod' at the top level (or lines: a "
                             "system)");
        if (m->nsyspoint > 0)
            return mf_broken(c, "points",
                             "points: only a system (a model with lines) has points; a one-line "
                             "model holds its ends with ends.start and ends.end");
        if (m->nbody > 0)
            return mf_broken(c, "bodies", "bodies: only a system (a model with lines) has bodies");
        return MF_OK;
    }
    if (GIVEN("rod"))
        return mf_broken(c, "rod",
                         "rod: a model has either rod (one line) or lines (a system), not both");
    static const char *const own[] = {"ends", "point_loads", "attachments"};
    const int count[] = {0, m->npoint, m->nattach};
    for (int k = 0; k < 3; k++)
        if (GIVEN(own[k]) || count[k] > 0)
            return mf_broken(c, own[k], "%s: a system gives each line its own (lines.N.%s)", own[k],
                             own[k]);
#undef GIVEN
    if (m->nline <= 0 || !m->line)
        return mf_broken(c, "lines", "lines: a system needs at least one line");
    for (int i = 0; i < m->nline; i++) {
        int rc = check_line(c, m, i);
        if (rc) return rc;
    }
    return MF_OK;
}

/* After every key: what holds each free point and body. */
int mf_rule_system_check(const mf_checker *c, const char *path, const void *base)
{
    const mf_model *m = base;
    char key[160];
    for (int i = 0; m->system && i < m->nsyspoint && m->syspoint; i++) {
        const mf_sys_point *p = &m->syspoint[i];
        if ((p->fixed & XYZ) == XYZ || line_attached_to(m, p->name, 0)) continue;
        snprintf(key, sizeof key, "points.%s", p->name ? p->name : "");
        return mf_broken(c, key, "%s: a free point that no line is attached to has no equilibrium",
                         key);
    }
    for (int i = 0; m->system && i < m->nbody && m->body; i++) {
        const mf_sys_body *b = &m->body[i];
        if (b->fixed || b->has_stiffness || line_attached_to(m, b->name, 1)) continue;
        snprintf(key, sizeof key, "bodies.%s", b->name ? b->name : "");
        return mf_broken(c, key,
                         "%s: a body with no held degree of freedom, no stiffness and no line "
                         "attached has nothing that holds it",
                         key);
    }
    return mf_rule_model_check(c, path, base);
}

void mf_rule_top_finish(const mf_schema *s, void *base, unsigned given)
{
    mf_model *m = base;
    m->given = given | MF_GIVEN_READ;
    m->system = mf_schema_given(s, given, "lines");
}

/* ---- the lines' life: each a whole model, copied and freed whole -------------------------------
 */

static void copy_lines(const mf_key *k, void *to, const void *from, int *failed)
{
    mf_model *t = to;
    const mf_model *f = from;
    (void)k;
    t->line =
        mf_copy_array(f->line, (size_t)(f->nline > 0 ? f->nline : 0), sizeof *f->line, failed);
    t->nline = t->line ? f->nline : 0;
    for (int i = 0; i < t->nline; i++) {
        t->line[i].source = mf_copy_string(f->line[i].source, failed);
        t->line[i].name = mf_copy_string(f->line[i].name, failed);
        mf_schema_copy(&mf_model_schema, &t->line[i], &f->line[i], failed);
    }
}

static void free_lines(const mf_key *k, void *base)
{
    mf_model *m = base;
    (void)k;
    for (int i = 0; i < m->nline && m->line; i++) {
        free(m->line[i].source);
        free(m->line[i].name);
        mf_schema_free(&mf_model_schema, &m->line[i]);
    }
    free(m->line);
}
const mf_key_hooks mf_hooks_lines = {.check = check_lines, .copy = copy_lines, .free = free_lines};

/* ---- mf_model_derive of a system --------------------------------------------------------------
 */

/* An attached end is held in x, y and z where it is attached: at its point, or at the body's pose
 * applied to the offset (model/bodies.c). A name that resolves to nothing leaves it held (the
 * rules report it). */
static void resolve_end(const mf_model *m, mf_end *e)
{
    int p = point_named(m, e->point), b = body_named(m, e->body);
    e->attach_kind = MF_ATTACH_HELD;
    e->attach_index = -1;
    if (e->point && p >= 0 && m->syspoint) {
        e->attach_kind = MF_ATTACH_POINT;
        e->attach_index = p;
        memcpy(e->position, m->syspoint[p].position, sizeof e->position);
    } else if (e->body && !e->point && b >= 0 && m->body) {
        e->attach_kind = MF_ATTACH_BODY;
        e->attach_index = b;
        mf_body_point(m->body[b].position, e->offset, e->position);
    } else {
        return;
    }
    e->has_position = 1;
    e->fixed = XYZ;
}

int mf_system_derive(mf_model *m, mf_error *err)
{
    int failed = 0, rc = MF_OK;
    double rho = m->env.water_density, g = m->env.gravity;
    m->system = 1;
    for (int i = 0; i < m->nsyspoint && m->syspoint; i++) {
        mf_sys_point *p = &m->syspoint[i];
        memcpy(p->weight_force, p->force, sizeof p->force);
        p->weight_force[2] += (rho * p->volume - p->mass) * g;
    }
    for (int i = 0; i < m->nline && m->line; i++) {
        mf_model *line = &m->line[i];
        if (m->source && (!line->source || strcmp(line->source, m->source) != 0)) {
            free(line->source);
            line->source = mf_copy_string(m->source, &failed);
        }
        mf_schema_free(&mf_environment_schema, &line->env);
        line->env = m->env;
        mf_schema_copy(&mf_environment_schema, &line->env, &m->env, &failed);
        line->analysis = m->analysis;
        line->units = m->units;
        line->force_3d = 1;
        if (!line->line_seabed) line->seabed = m->seabed;
        if (!line->line_disc) {
            mf_schema_free(&mf_disc_schema, &line->disc);
            line->disc = m->disc;
            mf_schema_copy(&mf_disc_schema, &line->disc, &m->disc, &failed);
        }
        resolve_end(m, &line->start);
        resolve_end(m, &line->end);
        int line_rc = mf_model_derive(line, err);
        if (rc == MF_OK) rc = line_rc;
    }
    if (failed && err)
        return mf_error_at(err, MF_ENOMEM, m->source ? m->source : "model", 0, 0,
                           "out of memory copying the system into its lines");
    return failed ? MF_ENOMEM : rc;
}
