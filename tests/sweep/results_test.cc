// DIR/results.jsonl (sweep/results.h): scanning, torn last lines, appending under a lock.
#include "sweep/results.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

class ResultsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_results_test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "results.jsonl").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string path_;
};

TEST(ScanResults, CompleteLinesInOrder) {
  const ResultsScan s = scan_results("{\"run_id\":\"a\",\"seed\":1}\n{\"run_id\":\"b\",\"seed\":2}\n");
  ASSERT_EQ(s.records.size(), 2u);
  EXPECT_EQ(s.records[0]["run_id"], "a");
  EXPECT_EQ(s.records[1]["seed"], 2);
  EXPECT_EQ(s.ids, (std::set<std::string>{"a", "b"}));
  EXPECT_FALSE(s.truncated_tail);
  EXPECT_TRUE(s.bad_lines.empty());
}

TEST(ScanResults, ATornLastLineIsNotAResult) {
  const std::string good = "{\"run_id\":\"a\"}\n";
  const ResultsScan s = scan_results(good + "{\"run_id\":\"b\",\"summ");
  ASSERT_EQ(s.records.size(), 1u);
  EXPECT_TRUE(s.truncated_tail);
  EXPECT_EQ(s.good_bytes, good.size());
  EXPECT_EQ(s.ids.count("b"), 0u);
  // Even a complete JSON object without its newline is dropped: the write did not finish.
  const ResultsScan t = scan_results(good + "{\"run_id\":\"b\"}");
  EXPECT_TRUE(t.truncated_tail);
  EXPECT_EQ(t.records.size(), 1u);
}

TEST(ScanResults, BadLinesBlankLinesAndDuplicates) {
  const std::string text =
      "{\"run_id\":\"a\",\"v\":1}\n"
      "\n"
      "not json\n"
      "{\"seed\":3}\n"
      "{\"run_id\":7}\n"
      "{\"run_id\":\"a\",\"v\":2}\n"
      "[1,2]\n";
  const ResultsScan s = scan_results(text);
  ASSERT_EQ(s.records.size(), 1u);
  EXPECT_EQ(s.records[0]["v"], 1);  // the first record of an id wins
  EXPECT_EQ(s.bad_lines, (std::vector<std::size_t>{3, 4, 5, 7}));
  EXPECT_EQ(s.good_bytes, text.size());
  EXPECT_FALSE(s.truncated_tail);
}

TEST(ScanResults, Empty) {
  const ResultsScan s = scan_results("");
  EXPECT_TRUE(s.records.empty());
  EXPECT_EQ(s.good_bytes, 0u);
  EXPECT_FALSE(s.truncated_tail);
}

TEST_F(ResultsFile, MissingFileIsAnEmptyScan) {
  const ResultsScan s = read_results(path_);
  EXPECT_TRUE(s.records.empty());
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(ResultsFile, AppendWritesOneLineEachAndFlushesAtOnce) {
  ResultsAppender a(path_);
  EXPECT_TRUE(a.existing().records.empty());
  a.append("{\"run_id\":\"a\"}");
  // Flushed per line: another reader sees it while the appender is still open.
  EXPECT_EQ(read_file(path_), "{\"run_id\":\"a\"}\n");
  a.append("{\"run_id\":\"b\"}");
  EXPECT_EQ(read_results(path_).records.size(), 2u);
}

TEST_F(ResultsFile, ReopeningKeepsCompleteLinesAndCutsATornTail) {
  write_file(path_, "{\"run_id\":\"a\"}\n{\"run_id\":\"b\"}\n{\"run_id\":\"c\",\"sum");
  {
    ResultsAppender a(path_);
    EXPECT_EQ(a.existing().ids, (std::set<std::string>{"a", "b"}));
    EXPECT_TRUE(a.existing().truncated_tail);
    EXPECT_EQ(a.existing().record_lines, (std::vector<std::size_t>{1, 2}));
    // Nothing is cut until the sweep has checked the folder is its own.
    EXPECT_EQ(read_file(path_), "{\"run_id\":\"a\"}\n{\"run_id\":\"b\"}\n{\"run_id\":\"c\",\"sum");
    a.drop_torn_tail();
    EXPECT_EQ(read_file(path_), "{\"run_id\":\"a\"}\n{\"run_id\":\"b\"}\n");
    a.append("{\"run_id\":\"c\"}");
  }
  EXPECT_EQ(read_file(path_), "{\"run_id\":\"a\"}\n{\"run_id\":\"b\"}\n{\"run_id\":\"c\"}\n");
  ResultsAppender again(path_);
  EXPECT_FALSE(again.existing().truncated_tail);
  EXPECT_EQ(again.existing().records.size(), 3u);
}

TEST_F(ResultsFile, ASecondAppenderOnTheSameFileIsRefused) {
  ResultsAppender first(path_);
  try {
    ResultsAppender second(path_);
    FAIL() << "the second appender got the lock";
  } catch (const SweepIoError& e) {
    EXPECT_NE(std::string(e.what()).find("locked by another running sweep"), std::string::npos) << e.what();
  }
  first.append("{\"run_id\":\"a\"}");
  EXPECT_EQ(read_results(path_).records.size(), 1u);
}

TEST_F(ResultsFile, TheLockIsReleasedOnClose) {
  { ResultsAppender first(path_); }
  EXPECT_NO_THROW(ResultsAppender second(path_));
}

TEST_F(ResultsFile, ConcurrentAppendsNeverInterleave) {
  ResultsAppender a(path_);
  const std::string pad(3000, 'x');  // long lines: a torn write would show
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) a.append("{\"run_id\":\"" + std::to_string(t * 100 + i) + "\",\"pad\":\"" + pad + "\"}");
    });
  }
  for (auto& th : threads) th.join();
  const ResultsScan s = read_results(path_);
  EXPECT_EQ(s.records.size(), 200u);
  EXPECT_TRUE(s.bad_lines.empty());
  EXPECT_FALSE(s.truncated_tail);
}

// Lines are handed over one by one with their offsets, also a line longer than the 1 MiB block
// (it spans reads) and the line after it; a torn tail is reported, not handed over.
TEST_F(ResultsFile, ForEachLineReadsInBlocksAndKnowsEveryOffset) {
  const std::string big(3 * 1024 * 1024 + 17, 'x');
  const std::string text = "first\n\n" + big + "\nlast\ntorn";
  write_file(path_, text);
  std::vector<std::uint64_t> numbers, offsets;
  std::vector<std::string> lines;
  const bool torn = for_each_line(path_, [&](std::uint64_t n, std::uint64_t at, std::string_view line) {
    numbers.push_back(n);
    offsets.push_back(at);
    lines.emplace_back(line);
  });
  EXPECT_TRUE(torn);
  EXPECT_EQ(numbers, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "first");
  EXPECT_EQ(lines[1], "");
  EXPECT_EQ(lines[2], big);
  EXPECT_EQ(lines[3], "last");
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(line_at(path_, offsets[i]), lines[i]) << i;
  EXPECT_EQ(offsets[3], 7u + big.size() + 1u);
  write_file(path_, "a\nb\n");
  EXPECT_FALSE(for_each_line(path_, [](std::uint64_t, std::uint64_t, std::string_view) {}));
  EXPECT_THROW(for_each_line((dir_ / "missing").string(), [](std::uint64_t, std::uint64_t, std::string_view) {}), SweepIoError);
}

TEST_F(ResultsFile, AnUnwritableFolderIsAnIoError) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores file permissions";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(ResultsAppender a(path_), SweepIoError);
  fs::permissions(dir_, fs::perms::owner_all);
}

}  // namespace
}  // namespace dmiasim
