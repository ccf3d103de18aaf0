# rpim with a Gaussian RBF on graded node positions, quartic test functions irrelevant (rpim).
rod: {length: 10, EI: 5, EA: 1.0e4, weight: 1}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {position: [9, 0, -1], fixed: xz}
discretization:
  method: rpim
  positions: [0, 0.5, 1.5, 3, 5, 7, 8.5, 9.5, 10]
  rbf: gaussian
  shape: {alpha_c: 0.5}
  polynomial: 3
  support: 3
analysis: {steps: 2}
