#include "canny_planner/cspace/configuration_space.h"

#include <tuple>
#include "canny_planner/algebra/dual.h"

#include <algorithm>
#include <cmath>

#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/content_hash.h"

namespace canny::cspace {
namespace {

/// Joint values may exceed the limits by this (radians or metres) before
/// they are rejected: limits read from text are themselves rounded.
constexpr double kLimitSlack = 1e-9;

bool insideOpenPi(double lo, double hi) { return lo > -M_PI && hi < M_PI; }

} // namespace

const char* coordinateKindName(CoordinateKind k) {
  switch (k) {
    case CoordinateKind::TanHalfAngle: return "tan_half_angle";
    case CoordinateKind::CircleCos: return "circle_cos";
    case CoordinateKind::CircleSin: return "circle_sin";
    case CoordinateKind::Linear: return "linear";
    case CoordinateKind::Position: return "position";
    case CoordinateKind::Quaternion: return "quaternion";
  }
  return "?";
}

const char* chartName(Chart c) {
  switch (c) {
    case Chart::TanHalf: return "tan_half";
    case Chart::Circle: return "circle";
    case Chart::Linear: return "linear";
    case Chart::Planar: return "planar";
    case Chart::Floating: return "floating";
  }
  return "?";
}

ConfigurationSpace::ConfigurationSpace(std::shared_ptr<const RobotModel> robot, const GroupSpec& spec)
    : robot_(std::move(robot)), spec_(spec) {
  if (!robot_) throw canny::Error("ConfigurationSpace: null robot");
  const auto& joints = robot_->joints();
  std::vector<std::string> names = spec.joints.empty() ? robot_->defaultGroup() : spec.joints;
  groupOfJoint_.assign(joints.size(), -1);
  fixedValue_.assign(joints.size(), 0.0);
  for (const auto& n : names) {
    const int j = robot_->jointIndex(n);
    if (j < 0) throw canny::Error("group '" + spec.name + "': unknown joint '" + n + "'");
    if (groupOfJoint_[j] >= 0) throw canny::Error("group '" + spec.name + "': joint '" + n + "' listed twice");
    const JointModel& jm = joints[j];
    if (!jm.mimicOf.empty())
      throw canny::Error("group '" + spec.name + "': joint '" + n + "' is a mimic of '" + jm.mimicOf +
                         "'; list '" + jm.mimicOf + "' instead");
    GroupJoint gj;
    gj.joint = j;
    gj.firstCoordinate = static_cast<int>(coords_.size());
    gj.firstValue = numValues_;
    const int gi = static_cast<int>(group_.size());
    auto addCoord = [&](const std::string& suffix, CoordinateKind kind, double lo, double hi) {
      coords_.push_back({n + "/" + suffix, kind, lo, hi, gi});
    };
    auto workspace = [&]() -> WorkspaceBounds {
      auto it = spec.jointWorkspace.find(n);
      if (it != spec.jointWorkspace.end()) return it->second;
      if (!spec.hasWorkspace)
        throw canny::Error("group '" + spec.name + "': " + jointKindName(jm.kind) + " joint '" + n +
                           "' needs workspace bounds (workspace or joint_workspace in the group YAML)");
      return spec.workspace;
    };
    const int c0 = static_cast<int>(coords_.size());
    switch (jm.kind) {
      case JointKind::Revolute:
        if (jm.upper - jm.lower < 2 * M_PI - 1e-9) {
          gj.chart = Chart::TanHalf;
          gj.center = insideOpenPi(jm.lower, jm.upper) ? 0.0 : 0.5 * (jm.lower + jm.upper);
          addCoord("u", CoordinateKind::TanHalfAngle, std::tan(0.5 * (jm.lower - gj.center)),
                   std::tan(0.5 * (jm.upper - gj.center)));
          numValues_ += 1;
          break;
        }
        [[fallthrough]];
      case JointKind::Continuous:
        gj.chart = Chart::Circle;
        addCoord("c", CoordinateKind::CircleCos, -1, 1);
        addCoord("s", CoordinateKind::CircleSin, -1, 1);
        equalities_.push_back({c0, c0 + 1});
        numValues_ += 1;
        break;
      case JointKind::Prismatic:
        gj.chart = Chart::Linear;
        addCoord("d", CoordinateKind::Linear, jm.lower, jm.upper);
        numValues_ += 1;
        break;
      case JointKind::Planar: {
        gj.chart = Chart::Planar;
        const Eigen::Vector3d a = jm.axis;
        Eigen::Vector3d e1 = std::fabs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
        e1 = (e1 - a * a.dot(e1)).normalized();
        gj.e1 = e1;
        gj.e2 = a.cross(e1);
        const WorkspaceBounds b = workspace();
        addCoord("x", CoordinateKind::Position, b.lo.x(), b.hi.x());
        addCoord("y", CoordinateKind::Position, b.lo.y(), b.hi.y());
        addCoord("c", CoordinateKind::CircleCos, -1, 1);
        addCoord("s", CoordinateKind::CircleSin, -1, 1);
        equalities_.push_back({c0 + 2, c0 + 3});
        numValues_ += 3;
        break;
      }
      case JointKind::Floating: {
        gj.chart = Chart::Floating;
        const WorkspaceBounds b = workspace();
        addCoord("x", CoordinateKind::Position, b.lo.x(), b.hi.x());
        addCoord("y", CoordinateKind::Position, b.lo.y(), b.hi.y());
        addCoord("z", CoordinateKind::Position, b.lo.z(), b.hi.z());
        for (const char* q : {"qw", "qx", "qy", "qz"}) addCoord(q, CoordinateKind::Quaternion, -1, 1);
        equalities_.push_back({c0 + 3, c0 + 4, c0 + 5, c0 + 6});
        numValues_ += 7;
        break;
      }
    }
    gj.numCoordinates = static_cast<int>(coords_.size()) - gj.firstCoordinate;
    gj.numValues = numValues_ - gj.firstValue;
    groupOfJoint_[j] = gi;
    group_.push_back(gj);
  }
  for (const auto& kv : spec.fixedJointValues) {
    const int j = robot_->jointIndex(kv.first);
    if (j < 0) throw canny::Error("group '" + spec.name + "': fixed value for unknown joint '" + kv.first + "'");
    if (groupOfJoint_[j] >= 0)
      throw canny::Error("group '" + spec.name + "': joint '" + kv.first + "' is in the group and has a fixed value");
  }
  for (size_t j = 0; j < joints.size(); ++j) {
    if (groupOfJoint_[j] >= 0) continue;
    const JointModel& jm = joints[j];
    auto it = spec.fixedJointValues.find(jm.name);
    double v = it != spec.fixedJointValues.end() ? it->second : 0.0;
    if (jm.hasLimits) {
      if (it != spec.fixedJointValues.end() && (v < jm.lower - kLimitSlack || v > jm.upper + kLimitSlack))
        throw canny::Error("group '" + spec.name + "': fixed value of joint '" + jm.name + "' outside its limits");
      v = std::clamp(v, jm.lower, jm.upper);
    }
    fixedValue_[j] = v;
  }
  for (const auto& c : coords_) box_.emplace_back(c.lo, c.hi);
  ContentHash h;
  h.add(robot_->contentHash());
  for (const auto& c : coords_) {
    h.add(c.name);
    h.add(c.lo);
    h.add(c.hi);
  }
  for (double v : fixedValue_) h.add(v);
  for (const auto& p : spec.allowedCollisions) {
    h.add(p.first);
    h.add(p.second);
  }
  hash_ = h.hex();
}

std::vector<std::string> ConfigurationSpace::jointNames() const {
  std::vector<std::string> n;
  for (const auto& g : group_) n.push_back(robot_->joints()[g.joint].name);
  return n;
}

std::vector<std::string> ConfigurationSpace::valueNames() const {
  std::vector<std::string> n;
  for (const auto& g : group_) {
    const std::string& name = robot_->joints()[g.joint].name;
    switch (g.chart) {
      case Chart::Planar:
        for (const char* v : {"x", "y", "theta"}) n.push_back(name + "/" + v);
        break;
      case Chart::Floating:
        for (const char* v : {"x", "y", "z", "qx", "qy", "qz", "qw"}) n.push_back(name + "/" + v);
        break;
      default:
        n.push_back(name);
    }
  }
  return n;
}

std::vector<double> ConfigurationSpace::toCoordinates(const std::vector<double>& v) const {
  if (static_cast<int>(v.size()) != numValues_)
    throw canny::Error("expected " + std::to_string(numValues_) + " joint values for joints [" +
                       [&] {
                         std::string s;
                         for (const auto& n : jointNames()) s += (s.empty() ? "" : ", ") + n;
                         return s;
                       }() +
                       "], got " + std::to_string(v.size()));
  std::vector<double> x(coords_.size());
  for (const auto& gj : group_) {
    const JointModel& jm = robot_->joints()[gj.joint];
    const double* a = v.data() + gj.firstValue;
    for (int i = 0; i < gj.numValues; ++i)
      if (!std::isfinite(a[i])) throw canny::Error("joint '" + jm.name + "': value is not finite");
    double* out = x.data() + gj.firstCoordinate;
    auto checkLimits = [&](double t) {
      if (jm.hasLimits && (t < jm.lower - kLimitSlack || t > jm.upper + kLimitSlack))
        throw canny::Error("joint '" + jm.name + "': value " + std::to_string(t) + " outside limits [" +
                           std::to_string(jm.lower) + ", " + std::to_string(jm.upper) + "]");
    };
    switch (gj.chart) {
      case Chart::TanHalf:
        checkLimits(a[0]);
        out[0] = std::tan(0.5 * (std::clamp(a[0], jm.lower, jm.upper) - gj.center));
        break;
      case Chart::Circle:
        checkLimits(a[0]);
        out[0] = std::cos(a[0]);
        out[1] = std::sin(a[0]);
        break;
      case Chart::Linear:
        checkLimits(a[0]);
        out[0] = std::clamp(a[0], jm.lower, jm.upper);
        break;
      case Chart::Planar:
        out[0] = a[0];
        out[1] = a[1];
        out[2] = std::cos(a[2]);
        out[3] = std::sin(a[2]);
        break;
      case Chart::Floating: {
        const double n = std::sqrt(a[3] * a[3] + a[4] * a[4] + a[5] * a[5] + a[6] * a[6]);
        if (!(n > 1e-12)) throw canny::Error("joint '" + jm.name + "': zero quaternion");
        out[0] = a[0];
        out[1] = a[1];
        out[2] = a[2];
        out[3] = a[6] / n;
        out[4] = a[3] / n;
        out[5] = a[4] / n;
        out[6] = a[5] / n;
        break;
      }
    }
  }
  return x;
}

std::vector<double> ConfigurationSpace::toJointValuesNear(const std::vector<double>& x,
                                                          const std::vector<double>& reference) const {
  return windNear(toJointValues(x), reference);
}

std::vector<double> ConfigurationSpace::windNear(std::vector<double> q, const std::vector<double>& reference) const {
  if (q.size() != static_cast<size_t>(numValues_) || reference.size() != q.size())
    throw canny::Error("windNear: expected " + std::to_string(numValues_) + " joint values and as many reference "
                       "values, got " + std::to_string(q.size()) + " and " + std::to_string(reference.size()));
  for (const auto& gj : group_) {
    if (gj.chart != Chart::Circle && gj.chart != Chart::Planar) continue;
    const int j = gj.firstValue + (gj.chart == Chart::Planar ? 2 : 0);
    if (!std::isfinite(reference[j])) continue;
    const JointModel& jm = robot_->joints()[gj.joint];
    const double turns = std::round((reference[j] - q[j]) / (2 * M_PI));
    const double t = q[j] + 2 * M_PI * turns;
    const bool limited = jm.hasLimits && gj.chart == Chart::Circle;
    if (!limited || (t >= jm.lower && t <= jm.upper)) q[j] = t;
  }
  return q;
}

std::vector<double> ConfigurationSpace::toJointValues(const std::vector<double>& x) const {
  if (x.size() != coords_.size())
    throw canny::Error("expected " + std::to_string(coords_.size()) + " coordinates, got " +
                       std::to_string(x.size()));
  std::vector<double> v(numValues_);
  for (const auto& gj : group_) {
    const JointModel& jm = robot_->joints()[gj.joint];
    const double* a = x.data() + gj.firstCoordinate;
    double* out = v.data() + gj.firstValue;
    switch (gj.chart) {
      case Chart::TanHalf:
        out[0] = gj.center + 2.0 * std::atan(a[0]);
        break;
      case Chart::Circle: {
        double t = std::atan2(a[1], a[0]);
        // Revolute joints with a range over a full turn: the value nearest 0 inside the limits.
        if (jm.hasLimits) {
          while (t < jm.lower) t += 2 * M_PI;
          while (t - 2 * M_PI >= jm.lower && std::fabs(t - 2 * M_PI) < std::fabs(t)) t -= 2 * M_PI;
        }
        out[0] = t;
        break;
      }
      case Chart::Linear:
        out[0] = a[0];
        break;
      case Chart::Planar:
        out[0] = a[0];
        out[1] = a[1];
        out[2] = std::atan2(a[3], a[2]);
        break;
      case Chart::Floating: {
        double n = std::sqrt(a[3] * a[3] + a[4] * a[4] + a[5] * a[5] + a[6] * a[6]);
        if (!(n > 0)) n = 1;
        out[0] = a[0];
        out[1] = a[1];
        out[2] = a[2];
        out[3] = a[4] / n;
        out[4] = a[5] / n;
        out[5] = a[6] / n;
        out[6] = a[3] / n;
        break;
      }
    }
  }
  return v;
}

std::vector<Eigen::Isometry3d> ConfigurationSpace::bodyPoses(const std::vector<double>& coords) const {
  std::vector<HTransform<double>> X;
  bodyTransformsAt(coords.data(), X);
  std::vector<Eigen::Isometry3d> out(X.size(), Eigen::Isometry3d::Identity());
  for (size_t b = 0; b < X.size(); ++b) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[b].linear()(i, j) = X[b].m[3 * i + j];
    out[b].translation() = Eigen::Vector3d(X[b].t.x, X[b].t.y, X[b].t.z);
  }
  return out;
}

namespace {

/// Enclosures of cos and sin of center + 2 atan(u) over the interval u
/// (finite), with the chart's offset applied through the rounded cos m and
/// sin m that jointInputs() uses, so the enclosure is of the very model the
/// double and exact paths evaluate.
std::pair<algebra::Interval, algebra::Interval> angleCosSin(const algebra::Interval& u, double m) {
  using algebra::Interval;
  // atan is monotone and within 1 ulp on glibc: widen each end by 2 ulps. theta - m = 2 atan(u).
  double lo = std::atan(u.lo()), hi = std::atan(u.hi());
  for (int k = 0; k < 2; ++k) {
    lo = algebra::detail::nextDown(lo);
    hi = algebra::detail::nextUp(hi);
  }
  const Interval theta = Interval(lo, hi) * 2.0;
  const Interval c0 = algebra::cos(theta), s0 = algebra::sin(theta);
  if (m == 0.0) return {c0, s0};
  const double cm = std::cos(m), sm = std::sin(m);
  return {c0 * cm - s0 * sm, c0 * sm + s0 * cm};
}

}  // namespace

void ConfigurationSpace::tightRotations(const algebra::Interval* coords,
                                        std::vector<JointInput<algebra::Interval>>& in) const {
  using algebra::Interval;
  bool any = false;
  for (size_t j = 0; j < in.size(); ++j) {
    const int g = groupOfJoint_[j];
    if (g < 0 || group_[g].chart != Chart::TanHalf) continue;
    const Interval& u = coords[group_[g].firstCoordinate];
    if (!u.isFinite()) continue;  // keep the rational form (it handles unbounded u)
    std::tie(in[j].c, in[j].s) = angleCosSin(u, group_[g].center);
    in[j].w = Interval(1.0);
    any = true;
  }
  if (any) applyMimics(in);
}

void ConfigurationSpace::tightRotations(const DualInterval* coords, std::vector<JointInput<DualInterval>>& in) const {
  using algebra::Interval;
  bool any = false;
  for (size_t j = 0; j < in.size(); ++j) {
    const int g = groupOfJoint_[j];
    if (g < 0 || group_[g].chart != Chart::TanHalf) continue;
    const DualInterval& u = coords[group_[g].firstCoordinate];
    if (!u.v.isFinite()) continue;
    const auto [c, s] = angleCosSin(u.v, group_[g].center);
    const Interval k = Interval(2.0) / (Interval(1.0) + algebra::sqr(u.v));  // d theta / du
    in[j].c = DualInterval(c, (u * DualInterval(-(s * k))).d);
    in[j].s = DualInterval(s, (u * DualInterval(c * k)).d);
    in[j].w = DualInterval(Interval(1.0));
    any = true;
  }
  if (any) applyMimics(in);
}

template void ConfigurationSpace::bodyTransformsAt<double>(const double*,
                                                           std::vector<HTransform<double>>&) const;
template void ConfigurationSpace::bodyTransformsAt<algebra::Interval>(
    const algebra::Interval*, std::vector<HTransform<algebra::Interval>>&) const;

} // namespace canny::cspace
