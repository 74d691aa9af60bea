// PNG pictures: an SVG document (render.hpp's) rasterized by librsvg onto a cairo image surface.
//
// A library of its own (tightfit_raster), so that tightfit_lib does not depend on librsvg and cairo.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace tightfit {

/// librsvg or cairo refused the document or failed to render or encode it.
class RasterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The PNG file's bytes of `svg` rendered at its own size (the width and height attributes, in
/// pixels, rounded up), on white; a picture larger than 16384 pixels a side (cairo's limit) is scaled
/// down, keeping its aspect ratio, so that its longer side is 16384.  Throws RasterError when librsvg
/// cannot parse the document or it has no area.  O(pixels + document).
std::string svg_to_png(std::string_view svg);

}  // namespace tightfit
