# Benchmark scene (bench_planners) for config/robots/ur5_like.urdf: five boxes
# around the arm (reach about 0.95 m). No split of the free space is designed:
# queries are presumed feasible.
frame: world
objects:
  - id: box_a
    type: box
    dimensions: [0.2000, 0.2000, 0.2000]
    position: [0.5000, 0.3000, 0.2000]
  - id: box_b
    type: box
    dimensions: [0.1500, 0.3000, 0.1500]
    position: [-0.3500, 0.5000, 0.4500]
  - id: box_c
    type: box
    dimensions: [0.2000, 0.1000, 0.3000]
    position: [0.2500, -0.5500, 0.6000]
  - id: box_d
    type: box
    dimensions: [0.3000, 0.3000, 0.1000]
    position: [-0.5000, -0.4000, -0.1000]
  - id: box_e
    type: box
    dimensions: [0.1000, 0.1000, 0.5000]
    position: [0.0000, 0.6000, 0.0500]
