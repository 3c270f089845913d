# An obstacle added to, changed in or removed from the planning scene.
# Semantics follow MoveIt's moveit_msgs/CollisionObject:
#   ADD    replaces any object with the same id by this geometry
#   REMOVE removes the object with this id; an empty id removes every object
#   APPEND adds this geometry to the object with this id (creates it if absent)
#   MOVE   moves the object to `pose`, ignoring any geometry in the message

# Frame of `pose`; any frame tf2 can transform into the planner's world frame.
std_msgs/Header header

# Unique name of the object in the scene; reported in contacts and errors.
string id

# Pose of the object's frame in header.frame_id. Primitive and mesh poses are
# relative to this frame. An all-zero quaternion is read as identity.
geometry_msgs/Pose pose

# Solid primitives (BOX, CYLINDER, SPHERE; CONE is rejected) and their poses
# in the object's frame. primitives and primitive_poses have equal lengths.
shape_msgs/SolidPrimitive[] primitives
geometry_msgs/Pose[] primitive_poses

# Triangle meshes and their poses in the object's frame. Kept exact: split into
# connected components; non-convex components use the disjunctive predicate.
shape_msgs/Mesh[] meshes
geometry_msgs/Pose[] mesh_poses

byte ADD=0
byte REMOVE=1
byte APPEND=2
byte MOVE=3
byte operation
