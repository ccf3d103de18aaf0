# A three-leg spread mooring of a yawed platform (tests/test_system_model.c): leg1 of one segment,
# legs 2 and 3 segmented, leg3 with its own discretization; a buoy on leg2's way.
title: Three-leg spread mooring
environment: {water_density: 1025, gravity: 9.80665}
points:
  anchor1: {position: [800, 0, -200], fixed: xyz}
  anchor2: {position: [-400, 692.82, -200], fixed: xyz}
  anchor3: {position: [-400, -692.82, -200], fixed: xyz}
  buoy: {position: [-200, 346.41, -120], mass: 500, volume: 8.0, force: [0, 0, -100]}
bodies:
  platform:
    position: [10, -5, 0, 0.02, -0.01, 0.5]
    fixed: [z, roll, pitch]
    force: [1.0e5, 0, 0, 0, 0, 0]
    stiffness: [[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 3.0e6, 0, 0, 0],
                [0, 0, 0, 4.0e8, 0, 0], [0, 0, 0, 0, 4.0e8, 0], [0, 0, 0, 0, 0, 0]]
lines:
  - name: leg1
    rod: {length: 835.5, EA: 7.5e8, weight: 1100}
    ends:
      start: {point: anchor1}
      end: {body: platform, offset: [20, 0, -14]}
  - name: leg2
    rod:
      segments:
        - {length: 400, EA: 7.5e8, weight: 1100}
        - {length: 300, EA: 1.2e8, mass: 12, diameter: 0.12}
    ends:
      start: {point: anchor2}
      end: {point: buoy}
  - name: leg2b
    rod: {length: 420, EA: 1.2e8, weight: 80}
    ends:
      start: {point: buoy}
      end: {body: platform, offset: [-10, 17.32, -14]}
  - name: leg3
    rod:
      segments:
        - {length: 835.5, type: chain_studless, nominal_diameter: 0.076}
    ends:
      start: {point: anchor3}
      end: {body: platform, offset: [-10, -17.32, -14]}
    seabed: {z: -210}
    discretization: {nodes: 41}
seabed: {z: -200, stiffness: 4.0e5}
discretization: {nodes: 31}
analysis: {steps: 5}
