// Convex polytopes in the 3-D step space and the linear programs over them (paper sections 4.5, 4.6).
//
// Two independent algorithms live here:
//  * intersect_halfspaces: the canonical form of a cell (section 4.5: the non-redundant constraint
//    set, one constraint per facet, which is unique) by clipping a box polyhedron one plane at a time.
//  * solve_lp: Seidel's randomized incremental LP in 3-D with a lexicographic objective, so that the
//    optimum is a unique point and the planner's search is reproducible.
// Both work on normalized planes (unit normal), so every tolerance is a Euclidean distance.

#include "tightfit/polytope.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

namespace tightfit {
namespace {

// Vec3 helpers with distinct names: geometry.hpp owns `dot`/`cross` for Vec2, and a colleague adding
// Vec3 overloads there must not make these ambiguous.
inline double dot3(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 add3(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub3(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 mul3(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline Vec3 cross3(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm3(const Vec3& a) { return std::sqrt(dot3(a, a)); }

/// A half-space n.x <= d with |n| = 1.
struct Plane {
  Vec3 n{};
  double d = 0.0;
};

/// Normalizes a.x <= b.  Returns false for a (numerically) zero normal, which has no plane.
bool normalize(const HalfSpace& h, Plane& p) {
  const double len = norm3(h.a);
  if (!(len > 1e-300)) return false;
  p.n = mul3(1.0 / len, h.a);
  p.d = h.b / len;
  return true;
}

/// Two unit vectors e1, e2 with e1 x e2 = n, for a unit n.  Built from the axis least aligned with
/// n so the construction is well conditioned for every n.
void plane_basis(const Vec3& n, Vec3& e1, Vec3& e2) {
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (std::fabs(n[j]) < std::fabs(n[k])) k = j;
  Vec3 axis{};
  axis[k] = 1.0;
  e1 = cross3(axis, n);
  e1 = mul3(1.0 / norm3(e1), e1);
  e2 = cross3(n, e1);
}

/// Which of two constraints supporting the same facet is reported: an input half-space rather than a
/// box side (the input carries the obstacle the facet stands for), otherwise the smaller index -- so
/// the canonical form does not depend on the processing order.
bool preferred(int candidate, int current) {
  if (current < 0) return candidate >= 0 || candidate > current;
  return candidate >= 0 && candidate < current;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Clipping
// ---------------------------------------------------------------------------------------------------

namespace detail {

class Clipper {
 public:
  Clipper(const Vec3& lo, const Vec3& hi, double tol) { reset(lo, hi, tol); }

  /// Starts again from the box [lo, hi], keeping the buffers: a cell clips one polytope of a few
  /// dozen planes, and growing every buffer afresh for it cost a tenth of the clipping (callgrind).
  void reset(const Vec3& lo, const Vec3& hi, double tol) {
    tol_ = tol;
    empty_ = false;
    pos_.clear();
    faces_.clear();
    loops_.clear();
    for (int k = 0; k < 3; ++k)
      if (!(hi[k] - lo[k] > tol)) empty_ = true;
    if (empty_) return;
    pos_.resize(8);
    for (int v = 0; v < 8; ++v)
      for (int k = 0; k < 3; ++k) pos_[v][k] = (v >> k & 1) ? hi[k] : lo[k];
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;  // e_k1 x e_k2 = e_k
      for (int s = 0; s < 2; ++s) {
        const int base = s << k;
        // (0,0) (1,0) (1,1) (0,1) in the (k1, k2) plane is counter-clockwise around +e_k.
        int ring[4] = {base, base | 1 << k1, base | 1 << k1 | 1 << k2, base | 1 << k2};
        if (s == 0) std::swap(ring[1], ring[3]);  // outward normal -e_k: reverse
        Face f;
        f.constraint = -1 - 2 * k - s;
        f.normal[k] = s ? 1.0 : -1.0;
        f.offset = s ? hi[k] : -lo[k];
        f.begin = static_cast<int>(loops_.size());
        f.count = 4;
        loops_.insert(loops_.end(), ring, ring + 4);
        faces_.push_back(f);
      }
    }
    update_bounds();
  }

  bool empty() const { return empty_; }
  void make_empty() { empty_ = true; }
  double tol() const { return tol_; }
  /// The axis-aligned box of the vertices.
  void bounds(Vec3& lo, Vec3& hi) const {
    for (int k = 0; k < 3; ++k) lo[k] = INFINITY, hi[k] = -INFINITY;
    for (const Vec3& v : pos_)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  }
  /// The vertex centroid: a point inside the current polytope.
  const Vec3& center() const { return center_; }

  /// Cuts the polyhedron with p (constraint id `id`).  Returns false once it is empty.
  bool clip(const Plane& p, int id) {
    if (empty_) return false;
    // A bounding sphere rejects most redundant half-spaces with one dot product: the typical cell has
    // hundreds of constraints and a dozen facets.
    const double center_dist = dot3(p.n, center_) - p.d;
    if (center_dist + radius_ < -tol_) return true;

    const int nv = static_cast<int>(pos_.size());
    dist_.resize(nv);
    side_.resize(nv);
    // Signed distances in a branch-free loop over separate coordinate arrays (vectorizes); most
    // planes that pass the sphere test still do not cut, and this decides it without classifying.
    const double nx = p.n[0], ny = p.n[1], nz = p.n[2];
    const double* xs = xs_.data();
    const double* ys = ys_.data();
    const double* zs = zs_.data();
    double* dist = dist_.data();
    double max_dist = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < nv; ++v) {
      const double s = nx * xs[v] + ny * ys[v] + nz * zs[v] - p.d;
      dist[v] = s;
      max_dist = s > max_dist ? s : max_dist;
    }
    if (max_dist < -tol_) return true;  // strictly inside: redundant
    int n_out = 0, n_in = 0, n_on = 0;
    for (int v = 0; v < nv; ++v) {
      const double s = dist[v];
      const signed char c = s > tol_ ? 1 : (s < -tol_ ? -1 : 0);
      side_[v] = c;
      n_out += c > 0;
      n_in += c < 0;
      n_on += c == 0;
    }
    if (n_in == 0) {
      // Everything is on or beyond the plane: no interior is left (or the plane only touches a
      // polytope of width <= tol).
      empty_ = true;
      return false;
    }
    if (n_out == 0) {
      // The plane does not cut.  If it contains a whole face it supports that facet too: a duplicate.
      if (n_on >= 3) mark_duplicate(p, id);
      return true;
    }
    cut(p, id);
    return !empty_;
  }

  Polytope result() const;

 private:
  struct Face {
    int constraint = -1;
    Vec3 normal{};
    double offset = 0.0;
    int begin = 0;
    int count = 0;
    /// After a cut: the face was cut or has a vertex on the plane, so it may hold an edge of the
    /// cap (chain_cap looks at no other face).
    bool touched = false;
  };

  void mark_duplicate(const Plane& p, int id) {
    for (Face& f : faces_) {
      if (dot3(f.normal, p.n) <= 0.0) continue;
      bool all_on = true;
      for (int j = 0; j < f.count && all_on; ++j) all_on = side_[loops_[f.begin + j]] == 0;
      if (all_on && preferred(id, f.constraint)) f.constraint = id;
    }
  }

  int edge_point(int u, int w) {
    if (u > w) std::swap(u, w);  // the same point from both faces sharing the edge
    for (const auto& e : edge_cache_)
      if (e[0] == u && e[1] == w) return e[2];
    const double t = dist_[u] / (dist_[u] - dist_[w]);
    pos_.push_back(add3(pos_[u], mul3(t, sub3(pos_[w], pos_[u]))));
    const int id = static_cast<int>(pos_.size()) - 1;
    edge_cache_.push_back({u, w, id});
    cap_.push_back(id);
    return id;
  }

  void add_cap_point(int v) {
    if (std::find(cap_.begin(), cap_.end(), v) == cap_.end()) cap_.push_back(v);
  }

  void cut(const Plane& p, int id);
  bool chain_cap(const Plane& p, int id);
  void update_bounds();

  double tol_;
  bool empty_ = false;
  std::vector<Vec3> pos_;
  std::vector<double> xs_, ys_, zs_;  // pos_ by coordinate, for the distance loop
  std::vector<Face> faces_;
  std::vector<int> loops_;
  Vec3 center_{};
  double radius_ = 0.0;
  // Scratch, kept to avoid reallocating per plane.
  std::vector<double> dist_;
  std::vector<signed char> side_;
  std::vector<Face> new_faces_;
  std::vector<int> new_loops_;
  std::vector<std::array<int, 3>> edge_cache_;
  std::vector<int> cap_;
  std::vector<int> remap_;
  std::vector<Vec3> new_pos_;
  std::vector<int> merged_loops_;
  struct P2 {
    double u, v;
    int id;
  };
  std::vector<P2> pts_, hull_;
  std::vector<char> is_cap_;
  std::vector<std::pair<int, int>> cap_edges_, open_edges_;
};

bool Clipper::chain_cap(const Plane& p, int id) {
  is_cap_.assign(pos_.size(), 0);
  for (int v : cap_) is_cap_[v] = 1;
  cap_edges_.clear();
  for (const Face& g : new_faces_) {
    // A cap edge joins two cap points: new points lie in cut faces, old ones on the plane.
    if (!g.touched) continue;
    for (int j = 0; j < g.count; ++j) {
      const int u = new_loops_[g.begin + j], w = new_loops_[g.begin + (j + 1 == g.count ? 0 : j + 1)];
      if (is_cap_[u] && is_cap_[w]) cap_edges_.emplace_back(u, w);
    }
  }
  open_edges_.clear();
  for (const auto& [u, w] : cap_edges_)
    if (std::find(cap_edges_.begin(), cap_edges_.end(), std::pair<int, int>{w, u}) == cap_edges_.end())
      open_edges_.emplace_back(w, u);  // the cap traverses it the other way
  const std::size_t k = open_edges_.size();
  if (k < 3) return false;
  // Chain into one cycle: each vertex must start exactly one open edge.
  Face g;
  g.constraint = id;
  g.normal = p.n;
  g.offset = p.d;
  g.begin = static_cast<int>(new_loops_.size());
  int v = open_edges_[0].first;
  for (std::size_t step = 0; step < k; ++step) {
    int next = -1, found = 0;
    for (const auto& [a, b] : open_edges_)
      if (a == v) next = b, ++found;
    if (found != 1) {
      new_loops_.resize(g.begin);
      return false;
    }
    new_loops_.push_back(v);
    v = next;
  }
  if (v != open_edges_[0].first) {
    new_loops_.resize(g.begin);
    return false;
  }
  g.count = static_cast<int>(k);
  new_faces_.push_back(g);
  return true;
}

void Clipper::cut(const Plane& p, int id) {
  new_faces_.clear();
  new_loops_.clear();
  edge_cache_.clear();
  cap_.clear();
  for (const Face& f : faces_) {
    bool any_out = false, any_in = false, any_on = false;
    for (int j = 0; j < f.count; ++j) {
      const signed char c = side_[loops_[f.begin + j]];
      any_out |= c > 0;
      any_in |= c < 0;
      any_on |= c == 0;
    }
    Face g = f;
    g.begin = static_cast<int>(new_loops_.size());
    g.touched = any_out || any_on;
    if (!any_out) {
      new_loops_.insert(new_loops_.end(), loops_.begin() + f.begin, loops_.begin() + f.begin + f.count);
      new_faces_.push_back(g);
      continue;
    }
    // Every kept vertex of a cut face that lies on the plane is a vertex of the cap.
    for (int j = 0; j < f.count; ++j) {
      const int u = loops_[f.begin + j];
      if (side_[u] == 0) add_cap_point(u);
    }
    if (!any_in) continue;  // only on/out vertices: the face is cut away (at most an edge remains)
    for (int j = 0; j < f.count; ++j) {
      const int u = loops_[f.begin + j];
      const int w = loops_[f.begin + (j + 1 == f.count ? 0 : j + 1)];
      if (side_[u] <= 0) new_loops_.push_back(u);
      if ((side_[u] < 0 && side_[w] > 0) || (side_[u] > 0 && side_[w] < 0))
        new_loops_.push_back(edge_point(u, w));
    }
    g.count = static_cast<int>(new_loops_.size()) - g.begin;
    if (g.count >= 3)
      new_faces_.push_back(g);
    else
      new_loops_.resize(g.begin);
  }

  // Merge cap points closer than tol: they arise when the plane passes within tol of a vertex or
  // cuts a very short edge, and would otherwise leave sliver faces and zero-length edges.
  const int n_pos = static_cast<int>(pos_.size());
  remap_.resize(n_pos);
  for (int v = 0; v < n_pos; ++v) remap_[v] = v;
  bool merged = false;
  for (std::size_t i = 0; i < cap_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const int a = cap_[j], b = cap_[i];
      if (remap_[a] != a) continue;
      const Vec3 dv = sub3(pos_[a], pos_[b]);
      if (dot3(dv, dv) <= tol_ * tol_) {
        remap_[b] = a;
        merged = true;
        break;
      }
    }
  }
  if (merged) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < cap_.size(); ++i)
      if (remap_[cap_[i]] == cap_[i]) cap_[k++] = cap_[i];
    cap_.resize(k);
    // Rewrite the loops, dropping repeated consecutive vertices and faces left with < 3 vertices.
    std::vector<int>& loops = merged_loops_;
    loops.clear();
    std::size_t out_f = 0;
    for (Face g : new_faces_) {
      const int begin = static_cast<int>(loops.size());
      for (int j = 0; j < g.count; ++j) {
        const int v = remap_[new_loops_[g.begin + j]];
        if (static_cast<int>(loops.size()) == begin || loops.back() != v) loops.push_back(v);
      }
      while (static_cast<int>(loops.size()) - begin > 1 && loops.back() == loops[begin]) loops.pop_back();
      g.begin = begin;
      g.count = static_cast<int>(loops.size()) - begin;
      if (g.count >= 3)
        new_faces_[out_f++] = g;
      else
        loops.resize(begin);
    }
    new_faces_.resize(out_f);
    new_loops_.swap(loops);
  }

  // The cap closes the hole the cut left: its edges are the reverses of the directed edges that have
  // lost their partner (those of the removed faces).  Built from the topology rather than from the
  // coordinates, so the surface stays closed even where planes cross at tiny angles and the cap's
  // points are collinear within rounding.  Falls back to a convex hull if rounding broke the chain.
  if (cap_.size() >= 3 && !chain_cap(p, id)) {
    Vec3 e1, e2;
    plane_basis(p.n, e1, e2);
    std::vector<P2>& pts = pts_;
    pts.clear();
    for (int v : cap_) pts.push_back({dot3(pos_[v], e1), dot3(pos_[v], e2), v});
    std::sort(pts.begin(), pts.end(), [](const P2& a, const P2& b) {
      return a.u < b.u || (a.u == b.u && (a.v < b.v || (a.v == b.v && a.id < b.id)));
    });
    auto turn = [](const P2& o, const P2& a, const P2& b) {
      return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
    };
    std::vector<P2>& hull = hull_;
    hull.resize(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {  // Andrew's monotone chain, lower then upper
      while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
      hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
      while (k >= lower && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
      hull[k++] = pts[i];
    }
    if (k > 0) --k;  // the last point repeats the first
    if (k >= 3) {
      Face g;
      g.constraint = id;
      g.normal = p.n;
      g.offset = p.d;
      g.begin = static_cast<int>(new_loops_.size());
      g.count = static_cast<int>(k);
      for (std::size_t i = 0; i < k; ++i) new_loops_.push_back(hull[i].id);
      new_faces_.push_back(g);
    }
  }

  // A bounded 3-D polytope has at least four facets; fewer means it collapsed to a sliver.
  if (new_faces_.size() < 4) {
    empty_ = true;
    return;
  }

  // Compact: keep only the vertices some face still uses.
  std::fill(remap_.begin(), remap_.end(), -1);
  new_pos_.clear();
  for (int& v : new_loops_) {
    if (remap_[v] < 0) {
      remap_[v] = static_cast<int>(new_pos_.size());
      new_pos_.push_back(pos_[v]);
    }
    v = remap_[v];
  }
  pos_.swap(new_pos_);
  faces_.swap(new_faces_);
  loops_.swap(new_loops_);
  update_bounds();
}

void Clipper::update_bounds() {
  const std::size_t nv = pos_.size();
  xs_.resize(nv);
  ys_.resize(nv);
  zs_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) xs_[v] = pos_[v][0], ys_[v] = pos_[v][1], zs_[v] = pos_[v][2];
  Vec3 c{};
  for (const Vec3& v : pos_) c = add3(c, v);
  c = mul3(1.0 / static_cast<double>(pos_.size()), c);
  double r2 = 0.0;
  for (const Vec3& v : pos_) {
    const Vec3 dv = sub3(v, c);
    r2 = std::max(r2, dot3(dv, dv));
  }
  center_ = c;
  // Slightly inflated so rounding in the sphere test can never reject a cutting plane.
  radius_ = std::sqrt(r2) * (1.0 + 1e-12) + 1e-300;
}

Polytope Clipper::result() const {
  Polytope out;
  if (empty_) return out;
  // Facet areas (from the vertex loops) for the degeneracy checks below.
  Vec3 ref{};
  for (const Vec3& v : pos_) ref = add3(ref, v);
  ref = mul3(1.0 / static_cast<double>(pos_.size()), ref);
  double volume = 0.0, surface = 0.0;
  std::vector<char> keep(faces_.size(), 0);
  for (std::size_t fi = 0; fi < faces_.size(); ++fi) {
    const Face& f = faces_[fi];
    const Vec3& v0 = pos_[loops_[f.begin]];
    double area2 = 0.0, perimeter = 0.0;
    for (int j = 0; j < f.count; ++j) {
      const Vec3& a = pos_[loops_[f.begin + j]];
      const Vec3& b = pos_[loops_[f.begin + (j + 1 == f.count ? 0 : j + 1)]];
      perimeter += norm3(sub3(b, a));
      if (j >= 1 && j + 1 < f.count) area2 += dot3(cross3(sub3(a, v0), sub3(b, v0)), f.normal);
    }
    const double area = 0.5 * area2;
    volume += area * (dot3(f.normal, v0) - dot3(f.normal, ref)) / 3.0;
    surface += std::max(area, 0.0);
    // A "facet" no wider than tol is an edge seen through rounding: not a 2-D facet.
    keep[fi] = area > 0.5 * tol_ * perimeter;
  }
  // Width ~ 2 V / S (exact for a thin slab): no interior when it is below tol.
  if (!(2.0 * volume > tol_ * surface)) return out;

  std::vector<int> order;
  for (std::size_t fi = 0; fi < faces_.size(); ++fi)
    if (keep[fi]) order.push_back(static_cast<int>(fi));
  if (order.size() < 4) return out;
  // Canonical facet order: input constraints by index, then the box sides -1, -2, ..., -6.
  auto key = [&](int fi) {
    const int c = faces_[fi].constraint;
    return c >= 0 ? static_cast<long long>(c) : (1LL << 40) - c;
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });

  std::vector<int> remap(pos_.size(), -1);
  for (int fi : order) {
    const Face& f = faces_[fi];
    Polytope::Facet pf;
    pf.constraint = f.constraint;
    pf.normal = f.normal;
    pf.vertices.reserve(f.count);
    for (int j = 0; j < f.count; ++j) {
      const int v = loops_[f.begin + j];
      if (remap[v] < 0) {
        remap[v] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(pos_[v]);
      }
      pf.vertices.push_back(remap[v]);
    }
    out.facets.push_back(std::move(pf));
  }
  return out;
}

}  // namespace detail

namespace {

// ---------------------------------------------------------------------------------------------------
// Seidel's LP
// ---------------------------------------------------------------------------------------------------

/// Deterministic Fisher-Yates: std::shuffle's use of the engine is unspecified, so the planner would
/// explore differently under libstdc++ and libc++.  mt19937's output sequence is specified.
template <class T>
void fixed_shuffle(std::vector<T>& v, std::uint32_t seed) {
  std::mt19937 gen(seed);
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(gen()) % i;
    std::swap(v[i - 1], v[j]);
  }
}

class SeidelLp {
 public:
  SeidelLp(std::vector<Plane> cons, const std::array<Vec3, 3>& obj, const Vec3& center, double radius,
           double eps)
      : cons_(std::move(cons)), obj_(obj), center_(center), radius_(radius), eps_(eps) {}

  /// Lexicographic optimum; cons_[0..6) are the box, already satisfied by the starting corner.
  bool solve(const Vec3& lo, const Vec3& hi, Vec3& x) const {
    for (int k = 0; k < 3; ++k) {
      Vec3 e{};
      e[k] = 1.0;
      x[k] = lex_sign(e) > 0 ? hi[k] : lo[k];
    }
    for (std::size_t i = 6; i < cons_.size(); ++i)
      if (violated(cons_[i], x) && !solve_2d(i, x)) return false;
    return true;
  }

 private:
  bool violated(const Plane& p, const Vec3& x) const { return dot3(p.n, x) - p.d > eps_; }

  /// Sign of the lexicographic objective along dir: the first objective whose derivative is not
  /// negligible decides.  The threshold keeps rounding noise in a derivative that is zero in exact
  /// arithmetic from deciding a tie.
  int lex_sign(const Vec3& dir) const {
    for (const Vec3& o : obj_) {
      const double v = dot3(o, dir);
      if (v > 1e-12) return 1;
      if (v < -1e-12) return -1;
    }
    return 1;
  }

  /// Optimum on the plane of cons_[i] subject to cons_[0..i).  The 2-D problem is unbounded until the
  /// box constraints are processed, so it starts inside a virtual square (twice the box's radius
  /// around the box center's projection) that cannot bind at the end: box ∩ plane lies inside it.
  bool solve_2d(std::size_t i, Vec3& x) const {
    const Plane& p = cons_[i];
    Vec3 e1, e2;
    plane_basis(p.n, e1, e2);
    const Vec3 p0 = sub3(center_, mul3(dot3(p.n, center_) - p.d, p.n));
    const double m = 2.0 * radius_;
    const std::array<Plane, 4> virt{Plane{e1, dot3(e1, p0) + m}, Plane{mul3(-1.0, e1), m - dot3(e1, p0)},
                                    Plane{e2, dot3(e2, p0) + m}, Plane{mul3(-1.0, e2), m - dot3(e2, p0)}};
    x = add3(p0, add3(mul3(lex_sign(e1) * m, e1), mul3(lex_sign(e2) * m, e2)));
    for (std::size_t k = 0; k < i; ++k)
      if (violated(cons_[k], x) && !solve_1d(p, k, virt, x)) return false;
    return true;
  }

  /// Optimum on the line plane ∩ cons_[k] subject to the virtual square and cons_[0..k).
  bool solve_1d(const Plane& p, std::size_t k, const std::array<Plane, 4>& virt, Vec3& x) const {
    const Plane& q = cons_[k];
    Vec3 r = cross3(p.n, q.n);
    const double len2 = dot3(r, r);
    // Parallel planes: x is on p and violates q by > eps, so does every point of p in the square.
    if (len2 < 1e-28) return false;
    r = mul3(1.0 / std::sqrt(len2), r);
    // The point of the line nearest to x (x is on p): solving for the small residuals keeps it well
    // conditioned, unlike intersecting the planes from the origin.
    const double g = dot3(p.n, q.n);
    const double r1 = p.d - dot3(p.n, x), r2 = q.d - dot3(q.n, x);
    const double alpha = (r1 - g * r2) / len2, beta = (r2 - g * r1) / len2;
    const Vec3 base = add3(x, add3(mul3(alpha, p.n), mul3(beta, q.n)));

    double t_lo = -std::numeric_limits<double>::infinity(), t_hi = -t_lo;
    double slope_lo = 1.0, slope_hi = 1.0;
    auto bound = [&](const Plane& c) {
      const double a = dot3(c.n, r), b = c.d - dot3(c.n, base);
      if (std::fabs(a) < 1e-13) return b >= -eps_;  // parallel to the line
      const double t = b / a;
      if (a > 0.0) {
        if (t < t_hi) t_hi = t, slope_hi = a;
      } else if (t > t_lo) {
        t_lo = t, slope_lo = -a;
      }
      return true;
    };
    for (const Plane& c : virt)
      if (!bound(c)) return false;
    for (std::size_t j = 0; j < k; ++j)
      if (!bound(cons_[j])) return false;
    double t;
    if (t_lo <= t_hi) {
      t = lex_sign(r) > 0 ? t_hi : t_lo;
    } else {
      // Crossing bounds: feasible within eps if the point balancing both violations is within eps.
      const double worst = slope_hi * slope_lo * (t_lo - t_hi) / (slope_hi + slope_lo);
      if (worst > eps_) return false;
      t = (slope_hi * t_hi + slope_lo * t_lo) / (slope_hi + slope_lo);
    }
    x = add3(base, mul3(t, r));
    return true;
  }

  std::vector<Plane> cons_;
  std::array<Vec3, 3> obj_;
  Vec3 center_;
  double radius_;
  double eps_;
};

}  // namespace

Vec3 Polytope::facet_centroid(std::size_t f) const {
  const Facet& fc = facets.at(f);
  Vec3 avg{};
  for (int v : fc.vertices) avg = add3(avg, vertices[v]);
  if (fc.vertices.empty()) return avg;
  avg = mul3(1.0 / static_cast<double>(fc.vertices.size()), avg);
  // Fan triangulation around the vertex average; triangle areas signed along the normal.
  Vec3 sum{};
  double total = 0.0;
  const std::size_t n = fc.vertices.size();
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3& a = vertices[fc.vertices[j]];
    const Vec3& b = vertices[fc.vertices[(j + 1) % n]];
    const double w = dot3(cross3(sub3(a, avg), sub3(b, avg)), fc.normal);
    sum = add3(sum, mul3(w, add3(avg, add3(a, b))));
    total += w;
  }
  if (!(std::fabs(total) > 0.0)) return avg;
  return mul3(1.0 / (3.0 * total), sum);
}

Polytope intersect_halfspaces(std::span<const HalfSpace> hs, const Vec3& lo, const Vec3& hi, double tol) {
  detail::Clipper clipper(lo, hi, tol);
  if (clipper.empty()) return {};
  // Clip with the half-spaces nearest an interior point first: they are the likely facets, and once
  // the polytope is small the rest are mostly rejected without cutting.  Two rounds: the nearest to
  // the box center, then the nearest to the centroid of what is left -- the box center is often the
  // cell's base point, a vertex, and a poor predictor.  Only these few are ordered (a full sort costs
  // more than the clipping); the rest follow in input order.  The result does not depend on the
  // order: duplicates resolve to the smaller index.
  std::vector<Plane> planes(hs.size());
  std::vector<char> pending(hs.size(), 0);
  for (std::size_t i = 0; i < hs.size(); ++i) {
    if (normalize(hs[i], planes[i]))
      pending[i] = 1;
    else if (hs[i].b < -tol)
      return {};  // 0 <= b fails everywhere
  }
  std::vector<std::pair<double, int>> nearest;
  nearest.reserve(hs.size());
  auto clip_nearest = [&](const Vec3& ref, std::size_t count) {
    nearest.clear();
    for (std::size_t i = 0; i < hs.size(); ++i)
      if (pending[i]) nearest.emplace_back(planes[i].d - dot3(planes[i].n, ref), static_cast<int>(i));
    if (nearest.size() > count) {
      std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(count), nearest.end());
      nearest.resize(count);
    }
    std::sort(nearest.begin(), nearest.end());
    for (const auto& [dist, i] : nearest) {
      pending[i] = 0;
      if (!clipper.clip(planes[i], i)) return false;
    }
    return true;
  };
  if (!clip_nearest(mul3(0.5, add3(lo, hi)), 12)) return {};
  if (!clip_nearest(clipper.center(), 12)) return {};
  for (std::size_t i = 0; i < hs.size(); ++i)
    if (pending[i] && !clipper.clip(planes[i], static_cast<int>(i))) return {};
  return clipper.result();
}

HalfSpaceClipper::HalfSpaceClipper(const Vec3& lo, const Vec3& hi, double tol)
    : clipper_(std::make_unique<detail::Clipper>(lo, hi, tol)) {}

HalfSpaceClipper::~HalfSpaceClipper() = default;

void HalfSpaceClipper::reset(const Vec3& lo, const Vec3& hi, double tol) { clipper_->reset(lo, hi, tol); }

bool HalfSpaceClipper::clip(std::span<const HalfSpace> hs, std::span<const int> ids) {
  for (std::size_t i = 0; i < hs.size(); ++i) {
    if (clipper_->empty()) return false;
    Plane p;
    if (!normalize(hs[i], p)) {
      if (hs[i].b < -clipper_->tol()) clipper_->make_empty();  // 0 <= b fails everywhere
      continue;
    }
    if (!clipper_->clip(p, ids[i])) return false;
  }
  return !clipper_->empty();
}

bool HalfSpaceClipper::empty() const { return clipper_->empty(); }

void HalfSpaceClipper::bounds(Vec3& lo, Vec3& hi) const { clipper_->bounds(lo, hi); }

Polytope HalfSpaceClipper::result() const { return clipper_->result(); }

LpSolution solve_lp(std::span<const HalfSpace> hs, const Vec3& c, const Vec3& lo, const Vec3& hi) {
  LpSolution sol;
  for (int k = 0; k < 3; ++k)
    if (!(lo[k] <= hi[k])) return sol;
  // Tolerance: a relative 1e-11 of the problem's coordinate scale, as a distance (planes are unit).
  double scale = 0.0;
  for (int k = 0; k < 3; ++k)
    scale = std::max({scale, std::fabs(lo[k]), std::fabs(hi[k]), hi[k] - lo[k]});
  const double eps = 1e-11 * std::max(scale, 1e-300);

  std::vector<Plane> cons;
  cons.reserve(hs.size() + 6);
  for (std::size_t i = 0; i < hs.size(); ++i) {
    Plane p;
    if (normalize(hs[i], p))
      cons.push_back(p);
    else if (hs[i].b < -eps)
      return sol;
  }
  fixed_shuffle(cons, 1);
  std::vector<Plane> all;
  all.reserve(cons.size() + 6);
  for (int k = 0; k < 3; ++k) {
    Vec3 e{};
    e[k] = 1.0;
    all.push_back({e, hi[k]});
    all.push_back({mul3(-1.0, e), -lo[k]});
  }
  all.insert(all.end(), cons.begin(), cons.end());

  const auto obj = lp_objectives(c);
  Vec3 center = mul3(0.5, add3(lo, hi));
  const double radius = 0.5 * norm3(sub3(hi, lo)) + eps;
  SeidelLp lp(std::move(all), obj, center, radius, eps);
  Vec3 x{};
  if (!lp.solve(lo, hi, x)) return sol;
  sol.status = LpSolution::Status::optimal;
  sol.x = x;
  sol.value = dot3(c, x);
  return sol;
}

std::array<Vec3, 3> lp_objectives(const Vec3& c) {
  std::array<Vec3, 3> obj{};
  const double len = norm3(c);
  if (!(len > 0.0)) {
    // No objective: every feasible point is optimal; the ties alone pick the lexicographic maximum.
    for (int k = 0; k < 3; ++k) obj[k][k] = 1.0;
    return obj;
  }
  obj[0] = mul3(1.0 / len, c);
  int dominant = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(c[k]) > std::fabs(c[dominant])) dominant = k;
  int t = 1;
  for (int k = 0; k < 3; ++k)
    if (k != dominant) obj[t++][k] = 1.0;
  return obj;
}

}  // namespace tightfit
