// Scene loading: JSON text checks (size, UTF-8, nesting, duplicate keys), field validation with
// one-line messages naming the JSON path, and polygon normalization.
#include "tightfit/scene.hpp"

#include "detail/scene_input.hpp"
#include "detail/stop_poll.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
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
std::size_t find_invalid_utf8(std::string_view s, StopPoll* poll) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    if (poll != nullptr && (i & 0xFFFF) == 0) poll->now();  // every 64 KiB (tens of microseconds)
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
/// Keys of one object (a scene has a dozen at most; an object's keys are kept to find duplicates).
constexpr std::size_t max_object_keys = 65536;

/// A SAX pass before the DOM is built: rejects duplicate keys and deep nesting, and turns parse
/// errors into one-line messages naming the JSON path where they happened.
class CheckingSax : public nlohmann::json_sax<json> {
 public:
  CheckingSax(std::string root, std::string_view text, StopPoll* poll)
      : root_(std::move(root)), text_(text), poll_(poll) {}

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
    // The keys seen are kept to find duplicates: bounded, so that memory stays a multiple of the text.
    if (f.keys.size() >= max_object_keys)
      throw SceneError(path_of(frames_.size() - 1) + ": more than " + std::to_string(max_object_keys) + " keys");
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
    if (poll_ != nullptr) poll_->tick();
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
  StopPoll* poll_ = nullptr;
  std::vector<Frame> frames_;
  bool complete_ = false;  ///< the top-level value has been read
};

}  // namespace

/// Parses JSON text after the checks every input file gets: size limit, UTF-8, nesting depth,
/// duplicate keys, syntax, overflowing numbers.  `root` names the document in messages.
void check_json_text(std::string_view text, const std::string& root, StopPoll* poll) {
  if (text.size() > SceneLimits::max_file_bytes)
    throw SceneError(root + ": " + std::to_string(text.size()) + " bytes exceed the size limit " +
                     std::to_string(SceneLimits::max_file_bytes));
  std::size_t ws = 0;
  while (ws < text.size() && (text[ws] == ' ' || text[ws] == '\n' || text[ws] == '\r' || text[ws] == '\t')) ++ws;
  if (ws == text.size()) throw SceneError(root + ": empty");
  if (const std::size_t bad = find_invalid_utf8(text, poll); bad != std::string_view::npos)
    throw SceneError(root + ": invalid UTF-8 at byte " + std::to_string(bad));
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{...}\0garbage" would pass; JSON
  // text has no NUL byte (not even inside a string, where it must be written \u0000).
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw SceneError(root + ": a NUL byte at offset " + std::to_string(nul) + " (JSON text has none)");
  CheckingSax sax(root, text, poll);
  if (!json::sax_parse(text, &sax)) throw SceneError(root + ": not JSON");
}

json parse_json_checked(std::string_view text, const std::string& root) {
  check_json_text(text, root, nullptr);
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

std::string read_text_file(const std::string& file, StopPoll* poll) {
  check_input_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file + ": cannot read: " + std::strerror(errno));
  std::string text;
  // Sized once for a regular file: grown by doubling, the text took up to twice its size.
  struct stat st {};
  if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    if (poll != nullptr) poll->now();  // every 64 KiB read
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

bool adjacent_edges(std::size_t i, std::size_t j, std::size_t m) {
  if (i > j) std::swap(i, j);
  return j == i + 1 || (i == 0 && j == m - 1);
}

/// Sweep order of points: x, then y (a vertical edge starts at its lower end).
bool sweep_before(Vec2 p, Vec2 q) { return p.x < q.x || (p.x == q.x && p.y < q.y); }

/// Whether edge s is below edge t on the sweep line, for two edges that are both on it and do not
/// cross before it: the end point of the later-starting edge is placed against the other's line (its
/// right end breaks a tie at a shared left end; the index, a collinear overlap -- which the sweep then
/// finds).  orient2d decides, so the order is as exact as the predicate.
struct SweepBelow {
  const std::vector<Edge>* edges;
  bool operator()(int si, int ti) const {
    if (si == ti) return false;
    const Edge& s = (*edges)[static_cast<std::size_t>(si)];
    const Edge& t = (*edges)[static_cast<std::size_t>(ti)];
    if (sweep_before(t.a, s.a)) {  // s starts later: where is s against t?
      int o = orient2d(t.a, t.b, s.a);
      if (o == 0) o = orient2d(t.a, t.b, s.b);
      return o != 0 ? o < 0 : si < ti;
    }
    int o = orient2d(s.a, s.b, t.a);  // t starts later, or both at one point
    if (o == 0) o = orient2d(s.a, s.b, t.b);
    return o != 0 ? o > 0 : si < ti;
  }
};

/// Some pair of non-adjacent ring edges that meet, or {-1, -1} when none do: the Shamos-Hoey sweep
/// (edges meet only where two of them are neighbours on the sweep line just before the leftmost such
/// point; at a point, edges starting there are inserted before those ending there leave, so that
/// touching edges are neighbours once).  `edges` have a before b in sweep order.  O(m log m).
std::pair<int, int> find_meeting_edges(const std::vector<Edge>& edges, detail::StopPoll& poll) {
  const std::size_t m = edges.size();
  struct Event {
    Vec2 p;
    bool leaves;
    int edge;
  };
  std::vector<Event> events;
  events.reserve(2 * m);
  for (std::size_t i = 0; i < m; ++i) {
    events.push_back({edges[i].a, false, static_cast<int>(i)});
    events.push_back({edges[i].b, true, static_cast<int>(i)});
  }
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) {
    if (x.p.x != y.p.x || x.p.y != y.p.y) return sweep_before(x.p, y.p);
    if (x.leaves != y.leaves) return !x.leaves;
    return x.edge < y.edge;
  });
  std::set<int, SweepBelow> line(SweepBelow{&edges});
  std::vector<std::set<int, SweepBelow>::iterator> where(m, line.end());
  std::pair<int, int> found{-1, -1};
  const auto meet = [&](int i, int j) {
    if (adjacent_edges(static_cast<std::size_t>(i), static_cast<std::size_t>(j), m)) return false;
    const Edge &e = edges[static_cast<std::size_t>(i)], &f = edges[static_cast<std::size_t>(j)];
    if (!segments_intersect(e.a, e.b, f.a, f.b)) return false;
    found = {std::min(i, j), std::max(i, j)};
    return true;
  };
  for (const Event& ev : events) {
    poll.tick();
    if (!ev.leaves) {
      const auto it = line.insert(ev.edge).first;
      where[static_cast<std::size_t>(ev.edge)] = it;
      if (it != line.begin() && meet(*std::prev(it), ev.edge)) return found;
      if (std::next(it) != line.end() && meet(ev.edge, *std::next(it))) return found;
    } else {
      const auto it = where[static_cast<std::size_t>(ev.edge)];
      const auto above = std::next(it);
      if (it != line.begin() && above != line.end() && meet(*std::prev(it), *above)) return found;
      line.erase(it);
    }
  }
  return found;
}

/// Rejects self-intersecting or self-touching rings.  `ring` has no duplicate consecutive vertices;
/// `orig[i]` is the input index of ring[i] (edge i of the message = input edge orig[i]).  Whether any
/// two edges meet is decided by a sweep in O(m log m); the message then names the first meeting pair
/// in input order, found by a search over the edges whose x ranges overlap, which is cut short (the
/// sweep's pair is named instead) after kMaxPairTests pairs: for a polygon like a star of 200,000
/// vertices, whose edges' x ranges nearly all overlap, that search alone is quadratic.
void check_simple(const Polygon& ring, const std::vector<int>& orig, const std::string& path,
                  detail::StopPoll& poll) {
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
    Vec2 a = ring[i], b = ring[(i + 1) % m];
    if (sweep_before(b, a)) std::swap(a, b);
    edges[i] = {a, b, static_cast<int>(i), std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y),
                std::max(a.y, b.y)};
  }
  const std::pair<int, int> any = find_meeting_edges(edges, poll);
  if (any.first < 0) return;
  std::vector<std::size_t> order(m);
  for (std::size_t i = 0; i < m; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return edges[p].xlo < edges[q].xlo; });
  // sweep in x: only edges whose x ranges overlap are tested
  constexpr long kMaxPairTests = 1L << 24;
  long tests = 0;
  std::pair<int, int> worst{-1, -1};
  bool proper = false;
  for (std::size_t s = 0; s < m && tests <= kMaxPairTests; ++s) {
    const Edge& e = edges[order[s]];
    for (std::size_t t = s + 1; t < m && edges[order[t]].xlo <= e.xhi; ++t) {
      ++tests;
      poll.tick();
      const Edge& f = edges[order[t]];
      if (f.ylo > e.yhi || e.ylo > f.yhi) continue;
      const std::size_t i = static_cast<std::size_t>(std::min(e.index, f.index));
      const std::size_t j = static_cast<std::size_t>(std::max(e.index, f.index));
      if (adjacent_edges(i, j, m)) continue;  // adjacent: share a vertex
      if (!segments_intersect(e.a, e.b, f.a, f.b)) continue;
      const std::pair<int, int> pr{orig[i], orig[j]};
      if (worst.first < 0 || pr < worst) {
        worst = pr;
        proper = segments_cross_properly(e.a, e.b, f.a, f.b);
      }
    }
  }
  if (tests > kMaxPairTests || worst.first < 0) {
    const Edge &e = edges[static_cast<std::size_t>(any.first)], &f = edges[static_cast<std::size_t>(any.second)];
    worst = {orig[static_cast<std::size_t>(any.first)], orig[static_cast<std::size_t>(any.second)]};
    proper = segments_cross_properly(e.a, e.b, f.a, f.b);
  }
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

/// Normalizes one polygon read in input order (`in`): duplicates, collinear runs and orientation, after
/// the checks parse_scene documents.  O(n log n).
Polygon normalize_polygon(const Polygon& in, const std::string& path, detail::StopPoll& poll) {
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
  check_simple(ring, orig, path, poll);
  Polygon out = drop_collinear(ring);
  const double area = out.size() >= 3 ? signed_area(out) : 0.0;
  if (out.size() < 3 || area == 0.0) throw SceneError(path + ": zero area");
  if (area < 0) std::reverse(out.begin(), out.end());
  return out;
}

// ---- reading a scene: from a DOM (parse_scene) or streamed from text (parse_scene_text) ---------
//
// Both fill a SceneParts, and assemble() checks it in one order, so that both give the same message
// for the same scene.  Streaming keeps the vertices out of a DOM (a DOM costs about 100 bytes per
// vertex, 17 times the text "[0,0],"; 2.3 GB for a 64 MiB file of empty objects), skips the values of
// keys a scene does not use, and holds at most kMaxSmallValues values of each other key.

/// The vertices of the polygons of one key, in input order, as flat runs.
struct RawPolygons {
  std::vector<Vec2> vertices;
  std::vector<std::size_t> ends;  ///< polygon i is vertices[ends[i-1], ends[i])
  /// The first polygon with a bad element (not [x, y], not a number, out of range): its message.
  /// Polygons after it are counted, not kept (it is the error assemble() reports, or an earlier one).
  std::string first_error;
  std::size_t first_error_at = 0;
  std::size_t elements = 0;  ///< array elements of every polygon (the vertex budget counts them)
  bool has_error() const { return !first_error.empty(); }
  Polygon polygon(std::size_t i) const {
    const std::size_t lo = i == 0 ? 0 : ends[i - 1];
    return Polygon(vertices.begin() + static_cast<std::ptrdiff_t>(lo), vertices.begin() + static_cast<std::ptrdiff_t>(ends[i]));
  }
};

struct SceneParts {
  std::string root_error;  ///< the root is not an object: its description
  bool has_robot = false, has_obstacles = false, has_start = false, has_goal = false, has_boundary = false;
  std::string robot_error, obstacles_error, boundary_error;  ///< the key's value is not an array
  RawPolygons robot, obstacles, boundary;  ///< robot and boundary: one polygon each, when arrays
  std::optional<json> name, start, goal, tightfit, queries;
  /// name, start, goal, tightfit or queries holding more than kMaxSmallValues values (streamed only): the key
  /// and the description of its value ("an array of N", "an object"); it cannot be valid.
  std::map<std::string, std::string> oversized;
};

constexpr std::size_t kMaxSmallValues = 4096;
/// "queries" holds up to SceneLimits::max_queries pairs of three numbers: 9 values each, plus itself.
constexpr std::size_t kMaxQueryValues = 9 * SceneLimits::max_queries + 1;

/// Dismantles the parts' documents on scope exit (detail::dismantle): out of memory while reading or
/// assembling, destroying a partial "tightfit" object would otherwise allocate and end the program.
struct PartsDismantler {
  SceneParts& parts;
  ~PartsDismantler() {
    for (std::optional<json>* v : {&parts.name, &parts.start, &parts.goal, &parts.tightfit, &parts.queries})
      if (*v) detail::dismantle(**v);
  }
};

std::string not_polygons(const std::string& desc) { return "expected an array of polygons, got " + desc; }
std::string not_vertices(const std::string& desc) { return "expected an array of [x, y] vertices, got " + desc; }

/// Reads polygon `j` (at `path`) into `out`; a bad element sets out's first error.
void read_polygon(const json& j, const std::string& path, RawPolygons& out) {
  out.elements += j.size();
  if (out.has_error()) return;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string vp = path + "[" + std::to_string(k) + "]";
    const json& v = j[k];
    try {
      if (!v.is_array() || v.size() != 2) throw SceneError(vp + ": expected [x, y], got " + describe(v));
      out.vertices.push_back({get_coordinate(v[0], vp + "[0]"), get_coordinate(v[1], vp + "[1]")});
    } catch (const SceneError& e) {
      out.first_error = e.what();
      out.first_error_at = out.ends.size();
      return;
    }
  }
  out.ends.push_back(out.vertices.size());
}

SceneParts parts_from_json(const json& j) {
  SceneParts p;
  if (!j.is_object()) {
    p.root_error = describe(j);
    return p;
  }
  auto polygon_key = [&](const char* key, bool& has, std::string& error, RawPolygons& out) {
    if (!j.contains(key)) return;
    has = true;
    const json& v = j.at(key);
    if (!v.is_array()) error = describe(v);
    else read_polygon(v, std::string("scene.") + key, out);
  };
  polygon_key("robot", p.has_robot, p.robot_error, p.robot);
  polygon_key("boundary", p.has_boundary, p.boundary_error, p.boundary);
  if (j.contains("obstacles")) {
    p.has_obstacles = true;
    const json& obs = j.at("obstacles");
    if (!obs.is_array()) {
      p.obstacles_error = describe(obs);
    } else {
      for (std::size_t i = 0; i < obs.size(); ++i) {
        const std::string path = "scene.obstacles[" + std::to_string(i) + "]";
        if (obs[i].is_array()) {
          read_polygon(obs[i], path, p.obstacles);
        } else if (!p.obstacles.has_error()) {
          p.obstacles.first_error = path + ": " + not_vertices(describe(obs[i]));
          p.obstacles.first_error_at = p.obstacles.ends.size();
        }
      }
    }
  }
  p.has_start = j.contains("start");
  p.has_goal = j.contains("goal");
  if (p.has_start) p.start = j.at("start");
  if (p.has_goal) p.goal = j.at("goal");
  if (j.contains("name")) p.name = j.at("name");
  if (j.contains("tightfit")) p.tightfit = j.at("tightfit");
  if (j.contains("queries")) p.queries = j.at("queries");
  return p;
}

/// The "queries" key: a non-empty array of at most SceneLimits::max_queries [start, goal] pairs.
std::vector<Query> parse_queries(const json& j) {
  if (!j.is_array()) throw SceneError("scene.queries: expected an array of [start, goal] pairs, got " + describe(j));
  if (j.empty()) throw SceneError("scene.queries: expected at least one [start, goal] pair, got an empty array");
  if (j.size() > SceneLimits::max_queries)
    throw SceneError("scene.queries: more than " + std::to_string(SceneLimits::max_queries) + " queries");
  std::vector<Query> queries;
  queries.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string path = "scene.queries[" + std::to_string(i) + "]";
    if (!j[i].is_array() || j[i].size() != 2)
      throw SceneError(path + ": expected [[x, y, theta], [x, y, theta]] (start, goal), got " + describe(j[i]));
    queries.push_back({parse_pose(j[i][0], path + "[0]"), parse_pose(j[i][1], path + "[1]")});
  }
  return queries;
}

/// The scene from its parts, with the checks in the documented order: the root, the required keys,
/// the vertex budget, then name, robot, obstacles, start, goal, queries, settings and boundary.
Scene assemble(SceneParts& p, detail::StopPoll& poll) {
  if (!p.root_error.empty()) throw SceneError("scene: expected an object, got " + p.root_error);
  const bool has[] = {p.has_robot, p.has_obstacles, p.has_start, p.has_goal};
  const char* const keys[] = {"robot", "obstacles", "start", "goal"};
  for (int k = 0; k < 4; ++k)
    if (!has[k]) throw SceneError(std::string("scene: missing key \"") + keys[k] + "\"");
  // total vertex budget, checked before any polygon is processed
  const std::size_t total = p.robot.elements + p.obstacles.elements + p.boundary.elements;
  if (total > SceneLimits::max_vertices_total)
    throw SceneError("scene: " + std::to_string(total) + " vertices in total exceed the limit " +
                     std::to_string(SceneLimits::max_vertices_total));
  const auto too_long = [&p](const char* key, const std::string& expected) {
    const auto it = p.oversized.find(key);
    if (it == p.oversized.end()) return;
    if (std::string(key) == "tightfit" && it->second == "an object")
      throw SceneError("scene.tightfit: more than " + std::to_string(kMaxSmallValues) + " values");
    throw SceneError("scene." + std::string(key) + ": expected " + expected + ", got " + it->second);
  };
  Scene s;
  too_long("name", "a string");
  if (p.name) {
    if (!p.name->is_string()) throw SceneError("scene.name: expected a string, got " + describe(*p.name));
    s.name = p.name->get<std::string>();
  }
  const auto one_polygon = [&](const char* key, const std::string& error, const RawPolygons& raw) {
    const std::string path = std::string("scene.") + key;
    if (!error.empty()) throw SceneError(path + ": " + not_vertices(error));
    if (raw.has_error()) throw SceneError(raw.first_error);
    return normalize_polygon(raw.polygon(0), path, poll);
  };
  s.robot = one_polygon("robot", p.robot_error, p.robot);
  if (!p.obstacles_error.empty()) throw SceneError("scene.obstacles: " + not_polygons(p.obstacles_error));
  s.obstacles.reserve(p.obstacles.ends.size());
  for (std::size_t i = 0; i < p.obstacles.ends.size(); ++i) {
    poll.now();
    s.obstacles.push_back(normalize_polygon(p.obstacles.polygon(i), "scene.obstacles[" + std::to_string(i) + "]", poll));
  }
  if (p.obstacles.has_error()) throw SceneError(p.obstacles.first_error);
  too_long("start", "[x, y, theta]");
  s.start = parse_pose(*p.start, "scene.start");
  too_long("goal", "[x, y, theta]");
  s.goal = parse_pose(*p.goal, "scene.goal");
  if (p.oversized.contains("queries"))
    throw SceneError("scene.queries: more than " + std::to_string(SceneLimits::max_queries) + " queries");
  if (p.queries) s.queries = parse_queries(*p.queries);
  too_long("tightfit", "an object");
  if (p.tightfit) {
    if (!p.tightfit->is_object()) throw SceneError("scene.tightfit: expected an object, got " + describe(*p.tightfit));
  }
  if (p.has_boundary) {
    s.boundary = one_polygon("boundary", p.boundary_error, p.boundary);
    s.boundary_given = true;
  } else {
    s.boundary = default_boundary(s);
    s.boundary_given = false;
  }
  // Moved in last (moving allocates nothing): a Scene destroyed by a later std::bad_alloc holds no
  // non-empty document, whose destructor would allocate (detail::dismantle).
  if (p.tightfit) s.settings = std::move(*p.tightfit);
  return s;
}

/// A SAX reader of a scene text into SceneParts (the text passed parse_json_checked's checks first,
/// so it is well-formed JSON without duplicate keys).  Vertices go straight into RawPolygons; the
/// values of unknown keys are skipped; name, start, goal and tightfit are kept as a DOM of at most
/// kMaxSmallValues values each (a longer one is replaced by an empty array or object and its
/// description: it cannot be valid).  Memory: O(vertices + obstacles + nesting depth).
class SceneReader : public nlohmann::json_sax<json> {
 public:
  SceneReader(SceneParts& parts, detail::StopPoll& poll) : p_(parts), poll_(poll) {}

  bool null() override { return scalar(json(nullptr)); }
  bool boolean(bool v) override { return scalar(json(v)); }
  bool number_integer(number_integer_t v) override { return scalar(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return scalar(json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return scalar(json(v)); }
  bool string(string_t& v) override { return scalar(json(std::move(v))); }
  bool binary(binary_t&) override { return scalar(json(nullptr)); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    if (frames_.size() == 1 && frames_.back().role == Role::root) key_ = k;
    if (!frames_.empty() && frames_.back().role == Role::small && small_ok_) small_key_ = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    throw SceneError(std::string("scene: not JSON: ") + e.what());  // not expected after the checked pass
  }

 private:
  enum class Role { skip, root, small, obstacles, polygon, vertex, vertex_item };
  enum class Target { robot, boundary, obstacles };
  struct Frame {
    Role role;
    bool array;
    std::size_t count = 0;  ///< elements so far (arrays)
    bool pushed = false;    ///< (small) its DOM container is on small_stack_
  };

  /// What a value in the innermost frame is: the role of the frame it opens (if a container) and
  /// the bookkeeping of its parent.  `v` is the scalar, or null for a container of kind `array`.
  Role place(const json* v, bool array) {
    poll_.tick();
    if (frames_.empty()) {  // the root
      if (v != nullptr) p_.root_error = describe(*v);
      root_array_ = v == nullptr && array;  // described when it closes, with its size
      return v == nullptr && !array ? Role::root : Role::skip;
    }
    Frame& f = frames_.back();
    const std::size_t index = f.count++;
    switch (f.role) {
      case Role::root: return place_in_root(v, array);
      case Role::obstacles: {
        const std::string path = "scene.obstacles[" + std::to_string(index) + "]";
        if (v == nullptr && array) return begin_polygon(Target::obstacles, path);
        if (!p_.obstacles.has_error()) {
          p_.obstacles.first_error = path + ": " + not_vertices(v != nullptr ? describe(*v) : "an object");
          p_.obstacles.first_error_at = p_.obstacles.ends.size();
        }
        return Role::skip;
      }
      case Role::polygon: {
        RawPolygons& raw = target();
        ++raw.elements;
        if (v == nullptr && array) {
          vertex_.clear();
          vertex_desc_.clear();
          return Role::vertex;
        }
        if (!polygon_error_) bad_vertex(index, ": expected [x, y], got " + (v != nullptr ? describe(*v) : "an object"));
        return Role::skip;
      }
      case Role::vertex:
        if (index < 2) {
          vertex_.push_back(v != nullptr ? *v : json(nullptr));
          vertex_desc_.push_back(v != nullptr ? std::string() : (array ? "" : "an object"));
        }
        return v == nullptr && array && index < 2 ? Role::vertex_item : Role::skip;
      case Role::small: return small_value(v, array);
      case Role::vertex_item:
      case Role::skip: return Role::skip;
    }
    return Role::skip;
  }

  Role place_in_root(const json* v, bool array) {
    const std::string& k = key_;
    if (k == "robot" || k == "boundary") {
      const bool robot = k == "robot";
      (robot ? p_.has_robot : p_.has_boundary) = true;
      if (v == nullptr && array) return begin_polygon(robot ? Target::robot : Target::boundary, "scene." + k);
      (robot ? p_.robot_error : p_.boundary_error) = v != nullptr ? describe(*v) : "an object";
      return Role::skip;
    }
    if (k == "obstacles") {
      p_.has_obstacles = true;
      if (v == nullptr && array) return Role::obstacles;
      p_.obstacles_error = v != nullptr ? describe(*v) : "an object";
      return Role::skip;
    }
    std::optional<json>* slot = k == "name" ? &p_.name : k == "start" ? &p_.start : k == "goal" ? &p_.goal
                               : k == "tightfit" ? &p_.tightfit : k == "queries" ? &p_.queries : nullptr;
    if (k == "start") p_.has_start = true;
    if (k == "goal") p_.has_goal = true;
    if (slot == nullptr) return Role::skip;  // a key scenes do not use: its value is not kept
    if (v != nullptr) {
      *slot = *v;
      return Role::skip;
    }
    *slot = array ? json::array() : json::object();
    small_root_ = &**slot;
    small_stack_.assign(1, small_root_);
    small_values_ = 0;
    small_limit_ = k == "queries" ? kMaxQueryValues : kMaxSmallValues;
    small_ok_ = true;
    return Role::small;
  }

  Role small_value(const json* v, bool array) {
    if (!small_ok_) return Role::small;
    if (++small_values_ > small_limit_) {
      // Too long to be valid: only the outer value's kind and size are kept (when it closes).
      small_ok_ = false;
      detail::dismantle(*small_root_);  // assigning over a non-empty document would allocate
      *small_root_ = json();
      small_stack_.clear();
      return Role::small;
    }
    json* parent = small_stack_.back();
    json value = v != nullptr ? *v : (array ? json::array() : json::object());
    json* placed = nullptr;
    if (parent->is_array()) {
      parent->push_back(std::move(value));
      placed = &parent->back();
    } else {
      placed = &((*parent)[small_key_] = std::move(value));
    }
    if (v == nullptr) small_stack_.push_back(placed);
    return Role::small;
  }

  RawPolygons& target() {
    return target_ == Target::robot ? p_.robot : target_ == Target::boundary ? p_.boundary : p_.obstacles;
  }
  Role begin_polygon(Target t, std::string path) {
    target_ = t;
    path_ = std::move(path);
    polygon_error_ = target().has_error();  // obstacles after a bad one are counted, not kept
    polygon_start_ = target().vertices.size();
    return Role::polygon;
  }
  void bad_vertex(std::size_t index, const std::string& what) {
    RawPolygons& raw = target();
    polygon_error_ = true;
    raw.first_error = path_ + "[" + std::to_string(index) + "]" + what;
    raw.first_error_at = raw.ends.size();
    raw.vertices.resize(polygon_start_);
  }
  void end_polygon() {
    RawPolygons& raw = target();
    raw.ends.push_back(raw.vertices.size());
    // An obstacle of fewer than three vertices cannot be valid: its error is known now, and the
    // obstacles after it need not be kept (a file of 20 million "[]" would otherwise keep 20 million
    // ends).  The message is normalize_polygon's own.
    if (target_ != Target::obstacles || raw.vertices.size() - polygon_start_ >= 3) return;
    try {
      (void)normalize_polygon(raw.polygon(raw.ends.size() - 1), path_, poll_);
    } catch (const SceneError& e) {
      raw.ends.pop_back();
      raw.vertices.resize(polygon_start_);
      raw.first_error = e.what();
      raw.first_error_at = raw.ends.size();
    }
  }
  void end_vertex(std::size_t count) {
    if (polygon_error_) return;
    const std::size_t index = frames_.back().count - 1;
    const std::string vp = path_ + "[" + std::to_string(index) + "]";
    if (count != 2) return bad_vertex(index, ": expected [x, y], got an array of " + std::to_string(count));
    double xy[2];
    for (std::size_t i = 0; i < 2; ++i) {
      if (!vertex_desc_[i].empty()) return bad_vertex(index, "[" + std::to_string(i) + "]: expected a number, got " + vertex_desc_[i]);
      try {
        xy[i] = get_coordinate(vertex_[i], vp + "[" + std::to_string(i) + "]");
      } catch (const SceneError& e) {
        polygon_error_ = true;
        RawPolygons& raw = target();
        raw.first_error = e.what();
        raw.first_error_at = raw.ends.size();
        raw.vertices.resize(polygon_start_);
        return;
      }
    }
    RawPolygons& raw = target();
    // Past the vertex budget the scene is refused anyway: count, do not keep.
    if (p_.robot.elements + p_.obstacles.elements + p_.boundary.elements <= SceneLimits::max_vertices_total)
      raw.vertices.push_back({xy[0], xy[1]});
  }

  static std::string container(bool array, std::size_t n) {
    return array ? "an array of " + std::to_string(n) : "an object";
  }

  bool scalar(const json& v) {
    (void)place(&v, false);
    return true;
  }
  bool open(bool array) {
    const std::size_t before = small_stack_.size();
    const Role role = place(nullptr, array);
    frames_.push_back(Frame{role, array, 0, role == Role::small && small_stack_.size() > before});
    return true;
  }
  bool close() {
    const Frame f = frames_.back();
    frames_.pop_back();
    switch (f.role) {
      case Role::vertex: end_vertex(f.count); break;
      case Role::vertex_item: {
        // a container inside a vertex: end_vertex says what it was
        Frame& vertex = frames_.back();
        const std::size_t i = vertex.count - 1;
        if (i < vertex_desc_.size()) vertex_desc_[i] = container(f.array, f.count);
        break;
      }
      case Role::polygon:
        if (!polygon_error_) end_polygon();
        break;
      case Role::small:
        if (f.pushed && !small_stack_.empty()) small_stack_.pop_back();
        if (frames_.size() == 1 && !small_ok_) p_.oversized[key_] = container(f.array, f.count);
        break;
      case Role::skip:
        if (frames_.empty() && root_array_) p_.root_error = container(true, f.count);
        break;
      default: break;
    }
    return true;
  }

  SceneParts& p_;
  detail::StopPoll& poll_;
  std::vector<Frame> frames_;
  std::string key_, small_key_, path_;
  Target target_ = Target::robot;
  bool polygon_error_ = false, root_array_ = false, small_ok_ = true;
  std::size_t polygon_start_ = 0, small_values_ = 0, small_limit_ = kMaxSmallValues;
  std::vector<json> vertex_;
  std::vector<std::string> vertex_desc_;
  json* small_root_ = nullptr;
  std::vector<json*> small_stack_;
};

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

Scene parse_scene(const json& j, const Termination& termination) {
  detail::StopPoll poll(termination, 1024);
  SceneParts parts = parts_from_json(j);
  const PartsDismantler guard{parts};
  return assemble(parts, poll);
}

Scene parse_scene_text(std::string_view text, const Termination& termination) {
  detail::StopPoll poll(termination, 1024);
  detail::check_json_text(text, "scene", &poll);
  SceneParts parts;
  const PartsDismantler guard{parts};  // also when reading or assembling runs out of memory
  SceneReader reader(parts, poll);
  json::sax_parse(text, &reader);
  return assemble(parts, poll);
}

Scene load_scene(const std::string& path, const Termination& termination) {
  detail::StopPoll poll(termination);
  const std::string text = detail::read_text_file(path, &poll);  // its errors name the file already
  try {
    return parse_scene_text(text, termination);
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
  if (!scene.queries.empty()) {
    json queries = json::array();
    for (const Query& q : scene.queries) queries.push_back({pose_to_json(q.start), pose_to_json(q.goal)});
    j["queries"] = std::move(queries);
  }
  return j;
}

std::vector<Query> scene_queries(const Scene& scene) {
  if (!scene.queries.empty()) return scene.queries;
  return {Query{scene.start, scene.goal}};
}

}  // namespace tightfit
