// _tightfit: the compiled half of the Python package `tightfit` (python/tightfit/__init__.py is the
// other half).  It binds the library as it is -- scenes, the planner, the validator, the SVG renderer --
// and converts at the boundary: poses and paths to numpy arrays, JSON values to Python values, and the
// library's exceptions to Python exceptions with the same one-line messages as the CLI.  Planning,
// validating and rendering release the GIL: they touch no Python object.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "tightfit/environment.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/render.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

using tightfit::Pose;
using tightfit::Scene;

/// A JSON value as the Python value json.loads would give.
py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<long long>());
    case json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list out;
      for (const json& v : j) out.append(to_python(v));
      return out;
    }
    case json::value_t::object: {
      py::dict out;
      for (const auto& item : j.items()) out[py::str(item.key())] = to_python(item.value());
      return out;
    }
    default: return py::none();  // binary and discarded values never come out of the library
  }
}

py::array_t<double> points_array(const tightfit::Polygon& polygon) {
  py::array_t<double> out({static_cast<py::ssize_t>(polygon.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    a(static_cast<py::ssize_t>(i), 0) = polygon[i].x;
    a(static_cast<py::ssize_t>(i), 1) = polygon[i].y;
  }
  return out;
}

py::array_t<double> pose_array(const Pose& q) {
  py::array_t<double> out(py::ssize_t{3});
  auto a = out.mutable_unchecked<1>();
  a(0) = q.x;
  a(1) = q.y;
  a(2) = q.theta;
  return out;
}

/// N x 3 float64, one pose (x, y, theta) per row; (0, 3) for an empty path.
py::array_t<double> path_array(const std::vector<Pose>& path) {
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    a(r, 0) = path[i].x;
    a(r, 1) = path[i].y;
    a(r, 2) = path[i].theta;
  }
  return out;
}

/// Any array-like of shape (N, 3) as poses; SceneError naming the shape otherwise.
std::vector<Pose> poses_from(const py::handle& obj, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw tightfit::SceneError(std::string(what) + ": not an array of numbers");
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw tightfit::SceneError(std::string(what) + ": must have shape (N, 3), one (x, y, theta) per row");
  std::vector<Pose> out(static_cast<std::size_t>(a.shape(0)));
  const auto v = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = Pose{v(i, 0), v(i, 1), v(i, 2)};
  return out;
}

/// The scene's "tightfit" settings are checked with it, as `tightfit plan` and `validate` check them:
/// a Scene the module hands out is one the CLI would plan.  `where` prefixes the message (a file name).
Scene checked(Scene scene, const std::string& where) {
  try {
    tightfit::options_from_scene(scene);
  } catch (const tightfit::SceneError& e) {
    throw tightfit::SceneError(where.empty() ? std::string(e.what()) : where + ": " + e.what());
  }
  return scene;
}

/// Scene text parsed with every check a scene file gets; messages as for a file, without a file name
/// ("scene.robot[2]: ...").  tightfit.scene_from_dict serializes a dict to such text first.
Scene scene_from_text(const std::string& text) {
  py::gil_scoped_release release;
  return checked(tightfit::parse_scene_text(text), "");
}

Scene load_scene_file(const std::string& path) {
  py::gil_scoped_release release;
  return checked(tightfit::load_scene(path), path);
}

/// The keyword settings of plan(): None keeps the scene's own (its "tightfit" key) or the default.
struct Settings {
  std::optional<double> time_limit, alpha_max, step, heuristic_weight, max_memory_mb;
  std::optional<long> max_nodes;
  std::optional<int> robot_points;
  std::optional<bool> certify;

  tightfit::PlannerOptions apply(const Scene& scene) const {
    tightfit::PlannerOptions o = tightfit::options_from_scene(scene);
    if (time_limit) {
      if (!std::isfinite(*time_limit)) throw tightfit::SceneError("time_limit: not a finite number of seconds");
      o.time_limit_s = *time_limit;
    }
    if (max_nodes) {
      if (*max_nodes < 1) throw tightfit::SceneError("max_nodes: must be at least 1");
      o.max_nodes = *max_nodes;
    }
    if (max_memory_mb) {
      if (!std::isfinite(*max_memory_mb) || *max_memory_mb < 1.0 || *max_memory_mb > 1e9)
        throw tightfit::SceneError("max_memory_mb: must be a finite number of MiB in [1, 1e9]");
      o.max_memory_mb = *max_memory_mb;
    }
    if (robot_points) o.robot_points = *robot_points;  // range checked by the CellPlanner constructor
    if (alpha_max) o.alpha_max = *alpha_max;
    if (step) o.step = *step;
    if (heuristic_weight) {
      if (!std::isfinite(*heuristic_weight) || *heuristic_weight < 1.0)
        throw tightfit::SceneError("heuristic_weight: must be a finite weight >= 1");
      o.heuristic_weight = *heuristic_weight;
    }
    if (certify) o.certify = *certify;
    return o;
  }
};

/// What plan() hands to the Python layer, which wraps it in tightfit.PlanResult:
/// (status, reason, path N x 3, stats dict).
using RawResult = std::tuple<std::string, std::string, py::array_t<double>, py::object>;

RawResult raw_result(const tightfit::PlanResult& r) {
  const json j = tightfit::path_to_json(r);
  return {tightfit::to_string(r.status), r.reason, path_array(r.path), to_python(j.at("stats"))};
}

/// One planning query with the GIL released; the planner's own outcomes are values, bad settings
/// and internal errors throw (converted by the registered translators).
tightfit::PlanResult solve_released(tightfit::CellPlanner& planner, double time_limit_s) {
  py::gil_scoped_release release;
  return planner.solve(tightfit::Termination(time_limit_s));
}

RawResult plan_scene(const Scene& scene, const Settings& settings) {
  const tightfit::PlannerOptions options = settings.apply(scene);
  tightfit::CellPlanner planner(scene, options);
  return raw_result(solve_released(planner, options.time_limit_s));
}

/// A scene's geometry and settings with the cover built once, and queries planned against it.
/// An Environment (environment.hpp): the scene's cover and other per-scene structures built once,
/// when it is made, and shared by its queries; each plan() is one query (start, goal: the scene's
/// own where not given), with its own search and termination.  Queries on one Environment may run
/// concurrently from several Python threads (the GIL is released while planning).
class Environment {
 public:
  Environment(Scene scene, const Settings& settings) {
    const tightfit::PlannerOptions options = settings.apply(scene);
    env_ = std::make_unique<tightfit::Environment>(std::move(scene), options);
    py::gil_scoped_release release;
    env_->setup();
  }

  RawResult plan(const std::optional<py::object>& start, const std::optional<py::object>& goal,
                 std::optional<double> time_limit) const {
    double limit = env_->options().time_limit_s;
    if (time_limit) {
      if (!std::isfinite(*time_limit)) throw tightfit::SceneError("time_limit: not a finite number of seconds");
      limit = *time_limit;
    }
    tightfit::Query query{env_->scene().start, env_->scene().goal};
    if (start && !start->is_none()) query.start = pose_from(*start, "start");
    if (goal && !goal->is_none()) query.goal = pose_from(*goal, "goal");
    tightfit::PlanResult r;
    {
      py::gil_scoped_release release;
      r = env_->plan(query, tightfit::Termination(limit));
    }
    return raw_result(r);
  }

  const Scene& scene() const { return env_->scene(); }

 private:
  static Pose pose_from(const py::object& obj, const char* what) {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 1 || a.shape(0) != 3)
      throw tightfit::SceneError(std::string(what) + ": must be (x, y, theta), three numbers");
    const auto v = a.unchecked<1>();
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(v(k))) throw tightfit::SceneError(std::string(what) + ": must be three finite numbers");
    return {v(0), v(1), v(2)};
  }

  std::unique_ptr<tightfit::Environment> env_;
};

py::object validate(const Scene& scene, const py::object& path, double tol) {
  if (!std::isfinite(tol) || tol < 0.0) throw tightfit::SceneError("tol: must be a finite number >= 0");
  const std::vector<Pose> poses = poses_from(path, "path");
  tightfit::Validation v;
  if (poses.empty()) {
    v.reason = "empty path";
  } else {
    py::gil_scoped_release release;
    tightfit::ValidationOptions vo;
    vo.tolerance = tol;
    v = tightfit::validate_path(scene, poses, vo);
  }
  return to_python(v.to_json());
}

std::string render(const Scene& scene, const py::object& path, bool show_cover, const std::string& title,
                   double width_px, int robot_copies) {
  const std::vector<Pose> poses = path.is_none() ? std::vector<Pose>{} : poses_from(path, "path");
  if (!std::isfinite(width_px) || width_px <= 0.0) throw tightfit::SceneError("width_px: must be a positive number");
  if (robot_copies < 0) throw tightfit::SceneError("robot_copies: must be >= 0");
  py::gil_scoped_release release;
  tightfit::RenderOptions ro;
  ro.show_cover = show_cover;
  ro.title = title;
  ro.width_px = width_px;
  ro.robot_copies = robot_copies;
  std::unique_ptr<tightfit::CellPlanner> planner;
  if (show_cover) {
    planner = std::make_unique<tightfit::CellPlanner>(scene, tightfit::options_from_scene(scene));
    planner->setup();
  }
  return tightfit::render_svg(scene, planner ? planner->cover() : nullptr, poses, ro);
}

Settings settings_of(std::optional<double> time_limit, std::optional<long> max_nodes,
                     std::optional<int> robot_points, std::optional<double> alpha_max, std::optional<double> step,
                     std::optional<double> heuristic_weight, std::optional<double> max_memory_mb,
                     std::optional<bool> certify) {
  return Settings{time_limit, alpha_max, step, heuristic_weight, max_memory_mb, max_nodes, robot_points, certify};
}

}  // namespace

PYBIND11_MODULE(_tightfit, m) {
  m.doc() = "tightfit's compiled core; use the package `tightfit`, which wraps it";

  // Bad input (SceneError) is a ValueError; an internal failure (a bug, InternalError) a
  // RuntimeError; an output that cannot be written an OSError.  The messages are the library's
  // one-line what(), as the CLI prints them after "tightfit: error: ".
  static py::exception<tightfit::SceneError> scene_error(m, "SceneError", PyExc_ValueError);
  static py::exception<tightfit::InternalError> internal_error(m, "InternalError", PyExc_RuntimeError);
  static py::exception<tightfit::OutputError> output_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tightfit::SceneError& e) {
      PyErr_SetString(scene_error.ptr(), e.what());
    } catch (const tightfit::InternalError& e) {
      PyErr_SetString(internal_error.ptr(), e.what());
    } catch (const tightfit::OutputError& e) {
      PyErr_SetString(output_error.ptr(), e.what());
    }
  });

  py::class_<Scene>(m, "Scene", "A parsed, validated scene (immutable)")
      .def_property_readonly("name", [](const Scene& s) { return s.name; })
      .def_property_readonly("robot", [](const Scene& s) { return points_array(s.robot); },
                             "N x 2 array, counter-clockwise, robot frame")
      .def_property_readonly("obstacles",
                             [](const Scene& s) {
                               py::list out;
                               for (const auto& o : s.obstacles) out.append(points_array(o));
                               return out;
                             },
                             "list of N x 2 arrays, counter-clockwise")
      .def_property_readonly("boundary", [](const Scene& s) { return points_array(s.boundary); },
                             "N x 2 array (the default boundary when the scene gives none)")
      .def_property_readonly("boundary_given", [](const Scene& s) { return s.boundary_given; })
      .def_property_readonly("start", [](const Scene& s) { return pose_array(s.start); }, "(x, y, theta)")
      .def_property_readonly("goal", [](const Scene& s) { return pose_array(s.goal); }, "(x, y, theta)")
      .def_property_readonly("settings", [](const Scene& s) { return to_python(s.settings); },
                             "the scene's \"tightfit\" key")
      .def_property_readonly("robot_radius", &Scene::robot_radius)
      .def_property_readonly("robot_diameter", &Scene::robot_diameter)
      .def("to_dict", [](const Scene& s) { return to_python(tightfit::scene_to_json(s)); },
           "The scene as a dict in the scene-file format (numbers read back bit-exactly)")
      .def("__repr__", [](const Scene& s) {
        return "<tightfit.Scene '" + s.name + "': robot " + std::to_string(s.robot.size()) + " vertices, " +
               std::to_string(s.obstacles.size()) + " obstacles>";
      })
      .def(py::pickle([](const Scene& s) { return tightfit::scene_to_json(s).dump(); },
                      [](const std::string& text) { return tightfit::parse_scene_text(text); }));

  m.def("load_scene", &load_scene_file, py::arg("path"),
        "Reads and validates a scene file; SceneError (a ValueError) names the file and the field at fault");
  m.def(
      "scene_from_json",
      &scene_from_text,
      py::arg("text"), "Validates scene-file text (the checks a file gets); SceneError names the field at fault");
  m.def(
      "_plan",
      [](const Scene& scene, std::optional<double> time_limit, std::optional<long> max_nodes,
         std::optional<int> robot_points, std::optional<double> alpha_max, std::optional<double> step,
         std::optional<double> heuristic_weight, std::optional<double> max_memory_mb, std::optional<bool> certify) {
        return plan_scene(scene, settings_of(time_limit, max_nodes, robot_points, alpha_max, step,
                                             heuristic_weight, max_memory_mb, certify));
      },
      py::arg("scene"), py::kw_only(), py::arg("time_limit") = py::none(), py::arg("max_nodes") = py::none(),
      py::arg("robot_points") = py::none(), py::arg("alpha_max") = py::none(), py::arg("step") = py::none(),
      py::arg("heuristic_weight") = py::none(), py::arg("max_memory_mb") = py::none(),
      py::arg("certify") = py::none(),
      "Plans scene.start -> scene.goal: (status, reason, path N x 3, stats dict); the GIL is released");

  py::class_<Environment>(m, "_Environment")
      .def(py::init([](const Scene& scene, std::optional<double> time_limit, std::optional<long> max_nodes,
                       std::optional<int> robot_points, std::optional<double> alpha_max, std::optional<double> step,
                       std::optional<double> heuristic_weight, std::optional<double> max_memory_mb,
                       std::optional<bool> certify) {
             return std::make_unique<Environment>(
                 scene, settings_of(time_limit, max_nodes, robot_points, alpha_max, step, heuristic_weight,
                                    max_memory_mb, certify));
           }),
           py::arg("scene"), py::kw_only(), py::arg("time_limit") = py::none(), py::arg("max_nodes") = py::none(),
           py::arg("robot_points") = py::none(), py::arg("alpha_max") = py::none(), py::arg("step") = py::none(),
           py::arg("heuristic_weight") = py::none(), py::arg("max_memory_mb") = py::none(),
           py::arg("certify") = py::none())
      .def("plan", &Environment::plan, py::arg("start") = py::none(), py::arg("goal") = py::none(),
           py::arg("time_limit") = py::none())
      .def_property_readonly("scene", &Environment::scene, py::return_value_policy::copy);

  m.def("validate", &validate, py::arg("scene"), py::arg("path"), py::arg("tol") = 0.0,
        "Certified check of a path (N x 3) for the whole robot: the verdict dict `tightfit validate` prints");
  m.def("render_svg", &render, py::arg("scene"), py::arg("path") = py::none(), py::kw_only(),
        py::arg("show_cover") = false, py::arg("title") = "", py::arg("width_px") = 900.0,
        py::arg("robot_copies") = 24, "An SVG picture of the scene and the path, as a string");
}
