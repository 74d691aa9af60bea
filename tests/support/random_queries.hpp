// Random valid queries in a scene: start and goal poses drawn uniformly over the boundary's box and
// orientations in [-pi, pi], kept when the whole robot is free there.  Deterministic for a seed
// (std::mt19937_64).  Shared by the environment tests and bench/queries.cpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit_test {

/// `count` queries of free poses; O(count * tries * robot x obstacles).  Throws std::runtime_error
/// when a million draws found too few free poses (a scene with almost no free space).
inline std::vector<tightfit::Query> random_queries(const tightfit::Scene& scene, std::size_t count,
                                                   std::uint64_t seed) {
  const tightfit::PoseChecker checker(scene);
  const tightfit::Box b = tightfit::bounding_box(scene.boundary);
  std::mt19937_64 rng(seed);
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };  // [0, 1), portable
  auto free_pose = [&] {
    for (int tries = 0; tries < 1'000'000; ++tries) {
      const tightfit::Pose q{b.lo.x + unit() * (b.hi.x - b.lo.x), b.lo.y + unit() * (b.hi.y - b.lo.y),
                             (2.0 * unit() - 1.0) * M_PI};
      if (!checker.check(q).collision) return q;
    }
    throw std::runtime_error("random_queries: no free pose found in " + scene.name);
  };
  std::vector<tightfit::Query> out;
  while (out.size() < count) {
    const tightfit::Pose start = free_pose();
    out.push_back({start, free_pose()});
  }
  return out;
}

}  // namespace tightfit_test
