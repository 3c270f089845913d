// bench_constraints: cost of deciding "is this configuration free?" with the
// wedge-form constraints (Constraints::isFree, our AABB-tree broad phase)
// against FCL's collide on the same convex pieces (FCL's dynamic AABB tree
// for the obstacles, the same self-collision pairs), measured in one run.
// Also counts disagreements between the two over the configurations. The two
// sides alternate on blocks of configurations (same blocks for both).
// Usage: bench_constraints [configs per robot, default 20000] [seed, default 1]
// Prints one JSON object; speed is the ratio ours / FCL (< 1: we are faster).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>

#include "bench_source_dir.h"
#include "../test/constraints/oracle_scene.h"

using namespace canny;

namespace {

struct FclWorld {
  std::vector<std::shared_ptr<fcl::Convex<double>>> robotGeom;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> robotObj, obstacleObj;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

struct CollideData {
  bool hit = false;
};

bool collideCallback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* d = static_cast<CollideData*>(data);
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(a, b, req, res);
  if (res.isCollision()) d->hit = true;
  return d->hit;
}

} // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1u;
  char host[256] = "unknown";
  gethostname(host, sizeof host);
  std::printf("{\"benchmark\": \"bench_constraints\", \"host\": \"%s\", \"configs_per_robot\": %d, \"seed\": %u, \"robots\": [",
              host, n, seed);
  bool firstRobot = true;
  for (const std::string name : {"planar_3r", "default_arm", "ur5_like", "free_box", "se2_polygon", "puma3"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = constraints::Constraints::build(cs, fixtures::oracleScene(name, 42));
    FclWorld w;
    for (const auto& rp : con->robotPieces()) {
      w.robotGeom.push_back(fixtures::toFcl(rp.shape));
      w.robotObj.push_back(std::make_unique<fcl::CollisionObjectd>(w.robotGeom.back()));
    }
    for (const auto& op : con->obstaclePieces()) {
      w.obstacleObj.push_back(std::make_unique<fcl::CollisionObjectd>(fixtures::toFcl(op.shape)));
      w.obstacleObj.back()->computeAABB();
      w.manager.registerObject(w.obstacleObj.back().get());
    }
    w.manager.setup();
    std::mt19937 rng(seed);
    std::vector<std::vector<double>> configs;
    for (int i = 0; i < n; ++i) configs.push_back(fixtures::randomCoordinates(*cs, rng));

    constraints::EvaluationWorkspace ws;
    std::vector<char> ours(n), theirs(n);
    std::vector<cspace::HTransform<double>> X;
    auto fclFree = [&](const double* x) {
      // FCL needs the same forward kinematics; it is part of its cost as of ours.
      cs->bodyTransformsAt(x, X);
      for (size_t k = 0; k < w.robotObj.size(); ++k) {
        w.robotObj[k]->setTransform(fixtures::toFclPose(X[con->robotPieces()[k].body]));
        w.robotObj[k]->computeAABB();
      }
      CollideData d;
      for (size_t k = 0; k < w.robotObj.size() && !d.hit; ++k) {
        if (con->robotPieces()[k].body == 0) continue;
        w.manager.collide(w.robotObj[k].get(), &d, collideCallback);
      }
      for (const auto& p : con->pairs()) {
        if (d.hit) break;
        if (!p.self) continue;
        // What FCL's self-collision broad phase does before the narrow phase.
        if (!w.robotObj[p.robotPiece]->getAABB().overlap(w.robotObj[p.other]->getAABB())) continue;
        collideCallback(w.robotObj[p.robotPiece].get(), w.robotObj[p.other].get(), &d);
      }
      return !d.hit;
    };
    // Both sides take turns on blocks of the same configurations, so that a
    // change of machine load in the run falls on both alike.
    constexpr int kBlock = 250;
    double ourNs = 0.0, fclNs = 0.0;
    for (int b0 = 0; b0 < n; b0 += kBlock) {
      const int b1 = std::min(n, b0 + kBlock);
      auto t0 = std::chrono::steady_clock::now();
      for (int i = b0; i < b1; ++i) ours[i] = con->isFree(configs[i].data(), ws);
      auto t1 = std::chrono::steady_clock::now();
      for (int i = b0; i < b1; ++i) theirs[i] = fclFree(configs[i].data());
      auto t2 = std::chrono::steady_clock::now();
      ourNs += std::chrono::duration<double, std::nano>(t1 - t0).count();
      fclNs += std::chrono::duration<double, std::nano>(t2 - t1).count();
    }
    ourNs /= n;
    fclNs /= n;
    int disagree = 0, freeCount = 0;
    for (int i = 0; i < n; ++i) {
      disagree += ours[i] != theirs[i];
      freeCount += ours[i];
    }
    std::printf("%s{\"robot\": \"%s\", \"dimension\": %d, \"pairs\": %d, \"obstacle_pieces\": %zu, \"free_fraction\": %.4f, "
                "\"ours_ns_per_config\": %.1f, \"fcl_ns_per_config\": %.1f, \"ratio_ours_over_fcl\": %.3f, "
                "\"disagreements\": %d}",
                firstRobot ? "" : ", ", name.c_str(), cs->dimension(), con->numGroups(), con->obstaclePieces().size(),
                static_cast<double>(freeCount) / n, ourNs, fclNs, ourNs / fclNs, disagree);
    firstRobot = false;
    std::fflush(stdout);
  }
  std::printf("], \"command\": \"bench_constraints %d %u\"}\n", n, seed);
  return 0;
}
