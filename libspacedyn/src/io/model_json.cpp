// JSON link-parameter files: reader (syntax, shape and finiteness checks) and
// writer (full-precision, one element per line for per-link arrays).
#include "spacedyn/io/model_json.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "io/files.hpp"
#include "io/json_reader.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn {

namespace {

using json::Json;

// Keys a bare model object may hold (besides "_comment..." keys).
const std::set<std::string> kModelKeys = {
    "name",        "base",         "gravity", "base_name", "link_names", "num_q",
    "BB",          "J_type",       "SE",      "m0",        "inertia0",   "m",
    "inertia",     "c0",           "ce",      "Qi",        "Qe",         "cc",
    "joint_names", "joint_limits", "frames",  "mimic"};

// Keys of one frames entry (besides "_comment..." keys), all required.
const std::set<std::string> kFrameKeys = {"name", "body", "p_LF", "Qf"};

// Keys of one mimic entry (besides "_comment..." keys): joint required, the others optional.
const std::set<std::string> kMimicKeys = {"joint", "multiplier", "offset"};

// Keys of one joint_limits entry (besides "_comment..." keys), all required.
const std::set<std::string> kLimitKeys = {"lower", "upper", "effort", "velocity"};

using json::describe;
using json::is_comment_key;
using json::strip_prefix;
using Reader = json::Reader<ModelError>;

// Reads a per-link array `key` of n elements, each converted by `element`.
template <typename T, typename Element>
std::vector<T> per_link(Reader& reader, const Json& model, const std::string& key, int n,
                        const std::string& what, Element element) {
  const Json& j = reader.array(reader.require(model, key), key, static_cast<std::size_t>(n),
                               what + " (one per link, num_q = " + std::to_string(n) + ")");
  std::vector<T> values;
  values.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    reader.set_link(k + 1);
    values.push_back(
        element(j[static_cast<std::size_t>(k)], Reader::index(key, static_cast<std::size_t>(k))));
  }
  reader.set_link(0);
  return values;
}

// Reads the cc list of {i, j, v} entries (1-based link indices) into the map.
std::map<std::pair<int, int>, Eigen::Vector3d> read_cc(const Reader& reader, const Json& model,
                                                       int n) {
  const Json& list = reader.require(model, "cc");
  if (!list.is_array())
    reader.fail("cc", "expected an array of {i, j, v} objects, got " + describe(list));
  std::map<std::pair<int, int>, Eigen::Vector3d> cc;
  std::map<std::pair<int, int>, std::size_t> first_entry;
  for (std::size_t e = 0; e < list.size(); ++e) {
    const std::string field = Reader::index("cc", e);
    const Json& entry = list[e];
    if (!entry.is_object())
      reader.fail(field, "expected an object {i, j, v}, got " + describe(entry));
    // Only i, j, v (and comments) may appear in an entry.
    for (const auto& item : entry.items()) {
      if (item.key() != "i" && item.key() != "j" && item.key() != "v" &&
          !is_comment_key(item.key())) {
        reader.fail(field, "unknown key \"" + item.key() + "\" (expected i, j, v)");
      }
    }
    const int i = reader.integer(reader.require(entry, "i", field + "."), field + ".i");
    const int j = reader.integer(reader.require(entry, "j", field + "."), field + ".j");
    if (i < 1 || i > n)
      reader.fail(field + ".i",
                  "link index " + std::to_string(i) + " out of range 1.." + std::to_string(n));
    if (j < 1 || j > n)
      reader.fail(field + ".j",
                  "link index " + std::to_string(j) + " out of range 1.." + std::to_string(n));
    const auto key = std::make_pair(i, j);
    const auto [it, inserted] = first_entry.emplace(key, e);
    if (!inserted) {
      reader.fail(field, "duplicate entry for (i, j) = (" + std::to_string(i) + ", " +
                             std::to_string(j) + "), first given in cc[" +
                             std::to_string(it->second) + "]");
    }
    cc[key] = reader.vector3(reader.require(entry, "v", field + "."), field + ".v");
  }
  return cc;
}

// Converts a parsed bare model object; `fallback_gravity` applies if it has no gravity.
LinkParameters read_model(Reader reader, const Json& model,
                          const Eigen::Vector3d& fallback_gravity) {
  // Nothing is silently ignored: every key must be known.
  for (const auto& item : model.items()) {
    if (kModelKeys.count(item.key()) == 0 && !is_comment_key(item.key())) {
      reader.fail(item.key(), "unknown key in the model object");
    }
  }

  LinkParameters p;
  // Optional extension keys.
  if (model.contains("name")) p.name = reader.string(model["name"], "name");
  if (model.contains("base")) {
    const std::string base = reader.string(model["base"], "base");
    if (base == "free") {
      p.base = BaseType::Free;
    } else if (base == "fixed") {
      p.base = BaseType::Fixed;
    } else {
      reader.fail("base", "expected \"free\" or \"fixed\", got \"" + base + "\"");
    }
  }
  p.gravity =
      model.contains("gravity") ? reader.vector3(model["gravity"], "gravity") : fallback_gravity;
  if (model.contains("base_name")) p.base_name = reader.string(model["base_name"], "base_name");

  // Size and topology.
  const int n = reader.integer(reader.require(model, "num_q"), "num_q");
  if (n < 0) reader.fail("num_q", "must not be negative, got " + std::to_string(n));
  p.BB = per_link<int>(reader, model, "BB", n, "integers",
                       [&](const Json& j, const std::string& f) { return reader.integer(j, f); });
  const Json& jt = reader.require(model, "J_type");
  p.J_type = reader.string(jt, "J_type");
  if (p.J_type.size() != static_cast<std::size_t>(n)) {
    reader.fail("J_type", "wrong size: expected " + std::to_string(n) +
                              " characters (num_q), got " + std::to_string(p.J_type.size()));
  }
  for (int k = 0; k < n; ++k) {
    const char c = p.J_type[static_cast<std::size_t>(k)];
    if (c != 'R' && c != 'P') {
      reader.set_link(k + 1);
      reader.fail(Reader::index("J_type", static_cast<std::size_t>(k)),
                  std::string("character '") + c + "' is not R (revolute) or P (prismatic)");
    }
  }
  p.SE = per_link<int>(reader, model, "SE", n, "flags (0 or 1)",
                       [&](const Json& j, const std::string& f) {
                         if (j.is_boolean()) return j.get<bool>() ? 1 : 0;
                         const int flag = reader.integer(j, f);
                         if (flag != 0 && flag != 1)
                           reader.fail(f, "expected 0 or 1, got " + std::to_string(flag));
                         return flag;
                       });

  // Masses and inertias.
  p.m0 = reader.number(reader.require(model, "m0"), "m0");
  p.inertia0 = reader.matrix3(reader.require(model, "inertia0"), "inertia0");
  p.m = per_link<double>(reader, model, "m", n, "numbers",
                         [&](const Json& j, const std::string& f) { return reader.number(j, f); });
  p.inertia = per_link<Eigen::Matrix3d>(
      reader, model, "inertia", n, "3x3 matrices",
      [&](const Json& j, const std::string& f) { return reader.matrix3(j, f); });

  // Geometry.
  const auto vec = [&](const Json& j, const std::string& f) { return reader.vector3(j, f); };
  p.c0 = per_link<Eigen::Vector3d>(reader, model, "c0", n, "3-vectors", vec);
  p.ce = per_link<Eigen::Vector3d>(reader, model, "ce", n, "3-vectors", vec);
  p.Qi = per_link<Eigen::Vector3d>(reader, model, "Qi", n, "3-vectors", vec);
  p.Qe = per_link<Eigen::Vector3d>(reader, model, "Qe", n, "3-vectors", vec);
  p.cc = read_cc(reader, model, n);

  if (model.contains("link_names")) {
    p.link_names = per_link<std::string>(
        reader, model, "link_names", n, "strings",
        [&](const Json& j, const std::string& f) { return reader.string(j, f); });
  }
  // the names' rule is Model's (check_names), reported against the file here
  if (const std::string bad = check_names(p); !bad.empty())
    reader.fail(bad.rfind("base", 0) == 0 ? "base_name" : "link_names", bad);

  // Joint metadata: names (Model's rule, check_joints) and limits (null: none).
  if (model.contains("joint_names")) {
    p.joint_names = per_link<std::string>(
        reader, model, "joint_names", n, "strings",
        [&](const Json& j, const std::string& f) { return reader.string(j, f); });
  }
  if (model.contains("joint_limits")) {
    p.joint_limits = per_link<std::optional<JointLimits>>(
        reader, model, "joint_limits", n, "null or {lower, upper, effort, velocity} objects",
        [&](const Json& j, const std::string& f) -> std::optional<JointLimits> {
          if (j.is_null()) return std::nullopt;
          if (!j.is_object())
            reader.fail(f,
                        "expected null (no limits) or an object {lower, upper, effort, "
                        "velocity}, got " +
                            describe(j));
          reader.check_keys(j, kLimitKeys, f + ".");
          JointLimits l;
          l.lower = reader.number(reader.require(j, "lower", f + "."), f + ".lower");
          l.upper = reader.number(reader.require(j, "upper", f + "."), f + ".upper");
          l.effort = reader.number(reader.require(j, "effort", f + "."), f + ".effort");
          l.velocity = reader.number(reader.require(j, "velocity", f + "."), f + ".velocity");
          if (const std::string bad = check_joint_limits(l); !bad.empty()) reader.fail(f, bad);
          return l;
        });
  }
  // Mimic joints: null (independent) or {joint (1..n), multiplier (1), offset (0)}.
  if (model.contains("mimic")) {
    p.mimic = per_link<std::optional<Mimic>>(
        reader, model, "mimic", n, "null or {joint, multiplier, offset} objects",
        [&](const Json& j, const std::string& f) -> std::optional<Mimic> {
          if (j.is_null()) return std::nullopt;
          if (!j.is_object())
            reader.fail(f,
                        "expected null (an independent joint) or an object {joint, "
                        "multiplier, offset}, got " +
                            describe(j));
          reader.check_keys(j, kMimicKeys, f + ".");
          Mimic m;
          m.joint = reader.integer(reader.require(j, "joint", f + "."), f + ".joint");
          if (j.contains("multiplier"))
            m.multiplier = reader.number(j["multiplier"], f + ".multiplier");
          if (j.contains("offset")) m.offset = reader.number(j["offset"], f + ".offset");
          return m;
        });
  }
  // limits are checked above, so the names and the mimic joints can still break Model's rule
  if (const std::string bad = check_joints(p); !bad.empty())
    reader.fail(bad.find(": mimic") != std::string::npos || bad.rfind("model: mimic", 0) == 0
                    ? "mimic"
                    : "joint_names",
                bad);

  // Named frames: a list of {name, body, p_LF, Qf}; names and bodies by Model's rule.
  if (model.contains("frames")) {
    const Json& list = model["frames"];
    if (!list.is_array())
      reader.fail("frames",
                  "expected an array of {name, body, p_LF, Qf} objects, got " + describe(list));
    for (std::size_t f = 0; f < list.size(); ++f) {
      const std::string field = Reader::index("frames", f);
      reader.object(list[f], field);
      reader.check_keys(list[f], kFrameKeys, field + ".");
      FrameParameters frame;
      frame.name = reader.string(reader.require(list[f], "name", field + "."), field + ".name");
      frame.body = reader.integer(reader.require(list[f], "body", field + "."), field + ".body");
      frame.p_LF = reader.vector3(reader.require(list[f], "p_LF", field + "."), field + ".p_LF");
      frame.Qf = reader.vector3(reader.require(list[f], "Qf", field + "."), field + ".Qf");
      p.frames.push_back(std::move(frame));
    }
    if (const std::string bad = check_frames(p); !bad.empty()) reader.fail("frames", bad);
  }
  return p;
}

// A finite double as a JSON number; non-finite values cannot be written.
Json finite_number(double value, const std::string& field) {
  if (!std::isfinite(value)) throw ModelError("link_parameters_to_json: " + field + ": not finite");
  return Json(value);
}

// A 3-vector as a JSON array.
Json vector_json(const Eigen::Vector3d& v, const std::string& field) {
  Json j = Json::array();
  for (int r = 0; r < 3; ++r) j.push_back(finite_number(v(r), field));
  return j;
}

// A 3x3 matrix as a JSON array of rows.
Json matrix_json(const Eigen::Matrix3d& M, const std::string& field) {
  Json j = Json::array();
  for (int r = 0; r < 3; ++r) j.push_back(vector_json(M.row(r).transpose(), field));
  return j;
}

// A list of 3-vectors as a JSON array.
Json vectors_json(const std::vector<Eigen::Vector3d>& vs, const std::string& field) {
  Json j = Json::array();
  for (std::size_t k = 0; k < vs.size(); ++k)
    j.push_back(vector_json(vs[k], Reader::index(field, k)));
  return j;
}

// The writer's layout: one top-level item per line, arrays of arrays or
// objects with one element per line (throws nlohmann's error on invalid UTF-8).
std::string format_items(const std::vector<std::pair<std::string, Json>>& items) {
  std::string out = "{\n";
  for (std::size_t k = 0; k < items.size(); ++k) {
    const auto& [key, value] = items[k];
    out += "  " + Json(key).dump() + ": ";
    const bool nested = value.is_array() &&
                        std::any_of(value.begin(), value.end(),
                                    [](const Json& e) { return e.is_array() || e.is_object(); });
    if (nested) {
      out += "[\n";
      for (std::size_t e = 0; e < value.size(); ++e) {
        out += "    " + value[e].dump() + (e + 1 < value.size() ? ",\n" : "\n");
      }
      out += "  ]";
    } else {
      out += value.dump();
    }
    out += k + 1 < items.size() ? ",\n" : "\n";
  }
  out += "}\n";
  return out;
}

}  // namespace

LinkParameters link_parameters_from_json(const std::string& text, const std::string& source) {
  const Json root = json::parse_strict<ModelError>(text, source);
  const Reader reader(source);
  if (!root.is_object()) reader.fail("top level", "expected a JSON object, got " + describe(root));
  // A wrapper holds the model under "model", possibly next to a top-level gravity.
  if (root.contains("model")) {
    const Json& model = root["model"];
    if (!model.is_object()) reader.fail("model", "expected a model object, got " + describe(model));
    const Eigen::Vector3d gravity = root.contains("gravity")
                                        ? reader.vector3(root["gravity"], "gravity")
                                        : Eigen::Vector3d::Zero();
    return read_model(Reader(source, "model."), model, gravity);
  }
  return read_model(reader, root, Eigen::Vector3d::Zero());
}

LinkParameters read_link_parameters(const std::string& path) {
  return link_parameters_from_json(io::read_file(path), path);
}

std::string link_parameters_to_json(const LinkParameters& p) {
  // Top-level items in the order of the golden files; extension keys first, link_names last.
  std::vector<std::pair<std::string, Json>> items;
  if (!p.name.empty()) items.emplace_back("name", p.name);
  if (p.base != BaseType::Free) items.emplace_back("base", "fixed");
  if (!(p.gravity.array() == 0.0).all())
    items.emplace_back("gravity", vector_json(p.gravity, "gravity"));
  if (!p.base_name.empty()) items.emplace_back("base_name", p.base_name);
  items.emplace_back("num_q", p.num_q());
  items.emplace_back("BB", p.BB);
  items.emplace_back("J_type", p.J_type);
  items.emplace_back("SE", p.SE);
  items.emplace_back("m0", finite_number(p.m0, "m0"));
  items.emplace_back("inertia0", matrix_json(p.inertia0, "inertia0"));
  Json m = Json::array();
  for (std::size_t k = 0; k < p.m.size(); ++k)
    m.push_back(finite_number(p.m[k], Reader::index("m", k)));
  items.emplace_back("m", m);
  Json inertia = Json::array();
  for (std::size_t k = 0; k < p.inertia.size(); ++k) {
    inertia.push_back(matrix_json(p.inertia[k], Reader::index("inertia", k)));
  }
  items.emplace_back("inertia", inertia);
  items.emplace_back("c0", vectors_json(p.c0, "c0"));
  items.emplace_back("ce", vectors_json(p.ce, "ce"));
  items.emplace_back("Qi", vectors_json(p.Qi, "Qi"));
  items.emplace_back("Qe", vectors_json(p.Qe, "Qe"));

  // cc: every meaningful (i, i) and (BB[j], j) plus any other given entry, sorted by (i, j).
  std::map<std::pair<int, int>, Eigen::Vector3d> cc = p.cc;
  for (int j = 1; j <= p.num_q(); ++j) {
    cc.emplace(std::make_pair(j, j), Eigen::Vector3d::Zero());
    const int parent = p.BB[static_cast<std::size_t>(j - 1)];
    // only a valid parent (0 < BB[j] < j): an invalid BB is written as given, never
    // turned into a cc entry the reader would refuse (found by fuzz_model_json)
    if (parent > 0 && parent < j) cc.emplace(std::make_pair(parent, j), Eigen::Vector3d::Zero());
  }
  Json cc_list = Json::array();
  for (const auto& [key, v] : cc) {
    const std::string field =
        "cc(" + std::to_string(key.first) + ", " + std::to_string(key.second) + ")";
    cc_list.push_back(Json{{"i", key.first}, {"j", key.second}, {"v", vector_json(v, field)}});
  }
  items.emplace_back("cc", cc_list);
  if (!p.link_names.empty()) items.emplace_back("link_names", p.link_names);
  if (!p.joint_names.empty()) items.emplace_back("joint_names", p.joint_names);
  if (!p.joint_limits.empty()) {
    Json limits = Json::array();
    for (std::size_t k = 0; k < p.joint_limits.size(); ++k) {
      const std::optional<JointLimits>& l = p.joint_limits[k];
      if (!l) {
        limits.push_back(nullptr);
        continue;
      }
      const std::string field = Reader::index("joint_limits", k);
      Json entry = Json::object();
      entry["lower"] = finite_number(l->lower, field + ".lower");
      entry["upper"] = finite_number(l->upper, field + ".upper");
      entry["effort"] = finite_number(l->effort, field + ".effort");
      entry["velocity"] = finite_number(l->velocity, field + ".velocity");
      limits.push_back(std::move(entry));
    }
    items.emplace_back("joint_limits", limits);
  }
  if (!p.mimic.empty()) {
    Json mimic = Json::array();
    for (std::size_t k = 0; k < p.mimic.size(); ++k) {
      const std::optional<Mimic>& m = p.mimic[k];
      if (!m) {
        mimic.push_back(nullptr);
        continue;
      }
      const std::string field = Reader::index("mimic", k);
      mimic.push_back(Json{{"joint", m->joint},
                           {"multiplier", finite_number(m->multiplier, field + ".multiplier")},
                           {"offset", finite_number(m->offset, field + ".offset")}});
    }
    items.emplace_back("mimic", mimic);
  }
  if (!p.frames.empty()) {
    Json frames = Json::array();
    for (std::size_t f = 0; f < p.frames.size(); ++f) {
      const FrameParameters& frame = p.frames[f];
      const std::string field = Reader::index("frames", f);
      frames.push_back(Json{{"name", frame.name},
                            {"body", frame.body},
                            {"p_LF", vector_json(frame.p_LF, field + ".p_LF")},
                            {"Qf", vector_json(frame.Qf, field + ".Qf")}});
    }
    items.emplace_back("frames", frames);
  }

  // One item per line; arrays of arrays or objects get one element per line.
  try {
    return format_items(items);
  } catch (const Json::exception& e) {
    throw ModelError("link_parameters_to_json: " + strip_prefix(e.what()));
  }
}

void write_link_parameters(const LinkParameters& parameters, const std::string& path) {
  io::write_file(path, link_parameters_to_json(parameters));
}

}  // namespace spacedyn
