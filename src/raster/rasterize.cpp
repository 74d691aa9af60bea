// svg_to_png through librsvg (Debian's librsvg2-dev) and cairo: render.hpp's SVG is the one drawing,
// and the PNG is that drawing rasterized, so the two never disagree.
#include "tightfit/raster.hpp"

#include <cairo.h>
#include <librsvg/rsvg.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace tightfit {

namespace {

struct GObjectUnref {
  void operator()(RsvgHandle* h) const { g_object_unref(h); }
};
struct SurfaceDestroy {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDestroy {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string svg_to_png(std::string_view svg) {
  GError* error = nullptr;
  std::unique_ptr<RsvgHandle, GObjectUnref> handle(
      rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error));
  if (!handle) {
    const std::string what = error != nullptr ? error->message : "unknown error";
    if (error != nullptr) g_error_free(error);
    throw RasterError("librsvg cannot read the picture: " + what);
  }
  gdouble w = 0.0, h = 0.0;
  if (!rsvg_handle_get_intrinsic_size_in_pixels(handle.get(), &w, &h))
    throw RasterError("the picture has no size in pixels");
  if (!(w > 0.0 && h > 0.0 && std::isfinite(w) && std::isfinite(h))) throw RasterError("the picture has no area");
  // A scene a thousand times taller than wide gives an SVG 900 px wide and 900,000 px tall: drawn
  // smaller, to fit cairo's image size, rather than refused.
  constexpr double kMaxSide = 16384.0;
  const double scale = std::min(1.0, kMaxSide / std::max(w, h));
  w *= scale;
  h *= scale;
  const int width = std::max(1, static_cast<int>(std::ceil(w))), height = std::max(1, static_cast<int>(std::ceil(h)));
  std::unique_ptr<cairo_surface_t, SurfaceDestroy> surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw RasterError("cairo cannot make the image");
  std::unique_ptr<cairo_t, ContextDestroy> cr(cairo_create(surface.get()));
  cairo_set_source_rgb(cr.get(), 1.0, 1.0, 1.0);
  cairo_paint(cr.get());
  const RsvgRectangle viewport{0.0, 0.0, w, h};
  if (!rsvg_handle_render_document(handle.get(), cr.get(), &viewport, &error)) {
    const std::string what = error != nullptr ? error->message : "unknown error";
    if (error != nullptr) g_error_free(error);
    throw RasterError("librsvg cannot render the picture: " + what);
  }
  cairo_surface_flush(surface.get());
  std::string png;
  if (cairo_surface_write_to_png_stream(surface.get(), append_png, &png) != CAIRO_STATUS_SUCCESS)
    throw RasterError("cairo cannot encode the PNG");
  return png;
}

}  // namespace tightfit
