#pragma once
// The validity rules of a rigid body's inertia and their tolerances, shared by Model and the
// URDF import; each caller turns a failed rule into its own message.
#include <Eigen/Core>
#include <cmath>

namespace spacedyn::detail {

/// Relative tolerance of symmetry and of the triangle inequality (and of a URDF <inertia>'s
/// semi-definiteness).
inline constexpr double kInertiaTolerance = 1e-9;
/// Relative tolerance of (semi-)definiteness and of the moment about a joint axis.
inline constexpr double kDefiniteTolerance = 1e-12;

enum class InertiaRule {
  None,             ///< every rule holds
  NotFinite,        ///< a NaN or infinite entry
  Zero,             ///< zero where a positive-definite inertia is required
  NotSymmetric,     ///< I(row, col) and I(col, row) differ
  NotDefinite,      ///< not positive definite
  NotSemiDefinite,  ///< not positive semi-definite
  Triangle,         ///< principal moments break the triangle inequality
};

/// Which rule failed first, with the numbers a message shows.
struct InertiaCheck {
  InertiaRule failed = InertiaRule::None;
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();  ///< principal moments, ascending
  Eigen::Index row = 0, col = 0;                      ///< the least symmetric pair
  bool ok() const { return failed == InertiaRule::None; }
};

/// Principal moments (ascending) of a symmetric 3x3 matrix (its lower triangle is read).
Eigen::Vector3d principal_moments(const Eigen::Matrix3d& I);

/// Model's rules for an inertia about the centroid: finite; symmetric to kInertiaTolerance of
/// its largest entry; positive definite, or with point_mass_ok semi-definite (zero is a point
/// mass, rank one a thin rod), to kDefiniteTolerance of that entry; principal moments obeying
/// the triangle inequality to kInertiaTolerance.
InertiaCheck check_inertia(const Eigen::Matrix3d& I, bool point_mass_ok);

/// The rules for a URDF <inertia> (symmetric by construction): positive semi-definite and the
/// triangle inequality, both to kInertiaTolerance of its largest principal moment.
InertiaCheck check_urdf_inertia(const Eigen::Matrix3d& I);

/// Model's rule for a free-floating base: positive definite to kDefiniteTolerance of its
/// largest entry.
bool positive_definite(const Eigen::Matrix3d& I);

/// A body's moment of inertia about a joint axis and the size it is compared with.
struct AxisMoment {
  double moment = 0.0;  ///< Izz + m (x^2 + y^2)
  double size = 0.0;    ///< from body_size
  bool finite() const { return std::isfinite(moment) && std::isfinite(size); }
  /// The rule: positive, to kDefiniteTolerance of size.
  bool positive() const { return moment > kDefiniteTolerance * size; }
};

/// The size of a body of mass m, inertia I about its centroid c (any axes): max |I_ij| + m |c|^2.
double body_size(const Eigen::Matrix3d& I, const Eigen::Vector3d& c, double m);

/// The moment about the z axis through the origin of a body of mass m, inertia I about its
/// centroid r, both in axes whose z is the joint axis.
AxisMoment moment_about_axis(const Eigen::Matrix3d& I, const Eigen::Vector3d& r, double m,
                             double size);

}  // namespace spacedyn::detail
