// The one model loader of every command (model_loader.hpp).
#include "model_loader.hpp"

#include <cctype>
#include <stdexcept>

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
  if (!options.end_points.empty())
    throw InputError("--end-point applies to URDF models only ('" + spec +
                     "' is not a .urdf file)");
  UrdfImport m;
  m.source = spec;
  m.parameters = spec == "rrc7" ? rrc7_parameters() : read_link_parameters(spec);
  if (options.fixed_base) m.parameters.base = BaseType::Fixed;
  const Model model = [&] {
    try {
      return Model(m.parameters);
    } catch (const ModelError& e) {
      throw ModelError(spec + ": invalid model: " + e.what());
    }
  }();
  m.robot_name = m.parameters.name;
  m.frames.push_back({model.body_name(0), 0, false, model.mass(0), Eigen::Matrix3d::Identity(),
                      Eigen::Vector3d::Zero(), 0});
  for (int i = 1; i <= model.num_links(); ++i) {
    UrdfJoint j;
    j.name = "joint" + std::to_string(i);
    j.type = model.joint_type(i) == JointType::Prismatic ? "prismatic" : "revolute";
    j.parent = model.body_name(model.parent(i));
    j.child = model.body_name(i);
    m.joints.push_back(j);
    m.frames.push_back({model.body_name(i), i, false, model.mass(i), Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d::Zero(), 0});
  }
  for (const EndPoint& e : model.endpoints()) m.end_points.push_back(model.body_name(e.link));
  return m;
}

bool parse_model_option(const std::vector<std::string>& args, std::size_t& k,
                        UrdfOptions& options) {
  const std::string& arg = args[k];
  if (arg == "--fixed-base") {
    options.fixed_base = true;
    return true;
  }
  if (arg == "--end-point" || arg.rfind("--end-point=", 0) == 0) {
    std::string name;
    if (arg == "--end-point") {
      if (k + 1 >= args.size()) throw std::invalid_argument("--end-point needs a link name");
      name = args[++k];
    } else {
      name = arg.substr(12);
    }
    if (name.empty()) throw std::invalid_argument("--end-point needs a link name");
    options.end_points.push_back(name);
    return true;
  }
  return false;
}

}  // namespace spacedyn::cli
