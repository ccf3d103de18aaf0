/* Small vector helpers of 3-space shared by the physics and the solver. */
#ifndef MF_VEC3_H
#define MF_VEC3_H

/* c = a x b (c must not alias a or b). */
static inline void mf_cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

#endif
