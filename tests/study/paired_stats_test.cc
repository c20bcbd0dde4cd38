// Paired tests and binomial intervals (study/paired_stats.h). Reference values were computed
// independently with SciPy 1.10 (stats.wilcoxon, stats.ttest_rel, stats.norm.ppf), by brute-force
// enumeration of all 2^n sign assignments for tied samples, and from the Wilson formula.
#include "study/paired_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace dmiasim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Normal, QuantileAndCdf) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.9), 1.2815515655446004, 1e-12);
  EXPECT_NEAR(normal_quantile(0.025), -1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_cdf(0.0), 0.5, 1e-15);
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-12);
}

// Fisher's corn data (Darwin's plants), the classic signed-rank example: W- = 24, exact p.
TEST(Wilcoxon, ExactWithoutTiesMatchesTheTextbook) {
  const Wilcoxon w = wilcoxon_signed_rank({6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75});
  EXPECT_EQ(w.n_pairs, 15u);
  EXPECT_EQ(w.n_ranked, 15u);
  EXPECT_EQ(w.zeros, 0u);
  EXPECT_FALSE(w.ties);
  EXPECT_TRUE(w.exact);
  EXPECT_DOUBLE_EQ(w.w_minus, 24.0);
  EXPECT_DOUBLE_EQ(w.w_plus, 120.0 - 24.0);
  EXPECT_DOUBLE_EQ(w.p_two_sided, 0.041259765625);  // 338 * 2 / 2^15
}

// Ties and zeros: 14 differences, 2 zeros dropped, tie groups |1.5| x2, |3| x3, |6| x2.
// Brute force over the 2^12 sign assignments of the mid-ranks: W+ = 60, p = 0.10546875.
TEST(Wilcoxon, ExactWithTiesAndZeros) {
  const Wilcoxon w = wilcoxon_signed_rank({1.5, -1.5, 2, 3, 3, 3, -4, 5, 0, 6, -6, 7, 0, 8});
  EXPECT_EQ(w.zeros, 2u);
  EXPECT_EQ(w.n_ranked, 12u);
  EXPECT_TRUE(w.ties);
  EXPECT_TRUE(w.exact);
  EXPECT_DOUBLE_EQ(w.w_plus, 60.0);
  EXPECT_DOUBLE_EQ(w.w_minus, 78.0 - 60.0);
  EXPECT_NEAR(w.p_two_sided, 0.10546875, 1e-14);
}

// 60 differences, 4 zeros, heavy ties: the normal approximation (n = 56 > 50) with the tie and
// continuity corrections; SciPy: wilcoxon(zero_method='wilcox', correction=True, mode='approx').
TEST(Wilcoxon, NormalApproximationBeyondFiftyMatchesSciPy) {
  const std::vector<double> d = {-1, 0,  -2, -4, -2, -4, -1, 3,  -2, -3, 0,  0,  -1, -4, -1, 1,  -5, -2, -7, -5,
                                 -7, -2, -5, 0,  -1, -2, -9, -3, -1, -1, -6, -2, -4, -3, 2,  -3, -1, 2,  -3, -1,
                                 -1, -1, -5, -1, 3,  -6, 2,  -1, -3, 5,  1,  -5, -1, 1,  -2, 1,  -1, 1,  3,  -3};
  const Wilcoxon w = wilcoxon_signed_rank(d);
  EXPECT_EQ(w.zeros, 4u);
  EXPECT_EQ(w.n_ranked, 56u);
  EXPECT_FALSE(w.exact);
  EXPECT_DOUBLE_EQ(w.w_plus, 288.5);
  EXPECT_LT(w.z, 0.0);
  EXPECT_NEAR(w.p_two_sided, 2.8804463921341187e-05, 1e-12);
}

TEST(Wilcoxon, AllZerosOrEmptyIsNoTest) {
  const Wilcoxon w = wilcoxon_signed_rank({0, 0, 0});
  EXPECT_FALSE(w.has_test());
  EXPECT_EQ(w.zeros, 3u);
  EXPECT_DOUBLE_EQ(w.p_two_sided, 1.0);
  EXPECT_FALSE(wilcoxon_signed_rank({}).has_test());
}

// One pair only: the exact p of a single rank is 2 * 1/2 = 1.
TEST(Wilcoxon, OnePairHasPOne) {
  const Wilcoxon w = wilcoxon_signed_rank({-3.0});
  EXPECT_TRUE(w.exact);
  EXPECT_DOUBLE_EQ(w.w_minus, 1.0);
  EXPECT_DOUBLE_EQ(w.p_two_sided, 1.0);
}

// Eight differences all of one sign: the smallest exact p, 2 / 2^8.
TEST(Wilcoxon, AllOneSignExact) {
  const Wilcoxon w = wilcoxon_signed_rank({-1, -2, -3, -4, -5, -6, -7, -8});
  EXPECT_DOUBLE_EQ(w.w_plus, 0.0);
  EXPECT_DOUBLE_EQ(w.p_two_sided, 2.0 / 256.0);
}

// SciPy ttest_rel on eight pairs.
TEST(PairedT, MatchesSciPy) {
  const PairedT t =
      paired_t_test({71.2, 68.4, 80.1, 66.0, 75.5, 69.9, 72.3, 70.0}, {69.0, 70.2, 74.3, 66.5, 70.1, 69.0, 71.8, 65.2});
  EXPECT_EQ(t.n, 8u);
  EXPECT_TRUE(t.has_test());
  EXPECT_DOUBLE_EQ(t.df, 7.0);
  EXPECT_NEAR(t.mean_diff, 17.3 / 8.0, 1e-12);  // differences sum to 17.3
  EXPECT_NEAR(t.t, 2.1282163752791905, 1e-10);
  EXPECT_NEAR(t.p_two_sided, 0.07085657546203432, 1e-10);
  EXPECT_LT(t.ci95_low, 0.0);  // p > 0.05: the interval holds 0
  EXPECT_GT(t.ci95_high, 0.0);
  EXPECT_NEAR(0.5 * (t.ci95_low + t.ci95_high), t.mean_diff, 1e-12);
}

TEST(PairedT, DegenerateCasesHaveNoTest) {
  EXPECT_FALSE(paired_t_test({5.0}, {4.0}).has_test());
  const PairedT same = paired_t_test({5, 6, 7}, {4, 5, 6});  // every difference 1
  EXPECT_EQ(same.n, 3u);
  EXPECT_DOUBLE_EQ(same.mean_diff, 1.0);
  EXPECT_FALSE(same.has_test());
  EXPECT_DOUBLE_EQ(same.p_two_sided, 1.0);
  EXPECT_FALSE(paired_t_test({}, {}).has_test());
}

TEST(Wilson, MatchesTheFormula) {
  const struct {
    int k, n;
    double lo, hi;
  } cases[] = {{0, 20, 0.0, 0.16112515805281938},
               {19, 20, 0.763868806553258, 0.9911185511992047},
               {10, 20, 0.2992980081982123, 0.7007019918017877},
               {3, 7, 0.15821985525146975, 0.7495416354723428},
               {20, 20, 0.8388748419471806, 1.0}};
  for (const auto& c : cases) {
    const BinomialCi b = wilson_interval(c.k, c.n);
    EXPECT_NEAR(b.lower, c.lo, 1e-12) << c.k << "/" << c.n;
    EXPECT_NEAR(b.upper, c.hi, 1e-12) << c.k << "/" << c.n;
    EXPECT_DOUBLE_EQ(b.rate, static_cast<double>(c.k) / c.n);
  }
  EXPECT_DOUBLE_EQ(wilson_interval(0, 20).lower, 0.0);
  EXPECT_DOUBLE_EQ(wilson_interval(20, 20).upper, 1.0);
  const BinomialCi none = wilson_interval(0, 0);
  EXPECT_DOUBLE_EQ(none.lower, 0.0);
  EXPECT_DOUBLE_EQ(none.upper, 1.0);
}

// Ten seeds: a fails on two (ranked worst), one seed ties; brute force with the two failures as
// the largest differences (mid-rank 8.5 each): W+ = 19, p = 0.70703125 over 2^9 assignments.
TEST(ComparePaired, UnreachedRunsRankWorst) {
  const std::optional<double> x;  // not reached
  const std::vector<std::optional<double>> a = {10.0, 20.0, 32.0, 40.0, x, x, 70.0, 77.5, 86.0, 94.0};
  const std::vector<std::optional<double>> b = {13.0, 21.0, 30.0, 45.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0};
  const PairedComparison c = compare_paired(a, b);
  EXPECT_EQ(c.n_pairs, 10u);
  EXPECT_EQ(c.both_reached, 8u);
  EXPECT_EQ(c.only_b_reached, 2u);
  EXPECT_EQ(c.only_a_reached, 0u);
  EXPECT_EQ(c.neither_reached, 0u);
  EXPECT_EQ(c.with_unreached(), 2u);
  EXPECT_EQ(c.t.n, 8u);
  EXPECT_EQ(c.wilcoxon.n_pairs, 10u);
  EXPECT_EQ(c.wilcoxon.zeros, 1u);
  EXPECT_DOUBLE_EQ(c.wilcoxon.w_plus, 19.0);
  EXPECT_NEAR(c.wilcoxon.p_two_sided, 0.70703125, 1e-14);
}

TEST(ComparePaired, BothUnreachedIsAZeroAndOnlyBFailingFavoursA) {
  const std::optional<double> x;
  const PairedComparison c = compare_paired({x, 5.0, 6.0}, {x, x, 7.0});
  EXPECT_EQ(c.neither_reached, 1u);
  EXPECT_EQ(c.only_a_reached, 1u);
  EXPECT_EQ(c.both_reached, 1u);
  EXPECT_EQ(c.wilcoxon.zeros, 1u);
  EXPECT_DOUBLE_EQ(c.wilcoxon.w_plus, 0.0);   // both ranked differences favour a
  EXPECT_DOUBLE_EQ(c.wilcoxon.w_minus, 3.0);  // ranks 1 (-1) and 2 (-inf)
  EXPECT_DOUBLE_EQ(c.wilcoxon.p_two_sided, 0.5);
  EXPECT_FALSE(c.t.has_test());
}

TEST(Wilcoxon, InfinitiesTieWithEachOther) {
  const Wilcoxon w = wilcoxon_signed_rank({kInf, -kInf, 1.0});
  EXPECT_TRUE(w.ties);
  EXPECT_DOUBLE_EQ(w.w_plus, 1.0 + 2.5);
  EXPECT_DOUBLE_EQ(w.w_minus, 2.5);
}

}  // namespace
}  // namespace dmiasim
