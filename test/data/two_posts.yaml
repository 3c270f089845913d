# Two upright posts on the x axis, 0.75 m either side of the base of
# config/robots/planar_3r_elbows.urdf: link 2 passes neither, so free space has two
# components (joint1 > 0 and joint1 < 0 up to the limits +-3.0).
frame: world
objects:
  - id: post_east
    type: box
    dimensions: [0.1, 0.1, 0.3]
    position: [0.75, 0.0, 0.15]
  - id: post_west
    type: box
    dimensions: [0.1, 0.1, 0.3]
    position: [-0.75, 0.0, 0.15]
