// The tightly coupled graph's factors as AttachedFactor values (tc_graph.hpp): bias states by
// row, the factors of an epoch, of a link between nodes and the first node's priors. The batch
// and the fixed-lag smoother attach exactly these.
#include <algorithm>
#include <cmath>

#include "plnav/core/error.hpp"
#include "plnav/core/median.hpp"
#include "tc_graph.hpp"

namespace plnav::fgo::detail {

namespace {

const char* bias_kind_text(RowBias k) {
  switch (k) {
    case RowBias::kPlHardware:
      return "GPS-PL hardware bias";
    case RowBias::kSystem:
      return "system bias";
    case RowBias::kPlClock:
      return "PL clock";
    default:
      return "none";
  }
}

}  // namespace

bool bias_estimated(const PseudorangeRow& row, const TightOptions& tight) {
  switch (row.bias) {
    case RowBias::kPlHardware:
      return tight.estimate_pl_bias;
    case RowBias::kSystem:
      return true;
    case RowBias::kPlClock:
      return tight.estimate_pl_clock;
    default:
      return false;
  }
}

std::vector<BiasState> bias_states(const std::vector<GnssEpoch>& epochs, const TightOptions& t) {
  std::vector<BiasState> out;
  for (size_t k = 0; k < epochs.size(); ++k)
    for (const PseudorangeRow& row : epochs[k].pseudoranges) {
      if (!bias_estimated(row, t)) continue;
      const int kind = bias_block_kind(out, row.bias_name);
      if (kind >= 0) {
        if (out[size_t(kind - kBiasBlock)].kind != row.bias)
          throw InputError("fuse: GNSS epoch " + std::to_string(k) + ", signal " + row.signal +
                           ": bias state '" + row.bias_name + "' is both a " +
                           bias_kind_text(out[size_t(kind - kBiasBlock)].kind) + " and a " +
                           bias_kind_text(row.bias));
        continue;
      }
      BiasState s;
      s.name = row.bias_name;
      s.kind = row.bias;
      s.first_epoch = k;
      if (row.bias == RowBias::kPlHardware) {
        s.rw_m_sqrt_s = t.pl_bias_rw_m_sqrt_s;
        s.prior_sigma_m = t.prior_pl_bias_m;
      } else if (row.bias == RowBias::kSystem) {
        s.rw_m_sqrt_s = t.system_bias_rw_m_sqrt_s;
        s.prior_sigma_m = t.prior_system_bias_m;
      } else {
        s.rw_m_sqrt_s = t.pl_clock_rw_m_sqrt_s;
        s.prior_sigma_m = t.prior_pl_clock_m;
      }
      out.push_back(s);
    }
  return out;
}

int bias_block_kind(const std::vector<BiasState>& states, const std::string& name) {
  for (size_t i = 0; i < states.size(); ++i)
    if (states[i].name == name) return kBiasBlock + static_cast<int>(i);
  return -1;
}

void bias_starts_from_signals(const std::vector<GnssEpoch>& epochs,
                              const std::function<Eigen::Vector3d(size_t)>& p_ant_of,
                              std::vector<BiasState>& states) {
  for (BiasState& s : states) {
    if (s.kind != RowBias::kPlClock) continue;
    const GnssEpoch& e = epochs[s.first_epoch];
    const Eigen::Vector3d p = p_ant_of(s.first_epoch);
    std::vector<double> plain, own;
    for (const PseudorangeRow& r : e.pseudoranges) {
      if (r.bias == RowBias::kNone) plain.push_back(clock_residual_m(r, p));
      if (r.bias == RowBias::kPlClock && r.bias_name == s.name)
        own.push_back(clock_residual_m(r, p));
    }
    if (plain.empty() || own.empty()) continue;
    s.start_m = upper_median(std::move(own)) - upper_median(std::move(plain));
  }
}

bool drift_from_signals(const GnssEpoch& e, const Eigen::Vector3d& p_ant,
                        const Eigen::Vector3d& v_ant, double* drift_m_s) {
  std::vector<double> r;
  for (const RangeRateRow& s : e.range_rates) {
    const Eigen::Vector3d los = s.tx_ecef_m - p_ant;
    if (!(los.norm() > 0.0)) continue;
    const Eigen::Vector3d u = los.normalized();
    r.push_back(s.observed_m_s - (u.dot(s.tx_vel_m_s - v_ant) - s.constant_m_s));
  }
  if (r.empty()) return false;
  *drift_m_s = upper_median(std::move(r));
  return true;
}

EpochFactors make_epoch_factors(const GnssEpoch& e, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& omega_b, const FgoOptions& opt,
                                const TightOptions& tight, const std::vector<BiasState>& biases,
                                const ceres::LossFunction* loss) {
  EpochFactors f;
  for (const PseudorangeRow& s : e.pseudoranges) {
    SdPseudorangeData d;
    d.tx_local_m = s.tx_ecef_m - origin;
    d.observed_m = s.observed_m;
    d.constant_m = s.constant_m;
    d.range_scale = s.range_scale;
    d.sigma_m = s.sigma_m * tight.pseudorange_sigma_scale;
    const int bias = bias_estimated(s, tight) ? bias_block_kind(biases, s.bias_name) : -1;
    if (bias >= 0) {
      f.factors.push_back({std::make_unique<SdPseudorangeBiasFactor>(d, opt.lever_arm_frd_m),
                           loss,
                           {{0, kPoseBlock}, {0, kClockBlock}, {0, bias}}});
    } else {
      f.factors.push_back({std::make_unique<SdPseudorangeFactor>(d, opt.lever_arm_frd_m),
                           loss,
                           {{0, kPoseBlock}, {0, kClockBlock}}});
    }
    ++f.pseudoranges;
  }
  if (!tight.use_doppler) return f;
  for (const RangeRateRow& s : e.range_rates) {
    SdRangeRateData d;
    d.tx_local_m = s.tx_ecef_m - origin;
    d.tx_vel_m_s = s.tx_vel_m_s;
    d.omega_b_rad_s = omega_b;
    d.observed_m_s = s.observed_m_s;
    d.constant_m_s = s.constant_m_s;
    d.sigma_m_s = s.sigma_m_s;
    f.factors.push_back({std::make_unique<SdRangeRateFactor>(d, opt.lever_arm_frd_m),
                         loss,
                         {{0, kPoseBlock}, {0, kMotionBlock}, {0, kClockBlock}}});
    ++f.range_rates;
  }
  return f;
}

std::vector<AttachedFactor> make_link_factors(double dt, bool clock_link, const TightOptions& t,
                                              const std::vector<BiasState>& biases) {
  std::vector<AttachedFactor> f;
  if (clock_link)
    f.push_back({std::make_unique<ClockFactor>(dt, t.clock_white_frequency_m_sqrt_s,
                                               t.clock_random_walk_frequency_m_s_sqrt_s),
                 nullptr,
                 {{0, kClockBlock}, {1, kClockBlock}}});
  for (size_t i = 0; i < biases.size(); ++i) {
    const int kind = kBiasBlock + static_cast<int>(i);
    f.push_back({std::make_unique<ScalarRandomWalkFactor>(dt, biases[i].rw_m_sqrt_s),
                 nullptr,
                 {{0, kind}, {1, kind}}});
  }
  return f;
}

std::vector<AttachedFactor> make_first_priors(const Eigen::Vector2d& clock0, const TightOptions& t,
                                              const std::vector<BiasState>& biases) {
  std::vector<AttachedFactor> f;
  f.push_back({std::make_unique<VectorPriorFactor<2>>(
                   clock0, Eigen::Vector2d(t.prior_clock_m, t.prior_clock_drift_m_s)),
               nullptr,
               {{0, kClockBlock}}});
  for (size_t i = 0; i < biases.size(); ++i)
    f.push_back({std::make_unique<VectorPriorFactor<1>>(
                     Eigen::Matrix<double, 1, 1>::Constant(biases[i].start_m),
                     Eigen::Matrix<double, 1, 1>::Constant(biases[i].prior_sigma_m)),
                 nullptr,
                 {{0, kBiasBlock + static_cast<int>(i)}}});
  return f;
}

void set_bias_info(const std::vector<BiasState>& biases, const double* const* values,
                   TightNodeInfo& info) {
  info.bias_m.resize(biases.size());
  info.pl_bias_m = 0.0;
  bool pl_seen = false;
  for (size_t i = 0; i < biases.size(); ++i) {
    info.bias_m[i] = *values[i];
    if (!pl_seen && biases[i].kind == RowBias::kPlHardware) {
      info.pl_bias_m = info.bias_m[i];
      pl_seen = true;
    }
  }
}

void set_bias_names(const std::vector<BiasState>& biases, TightResult& out) {
  out.bias_names.clear();
  out.bias_kinds.clear();
  for (const BiasState& b : biases) {
    out.bias_names.push_back(b.name);
    out.bias_kinds.push_back(b.kind);
  }
}

}  // namespace plnav::fgo::detail
