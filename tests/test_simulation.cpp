// Teleoperation runs (teleop/simulation.hpp) against conservation laws (momentum
// from the inertia matrix, drift of the system centroid), the exact SC-law
// geometry (straight path, fixed orientation), the ce-invariance of translation
// commands, RK4's fourth-order convergence, the servo lag of the dynamic mode,
// and the documented stop conditions, CSV layout and input checks.
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using spacedyn::test::kAllLaws;

using spacedyn::test::sci;

// the paper's command: S = (-1/sqrt2, 0, -1/sqrt2, 0, 0, 0), l = 3
TeleopOptions paper_options(ControlLaw law, double t_max) {
  TeleopOptions o;
  o.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws
  o.controller.law = law;
  o.command.S << -1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0), 0.0, 0.0, 0.0;
  o.command.l = 3.0;
  o.dt = 1e-3;
  o.max_joint_step = 1e-2;  // the fast self-motion of Eq. (13) from configuration 1
  o.t_max = t_max;
  o.blowup_joint_speed = 1e3;
  return o;
}

State initial_state(const Model& model, const Eigen::VectorXd& q) {
  State s(model);
  s.q = q;
  return s;
}

// (P; L about the inertial origin) of a state from the top rows of HH (not momentum())
Vector6d momentum_from_inertia_matrix(const Model& model, const State& s) {
  Data d(model);
  const Eigen::MatrixXd& HH = inertia_matrix(model, d, s);
  Eigen::VectorXd u(model.num_v());
  s.generalized_velocity(model, u);
  const Vector6d PL_B = HH.topRows(6) * u;
  Vector6d PL;
  PL << PL_B.head<3>(), PL_B.tail<3>() + s.p_WB.cross(PL_B.head<3>());
  return PL;
}

double max_over(const TeleopResult& r, double TeleopSample::*field) {
  double m = 0.0;
  for (const TeleopSample& s : r.samples) m = std::max(m, s.*field);
  return m;
}

struct Rrc7 : ::testing::Test {
  Model model{rrc7_parameters()};
  const std::vector<std::pair<std::string, Eigen::VectorXd>> configurations = {
      {"q_init1", rrc7_q_init1()}, {"q_init2", rrc7_q_init2()}};
};

TEST_F(Rrc7, MomentumStaysZeroForEveryLaw) {
  double worst = 0.0;
  for (ControlLaw law : kAllLaws)
    for (const auto& [name, q0] : configurations) {
      SCOPED_TRACE(std::string(law_name(law)) + " from " + name);
      // short runs: the pseudoinverse laws reach the singularity of configuration 1 at ~0.12 s
      const TeleopOptions o = paper_options(law, 0.1);
      TeleopSimulation sim(model, o, initial_state(model, q0));
      double run_max = sim.sample().momentum_error;
      StopReason r = StopReason::None;
      while (r == StopReason::None) {
        r = sim.step();
        run_max = std::max(run_max, sim.sample().momentum_error);
      }
      EXPECT_EQ(r, StopReason::Time);
      // 2626 kg moving at ~0.1 m/s: 1e-9 kg m/s is ~1e-11 relative, round-off level
      EXPECT_LT(run_max, 1e-9);
      EXPECT_LT(momentum_from_inertia_matrix(model, sim.state()).norm(), 1e-9);
      worst = std::max(worst, run_max);
    }
  RecordProperty("max_momentum_error", sci(worst));
}

TEST_F(Rrc7, NonzeroMomentumIsConservedAndTheCentroidDrifts) {
  Vector6d PL;
  PL << 30.0, -20.0, 10.0, 50.0, -40.0, 25.0;  // [kg m/s], [kg m^2/s] about the origin
  double worst = 0.0;
  for (ControlLaw law : {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace}) {
    SCOPED_TRACE(law_name(law));
    TeleopOptions o = paper_options(law, 0.2);
    o.momentum = PL;
    const State s0 = initial_state(model, rrc7_q_init2());
    const TeleopResult r = run_teleop(model, o, s0);
    ASSERT_EQ(r.reason, StopReason::Time);
    const double err = max_over(r, &TeleopSample::momentum_error);
    EXPECT_LT(err, 1e-9);
    worst = std::max(worst, err);
    // the drift J_b H_b^-1 (P; L) carries the end point off the commanded line:
    // travel and path deviation as defined from the recorded end-point positions
    const Eigen::Vector3d direction = Eigen::Vector3d(-1.0, 0.0, -1.0).normalized();
    for (const TeleopSample& s : r.samples) {
      const Eigen::Vector3d dp = s.p_WE - r.samples.front().p_WE;
      EXPECT_NEAR(s.travel, dp.dot(direction), 1e-14);
      EXPECT_NEAR(s.path_deviation, (dp - dp.dot(direction) * direction).norm(), 1e-14);
    }
    EXPECT_GT(r.samples.back().path_deviation, 1e-4);
    // independent: HH u of the final state, and the centroid moving with P / w
    TeleopSimulation sim(model, o, s0);
    const Eigen::Vector3d r_g0 = [&] {
      Data d(model);
      return momentum(model, d, sim.state()).p_WG;
    }();
    while (sim.step() == StopReason::None) {
    }
    const State& s = sim.state();
    EXPECT_LT((momentum_from_inertia_matrix(model, s) - PL).norm(), 1e-9);
    Data d(model);
    const Eigen::Vector3d drift = momentum(model, d, s).p_WG - r_g0;
    const Eigen::Vector3d want = PL.head<3>() / model.total_mass() * sim.sample().t;
    EXPECT_LT((drift - want).norm(), 1e-12) << drift.transpose() << " vs " << want.transpose();
    EXPECT_GT((s.p_WB - s0.p_WB).norm(), 1e-3);  // the base does drift
  }
  RecordProperty("max_momentum_error", sci(worst));
}

TEST_F(Rrc7, ScLawsFollowTheCommandedLine) {
  double worst_path = 0.0, worst_orientation = 0.0;
  for (ControlLaw law : {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace})
    for (const auto& [name, q0] : configurations) {
      SCOPED_TRACE(std::string(law_name(law)) + " from " + name);
      TeleopSimulation sim(model, paper_options(law, 0.3), initial_state(model, q0));
      double path = 0.0, orientation = 0.0;
      StopReason r = StopReason::None;
      while (r == StopReason::None) {
        r = sim.step();
        path = std::max(path, sim.sample().path_deviation);
        orientation = std::max(orientation, sim.sample().orientation_error);
      }
      ASSERT_EQ(r, StopReason::Time);
      // the end point moves ~0.025 m; RK4 keeps it on the line to ~1e-14 m
      EXPECT_LT(path, 1e-10);
      EXPECT_LT(orientation, 1e-10);
      worst_path = std::max(worst_path, path);
      worst_orientation = std::max(worst_orientation, orientation);
      // independent: the final end-point pose by forward_kinematics of the final state
      Data d(model);
      forward_kinematics(model, d, initial_state(model, q0));
      const Eigen::Vector3d p0 = d.p_WE[0];
      const Eigen::Matrix3d R0 = d.R_WE[0];
      forward_kinematics(model, d, sim.state());
      const Eigen::Vector3d dp = d.p_WE[0] - p0;
      const Eigen::Vector3d direction = Eigen::Vector3d(-1.0, 0.0, -1.0).normalized();
      EXPECT_GT(dp.dot(direction), 5e-3);  // moved along the commanded direction (l det t)
      EXPECT_LT((dp - dp.dot(direction) * direction).norm(), 1e-10);
      EXPECT_LT(Eigen::AngleAxisd(R0.transpose() * d.R_WE[0]).angle(), 1e-10);
      EXPECT_NEAR(sim.sample().travel, dp.dot(direction), 1e-12);
    }
  RecordProperty("max_path_deviation", sci(worst_path));
  RecordProperty("max_orientation_error", sci(worst_orientation));
}

TEST_F(Rrc7, JointPathIndependentOfEndPointOffset) {
  Rrc7Assumptions other;
  other.ce = Eigen::Vector3d(0.1, 0.05, -0.3);
  const Model model2(rrc7_parameters(other));
  for (ControlLaw law : {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace}) {
    SCOPED_TRACE(law_name(law));
    const TeleopOptions o = paper_options(law, 0.2);
    const TeleopResult a = run_teleop(model, o, initial_state(model, rrc7_q_init1()));
    const TeleopResult b = run_teleop(model2, o, initial_state(model2, rrc7_q_init1()));
    ASSERT_EQ(a.samples.size(), b.samples.size());
    double dq = 0.0, dp = 0.0;
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
      EXPECT_NEAR(a.samples[k].t, b.samples[k].t, 1e-12);
      dq = std::max(dq, (a.samples[k].q - b.samples[k].q).cwiseAbs().maxCoeff());
      dp = std::max(dp, (a.samples[k].p_WE - b.samples[k].p_WE).norm());
    }
    EXPECT_LT(dq, 1e-9);
    EXPECT_GT(dp, 0.05);  // the end points are different points
    // and the joints did move
    EXPECT_GT((a.samples.back().q - a.samples.front().q).norm(), 1e-3);
  }
}

TEST_F(Rrc7, KinematicModeIsFourthOrder) {
  TeleopOptions o = paper_options(ControlLaw::ScPseudoinverse, 0.32);
  o.max_joint_step = 0.0;
  auto final_q = [&](double h) {
    o.dt = h;
    const TeleopResult r = run_teleop(model, o, initial_state(model, rrc7_q_init1()));
    EXPECT_EQ(r.reason, StopReason::Time);
    EXPECT_NEAR(r.samples.back().t, o.t_max, 1e-12);
    return Eigen::VectorXd(r.samples.back().q);
  };
  const double h = 0.08;
  const Eigen::VectorXd reference = final_q(h / 64.0);
  double e[3];
  for (int k = 0; k < 3; ++k) e[k] = (final_q(h / std::pow(2.0, k)) - reference).norm();
  ASSERT_GT(e[2], 1e-12);  // well above round-off (~1e-15)
  // 2^4 = 16 per halving
  for (int k = 0; k < 2; ++k) {
    const double ratio = e[k] / e[k + 1];
    EXPECT_GE(ratio, 12.0) << "halving " << k;
    EXPECT_LE(ratio, 20.0) << "halving " << k;
    RecordProperty("ratio_" + std::to_string(k), sci(ratio));
  }
  RecordProperty("errors", sci(e[0]) + " " + sci(e[1]) + " " + sci(e[2]));
}

// The computed-torque servo qdd = K (qd_cmd - qd) tracks the kinematic rates with
// a lag of ~1/K: qd_dyn(t) ~ qd_cmd(t - 1/K), so q_dyn - q_kin ~ -(qd(t) - qd(0)) / K
// and the base angle differs by ~|w0(t) - w0(0)| / K. Halving 1/K halves both.
TEST_F(Rrc7, DynamicModeFollowsKinematicModeWithinServoLag) {
  for (ControlLaw law : {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace}) {
    SCOPED_TRACE(law_name(law));
    TeleopOptions o = paper_options(law, 0.3);
    o.max_joint_step = 0.0;  // identical fixed steps in both modes
    const State s0 = initial_state(model, rrc7_q_init2());
    const TeleopResult kin = run_teleop(model, o, s0);
    double dq[2] = {0.0, 0.0}, dangle[2] = {0.0, 0.0}, qd_change = 0.0, w_change = 0.0;
    for (const TeleopSample& s : kin.samples) {
      qd_change = std::max(qd_change, (s.qd - kin.samples.front().qd).norm());
      w_change = std::max(w_change, (s.w_WB - kin.samples.front().w_WB).norm());
    }
    for (int k = 0; k < 2; ++k) {
      o.mode = TeleopMode::Dynamic;
      o.servo_gain = 200.0 * (k + 1);
      const TeleopResult dyn = run_teleop(model, o, s0);
      ASSERT_EQ(dyn.reason, StopReason::Time);
      ASSERT_EQ(dyn.samples.size(), kin.samples.size());
      for (std::size_t i = 0; i < kin.samples.size(); ++i) {
        dq[k] = std::max(dq[k], (dyn.samples[i].q - kin.samples[i].q).norm());
        dangle[k] =
            std::max(dangle[k], std::abs(dyn.samples[i].base_angle - kin.samples[i].base_angle));
        EXPECT_LT(dyn.samples[i].momentum_error, 1e-9);
      }
      // bound: twice the lag estimate (the hold over a step adds h K = 0.2 relative)
      const double lag = 1.0 / o.servo_gain;
      EXPECT_LT(dq[k], 2.0 * lag * qd_change);
      EXPECT_LT(dangle[k], 2.0 * lag * w_change);
      RecordProperty(
          std::string(law_name(law)) + "_K" + std::to_string(static_cast<int>(o.servo_gain)),
          "dq " + sci(dq[k]) + " dangle " + sci(dangle[k]));
    }
    RecordProperty(
        std::string(law_name(law)) + "_lag_estimates",
        "qd_change/K " + sci(qd_change / 200.0) + " w_change/K " + sci(w_change / 200.0));
    // the difference is the servo lag: it halves with 1/K
    EXPECT_GT(dq[0] / dq[1], 1.6);
    EXPECT_LT(dq[0] / dq[1], 2.4);
    EXPECT_GT(dangle[0] / dangle[1], 1.6);
    EXPECT_LT(dangle[0] / dangle[1], 2.4);
  }
}

// External wrenches in the dynamic mode: the joint torques are internal, so the linear momentum
// changes at exactly the total external force, P(t) = P(0) + t sum F (RK4 integrates a constant
// rate exactly), whatever the servo does; a torque alone leaves P unchanged.
TEST_F(Rrc7, DynamicModeExternalWrenchesChangeTheMomentumAtTheirRate) {
  TeleopOptions o = paper_options(ControlLaw::ScNullSpace, 0.2);
  o.mode = TeleopMode::Dynamic;
  o.max_joint_step = 0.0;
  o.wrench_L = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.num_links() + 1);
  o.wrench_L.col(0) << 20.0, -10.0, 5.0, 1.0, 2.0, -3.0;  // on the base
  o.wrench_L.col(3) << -2.0, 4.0, 1.0, 0.5, 0.0, 0.2;     // on link 3
  const TeleopResult r = run_teleop(model, o, initial_state(model, rrc7_q_init2()));
  ASSERT_EQ(r.reason, StopReason::Time);
  TeleopSimulation sim(model, o, initial_state(model, rrc7_q_init2()));
  while (sim.step() == StopReason::None) {
  }
  const Vector6d PL = momentum_from_inertia_matrix(model, sim.state());
  const Eigen::Vector3d expected = sim.sample().t * Eigen::Vector3d(18.0, -6.0, 6.0);
  EXPECT_LT((PL.head<3>() - expected).norm(), 1e-10 * expected.norm()) << PL.transpose();
  EXPECT_GE(sim.sample().momentum_error, expected.norm() * (1.0 - 1e-12));
  EXPECT_NEAR(r.samples.back().momentum_error, sim.sample().momentum_error, 1e-12);
  // the rules: dynamic mode only, one column per body, finite
  const State good = initial_state(model, rrc7_q_init1());
  TeleopOptions bad = o;
  bad.mode = TeleopMode::Kinematic;
  EXPECT_THROW(TeleopSimulation(model, bad, good), InputError);
  bad = o;
  bad.wrench_L.conservativeResize(6, 3);
  EXPECT_THROW(TeleopSimulation(model, bad, good), InputError);
  bad = o;
  bad.wrench_L(4, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TeleopSimulation(model, bad, good), InputError);
}

TEST_F(Rrc7, StopsAtMaxTravel) {
  TeleopOptions o = paper_options(ControlLaw::ScPseudoinverse, 10.0);
  o.max_travel = 0.005;
  const TeleopResult r = run_teleop(model, o, initial_state(model, rrc7_q_init1()));
  ASSERT_EQ(r.reason, StopReason::Travel);
  ASSERT_GE(r.samples.size(), 3u);
  EXPECT_GE(r.samples.back().travel, o.max_travel);
  EXPECT_LT(r.samples[r.samples.size() - 2].travel, o.max_travel);  // not earlier
  EXPECT_EQ(static_cast<int>(r.samples.size()), r.steps + 1);
}

TEST_F(Rrc7, StopsAtExactlyTMax) {
  TeleopOptions o = paper_options(ControlLaw::ScPseudoinverse, 0.0375);
  o.dt = 0.01;  // three full steps and a partial one
  o.max_joint_step = 0.0;
  const TeleopResult r = run_teleop(model, o, initial_state(model, rrc7_q_init1()));
  ASSERT_EQ(r.reason, StopReason::Time);
  EXPECT_EQ(r.steps, 4);
  EXPECT_EQ(r.samples.back().t, o.t_max);
  EXPECT_NEAR(r.samples[3].t, 0.03, 1e-15);
}

TEST_F(Rrc7, PseudoinverseBlowsUpNearTheSingularity) {
  TeleopOptions o = paper_options(ControlLaw::Pseudoinverse, 10.0);
  o.blowup_joint_speed = 100.0;
  o.dt = 1e-3;
  o.max_joint_step = 1e-3;
  const TeleopResult r = run_teleop(model, o, initial_state(model, rrc7_q_init1()));
  ASSERT_EQ(r.reason, StopReason::BlowUp);
  const TeleopSample& last = r.samples.back();
  EXPECT_GT(last.qd.cwiseAbs().maxCoeff(), o.blowup_joint_speed);
  EXPECT_LT(last.sigma_min, 0.05);
  EXPECT_GT(r.samples.front().sigma_min, 0.25);  // it started well-conditioned
  // the paper's run ends near 0.36 m of travel
  EXPECT_GT(last.travel, 0.3);
  EXPECT_LT(last.travel, 0.4);
  RecordProperty("blow_up_travel", sci(last.travel));
  RecordProperty("blow_up_sigma_min", sci(last.sigma_min));
  RecordProperty("blow_up_time", sci(last.t));
  // the same run with the SC pseudoinverse passes that point without blowing up
  o.controller.law = ControlLaw::ScPseudoinverse;
  o.t_max = 0.2;
  EXPECT_EQ(run_teleop(model, o, initial_state(model, rrc7_q_init1())).reason, StopReason::Time);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

TEST_F(Rrc7, TrajectoryCsvLayout) {
  const std::string header =
      "t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7,pe_x,pe_y,pe_z,base_angle,det_JJt,"
      "sigma_min,cTc,orientation_error,coupling_momentum,travel,path_deviation,momentum_error,"
      "base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz";
  const std::size_t ctc_column = 21;
  for (ControlLaw law : {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace}) {
    SCOPED_TRACE(law_name(law));
    TeleopOptions o = paper_options(law, 0.02);
    o.record_every = 3;
    const TeleopResult r = run_teleop(model, o, initial_state(model, rrc7_q_init2()));
    std::ostringstream out;
    write_trajectory_csv(r, out);
    std::istringstream in(out.str());
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, header);
    std::size_t rows = 0;
    while (std::getline(in, line)) {
      ASSERT_LT(rows, r.samples.size());
      const TeleopSample& s = r.samples[rows];
      const std::vector<std::string> f = split(line);
      ASSERT_EQ(f.size(), 34u) << line;
      // full round-trip precision
      EXPECT_EQ(std::stod(f[0]), s.t);
      for (int i = 0; i < 7; ++i) {
        EXPECT_EQ(std::stod(f[1 + i]), s.q(i));
        EXPECT_EQ(std::stod(f[8 + i]), s.qd(i));
      }
      EXPECT_EQ(std::stod(f[15]), s.p_WE.x());
      EXPECT_EQ(std::stod(f[19]), s.det_JJt);
      EXPECT_EQ(std::stod(f[24]), s.travel);
      // the base pose, appended: R0 then the attitude (w, x, y, z)
      for (int i = 0; i < 3; ++i) EXPECT_EQ(std::stod(f[27 + i]), s.p_WB(i));
      EXPECT_EQ(std::stod(f[30]), s.q_WB.w());
      EXPECT_EQ(std::stod(f[31]), s.q_WB.x());
      EXPECT_EQ(std::stod(f[32]), s.q_WB.y());
      EXPECT_EQ(std::stod(f[33]), s.q_WB.z());
      if (law == ControlLaw::ScPseudoinverse) {
        EXPECT_TRUE(f[ctc_column].empty()) << f[ctc_column];
      } else {
        ASSERT_FALSE(f[ctc_column].empty());
        EXPECT_EQ(std::stod(f[ctc_column]), s.cTc);
        EXPECT_GT(s.cTc, 0.0);
      }
      ++rows;
    }
    EXPECT_EQ(rows, r.samples.size());
    // every 3rd of the 20 steps, the initial state and the last: 1 + 6 + 1
    EXPECT_EQ(r.samples.size(), 8u);
  }
}

TEST_F(Rrc7, InvalidOptionsThrow) {
  const State good = initial_state(model, rrc7_q_init1());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto throws = [&](const TeleopOptions& o, const State& s) {
    try {
      TeleopSimulation sim(model, o, s);
    } catch (const InputError&) {
      return true;
    }
    return false;
  };
  const TeleopOptions base = paper_options(ControlLaw::ScPseudoinverse, 0.01);
  EXPECT_FALSE(throws(base, good));
  for (double dt : {0.0, -1e-3, nan}) {
    TeleopOptions o = base;
    o.dt = dt;
    EXPECT_TRUE(throws(o, good)) << "dt " << dt;
  }
  for (int k : {-1, 1}) {
    TeleopOptions o = base;
    o.controller.endpoint = k;
    EXPECT_TRUE(throws(o, good)) << "endpoint " << k;
  }
  State s = good;
  s.q(3) = nan;
  EXPECT_TRUE(throws(base, s)) << "NaN in q";
  s = good;
  s.p_WB.y() = nan;
  EXPECT_TRUE(throws(base, s)) << "NaN in p_WB";
  s = good;
  s.q.resize(6);
  EXPECT_TRUE(throws(base, s)) << "wrong size";
  // run_teleop checks too (a NaN state would otherwise stop at once with BlowUp)
  s = good;
  s.q(0) = nan;
  EXPECT_THROW(run_teleop(model, base, s), InputError);
}

}  // namespace
}  // namespace spacedyn
