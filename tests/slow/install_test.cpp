// `cmake --install` into a temporary prefix, then the installed plnav runs the shipped default
// from a working directory outside the source tree (issue 20 item 9): it must find
// <prefix>/share/plnav/examples/parking_lot relative to itself, not the source tree's copy.
// In tests/slow: it runs the whole default experiment once (a few seconds in Release).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/test_data.hpp"
#include "common/text_file.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

TEST(Install, InstalledPlnavRunsTheShippedDefaultFromItsOwnShareFolder) {
  const fs::path root = fs::canonical(test::temp_dir("slow_install"));
  const fs::path prefix = root / "prefix";
  const fs::path log = root / "install.txt";
  const std::string install = fmt::format("cmake --install '{}' --prefix '{}' > '{}' 2>&1",
                                          PLNAV_BINARY_DIR, prefix.string(), log.string());
  ASSERT_EQ(std::system(install.c_str()), 0) << test::read_file(log);
  const fs::path exe = prefix / "bin" / "plnav";
  const fs::path shipped = prefix / "share" / "plnav" / "examples" / "parking_lot";
  ASSERT_TRUE(fs::is_regular_file(exe));
  ASSERT_TRUE(fs::is_regular_file(shipped / "scenario.yaml"));
  ASSERT_TRUE(fs::is_regular_file(shipped / "brdc0010.22n"));
  const fs::path cwd = root / "elsewhere";
  fs::create_directories(cwd);
  const fs::path err = root / "run_err.txt";
  const std::string run = fmt::format("cd '{}' && '{}' run --out out > '{}' 2> '{}'", cwd.string(),
                                      exe.string(), (root / "run_out.txt").string(), err.string());
  ASSERT_EQ(std::system(run.c_str()), 0) << test::read_file(err);
  const std::string progress = test::read_file(err);
  // The path used is the installed copy's, and the source tree's is nowhere in the log.
  EXPECT_NE(progress.find("simulating the default " + (shipped / "scenario.yaml").string()),
            std::string::npos)
      << progress;
  EXPECT_EQ(progress.find(PLNAV_SOURCE_DIR "/examples"), std::string::npos) << progress;
  const nlohmann::json j = nlohmann::json::parse(test::read_file(cwd / "out" / "results.json"));
  EXPECT_EQ(j.at("experiment"), "parking_lot");
  EXPECT_EQ(j.at("configurations").size(), 4u);
}

}  // namespace
}  // namespace plnav
