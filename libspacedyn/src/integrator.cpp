// Classical RK4 of the free-floating dynamics, SpaceDyn v2r1 f_dyn_rk2 semantics, and of the
// kinematic (velocity-driven) motion with conserved momentum.
#include "spacedyn/integrator.hpp"

#include <cmath>
#include <sstream>

#include "base_inertia.hpp"
#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"
#include "rk4.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/forward_dynamics.hpp"

namespace spacedyn {
namespace {

// layout of the stacked state/derivative: R0(3) quat xyzw(4) v0(3) w0(3) q(n) qd(n)
constexpr int kR0 = 0, kQuat = 3, kV0 = 7, kW0 = 10, kQ = 13;

// k = dt * f(x) at the stage state x
void derivative(const Model& model, Data& d, const State& x, const Loads& loads, double dt,
                Eigen::VectorXd& k) {
  const int n = model.num_q();
  const Eigen::VectorXd& acc = model.has_mimic()
                                   ? detail::mimic::forward_dynamics(model, d, x, loads)
                                   : detail::articulated_body(model, d, x, loads);
  k.setZero();
  if (model.free_base()) {
    k.segment<3>(kR0) = dt * x.v_WB;
    detail::quaternion_increment(x.q_WB, x.w_WB, dt, k.segment<4>(kQuat));
    k.segment<3>(kV0) = dt * acc.head<3>();
    k.segment<3>(kW0) = dt * acc.segment<3>(3);
  }
  k.segment(kQ, n) = dt * x.qd;
  k.segment(kQ + n, n) = dt * acc.tail(n);
}

// x = base + a k, with the quaternion normalised
void stage(const Model& model, const State& base, const Eigen::VectorXd& k, double a, State& x) {
  const int n = model.num_q();
  x.p_WB = base.p_WB + a * k.segment<3>(kR0);
  x.q_WB.coeffs() = base.q_WB.coeffs() + a * k.segment<4>(kQuat);
  x.q_WB.normalize();
  x.v_WB = base.v_WB + a * k.segment<3>(kV0);
  x.w_WB = base.w_WB + a * k.segment<3>(kW0);
  x.q = base.q + a * k.segment(kQ, n);
  x.qd = base.qd + a * k.segment(kQ + n, n);
}

bool finite(const State& x) {
  return x.p_WB.allFinite() && x.q_WB.coeffs().allFinite() && x.v_WB.allFinite() &&
         x.w_WB.allFinite() && x.q.allFinite() && x.qd.allFinite();
}

// "<function>: dt = <dt> s must be finite and positive", thrown
[[noreturn]] void fail_dt(const char* function, double dt) {
  std::ostringstream os;
  os.precision(17);
  os << function << ": dt = " << dt << " s must be finite and positive";
  throw InputError(os.str());
}

// x's rates for its configuration: qd given, the base twist from the momentum PL
void kinematic_rates(const Model& model, Data& d, State& x,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, const Vector6d& PL) {
  x.qd = qd;
  if (!model.free_base()) {
    x.v_WB.setZero();
    x.w_WB.setZero();
    return;
  }
  if (model.has_mimic()) {
    const Vector6d& twist = detail::mimic::base_twist_from_momentum(model, d, x, qd, PL);
    x.v_WB = twist.head<3>();
    x.w_WB = twist.tail<3>();
    return;
  }
  detail::link_poses(model, d, x);
  detail::axes_pass(model, d, x);
  detail::inertia_pass(model, d, x);
  detail::base_coupling_pass(model, d);
  const Vector6d twist = detail::momentum_base_twist(d, x.p_WB, qd, PL);
  x.v_WB = twist.head<3>();
  x.w_WB = twist.tail<3>();
}

}  // namespace

namespace detail {

bool rk4_step_unchecked(const Model& model, Data& d, State& state, const Loads& loads, double dt) {
  State& x = d.rk_state;
  // the four stages of f_dyn_rk2
  detail::rk4(
      state, x, d.rk_k,
      [&](const State& xi, Eigen::VectorXd& k) { derivative(model, d, xi, loads, dt, k); },
      [&](const Eigen::VectorXd& k, double a, State& xi) { stage(model, state, k, a, xi); });
  if (!finite(x)) return false;  // state left as it was
  detail::commit(x, state);
  return true;
}

}  // namespace detail

void rk4_step(const Model& model, Data& d, State& state, const Loads& loads, double dt) {
  detail::check_call("rk4_step", model, d, state);
  detail::check_loads_sizes("rk4_step", model, loads);
  if (!(std::isfinite(dt) && dt > 0.0)) fail_dt("rk4_step", dt);
  if (&state == &d.rk_state)
    throw InputError("rk4_step: state is data.rk_state, the integrator's own scratch");
  if (!detail::rk4_step_unchecked(model, d, state, loads, dt)) {
    std::ostringstream os;
    os.precision(17);
    os << "rk4_step: the step of dt = " << dt
       << " s gave a state that is not finite (too large a step, or loads or a state that "
          "overflow); state left unchanged";
    throw InputError(os.str());
  }
}

void rk4_kinematic_step(const Model& model, Data& d, State& state,
                        const Eigen::Ref<const Eigen::VectorXd>& qd, const Vector6d& PL,
                        double dt) {
  const char* const f = "rk4_kinematic_step";
  detail::check_call(f, model, d, state);
  detail::check_joint_vector(f, "qd", model, qd.size());
  if (!(std::isfinite(dt) && dt > 0.0)) fail_dt(f, dt);
  if (!qd.allFinite()) throw InputError("rk4_kinematic_step: qd has a NaN or infinite entry");
  if (!PL.allFinite()) throw InputError("rk4_kinematic_step: PL has a NaN or infinite entry");
  if (!model.free_base() && !PL.isZero(0.0))
    throw InputError(
        "rk4_kinematic_step: PL is not zero, but a fixed base has no conserved momentum");
  if (&state == &d.rk_state || &state == &d.rk_base)
    throw InputError(
        "rk4_kinematic_step: state is data.rk_state or data.rk_base, the integrator's own scratch");
  // the start: the configuration of state with the rates of qd and PL
  State& base = d.rk_base;
  base.p_WB = state.p_WB;
  base.q_WB = state.q_WB;
  base.q = state.q;
  kinematic_rates(model, d, base, qd, PL);
  // the four stages, each with the base twist of its configuration
  State& x = d.rk_state;
  detail::kinematic_rk4(base, x, d.rk_k, dt,
                        [&](State& xi) { kinematic_rates(model, d, xi, qd, PL); });
  if (!finite(x)) {
    std::ostringstream os;
    os.precision(17);
    os << "rk4_kinematic_step: the step of dt = " << dt
       << " s gave a state that is not finite (too large a step, or rates, momentum or a state "
          "that overflow); state left unchanged";
    throw InputError(os.str());
  }
  detail::commit(x, state);
}

}  // namespace spacedyn
