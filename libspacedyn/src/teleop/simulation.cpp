// Teleoperation simulation: controller vector field + momentum conservation
// (kinematic mode) or a computed-torque velocity servo (dynamic mode).
#include "spacedyn/teleop/simulation.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "../base_inertia.hpp"
#include "../passes.hpp"
#include "../rk4.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/state.hpp"

namespace spacedyn {
namespace {

double rotation_angle(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("teleop: " + what);
}

bool positive(double x) { return !std::isnan(x) && x >= DBL_MIN; }  // may be infinite

bool finite(const State& x) {
  return x.p_WB.allFinite() && x.q_WB.coeffs().allFinite() && x.v_WB.allFinite() &&
         x.w_WB.allFinite() && x.q.allFinite() && x.qd.allFinite();
}

// every number a CSV row or a report shows is finite (cTc may be NaN: "not defined")
bool finite(const TeleopSample& x) {
  const double scalars[] = {x.t,
                            x.base_angle,
                            x.det_JJt,
                            x.sigma_min,
                            x.orientation_error,
                            x.coupling_momentum,
                            x.speed_ratio,
                            x.travel,
                            x.path_deviation,
                            x.stacked_deviation,
                            x.momentum_error};
  for (const double v : scalars)
    if (!std::isfinite(v)) return false;
  return x.q.allFinite() && x.qd.allFinite() && x.p_WE.allFinite() && x.w_WB.allFinite() &&
         !std::isinf(x.cTc);
}

}  // namespace

std::string check_teleop_options(const TeleopOptions& o) {
  std::ostringstream os;
  os.precision(17);
  const auto bad = [&](const char* field, double v, const char* unit, const std::string& rule) {
    os << field << " = " << v << unit << ": must be " << rule;
    return os.str();
  };
  const std::string pos = "positive (>= 2.2250738585072014e-308)";
  const std::string fpos = "finite and " + pos;
  if (static_cast<unsigned>(o.mode) > static_cast<unsigned>(TeleopMode::Dynamic))
    return bad("mode", static_cast<int>(o.mode), "", "Kinematic or Dynamic");
  if (static_cast<unsigned>(o.speed_scale) > static_cast<unsigned>(SpeedScale::Given))
    return bad("speed_scale", static_cast<int>(o.speed_scale), "", "Initial or Given");
  if (!(std::isfinite(o.dt) && positive(o.dt))) return bad("dt", o.dt, " s", fpos);
  if (o.wrench_L.cols() > 0 && o.mode == TeleopMode::Kinematic)
    return "wrench_L: only the dynamic mode takes external wrenches (the kinematic mode "
           "conserves the momentum)";
  if (!o.wrench_L.allFinite()) return "wrench_L: an entry is NaN or infinite";
  if (!(std::isfinite(o.min_dt) && positive(o.min_dt))) return bad("min_dt", o.min_dt, " s", fpos);
  if (!(std::isfinite(o.max_joint_step) && (o.max_joint_step == 0.0 || positive(o.max_joint_step))))
    return bad("max_joint_step", o.max_joint_step, "", "finite, 0 (fixed step) or " + pos);
  if (!(std::isfinite(o.t_max) && o.t_max >= 0.0))
    return bad("t_max", o.t_max, " s", "finite, >= 0");
  if (!positive(o.max_travel)) return bad("max_travel", o.max_travel, " m", pos + " or inf");
  if (!positive(o.blowup_joint_speed))
    return bad("blowup_joint_speed", o.blowup_joint_speed, " rad/s", pos + " or inf");
  if (!(std::isfinite(o.servo_gain) && positive(o.servo_gain)))
    return bad("servo_gain", o.servo_gain, " 1/s", fpos);
  if (o.record_every < 1) return bad("record_every", o.record_every, "", ">= 1");
  if (!o.momentum.allFinite()) return "momentum has a NaN or infinite entry: must be finite";
  const bool no_command = o.command.S.isZero(0.0) && o.command.l == 0.0;  // none yet
  if (!no_command && (!o.command.S.allFinite() || std::abs(o.command.S.norm() - 1.0) > 1e-9))
    return "command.S (norm " + [&] {
      std::ostringstream t;
      t.precision(17);
      t << o.command.S.norm();
      return t.str();
    }() + "): must be a finite unit screw (norm 1 within 1e-9)";
  if (!(std::isfinite(o.command.l) && o.command.l >= 0.0))
    return bad("command.l", o.command.l, "", "finite, >= 0");
  for (int k = 0; k < std::clamp(o.controller.num_stacked, 0, kMaxStackedEndpoints); ++k) {
    const Vector6d& S = o.command.S_stacked[static_cast<std::size_t>(k)];
    if (!S.allFinite() || !(S.isZero(0.0) || std::abs(S.norm() - 1.0) <= 1e-9))
      return "command.S_stacked[" + std::to_string(k) +
             "]: must be a finite unit screw (norm 1 within 1e-9) or zero (held still)";
  }
  return check_controller_options(o.controller);
}

TeleopSimulation::TeleopSimulation(const Model& model, const TeleopOptions& options,
                                   const State& initial)
    : model_(model),
      opt_(options),
      data_(model),
      cdata_(model),
      state_(initial),
      stage_(initial),
      loads_(model),
      qd_cmd_(Eigen::VectorXd::Zero(model.num_q())),
      qd_scratch_(Eigen::VectorXd::Zero(model.num_q())),
      qdd0_(Eigen::VectorXd::Zero(model.num_q())),
      previous_state_(initial) {
  // options and state are checked once, here
  const std::string bad_state = check_state(model, initial);
  require(bad_state.empty(), bad_state);
  const auto require_endpoint = [&](int e) {
    require(e >= 0 && e < model.num_endpoints(), "end point " + std::to_string(e) +
                                                     " does not exist (model has " +
                                                     std::to_string(model.num_endpoints()) + ")");
  };
  require_endpoint(opt_.controller.endpoint);
  const int stacked = std::clamp(opt_.controller.num_stacked, 0, kMaxStackedEndpoints);
  for (int k = 0; k < stacked; ++k)
    require_endpoint(opt_.controller.stacked[static_cast<std::size_t>(k)].endpoint);
  const std::string bad_options = check_teleop_options(opt_);
  require(bad_options.empty(), bad_options);
  require(model.free_base() || opt_.momentum.isZero(0.0), "a fixed base has no conserved momentum");
  require(opt_.wrench_L.cols() == 0 || opt_.wrench_L.cols() == model.num_links() + 1,
          "wrench_L has " + std::to_string(opt_.wrench_L.cols()) + " columns, model has " +
              std::to_string(model.num_links() + 1) + " bodies");
  loads_.wrench_L = opt_.wrench_L;  // held by every dynamic step
  for (auto& k : k_) k = Eigen::VectorXd::Zero(7 + model.num_q());
  set_directions();

  // the SC laws' d_ref, then the initial rates: commanded joint rates and the momentum
  // solution for the base
  scale_speed();
  ControlStatus status;
  evaluate(state_, state_.qd, state_.v_WB, state_.w_WB, status);
  q_WB0_ = state_.q_WB;
  p_WE0_ = data_.p_WE[opt_.controller.endpoint];
  R_WE0_ = data_.R_WE[opt_.controller.endpoint];
  for (int k = 0; k < opt_.controller.num_stacked; ++k)
    p_WS0_[static_cast<std::size_t>(k)] =
        data_.p_WE[opt_.controller.stacked[static_cast<std::size_t>(k)].endpoint];
  qd_cmd_ = state_.qd;
  update_sample(status);
  require(finite(state_) && finite(sample_),
          "the initial state gives rates or diagnostics that are not finite (a model, state or "
          "momentum too large?)");
  previous_sample_ = sample_;
}

void TeleopSimulation::scale_speed() {
  if (opt_.speed_scale != SpeedScale::Initial) return;
  generalized_jacobian(model_, data_, state_, opt_.controller.endpoint);
  const double d_ref = speed_reference(model_, data_, cdata_, opt_.controller);
  if (std::isfinite(d_ref) && std::abs(d_ref) >= DBL_MIN) opt_.controller.d_ref = d_ref;
}

void TeleopSimulation::evaluate(const State& x, Eigen::Ref<Eigen::VectorXd> qd, Eigen::Vector3d& v0,
                                Eigen::Vector3d& w0, ControlStatus& status) {
  // J_GJ and, for a free base, the base coupling H_bm and H_b^-1 of x, then the law
  generalized_jacobian(model_, data_, x, opt_.controller.endpoint);
  status = joint_rates_from_jacobian(model_, data_, cdata_, x.q, opt_.command, opt_.controller, qd);
  v0.setZero();
  w0.setZero();
  if (!model_.free_base()) return;
  // base twist from the momentum (as base_twist_from_momentum, on the coupling just computed)
  const Vector6d twist = detail::momentum_base_twist(data_, x.p_WB, qd, opt_.momentum);
  v0 = twist.head<3>();
  w0 = twist.tail<3>();
}

void TeleopSimulation::update_sample(const ControlStatus& status) {
  // kinematics and base coupling in data_ are those of state_ (the last evaluation)
  const int k = opt_.controller.endpoint;
  TeleopSample& s = sample_;
  s.q = state_.q;
  s.qd = state_.qd;
  s.p_WE = data_.p_WE[k];
  s.w_WB = state_.w_WB;
  s.p_WB = state_.p_WB;
  s.q_WB = state_.q_WB;
  s.base_angle = rotation_angle(q_WB0_.conjugate() * state_.q_WB);
  s.orientation_error = Eigen::AngleAxisd(R_WE0_.transpose() * data_.R_WE[k]).angle();
  s.det_JJt = status.det_JJt;
  s.sigma_min = status.sigma_min;
  s.cTc = status.cTc;
  s.speed_ratio = status.speed_ratio;
  s.limited_joint = status.limited_joint;
  s.limit = status.limit;
  s.code = status.code;
  if (model_.free_base()) {
    s.coupling_momentum = (data_.Ht_wphi * state_.qd).norm();
  }
  // travel along the commanded direction and distance from the commanded line
  const Eigen::Vector3d dp = s.p_WE - p_WE0_;
  s.travel = dp.dot(direction_);
  s.path_deviation = (dp - s.travel * direction_).norm();
  // the same distance for each stacked end point (from its start where it is held still)
  s.stacked_deviation = 0.0;
  for (int j = 0; j < opt_.controller.num_stacked; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const Eigen::Vector3d d = data_.p_WE[opt_.controller.stacked[i].endpoint] - p_WS0_[i];
    const Eigen::Vector3d& u = stacked_direction_[i];
    s.stacked_deviation = std::max(s.stacked_deviation, (d - d.dot(u) * u).norm());
  }
  // conserved momentum check (P; L about the inertial origin): sum of I_b V_b
  // about O = R0 as momentum() forms it, on the kinematics already in data_
  s.momentum_error = 0.0;
  if (model_.free_base() && model_.has_mimic()) {
    // the passes take one coordinate per joint: momentum() expands the state
    const Momentum& m = momentum(model_, data_, state_);
    Vector6d PL;
    PL << m.P_W, m.L_WB + state_.p_WB.cross(m.P_W);
    s.momentum_error = (PL - opt_.momentum).norm();
  } else if (model_.free_base()) {
    detail::velocity_pass(model_, data_, state_);
    const Vector6d h = detail::momentum_sums(model_, data_).h;
    Vector6d PL;
    PL << detail::lin(h), detail::ang(h) + state_.p_WB.cross(detail::lin(h));
    s.momentum_error = (PL - opt_.momentum).norm();
  }
}

void TeleopSimulation::set_command(const Command& command) {
  opt_.command = command;
  set_directions();
  p_WE0_ = sample_.p_WE;
  for (int k = 0; k < opt_.controller.num_stacked; ++k)
    p_WS0_[static_cast<std::size_t>(k)] =
        data_.p_WE[opt_.controller.stacked[static_cast<std::size_t>(k)].endpoint];
  refresh_rates();
}

void TeleopSimulation::set_directions() {
  // the unit linear direction of a twist, zero where it has none
  const auto linear = [](const Vector6d& S) -> Eigen::Vector3d {
    const Eigen::Vector3d v = S.head<3>();
    return v.norm() > 0.0 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero();
  };
  direction_ = linear(opt_.command.S);
  for (std::size_t k = 0; k < stacked_direction_.size(); ++k)
    stacked_direction_[k] = linear(opt_.command.S_stacked[k]);
}

void TeleopSimulation::set_law(ControlLaw law) {
  opt_.controller.law = law;
  cdata_.reset();
  scale_speed();
  refresh_rates();
}

void TeleopSimulation::refresh_rates() {
  // the rates the next step starts from, under the new command or law
  ControlStatus status;
  if (opt_.mode == TeleopMode::Kinematic) {
    evaluate(state_, state_.qd, state_.v_WB, state_.w_WB, status);
  } else {
    Eigen::Vector3d v0, w0;
    evaluate(state_, qd_cmd_, v0, w0, status);
  }
}

StopReason TeleopSimulation::kinematic_step(double h) {
  ControlStatus status;
  // the kinematic RK4 of rk4_kinematic_step, with the controller's rates at every stage
  detail::kinematic_rk4(state_, stage_, k_, h,
                        [&](State& x) { evaluate(x, x.qd, x.v_WB, x.w_WB, status); });
  std::swap(state_, stage_);
  update_sample(status);
  return status.ok() ? StopReason::None : StopReason::ControllerError;
}

StopReason TeleopSimulation::dynamic_step(double h) {
  const int n = model_.num_q();
  ControlStatus status;
  Eigen::Vector3d v0, w0;
  // joint-space dynamics with the base eliminated: qdd = qdd0 + H*^-1 tau
  loads_.tau.setZero();
  // (forward_dynamics_crba leaves HH in data_, and the system's composite inertia Ic[0])
  qdd0_ = forward_dynamics_crba(model_, data_, state_, loads_).tail(n);
  // computed torque for qdd = K (qd_cmd - qd), held over the step: tau = H* y with
  // H* y = H_m y - H_bm' H_b^-1 (H_bm y) (H_m y for a fixed base), from HH
  qd_scratch_ = opt_.servo_gain * (qd_cmd_ - state_.qd) - qdd0_;
  const int nb = model_.base_dofs();
  loads_.tau.noalias() = data_.HH.bottomRightCorner(n, n) * qd_scratch_;
  if (nb == 6) {
    detail::base_inertia_compute(data_.Ic[0], data_);
    Vector6d y;
    y.noalias() = data_.HH.topRightCorner(6, n) * qd_scratch_;
    const Vector6d x = detail::base_inertia_solve(data_, y);
    loads_.tau.noalias() -= data_.HH.bottomLeftCorner(n, 6) * x;
  }
  if (!loads_.tau.allFinite() || !detail::rk4_step_unchecked(model_, data_, state_, loads_, h))
    return StopReason::NonFinite;  // state_ unchanged
  // commanded rates at the new state (used by the next step) and diagnostics
  evaluate(state_, qd_cmd_, v0, w0, status);
  update_sample(status);
  return status.ok() ? StopReason::None : StopReason::ControllerError;
}

StopReason TeleopSimulation::step() {
  if (non_finite_) return StopReason::NonFinite;
  // step size: fixed, or limited so that no joint moves more than max_joint_step
  double h = opt_.dt;
  if (opt_.max_joint_step > 0.0) {
    const double speed = state_.qd.cwiseAbs().maxCoeff();
    if (speed * h > opt_.max_joint_step) h = std::max(opt_.max_joint_step / speed, opt_.min_dt);
  }
  const double remaining = opt_.t_max - sample_.t;
  if (remaining <= 1e-12 * std::max(1.0, opt_.t_max)) return StopReason::Time;
  h = std::min(h, remaining);
  const double t = sample_.t + h;
  if (!(t > sample_.t)) return StopReason::Time;  // the clock cannot advance any further
  previous_state_ = state_;                       // same sizes: copies without allocation
  previous_sample_ = sample_;
  StopReason r = opt_.mode == TeleopMode::Kinematic ? kinematic_step(h) : dynamic_step(h);
  sample_.t = t;
  if (r == StopReason::NonFinite || !finite(state_) || !finite(sample_)) {
    // undo the step: the last finite state and sample stay
    state_ = previous_state_;
    sample_ = previous_sample_;
    non_finite_ = true;
    return StopReason::NonFinite;
  }
  last_h_ = h;
  if (r != StopReason::None) return r;
  if (state_.qd.cwiseAbs().maxCoeff() > opt_.blowup_joint_speed || !state_.qd.allFinite())
    return StopReason::BlowUp;
  if (sample_.travel >= opt_.max_travel) return StopReason::Travel;
  if (t >= opt_.t_max - 1e-12 * std::max(1.0, opt_.t_max)) return StopReason::Time;
  return StopReason::None;
}

TeleopResult run_teleop(const Model& model, const TeleopOptions& options, const State& initial,
                        const std::function<void(const TeleopSample&)>& observer) {
  TeleopSimulation sim(model, options, initial);
  TeleopResult result;
  result.samples.push_back(sim.sample());
  // integrate to a stop condition, keeping every record_every-th sample and the last
  StopReason r = StopReason::None;
  bool recorded = true;  // the last finite sample is in the result
  while (r == StopReason::None) {
    r = sim.step();
    if (r == StopReason::NonFinite) {
      // the step was undone: sample() is the last finite one, recorded once
      if (!recorded) result.samples.push_back(sim.sample());
      break;
    }
    ++result.steps;
    if (observer) observer(sim.sample());
    recorded = result.steps % options.record_every == 0 || r != StopReason::None;
    if (recorded) result.samples.push_back(sim.sample());
  }
  result.reason = r;
  return result;
}

void write_trajectory_csv_header(int n, std::ostream& out) {
  out << "t";
  for (int i = 1; i <= n; ++i) out << ",q" << i;
  for (int i = 1; i <= n; ++i) out << ",dq" << i;
  out << ",pe_x,pe_y,pe_z,base_angle,det_JJt,sigma_min,cTc,orientation_error,coupling_momentum,"
         "travel,path_deviation,momentum_error,"
         "base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz\n";
}

void write_trajectory_csv_row(const TeleopSample& s, std::ostream& out) {
  // full precision, cTc empty where undefined
  const auto precision = out.precision(17);
  const Eigen::Index n = s.q.size();
  out << s.t;
  for (Eigen::Index i = 0; i < n; ++i) out << ',' << s.q(i);
  for (Eigen::Index i = 0; i < n; ++i) out << ',' << s.qd(i);
  out << ',' << s.p_WE.x() << ',' << s.p_WE.y() << ',' << s.p_WE.z() << ',' << s.base_angle << ','
      << s.det_JJt << ',' << s.sigma_min << ',';
  if (!std::isnan(s.cTc)) out << s.cTc;
  out << ',' << s.orientation_error << ',' << s.coupling_momentum << ',' << s.travel << ','
      << s.path_deviation << ',' << s.momentum_error << ',' << s.p_WB.x() << ',' << s.p_WB.y()
      << ',' << s.p_WB.z() << ',' << s.q_WB.w() << ',' << s.q_WB.x() << ',' << s.q_WB.y() << ','
      << s.q_WB.z() << '\n';
  out.precision(precision);
}

void write_trajectory_csv(const TeleopResult& result, std::ostream& out) {
  if (result.samples.empty()) return;
  write_trajectory_csv_header(static_cast<int>(result.samples.front().q.size()), out);
  for (const TeleopSample& s : result.samples) write_trajectory_csv_row(s, out);
}

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::None:
      return "none";
    case StopReason::Time:
      return "time";
    case StopReason::Travel:
      return "travel";
    case StopReason::BlowUp:
      return "blow_up";
    case StopReason::ControllerError:
      return "controller_error";
    case StopReason::NonFinite:
      return "non_finite";
  }
  return "none";
}

}  // namespace spacedyn
