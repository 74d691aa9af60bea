// OMPL's motion check, certified: the whole robot polygon, continuously along the motion (not at
// samples spaced by a resolution, as ompl::base::DiscreteMotionValidator).
#pragma once

#include <ompl/base/MotionValidator.h>

#include <memory>
#include <utility>

#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit_ompl {

using tightfit::PoseChecker;
using tightfit::Scene;

/// For an SE2StateSpace.  A motion s1 -> s2 follows OMPL's interpolation (x and y linearly, theta the
/// short way round) and is certified by tightfit::check_motion, the conservative advancement of
/// validate_path on that one segment: checkMotion is true iff no pose of the motion penetrates an
/// obstacle or the boundary deeper than 1e-9 robot diameters (touching allowed).  Counts valid and
/// invalid motions as every ompl::base::MotionValidator does.  Thread-safe for concurrent calls.
class CertifiedMotionValidator : public ::ompl::base::MotionValidator {
 public:
  /// Keeps a copy of the scene.  O(scene size).
  CertifiedMotionValidator(const ::ompl::base::SpaceInformationPtr& si, const Scene& scene);
  CertifiedMotionValidator(const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const Scene> scene);

  /// Whether the motion is free, s1 included (OMPL's contract assumes s1 valid; it is checked anyway).
  /// Cost: two exact pose checks plus O(motion / clearance) bounded ones.
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  /// The same; when the motion is not free, lastValid.second gets the time fraction t in [0, 1) up
  /// to which it is certified free (a pose within 1e-6 after t collides) and lastValid.first, when
  /// not null, the state at t (OMPL's contract: the last valid state).  About 20 more certified
  /// sub-motions on a collision.
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;

  const Scene& scene() const { return *scene_; }

 private:
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<PoseChecker> checker_;
};

}  // namespace tightfit_ompl
