# tests/test_system_audit.c: bridle.yaml at half the ship's force on 9 nodes a line, 10 load steps: no equilibrium near its start (refused, saying what to do)
title: bridle
environment: {water_density: 1025.0, gravity: 9.80665}
points:
  anc: {position: [700.0, 30.0, -150.0], fixed: xyz}
  yoke: {position: [80.0, 0.0, -20.0], mass: 200.0, volume: 0.05}
bodies:
  ship: {position: [0.0, 0.0, 0.0, 0, 0, 0], fixed: [z, roll, pitch], force: [-100000.0, 15000.0, 0.0, 0.0, 0.0, 0.0]}
lines:
  - name: main
    rod: {segments: [{length: 645.0, EA: 600000000.0, EI: 0, weight: 300.0}]}
    ends: {start: {point: anc}, end: {point: yoke}}
    discretization: {nodes: 9}
  - name: brp
    rod: {segments: [{length: 55.0, EA: 50000000.0, EI: 0, weight: 30.0}]}
    ends: {start: {point: yoke}, end: {body: ship, offset: [30.0, 8.0, -5.0]}}
    discretization: {nodes: 9}
  - name: brs
    rod: {segments: [{length: 55.0, EA: 50000000.0, EI: 0, weight: 30.0}]}
    ends: {start: {point: yoke}, end: {body: ship, offset: [30.0, -8.0, -5.0]}}
    discretization: {nodes: 9}
