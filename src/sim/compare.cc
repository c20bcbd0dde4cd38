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
    ce.wall_ms = ev.result.wall_ms;
    ce.budget_ms = kInf;
    ce.has_path = has_path(ev.result.status) && !ev.result.path.empty();
    ce.global_fallback = ev.result.global_fallback;
    if (ce.has_path) ce.f = evaluate(spec.cost, lat, ev.result.path).total;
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

CompareRun run_one(const CompareOptions& o, std::uint64_t seed, const std::string& planner_name,
                   const std::vector<double>* budgets_ms) {
  Overrides ov = o.sets;
  ov.emplace_back("seed", std::to_string(seed));
  ov.emplace_back("planner.algorithm", planner_name);
  if (budgets_ms != nullptr) {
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
  run.steps = s.step;
  run.executed = s.executed;
  run.collisions = static_cast<long>(s.collisions.size());
  run.replans = s.replans;
  run.danger_signals = s.danger_signals;
  if (budgets_ms != nullptr) {
    for (std::size_t i = 0; i < run.events.size(); ++i) {
      run.events[i].budget_ms = i < budgets_ms->size() ? (*budgets_ms)[i] : fallback_ms;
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

const std::vector<Column>& columns() {
  static const std::vector<Column> cols = {
      {"distance", [](const CompareRow& r) { return fmt(r.distance, 2); }},
      {"turns", [](const CompareRow& r) { return fmt(r.turns, 2); }},
      {"clearance", [](const CompareRow& r) { return fmt(r.clearance, 2); }},
      {"F", [](const CompareRow& r) { return fmt(r.f, 2); }},
      {"success", [](const CompareRow& r) { return fmt(r.success, 2); }},
      {"collisions", [](const CompareRow& r) { return fmt(r.collisions, 2); }},
      {"replans", [](const CompareRow& r) { return fmt(r.replans, 2); }},
      {"median ms", [](const CompareRow& r) { return fmt(r.median_ms, 3); }},
      {"p95 ms", [](const CompareRow& r) { return fmt(r.p95_ms, 3); }},
      {"F/F* mean", [](const CompareRow& r) { return fmt(r.ratio_mean, 4); }},
      {"F/F* median", [](const CompareRow& r) { return fmt(r.ratio_median, 4); }},
      {"fallbacks", [](const CompareRow& r) { return std::to_string(r.global_fallbacks); }},
  };
  return cols;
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

std::optional<double> CompareEvent::ratio() const {
  if (!has_path || !f_star || *f_star <= 0.0) return std::nullopt;
  return f / *f_star;
}

CompareRow aggregate(const std::string& planner, const std::vector<CompareRun>& runs) {
  CompareRow row;
  row.planner = planner;
  double d = 0.0, t = 0.0, c = 0.0, f = 0.0, coll = 0.0, rep = 0.0;
  std::vector<double> walls, ratios;
  for (const CompareRun& r : runs) {
    if (r.planner != planner) continue;
    ++row.runs;
    coll += static_cast<double>(r.collisions);
    rep += static_cast<double>(r.replans);
    if (r.outcome == "reached") {
      ++row.reached;
      d += r.executed.distance;
      t += r.executed.turns;
      c += r.executed.clearance;
      f += r.executed.total;
    }
    for (const CompareEvent& e : r.events) {
      walls.push_back(e.wall_ms);
      if (const auto q = e.ratio()) ratios.push_back(*q);
      if (!e.has_path && e.f_star) ++row.events_without_path;
      if (e.global_fallback) ++row.global_fallbacks;
    }
  }
  if (row.runs == 0) return row;
  const double n = row.runs;
  row.success = row.reached / n;
  row.collisions = coll / n;
  row.replans = rep / n;
  if (row.reached > 0) {
    const double m = row.reached;
    row.distance = d / m;
    row.turns = t / m;
    row.clearance = c / m;
    row.f = f / m;
  }
  row.events = static_cast<int>(walls.size());
  const WallStats w = wall_stats(walls);
  row.median_ms = w.median_ms;
  row.p95_ms = w.p95_ms;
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
  if (o.equal_time && (!has("dmia") || !has("ais"))) {
    throw InputError({}, "--equal-time", "needs both dmia and ais in --planners", "add dmia,ais to --planners or drop --equal-time");
  }

  CompareResult res;
  res.options = o;
  // Bad scenario or override: fail before the first run.
  const ScenarioSpec probe = load_scenario_file(o.scenario, o.sets);
  res.scenario_name = probe.name;
  res.scenario_file = o.scenario;

  // With equal time DMIA-PP runs first: its wall times are AIS-PP's budgets.
  std::vector<std::string> order;
  if (o.equal_time) order.push_back("dmia");
  for (const auto& p : o.planners) {
    if (!(o.equal_time && p == "dmia")) order.push_back(p);
  }
  const std::size_t total = order.size() * o.seeds.size();
  for (std::uint64_t seed : o.seeds) {
    std::vector<double> dmia_ms;
    for (const std::string& p : order) {
      const bool budgeted = o.equal_time && p == "ais";
      CompareRun run = run_one(o, seed, p, budgeted ? &dmia_ms : nullptr);
      if (o.equal_time && p == "dmia") {
        for (const CompareEvent& e : run.events) dmia_ms.push_back(e.wall_ms);
      }
      res.runs.push_back(std::move(run));
      if (o.progress) o.progress(res.runs.size(), total);
    }
  }
  for (const auto& p : o.planners) res.rows.push_back(aggregate(p, res.runs));
  return res;
}

nlohmann::json compare_json(const CompareResult& res) {
  nlohmann::json j;
  j["scenario"] = res.scenario_name;
  nlohmann::json settings;
  settings["scenario_file"] = res.scenario_file;
  settings["planners"] = res.options.planners;
  settings["seeds"] = res.options.seeds;
  settings["seeds_text"] = seeds_text(res.options.seeds);
  settings["equal_time"] = res.options.equal_time;
  nlohmann::json sets = nlohmann::json::array();
  for (const auto& [k, v] : res.options.sets) sets.push_back(k + "=" + v);
  settings["sets"] = sets;
  settings["means"] = "distance, turns, clearance, F over the runs that reached the goal; the rest over all runs";
  settings["ratio"] = "F/F* per planning event: F of the returned path, F* = plan_exact() on the lattice the planner saw";
  if (res.options.equal_time) {
    settings["equal_time_rule"] =
        "ais at event i gets the wall time dmia used at event i of the same seed (beyond: dmia's median), "
        "with planner.ais.stall_generations and max_generations set to 10000000";
  }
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
    row["collisions"] = r.collisions;
    row["replans"] = r.replans;
    row["events"] = r.events;
    row["median_ms"] = r.median_ms;
    row["p95_ms"] = r.p95_ms;
    row["ratio_events"] = r.ratio_events;
    row["events_without_path"] = r.events_without_path;
    row["global_fallbacks"] = r.global_fallbacks;
    row["ratio_mean"] = opt_json(r.ratio_mean);
    row["ratio_median"] = opt_json(r.ratio_median);
    rows[r.planner] = row;
  }
  j["rows"] = rows;
  nlohmann::json runs = nlohmann::json::array();
  for (const CompareRun& r : res.runs) {
    nlohmann::json x;
    x["planner"] = r.planner;
    x["seed"] = r.seed;
    x["outcome"] = r.outcome;
    x["steps"] = r.steps;
    x["distance"] = r.executed.distance;
    x["turns"] = r.executed.turns;
    x["clearance"] = r.executed.clearance;
    x["f"] = r.executed.total;
    x["collisions"] = r.collisions;
    x["replans"] = r.replans;
    x["danger_signals"] = r.danger_signals;
    x["events"] = r.events.size();
    x["moved_steps"] = r.moved_steps;
    double total_ms = 0.0;
    for (const CompareEvent& e : r.events) total_ms += e.wall_ms;
    x["wall_total_ms"] = total_ms;
    nlohmann::json ratios = nlohmann::json::array();
    for (const CompareEvent& e : r.events) ratios.push_back(opt_json(e.ratio()));
    x["event_ratios"] = ratios;
    nlohmann::json walls = nlohmann::json::array(), budgets = nlohmann::json::array();
    for (const CompareEvent& e : r.events) {
      walls.push_back(e.wall_ms);
      budgets.push_back(std::isfinite(e.budget_ms) ? nlohmann::json(e.budget_ms) : nlohmann::json(nullptr));
    }
    x["event_wall_ms"] = walls;
    x["event_budget_ms"] = budgets;
    nlohmann::json fallbacks = nlohmann::json::array();
    for (const CompareEvent& e : r.events) fallbacks.push_back(e.global_fallback);
    x["event_global_fallback"] = fallbacks;
    runs.push_back(x);
  }
  j["runs"] = runs;
  return j;
}

std::string compare_csv(const CompareResult& res) {
  std::ostringstream s;
  s << "planner,runs,reached,success,distance,turns,clearance,f,collisions,replans,events,median_ms,p95_ms,"
       "ratio_events,ratio_mean,ratio_median,global_fallbacks\n";
  const auto o = [](const std::optional<double>& v) { return v ? fmt(v, 6) : std::string(); };
  for (const CompareRow& r : res.rows) {
    s << r.planner << ',' << r.runs << ',' << r.reached << ',' << fmt(r.success, 6) << ',' << o(r.distance) << ','
      << o(r.turns) << ',' << o(r.clearance) << ',' << o(r.f) << ',' << fmt(r.collisions, 6) << ','
      << fmt(r.replans, 6) << ',' << r.events << ',' << fmt(r.median_ms, 6) << ',' << fmt(r.p95_ms, 6) << ','
      << r.ratio_events << ',' << o(r.ratio_mean) << ',' << o(r.ratio_median) << ',' << r.global_fallbacks << '\n';
  }
  return s.str();
}

std::string compare_markdown(const CompareResult& res) {
  std::ostringstream s;
  s << "# compare: " << res.scenario_name << "\n\n";
  s << "- scenario: `" << res.scenario_file << "`\n";
  s << "- seeds: " << seeds_text(res.options.seeds) << " (" << res.options.seeds.size() << ")\n";
  s << "- equal time: " << (res.options.equal_time ? "yes (ais gets dmia's per-event wall time; g* off)" : "no") << "\n";
  for (const auto& [k, v] : res.options.sets) s << "- set: `" << k << "=" << v << "`\n";
  s << "- distance, turns, clearance, F: means over runs that reached the goal; F/F* over planning events;"
       " fallbacks: events answered by the clonal planners' last-resort exact search\n\n";
  s << "| planner |";
  for (const Column& c : columns()) s << ' ' << c.title << " |";
  s << "\n|---|";
  for (std::size_t i = 0; i < columns().size(); ++i) s << "---:|";
  s << '\n';
  for (const CompareRow& r : res.rows) {
    s << "| " << r.planner << " |";
    for (const Column& c : columns()) s << ' ' << c.cell(r) << " |";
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
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& line : cells) {
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  }
  std::ostringstream s;
  s << res.scenario_name << ": " << res.options.seeds.size() << " seeds (" << seeds_text(res.options.seeds) << ")"
    << (res.options.equal_time ? ", equal time for ais" : "") << "\n";
  for (std::size_t k = 0; k < cells.size(); ++k) {
    for (std::size_t i = 0; i < cells[k].size(); ++i) {
      const std::string& v = cells[k][i];
      const std::string pad(width[i] - v.size(), ' ');
      s << (i == 0 ? "" : "  ") << (i == 0 ? v + pad : pad + v);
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

std::string default_compare_dir(const std::string& scenario_name) { return "out/compare-" + scenario_name; }

void write_compare(const CompareResult& res, const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !force) throw OutputError(dir + " exists; use --force to replace it");
  const std::string tmp = dir + ".tmp-" + std::to_string(::getpid());
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw OutputError("cannot create " + tmp + ": " + ec.message());
  try {
    write_file(tmp + "/compare.json", compare_json(res).dump(2) + "\n");
    write_file(tmp + "/compare.csv", compare_csv(res));
    write_file(tmp + "/compare.md", compare_markdown(res));
    if (fs::exists(dir, ec)) {
      fs::remove_all(dir, ec);
      if (ec) throw OutputError("cannot replace " + dir + ": " + ec.message());
    }
    fs::rename(tmp, dir, ec);
    if (ec) throw OutputError("cannot rename " + tmp + " to " + dir + ": " + ec.message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace dmiasim
