// Plan results compared across runs, threads and environments: determinism means equal path files
// except for the wall-clock fields.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"

namespace tightfit_test {

/// The path file of `r` without its timing fields, the only part allowed to differ between runs.
inline std::string untimed(const tightfit::PlanResult& r) {
  nlohmann::json j = tightfit::path_to_json(r);
  for (const char* k : {"time_s", "cover_time_s", "validate_time_s", "field_time_s", "shorten_time_s"}) j["stats"].erase(k);
  return j.dump();
}

}  // namespace tightfit_test
