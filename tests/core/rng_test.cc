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

// The named streams the program uses, pinned value by value for seed 42: the stream seed
// (FNV-1a of the name, rotated, xor the scenario seed), splitmix64 seeding and xoshiro256**.
// Computed once from the algorithm's definition (outside this code); a change here changes how
// every obstacle moves or every DMIA-PP run searches.
TEST(Rng, PinnedNamedStreams) {
  EXPECT_EQ(fnv1a64("obstacles"), 0x2c012bf6d23c77d5ull);
  Rng obstacles(42, "obstacles");
  EXPECT_EQ(obstacles.next_u64(), 0x0e0d02832c62b289ull);
  EXPECT_EQ(obstacles.next_u64(), 0x6be3a0fbf1cf097aull);
  EXPECT_EQ(obstacles.next_u64(), 0x33d6006cbf05934full);
  EXPECT_EQ(obstacles.next_u64(), 0x5e3b8b5a3acb0ea7ull);
  Rng dmia(42, "planner.dmia");
  EXPECT_EQ(dmia.next_u64(), 0x1387e3dd91da2306ull);
  EXPECT_EQ(dmia.next_u64(), 0xd1c69280a19f5084ull);
  EXPECT_EQ(dmia.next_u64(), 0x574b5609cb556f20ull);
  EXPECT_EQ(dmia.next_u64(), 0x061cc17587da1a98ull);
  // The distributions on top: uniform() keeps the top 53 bits, uniform_int() multiplies and shifts.
  Rng u(42, "planner.dmia");
  EXPECT_DOUBLE_EQ(u.uniform(), 0.07629226836602543);
  EXPECT_DOUBLE_EQ(u.uniform(), 0.8194362224618292);
  EXPECT_DOUBLE_EQ(u.uniform(), 0.3409932874595448);
  Rng ints(42, "obstacles");
  EXPECT_EQ(ints.uniform_int(0, 9), 0);
  EXPECT_EQ(ints.uniform_int(0, 9), 4);
  EXPECT_EQ(ints.uniform_int(0, 9), 2);
  EXPECT_EQ(ints.uniform_int(0, 9), 3);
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
