// The work counters in `dmiasim report` (sweep/report.h): fallbacks, infeasible events,
// affinity evaluations and danger replans per run in the CSV and the Markdown table; the CSV's
// numbers in their shortest round-trip form; the hybrid note.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/number_text.h"
#include "sweep/report.h"

namespace dmiasim {
namespace {
using nlohmann::json;

json record(const std::string& id, const std::string& planner, int seed, long fallbacks, long infeasible,
            long evaluations, long danger, double f) {
  return {{"run_id", id},
          {"params", {{"planner.algorithm", planner}}},
          {"seed", seed},
          {"summary",
           {{"planner", planner},
            {"outcome", "reached"},
            {"executed", {{"F", f}, {"distance", f - 10}, {"turns", 4}, {"clearance", 6}, {"cells", 30}}},
            {"steps", 100},
            {"replans", danger + 1},
            {"danger_signals", danger},
            {"collisions", {{"count", 0}, {"list", json::array()}}},
            {"events", danger + 2},
            {"fallbacks", fallbacks},
            {"infeasible_events", infeasible},
            {"evaluations", {{"total", evaluations}, {"median_per_event", 0.5 * static_cast<double>(evaluations)}}},
            {"planner_wall_ms", {{"median_ms", 0.1}, {"p95_ms", 0.2}, {"total_ms", 33.585554}, {"max_ms", 0.3}}}}}};
}

std::vector<std::string> lines_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

TEST(ReportCounts, CsvCarriesTheCountersPerRun) {
  const MergedResults recs = merge_records({record("a", "dmia", 1, 2, 3, 4000, 5, 60.1)});
  const std::vector<std::string> lines = lines_of(report_csv(recs));
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> head = fields_of(lines[0]), row = fields_of(lines[1]);
  ASSERT_EQ(head.size(), row.size());
  auto at = [&](const std::string& key) {
    for (std::size_t i = 0; i < head.size(); ++i) {
      if (head[i] == key) return row[i];
    }
    ADD_FAILURE() << "no column " << key;
    return std::string();
  };
  EXPECT_EQ(at("fallbacks"), "2");
  EXPECT_EQ(at("infeasible_events"), "3");
  EXPECT_EQ(at("evaluations"), "4000");
  EXPECT_EQ(at("evaluations_median_per_event"), "2000");
  EXPECT_EQ(at("danger_signals"), "5");
  EXPECT_EQ(at("F"), "60.1");
  EXPECT_EQ(at("total_plan_ms"), "33.585554");  // %.17g printed 33.585554000000002
}

TEST(ReportCounts, EveryCsvNumberIsItsShortestRoundTripText) {
  std::vector<json> recs;
  for (int s = 1; s <= 4; ++s) recs.push_back(record(std::string("r").append(std::to_string(s)), "ais", s, s, 0, 123 * s, s, 59.0 + 0.1 * s));
  const std::vector<std::string> lines = lines_of(report_csv(merge_records(recs)));
  for (std::size_t k = 1; k < lines.size(); ++k) {
    for (const std::string& f : fields_of(lines[k])) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0') continue;  // not a number (run id, planner, outcome)
      EXPECT_EQ(f, shortest_number(v)) << lines[k];
    }
  }
}

TEST(ReportCounts, MarkdownShowsTheCountersWithIntervals) {
  const MergedResults recs = merge_records({record("a", "dmia", 1, 2, 0, 100, 3, 60), record("b", "dmia", 2, 4, 0, 300, 5, 62)});
  const std::vector<ReportRow> rows = group_results(recs);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].fallbacks.mean, 3.0);
  EXPECT_DOUBLE_EQ(rows[0].infeasible.mean, 0.0);
  EXPECT_DOUBLE_EQ(rows[0].evaluations.mean, 200.0);
  EXPECT_DOUBLE_EQ(rows[0].danger_replans.mean, 4.0);
  const std::string md = report_markdown(rows, param_keys(recs));
  EXPECT_NE(md.find("| danger | collisions | by robot | by obstacle | wait steps | plan ms | fallbacks | infeasible | evaluations |"), std::string::npos) << md;
  // fallbacks 2 and 4: mean 3, s = 1.414214, t(0.975, 1) = 12.706205 -> 12.71.
  EXPECT_NE(md.find("| 3.00 ± 12.71 | 0.00 ± 0.00 | 200 ± 1271 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("hybrid"), std::string::npos) << md;
}

TEST(ReportCounts, AHybridPlannerIsLabelledUnderTheTable) {
  const MergedResults recs = merge_records({record("a", "dmia-repair", 1, 0, 0, 10, 3, 60)});
  const std::string md = report_markdown(group_results(recs), param_keys(recs));
  EXPECT_NE(md.find("Note: dmia-repair is a hybrid"), std::string::npos) << md;
}

}  // namespace
}  // namespace dmiasim
