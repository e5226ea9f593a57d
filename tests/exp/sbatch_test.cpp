// docs/run.md's Slurm script runs as written (issue 20 item 9): the test takes the script and
// the merge command out of docs/run.md itself (so docs and test cannot drift), submits the
// script through a stub `sbatch` that runs the array tasks one after the other with the Slurm
// variables set, merges the task folders as the docs say, and compares with one
// `plnav run --seeds N` over the same seeds: results.md and results.csv byte for byte, and
// results.json byte for byte once the single run's own keys (fgo_gap, tc_gap, lc_doppler_gap,
// tc_consistency, documented as not merged) are removed. Then the merge's refusals: a glob that
// also catches the merged folder, and the same file twice, name both files and the seed.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "exp_fixture.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

fs::path sbatch_plnav_exe() {
  return fs::path(PLNAV_BINARY_DIR) / "plnav";
}

/// The body of the first ```sh block of docs/run.md whose first line starts with `prefix`.
std::string docs_sh_block(const std::string& prefix) {
  const std::string md = test::read_file(fs::path(PLNAV_SOURCE_DIR) / "docs" / "run.md");
  const std::string open = "```sh\n";
  for (size_t at = md.find(open); at != std::string::npos; at = md.find(open, at + 1)) {
    const size_t body = at + open.size();
    const size_t end = md.find("\n```", body);
    if (end == std::string::npos) break;
    if (md.compare(body, prefix.size(), prefix) == 0) return md.substr(body, end + 1 - body);
  }
  ADD_FAILURE() << "docs/run.md has no ```sh block starting with '" << prefix << "'";
  return {};
}

/// A stand-in for Slurm's sbatch (22.05 behaviour for what the script uses): refuses a script
/// without a #! line, takes --array and --cpus-per-task from the command line or else from the
/// script's #SBATCH lines, and runs every array task in sequence in the submission folder with
/// SLURM_ARRAY_TASK_ID (and the job ids) set, SLURM_CPUS_PER_TASK only when --cpus-per-task is
/// given; each task's output goes to slurm-<job>_<task>.out. Exits 1 at the first failed task.
constexpr const char* kStubSbatch = R"SH(#!/bin/sh
array=""; cpus=""
while [ $# -gt 1 ]; do
  case "$1" in
    --array=*) array=${1#--array=} ;;
    --cpus-per-task=*) cpus=${1#--cpus-per-task=} ;;
    *) echo "stub sbatch: unsupported option $1" >&2; exit 2 ;;
  esac
  shift
done
script=$1
if [ "$(head -c 2 "$script")" != "#!" ]; then
  echo "sbatch: error: This does not look like a batch script.  The first line must start with #! followed by the path to an interpreter." >&2
  exit 1
fi
directive() { sed -n "s/^#SBATCH --$1=\([^ ]*\).*/\1/p" "$script" | head -n 1; }
[ -n "$array" ] || array=$(directive array)
[ -n "$cpus" ] || cpus=$(directive cpus-per-task)
case "$array" in
  *-*) first=${array%-*}; last=${array#*-} ;;
  "") first=""; last="" ;;
  *) first=$array; last=$array ;;
esac
copy="$(pwd)/.sbatch_script"
cp "$script" "$copy" && chmod +x "$copy"
job=4242
if [ -z "$first" ]; then
  env SLURM_JOB_ID=$job SLURM_SUBMIT_DIR="$(pwd)" ${cpus:+SLURM_CPUS_PER_TASK=$cpus} \
    "$copy" > "slurm-$job.out" 2>&1 || exit 1
  exit 0
fi
i=$first
while [ "$i" -le "$last" ]; do
  env SLURM_JOB_ID=$((job + i + 1)) SLURM_ARRAY_JOB_ID=$job SLURM_ARRAY_TASK_ID=$i \
    SLURM_ARRAY_TASK_MIN=$first SLURM_ARRAY_TASK_MAX=$last \
    SLURM_ARRAY_TASK_COUNT=$((last - first + 1)) SLURM_SUBMIT_DIR="$(pwd)" \
    ${cpus:+SLURM_CPUS_PER_TASK=$cpus} "$copy" > "slurm-${job}_$i.out" 2>&1 || {
    echo "stub sbatch: task $i failed:" >&2; cat "slurm-${job}_$i.out" >&2; exit 1; }
  i=$((i + 1))
done
)SH";

/// Runs a shell command in dir with PATH = bin:$PATH; stdout and stderr into dir/log_<tag>.txt.
int sbatch_sh(const fs::path& dir, const fs::path& bin, const std::string& command,
              const std::string& tag, std::string& log) {
  const fs::path log_file = dir / ("log_" + tag + ".txt");
  // The command may be several lines (a block of docs/run.md): a subshell takes them all.
  const std::string cmd =
      fmt::format("cd '{}' && export PATH='{}':\"$PATH\" && (\n{}\n) > '{}' 2>&1", dir.string(),
                  bin.string(), command, log_file.string());
  const int st = std::system(cmd.c_str());
  log = test::read_file(log_file);
  return st;
}

/// results.json without plnav run's own keys (not merged, docs/run.md), as plnav writes JSON.
std::string without_run_keys(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  for (nlohmann::json& c : j.at("configurations"))
    for (const char* k : {"fgo_gap", "tc_gap", "lc_doppler_gap", "tc_consistency"})
      c.erase(k);
  return j.dump(2) + "\n";
}

TEST(Sbatch, DocsScriptThroughStubSbatchMergesToTheSingleRunsBytes) {
  if (!fs::exists(sbatch_plnav_exe())) {
    if (test::in_ci()) FAIL() << "CLI not built in CI: " << sbatch_plnav_exe();
    GTEST_SKIP() << "CLI not built: " << sbatch_plnav_exe();
  }
  const fs::path root = test::temp_dir("exp_sbatch");
  // A short experiment: the default scenario cut to 35 s (10 s settling, a 22 s drive with one
  // turn), two configurations.
  const fs::path rec = root / "recording";
  fs::create_directories(rec);
  fs::copy_file(test::default_scenario().parent_path() / "brdc0010.22n", rec / "brdc0010.22n");
  std::string scenario = test::read_file(test::default_scenario());
  const size_t seg = scenario.find("  segments:\n"), base = scenario.find("\nbase:");
  ASSERT_TRUE(seg != std::string::npos && base != std::string::npos);
  scenario.replace(seg, base - seg,
                   "  segments:\n"
                   "    - speed_change: {speed_m_s: 3.0, duration_s: 6}\n"
                   "    - cruise: {duration_s: 6}\n"
                   "    - turn: {turn_deg: 90, radius_m: 8}\n"
                   "    - speed_change: {speed_m_s: 0.0, duration_s: 6}\n");
  scenario = test::replace_once(scenario, "settling_s: 30", "settling_s: 10");
  test::write_file(rec / "scenario.yaml",
                   test::replace_once(scenario, "duration_s: 80", "duration_s: 25"));
  exp::simulate_experiment((rec / "scenario.yaml").string(), std::nullopt, rec.string());
  const std::string emitted = test::read_file(rec / "experiment.yaml");
  const size_t cut = emitted.find("configurations:");
  ASSERT_NE(cut, std::string::npos) << emitted;
  const fs::path experiment = rec / "short.yaml";
  test::write_file(experiment, emitted.substr(0, cut) +
                                   "configurations:\n  - {name: GPS+2PL, pls: [PL01, PL02]}\n"
                                   "  - {name: GPS, pls: []}\n");

  const fs::path bin = root / "bin", work = root / "work";
  fs::create_directories(bin);
  fs::create_directories(work);
  test::write_file(bin / "sbatch", kStubSbatch);
  fs::permissions(bin / "sbatch", fs::perms::owner_all, fs::perm_options::add);
  // plnav on the PATH: a wrapper that logs its arguments, then runs the built CLI.
  const fs::path calls = root / "plnav_calls.txt";
  test::write_file(bin / "plnav", fmt::format("#!/bin/sh\necho \"$*\" >> '{}'\nexec '{}' \"$@\"\n",
                                              calls.string(), sbatch_plnav_exe().string()));
  fs::permissions(bin / "plnav", fs::perms::owner_all, fs::perm_options::add);
  const std::string script = docs_sh_block("#!");
  ASSERT_FALSE(script.empty());
  test::write_file(work / "plnav_seeds.sh", script);

  // 3 tasks of 2 seeds: seeds 1-6, as the docs' example submission with other numbers.
  std::string log;
  ASSERT_EQ(sbatch_sh(work, bin,
                      fmt::format("EXPERIMENT='{}' SEEDS_PER_TASK=2 sbatch --array=0-2 "
                                  "plnav_seeds.sh",
                                  experiment.string()),
                      "sbatch", log),
            0)
      << log;
  // Task 1 ran seeds 3 and 4 with the script's --cpus-per-task as --jobs.
  EXPECT_NE(
      test::read_file(calls).find(fmt::format(
          "run {} --seeds 2 --jobs 4 --out runs/task_1 --seed-offset 2\n", experiment.string())),
      std::string::npos)
      << test::read_file(calls);
  EXPECT_NE(test::read_file(work / "slurm-4242_1.out").find("seed 3 (1/2): simulating"),
            std::string::npos);
  for (const char* t : {"task_0", "task_1", "task_2"})
    ASSERT_TRUE(fs::is_regular_file(work / "runs" / t / "results.json")) << t;
  const std::string merge = docs_sh_block("plnav merge");
  ASSERT_FALSE(merge.empty());
  ASSERT_EQ(sbatch_sh(work, bin, merge, "merge", log), 0) << log;
  EXPECT_NE(log.find("merged 3 file(s), 6 seed(s)"), std::string::npos) << log;

  ASSERT_EQ(sbatch_sh(root, bin,
                      fmt::format("plnav run '{}' --seeds 6 --jobs 2 --quiet --out single",
                                  experiment.string()),
                      "single", log),
            0)
      << log;
  const fs::path all = work / "runs" / "all", single = root / "single";
  EXPECT_EQ(test::read_file(all / "results.md"), test::read_file(single / "results.md"));
  EXPECT_EQ(test::read_file(all / "results.csv"), test::read_file(single / "results.csv"));
  const std::string merged_json = test::read_file(all / "results.json");
  EXPECT_EQ(merged_json, without_run_keys(test::read_file(single / "results.json")));
  // Every per-seed entry carries its seed, in seed order.
  const nlohmann::json j = nlohmann::json::parse(merged_json);
  ASSERT_EQ(j.at("seeds"), 6);
  std::vector<uint64_t> seeds;
  for (const nlohmann::json& m : j.at("configurations").at(0).at("fgo").at("per_seed"))
    seeds.push_back(m.at("seed").get<uint64_t>());
  EXPECT_EQ(seeds, (std::vector<uint64_t>{1, 2, 3, 4, 5, 6}));

  // Files in another order (task_10 before task_2 in a glob) give the same bytes.
  ASSERT_EQ(sbatch_sh(work, bin,
                      "plnav merge runs/task_2/results.json runs/task_0/results.json "
                      "runs/task_1/results.json --out shuffled",
                      "shuffled", log),
            0)
      << log;
  EXPECT_EQ(test::read_file(work / "shuffled" / "results.json"), merged_json);

  // A glob that also catches the earlier merged folder: refused, naming both files and a seed.
  EXPECT_NE(sbatch_sh(work, bin, "plnav merge runs/*/results.json --out runs/again", "glob", log),
            0);
  EXPECT_NE(log.find("seed 1 is in both runs/all/results.json and runs/task_0/results.json"),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(work / "runs" / "again"));
  // The same file twice.
  EXPECT_NE(sbatch_sh(work, bin,
                      "plnav merge runs/task_0/results.json runs/task_1/results.json "
                      "runs/task_0/results.json --out runs/twice",
                      "twice", log),
            0);
  EXPECT_NE(log.find("seed 1 is in both runs/task_0/results.json and runs/task_0/results.json"),
            std::string::npos)
      << log;
}

TEST(Sbatch, StubRefusesAScriptWithoutShebang) {
  // The stub's own check, so that the test above can fail on a snippet sbatch would refuse.
  const fs::path root = test::temp_dir("exp_sbatch_noshebang");
  test::write_file(root / "sbatch", kStubSbatch);
  fs::permissions(root / "sbatch", fs::perms::owner_all, fs::perm_options::add);
  test::write_file(root / "job.sh", "#SBATCH --array=0-1\necho ran > ran_$SLURM_ARRAY_TASK_ID\n");
  std::string log;
  EXPECT_NE(sbatch_sh(root, root, "sbatch job.sh", "a", log), 0);
  EXPECT_NE(log.find("first line must start with #!"), std::string::npos) << log;
  test::write_file(root / "job.sh",
                   "#!/bin/sh\n#SBATCH --array=0-1\necho \"$SLURM_CPUS_PER_TASK\" > "
                   "ran_$SLURM_ARRAY_TASK_ID\n");
  EXPECT_EQ(sbatch_sh(root, root, "sbatch job.sh", "b", log), 0) << log;
  EXPECT_EQ(test::read_file(root / "ran_0"), "\n");  // no --cpus-per-task: unset
  EXPECT_EQ(test::read_file(root / "ran_1"), "\n");
  EXPECT_EQ(sbatch_sh(root, root, "sbatch --cpus-per-task=3 job.sh", "c", log), 0) << log;
  EXPECT_EQ(test::read_file(root / "ran_1"), "3\n");
}

TEST(Sbatch, EmptyOrNonNumericCountsAreErrors) {
  // `--jobs "$SLURM_CPUS_PER_TASK"` without --cpus-per-task passes an empty value: that was
  // silently 0 (= every core of the node). Each is refused at parse time, naming the option,
  // before anything runs or is written.
  if (!fs::exists(sbatch_plnav_exe())) {
    if (test::in_ci()) FAIL() << "CLI not built in CI: " << sbatch_plnav_exe();
    GTEST_SKIP() << "CLI not built: " << sbatch_plnav_exe();
  }
  const fs::path root = test::temp_dir("exp_sbatch_counts");
  struct Case {
    const char* option;
    const char* value;
    const char* says;
  };
  const Case cases[] = {{"--jobs", "", "empty value"},
                        {"--jobs", "abc", "not a whole number"},
                        {"--jobs", "2x", "not a whole number"},
                        {"--jobs", "1.5", "not a whole number"},
                        {"--jobs", "-1", "not a whole number in [0, 2147483647]"},
                        {"--jobs", "99999999999", "not a whole number in [0, 2147483647]"},
                        {"--jobs", "010", "no leading zeros"},
                        {"--seeds", "", "empty value"},
                        {"--seeds", "ten", "not a whole number"},
                        {"--seed-offset", "", "empty value"},
                        {"--seed-offset", "0x10", "not a whole number"}};
  for (const Case& c : cases) {
    std::string log;
    const int st = sbatch_sh(
        root, root,
        fmt::format("'{}' run --out never {} '{}'", sbatch_plnav_exe().string(), c.option, c.value),
        "count", log);
    EXPECT_NE(st, 0) << c.option << " '" << c.value << "'";
    EXPECT_NE(log.find(std::string(c.option) + ": "), std::string::npos) << log;
    EXPECT_NE(log.find(c.says), std::string::npos) << c.option << " '" << c.value << "': " << log;
  }
  EXPECT_FALSE(fs::exists(root / "never"));
}

}  // namespace
}  // namespace plnav
