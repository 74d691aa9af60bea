// Convex decomposition of a simple polygon: ear clipping, then Hertel-Mehlhorn merging.
//
// Private to src/ (convex_pieces in cell.cpp is the public face).  Both halves keep their work per
// step bounded and tick the StopPoll, so a robot of tens of thousands of vertices stops at the limit.
#pragma once

#include <array>
#include <vector>

#include "detail/stop_poll.hpp"
#include "tightfit/geometry.hpp"

namespace tightfit::detail {

/// Triangles of a simple counter-clockwise polygon, as index triples (counter-clockwise), by ear
/// clipping: the ear of smallest vertex index first, a collinear vertex dropped without a triangle.
/// An ear is tested against the non-convex vertices only (a convex vertex inside a triangle implies a
/// non-convex one inside it), which a uniform grid over them answers; only the two neighbours of a
/// clipped ear change status.  O(n r) worst case for r non-convex vertices, about O(n) when the
/// ears are small against the polygon (the star robots of the limit tests).  Returns false with
/// `rest` set to the unclipped vertices when no ear is left (the polygon was not simple).
bool ear_clip(const Polygon& polygon, StopPoll& poll, std::vector<std::array<int, 3>>& triangles,
              std::vector<int>& rest);

/// Hertel-Mehlhorn: removes every diagonal of the triangulation whose removal leaves both its end
/// points convex, in the order of the triangles.  At most 4x the optimal number of convex pieces.
/// O(t) for t triangles (a half-edge structure with a union-find of faces).  Pieces are index loops,
/// counter-clockwise.
std::vector<std::vector<int>> merge_convex(const Polygon& polygon, const std::vector<std::array<int, 3>>& triangles,
                                           StopPoll& poll);

}  // namespace tightfit::detail
