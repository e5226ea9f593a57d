/// @file recording.cpp
/// Reading an experiment's files and checking the experiment against them: PL satellites
/// present in the RINEX, evaluation window inside the data, nav validity over the window.

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/gnss/base_position.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav::exp {
namespace {

bool has_sat(const RinexObs& obs, const SatId& sat) {
  for (const ObsEpoch& ep : obs.epochs)
    for (const SatObservations& s : ep.sats)
      if (s.sat == sat) return true;
  return false;
}

/// The rover epoch nearest t (rover epochs are sorted).
const ObsEpoch& nearest_epoch(const RinexObs& obs, const GpsTime& t) {
  size_t best = 0;
  for (size_t i = 1; i < obs.epochs.size(); ++i)
    if (std::abs(obs.epochs[i].time - t) < std::abs(obs.epochs[best].time - t)) best = i;
  return obs.epochs[best];
}

std::string nav_names(const Experiment& e) {
  std::string s;
  for (const auto& n : e.inputs.nav)
    s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// At least 4 GPS satellites of the rover epoch nearest t must have a valid ephemeris.
void check_nav_at(const Experiment& e, const LoadedRecording& rec, const GpsTime& t) {
  const ObsEpoch& ep = nearest_epoch(rec.rover, t);
  int valid = 0, gps = 0;
  std::string why;
  for (const SatObservations& s : ep.sats) {
    if (s.sat.sys != GnssSystem::kGps) continue;
    ++gps;
    const EphemerisLookup l = rec.ephemeris->select(s.sat, ep.time);
    if (l) {
      ++valid;
    } else if (why.empty()) {
      why = fmt::format(" ({}: {})", s.sat.to_string(), to_string(l.failure));
    }
  }
  if (valid >= 4) return;
  throw InputError(
      e.path, e.inputs_line,
      fmt::format("the nav file(s) {} have valid ephemerides for only {} of the {} GPS "
                  "satellites observed at {}{}: the data lie outside the nav "
                  "validity",
                  nav_names(e), valid, gps, ep.time.to_string(), why));
}

}  // namespace

void check_experiment_data(const Experiment& e, const LoadedRecording& rec) {
  const RinexObs& rover = rec.rover;
  if (rover.epochs.empty()) throw InputError(e.inputs.rover_obs, 0, "no observation epochs");
  for (const SignalConfiguration& c : e.configurations) {
    for (const std::string& id : c.pls) {
      const PseudoliteConfig* pl = rec.pl_config.find_id(id);
      if (!pl) throw InputError(e.path, c.line, "pseudolite '" + id + "' not in the PL config");
      if (!has_sat(rover, pl->sat)) {
        throw InputError(e.path, c.line,
                         fmt::format("configuration '{}': pseudolite {} ({}) has no observations "
                                     "in the rover file {}",
                                     c.name, id, pl->sat.to_string(), e.inputs.rover_obs));
      }
      if (rec.base && !has_sat(*rec.base, pl->sat)) {
        throw InputError(e.path, c.line,
                         fmt::format("configuration '{}': pseudolite {} ({}) has no observations "
                                     "in the base file {}",
                                     c.name, id, pl->sat.to_string(), e.inputs.base_obs));
      }
    }
  }
  const GpsTime t0 = rover.epochs.front().time, t1 = rover.epochs.back().time;
  const double span_s = t1 - t0;
  const EvaluationSettings& ev = e.evaluation;
  const double end_s = ev.duration_s ? ev.start_s + *ev.duration_s : span_s;
  // One epoch of slack: a 80 s window of 1 Hz data starting at 20 s ends on the last epoch.
  if (ev.start_s >= span_s || end_s > span_s + 1e-3) {
    throw InputError(e.path, ev.line,
                     fmt::format("evaluation window [{:.3f}, {:.3f}] s after the first rover epoch "
                                 "{} lies outside the rover data (0 to {:.3f} s)",
                                 ev.start_s, end_s, t0.to_string(), span_s));
  }
  if (rec.truth.empty()) throw InputError(e.inputs.truth, 0, "no truth epochs");
  const GpsTime w0 = t0 + ev.start_s, w1 = t0 + end_s;
  if (rec.truth.front().time - w0 > 1e-3 || w1 - rec.truth.back().time > 1e-3) {
    throw InputError(
        e.path, ev.line,
        fmt::format("evaluation window {} to {} is not covered by the truth {} ({} to "
                    "{})",
                    w0.to_string(), w1.to_string(), e.inputs.truth,
                    rec.truth.front().time.to_string(), rec.truth.back().time.to_string()));
  }
  check_nav_at(e, rec, w0);
  check_nav_at(e, rec, w1);
}

LoadedRecording load_recording(const Experiment& e) {
  LoadedRecording rec;
  rec.rover = read_rinex_obs(e.inputs.rover_obs);
  if (!undifferenced(e)) rec.base = std::make_unique<RinexObs>(read_rinex_obs(e.inputs.base_obs));
  rec.nav = read_rinex_nav(e.inputs.nav);
  rec.ephemeris = std::make_unique<EphemerisStore>(rec.nav);
  if (!e.inputs.pl_config.empty()) rec.pl_config = load_pl_config(e.inputs.pl_config);
  if (!e.inputs.imu.empty()) rec.imu = read_imu_csv(e.inputs.imu).samples;
  rec.truth = read_truth_csv(e.inputs.truth);
  if (rec.base) {
    if (e.base_ecef_m) {
      // A base key far from the base file's own header position is a wrong key or a wrong
      // file (issue 20 item 4): refused, naming both, as plnav fuse and plnav ls do.
      check_base_position(*e.base_ecef_m, rec.base->header, e.inputs.base_obs,
                          {"base", e.path, e.base_line});
      rec.base_ecef_m = *e.base_ecef_m;
    } else if (rec.base->header.has_approx_position) {
      rec.base_ecef_m = rec.base->header.approx_position_ecef_m;
    } else {
      throw InputError(e.path, 0,
                       "no 'base' position and no APPROX POSITION XYZ in " + e.inputs.base_obs);
    }
    // The position used against an SPP of the base's own observations, as plnav ls and fuse do.
    LsInputs in;
    in.ephemeris = rec.ephemeris.get();
    in.klobuchar = rec.nav.klobuchar;
    (void)check_base_against_spp(
        rec.base_ecef_m, *rec.base, in, e.ls,
        e.base_ecef_m
            ? BasePositionSource{"base", e.path, e.base_line}
            : BasePositionSource{"APPROX POSITION XYZ", e.inputs.base_obs,
                                 rinex_header_line(e.inputs.base_obs, "APPROX POSITION XYZ")});
  }
  check_experiment_data(e, rec);
  return rec;
}

}  // namespace plnav::exp
