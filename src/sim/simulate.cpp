#include "plnav/sim/simulate.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "random_stream.hpp"

namespace plnav::sim {

namespace {
/// Random-stream salts of the two receivers (docs/simulate.md: same seed -> same bytes).
constexpr uint64_t kRoverStream = 1;
constexpr uint64_t kBaseStream = 2;

/// Writes a RINEX observation file whose "PGM / RUN BY / DATE" date is the recording start
/// instead of the wall clock (the RINEX writer stamps the current time): same seed, same bytes.
void write_reproducible_obs(const std::string& path, const RinexObs& obs) {
  write_rinex_obs(path, obs);
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const size_t eol = text.find('\n');
  const size_t line2 = eol == std::string::npos ? eol : text.find("PGM / RUN BY / DATE", eol);
  if (line2 == std::string::npos || line2 < eol + 41) return;
  const CalendarTime c = obs.header.first_obs.to_calendar();
  const std::string date =
      fmt::format("{:04d}{:02d}{:02d} {:02d}{:02d}{:02d} GPS ", c.year, c.month, c.day, c.hour,
                  c.minute, static_cast<int>(c.second));
  text.replace(eol + 1 + 40, 20, date);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw InputError(path, 0, "cannot write the file");
}

}  // namespace

Trajectory scenario_trajectory(const Scenario& sc) {
  std::vector<ManoeuvreSegment> segs;
  if (sc.settling_s > 0.0) segs.push_back(ManoeuvreSegment::hold(sc.settling_s));
  segs.insert(segs.end(), sc.trajectory.segments.begin(), sc.trajectory.segments.end());
  const Trajectory drive(TrajectoryStart{sc.origin, sc.trajectory.heading_deg, 0.0, 0.0},
                         sc.trajectory.segments);
  const double rest = sc.duration_s - drive.duration_s();
  // The vehicle holds still after the manoeuvres (a hold needs zero speed: a drive that ends
  // moving cruises instead).
  if (rest > 1e-9) {
    const double v_end = drive.state_at_offset(drive.duration_s()).speed_m_s;
    segs.push_back(v_end == 0.0 ? ManoeuvreSegment::hold(rest) : ManoeuvreSegment::cruise(rest));
  }
  return Trajectory(TrajectoryStart{sc.origin, sc.trajectory.heading_deg, 0.0, sc.start.seconds()},
                    segs);
}

Eigen::Vector3d rover_antenna_ecef_m(const Scenario& sc, const Trajectory& traj, const GpsTime& t) {
  // Offset from the start as an exact GpsTime difference (a GPS-seconds double keeps 0.2 us).
  const double tau = std::clamp(t - sc.start, 0.0, traj.duration_s());
  const TrajectoryState s = traj.state_at_offset(tau);
  return s.p_ecef_m + s.R_eb * sc.lever_arm_frd_m;
}

TruthPoint truth_at(const Scenario& sc, const Trajectory& traj, const GpsTime& t) {
  const TrajectoryState s = traj.state_at_offset(std::clamp(t - sc.start, 0.0, traj.duration_s()));
  TruthPoint p;
  p.time = t;
  p.p_imu_ecef_m = s.p_ecef_m;
  p.p_ant_ecef_m = s.p_ecef_m + s.R_eb * sc.lever_arm_frd_m;
  p.v_imu_ecef_m_s = s.v_ecef_m_s;
  p.v_ant_ecef_m_s = s.v_ecef_m_s + s.R_eb * s.omega_eb_b_rad_s.cross(sc.lever_arm_frd_m);
  // FRD body w.r.t. local NED at the IMU centre, ZYX Euler angles.
  const Eigen::Matrix3d R_nb = rot_ned_from_ecef(llh_from_ecef(s.p_ecef_m)) * s.R_eb;
  p.rpy_deg = Eigen::Vector3d(std::atan2(R_nb(2, 1), R_nb(2, 2)),
                              -std::asin(std::clamp(R_nb(2, 0), -1.0, 1.0)),
                              std::atan2(R_nb(1, 0), R_nb(0, 0))) *
              kRadToDeg;
  return p;
}

SiteTruth draw_site_truth(const Scenario& sc) {
  const EnuFrame enu(ecef_from_llh(sc.origin));
  const Eigen::Matrix3d R_ecef_enu = enu.rot_enu_ecef().transpose();
  // Three samples per vector, always drawn: the explicit values do not shift the others.
  auto draw = [](NormalStream& g, double sigma) -> Eigen::Vector3d {
    const double e = g.normal(), n = g.normal(), u = g.normal();
    return Eigen::Vector3d(e, n, u) * sigma;
  };
  SiteTruth t;
  NormalStream base_rng(sc.seed, Purpose::kSurvey, 0, 0);
  const Eigen::Vector3d base_err = draw(base_rng, sc.survey.base_sigma_m);
  t.base_surveyed_ecef_m =
      sc.base_ecef_m + R_ecef_enu * sc.base_survey_error_enu_m.value_or(base_err);
  for (const auto& pl : sc.pseudolites) {
    NormalStream g(sc.seed, Purpose::kSurvey, 1, static_cast<uint64_t>(pl.sat.index()));
    const Eigen::Vector3d survey = draw(g, sc.survey.pl_sigma_m);
    const Eigen::Vector3d offset = draw(g, sc.survey.pl_phase_centre_sigma_m);
    t.pl_surveyed_ecef_m.push_back(pl.position_ecef_m +
                                   R_ecef_enu * pl.survey_error_enu_m.value_or(survey));
    t.pl_phase_centre_ecef_m.push_back(pl.position_ecef_m +
                                       R_ecef_enu * pl.phase_centre_offset_enu_m.value_or(offset));
  }
  return t;
}

Simulation simulate(const Scenario& sc, const SimulateOptions& opt) {
  Simulation sim;
  sim.sites = draw_site_truth(sc);
  sim.nav = read_rinex_nav(sc.nav_file);
  const EphemerisStore store(sim.nav);
  const Trajectory traj = scenario_trajectory(sc);

  ReceiverSetup rover;
  rover.marker = "ROVER";
  rover.antenna = [&](const GpsTime& t) { return rover_antenna_ecef_m(sc, traj, t); };
  rover.approx_ecef_m = rover_antenna_ecef_m(sc, traj, sc.start);
  rover.errors = sc.rover_errors;
  rover.stream = kRoverStream;
  rover.noise = opt.noise;
  rover.outages = true;
  rover.sky = sc.rover_sky();
  rover.pl_blocking = true;
  rover.pl_phase_centre_ecef_m = sim.sites.pl_phase_centre_ecef_m;
  sim.rover = simulate_receiver(sc, store, sim.nav, rover);

  ReceiverSetup base;
  base.marker = "BASE";
  const Eigen::Vector3d base_pos = sc.base_ecef_m;
  base.antenna = [base_pos](const GpsTime&) { return base_pos; };
  base.approx_ecef_m = base_pos;
  base.errors = sc.base_errors;
  base.stream = kBaseStream;
  base.noise = opt.noise;
  base.pl_phase_centre_ecef_m = sim.sites.pl_phase_centre_ecef_m;
  sim.base = simulate_receiver(sc, store, sim.nav, base);

  ImuErrorModel imu = sc.imu;
  imu.seed = imu_seed(sc.seed);
  sim.imu = simulate_imu(traj, imu, traj.start_time_s(), traj.end_time_s());
  // Truth at every GNSS epoch tag, also inside rover outages (the error there is the point).
  for (const auto& e : sim.base.obs.epochs)
    sim.truth.push_back(truth_at(sc, traj, e.time));
  return sim;
}

std::vector<std::string> write_simulation(const Scenario& sc, const Simulation& sim,
                                          const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool existed = fs::exists(out_dir);
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw InputError(out_dir, 0, "cannot create the output folder");
  const fs::path dir(out_dir);
  const std::string nav_name = fs::path(sc.nav_file).filename().string();
  const std::vector<std::string> names = {"rover.obs", "base.obs", nav_name,         "imu.csv",
                                          "truth.csv", "pl.yaml",  "experiment.yaml"};
  auto write_text = [&](const std::string& name, const std::string& text) {
    std::FILE* f = std::fopen((dir / name).string().c_str(), "wb");
    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
      throw InputError((dir / name).string(), 0, "cannot write the file");
  };
  try {
    write_reproducible_obs((dir / "rover.obs").string(), sim.rover.obs);
    write_reproducible_obs((dir / "base.obs").string(), sim.base.obs);
    if (!fs::exists(dir / nav_name) || !fs::equivalent(sc.nav_file, dir / nav_name)) {
      fs::copy_file(sc.nav_file, dir / nav_name, fs::copy_options::overwrite_existing, ec);
      if (ec)
        throw InputError((dir / nav_name).string(), 0, "cannot copy the nav file: " + ec.message());
    }
    write_imu_csv((dir / "imu.csv").string(), sim.imu.samples);
    write_truth_csv((dir / "truth.csv").string(), sim.truth);
    write_text("pl.yaml", pl_config_yaml(sc, sim.sites));
    write_text("experiment.yaml", experiment_yaml(sc, nav_name, sim.sites));
  } catch (...) {
    // Never a half output: the set's files go (an older complete set would now be mixed with
    // new files), and the folder too when this call created it.
    for (const std::string& n : names)
      if (n != nav_name || !fs::equivalent(sc.nav_file, dir / n, ec)) fs::remove(dir / n, ec);
    if (!existed) fs::remove(dir, ec);
    throw;
  }
  return names;
}

}  // namespace plnav::sim
