#include "plnav/core/text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace plnav {

namespace {

bool is_trimmed_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

/// from_chars over [first, last) after one optional leading '+' (which from_chars rejects);
/// kInvalid unless every character is consumed and the value is finite.
FieldStatus from_chars_whole(const char* first, const char* last, double& out) {
  if (first != last && *first == '+') {
    ++first;
    // "+-1": from_chars would read the "-1" that follows.
    if (first != last && *first == '-') return FieldStatus::kInvalid;
  }
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || !std::isfinite(v)) return FieldStatus::kInvalid;
  out = v;
  return FieldStatus::kOk;
}

}  // namespace

std::string_view trim(std::string_view s) {
  // A loop instead of find_first_not_of(" \t\r\n"), which libstdc++ runs as one memchr call
  // per character tested: trim runs ~30 times per IMU CSV row (the line, then every field by
  // split_fields and again by parse_double).
  size_t b = 0, e = s.size();
  while (b < e && is_trimmed_space(s[b]))
    ++b;
  while (e > b && is_trimmed_space(s[e - 1]))
    --e;
  return s.substr(b, e - b);
}

FieldStatus parse_double(std::string_view field, double& out) {
  const std::string_view t = trim(field);
  if (t.empty()) return FieldStatus::kBlank;
  if (t.size() > 64) return FieldStatus::kInvalid;
  // Fast path without the copy below (CSV numbers have no Fortran exponent): a field without
  // 'D'/'d' reads the same either way; one with them fails here (from_chars stops at the 'D',
  // or, inside "nan(...d...)", gives a NaN that both paths refuse) and takes the copy.
  if (from_chars_whole(t.data(), t.data() + t.size(), out) == FieldStatus::kOk)
    return FieldStatus::kOk;
  char buf[64];
  size_t n = 0;
  for (char c : t)
    buf[n++] = (c == 'D' || c == 'd') ? 'E' : c;
  return from_chars_whole(buf, buf + n, out);
}

FieldStatus parse_int(std::string_view field, long& out) {
  const std::string_view t = trim(field);
  if (t.empty()) return FieldStatus::kBlank;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+') {
    ++first;
    if (first != last && *first == '-') return FieldStatus::kInvalid;  // "+-5": one sign only
  }
  long v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last) return FieldStatus::kInvalid;
  out = v;
  return FieldStatus::kOk;
}

std::string_view column(std::string_view line, size_t pos, size_t len) {
  if (pos >= line.size()) return {};
  return line.substr(pos, len);
}

std::vector<std::string_view> split(std::string_view s, std::string_view delims, bool merge) {
  std::vector<std::string_view> out;
  // One allocation per line instead of the doubling 1, 2, 4, 8 of a 7-field IMU row: one field
  // more than delimiter characters (merged runs only make this an upper bound). Counted per
  // delimiter with std::count, not find() per character (a memchr call each).
  size_t delimiters = 0;
  for (const char d : delims)
    delimiters += static_cast<size_t>(std::count(s.begin(), s.end(), d));
  out.reserve(1 + delimiters);
  size_t start = 0;
  while (start <= s.size()) {
    // One delimiter: one memchr over the rest of s. libstdc++'s find_first_of calls memchr on
    // `delims` once per character of s, which was a fifth of a 1 h plnav fuse (IMU CSV).
    const size_t end =
        delims.size() == 1 ? s.find(delims.front(), start) : s.find_first_of(delims, start);
    const size_t stop = end == std::string_view::npos ? s.size() : end;
    if (!(merge && stop == start)) out.push_back(s.substr(start, stop - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (merge && !out.empty() && out.back().empty()) out.pop_back();
  return out;
}

std::string format_number(double v) {
  return fmt::format("{:.6g}", v);
}

std::string quote_field(std::string_view s, size_t max_chars) {
  if (s.size() <= max_chars) return std::string(s);
  return fmt::format("{}... ({} characters)", s.substr(0, max_chars), s.size());
}

}  // namespace plnav
