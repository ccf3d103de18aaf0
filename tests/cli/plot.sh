# mfrod plot (README "Plots"): -o makes its directory; every axis carries its SI unit (or says
# "consistent units" with units: consistent); a view is
# true scale only when its aspect is moderate and says so, else says how much it is stretched;
# held ends, attachments, point loads and the seabed are marked; curvature and moment are signed
# in a planar model (a sagging catenary > 0, the same line arching up < 0, magnitudes the
# solver's to 1e-9) and unsigned in 3D; the history of a staged run has labelled axes, whole
# 1-based steps and its stages marked, each stage's span named by what its parameter moves (the
# keys of the model's stages, from their values at the stage's start). The figures' text is read from SVG, the data from the
# gnuplot script (--script).
source "$(dirname "$0")/lib.sh"

if ! command -v gnuplot >/dev/null; then
  bad "gnuplot is not installed (scripts/install-deps.sh installs it)"
  finish
  exit 1
fi
PY=/usr/bin/python3
# has FILE TEXT...: each TEXT (fixed string) in FILE
has() {
  local f=$1
  shift
  for s in "$@"; do
    if grep -qF -- "$s" "$f"; then ok; else bad "$(basename "$f") lacks '$s'"; fi
  done
}

# A planar catenary: true scale (80 m by 27 m), signed curvature.
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/cat" --quiet
expect_exit 0 "$MFROD" plot "$TMP/cat/result.json" -o "$TMP/new/figures" --format svg --script
[ -s "$TMP/new/figures/catenary.svg" ] && ok || bad "plot -o did not make its directory and figure"
S=$TMP/new/figures/catenary.svg
has "$S" "x [m]" "z [m]" "tension T [N]" "curvature κ [1/m]" "moment M = EI κ [N m]" \
  "s, arc length (unstretched) [m]" "side view x-z (true scale)" "held end" "(signed"
[ -e "$TMP/new/figures/catenary-history.svg" ] && bad "a one-step run has no history figure" || ok

# signs SCRIPT RESULT WANT: the script's final shape (datablock $shape, index 0) against the
# result's fields: |curvature| and |moment| equal to the solver's, their sign WANT everywhere
# the curvature is not negligible.
signs() {
  "$PY" - "$1" "$2" "$3" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().split("$shape << EOD\n", 1)[1].split("\n\n\n", 1)[0].splitlines()
rows = [list(map(float, l.split())) for l in lines if l.strip()]
st = json.load(open(sys.argv[2]))["steps"][-1]
fd = st.get("samples", st["nodes"])
assert len(rows) == len(fd["s"]), (len(rows), len(fd["s"]))
want = float(sys.argv[3])
kmax = max(fd["curvature"])
for r, k, m, s in zip(rows, fd["curvature"], fd["moment"], fd["s"]):
    assert abs(r[0] - s) <= 1e-9 * max(1, abs(s))
    assert abs(abs(r[5]) - k) <= 1e-9 * kmax, (s, r[5], k)
    assert abs(abs(r[6]) - m) <= 1e-9 * max(1e-300, max(fd["moment"])), (s, r[6], m)
    if k > 1e-6 * kmax:
        assert r[5] * want > 0 and (m == 0 or r[6] * want > 0), (s, r[5], r[6])
print("signs ok")
PY
}
if signs "$TMP/new/figures/catenary.gp" "$TMP/cat/result.json" 1 >"$TMP/py.out" 2>&1; then ok; else bad "sagging catenary: curvature > 0"; sed 's/^/  /' "$TMP/py.out" >&2; fi
# The same line buoyant (weight < 0), arching up, with bending stiffness (a signed moment).
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/arch" --quiet --set rod.weight=-100 --set rod.EI=100
expect_exit 0 "$MFROD" plot "$TMP/arch/result.json" --script
if signs "$TMP/arch/catenary.gp" "$TMP/arch/result.json" -1 >"$TMP/py.out" 2>&1; then ok; else bad "arching line: curvature and moment < 0"; sed 's/^/  /' "$TMP/py.out" >&2; fi
# PNG by default, of the stated size.
[ "$("$PY" -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); print(d[:8]==b"\x89PNG\r\n\x1a\n", *struct.unpack(">II", d[16:24]))' "$TMP/arch/catenary.png")" = "True 1200 900" ] && ok || bad "catenary.png should be a 1200x900 PNG"

# The snag (staged, on a seabed, an attachment, and a point load added): 200 m by 10 m is not
# drawn true scale; the history figure.
expect_exit 0 "$MFROD" solve "$SRC/examples/snag.yaml" -o "$TMP/snag" --quiet --set 'point_loads=[{s: 50, force: [0, 0, -500]}]' --set output.samples=301
expect_exit 0 "$MFROD" plot "$TMP/snag/result.json" --format svg --script
S=$TMP/snag/snag.svg
has "$S" "side view x-z (NOT to scale: z stretched about" "attachment" "point load" "seabed" "held end"
H=$TMP/snag/snag-history.svg
has "$H" "step (1-based, all stages in order)" "reaction |R| [N]" "tension T [N]" \
  "bend radius 1/κ [m]" "touchdown s [m]" "stage 1" "history, 11 steps" "attachment 1"
G=$TMP/snag/snag-history.gp
expect_grep "^set xrange \[0.5:11.5\]$" "$G" "the history's x axis spans steps 1 to 11"
expect_grep "^set xtics (1|2)$" "$G" "whole-step ticks"
expect_grep "^set format x '%.0f'$" "$G" "tick labels without decimals"
expect_grep "^set arrow from first 1.5, graph 0 to first 1.5, graph 1 nohead" "$G" "the stage boundary after step 1"
expect_grep "^1 " "$G" "the history's data start at step 1"
has "$H" "stage 0: load factor 0 → 1" "stage 1: attachments.0.position z 2 → 10"

# A run of two stages, one moving two keys (pay-out and the vessel), the next one of them on.
expect_exit 0 "$MFROD" solve "$SRC/examples/payout.yaml" -o "$TMP/pay" --quiet
expect_exit 0 "$MFROD" plot "$TMP/pay/result.json" --format svg --script
has "$TMP/pay/payout-history.svg" "stage 1: rod.length 150 → 180, ends.end.position x 120 → 140" \
  "stage 2: ends.end.position x 140 → 160" "history, 22 steps"
expect_grep "^set arrow from first 12.5, graph 0 to first 12.5, graph 1 nohead" "$TMP/pay/payout-history.gp" "the boundary between stages 1 and 2"

# Arc length (examples/snap_through.yaml, docs/snap_through.png): the stage parameter falls and
# rises; the band names the values where it turned, and the parameter is drawn on the right axis.
expect_exit 0 "$MFROD" solve "$SRC/examples/snap_through.yaml" -o "$TMP/snap" --quiet
expect_exit 0 "$MFROD" plot "$TMP/snap/result.json" --format svg --script
expect_grep 'stage 1: point_loads.0.force z 0.1 → -8\.2[0-9]* → 8\.[0-9]+ → -12.3273' "$TMP/snap/snap_through-history.svg" "the band follows the turning stage parameter"
expect_grep "^set y2label 'stage parameter'" "$TMP/snap/snap_through-history.gp" "the stage parameter on the right axis"
expect_grep "using 1:16 axes x1y2" "$TMP/snap/snap_through-history.gp" "the stage parameter drawn"
# Under load control the same push stops at the limit (stage 1 step 7): the band ends where the
# last converged step (τ = 0.6) left the load, not at the stage's target.
expect_exit 2 "$MFROD" solve "$SRC/examples/snap_through.yaml" -o "$TMP/snapload" --quiet --set analysis.control=load
expect_exit 0 "$MFROD" plot "$TMP/snapload/result.json" --format svg --script
has "$TMP/snapload/snap_through-history.svg" "stage 1: point_loads.0.force z 0.1 → -7.35639"
grep -q "y2label" "$TMP/snapload/snap_through-history.gp" && bad "load control: no right axis" || ok

# 3D (a side load): plan and end views, unsigned curvature.
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/c3" --quiet --set 'rod.load=[0,30,0]'
expect_exit 0 "$MFROD" plot "$TMP/c3/result.json" --format svg
has "$TMP/c3/catenary.svg" "plan view x-y" "end view y-z" "y [m]" "curvature |κ| [1/m]" "moment EI |κ| [N m]"

# units: consistent: every axis says "[consistent units]", none an SI unit (shape and history);
# the result document says which.
expect_exit 0 "$MFROD" solve "$SRC/examples/snag.yaml" -o "$TMP/units" --quiet --set units=consistent
expect_grep '"units": "consistent"' "$TMP/units/result.json" "the document carries the units"
expect_grep '"units": "SI"' "$TMP/snag/result.json" "SI by default"
expect_exit 0 "$MFROD" plot "$TMP/units/result.json" --format svg
has "$TMP/units/snag.svg" "x [consistent units]" "z [consistent units]" "tension T [consistent units]" \
  "curvature κ [consistent units]" "moment M = EI κ [consistent units]" "s, arc length (unstretched) [consistent units]"
has "$TMP/units/snag-history.svg" "reaction |R| [consistent units]" "tension T [consistent units]" \
  "bend radius 1/κ [consistent units]" "touchdown s [consistent units]"
for f in snag.svg snag-history.svg; do
  grep -qE '\[(m|N|N m|1/m)\]' "$TMP/units/$f" && bad "$f still names an SI unit" || ok
done
expect_exit 1 "$MFROD" solve "$SRC/examples/snag.yaml" -o "$TMP/units2" --quiet --set units=imperial
expect_grep "units must be SI or consistent" "$TMP/err" "an unknown units is refused"

# A place that cannot be a directory: exit 1, no figure.
echo x >"$TMP/afile"
expect_exit 1 "$MFROD" plot "$TMP/cat/result.json" -o "$TMP/afile/sub"
expect_grep "afile" "$TMP/err" "the refusal names the path"
expect_exit 1 "$MFROD" plot "$TMP/cat/result.json" --format pdf
finish
