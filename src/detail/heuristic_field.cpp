// The 2-D cost-to-go field of the search's heuristic; see heuristic_field.hpp.
#include "detail/heuristic_field.hpp"

#include "detail/free_space_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <utility>

namespace tightfit::detail {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

double boundary_distance(const Polygon& poly, Vec2 p) {
  double d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

}  // namespace

InscribedDisc inscribed_disc(const Polygon& polygon, int samples, const Termination& termination) {
  const Box b = bounding_box(polygon);
  InscribedDisc best;
  best.centre = polygon.front();
  StopPoll poll(termination, 1U << 16);
  for (int i = 0; i < samples; ++i)
    for (int j = 0; j < samples; ++j) {
      poll.tick(polygon.size());  // a containment test and a boundary distance, O(n) each
      const Vec2 p{b.lo.x + (i + 0.5) * (b.hi.x - b.lo.x) / samples,
                   b.lo.y + (j + 0.5) * (b.hi.y - b.lo.y) / samples};
      if (point_in_polygon(polygon, p) <= 0) continue;
      const double d = boundary_distance(polygon, p);
      if (d > best.radius) best = {p, d};
    }
  if (best.radius == 0.0) {
    // A polygon too thin for the samples: the midpoint of its first edge's inward side, radius 0.
    best.centre = polygon.front();
  }
  return best;
}

HeuristicGrid build_heuristic_grid(const Scene& scene, const FreeSpaceCover& cover, const InscribedDisc& disc,
                                   const HeuristicFieldOptions& options) {
  HeuristicGrid g;
  g.box = bounding_box(scene.boundary);
  const double w = g.box.hi.x - g.box.lo.x, h = g.box.hi.y - g.box.lo.y;
  g.s = std::max(std::sqrt(w * h / static_cast<double>(std::max(options.max_cells, 16L))), disc.radius / 4.0);
  g.nx = std::max(1, static_cast<int>(std::ceil(w / g.s)));
  g.ny = std::max(1, static_cast<int>(std::ceil(h / g.s)));
  const int nx = g.nx, ny = g.ny;
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  StopPoll poll(options.termination, 4096);

  // 1. Blocked cells: those an edge touches and those wholly forbidden (free_space_grid.hpp).
  const GridFrame grid{g.box.lo, g.s, nx, ny};
  const std::vector<CellClass> cls = classify_cells(scene, cover, grid, poll);
  if (cls.empty()) return g;
  std::vector<char>& blocked = g.blocked;
  blocked.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) blocked[k] = cls[k] != CellClass::free;

  // 2. Cells whose centre is at least `erosion` from every blocked centre.  In units of cells that
  // radius is rho / s - 1.5 <= 2.5 (s >= rho / 4), so only blocked centres at most two rows away can
  // be nearer: per row, the squared distance to the row's nearest blocked cell (a scan each way), and
  // per cell the nearest over the rows within that radius.  Exact integers in doubles, so it decides as a full
  // Euclidean distance transform would, at a fraction of the cost (the two 1-D transforms of
  // Felzenszwalb and Huttenlocher took 9.3 M of the grid's 21 M instructions on OMPL.app's Maze).
  g.erosion = disc.radius - 1.5 * g.s;
  if (g.erosion > 0.0) {
    const double e2 = (g.erosion / g.s) * (g.erosion / g.s);
    const int reach = static_cast<int>(std::sqrt(e2)) + 1;  // every row with dj^2 < e2, and one more
    std::vector<double> row2(n);  // squared distance along the row to its nearest blocked cell
    for (int j = 0; j < ny; ++j) {
      const char* b = &blocked[static_cast<std::size_t>(j) * nx];
      double* r = &row2[static_cast<std::size_t>(j) * nx];
      double last = -INFINITY;
      for (int i = 0; i < nx; ++i) {
        if (b[i]) last = i;
        r[i] = i - last;
      }
      last = INFINITY;
      for (int i = nx - 1; i >= 0; --i) {
        if (b[i]) last = i;
        r[i] = std::min(r[i], last - i);
        r[i] *= r[i];
      }
    }
    g.clear.assign(n, 0);
    std::vector<double> nearest(static_cast<std::size_t>(nx));
    for (int j = 0; j < ny; ++j) {
      const double* r = &row2[static_cast<std::size_t>(j) * nx];
      std::copy_n(r, nx, nearest.begin());
      for (int dj = 1; dj <= reach; ++dj)
        for (const int b : {j - dj, j + dj}) {
          if (b < 0 || b >= ny) continue;
          const double* rb = &row2[static_cast<std::size_t>(b) * nx];
          const double lift = 1.0 * dj * dj;
          for (int i = 0; i < nx; ++i) nearest[static_cast<std::size_t>(i)] = std::min(nearest[static_cast<std::size_t>(i)], rb[i] + lift);
        }
      const char* bl = &blocked[static_cast<std::size_t>(j) * nx];
      char* c = &g.clear[static_cast<std::size_t>(j) * nx];
      for (int i = 0; i < nx; ++i) c[i] = !bl[i] && nearest[static_cast<std::size_t>(i)] >= e2;
    }
    if (poll.expired_tick(n)) return g;
  }
  g.complete = true;
  return g;
}

HeuristicField::HeuristicField(const Scene& scene, const FreeSpaceCover& cover, const InscribedDisc& disc,
                               const Pose& start, const Pose& goal, const HeuristicFieldOptions& options)
    : HeuristicField(build_heuristic_grid(scene, cover, disc, options), disc, start, goal, options) {}

HeuristicField::HeuristicField(const HeuristicGrid& grid, const InscribedDisc& disc, const Pose& start,
                               const Pose& goal, const HeuristicFieldOptions& options)
    : c_(disc.centre), box_(grid.box), s_(grid.s), nx_(grid.nx), ny_(grid.ny) {
  if (!grid.complete) return;
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  const std::vector<char>& blocked = grid.blocked;
  const std::vector<char>& clear = grid.clear;
  const double erosion = grid.erosion;
  StopPoll poll(options.termination, 4096);

  const Vec2 goal_c = place(goal, c_);
  goal_c_ = goal_c;
  const Vec2 start_c = place(start, c_);
  // The search runs on the grid padded by one closed cell on every side, so that a neighbour needs no
  // bounds check (on OMPL.app's Maze the checks were half the field's 14 M instructions).
  const int W = nx_ + 2;
  const std::size_t padded = static_cast<std::size_t>(W) * static_cast<std::size_t>(ny_ + 2);
  const auto pad = [W, this](std::size_t k) {
    return (k / static_cast<std::size_t>(nx_) + 1) * static_cast<std::size_t>(W) + k % static_cast<std::size_t>(nx_) + 1;
  };
  std::vector<char> open(padded);
  std::vector<float> dist(padded);
  auto run = [&](bool eroded) -> bool {
    // Open cells: not blocked and, when eroded, centre at least `erosion` from every blocked centre.
    std::fill(open.begin(), open.end(), 0);
    for (int j = 0; j < ny_; ++j) {
      const std::size_t k = static_cast<std::size_t>(j) * nx_, p = pad(k);
      for (int i = 0; i < nx_; ++i) open[p + i] = eroded ? clear[k + i] : !blocked[k + i];
    }
    std::fill(dist.begin(), dist.end(), kInf);
    dist_.assign(n, kInf);
    const int seed = cell_of(goal_c);
    if (seed < 0) return false;
    // Dial's algorithm: every step costs s or s sqrt 2, so the cells in one bucket of width s cannot
    // improve each other, and three buckets in turn hold every distance still pending.  O(N) against a
    // heap's O(N log N) (on Maze_planar the field went from 41 M to 35 M instructions, callgrind).
    using Item = std::pair<float, std::uint32_t>;
    std::array<std::vector<Item>, 3> buckets;
    const std::size_t seed_p = pad(static_cast<std::size_t>(seed));
    dist[seed_p] = 0.0f;
    buckets[0].push_back({0.0f, static_cast<std::uint32_t>(seed_p)});
    std::size_t pending = 1;
    const float straight = static_cast<float>(s_), diagonal = static_cast<float>(s_ * std::sqrt(2.0));
    for (long current = 0; pending > 0; ++current) {
      std::vector<Item>& bucket = buckets[static_cast<std::size_t>(current % 3)];
      for (std::size_t idx = 0; idx < bucket.size(); ++idx) {
        // Not a structured binding: clang 14 (the fuzz build) cannot capture one in the lambda below.
        const float dk = bucket[idx].first;
        const std::uint32_t k32 = bucket[idx].second;
        --pending;
        const std::ptrdiff_t k = k32;
        if (dk > dist[static_cast<std::size_t>(k)]) continue;  // improved since it was filed
        if (poll.expired_tick()) return false;
        // The eight steps in a fixed order (row below, own row, row above; left to right), as the
        // buckets' order, and so the field, depends on it.  No corner cutting: a diagonal step needs
        // both cells beside it open, so that a wall rasterized as a staircase cannot be crossed between
        // two of its cells.
        const bool down = open[static_cast<std::size_t>(k - W)], up = open[static_cast<std::size_t>(k + W)];
        const bool left = open[static_cast<std::size_t>(k - 1)], right = open[static_cast<std::size_t>(k + 1)];
        const auto relax = [&](std::ptrdiff_t m, bool allowed, float step) {
          if (!allowed || !open[static_cast<std::size_t>(m)]) return;
          const float nd = dk + step;
          if (nd < dist[static_cast<std::size_t>(m)]) {
            dist[static_cast<std::size_t>(m)] = nd;
            const long to = std::max(current + 1, static_cast<long>(nd / straight));
            buckets[static_cast<std::size_t>(std::min(to, current + 2) % 3)].push_back({nd, static_cast<std::uint32_t>(m)});
            ++pending;
          }
        };
        relax(k - W - 1, down && left, diagonal);
        relax(k - W, true, straight);
        relax(k - W + 1, down && right, diagonal);
        relax(k - 1, true, straight);
        relax(k + 1, true, straight);
        relax(k + W - 1, up && left, diagonal);
        relax(k + W, true, straight);
        relax(k + W + 1, up && right, diagonal);
      }
      bucket.clear();
    }
    for (int j = 0; j < ny_; ++j) {
      const std::size_t k = static_cast<std::size_t>(j) * nx_;
      std::copy_n(dist.begin() + static_cast<std::ptrdiff_t>(pad(k)), nx_, dist_.begin() + static_cast<std::ptrdiff_t>(k));
    }
    return std::isfinite(distance_at(start_c));
  };
  if (erosion > 0.0 && run(true)) {
    eroded_ = true;
    available_ = true;
  } else if (run(false)) {
    available_ = true;
  } else {
    dist_.clear();
    return;
  }
  for (float d : dist_)
    if (std::isfinite(d)) max_distance_ = std::max(max_distance_, static_cast<double>(d));
}

int HeuristicField::cell_of(Vec2 p) const {
  const double fx = (p.x - box_.lo.x) / s_, fy = (p.y - box_.lo.y) / s_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return -1;  // before the cast: no overflow
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
}

double HeuristicField::distance_at(Vec2 p) const {
  if (dist_.empty()) return INFINITY;
  const int k = cell_of(p);
  if (k < 0) return INFINITY;
  const double here = dist_[static_cast<std::size_t>(k)];
  if (std::isfinite(here)) return here;
  // A point in a cell the field does not reach (a blocked cell along a wall): the best neighbour
  // plus the way to its centre.
  double best = INFINITY;
  const int i = k % nx_, j = k / nx_;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
      const double d = dist_[static_cast<std::size_t>(b * nx_ + a)];
      if (!std::isfinite(d)) continue;
      const Vec2 c{box_.lo.x + (a + 0.5) * s_, box_.lo.y + (b + 0.5) * s_};
      best = std::min(best, d + norm(p - c));
    }
  return best;
}

Vec2 HeuristicField::waypoint(Vec2 p, int cells) const {
  if (dist_.empty()) return p;
  int k = cell_of(p);
  if (k < 0 || !std::isfinite(dist_[static_cast<std::size_t>(k)])) return p;
  for (int step = 0; step < cells; ++step) {
    if (dist_[static_cast<std::size_t>(k)] == 0.0f) return goal_c_;
    const int i = k % nx_, j = k / nx_;
    int best = k;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
        if (dist_[static_cast<std::size_t>(b * nx_ + a)] < dist_[static_cast<std::size_t>(best)]) best = b * nx_ + a;
      }
    if (best == k) break;
    k = best;
  }
  if (dist_[static_cast<std::size_t>(k)] == 0.0f) return goal_c_;
  return {box_.lo.x + (k % nx_ + 0.5) * s_, box_.lo.y + (k / nx_ + 0.5) * s_};
}

double HeuristicField::octile(const Pose& q) const {
  const Vec2 d = place(q, c_) - goal_c_;
  const double ax = std::fabs(d.x), ay = std::fabs(d.y);
  return std::max(ax, ay) + (std::sqrt(2.0) - 1.0) * std::min(ax, ay);
}

double HeuristicField::distance(const Pose& q) const { return distance_at(place(q, c_)); }

}  // namespace tightfit::detail
