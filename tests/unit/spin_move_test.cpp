// Spin moves (src/detail/spin_move.hpp): the swing disc is the smallest enclosing circle (against a
// brute force over pairs and triples), point clearance is the exact distance to the forbidden set,
// the pattern search finds a round pocket's centre, and every motion of every spin chain is
// certified by the exact motion test, in the shipped keyhole's cavity at 0.5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/spin_move.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

Polygon random_star(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> radius(0.3, 2.0), jitter(-0.4, 0.4);
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5 + jitter(rng)) / n, r = radius(rng);
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

/// The smallest circle through two or three of the points that holds them all (O(n^4)).
double brute_force_enclosing_radius(const Polygon& p) {
  double best = INFINITY;
  auto holds = [&](Vec2 c, double r) {
    for (const Vec2& v : p)
      if (norm(v - c) > r * (1 + 1e-9) + 1e-12) return false;
    return true;
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Vec2 c = 0.5 * (p[i] + p[j]);
      if (holds(c, 0.5 * norm(p[j] - p[i]))) best = std::min(best, 0.5 * norm(p[j] - p[i]));
      for (std::size_t k = j + 1; k < p.size(); ++k) {
        const Vec2 ab = p[j] - p[i], ac = p[k] - p[i];
        const double d = 2.0 * cross(ab, ac);
        if (d == 0.0) continue;
        const Vec2 o{(ac.y * dot(ab, ab) - ab.y * dot(ac, ac)) / d, (ab.x * dot(ac, ac) - ac.x * dot(ab, ab)) / d};
        if (holds(p[i] + o, norm(o))) best = std::min(best, norm(o));
      }
    }
  return best;
}

TEST(SpinMove, SwingDiscIsTheSmallestEnclosingCircle) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Polygon p = random_star(rng, 3 + trial % 14);
    const detail::SwingDisc d = detail::swing_disc(p);
    for (const Vec2& v : p) EXPECT_LE(norm(v - d.centre), d.radius * (1 + 1e-12)) << "trial " << trial;
    EXPECT_NEAR(d.radius, brute_force_enclosing_radius(p), 1e-9 * d.radius) << "trial " << trial;
  }
}

Scene pocket_scene() {
  // A round pocket: the boundary is a 64-gon of radius 2 about (1, -1); a triangle stands in it.
  Scene s;
  s.name = "pocket";
  s.robot = {{-0.9, -0.2}, {0.9, -0.2}, {0.9, 0.2}, {-0.9, 0.2}};
  s.boundary_given = true;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * M_PI * i / 64;
    s.boundary.push_back({1.0 + 2.0 * std::cos(a), -1.0 + 2.0 * std::sin(a)});
  }
  s.obstacles.push_back({{0.7, 0.4}, {1.3, 0.4}, {1.0, 0.8}});
  s.start = {1.0, -1.0, 0.0};
  s.goal = {1.0, -1.0, 1.0};
  return s;
}

TEST(SpinMove, PointClearanceIsTheDistanceToTheForbiddenSet) {
  const Scene s = pocket_scene();
  const detail::PointClearance clearance(s);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 3.5);
  int free = 0, forbidden = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p{u(rng), u(rng) - 2.0};
    const bool inside = point_in_polygon(s.boundary, p) > 0 && point_in_polygon(s.obstacles[0], p) < 0;
    const double k = clearance(p);
    if (!inside) {
      EXPECT_EQ(k, -1.0);
      ++forbidden;
      continue;
    }
    ++free;
    double d = INFINITY;
    for (const Polygon* poly : {&s.boundary, &s.obstacles[0]})
      for (std::size_t e = 0; e < poly->size(); ++e)
        d = std::min(d, point_segment_distance(p, (*poly)[e], (*poly)[(e + 1) % poly->size()]));
    EXPECT_DOUBLE_EQ(k, d);
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(forbidden, 100);
}

TEST(SpinMove, PatternSearchFindsTheCentreOfARoundPocket) {
  Scene s = pocket_scene();
  s.obstacles.clear();
  const detail::PointClearance clearance(s);
  const double inscribed = 2.0 * std::cos(M_PI / 64);
  for (const Vec2 from : {Vec2{1.3, -1.2}, Vec2{0.6, -0.5}, Vec2{1.0, -1.0}}) {
    const detail::WidestPoint w = detail::widest_point_near(clearance, from, 1.0, 1e-9, INFINITY);
    EXPECT_NEAR(w.point.x, 1.0, 1e-6);
    EXPECT_NEAR(w.point.y, -1.0, 1e-6);
    EXPECT_NEAR(w.clearance, inscribed, 1e-6);
  }
  // Reach bounds the search: from 0.8 off the centre with reach 0.5 it gets 0.5 nearer.
  const detail::WidestPoint w = detail::widest_point_near(clearance, {1.8, -1.0}, 0.5, 1e-9, INFINITY);
  EXPECT_LE(norm(w.point - Vec2{1.8, -1.0}), 0.5 + 1e-12);
  EXPECT_NEAR(w.point.x, 1.3, 1e-6);
}

/// Every motion of every chain passes the exact motion test, and the chain ends turned as asked.
void expect_certified(const Scene& s, const Pose& base, std::size_t expect_chains) {
  const PoseChecker checker(s);
  const detail::PointClearance clearance(s);
  const detail::SwingDisc disc = detail::swing_disc(s.robot);
  detail::SpinSites sites;
  const auto site = sites.near(clearance, disc, place(base, disc.centre), 0.25 * disc.radius);
  ASSERT_TRUE(site.has_value()) << "no spin site near the base pose";
  EXPECT_GT(site->clearance, disc.radius);
  // A second query nearby gets the same site, found once.
  const auto again = sites.near(clearance, disc, place(base, disc.centre) + Vec2{1e-3, 0.0}, 0.25 * disc.radius);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->point, site->point);
  EXPECT_EQ(sites.size(), 1u);
  const std::vector<detail::SpinChain> chains = detail::spin_chains(*site, disc, checker, base);
  ASSERT_EQ(chains.size(), expect_chains);
  std::vector<double> turns;
  for (const detail::SpinChain& chain : chains) {
    ASSERT_FALSE(chain.empty());
    Pose at = base;
    for (const Pose& q : chain) {
      const MotionCheck m = check_motion(checker, at, q);
      ASSERT_TRUE(m.free) << "spin motion (" << at.x << ", " << at.y << ", " << at.theta << ") -> (" << q.x << ", "
                          << q.y << ", " << q.theta << ") collides";
      at = q;
    }
    turns.push_back(chain.back().theta - base.theta);
  }
  std::sort(turns.begin(), turns.end());
  for (std::size_t i = 0; i < turns.size(); ++i) {
    const int k = static_cast<int>(i) - static_cast<int>(turns.size() / 2);
    EXPECT_NEAR(turns[i], 2.0 * M_PI * (k < 0 ? k : k + 1) / 16, 1e-12);
  }
}

TEST(SpinMove, ChainsAreCertifiedInThePocket) {
  Scene s = pocket_scene();
  s.obstacles.clear();
  // The robot's swing disc (radius 0.922) fits about the pocket's centre; from 0.3 off it, the chain
  // first translates there.
  expect_certified(s, {1.3, -1.1, 0.4}, 16);
}

TEST(SpinMove, ChainsAreCertifiedInTheKeyholeCavityAtHalfAPercent) {
  const Scene s = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/keyhole_0.5.json");
  const detail::SwingDisc disc = detail::swing_disc(s.robot);
  const detail::PointClearance clearance(s);
  // The cavity's centre: the widest point near the middle of the scene's lock block.
  const detail::WidestPoint centre = detail::widest_point_near(clearance, {0.0, 0.0}, 1.0, 1e-9, INFINITY);
  ASSERT_GT(centre.clearance, disc.radius) << "the key's swing disc does not fit the cavity";
  // The key pointing down the entry slot (theta = -pi/2), its disc's centre 0.004 from the cavity's.
  const double theta = -M_PI / 2;
  const Vec2 o = centre.point + Vec2{0.004, 0.0} - rotate(disc.centre, theta);
  expect_certified(s, {o.x, o.y, theta}, 16);
  // In the slot, far above the cavity, there is no site within reach.
  const PoseChecker checker(s);
  const Pose in_slot{o.x, o.y + 2.0, theta};
  ASSERT_FALSE(checker.check(in_slot).collision);
  detail::SpinSites sites;
  EXPECT_FALSE(sites.near(clearance, disc, place(in_slot, disc.centre), 0.25 * disc.radius).has_value());
}

}  // namespace
}  // namespace tightfit
