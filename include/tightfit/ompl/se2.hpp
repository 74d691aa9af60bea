// tightfit poses and OMPL's SE2 states (the tightfit::ompl library target, namespace tightfit_ompl, built when OMPL is found).
//
// OMPL's SE2StateSpace keeps theta in [-pi, pi] and moves between two states the short way round
// (SO2StateSpace::interpolate); tightfit's poses keep theta unwrapped and move linearly.  These
// conversions keep the motions equal: a motion s1 -> s2 is the pose motion from_state(s1) ->
// motion_end(s1, s2).
#pragma once

#include <ompl/base/State.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <memory>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"

namespace tightfit_ompl {

using tightfit::Box;
using tightfit::Pose;
using tightfit::Scene;

/// The pose of an SE2 state.  O(1).
Pose from_state(const ::ompl::base::State* state);
/// The end pose of OMPL's motion from s1 to s2: s2's position, and s1's theta plus the short-way
/// difference (|dtheta| <= pi; at exactly pi the direct difference, as OMPL).  O(1).
Pose motion_end(const ::ompl::base::State* s1, const ::ompl::base::State* s2);
/// Writes `pose` into an SE2 state, theta wrapped into [-pi, pi].  O(1).
void to_state(const Pose& pose, ::ompl::base::State* state);
/// An SE2 space bounded by the scene boundary's bounding box (the reference point's range).
/// Precondition: the scene has a boundary.  O(boundary vertices).
std::shared_ptr<::ompl::base::SE2StateSpace> make_space(const Scene& scene);
/// An SE2 space with the given bounds of the reference point.  O(1).
std::shared_ptr<::ompl::base::SE2StateSpace> make_space(const Box& bounds);

}  // namespace tightfit_ompl
