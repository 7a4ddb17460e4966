// External wrenches on any link (issue 18, Loads::wrench_L): the generalized force of a link
// wrench against the virtual work of the link's Jacobian, the fast algorithms against the
// reference ones (random trees and chains, fixed and free base, quarter-turn and general mounts,
// prismatic joints, fast and general copies), a link wrench against the end-point wrench it
// equals, forward dynamics inverting inverse dynamics, the momentum rate along rk4_step against
// the sum of external wrenches, and the hostile inputs. File-scope names start with lw_ / kLw
// (unity build).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "model_cache.hpp"
#include "spacedyn/spacedyn.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

constexpr double kLwTol = 1e-13;

/// 6 x (num_links + 1) link wrenches with entries in [-scale, scale].
Matrix6Xd lw_random_wrenches(const Model& m, unsigned seed, double scale = 5.0) {
  const Eigen::VectorXd v = test::random_vector(6 * (m.num_links() + 1), seed, scale);
  return Eigen::Map<const Matrix6Xd>(v.data(), 6, m.num_links() + 1);
}

/// Random loads with link wrenches as well.
Loads lw_loads(const Model& m, unsigned seed) {
  Loads l = test::random_loads(m, seed);
  l.wrench_L = lw_random_wrenches(m, seed + 1000);
  return l;
}

using LwCase = test::NamedParameters;

const std::vector<LwCase>& lw_cases() {
  static const std::vector<LwCase> cases =
      test::random_cases({1u, 2u}, /*revolute_tree=*/false, /*rrc7_no_gravity=*/false);
  return cases;
}

/// f(model, state, where, seed) for every case, on the default model and on its general copy.
template <class F>
void lw_for_each(F&& f) {
  test::for_each_case(lw_cases(), {5u, 6u}, std::forward<F>(f));
}

/// The applied generalized force (F_B, T_B, tau), or tau for a fixed base.
Eigen::VectorXd lw_applied(const Model& m, const Loads& l) {
  Eigen::VectorXd a(m.num_v());
  a.tail(m.num_q()) = l.tau;
  if (m.free_base()) a.head<6>() << l.F_B, l.T_B;
  return a;
}

TEST(LinkWrenches, CasesCoverEveryPath) {
  int quarter = 0, prismatic_quarter = 0, general_mounts = 0, fixed = 0;
  for (const LwCase& c : lw_cases()) {
    const Model m(c.p);
    quarter += detail::cache(m).revolute_quarter_turns;
    prismatic_quarter += !detail::cache(m).revolute_quarter_turns && m.R_PJ_axes(1).valid;
    general_mounts += !m.R_PJ_axes(1).valid;
    fixed += !m.free_base();
  }
  EXPECT_GE(quarter, 4);
  EXPECT_GE(prismatic_quarter, 4);
  EXPECT_GE(general_mounts, 8);
  EXPECT_GE(fixed, 8);
}

// ---------------------------------------------------------------------------
// virtual work: a wrench w on body b adds -[J_b(R0, r_b) J_L,b]' w to inverse dynamics

TEST(LinkWrenches, GeneralizedForceIsTheVirtualWorkOfTheLinkJacobian) {
  int checked = 0;
  for (const LwCase& c : lw_cases()) {
    const Model m(c.p);
    Data d(m);
    const State s = test::random_state(m, 17);
    const Eigen::VectorXd acc = test::random_vector(m.num_v(), 18);
    const Eigen::VectorXd none = inverse_dynamics(m, d, s, acc);
    const Matrix6Xd all = lw_random_wrenches(m, 19);
    forward_kinematics(m, d, s);
    const std::vector<Eigen::Vector3d> p_WL = d.p_WL;
    Eigen::VectorXd want_all = Eigen::VectorXd::Zero(m.num_v());
    for (int b = 0; b <= m.num_links(); ++b) {
      // the wrench on body b alone, and its Jacobian transpose (linear; angular rows)
      Matrix6Xd one = Matrix6Xd::Zero(6, m.num_links() + 1);
      one.col(b) = all.col(b);
      Eigen::VectorXd want = Eigen::VectorXd::Zero(m.num_v());
      if (b > 0) want.tail(m.num_q()) = -link_jacobian(m, d, s, b).transpose() * all.col(b);
      if (m.free_base())
        want.head<6>() = -base_jacobian(s.p_WB, p_WL[static_cast<std::size_t>(b)]).transpose() *
                         Vector6d(all.col(b));
      want_all += want;
      const Eigen::VectorXd got =
          Eigen::VectorXd(inverse_dynamics(m, d, s, acc, Matrix6Xd(6, 0), one)) - none;
      const double scale = std::max({1.0, none.cwiseAbs().maxCoeff(), want.cwiseAbs().maxCoeff()});
      EXPECT_LE((got - want).cwiseAbs().maxCoeff(), 1e-12 * scale) << c.name << ", body " << b;
      ++checked;
    }
    const Eigen::VectorXd got =
        Eigen::VectorXd(inverse_dynamics(m, d, s, acc, Matrix6Xd(6, 0), all));
    const double scale =
        std::max({1.0, none.cwiseAbs().maxCoeff(), want_all.cwiseAbs().maxCoeff()});
    EXPECT_LE((got - none - want_all).cwiseAbs().maxCoeff(), 1e-12 * scale) << c.name;
    // a fixed base's own column is carried by the mount: no generalized force at all
    if (!m.free_base()) {
      Matrix6Xd base_only = Matrix6Xd::Zero(6, m.num_links() + 1);
      base_only.col(0) = all.col(0);
      EXPECT_TRUE(
          test::near(inverse_dynamics(m, d, s, acc, Matrix6Xd(6, 0), base_only), none, kLwTol))
          << c.name;
    }
  }
  EXPECT_GE(checked, 100);
}

// ---------------------------------------------------------------------------
// the fast algorithms against the reference ones

TEST(LinkWrenches, InverseDynamicsMatchesTheReference) {
  lw_for_each([&](const Model& m, const State& s, const std::string& where, unsigned seed) {
    Data d(m);
    const Eigen::VectorXd acc = test::random_vector(m.num_v(), seed + 1);
    const Loads l = lw_loads(m, seed + 2);
    EXPECT_TRUE(test::near(inverse_dynamics(m, d, s, acc, Matrix6Xd(6, 0), l.wrench_L),
                           reference::inverse_dynamics(m, s, acc, Matrix6Xd(6, 0), l.wrench_L),
                           kLwTol))
        << where;
    EXPECT_TRUE(test::near(inverse_dynamics(m, d, s, acc, l.wrench_E, l.wrench_L),
                           reference::inverse_dynamics(m, s, acc, l.wrench_E, l.wrench_L), kLwTol))
        << where << ", with end-point wrenches";
    // and the link wrenches change the result (the test can fail)
    EXPECT_GT((reference::inverse_dynamics(m, s, acc, l.wrench_E, l.wrench_L) -
               reference::inverse_dynamics(m, s, acc, l.wrench_E))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-3)
        << where;
  });
}

// accelerations as test_reference.cpp compares them: directly at 1e-11 and by the backward
// error (the reference RNEA at the fast acc gives back the applied forces) at 1e-12
constexpr double kLwDirectTol = 1e-11, kLwResidualTol = 1e-12;

TEST(LinkWrenches, ForwardDynamicsMatchesTheReference) {
  lw_for_each([&](const Model& m, const State& s, const std::string& where, unsigned seed) {
    Data d(m);
    const Loads l = lw_loads(m, seed + 3);
    const Eigen::VectorXd want = reference::forward_dynamics(m, s, l);
    const Eigen::VectorXd applied = lw_applied(m, l);
    const Eigen::VectorXd bias =
        reference::inverse_dynamics(m, s, Eigen::VectorXd::Zero(m.num_v()), l.wrench_E, l.wrench_L);
    const double scale = std::max({1.0, applied.cwiseAbs().maxCoeff(), bias.cwiseAbs().maxCoeff(),
                                   (reference::inertia_matrix(m, s) * want).cwiseAbs().maxCoeff()});
    for (const bool crba : {false, true}) {
      const Eigen::VectorXd got =
          crba ? forward_dynamics_crba(m, d, s, l) : forward_dynamics(m, d, s, l);
      const std::string w = where + (crba ? ", crba" : ", aba");
      EXPECT_TRUE(test::near(got, want, kLwDirectTol)) << w;
      const Eigen::VectorXd r =
          reference::inverse_dynamics(m, s, got, l.wrench_E, l.wrench_L) - applied;
      EXPECT_LE(r.cwiseAbs().maxCoeff(), kLwResidualTol * scale) << w;
    }
    // the reference's own inverse: its RNEA at its ABA's acc gives back the applied forces
    const Eigen::VectorXd r =
        reference::inverse_dynamics(m, s, want, l.wrench_E, l.wrench_L) - applied;
    EXPECT_LE(r.cwiseAbs().maxCoeff(), kLwResidualTol * scale) << where << ", reference";
  });
}

TEST(LinkWrenches, ForwardDynamicsInvertsInverseDynamics) {
  // tau = ID(acc, wrenches), then FD(tau, wrenches) = acc, on both forward algorithms
  for (const LwCase& c : lw_cases()) {
    const Model m(c.p);
    Data d(m);
    const State s = test::random_state(m, 21);
    const Eigen::VectorXd acc = test::random_vector(m.num_v(), 22);
    Loads l = lw_loads(m, 23);
    const Eigen::VectorXd tau = inverse_dynamics(m, d, s, acc, l.wrench_E, l.wrench_L);
    l.tau = tau.tail(m.num_q());
    if (m.free_base()) {
      l.F_B = tau.head<3>();
      l.T_B = tau.segment<3>(3);
    }
    const double scale = std::max(1.0, tau.cwiseAbs().maxCoeff());
    for (const bool crba : {false, true}) {
      const Eigen::VectorXd got =
          crba ? forward_dynamics_crba(m, d, s, l) : forward_dynamics(m, d, s, l);
      // backward error: the efforts that give back `got`
      const Eigen::VectorXd back = inverse_dynamics(m, d, s, got, l.wrench_E, l.wrench_L);
      EXPECT_LE((back - tau).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << c.name << (crba ? ", crba" : ", aba");
      EXPECT_TRUE(test::near(got, acc, 1e-8)) << c.name << (crba ? ", crba" : ", aba");
    }
  }
}

// ---------------------------------------------------------------------------
// a wrench on the link carrying an end point is that end point's wrench moved to the centroid

TEST(LinkWrenches, EndPointWrenchMovedToTheCentroid) {
  for (const LwCase& c : lw_cases()) {
    const Model m(c.p);
    Data d(m);
    const State s = test::random_state(m, 31);
    const Eigen::VectorXd acc = test::random_vector(m.num_v(), 32);
    forward_kinematics(m, d, s);
    const std::vector<Eigen::Vector3d> p_WL = d.p_WL, p_WE = d.p_WE;
    const std::vector<Eigen::Matrix3d> R_WL = d.R_WL;
    for (int k = 0; k < m.num_endpoints(); ++k) {
      const int b = m.endpoints()[static_cast<std::size_t>(k)].link;
      const auto ub = static_cast<std::size_t>(b), uk = static_cast<std::size_t>(k);
      const Vector6d w = test::random_vector(6, 33 + static_cast<unsigned>(k), 5.0);
      Loads at_end = test::random_loads(m, 34);
      at_end.wrench_E.setZero();
      at_end.wrench_E.col(k) = w;
      Loads at_link = at_end;
      at_link.wrench_E.setZero();
      at_link.wrench_L = Matrix6Xd::Zero(6, m.num_links() + 1);
      at_link.wrench_L.col(b) = wrench_at_centroid(p_WL[ub], p_WE[uk], w.head<3>(), w.tail<3>());
      // the body-frame form: the end point at p_LE from the centroid in the link's axes
      const Vector6d from_body = wrench_at_centroid_from_body_point(
          R_WL[ub], m.endpoints()[uk].p_LE, w.head<3>(), w.tail<3>());
      EXPECT_TRUE(test::near(from_body, at_link.wrench_L.col(b), 1e-14)) << c.name << ", " << k;
      const std::string where = c.name + ", end point " + std::to_string(k);
      EXPECT_TRUE(test::near(inverse_dynamics(m, d, s, acc, Matrix6Xd(6, 0), at_link.wrench_L),
                             inverse_dynamics(m, d, s, acc, at_end.wrench_E), kLwTol))
          << where;
      EXPECT_TRUE(
          test::near(forward_dynamics(m, d, s, at_link), forward_dynamics(m, d, s, at_end), 1e-11))
          << where;
      EXPECT_TRUE(test::near(forward_dynamics_crba(m, d, s, at_link),
                             forward_dynamics_crba(m, d, s, at_end), 1e-11))
          << where;
    }
  }
}

TEST(LinkWrenches, WrenchAtCentroidIsTheBaseJacobianTranspose) {
  // (F; T + (p - r) x F) = J_b(r, p)' (F; T), with an analytic case next to it
  const Eigen::Vector3d r(0.3, -1.0, 2.0), p(1.3, -1.0, 2.0), F(0.0, 2.0, 0.0), T(0.5, 0.0, 0.0);
  const Vector6d w = wrench_at_centroid(r, p, F, T);
  Vector6d want;
  want << 0.0, 2.0, 0.0, 0.5, 0.0, 2.0;  // x offset 1 m times y force 2 N: 2 N m about z
  EXPECT_TRUE(test::near(w, want, 1e-15));
  std::mt19937 rng(41);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d a = test::uniform_vector(rng, -2, 2),
                          b = test::uniform_vector(rng, -2, 2),
                          f = test::uniform_vector(rng, -5, 5),
                          t = test::uniform_vector(rng, -5, 5);
    Vector6d ft;
    ft << f, t;
    EXPECT_TRUE(
        test::near(wrench_at_centroid(a, b, f, t), base_jacobian(a, b).transpose() * ft, 1e-14));
  }
}

// ---------------------------------------------------------------------------
// momentum rate: without gravity dP/dt = sum F and dL_O/dt = sum (r x F + T) about the inertial
// origin O, with every applied wrench (base, end points, links); joint torques are internal

TEST(LinkWrenches, MomentumRateAlongRk4IsTheSumOfExternalWrenches) {
  for (const LwCase& c : lw_cases()) {
    LinkParameters p = c.p;
    if (p.base != BaseType::Free) continue;
    p.gravity.setZero();
    const Model m(p);
    Data d(m);
    const Loads l = lw_loads(m, 51);
    const double h = 1e-4;
    State x0 = test::random_state(m, 52, 0.5);
    State x1 = x0;
    rk4_step(m, d, x1, l, h);
    State x2 = x1;
    rk4_step(m, d, x2, l, h);
    // momentum about O: L_O = L_R0 + R0 x P
    auto pl = [&](const State& x) {
      const Momentum& mo = momentum(m, d, x);
      Vector6d v;
      v << mo.P_W, mo.L_WB + x.p_WB.cross(mo.P_W);
      return v;
    };
    const Vector6d rate = (pl(x2) - pl(x0)) / (2 * h);
    // the applied wrenches at x1, summed about O
    forward_kinematics(m, d, x1);
    Vector6d want;
    want << l.F_B, l.T_B + x1.p_WB.cross(l.F_B);
    for (int k = 0; k < m.num_endpoints(); ++k) {
      const Vector6d w = l.wrench_E.col(k);
      want.head<3>() += w.head<3>();
      want.tail<3>() += w.tail<3>() + d.p_WE[static_cast<std::size_t>(k)].cross(w.head<3>());
    }
    Vector6d links = Vector6d::Zero();
    for (int b = 0; b <= m.num_links(); ++b) {
      const Vector6d w = l.wrench_L.col(b);
      links.head<3>() += w.head<3>();
      links.tail<3>() += w.tail<3>() + d.p_WL[static_cast<std::size_t>(b)].cross(w.head<3>());
    }
    want += links;
    ASSERT_GT(links.norm(), 1.0) << c.name;  // the link wrenches are a large part of the rate
    EXPECT_TRUE(test::near(rate, want, 1e-6)) << c.name;
  }
}

// ---------------------------------------------------------------------------
// hostile input: sizes and values, with the function and argument named

std::string lw_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (...) {
    return "<other exception>";
  }
  return "<no InputError>";
}

TEST(LinkWrenches, BadSizesAndValuesAreRefused) {
  const Model m(rrc7_parameters());  // 7 links, 8 bodies, 1 end point
  Data d(m);
  const State s = test::random_state(m, 61);
  const Eigen::VectorXd acc = Eigen::VectorXd::Zero(m.num_v());
  Loads good = lw_loads(m, 62);
  std::vector<std::pair<std::string, Loads>> bad;
  for (const int cols : {1, 7, 9}) {
    Loads l = good;
    l.wrench_L = Matrix6Xd::Zero(6, cols);
    bad.push_back({"loads.wrench_L has " + std::to_string(cols) +
                       (cols == 1 ? " column" : " columns") + ", model has 8 bodies",
                   l});
  }
  for (const double v : {test::kNaN, test::kInf, -test::kInf}) {
    Loads l = good;
    l.wrench_L(4, 3) = v;
    bad.push_back({"loads.wrench_L column 3 (link 3) has a NaN or infinite entry", l});
    l = good;
    l.wrench_L(0, 0) = v;
    bad.push_back({"loads.wrench_L column 0 (the base) has a NaN or infinite entry", l});
    l = good;
    l.wrench_L(5, 7) = v;
    bad.push_back({"loads.wrench_L column 7 (link 7) has a NaN or infinite entry", l});
  }
  for (const auto& item : bad) {
    const std::string& what = item.first;
    const Loads& l = item.second;
    EXPECT_EQ(lw_message([&] { forward_dynamics(m, d, s, l); }), "forward_dynamics: " + what);
    EXPECT_EQ(lw_message([&] { forward_dynamics_crba(m, d, s, l); }),
              "forward_dynamics_crba: " + what);
    State x = s;
    EXPECT_EQ(lw_message([&] { rk4_step(m, d, x, l, 1e-3); }), "rk4_step: " + what);
    EXPECT_EQ(x.q, s.q);  // left as it was
    EXPECT_EQ(lw_message([&] { reference::forward_dynamics(m, s, l); }),
              "reference::forward_dynamics: " + what);
    // inverse_dynamics names its argument without "loads."
    const std::string arg = what.substr(std::string("loads.").size());
    EXPECT_EQ(lw_message([&] { inverse_dynamics(m, d, s, acc, l.wrench_E, l.wrench_L); }),
              "inverse_dynamics: " + arg);
    EXPECT_EQ(lw_message([&] { reference::inverse_dynamics(m, s, acc, l.wrench_E, l.wrench_L); }),
              "reference::inverse_dynamics: " + arg);
    EXPECT_FALSE(check_loads(m, l).empty()) << what;
  }
  EXPECT_EQ(check_loads(m, bad[0].second),
            "loads.wrench_L has 1 columns, model has 8 bodies (or 0 columns for none)");
  EXPECT_EQ(check_loads(m, bad[3].second), "loads.wrench_L is not finite");
  // the valid edge cases: none (6 x 0, also Loads(model)), and all bodies
  EXPECT_EQ(Loads(m).wrench_L.cols(), 0);
  EXPECT_EQ(check_loads(m, good), "");
  EXPECT_EQ(check_loads(m, Loads(m)), "");
  EXPECT_TRUE(forward_dynamics(m, d, s, good).allFinite());
  EXPECT_TRUE(inverse_dynamics(m, d, s, acc, Matrix6Xd(6, 0), Matrix6Xd(6, 0)).allFinite());
  // another tree: n + 1 bodies counted from its links
  const Model two_arms(test::two_arm_parameters(3));
  Data d2(two_arms);
  EXPECT_EQ(lw_message([&] {
              inverse_dynamics(two_arms, d2, State(two_arms),
                               Eigen::VectorXd::Zero(two_arms.num_v()), Matrix6Xd(6, 0),
                               Matrix6Xd::Zero(6, 6));
            }),
            "inverse_dynamics: wrench_L has 6 columns, model has 7 bodies");
}

}  // namespace
}  // namespace spacedyn
