# Rough ground: randomly placed and rotated low blocks, 5 per square metre.
name: random_blocks
ground: {z: 0.0}
primitives:
  - type: random_blocks
    seed: 3
    x_range: [0.8, 4.0]
    y_range: [-1.0, 1.0]
    size: [0.1, 0.3]
    height: [0.02, 0.08]
    density: 5.0
