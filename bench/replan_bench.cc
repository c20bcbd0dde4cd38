// Replans in the closed loop against A* from scratch on the same requests. Runs a scenario (the
// scaling study's, tools/scaling-scenario N) with each named planner over the given seeds, as
// `dmiasim compare` does, and times every planning event of the loop in CPU time of the calling
// thread. After each event a fresh A* (plan_exact) is run on the very same request, so every
// replan has its own from-scratch reference on the same lattice and start. Prints, per planner
// and seed, the replans' median CPU time against the paired A*'s, the median search work
// (iterations: expansions for the exact planners) and, for D* Lite, its fresh searches; then the
// same over all seeds pooled. The load average is printed before and after.
//
// Usage: replan_bench SCENARIO [SEEDS (1-3 or 1,4,7)] [PLANNERS (dstar-lite,dmia-repair)] [KEY=VALUE,...]
// (the last: scenario overrides, as `dmiasim compare --set` takes them)
// Under callgrind, only the planner's own replans are instrumented (first plans and the paired
// A* are not), so `valgrind --tool=callgrind --instr-atstart=no build/release/bench/replan_bench
// ...` counts the instructions of the replans alone; REPLAN_BENCH_INSTRUMENT=astar instruments
// the paired A* searches of the replans instead, REPLAN_BENCH_INSTRUMENT=first the planner's
// first plan alone.
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else  // no valgrind headers: nothing to instrument
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/dstar_lite/dstar_lite.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/simulation.h"

namespace {

using namespace dmiasim;

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct EventRecord {
  double cpu_ms = 0.0, astar_cpu_ms = 0.0;
  long iterations = 0, astar_iterations = 0;
  long exact_searches = 0;
  long local_searches = 0;
  long fresh_searches = 0;  // D* Lite: searches started afresh during this event
};

enum class Instrument { Planner, AStar, First };

// Wraps the loop's planner: times each of its events, then runs the paired fresh A*.
class PairedPlanner final : public Planner {
 public:
  PairedPlanner(std::unique_ptr<Planner> inner, std::vector<EventRecord>& out, Instrument what)
      : inner_(std::move(inner)), out_(out), what_(what) {}
  std::string_view name() const override { return inner_->name(); }
  void reset() override { inner_->reset(); }
  PlanResult solve(const PlanRequest& request) override {
    const bool replan = !out_.empty();
    auto* dstar = dynamic_cast<DStarLitePlanner*>(inner_.get());
    const long fresh_before = dstar ? dstar->fresh_searches() : 0;
    EventRecord e;
    const bool mine = replan ? what_ == Instrument::Planner : what_ == Instrument::First;
    if (mine) CALLGRIND_START_INSTRUMENTATION;
    double t0 = thread_cpu_ms();
    PlanResult r = inner_->solve(request);
    e.cpu_ms = thread_cpu_ms() - t0;
    if (mine) CALLGRIND_STOP_INSTRUMENTATION;
    e.iterations = r.iterations;
    e.exact_searches = r.exact_searches;
    e.local_searches = r.local_searches;
    e.fresh_searches = dstar ? dstar->fresh_searches() - fresh_before : 0;
    if (replan && what_ == Instrument::AStar) CALLGRIND_START_INSTRUMENTATION;
    t0 = thread_cpu_ms();
    const PlanResult a = plan_exact(*request.lattice, *request.cost, request.start, request.goal);
    e.astar_cpu_ms = thread_cpu_ms() - t0;
    if (replan && what_ == Instrument::AStar) CALLGRIND_STOP_INSTRUMENTATION;
    e.astar_iterations = a.iterations;
    out_.push_back(e);
    return r;
  }

 private:
  std::unique_ptr<Planner> inner_;
  std::vector<EventRecord>& out_;
  Instrument what_;
};

std::vector<std::uint64_t> parse_seeds(const std::string& s) {
  std::vector<std::uint64_t> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      out.push_back(std::stoull(part));
    } else {
      const auto a = std::stoull(part.substr(0, dash)), b = std::stoull(part.substr(dash + 1));
      for (auto k = a; k <= b; ++k) out.push_back(k);
    }
  }
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) out.push_back(part);
  return out;
}

/// One table row: the replans' median CPU time against the paired A*'s, their median work, and
/// D* Lite's fresh searches, the hybrid's exact ones and its median local searches.
void print_row(const std::string& planner, const std::string& seed, const std::vector<EventRecord>& replans) {
  std::vector<double> ms, ams, it, ait, loc;
  long fresh = 0, exact = 0;
  for (const EventRecord& e : replans) {
    ms.push_back(e.cpu_ms);
    ams.push_back(e.astar_cpu_ms);
    it.push_back(static_cast<double>(e.iterations));
    ait.push_back(static_cast<double>(e.astar_iterations));
    fresh += e.fresh_searches;
    exact += e.exact_searches;
    loc.push_back(static_cast<double>(e.local_searches));
  }
  const double m = median(ms), am = median(ams);
  std::printf("%-12s %5s %7zu %12.3f %12.3f %7.2f %10.0f %10.0f %6ld %6ld %7.0f\n", planner.c_str(), seed.c_str(),
              ms.size(), m, am, am > 0 ? m / am : 0.0, median(it), median(ait), fresh, exact, median(loc));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: replan_bench SCENARIO [SEEDS] [PLANNERS]\n");
    return 2;
  }
  const std::string scenario = argv[1];
  const char* inst = std::getenv("REPLAN_BENCH_INSTRUMENT");
  const std::string inst_s = inst ? inst : "";
  const Instrument what = inst_s == "astar"   ? Instrument::AStar
                          : inst_s == "first" ? Instrument::First
                                              : Instrument::Planner;
  std::printf("replan_bench %s, load average %s\n", scenario.c_str(), load_average().c_str());
  std::printf("%-12s %5s %7s %12s %12s %7s %10s %10s %6s %6s %7s\n", "planner", "seed", "replans", "replan ms",
              "A* fresh ms", "ratio", "iters", "A* iters", "fresh", "exact", "local");
  std::map<std::string, std::vector<EventRecord>> pooled;
  try {
    const std::vector<std::uint64_t> seeds = parse_seeds(argc > 2 ? argv[2] : "1-3");
    const std::vector<std::string> planners = split(argc > 3 ? argv[3] : "dstar-lite,dmia-repair");
    const std::vector<std::string> sets = argc > 4 ? split(argv[4]) : std::vector<std::string>{};
    for (const std::string& name : planners) {
      for (const std::uint64_t seed : seeds) {
        Overrides ov;
        ov.emplace_back("seed", std::to_string(seed));
        ov.emplace_back("planner.algorithm", name);
        for (const std::string& kv : sets) {
          const auto eq = kv.find('=');
          if (eq == std::string::npos) throw std::runtime_error("override without '=': " + kv);
          ov.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
        }
        ScenarioSpec spec = load_scenario_file(scenario, ov);
        spec.output.frames = FramesMode::None;
        spec.output.dump_lattice = false;
        const Model model = compile(std::move(spec));
        std::unique_ptr<Planner> inner = make_planner(name, model.spec.planner, model.spec.seed);
        if (!inner) throw std::runtime_error("unknown planner " + name);
        std::vector<EventRecord> events;
        Simulation sim(model, std::make_unique<PairedPlanner>(std::move(inner), events, what));
        sim.run();
        // The first event is the first plan, not a replan.
        const std::vector<EventRecord> replans(events.begin() + (events.empty() ? 0 : 1), events.end());
        print_row(name, std::to_string(seed), replans);
        pooled[name].insert(pooled[name].end(), replans.begin(), replans.end());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replan_bench: %s\n", e.what());
    return 2;
  }
  for (const auto& [name, events] : pooled) print_row(name, "all", events);
  std::printf("load average %s\n", load_average().c_str());
  return 0;
}
