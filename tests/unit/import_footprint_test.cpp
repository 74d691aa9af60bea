// The footprint of a mesh (src/import/footprint.hpp): exact unions of projected triangles, holes cut
// into simple polygons, rings that touch themselves split, a robot of several pieces joined.
#include <gtest/gtest.h>

#include "canonical_rings.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "import/footprint.hpp"
#include "tightfit/scene.hpp"

namespace tightfit::import_detail {
namespace {

using tightfit_support::canonical;

/// Two triangles per axis-aligned rectangle, the second one clockwise (orientation must not matter).
void add_rect(std::vector<Triangle>& t, double x0, double y0, double x1, double y1) {
  t.push_back({{x0, y0}, {x1, y0}, {x1, y1}});
  t.push_back({{x0, y0}, {x0, y1}, {x1, y1}});
}

/// The scene loader's verdict on the polygon as an obstacle: "" when it is a valid simple polygon.
std::string loader_error(const Polygon& p) {
  nlohmann::json ring = nlohmann::json::array();
  for (const Vec2& v : p) ring.push_back({v.x, v.y});
  const nlohmann::json scene = {{"robot", {{0, 0}, {1, 0}, {0, 1}}}, {"obstacles", {ring}},
                                {"start", {0, 0, 0}}, {"goal", {0, 0, 0}}};
  try {
    (void)parse_scene(scene);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

double total_area(const std::vector<Polygon>& ps) {
  double a = 0.0;
  for (const Polygon& p : ps) a += signed_area(p);
  return a;
}

TEST(ImportFootprint, OverlappingSquaresUniteExactly) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 4, 4);
  add_rect(t, 2, 2, 6, 6);
  const std::vector<Region> r = union_of_triangles(t);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].holes.empty());
  EXPECT_EQ(canonical(r[0].outer), (Polygon{{0, 0}, {4, 0}, {4, 2}, {6, 2}, {6, 6}, {2, 6}, {2, 4}, {0, 4}}));
}

TEST(ImportFootprint, TopAndBottomFacesAndZeroAreaSidesGiveTheOutline) {
  // A T-junction (the second rectangle's edge ends inside the first's) and side faces of zero area.
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 2, 1);
  add_rect(t, 1, 1, 3, 2);
  add_rect(t, 0, 0, 2, 1);  // the bottom face, projected onto the top
  add_rect(t, 1, 1, 3, 2);
  t.push_back({{0, 0}, {2, 0}, {2, 0}});  // a side face seen edge-on
  t.push_back({{0, 0}, {1, 0}, {2, 0}});
  const std::vector<Region> r = union_of_triangles(t);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(canonical(r[0].outer), (Polygon{{0, 0}, {2, 0}, {2, 1}, {3, 1}, {3, 2}, {1, 2}, {1, 1}, {0, 1}}));
}

TEST(ImportFootprint, NoAreaGivesNothing) {
  EXPECT_TRUE(union_of_triangles(std::vector<Triangle>{}).empty());
  EXPECT_TRUE(union_of_triangles(std::vector<Triangle>{{{0, 0}, {1, 1}, {2, 2}}}).empty());
  EXPECT_EQ(single_polygon(std::vector<Triangle>{{{0, 0}, {1, 0}, {2, 0}}}, 1.0).pieces, 0u);
}

TEST(ImportFootprint, SeparatePiecesStaySeparate) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 1, 1);
  add_rect(t, 3, 0, 4, 1);
  const std::vector<Polygon> p = cut_into_simple_polygons(union_of_triangles(t));
  EXPECT_EQ(canonical(p), (std::vector<Polygon>{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{3, 0}, {4, 0}, {4, 1}, {3, 1}}}));
}

TEST(ImportFootprint, AFrameIsCutThroughTheMiddleOfItsHole) {
  std::vector<Triangle> t;  // [0, 10]^2 without (2, 8)^2, from four overlapping walls
  add_rect(t, 0, 0, 10, 2);
  add_rect(t, 0, 8, 10, 10);
  add_rect(t, 0, 0, 2, 10);
  add_rect(t, 8, 0, 10, 10);
  const std::vector<Region> r = union_of_triangles(t);
  ASSERT_EQ(r.size(), 1u);
  ASSERT_EQ(r[0].holes.size(), 1u);
  EXPECT_LT(signed_area(r[0].holes[0]), 0.0);
  const std::vector<Polygon> p = cut_into_simple_polygons(r);
  EXPECT_EQ(canonical(p), (std::vector<Polygon>{
                              {{0, 0}, {5, 0}, {5, 2}, {2, 2}, {2, 8}, {5, 8}, {5, 10}, {0, 10}},
                              {{5, 0}, {10, 0}, {10, 10}, {5, 10}, {5, 8}, {8, 8}, {8, 2}, {5, 2}},
                          }));
}

TEST(ImportFootprint, AnIslandInAHoleIsAPolygonOfItsOwn) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 10, 2);
  add_rect(t, 0, 8, 10, 10);
  add_rect(t, 0, 0, 2, 10);
  add_rect(t, 8, 0, 10, 10);
  add_rect(t, 4, 4, 6, 6);
  const std::vector<Polygon> p = cut_into_simple_polygons(union_of_triangles(t));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(total_area(p), 100.0 - 36.0 + 4.0);
  EXPECT_EQ(canonical(p)[1], (Polygon{{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
}

TEST(ImportFootprint, AHoleTouchingTheOuterRingIsSplitWhereItTouches) {
  // The left wall narrows to nothing at (0, 5), where the hole's vertex meets the outer edge x = 0 (as
  // the RandomPolygons frame does in a corner): the scene loader refuses a ring touching itself, so
  // the left slab must come out as two polygons meeting at that point.
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 10, 2);
  add_rect(t, 0, 8, 10, 10);
  add_rect(t, 8, 0, 10, 10);
  t.push_back({{0, 2}, {2, 2}, {0, 5}});
  t.push_back({{0, 5}, {2, 8}, {0, 8}});
  const std::vector<Polygon> p = cut_into_simple_polygons(union_of_triangles(t));
  EXPECT_EQ(canonical(p), (std::vector<Polygon>{
                              {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {0, 5}},
                              {{0, 5}, {2, 8}, {4, 8}, {4, 10}, {0, 10}},
                              {{4, 0}, {10, 0}, {10, 10}, {4, 10}, {4, 8}, {8, 8}, {8, 2}, {4, 2}},
                          }));
  for (const Polygon& q : p) EXPECT_EQ(loader_error(q), "");
}

TEST(ImportFootprint, SquaresMeetingAtACornerAreTwoPolygons) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 1, 1);
  add_rect(t, 1, 1, 2, 2);
  const std::vector<Polygon> p = cut_into_simple_polygons(union_of_triangles(t));
  EXPECT_EQ(canonical(p), (std::vector<Polygon>{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 1}, {2, 1}, {2, 2}, {1, 2}}}));
  const SinglePolygon s = single_polygon(t, 0.0);
  EXPECT_EQ(s.pieces, 2u);
  EXPECT_TRUE(s.polygon.empty());
}

TEST(ImportFootprint, SkewedTopAndBottomFacesGiveOneSimplePolygon) {
  // An extrusion whose bottom face is shifted by (2^-10, 2^-11) (SketchUp's BugTrap walls are skewed
  // like this, by about 2e-3): the footprint is the union of both faces, one simple polygon.
  const double dx = std::ldexp(1.0, -10), dy = std::ldexp(1.0, -11);
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 4, 1);
  add_rect(t, dx, dy, 4 + dx, 1 + dy);
  const std::vector<Polygon> p = cut_into_simple_polygons(union_of_triangles(t));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(loader_error(p[0]), "");
  EXPECT_EQ(canonical(p[0]),
            (Polygon{{0, 0}, {4, 0}, {4, dy}, {4 + dx, dy}, {4 + dx, 1 + dy}, {dx, 1 + dy}, {dx, 1}, {0, 1}}));
}

TEST(ImportFootprint, SinglePolygonOfOnePieceIsItsOutline) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 2, 1);
  add_rect(t, 1, 1, 3, 2);
  const SinglePolygon s = single_polygon(t, 1.0);
  EXPECT_EQ(s.pieces, 1u);
  EXPECT_EQ(s.holes, 0u);
  EXPECT_EQ(s.closed_gap, 0.0);
  EXPECT_EQ(canonical(s.polygon), (Polygon{{0, 0}, {2, 0}, {2, 1}, {3, 1}, {3, 2}, {1, 2}, {1, 1}, {0, 1}}));
}

TEST(ImportFootprint, PiecesAGapApartAreJoinedByTheSmallestClosing) {
  // Two bars 0.125 apart (OMPL.app's Barriers robot is three bars 0.07 and 0.17 apart).  max_gap 1:
  // the closings tried are 1/2^16, ..., 1/16 (too narrow), 1/8, which joins them: grown by 1/16 each,
  // the bars touch along an edge, and touching pieces unite.
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 40, 10);
  add_rect(t, 0, 10.125, 40, 20.125);
  const SinglePolygon s = single_polygon(t, 1.0);
  EXPECT_EQ(s.pieces, 2u);
  EXPECT_EQ(s.holes, 0u);
  EXPECT_EQ(s.closed_gap, 0.125);
  EXPECT_EQ(canonical(s.polygon), (Polygon{{0, 0}, {40, 0}, {40, 20.125}, {0, 20.125}}));
}

TEST(ImportFootprint, PiecesFartherApartThanMaxGapAreNotJoined) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 40, 10);
  add_rect(t, 0, 12, 40, 22);
  const SinglePolygon s = single_polygon(t, 1.0);
  EXPECT_EQ(s.pieces, 2u);
  EXPECT_TRUE(s.polygon.empty());
}

TEST(ImportFootprint, AJoinedFootprintContainsEveryPiece) {
  // Slanted bars: the mitred offsets round to the grid, so the closing is united with the pieces.
  std::vector<Triangle> t;
  t.push_back({{0, 0}, {10, 1}, {10, 3}});
  t.push_back({{0, 0}, {10, 3}, {0, 2}});
  t.push_back({{0, 2.05}, {10, 3.05}, {10, 5}});
  t.push_back({{0, 2.05}, {10, 5}, {0, 4}});
  const SinglePolygon s = single_polygon(t, 0.5);
  ASSERT_FALSE(s.polygon.empty());
  EXPECT_EQ(s.pieces, 2u);
  EXPECT_GT(s.closed_gap, 0.05);
  EXPECT_EQ(loader_error(s.polygon), "");
  for (const Triangle& tri : t)
    for (const Vec2& v : {tri.a, tri.b, tri.c}) EXPECT_GE(point_in_polygon(s.polygon, v, 1e-12), 0) << v.x << " " << v.y;
}

TEST(ImportFootprint, ARingIsOnePieceWithAHole) {
  std::vector<Triangle> t;
  add_rect(t, 0, 0, 10, 2);
  add_rect(t, 0, 8, 10, 10);
  add_rect(t, 0, 0, 2, 10);
  add_rect(t, 8, 0, 10, 10);
  const SinglePolygon s = single_polygon(t, 0.1);
  EXPECT_EQ(s.pieces, 1u);
  EXPECT_EQ(s.holes, 1u);
  EXPECT_TRUE(s.polygon.empty());
}

}  // namespace
}  // namespace tightfit::import_detail
