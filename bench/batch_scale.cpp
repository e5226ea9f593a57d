// Batch scale (issue 10 item 4): one batch smoother run over a simulated drive of HOURS hours
// (bench_drive.hpp, automotive MEMS IMU at 200 Hz, 1 Hz antenna fixes with 2 m white noise per
// axis), printing the build and solve wall time, the iterations, Ceres' termination, the memory
// of the batch (peak RSS during run_batch over the RSS before it less the heap malloc holds free:
// the inputs are excluded) and the 3D mean error of the IMU positions against the truth. Prints
// figures; not a test.
//
// Usage: bench_batch_scale HOURS [key=value ...]
//   keep_samples=0|1        FgoOptions::keep_imu_samples
//   build_threads=N         FgoOptions::build_threads (0: hardware concurrency)
//   threads=N               FgoOptions::num_threads (Ceres)
//   max_iterations=N        FgoOptions::max_iterations
//   warm_start_chunk_s=S    FgoOptions::warm_start_chunk_s (0: off)
//   warm_start_iterations=N FgoOptions::warm_start_max_iterations
//   gate_sigma=S            FgoOptions::gate_sigma (0: no innovation gate)
//   imu_rate_hz=R           IMU rate (default 200)
//   band=0|1                FgoOptions::batch_band_solver (0: ceres::Solve)
//   states_out=FILE         writes t_s and the ECEF position (m) of every node, %.17g, so that
//                           two runs can be compared
// One run per process, so that the peak RSS is that run's.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <random>
#include <string>

#include "bench_drive.hpp"
#include "plnav/fgo/smoother.hpp"
#include "plnav/imu/imu_error_model.hpp"
#include "plnav/imu/imu_model.hpp"
#include "plnav/imu/trajectory.hpp"

using namespace plnav;
using namespace plnav::fgo;
using Clock = std::chrono::steady_clock;

namespace {

double secs(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

/// A field of /proc/self/status in MiB (VmRSS: resident now, VmHWM: peak since start or since
/// the last reset_peak_rss()); -1 when unavailable.
double status_mib(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::atof(line.c_str() + field.size() + 1) / 1024.0;
  return -1.0;
}

/// Resets VmHWM to the current RSS (Linux >= 4.0: writing 5 to clear_refs).
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.close();
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_batch_scale HOURS [key=value ...]\n");
    return 2;
  }
  const double duration_s = 3600.0 * std::atof(argv[1]);
  FgoOptions opt;
  double imu_rate_hz = 200.0;
  std::string states_out;
  for (int a = 2; a < argc; ++a) {
    const std::string arg = argv[a];
    const size_t eq = arg.find('=');
    const std::string key = arg.substr(0, eq),
                      value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "keep_samples") {
      opt.keep_imu_samples = value == "1";
    } else if (key == "build_threads") {
      opt.build_threads = std::atoi(value.c_str());
    } else if (key == "threads") {
      opt.num_threads = std::atoi(value.c_str());
    } else if (key == "max_iterations") {
      opt.max_iterations = std::atoi(value.c_str());
    } else if (key == "warm_start_chunk_s") {
      opt.warm_start_chunk_s = std::atof(value.c_str());
    } else if (key == "warm_start_iterations") {
      opt.warm_start_max_iterations = std::atoi(value.c_str());
    } else if (key == "gate_sigma") {
      opt.gate_sigma = std::atof(value.c_str());
    } else if (key == "band") {
      opt.batch_band_solver = value == "1";
    } else if (key == "states_out") {
      states_out = value;
    } else if (key == "imu_rate_hz") {
      imu_rate_hz = std::atof(value.c_str());
    } else {
      std::fprintf(stderr, "unknown argument %s\n", arg.c_str());
      return 2;
    }
  }

  const Trajectory traj = bench::make_drive(duration_s);
  ImuErrorModel model = ImuErrorModel::automotive();
  model.rate_hz = imu_rate_hz;
  auto t = Clock::now();
  std::vector<ImuSample> imu;
  {
    SimulatedImu sim =
        simulate_imu(traj, model, traj.start_time_s(), traj.start_time_s() + duration_s);
    imu = std::move(sim.samples);
  }  // the truth and bias series are freed here
  const double sim_s = secs(t);
  const std::vector<PositionFix> fixes = bench::noisy_fixes(traj, duration_s);
  opt.noise = model.noise();
  const NavState init = bench::truth_state(traj, traj.start_time_s());

  // The simulation frees memory that glibc keeps resident in its heap; run_batch then reuses
  // it without raising the RSS, so peak minus RSS before undercounted the batch by however much
  // was left over (16, 38, 8 MiB at 1, 4, 5 h: not monotonic in the hours, hence a 12x "growth"
  // from 1 to 10 h while the heap in use at run_batch's peak is 10.8 kB per node at every
  // length). The baseline leaves that free memory out. It is not returned to the system
  // (malloc_trim) instead, because run_batch would then page it in again inside the timed
  // region (+15-20 ms CPU at 1 h).
  double free_heap_mib = 0.0;
#ifdef __GLIBC__
  free_heap_mib = static_cast<double>(mallinfo2().fordblks) / (1024.0 * 1024.0);
#endif
  const double rss_inputs_mib = status_mib("VmRSS") - free_heap_mib;
  const bool peak_reset = reset_peak_rss();
  t = Clock::now();
  const std::clock_t cpu0 = std::clock();
  const SmootherResult r = run_batch(imu, fixes, init, opt);
  const double total_s = secs(t);
  // Process CPU time of run_batch (all threads): on a loaded machine wall time is not the cost.
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double hwm_mib = status_mib("VmHWM");
  double err = 0.0;
  for (const NavState& s : r.states)
    err += (s.p_ecef_m - traj.state(s.t_s).p_ecef_m).norm();
  std::string termination = r.report.solver_summary;
  const size_t pos = termination.find("Termination: ");
  if (pos != std::string::npos) termination = termination.substr(pos + 13);
  std::printf(
      "batch %.3g h: %zu IMU samples (%.0f Hz, simulated in %.1f s), %zu nodes, keep_samples %d, "
      "build_threads %d: build %.3f s, solve %.3f s, total %.3f s, %d iterations, termination %s, "
      "trust warnings %ld; RSS inputs %.0f MiB, peak %.0f MiB (%s), batch %.0f MiB; 3D mean error "
      "%.3f m\n",
      duration_s / 3600.0, imu.size(), imu_rate_hz, sim_s, r.states.size(),
      opt.keep_imu_samples ? 1 : 0, opt.build_threads, r.report.build_s, r.report.solve_s, total_s,
      r.report.iterations, termination.c_str(), r.report.trust_warnings, rss_inputs_mib, hwm_mib,
      peak_reset ? "during run_batch" : "whole process: clear_refs failed",
      hwm_mib - rss_inputs_mib, err / r.states.size());
  std::printf("run_batch CPU time %.3f s (wall %.3f s)\n", cpu_s, total_s);
  std::printf("warm start: %d chunks, %d iterations, %.3f s (in the solve time)\n",
              r.report.warm_start_chunks, r.report.warm_start_iterations, r.report.warm_start_s);
  std::printf("positions used %ld, rejected %ld; %s\n", r.report.positions_used,
              r.report.positions_rejected, r.report.solver_summary.c_str());
  std::printf("final cost %.15e\n", r.report.final_cost);
  if (!states_out.empty()) {
    std::FILE* f = std::fopen(states_out.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", states_out.c_str());
      return 1;
    }
    for (const NavState& s : r.states)
      std::fprintf(f, "%.17g %.17g %.17g %.17g\n", s.t_s, s.p_ecef_m.x(), s.p_ecef_m.y(),
                   s.p_ecef_m.z());
    std::fclose(f);
  }
  for (size_t k = 0; k < r.report.warnings.size() && k < 5; ++k)
    std::printf("warning: %s\n", r.report.warnings[k].c_str());
  return 0;
}
