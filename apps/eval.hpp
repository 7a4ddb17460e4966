#pragma once
// The `spacedyn` command line: `spacedyn eval` evaluates the cases of a
// SpaceDyn reference file (tests/data/golden format) with this library.
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "spacedyn/model.hpp"

namespace spacedyn::cli {

/// Reads and parses a JSON file (duplicate keys rejected). Throws InputError
/// naming the path on I/O or syntax errors.
nlohmann::json read_json_file(const std::string& path);

/// How `spacedyn eval` loads its model.
struct EvalOptions {
  InertiaPolicy inertia = InertiaPolicy::Warn;      ///< for the file's model or model_spec's
  std::vector<InertiaWarning>* warnings = nullptr;  ///< if given, receives the model's warnings
};

/// Evaluates every case of `file`, an object in the golden format (top-level
/// gravity, model, cases[] with name and input; optional d_time at the top
/// level or per case, default 0.01 s). `model_spec`, if given, replaces the
/// file's model (see load_any_model); the file's gravity is kept unless
/// absent. Returns {"cases": [{"name", "output"}]} with the golden output keys
/// (AA, RR, vv, ww, vd, wd, HH, endpoints, r_ne_bias, r_ne, f_dyn,
/// rk4_10_steps). Throws InputError or ModelError, with `source` and the
/// field in the message, on any malformed input.
nlohmann::ordered_json evaluate(const nlohmann::json& file,
                                const std::optional<std::string>& model_spec,
                                const std::string& source = "input",
                                const EvalOptions& options = {});

/// As format_json(evaluate(...)), written to `out` case by case after every case has been
/// checked (O(1) output memory; an error leaves `out` untouched).
void evaluate_to(const nlohmann::json& file, const std::optional<std::string>& model_spec,
                 const std::string& source, std::ostream& out, const EvalOptions& options = {});

/// JSON text of `value` with full round-trip precision, one row of numbers
/// per line (matrices as arrays of rows), ending with a newline.
std::string format_json(const nlohmann::ordered_json& value);

/// `spacedyn eval FILE.json [--model MODEL] [--inertia POLICY] [--strict]` (args after "eval"):
/// returns the exit status.
int run_eval(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn eval`.
std::string eval_usage();

}  // namespace spacedyn::cli
