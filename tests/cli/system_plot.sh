# mfrod plot on a system's result (src/cli/plot_system.c): one figure BASE.png (a valid PNG of
# 1400 x 1150), no history figure; plan and side views in true scale with the seabed, fixed and
# free points, the bodies named and the points' and bodies' track through the steps; tension
# along s and each line's two end tensions. The data the script draws are checked against
# result.json (1e-9 relative: the script prints 10 significant digits); the text from the SVG.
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

# The three-leg spread mooring of docs/systems.md, 21 nodes a line, 10 system steps.
cat >"$TMP/spread.yaml" <<'EOF'
title: Three-leg spread mooring
points:
  anchor1: {position: [800, 0, -200], fixed: xyz}
  anchor2: {position: [-400, 692.8203230275509, -200], fixed: xyz}
  anchor3: {position: [-400, -692.8203230275509, -200], fixed: xyz}
bodies:
  platform:
    position: [0, 0, 0, 0, 0, 0]
    fixed: [z, roll, pitch]
    force: [2.0e6, 0.5e6, 0, 0, 0, 1.0e7]
lines:
  - name: leg1
    rod: {segments: [{length: 850, EA: 7.5e8, weight: 1300}]}
    ends:
      start: {point: anchor1}
      end: {body: platform, offset: [20, 0, -10]}
    seabed: {z: -200, stiffness: 1.0e5}
    discretization: {nodes: 21}
  - name: leg2
    rod: {segments: [{length: 850, EA: 7.5e8, weight: 1300}]}
    ends:
      start: {point: anchor2}
      end: {body: platform, offset: [-10, 17.320508075688775, -10]}
    seabed: {z: -200, stiffness: 1.0e5}
    discretization: {nodes: 21}
  - name: leg3
    rod: {segments: [{length: 850, EA: 7.5e8, weight: 1300}]}
    ends:
      start: {point: anchor3}
      end: {body: platform, offset: [-10, -17.320508075688775, -10]}
    seabed: {z: -200, stiffness: 1.0e5}
    discretization: {nodes: 21}
EOF
expect_exit 0 "$MFROD" solve "$TMP/spread.yaml" -o "$TMP/sp" --quiet
expect_grep '"system": true' "$TMP/sp/result.json" "a system's result"
expect_exit 0 "$MFROD" plot "$TMP/sp/result.json" --script
expect_grep "/spread.png$" "$TMP/out" "plot prints the figure it drew"
P=$TMP/sp/spread.png
# A PNG: the signature, the IHDR of the stated size, the IEND chunk last; 20 kB or more of image.
if "$PY" - "$P" <<'PY' >"$TMP/py.out" 2>&1; then ok; else bad "spread.png is not a 1400x1150 PNG"; sed 's/^/  /' "$TMP/py.out" >&2; fi
import struct, sys
d = open(sys.argv[1], "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n" and d[12:16] == b"IHDR", d[:16]
assert struct.unpack(">II", d[16:24]) == (1400, 1150), struct.unpack(">II", d[16:24])
assert d[-8:-4] == b"IEND" and len(d) > 20000, (d[-8:], len(d))
PY
[ -e "$TMP/sp/spread-history.png" ] && bad "a system's run has no history figure (yet)" || ok

# The script names every line (legend and bar ticks) and draws each in the plan and side views
# and in the tension panel.
G=$TMP/sp/spread.gp
for l in leg1 leg2 leg3; do has "$G" "title '$l' noenhanced" "'$l' "; done
for i in 0 1 2; do
  [ "$(grep -o "\$lines index $i using" "$G" | wc -l)" = 3 ] && ok || bad "line $i is not in the two views and the tension panel"
done
has "$G" "pt 9" "pt 5" "\$track index 0:3"
# The drawn data against result.json: each line's last-step nodes (s, x, y, z, T), the end
# tensions of the bars, the fixed points and the body where the last step has them, and the
# track: every object's position at each of the 10 steps.
data() {
  "$PY" - "$1" "$2" <<'PY'
import json, sys
gp = open(sys.argv[1]).read()
doc = json.load(open(sys.argv[2]))
def block(name):  # the datablock's lines up to its EOD
    return ("\n" + gp.split(name + " << EOD\n", 1)[1]).split("\nEOD\n", 1)[0][1:]
def rows(text):
    return [list(map(float, l.split())) for l in text.splitlines() if l.strip() and not l.startswith("#")]
def close(a, b, what):
    assert abs(a - b) <= 1e-9 * max(1.0, abs(b)), (what, a, b)
last = doc["steps"][-1]
lines = block("$lines").split("\n\n\n")
assert len(lines) >= len(doc["lines"]) == 3, len(lines)
for k, ln in enumerate(doc["lines"]):
    assert lines[k].startswith("# %d: line %s\n" % (k, ln["name"])), lines[k][:40]
    nd = ln["steps"][-1].get("samples", ln["steps"][-1]["nodes"])
    r = rows(lines[k])
    assert len(r) == len(nd["s"]) == 21, len(r)
    for i, row in enumerate(r):
        for c, f in enumerate(["s", "x", "y", "z", "tension"]):
            close(row[c], nd[f][i], (ln["name"], f, i))
ends = block("$ends").splitlines()
assert len(ends) == 6, ends
for k, ln in enumerate(doc["lines"]):
    for e, key in enumerate(["start_tension", "end_tension"]):
        w = ends[2 * k + e].split()
        close(float(w[0]), k + 1 + (0.19 if e else -0.19), "bar place")
        close(float(w[1]), last["lines"][ln["name"]][key], (ln["name"], key))
        assert int(w[-1]) == e
pts = last["points"]
fixed = rows(block("$fixed"))
want = [p["position"] for p in pts.values() if "stiffness" not in p]
assert len(fixed) == len(want) == 3 and block("$free").strip() == "", (fixed, want)
for a, b in zip(fixed, want):
    for c in range(3): close(a[c], b[c], "fixed point")
body = rows(block("$bodies"))
assert len(body) == 1
for c in range(3): close(body[0][c], last["bodies"]["platform"]["position"][c], "body")
assert abs(body[0][0]) > 10, "the platform has moved"
tracks = [rows(t) for t in block("$track").split("\n\n\n") if t.strip()]
names = [("points", n) for n in pts] + [("bodies", n) for n in last["bodies"]]
assert len(tracks) == len(names) == 4 and len(doc["steps"]) == 10
for tr, (kind, n) in zip(tracks, names):
    assert len(tr) == 10
    for s, row in zip(doc["steps"], tr):
        for c in range(3): close(row[c], s[kind][n]["position"][c], (n, "track"))
# The bars' values as the figure writes them (kN or MN, 4 significant digits).
for ln in doc["lines"]:
    for key in ["start_tension", "end_tension"]:
        t = last["lines"][ln["name"]][key]
        print("%#.4g MN" % (t / 1e6) if t >= 1e6 else "%#.4g kN" % (t / 1e3))
PY
}
if data "$G" "$TMP/sp/result.json" >"$TMP/values" 2>"$TMP/py.out"; then ok; else bad "the script's data differ from result.json"; sed 's/^/  /' "$TMP/py.out" >&2; fi

# The figure's text (SVG): views in true scale, units on every axis, the legend, the names.
expect_exit 0 "$MFROD" plot "$TMP/sp/result.json" --format svg -o "$TMP/svg"
S=$TMP/svg/spread.svg
has "$S" "plan view x-y (true scale)" "side view x-z (true scale)" "x [m]" "y [m]" "z [m]" \
  "tension along s, last step" "tension T [N]" "end tension T [N]" \
  "s, arc length (unstretched) of each line from its start [m]" "seabed" "fixed point" "body" \
  "track, 10 steps" "platform" "anchor1" "anchor2" "anchor3" "leg1" "leg2" "leg3" \
  "last step (stage 0, step 10, load factor 1)"
while read -r v; do has "$S" "$v"; done <"$TMP/values"
grep -qF "free point" "$S" && bad "no free point: none in the legend" || ok

# A free buoy between two lines (names with an underscore and a quote, drawn as written), one
# step (no track), units: consistent (no SI unit anywhere).
cat >"$TMP/buoy.yaml" <<'EOF'
title: A buoy between two lines
units: consistent
points:
  anchor: {position: [0, 0, 0], fixed: xyz}
  fairlead: {position: [480, 0, 120], fixed: xyz}
  buoy: {position: [260, 0, 40], mass: 2000, volume: 9}
lines:
  - name: the_chain
    rod: {segments: [{length: 300, EA: 6.0e8, weight: 1100}]}
    ends: {start: {point: anchor}, end: {point: buoy}}
    discretization: {nodes: 21}
  - name: "rope's end"
    rod: {segments: [{length: 250, EA: 5.0e7, weight: 60}]}
    ends: {start: {point: buoy}, end: {point: fairlead}}
    discretization: {nodes: 21}
analysis: {steps: 1}
EOF
expect_exit 0 "$MFROD" solve "$TMP/buoy.yaml" -o "$TMP/bu" --quiet
expect_exit 0 "$MFROD" plot "$TMP/bu/result.json" --format svg --script
S=$TMP/bu/buoy.svg
has "$S" "free point" "fixed point" "buoy" "the_chain" "rope's end" "x [consistent units]" \
  "z [consistent units]" "tension T [consistent units]" "end tension T [consistent units]"
grep -qE '\[(m|N)\]| kN| MN' "$S" && bad "buoy.svg still names an SI unit" || ok
grep -qF "track," "$S" && bad "one step: no track" || ok
grep -qF "seabed" "$S" && bad "no line has a seabed: none drawn" || ok
if "$PY" - "$TMP/bu/buoy.gp" "$TMP/bu/result.json" <<'PY' >"$TMP/py.out" 2>&1; then ok; else bad "the buoy is not drawn where it is"; sed 's/^/  /' "$TMP/py.out" >&2; fi
import json, sys
gp = open(sys.argv[1]).read()
free = gp.split("$free << EOD\n", 1)[1].split("\nEOD\n", 1)[0].split()
want = json.load(open(sys.argv[2]))["steps"][-1]["points"]["buoy"]["position"]
assert len(free) == 3 and all(abs(float(a) - b) <= 1e-9 * max(1, abs(b)) for a, b in zip(free, want)), (free, want)
PY

# A shallow system (the spread's z scaled by 1/20, a synthetic document): the side view is
# stretched, and says so and by how much; the plan view stays true scale.
"$PY" - "$TMP/sp/result.json" "$TMP/flat/result.json" <<'PY'
import json, os, sys
d = json.load(open(sys.argv[1]))
for s in d["steps"]:
    for kind in ("points", "bodies"):
        for o in s[kind].values(): o["position"][2] /= 20
for ln in d["lines"]:
    ln["seabed_z"] /= 20
    for s in ln["steps"]: s["nodes"]["z"] = [z / 20 for z in s["nodes"]["z"]]
os.makedirs(os.path.dirname(sys.argv[2]), exist_ok=True)
json.dump(d, open(sys.argv[2], "w"))
PY
expect_exit 0 "$MFROD" plot "$TMP/flat/result.json" --format svg
has "$TMP/flat/spread.svg" "side view x-z (NOT to scale: z stretched about" "plan view x-y (true scale)"

# A line's step without its nodes: refused, no figure.
"$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); del d["lines"][1]["steps"][-1]["nodes"]; json.dump(d, open(sys.argv[2], "w"))' \
  "$TMP/sp/result.json" "$TMP/broken.json"
expect_exit 1 "$MFROD" plot "$TMP/broken.json" -o "$TMP/broken"
expect_grep "lacks" "$TMP/err" "the refusal says what is missing"
[ -e "$TMP/broken/spread.png" ] && bad "no figure from a broken document" || ok
finish
