# The paper's course (Section 4): irregularly placed strips ~0.2 m wide and 0.12 m high across the
# walking direction (+x), the first ~0.6 m ahead of the spawn point, gaps 0.3-0.5 m, yaw jittered.
name: strips
ground: {z: 0.0}
primitives:
  - type: strips
    seed: 4
    count: 7
    start_x: 0.6
    width: [0.18, 0.22]
    height: 0.12
    gap: [0.3, 0.5]
    length: 2.0
    yaw_jitter: 0.15
