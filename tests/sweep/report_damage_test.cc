// `dmiasim report` (the real binary, real files) on damaged input and hostile destinations:
// lines that are not runs are skipped and counted, a run id with two contents is refused, the two
// output files are written through unique temporary names (a planted symlink is never followed)
// and replace the old ones together or not at all, with the system's reason on failure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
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

std::string read(const fs::path& p) { return sp::read_all(p.string()); }

std::vector<std::string> lines_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

// Files in `dir` whose name is not one of `expected` (temporary files left behind).
std::vector<std::string> extra_files(const fs::path& dir, const std::vector<std::string>& expected) {
  std::vector<std::string> extra;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(expected.begin(), expected.end(), name) == expected.end()) extra.push_back(name);
  }
  return extra;
}

class ReportDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_report_damage_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "work");
    write("work/small.yaml", kSmall);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& rel, const std::string& text) {
    fs::create_directories((dir_ / rel).parent_path());
    std::ofstream(dir_ / rel, std::ios::binary) << text;
  }
  sp::Result run(const std::vector<std::string>& args, long long file_size_limit = -1) {
    return sp::run(args, dir_, (dir_ / "work").string(), file_size_limit);
  }
  // A real sweep: astar on seeds 1..n into work/<name>.
  void sweep(const std::string& name, int seeds) {
    const sp::Result r = run({"sweep", "small.yaml", "--out", name, "--seeds", "1-" + std::to_string(seeds), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  fs::path work() const { return dir_ / "work"; }
  fs::path dir_;
};

TEST_F(ReportDamage, LinesThatAreNotRunsAreSkippedWithACount) {
  sweep("a", 3);
  const std::vector<std::string> good = lines_of(read(work() / "a" / "results.jsonl"));
  ASSERT_EQ(good.size(), 3u);
  std::string text = read(work() / "a" / "results.jsonl");
  auto variant = [&](const std::string& id, const std::function<void(json&)>& damage) {
    json j = json::parse(good[0]);
    j["run_id"] = id;
    damage(j);
    text += j.dump() + "\n";
  };
  variant("nosummary", [](json& j) { j.erase("summary"); });
  variant("listsummary", [](json& j) { j["summary"] = json::array({1, 2, 3}); });
  variant("bigF", [](json& j) { j["summary"]["executed"]["F"] = "big"; });
  variant("noparams", [](json& j) { j.erase("params"); });
  write("work/a/results.jsonl", text);
  const sp::Result r = run({"report", "a"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("results.jsonl:4: not a result line (summary is missing or not an object); skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("results.jsonl:6: not a result line (summary.executed.F is not a number); skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("results.jsonl:7: not a result line (params is missing or not an object); skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("skipped 4 lines that are not a result (not counted as runs)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("3 runs in 1 combination"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 3 | 1.00 [0.44, 1.00] |"), std::string::npos) << r.out;  // success stays 3 of 3
  EXPECT_EQ(lines_of(read(work() / "a" / "report.csv")).size(), 4u);
}

TEST_F(ReportDamage, ManyBadLinesAreNamedTenAtATimeAndAllCounted) {
  sweep("a", 1);
  std::string text = read(work() / "a" / "results.jsonl");
  for (int i = 0; i < 25; ++i) text += "{\"run_id\": \"x" + std::to_string(i) + "\"}\n";
  write("work/a/results.jsonl", text);
  const sp::Result r = run({"report", "a"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("results.jsonl:11: not a result line (params is missing"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("results.jsonl:12: not a result line"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("results.jsonl: 15 more lines that are not results; skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("skipped 25 lines that are not a result"), std::string::npos) << r.err;
}

TEST_F(ReportDamage, ARunIdWithChangedContentIsRefusedAndAnIdenticalOneCountsOnce) {
  sweep("a", 2);
  std::vector<std::string> lines = lines_of(read(work() / "a" / "results.jsonl"));
  // The same run again (a rerun: only the wall time differs) in another folder: counted once.
  json rerun = json::parse(lines[1]);
  rerun["summary"]["planner_wall_ms"]["median_ms"] = 123.0;
  write("work/b/results.jsonl", rerun.dump() + "\n");
  const sp::Result same = run({"report", "a", "b"});
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_NE(same.out.find("2 runs in 1 combination (1 duplicate run id dropped)"), std::string::npos) << same.out;
  // Changed content under the same id, in the same file: refused, both lines named, nothing written.
  fs::remove(work() / "a" / "report.csv");
  fs::remove(work() / "a" / "report.md");
  json changed = json::parse(lines[0]);
  changed["summary"]["steps"] = changed["summary"]["steps"].get<long>() + 1;
  write("work/a/results.jsonl", lines[0] + "\n" + lines[1] + "\n" + changed.dump() + "\n");
  const sp::Result r = run({"report", "a"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("a/results.jsonl:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("summary.steps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is also at a/results.jsonl:1 with different content"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work() / "a" / "report.csv"));
  EXPECT_FALSE(fs::exists(work() / "a" / "report.md"));
}

TEST_F(ReportDamage, PlantedSymlinksAreNeverFollowed) {
  sweep("a", 2);
  write("outside-1.txt", "keep me 1\n");
  write("outside-2.txt", "keep me 2\n");
  // The old fixed temporary names, and the destination itself, as symlinks to files outside.
  fs::create_symlink(dir_ / "outside-1.txt", work() / "a" / "report.csv.tmp");
  fs::create_symlink(dir_ / "outside-1.txt", work() / "a" / "report.md.tmp");
  fs::create_symlink(dir_ / "outside-2.txt", work() / "a" / "report.csv");
  const sp::Result r = run({"report", "a"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read(dir_ / "outside-1.txt"), "keep me 1\n");
  EXPECT_EQ(read(dir_ / "outside-2.txt"), "keep me 2\n");
  EXPECT_FALSE(fs::is_symlink(work() / "a" / "report.csv"));
  EXPECT_EQ(read(work() / "a" / "report.csv").rfind("run_id,", 0), 0u);
  EXPECT_EQ(extra_files(work() / "a", {"results.jsonl", "sweep.json", "report.csv", "report.md", "report.csv.tmp", "report.md.tmp"}),
            std::vector<std::string>{});
}

TEST_F(ReportDamage, AFailedWriteReplacesNeitherFileNamesTheReasonAndLeavesNoTemporaryFile) {
  sweep("a", 2);
  ASSERT_EQ(run({"report", "a"}).code, 0);
  const auto csv_size = static_cast<long long>(fs::file_size(work() / "a" / "report.csv"));
  const auto md_size = static_cast<long long>(fs::file_size(work() / "a" / "report.md"));
  // The CSV is written first; with it smaller than the table, a limit between the two fails the
  // second file after the first is complete.
  ASSERT_LT(csv_size, md_size);
  for (const long long limit : {csv_size - 1, md_size - 1}) {
    write("work/a/report.csv", "old csv\n");
    write("work/a/report.md", "old md\n");
    const sp::Result r = run({"report", "a"}, limit);
    EXPECT_EQ(r.code, 3) << "limit " << limit << ": " << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(limit < csv_size ? "report.csv" : "report.md"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("are as they were"), std::string::npos) << r.err;
    EXPECT_EQ(read(work() / "a" / "report.csv"), "old csv\n");
    EXPECT_EQ(read(work() / "a" / "report.md"), "old md\n");
    EXPECT_EQ(extra_files(work() / "a", {"results.jsonl", "sweep.json", "report.csv", "report.md"}), std::vector<std::string>{});
  }
  // The second rename refused (after the first file was swapped in): the first is swapped back,
  // so both are as they were; also when there was no old first file.
  write("work/a/report.csv", "old csv\n");
  write("work/a/report.md", "old md\n");
  ::setenv("DMIASIM_TEST_FAIL_SECOND_RENAME", "1", 1);
  const sp::Result swap = run({"report", "a"});
  fs::remove(work() / "a" / "report.csv");
  fs::remove(work() / "a" / "report.md");
  const sp::Result fresh = run({"report", "a"});
  ::unsetenv("DMIASIM_TEST_FAIL_SECOND_RENAME");
  EXPECT_EQ(swap.code, 3) << swap.err;
  EXPECT_NE(swap.err.find("cannot rename onto a/report.md: Permission denied"), std::string::npos) << swap.err;
  EXPECT_EQ(fresh.code, 3) << fresh.err;
  EXPECT_FALSE(fs::exists(work() / "a" / "report.csv"));
  EXPECT_FALSE(fs::exists(work() / "a" / "report.md"));
  EXPECT_EQ(extra_files(work() / "a", {"results.jsonl", "sweep.json"}), std::vector<std::string>{});
  write("work/a/report.csv", "old csv\n");
  write("work/a/report.md", "old md\n");
  ::setenv("DMIASIM_TEST_FAIL_SECOND_RENAME", "1", 1);
  run({"report", "a"});
  ::unsetenv("DMIASIM_TEST_FAIL_SECOND_RENAME");
  EXPECT_EQ(read(work() / "a" / "report.csv"), "old csv\n");
  EXPECT_EQ(read(work() / "a" / "report.md"), "old md\n");
  EXPECT_EQ(extra_files(work() / "a", {"results.jsonl", "sweep.json", "report.csv", "report.md"}), std::vector<std::string>{});
  // A destination that is a folder: refused before anything moves.
  fs::create_directories(work() / "x.md");
  const sp::Result dir_dest = run({"report", "a", "--out", "x"});
  EXPECT_EQ(dir_dest.code, 3) << dir_dest.err;
  EXPECT_NE(dir_dest.err.find("cannot write x.md: it is a folder"), std::string::npos) << dir_dest.err;
  EXPECT_FALSE(fs::exists(work() / "x.csv"));
  EXPECT_EQ(extra_files(work(), {"small.yaml", "a", "x.md"}), std::vector<std::string>{});
  // A prefix under a file: the system's reason.
  const sp::Result under_file = run({"report", "a", "--out", "small.yaml/r"});
  EXPECT_EQ(under_file.code, 3) << under_file.err;
  EXPECT_NE(under_file.err.find("Not a directory"), std::string::npos) << under_file.err;
}

}  // namespace
}  // namespace dmiasim
