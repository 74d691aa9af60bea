// Convex polytopes in the 3-D step space (eps_x, eps_y, beta) and the linear programs over them
// (paper sections 4.5 and 4.6).
//
// A linearized cell is a set of half-spaces a.x <= b.  Its canonical form (section 4.5) is the
// non-redundant subset: one half-space per facet of the polytope, with the facet's vertices.  The
// planner's linear programs maximize a facet normal over the cell.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

namespace tightfit {

using Vec3 = std::array<double, 3>;

/// { x : dot(a, x) <= b }.  `tag` is the caller's label (which robot point and wall it came from).
struct HalfSpace {
  Vec3 a{};
  double b = 0.0;
  int tag = -1;
};

/// A bounded convex polytope with its facets: the canonical, non-redundant form of a half-space set.
struct Polytope {
  struct Facet {
    int constraint = -1;        ///< index into the input half-spaces of the facet's (first) support
    Vec3 normal{};              ///< unit outward normal
    std::vector<int> vertices;  ///< indices into `vertices`, in cyclic order around the facet
  };
  std::vector<Vec3> vertices;
  std::vector<Facet> facets;
  bool empty() const { return vertices.empty(); }
  /// Centroid of a facet's vertex loop (area-weighted): a point in the facet's relative interior.
  Vec3 facet_centroid(std::size_t f) const;
};

/// Intersection of the axis-aligned box [lo, hi] with the half-spaces, by successive clipping.
/// Facets of the box itself carry constraint = -1 - axis*2 - (0 for lo, 1 for hi).
/// `tol` is the absolute distance below which a vertex counts as on a plane.  Complexity
/// O(n * F) for n half-spaces and F = the largest intermediate face count (small for cells).
/// Returns an empty polytope when the intersection has no interior (thinner than ~tol).
/// Several half-spaces supporting one facet (duplicates, within tol): the smallest index is reported,
/// and an input half-space in preference to a box side it coincides with.  Facets are ordered by
/// constraint (input indices ascending, then box sides -1, -2, ..., -6).
Polytope intersect_halfspaces(std::span<const HalfSpace> hs, const Vec3& lo, const Vec3& hi,
                              double tol = 1e-12);

namespace detail {
class Clipper;  // src/polytope.cpp
}

/// intersect_halfspaces one batch at a time, with a look at the polytope between batches: a caller
/// that can prove a half-space redundant from the bounds of what is left (LinearizedCell drops rows
/// that cannot bind within them) need not build it at all.  The facets are those intersect_halfspaces
/// finds for the union of the batches (the clipping order differs, so vertex coordinates may differ
/// by rounding); each carries the id its half-space was given, ids decide between duplicate supports
/// as input indices do there (the smaller wins), and facets are ordered by id, then box sides.
class HalfSpaceClipper {
 public:
  /// Starts from the box [lo, hi]; tol as for intersect_halfspaces.
  HalfSpaceClipper(const Vec3& lo, const Vec3& hi, double tol = 1e-12);
  ~HalfSpaceClipper();
  HalfSpaceClipper(const HalfSpaceClipper&) = delete;
  HalfSpaceClipper& operator=(const HalfSpaceClipper&) = delete;
  /// Starts again from the box [lo, hi], as a new clipper would, reusing the memory.
  void reset(const Vec3& lo, const Vec3& hi, double tol = 1e-12);

  /// Cuts with hs[i] labelled ids[i] (ids >= 0, distinct over all batches), in the order given.
  /// Precondition: ids.size() == hs.size().  False once the polytope is empty (then it stays empty).
  /// O(|hs| F) for F the current face count, as intersect_halfspaces.
  bool clip(std::span<const HalfSpace> hs, std::span<const int> ids);
  bool empty() const;
  /// The axis-aligned box of the current polytope's vertices (it contains the polytope).  O(V).
  /// Precondition: !empty().
  void bounds(Vec3& lo, Vec3& hi) const;
  /// The canonical form so far; an empty polytope if empty().  O(V + F log F).
  Polytope result() const;

 private:
  std::unique_ptr<detail::Clipper> clipper_;
};

struct LpSolution {
  enum class Status { optimal, infeasible };
  Status status = Status::infeasible;
  Vec3 x{};
  double value = 0.0;
};

/// maximize dot(c, x) subject to hs and lo <= x <= hi, by Seidel's randomized incremental algorithm
/// (expected O(n) for 3 variables).  Deterministic: the shuffle uses a fixed seed.  Among optimal
/// points, returns the one that is lexicographically largest in the directions (c, tie1, tie2) where
/// tie1, tie2 complete c to a basis -- so the answer is unique.
/// The tolerance is 1e-11 of the box's coordinate scale (a distance: constraints are normalized);
/// a half-space violated by less counts as satisfied, a cell thinner than that as feasible.
LpSolution solve_lp(std::span<const HalfSpace> hs, const Vec3& c, const Vec3& lo, const Vec3& hi);

/// The lexicographic objectives solve_lp maximizes in turn: c / |c|, then tie1, tie2 = the two unit
/// coordinate axes other than c's dominant axis (largest |c[k]|, first on ties), in increasing axis
/// order.  For c = 0: the x, y, z axes.
std::array<Vec3, 3> lp_objectives(const Vec3& c);

}  // namespace tightfit
