# Soak of systems (docs/systems.md): random spread moorings from tests/soak/system_gen.py, each
# solved by `mfrod solve`: exit 0 or 2 only (never a crash, a sanitizer report or a hang), a
# result.json with finite numbers, for exit 0 a stable step whose body force balances the load,
# for exit 2 the failure recorded with its kind. Fixed seeds: the same models every run.
source "$(dirname "$0")/lib.sh"
BUILD=$(cd "$(dirname "$MFROD")" && pwd)
PY=${PYTHON:-python3}
seeds=$(seq 1 16)
per_model=60
if grep -q '^MFROD_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null; then
  seeds="2 4 5 11 12 13"
  per_model=300
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
fi
converged=0
for s in $seeds; do
  "$PY" "$SRC/tests/soak/system_gen.py" "$s" >"$TMP/m$s.yaml"
  # The limit is per_model seconds of CPU time (ulimit -t), which the machine's load does not
  # stretch, and four times that of wall clock; 124, 137 or 152 is a hang.
  (ulimit -t "$per_model"; exec timeout $((4 * per_model)) "$MFROD" solve "$TMP/m$s.yaml" -o "$TMP/o$s" --quiet) \
    >"$TMP/out$s" 2>"$TMP/err$s"
  rc=$?
  case $rc in 124 | 137 | 152) bad "seed $s: hang: no exit within $per_model s of CPU time or $((4 * per_model)) s of wall clock"; continue ;; esac
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 2 ]; then
    bad "seed $s: exit $rc"; sed 's/^/  /' "$TMP/err$s" | head -5 >&2; continue
  fi
  [ "$rc" -eq 0 ] && converged=$((converged + 1))
  if "$PY" - "$TMP/o$s/result.json" "$TMP/m$s.yaml" "$rc" >"$TMP/check$s" 2>&1 <<'PY'
import json, math, re, sys
path, model, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
def no_nan(x):
    raise ValueError("non-finite number %s" % x)
doc = json.load(open(path), parse_constant=no_nan)
if rc == 2:
    assert doc["converged"] is False and doc["failure"]["kind"], doc.get("failure")
else:
    assert doc["converged"] is True
    last = doc["steps"][-1]
    assert last["stable"] is True
    F = [float(v) for v in re.search(r"force: \[([^\]]*)\]", open(model).read()).group(1).split(",")]
    b = last["bodies"]["platform"]["force"]
    scale = max(1.0, max(abs(v) for v in F))
    for k in (0, 1, 5):  # the free coordinates: x, y, yaw
        assert abs(b[k] + F[k]) <= 1e-6 * scale * (20 if k == 5 else 1), (k, b[k], F[k])
print("ok")
PY
  then ok; else bad "seed $s (exit $rc):"; sed 's/^/  /' "$TMP/check$s" | tail -3 >&2; fi
done
# Most of these systems (11 of 16) have an equilibrium mfrod finds (some legs go slack past their way
# down to the seabed, which a frictionless seabed cannot hold straight: exit 2, honestly).
total=$(echo $seeds | wc -w)
need=$((total / 2))
[ "$total" -eq 16 ] && need=11   # the full set: what converges today stays converged
if [ "$converged" -ge "$need" ]; then ok; else bad "only $converged of $total converged"; fi
echo "converged: $converged of $total"
finish
