#pragma once
// The link-tree model (SpaceDyn's LP): link parameters in, validated Model out.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace spacedyn {

enum class JointType { Revolute, Prismatic };
enum class BaseType { Free, Fixed };

/// A joint's limits as a model file gives them (URDF's <limit>). Kept for users and for
/// export; the engine does not enforce them. Finite, lower <= upper; a negative effort or
/// velocity is a limit that is not enforced (SDF's reading; published URDFs write -1).
struct JointLimits {
  double lower = 0.0;     ///< lowest position [rad or m]
  double upper = 0.0;     ///< highest position [rad or m]
  double effort = 0.0;    ///< largest effort [N m or N]; negative: not enforced
  double velocity = 0.0;  ///< largest rate [rad/s or m/s]; negative: not enforced
  bool operator==(const JointLimits& o) const {
    return lower == o.lower && upper == o.upper && effort == o.effort && velocity == o.velocity;
  }
  bool operator!=(const JointLimits& o) const { return !(*this == o); }
};

/// A mimic joint (URDF's <mimic>): joint i is driven by joint `joint` as
/// q_i = multiplier q_joint + offset, so it has no coordinate of its own (Model::num_q counts
/// the independent joints only). Chains (a mimic of a mimic) are allowed, cycles are not.
struct Mimic {
  int joint = 0;            ///< the joint followed, 1..n, not i itself
  double multiplier = 1.0;  ///< finite [1, or m/rad, rad/m between a prismatic and a revolute]
  double offset = 0.0;      ///< finite [rad or m]
  bool operator==(const Mimic& o) const {
    return joint == o.joint && multiplier == o.multiplier && offset == o.offset;
  }
  bool operator!=(const Mimic& o) const { return !(*this == o); }
};

/// A named frame fixed on a body (a tool flange, a camera, a URDF link merged by a fixed
/// joint): frame F of docs/conventions.md, given in the body frame L as an end point is.
struct FrameParameters {
  std::string name;                                ///< unique among the frames and the bodies
  int body = 0;                                    ///< 0 = the base, i = link i
  Eigen::Vector3d p_LF = Eigen::Vector3d::Zero();  ///< body centroid -> frame origin, L [m]
  /// frame axes in L as (roll, pitch, yaw) [rad]: R_LF = Rx Ry Rz (as Qe)
  Eigen::Vector3d Qf = Eigen::Vector3d::Zero();
};

/// SpaceDyn's link parameters (the `LP` struct), as a user writes them.
/// Links are numbered 1..n as in SpaceDyn; index k of every per-link vector is
/// link k+1. Units SI. Frames: the axes of link frame i are those of joint i
/// (joint axis = local z); vectors of link i are measured from its centroid.
struct LinkParameters {
  std::string name;  ///< model name (free text)
  BaseType base = BaseType::Free;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< [m/s^2], inertial frame

  std::vector<int> BB;  ///< parent of link i (0 = base), BB[i] < i; size n
  std::string J_type;   ///< 'R' (revolute) or 'P' (prismatic) per link; size n
  std::vector<int> SE;  ///< 1 if link i carries an end point, else 0; size n

  double m0 = 0.0;  ///< base mass [kg]
  Eigen::Matrix3d inertia0 =
      Eigen::Matrix3d::Zero();           ///< base inertia about its centroid, base frame [kg m^2]
  std::vector<double> m;                 ///< link masses [kg]; size n
  std::vector<Eigen::Matrix3d> inertia;  ///< link inertias about centroid, link frame; size n

  std::vector<Eigen::Vector3d>
      c0;  ///< base centroid -> joint i, base frame (only for BB[i] = 0); size n
  std::vector<Eigen::Vector3d>
      ce;  ///< centroid of link i -> its end point, link frame (only if SE[i]); size n
  std::vector<Eigen::Vector3d>
      Qi;  ///< parent-to-link rotation at q = 0 as (roll, pitch, yaw) [rad]; size n
  std::vector<Eigen::Vector3d>
      Qe;  ///< link-to-end-point rotation as (roll, pitch, yaw) [rad]; size n
  /// cc(i, j): centroid of link i -> joint j, link-i frame, keyed by 1-based (i, j).
  /// Only (i, i) and (BB[j], j) are meaningful; a missing entry is zero (as in SpaceDyn).
  std::map<std::pair<int, int>, Eigen::Vector3d> cc;

  std::vector<std::string> link_names;  ///< optional; size n or empty ("link1", ...)
  std::string base_name;                ///< optional; empty means "base"

  /// Joint metadata (optional, not used by the algorithms). joint_names: size n or empty
  /// ("joint1", ...). joint_limits: size n or empty (no joint has limits); an entry without
  /// a value is a joint without limits. The type a model file gives a joint follows from
  /// J_type and the limits: 'R' with limits is "revolute", 'R' without is "continuous",
  /// 'P' is "prismatic" (Model::joint_type_name).
  std::vector<std::string> joint_names;
  std::vector<std::optional<JointLimits>> joint_limits;
  /// Named frames (optional), any number per body, in any order (Model::frames keeps it).
  std::vector<FrameParameters> frames;
  /// Mimic joints (optional): size n or empty; entry i-1 holds joint i's Mimic, or no value
  /// for an independent joint (docs/conventions.md, "Mimic joints").
  std::vector<std::optional<Mimic>> mimic;

  /// Joints (one per link), mimic joints included; Model::num_q counts the independent ones.
  int num_q() const { return static_cast<int>(BB.size()); }
};

/// The body names' rule, checked by Model's constructor and by the JSON reader: every
/// entry of link_names (when given) and base_name (when given; empty means "base") is
/// non-empty, valid UTF-8 without control characters (no byte below 0x20, no 0x7f: no NUL,
/// newline or tab), and all body names (base included) differ. Returns an empty string if
/// valid, else a message naming the body, e.g. "link 3: name is empty" or
/// "link 5: name \"arm\" is also the name of link 2".
std::string check_names(const LinkParameters& parameters);

/// The limits' rule: every number finite, lower <= upper (a negative effort or velocity is
/// allowed: not enforced). Returns an empty string if valid, else the rule broken with the
/// offending value, e.g. "lower = 2 > upper = 1" or "velocity is NaN or infinite".
std::string check_joint_limits(const JointLimits& limits);

/// The joint metadata's rule, checked by Model's constructor (the JSON reader and the URDF
/// import check the same rules where the values enter): joint_names and joint_limits have n
/// entries or none; every joint name is non-empty, valid UTF-8 without control characters
/// and differs from the other joints' names (as check_names; joints and bodies are named
/// apart, as in URDF); every limit passes check_joint_limits; mimic has n entries or none, and
/// each Mimic follows another joint 1..n with a finite multiplier and offset, without a cycle.
/// Returns an empty string if valid, else one line naming the joint and the rule, e.g.
/// "joint 3: name is empty", "joint 2: name \"elbow\" is also the name of joint 1",
/// "joint 4: limits: effort = -1 is negative" or
/// "joint 5: mimic: follows joint 6, which follows joint 5 (a cycle)".
std::string check_joints(const LinkParameters& parameters);

/// The frames' rule, checked by Model's constructor: every frame's name is non-empty, valid
/// UTF-8 without control characters, differs from the other frames' names and from every body
/// name; its body is 0..n; p_LF and Qf are finite. Returns an empty string if valid, else one
/// line naming the frame (0-based, as Model::frames) and the rule, e.g.
/// "frame 2 \"tool0\": body 9 is not 0..7" or
/// "frame 3: name \"camera\" is also the name of frame 1".
std::string check_frames(const LinkParameters& parameters);

/// `parameters` with its end points replaced by one at each name, in any order: a named frame
/// (LinkParameters::frames: the end point takes its body, p_LF and Qf as SE, ce, Qe) or a
/// link's name (link_names, default "link<i>": the end point sits on the link's joint point,
/// ce = cc(i, i), with the link axes, Qe = 0, as the URDF export writes a link's frame). At most
/// one per link, none on the base. Other fields are copied; the result is validated by Model.
/// Throws ModelError with one line naming the end point and the rule, e.g.
/// "end point \"cam\": no frame or link of that name",
/// "end point \"bus\": is on the base; end points must be on moving links" or
/// "end point \"tool0\": link \"wrist\" already carries end point \"flange\" (one end point
/// per moving link)".
LinkParameters with_end_points(const LinkParameters& parameters,
                               const std::vector<std::string>& names);

/// A rotation made of quarter turns (a signed permutation): column j is
/// sign[j] times unit axis axis[j]. Lets kinematics compose R_A R by reordering
/// the columns of R_A instead of multiplying.
struct SignedAxes {
  bool valid = false;  ///< the rotation is a signed permutation
  int axis[3] = {0, 1, 2};
  double sign[3] = {1.0, 1.0, 1.0};
};

/// The signed axes of R if every entry is within 1e-15 of 0 or +-1 (then R is
/// rounded to those exact values in place, a change of at most 1e-15), else
/// an invalid SignedAxes and R unchanged.
SignedAxes round_to_signed_axes(Eigen::Matrix3d& R);

/// One end point (SpaceDyn's SE/ce/Qe), numbered by increasing link index.
struct EndPoint {
  int link = 0;  ///< carrying link, 1..n
  Eigen::Vector3d p_LE =
      Eigen::Vector3d::Zero();  ///< link centroid -> end point, link frame [m] (ce)
  Eigen::Matrix3d R_LE = Eigen::Matrix3d::Identity();  ///< end-point frame in link frame (from Qe)
  SignedAxes R_LE_axes;    ///< R_LE as signed axes, when Qe is made of quarter turns
  std::vector<int> chain;  ///< links from the base to `link`, 1-based (j_num)
};

/// One named frame of a Model (FrameParameters, with its rotation).
struct Frame {
  std::string name;
  int body = 0;                                        ///< 0 = the base, i = link i
  Eigen::Vector3d p_LF = Eigen::Vector3d::Zero();      ///< body centroid -> origin, L [m]
  Eigen::Matrix3d R_LF = Eigen::Matrix3d::Identity();  ///< frame axes in L (from Qf)
};

class Model;
namespace detail {
struct ModelCache;  // libspacedyn/src/model_cache.hpp: the fast paths' constants (private)
inline const ModelCache& cache(const Model& model);
}  // namespace detail

/// What loading does with a non-physical inertia: one that is not positive semi-definite or
/// whose principal moments break the triangle inequality I1 + I2 >= I3, beyond the tolerance
/// of docs/conventions.md ("Inertia rules"). The dynamics of such a body are still defined.
enum class InertiaPolicy {
  Warn,    ///< keep it as given and report an InertiaWarning (the default)
  Repair,  ///< replace it by max(0, tr(I) / 3) 1 (MuJoCo's balanceinertia) and report it
  Strict,  ///< refuse it: ModelError
};

/// One non-physical inertia found while loading (InertiaPolicy Warn or Repair).
struct InertiaWarning {
  std::string source;     ///< the file ("" for parameters given in C++)
  int line = 0;           ///< line of its <inertia> or <link> element (0: none)
  std::string element;    ///< e.g. "link 'thigh'" (URDF) or "link 3 'thigh'" (Model)
  int body = 0;           ///< body index: 0 = the base, i = link i
  std::string rule;       ///< "not positive semi-definite" or "triangle inequality"
  std::string detail;     ///< the numbers, e.g. "I1 + I2 - I3 = -3.2e-05 kg m^2, 3.1 % of I3 ..."
  bool repaired = false;  ///< InertiaPolicy::Repair replaced it
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();  ///< principal moments as given [kg m^2]
  Eigen::Vector3d repaired_moments = Eigen::Vector3d::Zero();  ///< after repair [kg m^2]
  /// One line: "<source>:<line>: <element>: inertia <rule>: <detail>" and, if repaired,
  /// "; repaired: principal moments (a, b, c) -> (d, d, d) kg m^2".
  std::string text() const;
};

/// Options of Model's constructor.
struct ModelOptions {
  /// What to do with a non-physical inertia (InertiaPolicy); Warn by default.
  InertiaPolicy inertia = InertiaPolicy::Warn;
  /// true (default): the algorithms take the model's structure fast paths where its constants
  /// allow (all joints revolute on quarter-turn mounts, quarter-turn mounts and end-point frames
  /// as valid SignedAxes, diagonal inertias). false: none is flagged (R_PJ_axes and R_LE_axes
  /// invalid, inertia_diagonal false), so every algorithm runs its
  /// general code on the same constants (R_PJ and R_LE are rounded as with true): the results
  /// agree with the default model's to rounding. For testing the general code on any model
  /// (docs/algorithms.md, "Which fast path runs"); slower.
  bool fast_paths = true;
};

/// An immutable, validated link tree. Bodies are indexed 0..n: body 0 is the
/// base (SpaceDyn's link 0), body i >= 1 is link i, moved by joint i whose
/// coordinate is q(i-1) (q(joint_coordinate(i)) with mimic joints).
class Model {
 public:
  /// Validates the parameters and builds the model. Throws ModelError naming
  /// the link and the rule on bad input: sizes, topology, masses (finite, >= 0), inertias
  /// (finite, symmetric, zero when the mass is), vectors and angles finite, names
  /// (check_names), every derived constant finite (total mass, joint-to-joint offsets,
  /// composite constants; e.g. two masses of 1e308 overflow the total), and a mass matrix
  /// that is positive definite at q = 0 (docs/conventions.md, "Inertia rules": every moving
  /// subtree has mass and a moment about its joint axis; a free base's system is not
  /// singular). Non-physical inertias follow options.inertia (warnings()). O(n depth) time
  /// (each end point's chain is O(depth)), O(n) memory. `options` (ModelOptions) can also
  /// switch the structure fast paths off.
  explicit Model(LinkParameters parameters, ModelOptions options = {});

  /// This model's identity, unique in the process (a counter taken by the constructor)
  /// and kept by copies: Data and ControllerData remember the id of the model they were
  /// made for, and every algorithm checks it (InputError "... was made for another model").
  std::uint64_t id() const { return id_; }

  int num_links() const { return n_; }  ///< n (joints = links besides the base)
  /// Joint coordinates: the independent joints, n minus the mimic joints (n without them).
  int num_q() const { return nq_; }
  /// Generalized velocities: 6 + num_q (free) or num_q (fixed).
  int num_v() const { return nv_; }
  int base_dofs() const { return free_base() ? 6 : 0; }  ///< 6 (free) or 0 (fixed)
  BaseType base_type() const { return base_; }
  bool free_base() const { return base_ == BaseType::Free; }
  int num_endpoints() const { return static_cast<int>(endpoints_.size()); }

  double total_mass() const { return total_mass_; }            ///< derived: m0 + sum m_i [kg]
  const Eigen::Vector3d& gravity() const { return gravity_; }  ///< [m/s^2], inertial

  // Per-body constants, indexed 0..n (entry 0 is the base; joint data unused there).
  int parent(int b) const { return parent_[b]; }
  JointType joint_type(int b) const { return joint_type_[b]; }
  double mass(int b) const { return mass_[b]; }  ///< [kg]
  const Eigen::Matrix3d& inertia(int b) const {
    return inertia_[b];
  }  ///< about centroid, body frame [kg m^2]
  /// inertia(b) is diagonal (the body frame is a principal frame).
  bool inertia_diagonal(int b) const { return inertia_diagonal_[b]; }
  const Eigen::Vector3d& p_PJ(int b) const {
    return p_PJ_[b];
  }  ///< parent centroid -> joint b, parent frame [m]
  const Eigen::Vector3d& p_LJ(int b) const {
    return p_LJ_[b];
  }  ///< centroid b -> joint b, body frame [m] (cc(b,b))
  /// Parent's joint point (the centroid R0 for the base) -> joint point b, parent frame [m]:
  /// p_PJ(b) - p_LJ(parent), the offset between the body frames of inverse_dynamics.
  const Eigen::Vector3d& p_JJ(int b) const { return p_JJ_[b]; }
  /// Rotation of body b's frame in its parent's at q = 0: Rx Ry Rz(Qi), x_P = R_PJ x_b.
  /// When Qi is made of quarter turns, R_PJ is a signed permutation (entries rounded
  /// to exactly 0 and +-1, a change of at most 1e-15) and R_PJ_axes says which.
  const Eigen::Matrix3d& R_PJ(int b) const { return R_PJ_[b]; }
  const SignedAxes& R_PJ_axes(int b) const { return R_PJ_axes_[b]; }
  const std::string& body_name(int b) const { return names_[b]; }
  /// The body named `name` (body_name(b) == name: 0 for the base, i for link i), or -1 if no
  /// body has that name. O(n) string comparisons: look a name up once and keep the index.
  int body_index(const std::string& name) const;
  /// Joint i's name (i = 1..n: the joint that moves link i): LinkParameters::joint_names,
  /// default "joint<i>".
  const std::string& joint_name(int i) const { return joint_names_[i]; }
  /// The joint i named `name` (1..n; its coordinate is q(i-1)), or -1 if no joint has that
  /// name. O(n) string comparisons, as body_index.
  int joint_index(const std::string& name) const;
  /// Joint i's limits (LinkParameters::joint_limits), or no value if it has none.
  const std::optional<JointLimits>& joint_limits(int i) const { return joint_limits_[i]; }
  /// Joint i's type as a URDF file names it: "revolute" (R with limits), "continuous" (R
  /// without limits) or "prismatic".
  const char* joint_type_name(int i) const;
  /// The named frames (LinkParameters::frames, in their order): frame f at [f].
  const std::vector<Frame>& frames() const { return frames_; }
  int num_frames() const { return static_cast<int>(frames_.size()); }
  /// The frame f named `name` (0..num_frames-1), or -1. O(number of frames) string
  /// comparisons, as body_index.
  int frame_index(const std::string& name) const;
  const std::vector<EndPoint>& endpoints() const { return endpoints_; }
  /// Index of the end point carried by link b, or -1.
  int endpoint_of_link(int b) const { return endpoint_of_link_[b]; }
  /// The end point k carried by the link named `link_name`, or -1 if no link has that name
  /// (the base included) or it carries none. O(n) string comparisons, as body_index.
  int endpoint_index(const std::string& link_name) const;

  /// Mimic joints (LinkParameters::mimic). Joint i's position is
  /// q_i = joint_multiplier(i) q(joint_coordinate(i)) + joint_offset(i): for an independent
  /// joint its own coordinate with multiplier 1 and offset 0, for a mimic joint the coordinate
  /// of the independent joint its chain of mimics ends at, with the chain's multiplier and
  /// offset composed. Without mimic joints joint_coordinate(i) = i - 1.
  bool has_mimic() const { return nq_ != n_; }
  const std::optional<Mimic>& mimic(int i) const { return mimic_[i]; }  ///< as given, i = 1..n
  int joint_coordinate(int i) const { return coordinate_[i]; }
  double joint_multiplier(int i) const { return multiplier_[i]; }
  double joint_offset(int i) const { return offset_[i]; }
  /// The independent joint (1..n) whose coordinate is q(k), k = 0..num_q-1.
  int coordinate_joint(int k) const { return coordinate_joint_[k]; }
  /// The same bodies and joints with every joint independent (the mimic data dropped): the
  /// model the algorithms run on for a model with mimic joints (docs/algorithms.md, "Mimic
  /// joints"); *this when there are none.
  const Model& body_model() const { return body_ ? *body_ : *this; }

  /// The parameters the model was built from (for writing it back out); with
  /// InertiaPolicy::Repair, the repaired inertias.
  const LinkParameters& parameters() const { return params_; }
  /// The non-physical inertias found (InertiaPolicy Warn or Repair), base first.
  const std::vector<InertiaWarning>& warnings() const { return warnings_; }
  /// The options the model was built with.
  const ModelOptions& options() const { return options_; }

 private:
  friend inline const detail::ModelCache& detail::cache(const Model& model);
  LinkParameters params_;
  ModelOptions options_;
  std::uint64_t id_ = 0;
  void couple_mimic_joints();
  int n_ = 0;
  int nq_ = 0;
  int nv_ = 0;
  BaseType base_ = BaseType::Free;
  double total_mass_ = 0.0;
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  std::vector<int> parent_;
  std::vector<JointType> joint_type_;
  std::vector<double> mass_;
  std::vector<Eigen::Matrix3d> inertia_;
  std::vector<unsigned char> inertia_diagonal_;  // not vector<bool>: read per body in the hot loops
  std::vector<Eigen::Vector3d> p_PJ_, p_LJ_, p_JJ_;
  std::vector<Eigen::Matrix3d> R_PJ_;
  std::vector<SignedAxes> R_PJ_axes_;
  std::vector<std::string> names_;
  std::vector<std::string> joint_names_;                  // [0] unused
  std::vector<std::optional<JointLimits>> joint_limits_;  // [0] unused
  std::vector<EndPoint> endpoints_;
  std::vector<Frame> frames_;
  std::vector<int> endpoint_of_link_;
  std::vector<InertiaWarning> warnings_;
  std::vector<std::optional<Mimic>> mimic_;  // [0] unused
  std::vector<int> coordinate_;              // [0] unused
  std::vector<double> multiplier_, offset_;  // [0] unused
  std::vector<int> coordinate_joint_;
  std::shared_ptr<const Model> body_;                // the model without mimic joints (null: none)
  std::shared_ptr<const detail::ModelCache> cache_;  // shared by copies (immutable)
};

}  // namespace spacedyn
