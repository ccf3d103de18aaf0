/* The model reader on systems (README "Systems", src/model/systems.c): points, bodies and lines
 * read, each line end resolved to where it is attached (against an independent rotation), --set and
 * dotted paths on system keys, deep copy, the check output read back, and every refusal with
 * its place. */
#include "support.h"

#include "model/model.h"
#include "model/moordyn.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers ----------------------------------------------------------------------------------
 */

static mf_model *parse_sets(const char *text, int nset, const char *const *sets, mf_error *err)
{
    return mf_model_parse(text, strlen(text), "model.yaml", nset, sets, err);
}

static mf_model *read_file(const char *rel, int nset, const char *const *sets)
{
    mf_error err;
    mf_model *m = mf_model_read(mf_test_path(rel), nset, sets, &err);
    if (!m) print_error("%s: error: %s\n", err.where, err.message);
    assert_non_null(m);
    return m;
}

/* A MoorDyn input file of tests/data/moordyn translated and read. */
static mf_model *read_moordyn(const char *rel)
{
    FILE *f = fopen(mf_test_path(rel), "rb");
    assert_non_null(f);
    char text[1 << 16];
    size_t len = fread(text, 1, sizeof text, f);
    fclose(f);
    char *yaml = NULL;
    mf_error err;
    assert_int_equal(mf_moordyn_translate(text, len, rel, &yaml, &err), MF_OK);
    mf_model *m = parse_sets(yaml, 0, NULL, &err);
    if (!m) print_error("%s: error: %s\n%s\n", err.where, err.message, yaml);
    assert_non_null(m);
    free(yaml);
    return m;
}

static void expect_refusal(const char *text, const char *where, const char *fragment)
{
    mf_error err;
    mf_model *m = parse_sets(text, 0, NULL, &err);
    if (m) {
        print_error("accepted a model that should fail with '%s':\n%s", fragment, text);
        mf_model_free(m);
        fail();
    }
    if (strcmp(err.where, where) != 0 || !strstr(err.message, fragment)) {
        print_error("got      %s: error: %s\nexpected %s: error: ...%s...\n", err.where,
                    err.message, where, fragment);
        fail();
    }
    assert_int_equal(err.code, MF_EINPUT);
}

/* The reference rotation, written out: Rz(yaw) Ry(pitch) Rx(roll) (MoorDyn, MoorPy). */
static void reference_point(const double q[6], const double r[3], double out[3])
{
    double cr = cos(q[3]), sr = sin(q[3]), cp = cos(q[4]), sp = sin(q[4]), cy = cos(q[5]),
           sy = sin(q[5]);
    double Rx[3][3] = {{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}};
    double Ry[3][3] = {{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}};
    double Rz[3][3] = {{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}};
    double YP[3][3] = {{0}}, R[3][3] = {{0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                YP[i][j] += Rz[i][k] * Ry[k][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                R[i][j] += YP[i][k] * Rx[k][j];
    for (int i = 0; i < 3; i++)
        out[i] = q[i] + R[i][0] * r[0] + R[i][1] * r[1] + R[i][2] * r[2];
}

static void assert_vector_close(const double *got, const double *want, int n, double tol,
                                const char *what)
{
    for (int i = 0; i < n; i++)
        mf_assert_close(got[i], want[i], tol, what);
}

static int point_index(const mf_model *m, const char *name)
{
    for (int i = 0; i < m->nsyspoint; i++)
        if (strcmp(m->syspoint[i].name, name) == 0) return i;
    fail_msg("no point %s", name);
    return -1;
}

static int body_index(const mf_model *m, const char *name)
{
    for (int i = 0; i < m->nbody; i++)
        if (strcmp(m->body[i].name, name) == 0) return i;
    fail_msg("no body %s", name);
    return -1;
}

/* Every line end of m is where the file attaches it: at its point, or at its body's pose applied
 * to its offset (the reference rotation), held in x, y and z; and each line is a valid one-line
 * model with the system's environment and analysis. */
static void assert_resolved(const mf_model *m)
{
    assert_true(m->system);
    for (int i = 0; i < m->nline; i++) {
        const mf_model *line = &m->line[i];
        const mf_end *ends[2] = {&line->start, &line->end};
        for (int k = 0; k < 2; k++) {
            const mf_end *e = ends[k];
            double want[3];
            if (e->point) {
                int p = point_index(m, e->point);
                assert_int_equal(e->attach_kind, MF_ATTACH_POINT);
                assert_int_equal(e->attach_index, p);
                memcpy(want, m->syspoint[p].position, sizeof want);
            } else if (e->body) {
                int b = body_index(m, e->body);
                assert_int_equal(e->attach_kind, MF_ATTACH_BODY);
                assert_int_equal(e->attach_index, b);
                reference_point(m->body[b].position, e->offset, want);
            } else {
                assert_int_equal(e->attach_kind, MF_ATTACH_HELD);
                assert_int_equal(e->attach_index, -1);
                continue;
            }
            assert_true(e->has_position);
            assert_int_equal(e->fixed, MF_FIX_X | MF_FIX_Y | MF_FIX_Z);
            assert_vector_close(e->position, want, 3, 1e-12, "attached end position");
        }
        assert_true(line->force_3d);
        assert_false(line->system);
        assert_true(line->env.water_density == m->env.water_density);
        assert_true(line->env.gravity == m->env.gravity);
        assert_int_equal(line->analysis.steps, m->analysis.steps);
        assert_non_null(line->source);
        assert_ptr_not_equal(line->source, m->source);
        assert_string_equal(line->source, m->source);
        mf_error err;
        if (mf_model_validate(line, &err) != MF_OK)
            print_error("line %d: %s: error: %s\n", i, err.where, err.message);
        assert_int_equal(mf_model_validate(line, &err), MF_OK);
    }
    mf_error err;
    assert_int_equal(mf_model_validate(m, &err), MF_OK);
}

/* ---- reading and resolving --------------------------------------------------------------------
 */

static void spread_mooring_should_attach_each_end_where_the_file_says(void **state)
{
    (void)state;
    mf_model *m = read_file("tests/data/model/system_spread.yaml", 0, NULL);
    assert_int_equal(m->nsyspoint, 4);
    assert_int_equal(m->nbody, 1);
    assert_int_equal(m->nline, 4);
    assert_resolved(m);
    const mf_sys_body *b = &m->body[0];
    assert_int_equal(b->fixed, MF_DOF_Z | MF_DOF_ROLL | MF_DOF_PITCH);
    assert_true(b->has_stiffness && b->stiffness[3][3] == 4.0e8 && b->stiffness[0][0] == 0);
    assert_true(b->force[0] == 1.0e5);
    /* leg1's fairlead, by hand: the yawed, rolled and pitched platform at (10, -5, 0). */
    double fair[3];
    reference_point(b->position, (const double[3]){20, 0, -14}, fair);
    assert_vector_close(m->line[0].end.position, fair, 3, 1e-12, "leg1 fairlead");
    mf_assert_close(fair[0],
                    10 + 20 * cos(0.5) * cos(-0.01) -
                        14 * (cos(0.5) * sin(-0.01) * cos(0.02) + sin(0.5) * sin(0.02)),
                    1e-12, "fairlead x by hand");
    /* the buoy: (rho V - m) g along z plus its force */
    const mf_sys_point *buoy = &m->syspoint[point_index(m, "buoy")];
    assert_int_equal(buoy->fixed, 0);
    mf_assert_close(buoy->weight_force[2], -100 + (1025 * 8.0 - 500) * 9.80665, 1e-9,
                    "buoy net force");
    assert_true(buoy->weight_force[0] == 0 && buoy->weight_force[1] == 0);
    /* the system's seabed and discretization are the default of every line without its own */
    for (int i = 0; i < 3; i++) {
        assert_true(m->line[i].seabed.present && m->line[i].seabed.z == -200 &&
                    m->line[i].seabed.stiffness == 4.0e5);
        assert_int_equal(m->line[i].disc.nodes, 31);
    }
    assert_true(m->line[3].seabed.z == -210 && m->line[3].seabed.stiffness == 1.0e6);
    assert_int_equal(m->line[3].disc.nodes, 41);
    mf_assert_close(m->line[1].rod.length, 700, 0, "leg2 segments' length");
    assert_int_equal(m->line[1].nprop, 2);
    mf_assert_close(m->line[1].prop[1].weight,
                    12 * 9.80665 - 1025 * 9.80665 * 3.14159265358979323846 * 0.0036, 1e-9,
                    "leg2 rope submerged weight");
    assert_true(m->line[3].prop[0].EA > 0 && isfinite(m->line[3].prop[0].EA)); /* line type */
    /* the one-line fields of a system keep their defaults: nothing of them is a key here */
    assert_int_equal(m->npoint, 0);
    assert_false(m->start.has_position || m->end.has_position);
    assert_string_equal(m->line[2].name, "leg2b");
    mf_model_free(m);
}

static void moordyn_imports_should_read_and_resolve(void **state)
{
    (void)state;
    mf_model *m = read_moordyn("tests/data/moordyn/buoy.dat");
    assert_int_equal(m->nline, 2);
    assert_resolved(m);
    /* line2's end on body1, yawed a quarter turn: (5, 0, 0) + Rz(pi/2) (0, -2, -9) = (7, 0, -9) */
    double want[3] = {7, 0, -9};
    assert_vector_close(m->line[1].end.position, want, 3, 1e-12, "fairlead of the yawed body");
    const mf_sys_point *p2 = &m->syspoint[point_index(m, "p2")];
    mf_assert_close(p2->weight_force[2], (1020 * 6.5 - 800) * 9.81, 1e-9, "buoy net force");
    mf_model_free(m);
    m = read_moordyn("tests/data/moordyn/spread.dat");
    assert_int_equal(m->nline, 3);
    assert_resolved(m);
    want[0] = -400, want[1] = 692.82, want[2] = -200;
    assert_vector_close(m->line[1].start.position, want, 3, 0, "anchor of line2");
    mf_model_free(m);
}

/* ---- --set, dotted paths, stages ---------------------------------------------------------------
 */

static void set_should_reach_system_keys(void **state)
{
    (void)state;
    const char *sets[] = {"bodies.platform.force=[1e6,0,0,0,0,0]",
                          "lines.1.rod.segments.0.length=310",
                          "bodies.platform.position=[0, 0, 0, 0, 0, 1.0]",
                          "points.anchor1.position=[900, 10, -200]", "lines.0.rod.length=850"};
    mf_model *m = read_file("tests/data/model/system_spread.yaml", 5, sets);
    const double force[6] = {1e6, 0, 0, 0, 0, 0};
    assert_vector_close(m->body[0].force, force, 6, 0, "platform force");
    assert_true(m->line[1].rod.segments[0].length == 310);
    mf_assert_close(m->line[1].rod.length, 610, 0, "leg2 length after --set");
    assert_true(m->line[0].rod.length == 850);
    const double anchor[3] = {900, 10, -200};
    assert_vector_close(m->line[0].start.position, anchor, 3, 0, "moved anchor");
    double want[3] = {20 * cos(1.0), 20 * sin(1.0), -14};
    assert_vector_close(m->line[0].end.position, want, 3, 1e-12, "fairlead after yaw 1");
    assert_resolved(m);
    mf_model_free(m);
    mf_error err;
    const char *bad[] = {"bodies.platform.force=[1, 2, 3]"};
    assert_null(mf_model_read(mf_test_path("tests/data/model/system_spread.yaml"), 1, bad, &err));
    assert_non_null(strstr(err.message, "bodies.platform.force must be a list of 6 numbers"));
}

static void numeric_should_find_system_paths(void **state)
{
    (void)state;
    mf_model *m = read_file("tests/data/model/system_spread.yaml", 0, NULL);
    int n = 0;
    assert_ptr_equal(mf_model_numeric(m, "bodies.platform.position", &n), m->body[0].position);
    assert_int_equal(n, 6);
    assert_ptr_equal(mf_model_numeric(m, "bodies.platform.force", &n), m->body[0].force);
    assert_int_equal(n, 6);
    assert_ptr_equal(mf_model_numeric(m, "lines.0.rod.length", &n), &m->line[0].rod.length);
    assert_int_equal(n, 1);
    assert_ptr_equal(mf_model_numeric(m, "points.buoy.position", &n),
                     m->syspoint[point_index(m, "buoy")].position);
    assert_int_equal(n, 3);
    assert_ptr_equal(mf_model_numeric(m, "points.buoy.force", &n),
                     m->syspoint[point_index(m, "buoy")].force);
    assert_ptr_equal(mf_model_numeric(m, "lines.1.rod.segments.1.EA", &n),
                     &m->line[1].rod.segments[1].EA);
    assert_ptr_equal(mf_model_numeric(m, "lines.3.seabed.z", &n), &m->line[3].seabed.z);
    /* not numeric: an attached end (its point or body moves it), the system's one-line keys, a
     * line's seabed it does not give, the body's fixed, names that are not there */
    assert_null(mf_model_numeric(m, "lines.0.ends.end.position", &n));
    assert_int_equal(n, 0);
    assert_null(mf_model_numeric(m, "rod.length", &n));
    assert_null(mf_model_numeric(m, "lines.0.seabed.z", &n));
    assert_null(mf_model_numeric(m, "bodies.platform.fixed", &n));
    assert_null(mf_model_numeric(m, "bodies.nobody.position", &n));
    assert_null(mf_model_numeric(m, "lines.4.rod.length", &n));
    /* the solver's way: move the body, derive, and the fairleads follow */
    double *q = mf_model_numeric(m, "bodies.platform.position", &n);
    q[0] += 5, q[5] = -0.3;
    assert_int_equal(mf_model_derive(m, NULL), MF_OK);
    assert_resolved(m);
    mf_model_free(m);
}

static void stages_should_move_system_keys_and_check_their_end_state(void **state)
{
    (void)state;
    const char *ok[] = {
        "stages.0={steps: 3, set: {bodies.platform.position: [30, 0, 0, 0, 0, 0.2], "
        "points.buoy.position: [-210, 350, -110], lines.0.rod.length: 840}}"};
    mf_model *m = read_file("tests/data/model/system_spread.yaml", 1, ok);
    assert_int_equal(m->stage[0].nset, 3);
    assert_int_equal(m->stage[0].set[0].n, 6);
    assert_true(m->stage[0].set[0].target[5] == 0.2);
    mf_model_free(m);
    mf_error err;
    const char *bad[] = {"stages.0={steps: 3, set: {lines.0.rod.length: 0}}"};
    assert_null(mf_model_read(mf_test_path("tests/data/model/system_spread.yaml"), 1, bad, &err));
    assert_non_null(strstr(err.message, "after stages.0: lines.0.rod.length must be > 0 (got 0)"));
    const char *six[] = {"stages.0={steps: 3, set: {bodies.platform.position: [1, 2, 3]}}"};
    assert_null(mf_model_read(mf_test_path("tests/data/model/system_spread.yaml"), 1, six, &err));
    assert_non_null(strstr(err.message, "must be a list of 6 numbers"));
}

/* ---- copy, free and the check output ----------------------------------------------------------
 */

static void assert_systems_equal(const mf_model *a, const mf_model *b)
{
    assert_int_equal(a->nsyspoint, b->nsyspoint);
    for (int i = 0; i < a->nsyspoint; i++) {
        assert_string_equal(a->syspoint[i].name, b->syspoint[i].name);
        assert_memory_equal(a->syspoint[i].position, b->syspoint[i].position, 3 * sizeof(double));
        assert_memory_equal(a->syspoint[i].weight_force, b->syspoint[i].weight_force,
                            3 * sizeof(double));
        assert_int_equal(a->syspoint[i].fixed, b->syspoint[i].fixed);
    }
    assert_int_equal(a->nbody, b->nbody);
    for (int i = 0; i < a->nbody; i++) {
        assert_string_equal(a->body[i].name, b->body[i].name);
        assert_memory_equal(a->body[i].position, b->body[i].position, 6 * sizeof(double));
        assert_memory_equal(a->body[i].force, b->body[i].force, 6 * sizeof(double));
        assert_memory_equal(a->body[i].stiffness, b->body[i].stiffness, 36 * sizeof(double));
        assert_int_equal(a->body[i].fixed, b->body[i].fixed);
        assert_int_equal(a->body[i].has_stiffness, b->body[i].has_stiffness);
    }
    assert_int_equal(a->nline, b->nline);
    for (int i = 0; i < a->nline; i++) {
        const mf_model *x = &a->line[i], *y = &b->line[i];
        assert_string_equal(x->name, y->name);
        assert_true(x->rod.length == y->rod.length);
        assert_int_equal(x->nprop, y->nprop);
        for (int k = 0; k < x->nprop; k++)
            assert_true(x->prop[k].EA == y->prop[k].EA && x->prop[k].weight == y->prop[k].weight);
        const mf_end *ex[2] = {&x->start, &x->end}, *ey[2] = {&y->start, &y->end};
        for (int k = 0; k < 2; k++) {
            assert_int_equal(ex[k]->attach_kind, ey[k]->attach_kind);
            assert_int_equal(ex[k]->attach_index, ey[k]->attach_index);
            assert_memory_equal(ex[k]->position, ey[k]->position, 3 * sizeof(double));
            assert_int_equal(ex[k]->fixed, ey[k]->fixed);
        }
        assert_true(x->seabed.present == y->seabed.present && x->seabed.z == y->seabed.z);
        assert_int_equal(x->disc.nodes, y->disc.nodes);
        assert_int_equal(x->line_disc, y->line_disc);
        assert_int_equal(x->line_seabed, y->line_seabed);
    }
}

static char *written(const mf_model *m)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    assert_int_equal(mf_model_write_yaml(m, f), MF_OK);
    fclose(f);
    return text;
}

static void copy_should_be_deep(void **state)
{
    (void)state;
    const char *current[] = {
        "environment.current={z: [0, -200], velocity: [[1, 0, 0], [0.2, 0, 0]]}",
        "lines.2.discretization.positions=[0, 100, 420]"};
    mf_model *m = read_file("tests/data/model/system_spread.yaml", 2, current);
    mf_model *c = mf_model_copy(m);
    assert_non_null(c);
    assert_systems_equal(m, c);
    assert_ptr_not_equal(c->line, m->line);
    assert_ptr_not_equal(c->syspoint, m->syspoint);
    assert_ptr_not_equal(c->body[0].name, m->body[0].name);
    assert_ptr_not_equal(c->line[0].name, m->line[0].name);
    assert_ptr_not_equal(c->line[0].source, m->line[0].source);
    assert_ptr_not_equal(c->line[1].rod.segments, m->line[1].rod.segments);
    assert_ptr_not_equal(c->line[0].env.current.z, m->line[0].env.current.z);
    assert_ptr_not_equal(c->line[2].disc.positions, m->line[2].disc.positions);
    char *a = written(m);
    mf_model_free(m); /* the copy owns all it holds: ASan would see a use after free */
    char *b = written(c);
    assert_string_equal(a, b);
    assert_true(c->line[0].env.current.velocity[1][0] == 0.2);
    assert_true(c->line[2].disc.positions[1] == 100);
    assert_int_equal(mf_model_derive(c, NULL), MF_OK); /* derive again: idempotent */
    char *d = written(c);
    assert_string_equal(a, d);
    free(a), free(b), free(d);
    mf_model_free(c);
}

static void check_output_should_read_back_to_the_same_system(void **state)
{
    (void)state;
    mf_model *models[3] = {read_file("tests/data/model/system_spread.yaml", 0, NULL),
                           read_moordyn("tests/data/moordyn/buoy.dat"),
                           read_file("tests/data/model/system_every_key.yaml", 0, NULL)};
    for (int i = 0; i < 3; i++) {
        char *text = written(models[i]);
        mf_error err;
        mf_model *back = parse_sets(text, 0, NULL, &err);
        if (!back) print_error("%s: error: %s\n%s", err.where, err.message, text);
        assert_non_null(back);
        assert_systems_equal(models[i], back);
        char *again = written(back);
        assert_string_equal(text, again);
        /* the file's style: where a line end is attached, not a position of its own */
        assert_null(strstr(text, "\nrod:"));
        assert_null(strstr(text, "\nends:"));
        assert_non_null(strstr(text, "\nlines:\n  - name: "));
        free(text), free(again);
        mf_model_free(back);
        mf_model_free(models[i]);
    }
}

static void one_line_models_should_not_change(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m = parse_sets("rod: {length: 100, EA: 1.0e7}\n", 0, NULL, &err);
    assert_non_null(m);
    assert_false(m->system);
    assert_int_equal(m->nline, 0);
    assert_int_equal(m->start.attach_kind, MF_ATTACH_HELD);
    assert_int_equal(m->start.attach_index, -1);
    char *text = written(m);
    assert_null(strstr(text, "points"));
    assert_null(strstr(text, "lines"));
    assert_null(strstr(text, "point:"));
    free(text);
    mf_model_free(m);
}

/* ---- refusals ---------------------------------------------------------------------------------
 */

#define PTS "points:\n  a: {position: [0, 0, -100], fixed: xyz}\n"
#define BODY "bodies:\n  b: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}\n"
#define LINE "lines:\n  - name: l\n    rod: {length: 150, EA: 1e9}\n    ends:\n"
/* PTS BODY LINE take lines 1 to 8; a line's ends are on lines 9 and 10. */

static void reader_should_refuse_what_a_system_does_not_allow(void **state)
{
    (void)state;
    struct {
        const char *text, *where, *fragment;
    } bad[] = {
        {PTS BODY LINE "      start: {point: a}\n      end: {body: platfrom}\n", "model.yaml:10:19",
         "lines.0.ends.end.body: no body named 'platfrom'"},
        {PTS BODY LINE "      start: {point: anchor}\n      end: {body: b}\n", "model.yaml:9:22",
         "lines.0.ends.start.point: no point named 'anchor'"},
        {PTS BODY LINE "      start: {point: a, position: [0, 0, 0]}\n      end: {body: b}\n",
         "model.yaml:9:25",
         "lines.0.ends.start: give one of point, body or position (got point "
         "and position)"},
        {PTS BODY LINE "      start: {point: a, body: b}\n      end: {body: b}\n",
         "model.yaml:9:25",
         "lines.0.ends.start: give one of point, body or position (got point and body)"},
        {PTS BODY LINE "      start: {point: a}\n      end: {}\n", "model.yaml:10:12",
         "lines.0.ends.end: a line of a system is held at each end: give point, body or position"},
        {PTS BODY LINE "      start: {point: a, tangent: [1, 0, 0]}\n      end: {body: b}\n",
         "model.yaml:9:34",
         "lines.0.ends.start.tangent: not available: a line end on a point is pinned"},
        {PTS BODY LINE "      start: {point: a, fixed: xz}\n      end: {body: b}\n",
         "model.yaml:9:25",
         "lines.0.ends.start.fixed: an end on a point is held where it is "
         "attached"},
        {PTS BODY LINE "      start: {point: a, offset: [1, 0, 0]}\n      end: {body: b}\n",
         "model.yaml:9:33",
         "lines.0.ends.start.offset is in the axes of a body: the end needs a "
         "body"},
        {PTS BODY LINE "      start: {point: a, force: [0, 0, 5]}\n      end: {body: b}\n",
         "model.yaml:9:32",
         "lines.0.ends.start.force has 5 along z, which ends.start holds (fixed: xyz)"},
        {"rod: {length: 100, EA: 1e7}\nends:\n  start: {point: a}\n", "model.yaml:3:18",
         "ends.start.point: only an end of a line of a system (lines.N.ends) is attached"},
        {"rod: {length: 100, EA: 1e7}\nends:\n  end: {position: [1, 0, 0], offset: [1, 0, 0]}\n",
         "model.yaml:3:38", "ends.end.offset is in the axes of a body: the end needs a body"},
        {PTS "rod: {length: 100, EA: 1e7}\n", "model.yaml:2:3",
         "points: only a system (a model with lines) has points"},
        {BODY "rod: {length: 100, EA: 1e7}\n", "model.yaml:2:3",
         "bodies: only a system (a model with lines) has bodies"},
        {PTS BODY LINE "      start: {point: a}\n      end: {body: b}\nrod: {length: 1, EA: 1}\n",
         "model.yaml:11:6", "rod: a model has either rod (one line) or lines (a system), not both"},
        {PTS BODY LINE "      start: {point: a}\n      end: {body: b}\nends: {}\n",
         "model.yaml:11:7", "ends: a system gives each line its own (lines.N.ends)"},
        {PTS BODY LINE "      start: {point: a}\n      end: {body: b}\npoint_loads: [{s: 1, "
                       "force: [0, 0, 1]}]\n",
         "model.yaml:11:14", "point_loads: a system gives each line its own (lines.N.point_loads)"},
        {PTS BODY LINE "      start: {point: a}\n      end: {body: b}\nattachments: [{s: 1, "
                       "position: [0, 0, 1]}]\n",
         "model.yaml:11:14", "attachments: a system gives each line its own"},
        {PTS "lines: []\n", "model.yaml:3:8", "lines: a system needs at least one line"},
        {"title: x\n", "model.yaml:1:1", "missing required key 'rod' at the top level"},
        {PTS BODY LINE
         "      start: {point: a}\n      end: {body: b}\n  - name: l\n    rod: {length: "
         "150, EA: 1e9}\n    ends: {start: {point: a}, end: {body: b}}\n",
         "model.yaml:11:11", "lines.1.name: duplicate line name 'l' (also lines.0)"},
        {PTS BODY "lines:\n  - rod: {length: 150, EA: 1e9}\n", "model.yaml:6:5",
         "missing required key 'name' in lines.0"},
        {PTS BODY "lines:\n  - name: l\n    ends: {start: {point: a}, end: {body: b}}\n",
         "model.yaml:6:5", "missing required key 'rod' in lines.0"},
        {PTS "  buoy: {position: [0, 0, -50], mass: 10}\n" BODY
             "lines:\n  - name: l\n    rod: {length: 150, EA: 1e9}\n"
             "    ends: {start: {point: a}, end: {body: b}}\n",
         "model.yaml:3:9",
         "points.buoy: a free point that no line is attached to has no "
         "equilibrium"},
        {PTS "bodies:\n  b: {position: [0, 0, 0, 0, 0, 0]}\n  c: {position: [0, 0, 0, 0, 0, 0]}\n"
             "lines:\n  - name: l\n    rod: {length: 150, EA: 1e9}\n"
             "    ends: {start: {point: a}, end: {body: b}}\n",
         "model.yaml:5:6",
         "bodies.c: a body with no held degree of freedom, no stiffness and no "
         "line attached has nothing that holds it"},
        {"points:\n  a: {position: [0, 0, 0], fixed: xyz}\n  a: {position: [1, 0, 0]}\n",
         "model.yaml:3:3", "duplicate name 'a' in points"},
        {PTS BODY LINE "      start: {point: a}\n      end: {body: b}\n    rod: {length: 1}\n",
         "model.yaml:11:5", "duplicate key 'rod' in lines.0 (first given at 7:5)"},
        {PTS "bodies:\n  b: {position: [0, 0, 0, 0, 0, 0], fixed: [x, surge]}\n" LINE
             "      start: {point: a}\n      end: {body: b}\n",
         "model.yaml:4:48", "bodies.b.fixed.1 must be one of x, y, z, roll, pitch, yaw"},
        {PTS "bodies:\n  b: {position: [0, 0, 0, 0, 0]}\n" LINE
             "      start: {point: a}\n      end: {body: b}\n",
         "model.yaml:4:17", "bodies.b.position must be a list of 6 numbers (got a list of 5)"},
        {PTS "bodies:\n  b: {position: [0, 0, 0, 0, 0, 0], stiffness: [[1, 2]]}\n" LINE
             "      start: {point: a}\n      end: {body: b}\n",
         "model.yaml:4:48", "bodies.b.stiffness must be a list of 6 rows of 6 numbers"},
        {PTS BODY "lines:\n  - name: l\n    rod: {length: -150, EA: 1e9}\n"
                  "    ends: {start: {point: a}, end: {body: b}}\n",
         "model.yaml:7:19", "lines.0.rod.length must be > 0 (got -150)"},
        {PTS BODY "lines:\n  - name: l\n    rod: {length: 150, EA: 1e9}\n"
                  "    ends: {start: {point: a}, end: {body: b}}\n"
                  "    point_loads: [{s: 200, force: [0, 0, 1]}]\n",
         "model.yaml:9:23", "lines.0.point_loads.0.s = 200 is outside the rod [0, 150]"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        expect_refusal(bad[i].text, bad[i].where, bad[i].fragment);
}

/* A refusal found by mf_model_validate, without a file: the same message, the source as place. */
static void validate_should_refuse_a_broken_system_made_in_code(void **state)
{
    (void)state;
    mf_model *m = read_file("tests/data/model/system_spread.yaml", 0, NULL);
    free(m->line[0].end.body);
    m->line[0].end.body = strdup("nothing");
    mf_error err;
    assert_int_equal(mf_model_validate(m, &err), MF_EINPUT);
    assert_non_null(strstr(err.message, "lines.0.ends.end.body: no body named 'nothing'"));
    assert_int_equal(mf_model_derive(m, NULL), MF_OK);
    assert_int_equal(m->line[0].end.attach_kind, MF_ATTACH_HELD);
    assert_int_equal(mf_model_validate(m, &err), MF_EINPUT);
    mf_model_free(m);
}

/* The fuzz target's promise on systems: every prefix of a system file and every byte of it
 * replaced either reads to a model that validates and whose check output reads back, or is
 * refused (mf_model_fuzz_one aborts otherwise). */
static void every_cut_and_changed_system_file_should_keep_the_fuzz_promise(void **state)
{
    (void)state;
    char *text;
    size_t len;
    mf_error err;
    assert_int_equal(mf_model_file_text(mf_test_path("tests/data/model/system_spread.yaml"),
                                        1 << 20, &text, &len, &err),
                     MF_OK);
    int read = 0;
    for (size_t n = 0; n <= len; n = n < len && n + 3 > len ? len : n + 3) {
        assert_int_equal(mf_model_fuzz_one((const uint8_t *)text, n), 0);
        mf_model *m = mf_model_parse(text, n, "cut.yaml", 0, NULL, &err);
        read += m != NULL;
        mf_model_free(m);
    }
    assert_true(read >= 2); /* the whole file, and its cuts after the last line's keys */
    static const char replacements[] = "x0:-[{ ,";
    for (size_t i = 0; i < len; i += 5) {
        char saved = text[i];
        text[i] = replacements[i % (sizeof replacements - 1)];
        assert_int_equal(mf_model_fuzz_one((const uint8_t *)text, len), 0);
        text[i] = saved;
    }
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(spread_mooring_should_attach_each_end_where_the_file_says),
        cmocka_unit_test(moordyn_imports_should_read_and_resolve),
        cmocka_unit_test(set_should_reach_system_keys),
        cmocka_unit_test(numeric_should_find_system_paths),
        cmocka_unit_test(stages_should_move_system_keys_and_check_their_end_state),
        cmocka_unit_test(copy_should_be_deep),
        cmocka_unit_test(check_output_should_read_back_to_the_same_system),
        cmocka_unit_test(one_line_models_should_not_change),
        cmocka_unit_test(reader_should_refuse_what_a_system_does_not_allow),
        cmocka_unit_test(validate_should_refuse_a_broken_system_made_in_code),
        cmocka_unit_test(every_cut_and_changed_system_file_should_keep_the_fuzz_promise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
