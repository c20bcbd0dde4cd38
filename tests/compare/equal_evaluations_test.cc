// `dmiasim compare --equal-evaluations` through the real binary and its compare.json: AIS-PP gets,
// at each event, exactly the affinity evaluations DMIA-PP used at the same event of the same seed
// (beyond DMIA-PP's count: its median), never less than the floor of one generation; per run, the
// pool of DMIA-PP's total; every table carries the counters, the outcomes and the paired tests.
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
  // The floor: planner.ais.clones (50 in the paper files) + 1.
  const long floor = 51;
  EXPECT_EQ(j["settings"]["evaluation_floor"].get<long>(), floor);
  EXPECT_EQ(j["settings"]["evaluation_axis"], "per-event");
  long floored = 0;
  for (const auto& [seed, d] : dmia) {
    const std::vector<long> used = d["event_evaluations"].get<std::vector<long>>();
    ASSERT_FALSE(used.empty());
    for (const json& b : d["event_evaluation_budget"]) EXPECT_TRUE(b.is_null()) << "dmia itself is not budgeted";
    const json& a = ais.at(seed);
    const json& budgets = a["event_evaluation_budget"];
    ASSERT_EQ(budgets.size(), a["events"].get<std::size_t>());
    for (std::size_t i = 0; i < budgets.size(); ++i) {
      const long want = i < used.size() ? used[i] : median_rounded(used);
      EXPECT_EQ(budgets[i].get<long>(), std::max(want, floor)) << "seed " << seed << " event " << i;
      EXPECT_EQ(a["event_budget_floored"][i].get<bool>(), want < floor) << "seed " << seed << " event " << i;
      floored += want < floor ? 1 : 0;
      EXPECT_LE(a["event_evaluations"][i].get<long>(), budgets[i].get<long>()) << "seed " << seed << " event " << i;
    }
  }
  EXPECT_EQ(j["rows"]["ais"]["floored_events"].get<long>(), floored);
  EXPECT_EQ(j["rows"]["dmia"]["floored_events"].get<long>(), 0);
}

// fig7 seed 12: DMIA-PP reaches the goal in 28 events, 7 of them scoring nothing (0 evaluations:
// Step 2, no danger), and its median is low. AIS-PP gets the floor there, never 0; with fewer
// clones the floor follows planner.ais.clones.
TEST_F(EqualEvaluations, AnEventThatScoredNothingGivesTheFloorNotZero) {
  const std::string fig7 = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig7-crawler.yaml";
  const sp::Result r = sp::run({"compare", fig7, "--quiet", "--out", (dir_ / "out").string(), "--planners", "dmia,ais",
                                "--seeds", "12", "--equal-evaluations", "--set", "planner.ais.clones=20"},
                               dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json();
  EXPECT_EQ(j["settings"]["evaluation_floor"].get<long>(), 21);
  const json& d = j["runs"][0];
  const json& a = j["runs"][1];
  ASSERT_EQ(d["planner"], "dmia");
  ASSERT_EQ(a["planner"], "ais");
  std::size_t zero_events = 0;
  for (std::size_t i = 0; i < d["event_evaluations"].size() && i < a["event_evaluation_budget"].size(); ++i) {
    if (d["event_evaluations"][i].get<long>() != 0) continue;
    ++zero_events;
    EXPECT_EQ(a["event_evaluation_budget"][i].get<long>(), 21) << "event " << i;
    EXPECT_TRUE(a["event_budget_floored"][i].get<bool>()) << "event " << i;
  }
  EXPECT_GT(zero_events, 0u) << "the scenario no longer has a dmia event that scored nothing";
  for (const json& b : a["event_evaluation_budget"]) EXPECT_GE(b.get<long>(), 21);
  EXPECT_NE(r.out.find("floor 21 evaluations"), std::string::npos) << r.out;
}

// At R = 1 with lattice-line stretches (`stretch: line`) the stochastic mutation has no via cell and
// cannot change an antibody, so on fig5 with `widen: feasibility` for both planners only widening
// leads to a feasible path. Under equal evaluations AIS-PP keeps its own g* and the same widening
// rule as DMIA-PP: both widen R past 1 (with g* lifted to 10^7, AIS-PP used to spend its whole
// budget at R = 1 and never widen).
TEST_F(EqualEvaluations, AisWidensByTheSameRuleAsDmiaUnderTheBudget) {
  const std::string fig5 = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig5-online-e2.yaml";
  const sp::Result r = sp::run({"compare", fig5, "--quiet", "--out", (dir_ / "out").string(), "--planners", "dmia,ais",
                                "--seeds", "1-2", "--equal-evaluations", "--set", "planner.dmia.danger_radius=1",
                                "--set", "planner.dmia.max_radius=16", "--set", "max_steps=40",
                                "--set", "planner.dmia.widen=feasibility", "--set", "planner.ais.widen=feasibility",
                                "--set", "planner.dmia.stretch=line", "--set", "planner.ais.stretch=line"},
                               dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json();
  EXPECT_NE(j["settings"]["equal_evaluations_rule"].get<std::string>().find("keeps its own stopping rule"),
            std::string::npos);
  for (const char* planner : {"dmia", "ais"}) {
    int widened = 0, events = 0;
    for (const json& run : j["runs"]) {
      if (run["planner"] != planner) continue;
      for (const json& radius : run["event_radius"]) {
        ++events;
        widened += radius.get<int>() > 1 ? 1 : 0;
        EXPECT_LE(radius.get<int>(), 16) << planner;
      }
    }
    EXPECT_GT(events, 0) << planner;
    EXPECT_GT(widened, 0) << planner << " never widened R past 1";
  }
}

// --equal-evaluations=per-run: the pool is DMIA-PP's total over the seed's run; event i may use
// what is left (never below the floor), and what it used is taken off.
TEST_F(EqualEvaluations, PerRunPoolArithmetic) {
  const sp::Result r = compare({"--planners", "dmia,ais", "--seeds", "1-2", "--equal-evaluations=per-run"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json();
  EXPECT_EQ(j["settings"]["evaluation_axis"], "per-run");
  const long floor = j["settings"]["evaluation_floor"].get<long>();
  EXPECT_EQ(floor, 51);
  std::map<std::uint64_t, json> dmia, ais;
  for (const json& run : j["runs"]) (run["planner"] == "dmia" ? dmia : ais)[run["seed"].get<std::uint64_t>()] = run;
  long overdraft_all = 0;
  for (const auto& [seed, d] : dmia) {
    long pool = 0;
    for (const json& e : d["event_evaluations"]) pool += e.get<long>();
    const json& a = ais.at(seed);
    EXPECT_EQ(a["evaluation_pool"].get<long>(), pool) << seed;
    EXPECT_TRUE(d["evaluation_pool"].is_null());
    long left = pool, overdraft = 0;
    for (std::size_t i = 0; i < a["event_evaluations"].size(); ++i) {
      const long used = a["event_evaluations"][i].get<long>();
      EXPECT_EQ(a["event_pool_before"][i].get<long>(), left) << "seed " << seed << " event " << i;
      EXPECT_EQ(a["event_evaluation_budget"][i].get<long>(), std::max(left, floor)) << "seed " << seed << " event " << i;
      EXPECT_EQ(a["event_budget_floored"][i].get<bool>(), left < floor) << "seed " << seed << " event " << i;
      EXPECT_LE(used, std::max(left, floor));
      overdraft += std::max(0L, used - left);
      left = std::max(0L, left - used);
    }
    EXPECT_EQ(a["pool_overdraft"].get<long>(), overdraft) << seed;
    // Within the pool plus what the floor added.
    EXPECT_LE(a["evaluations"].get<long>(), pool + overdraft) << seed;
    overdraft_all += overdraft;
  }
  EXPECT_EQ(j["rows"]["ais"]["pool_overdraft"].get<long>(), overdraft_all);
  EXPECT_NE(r.out.find("equal evaluations per-run"), std::string::npos) << r.out;
}

// Brute force over all 2^n sign assignments of the mid-ranks: an implementation apart from
// study/paired_stats.cc of the rule compare.json states.
double wilcoxon_brute(std::vector<double> d, double* w_plus) {
  d.erase(std::remove(d.begin(), d.end(), 0.0), d.end());
  const std::size_t n = d.size();
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n; ++i) {
    double below = 0, equal = 0;
    for (std::size_t k = 0; k < n; ++k) {
      below += std::fabs(d[k]) < std::fabs(d[i]) ? 1 : 0;
      equal += std::fabs(d[k]) == std::fabs(d[i]) ? 1 : 0;
    }
    rank[i] = below + (equal + 1) / 2;
  }
  double wp = 0;
  for (std::size_t i = 0; i < n; ++i) wp += d[i] > 0 ? rank[i] : 0;
  *w_plus = wp;
  double low = 0, high = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += (mask >> i) & 1u ? rank[i] : 0;
    low += s <= wp + 1e-9 ? 1 : 0;
    high += s >= wp - 1e-9 ? 1 : 0;
  }
  return std::min(1.0, 2 * std::min(low, high) / static_cast<double>(1u << n));
}

TEST_F(EqualEvaluations, PairedStatisticsFollowTheRunsAndOutcomesAreCounted) {
  const sp::Result r = compare({"--planners", "dmia,ais,astar", "--seeds", "1-4", "--equal-evaluations"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json();
  ASSERT_EQ(j["pairs"].size(), 3u);  // dmia-ais, dmia-astar, ais-astar
  EXPECT_FALSE(j["partial"].get<bool>());
  for (const json& p : j["pairs"]) {
    std::map<std::uint64_t, json> ra, rb;
    for (const json& run : j["runs"]) {
      if (run["planner"] == p["a"]) ra[run["seed"].get<std::uint64_t>()] = run;
      if (run["planner"] == p["b"]) rb[run["seed"].get<std::uint64_t>()] = run;
    }
    std::vector<double> d, both;
    long only_a = 0, only_b = 0, neither = 0;
    for (const auto& [seed, x] : ra) {
      const json& y = rb.at(seed);
      const bool xa = x["outcome"] == "reached", yb = y["outcome"] == "reached";
      if (xa && yb) {
        d.push_back(x["f"].get<double>() - y["f"].get<double>());
        both.push_back(d.back());
      } else if (xa) {
        ++only_a;
        d.push_back(-HUGE_VAL);
      } else if (yb) {
        ++only_b;
        d.push_back(HUGE_VAL);
      } else {
        ++neither;
        d.push_back(0.0);
      }
    }
    EXPECT_EQ(p["n_pairs"].get<long>(), 4);
    EXPECT_EQ(p["both_reached"].get<std::size_t>(), both.size());
    EXPECT_EQ(p["only_a_reached"].get<long>(), only_a);
    EXPECT_EQ(p["only_b_reached"].get<long>(), only_b);
    EXPECT_EQ(p["neither_reached"].get<long>(), neither);
    double w_plus = 0;
    const double p_want = wilcoxon_brute(d, &w_plus);
    EXPECT_DOUBLE_EQ(p["wilcoxon"]["w_plus"].get<double>(), w_plus) << p.dump();
    EXPECT_EQ(p["wilcoxon"]["method"], "exact");
    EXPECT_NEAR(p["wilcoxon"]["p_two_sided"].get<double>(), p_want, 1e-12) << p.dump();
    if (both.size() >= 2) {
      double mean = 0, ss = 0;
      for (double v : both) mean += v / static_cast<double>(both.size());
      for (double v : both) ss += (v - mean) * (v - mean);
      const double sd = std::sqrt(ss / static_cast<double>(both.size() - 1));
      EXPECT_NEAR(p["paired_t"]["mean_diff"].get<double>(), mean, 1e-9);
      if (sd > 0) {
        EXPECT_NEAR(p["paired_t"]["t"].get<double>(), mean / (sd / std::sqrt(double(both.size()))), 1e-9);
      }
    }
  }
  for (const char* planner : {"dmia", "ais", "astar"}) {
    const json& row = j["rows"][planner];
    long total = 0;
    for (const char* o : {"reached", "timeout", "infeasible", "no_path"}) EXPECT_TRUE(row["outcomes"].contains(o));
    for (const auto& [name, count] : row["outcomes"].items()) total += count.get<long>();
    EXPECT_EQ(total, row["runs"].get<long>()) << planner;
    EXPECT_EQ(row["outcomes"]["reached"].get<long>(), row["reached"].get<long>());
    EXPECT_EQ(row["f_n"].get<long>(), row["reached"].get<long>());
    EXPECT_EQ(row["success_ci95"]["method"], "wilson");
    EXPECT_LE(row["success_ci95"]["upper"].get<double>(), 1.0);
    EXPECT_EQ(row["phases"]["first"]["of"].get<long>(), 4);
  }
  for (const char* text : {"Paired statistics of executed F", "p (Wilcoxon)", "Outcomes", "95% Wilson", "held",
                           "F (reached)", "n/of"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
  std::ifstream pairs_csv(dir_ / "out" / "compare-pairs.csv");
  std::string head;
  ASSERT_TRUE(std::getline(pairs_csv, head));
  EXPECT_EQ(head.rfind("a,b,n_pairs,both_reached", 0), 0u) << head;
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
  for (const char* col : {"F 95% ±", "danger", "evals/event", "fallbacks", "infeasible", "floored", "Table 1 by phase"}) {
    EXPECT_NE(r.out.find(col), std::string::npos) << col << "\n" << r.out;
  }
  std::ifstream md(dir_ / "out" / "compare.md");
  const std::string mdt((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(mdt.find("| evals/event | floored | F/F* mean | F/F* median | fallbacks | infeasible |"), std::string::npos) << mdt;
  EXPECT_NE(mdt.find("## Paired statistics of executed F"), std::string::npos) << mdt;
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
