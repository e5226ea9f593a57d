#pragma once
/// @file median.hpp
/// The medians every module shares (robust clock, common-mode and ambiguity starts, innovation
/// gates, report figures). Two conventions for an even count, named in the function: the upper
/// median (a value of the sample, the larger of the two middle values) and the mean of the two
/// middle values. Both take the sample by value (pass std::move(v) when v is not needed after).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace plnav {

/// Upper median of v (v non-empty): the middle value of an odd count, the larger of
/// the two middle values of an even one, never an average (a value of v, in v's units).
inline double upper_median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

/// Mean-of-two median of v (v non-empty): the middle value of an odd count, the mean
/// of the two middle values of an even one (in v's units).
inline double mean_of_two_median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 != 0) return hi;
  // After nth_element, v[0, mid) holds the lower half: its largest is the lower middle value.
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

}  // namespace plnav
