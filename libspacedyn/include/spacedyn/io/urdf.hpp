#pragma once
// URDF model files: import into SpaceDyn link parameters (free-floating or fixed
// base), export from them. The mapping and every refusal rule: docs/urdf.md.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "spacedyn/model.hpp"

namespace spacedyn {

/// How a URDF file becomes a SpaceDyn link tree.
struct UrdfOptions {
  /// false: the base (root link, or the child of a massless root's `floating`
  /// joint) floats freely with its own mass and inertia; true: it is fixed.
  bool fixed_base = false;
  /// URDF link names (moving links or links merged by fixed joints) that carry
  /// the end points, at most one per moving body; empty: every leaf link.
  std::vector<std::string> end_points;
  /// Gravity in the inertial frame [m/s^2] (URDF has none); default zero (orbit).
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  /// What to do with a body (a moving link with the links fixed to it, or the base) whose
  /// merged inertia is not physical: Warn (default; UrdfImport::warnings), Repair or Strict
  /// (docs/urdf.md, "What each feature gets").
  InertiaPolicy inertia = InertiaPolicy::Warn;
};

/// One URDF joint that became SpaceDyn joint i (entry i-1).
struct UrdfJoint {
  std::string name;
  std::string type;                                 ///< "revolute", "continuous" or "prismatic"
  std::string parent;                               ///< parent URDF link
  std::string child;                                ///< child URDF link (SpaceDyn link i)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the child link frame
  bool has_limits = false;  ///< revolute and prismatic joints; continuous joints have none
  double lower = 0.0, upper = 0.0, effort = 0.0,
         velocity = 0.0;  ///< [rad or m], [N m or N], [rad/s or m/s]
  int line = 0;           ///< line of the <joint> element
};

/// One URDF link, kept as a frame fixed on a SpaceDyn body.
struct UrdfFrame {
  std::string name;
  int body = 0;         ///< 0 = the base, i = link i
  bool merged = false;  ///< joined to its body's link by fixed joints
  double mass = 0.0;    ///< this link's own <mass> [kg] (before merging)
  Eigen::Matrix3d R_LF = Eigen::Matrix3d::Identity();  ///< frame axes in the body frame
  Eigen::Vector3d p_LF =
      Eigen::Vector3d::Zero();  ///< body centroid -> frame origin, body frame [m]
  int line = 0;                 ///< line of the <link> element
};

/// The result of importing a URDF file.
struct UrdfImport {
  /// passes Model's validation; its frames are the links merged by fixed joints (file order)
  LinkParameters parameters;
  std::string source;                   ///< file name (or the source name given)
  std::string robot_name;               ///< <robot name>
  std::vector<UrdfJoint> joints;        ///< joint i at [i-1]
  std::vector<UrdfFrame> frames;        ///< every URDF link except a dropped world link, file order
  std::vector<std::string> end_points;  ///< URDF link (frame) of end point k
  std::vector<std::string> notes;  ///< merges and assumptions the loader made, one sentence each
  /// Bodies whose merged inertia is not physical (InertiaPolicy Warn or Repair), each with the
  /// file, the line of its <inertia> (or <link>), the link, the rule and the numbers.
  std::vector<InertiaWarning> warnings;
};

/// Reads a URDF file; see import_urdf_string. Throws InputError when the file cannot be read
/// (only regular files of at most 256 MiB are read), ModelError for its content.
UrdfImport import_urdf_file(const std::string& path, const UrdfOptions& options = {});

/// Parses URDF text with urdfdom after a TinyXML2 pass that checks structure
/// and physics (docs/urdf.md lists the rules; non-physical inertias follow
/// options.inertia). Throws one ModelError holding
/// every problem found, one per line, each "<source>:<line>: <element> '<name>':
/// <rule>"; with several problems the first line is "<source>: N problems".
/// Never prints (urdfdom's console output is captured).
UrdfImport import_urdf_string(const std::string& xml, const std::string& source_name,
                              const UrdfOptions& options = {});

/// Names and limits to write with export_urdf (all optional).
struct UrdfExportOptions {
  std::string robot_name;  ///< default: parameters.name, else "robot"
  /// per joint: name, type, limits, overriding the parameters' joint_names and joint_limits;
  /// empty (the default): those of the parameters (default "joint<i>", continuous or
  /// prismatic without limits)
  std::vector<UrdfJoint> joints;
  /// per end point: frame link name; default (or when it is the carrying link's own name)
  /// "<link>_end_point"
  std::vector<std::string> end_point_names;
};

/// Export options that keep an import's robot name and end-point names (its joint names,
/// types and limits are in import.parameters, which export_urdf reads by default).
UrdfExportOptions export_options(const UrdfImport& import);

/// URDF text of `parameters` (TinyXML2): the base link at the base centroid
/// with the base axes, each link frame at its joint point with SpaceDyn's link
/// axes (axis "0 0 1"), inertials at the centroids, each end point and each named frame a
/// massless link on a fixed joint (per body one chain, the end point last; an end point with a
/// frame's pose is that frame's link; docs/urdf.md, "Export"). Importing it gives the same
/// parameters, frames and end points (to rounding).
/// The base type and gravity are not part of URDF. Throws ModelError if the
/// parameters are invalid or names collide.
std::string export_urdf(const LinkParameters& parameters, const UrdfExportOptions& options = {});

/// Writes export_urdf to a file atomically, as write_link_parameters; throws OutputError
/// naming the path on I/O failure, leaving an existing file unchanged.
void write_urdf_file(const LinkParameters& parameters, const std::string& path,
                     const UrdfExportOptions& options = {});

}  // namespace spacedyn
