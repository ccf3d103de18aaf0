# tests/cli/solve.sh stiff: a step that cannot converge in one Newton iteration (exit 2).
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], tangent: [1, 0, 0]}
  end: {force: [0, 0, -10]}
analysis: {steps: 4, max_iterations: 1}
