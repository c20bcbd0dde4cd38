// The sweep grid (sweep/grid.h): value lists, axes, the cross product, run ids, shards; and the
// --seeds syntax the sweep takes from study/compare.h.
#include "sweep/grid.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "study/compare_report.h"

namespace dmiasim {
namespace {

using Strings = std::vector<std::string>;

// The message an InputError thrown by `f` carries ("" if none was thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SplitValues, PlainCommaList) { EXPECT_EQ(split_values("k", "2,4,8,16"), (Strings{"2", "4", "8", "16"})); }

TEST(SplitValues, CommasInsideBracketsBracesAndQuotesDoNotSplit) {
  EXPECT_EQ(split_values("robot.goal", "[5,6],[7,8]"), (Strings{"[5,6]", "[7,8]"}));
  EXPECT_EQ(split_values("k", "{box: [1, 2]},[[1,2],[3,4]]"), (Strings{"{box: [1, 2]}", "[[1,2],[3,4]]"}));
  EXPECT_EQ(split_values("name", "'a,b',\"c,d\",e"), (Strings{"'a,b'", "\"c,d\"", "e"}));
}

TEST(SplitValues, EmptyEntriesAndUnbalancedBracketsAreRefusedNamingSet) {
  for (const std::string bad : {"2,,4", ",2", "2,", ""}) {
    const std::string msg = error_of([&] { split_values("planner.dmia.danger_radius", bad); });
    EXPECT_EQ(msg.rfind("--set: planner.dmia.danger_radius: ", 0), 0u) << bad << " -> " << msg;
    EXPECT_NE(msg.find("empty value"), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([] { split_values("k", "[1,2"); }).find("unclosed bracket"), std::string::npos);
  EXPECT_NE(error_of([] { split_values("k", "'abc"); }).find("unclosed quote"), std::string::npos);
  EXPECT_NE(error_of([] { split_values("k", "1]"); }).find("unmatched ']'"), std::string::npos);
  EXPECT_NE(error_of([] { split_values("k", "[1}"); }).find("unmatched '}'"), std::string::npos);
}

TEST(ParseAxis, KeyAndValues) {
  const SweepAxis a = parse_axis("planner.algorithm=dmia,ais");
  EXPECT_EQ(a.key, "planner.algorithm");
  EXPECT_EQ(a.values, (Strings{"dmia", "ais"}));
  // Only the first '=' separates: a value may contain one.
  EXPECT_EQ(parse_axis("name=a=b").values, (Strings{"a=b"}));
}

TEST(ParseAxis, MissingKeyOrEqualsIsRefusedNamingSet) {
  for (const std::string bad : {"planner.algorithm", "=1,2"}) {
    const std::string msg = error_of([&] { parse_axis(bad); });
    EXPECT_EQ(msg.rfind("--set: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("is not KEY.PATH=VALUES"), std::string::npos) << msg;
  }
}

TEST(CheckAxes, RefusesTheSeedARepeatedKeyAndARepeatedValue) {
  EXPECT_NE(error_of([] { check_axes({parse_axis("seed=1,2")}); }).find("use --seeds"), std::string::npos);
  EXPECT_NE(error_of([] { check_axes({parse_axis("a=1"), parse_axis("a=2")}); }).find("given twice"), std::string::npos);
  const std::string msg = error_of([] { check_axes({parse_axis("a=1,2,1")}); });
  EXPECT_EQ(msg.rfind("--set: a: value '1' is given twice", 0), 0u) << msg;
  EXPECT_EQ(error_of([] { check_axes({parse_axis("a=1,2"), parse_axis("b=x")}); }), "");
}

TEST(Combinations, CrossProductFirstAxisSlowest) {
  const std::vector<Params> c = combinations({parse_axis("a=1,2"), parse_axis("b=x,y,z")});
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[0], (Params{{"a", "1"}, {"b", "x"}}));
  EXPECT_EQ(c[1], (Params{{"a", "1"}, {"b", "y"}}));
  EXPECT_EQ(c[2], (Params{{"a", "1"}, {"b", "z"}}));
  EXPECT_EQ(c[3], (Params{{"a", "2"}, {"b", "x"}}));
  EXPECT_EQ(c[5], (Params{{"a", "2"}, {"b", "z"}}));
  const std::vector<Params> none = combinations({});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(none[0].empty());
}

TEST(Expand, CombinationMajorSeedsFastestWithUniqueIds) {
  const std::vector<SweepRun> runs =
      expand({parse_axis("planner.algorithm=dmia,ais"), parse_axis("planner.dmia.danger_radius=2,4,8,16")}, {1, 2, 3});
  ASSERT_EQ(runs.size(), 2u * 4u * 3u);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, i);
    EXPECT_EQ(runs[i].combination, i / 3);
    EXPECT_EQ(runs[i].seed, 1 + i % 3);
    EXPECT_EQ(runs[i].id.size(), 16u);
    EXPECT_EQ(runs[i].id, run_id(runs[i].params, runs[i].seed));
    ids.insert(runs[i].id);
  }
  EXPECT_EQ(ids.size(), runs.size());
  EXPECT_EQ(runs[4].params, (Params{{"planner.algorithm", "dmia"}, {"planner.dmia.danger_radius", "4"}}));
}

TEST(RunId, DependsOnParamsAndSeedNotOnAxisOrder) {
  const Params ab = {{"a", "1"}, {"b", "2"}};
  const Params ba = {{"b", "2"}, {"a", "1"}};
  EXPECT_EQ(run_id(ab, 3), run_id(ba, 3));
  EXPECT_NE(run_id(ab, 3), run_id(ab, 4));
  EXPECT_NE(run_id(ab, 3), run_id({{"a", "1"}, {"b", "3"}}, 3));
  // Values are compared as typed: "4" and "4.0" are different runs.
  EXPECT_NE(run_id({{"a", "4"}}, 1), run_id({{"a", "4.0"}}, 1));
  // Pinned: results.jsonl files written earlier must resume with the same ids.
  EXPECT_EQ(params_json(ab).dump(), R"({"a":"1","b":"2"})");
  EXPECT_EQ(run_id({{"planner.algorithm", "dmia"}}, 1), "d78a430956c1632d");
}

TEST(Shard, ParsesKOverN) {
  const Shard s = parse_shard("3/8");
  EXPECT_EQ(s.k, 3u);
  EXPECT_EQ(s.n, 8u);
  EXPECT_TRUE(s.contains(2));
  EXPECT_TRUE(s.contains(10));
  EXPECT_FALSE(s.contains(3));
  EXPECT_TRUE(parse_shard("1/1").contains(12345));
}

TEST(Shard, BadTextIsRefusedNamingShard) {
  for (const std::string bad : {"0/4", "5/4", "1/0", "0/0", "4", "a/b", "1/2x", "-1/2", "/2", "1/", " 1/2"}) {
    const std::string msg = error_of([&] { parse_shard(bad); });
    EXPECT_EQ(msg.rfind("--shard: '" + bad + "' ", 0), 0u) << bad << " -> " << msg;
    EXPECT_NE(msg.find("write K/N with 1 <= K <= N"), std::string::npos) << msg;
  }
}

TEST(Shard, TheShardsPartitionTheRuns) {
  for (std::size_t n : {1u, 2u, 3u, 7u}) {
    std::vector<int> owners(50, 0);
    for (std::size_t k = 1; k <= n; ++k) {
      const Shard s{k, n};
      for (std::size_t i = 0; i < owners.size(); ++i) owners[i] += s.contains(i) ? 1 : 0;
    }
    for (int o : owners) EXPECT_EQ(o, 1) << "n = " << n;
  }
}

TEST(Seeds, RangesListsAndMixes) {
  EXPECT_EQ(parse_seeds("1-5"), (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(parse_seeds("7"), (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(parse_seeds("1,3,5"), (std::vector<std::uint64_t>{1, 3, 5}));
  EXPECT_EQ(parse_seeds("1-3,9,0"), (std::vector<std::uint64_t>{1, 2, 3, 9, 0}));
  EXPECT_EQ(parse_seeds("4-4"), (std::vector<std::uint64_t>{4}));
}

TEST(Seeds, BadTextIsRefusedNamingSeeds) {
  for (const std::string bad : {"", "x", "5-3", "1,,2", "1-", "-3", "1,1", "1-3,2", "1.5", "1-200000"}) {
    const std::string msg = error_of([&] { parse_seeds(bad); });
    EXPECT_EQ(msg.rfind("--seeds: ", 0), 0u) << "'" << bad << "' -> " << msg;
  }
}

}  // namespace
}  // namespace dmiasim
