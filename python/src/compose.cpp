// Composition: Mount, append_model, with_base_mass and assembly files (docs/composition.md).
#include "spacedyn/compose.hpp"

#include <pybind11/stl.h>

#include "convert.hpp"
#include "spacedyn/io/assembly.hpp"

namespace spacedyn::python {

void bind_compose(py::module_& m) {
  py::class_<Mount> mount(m, "Mount",
                          "Where append_model fixes a model on another: the mount M given in the "
                          "host's parent frame P and in the arm's base frame A (compose.hpp).");
  mount.def(py::init<>())
      .def_readwrite("parent", &Mount::parent,
                     "a body or named frame of the host; empty: the host's base")
      .def_readwrite("prefix", &Mount::prefix, "put before every name of the mounted model");
  // (name, member, doc) of the four pose arrays, each checked as it is set
  const auto matrix = [&mount](const char* field, Eigen::Matrix3d Mount::*member, const char* doc) {
    const std::string name = std::string("Mount.") + field;
    mount.def_property(
        field, [member](const Mount& self) { return from_matrix(self.*member); },
        [member, name](Mount& self, py::handle v) { self.*member = to_matrix3(v, name); }, doc);
  };
  const auto vector = [&mount](const char* field, Eigen::Vector3d Mount::*member, const char* doc) {
    const std::string name = std::string("Mount.") + field;
    mount.def_property(
        field, [member](const Mount& self) { return from_vector(self.*member); },
        [member, name](Mount& self, py::handle v) { self.*member = to_vector3(v, name); }, doc);
  };
  matrix("R_PM", &Mount::R_PM, "M's axes in P, shape (3, 3)");
  vector("p_PM", &Mount::p_PM, "P origin -> M origin, P [m], shape (3,)");
  matrix("R_AM", &Mount::R_AM, "M's axes in A, shape (3, 3)");
  vector("p_AM", &Mount::p_AM, "A origin -> M origin, A [m], shape (3,)");

  m.def("append_model", &append_model, py::arg("host"), py::arg("arm"), py::arg("mount"),
        "`host` with `arm` fixed on it at `mount`: new LinkParameters (the arm's base joins the "
        "parent body, its links follow the host's with the prefix). ModelError for a bad pose, "
        "an unknown parent or clashing names.");
  m.def(
      "with_base_mass",
      [](const LinkParameters& p, double m0, py::handle p_BG, py::handle I_G) {
        return with_base_mass(p, m0, to_vector3(p_BG, "p_BG"), to_matrix3(I_G, "I_G"));
      },
      py::arg("parameters"), py::arg("m0"), py::arg("p_BG"), py::arg("I_G"),
      "The parameters with the base's mass m0 [kg], centroid p_BG (from the current base frame "
      "origin, base frame [m], shape (3,)) and inertia I_G about it (base axes [kg m^2], shape "
      "(3, 3)); the base frame moves to the new centroid.");

  py::class_<Assembly>(m, "Assembly", "The robot an assembly file describes.")
      .def_readonly("parameters", &Assembly::parameters, "LinkParameters of the whole robot")
      .def_readonly("source", &Assembly::source, "the assembly file")
      .def_readonly("notes", &Assembly::notes, "what was mounted where, one sentence each")
      .def_property_readonly(
          "warnings", [](const Assembly& a) { return warning_texts(a.warnings); },
          "non-physical inertias found, one line each");
  m.def("read_assembly_file", &read_assembly_file, py::arg("path"),
        py::arg("inertia") = InertiaPolicy::Warn,
        "Reads an assembly file (docs/composition.md); part paths are relative to its "
        "directory. InputError if a file cannot be read, ModelError for the content.");
  m.def("assembly_from_json", &assembly_from_json, py::arg("text"), py::arg("source") = "input",
        py::arg("directory") = "", py::arg("inertia") = InertiaPolicy::Warn,
        "read_assembly_file on JSON text; part paths relative to `directory`.");
}

}  // namespace spacedyn::python
