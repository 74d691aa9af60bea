// Times intersect_halfspaces (canonical form, section 4.5) and solve_lp (Seidel) on synthetic cells.
//
// Two families, both in a box [-1, 1]^3:
//  * random:  half-spaces at distance 0.3 (1 + 10 u) from the origin: about 20 facets at n = 400;
//  * cell:    like a motion cell -- a third of the planes pass through the base point 0 (b = 0 exactly,
//             normals in a cone, so 0 is a vertex of the cell), the rest as in `random`.
// Each row: the median over 30 instances of the time per call (best of 5 runs of repeated calls: the
// machine is shared, and the best run is the least disturbed).

#include "tightfit/polytope.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using tightfit::HalfSpace;
using tightfit::Vec3;

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uniform(double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; }
  Vec3 unit() {
    for (;;) {
      const Vec3 v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (l > 0.1 && l <= 1.0) return {v[0] / l, v[1] / l, v[2] / l};
    }
  }
};

std::vector<HalfSpace> make_cell(Rng& rng, int n, bool cone) {
  std::vector<HalfSpace> hs;
  const Vec3 w = rng.unit();
  for (int i = 0; i < n; ++i) {
    if (cone && i % 3 == 0) {
      Vec3 u;
      do u = rng.unit();
      while (u[0] * w[0] + u[1] * w[1] + u[2] * w[2] > -0.3);
      hs.push_back({u, 0.0, i});
    } else {
      hs.push_back({rng.unit(), 0.3 * (1.0 + 10.0 * rng.uniform(0, 1)), i});
    }
  }
  return hs;
}

template <class F>
double time_us(F&& f, int reps) {
  double best = INFINITY;
  for (int run = 0; run < 5; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) f();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count() / reps);
  }
  return best;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const Vec3 lo{-1, -1, -1}, hi{1, 1, 1};
  std::printf("%-7s %6s %8s %10s %14s %12s\n", "family", "n", "facets", "vertices", "clip [us]", "lp [us]");
  volatile double sink = 0.0;  // keeps the optimizer from dropping the calls
  for (const bool cone : {false, true}) {
    for (const int n : {100, 400, 1500}) {
      Rng rng(static_cast<std::uint64_t>(n) * 2 + cone);
      std::vector<double> clip_t, lp_t;
      double facets = 0, vertices = 0;
      const int instances = 30, reps = n >= 1500 ? 10 : 40;
      for (int k = 0; k < instances; ++k) {
        const auto hs = make_cell(rng, n, cone);
        const Vec3 c = rng.unit();
        const auto poly = tightfit::intersect_halfspaces(hs, lo, hi);
        facets += static_cast<double>(poly.facets.size()) / instances;
        vertices += static_cast<double>(poly.vertices.size()) / instances;
        clip_t.push_back(time_us([&] { sink = sink + static_cast<double>(tightfit::intersect_halfspaces(hs, lo, hi).facets.size()); }, reps));
        lp_t.push_back(time_us([&] { sink = sink + tightfit::solve_lp(hs, c, lo, hi).value; }, reps));
      }
      std::printf("%-7s %6d %8.1f %10.1f %14.2f %12.2f\n", cone ? "cell" : "random", n, facets, vertices,
                  median(clip_t), median(lp_t));
    }
  }
  return 0;
}
