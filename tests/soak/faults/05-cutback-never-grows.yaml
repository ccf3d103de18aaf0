# Fault (soak test; performance, not a hang): a 67-node line takes 15,637 Newton iterations
# (about 7 s of CPU in the release build, over 20 s wall on a loaded 2-core machine) for 19 steps.
#   mfrod solve 05-cutback-never-grows.yaml -o DIR --quiet
#   exit 0, converged; result.json per step (iterations, cutbacks): static steps 3-13 iterations;
#   stage 2 step 1: 4162 iterations, 10 cut-backs; stage 3 steps 1-3: 2811, 3089, 2939 (9 each).
# Diagnosis (by reading): src/solver/solver.c advance() halves the increment `inc` after a failed
# Newton solve and never enlarges it after a success, so once a step has been cut 9-10 times the
# rest of the step is walked in 1/512-1/1024 increments (500-1000 Newton solves). Growing the
# increment again after a converged sub-increment (e.g. doubling after two quick successes, up to
# the step) would bound the cost; the 1/1024 floor stays as the failure criterion.
# All 9 wall-clock timeouts (20 s) of the soak campaign are of this kind: alone, they finish in
# 3.4-11.2 s with 6,066-24,606 Newton iterations and 8-10 cut-backs in their worst step (8 with
# seabed friction, 1 without; stages moving end positions, rod.length, seabed.z or stiffness).
# (From the soak campaign: seed campaign3, model 414.)
# Status: partly fixed in fa66121 (two quick sub-steps double the increment): 11,831 iterations
#   at 65378b2 (was 15,637), but stage 3 now thrashes, 67-154 cut-backs a step: see 06.
# Expect: exit 0 (converged, some 11,600 Newton iterations)
rod:
  length: 0.2268495607056341
  EI: 0.0
  EA: 2702793.01048248
  weight: 0.5657087840062468
ends:
  start:
    position: [0.0, 0.0, 0.0]
  end:
    position: [0.105859033617415, 0.0, 0.12430779384142834]
seabed:
  z: 0.0
  stiffness: 427399.7440231969
  friction: 0.2767391613211131
discretization:
  nodes: 67
stages:
  - {steps: 2, set: {ends.end.position: [0.10688487214508892, 0.0, 0.12462912120466511]}}
  - {steps: 4, set: {seabed.stiffness: 112593.8510085981, rod.length: 0.24097074907093538, seabed.z: 0.0029218281182708215}}
  - {steps: 3, set: {ends.end.position: [0.10884687301232673, 0.0, 0.12715198416248433], ends.start.position: [0.003535643190262057, 0.0, 0.005137656689817684], seabed.z: -0.002938096102960329}}
