# One contact found by the exact path check (thesis §2.2, figure 2.3).

# Path parameter of the contact: the trajectory point index plus the fraction
# along the segment, e.g. 3.25 = a quarter of the way from point 3 to point 4.
float64 s

# Contact type of the thesis §2.2:
#   A: a vertex of the robot touches a face of the obstacle
#   B: a face of the robot touches a vertex of the obstacle
#   C: an edge of the robot touches an edge of the obstacle
string type

# Link of the robot and the obstacle (or, for self-collision, the other link).
string link
string obstacle
bool self_collision

# Feature ids on each side, e.g. "v3", "f1", "e7".
string link_feature
string obstacle_feature
