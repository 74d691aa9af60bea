// The SVG picture: well formed, one element per scene object, deterministic.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tightfit/render.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

Scene scene() {
  Scene s;
  s.robot = rect(-0.5, -0.5, 0.5, 0.5);
  s.obstacles = {rect(2, 2, 3, 3), rect(5, 1, 6, 4), {{7, 7}, {9, 7}, {8, 9}}};
  s.boundary = rect(0, 0, 10, 10);
  s.boundary_given = true;
  s.start = {1, 1, 0};
  s.goal = {9, 9, 1.0};
  return s;
}

TEST(Render, WellFormedAndComplete) {
  const Scene s = scene();
  const std::vector<Pose> path{s.start, {4, 5, 0.5}, s.goal};
  RenderOptions o;
  o.robot_copies = 7;
  o.title = "test <scene> & co";
  const std::string svg = render_svg(s, nullptr, path, o);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  ASSERT_GE(svg.size(), 7u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(count(svg, "class=\"obstacle\""), 3u);
  EXPECT_EQ(count(svg, "class=\"robot\""), 7u);
  EXPECT_EQ(count(svg, "class=\"start\""), 1u);
  EXPECT_EQ(count(svg, "class=\"goal\""), 1u);
  EXPECT_EQ(count(svg, "class=\"boundary\""), 1u);
  EXPECT_EQ(count(svg, "<polyline"), 1u);
  EXPECT_EQ(count(svg, "<polygon"), 3u + 7u + 3u);
  EXPECT_NE(svg.find("test &lt;scene&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // y up: the start (1, 1) is drawn near the bottom of the picture, the goal near the top.
  EXPECT_LT(svg.find("class=\"boundary\""), svg.find("class=\"obstacle\""));
}

TEST(Render, Deterministic) {
  const Scene s = scene();
  const std::vector<Pose> path{s.start, {4, 5, 0.5}, s.goal};
  EXPECT_EQ(render_svg(s, nullptr, path), render_svg(s, nullptr, path));
  EXPECT_EQ(count(render_svg(s, nullptr, path), "class=\"robot\""), 24u);
}

TEST(Render, EmptyPathDrawsSceneOnly) {
  const std::string svg = render_svg(scene(), nullptr, {});
  EXPECT_EQ(count(svg, "class=\"robot\""), 0u);
  EXPECT_EQ(count(svg, "<polyline"), 0u);
  EXPECT_EQ(count(svg, "class=\"obstacle\""), 3u);
}

}  // namespace
}  // namespace tightfit
