#include "core/number_text.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

namespace dmiasim {
namespace {

TEST(ShortestNumber, PrintsTheShortestTextThatReadsBack) {
  EXPECT_EQ(shortest_number(33.585554), "33.585554");  // %.17g gives 33.585554000000002
  EXPECT_EQ(shortest_number(0.1), "0.1");
  EXPECT_EQ(shortest_number(59.0), "59");
  EXPECT_EQ(shortest_number(-2.5), "-2.5");
  EXPECT_EQ(shortest_number(0.0), "0");
  for (double v : {1.0 / 3.0, 2.0 / 3.0, 1e-300, 1.7976931348623157e308, 123456.789e-7}) {
    EXPECT_EQ(std::strtod(shortest_number(v).c_str(), nullptr), v) << shortest_number(v);
  }
}

TEST(ShortestNumber, NamesNonFiniteValues) {
  EXPECT_EQ(shortest_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(shortest_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(shortest_number(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace dmiasim
