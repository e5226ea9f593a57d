#include "plan/yaml_strict.hpp"

#include <set>

#include "plnav/core/error.hpp"
#include "plnav/core/text.hpp"

namespace plnav::plan::yaml {

long line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

void Reader::fail(const YAML::Node& at, const std::string& message) const {
  throw InputError(file_, line_of(at), message);
}

void Reader::check_keys(const YAML::Node& n, std::initializer_list<std::string_view> allowed,
                        const std::string& where) const {
  if (!n.IsMap()) fail(n, where + " must be a map of keys");
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail(kv.first, "keys in " + where + " must be plain words");
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (auto a : allowed)
      ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (auto a : allowed)
        list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
    }
    // yaml-cpp keeps both entries of a repeated key and n[key] returns the first: a silent
    // surprise for whoever edited the second one.
    if (!seen.insert(key).second) fail(kv.first, "duplicate key '" + key + "' in " + where);
  }
}

YAML::Node Reader::require(const YAML::Node& n, const std::string& key,
                           const std::string& where) const {
  const YAML::Node v = n[key];
  if (!v) fail(n, "missing key '" + key + "' in " + where);
  return v;
}

double Reader::number(const YAML::Node& n, const std::string& what) const {
  double v = 0.0;
  if (!n.IsScalar() || parse_double(n.Scalar(), v) != FieldStatus::kOk)
    fail(n, what + " must be a finite number" + (n.IsScalar() ? ", got '" + n.Scalar() + "'" : ""));
  return v;
}

long Reader::integer(const YAML::Node& n, const std::string& what) const {
  long v = 0;
  if (!n.IsScalar() || parse_int(n.Scalar(), v) != FieldStatus::kOk)
    fail(n, what + " must be an integer" + (n.IsScalar() ? ", got '" + n.Scalar() + "'" : ""));
  return v;
}

bool Reader::boolean(const YAML::Node& n, const std::string& what) const {
  if (n.IsScalar() && n.Scalar() == "true") return true;
  if (n.IsScalar() && n.Scalar() == "false") return false;
  fail(n, what + " must be true or false");
}

std::string Reader::text(const YAML::Node& n, const std::string& what) const {
  if (!n.IsScalar() || trim(n.Scalar()).empty()) fail(n, what + " must be a non-empty text");
  return std::string(trim(n.Scalar()));
}

Eigen::VectorXd Reader::numbers(const YAML::Node& n, long size, const std::string& what) const {
  if (!n.IsSequence() || static_cast<long>(n.size()) != size)
    fail(n, what + " must be a list of " + std::to_string(size) + " numbers");
  Eigen::VectorXd v(size);
  for (long i = 0; i < size; ++i)
    v[i] = number(n[static_cast<size_t>(i)], what + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Vector3d Reader::vec3(const YAML::Node& n, const std::string& what) const {
  return numbers(n, 3, what);
}

double Reader::number_or(const YAML::Node& n, const std::string& key, double def, double lo,
                         double hi) const {
  const YAML::Node v = n[key];
  if (!v) return def;
  const double x = number(v, key);
  if (x < lo || x > hi)
    fail(v, key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                v.Scalar());
  return x;
}

}  // namespace plnav::plan::yaml
