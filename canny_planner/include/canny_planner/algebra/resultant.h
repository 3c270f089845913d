#pragma once
/// \file
/// \brief Resultants of seed ch. 3: Sylvester, and the multivariate
/// (Macaulay) resultant of n homogeneous polynomials in n variables by
/// Method 1 (determinant ratios (3.10), with the partial coefficient
/// specialization of §3.1.1 when a denominator vanishes) and Method 2
/// (characteristic polynomials and monic divisions (3.11)).
///
/// Precision strategy (instead of the gap theorem's bit count, Theorem
/// 3.3.4): double coefficients are exact dyadic rationals, so the matrices
/// A^k_j of (3.4)–(3.5) are built over Q and their determinants and
/// characteristic polynomials are computed exactly (FLINT). The resultant's
/// zero test — Algorithm 3.1's solvability condition — is therefore exact;
/// the double `value` is only for display. gapTheoremBits() reports the
/// precision the thesis would need for the same decision.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/algebra/mpoly.h"
#include "canny_planner/algebra/polynomial.h"

namespace canny::algebra {

/// An exactly computed rational, with a double approximation.
struct ExactValue {
  double value = 0;       ///< nearest-ish double (display, not a decision)
  bool isZero = true;     ///< exact
  int sign = 0;           ///< exact: -1, 0, +1
  std::string rational;   ///< "p/q" in decimal
};

/// Sylvester matrix of f (degree m) and g (degree n), (m+n) x (m+n), rows of
/// shifted coefficients in descending powers. \throws canny::Error on a zero polynomial.
Eigen::MatrixXd sylvesterMatrix(const UPoly<double>& f, const UPoly<double>& g);
/// Res(f, g) = det(sylvesterMatrix(f, g)), exact. For f = a prod (x - r_i),
/// g = b prod (x - s_j): a^n b^m prod (r_i - s_j).
ExactValue sylvesterResultant(const UPoly<double>& f, const UPoly<double>& g);

/// \brief The matrix A^k of §3.1: rows x^(alpha - d_i e_i) f_i for alpha in
/// X_i^d (3.4)–(3.5), with f_k placed last in the partition order.
struct MacaulayMatrix {
  std::vector<Monomial> monomials;  ///< rows and columns (same order)
  std::vector<int> block;           ///< polynomial index i (0-based) owning each row
  Eigen::MatrixXd A;                ///< A(r, c) = coefficient of monomials[c] in row r
};

/// \param[in] f n homogeneous polynomials in n variables, f[i] paired with x_i.
/// \param[in] k 0-based index of the polynomial placed last.
/// \throws canny::Error on a non-homogeneous or zero polynomial or wrong sizes.
MacaulayMatrix macaulayMatrix(const std::vector<MPoly>& f, int k);

enum class ResultantMethod {
  DeterminantRatio,          ///< Method 1, (3.10); §3.1.1 fallback on a vanishing denominator
  CharacteristicPolynomial,  ///< Method 2, (3.11)
};

struct ResultantValue {
  ExactValue value;
  /// Method 1 met a vanishing a^k_{k-1,0} and used the lowest-degree terms
  /// of the specialized polynomials (u_1 = ... = u_n) instead (§3.1.1–3.1.2).
  bool usedSpecialization = false;
};

/// Multivariate resultant R(f_1..f_n) (normalised so that R(x_1^d1, ..., x_n^dn) = 1),
/// exact over Q. Sizes: matrices of N = C(d + n - 1, n - 1), d = 1 + sum(d_i - 1).
ResultantValue macaulayResultant(const std::vector<MPoly>& f,
                                 ResultantMethod method = ResultantMethod::DeterminantRatio);

/// Algorithm 3.1: true iff the homogeneous system has a non-trivial common
/// zero over C (R == 0, decided exactly). Affine input (n polynomials in n-1
/// variables) is homogenized first.
bool hasCommonProjectiveZero(const std::vector<MPoly>& f);

/// Bits needed by Theorem 3.3.4 to separate a non-zero solution coordinate
/// from zero for n polynomials of degree d and coefficient size c:
/// log2((3dc)^(n d^n)).
double gapTheoremBits(int n, int d, double c);

}  // namespace canny::algebra
