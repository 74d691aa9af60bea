// Ear clipping and Hertel-Mehlhorn merging (convex_decomposition.hpp).
#include "detail/convex_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <unordered_map>

namespace tightfit::detail {

namespace {

/// The non-convex vertices still in the polygon, filed in a uniform grid of about one per cell, so
/// that an ear test looks only at those near its triangle.  Vertices only ever leave the set (in ear
/// clipping a vertex's interior angle only shrinks), so removal is a flag.
class ReflexGrid {
 public:
  ReflexGrid(const Polygon& poly, const std::vector<int>& members, std::vector<char>& in_set)
      : poly_(poly), in_set_(in_set) {
    Box box;
    for (int i : members) box.add(poly[static_cast<std::size_t>(i)]);
    if (box.empty()) box.add({0.0, 0.0});
    lo_ = box.lo;
    const double w = box.hi.x - box.lo.x, h = box.hi.y - box.lo.y;
    const double side = std::ceil(std::sqrt(static_cast<double>(std::max<std::size_t>(members.size(), 1))));
    nx_ = ny_ = static_cast<int>(std::min(side, 2048.0));
    sx_ = w > 0.0 ? nx_ / w : 0.0;
    sy_ = h > 0.0 ? ny_ / h : 0.0;
    cells_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
    for (int i : members) cells_[cell(poly[static_cast<std::size_t>(i)])].push_back(i);
  }
  /// Calls f(i) for every member in the cells the box [lo, hi] meets, until f returns false; returns
  /// the number of members looked at (the work done).
  template <class F>
  std::size_t for_each_in(Vec2 lo, Vec2 hi, F&& f) const {
    const int x0 = ix(lo.x), x1 = ix(hi.x), y0 = iy(lo.y), y1 = iy(hi.y);
    std::size_t work = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int i : cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x)]) {
          ++work;
          if (in_set_[static_cast<std::size_t>(i)] && !f(i)) return work;
        }
    return work + 1;
  }

 private:
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor((x - lo_.x) * sx_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor((y - lo_.y) * sy_)), 0, ny_ - 1); }
  std::size_t cell(Vec2 p) const {
    return static_cast<std::size_t>(iy(p.y)) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix(p.x));
  }
  const Polygon& poly_;
  const std::vector<char>& in_set_;
  Vec2 lo_;
  int nx_ = 1, ny_ = 1;
  double sx_ = 0.0, sy_ = 0.0;
  std::vector<std::vector<int>> cells_;
};

bool in_closed_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  return orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0;
}

}  // namespace

bool ear_clip(const Polygon& poly, StopPoll& poll, std::vector<std::array<int, 3>>& triangles, std::vector<int>& rest) {
  const int n = static_cast<int>(poly.size());
  triangles.clear();
  rest.clear();
  const auto at = [&poly](int i) { return poly[static_cast<std::size_t>(i)]; };
  std::vector<int> prev(static_cast<std::size_t>(n)), next(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    prev[static_cast<std::size_t>(i)] = (i + n - 1) % n;
    next[static_cast<std::size_t>(i)] = (i + 1) % n;
  }
  const auto turn = [&](int i) {
    return orient2d(at(prev[static_cast<std::size_t>(i)]), at(i), at(next[static_cast<std::size_t>(i)]));
  };
  std::vector<char> non_convex(static_cast<std::size_t>(n), 0);
  std::vector<int> members;
  for (int i = 0; i < n; ++i)
    if (turn(i) <= 0) {
      non_convex[static_cast<std::size_t>(i)] = 1;
      members.push_back(i);
    }
  const ReflexGrid grid(poly, members, non_convex);

  // An ear: a strictly convex vertex whose triangle holds no other non-convex vertex (closed test), or
  // a collinear vertex (dropping it loses no area).
  const auto is_ear = [&](int b) {
    const int a = prev[static_cast<std::size_t>(b)], c = next[static_cast<std::size_t>(b)];
    const int t = orient2d(at(a), at(b), at(c));
    if (t == 0) return true;
    if (t < 0) return false;
    const Vec2 pa = at(a), pb = at(b), pc = at(c);
    const Vec2 lo{std::min({pa.x, pb.x, pc.x}), std::min({pa.y, pb.y, pc.y})};
    const Vec2 hi{std::max({pa.x, pb.x, pc.x}), std::max({pa.y, pb.y, pc.y})};
    bool ear = true;
    poll.tick(grid.for_each_in(lo, hi, [&](int p) {
      if (p == a || p == b || p == c) return true;
      if (in_closed_triangle(pa, pb, pc, at(p))) ear = false;
      return ear;
    }));
    return ear;
  };
  // The same test against every vertex left: the fallback should the grid's answer ever leave no ear.
  const auto is_ear_slow = [&](int b, int first) {
    const int a = prev[static_cast<std::size_t>(b)], c = next[static_cast<std::size_t>(b)];
    const int t = orient2d(at(a), at(b), at(c));
    if (t == 0) return true;
    if (t < 0) return false;
    int p = first;
    do {
      poll.tick();
      if (p != a && p != b && p != c && in_closed_triangle(at(a), at(b), at(c), at(p))) return false;
      p = next[static_cast<std::size_t>(p)];
    } while (p != first);
    return true;
  };

  std::set<int> ears;
  for (int i = 0; i < n; ++i)
    if (is_ear(i)) ears.insert(i);
  int m = n, first = 0;
  while (m > 3) {
    if (ears.empty()) {
      for (int p = first, k = 0; k < m; ++k, p = next[static_cast<std::size_t>(p)])
        if (is_ear_slow(p, first)) ears.insert(p);
      if (ears.empty()) {
        for (int p = first, k = 0; k < m; ++k, p = next[static_cast<std::size_t>(p)]) rest.push_back(p);
        std::sort(rest.begin(), rest.end());
        return false;
      }
    }
    const int b = *ears.begin();
    ears.erase(ears.begin());
    const int a = prev[static_cast<std::size_t>(b)], c = next[static_cast<std::size_t>(b)];
    if (orient2d(at(a), at(b), at(c)) > 0) triangles.push_back({a, b, c});
    next[static_cast<std::size_t>(a)] = c;
    prev[static_cast<std::size_t>(c)] = a;
    non_convex[static_cast<std::size_t>(b)] = 0;
    if (b == first) first = c;
    --m;
    for (const int v : {a, c}) {
      if (non_convex[static_cast<std::size_t>(v)] && turn(v) > 0) non_convex[static_cast<std::size_t>(v)] = 0;
      if (is_ear(v)) ears.insert(v);
      else ears.erase(v);
    }
    poll.tick();
  }
  const int a = first, b = next[static_cast<std::size_t>(a)], c = next[static_cast<std::size_t>(b)];
  triangles.push_back({a, b, c});
  return true;
}

std::vector<std::vector<int>> merge_convex(const Polygon& poly, const std::vector<std::array<int, 3>>& triangles,
                                           StopPoll& poll) {
  const auto at = [&poly](int i) { return poly[static_cast<std::size_t>(i)]; };
  const std::size_t h_count = 3 * triangles.size();
  std::vector<int> origin(h_count), next(h_count), prev(h_count), twin(h_count, -1), face(triangles.size());
  std::vector<char> alive(h_count, 1);
  std::unordered_map<std::uint64_t, int> by_edge;
  by_edge.reserve(h_count);
  const auto key = [](int u, int v) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
  };
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    face[t] = static_cast<int>(t);
    for (int k = 0; k < 3; ++k) {
      const int h = static_cast<int>(3 * t) + k;
      origin[static_cast<std::size_t>(h)] = triangles[t][static_cast<std::size_t>(k)];
      next[static_cast<std::size_t>(h)] = static_cast<int>(3 * t) + (k + 1) % 3;
      prev[static_cast<std::size_t>(h)] = static_cast<int>(3 * t) + (k + 2) % 3;
      by_edge.emplace(key(triangles[t][static_cast<std::size_t>(k)], triangles[t][static_cast<std::size_t>((k + 1) % 3)]), h);
    }
    poll.tick();
  }
  const auto dest = [&](int h) { return origin[static_cast<std::size_t>(next[static_cast<std::size_t>(h)])]; };
  for (std::size_t h = 0; h < h_count; ++h) {
    const auto it = by_edge.find(key(dest(static_cast<int>(h)), origin[h]));
    if (it != by_edge.end()) twin[h] = it->second;
  }
  const auto find = [&face](int f) {
    while (face[static_cast<std::size_t>(f)] != f) f = face[static_cast<std::size_t>(f)] = face[static_cast<std::size_t>(face[static_cast<std::size_t>(f)])];
    return f;
  };
  for (std::size_t hh = 0; hh < h_count; ++hh) {
    poll.tick();
    const int h = static_cast<int>(hh), t = twin[hh];
    if (t < h || !alive[hh]) continue;  // each diagonal once; boundary edges have no twin (t = -1)
    const int fh = find(h / 3), ft = find(t / 3);
    if (fh == ft) continue;
    const int u = origin[hh], v = origin[static_cast<std::size_t>(t)];
    const int ph = prev[hh], nh = next[hh], pt = prev[static_cast<std::size_t>(t)], nt = next[static_cast<std::size_t>(t)];
    // The merged face turns at u from ph's origin to nt's destination, and at v from pt's origin to
    // nh's destination; both faces are convex, so the union is convex when these two turns are.
    if (orient2d(at(origin[static_cast<std::size_t>(ph)]), at(u), at(dest(nt))) < 0) continue;
    if (orient2d(at(origin[static_cast<std::size_t>(pt)]), at(v), at(dest(nh))) < 0) continue;
    next[static_cast<std::size_t>(ph)] = nt;
    prev[static_cast<std::size_t>(nt)] = ph;
    next[static_cast<std::size_t>(pt)] = nh;
    prev[static_cast<std::size_t>(nh)] = pt;
    alive[hh] = alive[static_cast<std::size_t>(t)] = 0;
    face[static_cast<std::size_t>(std::max(fh, ft))] = std::min(fh, ft);
  }
  std::vector<std::vector<int>> pieces;
  std::vector<char> seen(h_count, 0);
  for (std::size_t h = 0; h < h_count; ++h) {
    if (!alive[h] || seen[h]) continue;
    std::vector<int> loop;
    for (int e = static_cast<int>(h); !seen[static_cast<std::size_t>(e)]; e = next[static_cast<std::size_t>(e)]) {
      seen[static_cast<std::size_t>(e)] = 1;
      loop.push_back(origin[static_cast<std::size_t>(e)]);
      poll.tick();
    }
    pieces.push_back(std::move(loop));
  }
  return pieces;
}

}  // namespace tightfit::detail
