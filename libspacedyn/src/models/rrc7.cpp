// The built-in rrc7 model (values and labels: docs/models/rrc7.md).
#include "spacedyn/models/rrc7.hpp"

#include <cmath>

namespace spacedyn {

LinkParameters rrc7_parameters(const Rrc7Assumptions& a) {
  const double pi = std::acos(-1.0);
  const double h = pi / 2.0;
  LinkParameters p;
  p.name = "rrc7";
  p.base = BaseType::Free;
  p.BB = {0, 1, 2, 3, 4, 5, 6};
  p.J_type = "RRRRRRR";
  p.SE = {0, 0, 0, 0, 0, 0, 1};
  // masses and inertias (given)
  p.m0 = 2469.0;
  p.inertia0 = Eigen::Vector3d(7010.0, 2320.0, 6200.0).asDiagonal();
  p.m = {20, 20, 20, 20, 20, 20, 37};
  const Eigen::Vector3d I[7] = {{0.2452, 0.2452, 0.1},   {0.1, 1.315, 1.315},
                                {0.1, 0.7115, 0.7115},   {0.1464, 0.1464, 0.064},
                                {0.1599, 0.1599, 0.064}, {0.1599, 0.1599, 0.064},
                                {0.9652, 0.9652, 0.185}};
  for (const auto& d : I) p.inertia.push_back(d.asDiagonal());
  // link vectors cc(i,i), cc(i,i+1) (given)
  const Eigen::Vector3d cc_ii[7] = {{0, 0, -0.2}, {0, 0, 0}, {0, 0, -0.3}, {0, 0, 0},
                                    {0, 0, -0.3}, {0, 0, 0}, {0, 0, 0.05}};
  const Eigen::Vector3d cc_next[6] = {{0.12319, 0, 0.2},   {-0.10795, -0.5461, 0},
                                      {-0.07938, 0, -0.3}, {0.07938, 0.5461, 0},
                                      {-0.0492, 0, -0.3},  {0.0492, 0, 0.05}};
  for (int i = 1; i <= 7; ++i) {
    p.cc[{i, i}] = cc_ii[i - 1];
    if (i < 7) p.cc[{i, i + 1}] = cc_next[i - 1];
  }
  // joint-frame rotations: joint 1 assumed, the rest reconstructed
  p.Qi = {a.Q1, {-h, 0, 0}, {h, 0, pi}, {h, 0, pi}, {h, 0, pi}, {h, 0, 0}, {-h, 0, 0}};
  // mount and end point (assumed)
  p.c0.assign(7, Eigen::Vector3d::Zero());
  p.c0[0] = a.c0;
  p.ce.assign(7, Eigen::Vector3d::Zero());
  p.ce[6] = a.ce;
  p.Qe.assign(7, Eigen::Vector3d::Zero());
  p.Qe[6] = a.Qe;
  return p;
}

Eigen::VectorXd rrc7_q_init1() {
  const double h = std::acos(-1.0) / 2.0;
  Eigen::VectorXd q(7);
  q << 0, -h, 0, h, 0, h, 0;
  return q;
}

Eigen::VectorXd rrc7_q_init2() {
  Eigen::VectorXd q(7);
  q << 1.3328, -2.0443, -0.7994, 1.4801, -1.3123, 1.029, -0.7661;
  return q;
}

}  // namespace spacedyn
