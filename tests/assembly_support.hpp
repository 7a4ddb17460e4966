#pragma once
// The dual-arm free-flyer of the composition tests, written two independent ways: as an
// assembly (a bus given by its mass, two copies of arm6.urdf mounted on it) and as one URDF
// file that a user would write by hand (the bus link, a fixed joint per arm, the arm's links
// renamed with the prefix), for our URDF loader and MuJoCo's.
#include <fstream>
#include <sstream>
#include <string>

namespace spacedyn::test {

/// arm6.urdf of the test data.
inline std::string arm6_path() { return std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/arm6.urdf"; }

/// The mounts: prefix, URDF origin xyz and rpy on the bus link frame.
struct DualArmMount {
  const char* prefix;
  const char* xyz;
  const char* rpy;
};
inline const DualArmMount kDualArmMounts[2] = {{"left_", "0.9 0.4 0.6", "0 0.3 0.2"},
                                               {"right_", "0.9 -0.4 0.6", "0.5 -0.2 3.0"}};

inline std::string json_triple(const std::string& words) {
  std::istringstream in(words);
  std::string a, b, c;
  in >> a >> b >> c;
  return "[" + a + ", " + b + ", " + c + "]";
}

/// The bus: 800 kg, centroid (0.05, -0.02, 0.1) in its link frame, a full inertia.
inline const char* const kBusInertiaJson = "[[120, 3, -2], [3, 150, 1.5], [-2, 1.5, 180]]";
inline const char* const kBusInertiaUrdf =
    "ixx=\"120\" ixy=\"3\" ixz=\"-2\" iyy=\"150\" iyz=\"1.5\" izz=\"180\"";

/// The assembly file's text (part paths absolute).
inline std::string dual_arm_assembly_json() {
  std::string arms;
  for (const DualArmMount& m : kDualArmMounts)
    arms += std::string(arms.empty() ? "" : ", ") + "{\"model\": \"" + arm6_path() +
            "\", \"prefix\": \"" + m.prefix +
            "\", \"parent\": \"bus\", \"origin\": {\"xyz\": " + json_triple(m.xyz) +
            ", \"rpy\": " + json_triple(m.rpy) + "}}";
  return std::string(
             "{\"name\": \"dual_arm6\", \"bus\": {\"name\": \"bus\", \"mass\": 800, "
             "\"centroid\": [0.05, -0.02, 0.1], \"inertia\": ") +
         kBusInertiaJson + "}, \"arms\": [" + arms + "]}";
}

/// The same robot as one URDF text.
inline std::string dual_arm_urdf() {
  std::ifstream in(arm6_path());
  std::ostringstream whole;
  whole << in.rdbuf();
  const std::string arm = whole.str();
  const std::size_t open = arm.find('>', arm.find("<robot")) + 1;
  const std::string body = arm.substr(open, arm.find("</robot>") - open);
  std::string xml = std::string(
                        "<?xml version=\"1.0\"?>\n<robot name=\"dual_arm6\">\n"
                        "<link name=\"bus\"><inertial><origin xyz=\"0.05 -0.02 0.1\"/>"
                        "<mass value=\"800\"/><inertia ") +
                    kBusInertiaUrdf + "/></inertial></link>\n";
  for (const DualArmMount& m : kDualArmMounts) {
    const std::string p = m.prefix;
    xml += "<joint name=\"" + p + "mount\" type=\"fixed\"><parent link=\"bus\"/><child link=\"" +
           p + "base_link\"/><origin xyz=\"" + m.xyz + "\" rpy=\"" + m.rpy + "\"/></joint>\n";
    std::string renamed = body;
    for (const std::string attr : {"name=\"", "link=\""})
      for (std::size_t at = renamed.find(attr); at != std::string::npos;
           at = renamed.find(attr, at + attr.size() + p.size()))
        renamed.insert(at + attr.size(), p);
    xml += renamed;
  }
  return xml + "</robot>\n";
}

}  // namespace spacedyn::test
