# Fault (soak test): exit 0, "converged", with reactions that do not balance the loads.
#   mfrod solve 04-converged-on-rounding-floor.yaml -o DIR --quiet --json
#   exit 0, converged true, step 1: residual 0.322 (analysis.tolerance 1e-10);
#   reactions start [-3077.7, 0, 2766.5], end [3270.1, 0, 4999.2]: their sum is
#   [192.5, 0, 7765.7] against a weight of 10000 N: 22 % short vertically, 192 N out horizontally.
#   (The same line with 41 even nodes: H = 3270, V = 5000 at each end, balanced to 1e-12.)
# A catenary (EI = 1e5, 100 N/m, L = 100, supports 80 m apart) on 41 nodes graded geometrically
# from a first spacing of 3e-7 m. Rounding keeps the scaled residual of the fourth-order operator
# at about eps EI / (h_min^3 F) ~ 0.3, far above the tolerance, and Newton accepts it.
# Diagnosis (by reading): src/solver/solver.c mf_solver_newton(), the "arithmetic floor" exit
#   (n0 <= FLOOR_STEP && n1 > 0.25 * n0)  ->  return MF_OK
# accepts stagnating corrections whatever the residual `norm` is. Bound it (e.g. accept on the
# floor only when norm is below some 1e-6, or below a multiple of the estimated rounding floor
# eps EI / (h_min^3 F)), and otherwise fail the step (exit 2) with a reason such as "the residual
# stalled at 0.32 above the tolerance: the node spacing is too fine for double precision".
# In the soak campaign, 1 model in ~1500 (seed campaign3 model 290: residual 161, 100 % of the
# load scale unbalanced); more converge on the floor with 1e-6..1e-3 of the load unbalanced.
# First spacing 1e-6: residual 0.0117, 1 % unbalanced; 1e-7: singular tangent, exit 2.
# Status: fixed in fa66121 (the floor exits need a residual below 1e-6): exit 2, "the residual
#   stalled at 0.0952, above the tolerance, with corrections at rounding level: the node spacing
#   is too fine for double precision".
# Expect: exit 2 (the residual stalled: honest failure)
rod: {length: 100, EI: 100000, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
discretization:
  positions: [0, 2.9999999999999999e-07, 7.8404804719753935e-07, 1.5650564205167104e-06, 2.8252083470169487e-06, 4.8584552776658073e-06, 8.1390859651690427e-06, 1.3432362224709917e-05, 2.1973029013736103e-05, 3.5753339283712787e-05, 5.798778020357415e-05, 9.3862905896200668e-05, 0.00015174718767780779, 0.00024514309954387121, 0.00039583679539387619, 0.00063898009273112577, 0.0010312902202820136, 0.001664280057404763, 0.0026856050392552811, 0.0043335062493179664, 0.0069923841250023166, 0.011282466269874822, 0.018204485885016712, 0.029373119476258362, 0.047393637075276232, 0.076469624919587878, 0.12338354204084936, 0.19907884193729547, 0.32121271559365161, 0.51827492572708556, 0.83623351903215171, 1.3492576396287981, 2.17701871876227, 3.512605831764553, 5.6675669448010675, 9.1445826733076032, 14.754724918169998, 23.806652911923539, 38.411879807754012, 61.977318333766412, 100]
analysis: {steps: 1}
