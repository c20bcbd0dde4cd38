// `dmiasim compare` exit codes and files (app/compare_command.h).
#include "app/compare_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

class CompareCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("compare_command_test-" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    o_.scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig4-online-e1.yaml";
    o_.planners = "astar,dstar-lite";
    o_.seeds = "1,2";
    o_.out_dir = dir_ + "/out";
    o_.quiet = true;
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run() {
    out_.str("");
    err_.str("");
    return run_compare_command(o_, out_, err_);
  }
  std::string dir_;
  CompareCommandOptions o_;
  std::ostringstream out_, err_;
};

TEST_F(CompareCommandTest, WritesTheFilesAndPrintsTheTable) {
  ASSERT_EQ(run(), kExitOk) << err_.str();
  EXPECT_NE(out_.str().find("F/F* median"), std::string::npos);
  std::ifstream f(o_.out_dir + "/compare.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["scenario"], "fig4-online-e1");
  EXPECT_EQ(j["rows"]["astar"]["runs"], 2);
  EXPECT_EQ(j["rows"]["astar"]["ratio_median"], 1.0);
  EXPECT_TRUE(fs::exists(o_.out_dir + "/compare.csv"));
  EXPECT_TRUE(fs::exists(o_.out_dir + "/compare.md"));
}

TEST_F(CompareCommandTest, RefusesAnExistingFolderUnlessForced) {
  fs::create_directories(o_.out_dir);
  EXPECT_EQ(run(), kExitBadInput);
  EXPECT_NE(err_.str().find("--force"), std::string::npos);
  o_.force = true;
  EXPECT_EQ(run(), kExitOk) << err_.str();
}

TEST_F(CompareCommandTest, BadInputExitsTwo) {
  CompareCommandOptions good = o_;
  o_.seeds = "5-1";
  EXPECT_EQ(run(), kExitBadInput);
  EXPECT_NE(err_.str().find("--seeds"), std::string::npos);
  o_ = good;
  o_.planners = "astar,rrt";
  EXPECT_EQ(run(), kExitBadInput);
  o_ = good;
  o_.sets = {"seed"};
  EXPECT_EQ(run(), kExitBadInput);
  o_ = good;
  o_.sets = {"planner.dmia.no_such_key=1"};
  EXPECT_EQ(run(), kExitBadInput);
  o_ = good;
  o_.scenario = dir_ + "/missing.yaml";
  EXPECT_EQ(run(), kExitBadInput);
  o_ = good;
  o_.planners = "astar";
  o_.equal_time = true;
  EXPECT_EQ(run(), kExitBadInput);
  EXPECT_FALSE(fs::exists(o_.out_dir));  // nothing written on bad input
}

TEST_F(CompareCommandTest, UnwritableFolderExitsThree) {
  std::ofstream(dir_ + "/file") << "x";
  o_.out_dir = dir_ + "/file/out";  // a folder under a regular file
  EXPECT_EQ(run(), kExitInternal);
}

}  // namespace
}  // namespace dmiasim
