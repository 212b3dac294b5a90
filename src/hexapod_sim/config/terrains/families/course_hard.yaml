# Mixed course (family "course", hard end): every family chained over the 4.5 m walk, after 1 m of flat:
# blocks up to 8 cm among two strips up to 15 cm (1.0-1.9 m), a 15 deg slope up and down (2.0-3.1 m), two
# 12 cm stairs up and down (3.2-4.6 m), 16 cm stepping stones with 8-12 cm gaps (4.7-5.5 m).
name: course_hard
ground: {z: 0.0}
primitives:
  - type: strips
    seed: 1
    count: 2
    start_x: 1.0
    width: [0.16, 0.24]
    height: [0.10, 0.15]
    gap: [0.3, 0.4]
    length: 2.0
    yaw_jitter: 0.25
  - type: random_blocks
    seed: 1
    x_range: [1.0, 1.9]
    y_range: [-1.0, 1.0]
    size: [0.1, 0.25]
    height: [0.02, 0.08]
    density: 4.0
  - type: slope
    angle_deg: 15
    start_x: 2.0
    length: 0.4
    width: 2.0
    thickness: 0.1
    plateau: 0.3
    descend: true
  - type: stairs
    seed: 1
    start_x: 3.2
    rise: [0.11, 0.12]
    run: [0.25, 0.28]
    count: 2
    width: 2.0
    top_length: 0.3
    descend: true
  - type: stepping_stones
    seed: 1
    x_range: [4.7, 5.5]
    y_range: [-0.8, 0.8]
    size: [0.18, 0.24]
    gap: [0.08, 0.12]
    height: [0.14, 0.16]
