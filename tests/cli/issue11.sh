# Issue 11's examples through the command line (docs/issue11-audit.md): what `mfrod solve` does
# with the models the issue names, where no other command-line test runs them.
source "$(dirname "$0")/lib.sh"

# solved NAME WHAT: `mfrod solve $TMP/NAME.yaml` exits 0 and the Python on stdin passes on its
# result.json (d: the document; json, math and sys imported); `bad WHAT` otherwise.
solved() {
  expect_exit 0 "$MFROD" solve "$TMP/$1.yaml" -o "$TMP/$1" --quiet
  if python3 -c 'import json, math, sys; d = json.load(open(sys.argv[1])); exec(sys.stdin.read())' \
    "$TMP/$1/result.json"; then ok; else bad "$2"; fi
}

# The pinned column (L = EI = 1, EA = .inf) with Q = 0.01 at mid-span under 1.2 Pcr and the
# default 10 steps. Plain load control lands step 9 on the branch deflected against Q (the
# issue's +0.0041 at step 8, -0.0023 at step 9) and ends unstable: exit 2. The default control
# keeps the stable branch: every step stable and deflected with Q, exit 0.
cat >"$TMP/column.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xz}
  end: {position: [1, 0, 0], fixed: z, force: [-11.843525281307231, 0, 0]}
point_loads: [{s: 0.5, force: [0, 0, 0.01]}]
discretization: {nodes: 41}
Y
expect_exit 0 "$MFROD" solve "$TMP/column.yaml" -o "$TMP/auto" --quiet
expect_exit 2 "$MFROD" solve "$TMP/column.yaml" -o "$TMP/load" --quiet --set analysis.control=load
if python3 - "$TMP/auto/result.json" "$TMP/load/result.json" <<'PY'
import json, sys
a, l = (json.load(open(p)) for p in sys.argv[1:3])
mid = lambda s: s["nodes"]["z"][20]
assert a["converged"] is True and len(a["steps"]) == 10
assert all(s["stable"] and mid(s) > 0 for s in a["steps"]), [mid(s) for s in a["steps"]]
assert l["failure"]["kind"] == "unstable_equilibrium", l["failure"]
assert mid(l["steps"][7]) > 0 and mid(l["steps"][8]) < 0 and not l["steps"][8]["stable"]
# the first 8 steps are the same equilibria either way
for k in range(8):
    assert abs(mid(a["steps"][k]) - mid(l["steps"][k])) < 1e-9, k
PY
then ok; else bad "column with Q = 0.01: stable branch under auto, wrong branch under load"; fi

# The same column in 3D at 1.5 Pcr (the end a roller on the x axis) with Q = 1e-9 at mid-span
# along (0, 1, 1)/sqrt 2: a near symmetry about the chord (it ended diverged). Exit 0, every step
# stable, buckled in the load's plane and along the load, the mid-span deflection the elastica's
# k/K = 0.3942879028 (the imperfection moves it by 1e-12) within 1e-6 on 21 nodes.
cat >"$TMP/column3d.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xyz}
  end: {position: [1, 0, 0], fixed: yz, force: [-14.804406601634037, 0, 0]}
point_loads: [{s: 0.5, force: [0, 7.0710678118654752e-10, 7.0710678118654752e-10]}]
discretization: {nodes: 21}
Y
solved column3d "3D column with Q = 1e-9 across its chord: the stable branch in the load's plane" <<'PY'
st = d["steps"]
assert d["converged"] is True and len(st) == 10 and all(s["stable"] for s in st)
y, z = st[-1]["nodes"]["y"][10], st[-1]["nodes"]["z"][10]
assert y > 0 and abs(y - z) < 1e-8 * math.hypot(y, z), (y, z)
assert abs(math.hypot(y, z) - 0.3942879028) < 1e-6, math.hypot(y, z)
PY

# A lazy wave whose buoyancy is a rod.load table, resting on a seabed, solved without staging
# the buoyancy (it used to diverge at 1/1024 of the first step): exit 0, every step stable, a
# touchdown, and the reactions carry the net weight the seabed does not (never more).
cat >"$TMP/lazy.yaml" <<'Y'
rod:
  length: 1400
  EI: 0
  EA: 6.0e8
  weight: 900
  load: {s: [0, 699.9995, 700.0005, 949.9995, 950.0005, 1400],
         value: [[0,0,0], [0,0,0], [0,0,1600], [0,0,1600], [0,0,0], [0,0,0]]}
ends: {start: {position: [0, 0, 0]}, end: {position: [1000, 0, 500]}}
seabed: {z: 0, stiffness: 1.0e9}
discretization: {nodes: 113}
Y
solved lazy "lazy wave with a load table" <<'PY'
st = d["steps"]
assert d["converged"] is True and all(s["stable"] for s in st)
r = st[-1]["reactions"]
assert abs(r["start"][0] + r["end"][0]) < 1e-8 * abs(r["end"][0])   # no horizontal load
net = 900 * 1400 - 1600 * 250
assert 0 < r["start"][2] + r["end"][2] < net
assert min(st[-1]["nodes"]["z"]) > -0.01                              # on the bed, not through it
PY

# The perfect pinned column in 3D at 1.5 Pcr (a roller on the x axis, fixed: yz; a point load of
# 1e-30 along y makes it spatial): it buckles at Pcr into a family turned about its chord. The
# default control switches at the bifurcation, holds that rotation (docs/stability.md, *The
# rotation about the chord*) and ends on the planar elastica, stable, with the rotation's zero
# eigenvalue reported apart. The elastica: P/Pcr = (2K(k)/pi)^2, mid-span 2k/sqrt(P/EI).
cat >"$TMP/column3d.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xyz}
  end: {position: [1, 0, 0], fixed: yz, force: [-14.804406601634037, 0, 0]}
point_loads: [{s: 0.3, force: [0, 1.0e-30, 0]}]
discretization: {nodes: 41}
Y
solved column3d "perfect 3D column: the buckled branch by branch switching" <<'PY'
def K(k):
    a, b = 1.0, math.sqrt(1 - k * k)
    for _ in range(40): a, b = (a + b) / 2, math.sqrt(a * b)
    return math.pi / (2 * a)
lo, hi = 0.0, 0.99
for _ in range(200):
    k = (lo + hi) / 2
    if (2 * K(k) / math.pi) ** 2 < 1.5: lo = k
    else: hi = k
P = 1.5 * math.pi ** 2
ref = 2 * k / math.sqrt(P)
s = d["steps"][-1]
mid = math.hypot(s["nodes"]["y"][20], s["nodes"]["z"][20])
assert s["stable"] and abs(mid - ref) < 1e-6, (mid, ref)
assert abs(s["neutral_eigenvalue"]) < 1e-5 and s["lowest_eigenvalue"] > 0.05, s
bif = [t["critical"] for t in d["steps"] if "critical" in t]
assert len(bif) == 1 and bif[0]["kind"] == "bifurcation" and abs(bif[0]["stage_parameter"] - 2 / 3) < 1e-3, bif
PY

# A soft strip held shorter than its length (D7; docs/stability.md, *Soft starts*): L = EI = 1,
# clamped along x at both ends 0.5 apart, no load. Started straight it is compressed far past its
# buckling load; the start's continuation in EI reaches the buckled shape with no staging. The
# inextensible clamped elastica: d/L = 2E(k)/K(k) - 1, P = EI (4K(k)/L)^2 (EA = 1e6 moves it by
# about 1e-4, hence 1e-3; the inextensible strip, EA = .inf, whose straight start carries no
# compression, is held to 1e-6).
for EA in 1.0e6 .inf; do
name=strip$([ "$EA" = .inf ] && echo _inextensible)
cat >"$TMP/$name.yaml" <<Y
rod: {length: 1, EI: 1, EA: $EA}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {position: [0.5, 0, 0], tangent: [1, 0, 0]}
discretization: {nodes: 41}
Y
TOL=$([ "$EA" = .inf ] && echo 1e-6 || echo 1e-3) solved "$name" "soft clamped strip (EA $EA): no staging, the clamped elastica" <<'PY'
def KE(k):
    a, b, c, s, p = 1.0, math.sqrt(1 - k * k), k, 0.0, 1.0
    s = c * c / 2
    for _ in range(40):
        a, b, c = (a + b) / 2, math.sqrt(a * b), (a - b) / 2
        p *= 2
        s += p * c * c / 2
    K = math.pi / (2 * a)
    return K, K * (1 - s)
lo, hi = 0.0, 0.9999
for _ in range(200):
    k = (lo + hi) / 2
    K, E = KE(k)
    if 2 * E / K - 1 > 0.5: lo = k
    else: hi = k
P = (4 * K) ** 2
st = d["steps"][-1]
assert st["stable"], st["lowest_eigenvalue"]
import os
tol = float(os.environ["TOL"])
assert abs(st["reactions"]["start"][0] - P) < tol * P, (st["reactions"]["start"], P)
assert abs(st["reactions"]["end"][0] + P) < tol * P
PY
done

# A cable end sliding along x (fixed: yz, EI = 0), pulled by H = 3000 N: the default start
# (initial: auto) solves it, the end where the elastic catenary puts it,
# x = 2 (H/w) asinh(wL / 2H) + H L / EA (the ends level: V = wL/2 at each).
cat >"$TMP/slide.yaml" <<'Y'
rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0], fixed: yz, force: [3000, 0, 0]}
discretization: {nodes: 41}
Y
solved slide "sliding cable end under initial: auto" <<'PY'
s = d["steps"][-1]
x = 2 * 30.0 * math.asinh(5000.0 / 3000.0) + 3000.0 * 100 / 1e7
assert s["stable"] and abs(s["nodes"]["x"][-1] - x) < 1e-7 * 100, (s["nodes"]["x"][-1], x)
assert abs(s["reactions"]["end"][2] - 5000) < 1e-6 and abs(s["reactions"]["start"][0] + 3000) < 1e-6
PY

finish
