# tests/test_system_audit.c: two bodies on three legs each, two anchors shared
title: shared anchors
environment: {water_density: 1025.0, gravity: 9.80665}
points:
  a1: {position: [-500.0, 0.0, -120.0], fixed: xyz}
  b1: {position: [800.0, 20.0, -120.0], fixed: xyz}
  N: {position: [150.0, 420.0, -120.0], fixed: xyz}
  S: {position: [150.0, -350.0, -120.0], fixed: xyz}
bodies:
  A: {position: [0.0, 0.0, 0.0, 0, 0, 0], fixed: [z, roll, pitch], force: [100000.0, 20000.0, 0.0, 0.0, 0.0, 100000.0]}
  B: {position: [300.0, 0.0, 0.0, 0, 0, 0], fixed: [z, roll, pitch], force: [80000.0, -30000.0, 0.0, 0.0, 0.0, -50000.0]}
lines:
  - name: Aa1
    rod: {segments: [{length: 502.7, EA: 500000000.0, EI: 0, weight: 200.0}]}
    ends: {start: {point: a1}, end: {body: A, offset: [-15.0, 0.0, -8.0]}}
    discretization: {nodes: 41}
  - name: AN
    rod: {segments: [{length: 449.8, EA: 500000000.0, EI: 0, weight: 200.0}]}
    ends: {start: {point: N}, end: {body: A, offset: [5.045045954972343, 14.126128673922562, -8.0]}}
    discretization: {nodes: 41}
  - name: AS
    rod: {segments: [{length: 386.4, EA: 500000000.0, EI: 0, weight: 200.0}]}
    ends: {start: {point: S}, end: {body: A, offset: [5.908789478687515, -13.787175450270869, -8.0]}}
    discretization: {nodes: 41}
  - name: Bb1
    rod: {segments: [{length: 503.1, EA: 500000000.0, EI: 0, weight: 200.0}]}
    ends: {start: {point: b1}, end: {body: B, offset: [14.988014380826842, 0.5995205752330737, -8.0]}}
    discretization: {nodes: 41}
  - name: BN
    rod: {segments: [{length: 449.8, EA: 500000000.0, EI: 0, weight: 200.0}]}
    ends: {start: {point: N}, end: {body: B, offset: [-5.045045954972343, 14.126128673922562, -8.0]}}
    discretization: {nodes: 41}
  - name: BS
    rod: {segments: [{length: 386.4, EA: 500000000.0, EI: 0, weight: 200.0}]}
    ends: {start: {point: S}, end: {body: B, offset: [-5.908789478687515, -13.787175450270869, -8.0]}}
    discretization: {nodes: 41}
