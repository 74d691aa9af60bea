// Polygons compared up to where their rings start and in which order they come, for tests that check
// computed polygons exactly (the importer's footprints).
#pragma once

#include <algorithm>
#include <vector>

#include "tightfit/geometry.hpp"

namespace tightfit_support {

/// The ring starting at its smallest vertex (x, then y): rings equal up to where they start.
inline tightfit::Polygon canonical(tightfit::Polygon p) {
  const auto less = [](tightfit::Vec2 a, tightfit::Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
  std::rotate(p.begin(), std::min_element(p.begin(), p.end(), less), p.end());
  return p;
}

/// Every ring canonical, the rings sorted by their first vertex.
inline std::vector<tightfit::Polygon> canonical(std::vector<tightfit::Polygon> ps) {
  for (tightfit::Polygon& p : ps) p = canonical(std::move(p));
  std::sort(ps.begin(), ps.end(), [](const tightfit::Polygon& a, const tightfit::Polygon& b) {
    return a.front().x < b.front().x || (a.front().x == b.front().x && a.front().y < b.front().y);
  });
  return ps;
}

}  // namespace tightfit_support
