# Benchmark scene (bench_planners) for planar_2r: an arc wall centred at
# radius 0.85 m (beyond link1, which ends at 0.54 m) over +-70 deg with one
# slot 0.11 m wide at 0 deg (link2 is 0.07 m wide). Configurations whose link2
# tip lies beyond the wall (radius > 0.9 m) reach the rest of the free space
# only by sliding link2 out through the slot: a narrow passage of the
# configuration space.
frame: world
objects:
  - id: walll0
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.8408, 0.1245, 0.1500]
    orientation: [0, 0, 0.0734632, 0.9972979]
  - id: walll1
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.8132, 0.2474, 0.1500]
    orientation: [0, 0, 0.1471112, 0.9891200]
  - id: walll2
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7678, 0.3648, 0.1500]
    orientation: [0, 0, 0.2199515, 0.9755108]
  - id: walll3
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7055, 0.4742, 0.1500]
    orientation: [0, 0, 0.2915840, 0.9565452]
  - id: walll4
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.6277, 0.5731, 0.1500]
    orientation: [0, 0, 0.3616154, 0.9323273]
  - id: walll5
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.5362, 0.6596, 0.1500]
    orientation: [0, 0, 0.4296613, 0.9029901]
  - id: walll6
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.4329, 0.7315, 0.1500]
    orientation: [0, 0, 0.4953479, 0.8686947]
  - id: walll7
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.3201, 0.7874, 0.1500]
    orientation: [0, 0, 0.5583146, 0.8296293]
  - id: wallr0
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.8408, -0.1245, 0.1500]
    orientation: [0, 0, -0.0734632, 0.9972979]
  - id: wallr1
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.8132, -0.2474, 0.1500]
    orientation: [0, 0, -0.1471112, 0.9891200]
  - id: wallr2
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7678, -0.3648, 0.1500]
    orientation: [0, 0, -0.2199515, 0.9755108]
  - id: wallr3
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.7055, -0.4742, 0.1500]
    orientation: [0, 0, -0.2915840, 0.9565452]
  - id: wallr4
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.6277, -0.5731, 0.1500]
    orientation: [0, 0, -0.3616154, 0.9323273]
  - id: wallr5
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.5362, -0.6596, 0.1500]
    orientation: [0, 0, -0.4296613, 0.9029901]
  - id: wallr6
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.4329, -0.7315, 0.1500]
    orientation: [0, 0, -0.4953479, 0.8686947]
  - id: wallr7
    type: box
    dimensions: [0.0500, 0.1400, 0.3000]
    position: [0.3201, -0.7874, 0.1500]
    orientation: [0, 0, -0.5583146, 0.8296293]
