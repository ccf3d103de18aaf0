"""Independent references for tests/cli/lines_audit.sh (plain floats, no mfrod code): the 3D
extensible cable (EI = 0, Hooke) with segments, point forces at joints and a current table,
shot from s = 0 by classical RK4 and closed on the far end by Newton (finite-difference
Jacobian). Equations: F' = -q, r' = (1 + |F|/EA) F/|F|, q = -w e_z + nu (a|u_n|u_n + b|u_t|u_t)
(docs/formulation.md 21.1); a point force P at s makes F(s+) = F(s-) - P. mfrod's reactions are
start = -F(0), end = +F(L)."""
import math

RHO, G = 1025.0, 9.80665


def norm(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def table(zs, vs):
    pairs = sorted(zip(zs, vs))

    def f(z):
        if z <= pairs[0][0]:
            return list(pairs[0][1])
        if z >= pairs[-1][0]:
            return list(pairs[-1][1])
        for (z0, v0), (z1, v1) in zip(pairs[:-1], pairs[1:]):
            if z0 <= z <= z1:
                a = (z - z0) / (z1 - z0)
                return [v0[i] + a * (v1[i] - v0[i]) for i in range(3)]
    return f


def _rhs(F, r, seg, cur):
    T = norm(F)
    t = [F[0] / T, F[1] / T, F[2] / T]
    nu = 1.0 + T / seg['EA']
    q = [0.0, 0.0, -seg['w']]
    if cur is not None and seg.get('D', 0) > 0:
        u = cur(r[2])
        ut = u[0] * t[0] + u[1] * t[1] + u[2] * t[2]
        un = [u[i] - ut * t[i] for i in range(3)]
        a = 0.5 * RHO * seg['cdn'] * seg['D']
        b = 0.5 * RHO * seg['cda'] * math.pi * seg['D']
        for i in range(3):
            q[i] += nu * (a * norm(un) * un[i] + b * abs(ut) * ut * t[i])
    return [-q[0], -q[1], -q[2]], [nu * t[0], nu * t[1], nu * t[2]]


def shoot(F0, r0, segs, joints, cur, h):
    """joints: {index k: force P applied at the end of segment k}"""
    F, r = list(F0), list(r0)
    for k, seg in enumerate(segs):
        n = max(1, int(math.ceil(seg['L'] / h)))
        dh = seg['L'] / n
        for _ in range(n):
            k1F, k1r = _rhs(F, r, seg, cur)
            k2F, k2r = _rhs([F[i] + 0.5 * dh * k1F[i] for i in range(3)],
                            [r[i] + 0.5 * dh * k1r[i] for i in range(3)], seg, cur)
            k3F, k3r = _rhs([F[i] + 0.5 * dh * k2F[i] for i in range(3)],
                            [r[i] + 0.5 * dh * k2r[i] for i in range(3)], seg, cur)
            k4F, k4r = _rhs([F[i] + dh * k3F[i] for i in range(3)],
                            [r[i] + dh * k3r[i] for i in range(3)], seg, cur)
            for i in range(3):
                F[i] += dh * (k1F[i] + 2 * k2F[i] + 2 * k3F[i] + k4F[i]) / 6
                r[i] += dh * (k1r[i] + 2 * k2r[i] + 2 * k3r[i] + k4r[i]) / 6
        if k in joints:
            F = [F[i] - joints[k][i] for i in range(3)]
    return F, r


def _det(M):
    return (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
            - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
            + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))


def solve(r0, rL, segs, joints, cur, F0, h=0.1):
    """F0: a starting guess (any nearby force); returns (reaction start, reaction end, miss)."""
    F0 = list(F0)
    span = norm([rL[i] - r0[i] for i in range(3)])
    for _ in range(30):
        FL, rE = shoot(F0, r0, segs, joints, cur, h)
        e = [rE[i] - rL[i] for i in range(3)]
        if norm(e) < 1e-11 * span:
            break
        J = [[0.0] * 3 for _ in range(3)]
        for j in range(3):
            dF = 1e-6 * norm(F0)
            Fp = list(F0)
            Fp[j] += dF
            _, rp = shoot(Fp, r0, segs, joints, cur, h)
            for i in range(3):
                J[i][j] = (rp[i] - rE[i]) / dF
        if abs(J[1][1]) < 1e-300:   # a plane line: y does not move
            J[1][1] = 1.0
        D = _det(J)
        x = []
        for j in range(3):
            Mj = [row[:] for row in J]
            for i in range(3):
                Mj[i][j] = -e[i]
            x.append(_det(Mj) / D)
        F0 = [F0[i] + x[i] for i in range(3)]
    FL, rE = shoot(F0, r0, segs, joints, cur, h)
    return [-f for f in F0], FL, norm([rE[i] - rL[i] for i in range(3)]) / span


def wsub(m, D):
    """submerged weight per length of mass m per length, volume-equivalent diameter D"""
    return (m - RHO * math.pi * D * D / 4) * G


def newton2(f, x, rel=1e-7, tol=1e-10):
    """Newton on two unknowns x (finite-difference Jacobian, steps rel |x_j|): f(x) = (e0, e1) -> 0"""
    x = list(x)
    for _ in range(12):
        e = f(x)
        if abs(e[0]) + abs(e[1]) < tol:
            break
        J = [[0.0, 0.0], [0.0, 0.0]]
        for j in range(2):
            xp = list(x)
            dx = rel * max(abs(x[j]), 1.0)
            xp[j] += dx
            ep = f(xp)
            J[0][j], J[1][j] = (ep[0] - e[0]) / dx, (ep[1] - e[1]) / dx
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
        x[0] -= (J[1][1] * e[0] - J[0][1] * e[1]) / det
        x[1] -= (-J[1][0] * e[0] + J[0][0] * e[1]) / det
    return x
