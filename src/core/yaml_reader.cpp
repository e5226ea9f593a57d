#include "plnav/core/yaml_reader.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/text.hpp"

namespace plnav::yaml {

namespace {

std::string list_of(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words)
    s += (s.empty() ? "" : ", ") + w;
  return s;
}

/// "a, b or c".
std::string alternatives(const std::vector<std::string>& words) {
  std::string s;
  for (size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return s;
}

std::string list_message(long size) {
  return "must be a list of " + std::to_string(size) + " numbers" +
         (size == 3 ? " (expected [x, y, z])" : "");
}

std::string got(const YAML::Node& n) {
  if (n.IsScalar()) return ", got '" + quote_field(n.Scalar()) + "'";
  if (n.IsSequence()) return ", got a list";
  if (n.IsMap()) return ", got a map";
  return ", got nothing";
}

/// "nan", ".NaN", "-inf", ".inf", "1e400": a number, but not a finite one.
bool is_non_finite(const std::string& s) {
  std::string t(trim(s));
  for (char& c : t)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
  if (!t.empty() && t[0] == '.') t.erase(0, 1);
  if (t == "nan" || t == "inf" || t == "infinity") return true;
  char* end = nullptr;
  const double x = std::strtod(t.c_str(), &end);
  return !t.empty() && end == t.c_str() + t.size() && !std::isfinite(x);
}

}  // namespace

long line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

YAML::Node load_file(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, 0, "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
}

YAML::Node load_text(const std::string& text, const std::string& source_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     "YAML syntax error: " + e.msg);
  }
}

std::string Range::describe(std::string_view unit) const {
  // Appended rather than " " + std::string(unit): GCC 12 raises a false -Wrestrict on that.
  std::string u;
  if (!unit.empty()) {
    u.push_back(' ');
    u.append(unit);
  }
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (zero_too && lo && hi) return fmt::format("0 or in [{:g}, {:g}]{}", min, max, u);
  if (lo && hi && min_open) return fmt::format("> {:g} and <= {:g}{}", min, max, u);
  if (lo && hi) return fmt::format("in [{:g}, {:g}]{}", min, max, u);
  if (lo) return fmt::format("{} {:g}{}", min_open ? ">" : ">=", min, u);
  if (hi) return fmt::format("<= {:g}{}", max, u);
  return "any finite number" + u;
}

std::string Reader::path_of(const std::string& key) const {
  if (prefix_.empty()) return key;
  if (key.empty()) return prefix_;
  return prefix_ + "." + key;
}

void Reader::fail(const YAML::Node& at, const std::string& message) const {
  throw InputError(file_, line_of(at), message);
}

void Reader::fail_key(const YAML::Node& at, const std::string& key,
                      const std::string& message) const {
  throw InputError(file_, line_of(at), path_of(key) + ": " + message);
}

void Reader::check_keys(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                        const std::string& where) const {
  std::vector<std::string> a;
  for (auto s : allowed)
    a.emplace_back(s);
  check_keys(map, a, where);
}

void Reader::check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                        const std::string& where) const {
  const std::string w = !where.empty() ? where : prefix_.empty() ? "the top level" : prefix_;
  if (!map.IsMap()) fail(map, w + " must be a map of keys");
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) fail(kv.first, "keys in " + w + " must be plain words");
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const auto& a : allowed)
      ok = ok || key == a;
    if (!ok && w == "the top level")
      fail(kv.first, "unknown top-level key '" + key + "' (allowed: " + list_of(allowed) + ")");
    if (!ok)
      fail(kv.first, "unknown key '" + key + "' in " + w + " (allowed: " + list_of(allowed) + ")");
    // yaml-cpp keeps both entries of a repeated key and map[key] returns the first: a silent
    // surprise for whoever edited the second one.
    if (!seen.insert(key).second) fail(kv.first, "duplicate key '" + key + "' in " + w);
  }
}

YAML::Node Reader::require(const YAML::Node& map, const std::string& key,
                           const std::string& where) const {
  const std::string w = !where.empty() ? where : prefix_.empty() ? "the top level" : prefix_;
  if (!map.IsMap()) fail(map, w + " must be a map of keys");
  const YAML::Node v = map[key];
  if (!v) fail(map, "missing key '" + path_of(key) + "' in " + w);
  return v;
}

long Reader::key_line(const YAML::Node& map, const std::string& key) const {
  if (!map.IsMap()) return line_of(map);
  for (const auto& kv : map)
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return line_of(kv.first);
  return 0;
}

double Reader::number(const YAML::Node& n, const std::string& what) const {
  double v = 0.0;
  // Strict: "1.5x", "nan", "inf", ".inf", blanks and out-of-range exponents are refused.
  if (n.IsScalar() && parse_double(n.Scalar(), v) == FieldStatus::kOk && std::isfinite(v)) return v;
  if (n.IsScalar() && is_non_finite(n.Scalar()))
    fail_key(n, what, "must be finite: a finite number is required" + got(n));
  fail_key(n, what, "must be a finite number" + got(n));
}

double Reader::number(const YAML::Node& n, const std::string& what, const Range& range,
                      std::string_view unit) const {
  const double v = number(n, what);
  if (!range.contains(v))
    fail_key(n, what,
             "must be " + range.describe(unit) + ", got " +
                 (n.Scalar().size() <= 24 ? n.Scalar() : format_number(v)));
  return v;
}

long Reader::integer(const YAML::Node& n, const std::string& what) const {
  long v = 0;
  // parse_int refuses "2.7", "1e30" and values beyond the range of long.
  if (!n.IsScalar() || parse_int(n.Scalar(), v) != FieldStatus::kOk)
    fail_key(n, what, "must be an integer" + got(n));
  return v;
}

long Reader::integer(const YAML::Node& n, const std::string& what, long min, long max) const {
  const long v = integer(n, what);
  if (v < min || v > max)
    fail_key(n, what, fmt::format("must be an integer in [{}, {}], got {}", min, max, v));
  return v;
}

bool Reader::boolean(const YAML::Node& n, const std::string& what) const {
  if (n.IsScalar() && n.Scalar() == "true") return true;
  if (n.IsScalar() && n.Scalar() == "false") return false;
  fail_key(n, what, "must be true or false" + got(n));
}

std::string Reader::string(const YAML::Node& n, const std::string& what) const {
  if (!n.IsScalar()) fail_key(n, what, "must be a text" + got(n));
  return n.Scalar();
}

std::string Reader::text(const YAML::Node& n, const std::string& what) const {
  if (!n.IsScalar() || trim(n.Scalar()).empty())
    fail_key(n, what, "must be a non-empty text" + got(n));
  return std::string(trim(n.Scalar()));
}

std::string Reader::choice(const YAML::Node& n, const std::string& what,
                           std::initializer_list<std::string_view> allowed) const {
  return choice(n, what, std::vector<std::string_view>(allowed));
}

std::string Reader::choice(const YAML::Node& n, const std::string& what,
                           const std::vector<std::string_view>& allowed) const {
  const std::string s = text(n, what);
  std::vector<std::string> words;
  for (auto a : allowed) {
    if (s == a) return s;
    words.emplace_back(a);
  }
  fail_key(n, what, "must be " + alternatives(words) + got(n));
}

Eigen::VectorXd Reader::numbers(const YAML::Node& n, long size, const std::string& what) const {
  if (!n.IsSequence() || static_cast<long>(n.size()) != size) fail_key(n, what, list_message(size));
  Eigen::VectorXd v(size);
  for (long i = 0; i < size; ++i)
    v[i] = number(n[static_cast<size_t>(i)], what + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Vector3d Reader::vec3(const YAML::Node& n, const std::string& what) const {
  return numbers(n, 3, what);
}

Eigen::Vector3d Reader::vec3(const YAML::Node& n, const std::string& what, const Range& range,
                             std::string_view unit) const {
  if (!n.IsSequence() || n.size() != 3) fail_key(n, what, list_message(3));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = number(n[static_cast<size_t>(i)], what + "[" + std::to_string(i) + "]", range, unit);
  return v;
}

double Reader::number(const YAML::Node& map, const std::string& key, double def, const Range& range,
                      std::string_view unit) const {
  const YAML::Node v = map[key];
  return v ? number(v, key, range, unit) : def;
}

long Reader::integer(const YAML::Node& map, const std::string& key, long def, long min,
                     long max) const {
  const YAML::Node v = map[key];
  return v ? integer(v, key, min, max) : def;
}

bool Reader::boolean(const YAML::Node& map, const std::string& key, bool def) const {
  const YAML::Node v = map[key];
  return v ? boolean(v, key) : def;
}

std::string Reader::string(const YAML::Node& map, const std::string& key,
                           const std::string& def) const {
  const YAML::Node v = map[key];
  return v ? string(v, key) : def;
}

std::string Reader::choice(const YAML::Node& map, const std::string& key, const std::string& def,
                           std::initializer_list<std::string_view> allowed) const {
  const YAML::Node v = map[key];
  return v ? choice(v, key, allowed) : def;
}

Eigen::Vector3d Reader::vec3(const YAML::Node& map, const std::string& key,
                             const Eigen::Vector3d& def, const Range& range,
                             std::string_view unit) const {
  const YAML::Node v = map[key];
  return v ? vec3(v, key, range, unit) : def;
}

double Reader::number_or(const YAML::Node& map, const std::string& key, double def) const {
  return number(map, key, def, Range{}, "");
}

double Reader::positive_or(const YAML::Node& map, const std::string& key, double def) const {
  return number(map, key, def, positive(), "");
}

double Reader::nonneg_or(const YAML::Node& map, const std::string& key, double def) const {
  return number(map, key, def, nonneg(), "");
}

}  // namespace plnav::yaml
