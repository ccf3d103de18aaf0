# The Python binding (python/mfrod.py, ctypes) over the built libmfrod.so: the catenary's
# reactions, overrides, errors as exceptions, a failed solve, lists or numpy arrays, and how the
# module finds the library.
source "$(dirname "$0")/lib.sh"
BUILD=$(cd "$(dirname "$MFROD")" && pwd)
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3)
LIB=$BUILD/libmfrod.so
[ -e "$LIB" ] || { bad "no $LIB: the shared library was not built"; finish; exit; }
PYRUN=("$PY")
if grep -q '^MFROD_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null; then
  # A sanitized library loads into python only after its runtimes; python's own allocations
  # are not the library's leaks.
  asan=$(${CC:-cc} -print-file-name=libasan.so)
  ubsan=$(${CC:-cc} -print-file-name=libubsan.so)
  if [ ! -f "$asan" ] || [ ! -f "$ubsan" ]; then
    echo "skipped: sanitizer build without the sanitizer runtimes at hand"
    finish
    exit
  fi
  PYRUN=(env LD_PRELOAD="$asan:$ubsan" ASAN_OPTIONS=detect_leaks=0 "$PY")
fi
export MFROD_LIB=$LIB PYTHONPATH=$SRC/python

# The example program prints H within 1e-3 N of Irvine's 3377.2596 N.
expect_exit 0 "${PYRUN[@]}" "$SRC/examples/api/catenary.py"
H=$(awk '/^horizontal tension/ {print $3}' "$TMP/out")
awk -v h="$H" 'BEGIN { d = h - 3377.2596; exit !(d < 1e-3 && d > -1e-3) }' && ok || bad "H = '$H'"

if "${PYRUN[@]}" - "$SRC" "$TMP" <<'PY'
import os, sys
import mfrod
src, tmp = sys.argv[1], sys.argv[2]
text = open(os.path.join(src, "examples", "catenary.yaml")).read()

# From a string: both reactions, the samples, the summary.
m = mfrod.Model.from_string(text, "catenary.yaml")
s = m.solve()
assert s.converged is True and len(s) == s.nsteps == 1
start, end = s.reactions(0)
assert abs(-start[0] - 3377.2596) < 1e-3 and abs(end[0] - 3377.2596) < 1e-3, (start, end)
assert abs(start[2] + end[2] - 1e4) < 1e-6
info = s.info()
assert info["converged"] and info["nodes"] == 41 and info["dimension"] == 2, info
assert abs(info["max_tension"] - 6033.7287) < 1e-3, info
step = s.step(-1)
assert step["stage"] == 0 and step["step"] == 1 and step["samples"] == 101, step
assert len(s.samples()["tension"]) == 101
assert s.failure is None
doc = s.result()
assert doc["converged"] is True and doc["model"] == "catenary.yaml"

# Overrides: a number, a list; the next solver has them, the earlier one does not.
m.set("discretization.nodes", 21).set("ends.end.position", [70, 0, 5.0])
s2 = m.solve()
nodes = s2.nodes()
assert len(nodes["s"]) == 21 and abs(nodes["x"][-1] - 70) < 1e-9 and abs(nodes["z"][-1] - 5) < 1e-9
assert s.info()["nodes"] == 41
assert "nodes: 21" in m.yaml()
for f in mfrod.FIELDS:
    assert len(nodes[f]) == 21, f

# Lists without numpy, arrays with it.
mfrod.use_numpy = False
assert isinstance(s2.nodes()["x"], list) and isinstance(s2.reactions()[0], list)
try:
    import numpy
    mfrod.use_numpy = True
    assert isinstance(s2.nodes()["x"], numpy.ndarray) and s2.nodes()["x"].shape == (21,)
    print("numpy arrays checked")
except ImportError:
    print("numpy not installed: lists only")

# Errors: the library's code, place and message.
def refused(call, where, code=mfrod.EINPUT):
    try:
        call()
    except mfrod.Error as e:
        assert e.code == code and e.status and where in e.where and e.message, (e.code, e.where, e.message)
    else:
        raise AssertionError("no error: " + where)
refused(lambda: m.set("rod.colour", "red"), "--set rod.colour=red")
refused(lambda: m.set("discretization.nodes", 1), "--set discretization.nodes=1")
refused(lambda: s.reactions(1), "mf_solver_reactions")
refused(lambda: s.nodes(-2), "mf_solver_nodes")
refused(lambda: s.solve(), "mf_solver_solve")
refused(lambda: mfrod.Model.open(os.path.join(tmp, "none.yaml")), "none.yaml", mfrod.EIO)
refused(lambda: mfrod.Model.from_string("rod: {length: 1, EA: -5}\n", "bad.yaml"), "bad.yaml:1:")
assert len(m.solve().nodes()["s"]) == 21  # the refused overrides left the model as it was

# A step that cannot converge: False, the failure named, the steps before it kept and written.
stiff = mfrod.Model.from_string("""rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {force: [0, 0, -10]}
analysis: {steps: 4, max_iterations: 1}
""", "stiff.yaml")
f = mfrod.Solver(stiff)
calls = []
assert f.solve(progress=lambda *a: calls.append(a)) is False
assert f.failure and f.error.code == mfrod.ENOCONVERGE and "did not converge" in f.error.message
assert calls, "no progress reported"
assert f.info()["failure_kind"] == "diverged" and f.info()["unstable_steps"] == 0
assert all(f.step(k)["stable"] is True for k in range(len(f)))
f.write(os.path.join(tmp, "failed"))
assert os.path.exists(os.path.join(tmp, "failed", "result.json"))
assert f.result()["converged"] is False
f.close(); stiff.close(); m.close()

# A file with overrides at once, what the model is, touchdowns, and repeated solves (a kept
# solver reused: the same document every time).
mo = mfrod.Model.open(os.path.join(src, "examples", "snag.yaml"),
                      {"discretization.nodes": 101, "analysis.steps": 2})
mi = mo.info()
assert mi["seabed"] and mi["attachments"] == 1 and mi["method"] == "lrpim" and mi["title"], mi
assert mi["steps"] == 2 + 10 and mi["stages"] == 1, mi
assert mo.attachment(0)[0] == 101.0
refused(lambda: mo.attachment(1), "mf_model_attachment")
refused(lambda: mfrod.Model.open(os.path.join(src, "examples", "snag.yaml"), ["rod.lengthx=3"]),
        "--set rod.lengthx=3")
mo.close()
cat = mfrod.Model.open(os.path.join(src, "examples", "catenary.yaml"))
docs = []
for r in range(3):
    with mfrod.Solver(cat) as sv:
        sv.solve()
        assert sv.touchdowns() == []
        docs.append(sv.result())
assert docs[0] == docs[1] == docs[2]
cat.close()
print("python checks passed")
PY
then ok; else bad "python checks"; fi

# A system: its lines as solver views, its points and bodies with their stiffness, its line ends.
if "${PYRUN[@]}" - "$SRC" <<'PY'
import os, sys
import mfrod
src = sys.argv[1]
m = mfrod.Model.open(os.path.join(src, "examples", "spread_mooring.yaml"),
                     ["lines.%d.discretization.nodes=41" % k for k in range(3)])
s = m.solve()
assert s.converged is True and len(s) == 10
lines = s.lines()
assert [l.name for l in lines] == ["leg1", "leg2", "leg3"]
assert len(lines[0]) == 10 and len(lines[0].nodes()["s"]) == 41
c = s.connections()
p = c["platform"]
assert p["dof"] == 6 and len(p["stiffness"]) == 6 and p["stiffness"][0][0] > 1e4
assert abs(p["force"][0] + 5.0e5) < 1e-3, p["force"]
e = s.line_ends(1)
assert abs(e["end_tension"] - sum(f * f for f in e["end_force"]) ** 0.5) < 1e-6
# a line's reaction at its fairlead is minus its force on the platform
r0, r1 = lines[1].reactions()
assert all(abs(r1[k] + e["end_force"][k]) < 1e-6 * e["end_tension"] for k in range(3))
try:
    s.nodes()
    raise SystemExit("nodes() of a system did not raise")
except mfrod.Error:
    pass
lines[0].close()  # a view: nothing freed
assert s.result()["system"] is True
s.close()
print("python system checks passed")
PY
then ok; else bad "python system checks"; fi

# The module finds a library beside it, without MFROD_LIB.
mkdir -p "$TMP/beside"
cp "$SRC/python/mfrod.py" "$TMP/beside/"
cp -L "$LIB" "$TMP/beside/libmfrod.so"
if (unset MFROD_LIB; cd "$TMP" && PYTHONPATH="$TMP/beside" "${PYRUN[@]}" -c '
import mfrod, os
maps = open("/proc/self/maps").read()
assert os.path.join(os.getcwd(), "beside", "libmfrod.so") in maps, "not the library beside the module"
assert mfrod.library_version() == mfrod.__version__
'); then ok; else bad "library beside the module"; fi
finish
