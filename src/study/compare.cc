#include "study/compare.h"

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

constexpr double kInf = std::numeric_limits<double>::infinity();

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
    ce.generations = ev.result.generations;
    ce.radius_used = ev.result.radius_used;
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

/// What dmia used on a seed: ais's budgets under --equal-time or --equal-evaluations.
struct Budgets {
  const std::vector<double>* wall_ms = nullptr;    ///< per event (equal time)
  const std::vector<long>* evaluations = nullptr;  ///< per event (equal evaluations)
  bool per_run = false;                            ///< evaluations: their sum is one pool
  long floor_evaluations = 0;
};

long median_evaluations(const std::vector<long>& v) {
  std::vector<double> d(v.begin(), v.end());
  return std::lround(median_of(d));  // an even count: the mean of the middle two, rounded
}

CompareRun run_one(const CompareOptions& o, std::uint64_t seed, const std::string& planner_name, const Budgets& budgets) {
  Overrides ov = o.sets;
  ov.emplace_back("seed", std::to_string(seed));
  ov.emplace_back("planner.algorithm", planner_name);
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
  // The wrappers stay owned by the simulation; these see their records after the run.
  const BudgetedPlanner* timed = nullptr;
  const EvaluationBudgetedPlanner* counted = nullptr;
  double fallback_ms = 0.0;
  long pool = 0;
  if (budgets.wall_ms != nullptr) {
    fallback_ms = median_of(*budgets.wall_ms);
    auto w = std::make_unique<BudgetedPlanner>(std::move(planner), *budgets.wall_ms, fallback_ms, kTimeFloorMs);
    timed = w.get();
    planner = std::move(w);
  }
  if (budgets.evaluations != nullptr) {
    std::unique_ptr<EvaluationBudgetedPlanner> w;
    if (budgets.per_run) {
      for (long e : *budgets.evaluations) pool += e;
      w = EvaluationBudgetedPlanner::with_pool(std::move(planner), pool, budgets.floor_evaluations);
    } else {
      w = std::make_unique<EvaluationBudgetedPlanner>(std::move(planner), *budgets.evaluations,
                                                      median_evaluations(*budgets.evaluations),
                                                      budgets.floor_evaluations);
    }
    counted = w.get();
    planner = std::move(w);
  }

  CompareRun run;
  run.planner = planner_name;
  run.seed = seed;
  Simulation sim(model, std::move(planner));
  CompareObserver obs(run);
  sim.add_observer(&obs);
  sim.run();
  sim.remove_observer(&obs);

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
  run.held_steps = s.wait_steps_no_path + s.wait_steps_infeasible;
  run.replans = s.replans;
  run.danger_signals = s.danger_signals;
  if (timed != nullptr) {
    for (std::size_t i = 0; i < run.events.size(); ++i) {
      run.events[i].budget_ms = std::max(i < budgets.wall_ms->size() ? (*budgets.wall_ms)[i] : fallback_ms, kTimeFloorMs);
      run.events[i].budget_floored = i < timed->calls().size() && timed->calls()[i].floored;
    }
  }
  if (counted != nullptr) {
    const std::vector<EvaluationCall>& calls = counted->calls();
    for (std::size_t i = 0; i < run.events.size() && i < calls.size(); ++i) {
      run.events[i].evaluation_budget = calls[i].budget;
      run.events[i].budget_floored = calls[i].floored;
      if (budgets.per_run) run.events[i].pool_before = calls[i].pool_before;
      run.pool_overdraft += calls[i].overdraft;
    }
    if (budgets.per_run) run.evaluation_pool = pool;
  }
  return run;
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

long evaluation_floor(const ClonalParams& ais) { return evaluations_per_generation(ais); }

std::string_view to_string(EvaluationAxis a) { return a == EvaluationAxis::PerRun ? "per-run" : "per-event"; }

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
  double coll = 0.0, rep = 0.0, danger = 0.0, coll_robot = 0.0, coll_obstacle = 0.0, waits = 0.0, held = 0.0;
  std::vector<double> walls, ratios, evaluations;
  PhaseSums first, replan, executed;
  int first_events = 0;
  for (const CompareRun& r : runs) {
    if (r.planner != planner) continue;
    ++row.runs;
    coll += static_cast<double>(r.collisions);
    coll_robot += static_cast<double>(r.collisions_robot);
    coll_obstacle += static_cast<double>(r.collisions_obstacle);
    waits += static_cast<double>(r.wait_steps);
    held += static_cast<double>(r.held_steps);
    rep += static_cast<double>(r.replans);
    danger += static_cast<double>(r.danger_signals);
    ++row.outcomes[r.outcome];
    row.pool_overdraft += r.pool_overdraft;
    if (r.reached()) {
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
      if (e.budget_floored) ++row.floored_events;
      // The first event of a run is its first plan; every later one is a replan.
      PhaseSums& phase = i == 0 ? first : replan;
      if (i == 0) ++first_events;
      if (e.has_path) phase.add(e.cost);
      if (q) phase.ratios.push_back(*q);
    }
  }
  row.success_ci = wilson_interval(row.reached, row.runs);
  if (row.runs == 0) return row;
  const double n = row.runs;
  row.success = row.reached / n;
  row.held_steps = held / n;
  row.collisions = coll / n;
  row.collisions_robot = coll_robot / n;
  row.collisions_obstacle = coll_obstacle / n;
  row.wait_steps = waits / n;
  row.replans = rep / n;
  row.danger_replans = danger / n;
  row.first = first.stats();
  row.first.of = row.runs;
  row.replan = replan.stats();
  row.replan.of = static_cast<int>(walls.size()) - first_events;  // every event after a run's first
  row.executed = executed.stats();
  row.executed.of = row.runs;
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

std::vector<ComparePair> pair_runs(const std::vector<std::string>& planners, const std::vector<CompareRun>& runs) {
  std::vector<ComparePair> pairs;
  for (std::size_t i = 0; i < planners.size(); ++i) {
    for (std::size_t k = i + 1; k < planners.size(); ++k) {
      ComparePair pair;
      pair.a = planners[i];
      pair.b = planners[k];
      // Seeds in the order their first run appears; a seed counts when both planners finished it.
      std::vector<std::optional<double>> fa, fb;
      for (const CompareRun& ra : runs) {
        if (ra.planner != pair.a) continue;
        const auto rb = std::find_if(runs.begin(), runs.end(),
                                     [&](const CompareRun& r) { return r.planner == pair.b && r.seed == ra.seed; });
        if (rb == runs.end()) continue;
        pair.seeds.push_back(ra.seed);
        fa.push_back(ra.reached() ? std::optional<double>(ra.executed.total) : std::nullopt);
        fb.push_back(rb->reached() ? std::optional<double>(rb->executed.total) : std::nullopt);
      }
      pair.stats = compare_paired(fa, fb);
      pairs.push_back(std::move(pair));
    }
  }
  return pairs;
}

CompareResult run_compare(const CompareOptions& o) {
  if (o.planners.empty()) throw InputError({}, "--planners", "no planner given", "e.g. --planners dmia,ais,astar");
  if (o.seeds.empty()) throw InputError({}, "--seeds", "no seed given", "e.g. --seeds 1-20");
  const auto has = [&](const char* n) { return std::find(o.planners.begin(), o.planners.end(), n) != o.planners.end(); };
  if (o.equal_time && o.equal_evaluations) {
    throw InputError({}, "--equal-evaluations", "cannot be combined with --equal-time",
                     "give one of --equal-evaluations (the primary axis) or --equal-time");
  }
  // The budget pair (the registry's: ais takes what dmia used) must both be among the planners.
  const std::vector<std::pair<std::string, std::string>> pairs = budget_pairs();
  const auto both = std::find_if(pairs.begin(), pairs.end(),
                                 [&](const auto& pr) { return has(pr.first.c_str()) && has(pr.second.c_str()); });
  const std::string reference = both != pairs.end() ? both->first : pairs.empty() ? "" : pairs.front().first;
  const std::string follower = both != pairs.end() ? both->second : pairs.empty() ? "" : pairs.front().second;
  for (const auto& [flag, on] : {std::pair<const char*, bool>{"--equal-time", o.equal_time},
                                 {"--equal-evaluations", o.equal_evaluations}}) {
    if (on && both == pairs.end()) {
      throw InputError({}, flag, "needs both " + reference + " and " + follower + " in --planners",
                       "add " + reference + "," + follower + " to --planners or drop " + flag);
    }
  }
  const bool paired = o.equal_time || o.equal_evaluations;

  CompareResult res;
  res.options = o;
  // Bad scenario or override: fail before the first run.
  const ScenarioSpec probe = load_scenario_file_with_planners(o.scenario, o.sets);
  res.scenario_name = probe.name;
  res.scenario_file = o.scenario;
  if (o.equal_evaluations) res.evaluation_floor = planner_evaluation_floor(follower, probe.planner);

  // With equal time or evaluations DMIA-PP runs first: what it used is AIS-PP's budget.
  std::vector<std::string> order;
  if (paired) order.push_back(reference);
  for (const auto& p : o.planners) {
    if (!(paired && p == reference)) order.push_back(p);
  }
  res.planned_runs = order.size() * o.seeds.size();
  // One seed's runs in order (dmia before ais: its use is ais's budget). A run a signal cut short
  // is no result: it is left out, and nothing more starts.
  auto run_seed = [&](std::uint64_t seed, const std::function<void(CompareRun)>& done) {
    std::vector<double> dmia_ms;
    std::vector<long> dmia_evaluations;
    bool dmia_done = false;
    for (const std::string& p : order) {
      if (interrupt_requested()) return;
      Budgets budgets;
      if (p == follower && paired && !dmia_done) return;  // no budget without dmia's run
      if (p == follower && o.equal_time) budgets.wall_ms = &dmia_ms;
      if (p == follower && o.equal_evaluations) {
        budgets.evaluations = &dmia_evaluations;
        budgets.per_run = o.evaluation_axis == EvaluationAxis::PerRun;
        budgets.floor_evaluations = res.evaluation_floor;
      }
      CompareRun run = run_one(o, seed, p, budgets);
      if (run.outcome == "interrupted") return;
      if (paired && p == reference) {
        dmia_done = true;
        for (const CompareEvent& e : run.events) {
          dmia_ms.push_back(e.wall_ms);
          dmia_evaluations.push_back(e.evaluations);
        }
      }
      done(std::move(run));
    }
  };
  if (o.jobs <= 1 || o.seeds.size() <= 1) {
    for (std::uint64_t seed : o.seeds) {
      if (interrupt_requested()) break;
      run_seed(seed, [&](CompareRun run) {
        res.runs.push_back(std::move(run));
        if (o.progress) o.progress(res.runs.size(), res.planned_runs);
      });
    }
  } else {
    // --jobs N: the seeds go to N threads, each seed's runs stay in order on one thread; the runs
    // are gathered in seed order, so the result is --jobs 1's (wall times apart). After a signal
    // no seed starts, and only the seeds before the first incomplete one are kept, as --jobs 1
    // keeps them.
    std::vector<std::vector<CompareRun>> by_seed(o.seeds.size());
    std::mutex mutex;
    std::size_t next = 0, finished = 0;
    std::exception_ptr failure;
    auto worker = [&] {
      for (;;) {
        std::size_t i = 0;
        {
          const std::lock_guard<std::mutex> lock(mutex);
          if (next >= o.seeds.size() || failure || interrupt_requested()) return;
          i = next++;
        }
        try {
          run_seed(o.seeds[i], [&](CompareRun run) {
            const std::lock_guard<std::mutex> lock(mutex);
            by_seed[i].push_back(std::move(run));
            ++finished;
            if (o.progress) o.progress(finished, res.planned_runs);
          });
        } catch (...) {
          const std::lock_guard<std::mutex> lock(mutex);
          if (!failure) failure = std::current_exception();
          return;
        }
      }
    };
    std::vector<std::thread> threads;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(o.jobs), o.seeds.size());
    threads.reserve(n);
    for (std::size_t t = 0; t < n; ++t) {
      try {
        threads.emplace_back(worker);
      } catch (const std::exception&) {
        break;  // the system refused a thread (ulimit -u, memory): the seeds go to those that exist
      }
    }
    if (threads.empty()) worker();  // not even one: the seeds run on this thread, in order
    for (std::thread& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
    for (std::vector<CompareRun>& runs : by_seed) {
      const bool whole = runs.size() == order.size();
      for (CompareRun& r : runs) res.runs.push_back(std::move(r));
      if (!whole) break;
    }
  }
  res.partial = res.runs.size() < res.planned_runs;
  for (const auto& p : o.planners) res.rows.push_back(aggregate(p, res.runs));
  res.pairs = pair_runs(o.planners, res.runs);
  return res;
}

}  // namespace dmiasim
