#include "planner_panel.h"

#include <chrono>
#include <sstream>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>

#include <pluginlib/class_list_macros.hpp>

#include "group_joints.h"

namespace canny_rviz {

namespace {
const char* kPlanService = "/canny_planner/plan_path";
const char* kBuildAction = "/canny_planner/build_roadmap_task";

QString planErrorName(int code) {
  using R = canny_msgs::PlanPath::Response;
  switch (code) {
    case R::SUCCESS: return "SUCCESS";
    case R::PLANNING_FAILED: return "PLANNING_FAILED";
    case R::INVALID_MOTION_PLAN: return "INVALID_MOTION_PLAN";
    case R::TIMED_OUT: return "TIMED_OUT";
    case R::START_STATE_IN_COLLISION: return "START_STATE_IN_COLLISION";
    case R::GOAL_IN_COLLISION: return "GOAL_IN_COLLISION";
    case R::INVALID_GROUP_NAME: return "INVALID_GROUP_NAME";
    case R::INVALID_ROBOT_STATE: return "INVALID_ROBOT_STATE";
    case R::FRAME_TRANSFORM_FAILURE: return "FRAME_TRANSFORM_FAILURE";
    case R::ROBOT_MODEL_NOT_LOADED: return "ROBOT_MODEL_NOT_LOADED";
    case R::NO_PATH_EXISTS: return "NO_PATH_EXISTS";
    default: return QString("error %1").arg(code);
  }
}
} // namespace

PlannerPanel::PlannerPanel(QWidget* parent) : rviz::Panel(parent) {
  auto* layout = new QVBoxLayout(this);

  auto* form = new QFormLayout();
  planner_ = new QComboBox(this);
  planner_->addItem("cells");
  planner_->addItem("roadmap");
  planner_->addItem("voronoi");
  planner_->addItem("freeways");
  planner_->setToolTip("cells: certified cell decomposition; roadmap: silhouette roadmap (ch. 4); voronoi: maximum "
                       "clearance (ch. 5; two joints, or three prismatic ones); freeways: traced per request, not complete (what cells "
                       "and roadmap become for more than three coordinates)");
  planTime_ = new QDoubleSpinBox(this);
  planTime_->setRange(0.0, 3600.0);
  planTime_->setSuffix(" s");
  planTime_->setToolTip("allowed_planning_time; 0 = the node's default");
  form->addRow("Planner", planner_);
  form->addRow("Time limit", planTime_);
  layout->addLayout(form);

  start_ = new JointStateEditor("Start", true, this);
  goal_ = new JointStateEditor("Goal", false, this);
  start_->setUseCurrent(true);
  layout->addWidget(start_);
  layout->addWidget(goal_);

  auto* buttons = new QHBoxLayout();
  planButton_ = new QPushButton("Plan", this);
  buildButton_ = new QPushButton("Build roadmap", this);
  cancelButton_ = new QPushButton("Cancel build", this);
  cancelButton_->setEnabled(false);
  force_ = new QCheckBox("force", this);
  force_->setToolTip("Ignore the cached roadmap and rebuild");
  buttons->addWidget(planButton_);
  buttons->addWidget(buildButton_);
  buttons->addWidget(cancelButton_);
  buttons->addWidget(force_);
  layout->addLayout(buttons);

  auto* progressRow = new QHBoxLayout();
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setFormat("%p%");
  stage_ = new QLabel("idle", this);
  progressRow->addWidget(progress_, 1);
  progressRow->addWidget(stage_);
  layout->addLayout(progressRow);

  answer_ = new QLabel("No answer yet.", this);
  answer_->setWordWrap(true);
  answer_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  answer_->setFrameShape(QFrame::StyledPanel);
  layout->addWidget(answer_);

  auto* playRow = new QHBoxLayout();
  playButton_ = new QPushButton("Play path", this);
  playButton_->setEnabled(false);
  stopButton_ = new QPushButton("Stop", this);
  speed_ = new QDoubleSpinBox(this);
  speed_->setRange(0.1, 10.0);
  speed_->setValue(1.0);
  speed_->setSingleStep(0.5);
  speed_->setSuffix(" x");
  playRow->addWidget(playButton_);
  playRow->addWidget(stopButton_);
  playRow->addWidget(speed_);
  layout->addLayout(playRow);

  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch(1);

  connect(planButton_, &QPushButton::clicked, this, &PlannerPanel::onPlan);
  connect(buildButton_, &QPushButton::clicked, this, &PlannerPanel::onBuild);
  connect(cancelButton_, &QPushButton::clicked, this, &PlannerPanel::onCancel);
  connect(playButton_, &QPushButton::clicked, this, &PlannerPanel::onPlay);
  connect(stopButton_, &QPushButton::clicked, this, &PlannerPanel::onStop);
  connect(planner_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] { Q_EMIT configChanged(); });

  for (JointStateEditor* e : {start_, goal_}) {
    connect(e, &JointStateEditor::changed, this, [this] { Q_EMIT configChanged(); });
    connect(e, &JointStateEditor::showRequested, this, [this, e] { publishHold(e->values()); });
    connect(e, &JointStateEditor::loadNamedRequested, this, [this, e](const QString& name) {
      const auto* v = named_.find(name.toStdString());
      if (!v || !e->setValues(*v)) {
        setStatus(QString("named state '%1' does not fit the %2 planning joints").arg(name).arg(groupJoints_.size()), true);
        return;
      }
      e->setUseCurrent(false);
    });
    connect(e, &JointStateEditor::saveNamedRequested, this, [this, e](const QString& name) {
      named_.set(name.toStdString(), e->values());
      refreshNamedStates();
      Q_EMIT configChanged();
    });
  }
}

PlannerPanel::~PlannerPanel() {
  if (pollTimer_) pollTimer_->stop();
  if (worker_.joinable()) worker_.join();
  if (build_ && building_) build_->cancelGoal();
  build_.reset();
}

void PlannerPanel::onInitialize() {
  actionNh_.setCallbackQueue(&actionQueue_);
  build_ = std::make_unique<BuildClient>(actionNh_, kBuildAction, false);
  playPub_ = nh_.advertise<trajectory_msgs::JointTrajectory>("/canny_rviz/play", 1);
  holdPub_ = nh_.advertise<sensor_msgs::JointState>("/canny_rviz/hold", 1, true);

  pollTimer_ = new QTimer(this);
  connect(pollTimer_, &QTimer::timeout, this, &PlannerPanel::pollCallbacks);
  pollTimer_->start(50);

  // robot_description and the group may appear after rviz starts (the node
  // sets group_joints once it has loaded the robot): retry until both are there.
  robotTimer_ = new QTimer(this);
  connect(robotTimer_, &QTimer::timeout, this, &PlannerPanel::tryLoadRobot);
  robotTimer_->start(1000);
  tryLoadRobot();
}

void PlannerPanel::pollCallbacks() { actionQueue_.callAvailable(); }

void PlannerPanel::tryLoadRobot() {
  std::string urdf;
  if (!nh_.getParam("/robot_description", urdf)) {
    setStatus("waiting for /robot_description ...");
    return;
  }
  std::vector<std::string> group;
  if (!nh_.getParam("/canny_planner/group_joints", group)) {
    std::string text;
    if (!nh_.getParam("/canny_planner/group_joints", text)) {
      setStatus("waiting for /canny_planner/group_joints (is canny_planner_node running?) ...");
      return;
    }
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) if (!item.empty()) group.push_back(item);
  }
  std::vector<JointLimits> joints;
  std::string error;
  if (!groupJointLimits(urdf, group, joints, error)) {
    setStatus(QString::fromStdString(error), true);
    ROS_ERROR("canny_rviz: planner panel: %s", error.c_str());
    robotTimer_->stop();  // a bad description does not fix itself; reload rviz after fixing it
    return;
  }
  robotTimer_->stop();
  // Without a saved choice the panel starts on the node's own default planner.
  std::string defaultPlanner;
  if (!plannerFromConfig_ && nh_.getParam("/canny_planner/default_planner", defaultPlanner) &&
      planner_->findText(QString::fromStdString(defaultPlanner)) >= 0)
    planner_->setCurrentText(QString::fromStdString(defaultPlanner));
  groupJoints_.clear();
  for (const auto& j : joints) groupJoints_.push_back(j.name);
  start_->setJoints(joints);
  goal_->setJoints(joints);
  if (!pendingStart_.empty()) start_->setValues(pendingStart_);
  if (!pendingGoal_.empty()) goal_->setValues(pendingGoal_);

  // Named states from the parameter server ({name: [values]}) join the saved ones.
  XmlRpc::XmlRpcValue seeded;
  if (nh_.getParam("/canny_rviz/named_states", seeded) && seeded.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto it = seeded.begin(); it != seeded.end(); ++it) {
      if (it->second.getType() != XmlRpc::XmlRpcValue::TypeArray) continue;
      std::vector<double> v;
      for (int i = 0; i < it->second.size(); ++i) {
        const auto& x = it->second[i];
        if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) v.push_back(static_cast<double>(x));
        else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) v.push_back(static_cast<int>(x));
      }
      if (v.size() == joints.size() && !named_.find(it->first)) named_.set(it->first, v);
    }
  }
  refreshNamedStates();
  robotLoaded_ = true;
  setStatus(QString("%1 planning joints loaded").arg(joints.size()));
  ROS_INFO("canny_rviz: planner panel ready: %zu planning joints", joints.size());
}

void PlannerPanel::refreshNamedStates() {
  start_->setNamedStateNames(named_.names());
  goal_->setNamedStateNames(named_.names());
}

sensor_msgs::JointState PlannerPanel::jointState(const std::vector<double>& values) const {
  sensor_msgs::JointState js;
  js.header.stamp = ros::Time::now();
  js.name = groupJoints_;
  js.position = values;
  return js;
}

void PlannerPanel::publishHold(const std::vector<double>& values) {
  if (!robotLoaded_) return;
  holdPub_.publish(jointState(values));
  setStatus("holding the robot at the chosen state");
}

void PlannerPanel::setStatus(const QString& text, bool error) {
  status_->setText(text);
  status_->setStyleSheet(error ? "color: #c00000;" : "");
}

void PlannerPanel::onPlan() {
  if (!robotLoaded_) {
    setStatus("no planning group yet: waiting for robot_description and the node", true);
    return;
  }
  if (planning_) return;
  if (worker_.joinable()) worker_.join();
  canny_msgs::PlanPath srv;
  if (!start_->useCurrent()) srv.request.start = jointState(start_->values());
  srv.request.goal = jointState(goal_->values());
  srv.request.planner = planner_->currentText().toStdString();
  srv.request.allowed_planning_time = planTime_->value();
  planning_ = true;
  planButton_->setEnabled(false);
  answer_->setText("planning ...");
  worker_ = std::thread([this, srv]() mutable {
    auto t0 = std::chrono::steady_clock::now();
    bool called = ros::service::waitForService(kPlanService, ros::Duration(2.0)) &&
                  ros::service::call(kPlanService, srv);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    QMetaObject::invokeMethod(this, [this, called, srv, seconds] { onPlanDone(called, srv, seconds); },
                              Qt::QueuedConnection);
  });
}

void PlannerPanel::onPlanDone(bool called, const canny_msgs::PlanPath& srv, double seconds) {
  planning_ = false;
  planButton_->setEnabled(true);
  if (!called) {
    answer_->setText(QString("<b>no answer</b>: %1 is not available").arg(kPlanService));
    setStatus("plan_path call failed", true);
    return;
  }
  const auto& r = srv.response;
  bool ok = r.error_code == canny_msgs::PlanPath::Response::SUCCESS;
  QString text;
  text += QString("<b style='color:%1'>%2</b>").arg(ok ? "#008000" : "#c00000", planErrorName(r.error_code));
  if (!r.message.empty()) text += ": " + QString::fromStdString(r.message).toHtmlEscaped();
  text += QString("<br>certified: <b>%1</b>").arg(r.certified ? "yes" : "no");
  if (ok) {
    text += QString("<br>clearance: %1 &nbsp; length: %2 rad/m &nbsp; waypoints: %3")
                .arg(r.clearance, 0, 'g', 4)
                .arg(r.length, 0, 'g', 4)
                .arg(r.trajectory.points.size());
  }
  text += QString("<br>planning time: %1 s (round trip %2 s)").arg(r.planning_time, 0, 'g', 4).arg(seconds, 0, 'g', 4);
  if (!r.roadmap_source.empty()) text += QString(" &nbsp; roadmap: %1").arg(QString::fromStdString(r.roadmap_source));
  answer_->setText(text);
  lastTrajectory_ = r.trajectory;
  playButton_->setEnabled(ok && !lastTrajectory_.points.empty());
  setStatus(ok ? "path ready: press Play path" : "no path");
}

void PlannerPanel::onBuild() {
  if (!build_->isServerConnected()) {
    setStatus(QString("build action %1 is not available").arg(kBuildAction), true);
    return;
  }
  canny_msgs::BuildRoadmapTaskGoal goal;
  goal.planner = planner_->currentText().toStdString();
  goal.force = force_->isChecked();
  building_ = true;
  buildButton_->setEnabled(false);
  cancelButton_->setEnabled(true);
  progress_->setValue(0);
  stage_->setText("starting");
  build_->sendGoal(goal, [this](const actionlib::SimpleClientGoalState& s,
                                const canny_msgs::BuildRoadmapTaskResultConstPtr& r) { onBuildDone(s, r); },
                   BuildClient::SimpleActiveCallback(),
                   [this](const canny_msgs::BuildRoadmapTaskFeedbackConstPtr& f) { onBuildFeedback(f); });
  setStatus(QString("building the %1 roadmap ...").arg(planner_->currentText()));
}

void PlannerPanel::onBuildFeedback(const canny_msgs::BuildRoadmapTaskFeedbackConstPtr& f) {
  progress_->setValue(static_cast<int>(std::lround(std::min(1.0, std::max(0.0, f->progress)) * 1000)));
  stage_->setText(QString::fromStdString(f->stage));
}

void PlannerPanel::onBuildDone(const actionlib::SimpleClientGoalState& state,
                               const canny_msgs::BuildRoadmapTaskResultConstPtr& r) {
  building_ = false;
  buildButton_->setEnabled(true);
  cancelButton_->setEnabled(false);
  stage_->setText(QString::fromStdString(state.toString()).toLower());
  if (!r) {
    setStatus(QString("build ended: %1").arg(QString::fromStdString(state.toString())), true);
    return;
  }
  const auto& s = r->stats;
  if (state == actionlib::SimpleClientGoalState::SUCCEEDED) progress_->setValue(1000);
  QString text = QString("build %1: %2<br>%3 nodes, %4 edges, %5 components; %6 silhouette curves, %7 critical "
                         "points, %8 slices; certified: <b>%9</b>%10; %11 s%12")
                     .arg(QString::fromStdString(state.toString()).toLower(),
                          QString::fromStdString(r->message).toHtmlEscaped())
                     .arg(s.nodes).arg(s.edges).arg(s.components)
                     .arg(s.silhouette_curves).arg(s.critical_points).arg(s.slices)
                     .arg(s.certified ? "yes" : "no")
                     .arg(s.certified ? QString() : QString(" (%1 undecided)").arg(s.undecided))
                     .arg(s.build_time, 0, 'g', 4)
                     .arg(s.loaded_from_cache ? " (from the cache)" : "");
  answer_->setText(text);
  setStatus(state == actionlib::SimpleClientGoalState::SUCCEEDED ? "roadmap ready" : "build did not finish",
            state != actionlib::SimpleClientGoalState::SUCCEEDED);
}

void PlannerPanel::onCancel() {
  if (build_ && building_) {
    build_->cancelGoal();
    stage_->setText("cancelling");
  }
}

void PlannerPanel::onPlay() {
  if (lastTrajectory_.points.empty()) return;
  trajectory_msgs::JointTrajectory t = lastTrajectory_;
  double k = 1.0 / speed_->value();
  for (auto& p : t.points) p.time_from_start = ros::Duration(p.time_from_start.toSec() * k);
  t.header.stamp = ros::Time::now();
  playPub_.publish(t);
  setStatus(QString("playing %1 waypoints over %2 s").arg(t.points.size()).arg(t.points.back().time_from_start.toSec(), 0, 'g', 3));
}

void PlannerPanel::onStop() {
  playPub_.publish(trajectory_msgs::JointTrajectory());
  setStatus("playback stopped");
}

void PlannerPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString planner, named, startText, goalText;
  if (config.mapGetString("Planner", &planner) && planner_->findText(planner) >= 0) {
    planner_->setCurrentText(planner);
    plannerFromConfig_ = true;
  }
  if (config.mapGetString("NamedStates", &named)) named_ = NamedStates::parse(named.toStdString());
  bool current = true;
  if (config.mapGetBool("StartCurrent", &current)) start_->setUseCurrent(current);
  if (config.mapGetString("Start", &startText)) NamedStates::parseValues(startText.toStdString(), pendingStart_);
  if (config.mapGetString("Goal", &goalText)) NamedStates::parseValues(goalText.toStdString(), pendingGoal_);
  float t = 0;
  if (config.mapGetFloat("PlanningTime", &t)) planTime_->setValue(t);
  if (robotLoaded_) {
    if (!pendingStart_.empty()) start_->setValues(pendingStart_);
    if (!pendingGoal_.empty()) goal_->setValues(pendingGoal_);
    refreshNamedStates();
  }
}

void PlannerPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  auto list = [](const std::vector<double>& v) { return QString::fromStdString(NamedStates::formatValues(v)); };
  config.mapSetValue("Planner", planner_->currentText());
  config.mapSetValue("PlanningTime", planTime_->value());
  config.mapSetValue("StartCurrent", start_->useCurrent());
  if (robotLoaded_) {
    config.mapSetValue("Start", list(start_->values()));
    config.mapSetValue("Goal", list(goal_->values()));
  }
  config.mapSetValue("NamedStates", QString::fromStdString(named_.serialize()));
}

} // namespace canny_rviz

PLUGINLIB_EXPORT_CLASS(canny_rviz::PlannerPanel, rviz::Panel)
