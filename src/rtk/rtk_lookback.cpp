// success_rate_lookback (docs/rtk.md "Ambiguity resolution"): in post-processing an epoch whose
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

}  // namespace plnav::rtk
