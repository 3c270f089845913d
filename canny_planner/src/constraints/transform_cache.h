#pragma once
// The body transforms of the last point or box per thread and scalar type
// (private to the constraints library: the piece evaluations and the centred
// forms share them).

#include <algorithm>
#include <memory>
#include <vector>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/algebra/interval.h"
#include "canny_planner/cspace/configuration_space.h"
#include "canny_planner/cspace/homogeneous_transform.h"

namespace canny::constraints::detail {

/// Body transforms of the last point or box a thread asked about, per scalar
/// type. The roadmap asks for many pieces (primitives) over the same point or
/// box in a row; the kinematic chain is then evaluated once. The key is the
/// exact input (doubles, or interval endpoints), and the configuration space
/// is held, so a key cannot match a different space at a reused address.
template <class S>
struct TransformCache {
  std::shared_ptr<const cspace::ConfigurationSpace> space;
  std::vector<double> key;
  std::vector<cspace::HTransform<S>> X;
};

inline void appendKey(std::vector<double>& key, double v) { key.push_back(v); }
inline void appendKey(std::vector<double>& key, const algebra::Interval& v) {
  key.push_back(v.lo());
  key.push_back(v.hi());
}

/// The transforms at `at` (a point or a box of n coordinates), seeded into
/// scalar type S by `seed` (variables for derivatives) when not cached.
template <class S, class T, class Seed>
const std::vector<cspace::HTransform<S>>& transformsAt(const std::shared_ptr<const cspace::ConfigurationSpace>& space,
                                               const T* at, int n, Seed seed) {
  thread_local TransformCache<S> cache;
  thread_local std::vector<double> key;
  key.clear();
  for (int i = 0; i < n; ++i) appendKey(key, at[i]);
  if (cache.space != space || cache.key != key) {
    std::vector<S> xs(n);
    seed(at, n, xs.data());
    space->bodyTransformsAt(xs.data(), cache.X);
    cache.space = space;
    cache.key = key;
  }
  return cache.X;
}

template <class T>
void seedValues(const T* at, int n, T* out) {
  std::copy(at, at + n, out);
}
template <class T>
void seedGradient(const T* at, int n, algebra::Dual<T, Eigen::Dynamic>* out) {
  for (int i = 0; i < n; ++i) out[i] = algebra::Dual<T, Eigen::Dynamic>::variable(at[i], i, n);
}
template <class T>
void seedHessian(const T* at, int n, algebra::Dual<algebra::Dual<T, Eigen::Dynamic>, Eigen::Dynamic>* out) {
  algebra::seedHessianVariables(at, n, out);
}

}  // namespace canny::constraints::detail
