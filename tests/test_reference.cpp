// The reference algorithms (reference.hpp): every fast algorithm, on its default model and on
// the same model with the structure fast paths off (ModelOptions), against the reference at
// 1e-13 relative to the result's scale (test::near) on random trees, chains, branches, free and
// fixed bases, quarter-turn and general mounts, prismatic joints, end-point wrenches and
// gravity; and each reference against an independent fact (CRBA = RNEA's columns, ABA inverts
// RNEA, the closed-form two-link arm, finite differences of the reference kinematics, zero
// momentum along J_GJ). Every file-scope name here starts with ref_ / kRef (unity build).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "model_cache.hpp"
#include "spacedyn/spacedyn.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

constexpr double kRefTol = 1e-13;

using RefCase = test::NamedParameters;

const std::vector<RefCase>& ref_cases() {
  static const std::vector<RefCase> cases =
      test::random_cases({1u, 2u, 3u}, /*revolute_tree=*/true, /*rrc7_no_gravity=*/true);
  return cases;
}

// the worst deviation |got - want| / max(1, max |want|) of one algorithm over all cases
struct RefWorst {
  const char* what;
  double tol = kRefTol;
  double err = 0.0;
  int count = 0;
  ~RefWorst() {
    std::printf("[ reference ] %s: max deviation %.2e relative over %d comparisons\n", what, err,
                count);
  }
  void check(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want, const std::string& where) {
    ASSERT_EQ(got.rows(), want.rows()) << where;
    ASSERT_EQ(got.cols(), want.cols()) << where;
    const double scale = std::max(1.0, want.cwiseAbs().maxCoeff());
    err = std::max(err, (got - want).cwiseAbs().maxCoeff() / scale);
    ++count;
    EXPECT_TRUE(test::near(got, want, tol)) << what << ", " << where;
  }
  // a residual r that should vanish, relative to max(1, scale)
  void check_residual(const Eigen::VectorXd& r, double scale, const std::string& where) {
    const double e = r.cwiseAbs().maxCoeff() / std::max(1.0, scale);
    err = std::max(err, e);
    ++count;
    EXPECT_LE(e, tol) << what << ", " << where << ", residual " << r.transpose();
  }
};

// f(model, state, where, seed) for every case, on the default model and on its general copy,
// 3 states
template <class F>
void ref_for_each(F&& f) {
  test::for_each_case(ref_cases(), {5u, 6u, 7u}, std::forward<F>(f));
}

TEST(Reference, CasesCoverEveryPath) {
  int quarter_turns = 0, signed_prismatic = 0, diagonal = 0, general = 0, fixed = 0, grav = 0;
  for (const RefCase& c : ref_cases()) {
    const Model fast(c.p), slow(c.p, test::general_options());
    quarter_turns += detail::cache(fast).revolute_quarter_turns;
    signed_prismatic += !detail::cache(fast).revolute_quarter_turns && fast.R_PJ_axes(1).valid;
    diagonal += fast.inertia_diagonal(1);
    general += !fast.R_PJ_axes(1).valid;
    fixed += !fast.free_base();
    grav += !fast.gravity().isZero();
    // the general copy: the same constants, every fast path off
    EXPECT_FALSE(detail::cache(slow).revolute_quarter_turns) << c.name;
    EXPECT_TRUE(slow.options().fast_paths == false && fast.options().fast_paths) << c.name;
    for (int b = 0; b <= fast.num_links(); ++b) {
      EXPECT_FALSE(slow.R_PJ_axes(b).valid || slow.inertia_diagonal(b)) << c.name << b;
      EXPECT_EQ(slow.R_PJ(b), fast.R_PJ(b)) << c.name << b;
    }
    for (int k = 0; k < fast.num_endpoints(); ++k) {
      EXPECT_FALSE(slow.endpoints()[static_cast<std::size_t>(k)].R_LE_axes.valid);
      EXPECT_EQ(slow.endpoints()[static_cast<std::size_t>(k)].R_LE,
                fast.endpoints()[static_cast<std::size_t>(k)].R_LE);
    }
  }
  EXPECT_GE(quarter_turns, 6);
  EXPECT_GE(signed_prismatic, 6);
  EXPECT_GE(diagonal, 8);
  EXPECT_GE(general, 20);
  EXPECT_GE(fixed, 20);
  EXPECT_GE(grav, 20);
}

TEST(Reference, ForwardKinematics) {
  RefWorst w{"forward_kinematics"};
  ref_for_each([&](const Model& m, const State& s, const std::string& where, unsigned) {
    Data d(m);
    forward_kinematics(m, d, s);
    const reference::Poses P = reference::forward_kinematics(m, s);
    for (int b = 0; b <= m.num_links(); ++b) {
      const auto ub = static_cast<std::size_t>(b);
      w.check(d.R_WL[b], P.R_WL[ub], where + ", R_WL " + std::to_string(b));
      w.check(d.p_WL[b], P.p_WL[ub], where + ", p_WL " + std::to_string(b));
      if (b == 0) continue;
      w.check(d.p_WJ[b], P.p_WJ[ub], where + ", p_WJ " + std::to_string(b));
      w.check(d.z_WJ[b], P.z_WJ[ub], where + ", z_WJ " + std::to_string(b));
    }
    for (std::size_t k = 0; k < P.p_WE.size(); ++k) {
      w.check(d.p_WE[k], P.p_WE[k], where + ", p_WE " + std::to_string(k));
      w.check(d.R_WE[k], P.R_WE[k], where + ", R_WE " + std::to_string(k));
    }
  });
}

TEST(Reference, EndpointJacobian) {
  RefWorst w{"endpoint_jacobian"};
  ref_for_each([&](const Model& m, const State& s, const std::string& where, unsigned) {
    Data d(m);
    for (int k = 0; k < m.num_endpoints(); ++k) {
      w.check(endpoint_jacobian(m, d, s, k), reference::endpoint_jacobian(m, s, k),
              where + ", end point " + std::to_string(k));
    }
  });
}

TEST(Reference, InertiaMatrix) {
  RefWorst w{"inertia_matrix"};
  ref_for_each([&](const Model& m, const State& s, const std::string& where, unsigned) {
    Data d(m);
    w.check(inertia_matrix(m, d, s), reference::inertia_matrix(m, s), where);
  });
}

TEST(Reference, InverseDynamics) {
  RefWorst w{"inverse_dynamics"};
  ref_for_each([&](const Model& m, const State& s, const std::string& where, unsigned seed) {
    Data d(m);
    const Eigen::VectorXd acc = test::random_vector(m.num_v(), seed + 1);
    const Matrix6Xd wrench = test::random_loads(m, seed + 2).wrench_E;
    w.check(inverse_dynamics(m, d, s, acc), reference::inverse_dynamics(m, s, acc), where);
    w.check(inverse_dynamics(m, d, s, acc, wrench), reference::inverse_dynamics(m, s, acc, wrench),
            where + ", with end-point wrenches");
  });
}

// The accelerations solve HH acc = r: two algorithms exact to rounding differ by up to about
// cond(HH) eps relative, so they are compared directly at kRefFdDirectTol and by their backward
// error (the reference RNEA at the fast acc gives back the applied forces, relative to the
// largest of them, HH acc and the bias) at kRefFdResidualTol: the world-frame RNEA forms its
// torques as differences of moments about R0, which is metres from rrc7's arm (measured up
// to 5.5e-13 on rrc7 with a fixed base, below 1e-13 on every other case).
constexpr double kRefFdDirectTol = 1e-11, kRefFdResidualTol = 1e-12;

TEST(Reference, ForwardDynamics) {
  RefWorst w{"forward_dynamics (direct)", kRefFdDirectTol},
      wc{"forward_dynamics_crba (direct)", kRefFdDirectTol},
      rw{"forward_dynamics (backward error)", kRefFdResidualTol},
      rwc{"forward_dynamics_crba (backward error)", kRefFdResidualTol};
  ref_for_each([&](const Model& m, const State& s, const std::string& where, unsigned seed) {
    Data d(m);
    const Loads loads = test::random_loads(m, seed + 3);
    const Eigen::VectorXd want = reference::forward_dynamics(m, s, loads);
    Eigen::VectorXd applied(m.num_v());
    applied.tail(m.num_q()) = loads.tau;
    if (m.free_base()) applied.head<6>() << loads.F_B, loads.T_B;
    // applied = HH acc + bias: the scale of the three
    const Eigen::VectorXd bias =
        reference::inverse_dynamics(m, s, Eigen::VectorXd::Zero(m.num_v()), loads.wrench_E);
    const double scale = std::max({applied.cwiseAbs().maxCoeff(), bias.cwiseAbs().maxCoeff(),
                                   (reference::inertia_matrix(m, s) * want).cwiseAbs().maxCoeff()});
    const Eigen::VectorXd f = forward_dynamics(m, d, s, loads);
    const Eigen::VectorXd fc = forward_dynamics_crba(m, d, s, loads);
    w.check(f, want, where);
    wc.check(fc, want, where);
    auto residual = [&](const Eigen::VectorXd& acc) {
      return Eigen::VectorXd(reference::inverse_dynamics(m, s, acc, loads.wrench_E) - applied);
    };
    rw.check_residual(residual(f), scale, where);
    rwc.check_residual(residual(fc), scale, where);
  });
}

TEST(Reference, GeneralizedJacobian) {
  RefWorst w{"generalized_jacobian"};
  ref_for_each([&](const Model& m, const State& s, const std::string& where, unsigned) {
    Data d(m);
    for (int k = 0; k < m.num_endpoints(); ++k)
      w.check(generalized_jacobian(m, d, s, k), reference::generalized_jacobian(m, s, k),
              where + ", end point " + std::to_string(k));
  });
}

// ---------------------------------------------------------------------------
// each reference against an independent fact

TEST(ReferenceOracle, InertiaMatrixColumnsAreInverseDynamicsAtRest) {
  // without velocity and gravity, RNEA(acc = e_j) is column j of HH
  for (const RefCase& c : ref_cases()) {
    LinkParameters p = c.p;
    p.gravity.setZero();
    const Model m(p);
    State s = test::random_state(m, 9);
    s.v_WB.setZero();
    s.w_WB.setZero();
    s.qd.setZero();
    const Eigen::MatrixXd H = reference::inertia_matrix(m, s);
    for (int j = 0; j < m.num_v(); ++j)
      EXPECT_TRUE(test::near(reference::inverse_dynamics(m, s, Eigen::VectorXd::Unit(m.num_v(), j)),
                             H.col(j), kRefTol))
          << c.name << ", column " << j;
    // and HH is positive definite
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(H).info(), Eigen::Success) << c.name;
  }
}

TEST(ReferenceOracle, ForwardDynamicsInvertsInverseDynamics) {
  for (const RefCase& c : ref_cases()) {
    const Model m(c.p);
    const State s = test::random_state(m, 11);
    const Loads loads = test::random_loads(m, 12);
    Eigen::VectorXd applied(m.num_v());
    applied.tail(m.num_q()) = loads.tau;
    if (m.free_base()) applied.head<6>() << loads.F_B, loads.T_B;
    const Eigen::VectorXd acc = reference::forward_dynamics(m, s, loads);
    EXPECT_TRUE(test::near(reference::inverse_dynamics(m, s, acc, loads.wrench_E), applied, 1e-12))
        << c.name;
  }
}

TEST(ReferenceOracle, TwoLinkArmClosedForm) {
  const test::TwoLink arm;
  const Model m(arm.parameters());
  State s(m);
  s.q << 0.7, -1.1;
  s.qd << 0.4, 1.3;
  const Eigen::Vector2d qdd(-0.8, 2.1);
  EXPECT_TRUE(test::near(reference::inertia_matrix(m, s), arm.M(s.q), kRefTol));
  EXPECT_TRUE(test::near(reference::inverse_dynamics(m, s, qdd),
                         arm.M(s.q) * qdd + arm.c(s.q, s.qd) + arm.g(s.q), kRefTol));
}

// central differences of the reference poses along test::advance (constant base twist and
// joint rates): twists of the end points and of the link centroids
constexpr double kRefH = 1e-5, kRefFdTol = 1e-7;

TEST(ReferenceOracle, JacobiansMatchFiniteDifferences) {
  for (const RefCase& c : ref_cases()) {
    const Model m(c.p);
    State s = test::random_state(m, 13);
    for (int k = 0; k < m.num_endpoints(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      // J_m: the base held still
      State still = s;
      still.v_WB.setZero();
      still.w_WB.setZero();
      const reference::Poses pp = reference::forward_kinematics(m, test::advance(still, kRefH)),
                             pm = reference::forward_kinematics(m, test::advance(still, -kRefH));
      Vector6d twist;
      twist << (pp.p_WE[uk] - pm.p_WE[uk]) / (2 * kRefH),
          test::angular_rate(pp.R_WE[uk], pm.R_WE[uk], kRefH);
      EXPECT_TRUE(test::near(reference::endpoint_jacobian(m, s, k) * s.qd, twist, kRefFdTol))
          << c.name << ", end point " << k;
    }
    if (!m.free_base()) continue;
    // J_GJ: the base moves so that the momentum, from its definition, stays zero
    const Eigen::MatrixXd H = reference::inertia_matrix(m, s);
    const Vector6d u_b =
        -H.topLeftCorner<6, 6>().ldlt().solve(H.topRightCorner(6, m.num_q()) * s.qd);
    s.v_WB = u_b.head<3>();
    s.w_WB = u_b.tail<3>();
    const reference::Poses P = reference::forward_kinematics(m, s),
                           pp = reference::forward_kinematics(m, test::advance(s, kRefH)),
                           pm = reference::forward_kinematics(m, test::advance(s, -kRefH));
    Eigen::Vector3d lin = Eigen::Vector3d::Zero(), ang = Eigen::Vector3d::Zero();
    for (int b = 0; b <= m.num_links(); ++b) {
      const auto ub = static_cast<std::size_t>(b);
      const Eigen::Vector3d v = (pp.p_WL[ub] - pm.p_WL[ub]) / (2 * kRefH);
      const Eigen::Vector3d w = test::angular_rate(pp.R_WL[ub], pm.R_WL[ub], kRefH);
      lin += m.mass(b) * v;
      ang += P.R_WL[ub] * m.inertia(b) * P.R_WL[ub].transpose() * w +
             m.mass(b) * (P.p_WL[ub] - s.p_WB).cross(v);
    }
    EXPECT_LE(lin.norm() + ang.norm(), 1e-7 * m.total_mass()) << c.name;
    for (int k = 0; k < m.num_endpoints(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      Vector6d twist;
      twist << (pp.p_WE[uk] - pm.p_WE[uk]) / (2 * kRefH),
          test::angular_rate(pp.R_WE[uk], pm.R_WE[uk], kRefH);
      EXPECT_TRUE(test::near(reference::generalized_jacobian(m, s, k) * s.qd, twist, kRefFdTol))
          << c.name << ", end point " << k;
    }
  }
}

TEST(ReferenceOracle, ArgumentsAreCheckedLikeTheFastFunctions) {
  const Model m(test::two_arm_parameters(3));
  const State s(m);
  State bad = s;
  bad.q.resize(2);
  const Eigen::VectorXd acc = Eigen::VectorXd::Zero(m.num_v());
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  EXPECT_EQ(message([&] { reference::inertia_matrix(m, bad); }),
            "reference::inertia_matrix: state.q has 2 entries, model has 6 joints");
  EXPECT_EQ(message([&] { reference::inverse_dynamics(m, s, Eigen::VectorXd::Zero(3)); }),
            "reference::inverse_dynamics: acc has 3 entries, model has 12 generalized velocities");
  EXPECT_EQ(message([&] { reference::inverse_dynamics(m, s, acc, Matrix6Xd::Zero(6, 1)); }),
            "reference::inverse_dynamics: wrench_E has 1 column, model has 3 end points");
  EXPECT_EQ(message([&] { reference::forward_dynamics(m, s, Loads()); }),
            "reference::forward_dynamics: loads.tau has 0 entries, model has 6 joints");
  EXPECT_EQ(message([&] { reference::generalized_jacobian(m, s, 3); }),
            "reference::generalized_jacobian: end point 3 out of range (model has 3 end points)");
  EXPECT_EQ(message([&] { reference::endpoint_jacobian(m, s, -1); }),
            "reference::endpoint_jacobian: end point -1 out of range (model has 3 end points)");
  EXPECT_EQ(message([&] { reference::forward_kinematics(m, bad); }),
            "reference::forward_kinematics: state.q has 2 entries, model has 6 joints");
}

}  // namespace
}  // namespace spacedyn
