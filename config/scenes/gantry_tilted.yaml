# Scene for config/robots/gantry_box.urdf: one block turned 30 degrees about x
# and then 30 degrees about z, in the middle of the gantry's box. None of its
# edges is parallel or perpendicular to the cube's, so the type C constraints
# of the pair (edge against edge) carry the sines of the edges' angles unless
# they are normalized (planner voronoi, --normalize-type-c). Free space: one
# component around the block.
frame: world
objects:
  - id: block
    type: box
    dimensions: [0.6, 0.5, 0.35]
    position: [0.0, 0.0, 0.7]
    orientation: [0.25, 0.067, 0.25, 0.933]   # x, y, z, w
