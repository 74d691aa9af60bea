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

  // 2. One cover lookup per 4-connected component of the other cells.
  std::vector<int> found;
  std::vector<std::size_t> stack, component;
  std::vector<char> seen(grid.size(), 0);
  for (std::size_t k0 = 0; k0 < grid.size(); ++k0) {
    if (cls[k0] == CellClass::edge || seen[k0]) continue;
    cover.regions_containing(grid.centre(k0), 0.0, found);
    const bool free = !found.empty();
    stack.assign(1, k0);
    seen[k0] = 1;
    component.clear();
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      component.push_back(k);
      const int i = static_cast<int>(k % nx), j = static_cast<int>(k / nx);
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int a = i + di[d], b = j + dj[d];
        if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
        const std::size_t m = static_cast<std::size_t>(b) * nx + a;
        if (cls[m] == CellClass::edge || seen[m]) continue;
        seen[m] = 1;
        stack.push_back(m);
      }
    }
    if (!free)
      for (std::size_t k : component) cls[k] = CellClass::forbidden;
    if (poll.expired_tick(component.size())) return {};
  }
  return cls;
}

}  // namespace tightfit::detail
