// Misuse and hostile input at the C++ API (issue 16): Data of another model, wrong sizes,
// indices out of range, default-constructed Loads and States, bad time steps, bad controller
// and teleop options, numbers that overflow, bad names, bad URDF axes. Each bad input asserts
// its exact outcome: the exception type and message parts, or the ControlCode / StopReason
// with zero (or finite) rates. The valid edge cases next to them must keep working.
#include <cfloat>
#include <chrono>
#include <climits>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "spacedyn/centroid_jacobian.hpp"
#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using spacedyn::test::kInf;
using spacedyn::test::kNaN;
using test::contains_all;

// ---------------------------------------------------------------------------
// models and workspaces

LinkParameters no_endpoint_parameters() {
  LinkParameters p = rrc7_parameters();
  p.SE.assign(p.SE.size(), 0);
  p.ce.assign(p.ce.size(), Eigen::Vector3d::Zero());
  p.Qe.assign(p.Qe.size(), Eigen::Vector3d::Zero());
  return p;
}

struct World {
  Model model{rrc7_parameters()};
  Model other{rrc7_parameters()};  // the same parameters, another model
  Model bare{no_endpoint_parameters()};
  Data data{model};
  Data foreign{other};
  Data bare_data{bare};
  State state = test::random_state(model, 7);
  Loads loads{model};
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(model.num_v());
  ControllerData cdata{model};
  ControllerData foreign_cdata{other};
  Eigen::VectorXd rates = Eigen::VectorXd::Ones(model.num_q());
};

World& world() {
  static World w;
  return w;
}

// every public algorithm that takes (model, data, state), called with valid other arguments
struct Algorithm {
  const char* name;
  std::function<void(const Model&, Data&, State&)> call;
};

std::vector<Algorithm> algorithms() {
  World& w = world();
  return {
      {"forward_kinematics",
       [](const Model& m, Data& d, State& s) { forward_kinematics(m, d, s); }},
      {"forward_velocities",
       [](const Model& m, Data& d, State& s) { forward_velocities(m, d, s); }},
      {"forward_accelerations",
       [&w](const Model& m, Data& d, State& s) { forward_accelerations(m, d, s, w.acc); }},
      {"endpoint_jacobian",
       [](const Model& m, Data& d, State& s) { endpoint_jacobian(m, d, s, 0); }},
      {"link_jacobian", [](const Model& m, Data& d, State& s) { link_jacobian(m, d, s, 7); }},
      {"inertia_matrix", [](const Model& m, Data& d, State& s) { inertia_matrix(m, d, s); }},
      {"inverse_dynamics",
       [&w](const Model& m, Data& d, State& s) { inverse_dynamics(m, d, s, w.acc); }},
      {"inverse_dynamics", [&w](const Model& m, Data& d,
                                State& s) { inverse_dynamics(m, d, s, w.acc, w.loads.wrench_E); }},
      {"forward_dynamics",
       [&w](const Model& m, Data& d, State& s) { forward_dynamics(m, d, s, w.loads); }},
      {"forward_dynamics_crba",
       [&w](const Model& m, Data& d, State& s) { forward_dynamics_crba(m, d, s, w.loads); }},
      {"generalized_jacobian",
       [](const Model& m, Data& d, State& s) { generalized_jacobian(m, d, s, 0); }},
      {"generalized_jacobian_drift",
       [](const Model& m, Data& d, State& s) {
         generalized_jacobian_drift(m, d, s, 0, Vector6d::Ones());
       }},
      {"momentum", [](const Model& m, Data& d, State& s) { momentum(m, d, s); }},
      {"reaction_inertia", [](const Model& m, Data& d, State& s) { reaction_inertia(m, d, s); }},
      {"reaction_null_space",
       [](const Model& m, Data& d, State& s) { reaction_null_space(m, d, s); }},
      {"rk4_step", [&w](const Model& m, Data& d, State& s) { rk4_step(m, d, s, w.loads, 1e-3); }},
      {"centroid_jacobian", [](const Model& m, Data& d, State& s) { centroid_jacobian(m, d, s); }},
      {"gravity_compensation",
       [](const Model& m, Data& d, State& s) { gravity_compensation(m, d, s); }},
      {"base_twist_from_momentum",
       [&w](const Model& m, Data& d, State& s) {
         base_twist_from_momentum(m, d, s, w.rates, Vector6d::Zero());
       }},
      {"rk4_kinematic_step",
       [&w](const Model& m, Data& d, State& s) {
         rk4_kinematic_step(m, d, s, w.rates, Vector6d::Zero(), 1e-3);
       }},
  };
}

// ---------------------------------------------------------------------------
// the table of throwing calls

enum class Throws { Input, Model };

struct ThrowCase {
  std::string label;
  std::function<void()> call;
  Throws type;
  std::vector<std::string> parts;  // substrings of the message
};

int g_bad_inputs = 0;  // distinct bad inputs asserted in this executable

void run_throw_cases(const std::vector<ThrowCase>& cases) {
  for (const ThrowCase& c : cases) {
    ++g_bad_inputs;
    try {
      c.call();
      ADD_FAILURE() << c.label << ": no exception";
    } catch (const InputError& e) {
      EXPECT_EQ(c.type, Throws::Input) << c.label << ": InputError " << e.what();
      EXPECT_TRUE(contains_all(e.what(), c.parts)) << c.label;
    } catch (const ModelError& e) {
      EXPECT_EQ(c.type, Throws::Model) << c.label << ": ModelError " << e.what();
      EXPECT_TRUE(contains_all(e.what(), c.parts)) << c.label;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.label << ": unexpected exception type: " << e.what();
    }
  }
}

// bit-for-bit equality of two states
bool same_bits(const State& a, const State& b) {
  const auto eq = [](const double* x, const double* y, Eigen::Index n) {
    return std::memcmp(x, y, static_cast<std::size_t>(n) * sizeof(double)) == 0;
  };
  return eq(a.p_WB.data(), b.p_WB.data(), 3) &&
         eq(a.q_WB.coeffs().data(), b.q_WB.coeffs().data(), 4) &&
         eq(a.v_WB.data(), b.v_WB.data(), 3) && eq(a.w_WB.data(), b.w_WB.data(), 3) &&
         a.q.size() == b.q.size() && a.qd.size() == b.qd.size() &&
         eq(a.q.data(), b.q.data(), a.q.size()) && eq(a.qd.data(), b.qd.data(), a.qd.size());
}

// ---------------------------------------------------------------------------
// API preconditions

TEST(AdversarialApi, DataOfAnotherModelIsRefusedByEveryAlgorithm) {
  World& w = world();
  std::vector<ThrowCase> cases;
  for (const Algorithm& a : algorithms())
    cases.push_back({std::string(a.name) + " with another model's Data",
                     [&w, a] { a.call(w.model, w.foreign, w.state); },
                     Throws::Input,
                     {std::string(a.name) + ": data was made for another model"}});
  run_throw_cases(cases);
  // a copy of a model is the same model: its Data fits
  const Model copy = w.model;
  EXPECT_EQ(copy.id(), w.model.id());
  EXPECT_NE(w.other.id(), w.model.id());
  EXPECT_NO_THROW(forward_kinematics(copy, w.data, w.state));
}

TEST(AdversarialApi, StatesOfTheWrongSizeAreRefusedByEveryAlgorithm) {
  World& w = world();
  std::vector<ThrowCase> cases;
  for (const Algorithm& a : algorithms()) {
    cases.push_back({std::string(a.name) + " with a default State",
                     [&w, a] {
                       State s;
                       a.call(w.model, w.data, s);
                     },
                     Throws::Input,
                     {std::string(a.name) + ": state.q has 0 entries, model has 7 joints"}});
    cases.push_back({std::string(a.name) + " with a State missing qd",
                     [&w, a] {
                       State s = w.state;
                       s.qd.resize(0);
                       a.call(w.model, w.data, s);
                     },
                     Throws::Input,
                     {std::string(a.name) + ": state.qd has 0 entries, model has 7 joints"}});
  }
  cases.push_back({"inertia_matrix with qd of 6",
                   [&w] {
                     State s = w.state;
                     s.qd.resize(6);
                     inertia_matrix(w.model, w.data, s);
                   },
                   Throws::Input,
                   {"inertia_matrix: state.qd has 6 entries, model has 7 joints"}});
  cases.push_back({"forward_dynamics with q of 8",
                   [&w] {
                     State s = w.state;
                     s.q = Eigen::VectorXd::Zero(8);
                     forward_dynamics(w.model, w.data, s, w.loads);
                   },
                   Throws::Input,
                   {"forward_dynamics: state.q has 8 entries, model has 7 joints"}});
  run_throw_cases(cases);
}

TEST(AdversarialApi, SizesIndicesAndOutArgumentsAreChecked) {
  World& w = world();
  const int big = INT_MAX;
  Loads tau_only;
  tau_only.tau = Eigen::VectorXd::Zero(7);
  Loads short_tau(w.model);
  short_tau.tau.resize(6);
  const Model fixed = [] {
    LinkParameters p = rrc7_parameters();
    p.base = BaseType::Fixed;
    return Model(p);
  }();
  std::vector<ThrowCase> cases = {
      {"forward_accelerations acc of num_q",
       [&] { forward_accelerations(w.model, w.data, w.state, Eigen::VectorXd::Zero(7)); },
       Throws::Input,
       {"forward_accelerations: acc has 7 entries, model has 13 generalized velocities"}},
      {"forward_accelerations acc empty",
       [&] { forward_accelerations(w.model, w.data, w.state, Eigen::VectorXd()); },
       Throws::Input,
       {"acc has 0 entries"}},
      {"inverse_dynamics acc of 14",
       [&] { inverse_dynamics(w.model, w.data, w.state, Eigen::VectorXd::Zero(14)); },
       Throws::Input,
       {"inverse_dynamics: acc has 14 entries, model has 13 generalized velocities"}},
      {"inverse_dynamics fixed base acc of 13",
       [&] {
         Data d(fixed);
         inverse_dynamics(fixed, d, State(fixed), Eigen::VectorXd::Zero(13));
       },
       Throws::Input,
       {"acc has 13 entries, model has 7 generalized velocities"}},
      {"inverse_dynamics wrench_E with 2 columns",
       [&] { inverse_dynamics(w.model, w.data, w.state, w.acc, Matrix6Xd::Zero(6, 2)); },
       Throws::Input,
       {"inverse_dynamics: wrench_E has 2 columns, model has 1 end point"}},
      {"forward_dynamics default Loads",
       [&] { forward_dynamics(w.model, w.data, w.state, Loads()); },
       Throws::Input,
       {"forward_dynamics: loads.tau has 0 entries, model has 7 joints"}},
      {"forward_dynamics_crba default Loads",
       [&] { forward_dynamics_crba(w.model, w.data, w.state, Loads()); },
       Throws::Input,
       {"forward_dynamics_crba: loads.tau has 0 entries"}},
      {"rk4_step default Loads",
       [&] {
         State s = w.state;
         rk4_step(w.model, w.data, s, Loads(), 1e-3);
       },
       Throws::Input,
       {"rk4_step: loads.tau has 0 entries"}},
      {"forward_dynamics Loads without wrench_E",
       [&] { forward_dynamics(w.model, w.data, w.state, tau_only); },
       Throws::Input,
       {"forward_dynamics: loads.wrench_E has 0 columns, model has 1 end point"}},
      {"forward_dynamics loads.tau of 6",
       [&] { forward_dynamics(w.model, w.data, w.state, short_tau); },
       Throws::Input,
       {"loads.tau has 6 entries, model has 7 joints"}},
      {"generalized_jacobian end point 3",
       [&] { generalized_jacobian(w.model, w.data, w.state, 3); },
       Throws::Input,
       {"generalized_jacobian: end point 3 out of range (model has 1 end point)"}},
      {"generalized_jacobian end point -1",
       [&] { generalized_jacobian(w.model, w.data, w.state, -1); },
       Throws::Input,
       {"end point -1 out of range"}},
      {"generalized_jacobian end point n_e",
       [&] { generalized_jacobian(w.model, w.data, w.state, 1); },
       Throws::Input,
       {"end point 1 out of range"}},
      {"generalized_jacobian end point INT_MAX",
       [&] { generalized_jacobian(w.model, w.data, w.state, big); },
       Throws::Input,
       {"end point 2147483647 out of range"}},
      {"generalized_jacobian_drift end point -1",
       [&] { generalized_jacobian_drift(w.model, w.data, w.state, -1, Vector6d::Zero()); },
       Throws::Input,
       {"generalized_jacobian_drift: end point -1 out of range"}},
      {"generalized_jacobian_drift end point INT_MAX",
       [&] { generalized_jacobian_drift(w.model, w.data, w.state, big, Vector6d::Zero()); },
       Throws::Input,
       {"end point 2147483647"}},
      {"endpoint_jacobian end point -1",
       [&] { endpoint_jacobian(w.model, w.data, w.state, -1); },
       Throws::Input,
       {"endpoint_jacobian: end point -1 out of range (model has 1 end point)"}},
      {"endpoint_jacobian end point n_e",
       [&] { endpoint_jacobian(w.model, w.data, w.state, 1); },
       Throws::Input,
       {"end point 1 out of range"}},
      {"endpoint_jacobian end point INT_MAX",
       [&] { endpoint_jacobian(w.model, w.data, w.state, big); },
       Throws::Input,
       {"end point 2147483647 out of range"}},
      {"generalized_jacobian on a model without end points",
       [&] { generalized_jacobian(w.bare, w.bare_data, State(w.bare), 0); },
       Throws::Input,
       {"generalized_jacobian: end point 0 out of range (model has no end points)"}},
      {"endpoint_jacobian on a model without end points",
       [&] { endpoint_jacobian(w.bare, w.bare_data, State(w.bare), 0); },
       Throws::Input,
       {"model has no end points"}},
      {"inverse_dynamics wrench_E on a model without end points",
       [&] { inverse_dynamics(w.bare, w.bare_data, State(w.bare), w.acc, Matrix6Xd::Zero(6, 1)); },
       Throws::Input,
       {"wrench_E has 1 column, model has no end points"}},
      {"link_jacobian link 0",
       [&] { link_jacobian(w.model, w.data, w.state, 0); },
       Throws::Input,
       {"link_jacobian: link 0 out of range (model has links 1..7)"}},
      {"link_jacobian link 8",
       [&] { link_jacobian(w.model, w.data, w.state, 8); },
       Throws::Input,
       {"link 8 out of range"}},
      {"link_jacobian link -1",
       [&] { link_jacobian(w.model, w.data, w.state, -1); },
       Throws::Input,
       {"link -1 out of range"}},
      {"link_jacobian link INT_MAX",
       [&] { link_jacobian(w.model, w.data, w.state, big); },
       Throws::Input,
       {"link 2147483647 out of range"}},
      {"generalized_velocity u of 7",
       [&] {
         Eigen::VectorXd u(7);
         w.state.generalized_velocity(w.model, u);
       },
       Throws::Input,
       {"State::generalized_velocity: u has 7 entries, model has 13 generalized velocities"}},
      {"JacobianSvd::compute of a 6 x 6 J",
       [&] {
         JacobianSvd svd(7);
         svd.compute(Matrix6Xd::Identity(6, 6));
       },
       Throws::Input,
       {"JacobianSvd::compute: J has 6 columns, model has 7 joints"}},
      {"adjugate_product out of 6",
       [&] {
         JacobianSvd svd(7);
         Eigen::VectorXd out(6);
         adjugate_product(svd, Vector6d::Ones(), 0.0, out);
       },
       Throws::Input,
       {"adjugate_product: out has 6 entries"}},
  };
  run_throw_cases(cases);
}

// ---------------------------------------------------------------------------
// integrator

TEST(AdversarialApi, Rk4RefusesBadTimeSteps) {
  World& w = world();
  std::vector<ThrowCase> cases;
  for (const double dt : {kNaN, 0.0, -0.0, -1e-3, kInf, -kInf}) {
    cases.push_back({"rk4_step dt = " + std::to_string(dt),
                     [&w, dt] {
                       State s = w.state;
                       const State before = s;
                       try {
                         rk4_step(w.model, w.data, s, w.loads, dt);
                       } catch (...) {
                         EXPECT_TRUE(same_bits(s, before)) << "dt = " << dt;
                         throw;
                       }
                     },
                     Throws::Input,
                     {"rk4_step: dt = ", "must be finite and positive"}});
  }
  cases.push_back({"rk4_step on data.rk_state",
                   [&w] {
                     Data d(w.model);
                     d.rk_state = w.state;
                     rk4_step(w.model, d, d.rk_state, w.loads, 1e-3);
                   },
                   Throws::Input,
                   {"rk4_step: state is data.rk_state"}});
  run_throw_cases(cases);
}

TEST(AdversarialApi, Rk4StepThatLeavesTheFiniteNumbersLeavesTheStateAsItWas) {
  // dt = 0.5 s on rrc7: the explicit step diverges within a few steps
  World& w = world();
  State s = test::random_state(w.model, 3, 1.0);
  Data d(w.model);
  int steps = 0;
  bool thrown = false;
  for (; steps < 1000 && !thrown; ++steps) {
    const State before = s;
    try {
      rk4_step(w.model, d, s, w.loads, 0.5);
      ASSERT_TRUE(s.q.allFinite() && s.qd.allFinite() && s.v_WB.allFinite() && s.w_WB.allFinite() &&
                  s.p_WB.allFinite() && s.q_WB.coeffs().allFinite())
          << "a non-finite state was returned at step " << steps;
    } catch (const InputError& e) {
      thrown = true;
      EXPECT_TRUE(
          contains_all(e.what(), {"rk4_step", "dt = 0.5 s", "not finite", "state left unchanged"}));
      EXPECT_TRUE(same_bits(s, before)) << "state changed by the refused step";
    }
  }
  ++g_bad_inputs;
  EXPECT_TRUE(thrown) << "rrc7 with dt = 0.5 s stayed finite for " << steps << " steps";
}

TEST(AdversarialApi, KinematicStepAndBaseTwistRefuseBadArguments) {
  World& w = world();
  const Model fixed = [] {
    LinkParameters p = rrc7_parameters();
    p.base = BaseType::Fixed;
    return Model(p);
  }();
  // each call on a copy of the state, which a refused step must leave as it was
  const auto kinematic = [&w](const Model& m, const Eigen::VectorXd& qd, const Vector6d& PL,
                              double dt) {
    return [&w, &m, qd, PL, dt] {
      Data d(m);
      State s = m.free_base() ? w.state : test::random_state(m, 7);
      const State before = s;
      try {
        rk4_kinematic_step(m, d, s, qd, PL, dt);
      } catch (...) {
        EXPECT_TRUE(same_bits(s, before));
        throw;
      }
    };
  };
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(7);
  Eigen::VectorXd nan_rate = ones, inf_rate = ones;
  nan_rate(3) = kNaN;
  inf_rate(6) = -kInf;
  Vector6d nan_PL = Vector6d::Zero();
  nan_PL(5) = kNaN;
  std::vector<ThrowCase> cases;
  for (const double dt : {kNaN, 0.0, -0.0, -1e-3, kInf, -kInf})
    cases.push_back({"rk4_kinematic_step dt = " + std::to_string(dt),
                     kinematic(w.model, ones, Vector6d::Zero(), dt),
                     Throws::Input,
                     {"rk4_kinematic_step: dt = ", "must be finite and positive"}});
  cases.push_back({"rk4_kinematic_step qd of 6",
                   kinematic(w.model, Eigen::VectorXd::Ones(6), Vector6d::Zero(), 1e-3),
                   Throws::Input,
                   {"rk4_kinematic_step: qd has 6 entries, model has 7 joints"}});
  cases.push_back({"rk4_kinematic_step qd empty",
                   kinematic(w.model, Eigen::VectorXd(), Vector6d::Zero(), 1e-3),
                   Throws::Input,
                   {"rk4_kinematic_step: qd has 0 entries"}});
  cases.push_back({"rk4_kinematic_step qd NaN",
                   kinematic(w.model, nan_rate, Vector6d::Zero(), 1e-3),
                   Throws::Input,
                   {"rk4_kinematic_step: qd has a NaN or infinite entry"}});
  cases.push_back({"rk4_kinematic_step qd -inf",
                   kinematic(w.model, inf_rate, Vector6d::Zero(), 1e-3),
                   Throws::Input,
                   {"rk4_kinematic_step: qd has a NaN or infinite entry"}});
  cases.push_back({"rk4_kinematic_step PL NaN",
                   kinematic(w.model, ones, nan_PL, 1e-3),
                   Throws::Input,
                   {"rk4_kinematic_step: PL has a NaN or infinite entry"}});
  cases.push_back({"rk4_kinematic_step fixed base with momentum",
                   kinematic(fixed, ones, Vector6d::Unit(0), 1e-3),
                   Throws::Input,
                   {"rk4_kinematic_step: PL is not zero", "fixed base has no conserved momentum"}});
  cases.push_back({"rk4_kinematic_step on data.rk_state",
                   [&w, ones] {
                     Data d(w.model);
                     d.rk_state = w.state;
                     rk4_kinematic_step(w.model, d, d.rk_state, ones, Vector6d::Zero(), 1e-3);
                   },
                   Throws::Input,
                   {"rk4_kinematic_step: state is data.rk_state or data.rk_base"}});
  cases.push_back({"rk4_kinematic_step on data.rk_base",
                   [&w, ones] {
                     Data d(w.model);
                     d.rk_base = w.state;
                     rk4_kinematic_step(w.model, d, d.rk_base, ones, Vector6d::Zero(), 1e-3);
                   },
                   Throws::Input,
                   {"rk4_kinematic_step: state is data.rk_state or data.rk_base"}});
  cases.push_back(
      {"rk4_kinematic_step with a NaN joint angle",
       [&w, ones] {
         Data d(w.model);
         State s = w.state;
         s.q(2) = kNaN;
         const State before = s;
         try {
           rk4_kinematic_step(w.model, d, s, ones, Vector6d::Zero(), 1e-3);
         } catch (...) {
           EXPECT_TRUE(same_bits(s, before));
           throw;
         }
       },
       Throws::Input,
       {"rk4_kinematic_step: the step of dt = 0.001 s", "not finite", "state left unchanged"}});
  cases.push_back(
      {"rk4_kinematic_step with rates that overflow",
       kinematic(w.model, Eigen::VectorXd::Constant(7, 1e306), Vector6d::Zero(), 1e3),
       Throws::Input,
       {"rk4_kinematic_step: the step of dt = 1000 s", "not finite", "state left unchanged"}});
  cases.push_back({"base_twist_from_momentum qd of 8",
                   [&w] {
                     base_twist_from_momentum(w.model, w.data, w.state, Eigen::VectorXd::Ones(8),
                                              Vector6d::Zero());
                   },
                   Throws::Input,
                   {"base_twist_from_momentum: qd has 8 entries, model has 7 joints"}});
  cases.push_back(
      {"base_twist_from_momentum fixed base with momentum",
       [&fixed, ones] {
         Data d(fixed);
         base_twist_from_momentum(fixed, d, State(fixed), ones, Vector6d::Unit(3));
       },
       Throws::Input,
       {"base_twist_from_momentum: PL is not zero", "fixed base has no conserved momentum"}});
  run_throw_cases(cases);
  // the valid edge next to them: a fixed base with zero momentum moves its joints only
  Data d(fixed);
  State s = test::random_state(fixed, 8);
  EXPECT_NO_THROW(rk4_kinematic_step(fixed, d, s, ones, Vector6d::Zero(), 1e-3));
  EXPECT_TRUE(s.v_WB.isZero(0.0) && s.w_WB.isZero(0.0));
}

// ---------------------------------------------------------------------------
// controllers

const ControlLaw kLaws[] = {ControlLaw::Pseudoinverse, ControlLaw::NullSpace,
                            ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace,
                            ControlLaw::DampedLeastSquares};

Command unit_command(double l = 0.1) {
  Command c;
  c.S << 0.0, 0.6, 0.8, 0.0, 0.0, 0.0;
  c.l = l;
  return c;
}

// qd preset to ones: a non-Ok status must come with zero rates
ControlStatus call_joint_rates(const Model& m, Data& d, ControllerData& cd, const State& s,
                               const Command& c, const ControllerOptions& o, Eigen::VectorXd& qd) {
  qd.setOnes();
  return joint_rates(m, d, cd, s, c, o, qd);
}

TEST(AdversarialApi, ControllerArgumentsThatDoNotFitTheModelGiveBadArgument) {
  World& w = world();
  struct Case {
    std::string label;
    std::function<ControlStatus(Eigen::VectorXd&)> call;
  };
  ControllerOptions ok;
  const Command c = unit_command();
  std::vector<Case> cases;
  for (const ControlLaw law : kLaws) {
    ControllerOptions o = ok;
    o.law = law;
    const std::string name = " (law " + std::to_string(static_cast<int>(law)) + ")";
    cases.push_back({"foreign Data" + name, [&w, o, c](Eigen::VectorXd& qd) {
                       return call_joint_rates(w.model, w.foreign, w.cdata, w.state, c, o, qd);
                     }});
    cases.push_back({"foreign ControllerData" + name, [&w, o, c](Eigen::VectorXd& qd) {
                       return call_joint_rates(w.model, w.data, w.foreign_cdata, w.state, c, o, qd);
                     }});
    for (const int k : {-1, 1, 3, INT_MAX}) {
      ControllerOptions e = o;
      e.endpoint = k;
      cases.push_back({"end point " + std::to_string(k) + name, [&w, e, c](Eigen::VectorXd& qd) {
                         return call_joint_rates(w.model, w.data, w.cdata, w.state, c, e, qd);
                       }});
    }
  }
  cases.push_back({"model without end points", [&w, ok, c](Eigen::VectorXd& qd) {
                     ControllerData cd(w.bare);
                     return call_joint_rates(w.bare, w.bare_data, cd, State(w.bare), c, ok, qd);
                   }});
  cases.push_back({"state.qd missing", [&w, ok, c](Eigen::VectorXd& qd) {
                     State s = w.state;
                     s.qd.resize(0);
                     return call_joint_rates(w.model, w.data, w.cdata, s, c, ok, qd);
                   }});
  cases.push_back({"default State", [&w, ok, c](Eigen::VectorXd& qd) {
                     return call_joint_rates(w.model, w.data, w.cdata, State(), c, ok, qd);
                   }});
  cases.push_back({"from_jacobian with foreign Data", [&w, ok, c](Eigen::VectorXd& qd) {
                     qd.setOnes();
                     return joint_rates_from_jacobian(w.model, w.foreign, w.cdata, c, ok, qd);
                   }});
  cases.push_back({"from_jacobian with end point 1", [&w, ok, c](Eigen::VectorXd& qd) {
                     ControllerOptions e = ok;
                     e.endpoint = 1;
                     qd.setOnes();
                     return joint_rates_from_jacobian(w.model, w.data, w.cdata, c, e, qd);
                   }});
  for (const Case& k : cases) {
    ++g_bad_inputs;
    Eigen::VectorXd qd(w.model.num_q());
    const ControlStatus st = k.call(qd);
    EXPECT_EQ(st.code, ControlCode::BadArgument) << k.label;
    EXPECT_TRUE(qd.isZero(0.0)) << k.label;
  }
  // rates of the wrong size: the status, and the vector left alone (nothing written)
  ++g_bad_inputs;
  Eigen::VectorXd short_qd = Eigen::VectorXd::Ones(6);
  EXPECT_EQ(joint_rates(w.model, w.data, w.cdata, w.state, c, ok, short_qd).code,
            ControlCode::BadArgument);
  EXPECT_TRUE(short_qd.isOnes(0.0));
}

TEST(AdversarialApi, EveryBadControllerOptionOfEveryLawGivesBadOptions) {
  World& w = world();
  struct Field {
    const char* name;
    double ControllerOptions::*member;
    std::vector<double> bad;
  };
  const std::vector<Field> fields = {
      {"epsilon", &ControllerOptions::epsilon, {kNaN, kInf, -kInf, -1.0, 0.0, 1e-320}},
      {"d_ref", &ControllerOptions::d_ref, {kNaN, kInf, -kInf, 1e-320, -1e-320}},
      {"max_joint_rate", &ControllerOptions::max_joint_rate, {kNaN, -kInf, -1.0, 0.0, 1e-320}},
      {"dls_sigma_threshold",
       &ControllerOptions::dls_sigma_threshold,
       {kNaN, kInf, -1.0, 0.0, 1e-320}},
      {"dls_lambda_max", &ControllerOptions::dls_lambda_max, {kNaN, kInf, -1.0, 0.0, 1e-320}},
  };
  int tried = 0;
  for (const Field& f : fields) {
    for (const double v : f.bad) {
      ++g_bad_inputs;  // one bad value, tried on every law
      for (const ControlLaw law : kLaws) {
        ControllerOptions o;
        o.law = law;
        o.*f.member = v;
        const std::string label = std::string(f.name) + " = " + std::to_string(v) + ", law " +
                                  std::to_string(static_cast<int>(law));
        EXPECT_TRUE(contains_all(check_controller_options(o),
                                 {std::string("controller.") + f.name + " = ", "must be"}))
            << label << ": " << check_controller_options(o);
        Eigen::VectorXd qd(w.model.num_q());
        const ControlStatus st =
            call_joint_rates(w.model, w.data, w.cdata, w.state, unit_command(), o, qd);
        EXPECT_EQ(st.code, ControlCode::BadOptions) << label;
        EXPECT_TRUE(qd.isZero(0.0)) << label;
        ++tried;
      }
    }
  }
  EXPECT_EQ(tried, 26 * 5);
  // enums out of range
  for (int k = 0; k < 3; ++k) {
    ++g_bad_inputs;
    ControllerOptions o;
    if (k == 0) o.law = static_cast<ControlLaw>(99);
    if (k == 1) o.sigma_rule = static_cast<SigmaRule>(7);
    if (k == 2) o.null_vector = static_cast<NullVectorRule>(-1);
    EXPECT_FALSE(check_controller_options(o).empty()) << k;
    Eigen::VectorXd qd(w.model.num_q());
    EXPECT_EQ(call_joint_rates(w.model, w.data, w.cdata, w.state, unit_command(), o, qd).code,
              ControlCode::BadOptions);
    EXPECT_TRUE(qd.isZero(0.0));
  }
  // the valid edges: defaults, d_ref = 0 and DBL_MIN, epsilon = DBL_MIN
  ControllerOptions edge;
  EXPECT_EQ(check_controller_options(edge), "");
  edge.d_ref = DBL_MIN;
  edge.epsilon = DBL_MIN;
  EXPECT_EQ(check_controller_options(edge), "");
  for (const ControlLaw law : kLaws) {
    edge.law = law;
    Eigen::VectorXd qd(w.model.num_q());
    const ControlStatus st =
        call_joint_rates(w.model, w.data, w.cdata, w.state, unit_command(), edge, qd);
    EXPECT_TRUE(qd.allFinite());
    EXPECT_TRUE(st.ok() || qd.isZero(0.0));
  }
}

TEST(AdversarialApi, OverflowingCommandsGiveFiniteRatesOrAStatus) {
  World& w = world();
  for (const ControlLaw law : kLaws) {
    for (const double l : {1e308, DBL_MAX, 1e300}) {
      ControllerOptions o;
      o.law = law;
      Eigen::VectorXd qd(w.model.num_q());
      const ControlStatus st =
          call_joint_rates(w.model, w.data, w.cdata, w.state, unit_command(l), o, qd);
      EXPECT_TRUE(qd.allFinite()) << "law " << static_cast<int>(law) << " l = " << l;
      EXPECT_TRUE(st.ok() || qd.isZero(0.0));
    }
    // d_ref at the smallest normal double: rates scaled by 1 / d_ref overflow
    ControllerOptions tiny;
    tiny.law = law;
    tiny.d_ref = DBL_MIN;
    Eigen::VectorXd qd(w.model.num_q());
    const ControlStatus st =
        call_joint_rates(w.model, w.data, w.cdata, w.state, unit_command(1.0), tiny, qd);
    EXPECT_TRUE(qd.allFinite());
    EXPECT_TRUE(st.ok() || qd.isZero(0.0));
  }
  g_bad_inputs += 2;
  // l = 1e308 overflows the pseudoinverse's rates: NonFiniteRates and zero rates
  ControllerOptions sc;
  sc.law = ControlLaw::Pseudoinverse;
  Eigen::VectorXd qd(w.model.num_q());
  const ControlStatus st =
      call_joint_rates(w.model, w.data, w.cdata, w.state, unit_command(1e308), sc, qd);
  EXPECT_EQ(st.code, ControlCode::NonFiniteRates);
  EXPECT_TRUE(qd.isZero(0.0));
  // a screw scaled by 1e-160 (its norm underflows to 0 when squared) is not a unit screw
  for (const ControlLaw law : kLaws) {
    Command c = unit_command();
    c.S *= 1e-160;
    ControllerOptions o;
    o.law = law;
    const ControlStatus s2 = call_joint_rates(w.model, w.data, w.cdata, w.state, c, o, qd);
    EXPECT_EQ(s2.code, ControlCode::BadCommand);
    EXPECT_TRUE(qd.isZero(0.0));
  }
  ++g_bad_inputs;
}

// ---------------------------------------------------------------------------
// teleoperation

TEST(AdversarialApi, TeleopSimulationRefusesEveryInvalidOption) {
  World& w = world();
  const State initial(w.model);
  std::vector<ThrowCase> cases;
  const auto add = [&](const std::string& label, std::function<void(TeleopOptions&)> set,
                       std::vector<std::string> parts) {
    cases.push_back({label,
                     [&w, &initial, set] {
                       TeleopOptions o;
                       o.command = unit_command();
                       set(o);
                       TeleopSimulation sim(w.model, o, initial);
                     },
                     Throws::Input, parts});
  };
  for (const double v : {kNaN, 0.0, -1e-3, kInf, 1e-320})
    add("dt = " + std::to_string(v), [v](TeleopOptions& o) { o.dt = v; },
        {"teleop: dt = ", "must be finite and positive"});
  for (const double v : {kNaN, 0.0, -1.0, kInf})
    add("min_dt = " + std::to_string(v), [v](TeleopOptions& o) { o.min_dt = v; },
        {"teleop: min_dt = "});
  for (const double v : {kNaN, -1.0, kInf})
    add("t_max = " + std::to_string(v), [v](TeleopOptions& o) { o.t_max = v; },
        {"teleop: t_max = "});
  for (const double v : {kNaN, -1.0, kInf, 1e-320})
    add("max_joint_step = " + std::to_string(v), [v](TeleopOptions& o) { o.max_joint_step = v; },
        {"teleop: max_joint_step = "});
  for (const double v : {kNaN, 0.0, -1.0})
    add("blowup_joint_speed = " + std::to_string(v),
        [v](TeleopOptions& o) { o.blowup_joint_speed = v; }, {"teleop: blowup_joint_speed = "});
  for (const double v : {kNaN, 0.0, -1.0})
    add("max_travel = " + std::to_string(v), [v](TeleopOptions& o) { o.max_travel = v; },
        {"teleop: max_travel = "});
  for (const double v : {kNaN, 0.0, -200.0, kInf})
    add("servo_gain = " + std::to_string(v), [v](TeleopOptions& o) { o.servo_gain = v; },
        {"teleop: servo_gain = "});
  for (const int v : {0, -1, INT_MIN})
    add("record_every = " + std::to_string(v), [v](TeleopOptions& o) { o.record_every = v; },
        {"teleop: record_every = "});
  add("mode out of range", [](TeleopOptions& o) { o.mode = static_cast<TeleopMode>(5); },
      {"teleop: mode = "});
  add("momentum NaN", [](TeleopOptions& o) { o.momentum(2) = kNaN; }, {"teleop: momentum"});
  add("command S zero with l > 0", [](TeleopOptions& o) { o.command.S.setZero(); },
      {"teleop: command.S"});
  add("command S NaN", [](TeleopOptions& o) { o.command.S(0) = kNaN; }, {"teleop: command.S"});
  add("command S 1e-160", [](TeleopOptions& o) { o.command.S *= 1e-160; }, {"teleop: command.S"});
  for (const double v : {-1.0, kNaN, kInf})
    add("command l = " + std::to_string(v), [v](TeleopOptions& o) { o.command.l = v; },
        {"teleop: command.l = "});
  add("controller epsilon 0", [](TeleopOptions& o) { o.controller.epsilon = 0.0; },
      {"teleop: controller.epsilon = 0"});
  add("controller d_ref 1e-320", [](TeleopOptions& o) { o.controller.d_ref = 1e-320; },
      {"teleop: controller.d_ref = "});
  add("controller DLS lambda NaN", [](TeleopOptions& o) { o.controller.dls_lambda_max = kNaN; },
      {"teleop: controller.dls_lambda_max = nan"});
  for (const int k : {-1, 1, 3, INT_MAX})
    add("end point " + std::to_string(k), [k](TeleopOptions& o) { o.controller.endpoint = k; },
        {"teleop: end point " + std::to_string(k) + " does not exist (model has 1)"});
  cases.push_back({"teleop on a model without end points",
                   [&w] {
                     TeleopOptions o;
                     o.command = unit_command();
                     TeleopSimulation sim(w.bare, o, State(w.bare));
                   },
                   Throws::Input,
                   {"teleop: end point 0 does not exist (model has 0)"}});
  cases.push_back({"teleop with a state missing qd",
                   [&w] {
                     TeleopOptions o;
                     o.command = unit_command();
                     State s(w.model);
                     s.qd.resize(0);
                     TeleopSimulation sim(w.model, o, s);
                   },
                   Throws::Input,
                   {"teleop: state.qd has size 0"}});
  run_throw_cases(cases);
  // check_teleop_options alone: the defaults with a unit command are valid
  TeleopOptions good;
  good.command = unit_command();
  EXPECT_EQ(check_teleop_options(good), "");
}

bool finite_sample(const TeleopSample& s) {
  return std::isfinite(s.t) && s.q.allFinite() && s.qd.allFinite() && s.p_WE.allFinite() &&
         std::isfinite(s.base_angle) && std::isfinite(s.det_JJt) && std::isfinite(s.sigma_min) &&
         !std::isinf(s.cTc) && std::isfinite(s.orientation_error) &&
         std::isfinite(s.coupling_momentum) && std::isfinite(s.travel) &&
         std::isfinite(s.path_deviation) && std::isfinite(s.momentum_error) && s.w_WB.allFinite();
}

TEST(AdversarialApi, TeleopNeverProducesANonFiniteSample) {
  World& w = world();
  // dynamic mode, dt = 0.5 s, no blow-up limit: the servo diverges until the numbers overflow
  TeleopOptions o;
  o.command = unit_command();
  o.mode = TeleopMode::Dynamic;
  o.dt = 0.5;
  o.t_max = 1e6;
  o.blowup_joint_speed = kInf;
  State initial(w.model);
  initial.q = rrc7_q_init1();
  const TeleopResult r = run_teleop(w.model, o, initial);
  ++g_bad_inputs;
  EXPECT_EQ(r.reason, StopReason::NonFinite);
  EXPECT_STREQ(to_string(r.reason), "non_finite");
  for (const TeleopSample& s : r.samples) EXPECT_TRUE(finite_sample(s)) << "t = " << s.t;
  // the last sample is the last finite step, recorded once
  ASSERT_GE(r.samples.size(), 2u);
  EXPECT_LT(r.samples[r.samples.size() - 2].t, r.samples.back().t);
  EXPECT_NEAR(r.samples.back().t, 0.5 * r.steps, 1e-9);
  // and the simulation stays stopped
  TeleopSimulation sim(w.model, o, initial);
  StopReason reason = StopReason::None;
  for (int k = 0; k < 10000 && reason == StopReason::None; ++k) reason = sim.step();
  EXPECT_EQ(reason, StopReason::NonFinite);
  const State kept = sim.state();
  EXPECT_EQ(sim.step(), StopReason::NonFinite);
  EXPECT_TRUE(same_bits(sim.state(), kept));
  EXPECT_TRUE(finite_sample(sim.sample()));

  // kinematic mode, l = 1e308 or 1e150: rates or diagnostics overflow. Either the constructor
  // refuses the initial instant (InputError), or the run stops with a status; never a
  // non-finite sample
  for (const double l : {1e308, 1e150}) {
    for (const ControlLaw law : kLaws) {
      TeleopOptions k;
      k.command = unit_command(l);
      k.controller.law = law;
      k.blowup_joint_speed = kInf;
      k.t_max = 0.01;
      try {
        const TeleopResult rk = run_teleop(w.model, k, initial);
        EXPECT_NE(rk.reason, StopReason::None);
        for (const TeleopSample& s : rk.samples)
          EXPECT_TRUE(finite_sample(s)) << "law " << static_cast<int>(law) << ", l = " << l;
      } catch (const InputError& e) {
        EXPECT_TRUE(contains_all(e.what(), {"teleop: the initial state", "not finite"}));
      }
    }
  }
  ++g_bad_inputs;
}

// ---------------------------------------------------------------------------
// numbers and names in the model

LinkParameters two_links() {
  LinkParameters p;
  p.m0 = 10.0;
  p.inertia0 = Eigen::Matrix3d::Identity();
  p.BB = {0, 1};
  p.J_type = "RR";
  p.SE = {0, 1};
  p.m = {1.0, 1.0};
  p.inertia = {0.1 * Eigen::Matrix3d::Identity(), 0.1 * Eigen::Matrix3d::Identity()};
  p.c0 = {Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d::Zero()};
  p.ce = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0, 0)};
  p.Qi = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  p.Qe = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  p.cc[{1, 1}] = Eigen::Vector3d(-0.5, 0, 0);
  p.cc[{1, 2}] = Eigen::Vector3d(0.5, 0, 0);
  p.cc[{2, 2}] = Eigen::Vector3d(-0.5, 0, 0);
  return p;
}

TEST(AdversarialApi, ModelRefusesDerivedConstantsThatOverflow) {
  std::vector<ThrowCase> cases;
  const auto add = [&](const std::string& label, std::function<void(LinkParameters&)> set,
                       std::vector<std::string> parts) {
    cases.push_back({label,
                     [set] {
                       LinkParameters p = two_links();
                       set(p);
                       const Model m(p);
                     },
                     Throws::Model, parts});
  };
  add("m = 1e308 twice",
      [](LinkParameters& p) {
        p.m = {1e308, 1e308};
      },
      {"model: total mass m0 + sum m_i is not finite"});
  add("m0 = 1.7e308 and m = 1e308",
      [](LinkParameters& p) {
        p.m0 = 1.7e308, p.m = {1e308, 1.0};
      },
      {"total mass", "not finite"});
  add("m = 1e308 at 0.5 m from its joint: composite overflows",
      [](LinkParameters& p) {
        p.m = {1e308, 1.0};
        p.inertia[0] = 1.7e308 * Eigen::Matrix3d::Identity();
      },
      {"link 1: ", "not finite"});
  add("inertia near overflow and a mass far out",
      [](LinkParameters& p) {
        p.inertia[1] = 1.5e308 * Eigen::Matrix3d::Identity();
        p.m[1] = 1e300;
        p.cc[{2, 2}] = Eigen::Vector3d(-1e5, 0, 0);
      },
      {"link 2: ", "not finite"});
  add("joint offsets that overflow their difference",
      [](LinkParameters& p) {
        p.J_type = "PR";  // a prismatic link 1: no moment about its axis to overflow first
        p.cc[{1, 2}] = Eigen::Vector3d(0, 0, 1e308);
        p.cc[{1, 1}] = Eigen::Vector3d(0, 0, -1e308);
      },
      {"link 2: the offset from the parent's joint to this joint", "not finite"});
  add("base inertia near overflow with children far out",
      [](LinkParameters& p) {
        p.inertia0 = 1.7e308 * Eigen::Matrix3d::Identity();
        p.c0[0] = Eigen::Vector3d(0, 0, 1e10);
        p.m = {1e300, 1.0};
      },
      {"base: the composite inertia constants", "not finite"});
  run_throw_cases(cases);
  // large but finite: still a model (every body to scale); two 1e300 kg point masses on a
  // 10 kg base make HH singular to rounding, which the mass-distribution rule refuses
  LinkParameters big = two_links();
  big.m0 = 1e300;
  big.inertia0 = 1e299 * Eigen::Matrix3d::Identity();
  big.m = {1e300, 1e300};
  big.inertia = {1e299 * Eigen::Matrix3d::Identity(), 1e299 * Eigen::Matrix3d::Identity()};
  EXPECT_NO_THROW(Model{big});
  LinkParameters lopsided = two_links();
  lopsided.m = {1e300, 1e300};
  EXPECT_TRUE(test::contains_all(test::model_error(lopsided),
                                 {"base: ", "the mass matrix would be singular"}));
}

TEST(AdversarialApi, ModelRefusesBadNames) {
  std::vector<ThrowCase> cases;
  const auto add = [&](const std::string& label, std::vector<std::string> links, std::string base,
                       std::vector<std::string> parts) {
    cases.push_back({label,
                     [links, base] {
                       LinkParameters p = two_links();
                       p.link_names = links;
                       p.base_name = base;
                       const Model m(p);
                     },
                     Throws::Model, parts});
  };
  add("empty link name", {"a", ""}, "", {"link 2: name is empty"});
  add("duplicate link names", {"arm", "arm"}, "",
      {"link 2: name \"arm\" is also the name of link 1"});
  add("link named like the default base", {"base", "b"}, "",
      {"link 1: name \"base\" is also the name of the base"});
  add("link named like the base", {"a", "hub"}, "hub",
      {"link 2: name \"hub\" is also the name of the base"});
  add("NUL in a link name", {std::string("a\0b", 3), "c"}, "",
      {"link 1: name \"a\\x00b\" has a control character (byte 1 is 0x00)"});
  add("newline in a link name", {"a", "b\nc"}, "", {"link 2: name", "control character", "0x0a"});
  add("tab in a link name", {"a\t", "b"}, "", {"link 1: ", "0x09"});
  add("DEL in a link name", {"a", "\x7f"}, "", {"link 2: ", "0x7f"});
  add("invalid UTF-8 byte", {"\xff", "b"}, "", {"link 1: ", "not valid UTF-8 (at byte 0)"});
  add("truncated UTF-8", {"a", "x\xc3"}, "", {"link 2: ", "not valid UTF-8 (at byte 1)"});
  add("overlong UTF-8", {"\xc0\xaf", "b"}, "", {"link 1: ", "not valid UTF-8"});
  add("UTF-8 surrogate", {"\xed\xa0\x80", "b"}, "", {"link 1: ", "not valid UTF-8"});
  add("newline in the base name", {}, "hub\n", {"base: name", "control character"});
  add("NUL base name", {}, std::string(1, '\0'), {"base: name", "0x00"});
  run_throw_cases(cases);
  // valid: UTF-8 names, no names at all
  LinkParameters p = two_links();
  p.link_names = {"Schultergelenk ß", "関節2"};
  p.base_name = "Basis";
  EXPECT_NO_THROW(Model{p});
  EXPECT_EQ(check_names(p), "");
}

TEST(AdversarialApi, JsonModelNamesGoThroughTheSameRule) {
  LinkParameters p = two_links();
  p.link_names = {"a", "b"};
  std::string text = link_parameters_to_json(p);
  const auto replace = [](std::string s, const std::string& from, const std::string& to) {
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  std::vector<ThrowCase> cases = {
      {"JSON empty link name",
       [=] { link_parameters_from_json(replace(text, "\"b\"", "\"\""), "m.json"); },
       Throws::Model,
       {"m.json", "link 2: name is empty"}},
      {"JSON duplicate link name",
       [=] { link_parameters_from_json(replace(text, "\"b\"", "\"a\""), "m.json"); },
       Throws::Model,
       {"m.json", "link 2: name \"a\" is also the name of link 1"}},
      {"JSON NUL in a link name",
       [=] { link_parameters_from_json(replace(text, "\"b\"", "\"b\\u0000\""), "m.json"); },
       Throws::Model,
       {"m.json", "link 2: ", "control character"}},
  };
  run_throw_cases(cases);
}

// ---------------------------------------------------------------------------
// URDF axes and a long chain

std::string urdf_chain(int n, const std::string& axis, const std::string& name2 = "l2") {
  std::string s = "<robot name=\"chain\">\n";
  const auto link = [&](const std::string& name) {
    s += "<link name=\"" + name +
         "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
         "iyz=\"0\" izz=\"0.1\"/></inertial></link>\n";
  };
  link("l0");
  for (int i = 1; i <= n; ++i) {
    const std::string name = i == 2 ? name2 : "l" + std::to_string(i);
    link(name);
    const std::string parent = i - 1 == 2 ? name2 : "l" + std::to_string(i - 1);
    s += "<joint name=\"j" + std::to_string(i) + "\" type=\"continuous\"><parent link=\"" + parent +
         "\"/><child link=\"" + name + "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"" +
         (i == 1 ? axis : "0 0 1") + "\"/></joint>\n";
  }
  return s + "</robot>\n";
}

TEST(AdversarialApi, UrdfAxesAreNormalisedScaleSafelyOrRefusedQuotingTheFile) {
  std::vector<ThrowCase> cases;
  for (const std::string axis : {"0 0 0", "0.0 -0 0e5", "-0 -0.000 0E-3"})
    cases.push_back({"axis " + axis,
                     [axis] { import_urdf_string(urdf_chain(3, axis), "a.urdf"); },
                     Throws::Model,
                     {"a.urdf", "axis is zero (xyz=\"" + axis + "\")"}});
  for (const std::string axis : {"nan 0 0", "1 inf 0", "1e400 0 0"})
    cases.push_back({"axis " + axis,
                     [axis] { import_urdf_string(urdf_chain(3, axis), "a.urdf"); },
                     Throws::Model,
                     {"a.urdf", "xyz=\"" + axis + "\"", "NaN or infinite"}});
  cases.push_back({"link name with a newline",
                   [] { import_urdf_string(urdf_chain(3, "0 0 1", "l&#10;2"), "a.urdf"); },
                   Throws::Model,
                   {"a.urdf", "link 2: name", "control character"}});
  run_throw_cases(cases);

  // the valid edges, against the analytic unit axes
  const UrdfImport big = import_urdf_string(urdf_chain(3, "1e200 1e200 0"), "big.urdf");
  ASSERT_EQ(big.joints.size(), 3u);
  const double h = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(big.joints[0].axis.x(), h, 1e-16);
  EXPECT_NEAR(big.joints[0].axis.y(), h, 1e-16);
  EXPECT_EQ(big.joints[0].axis.z(), 0.0);
  const UrdfImport tiny = import_urdf_string(urdf_chain(3, "1e-320 0 0"), "tiny.urdf");
  EXPECT_EQ(tiny.joints[0].axis, Eigen::Vector3d::UnitX());
  const UrdfImport neg = import_urdf_string(urdf_chain(3, "0 0 -3"), "neg.urdf");
  EXPECT_EQ(neg.joints[0].axis, -Eigen::Vector3d::UnitZ());
  // the axis is the model's: joint 1 of the imported model turns about x (the mount maps the
  // link's z onto the file's x)
  const Model m(tiny.parameters);
  Data d(m);
  forward_kinematics(m, d, State(m));
  EXPECT_TRUE(test::near(d.R_WL[1].col(2), Eigen::Vector3d::UnitX(), 1e-15));
}

TEST(AdversarialApi, LongChainsBuildInLinearTime) {
  // a 10,000-link URDF chain imports in seconds
  const std::string xml = urdf_chain(10000, "0 1 0");
  const auto t0 = std::chrono::steady_clock::now();
  const UrdfImport chain = import_urdf_string(xml, "chain.urdf");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(chain.parameters.num_q(), 10000);
  EXPECT_LT(seconds, 30.0);
  std::printf("10,000-link URDF chain imported in %.2f s\n", seconds);
  // a 30,000-link Model (no Data: its HH alone would be 36,006^2 doubles)
  LinkParameters p;
  const int n = 30000;
  p.m0 = 10.0;
  p.inertia0 = Eigen::Matrix3d::Identity();
  for (int i = 1; i <= n; ++i) {
    p.BB.push_back(i - 1);
    p.J_type += 'R';
    p.SE.push_back(i == n ? 1 : 0);
    p.m.push_back(1.0);
    p.inertia.push_back(0.01 * Eigen::Matrix3d::Identity());
    p.c0.push_back(i == 1 ? Eigen::Vector3d(0, 0, 0.5) : Eigen::Vector3d::Zero());
    p.ce.push_back(i == n ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d::Zero());
    p.Qi.push_back(Eigen::Vector3d::Zero());
    p.Qe.push_back(Eigen::Vector3d::Zero());
    p.cc[{i, i}] = Eigen::Vector3d(-0.05, 0, 0);
    if (i > 1) p.cc[{i - 1, i}] = Eigen::Vector3d(0.05, 0, 0);
  }
  const auto t1 = std::chrono::steady_clock::now();
  const Model model(p);
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  EXPECT_EQ(model.endpoints()[0].chain.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(model.endpoints()[0].chain.front(), 1);
  EXPECT_EQ(model.endpoints()[0].chain.back(), n);
  EXPECT_LT(build, 10.0);
  std::printf("30,000-link Model built in %.3f s\n", build);
}

// last (GoogleTest runs the tests of a file in order): the count of distinct bad inputs
TEST(AdversarialApi, ZzAtLeastEightyDistinctBadInputs) {
  std::printf("%d distinct bad inputs asserted\n", g_bad_inputs);
  if (::testing::GTEST_FLAG(filter) == "*") {
    EXPECT_GE(g_bad_inputs, 80);
  }
}

}  // namespace
}  // namespace spacedyn
