// Fuzz targets: the YAML readers of the pseudolite config, the fuse run file (plnav fuse; also
// the fgo: section of an experiment; fuse_tight_config: a coupling: tight run file with the
// options' own checks) and the IMU error model. Files a config names need not
// exist; siblings of the seed are linked next to the mutant.
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "driver.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/imu/imu_error_model.hpp"

int main(int argc, char** argv) {
  using plnav::fuzz::source_path;
  const std::string c = "fuzz/corpus/parking_lot/";
  const std::vector<plnav::fuzz::Target> targets = {
      {"pl_config",
       "pl.yaml",
       {source_path("examples/pl_example.yaml"), source_path(c + "pl.yaml")},
       [](const std::string& p) { (void)plnav::load_pl_config(p); }},
      {"fuse_config",
       "fuse.yaml",
       {source_path(c + "fuse.yaml"), source_path(c + "fuse_tight.yaml"),
        source_path("examples/walk/run.yaml")},
       [](const std::string& p) {
         // The resolved configuration of an accepted file is a run file of the same options
         // (issue 19): printed, read back and printed again, it is the same text.
         const std::string text = plnav::fgo::describe(plnav::fgo::load_fuse_config(p));
         const plnav::fgo::FuseConfig back = plnav::fgo::parse_fuse_config(
             YAML::Load(text), "the printed configuration", plnav::fgo::documented_fuse_defaults());
         if (plnav::fgo::describe(back) != text)
           throw std::logic_error("the printed configuration does not read back:\n" + text);
       }},
      {"fuse_tight_config",
       "fuse.yaml",
       {source_path(c + "fuse_tight.yaml")},
       [](const std::string& p) {
         const plnav::fgo::FuseConfig f = plnav::fgo::load_fuse_config(p);
         f.fgo.validate();  // what plnav fuse checks before a tightly coupled run
         f.tight.validate();
       }},
      {"imu_error_model",
       "imu_error.yaml",
       {source_path(c + "imu_error.yaml")},
       [](const std::string& p) { (void)plnav::load_imu_error_model(p); }},
  };
  return plnav::fuzz::run_fuzz_main(argc, argv, targets);
}
