# One box beside config/robots/planar_2r.urdf (reach 0.94 m): the arm hits it
# when pointing along +x (joint1 = 0, joint2 = 0), and is free pointing along +y.
frame: world
objects:
  - id: block
    type: box
    dimensions: [0.2, 0.3, 0.3]
    position: [0.6, 0.0, 0.15]
