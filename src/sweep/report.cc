#include "sweep/report.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "core/number_text.h"
#include "sweep/planner_notes.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::optional<double> as_number(const std::string& s) {
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string param_text(const json& params, const std::string& key) {
  if (!params.is_object() || !params.contains(key)) return "";
  const json& v = params[key];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// Numbers before text, numbers by value, text by bytes.
bool value_less(const std::string& a, const std::string& b) {
  const auto na = as_number(a), nb = as_number(b);
  if (na && nb) return *na < *nb || (*na == *nb && a < b);
  if (na != nb) return na.has_value();
  return a < b;
}

bool params_less(const json& a, const json& b, const std::vector<std::string>& keys) {
  for (const std::string& k : keys) {
    const std::string va = param_text(a, k), vb = param_text(b, k);
    if (va != vb) return value_less(va, vb);
  }
  return false;
}

double number_at(const json& j, std::initializer_list<const char*> path) {
  const json* cur = &j;
  for (const char* k : path) {
    if (!cur->is_object() || !cur->contains(k)) return 0.0;
    cur = &(*cur)[k];
  }
  return cur->is_number() ? cur->get<double>() : 0.0;
}

std::string string_at(const json& j, const char* a) {
  return j.is_object() && j.contains(a) && j[a].is_string() ? j[a].get<std::string>() : "";
}

bool reached(const json& rec) { return string_at(rec.value("summary", json::object()), "outcome") == "reached"; }

// A parsed file gives unsigned numbers; records built in memory may hold signed ones.
std::uint64_t seed_of(const json& rec) {
  if (!rec.contains("seed") || !rec["seed"].is_number_integer()) return 0;
  const json& s = rec["seed"];
  return s.is_number_unsigned() ? s.get<std::uint64_t>() : static_cast<std::uint64_t>(std::max<std::int64_t>(0, s.get<std::int64_t>()));
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

std::string cell(const MeanCi& m, int precision) {
  if (m.n == 0) return "—";
  if (!m.has_ci()) return num(m.mean, precision) + " (n=1)";
  return num(m.mean, precision) + " ± " + num(m.half_width, precision);
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::vector<json> sorted_records(const std::vector<json>& records) {
  const std::vector<std::string> keys = param_keys(records);
  std::vector<json> out = records;
  std::stable_sort(out.begin(), out.end(), [&](const json& a, const json& b) {
    const json pa = a.value("params", json::object()), pb = b.value("params", json::object());
    if (params_less(pa, pb, keys)) return true;
    if (params_less(pb, pa, keys)) return false;
    return seed_of(a) < seed_of(b);
  });
  return out;
}

}  // namespace

MergedResults merge_results(const std::vector<std::string>& dirs) {
  MergedResults m;
  std::set<std::string> seen;
  for (const std::string& d : dirs) {
    std::error_code ec;
    const std::string path = fs::is_directory(d, ec) ? (fs::path(d) / "results.jsonl").string() : d;
    if (!fs::is_regular_file(path, ec)) throw SweepIoError(path + ": no results file (is " + d + " a sweep folder?)");
    const ResultsScan s = read_results(path);
    if (s.truncated_tail) m.warnings.push_back(path + ": the last line is incomplete (an interrupted run); ignored");
    for (std::size_t line : s.bad_lines) {
      m.warnings.push_back(path + ":" + std::to_string(line) + ": not a result line; ignored");
    }
    for (const json& r : s.records) {
      if (seen.insert(r["run_id"].get<std::string>()).second) {
        m.records.push_back(r);
      } else {
        ++m.duplicates;
      }
    }
  }
  return m;
}

std::vector<std::string> param_keys(const std::vector<json>& records) {
  std::set<std::string> keys;
  for (const json& r : records) {
    if (!r.contains("params") || !r["params"].is_object()) continue;
    for (auto it = r["params"].begin(); it != r["params"].end(); ++it) keys.insert(it.key());
  }
  return {keys.begin(), keys.end()};
}

std::vector<ReportRow> group_results(const std::vector<json>& records) {
  const std::vector<json> sorted = sorted_records(records);
  std::vector<ReportRow> rows;
  std::vector<std::vector<const json*>> members;
  std::map<std::string, std::size_t> index;  // params dump -> row
  for (const json& r : sorted) {
    const json params = r.value("params", json::object());
    const auto [it, fresh] = index.emplace(params.dump(), rows.size());
    if (fresh) {
      rows.emplace_back();
      rows.back().params = params;
      members.emplace_back();
    }
    members[it->second].push_back(&r);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ReportRow& row = rows[i];
    std::vector<double> f, dist, turns, clear, success, replans, collisions, median, danger, fallbacks, infeasible,
        evaluations;
    for (const json* r : members[i]) {
      const json s = r->value("summary", json::object());
      ++row.runs;
      const bool ok = reached(*r);
      success.push_back(ok ? 1.0 : 0.0);
      if (ok) {
        ++row.reached;
        f.push_back(number_at(s, {"executed", "F"}));
        dist.push_back(number_at(s, {"executed", "distance"}));
        turns.push_back(number_at(s, {"executed", "turns"}));
        clear.push_back(number_at(s, {"executed", "clearance"}));
      }
      replans.push_back(number_at(s, {"replans"}));
      collisions.push_back(number_at(s, {"collisions", "count"}));
      median.push_back(number_at(s, {"planner_wall_ms", "median_ms"}));
      danger.push_back(number_at(s, {"danger_signals"}));
      fallbacks.push_back(number_at(s, {"fallbacks"}));
      infeasible.push_back(number_at(s, {"infeasible_events"}));
      evaluations.push_back(number_at(s, {"evaluations", "total"}));
    }
    row.f = mean_ci95(f);
    row.distance = mean_ci95(dist);
    row.turns = mean_ci95(turns);
    row.clearance = mean_ci95(clear);
    row.success = mean_ci95(success);
    row.replans = mean_ci95(replans);
    row.collisions = mean_ci95(collisions);
    row.median_ms = mean_ci95(median);
    row.danger_replans = mean_ci95(danger);
    row.fallbacks = mean_ci95(fallbacks);
    row.infeasible = mean_ci95(infeasible);
    row.evaluations = mean_ci95(evaluations);
    if (!members[i].empty()) row.planner = string_at(members[i].front()->value("summary", json::object()), "planner");
  }
  return rows;
}

std::string report_csv(const std::vector<json>& records) {
  const std::vector<std::string> keys = param_keys(records);
  // append(), not `"," + text`: GCC 12 gives a -Wrestrict false positive on the latter.
  std::string out = "run_id";
  auto field = [&out](const std::string& text) { out.append(",").append(text); };
  for (const std::string& k : keys) field(csv_field(k));
  out += ",seed,planner,outcome,reached,F,distance,turns,clearance,cells,steps,replans,danger_signals,"
         "collisions,events,median_plan_ms,p95_plan_ms,total_plan_ms,fallbacks,infeasible_events,evaluations,"
         "evaluations_median_per_event\n";
  for (const json& r : sorted_records(records)) {
    const json s = r.value("summary", json::object());
    const json params = r.value("params", json::object());
    out += csv_field(string_at(r, "run_id"));
    for (const std::string& k : keys) field(csv_field(param_text(params, k)));
    field(std::to_string(seed_of(r)));
    field(csv_field(string_at(s, "planner")));
    field(csv_field(string_at(s, "outcome")));
    field(reached(r) ? "1" : "0");
    for (auto path : {std::initializer_list<const char*>{"executed", "F"}, {"executed", "distance"},
                      {"executed", "turns"}, {"executed", "clearance"}, {"executed", "cells"}, {"steps"},
                      {"replans"}, {"danger_signals"}, {"collisions", "count"}, {"events"},
                      {"planner_wall_ms", "median_ms"}, {"planner_wall_ms", "p95_ms"},
                      {"planner_wall_ms", "total_ms"}, {"fallbacks"}, {"infeasible_events"},
                      {"evaluations", "total"}, {"evaluations", "median_per_event"}}) {
      field(shortest_number(number_at(s, path)));
    }
    out += "\n";
  }
  return out;
}

std::string report_markdown(const std::vector<ReportRow>& rows, const std::vector<std::string>& keys) {
  // Built with append(): GCC 12 gives a -Wrestrict false positive on long `" " + a + " | "` chains.
  auto column = [](std::string& line, const std::string& text) { line.append(" ").append(text).append(" |"); };
  std::string out =
      "Means with 95% confidence intervals (Student t, n - 1 degrees of freedom). F, distance, turns and "
      "clearance are over the runs that reached the goal; the rest over all runs. Plan ms: each run's "
      "median planning-event wall time. Danger: danger replans; fallbacks: events answered by an exact fallback "
      "search; infeasible: events answered with the best infeasible antibody; evaluations: affinity evaluations "
      "(all per run).\n\n";
  std::string head = "|", rule = "|";
  for (const std::string& k : keys) {
    column(head, md_escape(k));
    rule.append("---|");
  }
  head.append(" runs | success | F | distance | turns | clearance | replans | danger | collisions | plan ms |"
              " fallbacks | infeasible | evaluations |\n");
  rule.append("---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  out.append(head).append(rule);
  for (const ReportRow& r : rows) {
    std::string line = "|";
    for (const std::string& k : keys) column(line, md_escape(param_text(r.params, k)));
    column(line, std::to_string(r.runs));
    for (const MeanCi* m : {&r.success, &r.f, &r.distance, &r.turns, &r.clearance, &r.replans, &r.danger_replans,
                            &r.collisions}) {
      column(line, cell(*m, 2));
    }
    column(line, cell(r.median_ms, 3));
    for (const MeanCi* m : {&r.fallbacks, &r.infeasible}) column(line, cell(*m, 2));
    column(line, cell(r.evaluations, 0));
    out.append(line).append("\n");
  }
  std::set<std::string> noted;
  for (const ReportRow& r : rows) {
    if (noted.insert(r.planner).second && !planner_note(r.planner).empty()) {
      out.append("\nNote: ").append(planner_note(r.planner)).append(".\n");
    }
  }
  return out;
}

}  // namespace dmiasim
