# Scene for config/robots/gantry_box.urdf (a 0.2 m cube, x, y in [-1, 1],
# z in [0.2, 1.2]): a wall across x = 0 with a square window, 0.45 m wide,
# centred at y = 0.3, z = 0.75 (the cube passes with 0.125 m to spare on each
# side), and a pillar on the near side. Free space: one component, joined
# through the window.
frame: world
objects:
  - id: wall_low
    type: box
    dimensions: [0.1, 3.0, 0.9]
    position: [0.0, 0.0, 0.075]      # z up to 0.525
  - id: wall_high
    type: box
    dimensions: [0.1, 3.0, 0.9]
    position: [0.0, 0.0, 1.425]      # z from 0.975
  - id: wall_left
    type: box
    dimensions: [0.1, 1.425, 0.45]
    position: [0.0, -0.7875, 0.75]   # y up to 0.075
  - id: wall_right
    type: box
    dimensions: [0.1, 0.975, 0.45]
    position: [0.0, 1.0125, 0.75]    # y from 0.525
  - id: pillar
    type: box
    dimensions: [0.25, 0.25, 2.0]
    position: [-0.55, -0.35, 0.7]
    orientation: [0, 0, 0.3827, 0.9239]   # 45 degrees about z
