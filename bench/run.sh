#!/usr/bin/env bash
# Regenerates docs/benchmarks.md (and docs/benchmarks.png): the cost of a static solve against
# the number of nodes, planar and 3D, of repeated solves of one model through the API
# (bench_repeat, C and python), and of 200-step snag histories (bench_snag).
# Usage: bench/run.sh [BUILD_DIR] [all|snag|repeat]   (default build/, all). `snag` or `repeat`
# regenerates only that section, keeping the others as they were measured.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
what=${2:-all}
bin=$build/bench_scaling
[ -x "$bin" ] && [ -x "$build/bench_snag" ] && [ -x "$build/bench_repeat" ] ||
  { echo "build first: make" >&2; exit 1; }
out=docs/benchmarks.md
data=$(mktemp)
snag=$(mktemp)
kept=$(mktemp)
trap 'rm -f "$data" "$snag" "$out.tmp" "$kept"' EXIT
# The sections other benchmarks write into the same page (bench_linsolve, bench_segments.sh,
# bench_sweep.sh: every "## " section but this script's two), kept as they were measured.
[ -f "$out" ] && awk '/^## / { keep = ($0 !~ /^## (Repeated solves|Snag histories)$/) } keep' \
  "$out" >"$kept" || :
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')

# The snag histories: each case run three times, the fastest kept.
snag_section() {
  for c in lift lift-stiff trawl; do
    best=""
    for r in 1 2 3; do
      line=$("$build/bench_snag" "$c")
      t=$(echo "$line" | awk '{ print $5 }')
      if [ -z "$best" ] || awk -v a="$t" -v b="$(echo "$best" | awk '{ print $5 }')" 'BEGIN { exit !(a < b) }'; then
        best=$line
      fi
    done
    echo "$best" | tee -a "$snag" >&2
  done
  echo "## Snag histories"
  echo
  echo "\`bench_snag\` (issue 4): a 200-step quasi-static history of a seabed cable hooked at mid-span,"
  echo "on 201 evenly spaced nodes, timed whole: set-up, every step's Newton solve and its record"
  echo "(fields at the nodes and at the output samples, reactions, the stability check). Machine: $cpu,"
  echo "one thread; each case run three times, the fastest kept (load average $(cut -d' ' -f1 /proc/loadavg) when"
  echo "measured)."
  echo
  echo "- *lift*: \`examples/snag.yaml\` (202 m, EI = 0, 100 N/m, frictionless seabed k = 1e5 N/m/m),"
  echo "  the hook lifted from 2 to 10 m; planar."
  echo "- *lift-stiff*: the same on a stiff seabed, k = 1e9 N/m/m: a step whose Newton solve fails at"
  echo "  full stiffness (contact changing along the ringing of the touchdown on even nodes) is retried"
  echo "  by the stiffness continuation, from k = 1e5 w/L up tenfold per solve: the iteration counts."
  echo "- *trawl*: \`examples/trawl.yaml\` on even nodes (500 m power cable, EI = 1e4, EA = 5e8,"
  echo "  200 N/m, k = 1e7, friction 0.6), lifted 5 m in 40 steps and dragged 20 m sideways in 160; 3D."
  echo
  echo "| case | nodes | equations | steps | total s | ms / step | Newton its / step | most its in a step | cut-backs | in Newton s |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  awk '{ printf "| %s | %d | %d | %d | %.3g | %.3g | %.3g | %d | %d | %.3g |\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10 }' "$snag"
  echo
  echo "The rest of a step's time, outside Newton, is its record: the fields at 1001 or 2001 samples"
  echo "and the stability check of the converged state."
}

# Repeated solves of examples/catenary.yaml (bench_repeat): the C loop and the python loop, each
# run three times, the fastest kept; where the time goes, from perf when it is installed.
repeat_section() {
  local c="" py="" line t
  for r in 1 2 3; do
    line=$("$build/bench_repeat" examples/catenary.yaml 4000)
    t=$(echo "$line" | tr ' ' '\n' | awk -F= '$1 == "total_ms" { print $2 }')
    if [ -z "$c" ] || awk -v a="$t" -v b="$(echo "$c" | tr ' ' '\n' | awk -F= '$1 == "total_ms" { print $2 }')" 'BEGIN { exit !(a < b) }'; then c=$line; fi
    if [ -f "$build/libmfrod.so" ] && command -v python3 >/dev/null; then
      t=$(MFROD_LIB="$build/libmfrod.so" python3 bench/bench_repeat.py examples/catenary.yaml 4000 | awk '{ print $3 }')
      if [ -z "$py" ] || awk -v a="$t" -v b="$py" 'BEGIN { exit !(a < b) }'; then py=$t; fi
    fi
  done
  echo "$c" >&2
  get() { echo "$c" | tr ' ' '\n' | awk -F= -v k="$1" '$1 == k { print $2 }'; }
  echo "## Repeated solves"
  echo
  echo "\`bench_repeat\` (issue 10): \`examples/catenary.yaml\` (41 nodes, EI = 0, 205 equations, $(get iterations)"
  echo "Newton iterations) solved 4000 times through the public API on one model handle: create a"
  echo "solver, solve, read the last step's reactions, destroy it; the first pass apart. The model"
  echo "handle keeps the destroyed solver, reset (include/mfrod.h \"Repeated solves\"), so every pass after"
  echo "the first reuses its basis table, problem and Newton workspace; the fields and the stability"
  echo "check are computed when first read. Each loop run three times, the fastest kept; wall-clock"
  echo "milliseconds per solve, load average $(cut -d' ' -f1 /proc/loadavg) when measured ($cpu)."
  echo
  echo "| phase | ms per solve |"
  echo "|---|---:|"
  echo "| create (the kept solver, reset) | $(get create_ms) |"
  echo "| solve (Newton; the step recorded: reactions and state) | $(get solve_ms) |"
  echo "| read the reactions | $(get reactions_ms) |"
  echo "| destroy (reset and kept) | $(get destroy_ms) |"
  echo "| **C loop, total** | **$(get total_ms)** (CPU $(get cpu_ms)) |"
  [ -n "$py" ] && echo "| the same loop in python (python/mfrod.py, ctypes) | $py |"
  echo "| a cold set-up (a solver discretized from scratch: basis table, problem, initial shape) | $(get cold_setup_ms) |"
  echo "| reading the nodes and the samples of a solved step (fields at 41 + 101 points, computed on first read; the stability check waits for mf_solver_step or _info) | $(get fields_ms) |"
  echo
  echo "Heap allocations (counted by a malloc interposed in the benchmark): $(get allocs_first) in the first"
  echo "pass (model copy, basis table, workspace), $(get allocs_per_solve) per solve after it ($(get bytes_per_solve) bytes)."
  echo
  echo "Before issue 10 every create discretized the model again and every solve computed the fields"
  echo "at the nodes and the samples and the stability check: the same loop took 0.69 ms on a quiet"
  echo "machine (138 allocations, 730 kB per solve), and side by side with this build under the same"
  echo "load, 6 times this loop's CPU time (1.3 to 1.5 ms against 0.21 to 0.24 ms). MoorPy's"
  echo "closed-form catenary takes 0.27 ms for the same line."
  if command -v perf >/dev/null && perf record -q -o "$data.perf" "$build/bench_repeat" examples/catenary.yaml 6000 loop >/dev/null 2>&1; then
    echo
    echo "Where the loop's time goes (perf, share of the samples; the BLAS calls of the triangular"
    echo "solves that dgbtrs makes through dger are counted with the factorization):"
    echo
    echo "| part | share |"
    echo "|---|---:|"
    perf report -i "$data.perf" --no-children --stdio --sort dso,sym 2>/dev/null | awk '
      /^ +[0-9.]+%/ {
        p = $1; sub(/%/, "", p); sym = $NF; dso = $2
        if (sym ~ /^(mf_assemble|local_flush|mf_stretch_law|mf_band_zero|mf_apply_ends|mf_seabed_reaction|__memset|__memcmp)/) k = "residual and tangent assembly (physics/assemble.c)"
        else if (sym ~ /^(dtbsv|dgbtrs|mf_band_solve)/) k = "triangular solves (dgbtrs)"
        else if (sym ~ /^(dgbequ|dgbtf2|dgbtrf|dger|daxpy|idamax|dscal|dswap|mf_band_factor)/ || (dso ~ /openblas/ && sym ~ /^0x/)) k = "banded LU with equilibration (dgbequ, dgbtrf)"
        else if (sym ~ /^(mf_newton|mf_solver_newton|mf_path|mf_record|mf_solver)/) k = "Newton and the stepper (norms, line search, record)"
        else k = "the rest (timers, kernel, loader)"
        share[k] += p
      }
      END { for (k in share) printf "| %s | %.0f %% |\n", k, share[k] }' | sort -t'|' -k3 -rn
    rm -f "$data.perf"
  fi
  echo
}

if [ "$what" = repeat ]; then
  [ -f "$out" ] || { echo "$out missing: run bench/run.sh $build all" >&2; exit 1; }
  sec=$(mktemp)
  repeat_section >"$sec"
  # The section replaced (or put before the snag histories), the rest as it was.
  awk -v f="$sec" '
    /^## Repeated solves/ { skip = 1; next }
    /^## / && skip { skip = 0 }
    /^## Snag histories/ && !done { while ((getline l < f) > 0) print l; done = 1 }
    !skip { print }
    END { if (!done) while ((getline l < f) > 0) print l }' "$out" >"$out.tmp"
  rm -f "$sec"
  mv "$out.tmp" "$out"
  echo "wrote $out (repeat section)" >&2
  exit 0
fi
if [ "$what" = snag ]; then
  [ -f "$out" ] || { echo "$out missing: run bench/run.sh $build all" >&2; exit 1; }
  # Everything above the section, its trailing blank lines dropped, then the section anew.
  { awk '/^## Snag histories/ { exit } { print }' "$out" | sed -e :a -e '/^\n*$/{$d;N;ba' -e '}'
    echo
    snag_section
    if [ -s "$kept" ]; then echo; cat "$kept"; fi; } >"$out.tmp"
  mv "$out.tmp" "$out"
  echo "wrote $out (snag section)" >&2
  exit 0
fi
for dim in planar 3d; do
  for n in 11 101 1001 10001 100001; do
    rep=1
    [ "$n" -le 1001 ] && rep=20
    [ "$n" -le 101 ] && rep=200
    echo "$dim $($bin $dim $n $rep)" | tee -a "$data" >&2
  done
done
# The default example's size in-process: many repeats.
cat41=$($bin planar 41 2000)
{
  echo "# Benchmarks"
  echo
  echo "Regenerate with \`make bench\` (bench/run.sh). Machine: $cpu, $(nproc) cores, one thread"
  echo "(OpenBLAS is held to one thread: the systems are banded and small per row)."
  echo "Model: a 100 m line, 100 N/m, EI = 10 N m², EA = 1e7 N, between two supports (planar:"
  echo "ends 80 m apart; 3D: far end at (60, 50, 10)); one load step from the catenary start, the"
  echo "default discretization (lrpim, support 1.5, mq (2.5, 1.5), degree 4, 4 Gauss points per piece)."
  echo "Times are wall-clock milliseconds; *setup* builds the basis table and the initial state,"
  echo "*solve* runs Newton and post-processes the converged state (fields at the nodes, reactions);"
  echo "*ms / iteration* is the time inside Newton over the iterations (residual, tangent,"
  echo "factorization, solve and the line search's checks); *factor* is one banded LU (dgbtrf with"
  echo "equilibration) alone, *assemble* one residual and tangent; *peak* is the process's peak"
  echo "resident memory."
  echo
  echo "| model | nodes | equations | band | Newton its | setup ms | solve ms | ms / iteration | factor ms | assemble ms | iteration / factor | peak MB |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  awk '{ printf "| %s | %d | %d | %d | %d | %.4g | %.4g | %.4g | %.4g | %.4g | %.2f | %.0f |\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $8/$9, $11 }' "$data"
  echo
  echo "Growth from 10,001 to 100,001 nodes (target: at most 12 times for 10 times the nodes):"
  echo
  awk '$2 == 10001 { s[$1] = $6 + $7 } $2 == 100001 { t[$1] = $6 + $7 } END { for (k in s) printf "- %s: setup + solve grows %.1f times\n", k, t[k] / s[k] }' "$data"
  echo
  set -- $cat41
  echo "The default example's size (41 nodes, planar), solved in-process 2000 times: setup $5 ms +"
  echo "solve $6 ms = $(awk -v a="$5" -v b="$6" 'BEGIN { printf "%.3f", a + b }') ms per static solve ($4 Newton iterations)."
  echo
  echo "![time per solve against nodes](benchmarks.png)"
  echo
  repeat_section
  snag_section
  if [ -s "$kept" ]; then echo; cat "$kept"; fi
} >"$out.tmp"
mv "$out.tmp" "$out"
if command -v gnuplot >/dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,600 font 'sans,10'
set output 'docs/benchmarks.png'
set logscale xy
set grid
set key top left
set xlabel 'nodes'
set ylabel 'milliseconds'
set title 'mfrod: cost against the number of nodes (lrpim, one thread)'
plot '< grep ^planar $data' using 2:(\$6+\$7) with linespoints title 'planar: setup + solve', \
     '< grep ^3d $data' using 2:(\$6+\$7) with linespoints title '3D: setup + solve', \
     '< grep ^3d $data' using 2:8 with linespoints title '3D: one Newton iteration', \
     '< grep ^3d $data' using 2:9 with linespoints title '3D: banded factorization', \
     '< grep ^3d $data' using 2:(\$2*0.02) with lines dt 2 lc rgb 'gray' title 'linear'
GP
fi
echo "wrote $out" >&2
bench/bench_sweep.sh "$build"   # docs/sweeps.md "Benchmark": sweep throughput
bench/bench_seabed.sh "$build"  # "Seabed line against its closed form"
