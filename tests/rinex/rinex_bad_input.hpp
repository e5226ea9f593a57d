#pragma once
/// @file rinex_bad_input.hpp
/// What the RINEX readers' bad-input tests (observation and navigation files) share: a text cut
/// into lines and joined again, written to a temporary file, and the InputError expected of a
/// reader at a given line.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"

namespace plnav::test {

/// The lines of text (without their '\n').
inline std::vector<std::string> rbi_lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

/// The lines, each ended by '\n'.
inline std::string rbi_join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines)
    out += l + "\n";
  return out;
}

/// Writes text to `file_name` in the temporary folder `dir_name` and returns its path.
inline std::string rbi_write_temp(const std::string& dir_name, const std::string& file_name,
                                  const std::string& text) {
  const auto dir = test::temp_dir(dir_name);
  const std::string path = (dir / file_name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Expects read(path) to throw an InputError naming path and the 1-based `line`, its message
/// containing `what` (and the path itself when message_names_path).
template <class Read>
void rbi_expect_error(Read read, const std::string& path, const std::string& name, long line,
                      const std::string& what, bool message_names_path) {
  try {
    read(path);
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << name;
    EXPECT_EQ(e.line(), line) << name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << name << ": " << e.what();
    if (message_names_path) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << name;
    }
  }
}

}  // namespace plnav::test
