# OC3-Hywind spar moorings as Jonkman (2010), Definition of the Floating System for Phase IV of
# OC3 (NREL/TP-500-47535), defines them for the FAST model: three plain catenary lines, the delta
# (crowfoot) connection replaced by the platform's yaw spring of 98,340 kN m/rad (in the platform
# file `oc3_hywind`, not here; `oc3_hywind_delta` models bridles instead).
# Numbers as read in WISDEM/RAFT designs/OC3spar.yaml (its `mooring` section, taken from that
# report): 320 m water, anchors at 853.87 m radius, fairleads at 5.2 m radius 70 m below the
# still water level, line 1 along +x, lines 2 and 3 at 120 deg; unstretched length 902.2 m,
# diameter 0.09 m, 77.7066 kg/m, EA 384.243e6 N, transverse added mass 1.0, transverse drag 1.6.
# Structural damping and the tangential drag: those of `oc3_hywind_delta` (the conversion of
# MoorDyn's OC3 example line type, BA/-zeta -0.8, CdAx 0.1; assumed). Seabed: the thesis'
# contact values of Table 6.5 (assumed here; the statics' catenary lays the line on it).
# Platform origin at the still water level on the centreline.
name: oc3_hywind
description: OC3-Hywind spar moorings (Jonkman 2010), three lines, 320 m
environment:
  g: 9.80665             # as the OC3 FAST model (ElastoDyn Gravity)
  rho_w: 1025.0
  depth: 320.0
seabed:                  # thesis Table 6.5, per unit length (assumed for OC3); no friction
  stiffness: 500000.0
  damping: 30000.0
line_types:
  main:
    mass_per_length: 77.7066
    EA: 3.84243e+08
    diameter: 0.09
    Cdn: 1.6
    Cdt: 0.3141592653589793
    Cmn: 1.0
    damping_ratio: 0.4
lines:
  - name: line1            # 0 deg from +x
    type: main
    length: 902.2
    segments: 40
    anchor: [853.87, 0.0, -320.0]
    fairlead: [5.2, 0.0, -70.0]
  - name: line2            # 120 deg from +x
    type: main
    length: 902.2
    segments: 40
    anchor: [-426.935, 739.47311, -320.0]
    fairlead: [-2.6, 4.5033, -70.0]
  - name: line3            # 240 deg from +x
    type: main
    length: 902.2
    segments: 40
    anchor: [-426.935, -739.47311, -320.0]
    fairlead: [-2.6, -4.5033, -70.0]
solver:
  mode: dynamic
  integrator: auto
  dt: 0.0
