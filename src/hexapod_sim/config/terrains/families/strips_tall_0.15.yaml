# Tall strips (family "strips_tall", difficulty = the highest strip, 0.15 m): strips of mixed heights
# 0.06-0.15 m, 0.16-0.24 m wide, gaps 0.3-0.5 m, yaw up to 0.25 rad; 1 m of flat ground first.
name: strips_tall_0.15
ground: {z: 0.0}
primitives:
  - type: strips
    seed: 1
    count: 9
    start_x: 1.0
    width: [0.16, 0.24]
    height: [0.06, 0.15]
    gap: [0.3, 0.5]
    length: 2.0
    yaw_jitter: 0.25
