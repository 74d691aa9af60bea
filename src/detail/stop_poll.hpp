// StopPoll: polling a Termination from a long loop with bounded work between two polls.
//
// Private to src/.  Asking the termination may read the clock, which costs about as much as one
// iteration of the cheaper inner loops, so a loop ticks once per step of work and the termination is
// asked only every `period` ticks; the caller picks the period so that `period` steps take well under
// a millisecond (docs/limits.md has the measured gaps).
#pragma once

#include "tightfit/termination.hpp"

namespace tightfit::detail {

class StopPoll {
 public:
  /// Keeps a reference: `termination` must outlive the StopPoll.
  explicit StopPoll(const Termination& termination, unsigned period = 128)
      : termination_(termination), period_(period == 0 ? 1 : period) {}
  /// A temporary would be gone before the first poll (ASan: stack-use-after-scope).
  explicit StopPoll(Termination&&, unsigned = 128) = delete;
  /// Counts one step of work; every period-th step asks the termination and throws Stopped if it
  /// expired.
  void tick() {
    if (++count_ >= period_) {
      count_ = 0;
      now();
    }
  }
  /// Counts `steps` steps of work at once (a loop whose iterations differ in cost).
  void tick(unsigned long steps) {
    count_ += steps;
    if (count_ >= period_) {
      count_ = 0;
      now();
    }
  }
  /// Asks the termination now (between stages); throws Stopped if it expired.
  void now() const {
    if (termination_.expired()) throw Stopped();
  }
  /// As tick(), for a loop that stops by itself instead of throwing: true once expired (sticky).
  bool expired_tick() {
    if (expired_) return true;
    if (++count_ >= period_) {
      count_ = 0;
      expired_ = termination_.expired();
    }
    return expired_;
  }
  /// As expired_tick(), counting `steps` steps of work at once.
  bool expired_tick(unsigned long steps) {
    if (expired_) return true;
    count_ += steps;
    if (count_ >= period_) {
      count_ = 0;
      expired_ = termination_.expired();
    }
    return expired_;
  }

 private:
  const Termination& termination_;
  unsigned long period_;
  unsigned long count_ = 0;
  bool expired_ = false;
};

}  // namespace tightfit::detail
