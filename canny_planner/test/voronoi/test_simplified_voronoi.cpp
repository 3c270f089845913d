// The simplified Voronoi diagram against diagrams known in closed form: the
// walls of a rectangle (its medial axis) and a square obstacle in a square.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "canny_planner/algebra/error.h"
#include "canny_planner/roadmap/test_sets.h"
#include "canny_planner/voronoi/simplified_voronoi.h"

namespace canny::voronoi {
namespace {

using algebra::Interval;
using roadmap::Polynomial;
using roadmap::PolynomialSet;

double segmentDistance(const double* p, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay;
  double t = ((p[0] - ax) * ux + (p[1] - ay) * uy) / (ux * ux + uy * uy);
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - ax - t * ux, p[1] - ay - t * uy);
}

/// Linear leaf a x + b y + c.
Polynomial linear(double a, double b, double c) {
  return Polynomial::coordinate(2, 0) * a + Polynomial::coordinate(2, 1) * b + Polynomial::constant(2, c);
}

TEST(SimplifiedVoronoi, WallsOfARectangleGiveItsMedialAxis) {
  // rho = distance to the nearest wall of [0, 4] x [0, 2]; one dummy group
  // far above it everywhere so the set has a group.
  auto set = std::make_shared<PolynomialSet>("rectangle", std::vector<Interval>{Interval(0, 4), Interval(0, 2)},
                                             std::vector<std::vector<Polynomial>>{{Polynomial::constant(2, 10.0)}});
  const auto d = VoronoiDiagram::build(set);
  const auto& st = d->stats();
  EXPECT_EQ(st.components, 1);
  // Unresolved boxes only where three walls tie, at (1, 1) and (3, 1).
  for (const auto& n : d->nodes()) {
    if (n.kind == VoronoiNode::Junction) {
      EXPECT_LT(std::min(std::hypot(n.x[0] - 1, n.x[1] - 1), std::hypot(n.x[0] - 3, n.x[1] - 1)), 0.05);
    }
  }
  // Medial axis: y = 1 for x in [1, 3], and the four diagonals to the corners.
  const double segs[5][4] = {{1, 1, 3, 1}, {0, 0, 1, 1}, {0, 2, 1, 1}, {4, 0, 3, 1}, {4, 2, 3, 1}};
  double length = 0.0;
  for (const auto& e : d->edges()) {
    if (e.c1.group < 0) continue;  // junction chords
    for (int end : {e.a, e.b}) {
      const double* x = d->nodes()[end].x;
      double best = 1e9;
      for (const auto& s : segs) best = std::min(best, segmentDistance(x, s[0], s[1], s[2], s[3]));
      EXPECT_LT(best, 1e-9) << "node (" << x[0] << ", " << x[1] << ") off the medial axis";
      // Both constraints of its bisector are critical there.
      const auto crit = d->criticalPieces(x, 1e-9);
      EXPECT_GE(crit.size(), 2u);
    }
    length += std::hypot(d->nodes()[e.a].x[0] - d->nodes()[e.b].x[0], d->nodes()[e.a].x[1] - d->nodes()[e.b].x[1]);
  }
  const double full = 2.0 + 4.0 * std::sqrt(2.0);
  EXPECT_LE(length, full + 1e-9);
  EXPECT_GT(length, 0.97 * full);  // all but the ends in the corners, where rho -> 0
}

TEST(SimplifiedVoronoi, SquareObstacleIsEncircledAndQueriesStayFree) {
  // Free iff outside the square [1.5, 2.5]^2 of [0, 4]^2: max of four half-plane distances.
  auto set = std::make_shared<PolynomialSet>(
      "square", std::vector<Interval>{Interval(0, 4), Interval(0, 4)},
      std::vector<std::vector<Polynomial>>{
          {linear(1, 0, -2.5), linear(-1, 0, 1.5), linear(0, 1, -2.5), linear(0, -1, 1.5)}});
  const auto d = VoronoiDiagram::build(set);
  EXPECT_EQ(d->stats().components, 1);
  int convex = 0, concave = 0;
  for (const auto& e : d->edges()) (e.convex ? convex : concave) += e.c1.group >= 0;
  EXPECT_GT(convex, 0);   // spikes from the square's corners
  EXPECT_GT(concave, 0);  // bisectors between the square and the walls
  // Every node of the graph is free, and random free points on opposite
  // sides of the square are joined through it with paths that stay free
  // (oracle: rho sampled densely along each segment).
  for (const auto& n : d->nodes()) EXPECT_GT(d->rho(n.x), 0.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.05, 3.95);
  int found = 0;
  for (int t = 0; t < 30; ++t) {
    std::vector<double> a{U(rng), U(rng)}, b{U(rng), U(rng)};
    if (d->rho(a.data()) <= 0.0 || d->rho(b.data()) <= 0.0) continue;
    auto freeSegment = [&](const std::vector<double>& p, const std::vector<double>& q) {
      for (int k = 0; k <= 200; ++k) {
        const double s = k / 200.0, x[2] = {p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])};
        if (d->rho(x) <= 0.0) return false;
      }
      return true;
    };
    const VoronoiQueryResult r = d->query(a, b, freeSegment);
    ASSERT_EQ(r.status, VoronoiQueryStatus::PathFound) << r.reason;
    ++found;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    for (size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_TRUE(freeSegment(r.path[i], r.path[i + 1]));
    // The retraction only climbs in rho, and the diagram between the square
    // and the walls keeps about 0.75 (half the 1.5 m gap): the bottleneck is
    // at least the lower end's clearance, up to that, less a finest box.
    EXPECT_GT(r.bottleneck, std::min({d->rho(a.data()), d->rho(b.data()), 0.74}) - 0.02);
  }
  EXPECT_GT(found, 10);
}

TEST(SimplifiedVoronoi, RefusesSpacesOfOtherDimensions) {
  auto set = std::make_shared<PolynomialSet>(
      "cube", std::vector<Interval>{Interval(0, 1), Interval(0, 1), Interval(0, 1)},
      std::vector<std::vector<Polynomial>>{{Polynomial::constant(3, 1.0)}});
  try {
    VoronoiDiagram::build(set);
    FAIL() << "a 3-D set was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 coordinates"), std::string::npos) << e.what();
  }
}

TEST(SimplifiedVoronoi, RefusesOptionsOutOfRange) {
  auto set = std::make_shared<PolynomialSet>("square", std::vector<Interval>{Interval(0, 1), Interval(0, 1)},
                                             std::vector<std::vector<Polynomial>>{{linear(1.0, 0.0, -0.5)}});
  VoronoiOptions o;
  o.boundaryDepth = 7;
  try {
    VoronoiDiagram::build(set, o);
    FAIL() << "boundaryDepth 7 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("boundaryDepth"), std::string::npos) << e.what();
  }
  o.boundaryDepth = 0;
  EXPECT_NO_THROW(VoronoiDiagram::build(set, o));
}

}  // namespace
}  // namespace canny::voronoi
