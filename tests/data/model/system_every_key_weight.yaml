# The keys of a system that neither system_every_key.yaml nor system_every_key_held.yaml can
# hold: a segment's weight, line 0 from a body to a point, a line's own tolerance
# (tests/test_model.c).
points:
  "0": {position: [-300, 0, -150], fixed: xyz}
bodies:
  "0": {position: [0, 0, 0, 0, 0, 0], fixed: [x, y, z, roll, pitch, yaw]}
lines:
  - name: up
    rod:
      segments:
        - {length: 40, EA: 6e8, weight: 1100}
        - {length: 300, EA: 1.5e8, weight: 80}
    ends:
      start: {body: "0", offset: [-20, 0, -10]}
      end: {point: "0"}
    discretization:
      refine: [{s: 40, spacing: 0.5}]
      tolerance: 1.0e-6
stages:
  - {steps: 2, set: {points.0.position: [-310, 0, -150]}}
