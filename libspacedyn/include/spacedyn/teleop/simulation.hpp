#pragma once
// Teleoperation of a free-floating robot: the controller as a vector field
// qd = f(q; S) integrated with momentum conservation (kinematic mode), or a
// joint-velocity servo through forward dynamics (dynamic mode).
#include <array>
#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/data.hpp"

namespace spacedyn {

enum class TeleopMode {
  Kinematic,  ///< RK4 of (R0, q_WB, q) with qd from the controller at every stage and the base
              ///< twist from momentum
  Dynamic,    ///< computed-torque joint-velocity servo, rk4_step of the full dynamics, torque held
              ///< over a step
};

enum class StopReason {
  None,
  Time,
  Travel,
  BlowUp,
  ControllerError,
  /// the step would have left the finite numbers (state or sample): it was not taken, state()
  /// and sample() are those of the last finite step, and every later step() returns NonFinite
  NonFinite,
};

/// How a run sets the SC laws' d_ref (ControllerOptions::d_ref).
enum class SpeedScale {
  /// d_ref = speed_reference at the initial state (and at the state of each set_law): the end
  /// point starts at the commanded speed l on any robot; the run keeps the d_ref given where
  /// that state is singular (speed_reference 0), and the sample's speed_ratio shows it
  Initial,
  Given,  ///< controller.d_ref as given (0: the paper's unscaled laws)
};

/// Options of a teleoperation run. check_teleop_options states the rules; "positive" means at
/// least DBL_MIN (the smallest normal double, as for ControllerOptions).
struct TeleopOptions {
  ControllerOptions controller;
  Command command;
  SpeedScale speed_scale = SpeedScale::Initial;
  TeleopMode mode = TeleopMode::Kinematic;
  /// step [s] (the largest step when adaptive): finite, positive. A run whose clock can no
  /// longer advance (t + step == t in double precision) stops with StopReason::Time.
  double dt = 1e-3;
  /// > 0: adaptive step, dt shrinks so that no joint moves more than this per
  /// step [rad or m] (for the fast self-motion of Eq. 13). 0: fixed step. Finite, 0 or positive.
  double max_joint_step = 0.0;
  double min_dt = 1e-7;  ///< adaptive step floor [s]; finite, positive
  double t_max = 10.0;   ///< stop after this time [s]; finite, >= 0
  /// stop after this end-point travel [m]; positive, may be infinite (no limit)
  double max_travel = std::numeric_limits<double>::infinity();
  /// stop when max |qd_i| exceeds this [rad/s]; positive, may be infinite (never)
  double blowup_joint_speed = 10.0;
  /// Conserved momentum (P; L about the inertial origin) [kg m/s; kg m^2/s];
  /// zero for the paper's scenarios.
  Vector6d momentum = Vector6d::Zero();  ///< finite
  double servo_gain = 200.0;  ///< dynamic mode: qdd = K (qd_cmd - qd) [1/s]; finite, positive
  /// Dynamic mode: external wrenches on the bodies, held constant in the inertial frame, as
  /// Loads::wrench_L (6 x (num_links + 1), column b = (F [N]; T [N m]) on body b at its
  /// centroid, column 0 the base); finite. The joint servo holds the commanded rates against
  /// them; the momentum then changes at their rate (P' = sum of F), and
  /// TeleopSample::momentum_error measures that change. Empty (the default): none. Kinematic
  /// mode: must be empty (its momentum is conserved).
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrench_L;
  int record_every = 1;  ///< keep every k-th step in the trajectory; >= 1
};

/// The rules of TeleopOptions (the fields above, mode in range, the command: S a finite unit
/// screw to 1e-9 and l finite and >= 0, or no command yet, S = 0 and l = 0, which the first
/// step meets as ControlCode::BadCommand unless set_command gives one; and
/// check_controller_options for `controller`). Returns
/// an empty string if valid, else a message naming the field and value, e.g.
/// "dt = nan s: must be finite and positive". Model-free: the end point and a fixed base's zero
/// momentum are checked by TeleopSimulation's constructor.
std::string check_teleop_options(const TeleopOptions& options);

/// One recorded instant. Frames inertial; see docs/teleoperation.md.
struct TeleopSample {
  double t = 0.0;  ///< [s]
  Eigen::VectorXd q,
      qd;  ///< joint coordinates and rates (qd: commanded in kinematic mode, actual in dynamic)
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();  ///< end-point position [m]
  double base_angle = 0.0;  ///< rotation angle of the base from its initial attitude [rad]
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< base centroid position R0 [m]
  /// base attitude, base -> inertial (State::q_WB; unit, Hamilton)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();  ///< base angular velocity [rad/s]
  double det_JJt = 0.0, sigma_min = 0.0;
  double cTc = std::numeric_limits<double>::quiet_NaN();  ///< NaN where the law has no c
  double orientation_error =
      0.0;  ///< rotation angle of the end-point frame from its initial attitude [rad]
  double coupling_momentum = 0.0;  ///< |Ht_wphi qd| [kg m^2/s]
  /// the commanded task speed the rates give, as a fraction of l (ControlStatus::speed_ratio)
  double speed_ratio = 0.0;
  int limited_joint = -1;  ///< the coordinate whose limit acted (ControlStatus), or -1
  ControlLimit limit = ControlLimit::None;  ///< the limit that acted (ControlStatus)
  double travel = 0.0;          ///< end-point displacement along the commanded direction [m]
  double path_deviation = 0.0;  ///< distance of the end point from the commanded line [m]
  /// the largest distance of a stacked end point (ControllerOptions::stacked) from its
  /// commanded line, or from its start where it is held still or turns only [m]; 0 without
  double stacked_deviation = 0.0;
  /// |(P; L_origin) - momentum| of the simulated state (its drift; with
  /// TeleopOptions::wrench_L, the change the wrenches caused)
  double momentum_error = 0.0;
  ControlCode code = ControlCode::Ok;
};

struct TeleopResult {
  std::vector<TeleopSample> samples;  ///< recorded trajectory, first = initial state
  StopReason reason = StopReason::None;
  int steps = 0;  ///< steps taken (a step refused with NonFinite is not counted)
};

/// A running teleoperation simulation; after construction no call allocates.
/// Keeps a reference to `model`, which must outlive it.
class TeleopSimulation {
 public:
  /// Starts at `initial` (its v_WB, w_WB, qd are replaced by the momentum
  /// solution for the commanded rates). Throws InputError ("teleop: <message>") on invalid
  /// options (check_teleop_options), an end point the model does not have (or a model without
  /// end points), an invalid state (check_state), momentum for a fixed base, or an initial
  /// sample that is not finite.
  TeleopSimulation(const Model& model, const TeleopOptions& options, const State& initial);

  /// Advances one step; returns the stop reason (None while running). Never leaves a state or
  /// sample that is not finite: such a step is undone and NonFinite returned.
  StopReason step();
  /// Changes the command from the next step on (teleoperation): travel and
  /// path deviation are then measured along the new S from the current end
  /// point. No allocation. Does not throw: an invalid command stops the next step with
  /// ControllerError (ControlCode::BadCommand).
  void set_command(const Command& command);
  /// Changes the law from the next step on (starts a new null-vector trajectory; with
  /// SpeedScale::Initial, d_ref is that of the new law at the current state).
  void set_law(ControlLaw law);
  const TeleopOptions& options() const { return opt_; }
  /// The current instant, with all diagnostics.
  const TeleopSample& sample() const { return sample_; }
  const State& state() const { return state_; }

 private:
  void evaluate(const State& x, Eigen::Ref<Eigen::VectorXd> qd, Eigen::Vector3d& v0,
                Eigen::Vector3d& w0, ControlStatus& status);
  void update_sample(const ControlStatus& status);
  void set_directions();
  void refresh_rates();
  void scale_speed();
  StopReason kinematic_step(double h);
  StopReason dynamic_step(double h);

  const Model& model_;
  TeleopOptions opt_;
  Data data_;
  ControllerData cdata_;
  State state_, stage_;
  Loads loads_;
  TeleopSample sample_;
  Eigen::Quaterniond q_WB0_;
  Eigen::Matrix3d R_WE0_;
  Eigen::Vector3d p_WE0_, direction_;
  // the stacked end points' starts and linear directions (zero: held still or turning)
  std::array<Eigen::Vector3d, kMaxStackedEndpoints> p_WS0_{}, stacked_direction_{};
  Eigen::VectorXd k_[4];  // stage derivatives (R0 3, quat 4, q n)
  Eigen::VectorXd qd_cmd_, qd_scratch_;
  Eigen::VectorXd qdd0_;
  double last_h_ = 0.0;
  State previous_state_;  // the state and sample before the current step, to undo it
  TeleopSample previous_sample_;
  bool non_finite_ = false;  // a step was refused: the run is over
};

/// Runs a simulation to its stop condition, recording every
/// options.record_every-th step and the last (allocates the result). If given,
/// `observer` sees every step's sample (for progress reports).
TeleopResult run_teleop(const Model& model, const TeleopOptions& options, const State& initial,
                        const std::function<void(const TeleopSample&)>& observer = {});

/// Writes the trajectory as CSV with the columns
/// t, q1..qn, dq1..dqn, pe_x, pe_y, pe_z, base_angle, det_JJt, sigma_min, cTc,
/// orientation_error, coupling_momentum, travel, path_deviation, momentum_error,
/// base_x, base_y, base_z, base_qw, base_qx, base_qy, base_qz
/// (cTc empty where not defined; base_* = p_WB and q_WB). Full round-trip precision.
void write_trajectory_csv(const TeleopResult& result, std::ostream& out);
/// The same CSV one line at a time, for a trajectory streamed as it is simulated: the header
/// line for a model with n joints, then one row per sample.
void write_trajectory_csv_header(int n, std::ostream& out);
void write_trajectory_csv_row(const TeleopSample& sample, std::ostream& out);

/// Name of a stop reason ("none", "time", "travel", "blow_up", "controller_error",
/// "non_finite").
const char* to_string(StopReason reason);

}  // namespace spacedyn
