// SVG pictures of a scene, its cover and a path.
//
// Coordinates are written relative to the top-left corner of the fitted view, with y flipped (the scene
// has y up, SVG has y down).  Writing offsets instead of raw coordinates keeps %.6g at a relative
// precision of 1e-6 of the picture even for scenes far from the origin, and the fixed format makes the
// output byte-identical across runs and platforms.
#include "tightfit/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace tightfit {

namespace {

struct View {
  double x0 = 0.0, y1 = 0.0;  // scene coordinates of the top-left corner
  double w = 1.0, h = 1.0;
};

std::string num(double v) {
  if (v == 0.0) v = 0.0;  // no "-0" in the output
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string points(const View& view, const Polygon& poly) {
  std::string s;
  for (const Vec2& p : poly) {
    if (!s.empty()) s += ' ';
    s += num(p.x - view.x0);
    s += ',';
    s += num(view.y1 - p.y);
  }
  return s;
}

/// Length of the well-formed UTF-8 sequence at s[i] and its code point, or 0 when it is not one.
std::size_t utf8_sequence(const std::string& s, std::size_t i, unsigned& cp) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned c = byte(i);
  std::size_t len = 0;
  if (c < 0x80) { cp = c; return 1; }
  if (c >= 0xC2 && c <= 0xDF) { len = 2; cp = c & 0x1F; }
  else if (c >= 0xE0 && c <= 0xEF) { len = 3; cp = c & 0x0F; }
  else if (c >= 0xF0 && c <= 0xF4) { len = 4; cp = c & 0x07; }
  else return 0;
  if (i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return len;
}

/// Whether XML 1.0 allows the character (its production Char): a scene's name may hold any JSON string,
/// control characters included, and the title may come from a file name that is not UTF-8 at all.
bool xml_char(unsigned cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) || (cp >= 0xE000 && cp <= 0xFFFD) ||
         (cp >= 0x10000 && cp <= 0x10FFFF);
}

/// Text for an XML text node or attribute: markup characters escaped, and every character XML 1.0
/// does not allow (a control character, U+FFFE, U+FFFF, a byte that is not UTF-8) replaced by U+FFFD.
std::string escape_xml(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    unsigned cp = 0;
    const std::size_t len = utf8_sequence(text, i, cp);
    if (len == 0 || !xml_char(cp)) {
      out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
      i += len == 0 ? 1 : len;
      continue;
    }
    switch (text[i]) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out.append(text, i, len);
    }
    i += len;
  }
  return out;
}

/// The view: the boundary's box (or everything drawn, without a boundary) plus a margin.
View fit_view(const Scene& scene, std::span<const Pose> path) {
  Box box = bounding_box(scene.boundary);
  if (box.empty()) {
    for (const Polygon& o : scene.obstacles)
      for (const Vec2& p : o) box.add(p);
    for (const Pose& q : {scene.start, scene.goal})
      for (const Vec2& p : place(q, scene.robot)) box.add(p);
    for (const Pose& q : path) box.add({q.x, q.y});
  }
  if (box.empty()) box.add({0.0, 0.0});
  double w = box.hi.x - box.lo.x, h = box.hi.y - box.lo.y;
  const double size = std::max({w, h, 1e-9});
  const double margin = 0.03 * size;
  View view;
  view.x0 = box.lo.x - margin;
  view.y1 = box.hi.y + margin;
  view.w = std::max(w, 1e-3 * size) + 2.0 * margin;
  view.h = std::max(h, 1e-3 * size) + 2.0 * margin;
  return view;
}

/// Poses at evenly spaced arc length (x, y and R theta) along the path, interior positions only: the
/// start and goal copies are drawn separately.
std::vector<Pose> spaced_poses(std::span<const Pose> path, double radius, int copies) {
  std::vector<Pose> out;
  if (path.size() < 2 || copies <= 0) return out;
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const double dx = b.x - a.x, dy = b.y - a.y, dr = radius * (b.theta - a.theta);
    cum[i] = cum[i - 1] + std::sqrt(dx * dx + dy * dy + dr * dr);
  }
  const double total = cum.back();
  std::size_t seg = 1;
  for (int k = 0; k < copies; ++k) {
    const double s = total * (k + 1) / (copies + 1);
    while (seg + 1 < path.size() && cum[seg] < s) ++seg;
    const double len = cum[seg] - cum[seg - 1];
    const double t = len > 0.0 ? std::clamp((s - cum[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(interpolate(path[seg - 1], path[seg], t));
  }
  return out;
}

}  // namespace

std::string render_svg(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                       const RenderOptions& options) {
  const View view = fit_view(scene, path);
  const double width_px = options.width_px > 0.0 ? options.width_px : 900.0;
  const double height_px = width_px * view.h / view.w;
  // Stroke widths in scene units, relative to the picture, so that they look the same at any scale.
  const double unit = std::max(view.w, view.h) / 1000.0;
  const std::string thin = num(0.5 * unit), normal = num(1.5 * unit), bold = num(2.5 * unit);

  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width_px) + "\" height=\"" + num(height_px) +
       "\" viewBox=\"0 0 " + num(view.w) + " " + num(view.h) + "\">\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + num(view.w) + "\" height=\"" + num(view.h) + "\" fill=\"white\"/>\n";
  if (options.show_cover && cover != nullptr) {
    for (const Region& r : cover->regions()) {
      const bool vertical = r.family == Region::Family::vertical;
      s += std::string("<polygon class=\"region-") + (vertical ? "vertical" : "horizontal") + "\" points=\"" +
           points(view, r.vertices) + "\" fill=\"" + (vertical ? "#3060ff" : "#30c040") +
           "\" fill-opacity=\"0.15\" stroke=\"" + (vertical ? "#3060ff" : "#30a040") + "\" stroke-width=\"" + thin +
           "\"/>\n";
    }
  }
  if (!scene.boundary.empty()) {
    s += "<polygon class=\"boundary\" points=\"" + points(view, scene.boundary) +
         "\" fill=\"none\" stroke=\"black\" stroke-width=\"" + bold + "\"/>\n";
  }
  for (const Polygon& o : scene.obstacles) {
    s += "<polygon class=\"obstacle\" points=\"" + points(view, o) + "\" fill=\"#999999\" stroke=\"#555555\" stroke-width=\"" +
         thin + "\"/>\n";
  }
  for (const Pose& q : spaced_poses(path, scene.robot_radius(), options.robot_copies)) {
    s += "<polygon class=\"robot\" points=\"" + points(view, place(q, scene.robot)) +
         "\" fill=\"none\" stroke=\"#c08000\" stroke-width=\"" + thin + "\"/>\n";
  }
  if (path.size() >= 2) {
    Polygon origin;
    for (const Pose& q : path) origin.push_back({q.x, q.y});
    s += "<polyline class=\"path\" points=\"" + points(view, origin) + "\" fill=\"none\" stroke=\"#d02090\" stroke-width=\"" +
         normal + "\"/>\n";
  }
  s += "<polygon class=\"start\" points=\"" + points(view, place(scene.start, scene.robot)) +
       "\" fill=\"#20c020\" fill-opacity=\"0.5\" stroke=\"#108010\" stroke-width=\"" + normal + "\"/>\n";
  s += "<polygon class=\"goal\" points=\"" + points(view, place(scene.goal, scene.robot)) +
       "\" fill=\"#e02020\" fill-opacity=\"0.5\" stroke=\"#a01010\" stroke-width=\"" + normal + "\"/>\n";
  if (!options.title.empty()) {
    s += "<text x=\"" + num(12.0 * unit) + "\" y=\"" + num(30.0 * unit) + "\" font-family=\"sans-serif\" font-size=\"" +
         num(24.0 * unit) + "\">" + escape_xml(options.title) + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace tightfit
