// Termination: when a long computation must give up -- a deadline, a stop flag, or any of several.
//
// Modelled on OMPL's PlannerTerminationCondition (ompl/base/PlannerTerminationCondition.h): one
// condition, passed to every stage that may run long -- loading a scene (load_scene), the robot's
// convex decomposition (convex_pieces), the free-space cover (CoverOptions::termination), the search
// and the certification (CellPlanner::solve, ValidationOptions::termination) -- and composable
// (operator||, timed()).  The stages poll it with bounded work between two polls (docs/limits.md
// gives the measured gaps); a stage that cannot return a partial answer throws Stopped.
//
// A Termination is a handle: copies share one state, so a copy given to a stage sees a stop requested
// on the original.  Thread safety: request_stop() may be called from any thread, and from a signal
// handler (it is one lock-free atomic store); expired() may be called from any number of threads.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

namespace tightfit {

class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never expires by itself; request_stop() still ends it.  Allocates one small shared state.
  Termination();
  /// Expires `seconds` from now (<= 0 or NaN: no deadline, as Termination()).
  explicit Termination(double seconds);
  /// Expires at a deadline already fixed, e.g. counted from when the program started (the CLI's
  /// --time-limit includes loading the scene); one in the past makes expired() true at once.
  explicit Termination(Clock::time_point deadline);
  /// Expires when `condition` returns true (OMPL's PlannerTerminationConditionFn): called on every
  /// poll, from the thread that polls, so it must be cheap and, if the condition is shared between
  /// threads, thread-safe.  An empty function never expires.
  explicit Termination(std::function<bool()> condition);

  /// Makes this condition (and every copy of it, and every condition composed from it) expired from
  /// now on.  Async-signal-safe (a lock-free atomic store), callable from any thread.  O(1).
  void request_stop() const noexcept;
  /// Whether request_stop() was called on this condition or on one it was composed from.  O(parts).
  bool stop_requested() const noexcept;
  /// Whether the deadline of this condition or of one it was composed from has passed.  Reads the
  /// clock (tens of nanoseconds) once if there is a deadline.  O(parts).
  bool deadline_passed() const;
  /// stop_requested() || deadline_passed() || a condition function returns true: the question the
  /// stages poll.  Once true for a stop or a deadline, stays true.  O(parts).
  bool expired() const { return stop_requested() || deadline_passed() || condition_holds(*state_); }
  bool operator()() const { return expired(); }

  /// The earliest deadline among this condition and its parts; Clock::time_point::max() if none.
  Clock::time_point deadline() const;

  /// A condition that expires when `a` or `b` does (OMPL's plannerOrTerminationCondition).  It has a
  /// stop flag of its own: request_stop() on it ends it, not a nor b.
  friend Termination operator||(const Termination& a, const Termination& b);
  /// This condition or `seconds` from now, whichever comes first (OMPL's
  /// timedPlannerTerminationCondition, composed).
  Termination timed(double seconds) const;

 private:
  struct State {
    std::atomic<bool> stop{false};
    bool has_deadline = false;
    Clock::time_point deadline{};
    std::function<bool()> condition;
    std::vector<std::shared_ptr<const State>> parts;  ///< composed conditions (fixed at construction)
  };
  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be async-signal-safe");
  explicit Termination(std::shared_ptr<State> state) : state_(std::move(state)) {}
  static bool stopped(const State& s) noexcept;
  static void earliest(const State& s, Clock::time_point& best);
  static bool condition_holds(const State& s);
  std::shared_ptr<State> state_;
};

/// Thrown by a stage that cannot return a partial answer (load_scene, convex_pieces, the
/// FreeSpaceCover constructor) when its Termination expired.  Not an error: nothing is kept, and the
/// same call with a later termination starts afresh.
class Stopped : public std::runtime_error {
 public:
  explicit Stopped(const char* what = "stopped by its termination condition") : std::runtime_error(what) {}
};

}  // namespace tightfit
