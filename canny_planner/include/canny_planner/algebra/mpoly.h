#pragma once
/// \file
/// \brief Sparse multivariate polynomials with double coefficients (treated
/// as exact dyadic rationals by the resultant code): the small explicit
/// polynomials of seed ch. 3 (resultants in 2–3 variables, DESIGN.md §4).

#include <map>
#include <string>
#include <vector>

#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/square_system.h"

namespace canny::algebra {

/// Exponent vector of a monomial x_0^e0 ... x_{n-1}^e_{n-1}.
using Monomial = std::vector<int>;

/// \brief sum_alpha c_alpha x^alpha in a fixed number of variables.
class MPoly {
public:
  explicit MPoly(int nvars = 0) : n_(nvars) {}
  /// Adds c x^alpha; throws canny::Error on a wrong exponent count or a negative exponent.
  MPoly& add(const Monomial& alpha, double c);
  /// The polynomial x_i.
  static MPoly variable(int nvars, int i);
  static MPoly constant(int nvars, double c);

  int nvars() const { return n_; }
  const std::map<Monomial, double>& terms() const { return terms_; }
  double coeff(const Monomial& alpha) const;
  int totalDegree() const;
  bool isHomogeneous() const;
  bool isZero() const { return terms_.empty(); }
  /// f^h(x_0, x_1..x_n) = x_0^deg f(x_1/x_0, ...): one more variable, in front.
  MPoly homogenize() const;
  /// df/dx_i.
  MPoly derivative(int i) const;

  double eval(const double* x) const;
  /// Certified enclosure over a box (monomial-wise interval evaluation).
  Interval eval(const Interval* x) const;

  MPoly operator+(const MPoly& o) const;
  MPoly operator-(const MPoly& o) const;
  MPoly operator*(const MPoly& o) const;
  MPoly operator*(double s) const;

  std::string str() const;

private:
  int n_;
  std::map<Monomial, double> terms_;  // no zero coefficients stored
};

/// \brief Square system of n MPolys in n variables (eval, Jacobian, enclosures).
class MPolySystem : public SquareSystem {
public:
  /// \throws canny::Error unless there are n polynomials in n variables.
  explicit MPolySystem(std::vector<MPoly> f);
  int dim() const override { return static_cast<int>(f_.size()); }
  void eval(const double* x, double* f, double* J) const override;
  void evalBounds(const Interval* box, Interval* f, Interval* J) const override;
  const std::vector<MPoly>& polys() const { return f_; }

private:
  std::vector<MPoly> f_;
  std::vector<MPoly> df_;  // row-major derivatives
};

}  // namespace canny::algebra
