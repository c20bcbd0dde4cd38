#include "sweep/report.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "core/number_text.h"
#include "planner/factory.h"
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

std::string string_at(const json& j, const char* a) {
  return j.is_object() && j.contains(a) && j[a].is_string() ? j[a].get<std::string>() : "";
}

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

// The key path of a field, its place in RunRecord::values, and whether older summaries may lack it.
struct FieldPath {
  RunField field;
  std::vector<const char*> path;
  bool required;
};

const std::vector<FieldPath>& field_paths() {
  static const std::vector<FieldPath> paths = {
      {RunField::F, {"executed", "F"}, true},
      {RunField::distance, {"executed", "distance"}, true},
      {RunField::turns, {"executed", "turns"}, true},
      {RunField::clearance, {"executed", "clearance"}, true},
      {RunField::cells, {"executed", "cells"}, true},
      {RunField::steps, {"steps"}, true},
      {RunField::replans, {"replans"}, true},
      {RunField::danger_signals, {"danger_signals"}, true},
      {RunField::collisions, {"collisions", "count"}, true},
      {RunField::events, {"events"}, true},
      {RunField::median_plan_ms, {"planner_wall_ms", "median_ms"}, true},
      {RunField::p95_plan_ms, {"planner_wall_ms", "p95_ms"}, true},
      {RunField::total_plan_ms, {"planner_wall_ms", "total_ms"}, true},
      {RunField::fallbacks, {"fallbacks"}, false},
      {RunField::infeasible_events, {"infeasible_events"}, false},
      {RunField::evaluations, {"evaluations", "total"}, false},
      {RunField::evaluations_median_per_event, {"evaluations", "median_per_event"}, false},
      {RunField::collisions_robot, {"collisions", "robot"}, false},
      {RunField::collisions_obstacle, {"collisions", "obstacle"}, false},
      {RunField::wait_steps, {"waits", "steps"}, false},
  };
  return paths;
}

std::string dotted(const std::vector<const char*>& path, std::size_t upto) {
  std::string s = "summary";
  for (std::size_t i = 0; i < upto; ++i) s.append(".").append(path[i]);
  return s;
}

// The line without what legitimately differs between two runs of the same run id (wall time).
json comparable(json line) {
  if (line.is_object() && line.contains("summary") && line["summary"].is_object()) line["summary"].erase("planner_wall_ms");
  return line;
}

// The first key path where a and b differ ("" when they are equal).
std::string first_difference(const json& a, const json& b, const std::string& path) {
  if (a.type() != b.type()) return path.empty() ? "(the whole line)" : path;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string sub = path.empty() ? it.key() : path + "." + it.key();
      if (!b.contains(it.key())) return sub;
      if (std::string d = first_difference(it.value(), b[it.key()], sub); !d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (!a.contains(it.key())) return path.empty() ? it.key() : path + "." + it.key();
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (std::string d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]"); !d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole line)" : path);
}

std::string scenario_sha(const json& r) {
  if (!r.is_object() || !r.contains("summary") || !r["summary"].is_object()) return "";
  const json& s = r["summary"];
  return s.contains("scenario_sha256") && s["scenario_sha256"].is_string() ? s["scenario_sha256"].get<std::string>() : "";
}

// Parses a result line without the effective scenario (summary.scenario, the bulk of a line),
// which the report never reads: the tree built per line stays small.
json parse_without_scenario(std::string_view text) {
  std::string top_key;
  json::parser_callback_t skip = [&top_key](int depth, json::parse_event_t event, json& parsed) {
    if (event != json::parse_event_t::key) return true;
    if (depth == 1) {
      top_key = parsed.get<std::string>();
    } else if (depth == 2 && top_key == "summary" && parsed == "scenario") {
      return false;
    }
    return true;
  };
  return json::parse(text, skip, /*allow_exceptions=*/false);
}

// Builds MergedResults from lines, one call per line; owns the run-id index and the combinations.
class Merger {
 public:
  explicit Merger(MergedResults& m) : m_(m) {}

  // `full_line` re-reads a line in full (with its scenario) for the comparison of duplicates.
  void add(const json& line, std::uint32_t file, std::uint64_t line_no, std::uint64_t offset,
           const std::function<json(std::uint32_t file, std::uint64_t offset)>& full_line) {
    const std::string& path = m_.files[file];
    ParsedRun parsed = parse_run(line);
    if (!parsed.record) {
      skip(path, line_no, parsed.problem);
      return;
    }
    RunRecord& rec = *parsed.record;
    rec.file = file;
    rec.offset = offset;
    rec.line_no = line_no;
    const auto [it, fresh] = by_id_.emplace(rec.run_id, m_.records.size());
    if (!fresh) {
      const RunRecord& first = m_.records[it->second];
      const json a = full_line(first.file, first.offset), b = full_line(file, offset);
      const std::string first_at = m_.files[first.file] + ":" + std::to_string(first.line_no);
      if (scenario_sha(a) != scenario_sha(b)) {
        throw InputError({path, static_cast<int>(line_no), 0}, "summary.scenario_sha256",
                         "run " + rec.run_id + " is also in " + first_at + " but of a different scenario (scenario_sha256 differs)",
                         "report merges sweeps of one scenario: give only the folders of the same scenario");
      }
      const std::string diff = first_difference(comparable(a), comparable(b), "");
      if (!diff.empty()) {
        throw InputError({path, static_cast<int>(line_no), 0}, diff,
                         "run " + rec.run_id + " is also at " + first_at + " with different content",
                         "a run id names one run: remove the stale line, or report the folders apart");
      }
      ++m_.duplicates;
      return;
    }
    const std::string key = parsed.params.dump();
    const auto [cit, new_combination] = combination_.emplace(key, static_cast<std::uint32_t>(m_.combinations.size()));
    if (new_combination) m_.combinations.push_back(std::move(parsed.params));
    rec.combination = cit->second;
    m_.records.push_back(std::move(rec));
  }

  void skip(const std::string& path, std::uint64_t line_no, const std::string& why) {
    ++m_.malformed;
    std::size_t& named = named_per_file_[path];
    if (++named <= kNamedPerFile) {
      m_.warnings.push_back(path + ":" + std::to_string(line_no) + ": not a result line (" + why + "); skipped");
    }
  }

  // After a file: how many more skipped lines it had than were named.
  void end_file(const std::string& path) {
    const std::size_t named = named_per_file_[path];
    if (named > kNamedPerFile) {
      m_.warnings.push_back(path + ": " + std::to_string(named - kNamedPerFile) + " more lines that are not results; skipped");
    }
  }

 private:
  static constexpr std::size_t kNamedPerFile = 10;
  MergedResults& m_;
  std::unordered_map<std::string, std::size_t> by_id_;
  std::unordered_map<std::string, std::uint32_t> combination_;
  std::map<std::string, std::size_t> named_per_file_;
};

// Record indexes sorted like the rows (combination by combination), then by seed, then input order.
std::vector<std::size_t> sorted_order(const MergedResults& m, std::vector<std::size_t>* combination_rank) {
  const std::vector<std::string> keys = param_keys(m);
  std::vector<std::size_t> combos(m.combinations.size());
  for (std::size_t i = 0; i < combos.size(); ++i) combos[i] = i;
  std::stable_sort(combos.begin(), combos.end(), [&](std::size_t a, std::size_t b) {
    return params_less(m.combinations[a], m.combinations[b], keys);
  });
  std::vector<std::size_t> rank(combos.size());
  for (std::size_t r = 0; r < combos.size(); ++r) rank[combos[r]] = r;
  std::vector<std::size_t> order(m.records.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const RunRecord& ra = m.records[a];
    const RunRecord& rb = m.records[b];
    if (rank[ra.combination] != rank[rb.combination]) return rank[ra.combination] < rank[rb.combination];
    return ra.seed < rb.seed;
  });
  if (combination_rank != nullptr) *combination_rank = std::move(rank);
  return order;
}

}  // namespace

ParsedRun parse_run(const json& line) {
  ParsedRun out;
  auto fail = [&out](std::string why) {
    out.problem = std::move(why);
    return out;
  };
  if (!line.is_object()) return fail("not a JSON object");
  if (!line.contains("run_id") || !line["run_id"].is_string() || line["run_id"].get<std::string>().empty()) {
    return fail("run_id is missing or not a string");
  }
  if (!line.contains("params") || !line["params"].is_object()) return fail("params is missing or not an object");
  if (!line.contains("seed") || !line["seed"].is_number_integer() ||
      (!line["seed"].is_number_unsigned() && line["seed"].get<std::int64_t>() < 0)) {
    return fail("seed is missing or not a non-negative integer");
  }
  if (!line.contains("summary") || !line["summary"].is_object()) return fail("summary is missing or not an object");
  const json& s = line["summary"];
  if (!s.contains("outcome") || !s["outcome"].is_string()) return fail("summary.outcome is missing or not a string");
  if (s.contains("planner") && !s["planner"].is_string()) return fail("summary.planner is not a string");
  RunRecord rec;
  rec.run_id = line["run_id"].get<std::string>();
  rec.seed = seed_of(line);
  rec.outcome = s["outcome"].get<std::string>();
  rec.planner = string_at(s, "planner");
  for (const FieldPath& f : field_paths()) {
    const json* cur = &s;
    bool absent = false;
    for (std::size_t i = 0; i < f.path.size(); ++i) {
      if (!cur->is_object()) return fail(dotted(f.path, i) + " is not an object");
      if (!cur->contains(f.path[i])) {
        absent = true;
        if (f.required) return fail(dotted(f.path, i + 1) + " is missing");
        break;
      }
      cur = &(*cur)[f.path[i]];
    }
    if (absent) continue;  // a counter older summaries lack: 0
    if (!cur->is_number()) return fail(dotted(f.path, f.path.size()) + " is not a number");
    rec.values[static_cast<std::size_t>(f.field)] = cur->get<double>();
  }
  out.params = line["params"];
  out.record = std::move(rec);
  return out;
}

MergedResults merge_records(const std::vector<json>& lines) {
  MergedResults m;
  m.files.push_back("<memory>");
  Merger merger(m);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    merger.add(lines[i], 0, i + 1, i, [&lines](std::uint32_t, std::uint64_t at) { return lines[at]; });
  }
  merger.end_file("<memory>");
  return m;
}

MergedResults merge_results(const std::vector<std::string>& dirs) {
  MergedResults m;
  Merger merger(m);
  for (const std::string& d : dirs) {
    std::error_code ec;
    const std::string path = fs::is_directory(d, ec) ? (fs::path(d) / "results.jsonl").string() : d;
    if (!fs::is_regular_file(path, ec)) throw SweepIoError(path + ": no results file (is " + d + " a sweep folder?)");
    const auto file = static_cast<std::uint32_t>(m.files.size());
    m.files.push_back(path);
    auto full_line = [&m](std::uint32_t f, std::uint64_t offset) {
      const std::string text = line_at(m.files[f], offset);
      return json_too_deep(text, kMaxJsonDepth) ? json() : json::parse(text, nullptr, false);
    };
    const bool torn = for_each_line(path, [&](std::uint64_t line_no, std::uint64_t offset, std::string_view text) {
      if (text.empty()) return;
      // nlohmann's parser recurses once per nesting level: a line deeper than any result line is
      // refused before it is parsed (a line nested 60,000 deep would overflow the stack).
      if (json_too_deep(text, kMaxJsonDepth)) {
        merger.skip(path, line_no, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        return;
      }
      const json line = parse_without_scenario(text);
      if (line.is_discarded()) {
        merger.skip(path, line_no, "not valid JSON");
        return;
      }
      merger.add(line, file, line_no, offset, full_line);
    });
    merger.end_file(path);
    if (torn) m.warnings.push_back(path + ": the last line is incomplete (an interrupted run); ignored");
  }
  return m;
}

std::vector<std::string> param_keys(const MergedResults& m) {
  std::set<std::string> keys;
  for (const json& p : m.combinations) {
    for (auto it = p.begin(); it != p.end(); ++it) keys.insert(it.key());
  }
  return {keys.begin(), keys.end()};
}

std::vector<ReportRow> group_results(const MergedResults& m) {
  std::vector<std::size_t> rank;
  const std::vector<std::size_t> order = sorted_order(m, &rank);
  std::vector<ReportRow> rows(m.combinations.size());
  std::vector<std::vector<std::size_t>> members(m.combinations.size());
  for (std::size_t i : order) members[rank[m.records[i].combination]].push_back(i);
  for (std::size_t c = 0; c < m.combinations.size(); ++c) rows[rank[c]].params = m.combinations[c];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ReportRow& row = rows[i];
    std::vector<double> f, dist, turns, clear, success, replans, collisions, median, danger, fallbacks, infeasible,
        evaluations, coll_robot, coll_obstacle, waits;
    for (std::size_t k : members[i]) {
      const RunRecord& r = m.records[k];
      ++row.runs;
      const bool ok = r.reached();
      success.push_back(ok ? 1.0 : 0.0);
      row.f_by_seed.emplace(r.seed, ok ? std::optional<double>(r.at(RunField::F)) : std::nullopt);
      if (ok) {
        ++row.reached;
        f.push_back(r.at(RunField::F));
        dist.push_back(r.at(RunField::distance));
        turns.push_back(r.at(RunField::turns));
        clear.push_back(r.at(RunField::clearance));
      }
      replans.push_back(r.at(RunField::replans));
      collisions.push_back(r.at(RunField::collisions));
      coll_robot.push_back(r.at(RunField::collisions_robot));
      coll_obstacle.push_back(r.at(RunField::collisions_obstacle));
      waits.push_back(r.at(RunField::wait_steps));
      median.push_back(r.at(RunField::median_plan_ms));
      danger.push_back(r.at(RunField::danger_signals));
      fallbacks.push_back(r.at(RunField::fallbacks));
      infeasible.push_back(r.at(RunField::infeasible_events));
      evaluations.push_back(r.at(RunField::evaluations));
    }
    row.f = mean_ci95(f);
    row.distance = mean_ci95(dist);
    row.turns = mean_ci95(turns);
    row.clearance = mean_ci95(clear);
    row.success = mean_ci95(success);
    row.success_ci = wilson_interval(static_cast<int>(row.reached), static_cast<int>(row.runs));
    row.replans = mean_ci95(replans);
    row.collisions = mean_ci95(collisions);
    row.collisions_robot = mean_ci95(coll_robot);
    row.collisions_obstacle = mean_ci95(coll_obstacle);
    row.wait_steps = mean_ci95(waits);
    row.median_ms = mean_ci95(median);
    row.danger_replans = mean_ci95(danger);
    row.fallbacks = mean_ci95(fallbacks);
    row.infeasible = mean_ci95(infeasible);
    row.evaluations = mean_ci95(evaluations);
    if (!members[i].empty()) row.planner = m.records[members[i].front()].planner;
  }
  return rows;
}

void write_report_csv(const MergedResults& m, std::ostream& os) {
  const std::vector<std::string> keys = param_keys(m);
  // append(), not `"," + text`: GCC 12 gives a -Wrestrict false positive on the latter.
  std::string out = "run_id";
  auto field = [&out](const std::string& text) { out.append(",").append(text); };
  for (const std::string& k : keys) field(csv_field(k));
  out += ",seed,planner,outcome,reached,F,distance,turns,clearance,cells,steps,replans,danger_signals,"
         "collisions,events,median_plan_ms,p95_plan_ms,total_plan_ms,fallbacks,infeasible_events,evaluations,"
         "evaluations_median_per_event,collisions_robot,collisions_obstacle,wait_steps\n";
  os << out;
  for (std::size_t i : sorted_order(m, nullptr)) {
    const RunRecord& r = m.records[i];
    const json& params = m.combinations[r.combination];
    out = csv_field(r.run_id);
    for (const std::string& k : keys) field(csv_field(param_text(params, k)));
    field(std::to_string(r.seed));
    field(csv_field(r.planner));
    field(csv_field(r.outcome));
    field(r.reached() ? "1" : "0");
    for (double v : r.values) field(shortest_number(v));
    out += "\n";
    os << out;
  }
}

std::string report_csv(const MergedResults& m) {
  std::ostringstream out;
  write_report_csv(m, out);
  return out.str();
}

std::vector<PairedRow> paired_rows(const std::vector<ReportRow>& rows) {
  auto planner_of = [](const ReportRow& r) {
    return !r.planner.empty() ? r.planner : param_text(r.params, "planner.algorithm");
  };
  auto compatible = [](const ReportRow& a, const ReportRow& b) {
    for (auto it = a.params.begin(); it != a.params.end(); ++it) {
      if (it.key() == "planner.algorithm" || !b.params.contains(it.key())) continue;
      if (param_text(a.params, it.key()) != param_text(b.params, it.key())) return false;
    }
    return true;
  };
  std::vector<PairedRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = i + 1; j < rows.size(); ++j) {
      if (planner_of(rows[i]) == planner_of(rows[j]) || !compatible(rows[i], rows[j])) continue;
      std::vector<std::optional<double>> a, b;
      for (const auto& [seed, f] : rows[i].f_by_seed) {
        const auto other = rows[j].f_by_seed.find(seed);
        if (other == rows[j].f_by_seed.end()) continue;
        a.push_back(f);
        b.push_back(other->second);
      }
      if (a.empty()) continue;
      out.push_back({i, j, compare_paired(a, b)});
    }
  }
  return out;
}

namespace {

std::string row_label(const ReportRow& r) {
  std::string label = !r.planner.empty() ? r.planner : param_text(r.params, "planner.algorithm");
  std::string rest;
  for (auto it = r.params.begin(); it != r.params.end(); ++it) {
    if (it.key() == "planner.algorithm") continue;
    const std::string& k = it.key();
    const std::size_t dot = k.rfind('.');
    rest.append(rest.empty() ? "" : ", ").append(dot == std::string::npos ? k : k.substr(dot + 1)).append("=");
    rest.append(param_text(r.params, k));
  }
  return rest.empty() ? label : label + " (" + rest + ")";
}

std::string p_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 1e-4 ? "%.1e" : "%.4f", p);
  return buf;
}

std::string wilson_cell(const BinomialCi& c) {
  if (c.trials == 0) return "—";
  return num(c.rate, 2) + " [" + num(c.lower, 2) + ", " + num(c.upper, 2) + "]";
}

// Pairs shown in the table at most (a sweep of many combinations would make thousands).
constexpr std::size_t kMaxPairsShown = 200;

std::string paired_markdown(const std::vector<ReportRow>& rows) {
  const std::vector<PairedRow> pairs = paired_rows(rows);
  if (pairs.empty()) return "";
  auto column = [](std::string& line, const std::string& text) { line.append(" ").append(text).append(" |"); };
  std::string out = "\nPaired comparisons of executed F on the same seeds (a − b: negative means a is cheaper). ";
  out.append(paired_t_rule()).append(". ").append(wilcoxon_rule()).append(".\n\n");
  out.append("| a | b | seeds | both reached | only a reached | only b reached | neither | mean F a − b [95% CI] |"
             " paired t p | W+ | W− | Wilcoxon p |\n");
  out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t k = 0; k < pairs.size() && k < kMaxPairsShown; ++k) {
    const PairedRow& p = pairs[k];
    const PairedComparison& c = p.comparison;
    std::string line = "|";
    column(line, md_escape(row_label(rows[p.a])));
    column(line, md_escape(row_label(rows[p.b])));
    for (std::size_t v : {c.n_pairs, c.both_reached, c.only_a_reached, c.only_b_reached, c.neither_reached}) {
      column(line, std::to_string(v));
    }
    if (c.t.n == 0) {
      column(line, "—");
    } else if (c.t.n < 2) {
      column(line, num(c.t.mean_diff, 2) + " (n=1)");
    } else {
      column(line, num(c.t.mean_diff, 2) + " [" + num(c.t.ci95_low, 2) + ", " + num(c.t.ci95_high, 2) + "]");
    }
    column(line, c.t.has_test() ? p_text(c.t.p_two_sided) : "—");
    column(line, c.wilcoxon.has_test() ? num(c.wilcoxon.w_plus, 1) : "—");
    column(line, c.wilcoxon.has_test() ? num(c.wilcoxon.w_minus, 1) : "—");
    column(line, c.wilcoxon.has_test() ? p_text(c.wilcoxon.p_two_sided) + (c.wilcoxon.exact ? " (exact)" : " (normal)") : "—");
    out.append(line).append("\n");
  }
  if (pairs.size() > kMaxPairsShown) {
    out.append("\n").append(std::to_string(pairs.size() - kMaxPairsShown)).append(" more pairs not shown.\n");
  }
  return out;
}

}  // namespace

std::string report_markdown(const std::vector<ReportRow>& rows, const std::vector<std::string>& keys) {
  // Built with append(): GCC 12 gives a -Wrestrict false positive on long `" " + a + " | "` chains.
  auto column = [](std::string& line, const std::string& text) { line.append(" ").append(text).append(" |"); };
  std::string out =
      "Means with 95% confidence intervals (Student t, n - 1 degrees of freedom). F, distance, turns and "
      "clearance are over the runs that reached the goal; the rest over all runs. Plan ms: each run's "
      "median planning-event wall time. Danger: danger replans; fallbacks: events answered by an exact fallback "
      "search; infeasible: events answered with the best infeasible antibody; evaluations: affinity evaluations "
      "(all per run). Success: reached runs / runs with the 95% Wilson score interval [low, high].\n\n";
  std::string head = "|", rule = "|";
  for (const std::string& k : keys) {
    column(head, md_escape(k));
    rule.append("---|");
  }
  head.append(" runs | success | F | distance | turns | clearance | replans | danger | collisions | by robot |"
              " by obstacle | wait steps | plan ms | fallbacks | infeasible | evaluations |\n");
  rule.append("---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  out.append(head).append(rule);
  for (const ReportRow& r : rows) {
    std::string line = "|";
    for (const std::string& k : keys) column(line, md_escape(param_text(r.params, k)));
    column(line, std::to_string(r.runs));
    column(line, wilson_cell(r.success_ci));
    for (const MeanCi* m : {&r.f, &r.distance, &r.turns, &r.clearance, &r.replans, &r.danger_replans,
                            &r.collisions, &r.collisions_robot, &r.collisions_obstacle, &r.wait_steps}) {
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
  out.append(paired_markdown(rows));
  return out;
}

}  // namespace dmiasim
