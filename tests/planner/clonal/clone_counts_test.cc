// Step 7, eq. 4: the Q clones shared out in proportion to fitness by the largest-remainder rule,
// pinned on fitness vectors whose remainders have no ties (so the rule, not the tie-break, decides)
// and checked against a reference written out here on random vectors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/rng.h"
#include "planner/clonal/operators.h"

namespace dmiasim {
namespace {

std::vector<int> counts_of(const std::vector<double>& fitness, int q) {
  std::vector<int> counts;
  clone_counts(fitness, q, counts);
  return counts;
}

TEST(CloneCountsExact, LeftOversGoToTheLargestRemainders) {
  // Shares 3.5, 2.1, 1.4: floors 3 + 2 + 1 = 6; the one left over goes to the remainder 0.5.
  EXPECT_EQ(counts_of({0.5, 0.3, 0.2}, 7), (std::vector<int>{4, 2, 1}));
  // Shares 2.94, 2.65, 2.35, 2.06: two left over, to the two largest remainders (0.94, 0.65).
  EXPECT_EQ(counts_of({1.0, 0.9, 0.8, 0.7}, 10), (std::vector<int>{3, 3, 2, 2}));
  // Step 7's fitness 1 / (1 + A_i - A_min) for affinities 10, 11, 13, 14: shares 10.26, 5.13,
  // 2.56, 2.05; the one left over goes to the third (remainder 0.56), not to the last (0.05).
  EXPECT_EQ(counts_of({1.0, 0.5, 0.25, 0.2}, 20), (std::vector<int>{10, 5, 3, 2}));
  // The largest remainder need not belong to the best antibody: shares 1.2, 1.8 -> 1 + 2.
  EXPECT_EQ(counts_of({0.4, 0.6}, 3), (std::vector<int>{1, 2}));
}

TEST(CloneCountsExact, AnAntibodyThatDoesNotProliferateGetsNoClone) {
  // Fitness 0 (not drawn by T_c): share 0, remainder 0, so no left-over clone reaches it.
  EXPECT_EQ(counts_of({1.0, 0.0, 0.5}, 10), (std::vector<int>{7, 0, 3}));
  EXPECT_EQ(counts_of({0.0, 0.0, 1.0, 0.0}, 5), (std::vector<int>{0, 0, 5, 0}));
}

TEST(CloneCountsExact, EqualSharesWhenNoFitnessIsPositive) {
  // Q / n each; the equal remainders go to the earlier (better ranked) ones.
  EXPECT_EQ(counts_of({0.0, 0.0, 0.0}, 7), (std::vector<int>{3, 2, 2}));
  EXPECT_EQ(counts_of({}, 7), (std::vector<int>{}));
  EXPECT_EQ(counts_of({1.0, 2.0}, 0), (std::vector<int>{0, 0}));
}

// The rule written out: floors of the shares, then one more to each of the largest remainders.
std::vector<int> reference(const std::vector<double>& fitness, int q) {
  const std::size_t n = fitness.size();
  double sum = 0.0;
  for (double f : fitness) sum += f;
  std::vector<int> counts(n);
  std::vector<std::size_t> order(n);
  std::vector<double> rest(n);
  int given = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double share = q * fitness[i] / sum;
    counts[i] = static_cast<int>(std::floor(share));
    rest[i] = share - std::floor(share);
    given += counts[i];
  }
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rest[a] > rest[b]; });
  for (std::size_t k = 0; given < q; ++k, ++given) ++counts[order[k]];
  return counts;
}

TEST(CloneCountsExact, RandomFitnessFollowsTheLargestRemainderRule) {
  Rng rng(11, "test.clone_counts");
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = rng.uniform_int(2, 10), q = rng.uniform_int(1, 100);
    std::vector<double> fit(static_cast<std::size_t>(n));
    for (double& f : fit) f = 0.05 + rng.uniform();
    // Skip vectors with two remainders closer than 1e-6: there the tie-break decides.
    const double sum = std::accumulate(fit.begin(), fit.end(), 0.0);
    std::vector<double> rest;
    for (double f : fit) rest.push_back(q * f / sum - std::floor(q * f / sum));
    std::sort(rest.begin(), rest.end());
    bool tie = false;
    for (std::size_t i = 1; i < rest.size(); ++i) tie = tie || rest[i] - rest[i - 1] < 1e-6;
    if (tie) continue;
    ++checked;
    ASSERT_EQ(counts_of(fit, q), reference(fit, q)) << "trial " << trial << ", q " << q;
  }
  EXPECT_GT(checked, 1900);
}

}  // namespace
}  // namespace dmiasim
