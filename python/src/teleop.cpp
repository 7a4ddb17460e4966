// Controllers and teleoperation: the laws and their options, joint_rates, TeleopOptions,
// TeleopSimulation, run_teleop (its trajectory as numpy arrays, its CSV as the tool writes it),
// the paper's scenarios and `reproduce`.
#include <sstream>

#include "convert.hpp"
#include "io/files.hpp"
#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "teleop_commands.hpp"

namespace spacedyn::python {

namespace {

constexpr const char* kFrames =
    " Frames inertial; units SI (m, rad, s) as docs/conventions.md states.";

std::string doc(const std::string& text) { return text + kFrames; }

void bind_enums(py::module_& m) {
  py::enum_<ControlLaw>(m, "ControlLaw", "The redundancy-resolution law (docs/teleoperation.md)")
      .value("Pseudoinverse", ControlLaw::Pseudoinverse, "Eq. (6): qd = J+ l S")
      .value("NullSpace", ControlLaw::NullSpace, "Eq. (9): qd = (I - n c+ Ht_wphi) J+ l S")
      .value("ScPseudoinverse", ControlLaw::ScPseudoinverse, "Eq. (14): qd = l J' adj(J J') S")
      .value("ScNullSpace", ControlLaw::ScNullSpace,
             "Eq. (13): qd = l (I - sigma_c n c' Ht_wphi) J' adj(J J') S")
      .value("DampedLeastSquares", ControlLaw::DampedLeastSquares,
             "qd = J' (J J' + lambda^2 I)^-1 l S, variable damping")
      .value("ScAdjugate", ControlLaw::ScAdjugate, "the non-redundant SC law: qd = l adj(J) S");
  py::enum_<SigmaRule>(m, "SigmaRule", "How Eq. (13) bounds sigma_c = 1 / c'c")
      .value("InverseClamped", SigmaRule::InverseClamped, "sigma_c = 1 / max(c'c, epsilon)")
      .value("Literal", SigmaRule::Literal, "sigma_c = max(1 / c'c, epsilon)");
  py::enum_<NullVectorRule>(m, "NullVectorRule", "Normalisation of the null vector n of J_GJ")
      .value("UnitContinuous", NullVectorRule::UnitContinuous, "|n| = 1, sign kept continuous")
      .value("Cofactor", NullVectorRule::Cofactor, "n_i = (-1)^(i+1) det(J without column i)");
  py::enum_<ControlCode>(m, "ControlCode", "What a controller evaluation found")
      .value("Ok", ControlCode::Ok)
      .value("BadCommand", ControlCode::BadCommand)
      .value("SingularJacobian", ControlCode::SingularJacobian)
      .value("VanishingC", ControlCode::VanishingC)
      .value("NotRedundant", ControlCode::NotRedundant)
      .value("BadState", ControlCode::BadState)
      .value("BadArgument", ControlCode::BadArgument)
      .value("BadOptions", ControlCode::BadOptions)
      .value("NonFiniteRates", ControlCode::NonFiniteRates)
      .value("NotSquare", ControlCode::NotSquare);
  py::enum_<ControlLimit>(m, "ControlLimit", "Which limit acted on the rates")
      .value("None_", ControlLimit::None)
      .value("JointRate", ControlLimit::JointRate)
      .value("JointPosition", ControlLimit::JointPosition);
  py::enum_<SpeedScale>(m, "SpeedScale", "How a run sets the SC laws' d_ref")
      .value("Initial", SpeedScale::Initial, "d_ref = speed_reference at the start: speed l")
      .value("Given", SpeedScale::Given, "controller.d_ref as given (0: the paper's)");
  py::enum_<TeleopMode>(m, "TeleopMode", "Kinematic (RK4 with momentum) or dynamic (servo)")
      .value("Kinematic", TeleopMode::Kinematic)
      .value("Dynamic", TeleopMode::Dynamic);
  // C++'s StopReason::None is None_ (None is a Python keyword)
  py::enum_<StopReason>(m, "StopReason", "Why a teleoperation run stopped (None_: running)")
      .value("None_", StopReason::None)
      .value("Time", StopReason::Time)
      .value("Travel", StopReason::Travel)
      .value("BlowUp", StopReason::BlowUp)
      .value("ControllerError", StopReason::ControllerError)
      .value("NonFinite", StopReason::NonFinite);
  m.def("law_name", &law_name, py::arg("law"),
        "The law's short name: 'pinv', 'nsm', 'sc_pinv', 'sc_nsm', 'dls' or 'sc_adj'.");
  m.def(
      "law_from_name",
      [](const std::string& name) {
        ControlLaw law = ControlLaw::Pseudoinverse;
        if (!law_from_name(name, law)) {
          throw py::value_error("law_from_name: unknown law '" + name + "' (one of " + law_names() +
                                ")");
        }
        return law;
      },
      py::arg("name"), "The ControlLaw named `name` (law_name's names); ValueError otherwise.");
  m.def(
      "stop_reason_name", [](StopReason r) { return std::string(to_string(r)); }, py::arg("reason"),
      "The stop reason's name: 'none', 'time', 'travel', 'blow_up', 'controller_error', "
      "'non_finite'.");
}

// v as a list of at most kMaxStackedEndpoints items (TypeError, ValueError otherwise)
py::sequence stacked_items(py::handle v, const std::string& name, const char* what) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
    throw py::type_error(name + ": a list of up to 3 " + what);
  auto items = py::reinterpret_borrow<py::sequence>(v);
  if (items.size() > static_cast<std::size_t>(kMaxStackedEndpoints))
    throw py::value_error(name + ": has " + std::to_string(items.size()) + " items, at most " +
                          std::to_string(kMaxStackedEndpoints));
  return items;
}

void bind_controller(py::module_& m) {
  py::class_<ControllerOptions>(m, "ControllerOptions",
                                "Controller options; check_controller_options states the rules.")
      .def(py::init<>())
      .def_readwrite("law", &ControllerOptions::law, "ControlLaw (default ScPseudoinverse)")
      .def_readwrite("endpoint", &ControllerOptions::endpoint, "end point commanded (0-based)")
      .def_readwrite("epsilon", &ControllerOptions::epsilon,
                     "Eq. (13) threshold on c'c; finite, positive")
      .def_readwrite("sigma_rule", &ControllerOptions::sigma_rule, "SigmaRule")
      .def_readwrite("null_vector", &ControllerOptions::null_vector, "NullVectorRule")
      .def_readwrite("d_ref", &ControllerOptions::d_ref,
                     "SC laws: rates divided by d_ref if > 0 (0: no scaling)")
      .def_readwrite("dls_sigma_threshold", &ControllerOptions::dls_sigma_threshold,
                     "DLS: damping acts when sigma_min < this")
      .def_readwrite("dls_lambda_max", &ControllerOptions::dls_lambda_max,
                     "DLS: damping at sigma_min = 0")
      .def_property(
          "task", [](const ControllerOptions& self) { return from_matrix(self.task); },
          [](ControllerOptions& self, py::handle v) {
            const Eigen::MatrixXd T = to_matrix(v, "ControllerOptions.task", -1, 6);
            if (T.rows() < 1 || T.rows() > 6)
              throw py::value_error("ControllerOptions.task: has " + std::to_string(T.rows()) +
                                    " rows, must have 1 to 6");
            self.task = T;
          },
          "task matrix T (m, 6), 1 <= m <= 6: J_t = T J_GJ, S_t = T S (inertial)")
      .def_readwrite("model_rate_limits", &ControllerOptions::model_rate_limits,
                     "scale the rates down to the model's joint velocity limits")
      .def_readwrite("max_joint_rate", &ControllerOptions::max_joint_rate,
                     "a rate limit for every joint [rad/s or m/s] (inf: none)")
      .def_readwrite("model_position_limits", &ControllerOptions::model_position_limits,
                     "stop at the model's joint position limits")
      .def_property(
          "stacked",
          [](const ControllerOptions& self) {
            py::list out;
            for (int k = 0; k < self.num_stacked; ++k) {
              const StackedEndpoint& e = self.stacked[static_cast<std::size_t>(k)];
              out.append(py::make_tuple(e.endpoint, from_matrix(e.task)));
            }
            return out;
          },
          [](ControllerOptions& self, py::handle v) {
            const std::string name = "ControllerOptions.stacked";
            const py::sequence items = stacked_items(v, name, "(endpoint, task) pairs");
            ControllerOptions o = self;
            o.num_stacked = 0;
            for (const py::handle item : items) {
              const std::string at = name + "[" + std::to_string(o.num_stacked) + "]";
              if (!py::isinstance<py::sequence>(item) || py::len(item) != 2)
                throw py::type_error(at + ": an (endpoint, task) pair");
              StackedEndpoint& e = o.stacked[static_cast<std::size_t>(o.num_stacked++)];
              e.endpoint = item[py::int_(0)].cast<int>();
              const Eigen::MatrixXd T = to_matrix(item[py::int_(1)], at + ".task", -1, 6);
              if (T.rows() < 1 || T.rows() > 6)
                throw py::value_error(at + ".task: has " + std::to_string(T.rows()) +
                                      " rows, must have 1 to 6");
              e.task = T;
            }
            self = o;
          },
          "end points stacked with `endpoint` (several arms): a list of up to 3 (endpoint, "
          "task) pairs; J_t = [T J_GJ(endpoint); T_1 J_GJ(e_1); ...], at most 12 rows in all")
      .def(
          "copy", [](const ControllerOptions& self) { return ControllerOptions(self); },
          "an independent copy");
  m.def(
      "task_from_directions",
      [](const std::string& directions) { return from_matrix(task_from_directions(directions)); },
      py::arg("directions"),
      "The task matrix (m, 6) of a comma list of x, y, z, rx, ry, rz; InputError otherwise.");
  m.def("check_controller_options", &check_controller_options, py::arg("options"),
        "'' if the options are valid, else the message naming the field and value.");

  py::class_<Command> command(m, "Command",
                              "End-point twist command xd = l S: S = (v; w) a unit screw in the "
                              "inertial frame [m/s; rad/s per unit l], l >= 0.");
  command.def(py::init<>())
      .def(py::init([](py::handle S, double l) {
             Command c;
             c.S = to_vector(S, "Command.S", 6);
             c.l = l;
             return c;
           }),
           py::arg("S"), py::arg("l"))
      .def_property(
          "S", [](const Command& self) { return from_vector(self.S); },
          [](Command& self, py::handle v) { self.S = to_vector(v, "Command.S", 6); },
          "unit screw (v; w), shape (6,)")
      .def_readwrite("l", &Command::l, "speed along S [m/s or rad/s per unit screw]")
      .def_property(
          "S_stacked",
          [](const Command& self) {
            py::list out;
            for (const Vector6d& S : self.S_stacked) out.append(from_vector(S));
            return out;
          },
          [](Command& self, py::handle v) {
            const std::string name = "Command.S_stacked";
            const py::sequence items = stacked_items(v, name, "screws (6,)");
            Command c = self;
            for (std::size_t k = 0; k < c.S_stacked.size(); ++k)
              c.S_stacked[k] =
                  k < items.size()
                      ? Vector6d(to_vector(items[k], name + "[" + std::to_string(k) + "]", 6))
                      : Vector6d::Zero();
            self = c;
          },
          "the stacked end points' screws (ControllerOptions.stacked), each unit or zero (held "
          "still); a list of 3 (6,) arrays, missing ones zero");

  py::class_<ControlStatus>(m, "ControlStatus", "Diagnostics of one controller evaluation.")
      .def_readonly("code", &ControlStatus::code, "ControlCode")
      .def_readonly("det_JJt", &ControlStatus::det_JJt, "det(J_GJ J_GJ')")
      .def_readonly("sigma_min", &ControlStatus::sigma_min, "smallest singular value of J_GJ")
      .def_readonly("cTc", &ControlStatus::cTc, "c'c (null-space laws), NaN otherwise")
      .def_readonly("sigma_saturated", &ControlStatus::sigma_saturated,
                    "Eq. (13): the sigma_c bound was active")
      .def_readonly("lambda2", &ControlStatus::lambda2, "DLS damping lambda^2 used")
      .def_readonly("speed_ratio", &ControlStatus::speed_ratio,
                    "the task speed the rates give as a fraction of l")
      .def_readonly("rate_scale", &ControlStatus::rate_scale,
                    "factor the joint-rate limits applied (1: none)")
      .def_readonly("limit", &ControlStatus::limit, "ControlLimit that acted")
      .def_readonly("limited_joint", &ControlStatus::limited_joint,
                    "coordinate whose limit acted (0-based), or -1")
      .def("ok", &ControlStatus::ok, "code == ControlCode.Ok");

  py::class_<ControllerData>(m, "ControllerData",
                             "Per-model controller workspace (SVD of J_GJ, previous null vector).")
      .def(py::init<const Model&>(), py::arg("model"))
      .def_readonly("model_id", &ControllerData::model_id, "Model.id of its model")
      .def("reset", &ControllerData::reset, "forget the previous null vector and SVD")
      .def_property_readonly(
          "n", [](const ControllerData& self) { return from_vector(self.n); },
          "null vector last used (null-space laws), shape (n,)");

  m.def(
      "joint_rates",
      [](const Model& model, Data& data, ControllerData& cdata, const State& state,
         const Command& command, const ControllerOptions& options) {
        Eigen::VectorXd qd = Eigen::VectorXd::Zero(model.num_q());
        const ControlStatus status = joint_rates(model, data, cdata, state, command, options, qd);
        return py::make_tuple(from_vector(qd), status);
      },
      py::arg("model"), py::arg("data"), py::arg("cdata"), py::arg("state"), py::arg("command"),
      py::arg("options"),
      doc("(qd (n,) [rad/s], ControlStatus) of the controller at state.q for `command`; never "
          "raises for bad values: zero rates and the status says why.")
          .c_str());
  m.def(
      "joint_rates_from_jacobian",
      [](const Model& model, Data& data, ControllerData& cdata, const Command& command,
         const ControllerOptions& options) {
        Eigen::VectorXd qd = Eigen::VectorXd::Zero(model.num_q());
        const ControlStatus status =
            joint_rates_from_jacobian(model, data, cdata, command, options, qd);
        return py::make_tuple(from_vector(qd), status);
      },
      py::arg("model"), py::arg("data"), py::arg("cdata"), py::arg("command"), py::arg("options"),
      doc("joint_rates from the J_GJ the last generalized_jacobian(model, data, state, "
          "options.endpoint) left in `data`.")
          .c_str());
}

void bind_options(py::module_& m) {
  py::class_<TeleopOptions> o(m, "TeleopOptions",
                              "Options of a teleoperation run; check_teleop_options states the "
                              "rules.");
  o.def(py::init<>())
      .def_readwrite("controller", &TeleopOptions::controller, "ControllerOptions")
      .def_readwrite("command", &TeleopOptions::command, "Command")
      .def_readwrite("speed_scale", &TeleopOptions::speed_scale,
                     "SpeedScale (default Initial: the end point starts at speed l)")
      .def_readwrite("mode", &TeleopOptions::mode, "TeleopMode")
      .def_readwrite("dt", &TeleopOptions::dt, "step [s] (largest step when adaptive)")
      .def_readwrite("max_joint_step", &TeleopOptions::max_joint_step,
                     "> 0: adaptive step, no joint moves more than this per step [rad or m]")
      .def_readwrite("min_dt", &TeleopOptions::min_dt, "adaptive step floor [s]")
      .def_readwrite("t_max", &TeleopOptions::t_max, "stop after this time [s]")
      .def_readwrite("max_travel", &TeleopOptions::max_travel,
                     "stop after this end-point travel [m] (inf: no limit)")
      .def_readwrite("blowup_joint_speed", &TeleopOptions::blowup_joint_speed,
                     "stop when max |qd_i| exceeds this [rad/s]")
      .def_readwrite("servo_gain", &TeleopOptions::servo_gain,
                     "dynamic mode: qdd = K (qd_cmd - qd) [1/s]")
      .def_readwrite("record_every", &TeleopOptions::record_every,
                     "keep every k-th step in the trajectory")
      .def_property(
          "momentum", [](const TeleopOptions& self) { return from_vector(self.momentum); },
          [](TeleopOptions& self, py::handle v) {
            self.momentum = to_vector(v, "TeleopOptions.momentum", 6);
          },
          "conserved momentum (P [kg m/s]; L about the inertial origin [kg m^2/s]), shape (6,)")
      .def_property(
          "wrench_L", [](const TeleopOptions& self) { return from_matrix(self.wrench_L); },
          [](TeleopOptions& self, py::handle v) {
            self.wrench_L = to_matrix(v, "TeleopOptions.wrench_L", 6, -1);
          },
          "dynamic mode: wrenches (F [N]; T [N m]) on the bodies' centroids, inertial, shape "
          "(6, n + 1) or (6, 0) for none")
      .def(
          "copy", [](const TeleopOptions& self) { return TeleopOptions(self); },
          "an independent copy");
  m.def("check_teleop_options", &check_teleop_options, py::arg("options"),
        "'' if the options are valid, else the message naming the field and value.");
}

// A column of the trajectory: one number per sample.
py::array_t<double> column(const TeleopResult& r, double TeleopSample::*field) {
  py::array_t<double> a(static_cast<py::ssize_t>(r.samples.size()));
  auto w = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    w(static_cast<py::ssize_t>(i)) = r.samples[i].*field;
  return a;
}

// Stacked rows of a vector field: (k, size).
template <typename V>
py::array_t<double> rows(const TeleopResult& r, V TeleopSample::*field) {
  const py::ssize_t k = static_cast<py::ssize_t>(r.samples.size());
  const py::ssize_t n = r.samples.empty() ? 0 : (r.samples.front().*field).size();
  py::array_t<double> a({k, n});
  auto w = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < k; ++i)
    for (py::ssize_t j = 0; j < n; ++j)
      w(i, j) = (r.samples[static_cast<std::size_t>(i)].*field)(j);
  return a;
}

std::string csv_text(const TeleopResult& r) {
  std::ostringstream os;
  write_trajectory_csv(r, os);
  return os.str();
}

void bind_simulation(py::module_& m) {
  py::class_<TeleopSample>(m, "TeleopSample", "One recorded instant (inertial frame).")
      .def_readonly("t", &TeleopSample::t, "time [s]")
      .def_property_readonly(
          "q", [](const TeleopSample& s) { return from_vector(s.q); }, "joints [rad], (n,)")
      .def_property_readonly(
          "qd", [](const TeleopSample& s) { return from_vector(s.qd); },
          "joint rates [rad/s], (n,): commanded (kinematic mode) or actual (dynamic)")
      .def_property_readonly(
          "p_WE", [](const TeleopSample& s) { return from_vector(s.p_WE); },
          "end-point position [m], (3,)")
      .def_property_readonly(
          "w_WB", [](const TeleopSample& s) { return from_vector(s.w_WB); },
          "base angular velocity [rad/s], (3,)")
      .def_readonly("base_angle", &TeleopSample::base_angle,
                    "rotation of the base from its initial attitude [rad]")
      .def_property_readonly(
          "p_WB", [](const TeleopSample& s) { return from_vector(s.p_WB); },
          "base centroid position [m], (3,)")
      .def_property_readonly(
          "q_WB",
          [](const TeleopSample& s) {
            return from_vector(Eigen::Vector4d(s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z()));
          },
          "base attitude (w, x, y, z), base -> inertial, (4,)")
      .def_readonly("det_JJt", &TeleopSample::det_JJt, "det(J_GJ J_GJ')")
      .def_readonly("sigma_min", &TeleopSample::sigma_min, "smallest singular value of J_GJ")
      .def_readonly("cTc", &TeleopSample::cTc, "c'c, NaN where the law has no c")
      .def_readonly("orientation_error", &TeleopSample::orientation_error,
                    "rotation of the end-point frame from its initial attitude [rad]")
      .def_readonly("coupling_momentum", &TeleopSample::coupling_momentum,
                    "|Ht_wphi qd| [kg m^2/s]")
      .def_readonly("speed_ratio", &TeleopSample::speed_ratio,
                    "the task speed the rates give as a fraction of l")
      .def_readonly("limit", &TeleopSample::limit, "ControlLimit that acted")
      .def_readonly("limited_joint", &TeleopSample::limited_joint,
                    "coordinate whose limit acted (0-based), or -1")
      .def_readonly("travel", &TeleopSample::travel,
                    "end-point displacement along the commanded direction [m]")
      .def_readonly("path_deviation", &TeleopSample::path_deviation,
                    "distance of the end point from the commanded line [m]")
      .def_readonly("stacked_deviation", &TeleopSample::stacked_deviation,
                    "largest distance of a stacked end point from its line (held: its start) [m]")
      .def_readonly("momentum_error", &TeleopSample::momentum_error,
                    "|(P; L_origin) - momentum| [kg m/s, kg m^2/s]")
      .def_readonly("code", &TeleopSample::code, "ControlCode of the step");

  py::class_<TeleopResult> r(m, "TeleopResult",
                             "A recorded trajectory: one row per sample, first = initial state; "
                             "the properties are new numpy arrays (inertial frame).");
  r.def_readonly("reason", &TeleopResult::reason, "StopReason")
      .def_readonly("steps", &TeleopResult::steps, "steps taken")
      .def("__len__", [](const TeleopResult& self) { return self.samples.size(); })
      .def(
          "sample",
          [](const TeleopResult& self, py::ssize_t i) {
            const auto k = static_cast<py::ssize_t>(self.samples.size());
            if (i < -k || i >= k) {
              throw py::index_error("TeleopResult.sample: index " + std::to_string(i) +
                                    " out of range for " + std::to_string(k) + " samples");
            }
            return self.samples[static_cast<std::size_t>(i < 0 ? i + k : i)];
          },
          py::arg("i"), "sample i (a copy; negative counts from the end)")
      .def_property_readonly(
          "t", [](const TeleopResult& s) { return column(s, &TeleopSample::t); }, "(k,) [s]")
      .def_property_readonly(
          "q", [](const TeleopResult& s) { return rows(s, &TeleopSample::q); }, "(k, n) [rad]")
      .def_property_readonly(
          "qd", [](const TeleopResult& s) { return rows(s, &TeleopSample::qd); }, "(k, n) [rad/s]")
      .def_property_readonly(
          "p_WE", [](const TeleopResult& s) { return rows(s, &TeleopSample::p_WE); },
          "end-point position, (k, 3) [m]")
      .def_property_readonly(
          "w_WB", [](const TeleopResult& s) { return rows(s, &TeleopSample::w_WB); },
          "base angular velocity, (k, 3) [rad/s]")
      .def_property_readonly(
          "p_WB", [](const TeleopResult& s) { return rows(s, &TeleopSample::p_WB); },
          "base centroid position, (k, 3) [m]")
      .def_property_readonly(
          "q_WB",
          [](const TeleopResult& s) {
            py::array_t<double> a({static_cast<py::ssize_t>(s.samples.size()), py::ssize_t{4}});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.samples.size(); ++i) {
              const Eigen::Quaterniond& q = s.samples[i].q_WB;
              const auto k = static_cast<py::ssize_t>(i);
              w(k, 0) = q.w();
              w(k, 1) = q.x();
              w(k, 2) = q.y();
              w(k, 3) = q.z();
            }
            return a;
          },
          "base attitude (w, x, y, z), (k, 4)");
  // the scalar columns, (k,) each
  const std::pair<const char*, double TeleopSample::*> scalars[] = {
      {"base_angle", &TeleopSample::base_angle},
      {"det_JJt", &TeleopSample::det_JJt},
      {"sigma_min", &TeleopSample::sigma_min},
      {"cTc", &TeleopSample::cTc},
      {"orientation_error", &TeleopSample::orientation_error},
      {"coupling_momentum", &TeleopSample::coupling_momentum},
      {"travel", &TeleopSample::travel},
      {"path_deviation", &TeleopSample::path_deviation},
      {"momentum_error", &TeleopSample::momentum_error}};
  for (const auto& [name, field] : scalars) {
    r.def_property_readonly(
        name, [field = field](const TeleopResult& s) { return column(s, field); },
        "(k,), as TeleopSample's field of that name");
  }
  r.def_property_readonly(
       "code",
       [](const TeleopResult& s) {
         py::array_t<int> a(static_cast<py::ssize_t>(s.samples.size()));
         auto w = a.mutable_unchecked<1>();
         for (std::size_t i = 0; i < s.samples.size(); ++i)
           w(static_cast<py::ssize_t>(i)) = static_cast<int>(s.samples[i].code);
         return a;
       },
       "(k,) int: int(ControlCode) of each sample")
      .def(
          "to_csv",
          [](const TeleopResult& self, py::object path) -> py::object {
            std::string text;
            {
              py::gil_scoped_release release;
              text = csv_text(self);
            }
            if (path.is_none()) return py::str(text);
            const auto file = py::module_::import("os").attr("fspath")(path).cast<std::string>();
            {
              py::gil_scoped_release release;
              io::write_file(file, text);
            }
            return py::none();
          },
          py::arg("path") = py::none(),
          "The trajectory CSV as `spacedyn teleop` writes it (columns t, q1..qn, dq1..dqn, "
          "pe_x, pe_y, pe_z, base_angle, det_JJt, sigma_min, cTc, orientation_error, "
          "coupling_momentum, travel, path_deviation, momentum_error, base_x, base_y, base_z, "
          "base_qw, base_qx, base_qy, base_qz): the text if path is "
          "None, else written to path (OutputError on failure) and None returned.");

  py::class_<TeleopSimulation>(m, "TeleopSimulation",
                               "A running teleoperation simulation, stepped from Python; keeps "
                               "`model` alive.")
      .def(py::init<const Model&, const TeleopOptions&, const State&>(), py::arg("model"),
           py::arg("options"), py::arg("initial"), py::keep_alive<1, 2>(),
           "Starts at `initial` (its velocities replaced by the momentum solution). ValueError "
           "(InputError 'teleop: ...') for invalid options, end point or state.")
      .def("step", &TeleopSimulation::step,
           "Advances one step; returns the StopReason (None_ while running).")
      .def("set_command", &TeleopSimulation::set_command, py::arg("command"),
           "Changes the command from the next step on.")
      .def("set_law", &TeleopSimulation::set_law, py::arg("law"),
           "Changes the law from the next step on.")
      .def_property_readonly(
          "options", [](const TeleopSimulation& s) { return TeleopOptions(s.options()); },
          "the options (a copy)")
      .def_property_readonly(
          "sample", [](const TeleopSimulation& s) { return TeleopSample(s.sample()); },
          "the current instant (a copy)")
      .def_property_readonly(
          "state", [](const TeleopSimulation& s) { return State(s.state()); },
          "the current state (a copy)");

  m.def(
      "run_teleop",
      [](const Model& model, const TeleopOptions& options, const State& initial) {
        // copies: nothing Python owns is read while the GIL is released
        const TeleopOptions o = options;
        const State x = initial;
        py::gil_scoped_release release;
        return run_teleop(model, o, x);
      },
      py::arg("model"), py::arg("options"), py::arg("initial"),
      doc("Runs a simulation to its stop condition, recording every options.record_every-th "
          "step and the last; a TeleopResult. Releases the GIL. ValueError as TeleopSimulation.")
          .c_str());
  m.def(
      "write_trajectory_csv",
      [](const TeleopResult& result, py::object path) {
        const auto file = py::module_::import("os").attr("fspath")(path).cast<std::string>();
        py::gil_scoped_release release;
        io::write_file(file, csv_text(result));
      },
      py::arg("result"), py::arg("path"), "result.to_csv(path).");
}

void bind_paper(py::module_& m) {
  py::class_<cli::PaperScenario>(m, "PaperScenario",
                                 "One of the paper's simulations on the built-in rrc7.")
      .def_readonly("name", &cli::PaperScenario::name, "CSV base name, e.g. 'fig1_pinv'")
      .def_readonly("title", &cli::PaperScenario::title, "figure title")
      .def_readonly("law", &cli::PaperScenario::law, "ControlLaw")
      .def_readonly("configuration", &cli::PaperScenario::configuration,
                    "1 or 2: initial q is rrc7_q_init1() or rrc7_q_init2()")
      .def_property_readonly(
          "options", [](const cli::PaperScenario& s) { return TeleopOptions(s.options); },
          "TeleopOptions (a copy)");
  m.def(
      "paper_scenarios",
      [] {
        py::list list;
        for (cli::PaperScenario& s : cli::paper_scenarios()) list.append(std::move(s));
        return list;
      },
      "The six scenarios of `spacedyn reproduce`, in order: fig1_pinv, fig2_sc_pinv, "
      "fig3_sc_nsm_q1, fig4_sc_nsm_q2, fig5_sc_pinv_q2, dls_q1.");
  m.def(
      "reproduce",
      [](py::object out_dir, bool plots) {
        std::vector<std::string> args = {
            "--out", py::module_::import("os").attr("fspath")(out_dir).cast<std::string>()};
        if (!plots) args.emplace_back("--no-plots");
        std::ostringstream out, err;
        int status = 0;
        {
          py::gil_scoped_release release;
          status = cli::run_reproduce(args, out, err);
        }
        if (status == 0) return err.str() + out.str();
        // the tool's error lines, as it prints them
        std::istringstream lines(err.str());
        std::string line, message;
        while (std::getline(lines, line))
          if (line.rfind("spacedyn reproduce: error: ", 0) == 0)
            message += (message.empty() ? "" : "\n") + line;
        if (message.empty()) message = err.str();
        if (status == 1) throw OutputError(message);
        throw InputError(message);
      },
      py::arg("out_dir"), py::arg("plots") = false,
      "`spacedyn reproduce --out out_dir [--no-plots]`: the six scenarios' CSV files, "
      "summary.json, summary.md (and with plots=True the gnuplot plots) in out_dir; returns the "
      "progress log. Releases the GIL. OutputError (OSError) if a file cannot be written or "
      "gnuplot fails, InputError (ValueError) for other failures, with the tool's error text.");
}

}  // namespace

void bind_teleop(py::module_& m) {
  bind_enums(m);
  bind_controller(m);
  bind_options(m);
  bind_simulation(m);
  bind_paper(m);
}

}  // namespace spacedyn::python
