// joint_state_player: the joint-state source of the canny_planner demo.
//
// Publishes sensor_msgs/JointState on /joint_states at ~rate Hz (default 30)
// for every revolute, continuous and prismatic joint of robot_description
// that is not a mimic joint (robot_state_publisher computes those):
// - at rest it holds a state: 0 clamped into each joint's limits, ~initial
//   ({joint: value}) where given, or the last JointState received on
//   /canny_rviz/hold (names may be a subset);
// - a trajectory_msgs/JointTrajectory on /canny_rviz/play is played back in
//   real time, linear in joint values between waypoints by time_from_start;
//   the last waypoint is then held. An empty trajectory stops playback.
// With ~publish_world_tf (default true) it also publishes the static identity
// transform ~world_frame (default "world") -> URDF root link when they differ,
// so the demo's fixed frame exists without further setup.
// The planner panel publishes both topics; `rostopic pub` works as well.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>

#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <urdf/model.h>

#include "trajectory_sampler.h"

namespace {

struct PlayedJoint {
  std::string name;
  double lower, upper;
};

class Player {
public:
  Player(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    std::string xml;
    if (!nh.getParam("robot_description", xml) || !model_.initString(xml))
      throw std::runtime_error("robot_description is missing or not a valid URDF");
    std::function<void(const urdf::LinkConstSharedPtr&)> walk = [&](const urdf::LinkConstSharedPtr& link) {
      for (const auto& child : link->child_links) {
        const auto& j = child->parent_joint;
        if (j && !j->mimic &&
            (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::PRISMATIC ||
             j->type == urdf::Joint::CONTINUOUS)) {
          PlayedJoint p{j->name, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
          if (j->type != urdf::Joint::CONTINUOUS && j->limits) {
            p.lower = j->limits->lower;
            p.upper = j->limits->upper;
          }
          joints_.push_back(p);
        }
        walk(child);
      }
    };
    walk(model_.getRoot());
    std::map<std::string, double> initial;
    pnh.getParam("initial", initial);
    for (const auto& j : joints_) {
      double v = initial.count(j.name) ? initial[j.name] : 0.0;
      state_[j.name] = std::min(std::max(v, j.lower), j.upper);
    }

    bool worldTf = true;
    std::string world = "world";
    pnh.param("publish_world_tf", worldTf, worldTf);
    pnh.param("world_frame", world, world);
    const std::string root = model_.getRoot()->name;
    if (worldTf && root != world) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = world;
      t.child_frame_id = root;
      t.transform.rotation.w = 1.0;
      staticTf_.sendTransform(t);
    }

    double rate = 30.0;
    pnh.param("rate", rate, rate);
    pub_ = nh.advertise<sensor_msgs::JointState>("/joint_states", 10);
    hold_ = nh.subscribe("/canny_rviz/hold", 1, &Player::onHold, this);
    play_ = nh.subscribe("/canny_rviz/play", 1, &Player::onPlay, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / std::max(1.0, rate)), &Player::tick, this);
    ROS_INFO("joint_state_player: %zu joints of %s", joints_.size(), model_.getName().c_str());
  }

private:
  void onHold(const sensor_msgs::JointState& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    playing_ = false;
    for (size_t i = 0; i < msg.name.size() && i < msg.position.size(); ++i)
      if (state_.count(msg.name[i])) state_[msg.name[i]] = msg.position[i];
  }

  void onPlay(const trajectory_msgs::JointTrajectory& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg.points.empty()) {
      playing_ = false;
      return;
    }
    for (const auto& n : msg.joint_names) {
      if (!state_.count(n)) {
        ROS_WARN("joint_state_player: trajectory names joint '%s', which robot_description does not move", n.c_str());
        return;
      }
    }
    std::vector<double> times;
    std::vector<std::vector<double>> points;
    for (const auto& p : msg.points) {
      times.push_back(p.time_from_start.toSec());
      points.push_back(p.positions);
    }
    std::string error;
    if (!sampler_.reset(times, points, error) || points.front().size() != msg.joint_names.size()) {
      ROS_WARN("joint_state_player: not playing: %s", error.empty() ? "waypoint size differs from joint_names" : error.c_str());
      playing_ = false;
      return;
    }
    names_ = msg.joint_names;
    started_ = ros::Time::now();
    playing_ = true;
    ROS_INFO("joint_state_player: playing %zu waypoints over %.2f s", points.size(), sampler_.duration());
  }

  void tick(const ros::TimerEvent&) {
    sensor_msgs::JointState out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (playing_) {
        double t = (ros::Time::now() - started_).toSec();
        auto v = sampler_.at(t);
        for (size_t i = 0; i < names_.size(); ++i) state_[names_[i]] = v[i];
        if (t >= sampler_.duration()) playing_ = false;
      }
      out.header.stamp = ros::Time::now();
      for (const auto& j : joints_) {
        out.name.push_back(j.name);
        out.position.push_back(state_[j.name]);
      }
    }
    pub_.publish(out);
  }

  urdf::Model model_;
  std::vector<PlayedJoint> joints_;
  std::map<std::string, double> state_;
  std::mutex mutex_;
  bool playing_ = false;
  canny_rviz::TrajectorySampler sampler_;
  std::vector<std::string> names_;
  ros::Time started_;
  ros::Publisher pub_;
  ros::Subscriber hold_, play_;
  ros::Timer timer_;
  tf2_ros::StaticTransformBroadcaster staticTf_;
};

} // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "joint_state_player");
  ros::NodeHandle nh, pnh("~");
  try {
    Player player(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("joint_state_player: %s", e.what());
    return 1;
  }
  return 0;
}
