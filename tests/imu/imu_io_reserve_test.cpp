// read_imu_csv sizes its sample vector from the file size and the first 64 KiB's lines. The
// guess must never change what is read: a file whose head has shorter lines than its tail (the
// guess too small), one with a long comment block at the top (too large), and a FIFO (no size;
// the guess must not consume the stream) all read every sample exactly.

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/imu/imu_io.hpp"

namespace plnav {
namespace {

/// n samples at 200 Hz from t0_s, gyro and accel with 0.01 white noise (accel around -g).
std::vector<ImuSample> samples(size_t n, double t0_s, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<ImuSample> out(n);
  for (size_t k = 0; k < n; ++k) {
    out[k].t_s = t0_s + 0.005 * static_cast<double>(k);
    out[k].gyro_rad_s = {noise(rng), noise(rng), noise(rng)};
    out[k].accel_m_s2 = {noise(rng), noise(rng), -9.81 + noise(rng)};
  }
  return out;
}

std::string row(const ImuSample& s, bool short_form) {
  // Short rows: values rounded to 3 decimals (~45 bytes); long rows: shortest round trip
  // (~130 bytes). The expected values are what the text says, parsed by the same rule.
  if (short_form)
    return fmt::format("{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", s.t_s,
                       s.gyro_rad_s.x(), s.gyro_rad_s.y(), s.gyro_rad_s.z(), s.accel_m_s2.x(),
                       s.accel_m_s2.y(), s.accel_m_s2.z());
  return fmt::format("{},{},{},{},{},{},{}\n", s.t_s, s.gyro_rad_s.x(), s.gyro_rad_s.y(),
                     s.gyro_rad_s.z(), s.accel_m_s2.x(), s.accel_m_s2.y(), s.accel_m_s2.z());
}

void expect_reads_back(const std::string& path, const std::string& text) {
  // Truth: the file's own text, field by field with strtod (glibc, correctly rounded).
  std::vector<std::vector<double>> want;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::vector<double> v;
    const char* p = line.c_str();
    for (int c = 0; c < 7; ++c) {
      char* q = nullptr;
      v.push_back(std::strtod(p, &q));
      p = q + 1;
    }
    want.push_back(v);
  }
  const ImuSamples got = read_imu_csv(path);
  ASSERT_EQ(got.samples.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    const ImuSample& s = got.samples[k];
    ASSERT_EQ(s.t_s, want[k][0]) << k;
    ASSERT_EQ(s.gyro_rad_s, Eigen::Vector3d(want[k][1], want[k][2], want[k][3])) << k;
    ASSERT_EQ(s.accel_m_s2, Eigen::Vector3d(want[k][4], want[k][5], want[k][6])) << k;
  }
}

TEST(ImuIoReserve, ShortHeadLongTailReadsEverySample) {
  // 2,000 short rows (~110 KB, more than the 64 KiB sampled) then 20,000 long ones: the line
  // count guessed from the head is ~2.6x too large; the other file (10,000 long rows, then
  // 12,000 short) gives a guess ~30 % too small, so the vector must grow past it.
  const auto s = samples(22000, 1325096880.0, 1);
  std::string short_head =
      "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,"
      "accel_y_m_s2,accel_z_m_s2\n";
  std::string long_head = short_head;
  for (size_t k = 0; k < s.size(); ++k) {
    short_head += row(s[k], k < 2000);
    long_head += row(s[k], k >= 10000);
  }
  const auto dir = test::temp_dir("imu_io_reserve");
  for (const auto& [name, text] :
       {std::pair{"short_head.csv", short_head}, std::pair{"long_head.csv", long_head}}) {
    SCOPED_TRACE(name);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    expect_reads_back(path, text);
  }
}

TEST(ImuIoReserve, CommentBlockAtTheTopReadsEverySample) {
  std::string text;
  for (int k = 0; k < 3000; ++k)  // ~30 KiB of short comment lines: the guess is far too large
    text += "# note\n";
  for (const ImuSample& s : samples(500, 100.0, 2))
    text += row(s, false);
  const std::string path = (test::temp_dir("imu_io_reserve_comments") / "imu.csv").string();
  std::ofstream(path, std::ios::binary) << text;
  expect_reads_back(path, text);
  EXPECT_EQ(read_imu_csv(path).report.comment_lines, 3000);
}

TEST(ImuIoReserve, FifoHasNoSizeAndIsReadOnce) {
  // A named pipe has no size: the guess must not open and drain it before the reader does.
  std::string text;
  for (const ImuSample& s : samples(5000, 200.0, 3))
    text += row(s, false);
  const std::string path = (test::temp_dir("imu_io_reserve_fifo") / "imu.fifo").string();
  std::remove(path.c_str());
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(path, std::ios::binary) << text; });
  const ImuSamples got = read_imu_csv(path);
  writer.join();
  EXPECT_EQ(got.samples.size(), 5000u);
  EXPECT_EQ(got.samples.back().t_s, 200.0 + 0.005 * 4999);
}

}  // namespace
}  // namespace plnav
