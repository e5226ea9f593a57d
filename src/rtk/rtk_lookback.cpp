// run_rtk (the streaming filter over a run) and its success_rate_lookback (docs/rtk.md
// "Ambiguity resolution"): in post-processing an epoch whose
// set passed the ratio test and the validation but not a success-rate test is reported fixed
// when the next epoch's reported fix holds every one of its DDs (same signal and reference
// arcs) at the same integer. Applied from the last epoch backwards, a run of such epochs that
// ends in a fix passing every test inherits that fix's confirmation, one epoch at a time.
#include <algorithm>

#include "rtk_engine.hpp"

namespace plnav::rtk {

std::vector<std::array<long, 5>> eng_fix_dds(const EngFix& fix, const std::vector<EngSignal>& sig,
                                             const std::vector<long>& arc_number) {
  std::vector<std::array<long, 5>> dds;
  for (size_t i = 0; i < fix.sig_k.size(); ++i) {
    const int k = sig[fix.sig_k[i]].key, r = sig[fix.sig_ref[i]].key;
    dds.push_back(
        {k, r, arc_number[k], arc_number[r], static_cast<long>(fix.z_cyc(static_cast<long>(i)))});
  }
  return dds;
}

RtkEpochSolution::PendingFix eng_pending(const EngFix& fix, const std::vector<EngSignal>& sig,
                                         const std::vector<long>& arc_number) {
  RtkEpochSolution::PendingFix p;
  p.p_ecef_m = fix.p_ecef_m;
  p.cov_ecef_m2 = fix.cov_m2;
  p.ratio = fix.ratio;
  p.partial = fix.partial;
  p.dds = eng_fix_dds(fix, sig, arc_number);
  return p;
}

long eng_apply_lookback(std::vector<RtkEpochSolution>& epochs) {
  long upgraded = 0;
  for (size_t k = epochs.size(); k-- > 1;) {
    RtkEpochSolution& e = epochs[k - 1];
    const RtkEpochSolution& next = epochs[k];
    if (e.quality != Quality::kFloat || e.pending.dds.empty() || next.quality != Quality::kFixed)
      continue;
    const auto in_next = [&next](const std::array<long, 5>& d) {
      return std::find(next.fixed_dds.begin(), next.fixed_dds.end(), d) != next.fixed_dds.end();
    };
    if (!std::all_of(e.pending.dds.begin(), e.pending.dds.end(), in_next)) continue;
    e.quality = Quality::kFixed;
    e.p_ecef_m = e.pending.p_ecef_m;
    e.cov_ecef_m2 = e.pending.cov_ecef_m2;
    e.ratio = e.pending.ratio;
    e.n_fixed = static_cast<int>(e.pending.dds.size());
    e.fixed_dds = e.pending.dds;
    ++upgraded;
  }
  return upgraded;
}

RtkRun run_rtk(const std::vector<CarrierEpoch>& epochs, const Eigen::Vector3d& base_ecef_m,
               const RtkOptions& opt) {
  RtkFilter f(base_ecef_m, opt);
  RtkRun run;
  run.epochs.reserve(epochs.size());
  for (const auto& e : epochs) {
    run.epochs.push_back(f.update(e));
    if (run.first_fix_epoch < 0 && run.epochs.back().quality == Quality::kFixed) {
      run.first_fix_epoch = static_cast<int>(run.epochs.size()) - 1;
    }
  }
  run.counts = f.counts();
  if (opt.success_rate_lookback) {
    const long up = eng_apply_lookback(run.epochs);
    run.counts["fix_lookback"] = up;
    run.counts["epochs_fixed"] += up;
    run.counts["epochs_float"] -= up;
    for (const RtkEpochSolution& s : run.epochs)  // the upgraded epochs' subsets
      if (s.quality == Quality::kFixed && !s.pending.dds.empty() && s.pending.partial)
        ++run.counts["partial_fixes"];
    run.first_fix_epoch = -1;
    for (size_t k = 0; k < run.epochs.size() && run.first_fix_epoch < 0; ++k)
      if (run.epochs[k].quality == Quality::kFixed) run.first_fix_epoch = static_cast<int>(k);
  }
  return run;
}

}  // namespace plnav::rtk
