#pragma once
/// @file text_lines.hpp
/// Line numbers in a text, for tests that expect an InputError at a given file:line.

#include <algorithm>
#include <string>

namespace plnav::test {

/// 1-based number of the line of `text` that holds the first occurrence of `needle`; -1 when
/// needle does not occur.
inline long line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  return at == std::string::npos ? -1 : 1 + std::count(text.begin(), text.begin() + at, '\n');
}

}  // namespace plnav::test
