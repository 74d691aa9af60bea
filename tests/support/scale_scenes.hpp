// Large generated scenes for the scale test (tests/property/scale_test.cpp) and bench/scale.cpp: one
// definition, so that the test plans smaller members of exactly the families the bench measures.
//
// Each maker takes a target number of edges (obstacle + boundary) and returns a scene loaded through
// tightfit::parse_scene (validated and normalized like a user's file).  Deterministic for a given
// standard library (std::mt19937 with std::uniform_real_distribution; the bench's figures in
// docs/benchmarks.md were measured with libstdc++).  The robot is the same small L-shape (two convex
// pieces, 0.6 x 0.35) everywhere.
#pragma once

#include "tightfit/scene.hpp"

namespace tightfit_scale {

/// Small random star-shaped 8-gons (overlapping ones cross) scattered over a 3:1 rectangle, about 5
/// square units each, none within 1.2 of a lane along the middle; start and goal at the lane's ends.
/// (edges - 4) / 8 obstacles.
tightfit::Scene scatter_scene(int edges);

/// Axis-aligned unit squares at pitch 2 (streets of width 1, many equal coordinates), plus sparse extra
/// squares touching two grid squares along edges or four at corners; corner to opposite corner.
tightfit::Scene grid_scene(int edges);

/// The slab sweep's worst case: (edges - 4) / 4 long thin horizontal bars stacked at pitch 1, their left
/// ends staggered over 20 units, so that every vertical slab between consecutive event x's crosses
/// almost every bar; the robot goes along the lane between the two middle bars.  `turned`: the same
/// rotated by 90 degrees, (x, y) -> (y, -x), so that the horizontal family's sweep and the +x rays of
/// the cover's self-check cross every bar instead.
tightfit::Scene staggered_scene(int edges, bool turned = false);

/// Obstacle plus boundary edges.
std::size_t edge_count(const tightfit::Scene& s);

}  // namespace tightfit_scale
