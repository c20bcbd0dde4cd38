// Paired tests for two planners run on the same seeds (paired t, Wilcoxon signed-rank) and a
// binomial interval for success rates (Wilson score). Pure functions over plain numbers: used by
// `dmiasim compare` and `dmiasim report`, and tested against values computed independently.
//
// Conventions (the same in every table that prints these):
// - A difference is a - b (planner a minus planner b) of executed F; lower F is better, so a
//   negative mean difference or W+ < W- means a is better.
// - An unreached run has no executed F. compare_paired() keeps every pair and states the rule:
//   the paired t uses only the pairs where both runs reached the goal; the Wilcoxon test uses
//   every pair, with an unreached run ranked worse than every reached run (its difference is
//   +inf when only a failed, -inf when only b failed) and two unreached runs tied (difference 0).
// - Wilcoxon zeros (equal F, or both unreached) are dropped before ranking (Wilcoxon's rule);
//   tied |differences| get their mid-rank.
// - p-values are two-sided.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace dmiasim {

/// P(Z <= z) for the standard normal.
double normal_cdf(double z);
/// The z with P(Z <= z) = p, for p in (0, 1) (bisection on normal_cdf, to ~1e-13).
double normal_quantile(double p);

/// A success rate with its Wilson score interval.
struct BinomialCi {
  int successes = 0;
  int trials = 0;
  double rate = 0.0;   ///< successes / trials (0 when trials == 0)
  double lower = 0.0;  ///< in [0, 1]; 0 when trials == 0
  double upper = 0.0;  ///< in [0, 1]; 1 when trials == 0
  double level = 0.95;
};

/// Wilson score interval for `successes` of `trials` at confidence `level` (two-sided, z from
/// normal_quantile(1 - (1 - level) / 2)). Stays inside [0, 1] and is not degenerate at 0/n or n/n.
BinomialCi wilson_interval(int successes, int trials, double level = 0.95);

/// Paired Student t on the differences d_i = a_i - b_i.
struct PairedT {
  std::size_t n = 0;                       ///< pairs used
  double mean_diff = 0.0;                  ///< mean of a - b
  double sd_diff = 0.0;                    ///< sample standard deviation of a - b (n - 1); 0 for n < 2
  double t = 0.0;                          ///< mean_diff / (sd_diff / sqrt(n)); 0 without a test
  double df = 0.0;                         ///< n - 1
  double p_two_sided = 1.0;                ///< 2 P(T_df >= |t|); 1 without a test
  double ci95_low = 0.0, ci95_high = 0.0;  ///< 95% interval of the mean difference (n >= 2)
  /// A test exists when n >= 2 and the differences are not all equal (sd_diff > 0).
  bool has_test() const { return n >= 2 && sd_diff > 0.0; }
};

/// Paired t over equal-length vectors of finite values (asserted).
PairedT paired_t_test(const std::vector<double>& a, const std::vector<double>& b);

/// Wilcoxon signed-rank test on differences (which may be +-inf: an infinite difference ranks
/// above every finite one, and infinities of either sign tie with each other).
struct Wilcoxon {
  std::size_t n_pairs = 0;   ///< differences given
  std::size_t zeros = 0;     ///< differences equal to 0, dropped before ranking
  std::size_t n_ranked = 0;  ///< n_pairs - zeros
  double w_plus = 0.0;       ///< sum of the ranks of the positive differences (a worse than b)
  double w_minus = 0.0;      ///< sum of the ranks of the negative differences (a better than b)
  bool ties = false;         ///< some |differences| were tied (mid-ranks used)
  bool exact = false;        ///< p from the exact null distribution (n_ranked <= kWilcoxonExactMax)
  double z = 0.0;            ///< the normal approximation's z (0 when exact)
  double p_two_sided = 1.0;  ///< 1 without a test
  bool has_test() const { return n_ranked > 0; }
};

/// Up to this many ranked differences the p-value is exact: the null distribution of W+ is
/// computed over all 2^n sign assignments of the actual (mid-)ranks, so ties are exact too.
/// Beyond, the normal approximation with mean n(n+1)/4, variance n(n+1)(2n+1)/24 minus
/// sum(t^3 - t)/48 over groups of t tied ranks, and a continuity correction of 1/2.
inline constexpr std::size_t kWilcoxonExactMax = 50;

Wilcoxon wilcoxon_signed_rank(const std::vector<double>& differences);

/// Two planners on the same seeds: a[i] and b[i] are the executed F of the i-th seed's runs,
/// none when that run did not reach the goal. The rule for unreached runs is in the file header.
struct PairedComparison {
  std::size_t n_pairs = 0;          ///< seeds with a run of each planner
  std::size_t both_reached = 0;     ///< pairs in the paired t
  std::size_t only_a_reached = 0;   ///< b did not reach: ranked as b worse
  std::size_t only_b_reached = 0;   ///< a did not reach: ranked as a worse
  std::size_t neither_reached = 0;  ///< tied (a Wilcoxon zero)
  /// Pairs with at least one unreached side (only_a + only_b + neither).
  std::size_t with_unreached() const { return only_a_reached + only_b_reached + neither_reached; }
  PairedT t;          ///< over the both_reached pairs
  Wilcoxon wilcoxon;  ///< over all n_pairs, unreached ranked worst
};

/// a and b must have the same length (asserted); reached values must be finite.
PairedComparison compare_paired(const std::vector<std::optional<double>>& a,
                                const std::vector<std::optional<double>>& b);

/// One sentence each, for the notes under a table and the "rules" of a JSON file.
const char* paired_t_rule();
const char* wilcoxon_rule();
const char* wilson_rule();

}  // namespace dmiasim
