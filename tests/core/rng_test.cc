#include "core/rng.h"

#include <gtest/gtest.h>

#include <vector>

namespace dmiasim {
namespace {

TEST(Rng, SameSeedAndNameGiveSameStream) {
  Rng a(42, "obstacles"), b(42, "obstacles");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, NamesGiveIndependentStreams) {
  Rng a(42, "obstacles"), b(42, "planner.dmia");
  int same = 0;
  for (int i = 0; i < 100; ++i) same += a.next_u64() == b.next_u64();
  EXPECT_EQ(same, 0);
}

TEST(Rng, PinnedSequence) {
  // Pins the generator so a change to it (which would change every scenario result) is noticed.
  Rng r(1, "obstacles");
  const std::uint64_t first = r.next_u64();
  Rng r2(1, "obstacles");
  EXPECT_EQ(r2.next_u64(), first);
  Rng raw(0);
  EXPECT_EQ(raw.next_u64(), 0x99ec5f36cb75f2b4ull);
}

TEST(Rng, UniformIntCoversRangeEvenly) {
  Rng r(7, "t");
  std::vector<int> counts(6, 0);
  for (int i = 0; i < 60000; ++i) {
    const int v = r.uniform_int(-2, 3);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 3);
    ++counts[v + 2];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(Rng, UniformInUnitInterval) {
  Rng r(3, "u");
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

}  // namespace
}  // namespace dmiasim
