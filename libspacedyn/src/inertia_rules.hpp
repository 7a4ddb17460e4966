#pragma once
// The validity rules of rigid-body inertias and of the link tree's mass distribution, and
// their tolerances, shared by Model and the URDF import; each caller turns a failed rule into
// its own message. The one place the tolerances are defined (docs/conventions.md, "Inertia
// rules" repeats them).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "spacedyn/model.hpp"

namespace spacedyn::detail {

/// The smallest size a body is measured with [m]: a body's size L is its radius of gyration
/// sqrt((|I1| + |I2| + |I3|) / (2 m)) (principal moments I1 <= I2 <= I3 about its centroid), at
/// least this.
inline constexpr double kMinBodySize = 1e-3;
/// Tolerance of the physical rules (positive semi-definite, triangle inequality), relative to
/// the body's scale m L^2 = max((|I1| + |I2| + |I3|) / 2, m kMinBodySize^2) [kg m^2].
inline constexpr double kPhysicalTolerance = 1e-5;
/// Relative tolerance of symmetry, against the largest |entry|.
inline constexpr double kSymmetryTolerance = 1e-9;
/// Relative tolerance of "zero" for the mass matrix rules: a subtree's moment about its joint
/// axis against its scale, an articulated pivot against the composite one (a few hundred
/// rounding errors: long lever arms make composite pivots large, so a legitimate articulated
/// pivot of a 30,000-link chain is 1e-9 of its composite one).
inline constexpr double kSingularTolerance = 1e-13;

enum class InertiaRule {
  None,                 ///< every rule holds
  NotFinite,            ///< a NaN or infinite entry
  NotSymmetric,         ///< I(row, col) and I(col, row) differ
  MasslessWithInertia,  ///< m = 0 but I != 0
  NotSemiDefinite,      ///< a principal moment below -tolerance (non-physical)
  Triangle,             ///< I1 + I2 < I3 - tolerance (non-physical)
};

/// Which rule failed first, with the numbers a message shows.
struct InertiaCheck {
  InertiaRule failed = InertiaRule::None;
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();  ///< principal moments, ascending
  double tolerance = 0.0;                             ///< of the physical rules [kg m^2]
  Eigen::Index row = 0, col = 0;                      ///< the least symmetric pair
  bool ok() const { return failed == InertiaRule::None; }
  /// The dynamics are defined but the body is not a rigid body: a warning (InertiaPolicy).
  bool non_physical() const {
    return failed == InertiaRule::NotSemiDefinite || failed == InertiaRule::Triangle;
  }
};

/// Principal moments (ascending) of a symmetric 3x3 matrix (its lower triangle is read).
Eigen::Vector3d principal_moments(const Eigen::Matrix3d& I);

/// m L^2 of a body of mass m with principal moments `moments` (see kPhysicalTolerance).
double body_scale(double m, const Eigen::Vector3d& moments);

/// The rules for an inertia I about the centroid of a body of mass m >= 0: finite; symmetric
/// (kSymmetryTolerance); zero if m = 0; then the physical rules within kPhysicalTolerance of
/// body_scale: I1 >= -tolerance, I1 + I2 >= I3 - tolerance. Zero (a point mass) and rank one
/// (a thin rod) are physical.
InertiaCheck check_inertia(double m, const Eigen::Matrix3d& I);

/// The numbers of a non-physical check, e.g. "I1 + I2 - I3 = -3.2e-05 kg m^2, 3.1 % of I3
/// (principal moments 0.000249, 0.0003056, 0.0008384 kg m^2)"; "" when it passed.
std::string describe(const InertiaCheck& check);

/// MuJoCo's balanceinertia: the three principal moments replaced by their mean, I' = max(0,
/// tr(I) / 3) 1 (a negative mean, possible only with negative moments, becomes a point mass).
/// Applied only to non-physical inertias; the trace (the mean moment) is kept.
Eigen::Matrix3d balanced_inertia(const Eigen::Matrix3d& I);

/// What makes the mass matrix singular at q = 0, found by check_mass_distribution.
struct TreeProblem {
  enum Kind {
    NoSystemMass,    ///< the whole system has no mass
    NoSubtreeMass,   ///< a moving subtree has no mass
    ZeroMoment,      ///< a revolute subtree has no moment about its joint axis
    SingularSystem,  ///< free base: the system's composite inertia is singular
    Redundant,       ///< a joint's motion (body >= 1) or a base motion (body 0) meets no inertia
  };
  Kind kind = NoSystemMass;
  int body = 0;        ///< the body whose joint (or, 0, the free base) the rule is about
  double value = 0.0;  ///< the moment [kg m^2] or mass [kg] found, or a pivot ratio (base)
  double scale = 0.0;  ///< what it was compared with (1 for a ratio)
  int child = -1;      ///< Redundant at the base: the base's only child, else -1
  /// Clearly negative, not zero: a non-physical inertia makes HH indefinite.
  bool indefinite() const { return value < -kSingularTolerance * scale; }
};

/// The rule a TreeProblem broke, as a message says it after "<element>: "; `joint` names the
/// problem body's joint (e.g. "joint 'elbow'"), `child` the base's only child's.
std::string describe(const TreeProblem& problem, const std::string& joint,
                     const std::string& child);

/// The rules that the mass matrix is positive definite at q = 0, on parameters whose values
/// Model has checked (sizes, topology, finite, masses >= 0): the system has mass; each moving
/// subtree has mass and, for a revolute joint, a moment about its axis above kSingularTolerance
/// of its scale (ZeroMoment); a free base's system composite inertia is positive definite;
/// then the articulated-body recursion at q = 0 (Featherstone's ABA, whose pivots are those of
/// HH's block LDL' factorisation) finds no pivot below kSingularTolerance of the composite
/// one (Redundant: a massless body whose motion another joint repeats). Returns every subtree
/// problem, else the first articulated one, else nothing; also nothing if a value overflows
/// (Model's overflow checks report that). O(n) time and memory.
std::vector<TreeProblem> check_mass_distribution(const LinkParameters& p);

}  // namespace spacedyn::detail
