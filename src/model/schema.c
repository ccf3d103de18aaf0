/* The model file's one key table (schema.h) and the walks it drives: defaults, reading the YAML
 * document, the rules of each key's kind, dotted paths (mf_model_numeric, --set) and the writer of
 * `mfrod check`. Rules that span keys are the hooks of rules.c. */
#define MF_SCHEMA_TABLES
#include "schema.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define ROD(field) (offsetof(mf_model, rod.field) - offsetof(mf_model, rod))

/* ---- the table --------------------------------------------------------------------------------
 */

static const char *const law_names[] = {"hooke", "garrett"};
static const char *const method_names[] = {"lrpim", "fem", "rpim"};
static const char *const rbf_names[] = {"mq", "gaussian", "tps", "log"};
static const char *const test_names[] = {"hermite", "quartic"};
static const char *const initial_names[] = {"auto", "straight", "catenary"};
static const char *const control_names[] = {"load", "arc_length", "auto"};
static const char *const bool_names[] = {"false", "true"};
static const char *const vtk_names[] = {"binary", "ascii"};       /* MF_VTK_* */
static const char *const units_names[] = {"SI", "consistent"}; /* MF_UNITS_* */

#define SEG(field) AT(mf_segment, field)
#define HAS(field) FLAG(mf_segment, has_##field)
/* One segment of rod.segments: a property not given comes from its line type, else a default
 * (segments.c: mf_model_derive). */
static const mf_key segment_keys[] = {
    KEY("length", NUMBER, SEG(length), .flags = MF_KEY_REQUIRED | MF_KEY_STAGE,
        .range = MF_RANGE_POSITIVE),
    KEY("type", STRING, SEG(type), .flags = 0),
    KEY("nominal_diameter", NUMBER, SEG(nominal_diameter), .present = HAS(nominal_diameter),
        .range = MF_RANGE_POSITIVE),
    KEY("grade", STRING, SEG(grade), .flags = 0),
    KEY("EI", NUMBER, SEG(EI), .present = HAS(EI), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE),
    KEY("EA", NUMBER, SEG(EA), .present = HAS(EA), .flags = MF_KEY_INF | MF_KEY_STAGE,
        .range = MF_RANGE_POSITIVE),
    KEY("weight", NUMBER, SEG(weight), .present = HAS(weight), .flags = MF_KEY_STAGE),
    KEY("mass", NUMBER, SEG(mass), .present = HAS(mass), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE),
    KEY("diameter", NUMBER, SEG(diameter), .present = HAS(diameter), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_POSITIVE),
    KEY("Cd_normal", NUMBER, SEG(cd_normal), .present = HAS(cd_normal), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE),
    KEY("Cd_axial", NUMBER, SEG(cd_axial), .present = HAS(cd_axial), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE),
    KEY("MBL", NUMBER, SEG(mbl), .present = HAS(mbl), .range = MF_RANGE_POSITIVE),
    KEY("derived", CUSTOM, 0, .write_pass = 1, .hooks = &mf_hooks_segment_derived),
};
static const mf_schema segment_schema =
    SCHEMA("{length, EA, weight, ...}", segment_keys, .size = sizeof(mf_segment),
           .loc = FLAG(mf_segment, loc), .check = mf_rule_segment_check);

/* Either the one-segment keys (length, EI, EA, weight) or rod.segments (segments.c). */
static const mf_key rod_keys[] = {
    KEY("length", NUMBER, ROD(length), .present = ROD(has_length) + 1, .flags = MF_KEY_STAGE,
        .range = MF_RANGE_POSITIVE),
    KEY("EI", NUMBER, ROD(EI), .present = ROD(has_EI) + 1, .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE, .def = 0.0),
    KEY("EA", NUMBER, ROD(EA), .present = ROD(has_EA) + 1, .flags = MF_KEY_INF | MF_KEY_STAGE,
        .range = MF_RANGE_POSITIVE),
    KEY("stretch_law", ENUM, ROD(law), .names = law_names, .nnames = COUNT(law_names),
        .def = MF_LAW_HOOKE),
    KEY("weight", NUMBER, ROD(weight), .present = ROD(has_weight) + 1, .flags = MF_KEY_STAGE),
    KEY("load", CUSTOM, ROD(load), .flags = MF_KEY_STAGE, .hooks = &mf_hooks_load),
    KEY("segments", LIST, ROD(segments), .count = ROD(nseg), .flags = MF_KEY_OMIT_EMPTY,
        .max_items = MF_MAX_SEGMENTS, .what = "{length, EA, weight, ...}", .sub = &segment_schema),
};
const mf_schema mf_rod_schema = SCHEMA("of length, EA, ...", rod_keys, .loc = ROD(loc) + 1,
                                       .finish = mf_rule_rod_finish, .check = mf_rule_rod_check);

static const mf_key end_keys[] = {
    KEY("position", VECTOR3, AT(mf_end, position), .present = FLAG(mf_end, has_position),
        .flags = MF_KEY_STAGE, .hooks = &mf_hooks_end_position),
    KEY("fixed", FIXED, AT(mf_end, fixed), .hooks = &mf_hooks_end_fixed),
    KEY("tangent", DIRECTION, AT(mf_end, tangent), .present = FLAG(mf_end, has_tangent),
        .flags = MF_KEY_STAGE),
    KEY("force", VECTOR3, AT(mf_end, force), .flags = MF_KEY_STAGE, .hooks = &mf_hooks_end_force),
    /* a line of a system: attached to a point, or to a body at offset in its axes (systems.c) */
    KEY("point", STRING, AT(mf_end, point), .hooks = &mf_hooks_end_point),
    KEY("body", STRING, AT(mf_end, body), .hooks = &mf_hooks_end_body),
    KEY("offset", VECTOR3, AT(mf_end, offset), .present = FLAG(mf_end, has_offset)),
};
static const mf_schema end_schema =
    SCHEMA("of position, fixed, tangent, force", end_keys, .loc = FLAG(mf_end, loc),
           .finish = mf_rule_end_finish, .check = mf_rule_end_check);

static const mf_key ends_keys[] = {
    KEY("start", SECTION, AT(mf_model, start), .sub = &end_schema),
    KEY("end", SECTION, AT(mf_model, end), .sub = &end_schema),
};
const mf_schema mf_ends_schema = SCHEMA("of start and end", ends_keys, .size = 0);

/* A force, or a clump or buoy of mass and volume: force (rho V - m) g along z (segments.c). */
static const mf_key point_keys[] = {
    KEY("s", NUMBER, AT(mf_point_load, s), .flags = MF_KEY_REQUIRED | MF_KEY_STAGE,
        .hooks = &mf_hooks_point_s),
    KEY("force", VECTOR3, AT(mf_point_load, force), .present = FLAG(mf_point_load, has_force),
        .flags = MF_KEY_STAGE),
    KEY("mass", NUMBER, AT(mf_point_load, mass), .present = FLAG(mf_point_load, has_mass),
        .flags = MF_KEY_STAGE, .range = MF_RANGE_NONNEGATIVE),
    KEY("volume", NUMBER, AT(mf_point_load, volume), .present = FLAG(mf_point_load, has_volume),
        .flags = MF_KEY_STAGE, .range = MF_RANGE_NONNEGATIVE),
};
const mf_schema mf_point_schema = SCHEMA("{s, force} or {s, mass, volume}", point_keys,
                                             .size = sizeof(mf_point_load),
                                             .check = mf_rule_point_check);

static const mf_key environment_keys[] = {
    KEY("water_density", NUMBER, AT(mf_environment, water_density), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE, .def = 1025.0),
    KEY("gravity", NUMBER, AT(mf_environment, gravity), .range = MF_RANGE_NONNEGATIVE,
        .def = 9.80665),
    KEY("current", CUSTOM, AT(mf_environment, current), .flags = MF_KEY_STAGE,
        .hooks = &mf_hooks_current),
};
const mf_schema mf_environment_schema =
    SCHEMA("of water_density, gravity, current", environment_keys, .size = 0);

static const mf_key attach_keys[] = {
    KEY("s", NUMBER, AT(mf_attachment, s), .flags = MF_KEY_REQUIRED, .hooks = &mf_hooks_attach_s),
    KEY("position", VECTOR3, AT(mf_attachment, position), .flags = MF_KEY_REQUIRED | MF_KEY_STAGE),
    KEY("fixed", FIXED, AT(mf_attachment, fixed), .def = MF_FIX_X | MF_FIX_Y | MF_FIX_Z),
};
const mf_schema mf_attach_schema =
    SCHEMA("{s, position, fixed}", attach_keys, .size = sizeof(mf_attachment),
           .loc = FLAG(mf_attachment, loc));

static const mf_key seabed_keys[] = {
    KEY("z", NUMBER, AT(mf_seabed, z), .flags = MF_KEY_REQUIRED | MF_KEY_STAGE),
    KEY("stiffness", NUMBER, AT(mf_seabed, stiffness), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_POSITIVE, .def = 1.0e6),
    KEY("friction", NUMBER, AT(mf_seabed, friction), .flags = MF_KEY_STAGE,
        .range = MF_RANGE_NONNEGATIVE, .def = 0.0),
};
const mf_schema mf_seabed_schema =
    SCHEMA("of z, stiffness, friction", seabed_keys, .present = FLAG(mf_seabed, present));

/* discretization.shape: the RBF's parameters (q's default follows the rbf: rules.c). */
static const mf_key shape_keys[] = {
    KEY("alpha_c", NUMBER, AT(mf_discretization, alpha_c), .range = MF_RANGE_POSITIVE, .def = 2.5),
    KEY("q", NUMBER, AT(mf_discretization, q), .def = 1.5),
};
static const mf_schema shape_schema = SCHEMA("{alpha_c, q}", shape_keys, .size = 0);

/* One entry of discretization.refine: a point of s and the spacing of the nodes there (refine.c);
 * not moved by stages (a stage that changes the length grades around the same s, clipped). */
static const mf_key refine_keys[] = {
    KEY("s", NUMBER, AT(mf_refine, s), .flags = MF_KEY_REQUIRED, .hooks = &mf_hooks_refine_s),
    KEY("spacing", NUMBER, AT(mf_refine, spacing), .flags = MF_KEY_REQUIRED,
        .hooks = &mf_hooks_refine_spacing),
};
static const mf_schema refine_schema =
    SCHEMA("{s, spacing}", refine_keys, .size = sizeof(mf_refine));

/* positions are read before nodes, which must agree with them (pass 0 before pass 1). */
static const mf_key disc_keys[] = {
    KEY("method", ENUM, AT(mf_discretization, method), .names = method_names,
        .nnames = COUNT(method_names), .def = MF_METHOD_LRPIM),
    KEY("nodes", INTEGER, AT(mf_discretization, nodes), .pass = 1, .lo = 2, .hi = MF_MAX_NODES,
        .def = 21, .hooks = &mf_hooks_nodes),
    KEY("positions", CUSTOM, AT(mf_discretization, positions), .hooks = &mf_hooks_positions),
    KEY("support", NUMBER, AT(mf_discretization, support), .pass = 1, .def = 1.5,
        .hooks = &mf_hooks_support),
    KEY("rbf", ENUM, AT(mf_discretization, rbf), .pass = 1, .names = rbf_names,
        .nnames = COUNT(rbf_names), .def = MF_RBF_MQ),
    KEY("shape", SECTION, 0, .flags = MF_KEY_FLOW, .pass = 1, .sub = &shape_schema),
    KEY("polynomial", INTEGER, AT(mf_discretization, polynomial), .pass = 1, .lo = 1,
        .hi = MF_MAX_POLYNOMIAL, .def = 4),
    KEY("gauss", INTEGER, AT(mf_discretization, gauss), .pass = 1, .lo = 1, .hi = MF_MAX_GAUSS,
        .def = 4),
    KEY("test", ENUM, AT(mf_discretization, test), .pass = 1, .names = test_names,
        .nnames = COUNT(test_names), .def = MF_TEST_HERMITE),
    KEY("refine", LIST, AT(mf_discretization, refine), .count = AT(mf_discretization, nrefine),
        .flags = MF_KEY_OMIT_EMPTY, .max_items = MF_MAX_REFINE, .what = "{s, spacing}",
        .sub = &refine_schema),
    KEY("tolerance", NUMBER, AT(mf_discretization, tolerance), .pass = 1,
        .present = FLAG(mf_discretization, has_tolerance), .hooks = &mf_hooks_tolerance),
};
const mf_schema mf_disc_schema =
    SCHEMA("of method, nodes, ...", disc_keys, .prepare = mf_rule_disc_prepare,
           .finish = mf_rule_disc_finish, .check = mf_rule_disc_check);

static const mf_key analysis_keys[] = {
    KEY("steps", INTEGER, AT(mf_analysis, steps), .lo = 1, .hi = MF_MAX_STEPS, .def = 10),
    KEY("tolerance", NUMBER, AT(mf_analysis, tolerance), .range = MF_RANGE_POSITIVE,
        .def = 1.0e-10),
    KEY("max_iterations", INTEGER, AT(mf_analysis, max_iterations), .lo = 1, .hi = MF_MAX_STEPS,
        .def = 30, .hooks = &mf_hooks_max_iterations),
    KEY("initial", ENUM, AT(mf_analysis, initial), .names = initial_names,
        .nnames = COUNT(initial_names), .def = MF_INITIAL_AUTO),
    KEY("control", ENUM, AT(mf_analysis, control), .names = control_names,
        .nnames = COUNT(control_names), .def = MF_CONTROL_AUTO, .hooks = &mf_hooks_control),
    KEY("allow_unstable", ENUM, AT(mf_analysis, allow_unstable), .names = bool_names,
        .nnames = COUNT(bool_names), .def = 0),
};
static const mf_schema analysis_schema =
    SCHEMA("of steps, tolerance, ...", analysis_keys, .finish = mf_rule_analysis_finish);

static const mf_key stage_keys[] = {
    KEY("steps", INTEGER, AT(mf_stage, steps), .flags = MF_KEY_REQUIRED, .lo = 1,
        .hi = MF_MAX_STEPS),
    KEY("set", CUSTOM, 0, .flags = MF_KEY_REQUIRED | MF_KEY_DOTTED, .hooks = &mf_hooks_stage_set),
};
static const mf_schema stage_schema =
    SCHEMA("{steps, set}", stage_keys, .size = sizeof(mf_stage), .loc = FLAG(mf_stage, loc));

static const mf_key output_keys[] = {
    KEY("directory", STRING, AT(mf_output, directory), .hooks = &mf_hooks_directory),
    KEY("samples", INTEGER, AT(mf_output, samples), .lo = 0, .hi = MF_MAX_SAMPLES,
        .hooks = &mf_hooks_samples),
    KEY("max_bytes", NUMBER, AT(mf_output, max_bytes), .range = MF_RANGE_POSITIVE,
        .def = MF_MAX_OUTPUT_BYTES),
    KEY("vtk", ENUM, AT(mf_output, vtk), .names = vtk_names, .nnames = COUNT(vtk_names),
        .def = MF_VTK_BINARY),
};
static const mf_schema output_schema =
    SCHEMA("of directory, samples, max_bytes, vtk", output_keys, .size = 0);

/* Checked in this order; read with stages last (their keys are the model's as read), written
 * with attachments before point_loads. */
static const mf_key model_keys[] = {
    KEY("title", STRING, AT(mf_model, title), .flags = 0),
    KEY("units", ENUM, AT(mf_model, units), .names = units_names, .nnames = COUNT(units_names),
        .def = MF_UNITS_SI),
    KEY("points", MAP, AT(mf_model, syspoint), .count = AT(mf_model, nsyspoint),
        .flags = MF_KEY_OMIT_EMPTY, .what = "{position, fixed, mass, volume, force}",
        .sub = &mf_points_schema),
    KEY("bodies", MAP, AT(mf_model, body), .count = AT(mf_model, nbody), .flags = MF_KEY_OMIT_EMPTY,
        .what = "{position, fixed, force, stiffness}", .sub = &mf_bodies_schema),
    /* before rod: its check says first whether the model is one line or a system (systems.c) */
    KEY("lines", LIST, AT(mf_model, line), .count = AT(mf_model, nline), .flags = MF_KEY_OMIT_EMPTY,
        .what = "{name, rod, ends, ...}", .sub = &mf_lines_schema, .hooks = &mf_hooks_lines),
    KEY("rod", SECTION, AT(mf_model, rod), .flags = MF_KEY_ONE_LINE, .sub = &mf_rod_schema),
    KEY("ends", SECTION, 0, .flags = MF_KEY_ONE_LINE, .sub = &mf_ends_schema),
    KEY("environment", SECTION, AT(mf_model, env), .write_pass = 1, .sub = &mf_environment_schema),
    KEY("point_loads", LIST, AT(mf_model, point), .count = AT(mf_model, npoint), .write_pass = 1,
        .flags = MF_KEY_ONE_LINE, .what = "{s, force} or {s, mass, volume}",
        .sub = &mf_point_schema),
    KEY("attachments", LIST, AT(mf_model, attach), .count = AT(mf_model, nattach),
        .flags = MF_KEY_OMIT_EMPTY | MF_KEY_ONE_LINE, .max_items = MF_MAX_ATTACHMENTS,
        .what = "{s, position, fixed}", .sub = &mf_attach_schema),
    KEY("seabed", SECTION, AT(mf_model, seabed), .write_pass = 1, .sub = &mf_seabed_schema),
    KEY("discretization", SECTION, AT(mf_model, disc), .write_pass = 1, .sub = &mf_disc_schema),
    KEY("analysis", SECTION, AT(mf_model, analysis), .write_pass = 1, .sub = &analysis_schema),
    KEY("stages", LIST, AT(mf_model, stage), .count = AT(mf_model, nstage), .pass = 1,
        .write_pass = 1, .what = "{steps, set}", .sub = &stage_schema),
    KEY("output", SECTION, AT(mf_model, output), .write_pass = 1, .sub = &output_schema),
};
const mf_schema mf_model_schema =
    SCHEMA(NULL, model_keys, .size = sizeof(mf_model), .finish = mf_rule_top_finish,
           .check = mf_rule_system_check);

/* ---- paths and flags -----------------------------------------------------------------------
 */

static void set_present(void *base, size_t flag)
{
    if (flag) *(int *)mf_at(base, flag - 1) = 1;
}

/* path.name, or name at the top level (a path longer than out is cut: none is near its size). */
void mf_schema_join(char *out, size_t size, const char *path, const char *name)
{
    if (!name) name = "";
    size_t n = strlen(path), k = strlen(name);
    if (n > size - 2) n = size - 2;
    if (n + 1 + k >= size) k = size - n - 2;
    memcpy(out, path, n);
    if (n > 0) out[n++] = '.';
    memcpy(out + n, name, k);
    out[n + k] = 0;
}

static void join_index(char *out, size_t size, const char *path, int i)
{
    char index[16];
    snprintf(index, sizeof index, "%d", i);
    mf_schema_join(out, size, path, index);
}

/* The key of s named by the first len bytes of name. */
const mf_key *mf_schema_key_named(const mf_schema *s, const char *name, size_t len)
{
    for (int i = 0; i < s->nkeys; i++)
        if (strlen(s->keys[i].name) == len && memcmp(s->keys[i].name, name, len) == 0)
            return &s->keys[i];
    return NULL;
}

int mf_schema_given(const mf_schema *s, unsigned given, const char *name)
{
    const mf_key *k = mf_schema_key_named(s, name, strlen(name));
    return k && (given >> (k - s->keys) & 1u);
}

/* ---- defaults ---------------------------------------------------------------------------------
 */

void mf_schema_defaults(const mf_schema *s, void *base)
{
    for (int i = 0; i < s->nkeys; i++) {
        const mf_key *k = &s->keys[i];
        void *p = mf_at(base, k->offset);
        switch (k->kind) {
        case MF_KEY_NUMBER:
            *(double *)p = k->def;
            break;
        case MF_KEY_INTEGER:
        case MF_KEY_ENUM:
            *(int *)p = (int)k->def;
            break;
        case MF_KEY_FIXED:
            *(unsigned *)p = (unsigned)k->def;
            break;
        case MF_KEY_SECTION:
            mf_schema_defaults(k->sub, p);
            break;
        default:
            break; /* vectors zero, strings and lists absent */
        }
    }
}

void mf_model_defaults(mf_model *m)
{
    memset(m, 0, sizeof *m);
    mf_schema_defaults(&mf_model_schema, m);
    m->rod.has_EI = m->rod.has_weight = 1; /* a line of one segment until rod.segments */
}

/* ---- reading ----------------------------------------------------------------------------------
 */

/* A map item's name: text without a dot (paths address the item by it), given once. */
static int read_name(mf_reader *r, struct fy_node_pair *pair, const mf_key *k, const char *path,
                     char *items, int i, char **name)
{
    struct fy_node *key;
    char got[96];
    int rc = mf_yaml_value(r, fy_node_pair_key(pair), &key);
    if (rc) return rc;
    if (!key || !fy_node_is_scalar(key))
        return mf_yaml_fail(r, key ? key : fy_node_pair_key(pair),
                            "a name in %s must be text (got %s)", path,
                            mf_yaml_describe(key, got, sizeof got));
    size_t len;
    const char *text = mf_yaml_text(key, &len);
    if (len == 0 || memchr(text, '.', len) || memchr(text, 0, len))
        return mf_yaml_fail(r, key, "a name in %s must not be empty or hold '.' (got %s)", path,
                            mf_yaml_describe(key, got, sizeof got));
    for (int j = 0; j < i; j++) {
        const char *other =
            *(char *const *)mf_at_c(items + (size_t)j * k->sub->size, k->sub->name_offset - 1);
        if (strlen(other) == len && memcmp(other, text, len) == 0)
            return mf_yaml_fail(r, key, "duplicate name '%s' in %s",
                                mf_yaml_shown(text, len, got, sizeof got), path);
    }
    if (!(*name = malloc(len + 1))) return mf_yaml_nomem(r);
    memcpy(*name, text, len);
    (*name)[len] = 0;
    return MF_OK;
}

/* The items of a list (by index) or a map (by name): an array of sub->size structs at k->offset,
 * their count at k->count. */
static int read_items(mf_reader *r, struct fy_node *v, const mf_key *k, const char *path,
                      void *base, mf_model *m)
{
    int map = k->kind == MF_KEY_MAP;
    char what[96], item_path[160];
    snprintf(what, sizeof what, map ? "a mapping of names to %s" : "a list of %s", k->what);
    int rc = map ? mf_yaml_need_mapping(r, v, path, what) : mf_yaml_need_list(r, v, path, what);
    if (rc) return rc;
    int n = map ? fy_node_mapping_item_count(v) : fy_node_sequence_item_count(v);
    if (n <= 0) return MF_OK;
    if (k->max_items > 0 && n > k->max_items)
        return mf_yaml_fail(r, v, "%s: at most %d (got %d)", path, k->max_items, n);
    char *items = calloc((size_t)n, k->sub->size);
    if (!items) return mf_yaml_nomem(r);
    *(void **)mf_at(base, k->offset) = items;
    *(int *)mf_at(base, k->count) = n;
    void *it = NULL;
    for (int i = 0; i < n; i++) {
        struct fy_node *item, *value;
        void *to = items + (size_t)i * k->sub->size;
        if (map) {
            struct fy_node_pair *pair = fy_node_mapping_iterate(v, &it);
            char **name = mf_at(to, k->sub->name_offset - 1);
            if (!pair) break;
            if ((rc = read_name(r, pair, k, path, items, i, name))) return rc;
            mf_schema_join(item_path, sizeof item_path, path, *name);
            item = fy_node_pair_value(pair) ? fy_node_pair_value(pair) : fy_node_pair_key(pair);
        } else {
            if (!(item = fy_node_sequence_iterate(v, &it))) break;
            join_index(item_path, sizeof item_path, path, i);
        }
        if ((rc = mf_yaml_value(r, item, &value))) return rc;
        if (!value)
            return mf_yaml_fail(r, item, "%s must be a mapping %s (got null)", item_path,
                                k->sub->what);
        mf_schema_defaults(k->sub, to);
        if ((rc = mf_schema_read(r, value, k->sub, item_path, to,
                                 k->sub->items_are_models ? (mf_model *)to : m)))
            return rc;
    }
    return MF_OK;
}

static int read_key(mf_reader *r, struct fy_node *v, const mf_key *k, const char *path, void *base,
                    mf_model *m)
{
    void *p = mf_at(base, k->offset);
    if (k->hooks && k->hooks->read) return k->hooks->read(r, v, path, base, m);
    switch (k->kind) {
    case MF_KEY_NUMBER:
        return mf_yaml_number(r, v, path, k->flags & MF_KEY_INF ? MF_INF_ALLOWED : MF_FINITE, p);
    case MF_KEY_INTEGER:
        return mf_yaml_int(r, v, path, k->lo, k->hi, p);
    case MF_KEY_VECTOR3:
        return mf_yaml_vec3(r, v, path, p);
    case MF_KEY_DIRECTION:
        return mf_yaml_direction(r, v, path, p);
    case MF_KEY_FIXED:
        return mf_yaml_fixed(r, v, path, p);
    case MF_KEY_ENUM:
        return mf_yaml_choice(r, v, path, k->names, k->nnames, p);
    case MF_KEY_STRING:
        return mf_yaml_string(r, v, path, p);
    case MF_KEY_SECTION:
        return mf_schema_read(r, v, k->sub, path, p, m);
    case MF_KEY_LIST:
    case MF_KEY_MAP:
        return read_items(r, v, k, path, base, m);
    default:
        return mf_yaml_fail(r, v, "%s is not read by this version of mfrod", path);
    }
}

#define MAX_KEYS 16

int mf_schema_read(mf_reader *r, struct fy_node *v, const mf_schema *s, const char *path,
                   void *base, mf_model *m)
{
    const char *names[MAX_KEYS];
    mf_yaml_field f[MAX_KEYS];
    char what[96], key_path[160];
    int rc, last_pass = 0;
    if (s->what) {
        snprintf(what, sizeof what, "a mapping %s", s->what);
        if ((rc = mf_yaml_need_mapping(r, v, path, what))) return rc;
    }
    for (int i = 0; i < s->nkeys; i++) {
        names[i] = s->keys[i].name;
        if (s->keys[i].pass > last_pass) last_pass = s->keys[i].pass;
    }
    if ((rc = mf_yaml_fields(r, v, path, names, s->nkeys, f))) return rc;
    if (s->loc) *(mf_loc *)mf_at(base, s->loc - 1) = mf_yaml_loc(v);
    for (int i = 0; i < s->nkeys; i++)
        if ((s->keys[i].flags & MF_KEY_REQUIRED) && !f[i].value)
            return mf_yaml_missing(r, v, &f[i], path, s->keys[i].name);
    if (s->prepare) s->prepare(base);
    unsigned given = 0;
    for (int pass = 0; pass <= last_pass; pass++) {
        for (int i = 0; i < s->nkeys; i++) {
            const mf_key *k = &s->keys[i];
            if (k->pass != pass || !f[i].value) continue;
            mf_schema_join(key_path, sizeof key_path, path, k->name);
            if ((rc = read_key(r, f[i].value, k, key_path, base, m))) return rc;
            set_present(base, k->present);
            given |= 1u << i;
        }
    }
    set_present(base, s->present);
    if (s->finish) s->finish(s, base, given);
    return MF_OK;
}

/* ---- the rules of each kind -------------------------------------------------------------------
 */

int mf_broken(const mf_checker *c, const char *path, const char *fmt, ...)
{
    mf_error scratch;
    memset(&scratch, 0, sizeof scratch);
    mf_error *err = c->err ? c->err : &scratch;
    char message[sizeof err->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    mf_error_at(err, MF_EINPUT, c->source, 0, 0, "%s", message);
    if (c->locate) c->locate(c->ctx, path, err);
    return MF_EINPUT;
}

int mf_check_number(const mf_checker *c, const char *path, double v, int range)
{
    char got[40];
    mf_format_number(got, sizeof got, v);
    if (!isfinite(v)) return mf_broken(c, path, "%s must be finite (got %s)", path, got);
    if (range == MF_RANGE_POSITIVE && !(v > 0))
        return mf_broken(c, path, "%s must be > 0 (got %s)", path, got);
    if (range == MF_RANGE_NONNEGATIVE && !(v >= 0))
        return mf_broken(c, path, "%s must be >= 0 (got %s)", path, got);
    return MF_OK;
}

/* A number that may be .inf (rod.EA: an inextensible rod). */
static int check_number_or_inf(const mf_checker *c, const char *path, double v, int range)
{
    char got[40];
    mf_format_number(got, sizeof got, v);
    if (isnan(v))
        return mf_broken(c, path, "%s must be %s or .inf (got .nan)", path,
                         range == MF_RANGE_POSITIVE ? "> 0" : "a number");
    if (range == MF_RANGE_POSITIVE && !(v > 0))
        return mf_broken(c, path, "%s must be > 0 (got %s)", path, got);
    if (range == MF_RANGE_NONNEGATIVE && !(v >= 0))
        return mf_broken(c, path, "%s must be >= 0 (got %s)", path, got);
    return MF_OK;
}

int mf_check_vector(const mf_checker *c, const char *path, const double v[3])
{
    char item[160];
    for (int i = 0; i < 3; i++) {
        join_index(item, sizeof item, path, i);
        int rc = mf_check_number(c, item, v[i], MF_RANGE_ANY);
        if (rc) return rc;
    }
    return MF_OK;
}

int mf_check_int(const mf_checker *c, const char *path, int v, int lo, int hi)
{
    if (v < lo) return mf_broken(c, path, "%s must be >= %d (got %d)", path, lo, v);
    if (v > hi) return mf_broken(c, path, "%s must be <= %d (got %d)", path, hi, v);
    return MF_OK;
}

static int check_enum(const mf_checker *c, const mf_key *k, const char *path, int v)
{
    if (v >= 0 && v < k->nnames) return MF_OK;
    char list[200] = "";
    for (int i = 0; i < k->nnames; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k->names[i],
                 i + 2 < k->nnames   ? ", "
                 : i + 1 < k->nnames ? " or "
                                     : "");
    return mf_broken(c, path, "%s is not %s", path, list);
}

static int check_list(const mf_checker *c, const mf_key *k, const char *path, const void *base)
{
    int n;
    const char *items = mf_items(k, base, &n);
    if (n > 0 && !items) return mf_broken(c, path, "%s: %d items without values", path, n);
    char item_path[160];
    mf_checker in = *c;
    for (int i = 0; i < n; i++) {
        const char *item = items + (size_t)i * k->sub->size;
        in.item = i;
        if (k->kind == MF_KEY_MAP)
            mf_schema_join(item_path, sizeof item_path, path,
                 *(char *const *)mf_at_c(item, k->sub->name_offset - 1));
        else
            join_index(item_path, sizeof item_path, path, i);
        int rc = mf_schema_check(&in, k->sub, item_path, item);
        if (rc) return rc;
    }
    return MF_OK;
}

static int check_key(const mf_checker *c, const mf_key *k, const char *section, const char *path,
                     const void *base)
{
    const void *p = mf_at_c(base, k->offset);
    if (k->hooks && k->hooks->check) return k->hooks->check(c, section, path, base);
    switch (k->kind) {
    case MF_KEY_NUMBER:
        return k->flags & MF_KEY_INF ? check_number_or_inf(c, path, *(const double *)p, k->range)
                                     : mf_check_number(c, path, *(const double *)p, k->range);
    case MF_KEY_INTEGER:
        return mf_check_int(c, path, *(const int *)p, k->lo, k->hi);
    case MF_KEY_VECTOR3:
        return mf_check_vector(c, path, p);
    case MF_KEY_DIRECTION: {
        const double *t = p;
        int rc = mf_check_vector(c, path, t);
        if (rc == MF_OK && t[0] == 0 && t[1] == 0 && t[2] == 0)
            return mf_broken(c, path, "%s must not be zero: it is a direction", path);
        return rc;
    }
    case MF_KEY_FIXED: {
        unsigned fixed = *(const unsigned *)p;
        if (fixed & ~(unsigned)(MF_FIX_X | MF_FIX_Y | MF_FIX_Z))
            return mf_broken(c, path, "%s holds an unknown direction (bits %#x)", path, fixed);
        return MF_OK;
    }
    case MF_KEY_ENUM:
        return check_enum(c, k, path, *(const int *)p);
    case MF_KEY_SECTION:
        return mf_schema_check(c, k->sub, path, p);
    case MF_KEY_LIST:
    case MF_KEY_MAP:
        return check_list(c, k, path, base);
    default:
        return MF_OK;
    }
}

int mf_schema_check(const mf_checker *c, const mf_schema *s, const char *path, const void *base)
{
    char key_path[160];
    if (!mf_present(base, s->present)) return MF_OK;
    for (int i = 0; i < s->nkeys; i++) {
        const mf_key *k = &s->keys[i];
        if (!mf_key_present(k, base)) continue;
        mf_schema_join(key_path, sizeof key_path, path, k->name);
        int rc = check_key(c, k, path, key_path, base);
        if (rc) return rc;
    }
    return s->check ? s->check(c, path, base) : MF_OK;
}

int mf_model_check(const mf_model *m, mf_error *err, mf_model_locate_fn locate, void *ctx)
{
    mf_checker c = {err, locate, ctx, m && m->source ? m->source : "model", m, 0};
    if (!m) return mf_broken(&c, "", "no model");
    return mf_schema_check(&c, &mf_model_schema, "", m);
}

int mf_model_validate(const mf_model *m, mf_error *err)
{
    return mf_model_check(m, err, NULL, NULL);
}
