#pragma once
/// \file
/// \brief One joint state of the planner panel (start or goal): a slider and
/// a spin box per planning-group joint over its URDF limits, an optional
/// "current state" switch, and the named states (load / save / show).

#include <string>
#include <vector>

#include <QGroupBox>

#include "group_joints.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGridLayout;
class QLineEdit;
class QSlider;

namespace canny_rviz {

class JointStateEditor : public QGroupBox {
  Q_OBJECT
public:
  /// \param[in] allowCurrent show the "current state" switch (start only).
  JointStateEditor(const QString& title, bool allowCurrent, QWidget* parent = nullptr);

  /// Rebuilds the sliders; values start at 0 clamped into each joint's limits.
  void setJoints(const std::vector<JointLimits>& joints);
  const std::vector<JointLimits>& joints() const { return joints_; }
  /// Slider values in joint order.
  std::vector<double> values() const;
  /// Sets the sliders (clamped into the limits); false for a wrong count.
  bool setValues(const std::vector<double>& values);
  /// True when the state is "current state" (empty start in PlanPath).
  bool useCurrent() const;
  void setUseCurrent(bool on);
  /// Refreshes the list of named states offered for loading.
  void setNamedStateNames(const std::vector<std::string>& names);

Q_SIGNALS:
  void loadNamedRequested(const QString& name);
  void saveNamedRequested(const QString& name);
  void showRequested();
  void changed();

private Q_SLOTS:
  void onSlider(int index);
  void onSpin(int index);

private:
  static constexpr int kSliderSteps = 1000;
  int toSlider(int i, double v) const;
  double fromSlider(int i, int s) const;

  std::vector<JointLimits> joints_;
  std::vector<QSlider*> sliders_;
  std::vector<QDoubleSpinBox*> spins_;
  QCheckBox* current_ = nullptr;
  QComboBox* named_ = nullptr;
  QLineEdit* saveName_ = nullptr;
  QGridLayout* grid_ = nullptr;
  QWidget* gridHolder_ = nullptr;
  bool updating_ = false;
};

} // namespace canny_rviz
