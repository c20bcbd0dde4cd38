// The bad-input corpus (tests/invalid) through the real binary: `dmiasim run NN-name.yaml --out
// DIR`, run from the corpus folder, must exit 2, print exactly the .expected line first on
// stderr and nothing on stdout, and create nothing; the OK cases must run (exit 0).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "subprocess.h"
#include "../invalid/corpus.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

using corpus::corpus_cases;
using corpus::corpus_dir;
using corpus::first_line;

class CliCorpus : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string name = GetParam();
    dir_ = fs::temp_directory_path() / ("dmiasim_cli_corpus_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scratch");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(CliCorpus, ExitsTwoWithTheMessageAndWritesNothing) {
  const std::string name = GetParam();
  const std::string expected = first_line(sp::read_all((corpus_dir() / (name + ".expected")).string()));
  const fs::path out = dir_ / "out";
  const sp::Result r =
      sp::run({"run", name + ".yaml", "--out", out.string(), "-q"}, dir_ / "scratch", corpus_dir().string());
  if (expected == "OK") {
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::is_directory(out));
    return;
  }
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(first_line(r.err), expected);
  EXPECT_TRUE(r.out.empty()) << r.out;
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename(), "scratch") << "written for bad input: " << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, CliCorpus, ::testing::ValuesIn(corpus_cases()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string id = "c" + param_info.param;
                           for (char& ch : id) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return id;
                         });

// A flag that overrides a key (run --frames sets output.frames) on a file whose section has the
// wrong shape: the error points at the file's line and column, not at a --set the user never
// typed, and nothing is written.
TEST(CliFlags, FramesFlagOnAnOutputListPointsAtTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("dmiasim_cli_flags_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "scratch");
  const fs::path scen = dir / "scratch" / "list-output.yaml";
  {
    std::ofstream f(scen);
    f << "lattice: {width: 10, height: 10}\nrobot: {start: [0, 0], goal: [9, 9]}\noutput: [events]\n";
  }
  const fs::path out = dir / "out";
  for (const char* mode : {"none", "events"}) {
    const sp::Result r =
        sp::run({"run", scen.string(), "--out", out.string(), "-q", "--frames", mode}, dir / "scratch");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(first_line(r.err), scen.string() +
                                     ":3:9: output: output is a list, not a map, so the override of output.frames "
                                     "cannot set a key inside it; write output as a map in the file, or leave that "
                                     "override out");
    EXPECT_FALSE(fs::exists(out));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dmiasim
