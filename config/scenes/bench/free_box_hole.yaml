# Benchmark scene (bench_planners) for config/robots/free_box.urdf (box
# 0.3 x 0.2 x 0.1 m, floating; workspace [-1.5, 1.5]^2 x [0, 1.5]): a wall in
# the plane x = 0 with a square hole 0.32 m wide centred at (y 0, z 0.75), and
# a sealed cage (interior [0.7, 1.2]^2 x [0.3, 0.8]) no path enters.
frame: world
objects:
  - id: wall_south
    type: box
    dimensions: [0.0600, 1.5400, 1.9000]
    position: [0.0000, -0.9300, 0.7500]
  - id: wall_north
    type: box
    dimensions: [0.0600, 1.5400, 1.9000]
    position: [0.0000, 0.9300, 0.7500]
  - id: wall_below
    type: box
    dimensions: [0.0600, 0.3200, 0.7900]
    position: [0.0000, 0.0000, 0.1950]
  - id: wall_above
    type: box
    dimensions: [0.0600, 0.3200, 0.7900]
    position: [0.0000, 0.0000, 1.3050]
  - id: cage_floor
    type: box
    dimensions: [0.5800, 0.5800, 0.0400]
    position: [0.9500, 0.9500, 0.2800]
  - id: cage_roof
    type: box
    dimensions: [0.5800, 0.5800, 0.0400]
    position: [0.9500, 0.9500, 0.8200]
  - id: cage_w
    type: box
    dimensions: [0.0400, 0.5000, 0.5000]
    position: [0.6800, 0.9500, 0.5500]
  - id: cage_e
    type: box
    dimensions: [0.0400, 0.5000, 0.5000]
    position: [1.2200, 0.9500, 0.5500]
  - id: cage_s
    type: box
    dimensions: [0.5800, 0.0400, 0.5000]
    position: [0.9500, 0.6800, 0.5500]
  - id: cage_n
    type: box
    dimensions: [0.5800, 0.0400, 0.5000]
    position: [0.9500, 1.2200, 0.5500]
