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
  echo "**The laid line's predictor** (docs/accuracy.md \"Touchdowns\"): every load step after the"
  echo "first now starts from the step's own laid start, its touchdown solved on the nodes, so every"
  echo "later step takes 2 iterations (before it: up to 9 here, 7 to 23 at 141, 181, 201, 241, 361,"
  echo "401 and 561 nodes). As first merged it cost about 0.9 ms a step at any node count, the"
  echo "window's stiffness continuation (a dense Newton per decade of k) run afresh at every step: on"
  echo "an idle machine 10 steps took 6.4 → 12.8 ms at 41 nodes, 21 → 28 ms at 121 and 65 → 51 ms at"
  echo "321. Now the window starts from the last step's profile moved with the touchdown, full Newton"
  echo "steps at the bed's own k (1 to 4 iterations at 121 nodes), the continuation only when"
  echo "that fails; its evaluations compute the heights alone and the line search's trials no"
  echo "derivatives; and a plain line's start is no longer evaluated on the whole line to be chosen."
  echo "The three builds side by side on this machine under load 5 (the fastest of 30 solves, the"
  echo "best of three rounds), before the predictor → as merged → now, 10 steps: 3.8 → 7.7 → 6.1 ms at"
  echo "41 nodes, 12.6 → 15.9 → 10.6 ms at 121, and as merged → now 26.1 → 22.1 ms at 241, 24.6 →"
  echo "24.2 ms at 321; the iterations 2 a later step as before. So from about 100 nodes up the"
  echo "predictor now costs less than the iterations it saves. Not at 41 nodes: there the last"
  echo "profile is no start (the touchdown's interval is 3.75 m, and the first full step raises the"
  echo "residual at every step), the continuation runs at every step as before, cheaper by a third,"
  echo "and the 10 steps still take about 1.6 times as long as before the predictor."
} >"$sec"
bench_put_section "Seabed line against its closed form"
echo "wrote $out (seabed line section)" >&2
