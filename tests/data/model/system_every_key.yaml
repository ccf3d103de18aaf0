# Every key of a system that the one-line every_key files cannot hold: a point and a body named
# "0" (the first item of points.* and bodies.*), line 0 segmented (all segment keys but weight)
# from the point to the body; system_every_key_held.yaml and system_every_key_weight.yaml give
# the rest (tests/test_model.c).
title: Every system key
points:
  "0": {position: [-300, 0, -150], fixed: xy, mass: 100, volume: 2, force: [0, 0, 10]}
bodies:
  "0":
    position: [0, 0, 0, 0, 0, 0.3]
    fixed: [z, roll, pitch]
    force: [1.0e5, 0, 0, 0, 0, 2.0e3]
    stiffness: [[1, 0, 0, 0, 0, 0], [0, 2, 0, 0, 0, 0], [0, 0, 3, 0, 0, 0],
                [0, 0, 0, 4, 0, 0], [0, 0, 0, 0, 5, 0], [0, 0, 0, 0, 0, 6]]
lines:
  - name: leg
    rod:
      segments:
        - {length: 40, type: chain_studless, nominal_diameter: 0.076, grade: R3, EI: 5, EA: 6e8,
           mass: 120, diameter: 0.14, Cd_normal: 2.2, Cd_axial: 1.1, MBL: 5.5e6}
        - {length: 300, EA: 1.5e8, weight: 80, diameter: 0.15}
      stretch_law: hooke
    ends:
      start: {point: "0"}
      end: {body: "0", offset: [-20, 0, -10]}
    point_loads:
      - {s: 40, mass: 5000, volume: 0.6}
    seabed: {z: -150, stiffness: 2.0e5, friction: 0.3}
    discretization:
      method: rpim
      positions: [0, 10, 40, 100, 200, 340]
      support: 3.5
      rbf: tps
      shape: {alpha_c: 2}
      polynomial: 2
      gauss: 8
      test: quartic
stages:
  - {steps: 2, set: {bodies.0.position: [5, 0, 0, 0, 0, 0.35]}}
