#!/usr/bin/env bash
# The "Segmented lines" section of docs/benchmarks.md (issue 12, "Performance"): bench_segments
# on a chain-wire-chain leg and on a uniform line at 101, 401 and 1601 nodes. Replaces the section
# when it is there, else appends it (bench/run.sh, which rewrites the file, does not know it).
# Usage: bench/bench_segments.sh [BUILD_DIR] [REPEAT]   (default build/, 20 solves a point)
set -euo pipefail
source "$(dirname "$0")/bench_section.sh"
bench_setup bench_segments 20 "$@"
for n in 101 401 1601; do
  "$bin" "$n" "$repeat" | tee -a "$data" >&2
done
{
  echo "## Segmented lines"
  echo
  echo "\`bench_segments\` (issue 12): static solves of a 500 m chain-wire-chain leg (60 m of chain"
  echo "at 1200 N/m and EA 7.5e8, 400 m of wire at 40 N/m and 1.2e8, 40 m of chain; EI = 0) from"
  echo "(0, 0, 0) to (460, 0, 100), and of a uniform line of the same length between the same points"
  echo "(the mean weight, 272 N/m, EA 1.2e8), in 2 load steps, on even nodes. The two lines' solves"
  echo "alternate; each number is the fastest of $repeat (set-up, solve, one iteration's parts each timed"
  echo "on its own). Machine: $cpu, one thread, load average $load when measured."
  echo "*solve* includes the record"
  echo "of each step (fields, stability, and the error estimate: two coarser solves a step, most of"
  echo "*solve* beyond *iteration*); *iteration* is the time inside Newton over the iterations;"
  echo "*assemble* and *factor* one assembly of residual and tangent and one banded factorization at"
  echo "the solution."
  echo
  echo "| line | nodes | equations | band | Newton its | set-up ms | solve ms | ms / iteration | µs / node / iteration | assemble ms | factor ms |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  awk '{ printf "| %s | %d | %d | %d | %d | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g |\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11 }' "$data"
  echo
  awk '
    { k = ($1 == "uniform") ? "u" : "s"; it[k, $2] = $9; its[k, $2] = $5; af[k, $2] = $10 + $11; n[$2] = 1 }
    END {
      split("101 401 1601", N, " ")
      printf "Segmented over uniform, per node and Newton iteration:"
      for (i = 1; i <= 3; i++) printf "%s %.2f (%d nodes)", (i > 1 ? "," : ""), it["s", N[i]] / it["u", N[i]], N[i]
      printf "; one assembly and factorization:"
      for (i = 1; i <= 3; i++) printf "%s %.2f", (i > 1 ? "," : ""), af["s", N[i]] / af["u", N[i]]
      printf ". Newton iterations per solve:"
      for (i = 1; i <= 3; i++) printf "%s %d against %d", (i > 1 ? "," : ""), its["s", N[i]], its["u", N[i]]
      printf ".\n"
    }' "$data"
  echo
  echo "The joints' split slopes add 2 equations each and widen the band from 39 to 44: the banded"
  echo "factorization's work grows with the product of the half-bandwidths, about 1.27 times (measured"
  echo "1.1 to 1.3 on long lines), and the assembly's a little (1.0 to 1.2). On this"
  echo "machine, shared with other jobs, single runs of a few seconds scatter by 0.6 to 1.4 in these"
  echo "ratios. A solve of the segmented line costs about twice the uniform one's because it takes"
  echo "more Newton iterations: its initial shape, the elastic catenary of the mean weight, is the"
  echo "uniform line's answer but only a start for the segmented one (the piecewise catenary would"
  echo "be its answer at EI = 0)."
} >"$sec"
bench_put_section "Segmented lines"
echo "wrote $out (segmented lines section)" >&2
