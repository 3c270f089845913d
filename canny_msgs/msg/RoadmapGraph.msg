# The full roadmap graph.
RoadmapStats stats
string[] coordinate_names
RoadmapNode[] nodes
RoadmapEdge[] edges
