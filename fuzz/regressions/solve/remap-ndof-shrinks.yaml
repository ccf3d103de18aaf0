# Heap buffer overflow in src/solver/solver.c advance() (found by fuzz_solve). The rod starts 3D
# (the end at y = 1: 7 unknowns a node); stage 1 moves the end to y = 0, stage 2 pays out line,
# so apply_path -> mf_solver_remap rebuilds the problem planar (5 unknowns a node) and
# realloc_state shrinks s->U. Newton fails at the first sub-step (max_iterations: 3), and the
# cut-back restores the state with memcpy(s->U, Usave, n) where n is the old, 3D count: 147
# doubles written into 105. The release mfrod dies of SIGSEGV.
rod: {length: 50, EI: 0, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 1, 0]}
discretization: {nodes: 21}
analysis: {steps: 1, max_iterations: 3}
stages:
  - {steps: 1, set: {ends.end.position: [70, 0, 10]}}
  - {steps: 2, set: {rod.length: 973}}
