#pragma once
/// \file
/// \brief Equations of strata, silhouette curves and events (§4.3-4.4, §4.6),
/// for sets of dimension m <= 3 (after slicing), in point and interval form.
///
/// Curves (m - 1 equations): m = 2: the boundary curve g_a = 0 (a 1-stratum,
/// its own silhouette); m = 3: Σ(π12) of the surface g_a = 0, {g_a = 0,
/// ∂g_a/∂x3 = 0}, and the edge {g_a = g_b = 0}. Events (square systems):
/// vertices, critical points of π1 on curves, and the points where a
/// silhouette curve meets another leaf's zero set.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/constraints/min_max_set.h"
#include "canny_planner/roadmap/certainty.h"
#include "canny_planner/roadmap/krawczyk.h"

namespace canny::roadmap {

/// One scalar equation built from leaves.
struct Atom {
  enum Kind { Value, Partial, Cross, SecondPartial } kind;
  LeafId a, b;
  int j = 0;  ///< coordinate of Partial / SecondPartial
};

enum class CurveKind { Boundary2D, Silhouette3D, Edge3D };

struct CurveSpec {
  CurveKind kind;
  std::vector<LeafId> leaves;  ///< sorted
  std::vector<Atom> atoms() const;
  std::string key() const;
};

enum class EventKind { Vertex, Critical, Meet, Fold };

struct EventSpec {
  EventKind kind;
  std::vector<LeafId> leaves;    ///< all leaves zero at the event (sorted)
  std::vector<Atom> atoms;
  std::vector<CurveSpec> curves; ///< curves through the event
  bool needsHessianBounds = false;
  bool exclusionOnly = false;    ///< no Jacobian enclosure exists (folds: third derivatives)
  std::vector<LeafId> combo;     ///< the candidate stratum it was built on (leaves, unless a contact curve's)
  std::string key() const;
};

/// Evaluates atoms of a set: values and gradients at points and over boxes.
class AtomEvaluator {
public:
  explicit AtomEvaluator(const constraints::MinMaxSet& set);
  int dimension() const { return n_; }
  void point(const Atom& t, const double* x, double& v, double* grad) const;
  /// Returns false when no gradient enclosure is available.
  bool box(const Atom& t, const algebra::Interval* X, algebra::Interval& v, algebra::Interval* grad) const;
  /// The value enclosure alone (one derivative order less than box()).
  algebra::Interval boxValue(const Atom& t, const algebra::Interval* X) const;
  /// A square system of atoms (atoms.size() == dimension()). It remembers the
  /// pieces' enclosures over the last box it was asked about (its copies share
  /// that memory), so one system serves one thread at a time.
  SquareSystem system(const std::vector<Atom>& atoms) const;
  /// Value and Jacobian of a curve's equations at a point.
  void curve(const CurveSpec& c, const double* x, Eigen::VectorXd& F, Eigen::MatrixXd& J) const;
  bool hasHessianBounds() const { return hess_; }
  bool hasThirdBounds() const { return third_; }

private:
  const constraints::MinMaxSet& set_;
  bool hess_, third_;
  int n_;
};

/// Whether pieces p and q are the own pair of the contact curves that
/// MinMaxSet::contactCurves gave for them (one curve, whose pair they are).
bool ownPair(const std::vector<constraints::MinMaxSet::ContactCurve>& curves, int p, int q);

/// Every piece on a contact curve of two of `pieces` (one group).
void contactCovered(const constraints::MinMaxSet& set, int group, const std::vector<int>& pieces,
                    std::vector<int>& covered);

/// All event systems for dimension m (2 or 3) built on the given leaf
/// combinations (each sorted; sizes 1..m). With `set`, a pair that is a
/// contact curve's own pair (MinMaxSet::contactCurves) also gets, for every
/// other piece vanishing on the curve, the points where that piece's
/// silhouette meets the curve (its zero set contains the curve, so the
/// curve's own equations and the piece's silhouette condition). Fold systems
/// (m = 3: g = d3 g = d33 g = 0) get Jacobian enclosures, hence proofs, only
/// when `set` provides third derivatives (MinMaxSet::providesThirdBounds);
/// otherwise they are exclusion-only.
std::vector<EventSpec> eventSystems(int m, const std::vector<std::vector<LeafId>>& combos,
                                    const constraints::MinMaxSet* set = nullptr);

/// Is a point (or tiny box) where `zero` vanish on the boundary stratum of
/// those leaves, inside S? Proven when it is in S with some leaf of each group
/// of `zero` equal to a zero piece (other leaves of the group may vanish too,
/// as on a contact curve); Refuted when it is outside S or a leaf of such a
/// group is positive (the pair is apart there: not this stratum); Undecided
/// otherwise. Decided with interval signs.
Certainty stratumMembership(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero,
                            const algebra::Interval* X);

/// What mayHoldStratum needs of the groups of `zero` over a box W, for the
/// sub-boxes of W: per group (in the order of `zero`), the leaves that may be
/// its maximum somewhere in W where it vanishes (the others lie below one of
/// them throughout W, or below zero), and the pieces that may be each one's
/// value in W (candidatePieces over W: a superset on every sub-box).
struct StratumScope {
  struct Group {
    int group = -1;
    std::vector<int> leaves;
    std::vector<std::vector<int>> candidates;  ///< per leaf of `leaves`
    std::vector<char> degenerate;              ///< per leaf: a piece exactly zero on W
  };
  std::vector<Group> groups;
};
StratumScope stratumScope(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero, const algebra::Interval* W);

/// False only when no point of the box lies on the boundary stratum of `zero`
/// (the pieces' groups cannot vanish there, or a zero piece that is on no
/// contact curve of two zero pieces is no leaf's value that may be its group's
/// maximum there): the event solver's exclusion of sub-boxes. With the scope
/// of a box that holds X, only the scope's leaves are bounded over X (each
/// alone, at the cost of its own pieces) and the scope's candidates are taken.
bool mayHoldStratum(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero, const algebra::Interval* X,
                    const StratumScope* scope = nullptr);

/// Whether S is, over the box, the region on one side of a graph across the
/// slices x1 = const: there is a direction w with w1 = 0 along which the
/// gradient of every piece that may vanish in the box and decide S there is
/// proven positive. Each such piece's zero set is then a graph t = h(y) over
/// the plane normal to w, {piece >= 0} is {t >= h(y)}, and the min-max of
/// such sets is {t >= H(y)} with H the max-min of the h; the map
/// (y, t) -> (y, t - H(y)) makes S a half-space and keeps x1, so pi1 is
/// locally trivial on S in the box (no component of a slice begins, ends,
/// splits or merges there). False where that is not proven, where no piece
/// may vanish, or where a group is negative throughout (outside S).
/// Dimension 2 or 3.
bool graphAcrossSlices(const constraints::MinMaxSet& set, const algebra::Interval* X);

/// \brief Silhouettes of a piece constant along a direction across the slices.
///
/// For a 3-D set and a piece g constant along a direction d with d1 != 0
/// (MinMaxSet::pieceFlatDirection; e.g. a pair that the first joint moves
/// together), g, its derivatives and so every equation of its critical system
/// {g, d2 g, d3 g} and fold system {g, d3 g, d33 g} are constant along d. So
/// their solutions are lines along d, and each crosses the slice y1 = c
/// inside the shadow of the set's box along d. There it is a root of the
/// slice's square system {g, d3 g}. flatSilhouette() solves that system
/// (Krawczyk) and checks d2 g (critical) and d33 g (fold) over every root
/// box: where one excludes 0 at every root and nothing is left undecided,
/// that system has no solution in the set's box.
bool flatAcrossSlices(const constraints::MinMaxSet& set, LeafId piece);
struct FlatSilhouette {
  bool decided = false;     ///< the slice's system was solved without undecided boxes
  bool noCritical = false;  ///< the critical system has no solution in the box
  bool noFold = false;      ///< the fold system has no solution in the box
  int roots = 0;            ///< silhouette points in the slice
};
FlatSilhouette flatSilhouette(const std::shared_ptr<const constraints::MinMaxSet>& set, LeafId piece,
                              const KrawczykOptions& options);

/// Unit tangent of a curve from its Jacobian ((m-1) x m), sign by the generalized cross product.
Eigen::VectorXd curveTangent(const Eigen::MatrixXd& J);

std::string leavesKey(const std::vector<LeafId>& leaves);

} // namespace canny::roadmap
