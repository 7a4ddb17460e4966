// Classical RK4 of the free-floating dynamics, SpaceDyn v2r1 f_dyn_rk2 semantics.
#include "spacedyn/integrator.hpp"

#include <cmath>
#include <sstream>

#include "checks.hpp"
#include "passes.hpp"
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
  const Eigen::VectorXd& acc = detail::articulated_body(model, d, x, loads);
  k.setZero();
  if (model.free_base()) {
    // dq/dt = 1/2 (0, w0) * q: scalar -1/2 w.v, vector 1/2 (w q_w + w x v)
    const Eigen::Vector3d& w = x.w_WB;
    const Eigen::Vector3d v = x.q_WB.vec();
    k.segment<3>(kR0) = dt * x.v_WB;
    k.segment<3>(kQuat) = dt * 0.5 * (x.q_WB.w() * w + w.cross(v));
    k(kQuat + 3) = dt * -0.5 * w.dot(v);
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

}  // namespace

namespace detail {

bool rk4_step_unchecked(const Model& model, Data& d, State& state, const Loads& loads, double dt) {
  State& x = d.rk_state;
  Eigen::VectorXd(&k)[4] = d.rk_k;
  // the four stages of f_dyn_rk2
  derivative(model, d, state, loads, dt, k[0]);
  stage(model, state, k[0], 0.5, x);
  derivative(model, d, x, loads, dt, k[1]);
  stage(model, state, k[1], 0.5, x);
  derivative(model, d, x, loads, dt, k[2]);
  stage(model, state, k[2], 1.0, x);
  derivative(model, d, x, loads, dt, k[3]);
  // weighted sum into k[0], then the new state
  k[0] += 2.0 * k[1] + 2.0 * k[2] + k[3];
  stage(model, state, k[0], 1.0 / 6.0, x);
  if (!finite(x)) return false;  // state left as it was
  state.p_WB = x.p_WB;
  state.q_WB = x.q_WB;
  state.v_WB = x.v_WB;
  state.w_WB = x.w_WB;
  state.q = x.q;
  state.qd = x.qd;
  return true;
}

}  // namespace detail

void rk4_step(const Model& model, Data& d, State& state, const Loads& loads, double dt) {
  detail::check_call("rk4_step", model, d, state);
  detail::check_loads_sizes("rk4_step", model, loads);
  if (!(std::isfinite(dt) && dt > 0.0)) {
    std::ostringstream os;
    os.precision(17);
    os << "rk4_step: dt = " << dt << " s must be finite and positive";
    throw InputError(os.str());
  }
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

}  // namespace spacedyn
