// The controllers on a task of m <= 6 end-point directions, on arms of 3 to 12 joints, and on
// stacked tasks of two end points (m <= 12): every
// law against a second, dense algorithm (Eigen's pseudoinverse, determinants and SVD null
// spaces), the SC identities J_t qd = l det(J_t J_t') S_t and J_t qd = l det(J_t) S_t, the
// joint-rate limits, the initial speed scale, and runs on published arms (the corpus UR5 and
// the 5-joint hextilt arm, skipped when the corpus is absent).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "assembly_support.hpp"
#include "spacedyn/compose.hpp"
#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace task_control_tests {

Model chain_model(int n, unsigned seed) {
  test::RandomModelOptions o;
  for (int i = 0; i < n; ++i) o.BB.push_back(i);
  o.J_type = std::string(static_cast<std::size_t>(n), 'R');
  if (n > 4) o.J_type[2] = 'P';
  o.SE.assign(static_cast<std::size_t>(n), 0);
  o.SE.back() = 1;
  return Model(test::random_parameters(seed, o));
}

// a task of m rows: a random selection of the six directions, or random full-rank weights
TaskMatrix random_task(int m, bool weighted, std::mt19937& rng) {
  TaskMatrix T(m, 6);
  if (weighted) {
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < 6; ++j) T(i, j) = test::uniform(rng, -1.0, 1.0);
    return T;
  }
  int order[6] = {0, 1, 2, 3, 4, 5};
  std::shuffle(order, order + 6, rng);
  T.setZero();
  for (int i = 0; i < m; ++i) T(i, order[i]) = 1.0;
  return T;
}

Eigen::MatrixXd pseudoinverse(const Eigen::MatrixXd& A) {
  return Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A).pseudoInverse();
}

// an orthonormal basis of the null space of A (full SVD)
Eigen::MatrixXd null_basis(const Eigen::MatrixXd& A) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(A.cols() - A.rows());
}

// f(C' C) with f(mu) = 1 / max(mu, epsilon), in the r-space (the library works in 3-space)
Eigen::MatrixXd clamped_inverse(const Eigen::MatrixXd& CtC, double epsilon) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(CtC);
  const Eigen::VectorXd f =
      eig.eigenvalues().unaryExpr([&](double mu) { return 1.0 / std::max(mu, epsilon); });
  return eig.eigenvectors() * f.asDiagonal() * eig.eigenvectors().transpose();
}

double relative_error(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).norm() / std::max(want.norm(), 1e-300);
}

// Every law at state s for options o (law, task, stacked end points) and command c, against
// the dense algorithms on J, the task Jacobian formed independently (m x n), and S_t: Eigen's
// pseudoinverse, det * inverse, a JacobiSVD null basis and the bounded inverse in r-space; and
// the identities J qd = l S_t, l det(J J') S_t, l det(J) S_t. Counts the cases checked.
void expect_laws_match_dense(const Model& model, Data& data, ControllerData& cdata, const State& s,
                             ControllerOptions o, const Command& c, const Eigen::MatrixXd& J,
                             const Eigen::VectorXd& St, int& checked) {
  const int n = model.num_q();
  const auto m = static_cast<int>(J.rows());
  const double l = c.l;
  const Eigen::MatrixXd JJt = J * J.transpose();
  const double det = JJt.determinant();
  for (const ControlLaw law :
       {ControlLaw::Pseudoinverse, ControlLaw::NullSpace, ControlLaw::ScPseudoinverse,
        ControlLaw::ScNullSpace, ControlLaw::DampedLeastSquares, ControlLaw::ScAdjugate}) {
    o.law = law;
    o.epsilon = 1e-3;
    cdata.reset();
    Eigen::VectorXd qd(n);
    const ControlStatus st = joint_rates(model, data, cdata, s, c, o, qd);
    const Eigen::MatrixXd Ht = data.Ht_wphi;
    SCOPED_TRACE(::testing::Message() << "n " << n << " m " << m << " law " << law_name(law));
    const bool null_space = law == ControlLaw::NullSpace || law == ControlLaw::ScNullSpace;
    if (null_space && n == m) {
      EXPECT_EQ(st.code, ControlCode::NotRedundant);
      EXPECT_TRUE(qd.isZero(0.0));
      continue;
    }
    if (law == ControlLaw::ScAdjugate && n != m) {
      EXPECT_EQ(st.code, ControlCode::NotSquare);
      EXPECT_TRUE(qd.isZero(0.0));
      continue;
    }
    ASSERT_TRUE(st.ok()) << static_cast<int>(st.code);
    EXPECT_NEAR(st.det_JJt, det, 1e-9 * std::abs(det));
    Eigen::VectorXd want;
    const Eigen::VectorXd y_pinv = pseudoinverse(J) * (l * St);
    const Eigen::VectorXd y_sc = l * J.transpose() * (det * JJt.inverse()) * St;
    if (law == ControlLaw::Pseudoinverse) want = y_pinv;
    if (law == ControlLaw::ScPseudoinverse) want = y_sc;
    if (law == ControlLaw::DampedLeastSquares)
      want =
          J.transpose() * (JJt + st.lambda2 * Eigen::MatrixXd::Identity(m, m)).inverse() * (l * St);
    if (law == ControlLaw::ScAdjugate) want = l * J.determinant() * J.inverse() * St;
    if (null_space) {
      const Eigen::MatrixXd N = null_basis(J);
      const Eigen::MatrixXd C = Ht * N;
      if (law == ControlLaw::NullSpace) {
        want = y_pinv - N * (pseudoinverse(C) * (Ht * y_pinv));
      } else {
        want = y_sc -
               N * (clamped_inverse(C.transpose() * C, o.epsilon) * C.transpose() * (Ht * y_sc));
      }
      EXPECT_NEAR(st.cTc, C.squaredNorm(), 1e-9 * C.squaredNorm());
    }
    EXPECT_LT(relative_error(qd, want), 1e-9) << qd.transpose() << "\n" << want.transpose();
    // the identities: the task moves along S_t at l (pseudoinverse laws), l det (SC)
    const Eigen::VectorXd task = J * qd;
    if (law == ControlLaw::Pseudoinverse || law == ControlLaw::NullSpace) {
      EXPECT_LT(relative_error(task, l * St), 1e-9);
      EXPECT_NEAR(st.speed_ratio, 1.0, 1e-9);
    } else if (law == ControlLaw::ScPseudoinverse || law == ControlLaw::ScNullSpace) {
      EXPECT_LT(relative_error(task, l * det * St), 1e-9);
      EXPECT_NEAR(st.speed_ratio, det, 1e-9 * std::abs(det));
    } else if (law == ControlLaw::ScAdjugate) {
      EXPECT_LT(relative_error(task, l * J.determinant() * St), 1e-9);
      EXPECT_NEAR(st.speed_ratio, J.determinant(), 1e-9 * std::abs(J.determinant()));
    }
    ++checked;
  }
}

Vector6d random_screw(std::mt19937& rng) {
  Vector6d S;
  for (int i = 0; i < 6; ++i) S(i) = test::uniform(rng, -1.0, 1.0);
  return S.normalized();
}

TEST(TaskControl, EveryLawOnEveryTaskSizeMatchesADenseSecondAlgorithm) {
  std::mt19937 rng(7);
  int checked = 0;
  for (int n = 3; n <= 12; ++n) {
    const Model model = chain_model(n, 100 + static_cast<unsigned>(n));
    Data data(model);
    ControllerData cdata(model);
    State s = test::random_state(model, 200 + static_cast<unsigned>(n));
    for (int m = 1; m <= std::min(6, n); ++m)
      for (const bool weighted : {false, true}) {
        SCOPED_TRACE(::testing::Message() << "weighted " << weighted);
        const TaskMatrix T = random_task(m, weighted, rng);
        const Command c{random_screw(rng), 0.7};
        const Eigen::MatrixXd J = Eigen::MatrixXd(T) * generalized_jacobian(model, data, s, 0);
        ControllerOptions o;
        o.task = T;
        expect_laws_match_dense(model, data, cdata, s, o, c, J, Eigen::MatrixXd(T) * c.S, checked);
      }
  }
  EXPECT_GT(checked, 300);
}

// At a singular J_t: the redundant SC law's rates vanish exactly (J' adj(J J') has rank 0 at
// rank m - 1, where adj(J J') = prod sigma^2 u u' and J' u = 0), while the non-redundant law's
// do not (adj(J) has rank 1) and still satisfy J qd = det(J) S = 0.
TEST(TaskControl, AtASingularTaskJacobianTheScLawsBehaveAsTheAdjugateSays) {
  std::mt19937 rng(11);
  for (int m = 2; m <= 6; ++m)
    for (const int n : {m, m + 1, m + 3}) {
      Matrix6Xd J = Matrix6Xd::Zero(6, n);
      for (int i = 0; i < m - 1; ++i)
        for (int j = 0; j < n; ++j) J(i, j) = test::uniform(rng, -1.0, 1.0);
      J.row(m - 1) = 0.3 * J.row(0) - 0.7 * J.row(m - 2);  // rank m - 1
      JacobianSvd svd(n);
      svd.compute(J, m);
      Vector6d x = Vector6d::Zero();
      for (int i = 0; i < m; ++i) x(i) = test::uniform(rng, -1.0, 1.0);
      Eigen::VectorXd out(n);
      adjugate_product(svd, x, 0.0, out);
      EXPECT_LE(out.norm(), 1e-14) << "m " << m << " n " << n;
      // the squared singular values: those of J's first m rows (Eigen's SVD)
      const Eigen::MatrixXd Jt = J.topRows(m);
      Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jt).singularValues().array().square();
      Eigen::VectorXd got = svd.sigma2.head(m);
      std::sort(got.data(), got.data() + m, std::greater<double>());
      EXPECT_LT((got - sv).norm(), 1e-13 * sv(0)) << "m " << m << " n " << n;
      EXPECT_TRUE(svd.sigma2.tail(6 - m).isZero(0.0));
    }
}

// the 6-joint UR5 of the corpus on a 500 kg bus: the full-twist task is square
Model ur5_on_a_bus() {
  const UrdfImport im = import_urdf_file((test::kCorpusDir / "ur5_robot.urdf").string());
  const Eigen::Matrix3d I_bus = Eigen::Vector3d(80.0, 90.0, 70.0).asDiagonal();
  return Model(with_base_mass(im.parameters, 500.0, Eigen::Vector3d(0.0, 0.0, -0.5), I_bus));
}

// Through the elbow singularity (elbow = 0: the arm stretched, the edge of the workspace, a
// fold of det J_GJ) under the non-redundant SC law, commanded along the direction J loses
// there: the rates stay bounded, the elbow passes to the other side (det J changes sign, and
// the end point, J qd = l det(J) / d_ref S, runs back along the commanded line: it cannot leave
// the workspace), the end point never leaves the line. The pseudoinverse's rates grow as
// 1 / sigma_min on the way in, and it never passes.
TEST(TaskControl, Ur5PassesItsElbowSingularityUnderTheNonRedundantScLaw) {
  if (!std::filesystem::exists(test::kCorpusDir / "ur5_robot.urdf"))
    GTEST_SKIP() << "the shared URDF corpus is absent";
  const Model model = ur5_on_a_bus();
  ASSERT_EQ(model.num_q(), 6);
  const int elbow = 2;
  State s(model);
  s.q << 0.3, -1.2, 0.15, -0.6, 1.1, 0.4;  // elbow at 0.15 rad from stretched
  // the singular elbow angle (the base's reaction moves J_GJ's singular set off 0 a little):
  // bisection on det J_GJ, the other joints as in s
  Data data(model);
  State singular = s;
  const auto det_at = [&](double q) {
    singular.q(elbow) = q;
    return Eigen::MatrixXd(generalized_jacobian(model, data, singular, 0)).determinant();
  };
  double lo = -0.1, hi = 0.1;
  ASSERT_LT(det_at(lo) * det_at(hi), 0.0);
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (det_at(mid) * det_at(lo) > 0.0 ? lo : hi) = mid;
  }
  const double q_star = 0.5 * (lo + hi);
  det_at(q_star);
  const Eigen::MatrixXd J_star = generalized_jacobian(model, data, singular, 0);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_star(J_star, Eigen::ComputeFullU);
  ASSERT_LT(svd_star.singularValues()(5), 1e-9 * svd_star.singularValues()(0));
  // the command: the lost direction, signed so that the pseudoinverse moves the elbow to q_star
  Vector6d S = svd_star.matrixU().col(5);
  const Eigen::MatrixXd J0 = generalized_jacobian(model, data, s, 0);
  if (J0.lu().solve(Eigen::VectorXd(S))(elbow) > 0.0) S = -S;
  TeleopOptions o;
  o.controller.law = ControlLaw::ScAdjugate;
  o.controller.model_rate_limits = false;
  o.command = Command{S, 0.05};
  o.dt = 1e-3;
  o.max_joint_step = 1e-3;
  o.t_max = 8.0;
  o.blowup_joint_speed = 50.0;
  TeleopSimulation sim(model, o, s);
  EXPECT_NEAR(sim.sample().speed_ratio, 1.0, 1e-12);  // d_ref: the initial det(J)
  double q_min = s.q(elbow), worst_path = 0.0, worst_rate = 0.0;
  bool reversed = false;
  StopReason r;
  while ((r = sim.step()) == StopReason::None) {
    const TeleopSample& x = sim.sample();
    q_min = std::min(q_min, x.q(elbow));
    worst_path = std::max(worst_path, x.path_deviation);
    worst_rate = std::max(worst_rate, x.qd.cwiseAbs().maxCoeff());
    reversed = reversed || x.speed_ratio < 0.0;
  }
  EXPECT_EQ(r, StopReason::Time);
  EXPECT_LT(q_min, q_star) << "did not pass the singular elbow angle " << q_star;
  EXPECT_TRUE(reversed);  // det(J) changed sign: the end point runs back on the line
  EXPECT_LT(worst_path, 1e-9);
  EXPECT_LT(worst_rate, 5.0);
  EXPECT_LT(sim.sample().momentum_error, 1e-9);
  // the pseudoinverse on the same command: rates growing without bound towards q_star
  o.controller.law = ControlLaw::Pseudoinverse;
  TeleopSimulation pinv(model, o, s);
  while ((r = pinv.step()) == StopReason::None) {
  }
  EXPECT_TRUE(r == StopReason::BlowUp || r == StopReason::ControllerError) << to_string(r);
  EXPECT_GT(pinv.state().q(elbow), q_star);  // it never passes
  std::printf(
      "UR5 elbow: sc_adj max |qd| %.3g rad/s, elbow down to %.3g (singular at %.3g), "
      "path %.2g m; pinv stops (%s) at elbow %.3g with |qd| %.3g rad/s\n",
      worst_rate, q_min, q_star, worst_path, to_string(r), pinv.state().q(elbow),
      pinv.state().qd.cwiseAbs().maxCoeff());
}

// The 5-joint hextilt arm with a position-only task (m = 3, two degrees of redundancy) and
// rrc7 with a position-only task (four) and its full task: every law follows the commanded
// line while the orientation is free, the momentum stays zero, and the SC laws start at l.
TEST(TaskControl, PositionOnlyTasksFollowTheLineOnHextiltAndRrc7) {
  struct Case {
    std::string name;
    Model model;
    Eigen::VectorXd q;
  };
  std::vector<Case> cases;
  cases.push_back({"rrc7", Model(rrc7_parameters()), rrc7_q_init1()});
  const auto hextilt = test::kCorpusDir / "hextilt_flying_arm_5.urdf";
  if (std::filesystem::exists(hextilt)) {
    Model m(import_urdf_file(hextilt.string()).parameters);
    Eigen::VectorXd q(5);
    q << 0.2, 0.6, -0.5, 0.4, 0.3;
    cases.push_back({"hextilt", std::move(m), q});
  }
  Vector6d S = Vector6d::Zero();
  S.head<3>() = Eigen::Vector3d(1.0, -0.5, 0.3).normalized();
  for (const Case& c : cases)
    for (const std::string& task : {std::string("x,y,z"), std::string("x,y,z,rx,ry,rz")})
      for (const ControlLaw law : {ControlLaw::Pseudoinverse, ControlLaw::NullSpace,
                                   ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace}) {
        if (task.size() > 5 && c.model.num_q() < 7) continue;
        TeleopOptions o;
        o.controller.law = law;
        o.controller.task = task_from_directions(task);
        o.command = Command{S, 0.02};
        o.max_joint_step = 1e-3;
        o.t_max = 0.5;
        o.blowup_joint_speed = 50.0;
        State s(c.model);
        s.q = c.q;
        TeleopSimulation sim(c.model, o, s);
        SCOPED_TRACE(c.name + " task " + task + " law " + law_name(law));
        EXPECT_NEAR(sim.sample().speed_ratio, 1.0, 1e-9);
        double path = 0.0, momentum = 0.0;
        StopReason r;
        while ((r = sim.step()) == StopReason::None) {
          path = std::max(path, sim.sample().path_deviation);
          momentum = std::max(momentum, sim.sample().momentum_error);
        }
        EXPECT_EQ(r, StopReason::Time);
        EXPECT_LT(path, 1e-8);
        EXPECT_LT(momentum, 1e-10);
        // the SC laws slow down as det changes; the pseudoinverse laws keep l
        if (law == ControlLaw::Pseudoinverse || law == ControlLaw::NullSpace)
          EXPECT_NEAR(sim.sample().travel, 0.02 * 0.5, 1e-8);
        else
          EXPECT_GT(sim.sample().travel, 0.0);
      }
}

// Rate limits scale the whole vector: the direction (hence J_t qd along S_t) is kept, the
// largest |qd_k| / limit_k is exactly 1, and the status names the joint.
TEST(TaskControl, RateLimitsScaleTheWholeRateVector) {
  const Model model(rrc7_parameters());
  Data data(model);
  ControllerData cdata(model);
  State s(model);
  s.q = rrc7_q_init2();
  Vector6d S = Vector6d::Zero();
  S(0) = S(2) = -1.0 / std::sqrt(2.0);
  for (const ControlLaw law : test::kAllLaws) {
    ControllerOptions o;
    o.law = law;
    Eigen::VectorXd free(7), limited(7);
    const ControlStatus a = joint_rates(model, data, cdata, s, Command{S, 3.0}, o, free);
    ASSERT_TRUE(a.ok());
    EXPECT_EQ(a.limited_joint, -1);
    EXPECT_EQ(a.rate_scale, 1.0);
    Eigen::Index k;
    const double peak = free.cwiseAbs().maxCoeff(&k);
    o.max_joint_rate = 0.25 * peak;
    cdata.reset();
    const ControlStatus b = joint_rates(model, data, cdata, s, Command{S, 3.0}, o, limited);
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(b.limited_joint, static_cast<int>(k)) << law_name(law);
    EXPECT_NEAR(b.rate_scale, 0.25, 1e-12);
    EXPECT_NEAR(limited.cwiseAbs().maxCoeff(), 0.25 * peak, 1e-15 * peak);
    EXPECT_LT((limited - 0.25 * free).norm(), 1e-12 * free.norm()) << law_name(law);
    EXPECT_NEAR(b.speed_ratio, 0.25 * a.speed_ratio, 1e-9 * std::abs(a.speed_ratio));
  }
  // a model's velocity limits: joint 2 (coordinate 1) at 0.2 rad/s
  LinkParameters p = rrc7_parameters();
  p.joint_limits.assign(7, std::nullopt);
  p.joint_limits[1] = JointLimits{-3.0, 3.0, 10.0, 0.2};  // joint 2: 0.2 rad/s
  const Model limited_model(p);
  ControllerData cd(limited_model);
  Data d(limited_model);
  EXPECT_EQ(cd.rate_limit(1), 0.2);
  EXPECT_TRUE(std::isinf(cd.rate_limit(0)));
  Eigen::VectorXd qd(7);
  ControllerOptions o;
  o.law = ControlLaw::Pseudoinverse;
  const ControlStatus st = joint_rates(limited_model, d, cd, s, Command{S, 3.0}, o, qd);
  ASSERT_TRUE(st.ok());
  EXPECT_LE(std::abs(qd(1)), 0.2 * (1.0 + 1e-15));
  if (st.limited_joint >= 0) {
    EXPECT_EQ(st.limited_joint, 1);
    EXPECT_NEAR(std::abs(qd(1)), 0.2, 1e-15);
  }
  o.model_rate_limits = false;
  EXPECT_EQ(joint_rates(limited_model, d, cd, s, Command{S, 3.0}, o, qd).limited_joint, -1);
}

// Position limits: a joint at its limit that the law would move further out stops the arm
// (zero rates, the status names the joint); a command back inside is followed; a run stops at
// the limit within one step's motion and stays on the commanded line.
TEST(TaskControl, PositionLimitsStopTheArmAtTheLimit) {
  LinkParameters p = rrc7_parameters();
  const Eigen::VectorXd q0 = rrc7_q_init1();
  Vector6d S = Vector6d::Zero();
  S(0) = S(2) = -1.0 / std::sqrt(2.0);
  // where the pseudoinverse moves joint 4 (coordinate 3): a limit 0.02 rad ahead of it
  const Model free_model(p);
  Data data(free_model);
  ControllerData cdata(free_model);
  State s(free_model);
  s.q = q0;
  Eigen::VectorXd qd(7);
  ControllerOptions o;
  o.law = ControlLaw::Pseudoinverse;
  ASSERT_TRUE(joint_rates(free_model, data, cdata, s, Command{S, 0.1}, o, qd).ok());
  const double direction = qd(3) > 0.0 ? 1.0 : -1.0;
  p.joint_limits.assign(7, std::nullopt);
  const double limit = q0(3) + 0.02 * direction;
  p.joint_limits[3] = JointLimits{std::min(limit, q0(3) - 1.0 * direction),
                                  std::max(limit, q0(3) - 1.0 * direction), 10.0, -1.0};
  const Model model(p);
  Data d(model);
  ControllerData cd(model);
  EXPECT_TRUE(cd.has_position_limits);
  State at = s;
  at.q(3) = limit;
  ControlStatus st = joint_rates(model, d, cd, at, Command{S, 0.1}, o, qd);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st.limit, ControlLimit::JointPosition);
  EXPECT_EQ(st.limited_joint, 3);
  EXPECT_TRUE(qd.isZero(0.0));
  st = joint_rates(model, d, cd, at, Command{-S, 0.1}, o, qd);  // back inside: followed
  EXPECT_EQ(st.limit, ControlLimit::None);
  EXPECT_GT(qd.norm(), 0.0);
  o.model_position_limits = false;
  EXPECT_EQ(joint_rates(model, d, cd, at, Command{S, 0.1}, o, qd).limit, ControlLimit::None);
  // a run
  TeleopOptions to;
  to.controller.law = ControlLaw::Pseudoinverse;
  to.command = Command{S, 0.1};
  to.max_joint_step = 1e-3;
  to.t_max = 3.0;
  TeleopSimulation sim(model, to, s);
  bool stopped = false;
  double worst = 0.0, path = 0.0;
  while (sim.step() == StopReason::None) {
    stopped = stopped || sim.sample().limit == ControlLimit::JointPosition;
    worst = std::max(worst, direction * (sim.state().q(3) - limit));
    path = std::max(path, sim.sample().path_deviation);
  }
  EXPECT_TRUE(stopped);
  EXPECT_LT(worst, 1e-3);  // past the limit by less than one step's motion
  EXPECT_LT(path, 1e-9);
  EXPECT_EQ(sim.sample().limited_joint, 3);
  EXPECT_TRUE(sim.sample().qd.isZero(0.0));
}

TEST(TaskControl, TaskDirectionsAndTheTaskRules) {
  const TaskMatrix T = task_from_directions("rz,x,y");
  ASSERT_EQ(T.rows(), 3);
  EXPECT_EQ(T.row(0), Vector6d::Unit(5).transpose());
  EXPECT_EQ(T.row(1), Vector6d::Unit(0).transpose());
  EXPECT_EQ(T.row(2), Vector6d::Unit(1).transpose());
  EXPECT_EQ(task_from_directions("x,y,z,rx,ry,rz"), TaskMatrix::Identity(6, 6));
  for (const char* bad : {"", "x,", ",x", "x,,y", "x,x", "q", "X", "x y", "x,y,z,rx,ry,rz,x"}) {
    try {
      task_from_directions(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("task \""), std::string::npos) << e.what();
    }
  }
  ControllerOptions o;
  EXPECT_EQ(check_controller_options(o), "");
  o.task = TaskMatrix::Zero(2, 6);
  EXPECT_NE(check_controller_options(o).find("controller.task (2 rows)"), std::string::npos);
  o.task = task_from_directions("x,y");
  o.task.row(1) = 2.0 * o.task.row(0);  // dependent rows
  EXPECT_FALSE(check_controller_options(o).empty());
  o.task(0, 0) = std::nan("");
  EXPECT_FALSE(check_controller_options(o).empty());
  o.task = TaskMatrix(0, 6);
  EXPECT_FALSE(check_controller_options(o).empty());
  const Model model(rrc7_parameters());
  Data data(model);
  ControllerData cdata(model);
  State s(model);
  s.q = rrc7_q_init1();
  Eigen::VectorXd qd = Eigen::VectorXd::Ones(7);
  EXPECT_EQ(joint_rates(model, data, cdata, s, Command{Vector6d::Unit(0), 1.0}, o, qd).code,
            ControlCode::BadOptions);
  EXPECT_TRUE(qd.isZero(0.0));
}

// SpeedScale::Initial: the end point starts at l on a robot whose det(J J') is far from 1 (the
// UR5 on a bus: about 1e-3) and on rrc7; set_law re-scales for the new law at the current state
TEST(TaskControl, TheInitialSpeedScaleStartsTheEndPointAtL) {
  Vector6d S = Vector6d::Zero();
  S(0) = S(2) = -1.0 / std::sqrt(2.0);
  const Model rrc7(rrc7_parameters());
  State s(rrc7);
  s.q = rrc7_q_init1();
  TeleopOptions o;
  o.command = Command{S, 0.05};
  for (const ControlLaw law : {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace}) {
    o.controller.law = law;
    TeleopSimulation sim(rrc7, o, s);
    EXPECT_NEAR(sim.sample().speed_ratio, 1.0, 1e-12) << law_name(law);
    Data data(rrc7);
    ControllerData cdata(rrc7);
    generalized_jacobian(rrc7, data, s, 0);
    const Matrix6Xd J = data.J_GJ;
    EXPECT_NEAR(sim.options().controller.d_ref, (J * J.transpose()).determinant(),
                1e-10 * std::abs(sim.options().controller.d_ref));
    sim.step();
    EXPECT_NEAR(sim.sample().travel, 0.05 * sim.sample().t, 1e-3 * 0.05 * sim.sample().t);
  }
  TeleopOptions given = o;
  given.speed_scale = SpeedScale::Given;
  TeleopSimulation paper(rrc7, given, s);
  EXPECT_EQ(paper.options().controller.d_ref, 0.0);
  EXPECT_LT(paper.sample().speed_ratio, 0.1);  // the paper's l det(J J')
  paper.set_law(ControlLaw::ScNullSpace);
  EXPECT_EQ(paper.options().controller.d_ref, 0.0);
  TeleopSimulation scaled(rrc7, o, s);
  for (int i = 0; i < 20; ++i) scaled.step();
  scaled.set_law(ControlLaw::ScPseudoinverse);  // re-scaled at the current state
  Data data(rrc7);
  generalized_jacobian(rrc7, data, scaled.state(), 0);
  const Matrix6Xd J = data.J_GJ;
  EXPECT_NEAR(scaled.options().controller.d_ref, (J * J.transpose()).determinant(),
              1e-10 * scaled.options().controller.d_ref);
  scaled.step();
  EXPECT_NEAR(scaled.sample().speed_ratio, 1.0, 1e-3);
}

// ---------------------------------------------------------------- stacked tasks (several arms)

Model two_arm_model(int per_arm, unsigned seed, bool mimic = false) {
  return Model(test::two_arm_parameters(per_arm, seed, mimic));
}

TEST(StackedTask, EveryLawOnTwoArmsMatchesTheDenseAlgorithmsOnTheStackedJacobian) {
  std::mt19937 rng(23);
  int checked = 0;
  for (const auto& [per_arm, mimic] : {std::pair{3, false}, {6, false}, {6, true}}) {
    const Model model = two_arm_model(per_arm, 300 + static_cast<unsigned>(per_arm), mimic);
    ASSERT_EQ(model.num_q(), 2 * per_arm - (mimic ? 1 : 0));
    ASSERT_EQ(model.num_endpoints(), 2);
    Data data(model);
    ControllerData cdata(model);
    const State s = test::random_state(model, 400 + static_cast<unsigned>(per_arm));
    for (int m0 = 1; m0 <= 6; ++m0)
      for (int m1 = 1; m1 <= 6 && m0 + m1 <= model.num_q(); ++m1) {
        // the first end point alternates, so that the stacked one is either arm; the
        // stacked arm commanded along its own screw, or held still
        const int first = (m0 + m1) % 2, second = 1 - first;
        const bool held = m1 % 2 == 0;
        const TaskMatrix T0 = random_task(m0, m0 % 2 == 0, rng),
                         T1 = random_task(m1, m1 % 3 == 0, rng);
        Command c{random_screw(rng), 0.6};
        c.S_stacked[0] = held ? Vector6d::Zero() : random_screw(rng);
        // the stacked Jacobian from two independent generalized_jacobian calls
        Eigen::MatrixXd J(m0 + m1, model.num_q());
        J.topRows(m0) = Eigen::MatrixXd(T0) * generalized_jacobian(model, data, s, first);
        J.bottomRows(m1) = Eigen::MatrixXd(T1) * generalized_jacobian(model, data, s, second);
        Eigen::VectorXd St(m0 + m1);
        St << Eigen::MatrixXd(T0) * c.S, Eigen::MatrixXd(T1) * c.S_stacked[0];
        ControllerOptions o;
        o.endpoint = first;
        o.task = T0;
        o.num_stacked = 1;
        o.stacked[0] = {second, T1};
        SCOPED_TRACE(::testing::Message() << "m0 " << m0 << " m1 " << m1 << " held " << held);
        expect_laws_match_dense(model, data, cdata, s, o, c, J, St, checked);
        // J_GJ of the first end point stays in data (the loops that read it)
        EXPECT_TRUE(data.J_GJ.isApprox(generalized_jacobian(model, data, s, first), 0.0));
      }
  }
  EXPECT_GE(checked, 350);
}

TEST(StackedTask, TheRulesOfTheStackedEndPointsAndCommands) {
  const Model model = two_arm_model(3, 5);
  Data data(model);
  ControllerData cdata(model);
  const State s = test::random_state(model, 6);
  Eigen::VectorXd qd(model.num_q());
  ControllerOptions o;
  o.task = task_from_directions("x,y,z");
  o.num_stacked = 1;
  o.stacked[0] = {1, task_from_directions("x,y,z")};
  Command c{Vector6d::Unit(0), 0.1};
  EXPECT_EQ(check_controller_options(o), "");
  EXPECT_TRUE(joint_rates(model, data, cdata, s, c, o, qd).ok());
  // a stacked twist neither unit nor zero
  c.S_stacked[0] = 0.5 * Vector6d::Unit(1);
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadCommand);
  EXPECT_TRUE(qd.isZero(0.0));
  c.S_stacked[0].setZero();
  c.S_stacked[0](2) = std::nan("");
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadCommand);
  c.S_stacked[0].setZero();
  // an end point the model does not have
  o.stacked[0].endpoint = 2;
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadArgument);
  o.stacked[0].endpoint = -1;
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadArgument);
  // the commanded end point again
  o.stacked[0].endpoint = 0;
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadOptions);
  EXPECT_EQ(check_controller_options(o),
            "controller.stacked[0] (end point 0): the end point is already in the task (each end "
            "point at most once)");
  // more than twelve rows (two full twists and one more direction)
  o.task = TaskMatrix::Identity(6, 6);
  o.num_stacked = 2;
  o.stacked[0] = {1, TaskMatrix::Identity(6, 6)};
  o.stacked[1] = {2, task_from_directions("z")};
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadOptions);
  EXPECT_EQ(check_controller_options(o),
            "controller.task and controller.stacked: 13 rows in all, at most 12");
  // more rows than joints
  o.num_stacked = 1;
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::NotRedundant);
  o.task = task_from_directions("x,y,z");
  // a rank-deficient stacked task, and too many stacked end points
  o.stacked[0] = {1, TaskMatrix::Zero(2, 6)};
  EXPECT_NE(check_controller_options(o).find("controller.stacked[0] (end point 1): its task"),
            std::string::npos);
  o.stacked[0] = {1, task_from_directions("x")};
  o.num_stacked = 4;
  EXPECT_EQ(check_controller_options(o), "controller.num_stacked = 4: must be 0 to 3");
  o.num_stacked = -1;
  EXPECT_EQ(joint_rates(model, data, cdata, s, c, o, qd).code, ControlCode::BadOptions);
  // the simulation refuses an end point the model does not have
  TeleopOptions t;
  t.controller.task = task_from_directions("x,y,z");
  t.controller.num_stacked = 1;
  t.controller.stacked[0] = {3, task_from_directions("x,y,z")};
  t.command = Command{Vector6d::Unit(0), 0.1};
  EXPECT_THROW(TeleopSimulation(model, t, s), InputError);
  t.controller.stacked[0].endpoint = 1;
  t.command.S_stacked[0] = 2.0 * Vector6d::Unit(0);
  EXPECT_EQ(check_teleop_options(t),
            "command.S_stacked[0]: must be a finite unit screw (norm 1 within 1e-9) or zero (held "
            "still)");
}

// The dual-arm free-flyer of the composition tests (two arm6 on an 800 kg bus): one arm's tool
// moves along a line while the other's is held still, then both move, coupled through the
// base. The SC laws keep both end points on their lines (J_t qd = l det S_t at every RK4
// stage), the momentum stays zero, and the base turns in reaction.
TEST(StackedTask, DualArmTeleoperationHoldsOrMovesBothToolsThroughTheBase) {
  const UrdfImport im = import_urdf_string(test::dual_arm_urdf(), "dual.urdf");
  const Model model(im.parameters);
  ASSERT_EQ(model.num_q(), 12);
  ASSERT_EQ(model.num_endpoints(), 2);
  State initial(model);
  initial.q << 0.3, -0.8, 1.2, 0.4, -0.6, 0.2, -0.2, 0.7, -1.0, 0.5, 0.4, -0.3;
  Data data(model);
  forward_kinematics(model, data, initial);
  const Eigen::Vector3d left0 = data.p_WE[0], right0 = data.p_WE[1];
  for (const bool both : {false, true}) {
    double base_angle_sc_pinv = 0.0;
    for (const ControlLaw law :
         {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace, ControlLaw::Pseudoinverse}) {
      SCOPED_TRACE(::testing::Message() << "both " << both << " law " << law_name(law));
      TeleopOptions t;
      t.controller.law = law;
      t.controller.task = task_from_directions("x,y,z");
      t.controller.num_stacked = 1;
      t.controller.stacked[0] = {1, task_from_directions("x,y,z")};
      t.command.S << 0.0, 0.6, 0.8, 0.0, 0.0, 0.0;
      t.command.l = 0.05;
      if (both) t.command.S_stacked[0] << 0.0, -0.6, 0.8, 0.0, 0.0, 0.0;
      t.t_max = 1.0;
      t.max_joint_step = 1e-3;
      TeleopSimulation sim(model, t, initial);
      double deviation = 0.0, stacked = 0.0, momentum = 0.0;
      StopReason r = StopReason::None;
      while ((r = sim.step()) == StopReason::None) {
        deviation = std::max(deviation, sim.sample().path_deviation);
        stacked = std::max(stacked, sim.sample().stacked_deviation);
        momentum = std::max(momentum, sim.sample().momentum_error);
      }
      EXPECT_EQ(r, StopReason::Time);
      EXPECT_LT(deviation, 1e-10);
      EXPECT_LT(stacked, 1e-10);
      EXPECT_LT(momentum, 1e-9);
      // the base turns in reaction; the null-space law turns it less (it minimises the
      // coupling momentum Ht_wphi qd)
      if (law == ControlLaw::ScPseudoinverse) base_angle_sc_pinv = sim.sample().base_angle;
      if (law == ControlLaw::ScNullSpace) {
        EXPECT_LT(sim.sample().base_angle, base_angle_sc_pinv);
      } else {
        EXPECT_GT(sim.sample().base_angle, 1e-4);
      }
      // the tools from the final state, independently of the samples
      forward_kinematics(model, data, sim.state());
      const Eigen::Vector3d dl = data.p_WE[0] - left0, dr = data.p_WE[1] - right0;
      const double travel = dl.dot(t.command.S.head<3>());
      EXPECT_GT(travel, 0.02);
      EXPECT_NEAR(sim.sample().travel, travel, 1e-12);
      if (both) {
        // one speed ratio for the whole task: the right tool travels as far as the left
        EXPECT_NEAR(dr.dot(t.command.S_stacked[0].head<3>()), travel, 1e-10);
      } else {
        EXPECT_LT(dr.norm(), 1e-10);
      }
    }
  }
}

// Two six-joint arms with the UR5's kinematics on one bus (docs/examples/singularities/
// ur6_on_bus.urdf mounted on itself, the second arm upside down 0.9 m away), a full twist at
// each tool (m = 12 = n): the non-redundant SC law moves the first tool along a screw
// (translating and turning) and holds the second still in position and attitude, through the
// 12 x 12 task Jacobian.
TEST(StackedTask, TwoArmsWithFullTwistsUnderTheNonRedundantScLaw) {
  const LinkParameters one = import_urdf_file(std::string(SPACEDYN_SOURCE_DIR) +
                                              "/docs/examples/singularities/ur6_on_bus.urdf")
                                 .parameters;
  Mount mount;
  mount.p_PM = Eigen::Vector3d(0.0, -0.9, 0.0);
  mount.R_PM = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  mount.prefix = "b_";
  const Model model(append_model(one, one, mount));
  ASSERT_EQ(model.num_q(), 12);
  ASSERT_EQ(model.num_endpoints(), 2);
  State initial(model);
  initial.q << -1.0, -0.8, 1.8, 1.8, -1.2, 0.9, -0.2, -1.3, 1.8, -1.0, 1.4, -1.7;
  Data data(model);
  forward_kinematics(model, data, initial);
  const Eigen::Vector3d right0 = data.p_WE[1];
  const Eigen::Matrix3d R_right0 = data.R_WE[1];
  TeleopOptions t;
  t.controller.law = ControlLaw::ScAdjugate;
  t.controller.num_stacked = 1;
  t.controller.stacked[0] = {1, TaskMatrix::Identity(6, 6)};
  t.command.S << 0.0, 0.6, 0.0, 0.0, 0.0, 0.8;
  t.command.l = 0.05;
  t.t_max = 1.0;
  t.max_joint_step = 1e-3;
  TeleopSimulation sim(model, t, initial);
  EXPECT_NEAR(sim.sample().speed_ratio, 1.0, 1e-9);  // d_ref = det(J_t) at the start
  double deviation = 0.0, stacked = 0.0;
  StopReason r = StopReason::None;
  while ((r = sim.step()) == StopReason::None) {
    deviation = std::max(deviation, sim.sample().path_deviation);
    stacked = std::max(stacked, sim.sample().stacked_deviation);
  }
  EXPECT_EQ(r, StopReason::Time);
  EXPECT_LT(deviation, 1e-10);
  EXPECT_LT(stacked, 1e-10);
  EXPECT_LT(sim.sample().momentum_error, 1e-9);
  // the left tool turned about z as much as it moved along y (0.8 rad per 0.6 m)
  EXPECT_NEAR(sim.sample().orientation_error, sim.sample().travel * 0.8 / 0.6, 1e-9);
  EXPECT_GT(sim.sample().travel, 0.02);
  forward_kinematics(model, data, sim.state());
  EXPECT_LT((data.p_WE[1] - right0).norm(), 1e-10);
  EXPECT_LT(Eigen::AngleAxisd(R_right0.transpose() * data.R_WE[1]).angle(), 1e-10);
}

}  // namespace task_control_tests
}  // namespace spacedyn
