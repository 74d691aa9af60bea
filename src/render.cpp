// SVG pictures of a scene, its cover and a path, and the HTML motion player built on them.
//
// Coordinates are written relative to the top-left corner of the fitted view, with y flipped (the scene
// has y up, SVG has y down).  Writing offsets instead of raw coordinates keeps %.6g at a relative
// precision of 1e-6 of the picture even for scenes far from the origin, and the fixed format makes the
// output byte-identical across runs and platforms.
#include "tightfit/render.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tightfit/validate.hpp"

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

/// Arc length (x, y and R theta) at each pose of the path: the measure the copies are spaced by and
/// the player's slider runs over.
std::vector<double> arc_lengths(std::span<const Pose> path, double radius) {
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const double dx = b.x - a.x, dy = b.y - a.y, dr = radius * (b.theta - a.theta);
    cum[i] = cum[i - 1] + std::sqrt(dx * dx + dy * dy + dr * dr);
  }
  return cum;
}

/// Poses at evenly spaced arc length along the path, interior positions only: the start and goal
/// copies are drawn separately.
std::vector<Pose> spaced_poses(std::span<const Pose> path, double radius, int copies) {
  std::vector<Pose> out;
  if (path.size() < 2 || copies <= 0) return out;
  const std::vector<double> cum = arc_lengths(path, radius);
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

/// The farthest any robot point moves along a segment is at most |dp| + R |dtheta|.
double motion_bound(const Pose& a, const Pose& b, double radius) {
  return std::hypot(b.x - a.x, b.y - a.y) + radius * std::abs(b.theta - a.theta);
}

/// Number of code points, for the text width estimate (a byte that is not UTF-8 counts as one).
std::size_t text_length(const std::string& text) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < text.size();) {
    unsigned cp = 0;
    const std::size_t len = utf8_sequence(text, i, cp);
    i += len == 0 ? 1 : len;
    ++n;
  }
  return n;
}

/// Sans-serif glyphs average about 0.55 em; the estimate only has to keep text inside its band.
constexpr double kEmWidth = 0.58;

/// A round length (1, 2 or 5 times a power of ten) no longer than `at_most`.
double nice_length(double at_most) {
  const double p = std::pow(10.0, std::floor(std::log10(at_most)));
  if (5.0 * p <= at_most) return 5.0 * p;
  if (2.0 * p <= at_most) return 2.0 * p;
  return p;
}

/// Robot vertices near obstacle edges and obstacle vertices near robot edges, for one placed robot.
void witness_points(const Polygon& robot, const Polygon& other, double threshold, std::vector<Vec2>& out) {
  const std::size_t n = robot.size(), m = other.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j)
      if (point_segment_distance(robot[i], other[j], other[(j + 1) % m]) < threshold) {
        out.push_back(robot[i]);
        break;
      }
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t i = 0; i < n; ++i)
      if (point_segment_distance(other[j], robot[i], robot[(i + 1) % n]) < threshold) {
        out.push_back(other[j]);
        break;
      }
}

bool boxes_near(const Box& a, const Box& b, double d) {
  return a.lo.x - d <= b.hi.x && b.lo.x - d <= a.hi.x && a.lo.y - d <= b.hi.y && b.lo.y - d <= a.hi.y;
}

/// What the SVG writer needs beyond RenderOptions: the player puts every layer in (hidden unless
/// chosen) and its moving robot last.
struct SvgExtras {
  bool all_layers = false;
  std::string before_end;
};

/// Where the bands are, in px and in scene units.
struct Layout {
  View view;
  double width_px = 900.0;
  double k = 1.0;         ///< scene units per px
  double header = 0.0;    ///< scene units above the scene
  double footer = 0.0;    ///< scene units below it
  double height_px() const { return width_px * (view.h + header + footer) / view.w; }
};

struct LegendItem {
  std::string swatch;  ///< SVG of a 18 x 10 px swatch at the origin, in px (scaled by the group)
  std::string label;
};

std::string layer_group(const char* id, bool shown) {
  return std::string("<g class=\"layer\" id=\"layer-") + id + "\"" + (shown ? "" : " style=\"display:none\"") + ">\n";
}

/// The legend's rows: items placed left to right, wrapped at the picture's width.  Returns the SVG
/// (in px, inside a group scaled to scene units by the caller) and the number of rows.
std::pair<std::string, int> legend_rows(const std::vector<LegendItem>& items, double width_px) {
  constexpr double pad = 10.0, font = 12.0, row = 20.0;
  std::string s;
  double x = pad;
  int rows = items.empty() ? 0 : 1;
  for (const LegendItem& it : items) {
    const double w = 18.0 + 6.0 + kEmWidth * font * static_cast<double>(text_length(it.label)) + 16.0;
    if (x > pad && x + w > width_px - pad) {
      x = pad;
      ++rows;
    }
    const double y = 8.0 + (rows - 1) * row;
    s += "<g transform=\"translate(" + num(x) + "," + num(y) + ")\">" + it.swatch + "<text x=\"24\" y=\"10\" font-size=\"" +
         num(font) + "\">" + escape_xml(it.label) + "</text></g>\n";
    x += w;
  }
  return {s, rows};
}

std::string swatch_fill(const char* fill, const char* opacity, const char* stroke) {
  return std::string("<rect x=\"0\" y=\"0\" width=\"18\" height=\"10\" fill=\"") + fill + "\" fill-opacity=\"" + opacity +
         "\" stroke=\"" + stroke + "\" stroke-width=\"1\"/>";
}
std::string swatch_line(const char* stroke, double width) {
  return std::string("<line x1=\"0\" y1=\"5\" x2=\"18\" y2=\"5\" stroke=\"") + stroke + "\" stroke-width=\"" + num(width) + "\"/>";
}

std::string svg_document(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                         const RenderOptions& options, const SvgExtras& extras) {
  Layout lay;
  lay.view = fit_view(scene, path);
  const View& view = lay.view;
  lay.width_px = options.width_px > 0.0 ? options.width_px : 900.0;
  lay.k = view.w / lay.width_px;
  // Stroke widths in scene units, relative to the picture, so that they look the same at any scale.
  const double unit = std::max(view.w, view.h) / 1000.0;
  const std::string thin = num(0.5 * unit), normal = num(1.5 * unit), bold = num(2.5 * unit);
  const double radius = scene.robot_radius();
  const double diameter = scene.robot_diameter();

  const bool cover_layer = cover != nullptr && (options.show_cover || extras.all_layers);
  const bool swept_layer = path.size() >= 2 && (options.show_swept || extras.all_layers);
  const bool contacts_layer = path.size() >= 2 && (options.show_contacts || extras.all_layers);
  const int copies = options.robot_copies == RenderOptions::auto_copies ? copies_for_path(scene, path)
                                                                        : std::max(options.robot_copies, 0);
  const std::vector<Pose> copy_poses = spaced_poses(path, radius, copies);

  // The dense layers first: the legend says how far they got.
  std::vector<Pose> dense;
  bool swept_stopped = false, contacts_stopped = false;
  double spacing = 0.0;
  if (swept_layer) {
    spacing = swept_spacing(scene, path);
    dense = dense_poses(scene, path, spacing);
    for (std::size_t i = 0; i < dense.size(); ++i)
      if ((i & 63) == 0 && options.termination.expired()) {
        dense.resize(i);
        swept_stopped = true;
        break;
      }
  }
  const double threshold = options.contact_fraction * diameter;
  std::vector<Vec2> contacts;
  if (contacts_layer) contacts = contact_points(scene, path, threshold, options.termination, &contacts_stopped);

  // The legend: one item per colour drawn.
  std::vector<LegendItem> legend;
  if (options.show_legend) {
    if (!scene.boundary.empty()) legend.push_back({swatch_line("black", 2.5), "boundary"});
    if (!scene.obstacles.empty()) legend.push_back({swatch_fill("#999999", "1", "#555555"), "obstacle"});
    legend.push_back({swatch_fill("#20c020", "0.5", "#108010"), "robot at the start"});
    legend.push_back({swatch_fill("#e02020", "0.5", "#a01010"), "robot at the goal"});
    if (!copy_poses.empty())
      legend.push_back({swatch_fill("white", "0", "#c08000"),
                        "robot along the path (" + std::to_string(copy_poses.size()) + " copies)"});
    if (path.size() >= 2) legend.push_back({swatch_line("#d02090", 2.0), "path of the robot's origin"});
    if (cover_layer) {
      legend.push_back({swatch_fill("#3060ff", "0.15", "#3060ff"), "cover region, vertical family"});
      legend.push_back({swatch_fill("#30c040", "0.15", "#30a040"), "cover region, horizontal family"});
    }
    if (swept_layer)
      legend.push_back({swatch_fill("#ff8c00", "0.35", "none"),
                        "swept area (union of " + std::to_string(dense.size()) + " copies, at most " + num(spacing) +
                            " apart" + (swept_stopped ? "; stopped" : "") + ")"});
    if (contacts_layer)
      legend.push_back({"<circle cx=\"9\" cy=\"5\" r=\"3\" fill=\"#ff0000\"/>",
                        "clearance < " + num(100.0 * options.contact_fraction) + " % of the robot's diameter (" +
                            num(threshold) + ")" + (contacts_stopped ? "; stopped" : "")});
    if (extras.all_layers) legend.push_back({swatch_fill("#1f4fff", "1", "#0a2a99"), "robot now (player)"});
  }
  const auto [legend_svg, legend_rows_n] = legend_rows(legend, lay.width_px);
  lay.header = 36.0 * lay.k;  // the title band, band_px below
  lay.footer = legend_rows_n > 0 ? (16.0 + 20.0 * legend_rows_n) * lay.k : 0.0;
  const double height_px = lay.height_px();

  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(lay.width_px) + "\" height=\"" + num(height_px) +
       "\" viewBox=\"0 " + num(-lay.header) + " " + num(view.w) + " " + num(view.h + lay.header + lay.footer) +
       "\" font-family=\"sans-serif\">\n";
  s += "<rect x=\"0\" y=\"" + num(-lay.header) + "\" width=\"" + num(view.w) + "\" height=\"" +
       num(view.h + lay.header + lay.footer) + "\" fill=\"white\"/>\n";
  if (cover_layer) {
    s += layer_group("cover", options.show_cover);
    for (const Region& r : cover->regions()) {
      const bool vertical = r.family == Region::Family::vertical;
      s += std::string("<polygon class=\"region-") + (vertical ? "vertical" : "horizontal") + "\" points=\"" +
           points(view, r.vertices) + "\" fill=\"" + (vertical ? "#3060ff" : "#30c040") +
           "\" fill-opacity=\"0.15\" stroke=\"" + (vertical ? "#3060ff" : "#30a040") + "\" stroke-width=\"" + thin +
           "\"/>\n";
    }
    s += "</g>\n";
  }
  if (swept_layer) {
    // One fill and the opacity on the group: overlapping copies show as their union, not darker.
    s += layer_group("swept", options.show_swept);
    s += "<g fill=\"#ff8c00\" opacity=\"0.35\">\n";
    for (const Pose& q : dense) s += "<polygon class=\"swept\" points=\"" + points(view, place(q, scene.robot)) + "\"/>\n";
    s += "</g>\n</g>\n";
  }
  if (!scene.boundary.empty()) {
    s += "<polygon class=\"boundary\" points=\"" + points(view, scene.boundary) +
         "\" fill=\"none\" stroke=\"black\" stroke-width=\"" + bold + "\"/>\n";
  }
  for (const Polygon& o : scene.obstacles) {
    s += "<polygon class=\"obstacle\" points=\"" + points(view, o) + "\" fill=\"#999999\" stroke=\"#555555\" stroke-width=\"" +
         thin + "\"/>\n";
  }
  s += layer_group("copies", true);
  for (const Pose& q : copy_poses) {
    s += "<polygon class=\"robot\" points=\"" + points(view, place(q, scene.robot)) +
         "\" fill=\"none\" stroke=\"#c08000\" stroke-width=\"" + thin + "\"/>\n";
  }
  s += "</g>\n";
  if (path.size() >= 2) {
    Polygon origin;
    for (const Pose& q : path) origin.push_back({q.x, q.y});
    s += layer_group("path", true);
    s += "<polyline class=\"path\" points=\"" + points(view, origin) + "\" fill=\"none\" stroke=\"#d02090\" stroke-width=\"" +
         normal + "\"/>\n";
    s += "</g>\n";
  }
  s += "<polygon class=\"start\" points=\"" + points(view, place(scene.start, scene.robot)) +
       "\" fill=\"#20c020\" fill-opacity=\"0.5\" stroke=\"#108010\" stroke-width=\"" + normal + "\"/>\n";
  s += "<polygon class=\"goal\" points=\"" + points(view, place(scene.goal, scene.robot)) +
       "\" fill=\"#e02020\" fill-opacity=\"0.5\" stroke=\"#a01010\" stroke-width=\"" + normal + "\"/>\n";
  if (contacts_layer) {
    s += layer_group("contacts", options.show_contacts);
    for (const Vec2& p : contacts)
      s += "<circle class=\"contact\" cx=\"" + num(p.x - view.x0) + "\" cy=\"" + num(view.y1 - p.y) + "\" r=\"" +
           num(2.5 * lay.k) + "\" fill=\"#ff0000\"/>\n";
    s += "</g>\n";
  }

  // The title band, drawn in px (a group scaled to scene units, as the legend): text sized in scene
  // units of a small scene is hinted badly by librsvg.  Title on the left, shrunk to the width the
  // scale bar leaves; scale bar on the right.
  constexpr double pad = 10.0, band_px = 36.0;
  double bar_px = 0.0;
  std::string band;
  if (options.show_scale_bar) {
    const double len = nice_length(view.w / 5.0);
    const std::string label = num(len) + (len == 1.0 ? " unit" : " units");
    const double x1 = lay.width_px - pad, x0 = x1 - len / lay.k, y = band_px / 2.0, tick = 5.0;
    band += "<g class=\"scale-bar\" stroke=\"black\" stroke-width=\"1.5\">";
    band += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(y) + "\"/>";
    band += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y - tick) + "\" x2=\"" + num(x0) + "\" y2=\"" + num(y + tick) + "\"/>";
    band += "<line x1=\"" + num(x1) + "\" y1=\"" + num(y - tick) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(y + tick) + "\"/>";
    band += "</g>\n<text x=\"" + num(x0 - 6.0) + "\" y=\"" + num(y + 4.0) + "\" text-anchor=\"end\" font-size=\"12\">" + label +
            "</text>\n";
    bar_px = (x1 - x0) + 6.0 + kEmWidth * 12.0 * static_cast<double>(label.size()) + 12.0;
  }
  if (!options.title.empty()) {
    const double avail_px = std::max(lay.width_px - 2.0 * pad - bar_px, 20.0);
    const double n = static_cast<double>(std::max<std::size_t>(text_length(options.title), 1));
    const double font_px = std::clamp(avail_px / (kEmWidth * n), 4.0, 16.0);
    band += "<text class=\"title\" x=\"" + num(pad) + "\" y=\"" + num(band_px / 2.0 + 0.35 * font_px) + "\" font-size=\"" +
            num(font_px) + "\">" + escape_xml(options.title) + "</text>\n";
  }
  if (!band.empty())
    s += "<g class=\"title-band\" transform=\"translate(0," + num(-lay.header) + ") scale(" + num(lay.k) + ")\">\n" + band + "</g>\n";
  if (!legend_svg.empty()) {
    s += "<g class=\"legend\" transform=\"translate(0," + num(view.h) + ") scale(" + num(lay.k) + ")\">\n" + legend_svg +
         "</g>\n";
  }
  s += extras.before_end;
  s += "</svg>\n";
  return s;
}

}  // namespace

std::string set_layers(const std::string& list, RenderOptions& options) {
  bool cover = false, swept = false, contacts = false;
  std::size_t i = 0;
  while (i <= list.size()) {
    const std::size_t comma = std::min(list.find(',', i), list.size());
    const std::string name = list.substr(i, comma - i);
    if (name == "cover") cover = true;
    else if (name == "swept") swept = true;
    else if (name == "contacts") contacts = true;
    else if (!(name == "none" || name.empty()))
      return "unknown layer \"" + name + "\" (known: cover, swept, contacts, none)";
    i = comma + 1;
  }
  options.show_cover = cover;
  options.show_swept = swept;
  options.show_contacts = contacts;
  return "";
}

int copies_for_path(const Scene& scene, std::span<const Pose> path) {
  if (path.size() < 2) return 0;
  const double d = scene.robot_diameter();
  if (!(d > 0.0)) return 0;
  const double length = arc_lengths(path, scene.robot_radius()).back();
  const double n = std::round(length / d) - 1.0;
  return static_cast<int>(std::clamp(n, 0.0, static_cast<double>(RenderOptions::max_auto_copies)));
}

double swept_spacing(const Scene& scene, std::span<const Pose> path) {
  const double radius = scene.robot_radius();
  double motion = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) motion += motion_bound(path[i - 1], path[i], radius);
  const double d = scene.robot_diameter() > 0.0 ? scene.robot_diameter() : 1.0;
  return std::max(d / 50.0, motion / 4000.0);
}

std::vector<Pose> dense_poses(const Scene& scene, std::span<const Pose> path, double spacing) {
  std::vector<Pose> out;
  if (path.empty()) return out;
  const double radius = scene.robot_radius();
  out.push_back(path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double m = motion_bound(path[i - 1], path[i], radius);
    const double steps = std::ceil(m / spacing);
    const long n = std::isfinite(steps) ? std::max(1L, static_cast<long>(steps)) : 1L;
    for (long k = 1; k < n; ++k) out.push_back(interpolate(path[i - 1], path[i], static_cast<double>(k) / static_cast<double>(n)));
    out.push_back(path[i]);
  }
  return out;
}

std::vector<ClearanceSample> clearance_samples(const Scene& scene, std::span<const Pose> path,
                                               const Termination& termination) {
  std::vector<ClearanceSample> out;
  if (path.empty()) return out;
  const double radius = scene.robot_radius();
  const double spacing = swept_spacing(scene, path);
  const std::vector<double> cum = arc_lengths(path, radius);
  const PoseChecker checker(scene);
  auto add = [&](const Pose& q, double arc) {
    const PoseCheck pc = checker.check(q);
    out.push_back({q, arc, pc.collision ? 0.0 : pc.clearance});
  };
  add(path[0], 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double steps = std::ceil(motion_bound(path[i - 1], path[i], radius) / spacing);
    const long n = std::isfinite(steps) ? std::max(1L, static_cast<long>(steps)) : 1L;
    for (long k = 1; k <= n; ++k) {
      if (termination.expired()) return out;
      const double t = static_cast<double>(k) / static_cast<double>(n);
      add(k == n ? path[i] : interpolate(path[i - 1], path[i], t), cum[i - 1] + t * (cum[i] - cum[i - 1]));
    }
  }
  return out;
}

std::vector<Vec2> contact_points(const Scene& scene, std::span<const Pose> path, double threshold,
                                 const Termination& termination, bool* stopped) {
  constexpr std::size_t kMaxPoints = 4000;
  std::vector<Vec2> out;
  if (stopped != nullptr) *stopped = false;
  if (path.empty() || !(threshold > 0.0)) return out;
  const PoseChecker checker(scene);
  std::vector<Box> boxes;
  for (const Polygon& o : scene.obstacles) boxes.push_back(bounding_box(o));
  const double cell = threshold / 2.0;
  std::set<std::pair<long long, long long>> seen;
  std::vector<Vec2> found;
  for (const Pose& q : dense_poses(scene, path, swept_spacing(scene, path))) {
    if (termination.expired()) {
      if (stopped != nullptr) *stopped = true;
      break;
    }
    const PoseCheck pc = checker.check(q, threshold);
    if (!(pc.clearance < threshold) && !pc.collision) continue;
    const Polygon robot = place(q, scene.robot);
    const Box rb = bounding_box(robot);
    found.clear();
    for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
      if (boxes_near(rb, boxes[i], threshold)) witness_points(robot, scene.obstacles[i], threshold, found);
    if (!scene.boundary.empty()) witness_points(robot, scene.boundary, threshold, found);
    for (const Vec2& p : found) {
      const auto key = std::make_pair(static_cast<long long>(std::floor(p.x / cell)), static_cast<long long>(std::floor(p.y / cell)));
      if (!seen.insert(key).second) continue;
      out.push_back(p);
      if (out.size() >= kMaxPoints) return out;
    }
  }
  return out;
}

std::string render_svg(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                       const RenderOptions& options) {
  return svg_document(scene, cover, path, options, SvgExtras{});
}

namespace {

/// JSON inside a <script> element: "</" would end the element, so it is written "<\/" (the same
/// string to JSON.parse).  Infinite and NaN numbers are null.
std::string script_json(const nlohmann::json& j) {
  const std::string text = j.dump();
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

/// The player's script: reads #player-data, moves #player-robot.  Plain ES2017, no libraries.
constexpr const char* kPlayerScript = R"JS(
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("player-data").textContent);
  const robot = document.getElementById("player-robot");
  const slider = document.getElementById("slider");
  const play = document.getElementById("play");
  const speed = document.getElementById("speed");
  const readout = document.getElementById("readout");
  const cum = D.arc, poses = D.poses, total = cum.length ? cum[cum.length - 1] : 0;
  const steps = Number(slider.max);
  let s = 0, playing = false, last = null;
  function segmentAt(a) {  // the last pose index i with cum[i] <= a
    let lo = 0, hi = cum.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (cum[mid] <= a) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function poseAt(a) {
    if (poses.length === 0) return null;
    const i = Math.min(segmentAt(a), poses.length - 1);
    if (i + 1 >= poses.length) return { q: poses[i], i: i };
    const len = cum[i + 1] - cum[i], t = len > 0 ? Math.min(Math.max((a - cum[i]) / len, 0), 1) : 0;
    const p = poses[i], r = poses[i + 1];
    return { q: [p[0] + t * (r[0] - p[0]), p[1] + t * (r[1] - p[1]), p[2] + t * (r[2] - p[2])], i: i };
  }
  function clearanceAt(a) {
    const c = D.clearance;
    if (c.length === 0) return null;
    let lo = 0, hi = c.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (c[mid][0] <= a) lo = mid; else hi = mid - 1; }
    if (lo + 1 < c.length && Math.abs(c[lo + 1][0] - a) < Math.abs(c[lo][0] - a)) ++lo;
    return c[lo][1];
  }
  function fmt(v) { return v === null ? "none within reach" : Number(v).toPrecision(4); }
  function draw() {
    const at = poseAt(s);
    if (at === null) { readout.textContent = "no path"; return; }
    const q = at.q, c = Math.cos(q[2]), sn = Math.sin(q[2]);
    robot.setAttribute("points", D.robot.map(function (v) {
      const x = c * v[0] - sn * v[1] + q[0], y = sn * v[0] + c * v[1] + q[1];
      return (x - D.x0).toFixed(6) + "," + (D.y1 - y).toFixed(6);
    }).join(" "));
    const cl = clearanceAt(s);
    readout.textContent = "pose " + at.i + " of " + (poses.length - 1) + " (arc " + s.toFixed(4) + " of " + total.toFixed(4) +
      ")   x " + q[0].toFixed(4) + "   y " + q[1].toFixed(4) + "   theta " + q[2].toFixed(4) + " rad   clearance " + fmt(cl) +
      (cl !== null && D.diameter > 0 ? " (" + (100 * cl / D.diameter).toFixed(2) + " % of the robot's diameter)" : "");
    slider.value = String(total > 0 ? Math.round(steps * s / total) : 0);
  }
  function setPlaying(on) {
    playing = on && total > 0; last = null;
    play.textContent = playing ? "Pause" : "Play";
    if (playing) requestAnimationFrame(tick);
  }
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      s += (now - last) / 1000 * Number(speed.value) * total / D.seconds_at_1x;
      if (s >= total) { s = total; draw(); setPlaying(false); return; }
    }
    last = now; draw(); requestAnimationFrame(tick);
  }
  function fromFragment() {
    const h = window.location.hash.replace(/^#/, "");
    for (const part of h.split("&")) {
      const kv = part.split("="), v = Number(kv[1]);
      if (kv.length !== 2 || !isFinite(v)) continue;
      if (kv[0] === "t") s = Math.min(Math.max(v, 0), 1) * total;
      if (kv[0] === "pose" && poses.length) s = cum[Math.min(Math.max(Math.round(v), 0), poses.length - 1)];
    }
  }
  slider.addEventListener("input", function () { setPlaying(false); s = total * Number(slider.value) / steps; draw(); });
  play.addEventListener("click", function () { if (!playing && s >= total) s = 0; setPlaying(!playing); });
  for (const box of document.querySelectorAll("input[data-layer]")) {
    const layer = document.getElementById("layer-" + box.dataset.layer);
    const apply = function () { if (layer) layer.style.display = box.checked ? "" : "none"; };
    box.addEventListener("change", apply); apply();
  }
  window.addEventListener("hashchange", function () { setPlaying(false); fromFragment(); draw(); });
  fromFragment(); draw();
})();
)JS";

}  // namespace

std::string render_html(const Scene& scene, const FreeSpaceCover* cover, std::span<const Pose> path,
                        const RenderOptions& options) {
  const View view = fit_view(scene, path);
  SvgExtras extras;
  extras.all_layers = true;
  extras.before_end = "<polygon id=\"player-robot\" points=\"\" fill=\"#1f4fff\" stroke=\"#0a2a99\" stroke-width=\"" +
                      num(1.5 * std::max(view.w, view.h) / 1000.0) + "\"/>\n";
  const std::string svg = svg_document(scene, cover, path, options, extras);

  nlohmann::json data;
  data["x0"] = view.x0;
  data["y1"] = view.y1;
  data["diameter"] = scene.robot_diameter();
  data["seconds_at_1x"] = 10.0;
  data["robot"] = nlohmann::json::array();
  for (const Vec2& v : scene.robot) data["robot"].push_back({v.x, v.y});
  data["poses"] = nlohmann::json::array();
  for (const Pose& q : path) data["poses"].push_back({q.x, q.y, q.theta});
  data["arc"] = arc_lengths(path, scene.robot_radius());
  data["clearance"] = nlohmann::json::array();
  for (const ClearanceSample& c : clearance_samples(scene, path, options.termination)) {
    if (std::isfinite(c.clearance)) data["clearance"].push_back({c.arc, c.clearance});
    else data["clearance"].push_back({c.arc, nullptr});
  }

  const auto layer_box = [&](const char* id, const char* label, bool shown) {
    return std::string("<label><input type=\"checkbox\" data-layer=\"") + id + "\"" + (shown ? " checked" : "") + "> " +
           label + "</label>\n";
  };
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
       escape_xml(options.title.empty() ? std::string("tightfit player") : options.title) + "</title>\n";
  h += "<style>\nbody{margin:0;font:14px sans-serif;background:#fff;color:#000}\nsvg{display:block}\n"
       "#controls{display:flex;flex-wrap:wrap;gap:10px;align-items:center;padding:8px 10px;box-sizing:border-box;width:" +
       num(options.width_px > 0.0 ? options.width_px : 900.0) +
       "px}\n#slider{flex:1 1 300px}\n#readout{padding:0 10px 8px;font-family:monospace;white-space:pre-wrap}\n</style>\n";
  h += "</head>\n<body>\n" + svg;
  h += "<div id=\"controls\">\n<button id=\"play\" type=\"button\">Play</button>\n"
       "<input id=\"slider\" type=\"range\" min=\"0\" max=\"10000\" step=\"1\" value=\"0\" aria-label=\"position on the path\">\n"
       "<label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option>"
       "<option value=\"1\" selected>1x</option><option value=\"2\">2x</option><option value=\"4\">4x</option></select></label>\n";
  if (cover != nullptr) h += layer_box("cover", "cover", options.show_cover);
  if (path.size() >= 2) {
    h += layer_box("swept", "swept area", options.show_swept);
    h += layer_box("contacts", "contacts", options.show_contacts);
    h += layer_box("copies", "robot copies", true);
    h += layer_box("path", "path", true);
  }
  h += "</div>\n<div id=\"readout\"></div>\n";
  h += "<script type=\"application/json\" id=\"player-data\">" + script_json(data) + "</script>\n";
  h += std::string("<script>") + kPlayerScript + "</script>\n</body>\n</html>\n";
  return h;
}

}  // namespace tightfit
