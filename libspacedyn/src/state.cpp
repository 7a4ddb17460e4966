// State helpers and the API-boundary checks of states and loads.
#include "spacedyn/state.hpp"

#include <cmath>
#include <string>

#include "checks.hpp"

namespace spacedyn {

void State::generalized_velocity(const Model& model, Eigen::Ref<Eigen::VectorXd> u) const {
  detail::check_state_sizes("State::generalized_velocity", model, *this);
  detail::check_generalized("State::generalized_velocity", "u", model, u.size());
  const int nb = model.base_dofs();
  if (nb == 6)
    u << v_WB, w_WB, qd;
  else
    u = qd;
}

std::string check_state(const Model& model, const State& s) {
  const auto n = static_cast<Eigen::Index>(model.num_q());
  if (s.q.size() != n)
    return "state.q has size " + std::to_string(s.q.size()) + ", model has " + std::to_string(n) +
           " joints";
  if (s.qd.size() != n)
    return "state.qd has size " + std::to_string(s.qd.size()) + ", model has " + std::to_string(n) +
           " joints";
  if (!s.p_WB.allFinite()) return "state.p_WB (R0) is not finite";
  if (!s.q_WB.coeffs().allFinite()) return "state.q_WB is not finite";
  if (std::abs(s.q_WB.norm() - 1.0) > 1e-9) return "state.q_WB is not a unit quaternion";
  if (!s.v_WB.allFinite()) return "state.v_WB (v0) is not finite";
  if (!s.w_WB.allFinite()) return "state.w_WB (w0) is not finite";
  if (!s.q.allFinite()) return "state.q is not finite";
  if (!s.qd.allFinite()) return "state.qd is not finite";
  return {};
}

std::string check_loads(const Model& model, const Loads& l) {
  if (l.tau.size() != model.num_q())
    return "loads.tau has size " + std::to_string(l.tau.size()) + ", model has " +
           std::to_string(model.num_q()) + " joints";
  if (l.wrench_E.cols() != model.num_endpoints())
    return "loads.wrench_E has " + std::to_string(l.wrench_E.cols()) + " columns, model has " +
           std::to_string(model.num_endpoints()) + " end points";
  if (l.wrench_L.cols() != 0 && l.wrench_L.cols() != model.num_links() + 1)
    return "loads.wrench_L has " + std::to_string(l.wrench_L.cols()) + " columns, model has " +
           std::to_string(model.num_links() + 1) + " bodies (or 0 columns for none)";
  if (!l.F_B.allFinite() || !l.T_B.allFinite()) return "loads.F_B/T_B is not finite";
  if (!l.tau.allFinite()) return "loads.tau is not finite";
  if (!l.wrench_E.allFinite()) return "loads.wrench_E is not finite";
  if (!l.wrench_L.allFinite()) return "loads.wrench_L is not finite";
  return {};
}

Eigen::Matrix<double, 6, 1> wrench_at_centroid(const Eigen::Vector3d& p_WL,
                                               const Eigen::Vector3d& p_WP,
                                               const Eigen::Vector3d& F_W,
                                               const Eigen::Vector3d& T_W) {
  // the moment of F about the centroid joins the pure torque
  Eigen::Matrix<double, 6, 1> w;
  w << F_W, T_W + (p_WP - p_WL).cross(F_W);
  return w;
}

Eigen::Matrix<double, 6, 1> wrench_at_centroid_from_body_point(const Eigen::Matrix3d& R_WL,
                                                               const Eigen::Vector3d& p_LP,
                                                               const Eigen::Vector3d& F_W,
                                                               const Eigen::Vector3d& T_W) {
  // the body-frame offset turned into W, then as above
  return wrench_at_centroid(Eigen::Vector3d::Zero(), R_WL * p_LP, F_W, T_W);
}

}  // namespace spacedyn
