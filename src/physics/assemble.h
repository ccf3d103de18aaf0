/* Residual and tangent of the rod's weak form (docs/formulation.md §4, §8), read from the basis
 * table: for every test function v of a vector equation  ∫ (EI r''·v'' + λ r'·v' - q·v) ds - Σ
 * f·v(s_p), and for every constraint test function μ  ∫ μ ½(r'·r' - g(λ)) ds. */
#ifndef MF_ASSEMBLE_H
#define MF_ASSEMBLE_H

#include "physics/fields.h"
#include "physics/problem.h"
#include "physics/seabed.h"
#include "linalg/band.h"

/* Fills R[ndof] (and J when not NULL) at state U and load factor lf, before end conditions.
 * Returns MF_OK or MF_RETRY (a non-finite value, or λ outside the stretch law's range). */
int mf_assemble(const mf_problem *p, const double *U, double lf, double *R, mf_band *J);

/* The same at the state U + lo held in two doubles (lo NULL: U alone; physics/fields.h), the
 * tangent at U. */
int mf_assemble_lo(const mf_problem *p, const double *U, const double *lo, double lf, double *R,
                   mf_band *J);

/* Applies the end conditions to R and J in place: held components and clamp normals become
 * constraint rows, a clamp's slope equations their tangential combination. The support
 * reactions (component space, the force each support exerts on the rod) are read from the rows
 * before they are replaced, into reaction[p->nsupport][3] when not NULL; the supports are
 * the two ends, then the attachments. */
void mf_apply_ends(const mf_problem *p, const double *U, double *R, mf_band *J,
                   double (*reaction)[3]);

/* The same at the state U + lo (lo NULL: U alone): a held position's row is U - target + lo. */
void mf_apply_ends_lo(const mf_problem *p, const double *U, const double *lo, double *R, mf_band *J,
                      double (*reaction)[3]);

#endif
