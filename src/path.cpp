// The path file: PlanResult -> JSON, JSON -> poses; file writes are output.cpp's.
#include "tightfit/path.hpp"

#include <cmath>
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

void write_file_atomically(const std::string& file, const std::string& text) { write_output(file, text); }

}  // namespace tightfit
