// `dmiasim report`'s outputs recomputed from the results.jsonl they merge (the real binary on a
// real sweep): report.csv is each line's summary, field by field; report.md's rows are the means
// and 95% Student t half-widths of those runs (F and the path terms over the reached runs, the
// rest over all runs), success with its Wilson interval, printed as the README says.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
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

std::string fmt(const char* f, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

class ReportFields : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_report_fields_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Sweeps `scenario` over `planners` and seeds 1-5 into DIR/NAME, reports it, and checks both files.
void check_report(const fs::path& dir, const std::string& scenario, const std::string& planners, const std::string& name) {
  const sp::Result s = sp::run({"sweep", scenario, "--set", "planner.algorithm=" + planners, "--seeds", "1-5", "--jobs",
                                "1", "-q", "--out", (dir / name).string()},
                               dir);
  ASSERT_EQ(s.code, 0) << s.err;
  const sp::Result r = sp::run({"report", (dir / name).string()}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<json> lines = rec::read_jsonl(dir / name / "results.jsonl");
  ASSERT_EQ(lines.size(), 10u);
  const auto csv = rec::read_csv(dir / name / "report.csv");
  ASSERT_EQ(csv.size(), lines.size());

  std::map<std::string, std::vector<json>> by_planner;
  for (const json& line : lines) {
    const json& sm = line["summary"];
    by_planner[line["params"]["planner.algorithm"].get<std::string>()].push_back(sm);
    const auto row = std::find_if(csv.begin(), csv.end(), [&](const auto& c) { return c.at("run_id") == line["run_id"]; });
    ASSERT_NE(row, csv.end()) << line["run_id"];
    const auto& c = *row;
    const std::string id = line["run_id"].get<std::string>() + ": ";
    EXPECT_EQ(std::stol(c.at("seed")), line["seed"].get<long>()) << id;
    EXPECT_EQ(c.at("planner.algorithm"), line["params"]["planner.algorithm"].get<std::string>()) << id;
    EXPECT_EQ(c.at("outcome"), sm["outcome"].get<std::string>()) << id;
    EXPECT_EQ(std::stoi(c.at("reached")), sm["outcome"] == "reached" ? 1 : 0) << id;
    const std::map<std::string, json> numbers = {
        {"F", sm["executed"]["F"]}, {"distance", sm["executed"]["distance"]}, {"turns", sm["executed"]["turns"]},
        {"clearance", sm["executed"]["clearance"]}, {"cells", sm["executed"]["cells"]}, {"steps", sm["steps"]},
        {"replans", sm["replans"]}, {"danger_signals", sm["danger_signals"]}, {"collisions", sm["collisions"]["count"]},
        {"events", sm["events"]}, {"median_plan_ms", sm["planner_wall_ms"]["median_ms"]},
        {"p95_plan_ms", sm["planner_wall_ms"]["p95_ms"]}, {"total_plan_ms", sm["planner_wall_ms"]["total_ms"]},
        {"fallbacks", sm["fallbacks"]}, {"infeasible_events", sm["infeasible_events"]},
        {"evaluations", sm["evaluations"]["total"]},
        {"evaluations_median_per_event", sm["evaluations"]["median_per_event"]},
        {"collisions_robot", sm["collisions"]["robot"]}, {"collisions_obstacle", sm["collisions"]["obstacle"]},
        {"wait_steps", sm["waits"]["steps"]}};
    for (const auto& [key, value] : numbers) {
      EXPECT_EQ(std::stod(c.at(key)), value.get<double>()) << id << key;  // shortest round trip: exact
    }
  }

  // report.md: one row per planner, the columns in the README's order.
  const std::string md = sp::read_all((dir / name / "report.md").string());
  std::map<std::string, std::vector<std::string>> md_rows;
  std::size_t at = 0;
  while ((at = md.find("\n| ", at)) != std::string::npos) {
    const std::size_t end = md.find('\n', at + 1);
    const std::vector<std::string> cells = rec::split(md.substr(at + 2, end - at - 3), '|');
    at = end;
    if (cells.size() == 17 && by_planner.count(trim(cells[0])) != 0) {
      std::vector<std::string> t;
      for (const std::string& x : cells) t.push_back(trim(x));
      md_rows[t[0]] = t;
    }
  }
  ASSERT_EQ(md_rows.size(), 2u) << md;
  for (const auto& [planner, runs] : by_planner) {
    const std::vector<std::string>& row = md_rows.at(planner);
    std::vector<double> f, dist, turns, clear, replans, danger, coll, coll_r, coll_o, waits, ms, fb, inf, ev;
    long reached = 0;
    for (const json& sm : runs) {
      if (sm["outcome"] == "reached") {
        ++reached;
        f.push_back(sm["executed"]["F"].get<double>());
        dist.push_back(sm["executed"]["distance"].get<double>());
        turns.push_back(sm["executed"]["turns"].get<double>());
        clear.push_back(sm["executed"]["clearance"].get<double>());
      }
      replans.push_back(sm["replans"].get<double>());
      danger.push_back(sm["danger_signals"].get<double>());
      coll.push_back(sm["collisions"]["count"].get<double>());
      coll_r.push_back(sm["collisions"]["robot"].get<double>());
      coll_o.push_back(sm["collisions"]["obstacle"].get<double>());
      waits.push_back(sm["waits"]["steps"].get<double>());
      ms.push_back(sm["planner_wall_ms"]["median_ms"].get<double>());
      fb.push_back(sm["fallbacks"].get<double>());
      inf.push_back(sm["infeasible_events"].get<double>());
      ev.push_back(sm["evaluations"]["total"].get<double>());
    }
    const long n = static_cast<long>(runs.size());
    EXPECT_EQ(row[1], std::to_string(n)) << planner;
    const auto [lo, hi] = rec::wilson(reached, n);
    char success[64];
    std::snprintf(success, sizeof success, "%.2f [%.2f, %.2f]", static_cast<double>(reached) / static_cast<double>(n),
                  std::max(0.0, lo), std::min(1.0, hi));
    EXPECT_EQ(row[2], success) << planner;
    // README: a mean with its 95% half-width; "(n=1)" without one; a dash over no run.
    auto cell = [](const char* format, const std::vector<double>& v) {
      if (v.empty()) return std::string("—");
      if (v.size() == 1) return fmt(format, v[0], 0.0).substr(0, fmt(format, v[0], 0.0).find(" ±")) + " (n=1)";
      return fmt(format, rec::mean(v), rec::ci95_half_width(v));
    };
    auto two = [&](const std::vector<double>& v) { return cell("%.2f ± %.2f", v); };
    const std::vector<std::pair<int, std::string>> want = {
        {3, two(f)},       {4, two(dist)},    {5, two(turns)},  {6, two(clear)},  {7, two(replans)},
        {8, two(danger)},  {9, two(coll)},    {10, two(coll_r)}, {11, two(coll_o)}, {12, two(waits)},
        {13, cell("%.3f ± %.3f", ms)},
        {14, two(fb)},     {15, two(inf)},    {16, cell("%.0f ± %.0f", ev)}};
    for (const auto& [col, text] : want) EXPECT_EQ(row[static_cast<std::size_t>(col)], text) << planner << " column " << col;
  }
}

TEST_F(ReportFields, CsvAndMarkdownAreTheResultsRecomputed) {
  check_report(dir_, std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml", "dmia,astar", "s");
}

// At 60 steps DMIA-PP reaches the goal in some seeds and A* (69 steps) in none: F and the path
// terms are over the reached runs only (a dash over none), success and the rest over all runs.
TEST_F(ReportFields, PathColumnsAreOverTheReachedRunsOnly) {
  std::string text = sp::read_all(std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml");
  const std::size_t at = text.find("max_steps: 400");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "max_steps: 60");
  std::ofstream(dir_ / "short.yaml") << text;
  check_report(dir_, (dir_ / "short.yaml").string(), "dmia,astar", "short");
  const std::string md = sp::read_all((dir_ / "short" / "report.md").string());
  EXPECT_NE(md.find("| astar | 5 | 0.00 [0.00, 0.43] | — |"), std::string::npos) << md;
}

}  // namespace
}  // namespace dmiasim
