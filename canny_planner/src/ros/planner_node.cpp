#include "canny_planner/ros/planner_node.h"

#include <urdf_parser/urdf_parser.h>

#include <canny_msgs/CheckState.h>

namespace canny::ros_glue {

struct PlannerNode::Impl {
  ros::NodeHandle nh;
  ros::NodeHandle pnh;
  std::mutex mutex;
  urdf::ModelInterfaceSharedPtr urdf;
  std::string urdfError;
  ros::ServiceServer checkState;

  bool onCheckState(canny_msgs::CheckState::Request& req, canny_msgs::CheckState::Response& res) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!urdf) {
      res.error_code = canny_msgs::CheckState::Response::ROBOT_MODEL_NOT_LOADED;
      res.message = urdfError;
      return true;
    }
    res.error_code = canny_msgs::CheckState::Response::INVALID_ROBOT_STATE;
    res.message = "state checking arrives with the constraints layer";
    return true;
  }
};

PlannerNode::PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : impl_(new Impl) {
  impl_->nh = nh;
  impl_->pnh = pnh;
  std::string xml;
  if (!nh.getParam("robot_description", xml)) {
    impl_->urdfError = "parameter robot_description is not set";
  } else {
    impl_->urdf = urdf::parseURDF(xml);
    if (!impl_->urdf) impl_->urdfError = "robot_description is not a valid URDF";
  }
  if (!impl_->urdf) ROS_ERROR_STREAM("canny_planner: " << impl_->urdfError);
  impl_->checkState = pnh.advertiseService("check_state", &Impl::onCheckState, impl_.get());
}

PlannerNode::~PlannerNode() = default;

} // namespace canny::ros_glue
