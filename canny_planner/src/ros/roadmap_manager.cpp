#include "canny_planner/ros/roadmap_manager.h"

#include <chrono>
#include <filesystem>

#include <ros/console.h>

namespace canny::ros_glue {

const char* toString(BuildState s) {
  switch (s) {
    case BuildState::None: return "none";
    case BuildState::Building: return "building";
    case BuildState::Ready: return "ready";
    case BuildState::Failed: return "failed";
    case BuildState::Cancelled: return "cancelled";
  }
  return "?";
}

RoadmapManager::RoadmapManager(planner::RoadmapServiceOptions options) : options_(std::move(options)) {}

RoadmapManager::~RoadmapManager() {
  std::map<std::string, std::shared_ptr<Job>> jobs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs = jobs_;
  }
  for (auto& kv : jobs) kv.second->cancel = true;
  for (auto& kv : jobs)
    if (kv.second->thread.joinable()) kv.second->thread.join();
}

std::string RoadmapManager::keyOf(const constraints::Constraints& problem, const std::string& plannerName) const {
  planner::RoadmapServiceOptions opt = options_;
  opt.planner = plannerName;
  return planner::roadmapKey(problem, opt);
}

std::string RoadmapManager::request(std::shared_ptr<const constraints::Constraints> problem,
                                    const std::string& plannerName, bool force) {
  planner::RoadmapServiceOptions opt = options_;
  opt.planner = plannerName;
  const std::string key = keyOf(*problem, plannerName);
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = jobs_.find(key);
  if (it != jobs_.end()) {
    const BuildState s = it->second->status.state;
    if (s == BuildState::Building) return key;
    if (s == BuildState::Ready && !force) {
      ++cacheHits_;
      return key;
    }
    if (it->second->thread.joinable()) it->second->thread.join();
  }
  // A different, older build for this planner is obsolete now.
  auto prev = latestByPlanner_.find(plannerName);
  if (prev != latestByPlanner_.end() && prev->second != key) {
    auto old = jobs_.find(prev->second);
    if (old != jobs_.end() && old->second->status.state == BuildState::Building) old->second->cancel = true;
  }
  latestByPlanner_[plannerName] = key;
  auto job = std::make_shared<Job>();
  job->status.state = BuildState::Building;
  job->status.key = key;
  job->status.stage = "starting";
  jobs_[key] = job;
  job->thread = std::thread(&RoadmapManager::run, this, job, problem, opt, force);
  return key;
}

void RoadmapManager::run(std::shared_ptr<Job> job, std::shared_ptr<const constraints::Constraints> problem,
                         planner::RoadmapServiceOptions opt, bool force) {
  auto update = [&](double fraction, const std::string& stage) {
    std::lock_guard<std::mutex> lock(mutex_);
    job->status.progress = fraction;
    job->status.stage = stage;
    changed_.notify_all();
  };
  opt.build.progress = update;
  opt.build.cancel = &job->cancel;
  BuildStatus result = job->status;
  try {
    planner::RoadmapHandle h;
    if (!force) {
      update(0.0, "cache");
      h = planner::loadCachedRoadmap(problem, opt);
      if (!h.cacheNote.empty()) ROS_WARN_STREAM("canny_planner: " << h.cacheNote << "; rebuilding");
    }
    if (h) {
      ++cacheHits_;
    } else {
      planner::RoadmapServiceOptions buildOpt = opt;
      buildOpt.cacheDir.clear();
      h = planner::obtainRoadmap(problem, buildOpt);
      // Diagrams are rebuilt; freeways are traced per request.
      if (!h.cancelled() && !opt.cacheDir.empty() && !h.voronoi && (h.cells || !h.freeways)) {
        try {
          std::error_code ec;
          std::filesystem::create_directories(opt.cacheDir, ec);
          planner::saveRoadmapFile(h, opt.cacheDir + "/" + h.key + ".roadmap");
        } catch (const std::exception& e) {
          ROS_WARN_STREAM("canny_planner: roadmap not cached: " << e.what());
        }
      }
      lastBuildSeconds_ = h.buildSeconds();
    }
    result.handle = h;
    if (h.cancelled()) {
      result.state = BuildState::Cancelled;
      result.message = "build cancelled";
    } else {
      result.state = BuildState::Ready;
      result.progress = 1.0;
      result.stage = "done";
      result.message = h.fromCache ? "loaded from cache" : "built";
    }
  } catch (const std::exception& e) {
    result.state = BuildState::Failed;
    result.message = std::string("roadmap build failed: ") + e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  result.key = job->status.key;
  job->status = result;
  changed_.notify_all();
}

BuildStatus RoadmapManager::status(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = jobs_.find(key);
  if (it == jobs_.end()) {
    BuildStatus s;
    s.key = key;
    return s;
  }
  return it->second->status;
}

BuildStatus RoadmapManager::wait(const std::string& key, double seconds) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  auto it = jobs_.find(key);
  if (it == jobs_.end()) return BuildStatus{};
  auto job = it->second;
  changed_.wait_until(lock, deadline, [&] { return job->status.state != BuildState::Building; });
  return job->status;
}

void RoadmapManager::cancel(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = jobs_.find(key);
  if (it != jobs_.end()) it->second->cancel = true;
}

} // namespace canny::ros_glue
