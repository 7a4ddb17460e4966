// `spacedyn eval`: reads a SpaceDyn reference file, evaluates every case with
// this library and prints the results in the same layout.
#include "eval.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <set>
#include <sstream>
#include <utility>

#include "io/files.hpp"
#include "io/json_reader.hpp"
#include "model_loader.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/spacedyn.hpp"

namespace spacedyn::cli {

namespace {

using json::Json;
using OrderedJson = nlohmann::ordered_json;

// Default RK4 step when neither the case nor the file gives d_time [s].
constexpr double kDefaultTimeStep = 0.01;
// Number of RK4 steps behind the rk4_10_steps output.
constexpr int kRk4Steps = 10;
// Tolerance on A0' A0 = I and det A0 = 1.
constexpr double kRotationTolerance = 1e-9;

// Keys of the top level, a case and a case input.
const std::set<std::string> kFileKeys = {"generator", "gravity", "model", "cases", "d_time"};
const std::set<std::string> kCaseKeys = {"name", "input", "output", "d_time"};
const std::set<std::string> kInputKeys = {"R0",  "A0",  "v0",  "w0", "q",  "qd", "vd0",
                                          "wd0", "qdd", "tau", "F0", "T0", "Fe", "Te"};

using InputReader = json::Reader<InputError>;
using json::describe;
using json::one_line;

// A vector as a JSON array.
OrderedJson to_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  OrderedJson j = OrderedJson::array();
  for (Eigen::Index r = 0; r < v.size(); ++r) j.push_back(v(r));
  return j;
}

// A matrix as a JSON array of rows.
OrderedJson matrix_to_json(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  OrderedJson j = OrderedJson::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) j.push_back(to_json(M.row(r).transpose()));
  return j;
}

// Per-link vectors (bodies 1..n of a per-body array) as n rows.
OrderedJson links_to_json(const std::vector<Eigen::Vector3d>& per_body) {
  OrderedJson j = OrderedJson::array();
  for (std::size_t b = 1; b < per_body.size(); ++b) j.push_back(to_json(per_body[b]));
  return j;
}

// One case's state, accelerations and loads, checked against the model.
struct CaseInput {
  State state;
  Eigen::VectorXd acc;
  Loads loads;
  double d_time = kDefaultTimeStep;
};

// Reads a case input (field names start with `prefix`, e.g. "cases[0].input.").
CaseInput read_case_input(const InputReader& in, const Model& model, const Json& input,
                          const std::string& prefix) {
  in.check_keys(input, kInputKeys, prefix);
  const int n = model.num_q();
  const auto field = [&](const std::string& key) -> std::pair<const Json&, std::string> {
    return {in.require(input, key, prefix), prefix + key};
  };
  const auto vector3 = [&](const std::string& key) {
    const auto [j, name] = field(key);
    return in.vector3(j, name);
  };
  const auto joint_vector = [&](const std::string& key) {
    const auto [j, name] = field(key);
    return in.vector(j, name, n);
  };

  CaseInput c;
  c.state = State(model);
  c.loads = Loads(model);

  // Base pose: A0 must be a rotation matrix.
  c.state.p_WB = vector3("R0");
  const auto [a0_json, a0_name] = field("A0");
  const Eigen::Matrix3d A0 = in.matrix3(a0_json, a0_name);
  const double orthogonality =
      (A0.transpose() * A0 - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = A0.determinant();
  if (orthogonality > kRotationTolerance || std::abs(det - 1.0) > kRotationTolerance) {
    std::ostringstream rule;
    rule << "not a rotation matrix (max |A0' A0 - I| = " << orthogonality << ", det = " << det
         << "; tolerance " << kRotationTolerance << ")";
    in.fail(a0_name, rule.str());
  }
  c.state.q_WB = Eigen::Quaterniond(A0).normalized();

  // Velocities and accelerations.
  c.state.v_WB = vector3("v0");
  c.state.w_WB = vector3("w0");
  c.state.q = joint_vector("q");
  c.state.qd = joint_vector("qd");
  const Eigen::Vector3d vd0 = vector3("vd0");
  const Eigen::Vector3d wd0 = vector3("wd0");
  const Eigen::VectorXd qdd = joint_vector("qdd");

  // Loads: joint torques, base wrench, end-point wrenches from the per-link Fe, Te rows.
  c.loads.tau = joint_vector("tau");
  c.loads.F_B = vector3("F0");
  c.loads.T_B = vector3("T0");
  const auto [fe_json, fe_name] = field("Fe");
  const auto [te_json, te_name] = field("Te");
  const Eigen::MatrixX3d Fe = in.rows3(fe_json, fe_name, n, "3-vectors (one per link)");
  const Eigen::MatrixX3d Te = in.rows3(te_json, te_name, n, "3-vectors (one per link)");
  for (int b = 1; b <= n; ++b) {
    const int k = model.endpoint_of_link(b);
    if (k < 0) {
      if (!Fe.row(b - 1).isZero(0.0)) {
        in.fail(InputReader::index(fe_name, b - 1),
                "nonzero force on link " + std::to_string(b) + ", which carries no end point");
      }
      if (!Te.row(b - 1).isZero(0.0)) {
        in.fail(InputReader::index(te_name, b - 1),
                "nonzero torque on link " + std::to_string(b) + ", which carries no end point");
      }
      continue;
    }
    c.loads.wrench_E.col(k) << Fe.row(b - 1).transpose(), Te.row(b - 1).transpose();
  }

  // Generalized acceleration; a fixed base takes no base motion or base wrench.
  if (model.free_base()) {
    c.acc.resize(6 + n);
    c.acc << vd0, wd0, qdd;
  } else {
    const std::pair<const char*, Eigen::Vector3d> base_terms[] = {
        {"v0", c.state.v_WB}, {"w0", c.state.w_WB}, {"vd0", vd0},
        {"wd0", wd0},         {"F0", c.loads.F_B},  {"T0", c.loads.T_B}};
    for (const auto& [key, value] : base_terms) {
      if (!value.isZero(0.0)) in.fail(prefix + key, "must be zero for a fixed-base model");
    }
    c.acc = qdd;
  }

  // Library-side checks (sizes, finiteness, unit quaternion).
  const std::string input_name = prefix.substr(0, prefix.size() - 1);
  const std::string state_problem = check_state(model, c.state);
  if (!state_problem.empty()) in.fail(input_name, state_problem);
  const std::string loads_problem = check_loads(model, c.loads);
  if (!loads_problem.empty()) in.fail(input_name, loads_problem);
  return c;
}

// Evaluates one case: every golden output key for this state, accelerations and loads.
OrderedJson evaluate_case(const Model& model, Data& data, const CaseInput& c) {
  const int nv = model.num_v();
  OrderedJson out = OrderedJson::object();

  // Kinematics, velocities and accelerations (no gravity) of every link.
  forward_accelerations(model, data, c.state, c.acc);
  OrderedJson AA = OrderedJson::array();
  for (int b = 1; b <= model.num_links(); ++b)
    AA.push_back(matrix_to_json(data.R_WL[static_cast<std::size_t>(b)]));
  out["AA"] = AA;
  out["RR"] = links_to_json(data.p_WL);
  out["vv"] = links_to_json(data.v_WL);
  out["ww"] = links_to_json(data.w_WL);
  out["vd"] = links_to_json(data.vd_WL);
  out["wd"] = links_to_json(data.wd_WL);

  // End-point poses (from the kinematics above), then the inertia matrix.
  std::vector<Eigen::Vector3d> POS_e = data.p_WE;
  std::vector<Eigen::Matrix3d> ORI_e = data.R_WE;
  out["HH"] = matrix_to_json(inertia_matrix(model, data, c.state));

  // End points by increasing link: pose, Jacobian and generalized Jacobian.
  OrderedJson endpoints = OrderedJson::array();
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const EndPoint& e = model.endpoints()[static_cast<std::size_t>(k)];
    forward_kinematics(model, data, c.state);
    const Matrix6Xd Je = endpoint_jacobian(model, data, c.state, k);
    const Matrix6Xd GJ = generalized_jacobian(model, data, c.state, k);
    OrderedJson ep = OrderedJson::object();
    ep["link"] = e.link;
    ep["chain"] = e.chain;
    ep["POS_e"] = to_json(POS_e[static_cast<std::size_t>(k)]);
    ep["ORI_e"] = matrix_to_json(ORI_e[static_cast<std::size_t>(k)]);
    ep["Je"] = matrix_to_json(Je);
    ep["GJ"] = matrix_to_json(GJ);
    endpoints.push_back(ep);
  }
  out["endpoints"] = endpoints;

  // Inverse dynamics (gravity included, no end-point loads) at zero and at the input accelerations.
  out["r_ne_bias"] = to_json(inverse_dynamics(model, data, c.state, Eigen::VectorXd::Zero(nv)));
  out["r_ne"] = to_json(inverse_dynamics(model, data, c.state, c.acc));

  // Forward dynamics as SpaceDyn's f_dyn (HH + Cholesky) under all input loads.
  out["f_dyn"] = to_json(forward_dynamics_crba(model, data, c.state, c.loads));

  // Ten RK4 steps with the loads held constant.
  State state = c.state;
  for (int step = 0; step < kRk4Steps; ++step) rk4_step(model, data, state, c.loads, c.d_time);
  OrderedJson rk4 = OrderedJson::object();
  rk4["d_time"] = c.d_time;
  rk4["R0"] = to_json(state.p_WB);
  rk4["A0"] = matrix_to_json(state.q_WB.toRotationMatrix());
  rk4["v0"] = to_json(state.v_WB);
  rk4["w0"] = to_json(state.w_WB);
  rk4["q"] = to_json(state.q);
  rk4["qd"] = to_json(state.qd);
  out["rk4_10_steps"] = rk4;
  return out;
}

// A positive, finite time step.
double read_time_step(const InputReader& in, const Json& j, const std::string& field) {
  const double dt = in.number(j, field);
  if (dt <= 0.0) {
    std::ostringstream os;
    os << "must be positive (got " << dt << ")";
    in.fail(field, os.str());
  }
  return dt;
}

// Appends `value` to `text` with rows of scalars on one line.
void format_into(const OrderedJson& value, int indent, std::string& text) {
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  const std::string close_pad(static_cast<std::size_t>(indent), ' ');
  if (value.is_object() && !value.empty()) {
    text += "{\n";
    std::size_t k = 0;
    for (const auto& item : value.items()) {
      text += pad + OrderedJson(item.key()).dump() + ": ";
      format_into(item.value(), indent + 2, text);
      text += ++k < value.size() ? ",\n" : "\n";
    }
    text += close_pad + "}";
  } else if (value.is_array() && !value.empty()) {
    bool flat = true;
    for (const auto& e : value) flat = flat && e.is_primitive();
    if (flat) {
      text += "[";
      for (std::size_t k = 0; k < value.size(); ++k) text += (k > 0 ? ", " : "") + value[k].dump();
      text += "]";
      return;
    }
    text += "[\n";
    for (std::size_t k = 0; k < value.size(); ++k) {
      text += pad;
      format_into(value[k], indent + 2, text);
      text += k + 1 < value.size() ? ",\n" : "\n";
    }
    text += close_pad + "]";
  } else {
    text += value.dump();
  }
}

}  // namespace

Json read_json_file(const std::string& path) {
  return json::parse_strict<InputError>(io::read_file(path), path);
}

namespace {

// The first number of `value` that is not finite, as a path below `where` ("" if none).
std::string non_finite_at(const OrderedJson& value, const std::string& where) {
  if (value.is_number_float()) return std::isfinite(value.get<double>()) ? "" : where;
  if (value.is_object()) {
    for (const auto& item : value.items()) {
      const std::string at = non_finite_at(item.value(), where + "." + item.key());
      if (!at.empty()) return at;
    }
  } else if (value.is_array()) {
    for (std::size_t k = 0; k < value.size(); ++k) {
      const std::string at = non_finite_at(value[k], where + "[" + std::to_string(k) + "]");
      if (!at.empty()) return at;
    }
  }
  return "";
}

// Evaluates every case of `file` in order, handing each (name, output) to `use`. Throws
// InputError or ModelError naming the source and field; an output that is not finite (the
// input's numbers overflow the arithmetic) is refused naming the case and the quantity.
void for_each_case(const Json& file, const std::optional<std::string>& model_spec,
                   const std::string& source, const EvalOptions& options,
                   const std::function<void(const std::string&, const OrderedJson&)>& use) {
  const InputReader in(source);
  in.object(file, "top level");
  in.check_keys(file, kFileKeys, "");

  // Model: the file's own or the one named by model_spec; the file's gravity wins when given.
  LinkParameters parameters;
  std::string model_source = source;
  std::vector<InertiaWarning> found;
  if (model_spec) {
    UrdfOptions urdf;
    urdf.inertia = options.inertia;
    UrdfImport m = load_any_model(*model_spec, urdf);
    parameters = std::move(m.parameters);
    found = std::move(m.warnings);
    model_source = *model_spec;
  } else {
    const Json wrapper = {{"model", in.require(file, "model", "")}};
    parameters = link_parameters_from_json(wrapper.dump(), source);
  }
  if (file.contains("gravity")) parameters.gravity = in.vector3(file["gravity"], "gravity");
  // the policy applies where the model is read (load_any_model has applied it already)
  ModelOptions model_options;
  model_options.inertia = model_spec ? InertiaPolicy::Warn : options.inertia;
  const Model model = [&] {
    try {
      return Model(std::move(parameters), model_options);
    } catch (const ModelError& e) {
      throw ModelError(model_source + ": invalid model: " + e.what());
    }
  }();
  if (!model_spec)
    for (InertiaWarning w : model.warnings()) {
      w.source = source;
      found.push_back(std::move(w));
    }
  if (options.warnings) *options.warnings = std::move(found);

  // Time step default for every case.
  const double file_d_time =
      file.contains("d_time") ? read_time_step(in, file["d_time"], "d_time") : kDefaultTimeStep;

  // Every case in order.
  const Json& cases = in.require(file, "cases", "");
  if (!cases.is_array()) in.fail("cases", "expected an array of cases, got " + describe(cases));
  Data data(model);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string prefix = InputReader::index("cases", static_cast<int>(k));
    const Json& c = in.object(cases[k], prefix);
    in.check_keys(c, kCaseKeys, prefix + ".");
    const std::string name = in.string(in.require(c, "name", prefix + "."), prefix + ".name");
    const Json& input = in.object(in.require(c, "input", prefix + "."), prefix + ".input");
    CaseInput case_input = read_case_input(in, model, input, prefix + ".input.");
    case_input.d_time =
        c.contains("d_time") ? read_time_step(in, c["d_time"], prefix + ".d_time") : file_d_time;
    // (a library refusal, e.g. an RK4 step that leaves the finite numbers, names the case)
    const OrderedJson output = [&] {
      try {
        return evaluate_case(model, data, case_input);
      } catch (const InputError& e) {
        in.fail(prefix, e.what());
      }
    }();
    const std::string bad = non_finite_at(output, "output");
    if (!bad.empty()) {
      in.fail(prefix, "the result " + bad +
                          " is not finite: the input's numbers (state, loads, gravity or model) "
                          "are too large for double arithmetic");
    }
    use(name, output);
  }
}

}  // namespace

OrderedJson evaluate(const Json& file, const std::optional<std::string>& model_spec,
                     const std::string& source, const EvalOptions& options) {
  OrderedJson results = OrderedJson::array();
  for_each_case(file, model_spec, source, options,
                [&](const std::string& name, const OrderedJson& output) {
                  OrderedJson result = OrderedJson::object();
                  result["name"] = name;
                  result["output"] = output;
                  results.push_back(result);
                });
  OrderedJson out = OrderedJson::object();
  out["cases"] = results;
  return out;
}

void evaluate_to(const Json& file, const std::optional<std::string>& model_spec,
                 const std::string& source, std::ostream& out, const EvalOptions& options) {
  // pass 1 checks every case, so that an error leaves the output empty
  std::size_t count = 0;
  for_each_case(file, model_spec, source, options,
                [&](const std::string&, const OrderedJson&) { ++count; });
  if (count == 0) {
    out << format_json(OrderedJson{{"cases", OrderedJson::array()}});
    return;
  }
  // pass 2 prints case by case, exactly as format_json of the whole document would
  out << "{\n  \"cases\": [\n";
  std::size_t k = 0;
  std::string text;
  const EvalOptions quiet{options.inertia, nullptr};  // the warnings once, from pass 1
  for_each_case(file, model_spec, source, quiet,
                [&](const std::string& name, const OrderedJson& output) {
                  OrderedJson result = OrderedJson::object();
                  result["name"] = name;
                  result["output"] = output;
                  text = "    ";
                  format_into(result, 4, text);
                  text += ++k < count ? ",\n" : "\n";
                  out << text;
                });
  out << "  ]\n}\n";
}

std::string format_json(const OrderedJson& value) {
  std::string text;
  format_into(value, 0, text);
  return text + "\n";
}

// Runs `spacedyn eval` with its arguments (after "eval").
int run_eval(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto usage_error = [&](const std::string& problem) {
    err << "spacedyn eval: error: " << problem
        << " (usage: spacedyn eval FILE.json [--model MODEL] [--inertia warn|repair|strict] "
           "[--strict])\n";
    return 2;
  };
  std::optional<std::string> file;
  std::optional<std::string> model_spec;
  UrdfOptions model_options;  // only its inertia policy is read
  // Options and the one positional FILE.
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& arg = args[k];
    if (arg == "--help" || arg == "-h") {
      out << eval_usage();
      return 0;
    }
    if (arg == "--strict" || arg == "--inertia" || arg.rfind("--inertia=", 0) == 0) {
      try {
        parse_model_option(args, k, model_options);
      } catch (const std::invalid_argument& e) {
        return usage_error(e.what());
      }
      continue;
    }
    if (arg == "--model" || arg.rfind("--model=", 0) == 0) {
      if (model_spec) return usage_error("--model given twice");
      if (arg == "--model") {
        if (k + 1 >= args.size()) return usage_error("--model needs a value");
        model_spec = args[++k];
      } else {
        model_spec = arg.substr(8);
      }
      if (model_spec->empty()) return usage_error("--model needs a value");
    } else if (arg.size() > 1 && arg[0] == '-') {
      return usage_error("unknown option '" + one_line(arg) + "'");
    } else if (file) {
      return usage_error("unexpected argument '" + one_line(arg) + "'");
    } else {
      file = arg;
    }
  }
  if (!file) return usage_error("missing FILE.json");

  // Every case is checked before anything is printed, so that an error leaves stdout empty.
  try {
    std::vector<InertiaWarning> warnings;
    evaluate_to(read_json_file(*file), model_spec, *file, out,
                EvalOptions{model_options.inertia, &warnings});
    for (const InertiaWarning& w : warnings) err << "spacedyn eval: warning: " << w.text() << "\n";
  } catch (const std::exception& e) {
    err << "spacedyn eval: error: " << one_line(e.what()) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace spacedyn::cli
