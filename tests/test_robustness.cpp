// Numeric robustness at the API boundary and at singularities.
// - Bad states (NaN/Inf in every field, non-unit quaternions, wrong sizes) are
//   rejected with a message naming the field by check_state / check_loads, by
//   TeleopSimulation (InputError) and by `spacedyn eval` (InputError); the
//   controller returns finite (zero) rates and a non-Ok status for them.
// - At exact singularities of a clean S-R-S 7-DOF arm (built here so that the
//   rank loss is exact, and checked by the singular values): stretched elbow,
//   aligned shoulder and wrist axes, the whole arm on one line through the
//   base centroid (free base: rank <= 4), and c = 0 (fixed base: Ht_wphi = 0),
//   every law returns finite rates with the documented status.
// - Randomised properties over thousands of configurations near these sets and
//   near rrc7's stretched arm: finite rates; J qd = l det(J J') S for the SC
//   laws (the adjugate identity); |qd| <= l / (2 lambda) or l / sigma_min for
//   DLS; |qd| <= l / sigma_min for the pseudoinverse.
#include <limits>

#include "eval.hpp"
#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using spacedyn::test::kAllLaws;
using spacedyn::test::kInf;
using spacedyn::test::kNaN;

// ---------------------------------------------------------------------------
// bad states and loads

// Every way of breaking a valid state, with the field the message must name.
std::vector<std::pair<std::string, State>> broken_states(const Model& model) {
  std::vector<std::pair<std::string, State>> out;
  const State good = test::random_state(model, 3);
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 3; ++i) {
      State s = good;
      s.p_WB(i) = bad;
      out.emplace_back("p_WB", s);
      s = good;
      s.v_WB(i) = bad;
      out.emplace_back("v_WB", s);
      s = good;
      s.w_WB(i) = bad;
      out.emplace_back("w_WB", s);
    }
    for (int i = 0; i < 4; ++i) {
      State s = good;
      s.q_WB.coeffs()(i) = bad;
      out.emplace_back("q_WB", s);
    }
    for (int i = 0; i < model.num_q(); ++i) {
      State s = good;
      s.q(i) = bad;
      out.emplace_back("state.q ", s);
      s = good;
      s.qd(i) = bad;
      out.emplace_back("state.qd ", s);
    }
  }
  for (double scale : {0.0, 1.0 + 1e-6, 1.0 - 1e-6, 2.0, 1e-300}) {
    State s = good;
    s.q_WB.coeffs() *= scale;
    out.emplace_back("unit quaternion", s);
  }
  for (int size : {0, model.num_q() - 1, model.num_q() + 1}) {
    State s = good;
    s.q = Eigen::VectorXd::Zero(size);
    out.emplace_back("state.q has size", s);
    s = good;
    s.qd = Eigen::VectorXd::Zero(size);
    out.emplace_back("state.qd has size", s);
  }
  return out;
}

TEST(Robustness, CheckStateNamesTheBrokenField) {
  const Model model(rrc7_parameters());
  EXPECT_EQ(check_state(model, test::random_state(model, 3)), "");
  for (const auto& [field, s] : broken_states(model)) {
    const std::string problem = check_state(model, s);
    EXPECT_NE(problem.find(field), std::string::npos)
        << "want \"" << field << "\", got \"" << problem << "\"";
  }
  // a quaternion within 1e-9 of unit is accepted (the documented tolerance)
  State s = test::random_state(model, 3);
  s.q_WB.coeffs() *= 1.0 + 5e-10;
  EXPECT_EQ(check_state(model, s), "");
}

TEST(Robustness, CheckLoadsNamesTheBrokenField) {
  const Model model(test::two_arm_parameters(4));
  const Loads good = test::random_loads(model, 4);
  EXPECT_EQ(check_loads(model, good), "");
  for (double bad : {kNaN, kInf}) {
    Loads l = good;
    l.F_B(1) = bad;
    EXPECT_NE(check_loads(model, l).find("F_B"), std::string::npos);
    l = good;
    l.T_B(2) = bad;
    EXPECT_NE(check_loads(model, l).find("T_B"), std::string::npos);
    l = good;
    l.tau(model.num_q() - 1) = bad;
    EXPECT_NE(check_loads(model, l).find("tau"), std::string::npos);
    l = good;
    l.wrench_E(5, model.num_endpoints() - 1) = bad;
    EXPECT_NE(check_loads(model, l).find("wrench_E"), std::string::npos);
  }
  Loads l = good;
  l.tau = Eigen::VectorXd::Zero(model.num_q() + 1);
  EXPECT_NE(check_loads(model, l).find("tau has size"), std::string::npos);
  l = good;
  l.wrench_E = Matrix6Xd::Zero(6, model.num_endpoints() - 1);
  EXPECT_NE(check_loads(model, l).find("wrench_E has"), std::string::npos);
}

TEST(Robustness, TeleopSimulationRejectsBadStates) {
  const Model model(rrc7_parameters());
  TeleopOptions o;
  o.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws
  o.command.S(0) = 1.0;
  o.command.l = 0.1;
  for (const auto& [field, s] : broken_states(model)) {
    try {
      TeleopSimulation sim(model, o, s);
      ADD_FAILURE() << "accepted a state with a bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(Robustness, ControllerGivesZeroRatesForNonFiniteConfiguration) {
  const Model model(rrc7_parameters());
  Data data(model);
  ControllerData cdata(model);
  Eigen::VectorXd qd(7);
  Command c;
  c.S(0) = 1.0;
  c.l = 1.0;
  for (double bad : {kNaN, kInf})
    for (int i = 0; i < 7; ++i)
      for (ControlLaw law : kAllLaws) {
        State s(model);
        s.q = rrc7_q_init1();
        s.q(i) = bad;
        ControllerOptions o;
        o.law = law;
        cdata.reset();
        qd.setConstant(1.0);
        const ControlStatus st = joint_rates(model, data, cdata, s, c, o, qd);
        EXPECT_TRUE(qd.allFinite())
            << "law " << static_cast<int>(law) << " q(" << i << ") = " << bad;
        EXPECT_EQ(st.code, ControlCode::BadState)
            << "law " << static_cast<int>(law) << " q(" << i << ") = " << bad;
      }
}

TEST(Robustness, EvalRejectsOverflowingNumbersAndWrongSizes) {
  // JSON has no NaN; 1e999 overflows to infinity in the parser
  nlohmann::json input = test::read_test_json("golden/two_link.json");
  input["cases"][0].erase("output");
  const nlohmann::json good = input;
  EXPECT_NO_THROW(cli::evaluate(good, std::nullopt, "good.json"));
  for (const char* field : {"R0", "v0", "w0", "q", "qd", "tau", "F0"}) {
    nlohmann::json bad = nlohmann::json::parse(good.dump());
    bad["cases"][0]["input"][field][0] = kInf;
    try {
      cli::evaluate(bad, std::nullopt, "bad.json");
      ADD_FAILURE() << field << " = inf accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(test::contains_all(e.what(), {"bad.json", field}));
    }
    bad = nlohmann::json::parse(good.dump());
    bad["cases"][0]["input"][field].push_back(0.0);
    try {
      cli::evaluate(bad, std::nullopt, "size.json");
      ADD_FAILURE() << field << " with an extra entry accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(test::contains_all(e.what(), {"size.json", field}));
    }
  }
}

// ---------------------------------------------------------------------------
// exact singularities of a clean S-R-S arm

// 7 joints alternating roll (axis along the arm) and pitch (perpendicular),
// joints 1-3 meeting at the shoulder S, 5-7 at the wrist W, the elbow joint 4
// between; every joint, centroid and the end point on the arm's line at
// q = 0, which runs along the base z axis through the base centroid; all
// inertias principal along the line.
LinkParameters srs_parameters(BaseType base) {
  LinkParameters p;
  p.name = "srs7";
  p.base = base;
  p.BB = {0, 1, 2, 3, 4, 5, 6};
  p.J_type = "RRRRRRR";
  p.SE = {0, 0, 0, 0, 0, 0, 1};
  p.m0 = 80.0;
  p.inertia0 = Eigen::Vector3d(9.0, 11.0, 7.0).asDiagonal();
  const Eigen::Vector3d roll_line(0, 0, 1), pitch_line(0, -1, 0);         // the line in link axes
  const double to_joint[7] = {0.1, 0.1, 0.25, 0.25, 0.05, 0.05, 0.1};     // centroid <- joint i
  const double to_next[7] = {-0.1, -0.1, 0.25, 0.25, -0.05, -0.05, 0.0};  // centroid -> joint i+1
  for (int i = 1; i <= 7; ++i) {
    const bool roll = i % 2 == 1;
    const Eigen::Vector3d d = roll ? roll_line : pitch_line;
    p.m.push_back(1.0 + 0.3 * i);
    Eigen::Vector3d I = Eigen::Vector3d::Constant(0.02 * i);
    I(roll ? 2 : 1) = 0.01 * i;  // the moment about the line
    p.inertia.push_back(I.asDiagonal());
    p.Qi.push_back(
        Eigen::Vector3d(i == 1 ? 0.0 : (roll ? test::kPi / 2 : -test::kPi / 2), 0.0, 0.0));
    p.c0.push_back(i == 1 ? Eigen::Vector3d(0, 0, 0.6) : Eigen::Vector3d::Zero());
    p.cc[{i, i}] = -to_joint[i - 1] * d;
    if (i < 7) p.cc[{i, i + 1}] = to_next[i - 1] * d;
    p.ce.push_back(i == 7 ? Eigen::Vector3d(0, 0, 0.15) : Eigen::Vector3d::Zero());
    p.Qe.push_back(Eigen::Vector3d::Zero());
  }
  return p;
}

struct Singular {
  const char* name;
  BaseType base;
  Eigen::VectorXd q;
  int max_rank;
};

std::vector<Singular> singular_set() {
  Eigen::VectorXd line = Eigen::VectorXd::Zero(7), stretched(7), aligned(7);
  line << 0.4, 0.0, -0.7, 0.0, 1.1, 0.0, -0.3;
  stretched << 0.4, 0.8, -0.7, 0.0, 1.1, -0.6, -0.3;
  aligned << 0.4, 0.0, -0.7, 1.2, 1.1, 0.0, -0.3;
  return {{"stretched elbow (fixed base)", BaseType::Fixed, stretched, 5},
          {"aligned shoulder and wrist axes (fixed base)", BaseType::Fixed, aligned, 5},
          {"arm on one line (fixed base)", BaseType::Fixed, line, 4},
          {"arm on one line through the base centroid (free base)", BaseType::Free, line, 4}};
}

Vector6d singular_values(const Matrix6Xd& J) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().head<6>();
}

TEST(Robustness, CleanArmIsOnItsLineAtZero) {
  // the construction: at q = 0 every joint, centroid and the end point lie on
  // the base z axis through the base centroid
  for (BaseType base : {BaseType::Fixed, BaseType::Free}) {
    const Model model(srs_parameters(base));
    Data data(model);
    forward_kinematics(model, data, State(model));
    for (int b = 1; b <= 7; ++b) {
      EXPECT_LE(data.p_WL[b].head<2>().norm(), 1e-15) << b;
      EXPECT_LE(data.p_WJ[b].head<2>().norm(), 1e-15) << b;
    }
    EXPECT_LE(data.p_WE[0].head<2>().norm(), 1e-15);
    EXPECT_GT(data.p_WE[0].z(), 1.0);
  }
}

TEST(Robustness, EveryLawIsFiniteAtExactSingularities) {
  Vector6d S;
  S << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;  // along the arm: unreachable when stretched
  for (const Singular& sing : singular_set()) {
    const Model model(srs_parameters(sing.base));
    Data data(model);
    ControllerData cdata(model);
    State s(model);
    s.q = sing.q;
    const Vector6d sv = singular_values(generalized_jacobian(model, data, s, 0));
    // the rank loss is exact (to round-off)
    ASSERT_LE(sv(sing.max_rank), 1e-14 * sv(0)) << sing.name << ": " << sv.transpose();
    Eigen::VectorXd qd(7);
    for (const Vector6d& dir : {S, Vector6d(Vector6d::Unit(0)), Vector6d(Vector6d::Unit(3))})
      for (ControlLaw law : kAllLaws)
        for (NullVectorRule nr : {NullVectorRule::UnitContinuous, NullVectorRule::Cofactor})
          for (SigmaRule sr : {SigmaRule::InverseClamped, SigmaRule::Literal}) {
            ControllerOptions o;
            o.law = law;
            o.null_vector = nr;
            o.sigma_rule = sr;
            cdata.reset();
            qd.setConstant(kNaN);
            const ControlStatus st = joint_rates(model, data, cdata, s, {dir, 2.0}, o, qd);
            SCOPED_TRACE(::testing::Message()
                         << sing.name << ", law " << static_cast<int>(law) << ", null rule "
                         << static_cast<int>(nr) << ", sigma rule " << static_cast<int>(sr));
            EXPECT_TRUE(qd.allFinite());
            EXPECT_LE(st.det_JJt, 1e-25);
            if (law == ControlLaw::Pseudoinverse || law == ControlLaw::NullSpace) {
              EXPECT_EQ(st.code, ControlCode::SingularJacobian);
            } else if (law == ControlLaw::ScNullSpace && sr == SigmaRule::Literal &&
                       sing.base == BaseType::Fixed) {
              // c = Ht_wphi n = 0 exactly: Ht_wphi = 0 on a fixed base (the cofactor n at rank 4
              // of the free base is round-off, not exactly 0, so either status is right there)
              EXPECT_EQ(st.code, ControlCode::VanishingC);
            } else if (law != ControlLaw::ScNullSpace) {
              EXPECT_EQ(st.code, ControlCode::Ok);
            }
            if (!st.ok()) {
              EXPECT_TRUE(qd.isZero(0.0));
            }
            // the SC laws stand still at rank <= 4 (the adjugate vanishes)
            if ((law == ControlLaw::ScPseudoinverse || law == ControlLaw::ScNullSpace) &&
                sing.max_rank <= 4) {
              EXPECT_LE(qd.norm(), 1e-12);
            }
          }
  }
}

TEST(Robustness, FixedBaseNullSpaceLawHasVanishingC) {
  // away from singularities: Ht_wphi = 0 on a fixed base, so c = 0 exactly
  const Model model(srs_parameters(BaseType::Fixed));
  Data data(model);
  ControllerData cdata(model);
  State s(model);
  s.q << 0.3, 0.7, -0.4, 1.2, 0.5, -0.9, 0.2;
  Eigen::VectorXd qd(7);
  ControllerOptions o;
  Command c{Vector6d::Unit(1), 1.0};
  o.law = ControlLaw::NullSpace;
  ControlStatus st = joint_rates(model, data, cdata, s, c, o, qd);
  EXPECT_EQ(st.code, ControlCode::VanishingC);
  EXPECT_EQ(st.cTc, 0.0);
  EXPECT_TRUE(qd.isZero(0.0));
  o.law = ControlLaw::ScNullSpace;
  st = joint_rates(model, data, cdata, s, c, o,
                   qd);  // clamped sigma_c: the null term vanishes with c
  EXPECT_EQ(st.code, ControlCode::Ok);
  EXPECT_TRUE(st.sigma_saturated);
  EXPECT_TRUE(qd.allFinite());
  o.sigma_rule = SigmaRule::Literal;
  st = joint_rates(model, data, cdata, s, c, o, qd);
  EXPECT_EQ(st.code, ControlCode::VanishingC);
  EXPECT_TRUE(qd.isZero(0.0));
}

// ---------------------------------------------------------------------------
// randomised properties near the singular sets

struct PropertyCounts {
  int configurations = 0, evaluations = 0, singular_status = 0;
};

void check_near(const Model& model, const Eigen::VectorXd& q_sing, const Eigen::VectorXd& mask,
                unsigned seed, int count, PropertyCounts& n) {
  Data data(model);
  ControllerData cdata(model);
  std::mt19937 rng(seed);
  Eigen::VectorXd qd(7);
  for (int r = 0; r < count; ++r) {
    // distance 10^-u from the set, u uniform in [1, 15]
    const double delta = std::pow(10.0, -test::uniform(rng, 1.0, 15.0));
    State s(model);
    s.q = q_sing;
    for (int i = 0; i < 7; ++i)
      s.q(i) +=
          mask(i) != 0.0 ? delta * test::uniform(rng, -1.0, 1.0) : test::uniform(rng, -0.5, 0.5);
    const Matrix6Xd J = generalized_jacobian(model, data, s, 0);
    const Vector6d sv = singular_values(J);
    Vector6d S;
    for (int i = 0; i < 6; ++i) S(i) = test::uniform(rng, -1.0, 1.0);
    S.normalize();
    const double l = test::uniform(rng, 0.1, 3.0);
    ++n.configurations;
    for (ControlLaw law : kAllLaws) {
      ControllerOptions o;
      o.law = law;
      cdata.reset();
      const ControlStatus st = joint_rates(model, data, cdata, s, {S, l}, o, qd);
      ++n.evaluations;
      SCOPED_TRACE(::testing::Message()
                   << "law " << static_cast<int>(law) << ", delta " << delta << ", sigma "
                   << sv.transpose() << ", q " << s.q.transpose());
      ASSERT_TRUE(qd.allFinite());
      if (!st.ok()) {
        ++n.singular_status;
        ASSERT_TRUE(law == ControlLaw::Pseudoinverse || law == ControlLaw::NullSpace)
            << static_cast<int>(st.code);
        ASSERT_TRUE(qd.isZero(0.0));
        continue;
      }
      switch (law) {
        case ControlLaw::ScPseudoinverse:
        case ControlLaw::ScNullSpace: {
          // J J' adj(J J') = det(J J') I: J qd = l det S, to round-off of the
          // largest term sigma_max^12
          const double det = sv.array().square().prod();
          ASSERT_LE((J * qd - l * det * S).norm(), 1e-10 * l * std::pow(sv(0), 12));
          break;
        }
        case ControlLaw::DampedLeastSquares: {
          // J'(J J' + lambda^2 I)^-1 has norm max sigma / (sigma^2 + lambda^2)
          const double bound = st.lambda2 > 0.0 ? 1.0 / (2.0 * std::sqrt(st.lambda2)) : 1.0 / sv(5);
          ASSERT_LE(qd.norm(), l * bound * (1.0 + 1e-6));
          break;
        }
        case ControlLaw::Pseudoinverse:
          ASSERT_LE(qd.norm(), l / sv(5) * (1.0 + 1e-6));
          break;
        case ControlLaw::NullSpace:
        case ControlLaw::ScAdjugate:  // not in kAllLaws: n = 7 > m = 6
          break;
      }
    }
  }
}

TEST(Robustness, RandomConfigurationsNearSingularSets) {
  const int per_set = 600;
  PropertyCounts n;
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(7), elbow(7), shoulder_wrist(7), line(7);
  elbow << 0, 0, 0, 1, 0, 0, 0;
  shoulder_wrist << 0, 1, 0, 0, 0, 1, 0;
  line << 0, 1, 0, 1, 0, 1, 0;
  const Model fixed(srs_parameters(BaseType::Fixed)), free(srs_parameters(BaseType::Free));
  const std::vector<Singular> sets = singular_set();
  check_near(fixed, sets[0].q, elbow, 1, per_set, n);
  check_near(fixed, sets[1].q, shoulder_wrist, 2, per_set, n);
  check_near(free, sets[3].q, line, 3, per_set, n);
  // rrc7 near its stretched arm q4 = pi (not exactly singular: the offsets)
  const Model rrc7(rrc7_parameters());
  Eigen::VectorXd q(7), mask(7);
  q << 0.0, 0.5, 0.0, test::kPi, 0.0, 0.5, 0.0;
  mask << 0, 0, 0, 1, 0, 0, 0;
  check_near(rrc7, q, mask, 4, per_set, n);
  EXPECT_EQ(n.configurations, 4 * per_set);
  EXPECT_EQ(n.evaluations, 5 * 4 * per_set);
  std::printf("[ info ] %d configurations, %d controller evaluations, %d singular statuses\n",
              n.configurations, n.evaluations, n.singular_status);
}

}  // namespace
}  // namespace spacedyn
