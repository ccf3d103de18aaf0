# Honest failure (issue 6, README "Failures"): every failure class gives exit 2, its message on
# standard error, and result.json with converged false, failure.kind, the place, the converged
# steps before it, and no non-finite number. A run whose last equilibrium is unstable is exit 2
# too (kind unstable_equilibrium, every step kept), or exit 0 with the warning when the model
# says analysis.allow_unstable: true; every step says whether it is "stable".
source "$(dirname "$0")/lib.sh"

# check_failure NAME KIND STEPS_AT_LEAST: the result document of a failed run.
check_failure() {
  if python3 - "$TMP/$1/result.json" "$2" "$3" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
kind, nmin = sys.argv[2], int(sys.argv[3])
assert d["converged"] is False, "converged"
f = d["failure"]
assert f["kind"] == kind, (f["kind"], kind)
assert f["reason"] and f["step"] >= 1 and f["stage"] >= 0, f
assert len(d["steps"]) >= nmin, len(d["steps"])
def finite(x):
    if isinstance(x, dict): return all(finite(v) for v in x.values())
    if isinstance(x, list): return all(finite(v) for v in x)
    if isinstance(x, float): return math.isfinite(x)
    return True
assert finite(d), "non-finite number"
PY
  then ok; else bad "$1: failure document (want kind $2)"; fi
}

# diverged: one Newton iteration allowed for a large rotation.
cat >"$TMP/diverged.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {force: [0, 0, -10]}
analysis: {steps: 4, max_iterations: 1}
Y
expect_exit 2 "$MFROD" solve "$TMP/diverged.yaml" -o "$TMP/diverged" --quiet
expect_grep 'did not converge \(diverged\): (Newton did not converge|line search failed)' "$TMP/err" "diverged message"
check_failure diverged diverged 0

# diverged, at the rounding floor: 41 nodes graded from a first spacing of 3e-7 m under EI = 1e5
# leave a residual of about eps EI / h^3 ~ 0.1 of the load scale that no correction can lower
# (it was once accepted as converged, its reactions 22 % short of the weight: soak fault 04).
python3 - "$TMP/floor.yaml" <<'PY'
import sys
h, L, n = 3e-7, 100.0, 41
# geometric grading from h to fill L: solve for the ratio by bisection
lo, hi = 1.0, 2.0
for _ in range(200):
    r = 0.5 * (lo + hi)
    if h * (r ** (n - 1) - 1) / (r - 1) > L: hi = r
    else: lo = r
pos, s = [0.0], 0.0
for k in range(n - 2):
    s += h * r ** k
    pos.append(s)
pos.append(L)
open(sys.argv[1], "w").write(
    "rod: {length: 100, EI: 100000, EA: 1.0e7, weight: 100}\n"
    "ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}\n"
    "discretization: {positions: [%s]}\nanalysis: {steps: 1}\n" % ", ".join(repr(p) for p in pos))
PY
expect_exit 2 "$MFROD" solve "$TMP/floor.yaml" -o "$TMP/floor" --quiet
expect_grep '\(diverged\): the residual stalled at [0-9.e-]+, above the tolerance, with corrections at rounding level' "$TMP/err" "rounding-floor message"
check_failure floor diverged 0

# singular_tangent: a rod on one pin, loaded across, may swing freely; the unknown is named.
cat >"$TMP/singular.yaml" <<'Y'
rod: {length: 10, EI: 100, EA: 1.0e6}
ends:
  start: {position: [0, 0, 0]}
  end: {force: [0, 0, -10]}
Y
expect_exit 2 "$MFROD" solve "$TMP/singular.yaml" -o "$TMP/singular" --quiet
expect_grep '\(singular_tangent\): singular tangent .* at node [0-9]+ \(s = [0-9.e+-]+\), (position|slope) [xyz]' "$TMP/err" "singular unknown named"
check_failure singular singular_tangent 0

# non_finite: a stretch beyond the hooke law's range (1000 times the length).
cat >"$TMP/overstretch.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: 1.0e6}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [2000, 0, 0]}
Y
expect_exit 2 "$MFROD" solve "$TMP/overstretch.yaml" -o "$TMP/overstretch" --quiet
expect_grep "\(non_finite\): non-finite residual or stretch out of the law's range" "$TMP/err" "non-finite message"
check_failure overstretch non_finite 0

# invalid_state: a stage turns a clamp's tangent through zero; stage 0's steps are kept.
expect_exit 2 "$MFROD" solve "$SRC/fuzz/regressions/solve/stage-tangent-through-zero.yaml" -o "$TMP/invalid" --quiet
expect_grep '\(invalid_state\): the stage moves the model through an invalid state: ends.start.tangent must not be zero' "$TMP/err" "invalid-state message"
check_failure invalid invalid_state 2

# The balance check: a 3 mm rod (EI/L^2 = 111 N) balances its forces to 1e-9 of the load scale
# on 41 and on 161 nodes (where the rounding of positions held in one double left 3.4e-9, before
# the Newton iteration kept their low part: newton.c): exit 0, every step saying by how much.
# (A step above 1e-9 fails as precision_floor.)
cat >"$TMP/floor.yaml" <<'Y'
rod: {length: 0.003, EI: 1.0e-3, EA: 1.0e4}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {position: [0.0025, 0, 0.001]}
discretization: {nodes: 161}
Y
expect_exit 0 "$MFROD" solve "$TMP/floor.yaml" -o "$TMP/floor" --quiet
if python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert all(0 <= s['balance'] <= 1e-9 for s in d['steps']), [s['balance'] for s in d['steps']]
" "$TMP/floor/result.json"; then ok; else bad "floor: balance of every step within 1e-9"; fi
expect_exit 0 "$MFROD" solve "$TMP/floor.yaml" -o "$TMP/floor41" --quiet --set discretization.nodes=41
if python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert all(s['balance'] <= 1e-9 and s['balance_moment'] is not None for s in d['steps'])
" "$TMP/floor41/result.json"; then ok; else bad "floor41: balance of every step"; fi

# A shallow arch (an extensible rod pinned at both ends, pushed 5 % shorter, buckled upwards),
# then pressed down by a point load. Off-centre, the arch snaps through at a limit point; at the
# centre, it first passes an asymmetric bifurcation (the symmetric path goes on, unstable), then
# fails at the symmetric limit point from an unstable state.
arch() {
  cat <<Y
rod: {length: 1, EI: 1, EA: 1.0e5}
ends:
  start: {position: [0, 0, 0], fixed: xz}
  end: {position: [1, 0, 0], fixed: xz}
point_loads: [{s: $1, force: [0, 0, 0.5]}]
analysis: {steps: 1}
stages:
  - {steps: 10, set: {ends.end.position: [0.95, 0, 0]}}
  - {steps: 1, set: {point_loads.0.force: [0, 0, 0]}}
  - {steps: 40, set: {point_loads.0.force: [0, 0, -200]}}
Y
}
arch 0.4 >"$TMP/arch_limit.yaml"
expect_exit 2 "$MFROD" solve "$TMP/arch_limit.yaml" -o "$TMP/limit" --quiet
expect_grep '\(limit_point\): .*limit point: the stiffness of the least stiff mode fell to' "$TMP/err" "limit-point message"
check_failure limit limit_point 12
arch 0.5 >"$TMP/arch_bif.yaml"
expect_exit 2 "$MFROD" solve "$TMP/arch_bif.yaml" -o "$TMP/bif" --quiet
expect_grep '\(unstable_path\): .*the last converged equilibrium is unstable' "$TMP/err" "unstable-path message"
check_failure bif unstable_path 12
# ... and the steps after the bifurcation are flagged unstable, those before it stable.
if python3 - "$TMP/bif/result.json" <<'PY'
import json, sys
st = json.load(open(sys.argv[1]))["steps"]
flags = [s["stable"] for s in st]
assert flags[0] is True and flags[-1] is False, flags
k = flags.index(False)
assert all(flags[:k]) and not any(flags[k:]), flags   # one crossing
assert st[k]["stage"] == 3, st[k]["stage"]            # while the load presses down
PY
then ok; else bad "bifurcation: stable flags along the path"; fi

# A clamped-clamped strip shortened by 3 %, buckled upwards, then pressed down off-centre
# (s = 0.45) to 800 N in 10 steps: its stable path ends at a limit point at 15.007 N (stage
# parameter 0.018759; 41 and 81 nodes agree to 1e-6), inside the first step. That step lands
# on an unstable equilibrium, and Newton fails in the halved sub-steps that bracket it: the
# bracket goes on halving down to its width, and the fold is handed to arc length, whose path
# past it winds into ever more unstable modes: limit_point, with the fold's parameter (the
# bracket used to end at the first failed sub-step and go on by plain load control, reported
# as a bifurcation, unstable_path, with the advice to perturb the model).
cat >"$TMP/strip.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: 1.0e5}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {position: [1, 0, 0], tangent: [1, 0, 0]}
point_loads: [{s: 0.45, force: [0, 0, 5]}]
discretization: {nodes: 41}
analysis: {steps: 1}
stages:
  - {steps: 10, set: {ends.end.position: [0.97, 0, 0]}}
  - {steps: 1, set: {point_loads.0.force: [0, 0, 0]}}
  - {steps: 10, set: {point_loads.0.force: [0, 0, -800]}}
Y
expect_exit 2 "$MFROD" solve "$TMP/strip.yaml" -o "$TMP/strip" --quiet
expect_grep '\(limit_point\): .*arc length over the limit at stage parameter 0\.01875[89]' "$TMP/err" "strip: limit point at 15.007 N"
check_failure strip limit_point 12

# Unstable at the end: a perfectly straight pinned column (EI = L = 1) under P = 2.541 Pcr,
# Pcr = pi^2, is exit 2 with failure.kind unstable_equilibrium, its 10 steps written, the last
# one unstable; with analysis.allow_unstable: true it is exit 0 and the summary warns.
cat >"$TMP/column.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xz}
  end: {position: [1, 0, 0], fixed: z, force: [-25.078665, 0, 0]}
analysis: {steps: 10}
Y
expect_exit 2 "$MFROD" solve "$TMP/column.yaml" -o "$TMP/column" --quiet
expect_grep 'stage 0 step 10 is unstable \(unstable_equilibrium\): the last equilibrium is unstable \(lowest eigenvalue -[0-9.e-]+, [0-9]+ negative\)' "$TMP/err" "unstable-equilibrium message"
check_failure column unstable_equilibrium 10
if python3 - "$TMP/column/result.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
st = d["steps"]
assert len(st) == 10 and st[-1]["stable"] is False, [s["stable"] for s in st]
assert d["failure"]["step"] == 10 and d["failure"]["load_factor"] == 1, d["failure"]
assert st[0]["stable"] is True and d["summary"]["unstable_steps"] >= 1
# analysis.control auto: the bifurcation at Pcr/P = 1/2.541 is found and left for the buckled
# branch, which loses its stability where the ends cross (2.18 Pcr, a limit point by the
# criterion of docs/stability.md), and the path ends there unstable.
crit = [s["critical"] for s in st if "critical" in s]
assert len(crit) == 2, crit
assert crit[0]["kind"] == "bifurcation" and crit[0]["switched"] is True, crit
assert abs(crit[0]["load_factor"] - 1 / 2.541) < 1e-3, crit
assert abs(crit[1]["load_factor"] * 2.541 - 2.18) < 0.01 and crit[1]["switched"] is False, crit
assert abs(st[4]["nodes"]["z"][10]) > 0.3   # buckled after the switch
PY
then ok; else bad "column: unstable equilibrium kept and flagged"; fi
expect_exit 0 "$MFROD" solve "$TMP/column.yaml" -o "$TMP/column" --set analysis.allow_unstable=true
expect_grep 'WARNING: [0-9]+ of 10 equilibria are UNSTABLE \(from stage 0 step [0-9]+, load factor 0\.[0-9]+\)' "$TMP/out" "unstable warning"
expect_exit 0 "$MFROD" solve "$TMP/column.yaml" -o "$TMP/column" --json --quiet --set analysis.allow_unstable=true
expect_grep 'warning: [0-9]+ equilibria are unstable, from stage 0 step [0-9]+' "$TMP/err" "unstable warning with --json"
if python3 - "$TMP/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["converged"] is True and "failure" not in d and d["summary"]["unstable_steps"] >= 1
assert d["steps"][0]["stable"] is True and d["steps"][-1]["stable"] is False
PY
then ok; else bad "column: allow_unstable"; fi
# Under arc length the straight column switches at its bifurcation (Pcr/P = 0.3936) onto the
# buckled branch, which loses stability where the ends cross (2.18 Pcr, docs/stability.md): it
# ends unstable, exit 2, buckled.
expect_exit 2 "$MFROD" solve "$TMP/column.yaml" -o "$TMP/arc" --set analysis.control=arc_length --quiet
expect_grep 'stage 0 step [0-9]+ is unstable \(unstable_equilibrium\)' "$TMP/err" "arc length: buckled path unstable"
if python3 - "$TMP/arc/result.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = [s["critical"] for s in d["steps"] if "critical" in s]
assert any(x["kind"] == "bifurcation" and abs(x["stage_parameter"] - 0.39355) < 1e-3 for x in c), c
assert max(abs(z) for z in d["steps"][-1]["nodes"]["z"]) > 0.3   # buckled, not straight
PY
then ok; else bad "arc length: switched at the bifurcation"; fi
printf 'rod: {length: 1, EI: 1, EA: .inf}\nends: {start: {position: [0, 0, 0]}, end: {position: [1, 0, 0]}}\nanalysis:\n  control: arc_length\n' >"$TMP/arc.yaml"
expect_exit 0 "$MFROD" solve "$TMP/arc.yaml" -o "$TMP/arc" --quiet
# The same column with a small lateral imperfection follows the stable post-buckled branch (to
# 2 Pcr: past 2.18 Pcr its ends have crossed and the branch is unstable, docs/stability.md).
cat >"$TMP/buckled.yaml" <<'Y'
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xz}
  end: {position: [1, 0, 0], fixed: z, force: [-19.739209, 0, 0]}
point_loads: [{s: 0.5, force: [0, 0, 0.0987]}]
analysis: {steps: 20}
stages: [{steps: 1, set: {point_loads.0.force: [0, 0, 0]}}]
Y
expect_exit 0 "$MFROD" solve "$TMP/buckled.yaml" -o "$TMP/buckled" --json --quiet
if python3 - "$TMP/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["summary"]["unstable_steps"] == 0 and all(s["stable"] for s in d["steps"])
assert abs(d["steps"][-1]["nodes"]["z"][10]) > 0.3   # buckled, not straight
PY
then ok; else bad "buckled column: stable"; fi
grep -q UNSTABLE "$TMP/err" && bad "buckled column warned" || ok

# slack: a weightless cable without bending stiffness between held points closer than its
# length has no equilibrium shape; it fails before any step (README "Failures and stability").
cat >"$TMP/slack.yaml" <<'Y'
rod: {length: 100, EI: 0, EA: 1.0e7, weight: 0}
ends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 0]}}
analysis: {initial: straight}
Y
expect_exit 2 "$MFROD" solve "$TMP/slack.yaml" -o "$TMP/slack" --quiet
expect_grep 'did not converge \(slack\): the line is slack between s = 0 and s = 100' "$TMP/err" "slack message"
check_failure slack slack 0
# With its weight the same cable started straight converges first to the line compressed (an
# unstable equilibrium); the start is escaped and the run ends on the hanging catenary, exit 0.
expect_exit 0 "$MFROD" solve "$TMP/slack.yaml" -o "$TMP/escaped" --set rod.weight=100 --json --quiet
if python3 - "$TMP/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
e = d["steps"][0]["escaped_start"]
assert e["lowest_eigenvalue"] < 0 and e["negative_eigenvalues"] > 0, e
assert e["by"] == "mode", e                                 # along its least unstable mode
assert all(s["stable"] for s in d["steps"]) and "escaped_start" not in d["steps"][1]
assert min(d["steps"][-1]["nodes"]["tension"]) > 0       # hanging, not compressed
assert min(d["steps"][-1]["nodes"]["z"]) < -20
PY
then ok; else bad "slack catenary started straight: escaped"; fi

finish
