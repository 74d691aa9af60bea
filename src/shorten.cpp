// Certified path shortening (shorten.hpp).
//
// Three moves, each a candidate stretch that replaces part of the current path only when
// validate_path certifies it for the whole robot polygon and it is shorter, in rounds, then
// refinement rounds (run()) that split long segments and add pulls of x alone and y alone:
//  * reduce_vertices: from each kept pose, the farthest later pose reachable in one straight segment
//    among the gaps n, n/2, n/4, ... (greedy, O(n log n) candidates; OMPL's reduceVertices picks pairs
//    at random instead -- the greedy order removes the long runs of cell steps first); in the
//    refinement, where the poses are few, every gap;
//  * random_shortcuts: two random points of the path (uniform in its length, so long stretches get
//    more tries), joined straight (OMPL's shortcutPath).  The points may lie inside segments, which
//    reduce_vertices cannot use: a passage's corner is cut between its two walls' contacts;
//  * smooth: each pose pulled 1, 1/2, 1/4 ... of the way to its neighbours' midpoint.
// The shortcuts and the pulls straighten all coordinates, or only theta, or only (x, y) (partial
// shortcuts, Geraerts and Overmars 2007): measured on the corpus, the partial moves shorten maze from
// 53.7 to 52.7 and keyhole_5 from 10.87 to 10.32 (docs/paths.md).
// The validator's verdict is the only judge, so a move cannot make a certified path invalid; the
// metric is the planner's (detail/pose_metric.hpp), so the length that shrinks is the one the search
// minimised.
#include "tightfit/shorten.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "detail/pose_metric.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {

PathMeasure measure_path(const Scene& scene, std::span<const Pose> path) {
  PathMeasure m;
  m.poses = path.size();
  const double radius = scene.robot_radius();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    m.length += detail::pose_distance(path[i], path[i + 1], radius);
    m.rotation += std::fabs(path[i + 1].theta - path[i].theta);
  }
  return m;
}

namespace {

class Shortener {
 public:
  Shortener(const Scene& scene, std::vector<Pose> path, const ShortenOptions& options, const Termination& termination)
      : checker_(scene),
        radius_(scene.robot_radius()),
        options_(options),
        termination_(termination),
        rng_(options.seed),
        path_(std::move(path)),
        sample_spacing_(0.05 * scene.robot_diameter()),
        sample_cap_(1e-3 * scene.robot_diameter()),
        diameter_(scene.robot_diameter()) {}

  void run(ShortenResult& out) {
    for (int round = 0; round < options_.max_rounds && !stopped_; ++round) {
      const double before = length(path_);
      reduce_vertices(Gaps::halving);
      random_shortcuts();
      for (int pass = 0; pass < options_.smoothing_passes && !stopped_; ++pass) smooth(coarse_pulls);
      if (before - length(path_) < options_.min_gain * before) break;
    }
    // The refinement works on the result of the rounds above and only accepts shorter stretches, so
    // it can only improve on them.  Where the rounds stop, the path's poses are few and each one is
    // pinned by a contact: pulling it towards its neighbours' midpoint collides, though sliding it
    // along the wall would not.  More poses (densify) and pulls of one coordinate at a time (the
    // compass directions of a pattern search) let the path slide; measured on fish, 18.52 -> 17.78
    // (docs/paths.md).
    for (int round = 0; round < options_.refine_rounds && !stopped_; ++round) {
      const double before = length(path_);
      densify();
      for (int pass = 0; pass < options_.refine_passes && !stopped_; ++pass) {
        const double pass_before = length(path_);
        smooth(fine_pulls);
        if (pass_before - length(path_) < options_.min_move_gain * pass_before) break;
      }
      reduce_vertices(Gaps::all);
      random_shortcuts();
      if (before - length(path_) < options_.min_gain * before) break;
    }
    reduce_vertices(Gaps::all);  // smoothing leaves nearly collinear runs behind
    out.path = std::move(path_);
    out.certifications = certifications_;
    out.accepted = accepted_;
    out.stopped = stopped_;
  }

 private:
  double dist(const Pose& a, const Pose& b) const { return detail::pose_distance(a, b, radius_); }
  double length(const std::vector<Pose>& p) const {
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) s += dist(p[i], p[i + 1]);
    return s;
  }
  /// Length of path_ from pose i to pose j (i <= j).
  double stretch(std::size_t i, std::size_t j) const {
    double s = 0.0;
    for (std::size_t k = i; k < j; ++k) s += dist(path_[k], path_[k + 1]);
    return s;
  }
  /// A change must gain min_move_gain of the whole path (and more than rounding can) before it is
  /// certified: a certification costs the same for a tiny gain as for a large one, and the tiny ones
  /// push the path against the walls, where every later certification costs more.
  bool shorter(double candidate, double old) const {
    return candidate < old - std::max(options_.min_move_gain, 1e-12) * total_scale();
  }
  double total_scale() const { return std::max(scale_, 1e-300); }

  /// A cheap necessary test first: a few poses of each segment, coarse to fine (t = 1/2, 1/4, 3/4,
  /// ...), checked for collision only.  Most candidates that fail, fail here, at a few pose checks
  /// instead of a bisection down to the contact.  It never accepts: that is validate_path's alone.
  bool passes_samples(std::span<const Pose> stretch) {
    int polled = 0;
    for (std::size_t i = 0; i + 1 < stretch.size(); ++i) {
      const double motion = dist(stretch[i], stretch[i + 1]);
      const int samples = static_cast<int>(std::clamp(std::ceil(motion / sample_spacing_), 1.0, 31.0));
      // Bit-reversed order over the 2^k - 1 interior points of the finest level needed.
      int levels = 1;
      while ((1 << levels) - 1 < samples) ++levels;
      for (int level = 1; level <= levels; ++level)
        for (int j = 1; j < (1 << level); j += 2) {
          // A pose check of a robot with thousands of vertices takes milliseconds: poll as
          // validate_path does, in small batches.
          if (++polled % 8 == 0 && termination_.expired()) {
            stopped_ = true;
            return false;
          }
          const double t = static_cast<double>(j) / static_cast<double>(1 << level);
          if (checker_.check(interpolate(stretch[i], stretch[i + 1], t), sample_cap_).collision) return false;
        }
    }
    return true;
  }

  /// The one gate: validate_path's verdict on the stretch (the exact policy, tolerance 0).
  bool certified(std::span<const Pose> stretch) {
    // validate_path polls every 64 pose checks; a short stretch may need fewer, so ask here too.
    if (termination_.expired()) stopped_ = true;
    if (stopped_) return false;
    ++certifications_;
    if (!passes_samples(stretch)) return false;
    ValidationOptions vo;
    vo.termination = termination_;
    const Validation v = validate_path(checker_, stretch, vo);
    if (v.stopped) {
      stopped_ = true;
      return false;
    }
    return v.collisions == 0 && v.unresolved == 0;
  }

  /// Which later poses reduce_vertices tries from each kept pose: the gaps n, n/2, n/4, ... (O(n log n)
  /// candidates), or every gap from n down to 2 (O(n^2), for the few poses of a shortened path: on
  /// fish it finds a corner cut of 0.18 that the halving gaps skip).
  enum class Gaps { halving, all };

  void reduce_vertices(Gaps gaps) {
    if (path_.size() < 3 || stopped_) return;
    scale_ = length(path_);
    std::vector<Pose> out{path_.front()};
    std::size_t i = 0;
    const std::size_t last = path_.size() - 1;
    while (i < last) {
      std::size_t next = i + 1;
      for (std::size_t gap = last - i; gap >= 2 && !stopped_; gap = gaps == Gaps::all ? gap - 1 : gap / 2) {
        const std::size_t j = i + gap;
        const Pose seg[2] = {path_[i], path_[j]};
        // A straight segment is never longer than the poses it skips (triangle inequality); equal
        // means the skipped poses were on it, and dropping them is still worth a pose each.
        if (dist(path_[i], path_[j]) <= stretch(i, j) && certified(seg)) {
          next = j;
          ++accepted_;
          break;
        }
      }
      if (stopped_) {
        out.insert(out.end(), path_.begin() + static_cast<std::ptrdiff_t>(i) + 1, path_.end());
        break;
      }
      out.push_back(path_[next]);
      i = next;
    }
    path_ = std::move(out);
  }

  /// Splits each segment longer than options_.densify_spacing robot diameters into equal pieces (at
  /// most 64).  The split stretch is the same motion up to the rounding of the new poses, and it is
  /// certified like every other candidate before it is put in; a segment whose split fails stays.
  void densify() {
    if (stopped_) return;
    const double h = options_.densify_spacing * diameter_;
    if (!(h > 0.0)) return;
    std::vector<Pose> out{path_.front()};
    for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
      const int pieces = static_cast<int>(std::min(64.0, std::ceil(dist(path_[i], path_[i + 1]) / h)));
      if (pieces >= 2 && !stopped_) {
        std::vector<Pose> split{path_[i]};
        for (int j = 1; j < pieces; ++j)
          split.push_back(interpolate(path_[i], path_[i + 1], static_cast<double>(j) / pieces));
        split.push_back(path_[i + 1]);
        if (certified(split)) out.insert(out.end(), split.begin() + 1, split.end() - 1);
      }
      out.push_back(path_[i + 1]);
    }
    path_ = std::move(out);
  }

  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  /// The segment and the fraction along it of the point at arc length s (cum: lengths up to each pose).
  static std::pair<std::size_t, double> locate(const std::vector<double>& cum, double s) {
    const auto it = std::upper_bound(cum.begin(), cum.end(), s);
    std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cum.begin() - 1, 0));
    k = std::min(k, cum.size() - 2);
    const double w = cum[k + 1] - cum[k];
    return {k, w > 0.0 ? std::clamp((s - cum[k]) / w, 0.0, 1.0) : 0.0};
  }

  /// Which coordinates a shortcut straightens: all of them (OMPL's shortcutPath), or only theta or
  /// only (x, y), the others kept as the path had them (a partial shortcut, Geraerts and Overmars):
  /// in a passage the position is forced and the turning is not, or the other way round.
  enum class Dof { all, theta, xy };

  /// The stretch from arc length s0 (segment ia, fraction ta) to s1 (ib, tb) with `dof` straightened.
  std::vector<Pose> shortcut(const std::vector<double>& cum, double s0, double s1, Dof dof) const {
    const auto [ia, ta] = locate(cum, s0);
    const auto [ib, tb] = locate(cum, s1);
    const Pose pa = interpolate(path_[ia], path_[ia + 1], ta);
    const Pose pb = interpolate(path_[ib], path_[ib + 1], tb);
    std::vector<Pose> out{path_[ia], pa};
    if (dof != Dof::all) {
      for (std::size_t k = ia + 1; k <= ib; ++k) {
        const Pose line = interpolate(pa, pb, (cum[k] - s0) / (s1 - s0));
        Pose q = path_[k];
        if (dof == Dof::theta) q.theta = line.theta;
        else q.x = line.x, q.y = line.y;
        out.push_back(q);
      }
    }
    out.push_back(pb);
    out.push_back(path_[ib + 1]);
    return out;
  }

  void random_shortcuts() {
    if (path_.size() < 3 || stopped_) return;
    const long attempts = std::max<long>(32, static_cast<long>(options_.shortcuts_per_pose) *
                                                 static_cast<long>(path_.size()));
    std::vector<double> cum;
    for (long a = 0; a < attempts && !stopped_; ++a) {
      cum.assign(1, 0.0);
      for (std::size_t k = 0; k + 1 < path_.size(); ++k) cum.push_back(cum.back() + dist(path_[k], path_[k + 1]));
      scale_ = cum.back();
      double s0 = uniform() * cum.back(), s1 = uniform() * cum.back();
      if (s0 > s1) std::swap(s0, s1);
      const Dof dof = static_cast<Dof>(a % 3);
      const std::size_t ia = locate(cum, s0).first, ib = locate(cum, s1).first;
      if (ib <= ia) continue;  // one segment: already straight
      const std::vector<Pose> candidate = shortcut(cum, s0, s1, dof);
      // The stretch it replaces: from path_[ia] to path_[ib + 1].
      const double old = cum[ib + 1] - cum[ia];
      if (!shorter(length(candidate), old)) continue;
      if (!certified(candidate)) continue;
      ++accepted_;
      path_.erase(path_.begin() + static_cast<std::ptrdiff_t>(ia) + 1, path_.begin() + static_cast<std::ptrdiff_t>(ib) + 1);
      path_.insert(path_.begin() + static_cast<std::ptrdiff_t>(ia) + 1, candidate.begin() + 1, candidate.end() - 1);
    }
  }

  /// The coordinates a pull moves: bit 0 x, bit 1 y, bit 2 theta.  The rounds pull all of them, then
  /// (x, y), then theta (the partial moves of random_shortcuts, for the same reason); the refinement
  /// adds x alone and y alone.  Measured against pulls along and across the chord of the neighbours
  /// instead of the scene's axes: the same lengths within 0.1 % on fish, maze and keyhole_5
  /// (docs/paths.md).
  static constexpr int pull_x = 1, pull_y = 2, pull_theta = 4;
  static constexpr int coarse_pulls[] = {pull_x | pull_y | pull_theta, pull_x | pull_y, pull_theta};
  static constexpr int fine_pulls[] = {pull_x | pull_y | pull_theta, pull_x | pull_y, pull_theta, pull_x, pull_y};

  /// Pulls each interior pose towards its neighbours' midpoint, 1, 1/2, 1/4 ... of the way, moving
  /// the coordinates of each of `pulls` in turn until one is certified and shorter.
  void smooth(std::span<const int> pulls) {
    if (path_.size() < 3 || stopped_) return;
    scale_ = length(path_);
    for (std::size_t i = 1; i + 1 < path_.size() && !stopped_; ++i) {
      const Pose& a = path_[i - 1];
      const Pose& b = path_[i + 1];
      const Pose mid = interpolate(a, b, 0.5);
      const double old = dist(a, path_[i]) + dist(path_[i], b);
      bool moved = false;
      for (const int pull : pulls) {
        double lambda = 1.0;
        for (int step = 0; step < options_.smoothing_steps && !stopped_ && !moved; ++step, lambda *= 0.5) {
          const Pose pulled = interpolate(path_[i], mid, lambda);
          Pose q = path_[i];
          if (pull & pull_x) q.x = pulled.x;
          if (pull & pull_y) q.y = pulled.y;
          if (pull & pull_theta) q.theta = pulled.theta;
          if (!shorter(dist(a, q) + dist(q, b), old)) continue;
          const Pose candidate[3] = {a, q, b};
          if (!certified(candidate)) continue;
          ++accepted_;
          path_[i] = q;
          moved = true;
        }
        if (moved) break;
      }
    }
  }

  PoseChecker checker_;
  double radius_;
  ShortenOptions options_;
  const Termination& termination_;
  std::mt19937_64 rng_;
  std::vector<Pose> path_;
  double sample_spacing_, sample_cap_;  ///< passes_samples: pose spacing, clearance not looked past
  double diameter_;
  double scale_ = 0.0;
  long certifications_ = 0, accepted_ = 0;
  bool stopped_ = false;
};

}  // namespace

ShortenResult shorten_path(const Scene& scene, std::span<const Pose> path, const ShortenOptions& options,
                           const Termination& termination) {
  const auto t0 = std::chrono::steady_clock::now();
  ShortenResult r;
  r.before = measure_path(scene, path);
  std::vector<Pose> input(path.begin(), path.end());
  if (path.size() >= 3 && !termination.expired()) {
    Shortener(scene, input, options, termination).run(r);
  } else {
    r.stopped = path.size() >= 3;
    r.path = input;
  }
  r.after = measure_path(scene, r.path);
  // Dropping poses that lie on a segment gains nothing but may cost an ulp in the sum: the guarantee
  // "never longer" is kept exactly by falling back to the input.
  if (r.after.length > r.before.length) {
    r.path = std::move(input);
    r.after = r.before;
  }
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tightfit
