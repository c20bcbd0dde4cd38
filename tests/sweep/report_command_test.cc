// `dmiasim report` through run_report_command(): files written, exit codes 0, 2 and 3.
#include "app/report_command.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

class ReportCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_report_command_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a");
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const ReportCommandOptions& o) {
    out_.str("");
    err_.str("");
    return run_report_command(o, out_, err_);
  }
  void write(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
  }
  fs::path dir_;
  std::ostringstream out_, err_;
};

const char* const kLine =
    R"({"params":{"planner.algorithm":"dmia"},"run_id":"abc","seed":1,"summary":{"outcome":"reached",)"
    R"("executed":{"F":50,"distance":40,"turns":4,"clearance":6,"cells":41},"steps":60,"replans":1,"danger_signals":1,)"
    R"("collisions":{"count":0},"events":2,"planner_wall_ms":{"median_ms":0.5,"p95_ms":0.7,"total_ms":1.2}}})";

TEST_F(ReportCommand, WritesCsvAndMarkdownBesideTheFirstFolder) {
  write(dir_ / "a" / "results.jsonl", std::string(kLine) + "\n");
  ASSERT_EQ(run({{(dir_ / "a").string()}, ""}), kExitOk) << err_.str();
  EXPECT_TRUE(fs::exists(dir_ / "a" / "report.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "a" / "report.md"));
  EXPECT_NE(out_.str().find("| dmia | 1 | 1.00 [0.21, 1.00] | 50.00 (n=1) |"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("1 run in 1 combination"), std::string::npos) << out_.str();
  ASSERT_EQ(run({{(dir_ / "a").string()}, (dir_ / "out" / "merged").string()}), kExitOk) << err_.str();
  EXPECT_TRUE(fs::exists(dir_ / "out" / "merged.csv"));
}

TEST_F(ReportCommand, AFolderWithoutResultsIsBadInput) {
  EXPECT_EQ(run({{(dir_ / "a").string()}, ""}), kExitBadInput);
  EXPECT_NE(err_.str().find("no results file"), std::string::npos) << err_.str();
  EXPECT_EQ(run({{(dir_ / "missing").string()}, ""}), kExitBadInput);
  EXPECT_FALSE(fs::exists(dir_ / "a" / "report.csv"));
}

TEST_F(ReportCommand, NoFinishedRunsIsBadInput) {
  write(dir_ / "a" / "results.jsonl", "{\"run_id\":\"torn");
  EXPECT_EQ(run({{(dir_ / "a").string()}, ""}), kExitBadInput);
  EXPECT_NE(err_.str().find("incomplete"), std::string::npos) << err_.str();
  EXPECT_NE(err_.str().find("no finished runs"), std::string::npos) << err_.str();
}

TEST_F(ReportCommand, AnUnwritablePrefixIsAnIoError) {
  write(dir_ / "a" / "results.jsonl", std::string(kLine) + "\n");
  write(dir_ / "file", "x");  // a file where the prefix's folder should be
  EXPECT_EQ(run({{(dir_ / "a").string()}, (dir_ / "file" / "report").string()}), kExitInternal);
  EXPECT_NE(err_.str().find("cannot create " + (dir_ / "file").string() + ": Not a directory; nothing written"),
            std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "a" / "report.csv"));
}

}  // namespace
}  // namespace dmiasim
