# A floating platform on a three-leg spread of studless chain in 200 m of water, pushed along +x
# by a steady 500 kN (wind and current on the hull). Each leg is 850 m of chain (150 kg/m in air,
# 1279 N/m submerged, EA 7.5e8 N) from an anchor on the seabed 800 m from the centre to a
# fairlead 20 m from it and 10 m below the body origin; at rest about 487 m of each lies on the
# seabed (pretension 565 kN). The platform's heave, roll and pitch are held (its hydrostatics
# would hold them); surge, sway and yaw are solved for. The closed-form reference
# (src/analytic/mooring.c) gives a surge of 31.580 m, towards anchor1: leg 1 slackens to a
# fairlead tension of 362.5 kN, legs 2 and 3 tighten to 827.9 kN. docs/validation-systems.md has
# the whole table, with the 6x6 stiffness.
title: Three-leg spread mooring of a platform, 200 m of water
points:
  anchor1: {position: [800, 0, -200], fixed: xyz}
  anchor2: {position: [-400, 692.820323027551, -200], fixed: xyz}
  anchor3: {position: [-400, -692.820323027551, -200], fixed: xyz}
bodies:
  platform:
    position: [0, 0, 0, 0, 0, 0]     # x, y, z, roll, pitch, yaw: the start; z, roll, pitch held
    fixed: [z, roll, pitch]
    force: [5.0e5, 0, 0, 0, 0, 0]    # N, N m: along +x, towards anchor1
lines:
  - name: leg1
    rod:
      segments:
        - {length: 850, EA: 7.5e8, EI: 0, weight: 1279.0}   # m, N, N m^2, N/m submerged
    ends:
      start: {point: anchor1}
      end: {body: platform, offset: [20, 0, -10]}
    seabed: {z: -200, stiffness: 1.0e7, friction: 0}        # sinks w/k = 0.13 mm
    discretization: {nodes: 201}
  - name: leg2
    rod:
      segments:
        - {length: 850, EA: 7.5e8, EI: 0, weight: 1279.0}
    ends:
      start: {point: anchor2}
      end: {body: platform, offset: [-10, 17.3205080756888, -10]}
    seabed: {z: -200, stiffness: 1.0e7, friction: 0}
    discretization: {nodes: 201}
  - name: leg3
    rod:
      segments:
        - {length: 850, EA: 7.5e8, EI: 0, weight: 1279.0}
    ends:
      start: {point: anchor3}
      end: {body: platform, offset: [-10, -17.3205080756888, -10]}
    seabed: {z: -200, stiffness: 1.0e7, friction: 0}
    discretization: {nodes: 201}
