// The cover's incremental sweep (src/detail/cover_sweep.hpp: a balanced-tree status, only the touched
// part of each event line redone) against the first version that rebuilt every slab from scratch
// (cover_sweep_reference.hpp): the same crossings and the same trapezoids, field for field and in the
// same order, on random clutter, equal-coordinate grids, staggered bars and every example scene, in
// both sweep directions; and the horizontal sweep given the vertical sweep's crossing pairs against the
// same sweep searching them itself, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cover_sweep_reference.hpp"
#include "cover_test_support.hpp"
#include "detail/cover_sweep.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {
namespace {

using cover_test::rect;

std::vector<Polygon> polygons_of(const Scene& s) {
  std::vector<Polygon> polys{s.boundary};
  polys.insert(polys.end(), s.obstacles.begin(), s.obstacles.end());
  return polys;
}

double eps_of(const std::vector<Polygon>& polys) {
  Box b;
  for (const Polygon& p : polys)
    for (const Vec2& v : p) b.add(v);
  return 1e-12 * norm(b.hi - b.lo);
}

void expect_same_sweep(const std::vector<Polygon>& polys, const std::string& what) {
  SCOPED_TRACE(what);
  const double eps = eps_of(polys);
  const detail::SweepResult got = detail::sweep_trapezoids(polys, eps);
  const detail::SweepResult want = cover_test::reference_sweep_trapezoids(polys, eps);
  const auto less = [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
  std::vector<Vec2> gc = got.crossings, wc = want.crossings;
  std::sort(gc.begin(), gc.end(), less);
  std::sort(wc.begin(), wc.end(), less);
  EXPECT_EQ(gc, wc);
  EXPECT_EQ(got.slabs, want.slabs);
  ASSERT_EQ(got.trapezoids.size(), want.trapezoids.size());
  // Equal up to rounding: where two edges coincide up to a few ulps (rotated touching squares) the
  // reference re-sorted them at every slab and could flip them, the tree keeps its order; the gap
  // between them is empty either way, but the bottom or top of the next gap can differ by ulps.
  const auto near = [&](double a, double b) { return std::fabs(a - b) <= eps; };
  const auto near_spans = [&](const auto& a, const auto& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t j = 0; j < a.size(); ++j)
      if (!near(a[j].first, b[j].first) || !near(a[j].second, b[j].second)) return false;
    return true;
  };
  for (std::size_t i = 0; i < got.trapezoids.size(); ++i) {
    const detail::SweepTrapezoid &g = got.trapezoids[i], &w = want.trapezoids[i];
    ASSERT_TRUE(g.x0 == w.x0 && g.x1 == w.x1 && near(g.yb0, w.yb0) && near(g.yt0, w.yt0) && near(g.yb1, w.yb1) &&
                near(g.yt1, w.yt1) && g.k0 == w.k0 && g.k1 == w.k1)
        << "trapezoid " << i << ": got x " << g.x0 << ".." << g.x1 << " bottom " << g.yb0 << ".." << g.yb1 << " top "
        << g.yt0 << ".." << g.yt1 << "; want x " << w.x0 << ".." << w.x1 << " bottom " << w.yb0 << ".." << w.yb1
        << " top " << w.yt0 << ".." << w.yt1;
    EXPECT_TRUE(near_spans(g.left_artificial, w.left_artificial)) << "trapezoid " << i;
    EXPECT_TRUE(near_spans(g.right_artificial, w.right_artificial)) << "trapezoid " << i;
  }
}

/// Bit-identical sweeps: the same crossings and crossing edges in the same order, the same trapezoids.
void expect_identical(const detail::SweepResult& got, const detail::SweepResult& want) {
  EXPECT_EQ(got.crossings, want.crossings);
  EXPECT_EQ(got.crossing_edges, want.crossing_edges);
  EXPECT_EQ(got.slabs, want.slabs);
  ASSERT_EQ(got.trapezoids.size(), want.trapezoids.size());
  for (std::size_t i = 0; i < got.trapezoids.size(); ++i) {
    const detail::SweepTrapezoid &g = got.trapezoids[i], &w = want.trapezoids[i];
    ASSERT_TRUE(g.x0 == w.x0 && g.x1 == w.x1 && g.yb0 == w.yb0 && g.yt0 == w.yt0 && g.yb1 == w.yb1 && g.yt1 == w.yt1 &&
                g.k0 == w.k0 && g.k1 == w.k1 && g.left_artificial == w.left_artificial &&
                g.right_artificial == w.right_artificial)
        << "trapezoid " << i;
  }
}

/// Both sweep directions: the cover runs the horizontal family on (x, y) -> (y, -x), reusing the
/// vertical family's crossing pairs, which must change nothing.
void expect_same_both_ways(const Scene& s) {
  std::vector<Polygon> polys = polygons_of(s);
  expect_same_sweep(polys, s.name + " vertical");
  const detail::SweepResult vertical = detail::sweep_trapezoids(polys, eps_of(polys));
  for (Polygon& p : polys)
    for (Vec2& v : p) v = {v.y, -v.x};
  expect_same_sweep(polys, s.name + " horizontal");
  SCOPED_TRACE(s.name + " horizontal from the vertical crossing pairs");
  expect_identical(detail::sweep_trapezoids(polys, eps_of(polys), nullptr, &vertical),
                   detail::sweep_trapezoids(polys, eps_of(polys)));
}

Polygon random_star(std::mt19937& rng, Vec2 c, double radius, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Polygon p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * (k + 0.8 * u(rng)) / n;
    const double r = radius * (0.4 + 0.6 * u(rng));
    p.push_back(c + Vec2{r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

TEST(CoverSweep, MatchesTheSlabByslabSweepOnRandomClutter) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Polygon> obs;
    const int n = 5 + static_cast<int>(u(rng) * 25);
    for (int i = 0; i < n; ++i) {
      const Vec2 c{-1 + 12 * u(rng), -1 + 12 * u(rng)};
      if (u(rng) < 0.4) {  // grid-snapped: equal coordinates, touching, duplicates
        const auto snap = [](double v) { return std::round(v * 2) / 2; };
        const double x0 = snap(c.x), y0 = snap(c.y);
        obs.push_back(rect(x0, y0, x0 + 0.5 + snap(2 * u(rng)), y0 + 0.5 + snap(2 * u(rng))));
      } else {
        obs.push_back(random_star(rng, c, 0.3 + 1.7 * u(rng), 3 + static_cast<int>(u(rng) * 9)));
      }
    }
    Scene s = cover_test::make_scene("clutter-" + std::to_string(seed), rect(0, 0, 10, 10), obs);
    expect_same_both_ways(s);
    expect_same_both_ways(cover_test::rotated(s, 0.5 * std::numbers::pi / 180, {5, 5}));
  }
}

TEST(CoverSweep, MatchesOnGridsTouchingAtCornersAndEdges) {
  std::vector<Polygon> obs;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      if ((i + j) % 3 == 0) obs.push_back(rect(i, j, i + 1, j + 1));           // checkerboard-ish: corners touch
      if ((i * 7 + j) % 11 == 0) obs.push_back(rect(i + 0.5, j, i + 1.5, j + 1));  // edges half shared
    }
  expect_same_both_ways(cover_test::make_scene("grid20", rect(-1, -1, 21, 21), obs));
}

TEST(CoverSweep, MatchesOnStaggeredBars) {
  std::vector<Polygon> obs;
  for (int k = 0; k < 200; ++k) {
    const double off = 20.0 * std::fmod(k * 0.6180339887498949, 1.0);
    obs.push_back(rect(off, k, off + 100, k + 0.2));
  }
  // A few slanted bars across them: crossings at many event lines.
  for (int k = 0; k < 5; ++k) obs.push_back({{10.0 + 20 * k, -1}, {12.0 + 20 * k, -1}, {30.0 + 20 * k, 201}, {28.0 + 20 * k, 201}});
  expect_same_both_ways(cover_test::make_scene("staggered", rect(-5, -2, 125, 202), obs));
}

TEST(CoverSweep, MatchesOnEveryExampleScene) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(TIGHTFIT_SCENES_DIR)) {
    if (!e.is_regular_file() || e.path().extension() != ".json") continue;
    expect_same_both_ways(load_scene(e.path().string()));
    ++n;
  }
  EXPECT_GT(n, 10);
}

}  // namespace
}  // namespace tightfit
