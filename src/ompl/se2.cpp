// tightfit poses <-> OMPL SE2 states (se2.hpp).
#include "tightfit/ompl/se2.hpp"

#include <cmath>
#include <numbers>

namespace tightfit_ompl {

using namespace tightfit;

namespace ob = ::ompl::base;

namespace {
double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }  // [-pi, pi]
}  // namespace

Pose from_state(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

Pose motion_end(const ob::State* s1, const ob::State* s2) {
  const Pose a = from_state(s1);
  Pose b = from_state(s2);
  // SO2StateSpace::interpolate: the direct difference when |d| <= pi, else the other way round.
  double d = b.theta - a.theta;
  if (std::fabs(d) > std::numbers::pi) d = wrap_pi(d);
  b.theta = a.theta + d;
  return b;
}

void to_state(const Pose& pose, ob::State* state) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(pose.x, pose.y);
  s->setYaw(wrap_pi(pose.theta));
}

std::shared_ptr<ob::SE2StateSpace> make_space(const Box& b) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, b.lo.x);
  bounds.setHigh(0, b.hi.x);
  bounds.setLow(1, b.lo.y);
  bounds.setHigh(1, b.hi.y);
  space->setBounds(bounds);
  return space;
}

std::shared_ptr<ob::SE2StateSpace> make_space(const Scene& scene) {
  Box b;
  for (const Vec2& v : scene.boundary) b.add(v);
  return make_space(b);
}

}  // namespace tightfit_ompl
