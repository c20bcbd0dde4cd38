// SIGINT/SIGTERM that arrive while a planner is inside one long planning event: the real binary must end promptly with
// 130/143 and keep its outputs, instead of finishing an event that runs for minutes. These pass once the planners poll
// Termination::interrupted() (src/planner/planner.h); until then they fail (they are not skipped).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

// The first DMIA-PP event alone would run for over ten minutes: no stall stop, no budget.
constexpr const char* kLongDmia = R"(name: long-dmia
lattice: {width: 64, height: 64}
robot: {start: [0, 0], goal: [63, 63]}
planner:
  algorithm: dmia
  dmia: {stall_generations: 10000000, max_generations: 10000000, budget_ms: 0}
)";

// A* on the largest lattice: a wall between start and goal, open only at the top, makes it
// search most of the cells on the start's side before it finds the way round.
std::string long_astar() {
  return "name: long-astar\nlattice: {width: 4096, height: 4096}\nrobot: {start: [0, 0], goal: [4095, 0]}\n"
         "obstacles:\n  - {id: wall, type: static, shape: {box: [4, 8000]}, pose: {position_m: [2048, 0]}}\n"
         "planner: {algorithm: astar}\n";
}

class PlanningInterrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dmiasim_planning_interrupt_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Starts `dmiasim run` on `scenario`, sends `sig` once the run is inside its first planning
  /// event (the temporary folder exists and no event is written yet), then waits for the exit.
  /// Returns the exit code, or -1 when the child had not ended `give_up_s` after the signal (it
  /// is then killed, so the test fails instead of hanging).
  int run_and_signal(const std::string& scenario, int sig, double give_up_s) {
    std::ofstream(dir_ / "s.yaml") << scenario;
    sp::ChildOptions o;
    o.stdout_file = (dir_ / "stdout").string();
    o.stderr_file = (dir_ / "stderr").string();
    const fs::path out = dir_ / "out";
    const pid_t pid = sp::spawn({"run", (dir_ / "s.yaml").string(), "--out", out.string(), "--frames", "none"}, o);
    const fs::path events = out.string() + ".tmp-" + std::to_string(pid) + "/events.jsonl";
    const bool planning = sp::wait_until([&] { return fs::exists(events); }, 60.0);
    EXPECT_TRUE(planning) << sp::read_all(o.stderr_file);
    // Inside the event: give the planner a moment to be deep in its loop.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(sp::read_all(events.string()), "") << "the first event ended before the signal; the scenario is too short";
    ::kill(pid, sig);
    int code = -1;
    const bool ended = sp::wait_until(
        [&] {
          int status = 0;
          if (::waitpid(pid, &status, WNOHANG) != pid) return false;
          code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
          return true;
        },
        give_up_s);
    if (!ended) {
      ::kill(pid, SIGKILL);
      sp::wait_exit(pid);
      return -1;
    }
    return code;
  }

  void expect_outputs_kept() {
    const fs::path summary = dir_ / "out" / "summary.json";
    ASSERT_TRUE(fs::exists(summary)) << sp::read_all((dir_ / "stderr").string());
    const nlohmann::json j = nlohmann::json::parse(sp::read_all(summary.string()));
    EXPECT_EQ(j["outcome"], "interrupted");
    EXPECT_TRUE(fs::exists(dir_ / "out" / "events.jsonl"));
    EXPECT_TRUE(fs::exists(dir_ / "out" / "trajectory.csv"));
  }

  /// The proof that the planner itself stopped (not a clock): the interrupted first event is
  /// recorded with status timeout. A planner that ignored the signal would finish its search and
  /// record status exact (A*) or approximate (DMIA-PP) before the loop saw the signal.
  nlohmann::json first_event() {
    std::ifstream f(dir_ / "out" / "events.jsonl");
    std::string line;
    if (!std::getline(f, line)) return {};
    return nlohmann::json::parse(line);
  }

  void expect_event_cut_short() {
    const nlohmann::json e = first_event();
    ASSERT_TRUE(e.is_object()) << "no event in events.jsonl";
    EXPECT_EQ(e["trigger"], "initial");
    EXPECT_EQ(e["status"], "timeout");
  }

  fs::path dir_;
};

// The event's status (timeout, not exact) is what shows that the planner stopped. The time nets
// only keep a broken build from hanging the suite: 10 s for DMIA-PP, whose event runs for over
// ten minutes without polling; 60 s for A*, which without polling would end its search in a few
// seconds (about 3 s since its search got faster), so for it the net proves nothing alone.
TEST_F(PlanningInterrupt, SigtermEndsALongDmiaEvent) {
  EXPECT_EQ(run_and_signal(kLongDmia, SIGTERM, 10.0), 143) << sp::read_all((dir_ / "stderr").string());
  expect_outputs_kept();
  expect_event_cut_short();
}

TEST_F(PlanningInterrupt, SigintEndsALongDmiaEvent) {
  EXPECT_EQ(run_and_signal(kLongDmia, SIGINT, 10.0), 130) << sp::read_all((dir_ / "stderr").string());
  expect_outputs_kept();
  expect_event_cut_short();
}

TEST_F(PlanningInterrupt, SigintEndsAnAStarSearchOnTheLargestLattice) {
  EXPECT_EQ(run_and_signal(long_astar(), SIGINT, 60.0), 130) << sp::read_all((dir_ / "stderr").string());
  expect_outputs_kept();
  expect_event_cut_short();
  EXPECT_TRUE(first_event()["path"].empty());
}

}  // namespace
}  // namespace dmiasim
