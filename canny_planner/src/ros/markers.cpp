#include "canny_planner/ros/markers.h"

#include <algorithm>
#include <cmath>

namespace canny::ros_glue {

namespace {

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

Marker base(const std::string& frame, const std::string& ns, int type, double r, double g, double b,
            double a = 1.0) {
  Marker m;
  m.header.frame_id = frame;
  m.header.stamp = ros::Time(0);
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 0.01;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = a;
  m.frame_locked = true;
  return m;
}

Marker deleteAll() {
  Marker m;
  m.action = Marker::DELETEALL;
  m.header.frame_id = "";
  return m;
}

geometry_msgs::Point cspacePoint(const std::vector<double>& q, double scale) {
  geometry_msgs::Point p;
  p.x = q.size() > 0 ? scale * q[0] : 0.0;
  p.y = q.size() > 1 ? scale * q[1] : 0.0;
  p.z = q.size() > 2 ? scale * q[2] : 0.0;
  return p;
}

std::vector<double> jointsOf(const constraints::Constraints& c, const Eigen::VectorXd& x) {
  return c.space().toJointValues(std::vector<double>(x.data(), x.data() + x.size()));
}

std::string traceLink(const constraints::Constraints& c, const MarkerSettings& s) {
  if (!s.traceLink.empty()) return s.traceLink;
  return c.space().robot().linkNames().back();
}

geometry_msgs::Point linkOrigin(const constraints::Constraints& c, const std::string& link,
                                const Eigen::VectorXd& x) {
  const auto& robot = c.space().robot();
  const auto poses = c.space().bodyPoses(std::vector<double>(x.data(), x.data() + x.size()));
  const int body = robot.bodyOfLink(link);
  const Eigen::Vector3d o = (poses[body] * robot.linkInBody(link)).translation();
  geometry_msgs::Point p;
  p.x = o.x();
  p.y = o.y();
  p.z = o.z();
  return p;
}

// Slice roadmaps of more segments than this are drawn translucent (addEdges).
constexpr double kOpaqueSegments = 20000.0;
constexpr double kMinAlpha = 0.08;
constexpr double kDenseWidth = 0.25;  ///< their line width, as a fraction of the others'

struct EdgeStyle {
  const char* ns;
  double r, g, b;
};

EdgeStyle styleOf(roadmap::EdgeKind k, bool trace) {
  switch (k) {
    case roadmap::EdgeKind::Silhouette: return {trace ? "silhouette_trace" : "silhouette", 0.10, 0.45, 1.00};
    case roadmap::EdgeKind::Slice: return {trace ? "slice_trace" : "slice", 0.15, 0.80, 0.25};
    case roadmap::EdgeKind::Link: return {trace ? "link_trace" : "link", 1.00, 0.60, 0.00};
  }
  return {"other", 1, 1, 1};
}

template <class PointFn>
void addEdges(MarkerArray& out, const roadmap::RoadmapGraph& g, const std::string& frame, bool trace,
              double width, PointFn point) {
  Marker lines[3];
  const roadmap::EdgeKind kinds[3] = {roadmap::EdgeKind::Silhouette, roadmap::EdgeKind::Slice,
                                      roadmap::EdgeKind::Link};
  for (int i = 0; i < 3; ++i) {
    EdgeStyle st = styleOf(kinds[i], trace);
    lines[i] = base(frame, st.ns, Marker::LINE_LIST, st.r, st.g, st.b);
    lines[i].scale.x = width;
  }
  for (const auto& e : g.edges()) {
    Marker& m = lines[static_cast<int>(e.kind)];
    for (size_t k = 0; k + 1 < e.polyline.size(); ++k) {
      m.points.push_back(point(e.polyline[k]));
      m.points.push_back(point(e.polyline[k + 1]));
    }
  }
  // Thousands of slices fill the view: their roadmaps (and links) are drawn
  // thin and fade with their number of segments, so that the silhouette
  // curves, the critical points and a planned path stay visible through them.
  // A few slices (the planar arms) keep full colour.
  for (int i : {1, 2}) {
    const double segments = lines[i].points.size() / 2.0;
    if (segments <= kOpaqueSegments) continue;
    lines[i].color.a = std::max(kMinAlpha, kOpaqueSegments / segments);
    lines[i].scale.x = width * kDenseWidth;
  }
  for (auto& m : lines)
    if (!m.points.empty()) out.markers.push_back(m);
}

} // namespace

MarkerArray roadmapMarkers(const constraints::Constraints& c, const roadmap::RoadmapGraph& g,
                           const MarkerSettings& s) {
  MarkerArray out;
  out.markers.push_back(deleteAll());
  const double k = s.cspaceScale;
  addEdges(out, g, s.cspaceFrame, false, 0.012, [&](const Eigen::VectorXd& x) {
    return cspacePoint(jointsOf(c, x), k);
  });
  Marker crit = base(s.cspaceFrame, "critical", Marker::SPHERE_LIST, 1.0, 0.1, 0.1);
  crit.scale.x = crit.scale.y = crit.scale.z = 0.035;
  for (const auto& n : g.nodes())
    if (n.kind == roadmap::NodeKind::Critical || n.kind == roadmap::NodeKind::Event)
      crit.points.push_back(cspacePoint(jointsOf(c, n.x), k));
  if (!crit.points.empty()) out.markers.push_back(crit);

  // Joint-limit box and the sampled C-obstacle boundary (2-3 DOF views).
  const auto& space = c.space();
  const int nv = std::min(3, space.numJointValues());
  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  for (const auto& gj : space.groupJoints()) {
    const auto& jm = space.robot().joints()[gj.joint];
    if (gj.numValues == 1 && gj.firstValue < 3) {
      lo[gj.firstValue] = jm.hasLimits ? jm.lower : -M_PI;
      hi[gj.firstValue] = jm.hasLimits ? jm.upper : M_PI;
    }
  }
  Marker box = base(s.cspaceFrame, "bounds", Marker::LINE_LIST, 1.0, 1.0, 1.0);
  box.scale.x = 0.005;
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d) {
      if (a & (1 << d)) continue;
      std::vector<double> p(3), q(3);
      for (int i = 0; i < 3; ++i) p[i] = (a & (1 << i)) ? hi[i] : lo[i];
      q = p;
      q[d] = hi[d];
      box.points.push_back(cspacePoint(p, k));
      box.points.push_back(cspacePoint(q, k));
    }
  out.markers.push_back(box);

  if (space.numJointValues() <= 3 && space.numJointValues() == space.dimension()) {
    // Three values: the boundary of the sampled C-obstacle (a shell of
    // points). Two values: the whole C-obstacle region, one square point per
    // grid cell on a finer grid, as in the thesis' figure 1.1(b).
    const bool planar = nv < 3;
    const int n = planar ? std::max(4, s.obstacleSamples2d) : std::max(4, s.obstacleSamples);
    Marker pts = base(s.cspaceFrame, "cobstacle", Marker::POINTS, 0.55, 0.55, 0.55, planar ? 0.8 : 0.35);
    pts.scale.x = pts.scale.y = planar ? k * (hi[0] - lo[0]) / n : 0.012;
    const int n3 = nv >= 3 ? n : 1, n2 = nv >= 2 ? n : 1;
    std::vector<char> freeCell(static_cast<size_t>(n) * n2 * n3);
    constraints::EvaluationWorkspace ws;
    auto at = [&](int i, int j, int l) {
      std::vector<double> q(space.numJointValues());
      const int idx[3] = {i, j, l};
      for (int d = 0; d < nv; ++d) q[d] = lo[d] + (hi[d] - lo[d]) * (idx[d] + 0.5) / n;
      return q;
    };
    for (int l = 0; l < n3; ++l)
      for (int j = 0; j < n2; ++j)
        for (int i = 0; i < n; ++i) {
          const auto coords = space.toCoordinates(at(i, j, l));
          freeCell[(static_cast<size_t>(l) * n2 + j) * n + i] = c.isFree(coords.data(), ws);
        }
    auto cell = [&](int i, int j, int l) { return freeCell[(static_cast<size_t>(l) * n2 + j) * n + i]; };
    for (int l = 0; l < n3; ++l)
      for (int j = 0; j < n2; ++j)
        for (int i = 0; i < n; ++i) {
          if (cell(i, j, l)) continue;
          bool boundary = planar;
          const int di[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
          for (const auto& d : di) {
            const int a = i + d[0], b = j + d[1], e = l + d[2];
            if (a < 0 || b < 0 || e < 0 || a >= n || b >= n2 || e >= n3) continue;
            boundary = boundary || cell(a, b, e);
          }
          if (boundary) pts.points.push_back(cspacePoint(at(i, j, l), k));
        }
    if (!pts.points.empty()) out.markers.push_back(pts);
  }
  return out;
}

MarkerArray cellMarkers(const constraints::Constraints& c, const planner::CellDecomposition& cells,
                        const MarkerSettings& s) {
  // Reuse the box and C-obstacle layers of the roadmap view.
  MarkerArray out = roadmapMarkers(c, roadmap::RoadmapGraph(), s);
  Marker freeCells = base(s.cspaceFrame, "free_cells", Marker::POINTS, 0.0, 0.8, 0.8);
  freeCells.scale.x = freeCells.scale.y = 0.01;
  Marker undecided = base(s.cspaceFrame, "undecided_cells", Marker::POINTS, 1.0, 0.85, 0.0);
  undecided.scale.x = undecided.scale.y = 0.008;
  const size_t cap = 60000;
  cells.forEachCell([&](const std::vector<double>& lo, const std::vector<double>& hi, int kind) {
    if (kind == 1) return;
    Marker& m = kind == 0 ? freeCells : undecided;
    if (m.points.size() >= cap) return;
    std::vector<double> mid(lo.size());
    for (size_t i = 0; i < lo.size(); ++i) mid[i] = 0.5 * (lo[i] + hi[i]);
    m.points.push_back(cspacePoint(c.space().toJointValues(cells.toProblem(mid)), s.cspaceScale));
  });
  if (!freeCells.points.empty()) out.markers.push_back(freeCells);
  if (!undecided.points.empty()) out.markers.push_back(undecided);
  return out;
}

MarkerArray voronoiMarkers(const constraints::Constraints& c, const planner::RoadmapHandle& h,
                           const MarkerSettings& s) {
  const voronoi::VoronoiDiagram& d = *h.voronoi;
  MarkerArray out = roadmapMarkers(c, roadmap::RoadmapGraph(), s);
  Marker concave = base(s.cspaceFrame, "voronoi_concave", Marker::LINE_LIST, 0.1, 0.6, 0.1);
  Marker convex = base(s.cspaceFrame, "voronoi_convex", Marker::LINE_LIST, 0.1, 0.3, 0.9);
  Marker junction = base(s.cspaceFrame, "voronoi_junctions", Marker::LINE_LIST, 0.5, 0.5, 0.5);
  for (Marker* m : {&concave, &convex, &junction}) m->scale.x = 0.006;
  // Chords are straight in the diagram's coordinates (a chart of the
  // space's): drawn through 8 pieces each, as canny_plan plot draws them.
  for (const auto& e : d.edges()) {
    Marker& m = e.c1.group < 0 ? junction : (e.convex ? convex : concave);
    const std::vector<std::vector<double>> q = h.chordPoints(e, 8);
    for (size_t k = 0; k + 1 < q.size(); ++k) {
      m.points.push_back(cspacePoint(c.space().toJointValues(q[k]), s.cspaceScale));
      m.points.push_back(cspacePoint(c.space().toJointValues(q[k + 1]), s.cspaceScale));
    }
  }
  for (Marker* m : {&concave, &convex, &junction})
    if (!m->points.empty()) out.markers.push_back(*m);
  return out;
}

MarkerArray workspaceMarkers(const constraints::Constraints& c, const roadmap::RoadmapGraph& g,
                             const MarkerSettings& s) {
  MarkerArray out;
  out.markers.push_back(deleteAll());
  const std::string link = traceLink(c, s);
  if (c.space().robot().bodyOfLink(link) < 0) return out;
  addEdges(out, g, s.worldFrame, true, 0.006, [&](const Eigen::VectorXd& x) { return linkOrigin(c, link, x); });
  return out;
}

MarkerArray sceneMarkers(const geometry::Scene& scene) {
  MarkerArray out;
  out.markers.push_back(deleteAll());
  int id = 0;
  for (const auto& ob : scene.obstacles) {
    Marker tri = base(scene.frame, "obstacles", Marker::TRIANGLE_LIST, 0.62, 0.45, 0.32, 0.85);
    tri.scale.x = tri.scale.y = tri.scale.z = 1.0;
    tri.id = id;
    Eigen::Vector3d top(0.0, 0.0, -1e300), centre = Eigen::Vector3d::Zero();
    int count = 0;
    auto point = [](const Eigen::Vector3d& v) {
      geometry_msgs::Point p;
      p.x = v.x();
      p.y = v.y();
      p.z = v.z();
      return p;
    };
    for (const auto& piece : ob.pieces) {
      for (const auto& f : piece.faces)
        for (size_t k = 1; k + 1 < f.vertices.size(); ++k) {
          tri.points.push_back(point(piece.vertices[f.vertices[0]]));
          tri.points.push_back(point(piece.vertices[f.vertices[k]]));
          tri.points.push_back(point(piece.vertices[f.vertices[k + 1]]));
        }
      for (const auto& v : piece.vertices) {
        centre += v;
        top.z() = std::max(top.z(), v.z());
        ++count;
      }
    }
    if (tri.points.empty()) continue;
    out.markers.push_back(tri);
    Marker label = base(scene.frame, "obstacle_labels", Marker::TEXT_VIEW_FACING, 1.0, 1.0, 1.0, 0.9);
    label.id = id;
    label.scale.z = 0.06;
    label.text = ob.id;
    centre /= count;
    label.pose.position = point(Eigen::Vector3d(centre.x(), centre.y(), top.z() + 0.06));
    out.markers.push_back(label);
    ++id;
  }
  return out;
}

MarkerArray pathMarkers(const constraints::Constraints& c, const std::vector<std::vector<double>>& w,
                        const MarkerSettings& s) {
  MarkerArray out;
  out.markers.push_back(deleteAll());
  if (w.size() < 2) return out;
  Marker path = base(s.cspaceFrame, "path", Marker::LINE_STRIP, 1.0, 0.0, 1.0);
  path.scale.x = 0.03;
  Marker trace = base(s.worldFrame, "path_trace", Marker::LINE_STRIP, 1.0, 0.0, 1.0);
  trace.scale.x = 0.015;
  const std::string link = traceLink(c, s);
  const bool traceOk = c.space().robot().bodyOfLink(link) >= 0;
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const int steps = 10;
    for (int k = 0; k < steps || (i + 2 == w.size() && k == steps); ++k) {
      const double t = static_cast<double>(k) / steps;
      std::vector<double> q(w[i].size());
      for (size_t j = 0; j < q.size(); ++j) q[j] = w[i][j] + t * (w[i + 1][j] - w[i][j]);
      path.points.push_back(cspacePoint(q, s.cspaceScale));
      if (traceOk) {
        const auto coords = c.space().toCoordinates(q);
        trace.points.push_back(
            linkOrigin(c, link, Eigen::Map<const Eigen::VectorXd>(coords.data(), coords.size())));
      }
    }
  }
  out.markers.push_back(path);
  if (traceOk) out.markers.push_back(trace);
  return out;
}

} // namespace canny::ros_glue
