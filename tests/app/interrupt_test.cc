// SIGINT and SIGTERM sent to a running `dmiasim run` (the real binary, forked): the step in
// progress completes, events.jsonl is flushed, summary.json says "interrupted", the folder is
// moved into place and the exit code is 130 or 143.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

// A robot that would need about 10^7 steps to cross 40 cells, with a mover beside its row so
// every step does physics; the run can only end by the signal.
constexpr const char* kLongScenario = R"(name: long-run
dt_s: 0.1
max_steps: 10000000
lattice: {width: 40, height: 8}
robot: {start: [1, 1], goal: [38, 1], speed_mps: 0.00004}
obstacles:
  - {id: patrol, type: waypoints, shape: {box: [0.8, 0.8]},
     waypoints: {points_m: [[5.5, 5.5], [30.5, 5.5]], speed_mps: 2, mode: pingpong}}
planner: {algorithm: astar}
)";

// Waits for the child at most `limit_s` seconds; a child still running then is killed and -2 is
// returned. A safety net against a program that ignores the signal, not a timing assertion: a
// signalled run ends after the step it is in.
int wait_exit_within(pid_t pid, double limit_s) {
  int code = -1;
  const bool exited = sp::wait_until(
      [&] {
        int status = 0;
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r != pid) return false;
        code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 1000 + WTERMSIG(status) : -1;
        return true;
      },
      limit_s);
  if (exited) return code;
  ::kill(pid, SIGKILL);
  sp::wait_exit(pid);
  return -2;
}

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_interrupt_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "long.yaml") << kLongScenario;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Starts the run, waits until it has written a few hundred trajectory rows, sends `sig`, and
  // returns the exit code.
  int run_and_signal(int sig) {
    const fs::path out = dir_ / "out";
    sp::ChildOptions o;
    o.stdout_file = (dir_ / "stdout").string();
    o.stderr_file = (dir_ / "stderr").string();
    const pid_t pid = sp::spawn({"run", (dir_ / "long.yaml").string(), "--out", out.string(), "--frames", "none"}, o);
    const fs::path traj = out.string() + ".tmp-" + std::to_string(pid) + "/trajectory.csv";
    const bool started = sp::wait_until(
        [&] {
          std::error_code ec;
          return fs::file_size(traj, ec) > 8000 && !ec;
        },
        120.0);
    ::kill(pid, started ? sig : SIGKILL);
    const int code = wait_exit_within(pid, 20.0);
    EXPECT_TRUE(started) << "the run never got going; stderr: " << sp::read_all(o.stderr_file);
    EXPECT_NE(code, -2) << "the run was still going 20 s after the signal: the signal was ignored";
    return code;
  }

  void expect_interrupted_outputs() {
    const fs::path out = dir_ / "out";
    ASSERT_TRUE(fs::is_directory(out)) << sp::read_all((dir_ / "stderr").string());
    for (const auto& e : fs::directory_iterator(dir_)) {
      EXPECT_EQ(e.path().filename().string().find("out.tmp-"), std::string::npos) << "left behind: " << e.path();
    }
    const nlohmann::json summary = nlohmann::json::parse(sp::read_all((out / "summary.json").string()));
    EXPECT_EQ(summary["outcome"], "interrupted");
    const long steps = summary["steps"].get<long>();
    EXPECT_GT(steps, 100);
    EXPECT_LT(steps, 10000000);

    // Every line of events.jsonl is whole JSON; the initial plan is there.
    std::ifstream ev(out / "events.jsonl");
    std::string line;
    long events = 0;
    while (std::getline(ev, line)) {
      EXPECT_TRUE(nlohmann::json::accept(line)) << line;
      ++events;
    }
    EXPECT_GE(events, 1);
    EXPECT_EQ(events, summary["events"].get<long>());

    // trajectory.csv: the header, then steps 0..steps, the last one complete.
    std::ifstream tr(out / "trajectory.csv");
    std::vector<std::string> rows;
    while (std::getline(tr, line)) rows.push_back(line);
    ASSERT_GE(rows.size(), 2u);
    EXPECT_EQ(rows.front(), "step,time_s,x_m,y_m,cell_x,cell_y,wait");
    EXPECT_EQ(static_cast<long>(rows.size()), steps + 2);
    EXPECT_EQ(rows.back().substr(0, rows.back().find(',')), std::to_string(steps));
    EXPECT_EQ(std::count(rows.back().begin(), rows.back().end(), ','), 6);
  }

  fs::path dir_;
};

TEST_F(Interrupt, SigintFinishesTheStepWritesTheOutputsAndExits130) {
  EXPECT_EQ(run_and_signal(SIGINT), 130);
  expect_interrupted_outputs();
  EXPECT_NE(sp::read_all((dir_ / "stdout").string()).find("interrupted after"), std::string::npos);
}

TEST_F(Interrupt, SigtermFinishesTheStepWritesTheOutputsAndExits143) {
  EXPECT_EQ(run_and_signal(SIGTERM), 143);
  expect_interrupted_outputs();
}

}  // namespace
}  // namespace dmiasim
