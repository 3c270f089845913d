# Scene for config/robots/default_arm.urdf whose free configuration space has
# (at least) two connected components: two walls right beside the base, on
# the +x and -x sides, reach from z = 0 to 0.5 m, through the arm's layer
# (z 0.1-0.2). link1 spans x in [-0.04, 0.54] along its own axis (width
# 0.08), so at joint1 = 0 it overlaps east_wall (x 0.29-0.41, |y| <= 0.07)
# whatever joint2 and joint3 do; near joint1 = +-pi it would overlap
# west_wall, and the joint limits (+-2.8) exclude that side anyway. joint1 is
# trapped in (0, pi) or (-pi, 0): a start with joint1 > 0 and a goal with
# joint1 < 0 have no path. Both rooms are non-empty: joint1 = +-pi/2 with the
# arm stretched (joint2 = joint3 = 0) touches neither wall.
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
