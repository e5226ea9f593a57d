#pragma once
// The RTK filter's private state and steps (RtkFilter::Impl), shared by rtk_filter.cpp (epoch
// loop, prediction, arcs), rtk_dd_model.cpp (double-difference rows and the iterated update)
// and rtk_ambiguity_fix.cpp (LAMBDA, partial fixing, validation, hold). Model: docs/rtk.md
// "The estimator".

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/gnss/carrier_rows.hpp"
#include "plnav/rtk/cycle_slips.hpp"
#include "plnav/rtk/rtk.hpp"
#include "rtk_code_model.hpp"

namespace plnav::rtk {

/// Dense key of one signal: SatId::index() * 10 + band (band digit 0..9).
inline int eng_signal_key(const SatId& id, int band) {
  return id.index() * 10 + band;
}
inline constexpr int kEngKeyCount = 1000 * 10;
/// Position states come first in the state vector.
inline constexpr int kEngPos = 3;

struct EngSignal;
/// x = 1/sin²(elevation) of a signal for the code noise's elevation fit (sin floored at sin 5°,
/// the elevation model's floor; 1 for a PL: no elevation model).
double eng_inv_sin2(const EngSignal& s);

/// One signal of the current epoch with what the double differences need.
struct EngSignal {
  const CarrierSat* sat = nullptr;
  const CarrierSignal* sig = nullptr;
  int key = 0;
  int group = -1;        ///< Index into Impl::groups_.
  int state = -1;        ///< State index of its SD ambiguity (phase used), else -1.
  bool phase = false;    ///< Phase usable this epoch (both receivers, arc state live).
  bool code = false;     ///< Code usable this epoch (both receivers).
  bool fixable = false;  ///< May enter ambiguity resolution.
  bool fresh = false;    ///< Its arc started this epoch.
  double lambda_m = 0.0;
  double elevation_rad = 0.0;
  double var_phase_sd_m2 = 0.0;    ///< σ²(rover) + σ²(base) of the undifferenced phase (m²).
  double var_code_sd_m2 = 0.0;     ///< Same for the code (m²), the measured factor applied.
  double var_code_model_m2 = 0.0;  ///< The code variance of the elevation model alone (m²).
  /// The phase variance of the update (m²): var_phase_sd_m2, times the class's measured
  /// correlation factor with phase_correlation.
  double var_phase_update_m2 = 0.0;
  double var_phase_model_m2 = 0.0;  ///< The phase model's SD variance alone (m²).
  double phase_sd_m = 0.0;          ///< λ(Φ_rover − Φ_base) (m).
  double code_sd_m = 0.0;           ///< P_rover − P_base (m).
};

/// Signals differenced against one reference: one system (PLs on GPS L1 join GPS) and band.
struct EngGroup {
  int sys_key = 0;  ///< System index * 10 + band.
  double frequency_hz = 0.0;
  int ref_phase = -1;  ///< Index into Impl::sig_ of the phase reference, -1 if none.
  int ref_code = -1;   ///< Index into Impl::sig_ of the code reference, -1 if none.
};

/// One SD ambiguity state slot (state index kEngPos + slot).
struct EngArc {
  int key = -1;  ///< -1: free slot.
  double last_t_s = 0.0;
  bool half_cycle = false;  ///< Half-cycle flag seen in this arc: float only.
  long epochs = 0;          ///< Epochs this arc has been updated.
  /// Fix-and-hold: the reference arc (signal key, arc number) its DD was held against, once;
  /// -1: not held.
  int held_ref_key = -1;
  long held_ref_arc = 0;
};

/// The outcome of one ambiguity-resolution attempt.
struct EngFix {
  bool fixed = false;
  double ratio = 0.0;
  int n = 0;             ///< Ambiguities fixed.
  bool partial = false;  ///< A subset of the epoch's fixable DDs.
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_m2 = Eigen::Matrix3d::Zero();
  std::vector<int> sig_k, sig_ref;  ///< Per fixed DD: indices into sig_ (signal, reference).
  Eigen::VectorXd z_cyc;            ///< Fixed DD ambiguities (cycles).
};

/// One DD integer of an accepted fix, by signal and arc (for the confirmation of the next).
struct EngFixedDd {
  int key = 0, ref_key = 0;
  long arc = 0, ref_arc = 0;
  double z_cyc = 0.0;
};

struct RtkFilter::Impl {
  Impl(const Eigen::Vector3d& base, const RtkOptions& o);

  RtkEpochSolution update(const CarrierEpoch& e);

  // rtk_filter.cpp: time update and arcs.
  void predict(const CarrierEpoch& e, double dt_s);
  void collect(const CarrierEpoch& e, const std::vector<std::vector<uint32_t>>& bits, int* n_slips);
  int open_arc(int key, double t_s, double init_cyc, double sigma_cyc);
  void close_arc(int slot);
  void retire_old_arcs(double t_s);
  void ensure_capacity(int slots);
  void reset_state();
  void mark_arcs_seen(double t_s);
  /// Feeds this epoch's code minus phase of every arc to the code noise model.
  void measure_code_noise();
  /// The measured code variance factor of signal s (its class's, or from the class's
  /// elevation fit with code_noise_elevation).
  double code_factor_of(const EngSignal& s) const;
  /// Scales P when the measured code variance factor (code_noise measured) or the phase
  /// variance factor (phase_correlation with code_noise measured; phase_noise_measured with
  /// any code_noise) rose above the largest applied so far.
  void inflate_for_code_noise();
  int count_transmitters() const;
  /// The epoch's solution from the updated state: code fallback, float or fixed (and hold).
  void solve_epoch(const CarrierEpoch& e, int n_dd, RtkEpochSolution* out);

  // rtk_dd_model.cpp: references, gate, the iterated update.
  void form_groups();
  void choose_references();
  void gate(const CarrierEpoch& e);
  /// Predicted SD range (m) of sig_[i] with the rover at p_ecef_m.
  double predicted_sd_m(int i, const Eigen::Vector3d& p_ecef_m,
                        Eigen::Vector3d* d_dp = nullptr) const;
  /// Phase and code DD rows; returns the number of phase DD rows.
  int float_update();

  // rtk_postfit.cpp: the post-fit residual test and arc restarts.
  /// SD phase residual (m) of sig_[i] at state x (its receiver clock part is common to a group).
  double sd_phase_residual_m(int i, const Eigen::VectorXd& x) const;
  /// With any DD phase residual at state x beyond k_sigma of its DD sigma, the signal most at
  /// fault (farthest from its group's median); -1 when every DD phase fits. skip_fresh: arcs
  /// started this epoch are left out.
  int phase_outlier(const Eigen::VectorXd& x, double k_sigma, bool skip_fresh) const;
  /// Restarts sig_[i]'s arc from its code (fresh), or drops its phase when it has no code.
  void restart_arc(int i, double t_s);
  /// float_update(), then restarts of arcs failing the post-fit test, each followed by the
  /// update redone from the prior; returns the number of phase DD rows.
  int float_update_postfit(double t_s, int* n_restarts);

  // rtk_ambiguity_fix.cpp.
  EngFix resolve();
  /// partial: a subset after the full set failed (partial_min_success_rate applies too).
  bool try_fix(const std::vector<int>& sk, const std::vector<int>& sr, bool partial, EngFix* fix);
  /// Every DD phase at the state conditioned on the fix (w = Q_a⁻¹ (â − z)) within its bound.
  bool validate_fix(const EngFix& fix, const Eigen::VectorXd& w);
  void hold(const EngFix& fix);
  /// Records an accepted fix (nullptr: none this epoch); true when it is to be reported:
  /// fix_confirm_epochs consecutive accepted sets agreeing on every common DD integer.
  bool confirm_fix(const EngFix* fix);

  // rtk_phase_noise.cpp (phase_noise_measured).
  /// Adds the reported fix's DD phase residuals (at its fixed position and integers) to the
  /// per-class sums of r'R⁻¹r and degrees of freedom.
  void measure_phase_noise(const EngFix& fix);
  /// max(1, k²) of class cls (1 until 20 degrees of freedom).
  double phase_noise_factor(int cls) const;

  void count(const char* what, long n = 1) { counts_[what] += n; }
  double phase_chi2_[CodeNoiseModel::kClasses] = {};  ///< Σ r'R⁻¹r of the fixes' DD phases.
  double phase_dof_[CodeNoiseModel::kClasses] = {};   ///< Σ degrees of freedom.

  RtkOptions opt_;
  Eigen::Vector3d base_ecef_m_;
  SlipDetector slips_;
  CodeNoiseModel code_noise_;  ///< Code variance factor from code minus phase.
  long epoch_index_ = 0;       ///< Epochs processed (time-valid ones).
  /// Per code-noise class: the largest factor the state has been scaled for.
  double code_factor_applied_[CodeNoiseModel::kClasses] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  /// Likewise the largest phase correlation factor applied (phase_correlation).
  double phase_factor_applied_[CodeNoiseModel::kClasses] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

  Eigen::VectorXd x_;  ///< [p_ecef_m (3); SD ambiguities (cycles)].
  Eigen::MatrixXd P_;
  bool has_position_ = false;
  bool has_time_ = false;
  double last_t_s_ = 0.0;
  double spacing_s_ = 0.0;  ///< Smallest positive epoch spacing so far (s).

  std::vector<EngArc> arcs_;
  std::vector<int> slot_of_key_;  ///< kEngKeyCount entries, -1: no arc.
  std::vector<long> arc_number_;  ///< Per key: arcs started so far.

  std::vector<EngSignal> sig_;  ///< This epoch's signals.
  std::vector<EngGroup> groups_;
  std::vector<int> ref_phase_key_;  ///< Per group sys_key: the last phase reference's key.
  std::map<int, int> last_ref_;     ///< sys_key -> last phase reference key.

  int consecutive_fixed_ = 0;
  std::vector<EngFixedDd> last_fix_;  ///< The previous epoch's accepted set (empty: none).
  int fix_streak_ = 0;                ///< Consecutive epochs with agreeing accepted sets.
  int fix_culprit_ = -1;  ///< The first failed validation's culprit this epoch (sig_ index).
  /// success_rate_lookback: this epoch's first set that passed the ratio test and validation
  /// but not a success-rate test (fixed = true when there is one).
  EngFix pending_fix_;
  std::map<std::string, long> counts_;

  // Work matrices of the update (kept to avoid allocations every epoch).
  Eigen::MatrixXd H_, R_;
  Eigen::VectorXd v_;
  std::vector<int> cols_;  ///< State indices the rows touch (positions first).
};

/// success_rate_lookback (rtk_lookback.cpp): upgrades, from the last epoch backwards, each
/// float epoch whose pending set the next (fixed) epoch's set confirms; returns the upgrades.
long eng_apply_lookback(std::vector<RtkEpochSolution>& epochs);

/// The DDs of a fix as RtkEpochSolution stores them (signal key, reference key, arcs, integer).
std::vector<std::array<long, 5>> eng_fix_dds(const EngFix& fix, const std::vector<EngSignal>& sig,
                                             const std::vector<long>& arc_number);

/// A validated set that failed only a success-rate test, as RtkEpochSolution::pending keeps it.
RtkEpochSolution::PendingFix eng_pending(const EngFix& fix, const std::vector<EngSignal>& sig,
                                         const std::vector<long>& arc_number);

}  // namespace plnav::rtk
