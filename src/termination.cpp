// Termination (termination.hpp): a shared state of a stop flag, an optional deadline and the
// conditions it was composed from.  The parts are fixed at construction, so reading them needs no
// lock; only the flags change, and they are atomics.
#include "tightfit/termination.hpp"

#include <algorithm>
#include <utility>

namespace tightfit {

Termination::Termination() : state_(std::make_shared<State>()) {}

Termination::Termination(double seconds) : Termination() {
  if (seconds > 0.0) {  // false for NaN too
    // Far deadlines saturate instead of overflowing the clock's integer.
    const double max_s = std::chrono::duration<double>(std::chrono::hours(24 * 365 * 100)).count();
    state_->has_deadline = true;
    state_->deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(std::min(seconds, max_s)));
  }
}

Termination::Termination(Clock::time_point deadline) : Termination() {
  state_->has_deadline = true;
  state_->deadline = deadline;
}

void Termination::request_stop() const noexcept { state_->stop.store(true, std::memory_order_relaxed); }

bool Termination::stopped(const State& s) noexcept {
  if (s.stop.load(std::memory_order_relaxed)) return true;
  for (const auto& p : s.parts)
    if (stopped(*p)) return true;
  return false;
}

void Termination::earliest(const State& s, Clock::time_point& best) {
  if (s.has_deadline && s.deadline < best) best = s.deadline;
  for (const auto& p : s.parts) earliest(*p, best);
}

Termination::Termination(std::function<bool()> condition) : Termination() {
  state_->condition = std::move(condition);
}

bool Termination::condition_holds(const State& s) {
  if (s.condition && s.condition()) return true;
  for (const auto& p : s.parts)
    if (condition_holds(*p)) return true;
  return false;
}

bool Termination::stop_requested() const noexcept { return stopped(*state_); }

Termination::Clock::time_point Termination::deadline() const {
  Clock::time_point best = Clock::time_point::max();
  earliest(*state_, best);
  return best;
}

bool Termination::deadline_passed() const {
  const Clock::time_point d = deadline();
  return d != Clock::time_point::max() && Clock::now() >= d;
}

Termination operator||(const Termination& a, const Termination& b) {
  auto s = std::make_shared<Termination::State>();
  s->parts = {a.state_, b.state_};
  return Termination(std::move(s));
}

Termination Termination::timed(double seconds) const { return *this || Termination(seconds); }

}  // namespace tightfit
