# OC4 DeepCwind semisubmersible (thesis Table 6.4/6.5).
# Platform origin at the still water level on the centreline; 200 m depth; line 2 upwind along -x, lines 1 and 3 downwind at 60 deg to the wind direction (+x).
name: oc4_semisubmersible
description: OC4 DeepCwind semisubmersible
environment:
  g: 9.81
  rho_w: 1025.0        # sea water (assumed; not stated in the thesis)
  depth: 200.0
seabed:                # Table 6.5, per unit length; no friction in these models
  stiffness: 500000.0
  damping: 30000.0
line_types:
  chain:
    mass_per_length: 113.35   # in air, kg/m
    EA: 7.536e+08
    diameter: 0.0766
    Cdn: 1.6
    Cdt: 0.0
    Cmn: 1.0
    damping_ratio: 0.01
lines:
  - name: line1            # 60 deg from +x
    type: chain
    length: 835.5
    segments: 80
    anchor: [418.8, 725.382878, -200.0]
    fairlead: [20.434, 35.392726, -14.0]
  - name: line2            # 180 deg from +x
    type: chain
    length: 835.5
    segments: 80
    anchor: [-837.6, 0.0, -200.0]
    fairlead: [-40.868, 0.0, -14.0]
  - name: line3            # 300 deg from +x
    type: chain
    length: 835.5
    segments: 80
    anchor: [418.8, -725.382878, -200.0]
    fairlead: [20.434, -35.392726, -14.0]
solver:
  mode: dynamic
  integrator: auto
  dt: 0.0
