// The path file: PlanResult -> JSON, JSON -> poses; file writes are output.cpp's.
#include "tightfit/path.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "detail/scene_input.hpp"
#include "tightfit/output.hpp"

namespace tightfit {

using nlohmann::json;

json path_to_json(const PlanResult& result) {
  json poses = json::array();
  for (const Pose& q : result.path) poses.push_back(json::array({q.x, q.y, q.theta}));
  const PlanStats& s = result.stats;
  json stats = {
      {"opened_nodes", s.opened_nodes},   {"closed_nodes", s.closed_nodes},
      {"steps", s.steps},                 {"cells", s.cells},
      {"lps", s.lps},                     {"time_s", s.time_s},
      {"robot_points", s.robot_points},   {"cover_regions", s.cover_regions},
      {"alpha_max", s.alpha_max},         {"cover_time_s", s.cover_time_s},
      {"validate_time_s", s.validate_time_s}, {"field_time_s", s.field_time_s},
      {"searched_from_goal", s.searched_from_goal},
      {"length", s.length},               {"rotation", s.rotation},
      {"poses", s.poses},                 {"raw_length", s.raw_length},
      {"raw_rotation", s.raw_rotation},   {"raw_poses", s.raw_poses},
      {"shorten_time_s", s.shorten_time_s},
  };
  json j = json::object();
  j["status"] = to_string(result.status);
  j["reason"] = result.reason;
  j["path"] = std::move(poses);
  j["stats"] = std::move(stats);
  return j;
}

std::vector<Pose> parse_path(const json& j) {
  if (!j.is_object()) throw SceneError("path: expected an object, got " + detail::describe(j));
  if (!j.contains("path")) throw SceneError("path: missing key \"path\"");
  const json& a = j.at("path");
  if (!a.is_array()) throw SceneError("path.path: expected an array of poses, got " + detail::describe(a));
  std::vector<Pose> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string p = "path.path[" + std::to_string(i) + "]";
    const json& e = a[i];
    if (!e.is_array() || e.size() != 3)
      throw SceneError(p + ": expected [x, y, theta], got " + detail::describe(e));
    out.push_back({detail::get_number(e[0], p + "[0]"), detail::get_number(e[1], p + "[1]"),
                   detail::get_number(e[2], p + "[2]")});
  }
  return out;
}

std::vector<Pose> parse_path_text(std::string_view text) {
  json j = detail::parse_json_checked(text, "path");
  const detail::DismantleOnExit guard{j};  // also when parse_path runs out of memory
  return parse_path(j);
}

std::vector<Pose> load_path(const std::string& file) {
  const std::string text = detail::read_text_file(file);  // its errors name the file already
  try {
    return parse_path_text(text);
  } catch (const SceneError& e) {
    throw SceneError(file + ": " + e.what());
  }
}

bool is_json_text(std::string_view text) {
  const std::size_t k = text.find_first_not_of(" \t\r\n");
  return k != std::string_view::npos && (text[k] == '{' || text[k] == '[');
}

namespace {

/// Significant digits of a number as written: the mantissa's digits from the first non-zero one
/// (trailing zeros count: "75.0" is written at 3).
int significant_digits(std::string_view token) {
  int n = 0;
  bool started = false;
  for (const char c : token) {
    if (c == 'e' || c == 'E') break;
    if (c < '0' || c > '9') continue;
    if (c != '0') started = true;
    if (started) ++n;
  }
  return n;
}

}  // namespace

OmplPath parse_ompl_path_text(std::string_view text) {
  OmplPath out;
  std::size_t pos = 0;
  for (int line = 1; pos < text.size(); ++line) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string l(text.substr(pos, eol - pos));
    pos = eol + 1;
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "path line " + std::to_string(line);
    if (l.find('\0') != std::string::npos) throw SceneError(where + ": NUL byte");
    double v[3];
    const char* p = l.c_str();
    for (double& x : v) {
      while (*p == ' ' || *p == '\t') ++p;
      char* end = nullptr;
      errno = 0;
      x = std::strtod(p, &end);
      if (end == p || !std::isfinite(x) || errno == ERANGE)
        throw SceneError(where + ": expected \"x y theta\" (three finite numbers)");
      out.digits = std::max(out.digits, significant_digits(std::string_view(p, static_cast<std::size_t>(end - p))));
      p = end;
    }
    if (std::string(p).find_first_not_of(" \t\r") != std::string::npos)
      throw SceneError(where + ": expected \"x y theta\" (three finite numbers), got more");
    out.states.push_back({v[0], v[1], v[2]});
  }
  if (out.states.empty()) throw SceneError("path: no state in the text");
  out.digits = std::max(out.digits, 1);
  return out;
}

std::vector<Pose> short_way_round(std::span<const Pose> states) {
  constexpr double pi = std::numbers::pi, two_pi = 2.0 * std::numbers::pi;
  std::vector<Pose> out(states.begin(), states.end());
  for (std::size_t i = 1; i < out.size(); ++i) {
    // SO2StateSpace::interpolate: the direct difference when |d| <= pi, else the other way round.
    // (std::remainder also brings states written outside [-pi, pi] into that range of differences.)
    double d = states[i].theta - states[i - 1].theta;
    if (std::fabs(d) > pi) d = std::remainder(d, two_pi);
    out[i].theta = out[i - 1].theta + d;
  }
  return out;
}

std::string format_ompl_path(std::span<const Pose> path, int digits) {
  digits = std::clamp(digits, 1, 17);
  std::string out;
  char buf[128];
  const auto put = [&](const Pose& q) {
    std::snprintf(buf, sizeof buf, "%.*g %.*g %.*g\n", digits, q.x, digits, q.y, digits, q.theta);
    out += buf;
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const double turn = std::fabs(path[i].theta - path[i - 1].theta);
      const int pieces = turn > std::numbers::pi ? static_cast<int>(std::ceil(turn / (0.99 * std::numbers::pi))) : 1;
      for (int k = 1; k < pieces; ++k) put(interpolate(path[i - 1], path[i], static_cast<double>(k) / pieces));
    }
    put(path[i]);
  }
  return out;
}

PathFile parse_path_file_text(std::string_view text) {
  PathFile out;
  if (is_json_text(text)) {
    out.poses = parse_path_text(text);
  } else {
    const OmplPath p = parse_ompl_path_text(text);
    out.poses = short_way_round(p.states);
    out.ompl = true;
    out.digits = p.digits;
  }
  return out;
}

PathFile load_path_file(const std::string& file) {
  const std::string text = detail::read_text_file(file);
  try {
    return parse_path_file_text(text);
  } catch (const SceneError& e) {
    throw SceneError(file + ": " + e.what());
  }
}

void write_file_atomically(const std::string& file, const std::string& text) { write_output(file, text); }

}  // namespace tightfit
