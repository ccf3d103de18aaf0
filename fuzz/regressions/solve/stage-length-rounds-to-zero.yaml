# A stage hauls the rod in to a length of 1e-300 (valid: > 0). The last step computes
# 100 + 1 * (1e-300 - 100) = 0 in src/solver/solver.c apply_path, which the rules reject: mfrod
# solves stage 0, then exits 1 ("rod.length must be > 0 (got 0)") writing nothing.
rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 2}
stages: [{steps: 3, set: {rod.length: 1e-300}}]
