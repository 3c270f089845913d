// The simplified Voronoi diagram of a three-dimensional box: an octree whose
// resolved boxes each hold one disc of a bisector sheet, and the graph of
// the discs' boundaries on the boxes' faces (V cut by the faces of the tree).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include "box_classifier.h"

namespace canny::voronoi::detail {

using algebra::Interval;

namespace {

/// Face f of a box: normal axis f / 2, the lower face when f is even.
constexpr int kFaces = 6;

/// The two axes other than `a`, ascending.
void others(int a, int& p, int& q) {
  p = a == 0 ? 1 : 0;
  q = a == 2 ? 1 : 2;
}

}  // namespace

/// V in three coordinates is a surface. In a box B with exactly one live
/// pair (a, c), rho > 0 on B and every component of the gradient of
/// g = C_a - C_c bounded away from zero (or zero throughout B: monotone()),
/// {g = 0} in B is the graph of a function strictly monotone in both other
/// coordinates over each coordinate plane (or a monotone curve times an
/// interval, or a coordinate plane): it meets every edge of B at most once
/// and every face (and every rectangle inside a face) in at most one arc,
/// and it is one disc whose boundary runs over B's faces. So V in B, when a and c are critical at one
/// of its points, is that disc, and its boundary is a cycle of chords, one
/// per face it crosses, between its crossings with B's edges. Any path on V
/// crosses from box to box through faces, and within a box the disc's
/// boundary joins where it enters and leaves: the union of the boundaries
/// (with the junctions, below) is connected wherever V is.
///
/// Where a box's face is part of a coarser neighbour R's face, R's chord on
/// that face does not end at the smaller box's edges: R's bisector is also
/// located on the smaller face's edges (inside R's face, where R's bounds
/// hold) and those points are joined to R's chord, so both sides meet.
class OctreeBuilder : public BoxClassifier {
public:
  using BoxClassifier::BoxClassifier;

  void run() {
    visit({0, 0, 0}, 0, allGroups());
    joinFaces();
  }

private:
  using Cell = std::array<long, 3>;

  struct Leaf {
    bool junction = false;
    Cell at{};
    int depth = 0;
    PieceId a, c;                 ///< resolved: the bisector
    bool convex = false;
    double rhoLo = 0.0;
    int centre = -1;              ///< junction: its centre node
  };

  struct Point {
    double x[3];
    Interval where[3];  ///< certified box around the zero
    int corner = -1;    ///< a grid corner exactly on the sheet: the bits of the box corner
    int edge = -1;      ///< else the edge (axis along) ...
    long line[2] = {0, 0};  ///< ... and its grid lines on the two other axes
  };

  std::vector<Interval> cellBox(const Cell& c, int depth) const {
    const long w = n_ >> depth;
    std::vector<Interval> b(3);
    for (int k = 0; k < 3; ++k) b[k] = Interval(gridLine(box_[k], c[k], n_), gridLine(box_[k], c[k] + w, n_));
    return b;
  }

  /// The zeros of g = C_a - C_c on the boundary of the box (c, w) (or of one
  /// of its faces, `face` >= 0), where every component of g's gradient has a
  /// certified sign over `bounds` (which holds the box): the grid corners
  /// exactly on the sheet and one crossing per edge whose ends differ in sign.
  /// false when a corner's sign is undecided.
  bool boundaryZeros(const PieceId& a, const PieceId& c, const Cell& at, long w, int face,
                     std::vector<Point>& out) const {
    out.clear();
    auto onFace = [&](int k) { return face < 0 || ((k >> (face / 2)) & 1) == face % 2; };
    int sg[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    double cx[8][3];
    for (int k = 0; k < 8; ++k) {
      if (!onFace(k)) continue;  // a corner off the face, maybe outside the bounds
      Interval pt[3];
      for (int ax = 0; ax < 3; ++ax) {
        cx[k][ax] = gridLine(box_[ax], at[ax] + ((k >> ax) & 1) * w, n_);
        pt[ax] = Interval(cx[k][ax]);
      }
      const Interval v = difference(a, c, pt);
      if (v.lo() == 0.0 && v.hi() == 0.0) sg[k] = 0;
      else if (sign(v) == 0) return false;
      else sg[k] = sign(v);
    }
    for (int k = 0; k < 8; ++k) {
      if (sg[k] != 0 || !onFace(k)) continue;
      Point p;
      for (int ax = 0; ax < 3; ++ax) {
        p.x[ax] = cx[k][ax];
        p.where[ax] = Interval(cx[k][ax]);
      }
      p.corner = k;
      out.push_back(p);
    }
    // Edges: along axis e from corner k (bit e clear) to k | 1 << e.
    for (int e = 0; e < 3; ++e)
      for (int k = 0; k < 8; ++k) {
        if ((k >> e) & 1) continue;
        const int k1 = k | (1 << e);
        if (!onFace(k) || !onFace(k1)) continue;
        if (sg[k] == 0 || sg[k1] == 0 || sg[k] == sg[k1]) continue;  // monotone: no zero inside
        Point p;
        const Interval t = locate(a, c, cx[k], e, cx[k][e], cx[k1][e], sg[k]);
        for (int ax = 0; ax < 3; ++ax) {
          p.x[ax] = cx[k][ax];
          p.where[ax] = Interval(cx[k][ax]);
        }
        p.x[e] = t.mid();
        p.where[e] = t;
        p.edge = e;
        int o1, o2;
        others(e, o1, o2);
        p.line[0] = at[o1] + ((k >> o1) & 1) * w;
        p.line[1] = at[o2] + ((k >> o2) & 1) * w;
        out.push_back(p);
      }
    return true;
  }

  static bool pointOnFace(const Point& p, const Cell& at, long w, int face) {
    const int ax = face / 2;
    const long line = at[ax] + (face % 2) * w;
    if (p.corner >= 0 || p.edge != ax) {
      // Corner points and edges not along the normal: compare the grid line.
      if (p.corner >= 0) return ((p.corner >> ax) & 1) == face % 2;
      int o1, o2;
      others(p.edge, o1, o2);
      return (o1 == ax ? p.line[0] : p.line[1]) == line;
    }
    return false;  // an edge along the face's normal leaves the face
  }

  /// Whether the zeros on face f are its four corners (the sheet is the
  /// face: its boundary is on the four faces beside it).
  static bool faceOfCorners(const std::vector<Point>& zeros, const Cell& at, long w, int f) {
    int corners = 0;
    for (const Point& p : zeros) corners += p.corner >= 0 && pointOnFace(p, at, w, f);
    return corners == 4;
  }

  /// The node of a zero on the grid, shared with every box that finds the
  /// same point (a corner is looked up on its three lines).
  int zeroNode(const Point& p, const PieceId& a, const PieceId& c, const Cell& at, long w) {
    std::vector<std::tuple<int, long, long, double>> keys;  // edge axis, its lines, position along
    if (p.corner >= 0) {
      for (int e = 0; e < 3; ++e) {
        int o1, o2;
        others(e, o1, o2);
        keys.emplace_back(e, at[o1] + ((p.corner >> o1) & 1) * w, at[o2] + ((p.corner >> o2) & 1) * w, p.x[e]);
      }
    } else {
      keys.emplace_back(p.edge, p.line[0], p.line[1], p.x[p.edge]);
    }
    for (const auto& [e, l1, l2, pos] : keys) {
      const double tol = 1e-9 * (box_[e].hi() - box_[e].lo());
      const auto it = crossings_.find(std::make_tuple(e, l1, l2, a.group, a.code(), c.group, c.code()));
      if (it == crossings_.end()) continue;
      for (const auto& [x, id] : it->second)
        if (std::abs(x - pos) <= tol) return id;
    }
    const int id = addNode(p.x, VoronoiNode::Crossing);
    for (const auto& [e, l1, l2, pos] : keys) {
      crossings_[std::make_tuple(e, l1, l2, a.group, a.code(), c.group, c.code())].emplace_back(pos, id);
      onLine_[std::make_tuple(e, l1, l2)].emplace_back(pos, id);
    }
    return id;
  }

  /// Whether every component of the gradient of C_a - C_c has a certified
  /// sign over the box or is zero throughout it (the bisector of two
  /// constraints that do not depend on that coordinate, a wall's). With one
  /// zero component the sheet is a monotone curve times an interval, with
  /// two a coordinate plane: a disc, met by each edge and face as above, or
  /// a face of the box itself (its edges then lie on neighbouring faces).
  bool monotone(const PieceId& a, const PieceId& c, const Interval* box) const {
    Interval ga[3], gc[3];
    pieceGradientBound(a, box, ga);
    pieceGradientBound(c, box, gc);
    int zero = 0;
    for (int k = 0; k < 3; ++k) {
      const Interval d = ga[k] - gc[k];
      if (d.lo() == 0.0 && d.hi() == 0.0) ++zero;
      else if (sign(d) == 0) return false;
    }
    return zero < 3;  // a constant difference: no sheet, or two equal constraints
  }

  /// 0 = no V in the box, 1 = resolved (its disc's chords added), -1 = split.
  int resolveBox(PieceId a, PieceId c, const Interval* box, const Cell& at, int depth, const std::vector<int>& groups,
                 double rhoLo) {
    if (c < a) std::swap(a, c);  // one key per bisector for the zeros of neighbours
    if (!monotone(a, c, box)) return -1;
    const long w = n_ >> depth;
    std::vector<Point> zeros;
    if (!boundaryZeros(a, c, at, w, -1, zeros)) return -1;
    if (zeros.empty() || (zeros.size() == 1 && zeros[0].corner >= 0)) {
      ++stats_.emptyBoxes;  // not met, or touched at one corner (that point is a neighbour's)
      return 0;
    }
    // Per face: its zeros, 0 or 2 (a strictly monotone curve through a
    // rectangle), or 1 at a corner (touched).
    std::array<std::array<int, 2>, kFaces> onFace{};
    for (int f = 0; f < kFaces; ++f) {
      int count = 0;
      onFace[f] = {-1, -1};
      for (size_t k = 0; k < zeros.size(); ++k)
        if (pointOnFace(zeros[k], at, w, f)) {
          if (count < 2) onFace[f][count] = static_cast<int>(k);
          ++count;
        }
      if (count == 4 && faceOfCorners(zeros, at, w, f)) count = 0;  // the face lies in the sheet
      if (count > 2 || (count == 1 && zeros[onFace[f][0]].corner < 0)) return -1;  // not as proven: decide smaller
      if (count < 2) onFace[f] = {-1, -1};
    }
    bool convex = false;
    const int crit = criticalAt(a, c, zeros[0].where, groups, convex);
    if (crit == 0) {
      ++stats_.emptyBoxes;  // a tie of constraints that are not the closest ones
      return 0;
    }
    if (crit < 0) return -1;
    ++stats_.resolvedArcs;
    std::vector<int> id(zeros.size());
    for (size_t k = 0; k < zeros.size(); ++k) id[k] = zeroNode(zeros[k], a, c, at, w);
    Leaf leaf;
    leaf.at = at;
    leaf.depth = depth;
    leaf.a = a;
    leaf.c = c;
    leaf.convex = convex;
    leaf.rhoLo = rhoLo;
    for (int f = 0; f < kFaces; ++f)
      if (onFace[f][0] >= 0) addEdge(id[onFace[f][0]], id[onFace[f][1]], a, c, convex, rhoLo);
    leafAt_[key(at, depth)] = leaves_.size();
    leaves_.push_back(leaf);
    return 1;
  }

  static std::array<long, 4> key(const Cell& at, int depth) { return {depth, at[0], at[1], at[2]}; }

  void visit(const Cell& at, int depth, const std::vector<int>& groups) {
    if (stop(depth)) return;
    const std::vector<Interval> box = cellBox(at, depth);
    double rhoLo = 0.0;
    std::vector<int> sub;
    const Step step = classify(
        box.data(), depth, groups,
        [&](const std::pair<PieceId, PieceId>& pair, double lo) {
          return resolveBox(pair.first, pair.second, box.data(), at, depth, groups, lo);
        },
        &rhoLo, sub);
    if (step == Step::Junction) {
      Leaf leaf;
      leaf.junction = true;
      leaf.at = at;
      leaf.depth = depth;
      leaf.rhoLo = rhoLo;
      leafAt_[key(at, depth)] = leaves_.size();
      leaves_.push_back(leaf);
    }
    if (step != Step::Split) return;
    const long h = (n_ >> depth) / 2;
    for (int k = 0; k < 8; ++k)
      visit({at[0] + (k & 1) * h, at[1] + ((k >> 1) & 1) * h, at[2] + ((k >> 2) & 1) * h}, depth + 1, sub);
  }

  /// The leaf (resolved or junction) of at most depth `depth` that holds the
  /// cell `at` of that depth, or -1.
  long containing(const Cell& at, int depth) const {
    for (int d = depth; d >= 0; --d) {
      const long w = n_ >> d;
      const Cell c{at[0] / w * w, at[1] / w * w, at[2] / w * w};
      const auto it = leafAt_.find(key(c, d));
      if (it != leafAt_.end()) return static_cast<long>(it->second);
    }
    return -1;
  }

  /// Neighbours across faces. A coarser resolved neighbour R: its bisector's
  /// zeros on the smaller face's edges, joined to R's chord on that face
  /// (all inside R's face, proven free). A junction: joined to every node on
  /// its edges and, through the middle of a shared face, to adjacent
  /// junctions; a coarser junction to the smaller resolved box's chord ends
  /// on that face.
  void joinFaces() {
    const PieceId none;
    for (size_t x = 0; x < leaves_.size(); ++x) {
      const Leaf& lx = leaves_[x];
      const long w = n_ >> lx.depth;
      for (int f = 0; f < kFaces; ++f) {
        const int ax = f / 2;
        Cell nb = lx.at;
        nb[ax] += f % 2 == 0 ? -w : w;
        if (nb[ax] < 0 || nb[ax] >= n_) continue;
        const long r = containing(nb, lx.depth);
        if (r < 0) continue;
        const Leaf& lr = leaves_[r];
        const bool coarser = lr.depth < lx.depth;
        if (!lr.junction && coarser) {
          // R's zeros on its own face (its chord's ends, or the face's
          // corners when the face lies in the sheet) and on the smaller face.
          const std::vector<int> big = faceNodes(lr, f ^ 1);
          std::vector<int> small;
          if (!faceNodes(lr, lx.at, w, f, small)) {
            // A corner of the smaller face undecided: its centre (inside R's
            // face) stands for it, joined to R's chord and to a junction.
            const int mid = faceCentre(lx.at, w, f);
            for (int end : big) addEdge(mid, end, none, none, false, lr.rhoLo);
            if (lx.junction) addEdge(centreOf(x), mid, none, none, false, lx.rhoLo);
            continue;
          }
          for (size_t i = 0; i < small.size(); ++i) {
            for (int end : big) addEdge(small[i], end, lr.a, lr.c, lr.convex, lr.rhoLo);
            for (size_t j = i + 1; j < small.size(); ++j) addEdge(small[i], small[j], lr.a, lr.c, lr.convex, lr.rhoLo);
            if (lx.junction) addEdge(centreOf(x), small[i], none, none, false, lx.rhoLo);
          }
        } else if (lr.junction && coarser && !lx.junction) {
          for (int end : faceNodes(lx, f)) addEdge(centreOf(r), end, none, none, false, lr.rhoLo);
        } else if (lr.junction && lx.junction && (coarser || f % 2 == 1)) {
          const int mid = faceCentre(lx.at, w, f);
          addEdge(centreOf(x), mid, none, none, false, lx.rhoLo);
          addEdge(centreOf(r), mid, none, none, false, lr.rhoLo);
        }
      }
    }
    // Junctions: their centre joined to every node on their twelve edges.
    for (size_t x = 0; x < leaves_.size(); ++x) {
      if (!leaves_[x].junction) continue;
      const Leaf& lx = leaves_[x];
      const long w = n_ >> lx.depth;
      for (int e = 0; e < 3; ++e) {
        int o1, o2;
        others(e, o1, o2);
        const double t0 = gridLine(box_[e], lx.at[e], n_), t1 = gridLine(box_[e], lx.at[e] + w, n_);
        for (int k = 0; k < 4; ++k) {
          const auto it = onLine_.find(std::make_tuple(e, lx.at[o1] + (k & 1) * w, lx.at[o2] + (k >> 1) * w));
          if (it == onLine_.end()) continue;
          for (const auto& [pos, id] : it->second)
            if (pos >= t0 && pos <= t1) addEdge(centreOf(x), id, none, none, false, lx.rhoLo);
        }
      }
    }
  }

  /// The nodes of the zeros of resolved leaf l's bisector on face f of the
  /// box (at, w) inside it (by default its own).
  /// false when a corner's sign is undecided.
  bool faceNodes(const Leaf& l, const Cell& at, long w, int f, std::vector<int>& ids) {
    std::vector<Point> zeros;
    ids.clear();
    if (!boundaryZeros(l.a, l.c, at, w, f, zeros)) return false;
    for (const Point& p : zeros) ids.push_back(zeroNode(p, l.a, l.c, at, w));
    return true;
  }
  std::vector<int> faceNodes(const Leaf& l, int f) {
    std::vector<int> ids;
    faceNodes(l, l.at, n_ >> l.depth, f, ids);
    return ids;
  }

  /// The centre of the box (at, w), or with face >= 0 the centre of that face.
  void centrePoint(const Cell& at, long w, int face, double* m) const {
    for (int k = 0; k < 3; ++k) m[k] = gridLine(box_[k], 2 * at[k] + w, 2 * n_);
    if (face >= 0) m[face / 2] = gridLine(box_[face / 2], at[face / 2] + (face % 2) * w, n_);
  }
  /// A junction node at the centre of face f of the box (at, w).
  int faceCentre(const Cell& at, long w, int f) {
    double m[3];
    centrePoint(at, w, f, m);
    return addNode(m, VoronoiNode::Junction);
  }
  int centreOf(size_t leaf) {
    Leaf& l = leaves_[leaf];
    if (l.centre < 0) {
      double m[3];
      centrePoint(l.at, n_ >> l.depth, -1, m);
      l.centre = addNode(m, VoronoiNode::Junction);
    }
    return l.centre;
  }

  std::vector<Leaf> leaves_;
  std::map<std::array<long, 4>, size_t> leafAt_;
  std::map<std::tuple<int, long, long, int, int, int, int>, std::vector<std::pair<double, int>>> crossings_;
  std::map<std::tuple<int, long, long>, std::vector<std::pair<double, int>>> onLine_;
};

void buildOctree(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                 std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st) {
  OctreeBuilder(d, s, o, nodes, edges, st).run();
}

}  // namespace canny::voronoi::detail
