// The inertia and mass-distribution rules (inertia_rules.hpp).
#include "inertia_rules.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "spacedyn/rotation.hpp"

namespace spacedyn::detail {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Eigen::Matrix3d;
using Eigen::Vector3d;

InertiaCheck failed(InertiaRule rule, InertiaCheck check) {
  check.failed = rule;
  return check;
}

std::string number(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

// The spatial inertia (angular; linear) of a body of mass m, inertia I about its centroid c,
// about the origin of c's frame.
Matrix6d spatial_inertia(double m, const Matrix3d& I, const Vector3d& c) {
  Matrix6d S;
  S.topLeftCorner<3, 3>() = I + m * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  S.topRightCorner<3, 3>() = m * skew(c);
  S.bottomLeftCorner<3, 3>() = -m * skew(c);
  S.bottomRightCorner<3, 3>() = m * Matrix3d::Identity();
  return S;
}

// A child's spatial inertia (at its joint point, its axes) at its parent's joint point in the
// parent's axes: the child frame has axes E and origin r there (X' (B I B') X).
Matrix6d to_parent(const Matrix6d& I, const Matrix3d& E, const Vector3d& r) {
  Matrix6d B = Matrix6d::Zero();
  B.topLeftCorner<3, 3>() = E;
  B.bottomRightCorner<3, 3>() = E;
  Matrix6d X = Matrix6d::Identity();
  X.bottomLeftCorner<3, 3>() = -skew(r);
  return X.transpose() * (B * I * B.transpose()) * X;
}

// The smallest ratio of an unpivoted LDL' pivot of A to the same diagonal entry of the
// composite C (linear rows first, so that the pivots of C itself are the mass and then the
// rotational inertia about the system centroid); the first pivot that is not positive stops
// it (0 if C's entry is not positive). A is scaled by C's diagonal first, so that the pivots
// are the ratios and no product overflows.
double smallest_pivot_ratio(const Matrix6d& A, const Matrix6d& C) {
  const int order[6] = {3, 4, 5, 0, 1, 2};
  Eigen::Matrix<double, 6, 1> scale;
  for (int i = 0; i < 6; ++i) {
    const double c = C(order[i], order[i]);
    if (!(c > 0.0)) return 0.0;
    scale(i) = 1.0 / std::sqrt(c);
  }
  Matrix6d a;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) = A(order[i], order[j]) * scale(i) * scale(j);
  double ratio = 1.0;
  for (int k = 0; k < 6; ++k) {
    const double pivot = a(k, k);
    ratio = std::min(ratio, pivot);
    if (!(pivot > 0.0)) return ratio;
    for (int i = k + 1; i < 6; ++i)
      for (int j = k + 1; j < 6; ++j) a(i, j) -= a(i, k) * (a(k, j) / pivot);
  }
  return ratio;
}

}  // namespace

Vector3d principal_moments(const Matrix3d& I) {
  return Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
}

double body_scale(double m, const Vector3d& moments) {
  return std::max(0.5 * moments.cwiseAbs().sum(), m * kMinBodySize * kMinBodySize);
}

InertiaCheck check_inertia(double m, const Matrix3d& I) {
  InertiaCheck check;
  if (!I.allFinite()) return failed(InertiaRule::NotFinite, check);
  const double largest = I.cwiseAbs().maxCoeff();
  if (largest == 0.0) return check;
  if ((I - I.transpose()).cwiseAbs().maxCoeff(&check.row, &check.col) >
      kSymmetryTolerance * largest)
    return failed(InertiaRule::NotSymmetric, check);
  check.moments = principal_moments(I);
  if (m == 0.0) return failed(InertiaRule::MasslessWithInertia, check);
  const Vector3d& ev = check.moments;
  check.tolerance = kPhysicalTolerance * body_scale(m, ev);
  if (ev(0) < -check.tolerance) return failed(InertiaRule::NotSemiDefinite, check);
  if (ev(0) + ev(1) < ev(2) - check.tolerance) return failed(InertiaRule::Triangle, check);
  return check;
}

std::string describe(const InertiaCheck& check) {
  const Vector3d& ev = check.moments;
  const std::string moments = "principal moments " + number(ev(0)) + ", " + number(ev(1)) + ", " +
                              number(ev(2)) + " kg m^2";
  if (check.failed == InertiaRule::NotSemiDefinite)
    return "I1 = " + number(ev(0)) + " kg m^2 < 0 (" + moments + ", tolerance " +
           number(check.tolerance) + ")";
  if (check.failed == InertiaRule::Triangle) {
    const double shortfall = ev(0) + ev(1) - ev(2);
    return "I1 + I2 - I3 = " + number(shortfall) + " kg m^2, " +
           number(100.0 * -shortfall / ev(2)) + " % of I3 (" + moments + ", tolerance " +
           number(check.tolerance) + ")";
  }
  return "";
}

Matrix3d balanced_inertia(const Matrix3d& I) {
  return std::max(0.0, I.trace() / 3.0) * Matrix3d::Identity();
}

std::string describe(const TreeProblem& pr, const std::string& joint, const std::string& child) {
  const std::string singular = ": the mass matrix would be singular";
  if (pr.indefinite()) {
    const std::string why =
        ": the mass matrix would not be positive definite, because of a non-physical inertia "
        "(see the warnings; InertiaPolicy::Repair, --inertia repair, replaces it)";
    if (pr.kind == TreeProblem::ZeroMoment)
      return "what " + joint + " moves has a negative moment of inertia about the joint axis " +
             "at q = 0 (" + number(pr.value) + " kg m^2)" + why;
    if (pr.kind == TreeProblem::Redundant && pr.body > 0)
      return "at q = 0 the motion of " + joint + " has a negative articulated moment (" +
             number(pr.value) + " of " + number(pr.scale) + " kg m^2)" + why;
    return std::string(pr.kind == TreeProblem::SingularSystem
                           ? "the free-floating system's inertia is not positive definite"
                           : "the free-floating base's articulated inertia is not positive "
                             "definite at q = 0") +
           why;
  }
  switch (pr.kind) {
    case TreeProblem::NoSystemMass:
      return "the system has no mass (every mass is 0)" + singular;
    case TreeProblem::NoSubtreeMass:
      return "has no mass, and neither has anything it carries: " + joint + " moves nothing" +
             singular;
    case TreeProblem::ZeroMoment:
      return "what " + joint + " moves (this link and all it carries) has no moment of inertia " +
             "about the joint axis at q = 0 (" + number(pr.value) + " kg m^2, scale " +
             number(pr.scale) + " kg m^2: point masses or a rod on the axis)" + singular;
    case TreeProblem::SingularSystem:
      return "the free-floating system's inertia is singular (all its mass is one point or lies "
             "on one line)" +
             singular + "; load it with a fixed base";
    case TreeProblem::Redundant:
      if (pr.body == 0)
        return "the free-floating base has a motion that no inertia resists at q = 0" +
               (child.empty() ? std::string(" (a massless base whose joints repeat its motion)")
                              : " (a massless base turning with its only joint, " + child + ")") +
               singular + "; give the base mass and inertia, or load it with a fixed base";
      return "at q = 0 the motion of " + joint +
             " meets no inertia once the other joints move freely (articulated moment " +
             number(pr.value) + " of " + number(pr.scale) +
             " kg m^2: a massless link between joints whose axes coincide?)" + singular;
  }
  return "";
}

std::vector<TreeProblem> check_mass_distribution(const LinkParameters& p) {
  const int n = p.num_q();
  std::vector<TreeProblem> problems;
  double total = p.m0;
  for (const double m : p.m) total += m;
  if (!std::isfinite(total)) return problems;
  if (!(total > 0.0)) return {TreeProblem{TreeProblem::NoSystemMass, 0, 0.0, 0.0, -1}};
  const auto cc = [&](int i, int j) -> Vector3d {
    const auto it = p.cc.find({i, j});
    return it == p.cc.end() ? Vector3d::Zero() : it->second;
  };
  // each body's spatial inertia at its joint point (the base: its centroid), its own axes
  std::vector<Matrix6d> composite(n + 1), articulated;
  composite[0] = spatial_inertia(p.m0, p.inertia0, Vector3d::Zero());
  for (int i = 1; i <= n; ++i)
    composite[i] = spatial_inertia(p.m[i - 1], p.inertia[i - 1], -cc(i, i));
  articulated = composite;
  const auto axis_of = [&](int i) { return p.J_type[i - 1] == 'P' ? 5 : 2; };
  const auto place = [&](int i, Matrix3d& E, Vector3d& r) {
    const int bb = p.BB[i - 1];
    E = rpy_to_rotation(p.Qi[i - 1]);
    r = (bb == 0 ? p.c0[i - 1] : cc(bb, i)) - (bb == 0 ? Vector3d::Zero() : cc(bb, bb));
  };
  // composite (subtree) inertias, leaves first (children have larger indices)
  for (int i = n; i >= 1; --i) {
    Matrix3d E;
    Vector3d r;
    place(i, E, r);
    composite[p.BB[i - 1]] += to_parent(composite[i], E, r);
  }
  for (const Matrix6d& c : composite)
    if (!c.allFinite()) return {};
  for (int i = 1; i <= n; ++i) {
    const Matrix6d& c = composite[i];
    const double mass = c(5, 5);
    if (!(mass > 0.0)) {
      problems.push_back({TreeProblem::NoSubtreeMass, i, 0.0, 0.0, -1});
      continue;
    }
    if (axis_of(i) == 5) continue;
    const double scale =
        std::max(0.5 * c.topLeftCorner<3, 3>().trace(), mass * kMinBodySize * kMinBodySize);
    if (!(c(2, 2) > kSingularTolerance * scale))
      problems.push_back({TreeProblem::ZeroMoment, i, c(2, 2), scale, -1});
  }
  if (p.base == BaseType::Free) {
    const double ratio = smallest_pivot_ratio(composite[0], composite[0]);
    if (!(ratio > kSingularTolerance))
      problems.push_back({TreeProblem::SingularSystem, 0, ratio, 1.0, -1});
  }
  if (!problems.empty()) return problems;
  // the articulated-body recursion at q = 0: D_i = S' IA_i S against S' Ic_i S
  for (int i = n; i >= 1; --i) {
    const int s = axis_of(i);
    const Matrix6d& IA = articulated[i];
    const double D = IA(s, s), Dc = composite[i](s, s);
    if (!std::isfinite(D)) return {};
    if (!(D > kSingularTolerance * Dc)) return {TreeProblem{TreeProblem::Redundant, i, D, Dc, -1}};
    const Eigen::Matrix<double, 6, 1> U = IA.col(s);
    const Matrix6d P = IA - U * (U.transpose() / D);
    Matrix3d E;
    Vector3d r;
    place(i, E, r);
    articulated[p.BB[i - 1]] += to_parent(P, E, r);
  }
  const double ratio =
      p.base == BaseType::Free ? smallest_pivot_ratio(articulated[0], composite[0]) : 1.0;
  if (!(ratio > kSingularTolerance)) {
    int children = 0, child = -1;
    for (int i = 1; i <= n; ++i)
      if (p.BB[i - 1] == 0) ++children, child = i;
    return {TreeProblem{TreeProblem::Redundant, 0, ratio, 1.0, children == 1 ? child : -1}};
  }
  return {};
}

}  // namespace spacedyn::detail
