#include "canny_planner/roadmap/transformed_set.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include <Eigen/QR>

#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/homogeneous_transform.h"

namespace canny::roadmap {

using algebra::Interval;

using constraints::radiusAbout;

std::vector<Interval> multiplyEnclose(const Eigen::MatrixXd& M, const Interval* X) {
  std::vector<Interval> out(M.rows());
  for (int i = 0; i < M.rows(); ++i) {
    Interval s(0.0);
    for (int j = 0; j < M.cols(); ++j) s = s + Interval(M(i, j)) * X[j];
    out[i] = s;
  }
  return out;
}

Eigen::MatrixXd genericRotation(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = gauss(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  Eigen::MatrixXd Q = qr.householderQ();
  return Q;
}


// ---------------------------------------------------------------- RotatedSet

RotatedSet::RotatedSet(std::shared_ptr<const constraints::MinMaxSet> base, Eigen::MatrixXd Q)
    : base_(std::move(base)), n_(base_->dimension()), Q_(std::move(Q)) {
  if (Q_.rows() != n_ || Q_.cols() != n_)
    throw Error("RotatedSet: rotation is " + std::to_string(Q_.rows()) + "x" + std::to_string(Q_.cols()) +
                ", set dimension is " + std::to_string(n_));
  if (base_->numEqualities() != 0)
    throw Error("RotatedSet: equality constraints (manifold charts) are not supported by the roadmap yet");
  if (static_cast<int>(base_->box().size()) != n_) throw Error("RotatedSet: base box size differs from dimension");
  Qt_ = Q_.transpose();
  qtRows_.resize(static_cast<size_t>(n_) * n_);
  for (int i = 0; i < n_; ++i)
    for (int k = 0; k < n_; ++k) qtRows_[static_cast<size_t>(i) * n_ + k] = Interval(Qt_(i, k));
  box_ = multiplyEnclose(Q_, base_->box().data());
  // A margin keeps S (and its vertices on the rotated box's extreme points)
  // in the interior of the box, where Krawczyk proofs can hold.
  for (auto& b : box_) {
    double w = 1e-3 * b.width() + 1e-9;
    b = Interval(b.lo() - w, b.hi() + w);
  }
}

std::vector<Interval> RotatedSet::baseBox(const Interval* box) const { return multiplyEnclose(Qt_, box); }

RotatedSet::Mapped RotatedSet::mapped(const Interval* box) const {
  Mapped m;
  m.hull = baseBox(box);
  std::vector<Interval> mid(n_);
  m.radius.resize(n_);
  for (int k = 0; k < n_; ++k) {
    const double c = box[k].mid();
    mid[k] = Interval(c);
    m.radius[k] = radiusAbout(box[k], mid[k]);
  }
  m.centre = multiplyEnclose(Qt_, mid.data());
  m.box.hull = m.hull.data();
  m.box.centre = m.centre.data();
  m.box.map = qtRows_.data();
  m.box.radius = m.radius.data();
  m.box.k = n_;
  return m;
}

int RotatedSet::numLeaves(int group) const { return isFace(group) ? 1 : base_->numLeaves(group); }

namespace {
// Face f of the base box: coordinate f/2, sign +1 (x - lo) for even f, -1 (hi - x) for odd f.
struct Face {
  int coord;
  double sign;
  double offset;
};
Face faceOf(const std::vector<Interval>& box, int f) {
  int i = f / 2;
  return (f % 2 == 0) ? Face{i, 1.0, -box[i].lo()} : Face{i, -1.0, box[i].hi()};
}
}  // namespace

double RotatedSet::value(int group, int leaf, const double* y) const {
  Eigen::Map<const Eigen::VectorXd> yv(y, n_);
  Eigen::VectorXd x = Qt_ * yv;
  if (isFace(group)) {
    Face f = faceOf(base_->box(), group - base_->numGroups());
    return f.sign * x[f.coord] + f.offset;
  }
  return base_->value(group, leaf, x.data());
}

void RotatedSet::gradient(int group, int leaf, const double* y, double* grad) const {
  if (isFace(group)) return faceGradient(group, grad);
  Eigen::VectorXd x = Qt_ * Eigen::Map<const Eigen::VectorXd>(y, n_), gx(n_);
  base_->gradient(group, leaf, x.data(), gx.data());
  Eigen::Map<Eigen::VectorXd>(grad, n_) = Q_ * gx;
}

void RotatedSet::hessian(int group, int leaf, const double* y, double* hess) const {
  if (isFace(group)) return std::fill(hess, hess + n_ * n_, 0.0);
  Eigen::VectorXd x = Qt_ * Eigen::Map<const Eigen::VectorXd>(y, n_);
  std::vector<double> Hx(n_ * n_);
  base_->hessian(group, leaf, x.data(), Hx.data());
  rotateHessian(Hx.data(), hess);
}

Interval RotatedSet::bound(int group, int leaf, const Interval* box) const {
  if (isFace(group)) {
    std::vector<Interval> X = baseBox(box);
    Face f = faceOf(base_->box(), group - base_->numGroups());
    return Interval(f.sign) * X[f.coord] + Interval(f.offset);
  }
  const Mapped m = mapped(box);
  return base_->boundMapped(group, leaf, m.box);
}

void RotatedSet::groupBounds(int group, const Interval* box, Interval* out) const {
  if (isFace(group)) {
    out[0] = bound(group, 0, box);
    return;
  }
  const Mapped m = mapped(box);
  base_->groupBoundsMapped(group, m.box, out);
}

void RotatedSet::maximalLeaves(int group, const Interval* box, std::vector<int>& leaves) const {
  if (isFace(group)) return;
  const Mapped m = mapped(box);
  base_->maximalLeavesMapped(group, m.box, leaves);
}

bool RotatedSet::canVanishTogether(int group, int p, int q, const Interval* box) const {
  if (isFace(group)) return true;
  const Mapped m = mapped(box);
  return base_->canVanishTogetherMapped(group, p, q, m.box);
}

bool RotatedSet::contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const {
  return !isFace(group) && base_->contactCurves(group, p, q, out);
}

void RotatedSet::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  if (isFace(group)) return faceGradientBound(group, grad);
  std::vector<Interval> X = baseBox(box), gx(n_);
  base_->gradientBound(group, leaf, X.data(), gx.data());
  rotateGradientBound(gx.data(), grad);
}

void RotatedSet::hessianBound(int group, int leaf, const Interval* box, Interval* hess) const {
  if (isFace(group)) return std::fill(hess, hess + n_ * n_, Interval(0.0));
  if (!base_->providesHessianBounds()) return std::fill(hess, hess + n_ * n_, Interval::entire());
  std::vector<Interval> X = baseBox(box), Hx(n_ * n_);
  base_->hessianBound(group, leaf, X.data(), Hx.data());
  rotateHessianBound(Hx.data(), hess);
}

int RotatedSet::numPieces(int group) const { return isFace(group) ? 1 : base_->numPieces(group); }

void RotatedSet::candidatePieces(int group, int leaf, const Interval* box, std::vector<int>& out,
                                 bool* degenerate) const {
  if (isFace(group)) return MinMaxSet::candidatePieces(group, leaf, box, out, degenerate);
  const Mapped m = mapped(box);
  base_->candidatePiecesMapped(group, leaf, m.box, out, degenerate);
}

double RotatedSet::pieceValue(int group, int piece, const double* y) const {
  if (isFace(group)) return value(group, 0, y);
  Eigen::VectorXd x = Qt_ * Eigen::Map<const Eigen::VectorXd>(y, n_);
  return base_->pieceValue(group, piece, x.data());
}

void RotatedSet::pieceGradient(int group, int piece, const double* y, double* grad) const {
  if (isFace(group)) return faceGradient(group, grad);
  Eigen::VectorXd x = Qt_ * Eigen::Map<const Eigen::VectorXd>(y, n_), gx(n_);
  base_->pieceGradient(group, piece, x.data(), gx.data());
  Eigen::Map<Eigen::VectorXd>(grad, n_) = Q_ * gx;
}

void RotatedSet::pieceHessian(int group, int piece, const double* y, double* hess) const {
  if (isFace(group)) return std::fill(hess, hess + n_ * n_, 0.0);
  Eigen::VectorXd x = Qt_ * Eigen::Map<const Eigen::VectorXd>(y, n_);
  std::vector<double> Hx(n_ * n_);
  base_->pieceHessian(group, piece, x.data(), Hx.data());
  rotateHessian(Hx.data(), hess);
}

Interval RotatedSet::pieceBound(int group, int piece, const Interval* box) const {
  if (isFace(group)) return bound(group, 0, box);
  const Mapped m = mapped(box);
  return base_->pieceBoundMapped(group, piece, m.box);
}

void RotatedSet::pieceGradientBound(int group, int piece, const Interval* box, Interval* grad) const {
  if (isFace(group)) return faceGradientBound(group, grad);
  std::vector<Interval> X = baseBox(box), gx(n_);
  base_->pieceGradientBound(group, piece, X.data(), gx.data());
  rotateGradientBound(gx.data(), grad);
}

void RotatedSet::pieceHessianBound(int group, int piece, const Interval* box, Interval* hess) const {
  if (isFace(group)) return std::fill(hess, hess + n_ * n_, Interval(0.0));
  if (!base_->providesHessianBounds()) return std::fill(hess, hess + n_ * n_, Interval::entire());
  std::vector<Interval> X = baseBox(box), Hx(n_ * n_);
  base_->pieceHessianBound(group, piece, X.data(), Hx.data());
  rotateHessianBound(Hx.data(), hess);
}

// x = Q^T y: a derivative along dir in y is one along Q^T dir in x, and the
// gradient in y is Q times the gradient in x.
bool RotatedSet::pieceThirdBound(int group, int piece, const Interval* box, const Interval* dir, Interval* out) const {
  if (isFace(group)) {
    std::fill(out, out + n_, Interval(0.0));
    return true;
  }
  const std::vector<Interval> X = baseBox(box), d = multiplyEnclose(Qt_, dir);
  std::vector<Interval> gx(n_);
  if (!base_->pieceThirdBound(group, piece, X.data(), d.data(), gx.data())) return false;
  rotateGradientBound(gx.data(), out);
  return true;
}

bool RotatedSet::pieceThird(int group, int piece, const double* y, const double* dir, double* out) const {
  if (isFace(group)) {
    std::fill(out, out + n_, 0.0);
    return true;
  }
  const Eigen::VectorXd x = Qt_ * Eigen::Map<const Eigen::VectorXd>(y, n_);
  const Eigen::VectorXd d = Qt_ * Eigen::Map<const Eigen::VectorXd>(dir, n_);
  Eigen::VectorXd gx(n_);
  if (!base_->pieceThird(group, piece, x.data(), d.data(), gx.data())) return false;
  Eigen::Map<Eigen::VectorXd>(out, n_) = Q_ * gx;
  return true;
}

bool RotatedSet::pieceFlatDirection(int group, int piece, Interval* dir) const {
  if (isFace(group) || n_ != 3) return false;
  std::vector<Interval> d(n_);
  if (!base_->pieceFlatDirection(group, piece, d.data())) return false;
  int k = -1;
  for (int i = 0; i < n_; ++i) {
    if (d[i].lo() == 0.0 && d[i].hi() == 0.0) continue;
    if (k >= 0 || !(d[i].lo() == d[i].hi())) return false;  // not a coordinate direction
    k = i;
  }
  if (k < 0) return false;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const cspace::Vec3<Interval> a{Interval(Q_(0, i)), Interval(Q_(1, i)), Interval(Q_(2, i))};
  const cspace::Vec3<Interval> b{Interval(Q_(0, j)), Interval(Q_(1, j)), Interval(Q_(2, j))};
  const cspace::Vec3<Interval> nrm = cspace::cross(a, b);
  for (int c = 0; c < 3; ++c) dir[c] = nrm[c];
  return true;
}

std::string RotatedSet::pieceName(int group, int piece) const {
  return isFace(group) ? leafName(group, 0) : base_->pieceName(group, piece);
}

void RotatedSet::faceGradient(int group, double* grad) const {
  Face f = faceOf(base_->box(), group - base_->numGroups());
  Eigen::Map<Eigen::VectorXd>(grad, n_) = f.sign * Qt_.row(f.coord).transpose();
}

void RotatedSet::faceGradientBound(int group, Interval* grad) const {
  Face f = faceOf(base_->box(), group - base_->numGroups());
  for (int i = 0; i < n_; ++i) grad[i] = Interval(f.sign * Qt_(f.coord, i));
}

void RotatedSet::rotateHessian(const double* Hx, double* hess) const {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(hess, n_, n_) = Q_ * Eigen::Map<const RowMajor>(Hx, n_, n_) * Qt_;
}

void RotatedSet::rotateGradientBound(const Interval* gx, Interval* grad) const {
  std::vector<Interval> g = multiplyEnclose(Q_, gx);
  std::copy(g.begin(), g.end(), grad);
}

void RotatedSet::rotateHessianBound(const Interval* Hx, Interval* hess) const {
  for (int i = 0; i < n_ * n_; ++i)
    if (!Hx[i].isFinite()) return std::fill(hess, hess + n_ * n_, Interval::entire());  // a possible kink
  // H_y = Q Hx Q^T, column by column.
  std::vector<Interval> tmp(n_ * n_);
  for (int j = 0; j < n_; ++j) {
    std::vector<Interval> col(n_);
    for (int i = 0; i < n_; ++i) col[i] = Hx[i * n_ + j];
    std::vector<Interval> qc = multiplyEnclose(Q_, col.data());
    for (int i = 0; i < n_; ++i) tmp[i * n_ + j] = qc[i];  // (Q Hx)
  }
  for (int i = 0; i < n_; ++i) {
    std::vector<Interval> row(tmp.begin() + i * n_, tmp.begin() + (i + 1) * n_);
    std::vector<Interval> r = multiplyEnclose(Q_, row.data());  // (Q Hx Q^T)_i. = Q (Q Hx)_i.^T
    for (int j = 0; j < n_; ++j) hess[i * n_ + j] = r[j];
  }
}

void RotatedSet::candidateGroups(const Interval* box, std::vector<int>& out) const {
  std::vector<Interval> X = baseBox(box);
  base_->candidateGroups(X.data(), out);
  for (int f = 0; f < 2 * n_; ++f) {
    Face face = faceOf(base_->box(), f);
    Interval v = Interval(face.sign) * X[face.coord] + Interval(face.offset);
    if (!v.certainlyPositive()) out.push_back(base_->numGroups() + f);
  }
}

std::string RotatedSet::leafName(int group, int leaf) const {
  if (isFace(group)) {
    int f = group - base_->numGroups();
    return std::string("box face x") + std::to_string(f / 2) + (f % 2 == 0 ? " >= lo" : " <= hi");
  }
  return base_->leafName(group, leaf);
}

// ---------------------------------------------------------------- SliceSet

SliceSet::SliceSet(std::shared_ptr<const constraints::MinMaxSet> parent, double c)
    : parent_(std::move(parent)), c_(c), n_(parent_->dimension() - 1) {
  if (n_ < 1) throw Error("SliceSet: cannot slice a set of dimension " + std::to_string(parent_->dimension()));
  box_.assign(parent_->box().begin() + 1, parent_->box().end());
}

std::vector<double> SliceSet::lift(const double* x) const {
  std::vector<double> p(n_ + 1);
  p[0] = c_;
  for (int i = 0; i < n_; ++i) p[i + 1] = x[i];
  return p;
}

std::vector<Interval> SliceSet::lift(const Interval* box) const {
  std::vector<Interval> p(n_ + 1);
  p[0] = Interval(c_);
  for (int i = 0; i < n_; ++i) p[i + 1] = box[i];
  return p;
}

double SliceSet::value(int group, int leaf, const double* x) const {
  return parent_->value(group, leaf, lift(x).data());
}

void SliceSet::gradient(int group, int leaf, const double* x, double* grad) const {
  std::vector<double> g(n_ + 1);
  parent_->gradient(group, leaf, lift(x).data(), g.data());
  std::copy(g.begin() + 1, g.end(), grad);
}

void SliceSet::hessian(int group, int leaf, const double* x, double* hess) const {
  std::vector<double> h((n_ + 1) * (n_ + 1));
  parent_->hessian(group, leaf, lift(x).data(), h.data());
  restrictHessian(h.data(), hess);
}

Interval SliceSet::bound(int group, int leaf, const Interval* box) const {
  return parent_->bound(group, leaf, lift(box).data());
}

void SliceSet::maximalLeaves(int group, const Interval* box, std::vector<int>& leaves) const {
  parent_->maximalLeaves(group, lift(box).data(), leaves);
}

bool SliceSet::canVanishTogether(int group, int p, int q, const Interval* box) const {
  return parent_->canVanishTogether(group, p, q, lift(box).data());
}

bool SliceSet::contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const {
  return parent_->contactCurves(group, p, q, out);
}

void SliceSet::groupBounds(int group, const Interval* box, Interval* out) const {
  parent_->groupBounds(group, lift(box).data(), out);
}

void SliceSet::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  std::vector<Interval> g(n_ + 1);
  parent_->gradientBound(group, leaf, lift(box).data(), g.data());
  std::copy(g.begin() + 1, g.end(), grad);
}

void SliceSet::hessianBound(int group, int leaf, const Interval* box, Interval* hess) const {
  if (!parent_->providesHessianBounds()) return std::fill(hess, hess + n_ * n_, Interval::entire());
  std::vector<Interval> h((n_ + 1) * (n_ + 1));
  parent_->hessianBound(group, leaf, lift(box).data(), h.data());
  restrictHessian(h.data(), hess);
}

void SliceSet::candidatePieces(int group, int leaf, const Interval* box, std::vector<int>& out,
                               bool* degenerate) const {
  parent_->candidatePieces(group, leaf, lift(box).data(), out, degenerate);
}

double SliceSet::pieceValue(int group, int piece, const double* x) const {
  return parent_->pieceValue(group, piece, lift(x).data());
}

void SliceSet::pieceGradient(int group, int piece, const double* x, double* grad) const {
  std::vector<double> g(n_ + 1);
  parent_->pieceGradient(group, piece, lift(x).data(), g.data());
  std::copy(g.begin() + 1, g.end(), grad);
}

void SliceSet::pieceHessian(int group, int piece, const double* x, double* hess) const {
  std::vector<double> h((n_ + 1) * (n_ + 1));
  parent_->pieceHessian(group, piece, lift(x).data(), h.data());
  restrictHessian(h.data(), hess);
}

Interval SliceSet::pieceBound(int group, int piece, const Interval* box) const {
  return parent_->pieceBound(group, piece, lift(box).data());
}

void SliceSet::pieceGradientBound(int group, int piece, const Interval* box, Interval* grad) const {
  std::vector<Interval> g(n_ + 1);
  parent_->pieceGradientBound(group, piece, lift(box).data(), g.data());
  std::copy(g.begin() + 1, g.end(), grad);
}

void SliceSet::pieceHessianBound(int group, int piece, const Interval* box, Interval* hess) const {
  if (!parent_->providesHessianBounds()) return std::fill(hess, hess + n_ * n_, Interval::entire());
  std::vector<Interval> h((n_ + 1) * (n_ + 1));
  parent_->pieceHessianBound(group, piece, lift(box).data(), h.data());
  restrictHessian(h.data(), hess);
}

bool SliceSet::pieceThirdBound(int group, int piece, const Interval* box, const Interval* dir, Interval* out) const {
  std::vector<Interval> d(n_ + 1, Interval(0.0)), g(n_ + 1);
  std::copy(dir, dir + n_, d.begin() + 1);
  if (!parent_->pieceThirdBound(group, piece, lift(box).data(), d.data(), g.data())) return false;
  std::copy(g.begin() + 1, g.end(), out);
  return true;
}

bool SliceSet::pieceThird(int group, int piece, const double* x, const double* dir, double* out) const {
  std::vector<double> d(n_ + 1, 0.0), g(n_ + 1);
  std::copy(dir, dir + n_, d.begin() + 1);
  if (!parent_->pieceThird(group, piece, lift(x).data(), d.data(), g.data())) return false;
  std::copy(g.begin() + 1, g.end(), out);
  return true;
}

void SliceSet::candidateGroups(const Interval* box, std::vector<int>& out) const {
  parent_->candidateGroups(lift(box).data(), out);
}

template <class T>
void SliceSet::restrictHessian(const T* h, T* hess) const {
  const int m = n_ + 1;
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) hess[i * n_ + j] = h[(i + 1) * m + j + 1];
}


// ---------------------------------------------------------------- QuarterAngleSet

namespace {
// The formulas within the knot, at a point enclosure.
Interval chartFormula(const Interval& x) { return Interval(2.0) * x / (Interval(1.0) - algebra::sqr(x)); }
Interval slopeFormula(const Interval& x) {
  const Interval s = algebra::sqr(x);
  return Interval(2.0) * (Interval(1.0) + s) / algebra::sqr(Interval(1.0) - s);
}
Interval curvatureFormula(const Interval& x) {
  const Interval s = algebra::sqr(x), d = Interval(1.0) - s;
  return Interval(4.0) * x * (Interval(3.0) + s) / (d * d * d);
}
// u = 1/(1 - v) - 1/(1 + v), so u^(3) = 6/(1 - v)^4 + 6/(1 + v)^4.
Interval thirdFormula(const Interval& x) {
  return Interval(6.0) / algebra::pow(Interval(1.0) - x, 4) + Interval(6.0) / algebra::pow(Interval(1.0) + x, 4);
}
}  // namespace

QuarterChart::QuarterChart(double knot) : k_(knot) {
  if (!(knot > 0.0 && knot < 1.0)) throw Error("QuarterChart: knot " + std::to_string(knot) + " outside (0, 1)");
  Pi_ = chartFormula(Interval(k_));
  Di_ = slopeFormula(Interval(k_));
  Ci_ = curvatureFormula(Interval(k_));
  P_ = Pi_.mid();
  D_ = Di_.mid();
  C_ = Ci_.mid();
}

double QuarterChart::value(double v) const {
  const double a = std::fabs(v);
  if (a <= k_) return 2.0 * v / (1.0 - v * v);
  const double w = a - k_;
  return std::copysign(P_ + w * (D_ + 0.5 * C_ * w), v);
}

double QuarterChart::slope(double v) const {
  const double a = std::fabs(v);
  if (a <= k_) {
    const double s = v * v, q = 1.0 - s;
    return 2.0 * (1.0 + s) / (q * q);
  }
  return D_ + C_ * (a - k_);
}

double QuarterChart::curvature(double v) const {
  if (std::fabs(v) <= k_) {
    const double s = v * v, q = 1.0 - s;
    return 4.0 * v * (3.0 + s) / (q * q * q);
  }
  return std::copysign(C_, v);
}

double QuarterChart::third(double v) const {
  if (std::fabs(v) > k_) return 0.0;
  const double a = 1.0 - v, b = 1.0 + v;
  return 6.0 / (a * a * a * a) + 6.0 / (b * b * b * b);
}

Interval QuarterChart::valueAt(double x) const {
  if (std::fabs(x) <= k_) return chartFormula(Interval(x));
  const Interval w = Interval(std::fabs(x)) - Interval(k_);
  const Interval u = Pi_ + w * (Di_ + Interval(0.5) * Ci_ * w);
  return x > 0 ? u : -u;
}

Interval QuarterChart::slopeAt(double x) const {
  if (std::fabs(x) <= k_) return slopeFormula(Interval(x));
  return Di_ + Ci_ * (Interval(std::fabs(x)) - Interval(k_));
}

Interval QuarterChart::curvatureAt(double x) const {
  if (std::fabs(x) <= k_) return curvatureFormula(Interval(x));
  return x > 0 ? Ci_ : -Ci_;
}

// u is increasing, u' is even and increasing in |v|, u'' is increasing (odd
// within the knot, constant beyond): each is bounded by its ends.
Interval QuarterChart::value(const Interval& v) const { return remembered(0, v); }
Interval QuarterChart::slope(const Interval& v) const { return remembered(1, v); }
Interval QuarterChart::curvature(const Interval& v) const { return remembered(2, v); }
Interval QuarterChart::third(const Interval& v) const { return remembered(3, v); }

Interval QuarterChart::remembered(int what, const Interval& v) const {
  // The roadmap bounds many pieces over one box in a row: the last few
  // intervals' enclosures are kept per thread (direct-mapped on the endpoints;
  // the knot is part of the key, and the enclosures depend on nothing else).
  struct Slot {
    double k = 0.0, lo = 0.0, hi = 0.0;
    unsigned have = 0;
    Interval r[4];
  };
  thread_local Slot slots[32];
  std::uint64_t a = 0, b = 0;
  const double lo = v.lo(), hi = v.hi();
  std::memcpy(&a, &lo, sizeof a);
  std::memcpy(&b, &hi, sizeof b);
  Slot& s = slots[((a * 0x9E3779B97F4A7C15ull) ^ (b * 0xC2B2AE3D27D4EB4Full)) >> 59];
  if (!(s.k == k_ && s.lo == lo && s.hi == hi)) {
    s.k = k_;
    s.lo = lo;
    s.hi = hi;
    s.have = 0;
  }
  if (!(s.have & (1u << what))) {
    s.r[what] = enclose(what, v);
    s.have |= 1u << what;
  }
  return s.r[what];
}

Interval QuarterChart::enclose(int what, const Interval& v) const {
  if (v.isEmpty() || !v.isFinite()) return Interval::entire();
  switch (what) {
    case 0: return Interval(valueAt(v.lo()).lo(), valueAt(v.hi()).hi());
    case 1: return Interval(slopeAt(v.mig()).lo(), slopeAt(v.mag()).hi());
    case 2: return Interval(curvatureAt(v.lo()).lo(), curvatureAt(v.hi()).hi());
    default: {
      // u^(3) is even and increasing in |v| within the knot, and 0 beyond it.
      const double a = v.mig(), b = v.mag();
      if (a > k_) return Interval(0.0);
      const Interval inner(thirdFormula(Interval(a)).lo(), thirdFormula(Interval(std::min(b, k_))).hi());
      return b >= k_ ? algebra::hull(inner, Interval(0.0)) : inner;
    }
  }
}

bool QuarterAngleSet::chartable(const Interval& range) {
  return range.isFinite() && std::fabs(QuarterChart::inverse(range.lo())) <= kMaxEdge &&
         std::fabs(QuarterChart::inverse(range.hi())) <= kMaxEdge;
}

namespace {
/// The knot halfway between the charted coordinates' v edges and the pole.
double chartKnot(const std::vector<Interval>& base, const std::vector<bool>& charted) {
  double edge = 0.0;
  for (size_t i = 0; i < base.size(); ++i)
    if (charted[i]) edge = std::max({edge, std::fabs(QuarterChart::inverse(base[i].lo())), std::fabs(QuarterChart::inverse(base[i].hi()))});
  return 0.5 * (1.0 + std::min(edge + 1e-6, QuarterAngleSet::kMaxEdge));
}
}  // namespace

QuarterAngleSet::QuarterAngleSet(std::shared_ptr<const constraints::MinMaxSet> base, std::vector<bool> charted)
    : base_(std::move(base)), charted_(std::move(charted)), n_(base_->dimension()) {
  if (static_cast<int>(charted_.size()) != n_)
    throw Error("QuarterAngleSet: " + std::to_string(charted_.size()) + " chart flags for a set of dimension " +
                std::to_string(n_));
  if (base_->numEqualities() != 0) throw Error("QuarterAngleSet: sets with equality constraints are not supported");
  box_ = base_->box();
  for (int i = 0; i < n_; ++i)
    if (charted_[i] && !chartable(box_[i]))
      throw Error("QuarterAngleSet: coordinate " + std::to_string(i) + " has a range [" + std::to_string(box_[i].lo()) +
                  ", " + std::to_string(box_[i].hi()) + "] too wide for the chart (|v| > " + std::to_string(kMaxEdge) +
                  ")");
  chart_ = QuarterChart(chartKnot(box_, charted_));
  for (int i = 0; i < n_; ++i) {
    if (!charted_[i]) continue;
    // Outward: the chart's image of the new box contains the old one. The
    // edges start within the knot, where the chart is the formula and the
    // inverse is accurate to a few ulps.
    const double lo = box_[i].lo(), hi = box_[i].hi();
    double a = QuarterChart::inverse(lo), b = QuarterChart::inverse(hi);
    for (int k = 0; chart_.value(Interval(a)).hi() > lo; ++k) {
      if (k > 64) throw Error("QuarterAngleSet: coordinate " + std::to_string(i) + ": no outward lower edge");
      a = algebra::detail::nextDown(a);
    }
    for (int k = 0; chart_.value(Interval(b)).lo() < hi; ++k) {
      if (k > 64) throw Error("QuarterAngleSet: coordinate " + std::to_string(i) + ": no outward upper edge");
      b = algebra::detail::nextUp(b);
    }
    box_[i] = Interval(a, b);
  }
}

Eigen::VectorXd QuarterAngleSet::toBase(const Eigen::VectorXd& v) const {
  Eigen::VectorXd u = v;
  for (int i = 0; i < n_; ++i)
    if (charted_[i]) u[i] = chart_.value(v[i]);
  return u;
}

Eigen::VectorXd QuarterAngleSet::fromBase(const Eigen::VectorXd& u) const {
  Eigen::VectorXd v = u;
  for (int i = 0; i < n_; ++i)
    if (charted_[i]) v[i] = QuarterChart::inverse(u[i]);
  return v;
}

std::vector<Interval> QuarterAngleSet::baseBox(const Interval* box) const {
  std::vector<Interval> u(box, box + n_);
  for (int i = 0; i < n_; ++i)
    if (charted_[i]) u[i] = chart_.value(box[i]);
  return u;
}

QuarterAngleSet::Mapped QuarterAngleSet::mapped(const constraints::MappedBox& b) const {
  Mapped m;
  m.hull = baseBox(b.hull);
  m.centre = baseBox(b.centre);
  m.map.assign(b.map, b.map + static_cast<size_t>(n_) * b.k);
  for (int i = 0; i < n_; ++i) {
    if (!charted_[i]) continue;
    // u - u(c) = u'(zeta) (v - c) with zeta between v and c, both in the hull.
    const Interval slope = chart_.slope(b.hull[i]);
    for (int k = 0; k < b.k; ++k) m.map[static_cast<size_t>(i) * b.k + k] = slope * m.map[static_cast<size_t>(i) * b.k + k];
  }
  m.bind(b.radius, b.k);
  return m;
}

void QuarterAngleSet::compose(const double* v, const double* gu, const double* hu, double* grad, double* hess) const {
  std::vector<double> d(n_, 1.0);
  for (int i = 0; i < n_; ++i)
    if (charted_[i]) d[i] = chart_.slope(v[i]);
  for (int i = 0; i < n_; ++i) grad[i] = gu[i] * d[i];
  if (!hess) return;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) hess[i * n_ + j] = d[i] * hu[i * n_ + j] * d[j];
    if (charted_[i]) hess[i * n_ + i] += gu[i] * chart_.curvature(v[i]);
  }
}

void QuarterAngleSet::composeBound(const Interval* box, const Interval* gu, const Interval* hu, Interval* grad,
                                   Interval* hess) const {
  std::vector<Interval> d(n_, Interval(1.0));
  for (int i = 0; i < n_; ++i)
    if (charted_[i]) d[i] = chart_.slope(box[i]);
  if (grad)
    for (int i = 0; i < n_; ++i) grad[i] = gu[i] * d[i];
  if (!hess) return;
  for (int i = 0; i < n_ * n_; ++i)
    if (!hu[i].isFinite()) return std::fill(hess, hess + n_ * n_, Interval::entire());  // a possible kink
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) hess[i * n_ + j] = d[i] * hu[i * n_ + j] * d[j];
    if (charted_[i]) hess[i * n_ + i] = hess[i * n_ + i] + gu[i] * chart_.curvature(box[i]);
  }
}

double QuarterAngleSet::value(int group, int leaf, const double* v) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  return base_->value(group, leaf, u.data());
}

void QuarterAngleSet::gradient(int group, int leaf, const double* v, double* grad) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  std::vector<double> gu(n_);
  base_->gradient(group, leaf, u.data(), gu.data());
  compose(v, gu.data(), nullptr, grad, nullptr);
}

void QuarterAngleSet::hessian(int group, int leaf, const double* v, double* hess) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  std::vector<double> gu(n_), hu(n_ * n_), grad(n_);
  base_->gradient(group, leaf, u.data(), gu.data());
  base_->hessian(group, leaf, u.data(), hu.data());
  compose(v, gu.data(), hu.data(), grad.data(), hess);
}

double QuarterAngleSet::pieceValue(int group, int piece, const double* v) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  return base_->pieceValue(group, piece, u.data());
}

void QuarterAngleSet::pieceGradient(int group, int piece, const double* v, double* grad) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  std::vector<double> gu(n_);
  base_->pieceGradient(group, piece, u.data(), gu.data());
  compose(v, gu.data(), nullptr, grad, nullptr);
}

void QuarterAngleSet::pieceHessian(int group, int piece, const double* v, double* hess) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  std::vector<double> gu(n_), hu(n_ * n_), grad(n_);
  base_->pieceGradient(group, piece, u.data(), gu.data());
  base_->pieceHessian(group, piece, u.data(), hu.data());
  compose(v, gu.data(), hu.data(), grad.data(), hess);
}

void QuarterAngleSet::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  const std::vector<Interval> U = baseBox(box);
  std::vector<Interval> gu(n_);
  base_->gradientBound(group, leaf, U.data(), gu.data());
  composeBound(box, gu.data(), nullptr, grad, nullptr);
}

void QuarterAngleSet::pieceGradientBound(int group, int piece, const Interval* box, Interval* grad) const {
  const std::vector<Interval> U = baseBox(box);
  std::vector<Interval> gu(n_);
  base_->pieceGradientBound(group, piece, U.data(), gu.data());
  composeBound(box, gu.data(), nullptr, grad, nullptr);
}

void QuarterAngleSet::hessianBound(int group, int leaf, const Interval* box, Interval* hess) const {
  if (!base_->providesHessianBounds()) return std::fill(hess, hess + n_ * n_, Interval::entire());
  const std::vector<Interval> U = baseBox(box);
  std::vector<Interval> gu(n_), hu(n_ * n_);
  base_->gradientBound(group, leaf, U.data(), gu.data());
  base_->hessianBound(group, leaf, U.data(), hu.data());
  composeBound(box, gu.data(), hu.data(), nullptr, hess);
}

void QuarterAngleSet::pieceHessianBound(int group, int piece, const Interval* box, Interval* hess) const {
  if (!base_->providesHessianBounds()) return std::fill(hess, hess + n_ * n_, Interval::entire());
  const std::vector<Interval> U = baseBox(box);
  std::vector<Interval> gu(n_), hu(n_ * n_);
  base_->pieceGradientBound(group, piece, U.data(), gu.data());
  base_->pieceHessianBound(group, piece, U.data(), hu.data());
  composeBound(box, gu.data(), hu.data(), nullptr, hess);
}

namespace {
/// The chain rule of third derivatives along d for a chart acting per
/// coordinate (u_c = phi_c(v_c); uncharted: slope 1, higher derivatives 0):
///   out_c = phi'_c T[e, e]_c + 2 d_c phi''_c (H e)_c + phi'_c (H w)_c + d_c^2 phi^(3)_c g_c,
/// with e = phi' d, w = phi'' d^2, and g, H, T[e, e] the base's gradient,
/// Hessian and third derivative along e.
template <class T>
void composeThird(int n, const T* d, const T* s1, const T* s2, const T* s3, const T* g, const T* H, const T* Tee,
                  T* out) {
  std::vector<T> e(n), w(n);
  for (int i = 0; i < n; ++i) {
    e[i] = s1[i] * d[i];
    w[i] = s2[i] * d[i] * d[i];
  }
  for (int c = 0; c < n; ++c) {
    T He(0.0), Hw(0.0);
    for (int b = 0; b < n; ++b) {
      He = He + H[c * n + b] * e[b];
      Hw = Hw + H[c * n + b] * w[b];
    }
    out[c] = s1[c] * Tee[c] + T(2.0) * d[c] * s2[c] * He + s1[c] * Hw + d[c] * d[c] * s3[c] * g[c];
  }
}

/// The chart's slope, curvature and third derivative per coordinate at a
/// point or over a box (1, 0, 0 where not charted), and e = slope * dir.
template <class T>
void chartRates(const QuarterChart& chart, const std::vector<bool>& charted, const T* at, const T* dir,
                std::vector<T>& s1, std::vector<T>& s2, std::vector<T>& s3, std::vector<T>& e) {
  const size_t n = charted.size();
  s1.assign(n, T(1.0));
  s2.assign(n, T(0.0));
  s3.assign(n, T(0.0));
  e.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (charted[i]) {
      s1[i] = chart.slope(at[i]);
      s2[i] = chart.curvature(at[i]);
      s3[i] = chart.third(at[i]);
    }
    e[i] = s1[i] * dir[i];
  }
}
}  // namespace

bool QuarterAngleSet::pieceThirdBound(int group, int piece, const Interval* box, const Interval* dir,
                                      Interval* out) const {
  if (!base_->providesHessianBounds()) return false;
  const std::vector<Interval> U = baseBox(box);
  std::vector<Interval> s1, s2, s3, e;
  chartRates(chart_, charted_, box, dir, s1, s2, s3, e);
  std::vector<Interval> g(n_), H(n_ * n_), Tee(n_);
  if (!base_->pieceThirdBound(group, piece, U.data(), e.data(), Tee.data())) return false;
  base_->pieceGradientBound(group, piece, U.data(), g.data());
  base_->pieceHessianBound(group, piece, U.data(), H.data());
  composeThird(n_, dir, s1.data(), s2.data(), s3.data(), g.data(), H.data(), Tee.data(), out);
  return true;
}

bool QuarterAngleSet::pieceThird(int group, int piece, const double* v, const double* dir, double* out) const {
  const Eigen::VectorXd u = toBase(Eigen::Map<const Eigen::VectorXd>(v, n_));
  std::vector<double> s1, s2, s3, e;
  chartRates(chart_, charted_, v, dir, s1, s2, s3, e);
  std::vector<double> g(n_), H(n_ * n_), Tee(n_);
  if (!base_->pieceThird(group, piece, u.data(), e.data(), Tee.data())) return false;
  base_->pieceGradient(group, piece, u.data(), g.data());
  base_->pieceHessian(group, piece, u.data(), H.data());
  composeThird(n_, dir, s1.data(), s2.data(), s3.data(), g.data(), H.data(), Tee.data(), out);
  return true;
}

bool QuarterAngleSet::pieceFlatDirection(int group, int piece, Interval* dir) const {
  if (!base_->pieceFlatDirection(group, piece, dir)) return false;
  for (int i = 0; i < n_; ++i)  // a coordinate direction (only those survive a chart per coordinate)
    if (charted_[i] && !(dir[i].lo() == 0.0 && dir[i].hi() == 0.0)) {
      for (int k = 0; k < n_; ++k)
        if (k != i && !(dir[k].lo() == 0.0 && dir[k].hi() == 0.0)) return false;
    }
  return true;
}

// Plain boxes are bounded as mapped boxes of their own (identity map), so the
// base set's centred forms apply through the chart.
Interval QuarterAngleSet::bound(int group, int leaf, const Interval* box) const {
  const constraints::OwnMappedBox own(box, n_);
  return boundMapped(group, leaf, own.box);
}

void QuarterAngleSet::groupBounds(int group, const Interval* box, Interval* out) const {
  const constraints::OwnMappedBox own(box, n_);
  groupBoundsMapped(group, own.box, out);
}

void QuarterAngleSet::candidatePieces(int group, int leaf, const Interval* box, std::vector<int>& out,
                                      bool* degenerate) const {
  const constraints::OwnMappedBox own(box, n_);
  candidatePiecesMapped(group, leaf, own.box, out, degenerate);
}

Interval QuarterAngleSet::pieceBound(int group, int piece, const Interval* box) const {
  const constraints::OwnMappedBox own(box, n_);
  return pieceBoundMapped(group, piece, own.box);
}

void QuarterAngleSet::maximalLeaves(int group, const Interval* box, std::vector<int>& leaves) const {
  const constraints::OwnMappedBox own(box, n_);
  maximalLeavesMapped(group, own.box, leaves);
}

bool QuarterAngleSet::canVanishTogether(int group, int p, int q, const Interval* box) const {
  const constraints::OwnMappedBox own(box, n_);
  return canVanishTogetherMapped(group, p, q, own.box);
}

void QuarterAngleSet::groupBoundsMapped(int group, const constraints::MappedBox& b, Interval* out) const {
  const Mapped m = mapped(b);
  base_->groupBoundsMapped(group, m.box, out);
}

Interval QuarterAngleSet::boundMapped(int group, int leaf, const constraints::MappedBox& b) const {
  const Mapped m = mapped(b);
  return base_->boundMapped(group, leaf, m.box);
}

Interval QuarterAngleSet::pieceBoundMapped(int group, int piece, const constraints::MappedBox& b) const {
  const Mapped m = mapped(b);
  return base_->pieceBoundMapped(group, piece, m.box);
}

void QuarterAngleSet::candidatePiecesMapped(int group, int leaf, const constraints::MappedBox& b,
                                            std::vector<int>& out, bool* degenerate) const {
  const Mapped m = mapped(b);
  base_->candidatePiecesMapped(group, leaf, m.box, out, degenerate);
}

void QuarterAngleSet::maximalLeavesMapped(int group, const constraints::MappedBox& b, std::vector<int>& leaves) const {
  const Mapped m = mapped(b);
  base_->maximalLeavesMapped(group, m.box, leaves);
}

bool QuarterAngleSet::canVanishTogetherMapped(int group, int p, int q, const constraints::MappedBox& b) const {
  const Mapped m = mapped(b);
  return base_->canVanishTogetherMapped(group, p, q, m.box);
}

void QuarterAngleSet::candidateGroups(const Interval* box, std::vector<int>& out) const {
  const std::vector<Interval> U = baseBox(box);
  base_->candidateGroups(U.data(), out);
}

} // namespace canny::roadmap
