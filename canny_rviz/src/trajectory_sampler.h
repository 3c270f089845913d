#pragma once
/// \file
/// \brief Playback of a planned path: joint values at a time, linear in joint
/// values between waypoints (what the planner certifies as executed, DESIGN §6).

#include <string>
#include <vector>

namespace canny_rviz {

class TrajectorySampler {
public:
  /// \param[in] times strictly or weakly increasing, one per waypoint (s).
  /// \param[in] points one vector of joint values per waypoint, all the same size.
  /// \returns false with `error` when the sizes disagree, the path is empty
  ///          or the times decrease.
  bool reset(const std::vector<double>& times, const std::vector<std::vector<double>>& points, std::string& error);
  /// Values at t; before the first time the first waypoint, after the last
  /// the last. Precondition: reset() returned true.
  std::vector<double> at(double t) const;
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  bool empty() const { return times_.empty(); }

private:
  std::vector<double> times_;
  std::vector<std::vector<double>> points_;
};

} // namespace canny_rviz
