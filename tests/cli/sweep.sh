# mfrod sweep (docs/sweeps.md): a sweep's rows equal single `mfrod solve --json` runs of the same
# cases; --jobs 1, --jobs 2 and MPI ranks give one table (apart from seconds); a sweep killed
# with kill -9 and resumed gives it too; a failing, an invalid, a timed-out and a crashed case
# each give their row and the sweep goes on; the sweep: section of a model; exit statuses.
source "$(dirname "$0")/lib.sh"
MODEL="$SRC/examples/catenary.yaml"

# compare_tables A B: the same columns and rows, every cell but `seconds` equal.
compare_tables() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
assert a[0] == b[0], (a[0], b[0])
drop = a[0].index("seconds")
strip = lambda t: [r[:drop] + r[drop + 1:] for r in t]
assert strip(a) == strip(b), [(x, y) for x, y in zip(strip(a), strip(b)) if x != y][:2]
PY
}

# Cases: converged ones, one that fails to converge, one invalid.
{
  echo 'ends.end.position,rod.weight,analysis.max_iterations,discretization.nodes'
  for x in 60 70 75 85 90; do echo "\"[$x,0,0]\",100,,"; done
  echo '"[80,0,5]",50,,21'
  echo ',,1,'
  echo ',abc,,'
  echo '"[70,0,10]",120,,31'
} >"$TMP/cases.csv"

expect_exit 2 "$MFROD" sweep "$MODEL" "$TMP/cases.csv" -o "$TMP/j1" --jobs 1 --quiet --keep-results
[ -s "$TMP/j1/sweep.csv" ] && [ -s "$TMP/j1/sweep.json" ] && ok || bad "no sweep.csv or sweep.json"
# Workers run the leak check of a sanitizer build before they end, and report a bad end.
grep -qE 'LeakSanitizer|at the end' "$TMP/err" && bad "a worker leaked or ended badly" || ok
[ -s "$TMP/j1/case_00001/result.json" ] && ok || bad "--keep-results wrote no case_00001/"
[ -e "$TMP/j1/sweep.partial.csv" ] && bad "the journal was left behind" || ok
expect_grep '^case,ends.end.position,rod.weight,analysis.max_iterations,discretization.nodes,status,failure_kind,iterations,seconds,max_tension,max_tension_s,min_bend_radius,start_reaction_x,start_reaction_y,start_reaction_z,end_reaction_x,end_reaction_y,end_reaction_z,' \
  "$TMP/j1/sweep.csv" "the contract's columns first"

# Every row against a single solve of its case: status, iterations and every design number.
if python3 - "$MFROD" "$MODEL" "$TMP" <<'PY'
import csv, json, subprocess, sys
mfrod, model, tmp = sys.argv[1:4]
rows = list(csv.DictReader(open(tmp + "/j1/sweep.csv")))
keys = ["ends.end.position", "rod.weight", "analysis.max_iterations", "discretization.nodes"]
assert [int(r["case"]) for r in rows] == list(range(1, 10)), "cases in order"
want_status = ["converged"] * 6 + ["failed", "invalid", "converged"]
assert [r["status"] for r in rows] == want_status, [r["status"] for r in rows]
assert rows[6]["failure_kind"] and rows[7]["failure_kind"] == "input"
assert "rod.weight" in rows[7]["message"], rows[7]["message"]
for r in rows:
    args = [mfrod, "solve", model, "--json", "--quiet", "-o", tmp + "/single"]
    for k in keys:
        if r[k]:
            args += ["--set", "%s=%s" % (k, r[k])]
    p = subprocess.run(args, capture_output=True, text=True)
    if r["status"] == "invalid":
        assert p.returncode == 1, p.returncode
        continue
    assert p.returncode == (0 if r["status"] == "converged" else 2), (r["case"], p.returncode)
    d = json.loads(p.stdout)
    assert int(r["iterations"]) == d["newton_iterations"], r["case"]
    if r["status"] == "failed":
        assert r["failure_kind"] == d["failure"]["kind"], (r["failure_kind"], d["failure"])
    if not d["steps"]:
        assert r["max_tension"] == "" and r["start_reaction_x"] == ""
        continue
    s, last = d["summary"], d["steps"][-1]["reactions"]
    want = {"max_tension": s["max_tension"], "max_tension_s": s["max_tension_s"],
            "min_bend_radius": s["min_bend_radius"], "min_bend_radius_s": s.get("min_bend_radius_s")}
    for i, c in enumerate("xyz"):
        want["start_reaction_" + c] = last["start"][i]
        want["end_reaction_" + c] = last["end"][i]
    for q in ("position", "tension", "reactions"):
        want["error_" + q] = s["error_estimate"][q]
    assert want["error_position"] is not None, (r["case"], "no estimate to compare")
    for k, v in want.items():
        got = None if r[k] == "" else float(r[k])
        assert got == v, (r["case"], k, got, v)   # exactly: both are %.17g of one double
PY
then ok; else bad "sweep rows differ from single solves"; fi

# A seabed and an attachment: touchdown_s and the attachment's reaction, as single solves give.
printf 'stages.0.steps,stages.0.set\n2,"{attachments.0.position: [0, 0, 6]}"\n1,\n' >"$TMP/snag.csv"
expect_exit 0 "$MFROD" sweep "$SRC/examples/snag.yaml" "$TMP/snag.csv" -o "$TMP/snag" --quiet
if python3 - "$MFROD" "$SRC/examples/snag.yaml" "$TMP" <<'PY'
import csv, json, subprocess, sys
mfrod, model, tmp = sys.argv[1:4]
rows = list(csv.DictReader(open(tmp + "/snag/sweep.csv")))
assert len(rows) == 2
for r in rows:
    args = [mfrod, "solve", model, "--json", "--quiet", "-o", tmp + "/single"]
    for k in ("stages.0.steps", "stages.0.set"):
        if r[k]:
            args += ["--set", "%s=%s" % (k, r[k])]
    d = json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)
    last = d["steps"][-1]
    assert float(r["touchdown_s"]) == last["touchdown"][0], (r["touchdown_s"], last["touchdown"])
    for i, c in enumerate("xyz"):
        got = float(r["attachment_1_reaction_" + c])
        assert got == last["reactions"]["attachments"][0][i], (c, got)
PY
then ok; else bad "touchdown and attachment columns differ from single solves"; fi

# The same table from two workers, and from MPI ranks.
expect_exit 2 "$MFROD" sweep "$MODEL" "$TMP/cases.csv" -o "$TMP/j2" --jobs 2 --quiet
compare_tables "$TMP/j1/sweep.csv" "$TMP/j2/sweep.csv" && ok || bad "--jobs 2 table differs"
if command -v mpirun >/dev/null; then
  root=()
  [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
  for n in 2 3; do
    extra=()
    [ "$n" -gt 2 ] && extra=(--oversubscribe)
    # Open MPI never frees what MPI_Init allocates: no leak check there (the sanitizer build);
    # the same code without MPI is checked above.
    expect_exit 2 env ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" \
      timeout 60 mpirun "${root[@]}" "${extra[@]}" -n "$n" \
      "$MFROD" sweep "$MODEL" "$TMP/cases.csv" -o "$TMP/mpi$n" --quiet
    compare_tables "$TMP/j1/sweep.csv" "$TMP/mpi$n/sweep.csv" && ok || bad "mpirun -n $n table differs"
  done
else
  echo "mpirun is not installed: the MPI part is skipped" >&2
fi

# Killed with kill -9 halfway, then resumed: the same table as a whole run.
{
  echo 'ends.end.position,discretization.nodes'
  for i in $(seq 1 60); do echo "\"[$((50 + i % 40)),0,$((i % 7))]\",401"; done
} >"$TMP/many.csv"
"$MFROD" sweep "$MODEL" "$TMP/many.csv" -o "$TMP/whole" --jobs 2 --quiet >/dev/null 2>&1
"$MFROD" sweep "$MODEL" "$TMP/many.csv" -o "$TMP/killed" --jobs 2 --quiet >/dev/null 2>&1 &
pid=$!
disown "$pid"   # no "Killed" notice from the shell
for _ in $(seq 1 400); do
  [ -f "$TMP/killed/sweep.partial.csv" ] && [ "$(wc -l <"$TMP/killed/sweep.partial.csv")" -gt 6 ] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null
while kill -0 "$pid" 2>/dev/null; do sleep 0.02; done
if [ -e "$TMP/killed/sweep.csv" ]; then bad "the sweep ended before it was killed"; else ok; fi
rows_before=$(($(wc -l <"$TMP/killed/sweep.partial.csv") - 1))
sleep 0.2
if command -v pgrep >/dev/null; then
  pgrep -f "$TMP/killed" >/dev/null && bad "workers outlived the killed sweep" || ok
fi
expect_exit 0 "$MFROD" sweep "$MODEL" "$TMP/many.csv" -o "$TMP/killed" --jobs 2 --quiet --resume
compare_tables "$TMP/whole/sweep.csv" "$TMP/killed/sweep.csv" && ok || bad "resumed table differs"
[ "$rows_before" -gt 0 ] && [ "$rows_before" -lt 60 ] && ok || bad "killed after $rows_before rows"
if command -v mpirun >/dev/null; then # more cases than workers hold: every one handed out once
  expect_exit 0 env ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" timeout 60 \
    mpirun "${root[@]}" -n 2 "$MFROD" sweep "$MODEL" "$TMP/many.csv" -o "$TMP/many-mpi" --quiet
  compare_tables "$TMP/whole/sweep.csv" "$TMP/many-mpi/sweep.csv" && ok || bad "mpirun -n 2 of 60 differs"
fi
# Resuming a finished sweep solves nothing and keeps the table.
expect_exit 0 "$MFROD" sweep "$MODEL" "$TMP/many.csv" -o "$TMP/killed" --quiet --resume
compare_tables "$TMP/whole/sweep.csv" "$TMP/killed/sweep.csv" && ok || bad "second resume differs"
# Another sweep's table is not resumed.
expect_exit 1 "$MFROD" sweep "$MODEL" "$TMP/cases.csv" -o "$TMP/killed" --quiet --resume
expect_grep 'cannot resume' "$TMP/err" "resume of another sweep"

# Cases over their time limit: their rows, and the rest goes on.
{
  echo 'discretization.nodes,analysis.steps'
  echo '50001,5'
  echo ','
  echo '50001,5'
  echo '21,'
} >"$TMP/slow.csv"
expect_exit 2 "$MFROD" sweep "$MODEL" "$TMP/slow.csv" -o "$TMP/slow" --jobs 1 --case-timeout 1 --quiet
if python3 - "$TMP/slow/sweep.csv" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert [x["status"] for x in r] == ["failed", "converged", "failed", "converged"], r
assert r[0]["failure_kind"] == r[2]["failure_kind"] == "timeout"
assert r[0]["iterations"] == r[0]["max_tension"] == "" and "time limit" in r[0]["message"], r[0]
assert 0.9 < float(r[0]["seconds"]) < 5, r[0]["seconds"]
PY
then ok; else bad "timed-out cases"; fi

# The sweep: section: the product of its lists and its zipped lists, the first key slowest.
cp "$MODEL" "$TMP/section.yaml"
cat >>"$TMP/section.yaml" <<'EOF'
sweep:
  product:
    rod.weight: [50, 100]
  zip:
    ends.end.position: [[70, 0, 0], [80, 0, 0], [90, 0, 0]]
    rod.EA: [1.0e7, 2.0e7, .inf]
EOF
expect_exit 0 "$MFROD" sweep "$TMP/section.yaml" -o "$TMP/section" --quiet
if python3 - "$TMP/section/sweep.csv" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert [(x["rod.weight"], x["ends.end.position"], x["rod.EA"]) for x in r] == [
    (w, "[%d, 0, 0]" % x, ea) for w in ("50", "100") for x, ea in
    ((70, "1.0e7"), (80, "2.0e7"), (90, ".inf"))], r
assert all(x["status"] == "converged" for x in r)
PY
then ok; else bad "sweep: section cases"; fi
printf 'rod:\n  bad: 1\nsweep:\n  product: {rod.weight: [1]}\n' >"$TMP/bad.yaml"
expect_exit 1 "$MFROD" sweep "$TMP/bad.yaml" -o "$TMP/bad"
expect_grep "bad.yaml:2:3: error: unknown key 'bad'" "$TMP/err" "place of a fault kept"

# The command and the model: exit 1, nothing written.
expect_exit 1 "$MFROD" sweep "$MODEL" -o "$TMP/none"
expect_exit 1 "$MFROD" sweep "$MODEL" "$TMP/cases.csv" --jobs 0 -o "$TMP/none"
expect_exit 1 "$MFROD" sweep "$MODEL" "$TMP/cases.csv" --bogus -o "$TMP/none"
expect_exit 1 "$MFROD" sweep "$MODEL" "$TMP/nonexistent.csv" -o "$TMP/none"
[ -e "$TMP/none" ] && bad "a refused sweep wrote $TMP/none" || ok
expect_exit 0 "$MFROD" sweep --help
expect_grep '--case-timeout' "$TMP/out" "sweep help"

# A worker killed under a case (as the kernel OOM killer would): a crashed row, and the rest.
if ! command -v pkill >/dev/null; then
  echo "pkill is not installed: the killed-worker part is skipped" >&2
else
  "$MFROD" sweep "$MODEL" "$TMP/slow.csv" -o "$TMP/crash" --jobs 1 --case-timeout 2 --quiet \
    >/dev/null 2>&1 &
  pid=$!
  sleep 0.5
  pkill -9 -P "$pid" 2>/dev/null   # the worker, 0.5 s into the 8 s case 1
  wait "$pid"
  rc=$?
  [ "$rc" -eq 2 ] && ok || bad "sweep with killed workers: exit $rc"
  if python3 - "$TMP/crash/sweep.csv" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert len(r) == 4 and r[0]["status"] == "failed" and r[0]["failure_kind"] == "crashed", r[0]
assert "signal 9" in r[0]["message"], r[0]["message"]
assert r[3]["status"] == "converged", r[3]
PY
  then ok; else bad "crashed worker rows"; fi
fi
# Warm starts (--continue-from-previous): an offset sweep of a line with bending stiffness and a
# seabed, each case from the one its worker solved before; the design numbers are the cold
# starts' to 1e-8, in fewer Newton iterations in all.
cat >"$TMP/warm.yaml" <<'Y'
rod: {length: 150, EA: 1.0e8, EI: 2.0e4, weight: 300}
ends: {start: {position: [0, 0, -50]}, end: {position: [120, 0, 0]}}
seabed: {z: -50, stiffness: 1.0e6}
discretization: {nodes: 61}
Y
printf 'ends.end.position\n' >"$TMP/offsets.csv"
for x in 118 119 120 121 122 123 124 125; do printf '"[%s, 0, 0]"\n' "$x" >>"$TMP/offsets.csv"; done
expect_exit 0 "$MFROD" sweep "$TMP/warm.yaml" "$TMP/offsets.csv" -o "$TMP/cold" --quiet
expect_exit 0 "$MFROD" sweep "$TMP/warm.yaml" "$TMP/offsets.csv" -o "$TMP/warm" --quiet --continue-from-previous
if python3 - "$TMP/cold/sweep.csv" "$TMP/warm/sweep.csv" <<'PY'
import csv, sys
cold = list(csv.DictReader(open(sys.argv[1])))
warm = list(csv.DictReader(open(sys.argv[2])))
assert len(cold) == len(warm) == 8
for c, w in zip(cold, warm):
    assert c["status"] == w["status"] == "converged", (c, w)
    for k in ("max_tension", "end_reaction_x", "end_reaction_z", "start_reaction_x"):
        a, b = float(c[k]), float(w[k])
        assert abs(a - b) <= 1e-8 * max(abs(a), 1.0), (k, a, b)
ic = sum(int(c["iterations"]) for c in cold)
iw = sum(int(w["iterations"]) for w in warm)
assert iw < ic, (iw, ic)
print("cold", ic, "warm", iw, "Newton iterations")
PY
then ok; else bad "warm-started sweep against cold"; fi
# A segmented line: each segment's design numbers, as the single solve's summary.segments gives.
printf 'ends.end.position\n"[870, 0, -15]"\n"[860, 0, -15]"\n' >"$TMP/legs.csv"
"$MFROD" sweep "$SRC/examples/mooring_leg.yaml" "$TMP/legs.csv" -o "$TMP/legs" --quiet
if python3 - "$MFROD" "$SRC/examples/mooring_leg.yaml" "$TMP" <<'PY'
import csv, json, subprocess, sys
mfrod, model, tmp = sys.argv[1:4]
rows = list(csv.DictReader(open(tmp + "/legs/sweep.csv")))
assert len(rows) == 2 and all(r["status"] == "converged" for r in rows), rows
for r in rows:
    p = subprocess.run([mfrod, "solve", model, "--json", "--quiet", "-o", tmp + "/leg1",
                        "--set", "ends.end.position=" + r["ends.end.position"]],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    segs = json.loads(p.stdout)["summary"]["segments"]
    assert len(segs) == 3 and "segment_4_max_tension" not in r
    for g, s in enumerate(segs, 1):
        for col, key in (("max_tension", "max_tension"), ("max_tension_s", "max_tension_s"),
                         ("utilization", "utilization"), ("min_bend_radius", "min_bend_radius"),
                         ("min_bend_radius_s", "min_bend_radius_s")):
            got = r["segment_%d_%s" % (g, col)]
            want = s.get(key)
            assert (got == "" and want is None) or float(got) == want, (g, col, got, want)
PY
then ok; else bad "a segmented sweep's segment columns differ from single solves"; fi

finish
