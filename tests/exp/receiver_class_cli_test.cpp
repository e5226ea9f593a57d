// plnav ls --receiver-class / --base-receiver-class on the real Septentrio pair: the summary
// names the class and the resolved weighting, an explicit --sigma-a wins over the class, and an
// unknown class is an error naming the valid ones (exit 1).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "exp_fixture.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// Exit status of `plnav ls ARGS` with stdout and stderr in log.
int run_ls_with_class(const std::string& args, const fs::path& log) {
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  const int rc =
      std::system(fmt::format("{} ls {} > {} 2>&1", exe.string(), args, log.string()).c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(ReceiverClassCli, LsNamesTheClassAndItsWeighting) {
  if (!fs::exists(fs::path(PLNAV_BINARY_DIR) / "plnav")) GTEST_SKIP() << "CLI not built";
  PLNAV_DATA_OR_SKIP(data, "matrtklib_static_mosaic");
  const fs::path dir = test::temp_dir("receiver_class_cli");
  const std::string files =
      fmt::format("--rover {0}/rover.obs --base {0}/base.obs --nav {0}/base.nav --out {1}",
                  data.string(), (dir / "ls.csv").string());
  ASSERT_EQ(run_ls_with_class(files + " --receiver-class geodetic --base-receiver-class ublox",
                              dir / "geo.log"),
            0)
      << test::read_file(dir / "geo.log");
  // RMS of geodetic 0.12 and ublox 0.15: sqrt((0.0144 + 0.0225) / 2) = 0.135831.
  EXPECT_NE(test::read_file(dir / "geo.log")
                .find("weighting: receiver_class geodetic (base ublox): sat_sigma_a_m 0.135831, "
                      "sat_sigma_b_m 0.135831"),
            std::string::npos)
      << test::read_file(dir / "geo.log");
  ASSERT_EQ(run_ls_with_class(files + " --sigma-a 0.5", dir / "explicit.log"), 0);
  EXPECT_NE(test::read_file(dir / "explicit.log")
                .find("receiver_class ublox (base ublox): sat_sigma_a_m 0.5, sat_sigma_b_m 0.15"),
            std::string::npos)
      << test::read_file(dir / "explicit.log");
  EXPECT_EQ(run_ls_with_class(files + " --receiver-class f9p", dir / "bad.log"), 1);
  EXPECT_NE(test::read_file(dir / "bad.log")
                .find("--receiver-class: unknown receiver class 'f9p' (valid: ublox, sdr, "
                      "geodetic)"),
            std::string::npos)
      << test::read_file(dir / "bad.log");
}

}  // namespace
}  // namespace plnav
