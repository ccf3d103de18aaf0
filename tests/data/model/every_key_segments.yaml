# Every key of a segmented line that every_key.yaml cannot hold (rod.segments instead of the
# one-segment keys, a clump given by mass and volume): item 0 has them all but weight, which
# every_key_weight.yaml gives (tests/test_model.c).
title: Every segment key
rod:
  segments:
    - {length: 40, type: chain_studless, nominal_diameter: 0.076, grade: R3, EI: 5, EA: 6e8,
       mass: 120, diameter: 0.14, Cd_normal: 2.2, Cd_axial: 1.1, MBL: 5.5e6}
    - {length: 300, EA: 1.5e8, weight: 80, diameter: 0.15}
  stretch_law: hooke
  load: [0, 0, -1]
ends:
  start: {position: [0, 0, -150]}
  end: {position: [300, 0, 0]}
point_loads:
  - {s: 40, mass: 5000, volume: 0.6}
seabed: {z: -150}
discretization:
  refine: [{s: 40, spacing: 0.5}]
  tolerance: 1.0e-6
stages:
  - {steps: 2, set: {ends.end.position: [310, 0, 0]}}
