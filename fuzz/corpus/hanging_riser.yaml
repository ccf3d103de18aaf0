# tests/test_validation.c hanging_riser: a riser hanging from a clamped top.
rod: {length: 100, EI: 1.0e4, EA: 1.0e7, weight: 500}
ends:
  start: {position: [0, 0, 0], tangent: [0, 0, -1]}
discretization: {nodes: 21}
analysis: {steps: 4}
