# Benchmark scene (bench_planners) for planar_2r: two posts at 0.3 m from the
# base at +-90 deg block link1 there for every joint2 value; with the joint1
# limits of +-3.0 rad the free space splits into three components by joint1
# (below -90 deg, between, above +90 deg). One more box for clutter.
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
    position: [0.7500, 0.3000, 0.1500]
