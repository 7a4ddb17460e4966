// The Model's structure fast paths (quarter-turn joint mounts and end-point
// frames composed by column reordering, principal-axis inertias rotated with
// fewer multiplications) against the general path on the same model, built with
// ModelOptions::fast_paths = false (tests/test_reference.cpp compares both with the
// reference algorithms).
#include <gtest/gtest.h>

#include "model_cache.hpp"
#include "spacedyn/spacedyn.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

TEST(SignedAxes, QuarterTurnsRoundToExactSignedPermutations) {
  int count = 0;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      for (int c = -2; c <= 2; ++c) {
        const Eigen::Matrix3d R0 = rpy_to_rotation(Eigen::Vector3d(a, b, c) * test::kPi / 2.0);
        Eigen::Matrix3d R = R0;
        const SignedAxes s = round_to_signed_axes(R);
        ASSERT_TRUE(s.valid) << a << b << c;
        EXPECT_LE((R - R0).cwiseAbs().maxCoeff(), 1e-15);
        // every entry exactly 0 or +-1, and the columns are the signed axes
        for (int j = 0; j < 3; ++j) {
          Eigen::Vector3d e = Eigen::Vector3d::Zero();
          e(s.axis[j]) = s.sign[j];
          EXPECT_EQ(R.col(j), e);
        }
        EXPECT_EQ(R.transpose() * R, Eigen::Matrix3d::Identity());
        // as a joint mount: R S R' of a symmetric S moves the entry off the diagonal missing
        // index k to the one missing axis[k], signed by the model's sign_pair[k]
        LinkParameters p = test::random_parameters(1);
        p.Qi[0] = Eigen::Vector3d(a, b, c) * test::kPi / 2.0;
        const Model model(p);
        const detail::SignedMount& mount = detail::cache(model).mounts[1];
        ASSERT_TRUE(mount.valid);
        for (int j = 0; j < 3; ++j) ASSERT_EQ(mount.axis[j], s.axis[j]);
        EXPECT_EQ(mount.permutation, s.axis[0] * 3 + s.axis[1]);
        Eigen::Matrix3d S;
        S << 1.0, 2.0, 3.0, 2.0, 5.0, 6.0, 3.0, 6.0, 9.0;
        const Eigen::Matrix3d C = R * S * R.transpose();
        for (int k = 0; k < 3; ++k) {
          const int i = (k + 1) % 3, j = (k + 2) % 3;
          EXPECT_EQ(C(s.axis[i], s.axis[j]), mount.sign_pair[k] * S(i, j));
        }
        ++count;
      }
  EXPECT_EQ(count, 125);
  // anything else is left alone
  for (double angle : {1e-12, 0.1, test::kPi / 2.0 + 1e-12}) {
    const Eigen::Matrix3d R0 = rpy_to_rotation(Eigen::Vector3d(angle, 0.0, 0.0));
    Eigen::Matrix3d R = R0;
    EXPECT_FALSE(round_to_signed_axes(R).valid) << angle;
    EXPECT_EQ(R, R0);
  }
}

// a random tree with quarter-turn mounts and end-point frames and principal inertias
LinkParameters structured(unsigned seed, double prismatic_fraction) {
  test::RandomModelOptions o;
  o.prismatic_fraction = prismatic_fraction;
  LinkParameters p = test::random_parameters(seed, o);
  std::mt19937 rng(seed + 100);
  auto quarter = [&] {
    Eigen::Vector3d q;
    for (int i = 0; i < 3; ++i)
      q(i) = std::uniform_int_distribution<int>(-2, 2)(rng) * test::kPi / 2.0;
    return q;
  };
  auto principal = [](const Eigen::Matrix3d& I) {
    return Eigen::Matrix3d(I.diagonal().asDiagonal());
  };
  p.inertia0 = principal(p.inertia0);
  for (std::size_t k = 0; k < p.BB.size(); ++k) {
    p.Qi[k] = quarter();
    if (p.SE[k]) p.Qe[k] = quarter();
    p.inertia[k] = principal(p.inertia[k]);
  }
  return p;
}

TEST(FastPaths, AgreeWithTheGeneralPath) {
  // seeds 3-5 with prismatic joints, 6-7 all revolute (the revolute_quarter_turns copies);
  // the general path on the same model with ModelOptions::fast_paths off
  ModelOptions off;
  off.fast_paths = false;
  for (unsigned seed : {3u, 4u, 5u, 6u, 7u}) {
    const double prismatic = seed <= 5 ? 0.3 : 0.0;
    const Model fast(structured(seed, prismatic)), general(structured(seed, prismatic), off);
    ASSERT_TRUE(fast.R_PJ_axes(1).valid && fast.inertia_diagonal(1));
    ASSERT_TRUE(fast.endpoints()[0].R_LE_axes.valid);
    ASSERT_FALSE(general.R_PJ_axes(1).valid || general.inertia_diagonal(1));
    ASSERT_FALSE(general.endpoints()[0].R_LE_axes.valid);
    ASSERT_EQ(detail::cache(fast).revolute_quarter_turns, prismatic == 0.0);
    ASSERT_FALSE(detail::cache(general).revolute_quarter_turns);
    Data df(fast), dg(general);
    const State s = test::random_state(fast, seed);
    const Eigen::VectorXd acc = test::random_vector(fast.num_v(), seed + 1);
    const Loads loads = test::random_loads(fast, seed + 2);
    forward_kinematics(fast, df, s);
    forward_kinematics(general, dg, s);
    for (int b = 0; b <= fast.num_links(); ++b) {
      EXPECT_TRUE(near(df.R_WL[b], dg.R_WL[b], 1e-14)) << b;
      EXPECT_TRUE(near(df.p_WL[b], dg.p_WL[b], 1e-14)) << b;
    }
    for (int k = 0; k < fast.num_endpoints(); ++k) {
      EXPECT_TRUE(near(df.R_WE[k], dg.R_WE[k], 1e-14)) << k;
      EXPECT_TRUE(near(df.p_WE[k], dg.p_WE[k], 1e-14)) << k;
    }
    EXPECT_TRUE(
        near(inverse_dynamics(fast, df, s, acc), inverse_dynamics(general, dg, s, acc), 1e-13));
    EXPECT_TRUE(near(inverse_dynamics(fast, df, s, acc, loads.wrench_E),
                     inverse_dynamics(general, dg, s, acc, loads.wrench_E), 1e-13));
    EXPECT_TRUE(near(inertia_matrix(fast, df, s), inertia_matrix(general, dg, s), 1e-13));
    EXPECT_TRUE(
        near(forward_dynamics(fast, df, s, loads), forward_dynamics(general, dg, s, loads), 1e-13));
    EXPECT_TRUE(
        near(generalized_jacobian(fast, df, s, 0), generalized_jacobian(general, dg, s, 0), 1e-13));
  }
}

TEST(FastPaths, DefaultOptionsKeepThem) {
  // ModelOptions{} is the default constructor's: the same flags, bit for bit the same results
  const LinkParameters p = rrc7_parameters();
  const Model a(p), b(p, ModelOptions{});
  ASSERT_TRUE(detail::cache(a).revolute_quarter_turns && detail::cache(b).revolute_quarter_turns);
  Data da(a), db(b);
  const State s = test::random_state(a, 8);
  EXPECT_EQ(inertia_matrix(a, da, s), inertia_matrix(b, db, s));
  EXPECT_EQ(inverse_dynamics(a, da, s, test::random_vector(a.num_v(), 9)),
            inverse_dynamics(b, db, s, test::random_vector(b.num_v(), 9)));
}

// The joint-angle pass's prismatic fix-up (sin q = 0, cos q = 1, so that q moves the link
// along its axis and does not turn it) runs unless every joint is revolute, whatever the
// mounts: a prismatic joint on a quarter-turn mount, beside revolute ones.
TEST(FastPaths, PrismaticJointOnQuarterTurnMountSlidesWithoutTurning) {
  for (unsigned seed : {3u, 4u, 5u}) {
    const Model model(structured(seed, 0.3));
    int b = 1;
    while (b <= model.num_links() && model.joint_type(b) != JointType::Prismatic) ++b;
    ASSERT_LE(b, model.num_links()) << seed;
    ASSERT_TRUE(model.R_PJ_axes(b).valid);
    ASSERT_FALSE(detail::cache(model).all_revolute);
    ASSERT_FALSE(detail::cache(model).revolute_quarter_turns);
    Data d(model);
    State s = test::random_state(model, seed);
    s.q(b - 1) = 0.7;
    forward_kinematics(model, d, s);
    EXPECT_EQ(d.sin_q[b], 0.0);
    EXPECT_EQ(d.cos_q[b], 1.0);
    const Eigen::Matrix3d R = d.R_WL[b];
    const Eigen::Vector3d p = d.p_WL[b], z = d.z_WJ[b];
    s.q(b - 1) += 0.25;
    forward_kinematics(model, d, s);
    EXPECT_TRUE(near(d.R_WL[b], R, 1e-15)) << seed;
    EXPECT_TRUE(near(d.p_WL[b] - p, 0.25 * z, 1e-12)) << seed;
  }
}

// all_revolute is about the joints alone, revolute_quarter_turns about joints and mounts
TEST(FastPaths, AllRevoluteIgnoresTheMounts) {
  LinkParameters oblique = structured(6, 0.0);
  for (Eigen::Vector3d& q : oblique.Qi) q.x() += 1e-3;  // no mount is a quarter turn now
  const Model quarter(structured(6, 0.0)), general(oblique), prismatic(structured(3, 0.3));
  EXPECT_TRUE(detail::cache(quarter).all_revolute && detail::cache(quarter).revolute_quarter_turns);
  EXPECT_TRUE(detail::cache(general).all_revolute);
  EXPECT_FALSE(detail::cache(general).revolute_quarter_turns);
  EXPECT_FALSE(detail::cache(prismatic).all_revolute ||
               detail::cache(prismatic).revolute_quarter_turns);
  // all revolute on general mounts: the fix-up skipped, every joint turns by its angle
  Data d(general);
  const State s = test::random_state(general, 6);
  forward_kinematics(general, d, s);
  for (int b = 1; b <= general.num_links(); ++b) {
    EXPECT_NEAR(d.sin_q[b], std::sin(s.q(b - 1)), 4e-16) << b;
    EXPECT_NEAR(d.cos_q[b], std::cos(s.q(b - 1)), 4e-16) << b;
  }
}

}  // namespace
}  // namespace spacedyn
