# UMaine Hywind spar (thesis Table 6.4/6.5); the delta connection is replaced by a yaw stiffness of 98,340 kN m/rad on the platform, not modelled here.
# Platform origin at the still water level on the centreline; 200 m depth; line 1 downwind along +x (the wind and wave direction), lines 2 and 3 upwind at 120 deg.
name: umaine_spar
description: UMaine Hywind spar
environment:
  g: 9.81
  rho_w: 1025.0        # sea water (assumed; not stated in the thesis)
  depth: 200.0
seabed:                # Table 6.5, per unit length; no friction in these models
  stiffness: 500000.0
  damping: 30000.0
line_types:
  chain:
    mass_per_length: 145.0   # in air, kg/m
    EA: 3.84243e+08
    diameter: 0.09
    Cdn: 1.6
    Cdt: 0.0
    Cmn: 1.0
    damping_ratio: 0.01
lines:
  - name: line1            # 0 deg from +x
    type: chain
    length: 468.0
    segments: 45
    anchor: [445, 0.0, -200.0]
    fairlead: [5.2, 0.0, -70.0]
  - name: line2            # 120 deg from +x
    type: chain
    length: 468.0
    segments: 45
    anchor: [-222.5, 385.381305, -200.0]
    fairlead: [-2.6, 4.503332, -70.0]
  - name: line3            # 240 deg from +x
    type: chain
    length: 468.0
    segments: 45
    anchor: [-222.5, -385.381305, -200.0]
    fairlead: [-2.6, -4.503332, -70.0]
solver:
  mode: dynamic
  integrator: auto
  dt: 0.0
