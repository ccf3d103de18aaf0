# tests/test_validation.c solve_pinned: a post-buckled pinned column, a stage removing the imperfection.
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xz}
  end: {position: [1, 0, 0], fixed: z, force: [-14.804, 0, 0]}
point_loads: [{s: 0.5, force: [0, 0, 0.0987]}]
discretization: {nodes: 21}
analysis: {steps: 5}
stages: [{steps: 1, set: {point_loads.0.force: [0, 0, 0]}}]
