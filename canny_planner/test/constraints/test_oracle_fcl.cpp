// Oracle agreement (issue 3 acceptance): the wedge-form overlap predicate
// against FCL on the same convex pieces, the disjunctive form against the
// wedge form, and sign(rho) against overlap, on random configurations of
// five robots among eleven obstacles (including a mesh and an octree).
// Default count: 1500 configurations per robot; CANNY_FULL=1 runs 100000
// (see docs/cspace.md).
#include <cstdlib>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "canny_planner/constraints/disjunctive_form.h"
#include "canny_planner/geometry/scene_loader.h"
#include "oracle_scene.h"

using namespace canny;
using namespace canny::constraints;

namespace {

int configCount() {
  const char* full = std::getenv("CANNY_FULL");
  return (full && std::string(full) == "1") ? 100000 : 1500;
}

/// FCL's signed distance of two placed convex pieces (negative: penetration depth).
double fclSignedDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd creq;
  creq.enable_contact = true;
  creq.num_max_contacts = 1;
  fcl::CollisionResultd cres;
  fcl::collide(&a, &b, creq, cres);
  if (cres.isCollision()) {
    const double depth = cres.numContacts() ? cres.getContact(0).penetration_depth : 0.0;
    return -std::fabs(depth);
  }
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;
  fcl::distance(&a, &b, dreq, dres);
  return dres.min_distance;
}

struct Stats {
  long compared = 0, skipped = 0, collisions = 0, disjunctiveUndecided = 0, configsFree = 0;
};

} // namespace

class Oracle : public ::testing::TestWithParam<const char*> {};

TEST_P(Oracle, WedgeFormAgreesWithFclAndDisjunctiveForm) {
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(name);
  auto scene = fixtures::oracleScene(name, 42);
  ASSERT_GE(scene.obstacles.size(), 10u);
  auto con = Constraints::build(cs, scene);
  ASSERT_GT(con->numGroups(), 0);
  // FCL objects on the very same convex pieces.
  std::vector<std::shared_ptr<fcl::Convex<double>>> robotGeom, obstacleGeom;
  for (const auto& rp : con->robotPieces()) robotGeom.push_back(fixtures::toFcl(rp.shape));
  for (const auto& op : con->obstaclePieces()) obstacleGeom.push_back(fixtures::toFcl(op.shape));

  std::mt19937 rng(1234);
  EvaluationWorkspace ws;
  Stats st;
  const int n = configCount();
  for (int it = 0; it < n; ++it) {
    const auto x = fixtures::randomCoordinates(*cs, rng);
    std::vector<cspace::HTransform<double>> X;
    cs->bodyTransformsAt(x.data(), X);
    bool fclFreeAll = true, decidedAll = true;
    double fclLeast = std::numeric_limits<double>::infinity();  // over the pairs FCL measured
    for (int g = 0; g < con->numGroups(); ++g) {
      const PairSpec& p = con->pairs()[g];
      PlacedPiece P, Q;
      con->placePair(g, x.data(), P, Q);
      // Cheap reject on vertex boxes, then the full comparison.
      Eigen::Vector3d plo = P.vertices[0], phi = plo, qlo = Q.vertices[0], qhi = qlo;
      for (const auto& v : P.vertices) plo = plo.cwiseMin(v), phi = phi.cwiseMax(v);
      for (const auto& v : Q.vertices) qlo = qlo.cwiseMin(v), qhi = qhi.cwiseMax(v);
      const double margin = 1e-3;
      const bool boxesApart = ((phi.array() + margin < qlo.array()) || (qhi.array() + margin < plo.array())).any();
      WedgeWorkspace w;
      if (boxesApart) {
        EXPECT_TRUE(pairSeparated(P, Q, w)) << name << " pair " << g << " config " << it;
        continue;
      }
      const double rhoPair = pairValue(P, Q, w);
      EXPECT_EQ(rhoPair > 0, pairSeparated(P, Q, w));
      fcl::CollisionObjectd a(robotGeom[p.robotPiece], fixtures::toFclPose(X[con->robotPieces()[p.robotPiece].body]));
      fcl::CollisionObjectd b(p.self ? robotGeom[p.other] : obstacleGeom[p.other],
                              p.self ? fixtures::toFclPose(X[con->robotPieces()[p.other].body])
                                     : fcl::Transform3d::Identity());
      const double sd = fclSignedDistance(a, b);
      fclLeast = std::min(fclLeast, sd);
      if (sd < 0) fclFreeAll = false;
      if (std::fabs(sd) <= 1e-6) {
        ++st.skipped;
        decidedAll = false;
        continue;
      }
      ++st.compared;
      if (sd < 0) ++st.collisions;
      EXPECT_EQ(rhoPair > 0, sd > 0) << name << " pair " << con->leafName(g, 0) << " config " << it
                                     << " rho " << rhoPair << " fcl " << sd;
      const Certainty dj = overlapDisjunctive(P, Q);
      if (dj == Certainty::Undecided) {
        ++st.disjunctiveUndecided;
      } else {
        EXPECT_EQ(dj == Certainty::Refuted, rhoPair > 0) << name << " pair " << g << " config " << it;
      }
    }
    // A configuration proven free (the broad phase's groups certified, the
    // others skipped) is free for FCL too, within its accuracy: every
    // configuration, not only those FCL decides.
    if (con->provenFree(x)) {
      EXPECT_GT(fclLeast, -1e-6) << name << " config " << it;
    }
    const bool fast = con->isFree(x.data(), ws);
    if (decidedAll) {
      EXPECT_EQ(fast, fclFreeAll) << name << " config " << it;
    }
    if (fast) ++st.configsFree;
    if (it % 50 == 0) {
      const Evaluation ev = con->evaluate(x);
      EXPECT_EQ(ev.free, fast);
      EXPECT_EQ(ev.rho > 0, fast);
      EXPECT_FALSE(ev.critical.empty());
      if (ev.certainty != Certainty::Undecided) {
        EXPECT_EQ(ev.certainty == Certainty::Proven, fast);
      }
      // The validation's quick test proves exactly what evaluate() proves.
      EXPECT_EQ(con->provenFree(x), ev.certainty == Certainty::Proven) << name << " config " << it;
    }
  }
  // The scenes must exercise both answers, and the disjunctive form must
  // decide nearly everywhere in these non-degenerate scenes.
  EXPECT_GT(st.collisions, 0) << name;
  EXPECT_GT(st.configsFree, 0) << name;
  EXPECT_LE(st.disjunctiveUndecided * 100, st.compared) << name;
  std::printf("[oracle] %s: configs %d, free %ld, pairs compared %ld (colliding %ld), skipped |d|<=1e-6 %ld, "
              "disjunctive undecided %ld\n",
              name.c_str(), n, st.configsFree, st.compared, st.collisions, st.skipped, st.disjunctiveUndecided);
}

// A witness of overlap over a box (Constraints::provenOverlap) holds at
// every configuration of the box: FCL finds the pair colliding at the box's
// centre and, where the coordinates have no equality, at points through it.
TEST_P(Oracle, WitnessOfOverlapHoldsForFcl) {
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(name);
  auto scene = fixtures::oracleScene(name, 42);
  auto con = Constraints::build(cs, scene);
  std::vector<std::shared_ptr<fcl::Convex<double>>> robotGeom, obstacleGeom;
  for (const auto& rp : con->robotPieces()) robotGeom.push_back(fixtures::toFcl(rp.shape));
  for (const auto& op : con->obstaclePieces()) obstacleGeom.push_back(fixtures::toFcl(op.shape));
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int n = con->dimension();
  long witnessed = 0, checked = 0;
  for (int it = 0; it < configCount() / 3; ++it) {
    const auto x = fixtures::randomCoordinates(*cs, rng);
    const double w = it % 2 ? 0.002 : 0.02;
    std::vector<algebra::Interval> box(n);
    for (int i = 0; i < n; ++i) {
      const auto& b = con->box()[i];
      box[i] = algebra::Interval(std::max(b.lo(), x[i] - w), std::min(b.hi(), x[i] + w));
    }
    // Points of the box on the manifold: sampled in the box, the circles and
    // quaternions normalized, kept where they stay in the box.
    std::vector<std::vector<double>> points{x};
    for (int k = 0; k < 20 && points.size() < 5; ++k) {
      std::vector<double> y(n);
      for (int i = 0; i < n; ++i) y[i] = box[i].lo() + (box[i].hi() - box[i].lo()) * U(rng);
      for (int e = 0; e < cs->numEqualities(); ++e) {
        double r = 0.0;
        for (int i : cs->equalityCoordinates(e)) r += y[i] * y[i];
        for (int i : cs->equalityCoordinates(e)) y[i] /= std::sqrt(r);
      }
      bool inBox = true;
      for (int i = 0; i < n; ++i) inBox = inBox && box[i].contains(y[i]);
      if (inBox) points.push_back(y);
    }
    for (int g = 0; g < con->numGroups(); ++g) {
      if (!con->provenOverlap(g, box.data())) continue;
      ++witnessed;
      const PairSpec& p = con->pairs()[g];
      ASSERT_FALSE(p.self);
      for (const auto& y : points) {
        std::vector<cspace::HTransform<double>> X;
        cs->bodyTransformsAt(y.data(), X);
        fcl::CollisionObjectd a(robotGeom[p.robotPiece], fixtures::toFclPose(X[con->robotPieces()[p.robotPiece].body]));
        fcl::CollisionObjectd b(obstacleGeom[p.other], fcl::Transform3d::Identity());
        EXPECT_LE(fclSignedDistance(a, b), 0.0) << name << " " << con->leafName(g, 0) << " config " << it;
        ++checked;
      }
    }
  }
  std::printf("[oracle] %s: witnessed overlaps %ld, FCL checks %ld\n", name.c_str(), witnessed, checked);
  if (name == "se2_polygon" || name == "planar_2r") {
    EXPECT_GT(witnessed, 0) << name;
  }
}

// A chord of the robot across a thin wall: the pentagon (x from -0.2 to 0.25
// about its centre at theta = 0) over boxes of configurations around a wall
// 0.02 thick at x = 0. Across a box 0.06 wide in x every point of the robot
// moves 0.06, more than the wall is thick, so no point stays inside it:
// only a chord proves the overlap. FCL confirms it at points of the box; a
// box where the robot clears the wall at some configurations is not proven.
TEST(Witness, ChordOfARobotAcrossAThinWall) {
  auto cs = fixtures::loadSpace("se2_polygon");
  const geometry::Scene scene = geometry::loadSceneString(R"(
frame: world
objects:
  - {id: wall, type: box, dimensions: [0.02, 2.0, 0.3], position: [0.0, 0.0, 0.15]}
)", ".", "thin_wall");
  auto con = Constraints::build(cs, scene);
  ASSERT_EQ(con->numGroups(), 1);
  auto robotGeom = fixtures::toFcl(con->robotPieces()[0].shape);
  auto wallGeom = fixtures::toFcl(con->obstaclePieces()[0].shape);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  // The coordinate box of joint values x in [x0, x1], |y| <= 0.01, |theta| <= 0.05, and points of it.
  auto proven = [&](double x0, double x1, bool expectOverlap) {
    std::vector<std::vector<double>> points;
    for (int k = 0; k < 200; ++k) {
      const double th = k == 0 ? 0.0 : -0.05 + 0.1 * U(rng);
      points.push_back(cs->toCoordinates({x0 + (x1 - x0) * U(rng), -0.01 + 0.02 * U(rng), th}));
    }
    for (double x : {x0, x1})
      for (double y : {-0.01, 0.01})
        for (double th : {-0.05, 0.05}) points.push_back(cs->toCoordinates({x, y, th}));
    const int n = con->dimension();
    std::vector<algebra::Interval> box(n);
    for (int i = 0; i < n; ++i) {
      double lo = points[0][i], hi = lo;
      for (const auto& q : points) lo = std::min(lo, q[i]), hi = std::max(hi, q[i]);
      box[i] = algebra::Interval(lo, hi);
    }
    const bool overlap = con->provenOverlap(0, box.data());
    EXPECT_EQ(overlap, expectOverlap) << "x in [" << x0 << ", " << x1 << "]";
    if (!overlap) return;
    for (const auto& q : points) {
      std::vector<cspace::HTransform<double>> X;
      cs->bodyTransformsAt(q.data(), X);
      fcl::CollisionObjectd a(robotGeom, fixtures::toFclPose(X[con->robotPieces()[0].body]));
      fcl::CollisionObjectd b(wallGeom, fcl::Transform3d::Identity());
      EXPECT_LT(fclSignedDistance(a, b), 0.0);
    }
  };
  proven(-0.03, 0.03, true);  // straddling, centred
  proven(0.12, 0.18, true);   // the west vertices beyond the wall, the centre east of it
  proven(0.15, 0.30, false);  // at x = 0.3 the robot clears the wall
  proven(0.5, 0.56, false);   // beside it
}

INSTANTIATE_TEST_SUITE_P(Robots, Oracle,
                         ::testing::Values("planar_2r", "planar_3r", "ur5_like", "free_box", "se2_polygon", "puma3"),
                         [](const auto& info) { return std::string(info.param); });
