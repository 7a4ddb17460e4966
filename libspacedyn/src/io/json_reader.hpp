#pragma once
// Internal: strict JSON reading, shared by every JSON input: the link-parameter files
// (model_json.cpp), and the case files, scenario files of the tool (apps/). Duplicate object keys
// are rejected, and every typed read names what broke which rule, "<source>: <prefix><field>:
// <rule>[ (link k)]", on one line, thrown as the caller's exception type (ModelError or
// InputError).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace spacedyn::json {

using Json = nlohmann::json;

/// True for free-text comment keys ("_comment..."), which are allowed anywhere and ignored.
inline bool is_comment_key(const std::string& key) { return key.rfind("_comment", 0) == 0; }

/// Replaces line breaks so that every message stays on one line.
inline std::string one_line(std::string text) {
  for (char& ch : text) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return text;
}

/// Short description of a JSON value's type for "expected X, got Y" messages.
inline std::string describe(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array of " + std::to_string(j.size());
    case Json::value_t::object:
      return "an object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

/// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
inline std::string strip_prefix(std::string what) {
  const std::size_t close = what.find("] ");
  if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
    what.erase(0, close + 2);
  return what;
}

/// Deepest nesting of arrays and objects any JSON input may have (the top level is depth 1).
constexpr int kMaxJsonDepth = 64;

/// Parses text as JSON, rejecting duplicate object keys and nesting deeper than
/// kMaxJsonDepth (checked as the parser descends, before any recursive copy); throws Error
/// naming the source.
template <class Error>
Json parse_strict(const std::string& text, const std::string& source) {
  std::vector<std::set<std::string>> open_objects;
  auto reject_duplicates = [&](int depth, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start || event == Json::parse_event_t::array_start) {
      // depth counts the containers already open around this one
      if (depth + 1 > kMaxJsonDepth) {
        throw Error(source + ": invalid JSON: arrays and objects nested deeper than " +
                    std::to_string(kMaxJsonDepth) + " levels");
      }
    }
    if (event == Json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      open_objects.pop_back();
    } else if (event == Json::parse_event_t::key) {
      const std::string key = parsed.get<std::string>();
      if (!open_objects.back().insert(key).second) {
        throw Error(one_line(source + ": invalid JSON: duplicate key \"" + key.substr(0, 80) +
                             "\" in one object"));
      }
    }
    return true;
  };
  try {
    return Json::parse(text, reject_duplicates);
  } catch (const Json::parse_error& e) {
    throw Error(one_line(source + ": invalid JSON at byte " + std::to_string(e.byte) + ": " +
                         strip_prefix(e.what())));
  } catch (const Json::exception& e) {
    throw Error(one_line(source + ": invalid JSON: " + strip_prefix(e.what())));
  }
}

/// Reads typed values out of a parsed document, throwing Error as
/// "<source>: <prefix><field>: <rule>[ (link k)]".
template <class Error>
class Reader {
 public:
  /// `prefix` is put before every field name ("model." inside a wrapper).
  explicit Reader(std::string source, std::string prefix = "")
      : source_(std::move(source)), prefix_(std::move(prefix)) {}

  /// Throws the Error for `field` breaking `rule`.
  [[noreturn]] void fail(const std::string& field, const std::string& rule) const {
    std::string message = source_ + ": " + prefix_ + field + ": " + rule;
    if (link_ > 0) message += " (link " + std::to_string(link_) + ")";
    throw Error(one_line(message));
  }

  /// Names the 1-based link that the following messages concern (0 = none).
  void set_link(int link) { link_ = link; }

  /// Rejects keys of `obj` outside `known` (comment keys allowed); `field` prefixes the key.
  void check_keys(const Json& obj, const std::set<std::string>& known,
                  const std::string& field) const {
    for (const auto& item : obj.items()) {
      if (known.count(item.key()) == 0 && !is_comment_key(item.key())) {
        std::string list;
        for (const std::string& key : known) list += (list.empty() ? "" : ", ") + key;
        fail(field + item.key(), "unknown key (expected one of " + list + ")");
      }
    }
  }

  /// An object.
  const Json& object(const Json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, "expected an object, got " + describe(j));
    return j;
  }

  /// The member `key` of object `obj` (named `parent` + key), which must be present.
  const Json& require(const Json& obj, const std::string& key,
                      const std::string& parent = "") const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(parent + key, "missing required key");
    return *it;
  }

  /// A finite number.
  double number(const Json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "expected a number, got " + describe(j));
    const double value = j.get<double>();
    if (!std::isfinite(value)) fail(field, "not finite");
    return value;
  }

  /// An integer (an integral floating-point value like 1.0 is accepted).
  int integer(const Json& j, const std::string& field) const {
    if (j.is_number_unsigned()) {
      const std::uint64_t value = j.get<std::uint64_t>();
      if (value > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
        fail(field, "integer out of range");
      return static_cast<int>(value);
    }
    if (j.is_number_integer()) {
      const std::int64_t value = j.get<std::int64_t>();
      if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
        fail(field, "integer out of range");
      }
      return static_cast<int>(value);
    }
    const double value = number(j, field);
    if (value != std::floor(value) || std::fabs(value) > std::numeric_limits<int>::max()) {
      fail(field, "expected an integer, got " + j.dump());
    }
    return static_cast<int>(value);
  }

  /// A string.
  std::string string(const Json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "expected a string, got " + describe(j));
    return j.get<std::string>();
  }

  /// An array of exactly `size` elements; `what` describes the elements.
  const Json& array(const Json& j, const std::string& field, std::size_t size,
                    const std::string& what) const {
    const std::string expected = std::to_string(size) + " " + what;
    if (!j.is_array()) fail(field, "expected an array of " + expected + ", got " + describe(j));
    if (j.size() != size)
      fail(field, "wrong size: expected " + expected + ", got " + std::to_string(j.size()));
    return j;
  }

  /// A vector of `size` finite numbers.
  Eigen::VectorXd vector(const Json& j, const std::string& field, int size) const {
    array(j, field, static_cast<std::size_t>(size), "numbers");
    Eigen::VectorXd v(size);
    for (int r = 0; r < size; ++r) {
      const std::size_t k = static_cast<std::size_t>(r);
      v(r) = number(j[k], index(field, k));
    }
    return v;
  }

  /// A 3-vector of finite numbers.
  Eigen::Vector3d vector3(const Json& j, const std::string& field) const {
    return vector(j, field, 3);
  }

  /// `rows` x 3 finite numbers, as an array of rows; `what` describes the rows.
  Eigen::MatrixX3d rows3(const Json& j, const std::string& field, int rows,
                         const std::string& what) const {
    array(j, field, static_cast<std::size_t>(rows), what);
    Eigen::MatrixX3d M(rows, 3);
    for (int r = 0; r < rows; ++r) {
      const std::size_t k = static_cast<std::size_t>(r);
      M.row(r) = vector3(j[k], index(field, k)).transpose();
    }
    return M;
  }

  /// A 3x3 matrix given as 3 rows of 3 finite numbers.
  Eigen::Matrix3d matrix3(const Json& j, const std::string& field) const {
    return rows3(j, field, 3, "rows (a 3x3 matrix)");
  }

  /// "field[k]".
  static std::string index(const std::string& field, std::size_t k) {
    return field + "[" + std::to_string(k) + "]";
  }

 private:
  std::string source_;
  std::string prefix_;
  int link_ = 0;
};

}  // namespace spacedyn::json
