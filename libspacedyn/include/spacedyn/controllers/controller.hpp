#pragma once
// Cartesian velocity teleoperation controllers of a free-flying arm (Nenchev & Yoshida 1999,
// generalised to a task of m <= 6 directions per end point and up to four end points, m <= 12
// in all; equations in docs/teleoperation.md):
// one interface, six laws, allocation-free per call after set-up.
#include <Eigen/Eigenvalues>
#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "spacedyn/data.hpp"

namespace spacedyn {

/// The redundancy-resolution law. J is the task Jacobian J_t = T J_GJ (m x n) and S the
/// commanded task direction S_t = T S (ControllerOptions::task); with the default task
/// (T = I, m = 6) they are the paper's J_GJ and S.
enum class ControlLaw {
  Pseudoinverse,       ///< Eq. (6), gamma = 0: qd = J+ l S
  NullSpace,           ///< Eq. (9): qd = (I - N C+ Ht_wphi) J+ l S, C = Ht_wphi N; n > m
  ScPseudoinverse,     ///< Eq. (14): qd = l J' adj(J J') S
  ScNullSpace,         ///< Eq. (13): qd = (I - N C' (C C')_eps^-1 Ht_wphi) l J' adj(J J') S; n > m
  DampedLeastSquares,  ///< qd = J' (J J' + lambda^2 I)^-1 l S, variable damping
  ScAdjugate,          ///< the non-redundant SC law (n = m): qd = l adj(J) S
};

/// The law's short name, as the tool's options, scenario files and telemetry write it:
/// "pinv", "nsm", "sc_pinv", "sc_nsm", "dls", "sc_adj" (in the order of ControlLaw).
const char* law_name(ControlLaw law);
/// The law named `name` (one of law_name's); false, and `law` unchanged, for any other text.
bool law_from_name(const std::string& name, ControlLaw& law);
/// Every law's name, comma-separated: "pinv, nsm, sc_pinv, sc_nsm, dls, sc_adj" (for messages).
const char* law_names();

/// A task matrix T (m x 6, 1 <= m <= 6, inertial frame): the commanded task is the m
/// components T xd of the end-point twist xd = (v; w). Rows of the identity select directions;
/// other rows weight or mix them. Fixed maximum size: no allocation.
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor, 6, 6>;

/// The task of the directions named in `list`, a comma list of x, y, z (end-point velocity)
/// and rx, ry, rz (angular velocity) in any order, each at most once, e.g. "x,y,z" (position
/// only): the rows of the 6 x 6 identity in the order given. Throws InputError naming the
/// offending text (an unknown or repeated name, an empty list or item).
TaskMatrix task_from_directions(const std::string& list);

/// A further end point of a stacked task (several arms on one base): its rows T_k J_GJ(e_k)
/// go below the first end point's in J_t, and its commanded twist is l S_k (Command::S_stacked).
struct StackedEndpoint {
  int endpoint = 0;  ///< 0-based end point; must exist in the model and differ from the others
  TaskMatrix task = TaskMatrix::Identity(6, 6);  ///< T_k (m_k x 6), the rules of `task`
};

/// Most stacked end points (ControllerOptions::stacked) besides the commanded one.
constexpr int kMaxStackedEndpoints = 3;
/// Most rows of a task, stacked or not (two end points' twists).
constexpr int kMaxTaskRows = 12;

/// How Eq. (13) bounds sigma_c = 1 / c'c.
enum class SigmaRule {
  InverseClamped,  ///< default: sigma_c = 1 / max(c'c, epsilon) (the paper's stated intent)
  Literal,         ///< the paper's text read literally: sigma_c = max(1 / c'c, epsilon)
};

/// Normalisation of the null vector n of J_GJ (degree of redundancy one).
enum class NullVectorRule {
  UnitContinuous,  ///< default: |n| = 1, sign kept continuous along a trajectory (n . n_prev > 0)
  Cofactor,        ///< n_i = (-1)^(i+1) det(J without column i): J n = 0, |n|^2 = det(J J')
};

/// Controller options. The rules (check_controller_options) hold for every field whatever the
/// law, so that switching laws never meets an invalid value. "Positive" means at least
/// DBL_MIN (2.2e-308, the smallest normal double): a subnormal such as 1e-320 is refused,
/// its reciprocal (which the laws form) overflows.
struct ControllerOptions {
  ControlLaw law = ControlLaw::ScPseudoinverse;
  /// end point k commanded (0-based, by increasing link); must exist in the model (checked by
  /// joint_rates against the model: ControlCode::BadArgument)
  int endpoint = 0;
  /// Eq. (13) threshold on c'c (units of Ht_wphi n squared); finite, positive (sigma_c is
  /// 1 / max(c'c, epsilon): epsilon = 0 divides 0 by 0 at c = 0)
  double epsilon = 0.01;
  SigmaRule sigma_rule = SigmaRule::InverseClamped;
  NullVectorRule null_vector = NullVectorRule::UnitContinuous;
  /// SC laws: if not 0, divide the rates by d_ref (set it to det(J J') at the start, or
  /// det(J) for ScAdjugate, to make l the initial end-point speed: TeleopOptions::speed_scale
  /// does). 0: no scaling (the paper). Finite, and 0 or |d_ref| >= DBL_MIN (|d_ref|^(-1/m)
  /// scales the adjugate); a negative d_ref reverses the rates.
  double d_ref = 0.0;
  double dls_sigma_threshold = 0.1;  ///< DLS: damping acts when sigma_min < this; finite, positive
  double dls_lambda_max = 0.05;      ///< DLS: damping at sigma_min = 0; finite, positive
  /// The commanded task T (m x 6): J_t = T J_GJ, S_t = T S. Finite, 1 to 6 rows, full row rank
  /// (the smallest singular value of T at least 1e-9 of the largest). Default: all six.
  TaskMatrix task = TaskMatrix::Identity(6, 6);
  /// Joint-rate limits: the whole rate vector is scaled by the largest factor <= 1 that keeps
  /// every |qd_k| within its limit (the direction, hence the SC path property, is kept): the
  /// smaller of max_joint_rate and, if model_rate_limits, the model's velocity limit of the
  /// joint (JointLimits::velocity >= 0; a negative one is not enforced; a mimic joint's limits
  /// bound its coordinate through the multiplier). max_joint_rate: positive, may be infinite.
  bool model_rate_limits = true;
  double max_joint_rate = std::numeric_limits<double>::infinity();  ///< [rad/s or m/s]
  /// Joint-position limits from the model (JointLimits lower, upper; a mimic joint's through
  /// its multiplier and offset): where a coordinate is at or past a limit and the rates would
  /// move it further out, the rates are zero and the status says which joint (the arm stops;
  /// a command that moves it back in is followed). Needs the configuration: joint_rates, and
  /// joint_rates_from_jacobian with q.
  bool model_position_limits = true;
  /// Stacked task: the end points stacked[0 .. num_stacked - 1] are commanded with `endpoint`:
  /// J_t = [T J_GJ(endpoint); T_1 J_GJ(e_1); ...], S_t = [T S; T_1 S_1; ...], one task of
  /// m = m_0 + m_1 + ... rows (at most kMaxTaskRows) for every law, the generalized Jacobians
  /// coupled through the one base. An end point with S_k = 0 is held still. 0 to
  /// kMaxStackedEndpoints; the end points distinct (from `endpoint` too, checked by
  /// joint_rates against the model: ControlCode::BadArgument).
  int num_stacked = 0;
  std::array<StackedEndpoint, kMaxStackedEndpoints> stacked{};
};

/// The rules above (and the enums in range). Returns an empty string if the options are valid,
/// else a message naming the field and the value, e.g. "controller.epsilon = 0: must be
/// finite and positive (>= 2.2250738585072014e-308)". joint_rates returns ControlCode::
/// BadOptions for invalid options; TeleopSimulation throws InputError with this message.
std::string check_controller_options(const ControllerOptions& options);

/// Command: end-point twist xd = l S, S = (v; w) a unit screw in the inertial
/// frame [m/s; rad/s per unit l], l >= 0.
struct Command {
  Vector6d S = Vector6d::Zero();
  double l = 0.0;
  /// Stacked end point k (ControllerOptions::stacked[k]): its twist l S_stacked[k], S_stacked[k]
  /// a unit screw or zero (held still), inertial; entries beyond num_stacked are ignored.
  std::array<Vector6d, kMaxStackedEndpoints> S_stacked{
      {Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero()}};
};

enum class ControlCode {
  Ok,
  /// S not finite or not unit (1e-9), a stacked S_k neither unit nor zero, l negative or not
  /// finite: zero rates
  BadCommand,
  SingularJacobian,  ///< pseudoinverse laws at rank(J_GJ) < 6 (sigma_min <= 1e-14 sigma_max): zero
                     ///< rates
  VanishingC,  ///< c = 0 exactly in Eq. (9), or in Eq. (13) with SigmaRule::Literal: zero rates
  /// n < m (more task directions than joints) for every law, or n = m for the null-space
  /// laws (no null space): zero rates
  NotRedundant,
  BadState,  ///< J_GJ not finite (NaN or Inf in q or the base pose): zero rates
  /// an argument does not fit the model: data or cdata made for another model, state.q / qd or
  /// the rates qd not of size n, options.endpoint not an end point of the model (or the model
  /// has none), a stacked end point not in the model: zero rates (where qd has the right size)
  BadArgument,
  BadOptions,      ///< check_controller_options refused the options: zero rates
  NonFiniteRates,  ///< the law's rates overflowed (e.g. l = 1e308): zero rates
  NotSquare,       ///< ScAdjugate needs n = m (a non-redundant task): zero rates
};

/// Which limit acted on the rates (ControlStatus::limit).
enum class ControlLimit {
  None,
  JointRate,      ///< the rates were scaled down to a joint's rate limit (rate_scale < 1)
  JointPosition,  ///< a joint at or past a position limit would move further out: zero rates
};

/// Diagnostics of one controller evaluation.
struct ControlStatus {
  ControlCode code = ControlCode::Ok;
  double det_JJt = 0.0;    ///< det(J_t J_t') = prod sigma_i^2 (J_t = J_GJ for the default task)
  double sigma_min = 0.0;  ///< smallest singular value of J_t
  /// c'c for the null-space laws (||C||_F^2 = trace(C' C) with more than one degree of
  /// redundancy), NaN otherwise
  double cTc = std::numeric_limits<double>::quiet_NaN();
  bool sigma_saturated = false;  ///< Eq. (13): the sigma_c bound was active
  double lambda2 = 0.0;          ///< DLS damping lambda^2 used
  /// The commanded task speed the rates give, as a fraction of l: S_t' J_t qd / (l S_t' S_t)
  /// (J_t qd = speed_ratio l S_t exactly for every law but DLS): 1 for the pseudoinverse
  /// laws, det(J_t J_t') / d_ref for the SC laws (det(J_t) / d_ref for ScAdjugate; d_ref = 1
  /// when 0), times rate_scale. 0 where the rates are zero or l = 0.
  double speed_ratio = 0.0;
  double rate_scale = 1.0;  ///< the factor the limits applied (1: none acted; 0: a position limit)
  ControlLimit limit = ControlLimit::None;  ///< the limit that acted
  int limited_joint = -1;                   ///< the coordinate (0-based) whose limit acted, or -1
  bool ok() const { return code == ControlCode::Ok; }
};

/// SVD of an m x n Jacobian (m <= MaxM: 6 for one end point's twist, 12 for a stacked task),
/// J = U diag(sigma) V', stored as U (m x m, the top-left block of MaxM x MaxM) and
/// G = J' U = V diag(sigma) (n x m, the left columns of n x MaxM) with sigma_i^2 = |G_i|^2; the
/// entries beyond m are zero. One-sided Jacobi rotations of G (and U) until its columns are
/// orthogonal to round-off, so that the small singular values keep the accuracy of an SVD of J
/// (an eigen-decomposition of J J' alone loses them as cond(J)^2). Cold start: the eigenvectors
/// of J J' (m = MaxM = 6) or the identity; warm start (the default after a first compute of the
/// same m): the previous U, which along a trajectory leaves one or two sweeps. No allocation.
template <int MaxM>
struct BasicJacobianSvd {
  using Vector = Eigen::Matrix<double, MaxM, 1>;
  using Square = Eigen::Matrix<double, MaxM, MaxM>;
  using Rows = Eigen::Matrix<double, MaxM, Eigen::Dynamic>;  ///< a Jacobian of up to MaxM rows

  explicit BasicJacobianSvd(int n);
  /// The SVD of J's first m rows (1 <= m <= MaxM, default all). Throws InputError if J does
  /// not have the n columns this SVD was made for, or m is out of range.
  void compute(const Rows& J, int m = MaxM);
  /// Make the next compute start cold (from the eigenvectors of J J').
  void reset() { warm = false; }

  int m = MaxM;  ///< rows of the last J
  Square U = Square::Identity();
  Eigen::Matrix<double, Eigen::Dynamic, MaxM> G;
  Vector sigma2 = Vector::Zero();  ///< squared singular values (unsorted; 0 beyond m)
  int sweeps = 0;          ///< Jacobi sweeps the last compute needed (incl. the checking one)
  bool warm = false;       ///< the next compute starts from U
  bool warm_start = true;  ///< false: always start cold
  Square M = Square::Zero();
  Eigen::SelfAdjointEigenSolver<Square> eig;
  Eigen::Matrix<double, Eigen::Dynamic, MaxM> GU;  ///< scratch [G; U], (n + MaxM) x MaxM
};

/// The SVD of one end point's task Jacobian (m <= 6).
using JacobianSvd = BasicJacobianSvd<6>;
/// The SVD of a stacked task's Jacobian (m <= 12: two end points' twists).
using StackedJacobianSvd = BasicJacobianSvd<12>;
extern template struct BasicJacobianSvd<6>;
extern template struct BasicJacobianSvd<12>;

/// Per-model controller workspace (one per thread): the SVD of the task Jacobian, the previous
/// null vector for sign continuity, and the model's joint-rate limits.
struct ControllerData {
  explicit ControllerData(const Model& model);
  /// Model::id() of the model it was made for (joint_rates: ControlCode::BadArgument otherwise)
  std::uint64_t model_id = 0;
  /// Forget the previous null vector and SVD (start of a new trajectory).
  void reset() {
    has_previous_n = false;
    svd.reset();
  }

  JacobianSvd svd;                 ///< of J_t (m <= 6)
  StackedJacobianSvd svd_stacked;  ///< of J_t (a stacked task of m > 6)
  Eigen::VectorXd n;               ///< null vector used (null-space laws, one degree of redundancy)
  Eigen::VectorXd n_previous;
  bool has_previous_n = false;
  Eigen::VectorXd y;                            ///< scratch, n
  Eigen::VectorXd w;                            ///< scratch, n
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  ///< c = Ht_wphi n
  Matrix6d minor = Matrix6d::Zero();            ///< scratch for cofactors
  Matrix6Xd J_t;                                ///< task Jacobian T J_GJ (first m rows), 6 x n
  Matrix6Xd J_k;                                ///< scratch: a stacked end point's J_GJ, 6 x n
  /// a stacked task Jacobian of m > 6 rows (its first m rows), 12 x n
  StackedJacobianSvd::Rows J_stacked;
  Eigen::MatrixXd N;  ///< orthonormal null-space basis (first n - m columns), n x n
  Eigen::Matrix<double, 3, Eigen::Dynamic> C;  ///< Ht_wphi N, 3 x n
  /// per coordinate: the model's rate limit (JointLimits::velocity through the mimic
  /// multipliers), infinite where none
  Eigen::VectorXd rate_limit;
  bool has_rate_limits = false;  ///< some rate_limit is finite
  /// per coordinate: the model's position limits (JointLimits through the mimic multipliers
  /// and offsets), infinite where none
  Eigen::VectorXd lower, upper;
  bool has_position_limits = false;  ///< some lower or upper is finite
};

/// J' adj(J J') x = V diag(sigma_i prod_{j != i} sigma_j^2) U' x
///              = G diag(prod_{j != i} sigma_j^2) U' x
/// from `svd` of J (m x n), divided by d_ref if d_ref != 0; exact at every rank (no
/// division by sigma). The products are formed from sigma^2 / s with
/// s = |d_ref|^(1/m) (or sigma_max^2) so they neither overflow nor underflow for
/// arms of any scale. x: the task vector in its first m entries (the rest is ignored);
/// out is n (InputError otherwise).
void adjugate_product(const JacobianSvd& svd, const Vector6d& x, double d_ref,
                      Eigen::Ref<Eigen::VectorXd> out);

/// The d_ref that makes l the initial end-point task speed of an SC law at the state whose
/// J_GJ the last generalized_jacobian(model, data, state, options.endpoint) left in `data`:
/// det(J_t J_t') for ScPseudoinverse and ScNullSpace, det(J_t) (signed) for ScAdjugate; 0 for
/// the other laws, for a singular J_t, and where the arguments do not fit (as joint_rates
/// checks them). Uses cdata's workspace (its warm start is kept) and, for a stacked task, the
/// other end points' Jacobians in data's scratch; no allocation.
double speed_reference(const Model& model, Data& data, ControllerData& cdata,
                       const ControllerOptions& options);

/// The controller alone: as joint_rates, from the J_GJ and base coupling that
/// the last generalized_jacobian(model, data, state, options.endpoint) left in
/// `data` (the caller guarantees it is that of the wanted state). For loops
/// that need J_GJ anyway. Never throws; the arguments are checked as by joint_rates.
ControlStatus joint_rates_from_jacobian(const Model& model, Data& data, ControllerData& cdata,
                                        const Command& command, const ControllerOptions& options,
                                        Eigen::Ref<Eigen::VectorXd> qd);

/// As above, with the joint-position limits (ControllerOptions::model_position_limits) at q, the
/// configuration whose J_GJ is in `data` (size n, else BadArgument).
ControlStatus joint_rates_from_jacobian(const Model& model, Data& data, ControllerData& cdata,
                                        const Eigen::VectorXd& q, const Command& command,
                                        const ControllerOptions& options,
                                        Eigen::Ref<Eigen::VectorXd> qd);

/// Evaluates the controller at `state` (only the configuration is used) for
/// `command`; writes the joint rates into qd (size n) and returns the status.
/// Never throws, never returns NaN or infinite rates: on a bad argument (BadArgument), bad
/// options (BadOptions), a bad command, an undefined law or rates that would not be finite
/// (NonFiniteRates) the rates are zero (if qd has size n) and the status says why.
ControlStatus joint_rates(const Model& model, Data& data, ControllerData& cdata, const State& state,
                          const Command& command, const ControllerOptions& options,
                          Eigen::Ref<Eigen::VectorXd> qd);

}  // namespace spacedyn
