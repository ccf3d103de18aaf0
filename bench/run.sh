#!/usr/bin/env bash
# Regenerates docs/benchmarks.md (and docs/benchmarks.png): the cost of a static solve against
# the number of nodes, planar and 3D. Usage: bench/run.sh [BUILD_DIR]   (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
bin=$build/bench_scaling
[ -x "$bin" ] || { echo "build first: make" >&2; exit 1; }
out=docs/benchmarks.md
data=$(mktemp)
trap 'rm -f "$data"' EXIT
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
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
} >"$out"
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
