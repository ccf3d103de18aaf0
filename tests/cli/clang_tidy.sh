# Static analysis: clang-tidy, with the checks of .clang-tidy (each disabled one has its reason
# there), reports nothing on src/. Run in the plain build only (labelled slow: about a minute).
source "$(dirname "$0")/lib.sh"
if ! command -v clang-tidy >/dev/null; then
  bad "clang-tidy is not installed (scripts/install-deps.sh installs it)"
  finish
  exit 1
fi
# A compilation database of the library and the program, configured only (nothing is built).
cmake -S "$SRC" -B "$TMP/db" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null 2>"$TMP/err" ||
  { bad "cmake could not configure"; cat "$TMP/err" >&2; finish; exit 1; }
(cd "$SRC" && git ls-files 'src/*.c' 2>/dev/null || ls src/*.c src/*/*.c) | sed "s|^|$SRC/|" |
  xargs -P 2 -n 4 clang-tidy -p "$TMP/db" --quiet >"$TMP/out" 2>"$TMP/err"
rc=$?
findings=$(grep -cE '(warning|error): ' "$TMP/out")
if [ "$rc" -eq 0 ] && [ "$findings" -eq 0 ]; then ok; else
  bad "clang-tidy: $findings findings (exit $rc):"
  grep -E '(warning|error): ' "$TMP/out" | head -20 >&2
fi
finish
