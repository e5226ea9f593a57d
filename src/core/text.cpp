#include "plnav/core/text.hpp"

#include <charconv>
#include <cmath>

namespace plnav {

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

FieldStatus parse_double(std::string_view field, double& out) {
  const std::string_view t = trim(field);
  if (t.empty()) return FieldStatus::kBlank;
  if (t.size() > 64) return FieldStatus::kInvalid;
  char buf[65];
  size_t n = 0;
  for (char c : t)
    buf[n++] = (c == 'D' || c == 'd') ? 'E' : c;
  const char* first = buf;
  if (*first == '+') ++first;  // from_chars rejects a leading '+'
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, buf + n, v);
  if (ec != std::errc() || ptr != buf + n || !std::isfinite(v)) return FieldStatus::kInvalid;
  out = v;
  return FieldStatus::kOk;
}

FieldStatus parse_int(std::string_view field, long& out) {
  const std::string_view t = trim(field);
  if (t.empty()) return FieldStatus::kBlank;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+') ++first;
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

}  // namespace plnav
