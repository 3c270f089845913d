#include "canny_planner/algebra/bernstein.h"

#include <algorithm>
#include <climits>

#include "canny_planner/algebra/error.h"

namespace canny::algebra {

std::vector<Interval> bernsteinCoefficients(const UPoly<Interval>& p, double a, double b) {
  if (!(a < b)) throw Error("bernsteinCoefficients: interval is empty or a point");
  const int n = std::max(0, p.size() - 1);
  std::vector<Interval> c(p.coeffs());
  if (c.empty()) c.push_back(Interval(0.0));
  // Taylor shift: coefficients of p(a + y).
  if (a != 0.0) {
    Interval A(a);
    for (int i = 0; i < n; ++i)
      for (int j = n - 1; j >= i; --j) c[j] += A * c[j + 1];
  }
  // Scale: q(t) = p(a + w t).
  Interval w = Interval(b) - Interval(a);
  Interval wk(1.0);
  for (int k = 1; k <= n; ++k) {
    wk *= w;
    c[k] *= wk;
  }
  // Binomials C(m, i) for m <= n by Pascal's rule (exact until 2^53, outward after).
  std::vector<std::vector<Interval>> C(n + 1);
  for (int m = 0; m <= n; ++m) {
    C[m].assign(m + 1, Interval(1.0));
    for (int i = 1; i < m; ++i) C[m][i] = C[m - 1][i - 1] + C[m - 1][i];
  }
  std::vector<Interval> out(n + 1);
  for (int k = 0; k <= n; ++k) {
    Interval s(0.0);
    for (int i = 0; i <= k; ++i) s += (C[k][i] / C[n][i]) * c[i];
    out[k] = s;
  }
  return out;
}

void deCasteljauSplit(const std::vector<Interval>& coeffs, const Interval& tau,
                      std::vector<Interval>& left, std::vector<Interval>& right) {
  const size_t n1 = coeffs.size();
  std::vector<Interval> work(coeffs);
  left.resize(n1);
  right.resize(n1);
  Interval one_minus = Interval(1.0) - tau;
  bool half = tau.lo() == 0.5 && tau.hi() == 0.5;
  left[0] = work[0];
  right[n1 - 1] = work[n1 - 1];
  for (size_t j = 1; j < n1; ++j) {
    for (size_t i = 0; i + j < n1; ++i) {
      work[i] = half ? (work[i] + work[i + 1]) * 0.5 : one_minus * work[i] + tau * work[i + 1];
    }
    left[j] = work[0];
    right[n1 - 1 - j] = work[n1 - 1 - j];
  }
}

Interval bernsteinRange(const std::vector<Interval>& coeffs) {
  Interval r = coeffs.empty() ? Interval(0.0) : coeffs[0];
  for (const Interval& c : coeffs) r = hull(r, c);
  return r;
}

void signVariations(const std::vector<Interval>& coeffs, int& vmin, int& vmax) {
  // DP over the last nonzero sign: state 0 = none yet, 1 = positive, 2 = negative.
  constexpr int kNone = INT_MAX / 4;
  int mn[3] = {0, kNone, kNone};
  int mx[3] = {0, -kNone, -kNone};
  for (const Interval& c : coeffs) {
    bool canPos = c.hi() > 0, canNeg = c.lo() < 0, canZero = c.containsZero();
    int nmn[3] = {kNone, kNone, kNone}, nmx[3] = {-kNone, -kNone, -kNone};
    for (int s = 0; s < 3; ++s) {
      if (mn[s] >= kNone) continue;
      if (canZero) {
        nmn[s] = std::min(nmn[s], mn[s]);
        nmx[s] = std::max(nmx[s], mx[s]);
      }
      if (canPos) {
        int add = (s == 2) ? 1 : 0;
        nmn[1] = std::min(nmn[1], mn[s] + add);
        nmx[1] = std::max(nmx[1], mx[s] + add);
      }
      if (canNeg) {
        int add = (s == 1) ? 1 : 0;
        nmn[2] = std::min(nmn[2], mn[s] + add);
        nmx[2] = std::max(nmx[2], mx[s] + add);
      }
    }
    std::copy(nmn, nmn + 3, mn);
    std::copy(nmx, nmx + 3, mx);
  }
  vmin = std::min(mn[0], std::min(mn[1], mn[2]));
  vmax = std::max(mx[0], std::max(mx[1], mx[2]));
}

}  // namespace canny::algebra
