# Snap-through: a pinned column (L = EI = 1, inextensible) under 1.5 times its Euler load, buckled
# to +z by a small mid-span load in the static steps, then pushed back at mid-span. The push
# reaches a limit point at Q* = -8.2182 (tests/test_arclength.c: against the shooting reference
# to 7e-7 on 41 nodes); under the default analysis.control: auto, arc length takes over there and
# follows the path over the fold and through its unstable part, back along a falling then rising
# stage parameter, to the stable branch buckled to -z (docs/stability.md, "Arc length and
# snap-through"; its history figure is docs/snap_through.png). With --set
# discretization.tolerance=1e-6 the nodes adapt (123 in 3 passes) and the path is the even nodes'
# (docs/accuracy.md "Adaptive nodes": the limit load to 1e-8, no unstable step before it).
title: Buckled column pushed through at mid-span
rod: {length: 1, EI: 1, EA: .inf}
ends:
  start: {position: [0, 0, 0], fixed: xz}
  end: {position: [1, 0, 0], fixed: z, force: [-14.804406601634037, 0, 0]}
point_loads: [{s: 0.5, force: [0, 0, 0.1]}]
discretization: {nodes: 41}
stages:
  - {steps: 10, set: {point_loads.0.force: [0, 0, -12.3273137]}}
