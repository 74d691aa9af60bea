// OMPL.app problem configs and meshes -> a tightfit scene (include/tightfit/import_omplapp.hpp).
#include "tightfit/import_omplapp.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "detail/scene_input.hpp"
#include "import/footprint.hpp"
#include "import/mesh.hpp"
#include "import/omplapp_cfg.hpp"

namespace tightfit {
namespace {

using import_detail::MeshScene;
using import_detail::ProblemCfg;
using import_detail::Region;
using import_detail::Triangle;
using import_detail::Vec3f;
using nlohmann::json;

/// The widest gap between robot pieces that is closed, relative to the robot's bounding-box diagonal.
constexpr double kMaxRobotGap = 0.01;

/// The mesh named by `key` (robot or world), relative to the config's folder unless absolute.  Its
/// errors are prefixed with the config line that names it.
std::filesystem::path mesh_file(const ProblemCfg& cfg, const std::filesystem::path& cfg_path, const std::string& key) {
  const std::filesystem::path name = cfg.text(key);
  return name.is_absolute() ? name : cfg_path.parent_path() / name;
}

MeshScene read_mesh(const ProblemCfg& cfg, const std::filesystem::path& cfg_path, const std::string& key) {
  const std::filesystem::path file = mesh_file(cfg, cfg_path, key);
  try {
    return import_detail::read_mesh_scene(file);
  } catch (const SceneError& e) {
    throw SceneError(cfg.where(key) + e.what());
  }
}

/// The pose `prefix`.x, .y, .theta; refuses an SE(3) problem (`prefix`.z or a rotation axis).
Pose read_pose(const ProblemCfg& cfg, const std::string& prefix) {
  for (const char* k : {".z", ".axis.x", ".axis.y", ".axis.z"})
    if (cfg.has(prefix + k))
      throw SceneError(cfg.where(prefix + k) + "a 3-D (SE(3)) problem; only planar problems are imported");
  return {cfg.number(prefix + ".x"), cfg.number(prefix + ".y"), cfg.number(prefix + ".theta")};
}

/// volume.* when given (all four, min below max); `given` says whether it was.
Box read_volume(const ProblemCfg& cfg, bool& given) {
  const char* keys[] = {"volume.min.x", "volume.min.y", "volume.max.x", "volume.max.y"};
  const char* first = nullptr;
  for (const char* k : keys)
    if (cfg.has(k) && first == nullptr) first = k;
  given = first != nullptr;
  if (!given) return {};
  for (const char* k : keys)
    if (!cfg.has(k))
      throw SceneError(cfg.file() + ": [problem]: missing key \"" + k + "\" (" + first +
                       " is given; a volume needs all four bounds)");
  Box b;
  b.lo = {cfg.number("volume.min.x"), cfg.number("volume.min.y")};
  b.hi = {cfg.number("volume.max.x"), cfg.number("volume.max.y")};
  if (!(b.lo.x < b.hi.x))
    throw SceneError(cfg.where("volume.max.x") + detail::format_number(b.hi.x) + " is not above volume.min.x " +
                     detail::format_number(b.lo.x));
  if (!(b.lo.y < b.hi.y))
    throw SceneError(cfg.where("volume.max.y") + detail::format_number(b.hi.y) + " is not above volume.min.y " +
                     detail::format_number(b.lo.y));
  return b;
}

void require_in_volume(const ProblemCfg& cfg, const std::string& prefix, const Pose& q, const Box& v) {
  if (q.x >= v.lo.x && q.x <= v.hi.x && q.y >= v.lo.y && q.y <= v.hi.y) return;
  using detail::format_number;
  throw SceneError(cfg.where(prefix + ".x") + prefix + " (" + format_number(q.x) + ", " + format_number(q.y) +
                   ") lies outside the volume [" + format_number(v.lo.x) + ", " + format_number(v.hi.x) +
                   "] x [" + format_number(v.lo.y) + ", " + format_number(v.hi.y) + "]");
}

json polygon_json(const Polygon& p) {
  json a = json::array();
  for (const Vec2& v : p) a.push_back({v.x, v.y});
  return a;
}

/// The robot's triangles in its own frame: OMPL.app's getRobotCenter() with the height dropped,
/// subtracted in single precision from every corner (FCLMethodWrapper::getFCLModelFromScene); and the
/// height range of the triangles.
std::vector<Triangle> robot_triangles(const MeshScene& robot, Vec3f c, float& z_lo, float& z_hi) {
  std::vector<Triangle> out;
  z_lo = INFINITY, z_hi = -INFINITY;
  const auto shifted = [&](const Vec3f& v) { return Vec2{v.x - c.x, v.y - c.y}; };  // float arithmetic
  for (const import_detail::MeshPart& part : robot.parts) {
    z_lo = std::min(z_lo, part.z_lo);
    z_hi = std::max(z_hi, part.z_hi);
    const auto& k = part.corners;
    for (std::size_t i = 0; i + 2 < k.size(); i += 3) out.push_back({shifted(k[i]), shifted(k[i + 1]), shifted(k[i + 2])});
  }
  return out;
}

/// The robot as one simple polygon; pieces closer than 1 % of its size are joined (OMPL.app's
/// Barriers robot is three bars 0.07 and 0.17 apart), and the joined robot contains OMPL.app's.
Polygon robot_polygon(const ProblemCfg& cfg, const MeshScene& robot, const std::vector<Triangle>& tris,
                      OmplappProblem& out) {
  Box box;
  for (const Triangle& t : tris)
    for (const Vec2& p : {t.a, t.b, t.c}) box.add(p);
  const double max_gap = tris.empty() ? 0.0 : kMaxRobotGap * norm(box.hi - box.lo);
  import_detail::SinglePolygon fp = import_detail::single_polygon(tris, max_gap);
  if (fp.pieces == 0) throw SceneError(cfg.where("robot") + robot.file + ": no triangle has area in the x-y plane");
  if (fp.polygon.empty())
    throw SceneError(cfg.where("robot") + robot.file + ": its footprint is " + std::to_string(fp.pieces) +
                     " piece(s) with " + std::to_string(fp.holes) +
                     " hole(s), not joined by closing gaps up to 1% of its size; tightfit's robot is one simple polygon");
  out.robot_pieces = fp.pieces;
  out.robot_gap_closed = fp.closed_gap;
  return std::move(fp.polygon);
}

/// The world's footprint as simple polygons, from the meshes the robot can meet in height (OMPL.app
/// collides in 3-D).
std::vector<Polygon> world_obstacles(const ProblemCfg& cfg, const MeshScene& world, float z_lo, float z_hi,
                                     OmplappProblem& out) {
  out.world_triangles = world.triangles();
  std::vector<Triangle> tris;
  const auto plane = [](const Vec3f& v) { return Vec2{v.x, v.y}; };
  for (const import_detail::MeshPart& part : world.parts) {
    if (part.z_hi < z_lo || part.z_lo > z_hi) {
      ++out.world_parts_skipped;
      continue;
    }
    const auto& k = part.corners;
    for (std::size_t i = 0; i + 2 < k.size(); i += 3) tris.push_back({plane(k[i]), plane(k[i + 1]), plane(k[i + 2])});
  }
  const std::vector<Region> regions = import_detail::union_of_triangles(tris);
  if (regions.empty())
    throw SceneError(cfg.where("world") + world.file +
                     (tris.empty() && out.world_parts_skipped > 0
                          ? ": no mesh reaches the robot's height range [" + detail::format_number(z_lo) + ", " +
                                detail::format_number(z_hi) + "]"
                          : std::string(": no triangle has area in the x-y plane")));
  return import_detail::cut_into_simple_polygons(regions);
}

/// The volume enlarged on every side by the robot radius (see import_omplapp.hpp).
Polygon boundary_of(const Box& volume, const Polygon& robot) {
  double radius = 0.0;
  for (const Vec2& v : robot) radius = std::max(radius, norm(v));
  const Vec2 lo{volume.lo.x - radius, volume.lo.y - radius};
  const Vec2 hi{volume.hi.x + radius, volume.hi.y + radius};
  return {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
}

}  // namespace

json OmplappProblem::to_json() const {
  json j = scene_to_json(scene);
  j["omplapp"] = {{"config", std::filesystem::path(config).filename().string()},
                  {"robot_center", {robot_center.x, robot_center.y}},
                  {"volume", {{volume.lo.x, volume.lo.y}, {volume.hi.x, volume.hi.y}}},
                  {"volume_given", volume_given},
                  {"robot_pieces_joined", robot_pieces},
                  {"robot_gap_closed", robot_gap_closed}};
  return j;
}

std::vector<std::filesystem::path> omplapp_input_files(const std::filesystem::path& cfg_path) {
  const ProblemCfg cfg = import_detail::read_problem_cfg(cfg_path);
  std::vector<std::filesystem::path> files = {cfg_path};
  for (const char* key : {"robot", "world"})
    if (!cfg.value_or(key, "").empty()) files.push_back(mesh_file(cfg, cfg_path, key));
  return files;
}

OmplappProblem import_omplapp_problem(const std::filesystem::path& cfg_path) {
  const ProblemCfg cfg = import_detail::read_problem_cfg(cfg_path);
  OmplappProblem out;
  out.config = cfg_path.string();
  const Pose start = read_pose(cfg, "start");
  const Pose goal = read_pose(cfg, "goal");
  out.volume = read_volume(cfg, out.volume_given);
  cfg.text("world");  // both keys before either mesh is read: a missing key is named first
  const MeshScene robot = read_mesh(cfg, cfg_path, "robot");
  const MeshScene world = read_mesh(cfg, cfg_path, "world");

  const Vec3f c = import_detail::mean_vertex(robot);
  out.robot_center = {c.x, c.y};
  out.robot_vertices = robot.vertices.size();
  out.robot_triangles = robot.triangles();
  float z_lo = 0, z_hi = 0;
  const Polygon robot_ring = robot_polygon(cfg, robot, robot_triangles(robot, c, z_lo, z_hi), out);
  const std::vector<Polygon> obstacles = world_obstacles(cfg, world, z_lo, z_hi, out);

  if (!out.volume_given)  // OMPL.app's inferEnvironmentBounds: every world vertex, factor 1, add 0
    for (const Vec3f& v : world.vertices) out.volume.add({v.x, v.y});
  require_in_volume(cfg, "start", start, out.volume);
  require_in_volume(cfg, "goal", goal, out.volume);

  json j = json::object();
  j["name"] = cfg.value_or("name", cfg_path.stem().string());
  j["robot"] = polygon_json(robot_ring);
  j["obstacles"] = json::array();
  for (const Polygon& p : obstacles) j["obstacles"].push_back(polygon_json(p));
  j["boundary"] = polygon_json(boundary_of(out.volume, robot_ring));
  j["start"] = {start.x, start.y, start.theta};
  j["goal"] = {goal.x, goal.y, goal.theta};
  try {
    out.scene = parse_scene(j);
  } catch (const SceneError& e) {
    throw SceneError(cfg.file() + ": the imported scene is invalid: " + e.what());
  }
  return out;
}

Scene import_omplapp(const std::filesystem::path& cfg) { return import_omplapp_problem(cfg).scene; }

std::vector<Pose> load_omplapp_path(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = detail::read_text_file(file);
  std::vector<Pose> out;
  std::size_t pos = 0;
  for (int line = 1; pos < text.size(); ++line) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string l = text.substr(pos, eol - pos);
    pos = eol + 1;
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    double v[3];
    const char* p = l.c_str();
    for (double& x : v) {
      char* end = nullptr;
      errno = 0;
      x = std::strtod(p, &end);
      if (end == p || !std::isfinite(x) || errno == ERANGE)
        throw SceneError(file + ":" + std::to_string(line) + ": expected \"x y yaw\" (three finite numbers)");
      p = end;
    }
    if (std::string(p).find_first_not_of(" \t\r") != std::string::npos)
      throw SceneError(file + ":" + std::to_string(line) + ": expected \"x y yaw\" (three finite numbers), got more");
    out.push_back({v[0], v[1], v[2]});
  }
  if (out.empty()) throw SceneError(file + ": no state in the file");
  return out;
}

}  // namespace tightfit
