# Default scene for config/robots/default_arm.urdf (3 revolute joints about z,
# link boxes at z 0.1-0.2 m, lengths 0.5 / 0.4 / 0.3 m, reach about 1.2 m,
# joint limits +-2.8 rad). Format: docs/scene_format.md.
#
# Two short walls beside the base (as in two_rooms.yaml): link1 cannot pass
# joint1 = 0, so free space splits into a joint1 > 0 and a joint1 < 0 room.
# A pillar in the east room, 0.84 m from the base at 0.3 rad: the stretched
# arm meets it; folded (joint2 or joint3 near +-2.8) it stays within about
# 0.56 m of the base and turns past it. The demo's feasible query stays in the
# east room, its infeasible one asks to cross into the west room.
#
# The silhouette roadmap of this scene builds certified (2 components) in a
# few minutes on two threads, once; the node's cache keeps it.
# six_obstacles.yaml adds three more obstacles (a 12-minute build).
frame: world
objects:
  - id: east_wall
    type: box
    dimensions: [0.12, 0.14, 0.5]
    position: [0.35, 0, 0.25]
  - id: west_wall
    type: box
    dimensions: [0.12, 0.14, 0.5]
    position: [-0.35, 0, 0.25]
  - id: pillar_east
    type: box
    dimensions: [0.2, 0.2, 0.5]
    position: [0.8, 0.25, 0.25]
    orientation: [0, 0, 0, 1]
