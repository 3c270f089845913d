# A roadmap edge: a polyline between two nodes.
uint32 from
uint32 to
# silhouette | slice | link
string kind
# Index of the stratum (active constraint set) the curve lies on.
int32 stratum
# Polyline points, `dimension` coordinates each, flattened.
float64[] points
