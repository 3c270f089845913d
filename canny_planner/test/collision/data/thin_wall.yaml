# A 2 mm wall across the x axis, for the path-check tests (free_box robot).
frame: world
objects:
  - id: thin_wall
    type: box
    dimensions: [0.002, 3.0, 3.0]
    position: [0.0, 0.0, 0.5]
    orientation: [0, 0, 0, 1]
