#pragma once
/// \file
/// \brief (private) Body transforms along a segment: polynomial in s for
/// algebraic segments, interval enclosures over s-ranges for both kinds.

#include <vector>

#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/polynomial.h"
#include "canny_planner/cspace/configuration_space.h"

namespace canny::collision::detail {

using algebra::Interval;
using PolyI = algebra::UPoly<Interval>;
using HTI = cspace::HTransform<Interval>;
using HTP = cspace::HTransform<PolyI>;

/// \brief Poses of every body as polynomials in s for the algebraic segment
/// c0 -> c1 (see path_checker.h for the charts).
std::vector<HTP> algebraicBodyTransforms(const cspace::ConfigurationSpace& space,
                                         const std::vector<double>& c0, const std::vector<double>& c1);

/// \brief Enclosures of polynomial poses over s in [a, b].
void encloseTransforms(const std::vector<HTP>& X, double a, double b, std::vector<HTI>& out);

/// \brief Joint-linear segment q0 -> q1 (joint values): enclosures of the
/// body poses over s in [a, b].
class JointLinearMotion {
public:
  JointLinearMotion(const cspace::ConfigurationSpace& space, const std::vector<double>& q0,
                    const std::vector<double>& q1);
  void transformsOver(double a, double b, std::vector<HTI>& out) const;
  /// Coordinates at a parameter s (doubles), for contact naming.
  std::vector<double> coordinatesAt(double s) const;

private:
  const cspace::ConfigurationSpace& space_;
  std::vector<double> q0_, q1_;
  std::vector<cspace::JointInput<Interval>> base_;
  /// Per floating group joint: relative rotation axis and angle of the slerp.
  std::vector<Eigen::Vector3d> axis_;
  std::vector<double> angle_;
};

/// Recomputes the inputs of mimic joints from their sources (after a caller
/// changed the sources' inputs).
template <class S>
void applyMimics(const cspace::RobotModel& robot, std::vector<cspace::JointInput<S>>& in) {
  const auto& joints = robot.joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    const cspace::JointModel& jm = joints[j];
    if (jm.mimicOf.empty()) continue;
    const cspace::JointInput<S>& src = in[robot.jointIndex(jm.mimicOf)];
    cspace::JointInput<S>& r = in[j];
    if (jm.kind == cspace::JointKind::Prismatic) {
      r.d = src.d * jm.mimicMultiplier + S(jm.mimicOffset);
    } else {
      const S s = src.s * jm.mimicMultiplier;
      const double co = std::cos(jm.mimicOffset), so = std::sin(jm.mimicOffset);
      r.c = src.c * co - s * so;
      r.s = src.c * so + s * co;
      r.w = src.w;
    }
  }
}

} // namespace canny::collision::detail
