#include "joint_state_editor.h"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

namespace canny_rviz {

JointStateEditor::JointStateEditor(const QString& title, bool allowCurrent, QWidget* parent)
    : QGroupBox(title, parent) {
  auto* layout = new QVBoxLayout(this);
  if (allowCurrent) {
    current_ = new QCheckBox("current state (/joint_states)", this);
    current_->setToolTip("Send an empty start: the node plans from the robot's current joint state.");
    layout->addWidget(current_);
    connect(current_, &QCheckBox::toggled, this, [this](bool on) {
      if (gridHolder_) gridHolder_->setEnabled(!on);
      Q_EMIT changed();
    });
  }
  gridHolder_ = new QWidget(this);
  grid_ = new QGridLayout(gridHolder_);
  grid_->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(gridHolder_);

  auto* namedRow = new QHBoxLayout();
  named_ = new QComboBox(this);
  named_->setToolTip("Named states (saved in the rviz configuration)");
  auto* load = new QPushButton("Load", this);
  auto* show = new QPushButton("Show", this);
  show->setToolTip("Hold the robot at this state (publishes to the joint-state player)");
  namedRow->addWidget(named_, 1);
  namedRow->addWidget(load);
  namedRow->addWidget(show);
  layout->addLayout(namedRow);
  auto* saveRow = new QHBoxLayout();
  saveName_ = new QLineEdit(this);
  saveName_->setPlaceholderText("name");
  auto* save = new QPushButton("Save as", this);
  saveRow->addWidget(saveName_, 1);
  saveRow->addWidget(save);
  layout->addLayout(saveRow);

  connect(load, &QPushButton::clicked, this, [this] {
    if (named_->count() > 0) Q_EMIT loadNamedRequested(named_->currentText());
  });
  connect(save, &QPushButton::clicked, this, [this] {
    QString n = saveName_->text().trimmed();
    if (!n.isEmpty() && !n.contains('=') && !n.contains(';')) Q_EMIT saveNamedRequested(n);
  });
  connect(show, &QPushButton::clicked, this, [this] { Q_EMIT showRequested(); });
}

void JointStateEditor::setJoints(const std::vector<JointLimits>& joints) {
  while (QLayoutItem* item = grid_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  sliders_.clear();
  spins_.clear();
  joints_ = joints;
  for (size_t i = 0; i < joints_.size(); ++i) {
    const auto& j = joints_[i];
    int row = static_cast<int>(i);
    auto* label = new QLabel(QString::fromStdString(j.name), gridHolder_);
    auto* slider = new QSlider(Qt::Horizontal, gridHolder_);
    slider->setRange(0, kSliderSteps);
    auto* spin = new QDoubleSpinBox(gridHolder_);
    spin->setDecimals(3);
    spin->setSingleStep(0.01);
    spin->setRange(j.lower, j.upper);
    spin->setToolTip(QString("[%1, %2]").arg(j.lower).arg(j.upper));
    grid_->addWidget(label, row, 0);
    grid_->addWidget(slider, row, 1);
    grid_->addWidget(spin, row, 2);
    sliders_.push_back(slider);
    spins_.push_back(spin);
    connect(slider, &QSlider::valueChanged, this, [this, row] { onSlider(row); });
    connect(spin, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this, row] { onSpin(row); });
  }
  setValues(std::vector<double>(joints_.size(), 0.0));
}

int JointStateEditor::toSlider(int i, double v) const {
  const auto& j = joints_[i];
  double span = j.upper - j.lower;
  if (!(span > 0)) return 0;
  return static_cast<int>(std::lround((v - j.lower) / span * kSliderSteps));
}

double JointStateEditor::fromSlider(int i, int s) const {
  const auto& j = joints_[i];
  return j.lower + (j.upper - j.lower) * static_cast<double>(s) / kSliderSteps;
}

void JointStateEditor::onSlider(int index) {
  if (updating_) return;
  updating_ = true;
  spins_[index]->setValue(fromSlider(index, sliders_[index]->value()));
  updating_ = false;
  Q_EMIT changed();
}

void JointStateEditor::onSpin(int index) {
  if (updating_) return;
  updating_ = true;
  sliders_[index]->setValue(toSlider(index, spins_[index]->value()));
  updating_ = false;
  Q_EMIT changed();
}

std::vector<double> JointStateEditor::values() const {
  std::vector<double> v;
  for (auto* s : spins_) v.push_back(s->value());
  return v;
}

bool JointStateEditor::setValues(const std::vector<double>& values) {
  if (values.size() != joints_.size()) return false;
  updating_ = true;
  for (size_t i = 0; i < values.size(); ++i) {
    double v = std::min(std::max(values[i], joints_[i].lower), joints_[i].upper);
    spins_[i]->setValue(v);
    sliders_[i]->setValue(toSlider(static_cast<int>(i), v));
  }
  updating_ = false;
  Q_EMIT changed();
  return true;
}

bool JointStateEditor::useCurrent() const { return current_ && current_->isChecked(); }

void JointStateEditor::setUseCurrent(bool on) {
  if (current_) current_->setChecked(on);
}

void JointStateEditor::setNamedStateNames(const std::vector<std::string>& names) {
  QString keep = named_->currentText();
  named_->clear();
  for (const auto& n : names) named_->addItem(QString::fromStdString(n));
  int i = named_->findText(keep);
  if (i >= 0) named_->setCurrentIndex(i);
}

} // namespace canny_rviz
