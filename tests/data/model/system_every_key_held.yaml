# The line keys of a system that system_every_key.yaml cannot hold: line 0 of one segment, held
# at both ends by position (tests/test_model.c).
lines:
  - name: held
    rod:
      length: 120.5
      EI: 2.5e3
      EA: .inf
      stretch_law: garrett
      weight: -3.25
      load:
        s: [0, 60, 120.5]
        value: [[0, 0, -1], [0.5, 0, -2], [0, 0, -1]]
    ends:
      start: {position: [0, 0, -50], fixed: xz, tangent: [3, 0, 4], force: [0, 7, 0]}
      end: {position: [100, 0, 10], fixed: none, tangent: [1, 0, 0], force: [1, 2, 3]}
    point_loads:
      - {s: 0, force: [0, 0, -500]}
    attachments:
      - {s: 50, position: [40, 0, -20], fixed: xz}
stages:
  - {steps: 2, set: {lines.0.ends.end.position: [110, 0, 20]}}
