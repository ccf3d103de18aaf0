# Fault (soak test; robustness, not a breach of the contract: mfrod fails honestly): the simplest
# hanging line, a chain held at its top and free at its foot with a clump weight, never converges.
#   mfrod solve 03-hanging-chain-free-end.yaml -o DIR --quiet
#   exit 2: stage 0 step 1 did not converge (singular_tangent): singular tangent (pivot ratio 0)
#           at node 0 (s = 0), slope x: the rod is not held against a rigid motion there, or is at
#           a bifurcation; the increment was cut 10 times, down to 0.000977 of a step
# The same with `analysis.initial: straight`, with `method: fem`, with a sideways foot force
# [100, 0, -1000], or with weight 0 (then slope z). With `EI: 1e-6` it converges; with `EI: 10`
# it fails again (pivot ratio 1.1e-15 at the free end).
# Diagnosis (by reading): src/solver/initial.c straight() starts a line "hanging from its one held
# end" along -z with stretch nu = 1, so lambda = mf_lambda_of_stretch(law, EA, 1) = 0 at every
# node. With EI = 0 the tangent's only transverse stiffness is lambda r'.v' (a string's geometric
# stiffness), so at lambda = 0 the slope unknowns have exactly zero pivots and the first Newton
# iteration fails at every cut-back. A start carrying the tension of the loads below each point
# (lambda(s) = lf1 * (w (L - s) + |F_end|) along the hanging line) would remove the zero pivots.
# Seen in the soak campaign as most of the `riser` models' exit 2 (singular tangent).
# Status: fixed in e2cf80d (straight() sets lambda from the dead loads beyond each point): exit 0.
# Expect: exit 0 (converged)
rod: {length: 100, EI: 0, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {force: [0, 0, -1000]}
