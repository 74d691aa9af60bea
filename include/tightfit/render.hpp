// Pictures of what the planner did: an SVG of the scene, the cover and the robot along the path, and
// a self-contained HTML motion player built on the same SVG (docs/pictures.md).
//
// Every picture carries its own key: a title band (the title, shrunk to fit, and a scale bar) above
// the scene and a legend band below it that names each colour drawn.  The layers:
//  * always: boundary (black outline), obstacles (grey), the robot at the start (green) and goal
//    (red), robot outlines along the path (amber) and the path of the robot's origin (magenta);
//  * cover: the free-space cover's regions (vertical family blue, horizontal green);
//  * swept: the area the robot sweeps along the path, approximated by the union of dense copies
//    (consecutive copies no robot point moves more than swept_spacing() apart), filled orange;
//  * contacts: red dots where the robot comes within 1 % of its diameter of an obstacle or the
//    boundary, found by PoseChecker (validate.hpp) at the same dense poses.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

struct RenderOptions {
  /// robot_copies value that picks the count from the path's length: about one copy per robot
  /// diameter of motion (x, y and R theta), at most max_auto_copies (copies_for_path).
  static constexpr int auto_copies = -1;
  static constexpr int max_auto_copies = 60;
  bool show_cover = false;     ///< the cover's regions (vertical family blue, horizontal green)
  bool show_swept = false;     ///< the swept area (union of dense robot copies)
  bool show_contacts = false;  ///< dots where clearance < contact_fraction * robot diameter
  bool show_legend = true;     ///< the legend band below the scene
  bool show_scale_bar = true;  ///< the scale bar in the title band
  int robot_copies = 24;       ///< outlines at evenly spaced arc-length positions; auto_copies: from the length
  double width_px = 900;       ///< picture width; height follows the scene's aspect ratio and the bands
  double contact_fraction = 0.01;  ///< contacts: clearance below this fraction of the robot's diameter
  std::string title;           ///< drawn in the title band when non-empty, shrunk to fit its width
  /// Bounds the dense layers (swept, contacts): polled every pose check; once expired they are drawn
  /// as far as computed and the legend says "stopped".  The default never expires.
  Termination termination = Termination();
};

/// Reads a layer list such as "cover,swept,contacts" (names separated by commas, any order, repeats
/// allowed; "none" or "" for no optional layer) into `options`, replacing its three layer flags.
/// Returns an empty string, or the one-line error naming the unknown layer and the known ones.  O(length).
std::string set_layers(const std::string& list, RenderOptions& options);

/// The number of robot copies RenderOptions::auto_copies draws for `path`: round(L / D) - 1 clamped
/// to [0, max_auto_copies], L the arc length in x, y and R theta, D the robot's diameter.  O(path).
int copies_for_path(const Scene& scene, std::span<const Pose> path);

/// The spacing of the dense poses behind the swept and contact layers and the player's clearance
/// table: no robot point moves farther than this between two of them.  D / 50, coarsened so that
/// there are at most 4000 of them.  O(path).
double swept_spacing(const Scene& scene, std::span<const Pose> path);

/// Dense poses along `path` (the path contract's interpolation: x, y and theta linear) no robot point
/// moves more than `spacing` apart, the path's own poses included.  spacing > 0.  O(result).
std::vector<Pose> dense_poses(const Scene& scene, std::span<const Pose> path, double spacing);

/// A pose of the path with the clearance of the robot there (PoseChecker: exact, 0 in contact or
/// collision, infinite with nothing around) and its arc length (x, y and R theta) from the start.
struct ClearanceSample {
  Pose pose;
  double arc = 0.0;
  double clearance = 0.0;
};
/// The clearance at each of dense_poses(scene, path, swept_spacing(...)); stops early (a shorter
/// table) once `termination` expired.  O(samples * pose check).
std::vector<ClearanceSample> clearance_samples(const Scene& scene, std::span<const Pose> path,
                                               const Termination& termination = Termination());

/// Points where the robot moving along `path` comes within `threshold` of an obstacle or the
/// boundary: at each dense pose whose PoseChecker clearance is below `threshold`, the robot vertices
/// within it of an obstacle or boundary edge and the obstacle or boundary vertices within it of a
/// robot edge.  Deduplicated on a grid of threshold / 2, at most 4000.  `stopped` (may be null) is
/// set when `termination` ended the scan early.  O(samples * pose check).
std::vector<Vec2> contact_points(const Scene& scene, std::span<const Pose> path, double threshold,
                                 const Termination& termination = Termination(), bool* stopped = nullptr);

/// An SVG document: the title band, the scene with the layers of `options`, the legend band.
/// `cover` may be null (no cover layer then, whatever show_cover says).  Deterministic: the same
/// input gives the same bytes.  Valid XML whatever the title holds (escaped; characters XML does not
/// allow become U+FFFD).  O(scene + path + the dense layers).
std::string render_svg(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                       const RenderOptions& options = {});

/// One self-contained HTML file (inline SVG, CSS and JavaScript; nothing is fetched) that plays the
/// robot's motion along `path`: play/pause, a slider over the path's arc length, a speed choice,
/// check boxes for the layers (every layer is in the page; `options` says which are shown at first),
/// and a read-out of the current pose and its clearance (from clearance_samples, embedded as JSON,
/// the sample nearest the slider).  Between poses the robot is interpolated as the path contract
/// says (x, y, theta linear).  A URL fragment sets the slider when the page loads: "#t=0.25" (a
/// fraction of the arc length) or "#pose=17" (the path's pose 17).  The robot being played is the
/// polygon with id "player-robot", filled #1f4fff, drawn last; the SVG is the page's first element,
/// at its top-left corner, options.width_px wide (docs/pictures.md).  O(render_svg + samples).
std::string render_html(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                        const RenderOptions& options = {});

}  // namespace tightfit
