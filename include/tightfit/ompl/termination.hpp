// OMPL's PlannerTerminationCondition as a tightfit::Termination.
#pragma once

#include <ompl/base/PlannerTerminationCondition.h>

#include "tightfit/termination.hpp"

namespace tightfit_ompl {

using tightfit::Termination;

/// A Termination that expires when `ptc` evaluates true (polled by tightfit's stages with bounded
/// work between polls, docs/limits.md).  Keeps a reference: `ptc` must outlive every use of the
/// result.  Compose it with other conditions with operator|| (termination.hpp).  O(1).
Termination to_termination(const ::ompl::base::PlannerTerminationCondition& ptc);

}  // namespace tightfit_ompl
