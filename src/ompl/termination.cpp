// PlannerTerminationCondition -> Termination (termination.hpp).
#include "tightfit/ompl/termination.hpp"

namespace tightfit_ompl {

using namespace tightfit;

Termination to_termination(const ::ompl::base::PlannerTerminationCondition& ptc) {
  return Termination(std::function<bool()>([&ptc] { return ptc(); }));
}

}  // namespace tightfit_ompl
