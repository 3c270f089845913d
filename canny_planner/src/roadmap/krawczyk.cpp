#include "canny_planner/roadmap/krawczyk.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace canny::roadmap {

using algebra::Interval;

namespace {

using Box = std::vector<Interval>;

double maxWidth(const Box& X, int* arg = nullptr) {
  double w = -1;
  for (size_t i = 0; i < X.size(); ++i)
    if (X[i].width() > w) {
      w = X[i].width();
      if (arg) *arg = static_cast<int>(i);
    }
  return w;
}

enum class Step { Excluded, Discarded, Proven, Shrunk, Split, NoJacobian };  // Discarded: by the caller

// One Krawczyk step; on Shrunk, X is replaced by X ∩ K. The caller's
// exclusion, when given, is asked after the cheaper exclusion by F alone.
Step krawczykStep(const SquareSystem& sys, Box& X, CertifiedRoot* root, const BoxExclusion* exclude = nullptr) {
  const int n = sys.n;
  Box F(n), J(n * n);
  if (sys.excludes) {  // exclusion by F alone first
    if (sys.excludes(X.data())) return Step::Excluded;
  } else if (sys.values) {
    sys.values(X.data(), F.data());
    for (int i = 0; i < n; ++i)
      if (!F[i].containsZero()) return Step::Excluded;
  }
  if (exclude && *exclude && (*exclude)(X.data())) return Step::Discarded;
  bool jac = sys.box(X.data(), F.data(), J.data());
  for (int i = 0; i < n; ++i)
    if (!F[i].containsZero()) return Step::Excluded;
  if (!jac) return Step::NoJacobian;
  for (const auto& j : J)
    if (!j.isFinite()) return Step::NoJacobian;
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) c[i] = X[i].mid();
  Eigen::VectorXd Fc(n);
  Eigen::MatrixXd Jc(n, n);
  {
    std::vector<double> fj(n * n);
    sys.point(c.data(), Fc.data(), fj.data());
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) Jc(i, k) = fj[i * n + k];
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Jc);
  if (!lu.isInvertible() || !std::isfinite(Jc.norm())) return Step::Split;
  Eigen::MatrixXd Y = lu.inverse();
  if (!std::isfinite(Y.norm())) return Step::Split;
  Box cb(n), Fcb(n);
  for (int i = 0; i < n; ++i) cb[i] = Interval(c[i]);
  if (sys.values) {
    sys.values(cb.data(), Fcb.data());
  } else {
    Box Jdummy(n * n);
    sys.box(cb.data(), Fcb.data(), Jdummy.data());
  }
  Box K(n);
  bool inside = true;
  bool disjoint = false;
  for (int i = 0; i < n; ++i) {
    Interval s(c[i]);
    for (int k = 0; k < n; ++k) s = s - Interval(Y(i, k)) * Fcb[k];
    for (int k = 0; k < n; ++k) {
      Interval m = Interval(i == k ? 1.0 : 0.0);
      for (int l = 0; l < n; ++l) m = m - Interval(Y(i, l)) * J[l * n + k];
      s = s + m * (X[k] - Interval(c[k]));
    }
    K[i] = s;
    if (!X[i].interiorContains(s)) inside = false;
    if (!algebra::overlaps(X[i], s)) disjoint = true;
  }
  if (disjoint) return Step::Excluded;
  if (inside) {
    if (root) {
      Eigen::VectorXd x = c;
      for (int it = 0; it < 8; ++it) {
        Eigen::VectorXd f(n);
        std::vector<double> fj(n * n);
        sys.point(x.data(), f.data(), fj.data());
        Eigen::MatrixXd Jx(n, n);
        for (int i = 0; i < n; ++i)
          for (int k = 0; k < n; ++k) Jx(i, k) = fj[i * n + k];
        Eigen::VectorXd dx = Jx.fullPivLu().solve(f);
        if (!std::isfinite(dx.norm())) break;
        x -= dx;
        if (dx.norm() < 1e-15 * (1 + x.norm())) break;
      }
      bool in = true;
      for (int i = 0; i < n; ++i) in = in && K[i].contains(x[i]);
      if (!in)
        for (int i = 0; i < n; ++i) x[i] = K[i].mid();
      root->x = x;
      root->box = K;
    }
    return Step::Proven;
  }
  Box Xn(n);
  for (int i = 0; i < n; ++i) Xn[i] = algebra::intersect(X[i], K[i]);
  if (maxWidth(Xn) < 0.7 * maxWidth(X)) {
    X = Xn;
    return Step::Shrunk;
  }
  X = Xn;
  return Step::Split;
}

// Krawczyk on its own output (each output box again holds the unique solution)
// until the enclosure stops shrinking.
CertifiedRoot tighten(const SquareSystem& sys, CertifiedRoot root) {
  // Every solution in X lies in K(X): X ∩ K(X) keeps the unique solution of
  // the proven box, so iterating needs no new proof.
  for (int it = 0; it < 40; ++it) {
    Box K = root.box;
    double w = maxWidth(K);
    CertifiedRoot tighter;
    Step s = krawczykStep(sys, K, &tighter);
    if (s == Step::Excluded) break;
    Box next = (s == Step::Proven) ? tighter.box : K;
    for (size_t i = 0; i < next.size(); ++i) next[i] = algebra::intersect(next[i], root.box[i]);
    bool empty = false;
    for (const auto& b : next) empty = empty || b.isEmpty();
    if (empty) break;
    root.box = next;
    if (maxWidth(next) > 0.9 * w) break;
  }
  for (int i = 0; i < sys.n; ++i)
    if (!root.box[i].contains(root.x[i])) root.x[i] = root.box[i].mid();
  return root;
}

}  // namespace

bool krawczykProve(const SquareSystem& sys, const std::vector<Interval>& X, CertifiedRoot& root) {
  Box Y = X;
  return krawczykStep(sys, Y, &root) == Step::Proven;
}

KrawczykResult solveSquareSystem(const SquareSystem& sys, const std::vector<Interval>& X0,
                                 const KrawczykOptions& opt, const BoxExclusion& exclude) {
  KrawczykResult res;
  std::vector<Box> stack{X0};
  while (!stack.empty()) {
    Box X = std::move(stack.back());
    stack.pop_back();
    if (res.boxesProcessed >= opt.maxBoxes) {
      res.undecided.push_back(X);
      continue;
    }
    CertifiedRoot root;
    Step s = krawczykStep(sys, X, &root, &exclude);
    if (s == Step::Discarded) continue;
    ++res.boxesProcessed;
    if (s == Step::Excluded) continue;
    if (s == Step::Proven) {
      // Tighten the enclosure a little (Krawczyk on its own output).
      res.roots.push_back(tighten(sys, std::move(root)));
      continue;
    }
    if (s == Step::Shrunk) {
      // Epsilon-inflation: a contracting box is proven on a slightly larger copy
      // (K inside int(X) cannot hold once X is the contracted K itself).
      Box Z = X;
      for (auto& z : Z) {
        double w = 0.2 * z.width() + 4e-16 * (1.0 + std::abs(z.mid()));
        z = Interval(z.lo() - w, z.hi() + w);
      }
      CertifiedRoot zr;
      if (krawczykStep(sys, Z, &zr) == Step::Proven) {
        res.roots.push_back(tighten(sys, std::move(zr)));
        continue;
      }
      stack.push_back(std::move(X));
      continue;
    }
    int k = 0;
    const double w = maxWidth(X, &k);
    if (w < opt.minWidth || (s == Step::NoJacobian && w < opt.noJacobianWidth)) {
      res.undecided.push_back(X);
      continue;
    }
    // Split slightly off centre so that symmetric solutions do not sit on a face.
    double cut = X[k].lo() + 0.5078125 * (X[k].hi() - X[k].lo());
    Box a = X, b = X;
    a[k] = Interval(X[k].lo(), cut);
    b[k] = Interval(cut, X[k].hi());
    stack.push_back(std::move(a));
    stack.push_back(std::move(b));
  }
  // A solution on the common face of two proven boxes would be counted twice.
  // A root whose point lies in another root's box is dropped when Krawczyk
  // proves a single solution in (a slightly inflated) hull of both boxes (then
  // both boxes hold that one); otherwise both are kept, so every solution
  // stays in a kept box.
  std::vector<CertifiedRoot> unique;
  for (auto& r : res.roots) {
    bool dup = false;
    for (const auto& u : unique) {
      bool in = true;
      for (int i = 0; i < sys.n && in; ++i) in = u.box[i].contains(r.x[i]);
      if (!in) continue;
      Box h(sys.n);  // the hull, a little inflated (as for a contracting box)
      for (int i = 0; i < sys.n; ++i) {
        const Interval b = algebra::hull(u.box[i], r.box[i]);
        const double w = 0.2 * b.width() + 4e-16 * (1.0 + std::abs(b.mid()));
        h[i] = Interval(b.lo() - w, b.hi() + w);
      }
      CertifiedRoot same;
      if (krawczykStep(sys, h, &same) == Step::Proven) {
        dup = true;
        break;
      }
    }
    if (!dup) unique.push_back(std::move(r));
  }
  res.roots = std::move(unique);
  return res;
}

} // namespace canny::roadmap
