#pragma once
/// @file phase_sim.hpp
/// Synthetic carrier phase for the TC phase tests (tc_phase_*_test.cpp) on the
/// drive of tc_drive.hpp, with an independent truth: noisy single-differenced pseudoranges
/// (0.4 m) and carrier phases (5 mm) from TcSky's transmitters, known integer SD ambiguities
/// plus a non-integer receiver phase-bias difference per group (so only double differences are
/// integers), the known relative clock tc_clock_m. Optional (PhaseSimOptions): one
/// transmitter's phase event (a slip, detected or not, a gap, a slip during a gap), a blocked
/// stretch (in the generator, or phase_sim_block on a made run), epochs without phase, a rising
/// transmitter, Gauss-Markov phase multipath.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo::test {

inline constexpr double kPhaseSimLambdaL1_m = 299792458.0 / 1575.42e6;  ///< GPS L1 (m)
inline constexpr double kPhaseSimCodeSigma_m = 0.4;     ///< SD code noise (m, 1 sigma)
inline constexpr double kPhaseSimPhaseSigma_m = 0.005;  ///< SD phase noise (m, 1 sigma)

/// One transmitter's phase event from epoch `epoch` on: no phase in epochs
/// [epoch, epoch + gap_epochs) (code stays), and from epoch + gap_epochs on its ambiguity moves
/// by `cycles` and, with new_arc, its arc is "<id>/1/2" (the slip detector's new arc name).
/// gap_epochs 0 is a slip (new_arc false: an undetected one); cycles 0 with a gap is a gap.
struct PhaseSimEvent {
  int tx = -1;          ///< transmitter index into TcSky (-1: no event)
  int epoch = 0;        ///< first epoch of the event
  int gap_epochs = 0;   ///< epochs without phase from `epoch`
  double cycles = 0.0;  ///< ambiguity jump after the gap (cycles)
  bool new_arc = true;  ///< a new arc name after the gap
};

struct PhaseSimData {
  std::vector<GnssEpoch> epochs;
  /// Per arc name: its SD ambiguity as observed (cycles; integer + group phase bias).
  std::map<std::string, double> n_cyc;
};

/// What phase_sim_make generates beyond the defaults. Every option is off by default, and one
/// that is off draws nothing, so a run without it is the same as before it existed.
struct PhaseSimOptions {
  PhaseSimEvent event;  ///< one transmitter's slip / gap
  /// A blocked stretch generated in place: in epochs [block_from, block_to) only the
  /// transmitters block_keep (indices) are generated (code and phase, nothing drawn for the
  /// others); from block_to on the others' phase is on arc "<id>/1/2" with the same integer (a
  /// re-acquired track; phase_sim_block instead edits a made run and moves the integers).
  int block_from = -1, block_to = -1;
  std::vector<int> block_keep;
  /// No phase row of any transmitter in epochs [no_phase_from, no_phase_to) (code stays; the
  /// phase noise is drawn all the same).
  int no_phase_from = -1, no_phase_to = -1;
  /// Only the transmitters [0, n_tx) of the sky (-1: all); transmitter rise_tx (-1: none) only
  /// from epoch rise_epoch on (nothing drawn for it before: a rising satellite).
  int n_tx = -1;
  int rise_tx = -1, rise_epoch = 0;
  /// Each transmitter's integer drawn at its first row (after the row's code noise) instead of
  /// all of them before the first epoch.
  bool integer_at_first_row = false;
  /// First-order Gauss-Markov phase multipath on every phase (m, 1 sigma, stationary start: each
  /// transmitter's start value drawn right after its integer, before the first epoch or, with
  /// integer_at_first_row, at its first row, which then takes no step; correlation time tau, s;
  /// one step per epoch at 1 Hz, x = ρ x + sigma √(1 − ρ²) w, drawn after the code noise). The
  /// process does not step through the epochs a transmitter is not generated in (blocked, or
  /// before rise_epoch): its value stays where it was and takes one step at its next row, not
  /// the ρ^gap of the time passed (its epochs without phase, no_phase or an event gap, do
  /// step). 0: none.
  double multipath_sigma_m = 0.0, multipath_tau_s = 0.0;
  /// Epochs past the trajectory's end see the antenna where it ends.
  bool clamp_to_trajectory = false;
};

/// n epochs at 1 Hz from t0 (the drive's start): satellite i is "G0<i+1>", the pseudolites
/// "PL01", "PL02" (after the sky's satellites), arcs "<id>/1/1"; each epoch has an LS-like fix
/// metres off.
inline PhaseSimData phase_sim_generate(const Trajectory& traj, const TcSky& sky, double t0, int n,
                                       const PhaseSimOptions& o, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<int> ni(-50000, 50000);
  // Receivers' phase-bias difference (cycles), one per group: not an integer.
  const double bias_gps = 0.37, bias_pl = -0.21;
  const size_t n_tx = o.n_tx < 0 ? sky.tx.size() : size_t(o.n_tx);
  if (n_tx > sky.tx.size()) {
    ADD_FAILURE() << "phase_sim_generate: n_tx " << n_tx << " > the sky's " << sky.tx.size();
    return {};
  }
  const int n_sat = static_cast<int>(std::count(sky.pl.begin(), sky.pl.end(), false));
  const bool mp = o.multipath_sigma_m > 0.0;
  const double rho_gm = mp ? std::exp(-1.0 / o.multipath_tau_s) : 0.0;
  std::vector<double> n_int(n_tx, 0.0), mp_m(n_tx, 0.0);
  std::vector<bool> drawn(n_tx, false);
  if (!o.integer_at_first_row)
    for (size_t i = 0; i < n_tx; ++i) {
      n_int[i] = ni(gen);
      drawn[i] = true;
      if (mp) mp_m[i] = o.multipath_sigma_m * nd(gen);  // stationary start
    }
  const PhaseSimEvent& event = o.event;
  const auto kept = [&](size_t i) {
    return std::find(o.block_keep.begin(), o.block_keep.end(), static_cast<int>(i)) !=
           o.block_keep.end();
  };
  PhaseSimData d;
  for (int k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t_s = t0 + k;
    const double t_truth = o.clamp_to_trajectory ? std::min(e.t_s, traj.end_time_s()) : e.t_s;
    const Eigen::Vector3d p_ant = antenna_position(truth_state(traj, t_truth), kLever);
    const bool blocked = k >= o.block_from && k < o.block_to;
    for (size_t i = 0; i < n_tx; ++i) {
      if (blocked && !kept(i)) continue;
      if (static_cast<int>(i) == o.rise_tx && k < o.rise_epoch) continue;
      const bool pl = sky.pl[i];
      const std::string id = pl ? "PL0" + std::to_string(static_cast<int>(i) - n_sat + 1)
                                : "G0" + std::to_string(i + 1);
      PseudorangeRow p;
      p.signal = id;
      p.pseudolite = pl;
      p.tx_ecef_m = sky.tx[i];
      p.constant_m = -(p.tx_ecef_m - sky.base).norm();
      const double rho = (p.tx_ecef_m - p_ant).norm() + p.constant_m + tc_clock_m(e.t_s - t0);
      p.observed_m = rho + kPhaseSimCodeSigma_m * nd(gen);
      p.sigma_m = kPhaseSimCodeSigma_m;
      e.pseudoranges.push_back(p);
      bool mp_started = false;  // this row drew the multipath's stationary start
      if (!drawn[i]) {
        n_int[i] = ni(gen);
        drawn[i] = true;
        mp_started = mp;
        if (mp) mp_m[i] = o.multipath_sigma_m * nd(gen);  // stationary start
      }
      if (mp && k > 0 && !mp_started)
        mp_m[i] =
            rho_gm * mp_m[i] + o.multipath_sigma_m * std::sqrt(1.0 - rho_gm * rho_gm) * nd(gen);
      const double noise = nd(gen);  // drawn in the gap too: the same noise either way
      const bool this_tx = static_cast<int>(i) == event.tx;
      if (this_tx && k >= event.epoch && k < event.epoch + event.gap_epochs) continue;
      if (k >= o.no_phase_from && k < o.no_phase_to) continue;
      const bool after = this_tx && k >= event.epoch + event.gap_epochs;
      const bool reacquired = o.block_to >= 0 && !kept(i) && k >= o.block_to;
      PhaseRow r;
      r.signal = id;
      r.pseudolite = pl;
      r.system = pl ? 'P' : 'G';
      r.band = 1;
      r.arc = id + "/1/" + ((after && event.new_arc) || reacquired ? "2" : "1");
      r.tx_ecef_m = p.tx_ecef_m;
      r.constant_m = p.constant_m;
      r.wavelength_m = kPhaseSimLambdaL1_m;
      r.sigma_m = kPhaseSimPhaseSigma_m;
      r.elevation_rad = sky.el_rad[i];
      const double n_cyc = n_int[i] + (pl ? bias_pl : bias_gps) + (after ? event.cycles : 0.0);
      r.observed_m = rho + kPhaseSimLambdaL1_m * n_cyc + mp_m[i] + kPhaseSimPhaseSigma_m * noise;
      d.n_cyc[r.arc] = n_cyc;
      e.phases.push_back(r);
    }
    e.has_fix = true;  // an LS-like start: metres off
    e.fix_p_ant_ecef_m = p_ant + Eigen::Vector3d(nd(gen), nd(gen), nd(gen));
    d.epochs.push_back(e);
  }
  return d;
}

/// phase_sim_generate with only a one-transmitter event.
inline PhaseSimData phase_sim_make(const Trajectory& traj, const TcSky& sky, double t0, int n,
                                   const PhaseSimEvent& event, unsigned seed) {
  PhaseSimOptions o;
  o.event = event;
  return phase_sim_generate(traj, sky, t0, n, o, seed);
}

/// A blocked stretch: in epochs [from, to) only the transmitters `keep` are seen (code and
/// phase); from `to` on every other transmitter is back on a new arc ("/2") with a new integer,
/// as a re-acquired track.
inline void phase_sim_block(PhaseSimData& d, int from, int to,
                            const std::vector<std::string>& keep) {
  const auto kept = [&](const std::string& id) {
    return std::find(keep.begin(), keep.end(), id) != keep.end();
  };
  for (int k = from; k < static_cast<int>(d.epochs.size()); ++k) {
    GnssEpoch& e = d.epochs[size_t(k)];
    if (k < to) {
      std::erase_if(e.pseudoranges, [&](const PseudorangeRow& p) { return !kept(p.signal); });
      std::erase_if(e.phases, [&](const PhaseRow& r) { return !kept(r.signal); });
      continue;
    }
    for (PhaseRow& r : e.phases) {
      if (kept(r.signal)) continue;
      const std::string arc = r.signal + "/1/2";
      const double jump_cyc = 1000.0 + 37.0 * double(r.signal.back() - '0');  // new integer
      r.arc = arc;
      r.observed_m += kPhaseSimLambdaL1_m * jump_cyc;
      d.n_cyc[arc] = d.n_cyc[r.signal + "/1/1"] + jump_cyc;
    }
  }
}

struct PhaseSimErrors {
  int count = 0;                     ///< nodes counted
  double mean_m = 0.0, max_m = 0.0;  ///< 3D antenna error over them (m)
  int late_nodes = 0;                ///< nodes at or after late_t_s
  int late_fixed = 0;                ///< of them, labelled fixed
};

/// Antenna errors of r's states (for the fixed lag: the causal, newest-node ones) against the
/// drive's truth over the nodes labelled fixed (fixed_only) or all nodes; late_t_s (absolute
/// time, s) splits off the nodes counted in late_nodes / late_fixed.
inline PhaseSimErrors phase_sim_errors(const Trajectory& traj, const TightResult& r,
                                       bool fixed_only,
                                       double late_t_s = std::numeric_limits<double>::infinity()) {
  PhaseSimErrors e;
  for (size_t k = 0; k < r.smoother.states.size(); ++k) {
    const NavState& s = r.smoother.states[k];
    const bool late = s.t_s >= late_t_s;
    e.late_nodes += late ? 1 : 0;
    e.late_fixed += late && r.nodes[k].ambiguities_fixed ? 1 : 0;
    if (fixed_only && !r.nodes[k].ambiguities_fixed) continue;
    const double err =
        (antenna_position(s, kLever) - antenna_position(truth_state(traj, s.t_s), kLever)).norm();
    e.mean_m += err;
    e.max_m = std::max(e.max_m, err);
    ++e.count;
  }
  if (e.count > 0) e.mean_m /= e.count;
  return e;
}

struct PhaseSimDdCheck {
  double worst_float_cyc = 0.0;  ///< largest float DD error against the truth (cycles)
  int fixed = 0;                 ///< fixed DDs checked
};

/// Every arc's DD (N − N_partner) at the end of the run against the truth: the truth is an
/// integer, every fixed DD equals it; returns the largest float DD error and the fixed count.
inline PhaseSimDdCheck phase_sim_check_dd(const TightResult& r, const PhaseSimData& d) {
  PhaseSimDdCheck c;
  for (size_t i = 0; i < r.phase_arc_names.size(); ++i) {
    const int p = r.arc_partner[i];
    if (p < 0) continue;
    const std::string& a = r.phase_arc_names[i];
    const std::string& b = r.phase_arc_names[size_t(p)];
    const double truth = d.n_cyc.at(a) - d.n_cyc.at(b);
    EXPECT_NEAR(truth, std::round(truth), 1e-9) << "the DD truth is an integer";
    const double fl = r.arc_ambiguity_float_cyc[i] - r.arc_ambiguity_float_cyc[size_t(p)];
    c.worst_float_cyc = std::max(c.worst_float_cyc, std::abs(fl - truth));
    if (!r.arc_fixed[i]) continue;
    // Held at 1e-3 cycle: the fixed DD is the integer to well within 0.01 cycle.
    EXPECT_NEAR(r.arc_ambiguity_cyc[i] - r.arc_ambiguity_cyc[size_t(p)], truth, 0.01)
        << a << " - " << b;
    ++c.fixed;
  }
  return c;
}

}  // namespace plnav::fgo::test
