# Five 6 cm steps up (0.35 m run), a 1 m landing, and five steps down.
name: stairs
ground: {z: 0.0}
primitives:
  - type: stairs
    start_x: 0.8
    rise: 0.06
    run: 0.35
    count: 5
    width: 2.0
    top_length: 1.0
    descend: true
