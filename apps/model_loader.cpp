// The one model loader of every command (model_loader.hpp).
#include "model_loader.hpp"

#include <cctype>
#include <optional>
#include <stdexcept>

#include "options.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/models/rrc7.hpp"

namespace spacedyn::cli {

bool has_extension(const std::string& path, const std::string& extension) {
  if (path.size() < extension.size()) return false;
  for (std::size_t k = 0; k < extension.size(); ++k) {
    const unsigned char a = static_cast<unsigned char>(path[path.size() - extension.size() + k]);
    if (std::tolower(a) != std::tolower(static_cast<unsigned char>(extension[k]))) return false;
  }
  return true;
}

UrdfImport load_any_model(const std::string& spec, const UrdfOptions& options) {
  if (has_extension(spec, ".urdf")) return import_urdf_file(spec, options);
  UrdfImport m;
  m.source = spec;
  m.parameters = spec == "rrc7" ? rrc7_parameters() : read_link_parameters(spec);
  if (options.fixed_base) m.parameters.base = BaseType::Fixed;
  // --end-point: the model's end points replaced by ones at the named frames or links
  if (!options.end_points.empty()) {
    try {
      m.parameters = with_end_points(m.parameters, options.end_points);
    } catch (const ModelError& e) {
      throw ModelError(spec + ": " + e.what());
    }
  }
  ModelOptions model_options;
  model_options.inertia = options.inertia;
  const Model model = [&] {
    try {
      return Model(m.parameters, model_options);
    } catch (const ModelError& e) {
      throw ModelError(spec + ": invalid model: " + e.what());
    }
  }();
  m.parameters = model.parameters();  // repaired inertias with InertiaPolicy::Repair
  for (InertiaWarning w : model.warnings()) {
    w.source = spec;
    m.warnings.push_back(std::move(w));
  }
  m.robot_name = m.parameters.name;
  m.frames.push_back({model.body_name(0), 0, false, model.mass(0), Eigen::Matrix3d::Identity(),
                      Eigen::Vector3d::Zero(), 0});
  for (int i = 1; i <= model.num_links(); ++i) {
    UrdfJoint j;
    j.name = model.joint_name(i);
    j.type = model.joint_type_name(i);
    if (const std::optional<JointLimits>& l = model.joint_limits(i)) {
      j.has_limits = true;
      j.lower = l->lower;
      j.upper = l->upper;
      j.effort = l->effort;
      j.velocity = l->velocity;
    }
    j.parent = model.body_name(model.parent(i));
    j.child = model.body_name(i);
    m.joints.push_back(j);
    m.frames.push_back({model.body_name(i), i, false, model.mass(i), Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d::Zero(), 0});
  }
  // named frames, listed as frames on their bodies (as a URDF's merged links)
  for (const Frame& f : model.frames())
    m.frames.push_back({f.name, f.body, true, 0.0, f.R_LF, f.p_LF, 0});
  // end points by the names that chose them (--end-point), else by their links
  for (const EndPoint& e : model.endpoints()) {
    std::string name = model.body_name(e.link);
    for (const std::string& given : options.end_points) {
      const int f = model.frame_index(given);
      if ((f >= 0 ? model.frames()[static_cast<std::size_t>(f)].body : model.body_index(given)) ==
          e.link)
        name = given;
    }
    m.end_points.push_back(name);
  }
  return m;
}

std::string inertia_usage() {
  return "  --inertia POLICY  a non-physical inertia (not positive semi-definite, or\n"
         "                    breaking the triangle inequality): warn (default: load it,\n"
         "                    list a warning), repair (principal moments set to their\n"
         "                    mean, as MuJoCo's balanceinertia), strict (refuse it)\n"
         "  --strict          the same as --inertia strict\n";
}

InertiaPolicy parse_inertia_policy(const std::string& option, const std::string& text) {
  if (text == "warn") return InertiaPolicy::Warn;
  if (text == "repair") return InertiaPolicy::Repair;
  if (text == "strict") return InertiaPolicy::Strict;
  throw std::invalid_argument(option + ": " + quoted(text) + " is not warn, repair or strict");
}

bool parse_model_option(const std::vector<std::string>& args, std::size_t& k,
                        UrdfOptions& options) {
  const std::string& arg = args[k];
  if (arg == "--fixed-base") {
    options.fixed_base = true;
    return true;
  }
  if (arg == "--strict") {
    options.inertia = InertiaPolicy::Strict;
    return true;
  }
  if (arg == "--inertia" || arg.rfind("--inertia=", 0) == 0) {
    if (arg == "--inertia" && k + 1 >= args.size())
      throw std::invalid_argument("--inertia needs warn, repair or strict");
    options.inertia =
        parse_inertia_policy("--inertia", arg == "--inertia" ? args[++k] : arg.substr(10));
    return true;
  }
  if (arg == "--end-point" || arg.rfind("--end-point=", 0) == 0) {
    std::string name;
    if (arg == "--end-point") {
      if (k + 1 >= args.size())
        throw std::invalid_argument("--end-point needs a frame or link name");
      name = args[++k];
    } else {
      name = arg.substr(12);
    }
    if (name.empty()) throw std::invalid_argument("--end-point needs a frame or link name");
    options.end_points.push_back(name);
    return true;
  }
  return false;
}

void print_warnings(const UrdfImport& model, const std::string& command, std::ostream& err) {
  for (const InertiaWarning& w : model.warnings)
    err << "spacedyn " << command << ": warning: " << w.text() << "\n";
}

}  // namespace spacedyn::cli
