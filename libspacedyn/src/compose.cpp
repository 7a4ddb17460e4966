// Composition: a model fixed on another's body, and a base with new mass properties.
#include "spacedyn/compose.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "compose_map.hpp"
#include "io/urdf_rotation.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/rotation.hpp"

namespace spacedyn {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

[[noreturn]] void fail(const std::string& function, const std::string& rule) {
  throw ModelError(function + ": " + rule);
}

bool finite(const Matrix3d& M) { return M.allFinite(); }
bool finite(const Vector3d& v) { return v.allFinite(); }

void check_rotation(const std::string& function, const std::string& name, const Matrix3d& R) {
  if (!finite(R)) fail(function, name + " is not finite");
  const double error = (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > 1e-9 || R.determinant() < 0.0)
    fail(function, name + " is not a rotation (|R^T R - I| = " + std::to_string(error) +
                       ", det = " + std::to_string(R.determinant()) + ")");
}

// Inertia of a point mass m at r about the origin: m ((r.r) 1 - r r^T).
Matrix3d steiner(double m, const Vector3d& r) {
  return m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
}

// The names Model gives the bodies and joints, written out (so that prefixes and clashes are
// about the names a user sees).
void name_everything(LinkParameters& p) {
  const int n = p.num_q();
  if (p.base_name.empty()) p.base_name = "base";
  if (p.link_names.empty())
    for (int i = 1; i <= n; ++i) p.link_names.push_back("link" + std::to_string(i));
  if (p.joint_names.empty())
    for (int i = 1; i <= n; ++i) p.joint_names.push_back("joint" + std::to_string(i));
}

// Body b's centroid moves by d (old centroid -> new, body frame): every vector of b measured
// from its centroid changes by -d.
void move_centroid(LinkParameters& p, int b, const Vector3d& d) {
  const int n = p.num_q();
  for (int j = 1; j <= n; ++j) {
    const std::size_t k = static_cast<std::size_t>(j - 1);
    if (p.BB[k] != b) continue;
    if (b == 0)
      p.c0[k] -= d;
    else
      p.cc[{b, j}] -= d;
  }
  if (b > 0) {
    const std::size_t k = static_cast<std::size_t>(b - 1);
    p.cc[{b, b}] -= d;
    if (p.SE[k]) p.ce[k] -= d;
  }
  for (FrameParameters& f : p.frames)
    if (f.body == b) f.p_LF -= d;
}

// Body b's mass, inertia and centroid after adding mass m_a with inertia I_a (about its own
// centroid at c_a, body-b axes). Returns the centroid's move.
Vector3d add_mass(LinkParameters& p, int b, double m_a, const Vector3d& c_a, const Matrix3d& I_a) {
  double& m = b == 0 ? p.m0 : p.m[static_cast<std::size_t>(b - 1)];
  Matrix3d& I = b == 0 ? p.inertia0 : p.inertia[static_cast<std::size_t>(b - 1)];
  const double total = m + m_a;
  const Vector3d d = total > 0.0 ? Vector3d(m_a / total * c_a) : Vector3d::Zero();
  // parallel-axis theorem about the joint centroid d
  I = I + steiner(m, d) + I_a + steiner(m_a, c_a - d);
  m = total;
  return d;
}

}  // namespace

LinkParameters with_base_mass(const LinkParameters& parameters, double m0, const Vector3d& p_BG,
                              const Matrix3d& I_G) {
  const std::string function = "with_base_mass";
  if (!std::isfinite(m0)) fail(function, "mass is not finite");
  if (!finite(p_BG)) fail(function, "centroid p_BG is not finite");
  if (!finite(I_G)) fail(function, "inertia I_G is not finite");
  LinkParameters p = parameters;
  p.m0 = m0;
  p.inertia0 = I_G;
  move_centroid(p, 0, p_BG);
  return p;
}

LinkParameters append_model(const LinkParameters& host, const LinkParameters& arm,
                            const Mount& mount) {
  detail::MountMap map;
  return detail::append_model(host, arm, mount, map);
}

LinkParameters detail::append_model(const LinkParameters& host, const LinkParameters& arm,
                                    const Mount& mount, MountMap& map) {
  const std::string function = "append_model";
  check_rotation(function, "R_PM", mount.R_PM);
  check_rotation(function, "R_AM", mount.R_AM);
  if (!finite(mount.p_PM)) fail(function, "p_PM is not finite");
  if (!finite(mount.p_AM)) fail(function, "p_AM is not finite");
  const int n_host = host.num_q();
  const int n_arm = arm.num_q();
  auto sized = [&](const LinkParameters& lp, const char* which) {
    const std::size_t n = static_cast<std::size_t>(lp.num_q());
    if (lp.J_type.size() != n || lp.SE.size() != n || lp.m.size() != n || lp.inertia.size() != n ||
        lp.c0.size() != n || lp.ce.size() != n || lp.Qi.size() != n || lp.Qe.size() != n)
      fail(function, std::string("the ") + which + "'s per-link vectors do not all have " +
                         std::to_string(n) + " entries (BB's size)");
  };
  sized(host, "host");
  sized(arm, "mounted model");

  LinkParameters p = host;
  name_everything(p);
  LinkParameters a = arm;
  name_everything(a);

  // parent frame P on host body b: R_bP, p_bP
  int b = -1;
  Matrix3d R_bP = Matrix3d::Identity();
  Vector3d p_bP = Vector3d::Zero();
  if (mount.parent.empty() || mount.parent == p.base_name) b = 0;
  for (int i = 1; i <= n_host && b < 0; ++i)
    if (p.link_names[static_cast<std::size_t>(i - 1)] == mount.parent) b = i;
  for (std::size_t f = 0; f < p.frames.size() && b < 0; ++f) {
    if (p.frames[f].name != mount.parent) continue;
    b = p.frames[f].body;
    R_bP = rpy_to_rotation(p.frames[f].Qf);
    p_bP = p.frames[f].p_LF;
  }
  if (b < 0 || b > n_host)
    fail(function, "parent \"" + mount.parent + "\" is not a body or frame of the host");

  // the mount M and the arm's base frame A in body b (before b's centroid moves)
  const Matrix3d R_bM = R_bP * mount.R_PM;
  const Vector3d p_bM = p_bP + R_bP * mount.p_PM;
  const Matrix3d R_bA = R_bM * mount.R_AM.transpose();
  const Vector3d p_bA = p_bM - R_bA * mount.p_AM;
  const Vector3d d = add_mass(p, b, a.m0, p_bA, R_bA * a.inertia0 * R_bA.transpose());
  move_centroid(p, b, d);
  // from b's new centroid to A's origin
  const Vector3d p_GA = p_bA - d;
  map = MountMap{b, R_bA, p_GA, d, n_host};

  const std::string& pre = mount.prefix;
  p.frames.push_back(
      FrameParameters{pre + a.base_name, b, p_bM - d, urdf_detail::spacedyn_rpy(R_bM)});
  for (const FrameParameters& f : a.frames) {
    FrameParameters g = f;
    g.name = pre + f.name;
    if (f.body == 0) {
      g.body = b;
      g.p_LF = p_GA + R_bA * f.p_LF;
      g.Qf = urdf_detail::spacedyn_rpy(R_bA * rpy_to_rotation(f.Qf));
    } else {
      g.body = f.body + n_host;
    }
    p.frames.push_back(std::move(g));
  }

  for (int i = 1; i <= n_arm; ++i) {
    const std::size_t k = static_cast<std::size_t>(i - 1);
    const int new_i = n_host + i;
    const bool on_base = a.BB[k] == 0;
    p.BB.push_back(on_base ? b : a.BB[k] + n_host);
    p.J_type.push_back(a.J_type[k]);
    p.SE.push_back(a.SE[k]);
    p.m.push_back(a.m[k]);
    p.inertia.push_back(a.inertia[k]);
    p.ce.push_back(a.ce[k]);
    p.Qe.push_back(a.Qe[k]);
    p.link_names.push_back(pre + a.link_names[k]);
    p.joint_names.push_back(pre + a.joint_names[k]);
    p.Qi.push_back(on_base ? urdf_detail::spacedyn_rpy(R_bA * rpy_to_rotation(a.Qi[k])) : a.Qi[k]);
    // the joint's position on its parent: c0 on the base, cc(parent, i) on a link
    const Vector3d on_b = p_GA + R_bA * a.c0[k];
    p.c0.push_back(on_base && b == 0 ? on_b : Vector3d::Zero());
    if (on_base && b > 0) p.cc[{b, new_i}] = on_b;
  }
  for (const auto& [key, v] : a.cc) {
    const auto [i, j] = key;
    if (i >= 1 && i <= n_arm && j >= 1 && j <= n_arm) p.cc[{i + n_host, j + n_host}] = v;
  }
  if (!a.joint_limits.empty() || !p.joint_limits.empty()) {
    p.joint_limits.resize(static_cast<std::size_t>(n_host));
    for (int i = 1; i <= n_arm; ++i)
      p.joint_limits.push_back(
          a.joint_limits.empty() ? std::nullopt : a.joint_limits[static_cast<std::size_t>(i - 1)]);
  }
  if (!a.mimic.empty() || !p.mimic.empty()) {
    p.mimic.resize(static_cast<std::size_t>(n_host));
    for (int i = 1; i <= n_arm; ++i) {
      std::optional<Mimic> m =
          a.mimic.empty() ? std::nullopt : a.mimic[static_cast<std::size_t>(i - 1)];
      if (m) m->joint += n_host;
      p.mimic.push_back(m);
    }
  }

  for (const std::string& bad : {check_names(p), check_joints(p), check_frames(p)})
    if (!bad.empty())
      fail(function, bad + (pre.empty() ? " (give the mounted model a prefix)"
                                        : " (mounted with prefix \"" + pre + "\")"));
  return p;
}

}  // namespace spacedyn
