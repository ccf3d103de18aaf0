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

# cpu_mark, then cpu_used: sets cpu_s to the CPU time (user + system, whole seconds rounded up)
# of the commands run in between, their children included (mfrod under `timeout`). Time limits
# on a machine shared with other jobs are set on it, not on the wall clock, which measures the
# load. (`times` must run in this shell, not in a command substitution's subshell.)
cpu_mark() { times >"$TMP/times0"; }
cpu_used() {
  times >"$TMP/times1"
  cpu_s=$(awk 'FNR == 2 { t = 0; for (i = 1; i <= 2; i++) { split($i, a, /[ms]/); t += a[1] * 60 + a[2] }
               c[FILENAME == ARGV[1] ? 0 : 1] = t }
               END { d = c[1] - c[0]; printf "%d\n", (d == int(d)) ? d : int(d) + 1 }' \
          "$TMP/times0" "$TMP/times1")
}

finish() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
