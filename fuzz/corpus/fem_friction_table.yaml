# A fem line on a seabed with friction, a tabulated load, point loads and a stage; from the catenary start it does not converge (exit 2).
title: fem on a seabed
rod:
  length: 60
  EI: 50
  EA: 2.0e6
  weight: 20
  load: {s: [0, 30, 60], value: [[0, 1, 0], [0, 2, -1], [0, 0, 0]]}
ends:
  start: {position: [0, 0, -10], fixed: xyz}
  end: {position: [50, 5, 0], tangent: [1, 0, 0.2]}
point_loads: [{s: 20, force: [0, 0, -100]}, {s: 40, force: [5, 0, 0]}]
seabed: {z: -10, stiffness: 1.0e5, friction: 0.5}
discretization: {method: fem, nodes: 13, gauss: 3}
analysis: {steps: 3, tolerance: 1.0e-9, max_iterations: 20, initial: catenary}
stages: [{steps: 2, set: {seabed.z: -12, ends.end.force: [0, 0, 0]}}]
output: {samples: 31}
