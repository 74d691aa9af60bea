// The overlapping free-space cover (paper section 4.1): the vertical and the horizontal trapezoidal
// decomposition of free space, each merged into larger convex regions, point location on them, and
// their self-check.
//
// The decomposition itself is the slab sweep in detail/cover_sweep.hpp; the merging is
// detail/cover_merge.hpp (adjacent regions of one family sharing a whole artificial edge, while the
// union stays convex, thinnest first).  The horizontal family is the
// same sweep run on the scene rotated by -90 degrees, (x, y) -> (y, -x): a rotation keeps rings
// counter-clockwise and is exact in floating point (a swap and a negation), so the two families are
// built by literally the same code.
#include "tightfit/cover.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "detail/cover_merge.hpp"
#include "detail/cover_sweep.hpp"
#include "detail/stop_poll.hpp"

namespace tightfit {

// scene_to_json lives in src/scene.cpp.  A weak reference lets the cover's error messages use it when it
// is linked in, without making the cover depend on the scene parser being built (and a static archive
// does not pull scene.o in for a weak reference alone -- hence the fallback below).
#if defined(__GNUC__) && !defined(_WIN32)
[[gnu::weak]] nlohmann::json scene_to_json(const Scene& scene);
#endif

namespace {

constexpr double kRelEps = 1e-12;        ///< geometric tolerance, relative to the scene diameter
// Largest query tol served by the grid, relative to the scene diameter.  The planner asks with 1e-9 of
// the robot diameter; slivers grow by tol / sin(apex / 2) at needle tips, so generosity here costs.
constexpr double kRelLocateTol = 1e-8;
constexpr double kRelCheckTol = 1e-9;    ///< "on an edge" tolerance of the self-check, relative
constexpr std::size_t kMaxGridCells = std::size_t{1} << 20;

Vec2 to_horizontal_frame(Vec2 p) { return {p.y, -p.x}; }
// + 0.0 turns the -0.0 of negating a zero into +0.0, so that printed reproducers stay clean.
Vec2 from_horizontal_frame(Vec2 q) { return {-q.y + 0.0, q.x}; }

/// The scene's polygons in the contract's JSON shape, 17 significant digits, for reproducers.
std::string scene_json_fallback(const Scene& scene) {
  std::ostringstream os;
  os.precision(17);
  const auto ring = [&](const Polygon& p) {
    os << '[';
    for (std::size_t i = 0; i < p.size(); ++i) os << (i ? "," : "") << '[' << p[i].x << ',' << p[i].y << ']';
    os << ']';
  };
  os << "{\"name\":\"" << scene.name << "\",\"robot\":";
  ring(scene.robot);
  os << ",\"obstacles\":[";
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    if (i) os << ',';
    ring(scene.obstacles[i]);
  }
  os << "],\"boundary\":";
  ring(scene.boundary);
  os << ",\"start\":[" << scene.start.x << ',' << scene.start.y << ',' << scene.start.theta << "],\"goal\":["
     << scene.goal.x << ',' << scene.goal.y << ',' << scene.goal.theta << "]}";
  return os.str();
}

nlohmann::json scene_json(const Scene& scene) {
#if defined(__GNUC__) && !defined(_WIN32)
  if (&scene_to_json != nullptr) return scene_to_json(scene);
#endif
  // The fallback's text is valid JSON unless the name holds a quote or a backslash: then null.
  nlohmann::json j = nlohmann::json::parse(scene_json_fallback(scene), nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? nlohmann::json() : j;
}

HalfPlane supporting_half_plane(Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len = norm(d);
  const Vec2 n{d.y / len, -d.x / len};  // outward for a counter-clockwise ring
  return {n, -dot(n, a)};
}

/// One sweep trapezoid in world coordinates, with the artificial pieces of its walls.
detail::MergePolygon trapezoid_polygon(const detail::SweepTrapezoid& t, Region::Family family) {
  const auto to_world = [&](Vec2 q) { return family == Region::Family::vertical ? q : from_horizontal_frame(q); };
  // Counter-clockwise in the sweep frame: bottom (0), right wall (1), top (2), left wall (3); each
  // corner with the artificial pieces of the edge leaving it.
  detail::MergePolygon r;
  r.vertices.reserve(4);
  r.artificial.reserve(4);
  r.vertices.push_back(to_world({t.x0, t.yb0}));
  r.artificial.emplace_back();
  r.vertices.push_back(to_world({t.x1, t.yb1}));
  auto& right = r.artificial.emplace_back();
  right.reserve(t.right_artificial.size());
  for (auto [lo, hi] : t.right_artificial) right.emplace_back(to_world({t.x1, lo}), to_world({t.x1, hi}));
  if (t.yt1 != t.yb1) {  // else the right wall is a point
    r.vertices.push_back(to_world({t.x1, t.yt1}));
    r.artificial.emplace_back();
  }
  if (t.yt0 != t.yb0) {
    r.vertices.push_back(to_world({t.x0, t.yt0}));
    auto& left = r.artificial.emplace_back();
    left.reserve(t.left_artificial.size());
    for (auto [lo, hi] : t.left_artificial) left.emplace_back(to_world({t.x0, hi}), to_world({t.x0, lo}));
  }
  return r;
}

/// A convex polygon with its artificial pieces as a Region: half-planes and box.
Region make_region(detail::MergePolygon&& p, Region::Family family) {
  Region r;
  r.family = family;
  r.vertices = std::move(p.vertices);
  r.artificial = std::move(p.artificial);
  r.edges.reserve(r.vertices.size());
  for (std::size_t i = 0; i < r.vertices.size(); ++i)
    r.edges.push_back(supporting_half_plane(r.vertices[i], r.vertices[(i + 1) % r.vertices.size()]));
  r.box = bounding_box(r.vertices);
  return r;
}

/// One family's regions: the sweep's trapezoids, merged into larger convex regions when asked.
void add_family(const detail::SweepResult& sweep, Region::Family family, const CoverOptions& options, double eps,
                std::vector<Region>& out, detail::StopPoll& poll) {
  std::vector<detail::MergePolygon> polys;
  polys.reserve(sweep.trapezoids.size());
  for (const detail::SweepTrapezoid& t : sweep.trapezoids) {
    poll.tick();
    polys.push_back(trapezoid_polygon(t, family));
  }
  poll.now();
  if (options.merge_convex)
    polys = detail::merge_convex(std::move(polys), eps, static_cast<std::size_t>(std::max(options.max_region_vertices, 0)),
                                 &poll);
  for (detail::MergePolygon& p : polys) {
    poll.tick();
    out.push_back(make_region(std::move(p), family));
  }
}

/// Vertices of { p : every edge evaluates <= t }, the region grown outwards by t.  Each vertex moves
/// along the miter direction (n1 + n2) / (1 + n1.n2); at a needle tip (n1 ~ -n2) that is unbounded:
/// returns false.
bool offset_vertices(const Region& r, double t, Polygon& out) {
  out.clear();
  const std::size_t n = r.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 n1 = r.edges[(i + n - 1) % n].normal, n2 = r.edges[i].normal;
    const double denom = 1.0 + dot(n1, n2);
    if (denom < 1e-300) return false;
    out.push_back(r.vertices[i] + (t / denom) * (n1 + n2));
  }
  return true;
}

/// x-extent of a convex polygon within the horizontal band y0 <= y <= y1; false if they do not meet.
bool band_extent(const Polygon& q, double y0, double y1, double& xmin, double& xmax) {
  xmin = INFINITY, xmax = -INFINITY;
  const std::size_t n = q.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = q[i], b = q[(i + 1) % n];
    if (a.y >= y0 && a.y <= y1) xmin = std::fmin(xmin, a.x), xmax = std::fmax(xmax, a.x);
    for (double y : {y0, y1})
      if ((a.y < y) != (b.y < y)) {
        const double x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
        xmin = std::fmin(xmin, x), xmax = std::fmax(xmax, x);
      }
  }
  return xmin <= xmax;
}

/// Closures of two convex regions intersect (within eps): no edge of either separates them.
bool convex_closures_meet(const Region& a, const Region& b, double eps) {
  const auto separated_by = [eps](const Region& p, const Region& q) {
    for (const HalfPlane& h : p.edges) {
      double m = INFINITY;
      for (const Vec2& v : q.vertices) m = std::fmin(m, h.eval(v));
      if (m > eps) return true;
    }
    return false;
  };
  return !separated_by(a, b) && !separated_by(b, a);
}

bool boxes_meet(const Box& a, const Box& b, double eps) {
  return a.lo.x <= b.hi.x + eps && b.lo.x <= a.hi.x + eps && a.lo.y <= b.hi.y + eps && b.lo.y <= a.hi.y + eps;
}

/// Point classification against the scene's polygons for the self-check, independent of the sweep on
/// purpose: the +x ray-crossing rule per polygon, and "on the polygon" within tol.
///
/// A ray to +x crosses every polygon edge to the right of the point -- O(m) per query for a row of m
/// long vertical bars, which made the self-check quadratic.  So the box is cut into a uniform grid of
/// about m cells; each cell lists the edges meeting it (grown by tol) and the polygons containing its
/// lower-left corner c (computed once per grid row by a sweep along the row's bottom line).  For a
/// query p in the cell, parity(p) = parity(c) XOR the number of boundary crossings along a path from
/// p down to the row line and along it to c -- a path inside the cell, so only the cell's edges can
/// cross it (Jordan).  The half-open ray rule is exact for the points p and c shifted by
/// infinitesimals (d', d), 0 < d << d'; the path is tested for those shifted points too, so ties
/// (edges through p, through c or along the row line) are decided consistently, and the same
/// expression for a crossing's x serves corners and queries, so the two agree to the bit.
class PointClassifier {
 public:
  /// `poll` is ticked per row band of an edge: with many small obstacles these are millions.
  PointClassifier(const std::vector<Polygon>& polys, const Box& box, double tol, detail::StopPoll& poll)
      : polys_(polys), tol_(tol) {
    std::size_t m = 0;
    for (const Polygon& p : polys) m += p.size();
    lo_ = box.lo - Vec2{2 * tol, 2 * tol};
    const Vec2 hi = box.hi + Vec2{2 * tol, 2 * tol};
    const double w = std::fmax(hi.x - lo_.x, 1e-300), h = std::fmax(hi.y - lo_.y, 1e-300);
    const double cells = static_cast<double>(std::clamp<std::size_t>(m, 1, 1u << 20));
    nx_ = std::clamp(static_cast<int>(std::lround(std::sqrt(cells * w / h))), 1, 1 << 20);
    ny_ = std::clamp(static_cast<int>(std::lround(cells / nx_)), 1, 1 << 20);
    cw_ = w / nx_, ch_ = h / ny_;
    // Edges per cell (CSR): for each row band, the x-extent of the edge clipped to the band.
    std::vector<std::pair<int, StripEdge>> filed;  // (cell, edge)
    for (std::size_t pi = 0; pi < polys.size(); ++pi)
      for (std::size_t i = 0; i < polys[pi].size(); ++i) {
        const Vec2 a = polys[pi][i], b = polys[pi][(i + 1) % polys[pi].size()];
        const StripEdge e{a, b, static_cast<int>(pi)};
        const int r0 = row(std::fmin(a.y, b.y) - tol), r1 = row(std::fmax(a.y, b.y) + tol);
        for (int r = r0; r <= r1; ++r) {
          const double y0 = lo_.y + r * ch_ - tol, y1 = lo_.y + (r + 1) * ch_ + tol;
          double xmin = std::fmin(a.x, b.x), xmax = std::fmax(a.x, b.x);
          if (a.y != b.y) {  // clip to the band
            const auto x_at = [&](double y) { return a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y); };
            const double ya = std::clamp(y0, std::fmin(a.y, b.y), std::fmax(a.y, b.y));
            const double yb = std::clamp(y1, std::fmin(a.y, b.y), std::fmax(a.y, b.y));
            xmin = std::fmin(x_at(ya), x_at(yb)), xmax = std::fmax(x_at(ya), x_at(yb));
          }
          const int c0 = col(xmin - tol - 1e-7 * cw_), c1 = col(xmax + tol + 1e-7 * cw_);
          poll.tick();
          for (int c = c0; c <= c1; ++c) filed.push_back({r * nx_ + c, e});
        }
      }
    poll.now();
    // Grouped by cell in filing order (a counting sort: stable, linear).
    cell_start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
    for (const auto& [c, e] : filed) ++cell_start_[static_cast<std::size_t>(c) + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    cell_edges_.resize(filed.size());
    {
      std::vector<std::size_t> at(cell_start_.begin(), cell_start_.end() - 1);
      for (const auto& [c, e] : filed) cell_edges_[at[static_cast<std::size_t>(c)]++] = e;
    }
    poll.now();
    // Polygons containing each cell's lower-left corner: per row line, the edges crossing it from
    // right to left, toggling each polygon's parity.
    corner_start_.assign(cell_start_.size(), 0);
    std::vector<unsigned char> odd(polys.size(), 0);
    std::vector<int> odd_list, where(polys.size(), -1);
    // Row lines each edge crosses (the half-open rule of the ray cast), with the crossing's x.
    std::vector<std::vector<std::pair<double, int>>> row_xs(static_cast<std::size_t>(ny_));
    for (std::size_t pi = 0; pi < polys.size(); ++pi)
      for (std::size_t i = 0; i < polys[pi].size(); ++i) {
        const Vec2 a = polys[pi][i], b = polys[pi][(i + 1) % polys[pi].size()];
        const int r0 = std::max(row(std::fmin(a.y, b.y)) - 1, 0), r1 = std::min(row(std::fmax(a.y, b.y)) + 1, ny_ - 1);
        for (int r = r0; r <= r1; ++r) {
          poll.tick();
          const double y = corner_y(r);
          if ((a.y > y) != (b.y > y)) row_xs[static_cast<std::size_t>(r)].push_back({crossing_x(a, b, y), static_cast<int>(pi)});
        }
      }
    std::vector<std::vector<int>> corner_sets(static_cast<std::size_t>(nx_));
    for (int r = 0; r < ny_; ++r) {
      std::vector<std::pair<double, int>>& xs = row_xs[static_cast<std::size_t>(r)];
      std::sort(xs.begin(), xs.end());
      odd_list.clear();
      std::size_t j = xs.size();
      for (int c = nx_ - 1; c >= 0; --c) {
        poll.tick();
        const double x = corner_x(c);
        while (j > 0 && xs[j - 1].first > x) {  // crossings of the ray from the corner: x > corner
          const int pi = xs[--j].second;
          auto& o = odd[static_cast<std::size_t>(pi)];
          o ^= 1;
          if (o) {
            where[static_cast<std::size_t>(pi)] = static_cast<int>(odd_list.size());
            odd_list.push_back(pi);
          } else {
            const int at = where[static_cast<std::size_t>(pi)];
            where[static_cast<std::size_t>(odd_list.back())] = at;
            odd_list[static_cast<std::size_t>(at)] = odd_list.back();
            odd_list.pop_back();
          }
        }
        corner_sets[static_cast<std::size_t>(c)] = odd_list;
      }
      for (int pi : odd_list) odd[static_cast<std::size_t>(pi)] = 0;
      for (int c = 0; c < nx_; ++c) {
        poll.tick();
        const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(c);
        corner_polys_.insert(corner_polys_.end(), corner_sets[static_cast<std::size_t>(c)].begin(),
                             corner_sets[static_cast<std::size_t>(c)].end());
        corner_start_[cell + 1] = corner_polys_.size();
      }
    }
    parity_.assign(polys.size(), 0);
    near_.assign(polys.size(), 0);
    seen_.assign(polys.size(), 0);
  }

  /// Empty when p is free (inside or on the boundary polygon 0, inside no other polygon); else why not.
  std::string why_not_free(Vec2 p) {
    const int c = col(p.x), r = row(p.y);
    const bool in_grid = p.x >= lo_.x && p.x <= lo_.x + nx_ * cw_ && p.y >= lo_.y && p.y <= lo_.y + ny_ * ch_;
    if (!in_grid || polys_.empty()) return "outside the boundary";
    const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(c);
    touched_.clear();
    const auto touch = [&](int pi) {
      if (!seen_[static_cast<std::size_t>(pi)]) seen_[static_cast<std::size_t>(pi)] = 1, touched_.push_back(pi);
    };
    for (std::size_t k = corner_start_[cell]; k < corner_start_[cell + 1]; ++k) {
      touch(corner_polys_[k]);
      parity_[static_cast<std::size_t>(corner_polys_[k])] ^= 1;
    }
    const double cx = corner_x(c), cy = corner_y(r);
    for (std::size_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const StripEdge& e = cell_edges_[k];
      const auto pi = static_cast<std::size_t>(e.poly);
      touch(e.poly);
      if (point_segment_distance(p, e.a, e.b) <= tol_) near_[pi] = 1;
      if (crosses_path(e, p, cx, cy)) parity_[pi] ^= 1;
    }
    std::string why;
    if (!parity_[0] && !near_[0]) why = "outside the boundary";
    for (int pi : touched_) {
      const auto i = static_cast<std::size_t>(pi);
      if (pi != 0 && parity_[i] && !near_[i] && why.empty()) why = "inside obstacle " + std::to_string(pi - 1);
      parity_[i] = near_[i] = seen_[i] = 0;
    }
    parity_[0] = near_[0] = seen_[0] = 0;
    return why;
  }

 private:
  struct StripEdge {
    Vec2 a, b;
    int poly;
  };
  /// x where edge a-b crosses the line at y; one expression for corners and queries (see above).
  /// Clamped to the edge's x-extent: rounding may land an ulp beyond its far end, and crosses_path
  /// relies on a crossing left of p.x meaning the edge reaches left of p.x.
  static double crossing_x(Vec2 a, Vec2 b, double y) {
    return std::clamp(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y), std::fmin(a.x, b.x), std::fmax(a.x, b.x));
  }
  /// Whether edge e crosses the path from p' down to the row line and along it to the corner c', with
  /// p' = p + (d', d) and c' = c + (d', d) for infinitesimals 0 < d << d': the points whose ray
  /// parities are what the half-open rule computes for p and c.  Ties are decided by that perturbation.
  /// Where the edge meets the vertical leg's lower end is decided from the row crossing already computed,
  /// not from a second division: two roundings of one crossing (an edge through the point straight below
  /// p, or a nearly vertical edge) once disagreed and counted it on both legs or on neither.
  static bool crosses_path(const StripEdge& e, Vec2 p, double cx, double cy) {
    const Vec2 a = e.a, b = e.b;
    const bool rising = (b.y - a.y) * (b.x - a.x) > 0;
    bool on_row = false;     // crosses the row line (height cy + d) at x in (cx, p.x']
    bool above_row = false;  // at x = p.x' the edge is above the row line
    if ((a.y > cy) != (b.y > cy)) {
      const double x = crossing_x(a, b, cy);
      on_row = x > cx && x <= p.x;
      above_row = x <= p.x ? rising : !rising;  // x == p.x: p.x' = p.x + d' lies right of the crossing
    } else {
      above_row = a.y > cy;  // the whole edge lies on one side of the row line
    }
    return on_row != (above_row && crosses_vertical_below(a, b, p));
  }
  /// Edge a-b, known to lie above the row line at x = p.x + d', crosses that vertical below p.y + d.
  static bool crosses_vertical_below(Vec2 a, Vec2 b, Vec2 p) {
    if ((a.x > p.x) == (b.x > p.x)) return false;
    const double y = a.y + (p.x - a.x) * (b.y - a.y) / (b.x - a.x);
    const bool rising = (b.y - a.y) * (b.x - a.x) > 0;  // at height y + slope d'
    return y < p.y || (y == p.y && !rising);
  }
  int col(double x) const {
    return static_cast<int>(std::clamp(std::floor((x - lo_.x) / cw_), 0.0, static_cast<double>(nx_ - 1)));
  }
  int row(double y) const {
    return static_cast<int>(std::clamp(std::floor((y - lo_.y) / ch_), 0.0, static_cast<double>(ny_ - 1)));
  }
  double corner_x(int c) const { return lo_.x + c * cw_; }
  double corner_y(int r) const { return lo_.y + r * ch_; }
  const std::vector<Polygon>& polys_;
  double tol_;
  Vec2 lo_;
  int nx_ = 1, ny_ = 1;
  double cw_ = 1, ch_ = 1;
  std::vector<std::size_t> cell_start_, corner_start_;
  std::vector<StripEdge> cell_edges_;
  std::vector<int> corner_polys_;
  std::vector<unsigned char> parity_, near_, seen_;
  std::vector<int> touched_;
};

std::vector<Polygon> scene_polygons(const Scene& scene) {
  std::vector<Polygon> polys;
  polys.reserve(scene.obstacles.size() + 1);
  polys.push_back(scene.boundary);
  for (const Polygon& o : scene.obstacles) polys.push_back(o);
  return polys;
}

Box scene_box(const std::vector<Polygon>& polys) {
  Box b;
  for (const Polygon& p : polys)
    for (const Vec2& v : p) b.add(v);
  if (b.empty()) b.add({0, 0});
  return b;
}

double box_diameter(const Box& b) {
  const double d = norm(b.hi - b.lo);
  return d > 0 ? d : 1.0;
}

}  // namespace

FreeSpaceCover::FreeSpaceCover(const Scene& scene, const CoverOptions& options) {
  if (scene.boundary.size() < 3)
    throw std::invalid_argument("FreeSpaceCover: the scene has no boundary polygon (run parse_scene first)");
  const std::vector<Polygon> polys = scene_polygons(scene);
  const Box box = scene_box(polys);
  const double diameter = box_diameter(box);
  eps_ = kRelEps * diameter;
  locate_tol_ = kRelLocateTol * diameter;

  // Polled between and within the stages below; each stage is a fraction of a second even for 40,000
  // obstacle vertices, but together they take seconds (examples/scenes is far smaller: about 1 ms).
  detail::StopPoll poll(options.termination);
  poll.now();

  // Vertical family.
  const detail::SweepResult vertical = detail::sweep_trapezoids(polys, eps_, &poll);
  add_family(vertical, Region::Family::vertical, options, eps_, regions_, poll);
  // Horizontal family: the same sweep on the rotated scene.
  std::vector<Polygon> rotated = polys;
  for (Polygon& p : rotated)
    for (Vec2& v : p) v = to_horizontal_frame(v);
  const detail::SweepResult horizontal = detail::sweep_trapezoids(rotated, eps_, &poll, &vertical);
  add_family(horizontal, Region::Family::horizontal, options, eps_, regions_, poll);
  poll.now();

  // Vertices of the forbidden set's boundary (section 6 contacts): input vertices and crossings.
  for (const Polygon& p : polys) obstacle_vertices_.insert(obstacle_vertices_.end(), p.begin(), p.end());
  obstacle_vertices_.insert(obstacle_vertices_.end(), vertical.crossings.begin(), vertical.crossings.end());
  std::sort(obstacle_vertices_.begin(), obstacle_vertices_.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  obstacle_vertices_.erase(std::unique(obstacle_vertices_.begin(), obstacle_vertices_.end()), obstacle_vertices_.end());

  poll.now();
  walls_.resize(regions_.size());
  for (std::size_t r = 0; r < regions_.size(); ++r) {
    poll.tick();
    const Region& reg = regions_[r];
    for (std::size_t i = 0; i < reg.vertices.size(); ++i) {
      if (reg.artificial[i].empty()) continue;
      const Vec2 a = reg.vertices[i], b = reg.vertices[(i + 1) % reg.vertices.size()];
      ArtificialWall w{a, (1.0 / norm(b - a)) * (b - a), {}};
      for (const auto& [p, q] : reg.artificial[i]) {
        const double s0 = dot(p - a, w.dir), s1 = dot(q - a, w.dir);
        w.spans.emplace_back(std::fmin(s0, s1), std::fmax(s0, s1));
      }
      std::sort(w.spans.begin(), w.spans.end());
      walls_[r].push_back(std::move(w));
    }
  }
  poll.now();
  build_grid(poll);
  build_vertex_grid();
  poll.now();
  check_invariants(scene, options.termination);
}

void FreeSpaceCover::build_vertex_grid() {
  vertex_box_ = Box{};
  for (const Vec2& v : obstacle_vertices_) vertex_box_.add(v);
  if (vertex_box_.empty()) vertex_box_.add({0, 0});
  const double w = std::fmax(vertex_box_.hi.x - vertex_box_.lo.x, eps_), h = std::fmax(vertex_box_.hi.y - vertex_box_.lo.y, eps_);
  const double cells = static_cast<double>(std::clamp<std::size_t>(obstacle_vertices_.size(), 1, kMaxGridCells));
  vertex_nx_ = std::clamp(static_cast<int>(std::lround(std::sqrt(cells * w / h))), 1, static_cast<int>(kMaxGridCells));
  vertex_ny_ = std::clamp(static_cast<int>(std::lround(cells / vertex_nx_)), 1, static_cast<int>(kMaxGridCells));
  const auto cell_of = [&](Vec2 v) {
    const int ix = static_cast<int>(std::clamp(std::floor((v.x - vertex_box_.lo.x) / w * vertex_nx_), 0.0, vertex_nx_ - 1.0));
    const int iy = static_cast<int>(std::clamp(std::floor((v.y - vertex_box_.lo.y) / h * vertex_ny_), 0.0, vertex_ny_ - 1.0));
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(vertex_nx_) + static_cast<std::size_t>(ix);
  };
  vertex_cell_start_.assign(static_cast<std::size_t>(vertex_nx_) * static_cast<std::size_t>(vertex_ny_) + 1, 0);
  for (const Vec2& v : obstacle_vertices_) ++vertex_cell_start_[cell_of(v) + 1];
  for (std::size_t c = 1; c < vertex_cell_start_.size(); ++c) vertex_cell_start_[c] += vertex_cell_start_[c - 1];
  vertex_cell_items_.assign(obstacle_vertices_.size(), 0);
  std::vector<int> fill(vertex_cell_start_.begin(), vertex_cell_start_.end() - 1);
  for (std::size_t i = 0; i < obstacle_vertices_.size(); ++i)
    vertex_cell_items_[static_cast<std::size_t>(fill[cell_of(obstacle_vertices_[i])]++)] = static_cast<int>(i);
}

void FreeSpaceCover::obstacle_vertices_in(const Box& box, std::vector<int>& out) const {
  out.clear();
  if (box.empty() || obstacle_vertices_.empty()) return;
  const double w = std::fmax(vertex_box_.hi.x - vertex_box_.lo.x, eps_), h = std::fmax(vertex_box_.hi.y - vertex_box_.lo.y, eps_);
  // The same monotone formula as build_vertex_grid, so every vertex in the box is in a visited cell.
  const auto index = [](double v, double lo, double extent, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / extent * n), 0.0, n - 1.0));
  };
  if (box.hi.x < vertex_box_.lo.x || box.lo.x > vertex_box_.hi.x || box.hi.y < vertex_box_.lo.y || box.lo.y > vertex_box_.hi.y) return;
  const int x0 = index(box.lo.x, vertex_box_.lo.x, w, vertex_nx_), x1 = index(box.hi.x, vertex_box_.lo.x, w, vertex_nx_);
  const int y0 = index(box.lo.y, vertex_box_.lo.y, h, vertex_ny_), y1 = index(box.hi.y, vertex_box_.lo.y, h, vertex_ny_);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(vertex_nx_) + static_cast<std::size_t>(ix);
      for (int k = vertex_cell_start_[c]; k < vertex_cell_start_[c + 1]; ++k) {
        const int i = vertex_cell_items_[static_cast<std::size_t>(k)];
        const Vec2 v = obstacle_vertices_[static_cast<std::size_t>(i)];
        if (v.x >= box.lo.x && v.x <= box.hi.x && v.y >= box.lo.y && v.y <= box.hi.y) out.push_back(i);
      }
    }
  std::sort(out.begin(), out.end());
}

void FreeSpaceCover::build_grid(detail::StopPoll& poll) {
  grid_box_ = Box{};
  for (const Region& r : regions_) {
    grid_box_.add(r.box.lo);
    grid_box_.add(r.box.hi);
  }
  if (grid_box_.empty()) {
    grid_box_.add({0, 0});
    grid_nx_ = grid_ny_ = 1;
    grid_start_.assign(2, 0);
    grid_items_.clear();
    return;
  }
  // A margin well beyond locate_tol_ keeps ordinary regions' offset boxes inside the grid; only
  // needle-tipped slivers leave it and go to always_check_.
  const double margin = 1e3 * locate_tol_ + eps_;
  grid_box_.lo = grid_box_.lo - Vec2{margin, margin};
  grid_box_.hi = grid_box_.hi + Vec2{margin, margin};
  const double w = grid_box_.hi.x - grid_box_.lo.x, h = grid_box_.hi.y - grid_box_.lo.y;
  const std::size_t cells = std::clamp<std::size_t>(4 * regions_.size(), 1, kMaxGridCells);
  grid_nx_ = std::clamp(static_cast<int>(std::lround(std::sqrt(static_cast<double>(cells) * w / h))), 1,
                        static_cast<int>(cells));
  grid_ny_ = std::max(1, static_cast<int>(cells) / grid_nx_);
  const std::size_t grid_cells = static_cast<std::size_t>(grid_nx_) * static_cast<std::size_t>(grid_ny_);
  always_check_.clear();
  const auto index = [&](double v, double lo, double extent, int n) {
    const double f = std::floor((v - lo) / extent * n);
    return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(n - 1)));
  };
  // Each region is filed in the cells its offset polygon meets -- row by row, not by bounding box: the
  // box of a long strip tilted by a degree is far larger than the strip, and box filing crowded every
  // cell with such strips.  Bands are widened by a hair so rounding of the band edges cannot lose a
  // cell that grid_cell() would pick.
  const double cw = w / grid_nx_, ch = h / grid_ny_;
  const double hair = 1e-7 * std::fmin(cw, ch) + eps_;
  Polygon q;
  std::vector<std::pair<int, int>> filed;  // (cell, region), regions ascending
  for (std::size_t ri = 0; ri < regions_.size(); ++ri) {
    poll.tick();
    const bool bounded = offset_vertices(regions_[ri], locate_tol_, q);
    const Box b = bounded ? bounding_box(q) : Box{};
    if (!bounded || !(b.lo.x >= grid_box_.lo.x && b.lo.y >= grid_box_.lo.y && b.hi.x <= grid_box_.hi.x &&
                      b.hi.y <= grid_box_.hi.y)) {
      always_check_.push_back(static_cast<int>(ri));
      continue;
    }
    const int y0 = index(b.lo.y - hair, grid_box_.lo.y, h, grid_ny_), y1 = index(b.hi.y + hair, grid_box_.lo.y, h, grid_ny_);
    for (int iy = y0; iy <= y1; ++iy) {
      double xmin, xmax;
      const double band_lo = grid_box_.lo.y + iy * ch - hair, band_hi = grid_box_.lo.y + (iy + 1) * ch + hair;
      if (!band_extent(q, band_lo, band_hi, xmin, xmax)) continue;
      const int x0 = index(xmin - hair, grid_box_.lo.x, w, grid_nx_), x1 = index(xmax + hair, grid_box_.lo.x, w, grid_nx_);
      for (int ix = x0; ix <= x1; ++ix) filed.emplace_back(iy * grid_nx_ + ix, static_cast<int>(ri));
    }
  }
  // Cell lists in one array (a vector per cell cost a third of the grid in allocations), each list
  // ascending by region, as filed.
  poll.now();
  grid_start_.assign(grid_cells + 1, 0);
  for (const auto& [c, r] : filed) ++grid_start_[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 1; c < grid_start_.size(); ++c) grid_start_[c] += grid_start_[c - 1];
  grid_items_.resize(filed.size());
  std::vector<int> at(grid_start_.begin(), grid_start_.end() - 1);
  for (const auto& [c, r] : filed) grid_items_[static_cast<std::size_t>(at[static_cast<std::size_t>(c)]++)] = r;
}

std::span<const int> FreeSpaceCover::grid_regions(int cell) const {
  const auto c = static_cast<std::size_t>(cell);
  return {grid_items_.data() + grid_start_[c], static_cast<std::size_t>(grid_start_[c + 1] - grid_start_[c])};
}

int FreeSpaceCover::grid_cell(Vec2 p) const {
  if (!(p.x >= grid_box_.lo.x && p.x <= grid_box_.hi.x && p.y >= grid_box_.lo.y && p.y <= grid_box_.hi.y)) return -1;
  // The same monotone formula as build_grid: a point inside a filed box lands in one of its cells.
  const double w = grid_box_.hi.x - grid_box_.lo.x, h = grid_box_.hi.y - grid_box_.lo.y;
  const int ix = static_cast<int>(std::clamp(std::floor((p.x - grid_box_.lo.x) / w * grid_nx_), 0.0, grid_nx_ - 1.0));
  const int iy = static_cast<int>(std::clamp(std::floor((p.y - grid_box_.lo.y) / h * grid_ny_), 0.0, grid_ny_ - 1.0));
  return iy * grid_nx_ + ix;
}

const std::vector<int>& FreeSpaceCover::neighbors(int r) const {
  std::call_once(neighbors_.once, [this] { neighbors_.lists = build_neighbors(); });
  return neighbors_.lists[static_cast<std::size_t>(r)];
}

std::vector<std::vector<int>> FreeSpaceCover::build_neighbors() const {
  // Candidates of region a are the regions filed in a's cells (two regions whose closures touch both
  // hold the touching point, so they share that point's cell); a stamp array removes repeats.  Cost:
  // sum over cells of occupancy^2, about O(k) for k regions since filing follows the polygons.
  std::vector<std::vector<int>> cells_of(regions_.size());
  for (std::size_t c = 0; c + 1 < grid_start_.size(); ++c)
    for (int r : grid_regions(static_cast<int>(c))) cells_of[static_cast<std::size_t>(r)].push_back(static_cast<int>(c));
  std::vector<std::vector<int>> neighbors(regions_.size());
  std::vector<int> stamp(regions_.size(), -1);
  const auto try_pair = [&](int a, int b) {
    if (b <= a || stamp[static_cast<std::size_t>(b)] == a) return;
    stamp[static_cast<std::size_t>(b)] = a;
    const Region &ra = regions_[static_cast<std::size_t>(a)], &rb = regions_[static_cast<std::size_t>(b)];
    if (!boxes_meet(ra.box, rb.box, eps_) || !convex_closures_meet(ra, rb, eps_)) return;
    neighbors[static_cast<std::size_t>(a)].push_back(b);
    neighbors[static_cast<std::size_t>(b)].push_back(a);
  };
  std::vector<char> always(regions_.size(), 0);
  for (int a : always_check_) always[static_cast<std::size_t>(a)] = 1;
  for (std::size_t a = 0; a < regions_.size(); ++a) {
    const int ai = static_cast<int>(a);
    if (always[a]) {
      for (std::size_t b = 0; b < regions_.size(); ++b) try_pair(ai, static_cast<int>(b));
      continue;
    }
    for (int c : cells_of[a])
      for (int b : grid_regions(c)) try_pair(ai, b);
    for (int b : always_check_) try_pair(ai, b);
  }
  for (std::vector<int>& n : neighbors) std::sort(n.begin(), n.end());
  return neighbors;
}

bool FreeSpaceCover::contains(int r, Vec2 p, double tol) const {
  for (const HalfPlane& h : regions_[static_cast<std::size_t>(r)].edges)
    if (h.eval(p) > tol) return false;
  return true;
}

void FreeSpaceCover::regions_containing(Vec2 p, double tol, std::vector<int>& out) const {
  out.clear();
  if (tol > locate_tol_) {  // beyond what the grid was filed for: scan everything
    for (std::size_t r = 0; r < regions_.size(); ++r)
      if (contains(static_cast<int>(r), p, tol)) out.push_back(static_cast<int>(r));
    return;
  }
  const int cell = grid_cell(p);
  if (cell >= 0)
    for (int r : grid_regions(cell))
      if (contains(r, p, tol)) out.push_back(r);
  for (int r : always_check_)
    if (contains(r, p, tol)) out.push_back(r);
  std::sort(out.begin(), out.end());
}

double FreeSpaceCover::depth(int r, Vec2 p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const ArtificialWall& w : walls_[static_cast<std::size_t>(r)]) {
    const Vec2 rel = p - w.origin;
    const double s = dot(rel, w.dir), off = std::fabs(cross(w.dir, rel));
    // Spans are sorted and disjoint: the nearest is the last starting at or before s, or the next one.
    const auto it = std::upper_bound(w.spans.begin(), w.spans.end(), s,
                                     [](double v, const std::pair<double, double>& sp) { return v < sp.first; });
    double along = INFINITY;
    if (it != w.spans.end()) along = it->first - s;
    if (it != w.spans.begin()) along = std::fmin(along, std::fmax(0.0, s - std::prev(it)->second));
    d = std::fmin(d, std::hypot(off, along));
  }
  return d;
}

int FreeSpaceCover::deepest_region(Vec2 p, double tol, int hint) const {
  // The hint is not needed: one grid cell already holds every candidate, and ignoring it makes the
  // answer independent of the robot's history (deterministic, equal to the global answer).
  (void)hint;
  int best = -1;
  double best_depth = -1.0;
  const auto consider = [&](int r) {
    if (!contains(r, p, tol)) return;
    const double d = depth(r, p);
    if (d > best_depth || (d == best_depth && r < best)) best = r, best_depth = d;
  };
  if (tol > locate_tol_) {
    for (std::size_t r = 0; r < regions_.size(); ++r) consider(static_cast<int>(r));
    return best;
  }
  const int cell = grid_cell(p);
  if (cell >= 0)
    for (int r : grid_regions(cell)) consider(r);
  for (int r : always_check_) consider(r);
  return best;
}

void FreeSpaceCover::check_invariants(const Scene& scene) const { check_invariants(scene, Termination()); }

void FreeSpaceCover::check_invariants(const Scene& scene, const Termination& termination) const {
  detail::StopPoll poll(termination);
  const std::vector<Polygon> polys = scene_polygons(scene);
  const Box box = scene_box(polys);
  const double diameter = box_diameter(box);
  const auto fail = [&](std::size_t r, const std::string& why) {
    const Region& reg = regions_[r];
    nlohmann::json vertices = nlohmann::json::array();
    for (const Vec2& v : reg.vertices) vertices.push_back({v.x, v.y});
    InternalError::Data data;
    data.scene = scene_json(scene);
    data.detail = {{"check", "FreeSpaceCover::check_invariants"},
                   {"region", r},
                   {"family", reg.family == Region::Family::vertical ? "vertical" : "horizontal"},
                   {"vertices", std::move(vertices)},
                   {"why", why}};
    throw InternalError("FreeSpaceCover invariant failed: region " + std::to_string(r) + ": " + why,
                        std::move(data));
  };
  PointClassifier classify(polys, box, kRelCheckTol * diameter, poll);
  for (std::size_t r = 0; r < regions_.size(); ++r) {
    poll.tick();
    const Region& reg = regions_[r];
    const std::size_t n = reg.vertices.size();
    if (n < 3) fail(r, "fewer than 3 vertices");
    if (reg.edges.size() != n || reg.artificial.size() != n) fail(r, "edges/artificial do not match vertices");
    for (const Vec2& v : reg.vertices)
      if (!std::isfinite(v.x) || !std::isfinite(v.y)) fail(r, "non-finite vertex");
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = reg.vertices[i], b = reg.vertices[(i + 1) % n], c = reg.vertices[(i + 2) % n];
      if (a == b) fail(r, "duplicate vertex");
      if (cross(b - a, c - b) < 0) fail(r, "not convex counter-clockwise");
    }
    if (!(signed_area(reg.vertices) > 0)) fail(r, "zero area");
    Vec2 centroid{0, 0};
    for (const Vec2& v : reg.vertices) centroid = centroid + v;
    centroid = (1.0 / static_cast<double>(n)) * centroid;
    std::string why = classify.why_not_free(centroid);
    for (std::size_t i = 0; i < n && why.empty(); ++i) why = classify.why_not_free(0.5 * (centroid + reg.vertices[i]));
    if (!why.empty()) fail(r, "an interior point is " + why);
  }
}

}  // namespace tightfit
