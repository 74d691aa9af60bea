// CellIndex: the search's record of the cells it has expanded, filed with their canonical form
// (paper section 4.5), answering "is this pose explored already?".
//
// Names alone do not identify cells (docs/planner.md, "Comparing cells"): the first pose to reach a
// name may sit where its linearized cell is pinched, and names multiply in open areas where many
// point->region matchings describe much the same cell.  So a pose is explored when an expanded cell
// other than its parent *contains* it -- except on a side of that cell's rotation or translation range
// (the poses there start the next range) and, for a cell of another name, on a crossable wall.  The
// careful variant, run before the search says no_path, lets a cell of another name explore only the
// poses deep inside it.
//
// A query looks at the cells of the 27 ranges around the pose's rotation and translation range (a cell
// reaches one range beyond its own) whose box of vertices holds the pose.  To find them, each cell is
// filed under every bucket of a grid in (x, y, R theta) that its box meets -- buckets a range wide --
// and a query reads the pose's bucket alone.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "tightfit/cell.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/polytope.hpp"

namespace tightfit::detail {

/// FNV-1a over a cell name: explores() compares a pose's name with hundreds of filed cells' names,
/// and comparing the digests first keeps that from being a vector comparison each time.
std::uint64_t name_digest(const CellName& name);

class CellIndex {
 public:
  /// `radius` is R (the cell's third coordinate is R theta), `step` the cell's translation range and
  /// `alpha_max` its rotation range, `locate_tol` how far outside a facet a pose still counts as on it.
  CellIndex(double radius, double step, double alpha_max, double locate_tol);

  /// Files the expanded cell of search node `id`, based at `base`, with its canonical form.  The name
  /// is moved in (the node has no more use for it).  O(F) for F facets, and at most 64 buckets.
  void file(int id, const Pose& base, CellName name, std::uint64_t digest, const LinearizedCell& cell);
  /// True when a filed cell other than `parent`'s explores q (see the file comment).  O(k F) for the k
  /// cells filed in q's bucket, one hash lookup.
  bool explores(const Pose& q, const CellName& name, std::uint64_t digest, int parent, bool careful) const;
  /// The same with every filed cell taken as one of another name, whose rule is the stricter on every
  /// facet: true here implies explores() true whatever q's name, so the search can skip naming a pose
  /// (the costly part of a push with many robot and obstacle vertices) when this says so.  `range`
  /// holds q's rotation and translation range (cell_range()).
  bool explores_by_any_name(const Pose& q, const CellName& range, int parent, bool careful) const;

  long size() const { return static_cast<long>(cells_.size()); }
  /// The memory it holds, by its own count (PlannerOptions::max_memory_mb).
  std::size_t memory_bytes() const;
  void clear();  ///< forgets every cell and gives the memory back

 private:
  struct FiledCell {
    int id = -1;
    Pose base;
    std::uint64_t digest = 0;
    CellName name;
    std::vector<HalfSpace> facets;  ///< in steps from `base`
    std::vector<char> range_facet;  ///< per facet: a side of the cell's rotation or translation range
    std::vector<char> crossable;    ///< per facet: a way out (LinearizedCell::facet_is_crossable)
    /// The box of the cell's vertices in (x, y, R theta), widened by kBoxMargin locate_tol: a pose
    /// outside it is not inside the cell, which saves the facet tests for most filed cells (in a
    /// tight passage thousands share a range; measured on a generated keyhole at 0.5 %, 30 % of the
    /// plan's time was those tests).  Only a filter: a pose in the box still takes every facet test.
    Vec3 lo{}, hi{};
    std::array<long, 3> range{};  ///< the name's angle, x and y bucket
  };
  /// Offsetting a facet by t moves a vertex of the cell by t / sin(phi / 2) at a wedge of angle phi,
  /// so the margin covers wedges down to about 7 degrees.  A sharper wedge can at worst make a pose
  /// beyond its apex count as unexplored: one more cell, never a pose pruned.
  static constexpr double kBoxMargin = 16.0;
  /// q in c, by the same-name rule when `name` is c's name, else by the other-name rule (name null:
  /// the other-name rule).
  bool inside(const FiledCell& c, const Pose& q, const CellName* name, std::uint64_t digest, bool careful) const;
  bool explores_in_ranges(const Pose& q, const CellName& range, const CellName* name, std::uint64_t digest,
                          int parent, bool careful) const;
  static std::uint64_t bucket_key(long a, long x, long y);
  long bucket_of(double v, int axis) const;  ///< the grid bucket of coordinate v along axis (x, y, R theta)
  /// More buckets than a cell's box can meet (4 a side); a cell that would is checked by every query.
  static constexpr long kMaxBuckets = 1000;

  double radius_, step_, locate_tol_;
  double bucket_[3];  ///< the grid's bucket size along x, y and R theta
  std::vector<FiledCell> cells_;
  std::unordered_map<std::uint64_t, std::vector<int>> by_bucket_;  ///< indices into cells_
  std::vector<int> wide_;  ///< cells in no bucket, checked by every query
  std::size_t heap_bytes_ = 0;
};

}  // namespace tightfit::detail
