# discretization.refine from the command line (docs/model-format.md "Grading by hand"): `mfrod
# check` prints the entries, --set reaches them, a line of a system takes its own, a solve puts
# the point on a node with its spacing, and a bad entry exits 1 with file:line:col.
source "$(dirname "$0")/lib.sh"

cat >"$TMP/laid.yaml" <<'YAML'
rod: {length: 150, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: 1.0e7}
discretization:
  nodes: 21
  refine: [{s: 85.3, spacing: 0.005}, {s: 150, spacing: 0.5}]
analysis: {steps: 1}
YAML
expect_exit 0 "$MFROD" check "$TMP/laid.yaml"
expect_grep '^  refine:$' "$TMP/out" "check prints refine"
expect_grep '^    - s: 85.3$' "$TMP/out" "first entry's s"
expect_grep '^      spacing: 0.005$' "$TMP/out" "first entry's spacing"
expect_exit 0 "$MFROD" check "$TMP/laid.yaml" --set discretization.refine.0.spacing=0.05
expect_grep '^      spacing: 0.05$' "$TMP/out" "--set an entry's spacing"

expect_exit 0 "$MFROD" solve "$TMP/laid.yaml" -o "$TMP/o" --quiet
if python3 - "$TMP/o/result.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["steps"][-1]["nodes"]["s"]
j = s.index(85.3)
assert abs(s[j] - s[j - 1] - 0.005) < 1e-12 and abs(s[j + 1] - s[j] - 0.005) < 1e-12, s[j - 1:j + 2]
assert s[0] == 0 and s[-1] == 150 and abs(s[-1] - s[-2] - 0.5) < 1e-12, s[-3:]
d = [b - a for a, b in zip(s, s[1:])]
assert all(x > 0 for x in d) and max(max(x / y, y / x) for x, y in zip(d, d[1:])) <= 1.2 + 1e-9
PY
then ok; else bad "the solved nodes follow the grading"; fi

# bad entries: the place of the value and the rule
printf 'rod: {length: 100, EA: 1e7, weight: 10}\nends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 20]}}\ndiscretization:\n  refine: [{s: 120, spacing: 0.1}]\n' >"$TMP/bad.yaml"
expect_exit 1 "$MFROD" check "$TMP/bad.yaml"
expect_grep 'bad.yaml:4:16: error: discretization.refine.0.s = 120 is outside the rod \[0, 100\]' "$TMP/err" "refine s outside the rod"
expect_exit 1 "$MFROD" check "$TMP/laid.yaml" --set discretization.refine.1.spacing=0
expect_grep 'discretization.refine.1.spacing must be > 0 \(got 0\)' "$TMP/err" "a zero spacing"
printf 'rod: {length: 100, EA: 1e7, weight: 10}\nends: {start: {position: [0, 0, 0]}, end: {position: [80, 0, 20]}}\ndiscretization:\n  positions: [0, 50, 100]\n  refine: [{s: 10, spacing: 1}]\n' >"$TMP/both.yaml"
expect_exit 1 "$MFROD" check "$TMP/both.yaml"
expect_grep 'both.yaml:5:11: error: discretization.refine and discretization.positions are exclusive' "$TMP/err" "refine with positions"

# a line of a system grades its own
cat >"$TMP/sys.yaml" <<'YAML'
points:
  anchor: {position: [-300, 0, -100], fixed: xyz}
bodies:
  platform: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}
lines:
  - name: leg
    rod: {length: 350, EA: 7.5e8, weight: 1100}
    ends:
      start: {point: anchor}
      end: {body: platform, offset: [-20, 0, -10]}
    discretization: {nodes: 31, refine: [{s: 100, spacing: 0.05}]}
seabed: {z: -100}
YAML
expect_exit 0 "$MFROD" check "$TMP/sys.yaml"
expect_grep '^        - s: 100$' "$TMP/out" "a line's own refine"
expect_exit 1 "$MFROD" check "$TMP/sys.yaml" --set lines.0.discretization.refine.0.s=400
expect_grep 'lines.0.discretization.refine.0.s = 400 is outside the rod \[0, 350\]' "$TMP/err" "a line's refine outside it"
finish
