#include "plnav/gnss/clock_jumps.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plnav/core/gps_time.hpp"
#include "plnav/core/median.hpp"

namespace plnav {
namespace {

/// Largest step taken for a clock reset (ms): u-blox resets by 1 ms; a few in one gap are
/// possible, a second's worth is not.
constexpr double kMaxStep_ms = 1000.0;

}  // namespace

const char* to_string(ClockJumpKind k) {
  switch (k) {
    case ClockJumpKind::kNone:
      return "none";
    case ClockJumpKind::kJump:
      return "jump";
    case ClockJumpKind::kUndecidable:
      return "undecidable";
    default:
      return "no_signals";
  }
}

ClockJumpDetector::ClockJumpDetector(ClockJumpOptions o) : opt_(o) {}

void ClockJumpDetector::restart(const Ref& r) {
  // The drift of the old reference stays the best guess (a reset changes the clock, not its
  // rate); only a never-known drift stays unknown.
  double drift = 0.0;
  if (fitted_drift(&drift)) {
    carried_drift_m_s_ = drift;
    has_carried_drift_ = true;
  }
  history_.clear();
  history_.push_back(r);
}

bool ClockJumpDetector::fitted_drift(double* drift_m_s) const {
  if (history_.size() < 2 || !(history_.back().t_s - history_.front().t_s > 0.0)) return false;
  double mt = 0.0, mc = 0.0;
  for (const Ref& r : history_)
    mt += r.t_s, mc += r.clock_m;
  mt /= double(history_.size());
  mc /= double(history_.size());
  double stt = 0.0, stc = 0.0;
  for (const Ref& r : history_)
    stt += (r.t_s - mt) * (r.t_s - mt), stc += (r.t_s - mt) * (r.clock_m - mc);
  *drift_m_s = stc / stt;
  return true;
}

ClockJumpDecision ClockJumpDetector::add(double t_s, const std::vector<double>& offsets_m,
                                         double position_budget_m) {
  ClockJumpDecision d;
  d.total_ms = total_ms_;
  if (offsets_m.empty()) return d;
  // Coarse clocks with the jumps found so far removed.
  std::vector<double> x(offsets_m);
  for (double& v : x)
    v -= static_cast<double>(total_ms_) * kClockJump_m;
  // The upper median: for an even count the larger middle value, no averaging of two steps.
  const double median = upper_median(x);
  if (history_.empty()) {  // the first epoch is the reference
    d.kind = ClockJumpKind::kNone;
    restart({t_s, median, position_budget_m});
    return d;
  }
  // Prediction: the latest reference plus the drift fitted to the reference history (least
  // squares slope); with one reference the drift is unknown.
  const Ref& last = history_.back();
  double drift = 0.0, drift_budget = opt_.unknown_drift_m_s;
  if (fitted_drift(&drift)) {
    drift_budget = opt_.drift_budget_m_s;
  } else if (has_carried_drift_) {
    drift = carried_drift_m_s_;
    drift_budget = opt_.drift_budget_m_s;
  }
  const double gap_s = t_s - last.t_s;
  const double predicted = last.clock_m + drift * gap_s;
  d.budget_m = opt_.base_budget_m + position_budget_m + last.position_budget_m +
               drift_budget * std::abs(gap_s);
  const double delta = median - predicted;
  // A step of more than kMaxStep_ms is no clock reset (and would not fit the counters).
  if (!(std::abs(delta) <= kMaxStep_ms * kClockJump_m)) {
    d.kind = ClockJumpKind::kUndecidable;
    d.why =
        fmt::format("the coarse clock stepped by {:.4g} m, more than {} ms", delta, kMaxStep_ms);
    restart({t_s, median, position_budget_m});
    return d;
  }
  const long n = std::lround(delta / kClockJump_m);
  d.remainder_m = std::abs(delta - static_cast<double>(n) * kClockJump_m);
  const Ref here{t_s, median - static_cast<double>(n) * kClockJump_m, position_budget_m};
  auto undecidable = [&](std::string why) {
    d.kind = ClockJumpKind::kUndecidable;
    d.why = std::move(why);
    restart({t_s, median, position_budget_m});
    return d;
  };
  if (d.budget_m >= 0.5 * kClockJump_m)
    return undecidable(
        fmt::format("the prediction's error budget {:.0f} m (gap {:.1f} s) reaches half a jump",
                    d.budget_m, gap_s));
  // A receiver clock reset steps every signal alike; one signal off on its own (a gross error of
  // that signal) must not hide or fake a step: at least two thirds must agree.
  size_t agree = 0;
  for (double v : x)
    agree += std::lround((v - predicted) / kClockJump_m) == n;
  if (3 * agree < 2 * x.size())
    return undecidable(
        fmt::format("only {} of the epoch's {} signals step by {} ms", agree, x.size(), n));
  if (d.remainder_m > d.budget_m)
    return undecidable(fmt::format(
        "the step leaves {:.0f} m after rounding to {} ms, more than the budget {:.0f} m",
        d.remainder_m, n, d.budget_m));
  if (n != 0) {
    d.kind = ClockJumpKind::kJump;
    d.step_ms = static_cast<int>(n);
    total_ms_ += n;
    d.total_ms = total_ms_;
  } else {
    d.kind = ClockJumpKind::kNone;
  }
  history_.push_back(here);
  while (static_cast<int>(history_.size()) > std::max(opt_.drift_epochs, 2))
    history_.pop_front();
  return d;
}

std::vector<ClockJumpEvent> clock_jumps_in_series(const std::vector<double>& times_s,
                                                  const std::vector<double>& clock_m,
                                                  const ClockJumpOptions& o) {
  std::vector<ClockJumpEvent> out;
  ClockJumpDetector det(o);
  for (size_t k = 0; k < times_s.size() && k < clock_m.size(); ++k) {
    const ClockJumpDecision d = det.add(times_s[k], {clock_m[k]});
    if (d.kind == ClockJumpKind::kJump || d.kind == ClockJumpKind::kUndecidable)
      out.push_back({times_s[k], d.step_ms, d.kind});
  }
  return out;
}

std::string describe_clock_jumps(const std::vector<ClockJumpEvent>& jumps) {
  std::string s = std::to_string(jumps.size());
  if (jumps.empty()) return s;
  s += " (t = ";
  for (size_t k = 0; k < jumps.size(); ++k) {
    if (k) s += ", ";
    s += GpsTime::from_seconds(jumps[k].t_s).to_string(1);
    s += jumps[k].kind == ClockJumpKind::kJump ? fmt::format(" {:+d} ms", jumps[k].step_ms)
                                               : std::string(" undecidable");
    if (k == 7 && jumps.size() > 8) {
      s += fmt::format(", ... {} more", jumps.size() - 8);
      break;
    }
  }
  return s + ")";
}

}  // namespace plnav
