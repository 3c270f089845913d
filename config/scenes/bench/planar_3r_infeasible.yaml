# Benchmark scene (bench_planners) for planar_3r: posts at 0.3 m from the base
# at +-90 deg block link1 for every joint2/joint3 value; with the joint1 limits
# the free space splits into three components by joint1.
frame: world
objects:
  - id: post_left
    type: box
    dimensions: [0.1000, 0.1000, 0.3000]
    position: [0.0000, 0.3000, 0.1500]
  - id: post_right
    type: box
    dimensions: [0.1000, 0.1000, 0.3000]
    position: [0.0000, -0.3000, 0.1500]
  - id: block
    type: box
    dimensions: [0.1200, 0.1200, 0.3000]
    position: [0.9500, 0.3500, 0.1500]
