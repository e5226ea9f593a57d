#pragma once
/// @file yaml_strict.hpp
/// Strict YAML access for PLAN.yaml: unknown and duplicate keys are errors, numbers must be
/// finite numbers, every error names the file and the 1-based line of the offending node.
/// (A local reader: src/sim/yaml_read.hpp is private to plnav_sim and accepts duplicate keys,
/// src/gnss/pl_config.cpp keeps its reader in an anonymous namespace.)

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace plnav::plan::yaml {

/// 1-based line of a node, 0 when yaml-cpp has no mark for it.
long line_of(const YAML::Node& n);

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const;
  /// Throws unless n is a map whose keys are unique and all in allowed.
  void check_keys(const YAML::Node& n, std::initializer_list<std::string_view> allowed,
                  const std::string& where) const;
  YAML::Node require(const YAML::Node& n, const std::string& key, const std::string& where) const;

  double number(const YAML::Node& n, const std::string& what) const;
  long integer(const YAML::Node& n, const std::string& what) const;
  bool boolean(const YAML::Node& n, const std::string& what) const;
  std::string text(const YAML::Node& n, const std::string& what) const;
  /// A list of exactly `size` numbers.
  Eigen::VectorXd numbers(const YAML::Node& n, long size, const std::string& what) const;
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& what) const;
  /// n[key] as a number in [lo, hi] when present, else def.
  double number_or(const YAML::Node& n, const std::string& key, double def, double lo,
                   double hi) const;

 private:
  std::string file_;
};

}  // namespace plnav::plan::yaml
