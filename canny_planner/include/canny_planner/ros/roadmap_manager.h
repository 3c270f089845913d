#pragma once
/// \file
/// \brief Roadmaps of the node: built in background threads (one per problem
/// key), loaded from and stored to the cache, with progress, cancel and waiting.
/// A newer request for the same planner cancels an older, different build:
/// queries always ask about the current scene.

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "canny_planner/planner/roadmap_service.h"

namespace canny::ros_glue {

enum class BuildState { None, Building, Ready, Failed, Cancelled };
const char* toString(BuildState s);

struct BuildStatus {
  BuildState state = BuildState::None;
  double progress = 0.0;
  std::string stage;
  std::string message;
  std::string key;
  planner::RoadmapHandle handle;
};

class RoadmapManager {
public:
  explicit RoadmapManager(planner::RoadmapServiceOptions options);
  ~RoadmapManager();

  /// Starts loading/building the roadmap of `problem` unless it is ready or
  /// being built (force: rebuild, ignoring the cache). Returns the key.
  std::string request(std::shared_ptr<const constraints::Constraints> problem, const std::string& plannerName,
                      bool force);
  BuildStatus status(const std::string& key) const;
  /// The key request() gives `problem` for the planner (with this manager's options).
  std::string keyOf(const constraints::Constraints& problem, const std::string& plannerName) const;
  /// Waits until the build of `key` is no longer Building or `seconds` pass.
  BuildStatus wait(const std::string& key, double seconds) const;
  void cancel(const std::string& key);
  /// Roadmaps served from the cache (file or memory) so far.
  long cacheHits() const { return cacheHits_; }
  double lastBuildSeconds() const { return lastBuildSeconds_; }

private:
  struct Job {
    BuildStatus status;
    std::atomic<bool> cancel{false};
    std::thread thread;
  };
  void run(std::shared_ptr<Job> job, std::shared_ptr<const constraints::Constraints> problem,
           planner::RoadmapServiceOptions opt, bool force);

  planner::RoadmapServiceOptions options_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::map<std::string, std::string> latestByPlanner_;
  std::atomic<long> cacheHits_{0};
  std::atomic<double> lastBuildSeconds_{0.0};
};

} // namespace canny::ros_glue
