#include "canny_planner/roadmap/angle_chart_set.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "canny_planner/algebra/error.h"

namespace canny::roadmap {

using algebra::Interval;

namespace {

/// tan(pi/8) = sqrt(2) - 1 lies strictly between these two doubles.
constexpr double kEighthLo = 0.41421356237309503;
constexpr double kEighthHi = 0.41421356237309515;
/// Beyond this |v| the ranges are taken as [-1, 1] (the formulas stay valid:
/// theta = 4 atan(v) only winds on).
constexpr double kChartReach = 1.5;

bool reaches(const Interval& v, double lo, double hi) { return v.lo() <= hi && v.hi() >= lo; }

/// Point enclosures of the numerators and the common denominator.
Interval cAt(double x) {
  const Interval v(x), v2 = algebra::sqr(v), d = algebra::sqr(1.0 + v2);
  return (algebra::sqr(1.0 - v2) - 4.0 * v2) / d;
}

Interval sAt(double x) {
  const Interval v(x), v2 = algebra::sqr(v), d = algebra::sqr(1.0 + v2);
  return (4.0 * v * (1.0 - v2)) / d;
}

const Interval kUnit(-1.0, 1.0);

} // namespace

double CircleChart::c(double v) {
  const double v2 = v * v, d = 1.0 + v2;
  return ((1.0 - v2) * (1.0 - v2) - 4.0 * v2) / (d * d);
}

double CircleChart::s(double v) {
  const double v2 = v * v, d = 1.0 + v2;
  return 4.0 * v * (1.0 - v2) / (d * d);
}

void CircleChart::derivatives(double v, double& dc, double& ds, double& ddc, double& dds) {
  // theta = 4 atan(v): w = theta' = 4 / (1 + v^2), w' = -8 v / (1 + v^2)^2.
  const double d = 1.0 + v * v, w = 4.0 / d, dw = -8.0 * v / (d * d);
  const double cv = c(v), sv = s(v);
  dc = -w * sv;
  ds = w * cv;
  ddc = -dw * sv - w * w * cv;
  dds = dw * cv - w * w * sv;
}

Interval CircleChart::c(const Interval& v) {
  if (v.lo() < -kChartReach || v.hi() > kChartReach) return kUnit;
  Interval r = algebra::hull(cAt(v.lo()), cAt(v.hi()));
  if (v.containsZero()) r = algebra::hull(r, Interval(1.0));
  if (reaches(v, 1.0, 1.0) || reaches(v, -1.0, -1.0)) r = algebra::hull(r, Interval(-1.0));
  return algebra::intersect(r, kUnit);
}

Interval CircleChart::s(const Interval& v) {
  if (v.lo() < -kChartReach || v.hi() > kChartReach) return kUnit;
  Interval r = algebra::hull(sAt(v.lo()), sAt(v.hi()));
  if (reaches(v, kEighthLo, kEighthHi)) r = algebra::hull(r, Interval(1.0));
  if (reaches(v, -kEighthHi, -kEighthLo)) r = algebra::hull(r, Interval(-1.0));
  return algebra::intersect(r, kUnit);
}

Interval CircleChart::dc(const Interval& v) { return -(4.0 / (1.0 + algebra::sqr(v))) * s(v); }

Interval CircleChart::ds(const Interval& v) { return (4.0 / (1.0 + algebra::sqr(v))) * c(v); }

double CircleChart::fromCircle(double c, double s) { return std::tan(0.25 * std::atan2(s, c)); }

AngleChartSet::AngleChartSet(std::shared_ptr<const constraints::MinMaxSet> base,
                             std::vector<std::pair<int, int>> circles)
    : base_(std::move(base)), circles_(std::move(circles)) {
  if (!base_) throw Error("AngleChartSet: null base set");
  nb_ = base_->dimension();
  std::vector<int> role(nb_, -1);  // -1 plain, 2k for c of circle k, 2k + 1 for its s
  for (size_t k = 0; k < circles_.size(); ++k) {
    for (int which = 0; which < 2; ++which) {
      const int i = which == 0 ? circles_[k].first : circles_[k].second;
      if (i < 0 || i >= nb_)
        throw Error("AngleChartSet: circle coordinate " + std::to_string(i) + " outside 0.." + std::to_string(nb_ - 1));
      if (role[i] >= 0) throw Error("AngleChartSet: coordinate " + std::to_string(i) + " in two circles");
      role[i] = static_cast<int>(2 * k) + which;
    }
  }
  if (base_->numEqualities() != static_cast<int>(circles_.size()))
    throw Error("AngleChartSet: the base set has " + std::to_string(base_->numEqualities()) + " equalities for " +
                std::to_string(circles_.size()) + " circles (only circle equalities can be charted)");
  for (int i = 0; i < nb_; ++i) {
    if (role[i] >= 0 && role[i] % 2 == 1) continue;  // the s of a circle: no coordinate of its own
    baseOf_.push_back(i);
    circleOf_.push_back(role[i] >= 0 ? role[i] / 2 : -1);
    box_.push_back(role[i] >= 0 ? Interval(-1.0, 1.0) : base_->box()[i]);
  }
  n_ = static_cast<int>(baseOf_.size());
}

std::vector<double> AngleChartSet::lift(const double* x) const {
  std::vector<double> b(nb_);
  for (int i = 0; i < n_; ++i) {
    if (circleOf_[i] < 0) {
      b[baseOf_[i]] = x[i];
    } else {
      const auto& cs = circles_[circleOf_[i]];
      b[cs.first] = CircleChart::c(x[i]);
      b[cs.second] = CircleChart::s(x[i]);
    }
  }
  return b;
}

std::vector<Interval> AngleChartSet::lift(const Interval* box) const {
  std::vector<Interval> b(nb_);
  for (int i = 0; i < n_; ++i) {
    if (circleOf_[i] < 0) {
      b[baseOf_[i]] = box[i];
    } else {
      const auto& cs = circles_[circleOf_[i]];
      b[cs.first] = CircleChart::c(box[i]);
      b[cs.second] = CircleChart::s(box[i]);
    }
  }
  return b;
}

std::vector<double> AngleChartSet::toBase(const std::vector<double>& x) const {
  if (static_cast<int>(x.size()) != n_)
    throw Error("AngleChartSet::toBase: " + std::to_string(x.size()) + " coordinates, expected " + std::to_string(n_));
  return lift(x.data());
}

std::vector<double> AngleChartSet::fromBase(const std::vector<double>& b) const {
  if (static_cast<int>(b.size()) != nb_)
    throw Error("AngleChartSet::fromBase: " + std::to_string(b.size()) + " coordinates, expected " +
                std::to_string(nb_));
  std::vector<double> x(n_);
  for (int i = 0; i < n_; ++i) {
    if (circleOf_[i] < 0) {
      x[i] = b[baseOf_[i]];
    } else {
      const auto& cs = circles_[circleOf_[i]];
      x[i] = CircleChart::fromCircle(b[cs.first], b[cs.second]);
    }
  }
  return x;
}

void AngleChartSet::compose(const double* x, const double* gb, const double* hb, double* grad, double* hess) const {
  // J: base coordinate a by chart coordinate i (one or two entries per column).
  std::vector<double> J(static_cast<size_t>(nb_) * n_, 0.0), second(n_, 0.0);
  for (int i = 0; i < n_; ++i) {
    if (circleOf_[i] < 0) {
      J[static_cast<size_t>(baseOf_[i]) * n_ + i] = 1.0;
      continue;
    }
    const auto& cs = circles_[circleOf_[i]];
    double dc, ds, ddc, dds;
    CircleChart::derivatives(x[i], dc, ds, ddc, dds);
    J[static_cast<size_t>(cs.first) * n_ + i] = dc;
    J[static_cast<size_t>(cs.second) * n_ + i] = ds;
    second[i] = gb[cs.first] * ddc + gb[cs.second] * dds;
  }
  for (int i = 0; i < n_; ++i) {
    double g = 0.0;
    for (int a = 0; a < nb_; ++a) g += gb[a] * J[static_cast<size_t>(a) * n_ + i];
    grad[i] = g;
  }
  if (!hess) return;
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) {
      double h = 0.0;
      for (int a = 0; a < nb_; ++a) {
        const double ja = J[static_cast<size_t>(a) * n_ + i];
        if (ja == 0.0) continue;
        for (int b = 0; b < nb_; ++b) h += ja * hb[static_cast<size_t>(a) * nb_ + b] * J[static_cast<size_t>(b) * n_ + j];
      }
      hess[static_cast<size_t>(i) * n_ + j] = h + (i == j ? second[i] : 0.0);
    }
}

void AngleChartSet::composeBound(const Interval* box, const Interval* gb, Interval* grad) const {
  for (int i = 0; i < n_; ++i) {
    if (circleOf_[i] < 0) {
      grad[i] = gb[baseOf_[i]];
    } else {
      const auto& cs = circles_[circleOf_[i]];
      grad[i] = gb[cs.first] * CircleChart::dc(box[i]) + gb[cs.second] * CircleChart::ds(box[i]);
    }
  }
}

AngleChartSet::Mapped AngleChartSet::mapped(const constraints::MappedBox& b) const {
  Mapped m;
  m.hull = lift(b.hull);
  m.centre = lift(b.centre);
  const size_t k = static_cast<size_t>(b.k);
  m.map.assign(static_cast<size_t>(nb_) * k, Interval(0.0));
  for (int i = 0; i < n_; ++i) {
    const Interval* row = b.map + static_cast<size_t>(i) * k;
    if (circleOf_[i] < 0) {
      std::copy(row, row + k, m.map.begin() + static_cast<long>(baseOf_[i] * k));
      continue;
    }
    // c(v) - c(v0) = c'(zeta) (v - v0) with zeta between v and v0, both in the hull.
    const auto& cs = circles_[circleOf_[i]];
    const Interval dc = CircleChart::dc(b.hull[i]), ds = CircleChart::ds(b.hull[i]);
    for (size_t j = 0; j < k; ++j) {
      m.map[cs.first * k + j] = dc * row[j];
      m.map[cs.second * k + j] = ds * row[j];
    }
  }
  m.bind(b.radius, b.k);
  return m;
}

double AngleChartSet::value(int group, int leaf, const double* x) const {
  const std::vector<double> b = lift(x);
  return base_->value(group, leaf, b.data());
}

double AngleChartSet::rhoAt(const double* x) const {
  const std::vector<double> b = lift(x);
  return base_->rhoAt(b.data());
}

void AngleChartSet::gradientVia(PointDerivative g, int group, int j, const double* x, double* grad) const {
  const std::vector<double> b = lift(x);
  std::vector<double> gb(nb_);
  (base_.get()->*g)(group, j, b.data(), gb.data());
  compose(x, gb.data(), nullptr, grad, nullptr);
}

void AngleChartSet::hessianVia(PointDerivative g, PointDerivative h, int group, int j, const double* x,
                               double* hess) const {
  const std::vector<double> b = lift(x);
  std::vector<double> gb(nb_), hb(static_cast<size_t>(nb_) * nb_), grad(n_);
  (base_.get()->*g)(group, j, b.data(), gb.data());
  (base_.get()->*h)(group, j, b.data(), hb.data());
  compose(x, gb.data(), hb.data(), grad.data(), hess);
}

void AngleChartSet::gradientBoundVia(BoxDerivative g, int group, int j, const Interval* box, Interval* grad) const {
  const std::vector<Interval> b = lift(box);
  std::vector<Interval> gb(nb_);
  (base_.get()->*g)(group, j, b.data(), gb.data());
  composeBound(box, gb.data(), grad);
}

void AngleChartSet::gradient(int group, int leaf, const double* x, double* grad) const {
  gradientVia(&MinMaxSet::gradient, group, leaf, x, grad);
}

void AngleChartSet::hessian(int group, int leaf, const double* x, double* hess) const {
  hessianVia(&MinMaxSet::gradient, &MinMaxSet::hessian, group, leaf, x, hess);
}

Interval AngleChartSet::bound(int group, int leaf, const Interval* box) const {
  const std::vector<Interval> b = lift(box);
  return base_->bound(group, leaf, b.data());
}

void AngleChartSet::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  gradientBoundVia(&MinMaxSet::gradientBound, group, leaf, box, grad);
}

void AngleChartSet::groupBounds(int group, const Interval* box, Interval* out) const {
  const std::vector<Interval> b = lift(box);
  base_->groupBounds(group, b.data(), out);
}

void AngleChartSet::candidatePieces(int group, int leaf, const Interval* box, std::vector<int>& out,
                                    bool* degenerate) const {
  const std::vector<Interval> b = lift(box);
  base_->candidatePieces(group, leaf, b.data(), out, degenerate);
}

double AngleChartSet::pieceValue(int group, int piece, const double* x) const {
  const std::vector<double> b = lift(x);
  return base_->pieceValue(group, piece, b.data());
}

void AngleChartSet::pieceGradient(int group, int piece, const double* x, double* grad) const {
  gradientVia(&MinMaxSet::pieceGradient, group, piece, x, grad);
}

void AngleChartSet::pieceHessian(int group, int piece, const double* x, double* hess) const {
  hessianVia(&MinMaxSet::pieceGradient, &MinMaxSet::pieceHessian, group, piece, x, hess);
}

Interval AngleChartSet::pieceBound(int group, int piece, const Interval* box) const {
  const std::vector<Interval> b = lift(box);
  return base_->pieceBound(group, piece, b.data());
}

void AngleChartSet::pieceGradientBound(int group, int piece, const Interval* box, Interval* grad) const {
  gradientBoundVia(&MinMaxSet::pieceGradientBound, group, piece, box, grad);
}

void AngleChartSet::groupBoundsMapped(int group, const constraints::MappedBox& b, Interval* out) const {
  const Mapped m = mapped(b);
  base_->groupBoundsMapped(group, m.box, out);
}

Interval AngleChartSet::boundMapped(int group, int leaf, const constraints::MappedBox& b) const {
  const Mapped m = mapped(b);
  return base_->boundMapped(group, leaf, m.box);
}

Interval AngleChartSet::pieceBoundMapped(int group, int piece, const constraints::MappedBox& b) const {
  const Mapped m = mapped(b);
  return base_->pieceBoundMapped(group, piece, m.box);
}

void AngleChartSet::maximalLeaves(int group, const Interval* box, std::vector<int>& leaves) const {
  const std::vector<Interval> b = lift(box);
  base_->maximalLeaves(group, b.data(), leaves);
}

bool AngleChartSet::canVanishTogether(int group, int p, int q, const Interval* box) const {
  const std::vector<Interval> b = lift(box);
  return base_->canVanishTogether(group, p, q, b.data());
}

bool AngleChartSet::provenOverlap(int group, const Interval* box) const {
  const std::vector<Interval> b = lift(box);
  return base_->provenOverlap(group, b.data());
}

void AngleChartSet::candidateGroups(const Interval* box, std::vector<int>& out) const {
  const std::vector<Interval> b = lift(box);
  base_->candidateGroups(b.data(), out);
}

} // namespace canny::roadmap
