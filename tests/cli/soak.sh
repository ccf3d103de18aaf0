# Property-based soak test (docs/reliability.md, "Soak test"): a CI-sized batch of random valid
# models from tests/soak/soak.py, solved by `mfrod solve MODEL -o DIR --quiet [--json]`, each checked
# for its exit status (0 or 2; never a crash, a sanitizer report or a hang), finite numbers
# everywhere, the failure record of exit 2, equilibrium of reactions and loads at every step of
# exit 0, and determinism on a sample. A fixed seed: the same models every run. A failure prints
# the seed, the model's index and the model, and `soak.py --seed S --index I` reproduces it.
#   SOAK_SEED, SOAK_COUNT: override the seed and the number of models.
source "$(dirname "$0")/lib.sh"
BUILD=$(cd "$(dirname "$MFROD")" && pwd)
PY=${PYTHON:-python3}
if ! command -v "$PY" >/dev/null 2>&1; then
  echo "soak: $PY not found" >&2
  exit 1
fi
# The ASan+UBSan build runs the same models some 4 times slower: a smaller batch, a longer
# timeout per model (a hang is still caught), and the sanitizers' reports made fatal.
if grep -q '^MFROD_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null; then
  count=${SOAK_COUNT:-100}
  per_model=90
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
else
  count=${SOAK_COUNT:-450}
  # A hang is caught at 45 s of CPU time (soak.py: RLIMIT_CPU, and 4 times it of wall clock):
  # the slowest models (seed 20261214, index 58: 13867 Newton iterations on 43 nodes; index 12)
  # take about 7 s alone; 45 s of wall clock was passed on a CI machine busy beside them.
  per_model=45
fi
seed=${SOAK_SEED:-20261214}
export OPENBLAS_NUM_THREADS=1
start=$(date +%s)
"$PY" "$SRC/tests/soak/soak.py" --seed "$seed" --count "$count" --mfrod "$MFROD" --jobs 1 \
  --timeout "$per_model" --retry-factor 1 --rerun 0.1 --keep "$TMP/failures" --tmp "$TMP" >"$TMP/soak.out" 2>&1
rc=$?
cat "$TMP/soak.out"
echo "soak: $(($(date +%s) - start)) s"
if [ "$rc" -eq 0 ]; then ok; else
  bad "soak: seed $seed, $count models: findings above (exit $rc)"
  for f in "$TMP"/failures/finding-*.yaml; do
    [ -f "$f" ] || continue
    echo "---- $(basename "$f")" >&2
    cat "$f" >&2
  done
fi

# Each fault the soak found stays fixed: its reproducer ends as its header's "Expect: exit N"
# says (the slow ones, marked "Expect: slow", run in the release build only).
for f in "$SRC"/tests/soak/faults/*.yaml; do
  want=$(sed -n 's/^# Expect: exit \([0-9]\).*/\1/p' "$f")
  if [ -z "$want" ]; then
    grep -q '^# Expect: slow' "$f" && continue
    bad "$(basename "$f"): no '# Expect: exit N' line"
    continue
  fi
  expect_exit "$want" timeout $((per_model * 3)) "$MFROD" solve "$f" -o "$TMP/fault" --quiet
done
finish
