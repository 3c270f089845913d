#include "canny_planner/roadmap/transformed_set.h"

#include <algorithm>
#include <random>
#include <string>

#include <Eigen/QR>

#include "canny_planner/algebra/error.h"

namespace canny::roadmap {

using algebra::Interval;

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
    for (int k = 0; k < n_; ++k) qtRows_[static_cast<size_t>(i) * n_ + k] = Qt_(i, k);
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
    m.radius[k] = std::max((Interval(box[k].hi()) - mid[k]).hi(), (mid[k] - Interval(box[k].lo())).hi());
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

void SliceSet::candidateGroups(const Interval* box, std::vector<int>& out) const {
  parent_->candidateGroups(lift(box).data(), out);
}

template <class T>
void SliceSet::restrictHessian(const T* h, T* hess) const {
  const int m = n_ + 1;
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) hess[i * n_ + j] = h[(i + 1) * m + j + 1];
}

} // namespace canny::roadmap
