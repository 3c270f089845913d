// canny_plan plot: a picture of a 2-DOF configuration space like the thesis'
// figure 1.1(b): C-obstacle cells (configurations in collision, decided by the
// constraints layer at each cell centre), optionally the roadmap (silhouette
// curves blue, slice roadmaps green, linking curves orange, critical points
// red) or, with --planner voronoi, the simplified Voronoi diagram (convex part
// blue, concave part green, chords through unresolved boxes grey), and a
// planned path (magenta, start a filled black disc, goal a black
// ring), written as an RGB PNG (zlib). x = first joint, y = second joint, each
// over its limits (continuous joints over [-pi, pi]); tick marks every radian
// or 0.1 m, grey lines at 0. --euclidean FILE.png (a translating robot) also
// draws the Euclidean Voronoi diagram of the same C-obstacles (boost::polygon),
// as the thesis' figure 5.2 beside 5.1. Prints one JSON object describing the
// picture.
#include <zlib.h>

#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/planner/roadmap_service.h"
#include "cli.h"

namespace canny::cli {

std::shared_ptr<const constraints::Constraints> loadRobotAndScene(const Args& args, bool needScene);
std::string roadmapStatsJson(const planner::RoadmapHandle& h);
planner::RoadmapServiceOptions serviceOptionsFromArgs(const Args& args, const std::string& defaultPlanner);

namespace {

using Rgb = std::array<std::uint8_t, 3>;

namespace colour {
constexpr Rgb kFree{255, 255, 255};
constexpr Rgb kBlocked{140, 140, 140};   // cobstacle grey (0.55)
constexpr Rgb kFrame{0, 0, 0};
constexpr Rgb kZero{200, 200, 200};
constexpr Rgb kSilhouette{26, 115, 255};  // rgb 0.10 0.45 1.00, as the rviz markers
constexpr Rgb kSlice{38, 204, 64};        // 0.15 0.80 0.25
constexpr Rgb kLink{255, 153, 0};         // 1.00 0.60 0.00
constexpr Rgb kCritical{255, 26, 26};     // 1.00 0.10 0.10
constexpr Rgb kPath{255, 0, 255};
constexpr Rgb kJunction{150, 150, 150};
} // namespace colour

class Image {
public:
  Image(int w, int h, Rgb fill) : w_(w), h_(h), px_(static_cast<size_t>(w) * h, fill) {}
  int width() const { return w_; }
  int height() const { return h_; }
  void set(int x, int y, Rgb c) {
    if (x >= 0 && y >= 0 && x < w_ && y < h_) px_[static_cast<size_t>(y) * w_ + x] = c;
  }
  void fillRect(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) set(x, y, c);
  }
  void disc(double cx, double cy, double r, Rgb c, double inner = -1.0) {
    for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
      for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r)); ++x) {
        double d = std::hypot(x - cx, y - cy);
        if (d <= r && d >= inner) set(x, y, c);
      }
  }
  /// A line of the given width: discs stamped at sub-pixel steps.
  void line(double x0, double y0, double x1, double y1, double width, Rgb c) {
    int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(x1 - x0, y1 - y0) * 2)));
    for (int i = 0; i <= steps; ++i) {
      double a = static_cast<double>(i) / steps;
      disc(x0 + a * (x1 - x0), y0 + a * (y1 - y0), width / 2, c);
    }
  }
  /// PNG, colour type 2 (RGB 8 bit), filter 0 on every row, zlib level 9.
  void writePng(const std::string& path) const {
    std::vector<std::uint8_t> raw;
    raw.reserve(static_cast<size_t>(h_) * (3 * w_ + 1));
    for (int y = 0; y < h_; ++y) {
      raw.push_back(0);
      for (int x = 0; x < w_; ++x) {
        const Rgb& c = px_[static_cast<size_t>(y) * w_ + x];
        raw.insert(raw.end(), c.begin(), c.end());
      }
    }
    uLongf size = compressBound(raw.size());
    std::vector<std::uint8_t> z(size);
    if (compress2(z.data(), &size, raw.data(), raw.size(), 9) != Z_OK)
      throw Error("plot: zlib could not compress the image");
    z.resize(size);
    std::ofstream out(path, std::ios::binary);
    if (!out) throw Error("plot: cannot write '" + path + "'");
    const std::uint8_t signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    out.write(reinterpret_cast<const char*>(signature), 8);
    std::vector<std::uint8_t> ihdr;
    put32(ihdr, static_cast<std::uint32_t>(w_));
    put32(ihdr, static_cast<std::uint32_t>(h_));
    ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
    chunk(out, "IHDR", ihdr);
    chunk(out, "IDAT", z);
    chunk(out, "IEND", {});
    if (!out) throw Error("plot: writing '" + path + "' failed");
  }

private:
  static void put32(std::vector<std::uint8_t>& v, std::uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
  }
  static void chunk(std::ofstream& out, const char* type, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    std::vector<std::uint8_t> head;
    put32(head, static_cast<std::uint32_t>(data.size()));
    std::vector<std::uint8_t> tail;
    put32(tail, static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), body.data(), body.size())));
    out.write(reinterpret_cast<const char*>(head.data()), 4);
    out.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
    out.write(reinterpret_cast<const char*>(tail.data()), 4);
  }

  int w_, h_;
  std::vector<Rgb> px_;
};

struct Axis {
  std::string joint;
  double lo = 0, hi = 0;
  bool wraps = false;  ///< continuous joint: a jump of more than pi is a wrap, not a segment
  bool angular = true;
};

/// Maps joint values to pixels of the plot area (y up).
struct Frame {
  Axis ax[2];
  int margin = 0, size = 0;
  double px(double q) const { return margin + (q - ax[0].lo) / (ax[0].hi - ax[0].lo) * size; }
  double py(double q) const { return margin + size - (q - ax[1].lo) / (ax[1].hi - ax[1].lo) * size; }
};

std::string axisJson(const Axis& a) {
  return "{\"joint\": " + jsonString(a.joint) + ", \"min\": " + jsonNumber(a.lo) + ", \"max\": " + jsonNumber(a.hi) +
         "}";
}

void drawPolyline(Image& img, const Frame& f, const std::vector<std::vector<double>>& q, double width, Rgb c) {
  for (size_t i = 1; i < q.size(); ++i) {
    bool wrap = false;
    for (int k = 0; k < 2; ++k) wrap = wrap || (f.ax[k].wraps && std::abs(q[i][k] - q[i - 1][k]) > M_PI);
    if (wrap) continue;
    img.line(f.px(q[i - 1][0]), f.py(q[i - 1][1]), f.px(q[i][0]), f.py(q[i][1]), width, c);
  }
}

void drawAxes(Image& img, const Frame& f) {
  for (int k = 0; k < 2; ++k) {
    const Axis& a = f.ax[k];
    double step = a.angular ? 1.0 : 0.1;
    for (double t = std::ceil(a.lo / step) * step; t <= a.hi + 1e-9; t += step) {
      int p = static_cast<int>(std::lround(k == 0 ? f.px(t) : f.py(t)));
      bool zero = std::abs(t) < step / 2;
      int len = zero ? 10 : 6;
      if (k == 0) {
        img.fillRect(p, f.margin + f.size, p + 1, f.margin + f.size + len, colour::kFrame);
        if (zero)
          for (int y = f.margin; y < f.margin + f.size; y += 4) img.set(p, y, colour::kZero);
      } else {
        img.fillRect(f.margin - len, p, f.margin, p + 1, colour::kFrame);
        if (zero)
          for (int x = f.margin; x < f.margin + f.size; x += 4) img.set(x, p, colour::kZero);
      }
    }
  }
  int m = f.margin, s = f.size;
  img.fillRect(m - 1, m - 1, m + s + 1, m, colour::kFrame);
  img.fillRect(m - 1, m + s, m + s + 1, m + s + 1, colour::kFrame);
  img.fillRect(m - 1, m - 1, m, m + s + 1, colour::kFrame);
  img.fillRect(m + s, m - 1, m + s + 1, m + s + 1, colour::kFrame);
}

const char* statusName(planner::PlanStatus s) { return planner::toString(s); }

using Polygon = std::vector<std::array<double, 2>>;

/// The C-obstacle of each group of a translating robot's planar form: every
/// leaf is then linear (one separating axis), and the group's C-obstacle is
/// the box cut by the half-planes {leaf <= 0}.
std::vector<Polygon> translationCObstacles(const constraints::MinMaxSet& set) {
  const auto& b = set.box();
  std::vector<Polygon> out;
  for (int g = 0; g < set.numGroups(); ++g) {
    Polygon poly{{b[0].lo(), b[1].lo()}, {b[0].hi(), b[1].lo()}, {b[0].hi(), b[1].hi()}, {b[0].lo(), b[1].hi()}};
    for (int l = 0; l < set.numLeaves(g) && !poly.empty(); ++l) {
      const double o[2] = {0.0, 0.0};
      double n[2];
      set.gradient(g, l, o, n);
      const double c = set.value(g, l, o);
      auto side = [&](const std::array<double, 2>& p) { return c + n[0] * p[0] + n[1] * p[1]; };
      Polygon cut;  // Sutherland-Hodgman against side(p) <= 0
      for (size_t i = 0; i < poly.size(); ++i) {
        const auto& p = poly[i];
        const auto& q = poly[(i + 1) % poly.size()];
        const double sp = side(p), sq = side(q);
        if (sp <= 0) cut.push_back(p);
        if ((sp < 0) != (sq < 0) && sp != sq) {
          const double t = sp / (sp - sq);
          cut.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
        }
      }
      poly = cut;
    }
    if (poly.size() >= 3) out.push_back(poly);
  }
  return out;
}

bool inside(const Polygon& poly, const std::array<double, 2>& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& c = poly[j];
    if ((a[1] > p[1]) != (c[1] > p[1]) && p[0] < (c[0] - a[0]) * (p[1] - a[1]) / (c[1] - a[1]) + a[0]) in = !in;
  }
  return in;
}

/// The Euclidean Voronoi diagram (boost::polygon, segment sites on a 1e-5 grid)
/// of the C-obstacles' edges and the box's sides: its edges in free space, as
/// polylines (parabolic arcs between a vertex and an edge drawn through 24 points).
std::vector<std::vector<std::vector<double>>> euclideanVoronoi(const std::vector<Polygon>& obstacles,
                                                               const std::vector<algebra::Interval>& box) {
  namespace bp = boost::polygon;
  const double scale = 1e5;
  auto toInt = [&](double v) { return static_cast<int>(std::lround(v * scale)); };
  std::vector<bp::segment_data<int>> segs;
  auto add = [&](const std::array<double, 2>& a, const std::array<double, 2>& c) {
    segs.emplace_back(bp::point_data<int>(toInt(a[0]), toInt(a[1])), bp::point_data<int>(toInt(c[0]), toInt(c[1])));
  };
  const Polygon frame{{box[0].lo(), box[1].lo()}, {box[0].hi(), box[1].lo()}, {box[0].hi(), box[1].hi()},
                      {box[0].lo(), box[1].hi()}};
  for (size_t i = 0; i < 4; ++i) add(frame[i], frame[(i + 1) % 4]);
  for (const auto& poly : obstacles)
    for (size_t i = 0; i < poly.size(); ++i) add(poly[i], poly[(i + 1) % poly.size()]);
  bp::voronoi_diagram<double> vd;
  bp::construct_voronoi(segs.begin(), segs.end(), &vd);
  auto point = [&](const bp::voronoi_cell<double>& c) {
    const auto& s = segs[c.source_index()];
    const auto& p = c.source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT ? bp::low(s) : bp::high(s);
    return std::array<double, 2>{bp::x(p) / scale, bp::y(p) / scale};
  };
  auto freeHere = [&](const std::array<double, 2>& p) {
    if (p[0] <= box[0].lo() || p[0] >= box[0].hi() || p[1] <= box[1].lo() || p[1] >= box[1].hi()) return false;
    for (const auto& poly : obstacles)
      if (inside(poly, p)) return false;
    return true;
  };
  std::vector<std::vector<std::vector<double>>> out;
  for (const auto& e : vd.edges()) {
    if (!e.is_primary() || !e.is_finite() || &e > e.twin()) continue;  // each edge once
    const std::array<double, 2> v0{e.vertex0()->x() / scale, e.vertex0()->y() / scale};
    const std::array<double, 2> v1{e.vertex1()->x() / scale, e.vertex1()->y() / scale};
    if (!freeHere({0.5 * (v0[0] + v1[0]), 0.5 * (v0[1] + v1[1])})) continue;
    std::vector<std::vector<double>> line;
    if (!e.is_curved()) {
      line = {{v0[0], v0[1]}, {v1[0], v1[1]}};
    } else {
      // Points equidistant from the vertex P and the line of segment S, by
      // the coordinate s along S: height h = ((s - sP)^2 + hP^2) / (2 hP).
      const auto* pc = e.cell()->contains_point() ? e.cell() : e.twin()->cell();
      const auto* sc = e.cell()->contains_point() ? e.twin()->cell() : e.cell();
      const std::array<double, 2> P = point(*pc);
      const auto& S = segs[sc->source_index()];
      const double ax = bp::x(bp::low(S)) / scale, ay = bp::y(bp::low(S)) / scale;
      double dx = bp::x(bp::high(S)) / scale - ax, dy = bp::y(bp::high(S)) / scale - ay;
      const double len = std::hypot(dx, dy);
      dx /= len;
      dy /= len;
      double nx = -dy, ny = dx;
      double hP = (P[0] - ax) * nx + (P[1] - ay) * ny;
      if (hP < 0) nx = -nx, ny = -ny, hP = -hP;
      const double sP = (P[0] - ax) * dx + (P[1] - ay) * dy;
      const double s0 = (v0[0] - ax) * dx + (v0[1] - ay) * dy, s1 = (v1[0] - ax) * dx + (v1[1] - ay) * dy;
      for (int k = 0; k <= 24; ++k) {
        const double sk = s0 + (s1 - s0) * k / 24.0, h = ((sk - sP) * (sk - sP) + hP * hP) / (2.0 * hP);
        line.push_back({ax + sk * dx + h * nx, ay + sk * dy + h * ny});
      }
    }
    out.push_back(line);
  }
  return out;
}

int runPlot(const Args& args, std::ostream& out) {
  args.allowOnly({"urdf", "scene", "joints", "group", "bounds", "out", "roadmap", "start", "goal", "cells", "size",
                  "cache-dir", "no-cache", "seed", "planner", "euclidean", "normalize-type-c"});
  const std::string file = args.required("out");
  const int cells = static_cast<int>(args.number("cells", 200));
  const int size = static_cast<int>(args.number("size", 600));
  if (cells < 4 || cells > 2000) throw UsageError("--cells takes an integer in [4, 2000]");
  if (size < 50 || size > 4000) throw UsageError("--size takes an integer in [50, 4000] (pixels)");
  auto start = args.optionalDoubles("start");
  auto goal = args.optionalDoubles("goal");
  if (start.has_value() != goal.has_value()) throw UsageError("--start and --goal come together");

  auto con = loadRobotAndScene(args, true);
  const cspace::ConfigurationSpace& space = con->space();
  if (space.numJointValues() != 2 || space.groupJoints().size() != 2)
    throw Error("plot: the planning group has " + std::to_string(space.numJointValues()) +
                " joint values; plot draws 2-DOF configuration spaces (pick two joints with --joints a,b)");
  Frame f;
  f.margin = 40;
  f.size = size;
  for (int k = 0; k < 2; ++k) {
    const cspace::JointModel& j = space.robot().joints()[space.groupJoints()[k].joint];
    Axis& a = f.ax[k];
    a.joint = j.name;
    if (j.kind == cspace::JointKind::Continuous || (j.kind == cspace::JointKind::Revolute && !j.hasLimits)) {
      a.lo = -M_PI, a.hi = M_PI, a.wraps = true;
    } else if (j.kind == cspace::JointKind::Revolute || j.kind == cspace::JointKind::Prismatic) {
      a.lo = j.lower, a.hi = j.upper, a.angular = j.kind == cspace::JointKind::Revolute;
    } else {
      throw Error(std::string("plot: joint '") + j.name + "' is " + cspace::jointKindName(j.kind) +
                  "; plot takes revolute, continuous and prismatic joints");
    }
  }

  Image img(size + 2 * f.margin, size + 2 * f.margin, colour::kFree);
  // C-obstacle cells, decided at each cell centre.
  constraints::EvaluationWorkspace ws;
  long blocked = 0;
  const double cellPx = static_cast<double>(size) / cells;
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      double q1 = f.ax[0].lo + (i + 0.5) / cells * (f.ax[0].hi - f.ax[0].lo);
      double q2 = f.ax[1].lo + (j + 0.5) / cells * (f.ax[1].hi - f.ax[1].lo);
      std::vector<double> x = space.toCoordinates({q1, q2});
      if (con->isFree(x.data(), ws)) continue;
      ++blocked;
      int x0 = f.margin + static_cast<int>(std::lround(i * cellPx));
      int x1 = f.margin + static_cast<int>(std::lround((i + 1) * cellPx));
      int y1 = f.margin + size - static_cast<int>(std::lround(j * cellPx));
      int y0 = f.margin + size - static_cast<int>(std::lround((j + 1) * cellPx));
      img.fillRect(x0, y0, x1, y1, colour::kBlocked);
    }
  }
  drawAxes(img, f);
  const Image plain = img;  // for the Euclidean comparison

  std::string roadmapJson = "null", pathJson = "null";
  if (args.has("roadmap") || start) {
    const planner::RoadmapServiceOptions opt = serviceOptionsFromArgs(args, "cells");
    planner::RoadmapHandle h = planner::obtainRoadmap(con, opt);
    roadmapJson = roadmapStatsJson(h);
    if (args.has("roadmap") && h.roadmap) {
      const roadmap::RoadmapGraph& g = h.roadmap->graph();
      auto joints = [&](const Eigen::VectorXd& c) {
        return space.toJointValues(std::vector<double>(c.data(), c.data() + c.size()));
      };
      for (const auto& e : g.edges()) {
        // Straight in the algebraic coordinates (u = tan(theta/2)), curved in
        // joint angles: each segment is drawn through 32 points of it.
        std::vector<std::vector<double>> q;
        for (size_t i = 0; i < e.polyline.size(); ++i) {
          if (i == 0) {
            q.push_back(joints(e.polyline[0]));
            continue;
          }
          for (int k = 1; k <= 32; ++k)
            q.push_back(joints(e.polyline[i - 1] + (e.polyline[i] - e.polyline[i - 1]) * (k / 32.0)));
        }
        Rgb c = e.kind == roadmap::EdgeKind::Silhouette ? colour::kSilhouette
                : e.kind == roadmap::EdgeKind::Slice    ? colour::kSlice
                                                        : colour::kLink;
        drawPolyline(img, f, q, 2.0, c);
      }
      for (const auto& n : g.nodes()) {
        if (n.kind != roadmap::NodeKind::Critical) continue;
        auto q = joints(n.x);
        img.disc(f.px(q[0]), f.py(q[1]), 3.5, colour::kCritical);
      }
    }
    if (args.has("roadmap") && h.voronoi) {
      // The simplified Voronoi diagram: concave part green, convex part
      // blue, chords through unresolved boxes grey (straight in the
      // diagram's coordinates, drawn through 8 points each).
      for (const auto& e : h.voronoi->edges()) {
        std::vector<std::vector<double>> q = h.chordPoints(e, 8);
        for (auto& p : q) p = space.toJointValues(p);
        drawPolyline(img, f, q, 2.0, e.c1.group < 0 ? colour::kJunction : e.convex ? colour::kSilhouette : colour::kSlice);
      }
    }
    if (start) {
      planner::PlanResult r;
      std::string why;
      planner::PlanStatus s = planner::validateState(*con, *start, "start", why);
      if (s == planner::PlanStatus::Success) s = planner::validateState(*con, *goal, "goal", why);
      if (s == planner::PlanStatus::Success) {
        collision::PathChecker checker(con);
        r = planner::plan(*con, h, checker, *start, *goal);
      } else {
        r.status = s;
        r.message = why;
      }
      drawPolyline(img, f, r.waypoints, 3.0, colour::kPath);
      img.disc(f.px((*start)[0]), f.py((*start)[1]), 6.0, colour::kFrame);
      img.disc(f.px((*goal)[0]), f.py((*goal)[1]), 7.0, colour::kFrame, 4.0);
      std::ostringstream o;
      o << "{\"status\": " << jsonString(statusName(r.status)) << ", \"certified\": " << (r.certified ? "true" : "false")
        << ", \"message\": " << jsonString(r.message) << ", \"waypoints\": " << r.waypoints.size()
        << ", \"length\": " << jsonNumber(r.length) << "}";
      pathJson = o.str();
    }
  }
  img.writePng(file);
  std::string euclideanJson = "null";
  if (auto efile = args.optional("euclidean")) {
    // The Euclidean Voronoi diagram of the same C-obstacles (thesis figure 5.2).
    if (f.ax[0].angular || f.ax[1].angular)
      throw Error("plot --euclidean: the C-obstacles are polygons only for a translating robot (two prismatic joints)");
    auto set = planner::roadmapSet(con);
    if (!dynamic_cast<const constraints::PrismForm*>(set.get()))
      throw Error("plot --euclidean: the robot and scene are not in the planar prism form");
    Image e = plain;
    const auto edges = euclideanVoronoi(translationCObstacles(*set), set->box());
    for (const auto& line : edges) drawPolyline(e, f, line, 2.0, colour::kCritical);
    e.writePng(*efile);
    euclideanJson = "{\"out\": " + jsonString(*efile) + ", \"edges\": " + std::to_string(edges.size()) + "}";
  }
  out << "{\"euclidean\": " << euclideanJson << ", \"out\": " << jsonString(file) << ", \"width\": " << img.width() << ", \"height\": " << img.height()
      << ", \"cells\": " << cells << ", \"blocked_fraction\": "
      << jsonNumber(static_cast<double>(blocked) / (static_cast<double>(cells) * cells)) << ", \"x\": " << axisJson(f.ax[0])
      << ", \"y\": " << axisJson(f.ax[1]) << ", \"roadmap\": " << roadmapJson << ", \"path\": " << pathJson << "}"
      << std::endl;
  return 0;
}

const bool reg = registerCommand(
    "plot",
    {"plot --urdf R.urdf --scene S.yaml --out FILE.png [--roadmap] [--start a,b --goal c,d] [--cells N] [--size PX] "
     "[--joints a,b] [--planner cells|roadmap|voronoi] [--normalize-type-c] [--euclidean FILE.png] [--cache-dir D | --no-cache] "
     "[--seed N]",
     {"roadmap", "no-cache", "normalize-type-c"},
     runPlot});

} // namespace
} // namespace canny::cli
