# shellcheck shell=bash
# What bench_segments.sh, bench_system.sh and bench_seabed.sh share, sourced by each: the run's
# set-up and putting a section into docs/benchmarks.md. Every name defined here starts with
# bench_ or is one of the variables bench_setup documents.

# bench_setup PROGRAM REPEAT [BUILD_DIR] [REPEAT]: from the source tree's root, sets build (the
# third argument, default build), repeat (the fourth, default REPEAT), bin (build/PROGRAM, which
# must be built), out (docs/benchmarks.md), data and sec (temporary files, removed on exit), cpu
# (the machine's model name) and load (its load average now).
bench_setup() {
  cd "$(dirname "$0")/.."
  build=${3:-build}
  repeat=${4:-$2}
  bin=$build/$1
  [ -x "$bin" ] || { echo "build first: make" >&2; exit 1; }
  out=docs/benchmarks.md
  data=$(mktemp)
  sec=$(mktemp)
  trap 'rm -f "$data" "$sec" "$out.tmp"' EXIT
  cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
  load=$(cut -d' ' -f1 /proc/loadavg)
}

# bench_put_section HEADING: the section in $sec (starting with "## HEADING") in place of that
# section of $out, the sections after it kept; appended when $out has none.
bench_put_section() {
  if grep -q "^## $1" "$out"; then
    awk -v secfile="$sec" -v head="## $1" '
      index($0, head) == 1 { while ((getline l < secfile) > 0) print l; skip = 1; next }
      skip && /^## / { skip = 0; print ""; }
      !skip { print }' "$out" >"$out.tmp"
  else
    { cat "$out"; echo; cat "$sec"; } >"$out.tmp"
  fi
  mv "$out.tmp" "$out"
}
