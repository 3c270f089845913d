#include "canny_planner/algebra/u_resultant.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "canny_planner/algebra/resultant.h"

namespace canny::algebra {

namespace {

namespace magic {
// Relative threshold for the rank of the f-rows and for finite eigenvalues.
constexpr double kRankTolerance = 1e-11;
// Newton polishing steps before certification.
constexpr int kNewtonSteps = 8;
// Half-widths tried for the Krawczyk box around a polished candidate.
constexpr double kCertifyRadii[] = {1e-9, 1e-7, 1e-5, 1e-3};
// Candidates this far outside the box (relative to its size) are ignored.
constexpr double kOutsideSlack = 1e-6;
}  // namespace magic

std::vector<double> newton(const MPolySystem& F, std::vector<double> x) {
  const int n = F.dim();
  std::vector<double> f(n), J(static_cast<size_t>(n) * n);
  for (int it = 0; it < magic::kNewtonSteps; ++it) {
    F.eval(x.data(), f.data(), J.data());
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), n, n);
    Eigen::Map<Eigen::VectorXd> fv(f.data(), n);
    Eigen::VectorXd dx = Jm.fullPivLu().solve(fv);
    if (!dx.allFinite()) break;
    for (int i = 0; i < n; ++i) x[i] -= dx[i];
  }
  return x;
}

bool insideWithSlack(const std::vector<double>& x, const std::vector<Interval>& box) {
  for (size_t i = 0; i < x.size(); ++i) {
    double slack = magic::kOutsideSlack * std::max(1.0, box[i].width());
    if (!(x[i] >= box[i].lo() - slack && x[i] <= box[i].hi() + slack)) return false;
  }
  return true;
}

}  // namespace

UResultantResult solveByUResultant(const std::vector<MPoly>& f, const std::vector<Interval>& box,
                                   const UResultantOptions& options) {
  const int n = static_cast<int>(f.size());
  if (n == 0 || static_cast<int>(box.size()) != n)
    throw Error("solveByUResultant: need n polynomials and an n-box, got " + std::to_string(n) +
                " and " + std::to_string(box.size()));
  for (int i = 0; i < n; ++i)
    if (f[static_cast<size_t>(i)].nvars() != n)
      throw Error("solveByUResultant: polynomial " + std::to_string(i) + " is not in " +
                  std::to_string(n) + " variables");
  UResultantResult out;
  out.bezout = 1;
  for (const MPoly& p : f) out.bezout *= std::max(1, p.totalDegree());

  // Homogenize (x_0 first) and add l = c . x, paired with x_0 and placed last.
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> U(0.5, 1.5);
  std::vector<MPoly> sys;
  MPoly l(n + 1);
  for (int j = 1; j <= n; ++j) {
    Monomial a(static_cast<size_t>(n) + 1, 0);
    a[static_cast<size_t>(j)] = 1;
    l.add(a, (rng() % 2 ? 1.0 : -1.0) * U(rng));
  }
  sys.push_back(l);
  for (const MPoly& p : f) sys.push_back(p.homogenize());
  MacaulayMatrix M = macaulayMatrix(sys, 0);
  const int N = static_cast<int>(M.monomials.size());
  std::vector<int> fRows, lRows;
  for (int r = 0; r < N; ++r) (M.block[static_cast<size_t>(r)] == 0 ? lRows : fRows).push_back(r);
  const int D = static_cast<int>(lRows.size());
  const int K = static_cast<int>(fRows.size());

  Eigen::MatrixXd F(K, N), L0(D, N), L1 = Eigen::MatrixXd::Zero(D, N);
  for (int r = 0; r < K; ++r) F.row(r) = M.A.row(fRows[r]);
  for (int r = 0; r < D; ++r) {
    L0.row(r) = M.A.row(lRows[r]);
    L1(r, lRows[r]) = 1.0;  // t multiplies x_0 * x^beta, the row's own monomial
  }
  // Eliminate the f-rows: pick K independent columns C1 by column pivoting.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(F);
  qr.setThreshold(magic::kRankTolerance);
  if (qr.rank() < K) {
    out.degenerate = true;
    return out;
  }
  Eigen::VectorXi perm = qr.colsPermutation().indices();
  std::vector<int> C1(perm.data(), perm.data() + K), C2(perm.data() + K, perm.data() + N);
  Eigen::MatrixXd F1(K, K), F2(K, D);
  for (int c = 0; c < K; ++c) F1.col(c) = F.col(C1[c]);
  for (int c = 0; c < D; ++c) F2.col(c) = F.col(C2[c]);
  Eigen::MatrixXd S = F1.fullPivLu().solve(F2);  // v_C1 = -S v_C2
  auto reduce = [&](const Eigen::MatrixXd& L) {
    Eigen::MatrixXd A1(D, K), A2(D, D);
    for (int c = 0; c < K; ++c) A1.col(c) = L.col(C1[c]);
    for (int c = 0; c < D; ++c) A2.col(c) = L.col(C2[c]);
    return Eigen::MatrixXd(A2 - A1 * S);
  };
  Eigen::MatrixXd P0 = reduce(L0), P1 = reduce(L1);
  // det(P0 + t P1) = 0  <=>  P0 v = t (-P1) v
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(P0, Eigen::MatrixXd(-P1), false);
  Eigen::VectorXcd alphas = ges.alphas();
  Eigen::VectorXd betas = ges.betas();
  double scale = std::max(P0.norm(), P1.norm());

  // indices of x_0^d and x_0^(d-1) x_j among the columns
  int d = 0;
  for (int e : M.monomials[0]) d += e;
  std::map<Monomial, int> col;
  for (int c = 0; c < N; ++c) col[M.monomials[static_cast<size_t>(c)]] = c;
  Monomial top(static_cast<size_t>(n) + 1, 0);
  top[0] = d;
  MPolySystem sysF(f);
  for (int k = 0; k < D; ++k) {
    if (std::abs(betas[k]) <= magic::kRankTolerance * scale) continue;  // infinite eigenvalue
    ++out.finiteRoots;
    std::complex<double> t = alphas[k] / betas[k];
    if (std::abs(t.imag()) > options.imagTolerance * (1.0 + std::abs(t))) continue;
    double tr = t.real();
    Eigen::MatrixXd P = P0 + tr * P1;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeFullV);
    Eigen::VectorXd z = svd.matrixV().col(D - 1);
    Eigen::VectorXd v(N);
    Eigen::VectorXd vC1 = -S * z;
    for (int c = 0; c < K; ++c) v[C1[c]] = vC1[c];
    for (int c = 0; c < D; ++c) v[C2[c]] = z[c];
    double v0 = v[col.at(top)];
    if (std::abs(v0) <= magic::kRankTolerance * v.norm()) continue;  // solution at infinity
    std::vector<double> x(static_cast<size_t>(n));
    for (int j = 1; j <= n; ++j) {
      Monomial m = top;
      m[0] = d - 1;
      m[static_cast<size_t>(j)] = 1;
      x[static_cast<size_t>(j) - 1] = v[col.at(m)] / v0;
    }
    x = newton(sysF, x);
    if (!insideWithSlack(x, box)) continue;
    bool certified = false;
    for (double r : magic::kCertifyRadii) {
      std::vector<Interval> X(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) X[i] = Interval(x[i] - r * (1 + std::fabs(x[i])), x[i] + r * (1 + std::fabs(x[i])));
      std::vector<Interval> Kx;
      if (krawczykTest(sysF, X, &Kx) != Certainty::Proven) continue;
      for (int it = 0; it < 30; ++it) {  // tighten
        std::vector<Interval> K2;
        if (krawczykTest(sysF, Kx, &K2) == Certainty::Refuted) break;
        double w0 = 0, w1 = 0;
        for (int i = 0; i < n; ++i) w0 = std::max(w0, Kx[i].width()), w1 = std::max(w1, K2[i].width());
        Kx = K2;
        if (!(w1 < w0)) break;
      }
      bool inBox = true, outside = false;
      for (int i = 0; i < n; ++i) {
        inBox = inBox && box[i].contains(Kx[i]);
        outside = outside || !overlaps(box[i], Kx[i]);
      }
      certified = true;
      if (outside) break;  // proven, but outside the box
      if (!inBox) {
        out.uncertified.push_back(x);  // straddles the box boundary
        break;
      }
      bool dup = false;
      for (const SolutionBox& s : out.solutions) {
        bool ov = true;
        for (int i = 0; i < n; ++i) ov = ov && overlaps(s.enclosure[i], Kx[i]);
        dup = dup || ov;
      }
      if (!dup) {
        SolutionBox s;
        s.enclosure = Kx;
        s.uniqueBox = X;
        for (const Interval& e : Kx) s.point.push_back(e.mid());
        out.solutions.push_back(std::move(s));
      }
      break;
    }
    if (!certified) out.uncertified.push_back(x);
  }
  std::sort(out.solutions.begin(), out.solutions.end(),
            [](const SolutionBox& a, const SolutionBox& b) { return a.point < b.point; });
  return out;
}

}  // namespace canny::algebra
