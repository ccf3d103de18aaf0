# lrpim with the log RBF and quartic test functions, end forces in free directions.
rod: {length: 20, EI: 100, EA: 1.0e6, weight: 2}
ends:
  start: {position: [0, 0, 0], fixed: xyz, tangent: [0, 0, 1]}
  end: {force: [3, 1, 0]}
discretization: {method: lrpim, nodes: 15, rbf: log, polynomial: 2, test: quartic, gauss: 6}
analysis: {steps: 3, initial: straight}
