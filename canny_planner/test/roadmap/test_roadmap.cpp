#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "canny_planner/roadmap/curve_tracer.h"
#include "canny_planner/roadmap/line_check.h"
#include "canny_planner/roadmap/roadmap.h"
#include "canny_planner/roadmap/stratum_system.h"
#include "canny_planner/roadmap/test_sets.h"
#include "canny_planner/roadmap/transformed_set.h"

using namespace canny::roadmap;
using canny::algebra::Interval;

namespace {

double rhoAt(const canny::constraints::MinMaxSet& s, const Eigen::VectorXd& x) {
  double rho = 1e300;
  for (int g = 0; g < s.numGroups(); ++g) {
    double mx = -1e300;
    for (int j = 0; j < s.numLeaves(g); ++j) mx = std::max(mx, s.value(g, j, x.data()));
    rho = std::min(rho, mx);
  }
  return rho;
}

// Components of grid cells whose centres lie in S (the brute-force oracle).
int floodFillComponents(const canny::constraints::MinMaxSet& s, int N) {
  const int n = s.dimension();
  int total = 1;
  for (int i = 0; i < n; ++i) total *= N;
  std::vector<char> in(total, 0);
  std::vector<int> label(total, -1);
  auto centre = [&](int idx) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) {
      int k = idx % N;
      idx /= N;
      x[i] = s.box()[i].lo() + (k + 0.5) * s.box()[i].width() / N;
    }
    return x;
  };
  for (int c = 0; c < total; ++c) in[c] = rhoAt(s, centre(c)) >= 0;
  int comps = 0;
  std::vector<int> stack;
  for (int c = 0; c < total; ++c) {
    if (!in[c] || label[c] >= 0) continue;
    label[c] = comps;
    stack.push_back(c);
    while (!stack.empty()) {
      int u = stack.back();
      stack.pop_back();
      int stride = 1;
      for (int i = 0; i < n; ++i) {
        int k = (u / stride) % N;
        for (int d : {-1, 1}) {
          if (k + d < 0 || k + d >= N) continue;
          int v = u + d * stride;
          if (in[v] && label[v] < 0) {
            label[v] = comps;
            stack.push_back(v);
          }
        }
        stride *= N;
      }
    }
    ++comps;
  }
  return comps;
}

void checkVerticesInSet(const Roadmap& rm, const canny::constraints::MinMaxSet& s) {
  for (const auto& nd : rm.graph().nodes()) EXPECT_GE(rhoAt(s, nd.x), -1e-9) << nd.label;
  for (const auto& e : rm.graph().edges())
    for (const auto& p : e.polyline) EXPECT_GE(rhoAt(s, p), -1e-9) << e.stratum;
}

struct Case {
  const char* name;
  std::function<TestSet()> make;
  int grid;
};

}  // namespace

class KnownTopology : public ::testing::TestWithParam<Case> {};

TEST_P(KnownTopology, ComponentsMatchExpectedAndFloodFill) {
  TestSet t = GetParam().make();
  auto rm = Roadmap::build(t.set);
  for (const auto& n : rm->stats().notes) std::cout << "  note: " << n << "\n";
  EXPECT_EQ(rm->numComponents(), t.expectedComponents) << GetParam().name;
  EXPECT_EQ(floodFillComponents(*t.set, GetParam().grid), t.expectedComponents) << GetParam().name;
  checkVerticesInSet(*rm, *t.set);
}

INSTANTIATE_TEST_SUITE_P(
    Sets, KnownTopology,
    ::testing::Values(Case{"disc", [] { return squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1); }, 200},
                      Case{"blocked", [] { return blockedSquare(); }, 200},
                      Case{"passage", [] { return narrowPassage(0.05); }, 200},
                      Case{"two_balls", [] { return twoBalls(); }, 40},
                      Case{"shell", [] { return sphericalShell(); }, 40},
                      Case{"torus", [] { return solidTorus(); }, 40},
                      Case{"figure41", [] { return figure41Solid(); }, 40}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(RoadmapQuery, BlockedSquareProvesNoPathAndFindsPathWithinComponent) {
  TestSet t = blockedSquare();
  auto rm = Roadmap::build(t.set);
  QueryResult across = rm->query(Eigen::Vector2d(0.1, 0.5), Eigen::Vector2d(0.9, 0.5));
  if (rm->certified()) EXPECT_EQ(across.status, QueryStatus::ProvenNoPath) << across.reason;
  else EXPECT_NE(across.status, QueryStatus::PathFound);
  QueryResult within = rm->query(Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(0.1, 0.9));
  ASSERT_EQ(within.status, QueryStatus::PathFound) << within.reason;
  EXPECT_LE((within.path.front() - Eigen::Vector2d(0.1, 0.1)).norm(), 1e-12);
  EXPECT_LE((within.path.back() - Eigen::Vector2d(0.1, 0.9)).norm(), 1e-12);
  for (const auto& p : within.path) EXPECT_GE(rhoAt(*t.set, p), -1e-9);
}

TEST(RoadmapQuery, TwoBallsNoPathBetweenBalls) {
  TestSet t = twoBalls();
  auto rm = Roadmap::build(t.set);
  QueryResult r = rm->query(Eigen::Vector3d(-1.0, 0.1, 0.0), Eigen::Vector3d(1.0, 0.0, 0.1));
  EXPECT_NE(r.status, QueryStatus::PathFound);
  EXPECT_TRUE(rm->certified()) << (rm->stats().notes.empty() ? "" : rm->stats().notes[0]);
  EXPECT_EQ(r.status, QueryStatus::ProvenNoPath);
  QueryResult s = rm->query(Eigen::Vector3d(-1.0, 0.1, 0.0), Eigen::Vector3d(-1.2, -0.2, 0.3));
  EXPECT_EQ(s.status, QueryStatus::PathFound) << s.reason;
}

TEST(RoadmapQuery, OutsidePointsAreRejected) {
  TestSet t = twoBalls();
  auto rm = Roadmap::build(t.set);
  EXPECT_EQ(rm->query(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)).status, QueryStatus::StartInvalid);
  EXPECT_THROW(rm->query(Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 0, 0)), canny::Error);
}

// The torus of figures 4.10-4.11: the four Morse points of the height, and its folds.
TEST(RoadmapTorus, FourCriticalPointsOfHeight) {
  TestSet t = solidTorus();
  auto rm = Roadmap::build(t.set);
  int morse = 0;
  for (const auto& n : rm->graph().nodes())
    if (n.kind == NodeKind::Critical && n.label.rfind("critical:", 0) == 0 && n.leaves.size() == 1 && n.leaves[0].group == 0) ++morse;
  EXPECT_EQ(morse, 4);
  // In the generic rotation its silhouette has folds; with third derivatives
  // they are proven events and the build is certified.
  int folds = 0;
  for (const auto& n : rm->graph().nodes()) folds += n.label.rfind("fold:", 0) == 0 && n.certainty == Certainty::Proven;
  EXPECT_EQ(folds, 4);
  EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
}

// Per node, the sides in x1 its silhouette edges leave it towards (bit 1
// smaller, bit 2 larger).
static std::map<int, int> edgeSides(const RoadmapGraph& g) {
  std::map<int, int> sides;
  for (const auto& e : g.edges()) {
    if (e.kind != EdgeKind::Silhouette) continue;
    const auto& pl = e.polyline;
    sides[e.a] |= pl[1][0] < pl[0][0] ? 1 : 2;
    sides[e.b] |= pl[pl.size() - 2][0] < pl.back()[0] ? 1 : 2;
  }
  return sides;
}

// Joins are no critical values: where curves meet and run on through, the
// slices keep their topology, so no slice is built for them. The builder marks
// them (NodeKind::Join) exactly where `isJoin` says; the slices lie one per gap
// between the other nodes' x1 (vertices, critical points), each at the middle
// of the widest stretch of its gap between joins; each join has curves
// towards smaller and larger x1.
static void expectJoinsAreNoCriticalValues(const Roadmap& rm, const std::function<bool(const RoadmapNode&)>& isJoin,
                                           int expectedJoins) {
  EXPECT_TRUE(rm.certified()) << rm.stats().firstUndecided();
  const RoadmapGraph& g = rm.rotatedGraph();
  std::set<double> slices, critical, joins;
  for (const auto& n : g.nodes()) {
    if (n.kind == NodeKind::Link) {
      slices.insert(n.x[0]);
      continue;
    }
    EXPECT_EQ(n.kind == NodeKind::Join, isJoin(n)) << n.label << " at x1 = " << n.x[0];
    (isJoin(n) ? joins : critical).insert(n.x[0]);
  }
  EXPECT_EQ(static_cast<int>(joins.size()), expectedJoins);
  // The end slices (outside the first and the last critical value) are empty.
  EXPECT_EQ(slices.size(), critical.size() - 1);
  for (double c : slices) {
    auto above = critical.upper_bound(c);
    ASSERT_TRUE(above != critical.end() && above != critical.begin()) << c;
    double lo = *std::prev(above), best = 0.5 * (lo + *above), widest = 0;
    for (auto j = joins.upper_bound(lo); j != joins.end() && *j < *above; lo = *j++)
      if (*j - lo > widest) widest = *j - lo, best = 0.5 * (lo + *j);
    if (*above - lo > widest) best = 0.5 * (lo + *above);
    EXPECT_DOUBLE_EQ(c, best) << "slice between " << *std::prev(above) << " and " << *above;
  }
  std::map<int, int> sides = edgeSides(g);
  for (size_t i = 0; i < g.nodes().size(); ++i) {
    if (g.nodes()[i].kind == NodeKind::Join) {
      EXPECT_EQ(sides[static_cast<int>(i)], 3) << g.nodes()[i].label;
    }
  }
}

// Figure 4.1: the two contour lines of the tilted hole (where its normal is
// horizontal) end on the rim of the hole at both ends: four points where a
// silhouette curve ends on an edge that runs on through (Theorem 4.5.4,
// case (i)).
TEST(RoadmapJoins, SilhouettesEndingOnTheRimOfTheHoleAreNoCriticalValues) {
  TestSet t = figure41Solid();
  auto rm = Roadmap::build(t.set);
  EXPECT_EQ(rm->numComponents(), 1);
  expectJoinsAreNoCriticalValues(*rm, [](const RoadmapNode& n) { return n.label.rfind("meet:", 0) == 0; }, 4);
  EXPECT_GE(rm->stats().joins, 4);  // and corners of slices' boundaries
}

// A floor x3 >= -0.5 with a wedge cut out of it, {b < 0, c < 0}, whose edge
// rises through p = (0, 0, -0.5) along (1, 0, 1). Opening upwards, the wedge
// cuts the slices x1 < 0 in two (its edge is below the floor there) and only
// notches those with x1 > 0: the slices merge at p, although the edges of p
// leave to both sides (the wedge's edge to x1 > 0, its faces on the floor to
// x1 < 0). No direction w with w1 = 0 has all three gradients positive, and
// graphAcrossSlices says so. Opening downwards, the wedge only notches the
// slices with x1 > 0, and S is a graph across the slices at p.
TEST(GraphAcrossSlices, ProvenWhereTheSlicesStayAlikeNotAtASaddleVertex) {
  const int n = 3;
  const Eigen::Vector3d p(0, 0, -0.5), v1(0, 1, 0), v2 = Eigen::Vector3d(1, 0, -1).normalized();
  auto linear = [&](const Eigen::Vector3d& nrm) {
    Polynomial f = Polynomial::constant(n, -nrm.dot(p));
    for (int i = 0; i < n; ++i) f = f + Polynomial::coordinate(n, i) * nrm[i];
    return f;
  };
  const std::vector<Interval> box(3, Interval(-1.0, 1.0));
  auto floorMinusWedge = [&](double opening) {  // +1: the wedge opens upwards, -1 downwards
    const Polynomial floor = linear(Eigen::Vector3d(0, 0, 1));
    const Polynomial b = linear(0.6 * v1 + 0.8 * opening * v2), c = linear(-0.6 * v1 + 0.8 * opening * v2);
    return std::make_shared<PolynomialSet>("floor_minus_wedge", box, std::vector<std::vector<Polynomial>>{{floor}, {b, c}});
  };
  // Components of a slice x1 = t, by the flood fill on a fine grid.
  auto sliceComponents = [](const std::shared_ptr<const PolynomialSet>& s, double t) {
    return floodFillComponents(SliceSet(s, t), 200);
  };
  std::vector<Interval> atP(3);
  for (int i = 0; i < 3; ++i) atP[i] = Interval(p[i] - 1e-9, p[i] + 1e-9);
  const auto up = floorMinusWedge(1.0), down = floorMinusWedge(-1.0);
  EXPECT_EQ(sliceComponents(up, -0.3), 2);
  EXPECT_EQ(sliceComponents(up, 0.3), 1);
  EXPECT_FALSE(graphAcrossSlices(*up, atP.data()));
  EXPECT_EQ(sliceComponents(down, -0.3), 1);
  EXPECT_EQ(sliceComponents(down, 0.3), 1);
  EXPECT_TRUE(graphAcrossSlices(*down, atP.data()));
  // On the floor beside the wedge (b > 0 there): a graph; inside S where no
  // piece may vanish, and in the wedge (outside S): no claim.
  std::vector<Interval> onFloor{Interval(0.79, 0.8), Interval(0.5, 0.51), Interval(-0.5 - 1e-9, -0.5 + 1e-9)};
  EXPECT_TRUE(graphAcrossSlices(*up, onFloor.data()));
  std::vector<Interval> inside{Interval(0.79, 0.8), Interval(0.5, 0.51), Interval(0.3, 0.31)};
  EXPECT_FALSE(graphAcrossSlices(*up, inside.data()));
  std::vector<Interval> inWedge{Interval(-0.8, -0.79), Interval(0.0, 0.01), Interval(-0.5 - 1e-9, -0.5 + 1e-9)};
  EXPECT_FALSE(graphAcrossSlices(*up, inWedge.data()));
}

// The floor minus a wedge of the GraphAcrossSlices test, built: the set is
// given in coordinates that the build's generic rotation turns back, so the
// builder sees the wedge's edge rise along (1, 0, 1) as designed. Opening
// upwards (the saddle: slices merge at p, with edges on both sides) and
// opening downwards (S a graph at p, but all three edges leave towards
// x1 > 0) the vertex p stays a critical value; the builder's other vertices
// (where the faces meet the faces of the box) are what they are.
TEST(RoadmapJoins, TheWedgesVertexIsACriticalValueWhenEitherConditionFails) {
  const int n = 3;
  const Eigen::MatrixXd Q = genericRotation(3, BuildOptions().seed);
  std::vector<Polynomial> y;  // the builder's coordinates as polynomials of the set's
  for (int i = 0; i < n; ++i) {
    Polynomial yi = Polynomial::constant(n, 0.0);
    for (int k = 0; k < n; ++k) yi = yi + Polynomial::coordinate(n, k) * Q(i, k);
    y.push_back(yi);
  }
  const Eigen::Vector3d p(0, 0, -0.5), v1(0, 1, 0), v2 = Eigen::Vector3d(1, 0, -1).normalized();
  auto linear = [&](const Eigen::Vector3d& nrm) {
    Polynomial f = Polynomial::constant(n, -nrm.dot(p));
    for (int i = 0; i < n; ++i) f = f + y[i] * nrm[i];
    return f;
  };
  for (double opening : {1.0, -1.0}) {
    const Polynomial floor = linear(Eigen::Vector3d(0, 0, 1));
    const Polynomial b = linear(0.6 * v1 + 0.8 * opening * v2), c = linear(-0.6 * v1 + 0.8 * opening * v2);
    auto set = std::make_shared<PolynomialSet>("floor_minus_wedge", std::vector<Interval>(3, Interval(-1.0, 1.0)),
                                               std::vector<std::vector<Polynomial>>{{floor}, {b, c}});
    auto rm = Roadmap::build(set);
    EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
    EXPECT_EQ(rm->numComponents(), 1);
    EXPECT_EQ(floodFillComponents(*set, 40), 1);
    const RoadmapGraph& g = rm->rotatedGraph();
    int atP = -1;
    for (size_t i = 0; i < g.nodes().size(); ++i)
      if (g.nodes()[i].kind != NodeKind::Link && (g.nodes()[i].x - p).norm() < 1e-9) atP = static_cast<int>(i);
    ASSERT_GE(atP, 0) << "opening " << opening;
    EXPECT_NE(g.nodes()[atP].kind, NodeKind::Join) << "opening " << opening;
    // The reason: both sides (saddle) or one side only (a graph at p).
    EXPECT_EQ(edgeSides(g)[atP], opening > 0 ? 3 : 2) << "opening " << opening;
    // A slice lies on each side of p between it and the nearest other critical value.
    const double at = g.nodes()[atP].x[0];
    std::set<double> slices, critical;
    for (size_t i = 0; i < g.nodes().size(); ++i) {
      const auto& nd = g.nodes()[i];
      if (nd.kind == NodeKind::Link) slices.insert(nd.x[0]);
      else if (nd.kind != NodeKind::Join && static_cast<int>(i) != atP) critical.insert(nd.x[0]);
    }
    auto next = critical.upper_bound(at);
    ASSERT_TRUE(next != critical.end() && next != critical.begin());
    const auto below = slices.upper_bound(*std::prev(next)), above = slices.upper_bound(at);
    EXPECT_TRUE(below != slices.end() && *below < at) << "opening " << opening;
    EXPECT_TRUE(above != slices.end() && *above < *next) << "opening " << opening;
  }
}

// A cube minus a smaller turned cube: 16 vertices, and no other event (plane
// faces have no silhouette). Of each cube's vertices, the one with the least
// and the one with the greatest x1 are critical values (there a slice gains
// or loses the hole, or begins or ends); at the other six of each the edges
// leave to both sides and the cube is a graph across the slices: twelve
// joins, four critical values, three slices, and the slice through the hole
// ties the small cube's edges to the big one's.
TEST(RoadmapJoins, OnlyTheExtremeVerticesOfTwoCubesAreCriticalValues) {
  const int n = 3;
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()))
                                   .toRotationMatrix();
  std::vector<Polynomial> outside;  // max of the small cube's face functions: >= 0 outside it
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d nrm = turn.col(k / 2) * (k % 2 ? -1.0 : 1.0);
    Polynomial f = Polynomial::constant(n, -0.2 - nrm.dot(Eigen::Vector3d(0.5, 0.5, 0.5)));
    for (int i = 0; i < n; ++i) f = f + Polynomial::coordinate(n, i) * nrm[i];
    outside.push_back(f);
  }
  auto set = std::make_shared<PolynomialSet>("cube_minus_cube", std::vector<Interval>(3, Interval(0.0, 1.0)),
                                             std::vector<std::vector<Polynomial>>{outside});
  auto rm = Roadmap::build(set);
  EXPECT_EQ(rm->numComponents(), 1);
  EXPECT_EQ(floodFillComponents(*set, 40), 1);
  checkVerticesInSet(*rm, *set);
  // The vertices of each cube by x1 (the small cube's have only leaves of group 0).
  std::map<bool, std::vector<double>> byCube;
  for (const auto& nd : rm->rotatedGraph().nodes())
    if (nd.kind != NodeKind::Link && nd.label.rfind("vertex:", 0) == 0) byCube[nd.leaves[0].group == 0].push_back(nd.x[0]);
  ASSERT_EQ(byCube[true].size(), 8u);
  ASSERT_EQ(byCube[false].size(), 8u);
  for (auto& [small, xs] : byCube) std::sort(xs.begin(), xs.end());
  auto inner = [&](const RoadmapNode& nd) {
    if (nd.label.rfind("vertex:", 0) != 0) return false;
    const auto& xs = byCube[nd.leaves[0].group == 0];
    return nd.x[0] != xs.front() && nd.x[0] != xs.back();
  };
  expectJoinsAreNoCriticalValues(*rm, inner, 12);
}

// In the plane: the square, generically rotated, has one corner with the least
// and one with the greatest x1; at the other two the boundary runs on through
// (one side towards each). With the disc's two critical points, four critical
// values and three lines; the corners get none.
TEST(RoadmapJoins, CornersOfTheSquareBetweenItsEndsAreNoCriticalValues) {
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1);
  auto rm = Roadmap::build(t.set);
  EXPECT_EQ(rm->numComponents(), 1);
  std::vector<double> corners;
  for (const auto& n : rm->rotatedGraph().nodes())
    if (n.label.rfind("vertex:", 0) == 0) corners.push_back(n.x[0]);
  ASSERT_EQ(corners.size(), 4u);
  std::sort(corners.begin(), corners.end());
  auto middle = [&](const RoadmapNode& n) {
    return n.label.rfind("vertex:", 0) == 0 && n.x[0] != corners.front() && n.x[0] != corners.back();
  };
  expectJoinsAreNoCriticalValues(*rm, middle, 2);
  EXPECT_EQ(rm->stats().joins, 2);
  EXPECT_EQ(rm->stats().slices, 3);
}

// Localization's memory budget: a build that runs out of it stops searching
// for strata there and says so (not certified, with the reason), instead of
// growing without bound; with the default budget the same set certifies.
TEST(RoadmapQuery, LocalizationMemoryBudgetIsReportedNotExceeded) {
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1);
  BuildOptions tight;
  tight.maxLocalizeBytes = 2048;
  auto small = Roadmap::build(t.set, tight);
  EXPECT_FALSE(small->certified());
  bool named = false;
  for (const auto& n : small->stats().notes) named = named || n.find("memory budget") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_TRUE(Roadmap::build(t.set)->certified());
}

TEST(RoadmapGraph, SerializationRoundTripAndChecksum) {
  auto rm = Roadmap::build(squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1).set);
  std::string text = rm->graph().serialize();
  RoadmapGraph g = RoadmapGraph::deserialize(text);
  const RoadmapGraph& want = rm->graph();
  ASSERT_EQ(g.nodes().size(), want.nodes().size());
  ASSERT_EQ(g.edges().size(), want.edges().size());
  for (size_t i = 0; i < g.nodes().size(); ++i) {  // every bit back
    EXPECT_EQ(g.nodes()[i].x, want.nodes()[i].x);
    EXPECT_EQ(g.nodes()[i].kind, want.nodes()[i].kind);
    EXPECT_EQ(g.nodes()[i].leaves.size(), want.nodes()[i].leaves.size());
  }
  for (size_t i = 0; i < g.edges().size(); ++i) {
    EXPECT_EQ(g.edges()[i].a, want.edges()[i].a);
    EXPECT_EQ(g.edges()[i].b, want.edges()[i].b);
    EXPECT_EQ(g.edges()[i].stratum, want.edges()[i].stratum);
    ASSERT_EQ(g.edges()[i].polyline.size(), want.edges()[i].polyline.size());
    for (size_t k = 0; k < g.edges()[i].polyline.size(); ++k)
      EXPECT_EQ(g.edges()[i].polyline[k], want.edges()[i].polyline[k]);
  }
  EXPECT_EQ(g.serialize(), text);
  std::string bad = text;
  bad[bad.size() / 2] = bad[bad.size() / 2] == '1' ? '2' : '1';
  EXPECT_THROW(RoadmapGraph::deserialize(bad), canny::Error);
  // A malformed record under a valid checksum is named.
  const std::string body = text.substr(0, text.rfind("checksum "));
  auto signedText = [](const std::string& b) { return b + "checksum " + std::to_string(fnv1a(b)) + "\n"; };
  std::string badNode = body;
  const size_t n0 = badNode.find("\nn ") + 1;
  badNode.replace(badNode.find(' ', badNode.find(' ', n0 + 2) + 1) + 1, 1, "x");  // the node's leaf count
  try {
    RoadmapGraph::deserialize(signedText(badNode));
    ADD_FAILURE() << "a malformed node record was read";
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("node record 0"), std::string::npos) << e.what();
  }
  std::string badEdge = body;
  const size_t e0 = badEdge.find("\ne ") + 1;
  badEdge.insert(badEdge.find('\n', e0), " 0.5x");
  EXPECT_THROW(RoadmapGraph::deserialize(signedText(badEdge)), canny::Error);
}

TEST(LineCheck, SegmentThroughDiscIsRefutedAndBesideItProven) {
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1);
  EXPECT_EQ(segmentInSet(*t.set, Eigen::Vector2d(0.1, 0.5), Eigen::Vector2d(0.9, 0.5)), Certainty::Refuted);
  EXPECT_EQ(segmentInSet(*t.set, Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(0.9, 0.1)), Certainty::Proven);
  LineResult r = analyzeLine(*t.set, Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(1.0, 0.5));
  ASSERT_EQ(r.free.size(), 2u);
  EXPECT_NEAR(r.free[0].t1, 0.3, 1e-12);
  EXPECT_NEAR(r.free[1].t0, 0.7, 1e-12);
}

// A group of three leaves along y = 0.5: two discs (free inside them) and a
// leaf that has roots but is never the group's maximum there. The free runs
// are the discs' chords, named by the discs' leaves; two identical leaves
// (no single dominant one) still give proven-free runs named by one of them.
TEST(LineCheck, GroupRunsAreNamedByTheLeafThatIsTheMaximum) {
  Polynomial A = ballInside(Eigen::Vector2d(0.3, 0.5), 0.15), B = ballInside(Eigen::Vector2d(0.7, 0.5), 0.1);
  Polynomial C = ballInside(Eigen::Vector2d(0.3, 0.5), 0.01);  // roots at x = 0.29, 0.31, inside A's chord
  auto set = std::make_shared<PolynomialSet>("three_leaves", std::vector<Interval>{Interval(0, 1), Interval(0, 1)},
                                             std::vector<std::vector<Polynomial>>{{A, B, C}});
  LineResult r = analyzeLine(*set, Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(1.0, 0.5));
  ASSERT_EQ(r.free.size(), 2u);
  EXPECT_NEAR(r.free[0].t0, 0.15, 1e-12);
  EXPECT_NEAR(r.free[0].t1, 0.45, 1e-12);
  EXPECT_NEAR(r.free[1].t0, 0.6, 1e-12);
  EXPECT_NEAR(r.free[1].t1, 0.8, 1e-12);
  EXPECT_EQ(r.free[0].leaf0, (LeafId{0, 0}));
  EXPECT_EQ(r.free[0].leaf1, (LeafId{0, 0}));
  EXPECT_EQ(r.free[1].leaf0, (LeafId{0, 1}));
  EXPECT_EQ(r.free[1].leaf1, (LeafId{0, 1}));
  // Dense oracle: every sampled point of a free run is in S, and every point
  // outside the runs (away from their ends) is not.
  for (int k = 0; k <= 10000; ++k) {
    const double t = k / 10000.0, x[2] = {t, 0.5};
    const double v = std::max({set->value(0, 0, x), set->value(0, 1, x), set->value(0, 2, x)});
    bool inRun = false, nearEnd = false;
    for (const auto& f : r.free) {
      inRun = inRun || (t >= f.t0 && t <= f.t1);
      nearEnd = nearEnd || std::abs(t - f.t0) < 1e-9 || std::abs(t - f.t1) < 1e-9;
    }
    if (!nearEnd) {
      EXPECT_EQ(inRun, v > 0) << "t = " << t;
    }
  }
  auto twins = std::make_shared<PolynomialSet>("twins", std::vector<Interval>{Interval(0, 1), Interval(0, 1)},
                                               std::vector<std::vector<Polynomial>>{{A, A}});
  LineResult w = analyzeLine(*twins, Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(1.0, 0.5));
  ASSERT_EQ(w.free.size(), 1u);
  EXPECT_NEAR(w.free[0].t0, 0.15, 1e-12);
  EXPECT_NEAR(w.free[0].t1, 0.45, 1e-12);
  EXPECT_EQ(w.free[0].leaf0.group, 0);
  EXPECT_EQ(w.free[0].leaf1.group, 0);
}

// Many groups along one segment: overlapping discs, each its own group. The
// groups after one that proves a run negative are analysed only where the
// segment is still alive; the runs must still be exactly where rho says, on
// random segments, checked by dense sampling (a run left out of the later
// groups' analysis without being blocked would show up here as a free run
// through a disc).
TEST(LineCheck, RunsAgreeWithDenseSamplingAmongOverlappingGroups) {
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.3, 0.5, 0.15), Eigen::Vector3d(0.42, 0.5, 0.12),
                               Eigen::Vector3d(0.55, 0.45, 0.1), Eigen::Vector3d(0.7, 0.6, 0.15),
                               Eigen::Vector3d(0.2, 0.3, 0.1), Eigen::Vector3d(0.8, 0.25, 0.12)},
                              1);
  std::srand(7);
  auto uniform = [] { return std::rand() / static_cast<double>(RAND_MAX); };
  int blockedRuns = 0, freeRuns = 0;
  for (int line = 0; line < 60; ++line) {
    const Eigen::Vector2d p0(uniform(), uniform()), p1(uniform(), uniform());
    LineResult r = analyzeLine(*t.set, p0, p1);
    for (const auto& u : r.undecided) EXPECT_LT(u.second - u.first, 1e-6) << "line " << line;  // root enclosures only
    blockedRuns += static_cast<int>(r.blocked.size());
    freeRuns += static_cast<int>(r.free.size());
    for (int k = 0; k <= 4000; ++k) {
      const double s = k / 4000.0;
      const Eigen::VectorXd x = p0 + s * (p1 - p0);
      const double rho = rhoAt(*t.set, x);
      bool inFree = false, inBlocked = false, nearEnd = false;
      for (const auto& f : r.free) {
        inFree = inFree || (s >= f.t0 && s <= f.t1);
        nearEnd = nearEnd || std::abs(s - f.t0) < 1e-9 || std::abs(s - f.t1) < 1e-9;
      }
      for (const auto& b : r.blocked) inBlocked = inBlocked || (s >= b.first && s <= b.second);
      if (nearEnd || std::abs(rho) < 1e-9) continue;
      EXPECT_EQ(inFree, rho > 0) << "line " << line << " s = " << s << " rho = " << rho;
      EXPECT_EQ(inBlocked, rho < 0) << "line " << line << " s = " << s << " rho = " << rho;
    }
  }
  // The segments cross discs and their overlaps, and free space.
  EXPECT_GT(blockedRuns, 20);
  EXPECT_GT(freeRuns, 40);
}

// Enclosures that are valid but irregular, as the C-space constraints' are
// near a contact: a point's is 1e-14 wider than it need be, and so is half
// of the boxes' (by a hash of the box).
class IrregularSet : public PolynomialSet {
public:
  using PolynomialSet::PolynomialSet;
  Interval bound(int group, int leaf, const Interval* box) const override {
    const Interval b = PolynomialSet::bound(group, leaf, box);
    const double lo = box[0].lo(), hi = box[0].hi();
    std::uint64_t u, v;
    std::memcpy(&u, &lo, sizeof u);
    std::memcpy(&v, &hi, sizeof v);
    std::uint64_t h = (u * 0x9E3779B97F4A7C15ull) ^ (v * 0xC2B2AE3D27D4EB4Full);
    h ^= h >> 29;
    return (lo == hi || h % 2 == 0) ? Interval(b.lo() - 1e-14, b.hi() + 1e-14) : b;
  }
};

// A monotone leaf, slope -1e-6, whose sign no enclosure proves within 1e-8
// of its root, and some do there. Bisecting that zone gives proven pieces of
// one sign between undecided ones; each was a separate free run, a fragment
// of the roadmap. The leaf is monotone, so a proven sign holds on the whole
// side of the root it is on: the line is one free run, one root enclosure
// and one blocked run.
TEST(LineCheck, RootOfAMonotoneLeafEndsOneRunWhateverTheEnclosures) {
  const double y = 0.3, c = 0.6180339887;
  Polynomial X = Polynomial::coordinate(2, 0);
  Polynomial f = (Polynomial::constant(2, c) - X) * 1e-6;
  auto irregular = [](const Polynomial& leaf) {
    return std::make_shared<IrregularSet>("irregular", std::vector<Interval>{Interval(0, 1), Interval(0, 1)},
                                          std::vector<std::vector<Polynomial>>{{leaf}});
  };
  // Falling (free, the root, blocked) and rising (blocked, the root, free):
  // three runs that meet end to end, the root's enclosure about c.
  for (const double slope : {1.0, -1.0}) {
    auto set = irregular(f * slope);
    LineResult r = analyzeLine(*set, Eigen::Vector2d(0.0, y), Eigen::Vector2d(1.0, y));
    ASSERT_EQ(r.free.size(), 1u);
    ASSERT_EQ(r.blocked.size(), 1u);
    ASSERT_EQ(r.undecided.size(), 1u);
    const std::pair<double, double> freeRun{r.free[0].t0, r.free[0].t1}, root = r.undecided[0];
    const std::pair<double, double> first = slope > 0 ? freeRun : r.blocked[0], last = slope > 0 ? r.blocked[0] : freeRun;
    EXPECT_EQ(first.first, 0.0);
    EXPECT_EQ(first.second, root.first);
    EXPECT_EQ(root.second, last.first);
    EXPECT_EQ(last.second, 1.0);
    EXPECT_LE(root.first, c);  // the enclosure holds the root
    EXPECT_GE(root.second, c);
    EXPECT_LT(root.second - root.first, 1e-7);
    EXPECT_EQ(slope > 0 ? r.free[0].leaf1 : r.free[0].leaf0, (LeafId{0, 0}));
  }
  auto set = irregular(f);
  // The same leaf through the analysis' other entry: the segment up to the
  // root is proven, across it refuted.
  EXPECT_EQ(segmentInSet(*set, Eigen::Vector2d(0.1, y), Eigen::Vector2d(c - 1e-6, y)), Certainty::Proven);
  EXPECT_EQ(segmentInSet(*set, Eigen::Vector2d(0.1, y), Eigen::Vector2d(0.9, y)), Certainty::Refuted);
  // A segment that stops short of the root: one free run, nothing else.
  LineResult none = analyzeLine(*set, Eigen::Vector2d(0.0, y), Eigen::Vector2d(0.6, y));
  ASSERT_EQ(none.free.size(), 1u);
  EXPECT_TRUE(none.blocked.empty());
  EXPECT_TRUE(none.undecided.empty());
  EXPECT_EQ(none.free[0].t0, 0.0);
  EXPECT_EQ(none.free[0].t1, 1.0);
}

// Runs that are known already (a plane's localization decided them) are not
// analysed again: with the inner parts of the blocked and free runs given,
// the line's runs are the same as without them, and a known sign that
// contradicts the set shows (the given runs are trusted, not re-derived).
TEST(LineCheck, KnownRunsAreTakenAsGivenAndTheRestIsAnalysed) {
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.3, 0.5, 0.15), Eigen::Vector3d(0.42, 0.5, 0.12),
                               Eigen::Vector3d(0.75, 0.5, 0.1)},
                              1);
  const Eigen::Vector2d p0(0.0, 0.5), p1(1.0, 0.5);
  LineResult plain = analyzeLine(*t.set, p0, p1);
  ASSERT_EQ(plain.free.size(), 3u);  // [0, 0.15], [0.54, 0.65], [0.85, 1]
  std::vector<KnownRun> known;
  for (const auto& f : plain.free) known.push_back({f.t0 + 0.02, f.t1 - 0.02, 1});
  for (const auto& b : plain.blocked) known.push_back({b.first + 0.02, b.second - 0.02, -1});
  std::sort(known.begin(), known.end(), [](const KnownRun& a, const KnownRun& b) { return a.t0 < b.t0; });
  LineResult given = analyzeLine(*t.set, p0, p1, {}, known);
  ASSERT_EQ(given.free.size(), plain.free.size());
  for (size_t i = 0; i < plain.free.size(); ++i) {
    EXPECT_NEAR(given.free[i].t0, plain.free[i].t0, 1e-12);
    EXPECT_NEAR(given.free[i].t1, plain.free[i].t1, 1e-12);
    EXPECT_EQ(given.free[i].leaf0, plain.free[i].leaf0);
    EXPECT_EQ(given.free[i].leaf1, plain.free[i].leaf1);
  }
  // A known blocked run wins over groups that are positive there.
  LineResult closed = analyzeLine(*t.set, p0, p1, {}, {{0.02, 0.1, -1}});
  bool inside = false;
  for (const auto& b : closed.blocked) inside = inside || (b.first <= 0.02 && b.second >= 0.1);
  EXPECT_TRUE(inside);
  for (const auto& f : closed.free) EXPECT_TRUE(f.t1 <= 0.02 || f.t0 >= 0.1) << f.t0 << " " << f.t1;
  // A run inside the first disc given as free is taken as free.
  LineResult wrong = analyzeLine(*t.set, p0, p1, {}, {{0.25, 0.35, 1}});
  bool taken = false;
  for (const auto& f : wrong.free) taken = taken || (f.t0 <= 0.25 && f.t1 >= 0.35);
  EXPECT_TRUE(taken);
}

TEST(Krawczyk, CertifiesCircleLineIntersections) {
  SquareSystem s;
  s.n = 2;
  s.point = [](const double* x, double* F, double* J) {
    F[0] = x[0] * x[0] + x[1] * x[1] - 1;
    F[1] = x[0] - x[1];
    J[0] = 2 * x[0]; J[1] = 2 * x[1]; J[2] = 1; J[3] = -1;
  };
  s.box = [](const Interval* X, Interval* F, Interval* J) {
    F[0] = sqr(X[0]) + sqr(X[1]) - 1.0;
    F[1] = X[0] - X[1];
    J[0] = 2.0 * X[0]; J[1] = 2.0 * X[1]; J[2] = 1.0; J[3] = -1.0;
    return true;
  };
  KrawczykResult r = solveSquareSystem(s, {Interval(-2, 2), Interval(-2, 2)});
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_TRUE(r.undecided.empty());
  for (const auto& root : r.roots) EXPECT_TRUE(root.box[0].contains(std::sqrt(0.5)) || root.box[0].contains(-std::sqrt(0.5)));
}

// A system's early exclusion (SquareSystem::excludes, which stops at the
// first equation whose enclosure excludes 0, values before derivatives) says
// "excluded" exactly where one of the full value enclosures excludes 0, so
// the solver's decisions do not change.
TEST(Krawczyk, EarlyExclusionAgreesWithTheValueEnclosures) {
  TestSet t = figure41Solid();
  AtomEvaluator ev(*t.set);
  const LeafId e{0, 0}, h{1, 0};  // the ellipsoid and the hole
  // Derivatives before values, so that the test order differs from the atoms' order.
  const std::vector<Atom> atoms{Atom{Atom::Partial, e, {}, 2}, Atom{Atom::Value, h, {}, 0}, Atom{Atom::Value, e, {}, 0}};
  const auto& B = t.set->box();
  std::srand(7);
  auto uniform = [] { return static_cast<double>(std::rand()) / RAND_MAX; };
  int excluded = 0, kept = 0, byDerivative = 0;
  for (int k = 0; k < 4000; ++k) {
    std::vector<Interval> X(3);
    const double w = std::pow(10.0, -3.0 * uniform());
    for (int i = 0; i < 3; ++i) {
      const double lo = B[i].lo() + uniform() * B[i].width() * (1 - w);
      X[i] = Interval(lo, lo + w * B[i].width());
    }
    // Separate systems: neither finds the other's enclosures in its memory.
    const SquareSystem early = ev.system(atoms), full = ev.system(atoms);
    ASSERT_TRUE(early.excludes);
    const bool says = early.excludes(X.data());
    std::vector<Interval> F(3);
    full.values(X.data(), F.data());
    const bool any = !F[0].containsZero() || !F[1].containsZero() || !F[2].containsZero();
    ASSERT_EQ(says, any) << k;
    (any ? excluded : kept) += 1;
    byDerivative += !F[0].containsZero() && F[1].containsZero() && F[2].containsZero();
  }
  EXPECT_GT(excluded, 100);
  EXPECT_GT(kept, 100);
  EXPECT_GT(byDerivative, 10);  // boxes only the derivative excludes (the last one tested)
}

// Where a slice passes just beside a fold of a curve (the leftmost point of
// a circle), its two crossings are close and Newton at fixed x1 contracts by
// about half per step from between them: the crossing is found with
// patience, and refused when it would move farther than allowed.
TEST(CurveTracer, CrossingBesideAFoldIsFoundWithPatience) {
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1);
  AtomEvaluator ev(*t.set);
  CurveSpec curve;
  curve.kind = CurveKind::Boundary2D;
  for (int g = 0; g < t.set->numGroups(); ++g)
    for (int l = 0; l < t.set->numLeaves(g); ++l) {
      const double at[2] = {0.3, 0.5};
      if (std::fabs(t.set->value(g, l, at)) < 1e-12) curve.leaves = {LeafId{g, l}};
    }
  ASSERT_EQ(curve.leaves.size(), 1u);
  const double c = 0.3 + 1e-8, half = std::sqrt(0.04 - 0.2 * 0.2 + 2 * 0.2 * 1e-8 - 1e-16);  // roots 0.5 +- half
  Eigen::VectorXd x(2);
  x << c, 0.5 + 1e-6;
  ASSERT_TRUE(correctAtFixedX1(ev, curve, x, 0.01));
  EXPECT_EQ(x[0], c);
  EXPECT_NEAR(std::fabs(x[1] - 0.5), half, 1e-9);
  x << c, 0.5 + 1e-6;
  EXPECT_FALSE(correctAtFixedX1(ev, curve, x, 1e-3));  // its first step moves 2e-3
}

// A curve nearly parallel to the slice line (g = 3 x1^2 + 2 x1 - 0.87 +
// 1e-5 x2, slope 1e-5 against x2): the rounding noise of g, divided by
// dg/dx2 = 1e-5, keeps Newton's steps near 1e-11 without contracting. That
// is convergence at the noise floor, not a sign of another branch: the
// crossing is found, on the curve to the residual tolerance.
TEST(CurveTracer, CrossingOfACurveNearlyParallelToTheSliceConvergesAtTheNoiseFloor) {
  Polynomial g(2);
  g.add(3.0, {2, 0});
  g.add(2.0, {1, 0});
  g.add(-0.87, {0, 0});
  g.add(1e-5, {0, 1});
  auto set = std::make_shared<PolynomialSet>("slanted", std::vector<canny::algebra::Interval>{{0.0, 1.0}, {0.0, 1.0}},
                                             std::vector<std::vector<Polynomial>>{{g}});
  AtomEvaluator ev(*set);
  CurveSpec curve;
  curve.kind = CurveKind::Boundary2D;
  curve.leaves = {LeafId{0, 0}};
  int found = 0;
  for (int k = 0; k < 20; ++k) {
    const double x2 = 0.05 + 0.045 * k;
    // x1 on the curve at x2 (the positive root of 3 x1^2 + 2 x1 - (0.87 - 1e-5 x2)).
    const double c = (-2.0 + std::sqrt(4.0 + 12.0 * (0.87 - 1e-5 * x2))) / 6.0;
    Eigen::VectorXd x(2);
    x << c, x2 + 0.01;
    if (!correctAtFixedX1(ev, curve, x, 0.1)) continue;
    ++found;
    EXPECT_EQ(x[0], c);
    EXPECT_NEAR(x[1], x2, 1e-6);
    EXPECT_LT(std::fabs(set->value(0, 0, x.data())), 1e-12);
  }
  EXPECT_EQ(found, 20);
  // Off by 1e-3 in x1, the crossing is about 400 away in x2: refused.
  Eigen::VectorXd far(2);
  far << (-2.0 + std::sqrt(4.0 + 12.0 * 0.87)) / 6.0 + 1e-3, 0.5;
  EXPECT_FALSE(correctAtFixedX1(ev, curve, far, 0.1));
}

namespace {
// G = y3^3 + y1 y3 + y2 (the Whitney cusp), G >= 0 on a box around the origin.
// Its silhouette {G = 0, d3 G = 3 y3^2 + y1 = 0} is (-3 s^2, 2 s^3, s): the
// tangent is vertical at s = 0 (d33 G = 6 y3 = 0), a fold, where pi1 on the
// silhouette turns back. With `rotated`, the set is G(Q x) for the roadmap's
// generic rotation Q (y = Q x), so that the build sees the cusp itself. The
// box is not symmetric, so no bisection splits at the fold.
template <class Set>
std::shared_ptr<Set> cuspSet(bool rotated) {
  const Eigen::MatrixXd Q = rotated ? genericRotation(3, BuildOptions().seed) : Eigen::MatrixXd::Identity(3, 3);
  std::vector<Polynomial> y;
  for (int i = 0; i < 3; ++i) {
    Polynomial yi = Polynomial::constant(3, 0.0);
    for (int k = 0; k < 3; ++k) yi = yi + Polynomial::coordinate(3, k) * Q(i, k);
    y.push_back(yi);
  }
  return std::make_shared<Set>("cusp", std::vector<Interval>{Interval(-0.7, 0.6), Interval(-0.5, 0.55),
                                                             Interval(-0.45, 0.5)},
                               std::vector<std::vector<Polynomial>>{{y[2] * y[2] * y[2] + y[0] * y[2] + y[1]}});
}

// The same set, presented without third derivatives.
class WithoutThird : public PolynomialSet {
public:
  using PolynomialSet::PolynomialSet;
  bool providesThirdBounds() const override { return false; }
};

EventSpec foldSystem(const canny::constraints::MinMaxSet& set) {
  for (const auto& e : eventSystems(3, {{LeafId{0, 0}}}, &set))
    if (e.kind == EventKind::Fold) return e;
  ADD_FAILURE() << "no fold system";
  return {};
}
}  // namespace

// The fold system's Jacobian holds third derivatives: with them its root is
// proven (one box, at the origin); without them it can only be excluded.
TEST(FoldEvents, TheCuspsFoldIsProvenWithThirdDerivatives) {
  auto set = cuspSet<PolynomialSet>(false);
  const EventSpec fold = foldSystem(*set);
  EXPECT_FALSE(fold.exclusionOnly);
  AtomEvaluator ev(*set);
  KrawczykResult r = solveSquareSystem(ev.system(fold.atoms), set->box());
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_TRUE(r.undecided.empty());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.roots[0].box[i].contains(0.0)) << i;

  auto bare = cuspSet<WithoutThird>(false);
  const EventSpec blind = foldSystem(*bare);
  EXPECT_TRUE(blind.exclusionOnly);
  AtomEvaluator ev2(*bare);
  KrawczykOptions ko;
  ko.maxBoxes = 2000;
  KrawczykResult r2 = solveSquareSystem(ev2.system(blind.atoms), bare->box(), ko);
  EXPECT_TRUE(r2.roots.empty());
  EXPECT_FALSE(r2.undecided.empty());
}

// The roadmap of the cusp's set, given in the frame the build rotates to:
// its fold is a proven event, so the build is certified, with the flood
// fill's one component; without third derivatives it is not.
TEST(FoldEvents, TheCuspsRoadmapIsCertifiedThroughItsFold) {
  auto set = cuspSet<PolynomialSet>(true);
  auto rm = Roadmap::build(set);
  EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
  EXPECT_EQ(rm->numComponents(), floodFillComponents(*set, 30));
  EXPECT_EQ(rm->numComponents(), 1);
  int folds = 0;
  for (const auto& nd : rm->graph().nodes()) folds += nd.label.rfind("fold:", 0) == 0 && nd.certainty == Certainty::Proven;
  EXPECT_GE(folds, 1);
  auto bare = Roadmap::build(cuspSet<WithoutThird>(true));
  EXPECT_FALSE(bare->certified());
  EXPECT_NE(bare->stats().firstUndecided().find("fold"), std::string::npos) << bare->stats().firstUndecided();
}

namespace {
// A polynomial set whose leaves do not depend on x1, and which says so.
class FlatInX1 : public PolynomialSet {
public:
  using PolynomialSet::PolynomialSet;
  bool pieceFlatDirection(int, int, Interval* dir) const override {
    dir[0] = Interval(1.0);
    dir[1] = dir[2] = Interval(0.0);
    return true;
  }
};

template <class Set>
std::shared_ptr<Set> cylinderOver(const Polynomial& g) {
  return std::make_shared<Set>("cylinder", std::vector<Interval>{Interval(-1, 1), Interval(-0.9, 1.1), Interval(-1.05, 0.95)},
                               std::vector<std::vector<Polynomial>>{{g}});
}
}  // namespace

// A piece constant along a direction across the slices: its critical and
// fold systems are decided in one slice. Over the curve x2 = x3^3 + x3^2 - 0.1
// the silhouette (d3 g = 0) has two points per slice, neither an inflection
// nor a critical point: no solution of either system. Over x2 = x3^3 the
// silhouette point is the curve's inflection (a line of fold solutions, with a
// singular slice system): not decided, so the builder solves as before.
TEST(FlatPieces, SilhouetteDecidedInOneSlice) {
  const Polynomial x2 = Polynomial::coordinate(3, 1), x3 = Polynomial::coordinate(3, 2);
  KrawczykOptions ko;
  auto generic = std::make_shared<RotatedSet>(cylinderOver<FlatInX1>(x2 - x3 * x3 * x3 - x3 * x3 + Polynomial::constant(3, 0.1)),
                                              Eigen::MatrixXd::Identity(3, 3));
  ASSERT_TRUE(flatAcrossSlices(*generic, {0, 0}));
  const FlatSilhouette a = flatSilhouette(generic, {0, 0}, ko);
  EXPECT_TRUE(a.decided);
  EXPECT_TRUE(a.noCritical);
  EXPECT_TRUE(a.noFold);
  EXPECT_EQ(a.roots, 2);
  auto inflected = std::make_shared<RotatedSet>(cylinderOver<FlatInX1>(x2 - x3 * x3 * x3), Eigen::MatrixXd::Identity(3, 3));
  const FlatSilhouette b = flatSilhouette(inflected, {0, 0}, ko);
  EXPECT_FALSE(b.decided && b.noFold);
}

// The build decides those systems in one slice (counted) and gives a graph
// of the same size as the build that solves them box by box. (A flat piece's
// systems have solutions only in degenerate cases, such as the inflection
// above, which the slice decision leaves to the box-by-box solve.)
TEST(FlatPieces, BuildIsTheSameWithTheSliceDecision) {
  const Polynomial x2 = Polynomial::coordinate(3, 1), x3 = Polynomial::coordinate(3, 2);
  const Polynomial g = x2 - x3 * x3 * x3 - x3 * x3 + Polynomial::constant(3, 0.1);
  auto withFlat = Roadmap::build(cylinderOver<FlatInX1>(g));
  auto without = Roadmap::build(cylinderOver<PolynomialSet>(g));
  EXPECT_TRUE(withFlat->certified()) << withFlat->stats().firstUndecided();
  EXPECT_TRUE(without->certified()) << without->stats().firstUndecided();
  EXPECT_EQ(withFlat->numComponents(), 1);
  EXPECT_EQ(withFlat->numComponents(), floodFillComponents(*cylinderOver<PolynomialSet>(g), 30));
  EXPECT_EQ(withFlat->graph().nodes().size(), without->graph().nodes().size());
  EXPECT_EQ(withFlat->graph().edges().size(), without->graph().edges().size());
  EXPECT_EQ(withFlat->stats().flatSystems, 2);  // its piece's critical and fold systems
  EXPECT_EQ(without->stats().flatSystems, 0);
}

// A coordinate whose range reaches close to the chart's pole (a tan-half
// joint limited to +-3.1415 rad: |u| = 21590) is refused at once, not
// rounded outward step by step.
TEST(QuarterAngleSet, RefusesRangesReachingThePole) {
  const Interval wide(-21590.0, 21590.0), usual(-14.1, 14.1);
  EXPECT_FALSE(QuarterAngleSet::chartable(wide));
  EXPECT_TRUE(QuarterAngleSet::chartable(usual));
  auto set = std::make_shared<PolynomialSet>("wide", std::vector<Interval>{wide, usual},
                                             std::vector<std::vector<Polynomial>>{{Polynomial::coordinate(2, 1)}});
  EXPECT_THROW(QuarterAngleSet(set, {true, false}), std::exception);
  QuarterAngleSet q(set, {false, true});
  EXPECT_TRUE(q.chart().value(q.box()[1]).contains(usual));
  EXPECT_LT(q.box()[1].hi(), 0.94);
}
