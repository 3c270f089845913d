# Scene for config/robots/planar_slider.urdf (a translating triangle, x, y in
# [-2, 2]): five convex polygonal prisms (z 0-0.3) in the plane, the kind of
# scene of the thesis' figures 5.1 and 5.2.
frame: world
objects:
  - id: crate
    type: box
    dimensions: [0.6, 0.4, 0.3]
    position: [-0.9, 0.8, 0.15]
    orientation: [0, 0, 0.1736, 0.9848]     # 20 degrees about z
  - id: beam
    type: box
    dimensions: [1.2, 0.2, 0.3]
    position: [0.7, 0.95, 0.15]
    orientation: [0, 0, -0.2588, 0.9659]    # -30 degrees
  - id: block
    type: box
    dimensions: [0.5, 0.5, 0.3]
    position: [-0.7, -0.8, 0.15]
    orientation: [0, 0, 0.3827, 0.9239]     # 45 degrees
  - id: slab
    type: box
    dimensions: [0.3, 0.9, 0.3]
    position: [0.9, -0.6, 0.15]
    orientation: [0, 0, 0.1305, 0.9914]     # 15 degrees
  - id: post
    type: box
    dimensions: [0.3, 0.3, 0.3]
    position: [0.1, 0.0, 0.15]
