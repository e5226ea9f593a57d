// RINEX 3.04 writer: round trip through the reader, header layout, and RTKLIB reading it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {
namespace {

/// A simulator-like file: GPS C1C L1C D1C S1C and pseudolites E51/E52 with C1C L1C S1C.
RinexObs synthetic_obs(int n_epochs, size_t gps_types = 4) {
  RinexObs o;
  o.header.marker_name = "ROVER";
  o.header.receiver_type = "PLNAV SIM";
  o.header.antenna_type = "SIMANT";
  o.header.approx_position_ecef_m = {4177000.1234, 855000.5678, 4727000.9012};
  o.header.has_approx_position = true;
  o.header.antenna_delta_hen_m = {0.1249, 0.0, 0.0};
  o.header.interval_s = 0.1;
  o.header.leap_seconds = 18;
  const char* g[] = {"C1C", "L1C", "D1C", "S1C", "C2W", "L2W", "D2W", "S2W", "C2L",
                     "L2L", "D2L", "S2L", "C5Q", "L5Q", "D5Q", "S5Q", "C1W"};
  for (size_t k = 0; k < gps_types; ++k)
    o.header.obs_types['G'].push_back(obs_code(g[k]));
  o.header.obs_types['E'] = {obs_code("C1C"), obs_code("L1C"), obs_code("S1C")};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n_epochs; ++i) {
    ObsEpoch e;
    // 0.1 s steps from an odd start: epochs whose seconds round at the 1e-7 s digit.
    e.time = GpsTime::from_week_tow(2300, 345599.0 + 0.1 * i);
    e.clock_offset_s = i == 1 ? 1.234567890123e-4 : 0.0;
    for (int prn : {3, 7, 12, 31}) {
      SatObservations s{SatId{GnssSystem::kGps, prn}, {}};
      for (size_t k = 0; k < gps_types; ++k) {
        ObsValue v;
        const char t = o.header.obs_types['G'][k][0];
        v.value = t == 'C'   ? 2.0e7 + 5e6 * u(rng)
                  : t == 'L' ? 1.0e8 + 2e7 * u(rng)
                  : t == 'D' ? -4000.0 + 8000.0 * u(rng)
                             : 30.0 + 20.0 * u(rng);
        v.lli = (prn == 7 && t == 'L') ? 1 : 0;
        v.ssi = t == 'S' ? 0 : 1 + static_cast<int>(8.99 * u(rng));
        if (prn == 12 && k == 2) v = ObsValue{};  // a blank Doppler in the middle
        s.values.push_back(v);
      }
      e.sats.push_back(s);
    }
    for (int prn : {51, 52}) {
      // Pseudolite ranges of a few hundred metres, phase negative (receiver clock).
      SatObservations s{SatId{GnssSystem::kGalileo, prn},
                        {ObsValue{150.0 + 300.0 * u(rng), 0, 8}, ObsValue{-1.0e6 * u(rng), 0, 8},
                         ObsValue{55.25, 0, 0}}};
      e.sats.push_back(s);
    }
    o.epochs.push_back(e);
  }
  return o;
}

/// The value RINEX F14.3 stores.
double printed(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

void expect_round_trip(const RinexObs& in, const RinexObs& back) {
  EXPECT_NEAR(back.header.version, 3.04, 1e-12);
  EXPECT_EQ(back.header.marker_name, in.header.marker_name);
  EXPECT_EQ(back.header.receiver_type, in.header.receiver_type);
  EXPECT_EQ(back.header.antenna_type, in.header.antenna_type);
  EXPECT_LT((back.header.approx_position_ecef_m - in.header.approx_position_ecef_m).norm(), 1e-9);
  EXPECT_LT((back.header.antenna_delta_hen_m - in.header.antenna_delta_hen_m).norm(), 1e-12);
  EXPECT_EQ(back.header.obs_types, in.header.obs_types);
  EXPECT_DOUBLE_EQ(back.header.interval_s, in.header.interval_s);
  EXPECT_EQ(back.header.leap_seconds, in.header.leap_seconds);
  EXPECT_NEAR(back.header.first_obs - in.epochs.front().time, 0.0, 1e-7);
  ASSERT_EQ(back.epochs.size(), in.epochs.size());
  for (size_t i = 0; i < in.epochs.size(); ++i) {
    const ObsEpoch& a = in.epochs[i];
    const ObsEpoch& b = back.epochs[i];
    EXPECT_NEAR(b.time - a.time, 0.0, 0.6e-7);  // F11.7 seconds
    EXPECT_NEAR(b.clock_offset_s, a.clock_offset_s, 1e-12);
    ASSERT_EQ(b.sats.size(), a.sats.size());
    for (size_t s = 0; s < a.sats.size(); ++s) {
      EXPECT_EQ(b.sats[s].sat, a.sats[s].sat);
      ASSERT_EQ(b.sats[s].values.size(), a.sats[s].values.size());
      for (size_t k = 0; k < a.sats[s].values.size(); ++k) {
        const ObsValue& va = a.sats[s].values[k];
        const ObsValue& vb = b.sats[s].values[k];
        ASSERT_EQ(vb.valid(), va.valid());
        if (!va.valid()) continue;
        // Both sides are the same decimal string: equal to ~1 ulp of a 1e8 value.
        EXPECT_NEAR(vb.value, printed(va.value), 1e-7);
        EXPECT_EQ(vb.lli, va.lli);
        EXPECT_EQ(vb.ssi, va.ssi);
      }
    }
  }
}

TEST(RinexWriter, RoundTripSimulatorLayout) {
  const auto dir = test::temp_dir("rinex_writer_rt");
  const RinexObs in = synthetic_obs(30);
  const std::string path = (dir / "rover.obs").string();
  write_rinex_obs(path, in);
  const RinexObs back = read_rinex_obs(path);
  expect_round_trip(in, back);
  EXPECT_TRUE(back.skipped.empty());
}

TEST(RinexWriter, HeaderColumnsAndEpochLine) {
  const auto dir = test::temp_dir("rinex_writer_layout");
  const std::string path = (dir / "a.obs").string();
  write_rinex_obs(path, synthetic_obs(2, 17));  // 17 GPS types: one continuation line
  std::ifstream f(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(f, line))
    lines.push_back(line);
  ASSERT_GT(lines.size(), 20u);
  EXPECT_EQ(lines[0].substr(0, 9), "     3.04");
  EXPECT_EQ(lines[0].substr(20, 16), "OBSERVATION DATA");
  EXPECT_EQ(lines[0][40], 'M');
  size_t end = 0;
  int sys_lines = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].size() >= 60 && lines[i].substr(60).rfind("SYS / # / OBS TYPES", 0) == 0)
      ++sys_lines;
    if (lines[i].find("END OF HEADER") != std::string::npos) {
      end = i;
      break;
    }
    EXPECT_LE(lines[i].size(), 80u) << lines[i];
    EXPECT_GE(lines[i].size(), 61u) << "label must start at column 61: " << lines[i];
  }
  EXPECT_EQ(sys_lines, 3);  // G (13 + 4 on a continuation line) and E
  ASSERT_GT(end, 0u);
  // First epoch: week 2300 starts Sunday 2024-02-04; tow 345599 = Wednesday 23:59:59.
  EXPECT_EQ(lines[end + 1], "> 2024 02 07 23 59 59.0000000  0  6");
  // The second epoch carries a receiver clock offset (6X, F15.12 after the count).
  const std::string& second = lines[end + 2 + 6];
  EXPECT_EQ(second.substr(0, 35), "> 2024 02 07 23 59 59.1000000  0  6");
  EXPECT_EQ(second.substr(35), "       0.000123456789");
  // Satellite line: id, then F14.3 + LLI + SSI per value.
  EXPECT_EQ(lines[end + 2].substr(0, 3), "G03");
}

TEST(RinexWriter, RejectsInconsistentData) {
  const auto dir = test::temp_dir("rinex_writer_bad");
  RinexObs o = synthetic_obs(3);
  o.epochs[1].sats[0].values.pop_back();
  EXPECT_THROW(write_rinex_obs((dir / "a.obs").string(), o), InputError);
  o = synthetic_obs(3);
  o.epochs[2].sats[0].values[0].value = 1e12;  // does not fit F14.3
  EXPECT_THROW(write_rinex_obs((dir / "b.obs").string(), o), InputError);
  o = synthetic_obs(3);
  std::swap(o.epochs[0], o.epochs[1]);
  EXPECT_THROW(write_rinex_obs((dir / "c.obs").string(), o), InputError);
  o = synthetic_obs(3);
  o.epochs[0].sats[0].sat = SatId{GnssSystem::kBeidou, 5};  // no obs types for C
  EXPECT_THROW(write_rinex_obs((dir / "d.obs").string(), o), InputError);
  EXPECT_THROW(write_rinex_obs("/nonexistent_dir/x.obs", synthetic_obs(1)), InputError);
}

/// Runs the writer and returns the InputError text ("" and a test failure when none).
std::string write_error(const std::string& path, const RinexObs& o) {
  try {
    write_rinex_obs(path, o);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  ADD_FAILURE() << path << ": written without error";
  return "";
}

// What the simulator once wrote and plnav could not read back: inf observations (a PL clock
// random walk of 1e300) and an APPROX POSITION whose F14.4 fields ran into each other (a lever
// arm of 1e10 m). The writer refuses every value it cannot represent, naming it.
TEST(RinexWriter, RefusesNonFiniteAndOutOfRangeValues) {
  const auto dir = test::temp_dir("rinex_writer_range");
  auto has = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  for (const double bad : {INFINITY, -INFINITY}) {
    RinexObs o = synthetic_obs(3);
    o.epochs[1].sats[4].values[0].value = bad;  // E51 C1C
    const std::string msg = write_error((dir / "inf.obs").string(), o);
    EXPECT_TRUE(has(msg, "E51 at ") && has(msg, "is not finite")) << msg;
  }
  RinexObs o = synthetic_obs(2);
  o.header.approx_position_ecef_m.y() = 1e10;  // 1e10 needs 16 characters with 4 decimals
  std::string msg = write_error((dir / "pos.obs").string(), o);
  EXPECT_TRUE(has(msg, "APPROX POSITION XYZ component 2") && has(msg, "does not fit RINEX F14.4"))
      << msg;
  o = synthetic_obs(2);
  o.header.approx_position_ecef_m.x() = -1e9;  // "-1000000000.0000": 16 characters
  EXPECT_TRUE(has(write_error((dir / "neg.obs").string(), o), "component 1"));
  o = synthetic_obs(2);
  o.header.approx_position_ecef_m.z() = std::nan("");
  EXPECT_TRUE(has(write_error((dir / "nan.obs").string(), o), "is not finite"));
  o = synthetic_obs(2);
  o.header.antenna_delta_hen_m.x() = INFINITY;
  EXPECT_TRUE(has(write_error((dir / "delta.obs").string(), o), "ANTENNA: DELTA H/E/N"));
  o = synthetic_obs(2);
  o.header.interval_s = 1e12;
  EXPECT_TRUE(has(write_error((dir / "interval.obs").string(), o), "INTERVAL"));
  o = synthetic_obs(2);
  o.epochs[1].clock_offset_s = 1e3;  // F15.12 holds -9.999999999999 to 99.999999999999 s
  EXPECT_TRUE(has(write_error((dir / "clock.obs").string(), o), "receiver clock offset"));
  o = synthetic_obs(2);
  o.epochs[0].clock_offset_s = -INFINITY;
  EXPECT_TRUE(has(write_error((dir / "clock_inf.obs").string(), o), "is not finite"));
  o = synthetic_obs(2);
  o.epochs[0].time.tow_s = std::nan("");
  EXPECT_TRUE(has(write_error((dir / "time_nan.obs").string(), o), "time is not finite"));
  o = synthetic_obs(2);
  o.epochs[1].time = GpsTime::from_week_tow(20000, 0.0);  // year 2363
  EXPECT_TRUE(has(write_error((dir / "year.obs").string(), o), "outside the years"));
  // The largest values that do fit are written and read back exactly (to the printed digits).
  o = synthetic_obs(2);
  o.header.approx_position_ecef_m = {-99999999.9999, 999999999.9999, 0.0};
  o.epochs[0].sats[0].values[0].value = 9999999999.999;
  o.epochs[1].sats[0].values[0].value = -999999999.999;
  o.epochs[1].clock_offset_s = -9.999999999999;
  const std::string path = (dir / "edge.obs").string();
  write_rinex_obs(path, o);
  const RinexObs back = read_rinex_obs(path);
  EXPECT_DOUBLE_EQ(back.header.approx_position_ecef_m.x(), -99999999.9999);
  EXPECT_DOUBLE_EQ(back.header.approx_position_ecef_m.y(), 999999999.9999);
  EXPECT_DOUBLE_EQ(back.epochs[0].sats[0].values[0].value, 9999999999.999);
  EXPECT_DOUBLE_EQ(back.epochs[1].sats[0].values[0].value, -999999999.999);
  EXPECT_DOUBLE_EQ(back.epochs[1].clock_offset_s, -9.999999999999);
}

/// Keeps only GPS (and Galileo) satellites: what the simulator writes.
RinexObs gps_only(RinexObs o) {
  o.header.obs_types = {{'G', o.header.obs_types.at('G')}};
  for (auto& e : o.epochs)
    std::erase_if(e.sats, [](const SatObservations& s) { return s.sat.sys != GnssSystem::kGps; });
  return o;
}

/// Runs rnx2rtkp (DGPS, GPS only, 15 deg, base position = its mean single solution) and
/// returns its solution lines (without % comments). stderr (endless progress) is dropped.
std::vector<std::string> rnx2rtkp(const std::string& rover, const std::string& base,
                                  const std::string& nav, const std::string& out) {
  const std::string conf = out + ".conf";
  std::ofstream(conf) << "pos1-navsys =1\nant2-postype =single\n";
  const std::string cmd = "rnx2rtkp -k " + conf + " -p 1 -m 15 -e -o " + out + " " + rover + " " +
                          base + " " + nav + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return {};
  std::ifstream f(out);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);)
    if (!l.empty() && l[0] != '%') lines.push_back(l);
  return lines;
}

TEST(RinexWriter, RtklibReadsWrittenFilesLikeTheOriginals) {
  PLNAV_DATA_OR_SKIP(data, "matrtklib_static_mosaic");
  if (std::system("command -v rnx2rtkp > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "rnx2rtkp not on PATH (Debian package rtklib)";
  const auto dir = test::temp_dir("rinex_writer_rtklib");
  const std::string rover = (data / "rover.obs").string(), base = (data / "base.obs").string();
  const std::string nav = (data / "base.nav").string();
  // Rewrite both files (GPS part) with plnav's writer, then let RTKLIB solve both pairs.
  const std::string rover2 = (dir / "rover.obs").string(), base2 = (dir / "base.obs").string();
  write_rinex_obs(rover2, gps_only(read_rinex_obs(rover)));
  write_rinex_obs(base2, gps_only(read_rinex_obs(base)));
  const auto ref = rnx2rtkp(rover, base, nav, (dir / "ref.pos").string());
  const auto ours = rnx2rtkp(rover2, base2, nav, (dir / "ours.pos").string());
  ASSERT_EQ(ref.size(), 301u);  // every epoch solved from the original files
  // Same solutions from our files: RTKLIB parsed the same GPS observations.
  ASSERT_EQ(ours.size(), ref.size());
  for (size_t i = 0; i < ref.size(); ++i)
    EXPECT_EQ(ours[i], ref[i]) << "epoch " << i;
}

}  // namespace
}  // namespace plnav
