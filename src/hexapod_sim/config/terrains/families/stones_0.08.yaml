# Stepping stones over pits (family "stones", difficulty = the widest gap, 0.08 m): square-ish stones
# 0.18-0.24 m in columns, gaps 0.04-0.08 m between neighbours, tops 0.12-0.16 m above the pit floor; a start
# platform (the first 1 m is flat) and an exit platform at the stones' mean height.
name: stones_0.08
ground: {z: 0.0}
primitives:
  - type: stepping_stones
    seed: 1
    x_range: [1.0, 5.0]
    y_range: [-0.8, 0.8]
    size: [0.18, 0.24]
    gap: [0.04, 0.08]
    height: [0.12, 0.16]
    platform: [-1.0, 1.0]
    exit_platform: [5.0, 6.5]
