# UMaine TLP (thesis Table 6.4/6.5): vertical tendons.
# Platform origin at the still water level on the centreline; 200 m depth; line 2 upwind along -x, lines 1 and 3 downwind at 60 deg to the wind direction (+x).
name: umaine_tlp
description: UMaine TLP
environment:
  g: 9.81
  rho_w: 1025.0        # sea water (assumed; not stated in the thesis)
  depth: 200.0
seabed:                # Table 6.5, per unit length; no friction in these models
  stiffness: 500000.0
  damping: 30000.0
line_types:
  tendon:
    mass_per_length: 302.89   # in air, kg/m
    EA: 7.72e+09
    diameter: 0.2216
    Cdn: 1.6
    Cdt: 0.0
    Cmn: 1.0
    damping_ratio: 0.01
lines:
  - name: line1            # 60 deg from +x
    type: tendon
    length: 171.399
    segments: 40
    anchor: [15, 25.980762, -200.0]
    fairlead: [15, 25.980762, -28.5]
  - name: line2            # 180 deg from +x
    type: tendon
    length: 171.399
    segments: 40
    anchor: [-30, 0.0, -200.0]
    fairlead: [-30, 0.0, -28.5]
  - name: line3            # 300 deg from +x
    type: tendon
    length: 171.399
    segments: 40
    anchor: [15, -25.980762, -200.0]
    fairlead: [15, -25.980762, -28.5]
solver:
  mode: dynamic
  integrator: auto
  dt: 0.0
