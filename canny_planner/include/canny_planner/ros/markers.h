#pragma once
/// \file
/// \brief rviz markers of the roadmap, the C-obstacle boundary and planned
/// paths: in the configuration-space frame (the first three joint values,
/// scaled; exact for 2-3 DOF) and as workspace traces of a link's origin.
/// Every array starts with DELETEALL; namespaces and colours are the
/// contract with canny_rviz (docs/rviz.md).

#include <string>
#include <vector>

#include <visualization_msgs/MarkerArray.h>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/geometry/scene.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/roadmap/roadmap_graph.h"

namespace canny::ros_glue {

struct MarkerSettings {
  std::string cspaceFrame = "canny_cspace";
  std::string worldFrame = "world";
  double cspaceScale = 0.25;      ///< metres per radian (or metre) in the C-space view
  std::string traceLink;          ///< link whose origin is traced (default: last link)
  int obstacleSamples = 28;       ///< grid points per axis for the C-obstacle boundary (3 values)
  int obstacleSamples2d = 120;    ///< grid points per axis for the C-obstacle region (2 values)
};

visualization_msgs::MarkerArray roadmapMarkers(const constraints::Constraints& problem,
                                               const roadmap::RoadmapGraph& graph,
                                               const MarkerSettings& settings);
visualization_msgs::MarkerArray workspaceMarkers(const constraints::Constraints& problem,
                                                 const roadmap::RoadmapGraph& graph,
                                                 const MarkerSettings& settings);
/// The certified cell decomposition: centres of free cells (ns `free_cells`,
/// POINTS, rgb 0.0 0.8 0.8), undecided cells (ns `undecided_cells`, POINTS,
/// rgb 1.0 0.85 0.0), plus the joint-limit box and C-obstacle boundary.
visualization_msgs::MarkerArray cellMarkers(const constraints::Constraints& problem,
                                            const planner::CellDecomposition& cells,
                                            const MarkerSettings& settings);
/// The simplified Voronoi diagram in the configuration-space frame: its
/// concave part (ties between obstacles) green, convex part (spikes from
/// vertices of one C-obstacle) blue, chords through unresolved boxes grey.
/// `handle` holds the diagram and the chart it was built in.
visualization_msgs::MarkerArray voronoiMarkers(const constraints::Constraints& problem,
                                               const planner::RoadmapHandle& handle, const MarkerSettings& settings);
/// The scene's obstacles in the scene frame: one translucent TRIANGLE_LIST
/// per obstacle (ns `obstacles`, id = its index) and its id as a label
/// (ns `obstacle_labels`). Exactly the convex pieces the planner checks.
visualization_msgs::MarkerArray sceneMarkers(const geometry::Scene& scene);
/// Path as joint-value waypoints (group order).
visualization_msgs::MarkerArray pathMarkers(const constraints::Constraints& problem,
                                            const std::vector<std::vector<double>>& waypoints,
                                            const MarkerSettings& settings);

} // namespace canny::ros_glue
