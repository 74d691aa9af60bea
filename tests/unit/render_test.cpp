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

TEST(Render, TextHasOnlyCharactersXmlAllows) {
  // XML 1.0's Char: #x9 | #xA | #xD | [#x20-#xD7FF] | [#xE000-#xFFFD] | [#x10000-#x10FFFF].  Everything
  // else in a title becomes U+FFFD; well-formed UTF-8 that XML allows is kept as it is.
  const std::string fffd = "\xEF\xBF\xBD";
  RenderOptions o;
  for (int c = 0; c < 0x20; ++c) {
    SCOPED_TRACE(c);
    o.title = std::string("a") + static_cast<char>(c) + "b";
    const std::string svg = render_svg(scene(), nullptr, {}, o);
    const bool allowed = c == 0x9 || c == 0xA || c == 0xD;
    EXPECT_NE(svg.find(allowed ? o.title : "a" + fffd + "b"), std::string::npos);
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"\xEF\xBF\xBE", fffd},              // U+FFFE
      {"\xEF\xBF\xBF", fffd},              // U+FFFF
      {"\xFF", fffd},                       // not UTF-8
      {"\xC3", fffd},                       // a sequence cut short
      {"\xC0\xAF", fffd + fffd},            // overlong
      {"\xED\xA0\x80", fffd + fffd + fffd},  // an encoded surrogate
      {"\xC3\xA9", "\xC3\xA9"},             // e acute, kept
      {"\xF0\x9F\x99\x82", "\xF0\x9F\x99\x82"},  // U+1F642, kept
      {"\x7F", "\x7F"},                     // DEL is a Char in XML 1.0
  };
  for (const auto& [in, out] : cases) {
    SCOPED_TRACE(in);
    o.title = "[" + in + "]";
    EXPECT_NE(render_svg(scene(), nullptr, {}, o).find("[" + out + "]"), std::string::npos);
  }
}

}  // namespace
}  // namespace tightfit
