# Benchmark scene (bench_planners) for config/robots/planar_3r.urdf (reach
# about 1.23 m): three obstacles, free space connected.
frame: world
objects:
  - id: block
    type: box
    dimensions: [0.1400, 0.1400, 0.3000]
    position: [0.9500, 0.4000, 0.1500]
  - id: post
    type: cylinder
    dimensions: [0.3000, 0.0700]
    position: [-0.7000, -0.6000, 0.1500]
  - id: bar
    type: box
    dimensions: [0.3000, 0.0800, 0.3000]
    position: [-0.3000, 0.9500, 0.1500]
    orientation: [0, 0, 0.2474040, 0.9689124]
