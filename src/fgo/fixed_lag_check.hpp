#pragma once
// Internal: the fixed-lag analogue of the batch's cost check (docs/fgo.md "Warnings"), shared by
// the loosely and tightly coupled fixed-lag smoothers. After each update the window's normalised
// chi-square 2·cost / (residuals − parameters) should be ~1 when the stated noise is right; a
// window that stays above kMaxNormalisedChi2 for longer than it holds nodes is not one bad epoch
// passing through (that leaves after window_nodes updates) but a state that no longer explains
// the data: a divergence.
#include <vector>

#include "window.hpp"

namespace plnav::fgo::detail {

/// One update far beyond any noise mismatch: a normalised chi-square of 1e4 is a 100-sigma
/// residual on every row of the window (a 1 ms clock jump left in the data gives ~1e5).
inline constexpr double kAbsurdWindowChi2 = 1e4;

/// Residual rows (factors whose nodes are all in the window, and the prior terms) minus the
/// tangent parameters of the window's nodes: the degrees of freedom solve() saw.
long window_dof(const SlidingWindow& w);

/// Per-update check; fills the window_chi2_* fields and the trust warnings of report.
class WindowConsistency {
 public:
  explicit WindowConsistency(int window_nodes) : persist_(window_nodes) {}
  /// After a solved update at t_s: cost = report.final_cost, dof = window_dof().
  void add(double t_s, double cost, long dof, SmootherReport& report);
  /// Median into the report.
  void finish(SmootherReport& report) const;

 private:
  void warn(double t_s, const std::string& what, SmootherReport& report);
  int persist_;
  long run_ = 0;
  bool run_warned_ = false;
  std::vector<double> chi2_;
};

}  // namespace plnav::fgo::detail
