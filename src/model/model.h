/* The resolved model: every key of the model file (README) with its default filled in.
 * Reading (YAML with source locations), validation and dotted-path overrides live in this folder;
 * everything downstream reads this struct and nothing else of the input. */
#ifndef MF_MODEL_H
#define MF_MODEL_H

#include "mfrod.h"

#include <stdint.h>
#include <stdio.h>

typedef enum { MF_LAW_HOOKE = 0, MF_LAW_GARRETT } mf_law;
typedef enum { MF_METHOD_LRPIM = 0, MF_METHOD_FEM, MF_METHOD_RPIM } mf_method;
typedef enum { MF_RBF_MQ = 0, MF_RBF_GAUSSIAN, MF_RBF_TPS, MF_RBF_LOG } mf_rbf_kind;
/* auto: catenary when both ends hold their position, straight otherwise (README). */
typedef enum { MF_INITIAL_AUTO = 0, MF_INITIAL_STRAIGHT, MF_INITIAL_CATENARY } mf_initial;
/* LRPIM local test functions: hermite (default; cubic Hermite on the two neighbouring
 * intervals, a partition of unity so that the discrete equations balance forces exactly) or
 * quartic (the weight function W of docs/formulation.md §8). */
typedef enum { MF_TEST_HERMITE = 0, MF_TEST_QUARTIC } mf_test_kind;

/* Held translations of an end, as bits. */
enum { MF_FIX_X = 1, MF_FIX_Y = 2, MF_FIX_Z = 4 };

/* A source location of a key in the model file, for diagnostics after reading. */
typedef struct {
    int line, col; /* 0 when the key came from a default */
} mf_loc;

typedef struct {
    int has_position;
    double position[3]; /* where the end is held */
    unsigned fixed;     /* MF_FIX_* bits; default xyz with a position, else none */
    int has_tangent;
    double tangent[3]; /* clamped tangent direction (unit vector after validation) */
    double force[3];   /* force applied on the rod at the end, in its free directions */
    mf_loc loc;        /* of the end's mapping */
    /* A line of a system (README "Systems"): the end attached to a named point, or to a named
     * body at `offset` in the body's axes. mf_model_derive resolves the name into attach_index
     * and fills position (the point's, or the body's pose applied to the offset) with fixed xyz,
     * so that the line is a valid one-line model held where it is attached. */
    char *point, *body; /* NULL when not attached */
    double offset[3];
    int has_offset;
    int attach_kind;  /* MF_ATTACH_* */
    int attach_index; /* into the system's points or bodies; -1 when held */
} mf_end;

enum { MF_ATTACH_HELD = 0, MF_ATTACH_POINT, MF_ATTACH_BODY };

typedef struct {
    double s;        /* unstretched arc length of the point, in [0, L] */
    double force[3]; /* dead force; of a clump or buoy, (rho V - m) g along z (mf_model_derive) */
    double mass;     /* a clump or buoy: its mass and displaced volume (0 when not given) */
    double volume;
    int has_force, has_mass, has_volume;
} mf_point_load;

/* A point of the rod held at a position away from its ends (a snag, a clump, a mid-span
 * support): a node is placed at s, its held translations are fixed there. */
typedef struct {
    double s;           /* unstretched arc length, strictly inside (0, L) */
    double position[3]; /* where the point is held */
    unsigned fixed;     /* MF_FIX_* bits; default xyz */
    mf_loc loc;
} mf_attachment;

#define MF_MAX_ATTACHMENTS 16

/* A distributed load per unit unstretched length: uniform (n == 0) or a table linear in s. */
typedef struct {
    double uniform[3];
    int n;              /* rows of the table, 0 when uniform */
    double *s;          /* [n], strictly increasing, within [0, L] */
    double (*value)[3]; /* [n] */
} mf_dist_load;

/* A segment's properties as the physics reads them (mf_model_derive): given, from the line-type
 * table, or defaults. A line without rod.segments is one segment of rod.EI, rod.EA, rod.weight. */
typedef struct {
    double s0, s1;             /* unstretched arc lengths of its ends */
    double EI, EA;             /* EA may be INFINITY */
    double weight;             /* submerged weight per unit unstretched length, along -z */
    double mass;               /* per unit length in air; NAN when not known */
    double buoyancy;           /* rho g pi d^2 / 4 per unit length; 0 without a diameter */
    double diameter;           /* volume-equivalent and drag diameter; 0: none (no drag) */
    double cd_normal, cd_axial; /* drag coefficients on `diameter` */
    double mbl;                /* minimum breaking load; NAN when not known */
} mf_segprops;

/* One segment of a line as the model file gives it (rod.segments): what is not given is filled
 * from the line-type table (`type`, `nominal_diameter`) or defaults into mf_segprops. */
typedef struct {
    double length; /* unstretched, > 0 */
    double EI, EA, weight, mass, diameter, cd_normal, cd_axial, mbl, nominal_diameter;
    int has_EI, has_EA, has_weight, has_mass, has_diameter, has_cd_normal, has_cd_axial, has_mbl,
        has_nominal_diameter;
    char *type;  /* a line type (model/linetypes.h), NULL when none */
    char *grade; /* chain grade for the breaking load, NULL: the type's default */
    mf_segprops prop; /* what the physics reads (mf_model_derive) */
    mf_loc loc;
} mf_segment;

#define MF_MAX_SEGMENTS 64
/* A segmented line without discretization.nodes: enough even nodes for its shortest segment to
 * have this many intervals (the line's nodes shared in proportion to the lengths), at most
 * MF_SEGMENT_MAX_DEFAULT_NODES (docs/model-format.md). */
#define MF_SEGMENT_DEFAULT_INTERVALS 20
#define MF_SEGMENT_MAX_DEFAULT_NODES 2001
#define MF_DEFAULT_CD_NORMAL 1.2  /* a smooth line across the flow (docs/formulation.md) */
#define MF_DEFAULT_CD_AXIAL 0.008 /* skin friction along it */

/* The steady current: a uniform velocity (n == 0) or a table over z, linear between rows, held
 * beyond the first and last. */
typedef struct {
    double uniform[3];
    int n;
    double *z;             /* [n] strictly monotonic */
    double (*velocity)[3]; /* [n] */
} mf_current;

typedef struct {
    double water_density; /* default 1025 */
    double gravity;       /* default 9.80665 */
    mf_current current;
} mf_environment;

typedef struct {
    int present;
    double z;         /* level of the seabed */
    double stiffness; /* normal reaction per unit length per unit penetration, > 0 */
    double friction;  /* Coulomb coefficient, >= 0 */
} mf_seabed;

/* One entry of discretization.refine: nodes gathered around s with the local spacing there
 * (refine.c grades them to the base spacing). */
typedef struct {
    double s, spacing;
} mf_refine;
#define MF_MAX_REFINE 64          /* entries of discretization.refine */
#define MF_REFINE_RATIO 1.2       /* the largest ratio of neighbouring intervals it grades by */

typedef struct {
    mf_method method;
    int nodes;         /* number of field nodes, >= 2 */
    double *positions; /* [nodes] strictly increasing from 0 to L, or NULL for even spacing */
    double support;    /* support radius in nodal spacings (lrpim, rpim) */
    mf_rbf_kind rbf;
    double alpha_c, q; /* RBF shape parameters (mq: (d^2 + alpha_c^2)^q; gaussian: exp(-alpha_c
                          d^2); tps: |d|^q; log: |d|^q log|d|), d in nodal spacings */
    int polynomial;    /* degree of the polynomial terms of the RBF interpolant */
    int gauss;         /* Gauss points per quadrature piece */
    mf_test_kind test; /* lrpim only */
    int nodes_given;   /* nodes or positions given (else a segmented line's default applies) */
    mf_refine *refine; /* [nrefine]: hand grading around points of s, or NULL */
    int nrefine;
    int refine_nodes; /* the graded count of the line as read (mf_model_derive), which a stage
                         that changes the length keeps; 0: not yet known */
    double tolerance; /* discretization.tolerance: the relative error estimate the adaptive
                         nodes aim at (solver/adapt.c), with has_tolerance */
    int has_tolerance;
} mf_discretization;

typedef struct {
    int steps;        /* load increments, >= 1 */
    double tolerance; /* Newton: relative residual norm */
    int max_iterations;
    mf_initial initial;
    /* Path control (analysis.control): load, arc_length, auto (load control until a limit
     * point, then arc length: solver/arclength.h); the names' order is the key table's. */
    enum { MF_CONTROL_LOAD = 0, MF_CONTROL_ARC_LENGTH, MF_CONTROL_AUTO } control;
    int allow_unstable; /* 1: a final unstable equilibrium is exit 0 with a warning, not a failure */
    int max_iterations_given; /* else the first increment, from the initial shape, may take
                                 MF_FIRST_ITERATIONS times as many (solver/newton.c) */
} mf_analysis;
#define MF_FIRST_ITERATIONS 4

/* One key moved by a stage: the numeric key at `path` goes linearly to `target`. */
typedef struct {
    char *path;     /* dotted path, as in --set: "ends.end.position", "rod.length" */
    int n;          /* number of doubles at that key (1 for a scalar, 3 for a vector) */
    double *target; /* [n] */
    mf_loc loc;
} mf_stage_set;

typedef struct {
    int steps;
    int nset;
    mf_stage_set *set;
    mf_loc loc;
} mf_stage;

enum { MF_VTK_BINARY = 0, MF_VTK_ASCII = 1 };
enum { MF_UNITS_SI = 0, MF_UNITS_CONSISTENT = 1 };

typedef struct {
    char *directory; /* NULL: the current directory's "results" unless -o is given */
    int samples;     /* 0: none */
    double max_bytes; /* the run's files may not pass this estimate (sizes.c; --max-output) */
    int vtk;          /* output.vtk: MF_VTK_BINARY (appended, raw) or MF_VTK_ASCII */
} mf_output;

/* Systems (README "Systems"): a model with `lines` instead of `rod`. */

/* A named point: fixed (an anchor) in its held translations, free in the others (its position is
 * solved for: a buoy, a clump, a bridle junction). */
typedef struct {
    char *name;
    double position[3]; /* where it is held, or where a free point starts */
    unsigned fixed;     /* MF_FIX_* bits; default none */
    double mass, volume; /* a free point's: force (rho V - m) g along z (0 when not given) */
    double force[3];     /* applied force besides (default 0) */
    int has_mass, has_volume;
    double weight_force[3]; /* force[] + (rho V - m) g along z (mf_model_derive) */
    mf_loc loc;
} mf_sys_point;

/* A body's six degrees of freedom: x, y, z, roll, pitch, yaw (rad; the rotation is
 * Rz(yaw) Ry(pitch) Rx(roll), as MoorDyn and MoorPy), held ones as bits. */
enum {
    MF_DOF_X = 1,
    MF_DOF_Y = 2,
    MF_DOF_Z = 4,
    MF_DOF_ROLL = 8,
    MF_DOF_PITCH = 16,
    MF_DOF_YAW = 32,
    MF_DOF_ALL = 63
};

typedef struct {
    char *name;
    double position[6]; /* the start, or where it is held */
    unsigned fixed;     /* MF_DOF_* bits; default none */
    double force[6];    /* applied force and moment (about the body's origin, global axes) */
    double stiffness[6][6]; /* hydrostatic: a restoring force -K (q - position) */
    int has_stiffness;
    mf_loc loc;
} mf_sys_body;

/* The rotation of a body with angles (roll, pitch, yaw), and with dR != NULL its derivatives
 * dR[k] = dR/d(angle k) (model/bodies.c). */
void mf_body_rotation(const double angles[3], double R[3][3], double dR[3][3][3]);
/* The global position of a point at `offset` in the axes of a body at pose q. */
void mf_body_point(const double q[6], const double offset[3], double out[3]);

typedef struct mf_model mf_model;

struct mf_model {
    char *source; /* the model file's name, for diagnostics */
    char *title;  /* may be NULL */
    struct {
        double length; /* L > 0 */
        double EI;     /* >= 0 */
        double EA;     /* > 0, INFINITY for an inextensible rod */
        mf_law law;
        double weight; /* submerged weight per unit unstretched length, along -z */
        mf_dist_load load;
        int nseg;             /* rod.segments given: the length is their sum (mf_model_derive) */
        mf_segment *segments; /* [nseg] */
        int has_length, has_EI, has_EA, has_weight; /* the one-segment keys (written when set) */
        mf_loc loc;
    } rod;
    mf_environment env;
    int nprop;                            /* the segments as the physics reads them, >= 1 */
    mf_segprops prop[MF_MAX_SEGMENTS];    /* (mf_model_derive) */
    mf_end start, end;
    int npoint;
    mf_point_load *point; /* [npoint] */
    int nattach;
    mf_attachment *attach; /* [nattach], in increasing s */
    mf_seabed seabed;
    mf_discretization disc;
    mf_analysis analysis;
    int nstage;
    mf_stage *stage;
    mf_output output;
    /* A system (nline > 0): its points, bodies and lines. Each line is a whole one-line model
     * (its own rod, ends, point loads, attachments, seabed, discretization) with the system's
     * environment and analysis copied in by mf_model_derive; its ends attached to a point or a
     * body are held where they are attached. A line's own name is `name`. */
    char *name;
    mf_sys_point *syspoint; /* [nsyspoint] */
    mf_sys_body *body;      /* [nbody] */
    mf_model *line;         /* [nline] */
    int nsyspoint, nbody, nline;
    int units; /* MF_UNITS_*: what the plots' axes say (SI: m, N; or "consistent units") */
    int force_3d; /* a line of a system: solved in 3D even when it lies in a vertical plane
                     (its ends move out of it); not a key */
    /* 1: a system, read with a `lines` key (also mf_model_derive with nline > 0): its lines are
     * in line[]; its own rod, ends, point_loads and attachments (MF_KEY_ONE_LINE) keep their
     * defaults and are neither checked, written nor found by a dotted path. */
    int system;
    /* A line of a system: whether it gives its own seabed and discretization (else the system's
     * are copied in by mf_model_derive). */
    int line_seabed, line_disc;
    /* The reader: bit i set when key i of the top-level table was given, and MF_GIVEN_READ; 0 for a
     * model made in code (the rules that need to know what the file gave skip it). */
    unsigned given;
};
#define MF_GIVEN_READ (1u << 31)

/* Fills what follows from the keys: the segments' properties (given, from the line-type table,
 * or defaults), rod.length of a segmented line, the force of a clump or buoy. Idempotent; called
 * after reading and whenever a key moves. MF_EINPUT (message in err) when a line type cannot be
 * resolved; the rules of mf_model_check report the rest. */
int mf_model_derive(mf_model *m, mf_error *err);

/* The segment that holds s (the one starting at s at a joint; the last at s = L). */
int mf_model_segment_at(const mf_model *m, double s);

/* A model with every default filled in and no loads: what a file with `rod: {length, EA}` gives. */
void mf_model_defaults(mf_model *m);

/* Reads, overrides (`--set`, in order) and validates a model file. On failure returns NULL and
 * fills err with file:line:col and the rule that was broken. */
mf_model *mf_model_read(const char *path, int nset, const char *const *sets, mf_error *err);

/* Reads the file at path whole into *text (NUL-terminated, freed by the caller), at most limit - 1
 * bytes: MF_EIO when it cannot be opened or read, MF_EINPUT when it is larger, MF_ENOMEM; each
 * with its message in err. The one reader of model files (mf_model_read uses a 64 MB limit). */
int mf_model_file_text(const char *path, size_t limit, char **text, size_t *len, mf_error *err);

/* The same from text in memory; `name` is used in diagnostics. */
mf_model *mf_model_parse(const char *text, size_t len, const char *name, int nset,
                         const char *const *sets, mf_error *err);

/* Writes the resolved model as YAML (what `mfrod check` prints). Returns MF_OK, MF_EIO when the
 * stream fails, MF_EINTERNAL for a model the writer cannot express. */
int mf_model_write_yaml(const mf_model *m, FILE *out);

/* The doubles behind a numeric key of the model ("rod.length", "ends.end.position",
 * "point_loads.0.force", "seabed.z", ...): their address and count, or NULL if the path is not a
 * numeric key. Stages use it to move keys; the same paths as --set. */
double *mf_model_numeric(mf_model *m, const char *path, int *count);

/* The node positions of discretization.refine (refine.c): the line's base spacing (L / (nodes - 1))
 * graded geometrically to each entry's spacing at its s (clipped to [0, L]); the ends, the joints,
 * the attachments, the point loads and the refine points are nodes. Each segment gets at least
 * least_intervals intervals. max_nodes > 0: stops and returns NULL with *count = max_nodes + 1
 * once the count would pass it; otherwise NULL only when out of memory. With disc.refine_nodes
 * set, the count is that one where the grading can meet it (a longer base spacing, or more
 * intervals in the gaps of the longest ones). */
double *mf_model_refined_nodes(const mf_model *m, int least_intervals, int max_nodes, int *count);

/* The points of s that must be nodes (refine.c): 0, L, the segment joints, the attachments and
 * the point loads inside the line, sorted, without repeats, into a new array (caller frees);
 * their count in *count. NULL when out of memory. */
double *mf_model_feature_nodes(const mf_model *m, int *count);
/* The fewest node intervals a segment may have (lrpim, rpim: enough for its supports; fem 1). */
int mf_model_min_intervals(const mf_model *m);

/* After rod.length changed from L_old (a stage's pay-out or haul-in): graded nodes keep their
 * grading, every discretization.positions entry scaled with the length, the last one exactly L. */
void mf_model_scale_positions(mf_model *m, double L_old);

/* The decimal point of LC_NUMERIC, which strtod and printf follow; a model file's is always '.'
 * (the reader and writer translate). */
char mf_locale_point(void);

/* Validates a model after a change (stage step): the same rules as reading, without locations. */
int mf_model_validate(const mf_model *m, mf_error *err);

mf_model *mf_model_copy(const mf_model *m);
void mf_model_free(mf_model *m);

/* Limits of the model file (the rules name them in their messages). */
/* A model file is a page of YAML; anything larger is not one (and /dev/zero never ends). */
#define MF_MAX_FILE_BYTES (64L * 1024 * 1024)
#define MF_MAX_NODES 10000000   /* field nodes: the memory of a larger model is not available */
#define MF_MAX_STEPS 1000000    /* analysis.steps, analysis.max_iterations, a stage's steps */
#define MF_MAX_SAMPLES 10000000 /* output.samples */
#define MF_MAX_POLYNOMIAL 8     /* discretization.polynomial: 1 .. 8 */
#define MF_MAX_GAUSS 20         /* discretization.gauss: 1 .. 20 */
#define MF_RPIM_GAUSS 8         /* its default for rpim (4 for lrpim and fem): docs/methods.md */
#define MF_NODE_BYTES 12.5e3    /* solver memory per field node (lrpim, 3D: rules.c), for the nodes limit */
#define MF_MAX_RECORDED 100000  /* steps a run records (each one a CSV and a VTK file) */
#define MF_RECORD_BYTES 8e9     /* memory of the recorded fields: 9 doubles a node or sample */
#define MF_MAX_OUTPUT_BYTES 2e9 /* output.max_bytes' default: the files a run writes (sizes.c) */
#define MF_OUTPUT_VALUE_BYTES 16.0 /* a number in the result files, as text, on average */

/* The default of discretization.shape.q for an RBF (mq 1.03, tps 5, log 6; gaussian has no q and
 * keeps mq's). The rest of the defaults are in mf_model_defaults. */
double mf_model_default_q(mf_rbf_kind rbf);

/* For the reader (read.c): the rules of mf_model_validate, each reported with the dotted path of
 * the value that breaks it ("point_loads.2.s"); `locate` (may be NULL) turns that path into
 * err->where, which is otherwise the model's source name. */
typedef void (*mf_model_locate_fn)(void *ctx, const char *path, mf_error *err);
int mf_model_check(const mf_model *m, mf_error *err, mf_model_locate_fn locate, void *ctx);

/* One fuzzing input: parses data as a model file (and, when it is valid, checks that the written
 * model reads back); never crashes on any input. Returns 0 (the libFuzzer convention). */
int mf_model_fuzz_one(const uint8_t *data, size_t size);

#endif
