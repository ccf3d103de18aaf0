#!/bin/sh
# Adaptive nodes' cost (docs/benchmarks.md, "Adaptive nodes"): the CPU time of a solve with
# discretization.tolerance against one solve of the same model on the final node set (given as
# positions), the least of 9 each (REPEAT=n: of n). Usage: bench/bench_adapt.sh [build dir] [case ...] (the cases
# by their generator's name: laid, cwc, clump, cantilever, payout, friction, snag; all without).
# Not part of make test.
set -eu
build=${1:-build}
mfrod=$build/mfrod
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

laid() { # k tolerance
    cat <<YAML
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: $1}
analysis: {steps: 1}
YAML
}
cwc() {
    cat <<YAML
rod:
  segments:
    - {length: 60, EA: 7.5e8, EI: 0, weight: 1200}
    - {length: 400, EA: 1.2e8, EI: 0, weight: 40}
    - {length: 40, EA: 7.5e8, EI: 0, weight: 1200}
ends: {start: {position: [0, 0, 0]}, end: {position: [400, 0, 200]}}
analysis: {steps: 2}
YAML
}
clump() {
    cat <<YAML
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [100, 0, 20]}}
point_loads: [{s: 60, force: [0, 0, -20000]}]
analysis: {steps: 2}
YAML
}
payout() { # examples/payout.yaml's history, checked at every step
    cat <<YAML
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: 1.0e7}
analysis: {steps: 2}
stages:
  - {steps: 4, set: {rod.length: 180, ends.end.position: [140, 0, 50]}}
  - {steps: 4, set: {ends.end.position: [160, 0, 50]}}
YAML
}
friction() { # the laid line's fairlead moved sideways, its laid part sliding (mu = 0.3)
    cat <<YAML
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: 1.0e5, friction: 0.3}
analysis: {steps: 1}
stages: [{steps: 4, set: {ends.end.position: [115, 20, 50]}}]
YAML
}
snag() { # examples/snag.yaml in 4 steps
    cat <<YAML
rod: {length: 202, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [-100, 0, 0]}, end: {position: [100, 0, 0]}}
attachments: [{s: 101, position: [0, 0, 2]}]
seabed: {z: 0, stiffness: 1.0e5}
analysis: {steps: 1}
stages: [{steps: 4, set: {attachments.0.position: [0, 0, 10]}}]
YAML
}
cantilever() {
    cat <<YAML
rod: {length: 1, EI: 1, EA: .inf}
ends: {start: {position: [0, 0, 0], tangent: [1, 0, 0]}, end: {force: [0, 0, -5]}}
analysis: {steps: 5}
YAML
}

best() { # model dir: the least CPU time (user + system) of $REPEAT solves (default 9), seconds
    # (CPU time, not wall: on a machine shared with other jobs the wall time measures the load)
    python3 - "$mfrod" "$1" "$2" "${REPEAT:-9}" <<'PY'
import os, subprocess, sys
best = 1e9
for _ in range(int(sys.argv[4])):
    p = subprocess.Popen([sys.argv[1], "solve", sys.argv[2], "-o", sys.argv[3], "--quiet"],
                         stdout=subprocess.DEVNULL)
    _, status, use = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit("mfrod solve failed")
    best = min(best, use.ru_utime + use.ru_stime)
print("%.4f" % best)
PY
}

printf '| model | tolerance | passes | final nodes | estimate | adaptive (s) | one solve on the final nodes (s) | ratio |\n'
printf '|---|---|---|---|---|---|---|---|\n'
shift $(($# > 0 ? 1 : 0))
for case in "laid k=1e9:laid 1e9:1e-7" "laid k=1e5:laid 1e5:1e-7" "chain-wire-chain:cwc:1e-7" \
    "clump:clump:1e-7" "cantilever PL²/EI=5:cantilever:1e-7" "payout, every step:payout:1e-6" \
    "laid line sliding, mu 0.3:friction:1e-6" "snag h = 2 .. 10:snag:1e-4"; do
    name=${case%%:*}
    rest=${case#*:}
    gen=${rest%:*}
    tol=${rest##*:}
    if [ $# -gt 0 ]; then
        want=0
        for c in "$@"; do [ "$c" = "${gen%% *}" ] && want=1; done
        [ $want = 1 ] || continue
    fi
    $gen > "$tmp/a.yaml"
    printf 'discretization: {nodes: %s, tolerance: %s}\n' "$(case $gen in cantilever) echo 11 ;; clump) echo 21 ;; snag) echo 101 ;; *) echo 41 ;; esac)" "$tol" >> "$tmp/a.yaml"
    ta=$(best "$tmp/a.yaml" "$tmp/oa")
    $gen > "$tmp/f.yaml"
    python3 - "$tmp/oa/result.json" >> "$tmp/f.yaml" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
s = r["steps"][0]["nodes"]["s"]  # at the length as read (a stage may pay out)
print("discretization: {nodes: %d, positions: [%s]}" % (len(s), ", ".join(repr(v) for v in s)))
PY
    tf=$(best "$tmp/f.yaml" "$tmp/of")
    python3 - "$tmp/oa/result.json" "$name" "$tol" "$ta" "$tf" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))["adapt"]
e = max(v for v in a["error_estimate"].values() if v is not None)
print("| %s | %s | %d | %d | %.2g | %s | %s | %.1f |" % (sys.argv[2], sys.argv[3], a["passes"],
      a["nodes"], e, sys.argv[4], sys.argv[5], float(sys.argv[4]) / float(sys.argv[5])))
PY
done
