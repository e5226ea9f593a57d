#pragma once
/// @file clock_jumps.hpp
/// Millisecond receiver clock jumps (docs/reliability.md "Receiver clock jumps"). u-blox
/// receivers keep |dt| < 0.5 ms by resetting their clock by 1 ms, applied to code and phase alike
/// while Doppler stays continuous: every pseudorange of that receiver steps by c·1 ms =
/// 299792.458 m, and so do all single differences (rover − base) of the epoch, with the sign of
/// the receiver (which one jumped cannot be told from the differences).
///
/// The detector is causal (each decision uses the current and earlier epochs only), so a
/// fixed-lag smoother can use it as well as a batch: per epoch the caller gives, per signal, the
/// coarse clock `o_i = observed pseudorange − modelled range at an approximate antenna position`
/// (m); the detector predicts the coarse clock from the earlier (repaired) epochs with their
/// drift, rounds the difference to whole milliseconds, and accepts a jump when at least two
/// thirds of the epoch's signals round to the median's step and the median's remainder lies
/// inside the prediction's error budget. Units: metres, seconds (continuous GPS seconds).

#include <deque>
#include <string>
#include <vector>

#include "plnav/core/constants.hpp"

namespace plnav {

/// The step of every pseudorange when a receiver clock is reset by 1 ms: c · 1e-3 s (m).
inline constexpr double kClockJump_m = kSpeedOfLight_m_s * 1e-3;

/// Error budget of the coarse-clock prediction (docs/reliability.md "Receiver clock jumps").
/// The remainder after rounding must stay inside budget = base_budget_m + the caller's position
/// budget of this and the reference epoch + drift uncertainty x gap; an epoch whose budget
/// reaches half a jump (kClockJump_m / 2) cannot be rounded uniquely: undecidable.
struct ClockJumpOptions {
  /// Code noise, multipath and NLOS (metres to 100 m) and the error of an LS position used as
  /// the approximate antenna (metres, 100s of m for a poor fix): 1 km, 150 times below half a
  /// jump.
  double base_budget_m = 1000.0;
  /// Error of the extrapolated drift once two epochs are in (m/s): the slope over the last
  /// drift_epochs repaired coarse clocks (white noise of metres at 1 Hz: < 1 m/s), plus drift
  /// changes (a walking u-blox F9P: up to 0.8 m/s from epoch to epoch, DESIGN.md §4c).
  double drift_budget_m_s = 10.0;
  /// |drift| before any is known (m/s): two free-running TCXOs of ±5 ppm (1500 m/s each).
  double unknown_drift_m_s = 3000.0;
  /// Coarse clocks (after repair) in the drift fit.
  int drift_epochs = 10;
};

/// What the detector decided for one epoch.
enum class ClockJumpKind {
  kNone,         ///< No jump (every signal rounds to 0 ms).
  kJump,         ///< A jump of step_ms (≠ 0) whole milliseconds.
  kUndecidable,  ///< Budget ≥ half a jump, or < 2/3 of the signals agree: the reference restarts.
  kNoSignals,    ///< No signal: nothing to decide, the reference is kept.
};
const char* to_string(ClockJumpKind k);

struct ClockJumpDecision {
  ClockJumpKind kind = ClockJumpKind::kNoSignals;
  int step_ms = 0;  ///< This epoch's jump (signed whole ms), kJump only.
  long total_ms = 0;  ///< Sum of the jumps so far incl. this one: repair = − total_ms·kClockJump_m.
  double remainder_m = 0.0;  ///< |median − prediction − step·kClockJump_m| (m).
  double budget_m = 0.0;     ///< The budget the remainder was judged against (m).
  std::string why;           ///< kUndecidable: the reason (for warnings).
};

/// Feeds epochs in time order; one decision per epoch.
class ClockJumpDetector {
 public:
  explicit ClockJumpDetector(ClockJumpOptions o = {});
  /// t_s: epoch time (continuous GPS s, increasing); offsets_m: the coarse clock of each signal
  /// (observed − modelled, m, finite); position_budget_m: how far the approximate antenna used
  /// for the offsets may be from the true one (m): 0 for the epoch's own LS fix (its error is
  /// in base_budget_m), speed x age for an older one.
  ClockJumpDecision add(double t_s, const std::vector<double>& offsets_m,
                        double position_budget_m = 0.0);
  long total_ms() const { return total_ms_; }

 private:
  struct Ref {
    double t_s, clock_m, position_budget_m;
  };
  void restart(const Ref& r);
  /// Least-squares slope of history_ (m/s); false with fewer than two distinct times.
  bool fitted_drift(double* drift_m_s) const;
  ClockJumpOptions opt_;
  std::deque<Ref> history_;  // repaired coarse clocks, oldest first
  long total_ms_ = 0;
  double carried_drift_m_s_ = 0.0;  // the drift before the last restart
  bool has_carried_drift_ = false;
};

/// A jump found in a clock series (plnav ls, the TC measurement path).
struct ClockJumpEvent {
  double t_s = 0.0;
  int step_ms = 0;  ///< 0 for an undecidable epoch.
  ClockJumpKind kind = ClockJumpKind::kJump;
};

/// Jumps in a per-epoch clock series (e.g. the LS clock of each epoch with a position, m): the
/// detector with one offset per epoch and the epoch's own fix (position budget 0). times_s
/// increasing, same size as clock_m.
std::vector<ClockJumpEvent> clock_jumps_in_series(const std::vector<double>& times_s,
                                                  const std::vector<double>& clock_m,
                                                  const ClockJumpOptions& o = {});

/// "2 (t = 1234.000 s +1 ms, 1300.000 s -1 ms)": count and list (times as given, s).
std::string describe_clock_jumps(const std::vector<ClockJumpEvent>& jumps);

}  // namespace plnav
