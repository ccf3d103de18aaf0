# history.csv (docs/model-format.md): its header; a row per step numbered 1.. in order; the end
# angles and tensions of the elastic catenary against Irvine's (H = 3377.25963 N, V = W/2 =
# 5000 N: the tangent's angle atan(V/H), T = sqrt(H^2 + V^2)), in a plane and turned in plan
# (3D); a clamped end's angle is its clamp's; a staged run's rows against result.json (stage,
# step, reactions, touchdown, uplift, the summary's maximum tension); result.json's "history"
# equals the CSV (the same names, a cell left empty there left out here) to 1e-12.
source "$(dirname "$0")/lib.sh"

PY=/usr/bin/python3
HEADER='step,stage,stage_step,load_factor,stage_parameter,iterations,residual,stable,start_reaction_x,start_reaction_y,start_reaction_z,end_reaction_x,end_reaction_y,end_reaction_z,start_tension,start_angle,end_tension,end_angle,layback,touchdown_s,anchor_uplift,max_tension,max_tension_s,min_bend_radius,min_bend_radius_s,error_position,error_tension,error_reactions'

# check DIR PYTHON-ASSERTIONS: rows = the CSV's rows as dicts of floats (None when empty),
# doc = result.json.
check() {
  "$PY" - "$1" "$2" <<'PY'
import csv, json, math, os, sys
d = sys.argv[1]
rows = [{k: (float(v) if v != "" else None) for k, v in r.items()}
        for r in csv.DictReader(open(os.path.join(d, "history.csv")))]
doc = json.load(open(os.path.join(d, "result.json")))
def rel(a, b, tol):
    assert abs(a - b) <= tol * max(abs(b), 1e-300), (a, b, tol)
exec(sys.argv[2])
PY
}
run_check() { # WHAT DIR ASSERTIONS
  if check "$2" "$3" >"$TMP/py.out" 2>&1; then ok; else bad "$1"; sed 's/^/  /' "$TMP/py.out" >&2; fi
}

H=3377.25963
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/cat" --quiet
[ "$(head -1 "$TMP/cat/history.csv")" = "$HEADER" ] && ok || bad "history.csv header: $(head -1 "$TMP/cat/history.csv")"
CAT="
H, V = $H, 5000.0
assert len(rows) == 1 and rows[0]['step'] == 1 and rows[0]['stage'] == 0 and rows[0]['stage_step'] == 1
r = rows[0]
ang = math.degrees(math.atan(V / H))
assert abs(r['start_angle'] + ang) < 1e-6 and abs(r['end_angle'] - ang) < 1e-6, (r['start_angle'], ang)
rel(r['start_tension'], math.hypot(H, V), 1e-6)
rel(r['end_tension'], math.hypot(H, V), 1e-6)
rel(r['layback'], 80.0, 1e-12)
assert r['touchdown_s'] is None and r['anchor_uplift'] is None
rel(r['start_reaction_z'], V, 1e-9)
rel(math.hypot(r['start_reaction_x'], r['start_reaction_y']), H, 1e-6)
rel(r['max_tension'], math.hypot(H, V), 1e-6)
assert r['stable'] == 1 and r['load_factor'] == 1 and r['stage_parameter'] == 1
"
run_check "planar catenary against Irvine" "$TMP/cat" "$CAT"

# The document's history against the CSV: every row, every column (1e-12 relative; the CSV and
# the document print 17 digits, so they should agree exactly), and nothing else.
SAME="
hist = doc['history']
names = open(os.path.join(d, 'history.csv')).readline().strip().split(',')
assert len(hist) == len(rows) == len(doc['steps']) > 0, (len(hist), len(rows))
for r, h in zip(rows, hist):
    assert set(h) == {k for k in names if r[k] is not None}, sorted(set(h) ^ {k for k in names if r[k] is not None})
    for k, v in h.items():
        assert v is not None and abs(v - r[k]) <= 1e-12 * abs(r[k]), (k, v, r[k])
for h, st in zip(hist, doc['steps']):
    assert h['stage_parameter'] == st['stage_parameter'] and h['load_factor'] == st['load_factor']
"
run_check "the document's history equals history.csv" "$TMP/cat" "$SAME"

# The same catenary turned in plan (the far support at [48, 64, 0], 80 m away): a 3D solve.
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/cat3" --quiet --set 'ends.end.position=[48,64,0]' --set rod.load=[0,1e-9,0]
expect_grep '"dimension": 3' "$TMP/cat3/result.json" "the turned catenary is solved in 3D"
run_check "3D catenary against Irvine" "$TMP/cat3" "$CAT"

# A clamped start: the tangent's angle is the clamp's (-45 degrees), exactly.
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/clamp" --quiet --set rod.EI=1000 --set 'ends.start.tangent=[1,0,-1]'
run_check "clamped start" "$TMP/clamp" "assert abs(rows[0]['start_angle'] + 45) < 1e-9, rows[0]['start_angle']"

# A staged run on a seabed (pay-out, then the vessel moves): every step a row, in order.
expect_exit 0 "$MFROD" solve "$SRC/examples/payout.yaml" -o "$TMP/pay" --quiet
run_check "staged run: the document's history equals history.csv" "$TMP/pay" "$SAME"
run_check "staged run against result.json" "$TMP/pay" "
steps = doc['steps']
assert len(rows) == len(steps) == 22, len(rows)
for k, (r, st) in enumerate(zip(rows, steps)):
    assert r['step'] == k + 1 and r['stage'] == st['stage'] and r['stage_step'] == st['step']
    # The stage parameter: the load factor in stage 0, else the stage's progress k/steps.
    want = st['load_factor'] if st['stage'] == 0 else st['step'] / 10
    assert abs(r['stage_parameter'] - want) <= 1e-15, (k, r['stage_parameter'], want)
    for e in ('start', 'end'):
        for c, ax in enumerate('xyz'):
            assert abs(r[e + '_reaction_' + ax] - st['reactions'][e][c]) <= 1e-12 * abs(st['reactions'][e][c]) + 1e-300
    assert r['anchor_uplift'] == st['reactions']['start'][2]
    td = st.get('touchdown', [])
    assert (r['touchdown_s'] is None) == (not td) and (not td or r['touchdown_s'] == td[0])
    fd = st['samples']
    i = max(range(len(fd['s'])), key=lambda i: fd['tension'][i])
    assert r['max_tension'] >= fd['tension'][i] and r['max_tension_s'] is not None
    n = doc['steps'][k]['nodes']
    rel(r['layback'], math.hypot(n['x'][-1] - n['x'][0], n['y'][-1] - n['y'][0]), 1e-12)
    rel(r['start_tension'], n['tension'][0], 1e-12)
rel(max(r['max_tension'] for r in rows), doc['summary']['max_tension'], 1e-15)
m = doc['summary']['max_tension_step']
rel(rows[m - 1]['max_tension'], doc['summary']['max_tension'], 1e-15)
# The line lies flat at the anchor (EI = 0 on a stiff seabed): its start angle is that of the
# seabed, to the penetration's slope.
assert all(abs(r['start_angle']) < 0.05 for r in rows), [r['start_angle'] for r in rows]
"
finish
