#pragma once
/// \file
/// \brief Algebraic coordinates of a planning group (thesis §2.3, §2.6) and the
/// templated kinematic chain that substitutes them into body transforms.
///
/// Parametrizations (one chart per joint, all algebraic):
/// - revolute with limits inside (-pi, pi): u = tan(theta/2) on
///   [tan(lo/2), tan(hi/2)]; rotation triple (1 - u^2, 2u, 1 + u^2) (2.45)-(2.46).
///   Revolute joints with wider limits (range < 2 pi) use u = tan((theta - m)/2)
///   about the midpoint m, so the chart stays bounded.
/// - continuous joints and revolute joints with range >= 2 pi: the circle
///   (c, s) with c^2 + s^2 = 1 (an equality), triple (c, s, 1).
/// - prismatic: the displacement d itself (linear), bounds = limits.
/// - planar: x, y (in the plane normal to the axis, workspace bounds) and a
///   circle (c, s) for the rotation about the axis.
/// - floating: x, y, z (workspace bounds) and a quaternion (qw, qx, qy, qz) in
///   [-1, 1]^4 with |q|^2 = 1 as an equality; the transform uses the
///   homogeneous quadric Q(.)Q* with denominator |Q|^2 of (2.21)/(2.24), so
///   signs of constraints do not depend on |Q| (the four-cubes remark of §2.3.1).
/// - mimic joints (multiplier +-1 only) follow their joint: triple (c, +-s, w)
///   rotated by the offset; no coordinates of their own.
/// Joints outside the group are held at GroupSpec::fixedJointValues (default 0
/// clamped into the limits).
///
/// Joint values (the user-facing side): one per revolute/continuous/prismatic
/// joint (radians, metres); planar: x, y, theta; floating: x, y, z, qx, qy,
/// qz, qw. Order: the group's joint order.
///
/// **Entry point for path checking.** bodyTransforms<S>() takes a vector of
/// per-joint JointInput<S>: for rotational joints the homogeneous triple
/// (c~, s~, w) with cos = c~/w, sin = s~/w (from u: (1 - u^2, 2u, 1 + u^2);
/// from an angle: (cos theta, sin theta, 1)), for prismatic joints d, for
/// planar joints (c~, s~, w) plus x, y, for floating joints the quaternion
/// plus x, y, z. It returns body transforms X_WB = (M, t, w) with w > 0.
/// With S = UPoly in s and u-linear inputs, every entry is a polynomial in s
/// and no division happens; leaves are then formed as numerator/denominator
/// (see constraints/primitive_forms.h). jointInputs<S>() builds the inputs
/// from coordinates (mimic and fixed joints included), so a caller with
/// other inputs (intervals of cos/sin over an s-subinterval for joint-linear
/// paths) fills JointInput itself and calls bodyTransforms().

#include <memory>
#include <string>
#include <vector>

#include "canny_planner/algebra/interval.h"
#include "canny_planner/cspace/group_spec.h"
#include "canny_planner/cspace/homogeneous_transform.h"
#include "canny_planner/cspace/robot_model.h"

namespace canny::algebra {
template <class T, int N>
struct Dual;
}  // namespace canny::algebra

namespace canny::cspace {

enum class CoordinateKind {
  TanHalfAngle, ///< u = tan((theta - m)/2)
  CircleCos,    ///< c of a circle chart
  CircleSin,    ///< s of a circle chart
  Linear,       ///< prismatic displacement (m)
  Position,     ///< x, y, z of planar/floating joints (m)
  Quaternion    ///< qw, qx, qy, qz of a floating joint
};
const char* coordinateKindName(CoordinateKind k);

enum class Chart { TanHalf, Circle, Linear, Planar, Floating };
const char* chartName(Chart c);

struct Coordinate {
  std::string name; ///< "<joint>/u", "<joint>/c", "<joint>/x", "<joint>/qw", ...
  CoordinateKind kind;
  double lo, hi;
  int groupJoint;   ///< index into ConfigurationSpace::groupJoints()
};

/// \brief A joint of the group with its chart.
struct GroupJoint {
  int joint;          ///< index into RobotModel::joints()
  Chart chart;
  int firstCoordinate, numCoordinates;
  int firstValue, numValues;
  double center = 0.0; ///< m of the tan-half chart
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY(); ///< planar axes
};

/// \brief Per-joint input of the chain (see file comment). Unused fields are ignored.
template <class S>
struct JointInput {
  S c, s, w;       ///< rotation triple (revolute, continuous, planar)
  S d;             ///< prismatic displacement
  S qw, qx, qy, qz; ///< floating rotation
  Vec3<S> x;       ///< planar (x, y, 0 in e1/e2) / floating position
};

/// \brief The configuration space of a group: coordinates, box, equalities,
/// conversions, kinematics. Immutable; holds the robot by shared pointer.
class ConfigurationSpace {
public:
  /// \throws canny::Error naming the joint: unknown joint in the group, a
  ///         mimic joint listed in the group, a planar/floating joint without
  ///         workspace bounds, a fixed joint value outside its limits.
  ConfigurationSpace(std::shared_ptr<const RobotModel> robot, const GroupSpec& group);

  const RobotModel& robot() const { return *robot_; }
  std::shared_ptr<const RobotModel> robotPtr() const { return robot_; }
  const GroupSpec& groupSpec() const { return spec_; }
  int dimension() const { return static_cast<int>(coords_.size()); }
  const std::vector<Coordinate>& coordinates() const { return coords_; }
  const std::vector<GroupJoint>& groupJoints() const { return group_; }
  std::vector<std::string> jointNames() const;
  /// One name per joint value (numJointValues()): the joint's name for a
  /// joint of one value; "name/x", "name/y", "name/theta" for a planar joint;
  /// "name/x", "name/y", "name/z", "name/qx", "name/qy", "name/qz",
  /// "name/qw" for a floating one (the names of a sensor_msgs/JointState).
  std::vector<std::string> valueNames() const;
  int numJointValues() const { return numValues_; }
  /// The coordinate box as intervals.
  const std::vector<algebra::Interval>& box() const { return box_; }

  /// Joint values (group order) -> coordinates.
  /// \throws canny::Error naming the joint for a wrong count, NaN, a value
  ///         outside the limits, a zero quaternion.
  std::vector<double> toCoordinates(const std::vector<double>& jointValues) const;
  /// Coordinates -> joint values (circles via atan2, quaternions normalized).
  std::vector<double> toJointValues(const std::vector<double>& coords) const;
  /// The same, with each circle's angle (continuous joints, planar rotations)
  /// moved by whole turns to the one nearest its value in `reference` (joint
  /// values) that stays within the joint's limits: consecutive points of a
  /// path keep one winding, so the joint-linear motion between them is the
  /// short way round, across +-pi too.
  std::vector<double> toJointValuesNear(const std::vector<double>& coords, const std::vector<double>& reference) const;
  /// Joint values q with each circle's angle moved by whole turns as
  /// toJointValuesNear() moves it (the same configuration).
  std::vector<double> windNear(std::vector<double> q, const std::vector<double>& reference) const;

  /// Equalities: one per circle chart (c^2 + s^2 - 1) and quaternion (|q|^2 - 1).
  int numEqualities() const { return static_cast<int>(equalities_.size()); }
  /// Coordinates involved in equality k (2 or 4 indices).
  const std::vector<int>& equalityCoordinates(int k) const { return equalities_[k]; }
  template <class S>
  S equality(int k, const S* x) const;

  /// Per-joint inputs (all model joints) from coordinates; see file comment.
  template <class S>
  void jointInputs(const S* coords, std::vector<JointInput<S>>& inputs) const;
  /// Body transforms X_WB (root = identity) from per-joint inputs.
  template <class S>
  void bodyTransforms(const std::vector<JointInput<S>>& inputs,
                      std::vector<HTransform<S>>& X_WB) const;
  /// Both steps; for S = double the transforms are normalized (w = 1). For
  /// S = Interval each tan-half joint enters as the enclosures of cos and sin
  /// of its angle range, w = 1 (see tightRotations()).
  template <class S>
  void bodyTransformsAt(const S* coords, std::vector<HTransform<S>>& X_WB) const;
  /// Replaces the triples (1 - u^2, 2u, 1 + u^2) of tan-half joints (and of
  /// their mimics) by (cos theta, sin theta, 1) over the angle range
  /// theta = center + 2 atan(u), u in coords: the same rotations, but the
  /// numerators and denominators of the rational form vary together over u,
  /// which interval arithmetic cannot see, so their ratio is enclosed loosely
  /// where u is large (several centimetres of link position at u ~ 5 with a
  /// 2 % wide u interval).
  void tightRotations(const algebra::Interval* coords, std::vector<JointInput<algebra::Interval>>& inputs) const;
  /// The same for gradient enclosures (dual intervals): the rotation's
  /// derivative d(cos, sin)/du = (-sin, cos) 2 / (1 + u^2) from the same
  /// angle enclosures, where differentiating the rational triple would
  /// enclose it tens of times too wide at large u.
  using DualInterval = algebra::Dual<algebra::Interval, Eigen::Dynamic>;
  void tightRotations(const DualInterval* coords, std::vector<JointInput<DualInterval>>& inputs) const;

  /// Body poses as isometries (double), for tests and FCL.
  std::vector<Eigen::Isometry3d> bodyPoses(const std::vector<double>& coords) const;
  /// Digest of robot + group.
  std::string contentHash() const { return hash_; }

private:
  /// Mimic joints from their leaders' inputs (multiplier +-1, offset).
  template <class S>
  void applyMimics(std::vector<JointInput<S>>& in) const;
  std::shared_ptr<const RobotModel> robot_;
  GroupSpec spec_;
  std::vector<GroupJoint> group_;
  std::vector<int> groupOfJoint_;   ///< per model joint: group index or -1
  std::vector<double> fixedValue_;  ///< per model joint outside the group
  std::vector<Coordinate> coords_;
  std::vector<algebra::Interval> box_;
  std::vector<std::vector<int>> equalities_;
  int numValues_ = 0;
  std::string hash_;
};

} // namespace canny::cspace

#include "canny_planner/cspace/configuration_space-inl.h"
