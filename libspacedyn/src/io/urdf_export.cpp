// URDF export of SpaceDyn link parameters with TinyXML2 (docs/urdf.md).
#include <tinyxml2.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>

#include "io/files.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/rotation.hpp"
#include "urdf_rotation.hpp"

namespace spacedyn {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using tinyxml2::XMLElement;

// Shortest text that reads back as the same double.
std::string number(double v) {
  if (v == 0.0) return "0";
  char buf[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string triple(const Vector3d& v) {
  return number(v.x()) + " " + number(v.y()) + " " + number(v.z());
}

XMLElement* child(XMLElement* parent, const char* name) {
  XMLElement* e = parent->GetDocument()->NewElement(name);
  parent->InsertEndChild(e);
  return e;
}

void origin(XMLElement* parent, const Vector3d& xyz, const Matrix3d& R) {
  XMLElement* o = child(parent, "origin");
  o->SetAttribute("xyz", triple(xyz).c_str());
  o->SetAttribute("rpy", triple(urdf_detail::urdf_rpy(R)).c_str());
}

// <inertial> at the centroid c (link frame) with inertia I in the link axes.
void inertial(XMLElement* link, double m, const Vector3d& c, const Matrix3d& I) {
  XMLElement* in = child(link, "inertial");
  origin(in, c, Matrix3d::Identity());
  child(in, "mass")->SetAttribute("value", number(m).c_str());
  XMLElement* i = child(in, "inertia");
  i->SetAttribute("ixx", number(I(0, 0)).c_str());
  i->SetAttribute("ixy", number(0.5 * (I(0, 1) + I(1, 0))).c_str());
  i->SetAttribute("ixz", number(0.5 * (I(0, 2) + I(2, 0))).c_str());
  i->SetAttribute("iyy", number(I(1, 1)).c_str());
  i->SetAttribute("iyz", number(0.5 * (I(1, 2) + I(2, 1))).c_str());
  i->SetAttribute("izz", number(I(2, 2)).c_str());
}

XMLElement* joint(XMLElement* robot, const std::string& name, const char* type,
                  const std::string& parent, const std::string& child_link) {
  XMLElement* j = child(robot, "joint");
  j->SetAttribute("name", name.c_str());
  j->SetAttribute("type", type);
  child(j, "parent")->SetAttribute("link", parent.c_str());
  child(j, "child")->SetAttribute("link", child_link.c_str());
  return j;
}

}  // namespace

UrdfExportOptions export_options(const UrdfImport& import) {
  UrdfExportOptions o;
  o.robot_name = import.robot_name;
  // the joints' names, types and limits travel in import.parameters (joint_names,
  // joint_limits), the default source of export_urdf
  o.end_point_names = import.end_points;
  return o;
}

std::string export_urdf(const LinkParameters& parameters, const UrdfExportOptions& options) {
  const Model model(parameters);  // validates sizes and physics
  const LinkParameters& p = parameters;
  const int n = p.num_q();
  if (!options.joints.empty() && static_cast<int>(options.joints.size()) != n)
    throw ModelError("URDF export: " + std::to_string(options.joints.size()) +
                     " joint entries for " + std::to_string(n) + " joints");
  if (!options.end_point_names.empty() &&
      static_cast<int>(options.end_point_names.size()) != model.num_endpoints())
    throw ModelError("URDF export: " + std::to_string(options.end_point_names.size()) +
                     " end-point names for " + std::to_string(model.num_endpoints()) +
                     " end points");

  // names: links, joints, end-point frames; all distinct
  std::vector<std::string> link(n + 1), joint_name(n + 1), end_name(n + 1);
  link[0] = model.body_name(0);
  for (int i = 1; i <= n; ++i) {
    link[i] = model.body_name(i);
    joint_name[i] = options.joints.empty() ? model.joint_name(i) : options.joints[i - 1].name;
  }
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const int i = model.endpoints()[k].link;
    // an end point named after its own link (a leaf link's frame) gets a frame of its own
    end_name[i] = options.end_point_names.empty() || options.end_point_names[k] == link[i]
                      ? link[i] + "_end_point"
                      : options.end_point_names[k];
  }
  std::set<std::string> links, joints;
  for (int i = 0; i <= n; ++i)
    for (const std::string* s : {&link[i], &end_name[i]})
      if (!s->empty() && !links.insert(*s).second)
        throw ModelError("URDF export: link name '" + *s + "' is used twice");
  for (int i = 1; i <= n; ++i) {
    if (!joints.insert(joint_name[i]).second)
      throw ModelError("URDF export: joint name '" + joint_name[i] + "' is used twice");
    if (!end_name[i].empty() && !joints.insert(joint_name[i] + "_end_point").second)
      throw ModelError("URDF export: joint name '" + joint_name[i] + "_end_point' is used twice");
  }

  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  XMLElement* robot = doc.NewElement("robot");
  doc.InsertEndChild(robot);
  robot->SetAttribute("name", (options.robot_name.empty() ? (p.name.empty() ? "robot" : p.name)
                                                          : options.robot_name)
                                  .c_str());
  robot->InsertEndChild(
      doc.NewComment(" Written by spacedyn from SpaceDyn link parameters. Each link frame sits on "
                     "its joint with SpaceDyn's link "
                     "axes (joint axis z); the base frame sits on the base centroid. "));

  // base: its frame is SpaceDyn's base frame
  XMLElement* base = child(robot, "link");
  base->SetAttribute("name", link[0].c_str());
  if (p.m0 > 0.0) inertial(base, p.m0, Vector3d::Zero(), p.inertia0);

  // link i: frame at joint i (centroid at -cc(i,i)); joint origin = parent centroid + cc(p,i) in
  // the parent frame
  for (int i = 1; i <= n; ++i) {
    const int k = i - 1;
    const int bb = p.BB[k];
    const Vector3d c_i = -model.p_LJ(i);
    const Vector3d c_parent = bb == 0 ? Vector3d::Zero() : Vector3d(-model.p_LJ(bb));
    XMLElement* l = child(robot, "link");
    l->SetAttribute("name", link[i].c_str());
    inertial(l, p.m[k], c_i, p.inertia[k]);

    // names, types and limits: the options' joints when given, else the parameters'
    const bool prismatic = p.J_type[k] == 'P';
    bool limited = model.joint_limits(i).has_value();
    JointLimits limits = limited ? *model.joint_limits(i) : JointLimits{};
    if (!options.joints.empty()) {
      const UrdfJoint& info = options.joints[k];
      limited = info.has_limits;
      limits = JointLimits{info.lower, info.upper, info.effort, info.velocity};
    }
    const char* type = prismatic ? "prismatic" : (limited ? "revolute" : "continuous");
    XMLElement* j = joint(robot, joint_name[i], type, link[bb], link[i]);
    origin(j, c_parent + model.p_PJ(i), model.R_PJ(i));
    child(j, "axis")->SetAttribute("xyz", "0 0 1");
    if (prismatic || limited) {
      XMLElement* lim = child(j, "limit");
      if (limited) {
        lim->SetAttribute("lower", number(limits.lower).c_str());
        lim->SetAttribute("upper", number(limits.upper).c_str());
      }
      lim->SetAttribute("effort", limited ? number(limits.effort).c_str() : "0");
      lim->SetAttribute("velocity", limited ? number(limits.velocity).c_str() : "0");
    }
    // end point: a massless link on a fixed joint at ce, rotated by Qe
    if (p.SE[k] == 1) {
      child(robot, "link")->SetAttribute("name", end_name[i].c_str());
      XMLElement* e = joint(robot, joint_name[i] + "_end_point", "fixed", link[i], end_name[i]);
      origin(e, c_i + p.ce[k], rpy_to_rotation(p.Qe[k]));
    }
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

void write_urdf_file(const LinkParameters& parameters, const std::string& path,
                     const UrdfExportOptions& options) {
  io::write_file(path, export_urdf(parameters, options));
}

}  // namespace spacedyn
