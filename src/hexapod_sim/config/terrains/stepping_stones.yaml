# A field of 10 cm stones on a 0.3 m grid with jitter, reached from a start platform at stone height.
name: stepping_stones
ground: {z: 0.0}
primitives:
  - type: stepping_stones
    seed: 7
    x_range: [0.6, 3.6]
    y_range: [-0.75, 0.75]
    spacing: 0.3
    jitter: 0.02
    size: [0.2, 0.24]
    height: [0.09, 0.11]
    yaw_jitter: 0.2
    platform: [-0.8, 0.6]
