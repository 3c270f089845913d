#pragma once
/// \file
/// \brief The roadmap as a graph (§4.1: vertices and the curve segments joining
/// them): nodes are configurations, edges polylines labelled with their stratum.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/roadmap/certainty.h"

namespace canny::roadmap {

/// Join: an event whose x1 is no critical value (curves meet and run on
/// through there; docs/roadmap.md, "Joins are no critical values").
enum class NodeKind { Event, Critical, Link, Query, Join };
enum class EdgeKind { Silhouette, Slice, Link };

const char* toString(NodeKind k);
const char* toString(EdgeKind k);

struct RoadmapNode {
  Eigen::VectorXd x;
  NodeKind kind = NodeKind::Event;
  Certainty certainty = Certainty::Proven;
  std::vector<LeafId> leaves;  ///< leaves vanishing at the node (matching across slices)
  std::string label;
};

struct RoadmapEdge {
  int a = -1, b = -1;
  std::vector<Eigen::VectorXd> polyline;  ///< from node a to node b
  EdgeKind kind = EdgeKind::Silhouette;
  std::string stratum;  ///< curve key ("S:3.0"); empty for link edges
  double length() const;
};

class RoadmapGraph {
public:
  int addNode(RoadmapNode n);
  int addEdge(RoadmapEdge e);
  /// Splits edge e after polyline point `segment`, inserting p as node `node`.
  void splitEdge(int e, int segment, const Eigen::VectorXd& p, int node);

  const std::vector<RoadmapNode>& nodes() const { return nodes_; }
  const std::vector<RoadmapEdge>& edges() const { return edges_; }
  std::vector<RoadmapNode>& mutableNodes() { return nodes_; }

  /// Component label of every node (labels 0..k-1) and k.
  std::vector<int> componentLabels(int* count = nullptr) const;
  /// Per node: 1 when some edge ends at it.
  std::vector<char> nodesOnEdges() const;
  /// A* from s to t over edge lengths with the Euclidean heuristic; the edge
  /// indices along the path (empty if unreachable or s == t) and reachability.
  bool shortestPath(int s, int t, std::vector<int>& edgePath) const;

  /// Text form with a trailing FNV-1a checksum line.
  std::string serialize() const;
  /// Throws canny::Error naming the line when the text is malformed or the checksum differs.
  static RoadmapGraph deserialize(std::string_view text);

private:
  std::vector<RoadmapNode> nodes_;
  std::vector<RoadmapEdge> edges_;
};

std::uint64_t fnv1a(std::string_view s);

} // namespace canny::roadmap
