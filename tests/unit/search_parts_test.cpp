// The search's parts, each on its own (src/detail/): the cell index (when a pose counts as explored),
// the budget (which limit stops the search, and why) and move generation (every move is a certified
// step out of the cell, and the guide move is free for the whole polygon).
#include <gtest/gtest.h>

#include <random>

#include "detail/cell_index.hpp"
#include "detail/heuristic_field.hpp"
#include "detail/move_generation.hpp"
#include "detail/search_budget.hpp"
#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// An open box with two obstacles and an L-shaped robot; the goal far to the right.
Scene test_scene() {
  Scene s;
  s.name = "search_parts";
  s.robot = {{-1.0, -0.5}, {1.0, -0.5}, {1.0, 0.5}, {0.0, 0.5}, {0.0, 0.0}, {-1.0, 0.0}};
  s.boundary = rect(-6, -6, 30, 6);
  s.boundary_given = true;
  s.obstacles.push_back(rect(-6, 1.2, 4, 1.4));
  s.obstacles.push_back(rect(8, -6, 9, 2));
  s.start = {0, 0, 0};
  s.goal = {25, 0, 0.3};
  return s;
}

CellContext context(const Scene& s, const FreeSpaceCover& cover) {
  CellContext ctx;
  ctx.scene = &s;
  ctx.cover = &cover;
  ctx.points = robot_points(s.robot, 0);
  ctx.pieces = convex_pieces(s.robot);
  ctx.radius = s.robot_radius();
  ctx.step = ctx.radius;
  ctx.tol = 1e-12 * 36;
  ctx.locate_tol = 1e-9 * s.robot_diameter();
  return ctx;
}

// ---- CellIndex --------------------------------------------------------------------------------

TEST(CellIndex, AFiledCellExploresItsInteriorButNotItsRangeSides) {
  const Scene s = test_scene();
  const FreeSpaceCover cover(s);
  const CellContext ctx = context(s, cover);
  const Pose base{0, 0, 0};
  const LinearizedCell cell(ctx, base);
  ASSERT_FALSE(cell.empty());
  detail::CellIndex index(ctx.radius, ctx.step, ctx.alpha_max, ctx.locate_tol);
  const CellName name = cell.name();
  const std::uint64_t digest = detail::name_digest(name);
  index.file(7, base, name, digest, cell);
  EXPECT_EQ(index.size(), 1);

  // The base itself and a small certified step inside: explored, for a child of another node ...
  const Pose inside{0.05, -0.02, 0.01};
  ASSERT_TRUE(cell.contains(inside));
  EXPECT_TRUE(index.explores(base, name, digest, /*parent=*/-1, false));
  EXPECT_TRUE(index.explores(inside, cell_name(ctx, inside), detail::name_digest(cell_name(ctx, inside)), -1, false));
  // ... but never for the cell's own child: a child lies on its parent's boundary.
  EXPECT_FALSE(index.explores(inside, name, digest, /*parent=*/7, false));
  // A pose on the side of the cell's rotation range starts the next range: not explored.
  const Pose turned{0, 0, ctx.alpha_max};
  EXPECT_FALSE(index.explores(turned, name, digest, -1, false));
  // Far away: not explored.
  const Pose far{20, 0, 0};
  EXPECT_FALSE(index.explores(far, cell_name(ctx, far), detail::name_digest(cell_name(ctx, far)), -1, false));

  // Careful: a cell of another name explores only the poses deep inside it.
  CellName other = name;
  other.regions.front() = -7;  // any other name
  const std::uint64_t other_digest = detail::name_digest(other);
  EXPECT_TRUE(index.explores(base, other, other_digest, -1, false));
  EXPECT_TRUE(index.explores(base, other, other_digest, -1, true));  // the base is deep inside
  const Vec3 fc = cell.polytope().facet_centroid(0);
  const Pose near_facet = cell.pose_at({0.999 * fc[0], 0.999 * fc[1], 0.999 * fc[2]});
  EXPECT_FALSE(index.explores(near_facet, other, other_digest, -1, true));

  EXPECT_GT(index.memory_bytes(), 0u);
  index.clear();
  EXPECT_EQ(index.size(), 0);
  EXPECT_FALSE(index.explores(base, name, digest, -1, false));
}

TEST(CellIndex, ExploredByAnyNameImpliesExploredByItsOwnName) {
  // explores_by_any_name lets the search skip naming a pose; it must never say "explored" where the
  // rule with the pose's own name would not.
  const Scene s = test_scene();
  const FreeSpaceCover cover(s);
  const CellContext ctx = context(s, cover);
  detail::CellIndex index(ctx.radius, ctx.step, ctx.alpha_max, ctx.locate_tol);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> x(-4, 7), y(-4, 0.4), th(-0.5, 0.5), small(-0.3, 0.3);
  std::vector<Pose> bases;
  for (int i = 0; bases.size() < 30 && i < 500; ++i) {
    const Pose b{x(rng), y(rng), th(rng)};
    if (check_pose(s, b).collision) continue;
    const LinearizedCell cell(ctx, b);
    if (cell.empty()) continue;
    index.file(static_cast<int>(bases.size()), b, cell.name(), detail::name_digest(cell.name()), cell);
    bases.push_back(b);
  }
  ASSERT_EQ(bases.size(), 30u);
  int by_any = 0, by_own = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose& b = bases[static_cast<std::size_t>(i) % bases.size()];
    const Pose q{b.x + small(rng), b.y + small(rng), b.theta + small(rng)};
    if (check_pose(s, q).collision) continue;
    const CellName name = cell_name(ctx, q);
    for (bool careful : {false, true}) {
      const bool any = index.explores_by_any_name(q, cell_range(ctx, q), -1, careful);
      const bool own = index.explores(q, name, detail::name_digest(name), -1, careful);
      by_any += any;
      by_own += own;
      if (any) {
        EXPECT_TRUE(own) << q.x << " " << q.y << " " << q.theta << " careful " << careful;
      }
    }
  }
  EXPECT_GT(by_any, 100);     // the shortcut is taken often ...
  EXPECT_GE(by_own, by_any);  // ... and the own-name rule explores at least as much
}

TEST(CellIndex, NameDigestSeparatesNames) {
  CellName a;
  a.regions = {1, 2, 3};
  CellName b = a;
  EXPECT_EQ(detail::name_digest(a), detail::name_digest(b));
  b.regions = {1, 3, 2};
  EXPECT_NE(detail::name_digest(a), detail::name_digest(b));
  b = a;
  b.angle_bucket = 1;
  EXPECT_NE(detail::name_digest(a), detail::name_digest(b));
  b = a;
  b.guards.push_back({4, 0, 1});
  EXPECT_NE(detail::name_digest(a), detail::name_digest(b));
}

// ---- SearchBudget -----------------------------------------------------------------------------

TEST(SearchBudget, EachLimitStopsWithItsOwnReason) {
  PlannerOptions o;
  o.max_nodes = 10;
  o.max_memory_mb = 1;
  {
    const Termination t;
    detail::SearchBudget b(o, t);
    EXPECT_EQ(b.exceeded(1000), detail::SearchBudget::Cause::none);
    EXPECT_TRUE(b.admit_node(9));
    EXPECT_FALSE(b.admit_node(10));
    EXPECT_TRUE(b.node_limit_hit());
    EXPECT_FALSE(b.admit_node(0));  // remembered
    EXPECT_EQ(b.exceeded(0), detail::SearchBudget::Cause::nodes);
    EXPECT_EQ(b.reason(detail::SearchBudget::Cause::nodes, 0, 10), "node limit of 10 cells reached");
  }
  {
    const Termination t;
    detail::SearchBudget b(o, t);
    EXPECT_EQ(b.exceeded(2u << 20), detail::SearchBudget::Cause::memory);
    EXPECT_EQ(b.reason(detail::SearchBudget::Cause::memory, 2u << 20, 5),
              "memory limit of 1 MiB reached (the search holds about 2 MiB in 5 nodes)");
  }
  {
    const Termination t(std::chrono::steady_clock::now() - std::chrono::seconds(1));
    detail::SearchBudget b(o, t);
    EXPECT_EQ(b.exceeded(0), detail::SearchBudget::Cause::time);
    EXPECT_EQ(b.reason(detail::SearchBudget::Cause::time, 0, 0), "time limit reached");
  }
  {
    Termination t;
    t.request_stop();
    detail::SearchBudget b(o, t);
    EXPECT_FALSE(b.admit_node(10));
    EXPECT_EQ(b.exceeded(2u << 20), detail::SearchBudget::Cause::stop_requested);  // first in order
    EXPECT_EQ(b.reason(detail::SearchBudget::Cause::stop_requested, 0, 0), "stopped on request");
  }
}

// ---- move generation --------------------------------------------------------------------------

TEST(MoveGeneration, EveryCertifiedMoveIsFreeForThePolygonAndLeavesTheBase) {
  const Scene s = test_scene();
  const FreeSpaceCover cover(s);
  const CellContext ctx = context(s, cover);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-4, 7), y(-4, 0.4), th(-0.5, 0.5);
  int cells = 0, moves = 0;
  for (int i = 0; i < 200 && cells < 40; ++i) {
    const Pose base{x(rng), y(rng), th(rng)};
    if (check_pose(s, base).collision) continue;
    const LinearizedCell cell(ctx, base);
    if (cell.empty()) continue;
    ++cells;
    const std::vector<Vec3> ms = detail::cell_moves(cell, ctx, s.goal);
    // Two per crossable facet, the two extreme rotations, and the goal ray.
    std::size_t crossable = 0;
    for (std::size_t f = 0; f < cell.polytope().facets.size(); ++f) crossable += cell.facet_is_crossable(f);
    const Polytope& P = cell.polytope();
    const std::size_t extremes = P.vertices.empty() ? 0 : 2;
    EXPECT_GE(ms.size(), 2 * crossable + extremes);
    EXPECT_LE(ms.size(), 2 * crossable + extremes + 1);
    if (extremes == 2) {
      // The extreme-rotation moves reach nine tenths of the way from the mean vertex to the cell's
      // least and greatest alpha.
      double lo = INFINITY, hi = -INFINITY, mean = 0.0;
      for (const Vec3& p : P.vertices) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]), mean += p[2];
      mean /= static_cast<double>(P.vertices.size());
      const Vec3& a = ms[2 * crossable];
      const Vec3& b = ms[2 * crossable + 1];
      EXPECT_NEAR(a[2], mean + 0.9 * (lo - mean), 1e-9);
      EXPECT_NEAR(b[2], mean + 0.9 * (hi - mean), 1e-9);
    }
    for (const Vec3& m : ms) {
      const double lambda = cell.step_fraction(m);
      if (lambda <= 0.0) continue;
      ++moves;
      const Pose q = cell.pose_at({lambda * m[0], lambda * m[1], lambda * m[2]});
      Scene seg = s;
      seg.start = base;
      seg.goal = q;
      const std::vector<Pose> path{base, q};
      EXPECT_TRUE(validate_path(seg, path).valid) << "move from (" << base.x << ", " << base.y << ", " << base.theta << ")";
    }
  }
  EXPECT_GE(cells, 20);
  EXPECT_GE(moves, 100);
}

TEST(MoveGeneration, TheGoalRayPointsAtTheGoalAndStaysInTheRange) {
  const Scene s = test_scene();
  const FreeSpaceCover cover(s);
  const CellContext ctx = context(s, cover);
  const LinearizedCell cell(ctx, s.start);
  const auto ray = detail::goal_ray(cell, ctx, s.goal);
  ASSERT_TRUE(ray.has_value());
  const Vec3 to_goal = cell.step_to(s.goal);
  // Parallel to the step to the goal, and within the cell's range.
  const double t = (*ray)[0] / to_goal[0];
  EXPECT_GT(t, 0.0);
  EXPECT_LE(t, 1.0);
  EXPECT_NEAR((*ray)[1], t * to_goal[1], 1e-12);
  EXPECT_NEAR((*ray)[2], t * to_goal[2], 1e-12);
  EXPECT_LE(std::fabs((*ray)[0]), ctx.step * (1 + 1e-12));
  EXPECT_LE(std::fabs((*ray)[2]), ctx.radius * ctx.alpha_max * (1 + 1e-12));
}

TEST(MoveGeneration, TheGuideMoveGoesFarAndIsFreeForThePolygon) {
  Scene s = test_scene();
  s.obstacles.erase(s.obstacles.begin());  // an open room with one wall across most of it
  const FreeSpaceCover cover(s);
  const detail::HeuristicField field(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  ASSERT_TRUE(field.available());
  const PoseChecker checker(s);
  int moved = 0;
  Pose q = s.start;
  // Follow guide moves from the start: each is a pure translation, free for the whole polygon, longer
  // than the minimum and down the field; near the wall at x = 8 they stop (the cells take over there).
  for (int i = 0; i < 20; ++i) {
    const auto next = detail::guide_move(field, checker, q, 1.5 * s.robot_radius());
    if (!next) break;
    EXPECT_EQ(next->theta, q.theta);
    EXPECT_GT(std::hypot(next->x - q.x, next->y - q.y), 1.5 * s.robot_radius());
    Scene seg = s;
    seg.start = q;
    seg.goal = *next;
    const std::vector<Pose> path{q, *next};
    EXPECT_TRUE(validate_path(seg, path).valid);
    EXPECT_LT(field.distance(*next), field.distance(q) - s.robot_radius());
    q = *next;
    ++moved;
  }
  EXPECT_GE(moved, 2);
  EXPECT_GT(q.x, 4.0);
  // With no field there is no guide move.
  detail::HeuristicFieldOptions stop;
  stop.termination.request_stop();
  const detail::HeuristicField none(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal, stop);
  EXPECT_FALSE(detail::guide_move(none, checker, s.start, 0.0).has_value());
}

/// A channel 0.4 wide between circles of radius 4.8 and 5.2 (64-gons), blocked by a wall across it
/// at the polar angle 0.5; a 0.4 x 0.2 block in it, long side along the channel.
Scene channel_scene() {
  Scene s;
  s.name = "channel";
  s.robot = rect(-0.2, -0.1, 0.2, 0.1);
  s.boundary_given = true;
  Polygon inner;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * M_PI * i / 64;
    s.boundary.push_back({5.2 * std::cos(a), 5.2 * std::sin(a)});
    inner.push_back({4.8 * std::cos(a), 4.8 * std::sin(a)});
  }
  s.obstacles.push_back(inner);
  s.obstacles.push_back({{4.6 * std::cos(0.5), 4.6 * std::sin(0.5)},
                         {4.6 * std::cos(0.5) + 0.1, 4.6 * std::sin(0.5) - 0.15},
                         {5.4 * std::cos(0.5) + 0.1, 5.4 * std::sin(0.5) - 0.15},
                         {5.4 * std::cos(0.5), 5.4 * std::sin(0.5)}});
  s.start = {5.0, 0.0, M_PI / 2};
  s.goal = s.start;
  return s;
}

Pose on_channel(double angle) { return {5.0 * std::cos(angle), 5.0 * std::sin(angle), M_PI / 2 + angle}; }

TEST(MoveGeneration, TheContinuationFollowsTheArcUntilTheWall) {
  const Scene s = channel_scene();
  const PoseChecker checker(s);
  ASSERT_FALSE(checker.check(on_channel(0.0)).collision);
  // A turn by 0.02 about the channel's centre, repeated: every pose on the arc, 0.02 further on each
  // time, each motion certified, and the last short of the wall.
  const std::vector<Pose> chain = detail::continued_motion(checker, on_channel(-0.02), on_channel(0.0));
  ASSERT_EQ(chain.size(), static_cast<std::size_t>(detail::kContinuationRepeats));
  std::vector<Pose> path{on_channel(0.0)};
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const Pose want = on_channel(0.02 * static_cast<double>(k + 1));
    EXPECT_NEAR(chain[k].x, want.x, 1e-9);
    EXPECT_NEAR(chain[k].y, want.y, 1e-9);
    EXPECT_NEAR(chain[k].theta, want.theta, 1e-12);
    path.push_back(chain[k]);
  }
  Scene seg = s;
  seg.start = path.front();
  seg.goal = path.back();
  EXPECT_TRUE(validate_path(seg, path).valid);
  // Longer steps reach the wall: the chain stops at the last pose before it.
  const std::vector<Pose> far = detail::continued_motion(checker, on_channel(-0.1), on_channel(0.0), 100);
  ASSERT_FALSE(far.empty());
  EXPECT_LT(far.size(), 5u);
  EXPECT_LT(far.back().theta - M_PI / 2, 0.5);
  EXPECT_FALSE(check_motion(checker, far.back(), on_channel(far.back().theta - M_PI / 2 + 0.1)).free);
  // The theta bound, and a motion that leaves the channel at once, give nothing.
  EXPECT_TRUE(detail::continued_motion(checker, on_channel(-0.02), on_channel(0.0), 16, -INFINITY, M_PI / 2 + 0.01).empty());
  const Pose outwards{5.05, 0.0, M_PI / 2};
  EXPECT_TRUE(detail::continued_motion(checker, on_channel(0.0), outwards).empty());
}

TEST(MoveGeneration, ArcCentresAreTheWallsCentresOfCurvature) {
  const Scene s = channel_scene();
  const std::vector<detail::ArcCentre> arcs = detail::arc_centres(s);
  ASSERT_EQ(arcs.size(), 1u) << "the channel's two walls share their centre; the end wall has none";
  EXPECT_NEAR(arcs[0].centre.x, 0.0, 1e-9);
  EXPECT_NEAR(arcs[0].centre.y, 0.0, 1e-9);
  EXPECT_NEAR(arcs[0].r_lo, 4.8, 1e-9);
  EXPECT_NEAR(arcs[0].r_hi, 5.2, 1e-9);
  // Rectangles (four concyclic corners) and a hexagon's 60-degree turns are no arcs.
  Scene boxes = test_scene();
  boxes.obstacles.push_back({{10, 0}, {11, 0}, {11.5, 0.87}, {11, 1.73}, {10, 1.73}, {9.5, 0.87}});
  EXPECT_TRUE(detail::arc_centres(boxes).empty());
}

TEST(MoveGeneration, TheArcMoveFollowsTheWallsUntilTheWall) {
  const Scene s = channel_scene();
  const PoseChecker checker(s);
  // From a pose on the channel, turns of 0.03 about its centre: exact on the arc, certified, and
  // stopped short of the end wall at the polar angle 0.5.
  const std::vector<Pose> chain = detail::arc_motion(checker, on_channel(0.0), {0.0, 0.0}, 0.03, 100, -INFINITY, INFINITY);
  ASSERT_GE(chain.size(), 10u);
  std::vector<Pose> path{on_channel(0.0)};
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const Pose want = on_channel(0.03 * static_cast<double>(k + 1));
    EXPECT_NEAR(chain[k].x, want.x, 1e-9);
    EXPECT_NEAR(chain[k].y, want.y, 1e-9);
    path.push_back(chain[k]);
  }
  EXPECT_LT(chain.back().theta - M_PI / 2, 0.5);
  Scene seg = s;
  seg.start = path.front();
  seg.goal = path.back();
  EXPECT_TRUE(validate_path(seg, path).valid);
  // The turn after the last collides with the end wall.
  const Pose last = chain.back();
  EXPECT_FALSE(check_motion(checker, last, on_channel(last.theta - M_PI / 2 + 0.03)).free);
}

TEST(MoveGeneration, TheContinuationOfATranslationGoesStraight) {
  const Scene s = test_scene();
  const PoseChecker checker(s);
  const Pose a = s.start, b{s.start.x + 0.05, s.start.y, s.start.theta};
  ASSERT_FALSE(checker.check(b).collision);
  const std::vector<Pose> chain = detail::continued_motion(checker, a, b, 8);
  ASSERT_FALSE(chain.empty());
  for (std::size_t k = 0; k < chain.size(); ++k) {
    EXPECT_NEAR(chain[k].x, b.x + 0.05 * static_cast<double>(k + 1), 1e-12);
    EXPECT_EQ(chain[k].y, b.y);
    EXPECT_EQ(chain[k].theta, b.theta);
  }
}

}  // namespace
}  // namespace tightfit
