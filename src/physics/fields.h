/* Field values at a point of the rod (docs/formulation.md §2.1): the one interpolation of the
 * unknowns (position, slopes, r'', r''' and λ) and the quantities derived from it (stretch,
 * tension, curvature, bending moment), read by the assembler, the Hessian, the problem's
 * friction reference and the solver's post-processing. */
#ifndef MF_FIELDS_H
#define MF_FIELDS_H

#include "physics/problem.h"

/* r, r', r'', r''' (component space) and λ at a point; r''' only where the functions carry it
 * (an mf_eval: yes; a quadrature point of the table: 0). */
typedef struct {
    double r[4][3];
    double lambda;
} mf_field;

/* The fields at the functions e evaluated at a point. */
void mf_field_at(const mf_problem *p, const mf_eval *e, const double *U, mf_field *f);

/* The fields at quadrature point iq of the problem's table (r, r', r'' and λ). */
void mf_field_at_qpoint(const mf_problem *p, int iq, const double *U, mf_field *f);

/* The same at the state U + lo, a state held in two doubles per unknown (the solver's Newton
 * iteration keeps the rounding of its updates in lo: solver/newton.h); lo NULL is U alone. Only
 * the vector unknowns' low parts enter (docs/reliability.md "The balance's rounding floor"). */
void mf_field_at_qpoint_lo(const mf_problem *p, int iq, const double *U, const double *lo,
                           mf_field *f);

/* What the post-processing reports at a point, model axes. */
typedef struct {
    double r[3];      /* position */
    double lambda;    /* the tension unknown λ */
    double stretch;   /* ν = |r'| */
    double tension;   /* T = F·t = λν - EI (r'''·r')/ν */
    double curvature; /* κ = |r' × r''| / ν³ */
    double moment;    /* EI κ */
    int seg;          /* the segment whose properties hold at the point */
} mf_field_values;

/* The fields at the functions e and what follows from them. */
void mf_field_values_at(const mf_problem *p, const mf_eval *e, const double *U,
                        mf_field_values *out);

/* Whether the distributed load depends on the shape (a seabed's reaction, a current's drag):
 * mf_field_load then needs the fields at the point. */
int mf_field_load_needs_shape(const mf_problem *p);

/* The distributed load per unit unstretched length at s at load factor lf, component space:
 * the dead load (rod.load less the weight: mf_dist_load_at), and, when f is not NULL, the
 * seabed's normal reaction and the current's drag on the shape f of segment seg, as the
 * assembler applies them. Seabed friction is left out: it depends on the slip since the
 * friction reference, which the problem holds at its quadrature points only. */
void mf_field_load(const mf_problem *p, double s, int seg, double lf, const mf_field *f,
                   double q[3]);

/* The same at quadrature point iq of the problem's table on state U, with the load the
 * assembler samples there (friction left out as above). */
void mf_field_load_at_qpoint(const mf_problem *p, int iq, const double *U, double lf,
                             double q[3]);

#endif
