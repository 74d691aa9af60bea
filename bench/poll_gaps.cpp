// The longest stretches of a solve without a termination poll, and where they are.
//
//   build/bench/poll_gaps [--vertices N=20000] [--seconds T=3] [--top K=5] [SCENE.json]
//
// Plans SCENE.json (default: a star robot of N vertices, radii 1 and 0.6, beside one obstacle in a
// 20 x 20 box, the case of TimeLimit.AStarRobotOfTwentyThousandVerticesStopsWithinTheLimit) under a
// Termination whose condition function records the time of every poll and expires after T seconds.
// Prints the K longest gaps between consecutive polls, each with the call stacks of the poll before
// and the poll after it (function names by addr2line, so the stretch's code lies between the two), and
// the gap from the expiry to solve()'s return.  A Termination's condition is asked on every poll
// (termination.hpp), so every gap the planner leaves shows up here.
#include <dlfcn.h>
#include <execinfo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

using namespace tightfit;
using Clock = std::chrono::steady_clock;

namespace {

struct Stack {
  void* frames[24];
  int depth = 0;
};

struct Gap {
  double seconds = 0, at = 0;
  Stack before, after;
};

Polygon star(int n) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n, r = i % 2 == 0 ? 1.0 : 0.6;
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

/// The functions of a stack, innermost first, as "f <- g <- h", skipping this file's own frames.
std::string names(const Stack& s) {
  std::string out;
  for (int i = 2; i < s.depth && i < 12; ++i) {
    Dl_info info{};
    if (dladdr(s.frames[i], &info) == 0 || info.dli_fname == nullptr) continue;
    const auto offset = reinterpret_cast<std::uintptr_t>(s.frames[i]) - reinterpret_cast<std::uintptr_t>(info.dli_fbase) - 1;
    char cmd[1024];
    std::snprintf(cmd, sizeof cmd, "addr2line -f -C -e '%s' 0x%lx 2>/dev/null | head -1", info.dli_fname,
                  static_cast<unsigned long>(offset));
    std::string name;
    if (FILE* f = popen(cmd, "r")) {
      char buf[4096];
      if (std::fgets(buf, sizeof buf, f)) name = buf;
      pclose(f);
    }
    while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) name.pop_back();
    if (const auto paren = name.find('('); paren != std::string::npos) name = name.substr(0, paren);
    if (name.empty() || name == "??") continue;
    if (!out.empty()) out += " <- ";
    out += name;
    if (out.size() > 400) break;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int vertices = 20000, top = 5;
  double seconds = 3.0;
  std::string file;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--vertices" && i + 1 < argc) vertices = std::atoi(argv[++i]);
    else if (k == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (k == "--top" && i + 1 < argc) top = std::atoi(argv[++i]);
    else if (!k.starts_with("--")) file = k;
    else {
      std::fprintf(stderr, "usage: poll_gaps [--vertices N=20000] [--seconds T=3] [--top K=5] [SCENE.json]\n");
      return 2;
    }
  }
  Scene scene;
  if (!file.empty()) {
    scene = load_scene(file);
  } else {
    scene.robot = star(vertices);
    scene.obstacles = {{{4, -1}, {5, -1}, {5, 1}, {4, 1}}};
    scene.boundary = {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}};
    scene.boundary_given = true;
    scene.start = {-5, 0, 0};
    scene.goal = {7, 0, 0};
  }
  std::vector<Gap> gaps;
  Clock::time_point last{}, t0{};
  Stack last_stack;
  long polls = 0;
  bool expired = false;
  Clock::time_point expired_at{};
  const Termination t([&] {
    const Clock::time_point now = Clock::now();
    Stack here;
    here.depth = backtrace(here.frames, 24);
    ++polls;
    if (polls > 1) {
      const double g = std::chrono::duration<double>(now - last).count();
      if (static_cast<int>(gaps.size()) < top || g > gaps.back().seconds) {
        gaps.push_back({g, std::chrono::duration<double>(last - t0).count(), last_stack, here});
        std::sort(gaps.begin(), gaps.end(), [](const Gap& a, const Gap& b) { return a.seconds > b.seconds; });
        if (static_cast<int>(gaps.size()) > top) gaps.pop_back();
      }
    }
    last = now;
    last_stack = here;
    if (!expired && std::chrono::duration<double>(now - t0).count() >= seconds) expired = true, expired_at = now;
    return expired;
  });
  t0 = Clock::now();
  last = t0;
  CellPlanner planner(scene);
  const PlanResult r = planner.solve(t);
  const Clock::time_point end = Clock::now();
  std::printf("## Poll gaps: %s, robot %zu vertices, limit %g s\n\n", file.empty() ? "star scene" : file.c_str(),
              scene.robot.size(), seconds);
  std::printf("status %s (%s), %ld polls, %.3f s in solve(), %.4f s from the expiry to the return\n\n",
              to_string(r.status), r.reason.c_str(), polls, std::chrono::duration<double>(end - t0).count(),
              expired ? std::chrono::duration<double>(end - expired_at).count() : 0.0);
  std::printf("| gap s | starts at s | poll before (innermost first) | poll after |\n|---|---|---|---|\n");
  for (const Gap& g : gaps)
    std::printf("| %.4f | %.3f | %s | %s |\n", g.seconds, g.at, names(g.before).c_str(), names(g.after).c_str());
  return 0;
}
