// svg_to_png through librsvg (Debian's librsvg2-dev) and cairo: render.hpp's SVG is the one drawing,
// and the PNG is that drawing rasterized, so the two never disagree.
//
// librsvg is loaded with dlopen when the first PNG is made, not linked: it maps about 20 MiB of code
// (with cairo, pango, glib and fontconfig), and `tightfit` must start, and fail with its own one line,
// under a small `ulimit -v` (tests/cli/output_cli_test.cpp) whether or not a PNG is asked for.  The
// headers still come from librsvg2-dev, so the signatures are checked at compile time.
#include "tightfit/raster.hpp"

#include <cairo.h>
#include <dlfcn.h>
#include <librsvg/rsvg.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

namespace tightfit {

namespace {

/// The functions of librsvg, cairo, gobject and glib used here, from librsvg's shared object (its
/// dependencies come with it, and dlsym on its handle searches them too).
struct Rsvg {
  decltype(&rsvg_handle_new_from_data) new_from_data = nullptr;
  decltype(&rsvg_handle_get_intrinsic_size_in_pixels) intrinsic_size = nullptr;
  decltype(&rsvg_handle_render_document) render_document = nullptr;
  decltype(&g_object_unref) object_unref = nullptr;
  decltype(&g_error_free) error_free = nullptr;
  decltype(&cairo_image_surface_create) surface_create = nullptr;
  decltype(&cairo_surface_status) surface_status = nullptr;
  decltype(&cairo_surface_flush) surface_flush = nullptr;
  decltype(&cairo_surface_destroy) surface_destroy = nullptr;
  decltype(&cairo_surface_write_to_png_stream) write_png = nullptr;
  decltype(&cairo_create) create = nullptr;
  decltype(&cairo_destroy) destroy = nullptr;
  decltype(&cairo_set_source_rgb) set_source_rgb = nullptr;
  decltype(&cairo_paint) paint = nullptr;
  std::string error;  ///< why loading failed; empty when every function was found
};

template <class F>
bool bind(void* lib, const char* name, F& f, std::string& error) {
  f = reinterpret_cast<F>(::dlsym(lib, name));
  if (f == nullptr && error.empty()) error = std::string("librsvg-2.so.2 has no ") + name;
  return f != nullptr;
}

const Rsvg& rsvg() {
  static Rsvg r;
  static std::once_flag once;
  std::call_once(once, [] {
    void* lib = ::dlopen("librsvg-2.so.2", RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* e = ::dlerror();
      r.error = std::string("cannot load librsvg (Debian's librsvg2-2): ") + (e != nullptr ? e : "unknown error");
      return;
    }
    bind(lib, "rsvg_handle_new_from_data", r.new_from_data, r.error);
    bind(lib, "rsvg_handle_get_intrinsic_size_in_pixels", r.intrinsic_size, r.error);
    bind(lib, "rsvg_handle_render_document", r.render_document, r.error);
    bind(lib, "g_object_unref", r.object_unref, r.error);
    bind(lib, "g_error_free", r.error_free, r.error);
    bind(lib, "cairo_image_surface_create", r.surface_create, r.error);
    bind(lib, "cairo_surface_status", r.surface_status, r.error);
    bind(lib, "cairo_surface_flush", r.surface_flush, r.error);
    bind(lib, "cairo_surface_destroy", r.surface_destroy, r.error);
    bind(lib, "cairo_surface_write_to_png_stream", r.write_png, r.error);
    bind(lib, "cairo_create", r.create, r.error);
    bind(lib, "cairo_destroy", r.destroy, r.error);
    bind(lib, "cairo_set_source_rgb", r.set_source_rgb, r.error);
    bind(lib, "cairo_paint", r.paint, r.error);
    // The library stays loaded for the life of the process (fontconfig's caches live in it).
  });
  return r;
}

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string take_message(const Rsvg& r, GError* error) {
  const std::string what = error != nullptr ? error->message : "unknown error";
  if (error != nullptr) r.error_free(error);
  return what;
}

}  // namespace

std::string svg_to_png(std::string_view svg) {
  const Rsvg& r = rsvg();
  if (!r.error.empty()) throw RasterError(r.error);
  GError* error = nullptr;
  const auto unref = [&r](RsvgHandle* h) { r.object_unref(h); };
  std::unique_ptr<RsvgHandle, decltype(unref)> handle(
      r.new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error), unref);
  if (!handle) throw RasterError("librsvg cannot read the picture: " + take_message(r, error));
  gdouble w = 0.0, h = 0.0;
  if (!r.intrinsic_size(handle.get(), &w, &h)) throw RasterError("the picture has no size in pixels");
  if (!(w > 0.0 && h > 0.0 && std::isfinite(w) && std::isfinite(h))) throw RasterError("the picture has no area");
  // A scene a thousand times taller than wide gives an SVG 900 px wide and 900,000 px tall: drawn
  // smaller, to fit cairo's image size, rather than refused.
  constexpr double kMaxSide = 16384.0;
  const double scale = std::min(1.0, kMaxSide / std::max(w, h));
  w *= scale;
  h *= scale;
  const int width = std::max(1, static_cast<int>(std::ceil(w))), height = std::max(1, static_cast<int>(std::ceil(h)));
  const auto destroy_surface = [&r](cairo_surface_t* s) { r.surface_destroy(s); };
  std::unique_ptr<cairo_surface_t, decltype(destroy_surface)> surface(r.surface_create(CAIRO_FORMAT_RGB24, width, height),
                                                                      destroy_surface);
  if (r.surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw RasterError("cairo cannot make the image");
  const auto destroy_context = [&r](cairo_t* c) { r.destroy(c); };
  std::unique_ptr<cairo_t, decltype(destroy_context)> cr(r.create(surface.get()), destroy_context);
  r.set_source_rgb(cr.get(), 1.0, 1.0, 1.0);
  r.paint(cr.get());
  const RsvgRectangle viewport{0.0, 0.0, w, h};
  if (!r.render_document(handle.get(), cr.get(), &viewport, &error))
    throw RasterError("librsvg cannot render the picture: " + take_message(r, error));
  r.surface_flush(surface.get());
  std::string png;
  if (r.write_png(surface.get(), append_png, &png) != CAIRO_STATUS_SUCCESS) throw RasterError("cairo cannot encode the PNG");
  return png;
}

}  // namespace tightfit
