// The certified motion check as OMPL's MotionValidator (motion_validator.hpp).
#include "tightfit/ompl/motion_validator.hpp"

#include <ompl/base/SpaceInformation.h>

#include "tightfit/ompl/se2.hpp"

namespace tightfit_ompl {

using namespace tightfit;

namespace ob = ::ompl::base;

CertifiedMotionValidator::CertifiedMotionValidator(const ob::SpaceInformationPtr& si, const Scene& scene)
    : CertifiedMotionValidator(si, std::make_shared<const Scene>(scene)) {}

CertifiedMotionValidator::CertifiedMotionValidator(const ob::SpaceInformationPtr& si, std::shared_ptr<const Scene> scene)
    : ob::MotionValidator(si), scene_(std::move(scene)), checker_(std::make_unique<PoseChecker>(*scene_)) {}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = check_motion(*checker_, from_state(s1), motion_end(s1, s2)).free;
  // valid_ and invalid_ are OMPL's counters (mutable members of MotionValidator).
  (ok ? valid_ : invalid_)++;
  return ok;
}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& lastValid) const {
  const MotionCheck m = check_motion(*checker_, from_state(s1), motion_end(s1, s2), true);
  if (m.free) {
    ++valid_;
    return true;
  }
  ++invalid_;
  lastValid.second = m.t_free;
  if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, m.t_free, lastValid.first);
  return false;
}

}  // namespace tightfit_ompl
