#include "sim/expect.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace dmiasim {
namespace {

RunResult result() {
  RunResult r;
  r.outcome = "reached";
  r.collisions = 0;
  r.replans = 5;
  r.f = 41.5;
  r.steps = 120;
  return r;
}

TEST(Expect, NoExpectationsChecksNothing) {
  const ExpectReport rep = check_expectations(ExpectSpec{}, result());
  EXPECT_EQ(rep.checked, 0);
  EXPECT_TRUE(rep.ok());
}

TEST(Expect, AllSixPass) {
  ExpectSpec e;
  e.outcome = "reached";
  e.collisions_max = 0;
  e.replans_min = 5;
  e.replans_max = 5;
  e.f_max = 41.5;
  e.steps_max = 120;
  const ExpectReport rep = check_expectations(e, result());
  EXPECT_EQ(rep.checked, 6);
  EXPECT_TRUE(rep.ok());
}

TEST(Expect, FailureMessagesNameKeyBoundAndValue) {
  ExpectSpec e;
  e.outcome = "no_path";
  e.collisions_max = 0;
  e.replans_max = 3;
  e.replans_min = 6;
  e.f_max = 40.0;
  e.steps_max = 100;
  RunResult r = result();
  r.collisions = 2;
  const ExpectReport rep = check_expectations(e, r);
  EXPECT_EQ(rep.checked, 6);
  ASSERT_EQ(rep.failures.size(), 6u);
  EXPECT_EQ(rep.failures[0], "expect.outcome: expected no_path, got reached");
  EXPECT_EQ(rep.failures[1], "expect.collisions_max: expected <= 0, got 2");
  EXPECT_EQ(rep.failures[2], "expect.replans_min: expected >= 6, got 5");
  EXPECT_EQ(rep.failures[3], "expect.replans_max: expected <= 3, got 5");
  EXPECT_EQ(rep.failures[4], "expect.f_max: expected <= 40, got 41.5");
  EXPECT_EQ(rep.failures[5], "expect.steps_max: expected <= 100, got 120");
}

TEST(Expect, WorkCountersPassAndFail) {
  ExpectSpec e;
  e.fallbacks_max = 0;
  e.infeasible_max = 2;
  e.danger_replans_min = 3;
  RunResult r = result();
  r.danger_replans = 3;
  r.infeasible = 2;
  ExpectReport rep = check_expectations(e, r);
  EXPECT_EQ(rep.checked, 3);
  EXPECT_TRUE(rep.ok());
  r.fallbacks = 1;
  r.infeasible = 3;
  r.danger_replans = 2;
  rep = check_expectations(e, r);
  ASSERT_EQ(rep.failures.size(), 3u);
  EXPECT_EQ(rep.failures[0], "expect.fallbacks_max: expected <= 0, got 1");
  EXPECT_EQ(rep.failures[1], "expect.infeasible_max: expected <= 2, got 3");
  EXPECT_EQ(rep.failures[2], "expect.danger_replans_min: expected >= 3, got 2");
}

TEST(Expect, RunResultFromSummaryReadsEveryCounter) {
  const nlohmann::json s = {{"outcome", "reached"},
                            {"collisions", {{"count", 2}}},
                            {"replans", 7},
                            {"danger_signals", 5},
                            {"executed", {{"F", 44.5}}},
                            {"steps", 90},
                            {"fallbacks", 3},
                            {"infeasible_events", 4}};
  const RunResult r = run_result_from_summary(s);
  EXPECT_EQ(r.outcome, "reached");
  EXPECT_EQ(r.collisions, 2);
  EXPECT_EQ(r.replans, 7);
  EXPECT_EQ(r.danger_replans, 5);
  EXPECT_DOUBLE_EQ(r.f, 44.5);
  EXPECT_EQ(r.steps, 90);
  EXPECT_EQ(r.fallbacks, 3);
  EXPECT_EQ(r.infeasible, 4);
  // An older summary without the counters reads as zero.
  EXPECT_EQ(run_result_from_summary(nlohmann::json{{"outcome", "reached"}}).fallbacks, 0);
}

}  // namespace
}  // namespace dmiasim
