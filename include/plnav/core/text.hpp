#pragma once
/// @file text.hpp
/// Strict parsing of fixed-column and delimited text fields (RINEX, CSV, .pos).
/// Nothing here accepts trailing garbage: "12.3x" is invalid, not 12.3.

#include <string>
#include <string_view>
#include <vector>

namespace plnav {

/// Outcome of parsing one field.
enum class FieldStatus { kOk, kBlank, kInvalid };

/// Removes leading and trailing spaces, tabs, CR and LF.
std::string_view trim(std::string_view s);

/// Parses a floating-point field. Accepts Fortran exponents ("1.5D-03", "1.5d-03") as RINEX
/// navigation files use. Blank (all spaces) gives kBlank and leaves out untouched.
/// "nan"/"inf" are kInvalid: no input file of plnav may carry them.
FieldStatus parse_double(std::string_view field, double& out);
/// Parses a decimal integer field (optional sign); blank gives kBlank.
FieldStatus parse_int(std::string_view field, long& out);

/// Characters [pos, pos+len) of line, clipped to the line (a short line gives a short or empty
/// view rather than an exception: RINEX writers drop trailing blanks).
std::string_view column(std::string_view line, size_t pos, size_t len);

/// Splits on any of the delimiter characters; consecutive delimiters give empty fields unless
/// merge is true (whitespace-separated formats).
std::vector<std::string_view> split(std::string_view s, std::string_view delims, bool merge);

/// A number for a message: %g-like with 6 significant digits ("1e+308", "0.001", "12.5"), so
/// an absurd input never prints as hundreds of digits; "nan"/"inf" as such.
std::string format_number(double v);
/// A field quoted for a message: the text itself when at most max_chars long, else its first
/// max_chars characters and "... (N characters)".
std::string quote_field(std::string_view s, size_t max_chars = 40);

}  // namespace plnav
