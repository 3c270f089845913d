# Six obstacles around config/robots/default_arm.urdf (3 revolute joints about z,
# link boxes at z 0.1-0.2 m, lengths 0.5 / 0.4 / 0.3 m, reach about 1.2 m,
# joint limits +-2.8 rad). Format: docs/scene_format.md.
#
# Four obstacles, all spanning z 0-0.5, centres 0.84-1.0 m from the base and
# nearest points 0.72-0.92 m away. The arm folded (joint2 or joint3 near
# +-2.8) stays within about 0.56 m of the base, so it can turn past every
# obstacle; a stretched arm has to fold to get around the pillars. The two
# walls at the end split the free space into two rooms (joint1 > 0 and
# joint1 < 0).
frame: world
objects:
  - id: pillar_east
    type: box
    dimensions: [0.2, 0.2, 0.5]
    position: [0.8, 0.25, 0.25]
    orientation: [0, 0, 0, 1]
  - id: crate_north
    type: box
    dimensions: [0.3, 0.2, 0.5]
    position: [-0.2, 0.85, 0.25]
  - id: wall_southwest
    type: box
    dimensions: [0.1, 0.5, 0.5]
    position: [-0.7, -0.55, 0.25]
    orientation: [0, 0, 0.258819, 0.965926]   # 30 deg about z
  - id: post_south
    type: cylinder
    dimensions: [0.5, 0.08]                   # height, radius
    position: [0.3, -0.95, 0.25]
  # Two short walls beside the base (as in two_rooms.yaml): link1 cannot pass
  # joint1 = 0, so free space splits into a joint1 > 0 and a joint1 < 0 room.
  # The demo's infeasible query asks to cross from one room to the other.
  - id: east_wall
    type: box
    dimensions: [0.12, 0.14, 0.5]
    position: [0.35, 0, 0.25]
  - id: west_wall
    type: box
    dimensions: [0.12, 0.14, 0.5]
    position: [-0.35, 0, 0.25]
