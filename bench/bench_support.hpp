#pragma once
// Shared benchmark helpers: pools of random valid states, loads and
// accelerations (generated outside the timed loop, cycled through per
// iteration), and synthetic chains and trees with random link parameters.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "spacedyn/data.hpp"
#include "spacedyn/model.hpp"
#include "spacedyn/state.hpp"

namespace spacedyn::bench {

inline const double kPi = std::acos(-1.0);
constexpr std::size_t kPoolSize = 1024;  ///< distinct random inputs cycled through per benchmark

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Eigen::Vector3d uniform_vector(std::mt19937& rng, double lo, double hi) {
  return {uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi)};
}

inline Eigen::Quaterniond random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

/// One random input: state, loads and generalized acceleration.
struct Sample {
  State state;
  Loads loads;
  Eigen::VectorXd acc;
  Eigen::Matrix<double, 6, 1> PL;  ///< a momentum (P; L_R0)
};

/// kPoolSize random valid samples for `model` (unit quaternions, joint values
/// in range, nonzero velocities, loads and accelerations).
inline std::vector<Sample> sample_pool(const Model& model, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::vector<Sample> pool;
  pool.reserve(kPoolSize);
  for (std::size_t i = 0; i < kPoolSize; ++i) {
    Sample s{State(model), Loads(model), Eigen::VectorXd(model.num_v()), {}};
    s.state.p_WB = uniform_vector(rng, -1.0, 1.0);
    s.state.q_WB = random_quaternion(rng);
    s.state.v_WB = uniform_vector(rng, -1.0, 1.0);
    s.state.w_WB = uniform_vector(rng, -1.0, 1.0);
    for (int j = 0; j < model.num_q(); ++j) {
      const bool prismatic = model.joint_type(j + 1) == JointType::Prismatic;
      s.state.q(j) = prismatic ? uniform(rng, -0.3, 0.3) : uniform(rng, -kPi, kPi);
      s.state.qd(j) = uniform(rng, -1.0, 1.0);
      s.loads.tau(j) = uniform(rng, -5.0, 5.0);
    }
    s.loads.F_B = uniform_vector(rng, -5.0, 5.0);
    s.loads.T_B = uniform_vector(rng, -5.0, 5.0);
    for (Eigen::Index k = 0; k < s.loads.wrench_E.cols(); ++k)
      for (int r = 0; r < 6; ++r) s.loads.wrench_E(r, k) = uniform(rng, -5.0, 5.0);
    for (Eigen::Index j = 0; j < s.acc.size(); ++j) s.acc(j) = uniform(rng, -1.0, 1.0);
    for (int r = 0; r < 6; ++r) s.PL(r) = uniform(rng, -10.0, 10.0);
    pool.push_back(std::move(s));
  }
  return pool;
}

/// Synthetic link tree of n links with random masses, inertias, mounts and a
/// quarter of the joints prismatic: a serial chain, or a branched tree (each
/// link's parent drawn among the last few links, so branches of several links).
inline LinkParameters synthetic_parameters(int n, bool tree, unsigned seed = 7) {
  std::mt19937 rng(seed);
  LinkParameters p;
  p.name = (tree ? "tree" : "chain") + std::to_string(n);
  std::vector<int> children(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    int parent = i - 1;
    if (tree && i > 1) parent = std::uniform_int_distribution<int>(std::max(0, i - 4), i - 1)(rng);
    p.BB.push_back(parent);
    ++children[static_cast<std::size_t>(parent)];
    p.J_type += (i % 4 == 2) ? 'P' : 'R';
  }
  p.m0 = uniform(rng, 50.0, 100.0);
  p.inertia0 =
      Eigen::Vector3d(uniform(rng, 5, 10), uniform(rng, 5, 10), uniform(rng, 5, 10)).asDiagonal();
  for (int i = 1; i <= n; ++i) {
    p.SE.push_back(children[static_cast<std::size_t>(i)] == 0 ? 1 : 0);
    const double m = uniform(rng, 0.5, 3.0);
    p.m.push_back(m);
    const Eigen::Vector3d s = uniform_vector(rng, 0.05, 0.5);
    const Eigen::Matrix3d R = random_quaternion(rng).toRotationMatrix();
    const Eigen::Vector3d diag(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                               s.x() * s.x() + s.y() * s.y());
    const Eigen::Matrix3d I = R * (m / 12.0 * diag).asDiagonal() * R.transpose();
    p.inertia.push_back(0.5 * (I + I.transpose()));
    p.Qi.push_back(uniform_vector(rng, -kPi, kPi));
    p.c0.push_back(p.BB[static_cast<std::size_t>(i - 1)] == 0 ? uniform_vector(rng, -0.5, 0.5)
                                                              : Eigen::Vector3d::Zero());
    p.cc[{i, i}] = uniform_vector(rng, -0.3, 0.3);
    if (p.BB[static_cast<std::size_t>(i - 1)] != 0)
      p.cc[{p.BB[static_cast<std::size_t>(i - 1)], i}] = uniform_vector(rng, -0.3, 0.3);
    p.ce.push_back(p.SE.back() ? uniform_vector(rng, -0.2, 0.2) : Eigen::Vector3d::Zero());
    p.Qe.push_back(Eigen::Vector3d::Zero());
  }
  return p;
}

/// A model, its workspace and a pool of random samples, which next() cycles through.
struct Fixture {
  explicit Fixture(const LinkParameters& parameters)
      : model(parameters), data(model), pool(sample_pool(model)) {}
  Model model;
  Data data;
  std::vector<Sample> pool;
  std::size_t i = 0;
  const Sample& next() {
    i = (i + 1) % pool.size();
    return pool[i];
  }
};

}  // namespace spacedyn::bench
