#include "study/compare_report.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "lattice/lattice.h"
#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/factory.h"
#include "sim/outputs.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace fs = std::filesystem;

namespace {

std::string fmt(const std::optional<double>& v, int decimals) {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

std::string fmt(double v, int decimals) { return fmt(std::optional<double>(v), decimals); }

/// A p-value: 4 significant digits, scientific below 0.001.
std::string fmt_p(double p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, p < 1e-3 ? "%.2e" : "%.4f", p);
  return buf;
}

nlohmann::json opt_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

struct Column {
  const char* title;
  std::string (*cell)(const CompareRow&);
};

std::string ci_cell(const MeanCi& m, int decimals) {
  if (m.n == 0) return "-";
  if (!m.has_ci()) return "n=1";
  return fmt(m.half_width, decimals);
}

std::string ratio_of(int k, int n) { return std::to_string(k) + "/" + std::to_string(n); }

/// The outcomes every outcome table shows, in this order, then any other the runs had.
const std::vector<std::string>& standard_outcomes() {
  static const std::vector<std::string> o = {"reached", "timeout", "infeasible", "no_path"};
  return o;
}

std::vector<std::string> outcome_names(const CompareResult& res) {
  std::vector<std::string> names = standard_outcomes();
  for (const CompareRow& r : res.rows) {
    for (const auto& [name, count] : r.outcomes) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  return names;
}

int outcome_count(const CompareRow& r, const std::string& name) {
  const auto it = r.outcomes.find(name);
  return it == r.outcomes.end() ? 0 : it->second;
}

const std::vector<Column>& columns() {
  static const std::vector<Column> cols = {
      {"reached", [](const CompareRow& r) { return ratio_of(r.reached, r.runs); }},
      {"success", [](const CompareRow& r) { return fmt(r.success, 2); }},
      {"95% Wilson", [](const CompareRow& r) {
         return r.runs == 0 ? std::string("-") : fmt(r.success_ci.lower, 2) + "-" + fmt(r.success_ci.upper, 2);
       }},
      {"F (reached)", [](const CompareRow& r) { return fmt(r.f, 2); }},
      {"F 95% ±", [](const CompareRow& r) { return ci_cell(r.f_ci, 2); }},
      {"distance", [](const CompareRow& r) { return fmt(r.distance, 2); }},
      {"turns", [](const CompareRow& r) { return fmt(r.turns, 2); }},
      {"clearance", [](const CompareRow& r) { return fmt(r.clearance, 2); }},
      {"wait steps", [](const CompareRow& r) { return fmt(r.wait_steps, 2); }},
      {"held", [](const CompareRow& r) { return fmt(r.held_steps, 2); }},
      {"collisions", [](const CompareRow& r) { return fmt(r.collisions, 2); }},
      {"by robot", [](const CompareRow& r) { return fmt(r.collisions_robot, 2); }},
      {"by obstacle", [](const CompareRow& r) { return fmt(r.collisions_obstacle, 2); }},
      {"replans", [](const CompareRow& r) { return fmt(r.replans, 2); }},
      {"danger", [](const CompareRow& r) { return fmt(r.danger_replans, 2); }},
      {"median ms", [](const CompareRow& r) { return fmt(r.median_ms, 3); }},
      {"p95 ms", [](const CompareRow& r) { return fmt(r.p95_ms, 3); }},
      {"evals/event", [](const CompareRow& r) { return fmt(r.evaluations_median, 0); }},
      {"floored", [](const CompareRow& r) { return std::to_string(r.floored_events); }},
      {"F/F* mean", [](const CompareRow& r) { return fmt(r.ratio_mean, 4); }},
      {"F/F* median", [](const CompareRow& r) { return fmt(r.ratio_median, 4); }},
      {"fallbacks", [](const CompareRow& r) { return std::to_string(r.global_fallbacks); }},
      {"infeasible", [](const CompareRow& r) { return std::to_string(r.infeasible_events); }},
  };
  return cols;
}

/// What each table's numbers are over: printed under the tables and in compare.md.
const char* kMainLegend =
    "n = runs (one per planner and seed). reached: runs that reached the goal / runs; success with its 95% Wilson "
    "interval. F (reached), F 95% ±, distance, turns, clearance: the executed path, mean over the reached runs only "
    "(n = reached; interval Student t, n - 1 dof). Per run, mean over all runs: wait steps (the robot did not move), "
    "held (of those, held for lack of a drivable path: no path or an infeasible plan), collisions, replans, danger "
    "(danger replans). Over all planning events: median/p95 ms, evals/event (median affinity evaluations), F/F*. "
    "Event counts: fallbacks (an exact fallback search answered), infeasible (the best infeasible antibody: the robot "
    "held), floored (equal budgets: the floor raised the event's budget).";
const char* kOutcomeLegend =
    "n = runs. Outcomes as the simulation names them: infeasible: the step limit was reached while the planner's "
    "last answer was an infeasible antibody although a path existed; timeout: the step limit was reached while the "
    "last plan had a path; no_path: the run ended on a plan without a path; others (planner_error, error) as they "
    "come.";
const char* kPhaseLegend =
    "n/of: first plan = runs whose first event returned a path / runs; replans = replan events with a path / replan "
    "events; executed = reached runs / runs. Means over the n paths.";
const char* kPairLegend =
    "Per pair of planners on the seeds both finished (n = seeds): d = F(a) - F(b) of executed F, negative: a better. "
    "t: over the seeds both reached (n = both). Wilcoxon: over every seed, an unreached run ranked worse than every "
    "reached one, two unreached runs tied (a zero, dropped); a only / b only / neither: seeds where only that side "
    "reached, or neither. p-values two-sided; Wilcoxon exact up to 50 ranked seeds, else normal with tie and "
    "continuity corrections.";

/// `text` broken into lines of at most `width` characters at spaces, each ending in a newline.
std::string wrapped(const std::string& text, std::size_t width = 100) {
  std::string out, line;
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!line.empty() && line.size() + 1 + w.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) out += line + "\n";
  return out;
}

/// Table 1 by phase: one line per planner and phase.
struct PhaseLine {
  std::string planner, phase;
  const PhaseStats* stats;
};

std::vector<PhaseLine> phase_lines(const CompareResult& res) {
  std::vector<PhaseLine> out;
  for (const CompareRow& r : res.rows) {
    out.push_back({r.planner, "first plan", &r.first});
    out.push_back({r.planner, "replans", &r.replan});
    out.push_back({r.planner, "executed", &r.executed});
  }
  return out;
}

const std::vector<std::string>& phase_titles() {
  static const std::vector<std::string> t = {"planner", "phase", "n/of", "distance", "turns", "clearance",
                                             "F", "F 95% ±", "F/F* mean", "F/F* median"};
  return t;
}

std::vector<std::string> phase_cells(const PhaseLine& l) {
  const PhaseStats& p = *l.stats;
  return {l.planner, l.phase, ratio_of(p.n, p.of), fmt(p.distance, 2), fmt(p.turns, 2), fmt(p.clearance, 2),
          fmt(p.f, 2), ci_cell(p.f_ci, 2), fmt(p.ratio_mean, 4), fmt(p.ratio_median, 4)};
}

std::vector<std::string> outcome_titles(const CompareResult& res) {
  std::vector<std::string> t = {"planner", "runs"};
  for (const std::string& o : outcome_names(res)) t.push_back(o);
  return t;
}

std::vector<std::vector<std::string>> outcome_lines(const CompareResult& res) {
  std::vector<std::vector<std::string>> out;
  const std::vector<std::string> names = outcome_names(res);
  for (const CompareRow& r : res.rows) {
    std::vector<std::string> line = {r.planner, std::to_string(r.runs)};
    for (const std::string& o : names) line.push_back(std::to_string(outcome_count(r, o)));
    out.push_back(line);
  }
  return out;
}

const std::vector<std::string>& pair_titles() {
  static const std::vector<std::string> t = {"a", "b", "seeds", "both", "a only", "b only", "neither", "mean d",
                                             "d 95% CI", "t", "p (t)", "W+", "W-", "p (Wilcoxon)"};
  return t;
}

std::vector<std::vector<std::string>> pair_lines(const CompareResult& res) {
  std::vector<std::vector<std::string>> out;
  for (const ComparePair& p : res.pairs) {
    const PairedComparison& c = p.stats;
    const PairedT& t = c.t;
    const Wilcoxon& w = c.wilcoxon;
    out.push_back({p.a, p.b, std::to_string(c.n_pairs), std::to_string(c.both_reached),
                   std::to_string(c.only_a_reached), std::to_string(c.only_b_reached),
                   std::to_string(c.neither_reached), t.n > 0 ? fmt(t.mean_diff, 2) : "-",
                   t.n >= 2 ? fmt(t.ci95_low, 2) + " to " + fmt(t.ci95_high, 2) : "-",
                   t.has_test() ? fmt(t.t, 3) : "-", t.has_test() ? fmt_p(t.p_two_sided) : "-",
                   w.has_test() ? fmt(w.w_plus, 1) : "-", w.has_test() ? fmt(w.w_minus, 1) : "-",
                   w.has_test() ? fmt_p(w.p_two_sided) + (w.exact ? " exact" : " normal") : "-"});
  }
  return out;
}

/// Fixed-width text: the first `left_columns` columns left-aligned, the rest right.
std::string aligned(const std::vector<std::vector<std::string>>& cells, std::size_t left_columns) {
  std::vector<std::size_t> width(cells.front().size(), 0);
  // Column widths in characters: "±" is two bytes in UTF-8 and one character on screen.
  const auto chars = [](const std::string& v) {
    std::size_t n = 0;
    for (unsigned char ch : v) n += (ch & 0xc0u) != 0x80u ? 1 : 0;
    return n;
  };
  for (const auto& line : cells) {
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], chars(line[i]));
  }
  std::ostringstream s;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    for (std::size_t i = 0; i < cells[k].size(); ++i) {
      const std::string& v = cells[k][i];
      const std::string pad(width[i] - chars(v), ' ');
      s << (i == 0 ? "" : "  ") << (i < left_columns ? v + pad : pad + v);
    }
    s << '\n';
    if (k == 0) {
      std::size_t total = 0;
      for (std::size_t w : width) total += w + 2;
      s << std::string(total - 2, '-') << '\n';
    }
  }
  return s.str();
}

/// A Markdown table: the first `left_columns` columns left-aligned.
std::string markdown_table(const std::vector<std::string>& titles, const std::vector<std::vector<std::string>>& lines,
                           std::size_t left_columns) {
  std::ostringstream s;
  s << '|';
  for (const std::string& t : titles) s << ' ' << t << " |";
  s << "\n|";
  for (std::size_t i = 0; i < titles.size(); ++i) s << (i < left_columns ? "---|" : "---:|");
  s << '\n';
  for (const auto& line : lines) {
    s << '|';
    for (const std::string& c : line) s << ' ' << c << " |";
    s << '\n';
  }
  return s.str();
}

std::string notes(const CompareResult& res, const char* prefix) {
  std::string out;
  for (const CompareRow& r : res.rows) {
    const std::string n = planner_note(r.planner);
    if (!n.empty()) out.append(prefix).append("note: ").append(n).append("\n");
  }
  return out;
}

std::string budget_text(const CompareResult& res) {
  const CompareOptions& o = res.options;
  if (o.equal_evaluations) {
    return "equal evaluations " + std::string(to_string(o.evaluation_axis)) + " for ais (floor " +
           std::to_string(res.evaluation_floor) + " evaluations)";
  }
  if (o.equal_time) return "equal time for ais (floor " + shortest_number(kTimeFloorMs) + " ms)";
  return "";
}

/// The budget rule in one sentence, for compare.json and compare.md.
std::string budget_rule(const CompareResult& res) {
  const CompareOptions& o = res.options;
  const std::string keep =
      "; ais keeps its own stopping rule (planner.ais.stall_generations g*, max_generations) and widening rule "
      "(planner.ais.widen), as dmia keeps planner.dmia's: the budget is a ceiling, not a target";
  if (o.equal_evaluations && o.evaluation_axis == EvaluationAxis::PerRun) {
    return "ais's run may use at most the affinity evaluations dmia used over its run on the same seed, as a pool: "
           "each event's termination.max_evaluations is what is left of the pool, and what the event used is taken "
           "off; no event gets less than the floor of " + std::to_string(res.evaluation_floor) +
           " (planner.ais.clones + 1: P^M once and one per clone of a generation), so once the pool is used up "
           "every event gets the floor (counted as floored, its use beyond the pool as pool_overdraft)" + keep;
  }
  if (o.equal_evaluations) {
    return "ais at event i gets termination.max_evaluations = the affinity evaluations dmia used at event i of the "
           "same seed (beyond dmia's count: dmia's median, rounded), never less than the floor of " +
           std::to_string(res.evaluation_floor) +
           " (planner.ais.clones + 1: P^M once and one per clone of a generation; counted as floored)" + keep;
  }
  if (o.equal_time) {
    return "ais at event i gets termination.budget_ms = the wall time dmia used at event i of the same seed "
           "(beyond: dmia's median), never less than " + shortest_number(kTimeFloorMs) + " ms (counted as floored)" +
           keep;
  }
  return "";
}

std::string seeds_text(const std::vector<std::uint64_t>& seeds) {
  // Compact: runs of consecutive seeds as a-b.
  std::string s;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(seeds[i]);
    if (j > i) {
      s += '-';  // two appends: GCC 12 warns (-Wrestrict, falsely) on "-" + std::string
      s += std::to_string(seeds[j]);
    }
    i = j + 1;
  }
  return s;
}

std::string partial_text(const CompareResult& res) {
  return "PARTIAL: interrupted, " + std::to_string(res.runs.size()) + " of " + std::to_string(res.planned_runs) +
         " runs finished; the tables hold only those";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
}

}  // namespace

namespace {

nlohmann::json phase_json(const PhaseStats& p) {
  nlohmann::json j;
  j["n"] = p.n;
  j["of"] = p.of;
  j["distance"] = opt_json(p.distance);
  j["turns"] = opt_json(p.turns);
  j["clearance"] = opt_json(p.clearance);
  j["f"] = opt_json(p.f);
  j["f_ci95_half_width"] = p.f_ci.has_ci() ? nlohmann::json(p.f_ci.half_width) : nlohmann::json(nullptr);
  j["ratio_events"] = p.ratio_events;
  j["ratio_mean"] = opt_json(p.ratio_mean);
  j["ratio_median"] = opt_json(p.ratio_median);
  return j;
}

std::string csv_opt(const std::optional<double>& v) { return v ? shortest_number(*v) : std::string(); }
std::string csv_ci(const MeanCi& m) { return m.has_ci() ? shortest_number(m.half_width) : std::string(); }

nlohmann::json pair_json(const ComparePair& p) {
  const PairedComparison& c = p.stats;
  nlohmann::json j;
  j["a"] = p.a;
  j["b"] = p.b;
  j["seeds"] = p.seeds;
  j["n_pairs"] = c.n_pairs;
  j["both_reached"] = c.both_reached;
  j["only_a_reached"] = c.only_a_reached;
  j["only_b_reached"] = c.only_b_reached;
  j["neither_reached"] = c.neither_reached;
  j["pairs_with_unreached"] = c.with_unreached();
  const PairedT& t = c.t;
  nlohmann::json tj;
  tj["n"] = t.n;
  tj["mean_diff"] = t.n > 0 ? nlohmann::json(t.mean_diff) : nlohmann::json(nullptr);
  tj["sd_diff"] = t.n >= 2 ? nlohmann::json(t.sd_diff) : nlohmann::json(nullptr);
  tj["ci95"] = t.n >= 2 ? nlohmann::json::array({t.ci95_low, t.ci95_high}) : nlohmann::json(nullptr);
  tj["df"] = t.has_test() ? nlohmann::json(t.df) : nlohmann::json(nullptr);
  tj["t"] = t.has_test() ? nlohmann::json(t.t) : nlohmann::json(nullptr);
  tj["p_two_sided"] = t.has_test() ? nlohmann::json(t.p_two_sided) : nlohmann::json(nullptr);
  j["paired_t"] = tj;
  const Wilcoxon& w = c.wilcoxon;
  nlohmann::json wj;
  wj["n_pairs"] = w.n_pairs;
  wj["zeros"] = w.zeros;
  wj["n_ranked"] = w.n_ranked;
  wj["w_plus"] = w.w_plus;
  wj["w_minus"] = w.w_minus;
  wj["ties"] = w.ties;
  wj["method"] = !w.has_test() ? "none" : w.exact ? "exact" : "normal";
  wj["z"] = w.has_test() && !w.exact ? nlohmann::json(w.z) : nlohmann::json(nullptr);
  wj["p_two_sided"] = w.has_test() ? nlohmann::json(w.p_two_sided) : nlohmann::json(nullptr);
  j["wilcoxon"] = wj;
  return j;
}

}  // namespace

nlohmann::json compare_json(const CompareResult& res) {
  nlohmann::json j;
  j["scenario"] = res.scenario_name;
  j["partial"] = res.partial;
  j["planned_runs"] = res.planned_runs;
  j["finished_runs"] = res.runs.size();
  nlohmann::json settings;
  settings["scenario_file"] = res.scenario_file;
  settings["planners"] = res.options.planners;
  settings["seeds"] = res.options.seeds;
  settings["seeds_text"] = seeds_text(res.options.seeds);
  settings["equal_time"] = res.options.equal_time;
  settings["equal_evaluations"] = res.options.equal_evaluations;
  settings["evaluation_axis"] =
      res.options.equal_evaluations ? nlohmann::json(std::string(to_string(res.options.evaluation_axis))) : nlohmann::json(nullptr);
  settings["evaluation_floor"] = res.options.equal_evaluations ? nlohmann::json(res.evaluation_floor) : nlohmann::json(nullptr);
  settings["time_floor_ms"] = res.options.equal_time ? nlohmann::json(kTimeFloorMs) : nlohmann::json(nullptr);
  nlohmann::json sets = nlohmann::json::array();
  for (const auto& [k, v] : res.options.sets) sets.push_back(k + "=" + v);
  settings["sets"] = sets;
  settings["means"] = "distance, turns, clearance, F over the runs that reached the goal (n = reached); the rest over all runs (n = runs)";
  settings["n"] = nlohmann::json{{"rows", kMainLegend}, {"outcomes", kOutcomeLegend}, {"phases", kPhaseLegend},
                                 {"pairs", kPairLegend}};
  settings["ci"] = "f_ci95_half_width: 95% confidence interval of mean F, Student t with n - 1 degrees of freedom";
  settings["success_ci"] = wilson_rule();
  settings["paired_t"] = paired_t_rule();
  settings["wilcoxon"] = wilcoxon_rule();
  settings["ratio"] = "F/F* per planning event: F of the returned path, F* = plan_exact() on the lattice the planner saw";
  settings["phases"] = "first: each run's first plan; replans: every later event; executed: the driven trajectory";
  settings["held_steps"] = "steps the robot held for lack of a drivable path (no path, or an infeasible plan)";
  if (res.options.equal_time) settings["equal_time_rule"] = budget_rule(res);
  if (res.options.equal_evaluations) settings["equal_evaluations_rule"] = budget_rule(res);
  nlohmann::json notes_json = nlohmann::json::object();
  for (const CompareRow& r : res.rows) {
    if (const std::string n = planner_note(r.planner); !n.empty()) notes_json[r.planner] = n;
  }
  settings["notes"] = notes_json;
  j["settings"] = settings;
  nlohmann::json rows = nlohmann::json::object();
  for (const CompareRow& r : res.rows) {
    nlohmann::json row;
    row["runs"] = r.runs;
    row["reached"] = r.reached;
    row["success"] = r.success;
    row["success_ci95"] = {{"method", "wilson"}, {"lower", r.success_ci.lower}, {"upper", r.success_ci.upper}};
    nlohmann::json outcomes = nlohmann::json::object();
    for (const std::string& o : standard_outcomes()) outcomes[o] = 0;
    for (const auto& [name, count] : r.outcomes) outcomes[name] = count;
    row["outcomes"] = outcomes;
    row["distance"] = opt_json(r.distance);
    row["turns"] = opt_json(r.turns);
    row["clearance"] = opt_json(r.clearance);
    row["f"] = opt_json(r.f);
    row["f_n"] = r.executed.n;
    row["f_ci95_half_width"] = r.f_ci.has_ci() ? nlohmann::json(r.f_ci.half_width) : nlohmann::json(nullptr);
    row["collisions"] = r.collisions;
    row["collisions_robot"] = r.collisions_robot;
    row["collisions_obstacle"] = r.collisions_obstacle;
    row["wait_steps"] = r.wait_steps;
    row["held_steps"] = r.held_steps;
    row["replans"] = r.replans;
    row["danger_replans"] = r.danger_replans;
    row["events"] = r.events;
    row["median_ms"] = r.median_ms;
    row["p95_ms"] = r.p95_ms;
    row["evaluations"] = r.evaluations;
    row["evaluations_median"] = r.evaluations_median;
    row["ratio_events"] = r.ratio_events;
    row["events_without_path"] = r.events_without_path;
    row["global_fallbacks"] = r.global_fallbacks;
    row["infeasible_events"] = r.infeasible_events;
    row["floored_events"] = r.floored_events;
    row["pool_overdraft"] = r.pool_overdraft;
    row["ratio_mean"] = opt_json(r.ratio_mean);
    row["ratio_median"] = opt_json(r.ratio_median);
    row["phases"] = {{"first", phase_json(r.first)}, {"replans", phase_json(r.replan)}, {"executed", phase_json(r.executed)}};
    rows[r.planner] = row;
  }
  j["rows"] = rows;
  nlohmann::json pairs = nlohmann::json::array();
  for (const ComparePair& p : res.pairs) pairs.push_back(pair_json(p));
  j["pairs"] = pairs;
  nlohmann::json runs = nlohmann::json::array();
  for (const CompareRun& r : res.runs) {
    nlohmann::json x;
    x["planner"] = r.planner;
    x["seed"] = r.seed;
    x["outcome"] = r.outcome;
    if (!r.error.empty()) x["error"] = r.error;
    x["steps"] = r.steps;
    x["distance"] = r.executed.distance;
    x["turns"] = r.executed.turns;
    x["clearance"] = r.executed.clearance;
    if (r.executed.banded) x["clearance_band"] = r.executed.band;  // B's inflation-band share
    x["f"] = r.executed.total;
    x["collisions"] = r.collisions;
    x["collisions_robot"] = r.collisions_robot;
    x["collisions_obstacle"] = r.collisions_obstacle;
    x["wait_steps"] = r.wait_steps;
    x["held_steps"] = r.held_steps;
    x["replans"] = r.replans;
    x["danger_signals"] = r.danger_signals;
    x["events"] = r.events.size();
    x["moved_steps"] = r.moved_steps;
    double total_ms = 0.0;
    long fallbacks = 0, infeasible = 0, evaluations = 0, floored = 0;
    nlohmann::json ratios = nlohmann::json::array(), walls = nlohmann::json::array(),
                   budgets = nlohmann::json::array(), fallback_flags = nlohmann::json::array(),
                   evals = nlohmann::json::array(), eval_budgets = nlohmann::json::array(),
                   statuses = nlohmann::json::array(), triggers = nlohmann::json::array(),
                   event_f = nlohmann::json::array(), floored_flags = nlohmann::json::array(),
                   pool_before = nlohmann::json::array(), radii = nlohmann::json::array(),
                   generations = nlohmann::json::array();
    for (const CompareEvent& e : r.events) {
      total_ms += e.wall_ms;
      fallbacks += e.global_fallback ? 1 : 0;
      infeasible += e.infeasible ? 1 : 0;
      floored += e.budget_floored ? 1 : 0;
      evaluations += e.evaluations;
      ratios.push_back(opt_json(e.ratio()));
      walls.push_back(e.wall_ms);
      budgets.push_back(std::isfinite(e.budget_ms) ? nlohmann::json(e.budget_ms) : nlohmann::json(nullptr));
      fallback_flags.push_back(e.global_fallback);
      evals.push_back(e.evaluations);
      eval_budgets.push_back(e.evaluation_budget ? nlohmann::json(*e.evaluation_budget) : nlohmann::json(nullptr));
      floored_flags.push_back(e.budget_floored);
      pool_before.push_back(e.pool_before ? nlohmann::json(*e.pool_before) : nlohmann::json(nullptr));
      radii.push_back(e.radius_used);
      generations.push_back(e.generations);
      statuses.push_back(e.status);
      triggers.push_back(e.trigger);
      event_f.push_back(e.has_path ? nlohmann::json(e.f) : nlohmann::json(nullptr));
    }
    x["wall_total_ms"] = total_ms;
    x["fallbacks"] = fallbacks;
    x["infeasible_events"] = infeasible;
    x["floored_events"] = floored;
    x["evaluations"] = evaluations;
    x["evaluation_pool"] = r.evaluation_pool ? nlohmann::json(*r.evaluation_pool) : nlohmann::json(nullptr);
    x["pool_overdraft"] = r.pool_overdraft;
    x["event_ratios"] = ratios;
    x["event_f"] = event_f;
    x["event_wall_ms"] = walls;
    x["event_budget_ms"] = budgets;
    x["event_global_fallback"] = fallback_flags;
    x["event_evaluations"] = evals;
    x["event_evaluation_budget"] = eval_budgets;
    x["event_budget_floored"] = floored_flags;
    x["event_pool_before"] = pool_before;
    x["event_radius"] = radii;
    x["event_generations"] = generations;
    x["event_status"] = statuses;
    x["event_trigger"] = triggers;
    runs.push_back(x);
  }
  j["runs"] = runs;
  return j;
}

std::string compare_csv(const CompareResult& res) {
  std::ostringstream s;
  s << "planner,runs,reached,success,distance,turns,clearance,f,f_ci95_half_width,collisions,replans,"
       "danger_replans,events,median_ms,p95_ms,evaluations,evaluations_median,ratio_events,ratio_mean,"
       "ratio_median,global_fallbacks,infeasible_events,hybrid,collisions_robot,collisions_obstacle,wait_steps,"
       "held_steps,success_ci95_lower,success_ci95_upper,floored_events,pool_overdraft";
  const std::vector<std::string> names = outcome_names(res);
  for (const std::string& o : names) s << ",outcome_" << o;
  s << '\n';
  const auto n = [](double v) { return shortest_number(v); };
  for (const CompareRow& r : res.rows) {
    s << r.planner << ',' << r.runs << ',' << r.reached << ',' << n(r.success) << ',' << csv_opt(r.distance) << ','
      << csv_opt(r.turns) << ',' << csv_opt(r.clearance) << ',' << csv_opt(r.f) << ',' << csv_ci(r.f_ci) << ','
      << n(r.collisions) << ',' << n(r.replans) << ',' << n(r.danger_replans) << ',' << r.events << ','
      << n(r.median_ms) << ',' << n(r.p95_ms) << ',' << r.evaluations << ',' << n(r.evaluations_median) << ','
      << r.ratio_events << ',' << csv_opt(r.ratio_mean) << ',' << csv_opt(r.ratio_median) << ','
      << r.global_fallbacks << ',' << r.infeasible_events << ',' << (planner_note(r.planner).empty() ? 0 : 1) << ','
      << n(r.collisions_robot) << ',' << n(r.collisions_obstacle) << ',' << n(r.wait_steps) << ','
      << n(r.held_steps) << ',' << n(r.success_ci.lower) << ',' << n(r.success_ci.upper) << ',' << r.floored_events
      << ',' << r.pool_overdraft;
    for (const std::string& o : names) s << ',' << outcome_count(r, o);
    s << '\n';
  }
  return s.str();
}

std::string compare_phases_csv(const CompareResult& res) {
  std::ostringstream s;
  s << "planner,phase,n,of,distance,turns,clearance,f,f_ci95_half_width,ratio_events,ratio_mean,ratio_median\n";
  for (const PhaseLine& l : phase_lines(res)) {
    const PhaseStats& p = *l.stats;
    std::string phase = l.phase == "first plan" ? "first" : l.phase;
    s << l.planner << ',' << phase << ',' << p.n << ',' << p.of << ',' << csv_opt(p.distance) << ','
      << csv_opt(p.turns) << ',' << csv_opt(p.clearance) << ',' << csv_opt(p.f) << ',' << csv_ci(p.f_ci) << ','
      << p.ratio_events << ',' << csv_opt(p.ratio_mean) << ',' << csv_opt(p.ratio_median) << '\n';
  }
  return s.str();
}

std::string compare_pairs_csv(const CompareResult& res) {
  std::ostringstream s;
  s << "a,b,n_pairs,both_reached,only_a_reached,only_b_reached,neither_reached,mean_diff,ci95_low,ci95_high,t,df,"
       "p_t,wilcoxon_n_ranked,wilcoxon_zeros,w_plus,w_minus,wilcoxon_method,p_wilcoxon\n";
  const auto n = [](double v) { return shortest_number(v); };
  for (const ComparePair& p : res.pairs) {
    const PairedComparison& c = p.stats;
    const PairedT& t = c.t;
    const Wilcoxon& w = c.wilcoxon;
    s << p.a << ',' << p.b << ',' << c.n_pairs << ',' << c.both_reached << ',' << c.only_a_reached << ','
      << c.only_b_reached << ',' << c.neither_reached << ',' << (t.n > 0 ? n(t.mean_diff) : "") << ','
      << (t.n >= 2 ? n(t.ci95_low) : "") << ',' << (t.n >= 2 ? n(t.ci95_high) : "") << ','
      << (t.has_test() ? n(t.t) : "") << ',' << (t.has_test() ? n(t.df) : "") << ','
      << (t.has_test() ? n(t.p_two_sided) : "") << ',' << w.n_ranked << ',' << w.zeros << ',' << n(w.w_plus) << ','
      << n(w.w_minus) << ',' << (!w.has_test() ? "none" : w.exact ? "exact" : "normal") << ','
      << (w.has_test() ? n(w.p_two_sided) : "") << '\n';
  }
  return s.str();
}

std::string compare_markdown(const CompareResult& res) {
  std::ostringstream s;
  s << "# compare: " << res.scenario_name << "\n\n";
  if (res.partial) s << "**" << partial_text(res) << ".**\n\n";
  s << "- scenario: `" << res.scenario_file << "`\n";
  s << "- seeds: " << seeds_text(res.options.seeds) << " (" << res.options.seeds.size() << ")\n";
  s << "- equal time: " << (res.options.equal_time ? "yes: " + budget_rule(res) : "no") << "\n";
  s << "- equal evaluations: "
    << (res.options.equal_evaluations ? std::string(to_string(res.options.evaluation_axis)) + ": " + budget_rule(res)
                                      : "no")
    << "\n";
  for (const auto& [k, v] : res.options.sets) s << "- set: `" << k << "=" << v << "`\n";
  s << "- " << kMainLegend << "\n";
  s << notes(res, "- ");
  std::vector<std::string> titles = {"planner"};
  for (const Column& c : columns()) titles.emplace_back(c.title);
  std::vector<std::vector<std::string>> lines;
  for (const CompareRow& r : res.rows) {
    std::vector<std::string> line = {r.planner};
    for (const Column& c : columns()) line.push_back(c.cell(r));
    lines.push_back(line);
  }
  s << '\n' << markdown_table(titles, lines, 1);
  s << "\n## Outcomes\n\n" << kOutcomeLegend << "\n\n" << markdown_table(outcome_titles(res), outcome_lines(res), 1);
  std::vector<std::vector<std::string>> phases;
  for (const PhaseLine& l : phase_lines(res)) phases.push_back(phase_cells(l));
  s << "\n## Table 1 by phase\n\n" << kPhaseLegend << "\n\n" << markdown_table(phase_titles(), phases, 2);
  if (!res.pairs.empty()) {
    s << "\n## Paired statistics of executed F\n\n" << kPairLegend << "\n\n"
      << markdown_table(pair_titles(), pair_lines(res), 2);
  }
  return s.str();
}

std::string compare_table(const CompareResult& res) {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head = {"planner"};
  for (const Column& c : columns()) head.emplace_back(c.title);
  cells.push_back(head);
  for (const CompareRow& r : res.rows) {
    std::vector<std::string> line = {r.planner};
    for (const Column& c : columns()) line.push_back(c.cell(r));
    cells.push_back(line);
  }
  std::ostringstream s;
  const std::string budget = budget_text(res);
  if (res.partial) s << partial_text(res) << "\n";
  s << res.scenario_name << ": " << res.options.seeds.size() << " seeds (" << seeds_text(res.options.seeds) << ")"
    << (budget.empty() ? "" : ", " + budget) << "\n";
  s << aligned(cells, 1);
  s << wrapped(kMainLegend);
  s << notes(res, "");
  std::vector<std::vector<std::string>> outcomes = {outcome_titles(res)};
  for (auto& l : outcome_lines(res)) outcomes.push_back(l);
  s << "\nOutcomes\n" << aligned(outcomes, 1) << wrapped(kOutcomeLegend);
  std::vector<std::vector<std::string>> phases = {phase_titles()};
  for (const PhaseLine& l : phase_lines(res)) phases.push_back(phase_cells(l));
  s << "\nTable 1 by phase\n" << aligned(phases, 2) << wrapped(kPhaseLegend);
  if (!res.pairs.empty()) {
    std::vector<std::vector<std::string>> pairs = {pair_titles()};
    for (auto& l : pair_lines(res)) pairs.push_back(l);
    s << "\nPaired statistics of executed F\n" << aligned(pairs, 2) << wrapped(kPairLegend);
  }
  return s.str();
}

std::string default_compare_dir(const std::string& scenario_name) { return "out/compare-" + name_slug(scenario_name); }

CompareOutput::CompareOutput(const std::string& dir, bool force)
    : dir_(checked_output_dir(dir, force, "compare.json")), force_(force) {
  // The folder rules of sim/outputs.h: a file is never replaced, a folder only with force and
  // only if it holds an earlier compare.json; nothing beside it is removed. The parent folders
  // are made now and the temporary folder is written to once, so an unwritable destination
  // fails here, before the first run.
  std::error_code ec;
  const fs::path parent = fs::path(dir_).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw OutputError("cannot create the folder " + parent.string() + " that is to hold " + dir_ + ": " + ec.message());
  }
  tmp_ = make_temp_dir(dir_);
  try {
    write_file(tmp_ + "/compare.json", "{}\n");  // replaced by publish()
  } catch (...) {
    fs::remove_all(tmp_, ec);
    throw;
  }
}

CompareOutput::~CompareOutput() {
  if (published_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void CompareOutput::publish(const CompareResult& res) {
  write_file(tmp_ + "/compare.json", compare_json(res).dump(2) + "\n");
  write_file(tmp_ + "/compare.csv", compare_csv(res));
  write_file(tmp_ + "/compare-phases.csv", compare_phases_csv(res));
  write_file(tmp_ + "/compare-pairs.csv", compare_pairs_csv(res));
  write_file(tmp_ + "/compare.md", compare_markdown(res));
  publish_dir(tmp_, dir_, force_, "compare.json");
  published_ = true;
}

void write_compare(const CompareResult& res, const std::string& dir, bool force) {
  CompareOutput out(dir, force);
  out.publish(res);
}

}  // namespace dmiasim
