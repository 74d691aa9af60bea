// Certified validity of a path for the whole robot polygon (not its samples), continuously along
// every segment.
//
// At a pose, d = the distance from the placed robot polygon to the obstacles and the boundary ring.
// Over a sub-interval [a, b] of a segment no robot point moves more than L * (b - a), with
// L = |dp| + R * |dtheta| and R = the largest distance of a robot vertex from the robot-frame origin.
// So an interval whose end poses are collision-free with d(a) + d(b) + 2 tol >= L (b - a) cannot
// penetrate deeper than tol anywhere inside.  Where that bound fails (the robot in contact: d = 0),
// the closed-form motion test decides the interval from the feature pairs near the swept robot
// (validate.cpp, "What the motion test guarantees": no vertex reaches depth tol behind an edge, and
// no corner of the tol-eroded polygons reaches the other's boundary); what it leaves undecided is
// bisected.  A pose in collision (interiors overlap deeper than tol) makes the path invalid.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>
#include <span>
#include <string>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

namespace detail {
/// Obstacle bounding boxes filed in a uniform grid (cell lists in CSR form), so that a pose check looks
/// at the obstacles near the robot and not at all of them (which made validation O(m) per pose).
struct ObstacleGrid {
  Box box;  ///< union of the filed boxes
  int nx = 1, ny = 1;
  std::vector<int> start, items;
  void build(const std::vector<Box>& boxes);
  /// Indices of the boxes that may lie within `radius` (max-axis gap) of b, ascending, without repeats;
  /// every box within it is among them.  false (and out untouched) when that is every box anyway.
  bool query(const Box& b, double radius, std::vector<int>& out) const;
  std::array<int, 4> cells_of(const Box& b, double grow) const;  ///< x0, x1, y0, y1
};
/// The robot's and every forbidden polygon's features for the closed-form motion test (validate.cpp).
struct MotionFeatures;
/// What the motion test reads of a PoseChecker (src/detail/motion_test.hpp).
struct MotionAccess;
}  // namespace detail

/// What the robot at one pose touches or enters.
struct PoseCheck {
  bool collision = false;   ///< interiors overlap deeper than the tolerance
  double clearance = 0.0;   ///< distance to the obstacles and boundary (0 when in collision)
  /// One line naming the robot edge/vertex and the obstacle (index) or "boundary" at fault, e.g.
  /// "robot edge 2 crosses obstacle 5 edge 1"; empty when free.
  std::string what;
  int obstacle = -1;        ///< index of the obstacle hit, -1 for none or the boundary
};

/// Checks the robot placed at q.  The contact policy (docs/limits.md, "Contact"): touching is allowed,
/// any overlap of interiors is a collision.  tol = 0 (the default) applies it exactly: a pose within
/// 1e-9 * robot diameter of an obstacle or the boundary is decided by exact predicates
/// (interiors_overlap, leaves_closed_polygon) on the placed robot's coordinates.  tol > 0 tolerates
/// penetration up to tol instead (a looser check, for paths made by other tools).
/// O(n m) for n robot edges and m obstacle edges.
PoseCheck check_pose(const Scene& scene, const Pose& q, double tol = 0.0);

/// check_pose with the per-scene work (bounding boxes, the robot's deepest point) done once: use it
/// when many poses of one scene are checked.  Holds a reference to `scene`, which must outlive it.
class PoseChecker {
 public:
  /// tol as for check_pose: 0 is the exact policy at poses, with 1e-9 * robot diameter as the
  /// tolerance of the motion between checked poses (translation_free, validate_path).
  explicit PoseChecker(const Scene& scene, double tol = 0.0);
  /// As check_pose.  The clearance is exact when below `cap`; otherwise some value >= cap is reported
  /// (obstacles farther than cap are not looked at -- the certification needs no more).
  PoseCheck check(const Pose& q, double cap = INFINITY) const;
  /// check(q, 0).collision -- the same verdict, exact as check's -- without the clearance or the
  /// message: the question a sampling planner asks of every state (tightfit_ompl::StateValidityChecker).
  /// A floating-point filter decides a robot farther than the tolerance from every obstacle edge and
  /// the boundary (by one containment test per nearby polygon) and stops at the first edge crossing
  /// deeper than the tolerance; only a pose within the tolerance of something runs check(q, 0).
  bool collides(const Pose& q) const;
  /// The robot at orientation `theta`, translated from (a.x, a.y) to (b.x, b.y): true when no pose of
  /// that translation penetrates deeper than `tol`; `clearance` gets a lower bound of the distance of
  /// the swept region to the obstacles and boundary (0 in contact).  About 6 pose checks of work.
  bool translation_free(const Pose& a, const Pose& b, double theta, double tol, double cap,
                        double& clearance) const;
  double tolerance() const { return tol_; }
  double robot_radius() const { return scene_.robot_radius(); }  ///< Scene::robot_radius of its scene
  const Scene& scene() const { return scene_; }
  bool exact() const { return exact_; }

 private:
  friend struct detail::MotionAccess;
  /// The exact test of a placed robot already found within tol_ of something; sets r to the collision.
  void exact_contact(const Polygon& a, PoseCheck& r) const;
  /// collides' floating-point filter alone: true when it finds the robot at q deeper than the tolerance
  /// in an obstacle or outside the boundary (a deep edge crossing, or a containment with every edge pair
  /// farther apart than the tolerance); `undecided` when it found an edge pair within the tolerance
  /// (then only check(q, 0) decides q).
  bool filter(const Pose& q, bool& undecided) const;
  const Scene& scene_;
  double tol_ = 0.0;
  bool exact_ = true;
  std::vector<Box> obstacle_boxes_;
  detail::ObstacleGrid grid_;
  Box boundary_box_;
  Vec2 robot_pole_;  ///< a point deep inside the robot (robot frame), a witness for containment
  std::shared_ptr<const detail::MotionFeatures> motion_;  ///< built once per checker (O(total vertices))
};

struct ValidationOptions {
  double tolerance = 0.0;             ///< allowed penetration; 0: none at checked poses (PoseChecker)
  long max_checks_per_segment = 1'000'000;  ///< beyond this a segment is "unresolved" (invalid)
  /// Polled every 8 steps (a step: a pose check or an interval's motion test, microseconds each): once
  /// it has expired the check stops, and
  /// the result is invalid with `stopped` set (the planner passes its own, so that certifying honours
  /// the time limit).  The default never expires.
  Termination termination = Termination();
  /// How the path's first and last poses are compared with the scene's start and goal.  0: equal
  /// within 1e-9 relative (a path tightfit wrote).  p > 0: a path written with p significant digits
  /// (an OMPL path file): each coordinate within half a unit of its p-th significant digit, theta
  /// modulo 2 pi.
  int endpoint_digits = 0;
};

struct Validation {
  bool valid = false;
  std::size_t segments = 0;
  std::size_t collisions = 0;        ///< colliding segments
  std::size_t unresolved = 0;        ///< segments that hit max_checks_per_segment
  long checks = 0;                   ///< pose evaluations
  double min_clearance = INFINITY;   ///< smallest distance seen at evaluated poses
  bool start_ok = false;             ///< first pose equals the scene start (ValidationOptions::endpoint_digits)
  bool goal_ok = false;              ///< last pose equals the scene goal (ValidationOptions::endpoint_digits)
  /// Path's first (last) pose minus the scene's start (goal); theta wrapped into [-pi, pi] when the
  /// endpoints are compared modulo 2 pi.
  Pose start_offset{0.0, 0.0, 0.0}, goal_offset{0.0, 0.0, 0.0};
  bool stopped = false;              ///< ValidationOptions::termination ended the check early (invalid)
  struct Hit {
    std::size_t segment = 0;
    double t = 0.0;
    Pose pose;
    std::string what;
    /// The colliding stretch of the segment around `t`: poses in (t_enter, t_exit) collide, the
    /// segment up to t_enter is free (certified), and t_exit is the first free pose after t (to 1e-6
    /// of the segment; 1 when it collides to its end).
    double t_enter = 0.0, t_exit = 0.0;
    /// The deepest penetration seen over the stretch (65 evenly spaced poses and `t`): the largest
    /// distance of a robot vertex inside an obstacle (or outside the boundary) to its boundary, or of
    /// an obstacle vertex inside the robot to the robot's boundary.  A lower bound of the depth.
    double penetration = 0.0;
    double penetration_t = 0.0;  ///< where on the segment that depth was seen
  };
  std::optional<Hit> first_collision;
  std::string reason;                ///< one line: why invalid, or "ok"
  double time_s = 0.0;
  nlohmann::json to_json() const;    ///< the one-line verdict printed by `tightfit validate`
};

/// The vertex penetration depth of the robot placed at q (Validation::Hit::penetration): 0 when no
/// vertex lies strictly inside the other polygon.  O(n m).
double penetration_depth(const Scene& scene, const Pose& q);

/// The outcome of check_motion.
struct MotionCheck {
  bool free = false;   ///< the whole motion is certified free (to the checker's tolerance)
  /// When not free: the motion over [0, t_free] is certified free and a pose within 1e-6 (of the
  /// motion) after t_free collides (or could not be certified within the check budget).  1 when free;
  /// 0 when the first pose itself collides.
  double t_free = 1.0;
  long checks = 0;     ///< pose evaluations (the pre-pass's filter calls included)
};

/// Certified check of the single motion a -> b (linear interpolation of x, y, theta), as
/// validate_path certifies one segment: no pose of it penetrates deeper than the checker's tolerance.
/// `need_t_free`: also find where the free part ends when it collides (about 20 more certified
/// sub-motions; otherwise t_free is only a lower bound: 0).  `max_checks` as
/// ValidationOptions::max_checks_per_segment.  Thread-safe for one checker from several threads.
/// Cost: a discrete pre-pass first -- the collision filter of `collides` at b, the middle and the
/// quarters, refusing the motion at a pose deeper than the tolerance (a sampling planner's colliding
/// motions mostly end there) -- then two exact pose checks, then the closed-form motion test
/// (O(feature pairs within the tolerance of the swept robot)) on every interval whose end clearances
/// do not cover its motion, bisecting (O(motion / clearance) bounded pose checks) only where that test
/// cannot decide.  The pre-pass refuses only motions that the rest refuses too (for an exact checker):
/// the verdict is that of the certification alone.  Refused with need_t_free false, a is not checked.
MotionCheck check_motion(const PoseChecker& checker, const Pose& a, const Pose& b, bool need_t_free = false,
                         long max_checks = 1'000'000);

/// check_motion by conservative advancement alone, without the pre-pass and the closed-form test: the
/// slow reference the differential tests compare the motion test and check_motion with (and the
/// baseline of bench/validate_cost).
MotionCheck check_motion_by_advancement(const PoseChecker& checker, const Pose& a, const Pose& b,
                                        long max_checks = 1'000'000);

/// Certified check of `path` (poses joined by linear interpolation of x, y, theta).  The path must
/// start at scene.start and end at scene.goal.  Cost: O(n m) per evaluated pose; each segment costs its
/// end poses plus check_motion's work (sliding contact is decided by the motion test, not by poses).
Validation validate_path(const Scene& scene, std::span<const Pose> path,
                         const ValidationOptions& options = {});
/// validate_path with the per-scene work of `checker` done once, for many checks in one scene (the
/// stretches path shortening tries: shorten.hpp).  The checker's scene and tolerance are used;
/// options.tolerance is not.  The same verdict, bit for bit, as validate_path(checker.scene(), path,
/// options) with options.tolerance = checker.tolerance().
Validation validate_path(const PoseChecker& checker, std::span<const Pose> path,
                         const ValidationOptions& options = {});

}  // namespace tightfit
