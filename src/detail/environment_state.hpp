// Environment::State: the per-scene structures an Environment builds once (environment.hpp), and the
// lock that makes the build happen once.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "detail/guide_route.hpp"
#include "detail/heuristic_field.hpp"
#include "detail/move_generation.hpp"
#include "detail/pose_field.hpp"
#include "detail/shared_once.hpp"
#include "detail/spin_move.hpp"
#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/environment.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {

/// What the queries share, complete once `ready` is true; never changed after that.
struct Environment::Built {
  std::unique_ptr<FreeSpaceCover> cover;
  CellContext context;           ///< make_context's: robot points and convex pieces, cell sizes
  detail::InscribedDisc disc;    ///< the heuristic field's robot point and erosion
  std::optional<PoseChecker> checker;
  std::vector<detail::ArcCentre> arcs;  ///< the arc moves' centres (move_generation.hpp)
  detail::SwingDisc swing;                        ///< the spin moves' disc (spin_move.hpp)
  std::optional<detail::PointClearance> clearance;  ///< the spin moves' room test
  double cover_time_s = 0.0;
  /// The query-independent parts of the search's two fields, built by the first query that needs
  /// each (the pose lattice only once a search has closed 64 cells), under its termination.
  mutable detail::SharedOnce<detail::HeuristicGrid> heuristic_grid;
  mutable detail::SharedOnce<detail::PoseLattice> pose_lattice;
  /// The guide route's conservative lattice (guide_route.hpp), built by the first query whose ends
  /// have room for it.
  mutable detail::SharedOnce<detail::PoseLattice> route_lattice;
  /// The spin moves' sites (spin_move.hpp), built by the first search that meets a cell the walls
  /// stop turning.
  mutable detail::SharedOnce<detail::SpinSites> spin_sites;
};

struct Environment::State {
  Scene scene;
  PlannerOptions options;
  /// How far a setup() got before its termination expired.
  enum class Outcome { ready, stopped_in_cover, stopped_in_pieces };
  struct Progress {
    Outcome outcome = Outcome::ready;
    long cover_regions = 0;     ///< of the cover, when built
    double cover_time_s = 0.0;
  };

  std::mutex mutex;
  std::condition_variable built_or_abandoned;
  bool building = false;               ///< guarded by mutex
  std::unique_ptr<const Built> built;  ///< set once, under mutex, before `ready`
  /// A cover built by a setup() stopped later, in the robot's decomposition: the next build keeps it.
  std::unique_ptr<FreeSpaceCover> partial_cover;  ///< guarded by mutex and `building`
  double partial_cover_time_s = 0.0;
  std::atomic<bool> ready{false};      ///< release-stored after `built`: readers need no lock

  /// Builds (or waits for another thread's build), polling `termination`.
  Progress build(const Termination& termination);
};

}  // namespace tightfit
