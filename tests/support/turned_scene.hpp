// A scene turned rigidly about a point, for the tests and benches that check what a rotation does to
// the cover (axis-aligned walls become slanted ones, and the cover gains slivers) and to the planner.
#pragma once

#include "tightfit/scene.hpp"

namespace tightfit_support {

/// The scene turned by `angle` (radians, counter-clockwise) about `center`: boundary, obstacles, and the
/// start and goal poses (their positions turned, their angles increased by `angle`); the robot, in its
/// own frame, is unchanged.  Not re-parsed: pass the result through parse_scene(scene_to_json(...)) to
/// normalize it like a user's file.
inline tightfit::Scene turned(tightfit::Scene s, double angle, tightfit::Vec2 center = {0, 0}) {
  const auto turn = [&](tightfit::Vec2 v) { return tightfit::rotate(v - center, angle) + center; };
  for (tightfit::Vec2& v : s.boundary) v = turn(v);
  for (tightfit::Polygon& o : s.obstacles)
    for (tightfit::Vec2& v : o) v = turn(v);
  for (tightfit::Pose* p : {&s.start, &s.goal}) {
    const tightfit::Vec2 at = turn({p->x, p->y});
    *p = {at.x, at.y, p->theta + angle};
  }
  return s;
}

}  // namespace tightfit_support
