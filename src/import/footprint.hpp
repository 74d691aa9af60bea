// The footprint of a mesh in the plane: the union of its triangles projected to (x, y), as clean
// simple polygons, computed exactly with Clipper (Debian's libpolyclipping) on an integer grid.
//
// Why Clipper rather than cancelling shared triangle edges: OMPL.app's meshes are extruded outlines
// whose top and bottom faces need not project onto each other exactly (SketchUp's BugTrap walls are
// skewed by 2e-3), whose faces meet in T-junctions, and whose separate meshes overlap (the mazes).
// Edge cancellation needs a conforming tiling and fails on all three; a union does not care.  Clipper
// decides every predicate exactly on 64-bit integers, so the result is consistent however the
// triangles overlap (Boost.Geometry's floating-point union has documented failures on overlapping
// collinear edges, which extruded meshes are made of).  Clipper's rings may still touch themselves or
// each other at a vertex (its own documentation says so of StrictlySimple, and the RandomPolygons
// frame pinches to zero width in a corner); such rings are split here at the touching vertices, so
// that every polygon returned is simple in the scene loader's sense (no self-touching).
//
// The grid: coordinates are multiplied by 2^e, e the largest integer with max |coordinate| * 2^e <=
// 2^29 (so that a triangle's orientation is exact in 64 bits), and rounded.  A vertex moves by at
// most 2^-30 of the largest coordinate (1e-9 relative): less than single precision's 2^-24, the
// precision of the mesh files' own numbers.  Grid coordinates convert back to doubles exactly.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "tightfit/geometry.hpp"

namespace tightfit::import_detail {

struct Triangle {
  Vec2 a, b, c;
};

/// A connected piece of a footprint as Clipper reports it: a counter-clockwise outer ring and the
/// clockwise rings of its holes.  An island inside a hole is a Region of its own.  Rings have no
/// collinear vertices; they may touch each other or themselves at vertices.
struct Region {
  Polygon outer;
  std::vector<Polygon> holes;
};

/// The union of the triangles' interiors (either orientation; those of zero area on the grid are
/// ignored).  Empty when no triangle has area.  Precondition: finite coordinates.
/// O(k log k) for k triangles and crossings.
std::vector<Region> union_of_triangles(std::span<const Triangle> triangles);

/// Simple polygons (counter-clockwise, no holes, no collinear vertices, not touching themselves)
/// whose union is the union of the regions.  A region with holes is first cut by vertical lines, one
/// through the middle of each hole's x-range, into slabs that have none (a hole is a hole ring, or a
/// clockwise loop of an outer ring that touches itself round it); then every ring is split at the
/// vertices where it touches itself.  Cut points are rounded to a grid twice as fine as
/// union_of_triangles' (2^-31 of the largest coordinate), so the pieces may leave out or add slivers
/// of that width along the cut lines.  The polygons may touch one another.
/// O(h n log n) for h holes and n vertices, plus the touching test's O(n log n + n a) for a edges
/// spanning a vertex's x.
std::vector<Polygon> cut_into_simple_polygons(std::span<const Region> regions);

/// The robot: its footprint as one simple polygon.
struct SinglePolygon {
  Polygon polygon;          ///< counter-clockwise; empty when the footprint could not be made one
  std::size_t pieces = 0;   ///< simple polygons the plain union splits into
  std::size_t holes = 0;    ///< holes of the plain union
  /// 0 when the union is one simple polygon.  Otherwise the width of the gaps closed: the union was
  /// closed (grown by d/2, then shrunk by d/2, with mitred corners, and united with itself again so
  /// that nothing of it is lost), d the smallest of max_gap / 2^16, ..., max_gap / 2, max_gap that
  /// joins the pieces into one polygon without holes.
  double closed_gap = 0.0;
};

/// The footprint of the triangles as one simple polygon, closing gaps of at most max_gap between its
/// pieces when there are several (see SinglePolygon).  O(17 k log k) at worst.
SinglePolygon single_polygon(std::span<const Triangle> triangles, double max_gap);

}  // namespace tightfit::import_detail
