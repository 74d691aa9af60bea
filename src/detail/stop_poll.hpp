// Polling a stop request from the cover's long loops (CoverOptions::should_stop).
//
// Private to src/cover.cpp and the detail/ headers it includes.  The request may read a clock, which
// costs about as much as one iteration of the inner loops, so it is polled only every kPeriod ticks;
// with the loops' iterations in the microseconds, a stop is noticed within a millisecond or so.
#pragma once

#include <functional>

#include "tightfit/cover.hpp"

namespace tightfit::detail {

class StopPoll {
 public:
  /// `stop` may be null or empty: then tick() never throws.  It must outlive the StopPoll.
  explicit StopPoll(const std::function<bool()>* stop) : stop_(stop != nullptr && *stop ? stop : nullptr) {}
  /// Counts one step of work; every kPeriod-th step asks the request, and throws CoverCancelled if set.
  void tick() {
    if (stop_ != nullptr && ++count_ % kPeriod == 0) now();
  }
  /// Asks the request now (between stages).
  void now() const {
    if (stop_ != nullptr && (*stop_)()) throw CoverCancelled();
  }

 private:
  static constexpr unsigned kPeriod = 128;
  const std::function<bool()>* stop_ = nullptr;
  unsigned count_ = 0;
};

}  // namespace tightfit::detail
