#pragma once
// Momentum, system centroid and kinetic energy.
#include "spacedyn/data.hpp"

namespace spacedyn {

struct Momentum {
  Eigen::Vector3d P_W = Eigen::Vector3d::Zero();  ///< system linear momentum [kg m/s], inertial
  Eigen::Vector3d L_WB =
      Eigen::Vector3d::Zero();  ///< system angular momentum about the base centroid R0 [kg m^2/s]
  Eigen::Vector3d L_WG = Eigen::Vector3d::Zero();  ///< system angular momentum about the system
                                                   ///< centroid [kg m^2/s], inertial
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();  ///< system centroid [m], inertial
  double kinetic_energy = 0.0;                     ///< [J]
};

/// Sum over bodies: P = sum m_i v_i, L_B = sum (I_i w_i + m_i (r_i - R0) x v_i),
/// L_G = L_B - (r_g - R0) x P, r_g = sum m_i r_i / w,
/// T = 1/2 sum (m_i v_i.v_i + w_i' I_i w_i). For a fixed base the base is at rest.
/// Sums over the base and every link; w the total mass; reads the whole state. O(n).
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
Momentum momentum(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
