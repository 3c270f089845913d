#pragma once
/// \file
/// \brief (private) Body transforms along a segment: polynomial in s for
/// algebraic segments, interval enclosures over s-ranges for both kinds.

#include <array>
#include <vector>

#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/polynomial.h"
#include "canny_planner/cspace/configuration_space.h"

namespace canny::collision::detail {

using algebra::Interval;
using PolyI = algebra::UPoly<Interval>;
using HTI = cspace::HTransform<Interval>;
using HTP = cspace::HTransform<PolyI>;

namespace magic {
/// Relative and absolute nudges of the rate bounds computed in round-to-nearest
/// (a few operations each, so their relative error is a few units of 2^-53).
inline constexpr double kRateSlack = 1e-12;
inline constexpr double kRateTiny = 1e-300;
} // namespace magic

/// \brief What the sweep (sweep.h) needs of a segment's motion: enclosed
/// joint inputs at one parameter, bounds on every joint's rate over an
/// s-range, interval poses over an s-range (finest nodes) and double
/// coordinates at a parameter (contact names).
class SegmentMotion {
public:
  virtual ~SegmentMotion() = default;
  const cspace::ConfigurationSpace& space() const { return space_; }
  /// Inputs of every robot joint (mimics applied) enclosed at s = [a, b].
  virtual void inputsOver(double a, double b, std::vector<cspace::JointInput<Interval>>& in) const = 0;
  /// \brief Per robot joint, upper bounds over s in [a, b] of the angular
  /// speed |d theta / ds| (rad) and of the linear speed of the joint's own
  /// translation (m), so a point of a descendant body at distance <= R from
  /// the joint's origin moves at most (angular R + linear) per unit of s.
  virtual void rates(double a, double b, std::vector<double>& angular, std::vector<double>& linear) const = 0;
  /// Coordinates at a parameter s (doubles), for contact naming.
  virtual std::vector<double> coordinatesAt(double s) const = 0;
  /// Interval enclosures of every body pose over s in [a, b].
  void transformsOver(double a, double b, std::vector<HTI>& out) const;

protected:
  explicit SegmentMotion(const cspace::ConfigurationSpace& space) : space_(space) {}
  const cspace::ConfigurationSpace& space_;
};

/// \brief Algebraic segment c0 -> c1 (see path_checker.h for the charts).
class AlgebraicMotion final : public SegmentMotion {
public:
  AlgebraicMotion(const cspace::ConfigurationSpace& space, const std::vector<double>& c0,
                  const std::vector<double>& c1);
  void inputsOver(double a, double b, std::vector<cspace::JointInput<Interval>>& in) const override;
  void rates(double a, double b, std::vector<double>& angular, std::vector<double>& linear) const override;
  std::vector<double> coordinatesAt(double s) const override;
  /// Poses of every body as polynomials in s.
  std::vector<HTP> polynomialTransforms() const;

private:
  template <class S>
  void inputs(const S& s, std::vector<cspace::JointInput<S>>& in) const;
  std::vector<double> c0_, c1_;
  /// Per group joint with a circle (or planar rotation): half-angle unit vectors of the ends.
  std::vector<std::array<double, 4>> half_;
  /// Per group joint with a floating chart: the end quaternion taken the short way.
  std::vector<std::array<double, 4>> quat1_;
};

/// \brief Poses of every body as polynomials in s for the algebraic segment
/// c0 -> c1 (see path_checker.h for the charts).
std::vector<HTP> algebraicBodyTransforms(const cspace::ConfigurationSpace& space,
                                         const std::vector<double>& c0, const std::vector<double>& c1);

/// \brief Enclosures of polynomial poses over s in [a, b].
void encloseTransforms(const std::vector<HTP>& X, double a, double b, std::vector<HTI>& out);

/// \brief Joint-linear segment q0 -> q1 (joint values): joint angles linear
/// in s, floating joints by slerp.
class JointLinearMotion final : public SegmentMotion {
public:
  JointLinearMotion(const cspace::ConfigurationSpace& space, const std::vector<double>& q0,
                    const std::vector<double>& q1);
  void inputsOver(double a, double b, std::vector<cspace::JointInput<Interval>>& in) const override;
  void rates(double a, double b, std::vector<double>& angular, std::vector<double>& linear) const override;
  std::vector<double> coordinatesAt(double s) const override;

private:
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
