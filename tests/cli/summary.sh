# The printed summary of mfrod solve and its --help: "1 step" / "11 steps"; a vector component
# below 1e-9 of the vector's largest prints as 0 (the snag's hook reaction, whose x is the
# rounding of a zero), a small but real one does not (the laid line's anchor uplift, 1e-2 of its
# pull); both list every file a run writes (history.csv, result.pvd, the .vtp files).
source "$(dirname "$0")/lib.sh"

expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/cat"
expect_grep '\(planar x-z\), 1 step, 2 Newton iterations: converged' "$TMP/out" "one step, singular"
expect_grep "results in $TMP/cat/ \(result.json, history.csv, result.pvd, step_0001.csv/.vtp\)$" "$TMP/out" "the files of a one-step run"
for f in result.json history.csv result.pvd step_0001.csv step_0001.vtp; do
  [ -s "$TMP/cat/$f" ] && ok || bad "the summary lists $f, which was not written"
done

expect_exit 0 "$MFROD" solve "$SRC/examples/snag.yaml" -o "$TMP/snag"
expect_grep ', 11 steps, [0-9]+ Newton iterations: converged' "$TMP/out" "eleven steps"
expect_grep '^    reaction at s = 101  \[0, 0, 11554\.3\]$' "$TMP/out" "the hook's reaction, its rounding zero as 0"
expect_grep 'step_0001.csv/.vtp ... step_0011.csv/.vtp\)$' "$TMP/out" "the files of an 11-step run"
# The raw x of that reaction is not zero: what the summary hides is rounding, below 1e-9 of it.
/usr/bin/python3 - "$TMP/snag/result.json" <<'PY' && ok || bad "the hook reaction's x should be rounding, below 1e-9 of its z"
import json, sys
r = json.load(open(sys.argv[1]))["steps"][-1]["reactions"]["attachments"][0]
assert abs(r[0]) < 1e-9 * abs(r[2]), r
PY

# The anchor of the laid line: its uplift is small beside its pull, and real.
expect_exit 0 "$MFROD" solve "$SRC/examples/mooring.yaml" -o "$TMP/moor"
expect_grep '^    reaction at start  \[-1645\.[0-9]+, 0, 16\.[0-9]+\]$' "$TMP/out" "a small real component is printed"

# A snap-through (examples/snap_through.yaml): its unstable points are the path arc length traced
# between the limit and the landing, which the rod jumps over: a note, not the warning that the
# rod sits on an unstable equilibrium.
expect_exit 0 "$MFROD" solve "$SRC/examples/snap_through.yaml" -o "$TMP/snap"
expect_grep '^  snap-through: limit point at stage 1 parameter 0\.6693' "$TMP/out" "the snap-through line"
expect_grep '^  note: [0-9]+ of [0-9]+ equilibria are unstable points of a snap-through' "$TMP/out" "the jumped points noted"
if grep -q 'WARNING: .* UNSTABLE' "$TMP/out"; then bad "a snap-through's path is not a warning"; else ok; fi

expect_exit 0 "$MFROD" solve --help
for f in result.json history.csv step_NNNN.csv step_NNNN.vtp result.pvd .mfrod.lock; do
  expect_grep "$f" "$TMP/out" "solve --help names $f"
done
finish
