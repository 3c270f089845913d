#include "trajectory_sampler.h"

#include <algorithm>

namespace canny_rviz {

bool TrajectorySampler::reset(const std::vector<double>& times, const std::vector<std::vector<double>>& points,
                              std::string& error) {
  if (times.empty() || times.size() != points.size()) {
    error = "a trajectory needs one time per waypoint and at least one waypoint (got " +
            std::to_string(times.size()) + " times, " + std::to_string(points.size()) + " waypoints)";
    return false;
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != points[0].size()) {
      error = "waypoint " + std::to_string(i) + " has " + std::to_string(points[i].size()) + " values, waypoint 0 has " +
              std::to_string(points[0].size());
      return false;
    }
    if (i > 0 && times[i] < times[i - 1]) {
      error = "time_from_start decreases at waypoint " + std::to_string(i);
      return false;
    }
  }
  times_ = times;
  points_ = points;
  return true;
}

std::vector<double> TrajectorySampler::at(double t) const {
  if (t <= times_.front()) return points_.front();
  if (t >= times_.back()) return points_.back();
  // First waypoint with a time after t; its predecessor starts the segment.
  size_t k = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  double t0 = times_[k - 1], t1 = times_[k];
  double a = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  std::vector<double> out(points_[k].size());
  for (size_t j = 0; j < out.size(); ++j) out[j] = points_[k - 1][j] + a * (points_[k][j] - points_[k - 1][j]);
  return out;
}

} // namespace canny_rviz
