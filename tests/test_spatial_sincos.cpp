// detail::sin_cos (the kinematics' joint-angle sine and cosine) against libm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../libspacedyn/src/sin_cos.hpp"

namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();

TEST(SpatialSinCos, MatchesLibmWithinTwoUlpsOnJointRange) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  for (int i = 0; i < 200000; ++i) {
    const double x = angle(rng);
    double s, c;
    spacedyn::detail::sin_cos(x, s, c);
    ASSERT_NEAR(s, std::sin(x), 2.0 * kUlp) << "x = " << x;
    ASSERT_NEAR(c, std::cos(x), 2.0 * kUlp) << "x = " << x;
  }
}

TEST(SpatialSinCos, QuadrantBoundariesAndSpecialValues) {
  const double pi = std::acos(-1.0);
  for (int k = -16; k <= 16; ++k)
    for (double e : {-1e-12, 0.0, 1e-12}) {
      const double x = k * pi / 4.0 + e;
      double s, c;
      spacedyn::detail::sin_cos(x, s, c);
      EXPECT_NEAR(s, std::sin(x), 2.0 * kUlp) << "x = " << x;
      EXPECT_NEAR(c, std::cos(x), 2.0 * kUlp) << "x = " << x;
    }
  double s, c;
  spacedyn::detail::sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  // large and non-finite arguments fall back to libm
  for (double x : {1e6, -3e7, 1e300}) {
    spacedyn::detail::sin_cos(x, s, c);
    EXPECT_EQ(s, std::sin(x));
    EXPECT_EQ(c, std::cos(x));
  }
  spacedyn::detail::sin_cos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(SpatialSinCos, LargeReducedArgumentsKeepPythagoras) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-1e5, 1e5);
  for (int i = 0; i < 20000; ++i) {
    const double x = angle(rng);
    double s, c;
    spacedyn::detail::sin_cos(x, s, c);
    ASSERT_NEAR(s, std::sin(x), 4.0 * kUlp) << "x = " << x;
    ASSERT_NEAR(c, std::cos(x), 4.0 * kUlp) << "x = " << x;
    ASSERT_NEAR(s * s + c * c, 1.0, 4.0 * kUlp);
  }
}

}  // namespace
