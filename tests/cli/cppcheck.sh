# Static analysis: cppcheck reports nothing on src/ that .cppcheck-suppressions does not explain.
source "$(dirname "$0")/lib.sh"
if ! command -v cppcheck >/dev/null; then
  bad "cppcheck is not installed (scripts/install-deps.sh installs it)"
  finish
  exit 1
fi
cppcheck --enable=warning,performance,portability --std=c11 --quiet --error-exitcode=3 \
  --suppressions-list="$SRC/.cppcheck-suppressions" -I "$SRC/include" -I "$SRC/src" "$SRC/src" \
  >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 0 ]; then ok; else bad "cppcheck (exit $rc):"; head -20 "$TMP/err" >&2; fi
finish
