# Scene for config/robots/gantry_box.urdf: the wall of gantry_window.yaml
# without its window, and the same pillar. Free space: two components, one on
# each side of the wall.
frame: world
objects:
  - id: wall
    type: box
    dimensions: [0.1, 3.0, 2.4]
    position: [0.0, 0.0, 0.7]
  - id: pillar
    type: box
    dimensions: [0.25, 0.25, 2.0]
    position: [-0.55, -0.35, 0.7]
    orientation: [0, 0, 0.3827, 0.9239]   # 45 degrees about z
