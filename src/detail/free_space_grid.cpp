// Grid cells classified against the free space; see free_space_grid.hpp.
#include "detail/free_space_grid.hpp"

#include <algorithm>
#include <cmath>

namespace tightfit::detail {

std::vector<CellClass> classify_cells(const Scene& scene, const FreeSpaceCover& cover, const GridFrame& grid,
                                      StopPoll& poll) {
  const int nx = grid.nx, ny = grid.ny;
  const double s = grid.s;
  const Vec2 lo = grid.origin;
  std::vector<CellClass> cls(grid.size(), CellClass::free);

  // 1. Edge cells: every cell a polygon edge touches (supercover, column by column).
  auto col = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - lo.x) / s)), 0, nx - 1); };
  auto row = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - lo.y) / s)), 0, ny - 1); };
  auto rasterize = [&](const Polygon& poly) {
    for (std::size_t e = 0; e < poly.size(); ++e) {
      const Vec2 a = poly[e], b = poly[(e + 1) % poly.size()];
      const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
      const int i0 = col(x0), i1 = col(x1);
      for (int i = i0; i <= i1; ++i) {
        // The segment's y-range over this column's x-interval (clipped to the segment).
        const double cx0 = std::max(x0, lo.x + i * s), cx1 = std::min(x1, lo.x + (i + 1) * s);
        double ya, yb;
        if (b.x == a.x) {
          ya = a.y, yb = b.y;
        } else {
          ya = a.y + (cx0 - a.x) / (b.x - a.x) * (b.y - a.y);
          yb = a.y + (cx1 - a.x) / (b.x - a.x) * (b.y - a.y);
        }
        const int j0 = row(std::min(ya, yb)), j1 = row(std::max(ya, yb));
        for (int j = j0; j <= j1; ++j) cls[static_cast<std::size_t>(j) * nx + i] = CellClass::edge;
      }
      if (poll.expired_tick(static_cast<unsigned long>(i1 - i0 + 1))) return false;
    }
    return true;
  };
  for (const Polygon& o : scene.obstacles)
    if (!rasterize(o)) return {};
  if (!rasterize(scene.boundary)) return {};

  // 2. The other cells: each maximal run of them along a row is wholly free or wholly forbidden (no
  // boundary crosses it), and so is a run that shares a column with a classified run of the row
  // below (the two are 4-connected); only a run that touches none needs a cover lookup.  A scan, not
  // a flood fill: on OMPL.app's Maze (250 x 250 cells) the flood fill with its stack took 9.8 M
  // instructions of the heuristic grid's 21 M (callgrind).
  std::vector<int> found;
  for (int j = 0; j < ny; ++j) {
    CellClass* row_cells = &cls[static_cast<std::size_t>(j) * nx];
    const CellClass* below = j > 0 ? row_cells - nx : nullptr;
    for (int i = 0; i < nx;) {
      if (row_cells[i] == CellClass::edge) {
        ++i;
        continue;
      }
      const int i0 = i;
      while (i < nx && row_cells[i] != CellClass::edge) ++i;
      CellClass c = CellClass::edge;  // not known yet
      if (below != nullptr)
        for (int a = i0; a < i && c == CellClass::edge; ++a) c = below[a];
      if (c == CellClass::edge) {
        cover.regions_containing(grid.centre(static_cast<std::size_t>(j) * nx + i0), 0.0, found);
        c = found.empty() ? CellClass::forbidden : CellClass::free;
      }
      if (c == CellClass::forbidden) std::fill(row_cells + i0, row_cells + i, CellClass::forbidden);
    }
    if (poll.expired_tick(static_cast<unsigned long>(nx))) return {};
  }
  return cls;
}

}  // namespace tightfit::detail
