# tests/test_validation.c: stages move the support, then pay out line (rod.length: remap).
rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 1}
stages:
  - {steps: 3, set: {ends.end.position: [70, 0, 10]}}
  - {steps: 2, set: {rod.length: 110}}
