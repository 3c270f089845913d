# Benchmark scene (bench_planners) for planar_3r: an arc wall centred at radius 1.05 m
# (beyond link2, which ends at 0.94 m) over +-60 deg with one slot 0.1 m wide
# at 0 deg (link3 is 0.06 m wide): configurations with the link3 tip beyond
# the wall leave only through the slot.
frame: world
objects:
  - id: walll0
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [1.0420, 0.1297, 0.1500]
    orientation: [0, 0, 0.0618652, 0.9980845]
  - id: walll1
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [1.0145, 0.2709, 0.1500]
    orientation: [0, 0, 0.1301063, 0.9915001]
  - id: walll2
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.9679, 0.4070, 0.1500]
    orientation: [0, 0, 0.1977358, 0.9802553]
  - id: walll3
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.9032, 0.5355, 0.1500]
    orientation: [0, 0, 0.2644360, 0.9644032]
  - id: walll4
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.8215, 0.6540, 0.1500]
    orientation: [0, 0, 0.3298932, 0.9440182]
  - id: walll5
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.7243, 0.7602, 0.1500]
    orientation: [0, 0, 0.3937999, 0.9191962]
  - id: walll6
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.6136, 0.8520, 0.1500]
    orientation: [0, 0, 0.4558557, 0.8900537]
  - id: walll7
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.4914, 0.9279, 0.1500]
    orientation: [0, 0, 0.5157688, 0.8567278]
  - id: wallr0
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [1.0420, -0.1297, 0.1500]
    orientation: [0, 0, -0.0618652, 0.9980845]
  - id: wallr1
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [1.0145, -0.2709, 0.1500]
    orientation: [0, 0, -0.1301063, 0.9915001]
  - id: wallr2
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.9679, -0.4070, 0.1500]
    orientation: [0, 0, -0.1977358, 0.9802553]
  - id: wallr3
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.9032, -0.5355, 0.1500]
    orientation: [0, 0, -0.2644360, 0.9644032]
  - id: wallr4
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.8215, -0.6540, 0.1500]
    orientation: [0, 0, -0.3298932, 0.9440182]
  - id: wallr5
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.7243, -0.7602, 0.1500]
    orientation: [0, 0, -0.3937999, 0.9191962]
  - id: wallr6
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.6136, -0.8520, 0.1500]
    orientation: [0, 0, -0.4558557, 0.8900537]
  - id: wallr7
    type: box
    dimensions: [0.0500, 0.1600, 0.3000]
    position: [0.4914, -0.9279, 0.1500]
    orientation: [0, 0, -0.5157688, 0.8567278]
