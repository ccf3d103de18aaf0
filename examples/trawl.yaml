# Trawl gear hooking a subsea power cable (DNV-RP-F111's hooking case): a 0.1 m power cable lies
# on a flat seabed in 50 m of water; the gear's warp catches it at mid-span, lifts it 5 m off the
# seabed and drags it 20 m sideways, against Coulomb friction (mu = 0.6). The 500 m modelled are
# held laterally and vertically at their far ends, where the cable continues on the seabed, and
# pulled there along the route by the residual lay tension, 5 kN, so that the cable slides
# toward the hook as the gear takes it up. Gear travel: 0.5 m per step (the static step has the
# hook 0.5 m up, step 1; steps 2-10 lift it to 5 m, steps 11-50 drag it 20 m): snag load, maximum tension,
# minimum bend radius and touchdowns against it in `mfrod plot`'s history (docs/trawl-history.png).
# The nodes are graded toward the hook by discretization.refine (5 cm there, each interval at most
# 1.2 times its neighbour, up to the base spacing of 2.5 m), where the bend radius is smallest: at
# 1027 nodes (2 cm at the hook, 0.5 m elsewhere) the snag load moves by 1e-4, the maximum tension
# by 5e-4, the minimum bend radius by 0.6 % and the touchdowns by 0.18 m. README: the results.
title: Power cable hooked by trawl gear, lifted and dragged sideways
rod:
  length: 500.0      # m
  EI: 1.0e4          # N m^2
  EA: 5.0e8          # N
  weight: 200.0      # N/m, submerged
ends:
  start: {position: [-250, 0, -50], fixed: yz, force: [-5000, 0, 0]}   # lay tension 5 kN
  end: {position: [250, 0, -50], fixed: yz, force: [5000, 0, 0]}
attachments:
  - {s: 250, position: [0, 0, -49.5]}   # the hooking point, where the warp holds the cable
seabed:
  z: -50.0
  stiffness: 1.0e7   # N/m per m of penetration: the laid cable sinks w/k = 20 micrometres
  friction: 0.6      # lateral and axial Coulomb coefficient (cable on sand)
discretization:
  nodes: 201                           # the base spacing, 2.5 m
  refine: [{s: 250, spacing: 0.05}]    # 5 cm at the hook
analysis: {steps: 1}
stages:
  - {steps: 9, set: {attachments.0.position: [0, 0, -45]}}    # lift to 5 m above the seabed
  - {steps: 40, set: {attachments.0.position: [0, 20, -45]}}  # drag 20 m sideways
output: {samples: 2001}
