// Model building: the enums, LinkParameters and its parts, ModelOptions, Model, the built-in
// rrc7 model, JSON link-parameter files and URDF import/export.
#include "spacedyn/model.hpp"

#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <iomanip>
#include <sstream>

#include "convert.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/models/rrc7.hpp"

namespace spacedyn::python {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

// A read-write numpy property of T: `get` gives the value as an array, `set` takes any object
// and converts it with the field's name (e.g. "LinkParameters.c0") in its errors.
template <typename T, typename Get, typename Set>
void array_property(py::class_<T>& cls, const char* field, Get get, Set set, const char* doc) {
  const std::string name = std::string(py::str(cls.attr("__name__"))) + "." + field;
  cls.def_property(
      field, get, [name, set](T& self, py::handle value) { set(self, value, name); }, doc);
}

// A str or path-like object as a file name (os.fspath).
std::string fspath(py::handle path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

void check_index(int value, int first, int last, const char* function, const char* what) {
  if (value < first || value > last) {
    throw py::index_error(std::string(function) + ": " + what + " " + std::to_string(value) +
                          " is not " + std::to_string(first) + ".." + std::to_string(last));
  }
}

void bind_link_parameters(py::module_& m) {
  py::class_<JointLimits>(m, "JointLimits", "A joint's limits (URDF <limit>); not enforced.")
      .def(py::init<>())
      .def(py::init([](double lower, double upper, double effort, double velocity) {
             return JointLimits{lower, upper, effort, velocity};
           }),
           py::arg("lower"), py::arg("upper"), py::arg("effort") = 0.0, py::arg("velocity") = 0.0)
      .def_readwrite("lower", &JointLimits::lower, "lowest position [rad or m]")
      .def_readwrite("upper", &JointLimits::upper, "highest position [rad or m]")
      .def_readwrite("effort", &JointLimits::effort, "largest effort [N m or N]")
      .def_readwrite("velocity", &JointLimits::velocity, "largest rate [rad/s or m/s]")
      .def(py::self == py::self)
      .def("__repr__", [](const JointLimits& l) {
        return "spacedyn.JointLimits(" + number(l.lower) + ", " + number(l.upper) + ", " +
               number(l.effort) + ", " + number(l.velocity) + ")";
      });

  py::class_<Mimic>(m, "Mimic",
                    "A mimic joint (URDF <mimic>): q_i = multiplier q_joint + offset; it has no "
                    "coordinate of its own.")
      .def(py::init<>())
      .def(py::init([](int joint, double multiplier, double offset) {
             return Mimic{joint, multiplier, offset};
           }),
           py::arg("joint"), py::arg("multiplier") = 1.0, py::arg("offset") = 0.0)
      .def_readwrite("joint", &Mimic::joint, "the joint followed, 1..n")
      .def_readwrite("multiplier", &Mimic::multiplier, "[1, or m/rad, rad/m]")
      .def_readwrite("offset", &Mimic::offset, "[rad or m]")
      .def(py::self == py::self)
      .def("__repr__", [](const Mimic& x) {
        return "spacedyn.Mimic(" + std::to_string(x.joint) + ", " + number(x.multiplier) + ", " +
               number(x.offset) + ")";
      });

  py::class_<FrameParameters> frame(
      m, "FrameParameters",
      "A named frame fixed on a body (frame F of docs/conventions.md), given in the body frame L.");
  frame.def(py::init<>())
      .def_readwrite("name", &FrameParameters::name, "unique among the frames and the bodies")
      .def_readwrite("body", &FrameParameters::body, "0 = the base, i = link i");
  array_property(
      frame, "p_LF", [](const FrameParameters& f) { return from_vector(f.p_LF); },
      [](FrameParameters& f, py::handle v, const std::string& n) { f.p_LF = to_vector3(v, n); },
      "body centroid -> frame origin, body frame L [m], shape (3,)");
  array_property(
      frame, "Qf", [](const FrameParameters& f) { return from_vector(f.Qf); },
      [](FrameParameters& f, py::handle v, const std::string& n) { f.Qf = to_vector3(v, n); },
      "frame axes in L as (roll, pitch, yaw) [rad]: R_LF = Rx Ry Rz, shape (3,)");

  using P = LinkParameters;
  py::class_<P> p(m, "LinkParameters",
                  "SpaceDyn's link parameters (LP). Links 1..n; row k of every per-link array is "
                  "link k+1. SI units. Lists are copies: assign the whole field to change it.");
  p.def(py::init<>())
      .def_readwrite("name", &P::name, "model name (free text)")
      .def_readwrite("base", &P::base, "BaseType.Free or BaseType.Fixed")
      .def_readwrite("J_type", &P::J_type, "'R' (revolute) or 'P' (prismatic) per link, n chars")
      .def_readwrite("m0", &P::m0, "base mass [kg]")
      .def_readwrite("link_names", &P::link_names, "n strings or empty (\"link1\", ...)")
      .def_readwrite("base_name", &P::base_name, "empty means \"base\"")
      .def_readwrite("joint_names", &P::joint_names, "n strings or empty (\"joint1\", ...)")
      .def_readwrite("joint_limits", &P::joint_limits,
                     "n entries (JointLimits or None) or empty (no joint has limits)")
      .def_readwrite("frames", &P::frames, "named frames (list of FrameParameters)")
      .def_readwrite("mimic", &P::mimic,
                     "n entries (Mimic or None for an independent joint) or empty (none)")
      .def_property_readonly("num_q", &P::num_q, "n, the number of joints (len(BB))");
  array_property(
      p, "gravity", [](const P& s) { return from_vector(s.gravity); },
      [](P& s, py::handle v, const std::string& n) { s.gravity = to_vector3(v, n); },
      "gravity [m/s^2], inertial frame, shape (3,)");
  p.def_property(
      "BB", [](const P& s) { return s.BB; },
      [](P& s, py::handle v) { s.BB = to_int_list(v, "LinkParameters.BB"); },
      "parent of link i (0 = base), BB[i] < i; n integers");
  p.def_property(
      "SE", [](const P& s) { return s.SE; },
      [](P& s, py::handle v) { s.SE = to_int_list(v, "LinkParameters.SE"); },
      "1 if link i carries an end point, else 0; n integers");
  array_property(
      p, "inertia0", [](const P& s) { return from_matrix(s.inertia0); },
      [](P& s, py::handle v, const std::string& n) { s.inertia0 = to_matrix3(v, n); },
      "base inertia about its centroid, base frame [kg m^2], shape (3, 3)");
  array_property(
      p, "m",
      [](const P& s) {
        return from_vector(
            Eigen::Map<const Eigen::VectorXd>(s.m.data(), static_cast<Eigen::Index>(s.m.size())));
      },
      [](P& s, py::handle v, const std::string& n) {
        const Eigen::VectorXd x = to_vector(v, n, -1);
        s.m.assign(x.data(), x.data() + x.size());
      },
      "link masses [kg], shape (n,)");
  array_property(
      p, "inertia", [](const P& s) { return from_matrix3_list(s.inertia); },
      [](P& s, py::handle v, const std::string& n) { s.inertia = to_matrix3_list(v, n); },
      "link inertias about their centroids, link frames [kg m^2], shape (n, 3, 3)");
  const auto vectors = [&p](const char* field, std::vector<Eigen::Vector3d> P::*member,
                            const char* doc) {
    array_property(
        p, field, [member](const P& s) { return from_vector3_list(s.*member); },
        [member](P& s, py::handle v, const std::string& n) { s.*member = to_vector3_list(v, n); },
        doc);
  };
  vectors("c0", &P::c0, "base centroid -> joint i, base frame [m] (links with BB = 0), (n, 3)");
  vectors("ce", &P::ce, "centroid of link i -> its end point, link frame [m] (SE = 1), (n, 3)");
  vectors("Qi", &P::Qi, "parent-to-link rotation at q = 0 as (roll, pitch, yaw) [rad], (n, 3)");
  vectors("Qe", &P::Qe, "link-to-end-point rotation as (roll, pitch, yaw) [rad], (n, 3)");
  p.def_property(
      "cc",
      [](const P& s) {
        py::dict d;
        for (const auto& [key, v] : s.cc) d[py::make_tuple(key.first, key.second)] = from_vector(v);
        return d;
      },
      [](P& s, py::handle value) {
        const std::string name = "LinkParameters.cc";
        if (!py::isinstance<py::dict>(value)) {
          throw py::type_error(name + ": expected a dict {(i, j): 3-vector}");
        }
        std::map<std::pair<int, int>, Eigen::Vector3d> cc;
        for (const auto& item : py::reinterpret_borrow<py::dict>(value)) {
          const std::vector<int> key = to_int_list(item.first, name + " key");
          if (key.size() != 2) throw py::value_error(name + ": a key is not a pair (i, j)");
          const std::string at =
              name + "[(" + std::to_string(key[0]) + ", " + std::to_string(key[1]) + ")]";
          cc[{key[0], key[1]}] = to_vector3(item.second, at);
        }
        s.cc = std::move(cc);
      },
      "{(i, j): centroid of link i -> joint j, link-i frame [m]} with 1-based (i, j); a missing "
      "entry is zero");
  p.def("__repr__", [](const P& s) {
    return "spacedyn.LinkParameters('" + s.name + "', " + std::to_string(s.num_q()) + " links)";
  });
}

void bind_io(py::module_& m) {
  // The values the paper leaves open, each overridable.
  py::class_<Rrc7Assumptions> a(m, "Rrc7Assumptions",
                                "The rrc7 values the paper does not determine "
                                "(docs/models/rrc7.md); each may be overridden.");
  a.def(py::init<>());
  const auto vector3 = [&a](const char* field, Eigen::Vector3d Rrc7Assumptions::*member,
                            const char* doc) {
    array_property(
        a, field, [member](const Rrc7Assumptions& s) { return from_vector(s.*member); },
        [member](Rrc7Assumptions& s, py::handle v, const std::string& name) {
          s.*member = to_vector3(v, name);
        },
        doc);
  };
  vector3("c0", &Rrc7Assumptions::c0, "base centroid -> joint 1, base frame [m], (3,)");
  vector3("Q1", &Rrc7Assumptions::Q1, "joint-1 mount rotation (roll, pitch, yaw) [rad], (3,)");
  vector3("ce", &Rrc7Assumptions::ce, "link-7 centroid -> end point, link-7 frame [m], (3,)");
  vector3("Qe", &Rrc7Assumptions::Qe, "end-point frame rotation in link 7 [rad], (3,)");
  m.def(
      "rrc7_parameters",
      [](const Rrc7Assumptions& assumptions) { return rrc7_parameters(assumptions); },
      py::arg_v("assumptions", Rrc7Assumptions{}, "Rrc7Assumptions()"),
      "Link parameters of rrc7, the paper's 7-DOF arm on a 2469 kg satellite (free base, no "
      "gravity, one end point on link 7; docs/models/rrc7.md), with the given assumptions "
      "(default Rrc7Assumptions()).");
  m.def("with_end_points", &with_end_points, py::arg("parameters"), py::arg("names"),
        "A copy of the parameters whose end points are replaced by one at each named frame or "
        "link (a link's end point at its joint point with the link axes). ModelError naming "
        "the end point and the rule.");
  m.def(
      "rrc7_q_init1", [] { return from_vector(rrc7_q_init1()); },
      "The paper's initial configuration 1: joint angles q, shape (7,) [rad].");
  m.def(
      "rrc7_q_init2", [] { return from_vector(rrc7_q_init2()); },
      "The paper's initial configuration 2: joint angles q, shape (7,) [rad].");
  m.def("read_link_parameters", &read_link_parameters, py::arg("path"),
        "Reads a JSON link-parameter file (docs/model-formats.md). InputError if it cannot be "
        "read, ModelError for its content.");
  m.def("link_parameters_from_json", &link_parameters_from_json, py::arg("text"),
        py::arg("source") = "input",
        "Parses JSON link parameters; `source` names the input in ModelError messages.");
  m.def("link_parameters_to_json", &link_parameters_to_json, py::arg("parameters"),
        "JSON text of the parameters with full round-trip precision. ModelError on a non-finite "
        "value.");
  m.def(
      "write_link_parameters",
      [](const LinkParameters& p, py::handle path) { write_link_parameters(p, fspath(path)); },
      py::arg("parameters"), py::arg("path"),
      "Writes link_parameters_to_json to the file `path` (str or path-like) atomically; "
      "OutputError naming the path if the write fails (an existing file is then unchanged).");

  py::class_<UrdfImport>(m, "UrdfImport", "The result of import_urdf_file / import_urdf_string.")
      .def_readonly("parameters", &UrdfImport::parameters, "LinkParameters (Model validates them)")
      .def_readonly("source", &UrdfImport::source, "file name (or the source name given)")
      .def_readonly("robot_name", &UrdfImport::robot_name, "<robot name>")
      .def_readonly("end_points", &UrdfImport::end_points, "URDF link of end point k")
      .def_readonly("notes", &UrdfImport::notes, "merges and assumptions, one sentence each")
      .def_property_readonly(
          "warnings", [](const UrdfImport& u) { return warning_texts(u.warnings); },
          "non-physical inertias found, one line each (InertiaWarning::text)");
  const auto urdf_options = [](bool fixed_base, std::vector<std::string> end_points,
                               py::handle gravity, InertiaPolicy inertia) {
    UrdfOptions o;
    o.fixed_base = fixed_base;
    o.end_points = std::move(end_points);
    if (!gravity.is_none()) o.gravity = to_vector3(gravity, "gravity");
    o.inertia = inertia;
    return o;
  };
  m.def(
      "import_urdf_file",
      [urdf_options](const std::string& path, bool fixed_base, std::vector<std::string> end_points,
                     py::object gravity, InertiaPolicy inertia) {
        return import_urdf_file(path,
                                urdf_options(fixed_base, std::move(end_points), gravity, inertia));
      },
      py::arg("path"), py::arg("fixed_base") = false,
      py::arg("end_points") = std::vector<std::string>{}, py::arg("gravity") = py::none(),
      py::arg("inertia") = InertiaPolicy::Warn,
      "Imports a URDF file (docs/urdf.md). end_points: URDF link names carrying the end points "
      "(default every leaf link); gravity: inertial [m/s^2], shape (3,), default zero. "
      "InputError if the file cannot be read, ModelError for its content.");
  m.def(
      "import_urdf_string",
      [urdf_options](const std::string& xml, const std::string& source_name, bool fixed_base,
                     std::vector<std::string> end_points, py::object gravity,
                     InertiaPolicy inertia) {
        return import_urdf_string(
            xml, source_name, urdf_options(fixed_base, std::move(end_points), gravity, inertia));
      },
      py::arg("xml"), py::arg("source_name") = "input", py::arg("fixed_base") = false,
      py::arg("end_points") = std::vector<std::string>{}, py::arg("gravity") = py::none(),
      py::arg("inertia") = InertiaPolicy::Warn, "import_urdf_file on URDF text.");
  // Export names (the per-joint overrides UrdfExportOptions::joints are not bound).
  py::class_<UrdfExportOptions>(m, "UrdfExportOptions",
                                "Names to write with export_urdf (joint names, types and limits "
                                "come from the parameters).")
      .def(py::init<>())
      .def(py::init([](std::string robot_name, std::vector<std::string> end_point_names) {
             UrdfExportOptions o;
             o.robot_name = std::move(robot_name);
             o.end_point_names = std::move(end_point_names);
             return o;
           }),
           py::arg("robot_name") = "", py::arg("end_point_names") = std::vector<std::string>{})
      .def_readwrite("robot_name", &UrdfExportOptions::robot_name,
                     "<robot name>; empty: parameters.name, else \"robot\"")
      .def_readwrite("end_point_names", &UrdfExportOptions::end_point_names,
                     "frame link name per end point; empty or missing: \"<link>_end_point\"");
  m.def("export_options", &export_options, py::arg("urdf_import"),
        "Export options that keep an import's robot name and end-point names.");
  m.def(
      "export_urdf",
      [](const LinkParameters& p, const UrdfExportOptions& o) { return export_urdf(p, o); },
      py::arg("parameters"), py::arg_v("options", UrdfExportOptions{}, "UrdfExportOptions()"),
      "URDF text of the parameters (docs/urdf.md, \"Export\"); ModelError if they are invalid "
      "or names collide.");
  m.def(
      "write_urdf_file",
      [](const LinkParameters& p, py::handle path, const UrdfExportOptions& o) {
        write_urdf_file(p, fspath(path), o);
      },
      py::arg("parameters"), py::arg("path"),
      py::arg_v("options", UrdfExportOptions{}, "UrdfExportOptions()"),
      "Writes export_urdf to the file `path` (str or path-like) atomically; ModelError as "
      "export_urdf, OutputError naming the path if the write fails.");
}

void bind_model_class(py::module_& m) {
  py::class_<ModelOptions>(m, "ModelOptions", "Options of Model's constructor.")
      .def(py::init<>())
      .def(py::init([](InertiaPolicy inertia, bool fast_paths) {
             ModelOptions o;
             o.inertia = inertia;
             o.fast_paths = fast_paths;
             return o;
           }),
           py::arg("inertia") = InertiaPolicy::Warn, py::arg("fast_paths") = true)
      .def_readwrite("inertia", &ModelOptions::inertia, "what to do with a non-physical inertia")
      .def_readwrite("fast_paths", &ModelOptions::fast_paths,
                     "take the structure fast paths where the model allows (default True)");

  py::class_<EndPoint>(m, "EndPoint", "One end point of a Model (by increasing link index).")
      .def_readonly("link", &EndPoint::link, "carrying link, 1..n")
      .def_readonly("chain", &EndPoint::chain, "links from the base to `link`, 1-based")
      .def_property_readonly(
          "p_LE", [](const EndPoint& e) { return from_vector(e.p_LE); },
          "link centroid -> end point, link frame [m] (ce), shape (3,)")
      .def_property_readonly(
          "R_LE", [](const EndPoint& e) { return from_matrix(e.R_LE); },
          "end-point frame in the link frame (from Qe), shape (3, 3)");

  py::class_<Model>(m, "Model",
                    "An immutable, validated link tree. Bodies 0..n: 0 is the base, i >= 1 is "
                    "link i, moved by joint i whose coordinate is q[i-1].")
      .def(py::init([](const LinkParameters& p, const std::optional<ModelOptions>& options) {
             return Model(p, options.value_or(ModelOptions{}));
           }),
           py::arg("parameters"), py::arg("options") = py::none(),
           "Validates the parameters and builds the model; ModelError naming the link and the "
           "rule on bad input.")
      .def_property_readonly("num_q", &Model::num_q,
                             "joint coordinates: the independent joints (n without mimic joints)")
      .def_property_readonly("num_v", &Model::num_v, "generalized velocities: 6 + num_q or num_q")
      .def_property_readonly("has_mimic", &Model::has_mimic, "True if some joint is a mimic")
      .def_property_readonly(
          "body_model", [](const Model& model) { return model.body_model(); },
          "the same tree with every joint independent (a copy; the model itself without mimic "
          "joints)")
      .def(
          "mimic",
          [](const Model& model, int i) {
            check_index(i, 1, model.num_links(), "Model.mimic", "joint");
            return model.mimic(i);
          },
          py::arg("i"), "joint i's Mimic as given, or None")
      .def(
          "joint_coordinate",
          [](const Model& model, int i) {
            check_index(i, 1, model.num_links(), "Model.joint_coordinate", "joint");
            return model.joint_coordinate(i);
          },
          py::arg("i"),
          "index k in q of joint i's coordinate: q_i = joint_multiplier(i) q[k] + joint_offset(i)")
      .def(
          "joint_multiplier",
          [](const Model& model, int i) {
            check_index(i, 1, model.num_links(), "Model.joint_multiplier", "joint");
            return model.joint_multiplier(i);
          },
          py::arg("i"), "joint i's multiplier through its chain of mimics (1: independent)")
      .def(
          "joint_offset",
          [](const Model& model, int i) {
            check_index(i, 1, model.num_links(), "Model.joint_offset", "joint");
            return model.joint_offset(i);
          },
          py::arg("i"), "joint i's offset through its chain of mimics [rad or m] (0: independent)")
      .def(
          "coordinate_joint",
          [](const Model& model, int k) {
            check_index(k, 0, model.num_q() - 1, "Model.coordinate_joint", "coordinate");
            return model.coordinate_joint(k);
          },
          py::arg("k"), "the independent joint (1..n) whose coordinate is q[k]")
      .def_property_readonly("num_links", &Model::num_links, "n (links besides the base)")
      .def_property_readonly("num_endpoints", &Model::num_endpoints, "end points")
      .def_property_readonly("num_frames", &Model::num_frames, "named frames")
      .def_property_readonly("free_base", &Model::free_base, "True for a free-floating base")
      .def_property_readonly("base_type", &Model::base_type, "BaseType")
      .def_property_readonly("total_mass", &Model::total_mass, "m0 + sum m_i [kg]")
      .def_property_readonly(
          "gravity", [](const Model& model) { return from_vector(model.gravity()); },
          "[m/s^2], inertial, shape (3,)")
      .def_property_readonly("id", &Model::id, "identity unique in the process (kept by copies)")
      .def_property_readonly("parameters", &Model::parameters,
                             "the parameters the model was built from (a copy)")
      .def_property_readonly(
          "warnings", [](const Model& model) { return warning_texts(model.warnings()); },
          "non-physical inertias found (InertiaPolicy Warn or Repair), one line each")
      .def_property_readonly("endpoints", &Model::endpoints, "list of EndPoint")
      .def(
          "body_name",
          [](const Model& model, int b) {
            check_index(b, 0, model.num_links(), "Model.body_name", "body");
            return model.body_name(b);
          },
          py::arg("b"), "name of body b (0 = the base)")
      .def(
          "joint_name",
          [](const Model& model, int i) {
            check_index(i, 1, model.num_links(), "Model.joint_name", "joint");
            return model.joint_name(i);
          },
          py::arg("i"), "name of joint i (1..n)")
      .def(
          "endpoint_of_link",
          [](const Model& model, int b) {
            check_index(b, 0, model.num_links(), "Model.endpoint_of_link", "body");
            return model.endpoint_of_link(b);
          },
          py::arg("b"), "index of the end point carried by body b, or -1")
      .def("body_index", &Model::body_index, py::arg("name"), "body named `name`, or -1")
      .def("joint_index", &Model::joint_index, py::arg("name"), "joint named `name`, or -1")
      .def("frame_index", &Model::frame_index, py::arg("name"), "named frame's index, or -1")
      .def("endpoint_index", &Model::endpoint_index, py::arg("link_name"),
           "end point carried by the link named `link_name`, or -1")
      .def("__repr__", [](const Model& model) {
        return "spacedyn.Model('" + model.parameters().name + "', " +
               std::to_string(model.num_q()) + " joints, " +
               (model.free_base() ? "free" : "fixed") + " base, " + number(model.total_mass()) +
               " kg)";
      });
}

}  // namespace

void bind_model(py::module_& m) {
  py::enum_<JointType>(m, "JointType")
      .value("Revolute", JointType::Revolute)
      .value("Prismatic", JointType::Prismatic);
  py::enum_<BaseType>(m, "BaseType").value("Free", BaseType::Free).value("Fixed", BaseType::Fixed);
  py::enum_<InertiaPolicy>(m, "InertiaPolicy",
                           "What loading does with a non-physical inertia (docs/conventions.md)")
      .value("Warn", InertiaPolicy::Warn)
      .value("Repair", InertiaPolicy::Repair)
      .value("Strict", InertiaPolicy::Strict);
  bind_link_parameters(m);
  bind_model_class(m);
  bind_io(m);
}

}  // namespace spacedyn::python
