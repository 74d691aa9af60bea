// Spin moves (src/detail/spin_move.hpp): the swing disc is the smallest enclosing circle (against a
// brute force over pairs and triples), point clearance is the exact distance to the forbidden set,
// the pattern search finds a round pocket's centre, the scene's sites are its pockets, and every
// motion of every spin chain is certified by the exact motion test, in the shipped keyhole's
// cavity at 0.5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/heuristic_field.hpp"
#include "detail/spin_move.hpp"
#include "tightfit/cover.hpp"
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
    EXPECT_DOUBLE_EQ(clearance.distance(p), d);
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

detail::SpinSites scene_sites(const Scene& s) {
  const FreeSpaceCover cover(s);
  const detail::HeuristicGrid grid = detail::build_heuristic_grid(s, cover, detail::inscribed_disc(s.robot));
  const detail::SpinSites sites = detail::find_spin_sites(grid, detail::swing_disc(s.robot), detail::PointClearance(s));
  EXPECT_TRUE(sites.complete);
  return sites;
}

TEST(SpinMove, SitesAreThePocketsWhereTheSwingDiscFits) {
  Scene s = pocket_scene();
  s.obstacles.clear();
  const detail::SpinSites sites = scene_sites(s);
  ASSERT_EQ(sites.sites.size(), 1u);
  EXPECT_NEAR(sites.sites[0].point.x, 1.0, 1e-3);
  EXPECT_NEAR(sites.sites[0].point.y, -1.0, 1e-3);
  // A robot wider than the pocket has no site.
  for (Vec2& v : s.robot) v = 2.5 * v;
  EXPECT_TRUE(scene_sites(s).sites.empty());
  // The keyhole at 0.5 %: the cavity's centre (the origin) and the two rooms, each exact.
  const Scene k = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/keyhole_0.5.json");
  const detail::SpinSites key = scene_sites(k);
  const detail::SwingDisc disc = detail::swing_disc(k.robot);
  const detail::PointClearance clearance(k);
  ASSERT_EQ(key.sites.size(), 3u);
  for (const detail::SpinSite& site : key.sites) {
    EXPECT_DOUBLE_EQ(site.clearance, clearance(site.point));
    EXPECT_GT(site.clearance, disc.radius);
  }
  const auto near = detail::sites_near(key, {0.0, 0.5}, 3.0 * disc.radius);
  ASSERT_FALSE(near.empty());
  EXPECT_LT(norm(near.front()->point), 1e-3) << "the nearest site is not the cavity's centre";
  for (std::size_t i = 1; i < near.size(); ++i)
    EXPECT_LE(norm(near[i - 1]->point - Vec2{0.0, 0.5}), norm(near[i]->point - Vec2{0.0, 0.5}));
}

/// Every motion of every chain passes the exact motion test, and the chain ends turned as asked.
void expect_certified(const Scene& s, const Pose& base, std::size_t expect_chains) {
  const PoseChecker checker(s);
  const detail::PointClearance clearance(s);
  const detail::SwingDisc disc = detail::swing_disc(s.robot);
  const detail::SpinSites sites = scene_sites(s);
  const auto near = detail::sites_near(sites, place(base, disc.centre), 2.0 * disc.radius);
  ASSERT_FALSE(near.empty()) << "no spin site near the base pose";
  const detail::SpinSite& site = *near.front();
  EXPECT_GT(site.clearance, disc.radius);
  const std::vector<detail::SpinChain> chains = detail::spin_chains(site, disc, checker, base);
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
  // Straight up the entry slot the key is centred on the cavity by one translation down it.
  const PoseChecker checker(s);
  const Pose in_slot{o.x, o.y + 2.0, theta};
  ASSERT_FALSE(checker.check(in_slot).collision);
  expect_certified(s, in_slot, 16);
}

}  // namespace
}  // namespace tightfit
