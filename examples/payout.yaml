# Pay-out: a line anchored on the seabed, its fairlead 50 m up; a stage pays out 30 m of line while
# the vessel moves 20 m away, another moves it 20 m more. Each stage ends on the laid catenary of
# its length (tested: fairlead tension within 1e-4, touchdown within 1 % of the length).
title: Line paid out from a vessel while the vessel moves away
rod: {length: 150, EI: 0, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [120, 0, 50]}
seabed: {z: 0, stiffness: 1.0e7}
discretization: {nodes: 121}
analysis: {steps: 2}
stages:
  - {steps: 10, set: {rod.length: 180, ends.end.position: [140, 0, 50]}}
  - {steps: 10, set: {ends.end.position: [160, 0, 50]}}
output: {samples: 601}
