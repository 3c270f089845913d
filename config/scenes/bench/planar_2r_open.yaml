# Benchmark scene (bench_planners) for config/robots/planar_2r.urdf: two
# obstacles in reach, free space connected (every query feasible).
# Obstacles span z 0-0.3 (links at z 0.10-0.20).
frame: world
objects:
  - id: block
    type: box
    dimensions: [0.1400, 0.1400, 0.3000]
    position: [0.7200, 0.4500, 0.1500]
  - id: post
    type: cylinder
    dimensions: [0.3000, 0.0700]
    position: [-0.5500, -0.5000, 0.1500]
