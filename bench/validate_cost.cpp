// The cost of certifying a path per segment (tightfit::validate_path, as `tightfit validate` runs it),
// on the Table I scenes' planned paths written and read back in OMPL's path format, and on OMPL.app's
// shipped solution paths.  Prints one markdown table; every figure is measured on this machine.
//
//   validate_cost [--scenes DIR] [--omplapp DIR] [--time-limit S]
//
// --scenes: the corpus folder (default examples/scenes); --omplapp: a folder of OMPL.app problems with
// their NAME.path solutions (e.g. /work/shared/omplapp/2D; none by default, their licence keeps them out
// of the repository); --time-limit: seconds for planning each corpus scene (default 120).  Each path is
// validated at least 5 times and until 0.5 s has been spent; the median is reported.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tightfit/import_omplapp.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
namespace fs = std::filesystem;

namespace {

struct Timing {
  Validation v;
  double median_s = 0.0;
  int runs = 0;
};

Timing time_validation(const Scene& scene, const std::vector<Pose>& path, int digits) {
  Timing t;
  std::vector<double> times;
  double total = 0.0;
  ValidationOptions vo;
  vo.endpoint_digits = digits;
  while (times.size() < 5 || (total < 0.5 && times.size() < 1000)) {
    const auto t0 = std::chrono::steady_clock::now();
    t.v = validate_path(scene, path, vo);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(s);
    total += s;
  }
  std::sort(times.begin(), times.end());
  t.median_s = times[times.size() / 2];
  t.runs = static_cast<int>(times.size());
  return t;
}

void row(const std::string& name, const std::string& source, const Scene& scene, const std::vector<Pose>& path, int digits) {
  const Timing t = time_validation(scene, path, digits);
  const double per_segment = t.v.segments ? t.median_s / static_cast<double>(t.v.segments) : 0.0;
  std::printf("| %s | %s | %zu | %ld | %s | %.3f | %.2f | %.3f |\n", name.c_str(), source.c_str(), t.v.segments,
              t.v.checks, t.v.valid ? "valid" : "INVALID", 1e3 * t.median_s, 1e6 * per_segment, 1e3 * per_segment * 99.0);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenes = TIGHTFIT_SCENES_DIR, omplapp;
  double limit = 120.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--scenes") scenes = argv[i + 1];
    else if (a == "--omplapp") omplapp = argv[i + 1];
    else if (a == "--time-limit") limit = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: validate_cost [--scenes DIR] [--omplapp DIR] [--time-limit S]\n");
      return 2;
    }
  }
  std::printf("## Path certification cost (validate_path, median of >= 5 runs)\n\n");
  std::printf("| path | source | segments | pose checks | verdict | ms per path | us per segment | ms per 100-state path |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"wrench", "feeder", "rail", "fish", "rail_6", "rail_2"}) {
    const std::string file = scenes + "/" + name + ".json";
    if (!fs::exists(file)) continue;
    const Scene scene = load_scene(file);
    PlannerOptions o = options_from_scene(scene);
    o.time_limit_s = limit;
    CellPlanner planner(scene, o);
    const PlanResult r = planner.solve();
    if (r.status != PlanStatus::solved) {
      std::printf("| %s | tightfit plan | – | – | %s | – | – | – |\n", name, to_string(r.status));
      continue;
    }
    // As `tightfit plan --format ompl` writes it and `tightfit validate` reads it back.
    const OmplPath p = parse_ompl_path_text(format_ompl_path(r.path));
    row(name, "tightfit plan, OMPL format", scene, short_way_round(p.states), p.digits);
  }
  if (!omplapp.empty()) {
    std::vector<fs::path> cfgs;
    for (const auto& e : fs::directory_iterator(omplapp))
      if (e.path().extension() == ".cfg") cfgs.push_back(e.path());
    std::sort(cfgs.begin(), cfgs.end());
    for (const fs::path& cfg : cfgs) {
      fs::path solution = cfg;
      solution.replace_extension(".path");
      if (!fs::exists(solution)) continue;
      const Scene scene = import_omplapp(cfg);
      const PathFile f = load_path_file(solution.string());
      row(cfg.stem().string(), "OMPL.app shipped path", scene, f.poses, f.digits);
    }
  }
  return 0;
}
