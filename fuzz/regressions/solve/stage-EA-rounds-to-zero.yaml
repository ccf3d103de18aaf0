# The same rounding with rod.EA: 1.0e7 + 1 * (1e-300 - 1.0e7) = 0 at the end of the stage.
rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 1}
stages: [{steps: 1, set: {rod.EA: 1e-300}}]
