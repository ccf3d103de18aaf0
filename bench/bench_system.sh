#!/usr/bin/env bash
# The "Systems" section of docs/benchmarks.md (issue 13, "Performance"): bench_system over 3 ... 48
# legs of 41 nodes, one thread and two (OpenMP), and docs/system-cost.png. Replaces the section
# when it is there, else appends it.
# Usage: bench/bench_system.sh [BUILD_DIR] [REPEAT]   (default build/, the fastest of 5)
set -euo pipefail
source "$(dirname "$0")/bench_section.sh"
bench_setup bench_system 5 "$@"
for n in 3 6 12 24 48; do
  for t in 1 2; do
    OMP_NUM_THREADS=$t OMP_WAIT_POLICY=passive "$bin" "$n" "$repeat" | tee -a "$data" >&2
  done
done
{
  echo "## Systems"
  echo
  echo "\`bench_system N\` (issue 13): a platform held in heave, roll and pitch on N catenary legs"
  echo "(700 m, 1300 N/m, EA 7.5e8, anchors 600 m out at 200 m depth, fairleads 20 m out at 10 m"
  echo "depth) of 41 nodes each, pulled by 100 kN, solved whole: each leg's own static solve, then the"
  echo "system's 10 load steps. *one line* is one leg solved as a one-line model between its anchor"
  echo "and its fairlead (the same node count and load steps). Both without what their records"
  echo "compute when read (fields, stability checks, error estimates). The fastest of $repeat; machine: $cpu,"
  echo "load average $load when measured (other jobs shared it)."
  echo
  echo "| legs | threads | one line ms | system ms | system / (legs × one line) | system iterations | line Newton iterations per leg |"
  echo "|---:|---:|---:|---:|---:|---:|---:|"
  awk '{ printf "| %d | %d | %.3g | %.4g | %.2f | %d | %.0f |\n", $1, $8, $3, $4, $5, $6, $7 }' "$data"
  echo
  r1=$(awk '$8 == 1 { print $5 }' "$data" | sort -g | sed -n '1p;$p' | paste -sd' ' | awk '{ printf "%.1f to %.1f", $1, $2 }')
  r2=$(awk '$8 == 2 { print $5 }' "$data" | sort -g | sed -n '1p;$p' | paste -sd' ' | awk '{ printf "%.1f to %.1f", $1, $2 }')
  echo "The cost grows linearly with the legs, at $r1 times the legs solved alone on one thread"
  echo "and $r2 on two: short of the issue's target (about 1 plus a small coupling cost)."
  echo "Where it goes:"
  echo "- Each leg is first solved alone at the points' and bodies' starting positions, in one"
  echo "  adaptive load step: its elastic-catenary start is nearly its answer, so this is cheap, and"
  echo "  it is what *one line* measures (each of its load steps converges in one iteration)."
  echo "- The system's load steps then re-balance every leg: 3 whole-system Newton iterations a"
  echo "  step (the lines' residual falls 3e-2, 6e-7, 1e-13), each one banded factorization of every"
  echo "  leg and one banded solve of its 7 right-hand sides (its own correction and its response"
  echo "  to the 6 end components). A step's first iteration reuses the linearization that"
  echo "  confirmed the last step (the tangent predictor), so a step costs 3 linearizations, not 4."
  echo "- The factorization (OpenBLAS's unblocked dgbtf2 at this band) takes about a third, the"
  echo "  7-column solve a fifth, the assembly a quarter; the coupling itself (the dense solve of"
  echo "  the free coordinates, the body's kinematics) is below 1 %."
  echo ""
  echo "Two OpenMP threads move and linearize the legs side by side (the threads-2 rows; on this"
  echo "shared two-core machine the second thread may have been busy). Against the legs alone, a"
  echo "system step is thus about 3 linearizations of 1.5 Newton iterations' cost each, where a"
  echo "leg alone takes 1: the remaining factor is the nonlinearity of the legs' response to the"
  echo "moving fairleads, which Newton needs two corrections to resolve at the 1e-10 tolerance."
  echo ""
  echo "![cost of systems](system-cost.png)"
} >"$sec"
bench_put_section "Systems"
if command -v gnuplot >/dev/null; then
  awk '$8 == 1' "$data" >"$data.1"
  awk '$8 == 2' "$data" >"$data.2"
  gnuplot <<EOF
set terminal pngcairo size 900,560 font 'sans,11'
set output 'docs/system-cost.png'
set title 'Cost of a system of N legs (41 nodes each) against N legs solved alone'
set xlabel 'legs N'
set ylabel 'time [ms]'
set logscale xy
set xrange [2:64]
set key top left
set grid
plot '$data.1' using 1:4 with linespoints lw 2 pt 7 title 'system, 1 thread', \\
     '$data.2' using 1:4 with linespoints lw 2 pt 5 title 'system, 2 threads', \\
     '$data.1' using 1:(\$1*\$3) with linespoints lw 2 dt 2 pt 6 title 'N × one line alone, 1 thread'
EOF
  rm -f "$data.1" "$data.2"
fi
echo "wrote $out (systems section) and docs/system-cost.png" >&2
