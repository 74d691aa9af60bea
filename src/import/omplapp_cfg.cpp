// OMPL.app problem configs: the INI subset OMPL.app's own files use.
#include "import/omplapp_cfg.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <utility>

#include "detail/scene_input.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {
namespace import_detail {
namespace {

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

/// At most 60 characters of `s`, for quoting a line in a message.
std::string excerpt(std::string_view s) {
  std::string q(s.substr(0, 57));
  for (char& c : q)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "\"" + q + (s.size() > 57 ? "...\"" : "\"");
}

}  // namespace

int ProblemCfg::line_of(const std::string& key) const {
  const auto it = keys_.find(key);
  return it == keys_.end() ? 0 : it->second.line;
}

std::string ProblemCfg::value_or(const std::string& key, const std::string& fallback) const {
  const auto it = keys_.find(key);
  return it == keys_.end() || it->second.value.empty() ? fallback : it->second.value;
}

std::string ProblemCfg::where(const std::string& key) const {
  return file_ + ":" + std::to_string(line_of(key)) + ": [problem] " + key + ": ";
}

const std::string& ProblemCfg::text(const std::string& key) const {
  const auto it = keys_.find(key);
  if (it == keys_.end()) throw SceneError(file_ + ": [problem]: missing key \"" + key + "\"");
  if (it->second.value.empty()) throw SceneError(where(key) + "empty value");
  return it->second.value;
}

double ProblemCfg::number(const std::string& key) const {
  const std::string& s = text(key);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') throw SceneError(where(key) + "expected a number, got " + excerpt(s));
  if (!std::isfinite(v) || errno == ERANGE) throw SceneError(where(key) + "not a finite number (" + s + ")");
  return v;
}

ProblemCfg read_problem_cfg(const std::filesystem::path& cfg) {
  const std::string file = cfg.string();
  const std::string text = detail::read_text_file(file);
  std::map<std::string, CfgEntry> keys;
  std::string section;
  bool seen_problem = false;
  std::size_t pos = 0;
  for (int line = 1; pos <= text.size(); ++line) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string_view raw(text.data() + pos, eol - pos);
    pos = eol + 1;
    const std::string_view l = trim(raw);
    const std::string here = file + ":" + std::to_string(line) + ": ";
    if (l.find('\0') != std::string_view::npos) throw SceneError(here + "not a text line (NUL byte)");
    if (l.empty() || l.front() == '#' || l.front() == ';') continue;
    if (l.front() == '[') {
      if (l.back() != ']') throw SceneError(here + "expected \"[section]\", got " + excerpt(l));
      section = std::string(trim(l.substr(1, l.size() - 2)));
      if (section == "problem") {
        if (seen_problem) throw SceneError(here + "a second [problem] section");
        seen_problem = true;
      }
      continue;
    }
    const std::size_t eq = l.find('=');
    if (eq == std::string_view::npos || trim(l.substr(0, eq)).empty())
      throw SceneError(here + "expected \"key = value\", got " + excerpt(l));
    if (section != "problem") continue;
    std::string key(trim(l.substr(0, eq)));
    CfgEntry entry{std::string(trim(l.substr(eq + 1))), line};
    if (!keys.emplace(key, std::move(entry)).second)
      throw SceneError(here + "[problem] " + key + ": given twice (first on line " +
                       std::to_string(keys.at(key).line) + ")");
  }
  if (!seen_problem) throw SceneError(file + ": no [problem] section");
  return ProblemCfg(file, std::move(keys));
}

}  // namespace import_detail
}  // namespace tightfit
