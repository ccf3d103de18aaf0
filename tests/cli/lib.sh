# Shared helpers of the command-line tests: run as `bash test.sh MFROD SOURCE_DIR`.
set -u
MFROD=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
passed=0
failed=0

ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }

# expect_exit CODE CMD...: runs CMD, stdout in $TMP/out, stderr in $TMP/err.
expect_exit() {
  local want=$1
  shift
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -eq "$want" ]; then ok; else bad "exit $got (want $want): $*"; sed 's/^/  stderr: /' "$TMP/err" | head -5 >&2; fi
}

# expect_grep PATTERN FILE WHAT
expect_grep() {
  if grep -qE -- "$1" "$2"; then ok; else bad "$3: /$1/ not in $(basename "$2"):"; head -5 "$2" | sed 's/^/  /' >&2; fi
}

finish() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
