# tests/test_system_audit.c: a clump weight between a chain partly laid on a stiff seabed and a
# rope up to a fixed fairlead
points:
  anc: {position: [-400, 0, -100], fixed: xyz}
  fl: {position: [0, 0, -10], fixed: xyz}
  ck: {position: [-200, 5, -80], mass: 3000, volume: 0.4}
lines:
  - name: chain
    rod: {segments: [{length: 210, EA: 6.0e8, EI: 0, weight: 1200}]}
    ends: {start: {point: anc}, end: {point: ck}}
    seabed: {z: -100, stiffness: 1.0e9, friction: 0}
    discretization: {nodes: 61}
  - name: rope
    rod: {segments: [{length: 209, EA: 8.0e7, EI: 0, weight: 40}]}
    ends: {start: {point: ck}, end: {point: fl}}
    discretization: {nodes: 61}
