// URDF import: a TinyXML2 pass (structure, numbers, physics, with the user's
// line numbers), urdfdom's parse, then the SpaceDyn link tree (docs/urdf.md).
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "inertia_rules.hpp"
#include "io/files.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/urdf.hpp"
#include "urdf_rotation.hpp"

namespace spacedyn {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using tinyxml2::XMLElement;

// At most this many problems are listed; the rest are counted.
constexpr std::size_t kMaxProblems = 40;

// A name as it may appear in a one-line message.
std::string shown(const std::string& name) {
  std::string s = name.substr(0, 80);
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return name.size() > 80 ? s + "..." : s;
}

std::string mass_text(double m) {
  std::ostringstream os;
  os.precision(10);
  os << m;
  return os.str();
}

std::string named(const std::string& name) { return "'" + shown(name) + "'"; }

/// Every problem found, thrown at once as one ModelError.
class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}

  // "<source>:<line>: <element>: <rule>" (no line when line <= 0).
  // A soft problem leaves the file buildable (so later checks still run).
  void add(int line, const std::string& element, const std::string& rule, bool soft = false) {
    ++count_;
    if (!soft) ++hard_;
    if (lines_.size() >= kMaxProblems) return;
    std::string text = source_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
    if (!element.empty()) text += element + ": ";
    lines_.push_back(text + rule);
  }
  bool any() const { return count_ > 0; }
  bool any_hard() const { return hard_ > 0; }
  void throw_if_any() const {
    if (count_ == 0) return;
    std::string text;
    if (count_ > 1) text = source_ + ": " + std::to_string(count_) + " problems\n";
    for (std::size_t k = 0; k < lines_.size(); ++k) text += (k ? "\n" : "") + lines_[k];
    if (count_ > lines_.size())
      text += "\n... and " + std::to_string(count_ - lines_.size()) + " more";
    throw ModelError(text);
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> lines_;
  std::size_t count_ = 0;
  std::size_t hard_ = 0;
};

// ---------------------------------------------------------------------------
// the TinyXML2 pass

struct Pose {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Pose operator*(const Pose& b) const { return {R * b.R, p + R * b.p}; }
};

struct XLink {
  std::string name;
  int line = 0;
  bool has_inertial = false;
  double mass = 0.0;
  bool zero_inertia = true;
  int inertia_line = 0;        // line of its <inertia>
  detail::InertiaCheck alone;  // its own inertia under the rules (non_physical(): noted)
  int geometry = 0;
  int parent_joint = -1;
  std::vector<int> child_joints;  // file order
};

struct XJoint {
  std::string name, type, parent, child;
  int line = 0;
  int parent_link = -1, child_link = -1;
  bool has_axis = false;
  bool has_dynamics = false;
  bool unenforced_limit = false;      // a negative effort or velocity limit
  Vector3d axis = Vector3d::UnitX();  // unit (normalised scale-safely), URDF's default
  std::string axis_text;              // the xyz attribute as written
  bool axis_normalised = false;       // the file's axis did not have length 1 (1e-9)
  int mimic_line = 0;                 // line of its <mimic> (0: none)
  std::string mimic_of;               // the joint it follows
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
};

struct XRobot {
  std::string name;
  std::vector<XLink> links;
  std::vector<XJoint> joints;
  std::map<std::string, int> link_index, joint_index;
  int root = -1;
  std::set<std::string> ignored;  // top-level elements that carry no dynamics
};

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// Exactly `count` whitespace-separated numbers (strtod syntax) into out.
bool parse_numbers(const char* text, double* out, int count) {
  const char* s = text;
  for (int k = 0; k < count; ++k) {
    while (*s && is_space(*s)) ++s;
    if (!*s) return false;
    char* end = nullptr;
    out[k] = std::strtod(s, &end);
    if (end == s || (*end && !is_space(*end))) return false;
    s = end;
  }
  while (*s && is_space(*s)) ++s;
  return *s == '\0';
}

// Why a rule that URDF's other readers share refuses the file.
constexpr const char* kUrdfdomRefuses = " (urdfdom, which Pinocchio and KDL use too, refuses it)";

// A number attribute with trailing whitespace: urdfdom reads scalars whole and refuses it.
bool ends_with_space(const char* text) {
  const std::size_t n = std::strlen(text);
  return n > 0 && is_space(text[n - 1]);
}

/// Reads attributes of one element, reporting bad ones under `label`.
class Reader {
 public:
  Reader(Problems& problems, const XMLElement& el, std::string label)
      : problems_(problems), el_(el), label_(std::move(label)) {}

  // The only child `name` (null if absent); a second one is a problem.
  const XMLElement* single(const char* name) const {
    const XMLElement* first = el_.FirstChildElement(name);
    if (first && first->NextSiblingElement(name))
      problems_.add(first->NextSiblingElement(name)->GetLineNum(), label_,
                    std::string("more than one <") + name + "> element");
    return first;
  }
  // A vector attribute of `e` (default when absent); finite numbers required.
  // `given`: the attribute is present; `ok`: it is present and valid.
  Vector3d vector(const XMLElement& e, const char* attr, const Vector3d& fallback,
                  bool* given = nullptr, bool* ok = nullptr) const {
    const char* text = e.Attribute(attr);
    if (given) *given = text != nullptr;
    if (ok) *ok = false;
    if (!text) return fallback;
    Vector3d v;
    if (!parse_numbers(text, v.data(), 3)) {
      bad(e, attr, text, "is not three numbers");
      return fallback;
    }
    if (!v.allFinite()) {
      bad(e, attr, text, "has a NaN or infinite entry");
      return fallback;
    }
    if (ok) *ok = true;
    return v;
  }
  // A number attribute of `e`; `required` makes absence a problem.
  double number(const XMLElement& e, const char* attr, bool required, double fallback,
                bool* ok = nullptr) const {
    const char* text = e.Attribute(attr);
    if (ok) *ok = false;
    if (!text) {
      if (required)
        problems_.add(e.GetLineNum(), label_,
                      std::string("<") + e.Name() + "> has no " + attr + " attribute" +
                          (std::strcmp(e.Name(), "limit") == 0 ? kUrdfdomRefuses : ""));
      return fallback;
    }
    double v = 0.0;
    if (!parse_numbers(text, &v, 1)) {
      bad(e, attr, text, "is not a number");
      return fallback;
    }
    if (ends_with_space(text)) {
      bad(e, attr, text, (std::string("ends with a space") + kUrdfdomRefuses).c_str());
      return fallback;
    }
    if (!std::isfinite(v)) {
      bad(e, attr, text, "is NaN or infinite");
      return fallback;
    }
    if (ok) *ok = true;
    return v;
  }
  // The pose of an <origin> child (identity when absent).
  Pose origin(const XMLElement& parent) const {
    const XMLElement* o = single_of(parent, "origin");
    Pose pose;
    if (!o) return pose;
    pose.p = vector(*o, "xyz", Vector3d::Zero());
    const Vector3d rpy = vector(*o, "rpy", Vector3d::Zero());
    pose.R = (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) *
              Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
              Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
                 .toRotationMatrix();
    return pose;
  }
  const XMLElement* single_of(const XMLElement& parent, const char* name) const {
    const XMLElement* first = parent.FirstChildElement(name);
    if (first && first->NextSiblingElement(name))
      problems_.add(first->NextSiblingElement(name)->GetLineNum(), label_,
                    std::string("more than one <") + name + "> in <" + parent.Name() + ">");
    return first;
  }
  void add(int line, const std::string& rule, bool soft = false) const {
    problems_.add(line, label_, rule, soft);
  }

 private:
  void bad(const XMLElement& e, const char* attr, const char* text, const char* rule) const {
    problems_.add(e.GetLineNum(), label_,
                  std::string("<") + e.Name() + " " + attr + "=\"" + shown(text) + "\"> " + rule);
  }
  Problems& problems_;
  const XMLElement& el_;
  std::string label_;
};

// <inertial>: mass >= 0 and finite, six finite inertia entries, no inertia without mass (the
// physical rules apply to the merged bodies, check_body_inertias).
void check_inertial(const Reader& r, const XMLElement& inertial, XLink& link) {
  link.has_inertial = true;
  bool mass_ok = false;
  r.origin(inertial);
  const XMLElement* mass = r.single_of(inertial, "mass");
  if (!mass) {
    r.add(inertial.GetLineNum(), "<inertial> has no <mass>");
  } else {
    const char* text = mass->Attribute("value");
    double m = 0.0;
    mass_ok = false;
    if (!text) {
      r.add(mass->GetLineNum(), "<mass> has no value attribute");
    } else if (!parse_numbers(text, &m, 1)) {
      r.add(mass->GetLineNum(), "<mass value=\"" + shown(text) + "\"> is not a number");
    } else if (ends_with_space(text)) {
      r.add(mass->GetLineNum(),
            "<mass value=\"" + shown(text) + "\"> ends with a space" + kUrdfdomRefuses);
    } else if (!std::isfinite(m)) {
      r.add(mass->GetLineNum(), "mass is NaN or infinite (value=\"" + shown(text) + "\")");
    } else if (m < 0.0) {
      r.add(mass->GetLineNum(), "mass is negative (" + shown(text) + " kg)");
    } else {
      link.mass = m;
      mass_ok = true;
    }
  }
  const XMLElement* inertia = r.single_of(inertial, "inertia");
  if (!inertia) {
    r.add(inertial.GetLineNum(),
          "<inertial> has no <inertia> (give ixx ixy ixz iyy iyz izz; all 0 for a point mass)");
    return;
  }
  const char* names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  double v[6];
  bool all = true;
  for (int k = 0; k < 6; ++k) {
    bool ok = false;
    v[k] = r.number(*inertia, names[k], true, 0.0, &ok);
    all = all && ok;
  }
  if (!all) return;
  Matrix3d I;
  I << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  link.zero_inertia = I.isZero(0.0);
  link.inertia_line = inertia->GetLineNum();
  if (mass_ok && link.mass > 0.0) link.alone = detail::check_inertia(link.mass, I);
  if (mass_ok && link.mass == 0.0 && !link.zero_inertia)
    r.add(inertia->GetLineNum(),
          "mass is 0 but the inertia is not (a body without mass has no inertia)");
}

const std::set<std::string> kJointTypes = {"revolute", "continuous", "prismatic",
                                           "fixed",    "floating",   "planar"};

// Unexpanded xacro: <xacro:...> elements or ${...} / $(...) in attribute values.
void check_xacro(const XMLElement& robot, Problems& problems) {
  int found = 0;
  std::vector<const XMLElement*> stack = {&robot};
  while (!stack.empty() && found < 3) {
    const XMLElement* e = stack.back();
    stack.pop_back();
    const std::string name = e->Name();
    if (name.rfind("xacro:", 0) == 0) {
      problems.add(e->GetLineNum(), "<" + shown(name) + ">",
                   "unexpanded xacro: run `xacro FILE.urdf.xacro > FILE.urdf` and load the result");
      ++found;
      continue;
    }
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string value = a->Value();
      if (value.find("${") != std::string::npos || value.find("$(") != std::string::npos) {
        problems.add(e->GetLineNum(), "<" + shown(name) + ">",
                     std::string("unexpanded xacro in ") + a->Name() + "=\"" + shown(value) +
                         "\": run `xacro FILE.urdf.xacro > FILE.urdf` and load the result");
        ++found;
        break;
      }
    }
    for (const XMLElement* c = e->LastChildElement(); c; c = c->PreviousSiblingElement())
      stack.push_back(c);
  }
}

void read_link(const XMLElement& e, XRobot& robot, Problems& problems) {
  XLink link;
  link.line = e.GetLineNum();
  const char* name = e.Attribute("name");
  if (!name || !*name) {
    problems.add(link.line, "<link>", "has no name attribute");
    return;
  }
  link.name = name;
  const std::string label = "link " + named(link.name);
  auto [it, inserted] = robot.link_index.emplace(link.name, static_cast<int>(robot.links.size()));
  if (!inserted) {
    problems.add(link.line, label,
                 "duplicate link name (first declared on line " +
                     std::to_string(robot.links[it->second].line) + ")");
    return;
  }
  const Reader r(problems, e, label);
  if (const XMLElement* inertial = r.single("inertial")) check_inertial(r, *inertial, link);
  for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string kind = c->Name();
    if (kind == "visual" || kind == "collision") ++link.geometry;
  }
  robot.links.push_back(std::move(link));
}

void read_joint(const XMLElement& e, XRobot& robot, Problems& problems) {
  XJoint joint;
  joint.line = e.GetLineNum();
  const char* name = e.Attribute("name");
  if (!name || !*name) {
    problems.add(joint.line, "<joint>", "has no name attribute");
    return;
  }
  joint.name = name;
  const std::string label = "joint " + named(joint.name);
  auto [it, inserted] =
      robot.joint_index.emplace(joint.name, static_cast<int>(robot.joints.size()));
  if (!inserted) {
    problems.add(joint.line, label,
                 "duplicate joint name (first declared on line " +
                     std::to_string(robot.joints[it->second].line) + ")");
    return;
  }
  const Reader r(problems, e, label);
  const char* type = e.Attribute("type");
  joint.type = type ? type : "";
  if (!type) {
    r.add(joint.line, "has no type attribute (revolute, continuous, prismatic or fixed)");
  } else if (kJointTypes.count(joint.type) == 0) {
    r.add(joint.line,
          "unknown joint type " + named(joint.type) +
              " (URDF types: revolute, continuous, prismatic, fixed, floating, planar)");
  }
  // parent and child links
  for (const char* role : {"parent", "child"}) {
    const XMLElement* x = r.single(role);
    const char* link = x ? x->Attribute("link") : nullptr;
    if (!x)
      r.add(joint.line, std::string("has no <") + role + "> element");
    else if (!link || !*link)
      r.add(x->GetLineNum(), std::string("<") + role + "> has no link attribute");
    else
      (std::strcmp(role, "parent") == 0 ? joint.parent : joint.child) = link;
  }
  r.origin(e);
  const bool moving =
      joint.type == "revolute" || joint.type == "continuous" || joint.type == "prismatic";
  // axis: URDF's default (1, 0, 0) when absent; never zero
  if (const XMLElement* axis = r.single("axis"); axis && (moving || joint.type == "planar")) {
    joint.has_axis = true;
    bool given = false, ok = false;
    const Vector3d a = r.vector(*axis, "xyz", Vector3d::Zero(), &given, &ok);
    if (given) joint.axis_text = axis->Attribute("xyz");
    // normalised scale-safely: divided by its largest |component| first, so that neither
    // 1e200 1e200 0 (whose squared norm overflows) nor 1e-320 0 0 (underflows) is lost
    const double scale = a.cwiseAbs().maxCoeff();
    if (!given) {
      r.add(axis->GetLineNum(), "<axis> has no xyz attribute (urdfdom would use a zero axis)");
    } else if (ok && scale == 0.0) {
      r.add(axis->GetLineNum(), "axis is zero (xyz=\"" + shown(joint.axis_text) + "\")");
    } else if (ok) {
      const Vector3d u = a / scale;
      const double norm = u.norm();
      joint.axis = u / norm;
      joint.axis_normalised = std::abs(scale * norm - 1.0) > 1e-9;
    }
  }
  // limits: required on revolute and prismatic joints; lower <= upper
  const XMLElement* limit = r.single("limit");
  if (!limit && (joint.type == "revolute" || joint.type == "prismatic")) {
    r.add(joint.line, "a " + joint.type +
                          " joint needs <limit lower upper effort velocity> (use type continuous "
                          "for an unlimited "
                          "revolute joint)");
  }
  if (limit) {
    const double lower = r.number(*limit, "lower", false, 0.0);
    const double upper = r.number(*limit, "upper", false, 0.0);
    const double effort = r.number(*limit, "effort", true, 0.0);
    const double velocity = r.number(*limit, "velocity", true, 0.0);
    if ((joint.type == "revolute" || joint.type == "prismatic") && lower > upper) {
      std::ostringstream os;
      os << "lower limit " << lower << " > upper limit " << upper;
      r.add(limit->GetLineNum(), os.str(), true);
    }
    // the limits are kept (LinkParameters::joint_limits); a negative effort or velocity limit
    // is one that is not enforced (SDF's reading of -1), noted
    joint.unenforced_limit =
        (joint.type == "revolute" || joint.type == "prismatic") && (effort < 0.0 || velocity < 0.0);
  }
  // mimic: q = multiplier q_joint + offset (URDF's defaults 1 and 0), resolved with the tree
  if (const XMLElement* mimic = r.single("mimic")) {
    const char* of = mimic->Attribute("joint");
    joint.mimic_line = mimic->GetLineNum();
    if (!of || !*of)
      r.add(mimic->GetLineNum(), "<mimic> has no joint attribute");
    else
      joint.mimic_of = of;
    joint.mimic_multiplier = r.number(*mimic, "multiplier", false, 1.0);
    joint.mimic_offset = r.number(*mimic, "offset", false, 0.0);
  }
  joint.has_dynamics = e.FirstChildElement("dynamics") != nullptr;
  robot.joints.push_back(std::move(joint));
}

// Links and joints form one tree: links exist, one parent each, one root, no cycles.
void check_tree(XRobot& robot, Problems& problems) {
  if (robot.links.empty()) {
    problems.add(0, "<robot>", "has no <link> elements");
    return;
  }
  for (int j = 0; j < static_cast<int>(robot.joints.size()); ++j) {
    XJoint& joint = robot.joints[j];
    const std::string label = "joint " + named(joint.name);
    if (joint.parent.empty() || joint.child.empty()) continue;
    const auto p = robot.link_index.find(joint.parent);
    const auto c = robot.link_index.find(joint.child);
    if (p == robot.link_index.end())
      problems.add(joint.line, label, "parent link " + named(joint.parent) + " is not declared");
    if (c == robot.link_index.end())
      problems.add(joint.line, label, "child link " + named(joint.child) + " is not declared");
    if (p == robot.link_index.end() || c == robot.link_index.end()) continue;
    if (p->second == c->second) {
      problems.add(joint.line, label, "link " + named(joint.child) + " is its own parent");
      continue;
    }
    XLink& child = robot.links[c->second];
    if (child.parent_joint >= 0) {
      const XJoint& first = robot.joints[child.parent_joint];
      problems.add(joint.line, label,
                   "link " + named(child.name) + " has two parents: " + named(first.parent) +
                       " (joint " + named(first.name) + ", line " + std::to_string(first.line) +
                       ") and " + named(joint.parent));
      continue;
    }
    joint.parent_link = p->second;
    joint.child_link = c->second;
    child.parent_joint = j;
    robot.links[p->second].child_joints.push_back(j);
  }
  if (problems.any_hard()) return;
  // roots: links that are nobody's child
  std::vector<int> roots;
  for (int l = 0; l < static_cast<int>(robot.links.size()); ++l)
    if (robot.links[l].parent_joint < 0) roots.push_back(l);
  if (roots.size() > 1) {
    std::string list;
    for (std::size_t k = 0; k < roots.size() && k < 6; ++k)
      list += (k ? ", " : "") + named(robot.links[roots[k]].name) + " (line " +
              std::to_string(robot.links[roots[k]].line) + ")";
    if (roots.size() > 6) list += ", ...";
    problems.add(0, "<robot>",
                 std::to_string(roots.size()) + " root links (" + list +
                     "): a URDF is one tree; connect them with joints");
    return;
  }
  // links not reached from the root lie on cycles (one parent each)
  std::vector<char> reached(robot.links.size(), 0);
  if (!roots.empty()) {
    std::vector<int> stack = {roots[0]};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      reached[l] = 1;
      for (int j : robot.links[l].child_joints) stack.push_back(robot.joints[j].child_link);
    }
  }
  for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
    if (reached[l]) continue;
    // walk parents until a link repeats: that loop is the cycle
    std::vector<int> path;
    std::vector<char> on_path(robot.links.size(), 0);
    int k = l;
    while (!on_path[k] && !reached[k]) {
      on_path[k] = 1;
      path.push_back(k);
      k = robot.joints[robot.links[k].parent_joint].parent_link;
    }
    std::string cycle;
    bool in = false;
    for (int x : path) {
      in = in || x == k;
      if (in) cycle += named(robot.links[x].name) + " <- ";
      reached[x] = 1;
    }
    if (!cycle.empty())
      problems.add(robot.joints[robot.links[k].parent_joint].line,
                   "link " + named(robot.links[k].name),
                   "joints form a cycle (" + cycle + named(robot.links[k].name) + ")");
  }
  if (!roots.empty()) robot.root = roots[0];
}

// floating only from a massless root with that one child; planar never.
void check_base_joints(const XRobot& robot, Problems& problems) {
  for (const XJoint& joint : robot.joints) {
    const std::string label = "joint " + named(joint.name);
    if (joint.type == "planar") {
      problems.add(joint.line, label,
                   "planar joints are not supported (a SpaceDyn base is free-floating or fixed; a "
                   "floating base "
                   "needs no root joint at all)");
    } else if (joint.type == "floating") {
      const XLink& root = robot.links[robot.root];
      if (joint.parent_link != robot.root)
        problems.add(joint.line, label,
                     "a floating joint is allowed only from the root link " + named(root.name) +
                         " (here its parent is " + named(joint.parent) + ")");
      else if (root.mass > 0.0)
        problems.add(joint.line, label,
                     "a floating joint is allowed only from a massless root, but " +
                         named(root.name) + " has mass; drop the joint and let " +
                         named(root.name) + " be the base");
      else if (root.child_joints.size() != 1)
        problems.add(joint.line, label,
                     "the root " + named(root.name) +
                         " has a floating joint and other children; the floating "
                         "joint must be its only joint");
    }
  }
}

XRobot read_robot(const std::string& xml, Problems& problems) {
  tinyxml2::XMLDocument doc;
  doc.Parse(xml.data(), xml.size());
  if (doc.Error()) {
    // tinyxml2's text: "Error=NAME ErrorID=N (0xN) Line number=L: DETAIL"
    const std::string text = doc.ErrorStr() ? doc.ErrorStr() : "";
    const std::size_t at = text.find(": ", text.find("Line number="));
    const std::string detail = at == std::string::npos ? "" : ": " + shown(text.substr(at + 2));
    problems.add(doc.ErrorLineNum(), "",
                 std::string("malformed XML (") + doc.ErrorName() + ")" + detail);
    problems.throw_if_any();
  }
  const XMLElement* root = doc.RootElement();
  if (!root) {
    problems.add(0, "", "the file has no XML element (empty?); expected <robot>");
    problems.throw_if_any();
  }
  if (std::strcmp(root->Name(), "robot") != 0) {
    problems.add(root->GetLineNum(), "",
                 "the root element is <" + shown(root->Name()) + ">, not <robot>");
    problems.throw_if_any();
  }
  check_xacro(*root, problems);
  problems.throw_if_any();
  XRobot robot;
  robot.name = root->Attribute("name") ? root->Attribute("name") : "";
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string kind = e->Name();
    if (kind == "link")
      read_link(*e, robot, problems);
    else if (kind == "joint")
      read_joint(*e, robot, problems);
    else
      robot.ignored.insert(kind);
  }
  check_tree(robot, problems);
  if (!problems.any_hard() && robot.root >= 0) check_base_joints(robot, problems);
  return robot;
}

// ---------------------------------------------------------------------------
// urdfdom's parse, its console output captured

class CaptureOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

std::mutex console_mutex;  // console_bridge's handler is process-global

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, Problems& problems) {
  CaptureOutput capture;
  urdf::ModelInterfaceSharedPtr model;
  {
    const std::lock_guard<std::mutex> lock(console_mutex);
    struct Restore {
      ~Restore() { console_bridge::restorePreviousOutputHandler(); }
    };
    console_bridge::useOutputHandler(&capture);
    const Restore restore;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.errors.push_back(e.what());
    }
  }
  if (!model || !capture.errors.empty()) {
    if (capture.errors.empty()) capture.errors.push_back("the file was rejected");
    for (const std::string& e : capture.errors) problems.add(0, "urdfdom", shown(e));
  }
  return model;
}

Pose pose_of(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Pose p;
  p.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  p.p = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return p;
}

// ---------------------------------------------------------------------------
// the SpaceDyn link tree

/// A rigid body of the SpaceDyn tree: one moving URDF link (or the base) with
/// the links fixed to it. U is the URDF frame of its first link.
struct Body {
  int link = -1;                      // its URDF link (index in XRobot::links)
  int joint = -1;                     // the joint moving it (XRobot index), -1 for the base
  int parent = -1;                    // parent body
  Pose joint_in_parent;               // joint frame at q = 0 in the parent's U
  Vector3d axis = Vector3d::UnitZ();  // unit, in U
  std::vector<int> members;           // URDF links, its own first
  double m = 0.0;
  Vector3d c = Vector3d::Zero();      // centroid in U
  Matrix3d I = Matrix3d::Zero();      // about the centroid, U axes
  Matrix3d C = Matrix3d::Identity();  // SpaceDyn body axes in U (C e_z = axis)
};

// Rotation taking e_z to the unit axis a (identity when a = e_z).
Matrix3d axes_for(const Vector3d& a) {
  if (a == Vector3d::UnitZ()) return Matrix3d::Identity();
  if (a == -Vector3d::UnitZ())
    return Eigen::AngleAxisd(std::acos(-1.0), Vector3d::UnitX()).toRotationMatrix();
  return Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), a).toRotationMatrix();
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k ? ", " : "") + named(names[k]);
  return s;
}

// build()'s inputs, and the SpaceDyn tree its phases make.
struct Tree {
  Tree(const XRobot& r, const urdf::ModelInterface& u, const UrdfOptions& o)
      : robot(r), um(u), options(o) {}
  const XRobot& robot;
  const urdf::ModelInterface& um;
  const UrdfOptions& options;
  int base_link = -1;         // URDF link of the base
  std::vector<Body> bodies;   // [0] the base; parents before children
  std::vector<int> body_of;   // body of each URDF link (-1: a dropped root)
  std::vector<Pose> in_body;  // each URDF link frame in its body's U
  std::vector<int> end_link;  // URDF link carrying each body's end point (-1: none)
};

std::string link_label(const XRobot& robot, int l) { return "link " + named(robot.links[l].name); }

// urdfdom (TinyXML 1) must have read the same links and joints as the TinyXML2 pass.
void check_urdfdom_agrees(const Tree& t, Problems& problems) {
  bool missing = false;
  for (const XLink& l : t.robot.links)
    if (!t.um.getLink(l.name)) {
      problems.add(l.line, "link " + named(l.name), "urdfdom did not read this link");
      missing = true;
    }
  for (const XJoint& j : t.robot.joints)
    if (!t.um.getJoint(j.name)) {
      problems.add(j.line, "joint " + named(j.name), "urdfdom did not read this joint");
      missing = true;
    }
  if (missing || problems.any_hard()) problems.throw_if_any();
}

// The base: the root, or the child of a massless root's floating joint.
void choose_base(Tree& t, std::vector<std::string>& notes) {
  const XRobot& robot = t.robot;
  t.base_link = robot.root;
  const XLink& root = robot.links[robot.root];
  if (root.child_joints.size() == 1 && robot.joints[root.child_joints[0]].type == "floating") {
    const XJoint& floating = robot.joints[root.child_joints[0]];
    t.base_link = floating.child_link;
    notes.push_back("root link " + named(root.name) + " (massless) and its floating joint " +
                    named(floating.name) + " dropped: " + named(floating.child) + " is the base");
  }
}

// Link l (not the base) into its parent's body by a fixed joint, else as a new moving body;
// notes on a moving joint's axis.
void place_link(Tree& t, int l, std::vector<std::string>& notes) {
  const XJoint& xj = t.robot.joints[t.robot.links[l].parent_joint];
  const urdf::JointConstSharedPtr uj = t.um.getJoint(xj.name);
  const Pose joint_pose = t.in_body[xj.parent_link] * pose_of(uj->parent_to_joint_origin_transform);
  if (xj.type == "fixed") {
    t.body_of[l] = t.body_of[xj.parent_link];
    t.in_body[l] = joint_pose;
    return;
  }
  Body b;
  b.link = l;
  b.joint = t.robot.links[l].parent_joint;
  b.parent = t.body_of[xj.parent_link];
  b.joint_in_parent = joint_pose;
  // our own reading of the axis (urdfdom's is the same numbers, unnormalised)
  b.axis = xj.axis;
  if (xj.axis_normalised)
    notes.push_back("joint " + named(xj.name) + ": axis (xyz=\"" + shown(xj.axis_text) +
                    "\") normalised");
  if (!xj.has_axis)
    notes.push_back("joint " + named(xj.name) + " has no <axis>: URDF's default (1, 0, 0) used");
  t.body_of[l] = static_cast<int>(t.bodies.size());
  t.bodies.push_back(b);
}

// Bodies: each moving link with the links fixed to it (depth-first from the base).
void merge_fixed_joints(Tree& t, std::vector<std::string>& notes) {
  const std::size_t num_links = t.robot.links.size();
  t.bodies.assign(1, Body());
  t.bodies[0].link = t.base_link;
  t.body_of.assign(num_links, -1);
  t.in_body.assign(num_links, Pose());
  std::vector<int> stack = {t.base_link};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    if (l == t.base_link)
      t.body_of[l] = 0;
    else
      place_link(t, l, notes);
    t.bodies[t.body_of[l]].members.push_back(l);
    const XLink& link = t.robot.links[l];
    for (auto it = link.child_joints.rbegin(); it != link.child_joints.rend(); ++it)
      stack.push_back(t.robot.joints[*it].child_link);
  }
}

// Number the bodies in the file order of their joints, parents first (so BB[i] < i).
void number_bodies(Tree& t) {
  std::vector<Body>& bodies = t.bodies;
  const int count = static_cast<int>(bodies.size());
  std::vector<std::vector<int>> kids(count);
  for (int b = 1; b < count; ++b) kids[bodies[b].parent].push_back(b);
  std::vector<int> order = {0}, renumber(count, 0);
  std::set<std::pair<int, int>> ready;  // (joint index in the file, body)
  for (int b : kids[0]) ready.insert({bodies[b].joint, b});
  while (!ready.empty()) {
    const int b = ready.begin()->second;
    ready.erase(ready.begin());
    renumber[b] = static_cast<int>(order.size());
    order.push_back(b);
    for (int c : kids[b]) ready.insert({bodies[c].joint, c});
  }
  std::vector<Body> sorted;
  for (int b : order) sorted.push_back(bodies[b]);
  for (std::size_t b = 1; b < sorted.size(); ++b) sorted[b].parent = renumber[sorted[b].parent];
  for (int& b : t.body_of)
    if (b >= 0) b = renumber[b];
  bodies = std::move(sorted);
}

// Each body's mass, centroid and inertia (its links' rotated and shifted), and its axes C.
void add_mass_properties(Tree& t) {
  for (Body& b : t.bodies) {
    Vector3d first_moment = Vector3d::Zero();
    for (int l : b.members) {
      const urdf::InertialSharedPtr in = t.um.getLink(t.robot.links[l].name)->inertial;
      if (!in || in->mass == 0.0) continue;
      const Pose p = t.in_body[l] * pose_of(in->origin);
      b.m += in->mass;
      first_moment += in->mass * p.p;
    }
    if (b.m > 0.0) b.c = first_moment / b.m;
    for (int l : b.members) {
      const urdf::InertialSharedPtr in = t.um.getLink(t.robot.links[l].name)->inertial;
      if (!in || in->mass == 0.0) continue;
      const Pose p = t.in_body[l] * pose_of(in->origin);
      Matrix3d Ii;
      Ii << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
      const Vector3d d = p.p - b.c;
      b.I += p.R * Ii * p.R.transpose() +
             in->mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    }
    b.I = 0.5 * (b.I + b.I.transpose());
    if (b.joint >= 0) b.C = axes_for(b.axis);
  }
}

// Notes on the merges by fixed joints and on point masses.
void note_merges(const Tree& t, std::vector<std::string>& notes) {
  const XRobot& robot = t.robot;
  for (const Body& b : t.bodies) {
    std::vector<std::string> merged;
    for (std::size_t k = 1; k < b.members.size(); ++k)
      merged.push_back(robot.links[b.members[k]].name);
    if (!merged.empty())
      notes.push_back("merged into " + named(robot.links[b.link].name) +
                      " by fixed joints: " + join(merged));
    for (int l : b.members)
      if (robot.links[l].has_inertial && robot.links[l].mass > 0.0 && robot.links[l].zero_inertia)
        notes.push_back("link " + named(robot.links[l].name) +
                        " has mass but zero inertia: a point mass");
  }
}

// Notes on what is not read: geometry, joint dynamics, other top-level elements.
void note_ignored(const XRobot& robot, std::vector<std::string>& notes) {
  int geometry = 0;
  for (const XLink& l : robot.links) geometry += l.geometry;
  if (geometry > 0)
    notes.push_back(std::to_string(geometry) +
                    " <visual>/<collision> elements ignored (geometry and meshes are not read)");
  std::vector<std::string> damped;
  for (const XJoint& j : robot.joints)
    if (j.has_dynamics && j.type != "fixed") damped.push_back(j.name);
  if (!damped.empty())
    notes.push_back("<dynamics> (damping, friction) ignored on joints " + join(damped));
  std::vector<std::string> unenforced;
  for (const XJoint& j : robot.joints)
    if (j.unenforced_limit) unenforced.push_back(j.name);
  if (!unenforced.empty())
    notes.push_back(
        "negative effort or velocity limits (not enforced, as SDF reads them; kept "
        "as given) on joints " +
        join(unenforced));
  std::vector<std::string> ignored(robot.ignored.begin(), robot.ignored.end());
  if (!ignored.empty()) {
    std::string list;
    for (const auto& s : ignored) list += (list.empty() ? "<" : ", <") + shown(s) + ">";
    notes.push_back("top-level elements ignored: " + list);
  }
}

// " (with the links fixed to it: ...)" when body b has merged links, else "".
std::string with_fixed_links(const XRobot& robot, const Body& b) {
  std::vector<std::string> others;
  for (std::size_t i = 1; i < b.members.size(); ++i)
    others.push_back(robot.links[b.members[i]].name);
  return others.empty() ? "" : " (with the links fixed to it: " + join(others) + ")";
}

// Each body's inertia under the physical rules, after merging: a non-physical one is a
// warning, repaired or refused (options.inertia); a member link that is non-physical on its
// own inside a physical body gets a note.
void check_body_inertias(Tree& t, UrdfImport& out, Problems& problems) {
  const XRobot& robot = t.robot;
  for (std::size_t k = 0; k < t.bodies.size(); ++k) {
    Body& b = t.bodies[k];
    const detail::InertiaCheck check = detail::check_inertia(b.m, b.I);
    if (!check.non_physical()) {
      for (int l : b.members)
        if (robot.links[l].alone.non_physical() && b.members.size() > 1)
          out.notes.push_back("link " + named(robot.links[l].name) + ": its own inertia " +
                              (robot.links[l].alone.failed == detail::InertiaRule::Triangle
                                   ? "breaks the triangle inequality"
                                   : "is not positive semi-definite") +
                              " (" + detail::describe(robot.links[l].alone) +
                              "), but the body it is merged into, " +
                              named(robot.links[b.link].name) + with_fixed_links(robot, b) +
                              ", is physical");
      continue;
    }
    // the line of the one link that carries the mass, else of the body's own link
    int line = robot.links[b.link].line, carriers = 0;
    for (int l : b.members)
      if (robot.links[l].mass > 0.0) ++carriers, line = robot.links[l].inertia_line;
    if (carriers != 1) line = robot.links[b.link].line;
    InertiaWarning w;
    w.source = problems.source();
    w.line = line;
    w.element = link_label(robot, b.link) + with_fixed_links(robot, b);
    w.body = static_cast<int>(k);
    w.rule = check.failed == detail::InertiaRule::Triangle ? "breaks the triangle inequality"
                                                           : "is not positive semi-definite";
    w.detail = detail::describe(check);
    w.moments = check.moments;
    if (t.options.inertia == InertiaPolicy::Strict) {
      problems.add(line, w.element,
                   "inertia " + w.rule + ": " + w.detail +
                       " (strict inertia policy; the default loads it with a warning)");
      continue;
    }
    if (t.options.inertia == InertiaPolicy::Repair) {
      b.I = detail::balanced_inertia(b.I);
      w.repaired = true;
      w.repaired_moments = b.I.diagonal();
    }
    out.warnings.push_back(std::move(w));
  }
}

// The mass matrix at q = 0 is positive definite (inertia_rules.hpp), reported per body.
void check_mass_distribution(const Tree& t, const LinkParameters& p, Problems& problems) {
  const XRobot& robot = t.robot;
  for (const detail::TreeProblem& pr : detail::check_mass_distribution(p)) {
    const Body& b = t.bodies[pr.body];
    const std::string with = with_fixed_links(robot, b);
    const int line = robot.links[b.link].line;
    const std::string joint = b.joint >= 0 ? "joint " + named(robot.joints[b.joint].name) : "";
    const std::string child =
        pr.child > 0 ? "joint " + named(robot.joints[t.bodies[pr.child].joint].name) : "";
    std::string rule = detail::describe(pr, joint, child);
    if (pr.kind == detail::TreeProblem::NoSubtreeMass) {
      std::vector<std::string> lacking;
      for (int l : b.members)
        if (!robot.links[l].has_inertial) lacking.push_back(robot.links[l].name);
      rule = "has no mass (moved by " + joint + ")" + with +
             (lacking.empty() ? std::string(": every mass is 0")
                              : ": no <inertial> on " + join(lacking)) +
             ", and neither has anything it carries: the mass matrix would be singular";
    } else if (pr.body == 0 && pr.kind != detail::TreeProblem::NoSystemMass) {
      rule += with.empty() ? "" : " (the base is " + named(robot.links[b.link].name) + with + ")";
    }
    const bool system = pr.kind == detail::TreeProblem::NoSystemMass;
    problems.add(system ? 0 : line, system ? "<robot>" : link_label(robot, b.link), rule);
  }
}

// End points named in the options: links on moving bodies, one per body.
void named_end_points(Tree& t, Problems& problems) {
  const XRobot& robot = t.robot;
  for (const std::string& name : t.options.end_points) {
    const auto it = robot.link_index.find(name);
    if (it == robot.link_index.end() || t.body_of[it->second] < 0) {
      problems.add(0, "end point " + named(name), "no such link in the URDF");
      continue;
    }
    const int b = t.body_of[it->second];
    if (b == 0) {
      problems.add(robot.links[it->second].line, "end point " + named(name),
                   "is on the base; end points must be on moving links");
    } else if (t.end_link[b] >= 0) {
      problems.add(robot.links[it->second].line, "end point " + named(name),
                   "link " + named(robot.links[t.bodies[b].link].name) +
                       " already carries end point " + named(robot.links[t.end_link[b]].name) +
                       " (one end point per moving link)");
    } else {
      t.end_link[b] = it->second;
    }
  }
}

// Default end points: every leaf link on a moving body, the first one per body.
void leaf_end_points(Tree& t, std::vector<std::string>& notes) {
  const XRobot& robot = t.robot;
  for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
    if (!robot.links[l].child_joints.empty() || t.body_of[l] < 0) continue;
    const int b = t.body_of[l];
    if (b == 0) {
      notes.push_back("leaf link " + named(robot.links[l].name) +
                      " is on the base: not an end point");
    } else if (t.end_link[b] >= 0) {
      notes.push_back("leaf link " + named(robot.links[l].name) +
                      " is on the same moving link as " + named(robot.links[t.end_link[b]].name) +
                      ", which carries the end point (choose end points by name to change this)");
    } else {
      t.end_link[b] = l;
    }
  }
}

// End points: the chosen links, else every leaf on a moving body (one per body).
void choose_end_points(Tree& t, std::vector<std::string>& notes, Problems& problems) {
  t.end_link.assign(t.bodies.size(), -1);
  if (!t.options.end_points.empty())
    named_end_points(t, problems);
  else
    leaf_end_points(t, notes);
}

// Link i of the SpaceDyn parameters from body i: L axes = U axes * C, origin at the centroid.
void add_link(const Tree& t, int i, LinkParameters& p) {
  const Body& b = t.bodies[i];
  const Body& parent = t.bodies[b.parent];
  const int k = i - 1;
  p.BB[k] = b.parent;
  p.J_type[k] = t.robot.joints[b.joint].type == "prismatic" ? 'P' : 'R';
  p.m[k] = b.m;
  p.inertia[k] = b.C.transpose() * b.I * b.C;
  p.link_names[k] = t.robot.links[b.link].name;
  // R_PL(q = 0) = C_p' R_UpJ C  (C e_z = axis, so Rot(axis, q) C = C Rz(q))
  p.Qi[k] = urdf_detail::spacedyn_rpy(parent.C.transpose() * b.joint_in_parent.R * b.C);
  // centroid -> own joint (the U origin); parent centroid -> this joint
  p.cc[{i, i}] = -(b.C.transpose() * b.c);
  const Vector3d to_joint = parent.C.transpose() * (b.joint_in_parent.p - parent.c);
  if (b.parent == 0)
    p.c0[k] = to_joint;
  else
    p.cc[{b.parent, i}] = to_joint;
  if (t.end_link[i] >= 0) {
    const Pose& f = t.in_body[t.end_link[i]];
    p.SE[k] = 1;
    p.ce[k] = b.C.transpose() * (f.p - b.c);
    p.Qe[k] = urdf_detail::spacedyn_rpy(b.C.transpose() * f.R);
  }
}

// The SpaceDyn link parameters of the tree (docs/urdf.md).
LinkParameters link_parameters(const Tree& t) {
  const int n = static_cast<int>(t.bodies.size()) - 1;
  LinkParameters p;
  p.name = t.robot.name;
  p.base = t.options.fixed_base ? BaseType::Fixed : BaseType::Free;
  p.gravity = t.options.gravity;
  p.base_name = t.robot.links[t.base_link].name;
  p.m0 = t.bodies[0].m;
  p.inertia0 = t.bodies[0].I;
  p.BB.resize(n);
  p.J_type.assign(n, 'R');
  p.SE.assign(n, 0);
  p.m.resize(n);
  p.inertia.resize(n);
  p.c0.assign(n, Vector3d::Zero());
  p.ce.assign(n, Vector3d::Zero());
  p.Qi.resize(n);
  p.Qe.assign(n, Vector3d::Zero());
  p.link_names.resize(n);
  for (int i = 1; i <= n; ++i) add_link(t, i, p);
  return p;
}

// Mimic joints: each moving joint's <mimic> follows another moving joint (parameters.mimic);
// on a fixed joint (merged away) it is ignored with a note. A chain of mimics must end at an
// independent joint.
void couple_mimics(const Tree& t, UrdfImport& out, Problems& problems) {
  const XRobot& robot = t.robot;
  std::vector<int> body_of_joint(robot.joints.size(), -1);
  for (std::size_t i = 1; i < t.bodies.size(); ++i)
    body_of_joint[static_cast<std::size_t>(t.bodies[i].joint)] = static_cast<int>(i);
  const int n = static_cast<int>(t.bodies.size()) - 1;
  std::vector<std::optional<Mimic>> mimic(static_cast<std::size_t>(n));
  bool any = false;
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const XJoint& xj = robot.joints[j];
    if (xj.mimic_line == 0 || xj.mimic_of.empty()) continue;
    const std::string element = "joint " + named(xj.name);
    if (body_of_joint[j] < 0) {
      out.notes.push_back(element + ": <mimic> ignored on a " + xj.type + " joint");
      continue;
    }
    const auto target = robot.joint_index.find(xj.mimic_of);
    if (target == robot.joint_index.end()) {
      problems.add(xj.mimic_line, element,
                   "<mimic joint=\"" + shown(xj.mimic_of) + "\">: no joint of that name");
      continue;
    }
    const int followed = body_of_joint[static_cast<std::size_t>(target->second)];
    if (followed < 0) {
      problems.add(xj.mimic_line, element,
                   "<mimic joint=\"" + shown(xj.mimic_of) + "\">: follows a " +
                       robot.joints[static_cast<std::size_t>(target->second)].type +
                       " joint; a mimic joint follows a revolute, continuous or prismatic one");
      continue;
    }
    if (followed == body_of_joint[j]) {
      problems.add(xj.mimic_line, element, "<mimic> follows its own joint");
      continue;
    }
    mimic[static_cast<std::size_t>(body_of_joint[j] - 1)] =
        Mimic{followed, xj.mimic_multiplier, xj.mimic_offset};
    any = true;
  }
  if (!any) return;
  // a chain that comes back to a joint on it is a cycle
  for (int i = 1; i <= n; ++i) {
    int j = i, steps = 0;
    while (mimic[static_cast<std::size_t>(j - 1)] && steps <= n)
      j = mimic[static_cast<std::size_t>(j - 1)]->joint, ++steps;
    if (steps > n) {
      const XJoint& xj = robot.joints[static_cast<std::size_t>(t.bodies[i].joint)];
      problems.add(xj.mimic_line, "joint " + named(xj.name),
                   "<mimic joint=\"" + shown(xj.mimic_of) +
                       "\">: the chain of mimics from it comes back (a cycle)");
      return;
    }
  }
  out.parameters.mimic = std::move(mimic);
}

// Each moving body's URDF joint (limits as urdfdom read them) and end-point link.
void list_joints(const Tree& t, UrdfImport& out) {
  for (std::size_t i = 1; i < t.bodies.size(); ++i) {
    const XJoint& xj = t.robot.joints[t.bodies[i].joint];
    if (t.end_link[i] >= 0) out.end_points.push_back(t.robot.links[t.end_link[i]].name);
    UrdfJoint j;
    j.name = xj.name;
    j.type = xj.type;
    j.parent = xj.parent;
    j.child = xj.child;
    j.axis = t.bodies[i].axis;
    j.line = xj.line;
    const urdf::JointConstSharedPtr uj = t.um.getJoint(xj.name);
    if (uj->limits && xj.type != "continuous") {
      j.has_limits = true;
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      j.effort = uj->limits->effort;
      j.velocity = uj->limits->velocity;
    }
    out.joints.push_back(j);
    out.parameters.joint_names.push_back(j.name);
    out.parameters.joint_limits.push_back(
        j.has_limits
            ? std::optional<JointLimits>(JointLimits{j.lower, j.upper, j.effort, j.velocity})
            : std::nullopt);
  }
}

// Every URDF link as a frame on its body: R_LF = C' R_UF, p_LF = C' (p_UF - c). The merged
// ones are the model's named frames (parameters.frames), except the export's own end-point
// link "<link>_end_point" carrying its body's end point (an end point, not a frame).
void list_frames(const Tree& t, UrdfImport& out) {
  for (int l = 0; l < static_cast<int>(t.robot.links.size()); ++l) {
    if (t.body_of[l] < 0) continue;
    const Body& b = t.bodies[t.body_of[l]];
    UrdfFrame f;
    f.name = t.robot.links[l].name;
    f.body = t.body_of[l];
    f.merged = l != b.link;
    f.mass = t.robot.links[l].mass;
    f.R_LF = b.C.transpose() * t.in_body[l].R;
    f.p_LF = b.C.transpose() * (t.in_body[l].p - b.c);
    f.line = t.robot.links[l].line;
    out.frames.push_back(f);
    const bool exported_end_point =
        t.end_link[f.body] == l && f.name == t.robot.links[b.link].name + "_end_point";
    if (f.merged && !exported_end_point)
      out.parameters.frames.push_back({f.name, f.body, f.p_LF, urdf_detail::spacedyn_rpy(f.R_LF)});
  }
}

// The base as the first note; a fixed base held where a dropped root was.
void note_base(const Tree& t, UrdfImport& out) {
  const bool fixed = t.options.fixed_base;
  const LinkParameters& p = out.parameters;
  if (fixed && t.robot.root != t.base_link)
    out.notes.push_back("fixed base: the base " + named(p.base_name) +
                        " is held where the dropped root was");
  out.notes.insert(out.notes.begin(), std::string(fixed ? "fixed" : "free-floating") + " base " +
                                          named(p.base_name) + " (" + mass_text(p.m0) + " kg)");
}

// The SpaceDyn tree of a checked URDF: its bodies, their checks, parameters and notes.
UrdfImport build(const XRobot& robot, const urdf::ModelInterface& um, const UrdfOptions& options,
                 Problems& problems) {
  UrdfImport out;
  out.source = problems.source();
  out.robot_name = robot.name;
  Tree t(robot, um, options);
  // the bodies, their mass properties and what was assumed
  check_urdfdom_agrees(t, problems);
  choose_base(t, out.notes);
  merge_fixed_joints(t, out.notes);
  number_bodies(t);
  add_mass_properties(t);
  note_merges(t, out.notes);
  note_ignored(robot, out.notes);
  // the physical checks and the end points: any problem refuses the file here
  check_body_inertias(t, out, problems);
  choose_end_points(t, out.notes, problems);
  out.parameters = link_parameters(t);
  check_mass_distribution(t, out.parameters, problems);
  couple_mimics(t, out, problems);
  problems.throw_if_any();
  // the result: joints, frames
  list_joints(t, out);
  list_frames(t, out);
  note_base(t, out);
  return out;
}

}  // namespace

UrdfImport import_urdf_string(const std::string& xml, const std::string& source_name,
                              const UrdfOptions& options) {
  Problems problems(source_name);
  const XRobot robot = read_robot(xml, problems);
  if (problems.any_hard()) problems.throw_if_any();
  const urdf::ModelInterfaceSharedPtr um = parse_with_urdfdom(xml, problems);
  if (!um) problems.throw_if_any();
  UrdfImport out = build(robot, *um, options, problems);
  // Model's own validation, reported against the file
  try {
    const Model model(out.parameters);
  } catch (const ModelError& e) {
    problems.add(0, "", std::string("the link tree is invalid: ") + e.what());
  }
  problems.throw_if_any();
  return out;
}

UrdfImport import_urdf_file(const std::string& path, const UrdfOptions& options) {
  return import_urdf_string(io::read_file(path), path, options);
}

}  // namespace spacedyn
