# A stage turns the clamped start tangent from +x to -x in 2 steps: step 1 (tau = 0.5) sets it to
# [0, 0, 0], which mf_model_validate rejects. Both ends of the stage are valid and the reader
# accepts the model; mfrod solves stage 0, then exits 1 ("must not be zero") writing nothing.
rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {position: [80, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 2}
stages: [{steps: 2, set: {ends.start.tangent: [-1, 0, 0]}}]
