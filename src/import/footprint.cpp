// Footprints by Clipper: see footprint.hpp for why.
#include "import/footprint.hpp"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace tightfit::import_detail {
namespace {

using ClipperLib::cInt;
using ClipperLib::IntPoint;
using ClipperLib::Path;
using ClipperLib::Paths;
// Products of two coordinate differences of the finer grid (up to 2^31 each) need more than 64 bits.
__extension__ typedef __int128 Wide;

/// Coordinates times 2^exponent, rounded; exact both ways for grid points.
struct Grid {
  int exponent = 0;
  cInt to_int(double v) const { return static_cast<cInt>(std::llround(std::ldexp(v, exponent))); }
  double to_double(cInt v) const { return std::ldexp(static_cast<double>(v), -exponent); }
  IntPoint to_int(Vec2 p) const { return {to_int(p.x), to_int(p.y)}; }
  Vec2 to_double(const IntPoint& p) const { return {to_double(p.X), to_double(p.Y)}; }
  double to_int_length(double v) const { return std::ldexp(v, exponent); }
};

/// The grid on which max_abs * 2^e <= 2^bits.
Grid grid_for(double max_abs, int bits) {
  int k = 0;
  std::frexp(max_abs, &k);  // max_abs < 2^k
  return {bits - k};
}

double max_abs_coordinate(std::span<const Triangle> ts) {
  double m = 0.0;
  for (const Triangle& t : ts)
    for (const Vec2& p : {t.a, t.b, t.c}) m = std::max({m, std::fabs(p.x), std::fabs(p.y)});
  return m;
}

double max_abs_coordinate(const Polygon& ring) {
  double m = 0.0;
  for (const Vec2& p : ring) m = std::max({m, std::fabs(p.x), std::fabs(p.y)});
  return m;
}

Wide cross(const IntPoint& a, const IntPoint& b, const IntPoint& c) {
  return static_cast<Wide>(b.X - a.X) * (c.Y - a.Y) - static_cast<Wide>(b.Y - a.Y) * (c.X - a.X);
}

/// Twice the signed area, exactly.
Wide doubled_area(const Path& ring) {
  Wide s = 0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const IntPoint& p = ring[i];
    const IntPoint& q = ring[(i + 1) % n];
    s += static_cast<Wide>(p.X) * q.Y - static_cast<Wide>(q.X) * p.Y;
  }
  return s;
}

/// Drops repeated and collinear vertices (a spike, which doubles back, is collinear too) until none
/// is left; what remains has fewer than 3 vertices when the ring had no area.
Path without_collinear(Path ring) {
  bool changed = true;
  while (changed && ring.size() >= 3) {
    changed = false;
    Path out;
    out.reserve(ring.size());
    for (const IntPoint& p : ring) {
      if (!out.empty() && out.back() == p) continue;
      out.push_back(p);
      while (out.size() >= 3 && cross(out[out.size() - 3], out[out.size() - 2], out.back()) == 0) {
        out.erase(out.end() - 2);
        changed = true;
      }
    }
    while (out.size() >= 2 && out.front() == out.back()) out.pop_back(), changed = true;
    // the wrap-around: the last vertex between its neighbours, then the first
    if (out.size() >= 3 && cross(out[out.size() - 2], out.back(), out.front()) == 0) out.pop_back(), changed = true;
    if (out.size() >= 3 && cross(out.back(), out.front(), out[1]) == 0) out.erase(out.begin()), changed = true;
    ring = std::move(out);
  }
  return ring;
}

/// `ring` with every vertex that lies inside another edge of it inserted into that edge, so that a
/// ring touching itself repeats a vertex there.  Edges are found by a sweep in x.
Path with_touching_vertices(const Path& ring) {
  const std::size_t n = ring.size();
  std::vector<std::size_t> edges(n), verts(n);
  for (std::size_t i = 0; i < n; ++i) edges[i] = verts[i] = i;
  auto xlo = [&](std::size_t e) { return std::min(ring[e].X, ring[(e + 1) % n].X); };
  auto xhi = [&](std::size_t e) { return std::max(ring[e].X, ring[(e + 1) % n].X); };
  std::sort(edges.begin(), edges.end(), [&](std::size_t a, std::size_t b) { return xlo(a) < xlo(b); });
  std::sort(verts.begin(), verts.end(), [&](std::size_t a, std::size_t b) { return ring[a].X < ring[b].X; });
  std::vector<std::vector<IntPoint>> inserted(n);
  std::vector<std::size_t> active;
  std::size_t next = 0;
  bool any = false;
  for (const std::size_t v : verts) {
    const IntPoint& p = ring[v];
    while (next < n && xlo(edges[next]) <= p.X) active.push_back(edges[next++]);
    std::erase_if(active, [&](std::size_t e) { return xhi(e) < p.X; });
    for (const std::size_t e : active) {
      const IntPoint& a = ring[e];
      const IntPoint& b = ring[(e + 1) % n];
      if (p == a || p == b) continue;
      if (p.Y < std::min(a.Y, b.Y) || p.Y > std::max(a.Y, b.Y)) continue;
      if (cross(a, b, p) != 0) continue;
      inserted[e].push_back(p);
      any = true;
    }
  }
  if (!any) return ring;
  Path out;
  for (std::size_t e = 0; e < n; ++e) {
    out.push_back(ring[e]);
    std::vector<IntPoint>& on = inserted[e];
    const IntPoint a = ring[e];
    std::sort(on.begin(), on.end(), [&](const IntPoint& p, const IntPoint& q) {
      return std::abs(p.X - a.X) + std::abs(p.Y - a.Y) < std::abs(q.X - a.X) + std::abs(q.Y - a.Y);
    });
    on.erase(std::unique(on.begin(), on.end()), on.end());
    out.insert(out.end(), on.begin(), on.end());
  }
  return out;
}

/// A ring split at the vertices where it touches itself, into loops that do not; loops without area
/// are dropped.  A counter-clockwise ring can give clockwise loops only where it encloses a hole.
Paths simple_loops(const Path& ring) {
  const Path r = with_touching_vertices(ring);
  Paths loops;
  Path stack;
  std::map<std::pair<cInt, cInt>, std::size_t> at;  // vertex -> its place in the stack
  auto emit = [&](Path loop) {
    loop = without_collinear(std::move(loop));
    if (loop.size() >= 3 && doubled_area(loop) != 0) loops.push_back(std::move(loop));
  };
  for (const IntPoint& p : r) {
    const auto it = at.find({p.X, p.Y});
    if (it == at.end()) {
      at.emplace(std::pair{p.X, p.Y}, stack.size());
      stack.push_back(p);
      continue;
    }
    const std::size_t from = it->second;  // stack[from..] closes a loop at p
    Path loop(stack.begin() + static_cast<std::ptrdiff_t>(from), stack.end());
    for (std::size_t k = from + 1; k < stack.size(); ++k) at.erase({stack[k].X, stack[k].Y});
    stack.resize(from + 1);
    emit(std::move(loop));
  }
  emit(std::move(stack));
  return loops;
}

Polygon to_polygon(const Path& path, const Grid& g) {
  Polygon p;
  p.reserve(path.size());
  for (const IntPoint& q : path) p.push_back(g.to_double(q));
  return p;
}

Path to_path(const Polygon& ring, const Grid& g) {
  Path p;
  p.reserve(ring.size());
  for (const Vec2& v : ring) p.push_back(g.to_int(v));
  return p;
}

/// Counter-clockwise when `ccw`, else clockwise.
Path oriented(Path p, bool ccw) {
  if ((doubled_area(p) > 0) != ccw) std::reverse(p.begin(), p.end());
  return p;
}

/// Outer rings of the tree with their holes; islands inside holes become regions of their own.
void collect(const ClipperLib::PolyNode& outer, const Grid& g, std::vector<Region>& out) {
  Region r;
  r.outer = to_polygon(oriented(without_collinear(outer.Contour), true), g);
  for (const ClipperLib::PolyNode* hole : outer.Childs) {
    r.holes.push_back(to_polygon(oriented(without_collinear(hole->Contour), false), g));
    for (const ClipperLib::PolyNode* island : hole->Childs) collect(*island, g, out);
  }
  out.push_back(std::move(r));
}

/// The grid triangles with area, counter-clockwise (so that non-zero winding is their union).
Paths grid_triangles(std::span<const Triangle> triangles, const Grid& g) {
  Paths paths;
  paths.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    Path p = {g.to_int(t.a), g.to_int(t.b), g.to_int(t.c)};
    const Wide area2 = cross(p[0], p[1], p[2]);
    if (area2 == 0) continue;             // a side face of an extrusion, or a sliver below the grid
    if (area2 < 0) std::swap(p[1], p[2]);
    paths.push_back(std::move(p));
  }
  return paths;
}

void unite(const Paths& paths, ClipperLib::PolyTree& tree) {
  ClipperLib::Clipper clipper;
  clipper.StrictlySimple(true);
  clipper.AddPaths(paths, ClipperLib::ptSubject, true);
  clipper.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
}

/// The slab [x0, x1] x [y0, y1] of the region (given on grid g) as simple polygons.
void cut_slab(const Paths& region, cInt x0, cInt x1, cInt y0, cInt y1, const Grid& g, std::vector<Polygon>& out) {
  ClipperLib::Clipper clipper;
  clipper.StrictlySimple(true);
  clipper.AddPaths(region, ClipperLib::ptSubject, true);
  const Path slab = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  clipper.AddPath(slab, ClipperLib::ptClip, true);
  ClipperLib::PolyTree tree;
  // Even-odd: the outer ring and the hole rings describe the region whatever their orientations.
  clipper.Execute(ClipperLib::ctIntersection, tree, ClipperLib::pftEvenOdd, ClipperLib::pftNonZero);
  for (const ClipperLib::PolyNode* piece : tree.Childs) {
    // Every hole crosses a cut line, so no slab can enclose one (footprint.hpp).
    if (piece->ChildCount() != 0) throw std::logic_error("cut_into_simple_polygons: a slab kept a hole");
    for (const Path& loop : simple_loops(oriented(piece->Contour, true))) {
      if (doubled_area(loop) < 0) throw std::logic_error("cut_into_simple_polygons: a slab kept a hole");
      out.push_back(to_polygon(loop, g));
    }
  }
}

/// How the tree's footprint splits: simple polygons and holes.
struct Split {
  std::vector<Polygon> polygons;
  std::size_t holes = 0;
};

void split_node(const ClipperLib::PolyNode& outer, const Grid& g, Split& s) {
  for (const Path& loop : simple_loops(oriented(outer.Contour, true))) {
    if (doubled_area(loop) < 0) ++s.holes;
    else s.polygons.push_back(to_polygon(loop, g));
  }
  s.holes += static_cast<std::size_t>(outer.ChildCount());
  for (const ClipperLib::PolyNode* hole : outer.Childs)
    for (const ClipperLib::PolyNode* island : hole->Childs) split_node(*island, g, s);
}

Split split_tree(const ClipperLib::PolyTree& tree, const Grid& g) {
  Split s;
  for (const ClipperLib::PolyNode* outer : tree.Childs) split_node(*outer, g, s);
  return s;
}

/// The closing of the footprint `tree` by `delta` grid units, united with `base` so that nothing of
/// the footprint is lost to the offsets' rounding.
void closing(const ClipperLib::PolyTree& tree, const Paths& base, double delta, ClipperLib::PolyTree& out) {
  Paths rings;
  ClipperLib::PolyTreeToPaths(tree, rings);
  // A large miter limit keeps sharp corners sharp: growing then shrinking restores them.
  ClipperLib::ClipperOffset grow(1e6);
  grow.AddPaths(rings, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
  Paths grown;
  grow.Execute(grown, delta);
  ClipperLib::ClipperOffset shrink(1e6);
  shrink.AddPaths(grown, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
  Paths closed;
  shrink.Execute(closed, -delta);
  closed.insert(closed.end(), base.begin(), base.end());
  unite(closed, out);
}

}  // namespace

std::vector<Region> union_of_triangles(std::span<const Triangle> triangles) {
  const double m = max_abs_coordinate(triangles);
  if (!(m > 0.0)) return {};
  const Grid g = grid_for(m, 29);
  const Paths paths = grid_triangles(triangles, g);
  if (paths.empty()) return {};
  ClipperLib::PolyTree tree;
  unite(paths, tree);
  std::vector<Region> out;
  for (const ClipperLib::PolyNode* outer : tree.Childs) collect(*outer, g, out);
  return out;
}

std::vector<Polygon> cut_into_simple_polygons(std::span<const Region> regions) {
  std::vector<Polygon> out;
  for (const Region& r : regions) {
    // One bit finer than the union's grid: the region's vertices stay exact, and a hole at least one
    // unit of that grid wide is at least two units wide here, so its middle is a grid line strictly
    // inside it.
    const Grid g = grid_for(max_abs_coordinate(r.outer), 30);
    Paths region{to_path(r.outer, g)};
    for (const Polygon& h : r.holes) region.push_back(to_path(h, g));
    // The holes: Clipper's hole rings, and the clockwise loops of an outer ring that touches itself
    // round a hole (a keyhole) instead of reporting it as a hole ring.
    Paths holes(region.begin() + 1, region.end());
    Paths lobes;
    for (Path& loop : simple_loops(region.front())) (doubled_area(loop) < 0 ? holes : lobes).push_back(std::move(loop));
    if (holes.empty()) {
      for (const Path& lobe : lobes) out.push_back(to_polygon(lobe, g));
      continue;
    }
    cInt xlo = region.front().front().X, xhi = xlo, ylo = region.front().front().Y, yhi = ylo;
    for (const IntPoint& p : region.front()) {
      xlo = std::min(xlo, p.X), xhi = std::max(xhi, p.X);
      ylo = std::min(ylo, p.Y), yhi = std::max(yhi, p.Y);
    }
    std::vector<cInt> cuts;
    for (const Path& h : holes) {
      const auto [lo, hi] = std::minmax_element(h.begin(), h.end(), [](const IntPoint& a, const IntPoint& b) { return a.X < b.X; });
      cuts.push_back(lo->X + (hi->X - lo->X) / 2);
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    cInt x0 = xlo - 1;
    for (const cInt c : cuts) {
      cut_slab(region, x0, c, ylo - 1, yhi + 1, g, out);
      x0 = c;
    }
    cut_slab(region, x0, xhi + 1, ylo - 1, yhi + 1, g, out);
  }
  return out;
}

SinglePolygon single_polygon(std::span<const Triangle> triangles, double max_gap) {
  SinglePolygon out;
  const double m = max_abs_coordinate(triangles);
  if (!(m > 0.0)) return out;
  const Grid g = grid_for(m, 29);
  const Paths base = grid_triangles(triangles, g);
  if (base.empty()) return out;
  ClipperLib::PolyTree tree;
  unite(base, tree);
  Split s = split_tree(tree, g);
  out.pieces = s.polygons.size();
  out.holes = s.holes;
  if (out.pieces == 1 && out.holes == 0) {
    out.polygon = std::move(s.polygons.front());
    return out;
  }
  for (int k = 16; k >= 0 && max_gap > 0.0; --k) {
    const double gap = std::ldexp(max_gap, -k);
    ClipperLib::PolyTree closed;
    // A whole number of grid units: axis-parallel edges then grow and shrink back exactly.
    closing(tree, base, std::round(0.5 * g.to_int_length(gap)), closed);
    Split c = split_tree(closed, g);
    if (c.polygons.size() == 1 && c.holes == 0) {
      out.polygon = std::move(c.polygons.front());
      out.closed_gap = gap;
      return out;
    }
  }
  return out;
}

}  // namespace tightfit::import_detail
