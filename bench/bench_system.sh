#!/usr/bin/env bash
# The "Systems" section of docs/benchmarks.md (issue 13, "Performance"): bench_system over 3 ... 48
# legs of 41 nodes, one thread and two (OpenMP), and docs/system-cost.png. Replaces the section
# when it is there, else appends it.
# Usage: bench/bench_system.sh [BUILD_DIR] [REPEAT]   (default build/, the fastest of 5)
# One-thread rows are timed in the process's CPU time, two-thread rows in wall time (bench_system.c).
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
  echo "and its fairlead (the same node count and load steps): planar, as mfrod solves such a model"
  echo "(205 unknowns, band 19 + 19), and *one line 3D* the same leg with the unknowns and band of a"
  echo "system's leg (287 unknowns, band 27 + 27). All without what their records compute when read"
  echo "(fields, stability checks, error estimates). The fastest of $repeat, on one thread in the"
  echo "process's CPU time (other jobs on a shared machine stretch the wall clock far more), on two"
  echo "in wall time; machine: $cpu, load average $load when measured (other jobs shared it)."
  echo
  echo "| legs | threads | one line ms | one line 3D ms | system ms | system / (legs × one line) | system / (legs × one line 3D) | system iterations |"
  echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
  awk '{ printf "| %d | %d | %.3g | %.3g | %.4g | %.2f | %.2f | %d |\n", $1, $8, $3, $9, $4, $5, $10, $6 }' "$data"
  echo
  range() { awk -v t="$1" -v c="$2" '$8 == t { print $c }' "$data" | sort -g | sed -n '1p;$p' | paste -sd' ' | awk '{ printf "%.1f to %.1f", $1, $2 }'; }
  echo "On one thread a system costs $(range 1 5) times its legs solved alone as planar lines, and"
  echo "$(range 1 10) times its legs solved alone in 3D ($(range 2 5) and $(range 2 10) on two threads);"
  echo "before the simplified corrections below (measured the same way, on one thread) it was 3.3"
  echo "to 3.8 times the planar lines and 2.0 to 2.2 times the 3D ones (2.5 and 1.5 at 48 legs,"
  echo "whose steps took two linearizations, not three)."
  echo "Where it goes:"
  echo "- Each leg is first solved alone at the points' and bodies' starting positions (planar, in"
  echo "  one adaptive load step, then confirmed in 3D): about a sixth of the system's time."
  echo "- A system load step starts from the tangent predictor (the last step's converged"
  echo "  linearization: the border's correction under the new load and every leg's response to its"
  echo "  fairlead's move), plus the last step's miss of that predictor scaled to this step (second"
  echo "  order: the lines' residual after it falls from about 2e-3 to 2e-5 at 12 legs)."
  echo "- Then simplified corrections: each leg's residual alone (no tangent assembled, nothing"
  echo "  factored), solved with the LU, end stiffness and responses of the last linearization, and"
  echo "  the border's correction from the same condensed stiffness. Each shrinks the residual 100 to"
  echo "  300-fold here; one that shrinks the merit less than fourfold is linearized again. Two to"
  echo "  four of them (fewer on more legs, whose fairleads move less) converge a step to the same"
  echo "  test as before (each leg's scaled residual below the tolerance, the points' and bodies'"
  echo "  below ten times it). *system iterations* counts them with the predictor."
  echo "- The converged state is then linearized once (one banded factorization of every leg and one"
  echo "  solve of its 7 right-hand sides): the record's stiffness and stability need it, and it is the"
  echo "  next step's predictor. A step thus costs one linearization and three to five residuals,"
  echo "  where it took three linearizations before; the planar line alone takes two Newton"
  echo "  iterations a step, each cheaper by about the factor between the planar and 3D columns (a"
  echo "  banded factorization grows with the unknowns times the band squared)."
  echo "- The coupling itself (the dense solve of the free coordinates, the body's kinematics) is"
  echo "  below 1 %."
  echo ""
  echo "Two OpenMP threads move and linearize the legs side by side (the threads-2 rows)."
  if awk -v l="$load" -v c="$(nproc)" 'BEGIN { exit !(l > c) }'; then
    echo "Here the load average ($load) was above the machine's $(nproc) cores: the second thread"
    echo "found no free core, and those rows measure the other jobs, not what a second thread buys."
  fi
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
     '$data.1' using 1:(\$1*\$3) with linespoints lw 2 dt 2 pt 6 title 'N × one line alone (planar), 1 thread', \\
     '$data.1' using 1:(\$1*\$9) with linespoints lw 2 dt 3 pt 4 title 'N × one line alone in 3D, 1 thread'
EOF
  rm -f "$data.1" "$data.2"
fi
echo "wrote $out (systems section) and docs/system-cost.png" >&2
