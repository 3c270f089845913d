#pragma once
/// \file
/// \brief The canny_planner panel for rviz: choose the planner (roadmap,
/// voronoi), set start and goal (current state, sliders over the URDF
/// limits, named states), plan (PlanPath), build the roadmap through the
/// build action (progress, cancel), read the last answer (error, certified,
/// clearance, length, timing) and play the planned path through the
/// joint-state player (canny_rviz/scripts/joint_state_player.py).
///
/// Service calls run on a worker thread so rviz keeps drawing during a long
/// plan; the answer comes back to the GUI thread by a queued call. The action
/// client's callbacks run on a private callback queue polled by a Qt timer,
/// i.e. in the GUI thread as well.

#ifndef Q_MOC_RUN
#include <atomic>
#include <memory>
#include <thread>

#include <actionlib/client/simple_action_client.h>
#include <canny_msgs/BuildRoadmapTaskAction.h>
#include <canny_msgs/PlanPath.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rviz/panel.h>
#include <trajectory_msgs/JointTrajectory.h>
#endif

#include "joint_state_editor.h"
#include "named_states.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;

namespace canny_rviz {

class PlannerPanel : public rviz::Panel {
  Q_OBJECT
public:
  explicit PlannerPanel(QWidget* parent = nullptr);
  ~PlannerPanel() override;

  void onInitialize() override;
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;

private Q_SLOTS:
  void tryLoadRobot();
  void onPlan();
  void onBuild();
  void onCancel();
  void onPlay();
  void onStop();
  void pollCallbacks();

private:
  using BuildClient = actionlib::SimpleActionClient<canny_msgs::BuildRoadmapTaskAction>;

  void onPlanDone(bool called, const canny_msgs::PlanPath& srv, double seconds);
  void onBuildDone(const actionlib::SimpleClientGoalState& state,
                   const canny_msgs::BuildRoadmapTaskResultConstPtr& result);
  void onBuildFeedback(const canny_msgs::BuildRoadmapTaskFeedbackConstPtr& feedback);
  void refreshNamedStates();
  void publishHold(const std::vector<double>& values);
  sensor_msgs::JointState jointState(const std::vector<double>& values) const;
  void setStatus(const QString& text, bool error = false);

  ros::NodeHandle nh_;
  ros::CallbackQueue actionQueue_;
  ros::NodeHandle actionNh_;
  std::unique_ptr<BuildClient> build_;
  ros::Publisher playPub_, holdPub_;
  std::thread worker_;
  std::atomic<bool> planning_{false};
  bool building_ = false;
  bool robotLoaded_ = false;
  bool plannerFromConfig_ = false;  ///< the rviz configuration chose the planner
  std::vector<std::string> groupJoints_;
  trajectory_msgs::JointTrajectory lastTrajectory_;
  NamedStates named_;
  // Values from the rviz config, applied once the robot is known.
  std::vector<double> pendingStart_, pendingGoal_;

  QComboBox* planner_ = nullptr;
  QDoubleSpinBox* planTime_ = nullptr;
  JointStateEditor* start_ = nullptr;
  JointStateEditor* goal_ = nullptr;
  QPushButton* planButton_ = nullptr;
  QPushButton* buildButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QCheckBox* force_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* stage_ = nullptr;
  QLabel* answer_ = nullptr;
  QPushButton* playButton_ = nullptr;
  QPushButton* stopButton_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* robotTimer_ = nullptr;
  QTimer* pollTimer_ = nullptr;
};

} // namespace canny_rviz
