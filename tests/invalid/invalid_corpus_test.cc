// The bad-input corpus: each NN-name.yaml in this folder is loaded (from this folder, by its bare
// name, so messages are portable) and its error's first line must equal NN-name.expected's first
// line. An .expected file reading OK marks a file that must load (BOM, CRLF).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "corpus.h"
#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

using corpus::corpus_cases;
using corpus::corpus_dir;
using corpus::first_line;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class InvalidCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(InvalidCorpus, FailsWithTheExpectedMessage) {
  const std::string name = GetParam();
  const fs::path expected_file = corpus_dir() / (name + ".expected");
  ASSERT_TRUE(fs::exists(expected_file)) << "missing " << expected_file;
  const std::string expected = first_line(read_text(expected_file));

  const fs::path old_cwd = fs::current_path();
  fs::current_path(corpus_dir());  // so the messages name files as the corpus does
  std::string got = "OK";
  try {
    load_scenario_file(name + ".yaml");
  } catch (const InputError& e) {
    got = first_line(e.what());
  }
  fs::current_path(old_cwd);
  EXPECT_EQ(got, expected) << "case " << name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, InvalidCorpus, ::testing::ValuesIn(corpus_cases()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string id = "c" + param_info.param;
                           for (char& ch : id) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return id;
                         });

TEST(InvalidCorpusSize, HasAtLeastFortyCases) { EXPECT_GE(corpus_cases().size(), 40u); }

}  // namespace
}  // namespace dmiasim
