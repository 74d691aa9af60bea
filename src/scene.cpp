// Scene loading: JSON text checks (size, UTF-8, nesting, duplicate keys), field validation with
// one-line messages naming the JSON path, and polygon normalization.
#include "tightfit/scene.hpp"

#include "detail/scene_input.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <utility>
#include <vector>

namespace tightfit {

using nlohmann::json;

// ---- helpers shared with path.cpp and the importer (declared in detail/scene_input.hpp) ---------
namespace detail {

/// Shortest "%.*g" representation that reads back as the same double.
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  for (int p = 6; p <= 17; ++p) {  // %g-like, longer only when needed
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

/// A short, one-line description of a JSON value for error messages (never recursive).
std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array of " + std::to_string(v.size());
    case json::value_t::null: return "null";
    default: break;
  }
  std::string s = v.dump(-1, ' ', true, json::error_handler_t::replace);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

/// A finite number at `path`; throws SceneError otherwise.
double get_number(const json& v, const std::string& path) {
  if (!v.is_number()) throw SceneError(path + ": expected a number, got " + describe(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw SceneError(path + ": not a finite number");
  return d;
}

namespace {

std::string key_path(const std::string& parent, const std::string& key) {
  bool ident = !key.empty() && !(key[0] >= '0' && key[0] <= '9');
  for (char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) ident = false;
  }
  if (ident) return parent + "." + key;
  std::string quoted = json(key).dump(-1, ' ', true, json::error_handler_t::replace);
  if (quoted.size() > 40) quoted = quoted.substr(0, 37) + "...\"";
  return parent + "[" + quoted + "]";
}

/// Byte offset of the first invalid UTF-8 sequence, or npos.
std::size_t find_invalid_utf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = p[i];
    if (c < 0x80) { ++i; continue; }
    std::size_t len;
    unsigned cp;
    if (c >= 0xC2 && c <= 0xDF) { len = 2; cp = c & 0x1F; }
    else if (c >= 0xE0 && c <= 0xEF) { len = 3; cp = c & 0x0F; }
    else if (c >= 0xF0 && c <= 0xF4) { len = 4; cp = c & 0x07; }
    else return i;
    if (i + len > n) return i;
    for (std::size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return i;
    i += len;
  }
  return std::string_view::npos;
}

constexpr int max_nesting_depth = 64;

/// A SAX pass before the DOM is built: rejects duplicate keys and deep nesting, and turns parse
/// errors into one-line messages naming the JSON path where they happened.
class CheckingSax : public nlohmann::json_sax<json> {
 public:
  CheckingSax(std::string root, std::string_view text) : root_(std::move(root)), text_(text) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) throw SceneError(path_of(frames_.size() - 1) + ": duplicate key " + quote(k));
    f.key = k;
    f.key_waits = true;
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    if (ex.id == 406) {  // number overflow, e.g. 1e400
      std::string tok = last_token;
      if (tok.size() > 40) tok = tok.substr(0, 37) + "...";
      throw SceneError(child_path() + ": not a finite number (" + tok + ")");
    }
    std::string msg = ex.what();
    const std::size_t close_bracket = msg.find("] ");
    if (msg.rfind("[json.exception.", 0) == 0 && close_bracket != std::string::npos)
      msg = msg.substr(close_bracket + 2);
    for (char& c : msg)
      if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (msg.size() > 300) msg = msg.substr(0, 297) + "...";
    // Name where the parser stopped: the value it was reading (scene.start[0]), as for every other
    // error, with a hint when the word there is another language's spelling of a JSON value.
    // `position` counts the bytes read, the offending one included; the word being read began
    // `read` bytes before it.
    const std::size_t cut = last_token.find_last_of("[{,: \t\r\n");
    const std::size_t read = std::max<std::size_t>(1, last_token.size() - (cut == std::string::npos ? 0 : cut + 1));
    if (complete_ && frames_.empty()) {
      // Garbage after a complete value: name the offset of the word the parser stopped in.
      // The parser has read that token (a word, a number, a string or one character): back to its start.
      std::size_t at = std::min(position > 0 ? position - 1 : 0, text_.size() > 0 ? text_.size() - 1 : 0);
      auto word_char = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
      };
      if (at < text_.size() && text_[at] == '"' && at > 0) {
        do --at;
        while (at > 0 && !(text_[at] == '"' && text_[at - 1] != '\\'));
      } else {
        while (at > 0 && word_char(text_[at - 1]) && at < text_.size() && word_char(text_[at])) --at;
      }
      throw SceneError(root_ + ": text after the JSON value at offset " + std::to_string(at));
    }
    const std::string hint = literal_hint(word_at(position >= read ? position - read : 0));
    throw SceneError(child_path() + ": not JSON" + (hint.empty() ? "" : " (" + hint + ")") + ": " + msg + " (byte " +
                     std::to_string(position) + ")");
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t count = 0;  // elements seen (arrays)
    std::string key;        // last key (objects)
    bool key_waits = false; // the last key's value is not read yet (objects)
    std::set<std::string> keys;
  };

  /// The word of the text starting at byte `start`: letters, digits and a leading sign.
  std::string word_at(std::size_t start) const {
    std::size_t end = std::min(start, text_.size());
    if (end < text_.size() && (text_[end] == '-' || text_[end] == '+')) ++end;
    while (end < text_.size() && end - start < 40 && std::isalnum(static_cast<unsigned char>(text_[end]))) ++end;
    return std::string(text_.substr(std::min(start, text_.size()), end - std::min(start, text_.size())));
  }
  /// A hint for a whole word that another language writes where JSON has a literal of its own (or
  /// none): NaN and Infinity, Python's None, True and False, null and nil in other cases.  Only the
  /// whole word counts: "None" is not "NaN" because both begin with N.
  static std::string literal_hint(std::string word) {
    if (!word.empty() && (word.front() == '-' || word.front() == '+')) word.erase(0, 1);
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (word == "nan" || word == "inf" || word == "infinity") return "NaN and Infinity are not JSON numbers";
    if (word == "null" || word == "none" || word == "nil") return "JSON's null is written null, in lower case";
    if (word == "true" || word == "false") return "JSON's true and false are written in lower case";
    return "";
  }
  static std::string quote(const std::string& k) {
    std::string q = json(k).dump(-1, ' ', true, json::error_handler_t::replace);
    if (q.size() > 60) q = q.substr(0, 57) + "...\"";
    return q;
  }
  /// Path of the container at frames_[level].
  std::string path_of(std::size_t level) const {
    std::string p = root_;
    for (std::size_t i = 0; i < level; ++i) {
      const Frame& f = frames_[i];
      if (f.array) p += "[" + std::to_string(f.count - 1) + "]";
      else p = key_path(p, f.key);
    }
    return p;
  }
  /// Path of the value being read now (the next child of the innermost container).
  std::string child_path() const {
    if (frames_.empty()) return root_;
    const Frame& f = frames_.back();
    const std::string p = path_of(frames_.size() - 1);
    if (f.array) return p + "[" + std::to_string(f.count) + "]";
    if (f.key_waits) return key_path(p, f.key);
    return f.key.empty() ? p : p + " (after key " + quote(f.key) + ")";
  }
  bool value(bool scalar = true) {
    if (frames_.empty() && scalar) complete_ = true;
    if (!frames_.empty()) {
      if (frames_.back().array) ++frames_.back().count;
      frames_.back().key_waits = false;
    }
    return true;
  }
  bool open(bool array) {
    if (frames_.size() >= static_cast<std::size_t>(max_nesting_depth))
      throw SceneError(child_path() + ": nested deeper than " + std::to_string(max_nesting_depth) +
                       " levels");
    value(false);
    frames_.push_back(Frame{array, 0, {}, false, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    if (frames_.empty()) complete_ = true;
    return true;
  }

  std::string root_;
  std::string_view text_;
  std::vector<Frame> frames_;
  bool complete_ = false;  ///< the top-level value has been read
};

}  // namespace

/// Parses JSON text after the checks every input file gets: size limit, UTF-8, nesting depth,
/// duplicate keys, syntax, overflowing numbers.  `root` names the document in messages.
json parse_json_checked(std::string_view text, const std::string& root) {
  if (text.size() > SceneLimits::max_file_bytes)
    throw SceneError(root + ": " + std::to_string(text.size()) + " bytes exceed the size limit " +
                     std::to_string(SceneLimits::max_file_bytes));
  std::size_t ws = 0;
  while (ws < text.size() && (text[ws] == ' ' || text[ws] == '\n' || text[ws] == '\r' || text[ws] == '\t')) ++ws;
  if (ws == text.size()) throw SceneError(root + ": empty");
  if (const std::size_t bad = find_invalid_utf8(text); bad != std::string_view::npos)
    throw SceneError(root + ": invalid UTF-8 at byte " + std::to_string(bad));
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{...}\0garbage" would pass; JSON
  // text has no NUL byte (not even inside a string, where it must be written \u0000).
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw SceneError(root + ": a NUL byte at offset " + std::to_string(nul) + " (JSON text has none)");
  CheckingSax sax(root, text);
  if (!json::sax_parse(text, &sax)) throw SceneError(root + ": not JSON");
  // The document is built into a value of ours, not by json::parse: if memory runs out half-way,
  // json::parse's unwinding destroys the partial document with nlohmann's destructor, which allocates
  // (its flattening stack) and so, out of memory, throws through a noexcept function: std::terminate,
  // exit 134.  dismantle() takes it apart without allocating, and the std::bad_alloc goes on.
  json document;
  try {
    nlohmann::detail::json_sax_dom_parser<json> builder(document, true);
    if (!json::sax_parse(text, &builder)) throw SceneError(root + ": not JSON");
  } catch (const json::exception& e) {  // not expected after the checking pass
    dismantle(document);
    throw SceneError(root + ": not JSON: " + e.what());
  } catch (...) {
    dismantle(document);
    throw;
  }
  return document;
}

void dismantle(json& j) noexcept {
  // Leaves first, so that every value nlohmann's destructor sees is a scalar or an empty container
  // (for which it allocates nothing).  Recursion depth: the nesting, at most max_nesting_depth for a
  // document parse_json_checked built.
  if (j.is_array()) {
    auto& a = j.get_ref<json::array_t&>();
    while (!a.empty()) {
      dismantle(a.back());
      a.pop_back();
    }
  } else if (j.is_object()) {
    auto& o = j.get_ref<json::object_t&>();
    for (auto& item : o) dismantle(item.second);
    o.clear();
  }
}

void check_input_file(const std::string& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) throw SceneError(file + ": cannot read: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw SceneError(file + ": cannot read: is a directory");
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > SceneLimits::max_file_bytes)
    throw SceneError(file + ": " + std::to_string(st.st_size) + " bytes exceed the size limit " +
                     std::to_string(SceneLimits::max_file_bytes));
}

std::string read_text_file(const std::string& file) {
  check_input_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file + ": cannot read: " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > SceneLimits::max_file_bytes)
      throw SceneError(file + ": more than " + std::to_string(SceneLimits::max_file_bytes) +
                       " bytes exceed the size limit");
  }
  if (in.bad()) throw SceneError(file + ": cannot read: I/O error");
  if (text.empty()) throw SceneError(file + ": empty file");
  return text;
}

}  // namespace detail

// ---- polygons -----------------------------------------------------------------------------------
namespace {

using detail::describe;
using detail::format_number;
using detail::get_number;

double get_coordinate(const json& v, const std::string& path) {
  const double d = get_number(v, path);
  if (std::fabs(d) > SceneLimits::max_abs_coordinate)
    throw SceneError(path + ": |" + format_number(d) + "| exceeds the coordinate limit " +
                     format_number(SceneLimits::max_abs_coordinate));
  return d;
}

Pose parse_pose(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw SceneError(path + ": expected [x, y, theta], got " + describe(j));
  Pose q;
  q.x = get_coordinate(j[0], path + "[0]");
  q.y = get_coordinate(j[1], path + "[1]");
  q.theta = get_number(j[2], path + "[2]");
  if (std::fabs(q.theta) > SceneLimits::max_abs_theta)
    throw SceneError(path + "[2]: |" + format_number(q.theta) + "| exceeds the theta limit " +
                     format_number(SceneLimits::max_abs_theta));
  return q;
}

struct Edge {
  Vec2 a, b;
  int index;  // input index of the edge's first vertex
  double xlo, xhi, ylo, yhi;
};

/// Rejects self-intersecting or self-touching rings.  `ring` has no duplicate consecutive vertices;
/// `orig[i]` is the input index of ring[i] (edge i of the message = input edge orig[i]).
void check_simple(const Polygon& ring, const std::vector<int>& orig, const std::string& path) {
  const std::size_t m = ring.size();
  // adjacent edges doubling back on each other
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % m], c = ring[(i + 2) % m];
    if (orient2d(a, b, c) == 0 && dot(b - a, c - b) < 0)
      throw SceneError(path + ": self-touching (edge " + std::to_string(orig[(i + 1) % m]) +
                       " doubles back along edge " + std::to_string(orig[i]) + ")");
  }
  if (m < 4) return;
  std::vector<Edge> edges(m);
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % m];
    edges[i] = {a, b, static_cast<int>(i), std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y),
                std::max(a.y, b.y)};
  }
  std::vector<std::size_t> order(m);
  for (std::size_t i = 0; i < m; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return edges[p].xlo < edges[q].xlo; });
  // sweep in x: only edges whose x ranges overlap are tested
  std::pair<int, int> worst{-1, -1};
  bool proper = false;
  for (std::size_t s = 0; s < m; ++s) {
    const Edge& e = edges[order[s]];
    for (std::size_t t = s + 1; t < m && edges[order[t]].xlo <= e.xhi; ++t) {
      const Edge& f = edges[order[t]];
      if (f.ylo > e.yhi || e.ylo > f.yhi) continue;
      const std::size_t i = static_cast<std::size_t>(std::min(e.index, f.index));
      const std::size_t j = static_cast<std::size_t>(std::max(e.index, f.index));
      if (j == i + 1 || (i == 0 && j == m - 1)) continue;  // adjacent: share a vertex
      if (!segments_intersect(e.a, e.b, f.a, f.b)) continue;
      const std::pair<int, int> pr{orig[i], orig[j]};
      if (worst.first < 0 || pr < worst) {
        worst = pr;
        proper = segments_cross_properly(e.a, e.b, f.a, f.b);
      }
    }
  }
  if (worst.first >= 0)
    throw SceneError(path + (proper ? ": self-intersecting (edge " : ": self-touching (edge ") +
                     std::to_string(worst.first) + (proper ? " crosses edge " : " touches edge ") +
                     std::to_string(worst.second) + ")");
}

/// Removes collinear middle vertices (cyclically).
Polygon drop_collinear(const Polygon& ring) {
  auto collinear = [](Vec2 a, Vec2 b, Vec2 c) { return orient2d(a, b, c) == 0 && dot(b - a, c - b) > 0; };
  Polygon out;
  out.reserve(ring.size());
  for (const Vec2& v : ring) {
    out.push_back(v);
    while (out.size() >= 3 && collinear(out[out.size() - 3], out[out.size() - 2], out.back()))
      out.erase(out.end() - 2);
  }
  // wrap-around: the last two with the first, and the last with the first two
  std::size_t head = 0;
  bool changed = true;
  while (changed && out.size() - head >= 3) {
    changed = false;
    if (collinear(out[out.size() - 2], out.back(), out[head])) {
      out.pop_back();
      changed = true;
    } else if (collinear(out.back(), out[head], out[head + 1])) {
      ++head;
      changed = true;
    }
  }
  return Polygon(out.begin() + static_cast<std::ptrdiff_t>(head), out.end());
}

Polygon parse_polygon(const json& j, const std::string& path) {
  if (!j.is_array()) throw SceneError(path + ": expected an array of [x, y] vertices, got " + describe(j));
  Polygon in;
  in.reserve(j.size());
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string vp = path + "[" + std::to_string(k) + "]";
    const json& v = j[k];
    if (!v.is_array() || v.size() != 2) throw SceneError(vp + ": expected [x, y], got " + describe(v));
    in.push_back({get_coordinate(v[0], vp + "[0]"), get_coordinate(v[1], vp + "[1]")});
  }
  // Duplicate consecutive vertices (cyclically, so a repeated closing vertex too): keep the last of a
  // run, so that ring edge i is input edge orig[i].
  Polygon ring;
  std::vector<int> orig;
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (n > 1 && in[i] == in[(i + 1) % n]) continue;
    ring.push_back(in[i]);
    orig.push_back(static_cast<int>(i));
  }
  if (ring.size() < 3)
    throw SceneError(path + ": fewer than 3 distinct vertices (" + std::to_string(ring.size()) + ")");
  const std::size_t m = ring.size();
  bool all_collinear = true;
  for (std::size_t i = 0; i < m && all_collinear; ++i)
    if (orient2d(ring[i], ring[(i + 1) % m], ring[(i + 2) % m]) != 0) all_collinear = false;
  if (all_collinear) throw SceneError(path + ": zero area (all vertices collinear)");
  check_simple(ring, orig, path);
  Polygon out = drop_collinear(ring);
  const double area = out.size() >= 3 ? signed_area(out) : 0.0;
  if (out.size() < 3 || area == 0.0) throw SceneError(path + ": zero area");
  if (area < 0) std::reverse(out.begin(), out.end());
  return out;
}

json polygon_to_json(const Polygon& p) {
  json a = json::array();
  for (const Vec2& v : p) a.push_back({v.x, v.y});
  return a;
}

json pose_to_json(const Pose& q) { return json::array({q.x, q.y, q.theta}); }

/// Convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
Polygon convex_hull(Polygon pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Polygon h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

// ---- Scene --------------------------------------------------------------------------------------

double Scene::robot_radius() const {
  double r = 0.0;
  for (const Vec2& v : robot) r = std::max(r, norm(v));
  return r;
}

double Scene::robot_diameter() const {
  const Polygon h = convex_hull(robot);
  const std::size_t n = h.size();
  if (n < 2) return 0.0;
  if (n == 2) return norm(h[1] - h[0]);
  // rotating calipers over antipodal pairs
  double best = 0.0;
  std::size_t j = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ni = (i + 1) % n;
    const Vec2 e = h[ni] - h[i];
    while (std::fabs(cross(e, h[(j + 1) % n] - h[i])) > std::fabs(cross(e, h[j] - h[i]))) j = (j + 1) % n;
    best = std::max({best, norm(h[j] - h[i]), norm(h[j] - h[ni])});
  }
  return best;
}

Polygon default_boundary(const Scene& scene) {
  Box box;
  for (const Polygon& o : scene.obstacles)
    for (const Vec2& v : o) box.add(v);
  for (const Vec2& v : place(scene.start, scene.robot)) box.add(v);
  for (const Vec2& v : place(scene.goal, scene.robot)) box.add(v);
  if (box.empty()) {  // no robot vertices (not a parsed scene): a box around start and goal
    box.add({scene.start.x, scene.start.y});
    box.add({scene.goal.x, scene.goal.y});
  }
  double d = scene.robot_diameter();
  if (!(d > 0.0)) d = 1.0;
  const Vec2 lo{box.lo.x - d, box.lo.y - d}, hi{box.hi.x + d, box.hi.y + d};
  return {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
}

Scene parse_scene(const json& j) {
  if (!j.is_object()) throw SceneError("scene: expected an object, got " + describe(j));
  for (const char* k : {"robot", "obstacles", "start", "goal"})
    if (!j.contains(k)) throw SceneError(std::string("scene: missing key \"") + k + "\"");

  // total vertex budget, checked before any polygon is processed
  std::size_t total = 0;
  auto count = [&](const json& p) {
    if (p.is_array()) total += p.size();
  };
  count(j.at("robot"));
  if (j.at("obstacles").is_array())
    for (const json& o : j.at("obstacles")) count(o);
  if (j.contains("boundary")) count(j.at("boundary"));
  if (total > SceneLimits::max_vertices_total)
    throw SceneError("scene: " + std::to_string(total) + " vertices in total exceed the limit " +
                     std::to_string(SceneLimits::max_vertices_total));

  Scene s;
  if (j.contains("name")) {
    const json& n = j.at("name");
    if (!n.is_string()) throw SceneError("scene.name: expected a string, got " + describe(n));
    s.name = n.get<std::string>();
  }
  s.robot = parse_polygon(j.at("robot"), "scene.robot");
  const json& obs = j.at("obstacles");
  if (!obs.is_array()) throw SceneError("scene.obstacles: expected an array of polygons, got " + describe(obs));
  s.obstacles.reserve(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i)
    s.obstacles.push_back(parse_polygon(obs[i], "scene.obstacles[" + std::to_string(i) + "]"));
  s.start = parse_pose(j.at("start"), "scene.start");
  s.goal = parse_pose(j.at("goal"), "scene.goal");
  if (j.contains("tightfit")) {
    const json& t = j.at("tightfit");
    if (!t.is_object()) throw SceneError("scene.tightfit: expected an object, got " + describe(t));
    s.settings = t;
  }
  if (j.contains("boundary")) {
    s.boundary = parse_polygon(j.at("boundary"), "scene.boundary");
    s.boundary_given = true;
  } else {
    s.boundary = default_boundary(s);
    s.boundary_given = false;
  }
  return s;
}

Scene parse_scene_text(std::string_view text) {
  json j = detail::parse_json_checked(text, "scene");
  const detail::DismantleOnExit guard{j};  // also when parse_scene runs out of memory
  return parse_scene(j);
}

Scene load_scene(const std::string& path) {
  const std::string text = detail::read_text_file(path);  // its errors name the file already
  try {
    return parse_scene_text(text);
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  }
}

json scene_to_json(const Scene& scene) {
  json j = json::object();
  j["name"] = scene.name;
  j["robot"] = polygon_to_json(scene.robot);
  json obs = json::array();
  for (const Polygon& o : scene.obstacles) obs.push_back(polygon_to_json(o));
  j["obstacles"] = std::move(obs);
  if (scene.boundary_given) j["boundary"] = polygon_to_json(scene.boundary);
  j["start"] = pose_to_json(scene.start);
  j["goal"] = pose_to_json(scene.goal);
  if (!scene.settings.is_null() && !(scene.settings.is_object() && scene.settings.empty()))
    j["tightfit"] = scene.settings;
  return j;
}

}  // namespace tightfit
