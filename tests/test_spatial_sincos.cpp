// detail::sin_cos (the kinematics' joint-angle sine and cosine) against libm, and its
// two-lane form against the scalar one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../libspacedyn/src/spatial.hpp"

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

TEST(SpatialSinCos, PairMatchesScalarExactly) {
  // the two-lane kernel does the scalar kernel's operations on each lane
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-50.0, 50.0);
  const double special[] = {0.0,
                            -0.0,
                            1e6,
                            -1e300,
                            std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 100000; ++i) {
    double a = angle(rng), b = angle(rng);
    if (i % 1000 == 0) a = special[(i / 1000) % 6];
    if (i % 1000 == 500) b = special[(i / 1000) % 6];
    double sa, ca, sb, cb, s1, c1, s2, c2;
    spacedyn::detail::sin_cos(a, b, sa, ca, sb, cb);
    spacedyn::detail::sin_cos(a, s1, c1);
    spacedyn::detail::sin_cos(b, s2, c2);
    if (std::isnan(a) || std::isinf(a)) {
      ASSERT_TRUE(std::isnan(sa) && std::isnan(ca));
    } else {
      ASSERT_EQ(sa, s1) << "a = " << a;
      ASSERT_EQ(ca, c1) << "a = " << a;
    }
    if (std::isnan(b) || std::isinf(b)) {
      ASSERT_TRUE(std::isnan(sb) && std::isnan(cb));
    } else {
      ASSERT_EQ(sb, s2) << "b = " << b;
      ASSERT_EQ(cb, c2) << "b = " << b;
    }
  }
}

}  // namespace
