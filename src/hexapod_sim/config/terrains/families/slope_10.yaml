# Slope up and down (family "slope", difficulty = the angle, 10 deg): a 10 deg ramp over 1.2 m, a
# 0.8 m plateau, the same ramp down; 1 m of flat first.
name: slope_10
ground: {z: 0.0}
primitives:
  - type: slope
    angle_deg: 10
    start_x: 1.0
    length: 1.2
    width: 2.0
    thickness: 0.1
    plateau: 0.8
    descend: true
