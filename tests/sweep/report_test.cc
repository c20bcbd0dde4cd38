// `dmiasim report` (sweep/report.h): merging folders, grouping, the CSV and the Markdown table.
#include "sweep/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

json record(const std::string& id, const std::string& planner, const std::string& radius, int seed,
            const std::string& outcome, double f, int replans, double median_ms = 1.0) {
  return {{"run_id", id},
          {"params", {{"planner.algorithm", planner}, {"planner.dmia.danger_radius", radius}}},
          {"seed", seed},
          {"summary",
           {{"planner", planner},
            {"outcome", outcome},
            {"executed", {{"F", f}, {"distance", f - 10}, {"turns", 4}, {"clearance", 6}, {"cells", 30}}},
            {"steps", 100 + seed},
            {"replans", replans},
            {"danger_signals", replans},
            {"collisions", {{"count", 0}, {"list", json::array()}}},
            {"events", replans + 1},
            {"planner_wall_ms", {{"median_ms", median_ms}, {"p95_ms", 2.0}, {"total_ms", 3.5}, {"max_ms", 2.5}}}}}};
}

std::vector<json> sample() {
  return {
      record("r1", "dmia", "8", 1, "reached", 60, 2),  record("r2", "dmia", "8", 2, "reached", 64, 4),
      record("r3", "dmia", "8", 3, "timeout", 99, 9),  record("r4", "dmia", "2", 1, "reached", 70, 1),
      record("r5", "dmia", "2", 2, "reached", 72, 3),  record("r6", "ais", "8", 1, "reached", 80, 5),
      record("r7", "dmia", "16", 1, "reached", 50, 0),
  };
}

TEST(Report, ParamKeysAreSortedAndCollectedFromEveryRecord) {
  std::vector<json> recs = sample();
  json extra = record("x", "dmia", "8", 1, "reached", 60, 2);
  extra["params"] = {{"alpha", "1"}};
  recs.push_back(extra);
  EXPECT_EQ(param_keys(merge_records(recs)), (std::vector<std::string>{"alpha", "planner.algorithm", "planner.dmia.danger_radius"}));
}

TEST(Report, GroupsByCombinationSortedWithNumbersByValue) {
  const std::vector<ReportRow> rows = group_results(merge_records(sample()));
  ASSERT_EQ(rows.size(), 4u);
  // planner.algorithm sorts as text (ais < dmia), the radius as a number (2 < 8 < 16).
  EXPECT_EQ(rows[0].params["planner.algorithm"], "ais");
  EXPECT_EQ(rows[1].params["planner.dmia.danger_radius"], "2");
  EXPECT_EQ(rows[2].params["planner.dmia.danger_radius"], "8");
  EXPECT_EQ(rows[3].params["planner.dmia.danger_radius"], "16");

  const ReportRow& r8 = rows[2];
  EXPECT_EQ(r8.runs, 3u);
  EXPECT_EQ(r8.reached, 2u);
  // F over the reached runs only: 60 and 64 -> mean 62, s = 2.828427, t(0.975, 1) = 12.706205.
  EXPECT_EQ(r8.f.n, 2u);
  EXPECT_DOUBLE_EQ(r8.f.mean, 62.0);
  EXPECT_NEAR(r8.f.half_width, 12.706205 * std::sqrt(8.0) / std::sqrt(2.0), 1e-5);
  // Success and replans over all runs.
  EXPECT_NEAR(r8.success.mean, 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r8.replans.mean, 5.0);
  EXPECT_NEAR(r8.replans.half_width, 4.302653 * std::sqrt(13.0) / std::sqrt(3.0), 1e-5);
  EXPECT_EQ(rows[0].f.n, 1u);
  EXPECT_FALSE(rows[0].f.has_ci());
}

TEST(Report, CsvHasOneLinePerRunSortedLikeTheRows) {
  const std::string csv = report_csv(merge_records(sample()));
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 8u);
  EXPECT_EQ(lines[0],
            "run_id,planner.algorithm,planner.dmia.danger_radius,seed,planner,outcome,reached,F,distance,turns,"
            "clearance,cells,steps,replans,danger_signals,collisions,events,median_plan_ms,p95_plan_ms,total_plan_ms,"
            "fallbacks,infeasible_events,evaluations,evaluations_median_per_event,collisions_robot,"
            "collisions_obstacle,wait_steps");
  // The sample summaries predate the counters: they read as 0.
  EXPECT_EQ(lines[1], "r6,ais,8,1,ais,reached,1,80,70,4,6,30,101,5,5,0,6,1,2,3.5,0,0,0,0,0,0,0");
  EXPECT_EQ(lines[2].rfind("r4,", 0), 0u) << lines[2];
  EXPECT_EQ(lines[6], "r3,dmia,8,3,dmia,timeout,0,99,89,4,6,30,103,9,9,0,10,1,2,3.5,0,0,0,0,0,0,0");
  EXPECT_EQ(lines[7].rfind("r7,", 0), 0u) << lines[7];
}

TEST(Report, CsvQuotesFieldsWithCommas) {
  json q = record("q", "dmia", "8", 1, "reached", 60, 2);
  q["params"] = {{"robot.goal", "[5,6]"}};
  const std::string csv = report_csv(merge_records({q}));
  EXPECT_NE(csv.find("\nq,\"[5,6]\",1,"), std::string::npos) << csv;
}

TEST(Report, MarkdownTableOfMeansWithIntervals) {
  const MergedResults recs = merge_records(sample());
  const std::string md = report_markdown(group_results(recs), param_keys(recs));
  EXPECT_NE(md.find("| planner.algorithm | planner.dmia.danger_radius | runs | success | F |"), std::string::npos) << md;
  // 8: F 62 ± 12.706205 * 2 = 25.41; success 0.67 ± ...; ais: one run, no interval.
  // Success: 2 of 3 with its Wilson interval (z = 1.959964): centre 0.5731, half-width 0.3654.
  EXPECT_NE(md.find("| dmia | 8 | 3 | 0.67 [0.21, 0.94] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 62.00 ± 25.41 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ais | 8 | 1 | 1.00 [0.21, 1.00] | 80.00 (n=1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("95% confidence intervals"), std::string::npos);
}

TEST(Report, MarkdownShowsADashWhenNoRunReached) {
  const MergedResults recs = merge_records({record("a", "dmia", "8", 1, "timeout", 90, 1), record("b", "dmia", "8", 2, "no_path", 90, 1)});
  const std::string md = report_markdown(group_results(recs), param_keys(recs));
  EXPECT_NE(md.find("| dmia | 8 | 2 | 0.00 [0.00, 0.66] | — |"), std::string::npos) << md;
}

// Lines that look like results but would be counted as runs with zeros are skipped, each with
// the key path that is wrong, and counted.
TEST(Report, MalformedRunsAreSkippedWithTheKeyPath) {
  json no_summary = record("a", "dmia", "8", 1, "reached", 60, 2);
  no_summary.erase("summary");
  json list_summary = record("b", "dmia", "8", 2, "reached", 60, 2);
  list_summary["summary"] = json::array({1, 2});
  json text_f = record("c", "dmia", "8", 3, "reached", 60, 2);
  text_f["summary"]["executed"]["F"] = "big";
  json no_outcome = record("d", "dmia", "8", 4, "reached", 60, 2);
  no_outcome["summary"].erase("outcome");
  json text_counter = record("e", "dmia", "8", 5, "reached", 60, 2);
  text_counter["summary"]["fallbacks"] = "2";
  json negative_seed = record("f", "dmia", "8", 6, "reached", 60, 2);
  negative_seed["seed"] = -1;
  const MergedResults m = merge_records(
      {record("ok", "dmia", "8", 7, "reached", 60, 2), no_summary, list_summary, text_f, no_outcome, text_counter, negative_seed});
  ASSERT_EQ(m.records.size(), 1u);
  EXPECT_EQ(m.malformed, 6u);
  ASSERT_EQ(m.warnings.size(), 6u);
  EXPECT_NE(m.warnings[0].find("<memory>:2: not a result line (summary is missing or not an object)"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[1].find("summary is missing or not an object"), std::string::npos) << m.warnings[1];
  EXPECT_NE(m.warnings[2].find("summary.executed.F is not a number"), std::string::npos) << m.warnings[2];
  EXPECT_NE(m.warnings[3].find("summary.outcome is missing"), std::string::npos) << m.warnings[3];
  EXPECT_NE(m.warnings[4].find("summary.fallbacks is not a number"), std::string::npos) << m.warnings[4];
  EXPECT_NE(m.warnings[5].find("seed is missing or not a non-negative integer"), std::string::npos) << m.warnings[5];
  EXPECT_DOUBLE_EQ(group_results(m)[0].success.mean, 1.0);
}

TEST(Report, AChangedDuplicateIsAnErrorAndAnIdenticalOneCountsOnce) {
  json first = record("r1", "dmia", "8", 1, "reached", 60, 2);
  json rerun = first;
  rerun["summary"]["planner_wall_ms"]["median_ms"] = 7.5;  // wall time differs between reruns
  const MergedResults same = merge_records({first, rerun});
  EXPECT_EQ(same.records.size(), 1u);
  EXPECT_EQ(same.duplicates, 1u);
  json changed = first;
  changed["summary"]["executed"]["F"] = 61;
  try {
    merge_records({first, changed});
    FAIL() << "a changed duplicate was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("<memory>:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run r1 is also at <memory>:1 with different content"), std::string::npos) << e.what();
    EXPECT_EQ(e.key_path(), "summary.executed.F");
  }
}

// Rows of different planners on the same seeds are compared pairwise: a paired t over the seeds
// both reached and a Wilcoxon signed-rank test over every seed, unreached runs ranked worst.
TEST(Report, PlannersOnTheSameSeedsAreComparedPairwise) {
  std::vector<json> recs;
  const double dmia_f[] = {60, 62, 61, 65, 59, 63};
  const double ais_f[] = {64, 66, 61.5, 70, 62, 66};
  for (int seed = 1; seed <= 6; ++seed) {
    recs.push_back(record("d" + std::to_string(seed), "dmia", "8", seed, "reached", dmia_f[seed - 1], 1));
    // ais misses the goal on seed 6: only dmia reached there.
    recs.push_back(record("a" + std::to_string(seed), "ais", "8", seed, seed == 6 ? "timeout" : "reached", ais_f[seed - 1], 1));
  }
  recs.push_back(record("x", "dmia", "2", 1, "reached", 60, 1));  // another R: not paired with ais at R 8
  const MergedResults m = merge_records(recs);
  const std::vector<ReportRow> rows = group_results(m);
  const std::vector<PairedRow> pairs = paired_rows(rows);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(rows[pairs[0].a].planner, "ais");
  EXPECT_EQ(rows[pairs[0].b].planner, "dmia");
  const PairedComparison& c = pairs[0].comparison;
  EXPECT_EQ(c.n_pairs, 6u);
  EXPECT_EQ(c.both_reached, 5u);
  EXPECT_EQ(c.only_b_reached, 1u);
  // ais - dmia over seeds 1-5: 4, 4, 0.5, 5, 3 -> mean 3.3.
  EXPECT_NEAR(c.t.mean_diff, 3.3, 1e-12);
  // Wilcoxon: every difference positive (seed 6: ais failed, +inf) -> W- = 0, exact p = 2/64.
  EXPECT_DOUBLE_EQ(c.wilcoxon.w_minus, 0.0);
  EXPECT_NEAR(c.wilcoxon.p_two_sided, 2.0 / 64.0, 1e-12);
  const std::string md = report_markdown(rows, param_keys(m));
  EXPECT_NE(md.find("Paired comparisons of executed F on the same seeds"), std::string::npos) << md;
  EXPECT_NE(md.find("| ais (danger_radius=8) | dmia (danger_radius=8) | 6 | 5 | 0 | 1 | 0 | 3.30 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| 21.0 | 0.0 | 0.0312 (exact) |"), std::string::npos) << md;
}

class ReportMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_report_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a");
    fs::create_directories(dir_ / "b");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
  }
  fs::path dir_;
};

TEST_F(ReportMerge, FoldersAndFilesMergeOneRecordPerRunId) {
  const std::vector<json> s = sample();
  write(dir_ / "a" / "results.jsonl", s[0].dump() + "\n" + s[1].dump() + "\n" + s[2].dump() + "\n");
  write(dir_ / "b" / "results.jsonl", s[2].dump() + "\n" + s[3].dump() + "\n{\"run_id\":\"torn");
  write(dir_ / "extra.jsonl", s[4].dump() + "\nrubbish\n");
  const MergedResults m =
      merge_results({(dir_ / "a").string(), (dir_ / "b").string(), (dir_ / "extra.jsonl").string()});
  ASSERT_EQ(m.records.size(), 5u);
  EXPECT_EQ(m.duplicates, 1u);
  EXPECT_EQ(m.records[3].run_id, "r4");
  EXPECT_EQ(m.malformed, 1u);
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_NE(m.warnings[0].find("incomplete"), std::string::npos);
  EXPECT_NE(m.warnings[1].find("extra.jsonl:2: not a result line (not valid JSON)"), std::string::npos) << m.warnings[1];
}

TEST_F(ReportMerge, AFolderWithoutResultsIsAnError) {
  EXPECT_THROW(merge_results({(dir_ / "a").string()}), SweepIoError);
  EXPECT_THROW(merge_results({(dir_ / "missing").string()}), SweepIoError);
}

}  // namespace
}  // namespace dmiasim
