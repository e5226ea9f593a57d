#pragma once
/// @file yaml_reader.hpp
/// The one strict YAML configuration reader of plnav (scenario, PLAN.yaml, the fuse run file,
/// pseudolite configurations, IMU error models, experiment files all read through it).
///
/// Guarantees, for every file read through a Reader:
///  - every error is an InputError "FILE:LINE: key.path: message", LINE being the 1-based line
///    of the offending node and key.path the dotted key path (e.g. `noise.gyro_arw_deg_sqrt_h`,
///    `fgo.solver.max_node_interval_s` when the section sits inside an experiment's `fgo:`);
///  - unknown keys are refused with the list of allowed keys; a key repeated in one map is
///    refused (yaml-cpp keeps both entries and map[key] silently returns the first);
///  - numbers are finite decimal numbers ("1.5x", "nan", ".inf" refused); integers refuse
///    2.7 and 1e30; booleans are exactly `true` or `false` (not yes/no/on/off/y/n);
///  - a range check is given with the key, the limits coming from plnav/core/limits.hpp
///    (docs/limits.md lists every one of them with its reason).
///
/// How to add a key of a schema-driven file (the `plnav fuse` run file, `fgo:` of experiments:
/// fgo::fuse_schema in src/fgo/config/config_schema.cpp and config_tight_schema.cpp; PLAN.yaml:
/// plan::plan_schema in src/plan/config_schema.cpp and config_sites.cpp, docs/plan.md; the
/// mechanism is plnav/core/schema.hpp):
///  1. add the field to the options struct with its default written in the documented unit
///     (a named constant if the stored value is SI: `kDefaultRollPitch_deg = 2.0`, converted
///     once, never a rounded SI literal next to a documented value);
///  2. add ONE line to the section's function in the schema, where it should print, e.g.
///       v.number("max_node_interval_s", o.max_node_interval_s,
///                {limits::kMinNodeInterval_s, limits::kMaxDuration_s}, "s",
///                "extra nodes inside position outages");
///     with the typed call: number / scaled (documented in deg, mg, ..., stored SI: a
///     schema::Scale) / integer / boolean / choice ({{"word", Enum::kValue}, ...}) / text /
///     path / vec3 / int_list, or custom (own read and write lambdas) for an irregular value.
///     The doc line is required (an empty one fails every test that reads the file). That one
///     line reads the key (range and unit in the message, FILE:LINE: key.path), admits it in
///     the section's unknown-key check, prints it in the resolved configuration (describe)
///     and lists it in the docs table. A check that involves two keys goes after reading
///     (check_key_pairs in src/fgo/config/config.cpp). A physical plausibility limit goes into
///     limits.hpp, additively;
///  3. run scripts/update-docs-keys.sh (regenerates the docs/fgo.md table; CI compares them)
///     and, for a new limit, add it to docs/limits.md;
///  4. test one good value and one refused value (assert the file:line of the error); the
///     print/parse-back test (tests/fgo/fuse_schema_test.cpp) covers the key once its fixture
///     sets a non-default value and expect_same compares the field.
/// Files not yet on a schema (scenario, ...) read keys with the typed calls below
/// after a check_keys(...) listing every allowed name, and keep their docs tables by hand.

#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace plnav::yaml {

/// 1-based line of a node, 0 when yaml-cpp has no mark for it (e.g. a node built in code).
long line_of(const YAML::Node& n);

/// Parses a YAML file; a missing/unreadable file or a syntax error is an InputError with the
/// file (and the line of the syntax error).
YAML::Node load_file(const std::string& path);
/// Parses YAML text; source_name names it in errors.
YAML::Node load_text(const std::string& text, const std::string& source_name);

/// An allowed interval of a number: [min, max], or (min, max] when min_open.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool zero_too = false;  ///< 0 is accepted besides the interval (0 = off / noiseless).
  bool contains(double v) const {
    return (zero_too && v == 0.0) || ((min_open ? v > min : v >= min) && v <= max);
  }
  /// "[0.001, 3600] s", "(0, 1000] m/s", ">= 0".
  std::string describe(std::string_view unit) const;
};
/// (0, max]: strictly positive.
inline Range positive(double max = std::numeric_limits<double>::infinity()) {
  return {0.0, max, true};
}
/// [0, max].
inline Range nonneg(double max = std::numeric_limits<double>::infinity()) {
  return {0.0, max, false};
}
/// [min, max]: a lower plausibility limit (limits.hpp) as well as an upper one.
inline Range between(double min, double max) {
  return {min, max, false};
}
/// 0 (off, noiseless, "from the file") or [min, max].
inline Range zero_or(double min, double max) {
  return {min, max, false, true};
}

/// Strict access to one file. A Reader carries the key path of the section it reads (prefix);
/// at("solver") gives the Reader of a sub-section. All map arguments are taken by const
/// reference, so a missing key never gets inserted.
class Reader {
 public:
  explicit Reader(std::string file, std::string prefix = {})
      : file_(std::move(file)), prefix_(std::move(prefix)) {}
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }
  /// The Reader of a sub-section: its key paths are prefix.section.key.
  Reader at(const std::string& section) const { return Reader(file_, path_of(section)); }
  /// prefix.key (key alone when the prefix is empty).
  std::string path_of(const std::string& key) const;

  /// Throws InputError(file, line of at, message).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const;
  /// Throws InputError(file, line of at, "prefix.key: message").
  [[noreturn]] void fail_key(const YAML::Node& at, const std::string& key,
                             const std::string& message) const;

  /// Throws unless map is a map whose keys are plain words, unique, and all in allowed.
  /// where names the section in messages (default: the prefix, or "the top level").
  void check_keys(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                  const std::string& where = {}) const;
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                  const std::string& where = {}) const;
  /// map[key], throwing "missing key" when absent.
  YAML::Node require(const YAML::Node& map, const std::string& key,
                     const std::string& where = {}) const;
  /// Line of the key itself (a block map value's mark is its first entry, one line below).
  long key_line(const YAML::Node& map, const std::string& key) const;

  // --- One node; `what` is the key (relative to the prefix) named in messages -------------
  double number(const YAML::Node& n, const std::string& what) const;
  double number(const YAML::Node& n, const std::string& what, const Range& range,
                std::string_view unit) const;
  long integer(const YAML::Node& n, const std::string& what) const;
  long integer(const YAML::Node& n, const std::string& what, long min, long max) const;
  bool boolean(const YAML::Node& n, const std::string& what) const;
  /// Any scalar (may be empty).
  std::string string(const YAML::Node& n, const std::string& what) const;
  /// A non-empty scalar, trimmed.
  std::string text(const YAML::Node& n, const std::string& what) const;
  /// One of the allowed words.
  std::string choice(const YAML::Node& n, const std::string& what,
                     std::initializer_list<std::string_view> allowed) const;
  std::string choice(const YAML::Node& n, const std::string& what,
                     const std::vector<std::string_view>& allowed) const;
  /// A list of exactly size numbers.
  Eigen::VectorXd numbers(const YAML::Node& n, long size, const std::string& what) const;
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& what) const;
  /// Each component in range.
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& what, const Range& range,
                       std::string_view unit) const;

  // --- map[key] when present, else def (def is not range-checked: it is the documented one) --
  double number(const YAML::Node& map, const std::string& key, double def, const Range& range,
                std::string_view unit) const;
  long integer(const YAML::Node& map, const std::string& key, long def, long min, long max) const;
  bool boolean(const YAML::Node& map, const std::string& key, bool def) const;
  std::string string(const YAML::Node& map, const std::string& key, const std::string& def) const;
  std::string choice(const YAML::Node& map, const std::string& key, const std::string& def,
                     std::initializer_list<std::string_view> allowed) const;
  Eigen::Vector3d vec3(const YAML::Node& map, const std::string& key, const Eigen::Vector3d& def,
                       const Range& range, std::string_view unit) const;

  // --- Short forms of number(map, key, def, range, unit) -----------------------------------
  double number_or(const YAML::Node& map, const std::string& key, double def) const;
  double positive_or(const YAML::Node& map, const std::string& key, double def) const;
  double nonneg_or(const YAML::Node& map, const std::string& key, double def) const;

 private:
  std::string file_;
  std::string prefix_;
};

}  // namespace plnav::yaml
