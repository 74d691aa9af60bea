// The search's index of expanded cells; see cell_index.hpp.
#include "detail/cell_index.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace tightfit::detail {

std::uint64_t name_digest(const CellName& name) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](long v) {
    h ^= static_cast<std::uint64_t>(v);
    h *= 1099511628211ull;
  };
  for (int r : name.regions) mix(r);
  for (const Guard& g : name.guards) mix(g.vertex), mix(g.piece), mix(g.edge);
  mix(name.angle_bucket), mix(name.x_bucket), mix(name.y_bucket);
  return h;
}

CellIndex::CellIndex(double radius, double step, double alpha_max, double locate_tol)
    : radius_(radius), step_(step), locate_tol_(locate_tol),
      bucket_{step, step, radius * alpha_max} {}

long CellIndex::bucket_of(double v, int axis) const { return static_cast<long>(std::floor(v / bucket_[axis])); }

std::uint64_t CellIndex::bucket_key(long a, long x, long y) {
  auto u = [](long v) { return static_cast<std::uint64_t>(v) & 0x1fffffu; };
  return (u(a) << 42) | (u(x) << 21) | u(y);
}

void CellIndex::file(int id, const Pose& base, CellName name, std::uint64_t digest, const LinearizedCell& cell) {
  FiledCell c;
  c.id = id;
  c.base = base;
  c.digest = digest;
  c.name = std::move(name);
  const Polytope& P = cell.polytope();
  c.facets.reserve(P.facets.size());
  c.range_facet.reserve(P.facets.size());
  c.crossable.reserve(P.facets.size());
  const double m = kBoxMargin * locate_tol_;
  c.lo = {INFINITY, INFINITY, INFINITY};
  c.hi = {-INFINITY, -INFINITY, -INFINITY};
  const Vec3 origin{base.x, base.y, radius_ * base.theta};
  for (const Vec3& v : P.vertices)
    for (int k = 0; k < 3; ++k) {
      c.lo[k] = std::min(c.lo[k], origin[k] + v[k] - m);
      c.hi[k] = std::max(c.hi[k], origin[k] + v[k] + m);
    }
  for (std::size_t f = 0; f < P.facets.size(); ++f) {
    const Polytope::Facet& facet = P.facets[f];
    const Vec3& v = P.vertices[static_cast<std::size_t>(facet.vertices.front())];
    c.facets.push_back({facet.normal, facet.normal[0] * v[0] + facet.normal[1] * v[1] + facet.normal[2] * v[2], -1});
    c.range_facet.push_back(facet.constraint < 0 ? 1 : 0);
    c.crossable.push_back(cell.facet_is_crossable(f) ? 1 : 0);
  }
  heap_bytes_ += c.facets.capacity() * sizeof(HalfSpace) + c.range_facet.capacity() + c.crossable.capacity() +
                 c.name.regions.capacity() * sizeof(int) + c.name.guards.capacity() * sizeof(Guard);
  c.range = {c.name.angle_bucket, c.name.x_bucket, c.name.y_bucket};
  const Vec3 lo = c.lo, hi = c.hi;
  const bool empty = P.vertices.empty();  // its box is empty: it contains no pose, so it is not filed
  cells_.push_back(std::move(c));
  if (empty) return;
  // Filed under every bucket its box meets: a pose in the box is in one of them.  Buckets are a range
  // wide, so a query meets fewer cells whose box does not hold it than the 27 ranges around it hold
  // (queries on Barriers 26.4 M -> 18.2 M instructions).  Half a range saved 1.7 M more there but
  // cost small searches more in filing than it saved (BugTrap_planar, 55 cells: 0.4 -> 2.0 M).
  const int index = static_cast<int>(cells_.size()) - 1;
  long from[3], to[3];
  long count = 1;
  for (int k = 0; k < 3; ++k) {
    from[k] = bucket_of(lo[k], k), to[k] = bucket_of(hi[k], k);
    count *= to[k] - from[k] + 1;
  }
  if (count > kMaxBuckets) {  // not by construction (a cell's box meets at most 4 buckets each way)
    wide_.push_back(index);
    return;
  }
  for (long a = from[2]; a <= to[2]; ++a)
    for (long x = from[0]; x <= to[0]; ++x)
      for (long y = from[1]; y <= to[1]; ++y) by_bucket_[bucket_key(a, x, y)].push_back(index);
  heap_bytes_ += static_cast<std::size_t>(count) * sizeof(int);
}

bool CellIndex::explores(const Pose& q, const CellName& name, std::uint64_t digest, int parent, bool careful) const {
  return explores_in_ranges(q, name, &name, digest, parent, careful);
}

bool CellIndex::explores_by_any_name(const Pose& q, const CellName& range, int parent, bool careful) const {
  return explores_in_ranges(q, range, nullptr, 0, parent, careful);
}

bool CellIndex::explores_in_ranges(const Pose& q, const CellName& range, const CellName* name, std::uint64_t digest,
                                   int parent, bool careful) const {
  const Vec3 p{q.x, q.y, radius_ * q.theta};
  // The cells of the 27 ranges around q's whose box holds p.
  auto explores = [&](int i) {
    const FiledCell& c = cells_[static_cast<std::size_t>(i)];
    if (p[0] < c.lo[0] || p[0] > c.hi[0] || p[1] < c.lo[1] || p[1] > c.hi[1] || p[2] < c.lo[2] || p[2] > c.hi[2])
      return false;
    if (std::labs(c.range[0] - range.angle_bucket) > 1 || std::labs(c.range[1] - range.x_bucket) > 1 ||
        std::labs(c.range[2] - range.y_bucket) > 1)
      return false;
    // A child lies on its parent's boundary, so the parent is not asked.
    return c.id != parent && inside(c, q, name, digest, careful);
  };
  for (int i : wide_)
    if (explores(i)) return true;
  const auto it = by_bucket_.find(bucket_key(bucket_of(p[2], 2), bucket_of(p[0], 0), bucket_of(p[1], 1)));
  if (it == by_bucket_.end()) return false;
  for (int i : it->second)
    if (explores(i)) return true;
  return false;
}

bool CellIndex::inside(const FiledCell& c, const Pose& q, const CellName* name, std::uint64_t digest,
                       bool careful) const {
  const Vec3 x{q.x - c.base.x, q.y - c.base.y, radius_ * (q.theta - c.base.theta)};
  const bool same = name != nullptr && c.digest == digest && c.name == *name;
  const double deep = 0.05 * step_;
  for (std::size_t f = 0; f < c.facets.size(); ++f) {
    const HalfSpace& h = c.facets[f];
    double slack = locate_tol_;
    if (!same && careful) slack = -deep;
    else if (c.range_facet[f] || (!same && c.crossable[f])) slack = -locate_tol_;
    if (h.a[0] * x[0] + h.a[1] * x[1] + h.a[2] * x[2] > h.b + slack) return false;
  }
  return true;
}

std::size_t CellIndex::memory_bytes() const {
  constexpr std::size_t map_entry = sizeof(std::uint64_t) + sizeof(std::vector<int>) + 2 * sizeof(void*);
  return cells_.capacity() * sizeof(FiledCell) + heap_bytes_ + by_bucket_.bucket_count() * sizeof(void*) +
         by_bucket_.size() * map_entry + wide_.capacity() * sizeof(int);
}

void CellIndex::clear() {
  cells_ = {};  // not clear(): give the memory back
  by_bucket_ = {};
  wide_ = {};
  heap_bytes_ = 0;
}

}  // namespace tightfit::detail
