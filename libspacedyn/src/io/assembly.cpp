// Assembly files (docs/composition.md): a bus and the models mounted on it.
#include "spacedyn/io/assembly.hpp"

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "../compose_map.hpp"
#include "files.hpp"
#include "json_reader.hpp"
#include "spacedyn/compose.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/rotation.hpp"

namespace spacedyn {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using json::Json;
using Reader = json::Reader<ModelError>;

/// Most models one assembly mounts (each is a file read).
constexpr std::size_t kMaxArms = 256;

/// A named pose on a body of a part or of the robot so far: a URDF link frame (URDF parts), a
/// body's centroid frame or a named frame (other parts).
struct Pose {
  int body = 0;
  Matrix3d R = Matrix3d::Identity();  // axes in the body frame
  Vector3d p = Vector3d::Zero();      // body centroid -> origin, body frame [m]
};
using Poses = std::map<std::string, Pose>;

/// One model file of the assembly, with the poses its names denote.
struct Part {
  LinkParameters parameters;
  Poses poses;
  std::string reference;  // the name of its base reference frame (URDF root link, base)
  std::string source;     // the file as named in messages
};

std::string body_name(const LinkParameters& p, int b) {
  if (b == 0) return p.base_name.empty() ? "base" : p.base_name;
  const std::size_t k = static_cast<std::size_t>(b - 1);
  return k < p.link_names.size() ? p.link_names[k] : "link" + std::to_string(b);
}

// Bodies (centroid frames) and named frames of parameters that passed Model's checks.
Poses model_poses(const LinkParameters& p) {
  Poses poses;
  for (int b = 0; b <= p.num_q(); ++b)
    poses[body_name(p, b)] = Pose{b, Matrix3d::Identity(), Vector3d::Zero()};
  for (const FrameParameters& f : p.frames)
    poses[f.name] = Pose{f.body, rpy_to_rotation(f.Qf), f.p_LF};
  return poses;
}

// "rrc7", a .urdf file (any case) or a JSON link-parameter file; path relative to directory.
Part load_part(const std::string& spec, const std::string& directory, InertiaPolicy inertia,
               Assembly& out) {
  Part part;
  if (spec == "rrc7") {
    part.source = spec;
    part.parameters = rrc7_parameters();
    part.poses = model_poses(part.parameters);
    part.reference = body_name(part.parameters, 0);
    return part;
  }
  const std::filesystem::path path(spec);
  part.source = path.is_absolute() || directory.empty()
                    ? spec
                    : (std::filesystem::path(directory) / path).lexically_normal().string();
  const std::string ext = path.extension().string();
  std::string lower;
  for (char c : ext) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".urdf") {
    UrdfOptions options;
    options.inertia = inertia;
    UrdfImport im = import_urdf_file(part.source, options);
    part.parameters = std::move(im.parameters);
    part.poses = model_poses(part.parameters);
    for (const UrdfFrame& f : im.frames) part.poses[f.name] = Pose{f.body, f.R_LF, f.p_LF};
    part.reference = im.frames.empty() ? body_name(part.parameters, 0) : im.frames[0].name;
    for (const UrdfFrame& f : im.frames)
      if (f.body == 0 && !f.merged) part.reference = f.name;
    for (InertiaWarning& w : im.warnings) out.warnings.push_back(std::move(w));
    return part;
  }
  part.parameters = read_link_parameters(part.source);
  ModelOptions options;
  options.inertia = inertia;
  const Model model(part.parameters, options);
  part.parameters = model.parameters();
  for (InertiaWarning w : model.warnings()) {
    w.source = part.source;
    out.warnings.push_back(std::move(w));
  }
  part.poses = model_poses(part.parameters);
  part.reference = body_name(part.parameters, 0);
  return part;
}

// A part's load error as one line of the assembly's: "<source>: <field>: <what>".
template <class F>
auto in_field(const Reader& reader, const std::string& field, F&& load) {
  try {
    return load();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    reader.fail(field, e.what());
  }
}

// URDF <origin>: R = Rz(y) Ry(p) Rx(r), p = xyz.
void read_origin(const Reader& reader, const Json& j, const std::string& field, Matrix3d& R,
                 Vector3d& p) {
  reader.object(j, field);
  reader.check_keys(j, {"xyz", "rpy"}, field + ".");
  p = j.contains("xyz") ? reader.vector3(j["xyz"], field + ".xyz") : Vector3d::Zero();
  const Vector3d rpy =
      j.contains("rpy") ? reader.vector3(j["rpy"], field + ".rpy") : Vector3d::Zero();
  R = (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
          .toRotationMatrix();
}

const Pose& find_pose(const Reader& reader, const Poses& poses, const std::string& name,
                      const std::string& field, const std::string& where) {
  const auto it = poses.find(name);
  if (it == poses.end()) reader.fail(field, "\"" + name + "\" is not a link or frame of " + where);
  return it->second;
}

// The bus: a model (mass properties optionally replaced) or mass properties alone.
Part read_bus(const Reader& reader, const Json& j, const std::string& directory,
              InertiaPolicy inertia, Assembly& out) {
  reader.object(j, "bus");
  reader.check_keys(j, {"model", "name", "mass", "centroid", "inertia"}, "bus.");
  const bool has_model = j.contains("model");
  const bool has_mass = j.contains("mass") || j.contains("centroid") || j.contains("inertia");
  if (!has_model && !j.contains("mass")) reader.fail("bus", "needs \"model\" or \"mass\"");
  if (has_model && j.contains("name"))
    reader.fail("bus.name", "only for a bus given by its mass (a model names its base)");
  Part bus;
  if (has_model) {
    const std::string spec = reader.string(j["model"], "bus.model");
    bus = in_field(reader, "bus.model", [&] { return load_part(spec, directory, inertia, out); });
  } else {
    bus.parameters.base_name = j.contains("name") ? reader.string(j["name"], "bus.name") : "bus";
    bus.reference = bus.parameters.base_name;
    bus.poses[bus.reference] = Pose{};
    bus.source = "bus";
  }
  if (!has_mass) return bus;
  if (has_model && !(j.contains("mass") && j.contains("centroid") && j.contains("inertia")))
    reader.fail("bus", "replacing a model's mass properties needs mass, centroid and inertia");
  const double m0 = reader.number(reader.require(j, "mass", "bus."), "bus.mass");
  const Vector3d c =
      j.contains("centroid") ? reader.vector3(j["centroid"], "bus.centroid") : Vector3d::Zero();
  const Matrix3d I = reader.matrix3(reader.require(j, "inertia", "bus."), "bus.inertia");
  // centroid and inertia are given in the bus's reference frame R (on the base body)
  const Pose ref = bus.poses.at(bus.reference);
  const Vector3d p_BG = ref.p + ref.R * c;
  bus.parameters = with_base_mass(bus.parameters, m0, p_BG, ref.R * I * ref.R.transpose());
  for (auto& [name, pose] : bus.poses)
    if (pose.body == 0) pose.p -= p_BG;
  if (has_model)
    out.notes.push_back("bus " + bus.source + ": mass properties replaced (mass " +
                        std::to_string(m0) + " kg)");
  return bus;
}

}  // namespace

Assembly assembly_from_json(const std::string& text, const std::string& source,
                            const std::string& directory, InertiaPolicy inertia) {
  const Json doc = json::parse_strict<ModelError>(text, source);
  const Reader reader(source);
  reader.object(doc, "assembly");
  reader.check_keys(doc, {"name", "base", "gravity", "bus", "arms"}, "");
  Assembly out;
  out.source = source;

  Part robot = read_bus(reader, reader.require(doc, "bus"), directory, inertia, out);
  const Json& arms = reader.require(doc, "arms");
  if (!arms.is_array() || arms.empty())
    reader.fail("arms", "expected an array of at least one mount, got " + json::describe(arms));
  if (arms.size() > kMaxArms)
    reader.fail("arms",
                std::to_string(arms.size()) + " mounts (at most " + std::to_string(kMaxArms) + ")");

  std::set<int> merged;  // bodies that parts were merged into
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const std::string field = Reader::index("arms", a);
    const Json& arm = reader.object(arms[a], field);
    reader.check_keys(arm, {"model", "prefix", "parent", "origin", "arm_frame"}, field + ".");
    const std::string spec =
        reader.string(reader.require(arm, "model", field + "."), field + ".model");
    const Part part = in_field(reader, field + ".model",
                               [&] { return load_part(spec, directory, inertia, out); });
    Mount mount;
    mount.prefix = arm.contains("prefix") ? reader.string(arm["prefix"], field + ".prefix") : "";
    const std::string parent =
        arm.contains("parent") ? reader.string(arm["parent"], field + ".parent") : robot.reference;
    const Pose& P = find_pose(reader, robot.poses, parent, field + ".parent", "the robot so far");
    Matrix3d R_PM = Matrix3d::Identity();
    Vector3d p_PM = Vector3d::Zero();
    if (arm.contains("origin")) read_origin(reader, arm["origin"], field + ".origin", R_PM, p_PM);
    mount.parent = body_name(robot.parameters, P.body);
    mount.R_PM = P.R * R_PM;
    mount.p_PM = P.p + P.R * p_PM;
    const std::string at = arm.contains("arm_frame")
                               ? reader.string(arm["arm_frame"], field + ".arm_frame")
                               : part.reference;
    const Pose& M = find_pose(reader, part.poses, at, field + ".arm_frame", part.source);
    if (M.body != 0)
      reader.fail(field + ".arm_frame",
                  "\"" + at + "\" is on a moving link of " + part.source + ", not on its base");
    mount.R_AM = M.R;
    mount.p_AM = M.p;

    detail::MountMap map;
    const LinkParameters next = in_field(reader, field, [&] {
      return detail::append_model(robot.parameters, part.parameters, mount, map);
    });
    // the poses of the robot so far and of the part, in the result
    for (auto& [name, pose] : robot.poses)
      if (pose.body == map.body) pose.p -= map.d;
    for (const auto& [name, pose] : part.poses) {
      const std::string full = mount.prefix + name;
      if (robot.poses.count(full))
        reader.fail(field + ".prefix", "\"" + full + "\" of " + part.source +
                                           " is also a name of the robot so far (give a prefix)");
      robot.poses[full] = pose.body == 0
                              ? Pose{map.body, map.R_bA * pose.R, map.p_GA + map.R_bA * pose.p}
                              : Pose{pose.body + map.offset, pose.R, pose.p};
    }
    // the frame append_model adds at M
    robot.poses[mount.prefix + body_name(part.parameters, 0)] =
        Pose{map.body, mount.R_PM, mount.p_PM - map.d};
    merged.insert(map.body);
    out.notes.push_back(part.source +
                        (mount.prefix.empty() ? "" : " with prefix \"" + mount.prefix + "\"") +
                        " on \"" + parent + "\": links " + std::to_string(map.offset + 1) + "-" +
                        std::to_string(next.num_q()));
    robot.parameters = next;
  }

  LinkParameters& p = robot.parameters;
  if (doc.contains("name")) p.name = reader.string(doc["name"], "name");
  if (doc.contains("base")) {
    const std::string base = reader.string(doc["base"], "base");
    if (base != "free" && base != "fixed")
      reader.fail("base", "expected \"free\" or \"fixed\", got \"" + base + "\"");
    p.base = base == "fixed" ? BaseType::Fixed : BaseType::Free;
  }
  if (doc.contains("gravity")) p.gravity = reader.vector3(doc["gravity"], "gravity");
  // the merged bodies are checked again; the parts' own bodies were checked as they loaded
  ModelOptions options;
  options.inertia = inertia;
  const Model model = in_field(reader, "assembly", [&] { return Model(p, options); });
  p = model.parameters();
  for (InertiaWarning w : model.warnings()) {
    if (!merged.count(w.body)) continue;
    w.source = source;
    out.warnings.push_back(std::move(w));
  }
  out.parameters = std::move(p);
  return out;
}

Assembly read_assembly_file(const std::string& path, InertiaPolicy inertia) {
  return assembly_from_json(io::read_file(path), path,
                            std::filesystem::path(path).parent_path().string(), inertia);
}

}  // namespace spacedyn
