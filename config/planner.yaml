# Parameters of canny_planner_node (loaded by launch/planner.launch).
default_planner: roadmap        # roadmap | cells | voronoi | freeways (docs/node.md)
default_planning_time: 30.0     # s, when a request gives 0
velocity_scale: 1.0             # fraction of the URDF velocity limits used for timing
build_on_start: true            # build (or load) the roadmap when the node starts
roadmap_seed: 1                 # seed of the generic rotation (reproducible builds)
voronoi_normalize_type_c: false # planner voronoi: type C constraints normalized (docs/voronoi.md)
cspace_scale: 0.25              # m per rad in the configuration-space view
cspace_offset_x: 2.5            # where the canny_cspace frame sits in the world frame
cspace_offset_y: 0.0
cspace_offset_z: 0.0
points_resolution: 0.05         # m, OcTree cell for the `points` PointCloud2 input
trace_link: ""                  # link whose origin is traced in the workspace (default: last link)
