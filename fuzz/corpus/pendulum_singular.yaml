# tests/cli/solve.sh pendulum: a rod held at one pin, loaded across: a singular tangent (exit 2).
rod: {length: 10, EI: 100, EA: 1.0e6}
ends:
  start: {position: [0, 0, 0]}
  end: {force: [0, 0, -10]}
