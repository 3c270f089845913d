#pragma once
/// \file
/// \brief A square system F : R^n -> R^n given by evaluation (double, with
/// Jacobian) and by certified enclosures over boxes: the input of the box
/// solver (box_solver.h). AutoDiffSystem builds both from one templated
/// function, through Dual numbers (dual.h) and intervals.

#include <string>
#include <utility>
#include <vector>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/algebra/error.h"
#include "canny_planner/algebra/interval.h"

namespace canny::algebra {

/// \brief F : R^n -> R^n. Implementations are immutable; methods are const
/// and must be thread-safe.
class SquareSystem {
public:
  virtual ~SquareSystem() = default;
  /// n, the number of unknowns and of equations.
  virtual int dim() const = 0;
  /// \param[in] x n values. \param[out] f n values F(x).
  /// \param[out] J row-major n x n Jacobian dF_i/dx_j at x, or nullptr (skip).
  virtual void eval(const double* x, double* f, double* J) const = 0;
  /// Certified enclosures over a box.
  /// \param[in] box n intervals. \param[out] f n intervals containing F(box).
  /// \param[out] J row-major n x n intervals containing every Jacobian on the
  /// box, or nullptr (skip). Must be valid for point boxes as well (used for
  /// an enclosure of F at the box centre).
  virtual void evalBounds(const Interval* box, Interval* f, Interval* J) const = 0;
};

/// \brief SquareSystem from a functor with
///   `int dim() const` and `template <class S> void operator()(const S* x, S* f) const`
/// evaluated with S = double, Dual<double, Dynamic> (Jacobian), Interval and
/// Dual<Interval, Dynamic> (Jacobian enclosure). The functor must use only
/// operations that Interval supports (+ - * /, sqr, sqrt, sin, cos, pow, ...).
template <class Fn>
class AutoDiffSystem : public SquareSystem {
public:
  explicit AutoDiffSystem(Fn fn) : fn_(std::move(fn)) {}
  int dim() const override { return fn_.dim(); }

  void eval(const double* x, double* f, double* J) const override {
    const int n = dim();
    if (!J) {
      fn_(x, f);
      return;
    }
    using D = Dual<double, Eigen::Dynamic>;
    std::vector<D> xs(n), fs(n);
    for (int i = 0; i < n; ++i) xs[i] = D::variable(x[i], i, n);
    fn_(xs.data(), fs.data());
    for (int i = 0; i < n; ++i) {
      f[i] = fs[i].v;
      for (int j = 0; j < n; ++j) J[i * n + j] = fs[i].grad(j);
    }
  }

  void evalBounds(const Interval* box, Interval* f, Interval* J) const override {
    const int n = dim();
    if (!J) {
      fn_(box, f);
      return;
    }
    using D = Dual<Interval, Eigen::Dynamic>;
    std::vector<D> xs(n), fs(n);
    for (int i = 0; i < n; ++i) xs[i] = D::variable(box[i], i, n);
    fn_(xs.data(), fs.data());
    for (int i = 0; i < n; ++i) {
      f[i] = fs[i].v;
      for (int j = 0; j < n; ++j) J[i * n + j] = fs[i].grad(j);
    }
  }

  const Fn& function() const { return fn_; }

private:
  Fn fn_;
};

template <class Fn>
AutoDiffSystem<Fn> makeAutoDiffSystem(Fn fn) {
  return AutoDiffSystem<Fn>(std::move(fn));
}

}  // namespace canny::algebra
