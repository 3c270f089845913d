#include "canny_planner/ros/planner_node.h"

#include <chrono>
#include <fstream>
#include <map>
#include <sstream>

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <canny_msgs/BuildRoadmap.h>
#include <canny_msgs/BuildRoadmapTaskAction.h>
#include <canny_msgs/CheckPath.h>
#include <canny_msgs/CheckState.h>
#include <canny_msgs/GetRoadmap.h>
#include <canny_msgs/PlanPath.h>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/ros/conversions.h"
#include "canny_planner/ros/markers.h"
#include "canny_planner/ros/roadmap_manager.h"
#include "canny_planner/ros/scene_manager.h"

namespace canny::ros_glue {

namespace {
using Clock = std::chrono::steady_clock;
using PlanRes = canny_msgs::PlanPath::Response;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
} // namespace

struct PlannerNode::Impl {
  ros::NodeHandle nh, pnh;
  // Parameters.
  std::string worldFrame, rootLink, defaultPlanner;
  double defaultPlanningTime = 30.0, velocityScale = 1.0;
  MarkerSettings markers;

  // Problem state, guarded by mutex. `problem` is immutable and shared.
  mutable std::mutex mutex;
  std::string modelError;                 ///< why no robot is loaded (empty when loaded)
  planner::ProblemSpec spec;              ///< robot + group (scene comes from `scene`)
  std::unique_ptr<SceneManager> scene;
  std::shared_ptr<const constraints::Constraints> problem;
  std::shared_ptr<const collision::PathChecker> checker;      ///< full reports (~check_path)
  std::shared_ptr<const collision::PathChecker> planChecker;  ///< free-or-not decisions (planning)
  long problemSceneVersion = -1;
  sensor_msgs::JointState currentState;
  bool haveCurrentState = false;
  std::string lastMarkersKey;
  long lastSceneMarkersVersion = -1;
  std::mutex keyMutex;  ///< guards keyProblem and keys
  std::shared_ptr<const constraints::Constraints> keyProblem;
  std::map<std::string, std::string> keys;  ///< planner -> cache key of keyProblem
  double pointsResolution = 0.05;  ///< m, OcTree cell of the `points` cloud

  std::unique_ptr<RoadmapManager> roadmaps;
  std::unique_ptr<tf2_ros::Buffer> tfBuffer;
  std::unique_ptr<tf2_ros::TransformListener> tfListener;
  tf2_ros::StaticTransformBroadcaster staticTf;
  ros::Publisher roadmapPub, workspacePub, pathPub, scenePub;
  ros::Subscriber objectSub, octomapSub, pointsSub, jointSub;
  ros::ServiceServer planSrv, checkPathSrv, checkStateSrv, getRoadmapSrv, buildSrv;
  std::unique_ptr<actionlib::SimpleActionServer<canny_msgs::BuildRoadmapTaskAction>> buildAction;
  diagnostic_updater::Updater diagnostics;
  ros::Timer diagTimer, markerTimer;

  Impl(ros::NodeHandle& n, ros::NodeHandle& p) : nh(n), pnh(p), diagnostics(n, p) {}

  // ------------------------------------------------------------ setup
  void loadModel() {
    std::string xml;
    if (!nh.getParam("robot_description", xml)) {
      modelError = "parameter robot_description is not set";
      return;
    }
    spec.urdfXml = xml;
    spec.urdfSource = "robot_description";
    std::string robotFile, groupFile;
    pnh.param<std::string>("robot_file", robotFile, "");
    pnh.param<std::string>("group_file", groupFile, "");
    if (!robotFile.empty()) {
      auto slash = robotFile.find_last_of('/');
      spec.urdfBaseDir = slash == std::string::npos ? "." : robotFile.substr(0, slash);
      if (groupFile.empty()) groupFile = cspace::groupSpecPathFor(robotFile);
    }
    try {
      if (!groupFile.empty() && std::ifstream(groupFile).good()) spec.group = cspace::loadGroupSpecFile(groupFile);
      std::string joints;
      pnh.param<std::string>("joints", joints, "");
      if (!joints.empty()) spec.group.joints = planner::splitNames(joints);
      // Build once with an empty scene to validate robot and group early.
      planner::ProblemSpec probe = spec;
      probe.scene.frame = "world";
      auto c = planner::buildProblem(probe);
      rootLink = c->space().robot().linkNames().front();
    } catch (const std::exception& e) {
      modelError = std::string("robot_description: ") + e.what();
    }
  }

  bool resolveFrame(const std::string& frame, const ros::Time& stamp, Eigen::Isometry3d& X, std::string& error) {
    if (frame.empty() || frame == worldFrame || frame == rootLink || frame == "world") {
      X = Eigen::Isometry3d::Identity();
      return true;
    }
    try {
      auto t = tfBuffer->lookupTransform(worldFrame, frame, stamp, ros::Duration(0.5));
      const auto& r = t.transform.rotation;
      const auto& v = t.transform.translation;
      X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
      X.translation() = Eigen::Vector3d(v.x, v.y, v.z);
      return true;
    } catch (const std::exception& e) {
      error = "frame '" + frame + "' cannot be transformed into '" + worldFrame + "': " + e.what();
      return false;
    }
  }

  void loadScene() {
    std::string sceneFile;
    pnh.param<std::string>("scene_file", sceneFile, "");
    geometry::Scene base;
    base.frame = "world";
    if (!sceneFile.empty()) {
      try {
        base = geometry::loadSceneFile(sceneFile);
      } catch (const std::exception& e) {
        ROS_ERROR_STREAM("canny_planner: scene file ignored: " << e.what());
      }
    }
    scene = std::make_unique<SceneManager>(
        base, [this](const std::string& f, const ros::Time& s, Eigen::Isometry3d& X, std::string& e) {
          return resolveFrame(f, s, X, e);
        });
  }

  /// The problem for the current scene, rebuilt when the scene changed. Caller holds mutex.
  std::shared_ptr<const constraints::Constraints> currentProblem(std::string& error) {
    if (!modelError.empty()) {
      error = modelError;
      return nullptr;
    }
    if (!problem || problemSceneVersion != scene->version()) {
      planner::ProblemSpec s = spec;
      s.scene = scene->snapshot();
      try {
        problem = planner::buildProblem(s);
        checker = std::make_shared<const collision::PathChecker>(problem);
        collision::PathCheckOptions decide;
        decide.stopAtFirstCollision = true;
        planChecker = std::make_shared<const collision::PathChecker>(problem, decide);
        problemSceneVersion = scene->version();
      } catch (const std::exception& e) {
        error = std::string("scene rejected: ") + e.what();
        return nullptr;
      }
    }
    return problem;
  }

  // ------------------------------------------------------------ topics
  void onObject(const canny_msgs::CollisionObject::ConstPtr& msg) {
    std::string err;
    bool ok;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ok = scene->apply(*msg, err);
    }
    if (!ok) {
      ROS_WARN_STREAM("canny_planner: collision object rejected: " << err);
      return;
    }
    ROS_INFO_STREAM("canny_planner: scene updated by collision object '" << msg->id << "'");
    startBuild(defaultPlanner, false);
  }

  void onOctomap(const canny_msgs::Octomap::ConstPtr& msg) {
    std::string err;
    bool ok;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ok = scene->apply(*msg, err);
    }
    if (!ok) {
      ROS_WARN_STREAM("canny_planner: octomap rejected: " << err);
      return;
    }
    startBuild(defaultPlanner, false);
  }

  void onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    std::string err;
    bool ok;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ok = scene->apply(*msg, pointsResolution, err);
    }
    if (!ok) {
      ROS_WARN_STREAM_THROTTLE(5.0, "canny_planner: point cloud rejected: " << err);
      return;
    }
    startBuild(defaultPlanner, false);
  }

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    // Merge: joint_states may come from several publishers.
    for (size_t i = 0; i < msg->name.size() && i < msg->position.size(); ++i) {
      bool found = false;
      for (size_t k = 0; k < currentState.name.size(); ++k)
        if (currentState.name[k] == msg->name[i]) {
          currentState.position[k] = msg->position[i];
          found = true;
        }
      if (!found) {
        currentState.name.push_back(msg->name[i]);
        currentState.position.push_back(msg->position[i]);
      }
    }
    haveCurrentState = true;
  }

  // ------------------------------------------------------------ roadmaps
  bool plannerSupported(const std::string& p, std::string& error) const {
    if (planner::knownPlanner(p)) return true;
    error = "unknown planner '" + p + "' (use 'roadmap', 'cells', 'voronoi' or 'freeways')";
    return false;
  }

  /// Starts the build for the current problem; returns the key or "" with error.
  std::string startBuild(const std::string& plannerName, bool force, std::string* error = nullptr) {
    std::string err;
    std::shared_ptr<const constraints::Constraints> p;
    {
      std::lock_guard<std::mutex> lock(mutex);
      p = currentProblem(err);
    }
    if (!p || !plannerSupported(plannerName, err)) {
      if (error) *error = err;
      return "";
    }
    return roadmaps->request(p, plannerName, force);
  }

  void fillStats(const BuildStatus& st, const std::string& plannerName, canny_msgs::RoadmapStats& s) {
    s.key = st.key;
    s.planner = plannerName;
    s.message = st.message;
    if (st.handle.cells) {
      const auto& cs = st.handle.cells->stats();
      s.free_cells = cs.freeCells;
      s.blocked_cells = cs.blockedCells;
      s.undecided_cells = cs.undecidedCells;
      s.components = cs.openComponents;
      s.nodes = cs.freeCells;
      s.build_time = st.handle.fromCache ? 0.0 : cs.seconds;
      s.loaded_from_cache = st.handle.fromCache;
      s.certified = st.handle.certified();
      s.undecided = cs.undecidedCells;
      return;
    }
    if (st.handle.voronoi) {
      const auto& vs = st.handle.voronoi->stats();
      s.dimension = 2;
      s.nodes = vs.nodes;
      s.edges = vs.edges;
      s.components = vs.components;
      s.build_time = vs.seconds;
      s.certified = st.handle.certified();
      s.undecided = vs.junctions + vs.undecided;
      return;
    }
    if (st.handle.freeways) {
      s.dimension = st.handle.set ? st.handle.set->dimension() : 0;
      s.certified = false;
      s.message = (s.message.empty() ? "" : s.message + "; ") +
                  "freeways: more than three coordinates, traced per request from start and goal (not complete)";
      return;
    }
    if (!st.handle.roadmap) return;
    const auto& rm = *st.handle.roadmap;
    s.dimension = rm.rotatedSet().dimension();
    s.strata = rm.stats().strata;
    s.silhouette_curves = rm.stats().silhouetteCurves;
    s.critical_points = rm.stats().criticalPoints;
    s.joins = rm.stats().joins;
    s.slices = rm.stats().slices;
    s.nodes = rm.graph().nodes().size();
    s.edges = rm.graph().edges().size();
    s.components = rm.numComponents();
    s.build_time = st.handle.fromCache ? 0.0 : rm.buildSeconds();
    s.loaded_from_cache = st.handle.fromCache;
    s.certified = rm.certified();
    s.undecided = rm.stats().undecided;
    if (const std::string why = rm.stats().firstUndecided(); !why.empty()) s.message += "; " + why;
  }

  void publishRoadmapMarkers() {
    std::shared_ptr<const constraints::Constraints> p;
    std::string key;
    geometry::Scene sceneNow;
    bool sceneChanged = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      std::string err;
      p = currentProblem(err);
      if (scene && scene->version() != lastSceneMarkersVersion) {
        sceneNow = scene->snapshot();
        lastSceneMarkersVersion = scene->version();
        sceneChanged = true;
      }
    }
    if (sceneChanged) scenePub.publish(sceneMarkers(sceneNow));
    if (!p) return;
    key = keyOf(p, defaultPlanner);
    BuildStatus st = roadmaps->status(key);
    if (st.state != BuildState::Ready || key == lastMarkersKey) return;
    lastMarkersKey = key;
    try {
      if (st.handle.roadmap) {
        roadmapPub.publish(roadmapMarkers(*p, st.handle.roadmap->graph(), markers));
        workspacePub.publish(workspaceMarkers(*p, st.handle.roadmap->graph(), markers));
      } else if (st.handle.cells) {
        roadmapPub.publish(cellMarkers(*p, *st.handle.cells, markers));
      } else if (st.handle.voronoi) {
        roadmapPub.publish(voronoiMarkers(*p, st.handle, markers));
      }
    } catch (const std::exception& e) {
      ROS_WARN_STREAM("canny_planner: markers not published: " << e.what());
    }
  }

  // ------------------------------------------------------------ services
  bool onPlan(canny_msgs::PlanPath::Request& req, PlanRes& res) {
    const auto t0 = Clock::now();
    try {
      planInner(req, res, t0);
    } catch (const std::exception& e) {
      res.error_code = PlanRes::PLANNING_FAILED;
      res.message = std::string("internal error: ") + e.what();
    }
    res.planning_time = since(t0);
    return true;
  }

  void planInner(canny_msgs::PlanPath::Request& req, PlanRes& res, Clock::time_point t0) {
    std::string err;
    std::shared_ptr<const constraints::Constraints> p;
    std::shared_ptr<const collision::PathChecker> chk;
    sensor_msgs::JointState start = req.start;
    {
      std::lock_guard<std::mutex> lock(mutex);
      p = currentProblem(err);
      chk = planChecker;
      if (p && start.name.empty()) {
        if (!haveCurrentState) {
          res.error_code = PlanRes::INVALID_ROBOT_STATE;
          res.message = "start state is empty and no joint_states have been received";
          return;
        }
        start = currentState;
      }
    }
    if (!p) {
      res.error_code = modelError.empty() ? PlanRes::PLANNING_FAILED : PlanRes::ROBOT_MODEL_NOT_LOADED;
      res.message = err;
      return;
    }
    const std::string plannerName = req.planner.empty() ? defaultPlanner : req.planner;
    if (!plannerSupported(plannerName, err)) {
      res.error_code = PlanRes::INVALID_GROUP_NAME;
      res.message = err;
      return;
    }
    const auto names = p->space().valueNames();
    std::vector<double> qs, qg;
    if (!groupValues(start, names, qs, err)) {
      res.error_code = PlanRes::INVALID_ROBOT_STATE;
      res.message = "start: " + err;
      return;
    }
    if (!groupValues(req.goal, names, qg, err)) {
      res.error_code = PlanRes::INVALID_ROBOT_STATE;
      res.message = "goal: " + err;
      return;
    }
    std::string why;
    planner::PlanStatus vs = planner::validateState(*p, qs, "start", why);
    if (vs == planner::PlanStatus::Success) vs = planner::validateState(*p, qg, "goal", why);
    if (vs != planner::PlanStatus::Success) {
      res.error_code = vs == planner::PlanStatus::InvalidState      ? PlanRes::INVALID_ROBOT_STATE
                       : vs == planner::PlanStatus::GoalInCollision ? PlanRes::GOAL_IN_COLLISION
                                                                    : PlanRes::START_STATE_IN_COLLISION;
      res.message = why;
      return;
    }
    const double budget = req.allowed_planning_time > 0 ? req.allowed_planning_time : defaultPlanningTime;
    const std::string key = roadmaps->request(p, plannerName, false);
    BuildStatus st = roadmaps->wait(key, std::max(0.0, budget - since(t0)));
    if (st.state == BuildState::Building) {
      res.error_code = PlanRes::TIMED_OUT;
      res.message = "roadmap still building after " + std::to_string(budget) + " s (progress " +
                    std::to_string(static_cast<int>(100 * st.progress)) + "%, stage " + st.stage +
                    "); the build continues in the background";
      return;
    }
    if (st.state == BuildState::Cancelled) {
      // Builds are cancelled when a newer scene's build replaces them (or by
      // a build action's cancel): this request's scene is gone.
      res.error_code = PlanRes::PLANNING_FAILED;
      res.message = "the roadmap build for this request's scene was cancelled (the scene changed while it "
                    "ran, or a build was cancelled); ask again";
      return;
    }
    if (st.state != BuildState::Ready) {
      res.error_code = PlanRes::PLANNING_FAILED;
      res.message = st.message.empty() ? "no roadmap" : st.message;
      return;
    }
    res.roadmap_source = st.handle.fromCache ? "cache" : "built";
    // The request's time: the cells' refinement (0.5 s, of which 0.1 s first
    // and the rest shared by the tracer and the further refinement) and the
    // separating slice (0.25 s) as usual, then most of what is left for the
    // tracer and more refinement (plan()).
    planner::PlanOptions po;
    po.cellQueryExtraSeconds = std::max(0.0, 0.8 * (budget - since(t0)) - po.cellQuery.maxSeconds - po.sliceSearchSeconds);
    po.freewaySeconds = std::max(0.01, 0.8 * (budget - since(t0)));
    planner::PlanResult r = planner::plan(*p, st.handle, *chk, qs, qg, po);
    res.message = r.message;
    res.certified = r.certified;
    switch (r.status) {
      case planner::PlanStatus::Success: {
        res.error_code = PlanRes::SUCCESS;
        const auto times = planner::timeParametrize(*p, r.waypoints, velocityScale);
        res.trajectory = makeTrajectory(names, r.waypoints, times);
        res.trajectory.header.frame_id = worldFrame;
        res.clearance = r.clearance;
        res.length = r.length;
        pathPub.publish(pathMarkers(*p, r.waypoints, markers));
        break;
      }
      case planner::PlanStatus::NoPathExists: res.error_code = PlanRes::NO_PATH_EXISTS; break;
      case planner::PlanStatus::InvalidState: res.error_code = PlanRes::INVALID_ROBOT_STATE; break;
      case planner::PlanStatus::StartInCollision: res.error_code = PlanRes::START_STATE_IN_COLLISION; break;
      case planner::PlanStatus::GoalInCollision: res.error_code = PlanRes::GOAL_IN_COLLISION; break;
      case planner::PlanStatus::Cancelled: res.error_code = PlanRes::TIMED_OUT; break;
      case planner::PlanStatus::NotFound: res.error_code = PlanRes::PLANNING_FAILED; break;
    }
  }

  bool onCheckState(canny_msgs::CheckState::Request& req, canny_msgs::CheckState::Response& res) {
    using R = canny_msgs::CheckState::Response;
    try {
      std::string err;
      std::shared_ptr<const constraints::Constraints> p;
      {
        std::lock_guard<std::mutex> lock(mutex);
        p = currentProblem(err);
      }
      if (!p) {
        res.error_code = R::ROBOT_MODEL_NOT_LOADED;
        res.message = err;
        return true;
      }
      std::vector<double> q;
      if (!groupValues(req.state, p->space().valueNames(), q, err)) {
        res.error_code = R::INVALID_ROBOT_STATE;
        res.message = err;
        return true;
      }
      std::vector<double> coords;
      try {
        coords = p->space().toCoordinates(q);
      } catch (const std::exception& e) {
        res.error_code = R::INVALID_ROBOT_STATE;
        res.message = e.what();
        return true;
      }
      auto ev = p->evaluate(coords);
      res.error_code = R::SUCCESS;
      res.free = ev.free && ev.certainty == Certainty::Proven;
      res.rho = ev.rho;
      for (const auto& c : ev.critical) res.critical.push_back(c.name);
      res.message = res.free ? "free" : (ev.free ? "touching (within rounding of contact)" : "in collision");
    } catch (const std::exception& e) {
      res.error_code = R::INVALID_ROBOT_STATE;
      res.message = std::string("internal error: ") + e.what();
    }
    return true;
  }

  bool onCheckPath(canny_msgs::CheckPath::Request& req, canny_msgs::CheckPath::Response& res) {
    using R = canny_msgs::CheckPath::Response;
    try {
      std::string err;
      std::shared_ptr<const constraints::Constraints> p;
      std::shared_ptr<const collision::PathChecker> chk;
      {
        std::lock_guard<std::mutex> lock(mutex);
        p = currentProblem(err);
        chk = checker;
      }
      if (!p) {
        res.error_code = R::ROBOT_MODEL_NOT_LOADED;
        res.message = err;
        return true;
      }
      const auto names = p->space().valueNames();
      std::vector<std::vector<double>> w;
      for (size_t i = 0; i < req.trajectory.points.size(); ++i) {
        sensor_msgs::JointState js;
        js.name = req.trajectory.joint_names;
        js.position = req.trajectory.points[i].positions;
        std::vector<double> q;
        if (!groupValues(js, names, q, err)) {
          res.error_code = R::INVALID_ROBOT_STATE;
          res.message = "point " + std::to_string(i) + ": " + err;
          return true;
        }
        w.push_back(q);
      }
      if (w.size() < 2) {
        res.error_code = R::INVALID_MOTION_PLAN;
        res.message = "a trajectory needs at least 2 points, got " + std::to_string(w.size());
        return true;
      }
      std::vector<collision::SegmentReport> reps;
      try {
        if (req.algebraic_linear) {
          std::vector<std::vector<double>> coords;
          for (const auto& q : w) coords.push_back(p->space().toCoordinates(q));
          reps = chk->checkCoordinatePolyline(coords);
        } else {
          reps = chk->checkPolyline(w, collision::Interpolation::JointLinear);
        }
      } catch (const std::exception& e) {
        res.error_code = R::INVALID_ROBOT_STATE;
        res.message = e.what();
        return true;
      }
      res.error_code = R::SUCCESS;
      res.certified = true;
      res.first_contact = -1.0;
      for (size_t i = 0; i < reps.size(); ++i) {
        const auto& r = reps[i];
        res.certified = res.certified && r.certified;
        res.colliding = res.colliding || r.colliding;
        for (const auto& iv : r.intervals) {
          canny_msgs::CollisionInterval ci;
          ci.start = i + iv.first;
          ci.end = i + iv.second;
          res.intervals.push_back(ci);
        }
        for (const auto& c : r.contacts) {
          canny_msgs::Contact m;
          m.s = i + c.s;
          m.type = collision::contactTypeName(c.type);
          m.link = c.link;
          m.obstacle = c.obstacle;
          m.self_collision = c.selfCollision;
          m.link_feature = std::to_string(c.featureRobot);
          m.obstacle_feature = std::to_string(c.featureOther);
          res.contacts.push_back(m);
        }
        if (r.firstContact && res.first_contact < 0) res.first_contact = i + *r.firstContact;
      }
      res.message = res.colliding ? "path collides" + (res.contacts.empty() ? std::string()
                                                        : ": " + res.contacts.front().link + " against " +
                                                              res.contacts.front().obstacle)
                                  : (res.certified ? "path is collision-free (certified)"
                                                   : "no collision found, but not every decision was certified");
    } catch (const std::exception& e) {
      res.error_code = R::INVALID_ROBOT_STATE;
      res.message = std::string("internal error: ") + e.what();
    }
    return true;
  }

  std::string keyFor(const std::string& plannerName, std::string& err) {
    std::shared_ptr<const constraints::Constraints> p;
    {
      std::lock_guard<std::mutex> lock(mutex);
      p = currentProblem(err);
    }
    return p ? keyOf(p, plannerName) : "";
  }

  /// The cache key of a problem for a planner, computed once per problem (the
  /// key decides the prism form, an analysis of every pair): the marker and
  /// diagnostics timers ask for it every second.
  std::string keyOf(const std::shared_ptr<const constraints::Constraints>& p, const std::string& plannerName) {
    std::lock_guard<std::mutex> lock(keyMutex);
    if (p != keyProblem) {
      keyProblem = p;
      keys.clear();
    }
    auto it = keys.find(plannerName);
    if (it != keys.end()) return it->second;
    return keys[plannerName] = roadmaps->keyOf(*p, plannerName);
  }

  bool onGetRoadmap(canny_msgs::GetRoadmap::Request& req, canny_msgs::GetRoadmap::Response& res) {
    using R = canny_msgs::GetRoadmap::Response;
    const std::string plannerName = req.planner.empty() ? defaultPlanner : req.planner;
    std::string err;
    const std::string key = keyFor(plannerName, err);
    if (key.empty() || !plannerSupported(plannerName, err)) {
      res.error_code = R::PLANNING_FAILED;
      res.message = err;
      res.state = "none";
      return true;
    }
    BuildStatus st = roadmaps->status(key);
    res.error_code = R::SUCCESS;
    res.state = toString(st.state);
    res.progress = st.state == BuildState::Ready ? 1.0 : st.progress;
    res.message = st.message.empty() ? st.stage : st.message;
    fillStats(st, plannerName, res.stats);
    if (req.include_graph && st.handle.roadmap) {
      const auto& g = st.handle.roadmap->graph();
      res.graph.stats = res.stats;
      std::vector<int> comp = g.componentLabels();
      for (size_t i = 0; i < g.nodes().size(); ++i) {
        canny_msgs::RoadmapNode n;
        const auto& x = g.nodes()[i].x;
        n.coordinates.assign(x.data(), x.data() + x.size());
        n.kind = roadmap::toString(g.nodes()[i].kind);
        n.component = comp[i];
        res.graph.nodes.push_back(n);
      }
      for (const auto& e : g.edges()) {
        canny_msgs::RoadmapEdge m;
        m.from = e.a;
        m.to = e.b;
        m.kind = roadmap::toString(e.kind);
        m.stratum = -1;
        for (const auto& p : e.polyline) m.points.insert(m.points.end(), p.data(), p.data() + p.size());
        res.graph.edges.push_back(m);
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (problem)
        for (const auto& c : problem->space().coordinates()) res.graph.coordinate_names.push_back(c.name);
    }
    return true;
  }

  bool onBuild(canny_msgs::BuildRoadmap::Request& req, canny_msgs::BuildRoadmap::Response& res) {
    using R = canny_msgs::BuildRoadmap::Response;
    const std::string plannerName = req.planner.empty() ? defaultPlanner : req.planner;
    std::string err;
    const std::string key = startBuild(plannerName, req.force, &err);
    if (key.empty()) {
      res.error_code = R::PLANNING_FAILED;
      res.message = err;
      return true;
    }
    BuildStatus st = req.wait ? roadmaps->wait(key, defaultPlanningTime * 10) : roadmaps->status(key);
    res.error_code = st.state == BuildState::Failed ? R::PLANNING_FAILED
                     : (req.wait && st.state == BuildState::Building) ? R::TIMED_OUT
                                                                      : R::SUCCESS;
    res.message = std::string(toString(st.state)) + (st.message.empty() ? "" : ": " + st.message);
    fillStats(st, plannerName, res.stats);
    return true;
  }

  void onBuildAction(const canny_msgs::BuildRoadmapTaskGoalConstPtr& goal) {
    canny_msgs::BuildRoadmapTaskResult result;
    const std::string plannerName = goal->planner.empty() ? defaultPlanner : goal->planner;
    std::string err;
    const std::string key = startBuild(plannerName, goal->force, &err);
    if (key.empty()) {
      result.error_code = canny_msgs::BuildRoadmap::Response::PLANNING_FAILED;
      result.message = err;
      buildAction->setAborted(result, err);
      return;
    }
    ros::Rate rate(10);
    while (ros::ok()) {
      BuildStatus st = roadmaps->status(key);
      if (buildAction->isPreemptRequested()) {
        roadmaps->cancel(key);
        roadmaps->wait(key, 30.0);
        result.message = "cancelled";
        buildAction->setPreempted(result, "cancelled");
        return;
      }
      canny_msgs::BuildRoadmapTaskFeedback fb;
      fb.progress = st.progress;
      fb.stage = st.stage;
      buildAction->publishFeedback(fb);
      if (st.state != BuildState::Building) {
        fillStats(st, plannerName, result.stats);
        result.message = st.message;
        if (st.state == BuildState::Ready) {
          result.error_code = canny_msgs::BuildRoadmap::Response::SUCCESS;
          buildAction->setSucceeded(result);
        } else {
          result.error_code = canny_msgs::BuildRoadmap::Response::PLANNING_FAILED;
          buildAction->setAborted(result, st.message);
        }
        return;
      }
      rate.sleep();
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::string err;
    const std::string key = keyFor(defaultPlanner, err);
    BuildStatus st = key.empty() ? BuildStatus{} : roadmaps->status(key);
    if (!modelError.empty()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, modelError);
    } else if (st.state == BuildState::Failed) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, st.message);
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, std::string("roadmap ") + toString(st.state));
    }
    stat.add("roadmap state", toString(st.state));
    stat.add("progress", st.progress);
    stat.add("last build time [s]", roadmaps->lastBuildSeconds());
    stat.add("cache hits", roadmaps->cacheHits());
    std::lock_guard<std::mutex> lock(mutex);
    stat.add("scene obstacles", scene ? scene->size() : 0);
  }
};

PlannerNode::PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : impl_(new Impl(nh, pnh)) {
  Impl& m = *impl_;
  pnh.param<std::string>("world_frame", m.worldFrame, "");
  pnh.param<std::string>("default_planner", m.defaultPlanner, "roadmap");
  pnh.param("default_planning_time", m.defaultPlanningTime, 30.0);
  pnh.param("velocity_scale", m.velocityScale, 1.0);
  pnh.param("cspace_scale", m.markers.cspaceScale, 0.25);
  pnh.param<std::string>("trace_link", m.markers.traceLink, "");
  planner::RoadmapServiceOptions ro;
  std::string cacheDir;
  pnh.param<std::string>("cache_dir", cacheDir, ro.cacheDir);
  ro.cacheDir = cacheDir;
  int seed = 1;
  pnh.param("roadmap_seed", seed, 1);
  ro.build.seed = static_cast<std::uint64_t>(seed);
  pnh.param("voronoi_normalize_type_c", ro.normalizeTypeC, false);
  m.roadmaps = std::make_unique<RoadmapManager>(ro);
  m.tfBuffer = std::make_unique<tf2_ros::Buffer>();
  m.tfListener = std::make_unique<tf2_ros::TransformListener>(*m.tfBuffer);

  m.loadModel();
  if (m.worldFrame.empty()) m.worldFrame = "world";
  m.markers.worldFrame = m.worldFrame;
  m.loadScene();
  if (!m.modelError.empty()) {
    ROS_ERROR_STREAM("canny_planner: " << m.modelError << " (the node keeps serving and reports it)");
  } else {
    std::string err;
    std::lock_guard<std::mutex> lock(m.mutex);
    auto p = m.currentProblem(err);
    if (p) {
      pnh.setParam("group_joints", p->space().jointNames());
      ROS_INFO_STREAM("canny_planner: robot '" << p->space().robot().name() << "', " << p->space().dimension()
                                               << "-dimensional configuration space, " << m.scene->size()
                                               << " obstacles");
    } else {
      ROS_ERROR_STREAM("canny_planner: " << err);
    }
  }

  // Frames: world -> root link (identity, the URDF root is the world frame)
  // and world -> canny_cspace (the configuration-space view, beside the robot).
  std::vector<geometry_msgs::TransformStamped> tfs;
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = m.worldFrame;
  t.transform.rotation.w = 1.0;
  if (!m.rootLink.empty() && m.rootLink != m.worldFrame) {
    t.child_frame_id = m.rootLink;
    tfs.push_back(t);
  }
  double cx = 2.5, cy = 0.0, cz = 0.0;
  pnh.param("cspace_offset_x", cx, 2.5);
  pnh.param("cspace_offset_y", cy, 0.0);
  pnh.param("cspace_offset_z", cz, 0.0);
  t.child_frame_id = m.markers.cspaceFrame;
  t.transform.translation.x = cx;
  t.transform.translation.y = cy;
  t.transform.translation.z = cz;
  tfs.push_back(t);
  m.staticTf.sendTransform(tfs);

  m.roadmapPub = pnh.advertise<visualization_msgs::MarkerArray>("roadmap_markers", 1, true);
  m.workspacePub = pnh.advertise<visualization_msgs::MarkerArray>("workspace_markers", 1, true);
  m.pathPub = pnh.advertise<visualization_msgs::MarkerArray>("path_markers", 1, true);
  m.scenePub = pnh.advertise<visualization_msgs::MarkerArray>("scene_markers", 1, true);
  m.objectSub = nh.subscribe("collision_object", 20, &Impl::onObject, impl_.get());
  m.octomapSub = nh.subscribe("octomap", 2, &Impl::onOctomap, impl_.get());
  pnh.param("points_resolution", m.pointsResolution, 0.05);
  m.pointsSub = nh.subscribe("points", 1, &Impl::onPoints, impl_.get());
  m.jointSub = nh.subscribe("joint_states", 20, &Impl::onJointState, impl_.get());
  m.planSrv = pnh.advertiseService("plan_path", &Impl::onPlan, impl_.get());
  m.checkPathSrv = pnh.advertiseService("check_path", &Impl::onCheckPath, impl_.get());
  m.checkStateSrv = pnh.advertiseService("check_state", &Impl::onCheckState, impl_.get());
  m.getRoadmapSrv = pnh.advertiseService("get_roadmap", &Impl::onGetRoadmap, impl_.get());
  m.buildSrv = pnh.advertiseService("build_roadmap", &Impl::onBuild, impl_.get());
  m.buildAction = std::make_unique<actionlib::SimpleActionServer<canny_msgs::BuildRoadmapTaskAction>>(
      pnh, "build_roadmap_task", [this](const canny_msgs::BuildRoadmapTaskGoalConstPtr& g) { impl_->onBuildAction(g); },
      false);
  m.buildAction->start();
  m.diagnostics.setHardwareID("canny_planner");
  m.diagnostics.add("roadmap", impl_.get(), &Impl::diagnose);
  m.diagTimer = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { impl_->diagnostics.update(); });
  m.markerTimer = nh.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { impl_->publishRoadmapMarkers(); });

  bool buildOnStart = true;
  pnh.param("build_on_start", buildOnStart, true);
  if (buildOnStart && m.modelError.empty()) m.startBuild(m.defaultPlanner, false);
}

PlannerNode::~PlannerNode() = default;

} // namespace canny::ros_glue
