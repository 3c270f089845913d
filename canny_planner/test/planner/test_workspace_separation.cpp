// The workspace certificate (workspace_separation.h): a point inside a robot
// piece that the obstacles keep apart. Checked against a flood fill of the
// workspace (points outside every obstacle box, by the boxes' own extents),
// on free bodies, where no other certificate applies, and on the SE(2) robot.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/planner/workspace_separation.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using namespace fixtures;

const std::vector<double> kIdentity{0, 0, 0, 1};

std::vector<double> boxAt(double x, double y, double z, const std::vector<double>& q = kIdentity) {
  return {x, y, z, q[0], q[1], q[2], q[3]};
}

/// Components of the workspace points of a grid outside every obstacle
/// box (the scene's axis-aligned boxes, from their YAML extents), face
/// neighbours: an oracle that shares nothing with the certificate.
struct WorkspaceGrid {
  std::vector<double> lo, hi;
  int n;
  std::vector<int> label;
  int at(const Eigen::Vector3d& p) const {
    int idx = 0;
    for (int k = 0; k < 3; ++k) {
      const int i = static_cast<int>(std::floor((p[k] - lo[k]) / (hi[k] - lo[k]) * n));
      if (i < 0 || i >= n) return -1;
      idx = idx * n + i;
    }
    return label[idx];
  }
};

WorkspaceGrid floodWorkspace(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes,
                             std::vector<double> lo, std::vector<double> hi, int n) {
  WorkspaceGrid g{std::move(lo), std::move(hi), n, std::vector<int>(n * n * n, -1)};
  std::vector<char> free(n * n * n, 1);
  for (int c = 0; c < n * n * n; ++c) {
    const int idx[3] = {c / (n * n), (c / n) % n, c % n};
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = g.lo[k] + (g.hi[k] - g.lo[k]) * (idx[k] + 0.5) / n;
    for (const auto& b : boxes)
      if (((p - b.first).cwiseAbs().array() <= 0.5 * b.second.array()).all()) free[c] = 0;
  }
  int comps = 0;
  for (int s = 0; s < n * n * n; ++s) {
    if (!free[s] || g.label[s] >= 0) continue;
    std::vector<int> stack{s};
    g.label[s] = comps;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      for (int k = 0, stride = n * n; k < 3; ++k, stride /= n)
        for (int step : {-1, 1}) {
          const int i = c / stride % n + step;
          if (i < 0 || i >= n) continue;
          const int nb = c + step * stride;
          if (free[nb] && g.label[nb] < 0) {
            g.label[nb] = comps;
            stack.push_back(nb);
          }
        }
    }
    ++comps;
  }
  return g;
}

// The bench's wall with a hole and sealed cage, boxes as in the YAML file.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> holeAndCage() {
  auto b = [](double x, double y, double z, double dx, double dy, double dz) {
    return std::make_pair(Eigen::Vector3d(x, y, z), Eigen::Vector3d(dx, dy, dz));
  };
  return {b(0, -0.93, 0.75, 0.06, 1.54, 1.9),  b(0, 0.93, 0.75, 0.06, 1.54, 1.9),   b(0, 0, 0.195, 0.06, 0.32, 0.79),
          b(0, 0, 1.305, 0.06, 0.32, 0.79),    b(0.95, 0.95, 0.28, 0.58, 0.58, 0.04), b(0.95, 0.95, 0.82, 0.58, 0.58, 0.04),
          b(0.68, 0.95, 0.55, 0.04, 0.5, 0.5), b(1.22, 0.95, 0.55, 0.04, 0.5, 0.5),  b(0.95, 0.68, 0.55, 0.58, 0.04, 0.5),
          b(0.95, 1.22, 0.55, 0.58, 0.04, 0.5)};
}

// Free box in the bench's scene: from inside the cage to anywhere outside it
// is certified; within the cage, within one side of the wall and through the
// hole nothing is (the workspace joins them), as the flood fill says.
TEST(WorkspaceSeparation, SealedCageOfAFreeBodyAgreesWithAWorkspaceFloodFill) {
  const auto P = loadProblem("free_box.urdf", "bench/free_box_hole.yaml");
  const WorkspaceGrid grid = floodWorkspace(holeAndCage(), {-1.5, -1.5, 0.0}, {1.5, 1.5, 1.5}, 100);
  const WorkspaceSeparator sep(P);
  WorkspaceSeparationOptions wo;
  wo.maxSeconds = 1;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  // Free configurations (the box at a random pose) inside the cage and out of it.
  auto freePose = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
    for (;;) {
      const double a = U(rng), b = U(rng), c = U(rng);
      const std::vector<double> q{std::sqrt(1 - a) * std::sin(2 * M_PI * b), std::sqrt(1 - a) * std::cos(2 * M_PI * b),
                                  std::sqrt(a) * std::sin(2 * M_PI * c), std::sqrt(a) * std::cos(2 * M_PI * c)};
      const auto joints = boxAt(x0 + (x1 - x0) * U(rng), y0 + (y1 - y0) * U(rng), z0 + (z1 - z0) * U(rng), q);
      if (P->evaluate(P->space().toCoordinates(joints)).free) return joints;
    }
  };
  int proven = 0, agreed = 0;
  for (int k = 0; k < 12; ++k) {
    const bool inCage = k % 3 == 0;
    const auto a = inCage ? freePose(0.75, 1.15, 0.75, 1.15, 0.35, 0.75) : freePose(-1.4, -0.2, -1.4, 1.4, 0.1, 1.4);
    const auto b = k % 4 == 1 ? freePose(0.75, 1.15, 0.75, 1.15, 0.35, 0.75) : freePose(0.2, 1.4, -1.4, 0.5, 0.1, 1.4);
    const int la = grid.at(Eigen::Vector3d(a[0], a[1], a[2])), lb = grid.at(Eigen::Vector3d(b[0], b[1], b[2]));
    ASSERT_GE(la, 0);
    ASSERT_GE(lb, 0);
    const auto cut = sep.separate(P->space().toCoordinates(a), P->space().toCoordinates(b), wo);
    SCOPED_TRACE("query " + std::to_string(k));
    if (la == lb) {
      EXPECT_FALSE(cut) << "the flood fill joins them";
    } else {
      ASSERT_TRUE(cut) << "the flood fill separates them";
      EXPECT_EQ(cut->link, "body");
      ++proven;
    }
    ++agreed;
  }
  EXPECT_GE(proven, 3);
  EXPECT_EQ(agreed, 12);
}

// Through the planner: the freeway handle answers a cage query with a
// certified NO_PATH_EXISTS naming the point, where before it could only fail.
TEST(WorkspaceSeparation, ThePlannerCertifiesNoPathForAFreeBody) {
  const auto P = loadProblem("free_box.urdf", "bench/free_box_hole.yaml");
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  const RoadmapHandle h = obtainRoadmap(P, opt);
  ASSERT_TRUE(h.freeways);
  ASSERT_TRUE(h.workspaceSeparator);
  const collision::PathChecker checker(P);
  PlanOptions po;
  po.workspaceSeparationSeconds = 30;
  const PlanResult r = plan(*P, h, checker, boxAt(0.95, 0.95, 0.55), boxAt(-0.8, 0.0, 0.75), po);
  EXPECT_EQ(r.status, PlanStatus::NoPathExists) << r.message;
  EXPECT_TRUE(r.certified);
  EXPECT_NE(r.message.find("certified in the workspace"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("body"), std::string::npos) << r.message;
  // Turned off, the same query is no certificate.
  po.workspaceSeparation = false;
  po.freewaySeconds = 0.2;
  const PlanResult off = plan(*P, h, checker, boxAt(0.95, 0.95, 0.55), boxAt(-0.8, 0.0, 0.75), po);
  EXPECT_NE(off.status, PlanStatus::NoPathExists) << off.message;
  // Through the hole: a path, never a certificate.
  po.workspaceSeparation = true;
  po.freewaySeconds = 5;
  const PlanResult through = plan(*P, h, checker, boxAt(-0.5, 0.0, 0.75), boxAt(0.5, 0.0, 0.75), po);
  EXPECT_NE(through.status, PlanStatus::NoPathExists) << through.message;
}

// The SE(2) pentagon in the maze's sealed room: its centroid cannot leave.
TEST(WorkspaceSeparation, SealedRoomOfThePlanarRobot) {
  const auto P = loadProblem("se2_polygon.urdf", "bench/se2_maze.yaml");
  WorkspaceSeparationOptions wo;
  wo.maxSeconds = 1;
  const auto in = P->space().toCoordinates({1.6, -1.6, 0.3}), out = P->space().toCoordinates({-1.5, 0.0, 2.0});
  const auto corridor = P->space().toCoordinates({-0.5, 1.5, -1.0});
  const auto cut = findWorkspaceSeparation(P, in, out, wo);
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->link, "body");
  EXPECT_FALSE(findWorkspaceSeparation(P, corridor, out, wo));
  EXPECT_THROW(findWorkspaceSeparation(P, {0.0}, out, wo), Error);
}

} // namespace
} // namespace canny::planner
