# tests/test_validation.c solve_cantilever: a clamped inextensible cantilever, an oblique tip force (3D).
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {force: [0, 1.5, -2.6]}
discretization: {nodes: 11}
analysis: {steps: 5}
