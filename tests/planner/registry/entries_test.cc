// The registry's entries (planner/factory.h, PlannerInfo): what each planner states once and
// who reads it -- the sweep grid (which keys change a run), the loop (R only to the planners that
// read it, the caps of each request), the tables (the hybrid note) and the loader (a registered
// planner named in a scenario file, with a section of its own handed to its factory).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include "../clonal/spec_params.h"
#include "core/error.h"
#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/simulation.h"
#include "sweep/grid.h"
#include "sweep/sweep.h"

namespace dmiasim {
namespace {

const char* kRoom = R"(
name: entries-room
seed: 1
max_steps: 60
lattice: {width: 12, height: 8}
robot: {start: [0, 0], goal: [11, 7]}
planner: {algorithm: astar}
output: {frames: none}
)";

/// A* underneath; keeps every request it was given and the planner section it was made with.
struct Seen {
  std::vector<PlanRequest> requests;
  std::map<std::string, PlannerSection> sections;
};

class RecordingPlanner final : public Planner {
 public:
  explicit RecordingPlanner(std::shared_ptr<Seen> seen) : seen_(std::move(seen)) {}
  std::string_view name() const override { return "recording"; }
  PlanResult solve(const PlanRequest& r) override {
    seen_->requests.push_back(r);
    return inner_.solve(r);
  }

 private:
  std::shared_ptr<Seen> seen_;
  AStarPlanner inner_;
};

/// Registers `info` under its name for the scope, with a factory that records into `seen`.
struct Registration {
  std::string name;
  Registration(PlannerInfo info, const std::shared_ptr<Seen>& seen) : name(info.name) {
    info.make = [seen](const PlannerSpec& spec, std::uint64_t) -> std::unique_ptr<Planner> {
      seen->sections = spec.sections;
      return std::make_unique<RecordingPlanner>(seen);
    };
    register_planner(std::move(info));
  }
  ~Registration() { unregister_planner(name); }
};

PlannerInfo named(const std::string& name) {
  PlannerInfo i;
  i.name = name;
  return i;
}

TEST(PlannerEntries, BuiltInPlannersInTheCliOrder) {
  EXPECT_EQ(planner_names(), (std::vector<std::string>{"dmia", "dmia-repair", "ais", "astar", "dstar-lite"}));
  for (const std::string& n : planner_names()) {
    const auto info = planner_info(n);
    ASSERT_TRUE(info.has_value()) << n;
    EXPECT_EQ(info->name, n);
    auto p = make_planner(n, PlannerSpec{}, 1);
    ASSERT_NE(p, nullptr) << n;
    EXPECT_EQ(p->name(), n);
  }
  EXPECT_FALSE(planner_info("nope").has_value());
}

TEST(PlannerEntries, EachPlannerStatesWhichKeysChangeItsRuns) {
  struct Row {
    const char* key;
    bool dmia, repair, ais, astar, dstar;
  };
  const Row rows[] = {
      {"planner.dmia.clones", true, true, false, false, false},
      {"planner.dmia", true, true, false, false, false},
      {"planner.dmia.splice_radius", false, true, false, false, false},
      {"planner.dmia.danger_radius", true, true, true, false, false},
      {"planner.dmia.max_radius", true, true, true, false, false},
      {"planner.ais.clones", false, false, true, false, false},
      {"planner.algorithm", true, true, true, true, true},
      {"seed", true, true, true, true, true},
      {"robot.speed_mps", true, true, true, true, true},
      {"obstacles[0].pose.position_m", true, true, true, true, true},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(planner_reads_key("dmia", r.key), r.dmia) << r.key;
    EXPECT_EQ(planner_reads_key("dmia-repair", r.key), r.repair) << r.key;
    EXPECT_EQ(planner_reads_key("ais", r.key), r.ais) << r.key;
    EXPECT_EQ(planner_reads_key("astar", r.key), r.astar) << r.key;
    EXPECT_EQ(planner_reads_key("dstar-lite", r.key), r.dstar) << r.key;
    EXPECT_EQ(key_applies(r.key, "dmia"), r.dmia) << r.key;  // the sweep grid asks the registry
  }
  // An unknown name reads no planner key but planner.algorithm.
  EXPECT_FALSE(planner_reads_key("nope", "planner.dmia.clones"));
  EXPECT_TRUE(planner_reads_key("nope", "planner.algorithm"));
  EXPECT_TRUE(planner_reads_key("nope", "seed"));
  // A registered planner reads its own section, and no built-in planner reads it.
  const auto seen = std::make_shared<Seen>();
  Registration reg(named("rec"), seen);
  EXPECT_TRUE(key_applies("planner.rec.depth", "rec"));
  EXPECT_TRUE(key_applies("planner.rec", "rec"));
  EXPECT_FALSE(key_applies("planner.recx", "rec"));
  EXPECT_FALSE(key_applies("planner.dmia.danger_radius", "rec"));
  EXPECT_FALSE(key_applies("planner.rec.depth", "dmia"));
  EXPECT_FALSE(key_applies("planner.rec.depth", "astar"));
}

TEST(PlannerEntries, OnlyTheHybridCarriesANote) {
  EXPECT_NE(planner_note("dmia-repair").find("hybrid"), std::string::npos);
  for (const char* n : {"dmia", "ais", "astar", "dstar-lite", "nope"}) EXPECT_EQ(planner_note(n), "") << n;
  const auto seen = std::make_shared<Seen>();
  PlannerInfo i = named("noted");
  i.note = "noted is a made-up planner";
  Registration reg(std::move(i), seen);
  EXPECT_EQ(planner_note("noted"), "noted is a made-up planner");
}

TEST(PlannerEntries, RequestsCarryRadiusOnlyToPlannersThatReadIt) {
  const Overrides ov = {{"planner.dmia.danger_radius", "7"}};
  const auto reads = std::make_shared<Seen>();
  const auto ignores = std::make_shared<Seen>();
  PlannerInfo quiet = named("rec-no-r");
  quiet.reads_danger_radius = false;
  Registration a(named("rec-r"), reads);
  Registration b(std::move(quiet), ignores);
  EXPECT_FALSE(planner_reads_danger_radius("astar"));
  EXPECT_FALSE(planner_reads_danger_radius("dstar-lite"));
  EXPECT_TRUE(planner_reads_danger_radius("dmia"));
  EXPECT_TRUE(planner_reads_danger_radius("ais"));
  EXPECT_TRUE(planner_reads_danger_radius("an-object-nobody-registered"));
  for (const auto& [name, seen, want] : {std::tuple{"rec-r", reads, 7}, std::tuple{"rec-no-r", ignores, 0}}) {
    Overrides o = ov;
    o.emplace_back("planner.algorithm", name);
    const Model m = compile(load_scenario_text_with_planners(kRoom, "room.yaml", ".", o));
    Simulation sim(m, make_scenario_planner(m));
    sim.run();
    EXPECT_EQ(sim.state().outcome, Outcome::Reached) << name;
    ASSERT_FALSE(seen->requests.empty()) << name;
    for (const PlanRequest& r : seen->requests) EXPECT_EQ(r.danger.radius, want) << name;
    // The event log keeps the scenario's R either way (events.jsonl does not change).
    EXPECT_EQ(sim.events().front().danger.radius, 7) << name;
  }
}

TEST(PlannerEntries, TheLoopTakesEachRequestsCapsFromTheEntry) {
  const auto seen = std::make_shared<Seen>();
  PlannerInfo i = named("capped");
  i.termination = [](const PlannerSpec& s) {
    Termination t;
    t.budget_ms = 250.0;
    t.max_iterations = dmia_of(s).max_generations + 1;
    return t;
  };
  Registration reg(std::move(i), seen);
  const Model m = compile(load_scenario_text_with_planners(
      kRoom, "room.yaml", ".", {{"planner.algorithm", "capped"}, {"planner.dmia.max_generations", "41"}}));
  Simulation sim(m, make_scenario_planner(m));
  sim.run();
  ASSERT_FALSE(seen->requests.empty());
  EXPECT_DOUBLE_EQ(seen->requests.front().termination.budget_ms, 250.0);
  EXPECT_EQ(seen->requests.front().termination.max_iterations, 42);
  // The built-in entries: the clonal planners' caps from their own section, none for A*.
  PlannerSpec ps;
  ps.params["dmia"].set("max_generations", 17);
  ps.params["dmia"].set("budget_ms", 5.0);
  ps.params["ais"].set("max_generations", 23);
  EXPECT_EQ(planner_termination("dmia", ps).max_iterations, 17);
  EXPECT_EQ(planner_termination("dmia-repair", ps).max_iterations, 17);
  EXPECT_DOUBLE_EQ(planner_termination("dmia", ps).budget_ms, 5.0);
  EXPECT_EQ(planner_termination("ais", ps).max_iterations, 23);
  EXPECT_EQ(planner_termination("astar", ps).max_iterations, Termination{}.max_iterations);
  EXPECT_EQ(planner_termination("nope", ps).max_iterations, Termination{}.max_iterations);
}

const char* kOwnSection = R"(
name: own-section
max_steps: 60
lattice: {width: 12, height: 8}
robot: {start: [0, 0], goal: [11, 7]}
planner:
  algorithm: rec
  rec: {depth: 3, label: "7", ratio: 0.5, on: true, widths: [1, 2], nested: {k: x}}
output: {frames: none}
)";

TEST(PlannerEntries, ARegisteredPlannerIsNamedInTheFileAndGetsItsOwnSection) {
  // Not registered: its section is an unknown key, and its name an unknown planner, as before.
  try {
    (void)load_scenario_text_with_planners(kOwnSection, "own.yaml", ".", {});
    ADD_FAILURE() << "an unregistered planner's section was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "planner.rec");
    EXPECT_EQ(e.loc().line, 8);
  }
  try {
    (void)load_scenario_text_with_planners(kRoom, "room.yaml", ".", {{"planner.algorithm", "rec"}});
    ADD_FAILURE() << "an unregistered planner was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "planner.algorithm");
  }
  const auto seen = std::make_shared<Seen>();
  Registration reg(named("rec"), seen);
  const ScenarioSpec spec =
      load_scenario_text_with_planners(kOwnSection, "own.yaml", ".", {{"planner.rec.depth", "5"}});
  EXPECT_EQ(spec.planner.algorithm, "rec");
  ASSERT_EQ(spec.planner.sections.count("rec"), 1u);
  const nlohmann::json j = nlohmann::json::parse(spec.planner.sections.at("rec").json);
  EXPECT_EQ(j["depth"], 5);    // the override, checked like the file's own keys
  EXPECT_EQ(j["label"], "7");  // quoted: a string
  EXPECT_EQ(j["ratio"], 0.5);
  EXPECT_EQ(j["on"], true);
  EXPECT_EQ(j["widths"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["nested"]["k"], "x");
  EXPECT_EQ(spec.planner.sections.at("rec").loc.file, "own.yaml");
  EXPECT_EQ(spec.planner.sections.at("rec").loc.line, 8);
  EXPECT_EQ(spec_to_json(spec)["planner"]["rec"], j);  // the effective scenario keeps it
  // The factory gets the section; the run goes as any other.
  const Model m = compile(spec);
  Simulation sim(m, make_scenario_planner(m));
  sim.run();
  EXPECT_EQ(sim.state().outcome, Outcome::Reached);
  ASSERT_EQ(seen->sections.count("rec"), 1u);
  EXPECT_EQ(seen->sections.at("rec").json, spec.planner.sections.at("rec").json);
  // A section of a registered planner may stand beside another algorithm (a sweep over both).
  const ScenarioSpec other =
      load_scenario_text_with_planners(kOwnSection, "own.yaml", ".", {{"planner.algorithm", "astar"}});
  EXPECT_EQ(other.planner.algorithm, "astar");
  EXPECT_EQ(other.planner.sections.count("rec"), 1u);
  // A section no planner owns is still an unknown key.
  EXPECT_THROW((void)load_scenario_text_with_planners(kRoom, "room.yaml", ".", {{"planner.recx.depth", "1"}}),
               InputError);
  // Without the registered names (a catalogue that leaves them out) the loader refuses the section.
  PlannerCatalog builtin_only = planner_catalog();
  builtin_only.raw.clear();
  EXPECT_THROW((void)load_scenario_text(kOwnSection, "own.yaml", ".", {}, builtin_only), InputError);
}

TEST(PlannerEntries, ASweepRunsARegisteredPlannerAndDropsRunsThatDifferOnlyInItsSection) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("planner_entries_sweep-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scenario = dir / "own.yaml";
  std::ofstream(scenario) << kOwnSection;
  const auto seen = std::make_shared<Seen>();
  Registration reg(named("rec"), seen);
  SweepOptions o;
  o.scenario = scenario.string();
  o.sets = {"planner.algorithm=rec,astar", "planner.rec.depth=1,2"};
  o.out_dir = (dir / "sweep").string();
  std::ostringstream out, err;
  ASSERT_EQ(run_sweep(o, out, err), 0) << err.str();
  std::ifstream results(dir / "sweep" / "results.jsonl");
  std::set<std::string> planners_depths;
  std::string line;
  int lines = 0;
  while (std::getline(results, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ++lines;
    EXPECT_EQ(j["summary"]["outcome"], "reached") << line;
    const std::string depth = j["params"].contains("planner.rec.depth") ? j["params"]["planner.rec.depth"].dump() : "-";
    planners_depths.insert(j["summary"]["planner"].get<std::string>() + ":" + depth);
  }
  // rec reads planner.rec.depth: two runs; astar does not: its two combinations are one run.
  EXPECT_EQ(lines, 3);
  EXPECT_EQ(planners_depths, (std::set<std::string>{"rec:\"1\"", "rec:\"2\"", "astar:-"}));
  EXPECT_EQ(seen->sections.count("rec"), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dmiasim

namespace dmiasim {
namespace {

TEST(PlannerEntries, TheLoaderReadsTheSectionsTheEntriesState) {
  const PlannerCatalog c = planner_catalog();
  EXPECT_EQ(c.default_name, planner_names().front());
  EXPECT_EQ(c.names.size(), planner_names().size());  // no planner registered here
  // Each checked section is one entry's own, and a loaded scenario holds each, defaulted.
  const ScenarioSpec s = load_scenario_text(kRoom, "room.yaml", ".", {{"planner.ais.clones", "9"}});
  ASSERT_FALSE(c.sections.empty());
  for (const SectionSchema& schema : c.sections) {
    ASSERT_TRUE(planner_section(schema.name).has_value()) << schema.name;
    ASSERT_EQ(s.planner.params.count(schema.name), 1u) << schema.name;
    EXPECT_EQ(s.planner.params.at(schema.name).values.size(), schema.keys.size()) << schema.name;
  }
  EXPECT_EQ(ais_of(s.planner).clones, 9);
  EXPECT_EQ(s.planner.params.at("ais").given.count("clones"), 1u);
  EXPECT_EQ(s.planner.params.at("ais").given.at("clones").file, "--set");
}

TEST(PlannerEntries, ASpecBuiltInCodeIsWrittenAsItsLoadedTwin) {
  // complete_planner_spec() gives a spec built in code what the loader gives a file that leaves
  // the planner out: the default algorithm and every section at its defaults.
  const ScenarioSpec loaded = load_scenario_text(kRoom, "room.yaml", ".");
  ScenarioSpec built = loaded;
  built.planner = PlannerSpec{};
  const nlohmann::json a = spec_to_json(loaded), b = spec_to_json(complete_planner_spec(built));
  for (const SectionSchema& schema : planner_catalog().sections) {
    EXPECT_EQ(a["planner"][schema.name], b["planner"][schema.name]) << schema.name;
  }
  EXPECT_EQ(a["planner"]["algorithm"], "astar");  // kRoom names it
  EXPECT_EQ(b["planner"]["algorithm"], default_planner_name());
  EXPECT_EQ(scenario_danger_radius(built.planner), scenario_danger_radius(loaded.planner));
}

TEST(PlannerEntries, ThePropertiesOthersUsedToTestNamesFor) {
  const std::vector<std::pair<std::string, std::string>> pairs = budget_pairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs.front(), std::make_pair(std::string("dmia"), std::string("ais")));
  PlannerSpec ps;
  ps.params["ais"].set("clones", 20);
  EXPECT_EQ(planner_evaluation_floor("ais", ps), 21);
  EXPECT_EQ(planner_evaluation_floor("astar", ps), 1);
  for (const char* name : {"dmia", "dmia-repair", "ais"}) EXPECT_TRUE(planner_draws_danger_area(name)) << name;
  for (const char* name : {"astar", "dstar-lite", "nope"}) EXPECT_FALSE(planner_draws_danger_area(name)) << name;
  EXPECT_EQ(exact_planner_names(), (std::vector<std::string>{"astar", "dstar-lite"}));
  EXPECT_TRUE(planner_info("dstar-lite")->incremental);
  EXPECT_FALSE(planner_info("astar")->incremental);
  ps.params["dmia"].set("danger_radius", 6);
  EXPECT_EQ(scenario_danger_radius(ps), 6);
  EXPECT_EQ(scenario_danger_radius(PlannerSpec{}), 4);
  // An empty algorithm is the default planner's.
  EXPECT_EQ(planner_info("")->name, default_planner_name());
}

}  // namespace
}  // namespace dmiasim
