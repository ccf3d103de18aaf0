# Acceptance audit of lines as built and sweeps (README, docs/model-format.md, docs/sweeps.md) on
# models no other test uses, against the independent RK4 shooting of tests/cli/lines_audit_ref.py
# (plain floats, no mfrod code). Tolerances are stated beside each assertion with the level measured when written.
source "$(dirname "$0")/lib.sh"
MFROD=$(realpath "$MFROD"); SRC=$(realpath "$SRC")
command -v python3 >/dev/null || { echo "python3 is not installed: skipped" >&2; exit 0; }
export PYTHONPATH="$SRC/tests/cli" MFROD

# A chain–polyester–chain leg, suspended: 150 m of 76 mm R4 studless chain and 500 m of 160 mm
# polyester from the table, 60 m of chain by mass and diameter; a clump at the first joint and a
# buoy at the second.
cat >"$TMP/leg.yaml" <<'Y'
rod:
  segments:
    - {length: 150, type: chain_studless, nominal_diameter: 0.076, grade: R4}
    - {length: 500, type: polyester, nominal_diameter: 0.16}
    - {length: 60, mass: 114.94, diameter: 0.1368, EA: 4.933e8, MBL: 4.884e6}
ends:
  start: {position: [0, 0, -200]}
  end: {position: [640, 0, -20]}
point_loads:
  - {s: 150, mass: 5000, volume: 0.6}
  - {s: 650, mass: 300, volume: 3.0}
Y
# A lazy-wave riser (riser, buoyancy modules, riser) in a sheared current with a y-component,
# the same in millimetres, kilonewtons and seconds, 1e6 mm from the origin.
cat >"$TMP/riser.yaml" <<'Y'
rod:
  segments:
    - {length: 300, EA: 7.0e8, EI: 100, mass: 160, diameter: 0.36}
    - {length: 150, EA: 7.0e8, EI: 100, mass: 420, diameter: 0.80, Cd_normal: 1.0, Cd_axial: 0.01}
    - {length: 250, EA: 7.0e8, EI: 100, mass: 160, diameter: 0.36}
ends:
  start: {position: [0, 0, -300]}
  end: {position: [500, 0, -20]}
environment:
  current: {z: [0, -100, -300], velocity: [[0.3, 0.6, 0], [0.2, 0.4, 0.05], [0.0, 0.1, 0]]}
Y
cat >"$TMP/riser_mm.yaml" <<'Y'
units: consistent
rod:
  segments:
    - {length: 300000, EA: 7.0e5, EI: 1.0e5, mass: 160.0e-9, diameter: 360}
    - {length: 150000, EA: 7.0e5, EI: 1.0e5, mass: 420.0e-9, diameter: 800, Cd_normal: 1.0, Cd_axial: 0.01}
    - {length: 250000, EA: 7.0e5, EI: 1.0e5, mass: 160.0e-9, diameter: 360}
ends:
  start: {position: [1.0e6, 1.0e6, -300000]}
  end: {position: [1.5e6, 1.0e6, -20000]}
environment:
  water_density: 1.025e-12
  gravity: 9806.65
  current: {z: [0, -100000, -300000], velocity: [[300, 600, 0], [200, 400, 50], [0, 100, 0]]}
Y

if (cd "$TMP" && python3 - <<'PY'); then ok; else bad "lines as built against the references"; fi
import json, math, os, subprocess
import lines_audit_ref as ref
M = os.environ['MFROD']
def solve(path, *sets):
    a = [M, 'solve', path, '--json', '--quiet'] + [x for s in sets for x in ('--set', s)]
    p = subprocess.run(a, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, (a, p.returncode, p.stderr[:300])
    d = json.loads(p.stdout)
    def finite(o):
        if isinstance(o, dict): return all(finite(v) for v in o.values())
        if isinstance(o, list): return all(finite(v) for v in o)
        return not isinstance(o, float) or math.isfinite(o)
    assert finite(d), 'a number that is not finite'
    return d
def err(d, R0, RL):
    r = d['steps'][-1]['reactions']
    T = max(ref.norm(R0), ref.norm(RL))
    return max(max(abs(r['start'][i] - R0[i]), abs(r['end'][i] - RL[i])) for i in range(3)) / T
fails = []
def need(cond, what):
    print(('ok   ' if cond else 'FAIL ') + what)
    if not cond: fails.append(what)

# ---- 1. the leg against the shot cable (point forces at joints: no first-order kink error) ----
rho, g = ref.RHO, ref.G
d = 0.076; mch, Dch = 19.9e3 * d * d, 1.8 * d              # OrcaFlex "Chain" (docs/line-types.md)
dp = 0.16; mp, Dp = 679 * dp * dp, math.sqrt(4 * 679 / (math.pi * 1380)) * dp   # MoorPy polyester
segs = [dict(L=150, EA=0.854e11 * d * d, w=ref.wsub(mch, Dch)),
        dict(L=500, EA=14 * 308e6 * dp * dp, w=ref.wsub(mp, Dp)),
        dict(L=60, EA=4.933e8, w=ref.wsub(114.94, 0.1368))]
P = {0: [0, 0, (rho * 0.6 - 5000) * g], 1: [0, 0, (rho * 3.0 - 300) * g]}
leg = solve('leg.yaml')
need([p['force'][2] for p in leg['point_loads']] == [P[0][2], P[1][2]] or
     all(abs(a['force'][2] - b[2]) < 1e-9 * abs(b[2]) for a, b in zip(leg['point_loads'], P.values())),
     'clump and buoy forces are (rho V - m) g (1e-9)')
R0, RL, miss = ref.solve([0, 0, -200], [640, 0, -20], segs, P, None,
                         [-1.01 * x for x in leg['steps'][-1]['reactions']['start']])
e = err(leg, R0, RL)
print(f'  leg reactions {e:.2e} of T (reference closes to {miss:.1e}; measured 4.7e-13)')
need(miss < 1e-10 and e < 1e-9, 'chain-polyester-chain leg reactions vs shooting (1e-9 of T)')
# the per-segment summary against the node fields; MBL from the sources' formulas
mbl = [0.0274 * 76 ** 2 * (44 - 0.08 * 76) * 1e3, 308e6 * dp * dp, 4.884e6]   # DNV R4, MoorPy
for k, gs in enumerate(leg['summary']['segments']):
    tmax, ts, rmin, rs = -1.0, None, math.inf, None
    for st in leg['steps']:
        n = st['nodes']
        for i, s in enumerate(n['s']):
            if gs['s0'] <= s <= gs['s1'] and n['tension'][i] > tmax: tmax, ts = n['tension'][i], s
            if n['segment'][i] == k and n['curvature'][i] > 0 and 1 / n['curvature'][i] < rmin:
                rmin, rs = 1 / n['curvature'][i], s
    need(gs['max_tension'] == tmax and gs['max_tension_s'] == ts, f'segment {k} max tension and where = node fields')
    need(gs['min_bend_radius'] == rmin and gs['min_bend_radius_s'] == rs, f'segment {k} min bend radius = node fields')
    need(abs(gs['MBL'] - mbl[k]) < 1e-9 * mbl[k] and abs(gs['utilization'] - tmax / mbl[k]) < 1e-9 * tmax / mbl[k],
         f'segment {k} MBL and utilization (1e-9)')
need(leg['summary']['max_tension'] == max(gs['max_tension'] for gs in leg['summary']['segments']), 'line max = segments max')

# ---- 1b. the leg on a frictionless seabed (k = 1e9): laid line at tension H from the anchor to the
# touchdown s_td, then suspended; a point force on the laid part rests on the bed. Unknowns H and
# s_td. The touchdown's kink lies inside an interval: first order (docs/validation-segments.md, 2).
def laid(x, pl):
    H, td = x; x0, s0, parts, joints = 0.0, 0.0, [], {}
    for sg in segs:
        s1 = s0 + sg['L']
        x0 += (min(s1, td) - s0) * (1 + H / sg['EA']) if td > s0 else 0.0
        if s1 > td:
            parts.append(dict(sg, L=s1 - max(s0, td)))
            for sp, f in pl:
                if abs(sp - s1) < 1e-9 and sp > td: joints[len(parts) - 1] = f
        s0 = s1
    F, r = ref.shoot([H, 0, 0], [x0, 0, -200.0], parts, joints, None, 0.1)
    return r[0] - 640, r[2] + 20
for name, sets, pl, tol, meas in [
        ('bare', ['point_loads.0={s: 150, force: [0, 0, 0]}'], [(650, P[1])], 1e-6, 'measured 2.3e-7'),
        # The 43 kN clump resting on the bed at a joint: on a rigid frictionless bed it changes
        # nothing (the reference). Once H 1.1e-3 of T, the node poking 0.155 m through the bed
        # between the quadrature points; the bed now holds the point load at its own s too.
        ('clump', [], [(150, P[0]), (650, P[1])], 1e-6, 'measured 2.3e-7')]:
    x = solve('leg.yaml', 'seabed={z: -200, stiffness: 1.0e9}', *sets)
    st = x['steps'][-1]
    H, td = ref.newton2(lambda v: laid(v, pl), [-st['reactions']['start'][0], st['touchdown'][0]])
    eH = abs(-st['reactions']['start'][0] - H) / 67000
    dtd = st['touchdown'][0] - td
    print(f'  laid leg ({name}), {x["nodes"]} nodes: H {eH:.1e} of T, touchdown {dtd:+.2f} m of {td:.2f}')
    need(eH < tol and abs(dtd) < 3, f'laid leg ({name}) vs laid shooting (H {tol:g} of T, touchdown 3 m; {meas})')
    dent = -200 - min(st['nodes']['z'])
    need(dent < 1e-3, f'laid leg ({name}): no node below the bed by 1 mm ({dent:.1e} m; clump measured 5.4e-5)')
    # the tension on the laid line (frictionless: H) more than 10 m (3 spacings) from the clump,
    # recovered from the loads with the bed's reaction on the clump in them (4.2e-5 at s = 144)
    dT = max(abs(t + st['reactions']['start'][0]) for s, t in zip(st['nodes']['s'], st['nodes']['tension'])
             if s < 140 or 160 < s < 300) / 67000
    need(dT < 2e-6, f'laid leg ({name}): tension on the bed = H to 2e-6 of T ({dT:.1e}; measured 7.2e-8, 6.1e-7)')

# ---- 2. the riser in a 3D current: cable reference (EI = 0), drag integral, balance ----
cur = ref.table([0, -100, -300], [[0.3, 0.6, 0], [0.2, 0.4, 0.05], [0.0, 0.1, 0]])
rs_ = [dict(L=300, EA=7e8, w=ref.wsub(160, .36), D=.36, cdn=1.2, cda=0.008),
       dict(L=150, EA=7e8, w=ref.wsub(420, .8), D=.8, cdn=1.0, cda=0.01),
       dict(L=250, EA=7e8, w=ref.wsub(160, .36), D=.36, cdn=1.2, cda=0.008)]
cab = solve('riser.yaml', 'discretization.nodes=401', 'output.samples=2801',
            *[f'rod.segments.{k}.EI=0' for k in range(3)])
R0, RL, miss = ref.solve([0, 0, -300], [500, 0, -20], rs_, {}, cur,
                         [-1.001 * x for x in cab['steps'][-1]['reactions']['start']])
e = err(cab, R0, RL)
print(f'  3D cable in current, 401 nodes: {e:.2e} of T (measured 2.7e-9; 3.7e-10 at 1601)')
need(cab['dimension'] == 3 and e < 1e-8, '3D riser (EI = 0) in a sheared current vs shooting (1e-8)')
st = cab['steps'][-1]
need(st['balance'] <= 1e-9, f'balance with drag {st["balance"]:.1e} <= 1e-9')
# the integrated drag of the computed shape (midpoint rule on the samples: chord tangent) equals
# minus the horizontal reactions' sum: 2801 samples, second order, measured 8e-8 of T
sm = st['samples']; D = [0.0, 0.0, 0.0]; bounds = [(0, 300, rs_[0]), (300, 450, rs_[1]), (450, 700, rs_[2])]
for i in range(len(sm['s']) - 1):
    ds = sm['s'][i + 1] - sm['s'][i]
    dr = [sm[c][i + 1] - sm[c][i] for c in 'xyz']
    nu = ref.norm(dr) / ds; t = [x / (nu * ds) for x in dr]
    sg = [b[2] for b in bounds if b[0] <= 0.5 * (sm['s'][i] + sm['s'][i + 1]) <= b[1]][0]
    u = cur(0.5 * (sm['z'][i] + sm['z'][i + 1])); ut = sum(u[k] * t[k] for k in range(3))
    un = [u[k] - ut * t[k] for k in range(3)]
    a, b = 0.5 * rho * sg['cdn'] * sg['D'], 0.5 * rho * sg['cda'] * math.pi * sg['D']
    for k in range(3): D[k] += ds * nu * (a * ref.norm(un) * un[k] + b * abs(ut) * ut * t[k])
T = max(ref.norm(R0), ref.norm(RL)); r = st['reactions']
eh = max(abs(r['start'][k] + r['end'][k] + D[k]) for k in (0, 1)) / T
print(f'  horizontal reactions + integrated drag: {eh:.1e} of T')
need(eh < 1e-6, 'horizontal reaction sum = -integrated drag (1e-6 of T, quadrature of the samples)')

# ---- 3. units (mm, kN) and 1e6 from the origin: the same answer ----
a, b = solve('riser.yaml'), solve('riser_mm.yaml')
sa, sb = a['steps'][-1], b['steps'][-1]
F = max(abs(v) for e_ in ('start', 'end') for v in sa['reactions'][e_])
er = max(abs(sa['reactions'][e_][i] - 1e3 * sb['reactions'][e_][i]) for e_ in ('start', 'end') for i in range(3)) / F
off = {'x': 1e6, 'y': 1e6, 'z': 0.0}
ep = max(abs(1e3 * sa['nodes'][c][i] + off[c] - sb['nodes'][c][i]) for c in 'xyz' for i in range(len(sa['nodes']['s']))) / 700e3
et = max(abs(sa['nodes']['tension'][i] - 1e3 * sb['nodes']['tension'][i]) for i in range(len(sa['nodes']['s']))) / F
print(f'  units: reactions {er:.1e}, positions {ep:.1e}, tension {et:.1e} (measured 3e-15)')
need(max(er, ep, et) < 1e-9, 'mm, kN and 1e6 from the origin: same answer (1e-9)')

# ---- 4. continuity: drag is quadratic in a tiny current ----
z = solve('riser.yaml', 'environment.current=[0,0,0]')
def dR(x):
    return max(abs(x['steps'][-1]['reactions'][e_][i] - z['steps'][-1]['reactions'][e_][i]) for e_ in ('start', 'end') for i in range(3))
d3, d5 = dR(solve('riser.yaml', 'environment.current=[0,1e-3,0]')), dR(solve('riser.yaml', 'environment.current=[0,1e-5,0]'))
print(f'  current 1e-3 -> {d3:.3e} N, 1e-5 -> {d5:.3e} N (ratio {d5 / d3:.4e}, measured 1.0000e-4)')
need(d3 > 0 and abs(d5 / d3 - 1e-4) < 1e-6, 'reactions continuous and quadratic in a tiny out-of-plane current')
assert not fails, fails
PY

# ---- 5. a sweep of the riser: invalid rows, a failing case, serial = --jobs 2 = mpirun -n 2 ----
python3 - "$TMP/cases.csv" <<'PY'
import csv, sys
rows = []
for x in [480, 500]:
    for u in [0.0, 0.5, 1.0]:
        rows.append([f'[{x},0,-20]', f'[{u},{0.3 * u},0]', '150', '', ''])
rows.insert(2, ['[500,0,-20]', 'abc', '150', '', ''])               # a bad value
rows.insert(4, ['[500,0,-20]', '[0.5,0,0]', '150', '1', ''])         # a key the model does not have
rows.insert(6, ['[500,0,-20]', '[0.5,0,0]', '140', '', '1'])         # cannot converge
with open(sys.argv[1], 'w', newline='') as f:                        # csv writes CRLF line ends
    w = csv.writer(f)
    w.writerow(['ends.end.position', 'environment.current', 'rod.segments.1.length',
                'rod.segments.4.length', 'analysis.max_iterations'])
    w.writerows(rows)
PY
expect_exit 2 "$MFROD" sweep "$TMP/riser.yaml" "$TMP/cases.csv" -o "$TMP/s1" --quiet
expect_exit 2 "$MFROD" sweep "$TMP/riser.yaml" "$TMP/cases.csv" -o "$TMP/s2" --jobs 2 --quiet
HAVE_MPI=0
if command -v mpirun >/dev/null; then
  HAVE_MPI=1
  root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
  timeout 120 mpirun "${root[@]}" --oversubscribe -n 2 "$MFROD" sweep "$TMP/riser.yaml" "$TMP/cases.csv" \
    -o "$TMP/smpi" --quiet >/dev/null 2>&1
fi
if (cd "$TMP" && HAVE_MPI=$HAVE_MPI python3 - <<'PY'); then ok; else bad "sweep of the riser"; fi
import csv, json, os, subprocess
M = os.environ['MFROD']
tab = list(csv.reader(open('s1/sweep.csv')))
keys = ['ends.end.position', 'environment.current', 'rod.segments.1.length', 'rod.segments.4.length', 'analysis.max_iterations']
want = (['case'] + keys + ['status', 'failure_kind', 'iterations', 'seconds', 'max_tension', 'max_tension_s',
        'min_bend_radius', 'start_reaction_x', 'start_reaction_y', 'start_reaction_z',
        'end_reaction_x', 'end_reaction_y', 'end_reaction_z'])
assert tab[0][:len(want)] == want, tab[0]
for k in (1, 2, 3):
    assert f'segment_{k}_max_tension' in tab[0] and f'segment_{k}_utilization' in tab[0]
assert 'touchdown_s' not in tab[0]       # no seabed in the model
rows = [dict(zip(tab[0], r)) for r in tab[1:]]
assert [r['case'] for r in rows] == [str(i) for i in range(1, 10)]
st = [(r['status'], r['failure_kind']) for r in rows]
assert st[2] == ('invalid', 'input') and 'environment.current' in rows[2]['message'], rows[2]
assert st[4] == ('invalid', 'input') and 'rod.segments' in rows[4]['message'], rows[4]
assert st[6][0] == 'failed' and st[6][1] not in ('', 'input', 'crashed', 'timeout', 'error'), rows[6]
assert all(s == ('converged', '') for i, s in enumerate(st) if i not in (2, 4, 6)), st
assert all(rows[i]['iterations'] == '' and rows[i]['max_tension'] == '' for i in (2, 4)), 'invalid rows carry numbers'
si = tab[0].index('seconds')
for other in ('s2', 'smpi'):
    if not os.path.exists(f'{other}/sweep.csv'):
        assert other == 'smpi' and os.environ['HAVE_MPI'] == '0', f'{other}: no table'; continue
    o = list(csv.reader(open(f'{other}/sweep.csv')))
    diff = [(a[0], tab[0][j]) for a, b in zip(tab, o) for j in range(len(a)) if j != si and a[j] != b[j]]
    assert len(o) == len(tab) and not diff, (other, diff[:5])
# a row is the single solve of its case, to the last digit (segment columns too)
for i in (0, 7):
    r = rows[i]
    a = [M, 'solve', 'riser.yaml', '--json', '--quiet'] + [x for k in keys if r[k] for x in ('--set', f'{k}={r[k]}')]
    d = json.loads(subprocess.run(a, capture_output=True, text=True, timeout=60).stdout)
    s, last = d['summary'], d['steps'][-1]
    exp = {'iterations': str(d['newton_iterations']), 'max_tension': s['max_tension'], 'max_tension_s': s['max_tension_s'],
           'min_bend_radius': s['min_bend_radius']}
    for e in ('start', 'end'):
        for j, c in enumerate('xyz'): exp[f'{e}_reaction_{c}'] = last['reactions'][e][j]
    for g in s['segments']:
        for f in ('max_tension', 'max_tension_s', 'min_bend_radius'):
            exp[f'segment_{g["segment"] + 1}_{f}'] = g[f]
    bad = [(k, r[k], v) for k, v in exp.items() if r[k] != (v if isinstance(v, str) else '%.17g' % v)]
    assert not bad, (i, bad)
print('sweep: columns, statuses, serial = --jobs 2 = mpirun -n 2, rows = single solves')
PY

# ---- 6. the line-type table is SI only: a model in other units may not use it ----
sed 's/^rod:/units: consistent\nrod:/' "$TMP/leg.yaml" >"$TMP/leg_mm.yaml"
expect_exit 1 "$MFROD" solve "$TMP/leg_mm.yaml" -o "$TMP/legmm"
expect_grep 'leg_mm.yaml:[0-9]+:[0-9]+: error: rod.segments.0.type: the line-type table is in SI units' "$TMP/err" "type refused with units: consistent"
[ ! -e "$TMP/legmm" ] && ok || bad "a refused model wrote output"
finish
