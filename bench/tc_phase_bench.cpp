// Issue 22's speed acceptance: the tightly coupled batch with a base on a simulated drive
// (bench_drive.hpp, 1 h by default; automotive MEMS IMU at 200 Hz), GPS + 2 pseudolites, code
// only against tight.carrier_phase: the wall and CPU time of each run_batch_tight, the ratio,
// and the carrier-phase stage split (TightResult::phase_times: float solve, ambiguities'
// covariance, LAMBDA, fixed solve) with the solvers' iterations; the 3D mean error of both and
// the fixed epochs. Prints figures; not a test.
//
// The sky: `sats` GPS satellites at fixed directions 2e7 m away (tc_bench.cpp's) and 2 PLs 6 m
// high beside the route, both tracked all hour (a PL kilometres away is still a valid near-field
// range; this measures the cost, not the geometry). Single differences against a base 47 m from
// the start: code white 0.7 m; phase white with RTKLIB's default model (per receiver a = b =
// 3 mm: SD sigma sqrt(2)·3 mm·sqrt(1 + 1/sin²el), a PL 6 mm, as src/exp/tc_phase_rows.cpp);
// SD ambiguities an integer plus a non-integer phase bias per group (GPS, PL). Cycle slips:
// each transmitter slips after exponential waits of mean slip_every_s (a new arc, a new integer).
//
// Usage: bench_tc_phase_bench [duration_s] [key=value ...]
//   mode=both|code|carrier|none  which runs (one run per process gives its peak RSS:
//                           /usr/bin/time -v; none: the simulation only, to subtract)
//   sats=N                  GPS satellites, 4..8 (default 8)
//   slip_every_s=S          mean time between slips per transmitter (default 600; 0: none)
//   cov=0|1                 FgoOptions::compute_covariance, the runner's default 1
//   band=0|1                FgoOptions::batch_band_solver (default 1)
//   mp_tau_s=S              the carrier run's tight.phase_mp_tau_s (default 0: off; docs/fgo.md
//                           "Time-correlated carrier multipath")
//   runs=N                  runs of each mode (default 1): the figures of the run with the least
//                           CPU time (a shared machine: the others' load only adds)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>

#include "bench_drive.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/imu/imu_error_model.hpp"
#include "plnav/imu/imu_model.hpp"
#include "plnav/imu/trajectory.hpp"

using namespace plnav;
using namespace plnav::fgo;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kTpbLambdaL1_m = 299792458.0 / 1575.42e6;
constexpr double kTpbCodeSigma_m = 0.7, kTpbPhaseSigma_m = 0.003;

struct TpbSky {
  Eigen::Vector3d base;
  std::vector<Eigen::Vector3d> tx;
  std::vector<double> el_rad;
  std::vector<bool> pl;
};

/// The satellites of tc_bench.cpp (the first n of them) and two PLs beside the route: at a
/// third and two thirds of the drive's span, 30 m to either side, 6 m up.
TpbSky tpb_sky(const Trajectory& traj, double duration_s, int n) {
  TpbSky s;
  const Eigen::Vector3d o = ecef_from_llh(traj.start().origin);
  const Eigen::Matrix3d R = rot_enu_from_ecef(traj.start().origin).transpose();
  s.base = o + R * Eigen::Vector3d(40.0, -25.0, 1.5);
  const double el[8] = {75, 50, 35, 20, 60, 28, 42, 15},
               az[8] = {0, 70, 140, 200, 250, 300, 20, 110};
  for (int i = 0; i < n; ++i) {
    const double e = el[i] * kDegToRad, a = az[i] * kDegToRad;
    s.tx.push_back(
        o + R * Eigen::Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) *
                2.0e7);
    s.el_rad.push_back(e);
    s.pl.push_back(false);
  }
  const double t0 = traj.start_time_s();
  for (int i = 1; i <= 2; ++i) {
    const Eigen::Vector3d p = traj.state(t0 + duration_s * i / 3.0).p_ecef_m;
    s.tx.push_back(p + R * Eigen::Vector3d(0.0, i == 1 ? 30.0 : -30.0, 6.0));
    s.el_rad.push_back(0.0);
    s.pl.push_back(true);
  }
  return s;
}

/// 1 Hz epochs of SD pseudoranges and carrier phases of every transmitter.
std::vector<GnssEpoch> tpb_epochs(const Trajectory& traj, const TpbSky& sky, double duration_s,
                                  double slip_every_s) {
  std::mt19937 gen(1);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<int> ni(-50000, 50000);
  std::exponential_distribution<double> wait(slip_every_s > 0.0 ? 1.0 / slip_every_s : 1.0);
  const double t0 = traj.start_time_s();
  const size_t m = sky.tx.size();
  std::vector<int> n_int(m), arc(m, 1);
  std::vector<double> next_slip(m, 1e300);
  for (size_t i = 0; i < m; ++i) {
    n_int[i] = ni(gen);
    if (slip_every_s > 0.0) next_slip[i] = t0 + wait(gen);
  }
  const double bias_gps_cyc = 0.37, bias_pl_cyc = -0.21;  // receivers' phase-bias difference
  std::vector<GnssEpoch> epochs;
  for (double t : sample_times(t0, t0 + duration_s, 1.0)) {
    const Eigen::Vector3d p = traj.state(t).p_ecef_m;  // antenna at the IMU (no lever arm)
    const double clock_m = 120.0 + 0.8 * (t - t0);
    GnssEpoch e;
    e.t_s = t;
    for (size_t i = 0; i < m; ++i) {
      if (t >= next_slip[i]) {
        ++arc[i];
        n_int[i] += ni(gen) % 100 + 1;
        next_slip[i] = t + wait(gen);
      }
      const bool pl = sky.pl[i];
      const std::string id = pl ? "PL0" + std::to_string(i + 1 - size_t(sky.tx.size() - 2))
                                : "G0" + std::to_string(i + 1);
      PseudorangeRow c;
      c.signal = id;
      c.pseudolite = pl;
      c.tx_ecef_m = sky.tx[i];
      c.constant_m = -(c.tx_ecef_m - sky.base).norm();
      const double rho_m = (c.tx_ecef_m - p).norm() + c.constant_m + clock_m;
      c.observed_m = rho_m + kTpbCodeSigma_m * nd(gen);
      c.sigma_m = kTpbCodeSigma_m;
      e.pseudoranges.push_back(c);
      PhaseRow r;
      r.signal = id;
      r.pseudolite = pl;
      r.system = pl ? 'P' : 'G';
      r.arc = id + "/1/" + std::to_string(arc[i]);
      r.tx_ecef_m = c.tx_ecef_m;
      r.constant_m = c.constant_m;
      r.wavelength_m = kTpbLambdaL1_m;
      const double s_el = std::sin(std::max(sky.el_rad[i], 5.0 * kDegToRad));
      r.sigma_m = pl ? 2.0 * kTpbPhaseSigma_m
                     : std::sqrt(2.0) * kTpbPhaseSigma_m * std::sqrt(1.0 + 1.0 / (s_el * s_el));
      r.elevation_rad = sky.el_rad[i];
      const double n_cyc = n_int[i] + (pl ? bias_pl_cyc : bias_gps_cyc);
      r.observed_m = rho_m + kTpbLambdaL1_m * n_cyc + r.sigma_m * nd(gen);
      e.phases.push_back(r);
    }
    e.has_fix = true;  // an LS-like start: metres off
    e.fix_p_ant_ecef_m = p + 2.0 * Eigen::Vector3d(nd(gen), nd(gen), nd(gen));
    epochs.push_back(std::move(e));
  }
  return epochs;
}

struct TpbRun {
  TightResult r;
  double wall_s = 0.0, cpu_s = 0.0;
};

TpbRun tpb_run(const std::vector<ImuSample>& imu, const std::vector<GnssEpoch>& epochs,
               const NavState& init, const FgoOptions& opt, bool carrier, double mp_tau_s) {
  TightOptions tight;
  tight.carrier_phase = carrier;
  tight.phase_mp_tau_s = carrier ? mp_tau_s : 0.0;
  TpbRun out;
  const auto t = Clock::now();
  const std::clock_t c = std::clock();
  out.r = run_batch_tight(imu, epochs, init, opt, tight);
  out.wall_s = std::chrono::duration<double>(Clock::now() - t).count();
  out.cpu_s = double(std::clock() - c) / CLOCKS_PER_SEC;
  return out;
}

void tpb_print(const char* name, const TpbRun& x, const Trajectory& traj) {
  double err = 0.0, err_fixed = 0.0;
  long fixed = 0;
  const std::vector<NavState>& st = x.r.smoother.states;
  for (size_t k = 0; k < st.size(); ++k) {
    const double e = (st[k].p_ecef_m - traj.state(st[k].t_s).p_ecef_m).norm();
    err += e;
    if (x.r.nodes[k].ambiguities_fixed) {
      err_fixed += e;
      ++fixed;
    }
  }
  const SmootherReport& rep = x.r.smoother.report;
  std::printf(
      "%s: %zu nodes, %ld pseudorange + %ld phase factors, %d arcs; wall %.3f s (CPU %.3f s): "
      "build %.3f s, solve %.3f s (%d iterations), rest (covariance) %.3f s; 3D mean error %.4f "
      "m\n",
      name, st.size(), x.r.pseudorange_factors, x.r.phase_factors, x.r.phase_arcs, x.wall_s,
      x.cpu_s, rep.build_s, rep.solve_s, rep.iterations, x.wall_s - rep.build_s - rep.solve_s,
      err / st.size());
  if (x.r.phase_factors == 0) return;
  const TightResult::PhaseTimes& p = x.r.phase_times;
  const TightResult::AmbiguityResolution& a = x.r.ambiguity;
  std::printf(
      "  phase stage: float solve %.3f s (%d iterations), covariance %.3f s, LAMBDA %.4f s, "
      "fixed solve %.3f s (%d iterations)\n"
      "  %d DD, %d fixed (ratio %.3g%s%s), %ld of %zu nodes fixed, 3D mean error over them %.4f "
      "m\n",
      p.float_solve_s, p.float_iterations, p.covariance_s, p.lambda_s, p.fixed_solve_s,
      p.fixed_iterations, a.double_differences, a.fixed, a.ratio, a.reason.empty() ? "" : ", ",
      a.reason.c_str(), fixed, st.size(), fixed > 0 ? err_fixed / fixed : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 3600.0, slip_every_s = 600.0, mp_tau_s = 0.0;
  int sats = 8, runs = 1;
  std::string mode = "both";
  FgoOptions opt;
  opt.compute_covariance = true;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const size_t eq = arg.find('=');
    if (eq == std::string::npos) {
      duration_s = std::atof(arg.c_str());
      continue;
    }
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    if (key == "mode") {
      mode = value;
    } else if (key == "sats") {
      sats = std::atoi(value.c_str());
    } else if (key == "slip_every_s") {
      slip_every_s = std::atof(value.c_str());
    } else if (key == "cov") {
      opt.compute_covariance = value == "1";
    } else if (key == "runs") {
      runs = std::atoi(value.c_str());
    } else if (key == "mp_tau_s") {
      mp_tau_s = std::atof(value.c_str());
    } else if (key == "band") {
      opt.batch_band_solver = value == "1";
    } else {
      std::fprintf(stderr, "unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  if (sats < 4 || sats > 8 || runs < 1 ||
      (mode != "both" && mode != "code" && mode != "carrier" && mode != "none") ||
      !(duration_s > 60.0)) {
    std::fprintf(stderr,
                 "usage: bench_tc_phase_bench [duration_s > 60] [mode=both|code|carrier|none] "
                 "[sats=4..8] [slip_every_s=S] [cov=0|1] [band=0|1] [mp_tau_s=S]\n");
    return 2;
  }
  const Trajectory traj = bench::make_drive(duration_s);
  const ImuErrorModel model = ImuErrorModel::automotive();
  std::vector<ImuSample> imu;
  {
    SimulatedImu sim =
        simulate_imu(traj, model, traj.start_time_s(), traj.start_time_s() + duration_s);
    imu = std::move(sim.samples);
  }
  const TpbSky sky = tpb_sky(traj, duration_s, sats);
  const std::vector<GnssEpoch> epochs = tpb_epochs(traj, sky, duration_s, slip_every_s);
  opt.noise = model.noise();
  const NavState init = bench::truth_state(traj, traj.start_time_s());
  std::printf(
      "TC batch %.0f s, %d GPS + 2 PL, slips every %.0f s per transmitter, covariance %d, least "
      "CPU of %d runs\n",
      duration_s, sats, slip_every_s, opt.compute_covariance ? 1 : 0, runs);
  TpbRun code, carrier;
  code.cpu_s = carrier.cpu_s = 1e300;
  for (int i = 0; i < runs; ++i) {
    // Alternating, so that a change of the machine's load affects both modes alike.
    if (mode == "code" || mode == "both") {
      TpbRun x = tpb_run(imu, epochs, init, opt, false, mp_tau_s);
      if (x.cpu_s < code.cpu_s) code = std::move(x);
    }
    if (mode == "carrier" || mode == "both") {
      TpbRun x = tpb_run(imu, epochs, init, opt, true, mp_tau_s);
      if (x.cpu_s < carrier.cpu_s) carrier = std::move(x);
    }
  }
  if (mode == "code" || mode == "both") tpb_print("code only", code, traj);
  if (mode == "carrier" || mode == "both") tpb_print("carrier  ", carrier, traj);
  if (mode == "both")
    std::printf("carrier / code-only: wall %.2f, CPU %.2f\n", carrier.wall_s / code.wall_s,
                carrier.cpu_s / code.cpu_s);
  return 0;
}
