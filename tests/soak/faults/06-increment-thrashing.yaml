# Fault (soak test; performance, a regression of the fix of fault 05): a 70-node line with seabed
# friction takes 99,644 Newton iterations, 100 s of CPU in the release build (over the soak's
# 20 s wall limit; it is the `slow` model 216 of the CI seed 20261214).
#   mfrod solve 06-increment-thrashing.yaml -o DIR --quiet --json
#   exit 0, converged; stage 2 steps 2-8: 8,920-23,431 iterations and 450-517 cut-backs each.
#   With --set discretization.method=lrpim: 86,023 iterations, 521 cut-backs in a step, 53 s;
#   the build before fa66121 (no regrowth) solved that in 26,617 iterations, 10 cut-backs a step.
# Diagnosis (by reading): src/solver/solver.c advance(): since fa66121 two quick converged
# sub-steps (<= QUICK_NEWTON iterations) double the increment, and a failure halves it. Where the
# largest increment that converges is h, the increment cycles h, h, 2h (fails after up to
# max_iterations = 54 iterations, plus seabed_continuation()), h, h, 2h, ...: each failed attempt
# costs more than the two steps it saved, hundreds of times a step. Remember the failed size
# within the step (grow only up to half the smallest increment that failed, or back off the
# regrowth after each failure: 2, 4, 8 successes needed), or grow by less than 2.
# The model: a line anchored at the start on a frictional seabed (mu 0.86); stage 2 lowers the
# seabed by 1.1 m, pays out 10.6 m and moves the anchor 4 m down, below the seabed.
# Status: improved in a24afc5 (regrowth backs off after each failed growth): 28,993 iterations,
# 31 s; still over the soak's 20 s limit, so model 216 of the CI seed stays listed as known.
# Expect: slow (converges in some 29,000 Newton iterations, 31 s; not run by soak.sh)
rod:
  length: 36.14734055669888
  EI: 1142.867358627551
  EA: 187023937127.77316
  weight: 224.20725440216532
ends:
  start:
    position: [0.0, 0.0, 0.0]
  end:
    position: [24.988170223018674, 0.0, 11.623959079297276]
seabed:
  z: 0.0
  friction: 0.8627037934143497
discretization:
  method: "rpim"
  nodes: 70
analysis:
  steps: 8
  max_iterations: 54
stages:
  - {steps: 8, set: {ends.end.position: [25.31279507706099, 0.0, 9.084038123144957], seabed.z: 0.10057759550106306}}
  - {steps: 8, set: {seabed.z: -1.020460599701141, rod.length: 46.73614762631353, ends.start.position: [-1.277831270688617, 0.0, -4.072543980250179]}}
  - {steps: 4, set: {ends.start.position: [-0.9306123080614819, 0.0, -5.864667043499107], seabed.z: -0.5583118252773762}}
