// The (x, y, theta) lattice cost-to-go of the search's heuristic; see pose_field.hpp.
#include "detail/pose_field.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <limits>
#include <type_traits>

#include "detail/free_space_grid.hpp"

namespace tightfit::detail {

namespace {

constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();
/// Lattice costs are integers, kUnit per pixel of translation, so that Dial's buckets are exact.
constexpr std::uint32_t kUnit = 10;
constexpr std::uint32_t kDiagonal = 14;  // kUnit sqrt 2, rounded down: the field stays optimistic

/// The eight free-node bytes of a byte of blocked bits (bit b blocked: byte b is 0, else 1): a copy of
/// eight bytes per eight nodes (RandomPolygons_planar's lattice: 2.6 M instructions bit by bit, of
/// its 6.7 M, callgrind).
const std::array<std::array<unsigned char, 8>, 256> kFreeBytes = [] {
  std::array<std::array<unsigned char, 8>, 256> table{};
  for (unsigned v = 0; v < 256; ++v)
    for (unsigned b = 0; b < 8; ++b) table[v][b] = static_cast<unsigned char>(((v >> b) & 1u) ^ 1u);
  return table;
}();

/// Bits [pos, pos + 64) of a bit row (bit b is word b / 64, bit b % 64).  The row has a spare word at
/// its end.
std::uint64_t bits_at(const std::uint64_t* row, long pos) {
  const long q = pos >> 6;
  const int r = static_cast<int>(pos & 63);
  if (r == 0) return row[q];
  return (row[q] >> r) | (row[q + 1] << (64 - r));
}

double boundary_distance(const Polygon& poly, Vec2 p) {
  double d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

double wrap_angle(double a) { return std::remainder(a, 2.0 * M_PI); }

/// The PoseLattice::index of q's node; -1 outside the lattice.
long lattice_node(const Box& box, double s, double dtheta, int nx, int ny, int nk, const Pose& q) {
  const double fx = (q.x - box.lo.x) / s, fy = (q.y - box.lo.y) / s;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx && fy < ny && std::isfinite(q.theta))) return -1;
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  long k = std::lround(std::remainder(q.theta, 2.0 * M_PI) / dtheta) % nk;
  if (k < 0) k += nk;
  return (k * (ny + 2) + j + 1) * static_cast<long>(nx + 2) + i + 1;
}

}  // namespace

std::size_t PoseLattice::index(int i, int j, int k) const {
  return (static_cast<std::size_t>(k) * static_cast<std::size_t>(ny + 2) + static_cast<std::size_t>(j + 1)) *
             static_cast<std::size_t>(nx + 2) +
         static_cast<std::size_t>(i + 1);
}

bool PoseLattice::is_blocked(int i, int j, int k) const { return !free[index(i, j, k)]; }

double lattice_pixel(const Scene& scene, double min_pixel, long max_pixels) {
  const Box b = bounding_box(scene.boundary);
  const double radius = scene.robot_radius();
  const double w = b.hi.x - b.lo.x, h = b.hi.y - b.lo.y;
  return std::max(min_pixel, std::sqrt((w + 2 * radius) * (h + 2 * radius) / static_cast<double>(std::max(max_pixels, 16L))));
}

long PoseLattice::node(const Pose& q) const { return lattice_node(box, s, dtheta, nx, ny, nk, q); }

PoseLattice build_pose_lattice(const Scene& scene, const FreeSpaceCover& cover, double min_pixel,
                               const PoseFieldOptions& options) {
  PoseLattice L;
  L.nk = std::max(4, options.orientations);
  L.dtheta = 2.0 * M_PI / L.nk;
  const Box b = bounding_box(scene.boundary);
  const double radius = scene.robot_radius();
  const double s = lattice_pixel(scene, min_pixel, options.max_pixels);
  L.s = s;
  // Pad the boundary's box by the robot's radius: a pose near the boundary has its footprint in it.
  const double pad = radius + s;
  L.box.lo = {b.lo.x - pad, b.lo.y - pad};
  L.box.hi = {b.hi.x + pad, b.hi.y + pad};
  L.nx = std::max(1, static_cast<int>(std::ceil((L.box.hi.x - L.box.lo.x) / s)));
  L.ny = std::max(1, static_cast<int>(std::ceil((L.box.hi.y - L.box.lo.y) / s)));
  const int nx = L.nx, ny = L.ny, nk = L.nk;
  StopPoll poll(options.termination, 4096);

  // 1. Obstacle pixels: those an edge touches or wholly forbidden, so that no wall, however thin, has
  // a gap.  As a bitmap padded by P pixels of obstacle on every side, so that a footprint may reach
  // past the lattice.
  const GridFrame grid{L.box.lo, s, nx, ny};
  const std::vector<CellClass> cls = classify_cells(scene, cover, grid, poll);
  if (cls.empty()) return L;
  // A grown footprint (a negative inset) reaches that much farther.
  const int P = static_cast<int>(std::ceil(radius / s + std::max(0.0, -options.footprint_depth))) + 1;
  const long row_bits = nx + 2L * P;
  const long words = (row_bits + 63) / 64 + 1;  // + the spare word bits_at reads
  const int rows = ny + 2 * P;
  std::vector<std::uint64_t> solid(static_cast<std::size_t>(rows * words), ~std::uint64_t{0});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (cls[static_cast<std::size_t>(j) * nx + i] == CellClass::free) {
        const long bit = i + P;
        solid[static_cast<std::size_t>((j + P) * words + (bit >> 6))] &= ~(std::uint64_t{1} << (bit & 63));
      }

  // 2. Blocked nodes, per orientation: the obstacle bitmap dilated by the footprint, the pixels whose
  // centres lie at least footprint_depth pixels deep inside the robot turned by theta_k about a pixel
  // centre.  The footprint is taken as runs along x: a run of n pixels ORs in two windows of the
  // bitmap row dilated by the largest power of two 2^e <= n (window[e] of a row: bit x is the OR of
  // the row's bits x .. x + 2^e - 1; they overlap, and OR is idempotent), so a row of the footprint
  // costs two shifted ORs instead of one per pixel (wrench's lattice: 27.9 M instructions with one
  // per pixel, callgrind).  The windows are built once per bitmap row, for every orientation.
  const long node_words = (nx + 63) / 64;
  const int span = 2 * P + 1;
  int levels = 1;
  while ((1 << levels) <= span) ++levels;  // window[e] for 2^e <= span
  // Each window row has room past its `words` for every read below (offsets up to 3P + 64 bits);
  // those extra words are ones, like the bitmap's padding, and only ever reach bits that are dropped.
  const long window_words = words + span / 32 + 3;
  std::vector<std::uint64_t> window(static_cast<std::size_t>(levels) * rows * window_words, ~std::uint64_t{0});
  auto window_row = [&](int e, int r) {
    return &window[(static_cast<std::size_t>(e) * rows + static_cast<std::size_t>(r)) * window_words];
  };
  for (int r = 0; r < rows; ++r) {
    std::copy_n(&solid[static_cast<std::size_t>(r) * words], words, window_row(0, r));
    for (int e = 1; e < levels; ++e) {
      const std::uint64_t* prev = window_row(e - 1, r);
      std::uint64_t* cur = window_row(e, r);
      for (long wd = 0; wd < words; ++wd) cur[wd] = prev[wd] | bits_at(prev, wd * 64 + (1L << (e - 1)));
    }
  }
  // 3. The free nodes as bytes (the lowest level free, plus one; 0 where blocked at every level), padded
  // by one blocked node on every side of each orientation's plane: the search then reads a neighbour
  // with no bounds check and no bit arithmetic.  A deeper footprint is a subset of a shallower one, so
  // a node free at one level is free at every deeper level, and each level only fills nodes the
  // shallower ones left blocked.  Per orientation, each footprint pixel's depth inside the robot is
  // computed once for every level (curved_rail_5's 65-vertex cart: 7 levels cost 176 M instructions
  // with the depths computed per level, callgrind).
  const int W = nx + 2, H = ny + 2;
  L.free.assign(static_cast<std::size_t>(nk) * H * W, 0);
  L.levels = std::max(1, options.depth_levels);
  std::vector<std::uint64_t> blocked(static_cast<std::size_t>(ny) * node_words, 0);  // one orientation's
  auto blocked_row = [&](int j) { return &blocked[static_cast<std::size_t>(j) * node_words]; };
  std::vector<double> pixel_depth(static_cast<std::size_t>(span) * span);  // signed: < 0 outside the robot
  std::vector<double> crossings;
  // A negative inset grows the footprint (a conservative lattice): the depth outside the robot is
  // then needed too, as minus the distance to it.
  const bool grown = options.footprint_depth < 0.0;
  for (int k = 0; k < nk; ++k) {
    const Pose q{0.0, 0.0, k * L.dtheta};
    const Polygon placed = place(q, scene.robot);
    for (int dj = -P; dj <= P; ++dj) {
      // Inside by the parity of the row line's crossings to the right of the centre: a centre at
      // least the inset > 0 from the boundary is at least that far from every crossing, so rounding
      // cannot flip it, and a nearer one is dropped by the depth test anyway.  One pass over the
      // edges per row instead of one per pixel (point_in_polygon per pixel took 66 M of the 91 M
      // instructions of curved_rail_5's lattice, callgrind).
      const double y = dj * s;
      crossings.clear();
      for (std::size_t e = 0; e < placed.size(); ++e) {
        const Vec2 a = placed[e], b = placed[(e + 1) % placed.size()];
        if ((a.y > y) != (b.y > y)) crossings.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      }
      double* row = &pixel_depth[static_cast<std::size_t>(dj + P) * span];
      for (int di = -P; di <= P; ++di) {
        const Vec2 c{di * s, dj * s};
        bool odd = false;
        for (const double x : crossings) odd ^= x > c.x;
        row[di + P] = odd ? boundary_distance(placed, c) : grown ? -boundary_distance(placed, c) : -1.0;
      }
    }
    for (int level = 0; level < L.levels; ++level) {
      if (level > 0) std::fill(blocked.begin(), blocked.end(), 0);
      const double depth = (options.footprint_depth + level * options.depth_step) * s;
      for (int dj = -P; dj <= P; ++dj) {
        const double* row = &pixel_depth[static_cast<std::size_t>(dj + P) * span];
        const auto inside = [&](int a) { return row[a] >= depth; };
        for (int a = 0; a < span;) {
          if (!inside(a)) {
            ++a;
            continue;
          }
          int b = a;
          while (b + 1 < span && inside(b + 1)) ++b;
          const int n = b - a + 1;
          int e = 0;
          while ((2 << e) <= n) ++e;
          const long second = n - (1L << e);  // the second window's offset from the run's start
          for (int j = 0; j < ny; ++j) {
            const std::uint64_t* src = window_row(e, j + dj + P);
            std::uint64_t* dst = blocked_row(j);
            for (long wd = 0; wd < node_words; ++wd)
              dst[wd] |= bits_at(src, wd * 64 + a) | bits_at(src, wd * 64 + a + second);
          }
          if (poll.expired_tick(static_cast<unsigned long>(ny * node_words))) return L;
          a = b + 1;
        }
      }
      const auto mark = static_cast<unsigned char>(level + 1);
      for (int j = 0; j < ny; ++j) {
        const std::uint64_t* src = blocked_row(j);
        unsigned char* dst = &L.free[L.index(0, j, k)];
        for (int i = 0; i < nx; i += 8) {  // eight nodes at a time: a byte of bits to eight bytes
          const unsigned bits = static_cast<unsigned>(src[i >> 6] >> (i & 63)) & 0xffu;
          const int count = std::min(8, nx - i);
          if (level == 0 && count == 8) {
            std::memcpy(dst + i, kFreeBytes[bits].data(), 8);
          } else if (level == 0) {
            for (int b = 0; b < count; ++b) dst[i + b] = static_cast<unsigned char>(((bits >> b) & 1u) ^ 1u);
          } else if (count == 8) {
            // A node free at a shallower level is free at this one, so the newly free nodes are the
            // free ones still 0: eight bytes at a time (each byte holds at most kGradedLevels < 8,
            // so its three low bits say whether it is 0).
            std::uint64_t d, f;
            std::memcpy(&d, dst + i, 8);
            std::memcpy(&f, kFreeBytes[bits].data(), 8);
            const std::uint64_t taken = (d | (d >> 1) | (d >> 2)) & 0x0101010101010101ull;
            d |= (f & ~taken) * mark;
            std::memcpy(dst + i, &d, 8);
          } else {
            for (int b = 0; b < count; ++b)
              if (dst[i + b] == 0 && ((bits >> b) & 1u) == 0) dst[i + b] = mark;
          }
        }
      }
    }
    if (k + 1 < nk) std::fill(blocked.begin(), blocked.end(), 0);
  }
  L.complete = true;
  return L;
}

PoseField::PoseField(const Scene& scene, const FreeSpaceCover& cover, double min_pixel, const Pose& start,
                     const Pose& goal, const PoseFieldOptions& options)
    : PoseField(build_pose_lattice(scene, cover, min_pixel, options), start, goal, options) {}

PoseField::PoseField(const PoseLattice& lattice, const Pose& start, const Pose& goal, const PoseFieldOptions& options)
    : box_(lattice.box), s_(lattice.s), dtheta_(lattice.dtheta), rotation_weight_(options.rotation_weight),
      nx_(lattice.nx), ny_(lattice.ny), nk_(lattice.nk), goal_(goal) {
  if (!lattice.complete) return;
  StopPoll poll(options.termination, 4096);

  // 4. Dial's algorithm from the goal's node over the free nodes: 8 translations in the plane, a turn
  // by one step either way.  Costs are small integers, so a ring of at least max-cost + 1 buckets
  // holds every distance still pending.  Nodes are the lattice's padded indices (PoseLattice::index):
  // a padding node is never free, so no step needs a bounds check.
  const auto rot_cost = static_cast<std::uint32_t>(
      std::max(1L, std::lround(kUnit * rotation_weight_ * dtheta_ / s_)));
  const auto level_cost = static_cast<std::uint32_t>(std::lround(kUnit * std::max(0.0, options.level_penalty)));
  const std::uint32_t max_cost = std::max(kDiagonal, rot_cost) + static_cast<std::uint32_t>(lattice.levels - 1) * level_cost;
  const std::size_t W = static_cast<std::size_t>(nx_) + 2, plane = W * (static_cast<std::size_t>(ny_) + 2);
  const std::size_t n = static_cast<std::size_t>(nk_) * plane;
  const std::size_t last_plane = n - plane;
  const std::size_t wrap = static_cast<std::size_t>(nk_ - 1) * static_cast<std::size_t>(plane);
  const long seed = node_of(goal);
  if (seed < 0) return;
  const unsigned char* free = lattice.free.data();
  // A blocked node starts at distance 0, so that no step improves it: the relaxation needs no test of
  // `free` (on RandomPolygons_planar's field 4.2 M of 31 M instructions, callgrind); they are set to
  // kUnreached once the field is done.
  dist_.resize(n);
  std::uint32_t* dist = dist_.data();
  for (std::size_t i = 0; i < n; ++i) dist[i] = free[i] ? kUnreached : 0;
  std::size_t ring_size = 1;
  while (ring_size < max_cost + 1) ring_size *= 2;
  const std::size_t mask = ring_size - 1;
  std::vector<std::vector<std::uint32_t>> ring(ring_size);
  dist[seed] = 0;
  ring[0].push_back(static_cast<std::uint32_t>(seed));
  std::size_t pending = 1;
  std::uint32_t far = 0;  // the last distance settled: Dial settles them in increasing order
  // Entering a node of level l costs l * level_cost more; on a lattice of one level that term is
  // compiled out (it cost RandomPolygons_planar's field 20 % more instructions, callgrind).
  const auto dial = [&](auto graded) {
    for (std::uint32_t current = 0; pending > 0; ++current) {
      std::vector<std::uint32_t>& bucket = ring[current & mask];
      for (std::size_t idx = 0; idx < bucket.size(); ++idx) {
        const std::size_t id = bucket[idx];
        --pending;
        if (dist[id] != current) continue;  // improved since it was filed
        if (poll.expired_tick()) return false;
        far = current;
        ++reached_;
        const auto relax = [&](std::size_t m, std::uint32_t cost) {
          std::uint32_t nd = current + cost;
          if constexpr (decltype(graded)::value) nd += (free[m] - 1u) * level_cost;
          if (nd < dist[m]) {
            dist[m] = nd;
            ring[nd & mask].push_back(static_cast<std::uint32_t>(m));
            ++pending;
          }
        };
        // The 8 translations, written out: as a loop over a table of offsets they took 8.4 M
        // instructions of loop overhead on RandomPolygons_planar (callgrind).
        relax(id - W - 1, kDiagonal);
        relax(id - W, kUnit);
        relax(id - W + 1, kDiagonal);
        relax(id - 1, kUnit);
        relax(id + 1, kUnit);
        relax(id + W - 1, kDiagonal);
        relax(id + W, kUnit);
        relax(id + W + 1, kDiagonal);
        relax(id >= last_plane ? id - wrap : id + plane, rot_cost);
        relax(id < plane ? id + wrap : id - plane, rot_cost);
      }
      bucket.clear();
    }
    return true;
  };
  if (!(lattice.levels > 1 ? dial(std::true_type{}) : dial(std::false_type{}))) {
    dist_.clear();
    reached_ = 0;
    return;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!free[i]) dist[i] = kUnreached;
  if (!free[seed]) dist[seed] = 0;  // a goal the lattice marks blocked keeps its own node
  available_ = std::isfinite(distance(start));
  if (!available_) {
    dist_.clear();
    return;
  }
  max_distance_ = far * (s_ / kUnit);
}

bool component_holds(const PoseLattice& lattice, const Pose& q, long least) {
  const long seed = lattice.node(q);
  if (seed < 0) return false;
  if (least <= 1) return true;
  const std::size_t W = static_cast<std::size_t>(lattice.nx) + 2, plane = W * (static_cast<std::size_t>(lattice.ny) + 2);
  const std::size_t n = static_cast<std::size_t>(lattice.nk) * plane, last_plane = n - plane;
  const std::size_t wrap = static_cast<std::size_t>(lattice.nk - 1) * plane;
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> queue{static_cast<std::size_t>(seed)};
  seen[static_cast<std::size_t>(seed)] = 1;
  // A padding node is never free, so no step needs a bounds check (as in PoseField's relaxation).
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t id = queue[head];
    const std::size_t next[10] = {id - W - 1, id - W, id - W + 1, id - 1, id + 1, id + W - 1, id + W, id + W + 1,
                                  id >= last_plane ? id - wrap : id + plane, id < plane ? id + wrap : id - plane};
    for (const std::size_t m : next) {
      if (seen[m] || !lattice.free[m]) continue;
      seen[m] = 1;
      queue.push_back(m);
      if (static_cast<long>(queue.size()) >= least) return true;
    }
  }
  return false;
}

PoseField pose_field_for_query(const Scene& scene, const FreeSpaceCover& cover, double min_pixel,
                               const PoseLattice& lattice, const Pose& start, const Pose& goal,
                               const PoseFieldOptions& options) {
  PoseField field(lattice, start, goal, options);
  if (field.available() || !lattice.complete || lattice.levels > 1) return field;
  // Both ends must lie in components of the base level that hold kGradedMinShare of the nodes or
  // more; the goal's is the field's own, the start's costs one more run over its component.
  const double least = PoseFieldOptions::kGradedMinShare * static_cast<double>(lattice.nx) * lattice.ny * lattice.nk;
  if (static_cast<double>(field.reached_nodes()) < least) return field;
  if (!component_holds(lattice, start, static_cast<long>(std::ceil(least)))) return field;
  PoseFieldOptions graded = options;
  graded.depth_levels = PoseFieldOptions::kGradedLevels;
  return PoseField(build_pose_lattice(scene, cover, min_pixel, graded), start, goal, graded);
}

long PoseField::node_of(const Pose& q) const { return lattice_node(box_, s_, dtheta_, nx_, ny_, nk_, q); }

double PoseField::node_distance(int i, int j, int k) const {
  // (i, j) may be one step outside the lattice: a padding node, never reached.
  const std::uint32_t d = dist_[(static_cast<std::size_t>(k) * (ny_ + 2) + (j + 1)) * (nx_ + 2) + (i + 1)];
  return d == kUnreached ? INFINITY : d * (s_ / kUnit);
}

double PoseField::distance(const Pose& q) const {
  if (dist_.empty()) return INFINITY;
  const long id = node_of(q);
  if (id < 0) return INFINITY;
  const int i = static_cast<int>(id % (nx_ + 2)) - 1;
  const int j = static_cast<int>((id / (nx_ + 2)) % (ny_ + 2)) - 1;
  const int k = static_cast<int>(id / (static_cast<long>(nx_ + 2) * (ny_ + 2)));
  const double here = node_distance(i, j, k);
  if (std::isfinite(here)) return here;
  // A pose the lattice marks blocked (in contact, or in a gap narrower than the lattice's optimism):
  // the best neighbour plus the step to it.
  double best = INFINITY;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj, c = (k + dk + nk_) % nk_;
        if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
        const double d = node_distance(a, b, c);
        if (!std::isfinite(d)) continue;
        best = std::min(best, d + s_ * std::hypot(di, dj) + rotation_weight_ * dtheta_ * std::abs(dk));
      }
  return best;
}

double PoseField::open_distance(const Pose& q) const {
  const double ax = std::fabs(q.x - goal_.x), ay = std::fabs(q.y - goal_.y);
  return std::max(ax, ay) + (std::sqrt(2.0) - 1.0) * std::min(ax, ay) +
         rotation_weight_ * std::fabs(wrap_angle(q.theta - goal_.theta));
}

}  // namespace tightfit::detail
