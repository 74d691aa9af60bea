// The scene loader's simplicity check (a Shamos-Hoey sweep, src/scene.cpp) against the quadratic
// definition: every pair of non-adjacent edges, closed segments.  Random rings on a 5 x 5 integer
// grid make the degenerate cases common -- shared vertices, vertices on edges, collinear overlaps,
// vertical edges -- and the message must name the same first pair as the definition does.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <random>
#include <string>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

/// What check_simple must say of `ring` (no duplicate consecutive vertices; orig[i] = input index),
/// or "" when it is simple.
std::string reference_verdict(const Polygon& ring, const std::vector<int>& orig) {
  const std::size_t m = ring.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % m], c = ring[(i + 2) % m];
    if (orient2d(a, b, c) == 0 && dot(b - a, c - b) < 0)
      return "self-touching (edge " + std::to_string(orig[(i + 1) % m]) + " doubles back along edge " +
             std::to_string(orig[i]) + ")";
  }
  if (m < 4) return "";
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 2; j < m; ++j) {
      if (i == 0 && j == m - 1) continue;
      const Vec2 a = ring[i], b = ring[(i + 1) % m], c = ring[j], d = ring[(j + 1) % m];
      if (!segments_intersect(a, b, c, d)) continue;
      const bool proper = segments_cross_properly(a, b, c, d);
      return std::string(proper ? "self-intersecting (edge " : "self-touching (edge ") + std::to_string(orig[i]) +
             (proper ? " crosses edge " : " touches edge ") + std::to_string(orig[j]) + ")";
    }
  return "";
}

TEST(SimplicitySweep, AgreesWithEveryPairOnRandomGridRings) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> coord(0, 4), size(4, 10);
  int simple = 0, refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = size(rng);
    Polygon in;
    for (int k = 0; k < n; ++k) in.push_back({static_cast<double>(coord(rng)), static_cast<double>(coord(rng))});
    // the loader's own duplicate removal (keep the last of a run)
    Polygon ring;
    std::vector<int> orig;
    for (int i = 0; i < n; ++i) {
      if (in[static_cast<std::size_t>(i)] == in[static_cast<std::size_t>((i + 1) % n)]) continue;
      ring.push_back(in[static_cast<std::size_t>(i)]);
      orig.push_back(i);
    }
    if (ring.size() < 3) continue;
    bool collinear = true;
    for (std::size_t i = 0; i < ring.size() && collinear; ++i)
      if (orient2d(ring[i], ring[(i + 1) % ring.size()], ring[(i + 2) % ring.size()]) != 0) collinear = false;
    if (collinear) continue;
    json robot = json::array();
    for (const Vec2& v : in) robot.push_back({v.x, v.y});
    const json scene = {{"robot", robot}, {"obstacles", json::array()}, {"start", {0, 0, 0}}, {"goal", {1, 1, 0}}};
    std::string got;
    try {
      (void)parse_scene_text(scene.dump());
    } catch (const SceneError& e) {
      got = e.what();
    }
    const std::string want = reference_verdict(ring, orig);
    SCOPED_TRACE(scene.dump());
    if (want.empty()) {
      EXPECT_TRUE(got.empty() || got.find("self-") == std::string::npos) << got;
      ++simple;
    } else {
      EXPECT_EQ(got, "scene.robot: " + want);
      ++refused;
    }
  }
  // both kinds are common, so the comparison means something
  EXPECT_GT(simple, 1000);
  EXPECT_GT(refused, 1000);
}

}  // namespace
}  // namespace tightfit
