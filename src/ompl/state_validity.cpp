// The exact pose test as OMPL's StateValidityChecker (state_validity.hpp).
#include "tightfit/ompl/state_validity.hpp"

#include "tightfit/ompl/se2.hpp"

namespace tightfit_ompl {

using namespace tightfit;

namespace ob = ::ompl::base;

StateValidityChecker::StateValidityChecker(const ob::SpaceInformationPtr& si, const Scene& scene)
    : StateValidityChecker(si, std::make_shared<const Scene>(scene)) {}

StateValidityChecker::StateValidityChecker(const ob::SpaceInformationPtr& si, std::shared_ptr<const Scene> scene)
    : ob::StateValidityChecker(si), scene_(std::move(scene)), checker_(std::make_unique<PoseChecker>(*scene_)) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

// cap = 0: only the collision verdict is wanted (obstacles beyond the tolerance are not looked at).
bool StateValidityChecker::isValid(const ob::State* state) const {
  return !checker_->check(from_state(state), 0.0).collision;
}

double StateValidityChecker::clearance(const ob::State* state) const {
  const PoseCheck c = checker_->check(from_state(state));
  return c.collision ? 0.0 : c.clearance;
}

}  // namespace tightfit_ompl
