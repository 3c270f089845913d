# An OctoMap octree, laid out as octomap_msgs/Octomap (plus `origin` and
# `object_id`): the planner inserts the occupied leaves, merged into boxes, as
# one obstacle named `object_id`.

std_msgs/Header header

# Pose of the octree's frame in header.frame_id (identity when all zero).
geometry_msgs/Pose origin

# True when `data` holds the binary (occupied/free bits only) serialization of
# octomap::OcTree::writeBinaryData; false for the full serialization.
bool binary

# Class id of the tree; only "OcTree" is accepted.
string id

# Leaf size in metres.
float64 resolution

# The serialized tree.
int8[] data

# Obstacle name in the scene (default "octomap"). A new message with the same
# name replaces the previous tree.
string object_id
