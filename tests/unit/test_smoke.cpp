#include <gtest/gtest.h>

#include "core/types.hpp"

TEST(Units, KnotConversionRoundTrips) {
  EXPECT_DOUBLE_EQ(dicamp::core::ms2knots(dicamp::core::knots2ms(15.0)), 15.0);
  EXPECT_NEAR(dicamp::core::knots2ms(1.0), 0.514444, 1e-6);
}
