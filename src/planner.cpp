// CellPlanner: A* over linearized cells (paper sections 4.6-4.8); see planner.hpp.
//
// Where tightfit departs from the paper, and why (measured on examples/scenes, see docs/planner.md):
//  * a cell is named by its point->region matching and an angle bucket, with every point migrated
//    eagerly to its deepest region after each step (lazy migration made steps as short as the sample
//    spacing);
//  * a cell is expanded once, over all of its crossable facets at once, and each move goes to the
//    centroid of the facet (a point in its relative interior), so that the robot touches only the
//    artificial wall it crosses and not the obstacles: the LP optimum at a vertex is not unique and
//    leaves the robot in contact;
//  * one more move per cell goes straight towards the goal as far as the cell allows;
//  * f-ties are broken towards the deeper node (larger g), not first-in-first-out;
//  * the heuristic distance weights rotation by the robot radius R.
#include "tightfit/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <optional>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::solved: return "solved";
    case PlanStatus::no_path: return "no_path";
    case PlanStatus::limit: return "limit";
    case PlanStatus::invalid_start: return "invalid_start";
    case PlanStatus::invalid_goal: return "invalid_goal";
  }
  return "unknown";
}

Termination::Termination(double seconds) {
  if (seconds > 0.0) {
    has_deadline_ = true;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(seconds));
  }
}

bool Termination::expired() const {
  return stop_requested() || (has_deadline_ && std::chrono::steady_clock::now() >= deadline_);
}

PlannerOptions options_from_scene(const Scene& scene, PlannerOptions o) {
  const nlohmann::json& s = scene.settings;
  if (!s.is_object()) throw SceneError("scene.tightfit: expected an object");
  for (auto it = s.begin(); it != s.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    auto number = [&](double lo, double hi) {
      if (!v.is_number()) throw SceneError("scene.tightfit." + key + ": expected a number");
      const double x = v.get<double>();
      if (!(x >= lo && x <= hi)) {
        std::ostringstream m;
        m << "scene.tightfit." << key << ": " << x << " is outside [" << lo << ", " << hi << "]";
        throw SceneError(m.str());
      }
      return x;
    };
    if (key == "robot_points") o.robot_points = static_cast<int>(number(0, 100000));
    else if (key == "alpha_max") o.alpha_max = number(0, 0.5);
    else if (key == "heuristic_weight") o.heuristic_weight = number(1, 100);
    else if (key == "time_limit_s") o.time_limit_s = number(0, 1e7);
    else if (key == "max_nodes") o.max_nodes = static_cast<long>(number(1, 1e12));
    else throw SceneError("scene.tightfit." + key + ": unknown setting");
  }
  return o;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Section 4.8: Euclidean distance in (x, y, R theta).
double distance(const Pose& a, const Pose& b, double R) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   R * R * (a.theta - b.theta) * (a.theta - b.theta));
}

struct Node {
  Pose pose;
  std::vector<int> assignment;
  long bucket = 0;  ///< angle bucket: round(theta / alpha_max)
  double g = 0.0;
  double f = 0.0;
  int parent = -1;
  bool closed = false;
};

std::uint64_t name_hash(const std::vector<int>& a, long bucket) {
  std::uint64_t h = 1469598103934665603ull ^ static_cast<std::uint64_t>(bucket);
  for (int r : a) h = (h ^ static_cast<std::uint64_t>(r)) * 1099511628211ull;
  return h;
}

class Search {
 public:
  Search(const Scene& scene, const FreeSpaceCover& cover, const PlannerOptions& opt,
         const Termination& term)
      : scene_(scene), cover_(cover), opt_(opt), term_(term) {
    ctx_.scene = &scene;
    ctx_.cover = &cover;
    ctx_.points = robot_points(scene.robot, opt.robot_points);
    ctx_.radius = scene.robot_radius();
    ctx_.alpha_max = opt.alpha_max > 0.0 ? opt.alpha_max : 0.2;
    ctx_.tol = 1e-12 * std::max(1.0, scene_extent());
    locate_tol_ = 1e-9 * scene.robot_diameter();
  }

  PlanResult run() {
    PlanResult res;
    res.stats.robot_points = static_cast<long>(ctx_.points.size());
    res.stats.alpha_max = ctx_.alpha_max;
    if (!admit(scene_.start, PlanStatus::invalid_start, "start", res)) return res;
    if (!admit(scene_.goal, PlanStatus::invalid_goal, "goal", res)) return res;
    if (scene_.start == scene_.goal) {
      res.status = PlanStatus::solved;
      res.reason = "start equals goal";
      res.path = {scene_.start, scene_.goal};
      return res;
    }
    try {
      search(res);
    } catch (const std::bad_alloc&) {
      res.status = PlanStatus::limit;
      res.reason = "out of memory after " + std::to_string(nodes_.size()) + " cells";
    }
    res.stats.opened_nodes = static_cast<long>(nodes_.size());
    res.stats.cells = static_cast<long>(nodes_.size());
    res.stats.closed_nodes = closed_;
    res.stats.lps = lps_;
    return res;
  }

 private:
  double scene_extent() const {
    const Box b = bounding_box(scene_.boundary);
    return std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
  }

  /// A start or goal pose must be free and every robot point must lie in a region.
  bool admit(const Pose& q, PlanStatus fail, const char* which, PlanResult& res) {
    const PoseCheck pc = check_pose(scene_, q);
    std::string why = pc.what;
    if (!pc.collision) {
      std::vector<int> a;
      if (assign(q, nullptr, a)) return true;
      why = "a robot point lies in no free region";
    }
    res.status = fail;
    res.reason = std::string(which) + " pose in collision: " + why;
    return false;
  }

  /// Eager migration (section 4.6): every point to the containing region deepest from artificial
  /// walls.  `hint` is the previous assignment.  False when a point is in no region.
  bool assign(const Pose& q, const std::vector<int>* hint, std::vector<int>& out) const {
    out.resize(ctx_.points.size());
    for (std::size_t i = 0; i < ctx_.points.size(); ++i) {
      const int r = cover_.deepest_region(place(q, ctx_.points[i]), locate_tol_,
                                          hint ? (*hint)[i] : -1);
      if (r < 0) return false;
      out[i] = r;
    }
    return true;
  }

  long bucket_of(double theta) const { return std::lround(theta / ctx_.alpha_max); }

  /// Adds a node unless a cell of that name exists; returns whether it was added.
  bool push(const Pose& q, std::vector<int>&& assignment, double g, int parent) {
    if (static_cast<long>(nodes_.size()) >= opt_.max_nodes) {
      node_limit_hit_ = true;
      return false;
    }
    const long bucket = bucket_of(q.theta);
    const std::uint64_t h = name_hash(assignment, bucket);
    auto& same = names_[h];
    for (int id : same)
      if (nodes_[static_cast<std::size_t>(id)].bucket == bucket &&
          nodes_[static_cast<std::size_t>(id)].assignment == assignment)
        return false;
    Node n;
    n.pose = q;
    n.assignment = std::move(assignment);
    n.bucket = bucket;
    n.g = g;
    n.f = g + opt_.heuristic_weight * distance(q, scene_.goal, ctx_.radius);
    n.parent = parent;
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(n));
    same.push_back(id);
    open_.push({nodes_.back().f, g, id});
    return true;
  }

  void search(PlanResult& res) {
    std::vector<int> a0;
    assign(scene_.start, nullptr, a0);
    push(scene_.start, std::move(a0), 0.0, -1);
    while (!open_.empty()) {
      if (term_.expired() || node_limit_hit_) {
        res.status = PlanStatus::limit;
        res.reason = term_.stop_requested() ? "stopped on request"
                     : node_limit_hit_
                         ? "node limit of " + std::to_string(opt_.max_nodes) + " cells reached"
                         : "time limit reached";
        return;
      }
      const Entry top = open_.top();
      open_.pop();
      Node& node = nodes_[static_cast<std::size_t>(top.id)];
      if (node.closed) continue;
      node.closed = true;
      ++closed_;
      if (expand(top.id)) {
        res.status = PlanStatus::solved;
        res.reason = "goal reached";
        res.path = trace(top.id);
        return;
      }
    }
    if (node_limit_hit_) {
      res.status = PlanStatus::limit;
      res.reason = "node limit of " + std::to_string(opt_.max_nodes) + " cells reached";
      return;
    }
    res.status = PlanStatus::no_path;
    res.reason = "search exhausted " + std::to_string(nodes_.size()) +
                 " cells without reaching the goal (at alpha_max " + std::to_string(ctx_.alpha_max) +
                 ")";
  }

  /// Builds the node's cell and generates its neighbours.  True when the goal is in the cell.
  bool expand(int id) {
    const Pose base = nodes_[static_cast<std::size_t>(id)].pose;
    const std::vector<int> assignment = nodes_[static_cast<std::size_t>(id)].assignment;
    const double g = nodes_[static_cast<std::size_t>(id)].g;
    const LinearizedCell cell(ctx_, base, assignment);
    ++lps_;
    if (cell.empty()) return false;
    if (cell.contains(scene_.goal)) return true;

    std::vector<Vec3> moves;
    const Polytope& P = cell.polytope();
    for (std::size_t f = 0; f < P.facets.size(); ++f)
      if (cell.facet_is_crossable(f)) moves.push_back(P.facet_centroid(f));
    if (auto ray = goal_ray(cell)) moves.push_back(*ray);

    for (const Vec3& x : moves) {
      const double lambda = cell.step_fraction(x);
      if (lambda <= 0.0) continue;
      const Pose q = cell.pose_at({lambda * x[0], lambda * x[1], lambda * x[2]});
      std::vector<int> next;
      if (!assign(q, &assignment, next)) continue;
      push(q, std::move(next), g + distance(base, q, ctx_.radius), id);
    }
    return false;
  }

  /// The farthest point of the straight step towards the goal that stays in the cell, when the plane
  /// it stops at is a crossable one (otherwise the move would end in contact, in the same cell).
  std::optional<Vec3> goal_ray(const LinearizedCell& cell) const {
    const Vec3 x = cell.step_to(scene_.goal);
    double t = 1.0;
    int hit = -1;
    const auto& hs = cell.constraints();
    for (std::size_t j = 0; j < hs.size(); ++j) {
      const double ax = hs[j].a[0] * x[0] + hs[j].a[1] * x[1] + hs[j].a[2] * x[2];
      if (ax > 0.0 && hs[j].b < t * ax) {
        t = hs[j].b / ax;
        hit = static_cast<int>(j);
      }
    }
    const double bmax = ctx_.radius * ctx_.alpha_max;
    bool rotation_bound = false;
    if (std::fabs(x[2]) * t > bmax) {
      t = bmax / std::fabs(x[2]);
      rotation_bound = true;
    }
    if (t <= 0.0) return std::nullopt;
    if (!rotation_bound && (hit < 0 || !cell.source(hit).crossable)) return std::nullopt;
    return Vec3{t * x[0], t * x[1], t * x[2]};
  }

  std::vector<Pose> trace(int id) const {
    std::vector<Pose> path{scene_.goal};
    for (int i = id; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent)
      path.push_back(nodes_[static_cast<std::size_t>(i)].pose);
    std::reverse(path.begin(), path.end());
    return path;
  }

  struct Entry {
    double f;
    double g;
    int id;
    bool operator<(const Entry& o) const {  // priority_queue pops the largest: smallest f first
      if (f != o.f) return f > o.f;
      if (g != o.g) return g < o.g;  // deeper first on plateaus
      return id > o.id;
    }
  };

  const Scene& scene_;
  const FreeSpaceCover& cover_;
  const PlannerOptions& opt_;
  const Termination& term_;
  CellContext ctx_;
  double locate_tol_ = 0.0;
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, std::vector<int>> names_;
  std::priority_queue<Entry> open_;
  long closed_ = 0;
  long lps_ = 0;
  bool node_limit_hit_ = false;
};

}  // namespace

CellPlanner::CellPlanner(const Scene& scene, PlannerOptions options)
    : scene_(scene), options_(options) {
  if (options_.robot_points < 0) throw SceneError("robot_points: must be >= 0");
  if (!(options_.alpha_max >= 0.0 && options_.alpha_max <= 0.5))
    throw SceneError("alpha_max: must be in [0, 0.5] radians");
  if (!(options_.heuristic_weight >= 1.0)) throw SceneError("heuristic_weight: must be >= 1");
  if (options_.max_nodes < 1) throw SceneError("max_nodes: must be >= 1");
}

CellPlanner::~CellPlanner() = default;

void CellPlanner::setup() {
  if (cover_) return;
  const auto t0 = Clock::now();
  cover_ = std::make_unique<FreeSpaceCover>(scene_);
  cover_time_s_ = seconds_since(t0);
}

void CellPlanner::clear() {}

const FreeSpaceCover* CellPlanner::cover() const { return cover_.get(); }

PlanResult CellPlanner::solve() { return solve(Termination(options_.time_limit_s)); }

PlanResult CellPlanner::solve(const Termination& termination) {
  const auto t0 = Clock::now();
  setup();
  Search search(scene_, *cover_, options_, termination);
  PlanResult res = search.run();
  if (res.status == PlanStatus::solved && options_.certify) {
    const auto tv = Clock::now();
    const Validation v = validate_path(scene_, res.path);
    res.stats.validate_time_s = seconds_since(tv);
    if (!v.valid) {
      // The cells are exact by construction, so this is an internal failure: say so with a reproducer.
      std::ostringstream m;
      m.precision(17);
      m << "internal error: planned path failed certification (" << v.reason << ") scene="
        << scene_to_json(scene_).dump();
      throw std::logic_error(m.str());
    }
  }
  res.stats.steps = res.path.empty() ? 0 : static_cast<long>(res.path.size()) - 1;
  res.stats.cover_regions = static_cast<long>(cover_->regions().size());
  res.stats.cover_time_s = cover_time_s_;
  res.stats.time_s = seconds_since(t0);
  return res;
}

}  // namespace tightfit
