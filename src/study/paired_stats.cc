#include "study/paired_stats.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include "study/stats.h"

namespace dmiasim {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double normal_quantile(double p) {
  assert(p > 0.0 && p < 1.0);
  if (p < 0.5) return -normal_quantile(1.0 - p);
  double lo = 0.0, hi = 1.0;
  while (normal_cdf(hi) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

BinomialCi wilson_interval(int successes, int trials, double level) {
  assert(trials >= 0 && successes >= 0 && successes <= trials && level > 0.0 && level < 1.0);
  BinomialCi c;
  c.successes = successes;
  c.trials = trials;
  c.level = level;
  if (trials == 0) {
    c.upper = 1.0;  // nothing observed: every rate is possible
    return c;
  }
  const double n = trials;
  const double p = successes / n;
  const double z = normal_quantile(1.0 - 0.5 * (1.0 - level));
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  c.rate = p;
  c.lower = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  c.upper = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return c;
}

PairedT paired_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  assert(a.size() == b.size());
  PairedT r;
  r.n = a.size();
  if (r.n == 0) return r;
  std::vector<double> d(r.n);
  for (std::size_t i = 0; i < r.n; ++i) {
    assert(std::isfinite(a[i]) && std::isfinite(b[i]));
    d[i] = a[i] - b[i];
  }
  const MeanCi m = mean_ci95(d);
  r.mean_diff = m.mean;
  r.sd_diff = m.stddev;
  r.df = static_cast<double>(r.n) - 1.0;
  if (r.n >= 2) {
    r.ci95_low = m.mean - m.half_width;
    r.ci95_high = m.mean + m.half_width;
  }
  if (!r.has_test()) return r;
  r.t = r.mean_diff / (r.sd_diff / std::sqrt(static_cast<double>(r.n)));
  r.p_two_sided = std::min(1.0, 2.0 * student_t_cdf(-std::fabs(r.t), r.df));
  return r;
}

Wilcoxon wilcoxon_signed_rank(const std::vector<double>& differences) {
  Wilcoxon w;
  w.n_pairs = differences.size();
  std::vector<double> d;
  for (double x : differences) {
    assert(!std::isnan(x));
    if (x == 0.0) {
      ++w.zeros;
    } else {
      d.push_back(x);
    }
  }
  w.n_ranked = d.size();
  if (d.empty()) return w;
  const std::size_t n = d.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return std::fabs(d[i]) < std::fabs(d[j]); });
  // Doubled mid-ranks are integers: ranks k+1 .. m of a tie group have mid-rank (k+1+m)/2.
  std::vector<long> rank2(n);
  double tie_term = 0.0;  // sum of t^3 - t over tie groups
  for (std::size_t k = 0; k < n;) {
    std::size_t m = k + 1;
    while (m < n && std::fabs(d[order[m]]) == std::fabs(d[order[k]])) ++m;
    const long r2 = static_cast<long>(k + 1 + m);
    for (std::size_t q = k; q < m; ++q) rank2[order[q]] = r2;
    const double t = static_cast<double>(m - k);
    if (m - k > 1) {
      w.ties = true;
      tie_term += t * t * t - t;
    }
    k = m;
  }
  long w2_plus = 0, total2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    total2 += rank2[i];
    if (d[i] > 0.0) w2_plus += rank2[i];
  }
  w.w_plus = 0.5 * static_cast<double>(w2_plus);
  w.w_minus = 0.5 * static_cast<double>(total2 - w2_plus);

  if (n <= kWilcoxonExactMax) {
    // Under H0 each rank carries a + or - sign with probability 1/2, independently:
    // the distribution of 2 W+ over the sums of subsets of the doubled ranks.
    std::vector<double> prob(static_cast<std::size_t>(total2) + 1, 0.0);
    prob[0] = 1.0;
    long reach = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const long r = rank2[i];
      reach += r;
      for (long s = reach; s >= 0; --s) {
        const double with = s >= r ? prob[static_cast<std::size_t>(s - r)] : 0.0;
        prob[static_cast<std::size_t>(s)] = 0.5 * (prob[static_cast<std::size_t>(s)] + with);
      }
    }
    double low = 0.0, high = 0.0;  // P(2W+ <= observed), P(2W+ >= observed)
    for (long s = 0; s <= total2; ++s) {
      if (s <= w2_plus) low += prob[static_cast<std::size_t>(s)];
      if (s >= w2_plus) high += prob[static_cast<std::size_t>(s)];
    }
    w.exact = true;
    w.p_two_sided = std::min(1.0, 2.0 * std::min(low, high));
    return w;
  }
  const double nn = static_cast<double>(n);
  const double mean = nn * (nn + 1.0) / 4.0;
  const double var = nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - tie_term / 48.0;
  const double dev = std::max(0.0, std::fabs(w.w_plus - mean) - 0.5);
  w.z = var > 0.0 ? std::copysign(dev / std::sqrt(var), w.w_plus - mean) : 0.0;
  w.p_two_sided = var > 0.0 ? std::min(1.0, 2.0 * normal_cdf(-std::fabs(w.z))) : 1.0;
  return w;
}

PairedComparison compare_paired(const std::vector<std::optional<double>>& a,
                                const std::vector<std::optional<double>>& b) {
  assert(a.size() == b.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PairedComparison c;
  c.n_pairs = a.size();
  std::vector<double> fa, fb, diffs;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] && b[i]) {
      ++c.both_reached;
      fa.push_back(*a[i]);
      fb.push_back(*b[i]);
      diffs.push_back(*a[i] - *b[i]);
    } else if (a[i]) {
      ++c.only_a_reached;
      diffs.push_back(-kInf);  // b failed: a is better
    } else if (b[i]) {
      ++c.only_b_reached;
      diffs.push_back(kInf);  // a failed: a is worse
    } else {
      ++c.neither_reached;
      diffs.push_back(0.0);
    }
  }
  c.t = paired_t_test(fa, fb);
  c.wilcoxon = wilcoxon_signed_rank(diffs);
  return c;
}

const char* paired_t_rule() {
  return "paired t on d = F(a) - F(b) of executed F over the seeds where both runs reached the goal; "
         "two-sided p from Student t with n - 1 degrees of freedom";
}

const char* wilcoxon_rule() {
  return "Wilcoxon signed-rank on d = F(a) - F(b) over every seed: a run that did not reach the goal ranks worse "
         "than every reached run (d = +inf if only a failed, -inf if only b failed), two failed runs tie (d = 0); "
         "zeros dropped, ties mid-ranked; two-sided p exact up to 50 ranked pairs, else normal with tie correction "
         "and continuity correction 1/2";
}

const char* wilson_rule() { return "success: reached runs / runs with the 95% Wilson score interval"; }

}  // namespace dmiasim
