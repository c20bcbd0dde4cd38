#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "core/error.h"
#ifdef DMIASIM_TEST_RUN_COMMAND
#include "app/compare_command.h"
#include "app/run_command.h"
#endif
#include "lattice/lattice.h"
#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/outputs.h"
#include "sim/simulation.h"
#include "study/compare_report.h"

namespace dmiasim {
namespace {

const char* kRoom = R"(
name: registry-room
seed: 1
max_steps: 60
lattice: {width: 12, height: 8}
robot: {start: [0, 0], goal: [11, 7]}
planner: {algorithm: astar}
output: {frames: none}
)";

/// Answers with A* but claims a made-up cost, or with a path through everything, or throws at call n.
class TestPlanner final : public Planner {
 public:
  enum class Mode { LyingCost, StraightThrough, ThrowsAt };
  TestPlanner(Mode mode, int throw_at = 0) : mode_(mode), throw_at_(throw_at) {}
  std::string_view name() const override { return "inner-name"; }
  PlanResult solve(const PlanRequest& r) override {
    ++calls_;
    if (mode_ == Mode::ThrowsAt && calls_ == throw_at_) throw PlannerError("boom at call " + std::to_string(calls_));
    PlanResult res = plan_exact(*r.lattice, *r.cost, r.start, r.goal);
    if (mode_ == Mode::StraightThrough) {
      res.path.clear();
      for (int i = 0; r.start.x + i <= r.goal.x; ++i) res.path.push_back({r.start.x + i, r.start.y});
      res.status = PlanStatus::Exact;
    }
    res.cost.total = 0.0;  // a claim the checking adapter must not believe
    return res;
  }

 private:
  Mode mode_;
  int throw_at_;
  int calls_ = 0;
};

struct Registration {
  std::string name;
  Registration(std::string n, TestPlanner::Mode mode, int throw_at = 0) : name(std::move(n)) {
    register_planner(name, [mode, throw_at](const PlannerSpec&, std::uint64_t) {
      return std::make_unique<TestPlanner>(mode, throw_at);
    });
  }
  ~Registration() { unregister_planner(name); }
};

bool listed(const std::string& name) {
  const auto names = planner_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST(PlannerRegistry, RegisteredNamesJoinTheBuiltInOnesAndLeave) {
  EXPECT_FALSE(listed("lying"));
  {
    Registration reg("lying", TestPlanner::Mode::LyingCost);
    EXPECT_TRUE(listed("lying"));
    EXPECT_TRUE(is_registered_planner("lying"));
    EXPECT_FALSE(is_registered_planner("astar"));
    const auto names = planner_names();
    EXPECT_EQ(names.back(), "lying");
    EXPECT_EQ(names.front(), "dmia");
    auto p = make_planner("lying", PlannerSpec{}, 1);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->name(), "lying");  // the registered name, whatever the class calls itself
  }
  EXPECT_FALSE(listed("lying"));
  EXPECT_EQ(make_planner("lying", PlannerSpec{}, 1), nullptr);
  EXPECT_FALSE(unregister_planner("lying"));
  EXPECT_FALSE(unregister_planner("astar"));
}

TEST(PlannerRegistry, RefusesBuiltInAndUnsafeNames) {
  const auto f = [](const PlannerSpec&, std::uint64_t) -> std::unique_ptr<Planner> { return std::make_unique<AStarPlanner>(); };
  for (const char* bad : {"astar", "dmia", "dmia-repair", "ais", "dstar-lite", "", "a,b", "a b", "x/y"}) {
    EXPECT_THROW(register_planner(bad, f), std::invalid_argument) << bad;
  }
  EXPECT_THROW(register_planner("empty-factory", PlannerFactory{}), std::invalid_argument);
}

TEST(PlannerRegistry, AnswersAreRescoredAndInvalidPathsAreInfeasible) {
  const Model m = compile(load_scenario_text(kRoom, "room.yaml", "."));
  Lattice lat(m.width, m.height, m.cell_m);
  lat.set_static({5, 0}, true);
  PlanRequest r;
  r.lattice = &lat;
  r.cost = &m.spec.cost;
  r.start = {0, 0};
  r.goal = {11, 0};
  const PlanResult exact = plan_exact(lat, m.spec.cost, r.start, r.goal);
  {
    Registration reg("lying", TestPlanner::Mode::LyingCost);
    const PlanResult a = make_planner("lying", m.spec.planner, 1)->solve(r);
    EXPECT_EQ(a.status, PlanStatus::Exact);
    EXPECT_DOUBLE_EQ(a.cost.total, exact.cost.total);  // recomputed, not the claimed 0
  }
  {
    Registration reg("through", TestPlanner::Mode::StraightThrough);
    const PlanResult b = make_planner("through", m.spec.planner, 1)->solve(r);
    EXPECT_EQ(b.status, PlanStatus::Infeasible);  // (5, 0) is occupied: shown, never driven
    EXPECT_GT(b.cost.total, 0.0);
  }
}

TEST(PlannerRegistry, LoaderHelpersSetARegisteredNameAfterLoading) {
  const Overrides ov = {{"planner.algorithm", "lying"}, {"seed", "4"}};
  EXPECT_THROW(load_scenario_text_with_planners(kRoom, "room.yaml", ".", ov), InputError);  // not registered
  Registration reg("lying", TestPlanner::Mode::LyingCost);
  const ScenarioSpec s = load_scenario_text_with_planners(kRoom, "room.yaml", ".", ov);
  EXPECT_EQ(s.planner.algorithm, "lying");
  EXPECT_EQ(s.seed, 4u);
  // A later built-in override wins, as overrides do.
  const ScenarioSpec t = load_scenario_text_with_planners(kRoom, "room.yaml", ".", {{"planner.algorithm", "lying"}, {"planner.algorithm", "ais"}});
  EXPECT_EQ(t.planner.algorithm, "ais");
}

/// A plugin's section: `planner.tuned` with an integer depth in [1, 10] (default 3) and a mode name.
SectionSchema tuned_schema() {
  SectionSchema s;
  s.name = "tuned";
  s.help = "a test planner's own section";
  ParamKey depth;
  depth.name = "depth";
  depth.type = ParamType::Int;
  depth.default_value = 3LL;
  depth.int_lo = 1;
  depth.int_hi = 10;
  depth.help = "how deep";
  ParamKey mode;
  mode.name = "mode";
  mode.type = ParamType::Name;
  mode.default_value = std::string("fast");
  mode.names = {"fast", "careful"};
  mode.noun = "mode";
  mode.help = "how";
  s.keys = {depth, mode};
  return s;
}

TEST(PlannerRegistry, ARegisteredSchemaChecksTheSectionLikeABuiltInOne) {
  long long seen_depth = -1;
  std::string seen_mode;
  PlannerInfo info;
  info.name = "tuned";
  info.section = tuned_schema();
  info.make = [&](const PlannerSpec& spec, std::uint64_t) {
    const ParamSection& p = spec.params.at("tuned");
    seen_depth = p.integer("depth");
    seen_mode = p.name("mode");
    return std::make_unique<TestPlanner>(TestPlanner::Mode::LyingCost);
  };
  register_planner(info);
  struct Unregister {
    ~Unregister() { unregister_planner("tuned"); }
  } unregister;

  const auto with_section = [&](const std::string& section) {
    std::string text = kRoom;
    const std::string from = "planner: {algorithm: astar}";
    text.replace(text.find(from), from.size(), "planner:\n  algorithm: tuned\n" + section);
    return text;
  };
  // Out of range: the file's line and column, the key path and the range, as for a built-in key.
  try {
    load_scenario_text_with_planners(with_section("  tuned: {depth: 20}"), "room.yaml", ".");
    FAIL() << "depth 20 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().file, "room.yaml");
    EXPECT_EQ(e.loc().line, 9);
    EXPECT_NE(std::string(e.what()).find("planner.tuned.depth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1, 10]"), std::string::npos) << e.what();
  }
  // An unknown key and a name outside the list are refused too, the override path included.
  EXPECT_THROW(load_scenario_text_with_planners(with_section("  tuned: {dept: 2}"), "room.yaml", "."), InputError);
  try {
    load_scenario_text_with_planners(with_section(""), "room.yaml", ".", {{"planner.tuned.mode", "slow"}});
    FAIL() << "mode slow was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().file, "--set");
    EXPECT_NE(std::string(e.what()).find("careful"), std::string::npos) << e.what();
  }
  // Given values reach the factory; missing ones take the schema's defaults; the section is not raw.
  const ScenarioSpec given =
      load_scenario_text_with_planners(with_section("  tuned: {depth: 7, mode: careful}"), "room.yaml", ".");
  EXPECT_EQ(given.planner.sections.count("tuned"), 0u);
  EXPECT_EQ(given.planner.params.at("tuned").integer("depth"), 7);
  const ScenarioSpec defaulted = load_scenario_text_with_planners(with_section(""), "room.yaml", ".");
  EXPECT_EQ(defaulted.planner.params.at("tuned").integer("depth"), 3);
  EXPECT_EQ(defaulted.planner.params.at("tuned").name("mode"), "fast");
  // The effective scenario echoes it, and reading the echo back gives the same values.
  const nlohmann::json echo = spec_to_json(given);
  EXPECT_EQ(echo["planner"]["tuned"]["depth"], 7) << echo.dump();
  EXPECT_EQ(echo["planner"]["tuned"]["mode"], "careful") << echo.dump();
  const ScenarioSpec again = load_scenario_text_with_planners(echo.dump(), "echo.json", ".");
  EXPECT_EQ(again.planner.params.at("tuned").integer("depth"), 7);
  const Model m = compile(given);
  Simulation sim(m, make_scenario_planner(m));
  EXPECT_EQ(seen_depth, 7);
  EXPECT_EQ(seen_mode, "careful");
}

TEST(PlannerRegistry, RefusesASchemaTheLoaderCouldNotApply) {
  const auto refused = [](const std::function<void(SectionSchema&)>& spoil) {
    PlannerInfo info;
    info.name = "tuned";
    info.section = tuned_schema();
    spoil(*info.section);
    info.make = [](const PlannerSpec&, std::uint64_t) {
      return std::make_unique<TestPlanner>(TestPlanner::Mode::LyingCost);
    };
    try {
      register_planner(info);
    } catch (const std::invalid_argument&) {
      return !is_registered_planner("tuned");
    }
    unregister_planner("tuned");
    return false;
  };
  EXPECT_TRUE(refused([](SectionSchema& s) { s.name = "other"; }));
  EXPECT_TRUE(refused([](SectionSchema& s) { s.keys[1].name = "depth"; }));
  EXPECT_TRUE(refused([](SectionSchema& s) { s.keys[0].name = "a.b"; }));
  EXPECT_TRUE(refused([](SectionSchema& s) { s.keys[0].default_value = 11LL; }));
  EXPECT_TRUE(refused([](SectionSchema& s) { s.keys[0].default_value = 2.5; }));
  EXPECT_TRUE(refused([](SectionSchema& s) { s.keys[1].default_value = std::string("slow"); }));
  EXPECT_TRUE(refused([](SectionSchema& s) { s.keys[0].at_least = "mode"; }));
  EXPECT_FALSE(refused([](SectionSchema&) {}));
}

TEST(PlannerRegistry, RegisteredPlannerRunsInTheLoopUnderItsName) {
  Registration reg("lying", TestPlanner::Mode::LyingCost);
  const Model m = compile(load_scenario_text_with_planners(kRoom, "room.yaml", ".", {{"planner.algorithm", "lying"}}));
  Simulation sim(m, make_scenario_planner(m));
  sim.run();
  EXPECT_EQ(sim.state().outcome, Outcome::Reached);
  ASSERT_FALSE(sim.events().empty());
  EXPECT_EQ(sim.events()[0].planner, "lying");
  EXPECT_GT(sim.events()[0].result.cost.total, 0.0);
  EXPECT_EQ(summary_json(sim, "t")["planner"], "lying");
  EXPECT_FALSE(summary_json(sim, "t").contains("error"));
}

TEST(PlannerRegistry, PlannerErrorEndsTheRunAndKeepsWhatCameBefore) {
  // movers-replan replans often: the planner throws at its third call.
  Registration reg("throws", TestPlanner::Mode::ThrowsAt, 3);
  const std::string file = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml";
  const Model m = compile(load_scenario_file_with_planners(file, {{"planner.algorithm", "throws"}}));
  Simulation sim(m, make_scenario_planner(m));
  sim.run();
  EXPECT_EQ(sim.state().outcome, Outcome::PlannerError);
  EXPECT_EQ(to_string(sim.state().outcome), "planner_error");
  EXPECT_EQ(sim.state().error, "boom at call 3");
  EXPECT_EQ(sim.events().size(), 2u);
  EXPECT_TRUE(sim.done());
  EXPECT_FALSE(sim.step());
  const auto j = summary_json(sim, "t");
  EXPECT_EQ(j["outcome"], "planner_error");
  EXPECT_EQ(j["error"], "boom at call 3");
}

TEST(PlannerRegistry, CompareRunsRegisteredPlannersBesideBuiltInOnes) {
  Registration lying("lying", TestPlanner::Mode::LyingCost);
  Registration throws("throws", TestPlanner::Mode::ThrowsAt, 2);
  CompareOptions o;
  o.scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml";
  o.planners = parse_planner_list("astar,lying,throws");
  o.seeds = {1, 2};
  const CompareResult res = run_compare(o);
  ASSERT_EQ(res.rows.size(), 3u);
  const CompareRow& a = res.rows[0];
  const CompareRow& l = res.rows[1];
  const CompareRow& t = res.rows[2];
  EXPECT_EQ(l.planner, "lying");
  EXPECT_EQ(l.events, a.events);  // the same obstacle motion, the same (exact) answers
  EXPECT_DOUBLE_EQ(*l.f, *a.f);
  EXPECT_DOUBLE_EQ(*l.ratio_mean, 1.0);
  EXPECT_EQ(t.reached, 0);  // every run ended at its planner's error
  for (const CompareRun& r : res.runs) {
    if (r.planner == "throws") {
      EXPECT_EQ(r.outcome, "planner_error");
    }
  }
}

#ifdef DMIASIM_TEST_RUN_COMMAND
TEST(PlannerRegistry, RunCommandTakesARegisteredNameAndExitsThreeOnItsError) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dmiasim_registry_run_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Registration ok("lying", TestPlanner::Mode::LyingCost);
  Registration bad("throws", TestPlanner::Mode::ThrowsAt, 3);
  RunOptions o;
  o.scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml";
  o.frames = "none";
  o.quiet = true;
  o.planner = "lying";
  o.out_dir = (dir / "ok").string();
  EXPECT_EQ(run_scenario(o), kExitOk);
  o.planner = "throws";
  o.out_dir = (dir / "bad").string();
  EXPECT_EQ(run_scenario(o), kExitInternal);
  std::ifstream f(dir / "bad" / "summary.json");
  std::stringstream text;
  text << f.rdbuf();
  const auto j = nlohmann::json::parse(text.str());
  EXPECT_EQ(j["outcome"], "planner_error");
  EXPECT_EQ(j["planner"], "throws");
  EXPECT_EQ(j["error"], "boom at call 3");
  o.planner = "nope";
  o.out_dir = (dir / "nope").string();
  EXPECT_EQ(run_scenario(o), kExitBadInput);
  EXPECT_FALSE(fs::exists(dir / "nope"));
  fs::remove_all(dir);
}

TEST(PlannerRegistry, CompareCommandWritesItsTablesAndExitsThreeWhenAPlannerThrew) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dmiasim_registry_compare_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Registration bad("throws", TestPlanner::Mode::ThrowsAt, 2);
  CompareCommandOptions o;
  o.scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml";
  o.planners = "astar,throws";
  o.seeds = "1-2";
  o.out_dir = (dir / "cmp").string();
  o.quiet = true;
  std::ostringstream out, err;
  EXPECT_EQ(run_compare_command(o, out, err), kExitInternal);
  EXPECT_NE(err.str().find("throws, seed 1: planner_error: boom at call 2"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("throws, seed 2: planner_error: boom at call 2"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("2 of 4 runs ended with an error"), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find("astar, seed"), std::string::npos) << err.str();
  std::ifstream f(dir / "cmp" / "compare.json");
  ASSERT_TRUE(f.good());
  std::stringstream text;
  text << f.rdbuf();
  const auto j = nlohmann::json::parse(text.str());
  int errors = 0;
  for (const auto& r : j["runs"]) {
    if (r["planner"] == "throws") {
      EXPECT_EQ(r["outcome"], "planner_error");
      EXPECT_EQ(r["error"], "boom at call 2");
      ++errors;
    } else {
      EXPECT_FALSE(r.contains("error"));
    }
  }
  EXPECT_EQ(errors, 2);
  // Without the failing planner the same command succeeds.
  o.planners = "astar";
  o.force = true;
  std::ostringstream out2, err2;
  EXPECT_EQ(run_compare_command(o, out2, err2), kExitOk) << err2.str();
  fs::remove_all(dir);
}
#endif

}  // namespace
}  // namespace dmiasim
