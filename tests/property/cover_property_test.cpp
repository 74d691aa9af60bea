// FreeSpaceCover on random scenes with fixed seeds (paper section 4.1): random convex polygons,
// star-shaped (non-convex) polygons and grid-snapped rectangles -- the last make equal coordinates,
// touching, overlapping and duplicate obstacles common -- some crossing the boundary, inside a box or a
// star-shaped boundary.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <numbers>
#include <random>

#include "../unit/cover_test_support.hpp"
#include "tightfit/cover.hpp"

namespace tightfit {
namespace {

using cover_test::make_scene;
using cover_test::rect;

Polygon random_polygon(std::mt19937& rng, Vec2 center, double radius, bool convex, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A radial polygon is simple only when every angular gap (including the wrap-around) is below pi;
  // otherwise an edge passes behind the centre.  Redraw until it is.
  std::vector<double> angles;
  for (;;) {
    angles.clear();
    for (int i = 0; i < n; ++i) angles.push_back(2 * std::numbers::pi * u(rng));
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end(), [](double a, double b) { return b - a < 1e-3; }), angles.end());
    double gap = 2 * std::numbers::pi - angles.back() + angles.front();
    for (std::size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    if (angles.size() >= 3 && gap < 0.95 * std::numbers::pi) break;
  }
  Polygon p;
  for (double a : angles) {
    const double r = convex ? radius : radius * (0.3 + 0.7 * u(rng));
    p.push_back(center + Vec2{r * std::cos(a), r * std::sin(a)});
  }
  EXPECT_TRUE(cover_test::is_simple(p)) << "generator made a non-simple polygon";
  return p;
}

Scene random_scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Polygon boundary = rect(0, 0, 10, 10);
  if (seed % 5 == 4) boundary = random_polygon(rng, {5, 5}, 5, false, 14);  // star-shaped, non-convex
  std::vector<Polygon> obs;
  const int n = 3 + static_cast<int>(u(rng) * 10);
  for (int i = 0; i < n; ++i) {
    const int kind = static_cast<int>(u(rng) * 3);
    const Vec2 c{-1 + 12 * u(rng), -1 + 12 * u(rng)};
    if (kind == 2) {  // grid-snapped rectangle
      const auto snap = [](double v) { return std::round(v * 2) / 2; };
      const double x0 = snap(c.x), y0 = snap(c.y);
      obs.push_back(rect(x0, y0, x0 + 0.5 + snap(2 * u(rng)), y0 + 0.5 + snap(2 * u(rng))));
    } else {
      obs.push_back(random_polygon(rng, c, 0.3 + 1.7 * u(rng), kind == 0, 3 + static_cast<int>(u(rng) * 9)));
    }
  }
  return make_scene("random-" + std::to_string(seed), boundary, obs);
}

class CoverRandom : public ::testing::TestWithParam<unsigned> {};

TEST_P(CoverRandom, PropertiesHold) {
  const Scene s = random_scene(GetParam());
  cover_test::check_cover(s, {.samples = 2000, .seed = GetParam()});
}

// The plain trapezoidal maps (no convex merging) keep every property too, and merging never adds a
// region.
TEST_P(CoverRandom, PropertiesHoldUnmerged) {
  const Scene s = random_scene(GetParam());
  cover_test::check_cover(s, {.samples = 500, .seed = GetParam(), .cover = {.merge_convex = false}});
  EXPECT_LE(FreeSpaceCover(s).regions().size(), FreeSpaceCover(s, {.merge_convex = false}).regions().size());
}

INSTANTIATE_TEST_SUITE_P(Seeds, CoverRandom, ::testing::Range(1u, 51u));

// Many obstacles, rotated a little: slivers everywhere.  Fewer samples, no all-pairs oracle.
TEST(CoverRandomLarge, RotatedClutter) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Polygon> obs;
  for (int i = 0; i < 60; ++i) {
    const double x = std::round(u(rng) * 38) / 2, y = std::round(u(rng) * 38) / 2;
    obs.push_back(rect(x, y, x + 0.5 + std::round(u(rng) * 2) / 2, y + 0.5));
  }
  const Scene s = cover_test::rotated(make_scene("clutter", rect(0, 0, 20, 20), obs), 0.5 * std::numbers::pi / 180, {10, 10});
  cover_test::check_cover(s, {.samples = 1000, .seed = 3, .brute_force_neighbors = false});
}

}  // namespace
}  // namespace tightfit
