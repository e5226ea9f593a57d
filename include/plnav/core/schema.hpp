#pragma once
/// @file schema.hpp
/// One declaration per configuration key. A schema is a function that calls a Visitor once per
/// key, in file order, with the key's name, the field it lives in, its range, unit and doc line:
///
///   void my_schema(schema::Visitor& v, MyConfig& c) {
///     v.section("solver", [&] {
///       v.number("max_node_interval_s", c.max_node_interval_s,
///                {limits::kMinNodeInterval_s, limits::kMaxDuration_s}, "s",
///                "extra nodes inside position outages");
///     });
///   }
///
/// The same declaration then drives every use of the key (visitors below):
///  - YamlRead: YAML -> fields through yaml::Reader (FILE:LINE: key.path: message errors; the
///    unknown-key check of each section lists exactly the declared names);
///  - YamlWrite: fields -> valid YAML of every key (the resolved configuration; it parses back
///    to the same fields);
///  - Catalogue: one row per key (path, unit, default, range, doc line) -> the docs tables.
/// A key without a doc line is refused by the Catalogue (std::logic_error), so a key added
/// without documentation fails the docs test.
///
/// Defaults are the values the fields hold before reading (the options struct's own, or a
/// caller's defaults struct): the schema never repeats them.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "plnav/core/yaml_reader.hpp"

namespace plnav::schema {

/// A key documented (and written) in one unit and stored in another, usually SI:
/// stored = to_si(documented). The range given with the key is in the documented unit; si is
/// the plausible range of the stored value, checked after the conversion (default: any).
struct Scale {
  double (*to_si)(double);
  double (*from_si)(double);
  yaml::Range si = {};
};

/// An irregular key (a map, a path-or-list, "all" or a list, ...): its own reading and writing.
struct Custom {
  std::string_view unit;   ///< docs unit column
  std::string_view range;  ///< docs range column (what values are accepted)
  std::string_view doc;    ///< doc line (required)
  /// Reads the key's value (present in section); r is the section's reader (prefix = section).
  std::function<void(const yaml::Reader& r, const YAML::Node& section, const YAML::Node& value)>
      read;
  /// The value to print; nullopt prints nothing (e.g. "from the header" when absent).
  std::function<std::optional<YAML::Node>()> write;
  std::string_view default_text = {};  ///< docs default column, when not write()'s text
  bool read_first = false;  ///< read before every other key of the file (e.g. receiver classes)
};

/// A choice's words and the values they stand for.
template <class E>
using Choices = std::initializer_list<std::pair<std::string_view, E>>;

/// The interface a schema calls. name is relative to the enclosing section.
class Visitor {
 public:
  virtual ~Visitor() = default;
  /// A nested map of keys (`solver:`).
  virtual void section(std::string_view name, const std::function<void()>& body) = 0;
  /// Keys that only matter when relevant (e.g. coupling: tight): the writer prints them only
  /// then; they are read and documented always.
  virtual void when(bool relevant, const std::function<void()>& body) {
    (void)relevant;
    body();
  }
  virtual void number(std::string_view name, double& field, const yaml::Range& range,
                      std::string_view unit, std::string_view doc) = 0;
  /// A number documented in unit and stored as scale.to_si(value).
  virtual void scaled(std::string_view name, double& si_field, const Scale& scale,
                      const yaml::Range& range, std::string_view unit, std::string_view doc) = 0;
  virtual void integer(std::string_view name, int& field, long min, long max, std::string_view unit,
                       std::string_view doc) = 0;
  virtual void boolean(std::string_view name, bool& field, std::string_view doc) = 0;
  /// Any text (may be empty).
  virtual void text(std::string_view name, std::string& field, std::string_view doc) = 0;
  /// A file name; relative names are taken relative to the YAML file (empty: none).
  virtual void path(std::string_view name, std::string& field, std::string_view doc) = 0;
  /// [x, y, z], each component in range.
  virtual void vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
                    std::string_view unit, std::string_view doc) = 0;
  /// A list of integers, each in [min, max].
  virtual void int_list(std::string_view name, std::vector<int>& field, long min, long max,
                        std::string_view doc) = 0;
  virtual void custom(std::string_view name, const Custom& key) = 0;
  /// One of words; index is the current word's (-1: none), set by a reader.
  virtual void choice_index(std::string_view name, const std::vector<std::string_view>& words,
                            int& index, std::string_view doc) = 0;

  /// One of the words of choices, stored as its value (an enum, or the word itself).
  template <class E>
  void choice(std::string_view name, E& field, Choices<std::type_identity_t<E>> choices,
              std::string_view doc) {
    std::vector<std::string_view> words;
    int index = -1;
    for (const auto& [word, value] : choices) {
      if (index < 0 && value == field) index = static_cast<int>(words.size());
      words.push_back(word);
    }
    choice_index(name, words, index, doc);
    if (index >= 0) field = choices.begin()[index].second;
  }
};

/// The shortest decimal text of x that reads back as x ("0.1", "2", "1e-10").
std::string number_text(double x);
/// The shortest decimal text d of scale.from_si(si) with scale.to_si(d) == si exactly (a value
/// that came from a documented one prints as that one: 2 deg, not 2.0000000000000004).
std::string scaled_text(double si, const Scale& scale);
/// A YAML scalar node holding number_text(x).
YAML::Node number_node(double x);

/// Reads a YAML map into the fields a schema declares. run(schema) reads in three passes:
/// the top-level unknown-key check, the read_first keys, every other key in declaration order.
/// Each present section is checked for unknown or repeated keys before its keys are read.
class YamlRead final : public Visitor {
 public:
  /// file names errors and anchors relative paths; prefix is root's key path in its file.
  YamlRead(YAML::Node root, std::string file, std::string prefix = {});
  void run(const std::function<void(Visitor&)>& schema);

  void section(std::string_view name, const std::function<void()>& body) override;
  void number(std::string_view name, double& field, const yaml::Range& range, std::string_view unit,
              std::string_view doc) override;
  void scaled(std::string_view name, double& si_field, const Scale& scale, const yaml::Range& range,
              std::string_view unit, std::string_view doc) override;
  void integer(std::string_view name, int& field, long min, long max, std::string_view unit,
               std::string_view doc) override;
  void boolean(std::string_view name, bool& field, std::string_view doc) override;
  void text(std::string_view name, std::string& field, std::string_view doc) override;
  void path(std::string_view name, std::string& field, std::string_view doc) override;
  void vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
            std::string_view unit, std::string_view doc) override;
  void int_list(std::string_view name, std::vector<int>& field, long min, long max,
                std::string_view doc) override;
  void custom(std::string_view name, const Custom& key) override;
  void choice_index(std::string_view name, const std::vector<std::string_view>& words, int& index,
                    std::string_view doc) override;

 private:
  enum class Pass { kNames, kFirst, kRead };
  /// The value of name in the current section when this pass reads it (else undefined).
  YAML::Node value(std::string_view name, bool read_first = false);
  struct Frame {
    YAML::Node map;
    yaml::Reader r;
  };
  std::vector<Frame> stack_;
  Pass pass_ = Pass::kRead;
  std::vector<std::string> names_;  ///< kNames: the declared names of the section
};

/// Writes the fields a schema declares as a YAML block map (sections nested, lists and small
/// maps in flow style).
class YamlWrite final : public Visitor {
 public:
  YamlWrite();
  /// The text of everything visited so far (closes the map).
  std::string str();

  void section(std::string_view name, const std::function<void()>& body) override;
  void when(bool relevant, const std::function<void()>& body) override;
  void number(std::string_view name, double& field, const yaml::Range& range, std::string_view unit,
              std::string_view doc) override;
  void scaled(std::string_view name, double& si_field, const Scale& scale, const yaml::Range& range,
              std::string_view unit, std::string_view doc) override;
  void integer(std::string_view name, int& field, long min, long max, std::string_view unit,
               std::string_view doc) override;
  void boolean(std::string_view name, bool& field, std::string_view doc) override;
  void text(std::string_view name, std::string& field, std::string_view doc) override;
  void path(std::string_view name, std::string& field, std::string_view doc) override;
  void vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
            std::string_view unit, std::string_view doc) override;
  void int_list(std::string_view name, std::vector<int>& field, long min, long max,
                std::string_view doc) override;
  void custom(std::string_view name, const Custom& key) override;
  void choice_index(std::string_view name, const std::vector<std::string_view>& words, int& index,
                    std::string_view doc) override;

 private:
  void put(std::string_view name, const YAML::Node& value);
  YAML::Emitter out_;
  bool closed_ = false;
};

/// One row of the docs table of keys.
struct KeyRow {
  std::string path;  ///< dotted, e.g. "solver.max_node_interval_s"
  std::string unit, default_text, range, doc;
};

/// Lists every declared key with its default (the visited fields' values), unit, range and
/// doc line. Throws std::logic_error for a key without a doc line or declared twice.
class Catalogue final : public Visitor {
 public:
  const std::vector<KeyRow>& rows() const { return rows_; }
  /// A markdown table (| key | unit | default | range | meaning |) of the rows whose path
  /// keep(path) accepts.
  std::string markdown(const std::function<bool(const std::string&)>& keep) const;

  void section(std::string_view name, const std::function<void()>& body) override;
  void number(std::string_view name, double& field, const yaml::Range& range, std::string_view unit,
              std::string_view doc) override;
  void scaled(std::string_view name, double& si_field, const Scale& scale, const yaml::Range& range,
              std::string_view unit, std::string_view doc) override;
  void integer(std::string_view name, int& field, long min, long max, std::string_view unit,
               std::string_view doc) override;
  void boolean(std::string_view name, bool& field, std::string_view doc) override;
  void text(std::string_view name, std::string& field, std::string_view doc) override;
  void path(std::string_view name, std::string& field, std::string_view doc) override;
  void vec3(std::string_view name, Eigen::Vector3d& field, const yaml::Range& range,
            std::string_view unit, std::string_view doc) override;
  void int_list(std::string_view name, std::vector<int>& field, long min, long max,
                std::string_view doc) override;
  void custom(std::string_view name, const Custom& key) override;
  void choice_index(std::string_view name, const std::vector<std::string_view>& words, int& index,
                    std::string_view doc) override;

 private:
  void add(std::string_view name, std::string_view unit, std::string default_text,
           std::string range, std::string_view doc);
  std::string prefix_;
  std::vector<KeyRow> rows_;
};

/// doc with the text between `<!-- BEGIN GENERATED name -->` and `<!-- END GENERATED name -->`
/// (each on its own line) replaced by text; std::runtime_error when the markers are missing.
std::string replace_generated(const std::string& doc, std::string_view name,
                              const std::string& text);
/// The text between those markers (std::runtime_error when missing).
std::string generated_part(const std::string& doc, std::string_view name);

}  // namespace plnav::schema
