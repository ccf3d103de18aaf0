# Systems through the command line (docs/systems.md): a three-leg spread mooring solved, its
# result.json (points, bodies with 6x6 stiffness, each line's steps), history.csv, system.pvd and
# every line's VTK read back by VTK; --json; an unstable system is exit 2; a MoorDyn file imported
# and solved (its lines balance the body); a system refused before anything is written.
source "$(dirname "$0")/lib.sh"

PY=/usr/bin/python3
cat >"$TMP/spread.yaml" <<'EOF'
title: Three-leg spread mooring
points:
  a1: {position: [800, 0, -200], fixed: xyz}
  a2: {position: [-400, 692.8203230275509, -200], fixed: xyz}
  a3: {position: [-400, -692.8203230275509, -200], fixed: xyz}
bodies:
  platform:
    position: [0, 0, 0, 0, 0, 0]
    fixed: [z, roll, pitch]
    force: [1.0e6, 0, 0, 0, 0, 0]
lines:
  - name: leg1
    rod: {segments: [{length: 850, EA: 7.5e8, weight: 1300}]}
    ends: {start: {point: a1}, end: {body: platform, offset: [20, 0, -10]}}
  - name: leg2
    rod: {segments: [{length: 850, EA: 7.5e8, weight: 1300}]}
    ends: {start: {point: a2}, end: {body: platform, offset: [-10, 17.320508075688775, -10]}}
  - name: leg3
    rod: {segments: [{length: 850, EA: 7.5e8, weight: 1300}]}
    ends: {start: {point: a3}, end: {body: platform, offset: [-10, -17.320508075688775, -10]}}
seabed: {z: -200, stiffness: 1.0e5}
discretization: {nodes: 31}
analysis: {steps: 4}
EOF

expect_exit 0 "$MFROD" solve "$TMP/spread.yaml" -o "$TMP/res"
expect_grep 'system of 3 lines' "$TMP/out" "summary"
expect_grep 'body  platform' "$TMP/out" "summary names the body"
expect_grep 'line leg2 ' "$TMP/out" "summary names the lines"
for f in result.json history.csv system.pvd lines/leg1/step_0004.vtp lines/leg3/step_0001.csv; do
  if [ -f "$TMP/res/$f" ]; then ok; else bad "no $f"; fi
done

# The document: the body's force balances the load, its stiffness is 6x6 and finite, each line's
# steps are the system's, and the lines' end forces sum to the force on the body.
"$PY" - "$TMP/res" >"$TMP/check.out" 2>&1 <<'PY'
import json, math, os, sys
d = sys.argv[1]
doc = json.load(open(os.path.join(d, "result.json")))
assert doc["system"] is True and doc["converged"] is True
steps = doc["steps"]
assert len(steps) == 4, len(steps)
last = steps[-1]
assert last["stable"] is True
b = last["bodies"]["platform"]
assert abs(b["force"][0] + 1.0e6) < 1e-6 * 1.0e6, b["force"]  # the lines hold the load
assert abs(b["force"][1]) < 1e-3 and abs(b["force"][5]) < 1e-2, b["force"]
K = b["stiffness"]
assert len(K) == 6 and all(len(r) == 6 for r in K)
assert all(v is not None and math.isfinite(v) for r in K for v in r)
assert K[0][0] > 0 and K[1][1] > 0 and K[5][5] > 0
assert abs(K[0][1] - K[1][0]) < 1e-6 * K[0][0]  # conservative: symmetric
assert len(doc["lines"]) == 3
fx = 0.0
for l in doc["lines"]:
    assert len(l["steps"]) == 4
    fx += last["lines"][l["name"]]["end_force"][0]
assert abs(fx - b["force"][0]) < 1e-9 * 1e6, (fx, b["force"][0])
assert "a1" in last["points"] and "stiffness" not in last["points"]["a1"]  # an anchor
hist = open(os.path.join(d, "history.csv")).read().splitlines()
assert len(hist) == 5 and "platform_x" in hist[0] and "leg1_end_tension" in hist[0], hist[0]
pvd = open(os.path.join(d, "system.pvd")).read()
assert pvd.count("<DataSet") == 12 and 'file="lines/leg2/step_0004.vtp"' in pvd
print("ok")
PY
if grep -q '^ok$' "$TMP/check.out"; then ok; else bad "result.json of the system:"; sed 's/^/  /' "$TMP/check.out" >&2; fi

# Every line's last VTK read by VTK: as many points as its nodes, at the nodes' positions.
if "$PY" -c 'import vtkmodules.vtkIOXML' 2>/dev/null; then
  "$PY" - "$TMP/res" >"$TMP/vtk.out" 2>&1 <<'PY'
import json, os, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
d = sys.argv[1]
doc = json.load(open(os.path.join(d, "result.json")))
for l in doc["lines"]:
    r = vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(d, "lines", l["name"], "step_0004.vtp"))
    r.Update()
    pd = r.GetOutput()
    nodes = l["steps"][-1]["nodes"]
    assert pd.GetNumberOfPoints() == len(nodes["s"]), l["name"]
    p = pd.GetPoint(pd.GetNumberOfPoints() - 1)
    assert abs(p[0] - nodes["x"][-1]) < 1e-9 * 1e3 and abs(p[2] - nodes["z"][-1]) < 1e-9 * 1e3
print("ok")
PY
  if grep -q '^ok$' "$TMP/vtk.out"; then ok; else bad "the lines' VTK:"; sed 's/^/  /' "$TMP/vtk.out" >&2; fi
else
  bad "$PY cannot import vtk: install python3-vtk9 (scripts/install-deps.sh)"
fi

# --json prints the document and nothing else on standard output.
expect_exit 0 "$MFROD" solve "$TMP/spread.yaml" -o "$TMP/out2" --json --quiet
if "$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["system"]' "$TMP/out"; then ok; else bad "--json is not the document"; fi

# A platform whose own yaw stiffness is negative and larger than the legs': every step converges
# to an unstable equilibrium, exit 2, the steps written.
expect_exit 2 "$MFROD" solve "$TMP/spread.yaml" -o "$TMP/out3" --quiet \
  --set 'bodies.platform.stiffness=[[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,-1.0e12]]'
expect_grep 'unstable' "$TMP/err" "the unstable equilibrium is reported"
if [ -f "$TMP/out3/result.json" ]; then ok; else bad "no result.json after a failure"; fi

# A sweep of the system: a row a load, with the platform's place and the legs' end tensions;
# the 1 MN row equals the single solve above.
printf 'bodies.platform.force\n"[5.0e5, 0, 0, 0, 0, 0]"\n"[1.0e6, 0, 0, 0, 0, 0]"\n' >"$TMP/cases.csv"
expect_exit 0 "$MFROD" sweep "$TMP/spread.yaml" "$TMP/cases.csv" -o "$TMP/sweep" --quiet
"$PY" - "$TMP/sweep/sweep.csv" "$TMP/res/result.json" >"$TMP/sweep.out" 2>&1 <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
doc = json.load(open(sys.argv[2]))
last = doc["steps"][-1]
assert len(rows) == 2 and all(r["status"] == "converged" for r in rows)
assert rows[0]["start_reaction_x"] == "" and "platform_yaw" in rows[0] and "leg3_end_tension" in rows[1]
x = float(rows[1]["platform_x"])
assert abs(x - last["bodies"]["platform"]["position"][0]) <= 1e-12 * max(1.0, abs(x)), x
T = float(rows[1]["leg2_end_tension"])
assert abs(T - last["lines"]["leg2"]["end_tension"]) <= 1e-12 * T, T
assert float(rows[0]["platform_x"]) < x  # half the load, less offset
print("ok")
PY
if grep -q '^ok$' "$TMP/sweep.out"; then ok; else bad "the system's sweep:"; sed 's/^/  /' "$TMP/sweep.out" >&2; fi

# A MoorDyn file imported and solved: its two lines balance the free buoy.
expect_exit 0 "$MFROD" import moordyn "$SRC/tests/data/moordyn/buoy.dat" -o "$TMP/buoy.yaml"
expect_exit 0 "$MFROD" solve "$TMP/buoy.yaml" -o "$TMP/buoy" --quiet
"$PY" - "$TMP/buoy" >"$TMP/buoy.out" 2>&1 <<'PY'
import json, os, sys
doc = json.load(open(os.path.join(sys.argv[1], "result.json")))
p2 = doc["steps"][-1]["points"]["p2"]
w = (1020 * 6.5 - 800) * 9.81  # its weight in water, up
assert abs(p2["force"][2] + w) < 1e-8 * w, p2
assert abs(p2["force"][0]) < 1e-8 * w, p2
print("ok")
PY
if grep -q '^ok$' "$TMP/buoy.out"; then ok; else bad "the MoorDyn buoy:"; sed 's/^/  /' "$TMP/buoy.out" >&2; fi

# A von Mises truss of two rods pushed through its limit (docs/systems.md, "auto and
# snap-through"; tests/test_system_arc.c checks the path against the closed form): under the
# default auto, exit 0, the summary's snap-through line at the limit 381.087 N / 1000 N, and the
# step it lands on marked in result.json, below the anchors.
cat >"$TMP/truss.yaml" <<'Y'
points:
  left: {position: [-10, 0, 0], fixed: xyz}
  right: {position: [10, 0, 0], fixed: xyz}
  apex: {position: [0, 0, 1], fixed: y, force: [0, 0, -1000]}
lines:
  - name: a
    rod: {length: 10.04987562112089, EI: 1.0e5, EA: 1.0e6, weight: 0}
    ends: {start: {point: left}, end: {point: apex}}
  - name: b
    rod: {length: 10.04987562112089, EI: 1.0e5, EA: 1.0e6, weight: 0}
    ends: {start: {point: right}, end: {point: apex}}
Y
# The one snap-through record of result.json $1 in stage $2: from a stable step on the upright
# side to a stable inverted one, its limit's load factor and stage parameter in [$3, $4] (the
# load factor 1 in a later stage), the run ending stable at the stage's end.
check_snap() {
  python3 - "$@" <<'PY'
import json, sys
steps = json.load(open(sys.argv[1]))["steps"]
stage, lo, hi = int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
snaps = [(k, s["snap_through"]) for k, s in enumerate(steps) if "snap_through" in s]
assert len(snaps) == 1, snaps
k, snap = snaps[0]
frm = steps[snap["from_step"] - 1]
assert steps[k]["stage"] == stage and frm["stage"] == stage and frm["stable"] and steps[k]["stable"]
assert frm["points"]["apex"]["position"][2] > 0 > steps[k]["points"]["apex"]["position"][2]
assert lo < snap["stage_parameter"] <= hi and snap["stage_parameter"] == frm["stage_parameter"], snap
assert snap["load_factor"] == (snap["stage_parameter"] if stage == 0 else 1), snap
assert steps[-1]["stage_parameter"] == 1 and steps[-1]["stable"]
PY
}
expect_exit 0 "$MFROD" solve "$TMP/truss.yaml" -o "$TMP/truss"
expect_grep '^  snap-through: limit point at load factor 0\.3810[0-9]*; from step [0-9]+ to step [0-9]+' "$TMP/out" "the system's snap-through line"
if check_snap "$TMP/truss/result.json" 0 0.3809 0.381088; then ok; else bad "the truss's snap-through record"; fi

# The same truss with 100 N on it in the static stage and a stage raising it to 1000 N: under
# auto the stage's limit is handed to arc length in its parameter (tau* = (381.087 - 100) / 900
# = 0.31232), the summary names the stage, the record has the stage parameter.
sed 's/force: \[0, 0, -1000\]/force: [0, 0, -100]/' "$TMP/truss.yaml" >"$TMP/truss2.yaml"
printf 'stages:\n  - steps: 10\n    set: {points.apex.force: [0, 0, -1000]}\n' >>"$TMP/truss2.yaml"
expect_exit 0 "$MFROD" solve "$TMP/truss2.yaml" -o "$TMP/truss2"
expect_grep '^  snap-through: limit point at stage 1 parameter 0\.312[0-9]*; from step [0-9]+ to step [0-9]+' "$TMP/out" "a later stage's snap-through line"
if check_snap "$TMP/truss2/result.json" 1 0.3117 0.312319; then ok; else bad "the staged truss's snap-through record"; fi
# Under load control the stage stops at its limit: exit 2, stage 1.
expect_exit 2 "$MFROD" solve "$TMP/truss2.yaml" -o "$TMP/truss3" --quiet --set analysis.control=load
expect_grep 'stage 1' "$TMP/err" "the stage's limit stops load control"

# A buoy of 107 kN net buoyancy between an anchor leg and a fixed fairlead (soak seed 15's, the
# platform left out), started 25 m down with the anchor leg longer than its way down to the
# seabed, along it and up: its laid part in compression, the first load step fails; the leg
# started again on a soft seabed, the stiffness raised back (docs/systems.md, "Robustness").
# Both legs end off the seabed: the buoy's place against two elastic catenaries (Irvine's
# closed form, solved here) to 1e-8 of the legs' length.
cat >"$TMP/buoy2.yaml" <<'Y'
points:
  anchor: {position: [213.286, 35.5602, -50], fixed: xyz}
  fairlead: {position: [5.90441, 0, -10], fixed: xyz}
  buoy: {position: [108.115, 0, -25], mass: 3626.5, volume: 14.1823}
lines:
  - name: lower
    rod: {segments: [{length: 143.689, EA: 1e+08, EI: 0, weight: 400}]}
    ends: {start: {point: anchor}, end: {point: buoy}}
    seabed: {z: -50, stiffness: 1e5}
  - name: upper
    rod: {segments: [{length: 143.689, EA: 1e+08, EI: 0, weight: 120}]}
    ends: {start: {point: buoy}, end: {point: fairlead}}
discretization: {nodes: 31}
Y
expect_exit 0 "$MFROD" solve "$TMP/buoy2.yaml" -o "$TMP/buoy2" --quiet
"$PY" - "$TMP/buoy2/result.json" >"$TMP/buoy2.out" 2>&1 <<'PY'
import json, math, sys
EA, L, B = 1e8, 143.689, (1025.0 * 14.1823 - 3626.5) * 9.80665
legs = [((213.286, 35.5602, -50.0), 400.0), ((5.90441, 0.0, -10.0), 120.0)]  # fixed end, weight
def newton(f, x):
    """Newton with a finite-difference Jacobian and halving, to a residual of 1e-12."""
    n = len(x)
    for _ in range(100):
        r = f(x)
        if max(abs(v) for v in r) < 1e-12:
            return x
        J = []
        for j in range(n):
            xp = list(x); xp[j] += 1e-7 * max(1.0, abs(x[j]))
            J.append([(a - b) / (xp[j] - x[j]) for a, b in zip(f(xp), r)])
        M = [[J[j][i] for j in range(n)] + [-r[i]] for i in range(n)]
        for c in range(n):
            p = max(range(c, n), key=lambda i: abs(M[i][c])); M[c], M[p] = M[p], M[c]
            for i in range(c + 1, n):
                m = M[i][c] / M[c][c]
                M[i] = [a - m * b for a, b in zip(M[i], M[c])]
        d = [0.0] * n
        for i in reversed(range(n)):
            d[i] = (M[i][n] - sum(M[i][k] * d[k] for k in range(i + 1, n))) / M[i][i]
        lam = 1.0
        while True:
            xn = [a + lam * b for a, b in zip(x, d)]
            if max(abs(v) for v in f(xn)) < max(abs(v) for v in r) or lam < 1e-3:
                break
            lam *= 0.5
        x = xn
    raise RuntimeError("no convergence")
def span(H, V, w):
    """The elastic catenary's horizontal and vertical span, V the vertical tension at its start."""
    x = H * L / EA + H / w * (math.asinh((V + w * L) / H) - math.asinh(V / H))
    z = (w * L * L / 2 + V * L) / EA + H / w * (math.hypot(1, (V + w * L) / H) - math.hypot(1, V / H))
    return x, z
guess = [[3.1e4, 2.1e4], [3.1e4, 1.2e4]]
def residual(P):
    f = [0.0, 0.0, B]
    for (a, w), g in zip(legs, guess):
        d = [P[c] - a[c] for c in range(3)]
        h = math.hypot(d[0], d[1])
        g[:] = newton(lambda u: [s - t for s, t in zip(span(u[0], u[1], w), (h, d[2]))], g)
        H, V = g
        f = [f[0] - H * d[0] / h, f[1] - H * d[1] / h, f[2] - (V + w * L)]
    return [v / B for v in f]
buoy = json.load(open(sys.argv[1]))["steps"][-1]["points"]["buoy"]
P = newton(residual, [127.7, 20.9, 61.8])
err = max(abs(a - b) for a, b in zip(buoy["position"], P))
assert err <= 1e-8 * L, (buoy["position"], P)
assert abs(buoy["force"][2] + B) <= 1e-8 * B, (buoy["force"], B)
print("ok", err)
PY
if grep -q '^ok' "$TMP/buoy2.out"; then ok; else bad "the buoy on a slack leg:"; sed 's/^/  /' "$TMP/buoy2.out" >&2; fi

# A line end on a body that does not exist: exit 1, the place, nothing written.
sed 's/body: platform, offset: \[20/body: platfrom, offset: [20/' "$TMP/spread.yaml" >"$TMP/bad.yaml"
expect_exit 1 "$MFROD" solve "$TMP/bad.yaml" -o "$TMP/bad"
expect_grep 'bad.yaml:[0-9]+:[0-9]+: error: .*platfrom' "$TMP/err" "the unknown body is located"
if [ ! -e "$TMP/bad" ]; then ok; else bad "a refused model wrote $TMP/bad"; fi

finish
