// compare.json's per-planner rows and compare.csv recomputed from the runs the same compare.json
// lists (each run's per-event arrays), through the real binary, by the README's definitions: F,
// distance, turns and clearance over the reached runs with the Student t half-width of F; the
// per-run counters over all runs; wall time, evaluations and F/F* over all planning events;
// success with its Wilson interval; the outcome counts. And the exact budget rule: with AIS-PP's
// own stopping rules lifted, it spends exactly the evaluations it is given.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../app/records.h"
#include "../app/subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
namespace rec = testing_records;
using nlohmann::json;

class CompareDerived : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("compare_derived_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  json compare(const std::string& scenario, std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = {"compare", std::string(DMIASIM_SOURCE_DIR) + "/" + scenario, "--quiet", "--out",
                                     (dir_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const sp::Result r = sp::run(args, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    return rec::read_json(dir_ / out / "compare.json");
  }
  fs::path dir_;
};

double num(const json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

void expect_close(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, std::abs(want))) << what;
}

TEST_F(CompareDerived, EveryRowIsItsRunsRecomputed) {
  const json j = compare("scenarios/paper/fig4-online-e1.yaml", {"--planners", "dmia,ais,astar", "--seeds", "1-5"}, "out");
  std::map<std::string, std::vector<json>> runs;
  for (const json& r : j["runs"]) runs[r["planner"].get<std::string>()].push_back(r);
  ASSERT_EQ(runs.size(), 3u);
  const auto csv = rec::read_csv(dir_ / "out" / "compare.csv");
  ASSERT_EQ(csv.size(), 3u);
  for (const auto& entry : runs) {
    // Named copies, not structured bindings: clang 14 cannot capture a binding in a lambda.
    const std::string planner = entry.first;
    const auto& list = entry.second;
    const json& row = j["rows"][planner];
    const std::string p = planner + ": ";
    // Per run: the run's own counters are its event arrays' counts and sums.
    std::vector<double> f, dist, turns, clear, replans, danger, waits, walls, evals, ratios;
    long reached = 0, events = 0, fallbacks = 0, infeasible = 0, evaluations = 0;
    std::map<std::string, long> outcomes;
    for (const json& r : list) {
      const std::size_t n_ev = r["event_evaluations"].size();
      EXPECT_EQ(r["events"].get<std::size_t>(), n_ev) << p;
      long run_evals = 0, run_fb = 0, run_inf = 0, run_replans = 0, run_danger = 0;
      for (std::size_t i = 0; i < n_ev; ++i) {
        run_evals += r["event_evaluations"][i].get<long>();
        run_fb += r["event_global_fallback"][i].get<bool>() ? 1 : 0;
        run_inf += r["event_status"][i] == "infeasible" ? 1 : 0;
        run_replans += r["event_trigger"][i] != "initial" ? 1 : 0;
        run_danger += r["event_trigger"][i] == "danger" ? 1 : 0;
        walls.push_back(r["event_wall_ms"][i].get<double>());
        evals.push_back(r["event_evaluations"][i].get<double>());
        if (!r["event_ratios"][i].is_null()) ratios.push_back(r["event_ratios"][i].get<double>());
      }
      EXPECT_EQ(r["evaluations"].get<long>(), run_evals) << p;
      EXPECT_EQ(r["fallbacks"].get<long>(), run_fb) << p;
      EXPECT_EQ(r["infeasible_events"].get<long>(), run_inf) << p;
      EXPECT_EQ(r["replans"].get<long>(), run_replans) << p;
      EXPECT_EQ(r["danger_signals"].get<long>(), run_danger) << p;
      events += static_cast<long>(n_ev);
      fallbacks += run_fb;
      infeasible += run_inf;
      evaluations += run_evals;
      ++outcomes[r["outcome"].get<std::string>()];
      if (r["outcome"] == "reached") {
        ++reached;
        f.push_back(r["f"].get<double>());
        dist.push_back(r["distance"].get<double>());
        turns.push_back(r["turns"].get<double>());
        clear.push_back(r["clearance"].get<double>());
      }
      replans.push_back(r["replans"].get<double>());
      danger.push_back(r["danger_signals"].get<double>());
      waits.push_back(r["wait_steps"].get<double>());
    }
    const long n = static_cast<long>(list.size());
    EXPECT_EQ(row["runs"].get<long>(), n) << p;
    EXPECT_EQ(row["reached"].get<long>(), reached) << p;
    expect_close(row["success"].get<double>(), static_cast<double>(reached) / static_cast<double>(n), p + "success");
    const auto [lo, hi] = rec::wilson(reached, n);
    expect_close(row["success_ci95"]["lower"].get<double>(), std::max(0.0, lo), p + "wilson lower");
    expect_close(row["success_ci95"]["upper"].get<double>(), std::min(1.0, hi), p + "wilson upper");
    EXPECT_EQ(row["f_n"].get<long>(), reached) << p;
    expect_close(row["f"].get<double>(), rec::mean(f), p + "f");
    expect_close(row["f_ci95_half_width"].get<double>(), rec::ci95_half_width(f), p + "f half-width");
    expect_close(row["distance"].get<double>(), rec::mean(dist), p + "distance");
    expect_close(row["turns"].get<double>(), rec::mean(turns), p + "turns");
    expect_close(row["clearance"].get<double>(), rec::mean(clear), p + "clearance");
    expect_close(row["replans"].get<double>(), rec::mean(replans), p + "replans");
    expect_close(row["danger_replans"].get<double>(), rec::mean(danger), p + "danger replans");
    expect_close(row["wait_steps"].get<double>(), rec::mean(waits), p + "wait steps");
    EXPECT_EQ(row["events"].get<long>(), events) << p;
    EXPECT_EQ(row["global_fallbacks"].get<long>(), fallbacks) << p;
    EXPECT_EQ(row["infeasible_events"].get<long>(), infeasible) << p;
    EXPECT_EQ(row["evaluations"].get<long>(), evaluations) << p;
    expect_close(row["evaluations_median"].get<double>(), rec::median(evals), p + "evaluations median");
    expect_close(row["median_ms"].get<double>(), rec::median(walls), p + "median ms");
    expect_close(row["p95_ms"].get<double>(), rec::p95(walls), p + "p95 ms");
    EXPECT_EQ(row["ratio_events"].get<std::size_t>(), ratios.size()) << p;
    if (!ratios.empty()) {
      expect_close(num(row["ratio_mean"]), rec::mean(ratios), p + "ratio mean");
      expect_close(num(row["ratio_median"]), rec::median(ratios), p + "ratio median");
    }
    for (const auto& [name, count] : outcomes) EXPECT_EQ(row["outcomes"][name].get<long>(), count) << p << name;

    // By phase (README: "first plans with a path / runs, replans with a path / replans, reached
    // runs / runs"), from each run's per-event F and F/F*.
    std::vector<double> first_f, replan_f, first_q, replan_q;
    long replan_events = 0;
    for (const json& r : list) {
      for (std::size_t i = 0; i < r["event_f"].size(); ++i) {
        const json& ef = r["event_f"][i];
        const json& eq = r["event_ratios"][i];
        if (i > 0) ++replan_events;
        if (!ef.is_null()) (i == 0 ? first_f : replan_f).push_back(ef.get<double>());
        if (!eq.is_null()) (i == 0 ? first_q : replan_q).push_back(eq.get<double>());
      }
    }
    const json& ph = row["phases"];
    EXPECT_EQ(ph["first"]["n"].get<std::size_t>(), first_f.size()) << p;
    EXPECT_EQ(ph["first"]["of"].get<long>(), n) << p;
    expect_close(ph["first"]["f"].get<double>(), rec::mean(first_f), p + "first f");
    EXPECT_EQ(ph["first"]["ratio_events"].get<std::size_t>(), first_q.size()) << p;
    EXPECT_EQ(ph["replans"]["n"].get<std::size_t>(), replan_f.size()) << p;
    EXPECT_EQ(ph["replans"]["of"].get<long>(), replan_events) << p;
    if (!replan_f.empty()) expect_close(ph["replans"]["f"].get<double>(), rec::mean(replan_f), p + "replan f");
    EXPECT_EQ(ph["replans"]["ratio_events"].get<std::size_t>(), replan_q.size()) << p;
    if (!replan_q.empty()) {
      expect_close(num(ph["replans"]["ratio_mean"]), rec::mean(replan_q), p + "replan ratio mean");
      expect_close(num(ph["replans"]["ratio_median"]), rec::median(replan_q), p + "replan ratio median");
    }
    EXPECT_EQ(ph["executed"]["n"].get<long>(), reached) << p;
    EXPECT_EQ(ph["executed"]["of"].get<long>(), n) << p;
    expect_close(ph["executed"]["f"].get<double>(), rec::mean(f), p + "executed f");

    // compare.csv: the same row, number for number.
    const auto at = std::find_if(csv.begin(), csv.end(), [&](const auto& c) { return c.at("planner") == planner; });
    ASSERT_NE(at, csv.end()) << p;
    for (const char* key : {"runs", "reached", "events", "evaluations", "global_fallbacks", "infeasible_events"}) {
      EXPECT_EQ(std::stol(at->at(key)), row[key].get<long>()) << p << key;
    }
    for (const char* key : {"success", "f", "distance", "turns", "clearance", "f_ci95_half_width", "replans",
                            "danger_replans", "median_ms", "p95_ms", "evaluations_median", "wait_steps"}) {
      EXPECT_EQ(std::stod(at->at(key)), row[key].get<double>()) << p << key;  // shortest round trip: exact
    }
    EXPECT_EQ(std::stol(at->at("outcome_reached")), reached) << p;
  }
}

// --equal-evaluations (per event) with AIS-PP's g* and generation cap lifted: only the budget
// stops it, and since the cap is checked before each antibody and a skipped crossover's
// left-over evaluation goes to the next generation's first clone, every event spends exactly its
// budget (README, "Equal budgets": event i may use the evaluations DMIA-PP used at event i).
TEST_F(CompareDerived, AisWithItsStoppingRulesLiftedSpendsExactlyItsBudget) {
  const std::vector<std::string> lifted = {"--set", "planner.ais.stall_generations=1000000", "--set",
                                           "planner.ais.max_generations=1000000"};
  std::vector<std::string> per_event = {"--planners", "dmia,ais", "--seeds", "1-4", "--equal-evaluations"};
  per_event.insert(per_event.end(), lifted.begin(), lifted.end());
  const json j = compare("scenarios/paper/fig4-online-e1.yaml", per_event, "per-event");
  int events = 0;
  for (const json& r : j["runs"]) {
    if (r["planner"] != "ais") continue;
    for (std::size_t i = 0; i < r["event_evaluations"].size(); ++i) {
      ++events;
      EXPECT_EQ(r["event_evaluations"][i].get<long>(), r["event_evaluation_budget"][i].get<long>())
          << "seed " << r["seed"] << " event " << i;
    }
  }
  EXPECT_GE(events, 12);

  // Per run: the first event may use the whole pool and does; every later one gets the floor
  // (clones + 1 = 51) and uses it, all of it beyond the pool.
  std::vector<std::string> per_run = {"--planners", "dmia,ais", "--seeds", "1-4", "--equal-evaluations=per-run"};
  per_run.insert(per_run.end(), lifted.begin(), lifted.end());
  const json k = compare("scenarios/paper/fig4-online-e1.yaml", per_run, "per-run");
  std::map<long, long> dmia_total;
  for (const json& r : k["runs"]) {
    if (r["planner"] == "dmia") dmia_total[r["seed"].get<long>()] = r["evaluations"].get<long>();
  }
  for (const json& r : k["runs"]) {
    if (r["planner"] != "ais") continue;
    const long pool = r["evaluation_pool"].get<long>();
    EXPECT_EQ(pool, dmia_total.at(r["seed"].get<long>()));
    const json& used = r["event_evaluations"];
    ASSERT_GE(used.size(), 2u);
    EXPECT_EQ(used[0].get<long>(), pool) << "seed " << r["seed"];
    long later = 0;
    for (std::size_t i = 1; i < used.size(); ++i) {
      EXPECT_EQ(used[i].get<long>(), 51) << "seed " << r["seed"] << " event " << i;
      EXPECT_EQ(r["event_pool_before"][i].get<long>(), 0);
      later += used[i].get<long>();
    }
    EXPECT_EQ(r["pool_overdraft"].get<long>(), later) << "seed " << r["seed"];
    EXPECT_EQ(r["evaluations"].get<long>(), pool + later) << "seed " << r["seed"];
    EXPECT_EQ(r["floored_events"].get<long>(), static_cast<long>(used.size()) - 1) << "seed " << r["seed"];
  }
}

// Paired statistics (README, "paired statistics"): d = F(a) - F(b) per seed; the paired t over
// the seeds both reached; the Wilcoxon W+ and W- over every seed, a run that did not reach the goal
// ranked worse than every reached one (two unreached: a zero, dropped), tied |d| mid-ranked. And
// compare-phases.csv / compare-pairs.csv carry the JSON's numbers.
TEST_F(CompareDerived, PairsAndTheirCsvFilesAreTheRunsRecomputed) {
  const json j = compare("scenarios/paper/fig4-online-e1.yaml",
                         {"--planners", "dmia,ais,astar", "--seeds", "1-6", "--set", "max_steps=47"}, "pairs");
  std::map<std::string, std::map<long, json>> runs;
  for (const json& r : j["runs"]) runs[r["planner"].get<std::string>()][r["seed"].get<long>()] = r;
  const auto pairs_csv = rec::read_csv(dir_ / "pairs" / "compare-pairs.csv");
  ASSERT_EQ(j["pairs"].size(), 3u);
  ASSERT_EQ(pairs_csv.size(), 3u);
  int mixed = 0;
  for (const json& pr : j["pairs"]) {
    const std::string a = pr["a"], b = pr["b"], what = a + " - " + b + ": ";
    std::vector<double> both, signed_d;  // signed_d: +-inf for one unreached side
    long only_a = 0, only_b = 0, neither = 0;
    for (const auto& [seed, ra] : runs.at(a)) {
      const json& rb = runs.at(b).at(seed);
      const bool ka = ra["outcome"] == "reached", kb = rb["outcome"] == "reached";
      if (ka && kb) {
        both.push_back(ra["f"].get<double>() - rb["f"].get<double>());
        signed_d.push_back(both.back());
      } else if (ka) {
        ++only_a;
        signed_d.push_back(-INFINITY);
      } else if (kb) {
        ++only_b;
        signed_d.push_back(INFINITY);
      } else {
        ++neither;
        signed_d.push_back(0.0);
      }
    }
    mixed += only_a + only_b + neither > 0 ? 1 : 0;
    EXPECT_EQ(pr["both_reached"].get<long>(), static_cast<long>(both.size())) << what;
    EXPECT_EQ(pr["only_a_reached"].get<long>(), only_a) << what;
    EXPECT_EQ(pr["only_b_reached"].get<long>(), only_b) << what;
    EXPECT_EQ(pr["neither_reached"].get<long>(), neither) << what;
    const json& t = pr["paired_t"];
    EXPECT_EQ(t["n"].get<std::size_t>(), both.size()) << what;
    if (both.size() >= 2) {
      const double m = rec::mean(both);
      expect_close(t["mean_diff"].get<double>(), m, what + "mean d");
      expect_close(t["df"].get<double>(), static_cast<double>(both.size() - 1), what + "df");
      const double half = rec::ci95_half_width(both);
      expect_close(t["ci95"][0].get<double>(), m - half, what + "ci low");
      expect_close(t["ci95"][1].get<double>(), m + half, what + "ci high");
    }
    // Wilcoxon: zeros dropped, |d| ranked with mid-ranks (every infinite |d| ties with the others).
    std::vector<double> nz;
    for (double d : signed_d) {
      if (d != 0.0) nz.push_back(d);
    }
    double w_plus = 0.0, w_minus = 0.0;
    for (double d : nz) {
      double below = 0.0, equal = 0.0;
      for (double e : nz) {
        below += std::abs(e) < std::abs(d) ? 1.0 : 0.0;
        equal += std::abs(e) == std::abs(d) ? 1.0 : 0.0;
      }
      const double rank = below + (equal + 1.0) / 2.0;
      (d > 0 ? w_plus : w_minus) += rank;
    }
    const json& w = pr["wilcoxon"];
    EXPECT_EQ(w["n_ranked"].get<std::size_t>(), nz.size()) << what;
    EXPECT_EQ(w["zeros"].get<std::size_t>(), signed_d.size() - nz.size()) << what;
    expect_close(w["w_plus"].get<double>(), w_plus, what + "W+");
    expect_close(w["w_minus"].get<double>(), w_minus, what + "W-");
    // compare-pairs.csv: the same pair.
    const auto row = std::find_if(pairs_csv.begin(), pairs_csv.end(),
                                  [&](const auto& c) { return c.at("a") == a && c.at("b") == b; });
    ASSERT_NE(row, pairs_csv.end()) << what;
    EXPECT_EQ(std::stol(row->at("both_reached")), static_cast<long>(both.size())) << what;
    EXPECT_EQ(std::stod(row->at("w_plus")), w["w_plus"].get<double>()) << what;
    EXPECT_EQ(std::stod(row->at("w_minus")), w["w_minus"].get<double>()) << what;
    EXPECT_EQ(std::stod(row->at("p_wilcoxon")), w["p_two_sided"].get<double>()) << what;
    if (both.size() >= 2) {
      EXPECT_EQ(std::stod(row->at("mean_diff")), t["mean_diff"].get<double>()) << what;
    }
  }
  EXPECT_GE(mixed, 1) << "no pair had an unreached run: the ranking rule was not exercised";

  // compare-phases.csv: each planner's three phases as in compare.json.
  const auto phases_csv = rec::read_csv(dir_ / "pairs" / "compare-phases.csv");
  int checked = 0;
  for (const auto& c : phases_csv) {
    const json& ph = j["rows"][c.at("planner")]["phases"][c.at("phase")];
    EXPECT_EQ(std::stol(c.at("n")), ph["n"].get<long>()) << c.at("planner") << " " << c.at("phase");
    EXPECT_EQ(std::stol(c.at("of")), ph["of"].get<long>()) << c.at("planner") << " " << c.at("phase");
    if (!ph["f"].is_null()) {
      EXPECT_EQ(std::stod(c.at("f")), ph["f"].get<double>()) << c.at("planner") << " " << c.at("phase");
    }
    ++checked;
  }
  EXPECT_EQ(checked, 9);
}

// --equal-time (README, "Equal budgets"): "event i gets DMIA-PP's wall time at event i (beyond:
// its median)", never less than the floor of 1 ms, and a raised budget is flagged floored.
TEST_F(CompareDerived, EqualTimeBudgetsAreDmiasWallTimesWithTheFloor) {
  const json j = compare("scenarios/paper/fig4-online-e1.yaml", {"--planners", "dmia,ais", "--seeds", "1-4", "--equal-time"},
                         "time");
  EXPECT_EQ(j["settings"]["time_floor_ms"].get<double>(), 1.0);
  std::map<long, std::vector<double>> dmia_walls;
  for (const json& r : j["runs"]) {
    if (r["planner"] == "dmia") dmia_walls[r["seed"].get<long>()] = r["event_wall_ms"].get<std::vector<double>>();
  }
  int events = 0;
  for (const json& r : j["runs"]) {
    if (r["planner"] != "ais") continue;
    const std::vector<double>& w = dmia_walls.at(r["seed"].get<long>());
    ASSERT_FALSE(w.empty());
    for (std::size_t i = 0; i < r["event_budget_ms"].size(); ++i) {
      ++events;
      const double want = i < w.size() ? w[i] : rec::median(w);
      EXPECT_EQ(r["event_budget_ms"][i].get<double>(), std::max(want, 1.0)) << "seed " << r["seed"] << " event " << i;
      EXPECT_EQ(r["event_budget_floored"][i].get<bool>(), want < 1.0) << "seed " << r["seed"] << " event " << i;
    }
  }
  EXPECT_GE(events, 12);
}

}  // namespace
}  // namespace dmiasim
