title: Catenary between two supports   # optional
rod:
  length: 100.0        # unstretched length L > 0
  EI: 10.0             # bending stiffness >= 0; 0 is a perfectly flexible cable
  EA: 1.0e7            # axial stiffness > 0, or .inf for an inextensible rod
  stretch_law: hooke   # hooke (default): tension = EA (stretch - 1); garrett: the classical rod-theory law
  weight: 100.0        # submerged weight per unit unstretched length, acting along -z (default 0)
  load: [0, 0, 0]      # further distributed load per unit unstretched length (default 0), or a
                       # table, linear between rows: {s: [0, 50, 100], value: [[0,0,-1],[0,0,-2],[0,0,-1]]}
ends:
  start:               # the end at s = 0
    position: [0, 0, 0]   # where the end is held
    fixed: xyz            # the held translations: any of x, y, z, or none (default xyz with a position, else none)
    tangent: [1, 0, 0]    # if given, the end's tangent direction is clamped to it; if omitted, it rotates freely
    force: [0, 0, 0]      # force applied on the end in its free directions (default 0)
  end:                 # the end at s = L: the same keys
    position: [80, 0, 0]
point_loads:           # optional dead forces at points of the rod
  - {s: 50.0, force: [0, 0, -500]}
seabed:                # optional flat seabed
  z: -20.0             # its level
  stiffness: 1.0e6     # normal reaction per unit length per unit penetration
  friction: 0.0        # Coulomb coefficient
discretization:
  method: lrpim        # lrpim (default): the paper's method | fem: the classical element (cubic Hermite
                       # position, quadratic tension) | rpim: Hermite RPIM, Galerkin on background cells
  nodes: 21            # field nodes evenly spaced in s (default 21); or  positions: [0, 2.5, 10, ...]
  support: 2.5         # lrpim, rpim: radius of the support domain, in nodal spacings
  rbf: mq              # lrpim, rpim: mq | gaussian | tps | log
  shape: {alpha_c: 1.0, q: 1.03}   # lrpim, rpim: the RBF's shape parameters (defaults documented)
  polynomial: 4        # lrpim, rpim: degree of the polynomial terms added to the RBF
  gauss: 4             # Gauss points per background cell
analysis:
  steps: 10            # load increments: every load and end force grows in equal steps to its full value
  tolerance: 1.0e-10   # Newton stops when the residual norm, relative to the load scale, is below it
  max_iterations: 30
  initial: straight    # starting shape: straight | catenary (documented in the README)
stages:                # optional quasi-static history, after the static solution
  - steps: 20
    set: {ends.end.position: [120, 0, 10], rod.length: 150}
output:
  directory: results   # as -o
  samples: 101         # also report the solution at this many evenly spaced values of s
