# Benchmark scene (bench_planners) for config/robots/puma3.urdf (shoulder at
# z 0.67 m): four boxes around the arm and a wall in the plane y = 0 (|x| from
# 0.15 to 1.3 m, z 0 to 1.3 m). Link2 cannot point straight up (joint2 limits)
# and meets the base column pointing straight down (joint2 = -90 deg), so it
# always reaches past 0.15 m from the axis and meets the wall whenever joint1
# is near 0: the free space splits by the sign of joint1 and by the side of
# joint2 = -90 deg (four components).
frame: world
objects:
  - id: wall_east
    type: box
    dimensions: [1.1500, 0.0400, 1.3000]
    position: [0.7250, 0.0000, 0.6500]
  - id: wall_west
    type: box
    dimensions: [1.1500, 0.0400, 1.3000]
    position: [-0.7250, 0.0000, 0.6500]
  - id: box_a
    type: box
    dimensions: [0.2500, 0.2500, 0.2500]
    position: [0.5500, 0.5500, 0.3500]
  - id: box_b
    type: box
    dimensions: [0.2000, 0.3000, 0.2000]
    position: [-0.5000, 0.4500, 0.7000]
  - id: box_c
    type: box
    dimensions: [0.3000, 0.2000, 0.2000]
    position: [0.4000, -0.6000, 0.8000]
  - id: box_d
    type: box
    dimensions: [0.2000, 0.2000, 0.4000]
    position: [-0.6000, -0.5000, 0.2000]
