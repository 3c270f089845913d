#include "canny_planner/algebra/resultant.h"

#include <flint/fmpq_mat.h>

#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "flint_util.h"

namespace canny::algebra {

namespace {

using flint::Fmpq;
using flint::FmpqPoly;

struct FmpqMat {
  fmpq_mat_t v;
  FmpqMat(slong r, slong c) { fmpq_mat_init(v, r, c); }
  ~FmpqMat() { fmpq_mat_clear(v); }
  FmpqMat(const FmpqMat&) = delete;
  FmpqMat& operator=(const FmpqMat&) = delete;
};

// Principal submatrix of A on `idx`, exactly, optionally negated.
void setSub(FmpqMat& M, const Eigen::MatrixXd& A, const std::vector<int>& idx, bool negate) {
  for (size_t r = 0; r < idx.size(); ++r)
    for (size_t c = 0; c < idx.size(); ++c) {
      double x = A(idx[r], idx[c]);
      flint::setFmpq(fmpq_mat_entry(M.v, static_cast<slong>(r), static_cast<slong>(c)), negate ? -x : x);
    }
}

ExactValue toExact(const fmpq_t q) {
  ExactValue e;
  e.sign = fmpq_sgn(q);
  e.isZero = e.sign == 0;
  e.value = fmpq_get_d(q);
  char* s = fmpq_get_str(nullptr, 10, q);
  e.rational = s;
  flint_free(s);
  return e;
}

std::vector<Monomial> monomialsOfDegree(int n, int d) {
  std::vector<Monomial> out;
  Monomial a(static_cast<size_t>(n), 0);
  // recursive enumeration, lexicographically descending in x_0
  std::function<void(int, int)> rec = [&](int i, int left) {
    if (i == n - 1) {
      a[static_cast<size_t>(i)] = left;
      out.push_back(a);
      return;
    }
    for (int e = left; e >= 0; --e) {
      a[static_cast<size_t>(i)] = e;
      rec(i + 1, left - e);
    }
  };
  if (n > 0) rec(0, d);
  return out;
}

// a^k_j = det(A^k_j): rows/cols of blocks with polynomial index <= j (0-based: < j+1).
std::vector<int> blockRows(const MacaulayMatrix& M, int jCount) {
  std::vector<int> idx;
  for (size_t r = 0; r < M.block.size(); ++r)
    if (M.block[r] < jCount) idx.push_back(static_cast<int>(r));
  return idx;
}

void detOf(const MacaulayMatrix& M, int jCount, fmpq_t out) {
  std::vector<int> idx = blockRows(M, jCount);
  if (idx.empty()) {
    fmpq_one(out);
    return;
  }
  FmpqMat S(static_cast<slong>(idx.size()), static_cast<slong>(idx.size()));
  setSub(S, M.A, idx, false);
  fmpq_mat_det(out, S.v);
}

// abar^k_j(u) = det(u I + A^k_j) = charpoly(-A^k_j).
void charpolyOf(const MacaulayMatrix& M, int jCount, fmpq_poly_t out) {
  std::vector<int> idx = blockRows(M, jCount);
  if (idx.empty()) {
    fmpq_poly_one(out);
    return;
  }
  FmpqMat S(static_cast<slong>(idx.size()), static_cast<slong>(idx.size()));
  setSub(S, M.A, idx, true);
  fmpq_mat_charpoly(out, S.v);
}

// Lowest-degree term of a polynomial: degree and coefficient.
slong lowestTerm(const fmpq_poly_t p, fmpq_t c) {
  for (slong e = 0; e <= fmpq_poly_degree(p); ++e) {
    fmpq_poly_get_coeff_fmpq(c, p, e);
    if (!fmpq_is_zero(c)) return e;
  }
  fmpq_zero(c);
  return -1;
}

void checkSystem(const std::vector<MPoly>& f, const char* who) {
  const int n = static_cast<int>(f.size());
  if (n == 0) throw Error(std::string(who) + ": empty system");
  for (int i = 0; i < n; ++i) {
    if (f[i].nvars() != n)
      throw Error(std::string(who) + ": polynomial " + std::to_string(i) + " has " +
                  std::to_string(f[i].nvars()) + " variables, expected " + std::to_string(n));
    if (f[i].isZero()) throw Error(std::string(who) + ": polynomial " + std::to_string(i) + " is zero");
    if (!f[i].isHomogeneous())
      throw Error(std::string(who) + ": polynomial " + std::to_string(i) + " is not homogeneous");
  }
}

}  // namespace

Eigen::MatrixXd sylvesterMatrix(const UPoly<double>& f, const UPoly<double>& g) {
  int m = f.degree(), n = g.degree();
  if (m < 0 || n < 0) throw Error("sylvesterMatrix: zero polynomial");
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m + n, m + n);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k <= m; ++k) S(r, r + k) = f[m - k];
  for (int r = 0; r < m; ++r)
    for (int k = 0; k <= n; ++k) S(n + r, r + k) = g[n - k];
  return S;
}

ExactValue sylvesterResultant(const UPoly<double>& f, const UPoly<double>& g) {
  Eigen::MatrixXd S = sylvesterMatrix(f, g);
  Fmpq d;
  if (S.rows() == 0) {
    fmpq_one(d.v);
    return toExact(d.v);
  }
  FmpqMat M(S.rows(), S.cols());
  std::vector<int> idx(static_cast<size_t>(S.rows()));
  std::iota(idx.begin(), idx.end(), 0);
  setSub(M, S, idx, false);
  fmpq_mat_det(d.v, M.v);
  return toExact(d.v);
}

MacaulayMatrix macaulayMatrix(const std::vector<MPoly>& f, int k) {
  checkSystem(f, "macaulayMatrix");
  const int n = static_cast<int>(f.size());
  if (k < 0 || k >= n) throw Error("macaulayMatrix: k = " + std::to_string(k) + " out of range");
  std::vector<int> deg(static_cast<size_t>(n));
  int d = 1;
  for (int i = 0; i < n; ++i) {
    deg[static_cast<size_t>(i)] = f[static_cast<size_t>(i)].totalDegree();
    d += deg[static_cast<size_t>(i)] - 1;
  }
  std::vector<int> order;
  for (int i = 0; i < n; ++i)
    if (i != k) order.push_back(i);
  order.push_back(k);
  MacaulayMatrix M;
  std::vector<Monomial> all = monomialsOfDegree(n, d);
  // rows grouped by block in partition order (3.4); columns in the same order
  std::vector<std::vector<Monomial>> blocks(static_cast<size_t>(n));
  for (const Monomial& a : all)
    for (int i : order)
      if (a[static_cast<size_t>(i)] >= deg[static_cast<size_t>(i)]) {
        blocks[static_cast<size_t>(i)].push_back(a);
        break;
      }
  for (int i : order)
    for (const Monomial& a : blocks[static_cast<size_t>(i)]) {
      M.monomials.push_back(a);
      M.block.push_back(i);
    }
  std::map<Monomial, int> column;
  for (size_t c = 0; c < M.monomials.size(); ++c) column[M.monomials[c]] = static_cast<int>(c);
  const int N = static_cast<int>(M.monomials.size());
  M.A = Eigen::MatrixXd::Zero(N, N);
  for (int r = 0; r < N; ++r) {
    int i = M.block[static_cast<size_t>(r)];
    Monomial beta = M.monomials[static_cast<size_t>(r)];
    beta[static_cast<size_t>(i)] -= deg[static_cast<size_t>(i)];
    for (const auto& [alpha, c] : f[static_cast<size_t>(i)].terms()) {
      Monomial m(alpha.size());
      for (size_t v = 0; v < alpha.size(); ++v) m[v] = alpha[v] + beta[v];
      M.A(r, column.at(m)) = c;
    }
  }
  return M;
}

ResultantValue macaulayResultant(const std::vector<MPoly>& f, ResultantMethod method) {
  checkSystem(f, "macaulayResultant");
  const int n = static_cast<int>(f.size());
  ResultantValue out;
  std::vector<MacaulayMatrix> A;
  for (int k = 0; k < n; ++k) A.push_back(macaulayMatrix(f, k));

  if (method == ResultantMethod::DeterminantRatio) {
    // (3.10): R_k = a^k_k R_{k-1} / a^k_{k-1}, R_0 = 1.
    Fmpq R, num, den;
    fmpq_one(R.v);
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      detOf(A[k], k, den.v);      // a^k_{k-1,0}: blocks of f_1..f_{k-1} (0-based < k)
      detOf(A[k], k + 1, num.v);  // a^k_{k,0}
      if (fmpq_is_zero(den.v)) {
        ok = false;
        break;
      }
      fmpq_mul(R.v, R.v, num.v);
      fmpq_div(R.v, R.v, den.v);
    }
    if (ok) {
      out.value = toExact(R.v);
      return out;
    }
    // §3.1.1: lowest-degree terms of the specialized polynomials (u_i = u).
    out.usedSpecialization = true;
    FmpqPoly a0, a1;
    Fmpq c, c0, c1;
    fmpq_one(c.v);
    slong e = 0;
    for (int k = 0; k < n; ++k) {
      charpolyOf(A[k], k, a0.v);
      charpolyOf(A[k], k + 1, a1.v);
      slong e0 = lowestTerm(a0.v, c0.v), e1 = lowestTerm(a1.v, c1.v);
      if (e0 < 0 || e1 < 0) throw Error("macaulayResultant: characteristic polynomial vanished");
      fmpq_mul(c.v, c.v, c1.v);
      fmpq_div(c.v, c.v, c0.v);
      e += e1 - e0;
    }
    if (e > 0) fmpq_zero(c.v);  // the constant term of R-bar is zero
    out.value = toExact(c.v);
    return out;
  }

  // Method 2, (3.11): bbar = abar^k_{k-1} / Rbar_{k-1}; Rbar_k = abar^k_k / bbar.
  FmpqPoly R, a0, a1, b;
  fmpq_poly_one(R.v);
  for (int k = 0; k < n; ++k) {
    charpolyOf(A[k], k, a0.v);
    charpolyOf(A[k], k + 1, a1.v);
    fmpq_poly_div(b.v, a0.v, R.v);
    fmpq_poly_div(R.v, a1.v, b.v);
  }
  Fmpq r0;
  fmpq_poly_get_coeff_fmpq(r0.v, R.v, 0);
  out.value = toExact(r0.v);
  return out;
}

bool hasCommonProjectiveZero(const std::vector<MPoly>& f) {
  if (f.empty()) throw Error("hasCommonProjectiveZero: empty system");
  std::vector<MPoly> h;
  if (f[0].nvars() + 1 == static_cast<int>(f.size())) {
    for (const MPoly& p : f) h.push_back(p.homogenize());
  } else {
    h = f;
  }
  return macaulayResultant(h).value.isZero;
}

double gapTheoremBits(int n, int d, double c) {
  if (n < 1 || d < 1 || !(c > 0)) throw Error("gapTheoremBits: need n >= 1, d >= 1, c > 0");
  return n * std::pow(static_cast<double>(d), n) * std::log2(3.0 * d * c);
}

}  // namespace canny::algebra
