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
  // the named frames of each body, in the model's order
  const std::vector<Frame>& frames = model.frames();
  std::vector<std::vector<int>> frames_of(n + 1);
  for (int f = 0; f < model.num_frames(); ++f) frames_of[frames[f].body].push_back(f);
  // the frame that is link i's end point (-1: the end point gets a link of its own)
  std::vector<int> end_frame(n + 1, -1);
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const EndPoint& e = model.endpoints()[k];
    const int i = e.link;
    const std::string asked = options.end_point_names.empty() ? "" : options.end_point_names[k];
    const auto same_pose = [&](int f) {
      return (frames[f].p_LF - e.p_LE).cwiseAbs().maxCoeff() <= 1e-12 &&
             (frames[f].R_LF - e.R_LE).cwiseAbs().maxCoeff() <= 1e-12;
    };
    // a frame named as asked; else, when no other name is asked, the first frame at its pose
    for (int f : frames_of[i])
      if (frames[f].name == asked && same_pose(f)) end_frame[i] = f;
    if (end_frame[i] < 0 && (asked.empty() || asked == link[i]))
      for (int f : frames_of[i])
        if (end_frame[i] < 0 && same_pose(f)) end_frame[i] = f;
    // an end point named after its own link (a leaf link's frame) gets a frame of its own
    end_name[i] = end_frame[i] >= 0                   ? std::string()
                  : asked.empty() || asked == link[i] ? link[i] + "_end_point"
                                                      : asked;
  }
  std::set<std::string> links, joints;
  for (int i = 0; i <= n; ++i)
    for (const std::string* s : {&link[i], &end_name[i]})
      if (!s->empty() && !links.insert(*s).second)
        throw ModelError("URDF export: link name '" + *s + "' is used twice");
  for (const Frame& f : frames)
    if (!links.insert(f.name).second)
      throw ModelError("URDF export: link name '" + f.name + "' is used twice");
  for (int i = 1; i <= n; ++i) {
    if (!joints.insert(joint_name[i]).second)
      throw ModelError("URDF export: joint name '" + joint_name[i] + "' is used twice");
    if (model.endpoint_of_link(i) >= 0 && !joints.insert(joint_name[i] + "_end_point").second)
      throw ModelError("URDF export: joint name '" + joint_name[i] + "_end_point' is used twice");
  }
  // each frame's fixed joint: "<frame>_joint", made unique with a number if taken
  std::vector<std::string> frame_joint(frames.size());
  for (int f = 0; f < model.num_frames(); ++f) {
    std::string name = frames[f].name + "_joint";
    for (int k = 2; joints.count(name); ++k) name = frames[f].name + "_joint_" + std::to_string(k);
    joints.insert(name);
    frame_joint[f] = name;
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

  // Body i's frames and end point: massless links on fixed joints, in a chain from the body's
  // link (its other frames first, the end point last), so that the end point is the body's one
  // leaf link and an import chooses it by default. A body without an end point but with
  // frames and moving children carries its children on the chain's last link (no leaf there):
  // hook[i] is the link the moving children of body i hang on, with its pose in body i's link
  // frame.
  struct Hook {
    std::string link;
    Matrix3d R = Matrix3d::Identity();
    Vector3d p = Vector3d::Zero();
  };
  const auto centroid = [&](int i) { return i == 0 ? Vector3d::Zero() : Vector3d(-model.p_LJ(i)); };
  std::vector<Hook> hook(n + 1);
  const auto write_chain = [&](int i) {
    Hook at{link[i]};
    const auto append = [&](const std::string& name, const std::string& joint_,
                            const Vector3d& p_LF, const Matrix3d& R_LF) {
      const Vector3d p_UF = centroid(i) + p_LF;  // in the link's URDF frame
      XMLElement* j = joint(robot, joint_, "fixed", at.link, name);
      origin(j, at.R.transpose() * (p_UF - at.p), at.R.transpose() * R_LF);
      at = Hook{name, R_LF, p_UF};
    };
    for (int f : frames_of[i])
      if (f != end_frame[i]) append(frames[f].name, frame_joint[f], frames[f].p_LF, frames[f].R_LF);
    const int k = model.endpoint_of_link(i);
    if (k >= 0) {
      // at ce, rotated by Qe (as the parameters give them)
      const int f = end_frame[i];
      if (f < 0) child(robot, "link")->SetAttribute("name", end_name[i].c_str());
      append(f >= 0 ? frames[f].name : end_name[i], joint_name[i] + "_end_point",
             f >= 0 ? frames[f].p_LF : p.ce[i - 1],
             f >= 0 ? frames[f].R_LF : rpy_to_rotation(p.Qe[i - 1]));
      hook[i] = Hook{link[i]};
    } else {
      hook[i] = i == 0 ? Hook{link[i]} : at;
    }
  };

  // base: its frame is SpaceDyn's base frame
  XMLElement* base = child(robot, "link");
  base->SetAttribute("name", link[0].c_str());
  if (p.m0 > 0.0) inertial(base, p.m0, Vector3d::Zero(), p.inertia0);
  write_chain(0);

  // link i: frame at joint i (centroid at -cc(i,i)); joint origin = parent centroid + cc(p,i) in
  // the parent frame (or in the parent's last frame link, Hook)
  for (int i = 1; i <= n; ++i) {
    const int k = i - 1;
    const int bb = p.BB[k];
    XMLElement* l = child(robot, "link");
    l->SetAttribute("name", link[i].c_str());
    inertial(l, p.m[k], centroid(i), p.inertia[k]);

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
    const Hook& parent = hook[bb];
    XMLElement* j = joint(robot, joint_name[i], type, parent.link, link[i]);
    origin(j, parent.R.transpose() * (centroid(bb) + model.p_PJ(i) - parent.p),
           parent.R.transpose() * model.R_PJ(i));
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
    if (const std::optional<Mimic>& m = model.mimic(i)) {
      XMLElement* mimic = child(j, "mimic");
      mimic->SetAttribute("joint", joint_name[m->joint].c_str());
      mimic->SetAttribute("multiplier", number(m->multiplier).c_str());
      mimic->SetAttribute("offset", number(m->offset).c_str());
    }
    // end point and frames: massless links on fixed joints (write_chain)
    write_chain(i);
  }
  // the frames' links last, in the model's order (an import lists frames in file order)
  for (const Frame& f : frames) child(robot, "link")->SetAttribute("name", f.name.c_str());
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

void write_urdf_file(const LinkParameters& parameters, const std::string& path,
                     const UrdfExportOptions& options) {
  io::write_file(path, export_urdf(parameters, options));
}

}  // namespace spacedyn
