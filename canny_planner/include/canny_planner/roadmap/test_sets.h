#pragma once
/// \file
/// \brief Sets of known topology, written as MinMaxSets with polynomial leaves,
/// for the roadmap's tests and benchmark: the solid of figure 4.1, the torus of
/// figures 4.10-4.11, two balls, a spherical shell, squares with discs.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/constraints/min_max_set.h"

namespace canny::roadmap {

/// \brief A real polynomial in n variables, sum of c * prod x_i^e_i.
class Polynomial {
public:
  struct Term {
    double coeff;
    std::vector<int> exps;
  };
  explicit Polynomial(int n) : n_(n) {}
  int dimension() const { return n_; }
  /// Adds coeff * prod x_i^exps[i]; exps has n entries.
  void add(double coeff, std::vector<int> exps);
  Polynomial derivative(int i) const;
  double eval(const double* x) const;
  /// Natural interval extension (outward rounded).
  algebra::Interval evalBox(const algebra::Interval* box) const;
  const std::vector<Term>& terms() const { return terms_; }

  static Polynomial constant(int n, double c);
  static Polynomial coordinate(int n, int i);
  Polynomial operator+(const Polynomial& o) const;
  Polynomial operator*(const Polynomial& o) const;
  Polynomial operator*(double s) const;
  Polynomial operator-(const Polynomial& o) const { return *this + o * -1.0; }

private:
  int n_;
  std::vector<Term> terms_;
};

/// \brief MinMaxSet whose leaves are polynomials, with Hessian and third-derivative enclosures.
/// Leaf enclosures intersect the natural extension with the mean-value form.
class PolynomialSet : public constraints::MinMaxSet {
public:
  PolynomialSet(std::string name, std::vector<algebra::Interval> box,
                std::vector<std::vector<Polynomial>> groups);

  const std::string& name() const { return name_; }
  int dimension() const override { return n_; }
  const std::vector<algebra::Interval>& box() const override { return box_; }
  int numGroups() const override { return static_cast<int>(leaves_.size()); }
  int numLeaves(int group) const override;
  double value(int group, int leaf, const double* x) const override;
  void gradient(int group, int leaf, const double* x, double* grad) const override;
  void hessian(int group, int leaf, const double* x, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box,
                     algebra::Interval* grad) const override;
  bool providesHessianBounds() const override { return true; }
  void hessianBound(int group, int leaf, const algebra::Interval* box,
                    algebra::Interval* hess) const override;
  bool providesThirdBounds() const override { return true; }
  bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                       algebra::Interval* out) const override;
  bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const override;
  std::string leafName(int group, int leaf) const override;

private:
  struct Leaf {
    Polynomial f;
    std::vector<Polynomial> grad;
    std::vector<Polynomial> hess;   // row-major n x n
    std::vector<Polynomial> third;  // n x n x n, [(a n + b) n + i]
  };
  const Leaf& leafAt(int group, int leaf) const;

  std::string name_;
  int n_;
  std::vector<algebra::Interval> box_;
  std::vector<std::vector<Leaf>> leaves_;
};

/// A known-topology set with its expected number of connected components.
struct TestSet {
  std::shared_ptr<const PolynomialSet> set;
  int expectedComponents;
};

/// r^2 - |x - c|^2 (positive inside the ball).
Polynomial ballInside(const Eigen::VectorXd& c, double r);
/// |x - c|^2 - r^2 (positive outside the ball).
Polynomial ballOutside(const Eigen::VectorXd& c, double r);

/// Figure 4.1: ellipsoid with semi-axes (2, 1.2, 1) and a cylindrical hole of
/// radius 0.4 along a slightly tilted axis through the centre. One component.
TestSet figure41Solid();
/// Solid torus, major radius R, minor r, axis x3 (figures 4.10-4.11). One component.
TestSet solidTorus(double R = 1.0, double r = 0.4);
/// Union of two disjoint balls (one group, two leaves). Two components.
TestSet twoBalls();
/// Shell 0.5 <= |x| <= 1. One component.
TestSet sphericalShell();
/// Unit square minus discs (centre x, centre y, radius); components given by caller.
TestSet squareWithDiscs(const std::vector<Eigen::Vector3d>& discs, int expectedComponents);
/// Unit square with two discs leaving a vertical gap of width `gap` at x = 0.5. One component.
TestSet narrowPassage(double gap);
/// Unit square cut in two by a wall of overlapping discs along x = 0.5. Two components.
TestSet blockedSquare();

} // namespace canny::roadmap
