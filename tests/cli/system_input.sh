# `mfrod check` on systems (README "Systems"): a good system file and a MoorDyn import are printed
# and exit 0, the printed system checks again to the same text; each bad one exits 1 with the
# file's name, line and column and the rule broken (src/model/systems.c).
source "$(dirname "$0")/lib.sh"

expect_exit 0 "$MFROD" check "$SRC/tests/data/model/system_spread.yaml"
expect_grep '^lines:$' "$TMP/out" "spread: lines printed"
expect_grep '^        body: "platform"$' "$TMP/out" "spread: an end on the body"
cp "$TMP/out" "$TMP/printed.yaml"
expect_exit 0 "$MFROD" check "$TMP/printed.yaml"
if cmp -s "$TMP/out" "$TMP/printed.yaml"; then ok; else bad "spread: check of the printed system differs"; fi

expect_exit 0 "$MFROD" check "$SRC/tests/data/model/system_spread.yaml" \
  --set 'bodies.platform.force=[1e6,0,0,0,0,0]' --set lines.1.rod.segments.0.length=310
expect_grep '^    force: \[1000000, 0, 0, 0, 0, 0\]$' "$TMP/out" "--set on a body"
expect_grep '^        - length: 310$' "$TMP/out" "--set on a line's segment"

expect_exit 0 "$MFROD" import moordyn "$SRC/tests/data/moordyn/buoy.dat" -o "$TMP/buoy.yaml"
expect_exit 0 "$MFROD" check "$TMP/buoy.yaml"
expect_grep '^  - name: "line2"$' "$TMP/out" "buoy: its lines"

# bad NAME WHERE MESSAGE TEXT: check of TEXT as $TMP/NAME.yaml exits 1 at WHERE with MESSAGE.
bad_() {
  local name=$1 where=$2 msg=$3
  printf '%s' "$4" >"$TMP/$name.yaml"
  expect_exit 1 "$MFROD" check "$TMP/$name.yaml"
  expect_grep "^$TMP/$name.yaml:$where: error: " "$TMP/err" "$name: place"
  expect_grep "$msg" "$TMP/err" "$name: rule"
  if [ -s "$TMP/out" ]; then bad "$name: printed on stdout"; else ok; fi
}

head='points:
  a: {position: [0, 0, -100], fixed: xyz}
bodies:
  b: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}
lines:
  - name: l
    rod: {length: 150, EA: 1e9}
    ends:
'
bad_ name 10:19 "lines.0.ends.end.body: no body named 'platfrom'" "$head"'      start: {point: a}
      end: {body: platfrom}
'
bad_ both 9:25 'give one of point, body or position \(got point and position\)' "$head"'      start: {point: a, position: [0, 0, 0]}
      end: {body: b}
'
bad_ tangent 9:34 'not available: a line end on a point is pinned' "$head"'      start: {point: a, tangent: [1, 0, 0]}
      end: {body: b}
'
bad_ rod_and_lines 11:6 'a model has either rod \(one line\) or lines \(a system\), not both' "$head"'      start: {point: a}
      end: {body: b}
rod: {length: 1, EA: 1}
'
bad_ one_line_point 3:18 'only an end of a line of a system' 'rod: {length: 100, EA: 1e7}
ends:
  start: {point: a}
'
bad_ free_point 3:9 'points.buoy: a free point that no line is attached to has no equilibrium' 'points:
  a: {position: [0, 0, -100], fixed: xyz}
  buoy: {position: [0, 0, -50], mass: 10}
bodies:
  b: {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}
lines:
  - name: l
    rod: {length: 150, EA: 1e9}
    ends: {start: {point: a}, end: {body: b}}
'
bad_ duplicate_point 3:3 "duplicate name 'a' in points" 'points:
  a: {position: [0, 0, 0], fixed: xyz}
  a: {position: [1, 0, 0]}
lines: []
'
finish
