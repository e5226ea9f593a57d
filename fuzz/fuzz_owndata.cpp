// Fuzz targets: own-data layouts (examples/own_data, docs/io.md) read with the options the
// run-file keys give them: plain-CSV positions in ECEF and LLH (auto-detected), local ENU and
// NED metres with an origin and constant sigmas, and IMU tables in other layouts (tab-separated
// seconds of week in g and deg/s with columns given; KF-GINS increments).
#include "driver.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/io/positions.hpp"

int main(int argc, char** argv) {
  using plnav::fuzz::source_path;
  const std::string d = "examples/own_data/";
  const double week_s = 2190 * 604800.0;  // the examples' GPS week
  const std::vector<plnav::fuzz::Target> targets = {
      {"positions_plain",
       "positions.csv",
       {source_path(d + "positions_ecef.csv"), source_path(d + "positions_llh.csv")},
       [](const std::string& p) {
         plnav::PositionReadOptions o;
         o.format = plnav::PositionFormat::kPlainCsv;
         o.keep_quality = {5};
         (void)plnav::read_positions(p, o);
       }},
      {"positions_local",
       "positions.csv",
       {source_path(d + "positions_enu.csv"), source_path(d + "positions_ned.tsv")},
       [](const std::string& p) {
         plnav::PositionReadOptions o;
         o.local_origin = plnav::Llh{48.08, 11.638, 540.0};
         o.sigma_override_h_m = 1.0;  // positions.sigma_h_m / sigma_u_m (the NED file has none)
         o.sigma_override_u_m = 2.0;
         (void)plnav::read_positions(p, o);
       }},
      {"imu_table",
       "imu.tsv",
       {source_path(d + "imu_tab_deg_g.tsv")},
       [week_s](const std::string& p) {
         plnav::ImuTableOptions o;
         o.separator = plnav::Separator::kTab;
         o.time_column = 0;
         o.accel_columns = {1, 2, 3};
         o.gyro_columns = {4, 5, 6};
         o.accel_unit = plnav::AccelUnit::kStandardGravity;
         o.gyro_unit = plnav::GyroUnit::kDegPerSecond;
         o.time_offset_s = week_s;
         (void)plnav::read_imu_csv(p, o);
       }},
      {"imu_kf_gins",
       "imu.txt",
       {source_path(d + "imu_kf_gins.txt")},
       [week_s](const std::string& p) {
         plnav::ImuTableOptions o = plnav::ImuTableOptions::kf_gins_increments();
         o.time_offset_s = week_s;
         (void)plnav::read_imu_csv(p, o);
       }},
  };
  return plnav::fuzz::run_fuzz_main(argc, argv, targets);
}
