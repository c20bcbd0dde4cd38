// `dmiasim compare --jobs N` through the real binary: seeds side by side on N threads give the same
// compare.json as --jobs 1 once the wall times (the *_ms keys) are taken out, with and without the
// equal-evaluations pairing (each seed's dmia run sets its ais run's budget); a bad N is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
using nlohmann::json;

/// `j` without the keys that end in "_ms" (wall times), at any depth.
json without_ms(const json& j) {
  if (j.is_object()) {
    json o = json::object();
    for (const auto& [k, v] : j.items()) {
      if (k.size() >= 3 && k.compare(k.size() - 3, 3, "_ms") == 0) continue;
      o[k] = without_ms(v);
    }
    return o;
  }
  if (j.is_array()) {
    json a = json::array();
    for (const auto& v : j) a.push_back(without_ms(v));
    return a;
  }
  return j;
}

class CompareJobs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("compare_jobs_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  json compare(const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"compare",
                                     std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig4-online-e1.yaml",
                                     "--quiet",
                                     "--seeds",
                                     "1-5",
                                     "--out",
                                     (dir_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const sp::Result r = sp::run(args, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream f(dir_ / out / "compare.json");
    return json::parse(f);
  }
  fs::path dir_;
};

TEST_F(CompareJobs, TwoThreadsWriteWhatOneWritesApartFromWallTimes) {
  const json one = compare("one", {"--planners", "dmia,ais,astar,dmia-repair", "--jobs", "1"});
  const json two = compare("two", {"--planners", "dmia,ais,astar,dmia-repair", "--jobs", "2"});
  ASSERT_EQ(one["runs"].size(), 20u);
  EXPECT_EQ(without_ms(one), without_ms(two));
  EXPECT_NE(one, two);  // the wall times differ: the _ms keys were there to take out
}

TEST_F(CompareJobs, TheEqualEvaluationsPairingHoldsOnEveryThread) {
  const json one = compare("one", {"--planners", "dmia,ais", "--equal-evaluations", "--jobs", "1"});
  const json three = compare("three", {"--planners", "dmia,ais", "--equal-evaluations", "-j", "3"});
  ASSERT_EQ(one["runs"].size(), 10u);
  EXPECT_EQ(without_ms(one), without_ms(three));
}

TEST_F(CompareJobs, ABadJobCountIsRefused) {
  for (const char* bad : {"0", "-1", "two", "1025"}) {
    const sp::Result r = sp::run({"compare", std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig4-online-e1.yaml",
                                  "--quiet", "--seeds", "1", "--jobs", bad, "--out", (dir_ / "bad").string()},
                                 dir_);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--jobs"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << bad;
  }
}

}  // namespace
}  // namespace dmiasim
