#include "plnav/core/schema.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace plnav::schema {

namespace {

std::string str(std::string_view s) {
  return std::string(s);
}

YAML::Node flow_seq() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node vec3_node(const Eigen::Vector3d& v) {
  YAML::Node n = flow_seq();
  for (int i = 0; i < 3; ++i)
    n.push_back(number_node(v[i]));
  return n;
}

YAML::Node int_list_node(const std::vector<int>& v) {
  YAML::Node n = flow_seq();
  for (int x : v)
    n.push_back(std::to_string(x));
  return n;
}

/// A node as one line of flow YAML (docs default column).
std::string flow_text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

/// `s` (appended, not "`" + s: GCC 12 raises a false -Wrestrict on that), "—" when empty.
std::string code(std::string_view s) {
  if (s.empty()) return "—";
  std::string out(1, '`');
  out.append(s);
  out.push_back('`');
  return out;
}

/// Range::describe without its leading "in " (the unit has its own column).
std::string range_text(const yaml::Range& r) {
  std::string s = r.describe("");
  if (s.rfind("in ", 0) == 0) s.erase(0, 3);
  if (s == "any finite number") return "";
  return s;
}

std::string words_text(const std::vector<std::string_view>& words) {
  std::string s;
  for (const auto w : words) {
    if (!s.empty()) s.append(", ");
    s.append(code(w));
  }
  return s;
}

std::string escape_cell(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '|' && (i == 0 || s[i - 1] != '\\')) out += '\\';
    out += s[i];
  }
  return out;
}

}  // namespace

std::string number_text(double x) {
  return fmt::format("{}", x);
}

std::string scaled_text(double si, const Scale& scale) {
  const double x = scale.from_si(si);
  if (scale.to_si(x) == si) {
    // The shortest text of x may still be beaten by a shorter one that maps to si as well.
    for (int p = 1; p < 17; ++p) {
      const double y = std::strtod(fmt::format("{:.{}g}", x, p).c_str(), nullptr);
      if (scale.to_si(y) == si) return number_text(y);
    }
    return number_text(x);
  }
  for (int p = 1; p <= 17; ++p) {
    const double y = std::strtod(fmt::format("{:.{}g}", x, p).c_str(), nullptr);
    if (scale.to_si(y) == si) return number_text(y);
  }
  // from_si(si) may be a few ulps from the documented value that gave si.
  double up = x, down = x;
  for (int k = 0; k < 8; ++k) {
    up = std::nextafter(up, INFINITY);
    down = std::nextafter(down, -INFINITY);
    if (scale.to_si(up) == si) return number_text(up);
    if (scale.to_si(down) == si) return number_text(down);
  }
  return number_text(x);  // no documented value maps to si exactly: the nearest
}

YAML::Node number_node(double x) {
  return YAML::Node(number_text(x));
}

// --- YamlRead ----------------------------------------------------------------------------------

YamlRead::YamlRead(YAML::Node root, std::string file, std::string prefix) {
  stack_.push_back({std::move(root), yaml::Reader(std::move(file), std::move(prefix))});
}

void YamlRead::run(const std::function<void(Visitor&)>& schema) {
  pass_ = Pass::kNames;
  names_.clear();
  schema(*this);
  stack_.back().r.check_keys(stack_.back().map, names_);
  pass_ = Pass::kFirst;
  schema(*this);
  pass_ = Pass::kRead;
  schema(*this);
}

YAML::Node YamlRead::value(std::string_view name, bool read_first) {
  if (pass_ == Pass::kNames) {
    names_.emplace_back(name);
    return YAML::Node(YAML::NodeType::Undefined);
  }
  if ((pass_ == Pass::kFirst) != read_first) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = stack_.back().map;
  return map[str(name)];
}

void YamlRead::section(std::string_view name, const std::function<void()>& body) {
  if (pass_ == Pass::kNames) {
    names_.emplace_back(name);
    return;
  }
  const YAML::Node& map = stack_.back().map;
  const YAML::Node n = map[str(name)];
  if (!n) return;
  stack_.push_back({n, stack_.back().r.at(str(name))});
  if (pass_ == Pass::kFirst) {
    if (n.IsMap()) body();
  } else {
    pass_ = Pass::kNames;
    names_.clear();
    body();
    stack_.back().r.check_keys(n, names_);
    pass_ = Pass::kRead;
    body();
  }
  stack_.pop_back();
}

void YamlRead::number(std::string_view name, double& field, const yaml::Range& range,
                      std::string_view unit, std::string_view) {
  if (const YAML::Node v = value(name)) field = stack_.back().r.number(v, str(name), range, unit);
}

void YamlRead::scaled(std::string_view name, double& si_field, const Scale& scale,
                      const yaml::Range& range, std::string_view unit, std::string_view) {
  const YAML::Node v = value(name);
  if (!v) return;
  const yaml::Reader& r = stack_.back().r;
  const double x = r.number(v, str(name), range, unit);
  const double si = scale.to_si(x);
  if (!scale.si.contains(si))
    r.fail_key(v, str(name),
               fmt::format("{:g} is {:g} in SI units, {} the plausible {}[{:g}, {:g}] "
                           "(docs/limits.md)",
                           x, si, si > scale.si.max ? "above" : "below",
                           scale.si.zero_too ? "0 or " : "", scale.si.min, scale.si.max));
  si_field = si;
}

void YamlRead::integer(std::string_view name, int& field, long min, long max, std::string_view,
                       std::string_view) {
  if (const YAML::Node v = value(name))
    field = static_cast<int>(stack_.back().r.integer(v, str(name), min, max));
}

void YamlRead::boolean(std::string_view name, bool& field, std::string_view) {
  if (const YAML::Node v = value(name)) field = stack_.back().r.boolean(v, str(name));
}

void YamlRead::text(std::string_view name, std::string& field, std::string_view) {
  if (const YAML::Node v = value(name)) field = stack_.back().r.string(v, str(name));
}

void YamlRead::path(std::string_view name, std::string& field, std::string_view) {
  const YAML::Node v = value(name);
  if (!v) return;
  const yaml::Reader& r = stack_.back().r;
  const std::string p = r.string(v, str(name));
  if (p.empty() || std::filesystem::path(p).is_absolute())
    field = p;
  else
    field = (std::filesystem::path(r.file()).parent_path() / p).string();
}

void YamlRead::vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
                    std::string_view unit, std::string_view) {
  if (const YAML::Node v = value(name)) field = stack_.back().r.vec3(v, str(name), range, unit);
}

void YamlRead::int_list(std::string_view name, std::vector<int>& field, long min, long max,
                        std::string_view) {
  const YAML::Node v = value(name);
  if (!v) return;
  const yaml::Reader& r = stack_.back().r;
  if (!v.IsSequence()) r.fail_key(v, str(name), "must be a list of integers, e.g. [1, 2]");
  field.clear();
  for (const YAML::Node& x : v)
    field.push_back(static_cast<int>(r.integer(x, str(name), min, max)));
}

void YamlRead::custom(std::string_view name, const Custom& key) {
  if (const YAML::Node v = value(name, key.read_first))
    key.read(stack_.back().r, stack_.back().map, v);
}

void YamlRead::choice_index(std::string_view name, const std::vector<std::string_view>& words,
                            int& index, std::string_view) {
  const YAML::Node v = value(name);
  if (!v) return;
  const std::string w = stack_.back().r.choice(v, str(name), words);
  for (size_t i = 0; i < words.size(); ++i)
    if (words[i] == w) index = static_cast<int>(i);
}

// --- YamlWrite ---------------------------------------------------------------------------------

YamlWrite::YamlWrite() {
  out_ << YAML::BeginMap;
}

std::string YamlWrite::str() {
  if (!closed_) out_ << YAML::EndMap;
  closed_ = true;
  return std::string(out_.c_str()) + "\n";
}

void YamlWrite::put(std::string_view name, const YAML::Node& value) {
  out_ << YAML::Key << schema::str(name) << YAML::Value << value;
}

void YamlWrite::section(std::string_view name, const std::function<void()>& body) {
  out_ << YAML::Key << schema::str(name) << YAML::Value << YAML::BeginMap;
  body();
  out_ << YAML::EndMap;
}

void YamlWrite::when(bool relevant, const std::function<void()>& body) {
  if (relevant) body();
}

void YamlWrite::number(std::string_view name, double& field, const yaml::Range&, std::string_view,
                       std::string_view) {
  put(name, number_node(field));
}

void YamlWrite::scaled(std::string_view name, double& si_field, const Scale& scale,
                       const yaml::Range&, std::string_view, std::string_view) {
  put(name, YAML::Node(scaled_text(si_field, scale)));
}

void YamlWrite::integer(std::string_view name, int& field, long, long, std::string_view,
                        std::string_view) {
  put(name, YAML::Node(std::to_string(field)));
}

void YamlWrite::boolean(std::string_view name, bool& field, std::string_view) {
  put(name, YAML::Node(field ? "true" : "false"));
}

void YamlWrite::text(std::string_view name, std::string& field, std::string_view) {
  out_ << YAML::Key << schema::str(name) << YAML::Value << YAML::DoubleQuoted << field;
}

void YamlWrite::path(std::string_view name, std::string& field, std::string_view) {
  out_ << YAML::Key << schema::str(name) << YAML::Value << YAML::DoubleQuoted << field;
}

void YamlWrite::vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range&,
                     std::string_view, std::string_view) {
  put(name, vec3_node(field));
}

void YamlWrite::int_list(std::string_view name, std::vector<int>& field, long, long,
                         std::string_view) {
  put(name, int_list_node(field));
}

void YamlWrite::custom(std::string_view name, const Custom& key) {
  if (const std::optional<YAML::Node> v = key.write()) put(name, *v);
}

void YamlWrite::choice_index(std::string_view name, const std::vector<std::string_view>& words,
                             int& index, std::string_view) {
  if (index < 0 || index >= static_cast<int>(words.size()))
    throw std::logic_error("schema: " + schema::str(name) + " holds a value without a word");
  put(name, YAML::Node(schema::str(words[static_cast<size_t>(index)])));
}

// --- Catalogue ---------------------------------------------------------------------------------

void Catalogue::add(std::string_view name, std::string_view unit, std::string default_text,
                    std::string range, std::string_view doc) {
  const std::string path = prefix_.empty() ? str(name) : prefix_ + "." + str(name);
  if (doc.empty()) throw std::logic_error("schema: key " + path + " has no doc line");
  for (const KeyRow& r : rows_)
    if (r.path == path) throw std::logic_error("schema: key " + path + " declared twice");
  rows_.push_back({path, str(unit), std::move(default_text), std::move(range), str(doc)});
}

std::string Catalogue::markdown(const std::function<bool(const std::string&)>& keep) const {
  std::string s = "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const KeyRow& r : rows_)
    if (keep(r.path))
      s += "| `" + r.path + "` | " + escape_cell(r.unit) + " | " + escape_cell(r.default_text) +
           " | " + escape_cell(r.range) + " | " + escape_cell(r.doc) + " |\n";
  return s;
}

void Catalogue::section(std::string_view name, const std::function<void()>& body) {
  const std::string outer = prefix_;
  prefix_ = outer.empty() ? str(name) : outer + "." + str(name);
  body();
  prefix_ = outer;
}

void Catalogue::number(std::string_view name, double& field, const yaml::Range& range,
                       std::string_view unit, std::string_view doc) {
  add(name, unit, number_text(field), range_text(range), doc);
}

void Catalogue::scaled(std::string_view name, double& si_field, const Scale& scale,
                       const yaml::Range& range, std::string_view unit, std::string_view doc) {
  std::string r = range_text(range);
  if (std::isfinite(scale.si.min) || std::isfinite(scale.si.max))
    r += "; in SI " + range_text(scale.si);
  add(name, unit, scaled_text(si_field, scale), r, doc);
}

void Catalogue::integer(std::string_view name, int& field, long min, long max,
                        std::string_view unit, std::string_view doc) {
  add(name, unit, std::to_string(field), fmt::format("integer in [{}, {}]", min, max), doc);
}

void Catalogue::boolean(std::string_view name, bool& field, std::string_view doc) {
  add(name, "bool", field ? "true" : "false", "`true`, `false`", doc);
}

void Catalogue::text(std::string_view name, std::string& field, std::string_view doc) {
  add(name, "", code(field), "", doc);
}

void Catalogue::path(std::string_view name, std::string& field, std::string_view doc) {
  add(name, "path", code(field), "", doc);
}

void Catalogue::vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
                     std::string_view unit, std::string_view doc) {
  const std::string r = range_text(range);
  add(name, unit, code(flow_text(vec3_node(field))), r.empty() ? "" : "each " + r, doc);
}

void Catalogue::int_list(std::string_view name, std::vector<int>& field, long min, long max,
                         std::string_view doc) {
  add(name, "", code(flow_text(int_list_node(field))),
      fmt::format("list of integers in [{}, {}]", min, max), doc);
}

void Catalogue::custom(std::string_view name, const Custom& key) {
  std::string def = str(key.default_text);
  if (def.empty()) {
    const std::optional<YAML::Node> v = key.write();
    def = v ? code(flow_text(*v)) : "—";
  }
  add(name, key.unit, def, str(key.range), key.doc);
}

void Catalogue::choice_index(std::string_view name, const std::vector<std::string_view>& words,
                             int& index, std::string_view doc) {
  const std::string def = index >= 0 ? code(words[static_cast<size_t>(index)]) : "—";
  add(name, "", def, words_text(words), doc);
}

// --- Generated parts of docs -------------------------------------------------------------------

namespace {

std::pair<size_t, size_t> generated_span(const std::string& doc, std::string_view name) {
  const std::string begin = "<!-- BEGIN GENERATED " + str(name) + " -->\n";
  const std::string end = "<!-- END GENERATED " + str(name) + " -->";
  const size_t b = doc.find(begin);
  const size_t e = b == std::string::npos ? b : doc.find(end, b);
  if (e == std::string::npos)
    throw std::runtime_error("no '" + begin.substr(0, begin.size() - 1) + "' ... '" + end +
                             "' markers");
  return {b + begin.size(), e};
}

}  // namespace

std::string replace_generated(const std::string& doc, std::string_view name,
                              const std::string& text) {
  const auto [b, e] = generated_span(doc, name);
  return doc.substr(0, b) + text + doc.substr(e);
}

std::string generated_part(const std::string& doc, std::string_view name) {
  const auto [b, e] = generated_span(doc, name);
  return doc.substr(b, e - b);
}

}  // namespace plnav::schema
