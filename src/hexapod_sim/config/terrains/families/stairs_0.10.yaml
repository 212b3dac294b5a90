# Stairs up then down (family "stairs", difficulty = the rise, 0.10 m): four steps of 0.09-0.10 m rise
# and 0.30 m run (+-2 cm), a 1 m landing, the same four steps down; 1 m of flat first.
name: stairs_0.10
ground: {z: 0.0}
primitives:
  - type: stairs
    seed: 1
    start_x: 1.0
    rise: [0.09, 0.10]
    run: [0.28, 0.32]
    count: 4
    width: 2.0
    top_length: 1.0
    descend: true
