// The work-counter expect keys (fallbacks_max, infeasible_max, danger_replans_min) through the real
// binary: `dmiasim run --check` reads them from the scenario (here set with --set), checks them
// against summary.json's counters, prints each failure and exits 1; a bad bound is exit 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

class ExpectCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("expect_check_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // fig4-online-e1 with A*: deterministic, three danger replans (the jumps at steps 7, 16, 23).
  sp::Result run(const std::vector<std::string>& sets) {
    std::vector<std::string> args = {"run", std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig4-online-e1.yaml",
                                     "--planner", "astar", "--frames", "none", "--check", "--quiet",
                                     "--force", "--out", (dir_ / "out").string()};
    for (const std::string& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    return sp::run(args, dir_);
  }
  nlohmann::json summary() {
    std::ifstream f(dir_ / "out" / "summary.json");
    return nlohmann::json::parse(f);
  }
  fs::path dir_;
};

TEST_F(ExpectCheck, SummaryCarriesTheCounters) {
  const sp::Result r = run({});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json s = summary();
  EXPECT_EQ(s["danger_signals"], 3);
  EXPECT_EQ(s["fallbacks"], 0);
  EXPECT_EQ(s["infeasible_events"], 0);
  EXPECT_EQ(s["evaluations"]["total"], 0);  // A* scores no antibodies
  EXPECT_TRUE(s["evaluations"].contains("median_per_event"));
  // events.jsonl carries evaluations per event, and the summary's counts agree with it.
  std::ifstream ev(dir_ / "out" / "events.jsonl");
  long lines = 0, fallbacks = 0;
  for (std::string line; std::getline(ev, line); ++lines) {
    const nlohmann::json e = nlohmann::json::parse(line);
    ASSERT_TRUE(e.contains("evaluations")) << line;
    fallbacks += e["global_fallback"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(lines, s["events"].get<long>());
  EXPECT_EQ(fallbacks, s["fallbacks"].get<long>());
}

TEST_F(ExpectCheck, BoundsThatHoldPass) {
  const sp::Result r = run({"expect.danger_replans_min=3", "expect.fallbacks_max=0", "expect.infeasible_max=0"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(" expectations passed"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("expect."), std::string::npos) << r.out;
}

TEST_F(ExpectCheck, ABoundThatFailsIsNamedWithWhatWasMeasured) {
  const sp::Result r = run({"expect.danger_replans_min=4"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("expect.danger_replans_min: expected >= 4, got 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("check: 1 of "), std::string::npos) << r.out;
}

TEST_F(ExpectCheck, ANegativeBoundIsBadInput) {
  for (const char* key : {"fallbacks_max", "infeasible_max", "danger_replans_min"}) {
    const sp::Result r = run({std::string("expect.") + key + "=-1"});
    EXPECT_EQ(r.code, 2) << key << ": " << r.out << r.err;
    EXPECT_NE(r.err.find(std::string("expect.") + key), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace dmiasim
