#include "core/error.h"

#include <gtest/gtest.h>

namespace dmiasim {
namespace {

TEST(InputError, FormatsFileLineColKeyProblemFix) {
  InputError e({"s.yaml", 3, 7}, "robot.speed_mps", "must be > 0, got -1", "use a positive speed");
  EXPECT_STREQ(e.what(), "s.yaml:3:7: robot.speed_mps: must be > 0, got -1; use a positive speed");
}

TEST(InputError, LeavesOutUnknownParts) {
  InputError e({"s.yaml", 0, 0}, "", "cannot read file", "");
  EXPECT_STREQ(e.what(), "s.yaml: cannot read file");
}

}  // namespace
}  // namespace dmiasim
