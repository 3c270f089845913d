# Scene for config/robots/default_arm.urdf with every kind of geometry: an
# exact non-convex mesh (the L-shaped block of meshes/l_block.obj, kept as one
# non-convex polyhedron), the same mesh as its convex hull, a sphere, and an
# occupancy octree (mesh_and_octree.bt, written by
# canny_planner/test/geometry/generate_scene_octree.cpp): a 0.4 m cube of
# occupied cells with a 0.1 x 0.1 x 0.5 m column beside it, merged into 3 boxes.
# All nearest points are 0.6-0.9 m from the base.
frame: world
objects:
  - id: l_block
    type: mesh
    mesh: meshes/l_block.obj          # relative to this file
    scale: [1.0, 1.0, 1.7]            # 0.3 m high in the file, 0.51 m here
    position: [-0.95, 0.3, 0.0]
  - id: l_block_hull
    type: mesh
    mesh: meshes/l_block.obj
    scale: 1.0
    convex_hull: true                 # conservative: fills the notch
    position: [-0.35, -1.05, 0.0]
  - id: ball
    type: sphere
    dimensions: [0.1]
    position: [0.5, 0.75, 0.3]
octomap:
  file: mesh_and_octree.bt
  position: [0.55, -0.9, 0.0]
  orientation: [0, 0, 0, 1]
