# Hostile environments and inputs (docs/reliability.md): places that cannot be written, files that
# are not model files, inputs far too large or too deep, and every fuzzing input kept in the tree.
# A refusal exits 1 promptly with "PLACE: error: MESSAGE" on standard error and nothing on standard
# output; no input makes mfrod crash (exit >= 128), hang, or write a NaN or an infinity.
source "$(dirname "$0")/lib.sh"

good='rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
analysis: {steps: 2}'
printf '%s\n' "$good" >"$TMP/good.yaml"

# refuse NAME MESSAGE-REGEX CMD...: CMD exits 1 within 20 s, with an error message matching
# MESSAGE-REGEX on stderr and nothing on stdout.
refuse() {
  local name=$1 msg=$2
  shift 2
  expect_exit 1 timeout 20 "$@"
  expect_grep ': error: ' "$TMP/err" "$name: error line"
  expect_grep "$msg" "$TMP/err" "$name: message"
  if [ -s "$TMP/out" ]; then bad "$name: printed on stdout"; else ok; fi
}

# known NAME CONDITION...: a hostile case that mfrod gets wrong today (docs/reliability.md lists
# it). Reported, not counted, until it is fixed; then it passes like any check.
known() {
  local name=$1
  shift
  if "$@"; then ok; else echo "KNOWN BUG (not counted): $name" >&2; fi
}

# ---- output places that cannot be written -------------------------------------------------------
# Root ignores permission bits, so the read-only places are ones no permission makes writable.
refuse proc-file-component 'cannot be created' \
  "$MFROD" solve "$TMP/good.yaml" -o /proc/version/x --quiet
refuse proc-dir 'not writable|cannot be created' "$MFROD" solve "$TMP/good.yaml" -o /proc --quiet
if [ -d /sys/kernel ]; then
  refuse sys-new-dir 'cannot be created|not writable' \
    "$MFROD" solve "$TMP/good.yaml" -o /sys/mfrod-hostile-$$ --quiet
  [ -e /sys/mfrod-hostile-$$ ] && bad "sys-new-dir: created /sys/mfrod-hostile-$$" || ok
  refuse sys-dir 'not writable|cannot be created' \
    "$MFROD" solve "$TMP/good.yaml" -o /sys/kernel --quiet
fi
: >"$TMP/afile"
refuse file-component 'cannot be created' "$MFROD" solve "$TMP/good.yaml" -o "$TMP/afile/sub" --quiet
refuse output-is-file 'not a directory' "$MFROD" solve "$TMP/good.yaml" -o "$TMP/afile" --quiet
refuse dev-null-component 'cannot be created' \
  "$MFROD" solve "$TMP/good.yaml" -o /dev/null/results --quiet
refuse empty-output-path 'output directory name is empty' "$MFROD" solve "$TMP/good.yaml" -o "" --quiet
refuse name-too-long 'too long|cannot be created' \
  "$MFROD" solve "$TMP/good.yaml" -o "$TMP/$(head -c 300 /dev/zero | tr '\0' a)" --quiet
# Parents made on the way to a directory that cannot be made are removed again (F10).
long=$(head -c 250 /dev/zero | tr '\0' b)
deep="$TMP/made"
for i in $(seq 20); do deep="$deep/$long"; done
refuse deep-path 'too long|cannot be created' "$MFROD" solve "$TMP/good.yaml" -o "$deep" --quiet
[ -e "$TMP/made" ] && bad "deep-path: left $(find "$TMP/made" -type d | wc -l) directories" || ok
if [ "$(id -u)" -ne 0 ]; then
  mkdir -p "$TMP/readonly" && chmod 555 "$TMP/readonly"
  refuse chmod-555 'not writable' "$MFROD" solve "$TMP/good.yaml" -o "$TMP/readonly" --quiet
  refuse chmod-555-sub 'cannot be created' \
    "$MFROD" solve "$TMP/good.yaml" -o "$TMP/readonly/sub" --quiet
  chmod 755 "$TMP/readonly"
fi
# A directory where an older mfrod put its writability probe: the probe is now a fresh
# mkstemp file, so the directory is in nobody's way.
mkdir -p "$TMP/probe-dir/.mfrod-write-test"
expect_exit 0 "$MFROD" solve "$TMP/good.yaml" -o "$TMP/probe-dir" --quiet
[ -s "$TMP/probe-dir/result.json" ] && ok || bad "probe-is-dir: no result.json"
# The probe's name taken by a symbolic link: the file it points to must survive.
mkdir -p "$TMP/probe-link"
echo precious >"$TMP/victim"
ln -s "$TMP/victim" "$TMP/probe-link/.mfrod-write-test"
expect_exit 0 "$MFROD" solve "$TMP/good.yaml" -o "$TMP/probe-link" --quiet
grep -q precious "$TMP/victim" && ok || bad "probe-link: the link's target was overwritten"
[ -L "$TMP/probe-link/.mfrod-write-test" ] && ok || bad "probe-link: the link was removed"
# A result file's name taken by a directory: refused before anything is solved or written.
mkdir -p "$TMP/taken/result.json"
refuse result-json-is-dir 'result.json' "$MFROD" solve "$TMP/good.yaml" -o "$TMP/taken" --quiet
[ "$(ls -A "$TMP/taken")" = result.json ] && ok || bad "result-json-is-dir: wrote $(ls -A "$TMP/taken" | tr '\n' ' ')"

# A full disk, simulated by a file-size limit (ulimit -f, SIGXFSZ ignored: write fails with
# EFBIG): the run says which file it could not write and exits 1; the previous result.json stays
# whole and no temporary file is left.
expect_exit 0 "$MFROD" solve "$SRC/examples/catenary.yaml" -o "$TMP/full" --quiet
before=$(md5sum <"$TMP/full/result.json")
expect_exit 1 bash -c "trap '' XFSZ; ulimit -f 16; exec \"\$0\" solve \"\$1\" --set discretization.nodes=81 -o \"\$2\" --quiet" \
  "$MFROD" "$SRC/examples/catenary.yaml" "$TMP/full"
expect_grep 'error: cannot write: File too large' "$TMP/err" "full disk: the failed write named"
[ "$(md5sum <"$TMP/full/result.json")" = "$before" ] && ok || bad "full disk: result.json changed"
ls -A "$TMP/full" | grep -q -- '\.tmp\|XXXXXX\|probe' && bad "full disk: temporary files left" || ok
python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$TMP/full/result.json" && ok || bad "full disk: result.json not whole"

# A title and an output path with quotes cannot run commands through gnuplot's script (gnuplot
# has `system`): they are quoted as gnuplot text, and the plot is made.
if command -v gnuplot >/dev/null; then
  { printf '%s\n' "$good"; printf 'title: "it'"'"'s; system '"'"'touch %s/pwned'"'"'; x"\n' "$TMP"; } >"$TMP/inject.yaml"
  expect_exit 0 "$MFROD" solve "$TMP/inject.yaml" -o "$TMP/o'q" --quiet
  expect_exit 0 "$MFROD" plot "$TMP/o'q/result.json" -o "$TMP/o'q"
  [ -e "$TMP/pwned" ] && bad "plot: the title ran a command" || ok
  [ -s "$TMP/o'q/inject.png" ] && ok || bad "plot: no picture for a quoted title and path"
fi

# ---- model files that are not model files --------------------------------------------------------
refuse model-is-dir 'Is a directory' "$MFROD" solve "$TMP" -o "$TMP/o-dir" --quiet
refuse model-missing 'cannot open' "$MFROD" solve "$TMP/nothing-here.yaml" -o "$TMP/o-missing" --quiet
refuse model-dev-null 'not a regular file' "$MFROD" solve /dev/null -o "$TMP/o-null" --quiet
refuse model-dev-zero 'not a regular file' timeout 10 "$MFROD" solve /dev/zero -o "$TMP/o-zero" --quiet
# A FIFO nobody writes to is refused at once, not waited on (issue 16); so is a check of one.
mkfifo "$TMP/fifo.yaml"
refuse model-fifo 'not a regular file' timeout 5 "$MFROD" solve "$TMP/fifo.yaml" -o "$TMP/o-fifo" --quiet
refuse check-fifo 'not a regular file' timeout 5 "$MFROD" check "$TMP/fifo.yaml"
rm -f "$TMP/fifo.yaml"
: >"$TMP/empty.yaml"
refuse model-empty 'empty' "$MFROD" solve "$TMP/empty.yaml" -o "$TMP/o-empty" --quiet
yes '# one comment line of a model file far too large to be one' | head -c 100000000 >"$TMP/huge.yaml"
cpu_mark
refuse model-100MB 'larger than 64 MB' timeout 60 "$MFROD" solve "$TMP/huge.yaml" -o "$TMP/o-huge" --quiet
cpu_used
[ "$cpu_s" -le 10 ] && ok || bad "model-100MB: took more than 10 s of CPU time"
rm -f "$TMP/huge.yaml"
# 1e6 nested brackets: refused by the text screen before libfyaml reads them (F7).
head -c 1000000 /dev/zero | tr '\0' '[' >"$TMP/brackets.yaml"
refuse nested-brackets 'nests deeper' timeout 20 "$MFROD" solve "$TMP/brackets.yaml" -o "$TMP/o-b" --quiet
head -c 1000000 /dev/zero | tr '\0' '{' >"$TMP/braces.yaml"
refuse nested-braces 'nests deeper' timeout 20 "$MFROD" solve "$TMP/braces.yaml" -o "$TMP/o-c" --quiet
{ printf 'rod: {length: 1, EA: 1, load: '; head -c 1000000 /dev/zero | tr '\0' '['; } >"$TMP/deep-value.yaml"
refuse nested-value 'nests deeper' timeout 20 "$MFROD" solve "$TMP/deep-value.yaml" -o "$TMP/o-v" --quiet
refuse nested-set 'nests deeper' timeout 20 "$MFROD" solve "$TMP/good.yaml" \
  --set "rod.load=$(head -c 100000 /dev/zero | tr '\0' '[')" -o "$TMP/o-s" --quiet
# 60 MB of '[' (within the 64 MB limit): refused within 5 s (0.2 s alone), at line 1 column 65 (F7; it cost
# minutes and gigabytes while libfyaml saw the brackets first).
head -c 60000000 /dev/zero | tr '\0' '[' >"$TMP/brackets60.yaml"
cpu_mark
refuse nested-60MB '1:65: error: the YAML nests deeper than 64 levels' timeout 60 \
  "$MFROD" solve "$TMP/brackets60.yaml" -o "$TMP/o-b60" --quiet
cpu_used
[ "$cpu_s" -le 5 ] && ok || bad "nested-60MB: took more than 5 s of CPU time"
rm -f "$TMP/brackets60.yaml"
# Brackets inside quotes and comments are text, not nesting.
{ printf '%s\n' "$good"; printf 'title: "%s"  # %s\n' "$(head -c 200 /dev/zero | tr '\0' '[')" \
  "$(head -c 200 /dev/zero | tr '\0' '{')"; } >"$TMP/quoted-brackets.yaml"
expect_exit 0 "$MFROD" solve "$TMP/quoted-brackets.yaml" -o "$TMP/o-q" --quiet
# A document of 2 million values (F8): refused while composing, within 10 s.
{ printf 'title: ['; head -c 2000000 /dev/zero | tr '\0' '1' | sed 's/1/1,/g'; printf '1]\n'; } >"$TMP/values.yaml"
# (About 1 s in the release build; the sanitizers make composing 1.5 million values slow.)
limit=10
case $MFROD in *sanitize*) limit=60 ;; esac
cpu_mark
refuse many-values 'more than 1500000 values' timeout 60 "$MFROD" solve "$TMP/values.yaml" -o "$TMP/o-n" --quiet
cpu_used
[ "$cpu_s" -le $limit ] && ok || bad "many-values: took more than $limit s of CPU time"
rm -f "$TMP/values.yaml"
# A run that would record a million steps (15 min and 12 GB when it was accepted).
refuse million-steps 'record 1000000 steps' "$MFROD" solve "$TMP/good.yaml" \
  --set analysis.steps=1000000 -o "$TMP/o-m" --quiet
refuse record-memory 'GB of results' "$MFROD" solve "$TMP/good.yaml" --set analysis.steps=50000 \
  --set discretization.nodes=3000 -o "$TMP/o-g" --quiet
for d in o-dir o-missing o-null o-zero o-huge o-b o-c o-v o-s o-b60 o-n o-m o-g; do
  [ -e "$TMP/$d" ] && bad "$d: wrote output" || ok
done

# ---- every kept fuzzing input --------------------------------------------------------------------
# any_run NAME CMD...: CMD ends within 30 s with 0, 1 or 2; a written result holds finite numbers.
any_run() {
  local name=$1
  shift
  rm -rf "$TMP/any"
  timeout 30 "$@" -o "$TMP/any" --quiet >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -le 2 ]; then ok; else
    bad "$name: exit $got (want 0, 1 or 2; 124 is a hang, >= 128 a crash)"
    sed 's/^/  stderr: /' "$TMP/err" | head -5 >&2
  fi
  if [ -f "$TMP/any/result.json" ]; then
    if python3 - "$TMP/any/result.json" <<'PY'; then ok; else bad "$name: result.json"; fi
import json, math, sys
def bad_constant(c):
    raise ValueError("non-finite constant " + c)
d = json.load(open(sys.argv[1]), parse_constant=bad_constant)
def walk(v, where):
    if isinstance(v, float) and not math.isfinite(v):
        raise ValueError(where)
    if isinstance(v, dict):
        for k, x in v.items():
            walk(x, where + "." + k)
    if isinstance(v, list):
        for i, x in enumerate(v):
            if x is None: raise ValueError(where + " holds null")
            walk(x, "%s[%d]" % (where, i))
for k, st in enumerate(d.get("steps", [])):
    walk(st.get("nodes"), "steps[%d].nodes" % k)
    walk(st.get("samples", {}), "steps[%d].samples" % k)
    walk(st.get("reactions"), "steps[%d].reactions" % k)
PY
    if cat "$TMP/any"/step_*.csv 2>/dev/null | grep -v '^s,' | grep -qiE 'nan|inf'; then
      bad "$name: a step file holds nan or inf"
    else ok; fi
  fi
}

fallback='rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
point_loads: [{s: 50, force: [0, 0, -500]}]
stages: [{steps: 2, set: {ends.end.position: [90, 0, 0]}}]'
for f in "$SRC"/fuzz/regressions/*/*; do
  [ -f "$f" ] || continue
  case $f in
    */regressions/set/*)
      # fuzz_set's format: a KEY=VALUE line (to the first NUL or newline), then the model text.
      python3 - "$f" "$TMP/reg.set" "$TMP/reg.yaml" "$fallback" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
cut = min([i for i in (data.find(b"\0"), data.find(b"\n")) if i >= 0] or [len(data)])
open(sys.argv[2], "wb").write(data[:cut])
open(sys.argv[3], "wb").write(data[cut + 1:] if cut < len(data) else sys.argv[4].encode() + b"\n")
PY
      any_run "regression $(basename "$f")" "$MFROD" solve "$TMP/reg.yaml" --set "$(cat "$TMP/reg.set")"
      ;;
    *) any_run "regression $(basename "$f")" "$MFROD" solve "$f" ;;
  esac
done

# ---- every seed of the fuzz corpus, solved -------------------------------------------------------
for f in "$SRC"/fuzz/corpus/*; do
  [ -f "$f" ] && any_run "seed $(basename "$f")" "$MFROD" solve "$f"
done

finish
