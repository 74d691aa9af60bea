// Sweep building the vertical trapezoidal decomposition of free space (paper section 4.1).
//
// Private to src/cover.cpp.  The horizontal decomposition is the same sweep run on coordinates rotated
// by -90 degrees, so everything here is written for vertical walls only.
//
// Method:
//   1. Events are the distinct x of all vertices and of all proper crossings between edges of different
//      polygons, merged when closer than eps (equal coordinates are the norm in our rectilinear scenes).
//   2. Between consecutive events (a slab) no two edges cross, so the non-vertical edges spanning the
//      slab are totally ordered by their y at the slab's middle.  Walking that order upwards while
//      summing each polygon's winding contribution tells which y-intervals are free (inside the
//      boundary, inside no obstacle) -- no point-in-polygon query, and overlapping / nested / duplicate
//      obstacles, obstacles crossing the boundary and edges touching each other need no special case.
//   3. A free interval becomes a trapezoid, merged with the previous slab's trapezoid when the wall
//      between them is purely artificial: same bottom and top (collinear through the wall, equal end
//      points) and no vertex or crossing strictly between them.  What remains is the standard
//      trapezoidal map: walls only through vertices and crossings, O(m + I) trapezoids.
//   4. A wall is artificial exactly where the neighbouring slab has free space across it; this is read
//      off the neighbouring slab's free intervals, so a vertical obstacle edge lying on part of a wall
//      correctly makes that part non-artificial.
//
// Cost.  Rebuilding every slab's order (the first version) costs the sum over slabs of the edges
// crossing them, Theta(m^2) for n long staggered bars (bench/scale.cpp's "staggered" scenes).  So the
// order is kept from slab to slab in a balanced tree (SweepStatus) and at each event line only the
// *touched* part is redone: the gaps whose closure meets a vertex or crossing of the line or a vertical
// edge on it, and the edges ending or crossing there.  An untouched gap has the same two edges on both
// sides of the line and the same winding (a polygon's boundary can only change the winding across the
// line where it meets the line, i.e. at a vertex or along a vertical edge), so step 3 would merge
// across it anyway: its trapezoid simply continues.  The result is the same, trapezoid for trapezoid
// and in the same order, as rebuilding every slab (tests/unit/cover_sweep_test.cpp compares the two).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "detail/stop_poll.hpp"
#include "tightfit/geometry.hpp"

namespace tightfit::detail {

/// A trapezoid in the sweep frame: vertical walls at x0 < x1; bottom from (x0, yb0) to (x1, yb1), top
/// from (x0, yt0) to (x1, yt1).  yb0 == yt0 (or yb1 == yt1) exactly when the wall collapsed to a point
/// (a triangle).  The artificial parts of the left and right walls are y-intervals [lo, hi].
struct SweepTrapezoid {
  double x0 = 0, x1 = 0, yb0 = 0, yt0 = 0, yb1 = 0, yt1 = 0;
  int k0 = 0, k1 = 0;  ///< event indices of the walls
  std::vector<std::pair<double, double>> left_artificial, right_artificial;
};

struct SweepResult {
  std::vector<SweepTrapezoid> trapezoids;
  std::vector<Vec2> crossings;  ///< proper crossings between edges of different polygons
  std::vector<std::pair<int, int>> crossing_edges;  ///< the two edges (sweep_edges indices) of each crossing
  std::size_t slabs = 0;        ///< number of slabs swept (diagnostics / bench)
};

struct SweepEdge {
  Vec2 l, r;     ///< end points with l before r in (x, y) order
  int poly = 0;  ///< index into the polygon list; 0 is the boundary
  /// Winding change when crossing the edge upwards: +1 entering the polygon's interior (interior
  /// above), -1 leaving it.  For a counter-clockwise ring the interior is left of the direction of
  /// travel, so a rightward edge has its interior above.
  int dir = 0;
  int s0 = 0, s1 = 0;  ///< event (cluster) indices of l.x and r.x; s0 == s1 means vertical
};

/// A proper crossing and the two edges making it; `first` precedes `second` in (l.x, index) order.
struct SweepCrossing {
  Vec2 p;
  int first = 0, second = 0;
};

/// orient2d(a, b, c), with the exactly collinear cases our scenes are full of (a shared end point,
/// axis-parallel edges on one line) decided without orient2d's exact stage, which cost 1,900
/// instructions a call on RandomPolygons' touching obstacles.  A difference of two doubles is zero
/// exactly when they are equal (gradual underflow), so a product with a zero difference is exactly
/// zero, and two such products make the determinant exactly zero.
inline int sweep_orient(Vec2 a, Vec2 b, Vec2 c) {
  const double dx1 = b.x - a.x, dy1 = b.y - a.y, dx2 = c.x - a.x, dy2 = c.y - a.y;
  if ((dx1 == 0 || dy2 == 0) && (dy1 == 0 || dx2 == 0)) return 0;
  return orient2d(a, b, c);
}

/// segments_cross_properly(a, b, c, d), deciding each orientation only while the answer is open.
inline bool sweep_cross_properly(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = sweep_orient(a, b, c);
  if (o1 == 0) return false;
  if (o1 * sweep_orient(a, b, d) >= 0) return false;
  const int o3 = sweep_orient(c, d, a);
  if (o3 == 0) return false;
  return o3 * sweep_orient(c, d, b) < 0;
}

/// The point where edges ei and fi cross properly, ei preceding fi in (l.x, index) order.  Kept inside
/// both segments' boxes: near-parallel edges can put the computed point a long way off, and an event
/// outside the edges' spans would break the slab invariants.
inline SweepCrossing crossing_of(const std::vector<SweepEdge>& edges, int ei, int fi) {
  const SweepEdge &e = edges[static_cast<std::size_t>(ei)], &f = edges[static_cast<std::size_t>(fi)];
  Vec2 c = line_intersection(e.l, e.r, f.l, f.r);
  const double elo = std::fmin(e.l.y, e.r.y), ehi = std::fmax(e.l.y, e.r.y);
  const double flo = std::fmin(f.l.y, f.r.y), fhi = std::fmax(f.l.y, f.r.y);
  c.x = std::clamp(c.x, std::fmax(e.l.x, f.l.x), std::fmin(e.r.x, f.r.x));
  c.y = std::clamp(c.y, std::fmax(elo, flo), std::fmin(ehi, fhi));
  return {c, ei, fi};
}

/// Proper crossings between edges of different polygons.  Candidate pairs are the edges whose bounding
/// boxes meet (closed), found by a sweep over x with the active edges' y-ranges in a max segment tree:
/// O((m + P) log m) for P pairs of meeting boxes -- P is O(m) for scattered obstacles and for long
/// parallel bars, and at most a constant times the crossings I plus m for edges of bounded aspect.
/// `poll` (may be null) is ticked once per event and per candidate pair.
inline std::vector<SweepCrossing> proper_crossings(const std::vector<SweepEdge>& edges, StopPoll* poll = nullptr) {
  const std::size_t m = edges.size();
  std::vector<SweepCrossing> out;
  if (m < 2) return out;
  std::vector<double> lo_of(m), hi_of(m);  // each edge's y-range
  for (std::size_t i = 0; i < m; ++i) {
    lo_of[i] = std::fmin(edges[i].l.y, edges[i].r.y);
    hi_of[i] = std::fmax(edges[i].l.y, edges[i].r.y);
  }
  const auto ylo = [&](int i) { return lo_of[static_cast<std::size_t>(i)]; };
  const auto yhi = [&](int i) { return hi_of[static_cast<std::size_t>(i)]; };
  // Leaves: the edges sorted by the bottom of their y-range.
  std::vector<int> by_lo(m);
  for (std::size_t i = 0; i < m; ++i) by_lo[i] = static_cast<int>(i);
  std::sort(by_lo.begin(), by_lo.end(), [&](int a, int b) { return ylo(a) < ylo(b) || (ylo(a) == ylo(b) && a < b); });
  std::vector<double> lo_sorted(m);
  std::vector<int> leaf_of(m);
  for (std::size_t j = 0; j < m; ++j) {
    lo_sorted[j] = ylo(by_lo[j]);
    leaf_of[static_cast<std::size_t>(by_lo[j])] = static_cast<int>(j);
  }
  std::size_t size = 1;
  while (size < m) size *= 2;
  // Max of the active leaves' y-range tops (never NaN, and only compared, so std::max serves); an
  // update stops where a node's value does not change, since its ancestors' cannot either.
  std::vector<double> tree(2 * size, -INFINITY);
  const auto set_leaf = [&](int edge, double v) {
    std::size_t t = size + static_cast<std::size_t>(leaf_of[static_cast<std::size_t>(edge)]);
    tree[t] = v;
    for (t /= 2; t >= 1; t /= 2) {
      const double up = std::max(tree[2 * t], tree[2 * t + 1]);
      if (up == tree[t]) break;
      tree[t] = up;
    }
  };
  // Events: starts before ends at equal x (closed x-ranges meet), starts in (l.x, index) order.
  struct Event {
    double x;
    int kind;  // 0 start, 1 end
    int edge;
  };
  std::vector<Event> events;
  events.reserve(2 * m);
  for (std::size_t i = 0; i < m; ++i) {
    events.push_back({edges[i].l.x, 0, static_cast<int>(i)});
    events.push_back({edges[i].r.x, 1, static_cast<int>(i)});
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.edge < b.edge;
  });
  struct Visit {
    std::size_t node, first, count;
  };
  std::vector<int> found;
  std::vector<Visit> stack;
  std::vector<int> rank(m, 0);  // position in the start order, which is (l.x, index) order
  int started = 0;
  for (const Event& ev : events) {
    if (poll != nullptr) poll->tick();
    if (ev.kind == 1) {
      set_leaf(ev.edge, -INFINITY);
      continue;
    }
    rank[static_cast<std::size_t>(ev.edge)] = started++;
    const SweepEdge& f = edges[static_cast<std::size_t>(ev.edge)];
    const double flo = ylo(ev.edge), fhi = yhi(ev.edge);
    // Active leaves among the first `limit` (bottom <= fhi) whose top >= flo.
    const std::size_t limit =
        static_cast<std::size_t>(std::upper_bound(lo_sorted.begin(), lo_sorted.end(), fhi) - lo_sorted.begin());
    found.clear();
    // Nodes as (index, first leaf, leaf count); a node is skipped when it starts at or after `limit`
    // or when no active leaf below it reaches up to flo.
    stack.clear();
    stack.push_back({1, 0, size});
    while (!stack.empty()) {
      const auto [t, first, count] = stack.back();
      stack.pop_back();
      if (first >= limit || tree[t] < flo) continue;
      if (count == 1) {
        if (poll != nullptr) poll->tick();
        // Polygons are simple: no crossings within one ring.
        if (edges[static_cast<std::size_t>(by_lo[first])].poly != f.poly) found.push_back(by_lo[first]);
        continue;
      }
      stack.push_back({2 * t + 1, first + count / 2, count / 2});
      stack.push_back({2 * t, first, count / 2});
    }
    // The earlier edge first, as a pairwise scan in (l.x, index) order would take them.
    std::sort(found.begin(), found.end(),
              [&](int a, int b) { return rank[static_cast<std::size_t>(a)] < rank[static_cast<std::size_t>(b)]; });
    for (int ei : found) {
      const SweepEdge& e = edges[static_cast<std::size_t>(ei)];
      if (!sweep_cross_properly(e.l, e.r, f.l, f.r)) continue;
      out.push_back(crossing_of(edges, ei, ev.edge));
    }
    set_leaf(ev.edge, fhi);
  }
  return out;
}

/// proper_crossings(edges) when `pairs` are the (first, second) edge pairs it returned for the same
/// polygons in another frame related by an exact rotation: which edges cross properly is decided by
/// exact orientations, which such a rotation keeps, and sweep_edges numbers the edges alike in both
/// frames.  Only the points are constructed again, in this frame and in this frame's order, so the
/// result is proper_crossings', bit for bit and in the same order, without its search: the horizontal
/// family reuses the vertical family's pairs.  O(I log I); `poll` (may be null) is ticked per crossing.
inline std::vector<SweepCrossing> crossings_of_pairs(const std::vector<SweepEdge>& edges,
                                                     const std::vector<std::pair<int, int>>& pairs, StopPoll* poll) {
  const auto before = [&](int a, int b) {  // (l.x, index) order
    const double ax = edges[static_cast<std::size_t>(a)].l.x, bx = edges[static_cast<std::size_t>(b)].l.x;
    return ax < bx || (ax == bx && a < b);
  };
  std::vector<std::pair<int, int>> ordered;
  ordered.reserve(pairs.size());
  for (auto [a, b] : pairs) ordered.push_back(before(a, b) ? std::pair{a, b} : std::pair{b, a});
  // proper_crossings' order: by the later edge's start event, then by the earlier edge.
  std::sort(ordered.begin(), ordered.end(), [&](const std::pair<int, int>& p, const std::pair<int, int>& q) {
    if (p.second != q.second) return before(p.second, q.second);
    return before(p.first, q.first);
  });
  std::vector<SweepCrossing> out;
  out.reserve(ordered.size());
  for (auto [a, b] : ordered) {
    if (poll != nullptr) poll->tick();
    out.push_back(crossing_of(edges, a, b));
  }
  return out;
}

/// Edges of the polygons (polys[0] is the boundary), oriented for the sweep.  Rings of either
/// orientation are accepted (the winding sign is taken from the signed area); rings with fewer than
/// three vertices or zero area are ignored because they bound no area.
inline std::vector<SweepEdge> sweep_edges(const std::vector<Polygon>& polys) {
  std::vector<SweepEdge> edges;
  for (std::size_t pi = 0; pi < polys.size(); ++pi) {
    const Polygon& poly = polys[pi];
    if (poly.size() < 3) continue;
    const double area = signed_area(poly);
    if (!(area != 0.0)) continue;
    const int orientation = area > 0 ? 1 : -1;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      if (a == b) continue;
      SweepEdge e;
      e.poly = static_cast<int>(pi);
      if (a.x < b.x || (a.x == b.x && a.y < b.y)) {
        e.l = a, e.r = b, e.dir = orientation;
      } else {
        e.l = b, e.r = a, e.dir = -orientation;
      }
      edges.push_back(e);
    }
  }
  return edges;
}

/// The sweep's status: the edges spanning the current slab, bottom to top, as a treap with implicit
/// keys (the order is the sequence; comparisons only guide searches, so rounding can never corrupt
/// the structure).  Parent links give an edge's position, and every subtree keeps the winding sums of
/// its boundary and obstacle edges, so the winding below a position is O(log n) too.
class SweepStatus {
 public:
  explicit SweepStatus(const std::vector<SweepEdge>& edges) : nodes_(edges.size()) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      // A fixed hash of the index: deterministic, and balanced for any insertion order.
      std::uint64_t z = (static_cast<std::uint64_t>(i) + 1) * 0x9e3779b97f4a7c15ull;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      nodes_[i].prio = z ^ (z >> 31);
      nodes_[i].own_b = edges[i].poly == 0 ? edges[i].dir : 0;
      nodes_[i].own_o = edges[i].poly == 0 ? 0 : edges[i].dir;
    }
  }

  int size() const { return size_of(root_); }
  bool contains(int e) const { return nodes_[static_cast<std::size_t>(e)].in; }

  /// The edge at position pos (0 = bottom).
  int at(int pos) const {
    int t = root_;
    for (;;) {
      const int ls = size_of(node(t).left);
      if (pos < ls) t = node(t).left;
      else if (pos == ls) return t;
      else pos -= ls + 1, t = node(t).right;
    }
  }

  /// Appends the edges at positions from .. to (inclusive, clipped to the status), bottom to top, to
  /// out: O(log n + count), where at() per position costs O(log n) each.
  void collect(int from, int to, std::vector<int>& out) const {
    collect(root_, 0, std::max(from, 0), std::min(to, size() - 1), out);
  }

  /// Position of edge e, which must be in the status.
  int position(int e) const {
    int pos = size_of(node(e).left);
    for (int t = e; node(t).parent >= 0; t = node(t).parent) {
      const int p = node(t).parent;
      if (node(p).right == t) pos += size_of(node(p).left) + 1;
    }
    return pos;
  }

  /// Winding sums (boundary, obstacles) of the edges at positions < pos.
  std::pair<int, int> winding_below(int pos) const {
    int wb = 0, wo = 0;
    int t = root_;
    while (t >= 0 && pos > 0) {
      const int l = node(t).left, ls = size_of(l);
      if (pos <= ls) {
        t = l;
        continue;
      }
      if (l >= 0) wb += node(l).sum_b, wo += node(l).sum_o;
      wb += node(t).own_b, wo += node(t).own_o;
      pos -= ls + 1;
      t = node(t).right;
    }
    return {wb, wo};
  }

  /// Number of leading edges for which below(edge) holds, for a predicate true on a prefix.
  template <class Below>
  int count_below(Below&& below) const {
    int count = 0;
    for (int t = root_; t >= 0;) {
      if (below(t)) count += size_of(node(t).left) + 1, t = node(t).right;
      else t = node(t).left;
    }
    return count;
  }

  /// Replaces the edges strictly between positions a and b (a may be -1, b may be size()) by `seq`.
  void replace(int a, int b, const std::vector<int>& seq) {
    int left, mid, right;
    split(root_, b, mid, right);
    split(mid, a + 1, left, mid);
    release(mid);
    int built = -1;
    for (int e : seq) {
      Node& n = nodes_[static_cast<std::size_t>(e)];
      n.left = n.right = n.parent = -1;
      n.in = true;
      pull(e);
      built = merge(built, e);
    }
    root_ = merge(merge(left, built), right);
    if (root_ >= 0) nodes_[static_cast<std::size_t>(root_)].parent = -1;
  }

 private:
  struct Node {
    int left = -1, right = -1, parent = -1;
    int size = 1, sum_b = 0, sum_o = 0;
    int own_b = 0, own_o = 0;  ///< the edge's own winding change (boundary, obstacles)
    std::uint64_t prio = 0;
    bool in = false;
  };
  const Node& node(int t) const { return nodes_[static_cast<std::size_t>(t)]; }
  /// collect() within subtree t, whose first node is at position offset.
  void collect(int t, int offset, int from, int to, std::vector<int>& out) const {
    while (t >= 0 && offset <= to) {
      const int pos = offset + size_of(node(t).left);
      if (from < pos) collect(node(t).left, offset, from, to, out);
      if (pos > to) return;
      if (pos >= from) out.push_back(t);
      offset = pos + 1;
      t = node(t).right;
    }
  }
  int size_of(int t) const { return t < 0 ? 0 : node(t).size; }
  void pull(int t) {
    Node& n = nodes_[static_cast<std::size_t>(t)];
    n.size = 1;
    n.sum_b = n.own_b;
    n.sum_o = n.own_o;
    for (int c : {n.left, n.right}) {
      if (c < 0) continue;
      Node& cn = nodes_[static_cast<std::size_t>(c)];
      cn.parent = t;
      n.size += cn.size, n.sum_b += cn.sum_b, n.sum_o += cn.sum_o;
    }
  }
  /// Splits t into its first k nodes (l) and the rest (r).
  void split(int t, int k, int& l, int& r) {
    if (t < 0) {
      l = r = -1;
      return;
    }
    Node& n = nodes_[static_cast<std::size_t>(t)];
    n.parent = -1;
    if (size_of(n.left) < k) {
      split(n.right, k - size_of(n.left) - 1, nodes_[static_cast<std::size_t>(t)].right, r);
      l = t;
    } else {
      split(n.left, k, l, nodes_[static_cast<std::size_t>(t)].left);
      r = t;
    }
    pull(t);
    if (l >= 0) nodes_[static_cast<std::size_t>(l)].parent = -1;
    if (r >= 0) nodes_[static_cast<std::size_t>(r)].parent = -1;
  }
  int merge(int a, int b) {
    if (a < 0) return b;
    if (b < 0) return a;
    if (node(a).prio > node(b).prio) {
      nodes_[static_cast<std::size_t>(a)].right = merge(node(a).right, b);
      pull(a);
      return a;
    }
    nodes_[static_cast<std::size_t>(b)].left = merge(a, node(b).left);
    pull(b);
    return b;
  }
  void release(int t) {
    if (t < 0) return;
    Node& n = nodes_[static_cast<std::size_t>(t)];
    const int l = n.left, r = n.right;
    n.left = n.right = n.parent = -1;
    n.in = false;
    release(l);
    release(r);
  }
  std::vector<Node> nodes_;
  int root_ = -1;
};

/// Values filed per event line, in filing order: line k's are items[start[k] .. start[k + 1]).  One
/// array for all lines: a vector per line costs more in allocations than the sweep's own work on
/// scenes of a few thousand edges.
template <class T>
struct PerLine {
  std::vector<int> start{0};
  std::vector<T> items;
  std::span<const T> operator[](int k) const {
    const auto ks = static_cast<std::size_t>(k);
    return {items.data() + start[ks], static_cast<std::size_t>(start[ks + 1] - start[ks])};
  }
};

/// Builds a PerLine over `lines` lines from fill(file), which calls file(line, value) for each item;
/// fill runs twice (count, then place), so it must file the same items both times.
template <class T, class Fill>
PerLine<T> per_line(int lines, Fill&& fill) {
  PerLine<T> p;
  p.start.assign(static_cast<std::size_t>(lines) + 1, 0);
  fill([&](int k, T) { ++p.start[static_cast<std::size_t>(k) + 1]; });
  for (std::size_t k = 1; k < p.start.size(); ++k) p.start[k] += p.start[k - 1];
  p.items.resize(static_cast<std::size_t>(p.start.back()));
  std::vector<int> at(p.start.begin(), p.start.end() - 1);
  fill([&](int k, T v) { p.items[static_cast<std::size_t>(at[static_cast<std::size_t>(k)]++)] = v; });
  return p;
}

/// The event lines of a sweep: the x's of the edges' end points and of the crossings, clustered within
/// eps.  A vertex's own x represents its cluster, so that trapezoid corners on vertices are exact.
struct EventLines {
  std::vector<double> lo;               ///< the first x of each cluster, ascending
  std::vector<double> x;                ///< each cluster's representative x
  PerLine<double> ys;                   ///< the arrangement's points on each line, ascending y
  /// The cluster holding v (precondition: lo.front() <= v).  O(log K).
  int of(double v) const { return static_cast<int>(std::upper_bound(lo.begin(), lo.end(), v) - lo.begin()) - 1; }
};

/// Clusters the event x's and sets each edge's first and last event line (s0, s1).  Shared by the sweep
/// and its slab-by-slab test oracle (tests/unit/cover_sweep_reference.hpp), which must agree on the
/// lines to be compared trapezoid by trapezoid.  O((m + I) log(m + I)); `poll` (may be null) is ticked.
inline EventLines make_event_lines(std::vector<SweepEdge>& edges, const std::vector<Vec2>& crossings, double eps,
                                   StopPoll* poll) {
  struct XVal {
    double x;
    bool vertex;
  };
  std::vector<XVal> xs;
  xs.reserve(2 * edges.size() + crossings.size());
  for (const SweepEdge& e : edges) {
    xs.push_back({e.l.x, true});
    xs.push_back({e.r.x, true});
  }
  for (const Vec2& c : crossings) xs.push_back({c.x, false});
  if (poll != nullptr) poll->now();
  std::sort(xs.begin(), xs.end(), [](const XVal& a, const XVal& b) { return a.x < b.x; });
  if (poll != nullptr) poll->now();
  EventLines lines;
  for (std::size_t i = 0; i < xs.size();) {
    std::size_t j = i + 1;
    while (j < xs.size() && xs[j].x - xs[j - 1].x <= eps) ++j;
    double rep = xs[i].x;
    for (std::size_t t = i; t < j; ++t)
      if (xs[t].vertex) {
        rep = xs[t].x;
        break;
      }
    lines.lo.push_back(xs[i].x);
    lines.x.push_back(rep);
    i = j;
  }
  for (SweepEdge& e : edges) {
    if (poll != nullptr) poll->tick();
    e.s0 = lines.of(e.l.x);
    e.s1 = lines.of(e.r.x);
  }
  // Points of the arrangement on each event line, for the "no vertex between them" merge rule.
  std::vector<int> crossing_line(crossings.size());
  for (std::size_t i = 0; i < crossings.size(); ++i) crossing_line[i] = lines.of(crossings[i].x);
  lines.ys = per_line<double>(static_cast<int>(lines.x.size()), [&](auto&& file) {
    for (const SweepEdge& e : edges) {
      file(e.s0, e.l.y);
      file(e.s1, e.r.y);
    }
    for (std::size_t i = 0; i < crossings.size(); ++i) file(crossing_line[i], crossings[i].y);
  });
  for (std::size_t k = 0; k + 1 < lines.ys.start.size(); ++k) {
    if (poll != nullptr) poll->tick();
    std::sort(lines.ys.items.begin() + lines.ys.start[k], lines.ys.items.begin() + lines.ys.start[k + 1]);
  }
  return lines;
}

/// The y-intervals of each event line covered by polygon edges lying on it (edges with both ends in
/// the line's cluster), sorted and joined.  Such an edge is a real wall even where free space lies on
/// both sides of the line: an obstacle thinner than eps has both of its sides on one line, and without
/// this the neighbouring trapezoids would meet across it through an "artificial" wall (a wall
/// 10^-12 thick in a 10 x 10 box: bench/red_team.cpp's sliver family).  O(m log m).
inline std::vector<std::vector<std::pair<double, double>>> line_walls(const std::vector<SweepEdge>& edges,
                                                                      std::size_t line_count) {
  std::vector<std::vector<std::pair<double, double>>> walls(line_count);
  for (const SweepEdge& e : edges)
    if (e.s0 == e.s1) walls[static_cast<std::size_t>(e.s0)].emplace_back(std::fmin(e.l.y, e.r.y), std::fmax(e.l.y, e.r.y));
  for (auto& w : walls) {
    std::sort(w.begin(), w.end());
    std::vector<std::pair<double, double>> joined;
    for (const auto& iv : w) {
      if (!joined.empty() && iv.first <= joined.back().second) joined.back().second = std::fmax(joined.back().second, iv.second);
      else joined.push_back(iv);
    }
    w = std::move(joined);
  }
  return walls;
}

/// The part of [a, b] off `walls` (sorted, disjoint), as pieces longer than eps, appended to `out`.
/// A wall of zero length (an edge's end point) still splits a piece: free space does not pass through
/// a polygon's vertex on the line.  O(log w + pieces).
inline void append_off_walls(double a, double b, const std::vector<std::pair<double, double>>& walls, double eps,
                             std::vector<std::pair<double, double>>& out) {
  auto it = std::lower_bound(walls.begin(), walls.end(), a,
                             [](const std::pair<double, double>& w, double v) { return w.second < v; });
  for (; it != walls.end() && it->first < b; ++it) {
    if (it->first - a > eps) out.emplace_back(a, it->first);
    a = std::fmax(a, it->second);
  }
  if (b - a > eps) out.emplace_back(a, b);
}

/// True when a wall of the line overlaps (lo, hi) by more than eps: a trapezoid must not continue
/// across it.  O(log w).
inline bool wall_across(const std::vector<std::pair<double, double>>& walls, double lo, double hi, double eps) {
  auto it = std::lower_bound(walls.begin(), walls.end(), lo + eps,
                             [](const std::pair<double, double>& w, double v) { return w.second < v; });
  return it != walls.end() && it->first < hi - eps;
}

/// The vertical trapezoidal decomposition of (interior of polys[0]) minus (union of polys[1..]).
/// eps: absolute tolerance (about 1e-12 of the scene diameter) for merging event x's, for deciding that
/// a wall collapsed to a point and for matching walls of adjacent slabs.
///
/// Complexity: O((m + P) log m) for the crossings (see proper_crossings), O((m + I) log m) for the
/// events, then at each event line O((t + 1) log m) for its t touched edges and gaps (see the file
/// comment): each vertex, crossing and vertical edge touches O(1) gaps plus the edges within 1e3 eps of
/// it, so O((m + I) log m) in all for I crossings.
/// `poll` (may be null) is ticked per crossing candidate and per event line: it throws Stopped.
/// `rotated_from` (may be null): the result of this sweep on the same polygons in a frame related to
/// this one by an exact rotation (the cover's other family), whose crossing pairs are reused (see
/// crossings_of_pairs); the result is the same as without it.
inline SweepResult sweep_trapezoids(const std::vector<Polygon>& polys, double eps, StopPoll* poll = nullptr,
                                    const SweepResult* rotated_from = nullptr) {
  SweepResult result;
  std::vector<SweepEdge> edges = sweep_edges(polys);
  if (edges.empty()) return result;
  const std::vector<SweepCrossing> crossings = rotated_from != nullptr
                                                   ? crossings_of_pairs(edges, rotated_from->crossing_edges, poll)
                                                   : proper_crossings(edges, poll);
  result.crossings.reserve(crossings.size());
  result.crossing_edges.reserve(crossings.size());
  for (const SweepCrossing& c : crossings) {
    result.crossings.push_back(c.p);
    result.crossing_edges.emplace_back(c.first, c.second);
  }

  // ---- events: cluster the x's of vertices and crossings ------------------------------------------
  const EventLines lines = make_event_lines(edges, result.crossings, eps, poll);
  const std::vector<double>& X = lines.x;
  const PerLine<double>& event_ys = lines.ys;
  const int K = static_cast<int>(X.size());
  const std::vector<std::vector<std::pair<double, double>>> walls = line_walls(edges, X.size());

  // Per event line: edges starting, edges ending or crossing there (they must leave the status or be
  // re-sorted), and vertical edges on it.
  const PerLine<int> starts = per_line<int>(K, [&](auto&& file) {
    for (std::size_t i = 0; i < edges.size(); ++i)
      if (edges[i].s0 < edges[i].s1) file(edges[i].s0, static_cast<int>(i));
  });
  const PerLine<int> keys = per_line<int>(K, [&](auto&& file) {
    for (std::size_t i = 0; i < edges.size(); ++i)
      if (edges[i].s0 < edges[i].s1) file(edges[i].s1, static_cast<int>(i));
    for (const SweepCrossing& c : crossings) {
      const int k = lines.of(c.p.x);
      file(k, c.first);
      file(k, c.second);
    }
  });
  const PerLine<int> verticals = per_line<int>(K, [&](auto&& file) {
    for (std::size_t i = 0; i < edges.size(); ++i)
      if (edges[i].s0 == edges[i].s1) file(edges[i].s0, static_cast<int>(i));
  });

  // y of edge e on event line k; an end point's own y when k is its event, so that vertices are exact.
  const auto y_at_event = [&](const SweepEdge& e, int k) {
    if (k == e.s0) return e.l.y;
    if (k == e.s1) return e.r.y;
    const double x = X[static_cast<std::size_t>(k)];
    return e.l.y + (x - e.l.x) * (e.r.y - e.l.y) / (e.r.x - e.l.x);
  };
  const auto y_at_x = [&](const SweepEdge& e, double x) { return e.l.y + (x - e.l.x) * (e.r.y - e.l.y) / (e.r.x - e.l.x); };

  struct Interval {
    double yb0, yt0, yb1, yt1;  ///< bottom/top at the slab's left (0) and right (1) event lines
    int trap;
  };
  // A free interval of the slab left of an event line (old) or right of it (new), with its edges.
  struct Gap {
    Interval iv;
    int bottom, top;
  };
  SweepStatus status(edges);
  std::vector<int> trap_above(edges.size(), -1);   ///< trapezoid open in the gap above each edge
  result.slabs = static_cast<std::size_t>(std::max(K - 1, 0));
  // Edges within this distance of a touched point on the line are touched too: generous, because a
  // steep edge evaluated at the cluster's representative x can sit a little off the vertex it passes
  // through; touching more than needed only costs time (an untouched gap would merge anyway).
  const double near = 1e3 * eps;

  struct Range {
    int a, b;          ///< bracketing positions in the status: the edges strictly between are redone
    double ylo, yhi;   ///< y-extent of what touched it
    std::vector<int> next;  ///< the edges strictly between a and b after the line, bottom to top
  };
  // The touched ranges of the current line are ranges[0 .. nr): the elements are reused from line to
  // line, so that their `next` lists keep their storage.
  std::vector<Range> ranges;
  std::size_t nr = 0;
  const auto push_range = [&](int a, int b, double ylo, double yhi) {
    if (nr == ranges.size()) ranges.emplace_back();
    Range& r = ranges[nr++];
    r.a = a, r.b = b, r.ylo = ylo, r.yhi = yhi;
    r.next.clear();
  };
  // Joins ranges[0 .. nr) (sorted by a) that share a gap or a bracket, in place; `join` folds a
  // range into the one kept before it.
  const auto compact = [&](auto&& join) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < nr; ++i) {
      if (w > 0 && ranges[i].a <= ranges[w - 1].b) {
        join(ranges[w - 1], ranges[i]);
      } else {
        if (i != w) std::swap(ranges[w], ranges[i]);
        ++w;
      }
    }
    nr = w;
  };
  std::vector<Gap> old_gaps, new_gaps;
  std::vector<int> seq, span;
  std::vector<char> continued;

  // The artificial pieces of [lo, hi] on line k: where `other` (the gaps on the line's far side) is free,
  // off the polygon edges lying on the line.
  const auto overlaps = [&](int k, double lo, double hi, const std::vector<Gap>& other, bool use_left_end) {
    std::vector<std::pair<double, double>> out;
    const auto first = std::lower_bound(other.begin(), other.end(), lo, [&](const Gap& g, double v) {
      return (use_left_end ? g.iv.yt0 : g.iv.yt1) < v;
    });
    for (auto it = first; it != other.end(); ++it) {
      const double olo = use_left_end ? it->iv.yb0 : it->iv.yb1, ohi = use_left_end ? it->iv.yt0 : it->iv.yt1;
      if (olo >= hi) break;
      const double a = std::fmax(lo, olo), b = std::fmin(hi, ohi);
      // Overlaps shorter than eps are touching points, not shared wall.  Abutting overlaps (two
      // neighbours separated by an obstacle vertex touching the wall) stay separate segments: joined,
      // their middle could be that vertex, which is not a point of free space on the far side.
      if (b - a <= eps) continue;
      append_off_walls(a, b, walls[static_cast<std::size_t>(k)], eps, out);
    }
    return out;
  };

  for (int k = 0; k < K; ++k) {
    if (poll != nullptr) poll->tick();
    const auto ks = static_cast<std::size_t>(k);
    const double xl = X[ks];
    const bool has_next = k + 1 < K;
    const double xr = has_next ? X[ks + 1] : xl, xm = 0.5 * (xl + xr);
    const int n = status.size();
    const auto y_here = [&](int e) { return y_at_event(edges[static_cast<std::size_t>(e)], k); };

    // ---- the touched ranges of the status -------------------------------------------------------
    nr = 0;
    const auto add_y_range = [&](double lo, double hi) {
      const int a = status.count_below([&](int e) { return y_here(e) < lo - near; }) - 1;
      const int b = status.count_below([&](int e) { return y_here(e) <= hi + near; });
      push_range(a, b, lo, hi);
    };
    // A vertex is filed once per edge at it: an exact repeat would add the same range again.
    const std::span<const double> here = event_ys[k];
    for (std::size_t j = 0; j < here.size(); ++j)
      if (j == 0 || here[j] != here[j - 1]) add_y_range(here[j], here[j]);
    for (const int v : verticals[k]) {
      const SweepEdge& e = edges[static_cast<std::size_t>(v)];
      add_y_range(std::fmin(e.l.y, e.r.y), std::fmax(e.l.y, e.r.y));
    }
    for (const int e : keys[k])
      if (status.contains(e)) {
        const int p = status.position(e);
        push_range(p - 1, p + 1, y_here(e), y_here(e));
      }
    // Merge ranges sharing a gap or a bracket, widen each until its brackets are clear of what touched
    // it, and repeat until stable.
    for (bool changed = true; changed;) {
      changed = false;
      std::sort(ranges.begin(), ranges.begin() + static_cast<std::ptrdiff_t>(nr),
                [](const Range& p, const Range& q) { return p.a < q.a; });
      compact([](Range& m, const Range& r) {
        m.b = std::max(m.b, r.b), m.ylo = std::fmin(m.ylo, r.ylo), m.yhi = std::fmax(m.yhi, r.yhi);
      });
      for (std::size_t ri = 0; ri < nr; ++ri) {
        Range& r = ranges[ri];
        span.clear();
        status.collect(r.a + 1, r.b - 1, span);
        for (const int e : span) {
          const double y = y_here(e);
          r.ylo = std::fmin(r.ylo, y), r.yhi = std::fmax(r.yhi, y);
        }
        while (r.a >= 0 && y_here(status.at(r.a)) >= r.ylo - near) --r.a, changed = true;
        while (r.b < n && y_here(status.at(r.b)) <= r.yhi + near) ++r.b, changed = true;
      }
    }
    // The edges after the line: those continuing, and those starting here in the range of their start.
    // Sorted by y at the next slab's middle (ties by index); a range whose new order would not fit
    // between its brackets is widened (only rounding trouble can cause it).
    const auto mid_key = [&](int e) { return std::pair<double, int>{y_at_x(edges[static_cast<std::size_t>(e)], xm), e}; };
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t ri = 0; ri < nr; ++ri) {
        Range& r = ranges[ri];
        r.next.clear();
        span.clear();
        status.collect(r.a + 1, r.b - 1, span);
        for (const int e : span)
          if (edges[static_cast<std::size_t>(e)].s1 > k) r.next.push_back(e);
      }
      for (const int e : starts[k]) {
        const double y = edges[static_cast<std::size_t>(e)].l.y;
        const int a = status.count_below([&](int f) { return y_here(f) < y - near; }) - 1;
        // The range containing the event y's own range (a, ...): the last one starting at or below a.
        auto it = std::upper_bound(ranges.begin(), ranges.begin() + static_cast<std::ptrdiff_t>(nr), a,
                                   [](int v, const Range& r) { return v < r.a; });
        (--it)->next.push_back(e);
      }
      if (!has_next) break;
      for (std::size_t ri = 0; ri < nr; ++ri) {
        Range& r = ranges[ri];
        std::sort(r.next.begin(), r.next.end(), [&](int p, int q) { return mid_key(p) < mid_key(q); });
        if (r.next.empty()) continue;
        if (r.a >= 0 && !(mid_key(status.at(r.a)) < mid_key(r.next.front()))) --r.a, changed = true;
        if (r.b < n && !(mid_key(r.next.back()) < mid_key(status.at(r.b)))) ++r.b, changed = true;
      }
      if (changed) compact([](Range& m, const Range& r) { m.b = std::max(m.b, r.b); });  // re-merge the widened ranges
    }

    // ---- each range: close, continue and open trapezoids (bottom to top, as a full slab walk would) --
    for (std::size_t ri = 0; ri < nr; ++ri) {
      const Range& r = ranges[ri];
      const auto [wb_below, wo_below] = status.winding_below(r.a + 1);
      // Old gaps: the slab left of the line (k - 1), positions a .. b.
      old_gaps.clear();
      if (k > 0 && n > 0) {
        // Walk up from the lowest edge of the range (the bracket, or the bottom edge of the status),
        // with the winding just above it.
        span.clear();
        status.collect(r.a, r.b, span);  // from position max(a, 0)
        int lower = span.front();
        int wb = wb_below, wo = wo_below;
        if (r.a < 0) {
          const SweepEdge& e0 = edges[static_cast<std::size_t>(lower)];
          (e0.poly == 0 ? wb : wo) += e0.dir;
        }
        for (std::size_t j = 1; j < span.size(); ++j) {
          const int upper = span[j];
          const SweepEdge &eb = edges[static_cast<std::size_t>(lower)], &et = edges[static_cast<std::size_t>(upper)];
          if (wb > 0 && wo == 0) {
            Interval iv{y_at_event(eb, k - 1), y_at_event(et, k - 1), y_at_event(eb, k), y_at_event(et, k), -1};
            const double h0 = iv.yt0 - iv.yb0, h1 = iv.yt1 - iv.yb1;
            if (!(h0 <= eps && h1 <= eps) && trap_above[static_cast<std::size_t>(lower)] >= 0) {
              if (h0 <= eps) iv.yb0 = iv.yt0 = 0.5 * (iv.yb0 + iv.yt0);
              if (h1 <= eps) iv.yb1 = iv.yt1 = 0.5 * (iv.yb1 + iv.yt1);
              iv.trap = trap_above[static_cast<std::size_t>(lower)];
              old_gaps.push_back({iv, lower, upper});
            }
          }
          (et.poly == 0 ? wb : wo) += et.dir;
          lower = upper;
        }
      }
      // New gaps: the slab right of the line (k), the same brackets around r.next.
      new_gaps.clear();
      seq.clear();
      if (has_next) {
        if (r.a >= 0) seq.push_back(status.at(r.a));
        seq.insert(seq.end(), r.next.begin(), r.next.end());
        if (r.b < n) seq.push_back(status.at(r.b));
      }
      continued.assign(old_gaps.size(), 0);
      {
        int wb = wb_below, wo = wo_below;
        std::size_t pp = 0;  // two-pointer into old_gaps (both lists are sorted by y and disjoint)
        // The winding just above seq[0]: below the range plus, without a bracket, seq[0] itself.
        if (r.a < 0 && !seq.empty()) {
          const SweepEdge& e0 = edges[static_cast<std::size_t>(seq[0])];
          (e0.poly == 0 ? wb : wo) += e0.dir;
        }
        for (std::size_t j = 0; j + 1 < seq.size(); ++j) {
          const int lower = seq[j], upper = seq[j + 1];
          const SweepEdge &eb = edges[static_cast<std::size_t>(lower)], &et = edges[static_cast<std::size_t>(upper)];
          const bool is_free = wb > 0 && wo == 0;
          (et.poly == 0 ? wb : wo) += et.dir;
          trap_above[static_cast<std::size_t>(lower)] = -1;
          if (!is_free) continue;
          Interval iv{y_at_event(eb, k), y_at_event(et, k), y_at_event(eb, k + 1), y_at_event(et, k + 1), -1};
          const double h0 = iv.yt0 - iv.yb0, h1 = iv.yt1 - iv.yb1;
          // Zero-height intervals come from coincident edges (obstacles touching along an edge, an
          // obstacle edge on the boundary): they bound no area.
          if (h0 <= eps && h1 <= eps) continue;
          if (h0 <= eps) iv.yb0 = iv.yt0 = 0.5 * (iv.yb0 + iv.yt0);
          if (h1 <= eps) iv.yb1 = iv.yt1 = 0.5 * (iv.yb1 + iv.yt1);

          // Merge with the previous slab's trapezoid across a purely artificial wall.
          if (k > 0 && iv.yt0 > iv.yb0) {
            while (pp < old_gaps.size() && old_gaps[pp].iv.yb1 < iv.yb0 - eps) ++pp;
            if (pp < old_gaps.size()) {
              const Interval& pv = old_gaps[pp].iv;
              SweepTrapezoid& t = result.trapezoids[static_cast<std::size_t>(pv.trap)];
              const auto collinear = [&](double y0, double ymid, double y2) {
                const double s = (xl - t.x0) / (xr - t.x0);
                return std::fabs(y0 + s * (y2 - y0) - ymid) <= eps;
              };
              const std::span<const double> ev = event_ys[k];
              const auto first_above = std::upper_bound(ev.begin(), ev.end(), iv.yb0 + eps);
              const bool vertex_between = first_above != ev.end() && *first_above < iv.yt0 - eps;
              if (std::fabs(pv.yb1 - iv.yb0) <= eps && std::fabs(pv.yt1 - iv.yt0) <= eps &&
                  collinear(t.yb0, iv.yb0, iv.yb1) && collinear(t.yt0, iv.yt0, iv.yt1) && !vertex_between &&
                  !wall_across(walls[ks], iv.yb0, iv.yt0, eps)) {
                iv.trap = pv.trap;
                continued[pp] = 1;
              }
            }
          }
          if (iv.trap < 0) {
            SweepTrapezoid t;
            t.x0 = xl, t.x1 = xr, t.k0 = k, t.k1 = k + 1;
            t.yb0 = iv.yb0, t.yt0 = iv.yt0, t.yb1 = iv.yb1, t.yt1 = iv.yt1;
            iv.trap = static_cast<int>(result.trapezoids.size());
            result.trapezoids.push_back(std::move(t));
          }
          trap_above[static_cast<std::size_t>(lower)] = iv.trap;
          new_gaps.push_back({iv, lower, upper});
        }
      }
      // Close the old trapezoids that do not continue: their right wall is this line.
      for (std::size_t i = 0; i < old_gaps.size(); ++i) {
        const Interval& pv = old_gaps[i].iv;
        SweepTrapezoid& t = result.trapezoids[static_cast<std::size_t>(pv.trap)];
        if (continued[i]) continue;
        t.x1 = xl, t.yb1 = pv.yb1, t.yt1 = pv.yt1, t.k1 = k;
        if (has_next && t.yt1 > t.yb1) t.right_artificial = overlaps(k, t.yb1, t.yt1, new_gaps, true);
      }
      // Walls of the trapezoids opened here.
      for (const Gap& g : new_gaps) {
        SweepTrapezoid& t = result.trapezoids[static_cast<std::size_t>(g.iv.trap)];
        if (t.k0 != k) continue;
        if (k > 0 && t.yt0 > t.yb0) t.left_artificial = overlaps(k, t.yb0, t.yt0, old_gaps, false);
      }
    }
    // ---- the status after the line: splice the ranges, top first so positions below stay valid ----
    for (std::size_t ri = nr; ri-- > 0;) status.replace(ranges[ri].a, ranges[ri].b, has_next ? ranges[ri].next : std::vector<int>{});
  }
  return result;
}

}  // namespace tightfit::detail
