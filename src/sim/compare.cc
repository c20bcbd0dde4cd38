#include "sim/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <unistd.h>

#include "core/error.h"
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

constexpr double kInf = std::numeric_limits<double>::infinity();
/// With --equal-time AIS-PP must stop on the budget only: g* and the cap are set to the
/// loader's maximum (10^7 generations).
constexpr const char* kNoStall = "10000000";

InputError seeds_error(const std::string& text, const std::string& problem) {
  return InputError({}, "--seeds", "'" + text + "': " + problem, "write seeds as 1-20, 1,3,5 or 7");
}

std::uint64_t parse_u64(const std::string& tok, const std::string& whole) {
  if (tok.empty() || tok.find_first_not_of("0123456789") != std::string::npos) {
    throw seeds_error(whole, "'" + tok + "' is not a non-negative integer");
  }
  if (tok.size() > 19) throw seeds_error(whole, "'" + tok + "' is too large");
  return std::stoull(tok);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // FNV-1a over the 8 bytes of v.
  for (int i = 0; i < 8; ++i) {
    h ^= (v >> (8 * i)) & 0xffu;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// Records what the comparison needs from each event and step.
class CompareObserver final : public SimObserver {
 public:
  explicit CompareObserver(CompareRun& run) : run_(run) {}

  void on_event(const Simulation& sim, const PlanEvent& ev) override {
    const SimState& s = sim.state();
    const ScenarioSpec& spec = sim.model().spec;
    // The lattice the planner was given (Simulation::known()).
    const Lattice& lat = spec.robot.sensor_range_m > 0.0 ? s.perceived : s.lattice;
    CompareEvent ce;
    ce.step = ev.step;
    ce.trigger = std::string(to_string(ev.trigger));
    ce.status = std::string(to_string(ev.result.status));
    ce.wall_ms = ev.result.wall_ms;
    ce.budget_ms = kInf;
    ce.evaluations = ev.result.evaluations;
    ce.has_path = has_path(ev.result.status) && !ev.result.path.empty();
    ce.infeasible = ev.result.status == PlanStatus::Infeasible;
    ce.global_fallback = ev.result.global_fallback;
    if (ce.has_path) {
      ce.cost = evaluate(spec.cost, lat, ev.result.path);
      ce.f = ce.cost.total;
    }
    const PlanResult exact = plan_exact(lat, spec.cost, ev.start, spec.robot.goal);
    if (has_path(exact.status)) ce.f_star = exact.cost.total;
    run_.events.push_back(ce);
  }

  void on_step(const Simulation& sim) override {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const auto& cells : sim.state().body_cells) {
      h = mix(h, cells.size());
      for (int c : cells) h = mix(h, static_cast<std::uint64_t>(c));
    }
    if (!run_.obstacle_trace.empty() && run_.obstacle_trace.back() != h) ++run_.moved_steps;
    run_.obstacle_trace.push_back(h);
  }

 private:
  CompareRun& run_;
};

/// What dmia used at each event of a seed: ais's budgets under --equal-time or
/// --equal-evaluations (null: no budget).
struct Budgets {
  const std::vector<double>* wall_ms = nullptr;
  const std::vector<long>* evaluations = nullptr;
};

long median_evaluations(const std::vector<long>& v) {
  std::vector<double> d(v.begin(), v.end());
  return std::lround(median_of(d));  // an even count: the mean of the middle two, rounded
}

CompareRun run_one(const CompareOptions& o, std::uint64_t seed, const std::string& planner_name, Budgets budgets) {
  const std::vector<double>* budgets_ms = budgets.wall_ms;
  const std::vector<long>* budgets_ev = budgets.evaluations;
  Overrides ov = o.sets;
  ov.emplace_back("seed", std::to_string(seed));
  ov.emplace_back("planner.algorithm", planner_name);
  if (budgets_ms != nullptr || budgets_ev != nullptr) {
    ov.emplace_back("planner.ais.stall_generations", kNoStall);
    ov.emplace_back("planner.ais.max_generations", kNoStall);
  }
  // A registered planner's name is set after loading (the loader knows the built-in names only).
  ScenarioSpec spec = load_scenario_file_with_planners(o.scenario, ov);
  spec.output.frames = FramesMode::None;
  spec.output.dump_lattice = false;
  const Model model = compile(std::move(spec));
  std::unique_ptr<Planner> planner = make_planner(planner_name, model.spec.planner, model.spec.seed);
  if (!planner) {
    throw InputError({}, "--planners", "planner '" + planner_name + "' is not built into this dmiasim",
                     "leave it out of --planners");
  }
  double fallback_ms = 0.0;
  if (budgets_ms != nullptr) {
    fallback_ms = median_of(*budgets_ms);
    planner = std::make_unique<BudgetedPlanner>(std::move(planner), *budgets_ms, fallback_ms);
  }
  long fallback_ev = 0;
  if (budgets_ev != nullptr) {
    fallback_ev = median_evaluations(*budgets_ev);
    planner = std::make_unique<EvaluationBudgetedPlanner>(std::move(planner), *budgets_ev, fallback_ev);
  }

  CompareRun run;
  run.planner = planner_name;
  run.seed = seed;
  Simulation sim(model, std::move(planner));
  CompareObserver obs(run);
  sim.set_observer(&obs);
  sim.run();
  sim.set_observer(nullptr);

  const SimState& s = sim.state();
  run.outcome = std::string(to_string(s.outcome));
  if (s.outcome == Outcome::PlannerError) run.error = s.error;
  if (s.outcome == Outcome::Error) run.error = s.outcome_reason;
  run.steps = s.step;
  run.executed = s.executed;
  run.collisions = s.collisions_total;
  run.collisions_robot = s.collisions_robot;
  run.collisions_obstacle = s.collisions_obstacle;
  run.wait_steps = s.wait_steps;
  run.replans = s.replans;
  run.danger_signals = s.danger_signals;
  if (budgets_ms != nullptr) {
    for (std::size_t i = 0; i < run.events.size(); ++i) {
      run.events[i].budget_ms = i < budgets_ms->size() ? (*budgets_ms)[i] : fallback_ms;
    }
  }
  if (budgets_ev != nullptr) {
    for (std::size_t i = 0; i < run.events.size(); ++i) {
      run.events[i].evaluation_budget = i < budgets_ev->size() ? (*budgets_ev)[i] : fallback_ev;
    }
  }
  return run;
}

std::string fmt(const std::optional<double>& v, int decimals) {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

std::string fmt(double v, int decimals) { return fmt(std::optional<double>(v), decimals); }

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

const std::vector<Column>& columns() {
  static const std::vector<Column> cols = {
      {"distance", [](const CompareRow& r) { return fmt(r.distance, 2); }},
      {"turns", [](const CompareRow& r) { return fmt(r.turns, 2); }},
      {"clearance", [](const CompareRow& r) { return fmt(r.clearance, 2); }},
      {"F", [](const CompareRow& r) { return fmt(r.f, 2); }},
      {"F 95% ±", [](const CompareRow& r) { return ci_cell(r.f_ci, 2); }},
      {"success", [](const CompareRow& r) { return fmt(r.success, 2); }},
      {"collisions", [](const CompareRow& r) { return fmt(r.collisions, 2); }},
      {"by robot", [](const CompareRow& r) { return fmt(r.collisions_robot, 2); }},
      {"by obstacle", [](const CompareRow& r) { return fmt(r.collisions_obstacle, 2); }},
      {"wait steps", [](const CompareRow& r) { return fmt(r.wait_steps, 2); }},
      {"replans", [](const CompareRow& r) { return fmt(r.replans, 2); }},
      {"danger", [](const CompareRow& r) { return fmt(r.danger_replans, 2); }},
      {"median ms", [](const CompareRow& r) { return fmt(r.median_ms, 3); }},
      {"p95 ms", [](const CompareRow& r) { return fmt(r.p95_ms, 3); }},
      {"evals/event", [](const CompareRow& r) { return fmt(r.evaluations_median, 0); }},
      {"F/F* mean", [](const CompareRow& r) { return fmt(r.ratio_mean, 4); }},
      {"F/F* median", [](const CompareRow& r) { return fmt(r.ratio_median, 4); }},
      {"fallbacks", [](const CompareRow& r) { return std::to_string(r.global_fallbacks); }},
      {"infeasible", [](const CompareRow& r) { return std::to_string(r.infeasible_events); }},
  };
  return cols;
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
  static const std::vector<std::string> t = {"planner", "phase", "n", "distance", "turns", "clearance",
                                             "F", "F 95% ±", "F/F* mean", "F/F* median"};
  return t;
}

std::vector<std::string> phase_cells(const PhaseLine& l) {
  const PhaseStats& p = *l.stats;
  return {l.planner, l.phase, std::to_string(p.n), fmt(p.distance, 2), fmt(p.turns, 2), fmt(p.clearance, 2),
          fmt(p.f, 2), ci_cell(p.f_ci, 2), fmt(p.ratio_mean, 4), fmt(p.ratio_median, 4)};
}

/// Fixed-width text: the first column left-aligned (and the second when left2), the rest right.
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

std::string notes(const CompareResult& res, const char* prefix) {
  std::string out;
  for (const CompareRow& r : res.rows) {
    const std::string n = planner_note(r.planner);
    if (!n.empty()) out.append(prefix).append("note: ").append(n).append("\n");
  }
  return out;
}

std::string budget_text(const CompareOptions& o) {
  if (o.equal_evaluations) return "equal evaluations for ais";
  if (o.equal_time) return "equal time for ais";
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

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw OutputError("cannot write " + path);
}

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const std::string& part : split(text, ',')) {
    if (part.empty()) throw seeds_error(text, "an empty entry");
    const auto dash = part.find('-');
    std::uint64_t lo = 0, hi = 0;
    if (dash == std::string::npos) {
      lo = hi = parse_u64(part, text);
    } else {
      lo = parse_u64(part.substr(0, dash), text);
      hi = parse_u64(part.substr(dash + 1), text);
      if (hi < lo) throw seeds_error(text, "the range " + part + " runs backwards");
      if (hi - lo >= 100000) throw seeds_error(text, "the range " + part + " has more than 100000 seeds");
    }
    for (std::uint64_t v = lo;; ++v) {
      if (!seen.insert(v).second) throw seeds_error(text, "seed " + std::to_string(v) + " is given twice");
      seeds.push_back(v);
      if (v == hi) break;
    }
  }
  return seeds;
}

std::vector<std::string> parse_planner_list(const std::string& text) {
  std::vector<std::string> out;
  std::string known;
  const std::vector<std::string> names = planner_names();  // a copy: planners may be registered meanwhile
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  for (const std::string& name : split(text, ',')) {
    if (name.empty()) throw InputError({}, "--planners", "'" + text + "' has an empty entry", "use a comma-separated list of: " + known);
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw InputError({}, "--planners", "unknown planner '" + name + "'", "use one of: " + known);
    }
    if (std::find(out.begin(), out.end(), name) != out.end()) {
      throw InputError({}, "--planners", "planner '" + name + "' is given twice", "name each planner once");
    }
    out.push_back(name);
  }
  return out;
}

BudgetedPlanner::BudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<double> budgets_ms, double fallback_ms)
    : inner_(std::move(inner)), budgets_ms_(std::move(budgets_ms)), fallback_ms_(fallback_ms) {}

double BudgetedPlanner::next_budget_ms() const {
  return calls_ < budgets_ms_.size() ? budgets_ms_[calls_] : fallback_ms_;
}

PlanResult BudgetedPlanner::solve(const PlanRequest& request) {
  PlanRequest r = request;  // the simulation's request stays as it was
  r.termination.budget_ms = next_budget_ms();
  ++calls_;
  return inner_->solve(r);
}

void BudgetedPlanner::reset() {
  inner_->reset();
  calls_ = 0;
}

EvaluationBudgetedPlanner::EvaluationBudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<long> budgets, long fallback)
    : inner_(std::move(inner)), budgets_(std::move(budgets)), fallback_(fallback) {}

long EvaluationBudgetedPlanner::next_budget() const { return calls_ < budgets_.size() ? budgets_[calls_] : fallback_; }

PlanResult EvaluationBudgetedPlanner::solve(const PlanRequest& request) {
  PlanRequest r = request;  // the simulation's request stays as it was
  r.termination.max_evaluations = next_budget();
  ++calls_;
  return inner_->solve(r);
}

void EvaluationBudgetedPlanner::reset() {
  inner_->reset();
  calls_ = 0;
}


std::optional<double> CompareEvent::ratio() const {
  if (!has_path || !f_star || *f_star <= 0.0) return std::nullopt;
  return f / *f_star;
}

namespace {

/// Accumulates one phase of Table 1.
struct PhaseSums {
  std::vector<double> d, t, c, f, ratios;
  void add(const CostBreakdown& cost) {
    d.push_back(cost.distance);
    t.push_back(cost.turns);
    c.push_back(cost.clearance);
    f.push_back(cost.total);
  }
  PhaseStats stats() const {
    PhaseStats p;
    p.n = static_cast<int>(f.size());
    const auto mean = [](const std::vector<double>& v) -> std::optional<double> {
      if (v.empty()) return std::nullopt;
      double sum = 0.0;
      for (double x : v) sum += x;
      return sum / static_cast<double>(v.size());
    };
    p.distance = mean(d);
    p.turns = mean(t);
    p.clearance = mean(c);
    p.f = mean(f);
    p.f_ci = mean_ci95(f);
    p.ratio_events = static_cast<int>(ratios.size());
    p.ratio_mean = mean(ratios);
    if (!ratios.empty()) p.ratio_median = median_of(ratios);
    return p;
  }
};

}  // namespace

CompareRow aggregate(const std::string& planner, const std::vector<CompareRun>& runs) {
  CompareRow row;
  row.planner = planner;
  double coll = 0.0, rep = 0.0, danger = 0.0, coll_robot = 0.0, coll_obstacle = 0.0, waits = 0.0;
  std::vector<double> walls, ratios, evaluations;
  PhaseSums first, replan, executed;
  for (const CompareRun& r : runs) {
    if (r.planner != planner) continue;
    ++row.runs;
    coll += static_cast<double>(r.collisions);
    coll_robot += static_cast<double>(r.collisions_robot);
    coll_obstacle += static_cast<double>(r.collisions_obstacle);
    waits += static_cast<double>(r.wait_steps);
    rep += static_cast<double>(r.replans);
    danger += static_cast<double>(r.danger_signals);
    if (r.outcome == "reached") {
      ++row.reached;
      executed.add(r.executed);
    }
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      const CompareEvent& e = r.events[i];
      walls.push_back(e.wall_ms);
      evaluations.push_back(static_cast<double>(e.evaluations));
      row.evaluations += e.evaluations;
      const auto q = e.ratio();
      if (q) ratios.push_back(*q);
      if (!e.has_path && e.f_star) ++row.events_without_path;
      if (e.global_fallback) ++row.global_fallbacks;
      if (e.infeasible) ++row.infeasible_events;
      // The first event of a run is its first plan; every later one is a replan.
      PhaseSums& phase = i == 0 ? first : replan;
      if (e.has_path) phase.add(e.cost);
      if (q) phase.ratios.push_back(*q);
    }
  }
  if (row.runs == 0) return row;
  const double n = row.runs;
  row.success = row.reached / n;
  row.collisions = coll / n;
  row.collisions_robot = coll_robot / n;
  row.collisions_obstacle = coll_obstacle / n;
  row.wait_steps = waits / n;
  row.replans = rep / n;
  row.danger_replans = danger / n;
  row.first = first.stats();
  row.replan = replan.stats();
  row.executed = executed.stats();
  row.distance = row.executed.distance;
  row.turns = row.executed.turns;
  row.clearance = row.executed.clearance;
  row.f = row.executed.f;
  row.f_ci = row.executed.f_ci;
  row.events = static_cast<int>(walls.size());
  const WallStats w = wall_stats(walls);
  row.median_ms = w.median_ms;
  row.p95_ms = w.p95_ms;
  row.evaluations_median = median_of(evaluations);
  row.ratio_events = static_cast<int>(ratios.size());
  if (!ratios.empty()) {
    double sum = 0.0;
    for (double q : ratios) sum += q;
    row.ratio_mean = sum / static_cast<double>(ratios.size());
    row.ratio_median = median_of(ratios);
  }
  return row;
}

CompareResult run_compare(const CompareOptions& o) {
  if (o.planners.empty()) throw InputError({}, "--planners", "no planner given", "e.g. --planners dmia,ais,astar");
  if (o.seeds.empty()) throw InputError({}, "--seeds", "no seed given", "e.g. --seeds 1-20");
  const auto has = [&](const char* n) { return std::find(o.planners.begin(), o.planners.end(), n) != o.planners.end(); };
  if (o.equal_time && o.equal_evaluations) {
    throw InputError({}, "--equal-evaluations", "cannot be combined with --equal-time",
                     "give one of --equal-evaluations (the primary axis) or --equal-time");
  }
  for (const auto& [flag, on] : {std::pair<const char*, bool>{"--equal-time", o.equal_time},
                                 {"--equal-evaluations", o.equal_evaluations}}) {
    if (on && (!has("dmia") || !has("ais"))) {
      throw InputError({}, flag, "needs both dmia and ais in --planners",
                       std::string("add dmia,ais to --planners or drop ") + flag);
    }
  }
  const bool paired = o.equal_time || o.equal_evaluations;

  CompareResult res;
  res.options = o;
  // Bad scenario or override: fail before the first run.
  const ScenarioSpec probe = load_scenario_file(o.scenario, o.sets);
  res.scenario_name = probe.name;
  res.scenario_file = o.scenario;

  // With equal time or evaluations DMIA-PP runs first: what it used is AIS-PP's budget.
  std::vector<std::string> order;
  if (paired) order.push_back("dmia");
  for (const auto& p : o.planners) {
    if (!(paired && p == "dmia")) order.push_back(p);
  }
  const std::size_t total = order.size() * o.seeds.size();
  for (std::uint64_t seed : o.seeds) {
    std::vector<double> dmia_ms;
    std::vector<long> dmia_evaluations;
    for (const std::string& p : order) {
      Budgets budgets;
      if (p == "ais" && o.equal_time) budgets.wall_ms = &dmia_ms;
      if (p == "ais" && o.equal_evaluations) budgets.evaluations = &dmia_evaluations;
      CompareRun run = run_one(o, seed, p, budgets);
      if (paired && p == "dmia") {
        for (const CompareEvent& e : run.events) {
          dmia_ms.push_back(e.wall_ms);
          dmia_evaluations.push_back(e.evaluations);
        }
      }
      res.runs.push_back(std::move(run));
      if (o.progress) o.progress(res.runs.size(), total);
    }
  }
  for (const auto& p : o.planners) res.rows.push_back(aggregate(p, res.runs));
  return res;
}

namespace {

nlohmann::json phase_json(const PhaseStats& p) {
  nlohmann::json j;
  j["n"] = p.n;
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

}  // namespace

nlohmann::json compare_json(const CompareResult& res) {
  nlohmann::json j;
  j["scenario"] = res.scenario_name;
  nlohmann::json settings;
  settings["scenario_file"] = res.scenario_file;
  settings["planners"] = res.options.planners;
  settings["seeds"] = res.options.seeds;
  settings["seeds_text"] = seeds_text(res.options.seeds);
  settings["equal_time"] = res.options.equal_time;
  settings["equal_evaluations"] = res.options.equal_evaluations;
  nlohmann::json sets = nlohmann::json::array();
  for (const auto& [k, v] : res.options.sets) sets.push_back(k + "=" + v);
  settings["sets"] = sets;
  settings["means"] = "distance, turns, clearance, F over the runs that reached the goal; the rest over all runs";
  settings["ci"] = "f_ci95_half_width: 95% confidence interval of mean F, Student t with n - 1 degrees of freedom";
  settings["ratio"] = "F/F* per planning event: F of the returned path, F* = plan_exact() on the lattice the planner saw";
  settings["phases"] = "first: each run's first plan; replans: every later event; executed: the driven trajectory";
  if (res.options.equal_time) {
    settings["equal_time_rule"] =
        "ais at event i gets the wall time dmia used at event i of the same seed (beyond: dmia's median), "
        "with planner.ais.stall_generations and max_generations set to 10000000";
  }
  if (res.options.equal_evaluations) {
    settings["equal_evaluations_rule"] =
        "ais at event i gets termination.max_evaluations = the affinity evaluations dmia used at event i of the "
        "same seed (beyond: dmia's median, rounded), with planner.ais.stall_generations and max_generations set "
        "to 10000000";
  }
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
    row["distance"] = opt_json(r.distance);
    row["turns"] = opt_json(r.turns);
    row["clearance"] = opt_json(r.clearance);
    row["f"] = opt_json(r.f);
    row["f_ci95_half_width"] = r.f_ci.has_ci() ? nlohmann::json(r.f_ci.half_width) : nlohmann::json(nullptr);
    row["collisions"] = r.collisions;
    row["collisions_robot"] = r.collisions_robot;
    row["collisions_obstacle"] = r.collisions_obstacle;
    row["wait_steps"] = r.wait_steps;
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
    row["ratio_mean"] = opt_json(r.ratio_mean);
    row["ratio_median"] = opt_json(r.ratio_median);
    row["phases"] = {{"first", phase_json(r.first)}, {"replans", phase_json(r.replan)}, {"executed", phase_json(r.executed)}};
    rows[r.planner] = row;
  }
  j["rows"] = rows;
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
    x["f"] = r.executed.total;
    x["collisions"] = r.collisions;
    x["collisions_robot"] = r.collisions_robot;
    x["collisions_obstacle"] = r.collisions_obstacle;
    x["wait_steps"] = r.wait_steps;
    x["replans"] = r.replans;
    x["danger_signals"] = r.danger_signals;
    x["events"] = r.events.size();
    x["moved_steps"] = r.moved_steps;
    double total_ms = 0.0;
    long fallbacks = 0, infeasible = 0, evaluations = 0;
    nlohmann::json ratios = nlohmann::json::array(), walls = nlohmann::json::array(),
                   budgets = nlohmann::json::array(), fallback_flags = nlohmann::json::array(),
                   evals = nlohmann::json::array(), eval_budgets = nlohmann::json::array(),
                   statuses = nlohmann::json::array(), triggers = nlohmann::json::array(),
                   event_f = nlohmann::json::array();
    for (const CompareEvent& e : r.events) {
      total_ms += e.wall_ms;
      fallbacks += e.global_fallback ? 1 : 0;
      infeasible += e.infeasible ? 1 : 0;
      evaluations += e.evaluations;
      ratios.push_back(opt_json(e.ratio()));
      walls.push_back(e.wall_ms);
      budgets.push_back(std::isfinite(e.budget_ms) ? nlohmann::json(e.budget_ms) : nlohmann::json(nullptr));
      fallback_flags.push_back(e.global_fallback);
      evals.push_back(e.evaluations);
      eval_budgets.push_back(e.evaluation_budget ? nlohmann::json(*e.evaluation_budget) : nlohmann::json(nullptr));
      statuses.push_back(e.status);
      triggers.push_back(e.trigger);
      event_f.push_back(e.has_path ? nlohmann::json(e.f) : nlohmann::json(nullptr));
    }
    x["wall_total_ms"] = total_ms;
    x["fallbacks"] = fallbacks;
    x["infeasible_events"] = infeasible;
    x["evaluations"] = evaluations;
    x["event_ratios"] = ratios;
    x["event_f"] = event_f;
    x["event_wall_ms"] = walls;
    x["event_budget_ms"] = budgets;
    x["event_global_fallback"] = fallback_flags;
    x["event_evaluations"] = evals;
    x["event_evaluation_budget"] = eval_budgets;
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
       "ratio_median,global_fallbacks,infeasible_events,hybrid,collisions_robot,collisions_obstacle,wait_steps\n";
  const auto n = [](double v) { return shortest_number(v); };
  for (const CompareRow& r : res.rows) {
    s << r.planner << ',' << r.runs << ',' << r.reached << ',' << n(r.success) << ',' << csv_opt(r.distance) << ','
      << csv_opt(r.turns) << ',' << csv_opt(r.clearance) << ',' << csv_opt(r.f) << ',' << csv_ci(r.f_ci) << ','
      << n(r.collisions) << ',' << n(r.replans) << ',' << n(r.danger_replans) << ',' << r.events << ','
      << n(r.median_ms) << ',' << n(r.p95_ms) << ',' << r.evaluations << ',' << n(r.evaluations_median) << ','
      << r.ratio_events << ',' << csv_opt(r.ratio_mean) << ',' << csv_opt(r.ratio_median) << ','
      << r.global_fallbacks << ',' << r.infeasible_events << ',' << (planner_note(r.planner).empty() ? 0 : 1) << ','
      << n(r.collisions_robot) << ',' << n(r.collisions_obstacle) << ',' << n(r.wait_steps) << '\n';
  }
  return s.str();
}

std::string compare_phases_csv(const CompareResult& res) {
  std::ostringstream s;
  s << "planner,phase,n,distance,turns,clearance,f,f_ci95_half_width,ratio_events,ratio_mean,ratio_median\n";
  for (const PhaseLine& l : phase_lines(res)) {
    const PhaseStats& p = *l.stats;
    std::string phase = l.phase == "first plan" ? "first" : l.phase;
    s << l.planner << ',' << phase << ',' << p.n << ',' << csv_opt(p.distance) << ',' << csv_opt(p.turns) << ','
      << csv_opt(p.clearance) << ',' << csv_opt(p.f) << ',' << csv_ci(p.f_ci) << ',' << p.ratio_events << ','
      << csv_opt(p.ratio_mean) << ',' << csv_opt(p.ratio_median) << '\n';
  }
  return s.str();
}

std::string compare_markdown(const CompareResult& res) {
  std::ostringstream s;
  s << "# compare: " << res.scenario_name << "\n\n";
  s << "- scenario: `" << res.scenario_file << "`\n";
  s << "- seeds: " << seeds_text(res.options.seeds) << " (" << res.options.seeds.size() << ")\n";
  s << "- equal time: " << (res.options.equal_time ? "yes (ais gets dmia's per-event wall time; g* off)" : "no") << "\n";
  s << "- equal evaluations: "
    << (res.options.equal_evaluations ? "yes (ais gets dmia's per-event affinity evaluations; g* off)" : "no") << "\n";
  for (const auto& [k, v] : res.options.sets) s << "- set: `" << k << "=" << v << "`\n";
  s << "- distance, turns, clearance, F: means over runs that reached the goal; F 95% ±: half-width of the 95%"
       " confidence interval of mean F (Student t, n - 1 dof); danger: danger replans per run; evals/event: median"
       " affinity evaluations per planning event; F/F* over planning events; fallbacks: events answered by an exact"
       " fallback search; infeasible: events answered with the best infeasible antibody (the robot held)\n";
  s << notes(res, "- ");
  s << "\n| planner |";
  for (const Column& c : columns()) s << ' ' << c.title << " |";
  s << "\n|---|";
  for (std::size_t i = 0; i < columns().size(); ++i) s << "---:|";
  s << '\n';
  for (const CompareRow& r : res.rows) {
    s << "| " << r.planner << " |";
    for (const Column& c : columns()) s << ' ' << c.cell(r) << " |";
    s << '\n';
  }
  s << "\n## Table 1 by phase\n\n|";
  for (const std::string& t : phase_titles()) s << ' ' << t << " |";
  s << "\n|---|---|";
  for (std::size_t i = 2; i < phase_titles().size(); ++i) s << "---:|";
  s << '\n';
  for (const PhaseLine& l : phase_lines(res)) {
    s << '|';
    for (const std::string& c : phase_cells(l)) s << ' ' << c << " |";
    s << '\n';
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
  const std::string budget = budget_text(res.options);
  s << res.scenario_name << ": " << res.options.seeds.size() << " seeds (" << seeds_text(res.options.seeds) << ")"
    << (budget.empty() ? "" : ", " + budget) << "\n";
  s << aligned(cells, 1);
  s << notes(res, "");
  std::vector<std::vector<std::string>> phases = {phase_titles()};
  for (const PhaseLine& l : phase_lines(res)) phases.push_back(phase_cells(l));
  s << "\nTable 1 by phase (first plan: each run's first event; replans: every later event)\n";
  s << aligned(phases, 2);
  return s.str();
}

std::string default_compare_dir(const std::string& scenario_name) { return "out/compare-" + name_slug(scenario_name); }

void write_compare(const CompareResult& res, const std::string& dir_in, bool force) {
  // The folder rules of sim/outputs.h: a file is never replaced, a folder only with force and
  // only if it holds an earlier compare.json; nothing beside it is removed.
  const std::string dir = checked_output_dir(dir_in, force, "compare.json");
  std::error_code ec;
  const std::string tmp = make_temp_dir(dir);
  try {
    write_file(tmp + "/compare.json", compare_json(res).dump(2) + "\n");
    write_file(tmp + "/compare.csv", compare_csv(res));
    write_file(tmp + "/compare-phases.csv", compare_phases_csv(res));
    write_file(tmp + "/compare.md", compare_markdown(res));
    publish_dir(tmp, dir, force, "compare.json");
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace dmiasim
