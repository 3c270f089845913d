// bench_path_check: exact path checking (collision::PathChecker) against
// FCL on the same robot, scene, convex pieces and segments, in one run.
//   (a) ours: the certified check of the joint-linear segment, as "free or
//       not" (stopAtFirstCollision, what the planner asks) and as the full
//       report (every collision interval); the algebraic (u-linear) segment
//       between the same end points likewise.
//   (b) FCL discrete: 201 joint-linear states per segment (a state every
//       0.5 % of the segment, MoveIt's default resolution), stopping at the
//       first colliding state; FCL's dynamic AABB tree over the obstacles.
//   (c) FCL continuousCollide with conservative advancement (libccd GJK,
//       CCDM_LINEAR: each piece interpolated between its end poses) for
//       every pair, stopping at the first hit.
// Ground truth: the constraints layer's static predicate (Constraints::isFree)
// at s = k * 1e-4 along the path; where a method reports a collision that
// the samples miss, the truth is refined at step 1e-9 around the reported
// point. A miss is a colliding truth reported free; a false positive a free
// truth reported colliding.
// Scenes: 20 seeded random boxes in the robot's reach; segments between
// random collision-free end points, "local" (joint-space length 0.2-1.0,
// as a sampling planner's steps) and "global" (uniform end points).
// Usage: bench_path_check [--quick] [segments per class, default 100] [seed, default 7]
// Prints one JSON object; ratios are ours / FCL on mean time per segment
// (< 1: ours faster).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/continuous_collision.h>

#include "bench_source_dir.h"
#include "../test/collision/path_fixtures.h"
#include "../test/constraints/oracle_scene.h"

using namespace canny;
using Clock = std::chrono::steady_clock;
using Joints = std::vector<double>;

namespace {

constexpr int kObstacles = 20;
constexpr int kDiscreteStates = 201;
constexpr double kTruthStep = 1e-4;

geometry::Scene boxScene(const std::string& robot, unsigned seed) {
  const fixtures::SceneRegion reg = fixtures::regionFor(robot);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  geometry::Scene scene;
  const bool planar = reg.zMax == reg.zMin;
  for (int i = 0; i < kObstacles; ++i) {
    const double r = reg.rMin + (reg.rMax - reg.rMin) * U(rng), a = 2 * M_PI * U(rng);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() =
        Eigen::Vector3d(r * std::cos(a), r * std::sin(a), planar ? 0.165 : reg.zMin + (reg.zMax - reg.zMin) * U(rng));
    X.linear() = reg.tilt ? fixtures::randomQuaternion(rng).toRotationMatrix()
                          : Eigen::AngleAxisd(2 * M_PI * U(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d size(0.04 + 0.16 * U(rng), 0.04 + 0.16 * U(rng), planar ? 0.33 : 0.04 + 0.16 * U(rng));
    geometry::Obstacle ob;
    ob.id = "box" + std::to_string(i);
    ob.pieces.push_back(geometry::transformed(geometry::makeBox(size, ob.id + "/box"), X));
    scene.obstacles.push_back(ob);
  }
  return scene;
}

struct Fcl {
  std::vector<std::shared_ptr<fcl::Convex<double>>> robotGeom, obstacleGeom;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> robotObj, obstacleObj;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

bool collideCallback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* hit = static_cast<bool*>(data);
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(a, b, req, res);
  if (res.isCollision()) *hit = true;
  return *hit;
}

/// Per method: times (us) and the decision per segment.
struct Method {
  std::vector<double> us;
  std::vector<char> colliding;
  std::vector<double> where;  ///< a reported colliding s (for refining the truth), or -1
  long uncertified = 0;
};

struct Stats {
  double median = 0, mean = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  return s;
}

class Bench {
public:
  Bench(const std::string& robot, unsigned seed) : name_(robot), rng_(seed) {
    cons_ = collision::testing::buildFromConfig(robot, boxScene(robot, seed));
    for (const auto& rp : cons_->robotPieces()) {
      fcl_.robotGeom.push_back(fixtures::toFcl(rp.shape));
      fcl_.robotObj.push_back(std::make_unique<fcl::CollisionObjectd>(fcl_.robotGeom.back()));
    }
    for (const auto& op : cons_->obstaclePieces()) {
      fcl_.obstacleGeom.push_back(fixtures::toFcl(op.shape));
      fcl_.obstacleObj.push_back(std::make_unique<fcl::CollisionObjectd>(fcl_.obstacleGeom.back()));
      fcl_.obstacleObj.back()->computeAABB();
      fcl_.manager.registerObject(fcl_.obstacleObj.back().get());
    }
    fcl_.manager.setup();
  }

  const constraints::Constraints& cons() const { return *cons_; }
  std::shared_ptr<const constraints::Constraints> shared() const { return cons_; }

  Joints randomFree() {
    for (int t = 0; t < 100000; ++t) {
      Joints q = collision::testing::randomJointValues(cons_->space(), rng_);
      if (free(cons_->space().toCoordinates(q))) return q;
    }
    throw Error("bench_path_check: no free configuration found for " + name_);
  }

  /// Segments between free end points; local ones are shortened to a
  /// joint-space length in [0.2, 1.0].
  std::vector<std::pair<Joints, Joints>> segments(int n, bool local) {
    std::vector<std::pair<Joints, Joints>> out;
    std::uniform_real_distribution<double> len(0.2, 1.0);
    while (static_cast<int>(out.size()) < n) {
      const Joints q0 = randomFree();
      Joints q1 = randomFree();
      if (local) {
        double d = 0;
        for (size_t i = 0; i < q0.size(); ++i) d += (q1[i] - q0[i]) * (q1[i] - q0[i]);
        d = std::sqrt(d);
        const double t = std::min(1.0, len(rng_) / std::max(d, 1e-12));
        q1 = collision::testing::jointLinearPoint(cons_->space(), q0, q1, t);
        if (!free(cons_->space().toCoordinates(q1))) continue;
      }
      out.push_back({q0, q1});
    }
    return out;
  }

  bool free(const std::vector<double>& c) { return cons_->isFree(c.data(), ws_); }

  /// Coordinates of the joint-linear or algebraic path at s.
  std::vector<double> at(const Joints& q0, const Joints& q1, double s, bool jointLinear) {
    const auto& space = cons_->space();
    if (jointLinear) return space.toCoordinates(collision::testing::jointLinearPoint(space, q0, q1, s));
    return collision::testing::algebraicPoint(space, space.toCoordinates(q0), space.toCoordinates(q1), s);
  }

  /// Dense truth; `hint` >= 0: a reported colliding s where to refine when the samples see nothing.
  bool truth(const Joints& q0, const Joints& q1, bool jointLinear, const std::vector<double>& hints) {
    const int n = static_cast<int>(std::lround(1.0 / kTruthStep));
    for (int i = 0; i <= n; ++i)
      if (!free(at(q0, q1, i * kTruthStep, jointLinear))) return true;
    for (double h : hints) {
      if (h < 0) continue;
      for (int i = -1000; i <= 1000; ++i) {
        const double s = std::min(1.0, std::max(0.0, h + i * 1e-9));
        if (!free(at(q0, q1, s, jointLinear))) return true;
      }
    }
    return false;
  }

  void ours(const collision::PathChecker& checker, const Joints& q0, const Joints& q1,
            collision::Interpolation in, Method& m) {
    const auto t0 = Clock::now();
    const collision::SegmentReport r = checker.checkJointValues(q0, q1, in);
    m.us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    // An uncertified report counts as colliding (what the planner does).
    m.colliding.push_back(r.colliding || !r.certified);
    m.uncertified += !r.certified;
    double w = -1;
    if (r.colliding && !r.contacts.empty()) w = r.contacts.front().s;
    m.where.push_back(w);
  }

  void discrete(const Joints& q0, const Joints& q1, Method& m) {
    const auto& space = cons_->space();
    const auto t0 = Clock::now();
    std::vector<cspace::HTransform<double>> X;
    bool hit = false;
    int state = -1;
    for (int i = 0; i < kDiscreteStates && !hit; ++i) {
      const double s = static_cast<double>(i) / (kDiscreteStates - 1);
      const std::vector<double> c = space.toCoordinates(collision::testing::jointLinearPoint(space, q0, q1, s));
      // FCL needs the same forward kinematics; it is part of its cost as of ours.
      space.bodyTransformsAt(c.data(), X);
      for (size_t k = 0; k < fcl_.robotObj.size(); ++k) {
        fcl_.robotObj[k]->setTransform(fixtures::toFclPose(X[cons_->robotPieces()[k].body]));
        fcl_.robotObj[k]->computeAABB();
      }
      for (size_t k = 0; k < fcl_.robotObj.size() && !hit; ++k) {
        if (cons_->robotPieces()[k].body == 0) continue;
        fcl_.manager.collide(fcl_.robotObj[k].get(), &hit, collideCallback);
      }
      for (const auto& p : cons_->pairs()) {
        if (hit) break;
        if (p.self) collideCallback(fcl_.robotObj[p.robotPiece].get(), fcl_.robotObj[p.other].get(), &hit);
      }
      if (hit) state = i;
    }
    m.us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    m.colliding.push_back(hit);
    m.where.push_back(hit ? static_cast<double>(state) / (kDiscreteStates - 1) : -1);
  }

  void continuous(const Joints& q0, const Joints& q1, Method& m) {
    const auto& space = cons_->space();
    const auto t0 = Clock::now();
    std::vector<cspace::HTransform<double>> X0, X1;
    const std::vector<double> c0 = space.toCoordinates(q0), c1 = space.toCoordinates(q1);
    space.bodyTransformsAt(c0.data(), X0);
    space.bodyTransformsAt(c1.data(), X1);
    fcl::ContinuousCollisionRequestd req(10, 1e-4, fcl::CCDM_LINEAR, fcl::GST_LIBCCD,
                                         fcl::CCDC_CONSERVATIVE_ADVANCEMENT);
    bool hit = false;
    double toc = -1;
    const fcl::Transform3d I = fcl::Transform3d::Identity();
    for (size_t p = 0; p < cons_->pairs().size() && !hit; ++p) {
      const auto& pr = cons_->pairs()[p];
      const int bp = cons_->robotPieces()[pr.robotPiece].body;
      fcl::ContinuousCollisionResultd res;
      if (pr.self) {
        const int bq = cons_->robotPieces()[pr.other].body;
        fcl::continuousCollide(fcl_.robotGeom[pr.robotPiece].get(), fixtures::toFclPose(X0[bp]),
                               fixtures::toFclPose(X1[bp]), fcl_.robotGeom[pr.other].get(),
                               fixtures::toFclPose(X0[bq]), fixtures::toFclPose(X1[bq]), req, res);
      } else {
        fcl::continuousCollide(fcl_.robotGeom[pr.robotPiece].get(), fixtures::toFclPose(X0[bp]),
                               fixtures::toFclPose(X1[bp]), fcl_.obstacleGeom[pr.other].get(), I, I, req, res);
      }
      if (res.is_collide) hit = true, toc = res.time_of_contact;
    }
    m.us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    m.colliding.push_back(hit);
    m.where.push_back(hit ? std::min(1.0, std::max(0.0, toc)) : -1);
  }

private:
  std::string name_;
  std::mt19937 rng_;
  std::shared_ptr<const constraints::Constraints> cons_;
  constraints::EvaluationWorkspace ws_;
  Fcl fcl_;
};

void printMethod(const char* key, const Method& m, const std::vector<char>& truth, bool last) {
  long misses = 0, falsePos = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    misses += truth[i] && !m.colliding[i];
    falsePos += !truth[i] && m.colliding[i];
  }
  const Stats s = stats(m.us);
  std::printf("\"%s\": {\"median_us\": %.1f, \"mean_us\": %.1f, \"misses\": %ld, \"false_positives\": %ld, "
              "\"uncertified\": %ld}%s",
              key, s.median, s.mean, misses, falsePos, m.uncertified, last ? "" : ", ");
}

} // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<const char*> rest;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else rest.push_back(argv[i]);
  }
  const int perClass = !rest.empty() ? std::atoi(rest[0]) : (quick ? 12 : 100);
  const unsigned seed = rest.size() > 1 ? static_cast<unsigned>(std::atoi(rest[1])) : 7u;
  char host[256] = "unknown";
  gethostname(host, sizeof host);
  std::printf("{\"benchmark\": \"bench_path_check\", \"host\": \"%s\", \"quick\": %s, \"seed\": %u, "
              "\"segments_per_class\": %d, \"obstacles\": %d, \"fcl_discrete_states\": %d, \"truth_step\": %g, "
              "\"results\": [",
              host, quick ? "true" : "false", seed, perClass, kObstacles, kDiscreteStates, kTruthStep);
  bool first = true;
  for (const std::string robot : {"ur5_like", "planar_2r", "free_box", "se2_polygon"}) {
    Bench b(robot, seed);
    collision::PathCheckOptions decide;
    decide.stopAtFirstCollision = true;
    const collision::PathChecker fast(b.shared(), decide);
    const collision::PathChecker full(b.shared());
    for (const bool local : {true, false}) {
      const auto segs = b.segments(perClass, local);
      Method jlDecide, jlFull, algDecide, algFull, disc, ccd;
      for (const auto& [q0, q1] : segs) {
        b.ours(fast, q0, q1, collision::Interpolation::JointLinear, jlDecide);
        b.ours(full, q0, q1, collision::Interpolation::JointLinear, jlFull);
        b.ours(fast, q0, q1, collision::Interpolation::Algebraic, algDecide);
        b.ours(full, q0, q1, collision::Interpolation::Algebraic, algFull);
        b.discrete(q0, q1, disc);
        b.continuous(q0, q1, ccd);
      }
      std::vector<char> truthJl, truthAlg;
      long colliding = 0;
      for (size_t i = 0; i < segs.size(); ++i) {
        const auto& [q0, q1] = segs[i];
        truthJl.push_back(b.truth(q0, q1, true, {jlDecide.where[i], jlFull.where[i], disc.where[i], ccd.where[i]}));
        truthAlg.push_back(b.truth(q0, q1, false, {algDecide.where[i], algFull.where[i]}));
        colliding += truthJl.back();
      }
      const Stats sd = stats(jlDecide.us), sf = stats(jlFull.us), sb = stats(disc.us), sc = stats(ccd.us);
      std::printf("%s{\"robot\": \"%s\", \"dof\": %d, \"pairs\": %d, \"segments\": \"%s\", \"count\": %zu, "
                  "\"truth_colliding\": %ld, ",
                  first ? "" : ", ", robot.c_str(), b.cons().space().dimension(), b.cons().numGroups(),
                  local ? "local" : "global", segs.size(), colliding);
      printMethod("ours_joint_linear_decide", jlDecide, truthJl, false);
      printMethod("ours_joint_linear_full", jlFull, truthJl, false);
      printMethod("ours_algebraic_decide", algDecide, truthAlg, false);
      printMethod("ours_algebraic_full", algFull, truthAlg, false);
      printMethod("fcl_discrete_201", disc, truthJl, false);
      printMethod("fcl_ccd_conservative_advancement", ccd, truthJl, false);
      std::printf("\"ratio_ours_decide_over_fcl_discrete\": %.4f, \"ratio_ours_full_over_fcl_discrete\": %.4f, "
                  "\"ratio_ours_decide_over_fcl_ccd\": %.4f, \"ratio_ours_decide_over_fcl_discrete_median\": %.4f}",
                  sd.mean / sb.mean, sf.mean / sb.mean, sd.mean / sc.mean, sd.median / sb.median);
      first = false;
      std::fflush(stdout);
    }
  }
  std::printf("], \"command\": \"bench_path_check%s %d %u\"}\n", quick ? " --quick" : "", perClass, seed);
  return 0;
}
