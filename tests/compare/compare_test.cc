// The comparison engine (study/compare.h): row keys, exactness of astar (against an independent
// Dijkstra), identical obstacle motion across planners, determinism, the equal-time budgets, seed
// and planner list parsing, outputs.
#include "study/compare_report.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "planner/factory.h"
#include "model/model.h"
#include "reference_optimum.h"
#include "sim/outputs.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

// A small crawler world: a 4-square crawler wanders across the row the robot crosses, slowly
// enough (0.3 cells per step) that it lands on the path and forces replans.
constexpr const char* kScenario = R"(name: compare-small
seed: 1
dt_s: 0.1
max_steps: 120
cost: {connectivity: 8, metric: unit}
map:
  rows:
    - ".............."
    - ".............."
    - "...##....##..."
    - "...##....##..."
    - ".............."
    - "......##......"
    - "......##......"
    - ".............."
    - ".............."
    - "...##....##..."
    - "...##....##..."
    - ".............."
    - ".............."
    - ".............."
obstacles:
  - id: crawler
    type: crawler
    crawler: {cells: [[6, 9], [6, 10], [7, 10], [8, 10]], move_probability: 0.8}
robot: {start: [0, 8], goal: [13, 8], speed_mps: 3.0}
planner: {algorithm: dmia}
)";

class CompareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("compare_test-" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
    file_ = dir_ + "/small.yaml";
    std::ofstream(file_) << kScenario;
    result_ = new CompareResult(run_compare(options()));
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static CompareOptions options(bool equal_time = false) {
    CompareOptions o;
    o.scenario = file_;
    o.planners = {"dmia", "ais", "astar", "dstar-lite"};
    o.seeds = {1, 2, 3};
    o.equal_time = equal_time;
    return o;
  }
  static std::string dir_, file_;
  static CompareResult* result_;
};
std::string CompareTest::dir_, CompareTest::file_;
CompareResult* CompareTest::result_ = nullptr;

/// The json without the wall-time fields (every key ending in _ms), which vary between runs.
nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.size() >= 3 && k.compare(k.size() - 3, 3, "_ms") == 0) continue;
      out[k] = without_wall_times(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    for (auto& v : j) v = without_wall_times(v);
  }
  return j;
}

TEST_F(CompareTest, JsonHasARowPerPlannerWithTheTableKeys) {
  const nlohmann::json j = compare_json(*result_);
  ASSERT_TRUE(j.contains("settings"));
  EXPECT_EQ(j["settings"]["seeds"].size(), 3u);
  ASSERT_TRUE(j["rows"].is_object());
  EXPECT_EQ(j["rows"].size(), 4u);
  for (const char* p : {"dmia", "ais", "astar", "dstar-lite"}) {
    ASSERT_TRUE(j["rows"].contains(p)) << p;
    const nlohmann::json& row = j["rows"][p];
    for (const char* k : {"distance", "turns", "clearance", "f", "success", "collisions", "replans", "median_ms",
                          "p95_ms", "ratio_mean", "ratio_median", "runs", "reached", "events", "ratio_events",
                          "global_fallbacks"}) {
      EXPECT_TRUE(row.contains(k)) << p << "." << k;
    }
    EXPECT_EQ(row["runs"], 3);
  }
  EXPECT_EQ(j["runs"].size(), 12u);
}

TEST(CompareAggregate, MedianEventRatioAndFallbackCount) {
  // Two dmia runs: event ratios 1.0, 1.2, 3.0 and 1.1 (mean 1.575, median of four 1.15); one
  // event came from the exact fallback; an event without a path where one existed is counted.
  auto event = [](double f, std::optional<double> f_star, bool fallback) {
    CompareEvent e;
    e.has_path = f > 0.0;
    e.f = f;
    e.f_star = f_star;
    e.global_fallback = fallback;
    return e;
  };
  CompareRun a, b, other;
  a.planner = b.planner = "dmia";
  other.planner = "ais";
  a.outcome = "reached";
  b.outcome = "timeout";
  a.events = {event(10.0, 10.0, false), event(12.0, 10.0, true), event(30.0, 10.0, false)};
  b.events = {event(11.0, 10.0, false), event(0.0, 10.0, false)};
  other.events = {event(50.0, 10.0, true)};
  const CompareRow row = aggregate("dmia", {a, other, b});
  EXPECT_EQ(row.runs, 2);
  EXPECT_EQ(row.reached, 1);
  EXPECT_EQ(row.events, 5);
  EXPECT_EQ(row.ratio_events, 4);
  ASSERT_TRUE(row.ratio_median && row.ratio_mean);
  EXPECT_NEAR(*row.ratio_median, 1.15, 1e-12);
  EXPECT_NEAR(*row.ratio_mean, 1.575, 1e-12);
  EXPECT_EQ(row.global_fallbacks, 1);
  EXPECT_EQ(row.events_without_path, 1);
}

// Records each event's lattice (the planner's view: no sensor range here), start and result.
class EventRecorder final : public SimObserver {
 public:
  void on_event(const Simulation& sim, const PlanEvent& ev) override {
    lattices.push_back(sim.state().lattice);
    starts.push_back(ev.start);
    results.push_back(ev.result);
  }
  void on_step(const Simulation&) override {}
  std::vector<Lattice> lattices;
  std::vector<Cell> starts;
  std::vector<PlanResult> results;
};

// F* from an independent search (tests/compare/reference_optimum.h, not plan_exact): astar's own
// F at every event of every seed, and the F* and F the comparison recorded for it, equal it.
TEST_F(CompareTest, AstarIsExactlyOptimalAtEveryEvent) {
  const CompareRow& row = result_->rows[2];
  ASSERT_EQ(row.planner, "astar");
  ASSERT_TRUE(row.ratio_mean && row.ratio_median);
  EXPECT_EQ(*row.ratio_mean, 1.0);
  EXPECT_EQ(*row.ratio_median, 1.0);
  EXPECT_EQ(row.ratio_events, row.events);
  int checked = 0;
  for (const CompareRun& r : result_->runs) {
    if (r.planner != "astar") continue;
    // The same closed loop again (obstacle motion depends on the seed only), watched event by event.
    const Model model = compile(load_scenario_file(file_, {{"seed", std::to_string(r.seed)}, {"planner.algorithm", "astar"}}));
    Simulation sim(model, make_scenario_planner(model));
    EventRecorder rec;
    sim.add_observer(&rec);
    sim.run();
    ASSERT_EQ(rec.results.size(), r.events.size()) << "seed " << r.seed;
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      const std::optional<double> f_star =
          testing_reference::optimum(rec.lattices[i], model.spec.cost, rec.starts[i], model.spec.robot.goal);
      ASSERT_TRUE(f_star) << "seed " << r.seed << " event " << i;
      ASSERT_TRUE(has_path(rec.results[i].status));
      EXPECT_NEAR(rec.results[i].cost.total, *f_star, 1e-9) << "seed " << r.seed << " event " << i;
      ASSERT_TRUE(r.events[i].f_star);
      EXPECT_NEAR(*r.events[i].f_star, *f_star, 1e-9) << "seed " << r.seed << " event " << i;
      EXPECT_NEAR(r.events[i].f, *f_star, 1e-9) << "seed " << r.seed << " event " << i;
      ASSERT_TRUE(r.events[i].ratio());
      EXPECT_EQ(*r.events[i].ratio(), 1.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, row.events);
  EXPECT_GT(checked, 3);  // three initial plans and the replans the crawler forces
}

TEST_F(CompareTest, NoPlannerBeatsTheExactOptimum) {
  for (const CompareRun& r : result_->runs) {
    for (const CompareEvent& e : r.events) {
      if (const auto q = e.ratio()) {
        EXPECT_GE(*q, 1.0 - 1e-12) << r.planner << " seed " << r.seed;
      }
    }
  }
}

// Every row's figures recomputed from its runs, and the runs' figures held against what this
// world allows: the goal is 13 cells east of the start, so a reached run drove at least 13.
TEST_F(CompareTest, RatesAndMeansAreInRange) {
  ASSERT_EQ(result_->rows.size(), 4u);
  for (const CompareRow& row : result_->rows) {
    int runs = 0, reached = 0, events = 0;
    double collisions = 0, replans = 0, distance = 0, turns = 0, clearance = 0, f = 0;
    for (const CompareRun& r : result_->runs) {
      if (r.planner != row.planner) continue;
      ++runs;
      collisions += static_cast<double>(r.collisions);
      replans += static_cast<double>(r.replans);
      events += static_cast<int>(r.events.size());
      EXPECT_EQ(r.replans, static_cast<long>(r.events.size()) - 1) << row.planner;
      EXPECT_LE(r.danger_signals, r.replans) << row.planner;
      if (r.outcome != "reached") continue;
      ++reached;
      EXPECT_GE(r.executed.distance, 13.0 - 1e-9) << row.planner << " seed " << r.seed;
      EXPECT_GE(r.executed.total, r.executed.distance) << row.planner << " seed " << r.seed;
      distance += r.executed.distance;
      turns += r.executed.turns;
      clearance += r.executed.clearance;
      f += r.executed.total;
    }
    ASSERT_EQ(runs, 3) << row.planner;
    EXPECT_EQ(row.runs, runs);
    EXPECT_EQ(row.reached, reached) << row.planner;
    EXPECT_DOUBLE_EQ(row.success, reached / 3.0) << row.planner;
    EXPECT_DOUBLE_EQ(row.collisions, collisions / 3.0) << row.planner;
    EXPECT_DOUBLE_EQ(row.replans, replans / 3.0) << row.planner;
    EXPECT_EQ(row.events, events) << row.planner;
    if (reached > 0) {
      ASSERT_TRUE(row.distance && row.turns && row.clearance && row.f) << row.planner;
      EXPECT_NEAR(*row.distance, distance / reached, 1e-9) << row.planner;
      EXPECT_NEAR(*row.turns, turns / reached, 1e-9) << row.planner;
      EXPECT_NEAR(*row.clearance, clearance / reached, 1e-9) << row.planner;
      EXPECT_NEAR(*row.f, f / reached, 1e-9) << row.planner;
    }
    EXPECT_LE(row.median_ms, row.p95_ms);
    EXPECT_LE(row.ratio_events, row.events);
  }
  long replans = 0;
  for (const CompareRun& r : result_->runs) replans += r.replans;
  EXPECT_GT(replans, 0);  // the crawler does land on paths: F/F* is measured beyond the first plan
  // The exact planners reach the goal in this open world on every seed.
  EXPECT_EQ(result_->rows[2].success, 1.0);
  EXPECT_EQ(result_->rows[3].success, 1.0);
}

TEST_F(CompareTest, ObstaclesMoveTheSameWayForEveryPlanner) {
  long moved_total = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const CompareRun* ref = nullptr;
    for (const CompareRun& r : result_->runs) {
      if (r.seed != seed) continue;
      if (ref == nullptr) {
        ref = &r;
        continue;
      }
      const std::size_t n = std::min(ref->obstacle_trace.size(), r.obstacle_trace.size());
      ASSERT_GT(n, 5u);
      long moved_ref = 0, moved = 0;
      for (std::size_t k = 0; k < n; ++k) {
        ASSERT_EQ(ref->obstacle_trace[k], r.obstacle_trace[k]) << r.planner << " seed " << seed << " step " << k;
        if (k > 0) {
          moved_ref += ref->obstacle_trace[k] != ref->obstacle_trace[k - 1];
          moved += r.obstacle_trace[k] != r.obstacle_trace[k - 1];
        }
      }
      EXPECT_EQ(moved_ref, moved);
      moved_total += moved;
    }
  }
  EXPECT_GT(moved_total, 0);  // the crawler did crawl
}

TEST_F(CompareTest, TwoRunsGiveTheSameJsonApartFromWallTimes) {
  const CompareResult again = run_compare(options());
  EXPECT_EQ(without_wall_times(compare_json(*result_)).dump(), without_wall_times(compare_json(again)).dump());
}

TEST_F(CompareTest, EqualTimeGivesAisDmiasWallTimePerEvent) {
  CompareOptions o = options(true);
  o.planners = {"ais", "dmia"};  // dmia still runs first
  o.seeds = {2};
  const CompareResult r = run_compare(o);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].planner, "dmia");
  EXPECT_EQ(r.rows[0].planner, "ais");  // rows keep the requested order
  const CompareRun& dmia = r.runs[0];
  const CompareRun& ais = r.runs[1];
  std::vector<double> walls;
  for (const CompareEvent& e : dmia.events) walls.push_back(e.wall_ms);
  const double median = wall_stats(walls).median_ms;
  for (std::size_t i = 0; i < ais.events.size(); ++i) {
    // Never below the floor of kTimeFloorMs, and counted when raised.
    const double want = i < walls.size() ? walls[i] : median;
    EXPECT_EQ(ais.events[i].budget_ms, std::max(want, kTimeFloorMs)) << i;
    EXPECT_EQ(ais.events[i].budget_floored, want < kTimeFloorMs) << i;
  }
  for (const CompareEvent& e : dmia.events) EXPECT_TRUE(std::isinf(e.budget_ms));
}

// A signal before the first run: nothing runs, the result says it is partial and how many runs
// were planned, and the tables still render (with a PARTIAL line).
TEST_F(CompareTest, AnInterruptBeforeTheFirstRunGivesAnEmptyPartialResult) {
  CompareOptions o = options();
  o.seeds = {1, 2};
  request_interrupt(SIGINT);
  const CompareResult r = run_compare(o);
  clear_interrupt();
  EXPECT_TRUE(r.partial);
  EXPECT_TRUE(r.runs.empty());
  EXPECT_EQ(r.planned_runs, 8u);  // 4 planners x 2 seeds
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[0].runs, 0);
  EXPECT_EQ(r.pairs.size(), 6u);
  EXPECT_EQ(r.pairs[0].stats.n_pairs, 0u);
  EXPECT_NE(compare_table(r).find("PARTIAL: interrupted, 0 of 8 runs finished"), std::string::npos);
  EXPECT_TRUE(compare_json(r)["partial"].get<bool>());
}

TEST_F(CompareTest, EqualTimeNeedsBothClonalPlanners) {
  CompareOptions o = options(true);
  o.planners = {"ais", "astar"};
  EXPECT_THROW(run_compare(o), InputError);
}

TEST_F(CompareTest, WritesThreeFilesAndRefusesAnExistingFolder) {
  const std::string out = dir_ + "/out";
  write_compare(*result_, out, false);
  for (const char* f : {"compare.json", "compare.csv", "compare.md"}) EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_THROW(write_compare(*result_, out, false), OutputError);
  EXPECT_NO_THROW(write_compare(*result_, out, true));
  std::ifstream csv(out + "/compare.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 5);  // header + 4 planners
  const std::string table = compare_table(*result_);
  EXPECT_NE(table.find("F/F* median"), std::string::npos);
}

// A planner that records the budget it was given.
class RecordingPlanner final : public Planner {
 public:
  explicit RecordingPlanner(std::vector<double>& seen) : seen_(seen) {}
  std::string_view name() const override { return "recording"; }
  PlanResult solve(const PlanRequest& request) override {
    seen_.push_back(request.termination.budget_ms);
    return {};
  }

 private:
  std::vector<double>& seen_;
};

TEST(BudgetedPlanner, SetsTheBudgetPerCallThenTheFallback) {
  std::vector<double> seen;
  BudgetedPlanner p(std::make_unique<RecordingPlanner>(seen), {3.0, 5.0}, 4.0);
  EXPECT_EQ(p.name(), "recording");
  PlanRequest req;
  req.termination.budget_ms = 99.0;
  for (int i = 0; i < 4; ++i) p.solve(req);
  EXPECT_EQ(seen, (std::vector<double>{3.0, 5.0, 4.0, 4.0}));
  EXPECT_EQ(req.termination.budget_ms, 99.0);  // the caller's request is untouched
  p.reset();
  p.solve(req);
  EXPECT_EQ(seen.back(), 3.0);
}

TEST(ParseSeeds, RangesListsAndSingles) {
  EXPECT_EQ(parse_seeds("1-5"), (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(parse_seeds("1,3,5"), (std::vector<std::uint64_t>{1, 3, 5}));
  EXPECT_EQ(parse_seeds("7"), (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(parse_seeds("1-2,9"), (std::vector<std::uint64_t>{1, 2, 9}));
  for (const char* bad : {"", "a", "3-1", "1,,2", "1,1", "-4", "1-", "1.5", "0-200000"}) {
    EXPECT_THROW(parse_seeds(bad), InputError) << bad;
  }
  try {
    parse_seeds("3-1");
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "--seeds");
  }
}

TEST(ParsePlannerList, KnownNamesOnce) {
  EXPECT_EQ(parse_planner_list("dmia,astar"), (std::vector<std::string>{"dmia", "astar"}));
  EXPECT_THROW(parse_planner_list("dmia,rrt"), InputError);
  EXPECT_THROW(parse_planner_list("dmia,dmia"), InputError);
  EXPECT_THROW(parse_planner_list(""), InputError);
}

}  // namespace
}  // namespace dmiasim
