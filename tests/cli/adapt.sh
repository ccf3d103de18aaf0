# discretization.tolerance from the command line (docs/model-format.md "Adaptive nodes"): `mfrod
# check` prints it, a solve reports the loop in the summary and in result.json's adapt, a
# tolerance the loop cannot meet is exit 0 with a WARNING and "met": false, and a contradictory
# or bad tolerance exits 1 with file:line:col.
source "$(dirname "$0")/lib.sh"

cat >"$TMP/laid.yaml" <<'YAML'
rod: {length: 150, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: 1.0e7}
discretization: {nodes: 41, tolerance: 1.0e-6}
analysis: {steps: 1}
YAML
expect_exit 0 "$MFROD" check "$TMP/laid.yaml"
expect_grep '^  tolerance: 1e-06$' "$TMP/out" "check prints the tolerance"

expect_exit 0 "$MFROD" solve "$TMP/laid.yaml" -o "$TMP/o"
expect_grep '^    adaptive nodes     [0-9]+ nodes in [0-9]+ passes: error estimate .* <= tolerance 1e-06$' "$TMP/out" "the summary's line"
if python3 - "$TMP/o/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a = r["adapt"]
assert a["met"] is True and a["passes"] >= 2 and a["tolerance"] == 1e-6, a
assert a["nodes"] == r["nodes"] == len(r["steps"][-1]["nodes"]["s"]), a
e = [v for v in a["error_estimate"].values() if v is not None]
assert e and max(e) <= 1e-6 and "note" not in a, a
PY
then ok; else bad "result.json's adapt"; fi

# not met: a clump's kink on a cable (its error falls as the spacing there) at a tolerance of
# 1e-9 (Newton's at 1e-11) is past what the passes reach: exit 0, the WARNING line, "met": false
# and the reason
cat >"$TMP/clump.yaml" <<'YAML'
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [100, 0, 20]}}
point_loads: [{s: 60, force: [0, 0, -20000]}]
discretization: {nodes: 21, tolerance: 1.0e-9}
analysis: {steps: 2, tolerance: 1.0e-11}
YAML
expect_exit 0 "$MFROD" solve "$TMP/clump.yaml" -o "$TMP/o2"
expect_grep '^  WARNING: tolerance 1e-09 NOT MET: error estimate .* after [0-9]+ passes \(.*\); "met": false in result.json$' "$TMP/out" "the summary's warning"
if python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["adapt"]; assert a["met"] is False and a["note"] and a["passes"] >= 2, a' "$TMP/o2/result.json"
then ok; else bad "not met: the flag and the note"; fi

# bad and contradictory tolerances: the place of the value and the rule
expect_exit 1 "$MFROD" check "$TMP/laid.yaml" --set discretization.tolerance=0
expect_grep 'discretization.tolerance must be > 0 \(got 0\)' "$TMP/err" "a zero tolerance"
printf 'rod: {length: 100, EA: 1e7, weight: 10}\nends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 20]}}\ndiscretization:\n  positions: [0, 50, 100]\n  tolerance: 1.0e-6\n' >"$TMP/both.yaml"
expect_exit 1 "$MFROD" check "$TMP/both.yaml"
expect_grep 'both.yaml:5:14: error: discretization.tolerance and discretization.positions are exclusive' "$TMP/err" "tolerance with positions"
# a system adapts every line (docs/accuracy.md "Adaptive nodes of a system"): the system's
# tolerance, or a line's own; the summary's lines and result.json's adapt, the system's and each
# line's; a line's own positions with it are refused as on a one-line model
cat >"$TMP/sys.yaml" <<'YAML'
points:
  anchor: {position: [-300, 0, -100], fixed: xyz}
  buoy: {position: [-150, 0, -60], mass: 200, volume: 3.0}
bodies:
  platform: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}
lines:
  - name: lower
    rod: {length: 180, EA: 1.0e8, weight: 300}
    ends: {start: {point: anchor}, end: {point: buoy}}
  - name: upper
    rod: {length: 180, EA: 1.0e8, weight: 300}
    ends:
      start: {point: buoy}
      end: {body: platform, offset: [-20, 0, -10]}
    discretization: {nodes: 11, tolerance: 1.0e-7}
discretization: {nodes: 11, tolerance: 1.0e-6}
analysis: {steps: 2}
YAML
expect_exit 0 "$MFROD" solve "$TMP/sys.yaml" -o "$TMP/os"
expect_grep '^  adaptive nodes: [0-9]+ in all after [0-9]+ passes, every line.s error estimate <= its tolerance' "$TMP/out" "the system's summary line"
expect_grep '^ +adaptive nodes [0-9]+: error estimate .* <= tolerance 1e-07$' "$TMP/out" "a line's own tolerance in the summary"
if python3 - "$TMP/os/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a = r["adapt"]
assert a["met"] is True and a["passes"] >= 2, a
lines = {l["name"]: l for l in r["lines"]}
assert a["nodes"] == sum(l["nodes"] for l in r["lines"]), a
assert lines["lower"]["adapt"]["tolerance"] == 1e-6 and lines["upper"]["adapt"]["tolerance"] == 1e-7
for l in r["lines"]:
    la = l["adapt"]
    assert la["met"] is True and la["nodes"] == l["nodes"] > 11, la
    e = [v for v in la["error_estimate"].values() if v is not None]
    assert e and max(e) <= la["tolerance"], la
PY
then ok; else bad "a system's adapt in result.json"; fi
printf 'points:\n  a: {position: [-300, 0, -100], fixed: xyz}\n  b: {position: [0, 0, 0], fixed: xyz}\nlines:\n  - name: leg\n    rod: {length: 350, EA: 7.5e8, weight: 1100}\n    ends: {start: {point: a}, end: {point: b}}\n    discretization: {positions: [0, 100, 350], tolerance: 1.0e-6}\n' >"$TMP/sysp.yaml"
expect_exit 1 "$MFROD" check "$TMP/sysp.yaml"
expect_grep 'sysp.yaml:8:.*: error: lines.0.discretization.tolerance and discretization.positions are exclusive' "$TMP/err" "a line's tolerance with its positions"
# a system's tolerance that no line takes (each gives its own discretization) would adapt
# nothing: refused, at its place
printf 'points:\n  a: {position: [-300, 0, -100], fixed: xyz}\n  b: {position: [0, 0, 0], fixed: xyz}\nlines:\n  - name: leg\n    rod: {length: 350, EA: 7.5e8, weight: 1100}\n    ends: {start: {point: a}, end: {point: b}}\n    discretization: {nodes: 21}\ndiscretization: {tolerance: 1.0e-6}\n' >"$TMP/sysn.yaml"
expect_exit 1 "$MFROD" check "$TMP/sysn.yaml"
expect_grep 'sysn.yaml:9:.*: error: discretization.tolerance reaches no line' "$TMP/err" "a system's tolerance no line takes"
# seabed friction has its estimate: accepted and met on a sliding laid line; through a change
# of length (the estimate's slip reference would be on a moved node set) refused with its place
cat >"$TMP/fric.yaml" <<'YAML'
rod: {length: 150, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: 1.0e5, friction: 0.3}
discretization: {nodes: 41, tolerance: 1.0e-5}
analysis: {steps: 1}
stages: [{steps: 2, set: {ends.end.position: [118, 10, 50]}}]
YAML
expect_exit 0 "$MFROD" solve "$TMP/fric.yaml" -o "$TMP/of"
expect_grep '^    adaptive nodes     [0-9]+ nodes in [0-9]+ passes: error estimate .* <= tolerance 1e-05$' "$TMP/out" "friction adapts"
if python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); assert all(s["error_estimate"]["position"] is not None for s in r["steps"]), r["steps"]' "$TMP/of/result.json"
then ok; else bad "friction: every step has its estimate"; fi
printf 'stages: [{steps: 2, set: {rod.length: 160}}]\n' >"$TMP/len.yaml"
sed '/^stages/d' "$TMP/fric.yaml" >>"$TMP/len.yaml"
expect_exit 1 "$MFROD" check "$TMP/len.yaml"
expect_grep 'len.yaml:5:.*: error: discretization.tolerance needs the error estimate, which seabed friction does not have through a change of length \(stages.0 sets rod.length\)' "$TMP/err" "friction through a change of length"
# the snap-through adapted (examples/snap_through.yaml, issue 14): met, the limit point where the
# shooting reference has it (Q* = -8.2182091469 at stage parameter (Q* - 0.1) / (-12.4273137),
# 0.669349), and stage 1's unstable steps one unbroken stretch past the limit, each with its
# negative eigenvalue (the stability check's rounding once put unstable steps before it)
expect_exit 0 "$MFROD" solve "$SRC/examples/snap_through.yaml" --set discretization.tolerance=1e-6 -o "$TMP/os"
expect_grep '^    adaptive nodes     [0-9]+ nodes in [0-9]+ passes: error estimate .* <= tolerance 1e-06$' "$TMP/out" "the snap-through adapts"
expect_grep '^  snap-through: limit point at stage 1 parameter 0\.66934[89]' "$TMP/out" "the snap-through's limit point"
if python3 - "$TMP/os/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
st = [s for s in r["steps"] if s["stage"] == 1]
flags = "".join("s" if s["stable"] else "u" for s in st)
assert flags.strip("s") and set(flags.strip("s")) == {"u"}, flags
assert flags.startswith("s" * 7), flags
for s in st:
    assert (s["negative_eigenvalues"] > 0) == (not s["stable"]) == (s["lowest_eigenvalue"] < 0), s
PY
then ok; else bad "the adapted snap-through's stable and unstable steps"; fi
finish
