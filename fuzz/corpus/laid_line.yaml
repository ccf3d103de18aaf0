# tests/test_validation.c: a line laid on a frictionless penalty seabed.
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends: {start: {position: [0, 0, 0]}, end: {position: [120, 0, 50]}}
seabed: {z: 0, stiffness: 1.0e7}
discretization: {nodes: 41}
analysis: {steps: 2}
output: {samples: 61}
