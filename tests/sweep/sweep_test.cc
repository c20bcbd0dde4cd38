// The sweep engine (sweep/sweep.h) in-process, on scenarios/examples/crawler.yaml: bad input,
// --jobs independence, resume, torn last lines, shards, --check, progress and interruption.
#include "sweep/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/interrupt.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// A result line without its wall-time field (the only part allowed to differ between runs).
std::string without_wall_time(const std::string& line) {
  json j = json::parse(line);
  j["summary"].erase("planner_wall_ms");
  return j.dump();
}

// The lines of a results file, wall time removed, sorted.
std::vector<std::string> canonical_lines(const fs::path& results) {
  std::vector<std::string> out;
  for (const std::string& l : lines_of(read_file(results))) out.push_back(without_wall_time(l));
  std::sort(out.begin(), out.end());
  return out;
}

class SweepEngine : public ::testing::Test {
 protected:
  void SetUp() override {
    clear_interrupt();
    dir_ = fs::temp_directory_path() / ("sweep_engine_test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    o_.scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/crawler.yaml";
    o_.sets = {"planner.algorithm=astar,dmia"};
    o_.seeds = "1-3";
    o_.jobs = 1;
    o_.out_dir = (dir_ / "out").string();
    o_.version = "test";
  }
  void TearDown() override {
    clear_interrupt();
    fs::remove_all(dir_);
  }
  int run(const SweepOptions& o) {
    out_.str("");
    err_.str("");
    return run_sweep(o, out_, err_);
  }
  int run() { return run(o_); }
  fs::path results() const { return fs::path(o_.out_dir) / "results.jsonl"; }

  fs::path dir_;
  SweepOptions o_;
  std::ostringstream out_, err_;
};

TEST_F(SweepEngine, WritesOneLinePerRunWithParamsSeedAndSummary) {
  ASSERT_EQ(run(), kExitOk) << err_.str();
  const std::vector<std::string> lines = lines_of(read_file(results()));
  ASSERT_EQ(lines.size(), 6u);
  std::set<std::string> ids;
  for (const std::string& l : lines) {
    const json j = json::parse(l);
    ids.insert(j["run_id"].get<std::string>());
    EXPECT_EQ(j["params"].size(), 1u);
    EXPECT_EQ(j["summary"]["planner"], j["params"]["planner.algorithm"]);
    EXPECT_EQ(j["summary"]["seed"], j["seed"]);
    EXPECT_TRUE(j["summary"].contains("outcome"));
    EXPECT_EQ(j["summary"]["version"], "test");
    // crawler.yaml says frames: events, but a sweep writes frames only with --frames: the line's
    // effective scenario says what was written.
    EXPECT_EQ(j["summary"]["scenario"]["output"]["frames"], "none");
  }
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_TRUE(fs::exists(fs::path(o_.out_dir) / "sweep.json"));
  EXPECT_FALSE(fs::exists(fs::path(o_.out_dir) / "runs"));  // frames off, no per-run files
}

TEST_F(SweepEngine, TheSeedReachesTheRun) {
  o_.sets = {"planner.algorithm=dmia"};
  o_.seeds = "1-6";
  ASSERT_EQ(run(), kExitOk) << err_.str();
  std::set<std::string> trajectories;
  for (const std::string& l : lines_of(read_file(results()))) {
    json s = json::parse(l)["summary"];
    trajectories.insert(s["executed"].dump() + s["replans"].dump());
  }
  EXPECT_GT(trajectories.size(), 1u);
}

TEST_F(SweepEngine, ALineDoesNotDependOnJobs) {
  o_.seeds = "1-6";
  ASSERT_EQ(run(), kExitOk) << err_.str();
  SweepOptions two = o_;
  two.jobs = 2;
  two.out_dir = (dir_ / "two").string();
  ASSERT_EQ(run(two), kExitOk) << err_.str();
  const std::vector<std::string> a = canonical_lines(results()), b = canonical_lines(fs::path(two.out_dir) / "results.jsonl");
  ASSERT_EQ(a.size(), 12u);
  EXPECT_EQ(a, b);
}

TEST_F(SweepEngine, BadSetKeyIsRefusedNamingSetAndNothingIsWritten) {
  o_.sets = {"planner.dmia.danger_radiuz=2,4"};
  EXPECT_EQ(run(), kExitBadInput);
  EXPECT_NE(err_.str().find("--set"), std::string::npos) << err_.str();
  EXPECT_NE(err_.str().find("danger_radiuz"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(o_.out_dir));
}

TEST_F(SweepEngine, BadSetValueInOneCombinationIsRefusedNamingIt) {
  o_.sets = {"planner.dmia.danger_radius=2,-1"};
  EXPECT_EQ(run(), kExitBadInput);
  const std::string e = err_.str();
  EXPECT_NE(e.find("--set: planner.dmia.danger_radius:"), std::string::npos) << e;
  EXPECT_NE(e.find("(combination planner.dmia.danger_radius=-1)"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(o_.out_dir));
}

TEST_F(SweepEngine, WrongTypeAndUnknownPlannerAreRefusedLikeTheFile) {
  for (const std::string bad : {"max_steps=100,lots", "planner.algorithm=dmia,nope", "robot.goal=[5,6],[500,500]"}) {
    o_.sets = {bad};
    EXPECT_EQ(run(), kExitBadInput) << bad;
    EXPECT_NE(err_.str().find("--set"), std::string::npos) << bad << ": " << err_.str();
    EXPECT_FALSE(fs::exists(o_.out_dir)) << bad;
  }
}

TEST_F(SweepEngine, BadFlagsAreRefusedBeforeAnythingIsWritten) {
  const struct {
    void (*edit)(SweepOptions&);
    const char* needle;
  } cases[] = {
      {[](SweepOptions& o) { o.seeds = "3-1"; }, "--seeds"},
      {[](SweepOptions& o) { o.shard = "4/3"; }, "--shard"},
      {[](SweepOptions& o) { o.jobs = 0; }, "--jobs"},
      {[](SweepOptions& o) { o.frames = "sometimes"; }, "--frames"},
      {[](SweepOptions& o) { o.sets = {"seed=1,2"}; }, "--seeds"},
      {[](SweepOptions& o) { o.sets = {"planner.algorithm"}; }, "--set"},
      {[](SweepOptions& o) { o.scenario += ".missing"; }, "crawler.yaml.missing"},
  };
  for (const auto& c : cases) {
    SweepOptions o = o_;
    c.edit(o);
    EXPECT_EQ(run(o), kExitBadInput) << c.needle;
    EXPECT_NE(err_.str().find(c.needle), std::string::npos) << err_.str();
    EXPECT_FALSE(fs::exists(o_.out_dir)) << c.needle;
  }
}

TEST_F(SweepEngine, ARerunSkipsDoneRunsAndAddsOnlyNewOnes) {
  ASSERT_EQ(run(), kExitOk) << err_.str();
  const std::string first = read_file(results());
  o_.seeds = "1-5";
  o_.progress = ProgressStyle::Lines;
  ASSERT_EQ(run(), kExitOk) << err_.str();
  EXPECT_NE(out_.str().find("4 runs written, 6 skipped"), std::string::npos) << out_.str();
  const std::string second = read_file(results());
  EXPECT_EQ(second.substr(0, first.size()), first);  // done lines are kept byte for byte
  EXPECT_EQ(lines_of(second).size(), 10u);
  // Nothing left: a third run writes nothing.
  ASSERT_EQ(run(), kExitOk) << err_.str();
  EXPECT_NE(out_.str().find("0 runs written, 10 skipped"), std::string::npos) << out_.str();
  EXPECT_EQ(read_file(results()), second);
  // The resumed folder holds exactly what a fresh sweep writes.
  SweepOptions fresh = o_;
  fresh.out_dir = (dir_ / "fresh").string();
  ASSERT_EQ(run(fresh), kExitOk) << err_.str();
  EXPECT_EQ(canonical_lines(results()), canonical_lines(fs::path(fresh.out_dir) / "results.jsonl"));
}

TEST_F(SweepEngine, AnIncompleteLastLineIsDroppedAndRunAgain) {
  ASSERT_EQ(run(), kExitOk) << err_.str();
  const std::vector<std::string> whole = canonical_lines(results());
  std::string text = read_file(results());
  const std::vector<std::string> lines = lines_of(text);
  const std::string last = lines.back();
  text.resize(text.size() - 1 - last.size() / 2);  // half of the last line, no newline
  {
    std::ofstream f(results(), std::ios::binary | std::ios::trunc);
    f << text;
  }
  o_.progress = ProgressStyle::Lines;
  ASSERT_EQ(run(), kExitOk) << err_.str();
  EXPECT_NE(err_.str().find("dropped an incomplete last line"), std::string::npos) << err_.str();
  EXPECT_NE(out_.str().find("1 run written, 5 skipped"), std::string::npos) << out_.str();
  const std::string after = read_file(results());
  EXPECT_EQ(after.back(), '\n');
  EXPECT_EQ(lines_of(after).size(), 6u);
  EXPECT_EQ(canonical_lines(results()), whole);
}

TEST_F(SweepEngine, ShardsPartitionTheSweep) {
  o_.seeds = "1-4";
  ASSERT_EQ(run(), kExitOk) << err_.str();
  std::vector<std::string> merged;
  std::size_t total = 0;
  for (int k = 1; k <= 3; ++k) {
    SweepOptions s = o_;
    s.shard = std::to_string(k) + "/3";
    s.out_dir = (dir_ / ("shard" + std::to_string(k))).string();
    ASSERT_EQ(run(s), kExitOk) << err_.str();
    const std::vector<std::string> part = canonical_lines(fs::path(s.out_dir) / "results.jsonl");
    total += part.size();
    merged.insert(merged.end(), part.begin(), part.end());
  }
  std::sort(merged.begin(), merged.end());
  EXPECT_EQ(total, 8u);  // 8 runs: shard sizes 3, 3, 2 with no overlap
  EXPECT_EQ(merged, canonical_lines(results()));
}

TEST_F(SweepEngine, AnotherScenarioInTheSameFolderIsRefused) {
  ASSERT_EQ(run(), kExitOk) << err_.str();
  o_.scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/static-map.yaml";
  o_.sets = {};
  EXPECT_EQ(run(), kExitBadInput);
  EXPECT_NE(err_.str().find("holds results of another scenario"), std::string::npos) << err_.str();
}

TEST_F(SweepEngine, CheckFailsWhenARunMissesItsExpectations) {
  o_.check = true;
  EXPECT_EQ(run(), kExitOk) << err_.str();  // the scenario's own expect: block holds for astar and dmia
  SweepOptions strict = o_;
  strict.sets.push_back("expect.steps_max=1");
  strict.out_dir = (dir_ / "strict").string();
  EXPECT_EQ(run(strict), kExitCheckFailed);
  EXPECT_NE(err_.str().find("expect.steps_max: expected <= 1"), std::string::npos) << err_.str();
  // The runs are still results; a resume checks the stored summaries and fails again.
  EXPECT_EQ(lines_of(read_file(fs::path(strict.out_dir) / "results.jsonl")).size(), 6u);
  EXPECT_EQ(run(strict), kExitCheckFailed);
}

TEST_F(SweepEngine, KeepRunsWritesEachRunsFolderWithTheSameSummary) {
  o_.keep_runs = true;
  o_.seeds = "2";
  ASSERT_EQ(run(), kExitOk) << err_.str();
  for (const std::string& l : lines_of(read_file(results()))) {
    const json j = json::parse(l);
    const fs::path run_dir = fs::path(o_.out_dir) / "runs" / j["run_id"].get<std::string>();
    ASSERT_TRUE(fs::exists(run_dir / "summary.json")) << run_dir;
    EXPECT_TRUE(fs::exists(run_dir / "events.jsonl"));
    json s = json::parse(read_file(run_dir / "summary.json"));
    json line_summary = j["summary"];
    s.erase("planner_wall_ms");
    line_summary.erase("planner_wall_ms");
    EXPECT_EQ(s, line_summary);
    EXPECT_EQ(s["scenario"]["output"]["frames"], "none");
  }
}

TEST_F(SweepEngine, PlainProgressLinesWhenNotATerminal) {
  o_.sets = {"planner.algorithm=astar"};
  o_.seeds = "1-10";
  o_.progress = ProgressStyle::Lines;
  o_.progress_every_s = 1e9;  // only the per-tenth lines
  ASSERT_EQ(run(), kExitOk) << err_.str();
  const std::string e = err_.str();
  EXPECT_EQ(e.find('\r'), std::string::npos);
  const std::vector<std::string> lines = lines_of(e);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines.front().rfind("sweep: 10 runs, 0 already in ", 0), 0u) << lines.front();
  EXPECT_EQ(lines.back().rfind("sweep: 10/10 runs done, 0 failed, done in ", 0), 0u) << lines.back();
  EXPECT_LE(lines.size(), 12u);  // header, at most one per tenth, the last line
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) EXPECT_NE(lines[i].find(" ETA "), std::string::npos) << lines[i];
  EXPECT_NE(out_.str().find("10 runs written"), std::string::npos);
}

TEST_F(SweepEngine, ABarRedrawnInPlaceOnATerminal) {
  o_.progress = ProgressStyle::Bar;
  ASSERT_EQ(run(), kExitOk) << err_.str();
  const std::string e = err_.str();
  EXPECT_NE(e.find("\r\033[K["), std::string::npos);
  EXPECT_NE(e.find("] 6/6 runs, 0 failed, done in "), std::string::npos) << e;
}

TEST_F(SweepEngine, QuietPrintsNothing) {
  o_.progress = ProgressStyle::None;
  ASSERT_EQ(run(), kExitOk);
  EXPECT_EQ(err_.str(), "");
  EXPECT_EQ(out_.str(), "");
}

TEST_F(SweepEngine, AnInterruptBeforeTheStartRunsNothingAndExits130) {
  request_interrupt(SIGINT);
  EXPECT_EQ(run(), 130);
  EXPECT_NE(err_.str().find("interrupted by SIGINT; 0 runs written, 6 left"), std::string::npos) << err_.str();
  EXPECT_EQ(read_file(results()), "");
  clear_interrupt();
  ASSERT_EQ(run(), kExitOk) << err_.str();
  EXPECT_EQ(lines_of(read_file(results())).size(), 6u);
}

TEST_F(SweepEngine, AnInterruptMidSweepLosesNothingAndRepeatsNothing) {
  o_.seeds = "1-12";
  o_.jobs = 2;
  // Interrupt (as the SIGTERM handler would) once two results are on disk; 22 runs are left then,
  // so a sweep that ends with exit 0 did not stop for it.
  std::thread signaller([&] {
    for (int i = 0; i < 60000 && lines_of(read_file(results())).size() < 2; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    request_interrupt(SIGTERM);
  });
  const int rc = run();
  signaller.join();
  const std::size_t written = lines_of(read_file(results())).size();
  ASSERT_NE(rc, kExitOk) << "the sweep ran to the end after the interrupt: " << err_.str();
  EXPECT_EQ(rc, 143) << err_.str();
  EXPECT_GE(written, 2u);
  EXPECT_LT(written, 24u);
  // No run starts after the interrupt: only those running then (at most --jobs 2) are cut short.
  const std::string e = err_.str();
  const std::size_t at = e.find(" stopped mid-run");
  ASSERT_NE(at, std::string::npos) << e;
  EXPECT_LE(std::stoi(e.substr(e.rfind('(', at) + 1)), 2) << "runs were started after the interrupt: " << e;
  const std::string before = read_file(results());
  clear_interrupt();
  ASSERT_EQ(run(), kExitOk) << err_.str();
  const std::string after = read_file(results());
  EXPECT_EQ(after.substr(0, before.size()), before);
  SweepOptions fresh = o_;
  fresh.out_dir = (dir_ / "fresh").string();
  ASSERT_EQ(run(fresh), kExitOk) << err_.str();
  EXPECT_EQ(canonical_lines(results()), canonical_lines(fs::path(fresh.out_dir) / "results.jsonl"));
}

}  // namespace
}  // namespace dmiasim
