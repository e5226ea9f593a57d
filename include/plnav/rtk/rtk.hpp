#pragma once
/// @file rtk.hpp
/// Real-time kinematic positioning of a rover against a static base at a known position:
/// double-differenced code and carrier phase of GPS, Galileo, QZSS and pseudolites on every
/// band the rows carry (plnav/gnss/carrier_rows.hpp), an extended Kalman filter whose states
/// are the rover position and one single-difference (rover − base) float ambiguity per
/// transmitter, band and arc (so a change of the reference satellite needs no reset), integer
/// resolution of the double differences by LAMBDA (plnav/rtk/lambda.hpp) with the ratio test
/// and partial fixing, fix-and-hold. Models, estimator choice and every option: docs/rtk.md.
///
/// Frames and units: ECEF (WGS84), metres, seconds; ambiguities in cycles.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/gps_time.hpp"
#include "plnav/gnss/carrier_rows.hpp"
#include "plnav/rtk/cycle_slips.hpp"

namespace plnav::rtk {

/// kKinematic: the position is re-estimated at every epoch (no motion model); kStatic: one
/// position for the whole run.
enum class Mode { kKinematic, kStatic };
/// kOff: float only; kContinuous: fix every epoch from the float filter, the fix not fed back;
/// kInstantaneous: single-epoch ambiguities (the filter forgets them every epoch);
/// kFixAndHold: as continuous, and after hold_min_fix_epochs fixed epochs the fixed
/// ambiguities are fed back as tight pseudo-observations.
enum class ArMode { kOff, kContinuous, kInstantaneous, kFixAndHold };
/// The code variance the filter uses: kModel, the elevation model × code_phase_ratio (RTKLIB's,
/// white); kMeasured, that model times the factor measured from code minus phase over the run
/// (the time-correlated multipath averaged as white noise: docs/rtk.md "Code noise").
enum class CodeNoise { kModel, kMeasured };
/// The RTKLIB .pos Q values.
enum class Quality : int { kNone = 0, kFixed = 1, kFloat = 2, kCode = 4 };
const char* to_string(Mode m);
const char* to_string(ArMode m);
const char* to_string(Quality q);    ///< "none", "fixed", "float", "code".
const char* to_string(CodeNoise c);  ///< "model", "measured".

/// Options, validated once (validate() throws InputError naming the key).
struct RtkOptions {
  Mode mode = Mode::kKinematic;
  ArMode ar = ArMode::kContinuous;
  /// Ratio test: second-best / best squared norm ≥ this to accept a fix (RTKLIB default 3).
  double ratio_threshold = 3.0;
  /// A set is fixed only when LAMBDA's bootstrap success rate (Teunissen 1998, from the float
  /// covariance) is at least this (0 = off, the default: RTKLIB has no such test, and at 0.999
  /// an L1-only run's first fix waits ~9 epochs for the float to converge); with
  /// success_rate_lookback the epochs before such a fix that agree with it are fixed too.
  double min_success_rate = 0.0;
  /// The same test for a partial fix (a subset after the full set failed), where a wrong set
  /// passes the ratio test most easily (few DDs, little redundancy); 0 = off.
  double partial_min_success_rate = 0.999;
  /// Partial fixing: when the full set fails, drop ambiguities (lowest elevation first) while
  /// at least this many remain.
  bool partial_fixing = true;
  int min_fix_ambiguities = 4;
  /// An arc enters ambiguity resolution only after this many epochs in lock (RTKLIB's
  /// pos2-arlockcnt); 1 = from its first epoch.
  int min_lock_epochs = 1;
  /// A fix is reported (Q = 1) only once sets that agree on every common DD integer were
  /// accepted in this many consecutive epochs; before that the epoch is float. 1 = at once.
  int fix_confirm_epochs = 1;
  /// Satellites below this elevation (rad) are used float but not fixed.
  double min_fix_elevation_rad = 0.0;
  /// Undifferenced phase sigma model σ² = a² + b²/sin²(el) (m); RTKLIB's 0.003, 0.003.
  double phase_sigma_a_m = 0.003;
  double phase_sigma_b_m = 0.003;
  /// Code sigma = this × phase sigma (RTKLIB eratio 100).
  double code_phase_ratio = 100.0;
  /// kMeasured: the code variance above times max(1, s²·(1 + ρ)/(1 − ρ) / σ²_model), s² and ρ
  /// the variance and lag-1 correlation of the code-minus-phase arcs measured so far.
  CodeNoise code_noise = CodeNoise::kMeasured;
  /// kMeasured: the factor used for a class (band, pseudolites) until its code noise is
  /// measured.
  double code_noise_prior_factor = 1.0;
  /// The phase variance of the filter's update times g = (1 + ρ)/(1 − ρ), ρ the measured
  /// code-minus-phase lag-1 correlation of the signal's class (code_noise measured; 1 until
  /// measured): carrier multipath comes from the same reflections as the code's and shares its
  /// correlation time, and g is the white variance that averages like it. The residual tests
  /// (post-fit, fix validation) keep the per-epoch variance. false = white phase (RTKLIB).
  bool phase_correlation = false;
  /// code_noise measured: the measured variance as a function of elevation, s²(el) = a +
  /// b/sin²(el) fitted to the code-minus-phase arcs (a, b ≥ 0), so the factor is per signal,
  /// max(1, g·s²(el)/σ²_model(el)), instead of one factor per class relative to the model's
  /// mean (which leaves high satellites over-confident when the error does not follow the
  /// model's elevation shape).
  bool code_noise_elevation = false;
  /// The phase variance (update and residual tests) times max(1, k²), k² the mean squared
  /// DD phase residual of the reported fixes over its model variance per degree of freedom
  /// (per class, satellites by band and PLs; used from 20 degrees of freedom on). A wrong fix
  /// leaves large residuals, so it raises k² (more caution), never lowers it.
  bool phase_noise_measured = false;
  /// Post-processing (run_rtk): an epoch whose set passed the ratio test and the validation but
  /// not a success-rate test (min_success_rate, partial_min_success_rate) is reported fixed when
  /// the next epoch is reported fixed with every DD of that set (same arcs) at the same integer;
  /// applied backwards, so a run of such epochs ending in a fix passing every test is fixed.
  /// Off by default: it labels an epoch with what later epochs knew, so the first fix would no
  /// longer be the forward filter's (RTKLIB's forward mode, issue 22's time-to-first-fix).
  bool success_rate_lookback = false;
  /// Pseudolite undifferenced phase sigma (m), no elevation model (a PL sits near the horizon).
  double pl_phase_sigma_m = 0.005;
  /// Ambiguity random walk (cycles/√s), and the sigma (m, of λN) a new arc starts with.
  double ambiguity_rw_cyc_sqrt_s = 1e-4;
  double initial_ambiguity_sigma_m = 30.0;
  /// Kinematic: position process noise (m/√s); large = no motion model.
  double position_rw_m_sqrt_s = 30.0;
  /// Fix-and-hold: fixed epochs before holding, and the hold pseudo-observation sigma (cycles).
  int hold_min_fix_epochs = 10;
  double hold_sigma_cyc = 0.1;
  /// Innovation gate (m): a DD phase residual beyond this rejects the signal at this epoch.
  double max_innovation_m = 30.0;
  /// Post-fit test: after the float update a DD phase residual beyond this many of its DD
  /// sigmas restarts its arc (worst first) and the update is redone; 0 turns the test off.
  /// 4: a consistent phase fails it with probability < 1e-4 (Gaussian), a 1-cycle slip on L1
  /// (0.19 m) exceeds it at 4 × ~1 cm.
  double postfit_sigma_factor = 4.0;
  SlipOptions slips;
  void validate() const;
};

/// One epoch's solution.
struct RtkEpochSolution {
  GpsTime time;
  double t_s = 0.0;
  Quality quality = Quality::kNone;
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();  ///< Rover antenna (ECEF, m).
  Eigen::Matrix3d cov_ecef_m2 = Eigen::Matrix3d::Zero();
  int n_sats = 0;      ///< Transmitters with a double difference this epoch.
  int n_fixed = 0;     ///< Double-differenced ambiguities fixed (0 unless kFixed).
  double ratio = 0.0;  ///< Ratio-test statistic of the accepted or last tried set.
  double age_s = 0.0;  ///< Rover − base time tag (s).
  int n_slips = 0;     ///< Signals whose arc restarted this epoch.
  /// success_rate_lookback: this float epoch's set that passed the ratio test and validation
  /// but not a success-rate test (empty: none): its fixed position, covariance, ratio and DDs.
  struct PendingFix {
    Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();
    Eigen::Matrix3d cov_ecef_m2 = Eigen::Matrix3d::Zero();
    double ratio = 0.0;
    bool partial = false;  ///< A subset (after the full set failed).
    /// Per DD: signal key, reference key, their arc numbers, the integer (cycles).
    std::vector<std::array<long, 5>> dds;
  };
  PendingFix pending;  ///< Filled only with RtkOptions::success_rate_lookback on.
  /// The DDs of the reported fix (same layout as PendingFix::dds; empty unless kFixed; filled
  /// only with RtkOptions::success_rate_lookback on).
  std::vector<std::array<long, 5>> fixed_dds;
};

/// A whole run.
struct RtkRun {
  std::vector<RtkEpochSolution> epochs;  ///< One per CarrierEpoch, in order.
  /// Counted events: slips per detector ("slip_lli", ...), "reference_changes",
  /// "innovation_rejected", "fix_rejected_ratio", "partial_fixes", "hold_updates", ...
  std::map<std::string, long> counts;
  int first_fix_epoch = -1;  ///< Index into epochs of the first kFixed epoch, -1 if none.
};

/// One single-difference ambiguity state, as the filter holds it (for tests and diagnostics).
struct RtkAmbiguityState {
  bool active = false;     ///< False: the filter holds no arc of this signal.
  double value_cyc = 0.0;  ///< Float SD (rover − base) ambiguity (cycles).
  double sigma_cyc = 0.0;  ///< Its standard deviation (cycles).
  long arc = 0;            ///< Arc number of this signal (1 for the first, +1 per restart).
};

/// The streaming estimator: one update per CarrierEpoch, in time order (run_rtk loops over it).
/// Holds the rover position and one SD float ambiguity per (transmitter, band, arc); model and
/// strategy: docs/rtk.md "The estimator".
class RtkFilter {
 public:
  /// base_ecef_m: the base antenna position (ECEF, m). opt is validated here (InputError).
  RtkFilter(const Eigen::Vector3d& base_ecef_m, const RtkOptions& opt);
  ~RtkFilter();
  RtkFilter(RtkFilter&&) noexcept;
  RtkFilter& operator=(RtkFilter&&) noexcept;
  RtkFilter(const RtkFilter&) = delete;
  RtkFilter& operator=(const RtkFilter&) = delete;

  /// Processes one epoch (t_s must increase: an epoch not after the previous one, equal tags
  /// included, is skipped, counted "epochs_bad_time" and "epochs_out_of_order"; a non-finite
  /// t_s is skipped and counted "epochs_bad_time"; both are returned with kNone).
  /// A transmitter or a band of one given twice keeps its first copy ("duplicate_signals").
  RtkEpochSolution update(const CarrierEpoch& e);
  /// Counted events so far (RtkRun::counts; docs/rtk.md lists every key).
  std::map<std::string, long> counts() const;
  /// The SD ambiguity state of (id, band) now.
  RtkAmbiguityState ambiguity(const SatId& id, int band) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// base_ecef_m: the base antenna position (ECEF, m). Epochs without enough double differences
/// fall back to the rows' code fix (kCode) or kNone.
RtkRun run_rtk(const std::vector<CarrierEpoch>& epochs, const Eigen::Vector3d& base_ecef_m,
               const RtkOptions& opt);

}  // namespace plnav::rtk
