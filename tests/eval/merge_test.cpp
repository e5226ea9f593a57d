// Per-seed seed numbers in results.json and the merge of separate jobs (issue 20 item 9):
// entries ordered by seed whatever the order of the files, a seed in two files refused with
// both file names and the seed, malformed seed numbers refused.

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plnav/core/error.hpp"
#include "plnav/eval/results.hpp"

namespace plnav {
namespace {

Metrics merge_metrics(double mae3) {
  Metrics m;
  m.epochs = 80;
  m.mae_2d_m = mae3 / 2, m.max_2d_m = mae3, m.rmse_2d_m = mae3 / 1.5, m.p95_2d_m = mae3 * 0.9;
  m.mae_3d_m = mae3, m.max_3d_m = 2 * mae3, m.rmse_3d_m = 1.2 * mae3, m.p95_3d_m = 1.8 * mae3;
  m.mean_enu_m = Eigen::Vector3d(0.1, 0.2, 0.3);
  m.mean_pdop = 2, m.mean_hdop = 1, m.mean_vdop = 1.5;
  return m;
}

// The metrics of seed s: values whose sum depends on the order of addition in the last digits
// (0.1 s + 1/3), so a merge in another order than seed order shows in the bytes.
double merge_value(uint64_t s) {
  return 0.1 * static_cast<double>(s) + 1.0 / 3.0 + 1e-9 * static_cast<double>(s * s);
}

/// A plnav run --seeds over `seeds` (in that order), with seed numbers.
ExperimentResults seeded_run(const std::vector<uint64_t>& seeds) {
  ExperimentResults r;
  r.experiment = "parking_lot";
  for (const uint64_t s : seeds) {
    AlgResult& ls = r.configuration("GPS", {"GPS"}).alg("ls");
    ls.per_seed.push_back(merge_metrics(merge_value(s)));
    ls.seeds.push_back(s);
    AlgResult& fgo = r.configuration("GPS").alg("fgo");
    fgo.per_seed.push_back(merge_metrics(merge_value(s) / 3));
    fgo.seeds.push_back(s);
  }
  return r;
}

/// Written and read back, as plnav merge sees a task's results.json.
ResultsFile as_file(const std::string& path, const ExperimentResults& r) {
  return {path, results_from_json(nlohmann::json::parse(results_json(r).dump(2)), path)};
}

std::string error_of(const std::vector<ResultsFile>& files) {
  try {
    merge_result_files(files);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Merge, PerSeedEntriesCarryTheirSeed) {
  const nlohmann::json j = results_json(seeded_run({4, 5}));
  const auto& ps = j["configurations"][0]["ls"]["per_seed"];
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].at("seed"), 4);
  EXPECT_EQ(ps[1].at("seed"), 5);
  // Without seed numbers (one recording, plnav evaluate): no "seed" key.
  ExperimentResults plain;
  plain.configuration("X").alg("est").per_seed.push_back(merge_metrics(1));
  EXPECT_FALSE(results_json(plain)["configurations"][0]["est"]["per_seed"][0].contains("seed"));
  // Read back: the same numbers.
  const ExperimentResults back = results_from_json(j, "r.json");
  EXPECT_EQ(back.configurations[0].algs[1].seeds, (std::vector<uint64_t>{4, 5}));
}

TEST(Merge, OrderedBySeedWhateverTheFileOrder) {
  // As task_10 before task_2 in a glob: the last task's seeds first.
  const std::string whole = results_json(seeded_run({1, 2, 3, 4, 5, 6, 7, 8, 9})).dump(2);
  const ExperimentResults merged =
      merge_result_files({as_file("runs/task_2/results.json", seeded_run({7, 8, 9})),
                          as_file("runs/task_0/results.json", seeded_run({1, 2, 3})),
                          as_file("runs/task_1/results.json", seeded_run({4, 5, 6}))});
  EXPECT_EQ(results_json(merged).dump(2), whole);
  EXPECT_EQ(results_markdown(merged), results_markdown(seeded_run({1, 2, 3, 4, 5, 6, 7, 8, 9})));
  // Not vacuous: the files' concatenation in the given order gives other bytes.
  ExperimentResults unsorted = seeded_run({7, 8, 9, 1, 2, 3, 4, 5, 6});
  EXPECT_NE(results_json(unsorted).dump(2), whole);
}

TEST(Merge, SeedInTwoFilesNamesBothAndTheSeed) {
  // The same file twice.
  EXPECT_EQ(error_of({as_file("runs/task_0/results.json", seeded_run({1, 2})),
                      as_file("runs/task_0/results.json", seeded_run({1, 2}))}),
            "runs/task_0/results.json: seed 1 is in both runs/task_0/results.json and "
            "runs/task_0/results.json (the same run given twice, or a glob that also caught an "
            "earlier merged folder)");
  // A glob that also caught the merged folder.
  const std::string e = error_of({as_file("runs/all/results.json", seeded_run({1, 2, 3, 4})),
                                  as_file("runs/task_0/results.json", seeded_run({1, 2})),
                                  as_file("runs/task_1/results.json", seeded_run({3, 4}))});
  EXPECT_NE(e.find("seed 1 is in both runs/all/results.json and runs/task_0/results.json"),
            std::string::npos)
      << e;
}

TEST(Merge, OtherRefusals) {
  ExperimentResults other = seeded_run({3});
  other.experiment = "garage";
  EXPECT_NE(error_of({as_file("a.json", seeded_run({1})), as_file("b.json", other)})
                .find("b.json: experiment 'garage' differs from 'parking_lot' of a.json"),
            std::string::npos);
  ExperimentResults plain;
  plain.experiment = "parking_lot";
  plain.configuration("GPS", {"GPS"}).alg("ls").per_seed.push_back(merge_metrics(1));
  EXPECT_NE(error_of({as_file("a.json", seeded_run({1})), as_file("b.json", plain)})
                .find("a.json carries seed numbers and b.json does not"),
            std::string::npos);
  // Files without seed numbers alone: concatenated in the order given.
  const ExperimentResults two = merge_result_files({as_file("a.json", plain), {"b.json", plain}});
  EXPECT_EQ(two.configurations.at(0).algs.at(0).per_seed.size(), 2u);
  EXPECT_TRUE(two.configurations.at(0).algs.at(0).seeds.empty());
}

TEST(Merge, MalformedSeedNumbersAreRefused) {
  const nlohmann::json good = results_json(seeded_run({1, 2}));
  const auto with = [&](const nlohmann::json& seed0) {
    nlohmann::json j = good;
    j["configurations"][0]["ls"]["per_seed"][0]["seed"] = seed0;
    try {
      results_from_json(j, "t.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(with(-1).find("t.json: results.json: GPS ls: a per_seed 'seed' is not a non-negative "
                          "integer (-1)"),
            std::string::npos);
  EXPECT_NE(with(1.5).find("not a non-negative integer (1.5)"), std::string::npos);
  EXPECT_NE(with("one").find("not a non-negative integer (\"one\")"), std::string::npos);
  EXPECT_NE(with(2).find("t.json: results.json: GPS ls: seed 2 twice"), std::string::npos)
      << with(2);
  nlohmann::json partial = good;
  partial["configurations"][0]["ls"]["per_seed"][0].erase("seed");
  EXPECT_THROW(
      {
        try {
          results_from_json(partial, "t.json");
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("1 of 2 per_seed entries carry a 'seed'"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace plnav
