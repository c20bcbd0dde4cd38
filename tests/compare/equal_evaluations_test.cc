// `dmiasim compare --equal-evaluations` through the real binary and its compare.json: AIS-PP gets,
// at each event, exactly the affinity evaluations DMIA-PP used at the same event of the same seed
// (beyond DMIA-PP's count: its median), and every table carries the counters.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/subprocess.h"
#include "core/number_text.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
using nlohmann::json;

class EqualEvaluations : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("equal_evaluations_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  sp::Result compare(std::vector<std::string> extra, const std::string& out = "out") {
    std::vector<std::string> args = {"compare", std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig4-online-e1.yaml",
                                     "--quiet", "--out", (dir_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return sp::run(args, dir_);
  }
  json read_json(const std::string& out = "out") {
    std::ifstream f(dir_ / out / "compare.json");
    return json::parse(f);
  }
  fs::path dir_;
};

long median_rounded(std::vector<long> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double m = n % 2 == 1 ? static_cast<double>(v[n / 2]) : 0.5 * static_cast<double>(v[n / 2 - 1] + v[n / 2]);
  return std::lround(m);
}

TEST_F(EqualEvaluations, AisGetsDmiasEvaluationsEventByEvent) {
  const sp::Result r = compare({"--planners", "dmia,ais", "--seeds", "1-3", "--equal-evaluations"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json();
  EXPECT_TRUE(j["settings"]["equal_evaluations"].get<bool>());
  EXPECT_FALSE(j["settings"]["equal_time"].get<bool>());
  std::map<std::uint64_t, json> dmia, ais;
  for (const json& run : j["runs"]) (run["planner"] == "dmia" ? dmia : ais)[run["seed"].get<std::uint64_t>()] = run;
  ASSERT_EQ(dmia.size(), 3u);
  ASSERT_EQ(ais.size(), 3u);
  for (const auto& [seed, d] : dmia) {
    const std::vector<long> used = d["event_evaluations"].get<std::vector<long>>();
    ASSERT_FALSE(used.empty());
    for (const json& b : d["event_evaluation_budget"]) EXPECT_TRUE(b.is_null()) << "dmia itself is not budgeted";
    const json& a = ais.at(seed);
    const json& budgets = a["event_evaluation_budget"];
    ASSERT_EQ(budgets.size(), a["events"].get<std::size_t>());
    for (std::size_t i = 0; i < budgets.size(); ++i) {
      const long want = i < used.size() ? used[i] : median_rounded(used);
      EXPECT_EQ(budgets[i].get<long>(), want) << "seed " << seed << " event " << i;
      EXPECT_LE(a["event_evaluations"][i].get<long>(), budgets[i].get<long>()) << "seed " << seed << " event " << i;
    }
  }
}

TEST_F(EqualEvaluations, RowsCountFallbacksInfeasibleEventsAndEvaluationsFromTheRuns) {
  const sp::Result r = compare({"--planners", "dmia,ais,astar", "--seeds", "1-2", "--equal-evaluations"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json();
  for (const char* p : {"dmia", "ais", "astar"}) {
    long fallbacks = 0, infeasible = 0, evaluations = 0;
    for (const json& run : j["runs"]) {
      if (run["planner"] != p) continue;
      long run_fallbacks = 0, run_infeasible = 0;
      for (const json& f : run["event_global_fallback"]) run_fallbacks += f.get<bool>() ? 1 : 0;
      for (const json& s : run["event_status"]) run_infeasible += s == "infeasible" ? 1 : 0;
      for (const json& e : run["event_evaluations"]) evaluations += e.get<long>();
      EXPECT_EQ(run["fallbacks"].get<long>(), run_fallbacks) << p;
      EXPECT_EQ(run["infeasible_events"].get<long>(), run_infeasible) << p;
      fallbacks += run_fallbacks;
      infeasible += run_infeasible;
    }
    const json& row = j["rows"][p];
    EXPECT_EQ(row["global_fallbacks"].get<long>(), fallbacks) << p;
    EXPECT_EQ(row["infeasible_events"].get<long>(), infeasible) << p;
    EXPECT_EQ(row["evaluations"].get<long>(), evaluations) << p;
    // The interval needs two runs that reached the goal.
    EXPECT_EQ(row["f_ci95_half_width"].is_number(), row["reached"].get<int>() >= 2) << p;
    for (const char* phase : {"first", "replans", "executed"}) EXPECT_TRUE(row["phases"].contains(phase)) << p;
  }
  EXPECT_EQ(j["rows"]["astar"]["evaluations"], 0);  // a search planner scores no antibodies
  // The printed table and the Markdown carry the columns; Table 1 comes by phase too.
  for (const char* col : {"F 95% ±", "danger", "evals/event", "fallbacks", "infeasible", "Table 1 by phase"}) {
    EXPECT_NE(r.out.find(col), std::string::npos) << col << "\n" << r.out;
  }
  std::ifstream md(dir_ / "out" / "compare.md");
  const std::string mdt((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(mdt.find("| evals/event | F/F* mean | F/F* median | fallbacks | infeasible |"), std::string::npos) << mdt;
}

TEST_F(EqualEvaluations, CsvNumbersAreShortestRoundTrip) {
  const sp::Result r = compare({"--planners", "dmia,astar", "--seeds", "1-2"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"compare.csv", "compare-phases.csv"}) {
    std::ifstream f(dir_ / "out" / name);
    std::string line;
    ASSERT_TRUE(std::getline(f, line)) << name;
    if (std::string(name) == "compare.csv") {
      for (const char* col : {"f_ci95_half_width", "danger_replans", "evaluations", "evaluations_median",
                              "global_fallbacks", "infeasible_events", "hybrid"}) {
        EXPECT_NE(line.find(col), std::string::npos) << col;
      }
    }
    int numbers = 0;
    while (std::getline(f, line)) {
      std::stringstream s(line);
      for (std::string field; std::getline(s, field, ',');) {
        char* end = nullptr;
        const double v = std::strtod(field.c_str(), &end);
        if (field.empty() || *end != '\0') continue;
        ++numbers;
        EXPECT_EQ(field, shortest_number(v)) << name << ": " << line;
      }
    }
    EXPECT_GT(numbers, 10) << name;
  }
}

TEST_F(EqualEvaluations, RefusesToCombineWithEqualTimeOrToRunWithoutBothPlanners) {
  sp::Result r = compare({"--planners", "dmia,ais", "--seeds", "1", "--equal-evaluations", "--equal-time"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--equal-evaluations"), std::string::npos) << r.err;
  r = compare({"--planners", "dmia,astar", "--seeds", "1", "--equal-evaluations"}, "out2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs both dmia and ais"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing is written for bad input";
  EXPECT_FALSE(fs::exists(dir_ / "out2"));
}

}  // namespace
}  // namespace dmiasim
