# Benchmark scene (bench_planners) for se2_polygon: a bug trap, a square cell
# (interior [-0.7, 0.7]^2) whose east wall has a mouth 0.44 m wide with two
# lips pointing inward; starts inside, goals anywhere. A sealed room (interior
# [-1.9, -1.3]^2) holds configurations no path reaches.
frame: world
objects:
  - id: trap_s
    type: box
    dimensions: [1.6000, 0.1000, 0.3000]
    position: [0.0000, -0.7500, 0.1500]
  - id: trap_n
    type: box
    dimensions: [1.6000, 0.1000, 0.3000]
    position: [0.0000, 0.7500, 0.1500]
  - id: trap_w
    type: box
    dimensions: [0.1000, 1.4000, 0.3000]
    position: [-0.7500, 0.0000, 0.1500]
  - id: trap_e_s
    type: box
    dimensions: [0.1000, 0.4800, 0.3000]
    position: [0.7500, -0.4600, 0.1500]
  - id: trap_e_n
    type: box
    dimensions: [0.1000, 0.4800, 0.3000]
    position: [0.7500, 0.4600, 0.1500]
  - id: lip_s
    type: box
    dimensions: [0.3500, 0.0600, 0.3000]
    position: [0.5500, -0.2500, 0.1500]
  - id: lip_n
    type: box
    dimensions: [0.3500, 0.0600, 0.3000]
    position: [0.5500, 0.2500, 0.1500]
  - id: room_s
    type: box
    dimensions: [0.7600, 0.0800, 0.3000]
    position: [-1.6000, -1.9400, 0.1500]
  - id: room_n
    type: box
    dimensions: [0.7600, 0.0800, 0.3000]
    position: [-1.6000, -1.2600, 0.1500]
  - id: room_w
    type: box
    dimensions: [0.0800, 0.6000, 0.3000]
    position: [-1.9400, -1.6000, 0.1500]
  - id: room_e
    type: box
    dimensions: [0.0800, 0.6000, 0.3000]
    position: [-1.2600, -1.6000, 0.1500]
