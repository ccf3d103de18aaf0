/* The model file (src/model): defaults, every key, each input error with its exact place,
 * --set overrides, the YAML writer's round trip, numeric paths, validate, copy. */
#include "support.h"

#include "model/model.h"
#include "model/schema.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- helpers ----------------------------------------------------------------------------------
 */

static mf_model *parse_sets(const char *text, int nset, const char *const *sets, mf_error *err)
{
    return mf_model_parse(text, strlen(text), "model.yaml", nset, sets, err);
}

static mf_model *parse(const char *text)
{
    mf_error err;
    mf_model *m = parse_sets(text, 0, NULL, &err);
    if (!m) {
        print_error("unexpected error: %s: error: %s\n", err.where, err.message);
        fail();
        abort(); /* fail() does not return; the analyzer does not know it */
    }
    return m;
}

static void expect_message(const mf_error *err, const char *where, const char *fragment)
{
    if (strcmp(err->where, where) != 0 || !strstr(err->message, fragment)) {
        print_error("got      %s: error: %s\nexpected %s: error: ...%s...\n", err->where,
                    err->message, where, fragment);
        fail();
    }
    assert_int_not_equal(err->code, MF_OK);
}

/* Parsing `len` bytes of `text` fails at `where` with a message holding `fragment`. */
static void expect_error_n(const char *text, size_t len, const char *where, const char *fragment)
{
    mf_error err;
    mf_model *m = mf_model_parse(text, len, "model.yaml", 0, NULL, &err);
    if (m) {
        print_error("accepted a model that should fail with '%s'\n", fragment);
        mf_model_free(m);
        fail();
    }
    expect_message(&err, where, fragment);
}

static void expect_error(const char *text, const char *where, const char *fragment)
{
    expect_error_n(text, strlen(text), where, fragment);
}

static void expect_set_error(const char *text, const char *set, const char *where,
                             const char *fragment)
{
    mf_error err;
    const char *sets[] = {set};
    mf_model *m = parse_sets(text, 1, sets, &err);
    if (m) {
        print_error("accepted --set %s that should fail with '%s'\n", set, fragment);
        mf_model_free(m);
        fail();
    }
    expect_message(&err, where, fragment);
}

static void assert_vector(const double got[3], double x, double y, double z)
{
    assert_true(got[0] == x && got[1] == y && got[2] == z);
}

#define MINIMAL "rod: {length: 100, EA: 1.0e7}\n"

/* Every field of two models is the same (doubles bit for bit, up to the sign of zero). */
static void assert_models_equal(const mf_model *a, const mf_model *b)
{
    assert_true((a->title == NULL) == (b->title == NULL));
    if (a->title) assert_string_equal(a->title, b->title);
    assert_true(a->rod.length == b->rod.length && a->rod.EI == b->rod.EI &&
                a->rod.EA == b->rod.EA && a->rod.weight == b->rod.weight);
    assert_int_equal(a->rod.law, b->rod.law);
    assert_int_equal(a->rod.load.n, b->rod.load.n);
    assert_vector(a->rod.load.uniform, b->rod.load.uniform[0], b->rod.load.uniform[1],
                  b->rod.load.uniform[2]);
    for (int i = 0; i < a->rod.load.n; i++) {
        assert_true(a->rod.load.s[i] == b->rod.load.s[i]);
        assert_vector(a->rod.load.value[i], b->rod.load.value[i][0], b->rod.load.value[i][1],
                      b->rod.load.value[i][2]);
    }
    const mf_end *ea[2] = {&a->start, &a->end}, *eb[2] = {&b->start, &b->end};
    for (int k = 0; k < 2; k++) {
        assert_int_equal(ea[k]->has_position, eb[k]->has_position);
        assert_int_equal(ea[k]->has_tangent, eb[k]->has_tangent);
        assert_int_equal(ea[k]->fixed, eb[k]->fixed);
        assert_vector(ea[k]->position, eb[k]->position[0], eb[k]->position[1], eb[k]->position[2]);
        assert_vector(ea[k]->tangent, eb[k]->tangent[0], eb[k]->tangent[1], eb[k]->tangent[2]);
        assert_vector(ea[k]->force, eb[k]->force[0], eb[k]->force[1], eb[k]->force[2]);
    }
    assert_int_equal(a->npoint, b->npoint);
    for (int i = 0; i < a->npoint; i++) {
        assert_true(a->point[i].s == b->point[i].s);
        assert_vector(a->point[i].force, b->point[i].force[0], b->point[i].force[1],
                      b->point[i].force[2]);
    }
    assert_int_equal(a->seabed.present, b->seabed.present);
    assert_true(a->seabed.z == b->seabed.z && a->seabed.stiffness == b->seabed.stiffness &&
                a->seabed.friction == b->seabed.friction);
    const mf_discretization *da = &a->disc, *db = &b->disc;
    assert_int_equal(da->method, db->method);
    assert_int_equal(da->nodes, db->nodes);
    assert_true((da->positions == NULL) == (db->positions == NULL));
    for (int i = 0; da->positions && db->positions && i < da->nodes; i++)
        assert_true(da->positions[i] == db->positions[i]);
    assert_true(da->support == db->support && da->alpha_c == db->alpha_c && da->q == db->q);
    assert_int_equal(da->rbf, db->rbf);
    assert_int_equal(da->polynomial, db->polynomial);
    assert_int_equal(da->gauss, db->gauss);
    assert_int_equal(da->test, db->test);
    assert_int_equal(a->analysis.steps, b->analysis.steps);
    assert_true(a->analysis.tolerance == b->analysis.tolerance);
    assert_int_equal(a->analysis.max_iterations, b->analysis.max_iterations);
    assert_int_equal(a->analysis.initial, b->analysis.initial);
    assert_int_equal(a->nstage, b->nstage);
    for (int k = 0; k < a->nstage; k++) {
        assert_int_equal(a->stage[k].steps, b->stage[k].steps);
        assert_int_equal(a->stage[k].nset, b->stage[k].nset);
        for (int j = 0; j < a->stage[k].nset; j++) {
            const mf_stage_set *sa = &a->stage[k].set[j], *sb = &b->stage[k].set[j];
            assert_string_equal(sa->path, sb->path);
            assert_int_equal(sa->n, sb->n);
            for (int i = 0; i < sa->n; i++)
                assert_true(sa->target[i] == sb->target[i]);
        }
    }
    assert_true((a->output.directory == NULL) == (b->output.directory == NULL));
    if (a->output.directory) assert_string_equal(a->output.directory, b->output.directory);
    assert_int_equal(a->output.samples, b->output.samples);
}

/* The model as mf_model_write_yaml writes it: a malloc'ed string. */
static char *written(const mf_model *m)
{
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len);
    assert_non_null(out);
    assert_int_equal(mf_model_write_yaml(m, out), MF_OK);
    fclose(out);
    return text;
}

/* ---- defaults and every key -------------------------------------------------------------------
 */

static void reader_should_fill_every_default_for_a_minimal_model(void **state)
{
    (void)state;
    mf_model *m = parse(MINIMAL);
    mf_model want;
    mf_model_defaults(&want);
    want.rod.length = 100;
    want.rod.EA = 1.0e7;
    assert_models_equal(m, &want);
    /* the defaults of the brief, one by one */
    assert_null(m->title);
    assert_true(m->rod.EI == 0 && m->rod.weight == 0);
    assert_int_equal(m->rod.law, MF_LAW_HOOKE);
    assert_int_equal(m->rod.load.n, 0);
    assert_vector(m->rod.load.uniform, 0, 0, 0);
    assert_false(m->start.has_position || m->start.has_tangent || m->end.has_position);
    assert_int_equal(m->start.fixed, 0);
    assert_int_equal(m->end.fixed, 0);
    assert_int_equal(m->npoint, 0);
    assert_false(m->seabed.present);
    assert_int_equal(m->disc.method, MF_METHOD_LRPIM);
    assert_int_equal(m->disc.nodes, 21);
    assert_null(m->disc.positions);
    /* The defaults measured in docs/defaults.md. */
    assert_true(m->disc.support == 1.5 && m->disc.q == 1.5);
    assert_true(m->disc.alpha_c == 2.5 && m->disc.gauss == 4);
    assert_int_equal(m->disc.rbf, MF_RBF_MQ);
    assert_int_equal(m->disc.polynomial, 4);
    assert_int_equal(m->disc.test, MF_TEST_HERMITE);
    assert_int_equal(m->analysis.steps, 10);
    assert_true(m->analysis.tolerance == 1e-10);
    assert_int_equal(m->analysis.max_iterations, 30);
    assert_int_equal(m->analysis.initial, MF_INITIAL_AUTO);
    assert_int_equal(m->nstage, 0);
    assert_null(m->output.directory);
    assert_int_equal(m->output.samples, 0);
    assert_string_equal(m->source, "model.yaml");
    assert_int_equal(m->rod.loc.line, 1);
    assert_int_equal(m->rod.loc.col, 6);
    mf_model_free(m);
}

static void reader_should_read_the_contract_example(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m = mf_model_read(mf_test_path("tests/data/model/contract.yaml"), 0, NULL, &err);
    if (!m) {
        print_error("%s: error: %s\n", err.where, err.message);
        fail();
        return; /* fail() does not return; the analyzer does not know it */
    }
    assert_string_equal(m->title, "Catenary between two supports");
    assert_true(m->rod.length == 100 && m->rod.EI == 10 && m->rod.EA == 1e7 &&
                m->rod.weight == 100);
    assert_true(m->start.has_position && m->start.has_tangent && m->end.has_position);
    assert_int_equal(m->start.fixed, MF_FIX_X | MF_FIX_Y | MF_FIX_Z);
    assert_int_equal(m->end.fixed, MF_FIX_X | MF_FIX_Y | MF_FIX_Z);
    assert_vector(m->end.position, 80, 0, 0);
    assert_int_equal(m->npoint, 1);
    assert_true(m->point[0].s == 50);
    assert_vector(m->point[0].force, 0, 0, -500);
    assert_true(m->seabed.present && m->seabed.z == -20 && m->seabed.stiffness == 1e6);
    assert_int_equal(m->disc.gauss, 4);
    assert_int_equal(m->analysis.initial, MF_INITIAL_STRAIGHT);
    assert_int_equal(m->nstage, 1);
    assert_int_equal(m->stage[0].steps, 20);
    assert_int_equal(m->stage[0].nset, 2);
    assert_string_equal(m->stage[0].set[0].path, "ends.end.position");
    assert_int_equal(m->stage[0].set[0].n, 3);
    assert_vector(m->stage[0].set[0].target, 120, 0, 10);
    assert_string_equal(m->stage[0].set[1].path, "rod.length");
    assert_true(m->stage[0].set[1].target[0] == 150);
    assert_string_equal(m->output.directory, "results");
    assert_int_equal(m->output.samples, 101);
    mf_model_free(m);
}

static void reader_should_read_every_key(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m = mf_model_read(mf_test_path("tests/data/model/every_key.yaml"), 0, NULL, &err);
    if (!m) {
        print_error("%s: error: %s\n", err.where, err.message);
        fail();
        return; /* fail() does not return; the analyzer does not know it */
    }
    assert_string_equal(m->title, "Every key: \"quoted\", \xc3\xa9, tab\there");
    assert_true(m->rod.length == 120.5 && m->rod.EI == 2500 && isinf(m->rod.EA) && m->rod.EA > 0 &&
                m->rod.weight == -3.25);
    assert_int_equal(m->rod.law, MF_LAW_GARRETT);
    assert_int_equal(m->rod.load.n, 3);
    assert_true(m->rod.load.s[1] == 60 && m->rod.load.s[2] == 120.5);
    assert_vector(m->rod.load.value[1], 0.5, 0, -2);
    assert_vector(m->start.position, 0, 0, -50);
    assert_int_equal(m->start.fixed, MF_FIX_X | MF_FIX_Z);
    assert_true(m->start.has_tangent);
    mf_assert_close(m->start.tangent[0], 0.6, 1e-15, "tangent x normalized");
    mf_assert_close(m->start.tangent[2], 0.8, 1e-15, "tangent z normalized");
    assert_vector(m->start.force, 0, 7, 0);
    assert_int_equal(m->end.fixed, 0);
    assert_true(m->end.has_position && !m->end.has_tangent);
    assert_vector(m->end.force, 1, 2, 3);
    assert_int_equal(m->npoint, 2);
    assert_true(m->point[1].s == 120.5);
    assert_true(m->seabed.present && m->seabed.z == -60 && m->seabed.stiffness == 2e5 &&
                m->seabed.friction == 0.3);
    assert_int_equal(m->disc.method, MF_METHOD_RPIM);
    assert_int_equal(m->disc.nodes, 6);
    assert_non_null(m->disc.positions);
    assert_true(m->disc.positions[0] == 0 && m->disc.positions[5] == 120.5);
    assert_true(m->disc.support == 3.5 && m->disc.alpha_c == 2);
    assert_int_equal(m->disc.rbf, MF_RBF_TPS);
    assert_true(m->disc.q == 5); /* tps's default, since shape gives no q */
    assert_int_equal(m->disc.polynomial, 2);
    assert_int_equal(m->disc.gauss, 8);
    assert_int_equal(m->disc.test, MF_TEST_QUARTIC);
    assert_int_equal(m->analysis.steps, 25);
    assert_true(m->analysis.tolerance == 1e-8);
    assert_int_equal(m->analysis.max_iterations, 50);
    assert_int_equal(m->analysis.initial, MF_INITIAL_CATENARY);
    assert_int_equal(m->nstage, 2);
    assert_int_equal(m->stage[1].steps, 2);
    assert_string_equal(m->stage[1].set[0].path, "seabed.z");
    assert_true(m->stage[1].set[1].target[0] == 3000);
    assert_int_equal(m->stage[1].loc.line, 47);
    assert_int_equal(m->stage[1].loc.col, 5);
    assert_int_equal(m->stage[1].set[0].loc.line, 49);
    assert_int_equal(m->stage[1].set[0].loc.col, 7);
    assert_string_equal(m->output.directory, "out/every key");
    assert_int_equal(m->output.samples, 101);
    assert_int_equal(m->start.loc.line, 14); /* a block mapping starts at its first key */
    assert_int_equal(m->start.loc.col, 5);
    mf_model_free(m);
}

static void reader_should_accept_every_spelling_of_an_infinite_EA(void **state)
{
    (void)state;
    const char *spellings[] = {".inf", ".Inf", ".INF", "+.inf"};
    for (int i = 0; i < 4; i++) {
        char text[96];
        snprintf(text, sizeof text, "rod: {length: 1, EA: %s}\n", spellings[i]);
        mf_model *m = parse(text);
        assert_true(isinf(m->rod.EA) && m->rod.EA > 0);
        mf_model_free(m);
    }
    expect_error("rod: {length: 1, EA: -.inf}\n", "model.yaml:1:22", "rod.EA must be > 0");
}

static void reader_should_resolve_the_default_q_from_the_rbf(void **state)
{
    (void)state;
    const char *rbf[] = {"mq", "gaussian", "tps", "log"};
    const double q[] = {1.5, 1.5, 5, 6};
    for (int i = 0; i < 4; i++) {
        char text[128];
        snprintf(text, sizeof text, MINIMAL "discretization: {rbf: %s}\n", rbf[i]);
        mf_model *m = parse(text);
        assert_true(m->disc.q == q[i]);
        assert_true(mf_model_default_q(m->disc.rbf) == q[i]);
        mf_model_free(m);
    }
    mf_model *m = parse(MINIMAL "discretization: {rbf: log, shape: {q: 8}}\n");
    assert_true(m->disc.q == 8);
    mf_model_free(m);
}

static void reader_should_take_a_quoted_number_and_a_null_as_absent(void **state)
{
    (void)state;
    mf_model *m =
        parse("rod: {length: \"5\", EA: '1e3', EI: ~, weight: null}\nseabed:\ntitle: 42\n");
    assert_true(m->rod.length == 5 && m->rod.EA == 1000 && m->rod.EI == 0 && m->rod.weight == 0);
    assert_false(m->seabed.present);
    assert_string_equal(m->title, "42");
    mf_model_free(m);
}

static void reader_should_default_fixed_to_xyz_with_a_position(void **state)
{
    (void)state;
    mf_model *m = parse(MINIMAL "ends:\n  start: {position: [0, 0, 0]}\n  end: {tangent: [0, 0, "
                                "-2], force: [1, 2, 3]}\n");
    assert_int_equal(m->start.fixed, MF_FIX_X | MF_FIX_Y | MF_FIX_Z);
    assert_int_equal(m->end.fixed, 0);
    assert_vector(m->end.tangent, 0, 0, -1);
    mf_model_free(m);
}

static void reader_should_follow_an_alias_to_its_anchor(void **state)
{
    (void)state;
    mf_model *m = parse("rod: {length: &L 80, EA: 1}\nends:\n  start: {position: &p [0, 0, 0]}\n"
                        "  end: {position: [*L, 0, 0]}\npoint_loads: [{s: *L, force: *p}]\n");
    assert_vector(m->end.position, 80, 0, 0);
    assert_true(m->point[0].s == 80);
    mf_model_free(m);
}

/* ---- input errors with their places -----------------------------------------------------------
 */

static void reader_should_report_a_yaml_syntax_error_with_its_location(void **state)
{
    (void)state;
    expect_error("rod:\n  length: [1, 2\n", "model.yaml:3:1",
                 "invalid YAML: flow sequence without a closing bracket");
    expect_error("rod:\n  length: 1\n   EA: 2\n", "model.yaml:2:11",
                 "invalid YAML: invalid multiline plain key");
    expect_error("rod:\n\tlength: 1\n", "model.yaml:2:1", "invalid YAML: tab");
}

static void reader_should_print_nothing_on_a_syntax_error(void **state)
{
    (void)state;
    FILE *capture = tmpfile();
    assert_non_null(capture);
    fflush(stderr);
    int saved = dup(2);
    assert_true(saved >= 0 && dup2(fileno(capture), 2) >= 0);
    mf_error err;
    mf_model *m = parse_sets("rod: {length: [1, 2}\n", 0, NULL, &err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    assert_null(m);
    fseek(capture, 0, SEEK_END);
    assert_int_equal(ftell(capture), 0); /* libfyaml printed nothing */
    fclose(capture);
    assert_string_equal(err.where, "model.yaml:1:20");
}

/* libfyaml 0.7.12 gives the wrong text for these (see read.c): refused, with their place. */
static void reader_should_refuse_scalar_forms_that_libfyaml_misreads(void **state)
{
    (void)state;
    expect_error(MINIMAL "title: |\n  two\n  lines\n", "model.yaml:3:1", "a block scalar (| or >)");
    expect_error(MINIMAL "title: >-\n  folded\n", "model.yaml:3:1", "a block scalar (| or >)");
    expect_error(MINIMAL "title: \"two\n  lines\"\n", "model.yaml:2:8",
                 "a text over several lines");
    expect_error(MINIMAL "title: 'blank\r\n\r\n\r\n  lines'\n", "model.yaml:2:8",
                 "a text over several lines");
    expect_error(MINIMAL "title: plain\n  folded\n", "model.yaml:2:8", "a text over several lines");
    expect_error(MINIMAL "title: 'a''''b'\n", "model.yaml:2:8",
                 "'' twice in a row in single quotes");
    mf_model *m = parse(MINIMAL "title: 'it''s ''one'' line'\n");
    assert_string_equal(m->title, "it's 'one' line");
    mf_model_free(m);
    m = parse(MINIMAL "title: \"tab\\there, \\\"quoted\\\", \\u00e9\"\n");
    assert_string_equal(m->title, "tab\there, \"quoted\", \xc3\xa9");
    mf_model_free(m);
}

static void reader_should_reject_a_duplicate_key_at_its_second_occurrence(void **state)
{
    (void)state;
    expect_error("rod:\n  length: 1\n  EA: 2\n  length: 3\n", "model.yaml:4:3",
                 "duplicate key 'length' in rod (first given at 2:3)");
    expect_error(MINIMAL "output: {samples: 2}\noutput: {samples: 3}\n", "model.yaml:3:1",
                 "duplicate key 'output' at the top level");
}

static void reader_should_reject_unknown_key_with_its_location(void **state)
{
    (void)state;
    expect_error("rod:\n  length: 1\n  EA: 2\n  foo: 3\n", "model.yaml:4:3",
                 "unknown key 'foo' in rod");
    expect_error("rod:\n  lenght: 1\n  EA: 2\n", "model.yaml:2:3",
                 "unknown key 'lenght' in rod (did you mean 'length'?)");
    expect_error(MINIMAL "discretisation: {nodes: 3}\n", "model.yaml:2:1",
                 "unknown key 'discretisation' at the top level (did you mean 'discretization'?)");
    expect_error(MINIMAL "ends: {start: {postion: [0, 0, 0]}}\n", "model.yaml:2:16",
                 "unknown key 'postion' in ends.start (did you mean 'position'?)");
}

static void reader_should_reject_a_string_where_a_number_goes(void **state)
{
    (void)state;
    expect_error("rod: {length: abc, EA: 1}\n", "model.yaml:1:15",
                 "rod.length must be a number (got 'abc')");
    expect_error("rod: {length: 'ten', EA: 1}\n", "model.yaml:1:15",
                 "rod.length must be a number (got 'ten')");
    expect_error(MINIMAL "ends: {end: {position: [1, x, 3]}}\n", "model.yaml:2:28",
                 "ends.end.position.1 must be a number (got 'x')");
}

static void reader_should_reject_a_mapping_where_a_list_goes(void **state)
{
    (void)state;
    expect_error(MINIMAL "point_loads: {s: 1, force: [0, 0, 1]}\n", "model.yaml:2:14",
                 "point_loads must be a list of {s, force} or {s, mass, volume} (got a mapping)");
    expect_error(MINIMAL "ends: {end: {position: {x: 1}}}\n", "model.yaml:2:24",
                 "ends.end.position must be a list of 3 numbers (got a mapping)");
    expect_error("rod: [1, 2]\n", "model.yaml:1:6", "rod must be a mapping");
}

static void reader_should_reject_a_vector_of_the_wrong_length(void **state)
{
    (void)state;
    expect_error(MINIMAL "ends:\n  start:\n    position: [0, 0]\n", "model.yaml:4:15",
                 "ends.start.position must be a list of 3 numbers (got a list of 2)");
    expect_error("rod: {length: 1, EA: 1, load: [0, 0, 0, 1]}\n", "model.yaml:1:31",
                 "rod.load must be a list of 3 numbers (got a list of 4)");
}

static void reader_should_reject_a_negative_or_zero_value_where_it_must_be_positive(void **state)
{
    (void)state;
    expect_error("rod:\n  length: 10\n  EA: -5\n", "model.yaml:3:7", "rod.EA must be > 0 (got -5)");
    expect_error("rod: {length: 0, EA: 1}\n", "model.yaml:1:15", "rod.length must be > 0 (got 0)");
    expect_error("rod: {length: 1, EA: 1, EI: -1}\n", "model.yaml:1:29",
                 "rod.EI must be >= 0 (got -1)");
    expect_error(MINIMAL "seabed: {z: 0, stiffness: -1}\n", "model.yaml:2:27",
                 "seabed.stiffness must be > 0 (got -1)");
    expect_error(MINIMAL "seabed: {z: 0, friction: -0.5}\n", "model.yaml:2:26",
                 "seabed.friction must be >= 0 (got -0.5)");
    expect_error(MINIMAL "analysis: {tolerance: 0}\n", "model.yaml:2:23",
                 "analysis.tolerance must be > 0 (got 0)");
    expect_error(MINIMAL "discretization: {support: 1}\n", "model.yaml:2:27",
                 "discretization.support must be > 1");
    expect_error(MINIMAL "analysis: {steps: 0}\n", "model.yaml:2:19",
                 "analysis.steps must be >= 1 (got 0)");
    expect_error(MINIMAL "discretization: {polynomial: 9}\n", "model.yaml:2:30",
                 "discretization.polynomial must be <= 8 (got 9)");
    expect_error(MINIMAL "output: {samples: 1}\n", "model.yaml:2:19",
                 "output.samples must be 0 (none) or >= 2");
}

static void reader_should_reject_nan(void **state)
{
    (void)state;
    expect_error("rod: {length: .nan, EA: 1}\n", "model.yaml:1:15",
                 "rod.length must be finite (got .nan)");
    expect_error("rod: {length: 1, EA: .NaN}\n", "model.yaml:1:22",
                 "rod.EA must be a number or .inf (got .nan)");
}

static void reader_should_reject_infinity_where_only_EA_may_be_infinite(void **state)
{
    (void)state;
    expect_error("rod: {length: .inf, EA: 1}\n", "model.yaml:1:15",
                 "rod.length must be finite (got .inf)");
    expect_error(MINIMAL "seabed: {z: -.inf}\n", "model.yaml:2:13",
                 "seabed.z must be finite (got -.inf)");
}

static void reader_should_reject_an_overflowing_number(void **state)
{
    (void)state;
    expect_error("rod: {length: 1, EA: 1e999}\n", "model.yaml:1:22",
                 "rod.EA is out of range (got 1e999)");
    expect_error("rod: {length: -1e400, EA: 1}\n", "model.yaml:1:15", "rod.length is out of range");
}

static void reader_should_reject_a_non_integer_where_an_integer_goes(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization: {nodes: 2.5}\n", "model.yaml:2:25",
                 "discretization.nodes must be an integer (got 2.5)");
    expect_error(MINIMAL "analysis: {max_iterations: 1e-3}\n", "model.yaml:2:28",
                 "analysis.max_iterations must be an integer (got 1e-3)");
    mf_model *m = parse(MINIMAL "discretization: {nodes: 4.0e1}\n");
    assert_int_equal(m->disc.nodes, 40);
    mf_model_free(m);
}

static void reader_should_reject_a_missing_required_key_at_its_parent(void **state)
{
    (void)state;
    expect_error("title: x\n", "model.yaml:1:1", "missing required key 'rod' at the top level");
    expect_error("title: x\nrod:\n  length: 1\n", "model.yaml:3:3",
                 "missing required key 'EA' in rod");
    expect_error("rod: {EA: 1}\n", "model.yaml:1:6", "missing required key 'length' in rod");
    expect_error(MINIMAL "seabed: {stiffness: 5}\n", "model.yaml:2:9",
                 "missing required key 'z' in seabed");
    expect_error(MINIMAL "point_loads:\n  - s: 1\n", "model.yaml:3:5",
                 "point_loads.0 needs force, or mass and volume (a clump or a buoy)");
    expect_error("rod:\n  length: 1\n  EA:\n", "model.yaml:2:3", "missing required key 'EA' in rod");
}

static void reader_should_reject_fewer_than_two_nodes(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization:\n  nodes: 1\n", "model.yaml:3:10",
                 "discretization.nodes must be >= 2 (got 1)");
    expect_error(MINIMAL "discretization: {positions: [0]}\n", "model.yaml:2:29",
                 "discretization.positions must list 2 nodes at least");
}

static void reader_should_reject_more_nodes_than_memory_allows(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization: {nodes: 20000000}\n", "model.yaml:2:25",
                 "discretization.nodes = 20000000 needs about 250 GB; at most 10000000 nodes");
    expect_error(MINIMAL "discretization: {nodes: 1e12}\n", "model.yaml:2:25",
                 "discretization.nodes = 1e12 needs about");
}

static void reader_should_reject_a_point_load_outside_the_rod(void **state)
{
    (void)state;
    expect_error(MINIMAL
                 "point_loads:\n  - {s: 0, force: [0, 0, 1]}\n  - {s: 100.5, force: [0, 0, 1]}\n",
                 "model.yaml:4:9", "point_loads.1.s = 100.5 is outside the rod [0, 100]");
    expect_error(MINIMAL "point_loads: [{s: -1, force: [0, 0, 1]}]\n", "model.yaml:2:19",
                 "point_loads.0.s = -1 is outside the rod [0, 100]");
}

static void reader_should_reject_a_held_translation_without_a_position(void **state)
{
    (void)state;
    expect_error(MINIMAL "ends:\n  start:\n    fixed: xz\n", "model.yaml:4:12",
                 "ends.start.fixed holds xz but ends.start has no position");
    expect_error(MINIMAL "ends: {end: {fixed: xx, position: [0, 0, 0]}}\n", "model.yaml:2:21",
                 "ends.end.fixed must be none or letters of x, y, z, each at most once (got 'xx')");
}

static void reader_should_reject_a_force_in_a_held_direction(void **state)
{
    (void)state;
    expect_error(
        MINIMAL "ends:\n  end:\n    position: [1, 0, 0]\n    fixed: xy\n    force: [0, 5, 1]\n",
        "model.yaml:6:12", "ends.end.force has 5 along y, which ends.end holds (fixed: xy)");
    mf_model *m =
        parse(MINIMAL "ends: {end: {position: [1, 0, 0], fixed: xy, force: [0, 0, 1]}}\n");
    mf_model_free(m);
}

static void reader_should_reject_a_tangent_of_zero_length(void **state)
{
    (void)state;
    expect_error(MINIMAL "ends:\n  start:\n    tangent: [0, 0, 0]\n", "model.yaml:4:14",
                 "ends.start.tangent must not be zero");
}

static void reader_should_reject_node_positions_that_do_not_span_the_rod(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization: {positions: [0, 50, 99]}\n", "model.yaml:2:37",
                 "discretization.positions must end at rod.length = 100");
    expect_error(MINIMAL "discretization: {positions: [1, 50, 100]}\n", "model.yaml:2:30",
                 "discretization.positions must start at 0");
    expect_error(MINIMAL "discretization: {positions: [0, 50, 50, 100]}\n", "model.yaml:2:37",
                 "discretization.positions must be strictly increasing (50 after 50)");
    expect_error(MINIMAL "discretization: {nodes: 4, positions: [0, 50, 100]}\n", "model.yaml:2:25",
                 "discretization.nodes = 4 disagrees with discretization.positions, which lists 3");
}

static void reader_should_reject_a_bad_load_table(void **state)
{
    (void)state;
    expect_error("rod: {length: 10, EA: 1, load: {s: [0, 10], value: [[0, 0, 1]]}}\n",
                 "model.yaml:1:52", "rod.load.value has 1 row but rod.load.s has 2");
    expect_error(
        "rod: {length: 10, EA: 1, load: {s: [0, 5, 4], value: [[0,0,1], [0,0,1], [0,0,1]]}}\n",
        "model.yaml:1:43", "rod.load.s must be strictly increasing (4 after 5)");
    expect_error("rod: {length: 10, EA: 1, load: {s: [0, 11], value: [[0,0,1], [0,0,1]]}}\n",
                 "model.yaml:1:40", "rod.load.s.1 = 11 is outside the rod [0, 10]");
    expect_error("rod: {length: 10, EA: 1, load: {s: [0, 10]}}\n", "model.yaml:1:32",
                 "missing required key 'value' in rod.load");
}

static void reader_should_reject_a_bad_choice(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization: {method: FEM}\n", "model.yaml:2:26",
                 "discretization.method must be one of lrpim, fem or rpim (got 'FEM')");
    expect_error("rod: {length: 1, EA: 1, stretch_law: [hooke]}\n", "model.yaml:1:38",
                 "rod.stretch_law must be hooke or garrett (got a list of 1)");
}

static void reader_should_reject_an_empty_file(void **state)
{
    (void)state;
    expect_error("", "model.yaml", "empty model file");
    expect_error("# only a comment\n\n", "model.yaml", "empty model file");
    expect_error("---\n...\n", "model.yaml", "empty model file");
}

static void reader_should_reject_a_top_level_that_is_not_a_mapping(void **state)
{
    (void)state;
    expect_error("- rod\n- ends\n", "model.yaml:1:1", "the model must be a mapping");
    expect_error("\n  just text\n", "model.yaml:2:3",
                 "the model must be a mapping of keys such as rod: and ends: (got 'just text')");
}

static void reader_should_reject_a_second_document(void **state)
{
    (void)state;
    expect_error(MINIMAL "---\n" MINIMAL, "model.yaml:2:1", "a second YAML document");
}

static void reader_should_reject_random_bytes(void **state)
{
    (void)state;
    /* A fixed pseudo-random buffer (an LCG): 0xdc 0x04 ... is not UTF-8 from its first byte. */
    unsigned char bytes[4096];
    unsigned long x = 12345;
    for (size_t i = 0; i < sizeof bytes; i++) {
        x = (x * 1103515245ul + 12345ul) & 0x7ffffffful;
        bytes[i] = (unsigned char)(x >> 16);
    }
    expect_error_n((const char *)bytes, sizeof bytes, "model.yaml:1:1",
                   "invalid UTF-8 (byte 0xdc)");
    /* Random printable text with YAML's punctuation: any error, never a crash or a leak. */
    const char alphabet[] = "ab:-[]{},&*!|>'\"%@` #\n\t.0123456789e+rodEAlength";
    char text[512];
    for (int round = 0; round < 500; round++) {
        size_t n = 1 + (size_t)(x % (sizeof text - 1));
        for (size_t i = 0; i < n; i++) {
            x = (x * 1103515245ul + 12345ul) & 0x7ffffffful;
            text[i] = alphabet[(x >> 16) % (sizeof alphabet - 1)];
        }
        mf_error err;
        mf_model *m = mf_model_parse(text, n, "model.yaml", 0, NULL, &err);
        if (!m) assert_true(err.message[0] && strncmp(err.where, "model.yaml", 10) == 0);
        mf_model_free(m);
        assert_int_equal(mf_model_fuzz_one((const uint8_t *)text, n), 0);
    }
}

static void reader_should_reject_invalid_utf8_with_its_line_and_column(void **state)
{
    (void)state;
    expect_error("rod: {length: 1, EA: 1}\ntitle: \"caf\xc3\"\n", "model.yaml:2:12",
                 "invalid UTF-8 (byte 0xc3)");
    /* columns count characters: two 2-byte letters before the bad byte */
    expect_error("title: \xc3\xa9\xc3\xa9\xff\n", "model.yaml:1:10", "invalid UTF-8 (byte 0xff)");
    expect_error("title: \xed\xa0\x80\n", "model.yaml:1:8",
                 "invalid UTF-8 (byte 0xed)"); /* surrogate */
    expect_error("title: \xc0\xaf\n", "model.yaml:1:8", "invalid UTF-8 (byte 0xc0)"); /* overlong */
}

static void reader_should_reject_invalid_utf8_in_a_yaml_directive_line(void **state)
{
    (void)state;
    /* libfyaml 0.7.12 loops forever on this one: it must never see it. */
    expect_error("%YAML 1.2 \xfe\n---\nrod: {length: 1, EA: 1}\n", "model.yaml:1:11",
                 "invalid UTF-8 (byte 0xfe)");
    expect_error("%TAG ! tag:\xe2\x82\n---\n", "model.yaml:1:12", "invalid UTF-8 (byte 0xe2)");
}

static void reader_should_reject_a_nul_byte(void **state)
{
    (void)state;
    const char text[] = "rod: {length: 1,\n EA: 1}\0\n";
    expect_error_n(text, sizeof text - 1, "model.yaml:2:8", "a NUL byte");
    expect_error("title: \"a\\0b\"\n" MINIMAL, "model.yaml:1:8",
                 "title must not hold a NUL character");
}

static void reader_should_reject_deep_nesting(void **state)
{
    (void)state;
    char text[512];
    memset(text, '[', 300);
    memset(text + 300, ']', 200);
    text[500] = 0;
    expect_error(text, "model.yaml:1:65", "the YAML nests deeper than 64 levels");
}

static void reader_should_report_a_file_that_cannot_be_opened(void **state)
{
    (void)state;
    mf_error err;
    assert_null(mf_model_read("/nonexistent/model.yaml", 0, NULL, &err));
    assert_string_equal(err.where, "/nonexistent/model.yaml");
    assert_string_equal(err.message, "cannot open the model file: No such file or directory");
    assert_int_equal(err.code, MF_EIO);
    assert_null(mf_model_read(mf_test_path("tests/data/model"), 0, NULL, &err));
    assert_true(strstr(err.message, "Is a directory") != NULL);
}

/* ---- stages -----------------------------------------------------------------------------------
 */

static void reader_should_reject_a_stage_key_that_is_not_numeric(void **state)
{
    (void)state;
    expect_error(MINIMAL "stages:\n  - steps: 2\n    set: {discretization.nodes: 5}\n",
                 "model.yaml:4:11",
                 "stages.0.set: 'discretization.nodes' is not a key that a stage can move");
    /* an end position is a numeric key only where the model holds the end */
    expect_error(MINIMAL "stages:\n  - steps: 2\n    set: {ends.end.position: [1, 2, 3]}\n",
                 "model.yaml:4:11", "'ends.end.position' is not a key that a stage can move");
    expect_error(MINIMAL "stages: [{steps: 2, set: {point_loads.0.s: 3}}]\n", "model.yaml:2:27",
                 "'point_loads.0.s' is not a key");
}

static void reader_should_reject_a_stage_target_of_the_wrong_count(void **state)
{
    (void)state;
    expect_error(MINIMAL "ends: {end: {position: [0, 0, 0]}}\nstages:\n  - steps: 2\n    set: "
                         "{ends.end.position: 5}\n",
                 "model.yaml:5:30",
                 "stages.0.set.ends.end.position must be a list of 3 numbers (got '5')");
    expect_error(MINIMAL "stages: [{steps: 2, set: {rod.length: [1, 2, 3]}}]\n", "model.yaml:2:39",
                 "stages.0.set.rod.length must be a number (got a list of 3)");
    expect_error(MINIMAL "stages: [{steps: 2, set: {rod.length: 5, rod.length: 6}}]\n",
                 "model.yaml:2:42", "stages.0.set moves rod.length twice");
    expect_error(MINIMAL "stages: [{steps: 0, set: {}}]\n", "model.yaml:2:18",
                 "stages.0.steps must be >= 1");
}

static void reader_should_check_the_model_after_each_stage(void **state)
{
    (void)state;
    expect_error(
        MINIMAL
        "stages:\n  - {steps: 2, set: {rod.EI: 5}}\n  - {steps: 2, set: {rod.length: -1}}\n",
        "model.yaml:4:34", "after stages.1: rod.length must be > 0 (got -1)");
    /* a key the stage does not move breaks the rule at the stage's set */
    expect_error(
        MINIMAL "point_loads: [{s: 80, force: [0, 0, 1]}]\nstages:\n  - steps: 2\n    set:\n"
                "      rod.length: 50\n",
        "model.yaml:6:7", "after stages.0: point_loads.0.s = 80 is outside the rod [0, 50]");
    expect_error("rod: {length: 1, EA: .inf}\nstages: [{steps: 1, set: {rod.EA: 5}}]\n",
                 "model.yaml:2:35", "stages.0.set moves rod.EA from .inf");
    /* graded nodes follow a change of length: their positions scale with it */
    mf_model *m = parse(MINIMAL "discretization: {positions: [0, 30, 100]}\n"
                                "stages: [{steps: 1, set: {rod.length: 9}}]\n");
    assert_non_null(m);
    double L_old = m->rod.length;
    m->rod.length = 9;
    mf_model_scale_positions(m, L_old);
    assert_true(m->disc.positions[0] == 0.0 && m->disc.positions[2] == 9.0);
    mf_assert_close(m->disc.positions[1], 2.7, 1e-15, "scaled inner position");
    mf_model_free(m);
}

static void reader_should_want_enough_nodes_for_the_rpim_polynomial(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization: {nodes: 2}\n", "model.yaml:2:25",
                 "discretization.nodes must be >= 3 for lrpim with discretization.polynomial = 4");
    expect_error(MINIMAL "discretization: {method: rpim, nodes: 4, polynomial: 8}\n",
                 "model.yaml:2:39",
                 "discretization.nodes must be >= 5 for rpim with discretization.polynomial = 8");
    mf_model *m = parse(MINIMAL "discretization: {method: fem, nodes: 2}\n");
    assert_non_null(m); /* the element needs two */
    mf_model_free(m);
}

/* ---- --set ------------------------------------------------------------------------------------
 */

static void set_should_override_an_existing_key(void **state)
{
    (void)state;
    mf_error err;
    const char *sets[] = {"rod.EA=2.5e6", "discretization.nodes=41", "rod.EA=3e6"};
    mf_model *m = parse_sets(MINIMAL "discretization: {nodes: 5}\n", 3, sets, &err);
    assert_non_null(m);
    assert_true(m->rod.EA == 3e6); /* in order: the last wins */
    assert_int_equal(m->disc.nodes, 41);
    mf_model_free(m);
}

static void set_should_add_a_missing_section(void **state)
{
    (void)state;
    mf_error err;
    const char *sets[] = {"output.samples=101", "ends.end.position=[90, 0, 20]", "seabed.z=-5",
                          "title=by --set"};
    mf_model *m = parse_sets(MINIMAL "output:\n", 4, sets, &err);
    assert_non_null(m);
    assert_int_equal(m->output.samples, 101);
    assert_vector(m->end.position, 90, 0, 20);
    assert_int_equal(m->end.fixed, MF_FIX_X | MF_FIX_Y | MF_FIX_Z);
    assert_true(m->seabed.present && m->seabed.z == -5 && m->seabed.stiffness == 1e6);
    assert_string_equal(m->title, "by --set");
    mf_model_free(m);
}

static void set_should_address_a_list_item_by_index(void **state)
{
    (void)state;
    mf_error err;
    const char *text =
        MINIMAL "point_loads:\n  - {s: 10, force: [0, 0, -1]}\n  - {s: 20, force: [0, 0, -2]}\n";
    const char *sets[] = {"point_loads.1.force=[1, 2, 3]", "point_loads.0.s=15",
                          "point_loads.2={s: 30, force: [0, 0, -3]}", "point_loads.2.force.2=-4"};
    mf_model *m = parse_sets(text, 4, sets, &err);
    if (!m) {
        print_error("%s: error: %s\n", err.where, err.message);
        fail();
        return; /* fail() does not return; the analyzer does not know it */
    }
    assert_int_equal(m->npoint, 3);
    assert_true(m->point[0].s == 15);
    assert_vector(m->point[1].force, 1, 2, 3);
    assert_true(m->point[2].s == 30);
    assert_vector(m->point[2].force, 0, 0, -4);
    mf_model_free(m);
    const char *new_list[] = {"point_loads.0.s=5", "point_loads.0.force=[0, 0, -9]"};
    m = parse_sets(MINIMAL, 2, new_list, &err); /* a missing list is made at its index 0 */
    assert_non_null(m);
    assert_int_equal(m->npoint, 1);
    assert_true(m->point[0].s == 5 && m->point[0].force[2] == -9);
    mf_model_free(m);
    expect_set_error(text, "point_loads.3.s=1", "--set point_loads.3.s=1",
                     "point_loads has 2 items: index 3 is past its end (index 2 appends)");
    expect_set_error(text, "point_loads.first.s=1", "--set point_loads.first.s=1",
                     "point_loads is a list: 'first' is not an index");
}

static void set_should_move_a_stage_target(void **state)
{
    (void)state;
    mf_error err;
    const char *sets[] = {"stages.0.set.rod.length=120"};
    mf_model *m =
        parse_sets(MINIMAL "stages: [{steps: 3, set: {rod.length: 110}}]\n", 1, sets, &err);
    assert_non_null(m);
    assert_string_equal(m->stage[0].set[0].path, "rod.length");
    assert_true(m->stage[0].set[0].target[0] == 120);
    mf_model_free(m);
}

static void set_should_reject_an_unknown_key(void **state)
{
    (void)state;
    expect_set_error(MINIMAL, "rod.stiffness=5", "--set rod.stiffness=5",
                     "unknown key 'stiffness' in rod");
    expect_set_error(MINIMAL, "solver.steps=5", "--set solver.steps=5",
                     "unknown key 'solver' at the top level");
    expect_set_error(MINIMAL, "rod.length.x=1", "--set rod.length.x=1",
                     "rod.length is '100', not a mapping or a list: it has no key 'x'");
}

static void set_should_reject_a_bad_value(void **state)
{
    (void)state;
    expect_set_error(MINIMAL, "rod.EA=-5", "--set rod.EA=-5", "rod.EA must be > 0 (got -5)");
    expect_set_error(MINIMAL, "rod.length=abc", "--set rod.length=abc",
                     "rod.length must be a number (got 'abc')");
    expect_set_error(MINIMAL, "ends.end.position=[1, 2]", "--set ends.end.position=[1, 2]",
                     "ends.end.position must be a list of 3 numbers (got a list of 2)");
    expect_set_error(MINIMAL, "rod.EA=[1,", "--set rod.EA=[1,", "invalid YAML in the value");
    expect_set_error(MINIMAL, "rod.EA=", "--set rod.EA=", "the value after '=' is empty");
    expect_set_error(MINIMAL, "title=\xff", "--set title=?",
                     "the value is not valid UTF-8 (byte 0xff at column 1)");
    expect_set_error(MINIMAL, "title=%YAML 1.2\xfe", "--set title=%YAML 1.2?", "not valid UTF-8");
}

static void set_should_reject_a_malformed_key_value(void **state)
{
    (void)state;
    expect_set_error(MINIMAL, "rod.EA", "--set rod.EA", "--set takes KEY=VALUE");
    expect_set_error(MINIMAL, "=5", "--set =5", "--set takes KEY=VALUE");
    expect_set_error(MINIMAL, "rod..EA=5", "--set rod..EA=5",
                     "'rod..EA' is not a dotted key: it has an empty part");
    expect_set_error(MINIMAL, "rod.=5", "--set rod.=5", "is not a dotted key");
}

/* ---- writer, numeric keys, validate, copy -----------------------------------------------------
 */

static void writer_should_write_a_model_that_reads_back_the_same(void **state)
{
    (void)state;
    const char *files[] = {"tests/data/model/contract.yaml", "tests/data/model/every_key.yaml"};
    for (int i = 0; i < 2; i++) {
        mf_error err;
        mf_model *m = mf_model_read(mf_test_path(files[i]), 0, NULL, &err);
        assert_non_null(m);
        char *text = written(m);
        mf_model *back = parse_sets(text, 0, NULL, &err);
        if (!back) print_error("%s\n%s: error: %s\n", text, err.where, err.message);
        assert_non_null(back);
        assert_models_equal(m, back);
        char *again = written(back);
        assert_string_equal(text, again);
        free(again);
        free(text);
        mf_model_free(back);
        mf_model_free(m);
    }
}

static void writer_should_write_every_default_and_exact_numbers(void **state)
{
    (void)state;
    mf_model *m =
        parse("rod: {length: 0.1, EA: .inf, EI: 1e-300, weight: 2.2250738585072014e-308}\n"
              "title: \"tab\\t, quote\\\", line\\n, \\u0085, \\u2028 end\"\n"
              "ends: {start: {position: [0, 0, 0], tangent: [1, 1, 1]}}\n");
    char *text = written(m);
    const char *expected[] = {"title: \"tab\\t, quote\\\", line\\n, \\u0085, \\u2028 end\"\n",
                              "  length: 0.1\n",
                              "  EA: .inf\n",
                              "  EI: 1e-300\n",
                              "  stretch_law: hooke\n",
                              "  load: [0, 0, 0]\n",
                              "    fixed: xyz\n",
                              "    fixed: none\n",
                              "point_loads: []\n",
                              "  method: lrpim\n",
                              "  nodes: 21\n",
                              "  support: 1.5\n",
                              "  rbf: mq\n",
                              "  shape: {alpha_c: 2.5, q: 1.5}\n",
                              "  polynomial: 4\n",
                              "  gauss: 4\n",
                              "  test: hermite\n",
                              "  steps: 10\n",
                              "  tolerance: 1e-10\n",
                              "  # max_iterations: 30 (the default;",
                              "  initial: auto\n",
                              "stages: []\n",
                              "  samples: 0\n"};
    for (size_t i = 0; i < sizeof expected / sizeof expected[0]; i++) {
        if (!strstr(text, expected[i])) {
            print_error("missing %s in\n%s\n", expected[i], text);
            fail();
        }
    }
    mf_error err;
    mf_model *back = parse_sets(text, 0, NULL, &err);
    assert_non_null(back);
    assert_models_equal(m, back); /* the normalized tangent reads back to the same bits */
    free(text);
    mf_model_free(back);
    mf_model_free(m);
}

static void numeric_should_address_every_numeric_key(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m = mf_model_read(mf_test_path("tests/data/model/contract.yaml"), 0, NULL, &err);
    assert_non_null(m);
    struct {
        const char *path;
        double *address;
        int count;
    } keys[] = {{"rod.length", &m->rod.length, 1},
                {"rod.EI", &m->rod.EI, 1},
                {"rod.EA", &m->rod.EA, 1},
                {"rod.weight", &m->rod.weight, 1},
                {"rod.load", m->rod.load.uniform, 3},
                {"ends.start.position", m->start.position, 3},
                {"ends.start.tangent", m->start.tangent, 3},
                {"ends.start.force", m->start.force, 3},
                {"ends.end.position", m->end.position, 3},
                {"ends.end.force", m->end.force, 3},
                {"seabed.z", &m->seabed.z, 1},
                {"seabed.stiffness", &m->seabed.stiffness, 1},
                {"seabed.friction", &m->seabed.friction, 1},
                {"point_loads.0.s", &m->point[0].s, 1},
                {"point_loads.0.force", m->point[0].force, 3}};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        int count = -1;
        assert_ptr_equal(mf_model_numeric(m, keys[i].path, &count), keys[i].address);
        assert_int_equal(count, keys[i].count);
    }
    const char *not_numeric[] = {"rod",
                                 "rod.length.x",
                                 "ends.end.tangent",
                                 "point_loads.1.s",
                                 "point_loads.00.s",
                                 "point_loads.0",
                                 "discretization.nodes",
                                 "analysis.tolerance",
                                 "title",
                                 ""};
    for (size_t i = 0; i < sizeof not_numeric / sizeof not_numeric[0]; i++) {
        int count = -1;
        assert_null(mf_model_numeric(m, not_numeric[i], &count));
        assert_int_equal(count, 0);
    }
    mf_model_free(m);
    m = parse("rod: {length: 1, EA: 1, load: {s: [0, 1], value: [[0, 0, 1], [0, 0, 1]]}}\n");
    assert_null(mf_model_numeric(m, "rod.load", NULL)); /* a table is not a numeric key */
    assert_null(mf_model_numeric(m, "seabed.z", NULL)); /* no seabed */
    mf_model_free(m);
}

static void validate_should_apply_the_rules_to_a_changed_model(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m = parse(
        MINIMAL "point_loads: [{s: 60, force: [0, 0, 1]}]\nends: {start: {position: [0, 0, 0]}}\n");
    assert_int_equal(mf_model_validate(m, &err), MF_OK);
    *mf_model_numeric(m, "rod.length", NULL) = 50;
    assert_int_equal(mf_model_validate(m, &err), MF_EINPUT);
    expect_message(&err, "model.yaml", "point_loads.0.s = 60 is outside the rod [0, 50]");
    m->rod.length = 100;
    m->start.force[2] = NAN;
    assert_int_equal(mf_model_validate(m, &err), MF_EINPUT);
    expect_message(&err, "model.yaml", "ends.start.force.2 must be finite (got .nan)");
    m->start.force[2] = 1;
    assert_int_equal(mf_model_validate(m, &err), MF_EINPUT);
    expect_message(&err, "model.yaml", "ends.start.force has 1 along z");
    m->start.force[2] = 0;
    m->rod.EA = INFINITY;
    assert_int_equal(mf_model_validate(m, &err), MF_OK);
    mf_model_free(m);
}

static void copy_should_be_deep(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m = mf_model_read(mf_test_path("tests/data/model/every_key.yaml"), 0, NULL, &err);
    assert_non_null(m);
    mf_model *c = mf_model_copy(m);
    assert_non_null(c);
    assert_models_equal(m, c);
    assert_ptr_not_equal(c->title, m->title);
    assert_ptr_not_equal(c->disc.positions, m->disc.positions);
    assert_ptr_not_equal(c->stage[0].set[0].target, m->stage[0].set[0].target);
    c->stage[0].set[0].target[0] = -1;
    c->rod.load.s[1] = 1;
    c->point[0].force[2] = 9;
    assert_true(m->stage[0].set[0].target[0] == 110 && m->rod.load.s[1] == 60 &&
                m->point[0].force[2] == -500);
    assert_string_equal(c->source, m->source);
    mf_model_free(c);
    mf_model_free(m);
    mf_model_free(NULL);
    assert_null(mf_model_copy(NULL));
}

static void reader_should_refuse_kernels_that_make_the_moment_matrix_singular(void **state)
{
    (void)state;
    expect_error(MINIMAL "discretization: {shape: {q: 1}}\n", "model.yaml:2:29",
                 "whole number for mq");
    expect_error(MINIMAL "discretization: {shape: {q: 2.0}}\n", "model.yaml:2:29",
                 "whole number for mq");
    expect_error(MINIMAL "discretization: {rbf: tps, shape: {q: 6}}\n", "model.yaml:2:39",
                 "even number for tps");
    expect_error(MINIMAL "discretization: {rbf: log, shape: {q: 3.5}}\n", "model.yaml:2:39",
                 "must be > 4 for log");
    mf_model *m = parse(MINIMAL "discretization: {shape: {q: 0.98}}\n");
    assert_true(m->disc.q == 0.98);
    mf_model_free(m);
}

/* ---- the key table is the one source ----------------------------------------------------------
 */

/* every_key.yaml with the two keys it leaves out (as tests/cli/model_format.sh does); the keys
 * that exclude its own (rod.segments, a clump of mass and volume) are in the two others. */
static const char *const every_key_sets[] = {
    "attachments.0={s: 50, position: [40, 0, -20], fixed: xz}", "ends.end.tangent=[1, 0, 0]"};
static const char *const every_key_files[] = {"tests/data/model/every_key.yaml",
                                              "tests/data/model/every_key_segments.yaml",
                                              "tests/data/model/every_key_weight.yaml",
                                              "tests/data/model/system_every_key.yaml",
                                              "tests/data/model/system_every_key_held.yaml",
                                              "tests/data/model/system_every_key_weight.yaml"};
#define EVERY_KEY_FILES 6

static mf_model *every_key_file_model(int file, int nextra, const char *extra, mf_error *err)
{
    const char *sets[3] = {every_key_sets[0], every_key_sets[1], extra};
    if (file > 0) return mf_model_read(mf_test_path(every_key_files[file]), nextra, &sets[2], err);
    return mf_model_read(mf_test_path(every_key_files[0]), 2 + nextra, sets, err);
}

/* A key whose value is written as a comment only (what a segment's keys derive). */
static int written_as_comment(const char *pattern)
{
    size_t n = strlen(pattern), k = strlen("rod.segments.*.derived");
    return n >= k && strcmp(pattern + n - k, "rod.segments.*.derived") == 0; /* lines.*. too */
}

/* A key of a line end that only a line of a system has (ends.start.point: a one-line model
 * refuses it; lines.*.ends.start.point is in the system files). */
static int system_line_only(const char *pattern)
{
    const char *last = strrchr(pattern, '.');
    return strncmp(pattern, "ends.", 5) == 0 && last &&
           (strcmp(last, ".point") == 0 || strcmp(last, ".body") == 0 ||
            strcmp(last, ".offset") == 0);
}

typedef struct {
    char pattern[320][160];
    const mf_key *key[320];
    int n;
} key_list;

static void collect_key(void *ctx, const char *pattern, const mf_key *k)
{
    key_list *list = ctx;
    assert_true(list->n < 320);
    snprintf(list->pattern[list->n], sizeof list->pattern[0], "%s", pattern);
    list->key[list->n++] = k;
}

/* A pattern's first item: "point_loads.*.force" -> "point_loads.0.force". */
static void first_item(const char *pattern, char *path, size_t size)
{
    size_t k = 0;
    for (const char *c = pattern; *c && k + 1 < size; c++)
        path[k++] = (char)(*c == '*' ? '0' : *c);
    path[k] = 0;
}

static int is_leaf(const mf_key *k)
{
    return k->kind != MF_KEY_SECTION && k->kind != MF_KEY_LIST && k->kind != MF_KEY_MAP;
}

static void table_should_name_every_key_once_with_its_dotted_pattern(void **state)
{
    (void)state;
    key_list keys = {.n = 0};
    int n = mf_schema_each(collect_key, &keys);
    assert_int_equal(n, keys.n);
    assert_true(n >= 40);
    for (int i = 0; i < keys.n; i++)
        for (int j = 0; j < i; j++)
            assert_string_not_equal(keys.pattern[i], keys.pattern[j]);
    const char *expected[] = {
        "rod.length",          "ends.start.tangent",     "point_loads.*.force",
        "attachments.*.fixed", "discretization.shape.q", "stages.*.set",
        "output.samples"};
    for (size_t e = 0; e < sizeof expected / sizeof expected[0]; e++) {
        int found = 0;
        for (int i = 0; i < keys.n; i++)
            found |= strcmp(keys.pattern[i], expected[e]) == 0;
        if (!found) print_error("the table has no key %s\n", expected[e]);
        assert_true(found);
    }
    /* mf_schema_find walks the same table: list items by index, a stage's set takes dotted keys. */
    assert_ptr_equal(mf_schema_find("stages.3.set", 12)->hooks, &mf_hooks_stage_set);
    assert_true(mf_schema_find("stages.3.set", 12)->flags & MF_KEY_DOTTED);
    assert_int_equal(mf_schema_find("point_loads.12.force", 20)->kind, MF_KEY_VECTOR3);
    assert_null(mf_schema_find("point_loads.x.force", 19));
    assert_null(mf_schema_find("point_loads.01.force", 20));
    assert_null(mf_schema_find("point_loads.0", 13));
    assert_null(mf_schema_find("rod.length.x", 12));
}

/* The check output of every_key.yaml holds every key of the table, and each value written there,
 * given back with --set, reads to the same model: the reader, the writer and --set share one
 * table. */
static void every_table_key_should_be_accepted_by_set_and_appear_in_check_output(void **state)
{
    (void)state;
    mf_error err;
    mf_model *m[EVERY_KEY_FILES];
    char *text[EVERY_KEY_FILES];
    struct fy_document *doc[EVERY_KEY_FILES];
    for (int f = 0; f < EVERY_KEY_FILES; f++) {
        m[f] = every_key_file_model(f, 0, NULL, &err);
        if (!m[f]) print_error("%s: error: %s\n", err.where, err.message);
        assert_non_null(m[f]);
        text[f] = written(m[f]);
        doc[f] = fy_document_build_from_string(NULL, text[f], FY_NT);
        assert_non_null(doc[f]);
    }
    key_list keys = {.n = 0};
    mf_schema_each(collect_key, &keys);
    int tried = 0;
    for (int i = 0; i < keys.n; i++) {
        char path[160], pointer[170], set[400];
        if (written_as_comment(keys.pattern[i]) || system_line_only(keys.pattern[i])) continue;
        first_item(keys.pattern[i], path, sizeof path);
        size_t k = 0;
        pointer[k++] = '/';
        for (const char *c = path; *c && k + 1 < sizeof pointer; c++)
            pointer[k++] = (char)(*c == '.' ? '/' : *c);
        pointer[k] = 0;
        struct fy_node *node = NULL;
        int f = 0;
        for (; f < EVERY_KEY_FILES && !node; f++)
            node = fy_node_by_path(fy_document_root(doc[f]), pointer, FY_NT, 0);
        f--;
        if (!node) print_error("no check output has %s:\n%s\n", path, text[0]);
        assert_non_null(node);
        if (!is_leaf(keys.key[i])) continue;
        char *value = fy_emit_node_to_string(node, FYECF_MODE_FLOW_ONELINE);
        assert_non_null(value);
        snprintf(set, sizeof set, "%s=%s", path, value);
        free(value);
        mf_model *again = every_key_file_model(f, 1, set, &err);
        if (!again) print_error("--set %s: %s: error: %s\n", set, err.where, err.message);
        assert_non_null(again);
        char *text_again = written(again);
        assert_string_equal(text[f], text_again);
        free(text_again);
        mf_model_free(again);
        tried++;
    }
    assert_true(tried >= 30);
    for (int f = 0; f < EVERY_KEY_FILES; f++) {
        fy_document_destroy(doc[f]);
        free(text[f]);
        mf_model_free(m[f]);
    }
}

/* Every key a stage may move is found by mf_model_numeric at its value, with the count of its
 * kind, and a stage that moves it to where it is reads; every other key is not numeric. */
static void every_stage_key_should_round_trip_through_mf_model_numeric(void **state)
{
    (void)state;
    mf_error err;
    mf_model *models[EVERY_KEY_FILES];
    for (int f = 0; f < EVERY_KEY_FILES; f++) {
        models[f] = every_key_file_model(f, 0, NULL, &err);
        assert_non_null(models[f]);
    }
    key_list keys = {.n = 0};
    mf_schema_each(collect_key, &keys);
    int moved = 0;
    for (int i = 0; i < keys.n; i++) {
        char path[160], set[400], target[200] = "";
        const mf_key *k = keys.key[i];
        first_item(keys.pattern[i], path, sizeof path);
        int count = -1, f = 0;
        double *x = NULL;
        for (; f < EVERY_KEY_FILES && !x; f++) {
            /* A stage pays out the last segment only: that item's length is the stage key. */
            if (strcmp(keys.pattern[i], "rod.segments.*.length") == 0 && models[f]->rod.nseg > 0)
                snprintf(path, sizeof path, "rod.segments.%d.length", models[f]->rod.nseg - 1);
            x = mf_model_numeric(models[f], path, &count);
        }
        mf_model *m = models[f - 1];
        if (!(k->flags & MF_KEY_STAGE)) {
            assert_null(x);
            assert_int_equal(count, 0);
            continue;
        }
        if (k->kind == MF_KEY_CUSTOM && !x) continue; /* rod.load: a table here */
        assert_non_null(x);
        if (!isfinite(x[0])) continue; /* rod.EA = .inf: a stage moves from a finite value */
        /* a body's position and force: six numbers */
        assert_int_equal(count, k->kind == MF_KEY_NUMBER           ? 1
                                : strncmp(path, "bodies.", 7) == 0 ? 6
                                                                   : 3);
        if (k->kind != MF_KEY_CUSTOM) assert_ptr_equal(x, mf_schema_value(m, path, NULL));
        for (int j = 0; j < count; j++)
            snprintf(target + strlen(target), sizeof target - strlen(target), "%s%.17g",
                     j           ? ", "
                     : count > 1 ? "["
                                 : "",
                     x[j]);
        snprintf(set, sizeof set, "stages.0.set.%s=%s%s", path, target, count > 1 ? "]" : "");
        mf_model *staged = every_key_file_model(f - 1, 1, set, &err);
        if (!staged) print_error("--set %s: %s: error: %s\n", set, err.where, err.message);
        assert_non_null(staged);
        const mf_stage *st = &staged->stage[0];
        int found = 0;
        for (int j = 0; j < st->nset; j++)
            if (strcmp(st->set[j].path, path) == 0) {
                found = 1;
                assert_int_equal(st->set[j].n, count);
                for (int c = 0; c < count; c++)
                    assert_true(st->set[j].target[c] == x[c]);
            }
        assert_true(found);
        mf_model_free(staged);
        moved++;
    }
    assert_true(moved >= 15);
    for (int f = 0; f < EVERY_KEY_FILES; f++)
        mf_model_free(models[f]);
}

/* mf_model_defaults is the table's defaults, and those are the documented ones; a file that
 * gives only the required keys reads to exactly them. */
static void table_defaults_should_equal_mf_model_defaults(void **state)
{
    (void)state;
    mf_model from_table, defaults;
    memset(&from_table, 0, sizeof from_table);
    mf_schema_defaults(&mf_model_schema, &from_table);
    /* A line without rod.segments: its one-segment EI and weight are there, at their defaults. */
    from_table.rod.has_EI = from_table.rod.has_weight = 1;
    mf_model_defaults(&defaults);
    assert_memory_equal(&from_table, &defaults, sizeof defaults);
    struct {
        const char *path;
        double value;
    } documented[] = {{"rod.EI", 0},
                      {"rod.weight", 0},
                      {"discretization.support", 1.5},
                      {"discretization.shape.alpha_c", 2.5},
                      {"discretization.shape.q", 1.5},
                      {"analysis.tolerance", 1e-10}};
    for (size_t i = 0; i < sizeof documented / sizeof documented[0]; i++) {
        const mf_key *k;
        double *v = mf_schema_value(&defaults, documented[i].path, &k);
        assert_non_null(v);
        assert_true(*v == documented[i].value && k->def == documented[i].value);
    }
    const mf_key *k;
    int *nodes = mf_schema_value(&defaults, "discretization.nodes", &k);
    assert_int_equal(*nodes, 21);
    assert_int_equal(k->lo, 2);
    assert_null(mf_schema_value(&defaults, "seabed.stiffness", NULL)); /* no seabed */
    defaults.rod.length = 100;
    defaults.rod.EA = 1.0e7;
    defaults.rod.has_length = defaults.rod.has_EA = 1; /* given by MINIMAL */
    mf_model *m = parse(MINIMAL);
    char *a = written(m), *b = written(&defaults);
    assert_string_equal(a, b);
    free(a);
    free(b);
    mf_model_free(m);
}

static void file_text_should_read_a_file_whole_within_its_limit(void **state)
{
    (void)state;
    char path[] = "/tmp/mfrod_file_text_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char body[] = "rod: {length: 100, EA: 1.0e7}\n";
    assert_int_equal(write(fd, body, sizeof body - 1), (ssize_t)(sizeof body - 1));
    close(fd);
    char *text = NULL;
    size_t len = 0;
    mf_error err;
    assert_int_equal(mf_model_file_text(path, 1024, &text, &len, &err), MF_OK);
    assert_int_equal(len, sizeof body - 1);
    assert_string_equal(text, body); /* NUL-terminated */
    free(text);
    assert_int_equal(mf_model_file_text(path, 16, &text, &len, &err), MF_EINPUT);
    assert_null(text);
    assert_true(strstr(err.message, "larger than") != NULL);
    unlink(path);
    assert_int_equal(mf_model_file_text(path, 1024, &text, &len, &err), MF_EIO);
    assert_string_equal(err.where, path);
    assert_true(strstr(err.message, "cannot open the model file") != NULL);
}

/* A named mapping (as `points` of a system will be): one MAP row with a sub-table, and the
 * generic walks read, place, check, address, write, copy and free it. */
typedef struct {
    char *name;
    double position[3];
    int has_mass;
    double mass;
} test_point;

typedef struct {
    int npoint;
    test_point *point;
    double gravity;
} test_system;

static const mf_key test_point_keys[] = {{.name = "position",
                                          .kind = MF_KEY_VECTOR3,
                                          .offset = offsetof(test_point, position),
                                          .flags = MF_KEY_REQUIRED | MF_KEY_STAGE},
                                         {.name = "mass",
                                          .kind = MF_KEY_NUMBER,
                                          .offset = offsetof(test_point, mass),
                                          .present = offsetof(test_point, has_mass) + 1,
                                          .range = MF_RANGE_NONNEGATIVE}};
static const mf_schema test_point_schema = {.what = "{position, mass}",
                                            .keys = test_point_keys,
                                            .nkeys = 2,
                                            .size = sizeof(test_point),
                                            .name_offset = offsetof(test_point, name) + 1};
static const mf_key test_system_keys[] = {{.name = "points",
                                           .kind = MF_KEY_MAP,
                                           .offset = offsetof(test_system, point),
                                           .count = offsetof(test_system, npoint),
                                           .what = "{position, mass}",
                                           .sub = &test_point_schema},
                                          {.name = "gravity",
                                           .kind = MF_KEY_NUMBER,
                                           .offset = offsetof(test_system, gravity),
                                           .range = MF_RANGE_POSITIVE,
                                           .def = 9.80665}};
static const mf_schema test_system_schema = {
    .keys = test_system_keys, .nkeys = 2, .size = sizeof(test_system)};

static int parse_system(const char *text, test_system *sys, mf_error *err)
{
    memset(sys, 0, sizeof *sys);
    mf_schema_defaults(&test_system_schema, sys);
    return mf_schema_parse(&test_system_schema, text, strlen(text), "model.yaml", sys, err);
}

static void a_named_mapping_should_be_one_table_row(void **state)
{
    (void)state;
    test_system sys, copy;
    mf_error err;
    const char *text = "points:\n"
                       "  anchor1: {position: [-800, 0, -200]}\n"
                       "  \"buoy 2\": {position: [-300, 0, -100], mass: 500}\n";
    if (parse_system(text, &sys, &err)) print_error("%s: error: %s\n", err.where, err.message);
    assert_int_equal(sys.npoint, 2);
    assert_string_equal(sys.point[0].name, "anchor1");
    assert_string_equal(sys.point[1].name, "buoy 2");
    assert_false(sys.point[0].has_mass);
    assert_true(sys.point[1].has_mass && sys.point[1].mass == 500);
    assert_true(sys.gravity == 9.80665);
    const mf_key *k;
    assert_ptr_equal(mf_schema_at(&test_system_schema, &sys, "points.buoy 2.position", &k),
                     sys.point[1].position);
    assert_true(k->flags & MF_KEY_STAGE);
    assert_null(mf_schema_at(&test_system_schema, &sys, "points.anchor1.mass", NULL));
    assert_null(mf_schema_at(&test_system_schema, &sys, "points.nobody.position", NULL));

    char *out = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&out, &len);
    mf_schema_write(f, &test_system_schema, &sys, 0);
    fclose(f);
    assert_string_equal(out, "points:\n"
                             "  anchor1:\n"
                             "    position: [-800, 0, -200]\n"
                             "  \"buoy 2\":\n"
                             "    position: [-300, 0, -100]\n"
                             "    mass: 500\n"
                             "gravity: 9.80665\n");
    test_system back;
    assert_int_equal(parse_system(out, &back, &err), MF_OK);
    assert_int_equal(back.npoint, 2);
    assert_string_equal(back.point[1].name, "buoy 2");
    mf_schema_free(&test_system_schema, &back);
    free(out);

    int failed = 0;
    copy = sys;
    mf_schema_copy(&test_system_schema, &copy, &sys, &failed);
    assert_false(failed);
    assert_ptr_not_equal(copy.point, sys.point);
    assert_ptr_not_equal(copy.point[0].name, sys.point[0].name);
    assert_string_equal(copy.point[0].name, "anchor1");
    mf_schema_free(&test_system_schema, &copy);
    mf_schema_free(&test_system_schema, &sys);

    struct {
        const char *text, *where, *fragment;
    } bad[] = {
        {"points:\n  a: {position: [0, 0, 0]}\n  a: {position: [1, 0, 0]}\n", "model.yaml:3:3",
         "duplicate name 'a' in points"},
        {"points:\n  a.b: {position: [0, 0, 0]}\n", "model.yaml:2:3",
         "a name in points must not be empty or hold '.'"},
        {"points:\n  a: {position: [0, 0, 0], mas: 1}\n", "model.yaml:2:28",
         "unknown key 'mas' in points.a (did you mean 'mass'?)"},
        {"points:\n  a: {mass: 1}\n", "model.yaml:2:6",
         "missing required key 'position' in points.a"},
        {"points:\n  a:\n", "model.yaml:2:3",
         "points.a must be a mapping {position, mass} (got null)"},
        {"points:\n  a: {position: [0, 0, 0], mass: -1}\n", "model.yaml:2:34",
         "points.a.mass must be >= 0 (got -1)"},
        {"points: [1, 2]\n", "model.yaml:1:9",
         "points must be a mapping of names to {position, mass} (got a list of 2)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_not_equal(parse_system(bad[i].text, &sys, &err), MF_OK);
        expect_message(&err, bad[i].where, bad[i].fragment);
        mf_schema_free(&test_system_schema, &sys);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reader_should_refuse_kernels_that_make_the_moment_matrix_singular),
        cmocka_unit_test(reader_should_fill_every_default_for_a_minimal_model),
        cmocka_unit_test(table_should_name_every_key_once_with_its_dotted_pattern),
        cmocka_unit_test(every_table_key_should_be_accepted_by_set_and_appear_in_check_output),
        cmocka_unit_test(every_stage_key_should_round_trip_through_mf_model_numeric),
        cmocka_unit_test(table_defaults_should_equal_mf_model_defaults),
        cmocka_unit_test(file_text_should_read_a_file_whole_within_its_limit),
        cmocka_unit_test(a_named_mapping_should_be_one_table_row),
        cmocka_unit_test(reader_should_read_the_contract_example),
        cmocka_unit_test(reader_should_read_every_key),
        cmocka_unit_test(reader_should_accept_every_spelling_of_an_infinite_EA),
        cmocka_unit_test(reader_should_resolve_the_default_q_from_the_rbf),
        cmocka_unit_test(reader_should_take_a_quoted_number_and_a_null_as_absent),
        cmocka_unit_test(reader_should_default_fixed_to_xyz_with_a_position),
        cmocka_unit_test(reader_should_follow_an_alias_to_its_anchor),
        cmocka_unit_test(reader_should_report_a_yaml_syntax_error_with_its_location),
        cmocka_unit_test(reader_should_print_nothing_on_a_syntax_error),
        cmocka_unit_test(reader_should_refuse_scalar_forms_that_libfyaml_misreads),
        cmocka_unit_test(reader_should_reject_a_duplicate_key_at_its_second_occurrence),
        cmocka_unit_test(reader_should_reject_unknown_key_with_its_location),
        cmocka_unit_test(reader_should_reject_a_string_where_a_number_goes),
        cmocka_unit_test(reader_should_reject_a_mapping_where_a_list_goes),
        cmocka_unit_test(reader_should_reject_a_vector_of_the_wrong_length),
        cmocka_unit_test(reader_should_reject_a_negative_or_zero_value_where_it_must_be_positive),
        cmocka_unit_test(reader_should_reject_nan),
        cmocka_unit_test(reader_should_reject_infinity_where_only_EA_may_be_infinite),
        cmocka_unit_test(reader_should_reject_an_overflowing_number),
        cmocka_unit_test(reader_should_reject_a_non_integer_where_an_integer_goes),
        cmocka_unit_test(reader_should_reject_a_missing_required_key_at_its_parent),
        cmocka_unit_test(reader_should_reject_fewer_than_two_nodes),
        cmocka_unit_test(reader_should_reject_more_nodes_than_memory_allows),
        cmocka_unit_test(reader_should_reject_a_point_load_outside_the_rod),
        cmocka_unit_test(reader_should_reject_a_held_translation_without_a_position),
        cmocka_unit_test(reader_should_reject_a_force_in_a_held_direction),
        cmocka_unit_test(reader_should_reject_a_tangent_of_zero_length),
        cmocka_unit_test(reader_should_reject_node_positions_that_do_not_span_the_rod),
        cmocka_unit_test(reader_should_reject_a_bad_load_table),
        cmocka_unit_test(reader_should_reject_a_bad_choice),
        cmocka_unit_test(reader_should_reject_an_empty_file),
        cmocka_unit_test(reader_should_reject_a_top_level_that_is_not_a_mapping),
        cmocka_unit_test(reader_should_reject_a_second_document),
        cmocka_unit_test(reader_should_reject_random_bytes),
        cmocka_unit_test(reader_should_reject_invalid_utf8_with_its_line_and_column),
        cmocka_unit_test(reader_should_reject_invalid_utf8_in_a_yaml_directive_line),
        cmocka_unit_test(reader_should_reject_a_nul_byte),
        cmocka_unit_test(reader_should_reject_deep_nesting),
        cmocka_unit_test(reader_should_report_a_file_that_cannot_be_opened),
        cmocka_unit_test(reader_should_reject_a_stage_key_that_is_not_numeric),
        cmocka_unit_test(reader_should_reject_a_stage_target_of_the_wrong_count),
        cmocka_unit_test(reader_should_check_the_model_after_each_stage),
        cmocka_unit_test(reader_should_want_enough_nodes_for_the_rpim_polynomial),
        cmocka_unit_test(set_should_override_an_existing_key),
        cmocka_unit_test(set_should_add_a_missing_section),
        cmocka_unit_test(set_should_address_a_list_item_by_index),
        cmocka_unit_test(set_should_move_a_stage_target),
        cmocka_unit_test(set_should_reject_an_unknown_key),
        cmocka_unit_test(set_should_reject_a_bad_value),
        cmocka_unit_test(set_should_reject_a_malformed_key_value),
        cmocka_unit_test(writer_should_write_a_model_that_reads_back_the_same),
        cmocka_unit_test(writer_should_write_every_default_and_exact_numbers),
        cmocka_unit_test(numeric_should_address_every_numeric_key),
        cmocka_unit_test(validate_should_apply_the_rules_to_a_changed_model),
        cmocka_unit_test(copy_should_be_deep),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
