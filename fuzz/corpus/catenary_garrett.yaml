# tests/test_validation.c catenary_case: an elastic catenary with Garrett's stretch law.
rod: {length: 100, EI: 0, EA: 1.0e5, weight: 100, stretch_law: garrett}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 2}
