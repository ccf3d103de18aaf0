# A hang (found by fuzz_solve as a timeout): the ends are 2.1e9 apart, the rod 199 long with
# EA = 1e5 and Garrett's law. Both ends are held, so the initial shape is the elastic catenary
# (src/solver/initial.c -> src/analytic/catenary.c mf_catenary_solve); hybridsj fails from its
# three starts and the nested fallback (solve_nested: bracket_root + Brent over H, each step a
# bracket_root + Brent over Va, each evaluation two GSL cquad integrals of the Garrett
# correction) runs for many minutes inside mf_solver_alloc. mfrod has not finished after 5 min.
rod: {length: 199, EI: 0, EA: 1.0e5, weight: 50, stretch_law: garrett}
ends:
  start: {position: [2147483647, 0, 0]}
  end: {position: [15, 0, 0]}
discretization: {nodes: 21}
analysis: {steps: 2}
