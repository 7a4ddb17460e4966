// The inertia validity rules (inertia_rules.hpp).
#include "inertia_rules.hpp"

#include <Eigen/Eigenvalues>

namespace spacedyn::detail {

namespace {

// The smallest principal moment against kDefiniteTolerance of scale.
bool definite(const Eigen::Vector3d& moments, double scale, bool semi) {
  return semi ? !(moments(0) < -kDefiniteTolerance * scale)
              : moments(0) > kDefiniteTolerance * scale;
}

InertiaCheck failed(InertiaRule rule, InertiaCheck check) {
  check.failed = rule;
  return check;
}

}  // namespace

Eigen::Vector3d principal_moments(const Eigen::Matrix3d& I) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
}

InertiaCheck check_inertia(const Eigen::Matrix3d& I, bool point_mass_ok) {
  InertiaCheck check;
  if (!I.allFinite()) return failed(InertiaRule::NotFinite, check);
  const double scale = I.cwiseAbs().maxCoeff();
  if (scale == 0.0) return point_mass_ok ? check : failed(InertiaRule::Zero, check);
  if ((I - I.transpose()).cwiseAbs().maxCoeff(&check.row, &check.col) > kInertiaTolerance * scale)
    return failed(InertiaRule::NotSymmetric, check);
  check.moments = principal_moments(I);
  const Eigen::Vector3d& ev = check.moments;
  if (!definite(ev, scale, point_mass_ok))
    return failed(point_mass_ok ? InertiaRule::NotSemiDefinite : InertiaRule::NotDefinite, check);
  if (ev(0) + ev(1) < ev(2) * (1.0 - kInertiaTolerance))
    return failed(InertiaRule::Triangle, check);
  return check;
}

InertiaCheck check_urdf_inertia(const Eigen::Matrix3d& I) {
  InertiaCheck check;
  check.moments = principal_moments(I);
  const Eigen::Vector3d& ev = check.moments;
  const double tol = kInertiaTolerance * ev.cwiseAbs().maxCoeff();
  if (ev(0) < -tol) return failed(InertiaRule::NotSemiDefinite, check);
  if (ev(0) + ev(1) < ev(2) - tol) return failed(InertiaRule::Triangle, check);
  return check;
}

bool positive_definite(const Eigen::Matrix3d& I) {
  const double scale = I.cwiseAbs().maxCoeff();
  return scale > 0.0 && definite(principal_moments(I), scale, false);
}

double body_size(const Eigen::Matrix3d& I, const Eigen::Vector3d& c, double m) {
  return I.cwiseAbs().maxCoeff() + m * c.squaredNorm();
}

AxisMoment moment_about_axis(const Eigen::Matrix3d& I, const Eigen::Vector3d& r, double m,
                             double size) {
  AxisMoment a;
  a.moment = I(2, 2) + m * (r(0) * r(0) + r(1) * r(1));
  a.size = size;
  return a;
}

}  // namespace spacedyn::detail
