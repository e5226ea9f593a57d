#pragma once
// Shared helpers of the RTK filter's real-data tests: a rover/base pair with its LS run (rows
// kept) and carrier epochs, the figures of a run against a fixed truth.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/carrier_rows.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "plnav/rtk/rtk.hpp"

namespace plnav::test {

/// A pair, its LS run with rows and the carrier epochs (RtkFilter input): the one fixture of
/// the real-data RTK tests (filter, slip detectors, regressions, fuzz findings).
struct EngPair {
  RinexObs rover, base;
  NavData nav;
  std::unique_ptr<EphemerisStore> store;  ///< over `nav`, made by eng_read
  Eigen::Vector3d base_ecef_m = Eigen::Vector3d::Zero();
  LsInputs in;
  LsRunOptions opt;
  LsRun run;
  std::vector<CarrierEpoch> epochs;
  CarrierRowCounts row_counts;
  /// The LS inputs of rover r against base b (this pair's files or damaged copies of them)
  /// with this pair's ephemeris, ionosphere and base position; r and b must outlive them.
  LsInputs inputs(const RinexObs& r, const RinexObs& b) const {
    LsInputs i;
    i.rover = &r;
    i.base = &b;
    i.base_ecef_m = base_ecef_m;
    i.ephemeris = store.get();
    i.klobuchar = nav.klobuchar;
    return i;
  }
  /// LS with the base and rows kept under `opt` as it stands, then the carrier rows of nfreq
  /// bands.
  void build_rows(int nfreq) {
    in = inputs(rover, base);
    opt.keep_rows = true;
    run = run_least_squares(in, opt);
    epochs = carrier_epochs(run, in, opt, default_carrier_row_options(nfreq), &row_counts);
  }
  /// build_rows with `systems` and RTKLIB's reference mask (-m 15).
  void build(const std::string& systems, int nfreq) {
    opt.selection.systems = systems;
    opt.selection.elev_mask_rad = 15.0 * M_PI / 180.0;  // RTKLIB's reference runs: -m 15
    build_rows(nfreq);
  }
};

/// A pair read from its files, with the ephemeris store; no option set, base position zero.
inline std::unique_ptr<EngPair> eng_read(const std::filesystem::path& rover_obs,
                                         const std::filesystem::path& base_obs,
                                         const std::filesystem::path& nav) {
  auto p = std::make_unique<EngPair>();
  p->rover = read_rinex_obs(rover_obs.string());
  p->base = read_rinex_obs(base_obs.string());
  p->nav = read_rinex_nav(nav.string());
  p->store = std::make_unique<EphemerisStore>(p->nav);
  return p;
}

/// The MatRTKLIB base, base_position.txt (lat lon h ellipsoidal, DATA.md).
inline Eigen::Vector3d eng_matrtklib_base() {
  return ecef_from_llh({35.134707705, 136.977577939, 104.853});
}

/// The MatRTKLIB pair, read only (LS defaults: codes C1C), base at base_position.txt.
inline std::unique_ptr<EngPair> eng_matrtklib_read(const std::filesystem::path& dir) {
  auto p = eng_read(dir / "rover.obs", dir / "base.obs", dir / "base.nav");
  p->base_ecef_m = eng_matrtklib_base();
  return p;
}

/// The MatRTKLIB pair with plnav rtk's codes (C1C, C1X).
inline std::unique_ptr<EngPair> eng_matrtklib(const std::filesystem::path& dir) {
  auto p = eng_matrtklib_read(dir);
  p->opt.codes = {obs_code("C1C"), obs_code("C1X")};
  return p;
}

/// The MatRTKLIB pair's carrier epochs for (systems, nfreq), built once per test process
/// (reading and the LS run are the slow part). Null when the data set is absent.
inline const EngPair& eng_matrtklib_cached(const std::filesystem::path& dir,
                                           const std::string& systems, int nfreq) {
  static std::map<std::string, std::unique_ptr<EngPair>> cache;
  auto& slot = cache[systems + std::to_string(nfreq)];
  if (!slot) {
    slot = eng_matrtklib(dir);
    slot->build(systems, nfreq);
  }
  return *slot;
}

/// The MatRTKLIB pair's rover reference, rover_position.txt: the mean of RTKLIB's own fixed
/// solution rover_rtk.pos (DATA.md), not a survey; errors against it are agreement with RTKLIB.
inline Eigen::Vector3d eng_matrtklib_rover() {
  return ecef_from_llh({35.13469901, 136.97757549, 104.8626});
}

/// The GSI pair: base 0759 at its header position, rover 3040 (3.3 km).
inline std::unique_ptr<EngPair> eng_gsi(const std::filesystem::path& dir) {
  auto p = eng_read(dir / "30400920.05o", dir / "07590920.05o", dir / "07590920.05n");
  p->base_ecef_m = p->base.header.approx_position_ecef_m;
  p->opt.codes = {obs_code("C1C")};
  return p;
}

/// Figures of a run against a fixed truth: over the fixed epochs.
struct EngFigures {
  long epochs = 0, fixed = 0;
  int first_fix = -1;
  double mean3d_m = 0.0, max3d_m = 0.0, mean_ratio = 0.0;
  Eigen::Vector3d mean_fixed_ecef_m = Eigen::Vector3d::Zero();
};

inline EngFigures eng_figures(const rtk::RtkRun& run, const Eigen::Vector3d& truth) {
  if (std::getenv("PLNAV_ENG_DUMP") != nullptr) {  // per-epoch dump when diagnosing
    for (size_t i = 0; i < run.epochs.size(); ++i) {
      const auto& e = run.epochs[i];
      std::printf("%4zu Q%d err %.4f ratio %.1f nfix %d nsat %d slips %d\n", i,
                  static_cast<int>(e.quality), (e.p_ecef_m - truth).norm(), e.ratio, e.n_fixed,
                  e.n_sats, e.n_slips);
    }
    for (const auto& [k, n] : run.counts)
      std::printf("  count %s = %ld\n", k.c_str(), n);
  }
  EngFigures f;
  f.epochs = static_cast<long>(run.epochs.size());
  f.first_fix = run.first_fix_epoch;
  for (const auto& e : run.epochs) {
    if (e.quality != rtk::Quality::kFixed) continue;
    ++f.fixed;
    const double d = (e.p_ecef_m - truth).norm();
    f.mean3d_m += d;
    f.max3d_m = std::max(f.max3d_m, d);
    f.mean_ratio += e.ratio;
    f.mean_fixed_ecef_m += e.p_ecef_m;
  }
  if (f.fixed > 0) {
    f.mean3d_m /= static_cast<double>(f.fixed);
    f.mean_ratio /= static_cast<double>(f.fixed);
    f.mean_fixed_ecef_m /= static_cast<double>(f.fixed);
  }
  return f;
}

inline void eng_log(const std::string& what, const EngFigures& f) {
  std::printf(
      "[ RTK figure ] %-34s fixed %ld/%ld, first fix %d, 3D mean %.4f m, max %.4f m, "
      "mean ratio %.1f\n",
      what.c_str(), f.fixed, f.epochs, f.first_fix, f.mean3d_m, f.max3d_m, f.mean_ratio);
}

}  // namespace plnav::test
