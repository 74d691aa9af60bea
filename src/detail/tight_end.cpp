// The mean reach of a pose; see tight_end.hpp.
#include "detail/tight_end.hpp"

#include <cmath>

namespace tightfit::detail {

double mean_reach(const PoseChecker& checker, const Pose& q, double cap, const Termination& termination) {
  double sum = 0.0;
  for (int k = 0; k < kReachDirections; ++k) {
    const double a = 2.0 * M_PI * k / kReachDirections;
    const Vec2 u{std::cos(a), std::sin(a)};
    auto free_to = [&](double d) {
      double clearance = 0.0;
      return checker.translation_free(q, Pose{q.x + d * u.x, q.y + d * u.y, q.theta}, q.theta, 0.0, 0.0, clearance);
    };
    if (termination.expired()) break;
    if (free_to(cap)) {
      sum += cap;
      continue;
    }
    // free_to(lo) holds (lo = 0: the pose itself, by the caller's check or not at all), free_to(hi) not.
    double lo = 0.0, hi = cap;
    for (int h = 0; h < kReachHalvings && !termination.expired(); ++h) {
      const double mid = 0.5 * (lo + hi);
      (free_to(mid) ? lo : hi) = mid;
    }
    sum += lo;
  }
  return sum / kReachDirections;
}

}  // namespace tightfit::detail
