// `spacedyn info`: prints the link tree, joints, masses, centroid, end points
// and the loader's notes of a model (text or one JSON object).
#include "info.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "model_loader.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/models/rrc7.hpp"

namespace spacedyn::cli {

std::string one_line(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (c == '\n')
      s += "; ";
    else if (c != '\r')
      s += c;
  }
  return s;
}

namespace {

std::string number(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::string vec(const Eigen::Vector3d& v) {
  return "(" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + ")";
}

// A joint's limits for the text listing: ", limits [lower, upper] rad, effort e N m, velocity
// v rad/s" (m, N, m/s for a prismatic joint), nothing for a joint without limits.
std::string limits_text(const Model& model, int i) {
  const std::optional<JointLimits>& l = model.joint_limits(i);
  if (!l) return "";
  const bool prismatic = model.joint_type(i) == JointType::Prismatic;
  const std::string effort =
      l->effort < 0 ? "not enforced" : number(l->effort) + (prismatic ? " N" : " N m");
  const std::string velocity =
      l->velocity < 0 ? "not enforced" : number(l->velocity) + (prismatic ? " m/s" : " rad/s");
  return ", limits [" + number(l->lower) + ", " + number(l->upper) + "] " +
         (prismatic ? "m" : "rad") + ", effort " + effort + ", velocity " + velocity;
}

// A mimic joint for the text listing: ", mimics 'x' (q = m q_x + o)", nothing for an
// independent joint.
std::string mimic_text(const Model& model, int i) {
  const std::optional<Mimic>& m = model.mimic(i);
  if (!m) return "";
  return ", mimics " + model.joint_name(m->joint) + " (q = " + number(m->multiplier) + " q_" +
         model.joint_name(m->joint) + (m->offset < 0 ? " - " : " + ") +
         number(std::abs(m->offset)) + ")";
}

// A mimic joint for --json: null, or {joint (its name), multiplier, offset}.
nlohmann::ordered_json mimic_json(const Model& model, int i) {
  const std::optional<Mimic>& m = model.mimic(i);
  if (!m) return nullptr;
  return {
      {"joint", model.joint_name(m->joint)}, {"multiplier", m->multiplier}, {"offset", m->offset}};
}

// System centroid at q = 0, base at the origin with identity attitude: in the base frame,
// measured from the base centroid [m]. One pass down the tree in O(n) memory (no Data: its
// num_v x num_v matrices would be gigabytes on a long chain). At q = 0 every joint rotation
// and displacement is the identity: R_WL(b) = R_WL(parent) R_PJ(b), joint point
// p_WJ(b) = p_WL(parent) + R_WL(parent) p_PJ(b), centroid p_WL(b) = p_WJ(b) - R_WL(b) p_LJ(b).
Eigen::Vector3d centroid_at_zero(const Model& model) {
  const int n = model.num_links();
  std::vector<Eigen::Matrix3d> R_WL(static_cast<std::size_t>(n) + 1, Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> p_WL(static_cast<std::size_t>(n) + 1, Eigen::Vector3d::Zero());
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int b = 1; b <= n; ++b) {
    const std::size_t i = static_cast<std::size_t>(b);
    const std::size_t parent = static_cast<std::size_t>(model.parent(b));
    R_WL[i] = R_WL[parent] * model.R_PJ(b);
    p_WL[i] = p_WL[parent] + R_WL[parent] * model.p_PJ(b) - R_WL[i] * model.p_LJ(b);
    first_moment += model.mass(b) * p_WL[i];
  }
  return first_moment / model.total_mass();
}

// Deepest indentation of the text tree: deeper links print their depth instead, so that the
// listing stays O(n) in size on a long chain.
constexpr int kMaxIndentDepth = 24;

}  // namespace

std::string info_usage() {
  return "usage: spacedyn info MODEL [--json] [--fixed-base] [--end-point NAME]...\n"
         "         [--inertia warn|repair|strict] [--strict]\n"
         "  Prints the link tree of MODEL (\"rrc7\", a .urdf file or a JSON model file):\n"
         "  joint names, types, axes and limits, masses, total mass, centroid, end\n"
         "  points, the merges and assumptions the URDF loader made (docs/urdf.md),\n"
         "  and the non-physical inertias found (warnings).\n"
         "  --json            one JSON object: name, source, base (\"free\"/\"fixed\"),\n"
         "                    base_link, total_mass [kg], num_q, num_v, centroid [m],\n"
         "                    links[] (name, parent, joint, joint_type, limits (null\n"
         "                    or lower, upper, effort, velocity), mimic (null or\n"
         "                    joint, multiplier, offset), axis, mass, frames),\n"
         "                    end_points, notes, warnings[] (source, line, link, rule,\n"
         "                    detail, repaired, moments, repaired_moments, text)\n"
         "  --fixed-base      load the base as fixed (default: free-floating)\n"
         "  --end-point NAME  frame or link carrying an end point, one per moving link\n"
         "                    (repeatable; replaces the model's end points). URDF: a\n"
         "                    link name, default every leaf link; JSON and rrc7: a\n"
         "                    named frame or a link (its joint point, link axes)\n" +
         inertia_usage();
}

int run_info(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto usage_error = [&](const std::string& problem) {
    err << "spacedyn info: error: " << one_line(problem) << " (usage: spacedyn info MODEL [--json] "
        << "[--fixed-base] [--end-point NAME]... [--inertia warn|repair|strict] [--strict])\n";
    return 2;
  };
  std::string spec;
  bool json = false;
  UrdfOptions options;
  try {
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string& arg = args[k];
      if (arg == "--help" || arg == "-h") {
        out << info_usage();
        return 0;
      }
      if (arg == "--json")
        json = true;
      else if (parse_model_option(args, k, options))
        continue;
      else if (arg.size() > 1 && arg[0] == '-')
        return usage_error("unknown option '" + arg.substr(0, 80) + "'");
      else if (!spec.empty())
        return usage_error("unexpected argument '" + arg.substr(0, 80) + "'");
      else
        spec = arg;
    }
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  }
  if (spec.empty()) return usage_error("missing MODEL");

  std::string text;
  try {
    const UrdfImport m = load_any_model(spec, options);
    const Model model(m.parameters);
    const int n = model.num_links();
    const Eigen::Vector3d centroid = centroid_at_zero(model);
    // frames merged into each body
    std::vector<std::vector<std::string>> merged(n + 1);
    for (const UrdfFrame& f : m.frames)
      if (f.merged) merged[f.body].push_back(f.name);
    if (json) {
      nlohmann::ordered_json j;
      j["name"] = m.robot_name;
      j["source"] = spec;
      j["base"] = model.free_base() ? "free" : "fixed";
      j["base_link"] = {
          {"name", model.body_name(0)}, {"mass", model.mass(0)}, {"frames", merged[0]}};
      j["total_mass"] = model.total_mass();
      j["num_q"] = model.num_q();
      j["num_v"] = model.num_v();
      j["centroid"] = {centroid.x(), centroid.y(), centroid.z()};
      j["links"] = nlohmann::ordered_json::array();
      for (int i = 1; i <= n; ++i) {
        const UrdfJoint& jt = m.joints[i - 1];
        const std::optional<JointLimits>& l = model.joint_limits(i);
        const nlohmann::ordered_json limits = l ? nlohmann::ordered_json{{"lower", l->lower},
                                                                         {"upper", l->upper},
                                                                         {"effort", l->effort},
                                                                         {"velocity", l->velocity}}
                                                : nlohmann::ordered_json(nullptr);
        j["links"].push_back({{"name", model.body_name(i)},
                              {"parent", model.body_name(model.parent(i))},
                              {"joint", model.joint_name(i)},
                              {"joint_type", model.joint_type_name(i)},
                              {"limits", limits},
                              {"mimic", mimic_json(model, i)},
                              {"axis", {jt.axis.x(), jt.axis.y(), jt.axis.z()}},
                              {"mass", model.mass(i)},
                              {"frames", merged[i]}});
      }
      j["end_points"] = m.end_points;
      j["notes"] = m.notes;
      j["warnings"] = nlohmann::ordered_json::array();
      for (const InertiaWarning& w : m.warnings) {
        const auto triple = [](const Eigen::Vector3d& v) {
          return nlohmann::ordered_json{v.x(), v.y(), v.z()};
        };
        j["warnings"].push_back({{"source", w.source},
                                 {"line", w.line},
                                 {"link", w.element},
                                 {"rule", w.rule},
                                 {"detail", w.detail},
                                 {"repaired", w.repaired},
                                 {"moments", triple(w.moments)},
                                 {"repaired_moments", w.repaired ? triple(w.repaired_moments)
                                                                 : nlohmann::ordered_json(nullptr)},
                                 {"text", w.text()}});
      }
      text = j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
    } else {
      std::ostringstream os;
      os << "model: " << (m.robot_name.empty() ? "(unnamed)" : m.robot_name) << " (" << spec
         << ")\n"
         << "base: " << (model.free_base() ? "free-floating" : "fixed") << ", '"
         << model.body_name(0) << "', " << number(model.mass(0)) << " kg\n"
         << "joints: " << model.num_q()
         << (model.has_mimic() ? " independent, " + std::to_string(n - model.num_q()) + " mimic"
                               : std::string())
         << " (generalized velocities: " << model.num_v() << ")\n"
         << "tree (joint, type, axis in the child link's frame, mass; + frames merged by fixed "
            "joints):\n";
      std::vector<std::vector<int>> children(n + 1);
      for (int i = 1; i <= n; ++i) children[model.parent(i)].push_back(i);
      std::vector<std::pair<int, int>> stack = {{0, 0}};  // (body, depth)
      while (!stack.empty()) {
        const auto [b, depth] = stack.back();
        stack.pop_back();
        os << std::string(2 + 2 * static_cast<std::size_t>(std::min(depth, kMaxIndentDepth)), ' ');
        if (depth > kMaxIndentDepth) os << "(depth " << depth << ") ";
        os << model.body_name(b);
        if (b == 0) {
          os << "  [base]";
        } else {
          const UrdfJoint& jt = m.joints[b - 1];
          os << "  <- " << model.joint_name(b) << " (" << model.joint_type_name(b) << ", axis "
             << vec(jt.axis) << limits_text(model, b) << mimic_text(model, b) << ")";
        }
        os << "  " << number(model.mass(b)) << " kg";
        for (const std::string& f : merged[b]) os << "  +" << f;
        os << "\n";
        for (auto it = children[b].rbegin(); it != children[b].rend(); ++it)
          stack.push_back({*it, depth + 1});
      }
      os << "total mass: " << number(model.total_mass()) << " kg\n"
         << "centroid at q = 0: " << vec(centroid) << " m (base frame, from the base centroid)\n"
         << "end points:";
      for (int k = 0; k < model.num_endpoints(); ++k)
        os << (k ? ", " : " ") << m.end_points[k] << " (on "
           << model.body_name(model.endpoints()[k].link) << ")";
      os << (model.num_endpoints() == 0 ? " none\n" : "\n");
      if (!m.notes.empty()) {
        os << "loader notes:\n";
        for (const std::string& note : m.notes) os << "  - " << note << "\n";
      }
      if (!m.warnings.empty()) {
        os << "warnings (non-physical inertias" << (m.warnings[0].repaired ? ", repaired" : "")
           << "):\n";
        for (const InertiaWarning& w : m.warnings) os << "  - " << w.text() << "\n";
      }
      text = os.str();
    }
  } catch (const std::exception& e) {
    err << "spacedyn info: error: " << one_line(e.what()) << "\n";
    return 2;
  }
  out << text;
  return 0;
}

}  // namespace spacedyn::cli
