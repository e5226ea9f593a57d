// plnav fuse scale on files (issue 20 item 8): writes the benchmarks' drive (bench_drive.hpp:
// automotive MEMS IMU at 200 Hz, 1 Hz fixes with 2 m white noise per axis) as a plnav IMU CSV,
// a plain-CSV positions file (ECEF, one sigma) and a run file for each length, then runs
// `PLNAV fuse --config run.yaml --out fused.csv --timing` on them, the lengths in turn (1 h,
// 10 h, 1 h, 10 h, ...: a drift of the machine's speed hits every length alike), and prints for
// each length the median over the runs of every --timing stage (wall and CPU time) and of the
// whole process' wall time, then the ratio of each median to the first length's. The goal is
// 10 h <= 11x the 1 h (README "Performance"). Prints figures; not a test.
//
// --timing gives user and system time per stage (plnav from issue 20 on); their medians and
// ratios are printed too: the system time of the first touch of fresh memory is the machine's
// (bench_first_touch), not plnav's.
//
// Usage: bench_fuse_scale PLNAV [hours=1,10] [runs=3] [dir=DIR] [reuse=0|1]
//   PLNAV    the plnav binary (build/plnav)
//   hours    comma-separated lengths of the drive in hours; ratios are to the first
//   runs     plnav fuse runs per length (the median is printed)
//   dir      where the files go (default /tmp/plnav_fuse_scale; ~1 GB for 10 h)
//   reuse=1  keep the files of an earlier call in dir (same hours) instead of writing them
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

#include "bench_drive.hpp"
#include "plnav/core/median.hpp"
#include "plnav/imu/imu_error_model.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/imu/imu_model.hpp"

using namespace plnav;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

/// Writes imu.csv, positions.csv and run.yaml for a drive of duration_s into dir.
void write_inputs(const fs::path& dir, double duration_s) {
  fs::create_directories(dir);
  const Trajectory traj = bench::make_drive(duration_s);
  const ImuErrorModel model = ImuErrorModel::automotive();
  {
    const SimulatedImu sim =
        simulate_imu(traj, model, traj.start_time_s(), traj.start_time_s() + duration_s);
    write_imu_csv((dir / "imu.csv").string(), sim.samples);
  }
  const std::vector<fgo::PositionFix> fixes = bench::noisy_fixes(traj, duration_s);
  std::FILE* f = std::fopen((dir / "positions.csv").c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + (dir / "positions.csv").string());
  fmt::print(f, "gps_s,x_m,y_m,z_m,sigma_m\n");
  for (const fgo::PositionFix& p : fixes)
    fmt::print(f, "{:.3f},{:.4f},{:.4f},{:.4f},{:.3f}\n", p.t_s, p.p_ant_ecef_m.x(),
               p.p_ant_ecef_m.y(), p.p_ant_ecef_m.z(), std::sqrt(p.cov_ecef_m2(0, 0)));
  std::fclose(f);
  // The automotive preset's densities and turn-on biases in the run file's units
  // (ImuErrorModel::automotive); the antenna is at the IMU (bench_drive's fixes).
  std::FILE* y = std::fopen((dir / "run.yaml").c_str(), "w");
  if (!y) throw std::runtime_error("cannot write " + (dir / "run.yaml").string());
  fmt::print(y,
             "imu: {{file: imu.csv}}\n"
             "positions: {{file: positions.csv}}\n"
             "noise: {{gyro_arw_deg_sqrt_h: 0.3, accel_vrw_m_s_sqrt_h: 0.1,\n"
             "        gyro_bias_rw_deg_h_sqrt_h: 10, accel_bias_rw_mg_sqrt_h: 0.1}}\n"
             "prior: {{gyro_bias_deg_h: 50, accel_bias_mg: 5}}\n"
             "lever_arm_frd_m: [0, 0, 0]\n"
             "init: {{mode: auto}}\n"
             "solver: {{mode: batch}}\n");
  std::fclose(y);
}

struct Run {
  double process_wall_s = 0.0;
  /// name -> {wall, CPU, user, sys} (s); user and sys are 0 from a plnav without them.
  std::map<std::string, std::array<double, 4>> stage;
  std::vector<std::string> order;  ///< stage names as printed
};

/// One plnav fuse run in dir; its --timing lines parsed.
Run run_fuse(const std::string& plnav, const fs::path& dir) {
  const std::string cmd = fmt::format(
      "cd '{}' && '{}' fuse --config run.yaml --out fused.csv "
      "--timing 2>&1",
      dir.string(), plnav);
  const auto t0 = Clock::now();
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + cmd);
  Run r;
  char buf[4096];
  std::string log;
  while (std::fgets(buf, sizeof buf, p)) {
    const std::string line = buf;
    log += line;
    const std::string tag = "plnav fuse: timing: ";
    const size_t at = line.find(tag);
    const size_t w = line.find(" wall ");
    if (at == std::string::npos || w == std::string::npos) continue;
    std::string name = line.substr(at + tag.size(), w - at - tag.size());
    name.erase(name.find_last_not_of(' ') + 1);
    double wall = 0.0, cpu = 0.0, user = 0.0, sys = 0.0;
    if (std::sscanf(line.c_str() + w, " wall %lf s, CPU %lf s", &wall, &cpu) == 2) {
      const size_t u = line.find("(user ");
      if (u != std::string::npos)
        std::sscanf(line.c_str() + u, "(user %lf s, sys %lf s", &user, &sys);
      r.stage[name] = {wall, cpu, user, sys};
      r.order.push_back(name);
    }
  }
  const int rc = pclose(p);
  r.process_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (rc != 0 || r.stage.empty())
    throw std::runtime_error("plnav fuse failed in " + dir.string() + ":\n" + log);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: bench_fuse_scale PLNAV [hours=1,10] [runs=3] [dir=DIR] "
                 "[reuse=0|1]\n");
    return 2;
  }
  const std::string plnav = fs::absolute(argv[1]).string();
  std::vector<double> hours = {1.0, 10.0};
  int runs = 3;
  fs::path dir = "/tmp/plnav_fuse_scale";
  bool reuse = false;
  for (int a = 2; a < argc; ++a) {
    const std::string arg = argv[a];
    const size_t eq = arg.find('=');
    const std::string key = arg.substr(0, eq),
                      value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "hours") {
      hours.clear();
      for (size_t b = 0; b <= value.size();) {
        const size_t e = std::min(value.find(',', b), value.size());
        hours.push_back(std::atof(value.substr(b, e - b).c_str()));
        b = e + 1;
      }
    } else if (key == "runs") {
      runs = std::max(1, std::atoi(value.c_str()));
    } else if (key == "dir") {
      dir = value;
    } else if (key == "reuse") {
      reuse = value == "1";
    } else {
      std::fprintf(stderr, "unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  std::vector<fs::path> dirs;
  for (const double h : hours) {
    dirs.push_back(dir / fmt::format("{}h", h));
    if (reuse && fs::exists(dirs.back() / "run.yaml")) continue;
    const auto t = Clock::now();
    write_inputs(dirs.back(), 3600.0 * h);
    std::printf("%g h: wrote %s (IMU %.0f MB) in %.1f s\n", h, dirs.back().c_str(),
                static_cast<double>(fs::file_size(dirs.back() / "imu.csv")) / 1e6,
                std::chrono::duration<double>(Clock::now() - t).count());
    std::fflush(stdout);
  }
  // Written pages still in the page cache would be flushed to disk during the first runs.
  ::sync();
  std::vector<std::vector<Run>> res(hours.size());
  for (int k = 0; k < runs; ++k)
    for (size_t i = 0; i < hours.size(); ++i)
      res[i].push_back(run_fuse(plnav, dirs[i]));

  // Stage names in the order plnav prints them, then the whole process.
  std::vector<std::string> names = res[0][0].order;
  // Per stage and length: the medians of wall, CPU, user and sys time over the runs.
  std::map<std::string, std::vector<std::array<double, 4>>> med;
  for (size_t i = 0; i < hours.size(); ++i) {
    for (const std::string& n : names) {
      std::array<double, 4> m{};
      for (int q = 0; q < 4; ++q) {
        std::vector<double> v;
        for (const Run& r : res[i])
          v.push_back(r.stage.count(n) ? r.stage.at(n)[q] : 0.0);
        m[q] = mean_of_two_median(v);
      }
      med[n].push_back(m);
    }
    std::vector<double> pw;
    for (const Run& r : res[i])
      pw.push_back(r.process_wall_s);
    med["process"].push_back({mean_of_two_median(pw), 0.0, 0.0, 0.0});
  }
  names.push_back("process");
  std::printf(
      "median of %d runs per length: wall / CPU (user + sys) s; in parentheses the ratio "
      "to %g h of wall / CPU / user / sys\n",
      runs, hours[0]);
  const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  for (const std::string& n : names) {
    std::printf("%-20s", n.c_str());
    for (size_t i = 0; i < hours.size(); ++i) {
      const std::array<double, 4>& m = med[n][i];
      const std::array<double, 4>& m0 = med[n][0];
      if (n == "process")
        std::printf("  %g h: wall %.3f", hours[i], m[0]);
      else
        std::printf("  %g h: %.3f / %.3f (%.3f + %.3f)", hours[i], m[0], m[1], m[2], m[3]);
      if (i > 0)
        std::printf(" (%.2fx / %.2fx / %.2fx / %.2fx)", ratio(m[0], m0[0]), ratio(m[1], m0[1]),
                    ratio(m[2], m0[2]), ratio(m[3], m0[3]));
    }
    std::printf("\n");
  }
  return 0;
}
