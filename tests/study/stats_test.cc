// Student t and the 95% intervals of the sweep report (study/stats.h), against published values.
#include "study/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace dmiasim {
namespace {

// t_{0.975, df} from the standard tables (to 6 decimals).
TEST(StudentT, QuantileMatchesTheTable) {
  const struct {
    double df, t;
  } table[] = {{1, 12.706205}, {2, 4.302653},   {3, 3.182446},   {4, 2.776445},  {5, 2.570582},
               {9, 2.262157},  {10, 2.228139},  {19, 2.093024},  {29, 2.045230}, {30, 2.042272},
               {60, 2.000298}, {100, 1.983972}, {1000, 1.962339}};
  for (const auto& row : table) EXPECT_NEAR(student_t_quantile(0.975, row.df), row.t, 1e-6) << "df = " << row.df;
}

TEST(StudentT, OtherLevelsAndSymmetry) {
  EXPECT_NEAR(student_t_quantile(0.95, 10), 1.812461, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.995, 5), 4.032143, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 10), -2.228139, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.5, 7), 0.0, 1e-9);
  // df = 1 is the Cauchy distribution: quantile tan(pi (p - 1/2)).
  EXPECT_NEAR(student_t_quantile(0.9, 1), std::tan(M_PI * 0.4), 1e-8);
  // Large df approaches the normal 1.959964.
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.959966, 1e-5);
}

TEST(StudentT, CdfKnownValues) {
  EXPECT_DOUBLE_EQ(student_t_cdf(0.0, 3), 0.5);
  EXPECT_NEAR(student_t_cdf(1.0, 1), 0.75, 1e-12);  // Cauchy: 1/2 + atan(1)/pi
  EXPECT_NEAR(student_t_cdf(2.228139, 10), 0.975, 1e-7);
  EXPECT_NEAR(student_t_cdf(-2.228139, 10), 0.025, 1e-7);
  // df = 2 has a closed form: 1/2 + t / (2 sqrt(2 + t^2)).
  for (double t : {-3.0, -0.5, 0.3, 1.7, 8.0}) {
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-12) << t;
  }
}

TEST(MeanCi95, FiveValues) {
  const MeanCi m = mean_ci95({1, 2, 3, 4, 5});
  EXPECT_EQ(m.n, 5u);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.stddev, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(m.half_width, 2.776445 * std::sqrt(2.5) / std::sqrt(5.0), 1e-6);  // 1.963243
  EXPECT_NEAR(m.half_width, 1.963243, 1e-6);
  EXPECT_TRUE(m.has_ci());
}

TEST(MeanCi95, TwentyRunsLikeASweep) {
  std::vector<double> v;
  for (int i = 0; i < 20; ++i) v.push_back(50.0 + (i % 5) * 2.0);  // 50, 52, 54, 56, 58 four times each
  const MeanCi m = mean_ci95(v);
  EXPECT_DOUBLE_EQ(m.mean, 54.0);
  const double s = std::sqrt(4.0 * (16 + 4 + 0 + 4 + 16) / 19.0);
  EXPECT_NEAR(m.stddev, s, 1e-12);
  EXPECT_NEAR(m.half_width, 2.093024 * s / std::sqrt(20.0), 1e-6);
}

TEST(MeanCi95, ConstantValuesHaveAZeroWidthInterval) {
  const MeanCi m = mean_ci95({7, 7, 7});
  EXPECT_DOUBLE_EQ(m.mean, 7.0);
  EXPECT_DOUBLE_EQ(m.half_width, 0.0);
  EXPECT_TRUE(m.has_ci());
}

TEST(MeanCi95, OneOrNoValueHasNoInterval) {
  const MeanCi one = mean_ci95({4.5});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 4.5);
  EXPECT_FALSE(one.has_ci());
  EXPECT_DOUBLE_EQ(one.half_width, 0.0);
  const MeanCi none = mean_ci95({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_FALSE(none.has_ci());
}

}  // namespace
}  // namespace dmiasim
