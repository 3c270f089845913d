# Benchmark scene (bench_planners) for config/robots/se2_polygon.urdf (pentagon
# prism, radius 0.25 m, z 0.05-0.25; workspace x, y in [-2, 2]): three walls
# make an S-shaped corridor 0.9 m wide; a sealed room (interior x, y in
# [1.3, 1.9] x [-1.9, -1.3]) holds configurations no path reaches. wall_c ends
# 0.62 m above the room, wider than the pentagon turned any way, so no gap is
# near the pentagon's width and a flood fill of a grid resolves every passage
# (test/planner/test_se2_cells.cpp).
frame: world
objects:
  - id: wall_a
    type: box
    dimensions: [0.1000, 3.0000, 0.3000]
    position: [-1.0000, -0.5000, 0.1500]
  - id: wall_b
    type: box
    dimensions: [0.1000, 3.0000, 0.3000]
    position: [0.0000, 0.5000, 0.1500]
  - id: wall_c
    type: box
    dimensions: [0.1000, 1.8000, 0.3000]
    position: [1.0000, 0.3000, 0.1500]
  - id: room_s
    type: box
    dimensions: [0.7600, 0.0800, 0.3000]
    position: [1.6000, -1.9400, 0.1500]
  - id: room_n
    type: box
    dimensions: [0.7600, 0.0800, 0.3000]
    position: [1.6000, -1.2600, 0.1500]
  - id: room_w
    type: box
    dimensions: [0.0800, 0.6000, 0.3000]
    position: [1.2600, -1.6000, 0.1500]
  - id: room_e
    type: box
    dimensions: [0.0800, 0.6000, 0.3000]
    position: [1.9400, -1.6000, 0.1500]
