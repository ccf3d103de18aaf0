/* Which layers of a recorded step its nodes do not resolve (estimate.h; docs/accuracy.md "Error
 * estimate"): a clamp's bending layer sqrt(EI / T), a touchdown's or a resting end's contact
 * layer (mf_estimate_contact_layer). Where one is unresolved the error does not fall regularly
 * with the spacing, and the estimate reads order 1 or solves a layered level (estimate.c). */
#include "solver/estimate.h"
#include "physics/seabed.h"
#include "basis/pim.h"
#include "basis/table.h"

#include <math.h>

/* A layer narrower than LAYER_NODES spacings is not resolved. */
#define LAYER_NODES 0.5

double mf_estimate_contact_layer(double EI, double T, double k)
{
    T = fabs(T);
    if (EI > 0.0) return fmin(T > 0 ? sqrt(EI / T) : INFINITY, pow(EI / k, 0.25));
    return sqrt(T / k);
}

/* Whether step st's solution has a clamp's bending layer sqrt(EI / T) its nodes do not resolve
 * (the spacing there more than twice the layer's width). The error there does not fall at the
 * order of the smooth spans until the spacing resolves it, and the coarse levels read an order
 * the fine level does not have (the 21-node riser clamped at 37 degrees, its layer 3.5 m for a
 * spacing of 10 m, estimated 4 times low): order 1. */
int mf_estimate_unresolved_clamp(const mf_problem *pf, const mf_step *st)
{
    const mf_model *m = pf->m;
    const mf_fields *f = &st->nodes;
    for (int k = 0; k < pf->nsupport; k++) {
        const mf_end_bc *e = &pf->end[k];
        double s = pf->basis->node_s[e->node], EI = m->prop[mf_model_segment_at(m, s)].EI;
        double T = fabs(f->tension[e->node]);
        if (e->clamp && EI > 0.0 && T > 0.0 &&
            LAYER_NODES * mf_basis_spacing(pf->basis, s) > sqrt(EI / T))
            return 1;
    }
    return 0;
}

/* The contact transitions of step st that its nodes do not resolve (the node interval more than
 * twice the layer's width, mf_estimate_contact_layer): each touchdown, and each resting end
 * (rest[0 .. nrest-1]); their places into c, layers into l and the node spacing there into h
 * (at most max); their count. Until the nodes resolve such a layer the error does not fall
 * regularly with the spacing, and the coarse levels, no better resolved, follow the worse of
 * their own errors (a laid line with k = 1e5 on 161 even nodes read order 4.6 and estimated the
 * tension 44 times low; at order 1, on 81 nodes, 125 times high). A rod's unresolved touchdown
 * (EI > 0) sets *stiff instead: order 1. */
int mf_estimate_unresolved_contacts(const mf_problem *pf, const mf_step *st, const mf_resting *rest,
                                    int nrest, double *c, double *l, double *h, int max, int *stiff)
{
    const mf_model *m = pf->m;
    const mf_fields *f = &st->nodes;
    int nw = 0;
    *stiff = 0;
    if (!m->seabed.present || !(pf->seabed_k > 0.0)) return 0;
    double td[64];
    mf_touchdown_rule rule =
        mf_touchdown_rule_of(m, st->load_factor, f->tension, pf->basis->node_s, pf->basis->nnodes);
    int ntd = mf_seabed_touchdowns(&rule, f->n, f->s, f->z, td, 64);
    for (int j = 0; j < ntd && j < 64 && nw < max; j++) {
        int i = mf_interval(f->n, f->s, td[j]);
        double EI = m->prop[mf_model_segment_at(m, td[j])].EI;
        double T = 0.5 * (f->tension[i] + f->tension[i + 1]), hi = f->s[i + 1] - f->s[i];
        double lj = mf_estimate_contact_layer(EI, T, pf->seabed_k);
        if (!(LAYER_NODES * hi > lj)) continue;
        if (EI > 0.0) {
            /* a rod's (the lazy wave's): order 1, as a clamp's (the layered level was
             * measured on cables only, and read the 253-node lazy wave's tension half low) */
            *stiff = 1;
            continue;
        }
        c[nw] = td[j];
        l[nw] = lj;
        h[nw++] = hi;
    }
    for (int j = 0; j < nrest && nw < max; j++) {
        double hi = rest[j].support == 0 ? f->s[1] - f->s[0] : f->s[f->n - 1] - f->s[f->n - 2];
        if (!(LAYER_NODES * hi > rest[j].layer)) continue;
        c[nw] = rest[j].s;
        l[nw] = rest[j].layer;
        h[nw++] = hi;
    }
    return nw;
}
