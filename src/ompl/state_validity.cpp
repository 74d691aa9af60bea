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

// Only the collision verdict is wanted: PoseChecker::collides, check's exact verdict by a filter that
// runs the exact predicates only within the tolerance of contact.
bool StateValidityChecker::isValid(const ob::State* state) const { return !checker_->collides(from_state(state)); }

double StateValidityChecker::clearance(const ob::State* state) const {
  const PoseCheck c = checker_->check(from_state(state));
  return c.collision ? 0.0 : c.clearance;
}

}  // namespace tightfit_ompl
