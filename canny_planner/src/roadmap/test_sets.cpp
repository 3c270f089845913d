#include "canny_planner/roadmap/test_sets.h"

#include <cmath>
#include <map>
#include <utility>

#include "canny_planner/algebra/error.h"

namespace canny::roadmap {

using algebra::Interval;

void Polynomial::add(double coeff, std::vector<int> exps) {
  if (static_cast<int>(exps.size()) != n_)
    throw Error("Polynomial::add: exponent vector has " + std::to_string(exps.size()) +
                " entries, expected " + std::to_string(n_));
  if (coeff == 0.0) return;
  for (auto& t : terms_) {
    if (t.exps == exps) {
      t.coeff += coeff;
      return;
    }
  }
  terms_.push_back({coeff, std::move(exps)});
}

Polynomial Polynomial::derivative(int i) const {
  Polynomial d(n_);
  for (const auto& t : terms_) {
    if (t.exps[i] == 0) continue;
    std::vector<int> e = t.exps;
    double c = t.coeff * e[i];
    e[i] -= 1;
    d.add(c, e);
  }
  return d;
}

double Polynomial::eval(const double* x) const {
  double s = 0.0;
  for (const auto& t : terms_) {
    double p = t.coeff;
    for (int i = 0; i < n_; ++i)
      for (int k = 0; k < t.exps[i]; ++k) p *= x[i];
    s += p;
  }
  return s;
}

Interval Polynomial::evalBox(const Interval* box) const {
  Interval s(0.0);
  for (const auto& t : terms_) {
    Interval p(t.coeff);
    for (int i = 0; i < n_; ++i)
      if (t.exps[i] > 0) p = p * algebra::pow(box[i], t.exps[i]);
    s = s + p;
  }
  return s;
}

Polynomial Polynomial::constant(int n, double c) {
  Polynomial p(n);
  p.add(c, std::vector<int>(n, 0));
  return p;
}

Polynomial Polynomial::coordinate(int n, int i) {
  Polynomial p(n);
  std::vector<int> e(n, 0);
  e[i] = 1;
  p.add(1.0, e);
  return p;
}

Polynomial Polynomial::operator+(const Polynomial& o) const {
  Polynomial r = *this;
  for (const auto& t : o.terms_) r.add(t.coeff, t.exps);
  return r;
}

Polynomial Polynomial::operator*(const Polynomial& o) const {
  Polynomial r(n_);
  for (const auto& a : terms_)
    for (const auto& b : o.terms_) {
      std::vector<int> e(n_);
      for (int i = 0; i < n_; ++i) e[i] = a.exps[i] + b.exps[i];
      r.add(a.coeff * b.coeff, e);
    }
  return r;
}

Polynomial Polynomial::operator*(double s) const {
  Polynomial r(n_);
  for (const auto& t : terms_) r.add(t.coeff * s, t.exps);
  return r;
}

PolynomialSet::PolynomialSet(std::string name, std::vector<Interval> box,
                             std::vector<std::vector<Polynomial>> groups)
    : name_(std::move(name)), n_(static_cast<int>(box.size())), box_(std::move(box)) {
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) throw Error("PolynomialSet " + name_ + ": group " + std::to_string(g) + " is empty");
    std::vector<Leaf> leaves;
    for (size_t j = 0; j < groups[g].size(); ++j) {
      const Polynomial& f = groups[g][j];
      if (f.dimension() != n_)
        throw Error("PolynomialSet " + name_ + ": leaf " + std::to_string(g) + "/" + std::to_string(j) +
                    " has dimension " + std::to_string(f.dimension()) + ", box has " + std::to_string(n_));
      Leaf leaf{f, {}, {}};
      for (int i = 0; i < n_; ++i) leaf.grad.push_back(f.derivative(i));
      for (int i = 0; i < n_; ++i)
        for (int k = 0; k < n_; ++k) leaf.hess.push_back(leaf.grad[i].derivative(k));
      for (int ab = 0; ab < n_ * n_; ++ab)
        for (int i = 0; i < n_; ++i) leaf.third.push_back(leaf.hess[ab].derivative(i));
      leaves.push_back(std::move(leaf));
    }
    leaves_.push_back(std::move(leaves));
  }
}

int PolynomialSet::numLeaves(int group) const { return static_cast<int>(leaves_.at(group).size()); }

const PolynomialSet::Leaf& PolynomialSet::leafAt(int group, int leaf) const {
  if (group < 0 || group >= numGroups() || leaf < 0 || leaf >= numLeaves(group))
    throw Error("PolynomialSet " + name_ + ": no leaf " + std::to_string(group) + "/" + std::to_string(leaf));
  return leaves_[group][leaf];
}

double PolynomialSet::value(int group, int leaf, const double* x) const { return leafAt(group, leaf).f.eval(x); }

void PolynomialSet::gradient(int group, int leaf, const double* x, double* grad) const {
  const Leaf& l = leafAt(group, leaf);
  for (int i = 0; i < n_; ++i) grad[i] = l.grad[i].eval(x);
}

void PolynomialSet::hessian(int group, int leaf, const double* x, double* hess) const {
  const Leaf& l = leafAt(group, leaf);
  for (int i = 0; i < n_ * n_; ++i) hess[i] = l.hess[i].eval(x);
}

void PolynomialSet::hessianBound(int group, int leaf, const Interval* box, Interval* hess) const {
  const Leaf& l = leafAt(group, leaf);
  for (int i = 0; i < n_ * n_; ++i) hess[i] = l.hess[i].evalBox(box);
}

bool PolynomialSet::pieceThirdBound(int group, int piece, const Interval* box, const Interval* dir,
                                    Interval* out) const {
  const Leaf& l = leafAt(group, piece);
  for (int i = 0; i < n_; ++i) {
    Interval s(0.0);
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b < n_; ++b) s = s + l.third[(a * n_ + b) * n_ + i].evalBox(box) * dir[a] * dir[b];
    out[i] = s;
  }
  return true;
}

bool PolynomialSet::pieceThird(int group, int piece, const double* x, const double* dir, double* out) const {
  const Leaf& l = leafAt(group, piece);
  for (int i = 0; i < n_; ++i) {
    double s = 0.0;
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b < n_; ++b) s += l.third[(a * n_ + b) * n_ + i].eval(x) * dir[a] * dir[b];
    out[i] = s;
  }
  return true;
}

void PolynomialSet::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  const Leaf& l = leafAt(group, leaf);
  std::vector<Interval> h(n_ * n_);
  hessianBound(group, leaf, box, h.data());
  std::vector<double> c(n_);
  std::vector<Interval> cb(n_);
  for (int i = 0; i < n_; ++i) {
    c[i] = box[i].mid();
    cb[i] = Interval(c[i]);
  }
  for (int i = 0; i < n_; ++i) {
    Interval mv = l.grad[i].evalBox(cb.data());
    for (int k = 0; k < n_; ++k) mv = mv + h[i * n_ + k] * (box[k] - c[k]);
    grad[i] = algebra::intersect(l.grad[i].evalBox(box), mv);
  }
}

Interval PolynomialSet::bound(int group, int leaf, const Interval* box) const {
  const Leaf& l = leafAt(group, leaf);
  Interval natural = l.f.evalBox(box);
  bool point = true;
  for (int i = 0; i < n_; ++i) point = point && box[i].isPoint();
  if (point) return natural;
  std::vector<Interval> g(n_), cb(n_);
  gradientBound(group, leaf, box, g.data());
  for (int i = 0; i < n_; ++i) cb[i] = Interval(box[i].mid());
  Interval mv = l.f.evalBox(cb.data());
  for (int i = 0; i < n_; ++i) mv = mv + g[i] * (box[i] - cb[i].lo());
  return algebra::intersect(natural, mv);
}

std::string PolynomialSet::leafName(int group, int leaf) const {
  return name_ + " group " + std::to_string(group) + " leaf " + std::to_string(leaf);
}

namespace {

Polynomial squaredNorm(const Eigen::VectorXd& c) {
  int n = static_cast<int>(c.size());
  Polynomial s = Polynomial::constant(n, 0.0);
  for (int i = 0; i < n; ++i) {
    Polynomial d = Polynomial::coordinate(n, i) - Polynomial::constant(n, c[i]);
    s = s + d * d;
  }
  return s;
}

std::vector<Interval> cube(int n, double lo, double hi) { return std::vector<Interval>(n, Interval(lo, hi)); }

}  // namespace

Polynomial ballInside(const Eigen::VectorXd& c, double r) {
  return Polynomial::constant(static_cast<int>(c.size()), r * r) - squaredNorm(c);
}

Polynomial ballOutside(const Eigen::VectorXd& c, double r) {
  return squaredNorm(c) - Polynomial::constant(static_cast<int>(c.size()), r * r);
}

TestSet figure41Solid() {
  const int n = 3;
  Polynomial x = Polynomial::coordinate(n, 0), y = Polynomial::coordinate(n, 1), z = Polynomial::coordinate(n, 2);
  Polynomial ellipsoid = Polynomial::constant(n, 1.0) - x * x * 0.25 - y * y * (1.0 / 1.44) - z * z;
  Eigen::Vector3d d(0.15, 0.1, 1.0);
  d.normalize();
  Polynomial along = x * d[0] + y * d[1] + z * d[2];
  Polynomial hole = x * x + y * y + z * z - along * along - Polynomial::constant(n, 0.16);
  std::vector<Interval> box{Interval(-2.2, 2.2), Interval(-1.4, 1.4), Interval(-1.2, 1.2)};
  return {std::make_shared<PolynomialSet>("figure41", box, std::vector<std::vector<Polynomial>>{{ellipsoid}, {hole}}), 1};
}

TestSet solidTorus(double R, double r) {
  const int n = 3;
  Polynomial x = Polynomial::coordinate(n, 0), y = Polynomial::coordinate(n, 1), z = Polynomial::coordinate(n, 2);
  Polynomial s = x * x + y * y + z * z + Polynomial::constant(n, R * R - r * r);
  Polynomial inside = (x * x + y * y) * (4.0 * R * R) - s * s;
  double e = R + r + 0.2;
  std::vector<Interval> box{Interval(-e, e), Interval(-e, e), Interval(-r - 0.2, r + 0.2)};
  return {std::make_shared<PolynomialSet>("torus", box, std::vector<std::vector<Polynomial>>{{inside}}), 1};
}

TestSet twoBalls() {
  Polynomial a = ballInside(Eigen::Vector3d(-1.0, 0.0, 0.0), 0.6);
  Polynomial b = ballInside(Eigen::Vector3d(1.0, 0.0, 0.0), 0.6);
  std::vector<Interval> box{Interval(-2.0, 2.0), Interval(-1.0, 1.0), Interval(-1.0, 1.0)};
  return {std::make_shared<PolynomialSet>("two_balls", box, std::vector<std::vector<Polynomial>>{{a, b}}), 2};
}

TestSet sphericalShell() {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  return {std::make_shared<PolynomialSet>("shell", cube(3, -1.2, 1.2),
                                          std::vector<std::vector<Polynomial>>{{ballInside(o, 1.0)}, {ballOutside(o, 0.5)}}),
          1};
}

TestSet squareWithDiscs(const std::vector<Eigen::Vector3d>& discs, int expectedComponents) {
  std::vector<std::vector<Polynomial>> groups;
  for (const auto& d : discs) groups.push_back({ballOutside(Eigen::Vector2d(d[0], d[1]), d[2])});
  if (groups.empty()) groups.push_back({Polynomial::constant(2, 1.0)});
  return {std::make_shared<PolynomialSet>("square_discs", cube(2, 0.0, 1.0), groups), expectedComponents};
}

TestSet narrowPassage(double gap) {
  // Disc centres at (0.5, -0.3) and (0.5, 1.3); radii leave `gap` between them at x = 0.5.
  double r = (1.6 - gap) / 2.0;
  TestSet t = squareWithDiscs({Eigen::Vector3d(0.5, -0.3, r), Eigen::Vector3d(0.5, 1.3, r)}, 1);
  return t;
}

TestSet blockedSquare() {
  return squareWithDiscs({Eigen::Vector3d(0.5, 0.0, 0.22), Eigen::Vector3d(0.52, 0.35, 0.22),
                          Eigen::Vector3d(0.48, 0.7, 0.22), Eigen::Vector3d(0.5, 1.0, 0.22),
                          Eigen::Vector3d(0.2, 0.6, 0.08)},
                         2);
}

} // namespace canny::roadmap
