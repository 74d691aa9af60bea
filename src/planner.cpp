// CellPlanner: A* over linearized cells (paper sections 4.6-4.8); see planner.hpp.
//
// Where tightfit departs from the paper, and why (measured on examples/scenes; docs/planner.md has the
// figures):
//  * a cell is named by its point->region matching, its guards and its rotation and translation
//    range, every point migrated eagerly to its deepest region after each step (lazy migration made
//    steps as short as the sample spacing);
//  * a pose counts as explored when an expanded cell contains it (comparison by canonical form,
//    section 4.5), not when its name was seen: names multiply in open areas, and the first pose of a
//    name may sit where its linearized cell is pinched;
//  * moves go to the centroid of a crossable facet and to its corner nearest the goal, not to the LP
//    optimum (a vertex, not unique, and in contact with every constraint there), plus one move
//    straight towards the goal as far as the cell allows;
//  * a cell is expanded one move at a time, best f first, and re-queued by its next move (the paper
//    does not say; this keeps the opened count near the closed count);
//  * weighted A* (w = 4), f-ties towards the deeper node (larger g), rotation weighted by R;
//  * h adds the detour the walls force, from a 2-D cost-to-go field of the robot's inscribed disc
//    (detail/heuristic_field.hpp), and each expansion also tries one long certified translation along
//    that field (detail/move_generation.hpp);
//  * once a search has closed 64 cells, h takes the detour from an (x, y, theta) lattice field of the
//    robot's own footprint instead (detail/pose_field.hpp), which knows the gaps the disc passes and
//    the robot does not;
//  * the search runs from the goal when the goal is the tight end (search_from_goal below);
//  * the first expansion tries one certified route the whole way, found on a conservative (x, y,
//    theta) lattice (detail/guide_route.hpp): in open space it replaces every cell;
//  * a cell the walls stop turning also gives chains of certified motions: turns about a spin site
//    where the robot's swing disc fits (detail/spin_move.hpp), the motion that led into it
//    repeated, and turns about the walls' centres of curvature (detail/move_generation.hpp).
// The search's parts -- the fields, the cell index, move generation and the budget -- are units of
// their own in src/detail/, each with its unit test.
#include "tightfit/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <queue>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "detail/cell_index.hpp"
#include "detail/heuristic_field.hpp"
#include "detail/move_generation.hpp"
#include "detail/pose_field.hpp"
#include "detail/pose_metric.hpp"
#include "detail/scene_input.hpp"
#include "detail/search_budget.hpp"
#include "detail/spin_move.hpp"
#include "detail/tight_end.hpp"
#include "tightfit/cell.hpp"
#include "detail/environment_state.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/environment.hpp"
#include "tightfit/shorten.hpp"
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

std::atomic<bool> inject_certification_failure{false};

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
    // The cell's size: its own range, shared with the constructor and the CLI.
    auto sized = [&]() {
      if (!v.is_number()) throw SceneError("scene.tightfit." + key + ": expected a number");
      const double x = v.get<double>();
      if (const std::string e = setting_range_error(scene, key, x); !e.empty())
        throw SceneError("scene.tightfit." + key + ": " + e);
      return x;
    };
    if (key == "robot_points") o.robot_points = static_cast<int>(number(0, PlannerOptions::max_robot_points));
    else if (key == "alpha_max") o.alpha_max = sized();
    else if (key == "heuristic_weight") o.heuristic_weight = number(1, 100);
    else if (key == "step") o.step = sized();
    else if (key == "time_limit_s") o.time_limit_s = number(0, 1e7);
    else if (key == "max_nodes") o.max_nodes = static_cast<long>(number(1, 1e12));
    else if (key == "max_memory_mb") o.max_memory_mb = number(1, 1e9);
    else throw SceneError("scene.tightfit." + key + ": unknown setting");
  }
  return o;
}

double min_step(const Scene& scene) { return 1e-3 * scene.robot_diameter(); }

std::string alpha_max_range_error(double x) {
  using detail::format_number;
  if (x == 0.0 || (x >= kMinAlphaMax && x <= kMaxAlphaMax)) return "";
  return format_number(x) + " is outside [" + format_number(kMinAlphaMax) + ", " + format_number(kMaxAlphaMax) +
         "] radians (0: the default, 0.2); " + format_number(kMinAlphaMax) +
         " is the smallest that works: a smaller turn moves the robot less than the planner's smallest move, "
         "1e-3 of its diameter";
}

std::string setting_range_error(const Scene& scene, const std::string& key, double x) {
  using detail::format_number;
  if (key == "alpha_max") return alpha_max_range_error(x);
  if (key == "step") {
    const double lo = min_step(scene), hi = SceneLimits::max_abs_coordinate;
    if (x == 0.0 || (x >= lo && x <= hi)) return "";
    return format_number(x) + " is outside [" + format_number(lo) + ", " + format_number(hi) +
           "] (0: the default, the robot radius); " + format_number(lo) +
           " is the smallest that works: 1e-3 of the robot's diameter, the planner's smallest move";
  }
  return "";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using detail::pose_distance;

/// A per-scene part built under a termination (Environment::Built's SharedOnce members): kept only
/// when its construction completed.
template <class T>
std::unique_ptr<const T> complete_or_null(T&& built) {
  if (!built.complete) return nullptr;
  return std::make_unique<const T>(std::move(built));
}

/// A move not yet generated: the f of the child, its pose, and the poses between the parent and it
/// (the chain of a spin, continuation or arc move; empty for a step inside the parent's cell or one
/// straight certified motion).
struct Move {
  double f = 0.0;
  Pose q;
  std::vector<Pose> via;
};

struct Node {
  Pose pose;
  std::vector<Pose> via;  ///< poses between the parent's pose and this one (Move::via)
  CellName name;  ///< moved into the cell index when the node is expanded
  std::uint64_t digest = 0;  ///< name_digest(name)
  /// Moves not yet generated, best last: a cell is expanded one facet at a time, as in the paper's
  /// section 4.7, and goes back on the open list after each.
  std::vector<Move> pending;
  double g = 0.0;
  double f = 0.0;
  int parent = -1;
  bool closed = false;
};

std::string stop_reason(const Termination& t, const char* phase) {
  return std::string(t.stop_requested() ? "stopped on request" : "time limit reached") + " while " + phase;
}

/// One query's A*: the nodes and open list, with its parts -- the heuristic field, the cell index,
/// move generation and the budget -- each in its own unit under src/detail/.
class Search {
 public:
  /// Plans `query` from `from` to `to`: its start and goal, or the other way round (see
  /// Environment::plan).  `env` holds the per-scene parts (the cover, the cell context, the disc and
  /// the pose checker), shared read-only by every query.
  /// `target_cell` is the cell about `to`, if the caller built it (search_from_goal's end cells);
  /// run() builds it otherwise.
  Search(const Environment::Built& env, const Scene& scene, const PlannerOptions& opt, const Termination& term,
         const Query& query, const Pose& from, const Pose& to, std::optional<LinearizedCell> target_cell)
      : scene_(scene), query_(query), from_(from), to_(to), opt_(opt), term_(term), budget_(opt, term),
        env_(env), checker_(*env.checker), ctx_(env.context), disc_(env.disc),
        target_cell_(std::move(target_cell)), index_(ctx_.radius, ctx_.step, ctx_.alpha_max, ctx_.locate_tol) {
    min_step_ = 1e-3 * scene.robot_diameter();
    // theta is not wrapped (the path contract), so cells a turn apart are different cells; bound the
    // search to half a turn either way beyond the start and goal so that it is finite.
    theta_lo_ = std::min(query.start.theta, query.goal.theta) - M_PI;
    theta_hi_ = std::max(query.start.theta, query.goal.theta) + M_PI;
  }

  PlanResult run() {
    PlanResult res;
    res.stats.robot_points = static_cast<long>(ctx_.points.size());
    res.stats.alpha_max = ctx_.alpha_max;
    // Each admission is an exact pose check and a point location, O(robot points) with a large
    // constant: tens of milliseconds for a 20,000-vertex robot, so the termination is polled between.
    if (stopped_before_search(res)) return res;
    const bool forward = from_ == query_.start;
    if (!admit(query_.start, PlanStatus::invalid_start, "start", res, forward ? from_clearance_ : to_clearance_))
      return res;
    if (stopped_before_search(res)) return res;
    if (!admit(query_.goal, PlanStatus::invalid_goal, "goal", res, forward ? to_clearance_ : from_clearance_))
      return res;
    if (stopped_before_search(res)) return res;
    if (from_ == to_) {
      res.status = PlanStatus::solved;
      res.reason = "start equals goal";
      res.path = {from_, to_};
      return res;
    }
    // The target's own cell: a pose in it reaches the target by one certified step.  A target in
    // contact lies on the boundary of every other cell's certified set (each row keeps a rotation
    // margin, so a tight constraint there has no slack to give), and only its own cell, built about
    // it, contains it: without this the search exhausts every cell next to it (a goal touching a
    // face: no_path after 10,180 cells; the same scene from that pose as the start: 5 cells).
    if (!target_cell_) {
      target_cell_.emplace(ctx_, to_);
      if (stopped_before_search(res)) return res;
    }
    if (target_cell_->empty()) target_cell_.reset();
    {
      const auto t0 = Clock::now();
      detail::HeuristicFieldOptions fo;
      fo.termination = term_;
      // The grid is the scene's (shared); a grid the termination stopped gives no field, as before.
      const detail::HeuristicGrid* grid = env_.heuristic_grid.get(term_, [&](const Termination& t) {
        detail::HeuristicFieldOptions go = fo;
        go.termination = t;
        return complete_or_null(detail::build_heuristic_grid(scene_, *ctx_.cover, disc_, go));
      });
      grid_ = grid;
      static const detail::HeuristicGrid kNoGrid;  // incomplete: the field is not available
      field_.emplace(grid != nullptr ? *grid : kNoGrid, disc_, from_, to_, fo);
      res.stats.field_time_s = seconds_since(t0);
    }
    try {
      search(res);
      if (res.status == PlanStatus::no_path) {
        // Comparing cells across names prunes hard; before saying no_path, search again with a
        // careful comparison: a cell of another name explores only the poses deep inside it.
        opened_before_ = static_cast<long>(nodes_.size());
        reset(/*careful=*/true);
        search(res);
      }
      report_progress(true);
    } catch (const std::bad_alloc&) {
      // Give the search's memory back before anything else: the reason and the caller need some.
      const long opened = opened_before_ + static_cast<long>(nodes_.size());
      reset(careful_);
      opened_before_ = opened;
      res.status = PlanStatus::limit;
      res.path.clear();
      res.reason = "out of memory (std::bad_alloc) after " + std::to_string(opened) + " nodes";
    }
    res.stats.opened_nodes = opened_before_ + static_cast<long>(nodes_.size());
    if (opt_.record_cells) {
      res.cells.reserve(nodes_.size());
      for (const Node& n : nodes_) res.cells.push_back({n.pose, n.parent});
    }
    res.stats.cells = cells_;
    res.stats.closed_nodes = closed_;
    res.stats.lps = lps_;
    return res;
  }

 private:
  /// Whether the termination expired before the search began (the admissions and the target's cell
  /// take O(robot points) each); if so, `res` says `limit`.
  bool stopped_before_search(PlanResult& res) const {
    if (!term_.expired()) return false;
    res.status = PlanStatus::limit;
    res.reason = stop_reason(term_, "admitting the start and goal");
    return true;
  }

  /// A start or goal pose must be free and every robot point must lie in a region; `clearance` gets
  /// its clearance (the guide route's test of room at the ends).
  bool admit(const Pose& q, PlanStatus fail, const char* which, PlanResult& res, double& clearance) {
    const PoseCheck pc = checker_.check(q);
    clearance = pc.clearance;
    std::string why = pc.what;
    if (!pc.collision) {
      const CellName name = cell_name(ctx_, q);
      if (std::find(name.regions.begin(), name.regions.end(), -1) == name.regions.end()) return true;
      why = "a robot point lies in no free region";
    }
    res.status = fail;
    res.reason = std::string(which) + " pose in collision: " + why;
    return false;
  }

  /// Section 4.8's optimistic distance to the goal, with the rotation still to do weighted by 2R
  /// rather than R (g keeps R): in a tight passage the turn is the hard part, and the search should
  /// not trade it for translation.  Measured: bend 0.5 % 383 -> 122 cells, fish 21,452 -> 18,607.
  ///
  /// Plus the detour the walls force (the heuristic field's grid distance of the robot's disc centre
  /// minus its distance in the open), less R: a detour shorter than the robot's radius is within what
  /// turning the robot alone changes for that point, and within the grid's error, so it is no evidence
  /// of a wall.  Measured (closed cells): two 10 x 10 mazes 5,796 / 10,271 -> 274 / 385, fish 10,595 ->
  /// 2,224, while wrench, feeder, rail, peg_slot and bend are unchanged (259, 410, 415, 35, 28); without
  /// the R dead zone wrench 366, feeder 459, rail 460; with h = max(Euclidean, field) the mazes 181 /
  /// 298 but feeder 639 and peg_slot_0.5 48.  A pose the field does not reach gets the field's largest
  /// value on top: late, never pruned, so no_path still means the cells were exhausted.
  ///
  /// Once the pose field is built (build_pose_field), its detour -- lattice distance minus the same
  /// in the open, rotation included -- replaces the disc's, with the same R dead zone.
  double heuristic(const Pose& q) const {
    const double euclid = pose_distance(q, to_, 2.0 * ctx_.radius);
    if (pose_field_ && pose_field_->available()) {
      const double d = pose_field_->distance(q);
      if (!std::isfinite(d)) return euclid + pose_field_->max_distance();
      return euclid + std::max(0.0, d - pose_field_->open_distance(q) - ctx_.radius);
    }
    if (!field_ || !field_->available()) return euclid;
    const double geo = field_->distance(q);
    if (!std::isfinite(geo)) return euclid + field_->max_distance();
    return euclid + std::max(0.0, geo - field_->octile(q) - ctx_.radius);
  }

  /// The scene's spin sites, built by the first search that asks (detail/spin_move.hpp, from the
  /// heuristic grid).  Asked at the first cell that cannot turn fully: a search that never meets one
  /// (open space, where the first expansion's guide route solves it) never pays for them.
  void find_sites() {
    sites_asked_ = true;
    if (grid_ == nullptr) return;
    spin_sites_ = env_.spin_sites.get(term_, [&](const Termination& t) {
      return complete_or_null(detail::find_spin_sites(*grid_, env_.swing, *env_.clearance, t));
    });
  }

  /// Adds a node unless an expanded cell already explores its pose; returns whether it was added.
  bool push(const Pose& q, double g, int parent, std::vector<Pose> via = {}) {
    if (!budget_.admit_node(opened_before_ + static_cast<long>(nodes_.size()))) return false;
    // Explored by a cell under the stricter other-name rule: explored whatever q's name, so q need not
    // be named (identical results; measured: fish 3.09 -> 1.91 s, keyhole_10 0.33 -> 0.10 s).
    if (index_.explores_by_any_name(q, cell_range(ctx_, q), parent, careful_)) return false;
    CellName name = cell_name(ctx_, q);
    if (std::find(name.regions.begin(), name.regions.end(), -1) != name.regions.end()) return false;
    const std::uint64_t digest = detail::name_digest(name);
    if (index_.explores(q, name, digest, parent, careful_)) return false;
    Node n;
    n.pose = q;
    n.via = std::move(via);
    n.name = std::move(name);
    n.digest = digest;
    n.g = g;
    n.f = g + opt_.heuristic_weight * heuristic(q);
    n.parent = parent;
    heap_bytes_ += n.name.regions.capacity() * sizeof(int) + n.name.guards.capacity() * sizeof(Guard) +
                   n.via.capacity() * sizeof(Pose);
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(n));
    open_.push({nodes_.back().f, g, id});
    return true;
  }

  void reset(bool careful) {
    careful_ = careful;
    nodes_ = {};  // not clear(): give the memory back (the careful search counts it afresh)
    index_.clear();
    open_ = {};
    heap_bytes_ = 0;
  }

  /// The search's own count of the memory it holds (PlannerOptions::max_memory_mb): the node array,
  /// each node's vectors, the open list and the cell index.  Allocator overhead is not counted; it is
  /// an estimate, within a small factor of the heap growth (docs/limits.md).
  std::size_t memory_bytes() const {
    return nodes_.capacity() * sizeof(Node) + heap_bytes_ + open_.size() * sizeof(Entry) + index_.memory_bytes();
  }

  void search(PlanResult& res) {
    push(from_, 0.0, -1);
    while (!open_.empty()) {
      report_progress(false);
      const std::size_t memory = memory_bytes();
      if (const auto cause = budget_.exceeded(memory); cause != detail::SearchBudget::Cause::none) {
        res.status = PlanStatus::limit;
        res.reason = budget_.reason(cause, memory, static_cast<long>(nodes_.size()));
        return;
      }
      const Entry top = open_.top();
      open_.pop();
      Node& node = nodes_[static_cast<std::size_t>(top.id)];
      if (!node.closed) {
        if (index_.explores(node.pose, node.name, node.digest, node.parent, careful_)) continue;
        node.closed = true;
        ++closed_;
        best_remaining_ = std::min(best_remaining_, pose_distance(node.pose, to_, ctx_.radius));
        if (closed_ == kPoseFieldAfter) build_pose_field(res);
        if (expand(top.id)) {
          res.status = PlanStatus::solved;
          res.reason = "goal reached";
          res.path = trace(top.id);
          return;
        }
      }
      generate_next(top.id);
    }
    if (budget_.node_limit_hit()) {
      res.status = PlanStatus::limit;
      res.reason = budget_.reason(detail::SearchBudget::Cause::nodes, memory_bytes(), static_cast<long>(nodes_.size()));
      return;
    }
    res.status = PlanStatus::no_path;
    res.reason = "search exhausted " + std::to_string(closed_) +
                 " cells without reaching the goal (at alpha_max " + detail::format_number(ctx_.alpha_max) +
                 ", step " + detail::format_number(ctx_.step) + ")";
  }

  /// The search has closed kPoseFieldAfter cells without reaching the goal: the disc's field may be
  /// leading it into passages the robot's shape cannot pass (detail/pose_field.hpp).  Builds the pose
  /// field and, when it connects start and goal, re-keys every open node and pending move by the new
  /// heuristic.  Later searches of this query (the careful one) keep it.  Not built at once because
  /// it costs 5-20 ms (400,000 lattice nodes on OMPL.app's mazes), more than most searches that
  /// need no help take in all: Maze_planar closes 51 cells in about 20 ms.
  void build_pose_field(PlanResult& res) {
    if (pose_field_) return;
    const auto t0 = Clock::now();
    detail::PoseFieldOptions po;
    po.rotation_weight = ctx_.radius;
    po.termination = term_;
    // The lattice is the scene's (shared); one the termination stopped gives no field, as before.
    const detail::PoseLattice* lattice = env_.pose_lattice.get(term_, [&](const Termination& t) {
      detail::PoseFieldOptions lo = po;
      lo.termination = t;
      return complete_or_null(detail::build_pose_lattice(scene_, *ctx_.cover, disc_.radius / 2, lo));
    });
    static const detail::PoseLattice kNoLattice;  // incomplete: the field is not available
    // Falls back to a lattice of this query's own where the scene's misses a passage narrower than a
    // pixel (detail/pose_field.hpp, "Levels").
    pose_field_.emplace(detail::pose_field_for_query(scene_, *ctx_.cover, disc_.radius / 2,
                                                     lattice != nullptr ? *lattice : kNoLattice, from_, to_, po));
    res.stats.field_time_s += seconds_since(t0);
    if (!pose_field_->available()) return;
    open_ = {};
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      Node& n = nodes_[i];
      if (!n.closed) {
        n.f = n.g + opt_.heuristic_weight * heuristic(n.pose);
        open_.push({n.f, n.g, static_cast<int>(i)});
        continue;
      }
      if (n.pending.empty()) continue;
      for (Move& m : n.pending) m.f = n.g + move_length(n.pose, m) + opt_.heuristic_weight * heuristic(m.q);
      sort_pending(n.pending);
      open_.push({n.pending.back().f, n.g, static_cast<int>(i)});
    }
  }

  /// PlannerOptions::progress, rate-limited; `last` reports whatever the interval.  Called where the
  /// search polls its budget, so it adds one clock read per expansion when set, nothing otherwise.
  void report_progress(bool last) {
    if (!opt_.progress) return;
    const auto now = Clock::now();
    if (!last && now < next_progress_) return;
    next_progress_ = now + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(std::max(opt_.progress_interval_s, 0.0)));
    PlanProgress p;
    p.opened_nodes = opened_before_ + static_cast<long>(nodes_.size());
    p.closed_nodes = closed_;
    p.best_remaining = best_remaining_;
    p.elapsed_s = std::chrono::duration<double>(now - search_started_).count();
    opt_.progress(p);
  }

  /// Best (smallest f) last; ties by pose so that the order is deterministic.
  static void sort_pending(std::vector<Move>& pending) {
    std::sort(pending.begin(), pending.end(), [](const Move& a, const Move& b) {
      if (a.f != b.f) return a.f > b.f;
      return std::tie(a.q.x, a.q.y, a.q.theta) > std::tie(b.q.x, b.q.y, b.q.theta);
    });
  }

  /// The length (in x, y, R theta) of a move from `base`: through its chain, if it has one.
  double move_length(const Pose& base, const Move& m) const {
    double length = 0.0;
    Pose at = base;
    for (const Pose& p : m.via) length += pose_distance(at, p, ctx_.radius), at = p;
    return length + pose_distance(at, m.q, ctx_.radius);
  }

  /// Builds the node's cell, files it, and lists its moves (detail/move_generation.hpp), each
  /// certified (and shortened if need be).  True when the goal is in the cell.
  bool expand(int id) {
    Node& node = nodes_[static_cast<std::size_t>(id)];
    const Pose base = node.pose;
    const double g = node.g;
    const LinearizedCell cell(ctx_, base, node.name);
    index_.file(id, base, std::move(node.name), node.digest, cell);
    ++cells_;
    ++lps_;
    if (cell.empty()) return false;
    if (cell.contains(to_)) return true;
    if (target_cell_ && target_cell_->contains(base)) return true;  // base -> target inside its cell
    if (closed_ == 1 && try_guide_route(base)) return true;

    auto& pending = nodes_[static_cast<std::size_t>(id)].pending;
    auto add = [&](const Pose& q, std::vector<Pose> via = {}) {
      Move m{0.0, q, std::move(via)};
      m.f = g + move_length(base, m) + opt_.heuristic_weight * heuristic(q);
      heap_bytes_ += m.via.capacity() * sizeof(Pose);
      pending.push_back(std::move(m));
    };
    for (const Vec3& x : detail::cell_moves(cell, ctx_, to_)) {
      const double lambda = cell.step_fraction(x);
      if (lambda <= 0.0) continue;
      const Pose q = cell.pose_at({lambda * x[0], lambda * x[1], lambda * x[2]});
      if (q.theta < theta_lo_ || q.theta > theta_hi_) continue;
      // Steps shorter than 0.1 % of the robot's diameter (a fifth of a 0.5 % gap) only creep towards
      // a pinch point where constraints meet, each cell's facet centroid halfway to it: they add
      // cells, not progress.  Measured against 1e-5 D: closed cells bend_0.5 57 -> 45,
      // peg_slot_0.5 48 -> 34, rail 464 -> 425.
      if (pose_distance(base, q, ctx_.radius) < min_step_) continue;
      add(q);
    }
    // Measured (closed cells): open rooms 60 and 100 across 207 / 346 -> 39 / 62, wrench 259 -> 223,
    // feeder 410 -> 391, rail 415 -> 382.
    if (field_)
      if (auto q = detail::guide_move(*field_, checker_, base, 1.5 * ctx_.radius)) add(*q);
    if (!rotates_fully(cell)) {
      std::vector<std::vector<Pose>> chains;
      add_spin_moves(cell, chains);
      add_continuation(id, chains);
      add_arc_moves(base, chains);
      for (std::vector<Pose>& chain : chains) {  // each ends at the child; the rest is its via
        const Pose q = chain.back();
        chain.pop_back();
        add(q, std::move(chain));
      }
    }
    heap_bytes_ += pending.capacity() * sizeof(pending[0]);
    sort_pending(pending);
    return false;
  }

  /// Spin moves (detail/spin_move.hpp) from a cell the walls stop turning, appended to `chains`:
  /// where the swing disc fits near the cell's base, the fan of turns about that site.
  void add_spin_moves(const LinearizedCell& cell, std::vector<std::vector<Pose>>& chains) {
    detail::SpinOptions so;
    so.theta_lo = theta_lo_, so.theta_hi = theta_hi_;
    const Pose& base = cell.base();
    const Vec2 c = place(base, env_.swing.centre);
    if (!sites_asked_) find_sites();
    if (spin_sites_ == nullptr) return;
    // The nearest site the robot can be centred on.
    for (const detail::SpinSite* site : detail::sites_near(*spin_sites_, c, so.reach * env_.swing.radius)) {
      std::vector<detail::SpinChain> fan = detail::spin_chains(*site, env_.swing, checker_, base, so);
      if (fan.empty()) continue;
      std::move(fan.begin(), fan.end(), std::back_inserter(chains));
      return;
    }
  }

  /// The continuation (detail/move_generation.hpp) of the motion that led to node `id`: where the
  /// walls stop the cell's turn they curve, or the passage is tight, and the motion that carried the
  /// robot into the cell often carries it on.  Only from cells the walls stop turning: in the open
  /// the cells are long already, and measured without the gate peg_slot_0.5 took 35 -> 42 cells,
  /// infeasible.json 2,576 -> 2,819.  At least two repetitions, or it is no more than a cell's step.
  /// Appended to `chains`.
  void add_continuation(int id, std::vector<std::vector<Pose>>& chains) {
    const Node& n = nodes_[static_cast<std::size_t>(id)];
    if (n.parent < 0) return;
    const Pose from = n.via.empty() ? nodes_[static_cast<std::size_t>(n.parent)].pose : n.via.back();
    if (pose_distance(from, n.pose, ctx_.radius) < 10.0 * min_step_) return;
    std::vector<Pose> chain =
        detail::continued_motion(checker_, from, n.pose, detail::kContinuationRepeats, theta_lo_, theta_hi_, term_);
    if (chain.size() >= 2) chains.push_back(std::move(chain));
  }

  /// Arc moves (detail/move_generation.hpp): about each centre of curvature of the walls whose arc
  /// is at least the robot's radius and passes within 2R of the robot's origin, a turn each way,
  /// repeated while certified; each step moves a point of the robot at most R / 8.  An arc smaller
  /// than the robot is a pocket to turn in, not a wall to follow (the spin moves serve those).
  /// Appended to `chains`.
  void add_arc_moves(const Pose& base, std::vector<std::vector<Pose>>& chains) {
    const double R = ctx_.radius;
    for (const detail::ArcCentre& a : env_.arcs) {
      const double d = norm(Vec2{base.x, base.y} - a.centre);
      if (a.r_hi < R || d < a.r_lo - 2.0 * R || d > a.r_hi + 2.0 * R) continue;
      const double step = 0.125 * R / (d + R);
      for (const double sign : {-1.0, 1.0}) {
        std::vector<Pose> chain =
            detail::arc_motion(checker_, base, a.centre, sign * step, detail::kContinuationRepeats, theta_lo_, theta_hi_,
                               term_);
        if (chain.size() >= 2) chains.push_back(std::move(chain));
      }
    }
  }

  /// Whether the cell reaches both ends of its rotation range (to within a thousandth): where it does
  /// not, the walls stop its turn, and the spin, continuation and arc moves are tried there.
  bool rotates_fully(const LinearizedCell& cell) const {
    const double end = 0.999 * ctx_.radius * ctx_.alpha_max;
    double lo = 0.0, hi = 0.0;
    for (const Vec3& v : cell.polytope().vertices) lo = std::min(lo, v[2]), hi = std::max(hi, v[2]);
    return lo <= -end && hi >= end;
  }

  /// The guide route (detail/guide_route.hpp) from the first expanded cell's pose, from_: true, with
  /// route_ set, when it reaches the target certified.  Only where both ends have a clearance of half
  /// the route lattice's pixel: nearer a wall the grown footprint blocks every node about the end, so
  /// the tight scenes (an end in a slot) do not pay for the lattice.
  bool try_guide_route(const Pose& base) {
    const double room = 0.5 * detail::route_pixel(scene_);
    if (from_clearance_ < room || to_clearance_ < room) return false;
    const detail::PoseLattice* lattice = env_.route_lattice.get(term_, [&](const Termination& t) {
      return complete_or_null(detail::build_route_lattice(scene_, *ctx_.cover, t));
    });
    if (lattice == nullptr) return false;
    const std::vector<Pose> w = detail::lattice_route(*lattice, field_ && field_->available() ? &*field_ : nullptr,
                                                      ctx_.radius, base, to_, detail::kRouteMaxExpansions, term_);
    auto r = detail::certified_route(checker_, base, w, detail::kRouteMaxMotionChecks, term_);
    if (!r) return false;
    route_ = std::move(*r);
    return true;
  }

  /// Generates the node's best pending move that is not explored yet, then puts the node back on the
  /// open list, keyed by its next move.
  void generate_next(int id) {
    auto& pending = nodes_[static_cast<std::size_t>(id)].pending;
    while (!pending.empty()) {
      Move m = std::move(pending.back());
      pending.pop_back();
      const Pose base = nodes_[static_cast<std::size_t>(id)].pose;
      const double g = nodes_[static_cast<std::size_t>(id)].g + move_length(base, m);
      if (push(m.q, g, id, std::move(m.via))) break;
    }
    const Node& n = nodes_[static_cast<std::size_t>(id)];
    if (!n.pending.empty()) open_.push({n.pending.back().f, n.g, id});
  }

  /// The path to node `id`, then to the target: by the guide route when the node found one, else by
  /// one step (the target lies in the node's cell or the node in the target's).
  std::vector<Pose> trace(int id) const {
    std::vector<Pose> path;
    for (int i = id; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) {
      const Node& n = nodes_[static_cast<std::size_t>(i)];
      path.push_back(n.pose);
      path.insert(path.end(), n.via.rbegin(), n.via.rend());
    }
    std::reverse(path.begin(), path.end());
    if (route_.empty()) path.push_back(to_);
    path.insert(path.end(), route_.begin(), route_.end());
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
  const Query query_;
  const Pose from_, to_;
  const PlannerOptions& opt_;
  const Termination& term_;
  detail::SearchBudget budget_;
  const Environment::Built& env_;  ///< the per-scene parts, shared with other queries
  const PoseChecker& checker_;
  CellContext ctx_;
  const detail::InscribedDisc disc_;
  std::optional<detail::HeuristicField> field_;
  std::optional<LinearizedCell> target_cell_;  ///< the cell about to_, if not empty
  std::optional<detail::PoseField> pose_field_;
  double from_clearance_ = 0.0, to_clearance_ = 0.0;  ///< of from_ and to_, found by admit()
  const detail::HeuristicGrid* grid_ = nullptr;  ///< the heuristic field's grid, when complete
  const detail::SpinSites* spin_sites_ = nullptr;  ///< the scene's, once a spin move asked (find_sites)
  bool sites_asked_ = false;
  std::vector<Pose> route_;  ///< the guide route to the target (detail/guide_route.hpp), when one was found
  /// Measured (closed cells) building it after 1 / 48 / 64 / 100 closed cells: fish 283 / 319 / 337 /
  /// 373, keyhole_5 123 / 159 / 181 / 227, Barriers 546 / 578 / 594 / 630, UniqueSolutionMaze 411 /
  /// 458 / 474 / 510.  After 64 the searches that need no help (bend, peg_slot, OMPL.app's Maze and
  /// BugTrap, 50-69 cells) never build it; after 48 Maze_planar (51) did, a tenth of its time.
  static constexpr long kPoseFieldAfter = 64;
  detail::CellIndex index_;
  double theta_lo_ = 0.0, theta_hi_ = 0.0;
  std::vector<Node> nodes_;
  std::priority_queue<Entry> open_;
  long closed_ = 0;
  long lps_ = 0;
  long cells_ = 0;  ///< cells expanded (filed in the index) over both searches
  std::size_t heap_bytes_ = 0;  ///< memory held by the nodes' own vectors (see memory_bytes())
  double min_step_ = 0.0;
  long opened_before_ = 0;  ///< nodes of the first search, when the careful one runs
  bool careful_ = false;  ///< the second, careful search before saying no_path
  double best_remaining_ = INFINITY;  ///< PlanProgress::best_remaining
  Clock::time_point search_started_ = Clock::now();
  Clock::time_point next_progress_ = search_started_;
};

}  // namespace

CellPlanner::CellPlanner(const Scene& scene, PlannerOptions options) : scene_(scene), options_(options) {
  Environment::check_options(scene, options_);
}

CellPlanner::~CellPlanner() = default;

void CellPlanner::setup() { setup(Termination()); }

// The environment copies the scene when it is first needed, as the cover was built from the scene
// as it was at the first setup().
const Environment& CellPlanner::environment() {
  if (!env_) env_ = std::make_unique<Environment>(scene_, options_);
  return *env_;
}

bool CellPlanner::setup(const Termination& termination) { return environment().setup(termination); }

// Every solve() builds its search afresh (the environment's per-scene parts are the only state kept
// between queries), so there is nothing to forget; clear() is kept for the OMPL-style contract.
void CellPlanner::clear() {}

const FreeSpaceCover* CellPlanner::cover() const { return env_ ? env_->cover() : nullptr; }

PlanResult CellPlanner::solve() { return solve(Termination(options_.time_limit_s)); }

PlanResult CellPlanner::solve(const Termination& termination) {
  const Environment* env = nullptr;
  try {
    env = &environment();
  } catch (const std::bad_alloc&) {
    // Copying the scene into the environment ran out of memory: a limit, as anywhere in solve().
    PlanResult res;
    res.status = PlanStatus::limit;
    res.reason = "out of memory (std::bad_alloc)";
    return res;
  }
  return env->plan(Query{scene_.start, scene_.goal}, termination);
}

namespace {

/// Insertion tasks are tight at one end: a cart that wraps a rail can hardly move but along it.  A*
/// from the loose end reaches the tight mouth with a wide front and floods it; from the tight end the
/// first cells are forced along the slot, and once out the open space is easy.  The search runs from
/// the goal when the start's mean reach (detail/tight_end.hpp: how far the robot translates before
/// contact, averaged over directions, up to 2 R) is more than kTightEndRatio times the goal's.
/// Measured in docs/planner.md ("Searching from the tight end").
///
/// The cell about the end the search goes to is built here, once the direction is known: the
/// search's target cell.  It costs O(robot points) with a large constant (tens of milliseconds for a
/// 20,000-vertex robot); expired, or with an end in collision, no cell is built and the search
/// (which polls and admits the ends itself) says why.  The reaches cost at most 2 x 56 translation
/// checks, polled before each, the start's only where the goal's leaves room for the ratio.
struct EndCells {
  std::optional<LinearizedCell> target;  ///< about the goal, or about the start when from_goal
  bool from_goal = false;
};

EndCells search_from_goal(const PoseChecker& checker, const CellContext& ctx, const Query& query,
                          const Termination& termination) {
  EndCells ends;
  if (termination.expired() || checker.check(query.start).collision || checker.check(query.goal).collision) {
    return ends;
  }
  const double cap = 2.0 * ctx.radius;
  const double at_goal = detail::mean_reach(checker, query.goal, cap, termination);
  // The start cannot reach farther than cap: with the goal's reach a third of it, forward.
  if (detail::kTightEndRatio * at_goal < cap)
    ends.from_goal = detail::mean_reach(checker, query.start, cap, termination) > detail::kTightEndRatio * at_goal;
  if (termination.expired()) return ends;
  ends.target.emplace(ctx, ends.from_goal ? query.start : query.goal);
  return ends;
}

/// Shortens a solved path in place (shorten.hpp) and records its measures before and after.  It gets
/// at most half of the time left, so that certifying the result -- no more work than certifying the
/// stretches it accepted -- keeps the other half.
void shorten_solved_path(const Scene& scene, bool shorten, const Termination& termination, PlanResult& res) {
  const PathMeasure raw = measure_path(scene, res.path);
  res.stats.raw_length = raw.length;
  res.stats.raw_rotation = raw.rotation;
  res.stats.raw_poses = static_cast<long>(raw.poses);
  PathMeasure now = raw;
  if (shorten) {
    Termination budget = termination;
    if (const auto deadline = termination.deadline(); deadline != Termination::Clock::time_point::max())
      budget = termination.timed(0.5 * std::chrono::duration<double>(deadline - Termination::Clock::now()).count());
    ShortenResult s = shorten_path(scene, res.path, ShortenOptions{}, budget);
    res.path = std::move(s.path);
    now = s.after;
    res.stats.shorten_time_s = s.time_s;
  }
  res.stats.length = now.length;
  res.stats.rotation = now.rotation;
  res.stats.poses = static_cast<long>(now.poses);
}


/// Certifies a solved path with validate_path against the query's start and goal: a path that fails
/// is an internal error (the cells are exact by construction), thrown with a reproducer; a
/// certification cut short by the termination drops the path and gives `limit`.
void certify(const Scene& scene, const Query& query, const Termination& termination, PlanResult& res) {
  // validate_path checks the ends against the scene's own start and goal.
  std::optional<Scene> own;
  if (!(scene.start == query.start && scene.goal == query.goal)) {
    own.emplace(scene);
    own->start = query.start;
    own->goal = query.goal;
    own->queries.clear();
  }
  const Scene& problem = own ? *own : scene;
  const auto tv = Clock::now();
  ValidationOptions vo;
  vo.termination = termination;
  const Validation v = validate_path(problem, res.path, vo);
  res.stats.validate_time_s = seconds_since(tv);
  if (v.stopped) {
    // Not certified, so not solved: the path is dropped with the rest of the search.
    res.status = PlanStatus::limit;
    res.reason = stop_reason(termination, "certifying the path");
    res.path.clear();
  } else if (!v.valid || inject_certification_failure.load()) {
    InternalError::Data data;
    data.scene = scene_to_json(problem);
    data.scene.erase("queries");  // the reproducer replays this query alone
    if (v.first_collision) data.poses.push_back(v.first_collision->pose);
    nlohmann::json path = nlohmann::json::array();
    for (const Pose& q : res.path) path.push_back({q.x, q.y, q.theta});
    data.detail = {{"check", "certification"},
                   {"validation", v.to_json()},
                   {"injected", v.valid},
                   {"path", std::move(path)}};
    throw InternalError("planned path failed certification (" +
                            (v.valid ? std::string("injected fault: TIGHTFIT_INJECT_FAULT=certify") : v.reason) + ")",
                        std::move(data));
  }
}
}  // namespace

PlanResult Environment::plan(const Query& query) const { return plan(query, Termination(options().time_limit_s)); }

PlanResult Environment::plan(const Query& query, const Termination& termination) const {
  const auto t0 = Clock::now();
  const Scene& scene = state_->scene;
  const PlannerOptions& options = state_->options;
  PlanResult res;
  const Built* env = nullptr;
  try {
    const State::Progress built = state_->build(termination);
    if (built.outcome != State::Outcome::ready) {
      res.status = PlanStatus::limit;
      res.reason = stop_reason(termination, built.outcome == State::Outcome::stopped_in_cover
                                                ? "building the free-space cover"
                                                : "decomposing the robot into convex pieces");
      res.stats.cover_regions = built.cover_regions;
      res.stats.cover_time_s = built.cover_time_s;
      res.stats.time_s = seconds_since(t0);
      return res;
    }
    env = state_->built.get();
    {
      EndCells ends = search_from_goal(*env->checker, env->context, query, termination);
      const bool from_goal = ends.from_goal;
      Search search(*env, scene, options, termination, query, from_goal ? query.goal : query.start,
                    from_goal ? query.start : query.goal, std::move(ends.target));
      res = search.run();
      if (from_goal) std::reverse(res.path.begin(), res.path.end());
      res.stats.searched_from_goal = from_goal;
    }  // the search's memory goes before the certification
    if (res.status == PlanStatus::solved) shorten_solved_path(scene, options.shorten, termination, res);
    // Said in the path file too: a reader of "solved" must be able to tell it was not checked.
    if (res.status == PlanStatus::solved && !options.certify) res.reason += " (not certified: certify is off)";
    if (res.status == PlanStatus::solved && options.certify) certify(scene, query, termination, res);
  } catch (const std::bad_alloc&) {
    // Out of memory outside the search's own handler (the cover, the certification): still a limit,
    // and the environment is usable afterwards (a half-built cover is not kept).
    res.status = PlanStatus::limit;
    res.path.clear();
    res.reason = "out of memory (std::bad_alloc)";
  }
  res.stats.steps = res.path.empty() ? 0 : static_cast<long>(res.path.size()) - 1;
  res.stats.cover_regions = env ? static_cast<long>(env->cover->regions().size()) : 0;
  res.stats.cover_time_s = env ? env->cover_time_s : 0.0;
  res.stats.time_s = seconds_since(t0);
  return res;
}

}  // namespace tightfit
