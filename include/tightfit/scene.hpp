// The scene: robot polygon, obstacles, boundary, start and goal -- and its JSON contract.
//
// Scene file (a fixed contract, extended only compatibly):
//   { "name": "wrench",
//     "robot": [[x, y], ...],            simple polygon in the robot frame, either orientation
//     "obstacles": [[[x, y], ...], ...], simple polygons; may overlap (their union is forbidden)
//     "boundary": [[x, y], ...],         optional simple polygon the robot must stay inside
//     "start": [x, y, theta], "goal": [x, y, theta],
//     "queries": [[[x, y, theta], [x, y, theta]], ...]   optional (start, goal) pairs planned in one
//                                        environment (environment.hpp); start and goal stay required
//     "tightfit": { ... }                optional planner settings, see PlannerOptions }
// Only interiors are forbidden: touching is allowed.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

/// Malformed or unusable input.  what() is one line naming the field, polygon and vertex at fault,
/// e.g. "scene.obstacles[3][7]: not a finite number".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An internal failure -- a bug in tightfit (an LP that breaks down, a violated cover invariant, a
/// planned path that fails certification), never a planning outcome or bad input -- carrying what is
/// needed to reproduce it.  The data is structured (scene_json(), poses(), detail()) and also appended
/// to what(), so that a log of what() alone still reproduces the failure.  Numbers in the JSON read
/// back bit-exactly (nlohmann writes the shortest round-trip form: at most 17 significant digits).
/// `tightfit plan --reproducer FILE` writes reproducer() to FILE (docs/limits.md).
class InternalError : public std::logic_error {
 public:
  struct Data {
    nlohmann::json scene = nullptr;  ///< scene_to_json() of the scene at fault; null when the check has none
    std::vector<Pose> poses;  ///< the pose(s) at fault, in order; may be empty
    nlohmann::json detail = nlohmann::json::object();  ///< anything else the failing check knows
  };
  /// `summary`: one line naming the check that failed and why (no data).
  InternalError(const std::string& summary, Data data)
      : std::logic_error(compose(summary, data)),
        summary_(std::make_shared<const std::string>(summary)),
        data_(std::make_shared<const Data>(std::move(data))) {}

  const std::string& summary() const { return *summary_; }
  const nlohmann::json& scene_json() const { return data_->scene; }
  const std::vector<Pose>& poses() const { return data_->poses; }
  const nlohmann::json& detail() const { return data_->detail; }
  /// {"error": summary, "poses": [[x, y, theta], ...], "detail": {...}, "scene": {...}}: the
  /// reproducer file's payload (the CLI adds the planner options).
  nlohmann::json reproducer() const { return to_json(summary(), *data_); }

 private:
  static nlohmann::json to_json(const std::string& summary, const Data& d) {
    nlohmann::json poses = nlohmann::json::array();
    for (const Pose& q : d.poses) poses.push_back({q.x, q.y, q.theta});
    return {{"error", summary}, {"poses", std::move(poses)}, {"detail", d.detail}, {"scene", d.scene}};
  }
  static std::string compose(const std::string& summary, const Data& d) {
    nlohmann::json j = to_json(summary, d);
    j.erase("error");
    return summary + "; reproducer: " + j.dump();
  }
  // Shared so that copying the exception (as throw and catch may) cannot throw.
  std::shared_ptr<const std::string> summary_;
  std::shared_ptr<const Data> data_;
};

/// Documented limits that keep the geometry's tolerances meaningful and memory bounded.
struct SceneLimits {
  static constexpr double max_abs_coordinate = 1e6;
  static constexpr double max_abs_theta = 1e3;  ///< radians
  static constexpr std::size_t max_vertices_total = 1'000'000;
  static constexpr std::size_t max_file_bytes = 64u << 20;
  static constexpr std::size_t max_queries = 100'000;  ///< entries of the "queries" key
};

/// One planning problem in a scene's environment: a start and a goal pose.
struct Query {
  Pose start;
  Pose goal;
  friend bool operator==(const Query&, const Query&) = default;
};

struct Scene {
  std::string name;
  Polygon robot;                   ///< counter-clockwise, in the robot frame
  std::vector<Polygon> obstacles;  ///< counter-clockwise; their union is forbidden
  Polygon boundary;                ///< counter-clockwise; the robot stays inside it
  bool boundary_given = false;     ///< false: `boundary` is the documented default (see default_boundary)
  Pose start;
  Pose goal;
  nlohmann::json settings = nlohmann::json::object();  ///< the scene's "tightfit" key, verbatim
  std::vector<Query> queries;      ///< the "queries" key; empty when absent (see scene_queries)

  /// Largest distance of a robot vertex from the robot-frame origin (the paper's rotation lever R).
  double robot_radius() const;
  /// Largest distance between two robot vertices.
  double robot_diameter() const;
};

/// The queries to plan in the scene: its "queries" when given, else the one query (start, goal).
/// Never empty.  O(queries).
std::vector<Query> scene_queries(const Scene& scene);

/// Parses and validates a scene.  Polygons are normalized: orientation made counter-clockwise,
/// duplicate consecutive vertices, a repeated closing vertex and collinear runs removed.  Rejects
/// (SceneError) non-finite or out-of-range numbers, fewer than three vertices, zero area and
/// self-intersecting polygons.  Without a boundary, uses default_boundary().
///
/// Cost: O(n log n) for n vertices (the simplicity check is a Shamos-Hoey sweep).  The text forms
/// stream the vertices without building a DOM of them and skip the values of keys a scene does not
/// use, so that their memory stays within a multiple of the text's size (docs/limits.md states it);
/// name, start, goal and tightfit are refused beyond 4,096 JSON values each, and any object beyond
/// 65,536 keys.  Polls `termination` every thousand values or sweep steps: throws Stopped once it
/// has expired (nothing is returned; a later call starts afresh).
Scene parse_scene(const nlohmann::json& j, const Termination& termination = Termination());
Scene parse_scene_text(std::string_view text, const Termination& termination = Termination());
/// Reads and parses a file; the error names the file.
Scene load_scene(const std::string& path, const Termination& termination = Termination());

/// The default boundary when the scene has none: the bounding box of the obstacles, start and goal
/// robot placements, enlarged on every side by one robot diameter.
Polygon default_boundary(const Scene& scene);

nlohmann::json scene_to_json(const Scene& scene);

}  // namespace tightfit
