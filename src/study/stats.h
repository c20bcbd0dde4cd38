// Means with 95% confidence intervals for the sweep report: Student t with n - 1 degrees of
// freedom, the quantile computed from the regularised incomplete beta function (no table).
#pragma once

#include <cstddef>
#include <vector>

namespace dmiasim {

/// P(T <= t) for Student's t with `df` > 0 degrees of freedom.
double student_t_cdf(double t, double df);

/// The t with P(T <= t) = p, for p in (0, 1) and df > 0 (bisection on the cdf, to ~1e-12).
double student_t_quantile(double p, double df);

struct MeanCi {
  std::size_t n = 0;
  double mean = 0.0;
  double stddev = 0.0;      ///< sample standard deviation (n - 1); 0 for n < 2
  double half_width = 0.0;  ///< t_{0.975, n-1} * s / sqrt(n); 0 for n < 2
  bool has_ci() const { return n >= 2; }
};

/// Mean and 95% interval of the values (n = 0: mean 0, no interval).
MeanCi mean_ci95(const std::vector<double>& values);

}  // namespace dmiasim
