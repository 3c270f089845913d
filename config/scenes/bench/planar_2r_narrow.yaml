# Benchmark scene (bench_planners) for planar_2r: an arc wall centred at radius 0.76 m
# (beyond link1, which ends at 0.54 m) over +-70 deg with one slot 0.11 m wide
# at 0 deg (link2 is 0.07 m wide). Configurations whose link2 tip lies beyond
# the wall reach the rest of the free space only through the slot: a narrow
# passage of the configuration space.
frame: world
objects:
  - id: walll0
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7497, 0.1244, 0.1500]
    orientation: [0, 0, 0.0821442, 0.9966205]
  - id: walll1
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7189, 0.2465, 0.1500]
    orientation: [0, 0, 0.1643821, 0.9863967]
  - id: walll2
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.6684, 0.3617, 0.1500]
    orientation: [0, 0, 0.2454912, 0.9693988]
  - id: walll3
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.5995, 0.4671, 0.1500]
    orientation: [0, 0, 0.3249142, 0.9457435]
  - id: walll4
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.5142, 0.5596, 0.1500]
    orientation: [0, 0, 0.4021060, 0.9155931]
  - id: walll5
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.4148, 0.6368, 0.1500]
    orientation: [0, 0, 0.4765362, 0.8791549]
  - id: walll6
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.3040, 0.6965, 0.1500]
    orientation: [0, 0, 0.5476937, 0.8366789]
  - id: wallr0
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7497, -0.1244, 0.1500]
    orientation: [0, 0, -0.0821442, 0.9966205]
  - id: wallr1
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7189, -0.2465, 0.1500]
    orientation: [0, 0, -0.1643821, 0.9863967]
  - id: wallr2
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.6684, -0.3617, 0.1500]
    orientation: [0, 0, -0.2454912, 0.9693988]
  - id: wallr3
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.5995, -0.4671, 0.1500]
    orientation: [0, 0, -0.3249142, 0.9457435]
  - id: wallr4
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.5142, -0.5596, 0.1500]
    orientation: [0, 0, -0.4021060, 0.9155931]
  - id: wallr5
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.4148, -0.6368, 0.1500]
    orientation: [0, 0, -0.4765362, 0.8791549]
  - id: wallr6
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.3040, -0.6965, 0.1500]
    orientation: [0, 0, -0.5476937, 0.8366789]
