# tests/test_system_audit.c: a bridle (two ropes from a ship to a yoke, a wire from the yoke to an anchor),
# moved by (1e5, -2e5, 0) m and written in mm and kN
title: bridle_far_mm
environment: {water_density: 1.0249999999999998e-12, gravity: 9806.65}
analysis: {steps: 1}
points:
  anc: {position: [100700000.0, -199970000.0, -150000.0], fixed: xyz}
  yoke: {position: [100080000.0, -200000000.0, -20000.0], mass: 0.00019999999999999998, volume: 50000000.0}
bodies:
  ship: {position: [100000000.0, -200000000.0, 0.0, 0, 0, 0], fixed: [z, roll, pitch], force: [-200.0, 30.0, 0.0, 0.0, 0.0, 0.0]}
lines:
  - name: main
    rod: {segments: [{length: 645000.0, EA: 600000.0, EI: 0, weight: 0.0003}]}
    ends: {start: {point: anc}, end: {point: yoke}}
    discretization: {nodes: 41}
  - name: brp
    rod: {segments: [{length: 55000.0, EA: 50000.0, EI: 0, weight: 2.9999999999999997e-05}]}
    ends: {start: {point: yoke}, end: {body: ship, offset: [30000.0, 8000.0, -5000.0]}}
    discretization: {nodes: 41}
  - name: brs
    rod: {segments: [{length: 55000.0, EA: 50000.0, EI: 0, weight: 2.9999999999999997e-05}]}
    ends: {start: {point: yoke}, end: {body: ship, offset: [30000.0, -8000.0, -5000.0]}}
    discretization: {nodes: 41}
