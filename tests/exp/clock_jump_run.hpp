#pragma once
// The TC run of the clock-jump tests (clock_jump_test.cpp, clock_jump_example_test.cpp): LS rows
// of GPS+2PL -> exp::tc_epochs (the jump detector) -> TC batch and fixed lag from the truth
// start, and the per-node antenna errors against the truth.
#include <algorithm>
#include <cmath>
#include <vector>

#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/init.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav::test_jumps {

/// Per-node 3D antenna error (m) against the truth, at the truth epochs.
struct Errors {
  std::vector<double> t_s, err_m;
  double mean(double from, double to) const {
    double s = 0;
    long n = 0;
    for (size_t k = 0; k < t_s.size(); ++k)
      if (t_s[k] >= from && t_s[k] < to) s += err_m[k], ++n;
    return n ? s / double(n) : std::nan("");
  }
  double max(double from, double to, bool inside = true) const {
    double m = 0;
    for (size_t k = 0; k < t_s.size(); ++k)
      if ((t_s[k] >= from && t_s[k] < to) == inside) m = std::max(m, err_m[k]);
    return m;
  }
};

struct TcRun {
  exp::TcInputCounts counts;
  fgo::TightResult batch, fl;
  Errors batch_err, fl_err;
};

inline Errors errors_of(const std::vector<fgo::NavState>& states, const exp::LoadedRecording& rec,
                        const Eigen::Vector3d& lever, double from_s) {
  Errors e;
  size_t j = 0;
  for (const fgo::NavState& s : states) {
    if (s.t_s < from_s) continue;
    while (j + 1 < rec.truth.size() && rec.truth[j + 1].time.seconds() <= s.t_s + 1e-3)
      ++j;
    if (std::abs(rec.truth[j].time.seconds() - s.t_s) > 1e-3) continue;
    e.t_s.push_back(s.t_s);
    e.err_m.push_back((fgo::antenna_position(s, lever) - rec.truth[j].p_ant_ecef_m).norm());
  }
  return e;
}

/// GPS+2PL (the configuration of the README's TC row), truth start as plnav run.
inline TcRun run_tc(const exp::Experiment& e, const exp::LoadedRecording& rec,
                    fgo::ClockJumps mode = fgo::ClockJumps::kRepair) {
  LsRunOptions lo = e.ls;
  lo.selection.all_pls = false;
  lo.selection.pls = {"PL01", "PL02"};
  lo.keep_rows = true;
  const LsInputs in = exp::ls_inputs(rec);
  const LsRun ls = run_least_squares(in, lo);
  fgo::TightOptions tight = e.fgo.tight;
  tight.clock_jumps = mode;
  TcRun r;
  const std::vector<GnssEpoch> epochs = exp::tc_epochs(ls, in, lo, tight, &r.counts);
  const fgo::NavState init = exp::truth_nav_state(rec.truth.front());
  const fgo::FgoOptions& opt = e.fgo.options;
  r.batch = fgo::run_batch_tight(rec.imu, epochs, init, opt, tight);
  r.fl = fgo::run_fixed_lag_tight(rec.imu, epochs, init, opt, tight);
  const double from = rec.rover.epochs.front().time.seconds() + e.evaluation.start_s;
  r.batch_err = errors_of(r.batch.smoother.states, rec, opt.lever_arm_frd_m, from);
  r.fl_err = errors_of(r.fl.smoother.states, rec, opt.lever_arm_frd_m, from);
  return r;
}

}  // namespace plnav::test_jumps
