// `dmiasim sweep` resumed into damaged folders (the real binary, real files): a folder whose
// sweep.json is missing, empty or truncated is recognised from its lines and refused to another
// scenario; temporary run folders of a stopped sweep are removed and reported; a changed input
// (a ROS map's image) refuses the resume, naming the file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
using nlohmann::json;

constexpr const char* kSmall = R"(name: small
lattice: {width: 8, height: 8}
dt_s: 0.1
max_steps: 100
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: box, type: static, shape: {box: [1, 1]}, pose: {position_m: [4.5, 2.5]}}
planner: {algorithm: astar}
)";

// The same world with one more step allowed: another scenario whose run ids are the same.
std::string other_scenario() {
  std::string s = kSmall;
  s.replace(s.find("max_steps: 100"), 14, "max_steps: 90");
  return s;
}

class ResumeDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_resume_damage_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "work");
    write("work/small.yaml", kSmall);
    write("work/other.yaml", other_scenario());
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& rel, const std::string& text) {
    fs::create_directories((dir_ / rel).parent_path());
    std::ofstream(dir_ / rel, std::ios::binary) << text;
  }
  std::string read(const std::string& rel) { return sp::read_all((dir_ / rel).string()); }
  sp::Result run(const std::vector<std::string>& args) { return sp::run(args, dir_, (dir_ / "work").string()); }
  fs::path dir_;
};

TEST_F(ResumeDamage, EveryResultsLineNamesItsInputs) {
  ASSERT_EQ(run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-2", "-q"}).code, 0);
  const json manifest = json::parse(read("work/a/sweep.json"));
  std::istringstream in(read("work/a/results.jsonl"));
  std::size_t lines = 0;
  for (std::string l; std::getline(in, l); ++lines) {
    EXPECT_EQ(json::parse(l).value("inputs_sha256", ""), manifest.value("line_inputs_sha256", "?")) << l;
  }
  EXPECT_EQ(lines, 2u);
}

// sweep.json missing, empty, or cut in half: the lines still tell the folder is another scenario's.
TEST_F(ResumeDamage, AForeignFolderIsRefusedWhateverHappenedToItsSweepJson) {
  for (const std::string& damage : {std::string("missing"), std::string("empty"), std::string("truncated")}) {
    SCOPED_TRACE(damage);
    fs::remove_all(dir_ / "work" / "a");
    ASSERT_EQ(run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-3", "-q"}).code, 0);
    const std::string manifest = read("work/a/sweep.json");
    if (damage == "missing") fs::remove(dir_ / "work" / "a" / "sweep.json");
    if (damage == "empty") write("work/a/sweep.json", "");
    if (damage == "truncated") write("work/a/sweep.json", manifest.substr(0, manifest.size() / 2));
    const std::string results = read("work/a/results.jsonl");
    const sp::Result r = run({"sweep", "other.yaml", "--out", "a", "--seeds", "1-3", "-q"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("holds results of another scenario, or made from input files that have changed since"),
              std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a/results.jsonl:1: its inputs_sha256 is not this sweep's"), std::string::npos) << r.err;
    EXPECT_EQ(read("work/a/results.jsonl"), results);  // nothing added, nothing cut
    // The same scenario resumes: nothing to run, sweep.json written again.
    const sp::Result same = run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-3"});
    EXPECT_EQ(same.code, 0) << same.err;
    EXPECT_NE(same.out.find("0 runs written, 3 skipped"), std::string::npos) << same.out;
    EXPECT_EQ(read("work/a/sweep.json"), manifest);
    if (damage != "missing") {
      EXPECT_NE(same.err.find("sweep.json was unreadable (empty or truncated); written again"), std::string::npos) << same.err;
    }
  }
}

TEST_F(ResumeDamage, OldLinesWithoutInputsNeedTheirSweepJson) {
  ASSERT_EQ(run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-2", "-q"}).code, 0);
  std::istringstream in(read("work/a/results.jsonl"));
  std::string old;
  for (std::string l; std::getline(in, l);) {
    json j = json::parse(l);
    j.erase("inputs_sha256");  // as an older dmiasim wrote them
    old += j.dump() + "\n";
  }
  write("work/a/results.jsonl", old);
  // With sweep.json the folder is judged by it, as before.
  const sp::Result with = run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-2", "-q"});
  EXPECT_EQ(with.code, 0) << with.err;
  const sp::Result foreign = run({"sweep", "other.yaml", "--out", "a", "--seeds", "1-2", "-q"});
  EXPECT_EQ(foreign.code, 2) << foreign.err;
  EXPECT_NE(foreign.err.find("holds results of another scenario (small.yaml, different contents)"), std::string::npos) << foreign.err;
  // Without it nobody can tell: refused, not adopted.
  fs::remove(dir_ / "work" / "a" / "sweep.json");
  const sp::Result r = run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-2", "-q"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sweep.json is missing and 2 results lines do not say which inputs made them"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "work" / "a" / "sweep.json"));
}

// A pid that is certainly not running: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST_F(ResumeDamage, TemporaryRunFoldersOfAStoppedSweepAreRemovedAndReported) {
  ASSERT_EQ(run({"sweep", "small.yaml", "--out", "a", "--seeds", "1", "--keep-runs", "-q"}).code, 0);
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getpid());  // this test: a live process
  for (const std::string& name : {"r1.tmp-" + dead, "r2.tmp-" + dead + "-3", "r3.old-" + dead, "r4.tmp-" + alive}) {
    write("work/a/runs/" + name + "/summary.json", "{}");
  }
  write("work/a/runs/notes.tmp-x/readme", "not a run folder name");
  const sp::Result r = run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-2", "--keep-runs", "-q"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("removed 3 temporary run folders of a stopped sweep in a: runs/r1.tmp-" + dead + ", runs/r2.tmp-" +
                       dead + "-3, runs/r3.old-" + dead),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "work" / "a" / "runs" / ("r1.tmp-" + dead)));
  EXPECT_FALSE(fs::exists(dir_ / "work" / "a" / "runs" / ("r3.old-" + dead)));
  EXPECT_TRUE(fs::exists(dir_ / "work" / "a" / "runs" / ("r4.tmp-" + alive)));
  EXPECT_TRUE(fs::exists(dir_ / "work" / "a" / "runs" / "notes.tmp-x"));
  // Nothing left to remove: nothing said.
  const sp::Result again = run({"sweep", "small.yaml", "--out", "a", "--seeds", "1-2", "--keep-runs", "-q"});
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.err.find("removed"), std::string::npos) << again.err;
}

// The image a ROS map YAML names is an input: changing it refuses the resume and names it.
TEST_F(ResumeDamage, AChangedRosMapImageRefusesTheResume) {
  auto pgm = [](unsigned char centre) {
    std::string p = "P5\n4 4\n255\n";
    for (int i = 0; i < 16; ++i) p.push_back(static_cast<char>(i == 5 ? centre : 254));
    return p;
  };
  write("work/maps/m.pgm", pgm(254));
  write("work/maps/m.yaml", "image: m.pgm\nmode: trinary\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  write("work/ros.yaml", "map: {ros: maps/m.yaml}\nrobot: {start: [0, 0], goal: [3, 3]}\nplanner: {algorithm: astar}\n");
  ASSERT_EQ(run({"sweep", "ros.yaml", "--out", "s", "--seeds", "1-2", "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", "ros.yaml", "--out", "s", "--seeds", "1-3", "-q"}).code, 0);  // unchanged: resumes
  write("work/maps/m.pgm", pgm(0));  // one pixel now a wall; the YAML is unchanged
  const sp::Result r = run({"sweep", "ros.yaml", "--out", "s", "--seeds", "1-4", "-q"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holds results made from other input files (changed since: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("maps/m.pgm)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("m.yaml"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dmiasim
