// A uniform grid's cells classified against the free space: the one rasterization that both search
// fields (heuristic_field.hpp, pose_field.hpp) build on.
//
// A cell is an *edge* cell when an edge of the boundary or of an obstacle touches it (every edge is
// rasterized into every cell its segment meets: a supercover).  The other cells are wholly free or
// wholly forbidden, and so is each 4-connected component of them.  A row scan classifies them: a run
// of them along a row takes the class of the run below it where the two share a column, and needs
// one cover lookup at one centre where they share none.  Cost: O(m (L / s + 1)) for m edges of length
// L, plus O(N) for the N cells and one cover lookup per run that starts a component from below.
#pragma once

#include <cstdint>
#include <vector>

#include "detail/stop_poll.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"

namespace tightfit::detail {

/// nx x ny square cells of side s, the first with its lower-left corner at `origin`; cell (i, j) is
/// entry j * nx + i.
struct GridFrame {
  Vec2 origin;
  double s = 1.0;
  int nx = 0, ny = 0;
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  Vec2 centre(std::size_t k) const {
    return {origin.x + (static_cast<double>(k % static_cast<std::size_t>(nx)) + 0.5) * s,
            origin.y + (static_cast<double>(k / static_cast<std::size_t>(nx)) + 0.5) * s};
  }
};

enum class CellClass : std::uint8_t { free = 0, edge = 1, forbidden = 2 };

/// Classifies every cell of `grid`, ticking `poll` with the work done; once it has expired the
/// classification is abandoned and the result is empty.  Cells outside the
/// boundary are forbidden (the cover has no region there).
std::vector<CellClass> classify_cells(const Scene& scene, const FreeSpaceCover& cover, const GridFrame& grid,
                                      StopPoll& poll);

}  // namespace tightfit::detail
