// Where plnav run finds the shipped default (issue 20 item 9): relative to the executable, in
// the `cmake --install` layout <prefix>/share/plnav/examples, through symbolic links, and never
// through a compiled-in source-tree path. A fake layout in a temporary folder, looked up from a
// working directory without examples/.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exp_fixture.hpp"
#include "plnav/exp/simulate_experiment.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// Changes the working directory for the scope of the object.
struct WorkingDirectory {
  explicit WorkingDirectory(const fs::path& p) : previous(fs::current_path()) {
    fs::current_path(p);
  }
  ~WorkingDirectory() { fs::current_path(previous); }
  fs::path previous;
};

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  test::write_file(p, "x\n");
}

TEST(DefaultExample, FoundInTheInstalledLayoutRelativeToTheExecutable) {
  const fs::path root = fs::canonical(test::temp_dir("exp_default_layout"));
  const fs::path prefix = root / "prefix";
  touch(prefix / "bin" / "plnav");
  const fs::path shipped = prefix / "share" / "plnav" / "examples" / "parking_lot";
  touch(shipped / "scenario.yaml");
  // A decoy one level up from bin (the build-folder layout): the installed one comes first.
  touch(prefix / "examples" / "parking_lot" / "scenario.yaml");
  fs::create_directories(root / "elsewhere");
  const WorkingDirectory cwd(root / "elsewhere");
  EXPECT_EQ(exp::find_default_example((prefix / "bin" / "plnav").string()), shipped.string());
  // Through a symbolic link (e.g. ~/bin/plnav -> <prefix>/bin/plnav): the link's target counts.
  fs::create_directories(root / "links");
  fs::create_symlink(prefix / "bin" / "plnav", root / "links" / "plnav");
  EXPECT_EQ(exp::find_default_example((root / "links" / "plnav").string()), shipped.string());
  // Relative to the executable only: no candidate is in the source tree.
  for (const std::string& c : exp::default_example_candidates((prefix / "bin" / "plnav").string()))
    EXPECT_EQ(c.find(PLNAV_SOURCE_DIR), std::string::npos) << c;
}

TEST(DefaultExample, BuildFolderLayoutAndNothingFound) {
  const fs::path root = fs::canonical(test::temp_dir("exp_default_build_layout"));
  // A build folder inside a source tree: <src>/build/plnav finds <src>/examples/parking_lot.
  touch(root / "src" / "build" / "plnav");
  touch(root / "src" / "examples" / "parking_lot" / "scenario.yaml");
  // A copied binary without its share/ folder finds nothing, even with the real source tree on
  // this machine (no compiled-in path).
  touch(root / "lonely" / "bin" / "plnav");
  fs::create_directories(root / "elsewhere");
  const WorkingDirectory cwd(root / "elsewhere");
  EXPECT_EQ(exp::find_default_example((root / "src" / "build" / "plnav").string()),
            (root / "src" / "examples" / "parking_lot").string());
  EXPECT_EQ(exp::find_default_example((root / "lonely" / "bin" / "plnav").string()), "");
  // The working directory's examples/parking_lot comes first (documented order).
  touch(root / "elsewhere" / "examples" / "parking_lot" / "scenario.yaml");
  EXPECT_EQ(exp::find_default_example((root / "lonely" / "bin" / "plnav").string()),
            "examples/parking_lot");
}

}  // namespace
}  // namespace plnav
