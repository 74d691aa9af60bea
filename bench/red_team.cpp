// Red-team campaign (issue 9): random contact and degenerate scenes, each with a witness path where
// one exists, planned by CellPlanner; prints what went wrong in a table.
//
//   build/bench/red_team [--count N=1000] [--seed S=1] [--time-limit T=2] [--out DIR] [--oracle-every K=0]
//                        [--first F=0]
//
// --first F skips scenes 0 .. F-1 (each scene depends only on the seed and its index, so
// `--first 9604 --count 9605` replays scene 9604 alone).
//
// Families (scene i is family i % 6):
//   touch_start / touch_goal  a square, L-shaped or random convex robot whose start (goal) touches an
//                             obstacle face, the boundary, or a face by one vertex (turned), to the last
//                             bit: the smallest double x at which no placed vertex is inside;
//   passage                   a wall with a gap as wide as the robot plus c D, c from 0 to 10^-2;
//   collinear                 a wall of end-to-end obstacles along one line (exactly, or each vertex a
//                             few ulps or 10^-12 off it), the robot sliding along it in contact;
//   sliver                    walls 10^-12 thick (one scene in six; the others an ulp, 10^-13, 10^-11,
//                             10^-10, 10^-9) with a robot-and-a-half gap, and a 10^-12 free slit in a
//                             second wall that must not be used;
//   huge                      the passage family at coordinates up to 10^6 with c = 10^-4 .. 10^-2.
// A witness is certified by validate_path before the plan; a scene whose witness fails is counted and
// left out of the false-no_path count.  Reported per family and clearance band: solved, invalid paths
// (a solved path that validate_path refuses, or a certification InternalError), false no_path (no_path
// with a certified witness), limit, limit overruns (solve() longer than 1.1 x limit + 0.05 s), and
// with --oracle-every K every K-th solved path re-checked by tests/oracle/validate_batch.py.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
using nlohmann::json;

namespace {

struct Args {
  long count = 1000;
  unsigned long long seed = 1;
  double time_limit = 2.0;
  long oracle_every = 0;
  long first = 0;
  std::string out = "/tmp/tightfit-red-team";
};

[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr,
               "%s\nusage: red_team [--count N=1000] [--seed S=1] [--time-limit T=2] [--out DIR=/tmp/tightfit-red-team] "
               "[--oracle-every K=0] [--first F=0]\n",
               msg);
  std::exit(2);
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + k).c_str());
      return argv[++i];
    };
    try {
      if (k == "--count") a.count = std::stol(value());
      else if (k == "--seed") a.seed = std::stoull(value());
      else if (k == "--time-limit") a.time_limit = std::stod(value());
      else if (k == "--oracle-every") a.oracle_every = std::stol(value());
      else if (k == "--out") a.out = value();
      else if (k == "--first") a.first = std::stol(value());
      else usage(("unknown argument " + k).c_str());
    } catch (const std::logic_error&) {
      usage(("bad value for " + k).c_str());
    }
  }
  if (a.count < 1 || !(a.time_limit > 0)) usage("--count and --time-limit must be positive");
  if (a.first < 0 || a.first >= a.count) usage("--first must be in [0, count)");
  return a;
}

/// Uniform in [0, 1) from the generator's bits (the standard fixes mt19937_64's output, not the
/// distributions'), so that a seed gives the same scenes everywhere.
struct Rng {
  std::mt19937_64 g;
  explicit Rng(unsigned long long s) : g(s) {}
  double uniform() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
  double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int pick(int n) { return static_cast<int>(uniform() * n); }
};

json ring(const Polygon& p) {
  json j = json::array();
  for (const Vec2& v : p) j.push_back({v.x, v.y});
  return j;
}
json pose(const Pose& q) { return {q.x, q.y, q.theta}; }
Polygon box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Polygon robot_shape(Rng& r, int kind) {
  if (kind == 0) return box(-0.5, -0.5, 0.5, 0.5);
  if (kind == 1) return {{-0.5, -0.5}, {1.0, -0.5}, {1.0, 0.0}, {0.0, 0.0}, {0.0, 1.0}, {-0.5, 1.0}};
  // a random convex polygon: 3-7 points on a circle of radius 0.6, at sorted random angles
  const int n = 3 + r.pick(5);
  std::vector<double> a;
  for (int i = 0; i < n; ++i) a.push_back(2.0 * M_PI * (i + 0.2 + 0.6 * r.uniform()) / n);
  Polygon p;
  for (const double t : a) p.push_back({0.6 * std::cos(t), 0.6 * std::sin(t)});
  return p;
}

/// The smallest x at which every placed vertex of the robot turned by theta has x >= wall (dir +1), or
/// the largest at which every one has x <= wall (dir -1): touching to the last bit.
double touch_x(const Polygon& robot, double theta, double y, double wall, int dir) {
  const auto extreme = [&](double px) {
    double m = dir > 0 ? INFINITY : -INFINITY;
    for (const Vec2& v : robot) {
      const double x = place(Pose{px, y, theta}, v).x;
      m = dir > 0 ? std::fmin(m, x) : std::fmax(m, x);
    }
    return m;
  };
  double x = wall - (extreme(0.0) - 0.0);
  const auto ok = [&](double px) { return dir > 0 ? extreme(px) >= wall : extreme(px) <= wall; };
  const double away = dir > 0 ? INFINITY : -INFINITY;
  while (!ok(x)) x = std::nextafter(x, away);
  while (ok(std::nextafter(x, -away))) x = std::nextafter(x, -away);
  return x;
}

struct Case {
  std::string family;
  double clearance = -1.0;  ///< the passage's relative clearance c, or -1 when not a passage
  json scene;
  std::vector<Pose> witness;  ///< empty: none known
};

Case touch_case(Rng& r, bool at_goal) {
  Case c;
  c.family = at_goal ? "touch_goal" : "touch_start";
  const Polygon robot = robot_shape(r, r.pick(3));
  const double by0 = r.range(3.0, 4.0), by1 = r.range(6.0, 7.0);
  const Polygon block = box(4.0, by0, 6.0, by1);
  const int kind = r.pick(4);  // 0 the block's face, 1 the boundary's left side, 2 its right side, 3 turned on the face
  double theta = (kind == 3 || r.pick(2) == 1) ? r.range(-1.5, 1.5) : 0.0;
  Pose contact, away;
  if (kind == 0 || kind == 3) {
    const double y = r.range(by0 + 0.8, by1 - 0.8);
    contact = {touch_x(robot, theta, y, 6.0, +1), y, theta};
    away = {contact.x + 1.5, y, theta};
  } else if (kind == 1) {
    const double y = r.range(1.5, 8.5);
    contact = {touch_x(robot, theta, y, 0.0, +1), y, theta};
    away = {contact.x + 1.5, y, theta};
  } else {  // the right side of the boundary
    const double y = r.range(1.5, 8.5);
    contact = {touch_x(robot, theta, y, 10.0, -1), y, theta};
    away = {contact.x - 1.5, y, theta};
  }
  const Pose far{r.pick(2) ? 8.5 : 1.5, r.pick(2) ? 8.8 : 1.2, r.range(-1.0, 1.0)};
  // Witness: leave the contact along the normal, go round the block above or below it, then to far.
  const double lane = far.y > 5 ? 8.8 : 1.2;
  std::vector<Pose> w{contact, away, {away.x, lane, theta}, {far.x, lane, theta}, far};
  if (!at_goal) {
    c.scene["start"] = pose(contact);
    c.scene["goal"] = pose(far);
  } else {
    c.scene["start"] = pose(far);
    c.scene["goal"] = pose(contact);
    std::reverse(w.begin(), w.end());
  }
  c.witness = w;
  c.scene["robot"] = ring(robot);
  c.scene["obstacles"] = json::array({ring(block)});
  c.scene["boundary"] = ring(box(0, 0, 10, 10));
  return c;
}

constexpr double kPassageMix[] = {0.0, 1e-9, 1e-7, 1e-6, 1e-5, 3e-5, 1e-4, 1e-3, 1e-2};

/// A 10 x 6 box split at x in [4, 5] by a wall with a gap of the robot's width plus c D at height g,
/// all shifted by (ox, oy).  A unit square or a w x 1 rectangle robot, start left and goal right.
Case passage_case(Rng& r, double c_rel, double ox, double oy, const char* family) {
  Case c;
  c.family = family;
  c.clearance = c_rel;
  const double w = r.pick(2) ? 1.0 : r.range(0.4, 1.0);  // across the gap
  const Polygon robot = box(-0.5, -w / 2, 0.5, w / 2);
  const double d = std::hypot(1.0, w);
  const double gap = w + c_rel * d;
  const double g0 = r.range(1.0, 4.0);
  const Polygon lower = box(ox + 4, oy + 0, ox + 5, oy + g0);
  const Polygon upper = box(ox + 4, oy + g0 + gap, ox + 5, oy + 6);
  const double yc = oy + g0 + gap / 2;
  const Pose s{ox + r.range(1.0, 2.5), oy + r.range(1.0, 5.0), r.range(-0.5, 0.5)};
  const Pose g{ox + r.range(7.5, 9.0), oy + r.range(1.0, 5.0), r.range(-0.5, 0.5)};
  c.scene["robot"] = ring(robot);
  c.scene["obstacles"] = json::array({ring(lower), ring(upper)});
  c.scene["boundary"] = ring(box(ox, oy, ox + 10, oy + 6));
  c.scene["start"] = pose(s);
  c.scene["goal"] = pose(g);
  c.witness = {s, {ox + 2.8, yc, 0.0}, {ox + 6.2, yc, 0.0}, g};
  if (s.y < oy + 1.0 || s.y > oy + 5.0) c.witness.clear();
  return c;
}

/// A wall along y = 3 made of 2-5 obstacles end to end; the robot slides along its top in contact.
Case collinear_case(Rng& r) {
  Case c;
  c.family = "collinear";
  const int pieces = 2 + r.pick(4);
  const int mode = r.pick(3);  // 0 exact, 1 vertices a few ulps off the line, 2 10^-12 off the line
  json obstacles = json::array();
  double x = 0.0;
  for (int i = 0; i < pieces; ++i) {
    const double x1 = i + 1 == pieces ? 10.0 : x + r.range(1.0, 3.0);
    double top0 = 3.0, top1 = 3.0;
    if (mode == 1) top0 = std::nextafter(3.0, r.pick(2) ? 0.0 : 4.0), top1 = std::nextafter(3.0, r.pick(2) ? 0.0 : 4.0);
    if (mode == 2) top0 = 3.0 + (r.pick(2) ? 1e-12 : -1e-12), top1 = 3.0 + (r.pick(2) ? 1e-12 : -1e-12);
    obstacles.push_back(ring({{x, 0.0}, {x1, 0.0}, {x1, top1}, {x, top0}}));
    x = x1;
  }
  // the robot's bottom at the highest point of the wall's top: contact or a 10^-12 gap, never overlap
  double top = 3.0;
  for (const auto& o : obstacles)
    for (const auto& v : o) top = std::fmax(top, v[1].get<double>());
  const Polygon robot = box(-0.5, -0.5, 0.5, 0.5);
  const double y = top + 0.5;
  const Pose s{r.range(0.6, 3.0), y, 0.0}, g{r.range(7.0, 9.4), y, 0.0};
  c.scene["robot"] = ring(robot);
  c.scene["obstacles"] = obstacles;
  c.scene["boundary"] = ring(box(0, 0, 10, 6));
  c.scene["start"] = pose(s);
  c.scene["goal"] = pose(g);
  c.witness = {s, g};  // a pure translation in contact: the sweep certifies it exactly
  return c;
}

/// Wall thicknesses of the sliver family, by scene: 10^-12 (below the cover's tolerance of 10^-12 D),
/// one ulp at x = 7 (two at x = 3), and 10^-13 .. 10^-9 (up to the cells' locate tolerance of 10^-9 of the robot's
/// diameter, within which a vertex touching a wall is near the regions on its far side too).
const double kSliverThickness[] = {1e-12, 8.881784197001252e-16, 1e-13, 1e-11, 1e-10, 1e-9};

/// Two sliver walls t thick at x = 3 and x = 7; the first has a 1.5-wide gap, the second a
/// 10^-12 slit (unusable) and a 1.5-wide gap elsewhere.
Case sliver_case(Rng& r, double t) {
  Case c;
  c.family = "sliver";
  const double g1 = r.range(0.5, 7.0), g2 = r.range(0.5, 3.0), slit = r.range(5.0, 7.5);
  json obstacles = json::array();
  obstacles.push_back(ring(box(3, 0, 3 + t, g1)));
  obstacles.push_back(ring(box(3, g1 + 1.5, 3 + t, 10)));
  obstacles.push_back(ring(box(7, 0, 7 + t, g2)));
  obstacles.push_back(ring(box(7, g2 + 1.5, 7 + t, slit)));
  obstacles.push_back(ring(box(7, slit + t, 7 + t, 10)));
  const Polygon robot = box(-0.5, -0.5, 0.5, 0.5);
  const Pose s{1.5, r.range(1.0, 9.0), 0.0}, g{8.5, r.range(1.0, 9.0), 0.0};
  c.scene["robot"] = ring(robot);
  c.scene["obstacles"] = obstacles;
  c.scene["boundary"] = ring(box(0, 0, 10, 10));
  c.scene["start"] = pose(s);
  c.scene["goal"] = pose(g);
  const double y1 = g1 + 0.75, y2 = g2 + 0.75;
  c.witness = {s, {1.5, y1, 0}, {5.0, y1, 0}, {5.0, y2, 0}, {8.5, y2, 0}, g};
  return c;
}

Case make_case(Rng& r, long i) {
  switch (i % 6) {
    case 0: return touch_case(r, false);
    case 1: return touch_case(r, true);
    case 2: {
      const double cl = kPassageMix[(i / 6) % std::size(kPassageMix)];
      return passage_case(r, cl, 0.0, 0.0, "passage");
    }
    case 3: return collinear_case(r);
    case 4: return sliver_case(r, kSliverThickness[(i / 6) % std::size(kSliverThickness)]);
    default: {
      const double cl = (i / 6) % 3 == 0 ? 1e-4 : (i / 6) % 3 == 1 ? 1e-3 : 1e-2;
      const double ox = (r.pick(2) ? 1 : -1) * r.range(1e5, 1e6 - 20), oy = (r.pick(2) ? 1 : -1) * r.range(1e5, 1e6 - 20);
      return passage_case(r, cl, ox, oy, "huge");
    }
  }
}

struct Row {
  long scenes = 0, witness = 0, no_witness = 0, solved = 0, invalid = 0, false_no_path = 0, no_path = 0, limit = 0,
       overrun = 0, bad_input = 0, invalid_end = 0, oracle_checked = 0, oracle_rejects = 0;
  double time = 0.0, max_time = 0.0;
};

std::string band(const Case& c) {
  if (c.clearance < 0) return c.family;
  char b[64];
  std::snprintf(b, sizeof b, "%s c=%g", c.family.c_str(), c.clearance);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  std::filesystem::create_directories(args.out);
  std::map<std::string, Row> rows;
  std::vector<std::string> failures;
  std::string oracle_batch;
  std::vector<std::string> oracle_keys;
  const auto t_all = std::chrono::steady_clock::now();
  for (long i = args.first; i < args.count; ++i) {
    Rng r(args.seed * 1'000'003ULL + static_cast<unsigned long long>(i));
    Case c = make_case(r, i);
    c.scene["name"] = "red_team_" + std::to_string(args.seed) + "_" + std::to_string(i);
    Row& row = rows[band(c)];
    ++row.scenes;
    Scene scene;
    try {
      scene = parse_scene(c.scene);
    } catch (const SceneError& e) {
      ++row.bad_input;
      failures.push_back(c.scene["name"].get<std::string>() + ": bad input: " + e.what());
      continue;
    }
    bool witnessed = false;
    if (!c.witness.empty()) {
      witnessed = validate_path(scene, c.witness).valid;
    }
    witnessed ? ++row.witness : ++row.no_witness;
    const std::string file = args.out + "/" + c.scene["name"].get<std::string>() + ".json";
    std::string outcome;
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult res;
    bool internal = false;
    std::string internal_what;
    try {
      CellPlanner planner(scene);
      res = planner.solve(Termination(args.time_limit));
    } catch (const InternalError& e) {
      internal = true;
      internal_what = e.summary();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.time += dt;
    row.max_time = std::fmax(row.max_time, dt);
    if (dt > 1.1 * args.time_limit + 0.05) ++row.overrun, outcome = "overrun";
    if (internal) {
      ++row.invalid;
      outcome = "invalid (internal error: " + internal_what + ")";
    } else if (res.status == PlanStatus::solved) {
      ++row.solved;
      const Validation v = validate_path(scene, res.path);
      if (!v.valid) ++row.invalid, outcome = "invalid: " + v.reason;
      if (args.oracle_every > 0 && row.solved % args.oracle_every == 1) {
        const std::string pf = file + ".path.json";
        std::ofstream(file) << c.scene.dump();
        write_file_atomically(pf, path_to_json(res).dump());
        oracle_batch += " " + file + " " + pf;
        oracle_keys.push_back(band(c));
        ++row.oracle_checked;
      }
    } else if (res.status == PlanStatus::no_path) {
      ++row.no_path;
      if (witnessed) ++row.false_no_path, outcome = "false no_path: " + res.reason;
    } else if (res.status == PlanStatus::limit) {
      ++row.limit;
      if (witnessed) outcome = outcome.empty() ? "limit with a witness: " + res.reason : outcome;
    } else {
      ++row.invalid_end;
      if (witnessed) outcome = std::string(to_string(res.status)) + " with a witness: " + res.reason;
    }
    if (!outcome.empty()) {
      json keep = c.scene;
      json wj = json::array();
      for (const Pose& q : c.witness) wj.push_back(pose(q));
      keep["red_team"] = {{"outcome", outcome}, {"witness", wj}, {"witness_certified", witnessed}};
      std::ofstream(file) << keep.dump(1) << '\n';
      failures.push_back(file + ": " + outcome);
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  if (!oracle_batch.empty()) {
    const std::string out = args.out + "/oracle.txt";
    const std::string cmd = std::string("/usr/bin/python3 ") + TIGHTFIT_SOURCE_DIR + "/tests/oracle/validate_batch.py" +
                            oracle_batch + " > " + out + " 2>&1";
    (void)std::system(cmd.c_str());
    std::ifstream in(out);
    std::string line;
    std::size_t k = 0;
    while (std::getline(in, line) && k < oracle_keys.size()) {
      if (line.empty() || line[0] != '0') ++rows[oracle_keys[k]].oracle_rejects;
      ++k;
    }
  }
  std::printf("## Red team: %ld scenes, seed %llu, time limit %g s per scene, %.0f s in all\n\n", args.count - args.first, args.seed,
              args.time_limit, total);
  std::printf("| family | scenes | witness certified | solved | invalid paths | false no_path | no_path | limit | "
              "limit overruns | other | oracle checked | oracle rejects | mean s | max s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  Row sum;
  for (const auto& [k, v] : rows) {
    std::printf("| %s | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %.3f | %.2f |\n", k.c_str(),
                v.scenes, v.witness, v.solved, v.invalid, v.false_no_path, v.no_path, v.limit, v.overrun,
                v.invalid_end + v.bad_input, v.oracle_checked, v.oracle_rejects, v.time / std::max(1L, v.scenes),
                v.max_time);
    sum.scenes += v.scenes, sum.witness += v.witness, sum.solved += v.solved, sum.invalid += v.invalid;
    sum.false_no_path += v.false_no_path, sum.no_path += v.no_path, sum.limit += v.limit, sum.overrun += v.overrun;
    sum.invalid_end += v.invalid_end + v.bad_input, sum.oracle_checked += v.oracle_checked;
    sum.oracle_rejects += v.oracle_rejects, sum.time += v.time, sum.max_time = std::fmax(sum.max_time, v.max_time);
  }
  std::printf("| **all** | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %.3f | %.2f |\n", sum.scenes,
              sum.witness, sum.solved, sum.invalid, sum.false_no_path, sum.no_path, sum.limit, sum.overrun,
              sum.invalid_end, sum.oracle_checked, sum.oracle_rejects, sum.time / std::max(1L, sum.scenes),
              sum.max_time);
  if (!failures.empty()) {
    std::printf("\n%zu scenes kept in %s (replay: build/tightfit plan FILE -o out.json):\n\n", failures.size(),
                args.out.c_str());
    for (std::size_t k = 0; k < failures.size() && k < 200; ++k) std::printf("    %s\n", failures[k].c_str());
  }
  return 0;
}
