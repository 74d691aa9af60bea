// PNG pictures: librsvg renders the SVG that render_svg writes; the pixels are where the scene is.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tightfit/raster.hpp"
#include "tightfit/render.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Scene scene() {
  Scene s;
  s.robot = rect(-0.5, -0.5, 0.5, 0.5);
  s.obstacles = {rect(4, 4, 6, 6)};
  s.boundary = rect(0, 0, 10, 10);
  s.boundary_given = true;
  s.start = {2, 5, 0};
  s.goal = {8, 5, 0};
  return s;
}

/// A PNG decoded by cairo (libpng inside): RGB of each pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;
  std::uint32_t rgb(int x, int y) const { return argb[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] & 0xFFFFFFu; }
};

Image decode_png(const std::string& png) {
  struct Reader {
    const std::string* data;
    std::size_t at = 0;
  } reader{&png};
  const auto read = [](void* closure, unsigned char* out, unsigned int length) {
    auto* r = static_cast<Reader*>(closure);
    if (r->at + length > r->data->size()) return CAIRO_STATUS_READ_ERROR;
    std::copy_n(r->data->data() + r->at, length, out);
    r->at += length;
    return CAIRO_STATUS_SUCCESS;
  };
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read, &reader);
  Image img;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* d = cairo_image_surface_get_data(s);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) img.argb.push_back(*reinterpret_cast<const std::uint32_t*>(d + y * stride + 4 * x));
  }
  cairo_surface_destroy(s);
  return img;
}

TEST(Raster, PngIsTheSvgAtItsSizeWithTheSceneWhereItIs) {
  const Scene s = scene();
  RenderOptions o;
  o.width_px = 600;
  o.title = "raster";
  const std::string svg = render_svg(s, nullptr, {}, o);
  const std::string png = svg_to_png(svg);
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Image img = decode_png(png);
  ASSERT_EQ(img.width, 600);
  const double height = std::stod(svg.substr(svg.find("height=\"") + 8));
  EXPECT_EQ(img.height, static_cast<int>(std::ceil(height)));
  // The viewBox: 0, -header, w, total; scene x maps to (x - x0) px / k, y to (y1 - y + header) / k.
  const std::size_t vb = svg.find("viewBox=\"") + 9;
  double box[4];
  ASSERT_EQ(std::sscanf(svg.c_str() + vb, "%lf %lf %lf %lf", &box[0], &box[1], &box[2], &box[3]), 4);
  const double k = box[2] / 600.0, x0 = -0.3, y1 = 10.3;  // the 10 x 10 box with 3 % margins
  const auto pixel = [&](double x, double y) {
    return img.rgb(static_cast<int>((x - x0) / k), static_cast<int>((y1 - y - box[1]) / k));
  };
  EXPECT_EQ(pixel(5.0, 5.0), 0x999999u);  // the obstacle's fill
  EXPECT_EQ(pixel(5.0, 8.0), 0xFFFFFFu);  // free space
  EXPECT_EQ(pixel(9.0, 1.0), 0xFFFFFFu);
  // The start robot: #20c020 at half opacity on white.
  const std::uint32_t start = pixel(2.0, 5.0);
  EXPECT_NEAR(static_cast<int>((start >> 16) & 0xFF), (0x20 + 0xFF) / 2, 2);
  EXPECT_NEAR(static_cast<int>((start >> 8) & 0xFF), (0xC0 + 0xFF) / 2, 2);
  EXPECT_NEAR(static_cast<int>(start & 0xFF), (0x20 + 0xFF) / 2, 2);
}

TEST(Raster, EveryTitleGivesADocumentLibrsvgReads) {
  // librsvg's XML parser refuses a document that is not well formed: every title, however hostile,
  // gives one it reads.
  const Scene s = scene();
  RenderOptions o;
  o.width_px = 200;
  o.show_swept = o.show_contacts = true;
  for (const std::string& title : {std::string("a <b> & \"c\" 'd'"), std::string("\x01\x02\xFF\xC3"), std::string("]]><!--"),
                                  std::string("\xEF\xBF\xBE\xED\xA0\x80")}) {
    o.title = title;
    EXPECT_NO_THROW(svg_to_png(render_svg(s, nullptr, std::vector<Pose>{s.start, {5, 2, 1}, s.goal}, o))) << title;
  }
}

TEST(Raster, NotAnSvgIsARasterError) {
  EXPECT_THROW(svg_to_png("<svg"), RasterError);
  EXPECT_THROW(svg_to_png("not a picture"), RasterError);
  EXPECT_THROW(svg_to_png("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"0\" height=\"10\"/>"), RasterError);
}

TEST(Raster, APictureTooLargeForCairoIsScaledDown) {
  const Image img = decode_png(svg_to_png(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100000\" height=\"10\" viewBox=\"0 0 100000 10\">"
      "<rect x=\"0\" y=\"0\" width=\"50000\" height=\"10\" fill=\"#ff0000\"/></svg>"));
  ASSERT_EQ(img.width, 16384);
  EXPECT_EQ(img.height, 2);  // 10 * 16384 / 100000, rounded up
  EXPECT_EQ(img.rgb(100, 0), 0xFF0000u);
  EXPECT_EQ(img.rgb(16000, 0), 0xFFFFFFu);
}

}  // namespace
}  // namespace tightfit
