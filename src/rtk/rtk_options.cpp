// Option names and the once-only validation of the RTK and slip-detector options.
#include <cmath>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/rtk/rtk.hpp"

namespace plnav::rtk {
namespace {

// Throws unless lo <= v <= hi and v is finite; name is the docs/rtk.md key.
void require_range(double v, double lo, double hi, const char* name) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw InputError(fmt::format("rtk option {} = {} outside [{}, {}]", name, v, lo, hi));
  }
}

}  // namespace

const char* to_string(Mode m) {
  return m == Mode::kStatic ? "static" : "kinematic";
}

const char* to_string(ArMode m) {
  switch (m) {
    case ArMode::kOff:
      return "off";
    case ArMode::kContinuous:
      return "continuous";
    case ArMode::kInstantaneous:
      return "instantaneous";
    case ArMode::kFixAndHold:
      return "fix-and-hold";
  }
  return "?";
}

const char* to_string(Quality q) {
  switch (q) {
    case Quality::kNone:
      return "none";
    case Quality::kFixed:
      return "fixed";
    case Quality::kFloat:
      return "float";
    case Quality::kCode:
      return "code";
  }
  return "?";
}

const char* to_string(CodeNoise c) {
  return c == CodeNoise::kModel ? "model" : "measured";
}

void SlipOptions::validate() const {
  require_range(doppler_threshold_cyc, 0.0, 1e6, "slips.doppler_threshold_cyc");
  require_range(doppler_noise_factor, 0.0, 100.0, "slips.doppler_noise_factor");
  require_range(geometry_free_threshold_m, 0.0, 1e3, "slips.geometry_free_threshold_m");
  require_range(geometry_free_rate_m_s, 0.0, 1.0, "slips.geometry_free_rate_m_s");
  require_range(code_phase_threshold_m, 0.0, 1e6, "slips.code_phase_threshold_m");
  require_range(max_gap_s, 0.0, 86400.0, "slips.max_gap_s");
}

void RtkOptions::validate() const {
  require_range(ratio_threshold, 1.0, 1e3, "ratio_threshold");
  require_range(min_success_rate, 0.0, 1.0, "min_success_rate");
  require_range(partial_min_success_rate, 0.0, 1.0, "partial_min_success_rate");
  if (min_fix_ambiguities < 1 || min_fix_ambiguities > 200) {
    throw InputError(
        fmt::format("rtk option min_fix_ambiguities = {} outside [1, 200]", min_fix_ambiguities));
  }
  if (min_lock_epochs < 1 || min_lock_epochs > 100000) {
    throw InputError(
        fmt::format("rtk option min_lock_epochs = {} outside [1, 100000]", min_lock_epochs));
  }
  if (fix_confirm_epochs < 1 || fix_confirm_epochs > 1000) {
    throw InputError(
        fmt::format("rtk option fix_confirm_epochs = {} outside [1, 1000]", fix_confirm_epochs));
  }
  require_range(min_fix_elevation_rad, 0.0, 1.5707963267948966, "min_fix_elevation");
  require_range(phase_sigma_a_m, 0.0, 1.0, "phase_sigma_a_m");
  require_range(phase_sigma_b_m, 0.0, 1.0, "phase_sigma_b_m");
  if (phase_sigma_a_m + phase_sigma_b_m <= 0.0) {
    throw InputError("rtk options phase_sigma_a_m and phase_sigma_b_m are both 0");
  }
  require_range(code_phase_ratio, 1.0, 1e4, "code_phase_ratio");
  require_range(code_noise_prior_factor, 1.0, 1e4, "code_noise_prior_factor");
  require_range(pl_phase_sigma_m, 1e-5, 1.0, "pl_phase_sigma_m");
  require_range(ambiguity_rw_cyc_sqrt_s, 0.0, 1e3, "ambiguity_rw_cyc_sqrt_s");
  // 1e3 m: wider makes SD variances of ~1e13 cycles² next to mm-level DDs (precision lost).
  require_range(initial_ambiguity_sigma_m, 1e-3, 1e3, "initial_ambiguity_sigma_m");
  require_range(position_rw_m_sqrt_s, 0.0, 1e6, "position_rw_m_sqrt_s");
  if (hold_min_fix_epochs < 1 || hold_min_fix_epochs > 100000) {
    throw InputError(fmt::format("rtk option hold_min_fix_epochs = {} outside [1, 100000]",
                                 hold_min_fix_epochs));
  }
  require_range(hold_sigma_cyc, 1e-6, 10.0, "hold_sigma_cyc");
  require_range(max_innovation_m, 1e-3, 1e6, "max_innovation_m");
  if (postfit_sigma_factor != 0.0)
    require_range(postfit_sigma_factor, 2.0, 1e3, "postfit_sigma_factor");
  slips.validate();
}

}  // namespace plnav::rtk
