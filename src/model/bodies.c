/* The kinematics of a body of a system (model.h): its rotation from roll, pitch and yaw, with the
 * derivatives the system's Newton tangent and stiffness need, and the global place of a point
 * fixed in its axes. */
#include "model.h"

#include <math.h>
#include <string.h>

static void matmul(double A[3][3], double B[3][3], double C[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0.0;
            for (int k = 0; k < 3; k++)
                v += A[i][k] * B[k][j];
            C[i][j] = v;
        }
}

/* The elementary rotation about axis a by angle t, or its derivative in t. */
static void elementary(int a, double t, int derivative, double E[3][3])
{
    double c = cos(t), s = sin(t);
    memset(E, 0, 9 * sizeof(double));
    int i = (a + 1) % 3, j = (a + 2) % 3; /* the plane it turns */
    if (derivative) {
        E[i][i] = -s;
        E[i][j] = -c;
        E[j][i] = c;
        E[j][j] = -s;
    } else {
        E[a][a] = 1.0;
        E[i][i] = c;
        E[i][j] = -s;
        E[j][i] = s;
        E[j][j] = c;
    }
}

void mf_body_rotation(const double angles[3], double R[3][3], double dR[3][3][3])
{
    /* R = Rz(yaw) Ry(pitch) Rx(roll): roll turns about x, pitch about y, yaw about z. */
    double E[3][3][3], T[3][3];
    for (int a = 0; a < 3; a++)
        elementary(a, angles[a], 0, E[a]);
    matmul(E[1], E[0], T);
    matmul(E[2], T, R);
    if (!dR) return;
    for (int k = 0; k < 3; k++) {
        double F[3][3][3], U[3][3];
        for (int a = 0; a < 3; a++)
            elementary(a, angles[a], a == k, F[a]);
        matmul(F[1], F[0], U);
        matmul(F[2], U, dR[k]);
    }
}

void mf_body_point(const double q[6], const double offset[3], double out[3])
{
    double R[3][3];
    mf_body_rotation(q + 3, R, NULL);
    for (int i = 0; i < 3; i++)
        out[i] = q[i] + R[i][0] * offset[0] + R[i][1] * offset[1] + R[i][2] * offset[2];
}
