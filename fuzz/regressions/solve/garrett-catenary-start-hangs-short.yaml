# The same hang on a small model (found by fuzz_solve at 168c32c): a rod of length 1 (EA = 1e5,
# Garrett's law) held at two points 40 apart, so the catenary initial shape is asked for a
# stretch of 40; mf_catenary_solve's nested fallback runs for minutes (no end after 2 min).
rod: {length: 1, EI: 0, EA: 1.0e5, weight: 230, stretch_law: garrett}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [40, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 3}
