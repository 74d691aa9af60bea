// SearchBudget: when the search must stop with `limit` -- the termination (a deadline or a stop
// request), the limit on opened nodes and the limit on the memory the search holds
// (PlannerOptions::max_nodes, max_memory_mb).  One place decides, and says why.
#pragma once

#include <cstddef>
#include <string>

#include "tightfit/planner.hpp"

namespace tightfit::detail {

class SearchBudget {
 public:
  enum class Cause { none, stop_requested, nodes, time, memory };

  /// Keeps references: both must outlive the budget.
  SearchBudget(const PlannerOptions& options, const Termination& termination)
      : options_(options), termination_(termination) {}

  /// Whether one more node may be opened when `opened` are; a refusal is remembered, and exceeded()
  /// reports it from then on.  O(1).
  bool admit_node(long opened);
  /// Asked before each expansion, with the memory the search holds by its own count.  The causes are
  /// checked in the order of the enum: a stop request first, then the node limit, the deadline and
  /// the memory limit.  Reads the clock.
  Cause exceeded(std::size_t memory_bytes) const;
  /// One line for the path file's reason.
  std::string reason(Cause cause, std::size_t memory_bytes, long nodes) const;
  bool node_limit_hit() const { return node_limit_hit_; }

 private:
  const PlannerOptions& options_;
  const Termination& termination_;
  bool node_limit_hit_ = false;
};

}  // namespace tightfit::detail
