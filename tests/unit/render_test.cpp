// The SVG picture: well formed, one element per scene object, deterministic; its legend, title band,
// scale bar and layers; the player's page.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "tightfit/planner.hpp"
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

namespace tightfit {
namespace {

/// The attribute `name` of the first element that has class `cls` (empty when there is none).
std::string attribute_of(const std::string& svg, const std::string& cls, const std::string& name) {
  const std::size_t at = svg.find("class=\"" + cls + "\"");
  if (at == std::string::npos) return "";
  const std::size_t open = svg.rfind('<', at), close = svg.find('>', at);
  const std::string element = svg.substr(open, close - open);
  const std::size_t a = element.find(" " + name + "=\"");
  if (a == std::string::npos) return "";
  const std::size_t b = a + name.size() + 3;
  return element.substr(b, element.find('"', b) - b);
}

/// A unit square passing under a wall 0.005 above its top edge (1 % of its diameter is 0.0141), and
/// the same scene with the wall 0.1 above it.
Scene wall_scene(double gap) {
  Scene s;
  s.robot = rect(-0.5, -0.5, 0.5, 0.5);
  s.obstacles = {rect(4, 5.5 + gap, 6, 7)};
  s.boundary = rect(0, 0, 10, 10);
  s.boundary_given = true;
  s.start = {2, 5, 0};
  s.goal = {8, 5, 0};
  return s;
}

TEST(Render, LegendNamesEveryColourDrawnAndOnlyThose) {
  const Scene s = scene();
  const std::vector<Pose> path{s.start, {4, 5, 0.5}, s.goal};
  RenderOptions o;
  const std::string plain = render_svg(s, nullptr, path, o);
  for (const char* label : {"boundary", "obstacle", "robot at the start", "robot at the goal", "robot along the path (24 copies)",
                            "path of the robot&apos;s origin"})
    EXPECT_NE(plain.find(std::string(">") + label + "</text>"), std::string::npos) << label;
  for (const char* absent : {"cover region", "swept area", "clearance &lt;"}) EXPECT_EQ(plain.find(absent), std::string::npos) << absent;
  o.show_swept = o.show_contacts = true;
  const std::string layered = render_svg(s, nullptr, path, o);
  EXPECT_NE(layered.find(">swept area (union of "), std::string::npos);
  EXPECT_NE(layered.find(">clearance &lt; 1 % of the robot&apos;s diameter ("), std::string::npos);
  o.show_legend = false;
  EXPECT_EQ(render_svg(s, nullptr, path, o).find("class=\"legend\""), std::string::npos);
}

TEST(Render, CoverLayerAndItsLegendNeedACover) {
  const Scene s = scene();
  CellPlanner planner(s);
  planner.setup();
  ASSERT_NE(planner.cover(), nullptr);
  RenderOptions o;
  ASSERT_EQ(set_layers("cover", o), "");
  const std::string with = render_svg(s, planner.cover(), {}, o);
  EXPECT_EQ(count(with, "class=\"region-"), planner.cover()->regions().size());
  EXPECT_NE(with.find(">cover region, vertical family</text>"), std::string::npos);
  const std::string without = render_svg(s, nullptr, {}, o);
  EXPECT_EQ(count(without, "class=\"region-"), 0u);
  EXPECT_EQ(without.find("cover region"), std::string::npos);
}

TEST(Render, TitleFitsItsBandBesideTheScaleBar) {
  // The title band is drawn in px (a group scaled to scene units): 36 px high, as wide as the picture.
  const Scene s = scene();
  RenderOptions o;
  for (const std::size_t n : {5u, 60u, 400u}) {
    SCOPED_TRACE(n);
    o.title = std::string(n, 'W');
    const std::string svg = render_svg(s, nullptr, {}, o);
    const double font_px = std::stod(attribute_of(svg, "title", "font-size"));
    EXPECT_LE(font_px, 16.0);
    // The title's estimated extent (0.58 em a glyph) ends left of the scale bar's label, whose right
    // end is at its x (text-anchor end) and which is as wide as its 12 px glyphs.
    const double x = std::stod(attribute_of(svg, "title", "x"));
    const std::size_t label = svg.find("text-anchor=\"end\"");
    ASSERT_NE(label, std::string::npos);
    const double label_right = std::stod(svg.substr(svg.rfind("x=\"", label) + 3));
    const std::string label_text = svg.substr(svg.find('>', label) + 1, svg.find('<', label) - svg.find('>', label) - 1);
    EXPECT_EQ(label_text, "2 units");
    const double label_left = label_right - 0.58 * 12.0 * static_cast<double>(label_text.size());
    if (font_px > 4.0) EXPECT_LE(x + 0.58 * font_px * static_cast<double>(n), label_left);
    else EXPECT_GT(n, 100u);  // only a title of hundreds of glyphs is shrunk to the smallest size
    // The baseline is inside the band, its glyphs clear of its top and of the scene's frame below.
    const double y = std::stod(attribute_of(svg, "title", "y"));
    EXPECT_GT(y - font_px, 0.0);
    EXPECT_LT(y + 0.3 * font_px, 36.0);
    // The band sits above the scene: translated by the header's height in scene units.
    const std::size_t band = svg.find("class=\"title-band\" transform=\"translate(0,-");
    EXPECT_NE(band, std::string::npos);
  }
}

TEST(Render, ScaleBarIsARoundLengthAtMostAFifthOfTheView) {
  const std::string svg = render_svg(scene(), nullptr, {});
  const std::size_t g = svg.find("class=\"scale-bar\"");
  ASSERT_NE(g, std::string::npos);
  const std::size_t l = svg.find("<line", g);
  const double x1 = std::stod(svg.substr(svg.find("x1=\"", l) + 4)), x2 = std::stod(svg.substr(svg.find("x2=\"", l) + 4));
  // In px; the view is the 10 x 10 box plus 3 % margins, 10.6 wide in 900 px, so 2 units are 169.8 px.
  EXPECT_NEAR((x2 - x1) * 10.6 / 900.0, 2.0, 1e-4);  // the coordinates have 6 significant digits
  EXPECT_NE(svg.find(">2 units</text>"), std::string::npos);
}

TEST(Render, SetLayersReadsAListAndNamesAnUnknownLayer) {
  RenderOptions o;
  EXPECT_EQ(set_layers("cover,swept,contacts", o), "");
  EXPECT_TRUE(o.show_cover && o.show_swept && o.show_contacts);
  EXPECT_EQ(set_layers("swept,swept", o), "");
  EXPECT_TRUE(!o.show_cover && o.show_swept && !o.show_contacts);
  EXPECT_EQ(set_layers("none", o), "");
  EXPECT_TRUE(!o.show_cover && !o.show_swept && !o.show_contacts);
  EXPECT_EQ(set_layers("cover,sweep", o), "unknown layer \"sweep\" (known: cover, swept, contacts, none)");
}

TEST(Render, CopiesFollowThePathLength) {
  const Scene s = wall_scene(0.1);
  const std::vector<Pose> path{s.start, s.goal};  // 6 long; the diameter is sqrt(2)
  EXPECT_EQ(copies_for_path(s, path), 3);         // round(6 / 1.414) - 1
  RenderOptions o;
  o.robot_copies = RenderOptions::auto_copies;
  EXPECT_EQ(count(render_svg(s, nullptr, path, o), "class=\"robot\""), 3u);
  const std::vector<Pose> back_and_forth{s.start, s.goal, s.start, s.goal, s.start, s.goal, s.start, s.goal,
                                         s.start, s.goal, s.start, s.goal, s.start, s.goal, s.start, s.goal};
  EXPECT_EQ(copies_for_path(s, back_and_forth), RenderOptions::max_auto_copies);
  EXPECT_EQ(copies_for_path(s, std::vector<Pose>{s.start}), 0);
}

TEST(Render, DensePosesMoveNoRobotPointFartherThanTheSpacing) {
  const Scene s = scene();
  const std::vector<Pose> path{s.start, {4, 5, 0.5}, {4, 5, -2.0}, s.goal};
  const double spacing = swept_spacing(s, path);
  EXPECT_GE(spacing, s.robot_diameter() / 50.0);
  const std::vector<Pose> dense = dense_poses(s, path, spacing);
  const double r = s.robot_radius();
  std::size_t next = 0;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (next < path.size() && dense[i].x == path[next].x && dense[i].y == path[next].y && dense[i].theta == path[next].theta) ++next;
    if (i == 0) continue;
    const double moved = std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y) +
                         r * std::abs(dense[i].theta - dense[i - 1].theta);
    EXPECT_LE(moved, spacing * (1 + 1e-12));
  }
  EXPECT_EQ(next, path.size());  // every path pose is among them, in order
  RenderOptions o;
  o.show_swept = true;
  EXPECT_EQ(count(render_svg(s, nullptr, path, o), "class=\"swept\""), dense.size());
}

TEST(Render, ContactsAreWhereTheRobotPassesWithinOnePercentOfItsDiameter) {
  const Scene tight = wall_scene(0.005);
  const std::vector<Pose> path{tight.start, tight.goal};
  const double threshold = 0.01 * tight.robot_diameter();
  const std::vector<Vec2> contacts = contact_points(tight, path, threshold);
  ASSERT_FALSE(contacts.empty());
  const Polygon& wall = tight.obstacles[0];
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec2& p : contacts) {
    double d = INFINITY;
    for (std::size_t j = 0; j < wall.size(); ++j) d = std::min(d, point_segment_distance(p, wall[j], wall[(j + 1) % wall.size()]));
    EXPECT_LT(d, threshold) << p.x << " " << p.y;
    lo = std::min(lo, p.x);
    hi = std::max(hi, p.x);
  }
  // Along the whole face: from its left corner to its right one.
  EXPECT_LE(lo, 4.0 + 1e-9);
  EXPECT_GE(hi, 6.0 - 1e-9);
  RenderOptions o;
  o.show_contacts = true;
  EXPECT_EQ(count(render_svg(tight, nullptr, path, o), "class=\"contact\""), contacts.size());
  // 0.1 away is 7 % of the diameter: no contact.
  const Scene loose = wall_scene(0.1);
  EXPECT_TRUE(contact_points(loose, path, threshold).empty());
  // A termination already expired stops the scan and says so.
  const Termination expired(-1.0);
  expired.request_stop();
  bool stopped = false;
  EXPECT_TRUE(contact_points(tight, path, threshold, expired, &stopped).empty());
  EXPECT_TRUE(stopped);
}

TEST(Render, ClearanceSamplesAreExactOnAStraightPass) {
  const Scene s = wall_scene(0.1);
  const std::vector<Pose> path{s.start, s.goal};
  const std::vector<ClearanceSample> c = clearance_samples(s, path);
  ASSERT_GE(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c.front().arc, 0.0);
  EXPECT_DOUBLE_EQ(c.back().arc, 6.0);
  for (const ClearanceSample& x : c) {
    // Under the wall (x in [3.5, 6.5]) the clearance is 0.1; elsewhere the boundary, 4.5 below, or the
    // wall's corner is nearer than 4.5 but never nearer than 0.1.
    if (x.pose.x >= 3.5 && x.pose.x <= 6.5) EXPECT_NEAR(x.clearance, 0.1, 1e-9) << x.pose.x;
    else EXPECT_GE(x.clearance, 0.1 - 1e-9);
  }
}

TEST(Render, PlayerIsOneFileWithItsDataAndNoNetwork) {
  const Scene s = wall_scene(0.005);
  const std::vector<Pose> path{s.start, {5, 5, 0.3}, s.goal};
  RenderOptions o;
  o.title = "a </script> title";
  const std::string html = render_html(s, nullptr, path, o);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "<svg"), 1u);
  EXPECT_EQ(count(html, "id=\"player-robot\""), 1u);
  for (const char* remote : {"http://", "https://", "src=", "href="})
    if (std::string(remote) == "http://") EXPECT_EQ(count(html, remote), 1u);  // the SVG namespace name only
    else EXPECT_EQ(html.find(remote), std::string::npos) << remote;
  EXPECT_EQ(html.find("a </script> title"), std::string::npos);  // escaped wherever it appears
  const std::size_t a = html.find("id=\"player-data\">") + 17;
  const nlohmann::json data = nlohmann::json::parse(html.substr(a, html.find("</script>", a) - a));
  EXPECT_EQ(data["poses"].size(), 3u);
  EXPECT_EQ(data["arc"].size(), 3u);
  EXPECT_EQ(data["robot"].size(), 4u);
  EXPECT_EQ(data["clearance"].size(), clearance_samples(s, path).size());
  // Every layer is in the page (hidden unless chosen), with a check box.
  for (const char* layer : {"swept", "contacts", "copies", "path"}) {
    EXPECT_NE(html.find(std::string("id=\"layer-") + layer + "\""), std::string::npos) << layer;
    EXPECT_NE(html.find(std::string("data-layer=\"") + layer + "\""), std::string::npos) << layer;
  }
}

}  // namespace
}  // namespace tightfit
