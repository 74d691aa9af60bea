// The closed-form motion test of validate.cpp ("What the motion test guarantees"), as the unit tests
// and check_motion use it: private to the library.
#pragma once

#include "tightfit/geometry.hpp"
#include "tightfit/validate.hpp"

namespace tightfit::detail {

/// What the motion test and check_motion's pre-pass read of a PoseChecker.
struct MotionAccess {
  static const MotionFeatures& features(const PoseChecker& c) { return *c.motion_; }
  static const ObstacleGrid& grid(const PoseChecker& c) { return c.grid_; }
  /// The collision filter alone (PoseChecker::collides without its exact test): true only for a pose
  /// deeper than the checker's tolerance in an obstacle or outside the boundary (check(q) finds it
  /// colliding too; for an exact checker no certified motion holds such a pose, whatever the
  /// tolerance band of validate.hpp), false for every other pose.
  static bool deep_collision(const PoseChecker& c, const Pose& q) {
    bool undecided = false;
    return c.filter(q, undecided);
  }
};

/// The closed-form motion test alone, on the part [s, t] of the motion a -> b (linear interpolation of
/// x, y, theta): true when it certifies that no pose of it penetrates deeper than the checker's
/// tolerance (2 tolerances for a checker made with tol > 0), given that the pose at s is free by
/// checker.check; false when it cannot decide (then check_motion bisects).  It looks at the feature
/// pairs within reach of the swept robot, refining each pair's interval at most to 2^-24 of [s, t] and
/// giving up after `budget` pair evaluations.  validate.cpp, "What the motion test guarantees".
bool motion_certified(const PoseChecker& checker, const Pose& a, const Pose& b, double s = 0.0, double t = 1.0,
                      long budget = 4096);

}  // namespace tightfit::detail
