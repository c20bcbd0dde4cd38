// File names inside a scenario resolve against the scenario file's own folder, wherever dmiasim
// is started from; absolute names work as they are.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

constexpr const char* kMap = "type octile\nheight 4\nwidth 6\nmap\n......\n.@@@@.\n......\n......\n";

class ScenarioPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_paths_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenarios" / "maps");
    fs::create_directories(dir_ / "elsewhere");
    fs::create_directories(dir_ / "scratch");
    std::ofstream(dir_ / "scenarios" / "maps" / "small.map") << kMap;
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write_scenario(const std::string& map_file) const {
    std::ofstream(dir_ / "scenarios" / "s.yaml")
        << "map: {file: " << map_file << "}\nrobot: {start: [0, 0], goal: [5, 3]}\nplanner: {algorithm: astar}\n";
  }
  // Runs from dir_/elsewhere with the scenario named relative to that folder.
  sp::Result run() const {
    return sp::run({"run", "../scenarios/s.yaml", "--out", (dir_ / "out").string(), "--frames", "none", "-q"},
                   dir_ / "scratch", (dir_ / "elsewhere").string());
  }
  fs::path dir_;
};

TEST_F(ScenarioPaths, RelativeMapFileResolvesAgainstTheScenarioFolder) {
  write_scenario("maps/small.map");
  const sp::Result r = run();
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(sp::read_all((dir_ / "out" / "summary.json").string()));
  EXPECT_EQ(s["outcome"], "reached");
  EXPECT_EQ(s["scenario"]["lattice"]["width"], 6);
}

TEST_F(ScenarioPaths, RelativeMapFileIsNotLookedUpInTheWorkingFolder) {
  // The map sits next to where dmiasim runs, not next to the scenario: it is not found.
  fs::create_directories(dir_ / "elsewhere" / "maps");
  fs::copy_file(dir_ / "scenarios" / "maps" / "small.map", dir_ / "elsewhere" / "maps" / "other.map");
  write_scenario("maps/other.map");
  const sp::Result r = run();
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("maps/other.map"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(ScenarioPaths, AbsoluteMapFileIsUsedAsItIs) {
  write_scenario((dir_ / "scenarios" / "maps" / "small.map").string());
  const sp::Result r = run();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json"));
}

}  // namespace
}  // namespace dmiasim
