#include "fixed_lag_check.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "plnav/core/gps_time.hpp"

namespace plnav::fgo::detail {

long window_dof(const SlidingWindow& w) {
  const auto& nodes = w.nodes();
  long rows = 0;
  for (const WindowFactor& f : w.prior())
    rows += f.cost->num_residuals();
  for (size_t i = 0; i < nodes.size(); ++i)
    for (const WindowFactor& f : nodes[i]->factors) {
      bool present = true;  // as SlidingWindow::linearise: links of the newest node wait
      for (const auto& b : f.blocks)
        present = present && i + static_cast<size_t>(b.first) < nodes.size();
      if (present) rows += f.cost->num_residuals();
    }
  return rows - static_cast<long>(nodes.size()) * w.dim();
}

void WindowConsistency::warn(double t_s, const std::string& what, SmootherReport& report) {
  ++report.window_inconsistent;
  ++report.trust_warnings;
  if (report.window_inconsistent <= 5)
    report.warnings.push_back("not trustworthy: fixed lag: at " +
                              GpsTime::from_seconds(t_s).to_string(1) + " " + what +
                              ": the estimate no longer explains the data (a divergence, an "
                              "unrepaired clock jump, or sigmas far too small)");
}

void WindowConsistency::add(double t_s, double cost, long dof, SmootherReport& report) {
  if (dof <= 0) return;
  const double chi2 = 2.0 * cost / static_cast<double>(dof);
  chi2_.push_back(chi2);
  report.window_chi2_max = std::max(report.window_chi2_max, chi2);
  if (!(chi2 > kMaxNormalisedChi2)) {
    run_ = 0;
    run_warned_ = false;
    return;
  }
  ++report.window_chi2_above;
  ++run_;
  report.window_chi2_longest_run = std::max(report.window_chi2_longest_run, run_);
  if (run_warned_) return;  // one warning per run of inconsistent updates
  if (chi2 > kAbsurdWindowChi2) {
    run_warned_ = true;
    warn(t_s,
         fmt::format("the window's normalised chi-square is {:.3g} (limit for one update {:.0e})",
                     chi2, kAbsurdWindowChi2),
         report);
  } else if (run_ > persist_) {
    run_warned_ = true;
    warn(t_s,
         fmt::format("the window's normalised chi-square has been above {} for {} consecutive "
                     "updates (more than solver.window_nodes = {})",
                     kMaxNormalisedChi2, run_, persist_),
         report);
  }
}

void WindowConsistency::finish(SmootherReport& report) const {
  if (chi2_.empty()) return;
  std::vector<double> v = chi2_;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  report.window_chi2_median = v[v.size() / 2];
}

}  // namespace plnav::fgo::detail
