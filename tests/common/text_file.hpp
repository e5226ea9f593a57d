#pragma once
/// @file text_file.hpp
/// Whole-file text for the tests: read a file (an output, a log, a shipped example) into a
/// string and write one; one copy for every test folder (a unity build sees one definition).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace plnav::test {

/// The whole content of the file at p, byte for byte; "" when it cannot be opened.
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

/// Writes text to the file at p (replacing it).
inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream os(p);
  os << text;
}

}  // namespace plnav::test
