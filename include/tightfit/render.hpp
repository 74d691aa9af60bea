// Pictures of what the planner did: an SVG of the scene, the cover and the robot along the path.
#pragma once

#include <span>
#include <string>

#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {

struct RenderOptions {
  bool show_cover = false;  ///< draw the cover's regions (vertical family blue, horizontal green)
  int robot_copies = 24;    ///< robot outlines drawn at evenly spaced arc-length positions on the path
  double width_px = 900;    ///< picture width; height follows the scene's aspect ratio
  std::string title;        ///< drawn in the top-left corner when non-empty
};

/// An SVG document: boundary, obstacles, optionally the cover, the robot at start (green) and goal
/// (red) and at intervals along the path, and the path of the robot origin.  `cover` may be null.
std::string render_svg(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                       const RenderOptions& options = {});

}  // namespace tightfit
