# Demo scene for config/robots/planar_2r.urdf (2 revolute joints about z,
# link boxes at z 0.10-0.20 m, reach 0.94 m; limits +-3.0 / +-2.9 rad), used by
# the rviz demo and the configuration-space plot (docs/rviz.md,
# docs/images/cspace_2r.png). Three obstacles spanning z 0-0.3, all within
# reach: their C-obstacles are the grey regions of the plot (thesis fig. 1.1(b)).
frame: world
objects:
  - id: pillar
    type: box
    dimensions: [0.15, 0.15, 0.3]
    position: [0.65, 0.35, 0.15]
  - id: post
    type: cylinder
    dimensions: [0.3, 0.07]          # height, radius
    position: [-0.3, 0.6, 0.15]
  - id: bar
    type: box
    dimensions: [0.3, 0.08, 0.3]
    position: [0.15, -0.72, 0.15]
    orientation: [0, 0, 0.2588190, 0.9659258]   # 30 deg about z
