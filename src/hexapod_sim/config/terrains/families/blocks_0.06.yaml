# Random blocks (family "blocks", difficulty = the tallest block, 0.06 m): randomly placed and yawed
# blocks 0.1-0.3 m, 0.02-0.06 m high, 5 per m^2, from x = 1 m (flat before).
name: blocks_0.06
ground: {z: 0.0}
primitives:
  - type: random_blocks
    seed: 1
    x_range: [1.1, 5.5]
    y_range: [-1.0, 1.0]
    size: [0.1, 0.3]
    height: [0.02, 0.06]
    density: 5.0
