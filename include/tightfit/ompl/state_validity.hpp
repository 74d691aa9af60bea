// OMPL's state validity check with tightfit's exact pose test for the whole robot polygon.
#pragma once

#include <ompl/base/StateValidityChecker.h>

#include <memory>

#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit_ompl {

using tightfit::PoseChecker;
using tightfit::Scene;

/// isValid(state): the robot polygon placed at the state does not overlap an obstacle's interior nor
/// leave the boundary (tightfit::PoseChecker, the contact policy of docs/limits.md: touching is
/// valid).  clearance(state): the distance to the obstacles and boundary.  For an SE2StateSpace.
/// Thread-safe: OMPL may call it from several threads.
class StateValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// Keeps a copy of the scene (start and goal are not used).  O(scene size).
  StateValidityChecker(const ::ompl::base::SpaceInformationPtr& si, const Scene& scene);
  StateValidityChecker(const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const Scene> scene);
  /// PoseChecker::collides: O(n m) for n robot and m nearby obstacle edges (obstacles farther than the
  /// tolerance are skipped), the exact predicates only for a state within the tolerance of contact.
  bool isValid(const ::ompl::base::State* state) const override;
  /// The clearance (0 in collision).  O(n m) over all obstacles within reach.
  double clearance(const ::ompl::base::State* state) const override;

  const Scene& scene() const { return *scene_; }
  const PoseChecker& checker() const { return *checker_; }

 private:
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<PoseChecker> checker_;
};

}  // namespace tightfit_ompl
