#!/usr/bin/env bash
# bench_system_adapt (issue 14) on 3 and 12 legs, suspended and laid: a system's adaptive passes
# each from the pass before against each from the start, and the points' and bodies' estimate.
# One thread, the process's CPU time, the fastest of REPEAT (default 3). Prints the rows only.
# Usage: bench/bench_system_adapt.sh [BUILD_DIR] [REPEAT]
set -euo pipefail
bin="${1:-build}/bench_system_adapt"
repeat="${2:-3}"
for seabed in 0 1; do
  for n in 3 12; do
    echo "== $n legs, seabed $seabed"
    OMP_NUM_THREADS=1 "$bin" "$n" "$seabed" "$repeat"
  done
done
