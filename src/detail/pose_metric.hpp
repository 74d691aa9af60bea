// The search's metric on poses (paper section 4.8): Euclidean distance in (x, y, R theta), so that a
// rotation by alpha counts as the distance a point at the robot's radius R travels.
#pragma once

#include <cmath>

#include "tightfit/geometry.hpp"

namespace tightfit::detail {

inline double pose_distance(const Pose& a, const Pose& b, double R) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   R * R * (a.theta - b.theta) * (a.theta - b.theta));
}

}  // namespace tightfit::detail
