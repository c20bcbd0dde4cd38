// The one-sided Wilcoxon signed-rank test for paired samples, exact (no normal approximation):
// the statistical test of the ablation test. Small n only (the null distribution is counted over
// all 2^n sign patterns by dynamic programming over rank sums).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dmiasim::testing_stats {

struct SignedRank {
  int n = 0;               ///< pairs with a non-zero difference (zeros are dropped)
  double w_plus = 0.0;     ///< sum of the ranks of the positive differences
  double p_value = 1.0;    ///< P(W+ >= w_plus) under H0 (differences symmetric about 0)
};

/// H1: the differences d_i tend to be positive. Ties in |d| get their average rank.
inline SignedRank signed_rank_greater(const std::vector<double>& d) {
  std::vector<double> nz;
  for (const double v : d) {
    if (std::abs(v) > 1e-12) nz.push_back(v);
  }
  SignedRank out;
  out.n = static_cast<int>(nz.size());
  if (out.n == 0) return out;
  std::vector<std::size_t> order(nz.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(nz[a]) < std::abs(nz[b]); });
  // Doubled ranks are integers even with ties (average of k consecutive ranks, times 2).
  std::vector<int> rank2(nz.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::abs(std::abs(nz[order[j + 1]]) - std::abs(nz[order[i]])) <= 1e-12) ++j;
    const int r2 = static_cast<int>(i + 1 + j + 1);  // 2 * average of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = r2;
    i = j + 1;
  }
  int w2 = 0, total2 = 0;
  for (std::size_t i = 0; i < nz.size(); ++i) {
    total2 += rank2[i];
    if (nz[i] > 0) w2 += rank2[i];
  }
  out.w_plus = w2 / 2.0;
  // ways[s]: sign patterns whose positive doubled ranks sum to s.
  std::vector<double> ways(static_cast<std::size_t>(total2) + 1, 0.0);
  ways[0] = 1.0;
  for (const int r : rank2) {
    for (int s = total2; s >= r; --s) ways[static_cast<std::size_t>(s)] += ways[static_cast<std::size_t>(s - r)];
  }
  double tail = 0.0;
  for (int s = w2; s <= total2; ++s) tail += ways[static_cast<std::size_t>(s)];
  out.p_value = tail / std::ldexp(1.0, out.n);
  return out;
}

}  // namespace dmiasim::testing_stats
