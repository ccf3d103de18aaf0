#!/usr/bin/env bash
# The "Seabed line against its closed form" section of docs/benchmarks.md (issue 14,
# "Performance"): bench_seabed on the issue's laid line at 41, 121, 241, 481 and 641 even nodes, with
# the default 10 load steps and with one. Replaces the section when it is there, else appends it
# (bench/run.sh, which rewrites the file, keeps it as it was and then calls this).
# Usage: bench/bench_seabed.sh [BUILD_DIR] [REPEAT]   (default build/, the fastest of 10)
set -euo pipefail
source "$(dirname "$0")/bench_section.sh"
bench_setup bench_seabed 10 "$@"
for steps in 10 1; do
  for n in 41 121 241 481 641; do
    "$bin" "$n" "$steps" "$repeat" | tee -a "$data" >&2
  done
done
{
  echo "## Seabed line against its closed form"
  echo
  echo "\`bench_seabed\` (issue 14, \"Performance\"): the laid line of issue 14 (L = 150 m, w = 100 N/m,"
  echo "EA = 1e7 N, EI = 0, anchor on the seabed at the origin, fairlead at (120, 0, 50), seabed"
  echo "k = 1e9 N/m/m) on even nodes, solved from the model to the converged last load step: set-up"
  echo "(basis table, initial shape) and every step, without what the record computes when read"
  echo "(fields, stability, error estimates). Against it, mfrod's own closed form in C: the laid"
  echo "catenary (\`mf_catenary_laid_solve\` to a fairlead w/k higher, the resting part w/k below the"
  echo "bed) and its shape sampled at the same nodes. The fastest of $repeat solves, and of five"
  echo "batches of closed forms; machine: $cpu, one thread, load average $load when measured (other"
  echo "jobs shared it). *Newton its* are all the iterations of the solve, the seabed stiffness"
  echo "continuation's included (docs/accuracy.md \"Touchdowns\"), then in brackets the first step's"
  echo "and the most any later step took; *in Newton* is the time inside them; *tension* and"
  echo "*positions* the fairlead tension's relative difference and the nodes' largest distance from"
  echo "the closed form."
  echo
  echo "| load steps | nodes | Newton its (first step; later at most) | set-up ms | solve ms | in Newton ms | closed form µs | solve / closed form | tension | positions m |"
  echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  awk '{ later = $2 > 1 ? sprintf("; %d", $13) : ""
         printf "| %d | %d | %d (%d%s) | %.3g | %.3g | %.3g | %.3g | %.0f | %.2g | %.2g |\n", $2, $1, $4, $5, later, $6, $7, $8, $9, $10, $11, $12 }' "$data"
  echo
  echo "The closed form costs microseconds (a scalar root for the horizontal tension, then one"
  echo "catenary evaluation a node); a solve costs hundreds to thousands of times that: it assembles"
  echo "and factors the banded tangent of every unknown (positions, slopes, tensions) at every Newton"
  echo "iteration, and its line search evaluates more residuals. Before the seabed continuation's"
  echo "stages were solved loosely (docs/accuracy.md \"Touchdowns\"), the same line with 10 steps"
  echo "took 71, 50, 53 and 28 Newton iterations at 41, 121, 241 and 641 nodes against 42, 41, 38"
  echo "and 28 now; in CPU time (user time over 20 solves, the two builds run side by side on this"
  echo "loaded machine, less the closed form's share) 16.5, 34.5, 87.5 and 96 ms against 9.0, 35, 70"
  echo "and 95.5 ms. The time falls with the iterations at 41 and 241 nodes, not at 121: the count"
  echo "does not weigh an iteration's line search, which evaluates up to 12 residuals (all 12 where"
  echo "it fails, as the first attempt at the model's stiffness and some stages do). Since the laid"
  echo "start carries the touchdown solved on its nodes (docs/accuracy.md \"Touchdowns\"), the first"
  echo "step takes 2 iterations at every node count and the continuation no longer runs here: before"
  echo "it, the first step took 21, 19, 11, 21 and 5 iterations with 10 load steps and 22, 19, 7, 4"
  echo "and 5 with one, at 41, 121, 241, 481 and 641 nodes. In CPU time (user seconds of"
  echo "\`bench_seabed N STEPS 20\`: 20 solves and the closed form's batches, about 0.1 s; the two builds"
  echo "run side by side on this loaded machine), before → after: 10 steps 0.22 → 0.17, 0.55 → 0.45,"
  echo "1.13 → 0.66, 2.35 → 1.18, 2.48 → 2.41; one step 0.18 → 0.08, 0.24 → 0.08, 0.23 → 0.11,"
  echo "0.25 → 0.15, 0.61 → 0.38. The set-up includes that profile, a dense Newton of at most 36"
  echo "unknowns a stage. The closed form is the cheaper answer by two to three orders of magnitude"
  echo "wherever it applies (a uniform line, EI = 0, a flat frictionless bed, no other load)."
  echo
  echo "**The laid line's predictor** (docs/accuracy.md \"Touchdowns\"): a load step after the first"
  echo "starts from the step's own laid start, its touchdown solved on the nodes, so a later step"
  echo "takes 2 iterations (before it: up to 9 here, 7 to 23 at 141, 181, 201, 241, 361, 401 and 561"
  echo "nodes). As first merged it cost about 0.9 ms a step at any node count, the window's stiffness"
  echo "continuation (a dense Newton per decade of k) run afresh at every step. Then the window"
  echo "started from the last step's profile moved with the touchdown, full Newton steps at the bed's"
  echo "own k (1 to 4 iterations at 121 nodes), the continuation only when that fails. Not at 41"
  echo "nodes: there the last profile is no start (the touchdown's interval is 3.75 m, and the first"
  echo "full step raises the residual at every step), the continuation (about 16 dense iterations)"
  echo "ran at every step, and the 10 steps took about 1.6 times as long as before the predictor."
  echo "Now a plain line whose touchdown stays in its interval, moved less than 0.5 % of it (here"
  echo "8.5 mm a static step: 0.23 % of the interval on 41 nodes, 0.45 % on 81, 0.68 % on 121),"
  echo "starts from the converged state, whose discrete contact pattern is the step's: 3 iterations a"
  echo "later step on 41 and 81 nodes, and no profile. In instructions a solve of 10 steps"
  echo "(valgrind callgrind on \`bench_seabed N 10 1\` and \`N 10 3\`, the difference over two: a"
  echo "count the machine's load does not change), before the predictor → with the warm window"
  echo "alone → now: 50.4M → 94.5M → 51.3M at 41 nodes, 93.8M → 122.7M → 98.2M at 81, 165.4M →"
  echo "144.9M → 147.2M at 121; before the predictor → now 388M → 295M at 241 and 823M → 739M at"
  echo "641. At 41 nodes the rest of the difference is not the predictor's: the step's balance"
  echo "check (newton.c), added since, costs 2.7M of a solve there. The wall times of the table"
  echo "were measured under the load average it states: on this shared machine they vary twofold"
  echo "from run to run, the instruction counts by about 1 %."
} >"$sec"
bench_put_section "Seabed line against its closed form"
echo "wrote $out (seabed line section)" >&2
