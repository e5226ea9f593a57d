// The one measurement-assembly path of the TC (plnav/gnss/signal_epochs.hpp) on the simulated
// default: the single differences as the TC's earlier own conversion built them (that
// conversion, reading D1C from the RINEX files and the satellite velocity from the ephemeris
// itself, is kept here as the reference), the undifferenced rows at the simulated truth, and
// the bad inputs of issue 21.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "exp_fixture.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/median.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/gnss/signal_epochs.hpp"

namespace plnav {
namespace {

struct Sim {
  exp::Experiment e;
  exp::LoadedRecording rec;
  static const Sim& get() {
    static const Sim s = [] {
      Sim x;
      x.e = exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
      x.rec = exp::load_recording(x.e);
      return x;
    }();
    return s;
  }
};

LsRunOptions row_options(const exp::Experiment& e) {
  LsRunOptions lo = e.ls;
  lo.selection.all_pls = true;
  lo.keep_rows = true;
  return lo;
}

double rinex_value(const RinexObs& f, const ObsEpoch& e, const SatId& sat, const char* code) {
  const int col = f.header.find(system_letter(sat.sys), obs_code(code));
  if (col < 0) return std::nan("");
  for (const SatObservations& s : e.sats)
    if (s.sat == sat)
      return size_t(col) < s.values.size() ? s.values[size_t(col)].value : std::nan("");
  return std::nan("");
}

// The earlier conversion (src/exp/tc_inputs.cpp before issue 21): D1C and the L1 wavelength
// fixed, the satellite velocity from its own ephemeris evaluation at the base's transmit time.
struct OldRate {
  bool ok = false;
  double observed_m_s = 0.0, constant_m_s = 0.0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};
OldRate old_rate(const LsInputs& in, const LsEpochResult& r, const LsMeasurement& m) {
  OldRate o;
  const double dr = rinex_value(*in.rover, in.rover->epochs[r.rover_epoch], m.id, "D1C");
  const double db = rinex_value(*in.base, in.base->epochs[r.base_epoch], m.id, "D1C");
  if (!std::isfinite(dr) || !std::isfinite(db)) return o;
  o.observed_m_s = -(kSpeedOfLight_m_s / kFreqL1_Hz) * (dr - db);
  if (m.kind == TransmitterKind::kSatellite) {
    const Eigen::Vector3d to_sat = m.tx_ecef_m - in.base_ecef_m;
    const SatStateResult st =
        in.ephemeris->sat_state(m.id, r.time - to_sat.norm() / kSpeedOfLight_m_s);
    if (!st) return o;
    o.v = st.state->velocity_ecef_m_s;
    o.constant_m_s = to_sat.normalized().dot(o.v);
  }
  o.ok = true;
  return o;
}

TEST(SignalEpochs, SingleDifferencesAsTheEarlierConversion) {
  const Sim& s = Sim::get();
  const LsInputs in = exp::ls_inputs(s.rec);
  const LsRunOptions lo = row_options(s.e);
  const LsRun ls = run_least_squares(in, lo);
  SignalRowCounts cnt;
  SignalRowOptions o;
  o.doppler_sigma_m_s = 0.07;
  const std::vector<GnssEpoch> ep = signal_epochs(ls, in, lo, o, &cnt);
  ASSERT_EQ(ep.size(), ls.epochs.size());  // every rover epoch has a base epoch
  double max_dv = 0.0, max_dc = 0.0;
  long rates = 0;
  for (size_t k = 0; k < ep.size(); ++k) {
    const LsEpochResult& r = ls.epochs[k];
    ASSERT_FALSE(ep[k].undifferenced);
    ASSERT_EQ(ep[k].pseudoranges.size(), r.rows.size());
    EXPECT_EQ(ep[k].clock_jump_ms, 0);  // no rover−base jump in this seed: rows unrepaired
    size_t j = 0;
    for (size_t i = 0; i < r.rows.size(); ++i) {
      const LsMeasurement& m = r.rows[i];
      const PseudorangeRow& p = ep[k].pseudoranges[i];
      const bool pl = m.kind == TransmitterKind::kPseudolite;
      // Bit for bit: the same terms as before.
      EXPECT_EQ(p.signal, pl ? m.pl->id : m.id.to_string());
      EXPECT_EQ(p.bias, pl ? RowBias::kPlHardware : RowBias::kNone);
      EXPECT_EQ(p.observed_m, m.observed_m);
      EXPECT_EQ(p.constant_m, m.correction_m - m.tropo_at_linearisation_m);
      EXPECT_EQ(p.range_scale, 1.0 + m.tropo_per_m);
      EXPECT_EQ(p.sigma_m, m.sigma_m);
      EXPECT_EQ(p.tx_ecef_m, m.tx_ecef_m);
      const OldRate old = old_rate(in, r, m);
      if (!old.ok) continue;
      ASSERT_LT(j, ep[k].range_rates.size());
      const RangeRateRow& rr = ep[k].range_rates[j++];
      EXPECT_EQ(rr.signal, p.signal);
      EXPECT_EQ(rr.observed_m_s, old.observed_m_s);  // same Doppler, same L1 wavelength
      EXPECT_EQ(rr.sigma_m_s, 0.07);
      // The velocity now comes from the row's own ephemeris evaluation (rover transmit time,
      // rotated into the reception frame): the rotation is ω·τ ≈ 5e-6 rad of 3.9 km/s, ~2 cm/s
      // per component; the transmit times differ by the rover clock (< 1 ms here) at < 1 m/s²,
      // < 1 mm/s. The base-side constant sees the same change along the line of sight.
      max_dv = std::max(max_dv, (rr.tx_vel_m_s - old.v).norm());
      max_dc = std::max(max_dc, std::abs(rr.constant_m_s - old.constant_m_s));
      ++rates;
    }
    EXPECT_EQ(j, ep[k].range_rates.size());
  }
  std::cout << fmt::format(
      "SD rows: {} range rates; max |dv_tx| {:.4f} m/s, max |d const| {:.5f} "
      "m/s against the earlier conversion\n",
      rates, max_dv, max_dc);
  EXPECT_GT(rates, 500);  // 111 epochs x 6 signals
  EXPECT_LT(max_dv, 0.05);
  // The SD constant and u_r·v_tx change by the same amount up to (u_r − u_b)·dv: baseline/range
  // (1e-5) of cm/s; alone the constant moves by u_b·dv (< dv).
  EXPECT_LT(max_dc, 0.05);
  EXPECT_EQ(cnt.range_rates, rates);
  EXPECT_EQ(cnt.skipped.count("doppler_missing"), 0u);
}

/// The upper median; NaN for no values.
double median_of(std::vector<double> v) {
  return v.empty() ? std::nan("") : upper_median(std::move(v));
}

/// The SPP inputs of the simulated default (no base).
LsInputs spp_inputs(const exp::LoadedRecording& rec) {
  LsInputs in = exp::ls_inputs(rec);
  in.base = nullptr;
  in.base_ecef_m = Eigen::Vector3d::Zero();
  return in;
}

const TruthPoint* truth_at(const exp::LoadedRecording& rec, double t_s) {
  const auto it =
      std::lower_bound(rec.truth.begin(), rec.truth.end(), t_s - 0.002,
                       [](const TruthPoint& p, double t) { return p.time.seconds() < t; });
  if (it == rec.truth.end() || std::abs(it->time.seconds() - t_s) > 0.002) return nullptr;
  return &*it;
}

// Undifferenced rows at the simulated truth: the satellite residuals observed − constant −
// |tx − p| of an epoch are the receiver clock plus noise, so they share one value; the range
// rates at the true antenna velocity share one drift, and the clock moves by that drift.
TEST(SignalEpochs, UndifferencedRowsShareOneClockAtTheTruth) {
  const Sim& s = Sim::get();
  const LsInputs in = spp_inputs(s.rec);
  const LsRunOptions lo = row_options(s.e);
  const LsRun ls = run_least_squares(in, lo);
  ASSERT_FALSE(ls.single_difference);
  SignalRowCounts cnt;
  SignalRowOptions o;
  o.doppler_sigma_m_s = 0.05;
  const std::vector<GnssEpoch> ep = signal_epochs(ls, in, lo, o, &cnt);
  ASSERT_EQ(ep.size(), ls.epochs.size());
  double max_spread = 0.0, max_rate_spread = 0.0, max_step = 0.0;
  std::vector<double> rate_spreads;
  double prev_t = 0.0, prev_clock = 0.0, prev_drift = 0.0;
  long n = 0, pl_rows = 0;
  for (const GnssEpoch& e : ep) {
    ASSERT_TRUE(e.undifferenced);
    const TruthPoint* t = truth_at(s.rec, e.t_s);
    if (!t) continue;
    std::vector<double> res, rate;
    for (const PseudorangeRow& p : e.pseudoranges) {
      EXPECT_GT(p.sigma_m, 0.0);
      if (p.pseudolite) {  // their own clock state, named by the PL
        EXPECT_EQ(p.bias, RowBias::kPlClock);
        EXPECT_EQ(p.bias_name, p.signal);
        ++pl_rows;
        continue;
      }
      EXPECT_EQ(p.bias, RowBias::kNone);  // GPS only
      res.push_back(p.observed_m - p.constant_m - (p.tx_ecef_m - t->p_ant_ecef_m).norm());
    }
    for (const RangeRateRow& q : e.range_rates) {
      if (q.tx_vel_m_s.isZero()) continue;  // a PL: its clock drift is unknown
      const Eigen::Vector3d u = (q.tx_ecef_m - t->p_ant_ecef_m).normalized();
      rate.push_back(q.observed_m_s - (u.dot(q.tx_vel_m_s - t->v_ant_ecef_m_s) - q.constant_m_s));
    }
    if (res.size() < 4 || rate.size() < 4) continue;
    std::sort(res.begin(), res.end());
    std::sort(rate.begin(), rate.end());
    const double clock = res[res.size() / 2], drift = rate[rate.size() / 2];
    max_spread = std::max(max_spread, res.back() - res.front());
    max_rate_spread = std::max(max_rate_spread, rate.back() - rate.front());
    rate_spreads.push_back(rate.back() - rate.front());
    if (n > 0 && e.t_s - prev_t < 1.5)
      max_step = std::max(
          max_step, std::abs(clock - prev_clock - 0.5 * (drift + prev_drift) * (e.t_s - prev_t)));
    prev_t = e.t_s;
    prev_clock = clock;
    prev_drift = drift;
    ++n;
  }
  std::cout << fmt::format(
      "UD rows at the truth: {} epochs, {} PL rows; max spread of the satellite residuals {:.2f} "
      "m, of the range rates {:.3f} m/s (median {:.3f}); max |clock step − drift·dt| {:.2f} m; "
      "{} clock jumps\n",
      n, pl_rows, max_spread, max_rate_spread, median_of(rate_spreads), max_step,
      cnt.clock_jumps.size());
  EXPECT_GT(n, 100);
  EXPECT_GT(pl_rows, 100);
  // Bounds (measured seed 1: 3.9 m, 1.19 m/s with median 0.18 m/s, 1.7 m): the simulated u-blox
  // code noise and 1 m rover multipath plus the Klobuchar and Saastamoinen model errors against
  // the simulator's atmosphere, the range between 4 satellites; the FLL Doppler noise and the
  // speed-dependent Doppler multipath (up to 0.19 m/s, sim/receiver_class.cpp) as the range of
  // 4. A clock model error (a wrong sign of c·dt_sat or of its drift: km, m/s) breaks them all.
  EXPECT_LT(max_spread, 10.0);
  EXPECT_LT(max_rate_spread, 2.0);
  EXPECT_LT(median_of(rate_spreads), 0.6);
  EXPECT_LT(max_step, 5.0);
}

// Unsynchronised PLs in one receiver: with a clock unknown per PL (pl_clock_per_pl) each PL row
// is absorbed by its own unknown, so the LS fixes are those of the satellites alone; and the
// rows of a PL with a clock state carry no range rate (its oscillator offset has no state).
TEST(SignalEpochs, PerPlClocksLeaveTheLsFixesToTheSatellites) {
  const Sim& s = Sim::get();
  const LsInputs in = spp_inputs(s.rec);
  LsRunOptions with = row_options(s.e);
  with.pl_clock_per_pl = true;
  LsRunOptions without = row_options(s.e);
  without.selection.all_pls = false;
  without.selection.pls.clear();
  const LsRun a = run_least_squares(in, with), b = run_least_squares(in, without);
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  long both = 0, pl_rows = 0;
  double max_diff_m = 0.0;
  for (size_t k = 0; k < a.epochs.size(); ++k) {
    for (const LsMeasurement& m : a.epochs[k].rows)
      pl_rows += m.kind == TransmitterKind::kPseudolite ? 1 : 0;
    if (!has_position(a.epochs[k].status) || !has_position(b.epochs[k].status)) continue;
    max_diff_m = std::max(max_diff_m,
                          (a.epochs[k].solution.p_ecef_m - b.epochs[k].solution.p_ecef_m).norm());
    ++both;
  }
  EXPECT_GT(pl_rows, 100);
  EXPECT_GT(both, 100);
  // Both iterate to LsOptions::convergence_m (1e-4 m) along different paths.
  EXPECT_LT(max_diff_m, 1e-3);
  SignalRowCounts cnt;
  const std::vector<GnssEpoch> ep = signal_epochs(a, in, with, SignalRowOptions{}, &cnt);
  long pl_rates = 0;
  for (const GnssEpoch& e : ep)
    for (const RangeRateRow& r : e.range_rates)
      pl_rates += r.tx_vel_m_s.isZero() ? 1 : 0;
  EXPECT_EQ(pl_rates, 0);
  EXPECT_EQ(cnt.skipped["doppler_pl_clock_drift_unknown"], pl_rows);
}

// Bad input: a rover file without D1C keeps its pseudoranges and counts the missing range rates.
TEST(SignalEpochs, RoverWithoutDopplerKeepsThePseudoranges) {
  const Sim& s = Sim::get();
  RinexObs rover = s.rec.rover;
  for (auto& [letter, types] : rover.header.obs_types)
    for (ObsCode& c : types)
      if (c == obs_code("D1C")) c = obs_code("D1W");  // no D1C column any more
  LsInputs in = spp_inputs(s.rec);
  const LsRunOptions lo = row_options(s.e);
  SignalRowCounts with, without;
  const LsRun a = run_least_squares(in, lo);
  (void)signal_epochs(a, in, lo, SignalRowOptions{}, &with);
  in.rover = &rover;
  const LsRun b = run_least_squares(in, lo);
  (void)signal_epochs(b, in, lo, SignalRowOptions{}, &without);
  // Seed 1: 444 satellite range rates (the PL rows, with clock states, never carry one).
  EXPECT_GT(with.range_rates, 400);
  EXPECT_EQ(without.range_rates, 0);
  EXPECT_EQ(without.pseudoranges, with.pseudoranges);
  const long pl_rows = with.skipped["doppler_pl_clock_drift_unknown"];
  EXPECT_GT(pl_rows, 100);
  EXPECT_EQ(without.skipped["doppler_missing"], with.pseudoranges - pl_rows);
}

// Bad input: a nav file without one satellite: its signals never become rows, counted by name.
TEST(SignalEpochs, NavWithoutASatelliteIsCountedByName) {
  const Sim& s = Sim::get();
  const SatId gone{GnssSystem::kGps, 29};
  std::vector<KeplerEphemeris> records;
  for (const auto& r : s.rec.nav.ephemerides)
    if (!(r.sat == gone)) records.push_back(r);
  ASSERT_LT(records.size(), s.rec.nav.ephemerides.size());
  const EphemerisStore without(records);
  LsInputs in = spp_inputs(s.rec);
  in.ephemeris = &without;
  const LsRunOptions lo = row_options(s.e);
  const LsRun ls = run_least_squares(in, lo);
  SignalRowCounts cnt;
  for (const GnssEpoch& e : signal_epochs(ls, in, lo, SignalRowOptions{}, &cnt))
    for (const PseudorangeRow& p : e.pseudoranges)
      EXPECT_NE(p.signal, "G29");
  // Every rover epoch with a G29 code is one count.
  long with_code = 0;
  for (const ObsEpoch& e : s.rec.rover.epochs)
    if (std::isfinite(rinex_value(s.rec.rover, e, gone, "C1C"))) ++with_code;
  ASSERT_GT(with_code, 0);
  EXPECT_EQ(cnt.no_ephemeris["G29"], with_code);
  EXPECT_EQ(cnt.no_ephemeris.size(), 1u);
}

// Bad input: a PL without clock_bias_m and no PL clock state: an error naming pl.yaml, the
// entry's line and the PL; with the state the same file runs.
TEST(SignalEpochs, PlWithoutAClockModelIsAnErrorWithoutPlClockStates) {
  const Sim& s = Sim::get();
  std::string text = test::read_file(test::simulated_default() / "pl.yaml");
  size_t at = 0;
  while ((at = text.find("    clock_bias_m: 0.0\n")) != std::string::npos)
    text.erase(at, std::string("    clock_bias_m: 0.0\n").size());
  const PlConfig pl = parse_pl_config(text, "pl.yaml");
  ASSERT_EQ(pl.pseudolites.size(), 2u);
  ASSERT_FALSE(pl.pseudolites[0].clock_bias_given);
  LsInputs in = spp_inputs(s.rec);
  in.pl_config = &pl;
  const LsRunOptions lo = row_options(s.e);
  const LsRun ls = run_least_squares(in, lo);
  SignalRowOptions o;
  o.estimate_pl_clock = false;
  try {
    (void)signal_epochs(ls, in, lo, o);
    FAIL() << "no error for a PL without clock_bias_m";
  } catch (const InputError& e) {
    const std::string what = e.what();
    const std::string where = fmt::format("pl.yaml:{}", pl.pseudolites[0].line);
    EXPECT_NE(what.find(where), std::string::npos) << what;
    EXPECT_NE(what.find("PL01"), std::string::npos) << what;
    EXPECT_NE(what.find("clock_bias_m"), std::string::npos) << what;
  }
  o.estimate_pl_clock = true;
  long pl_rows = 0;
  for (const GnssEpoch& e : signal_epochs(ls, in, lo, o))
    for (const PseudorangeRow& p : e.pseudoranges)
      if (p.pseudolite) {
        ++pl_rows;
        EXPECT_EQ(p.bias, RowBias::kPlClock);
      }
  EXPECT_GT(pl_rows, 100);
  // A synchronised PL (clock_bias_m given, here the sim's 0) runs without a PL clock state.
  const PlConfig given =
      parse_pl_config(test::read_file(test::simulated_default() / "pl.yaml"), "pl.yaml");
  in.pl_config = &given;
  o.estimate_pl_clock = false;
  const LsRun ls2 = run_least_squares(in, lo);
  for (const GnssEpoch& e : signal_epochs(ls2, in, lo, o))
    for (const PseudorangeRow& p : e.pseudoranges)
      EXPECT_EQ(p.bias, RowBias::kNone);
}

}  // namespace
}  // namespace plnav
