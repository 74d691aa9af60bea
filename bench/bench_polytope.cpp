// The 3-variable hot path on synthetic cells, on Google Benchmark: intersect_halfspaces (the canonical
// form, section 4.5), solve_lp (the hand-written Seidel solver, section 4.6), and GLPK's simplex on the
// same LPs -- the library the hand-written solver replaces, and against which
// tests/property/lp_oracle_test.cpp checks it.
//
// Two families of n half-spaces, both in the box [-1, 1]^3:
//  * cone = 0 (random): half-spaces at distance 0.3 (1 + 10 u) from the origin, about 20 facets at
//    n = 400;
//  * cone = 1 (like a motion cell): a third of the planes pass through the base point 0 (b = 0 exactly,
//    normals in a cone, so 0 is a vertex of the cell), the rest as in random.
// Each benchmark cycles through 30 fixed instances per (family, n); the counters give their mean facet
// and vertex counts.  Run: build/bench/bench_polytope [--benchmark_filter=REGEX] [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "glpk_lp.hpp"
#include "tightfit/polytope.hpp"

namespace {

using tightfit::HalfSpace;
using tightfit::Vec3;

constexpr Vec3 kLo{-1, -1, -1}, kHi{1, 1, 1};
constexpr int kInstances = 30;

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

struct Instance {
  std::vector<HalfSpace> hs;
  Vec3 objective;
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

/// The 30 instances of (family, n), made once: the same seeds as the table this bench printed before.
const std::vector<Instance>& instances(bool cone, int n) {
  static std::map<std::pair<bool, int>, std::vector<Instance>> cache;
  auto& v = cache[{cone, n}];
  if (v.empty()) {
    Rng rng(static_cast<std::uint64_t>(n) * 2 + (cone ? 1 : 0));
    for (int k = 0; k < kInstances; ++k) {
      Instance inst;
      inst.hs = make_cell(rng, n, cone);
      inst.objective = rng.unit();
      v.push_back(std::move(inst));
    }
  }
  return v;
}

/// Mean facet and vertex counts of the family's cells, as counters.
void count_cells(benchmark::State& state, const std::vector<Instance>& v) {
  double facets = 0, vertices = 0;
  for (const Instance& inst : v) {
    const auto poly = tightfit::intersect_halfspaces(inst.hs, kLo, kHi);
    facets += static_cast<double>(poly.facets.size());
    vertices += static_cast<double>(poly.vertices.size());
  }
  state.counters["facets"] = facets / static_cast<double>(v.size());
  state.counters["vertices"] = vertices / static_cast<double>(v.size());
}

void BM_CanonicalForm(benchmark::State& state) {
  const auto& v = instances(state.range(0) != 0, static_cast<int>(state.range(1)));
  std::size_t k = 0;
  for (auto _ : state) {
    auto poly = tightfit::intersect_halfspaces(v[k++ % v.size()].hs, kLo, kHi);
    benchmark::DoNotOptimize(poly);
  }
  count_cells(state, v);
}

/// Times `solve` (one LP) cycling through the family's instances.
template <class Solve>
void time_lp(benchmark::State& state, Solve solve) {
  const auto& v = instances(state.range(0) != 0, static_cast<int>(state.range(1)));
  std::size_t k = 0;
  for (auto _ : state) {
    auto r = solve(v[k++ % v.size()]);
    benchmark::DoNotOptimize(r);
  }
}

void BM_SolveLp(benchmark::State& state) {
  time_lp(state, [](const Instance& i) { return tightfit::solve_lp(i.hs, i.objective, kLo, kHi); });
}

void BM_GlpkSimplex(benchmark::State& state) {
  time_lp(state, [](const Instance& i) { return tightfit_support::glpk_max(i.hs, i.objective, kLo, kHi); });
}

void families(benchmark::internal::Benchmark* b) {
  b->ArgNames({"cone", "n"})->ArgsProduct({{0, 1}, {100, 400, 1500}})->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_CanonicalForm)->Apply(families);
BENCHMARK(BM_SolveLp)->Apply(families);
BENCHMARK(BM_GlpkSimplex)->Apply(families);

}  // namespace

BENCHMARK_MAIN();
