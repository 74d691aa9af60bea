// When the search stops with `limit`; see search_budget.hpp.
#include "detail/search_budget.hpp"

#include "detail/scene_input.hpp"

#include <sstream>

namespace tightfit::detail {

bool SearchBudget::admit_node(long opened) {
  if (opened >= options_.max_nodes) node_limit_hit_ = true;
  return !node_limit_hit_;
}

SearchBudget::Cause SearchBudget::exceeded(std::size_t memory_bytes) const {
  if (termination_.stop_requested()) return Cause::stop_requested;
  if (node_limit_hit_) return Cause::nodes;
  if (termination_.expired()) return Cause::time;
  if (static_cast<double>(memory_bytes) > options_.max_memory_mb * 1024.0 * 1024.0) return Cause::memory;
  return Cause::none;
}

std::string SearchBudget::reason(Cause cause, std::size_t memory_bytes, long nodes) const {
  switch (cause) {
    case Cause::none: return "";
    case Cause::stop_requested: return "stopped on request";
    case Cause::nodes: return "node limit of " + std::to_string(options_.max_nodes) + " cells reached";
    case Cause::time: return "time limit reached";
    case Cause::memory: {
      std::ostringstream m;
      m << "memory limit of " << format_number(options_.max_memory_mb) << " MiB reached (the search holds about "
        << (memory_bytes >> 20) << " MiB in " << nodes << " nodes)";
      return m.str();
    }
  }
  return "";
}

}  // namespace tightfit::detail
