/* Shared helpers for the cmocka tests: numeric comparisons that print what they compare. */
#ifndef MF_TEST_SUPPORT_H
#define MF_TEST_SUPPORT_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "analytic/mooring.h"
#include "model/model.h"
#include "solver/solver.h"

/* Fails the test unless |got - want| <= tol; prints both with what. */
void mf_assert_close(double got, double want, double tol, const char *what);
/* Fails the test unless |got - want| <= tol * max(|want|, floor). */
void mf_assert_rel(double got, double want, double tol, double floor, const char *what);
/* A path inside the source tree (examples/, tests/data/): static buffer, valid until next call. */
const char *mf_test_path(const char *relative);

/* The observed order of convergence between errors e1 and e2 on n1 and n2 even nodes. */
double mf_test_order(double e1, double e2, int n1, int n2);

/* A small deterministic generator (xorshift64*): tests reseed it so their numbers do not depend on
 * which tests ran before. */
void mf_test_seed(uint64_t state);
double mf_test_uniform(double a, double b);

/* Reads a model from YAML text (named "test.yaml") and solves it; the test fails unless every
 * step converged (the last equilibrium may be unstable). The caller frees the solver. */
mf_solver *mf_test_solve(const char *yaml);
/* The same in parts: the model of YAML text with nset --set overrides (the test fails unless it
 * reads), and a solver of a model, solved (the test fails unless every step converged; the last
 * equilibrium may be unstable: the model is solved with analysis.allow_unstable). */
mf_model *mf_test_model(const char *yaml, int nset, const char *const *sets);

/* The pinned column of the stability and path-following tests into buf: L = EI = 1, EA = .inf,
 * pinned at s = 0 and on a roller along x at s = 1 under the axial end load P (along -x), with
 * a mid-span lateral load Q along +z unless Q is 0, then `rest` (discretization, analysis,
 * stages: YAML lines). */
void mf_test_pinned_column(char *buf, size_t len, double P, double Q, const char *rest);
mf_solver *mf_test_solve_model(const mf_model *m);
/* The model of YAML text with nset --set overrides, solved as the command line solves it (no
 * analysis.allow_unstable unless the model sets it): its exit code in *rc, the run's failure in
 * the solver. The test fails unless the model reads and the solver allocates. The caller frees
 * the solver. */
mf_solver *mf_test_run(const char *yaml, int nset, const char *const *sets, int *rc);

/* The solver's band s->J, assembled at s->U and load factor lf (with the end conditions when
 * ends), against central differences of the residual, entry by entry: within tol of the column's
 * largest difference. The step of unknown u is h_abs + h_rel |u|. Returns the number of nonzero
 * analytic entries compared. */
int mf_test_tangent_against_differences(mf_solver *s, double lf, int ends, double h_abs,
                                        double h_rel, double tol, const char *what);

/* A system (src/solver/system.h) of YAML text, run; the test fails unless it converged. The
 * caller frees it (mf_system_free). */
struct mf_system;
struct mf_system *mf_test_system(const char *yaml);

/* A three-leg spread of the system tests (the legs leg1 .. leg3 from the points a1 .. a3 to the
 * body `platform`): each leg of length L, weight w and axial stiffness EA, from its anchor (given
 * in anchor, or NULL: at radius ra and height za, a1 on x and the others at 120 and 240 degrees)
 * to its fairlead at radius rf and height zf on the body at pose (NULL: the origin), held in
 * `fixed` (a YAML list, NULL for none), with the force F and the stiffness `stiffness` (a YAML
 * 6x6, NULL for none). `top` (top-level YAML before the lines), `leg` (each leg's further keys,
 * indented by 4) and `tail` (top-level YAML after the lines) may be NULL. */
typedef struct {
    double L, w, EA, ra, za, rf, zf, F[6];
    const double (*anchor)[3], *pose;
    const char *fixed, *stiffness, *top, *leg, *tail;
} mf_test_spread_legs;
void mf_test_spread_text(char *buf, size_t n, const mf_test_spread_legs *c);

/* The closed-form reference (src/analytic/mooring.h) of that spread, its body held in z, roll and
 * pitch, the legs laid on their anchors' level when seabed is set: its equilibrium from the
 * origin into *s (the test fails unless it converges). */
void mf_test_spread_reference(const mf_test_spread_legs *c, int seabed, mf_ref_body_state *s);

/* The three-leg spread of the system tests into buf: anchors 800 m out at z = -200 (a1, a2, a3),
 * legs of chain (850 m, EA 7.5e8, 1300 N/m) on a seabed of 1e5 N/m/m to fairleads 20 m out and
 * 10 m down on a platform at `pose` (6), held in `fixed` (a YAML list, or NULL for none), with a
 * hydrostatic stiffness in heave, roll and pitch and the force [1.5e6, 0.4e6, 0, 0, 0, 8e6];
 * the legs on `nodes` nodes of `method` (NULL: the default), `steps` load steps (0: the
 * default). */
void mf_test_spread(char *buf, size_t n, const double pose[6], const char *fixed,
                    const char *method, int nodes, int steps);

/* The touchdowns of the converged state of s within [a, b], located on a grid of spacing ds on
 * the solution (the trial field itself, not the output samples): their count, at most max of
 * their arc lengths in td. */
int mf_test_touchdowns_in(mf_solver *s, double a, double b, double ds, double *td, int max);

#endif
