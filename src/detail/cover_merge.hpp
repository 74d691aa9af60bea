// Greedy convex merging of one family of the free-space cover (paper section 4.1).
//
// Private to src/cover.cpp.  The trapezoidal map shoots a wall from every vertex, so a ramp or a bend
// is cut into slivers far thinner than the passage.  Two regions of one family whose union is convex
// are replaced by that union, thinnest first, until no merge applies.
//
// Which pairs can merge.  Two regions of one family have disjoint interiors, so they share at most one
// boundary segment.  A merge is tried only when that segment is a whole edge of both (same two end
// points) and the edge is one artificial piece end to end.  Sharing only part of an edge never gives a
// convex union here: at an end point of the shared part where one edge goes on, the union turns from
// the other region's adjacent edge into the continuing edge, and that adjacent edge is not collinear
// with the wall (a convex region has no two collinear consecutive edges, and every region of a family
// has all its walls in one direction, between edges of other directions) -- a reflex corner.  So the
// whole-edge rule loses no convex union.
//
// The union is the boundary walk of both polygons without the shared edge; at the two end points of
// that edge a vertex within eps of the line through its neighbours is dropped (the edges on both sides
// are then one edge, their artificial pieces concatenated in order).  The result must be convex in
// floating point exactly as check_invariants tests it, or the merge is refused.  Every other edge keeps
// its artificial pieces unchanged: they face regions other than the two merged ones, so "artificial
// exactly where free space is on both sides" still holds point by point.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <queue>
#include <utility>
#include <vector>

#include "detail/stop_poll.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"

namespace tightfit::detail {

/// A region of the merge: its vertices (convex, counter-clockwise) and per edge the artificial pieces.
struct MergePolygon {
  Polygon vertices;
  std::vector<std::vector<std::pair<Vec2, Vec2>>> artificial;
};

/// Edge i is a single artificial piece from end to end (either orientation).
inline bool edge_wholly_artificial(const MergePolygon& r, std::size_t i) {
  if (r.artificial[i].size() != 1) return false;
  const Vec2 a = r.vertices[i], b = r.vertices[(i + 1) % r.vertices.size()];
  const auto& [p, q] = r.artificial[i].front();
  return (p == a && q == b) || (p == b && q == a);
}

/// The union of a and b across a's edge ea == b's edge eb reversed, if it is convex; else false.
/// max_vertices bounds the result (0: no bound).  Without `with_artificial` only out.vertices is built
/// (out.artificial is left empty): the answer and the vertices do not depend on the artificial pieces,
/// and a candidate pair needs only the union's width, so copying every edge's pieces is saved.
inline bool convex_union(const MergePolygon& a, std::size_t ea, const MergePolygon& b, std::size_t eb, double eps,
                         std::size_t max_vertices, MergePolygon& out, bool with_artificial = true) {
  const std::size_t n = a.vertices.size(), m = b.vertices.size();
  if (!(a.vertices[ea] == b.vertices[(eb + 1) % m] && a.vertices[(ea + 1) % n] == b.vertices[eb])) return false;
  // The union has n + m - 2 vertices, less at most one per junction: reject early when too many.
  if (max_vertices > 0 && n + m - 4 > max_vertices) return false;
  out.vertices.clear();
  out.artificial.clear();
  // a's vertices from the end of the shared edge round to its start, then b's likewise: vertex k starts
  // the edge whose artificial pieces are artificial[k].
  out.vertices.reserve(n + m - 2);
  if (with_artificial) out.artificial.reserve(n + m - 2);
  for (std::size_t k = 1; k < n; ++k) {
    out.vertices.push_back(a.vertices[(ea + k) % n]);
    if (with_artificial) out.artificial.push_back(a.artificial[(ea + k) % n]);
  }
  const std::size_t junction_low = n - 1;  // index of a's edge start == b's edge end
  for (std::size_t k = 1; k < m; ++k) {
    out.vertices.push_back(b.vertices[(eb + k) % m]);
    if (with_artificial) out.artificial.push_back(b.artificial[(eb + k) % m]);
  }
  // Junction vertices: 0 (the shared edge's end in a) and junction_low.  Drop either when collinear
  // within eps with its neighbours; the later index first so that the earlier stays valid.
  for (std::size_t j : {junction_low, std::size_t{0}}) {
    const std::size_t s = out.vertices.size();
    if (s <= 3) break;
    const Vec2 prev = out.vertices[(j + s - 1) % s], v = out.vertices[j], next = out.vertices[(j + 1) % s];
    const Vec2 d = next - prev;
    const double len = norm(d);
    if (!(len > 0) || std::fabs(cross(d, v - prev)) > eps * len) continue;
    // The edge prev -> v absorbs v -> next: pieces in order along the merged edge.
    if (dot(next - v, d) <= 0 || dot(v - prev, d) <= 0) return false;  // a spike, not a straight run
    if (with_artificial) {
      auto& into = out.artificial[(j + s - 1) % s];
      into.insert(into.end(), out.artificial[j].begin(), out.artificial[j].end());
      out.artificial.erase(out.artificial.begin() + static_cast<std::ptrdiff_t>(j));
    }
    out.vertices.erase(out.vertices.begin() + static_cast<std::ptrdiff_t>(j));
  }
  // The same test as check_invariants, plus strictness where two regions met.
  const std::size_t s = out.vertices.size();
  if (s < 3 || (max_vertices > 0 && s > max_vertices)) return false;
  for (std::size_t i = 0; i < s; ++i) {
    const Vec2 p = out.vertices[i], q = out.vertices[(i + 1) % s], r = out.vertices[(i + 2) % s];
    if (p == q || cross(q - p, r - q) < 0) return false;
  }
  return signed_area(out.vertices) > 0;
}

/// Merges the regions of one family greedily (see the file comment) and returns the result; no merged
/// region gets more than max_vertices vertices (0: no bound).  Pairs are
/// taken by increasing width of the thinner region, then by decreasing width of the union, then by
/// index (deterministic).  Surviving regions keep the order of their first original region.
/// `poll` (may be null) is ticked once per candidate pair: it throws Stopped to stop.
inline std::vector<MergePolygon> merge_convex(std::vector<MergePolygon> regions, double eps,
                                              std::size_t max_vertices, StopPoll* poll = nullptr) {
  struct Node {
    MergePolygon poly;
    double width = 0;
    std::size_t first = 0;  ///< smallest original index it contains: output order
    bool alive = true;
  };
  std::vector<Node> nodes;
  nodes.reserve(2 * regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const double w = convex_min_width(regions[i].vertices);
    nodes.push_back({std::move(regions[i]), w, i, true});
  }

  // Wholly artificial edges by their end points (unordered), to find the region across each.
  using Key = std::array<double, 4>;
  const auto key_of = [](Vec2 a, Vec2 b) {
    if (b.x < a.x || (b.x == a.x && b.y < a.y)) std::swap(a, b);
    return Key{a.x, a.y, b.x, b.y};
  };
  std::map<Key, std::vector<std::pair<std::size_t, std::size_t>>> by_edge;  // -> (node, edge)

  struct Candidate {
    double thinner, merged;
    std::size_t a, ea, b, eb;
  };
  const auto later = [](const Candidate& x, const Candidate& y) {  // priority_queue: top is smallest
    if (x.thinner != y.thinner) return x.thinner > y.thinner;
    if (x.merged != y.merged) return x.merged < y.merged;
    if (x.a != y.a) return x.a > y.a;
    return x.b > y.b;
  };
  std::priority_queue<Candidate, std::vector<Candidate>, decltype(later)> queue(later);
  MergePolygon scratch;

  const auto file_edges = [&](std::size_t r) {
    const MergePolygon& p = nodes[r].poly;
    for (std::size_t i = 0; i < p.vertices.size(); ++i) {
      if (!edge_wholly_artificial(p, i)) continue;
      auto& list = by_edge[key_of(p.vertices[i], p.vertices[(i + 1) % p.vertices.size()])];
      for (const auto& [o, oe] : list) {
        if (!nodes[o].alive || o == r) continue;
        if (!convex_union(nodes[o].poly, oe, p, i, eps, max_vertices, scratch, /*with_artificial=*/false)) continue;
        const std::size_t lo = std::min(o, r), hi = std::max(o, r);
        queue.push({std::fmin(nodes[o].width, nodes[r].width), convex_min_width(scratch.vertices), lo,
                    lo == o ? oe : i, hi, hi == o ? oe : i});
      }
      list.emplace_back(r, i);
    }
  };
  for (std::size_t r = 0; r < nodes.size(); ++r) {
    if (poll != nullptr) poll->tick();
    file_edges(r);
  }

  while (!queue.empty()) {
    if (poll != nullptr) poll->tick();
    const Candidate c = queue.top();
    queue.pop();
    if (!nodes[c.a].alive || !nodes[c.b].alive) continue;
    MergePolygon u;
    if (!convex_union(nodes[c.a].poly, c.ea, nodes[c.b].poly, c.eb, eps, max_vertices, u)) continue;
    nodes[c.a].alive = nodes[c.b].alive = false;
    const double w = convex_min_width(u.vertices);
    const std::size_t first = std::min(nodes[c.a].first, nodes[c.b].first);
    nodes.push_back({std::move(u), w, first, true});
    file_edges(nodes.size() - 1);
  }

  std::vector<Node*> alive;
  for (Node& n : nodes)
    if (n.alive) alive.push_back(&n);
  std::sort(alive.begin(), alive.end(), [](const Node* x, const Node* y) { return x->first < y->first; });
  std::vector<MergePolygon> out;
  out.reserve(alive.size());
  for (Node* n : alive) out.push_back(std::move(n->poly));
  return out;
}

}  // namespace tightfit::detail
