// Environment: the per-scene structures built once, under a lock (environment.hpp).  The queries
// themselves are planned in planner.cpp (Environment::plan), beside the search.
#include "tightfit/environment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "detail/environment_state.hpp"
#include "tightfit/cover.hpp"

namespace tightfit {

namespace {

using Clock = std::chrono::steady_clock;

/// Samples per axis of the robot's inscribed disc: each costs O(n), so a robot of many vertices gets
/// fewer (48 x 48 samples of a 20,000-vertex robot took 1.3 s without a poll); 48 up to 4,340 vertices.
int disc_samples(std::size_t vertices) {
  const double fit = std::sqrt(1e7 / static_cast<double>(std::max<std::size_t>(vertices, 1)));
  return static_cast<int>(std::clamp(fit, 8.0, 48.0));
}

/// The cell context of every query.  Throws Stopped when `termination` expires while the robot is
/// decomposed.
CellContext make_context(const Scene& scene, const FreeSpaceCover& cover, const PlannerOptions& opt,
                         const Termination& termination) {
  CellContext ctx;
  ctx.scene = &scene;
  ctx.cover = &cover;
  ctx.points = robot_points(scene.robot, opt.robot_points);
  ctx.pieces = convex_pieces(scene.robot, termination);
  ctx.radius = scene.robot_radius();
  ctx.alpha_max = opt.alpha_max > 0.0 ? opt.alpha_max : 0.2;
  ctx.step = opt.step > 0.0 ? opt.step : ctx.radius;
  const Box b = bounding_box(scene.boundary);
  ctx.tol = 1e-12 * std::max({1.0, b.hi.x - b.lo.x, b.hi.y - b.lo.y});
  ctx.locate_tol = 1e-9 * scene.robot_diameter();
  ctx.unguarded = unguarded_vertices(scene, cover);
  return ctx;
}

}  // namespace

Environment::Environment(Scene scene, PlannerOptions options) : state_(std::make_unique<State>()) {
  check_options(scene, options);
  state_->scene = std::move(scene);
  state_->options = options;
}

Environment::~Environment() = default;

void Environment::check_options(const Scene& scene, const PlannerOptions& options) {
  if (options.robot_points < 0 || options.robot_points > PlannerOptions::max_robot_points)
    throw SceneError("robot_points: must be in [0, " + std::to_string(PlannerOptions::max_robot_points) + "]");
  for (const auto& [key, value] : {std::pair<std::string, double>{"alpha_max", options.alpha_max},
                                   std::pair<std::string, double>{"step", options.step}})
    if (const std::string e = setting_range_error(scene, key, value); !e.empty()) throw SceneError(key + ": " + e);
  if (!(options.heuristic_weight >= 1.0)) throw SceneError("heuristic_weight: must be >= 1");
  if (options.max_nodes < 1) throw SceneError("max_nodes: must be >= 1");
  if (!(options.max_memory_mb > 0.0)) throw SceneError("max_memory_mb: must be > 0");
}

// One builder at a time, outside the lock; the others wait on the condition variable, waking every
// few milliseconds to poll their own termination, so that a query's time limit holds while another
// query builds.  A builder whose termination expires leaves `building` false and wakes the others,
// one of which then builds with its own termination.
Environment::State::Progress Environment::State::build(const Termination& termination) {
  if (ready.load(std::memory_order_acquire)) return {};
  std::unique_lock lock(mutex);
  while (building && !ready.load(std::memory_order_acquire)) {
    if (termination.expired()) return {Outcome::stopped_in_cover, 0, 0.0};
    built_or_abandoned.wait_for(lock, std::chrono::milliseconds(5));
  }
  if (ready.load(std::memory_order_acquire)) return {};
  building = true;
  std::unique_ptr<FreeSpaceCover> cover = std::move(partial_cover);
  double cover_time_s = partial_cover_time_s;
  lock.unlock();

  // Whatever happens below (a stop, std::bad_alloc, an InternalError), `building` is reset and the
  // waiters are woken; a cover already built is kept for the next attempt.
  Progress progress;
  std::unique_ptr<Built> done;
  struct Release {
    State& s;
    std::unique_ptr<FreeSpaceCover>& cover;
    double& cover_time_s;
    std::unique_ptr<Built>& done;
    ~Release() {
      {
        std::lock_guard guard(s.mutex);
        if (done) {
          s.built = std::move(done);
          s.ready.store(true, std::memory_order_release);
        } else {
          s.partial_cover = std::move(cover);
          s.partial_cover_time_s = cover_time_s;
        }
        s.building = false;
      }
      s.built_or_abandoned.notify_all();
    }
  } release{*this, cover, cover_time_s, done};

  if (!cover) {
    const auto t0 = Clock::now();
    CoverOptions co;
    co.termination = termination;
    try {
      cover = std::make_unique<FreeSpaceCover>(scene, co);
    } catch (const Stopped&) {
      return {Outcome::stopped_in_cover, 0, 0.0};
    }
    cover_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  progress.cover_regions = static_cast<long>(cover->regions().size());
  progress.cover_time_s = cover_time_s;
  auto b = std::make_unique<Built>();
  try {
    b->context = make_context(scene, *cover, options, termination);
    b->disc = detail::inscribed_disc(scene.robot, disc_samples(scene.robot.size()), termination);
  } catch (const Stopped&) {
    progress.outcome = Outcome::stopped_in_pieces;
    return progress;
  }
  b->checker.emplace(scene);
  b->swing = detail::swing_disc(scene.robot);
  b->arcs = detail::arc_centres(scene);
  b->clearance.emplace(scene);
  b->cover_time_s = cover_time_s;
  b->cover = std::move(cover);
  done = std::move(b);
  return progress;
}

bool Environment::setup(const Termination& termination) const {
  return state_->build(termination).outcome == State::Outcome::ready;
}

bool Environment::ready() const { return state_->ready.load(std::memory_order_acquire); }

const Scene& Environment::scene() const { return state_->scene; }
const PlannerOptions& Environment::options() const { return state_->options; }

const FreeSpaceCover* Environment::cover() const {
  return ready() ? state_->built->cover.get() : nullptr;
}

double Environment::cover_time_s() const { return ready() ? state_->built->cover_time_s : 0.0; }

}  // namespace tightfit
