#pragma once
// OMPL 1.5 as the benchmark peer: the robot's joint values as an OMPL state
// space (one RealVectorStateSpace for every value but quaternions, one
// SO3StateSpace per floating joint, so OMPL interpolates exactly the motion
// our JointLinear check replays), state validity by FCL on our convex pieces
// (fcl_world.h), OMPL's DiscreteMotionValidator at its default resolution,
// and SimpleSetup with path simplification after each solve.

#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "bench_util.h"
#include "fcl_world.h"
#include "joint_space.h"

namespace canny::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

/// Names of the OMPL planners the harness runs.
inline const std::vector<std::string>& omplPlannerNames() {
  static const std::vector<std::string> n{"RRTConnect", "PRM", "LazyPRMstar", "BITstar"};
  return n;
}

/// The clearance peer of the Voronoi planner (thesis ch. 5): OMPL's PRM
/// with its maximize-minimum-clearance objective (FCL distance as the state
/// validity checker's clearance). It grows its roadmap for the whole
/// per-query budget, returns the graph path of largest bottleneck clearance
/// and is not simplified (shortcuts trade clearance for length).
inline const std::string& omplClearancePlannerName() {
  static const std::string n = "PRMclearance";
  return n;
}

/// PRM-type planners keep their roadmap between queries (clearQuery); the
/// tree planners start afresh (clear) for every query.
inline bool omplMultiQuery(const std::string& name) {
  return name == "PRM" || name == "LazyPRMstar" || name == omplClearancePlannerName();
}

struct OmplQuery {
  bool solved = false;           ///< exact solution within the budget
  std::string status;            ///< OMPL's PlannerStatus as text
  std::vector<std::vector<double>> path;  ///< simplified, joint values
  double seconds = 0;            ///< solve + simplification
  double simplifySeconds = 0;
  long validityChecks = 0;
};

class OmplPeer {
public:
  OmplPeer(std::shared_ptr<const constraints::Constraints> con, const std::string& plannerName)
      : ranges_(valueRanges(con->space())), world_(con), name_(plannerName) {
    int nReal = 0;
    for (const auto& r : ranges_) nReal += r.quaternion ? 0 : 1;
    const size_t nRot = quaternionStarts(ranges_).size();
    ob::RealVectorBounds bounds(nReal);
    for (size_t i = 0, k = 0; i < ranges_.size(); ++i)
      if (!ranges_[i].quaternion) bounds.setLow(k, ranges_[i].lo), bounds.setHigh(k++, ranges_[i].hi);
    // Plain spaces where possible: OMPL's informed samplers (BIT*) take
    // RealVector, SE2 and SE3 spaces only.
    ob::StateSpacePtr space;
    if (nRot == 0) {
      kind_ = Kind::Real;
      auto real = std::make_shared<ob::RealVectorStateSpace>(nReal);
      real->setBounds(bounds);
      space = real;
    } else if (nRot == 1 && nReal == 3 && ranges_.size() == 7 && ranges_[3].quaternion) {
      kind_ = Kind::SE3;
      auto se3 = std::make_shared<ob::SE3StateSpace>();
      se3->setBounds(bounds);
      space = se3;
    } else {
      kind_ = Kind::Compound;
      auto compound = std::make_shared<ob::CompoundStateSpace>();
      auto real = std::make_shared<ob::RealVectorStateSpace>(nReal);
      real->setBounds(bounds);
      compound->addSubspace(real, 1.0);
      for (size_t q = 0; q < nRot; ++q) compound->addSubspace(std::make_shared<ob::SO3StateSpace>(), 1.0);
      space = compound;
    }
    ss_ = std::make_unique<og::SimpleSetup>(space);
    auto si = ss_->getSpaceInformation();
    ss_->setStateValidityChecker(std::make_shared<Validity>(si, this));
    if (name_ == omplClearancePlannerName()) {
      // Never satisfied before the budget ends: the roadmap keeps growing and
      // the answer is its best bottleneck path.
      auto objective = std::make_shared<ob::MaximizeMinClearanceObjective>(si);
      objective->setCostThreshold(objective->identityCost());
      ss_->setOptimizationObjective(objective);
    } else {
      // Stop at the first exact solution: with a cost threshold of infinity
      // every solution satisfies the objective (OMPL's default threshold 0
      // would let the optimizing planners spend their whole budget).
      auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
      objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
      ss_->setOptimizationObjective(objective);
    }
    if (name_ == "RRTConnect") ss_->setPlanner(std::make_shared<og::RRTConnect>(si));
    else if (name_ == "PRM" || name_ == omplClearancePlannerName()) ss_->setPlanner(std::make_shared<og::PRM>(si));
    else if (name_ == "LazyPRMstar") ss_->setPlanner(std::make_shared<og::LazyPRMstar>(si));
    else if (name_ == "BITstar") ss_->setPlanner(std::make_shared<og::BITstar>(si));
    else throw std::invalid_argument("unknown OMPL planner '" + name_ + "' (expected RRTConnect, PRM, LazyPRMstar, BITstar, " + omplClearancePlannerName() + ")");
    ss_->setup();
  }

  /// Longest segment OMPL's motion validator leaves unchecked (state-space distance).
  double motionResolution() const {
    auto si = ss_->getSpaceInformation();
    return si->getStateValidityCheckingResolution() * si->getMaximumExtent();
  }

  OmplQuery solve(const std::vector<double>& start, const std::vector<double>& goal, double budget) {
    OmplQuery out;
    ob::ScopedState<> s(ss_->getStateSpace()), g(ss_->getStateSpace());
    fromJointValues(start, s.get());
    fromJointValues(goal, g.get());
    ss_->setStartAndGoalStates(s, g);
    if (omplMultiQuery(name_)) ss_->getPlanner()->clearQuery();
    else ss_->getPlanner()->clear();
    ss_->getProblemDefinition()->clearSolutionPaths();
    const long checks0 = checks_;
    const auto t0 = std::chrono::steady_clock::now();
    // The clearance peer runs to its deadline; 5 % of the budget is left for
    // OMPL to stop and return, so its answers count as within the budget.
    const double solveFor = name_ == omplClearancePlannerName() ? 0.95 * budget : budget;
    const ob::PlannerStatus st = ss_->solve(ob::timedPlannerTerminationCondition(solveFor));
    out.status = st.asString();
    out.solved = st == ob::PlannerStatus::EXACT_SOLUTION;
    if (out.solved && name_ == omplClearancePlannerName()) {
      for (const ob::State* st2 : ss_->getSolutionPath().getStates()) out.path.push_back(toJointValues(st2));
    } else if (out.solved) {
      const double left = budget - secondsSince(t0);
      const auto t1 = std::chrono::steady_clock::now();
      ss_->simplifySolution(ob::timedPlannerTerminationCondition(std::max(left, 0.0)));
      out.simplifySeconds = secondsSince(t1);
      for (const ob::State* st2 : ss_->getSolutionPath().getStates()) out.path.push_back(toJointValues(st2));
    }
    out.seconds = secondsSince(t0);
    out.validityChecks = checks_ - checks0;
    return out;
  }

  FclWorld& world() { return world_; }

private:
  enum class Kind { Real, SE3, Compound };

  /// FCL validity, and FCL distance to the obstacles as the clearance the
  /// maximize-minimum-clearance objective reads.
  class Validity : public ob::StateValidityChecker {
  public:
    Validity(const ob::SpaceInformationPtr& si, OmplPeer* peer) : ob::StateValidityChecker(si), peer_(peer) {
      specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
    }
    // PRM checks for solutions (path costs, hence clearances) on a second
    // thread while it grows its roadmap: one FclWorld serves both, in turn.
    bool isValid(const ob::State* s) const override {
      std::lock_guard<std::mutex> lock(peer_->worldMutex_);
      ++peer_->checks_;
      return peer_->world_.valid(peer_->toJointValues(s));
    }
    double clearance(const ob::State* s) const override {
      std::lock_guard<std::mutex> lock(peer_->worldMutex_);
      return peer_->world_.clearance(peer_->toJointValues(s));
    }

  private:
    OmplPeer* peer_;
  };

  /// Real values (all but quaternions) and the rotations of a state.
  void parts(const ob::State* s, const double** real, std::vector<const ob::SO3StateSpace::StateType*>& rot) const {
    rot.clear();
    if (kind_ == Kind::Real) {
      *real = s->as<ob::RealVectorStateSpace::StateType>()->values;
    } else if (kind_ == Kind::SE3) {
      const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
      *real = se3->as<ob::RealVectorStateSpace::StateType>(0)->values;
      rot.push_back(&se3->rotation());
    } else {
      const auto* c = s->as<ob::CompoundState>();
      *real = c->as<ob::RealVectorStateSpace::StateType>(0)->values;
      const unsigned n = ss_->getStateSpace()->as<ob::CompoundStateSpace>()->getSubspaceCount();
      for (unsigned i = 1; i < n; ++i) rot.push_back(c->as<ob::SO3StateSpace::StateType>(i));
    }
  }

  std::vector<double> toJointValues(const ob::State* s) const {
    const double* real = nullptr;
    std::vector<const ob::SO3StateSpace::StateType*> rot;
    parts(s, &real, rot);
    std::vector<double> q(ranges_.size());
    size_t k = 0, r = 0;
    for (size_t i = 0; i < ranges_.size(); ++i) {
      if (!ranges_[i].quaternion) {
        q[i] = real[k++];
        continue;
      }
      const auto* R = rot[r++];
      q[i] = R->x, q[i + 1] = R->y, q[i + 2] = R->z, q[i + 3] = R->w;
      i += 3;
    }
    return q;
  }
  void fromJointValues(const std::vector<double>& q, ob::State* s) const {
    const double* real = nullptr;
    std::vector<const ob::SO3StateSpace::StateType*> rot;
    parts(s, &real, rot);
    size_t k = 0, r = 0;
    for (size_t i = 0; i < ranges_.size(); ++i) {
      if (!ranges_[i].quaternion) {
        const_cast<double*>(real)[k++] = q[i];
        continue;
      }
      auto* R = const_cast<ob::SO3StateSpace::StateType*>(rot[r++]);
      const Eigen::Quaterniond Q = quaternionAt(q, static_cast<int>(i));
      R->x = Q.x(), R->y = Q.y(), R->z = Q.z(), R->w = Q.w();
      i += 3;
    }
  }

  std::vector<ValueRange> ranges_;
  FclWorld world_;
  std::mutex worldMutex_;  ///< FclWorld is not thread-safe (ompl_peer's checker may be called from two threads)
  std::string name_;
  std::unique_ptr<og::SimpleSetup> ss_;
  Kind kind_ = Kind::Real;
  long checks_ = 0;
};

} // namespace canny::bench
