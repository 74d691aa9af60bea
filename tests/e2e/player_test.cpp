// The motion player in a browser: `tightfit plan --html` writes the page, Debian's headless chromium
// opens it at "#pose=K" and takes a screenshot, and the screenshot's pixels show the robot at pose K
// (computed here from the path file and the page's viewBox) and not at another pose of the path.
//
// chromium is installed by scripts/install-deps.sh: without it this test fails, saying so.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../cli/cli_support.hpp"
#include "tightfit/geometry.hpp"

namespace {

using namespace tightfit_test;
using nlohmann::json;

constexpr std::uint32_t kRobotColour = 0x1f4fff;  // #player-robot's fill (render.hpp)

struct Screenshot {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgb;
  std::uint32_t at(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return 0xFFFFFFFFu;
    return rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
};

/// Decoded by cairo (libpng inside).
Screenshot read_png(const std::string& file) {
  Screenshot s;
  cairo_surface_t* surface = cairo_image_surface_create_from_png(file.c_str());
  if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
    s.width = cairo_image_surface_get_width(surface);
    s.height = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* d = cairo_image_surface_get_data(surface);
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        s.rgb.push_back(*reinterpret_cast<const std::uint32_t*>(d + y * stride + 4 * x) & 0xFFFFFFu);
  }
  cairo_surface_destroy(surface);
  return s;
}

bool is_robot(std::uint32_t c) {
  const auto near = [](int a, int b) { return std::abs(a - b) <= 6; };
  return near(static_cast<int>(c >> 16 & 0xFF), kRobotColour >> 16 & 0xFF) &&
         near(static_cast<int>(c >> 8 & 0xFF), kRobotColour >> 8 & 0xFF) && near(static_cast<int>(c & 0xFF), kRobotColour & 0xFF);
}

/// Headless chromium's screenshot of `page` (a file URL with its fragment), `width` x `height`.
std::string screenshot(const TempDir& dir, const std::string& page, int width, int height, const std::string& name) {
  const std::string chromium = TIGHTFIT_CHROMIUM;
  const std::string out = dir.path(name);
  // As root (CI) chromium needs --no-sandbox; HOME and the profile in the test's folder; a timeout
  // so that a hung browser fails the test instead of stopping the suite.
  const std::string cmd = "HOME=" + shell_quote(dir.path("home")) + " timeout 120 " + shell_quote(chromium) +
                          " --headless=new --no-sandbox --disable-gpu --no-first-run --hide-scrollbars"
                          " --force-device-scale-factor=1 --user-data-dir=" + shell_quote(dir.path("profile")) +
                          " --virtual-time-budget=2000 --window-size=" + std::to_string(width) + "," + std::to_string(height) +
                          " --screenshot=" + shell_quote(out) + " " + shell_quote(page) + " >" +
                          shell_quote(dir.path("chromium.log")) + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << cmd << "\n" << slurp(dir.path("chromium.log"));
  return out;
}

double attribute(const std::string& text, std::size_t from, const std::string& name) {
  const std::size_t a = text.find(name + "=\"", from);
  return std::stod(text.substr(a + name.size() + 2));
}

TEST(Player, ChromiumDrawsTheRobotAtThePoseTheFragmentNames) {
  ASSERT_FALSE(std::string(TIGHTFIT_CHROMIUM).empty() || std::string(TIGHTFIT_CHROMIUM).ends_with("NOTFOUND"))
      << "chromium was not found when the tests were configured; scripts/install-deps.sh installs it";
  ASSERT_TRUE(fs::exists(TIGHTFIT_CHROMIUM)) << TIGHTFIT_CHROMIUM << " does not exist";
  TempDir dir("player");
  fs::create_directories(dir.path("home"));
  const std::string scene = dir.write("scene.json", easy_scene().dump());
  const CliRun plan = dir.run({"plan", scene, "-o", dir.path("path.json"), "--html", dir.path("player.html"), "--quiet"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json path_file = json::parse(slurp(dir.path("path.json")));
  const json& poses = path_file["path"];
  ASSERT_GE(poses.size(), 3u);

  const std::string html = slurp(dir.path("player.html"));
  const std::size_t svg = html.find("<svg");
  ASSERT_NE(svg, std::string::npos);
  const double width_px = attribute(html, svg, "width"), height_px = attribute(html, svg, "height");
  const std::size_t vb = html.find("viewBox=\"", svg) + 9;
  double box[4];
  ASSERT_EQ(std::sscanf(html.c_str() + vb, "%lf %lf %lf %lf", &box[0], &box[1], &box[2], &box[3]), 4);
  const std::size_t d = html.find("id=\"player-data\">") + 17;
  const json data = json::parse(html.substr(d, html.find("</script>", d) - d));
  const double x0 = data["x0"], y1 = data["y1"], scale = width_px / box[2];
  // Scene (x, y) -> SVG user units (x - x0, y1 - y) -> page pixels (the SVG is at the page's corner).
  const auto pixel = [&](tightfit::Vec2 p) {
    return std::pair<int, int>{static_cast<int>(std::floor((p.x - x0 - box[0]) * scale)),
                               static_cast<int>(std::floor((y1 - p.y - box[1]) * scale))};
  };
  std::vector<tightfit::Vec2> robot;
  const json scene_json = easy_scene();  // named: a range-for over a temporary's member would dangle
  for (const json& v : scene_json["robot"]) robot.push_back({v[0].get<double>(), v[1].get<double>()});
  // Points well inside the robot placed at pose q: its centre and halfway to each vertex.
  const auto inside = [&](const json& q) {
    const tightfit::Pose pose{q[0].get<double>(), q[1].get<double>(), q[2].get<double>()};
    std::vector<std::pair<int, int>> out{pixel({pose.x, pose.y})};
    for (const tightfit::Vec2& v : robot) out.push_back(pixel(tightfit::place(pose, tightfit::Vec2{0.5 * v.x, 0.5 * v.y})));
    return out;
  };
  // Two poses far apart (more than a robot diameter between their origins), neither the start nor
  // the goal (which have robot copies of their own colour drawn).
  const std::size_t k = poses.size() / 2;
  std::size_t far = 1;
  double best = 0.0;
  for (std::size_t i = 1; i + 1 < poses.size(); ++i) {
    const double dist = std::hypot(poses[i][0].get<double>() - poses[k][0].get<double>(),
                                   poses[i][1].get<double>() - poses[k][1].get<double>());
    if (dist > best) best = dist, far = i;
  }
  if (best < 1.5) {  // a short path: compare with the start's place instead
    far = 0;
    best = std::hypot(poses[0][0].get<double>() - poses[k][0].get<double>(), poses[0][1].get<double>() - poses[k][1].get<double>());
  }
  ASSERT_GT(best, 1.5) << "the path does not move far enough for the test";

  const int window_w = static_cast<int>(width_px), window_h = static_cast<int>(std::ceil(height_px)) + 160;
  for (const auto& [shown, other] : {std::pair<std::size_t, std::size_t>{k, far}, {far, k}}) {
    SCOPED_TRACE("pose " + std::to_string(shown));
    const std::string page = "file://" + dir.path("player.html") + "#pose=" + std::to_string(shown);
    const Screenshot shot = read_png(screenshot(dir, page, window_w, window_h, "shot" + std::to_string(shown) + ".png"));
    ASSERT_EQ(shot.width, window_w);
    ASSERT_EQ(shot.height, window_h);
    for (const auto& [x, y] : inside(poses[shown]))
      EXPECT_TRUE(is_robot(shot.at(x, y))) << "no robot colour at (" << x << ", " << y << "): " << std::hex << shot.at(x, y);
    for (const auto& [x, y] : inside(poses[other]))
      EXPECT_FALSE(is_robot(shot.at(x, y))) << "robot colour at the other pose's (" << x << ", " << y << ")";
  }
}

}  // namespace
